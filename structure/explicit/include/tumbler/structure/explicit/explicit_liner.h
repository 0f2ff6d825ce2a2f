#pragma once
/// @file explicit_liner.h
/// The liner's explicit time loop without deal.II, over the charge's execution policies: OpenMP
/// on the host (the cells in SIMD lanes) or one CUDA device (a thread per Gauss point in the cells' force pass). The same laws
/// (hex_cell_kernel.h, hyperelastic_material.h), the same central differences in the turning frame
/// with lumped mass, Rayleigh damping, periodic ties and the work counters as LinerModel's explicit
/// step, which it is tested against; deal.II's LinerModel stays the home of static solves,
/// MPI-distributed runs and output.
///
/// The sums are atomic-free and in a fixed order (each DoF gathers its cells' shares in cell order;
/// the powers are summed in fixed blocks), so a run on the CPU is the same bit for bit on any
/// thread count. Arrays in and out are host arrays in mesh-vertex order (3 per vertex) or in
/// surface-vertex order (3 per surface vertex), as LinerModel's.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tumbler/execution/backend.h"
#include "tumbler/structure/explicit/explicit_liner_setup.h"
#include "tumbler/structure/shell/ring_shell.h"

namespace tumbler::structure {

namespace explicit_detail {
struct StepTerms;
}

/// True when the library was built with CUDA and a device is present.
bool explicit_liner_cuda_available();

/// The explicit liner's whole state between two steps: what a checkpoint holds. Restored into a
/// liner built from the same setup with the same time step and added mass, it continues as if it
/// had never stopped (the same bit for bit on the CPU).
struct ExplicitLinerState {
  double dt = 0, dt_previous = 0, t = 0;
  std::uint64_t steps = 0, revision = 0, steps_since_start = 0;
  bool started = false;
  FrameState frame;
  EnergyReport work;
  std::array<double, 4> last_power{};
  double added_mass = 0;
  double strain_at_reset = 0;
  bool strain_reset_pending = false;
  std::vector<double> u, v, v_previous, f_int;  ///< 3 per mesh vertex
  std::vector<double> surface_forces;           ///< 3 per surface vertex
  // The steel shell, when there is one.
  std::vector<double> shell;  ///< RingShell::state()
  std::vector<double> shell_forces;
  EnergyReport shell_work;
  RingPowers shell_last_power;
};

class ExplicitLiner {
 public:
  /// Throws std::invalid_argument for a CUDA backend in a build without CUDA or on a machine
  /// without a device.
  ExplicitLiner(ExplicitLinerSetup setup, execution::Backend backend = execution::Backend::cpu);
  ExplicitLiner(const meshes::HexMesh& mesh,
                const std::array<MaterialParameters, 3>& materials,
                const StructureOptions& options,
                execution::Backend backend = execution::Backend::cpu);
  ~ExplicitLiner();
  ExplicitLiner(const ExplicitLiner&) = delete;
  ExplicitLiner& operator=(const ExplicitLiner&) = delete;

  execution::Backend backend() const;
  const ExplicitLinerSetup& setup() const;
  std::uint64_t dof_count() const;
  std::uint64_t cell_count() const;

  // ---- Time stepping (as LinerModel's) ---------------------------------------------------------
  /// The least over the nodes of the central-difference critical step (explicit_stability.h), with
  /// a contact spring [N/m] and dashpot [N s/m] on each contact-surface node.
  double critical_time_step(double contact_stiffness_per_vertex = 0.0,
                            double contact_damping_per_vertex = 0.0) const;
  /// Throws TimeStepError naming the stable step when dt is above it.
  void set_time_step(double dt,
                     double contact_stiffness_per_vertex = 0.0,
                     double contact_damping_per_vertex = 0.0);
  /// Selective mass scaling of the contact surface (LinerModel::contact_surface_mass_needed and
  /// scale_contact_surface_mass).
  double contact_surface_mass_needed(double dt,
                                     double contact_stiffness_per_vertex,
                                     double contact_damping_per_vertex) const;
  double scale_contact_surface_mass(double dt,
                                    double contact_stiffness_per_vertex,
                                    double contact_damping_per_vertex);
  double mass() const;  ///< lumped, added mass included [kg]
  double added_mass() const;
  double time_step() const;
  double time() const;
  std::uint64_t step_count() const;

  void set_frame(const FrameState& frame);
  const FrameState& frame() const;

  /// Forces on the surface vertices, shell frame, 3 per surface vertex [N]; held until set again.
  void set_surface_forces(const std::vector<double>& forces);
  const std::vector<double>& surface_forces() const;

