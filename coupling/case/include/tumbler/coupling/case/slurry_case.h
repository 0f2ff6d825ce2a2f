#pragma once
/// @file slurry_case.h
/// The case-file subsection Slurry: the pulp as an SPH fluid in the mill, two-way with the balls
/// or one-way through the charge as a porous medium (docs/physics_slurry.md).

#include <string>

namespace tumbler::coupling::cases {

class ParameterTree;

struct SlurryCase {
  bool enabled = false;  ///< Model = sph
  /// The slurry's volume over the voids of the charge's bed at rest, J V (porosity): 1 fills the
  /// voids, more pools above the bed.
  double void_filling = 1.0;
  double pulp_density = 1800;      ///< [kg/m^3]
  double viscosity = 0.02;         ///< K of Herschel-Bulkley [Pa s^n]; a Newtonian pulp's viscosity
  double flow_index = 1;           ///< n
  double yield_stress = 0;         ///< tau_y [Pa]
  double particle_spacing = 0.01;  ///< dp [m]
  double smoothing_ratio = 1.5;    ///< h / dp
  std::string drag_law = "di felice";  ///< or "ergun wen-yu"
  /// "two-way": each ball and the pulp exchange drag and buoyancy; "one-way porous": the pulp
  /// flows through the charge's running-averaged solid fraction and velocity, nothing back.
  std::string coupling = "two-way";
  double porous_averaging_time = 0.05;  ///< [s] the one-way field's running average
  double porosity_length = 0;  ///< h_c [m]; 0: the largest the slice allows, at most 2 d_max
  /// c0 [m/s]; 0: ten times the larger of the charge's impact speed (the shell's speed and a
  /// free fall over D) and sqrt(g D)
  double sound_speed = 0;
  double artificial_viscosity = 0.02;  ///< Monaghan's alpha
};

void declare_slurry(ParameterTree& prm);
/// Reads Slurry; throws CaseError naming "Slurry/Entry" for a bad value.
SlurryCase parse_slurry(ParameterTree& prm);

}  // namespace tumbler::coupling::cases
