// Steel balls of the default case striking the top of a rubber lifter of the embedded default
// (the pilot mill) with the liner deformable, at and above the case's impact speed: the
// rubber's smallest volume ratio det F, the peak force, the contact time and the rebound
// (docs/physics_coupling.md, "How near the rubber comes to inverting").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "small_mill_case.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/exchange/liner_coupler.h"
#include "tumbler/structure/explicit/explicit_liner_measures.h"
#include "tumbler/structure/liner_model.h"

namespace tumbler::coupling {
namespace {

using namespace cases;
using namespace exchange;
using charge::Vec3;
namespace fs = std::filesystem;

/// The embedded default with the liner deformable and lifter 0 at the bottom of the mill.
std::string default_deformable_case(const test::TestWorkDir& dir) {
  return default_case_text() + R"(
subsection Coupling
  set Liner = deformable
end
subsection Liner
  set First lifter angle = 90
end
subsection Output
  set Directory = )" +
         dir.file("out") + "\nend\n";
}

struct Impact {
  double peak_force = 0;    ///< largest force of one exchange on the liner [N]
  double contact_time = 0;  ///< [s]
  double smallest_volume_ratio = 1;
  double rebound_speed = 0;  ///< [m/s]
  bool inverted = false;
};

/// A ball of the charge: diameter, centre and velocity (shell frame = inertial frame here).
struct Ball {
  double d;
  Vec3 x, v;
};

/// Balls released against lifter 0, the mill at rest, no gravity; run until the first ball
/// leaves the rubber (or a cell inverts).
Impact strike_lifter(const Case& c, const std::vector<Ball>& balls) {
  LinerCoupler coupler(c);
  const meshes::SurfaceMesh wall = coupler.charge_wall();
  MillModel m = build_mill_model(c.mill, &wall);
  m.setup.record_vertex_impulse = true;
  coupler.apply(coupler.plan_exchange(m), m);
  charge::ChargeSetup& s = m.setup;
  s.position.clear();
  s.velocity.clear();
  s.spin.clear();
  s.radius.clear();
  s.density.clear();
  s.material.clear();
  for (const Ball& b : balls) {
    s.position.push_back(b.x);
    s.velocity.push_back(b.v);
    s.spin.push_back(Vec3{0, 0, 0});
    s.radius.push_back(charge::real(0.5 * b.d));
    s.density.push_back(7800);
    s.material.push_back(0);
  }
  s.gravity = Vec3{0, 0, 0};
  auto solver = charge::make_charge_solver(s, charge::Backend::cpu);
  const double dt_s = coupler.plan().structure_time_step;
  Impact out;
  int touching = 0;
  for (int e = 0; e < 5000; ++e) {
    try {
      coupler.exchange(*solver, 0.0, 0.0);
    } catch (const structure::InvertedElementError&) {
      out.inverted = true;
      out.smallest_volume_ratio = 0;
      return out;
    }
    const auto j = coupler.last_exchange().given_by_charge;
    const double f = std::hypot(j[0], j[1], j[2]) / dt_s;
    if (f > 0) {
      ++touching;
      out.peak_force = std::max(out.peak_force, f);
      out.smallest_volume_ratio = std::min(
          out.smallest_volume_ratio, coupler.measures().stress_summary().smallest_volume_ratio);
    }
    const Vec3 vel = solver->snapshot().velocity[0];
    if (touching > 0 && f == 0 && vel.y > 0) {
      out.rebound_speed = vel.y;
      break;
    }
  }
  out.contact_time = touching * dt_s;
  return out;
}

/// One ball of diameter d 1 mm above the top of lifter 0 (at the bottom) at x across the
/// lifter, axial position z, falling at v.
Ball falling_on_top(const Case& c, double d, double x, double z, double v) {
  const double top = c.mill.profile.liner_radius - c.mill.profile.lifter_height;
  return Ball{d, Vec3{charge::real(x), charge::real(-(top - 0.5 * d - 0.001)), charge::real(z)},
              Vec3{0, charge::real(-v), 0}};
}

/// Prints one impact and checks what holds for every one: the rubber does not invert and keeps
/// a margin, the ball touched and left slower than it came (the contact and the rubber take
/// energy, none is made).
void report_and_check(const char* what, double v, const Impact& i) {
  std::printf("  %-56s peak %5.0f N, contact %.2f ms, min det F %.3f, rebound %.2f m/s%s\n", what,
              i.peak_force, 1e3 * i.contact_time, i.smallest_volume_ratio, i.rebound_speed,
              i.inverted ? " INVERTED" : "");
  EXPECT_FALSE(i.inverted) << what;
  EXPECT_GT(i.smallest_volume_ratio, 0.5) << what;
  EXPECT_GT(i.peak_force, 0.0) << what;
  EXPECT_GT(i.rebound_speed, 0.0) << what;
  EXPECT_LT(i.rebound_speed, v) << what;
}

// At the case's impact speed (7.2 m/s) and above: the 20 and 30 mm balls on the middle of a
// lifter top, on its corner, at the end of the slice, and a ball struck from above while it
// rests on the top.
TEST(LifterImpact, BallsOfTheDefaultAtAndAboveTheImpactSpeed) {
  const test::TestWorkDir dir;
  const Case c = test::read_text(dir, "impact", default_deformable_case(dir));
  char what[120];
  for (double v : {7.2, 10.0}) {
    for (double d : {0.020, 0.030}) {
      std::snprintf(what, sizeof what, "d %.0f mm at %.1f m/s, top centre", 1e3 * d, v);
      report_and_check(what, v, strike_lifter(c, {falling_on_top(c, d, 0, 0.05, v)}));
      std::snprintf(what, sizeof what, "d %.0f mm at %.1f m/s, top corner", 1e3 * d, v);
      report_and_check(what, v, strike_lifter(c, {falling_on_top(c, d, 0.02, 0.05, v)}));
      std::snprintf(what, sizeof what, "d %.0f mm at %.1f m/s, top centre, slice end", 1e3 * d, v);
      report_and_check(what, v, strike_lifter(c, {falling_on_top(c, d, 0, 0.002, v)}));
    }
    Ball below = falling_on_top(c, 0.030, 0, 0.05, 0.0);
    below.x.y = below.x.y - charge::real(0.001 - 1e-5);  // resting on the top
    Ball above = below;
    above.x.y = above.x.y + charge::real(0.031);
    above.v = Vec3{0, charge::real(-v), 0};
    std::snprintf(what, sizeof what, "30 mm at %.1f m/s onto a 30 mm resting on the top", v);
    report_and_check(what, v, strike_lifter(c, {below, above}));
  }
}

}  // namespace
}  // namespace tumbler::coupling
