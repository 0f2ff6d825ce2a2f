#pragma once
/// @file liner_model.h
/// The finite-element model of the rubber liner (lifters and plates bolted inside a rigid shell):
/// total-Lagrangian, trilinear hexahedra (deal.II FESystem(FE_Q(1), 3), 2x2x2 Gauss points), in
/// the frame turning with the shell. It takes nodal forces on its contact surface and the motion
/// of the frame, and advances by explicit central differences (lumped mass, Rayleigh damping) or
/// solves for static equilibrium by Newton's method. No particle appears here; the coupler talks
/// to it through ContactSurface and the surface force / position / velocity arrays.
///
/// Distributed from the start: the mesh is a parallel::distributed::Triangulation over the given
/// communicator; every rank owns a part of the cells and DoFs. The arrays exchanged with the
/// coupler (surface forces, positions, velocities, sensor readings) are whole and identical on
/// every rank, so the caller need not know the partition. deal.II types stay inside the sources.
///
/// Frames. The shell frame turns counterclockwise about z by angle theta(t) (omega = dtheta/dt).
/// A point x of the shell frame is R(theta) x in the inertial frame. The liner feels, per unit
/// mass, the inertial gravity rotated into the shell frame, R(-theta) g, the centrifugal
/// acceleration omega^2 (x, y, 0), the Coriolis acceleration -2 omega e_z x v and the Euler
/// acceleration -domega/dt e_z x x, all evaluated with the lumped nodal masses at the current
/// positions.

#include <mpi.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/liner_profile.h"
#include "tumbler/structure/hyperelastic_material.h"
#include "tumbler/structure/liner_measures.h"
#include "tumbler/structure/liner_types.h"

namespace tumbler::structure {

struct StaticSolveReport {
  unsigned iterations = 0;
  double initial_residual = 0.0, final_residual = 0.0;
  std::vector<double> residual_history;
  bool converged = false;
  /// Converged at the round-off floor (residual < 1e-9 of the cells' force entries and no longer
  /// halving) above the requested tolerance.
  bool stopped_at_round_off = false;
};

class LinerModel final : public LinerMeasures {
 public:
  /// @param materials   per LinerMaterial: lifter, plate, steel (index = material id - 1); each checked
  ///                    with check_material first ("Rubber" for lifter and plate, "Insert" for steel)
  LinerModel(const meshes::HexMesh& mesh,
             const std::array<MaterialParameters, 3>& materials,
             const StructureOptions& options,
             MPI_Comm communicator = MPI_COMM_WORLD);
  ~LinerModel();
  LinerModel(const LinerModel&) = delete;
  LinerModel& operator=(const LinerModel&) = delete;

  std::uint64_t dof_count() const;
  std::uint64_t cell_count() const;
  std::uint64_t locally_owned_dof_count() const;
  unsigned rank_count() const;

  // ---- Time stepping --------------------------------------------------------------------------
  /// Critical step of central differences (explicit_stability.h): the least over the cells'
  /// Irons bound omega_e^2 (largest eigenvalue of M_e^-1 K_e) with Rayleigh damping, and over the
  /// contact-surface vertices, each with its own lumped mass, omega_e^2, and a contact spring
  /// [N/m] and dashpot [N s/m] to the charge when given. K_e is taken at the reference state:
  /// rubber stiffened by large compression has a higher omega_max, which time_step_safety must
  /// cover. The dashpot matters: a ball's dashpot on a surface node much lighter than the ball
  /// is an explicit damper with c dt / m above 2 long before the spring limits the step.
  double critical_time_step(double contact_stiffness_per_vertex = 0.0,
                            double contact_damping_per_vertex = 0.0) const;
  /// The critical step at the current state (StepMargin), with the same contact spring and dashpot
  /// as critical_time_step. Cells whose Green strain stays below strain_floor (largest component
  /// magnitude at any Gauss point) keep their reference lambda_e. Collective.
  StepMargin step_margin(double contact_stiffness_per_vertex = 0.0,
                         double contact_damping_per_vertex = 0.0,
                         double strain_floor = 1e-3) const override;
  /// Sets the explicit step. Throws TimeStepError, naming the stable step
  /// (time_step_safety * critical_time_step(k, c)), when dt exceeds it.
  void set_time_step(double dt,
                     double contact_stiffness_per_vertex = 0.0,
                     double contact_damping_per_vertex = 0.0);
  /// Selective mass scaling of the contact surface: the mass [kg] that must be added to the
  /// contact-surface vertices, each the least that makes it stable at dt (with
  /// time_step_safety) under the contact spring and dashpot; infinity when the cells alone
  /// forbid dt. Nothing changes.
  double contact_surface_mass_needed(double dt,
                                     double contact_stiffness_per_vertex,
                                     double contact_damping_per_vertex) const;
  /// Adds that mass to the contact-surface vertices (before the first step only: it changes the
  /// lumped mass matrix, so momentum, body forces and kinetic energy all use the scaled mass).
  /// Returns the mass added [kg].
  double scale_contact_surface_mass(double dt,
                                    double contact_stiffness_per_vertex,
                                    double contact_damping_per_vertex);
  /// The lumped mass of the model [kg], added mass included, and the mass added so far [kg].
  double mass() const;
  double added_mass() const;
  double time_step() const;
  double time() const;
  std::uint64_t step_count() const;

