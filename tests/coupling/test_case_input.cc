// Bad case files are answered before any work starts, with the parameter, the allowed
// values and the line, and leave no output behind (docs/case_files.md).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tumbler/coupling/app/mill_run.h"
#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling {
namespace {

using namespace cases;
using namespace app;

namespace fs = std::filesystem;

std::string write_case(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / "tumbler_case_input";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << body;
  return file.string();
}

std::string error_of(const std::string& file) {
  try {
    const Case c = read_case(file);
    run_mill(c, false);
  } catch (const CaseInputError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseInput, DefaultCaseParses) {
  const Case c = read_case("");
  EXPECT_EQ(c.source, "embedded default");
  EXPECT_EQ(c.mill.classes.size(), 2u);
  EXPECT_NEAR(c.mill.profile.liner_radius, 0.705, 1e-12);
}

TEST(CaseInput, UnknownParameterNamesItAndTheLine) {
  const std::string f =
      write_case("unknown.prm", "subsection Mill\n  set Diameter = 1.41\n  set Diamter = 2\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Diamter"), std::string::npos) << e;
  EXPECT_NE(e.find("3"), std::string::npos) << e;
}

TEST(CaseInput, OutOfRangeValueNamesTheRange) {
  const std::string f = write_case("range.prm", "subsection Charge\n  set Filling = 0.9\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Filling"), std::string::npos) << e;
  EXPECT_NE(e.find("0.6"), std::string::npos) << e;  // the allowed upper bound
  EXPECT_NE(e.find("Line <2>"), std::string::npos) << e;
}

TEST(CaseInput, OverlappingLiftersAreRejectedWithTheLine) {
  const std::string dir =
      (fs::temp_directory_path() / "tumbler_case_input" / "out_overlap").string();
  fs::remove_all(dir);
  const std::string f =
      write_case("overlap.prm",
                 "subsection Liner\n  set Lifter count = 12\n  set Lifter base width = 0.5\n"
                 "  set Lifter top width = 0.4\nend\nsubsection Output\n  set Directory = " +
                     dir + "\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Liner/Lifter"), std::string::npos) << e;
  EXPECT_NE(e.find("overlap"), std::string::npos) << e;
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir)) << "no output may be left behind";
}

TEST(CaseInput, BallsWiderThanTheGapAreRejected) {
  const std::string f =
      write_case("gap.prm", "subsection Charge\n  set Size classes = 0.3:1:steel\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Charge/Size classes"), std::string::npos) << e;
  EXPECT_NE(e.find("gap between lifters"), std::string::npos) << e;
}

TEST(CaseInput, FillThatDoesNotFitIsRejected) {
  const std::string f =
      write_case("fill.prm",
                 "subsection Charge\n  set Filling = 0.6\n  set Bed porosity = 0.2\n"
                 "  set Size classes = 0.03:1:steel\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Charge/Filling"), std::string::npos) << e;
  EXPECT_NE(e.find("does not fit"), std::string::npos) << e;
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
}

TEST(CaseInput, StepAboveTheStableOneGivesTheStableValue) {
  const std::string f = write_case("step.prm", "subsection Charge\n  set Time step = 1e-3\nend\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("Charge/Time step"), std::string::npos) << e;
  EXPECT_NE(e.find("stable step"), std::string::npos) << e;
}

TEST(CaseInput, ProgramExitsWithTwoOnABadCase) {
  const std::string f = write_case("bad_exit.prm", "subsection Mill\n  set Nonsense = 1\nend\n");
  const int status =
      std::system((std::string(TUMBLER_EXECUTABLE) + " run " + f + " > /dev/null 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
}  // namespace tumbler::coupling
