// Sensor signals: the DAQ chain (the Butterworth anti-alias filter against its closed-form
// magnitude, noise, ADC, units, trigger), the record format (round trip, a measured record's
// three ways of giving the angle, malformed files named by line), and the comparison: a record
// transformed by a known gain, offset, angle shift and noise is compared back and the
// transformation recovered.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "synthetic_signature.h"
#include "test_work_dir.h"
#include "tumbler/coupling/signal/daq_chain.h"
#include "tumbler/coupling/signal/result_sensors.h"
#include "tumbler/coupling/signal/signal_compare.h"
#include "tumbler/coupling/signal/signal_record.h"
#include "tumbler/coupling/signal/signal_units.h"
#include "tumbler/meshes/angle_convention.h"

namespace tumbler::coupling::signal {
namespace {

using meshes::kPi;

/// The amplitude a sine of `f` keeps through the filter, over its last cycles (start-up over).
double amplitude_after(const std::vector<Biquad>& sections, double f, double rate) {
  std::vector<double> x;
  const int n = int(40 * rate / f);
  for (int i = 0; i < n; ++i)
    x.push_back(std::sin(2 * kPi * f * i / rate));
  const std::vector<double> y = filter(sections, x);
  double peak = 0;
  for (int i = n / 2; i < n; ++i)
    peak = std::max(peak, std::abs(y[i]));
  return peak;
}

TEST(Butterworth, MagnitudeFollowsTheClosedForm) {
  const double rate = 8000, fc = 100;
  for (int order : {2, 4, 8}) {
    const std::vector<Biquad> lp = butterworth_lowpass(order, fc, rate);
    ASSERT_EQ(lp.size(), std::size_t(order / 2));
    for (double f : {10.0, 50.0, 100.0, 150.0, 200.0}) {
      const double expected = 1.0 / std::sqrt(1.0 + std::pow(f / fc, 2 * order));
      // The bilinear transform is exact at the pre-warped cutoff and off by (f / rate)^2 away.
      EXPECT_NEAR(amplitude_after(lp, f, rate), expected, 0.01 + 0.02 * expected)
          << "order " << order << " at " << f << " Hz";
    }
    // Unit DC gain, and a constant input passes unchanged from the first sample (at rest there).
    const std::vector<double> y = filter(lp, std::vector<double>(200, 3.25));
    for (double v : y)
      EXPECT_NEAR(v, 3.25, 1e-12);
  }
  EXPECT_THROW(butterworth_lowpass(3, fc, rate), std::invalid_argument);
  EXPECT_THROW(butterworth_lowpass(4, 4000, rate), std::invalid_argument);
}

/// A field at constant speed: `revolutions` turns at `rpm`, sampled `per_degree` times a degree,
/// the value `of(sensor angle)` for a sensor at `at_zero` deg at shell angle 0.
template <class F>
FieldSeries turning_field(F of, double rpm, double revolutions, double per_degree, double at_zero) {
  FieldSeries f;
  const double deg_per_s = rpm * 6.0;
  const int n = int(revolutions * 360 * per_degree);
  for (int i = 0; i <= n; ++i) {
    const double shell = i / per_degree;
    f.time.push_back(shell / deg_per_s);
    f.shell_angle_deg.push_back(shell);
    f.value.push_back(of(std::fmod(at_zero + shell, 360.0)));
  }
  return f;
}

TEST(DaqChain, UnitsNoiseAdcAndTrigger) {
  const FieldSeries field =
      turning_field([](double) { return 1.5e-3; }, 26.0, 3.0, 2.0, 15.0);  // 1.5 mm
  DaqSettings s;
  s.noise_rms = 0.01;  // mm
  s.seed = 7;
  const DaqRecord r = acquire(field, Dimension::length, s);
  EXPECT_EQ(r.unit.name, "mm");
  EXPECT_NEAR(r.sample_rate_hz, 26.0 * 6.0 * 2.0, 1e-6);
  double sum = 0, ss = 0;
  for (double v : r.value) {
    sum += v;
    ss += (v - 1.5) * (v - 1.5);
  }
  EXPECT_NEAR(sum / r.value.size(), 1.5, 0.003);
  EXPECT_NEAR(std::sqrt(ss / r.value.size()), 0.01, 0.001);
  // The seed fixes the record; another seed changes it.
  EXPECT_EQ(acquire(field, Dimension::length, s).value, r.value);
  s.seed = 8;
  EXPECT_NE(acquire(field, Dimension::length, s).value, r.value);
  // Trigger: three turns of the shell, the shell angle restarting at each.
  EXPECT_EQ(r.revolution.front(), 0.0);
  EXPECT_EQ(r.revolution.back(), 2.0);  // the last sample before 3 x 360
  for (std::size_t i = 1; i < r.time.size(); ++i)
    if (r.revolution[i] == r.revolution[i - 1])
      EXPECT_GT(r.shell_angle_deg[i], r.shell_angle_deg[i - 1]);
    else
      EXPECT_LT(r.shell_angle_deg[i], 1.0);

  // A 10-bit ADC over +-1 mm: a step of 2/1024 mm, every sample clipped at the top code.
  DaqSettings adc;
  adc.adc_bits = 10;
  adc.adc_range = 1.0;
  const DaqRecord q = acquire(field, Dimension::length, adc);
  EXPECT_EQ(q.clipped, q.value.size());
  EXPECT_NEAR(q.value.front(), 511 * 2.0 / 1024, 1e-12);
  adc.adc_range = 2.0;
  const DaqRecord q2 = acquire(field, Dimension::length, adc);
  EXPECT_EQ(q2.clipped, 0u);
  EXPECT_NEAR(q2.value.front(), std::nearbyint(1.5 / (4.0 / 1024)) * 4.0 / 1024, 1e-12);

  // Volts: the gain is V per metre.
  DaqSettings volts;
  volts.units = "V";
  EXPECT_THROW(acquire(field, Dimension::length, volts), std::invalid_argument);
  volts.gain = 2000;  // 2 V/mm
  volts.gain_given = true;
  EXPECT_NEAR(acquire(field, Dimension::length, volts).value[10], 3.0, 1e-12);
}

TEST(DaqChain, BadSettingsAreNamed) {
  const FieldSeries field = turning_field([](double) { return 0.0; }, 26.0, 1.0, 2.0, 0.0);
  auto message = [&field](const DaqSettings& s, Dimension d = Dimension::length) {
    try {
      acquire(field, d, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DaqSettings s;
  s.units = "furlong";
  EXPECT_NE(message(s).find("unknown unit 'furlong'"), std::string::npos) << message(s);
  s.units = "N";
  EXPECT_NE(message(s).find("--units: 'N' is a unit of force"), std::string::npos) << message(s);
  s = {};
  s.filter_order = 3;
  EXPECT_NE(message(s).find("--filter-order"), std::string::npos);
  s = {};
  s.cutoff_hz = 1e6;
  EXPECT_NE(message(s).find("--cutoff must be in [0, "), std::string::npos) << message(s);
  s = {};
  s.adc_bits = 12;
  EXPECT_NE(message(s).find("--adc-range"), std::string::npos);
  s = {};
  s.noise_rms = -1;
  EXPECT_NE(message(s).find("--noise"), std::string::npos);
  s = {};
  s.sample_rate_hz = 1e7;  // 8e7 internal samples a second over the record's 2.3 s
  EXPECT_NE(message(s).find("--sample-rate: 1e+07 Hz over the record's"), std::string::npos)
      << message(s);
  FieldSeries backwards = field;
  backwards.time[5] = backwards.time[4];
  try {
    acquire(backwards, Dimension::length, {});
    ADD_FAILURE() << "times that do not increase were taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("times do not increase at sample 5"), std::string::npos);
  }
}

/// The synthetic signature as a deflection [m]: loaded is negative, 2 mm at the largest peak.
double deflection_at(double sensor_angle_deg) {
  static const test::SyntheticSignature sig;
  return -2e-3 * (sig.value_at(sensor_angle_deg) - sig.baseline) / sig.peak_height();
}

SignalRecord synthetic_record(double at_zero, double revolutions, double noise_mm, int seed) {
  const FieldSeries field = turning_field(deflection_at, 26.0, revolutions, 2.0, at_zero);
  DaqSettings s;
  s.noise_rms = noise_mm;
  s.seed = std::uint64_t(seed);
  ResultSensor sensor{"lifter_0/deflection", "deflection", field, at_zero, -1.0};
  return make_signal_record(sensor, {1.41, 26.0, 0.0}, acquire(field, Dimension::length, s),
                            "test");
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string read_error(const std::string& path) {
  try {
    read_signal_csv(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(SignalRecord, RoundTripKeepsHeaderAndColumns) {
  const SignalRecord r = synthetic_record(45.0, 3.0, 0.0, 1);
  const std::string path = test::test_file("lifter_0_deflection.csv");
  write_signal_csv(path, r);
  const SignalRecord back = read_signal_csv(path);
  EXPECT_EQ(back.get("format"), kSignalFormat);
  EXPECT_EQ(back.get("units"), "mm");
  EXPECT_EQ(back.number("sensor_angle_deg"), 45.0);
  EXPECT_EQ(back.number("load_sign"), -1.0);
  EXPECT_EQ(back.get("angle_zero"), kAngleZero);
  EXPECT_NE(back.get("anti_alias").find("Butterworth"), std::string::npos);
  ASSERT_EQ(back.value.size(), r.value.size());
  for (std::size_t i = 0; i < r.value.size(); i += 97) {
    EXPECT_NEAR(back.value[i], r.value[i], 1e-8 * std::abs(r.value[i]) + 1e-15);
    EXPECT_NEAR(back.sensor_angle_deg[i], r.sensor_angle_deg[i], 1e-5);
    EXPECT_EQ(back.revolution[i], r.revolution[i]);
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(SignalRecord, MeasuredAngleFromTriggerLifterAngleOrShellAngle) {
  // A speed that changes from one revolution to the next: 2 s, then 2.5 s, then 2.2 s.
  const double periods[] = {2.0, 2.5, 2.2};
  // The record starts between pulses (a pulse at its first sample has no known start).
  std::string by_trigger = "# units: V\n# sensor_angle_deg: 30\ntime_s,trigger,value\n-0.001,0,0\n";
  std::string by_lifter = "# units: mm\nlifter_angle_deg,value\n";
  double t = 0;
  char row[128];
  for (int rev = 0; rev < 3; ++rev)
    for (int k = 0; k < 360; ++k) {
      const double shell = k + 0.5;
      // The pulse rises at the sample of shell angle 0; the value is the shell angle.
      std::snprintf(row, sizeof row, "%.6f,%d,%d\n", t + periods[rev] * k / 360.0, k == 0 ? 1 : 0,
                    k);
      by_trigger += row;
      std::snprintf(row, sizeof row, "%.3f,%.6f\n", std::fmod(30 + shell, 360.0), shell);
      by_lifter += row;
      if (k == 359)
        t += periods[rev];
    }
  std::snprintf(row, sizeof row, "%.6f,1,0\n", t);  // the fourth edge
  by_trigger += row;
  const std::string a = test::test_file("trigger.csv"), b = test::test_file("lifter.csv");
  write_text(a, by_trigger);
  write_text(b, by_lifter);
  const SignalRecord r = read_signal_csv(a);
  // Samples between the first and the last edge, each at the angle its time gives.
  ASSERT_EQ(r.value.size(), 3u * 360);
  for (std::size_t i = 0; i < r.value.size(); ++i)
    ASSERT_NEAR(r.shell_angle_deg[i], r.value[i], 1e-3) << "sample " << i;
  EXPECT_NEAR(r.sensor_angle_deg[100], 30 + r.value[100], 1e-3);
  const SignalRecord l = read_signal_csv(b);
  EXPECT_EQ(l.revolution.back(), 3.0);  // the angle wrapped at 360 three times
  EXPECT_NEAR(l.sensor_angle_deg[10], 40.5, 1e-9);
}

TEST(SignalRecord, MalformedFilesAreNamedByLine) {
  const std::string f = test::test_file("bad.csv");
  auto error_of = [&f](const std::string& text) {
    write_text(f, text);
    return read_error(f);
  };
  std::string full = "# units: mm\nlifter_angle_deg,value\n";
  for (int k = 0; k < 360; ++k)
    full += std::to_string(k) + ",0.5\n";
  EXPECT_EQ(error_of(full), "no error");
  EXPECT_NE(error_of("lifter_angle_deg,value\n1,2\n").find("no '# units: ...' header"),
            std::string::npos);
  EXPECT_NE(error_of("# units: furlong\nlifter_angle_deg,value\n1,2\n").find("unknown unit"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\nlifter_angle_deg,reading\n1,2\n").find("no 'value' column"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\nlifter_angle_deg,value\n1,2\n2,3,4\n").find(":4: a row of 3"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\nlifter_angle_deg,value\n1,2\n2,nan\n").find(":4: field 2"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\nlifter_angle_deg,value\n1,2\n2,x\n").find("'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\ntime_s,value\n0,1\n1,2\n").find("no angle"), std::string::npos);
  EXPECT_NE(error_of("# units: mm\n# sensor_angle_deg: 0\ntime_s,trigger,value\n0,1,1\n1,0,2\n")
                .find("0 rising edges (> 0.5)"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\ntime_s,lifter_angle_deg,value\n0,1,1\n0,2,2\n")
                .find(":4: time does not increase"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\nlifter_angle_deg,value\n1,2\n2,3\n").find("too short"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\nshell_angle_deg,value\n1,2\n").find("sensor_angle_deg"),
            std::string::npos);
  EXPECT_NE(error_of("# units: mm\n").find("no column header"), std::string::npos);
}

TEST(Passages, OnlyCompleteTurnsAfterTheFirstOnes) {
  TurningSamples t;
  for (double a = 10; a < 3 * 360 + 200; a += 0.5) {
    t.unwrapped_angle_deg.push_back(a);
    t.value.push_back(std::floor(a / 360));
  }
  const PassageProfiles p = passage_profiles({t}, 0);
  ASSERT_EQ(p.passages.size(), 2u);  // turns 1 and 2; 0 and 3 are partial
  EXPECT_EQ(p.passages[0][100], 1.0);
  EXPECT_EQ(p.passages[1][100], 2.0);
  EXPECT_EQ(p.mean[100], 1.5);
  EXPECT_EQ(passage_profiles({t}, 1).passages.size(), 1u);
  EXPECT_EQ(passage_profiles({t, t}, 1).passages.size(), 2u);  // pooled
}

/// `record` as a measured one: value' = gain * value + offset + noise, its angle zero
/// `shift_deg` later (so its sensor angle reads shift_deg less), load sign unknown.
SignalRecord transformed(SignalRecord r,
                         double gain,
                         double offset,
                         double shift_deg,
                         double noise,
                         std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> gauss;
  for (double& v : r.value)
    v = gain * v + offset + noise * gauss(engine);
  for (double& a : r.sensor_angle_deg)
    a = std::fmod(a - shift_deg + 360.0, 360.0);
  r.set("load_sign", "");
  r.set("units", "V");
  return r;
}

TEST(Compare, RecoversAKnownGainOffsetShiftAndNoise) {
  const SignalRecord sim = synthetic_record(15.0, 8.0, 0.01, 3);
  const PassageProfiles ps = passage_profiles({turning_samples(sim)}, 0);
  for (double shift : {-12.0, 4.5, 20.0}) {
    const double gain = -0.8, offset = 0.3, noise = 0.02;  // V per mm, V; a sensor reading load +
    const SignalRecord meas = transformed(sim, gain, offset, shift, noise, 11);
    const PassageProfiles pm = passage_profiles({turning_samples(meas)}, 0);
    const Comparison c = compare_records(ps, -1.0, NAN, pm, NAN, NAN, {});
    EXPECT_NEAR(c.shift_deg, shift, 0.3) << "shift " << shift;
    EXPECT_NEAR(c.gain, 1 / gain, 0.02 * std::abs(1 / gain));
    EXPECT_NEAR(c.offset, -offset / gain, 0.02);
    EXPECT_EQ(c.measured_load_sign, 1.0);
    EXPECT_GT(c.correlation, 0.98);
    EXPECT_LT(c.rms, 0.05 * c.simulated_range);
    // Each record's features in its own angle: the measured ones read `shift` less.
    ASSERT_TRUE(c.simulated_features.of_mean.found && c.measured_features.of_mean.found);
    EXPECT_NEAR(c.measured_features.of_mean.toe_deg, c.simulated_features.of_mean.toe_deg - shift,
                1.0);
    EXPECT_NEAR(c.measured_features.of_mean.shoulder_deg,
                c.simulated_features.of_mean.shoulder_deg - shift, 1.5);
    EXPECT_GE(c.measured_features.toe.count, 6);
  }
  // The synthetic signature's own features come back (toe 65, shoulder 195, peak 105, 30 apart)
  // less the anti-alias filter's lag (about 0.5 deg here).
  const RecordFeatures f = record_features(ps, -1.0);
  EXPECT_NEAR(f.of_mean.toe_deg, 65.0, 2.0);
  EXPECT_NEAR(f.of_mean.shoulder_deg, 195.0, 2.0);
  EXPECT_NEAR(f.of_mean.largest_peak_deg, 105.0, 1.5);
  EXPECT_NEAR(f.of_mean.peak_spacing_deg, 30.0, 1.5);
  EXPECT_LT(f.toe.spread, 1.0);
}

TEST(Compare, BaselineCalibrationNeedsOneQuantity) {
  const SignalRecord sim = synthetic_record(15.0, 5.0, 0.0, 3);
  const PassageProfiles ps = passage_profiles({turning_samples(sim)}, 0);
  SignalRecord meas = sim;
  for (double& v : meas.value)
    v += 0.25;  // an offset of 0.25 mm, in m: 2.5e-4
  for (double& v : meas.value)
    v *= 1e-3;
  const PassageProfiles pm = passage_profiles({turning_samples(meas)}, 0);
  CompareOptions o;
  o.calibration = Calibration::baseline;
  const Comparison c = compare_records(ps, -1.0, 1e-3, pm, -1.0, 1.0, o);
  EXPECT_NEAR(c.gain, 1000.0, 1e-9);
  EXPECT_NEAR(c.offset, -0.25, 0.01);
  EXPECT_NEAR(c.shift_deg, 0.0, 0.1);
  EXPECT_THROW(compare_records(ps, -1.0, 1e-3, pm, -1.0, NAN, o), std::invalid_argument);
  EXPECT_THROW(calibration_named("magic"), std::invalid_argument);
}

}  // namespace
}  // namespace tumbler::coupling::signal
