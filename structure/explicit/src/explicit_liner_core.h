#pragma once
/// @file explicit_liner_core.h
/// Internal: the explicit liner's arrays and loops over an execution policy (cpu_execution.h or
/// cuda_execution.cuh), written once. A cell group holds `lanes` cells of one material, evaluated
/// together in the scalar type V: detail::Lanes on the CPU (the SIMD lanes), double on the GPU (a
/// cell a group; its force pass a thread per Gauss point, CellForcePass). The per-cell, per-DoF and per-node laws are the TUMBLER_HD functions below;
/// the loops are Exec::for_each, sum_of, sums_of and sums_into, so the sums have one order on
/// every thread count.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "tumbler/execution/host_device.h"
#include "tumbler/execution/sums.h"
#include "tumbler/structure/explicit/explicit_liner.h"
#include "tumbler/structure/kernel/hex_cell_kernel.h"

namespace tumbler::structure {

namespace explicit_detail {

using detail::kCellDofs;
using detail::kInverseJacobianPerCell;
using detail::kQuadPoints;

/// Lane l of a cell-group value: V = double (one lane) or detail::Lanes.
template <class V>
struct LaneAccess;
template <>
struct LaneAccess<double> {
  static constexpr int lanes = 1;
  static TUMBLER_HD_INLINE void set(double& x, int, double value) { x = value; }
};
#if !defined(__CUDACC__)
template <>
struct LaneAccess<detail::Lanes> {
  static constexpr int lanes = detail::kLanes;
  static inline void set(detail::Lanes& x, int l, double value) { x.set(l, value); }
};
#endif

/// The cell groups where the backend keeps them (host or device memory).
template <class V>
struct CellView {
  const std::uint32_t* dofs;     ///< kCellDofs per cell, lane-major
  const std::uint32_t* cells;    ///< the cell in each lane
  const std::uint8_t* size;      ///< the group's real cells (the rest repeat its last)
  const std::uint8_t* material;  ///< per group
  const V* inverse_jacobians;    ///< kInverseJacobianPerCell per group
  const V* jxw;                  ///< kQuadPoints per group
  MaterialConstants materials[3];
  bool mean_dilatation;
};

/// The reference geometry of the cell in lane l of group g, as one cell's arrays.
template <class V>
TUMBLER_HD_INLINE void lane_geometry(
    const CellView<V>& c, int g, int l, double* Jinv, double* jxw) {
  constexpr int L = LaneAccess<V>::lanes;
  const double* J = reinterpret_cast<const double*>(c.inverse_jacobians);
  const double* w = reinterpret_cast<const double*>(c.jxw);
  for (int i = 0; i < kInverseJacobianPerCell; ++i)
    Jinv[i] = J[(std::size_t(g) * kInverseJacobianPerCell + i) * L + l];
  for (int q = 0; q < kQuadPoints; ++q)
    jxw[q] = w[(std::size_t(g) * kQuadPoints + q) * L + l];
}

/// The cell in lane l of group g alone, in double (with beta K v when beta > 0): its forces into
/// the group's lane l of `force`; returns -1 or the Gauss point where it inverts.
template <class V>
TUMBLER_HD_INLINE int lane_force(const CellView<V>& c,
                                 const double* u,
                                 const double* v,
                                 double beta,
                                 int g,
                                 int l,
                                 double* force) {
  constexpr int L = LaneAccess<V>::lanes;
  double Jinv[kInverseJacobianPerCell], jxw[kQuadPoints], ue[kCellDofs], ve[kCellDofs],
      fe[kCellDofs] = {};
  lane_geometry(c, g, l, Jinv, jxw);
  const std::uint32_t* idx = c.dofs + std::size_t(g) * kCellDofs * L;
  for (int i = 0; i < kCellDofs; ++i) {
    ue[i] = u[idx[i * L + l]];
    ve[i] = beta > 0.0 ? v[idx[i * L + l]] : 0.0;
  }
  const int bad = detail::cell_damped_force(c.materials[c.material[g]], c.mean_dilatation, Jinv,
                                            jxw, ue, beta > 0.0 ? ve : nullptr, beta, fe);
  for (int i = 0; i < kCellDofs; ++i)
    force[(std::size_t(g) * kCellDofs + i) * L + l] = fe[i];
  return bad;
}

/// Group g's internal forces into `force` (kCellDofs per cell, lane-major), and into cell_bad each
/// of its cells' verdict: -1, or the Gauss point where it inverts. The elastic force takes the whole group in V; Rayleigh's beta K v (a dual pass) and a
/// group with an inverted cell go lane by lane in double, to say which cell.
template <class V>
TUMBLER_HD_INLINE void group_force(const CellView<V>& c,
                                   const double* u,
                                   const double* v,
                                   double beta,
                                   int g,
                                   double* force,
                                   int* cell_bad) {
  constexpr int L = LaneAccess<V>::lanes;
  if (beta <= 0.0) {
    const std::uint32_t* idx = c.dofs + std::size_t(g) * kCellDofs * L;
    V ue[kCellDofs], fe[kCellDofs];
    for (int i = 0; i < kCellDofs; ++i)
      for (int l = 0; l < L; ++l)
        LaneAccess<V>::set(ue[i], l, u[idx[i * L + l]]);
    const int bad =
        detail::cell_elastic_force(c.materials[c.material[g]], c.mean_dilatation,
                                   c.inverse_jacobians + std::size_t(g) * kInverseJacobianPerCell,
                                   c.jxw + std::size_t(g) * kQuadPoints, ue, fe);
    if (bad < 0) {
      V* out = reinterpret_cast<V*>(force) + std::size_t(g) * kCellDofs;
      for (int i = 0; i < kCellDofs; ++i)
        out[i] = fe[i];
      for (int l = 0; l < c.size[g]; ++l)
        cell_bad[c.cells[std::size_t(g) * L + l]] = -1;
      return;
    }
    if (L == 1) {
      cell_bad[c.cells[g]] = bad;
      return;
    }
  }
  for (int l = 0; l < c.size[g]; ++l)
    cell_bad[c.cells[std::size_t(g) * L + l]] = lane_force(c, u, v, beta, g, l, force);
}

/// The cells' force pass of a backend: each group's forces into `force` and each cell's verdict
/// into cell_bad (group_force), a group per call of Exec::for_each. A backend may specialize it
/// (the CUDA backend takes a thread per Gauss point: cell_forces_by_gauss_points.cuh).
template <class Exec, class V>
struct CellForcePass {
  static void run(const CellView<V>& c,
                  int groups,
                  const double* u,
                  const double* v,
                  double beta,
                  double* force,
                  int* cell_bad) {
    Exec::for_each(groups,
                   [=] TUMBLER_LAMBDA(int g) { group_force(c, u, v, beta, g, force, cell_bad); });
  }
};

/// DoF k's internal force: its cells' shares in cell order.
TUMBLER_HD_INLINE double gathered_force(const std::uint32_t* share_start,
                                        const std::uint32_t* share,
                                        const double* force,
                                        int k) {
  double sum = 0.0;
  for (std::uint32_t e = share_start[k]; e < share_start[k + 1]; ++e)
    sum += force[share[e]];
  return sum;
}

/// The turning frame's body acceleration at x with velocity v (shell frame):
/// R(-theta) g + omega^2 (x, y, 0) - 2 omega e_z x v - omega_dot e_z x x.
struct FrameTerms {
  double gravity[3];  ///< R(-theta) g
  double omega, omega_dot;
};
TUMBLER_HD_INLINE void body_acceleration(const FrameTerms& f,
                                         const double* x,
                                         const double* vel,
                                         double* b) {
  const double w = f.omega, wd = f.omega_dot;
  b[0] = f.gravity[0] + w * w * x[0] + 2.0 * w * vel[1] + wd * x[1];
  b[1] = f.gravity[1] + w * w * x[1] - 2.0 * w * vel[0] - wd * x[0];
  b[2] = f.gravity[2];
}

/// The nodes on the device, and the state the step advances.
struct NodeView {
  const double* X;             ///< 3 per node
  const double* mass;          ///< per node
  const std::uint8_t* held;    ///< bit d: component d held
  const std::int32_t* leader;  ///< per node, -1 unless it follows another
  const std::int32_t* follower;
  const double* f_ext;         ///< 3 per node: the surface forces at their nodes, zero elsewhere
  const double* f_int;         ///< 3 per node
  const std::int32_t* driven;  ///< per node: its index among the nodes the shell moves, or -1
  const double* driven_u;      ///< 3 per driven node: its displacement at the step's end
  double* u;
  double* v;
  double* v_previous;
};

/// A node's power in a step: external, damping, body, internal [W].
using NodePowers = execution::Sums<4>;

struct StepTerms {
  FrameTerms frame;
  double dt;     ///< this step
  double h;      ///< the velocity's step, (dt_previous + dt) / 2, or dt / 2 on the first
  double alpha;  ///< Rayleigh mass-proportional damping [1/s]
  bool started;
};

TUMBLER_HD_INLINE double external_force(const NodeView& n, int k, int d) {
  return n.f_ext[3 * k + d];
}

/// Node k's velocity v^{n-1/2} into vel and its body acceleration at its current position into b.
TUMBLER_HD_INLINE void node_body_acceleration(
    const NodeView& n, const StepTerms& s, int k, double* vel, double* b) {
  double x[3];
  for (int d = 0; d < 3; ++d) {
    x[d] = n.X[3 * k + d] + n.u[3 * k + d];
    vel[d] = n.v[3 * k + d];
  }
  body_acceleration(s.frame, x, vel, b);
}

/// One central-difference update of node k (a follower waits for follower_update):
/// a^n = M^-1 (f_ext + f_body - f_int - alpha M v^{n-1/2}); v^{n+1/2} = v^{n-1/2} + h a^n; a tied
/// pair moves as one node (both masses, both nodes' forces; the body force per unit mass does not
/// depend on z). Returns its powers at v^n = (v^{n-1/2} + v^{n+1/2}) / 2: external, damping, body,
/// internal.
TUMBLER_HD_INLINE NodePowers node_update(const NodeView& n, const StepTerms& s, int k) {
  const int j = n.driven[k];
  if (j >= 0) {
    // The shell moves it (its mass is the shell's); its forces do work at the shell's velocity.
    double vel[3], b[3];
    node_body_acceleration(n, s, k, vel, b);
    NodePowers p = NodePowers::zero();
    for (int d = 0; d < 3; ++d) {
      const int i = 3 * k + d;
      const double target = n.driven_u[3 * j + d], v_old = vel[d];
      const double v_new = (target - n.u[i]) / s.dt;
      n.v_previous[i] = v_old;
      n.v[i] = v_new;
      n.u[i] = target;
      const double vn = s.started ? 0.5 * (v_old + v_new) : v_old;
      p.v[0] += external_force(n, k, d) * vn;
      p.v[1] += s.alpha * n.mass[k] * v_old * vn;
      p.v[2] += n.mass[k] * b[d] * vn;
      p.v[3] += n.f_int[i] * vn;
    }
    return p;
  }
  if (n.leader[k] >= 0)
    return NodePowers::zero();
  const int twin = n.follower[k];
  const double mass = twin >= 0 ? n.mass[k] + n.mass[twin] : n.mass[k];
  double vel[3], b[3];
  node_body_acceleration(n, s, k, vel, b);
  double external_power = 0, internal_power = 0, body_power = 0, damping_power = 0;
  for (int d = 0; d < 3; ++d) {
    const int i = 3 * k + d;
    const double v_old = vel[d];
    const double external_i = external_force(n, k, d), internal_i = n.f_int[i];
    const double pair_force = twin >= 0 ? external_force(n, twin, d) - n.f_int[3 * twin + d] : 0.0;
    double v_new = 0.0;
    if (!((n.held[k] >> d) & 1u))
      v_new =
          v_old + s.h * ((external_i - internal_i + pair_force) / mass + b[d] - s.alpha * v_old);
    n.v_previous[i] = v_old;
    n.v[i] = v_new;
    n.u[i] += s.dt * v_new;
    const double vn = s.started ? 0.5 * (v_old + v_new) : v_old;
    external_power += external_i * vn;
    internal_power += internal_i * vn;
    body_power += n.mass[k] * b[d] * vn;
    damping_power += s.alpha * n.mass[k] * v_old * vn;
  }
  return NodePowers{{external_power, damping_power, body_power, internal_power}};
}

/// Follower k takes its leader's new velocity and displacement; its own forces and mass do work
/// at that velocity. (After node_update over all nodes: a leader is never a follower.)
TUMBLER_HD_INLINE NodePowers follower_update(const NodeView& n, const StepTerms& s, int k) {
  NodePowers p = NodePowers::zero();
  const int leader = n.leader[k];
  if (leader < 0 || n.driven[k] >= 0)
    return p;
  double vel[3], b[3];
  node_body_acceleration(n, s, k, vel, b);
  for (int d = 0; d < 3; ++d) {
    const int i = 3 * k + d, li = 3 * leader + d;
    const double v_old = vel[d], v_new = n.v[li];
    n.v_previous[i] = v_old;
    n.v[i] = v_new;
    n.u[i] = n.u[li];
    const double vn = s.started ? 0.5 * (v_old + v_new) : v_old;
    p.v[0] += external_force(n, k, d) * vn;
    p.v[3] += n.f_int[i] * vn;
    p.v[2] += n.mass[k] * b[d] * vn;
    p.v[1] += s.alpha * n.mass[k] * v_old * vn;
  }
  return p;
}

/// The work counters after a step with velocity step h: work[0..3] += h times the step's powers
/// (moved and followed, as node_update returns them), work[4..7] = the powers.
TUMBLER_HD_INLINE void count_step_work(const NodePowers* powers, double h, double* work) {
  const NodePowers p = powers[0] + powers[1];
  for (int k = 0; k < 4; ++k) {
    work[k] += h * p.v[k];
    work[4 + k] = p.v[k];
  }
}

/// The force on driven node k that would accelerate it, x and y (2 values from out): external,
/// less internal, the body force m b, less the damping alpha m v^{n-1/2}.
TUMBLER_HD_INLINE void driven_node_force(const NodeView& n,
                                         const StepTerms& s,
                                         int k,
                                         double* out) {
  double vel[3], b[3];
  node_body_acceleration(n, s, k, vel, b);
  const double m = n.mass[k];
  for (int d = 0; d < 2; ++d)
    out[d] = external_force(n, k, d) - n.f_int[3 * k + d] + m * b[d] - s.alpha * m * vel[d];
}

}  // namespace explicit_detail

/// What ExplicitLiner asks of a backend.
class ExplicitLiner::Core {
 public:
  virtual ~Core() = default;
  enum class Field { u, v, v_previous, f_int };
  virtual void set_masses(const std::vector<double>& mass) = 0;
  virtual void set_surface_forces(const std::vector<double>& forces) = 0;
  /// The surface forces as they stand in the backend's memory, onto their nodes.
  virtual void scatter_surface_forces() = 0;
  virtual ExplicitLiner::SurfaceArrays surface_arrays() = 0;
  /// The surface forces, 3 per surface vertex, copied to the host.
  virtual void download_surface_forces(std::vector<double>& forces) const = 0;
  /// f_int(u) (+ beta K v) into f_int; returns -1 or the first cell (in mesh order) that inverts,
  /// and its Gauss point in *q.
  virtual long internal_force(double beta, int* q) = 0;
  /// A step's internal force without waiting for its verdict: the count of inverted cells stays
  /// in the backend's memory, with the step and time of the first one since take_inversion.
  /// While a cell is inverted, f_int and the state are left as they are (the gather and
  /// advance do nothing), so the state stays that of the step before.
  virtual void step_force(double beta, std::uint64_t step, double t) = 0;
  /// The first inversion step_force met since the last call (found false if none), and forgets it.
  struct Inversion {
    bool found = false;
    std::uint64_t step = 0;
    double t = 0;
    long cell = -1;  ///< the first inverted cell in mesh order, at the state now
    int q = -1;      ///< and its Gauss point
  };
  virtual Inversion take_inversion() = 0;
  /// The nodes' update after step_force, and the work counters' (count_step_work): on the
  /// device the host does not wait for it.
  virtual void advance(const explicit_detail::StepTerms& terms) = 0;
  /// The work since the last reset, external, damping, body, internal [J], then the last step's
  /// powers in the same order [W].
  using WorkCounters = std::array<double, 8>;
  virtual WorkCounters work_counters() const = 0;
  virtual void set_work_counters(const WorkCounters& counters) = 0;
  /// After step_force: the driven nodes' forces (driven_node_force, 2 per driven node).
  virtual void driven_forces(const explicit_detail::StepTerms& terms, std::vector<double>& out) = 0;
  /// The driven nodes' displacements at the coming step's end (3 each), which advance moves them to.
  virtual void set_driven_displacements(const std::vector<double>& u) = 0;
  virtual void download(Field field, std::vector<double>& values) const = 0;
  virtual void upload(Field field, const std::vector<double>& values) = 0;
  /// X + u (positions) or v at the surface vertices, 3 each.
  virtual std::vector<double> surface_values(bool positions) const = 0;
  /// The strain energy of u - back v [J]; NaN when a cell inverts there, and then the first such
  /// cell (in mesh order) in *inverted_cell.
  virtual double strain_energy(double back, long* inverted_cell) const = 0;
  /// (1/2) sum m v_n^2 with v_n = v (mode 0), v_previous (1) or their mean (2) [J].
  virtual double kinetic_energy(int mode) const = 0;
  /// Every cell's stress at u, in mesh cell order, copied to the host (NaN for an inverted cell).
  virtual void cell_stresses(std::vector<ExplicitLiner::CellStressValues>& out) const = 0;
};

/// The backend over execution policy Exec, cell groups in V.
template <class Exec, class V>
class ExplicitLinerCore final : public ExplicitLiner::Core {
 public:
  template <class T>
  using Buffer = typename Exec::template Buffer<T>;
  static constexpr int kLanes = explicit_detail::LaneAccess<V>::lanes;

