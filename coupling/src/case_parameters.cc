#include "tumbler/coupling/case_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "case_value_text.h"
#include "tumbler/coupling/case_error.h"
#include "tumbler/meshes/gmsh_io.h"

namespace tumbler::coupling {
namespace {

using detail::str;
using dealii::ParameterHandler;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;
using Anything = dealii::Patterns::Anything;

const char* pair_sections[] = {"Ball-ball", "Ball-rock", "Rock-rock", "Ball-liner", "Rock-liner"};

void declare(ParameterHandler& prm) {
  const MillCase d = pilot_mill_case();
  const RunOptions r;
  prm.enter_subsection("Mill");
  prm.declare_entry("Diameter", str(2 * d.profile.liner_radius), Double(0.05, 20),
                    "Internal diameter at the face of the liner plates [m].");
  prm.declare_entry("Length", str(d.slice_length), Double(1e-3, 50), "Simulated length along the axis [m].");
  prm.declare_entry("Full length", str(d.full_length), Double(1e-3, 50),
                    "Length of the real mill; power is also reported scaled to it [m].");
  prm.declare_entry("Axial boundary", "periodic", Selection("periodic|end walls"),
                    "periodic: a slice of a long mill; end walls: flat walls at both ends.");
  prm.declare_entry("Fraction of critical speed", str(d.fraction_of_critical), Double(0, 2),
                    "Mill speed over N_c = 42.3/sqrt(D - d) rpm, d the mass-mean ball diameter.");
  prm.declare_entry("Settling time", str(d.settling_time), Double(0, 100), "Time at rest before spin-up [s].");
  prm.declare_entry("Spin-up time", str(d.spin_up_time), Double(0, 100), "Linear ramp to full speed [s].");
  prm.declare_entry("Revolutions", str(d.revolutions), Double(0, 1e5), "Revolutions at full speed.");
  prm.leave_subsection();

  prm.enter_subsection("Liner");
  const meshes::LinerProfile& p = d.profile;
  prm.declare_entry("Plate thickness", str(p.plate_thickness), Double(1e-4, 1), "[m]");
  prm.declare_entry("Lifter count", std::to_string(p.lifter_count), Integer(0, 1000), "Lifters around the shell.");
  prm.declare_entry("Lifter height", str(p.lifter_height), Double(0, 5), "Above the plate face [m].");
  prm.declare_entry("Lifter base width", str(p.lifter_base_width), Double(0, 5), "[m]");
  prm.declare_entry("Lifter top width", str(p.lifter_top_width), Double(0, 5), "[m]");
  prm.declare_entry("Lifter face angle", str(p.lifter_face_angle_deg), Double(0, 90),
                    "Chamfer faces from the lifter's radial centre line [deg].");
  prm.declare_entry("Lifter corner radius", str(p.lifter_corner_radius), Double(0, 1), "Fillet of convex corners [m].");
  prm.declare_entry("First lifter angle", str(p.first_lifter_angle_deg), Double(-360, 360),
                    "Lifter 0's centre line, sensor convention (0 at 9 o'clock, growing with rotation) [deg].");
  prm.declare_entry("Maximum segment length", str(p.max_segment_length), Double(1e-4, 1),
                    "Longest straight piece of the liner outline the charge is filled against [m].");
  prm.declare_entry("Young's modulus", str(d.liner_youngs_modulus), Double(1e3, 1e12),
                    "Of the liner in the charge's contact law, rigid or deformable (the rubber's own stiffness is Rubber/Shear modulus) [Pa].");
  prm.declare_entry("Poisson's ratio", str(d.liner_poisson_ratio), Double(0, 0.5), "");
  prm.declare_entry("Extra walls STL", "", Anything(), "Optional STL of further rigid walls turning with the shell.");
  prm.leave_subsection();

  prm.enter_subsection("Charge");
  prm.declare_entry("Size classes", "0.010:0.3333333333:steel, 0.020:0.3333333333:steel, 0.030:0.3333333334:steel",
                    Anything(), "Comma-separated diameter[m]:mass fraction:material (steel or rock).");
  prm.declare_entry("Filling", str(d.filling), Double(1e-3, 0.6), "J, bulk volume fraction of the mill.");
  prm.declare_entry("Bed porosity", str(d.bed_porosity), Double(0.2, 0.7), "Voids in the bulk charge.");
  prm.declare_entry("Contact law", "hertz-mindlin", Selection("hertz-mindlin|linear"),
                    "Normal law; the linear spring-dashpot uses the stiffness below.");
  prm.declare_entry("Rolling resistance", "none", Selection("none|constant torque|elastic-plastic"), "");
  prm.declare_entry("Linear normal stiffness", str(d.linear_normal_stiffness), Double(1, 1e12), "[N/m]");
  prm.declare_entry("Linear tangential ratio", str(d.linear_tangential_ratio), Double(0, 10), "k_t/k_n.");
  prm.declare_entry("Time step", "0", Double(0, 1), "0: shortest contact time / Steps per contact [s].");
  prm.declare_entry("Steps per contact", str(d.steps_per_contact), Double(10, 1000), "For the automatic step.");
  prm.declare_entry("Impact speed", "0", Double(0, 1000),
                    "Speed for contact times; 0: shell speed + sqrt(2 g D) [m/s].");
  prm.declare_entry("Skin", str(d.skin_fraction), Double(0.01, 2), "Verlet skin over the smallest diameter.");
  prm.declare_entry("Backend", r.backend, Selection("auto|cpu|cuda"), "auto: CUDA when a device exists.");
  prm.declare_entry("Seed", "1", Integer(0), "Random seed of the fill.");
  for (const char* name : {"Steel", "Rock"}) {
    prm.enter_subsection(name);
    const bool steel = std::string(name) == "Steel";
    prm.declare_entry("Density", steel ? "7800" : "2700", Double(100, 30000), "[kg/m^3]");
    prm.declare_entry("Young's modulus", "1e8", Double(1e3, 1e12),
                      "Reduced, as mill DEM does, to keep the step practical [Pa].");
    prm.declare_entry("Poisson's ratio", steel ? "0.3" : "0.25", Double(0, 0.5), "");
    prm.leave_subsection();
  }
  for (const char* name : pair_sections) {
    prm.enter_subsection(name);
    const bool liner = std::string(name).find("liner") != std::string::npos;
    prm.declare_entry("Restitution", "0.5", Double(0.01, 1), "");
    prm.declare_entry("Friction", liner ? "0.9" : "0.5", Double(0, 10), "");
    prm.declare_entry("Rolling friction", "0", Double(0, 1), "");
    prm.leave_subsection();
  }
  prm.leave_subsection();

  prm.enter_subsection("Output");
  prm.declare_entry("Directory", r.output_directory, Anything(), "Created if missing.");
  prm.declare_entry("Sample interval", str(r.sample_interval), Double(1e-6, 100), "Torque and power [s].");
  prm.declare_entry("Field interval", str(r.field_interval), Double(1e-6, 100), "Polar-grid averaging [s].");
  prm.declare_entry("Frame interval", str(r.frame_interval), Double(0, 1e6), "ParaView frames [s]; 0: none.");
  prm.declare_entry("Radial bins", std::to_string(r.radial_bins), Integer(2, 1000), "");
  prm.declare_entry("Angular bins", std::to_string(r.angular_bins), Integer(8, 3600), "");
  prm.declare_entry("Useful impact energy", str(r.useful_impact_energy), Double(0, 1e6), "[J]");
  prm.declare_entry("Plots", "true", Bool(), "PNG plots from the HDF5 file (needs /usr/bin/python3).");
  prm.leave_subsection();
  declare_liner_structure(prm);
  declare_coupling(prm);
}

std::vector<ChargeSizeClass> parse_classes(const std::string& s) {
  std::vector<ChargeSizeClass> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::stringstream f(item);
    std::string a, b, c;
    if (!std::getline(f, a, ':') || !std::getline(f, b, ':') || !std::getline(f, c))
      throw CaseError("Charge/Size classes", "'" + item + "' is not diameter:mass fraction:material");
    auto trim = [](std::string x) {
      x.erase(0, x.find_first_not_of(" \t"));
      x.erase(x.find_last_not_of(" \t") + 1);
      return x;
    };
    try {
      out.push_back({std::stod(a), std::stod(b), trim(c)});
    } catch (const std::exception&) {
      throw CaseError("Charge/Size classes", "'" + item + "': diameter and fraction must be numbers");
    }
  }
  return out;
}

/// Checks of the liner's structure parameters that need the profile.
void check_liner_structure(const MillCase& c, const LinerStructureCase& s) {
  const unsigned n = c.profile.lifter_count;
  auto lifter_range = [&](const char* parameter, unsigned k) {
    if (k >= n)
      throw CaseError(parameter, "lifter " + std::to_string(k) + " does not exist: the liner has " +
                                     std::to_string(n) + " lifters, numbered 0 to " + std::to_string(int(n) - 1));
  };
  if (n > 0) {
    for (unsigned k : s.sensor_lifters)
      lifter_range("Sensors/Lifters", k);
    lifter_range("Liner load/Lifter", s.load.lifter);
  }
  if (s.section_depth > c.profile.plate_thickness)
    throw CaseError("Sensors/Section depth", str(s.section_depth) + " m is deeper than the plate (Liner/Plate "
                                             "thickness = " + str(c.profile.plate_thickness) + " m); allowed [0, " +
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
    const std::string where = e.parameter() == "Length" ? std::string(s.full_length ? "Mill/Full length" : "Mill/Length")
                                                        : "Liner mesh/" + e.parameter();
    throw CaseError(where, e.what());
  } catch (const meshes::ProfileError& e) {
    throw CaseError("Liner/" + e.parameter(), e.what());
  }
}

Case parse(ParameterHandler& prm) {
  Case k;
  MillCase& c = k.mill;
  c = pilot_mill_case();
  prm.enter_subsection("Mill");
  c.profile.liner_radius = prm.get_double("Diameter") / 2;
  c.slice_length = prm.get_double("Length");
  c.full_length = prm.get_double("Full length");
  c.periodic = prm.get("Axial boundary") == "periodic";
  c.fraction_of_critical = prm.get_double("Fraction of critical speed");
  c.settling_time = prm.get_double("Settling time");
  c.spin_up_time = prm.get_double("Spin-up time");
  c.revolutions = prm.get_double("Revolutions");
  prm.leave_subsection();
  prm.enter_subsection("Liner");
  meshes::LinerProfile& p = c.profile;
  p.plate_thickness = prm.get_double("Plate thickness");
  p.lifter_count = unsigned(prm.get_integer("Lifter count"));
  p.lifter_height = prm.get_double("Lifter height");
  p.lifter_base_width = prm.get_double("Lifter base width");
  p.lifter_top_width = prm.get_double("Lifter top width");
  p.lifter_face_angle_deg = prm.get_double("Lifter face angle");
  p.lifter_corner_radius = prm.get_double("Lifter corner radius");
  p.first_lifter_angle_deg = prm.get_double("First lifter angle");
  p.max_segment_length = prm.get_double("Maximum segment length");
  c.liner_youngs_modulus = prm.get_double("Young's modulus");
  c.liner_poisson_ratio = prm.get_double("Poisson's ratio");
  c.extra_wall_stl = prm.get("Extra walls STL");
  prm.leave_subsection();
  prm.enter_subsection("Charge");
  c.classes = parse_classes(prm.get("Size classes"));
  c.filling = prm.get_double("Filling");
  c.bed_porosity = prm.get_double("Bed porosity");
  c.model.normal = prm.get("Contact law") == "linear" ? charge::NormalContactModel::linear_spring_dashpot
                                                     : charge::NormalContactModel::hertz_mindlin;
  const std::string rolling = prm.get("Rolling resistance");
  c.model.rolling = rolling == "constant torque" ? charge::RollingResistanceModel::constant_torque
                    : rolling == "elastic-plastic" ? charge::RollingResistanceModel::elastic_plastic
                                                   : charge::RollingResistanceModel::none;
  c.linear_normal_stiffness = prm.get_double("Linear normal stiffness");
  c.linear_tangential_ratio = prm.get_double("Linear tangential ratio");
  c.time_step = prm.get_double("Time step");
  c.steps_per_contact = prm.get_double("Steps per contact");
  c.impact_speed = prm.get_double("Impact speed");
  c.skin_fraction = prm.get_double("Skin");
  k.run.backend = prm.get("Backend");
  c.seed = unsigned(prm.get_integer("Seed"));
  c.materials.clear();
  for (const char* name : {"Steel", "Rock"}) {
    prm.enter_subsection(name);
    std::string lower = name;
    lower[0] = char(std::tolower(lower[0]));
    c.materials.push_back({lower, prm.get_double("Density"), prm.get_double("Young's modulus"),
                           prm.get_double("Poisson's ratio")});
    prm.leave_subsection();
  }
  // Materials: 0 steel, 1 rock, 2 liner.
  const int index[5][2] = {{0, 0}, {0, 1}, {1, 1}, {0, 2}, {1, 2}};
  c.interactions.assign(9, charge::PairInteraction{});
  for (int s = 0; s < 5; ++s) {
    prm.enter_subsection(pair_sections[s]);
    const charge::PairInteraction q{prm.get_double("Restitution"), prm.get_double("Friction"),
                                    prm.get_double("Rolling friction")};
    c.interactions[index[s][0] * 3 + index[s][1]] = q;
    c.interactions[index[s][1] * 3 + index[s][0]] = q;
    prm.leave_subsection();
  }
  // The liner-liner pair never touches; give it the ball-liner values.
  c.interactions[8] = c.interactions[2];
  prm.leave_subsection();
  prm.enter_subsection("Output");
  RunOptions& r = k.run;
  r.output_directory = prm.get("Directory");
  r.sample_interval = prm.get_double("Sample interval");
  r.field_interval = prm.get_double("Field interval");
  r.frame_interval = prm.get_double("Frame interval");
  r.radial_bins = prm.get_integer("Radial bins");
  r.angular_bins = prm.get_integer("Angular bins");
  r.useful_impact_energy = prm.get_double("Useful impact energy");
  r.plots = prm.get_bool("Plots");
  prm.leave_subsection();
  k.structure = parse_liner_structure(prm, c.slice_length, c.full_length);
  check_liner_structure(c, k.structure);
  k.coupling = parse_coupling(prm);
  return k;
}

}  // namespace

