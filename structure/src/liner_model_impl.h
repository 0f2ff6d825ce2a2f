#pragma once
/// @file liner_model_impl.h
/// Internal: the state of LinerModel, shared by its source files (setup and the periodic ties in
/// liner_model_setup.cc, explicit dynamics in liner_model_step.cc, measures in
/// liner_model_measures.cc, the critical step at the current state in liner_model_stability.cc,
/// Newton in static_solver.cc, the deal.II matrix-free operator in matrix_free_force.cc, point
/// probes and stress maxima in liner_probes.cc, output in liner_output.cc).

#include <deal.II/base/index_set.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <array>
#include <map>
#include <memory>
#include <vector>

#include "tumbler/structure/explicit_stability.h"
#include "tumbler/structure/kernel/hex_cell_kernel.h"
#include "tumbler/structure/liner_model.h"

namespace tumbler::structure {

using DistributedVector = dealii::LinearAlgebra::distributed::Vector<double>;
using detail::kCellDofs;
using detail::kInverseJacobianPerCell;
using detail::kNodes;
using detail::kQuadPoints;

/// A locally owned node: local indices of its three DoFs in the distributed vectors, its
/// reference position, and its lumped mass.
struct OwnedNode {
  unsigned dof[3];
  Vector3 X;
  double mass;
  double
      cell_stiffness;  ///< C_i of explicit_stability.h: sum of lambda_e m_{e,i} over its cells [N/m]
  bool fixed[3];
};

struct LifterSensor {
  LifterSensorDefinition definition;
  LifterSensorNodes nodes;  ///< inside_cells: indices into Impl's owned-cell arrays
};

/// A point probe. Only the rank owning the holding cell has owned = true and the cell data; the
/// others contribute zeros to the reading's sum.
struct PointProbe {
  Vector3 point{};
  Vector3 direction{};  ///< unit gauge direction
  bool owned = false;
  unsigned cell = 0;                  ///< owned-cell index of the holding cell
  double shape[kNodes] = {};          ///< N_a at the point
  double gradients[kNodes * 3] = {};  ///< dN_a/dX_d at the point (reference configuration)
};

class LinerModel::Impl {
 public:
  Impl(const meshes::HexMesh& mesh,
       const std::array<MaterialParameters, 3>& materials,
       const StructureOptions& options,
       MPI_Comm communicator);

  // --- setup
  void build_triangulation(const meshes::HexMesh& mesh);
  void distribute_dofs();
  void build_cell_data();
  /// group_* and dof_share* from the cell arrays (called by build_cell_data).
  void build_cell_groups();
  void build_nodes_and_surface(const meshes::HexMesh& mesh);
  void setup_matrix_free();

  // --- evaluation
  /// f = f_int(u) [+ beta K v] over the owned cells, then compress(add). u (and v) must have
  /// their ghost values updated.
  void model_force_by_cell_loop(const DistributedVector& u,
                                const DistributedVector* v,
                                double beta,
                                DistributedVector& f) const;
  /// The internal forces of cell group g into grouped_cell_force (and group_inverted, and
  /// cell_inverted_at for its cells when it is set): the group's cells in SIMD lanes, or one by one
  /// when any of them inverts, to say where.
  void group_elastic_force(const DistributedVector& u, std::size_t g) const;
  void model_force_matrix_free(const DistributedVector& u, DistributedVector& f) const;
  /// FEValues assembly of the raw internal force (all DoFs, no constraints), for the check.
  void model_force_assembled(const DistributedVector& u, DistributedVector& f) const;
  void model_internal_force(InternalForceMethod method, DistributedVector& f) const;
  /// Strain energy of a displacement state [J].
  double strain_energy_of(const DistributedVector& u) const;
  /// Body acceleration of the frame at position x with velocity v (shell frame).
  Vector3 body_acceleration(const Vector3& x, const Vector3& v) const;
  /// Inverted cells are recorded during a loop and raised after it on every rank together
  /// (raise_if_inverted is collective), so that no rank waits in a collective call while another
  /// has thrown.
  struct Inversion {
    long cell = -1;  ///< owned-cell index of the first inverted cell, -1 when none
    int q = -1;
    Vector3 where{0, 0, 0};
  };
  void note_inverted(Inversion& record, unsigned owned_cell, int q) const;
  void raise_if_inverted(const Inversion& record) const;

  /// A nodal vector at the surface vertices (plus the reference positions), whole on every rank.
  std::vector<double> gather_surface(const DistributedVector& values, bool add_reference) const;
  /// Sums a per-mesh-vertex array (3 per vertex) filled for owned vertices over all ranks.
  void sum_over_ranks(std::vector<double>& values) const;
  double sum_over_ranks(double value) const;
  /// The largest of the ranks' values and the position that goes with it (MAXLOC, then the
  /// winning rank broadcasts its position); collective.
  void largest_over_ranks(double local_value,
                          const Vector3& local_at,
                          double* value,
                          Vector3* at) const;