  explicit ExplicitLinerCore(const ExplicitLinerSetup& s) {
    const CellGroups g = make_cell_groups(s, kLanes);
    groups_ = int(g.group_count);
    cells_ = int(s.cell_count);
    nodes_ = int(s.node_count);
    surface_count_ = int(s.surface.vertex_count());
    group_dofs_.upload(g.dofs);
    group_cells_.upload(g.cells);
    group_size_.upload(g.size);
    group_material_.upload(g.material);
    group_inverse_jacobians_.upload(as_lanes(g.inverse_jacobians));
    group_jxw_.upload(as_lanes(g.jxw));
    share_start_.upload(g.share_start);
    share_.upload(g.share);
    group_force_.resize(std::size_t(groups_) * explicit_detail::kCellDofs);
    cell_bad_.upload(std::vector<int>(s.cell_count, -1));
    cell_stress_.resize(s.cell_count);
    for (int m = 0; m < 3; ++m)
      materials_[m] = s.materials[std::size_t(m)];
    mean_dilatation_ = s.mean_dilatation;

    std::vector<double> X(3 * s.node_count);
    for (std::size_t k = 0; k < s.node_count; ++k)
      for (int d = 0; d < 3; ++d)
        X[3 * k + std::size_t(d)] = s.reference_position[k][std::size_t(d)];
    X_.upload(X);
    mass_.upload(s.mass);
    held_.upload(s.held);
    leader_.upload(s.leader);
    follower_.upload(s.follower);
    std::vector<std::int32_t> surface_node(s.surface.mesh_vertex.begin(),
                                           s.surface.mesh_vertex.end());
    surface_node_.upload(surface_node);
    surface_force_.upload(std::vector<double>(3 * s.surface.vertex_count(), 0.0));
    driven_count_ = int(s.driven_node.size());
    driven_.upload(s.driven_index);
    std::vector<std::int32_t> driven_node(s.driven_node.begin(), s.driven_node.end());
    driven_node_.upload(driven_node);
    driven_u_.upload(std::vector<double>(3 * s.driven_node.size(), 0.0));
    driven_out_.resize(2 * s.driven_node.size());
    surface_out_.resize(3 * s.surface.vertex_count());
    const std::vector<double> zero(3 * s.node_count, 0.0);
    for (Buffer<double>* b : {&u_, &v_, &v_previous_, &f_int_, &f_ext_})
      b->upload(zero);
    step_powers_.resize(2);
    set_work_counters(WorkCounters{});
    inverted_count_.upload({execution::Sums<1>::zero()});
    first_inversion_.upload({-1.0, 0.0});
  }

