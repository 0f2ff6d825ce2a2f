#pragma once
/// @file mill_case.h
/// A rotating-mill DEM case as plain data, and the charge system it makes: liner walls
/// from the liner profile, the charge filled to J, materials and pair tables, the time
/// step. Needs neither deal.II nor HDF5, so the charge benchmark builds it on a CUDA host without them.

#include <array>
#include <string>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/charge/contact_calibration.h"
#include "tumbler/charge/lattice_fill.h"
#include "tumbler/meshes/liner_profile.h"
#include "tumbler/meshes/profile_outline.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::coupling::cases {

class ParameterTree;

/// A particle material of the charge.
struct ChargeMaterial {
  std::string name;
  double density, youngs_modulus, poisson_ratio;
};

/// One size class: diameter, mass fraction and material name.
struct ChargeSizeClass {
  double diameter;
  double mass_fraction;
  std::string material;
};

struct MillCase {
  // Mill
  double slice_length = 0.1;  ///< simulated length [m]
  double full_length = 1.22;  ///< the real mill's length, for scaling power [m]
  bool periodic = true;       ///< periodic slice; false: end walls at z = 0 and z = length
  double fraction_of_critical = 0.73;
  double spin_up_time = 0.5;   ///< [s] linear ramp of omega
  double settling_time = 0.4;  ///< [s] at rest before the ramp
  double revolutions = 2;      ///< after the ramp
  // Liner
  meshes::LinerProfile profile;
  double liner_youngs_modulus = 1e8, liner_poisson_ratio = 0.3;
  /// Triangle rows along the axis of the extruded-outline wall [m] (the charge benchmark; a run
  /// takes the liner mesh's contact surface instead).
  double axial_segment_length = 0.1;
  std::string extra_wall_stl;  ///< optional rigid walls turning with the shell
  // Charge
  std::vector<ChargeMaterial> materials;  ///< particle materials; the liner is added after them
  std::vector<ChargeSizeClass> classes;
  double filling = 0.25;  ///< J, bulk volume fraction of the mill
  double bed_porosity = 0.4;
  charge::ContactModel model;
  double linear_normal_stiffness = 1e5, linear_tangential_ratio = 2.0 / 7.0;
  /// restitution/friction/rolling per pair, [i * n + j] over materials + liner (symmetric)
  std::vector<charge::PairInteraction> interactions;
  double time_step = 0;               ///< 0: automatic
  double steps_per_contact = 20;      ///< automatic step = shortest contact time / this
  double min_steps_per_contact = 10;  ///< a user step giving fewer is an error
  double impact_speed = 0;            ///< for contact times; 0: 2 x shell speed + free fall over D
  /// Verlet skin / smallest diameter (larger: fewer list builds, longer lists).
  double skin_fraction = 0.4;
  /// Largest Verlet skin the fraction gives [m] (Charge/Largest skin): at mill speeds a longer
  /// skin costs more in list length than it saves in rebuilds (the default case's 20 mm balls:
  /// 8 mm ran 1.5x slower than 3.3 mm).
  double largest_skin = 0.004;
  unsigned seed = 1;
};

/// Whether (x, y) lies inside a closed polygon (the profile's outline, shell frame), and its
/// distance to the polygon's edges [m].
bool inside_polygon(const std::vector<std::array<double, 2>>& p, double x, double y);
double distance_to_polygon(const std::vector<std::array<double, 2>>& p, double x, double y);

/// What build_mill_model makes of a case.
struct MillModel {
  charge::ChargeSetup setup;
  meshes::ProfileOutline outline;
  meshes::SurfaceMesh walls;                ///< liner (+ end walls, + STL), shell frame
  std::size_t liner_vertex_count = 0;       ///< the liner's vertices come first in walls
  std::vector<std::string> material_names;  ///< particle materials then "liner"
  std::vector<long long> count_per_class;
  double critical_speed_rpm = 0, omega = 0;  ///< omega at full speed [rad/s]
  double shortest_contact_time = 0, stable_time_step = 0, rayleigh_time_step = 0;
  double impact_speed = 0;
  double charge_mass = 0, mill_volume = 0;
};

struct RunOptions;

/// The case file's Mill, Liner and Charge subsections, which fill a MillCase (Charge/Backend goes
/// to RunOptions). Each parse throws CaseError naming "Subsection/Entry" for a bad value.
void declare_mill(ParameterTree& prm);
void parse_mill(ParameterTree& prm, MillCase& mill);
void declare_liner_profile(ParameterTree& prm);
void parse_liner_profile(ParameterTree& prm, MillCase& mill);
void declare_charge(ParameterTree& prm);
void parse_charge(ParameterTree& prm, MillCase& mill, RunOptions& run);

/// Critical speed N_c = 42.3 / sqrt(D - d) rpm, D the internal diameter, d the ball size [m].
double critical_speed_rpm(double diameter, double ball_diameter);

/// Builds the walls, the charge and the step of a case; checks it first and throws
/// CaseError naming the parameter for anything impossible (overlapping lifters, balls
/// wider than the gap between lifters, a fill that does not fit, a step above the stable one).
/// `liner_surface`, when given, is the liner's wall instead of the extruded outline: the contact
/// surface of the finite-element liner, so that the charge meets exactly the surface the rubber
/// has (its vertices come first, in its order); the charge is still filled against the outline.
MillModel build_mill_model(const MillCase& c, const meshes::SurfaceMesh* liner_surface = nullptr);

}  // namespace tumbler::coupling::cases

namespace tumbler::coupling::cases {
/// The pilot mill (docs/validation.md) with rigid liners: 1.41 m, 0.1 m periodic
/// slice of a 1.22 m mill, 12 lifters (default liner profile), J = 25%, 73% of critical,
/// steel balls 10/20/30 mm by equal mass, ball-ball friction 0.5, ball-wall 0.9,
/// restitution 0.5, Hertz-Mindlin with a reduced Young's modulus of 1e8 Pa.
/// The defaults of every case-file parameter come from here.
MillCase pilot_mill_case();
}  // namespace tumbler::coupling::cases
