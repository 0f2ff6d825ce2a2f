#include "tumbler/coupling/case/case_parameters.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/case_value_text.h"
#include "tumbler/coupling/case/parameter_tree.h"
#include "tumbler/meshes/gmsh_io.h"

namespace tumbler::coupling::cases {
namespace {

using detail::str;

void declare(ParameterTree& prm) {
  declare_mill(prm);
  declare_liner_profile(prm);
  declare_charge(prm);
  declare_output(prm);
  declare_liner_structure(prm);
  declare_coupling(prm);
  declare_slurry(prm);
}

/// Checks of the liner's structure parameters that need the profile.
void check_liner_structure(const MillCase& c, const LinerStructureCase& s) {
  const unsigned n = c.profile.lifter_count;
  auto lifter_range = [&](const char* parameter, unsigned k) {
    if (k >= n)
      throw CaseError(parameter, "lifter " + std::to_string(k) + " does not exist: the liner has " +
                                     std::to_string(n) + " lifters, numbered 0 to " +
                                     std::to_string(int(n) - 1));
  };
  if (n > 0) {
    for (unsigned k : s.sensor_lifters)
      lifter_range("Sensors/Lifters", k);
    lifter_range("Liner load/Lifter", s.load.lifter);
  }
  if (s.section_depth > c.profile.plate_thickness)
    throw CaseError("Sensors/Section depth", str(s.section_depth) +
                                                 " m is deeper than the plate (Liner/Plate "
                                                 "thickness = " +
                                                 str(c.profile.plate_thickness) +
                                                 " m); allowed [0, " +
                                                 str(c.profile.plate_thickness) + "]");
  if (!s.gmsh_file.empty()) {
    std::ifstream f(s.gmsh_file);
    if (!f)
      throw CaseError("Liner mesh/Gmsh file", "cannot open '" + s.gmsh_file + "'");
    // Read it once here, so that a file with a missing group or a wrong cell is a bad case
    // (exit 2, with the case line) before any work starts.
    try {
      meshes::read_gmsh(s.gmsh_file);
    } catch (const std::exception& e) {
      throw CaseError("Liner mesh/Gmsh file", e.what());
    }
    return;
  }
  try {
    meshes::check_controls(c.profile, s.mesh);
  } catch (const meshes::MeshError& e) {
    const std::string where = e.parameter() == "Length"
                                  ? std::string(s.full_length ? "Mill/Full length" : "Mill/Length")
                                  : "Liner mesh/" + e.parameter();
    throw CaseError(where, e.what());
  } catch (const meshes::ProfileError& e) {
    throw CaseError("Liner/" + e.parameter(), e.what());
  }
}

/// Checks of the slurry that need the mill and the run.
void check_slurry(const Case& k) {
  const SlurryCase& s = k.slurry;
  if (!s.enabled)
    return;
  const double reach = 2 * s.smoothing_ratio * s.particle_spacing;
  if (k.mill.periodic && k.mill.slice_length < 3 * reach)
    throw CaseError(
        "Slurry/Particle spacing",
        str(s.particle_spacing) + " m: a periodic slice of " + str(k.mill.slice_length) +
            " m holds fewer than three kernel supports 2h = " + str(reach) + " m; allowed: up to " +
            str(k.mill.slice_length / (6 * s.smoothing_ratio)) + " m");
}

Case parse(ParameterTree& prm) {
  Case k;
  MillCase& c = k.mill;
  c = pilot_mill_case();
  parse_mill(prm, c);
  parse_liner_profile(prm, c);
  parse_charge(prm, c, k.run);
  parse_output(prm, k.run);
  k.structure = parse_liner_structure(prm, c.slice_length, c.full_length);
  check_liner_structure(c, k.structure);
  k.coupling = parse_coupling(prm);
  k.slurry = parse_slurry(prm);
  check_slurry(k);
  return k;
}

}  // namespace

std::string default_case_text() {
  return R"(# Tumbler's embedded default: the pilot mill (docs/validation.md) with
# rigid liners, short and coarse (a few minutes on two cores). Every other parameter
# takes its default; `tumbler print-parameters` lists them all.
subsection Mill
  set Length = 0.1
  set Settling time = 0.3
  set Spin-up time = 0.3
  set Revolutions = 1
end
subsection Charge
  # Coarse: the 20 and 30 mm classes only, so the default run stays short.
  set Size classes = 0.020:0.5:steel, 0.030:0.5:steel
end
subsection Output
  set Directory = tumbler-output
  set Frame interval = 0.1
end
)";
}