  void set_masses(const std::vector<double>& mass) override { mass_.upload(mass); }
  /// The forces at their nodes (a dense array the node update reads without an index).
  void set_surface_forces(const std::vector<double>& forces) override {
    surface_force_.upload(forces);
    scatter_surface_forces();
  }
  void scatter_surface_forces() override {
    const std::int32_t* node = surface_node_.data();
    const double* from = surface_force_.data();
    double* to = f_ext_.data();
    Exec::for_each(surface_count_, [=] TUMBLER_LAMBDA(int i) {
      for (int d = 0; d < 3; ++d)
        to[3 * node[i] + d] = from[3 * i + d];
    });
  }

  ExplicitLiner::SurfaceArrays surface_arrays() override {
    return {X_.data(),     u_.data(), v_.data(), surface_node_.data(), surface_force_.data(),
            surface_count_};
  }
  void download_surface_forces(std::vector<double>& forces) const override {
    surface_force_.download(forces);
  }

  explicit_detail::CellView<V> cell_view() const {
    explicit_detail::CellView<V> c{group_dofs_.data(),
                                   group_cells_.data(),
                                   group_size_.data(),
                                   group_material_.data(),
                                   group_inverse_jacobians_.data(),
                                   group_jxw_.data(),
                                   {materials_[0], materials_[1], materials_[2]},
                                   mean_dilatation_};
    return c;
  }

