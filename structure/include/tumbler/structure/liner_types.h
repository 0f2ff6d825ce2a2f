#pragma once
/// @file liner_types.h
/// The liner's options, frame, contact surface, energy and error types, shared by the deal.II
/// model (liner_model.h: static solves, MPI-distributed runs, output) and the explicit liner of
/// structure/explicit (the explicit step over the execution policies, CPU and CUDA). Plain C++:
/// no deal.II, no MPI.

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tumbler/meshes/hex_mesh.h"

namespace tumbler::structure {

using Vector3 = std::array<double, 3>;

/// How the axial faces of a slice are held.
enum class AxialConstraint {
  plane_strain,  ///< u_z = 0 on both axial faces: a slice of a liner that is long and loaded alike
  free,          ///< traction-free axial faces (a liner of exactly this length, open ends)
  /// The back face moves with the front face, node for node (u(x, y, z_back) = u(x, y, z_front),
  /// all components): a slice of a long liner under a periodic charge, whose ball leaving one end
  /// comes back at the other onto the same surface. Explicit dynamics on one MPI rank; the axial
  /// faces must match node for node.
  periodic
};
const char* to_string(AxialConstraint);

/// How the explicit solver evaluates internal forces (both give the same numbers to round-off).
enum class InternalForceMethod {
  cell_loop,   ///< Tumbler's own loop over cells with reference shape gradients stored per cell
  matrix_free  ///< deal.II MatrixFree / FEEvaluation (sum factorisation)
};
const char* to_string(InternalForceMethod);

/// How the trilinear hexahedron integrates the rubber.
enum class ElementFormulation {
  mean_dilatation,  ///< 2x2x2 points with the cell's mean volume change (no volumetric locking)
  full_integration  ///< 2x2x2 points, plain: locks volumetrically as nu approaches 1/2
};
const char* to_string(ElementFormulation);

/// Linear solver of the Newton steps.
enum class LinearSolverKind {
  direct,  ///< Trilinos Amesos (KLU): exact; about 2.5x slower than cg_amg on the 54k-DoF pilot slice
  cg_amg  ///< conjugate gradients with Trilinos ML algebraic multigrid (translation modes given)
};
const char* to_string(LinearSolverKind);

/// A fixed displacement component set on a boundary: component_mask bit c holds u_c = 0.
struct DirichletCondition {
  meshes::LinerBoundary boundary;
  unsigned component_mask;  ///< bit 0: x, bit 1: y, bit 2: z
};

/// What holds the liner's bolted face.
enum class ShellModel {
  rigid,  ///< the bolted face is fixed: a rigid shell
  /// The steel shell as an elastic ring (ring_shell.h): the bolted face's nodes move with its inner
  /// surface in x and y (u_z stays 0), the ring takes the rubber's forces on them.
  ring
};
const char* to_string(ShellModel);

/// How the ring is held in a slice.
enum class ShellSupport {
  free,  ///< a free ring (no support; the rigid-body modes are free): for checks
  /// The full-length shell between the heads, which hold its ends circular (diaphragm ends), seen at
  /// one axial position of the slice: a radial foundation per Fourier harmonic from the
  /// full-length cylinder's static response (ring_shell.h), the ring's rotation held by the drive.
  heads
};
const char* to_string(ShellSupport);

/// The steel shell (mantel) behind the bolted face (Shell subsection of a case).
struct ShellOptions {
  ShellModel model = ShellModel::rigid;
  double thickness = 0.02;        ///< [m]
  double youngs_modulus = 210e9;  ///< [Pa]
  double poisson_ratio = 0.3;     ///< [-]
  double density = 7850;          ///< [kg/m^3]
  double damping_ratio = 0.005;   ///< of every elastic mode [-]
  ShellSupport support = ShellSupport::heads;
  double length_between_heads = 1.22;  ///< [m]
  double slice_position = 0.5;         ///< the slice's axial position between the heads, z / L [-]
  /// Fourier harmonics n = 0..harmonics of the ring; 0: the most the bolted face's nodes resolve
  /// (half their count round the circumference), at most the circumference over twice the thickness.
  unsigned harmonics = 0;
};

struct StructureOptions {
  /// Fraction of the critical time step the explicit solver may use, in (0, 1].
  double time_step_safety = 0.9;
  /// Rayleigh damping C = alpha M + beta K (K the tangent at the current state) [1/s], [s].
  double rayleigh_alpha = 0.0;
  double rayleigh_beta = 0.0;
  AxialConstraint axial = AxialConstraint::plane_strain;
  ElementFormulation element = ElementFormulation::mean_dilatation;
  /// With rayleigh_beta > 0 the explicit step uses the cell loop (beta K v is a dual-number pass).
  InternalForceMethod internal_force = InternalForceMethod::cell_loop;
  LinearSolverKind linear_solver = LinearSolverKind::cg_amg;
  /// Newton stops when |R| <= tolerance * max(|R_0|, |f_ext + f_body|) (l2 norms, free DoFs).
  double newton_tolerance = 1e-10;
  unsigned newton_max_iterations = 30;
  ShellOptions shell;
  /// Extra fixed components; when empty the defaults apply: the bolted face fully fixed and, for
  /// plane strain, u_z = 0 on both axial faces.
  std::vector<DirichletCondition> dirichlet;
};

/// Motion of the shell frame and gravity.
struct FrameState {
  double angle = 0.0;                ///< theta [rad], counterclockwise
  double omega = 0.0;                ///< [rad/s]
  double omega_dot = 0.0;            ///< [rad/s^2]
  Vector3 gravity{0.0, -9.81, 0.0};  ///< in the inertial frame [m/s^2]
};

/// The charge-contact surface as the coupler sees it: the exposed faces of the mesh split into
/// triangles whose vertices are mesh vertices. Identical on every rank.
struct ContactSurface {
  std::vector<std::uint32_t> mesh_vertex;         ///< per surface vertex: its HexMesh vertex
  std::vector<Vector3> reference_position;        ///< per surface vertex, shell frame [m]
  std::vector<std::array<std::uint64_t, 3>> dof;  ///< per surface vertex: global DoF of x, y, z
  std::vector<std::array<std::uint32_t, 3>>
      triangles;                             ///< surface-vertex indices; normal into the mill
  std::vector<std::uint32_t> triangle_face;  ///< per triangle: index into HexMesh::faces
  std::size_t vertex_count() const { return mesh_vertex.size(); }
};

struct StressSummary {
  double max_von_mises = 0.0;              ///< largest cell-average Cauchy von Mises stress [Pa]
  Vector3 max_von_mises_at{};              ///< reference centre of that cell [m]
  double max_strain_energy_density = 0.0;  ///< [J/m^3]
  double strain_energy = 0.0;              ///< [J]
  /// The smallest Gauss-point volume ratio det F over the cells (1 unloaded, 0 inverted) and the
  /// reference centre of its cell: how near the rubber is to inverting.
  double smallest_volume_ratio = 1.0;
  Vector3 smallest_volume_ratio_at{};
};

/// The explicit step's margin at the current deformation: Irons' node-wise bound (explicit_stability.h)
/// with the tangent K_e(u) of every strained cell in place of K_e(0). Compressed Blatz-Ko rubber
/// stiffens steeply (its bulk tangent grows about as J^(-2 beta - 1), beta = nu / (1 - 2 nu)), so a
/// step stable at the reference state need not be stable in a ball's contact patch.
struct StepMargin {
  double critical_time_step = 0.0;   ///< least over the nodes at the current state [s]
  Vector3 critical_node{};           ///< reference position of that node [m]
  double largest_stiffening = 1.0;   ///< largest lambda_e(u) / lambda_e(0) over the cells [-]
  Vector3 stiffest_cell{};           ///< reference centre of that cell [m]
  std::uint64_t strained_cells = 0;  ///< cells strained beyond the floor, whose tangent was taken
};

/// Energies at the last completed integer step t_n = time() - time_step() (after a step the
/// state holds u^{n+1} and v^{n+1/2}; both energies are evaluated at step n).
struct EnergyReport {
  double kinetic = 0.0;              ///< (1/2) v^T M v, v^n = (v^{n-1/2} + v^{n+1/2}) / 2 [J]
  double strain = 0.0;               ///< integral of W [J]
  double external_work = 0.0;        ///< work of the surface forces since the last reset [J]
  double damping_dissipation = 0.0;  ///< work of the Rayleigh forces since the last reset [J]
  double body_force_work = 0.0;      ///< work of the frame's body forces since the last reset [J]
};

/// A deformation the material cannot take (det F <= 0): where it happened.
class InvertedElementError : public std::runtime_error {
 public:
  InvertedElementError(const std::string& message, Vector3 where)
      : std::runtime_error(message), where_(where) {}
  const Vector3& where() const noexcept { return where_; }

 private:
  Vector3 where_;
};

/// A time step above the stable one; the message gives the stable value.
class TimeStepError : public std::invalid_argument {
 public:
  TimeStepError(const std::string& message, double stable)
      : std::invalid_argument(message), stable_(stable) {}
  double stable() const noexcept { return stable_; }

 private:
  double stable_;
};

}  // namespace tumbler::structure
