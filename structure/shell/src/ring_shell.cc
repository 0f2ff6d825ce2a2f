// The Fourier-resolved Timoshenko ring of ring_shell.h: the harmonics' 3x3 blocks, their modes,
// the exact modal step, the projection of the bolted face's forces and the synthesis of its motion.

#include "tumbler/structure/shell/ring_shell.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "tumbler/structure/liner_mesh_topology.h"

namespace tumbler::structure {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kShearCoefficient = 5.0 / 6.0;

double wrapped(double angle) {
  const double a = std::fmod(angle, 2.0 * kPi);
  return a < 0.0 ? a + 2.0 * kPi : a;
}

/// cos(n theta), sin(n theta) for n = 0, 1, ... by rotation (error grows as n eps).
struct Harmonic {
  double c1, s1, c = 1.0, s = 0.0;
  explicit Harmonic(double theta) : c1(std::cos(theta)), s1(std::sin(theta)) {}
  void next() {
    const double c_next = c * c1 - s * s1;
    s = s * c1 + c * s1;
    c = c_next;
  }
};

/// Harmonic n's stiffness density per unit arc, (W, V, Psi), by the angular shape it integrates:
/// membrane (a = E'A/R^2) and bending (b = E'I/R^2) go with w's shape, shear (s = kappa G A) with
/// that of (v, psi). The constructor takes it per slice, the foundation per unit area.
struct RingTerms {
  Eigen::Matrix3d with_w, with_v;
};
RingTerms ring_terms(unsigned n, double R, double a, double b, double s) {
  const double nn = double(n);
  const Eigen::Vector3d e(1.0, nn, 0.0), g(-nn / R, -1.0 / R, 1.0);
  RingTerms t;
  t.with_w = a * e * e.transpose();
  t.with_w(2, 2) += b * nn * nn;
  t.with_v = s * g * g.transpose();
  return t;
}

}  // namespace