  /// The cells' forces into group_force_ and their verdicts into cell_bad_.
  void cell_forces(double beta) {
    const explicit_detail::CellView<V> c = cell_view();
    const double* u = u_.data();
    const double* v = v_.data();
    double* force = reinterpret_cast<double*>(group_force_.data());
    explicit_detail::CellForcePass<Exec, V>::run(c, groups_, u, v, beta, force, cell_bad_.data());
  }
  /// Each DoF's gather of its cells' forces into f_int, unless *halt (a count of inverted
  /// cells) is positive.
  void gather_forces(const execution::Sums<1>* halt) {
    const double* force = reinterpret_cast<const double*>(group_force_.data());
    const std::uint32_t* start = share_start_.data();
    const std::uint32_t* share = share_.data();
    double* f = f_int_.data();
    Exec::for_each(3 * nodes_, [=] TUMBLER_LAMBDA(int k) {
      if (halt && halt->v[0] > 0.0)
        return;
      f[k] = explicit_detail::gathered_force(start, share, force, k);
    });
  }
  /// The first inverted cell in mesh order and its Gauss point, from the verdicts.
  long first_inverted_cell(int* q) const {
    std::vector<int> verdict;
    cell_bad_.download(verdict);
    for (std::size_t k = 0; k < verdict.size(); ++k)
      if (verdict[k] >= 0) {
        *q = verdict[k];
        return long(k);
      }
    return -1;
  }

