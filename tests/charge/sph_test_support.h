#pragma once
// Helpers that build small SPH fluids for the slurry tests: periodic channels and columns
// between flat walls of triangles.

#include <algorithm>
#include <cmath>
#include <vector>

#include "tumbler/charge/sph_fluid.h"

namespace tumbler::charge::test {

/// Adds the rectangle a, b, c, d (in order round it) as two triangles whose normal
/// (b - a) x (c - a) points into the fluid.
inline void add_sph_quad(SphFluidSetup& s, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  const int first = int(s.wall_vertex.size());
  s.wall_vertex.insert(s.wall_vertex.end(), {a, b, c, d});
  s.wall_triangle.insert(s.wall_triangle.end(),
                         {first, first + 1, first + 2, first, first + 2, first + 3});
}

/// A horizontal wall in the plane y = y0 over [0, lx] x [0, lz], facing up (+y) or down.
inline void add_sph_floor(SphFluidSetup& s, double y0, double lx, double lz, bool facing_up) {
  const real y = real(y0), x = real(lx), z = real(lz);
  if (facing_up)
    add_sph_quad(s, Vec3{0, y, 0}, Vec3{0, y, z}, Vec3{x, y, z}, Vec3{x, y, 0});
  else
    add_sph_quad(s, Vec3{0, y, 0}, Vec3{x, y, 0}, Vec3{x, y, z}, Vec3{0, y, z});
}

/// A fluid layer periodic in x and z (n_xz spacings along each), between a floor at y = 0 and,
/// if `lid`, a lid at y = height; the fluid fills 0 < y < height.
inline SphFluidSetup periodic_layer(double dp, int n_xz, double height, bool lid) {
  SphFluidSetup s;
  s.particle_spacing = dp;
  const double l = n_xz * dp;
  s.domain_min = Vec3{0, real(-4 * dp), 0};
  s.domain_max = Vec3{real(l), real(height + 4 * dp), real(l)};
  s.periodic[0] = s.periodic[2] = true;
  s.position = sph_fill_box(Vec3{0, 0, 0}, Vec3{real(l), real(height), real(l)}, dp);
  add_sph_floor(s, 0, l, l, true);
  if (lid)
    add_sph_floor(s, height, l, l, false);
  return s;
}

/// Mean of f over the fluid particles in each layer of thickness dp above y = 0.
template <class F>
std::vector<double> layer_means(const SphSnapshot& snap, double dp, int layers, F f) {
  std::vector<double> sum(std::size_t(layers), 0.0), count(std::size_t(layers), 0.0);
  for (std::size_t i = 0; i < snap.position.size(); ++i) {
    const int k = int(std::floor(snap.position[i].y / dp));
    if (k >= 0 && k < layers) {
      sum[std::size_t(k)] += f(i);
      count[std::size_t(k)] += 1;
    }
  }
  for (int k = 0; k < layers; ++k)
    sum[std::size_t(k)] /= std::max(count[std::size_t(k)], 1.0);
  return sum;
}

}  // namespace tumbler::charge::test
