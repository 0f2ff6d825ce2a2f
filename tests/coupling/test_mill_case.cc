// A short rotating-mill case (label `case`): the embedded default pilot-mill slice (rigid
// liner, 20/30 mm balls, J = 25%, 73% critical) for one revolution after settling and
// spin-up. Power and the charge's toe and shoulder must stay in bands set from longer
// runs of the same case: 16.3 kW, toe 72 deg, shoulder 201 deg after one revolution
// (`tumbler run`, CPU). The bands are wide enough for a one-revolution average and
// narrow enough that a sign error in torque, a wrong frame or a broken fill fails.

#include <gtest/gtest.h>

#include <filesystem>

#include "tumbler/coupling/case_parameters.h"
#include "tumbler/coupling/mill_run.h"

namespace tumbler::coupling {
namespace {

TEST(MillCase, DefaultCasePowerToeAndShoulderInBand) {
  Case c = read_case("");
  c.run.output_directory = (std::filesystem::temp_directory_path() / "tumbler_mill_case").string();
  c.run.frame_interval = 0;
  c.run.plots = false;
  c.run.backend = "cpu";
  const RunSummary s = run_mill(c, false);
  EXPECT_GT(s.mean_power_full_length_W, 12e3);
  EXPECT_LT(s.mean_power_full_length_W, 21e3);
  ASSERT_TRUE(s.toe_found);
  EXPECT_GT(s.toe_deg, 60);
  EXPECT_LT(s.toe_deg, 82);
  EXPECT_GT(s.shoulder_deg, 188);
  EXPECT_LT(s.shoulder_deg, 215);
  EXPECT_TRUE(std::filesystem::exists(s.result_file));
}

}  // namespace
}  // namespace tumbler::coupling