RingShell::RingShell(const ShellOptions& options, RingInterface interface)
    : options_(options), interface_(std::move(interface)) {
  StructureOptions check;
  check.shell = options;
  check.shell.model = ShellModel::ring;
  check_structure_options(check);
  const std::size_t nodes = interface_.angle.size();
  if (!(interface_.radius > 0.0) || !(interface_.slice_length > 0.0))
    throw std::invalid_argument("Shell: the bolted face's radius and the slice length must be > 0");
  // Group the nodes by angle: the slice's axial layers at one angle move as one.
  std::map<long long, std::uint32_t> group_at;
  group_of_node_.resize(nodes);
  for (double a : interface_.angle) {
    node_cos_.push_back(std::cos(a));
    node_sin_.push_back(std::sin(a));
  }
  const double resolution = 1e-9;
  for (std::size_t i = 0; i < nodes; ++i) {
    const double a = wrapped(interface_.angle[i]);
    long long key = std::llround(a / resolution);
    if (key == std::llround(2.0 * kPi / resolution))
      key = 0;
    auto [it, fresh] = group_at.emplace(key, std::uint32_t(group_angle_.size()));
    if (fresh)
      group_angle_.push_back(a);
    group_of_node_[i] = it->second;
  }
  const std::size_t groups = group_angle_.size();
  if (groups < 8)
    throw std::invalid_argument("Shell: the bolted face has " + std::to_string(groups) +
                                " distinct node angles round the mill; a ring needs at least 8");
  group_force_.assign(2 * groups, 0.0);

  const double t = options_.thickness, L = interface_.slice_length;
  R_ = interface_.radius + 0.5 * t;
  zeta_interface_ = -0.5 * t;
  const unsigned resolvable = unsigned(groups / 2);
  const unsigned thin = unsigned(std::floor(2.0 * kPi * R_ / (2.0 * t)));
  harmonics_ =
      options_.harmonics > 0 ? options_.harmonics : std::max(2u, std::min(resolvable, thin));
  if (harmonics_ > resolvable)
    throw std::invalid_argument("Shell/Harmonics: at most " + std::to_string(resolvable) +
                                " (half the bolted face's " + std::to_string(groups) +
                                " node angles), got " + std::to_string(harmonics_));

  const std::size_t H = harmonics_ + 1;
  cos_by_angle_.resize(groups * H);
  sin_by_angle_.resize(groups * H);
  cos_by_harmonic_.resize(groups * H);
  sin_by_harmonic_.resize(groups * H);
  for (std::size_t g = 0; g < groups; ++g)
    for (std::size_t n = 0; n < H; ++n) {
      const double c = std::cos(double(n) * group_angle_[g]),
                   sn = std::sin(double(n) * group_angle_[g]);
      cos_by_angle_[g * H + n] = cos_by_harmonic_[n * groups + g] = c;
      sin_by_angle_[g * H + n] = sin_by_harmonic_[n * groups + g] = sn;
    }

  const double E = options_.youngs_modulus, nu = options_.poisson_ratio;
  const double E_plane = E / (1.0 - nu * nu), G = E / (2.0 * (1.0 + nu));
  const double A = t * L, I = L * t * t * t / 12.0;
  steel_rho_a_ = options_.density * A;
  rho_a_ = steel_rho_a_ + interface_.node_mass / (2.0 * kPi * R_);
  rho_i_ = options_.density * I;
  const double a = E_plane * A / (R_ * R_), b = E_plane * I / (R_ * R_),
               s = kShearCoefficient * G * A;

  for (unsigned n = 0; n <= harmonics_; ++n)
    for (int family = 0; family < 2; ++family) {
      Block blk;
      blk.n = n;
      blk.family = family;
      const double cn = n == 0 ? 2.0 * kPi : kPi, sn = n == 0 ? 0.0 : kPi;
      // Integrals of the squared angular shapes: w takes c, (v, psi) take s in the cos family.
      const double cw = family == 0 ? cn : sn, cv = family == 0 ? sn : cn;
      const RingTerms terms = ring_terms(n, R_, a, b, s);
      Eigen::Matrix3d K = R_ * cw * terms.with_w + R_ * cv * terms.with_v;
      K(0, 0) += R_ * cw * foundation_stiffness(n) * L;
      const double M[3] = {R_ * cw * rho_a_, R_ * cv * rho_a_, R_ * cv * rho_i_};
      // Active coordinates: a coordinate without inertia does not exist in this block (n = 0); the
      // ring's rotation is held by the drive under the heads.
      std::vector<int> active;
      for (int i = 0; i < 3; ++i) {
        const bool held =
            options_.support == ShellSupport::heads && n == 0 && family == 1 && i == 1;
        if (M[i] > 0.0 && !held)
          active.push_back(i);
      }
      for (int i = 0; i < 3; ++i) {
        blk.mass[std::size_t(i)] = M[i];
        for (int j = 0; j < 3; ++j)
          blk.stiffness[std::size_t(i)][std::size_t(j)] = K(i, j);
      }
      const int m = int(active.size());
      blk.modes = m;
      if (m == 0)
        continue;
      Eigen::MatrixXd Kt(m, m);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          Kt(i, j) = K(active[std::size_t(i)], active[std::size_t(j)]) /
                     std::sqrt(M[active[std::size_t(i)]] * M[active[std::size_t(j)]]);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kt);
      const double largest = std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
      for (int k = 0; k < m; ++k) {
        const double lambda = eig.eigenvalues()(k);
        // A rigid-body mode (a free ring's translation and rotation) has lambda at round-off.
        blk.omega[std::size_t(k)] = lambda > 1e-10 * largest ? std::sqrt(lambda) : 0.0;
        for (int i = 0; i < m; ++i)
          blk.shape[std::size_t(k)][std::size_t(active[std::size_t(i)])] =
              eig.eigenvectors()(i, k) / std::sqrt(M[active[std::size_t(i)]]);
      }
      blocks_.push_back(blk);
    }
}

double RingShell::steel_mass() const {
  return steel_rho_a_ * 2.0 * kPi * R_;
}

double RingShell::foundation_stiffness(unsigned n) const {
  if (options_.support != ShellSupport::heads || n == 0)
    return 0.0;
  const double t = options_.thickness, E = options_.youngs_modulus, nu = options_.poisson_ratio;
  const double L = options_.length_between_heads, z = options_.slice_position * L;
  const double E_plane = E / (1.0 - nu * nu), G = E / (2.0 * (1.0 + nu));
  const double D = E * t * t * t / (12.0 * (1.0 - nu * nu));
  // The ring's own static radial stiffness per unit area, (v, psi) free: its block condensed.
  const double nn = double(n);
  const RingTerms terms =
      ring_terms(n, R_, E_plane * t / (R_ * R_), E_plane * t * t * t / 12.0 / (R_ * R_),
                 kShearCoefficient * G * t);
  const Eigen::Matrix3d K = terms.with_w + terms.with_v;
  const Eigen::Matrix2d rest = K.block<2, 2>(1, 1);
  const Eigen::Vector2d coupling = K.block<2, 1>(1, 0);
  const double ring = std::max(0.0, K(0, 0) - coupling.dot(rest.ldlt().solve(coupling)));
  double flexibility = 0.0;
  for (int m = 1; m < 2000; m += 2) {
    const double lambda = m * kPi * R_ / L, l2 = lambda * lambda, q = l2 + nn * nn;
    const double k = ring + D * (l2 * l2 + 2.0 * l2 * nn * nn) / std::pow(R_, 4) +
                     E * t * l2 * l2 / (R_ * R_ * q * q);
    flexibility += 4.0 / (m * kPi) * std::sin(m * kPi * z / L) / k;
  }
  return std::max(0.0, 1.0 / flexibility - ring);
}

