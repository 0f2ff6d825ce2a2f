/// @file sph_fluid.cc
/// The SPH fluid's setup: parameter checks, the time step, the wall particles behind the
/// triangle walls, and the backend's construction.

#include "tumbler/charge/sph_fluid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tumbler/charge/sph_equation_of_state.h"
#include "tumbler/charge/triangle_contact.h"

namespace tumbler::charge {

namespace detail {
std::unique_ptr<SphFluid> make_cpu_sph_fluid(const SphFluidSetup&,
                                             const SphTimeStep&,
                                             std::vector<SphWallBinding>);
#if defined(TUMBLER_HAVE_CUDA)
std::unique_ptr<SphFluid> make_cuda_sph_fluid(const SphFluidSetup&,
                                              const SphTimeStep&,
                                              std::vector<SphWallBinding>);
#endif
}  // namespace detail

namespace {

std::string format(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// Throws the error of a parameter outside its range.
void require(bool ok, const std::string& name, double value, const std::string& allowed) {
  if (!ok)
    throw std::invalid_argument("SphFluidSetup." + name + " = " + format(value) +
                                " (allowed: " + allowed + ")");
}

double smoothing_length(const SphFluidSetup& s) {
  return s.smoothing_ratio * s.particle_spacing;
}

/// The fluid's extent along gravity [m], one spacing added for the particles' own size.
double fluid_depth(const SphFluidSetup& s) {
  const double g = norm(s.gravity);
  if (g == 0 || s.position.empty())
    return 0;
  const Vec3 down = (real(1) / real(g)) * s.gravity;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& x : s.position) {
    lo = std::min(lo, double(dot(down, x)));
    hi = std::max(hi, double(dot(down, x)));
  }
  return hi - lo + s.particle_spacing;
}

/// The nearest wall triangles of points: bins of the triangles' boxes grown by a reach.
class TriangleBins {
 public:
  TriangleBins(const SphFluidSetup& s, double reach) : s_(s), reach_(reach) {
    const int triangles = int(s.wall_triangle.size() / 3);
    lo_ = Vec3{real(1e30), real(1e30), real(1e30)};
    Vec3 hi{real(-1e30), real(-1e30), real(-1e30)};
    for (const Vec3& v : s.wall_vertex) {
      lo_ = Vec3{std::min(lo_.x, v.x), std::min(lo_.y, v.y), std::min(lo_.z, v.z)};
      hi = Vec3{std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
    }
    const real grow = real(reach);
    lo_ = lo_ - Vec3{grow, grow, grow};
    hi = hi + Vec3{grow, grow, grow};
    bin_ = std::max(reach, 1e-9);
    n_[0] = std::max(1, int(std::ceil((hi.x - lo_.x) / bin_)));
    n_[1] = std::max(1, int(std::ceil((hi.y - lo_.y) / bin_)));
    n_[2] = std::max(1, int(std::ceil((hi.z - lo_.z) / bin_)));
    if (double(n_[0]) * n_[1] * n_[2] > 5e7)
      throw std::invalid_argument("SphFluidSetup: the walls span " +
                                  format(double(n_[0]) * n_[1] * n_[2]) +
                                  " bins of the wall layers' depth (allowed: at most 5e7); "
                                  "the particle spacing is too small for these walls");
    start_.assign(std::size_t(n_[0]) * n_[1] * n_[2] + 1, 0);
    std::vector<std::vector<int>> in(start_.size() - 1);
    for (int t = 0; t < triangles; ++t) {
      int b0[3], b1[3];
      box(t, b0, b1);
      for (int z = b0[2]; z <= b1[2]; ++z)
        for (int y = b0[1]; y <= b1[1]; ++y)
          for (int x = b0[0]; x <= b1[0]; ++x)
            in[std::size_t((z * n_[1] + y) * n_[0] + x)].push_back(t);
    }
    for (std::size_t b = 0; b < in.size(); ++b)
      start_[b + 1] = start_[b] + int(in[b].size());
    item_.reserve(std::size_t(start_.back()));
    for (const auto& b : in)
      item_.insert(item_.end(), b.begin(), b.end());
  }

  struct Nearest {
    int triangle = -1;
    double distance2 = std::numeric_limits<double>::infinity();
    TriangleClosestPoint closest{};
    double side = 0;  ///< (x - closest) . (sum of the nearest triangles' normals): < 0 behind
  };

  /// The triangle nearest x within the reach (triangle -1: none).
  Nearest nearest(Vec3 x) const {
    Nearest best;
    const int bx = coordinate(x.x, lo_.x, 0), by = coordinate(x.y, lo_.y, 1),
              bz = coordinate(x.z, lo_.z, 2);
    if (bx < 0 || by < 0 || bz < 0)
      return best;
    const int b = (bz * n_[1] + by) * n_[0] + bx;
    for (int k = start_[std::size_t(b)]; k < start_[std::size_t(b) + 1]; ++k) {
      const int t = item_[std::size_t(k)];
      const TriangleClosestPoint c =
          closest_point_on_triangle(x, vertex(t, 0), vertex(t, 1), vertex(t, 2));
      const double d2 = norm2(x - c.point);
      if (d2 < best.distance2) {
        best.triangle = t;
        best.distance2 = d2;
        best.closest = c;
      }
    }
    if (best.triangle < 0 || best.distance2 > reach_ * reach_ * (1 + 1e-9))
      return Nearest{};
    // The side from every triangle as near as the nearest (an edge or vertex shared by several).
    const double tie = best.distance2 + 1e-12 * reach_ * reach_;
    Vec3 normal{0, 0, 0};
    for (int k = start_[std::size_t(b)]; k < start_[std::size_t(b) + 1]; ++k) {
      const int t = item_[std::size_t(k)];
      const TriangleClosestPoint c =
          closest_point_on_triangle(x, vertex(t, 0), vertex(t, 1), vertex(t, 2));
      if (norm2(x - c.point) <= tie)
        normal += unit_normal(t);
    }
    best.side = dot(x - best.closest.point, normal);
    return best;
  }

  Vec3 vertex(int t, int k) const {
    return s_.wall_vertex[std::size_t(s_.wall_triangle[std::size_t(3 * t + k)])];
  }
  Vec3 unit_normal(int t) const {
    Vec3 t1, t2, n;
    sph_triangle_frame(vertex(t, 0), vertex(t, 1), vertex(t, 2), t1, t2, n);
    return n;
  }

 private:
  int coordinate(real v, real lo, int axis) const {
    const int c = int(std::floor((v - lo) / bin_));
    return c < 0 || c >= n_[axis] ? -1 : c;
  }
  void box(int t, int* b0, int* b1) const {
    const real lo[3] = {lo_.x, lo_.y, lo_.z};
    for (int a = 0; a < 3; ++a) {
      double mn = 1e30, mx = -1e30;
      for (int k = 0; k < 3; ++k) {
        const Vec3 v = vertex(t, k);
        const double c = a == 0 ? v.x : (a == 1 ? v.y : v.z);
        mn = std::min(mn, c);
        mx = std::max(mx, c);
      }
      b0[a] = std::clamp(int(std::floor((mn - reach_ - lo[a]) / bin_)), 0, n_[a] - 1);
      b1[a] = std::clamp(int(std::floor((mx + reach_ - lo[a]) / bin_)), 0, n_[a] - 1);
    }
  }

  const SphFluidSetup& s_;
  double reach_, bin_;
  Vec3 lo_{};
  int n_[3] = {1, 1, 1};
  std::vector<int> start_, item_;
};

void check_setup(const SphFluidSetup& s) {
  const double dp = s.particle_spacing;
  require(std::isfinite(dp) && dp > 0, "particle_spacing", dp, "> 0 m");
  require(s.smoothing_ratio >= 1 && s.smoothing_ratio <= 2, "smoothing_ratio", s.smoothing_ratio,
          "1 to 2");
  require(s.rest_density > 0, "rest_density", s.rest_density, "> 0 kg/m^3");
  require(s.eos_exponent >= 1 && s.eos_exponent <= 10, "eos_exponent", s.eos_exponent, "1 to 10");
  require(s.max_flow_speed >= 0, "max_flow_speed", s.max_flow_speed, ">= 0 m/s");
  require(s.viscosity >= 0, "viscosity", s.viscosity, ">= 0 Pa s^n");
  require(s.flow_index > 0 && s.flow_index <= 2, "flow_index", s.flow_index, "above 0, up to 2");
  require(s.yield_stress >= 0, "yield_stress", s.yield_stress, ">= 0 Pa");
  require(s.regularisation > 0, "regularisation", s.regularisation, "> 0 s");
  require(s.max_viscosity > 0, "max_viscosity", s.max_viscosity, "> 0 Pa s");
  require(s.artificial_viscosity >= 0 && s.artificial_viscosity <= 1, "artificial_viscosity",
          s.artificial_viscosity, "0 to 1");
  require(s.density_diffusion >= 0 && s.density_diffusion <= 1, "density_diffusion",
          s.density_diffusion, "0 to 1");
  require(s.cfl > 0 && s.cfl <= 0.4, "cfl", s.cfl, "above 0, up to 0.4");
  require(s.time_step >= 0, "time_step", s.time_step, ">= 0 s (0: the CFL step)");
  require(s.wall_layers >= 1 && s.wall_layers <= 10, "wall_layers", s.wall_layers, "1 to 10");
  if (s.position.empty())
    throw std::invalid_argument("SphFluidSetup.position: no fluid particles (allowed: at least 1)");
  if (!s.velocity.empty() && s.velocity.size() != s.position.size())
    throw std::invalid_argument("SphFluidSetup.velocity: " + std::to_string(s.velocity.size()) +
                                " velocities for " + std::to_string(s.position.size()) +
                                " particles (allowed: none or one each)");
  if (!s.density.empty() && s.density.size() != s.position.size())
    throw std::invalid_argument("SphFluidSetup.density: " + std::to_string(s.density.size()) +
                                " densities for " + std::to_string(s.position.size()) +
                                " particles (allowed: none or one each)");
  for (real rho : s.density)
    require(rho > 0, "density[]", rho, "> 0 kg/m^3");
  const double reach = 2 * smoothing_length(s);
  const char* axis[3] = {"x", "y", "z"};
  const double lo[3] = {s.domain_min.x, s.domain_min.y, s.domain_min.z};
  const double hi[3] = {s.domain_max.x, s.domain_max.y, s.domain_max.z};
  for (int a = 0; a < 3; ++a) {
    require(hi[a] > lo[a], std::string("domain_max.") + axis[a], hi[a],
            "> domain_min." + std::string(axis[a]) + " = " + format(lo[a]));
    if (s.periodic[a])
      require(hi[a] - lo[a] >= 3 * reach,
              std::string("domain_max.") + axis[a] + " - domain_min." + axis[a], hi[a] - lo[a],
              ">= three kernel supports 2h = " + format(3 * reach) + " m along a periodic axis");
  }
  if (s.wall_triangle.size() % 3 != 0)
    throw std::invalid_argument(
        "SphFluidSetup.wall_triangle: " + std::to_string(s.wall_triangle.size()) +
        " indices (allowed: three per triangle)");
  for (int v : s.wall_triangle)
    if (v < 0 || std::size_t(v) >= s.wall_vertex.size())
      throw std::invalid_argument("SphFluidSetup.wall_triangle: vertex " + std::to_string(v) +
                                  " (allowed: 0 to " + std::to_string(s.wall_vertex.size()) +
                                  " - 1)");
  if (!s.wall_triangle.empty())
    require(s.wall_layers * dp >= reach * (1 - 1e-9), "wall_layers", s.wall_layers,
            "layers covering the kernel's support 2h = " + format(reach) + " m: at least " +
                std::to_string(int(std::ceil(reach / dp - 1e-9))));
}

}  // namespace

SphTimeStep sph_time_step(const SphFluidSetup& s) {
  SphTimeStep t;
  const double h = smoothing_length(s);
  t.depth = fluid_depth(s);
  const double g = norm(s.gravity);
  const double least_c0 = minimum_sound_speed(s.max_flow_speed, t.depth, g);
  t.sound_speed = s.sound_speed > 0 ? s.sound_speed : least_c0;
  const double inf = std::numeric_limits<double>::infinity();
  t.acoustic = s.cfl * h / (t.sound_speed * (1 + 0.6 * s.artificial_viscosity) + s.max_flow_speed);
  const double body = norm(s.gravity + s.body_acceleration);
  t.force = body > 0 ? s.cfl * std::sqrt(h / body) : inf;
  const bool newtonian = s.yield_stress == 0 && s.flow_index == 1;
  const double mu_max = newtonian ? std::min(s.viscosity, s.max_viscosity) : s.max_viscosity;
  t.viscous = mu_max > 0 ? 0.125 * h * h * s.rest_density / mu_max : inf;
  t.chosen = std::min({t.acoustic, t.force, t.viscous});
  return t;
}

namespace detail {

SphParameters sph_parameters(const SphFluidSetup& s, const SphTimeStep& t) {
  SphParameters p{};
  const double h = smoothing_length(s);
  p.kernel = WendlandKernel::with_smoothing_length(h);
  p.eos = TaitEquationOfState::make(s.rest_density, t.sound_speed, s.eos_exponent);
  const double dp = s.particle_spacing;
  p.mass = real(s.rest_density * dp * dp * dp);
  p.eta2 = real(0.01 * h * h);
  p.delta_h_c0 = real(s.density_diffusion * h * t.sound_speed);
  p.alpha_c0_h = real(s.artificial_viscosity * t.sound_speed * h);
  p.gravity = s.gravity;
  p.body_acceleration = s.body_acceleration;
  p.rheology = HerschelBulkleyViscosity{real(s.viscosity), real(s.flow_index), real(s.yield_stress),
                                        real(s.regularisation), real(s.max_viscosity)};
  p.newtonian = p.rheology.newtonian() ? 1 : 0;
  return p;
}

}  // namespace detail

std::vector<SphWallBinding> sample_sph_wall_particles(const SphFluidSetup& s) {
  std::vector<SphWallBinding> out;
  if (s.wall_triangle.empty())
    return out;
  const double dp = s.particle_spacing, depth = s.wall_layers * dp;
  const TriangleBins bins(s, depth);
  const Vec3 origin =
      s.wall_lattice_origin.value_or(s.domain_min + Vec3{real(dp / 2), real(dp / 2), real(dp / 2)});
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (const Vec3& v : s.wall_vertex) {
    const double c[3] = {v.x, v.y, v.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a] - depth);
      hi[a] = std::max(hi[a], c[a] + depth);
    }
  }
  const double o[3] = {origin.x, origin.y, origin.z};
  const double dlo[3] = {s.domain_min.x, s.domain_min.y, s.domain_min.z};
  const double dhi[3] = {s.domain_max.x, s.domain_max.y, s.domain_max.z};
  int first[3], last[3];
  for (int a = 0; a < 3; ++a) {
    if (s.periodic[a]) {  // one period of the lattice
      lo[a] = std::max(lo[a], dlo[a]);
      hi[a] = std::min(hi[a], dhi[a] - 1e-9 * dp);
    }
    first[a] = int(std::ceil((lo[a] - o[a]) / dp));
    last[a] = int(std::floor((hi[a] - o[a]) / dp));
  }
  const int nx = std::max(0, last[0] - first[0] + 1), ny = std::max(0, last[1] - first[1] + 1);
  std::vector<SphWallBinding> slab(std::size_t(nx) * ny);
  std::vector<char> keep(slab.size());
  for (int k = first[2]; k <= last[2]; ++k) {
#pragma omp parallel for schedule(dynamic, 16)
    for (int jj = 0; jj < ny; ++jj)
      for (int ii = 0; ii < nx; ++ii) {
        const std::size_t at = std::size_t(jj) * nx + ii;
        keep[at] = 0;
        const Vec3 x{real(o[0] + (first[0] + ii) * dp), real(o[1] + (first[1] + jj) * dp),
                     real(o[2] + k * dp)};
        const auto near = bins.nearest(x);
        if (near.triangle < 0 || !(near.side < -1e-9 * dp))
          continue;
        const int t = near.triangle;
        Vec3 t1, t2, n;
        sph_triangle_frame(bins.vertex(t, 0), bins.vertex(t, 1), bins.vertex(t, 2), t1, t2, n);
        const Vec3 d = x - near.closest.point;
        slab[at] = SphWallBinding{t, near.closest.w0, near.closest.w1, near.closest.w2,
                                  Vec3{dot(d, t1), dot(d, t2), dot(d, n)}};
        keep[at] = 1;
      }
    for (std::size_t at = 0; at < slab.size(); ++at)
      if (keep[at])
        out.push_back(slab[at]);
  }
  return out;
}

