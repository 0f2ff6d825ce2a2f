// The steel shell as a Fourier-resolved Timoshenko ring (ring_shell.h): a free ring's ovalling
// frequencies and its response to diametral point loads against the thin-ring closed forms, the
// heads' support against a long simply supported tube (beam theory), the steel's wave speed, and
// the ring tied to the rubber: momentum across the bolted interface and the energy ledger.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "explicit_liner_test_fields.h"
#include "tumbler/structure/shell/ring_shell.h"

namespace tumbler::structure {
namespace {

using testing::coarse_liner;
using testing::pilot_materials;
using testing::test_surface_forces;

constexpr double kPi = 3.14159265358979323846;

struct Ring {
  ShellOptions options;
  RingInterface interface;
};

/// A pilot-sized ring: bolted face at 0.745 m, 20 mm steel, a 0.1 m slice, `nodes` angles.
Ring pilot_ring(int nodes, ShellSupport support) {
  Ring r;
  r.options.model = ShellModel::ring;
  r.options.support = support;
  r.options.damping_ratio = 0.0;
  r.interface.radius = 0.745;
  r.interface.slice_length = 0.1;
  for (int i = 0; i < nodes; ++i)
    r.interface.angle.push_back(2.0 * kPi * i / nodes);
  return r;
}

double plane_modulus(const ShellOptions& o) {
  return o.youngs_modulus / (1.0 - o.poisson_ratio * o.poisson_ratio);
}

/// Thin inextensional ring: f_n = sqrt(E'I / (rho A R^4)) n (n^2 - 1) / sqrt(n^2 + 1) / (2 pi).
double thin_ring_frequency(const ShellOptions& o, double R, int n) {
  const double t = o.thickness;
  const double stiffness = plane_modulus(o) * t * t / 12.0 / (o.density * std::pow(R, 4));
  return std::sqrt(stiffness) * n * (n * n - 1.0) / std::sqrt(n * n + 1.0) / (2.0 * kPi);
}

TEST(RingShell, FreeRingOvallingFrequenciesMatchTheThinRing) {
  const Ring r = pilot_ring(360, ShellSupport::free);
  const RingShell ring(r.options, r.interface);
  const std::vector<double> f = ring.frequencies();
  const double R = ring.midline_radius();
  // The lowest elastic modes come in cos/sin pairs: n = 2, 3, 4.
  for (int n = 2; n <= 4; ++n) {
    const double expected = thin_ring_frequency(r.options, R, n);
    const std::size_t at = std::size_t(2 * (n - 2));
    std::printf("  free ring n = %d: %.3f Hz (thin ring %.3f Hz)\n", n, f[at], expected);
    EXPECT_NEAR(f[at], expected, 3e-3 * expected) << "n = " << n;
    EXPECT_NEAR(f[at + 1], f[at], 1e-9 * expected) << "n = " << n << ": the two families";
  }
}

TEST(RingShell, ReleasedOvallingSwingsAtTheN2Frequency) {
  // Static n = 2 ovalling, released: the radial motion at theta = 0 has the n = 2 period.
  const Ring r = pilot_ring(360, ShellSupport::free);
  RingShell ring(r.options, r.interface);
  std::vector<double> f(2 * 360, 0.0);
  for (int i = 0; i < 360; ++i) {
    const double a = r.interface.angle[std::size_t(i)];
    f[2 * std::size_t(i)] = 10.0 * std::cos(2 * a) * std::cos(a);
    f[2 * std::size_t(i) + 1] = 10.0 * std::cos(2 * a) * std::sin(a);
  }
  ring.set_loads(f, {0, 0, 0}, 0.0);
  ring.solve_static();
  const double u0 = ring.point(0.0, 0.0).u_r;
  ASSERT_GT(u0, 0.0);
  const double e0 = ring.energies().strain;
  ring.set_loads(std::vector<double>(2 * 360, 0.0), {0, 0, 0}, 0.0);
  const double expected = thin_ring_frequency(r.options, ring.midline_radius(), 2);
  const double dt = 1.0 / expected / 400.0;
  std::vector<double> crossings;
  double previous = u0;
  for (int s = 1; s <= 2000 && crossings.size() < 5; ++s) {
    ring.step(dt);
    const double u = ring.point(0.0, 0.0).u_r;
    if ((u > 0) != (previous > 0))
      crossings.push_back(dt * (s - 1 + previous / (previous - u)));
    previous = u;
  }
  ASSERT_EQ(crossings.size(), 5u);
  const double period = (crossings[4] - crossings[0]) / 2.0;
  EXPECT_NEAR(1.0 / period, expected, 3e-3 * expected);
  // Undamped and unloaded: the energy stays (to the central difference's accuracy).
  const RingEnergies e = ring.energies();
  EXPECT_NEAR(e.kinetic + e.strain, e0, 0.01 * e0);
}

TEST(RingShell, DiametralPointLoadsDeflectAsTheThinRing) {
  // Two inward radial forces P at theta = 0 and pi: the loaded diameter shortens by
  // (pi/4 - 2/pi) P R^3 / (E'I) and the other lengthens by (2/pi - 1/2) P R^3 / (E'I).
  const Ring r = pilot_ring(360, ShellSupport::free);
  RingShell ring(r.options, r.interface);
  const double P = 1000.0;
  std::vector<double> f(2 * 360, 0.0);
  f[0] = -P;       // theta = 0: inward is -x
  f[2 * 180] = P;  // theta = pi: inward is +x
  ring.set_loads(f, {0, 0, 0}, 0.0);
  ring.solve_static();
  const double R = ring.midline_radius(), t = r.options.thickness;
  const double EI = plane_modulus(r.options) * r.interface.slice_length * t * t * t / 12.0;
  const double along = -(ring.point(0.0, 0.0).u_r + ring.point(kPi, 0.0).u_r);
  const double across = ring.point(0.5 * kPi, 0.0).u_r + ring.point(1.5 * kPi, 0.0).u_r;
  const double unit = P * R * R * R / EI;
  std::printf(
      "  diametral loads: loaded diameter %.5g (thin ring %.5g), other %.5g (%.5g) P R^3/EI\n",
      along / unit, kPi / 4 - 2 / kPi, across / unit, 2 / kPi - 0.5);
  EXPECT_NEAR(along, (kPi / 4 - 2 / kPi) * unit, 0.01 * (kPi / 4 - 2 / kPi) * unit);
  EXPECT_NEAR(across, (2 / kPi - 0.5) * unit, 0.01 * (2 / kPi - 0.5) * unit);
}

TEST(RingShell, TheHeadsHoldALongShellAsASimplySupportedBeam) {
  // Between heads far apart, harmonic 1 is the tube bending as a beam under a uniform load:
  // p cos(theta) per unit area is q = p pi R per unit length, and mid-span w = 5 q L^4 / (384 E I_b)
  // with I_b = pi R^3 t, so the foundation is p / w = 76.8 E R^2 t / L^4.
  Ring r = pilot_ring(360, ShellSupport::heads);
  r.options.length_between_heads = 25.0;
  const RingShell ring(r.options, r.interface);
  const double R = ring.midline_radius(), t = r.options.thickness, L = 25.0;
  const double beam = 384.0 / 5.0 * r.options.youngs_modulus * R * R * t / std::pow(L, 4);
  std::printf("  heads 25 m apart, n = 1: %.4g N/m^3 (beam %.4g)\n", ring.foundation_stiffness(1),
              beam);
  EXPECT_NEAR(ring.foundation_stiffness(1), beam, 0.02 * beam);
  // Ovalling is held far less than translation, and a longer shell holds less.
  EXPECT_LT(ring.foundation_stiffness(2), ring.foundation_stiffness(1));
  Ring pilot = pilot_ring(360, ShellSupport::heads);
  const RingShell short_shell(pilot.options, pilot.interface);
  EXPECT_GT(short_shell.foundation_stiffness(2), 100.0 * ring.foundation_stiffness(2));
  // The pilot mill's heads (1.22 m apart) make n = 2 ovalling stiffer than the free ring's own.
  const double free_n2 = std::pow(2.0 * kPi * thin_ring_frequency(pilot.options, R, 2), 2) *
                         pilot.options.density * t;  // ring stiffness per unit area, N/m^3
  EXPECT_GT(short_shell.foundation_stiffness(2), 10.0 * free_n2);
}

/// The first time |u_t| at theta exceeds `fraction` of its largest value over the record.
double arrival(const std::vector<std::vector<double>>& record,
               std::size_t at,
               double dt,
               double fraction) {
  double peak = 0.0;
  for (const auto& row : record)
    peak = std::max(peak, std::abs(row[at]));
  for (std::size_t s = 0; s < record.size(); ++s)
    if (std::abs(record[s][at]) > fraction * peak)
      return dt * double(s + 1);
  return -1.0;
}

TEST(RingShell, AnImpactReachesTheNextLiftersAtTheSteelsWaveSpeed) {
  // A 4 us tangential push on the base of a lifter (its footprint, +-4 deg) travels round the ring
  // as the steel's membrane wave, c = sqrt(E' / rho): between the bases of the next two lifters
  // (30 and 60 deg away) it takes R (pi / 6) / c.
  const int nodes = 720;
  const Ring r = pilot_ring(nodes, ShellSupport::free);
  RingShell ring(r.options, r.interface);
  std::vector<double> push(2 * nodes, 0.0);
  for (int i = 0; i < nodes; ++i) {
    const double a = r.interface.angle[std::size_t(i)], d = a > kPi ? a - 2 * kPi : a;
    if (std::abs(d) < 4.0 * kPi / 180) {
      const double w = std::pow(std::cos(d / (4.0 * kPi / 180) * kPi / 2), 2);
      push[2 * std::size_t(i)] = -1000.0 * w * std::sin(a);
      push[2 * std::size_t(i) + 1] = 1000.0 * w * std::cos(a);
    }
  }
  const double dt = 2e-7;
  const double angles[2] = {kPi / 6, kPi / 3};
  std::vector<std::vector<double>> record;
  for (int s = 0; s < 1000; ++s) {
    ring.set_loads(s * dt < 4e-6 ? push : std::vector<double>(2 * nodes, 0.0), {0, 0, 0}, 0.0);
    ring.step(dt);
    record.push_back({ring.point(angles[0], 0.0).u_t, ring.point(angles[1], 0.0).u_t});
  }
  const double c = std::sqrt(plane_modulus(r.options) / r.options.density);
  const double expected = ring.midline_radius() * kPi / 6 / c;
  const double measured = arrival(record, 1, dt, 0.05) - arrival(record, 0, dt, 0.05);
  std::printf("  30 deg further round the ring in %.2f us (R pi/6 / c = %.2f us, c = %.0f m/s)\n",
              1e6 * measured, 1e6 * expected, c);
  EXPECT_NEAR(measured, expected, 0.1 * expected) << "c = " << c << " m/s";
}

// ---- The ring behind the rubber ----------------------------------------------------------------

StructureOptions shell_options(ShellSupport support) {
  StructureOptions o;
  o.shell.model = ShellModel::ring;
  o.shell.support = support;
  return o;
}

/// The liner's momentum (x, y) over the nodes the shell does not move, at v^{n+1/2}.
std::array<double, 2> rubber_momentum(const ExplicitLiner& liner) {
  const ExplicitLinerSetup& s = liner.setup();
  const std::vector<double> v = liner.velocities();
  std::array<double, 2> P{0.0, 0.0};
  for (std::size_t k = 0; k < s.node_count; ++k)
    if (s.driven_index[k] < 0)
      for (int d = 0; d < 2; ++d)
        P[std::size_t(d)] += s.mass[k] * v[3 * k + std::size_t(d)];
  return P;
}

TEST(RingShell, MomentumCrossesTheBoltedInterfaceExactly) {
  // A free ring behind the rubber, constant forces on the contact surface, no gravity: the rubber's
  // forces on the bolted face are the ring's loads, so the two together gain exactly the impulse
  // given. The rubber's velocity is at n - 1/2 (its first step a half step), the ring's at n.
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  ExplicitLiner liner(mesh, pilot_materials(), shell_options(ShellSupport::free));
  ASSERT_NE(liner.shell(), nullptr);
  ASSERT_FALSE(liner.setup().driven_node.empty());
  liner.set_frame(FrameState{0.0, 0.0, 0.0, {0, 0, 0}});
  const std::vector<double> forces = test_surface_forces(liner.contact_surface());
  liner.set_surface_forces(forces);
  double F[2] = {0, 0};
  for (std::size_t i = 0; i < forces.size() / 3; ++i)
    for (int d = 0; d < 2; ++d)
      F[d] += forces[3 * i + std::size_t(d)];
  const double dt = 0.9 * liner.critical_time_step();
  liner.set_time_step(dt);
  const int steps = 80;
  for (int s = 0; s < steps; ++s)
    liner.step();
  const std::array<double, 2> rubber = rubber_momentum(liner), ring = liner.shell()->momentum();
  for (int d = 0; d < 2; ++d) {
    const double expected = (steps - 0.5) * dt * F[d];
    EXPECT_NEAR(rubber[std::size_t(d)] + ring[std::size_t(d)], expected,
                1e-9 * std::hypot(F[0], F[1]) * steps * dt)
        << "component " << d;
  }
  // The ring did take a share: the bolted face moved.
  EXPECT_GT(std::abs(ring[0]) + std::abs(ring[1]), 1e-3 * std::hypot(F[0], F[1]) * steps * dt);
}

TEST(RingShell, TheEnergyLedgerClosesWithTheShell) {
  // Heads, gravity turning with the frame, Rayleigh and modal damping: the change of kinetic and
  // strain energy (rubber and ring) equals the work done less what the damping took, to the
  // central difference's own accuracy.
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  StructureOptions o = shell_options(ShellSupport::heads);
  o.rayleigh_alpha = 20.0;
  o.shell.damping_ratio = 0.02;
  ExplicitLiner liner(mesh, pilot_materials(), o);
  liner.set_frame(FrameState{0.3, 3.0, 0.0, {0, -9.81, 0}});
  liner.set_surface_forces(test_surface_forces(liner.contact_surface()));
  liner.set_time_step(0.9 * liner.critical_time_step());
  liner.step();
  liner.reset_work_counters();
  const EnergyReport start = liner.energies();
  for (int s = 0; s < 400; ++s)
    liner.step();
  const EnergyReport e = liner.energies();
  const double stored = (e.kinetic + e.strain) - (start.kinetic + start.strain);
  const double supplied = e.external_work + e.body_force_work - e.damping_dissipation;
  EXPECT_GT(e.damping_dissipation, 0.0);
  EXPECT_NEAR(stored, supplied, 0.01 * std::abs(e.external_work));
}

}  // namespace
}  // namespace tumbler::structure