std::vector<double> RingShell::frequencies() const {
  std::vector<double> f;
  for (const Block& b : blocks_)
    for (int k = 0; k < b.modes; ++k)
      if (b.omega[std::size_t(k)] > 0.0)
        f.push_back(b.omega[std::size_t(k)] / (2.0 * kPi));
  std::sort(f.begin(), f.end());
  return f;
}

void RingShell::set_loads(const std::vector<double>& node_force_xy,
                          const Vector3& gravity,
                          double omega) {
  if (node_force_xy.size() != 2 * interface_.angle.size())
    throw std::invalid_argument("RingShell::set_loads: 2 values per bolted-face node expected");
  std::fill(group_force_.begin(), group_force_.end(), 0.0);
  for (std::size_t i = 0; i < interface_.angle.size(); ++i) {
    const double c = node_cos_[i], s = node_sin_[i];
    const double fx = node_force_xy[2 * i], fy = node_force_xy[2 * i + 1];
    const std::size_t g = group_of_node_[i];
    group_force_[2 * g] += c * fx + s * fy;
    group_force_[2 * g + 1] += -s * fx + c * fy;
  }
  gravity_ = gravity;
  omega_ = omega;
  std::vector<std::array<double, 3>> q, body;
  project(q, false);
  project(body, true);
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    Block& b = blocks_[k];
    for (int j = 0; j < b.modes; ++j) {
      double p = 0.0, pb = 0.0;
      for (int i = 0; i < 3; ++i) {
        p += b.shape[std::size_t(j)][std::size_t(i)] * q[k][std::size_t(i)];
        pb += b.shape[std::size_t(j)][std::size_t(i)] * body[k][std::size_t(i)];
      }
      b.force[std::size_t(j)] = p;
      b.body_force[std::size_t(j)] = pb;
    }
  }
}

/// The generalized forces (W, V, Psi) of every block: the groups' forces by virtual work on the
/// inner surface's motion, and the steel's gravity (n = 1) and centrifugal load (n = 0).
void RingShell::project(std::vector<std::array<double, 3>>& q, bool body_only) const {
  // Over the angles, each adding its share to every harmonic (a vector loop over n).
  const std::size_t H = harmonics_ + 1;
  std::vector<double> rc(H, 0.0), rs(H, 0.0), ts(H, 0.0), tc(H, 0.0);  // Fr c, Fr s, Ft s, Ft c
  for (std::size_t g = 0; g < (body_only ? 0 : group_angle_.size()); ++g) {
    const double fr = group_force_[2 * g], ft = group_force_[2 * g + 1];
    const double* c = cos_by_angle_.data() + g * H;
    const double* sn = sin_by_angle_.data() + g * H;
    for (std::size_t n = 0; n < H; ++n) {
      rc[n] += fr * c[n];
      rs[n] += fr * sn[n];
      ts[n] += ft * sn[n];
      tc[n] += ft * c[n];
    }
  }
  q.assign(blocks_.size(), {0.0, 0.0, 0.0});
  const double zeta = zeta_interface_;
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const Block& b = blocks_[k];
    double W = b.family == 0 ? rc[b.n] : rs[b.n];
    double V = b.family == 0 ? ts[b.n] : -tc[b.n];
    if (b.n == 1) {
      const double g = b.family == 0 ? gravity_[0] : gravity_[1];
      W += steel_rho_a_ * R_ * kPi * g;
      V -= steel_rho_a_ * R_ * kPi * g;
    }
    if (b.n == 0 && b.family == 0)
      W += steel_rho_a_ * omega_ * omega_ * R_ * 2.0 * kPi * R_;
    q[k] = {W, V, zeta * V};
  }
}