std::unique_ptr<SphFluid> make_sph_fluid(const SphFluidSetup& setup, execution::Backend backend) {
  check_setup(setup);
  const SphTimeStep limits = sph_time_step(setup);
  const double least_c0 =
      minimum_sound_speed(setup.max_flow_speed, limits.depth, norm(setup.gravity));
  if (setup.sound_speed > 0)
    require(setup.sound_speed >= least_c0 * (1 - 1e-12), "sound_speed", setup.sound_speed,
            ">= " + format(least_c0) +
                " m/s: ten times the larger of max_flow_speed and sqrt(g depth) for a depth of " +
                format(limits.depth) + " m");
  SphTimeStep step = limits;
  if (setup.time_step > 0) {
    require(setup.time_step <= limits.chosen * (1 + 1e-12), "time_step", setup.time_step,
            "up to the stable " + format(limits.chosen) + " s");
    step.chosen = setup.time_step;
  }
  // Fluid particles must start in front of the walls (a filling beyond the mill is refused).
  if (!setup.wall_triangle.empty()) {
    const TriangleBins bins(setup, setup.wall_layers * setup.particle_spacing);
    for (std::size_t i = 0; i < setup.position.size(); ++i) {
      const auto near = bins.nearest(setup.position[i]);
      if (near.triangle >= 0 && near.side <= 0) {
        const Vec3 x = setup.position[i];
        throw std::invalid_argument("SphFluidSetup.position[" + std::to_string(i) + "] = (" +
                                    format(x.x) + ", " + format(x.y) + ", " + format(x.z) +
                                    ") lies behind wall triangle " + std::to_string(near.triangle) +
                                    " (allowed: in front of every wall)");
      }
    }
  }
  std::vector<SphWallBinding> walls = sample_sph_wall_particles(setup);
  if (!setup.wall_triangle.empty() && walls.empty())
    throw std::invalid_argument(
        "SphFluidSetup.particle_spacing = " + format(setup.particle_spacing) +
        ": no wall particle lies behind the walls (allowed: a spacing the walls resolve)");
  if (backend == execution::Backend::cuda) {
#if defined(TUMBLER_HAVE_CUDA)
    return detail::make_cuda_sph_fluid(setup, step, std::move(walls));
#else
    throw std::invalid_argument("SphFluid: this build has no CUDA backend (allowed: cpu)");
#endif
  }
  return detail::make_cpu_sph_fluid(setup, step, std::move(walls));
}

