// Tests of the liner profile definition: the angle convention, parameter checks and the lifter
// gap.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "geometry_test_util.h"
#include "tumbler/meshes/angle_convention.h"
#include "tumbler/meshes/liner_profile.h"

namespace tumbler::meshes {
namespace {

using test::kDeg;
using test::kPi;

// The sensor convention puts 0 at 9 o'clock (math 180), 6 o'clock at 90 (math 270) and
// 3 o'clock at 180 (math 0), so the conversion is a shift by 180 deg, wrapped to [0, 360).
TEST(AngleConvention, ClockPositions) {
  EXPECT_DOUBLE_EQ(math_angle_from_sensor_deg(0.0), 180.0);
  EXPECT_DOUBLE_EQ(math_angle_from_sensor_deg(90.0), 270.0);
  EXPECT_DOUBLE_EQ(math_angle_from_sensor_deg(180.0), 0.0);
  EXPECT_DOUBLE_EQ(math_angle_from_sensor_deg(15.0), 195.0);
  EXPECT_DOUBLE_EQ(sensor_angle_from_math_deg(270.0), 90.0);
  EXPECT_DOUBLE_EQ(sensor_angle_from_math_deg(0.0), 180.0);
  EXPECT_DOUBLE_EQ(sensor_angle_from_math_deg(-90.0), 90.0);
  EXPECT_DOUBLE_EQ(sensor_angle_from_math_deg(720.0 + 200.0), 20.0);
}

// 180 - 1e-14 - 180 + 360 rounds to exactly 360 in double precision; the wrap must still return
// a value in [0, 360).
TEST(AngleConvention, WrapStaysBelow360) {
  const double w = sensor_angle_from_math_deg(180.0 - 1e-14);
  EXPECT_GE(w, 0.0);
  EXPECT_LT(w, 360.0);
}

// Lifter k sits at first + k * 360/n: with 12 lifters from 15 deg, lifter 11 is at 345 and a
// 13th would wrap back to 15.
TEST(LinerProfile, LifterCentreAngles) {
  const LinerProfile p;
  EXPECT_DOUBLE_EQ(wrap_degrees(lifter_centre_sensor_angle_deg(p, 0)), 15.0);
  EXPECT_DOUBLE_EQ(wrap_degrees(lifter_centre_sensor_angle_deg(p, 11)), 345.0);
  EXPECT_NEAR(wrap_degrees(lifter_centre_sensor_angle_deg(p, 12)), 15.0, 1e-12);
}

// hc = (base - top)/2 / tan(face angle) = 0.03 / tan 45 = 0.03 m for the default lifter.
TEST(LinerProfile, DefaultChamferHeight) {
  EXPECT_NEAR(chamfer_height(LinerProfile{}), 0.03, 1e-15);
  check_profile(LinerProfile{});
}

struct BadCase {
  const char* label;
  std::function<void(LinerProfile&)> change;
  const char* parameter;
  const char* value_text;  // how the bad value must appear in the message
};

// Each case breaks one rule of check_profile; the error must name the parameter as the case file
// spells it and quote the offending value so the user can find it.
TEST(LinerProfile, CheckProfileErrors) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const BadCase cases[] = {
      {"radius zero", [](LinerProfile& p) { p.liner_radius = 0; }, "Liner radius", "= 0 m"},
      {"radius negative", [](LinerProfile& p) { p.liner_radius = -0.5; }, "Liner radius", "-0.5"},
      {"radius NaN", [&](LinerProfile& p) { p.liner_radius = nan; }, "Liner radius", "nan"},
      {"plate", [](LinerProfile& p) { p.plate_thickness = -0.01; }, "Plate thickness", "-0.01"},
      {"plate zero", [](LinerProfile& p) { p.plate_thickness = 0; }, "Plate thickness", "= 0 m"},
      {"first angle", [&](LinerProfile& p) { p.first_lifter_angle_deg = inf; },
       "First lifter angle", "inf"},
      {"segment zero", [](LinerProfile& p) { p.max_segment_length = 0; }, "Maximum segment length",
       "= 0 m"},
      {"segment tiny", [](LinerProfile& p) { p.max_segment_length = 1e-9; },
       "Maximum segment length", "1e-09"},
      {"height zero", [](LinerProfile& p) { p.lifter_height = 0; }, "Lifter height", "= 0 m"},
      // R/2 = 0.3525 m.
      {"height tall", [](LinerProfile& p) { p.lifter_height = 0.4; }, "Lifter height", "0.4"},
      {"top zero", [](LinerProfile& p) { p.lifter_top_width = 0; }, "Lifter top width", "= 0 m"},
      {"top wider", [](LinerProfile& p) { p.lifter_top_width = 0.12; }, "Lifter top width", "0.12"},
      {"face zero", [](LinerProfile& p) { p.lifter_face_angle_deg = 0; }, "Lifter face angle",
       "= 0 deg"},
      {"face 90", [](LinerProfile& p) { p.lifter_face_angle_deg = 90; }, "Lifter face angle", "90"},
      {"face 120", [](LinerProfile& p) { p.lifter_face_angle_deg = 120; }, "Lifter face angle",
       "120"},
      // hc = 0.03 / tan 10 deg = 0.170 m > H = 0.1 m: the chamfers would start below the plate.
      {"chamfer too tall", [](LinerProfile& p) { p.lifter_face_angle_deg = 10; },
       "Lifter face angle", "hc = 0.170138 m"},
      // 2R = 1.41 m.
      {"base wider than mill", [](LinerProfile& p) { p.lifter_base_width = 1.5; },
       "Lifter base width", "1.5"},
      {"base zero", [](LinerProfile& p) { p.lifter_base_width = 0; }, "Lifter base width", "= 0 m"},
      // 12 bases of 2 asin(0.25/0.705) = 41.5 deg each take 498 deg.
      {"bases overlap", [](LinerProfile& p) { p.lifter_base_width = 0.5; }, "Lifter base width",
       "0.5"},
      // 100 bases of 8.13 deg take 813 deg.
      {"too many for bases", [](LinerProfile& p) { p.lifter_count = 100; }, "Lifter base width",
       "100 lifters"},
      // 42 bases take 42 * 8.13 = 342 deg < 360, but the sides' upper ends are at
      // atan(0.05 / (0.705 - 0.07)) = 4.50 deg from the centre line, more than 360/42/2 = 4.29.
      {"bodies touch", [](LinerProfile& p) { p.lifter_count = 42; }, "Lifter count", "42"},
      {"corner negative", [](LinerProfile& p) { p.lifter_corner_radius = -0.01; },
       "Lifter corner radius", "-0.01"},
      // The top (0.04 m) must hold two tangent lengths r tan(22.5 deg): r <= 0.0483 m.
      {"corner too big", [](LinerProfile& p) { p.lifter_corner_radius = 0.05; },
       "Lifter corner radius", "0.05"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.label);
    LinerProfile p;
    c.change(p);
    try {
      check_profile(p);
      ADD_FAILURE() << "no ProfileError";
    } catch (const ProfileError& e) {
      EXPECT_EQ(e.parameter(), c.parameter);
      const std::string message = e.what();
      EXPECT_NE(message.find(c.value_text), std::string::npos) << message;
      EXPECT_EQ(message.rfind(c.parameter, 0), 0u) << message;  // starts with the parameter name
    }
  }
}

// The chamfer-height message must state both hc and H, so the user sees why.
TEST(LinerProfile, ChamferMessageNamesHcAndH) {
  LinerProfile p;
  p.lifter_face_angle_deg = 10;
  try {
    check_profile(p);
    FAIL();
  } catch (const ProfileError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("hc = 0.170138 m"), std::string::npos) << m;
    EXPECT_NE(m.find("H = 0.1 m"), std::string::npos) << m;
  }
}

