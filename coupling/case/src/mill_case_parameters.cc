#include <cctype>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/case_value_text.h"
#include "tumbler/coupling/case/mill_case.h"
#include "tumbler/coupling/case/parameter_tree.h"
#include "tumbler/coupling/case/run_options.h"

namespace tumbler::coupling::cases {
namespace {

using detail::str;
using patterns::Anything;
using patterns::Double;
using patterns::Integer;
using patterns::Selection;

const char* pair_sections[] = {"Ball-ball", "Ball-rock", "Rock-rock", "Ball-liner", "Rock-liner"};

std::vector<ChargeSizeClass> parse_classes(const std::string& s) {
  std::vector<ChargeSizeClass> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::stringstream f(item);
    std::string a, b, c;
    if (!std::getline(f, a, ':') || !std::getline(f, b, ':') || !std::getline(f, c))
      throw CaseError("Charge/Size classes",
                      "'" + item + "' is not diameter:mass fraction:material");
    auto trim = [](std::string x) {
      x.erase(0, x.find_first_not_of(" \t"));
      x.erase(x.find_last_not_of(" \t") + 1);
      return x;
    };
    try {
      out.push_back({std::stod(a), std::stod(b), trim(c)});
    } catch (const std::exception&) {
      throw CaseError("Charge/Size classes",
                      "'" + item + "': diameter and fraction must be numbers");
    }
  }
  return out;
}

}  // namespace

void declare_mill(ParameterTree& prm) {
  const MillCase d = pilot_mill_case();
  prm.enter_subsection("Mill");
  prm.declare_entry("Diameter", str(2 * d.profile.liner_radius), Double(0.05, 20),
                    "Internal diameter at the face of the liner plates [m].");
  prm.declare_entry("Length", str(d.slice_length), Double(1e-3, 50),
                    "Simulated length along the axis [m].");
  prm.declare_entry("Full length", str(d.full_length), Double(1e-3, 50),
                    "Length of the real mill; power is also reported scaled to it [m].");
  prm.declare_entry("Axial boundary", "periodic", Selection("periodic|end walls"),
                    "periodic: a slice of a long mill; end walls: flat walls at both ends.");
  prm.declare_entry("Fraction of critical speed", str(d.fraction_of_critical), Double(0, 2),
                    "Mill speed over N_c = 42.3/sqrt(D - d) rpm, d the mass-mean ball diameter.");
  prm.declare_entry("Settling time", str(d.settling_time), Double(0, 100),
                    "Time at rest before spin-up [s].");
  prm.declare_entry("Spin-up time", str(d.spin_up_time), Double(0, 100),
                    "Linear ramp to full speed [s].");
  prm.declare_entry("Revolutions", str(d.revolutions), Double(0, 1e5),
                    "Revolutions at full speed.");
  prm.leave_subsection();
}

void parse_mill(ParameterTree& prm, MillCase& c) {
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
}

void declare_liner_profile(ParameterTree& prm) {
  const MillCase d = pilot_mill_case();
  prm.enter_subsection("Liner");
  const meshes::LinerProfile& p = d.profile;
  prm.declare_entry("Plate thickness", str(p.plate_thickness), Double(1e-4, 1), "[m]");
  prm.declare_entry("Lifter count", std::to_string(p.lifter_count), Integer(0, 1000),
                    "Lifters around the shell.");
  prm.declare_entry("Lifter height", str(p.lifter_height), Double(0, 5),
                    "Above the plate face [m].");
  prm.declare_entry("Lifter base width", str(p.lifter_base_width), Double(0, 5), "[m]");
  prm.declare_entry("Lifter top width", str(p.lifter_top_width), Double(0, 5), "[m]");
  prm.declare_entry("Lifter face angle", str(p.lifter_face_angle_deg), Double(0, 90),
                    "Chamfer faces from the lifter's radial centre line [deg].");
  prm.declare_entry("Lifter corner radius", str(p.lifter_corner_radius), Double(0, 1),
                    "Fillet of convex corners [m].");
  prm.declare_entry(
      "First lifter angle", str(p.first_lifter_angle_deg), Double(-360, 360),
      "Lifter 0's centre line, sensor convention (0 at 9 o'clock, growing with rotation) [deg].");
  prm.declare_entry(
      "Maximum segment length", str(p.max_segment_length), Double(1e-4, 1),
      "Longest straight piece of the liner outline the charge is filled against [m].");
  prm.declare_entry("Young's modulus", str(d.liner_youngs_modulus), Double(1e3, 1e12),
                    "Of the liner in the charge's contact law, rigid or deformable (the rubber's "
                    "own stiffness is Rubber/Shear modulus) [Pa].");
  prm.declare_entry("Poisson's ratio", str(d.liner_poisson_ratio), Double(0, 0.5), "");
  prm.declare_entry("Extra walls STL", "", Anything(),
                    "Optional STL of further rigid walls turning with the shell.");
  prm.leave_subsection();
}