std::unique_ptr<SphFluid> restore_sph_fluid(const SphFluidSetup& setup,
                                            const SphFluidState& state,
                                            execution::Backend backend) {
  if (state.fluid < 1 || state.position.size() < std::size_t(state.fluid) ||
      state.velocity.size() < std::size_t(state.fluid))
    throw std::invalid_argument("restore_sph_fluid: the state holds " +
                                std::to_string(state.position.size()) + " positions for " +
                                std::to_string(state.fluid) + " fluid particles");
  SphFluidSetup s = setup;
  s.position.assign(state.position.begin(), state.position.begin() + state.fluid);
  s.velocity.assign(state.velocity.begin(), state.velocity.begin() + state.fluid);
  s.density.clear();
  s.wall_vertex = state.wall_vertex;
  check_setup(s);
  for (const SphWallBinding& b : state.wall_binding)
    if (b.triangle < 0 || 3 * std::size_t(b.triangle) + 2 >= s.wall_triangle.size())
      throw std::invalid_argument("restore_sph_fluid: a wall particle on triangle " +
                                  std::to_string(b.triangle) + " of " +
                                  std::to_string(s.wall_triangle.size() / 3));
  std::unique_ptr<SphFluid> fluid;
  if (backend == execution::Backend::cuda) {
#if defined(TUMBLER_HAVE_CUDA)
    fluid = detail::make_cuda_sph_fluid(s, state.step, state.wall_binding);
#else
    throw std::invalid_argument("SphFluid: this build has no CUDA backend (allowed: cpu)");
#endif
  } else {
    fluid = detail::make_cpu_sph_fluid(s, state.step, state.wall_binding);
  }
  fluid->restore_state(state);
  return fluid;
}

