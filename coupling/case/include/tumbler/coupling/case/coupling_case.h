#pragma once
/// @file coupling_case.h
/// The case-file subsections of the two-way charge-liner run: Coupling (rigid or deformable
/// liner, the exchange) and Wear (the coefficients of the wear measures).

#include <string>

namespace tumbler::coupling::cases {

class ParameterTree;

struct WearOptions {
  /// Archard's specific wear rate k/H [m^3/(N m)]: worn volume per unit normal load and unit
  /// sliding distance. 1e-13 is the order of filled natural rubber sliding on coarse abrasive
  /// (laboratory abrasion, e.g. DIN 53516 losses of 100-200 mm^3 over 40 m at 10 N); calibrate
  /// it against the liner's measured wear.
  double archard_specific_wear_rate = 1e-13;
  double impact_speed_threshold =
      0.1;                            ///< impacts slower than this are not counted as damage [m/s]
  double peak_impact_angle_deg = 22;  ///< the abrasion weight w(alpha) is largest here [deg]
};

struct CouplingCase {
  bool deformable = false;  ///< false: the rigid liner (the same surface, undeformed)
  unsigned charge_steps_per_exchange = 0;  ///< n; 0: the largest the structure's stable step allows
  double contact_stiffness = 0;  ///< per surface vertex in the critical step [N/m]; 0: automatic
  double contact_damping = 0;    ///< per surface vertex in the critical step [N s/m]; 0: automatic
  /// Selective mass scaling: the most mass that may be added to the contact-surface vertices, as a
  /// fraction of the liner's mass, so that the structure steps at the charge's own step.
  double added_mass_limit = 0.05;
  WearOptions wear;
};

void declare_coupling(ParameterTree& prm);
/// Reads Coupling and Wear; throws CaseError naming "Subsection/Entry" for a bad value.
CouplingCase parse_coupling(ParameterTree& prm);

}  // namespace tumbler::coupling::cases