  /// The count of inverted cells over the verdicts into inverted_count_, in sums_of's order.
  /// (Counting inside the force pass would split the few thousand groups into sums_of's fixed
  /// blocks of 1024, which two threads share unevenly: 14% slower on two cores.)
  void count_inverted_cells() {
    const int* bad = cell_bad_.data();
    Exec::template sums_into<1>(
        cells_, [=] TUMBLER_LAMBDA(int k) { return execution::Sums<1>{{bad[k] >= 0 ? 1.0 : 0.0}}; },
        inverted_count_.data());
  }

  long internal_force(double beta, int* q) override {
    cell_forces(beta);
    count_inverted_cells();
    if (Exec::read(inverted_count_.data()).v[0] > 0.0)
      return first_inverted_cell(q);
    gather_forces(nullptr);
    return -1;
  }

  void step_force(double beta, std::uint64_t step, double t) override {
    cell_forces(beta);
    count_inverted_cells();
    const execution::Sums<1>* count = inverted_count_.data();
    double* first = first_inversion_.data();
    const double at_step = double(step);
    Exec::run_once([=] TUMBLER_LAMBDA(int) {
      if (count->v[0] > 0.0 && first[0] < 0.0) {
        first[0] = at_step;
        first[1] = t;
      }
    });
    gather_forces(count);
  }