void RingShell::solve_static() {
  for (Block& b : blocks_)
    for (int j = 0; j < b.modes; ++j) {
      const std::size_t J = std::size_t(j);
      const double w = b.omega[J];
      if (w > 0.0) {
        b.eta[J] = b.eta_previous[J] = b.force[J] / (w * w);
        b.eta_dot[J] = b.eta_dot_previous[J] = 0.0;
      }
    }
}

namespace {
/// A mode the step does not resolve follows its load statically.
bool follows_statically(double omega, double dt) {
  return omega * dt > 1.0;
}
}  // namespace

double RingShell::velocity_at_step(const Block& b, int mode) const {
  const std::size_t J = std::size_t(mode);
  if (steps_ == 0)
    return b.eta_dot[J];
  if (steps_ == 1)
    return b.eta_dot_previous[J];
  return 0.5 * (b.eta_dot_previous[J] + b.eta_dot[J]);
}

RingPowers RingShell::step(double dt) {
  // The velocity's step, as the liner's: (dt_previous + dt) / 2, the first a half step.
  const double h = steps_ == 0 ? 0.5 * dt : 0.5 * (dt_previous_ + dt);
  const double z = options_.damping_ratio;
  RingPowers powers;
  for (Block& b : blocks_)
    for (int j = 0; j < b.modes; ++j) {
      const std::size_t J = std::size_t(j);
      const double w = b.omega[J], p = b.force[J];
      const double eta = b.eta[J], eta_dot = b.eta_dot[J];
      b.eta_previous[J] = eta;
      b.eta_dot_previous[J] = eta_dot;
      if (follows_statically(w, dt)) {
        b.eta[J] = p / (w * w);
        b.eta_dot[J] = (b.eta[J] - eta) / dt;
      } else {
        b.eta_dot[J] = eta_dot + h * (p - w * w * eta - 2.0 * z * w * eta_dot);
        b.eta[J] = eta + dt * b.eta_dot[J];
      }
      const double at_step = steps_ == 0 ? eta_dot : 0.5 * (eta_dot + b.eta_dot[J]);
      powers.body += b.body_force[J] * at_step;
      if (!follows_statically(w, dt))
        powers.damping += 2.0 * z * w * eta_dot * at_step;
    }
  dt_previous_ = dt;
  ++steps_;
  return powers;
}

RingPoint RingShell::evaluate(double theta, double zeta) const {
  RingPoint p;
  Harmonic h(theta);
  unsigned n_at = 0;
  for (const Block& b : blocks_) {
    while (n_at < b.n) {
      h.next();
      ++n_at;
    }
    double q[3] = {}, qd[3] = {}, qdd[3] = {};
    for (int j = 0; j < b.modes; ++j) {
      const std::size_t J = std::size_t(j);
      const double w = b.omega[J];
      const double acc =
          follows_statically(w, dt_previous_)
              ? 0.0
              : b.force[J] - 2.0 * options_.damping_ratio * w * b.eta_dot[J] - w * w * b.eta[J];
      for (int i = 0; i < 3; ++i) {
        q[i] += b.shape[J][std::size_t(i)] * b.eta[J];
        qd[i] += b.shape[J][std::size_t(i)] * b.eta_dot[J];
        qdd[i] += b.shape[J][std::size_t(i)] * acc;
      }
    }
    // cos family: w ~ cos, (v, psi) ~ sin; sin family: w ~ sin, (v, psi) ~ -cos.
    const double fw = b.family == 0 ? h.c : h.s, fv = b.family == 0 ? h.s : -h.c;
    p.u_r += q[0] * fw;
    p.v_r += qd[0] * fw;
    p.a_r += qdd[0] * fw;
    p.u_t += (q[1] + zeta * q[2]) * fv;
    p.v_t += (qd[1] + zeta * qd[2]) * fv;
    p.a_t += (qdd[1] + zeta * qdd[2]) * fv;
    p.hoop_strain += (q[0] + double(b.n) * (q[1] + zeta * q[2])) / R_ * fw;
  }
  return p;
}

RingPoint RingShell::point(double theta, double zeta) const {
  return evaluate(theta, zeta);
}

