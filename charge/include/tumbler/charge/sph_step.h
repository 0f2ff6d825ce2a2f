#pragma once
/// @file sph_step.h
/// The SPH step's per-particle functions on plain views, written once for every execution
/// policy (sph_core.h launches them): the cell search, the wall particles' state (Adami's
/// extrapolation), the shear rate, the density rate, the acceleration, and the wall particles'
/// placement on their triangles. The laws are in sph_kernel.h, sph_equation_of_state.h,
/// sph_density_diffusion.h and sph_viscosity.h.

#include <cmath>

#include "tumbler/charge/fluid_particle_drag.h"
#include "tumbler/charge/sph_density_diffusion.h"
#include "tumbler/charge/sph_equation_of_state.h"
#include "tumbler/charge/sph_kernel.h"
#include "tumbler/charge/sph_viscosity.h"
#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// Fluid particles occupy slots [0, fluid_count), wall particles [fluid_count, count).
struct SphParticleView {
  Vec3* position;
  Vec3* velocity;          ///< fluid: the state; wall: the wall's own velocity there
  Vec3* viscous_velocity;  ///< wall: the no-slip velocity the fluid's viscosity sees; fluid: unused
  Vec3* acceleration;      ///< fluid: dv/dt at the last evaluation
  real* density;           ///< fluid: the superficial density eps rho_f (rho_f without balls)
  real* pressure;
  real* viscosity;  ///< dynamic viscosity of each fluid particle [Pa s]
  real* voidage;    ///< the fluid's volume fraction at each fluid particle (1 without balls)
  Vec3* coupling_acceleration;  ///< the balls' drag and buoyancy reaction on each fluid particle
  int fluid_count;
  int count;
};

/// A cell grid of cell size >= 2h along each axis, any axis periodic (a periodic axis then has
/// at least three cells, so the 27 neighbour cells are distinct).
struct SphGridView {
  Vec3 origin;
  real cell_size[3];
  int cells[3];
  int periodic[3];
  real period[3];
  /// 1, or 2: each cell's particles in two runs, the slots below `split` (the fluid) first and
  /// the rest (the walls) after, so that a pass over the fluid alone skips the walls.
  int kinds;
  int split;
  const int* cell_start;  ///< first sorted slot of each run, at cell * kinds + kind
  const int* cell_end;    ///< one past its last; start == end: empty
  const int* sorted;      ///< particle slots in cell order
};

struct SphParameters {
  WendlandKernel kernel;
  TaitEquationOfState eos;
  real mass;               ///< of every particle, rho0 dp^3 [kg]
  real eta2;               ///< (0.1 h)^2, keeps the pair terms finite at small r
  real delta_h_c0;         ///< density diffusion: delta h c0
  real alpha_c0_h;         ///< artificial viscosity: alpha c0 h
  Vec3 gravity;            ///< [m/s^2]
  Vec3 body_acceleration;  ///< a further uniform acceleration (drives a periodic channel)
  HerschelBulkleyViscosity rheology;
  int newtonian;  ///< 1: every particle has viscosity rheology.consistency
};

TUMBLER_HD_INLINE int sph_cell_coordinate(const SphGridView& g, real x, int axis) {
  const real origin = axis == 0 ? g.origin.x : (axis == 1 ? g.origin.y : g.origin.z);
  int c = int(std::floor((x - origin) / g.cell_size[axis]));
  if (g.periodic[axis]) {
    c %= g.cells[axis];
    return c < 0 ? c + g.cells[axis] : c;
  }
  return c < 0 ? 0 : (c >= g.cells[axis] ? g.cells[axis] - 1 : c);
}

TUMBLER_HD_INLINE int sph_cell_index(const SphGridView& g, Vec3 x) {
  return (sph_cell_coordinate(g, x.z, 2) * g.cells[1] + sph_cell_coordinate(g, x.y, 1)) *
             g.cells[0] +
         sph_cell_coordinate(g, x.x, 0);
}

