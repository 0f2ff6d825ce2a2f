// The exchange's per-vertex work (surface_link.h): the surface laid on the walls, the loads laid
// on the surface, the sensors' sum; and with a CUDA charge and liner, exchanges in device memory
// against the same exchanges through the host (label gpu).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "coupled_system.h"
#include "small_mill_case.h"
#include "tumbler/charge/charge_solver.h"
#include "tumbler/coupling/exchange/surface_link.h"
#include "tumbler/structure/explicit/explicit_liner.h"

namespace tumbler::coupling {
namespace {

using charge::Vec3;
using exchange::SurfaceLink;
using namespace test;

void expect_vec(const Vec3& a, double x, double y, double z) {
  EXPECT_EQ(double(a.x), x);
  EXPECT_EQ(double(a.y), y);
  EXPECT_EQ(double(a.z), z);
}

TEST(SurfaceLink, LaysTheSurfaceOnTheWallsAndItsLoadsOnTheSurface) {
  // Three mesh nodes; surface vertex 0 is node 2, vertex 1 is node 0.
  const std::vector<double> X = {0, 0, 0, 1, 2, 3, 4, 5, 6};
  const std::vector<double> u = {0.5, -0.25, 0, 9, 9, 9, 0.125, 0, -1};
  const std::vector<double> v = {2, 0, -2, 9, 9, 9, 0.5, 1, 1.5};
  const std::vector<std::int32_t> node = {2, 0};
  std::vector<double> force(6, -1.0);
  const SurfaceLink::Surface s{X.data(), u.data(), v.data(), node.data(), force.data(), 2};
  auto link = exchange::make_surface_link(execution::Backend::cpu, 2);

  // A third wall vertex (an end wall's) is left alone.
  std::vector<Vec3> x(3, Vec3{7, 7, 7}), w(3, Vec3{7, 7, 7});
  link->surface_to_walls(s, x.data(), w.data());
  expect_vec(x[0], 4.125, 5, 5);
  expect_vec(w[0], 0.5, 1, 1.5);
  expect_vec(x[1], 0.5, -0.25, 0);
  expect_vec(w[1], 2, 0, -2);
  expect_vec(x[2], 7, 7, 7);
  expect_vec(w[2], 7, 7, 7);

  // First exchange: the charge's impulse and the pulp's share; the charge's array is emptied.
  std::vector<Vec3> j = {Vec3{1, 2, 3}, Vec3{-4, 0, 8}};
  link->set_pulp_share({Vec3{0.5, 0, 0}, Vec3{0, 0, -1}});
  link->impulses_to_surface(j.data(), true, 0.25, s);
  EXPECT_EQ(force, (std::vector<double>{6, 8, 12, -16, 0, 28}));
  expect_vec(j[0], 0, 0, 0);
  expect_vec(j[1], 0, 0, 0);
  const std::vector<Vec3> last = link->last_charge_impulse();
  expect_vec(last[0], 1, 2, 3);
  expect_vec(last[1], -4, 0, 8);

  // Second exchange, through the host and without the pulp: the same law.
  link->host_impulses_to_surface({Vec3{0, 1, 0}, Vec3{2, 0, 0}}, false, 0.5, s);
  EXPECT_EQ(force, (std::vector<double>{0, 2, 0, 4, 0, 0}));
  expect_vec(link->last_charge_impulse()[1], 2, 0, 0);

  // The sensors' sum holds both exchanges, pulp included, and a take empties it.
  EXPECT_EQ(link->take_sensor_impulse(), (std::vector<double>{1.5, 3, 3, -2, 0, 7}));
  EXPECT_EQ(link->take_sensor_impulse(), std::vector<double>(6, 0.0));

  // No charge impulse recorded (a null array): the pulp's share alone.
  link->impulses_to_surface(nullptr, true, 1.0, s);
  EXPECT_EQ(force, (std::vector<double>{0.5, 0, 0, 0, 0, -1}));

  // Arrays that do not fit are refused.
  SurfaceLink::Surface three = s;
  three.count = 3;
  EXPECT_THROW(link->surface_to_walls(three, x.data(), w.data()), std::invalid_argument);
  EXPECT_THROW(link->set_pulp_share({Vec3{0, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(link->host_impulses_to_surface({Vec3{0, 0, 0}}, false, 1.0, s),
               std::invalid_argument);
}

/// The momentum of each exchange and the liner's displacements at the end, for a ball of the
/// small mill dropped on lifter 0 (shell at rest), the charge on `charge_backend` and the liner on
/// `liner_backend`.
struct DropRecord {
  std::vector<std::array<double, 3>> given, received;
  std::vector<double> sensor_impulse, displacement;
};

DropRecord drop(const cases::Case& base,
                charge::Backend charge_backend,
                const std::string& liner_backend,
                int exchanges) {
  cases::Case c = base;
  c.structure.backend = liner_backend;
  CoupledSystem sys = coupled_system(c);
  const double r = 0.008, R_top = 0.3 - 0.04;
  charge::ChargeSetup& s = sys.model.setup;
  s.position = {Vec3{0, charge::real(-(R_top - r - 0.002)), charge::real(0.03)}};
  s.velocity = {Vec3{0, charge::real(-1.0), 0}};
  s.spin = {Vec3{0, 0, 0}};
  s.radius = {charge::real(r)};
  s.density = {7800};
  s.material = {0};
  s.gravity = Vec3{0, 0, 0};
  auto solver = charge::make_charge_solver(s, charge_backend);
  DropRecord d;
  for (int e = 0; e < exchanges; ++e) {
    sys.coupler->exchange(*solver, 0.0, 0.0);
    const exchange::ExchangeImpulse imp = sys.coupler->last_exchange();
    d.given.push_back(imp.given_by_charge);
    d.received.push_back(imp.received_by_liner);
  }
  double covered = 0;
  d.sensor_impulse = sys.coupler->take_sensor_impulse(&covered);
  d.displacement = sys.coupler->liner().displacements();
  return d;
}

double largest_of(const std::vector<std::array<double, 3>>& a) {
  double m = 0;
  for (const auto& v : a)
    m = std::max(m, std::hypot(v[0], v[1], v[2]));
  return m;
}

void expect_close(const DropRecord& a, const DropRecord& b, double relative, const char* what) {
  const double peak = largest_of(a.given);
  ASSERT_GT(peak, 0.0) << what << ": the ball never touched the lifter";
  ASSERT_EQ(a.given.size(), b.given.size());
  for (std::size_t e = 0; e < a.given.size(); ++e)
    for (int k = 0; k < 3; ++k) {
      ASSERT_NEAR(a.given[e][k], b.given[e][k], relative * peak) << what << ", exchange " << e;
      ASSERT_NEAR(a.received[e][k], b.received[e][k], relative * peak)
          << what << ", exchange " << e;
      // Each run's liner takes what its charge gave.
      ASSERT_NEAR(a.received[e][k], a.given[e][k], 1e-12 * peak) << what << ", exchange " << e;
    }
  double u_max = 0;
  for (double x : a.displacement)
    u_max = std::max(u_max, std::abs(x));
  ASSERT_GT(u_max, 0.0);
  for (std::size_t i = 0; i < a.displacement.size(); ++i)
    ASSERT_NEAR(a.displacement[i], b.displacement[i], relative * u_max) << what << ", dof " << i;
  for (std::size_t i = 0; i < a.sensor_impulse.size(); ++i)
    ASSERT_NEAR(a.sensor_impulse[i], b.sensor_impulse[i], relative * peak) << what << ", " << i;
}

TEST(SurfaceLinkGpu, ExchangesInDeviceMemoryAreThoseThroughTheHost) {
  if (!charge::cuda_device_available() || !structure::explicit_liner_cuda_available())
    GTEST_SKIP() << "no CUDA device: the test runs on a CUDA host";
  const TestWorkDir dir;
  const cases::Case c = read_text(dir, "ball_drop", small_mill(dir.file("out")));
  const int exchanges = 3000;  // the ball's fall, its contact and its rebound
  // Both on the device: the exchange stays there. A CPU liner: the walls and loads cross the host.
  const DropRecord on_device = drop(c, charge::Backend::cuda, "cuda", exchanges);
  const DropRecord through_host = drop(c, charge::Backend::cuda, "cpu", exchanges);
  const DropRecord on_host = drop(c, charge::Backend::cpu, "cpu", exchanges);
  // The liner's backends agree to round-off (ExplicitLinerGpu), the charge's to their parity.
  expect_close(on_device, through_host, 1e-9, "device against host exchange");
  expect_close(on_device, on_host, 1e-6, "CUDA against CPU");
}

}  // namespace
}  // namespace tumbler::coupling