  Inversion take_inversion() override {
    std::vector<double> first;
    first_inversion_.download(first);
    Inversion out;
    if (first[0] < 0.0)
      return out;
    out.found = true;
    out.step = std::uint64_t(first[0]);
    out.t = first[1];
    out.cell = first_inverted_cell(&out.q);
    first_inversion_.upload({-1.0, 0.0});
    return out;
  }

  explicit_detail::NodeView node_view() {
    return {X_.data(),        mass_.data(),  held_.data(),  leader_.data(),
            follower_.data(), f_ext_.data(), f_int_.data(), driven_.data(),
            driven_u_.data(), u_.data(),     v_.data(),     v_previous_.data()};
  }

  void driven_forces(const explicit_detail::StepTerms& terms, std::vector<double>& out) override {
    const explicit_detail::NodeView n = node_view();
    const std::int32_t* node = driven_node_.data();
    double* to = driven_out_.data();
    Exec::for_each(driven_count_, [=] TUMBLER_LAMBDA(int j) {
      explicit_detail::driven_node_force(n, terms, node[j], to + 2 * j);
    });
    driven_out_.download(out);
  }
  void set_driven_displacements(const std::vector<double>& u) override { driven_u_.upload(u); }

  void advance(const explicit_detail::StepTerms& terms) override {
    // The update runs inside the sums (sums_into calls its function once per node), so the powers
    // are summed where they are made; the followers after every leader has moved. The sums and
    // the counters stay in the backend's memory: on the device the step never waits for the host.
    // While a cell is inverted (step_force's count) nothing moves and no work is counted.
    const explicit_detail::NodeView n = node_view();
    const execution::Sums<1>* halt = inverted_count_.data();
    explicit_detail::NodePowers* powers = step_powers_.data();
    Exec::template sums_into<4>(
        nodes_,
        [=] TUMBLER_LAMBDA(int k) {
          return halt->v[0] > 0.0 ? explicit_detail::NodePowers::zero()
                                  : explicit_detail::node_update(n, terms, k);
        },
        powers);
    Exec::template sums_into<4>(
        nodes_,
        [=] TUMBLER_LAMBDA(int k) {
          return halt->v[0] > 0.0 ? explicit_detail::NodePowers::zero()
                                  : explicit_detail::follower_update(n, terms, k);
        },
        powers + 1);
    double* work = work_.data();
    const double h = terms.h;
    Exec::run_once([=] TUMBLER_LAMBDA(int) {
      if (!(halt->v[0] > 0.0))
        explicit_detail::count_step_work(powers, h, work);
    });
  }
  WorkCounters work_counters() const override {
    std::vector<double> w;
    work_.download(w);
    WorkCounters out{};
    std::copy(w.begin(), w.end(), out.begin());
    return out;
  }
  void set_work_counters(const WorkCounters& counters) override {
    work_.upload(std::vector<double>(counters.begin(), counters.end()));
  }