std::string default_case_text() {
  return R"(# Tumbler's embedded default: the pilot mill of shared/reference/pilot_mill.md with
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

int find_parameter_line(const std::string& text, const std::string& parameter_path) {
  std::vector<std::string> want;
  std::stringstream sp(parameter_path);
  for (std::string part; std::getline(sp, part, '/');) want.push_back(part);
  if (want.empty()) return 0;
  const std::string name = want.back();
  want.pop_back();
  std::vector<std::string> at;
  std::stringstream in(text);
  int line_no = 0;
  auto trim = [](std::string x) {
    const auto hash = x.find('#');
    if (hash != std::string::npos) x.erase(hash);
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
      if (!at.empty()) at.pop_back();
    } else if (t.rfind("set ", 0) == 0 && at == want) {
      const auto eq = t.find('=');
      if (eq != std::string::npos && trim(t.substr(4, eq - 4)) == name) return line_no;
    }
  }
  return 0;
}

Case read_case(const std::string& path) {
  ParameterHandler prm;
  declare(prm);
  std::string text, source;
  if (path.empty()) {
    text = default_case_text();
    source = "embedded default";
  } else {
    std::ifstream f(path);
    if (!f) throw CaseInputError("cannot open the case file '" + path + "'");
    std::stringstream buffer;
    buffer << f.rdbuf();
    text = buffer.str();
    source = path;
  }
  try {
    std::istringstream in(text);
    prm.parse_input(in, source, "", false);  // unknown entries are errors
  } catch (const dealii::ExceptionBase& e) {
    std::ostringstream msg;
    e.print_info(msg);
    std::string m = msg.str();
    while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
    while (!m.empty() && (m.front() == '\n' || m.front() == ' ')) m.erase(0, 1);
    throw CaseInputError(source + ": " + m);
  }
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
  ParameterHandler prm;
  declare(prm);
  std::ostringstream out;
  prm.print_parameters(out, ParameterHandler::OutputStyle::PRM);
  return out.str();
}

}  // namespace tumbler::coupling