void parse_liner_profile(ParameterTree& prm, MillCase& c) {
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
  if (!c.extra_wall_stl.empty() && !std::filesystem::is_regular_file(c.extra_wall_stl))
    throw CaseError("Liner/Extra walls STL",
                    "'" + c.extra_wall_stl + "' is not a file that exists");
  prm.leave_subsection();
}

void declare_charge(ParameterTree& prm) {
  const MillCase d = pilot_mill_case();
  const RunOptions r;
  prm.enter_subsection("Charge");
  prm.declare_entry("Size classes",
                    "0.010:0.3333333333:steel, 0.020:0.3333333333:steel, 0.030:0.3333333334:steel",
                    Anything(),
                    "Comma-separated diameter[m]:mass fraction:material (steel or rock).");
  prm.declare_entry("Filling", str(d.filling), Double(1e-3, 0.6),
                    "J, bulk volume fraction of the mill.");
  prm.declare_entry("Bed porosity", str(d.bed_porosity), Double(0.2, 0.7),
                    "Voids in the bulk charge.");
  prm.declare_entry("Contact law", "hertz-mindlin", Selection("hertz-mindlin|linear"),
                    "Normal law; the linear spring-dashpot uses the stiffness below.");
  prm.declare_entry("Rolling resistance", "none", Selection("none|constant torque|elastic-plastic"),
                    "");
  prm.declare_entry("Linear normal stiffness", str(d.linear_normal_stiffness), Double(1, 1e12),
                    "[N/m]");
  prm.declare_entry("Linear tangential ratio", str(d.linear_tangential_ratio), Double(0, 10),
                    "k_t/k_n.");
  prm.declare_entry("Time step", "0", Double(0, 1),
                    "0: shortest contact time / Steps per contact [s].");
  prm.declare_entry("Steps per contact", str(d.steps_per_contact), Double(10, 1000),
                    "For the automatic step.");
  prm.declare_entry("Impact speed", "0", Double(0, 1000),
                    "Speed for contact times; 0: shell speed + sqrt(2 g D) [m/s].");
  prm.declare_entry("Skin", str(d.skin_fraction), Double(0.01, 2),
                    "Verlet skin over the smallest diameter (at most Largest skin).");
  prm.declare_entry("Largest skin", str(d.largest_skin), Double(1e-5, 1),
                    "Largest Verlet skin [m]: at mill speeds a longer one costs more in list "
                    "length than it saves in rebuilds.");
  prm.declare_entry("Backend", r.backend, Selection("auto|cpu|cuda"),
                    "auto: CUDA when a device exists.");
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
}

void parse_charge(ParameterTree& prm, MillCase& c, RunOptions& run) {
  prm.enter_subsection("Charge");
  c.classes = parse_classes(prm.get("Size classes"));
  c.filling = prm.get_double("Filling");
  c.bed_porosity = prm.get_double("Bed porosity");
  c.model.normal = prm.get("Contact law") == "linear"
                       ? charge::NormalContactModel::linear_spring_dashpot
                       : charge::NormalContactModel::hertz_mindlin;
  const std::string rolling = prm.get("Rolling resistance");
  c.model.rolling = rolling == "constant torque"   ? charge::RollingResistanceModel::constant_torque
                    : rolling == "elastic-plastic" ? charge::RollingResistanceModel::elastic_plastic
                                                   : charge::RollingResistanceModel::none;
  c.linear_normal_stiffness = prm.get_double("Linear normal stiffness");
  c.linear_tangential_ratio = prm.get_double("Linear tangential ratio");
  c.time_step = prm.get_double("Time step");
  c.steps_per_contact = prm.get_double("Steps per contact");
  c.impact_speed = prm.get_double("Impact speed");
  c.skin_fraction = prm.get_double("Skin");
  c.largest_skin = prm.get_double("Largest skin");
  run.backend = prm.get("Backend");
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
}

}  // namespace tumbler::coupling::cases
