// The energy ledger of a steady rigid run closes: in every revolution at full speed the drive
// work is the change of the charge's energy plus the contacts' dissipation, to within 0.5% of it
// at the default 20 steps per contact and 1% at 10 (measured: +0.02%, +0.05%, +0.15%; +0.34%,
// +0.57%, +0.62%). Before the contacts booked their dissipation with the step's mid-point
// velocity (contact_force.h) the same runs were short by 3.5-5.7% and 8.5-11.9% (more dissipation
// booked than the drive gave), a first-order error in the step; and before the ledger started at
// the first power sample at full speed, the first revolution counted a sample's drive work done
// before it began (+1.0% and +1.3% with the present booking).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "small_mill_case.h"
#include "tumbler/coupling/app/mill_run.h"
#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling {
namespace {

std::vector<double> ledger_residuals(const std::string& name, const std::string& extra) {
  const test::TestWorkDir dir;
  const cases::Case c =
      test::read_text(dir, name,
                      test::small_mill(dir.file("out"),
                                       "subsection Mill\n  set Fraction of critical speed = 0.75\n"
                                       "  set Spin-up time = 0.2\n  set Revolutions = 3\nend\n"
                                       "subsection Coupling\n  set Liner = rigid\nend\n" +
                                           extra));
  const app::RunSummary s = app::run_mill(c, false);
  std::printf("  %s: ledger residual per revolution:", name.c_str());
  for (double x : s.energy_relative_residual)
    std::printf(" %+.4f", x);
  std::printf("\n");
  return s.energy_relative_residual;
}

TEST(EnergyLedger, ASteadyRigidRunClosesWithinHalfAPercentEveryRevolution) {
  struct Variant {
    std::string name, extra;
    double allowed;
  };
  for (const Variant& v :
       {Variant{"steps_20", "", 0.005},
        Variant{"steps_10", "subsection Charge\n  set Steps per contact = 10\nend\n", 0.01}}) {
    const std::vector<double> r = ledger_residuals(v.name, v.extra);
    ASSERT_GE(r.size(), 3u) << v.name;
    for (std::size_t i = 0; i < r.size(); ++i)
      EXPECT_LT(std::abs(r[i]), v.allowed) << v.name << ", revolution " << i + 1;
  }
}

}  // namespace
}  // namespace tumbler::coupling
