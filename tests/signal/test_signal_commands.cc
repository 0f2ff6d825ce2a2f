// `tumbler signal` and `tumbler compare` as a user runs them: on a result file with the layout a
// coupled run writes (docs/outputs.md /sensors), then on a coupled run's own result (after the
// stiff-rubber runs, a ctest fixture). Bad input exits with 2 and names what is wrong.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "synthetic_signature.h"
#include "test_work_dir.h"
#include "tumbler/coupling/io/result_file.h"
#include "tumbler/coupling/io/result_reader.h"
#include "tumbler/coupling/io/run_results.h"
#include "tumbler/coupling/signal/signal_record.h"

namespace tumbler::coupling::signal {
namespace {

namespace fs = std::filesystem;

struct Ran {
  int code;
  std::string output;
};

Ran tumbler(const std::string& arguments) {
  const std::string log = test::test_file("command.log");
  const int status = std::system(
      (std::string(TUMBLER_EXECUTABLE) + " " + arguments + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WEXITSTATUS(status), text.str()};
}

/// A result file holding what a coupled run writes for its sensors: two lifters 180 deg apart
/// (their deflection the synthetic signature, 2 mm at the peak) over `revolutions` at 26 rpm
/// after 1 s at rest, turned `rotate_deg` along the angle.
std::string fake_result(const std::string& name,
                        double revolutions,
                        const char* status,
                        double rotate_deg = 0,
                        bool shell_sensor = false) {
  const std::string path = test::test_file(name);
  io::ResultFile f(path);
  f.set_attribute("/case", "status", std::string(status));
  f.set_attribute("/sensors", "mill_diameter_m", 1.41);
  f.set_attribute("/sensors", "speed_rpm", 26.0);
  f.set_attribute("/sensors", "full_speed_time_s", 1.0);
  const test::SyntheticSignature sig = test::SyntheticSignature().rotated(rotate_deg);
  std::vector<double> time, shell;
  for (double t = 0; t < 1.0 + revolutions * 60 / 26.0; t += 0.002) {
    time.push_back(t);
    shell.push_back(t < 1.0 ? 0.0 : (t - 1.0) * 26.0 * 6.0);
  }
  f.append("/sensors/shell_angle_deg", shell, "deg");
  for (int k = 0; k < 2; ++k) {
    const std::string g = "/sensors/lifter_" + std::to_string(6 * k);
    const double at_zero = 15 + 180 * k;
    std::vector<double> deflection;
    for (double a : shell)
      deflection.push_back(-2e-3 * (sig.value_at(std::fmod(at_zero + a, 360.0)) - sig.baseline) /
                           sig.peak_height());
    f.set_attribute(g, "sensor_angle_deg", at_zero);
    f.append(g + "/time", time, "s");
    f.append(g + "/deflection", deflection, "m");
  }
  if (shell_sensor) {
    // A shell sensor at its own cadence (5 kHz, its own shell angles), at the bottom at shell
    // angle 0: an accelerometer reading gravity once a revolution about the centripetal part, and
    // a hoop strain.
    std::vector<double> t_shell, a_shell, radial, hoop;
    for (double t = 0; t < 1.0 + revolutions * 60 / 26.0; t += 2e-4) {
      t_shell.push_back(t);
      const double a = t < 1.0 ? 0.0 : (t - 1.0) * 26.0 * 6.0;
      a_shell.push_back(a);
      radial.push_back(-7.1 + 9.81 * std::sin((90.0 + a) * M_PI / 180));
      hoop.push_back(2e-6 * std::cos(a * M_PI / 180));
    }
    f.set_attribute("/sensors/shell_0", "sensor_angle_deg", 90.0);
    f.append("/sensors/shell_0/time", t_shell, "s");
    f.append("/sensors/shell_0/shell_angle_deg", a_shell, "deg");
    f.append("/sensors/shell_0/acceleration_radial", radial, "m/s^2");
    f.append("/sensors/shell_0/hoop_strain", hoop, "1");
  }
  f.finalize();
  return path;
}

TEST(SignalCommand, WritesRecordsThatCompareBackToTheRun) {
  const std::string result = fake_result("result.h5", 6, io::kRunComplete);
  const std::string out = test::test_file("signals");
  const Ran s =
      tumbler("signal " + result + " --noise 0.005 --adc-bits 16 --adc-range 5 --out " + out);
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_NE(s.output.find("2 records"), std::string::npos) << s.output;
  for (const char* f : {"lifter_0_deflection.csv", "lifter_6_deflection.csv", "signals.h5"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const SignalRecord r = read_signal_csv(out + "/lifter_6_deflection.csv");
  EXPECT_EQ(r.get("units"), "mm");
  EXPECT_EQ(r.number("sensor_angle_deg"), 195.0);
  EXPECT_EQ(r.number("speed_rpm"), 26.0);
  EXPECT_NE(r.get("adc").find("16 bits"), std::string::npos);
  const io::ResultReader h5(out + "/signals.h5");
  EXPECT_EQ(h5.read_vector("/lifter_6/deflection/value").size(), r.value.size());
  EXPECT_EQ(h5.units("/lifter_6/deflection/value"), "mm");

  // Lifter 6's record against the run, lifter 0's and pooled: the same signature, so no shift,
  // unit gain, features within their spread.
  const std::string cmp = test::test_file("compare");
  const Ran c = tumbler("compare " + result + " " + out + "/lifter_6_deflection.csv --out " + cmp);
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_NE(c.output.find("simulated lifter_6/deflection"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("toe"), std::string::npos);
  std::printf("%s", c.output.c_str());
  EXPECT_TRUE(fs::exists(cmp + "/features.csv"));
  EXPECT_TRUE(fs::exists(cmp + "/overlay.csv"));
  const Ran p = tumbler("compare " + result + " " + out +
                        "/lifter_6_deflection.csv --pool-lifters --calibration none --out " + cmp);
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_NE(p.output.find("every lifter's deflection, 2 lifters"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("= 1 x measured"), std::string::npos) << p.output;
}

TEST(SignalCommand, RealisationsGiveTheRunToRunSpread) {
  // Two runs whose signatures stand 2 deg apart, a record of the first as the measured one.
  const std::string a = fake_result("a.h5", 5, io::kRunComplete, -1.0);
  const std::string b = fake_result("b.h5", 5, io::kRunComplete, 1.0);
  const std::string out = test::test_file("signals");
  ASSERT_EQ(tumbler("signal " + a + " --sensor lifter_0 --out " + out).code, 0);
  const std::string cmp = test::test_file("compare");
  const Ran c = tumbler("compare " + a + " " + b + " " + out + "/lifter_0_deflection.csv --out " +
                        cmp + " --sensor lifter_0");
  ASSERT_EQ(c.code, 0) << c.output;
  std::printf("%s", c.output.c_str());
  EXPECT_NE(c.output.find("2 realisations"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("over realisations"), std::string::npos) << c.output;
  // The toe of each realisation's mean 2 deg apart: a spread of sqrt(2) deg over the two.
  std::ifstream csv(cmp + "/features.csv");
  std::string line;
  bool toe = false;
  while (std::getline(csv, line))
    if (line.rfind("toe,", 0) == 0) {
      std::vector<double> v;
      std::stringstream in(line.substr(4));
      for (std::string field; std::getline(in, field, ',');)
        v.push_back(std::strtod(field.c_str(), nullptr));
      ASSERT_GE(v.size(), 7u);
      EXPECT_NEAR(v[5], std::sqrt(2.0), 0.3) << line;  // simulated_realisation_spread
      EXPECT_EQ(v[6], 2.0) << line;                    // simulated_realisations
      toe = true;
    }
  EXPECT_TRUE(toe);
}

/// The row of `feature` in a features.csv, its fields after the name.
std::vector<double> feature_row(const std::string& csv_path, const std::string& feature) {
  std::ifstream csv(csv_path);
  for (std::string line; std::getline(csv, line);)
    if (line.rfind(feature + ",", 0) == 0) {
      std::vector<double> v;
      std::stringstream in(line.substr(feature.size() + 1));
      for (std::string field; std::getline(in, field, ',');)
        v.push_back(std::strtod(field.c_str(), nullptr));
      return v;
    }
  return {};
}

TEST(SignalCommand, FeaturesAloneOfRunsAndOfRunsNotFinished) {
  // Runs 2 deg apart without a measured record: the simulated features alone, with the
  // run-to-run spread, and no comparison written.
  const std::string a = fake_result("fa.h5", 4, io::kRunComplete, -1.0);
  const std::string b = fake_result("fb.h5", 4, io::kRunComplete, 1.0);
  const std::string out = test::test_file("features");
  const Ran c = tumbler("compare " + a + " " + b + " --pool-lifters --out " + out);
  ASSERT_EQ(c.code, 0) << c.output;
  std::printf("%s", c.output.c_str());
  EXPECT_NE(c.output.find("features of simulated every lifter's deflection, 2 lifters"),
            std::string::npos)
      << c.output;
  EXPECT_NE(c.output.find("2 realisations"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(out + "/overlay.csv"));
  const std::vector<double> toe = feature_row(out + "/features.csv", "toe");
  ASSERT_EQ(toe.size(), 7u);
  EXPECT_NEAR(toe[1], toe[0], 1.5);  // the passages' mean near the mean's feature
  EXPECT_EQ(toe[3], 12.0);           // 2 runs x 2 lifters x 3 complete passages in 4 revolutions
  EXPECT_NEAR(toe[5], std::sqrt(2.0), 0.3);  // over the realisations
  EXPECT_EQ(toe[6], 2.0);

  // A run that has not finished: refused, naming --partial; read with it, also under its
  // .partial name (the default directory then beside it without .partial).
  const std::string p = fake_result("running.h5", 4, io::kRunIncomplete);
  Ran r = tumbler("compare " + p);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--partial reads the passages it recorded"), std::string::npos)
      << r.output;
  const std::string named = test::test_file("run.h5.partial");
  fs::copy_file(p, named, fs::copy_options::overwrite_existing);
  r = tumbler("compare " + named + " --partial");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("its complete passages so far"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(test::test_file("run_features") + "/features.csv"));
  r = tumbler("signal " + named + " --partial --out " + test::test_file("partial_signals"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(test::test_file("partial_signals") + "/lifter_0_deflection.csv"));
}

TEST(SignalCommand, ShellSensorsKeepTheirOwnRateAndUnits) {
  const std::string result = fake_result("result_shell.h5", 3, io::kRunComplete, 0, true);
  const std::string out = test::test_file("shell_signals");
  const Ran s = tumbler("signal " + result + " --sensor shell_0 shell_0/hoop_strain --out " + out);
  ASSERT_EQ(s.code, 0) << s.output;
  const SignalRecord a = read_signal_csv(out + "/shell_0_acceleration_radial.csv");
  const SignalRecord h = read_signal_csv(out + "/shell_0_hoop_strain.csv");
  EXPECT_EQ(a.get("units"), "m/s2");
  EXPECT_EQ(h.get("units"), "ue");
  EXPECT_NEAR(a.number("sample_rate_Hz"), 5000.0, 1.0);  // its own rate, not the lifters' 500 Hz
  // The record's sensor angle is the sensor's own: at the bottom (90 deg) at shell angle 0, and
  // the values follow it (the filter's lag aside: order 4 at 2 kHz).
  ASSERT_GT(a.value.size(), 10000u);
  for (std::size_t i = 6000; i < a.value.size(); i += 997) {
    const double expected = -7.1 + 9.81 * std::sin(a.sensor_angle_deg[i] * M_PI / 180);
    EXPECT_NEAR(a.value[i], expected, 0.05) << i;
  }
  EXPECT_NEAR(*std::max_element(h.value.begin(), h.value.end()), 2.0, 0.02);
  // A shell sensor the file does not have is named with those it has.
  const Ran bad = tumbler("signal " + result + " --sensor shell_5");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("no shell sensor 'shell_5' (it has: lifter_0, lifter_6, shell_0)"),
            std::string::npos)
      << bad.output;
}

TEST(SignalCommand, BadInputExitsWithTwoNamingIt) {
  const std::string result = fake_result("result.h5", 2, io::kRunComplete);
  Ran r = tumbler("signal " + result + " --sensor lifter_3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no sensor lifter 'lifter_3' (it has: lifter_0, lifter_6)"),
            std::string::npos)
      << r.output;
  r = tumbler("signal " + result + " --sensor lifter_0/torque");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown quantity 'torque'"), std::string::npos) << r.output;
  r = tumbler("signal " + result + " --units V");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--gain"), std::string::npos) << r.output;
  r = tumbler("signal " + test::test_file("nothing.h5"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("nothing.h5: no such file"), std::string::npos) << r.output;
  const std::string partial = fake_result("partial.h5", 2, io::kRunIncomplete);
  r = tumbler("signal " + partial);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("not complete"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(test::test_file("partial_signals")));
  std::ofstream(test::test_file("bad.csv")) << "# units: mm\nlifter_angle_deg,value\n1,2\n2,nan\n";
  r = tumbler("compare " + result + " " + test::test_file("bad.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.csv:4: field 2"), std::string::npos) << r.output;
}

#ifdef TUMBLER_COUPLED_RESULT
// A coupled run's own result: the record's sensor angle (sensor_angle_deg + shell angle) is
// the angle the run recorded for the lifter.
TEST(SignalCommand, OnACoupledRunsResult) {
  const std::string result = TUMBLER_COUPLED_RESULT;
  ASSERT_TRUE(fs::exists(result)) << result << " (the stiff-rubber run did not pass)";
  const std::string out = test::test_file("signals");
  const Ran s = tumbler("signal " + result + " --filter-order 0 --out " + out);
  ASSERT_EQ(s.code, 0) << s.output;
  const io::ResultReader h5(result);
  for (const std::string& lifter : h5.children("/sensors")) {
    if (lifter.rfind("lifter_", 0) != 0)
      continue;
    const SignalRecord r = read_signal_csv(out + "/" + lifter + "_deflection.csv");
    const std::vector<double> angle = h5.read_vector("/sensors/" + lifter + "/angle_deg");
    const std::vector<double> deflection = h5.read_vector("/sensors/" + lifter + "/deflection");
    ASSERT_GE(angle.size(), r.value.size());
    for (std::size_t i = 0; i < r.value.size(); ++i) {
      ASSERT_NEAR(std::remainder(r.sensor_angle_deg[i] - angle[i], 360.0), 0.0, 1e-3) << i;
      ASSERT_NEAR(r.value[i], 1e3 * deflection[i], 1e-9 + 1e-6 * std::abs(r.value[i])) << i;
    }
  }
}
#endif

}  // namespace
}  // namespace tumbler::coupling::signal
