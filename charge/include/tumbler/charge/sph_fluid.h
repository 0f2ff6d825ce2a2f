#pragma once
/// @file sph_fluid.h
/// The slurry as a weakly compressible SPH fluid on the CPU or a GPU: the one class users of the
/// SPH see. Its walls are the same triangle meshes the charge's balls hit, carried by layers of
/// wall particles behind them. It takes and returns flat host arrays (docs/physics_slurry.md).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tumbler/charge/sph_fluid_state.h"
#include "tumbler/charge/sph_step.h"
#include "tumbler/charge/vec3.h"
#include "tumbler/execution/backend.h"

namespace tumbler::charge {

/// Everything that defines an SPH fluid at its start.
struct SphFluidSetup {
  // The fluid.
  double particle_spacing = 0;  ///< dp [m]; every particle, fluid or wall, has volume dp^3
  /// h / dp. At 1.5 the kernel's sums on a lattice are within 0.1% (gradient) and 1% (Laplacian)
  /// of the continuum's, at 1.2 they are 1.5% and 2.4% off, enough to put a column's pressure
  /// 3% off rho g h (test_sph_laws). (DualSPHysics writes h = coefh sqrt(3) dp: its usual coefh
  /// of 1 to 1.2 is h = 1.7 to 2.1 dp.)
  double smoothing_ratio = 1.5;
  double rest_density = 1000;  ///< rho0 [kg/m^3]
  double max_flow_speed = 0;   ///< the largest speed the flow is expected to reach [m/s]
  /// c0 [m/s]; 0 chooses minimum_sound_speed(max_flow_speed, depth, |g|) for the fluid's depth.
  double sound_speed = 0;
  double eos_exponent = 7;  ///< gamma of Tait's law

  // Rheology: Herschel-Bulkley tau = tau_y + K gamma_dot^n, regularised (sph_viscosity.h).
  double viscosity = 1e-3;      ///< K [Pa s^n]; the dynamic viscosity of a Newtonian fluid
  double flow_index = 1;        ///< n
  double yield_stress = 0;      ///< tau_y [Pa]
  double regularisation = 100;  ///< Papanastasiou's m [s]
  double max_viscosity = 1e3;   ///< cap of the apparent viscosity [Pa s]

  // The balls of the charge (set_solid_phase): locally averaged, two-way.
  FluidDragLaw drag_law = FluidDragLaw::di_felice;
  /// h_c [m], the smoothing length of the balls' solid fraction (support 2 h_c); 0: the larger of
  /// h and two diameters of the largest ball. At least the largest ball's diameter.
  double porosity_length = 0;
  double min_voidage = 0.3;  ///< the voidage's floor

  double artificial_viscosity = 0;  ///< Monaghan's alpha (0: the laminar term alone)
  double density_diffusion = 0.1;   ///< delta of the Fourtakas diffusion (0: none)
  double cfl = 0.2;                 ///< Courant number of the time step
  double time_step = 0;             ///< [s]; 0: the CFL step (sph_time_step); else at most it

  Vec3 gravity{0, real(-9.81), 0};
  Vec3 body_acceleration{0, 0, 0};  ///< a further uniform acceleration (drives a periodic channel)

  // The cell grid's box (particles outside it are found, more slowly); any axis may be periodic
  // on [domain_min, domain_max), and then spans at least three cells of 2h.
  Vec3 domain_min{0, 0, 0}, domain_max{1, 1, 1};
  bool periodic[3] = {false, false, false};

  // Fluid particles.
  std::vector<Vec3> position, velocity;
  std::vector<real> density;  ///< empty: rest density everywhere