  void set_frame(const FrameState& frame);
  const FrameState& frame() const;

  /// Forces on the surface vertices for the coming steps, shell frame, 3 per vertex (x, y, z)
  /// [N]; held until set again.
  void set_surface_forces(const std::vector<double>& forces);
  const std::vector<double>& surface_forces() const;

  /// One central-difference step: u^{n+1}, v^{n+1/2}, t += dt.
  void step();

  // ---- Statics --------------------------------------------------------------------------------
  /// Static equilibrium under the current surface forces and frame (gravity at the frame's angle,
  /// centrifugal and Euler terms; Coriolis vanishes at rest), Newton with the consistent tangent and
  /// a backtracking line search, starting from the current displacement. Sets the velocity to zero.
  /// Throws std::runtime_error when it does not converge, with the residual history.
  StaticSolveReport solve_static();

  // ---- State ----------------------------------------------------------------------------------
  const ContactSurface& contact_surface() const override;
  /// Current positions X + u of the surface vertices, shell frame, 3 per vertex [m].
  std::vector<double> surface_positions() const;
  /// Velocities v^{n+1/2} of the surface vertices (the velocity over the step just taken, which
  /// moves the surface from its previous to its current position), shell frame [m/s].
  std::vector<double> surface_velocities() const;
  /// Displacement of a mesh vertex [m].
  Vector3 vertex_displacement(std::uint32_t mesh_vertex) const;
  /// Sets u (and v) from fields of the reference position; constrained components are left zero.
  void set_displacement(const std::function<Vector3(const Vector3&)>& u);
  void set_velocity(const std::function<Vector3(const Vector3&)>& v);
  /// Takes the state of an explicit run made elsewhere (ExplicitLiner, which steps the coupled
  /// run): u and v^{n+1/2}, 3 per mesh vertex, so that the sensors, stresses and output read it.
  /// The time, step count and work counters stay this model's own.
  void set_state(const std::vector<double>& u, const std::vector<double>& v);

  // ---- Measures -------------------------------------------------------------------------------
  /// Builds the sensor for a definition (nearest vertices, the base in the tip's axial layer;
  /// section nodes). Throws std::invalid_argument if the tip or base is farther than two of the
  /// largest cells' sizes from a mesh vertex, or the section catches no node.
  unsigned add_lifter_sensor(const LifterSensorDefinition& definition) override;
  LifterSensorReading read_lifter_sensor(unsigned sensor) const override;
  /// Sum over the bolted face of the force the rubber puts on the shell (shell frame) [N].
  Vector3 bolted_face_reaction() const;
  StressSummary stress_summary() const override;
  EnergyReport energies() const;
  void reset_work_counters();

  /// Finds the cell holding the point (lifter or plate rubber, not steel). Throws
  /// std::invalid_argument "... (x, y, z) is outside the rubber ..." when no rubber cell holds it
  /// (tolerance 1e-9 of the cell size in reference coordinates), or the direction is zero. A point
  /// on a face shared by rubber cells takes the first of them found on the lowest rank holding one.
  /// Collective: every rank must call it.
  unsigned add_point_probe(const PointProbeDefinition& definition) override;
  /// The probe's reading at the current state, the same on every rank. Collective.
  PointProbeReading read_point_probe(unsigned probe) const override;
  /// Running per-cell maxima of the cell von Mises and of the pressure magnitude |p| since the last
  /// reset, updated from the current state when called (a run's lifter sensors call it at their
  /// sample interval). Over all cells, steel included, like stress_summary. Collective.
  void update_stress_maxima() override;
  void reset_stress_maxima() override;
  /// Largest tracked von Mises over the liner since the reset, and the reference centre of its
  /// cell (max_von_mises and max_von_mises_at; the energy fields stay 0). Collective.
  StressSummary stress_maxima() const override;
  /// Sets the tracked maxima from another model's (ExplicitLinerMeasures'), one value per mesh
  /// cell in mesh order, so that this model's output shows them.
  void set_stress_maxima(const std::vector<double>& von_mises,
                         const std::vector<double>& abs_pressure);

  /// The internal force vector f_int(u) gathered whole (3 per mesh vertex, mesh vertex order), by
  /// the given method, or (assembled = true) by an independent deal.II FEValues assembly (full
  /// integration only; with mean dilatation it throws std::logic_error). For tests and benchmarks.
  std::vector<double> internal_force(InternalForceMethod method, bool assembled = false) const;
  /// Evaluates the internal force `repetitions` times (the explicit step's hot part); for benchmarks.
  void evaluate_internal_force(InternalForceMethod method, unsigned repetitions);

  // ---- Output ---------------------------------------------------------------------------------
  /// Writes the liner's current state as VTU (one piece per rank plus a .pvtu record): displacement and velocity (nodal), von Mises, pressure, strain energy
  /// density, the tracked maxima max_von_mises and max_abs_pressure (zero when never updated),
  /// material and rank (per cell). Returns the file name to list in a .pvd record.
  std::string write_vtu(const std::string& directory,
                        const std::string& basename,
                        unsigned frame) const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Writes a ParaView .pvd collection of (time, file) pairs; rank 0 writes, the others return.
void write_pvd(const std::string& path,
               const std::vector<std::pair<double, std::string>>& frames,
               MPI_Comm communicator = MPI_COMM_WORLD);

}  // namespace tumbler::structure
