// Ten revolutions of the rigid pilot slice (the embedded default, label validation): no
// particle lost (every power sample checks it; a lost one stops the run), the power per
// revolution steady (the first and second halves agree within their spread), the energy
// ledger steady (no revolution's residual drifts from the others'), and the memory flat.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "small_mill_case.h"
#include "tumbler/coupling/app/mill_run.h"
#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling {
namespace {

struct MeanAndError {
  double mean, standard_error;
};
MeanAndError mean_and_error(const std::vector<double>& x, std::size_t from, std::size_t to) {
  const double n = double(to - from);
  const double m = std::accumulate(x.begin() + long(from), x.begin() + long(to), 0.0) / n;
  double v = 0;
  for (std::size_t i = from; i < to; ++i)
    v += (x[i] - m) * (x[i] - m);
  return {m, std::sqrt(v / (n - 1) / n)};
}

TEST(LongRun, TenRevolutionsOfTheRigidPilotSlice) {
  const test::TestWorkDir dir;
  const cases::Case c = test::read_text(
      dir, "long_run",
      cases::default_case_text() +
          "\nsubsection Mill\n  set Revolutions = 10\nend\nsubsection Output\n  set Directory = " +
          dir.file("out") + "\n  set Plots = false\n  set Frame interval = 0\nend\n");
  const app::RunSummary s = app::run_mill(c, false);
  const std::vector<double>& p = s.revolution_power_W;
  const std::vector<double>& r = s.energy_relative_residual;
  const std::vector<double>& m = s.resident_memory_bytes;
  std::printf("  power per revolution [kW]:");
  for (double x : p)
    std::printf(" %.2f", 1e-3 * x);
  std::printf("\n  ledger residual per revolution:");
  for (double x : r)
    std::printf(" %.4f", x);
  std::printf("\n  resident memory per revolution [MB]:");
  for (double x : m)
    std::printf(" %.1f", 1e-6 * x);
  std::printf("\n");
  ASSERT_GE(p.size(), 10u);
  ASSERT_GE(r.size(), 10u);
  ASSERT_GE(m.size(), 10u);
  // From the second revolution on: revolutions 2-5 against 6-10.
  const MeanAndError a = mean_and_error(p, 1, 5), b = mean_and_error(p, 5, 10);
  EXPECT_LT(std::abs(a.mean - b.mean),
            3 * std::hypot(a.standard_error, b.standard_error) + 0.01 * b.mean)
      << "revolutions 2-5: " << a.mean << " W, 6-10: " << b.mean << " W";
  // The ledger steady: every revolution's residual within 0.5% of the drive work of the mean
  // residual of revolutions 2-10 (closing it to 0.5% itself is the fidelity work's).
  const MeanAndError e = mean_and_error(r, 1, 10);
  for (std::size_t i = 1; i < 10; ++i)
    EXPECT_LT(std::abs(r[i] - e.mean), 0.005) << "revolution " << i + 1;
  EXPECT_LT(std::abs(e.mean), 0.05);
  // Memory flat: resident memory at the end of revolution 2 and of revolution 10 within 5%.
  EXPECT_LT(std::abs(m[9] - m[1]), 0.05 * m[1])
      << "revolution 2: " << m[1] << " bytes, revolution 10: " << m[9];
}

}  // namespace
}  // namespace tumbler::coupling