  // Triangle walls, normals (e1 x e2 in vertex order) pointing into the fluid.
  std::vector<Vec3> wall_vertex;
  std::vector<int> wall_triangle;  ///< 3 vertex indices per triangle
  int wall_layers = 3;             ///< layers of wall particles behind the walls (>= 2h / dp)
  /// A point of the wall particles' cubic lattice of spacing dp; unset: domain_min + dp/2.
  std::optional<Vec3> wall_lattice_origin;
};

/// The fluid's state copied back to the host; wall particles after the fluid.
struct SphSnapshot {
  std::vector<Vec3> position, velocity;
  std::vector<real> density, pressure, viscosity;
  std::vector<Vec3> wall_position;
  std::vector<real> wall_pressure;
};

/// What the fluid puts on its walls now.
struct SphWallLoad {
  Vec3 total_force{0, 0, 0};       ///< [N]
  double torque_z = 0;             ///< about the z axis through the origin [N m]
  std::vector<Vec3> vertex_force;  ///< per wall vertex, by the wall particles' barycentric weights
};

class SphFluid {
 public:
  virtual ~SphFluid() = default;
  /// Advances the fluid `steps` steps of the chosen time step.
  virtual void advance(int steps) = 0;
  /// Moves the walls: every vertex's position and velocity now (the wall particles follow).
  virtual void set_wall_vertices(const std::vector<Vec3>& position,
                                 const std::vector<Vec3>& velocity) = 0;
  virtual double time() const = 0;
  virtual const SphTimeStep& time_step() const = 0;
  virtual long long steps() const = 0;
  virtual execution::Backend backend() const = 0;
  virtual int fluid_count() const = 0;
  virtual int wall_particle_count() const = 0;
  virtual SphSnapshot snapshot() const = 0;
  /// The fluid's force on its walls at the last evaluation of the rates.
  virtual SphWallLoad wall_load() const = 0;
  /// The fluid's impulse on its walls since the last take [N s] (in vertex_force and
  /// total_force; torque_z unset), for a coupled wall: a step of dt books dt/2 of the force at
  /// each end, so the fluid's momentum change is gravity's minus this, exactly.
  virtual SphWallLoad take_wall_impulse() = 0;
  /// The balls of the charge now (by the charge's persistent id: positions, velocities, radii):
  /// sets the fluid's voidage around them, the fluid's force on each (drag and the pressure
  /// gradient's, from the fluid's present state) and the opposite of it on the fluid, held over
  /// the fluid's steps until the balls are set again. The first set turns each particle's
  /// density (the fluid's own, rho_f) into the superficial eps rho_f that the fluid carries from
  /// then on; a fluid that fills the voids between the balls then lies at the spacing of its
  /// superficial density, dp eps^(-1/3) for particles of mass rho0 dp^3.
  virtual void set_solid_phase(const std::vector<Vec3>& position,
                               const std::vector<Vec3>& velocity,
                               const std::vector<real>& radius) = 0;
  /// The charge as a porous medium instead (one-way: no force goes back to the balls), for the
  /// steps from now until it is set again: at every step each fluid particle takes the voidage
  /// and the solids' velocity of the field at it and the drag law's resistance to its slip,
  ///   a = -(1 - eps) F_d(u - v_s, eps, d) / (V_p rho_i),  V_p = pi d^3 / 6,
  /// relaxing the slip in no less than one step (sph_porous_resistance). The first set turns
  /// the densities superficial, as set_solid_phase's does. A field of other cell counts than its
  /// arrays, or a fluid that has balls, is a std::invalid_argument.
  virtual void set_porous_field(const SphPorousField& field) = 0;
  /// The fluid's force on each ball at the last set_solid_phase [N] (empty before it).
  virtual std::vector<Vec3> solid_phase_forces() const = 0;
  /// The largest fluid speed now [m/s] (its ratio to c0 is the Mach number, <= 0.1 by design).
  virtual double max_speed() const = 0;
  /// Total momentum of the fluid [kg m/s].
  virtual Vec3 momentum() const = 0;
  /// The whole state between two steps (sph_fluid_state.h).
  virtual SphFluidState save_state() const = 0;
  /// Continues from `state`; std::invalid_argument naming the first part of it that does not fit
  /// this fluid (its particle, wall or ball counts).
  virtual void restore_state(const SphFluidState& state) = 0;
};

/// The step limits of a setup (also what the fluid prints at its start).
SphTimeStep sph_time_step(const SphFluidSetup& setup);

/// Builds the fluid after checking every parameter; a bad one is a std::invalid_argument that
/// names it, its value and the allowed range. Backend::cuda needs a build with CUDA.
std::unique_ptr<SphFluid> make_sph_fluid(const SphFluidSetup& setup, execution::Backend backend);

/// A fluid continuing from a saved state: the setup gives its parameters and its walls' triangles
/// (its particles, wall vertices and step come from the state); a bad parameter or a state that
/// does not fit the walls is a std::invalid_argument naming it.
std::unique_ptr<SphFluid> restore_sph_fluid(const SphFluidSetup& setup,
                                            const SphFluidState& state,
                                            execution::Backend backend);

/// The wall particles of a setup: the points of the lattice within wall_layers * dp behind the
/// walls (behind the nearest triangle), each bound to that triangle.
std::vector<SphWallBinding> sample_sph_wall_particles(const SphFluidSetup& setup);

/// Fluid particles on the cubic lattice of spacing dp filling the box [lo, hi] (centres dp/2
/// inside its faces).
std::vector<Vec3> sph_fill_box(Vec3 lo, Vec3 hi, double dp);

/// Puts the setup's fluid, laid out on a lattice of spacing dp below a free surface through
/// `surface`, at rest in its hydrostatic equilibrium: each particle keeps the mass above it
/// (rho0 times its lattice depth) and moves along gravity to the depth where Tait's hydrostatic
/// density carries that mass, and takes that density. Started so, a column is still from its
/// first step; a lattice given hydrostatic densities without the compression settles into a
/// state whose SPH densities exceed its number density, and its pressures sit high by the
/// compression (about 1% at g H / c0^2 = 0.01).
void sph_hydrostatic_column(SphFluidSetup& setup, Vec3 surface);

}  // namespace tumbler::charge
