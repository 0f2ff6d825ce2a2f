#include "tumbler/coupling/case/coupling_case.h"

#include "tumbler/coupling/case/case_value_text.h"
#include "tumbler/coupling/case/parameter_tree.h"

namespace tumbler::coupling::cases {

using detail::str;
using patterns::Double;
using patterns::Integer;
using patterns::Selection;

void declare_coupling(ParameterTree& prm) {
  const CouplingCase d;
  prm.enter_subsection("Coupling");
  prm.declare_entry(
      "Liner", "rigid", Selection("rigid|deformable"),
      "rigid: the liner's surface is a rigid wall. deformable: the deal.II rubber liner (Rubber, "
      "Liner mesh, Structure) takes the charge's forces and the charge meets its moving surface.");
  prm.declare_entry("Charge steps per exchange", "0", Integer(0, 100000),
                    "n charge steps per structure step; 0: the largest n whose structure step n dt "
                    "is stable with "
                    "the contact stiffness added. A step above the stable one is an error.");
  prm.declare_entry(
      "Contact stiffness", "0", Double(0, 1e15),
      "Contact stiffness added at every surface vertex in the structure's critical step [N/m]; "
      "0: the tangent stiffness of the stiffest ball-liner impact at the Charge's impact speed "
      "(the larger of the normal and tangential).");
  prm.declare_entry(
      "Contact damping", "0", Double(0, 1e15),
      "Contact dashpot added at every surface vertex in the structure's critical step [N s/m]; 0: "
      "the "
      "largest ball-liner dashpot of that impact (normal or tangential). A ball's dashpot on a "
      "surface "
      "node lighter than the ball limits the explicit step more than its spring does.");
  prm.declare_entry(
      "Added mass limit", str(d.added_mass_limit), Double(0, 10),
      "Selective mass scaling: when the charge's step is above the structure's stable step, mass "
      "is "
      "added to the contact-surface vertices (each the least that makes it stable at the charge's "
      "step) up to this fraction of the liner's mass; beyond it the charge steps at the largest "
      "step "
      "that fits. 0: no mass is added.");
  prm.leave_subsection();
  prm.enter_subsection("Wear");
  prm.declare_entry("Archard specific wear rate", str(d.wear.archard_specific_wear_rate),
                    Double(0, 1),
                    "k/H of Archard's law [m^3/(N m)]: volume = k/H * sum |F_n| |v_t| dt.");
  prm.declare_entry("Impact speed threshold", str(d.wear.impact_speed_threshold), Double(0, 100),
                    "Impacts count as damage only above this normal speed [m/s].");
  prm.declare_entry("Peak impact angle", str(d.wear.peak_impact_angle_deg), Double(1, 89),
                    "Impact angle (from the surface) of the largest abrasion weight [deg].");
  prm.leave_subsection();
}

CouplingCase parse_coupling(ParameterTree& prm) {
  CouplingCase c;
  prm.enter_subsection("Coupling");
  c.deformable = prm.get("Liner") == "deformable";
  c.charge_steps_per_exchange = unsigned(prm.get_integer("Charge steps per exchange"));
  c.contact_stiffness = prm.get_double("Contact stiffness");
  c.contact_damping = prm.get_double("Contact damping");
  c.added_mass_limit = prm.get_double("Added mass limit");
  prm.leave_subsection();
  prm.enter_subsection("Wear");
  c.wear.archard_specific_wear_rate = prm.get_double("Archard specific wear rate");
  c.wear.impact_speed_threshold = prm.get_double("Impact speed threshold");
  c.wear.peak_impact_angle_deg = prm.get_double("Peak impact angle");
  prm.leave_subsection();
  return c;
}

}  // namespace tumbler::coupling::cases
