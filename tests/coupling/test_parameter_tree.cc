// The case file's grammar and patterns (parameter_tree.h), and the printed reference of every
// parameter read back as a case. Plain C++: built in the lean configuration too.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "test_work_dir.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/case/parameter_tree.h"

namespace tumbler::coupling::cases {
namespace {

using namespace patterns;

TEST(CasePattern, NumbersAreWholeFiniteAndInTheirRange) {
  const Pattern p = Double(0, 0.6);
  EXPECT_TRUE(p.matches("0.25"));
  EXPECT_TRUE(p.matches(" 6e-1 "));
  EXPECT_TRUE(p.matches("0"));
  std::string why;
  EXPECT_FALSE(p.matches("0.9", &why));
  EXPECT_NE(why.find("[0, 0.6]"), std::string::npos) << why;
  EXPECT_FALSE(p.matches("0.2x", &why));
  EXPECT_NE(why.find("not a number"), std::string::npos) << why;
  EXPECT_FALSE(p.matches("", &why));
  EXPECT_FALSE(Double().matches("inf"));
  EXPECT_FALSE(Double().matches("nan"));
  EXPECT_FALSE(Double().matches("1e400"));
  EXPECT_EQ(Double(1e-3, 50).description(), "a number in [0.001, 50]");
}

TEST(CasePattern, IntegersBooleansAndSelections) {
  EXPECT_TRUE(Integer(0, 10).matches("10"));
  EXPECT_FALSE(Integer(0, 10).matches("11"));
  EXPECT_FALSE(Integer(0, 10).matches("2.5"));
  EXPECT_EQ(Integer(0).description(), "an integer in [0, inf]");
  EXPECT_TRUE(Bool().matches("false"));
  EXPECT_FALSE(Bool().matches("yes"));
  const Pattern s = Selection("rigid|deformable");
  EXPECT_TRUE(s.matches("deformable"));
  std::string why;
  EXPECT_FALSE(s.matches("soft", &why));
  EXPECT_NE(why.find("rigid|deformable"), std::string::npos) << why;
  EXPECT_TRUE(Selection("plane strain|free").matches("plane strain"));
}

TEST(CasePattern, ListsCountAndCheckEachItem) {
  const Pattern p = List(Double(-10, 10), 2, 2);
  EXPECT_TRUE(p.matches("0.04, 0.01"));
  std::string why;
  EXPECT_FALSE(p.matches("0.04", &why));
  EXPECT_NE(why.find("1 items"), std::string::npos) << why;
  EXPECT_FALSE(p.matches("0.04, 11", &why));
  EXPECT_NE(why.find("item 2"), std::string::npos) << why;
  EXPECT_TRUE(List(Double()).matches(""));
  EXPECT_TRUE(List(Double()).matches("1, 2, 3"));
}

/// A tree with a subsection of each kind of entry.
void declare(ParameterTree& t) {
  t.enter_subsection("Mill");
  t.declare_entry("Diameter", "1.41", Double(0.1, 20), "Inside the shell [m].");
  t.declare_entry("Lifter count", "12", Integer(0, 1000));
  t.enter_subsection("Shell");
  t.declare_entry("Model", "rigid", Selection("rigid|ring"));
  t.leave_subsection();
  t.leave_subsection();
  t.enter_subsection("Output");
  t.declare_entry("Plots", "true", Bool());
  t.declare_entry("Directory", "out", Anything());
  t.leave_subsection();
}

TEST(ParameterTree, ReadsValuesCommentsContinuationsAndReopenedSubsections) {
  ParameterTree t;
  declare(t);
  t.parse(
      "# a case\n"
      "subsection Mill\n"
      "  set Diameter = 2.5   # [m]\n"
      "  subsection Shell\n"
      "    set Model = \\\n"
      "       ring\n"
      "  end\n"
      "end\n"
      "subsection Mill\n"
      "  set Lifter count = 8\n"
      "  set Lifter count = 16\n"
      "end\n",
      "test.prm");
  t.enter_subsection("Mill");
  EXPECT_EQ(t.get_double("Diameter"), 2.5);
  EXPECT_EQ(t.get_integer("Lifter count"), 16);  // the last setting
  t.enter_subsection("Shell");
  EXPECT_EQ(t.get("Model"), "ring");
  t.leave_subsection();
  t.leave_subsection();
  t.enter_subsection("Output");
  EXPECT_TRUE(t.get_bool("Plots"));  // the default
  EXPECT_EQ(t.get("Directory"), "out");
  t.leave_subsection();
}

/// The message of the CaseInputError that parsing `text` throws, or "" if none.
std::string error_of(const std::string& text) {
  ParameterTree t;
  declare(t);
  try {
    t.parse(text, "bad.prm");
  } catch (const CaseInputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterTree, BadCasesNameTheFileLineParameterAndWhatIsAllowed) {
  std::string e = error_of("subsection Mill\n  set Diameter = 1.4\n  set Diamter = 2\nend\n");
  EXPECT_NE(e.find("bad.prm:3: Mill/Diamter: no such parameter"), std::string::npos) << e;
  EXPECT_NE(e.find("Diameter, Lifter count"), std::string::npos) << e;
  e = error_of("subsection Mill\n  set Diameter = 40\nend\n");
  EXPECT_NE(e.find("bad.prm:2: Mill/Diameter: 40 is outside [0.1, 20]"), std::string::npos) << e;
  e = error_of("subsection Mill\n  subsection Shell\n    set Model = soft\n  end\nend\n");
  EXPECT_NE(e.find("bad.prm:3: Mill/Shell/Model: 'soft' is not one of rigid|ring"),
            std::string::npos)
      << e;
  e = error_of("subsection Mil\nend\n");
  EXPECT_NE(e.find("bad.prm:1: no subsection 'Mil'; allowed here: Mill, Output"), std::string::npos)
      << e;
  e = error_of("subsection Mill\n  set Diameter = 1.4\n");
  EXPECT_NE(e.find("bad.prm:1: subsection 'Mill' is not closed"), std::string::npos) << e;
  e = error_of("end\n");
  EXPECT_NE(e.find("bad.prm:1: 'end' without a subsection"), std::string::npos) << e;
  e = error_of("subsection Mill\n  set Diameter 1.4\nend\n");
  EXPECT_NE(e.find("bad.prm:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("set Name = value"), std::string::npos) << e;
  e = error_of("subsection Mill\n  Diameter = 1.4\nend\n");
  EXPECT_NE(e.find("bad.prm:2: 'Diameter = 1.4' is not"), std::string::npos) << e;
  e = error_of("set Plots = true\n");
  EXPECT_NE(e.find("bad.prm:1: Plots: no such parameter; every parameter is in a subsection"),
            std::string::npos)
      << e;
}

TEST(ParameterTree, DefaultsThatTheirPatternRefusesAreAProgramFault) {
  ParameterTree t;
  t.enter_subsection("Mill");
  EXPECT_THROW(t.declare_entry("Diameter", "0", Double(0.1, 20)), std::logic_error);
  t.declare_entry("Length", "1", Double(0, 2));
  EXPECT_THROW(t.declare_entry("Length", "1", Double(0, 2)), std::logic_error);
}

TEST(ParameterTree, TheReferenceListsEveryParameterAndReadsBackAsTheDefaults) {
  ParameterTree t;
  declare(t);
  const std::string printed = t.print();
  EXPECT_NE(printed.find("subsection Mill\n  # Inside the shell [m].\n  # Allowed: a number in "
                         "[0.1, 20]\n  set Diameter     = 1.41\n"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("    # Allowed: rigid|ring\n    set Model = rigid\n"), std::string::npos)
      << printed;
  ParameterTree u;
  declare(u);
  u.parse(printed, "printed");
  u.enter_subsection("Mill");
  EXPECT_EQ(u.get("Diameter"), "1.41");
  u.leave_subsection();
}

// The whole case's reference (`tumbler print-parameters`) is itself a valid case: every default
// matches its pattern and passes the case's own checks.
TEST(CaseParameters, ThePrintedReferenceIsAValidCase) {
  const std::string file = tumbler::test::test_file("reference.prm");
  std::ofstream(file) << describe_parameters();
  const Case c = read_case(file);
  EXPECT_EQ(c.source, file);
  EXPECT_FALSE(c.mill.classes.empty());
}

}  // namespace
}  // namespace tumbler::coupling::cases