std::vector<Vec3> sph_fill_box(Vec3 lo, Vec3 hi, double dp) {
  std::vector<Vec3> x;
  const int nx = int(std::floor((hi.x - lo.x) / dp + 1e-9)),
            ny = int(std::floor((hi.y - lo.y) / dp + 1e-9)),
            nz = int(std::floor((hi.z - lo.z) / dp + 1e-9));
  x.reserve(std::size_t(std::max(nx, 0)) * std::max(ny, 0) * std::max(nz, 0));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        x.push_back(Vec3{real(lo.x + (i + 0.5) * dp), real(lo.y + (j + 0.5) * dp),
                         real(lo.z + (k + 0.5) * dp)});
  return x;
}

void sph_hydrostatic_column(SphFluidSetup& s, Vec3 surface) {
  const double g = norm(s.gravity);
  if (g == 0)
    return;
  const SphTimeStep t = sph_time_step(s);
  const double rho0 = s.rest_density, gamma = s.eos_exponent;
  const double stiffness = t.sound_speed * t.sound_speed * rho0 / gamma;
  const double a = rho0 * g / stiffness;  // rho_H(d) = rho0 (1 + a d)^(1/gamma)
  const Vec3 down = (real(1) / real(g)) * s.gravity;
  s.density.resize(s.position.size());
  std::vector<double> depth(s.position.size());
  double deepest_shift = 0, deepest = -1;
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const double d0 = std::max(0.0, double(dot(down, s.position[i] - surface)));
    // The integral of rho_H from 0 to d is rho0 d0, in closed form.
    depth[i] = (std::pow(1 + a * d0 * (gamma + 1) / gamma, gamma / (gamma + 1)) - 1) / a;
    if (d0 > deepest) {
      deepest = d0;
      deepest_shift = depth[i] - d0;
    }
  }
  // The deepest particles rest on the floor and keep their place; the surface sinks by the
  // column's compression.
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const double d0 = std::max(0.0, double(dot(down, s.position[i] - surface)));
    s.position[i] += real(depth[i] - d0 - deepest_shift) * down;
    // depth[i] is also the particle's depth below the sunk surface.
    s.density[i] = real(rho0 * std::pow(1 + a * depth[i], 1 / gamma));
  }
}

}  // namespace tumbler::charge