  /// The 24 nodal values of owned cell c (uu with its ghost values updated).
  void gather_cell(const DistributedVector& uu, std::size_t c, double* ue) const;
  /// Cell averages of stress and energy of owned cell c at uu; false when det F <= 0 there.
  bool owned_cell_stress(const DistributedVector& uu, std::size_t c, detail::CellStress* out) const;
  /// Calls visit(c, stress) for every owned cell at uu (ghost values updated), the one place that
  /// evaluates the cell stresses for the measures and the output. Inverted cells are skipped and
  /// raised after the loop on every rank (collective).
  /// The stresses are evaluated in parallel, then visited in cell order (so sums over them do
  /// not depend on the thread count).
  template <class Visit>
  void for_each_cell_stress(const DistributedVector& uu, Visit&& visit) const {
    const long n = static_cast<long>(cell_material.size());
    cell_stress_scratch.resize(std::size_t(n));
    cell_stress_valid.resize(std::size_t(n));
#pragma omp parallel for schedule(static)
    for (long c = 0; c < n; ++c)
      cell_stress_valid[std::size_t(c)] =
          owned_cell_stress(uu, std::size_t(c), &cell_stress_scratch[std::size_t(c)]);
    Inversion inverted;
    for (std::size_t c = 0; c < std::size_t(n); ++c) {
      if (cell_stress_valid[c])
        visit(c, cell_stress_scratch[c]);
      else
        note_inverted(inverted, static_cast<unsigned>(c), -1);
    }
    raise_if_inverted(inverted);
  }

  MPI_Comm comm;
  StructureOptions options;
  bool mean_dilatation = true;  ///< options.element == mean_dilatation
  std::array<MaterialConstants, 3> materials;

  dealii::parallel::distributed::Triangulation<3> triangulation;
  dealii::FESystem<3> fe;
  dealii::DoFHandler<3> dof_handler;
  dealii::MappingQ1<3> mapping;
  dealii::IndexSet owned_dofs, relevant_dofs;
  dealii::AffineConstraints<double> constraints;  ///< homogeneous Dirichlet conditions
  /// The static solve's: the Dirichlet conditions and, for a periodic slice, each follower DoF
  /// equal to its leader's (build_periodic_ties).
  dealii::AffineConstraints<double> static_constraints;
  std::shared_ptr<const dealii::Utilities::MPI::Partitioner> partitioner;
  std::unique_ptr<dealii::MatrixFree<3, double>> matrix_free;

  // Owned cells, in the order of the cell loop.
  std::vector<unsigned> cell_local_dofs;  ///< 24 per cell, local indices in the vectors
  std::vector<dealii::types::global_dof_index> cell_global_dofs;  ///< 24 per cell
  std::vector<double> cell_inverse_jacobians;  ///< kInverseJacobianPerCell per cell
  std::vector<double> cell_jxw;                ///< 8 per cell
  std::vector<unsigned char> cell_material;    ///< index into materials
  std::vector<Vector3> cell_center;            ///< reference centre
  std::vector<std::uint32_t> cell_vertices;    ///< 8 mesh vertex indices per cell
  std::vector<unsigned> cell_active_index;     ///< deal.II active_cell_index, for cell data output
  /// Irons' bound at the reference state: lambda_e, the largest eigenvalue of M_e^-1 K_e(0) [1/s^2],
  /// and the cell's lumped mass shares m_{e,a} (8 per cell) [kg].
  std::vector<double> cell_lambda, cell_node_mass;
  /// lambda_e of owned cell c at its nodal displacements ue (24): the largest eigenvalue of
  /// M_e^-1 K_e(ue), with the tangent at that deformation (cell_node_mass set); infinity when a
  /// Gauss point has det F <= 0.
  double cell_lambda_at(std::size_t c, const double* ue) const;
  /// The same cells in groups of kLanes of one material (cell_lanes.h), for the explicit cell loop:
  /// group g holds cells group_cells[kLanes g + l], its last group per material padded by
  /// repeating a cell, and their reference geometry lane by lane.
  std::vector<unsigned> group_cells;
  std::vector<unsigned char> group_size, group_material;
  std::vector<detail::Lanes> group_inverse_jacobians;  ///< kInverseJacobianPerCell per group
  std::vector<detail::Lanes> group_jxw;                ///< kQuadPoints per group
  /// The groups' dof indices lane-major: group_local_dofs[(kCellDofs g + i) kLanes + l] is dof i
  /// of the cell in lane l of group g.
  std::vector<unsigned> group_local_dofs;
  /// Owned cell c is lane cell_slot[c] % kLanes of group cell_slot[c] / kLanes (a padding repeat
  /// is not its slot).
  std::vector<unsigned> cell_slot;
  /// Where force component i of owned cell c lies in grouped_cell_force.
  std::size_t force_position(std::size_t c, int i) const {
    const std::size_t slot = cell_slot[c];
    return ((slot / detail::kLanes) * kCellDofs + std::size_t(i)) * detail::kLanes +
           slot % detail::kLanes;
  }
  /// For each local vector entry k (owned, then ghost), the positions in grouped_cell_force of the
  /// cells' shares, in cell order: dof_share[dof_share_start[k]] .. dof_share[dof_share_start[k + 1] - 1].
  /// Each entry sums its shares in parallel in the order a serial scatter would add them.
  std::vector<unsigned> dof_share_start, dof_share;
  /// Running maxima of the cell von Mises stress and of |pressure| since the last reset [Pa].
  std::vector<double> cell_max_von_mises, cell_max_abs_pressure;