// The overlap message quotes how much of the circumference the bases take and what fits:
// 12 * 2 asin(0.25/0.705) = 498.469 deg; the widest base that fits is 2R sin(15 deg) = 0.364935 m.
TEST(LinerProfile, OverlapMessage) {
  LinerProfile p;
  p.lifter_base_width = 0.5;
  p.lifter_top_width = 0.4;
  try {
    check_profile(p);
    FAIL();
  } catch (const ProfileError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("498.469 deg of the 360 deg"), std::string::npos) << m;
    EXPECT_NE(m.find("0.364935 m"), std::string::npos) << m;
  }
}

// A plain liner does not use the lifter parameters, so nonsense values there are accepted.
TEST(LinerProfile, PlainLinerIgnoresLifterParameters) {
  LinerProfile p;
  p.lifter_count = 0;
  p.lifter_height = 0;
  p.lifter_base_width = -1;
  EXPECT_NO_THROW(check_profile(p));
  EXPECT_EQ(min_gap_between_lifters(p), std::numeric_limits<double>::infinity());
  p.lifter_count = 1;
  p.lifter_height = 0.1;
  p.lifter_base_width = 0.1;
  EXPECT_EQ(min_gap_between_lifters(p), std::numeric_limits<double>::infinity());
}

// Corner radii up to the fit limit are accepted: the top holds two tangent lengths
// r tan(22.5 deg), so r = 0.04 / (2 tan 22.5 deg) = 0.0482843 m is the limit (the chamfer, 0.0424 m
// long with two 22.5-deg tangents, allows 0.0512 m and the side more).
TEST(LinerProfile, CornerRadiusLimit) {
  LinerProfile p;
  const double limit = 0.02 / std::tan(22.5 * kDeg);
  p.lifter_corner_radius = limit * (1 - 1e-9);
  EXPECT_NO_THROW(check_profile(p));
  p.lifter_corner_radius = limit * (1 + 1e-9);
  EXPECT_THROW(check_profile(p), ProfileError);
}

// Derivation: lifter k's leading side meets the plate circle at math angle phi_k + beta/2 and
// lifter k+1's trailing side at phi_k + 30 deg - beta/2, with beta = 2 asin(b / 2R) the chord angle
// of a base. Both feet are on the circle, so their distance is the chord
// 2R sin((30 deg - beta)/2) = 2 * 0.705 * sin(15 deg - 4.0669 deg) = 0.26742 m. The brief's
// estimate 2R sin 15 deg - b = 0.26494 m subtracts the base width straight from the lifter-centre
// chord; it differs by b (1 - cos 15 deg) - 2R sin 15 deg (1 - cos(beta/2)) = 0.0025 m.
TEST(LinerProfile, MinGapBetweenLifters) {
  const LinerProfile p;
  const double r = 0.705, b = 0.1;
  const double expected = 2 * r * std::sin(15 * kDeg - std::asin(b / (2 * r)));
  EXPECT_NEAR(min_gap_between_lifters(p), expected, 1e-14);
  EXPECT_NEAR(min_gap_between_lifters(p), 2 * r * std::sin(15 * kDeg) - b, 0.003);
}

}  // namespace
}  // namespace tumbler::meshes