/// x_i - x_j by the shortest periodic image.
TUMBLER_HD_INLINE Vec3 sph_separation(const SphGridView& g, Vec3 xi, Vec3 xj) {
  Vec3 r = xi - xj;
  r.x = periodic_delta(r.x, g.periodic[0], g.period[0]);
  r.y = periodic_delta(r.y, g.periodic[1], g.period[1]);
  r.z = periodic_delta(r.z, g.periodic[2], g.period[2]);
  return r;
}

/// The cells to visit along one axis around cell c: c - reach .. c + reach, clipped to the grid,
/// or every cell once along a periodic axis of fewer than 2 reach + 1 cells (so no cell is
/// visited twice; the shortest image then picks the pair's one separation, which needs the
/// support under half the period).
struct SphCellRange {
  int first, last;  ///< offsets from c, or cell indices when `all`
  bool all;
};
TUMBLER_HD_INLINE SphCellRange sph_cell_range(int cells, int periodic, int reach) {
  if (periodic && 2 * reach + 1 > cells)
    return SphCellRange{0, cells - 1, true};
  return SphCellRange{-reach, reach, false};
}
/// The cell index of step k of a range around c along an axis, or -1 outside a bounded grid.
TUMBLER_HD_INLINE int sph_range_cell(const SphCellRange& r, int c, int k, int cells, int periodic) {
  if (r.all)
    return k;
  int x = c + k;
  if (periodic)
    return x < 0 ? x + cells : (x >= cells ? x - cells : x);
  return x < 0 || x >= cells ? -1 : x;
}

/// Calls visit(j) for every particle j != i in the cells within `reach` cells of x_i along each
/// axis (27 cells for reach 1) whose slot lies in [first, last), in cell order and in each cell
/// the fluid before the walls (the same order on every backend and thread count); the visitor
/// tests the distance.
template <class Visit>
TUMBLER_HD_INLINE void sph_for_each_neighbour(
    const SphGridView& g, int i, Vec3 xi, int first, int last, Visit&& visit, int reach = 1) {
  const int c[3] = {sph_cell_coordinate(g, xi.x, 0), sph_cell_coordinate(g, xi.y, 1),
                    sph_cell_coordinate(g, xi.z, 2)};
  const SphCellRange rx = sph_cell_range(g.cells[0], g.periodic[0], reach),
                     ry = sph_cell_range(g.cells[1], g.periodic[1], reach),
                     rz = sph_cell_range(g.cells[2], g.periodic[2], reach);
  for (int kz = rz.first; kz <= rz.last; ++kz) {
    const int z = sph_range_cell(rz, c[2], kz, g.cells[2], g.periodic[2]);
    if (z < 0)
      continue;
    for (int ky = ry.first; ky <= ry.last; ++ky) {
      const int y = sph_range_cell(ry, c[1], ky, g.cells[1], g.periodic[1]);
      if (y < 0)
        continue;
      for (int kx = rx.first; kx <= rx.last; ++kx) {
        const int x = sph_range_cell(rx, c[0], kx, g.cells[0], g.periodic[0]);
        if (x < 0)
          continue;
        const int cell = (z * g.cells[1] + y) * g.cells[0] + x;
        for (int kind = 0; kind < g.kinds; ++kind) {
          if (g.kinds == 2 && (kind == 0 ? first >= g.split : last <= g.split))
            continue;  // a run wholly outside [first, last)
          const int run = cell * g.kinds + kind;
          for (int k = g.cell_start[run]; k < g.cell_end[run]; ++k) {
            const int j = g.sorted[k];
            if (j == i || j < first || j >= last)
              continue;
            visit(j);
          }
        }
      }
    }
  }
}