namespace {

/// The lines (from 1) of every `set Name` inside `subsection` path "A/B/Name" in a case text.
std::vector<int> parameter_lines(const std::string& text, const std::string& parameter_path) {
  std::vector<std::string> want;
  std::stringstream sp(parameter_path);
  for (std::string part; std::getline(sp, part, '/');)
    want.push_back(part);
  if (want.empty())
    return {};
  const std::string name = want.back();
  want.pop_back();
  std::vector<std::string> at;
  std::vector<int> lines;
  std::stringstream in(text);
  int line_no = 0;
  auto trim = [](std::string x) {
    const auto hash = x.find('#');
    if (hash != std::string::npos)
      x.erase(hash);
    x.erase(0, x.find_first_not_of(" \t"));
    x.erase(x.find_last_not_of(" \t\r") + 1);
    return x;
  };
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::string t = trim(line);
    if (t.rfind("subsection ", 0) == 0) {
      at.push_back(trim(t.substr(11)));
    } else if (t == "end") {
      if (!at.empty())
        at.pop_back();
    } else if (t.rfind("set ", 0) == 0 && at == want) {
      const auto eq = t.find('=');
      if (eq != std::string::npos && trim(t.substr(4, eq - 4)) == name)
        lines.push_back(line_no);
    }
  }
  return lines;
}

}  // namespace

int find_parameter_line(const std::string& text, const std::string& parameter_path) {
  const std::vector<int> lines = parameter_lines(text, parameter_path);
  return lines.empty() ? 0 : lines.front();
}

std::string with_parameter(const std::string& text,
                           const std::string& parameter_path,
                           const std::string& value) {
  const std::vector<int> lines = parameter_lines(text, parameter_path);
  if (lines.empty())
    throw std::invalid_argument("the case text sets no " + parameter_path);
  std::stringstream in(text);
  std::string out;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (std::find(lines.begin(), lines.end(), line_no) != lines.end())
      line = line.substr(0, line.find('=') + 1) + " " + value;
    out += line + "\n";
  }
  return out;
}

std::vector<CaseInputFile> case_input_files(const Case& c) {
  std::vector<CaseInputFile> files;
  if (!c.structure.gmsh_file.empty())
    files.push_back({"Liner mesh/Gmsh file", c.structure.gmsh_file});
  if (!c.mill.extra_wall_stl.empty())
    files.push_back({"Liner/Extra walls STL", c.mill.extra_wall_stl});
  return files;
}

Case read_case(const std::string& path) {
  std::string text, source;
  if (path.empty()) {
    text = default_case_text();
    source = "embedded default";
  } else {
    std::ifstream f(path);
    if (!f)
      throw CaseInputError("cannot open the case file '" + path + "'");
    std::stringstream buffer;
    buffer << f.rdbuf();
    text = buffer.str();
    source = path;
  }
  return parse_case_text(text, source);
}

Case parse_case_text(const std::string& text, const std::string& source) {
  ParameterTree prm;
  declare(prm);
  prm.parse(text, source);  // unknown entries and refused values are CaseInputErrors
  Case k;
  try {
    k = parse(prm);
  } catch (const CaseError& e) {
    const int line = find_parameter_line(text, e.parameter());
    throw CaseInputError(source + (line ? ":" + std::to_string(line) : std::string()) + ": " +
                         e.parameter() + ": " + e.what());
  }
  k.text = text;
  k.source = source;
  return k;
}

std::string describe_parameters() {
  ParameterTree prm;
  declare(prm);
  return prm.print();
}

}  // namespace tumbler::coupling::cases