  Buffer<double>& field(Field f) {
    return const_cast<Buffer<double>&>(static_cast<const ExplicitLinerCore&>(*this).field(f));
  }
  const Buffer<double>& field(Field f) const {
    switch (f) {
      case Field::u:
        return u_;
      case Field::v:
        return v_;
      case Field::v_previous:
        return v_previous_;
      case Field::f_int:
        break;
    }
    return f_int_;
  }
  void download(Field f, std::vector<double>& values) const override { field(f).download(values); }
  void upload(Field f, const std::vector<double>& values) override { field(f).upload(values); }

  std::vector<double> surface_values(bool positions) const override {
    const std::int32_t* node = surface_node_.data();
    const double* X = X_.data();
    const double* values = positions ? u_.data() : v_.data();
    double* out = surface_out_.data();
    Exec::for_each(surface_count_, [=] TUMBLER_LAMBDA(int i) {
      for (int d = 0; d < 3; ++d)
        out[3 * i + d] = (positions ? X[3 * node[i] + d] : 0.0) + values[3 * node[i] + d];
    });
    std::vector<double> host;
    surface_out_.download(host);
    return host;
  }

  /// Every cell's stress at u - back v into cell_stress_, in mesh cell order (NaN for a cell
  /// inverted there).
  void stress_pass(double back) const {
    const explicit_detail::CellView<V> c = cell_view();
    const double* u = u_.data();
    const double* v = v_.data();
    const std::uint32_t* slot_cells = group_cells_.data();
    ExplicitLiner::CellStressValues* values = cell_stress_.data();
    // Every lane of every group, its real cells only (a padding repeat is skipped).
    Exec::for_each(groups_ * kLanes, [=] TUMBLER_LAMBDA(int at) {
      const int g = at / kLanes, l = at % kLanes;
      if (l >= c.size[g])
        return;
      double Jinv[explicit_detail::kInverseJacobianPerCell], jxw[explicit_detail::kQuadPoints],
          ue[explicit_detail::kCellDofs];
      explicit_detail::lane_geometry(c, g, l, Jinv, jxw);
      const std::uint32_t* idx = c.dofs + std::size_t(g) * explicit_detail::kCellDofs * kLanes;
      for (int i = 0; i < explicit_detail::kCellDofs; ++i)
        ue[i] = u[idx[i * kLanes + l]] - back * v[idx[i * kLanes + l]];
      detail::CellStress s;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      values[slot_cells[at]] =
          detail::cell_stress(c.materials[c.material[g]], c.mean_dilatation, Jinv, jxw, ue, &s)
              ? ExplicitLiner::CellStressValues{s.von_mises, s.pressure, s.energy_density, s.energy,
                                                s.smallest_volume_ratio}
              : ExplicitLiner::CellStressValues{nan, nan, nan, nan, nan};
    });
  }

