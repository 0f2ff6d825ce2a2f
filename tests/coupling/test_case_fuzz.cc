// Every parameter that `tumbler print-parameters` lists, mutated to values out of range, of the
// wrong type, empty and not finite: each is either a clear error naming the parameter (and no
// file written) or accepted by design, from the list below with the reason. Nothing crashes.

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_work_dir.h"
#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling {
namespace {

namespace fs = std::filesystem;

/// A parameter as "Subsection/.../Name" and its default text, in listing order.
struct Listed {
  std::vector<std::string> path;
  std::string name, value;
  std::string full() const {
    std::string s;
    for (const std::string& p : path)
      s += p + "/";
    return s + name;
  }
};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<Listed> listed_parameters() {
  std::vector<Listed> out;
  std::vector<std::string> at;
  std::istringstream in(cases::describe_parameters());
  for (std::string line; std::getline(in, line);) {
    const std::string t = trim(line);
    if (t.rfind("subsection ", 0) == 0) {
      at.push_back(trim(t.substr(11)));
    } else if (t == "end") {
      at.pop_back();
    } else if (t.rfind("set ", 0) == 0) {
      const auto eq = t.find('=');
      out.push_back({at, trim(t.substr(4, eq - 4)), trim(t.substr(eq + 1))});
    }
  }
  return out;
}

/// The case file setting one parameter to `value`, its output in `out`.
std::string case_with(const Listed& p, const std::string& value, const std::string& out) {
  std::string text;
  for (const std::string& s : p.path)
    text += "subsection " + s + "\n";
  text += "set " + p.name + " = " + value + "\n";
  for (std::size_t i = 0; i < p.path.size(); ++i)
    text += "end\n";
  if (p.full() != "Output/Directory")
    text += "subsection Output\n  set Directory = " + out + "\nend\n";
  return text;
}

const char* const kMutations[] = {"-1e300", "1e300", "-1", "banana", "", "nan", "inf", "1e-300"};

/// The mutations accepted by design: parameters (a prefix names a group), the values, and why
/// the physics or the program allows them.
struct AcceptedByDesign {
  const char* parameter;
  std::set<std::string> values;
  const char* why;
};
const std::set<std::string> kAnyText = {"-1e300", "1e300", "-1", "banana", "nan", "inf", "1e-300"};
const AcceptedByDesign kAcceptedByDesign[] = {
    {"Output/Directory", kAnyText, "any name is a folder to create"},
    {"Liner mesh/Gmsh file", {""}, "empty: the generated mesh"},
    {"Liner/Extra walls STL", {""}, "empty: no extra walls"},
    {"Sensors/Stress points", {""}, "empty: no stress points"},
    {"Liner/First lifter angle", {"-1", "1e-300"}, "an angle, taken modulo 360 deg"},
    {"Liner load/Lifter angle", {"-1", "1e-300"}, "an angle, taken modulo 360 deg"},
    {"Liner load/Magnitude", {"-1", "1e-300"}, "the sign is the direction (a pull); any size"},
    // A positive value far below any scale the parameter has: allowed wherever the range is
    // (0, x] or [0, x] and nothing divides by it.
    {"Coupling/", {"1e-300"}, "0 means automatic; a negligible spring, dashpot or added mass"},
    {"Charge/Impact speed", {"1e-300"}, "below the shell speed the automatic speed is used"},
    {"Charge/Time step", {"1e-300"}, "any step below the automatic one is stable"},
    {"Charge/Linear tangential ratio", {"1e-300"}, "a negligible tangential spring"},
    {"Charge/Rock/Poisson's ratio", {"1e-300"}, "no lateral contraction"},
    {"Charge/Steel/Poisson's ratio", {"1e-300"}, "no lateral contraction"},
    {"Charge/Ball-", {"1e-300"}, "negligible friction, restitution or rolling friction"},
    {"Charge/Rock-", {"1e-300"}, "negligible friction, restitution or rolling friction"},
    {"Insert/Poisson's ratio", {"1e-300"}, "no lateral contraction"},
    {"Liner/Poisson's ratio", {"1e-300"}, "no lateral contraction"},
    {"Liner/Lifter corner radius", {"1e-300"}, "a sharp corner"},
    {"Liner/Lifter top width", {"1e-300"}, "a pointed lifter (a ridge)"},
    {"Liner mesh/Cap thickness", {"1e-300"}, "unused with the default Liner mesh/Steel = none"},
    {"Liner mesh/Insert", {"1e-300"}, "unused with the default Liner mesh/Steel = none"},
    {"Mill/Fraction of critical speed", {"1e-300"}, "a mill that barely turns"},
    {"Mill/Settling time", {"1e-300"}, "no settling"},
    {"Mill/Spin-up time", {"1e-300"}, "an instant start"},
    {"Mill/Revolutions", {"1e-300"}, "no revolution at full speed"},
    {"Output/Frame interval", {"1e-300"}, "frames at every sample"},
    {"Output/Checkpoint", {"1e-300"}, "a checkpoint at every power sample"},
    {"Output/Useful impact energy", {"1e-300"}, "every impact counts"},
    {"Rubber/Blatz-Ko f", {"1e-300"}, "f in [0, 1]: the foam form"},
    {"Rubber/Poisson's ratio", {"1e-300"}, "no lateral contraction"},
    {"Sensors/Section depth", {"1e-300"}, "the section at the plate surface"},
    {"Slurry/",
     {"1e-300"},
     "unused with the default Slurry/Model = none (with sph a negligible yield stress or "
     "artificial viscosity; a porosity length or sound speed that small is refused)"},
    {"Structure/Rayleigh", {"1e-300"}, "negligible damping"},
    {"Shell/Damping ratio", {"1e-300"}, "negligible damping"},
    {"Shell/Poisson's ratio", {"1e-300"}, "no lateral contraction"},
    {"Shell/Sensor positions", {"-1", "1e-300", ""}, "an angle, taken modulo 360 deg; empty: none"},
    {"Liner load/", {"1e-300"}, "a negligible load or time"},
    {"Wear/", {"1e-300"}, "a negligible wear coefficient"},
};

bool accepted_by_design(const std::string& parameter, const std::string& value) {
  for (const AcceptedByDesign& a : kAcceptedByDesign)
    if (parameter.rfind(a.parameter, 0) == 0 && a.values.count(value))
      return true;
  return false;
}

/// The message names the parameter (case aside: a combination's message names it in its text).
bool names(const std::string& message, const std::string& name) {
  auto lower = [](std::string s) {
    for (char& ch : s)
      ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return s;
  };
  return lower(message).find(lower(name)) != std::string::npos;
}

TEST(CaseFuzz, EveryParameterMutatedIsAClearErrorOrAcceptedByDesign) {
  const std::vector<Listed> params = listed_parameters();
  ASSERT_GT(params.size(), 100u);
  const std::string out = tumbler::test::test_file("out");
  int errors = 0, accepted = 0, unexpected = 0;
  std::set<std::string> accepted_lines;
  for (const Listed& p : params)
    for (const char* value : kMutations) {
      const std::string file = tumbler::test::test_file("case.prm");
      std::ofstream(file) << case_with(p, value, out);
      const std::string what = p.full() + " = '" + value + "'";
      try {
        const cases::Case c = cases::read_case(file);
        // Read: the model is built as a run would, where the remaining checks are.
        (void)cases::build_mill_model(c.mill);
        ++accepted;
        if (!accepted_by_design(p.full(), value)) {
          ++unexpected;
          ADD_FAILURE() << what
                        << " was accepted and is not in the list of values accepted by "
                           "design";
        }
        accepted_lines.insert(what);
      } catch (const cases::CaseInputError& e) {
        ++errors;
        const std::string m = e.what();
        EXPECT_TRUE(names(m, p.name)) << what << ": the error does not name it: " << m;
      } catch (const cases::CaseError& e) {
        ++errors;
        const std::string m = std::string(e.parameter()) + ": " + e.what();
        EXPECT_TRUE(names(m, p.name)) << what << ": the error does not name it: " << m;
      } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": an error that is not a case error: " << e.what();
      }
      EXPECT_FALSE(fs::exists(out)) << what << " left output behind";
      fs::remove_all(out);
    }
  std::printf("  %zu parameters x %zu values: %d clear errors, %d accepted (%d not by design)\n",
              params.size(), std::size(kMutations), errors, accepted, unexpected);
}

}  // namespace
}  // namespace tumbler::coupling
