// A coupled run with a very stiff rubber recovers the rigid run (label `case`): 100x the shear
// modulus (and 25x the density, so that the structure's step only halves), so the rubber
// deflects a hundredth as much as the real one, and power, toe and shoulder must be the rigid
// liner's.
//
// The charge is chaotic: a run that differs from another by round-off (a power's last bit, a
// millisecond more settling) follows another trajectory, and over 3 revolutions of this small
// mill one realization's shoulder lies anywhere in about 5 deg (measured, settling 0.150 to
// 0.154 s: rigid 182.4-185.9 deg over 7 runs, stiff rubber 182.4-187.8 over 5). One run against
// another cannot then decide 2 deg. So each liner runs three realizations (settling 0.150, 0.151,
// 0.152 s), each its own ctest test so that `ctest -j` spreads them, each writing its summary;
// the comparison (VeryStiffRubberRecoversTheRigidRun, run after them) requires the stiff
// rubber's mean within 2 deg (2% for the power) of the rigid mean, plus twice the standard error
// of the difference of the two means, which the realizations' own spread estimates (with three
// realizations each, about a 90% test). Runs are the same bit for bit on any thread count
// (CpuThreadCount in test_backend_parity.cc), so the verdict is the same every time.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <string>
#include <system_error>
#include <vector>

#include "small_mill_case.h"
#include "tumbler/coupling/app/mill_run.h"

namespace tumbler::coupling {
namespace {

using namespace app;
using namespace test;

const char* const kTurning = R"(subsection Mill
  set Fraction of critical speed = 0.73
  set Settling time = 0.15
  set Spin-up time = 0.15
  set Revolutions = 3
end
subsection Output
  set Field interval = 0.005
  set Sample interval = 0.005
end
subsection Charge
  # Both runs at a step the coupled one allows without added mass (the structure's stable step
  # with the contact spring and dashpot is 2.485e-5 s here), so that the rubber is all that
  # differs.
  set Time step = 2.45e-05
end
)";

struct Realization {
  bool stiff_rubber;
  const char* settling;
  std::string name() const {
    std::string s = settling;
    s.replace(s.find('.'), 1, "_");
    return std::string(stiff_rubber ? "stiff_rubber_" : "rigid_") + s;
  }
};

const Realization kRealizations[] = {{false, "0.15"}, {false, "0.151"}, {false, "0.152"},
                                     {true, "0.15"},  {true, "0.151"},  {true, "0.152"}};

/// The realizations' runs and summaries: one folder shared by the runs and the comparison (a
/// ctest fixture), removed by the comparison when it passes.
const fs::path kRuns = fs::path(TUMBLER_TEST_WORK_DIR) / "CoupledRun.StiffRubberRealizations";

fs::path summary_file(const Realization& r) {
  return kRuns / (r.name() + ".summary");
}

class StiffRubberRealization : public ::testing::TestWithParam<Realization> {};

TEST_P(StiffRubberRealization, RunsAndRecordsItsSummary) {
  const Realization& r = GetParam();
  const std::string out = (kRuns / r.name()).string();
  std::string text = small_mill(out) + kTurning;
  if (r.stiff_rubber)
    text += "subsection Rubber\n  set Shear modulus = 1.5e8\n  set Density = 27500\nend\n";
  else
    text.replace(text.find("set Liner = deformable"), 22, "set Liner = rigid");
  text.replace(text.find("set Settling time = 0.15\n  set Spin"), 24,
               std::string("set Settling time = ") + r.settling);
  fs::remove(summary_file(r));
  const RunSummary s = run_mill(read_text(kRuns, r.name() + "_case", text), false);
  ASSERT_TRUE(s.toe_found);
  EXPECT_EQ(s.coupled, r.stiff_rubber);
  EXPECT_TRUE(fs::exists(out + "/result.h5"));
  std::ofstream(summary_file(r)) << std::scientific << std::setprecision(17)
                                 << s.mean_power_full_length_W << " " << s.toe_deg << " "
                                 << s.shoulder_deg << "\n";
}

INSTANTIATE_TEST_SUITE_P(Realizations,
                         StiffRubberRealization,
                         ::testing::ValuesIn(kRealizations),
                         [](const ::testing::TestParamInfo<Realization>& info) {
                           return info.param.name();
                         });

/// The realizations' power, toe and shoulder, as their tests recorded them.
struct Realizations {
  std::vector<std::array<double, 3>> runs;
  std::pair<double, double> mean_and_variance_of_mean(int field) const {
    double m = 0, v = 0;
    for (const auto& r : runs)
      m += r[field] / double(runs.size());
    for (const auto& r : runs)
      v += (r[field] - m) * (r[field] - m) / double(runs.size() - 1);
    return {m, v / double(runs.size())};
  }
};

TEST(CoupledRun, VeryStiffRubberRecoversTheRigidRun) {
  Realizations rigid, stiff;
  for (const Realization& r : kRealizations) {
    std::ifstream in(summary_file(r));
    std::array<double, 3> x{};
    ASSERT_TRUE(in >> x[0] >> x[1] >> x[2])
        << "no summary of " << r.name() << " (its test did not pass)";
    (r.stiff_rubber ? stiff : rigid).runs.push_back(x);
  }
  auto check = [&](const char* name, int field, bool relative) {
    const auto a = rigid.mean_and_variance_of_mean(field),
               b = stiff.mean_and_variance_of_mean(field);
    const double tolerance =
        (relative ? 0.02 * a.first : 2.0) + 2.0 * std::sqrt(a.second + b.second);
    std::printf("  %s: rigid mean %.2f (", name, a.first);
    for (const auto& x : rigid.runs)
      std::printf(" %.1f", x[field]);
    std::printf(" ), stiff rubber mean %.2f (", b.first);
    for (const auto& x : stiff.runs)
      std::printf(" %.1f", x[field]);
    std::printf(" ): difference %.2f, allowed %.2f\n", b.first - a.first, tolerance);
    EXPECT_LE(std::abs(b.first - a.first), tolerance) << name;
  };
  check("power [W]", 0, true);
  check("toe [deg]", 1, false);
  check("shoulder [deg]", 2, false);
  if (!::testing::Test::HasFailure()) {
    std::error_code ignored;
    fs::remove_all(kRuns, ignored);
  }
}

}  // namespace
}  // namespace tumbler::coupling