  double strain_energy(double back, long* inverted_cell) const override {
    stress_pass(back);
    const ExplicitLiner::CellStressValues* values = cell_stress_.data();
    const double sum = Exec::sum_of(cells_, [=] TUMBLER_LAMBDA(int k) { return values[k].energy; });
    if (!std::isfinite(sum)) {
      std::vector<ExplicitLiner::CellStressValues> each;
      cell_stress_.download(each);
      for (std::size_t k = 0; k < each.size(); ++k)
        if (!std::isfinite(each[k].energy)) {
          *inverted_cell = long(k);
          break;
        }
    }
    return sum;
  }

  void cell_stresses(std::vector<ExplicitLiner::CellStressValues>& out) const override {
    stress_pass(0.0);
    cell_stress_.download(out);
  }

  double kinetic_energy(int mode) const override {
    const double* v = v_.data();
    const double* vp = v_previous_.data();
    const double* m = mass_.data();
    const std::int32_t* driven = driven_.data();
    // A driven node's mass moves with the shell, whose kinetic energy counts it.
    return Exec::sum_of(3 * nodes_, [=] TUMBLER_LAMBDA(int i) {
      const double vn = mode == 0 ? v[i] : mode == 1 ? vp[i] : 0.5 * (v[i] + vp[i]);
      return driven[i / 3] >= 0 ? 0.0 : 0.5 * m[i / 3] * vn * vn;
    });
  }

 private:
  /// Lane-major doubles as values of V (the same bytes; V's alignment).
  static std::vector<V> as_lanes(const std::vector<double>& values) {
    std::vector<V> out(values.size() / std::size_t(kLanes));
    std::memcpy(static_cast<void*>(out.data()), values.data(), out.size() * sizeof(V));
    return out;
  }

  int groups_ = 0, cells_ = 0, nodes_ = 0, surface_count_ = 0, driven_count_ = 0;
  MaterialConstants materials_[3];
  bool mean_dilatation_ = true;
  Buffer<std::uint32_t> group_dofs_, group_cells_, share_start_, share_;
  Buffer<std::uint8_t> group_size_, group_material_, held_;
  Buffer<V> group_inverse_jacobians_, group_jxw_, group_force_;
  Buffer<int> cell_bad_;
  Buffer<double> X_, mass_, u_, v_, v_previous_, f_int_, f_ext_, surface_force_, driven_u_;
  Buffer<explicit_detail::NodePowers> step_powers_;  ///< the last step's, moved and followed
  Buffer<double> work_;                              ///< WorkCounters
  Buffer<execution::Sums<1>> inverted_count_;        ///< the last step_force's inverted cells
  Buffer<double> first_inversion_;  ///< its step and time since take_inversion, or -1
  /// Scratch of the const measures: each cell's stress, the surface values.
  mutable Buffer<double> surface_out_, driven_out_;
  mutable Buffer<ExplicitLiner::CellStressValues> cell_stress_;
  Buffer<std::int32_t> leader_, follower_, surface_node_, driven_, driven_node_;
};

}  // namespace tumbler::structure