  std::vector<OwnedNode> nodes;  ///< owned nodes
  /// AxialConstraint::periodic: per node, the node it follows (its twin on the front face, for a
  /// node of the back face) or -1, the node that follows it or -1; and the ties (leader, follower) in leader order. A leader moves
  /// under the forces and mass of both; its follower takes its displacement and velocity.
  std::vector<std::int32_t> node_leader, node_follower;
  std::vector<std::pair<unsigned, unsigned>> periodic_ties;
  void build_periodic_ties(const meshes::HexMesh& mesh);
  /// Sets every follower's u, v and v_previous to its leader's.
  void copy_to_followers();
  std::vector<std::int32_t> node_of_mesh_vertex;  ///< index into nodes, -1 when not owned here
  std::uint32_t mesh_vertex_count = 0;
  std::vector<Vector3> mesh_vertices;  ///< reference positions of all mesh vertices
  std::vector<std::array<std::uint32_t, kNodes>> mesh_cell_keys;  ///< sorted vertices per mesh cell
  std::vector<std::uint32_t> cell_mesh_index;  ///< per owned cell its mesh cell (set when needed)
  std::vector<std::uint8_t> vertex_on_bolted_face;
  double added_mass = 0.0;  ///< contact-surface mass scaling, summed over ranks [kg]
  /// The oscillator of a contact-surface node under a contact spring and dashpot.
  /// Node n's oscillator (explicit_stability.h); the contact spring and dashpot only on the
  /// contact surface.
  NodeOscillator node_oscillator(const OwnedNode& node,
                                 bool with_contact,
                                 double contact_stiffness,
                                 double contact_damping) const;
  /// The mass the contact-surface nodes lack for stability at dt (with time_step_safety), summed
  /// over the ranks, or infinity when a node inside is unstable at dt; with raise, the owned
  /// nodes to scale and their stable masses.
  double surface_mass_deficit(double dt,
                              double contact_stiffness,
                              double contact_damping,
                              std::vector<std::pair<std::size_t, double>>* raise) const;
  /// eps * sqrt(sum over cells of (P-wave modulus * volume^(2/3))^2): the size of the round-off in
  /// an assembled force vector [N].
  double round_off_force = 0.0;

  ContactSurface surface;
  std::vector<int> surface_node;      ///< per surface vertex: index into nodes or -1
  std::vector<char> node_on_surface;  ///< per owned node: 1 on the contact surface
  std::vector<double> surface_forces;

  // Explicit state.
  DistributedVector u, v, v_previous, f, f_external;
  double dt = 0.0, dt_previous = 0.0, t = 0.0;
  std::uint64_t steps_since_start = 0;  ///< steps since the velocity was last set
  double last_power[4] = {0, 0, 0,
                          0};  ///< external, damping, body, internal power at the last step [W]
  unsigned rank_count = 1;
  std::uint64_t steps = 0;
  bool started = false;  ///< false until the first step (which advances v by half a step)
  FrameState frame;
  /// The frame's gravity R(-theta) g, kept with frame by set_frame (not per node and step).
  Vector3 frame_gravity{0.0, -9.81, 0.0};
  EnergyReport work;
  /// model_force_by_cell_loop's scratch: the cells' 24 force components in the groups' lane-major layout
  /// (force_position), whether a group had an inverted cell, and, for the cells of such a group,
  /// the quadrature point at which each inverted (-1 when it did not).
  mutable std::vector<double> grouped_cell_force;
  mutable std::vector<unsigned char> group_inverted;
  mutable std::vector<int> cell_inverted_at;
  /// for_each_cell_stress's scratch: each cell's stress, and whether it could be evaluated.
  mutable std::vector<detail::CellStress> cell_stress_scratch;
  mutable std::vector<unsigned char> cell_stress_valid;
  /// step()'s scratch: the four powers of each block of nodes, summed in block order.
  mutable std::vector<std::array<double, 4>> block_power;
  mutable double strain_at_reset = 0.0;  ///< strain energy when the work counters were reset [J]
  mutable bool strain_reset_pending = false;

  std::vector<LifterSensor> sensors;
  std::vector<PointProbe> probes;
};

}  // namespace tumbler::structure