/// A wall particle's state from the fluid around it (Adami, Hu and Adams 2012, J. Comput. Phys.
/// 231): the pressure that balances the fluid's, extrapolated along the wall's acceleration
/// relative to the body force,
///   p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf,
/// the density from the equation of state, and the no-slip velocity 2 v_w - (Shepard average of
/// the fluid's velocity) for the viscous term. With no fluid near: rest density, zero pressure.
TUMBLER_HD_INLINE void sph_wall_state(int w,
                                      const SphParticleView& p,
                                      const SphGridView& g,
                                      const SphParameters& s) {
  const Vec3 xw = p.position[w];
  real sum_w = 0, sum_pw = 0;
  Vec3 sum_rho_r{0, 0, 0}, sum_v{0, 0, 0};
  sph_for_each_neighbour(g, w, xw, 0, p.fluid_count, [&](int f) {
    const Vec3 r = sph_separation(g, xw, p.position[f]);
    const real r2 = norm2(r);
    if (r2 >= s.kernel.support2)
      return;
    const real wf = s.kernel.value(r2);
    sum_w += wf;
    sum_pw += p.pressure[f] * wf;
    sum_rho_r += (p.density[f] / p.voidage[f] * wf) * r;
    sum_v += wf * p.velocity[f];
  });
  if (sum_w <= 0) {
    p.pressure[w] = 0;
    p.density[w] = s.eos.rest_density;
    p.viscous_velocity[w] = p.velocity[w];
    return;
  }
  const Vec3 body = s.gravity + s.body_acceleration;
  const real pw = (sum_pw + dot(body, sum_rho_r)) / sum_w;
  p.pressure[w] = pw;
  p.density[w] = s.eos.density(pw);
  p.viscous_velocity[w] = real(2) * p.velocity[w] - (1 / sum_w) * sum_v;
}