std::vector<double> RingShell::node_displacements() const {
  // Each harmonic's coordinates (W, V + zeta Psi) of both families once, then the harmonics
  // added up at every distinct angle, harmonic by harmonic (a vector loop over the angles):
  // O(angles x harmonics). cos family: w ~ cos, v ~ sin; sin family: w ~ sin, v ~ -cos.
  const std::size_t H = harmonics_ + 1, groups = group_angle_.size();
  std::vector<double> w_cos(H, 0.0), w_sin(H, 0.0), v_cos(H, 0.0), v_sin(H, 0.0);
  for (const Block& b : blocks_) {
    double c[3] = {};
    for (int j = 0; j < b.modes; ++j)
      for (int i = 0; i < 3; ++i)
        c[i] += b.shape[std::size_t(j)][std::size_t(i)] * b.eta[std::size_t(j)];
    (b.family == 0 ? w_cos : w_sin)[b.n] = c[0];
    (b.family == 0 ? v_cos : v_sin)[b.n] = c[1] + zeta_interface_ * c[2];
  }
  std::vector<double> ur(groups, 0.0), ut(groups, 0.0);
  for (std::size_t n = 0; n < H; ++n) {
    const double* c = cos_by_harmonic_.data() + n * groups;
    const double* sn = sin_by_harmonic_.data() + n * groups;
    const double wc = w_cos[n], ws = w_sin[n], vc = v_cos[n], vs = v_sin[n];
    for (std::size_t g = 0; g < groups; ++g) {
      ur[g] += wc * c[g] + ws * sn[g];
      ut[g] += vc * sn[g] - vs * c[g];
    }
  }
  std::vector<double> out(2 * interface_.angle.size());
  for (std::size_t i = 0; i < interface_.angle.size(); ++i) {
    const std::size_t g = group_of_node_[i];
    const double c = node_cos_[i], s = node_sin_[i];
    out[2 * i] = c * ur[g] - s * ut[g];
    out[2 * i + 1] = s * ur[g] + c * ut[g];
  }
  return out;
}

std::array<double, 2> RingShell::momentum() const {
  std::array<double, 2> P{0.0, 0.0};
  for (const Block& b : blocks_) {
    if (b.n != 1)
      continue;
    double qd[3] = {};
    for (int j = 0; j < b.modes; ++j)
      for (int i = 0; i < 3; ++i)
        qd[i] += b.shape[std::size_t(j)][std::size_t(i)] * b.eta_dot[std::size_t(j)];
    P[std::size_t(b.family)] = b.mass[0] * qd[0] - b.mass[1] * qd[1];
  }
  return P;
}

RingEnergies RingShell::energies() const {
  RingEnergies e;
  for (const Block& b : blocks_)
    for (int j = 0; j < b.modes; ++j) {
      const std::size_t J = std::size_t(j);
      const double eta = steps_ == 0 ? b.eta[J] : b.eta_previous[J];
      e.strain += 0.5 * b.omega[J] * b.omega[J] * eta * eta;
      if (!follows_statically(b.omega[J], dt_previous_)) {
        const double v = velocity_at_step(b, j);
        e.kinetic += 0.5 * v * v;
      }
    }
  return e;
}

}  // namespace tumbler::structure

namespace tumbler::structure {

namespace {

/// The per-block arrays a checkpoint holds, in one order for state() and set_state().
template <class Block, class F>
void for_each_block_array(Block& b, F f) {
  for (auto* a :
       {&b.eta, &b.eta_dot, &b.eta_previous, &b.eta_dot_previous, &b.force, &b.body_force})
    f(*a);
}

}  // namespace

std::vector<double> RingShell::state() const {
  std::vector<double> out = {double(blocks_.size()),
                             double(group_force_.size()),
                             double(steps_),
                             dt_previous_,
                             omega_,
                             gravity_[0],
                             gravity_[1],
                             gravity_[2]};
  for (const Block& b : blocks_)
    for_each_block_array(
        b, [&](const std::array<double, 3>& a) { out.insert(out.end(), a.begin(), a.end()); });
  out.insert(out.end(), group_force_.begin(), group_force_.end());
  return out;
}

void RingShell::set_state(const std::vector<double>& values) {
  const std::size_t expected = 8 + 18 * blocks_.size() + group_force_.size();
  if (values.size() != expected || values[0] != double(blocks_.size()) ||
      values[1] != double(group_force_.size()))
    throw std::invalid_argument("RingShell::set_state: a state of " +
                                std::to_string(values.size()) + " values for a ring of " +
                                std::to_string(expected) + " (another ring's)");
  steps_ = std::uint64_t(values[2]);
  dt_previous_ = values[3];
  omega_ = values[4];
  gravity_ = {values[5], values[6], values[7]};
  std::size_t k = 8;
  for (Block& b : blocks_)
    for_each_block_array(b, [&](std::array<double, 3>& a) {
      for (double& x : a)
        x = values[k++];
    });
  std::copy(values.begin() + std::ptrdiff_t(k), values.end(), group_force_.begin());
}

}  // namespace tumbler::structure
