// The embedded default case with the liner deformable, the first coupled run a new user tries:
// it runs to the end (one revolution in the `case` label, three in `validation`), keeps a
// margin to inverting the rubber and a stable step where it is most compressed, and its power, toe and energy balance are those of a mill.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "small_mill_case.h"
#include "tumbler/coupling/app/mill_run.h"
#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling {
namespace {

class DefaultDeformable : public ::testing::TestWithParam<int> {};

TEST_P(DefaultDeformable, RunsToTheEnd) {
  const int revolutions = GetParam();
  const test::TestWorkDir dir;
  const cases::Case c = test::read_text(
      dir, "default_deformable",
      cases::default_case_text() +
          "\nsubsection Mill\n  set Revolutions = " + std::to_string(revolutions) +
          "\nend\nsubsection Coupling\n  set Liner = deformable\nend\n"
          "subsection Output\n  set Directory = " +
          dir.file("out") + "\n  set Plots = false\n  set Frame interval = 0\nend\n");
  const app::RunSummary s = app::run_mill(c, false);
  std::printf(
      "  %d revolution(s): %.2f kW, toe %.1f deg, shoulder %.1f deg, smallest det F %.3f (step "
      "%.2f of the critical one there), energy residuals",
      revolutions, 1e-3 * s.mean_power_full_length_W, s.toe_deg, s.shoulder_deg,
      s.least_volume_ratio, s.least_volume_ratio_step_ratio);
  for (double r : s.energy_relative_residual)
    std::printf(" %.3f", r);
  std::printf("\n");
  EXPECT_TRUE(s.coupled);
  // The rubber kept away from inverting: the worst single impact on a lifter corner at 10 m/s
  // reaches 0.55 (test_lifter_impact).
  EXPECT_GT(s.least_volume_ratio, 0.3);
  // Where the rubber was most compressed, the structure's step stayed stable for the stiffened
  // cells (the check runs once det F falls below 0.9, which every run of this case reaches).
  EXPECT_GT(s.least_volume_ratio_step_ratio, 0.0);
  EXPECT_LT(s.least_volume_ratio_step_ratio, 1.0);
  // The pilot slice's power and charge (docs/validation.md: the rigid default gives 16.3 kW,
  // toe 72, shoulder 202; a deformable liner takes a little power of its own).
  EXPECT_GT(s.mean_power_full_length_W, 12e3);
  EXPECT_LT(s.mean_power_full_length_W, 20e3);
  EXPECT_TRUE(s.toe_found);
  EXPECT_GT(s.toe_deg, 50.0);
  EXPECT_LT(s.toe_deg, 90.0);
  for (double r : s.energy_relative_residual)
    EXPECT_LT(std::abs(r), 0.1);
  // Every lifter is a sensor lifter: each turns `revolutions` times at full speed, which holds
  // revolutions - 1 or revolutions complete passages of it.
  const signal::RecordFeatures& all = s.passage_features;
  EXPECT_GE(all.passages, 12 * (revolutions - 1));
  EXPECT_LE(all.passages, 12 * revolutions);
  if (revolutions >= 3) {
    EXPECT_GE(all.toe.count, all.passages / 2);
    EXPECT_GT(all.toe.mean, 50.0);
    EXPECT_LT(all.toe.mean, 90.0);
    EXPECT_GT(all.toe.spread, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Revolutions,
                         DefaultDeformable,
                         ::testing::Values(1, 3),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "_revolutions";
                         });

}  // namespace
}  // namespace tumbler::coupling