/// A fluid particle's shear rate sqrt(2 D:D) from the SPH velocity gradient
/// grad v_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij (walls at their no-slip velocity), and from it
/// its apparent viscosity by the slurry's rheology.
TUMBLER_HD_INLINE void sph_fluid_viscosity(int i,
                                           const SphParticleView& p,
                                           const SphGridView& g,
                                           const SphParameters& s) {
  const Vec3 xi = p.position[i], vi = p.velocity[i];
  real grad[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  sph_for_each_neighbour(g, i, xi, 0, p.count, [&](int j) {
    const Vec3 r = sph_separation(g, xi, p.position[j]);
    const real r2 = norm2(r);
    if (r2 >= s.kernel.support2)
      return;
    const Vec3 vj = j < p.fluid_count ? p.velocity[j] : p.viscous_velocity[j];
    const Vec3 dv = vj - vi;
    const Vec3 gw = s.kernel.gradient_factor(r2) * r;
    const real vol = s.mass / p.density[j];
    const real a[3] = {dv.x, dv.y, dv.z}, b[3] = {gw.x, gw.y, gw.z};
    for (int m = 0; m < 3; ++m)
      for (int n = 0; n < 3; ++n)
        grad[m][n] += vol * a[m] * b[n];
  });
  real dd = 0;
  for (int m = 0; m < 3; ++m)
    for (int n = 0; n < 3; ++n) {
      const real d = real(0.5) * (grad[m][n] + grad[n][m]);
      dd += d * d;
    }
  p.viscosity[i] = s.rheology.at(std::sqrt(2 * dd));
}

/// Acceleration of fluid particle i from particle j (fluid or wall) at separation r_ij: pressure
/// (-m_j (p_i + p_j) / (rho_i rho_j) grad_i W), artificial and laminar viscosity. The same
/// function gives a wall particle the force it feels, with the opposite sign (sph_wall_force).
TUMBLER_HD_INLINE Vec3 sph_pair_acceleration(
    const SphParticleView& p, const SphParameters& s, int i, int j, Vec3 r, real r2) {
  const real f = s.kernel.gradient_factor(r2);
  const real rho_i = p.density[i], rho_j = p.density[j];
  const bool wall = j >= p.fluid_count;
  const real mu_j = wall ? p.viscosity[i] : p.viscosity[j];
  Vec3 a = (-s.mass * (p.pressure[i] + p.pressure[j]) / (rho_i * rho_j) * f) * r;
  const Vec3 v_ij = p.velocity[i] - p.velocity[j];
  if (s.alpha_c0_h > 0)
    a += monaghan_artificial_viscosity(s.alpha_c0_h, s.mass, rho_i, rho_j, v_ij, r, r2, f, s.eta2);
  const Vec3 viscous_v_ij = wall ? p.velocity[i] - p.viscous_velocity[j] : v_ij;
  a += morris_laminar_viscosity(p.viscosity[i], mu_j, s.mass, rho_i, rho_j, viscous_v_ij, r2, f,
                                s.eta2);
  return a;
}

/// A fluid particle's density rate: continuity over all neighbours (walls at their own
/// velocity) with density diffusion between fluid particles,
///   drho_i/dt = sum_j m_j v_ij . grad_i W_ij + diffusion,
/// for the superficial density rho = eps rho_f: the sum is the rate of the mixture-volume density
/// sum_j m_j W_ij; the diffusion acts on the fluid's own density rho_f = rho / eps (with the
/// mixture volume m_j / rho_j), scaled by eps_i.
TUMBLER_HD_INLINE real sph_density_rate(int i,
                                        const SphParticleView& p,
                                        const SphGridView& g,
                                        const SphParameters& s) {
  const Vec3 xi = p.position[i], vi = p.velocity[i];
  const real eps_i = p.voidage[i], rho_i = p.density[i] / eps_i, p_i = p.pressure[i];
  real drho = 0;
  sph_for_each_neighbour(g, i, xi, 0, p.count, [&](int j) {
    const Vec3 r = sph_separation(g, xi, p.position[j]);
    const real r2 = norm2(r);
    if (r2 >= s.kernel.support2)
      return;
    const real f = s.kernel.gradient_factor(r2);
    drho += s.mass * f * dot(vi - p.velocity[j], r);
    if (j < p.fluid_count && s.delta_h_c0 > 0)
      drho += eps_i * fourtakas_density_diffusion(s.delta_h_c0, s.eos, s.mass / p.voidage[j], rho_i,
                                                  p.density[j] / p.voidage[j], p_i, p.pressure[j],
                                                  r, r2, f, s.eta2, s.gravity);
  });
  return drho;
}

/// A fluid particle's acceleration: sph_pair_acceleration over all neighbours, plus gravity and
/// the body force.
TUMBLER_HD_INLINE Vec3 sph_fluid_acceleration(int i,
                                              const SphParticleView& p,
                                              const SphGridView& g,
                                              const SphParameters& s) {
  const Vec3 xi = p.position[i];
  Vec3 a = s.gravity + s.body_acceleration;
  sph_for_each_neighbour(g, i, xi, 0, p.count, [&](int j) {
    const Vec3 r = sph_separation(g, xi, p.position[j]);
    const real r2 = norm2(r);
    if (r2 >= s.kernel.support2)
      return;
    a += sph_pair_acceleration(p, s, i, j, r, r2);
  });
  return a;
}

/// The force the fluid puts on wall particle w: minus the sum of what w does to each fluid
/// particle near it (the pair law is antisymmetric, so momentum crosses the wall exactly).
TUMBLER_HD_INLINE Vec3 sph_wall_force(int w,
                                      const SphParticleView& p,
                                      const SphGridView& g,
                                      const SphParameters& s) {
  const Vec3 xw = p.position[w];
  Vec3 force{0, 0, 0};
  sph_for_each_neighbour(g, w, xw, 0, p.fluid_count, [&](int f) {
    const Vec3 r = sph_separation(g, p.position[f], xw);
    const real r2 = norm2(r);
    if (r2 >= s.kernel.support2)
      return;
    force -= s.mass * sph_pair_acceleration(p, s, f, w, r, r2);
  });
  return force;
}

/// Where a wall particle sits on the wall: its triangle, the barycentric weights of the point of
/// the triangle nearest it, and its offset from that point in the triangle's frame (along the
/// first edge, in plane across it, along the normal; negative normal offsets lie behind the
/// wall). A deforming or moving wall carries it along.
struct SphWallBinding {
  int triangle;
  real w0, w1, w2;
  Vec3 offset;
};

struct SphWallView {
  const Vec3* vertex;           ///< current positions
  const Vec3* vertex_velocity;  ///< current velocities
  const int* triangle;          ///< 3 vertex indices per triangle
  const SphWallBinding* binding;
};

/// A triangle's frame: unit first edge t1, in-plane t2 = n x t1, unit normal n = e1 x e2.
TUMBLER_HD_INLINE void sph_triangle_frame(Vec3 a, Vec3 b, Vec3 c, Vec3& t1, Vec3& t2, Vec3& n) {
  n = cross(b - a, c - a);
  n = (1 / norm(n)) * n;
  t1 = b - a;
  t1 = (1 / norm(t1)) * t1;
  t2 = cross(n, t1);
}

/// Places wall particle w (slot fluid_count + w) on its triangle, with the wall's velocity there.
TUMBLER_HD_INLINE void sph_place_wall_particle(int w,
                                               const SphParticleView& p,
                                               const SphWallView& v) {
  const SphWallBinding b = v.binding[w];
  const int ia = v.triangle[3 * b.triangle], ib = v.triangle[3 * b.triangle + 1],
            ic = v.triangle[3 * b.triangle + 2];
  const Vec3 a = v.vertex[ia], bb = v.vertex[ib], c = v.vertex[ic];
  Vec3 t1, t2, n;
  sph_triangle_frame(a, bb, c, t1, t2, n);
  const int slot = p.fluid_count + w;
  p.position[slot] =
      b.w0 * a + b.w1 * bb + b.w2 * c + b.offset.x * t1 + b.offset.y * t2 + b.offset.z * n;
  p.velocity[slot] =
      b.w0 * v.vertex_velocity[ia] + b.w1 * v.vertex_velocity[ib] + b.w2 * v.vertex_velocity[ic];
}

// ---------------------------------------------------------------- the balls of the charge
// The slurry's two-way, locally averaged coupling with the balls (Robinson, Ramaioli and Luding
// 2014): the fluid sees the balls through its voidage eps, the solid fraction of the balls'
// volumes smoothed by a kernel of length h_c; each ball feels the drag of the fluid's velocity
// interpolated at it and the fluid's pressure gradient there (-V_b grad p, the buoyancy), and
// the fluid particles around it feel the opposite of that force, shared by their kernel weights.

/// The balls as the fluid sees them, in the setup's (persistent) order.
struct SphBallView {
  const Vec3* position;
  const Vec3* velocity;
  const real* radius;
  Vec3* force;   ///< the fluid's force on each ball [N]
  real* weight;  ///< sum_i V_i W(x_b - x_i) over the fluid particles near it (0: none)
  int count;
};

struct SphCouplingParameters {
  WendlandKernel solid_kernel;  ///< smooths the balls' volumes into the voidage
  real min_voidage;             ///< the voidage's floor (a packed bed's)
  FluidDragLaw drag_law;
  real viscosity;  ///< the drag laws' mu [Pa s]
};

/// The voidage at fluid particle i: 1 - sum_b V_b W_c(x_i - x_b), floored.
TUMBLER_HD_INLINE void sph_fluid_voidage(int i,
                                         const SphParticleView& p,
                                         const SphBallView& b,
                                         const SphGridView& ball_grid,
                                         const SphCouplingParameters& c) {
  const Vec3 xi = p.position[i];
  real solid = 0;
  sph_for_each_neighbour(ball_grid, -1, xi, 0, b.count, [&](int k) {
    const real r2 = norm2(sph_separation(ball_grid, xi, b.position[k]));
    if (r2 >= c.solid_kernel.support2)
      return;
    const real r = b.radius[k];
    solid += real(4.1887902047863905) * r * r * r * c.solid_kernel.value(r2);
  });
  const real eps = 1 - solid;
  p.voidage[i] = eps > c.min_voidage ? eps : c.min_voidage;
}

/// The fluid's force on ball k: drag at the fluid's velocity and voidage interpolated at the
/// ball over the coarse kernel and -V_b grad p, the pressure gradient over the same kernel in
/// the difference form sum_i V_i (p_i - p_b) grad W, both scaled by the ball's immersed share
/// (the Shepard sum capped at 1). The coarse kernel, wider than the balls' spacing, keeps the
/// fluid's own reaction around the ball from slowing the velocity it samples (the unresolved
/// coupling's self-induced slip). `reach`: the fluid grid's cells that the kernel's support spans.
TUMBLER_HD_INLINE void sph_ball_force(int k,
                                      const SphParticleView& p,
                                      const SphGridView& g,
                                      const SphParameters& s,
                                      const SphBallView& b,
                                      const SphCouplingParameters& c,
                                      int reach) {
  const Vec3 xb = b.position[k];
  const WendlandKernel& w = c.solid_kernel;
  // One pass: sum_i V_i (p_i - p_b) grad W = sum_i V_i p_i grad W - p_b sum_i V_i grad W, with
  // p_b the Shepard mean known only at the pass's end.
  real weight = 0, eps = 0, pressure = 0;
  Vec3 u{0, 0, 0}, grad_pv{0, 0, 0}, grad_v{0, 0, 0};
  sph_for_each_neighbour(
      g, -1, xb, 0, p.fluid_count,
      [&](int i) {
        const Vec3 r = sph_separation(g, xb, p.position[i]);
        const real r2 = norm2(r);
        if (r2 >= w.support2)
          return;
        const real vol = s.mass / p.density[i];
        const real vw = vol * w.value(r2);
        weight += vw;
        eps += vw * p.voidage[i];
        pressure += vw * p.pressure[i];
        u += vw * p.velocity[i];
        const Vec3 gv = (vol * w.gradient_factor(r2)) * r;
        grad_pv += p.pressure[i] * gv;
        grad_v += gv;
      },
      reach);
  b.weight[k] = weight;
  if (weight <= 0) {
    b.force[k] = Vec3{0, 0, 0};
    return;
  }
  const real inv = 1 / weight;
  const real pb = pressure * inv;
  const Vec3 grad_p = grad_pv - pb * grad_v;
  const real radius = b.radius[k];
  const real volume = real(4.1887902047863905) * radius * radius * radius;
  const FluidParticleSlip slip{inv * u - b.velocity[k], eps * inv, s.eos.rest_density, c.viscosity,
                               2 * radius};
  // Both forces scale with the ball's immersed share, so that a ball at the pulp's edge (few fluid
  // particles around it, a small Shepard sum) neither feels a full buoyancy nor hands the few
  // particles near it a force far beyond their share.
  const real immersed = weight < 1 ? weight : real(1);
  b.force[k] = immersed * (fluid_particle_drag(c.drag_law, slip) - volume * grad_p);
}

/// Fluid particle i's share of the opposite of the balls' forces near it, per unit of its mass,
/// over the coarse kernel:
///   -sum_b F_b V_i W_c(x_i - x_b) / (W_b m_i), W_b = sum_i' V_i' W_c(x_b - x_i'),
/// so the fluid takes exactly the opposite of what the balls take.
TUMBLER_HD_INLINE Vec3 sph_coupling_reaction(int i,
                                             const SphParticleView& p,
                                             const SphParameters& s,
                                             const SphBallView& b,
                                             const SphGridView& ball_grid,
                                             const SphCouplingParameters& c) {
  const Vec3 xi = p.position[i];
  Vec3 a{0, 0, 0};
  const real volume = s.mass / p.density[i];
  sph_for_each_neighbour(ball_grid, -1, xi, 0, b.count, [&](int k) {
    const real r2 = norm2(sph_separation(ball_grid, xi, b.position[k]));
    if (r2 >= c.solid_kernel.support2 || b.weight[k] <= 0)
      return;
    a -= (volume * c.solid_kernel.value(r2) / (b.weight[k] * s.mass)) * b.force[k];
  });
  return a;
}

// ---------------------------------------------------------------- the charge as a porous medium
// The cheaper, one-way coupling of CSIRO's porous-media method (Cleary, Sinnott and Morrison
// 2006): the pulp flows through the charge's averaged solid fraction and velocity on a polar
// grid, resisted by the drag law the balls would feel, summed over the balls of each volume;
// nothing goes back to the balls.

/// The porous field as the fluid's steps read it (SphPorousField).
struct SphPorousView {
  const real* solid_fraction;
  const Vec3* solid_velocity;
  int radial, angular;
  real outer_radius, diameter;
  real min_voidage;
  FluidDragLaw drag_law;
  real viscosity;  ///< the drag law's mu [Pa s]
};

/// Where (x, y) lies on a polar grid of `radial` x `angular` cells out to R, in cells from the
/// grid's edges: r / R radial and atan2(y, x) / (2 pi) angular in [0, angular). The one
/// convention of the porous field's cells, for those who fill it and the fluid that reads it.
TUMBLER_HD_INLINE void sph_porous_cell(
    real x, real y, real outer_radius, int radial, int angular, real& at_radius, real& at_angle) {
  const real two_pi = real(6.283185307179586);
  real a = std::atan2(y, x);
  if (a < 0)
    a += two_pi;
  at_radius = std::sqrt(x * x + y * y) / outer_radius * real(radial);
  at_angle = a / two_pi * real(angular);
  if (at_angle >= real(angular))  // a = 2 pi in rounding
    at_angle -= real(angular);
}

/// The field's solid fraction and velocity at x, bilinear between the cell centres (constant
/// beyond the first and last rings' centres, periodic in angle).
TUMBLER_HD_INLINE void sph_porous_sample(const SphPorousView& f, Vec3 x, real& phi, Vec3& v) {
  real fr, fa;
  sph_porous_cell(x.x, x.y, f.outer_radius, f.radial, f.angular, fr, fa);
  fr -= real(0.5);
  fa -= real(0.5);
  int i0 = int(std::floor(fr));
  real wr = fr - real(i0);
  if (i0 < 0) {
    i0 = 0;
    wr = 0;
  } else if (i0 >= f.radial - 1) {
    i0 = f.radial - 1;
    wr = 0;
  }
  const int i1 = i0 + 1 < f.radial ? i0 + 1 : i0;
  const real fa_floor = std::floor(fa);
  const real wa = fa - fa_floor;
  int j0 = int(fa_floor);
  if (j0 < 0)
    j0 += f.angular;
  const int j1 = j0 + 1 < f.angular ? j0 + 1 : 0;
  const int c00 = i0 * f.angular + j0, c01 = i0 * f.angular + j1, c10 = i1 * f.angular + j0,
            c11 = i1 * f.angular + j1;
  const real w00 = (1 - wr) * (1 - wa), w01 = (1 - wr) * wa, w10 = wr * (1 - wa), w11 = wr * wa;
  phi = w00 * f.solid_fraction[c00] + w01 * f.solid_fraction[c01] + w10 * f.solid_fraction[c10] +
        w11 * f.solid_fraction[c11];
  v = w00 * f.solid_velocity[c00] + w01 * f.solid_velocity[c01] + w10 * f.solid_velocity[c10] +
      w11 * f.solid_velocity[c11];
}

/// Fluid particle i's voidage from the field, and its acceleration from the medium's resistance
/// to its slip over the step dt: with f = (1 - eps) F_d / V_p the drag of the balls of a unit
/// volume and tau = rho_i |slip| / |f| the slip's relaxation time,
///   a = -slip / max(tau, dt),
/// the drag law's own acceleration while the step resolves tau, and no more than removes the
/// slip in one step where it does not (a dense bed of fine balls in a thin pulp), so that the
/// explicit step never reverses it.
TUMBLER_HD_INLINE void sph_porous_resistance(
    int i, const SphParticleView& p, const SphPorousView& f, real rest_density, real dt) {
  real phi;
  Vec3 vs;
  sph_porous_sample(f, p.position[i], phi, vs);
  real eps = 1 - phi;
  eps = eps > f.min_voidage ? eps : f.min_voidage;
  eps = eps < 1 ? eps : real(1);
  p.voidage[i] = eps;
  const Vec3 slip = p.velocity[i] - vs;
  const real speed = norm(slip);
  if (eps >= 1 || speed <= 0) {
    p.coupling_acceleration[i] = Vec3{0, 0, 0};
    return;
  }
  const real d = f.diameter;
  const real volume = real(0.5235987755982988) * d * d * d;
  const FluidParticleSlip s{slip, eps, rest_density, f.viscosity, d};
  const Vec3 drag = ((1 - eps) / volume) * fluid_particle_drag(f.drag_law, s);
  const real per_slip = norm(drag) / (p.density[i] * speed);  // 1 / tau
  const real rate = per_slip * dt < 1 ? per_slip : 1 / dt;
  p.coupling_acceleration[i] = -rate * slip;
}

}  // namespace tumbler::charge
