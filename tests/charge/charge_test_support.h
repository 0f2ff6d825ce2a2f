#pragma once
// Helpers that build small DEM systems for the charge tests.

#include <cmath>
#include <random>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/charge/contact_calibration.h"

namespace tumbler::charge::test {

/// One particle material (index 0) and one wall material (index 1), the same pair
/// constants for every pair.
inline ChargeSetup two_material_setup(
    NormalContactModel law,
    double restitution,
    double friction,
    double youngs = 1e8,
    double linear_kn = 1e5,
    double rolling = 0.0,
    RollingResistanceModel rolling_model = RollingResistanceModel::none) {
  std::vector<Material> materials(2);
  materials[0].name = "steel";
  materials[0].youngs_modulus = youngs;
  materials[0].poisson_ratio = 0.3;
  materials[1] = materials[0];
  materials[1].name = "wall";
  materials[1].is_wall = true;
  PairInteraction q;
  q.restitution = restitution;
  q.friction = friction;
  q.rolling_friction = rolling;
  ChargeSetup s;
  s.model.normal = law;
  s.model.rolling = rolling_model;
  s.material_count = 2;
  s.pair = make_pair_table(materials, std::vector<PairInteraction>(4, q), linear_kn, 2.0 / 7.0);
  return s;
}

inline void add_particle(ChargeSetup& s,
                         Vec3 x,
                         Vec3 v,
                         real radius,
                         real density = 7800,
                         Vec3 spin = Vec3{0, 0, 0},
                         int material = 0) {
  s.position.push_back(x);
  s.velocity.push_back(v);
  s.spin.push_back(spin);
  s.radius.push_back(radius);
  s.density.push_back(density);
  s.material.push_back(material);
}

/// A flat square wall in the plane y = y0, spanning [x0, x1] x [z0, z1], split into
/// n x n squares of two triangles each (normal +y). Returns the first vertex index.
inline int add_flat_wall(ChargeSetup& s,
                         double y0,
                         double x0,
                         double x1,
                         double z0,
                         double z1,
                         int n,
                         int material = 1) {
  const int base = int(s.wall_vertex.size());
  for (int k = 0; k <= n; ++k)
    for (int i = 0; i <= n; ++i)
      s.wall_vertex.push_back(
          Vec3{real(x0 + (x1 - x0) * i / n), real(y0), real(z0 + (z1 - z0) * k / n)});
  auto at = [&](int i, int k) { return base + k * (n + 1) + i; };
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i) {
      // counterclockwise seen from +y
      for (int v :
           {at(i, k), at(i, k + 1), at(i + 1, k + 1), at(i, k), at(i + 1, k + 1), at(i + 1, k)})
        s.wall_triangle.push_back(v);
      s.wall_triangle_material.push_back(material);
      s.wall_triangle_material.push_back(material);
    }
  return base;
}

inline double sphere_mass(double r, double rho = 7800) {
  return 4.0 / 3.0 * M_PI * r * r * r * rho;
}

/// A 48-sided drum of radius R (wall material 1) extruded over the periodic length L, and the
/// periodic domain around it.
inline void add_drum_walls(ChargeSetup& s, double R, double L) {
  s.periodic_z = true;
  s.domain_min = Vec3{real(-R), real(-R), 0};
  s.domain_max = Vec3{real(R), real(R), real(L)};
  const int sides = 48;
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    for (double z : {0.0, L})
      s.wall_vertex.push_back(Vec3{real(R * std::cos(a)), real(R * std::sin(a)), real(z)});
  }
  for (int k = 0; k < sides; ++k) {
    const int a0 = 2 * k, a1 = 2 * k + 1, b0 = 2 * ((k + 1) % sides), b1 = b0 + 1;
    for (int v : {a0, b0, b1, a0, b1, a1})
      s.wall_triangle.push_back(v);
    s.wall_triangle_material.push_back(1);
    s.wall_triangle_material.push_back(1);
  }
}

/// Whether a ball placed at x would overlap one already in `s`: centres closer than 8.5 mm (two of
/// the drums' largest balls), z taken periodic over L.
inline bool clashes_in_drum(const ChargeSetup& s, Vec3 x, double L) {
  for (const Vec3& p : s.position) {
    Vec3 d = p - x;
    if (d.z > L / 2)
      d.z -= L;
    if (d.z < -L / 2)
      d.z += L;
    if (norm(d) < 0.0085)
      return true;
  }
  return false;
}

/// 2000 mixed-size balls (2.5-4 mm) heaped at random in a 48-sided drum of radius 0.15 m,
/// periodic over 0.06 m, with friction and rolling resistance: a short, chaotic granular flow.
inline ChargeSetup drum_case() {
  ChargeSetup s = two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.5, 1e8, 1e5, 0.05,
                                     RollingResistanceModel::constant_torque);
  const double R = 0.15, L = 0.06;
  s.time_step = 2e-5;
  s.skin = 0.001;
  add_drum_walls(s, R, L);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  int placed = 0;
  for (int k = 0; placed < 2000 && k < 100000; ++k) {
    const double x = -0.12 + 0.24 * u(rng), y = -0.12 + 0.24 * u(rng), z = L * u(rng);
    if (x * x + y * y > 0.12 * 0.12)
      continue;
    if (clashes_in_drum(s, Vec3{real(x), real(y), real(z)}, L))
      continue;
    add_particle(s, Vec3{real(x), real(y), real(z)},
                 Vec3{real(u(rng) - 0.5), real(u(rng) - 0.5), real(u(rng) - 0.5)},
                 real(0.0025 + 0.0015 * u(rng)));
    ++placed;
  }
  return s;
}

}  // namespace tumbler::charge::test
