#include "tumbler/coupling/case/slurry_case.h"

#include "tumbler/coupling/case/case_value_text.h"
#include "tumbler/coupling/case/parameter_tree.h"

namespace tumbler::coupling::cases {

using detail::str;
using patterns::Double;
using patterns::Selection;

void declare_slurry(ParameterTree& prm) {
  const SlurryCase d;
  prm.enter_subsection("Slurry");
  prm.declare_entry("Model", "none", Selection("none|sph"),
                    "none: a dry charge. sph: the pulp as a weakly compressible SPH fluid in the "
                    "mill, two-way with the balls (drag, buoyancy, the voids it fills) and loading "
                    "the liner; filled into the settled bed when the mill starts to turn.");
  prm.declare_entry("Void filling", str(d.void_filling), Double(0.01, 5),
                    "The slurry's volume over the voids of the charge's bed at rest (J V times "
                    "Charge/Bed porosity): 1 fills them, more pools above the bed.");
  prm.declare_entry("Pulp density", str(d.pulp_density), Double(500, 10000),
                    "[kg/m^3] The pulp's density (water and fine solids together).");
  prm.declare_entry("Viscosity", str(d.viscosity), Double(1e-4, 1e4),
                    "[Pa s^n] K of the Herschel-Bulkley law tau = tau_y + K gamma_dot^n: the "
                    "viscosity of a Newtonian pulp (n = 1, no yield stress).");
  prm.declare_entry("Flow index", str(d.flow_index), Double(0.1, 2),
                    "n of the Herschel-Bulkley law: 1 Newtonian or Bingham, below 1 "
                    "shear-thinning.");
  prm.declare_entry("Yield stress", str(d.yield_stress), Double(0, 1e4),
                    "[Pa] tau_y of the Herschel-Bulkley law (0: none).");
  prm.declare_entry("Particle spacing", str(d.particle_spacing), Double(1e-4, 0.5),
                    "[m] dp: the SPH particles' lattice spacing; each has the volume dp^3. A "
                    "periodic slice holds at least nine spacings along its length.");
  prm.declare_entry("Smoothing ratio", str(d.smoothing_ratio), Double(1, 2), "h / dp");
  prm.declare_entry("Drag law", d.drag_law, Selection("di felice|ergun wen-yu"),
                    "The drag of the pulp on a ball: Di Felice's, or Ergun's in a bed with Wen "
                    "and Yu's in dilute regions.");
  prm.declare_entry("Coupling", d.coupling, Selection("two-way|one-way porous"),
                    "two-way: each ball feels the pulp's drag and buoyancy and the pulp the "
                    "opposite, the voidage from the balls themselves. one-way porous (CSIRO's "
                    "porous-media method, cheaper): the pulp flows through the charge's solid "
                    "fraction and velocity averaged on the polar grid of Output/Radial bins x "
                    "Angular bins over Porous averaging time, resisted by the drag law summed over "
                    "the balls there (Sauter's mean diameter); the balls feel nothing of it.");
  prm.declare_entry("Porous averaging time", str(d.porous_averaging_time), Double(1e-4, 100),
                    "[s] With Coupling = one-way porous: the time constant of the charge field's "
                    "running average, refreshed every tenth of it.");
  prm.declare_entry("Porosity length", str(d.porosity_length), Double(0, 1),
                    "[m] h_c, the length over which the balls' volumes are smoothed into the "
                    "pulp's voidage (support 2 h_c); 0: two diameters of the largest ball, or the "
                    "largest a periodic slice allows (a quarter of its length) if less.");
  prm.declare_entry("Sound speed", str(d.sound_speed), Double(0, 1e4),
                    "[m/s] c0 of Tait's law; 0: ten times the larger of the charge's impact speed "
                    "(the largest speed of the pulp thrown with the balls: the shell's speed and a "
                    "free fall over D, or Charge/Impact speed) and sqrt(g D). A smaller one than "
                    "that is refused.");
  prm.declare_entry("Artificial viscosity", str(d.artificial_viscosity), Double(0, 1),
                    "Monaghan's alpha, for the splashing of the pulp.");
  prm.leave_subsection();
}

SlurryCase parse_slurry(ParameterTree& prm) {
  SlurryCase s;
  prm.enter_subsection("Slurry");
  s.enabled = prm.get("Model") == "sph";
  s.void_filling = prm.get_double("Void filling");
  s.pulp_density = prm.get_double("Pulp density");
  s.viscosity = prm.get_double("Viscosity");
  s.flow_index = prm.get_double("Flow index");
  s.yield_stress = prm.get_double("Yield stress");
  s.particle_spacing = prm.get_double("Particle spacing");
  s.smoothing_ratio = prm.get_double("Smoothing ratio");
  s.drag_law = prm.get("Drag law");
  s.coupling = prm.get("Coupling");
  s.porous_averaging_time = prm.get_double("Porous averaging time");
  s.porosity_length = prm.get_double("Porosity length");
  s.sound_speed = prm.get_double("Sound speed");
  s.artificial_viscosity = prm.get_double("Artificial viscosity");
  prm.leave_subsection();
  return s;
}

}  // namespace tumbler::coupling::cases