  /// The contact surface's arrays in the backend's own memory (device memory on CUDA), for an
  /// exchange that neither copies them through the host (coupling/exchange/surface_link.h).
  /// Surface vertex i is mesh node node[i]; X, u and v hold 3 values per mesh node, force 3 per
  /// surface vertex.
  struct SurfaceArrays {
    const double* reference_position = nullptr;  ///< X [m]
    const double* displacement = nullptr;        ///< u^n [m]
    const double* velocity = nullptr;            ///< v^{n-1/2} [m/s]
    const std::int32_t* node = nullptr;
    double* force = nullptr;  ///< the surface forces, written in place [N]
    int count = 0;
  };
  SurfaceArrays surface_arrays();
  /// After SurfaceArrays::force was written in place: the forces load the surface from the next
  /// step on, as set_surface_forces's do.
  void surface_forces_written();

  /// One central-difference step: u^{n+1}, v^{n+1/2}, t += dt. Throws InvertedElementError (the
  /// state stays at step n) when a cell inverts: at that step, or, where the verdict is read every
  /// k steps (set_inversion_check_steps), up to k steps later or at the next read or change of the
  /// state, whichever comes first, with the state, the time and the step count of step n (the
  /// steps between changed nothing).
  void step();
  /// How many steps run between two reads of the steps' inverted-cell verdicts: 1 on the CPU
  /// (the verdict costs nothing there), 64 on a CUDA device, where a read would make every step
  /// wait for the device; always 1 with a ring shell. At least 1.
  void set_inversion_check_steps(std::uint64_t steps);

  // ---- State ----------------------------------------------------------------------------------
  const ContactSurface& contact_surface() const;
  std::vector<double> surface_positions() const;   ///< X + u, 3 per surface vertex [m]
  std::vector<double> surface_velocities() const;  ///< v^{n+1/2}, 3 per surface vertex [m/s]
  std::vector<double> displacements() const;       ///< u, 3 per mesh vertex [m]
  std::vector<double> velocities() const;          ///< v^{n+1/2}, 3 per mesh vertex [m/s]
  /// Grows whenever u changes (a step, set_displacement): a reader of u that keeps a copy knows
  /// from it when the copy is stale.
  std::uint64_t state_revision() const;
  /// Sets u (or v) from a field of the reference position; held components are left zero, and
  /// a periodic follower takes its leader's value.
  void set_displacement(const std::function<Vector3(const Vector3&)>& u);
  void set_velocity(const std::function<Vector3(const Vector3&)>& v);

  /// A cell's stress at the state now (hex_cell_kernel.h's cell_stress): cell averages of the
  /// Cauchy von Mises stress and the pressure [Pa], the strain energy density [J/m^3] and the
  /// cell's strain energy [J], and its smallest Gauss-point volume ratio det F.
  struct CellStressValues {
    double von_mises, pressure, energy_density, energy, smallest_volume_ratio;
  };
  /// Every cell's stress, in mesh cell order, evaluated where the state lives (on the device for
  /// CUDA: only the values come back); a cell inverted at this state has NaN values.
  std::vector<CellStressValues> cell_stresses() const;

  /// f_int(u), 3 per mesh vertex [N] (for tests and benchmarks).
  std::vector<double> internal_force() const;
  /// Evaluates the internal force `repetitions` times (the step's hot part); for benchmarks.
  void evaluate_internal_force(unsigned repetitions);

  /// Energies at the last completed integer step, as LinerModel::energies; with a ring shell the
  /// shell's kinetic and strain energy are in kinetic and strain, its modal damping in
  /// damping_dissipation and the body forces on its steel in body_force_work.
  EnergyReport energies() const;
  /// The steel shell (Structure options' shell: ShellModel::ring), or nullptr for a rigid one. Its
  /// state is at the step's end; like the rubber it starts undeformed and at rest.
  const RingShell* shell() const;
  /// The force each driven node (the bolted face, setup().driven_node) put on the shell over the
  /// last step, x and y (2 per node) [N]; empty with a rigid shell.
  const std::vector<double>& shell_interface_forces() const;
  /// Wall time spent in the shell's part of the steps so far (forces to the ring, its step, its
  /// motion back) [s].
  double shell_seconds() const;
  void reset_work_counters();

  /// The whole state (ExplicitLinerState), copied to the host.
  ExplicitLinerState save_state() const;
  /// Continues from a saved state; throws std::invalid_argument naming what does not fit (another
  /// mesh, another step, another added mass, a shell where there is none).
  void restore_state(const ExplicitLinerState& state);

  /// The backend's arrays and loops (explicit_liner_core.h), and the host side's state.
  class Core;
  struct State;

 private:
  void step_shell(const explicit_detail::StepTerms& terms);
  /// Reads the steps' inverted-cell verdicts not yet read; throws InvertedElementError for one.
  void check_inversion() const;

  std::unique_ptr<State> state_;
  std::unique_ptr<Core> core_;
};

}  // namespace tumbler::structure
