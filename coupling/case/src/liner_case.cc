#include "tumbler/coupling/case/liner_case.h"

#include <sstream>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/case_value_text.h"
#include "tumbler/coupling/case/parameter_tree.h"

namespace tumbler::coupling::cases {
namespace {

using detail::str;
using patterns::Anything;
using patterns::Bool;
using patterns::Double;
using patterns::Integer;
using patterns::List;
using patterns::Selection;

/// The comma-separated items of a list value, trimmed; empty items dropped.
std::vector<std::string> split_list(const std::string& value) {
  std::vector<std::string> out;
  std::stringstream in(value);
  for (std::string item; std::getline(in, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty())
      out.push_back(item);
  }
  return out;
}

// One declare and one parse per subsection: Rubber, Insert, Liner mesh, Structure, Liner load,
// Sensors.

void declare_rubber(ParameterTree& prm) {
  const structure::MaterialParameters rubber = structure::mat007_rubber(1.5e6);
  prm.enter_subsection("Rubber");
  prm.declare_entry("Model", "blatz-ko", Selection("blatz-ko|neo-hookean"),
                    "Hyperelastic law of lifters and plates. blatz-ko: the general Blatz-Ko "
                    "W = f(mu/2)[(I1-3) + (I3^-b - 1)/b] + (1-f)(mu/2)[(I2/I3-3) + (I3^b - 1)/b], "
                    "b = nu/(1-2nu); "
                    "neo-hookean: W = (mu/2)(I1-3) - mu ln J + (lambda/2)(ln J)^2.");
  prm.declare_entry(
      "Shear modulus", str(rubber.shear_modulus), Double(1e3, 1e10),
      "Small-strain shear modulus mu [Pa]. Shore A 60/65/70 is about 1.2/1.5/1.8 MPa (Gent).");
  prm.declare_entry(
      "Poisson's ratio", str(rubber.poisson_ratio), Double(-0.99, 0.4999),
      "Small-strain nu; Blatz-Ko needs (0, 0.5). 0.463 with f = 1 is LS-DYNA *MAT_007.");
  prm.declare_entry("Blatz-Ko f", str(rubber.blatz_ko_f), Double(0, 1),
                    "1: the *MAT_007 rubber form; 0 with nu = 0.25: the classic foam form.");
  prm.declare_entry("Density", str(rubber.density), Double(100, 30000), "[kg/m^3]");
  prm.leave_subsection();
}

void declare_insert(ParameterTree& prm) {
  const structure::MaterialParameters st = structure::steel();
  prm.enter_subsection("Insert");
  prm.declare_entry("Young's modulus", str(2 * st.shear_modulus * (1 + st.poisson_ratio)),
                    Double(1e6, 1e13),
                    "Linear elastic (St. Venant-Kirchhoff) steel of inserts and caps [Pa].");
  prm.declare_entry("Poisson's ratio", str(st.poisson_ratio), Double(0, 0.49), "");
  prm.declare_entry("Density", str(st.density), Double(100, 30000), "[kg/m^3]");
  prm.leave_subsection();
}

void declare_liner_mesh(ParameterTree& prm) {
  const meshes::HexMeshControls c;
  prm.enter_subsection("Liner mesh");
  prm.declare_entry(
      "Gmsh file", "", Anything(),
      "A .msh (format 2.2 or 4.1, ASCII, 8-node hexahedra) instead of the generated mesh; physical "
      "groups: volumes lifter, plate, steel; surfaces bolted_face, contact_surface, axial_front, "
      "axial_back.");
  prm.declare_entry("Profile element size", str(c.profile_element_size), Double(1e-4, 1),
                    "Target edge along the profile, across and up the lifters [m].");
  prm.declare_entry("Thickness element size", str(c.thickness_element_size), Double(1e-4, 1),
                    "Target edge through the plate thickness [m].");
  prm.declare_entry("Axial element size", str(c.axial_element_size), Double(1e-4, 10),
                    "Along the axis [m].");
  prm.declare_entry("Length", "slice", Selection("slice|full"),
                    "slice: the liner spans Mill/Length; full: Mill/Full length.");
  prm.declare_entry("Steel", "none", Selection("none|insert|cap"),
                    "Steel in each lifter: an insert (a bar inside) or a cap (the top layer).");
  prm.declare_entry("Insert width", str(c.insert_width), Double(0, 5), "Across the lifter [m].");
  prm.declare_entry("Insert bottom", str(c.insert_bottom), Double(0, 5),
                    "Above the plate surface [m].");
  prm.declare_entry("Insert top", str(c.insert_top), Double(0, 5), "Above the plate surface [m].");
  prm.declare_entry("Cap thickness", str(c.cap_thickness), Double(0, 5),
                    "Down from the lifter top [m].");
  prm.leave_subsection();
}

void declare_structure_options(ParameterTree& prm) {
  const structure::StructureOptions o;
  prm.enter_subsection("Structure");
  prm.declare_entry(
      "Time step safety", str(o.time_step_safety), Double(1e-3, 1),
      "Fraction of the critical central-difference step (Irons' bound, node by node).");
  prm.declare_entry("Rayleigh alpha", str(o.rayleigh_alpha), Double(0, 1e6),
                    "Mass-proportional damping [1/s].");
  prm.declare_entry("Rayleigh beta", str(o.rayleigh_beta), Double(0, 1),
                    "Stiffness-proportional damping [s] (shortens the stable step).");
  prm.declare_entry(
      "Axial constraint", "automatic", Selection("automatic|plane strain|free|periodic"),
      "plane strain: u_z = 0 on both axial faces (a slice of a long liner); free: open ends; "
      "periodic: the back face moves with the front face, node for node (a slice under a "
      "periodic charge; explicit coupled runs on one rank); automatic: periodic in a coupled run "
      "of a periodic charge slice, plane strain otherwise.");
  prm.declare_entry("Backend", "auto", Selection("auto|cpu|cuda"),
                    "Where a coupled run steps the liner (the explicit liner): auto takes the "
                    "charge's (Charge/Backend).");
  prm.declare_entry(
      "Internal force", "cell loop", Selection("cell loop|matrix-free"),
      "Explicit internal-force evaluation; both agree to round-off (see the benchmark).");
  prm.declare_entry(
      "Linear solver", "cg-amg", Selection("direct|cg-amg"),
      "Newton steps: cg-amg (conjugate gradients, ML multigrid), or direct (KLU, slower).");
  prm.declare_entry("Newton tolerance", str(o.newton_tolerance), Double(1e-15, 0.1),
                    "Relative residual.");
  prm.declare_entry("Newton iterations", std::to_string(o.newton_max_iterations), Integer(1, 1000),
                    "");
  prm.leave_subsection();
}

void declare_shell(ParameterTree& prm) {
  const structure::ShellOptions o;
  prm.enter_subsection("Shell");
  prm.declare_entry(
      "Model", "rigid", Selection("rigid|ring"),
      "What holds the liner's bolted face: rigid (fixed), or ring: the steel shell as an elastic "
      "ring (Timoshenko, in Fourier harmonics) that the bolted face moves with; explicit runs "
      "(tumbler run with Coupling/Liner = deformable).");
  prm.declare_entry("Thickness", str(o.thickness), Double(1e-4, 1),
                    "Steel thickness [m] (the pilot mill's is not published).");
  prm.declare_entry("Young's modulus", str(o.youngs_modulus), Double(1e6, 1e13), "[Pa]");
  prm.declare_entry("Poisson's ratio", str(o.poisson_ratio), Double(0, 0.49), "");
  prm.declare_entry("Density", str(o.density), Double(100, 30000), "[kg/m^3]");
  prm.declare_entry("Damping ratio", str(o.damping_ratio), Double(0, 0.99),
                    "Of every elastic mode of the ring [-].");
  prm.declare_entry(
      "Support", "heads", Selection("heads|free"),
      "heads: the full-length shell held circular at both heads, seen at the slice (a radial "
      "foundation per harmonic), its rotation held by the drive; free: a free ring (checks).");
  prm.declare_entry("Length between heads", "0", Double(0, 100), "[m]; 0: Mill/Full length.");
  prm.declare_entry("Slice position", str(o.slice_position), Double(0.01, 0.99),
                    "The slice's axial position between the heads, as a fraction of that length.");
  prm.declare_entry("Harmonics", "0", Integer(0, 100000),
                    "Fourier harmonics of the ring, n = 0..this; 0: what the bolted face's nodes "
                    "resolve, at most the circumference over twice the thickness.");
  prm.declare_entry("Sensor positions", "0", List(Double(-1e4, 1e4)),
                    "Sensor angles at shell angle 0 [deg] (0 at 9 o'clock, growing with the "
                    "rotation) of the shell's sensors on its outer surface: at each an "
                    "accelerometer (radial, tangential), a hoop strain gauge and a bolt's load.");
  prm.declare_entry("Bolt spacing", "30", Double(1e-3, 360),
                    "[deg] round the shell: a bolt carries the radial force of the liner on the "
                    "shell over +-half of it, the whole slice length.");
  prm.declare_entry("Sample rate", "5000", Double(1, 1e7),
                    "[Hz]: the shell sensors' own sample rate (the whole exchanges nearest to "
                    "it), independent of Sensors/Sample angle: the ring's lowest modes are at "
                    "some hundred Hz.");
  prm.leave_subsection();
}

void parse_shell(ParameterTree& prm,
                 double slice_length,
                 double full_length,
                 LinerStructureCase& s) {
  prm.enter_subsection("Shell");
  structure::ShellOptions& o = s.options.shell;
  o.model = prm.get("Model") == "ring" ? structure::ShellModel::ring : structure::ShellModel::rigid;
  o.thickness = prm.get_double("Thickness");
  o.youngs_modulus = prm.get_double("Young's modulus");
  o.poisson_ratio = prm.get_double("Poisson's ratio");
  o.density = prm.get_double("Density");
  o.damping_ratio = prm.get_double("Damping ratio");
  o.support =
      prm.get("Support") == "free" ? structure::ShellSupport::free : structure::ShellSupport::heads;
  const double between = prm.get_double("Length between heads");
  if (between > 0.0 && between < slice_length)
    throw CaseError("Shell/Length between heads",
                    "Length between heads = " + str(between) +
                        " m is shorter than the slice (Mill/Length = " + str(slice_length) +
                        " m); 0 takes Mill/Full length");
  o.length_between_heads = between > 0.0 ? between : full_length;
  o.slice_position = prm.get_double("Slice position");
  o.harmonics = unsigned(prm.get_integer("Harmonics"));
  s.shell_sensor_angles_deg.clear();
  for (const std::string& item : split_list(prm.get("Sensor positions")))
    s.shell_sensor_angles_deg.push_back(std::stod(item));
  s.bolt_spacing_deg = prm.get_double("Bolt spacing");
  s.shell_sample_rate = prm.get_double("Sample rate");
  prm.leave_subsection();
}

void declare_liner_load(ParameterTree& prm) {
  const LinerLoadCase l;
  prm.enter_subsection("Liner load");
  prm.declare_entry("Analysis", "static", Selection("static|dynamic"),
                    "tumbler liner: Newton equilibrium, or explicit dynamics from rest.");
  prm.declare_entry("Load", "pressure", Selection("pressure|line load"),
                    "pressure [Pa] on a lifter face, or a line load [N/m] on the edge of its top.");
  prm.declare_entry(
      "Face", "leading", Selection("leading|trailing|top"),
      "leading: the face that meets the charge (side and chamfer); the line load acts on that "
      "side's top edge, toward the lifter.");
  prm.declare_entry("Lifter", std::to_string(l.lifter), Integer(0, 100000), "Loaded lifter.");
  prm.declare_entry("Magnitude", str(l.magnitude), Double(-1e9, 1e9), "[Pa] or [N/m].");
  prm.declare_entry("Load steps", std::to_string(l.load_steps), Integer(1, 10000),
                    "Static increments.");
  prm.declare_entry("Duration", str(l.duration), Double(0, 1e3), "Dynamic: simulated time [s].");
  prm.declare_entry("Ramp time", str(l.ramp_time), Double(0, 1e3),
                    "Dynamic: linear ramp; 0: step load [s].");
  prm.declare_entry("Rotation", "false", Bool(), "Turning frame at the Mill's speed.");
  prm.declare_entry("Gravity", "true", Bool(), "");
  prm.declare_entry(
      "Lifter angle", str(l.frame_angle_deg), Double(-360, 360),
      "Sensor angle of the loaded lifter at t = 0 (0 = 9 o'clock, 90 = bottom) [deg].");
  prm.declare_entry("Frame interval", str(l.frame_interval), Double(0, 1e3),
                    "Dynamic: VTU frames [s]; 0: none.");
  prm.declare_entry("Sample interval", str(l.sample_interval), Double(1e-8, 1e3),
                    "Dynamic: time series [s].");
  prm.leave_subsection();
}

void declare_sensors(ParameterTree& prm) {
  prm.enter_subsection("Sensors");
  prm.declare_entry(
      "Lifters", "all", Anything(),
      "Instrumented lifters: tip-base deflection, the charge's force on the lifter, the "
      "section force behind it and a strain gauge. all: every lifter (a signature's features "
      "then come with their spread over every lifter's passages); or a list of lifter numbers. "
      "`tumbler liner` uses the first.");
  prm.declare_entry("Section depth", "0.02", Double(0, 10),
                    "Section plane behind the plate surface [m].");
  prm.declare_entry(
      "Strain gauge position", "0.04, 0.01", List(Double(-10, 10), 2, 2),
      "u, v of the virtual strain gauge in the lifter's frame: u across (+ toward the leading "
      "face, "
      "along the rotation), v up from the plate surface [m]. Must lie in the rubber.");
  prm.declare_entry(
      "Strain gauge direction", "radial", Selection("radial|tangential"),
      "radial: along the lifter's centre line (bending strain); tangential: across it.");
  prm.declare_entry("Stress points", "0.045:0.005, 0:-0.02", Anything(),
                    "u:v points of the first sensor lifter (frame as for the strain gauge) whose "
                    "von Mises stress "
                    "and pressure histories are recorded; empty: none.");
  prm.declare_entry("Sample angle", "0.5", Double(0.01, 10),
                    "Sensors are sampled every this much rotation at full speed [deg]; signatures "
                    "are binned at 1 deg.");
  prm.leave_subsection();
}

structure::MaterialParameters parse_rubber(ParameterTree& prm) {
  prm.enter_subsection("Rubber");
  structure::MaterialParameters r;
  r.model = prm.get("Model") == "neo-hookean" ? structure::MaterialModel::neo_hookean
                                              : structure::MaterialModel::blatz_ko;
  r.shear_modulus = prm.get_double("Shear modulus");
  r.poisson_ratio = prm.get_double("Poisson's ratio");
  r.blatz_ko_f = prm.get_double("Blatz-Ko f");
  r.density = prm.get_double("Density");
  prm.leave_subsection();
  try {
    structure::check_material(r, "Rubber");
  } catch (const structure::MaterialError& e) {
    throw CaseError(e.parameter(), e.what());
  }
  return r;
}

structure::MaterialParameters parse_insert(ParameterTree& prm) {
  prm.enter_subsection("Insert");
  structure::MaterialParameters st = structure::steel();
  st.poisson_ratio = prm.get_double("Poisson's ratio");
  st.shear_modulus = prm.get_double("Young's modulus") / (2 * (1 + st.poisson_ratio));
  st.density = prm.get_double("Density");
  prm.leave_subsection();
  return st;
}

void parse_liner_mesh(ParameterTree& prm,
                      double slice_length,
                      double full_length,
                      LinerStructureCase& s) {
  prm.enter_subsection("Liner mesh");
  s.gmsh_file = prm.get("Gmsh file");
  s.mesh.profile_element_size = prm.get_double("Profile element size");
  s.mesh.thickness_element_size = prm.get_double("Thickness element size");
  s.mesh.axial_element_size = prm.get_double("Axial element size");
  s.full_length = prm.get("Length") == "full";
  const std::string steel = prm.get("Steel");
  s.mesh.steel = steel == "insert" ? meshes::LifterSteel::insert
                 : steel == "cap"  ? meshes::LifterSteel::cap
                                   : meshes::LifterSteel::none;
  s.mesh.insert_width = prm.get_double("Insert width");
  s.mesh.insert_bottom = prm.get_double("Insert bottom");
  s.mesh.insert_top = prm.get_double("Insert top");
  s.mesh.cap_thickness = prm.get_double("Cap thickness");
  s.mesh.z0 = 0.0;
  s.mesh.z1 = s.full_length ? full_length : slice_length;
  prm.leave_subsection();
}

/// Returns whether the Axial constraint is "automatic" (o.axial then plane strain, which a coupled
/// run of a periodic charge makes periodic).
bool parse_structure_options(ParameterTree& prm, structure::StructureOptions& o) {
  prm.enter_subsection("Structure");
  o.time_step_safety = prm.get_double("Time step safety");
  o.rayleigh_alpha = prm.get_double("Rayleigh alpha");
  o.rayleigh_beta = prm.get_double("Rayleigh beta");
  const std::string axial = prm.get("Axial constraint");
  o.axial = axial == "free"       ? structure::AxialConstraint::free
            : axial == "periodic" ? structure::AxialConstraint::periodic
                                  : structure::AxialConstraint::plane_strain;
  o.internal_force = prm.get("Internal force") == "matrix-free"
                         ? structure::InternalForceMethod::matrix_free
                         : structure::InternalForceMethod::cell_loop;
  o.linear_solver = prm.get("Linear solver") == "cg-amg" ? structure::LinearSolverKind::cg_amg
                                                         : structure::LinearSolverKind::direct;
  o.newton_tolerance = prm.get_double("Newton tolerance");
  o.newton_max_iterations = unsigned(prm.get_integer("Newton iterations"));
  prm.leave_subsection();
  return axial == "automatic";
}

void parse_liner_load(ParameterTree& prm, LinerLoadCase& l) {
  prm.enter_subsection("Liner load");
  l.analysis = prm.get("Analysis") == "dynamic" ? LinerLoadCase::Analysis::dynamic
                                                : LinerLoadCase::Analysis::static_solve;
  l.kind = prm.get("Load") == "line load" ? LinerLoadCase::Kind::line_load
                                          : LinerLoadCase::Kind::pressure;
  const std::string face = prm.get("Face");
  l.face = face == "trailing" ? LinerLoadCase::Face::trailing
           : face == "top"    ? LinerLoadCase::Face::top
                              : LinerLoadCase::Face::leading;
  l.lifter = unsigned(prm.get_integer("Lifter"));
  l.magnitude = prm.get_double("Magnitude");
  l.load_steps = unsigned(prm.get_integer("Load steps"));
  l.duration = prm.get_double("Duration");
  l.ramp_time = prm.get_double("Ramp time");
  l.rotation = prm.get_bool("Rotation");
  l.gravity = prm.get_bool("Gravity");
  l.frame_angle_deg = prm.get_double("Lifter angle");
  l.frame_interval = prm.get_double("Frame interval");
  l.sample_interval = prm.get_double("Sample interval");
  prm.leave_subsection();
  if (l.kind == LinerLoadCase::Kind::line_load && l.face == LinerLoadCase::Face::top)
    throw CaseError("Liner load/Face",
                    "a line load acts on the top edge of the leading or trailing side; "
                    "choose leading or trailing (top is for a pressure)");
}

void parse_sensors(ParameterTree& prm, LinerStructureCase& s) {
  prm.enter_subsection("Sensors");
  s.sensor_lifters.clear();
  const std::vector<std::string> lifters = split_list(prm.get("Lifters"));
  const char* allowed =
      ": give all, or a list of lifter numbers (0, 1, ... up to Liner/Lifters - 1)";
  if (lifters.empty())
    throw CaseError("Sensors/Lifters", std::string("empty") + allowed);
  if (!(lifters.size() == 1 && lifters.front() == "all"))
    for (const std::string& item : lifters) {
      if (item.find_first_not_of("0123456789") != std::string::npos || item.size() > 6)
        throw CaseError("Sensors/Lifters", "'" + item + "' is not a lifter number" + allowed);
      s.sensor_lifters.push_back(unsigned(std::stoul(item)));
    }
  s.sensor_lifter = s.sensor_lifters.empty() ? 0 : s.sensor_lifters.front();
  s.section_depth = prm.get_double("Section depth");
  const std::vector<std::string> gauge = split_list(prm.get("Strain gauge position"));
  s.strain_gauge_position = {std::stod(gauge[0]), std::stod(gauge[1])};
  s.strain_gauge_radial = prm.get("Strain gauge direction") == "radial";
  s.stress_points.clear();
  for (const std::string& item : split_list(prm.get("Stress points"))) {
    const auto colon = item.find(':');
    try {
      if (colon == std::string::npos)
        throw std::invalid_argument(item);
      s.stress_points.push_back(
          {std::stod(item.substr(0, colon)), std::stod(item.substr(colon + 1))});
    } catch (const std::exception&) {
      throw CaseError("Sensors/Stress points", "'" + item + "' is not u:v (two numbers in metres)");
    }
  }
  s.sample_angle_deg = prm.get_double("Sample angle");
  prm.leave_subsection();
}

}  // namespace

void declare_liner_structure(ParameterTree& prm) {
  declare_rubber(prm);
  declare_insert(prm);
  declare_liner_mesh(prm);
  declare_structure_options(prm);
  declare_shell(prm);
  declare_liner_load(prm);
  declare_sensors(prm);
}

LinerStructureCase parse_liner_structure(ParameterTree& prm,
                                         double slice_length,
                                         double full_length) {
  LinerStructureCase s;
  const structure::MaterialParameters rubber = parse_rubber(prm);
  s.materials = {rubber, rubber, parse_insert(prm)};
  parse_liner_mesh(prm, slice_length, full_length, s);
  s.axial_automatic = parse_structure_options(prm, s.options);
  prm.enter_subsection("Structure");
  s.backend = prm.get("Backend");
  prm.leave_subsection();
  parse_shell(prm, slice_length, full_length, s);
  parse_liner_load(prm, s.load);
  parse_sensors(prm, s);
  return s;
}

}  // namespace tumbler::coupling::cases
