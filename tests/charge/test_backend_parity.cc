// The CPU and CUDA backends run the same functions (particle_step.h); this checks they
// give the same trajectories. A heap of 2000 mixed-size balls falls into a turning
// drum of triangles with friction and rolling resistance; after 3000 steps (many
// collisions each) positions agree within 1e-6 of the smallest radius, and the mill
// torque and collision counts within 1e-6 relative. Differences come only from the
// order of floating-point sums and nvcc's fused multiply-adds, amplified by the
// chaos of a granular flow, hence the short run. Skips where no GPU exists. The same drum checks
// that the CPU backend's run does not depend on its thread count.

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "charge_test_support.h"
#include "tumbler/execution/cpu_execution.h"

namespace tumbler::charge::test {
namespace {

TEST(BackendParityGpu, CpuAndCudaTrajectoriesAgree) {
  if (!cuda_device_available())
    GTEST_SKIP() << "no CUDA device: the parity test runs on a CUDA host";
  const ChargeSetup s = drum_case();
  auto cpu = make_charge_solver(s, Backend::cpu);
  auto gpu = make_charge_solver(s, Backend::cuda);
  for (auto* solver : {cpu.get(), gpu.get()})
    solver->set_shell_omega(3.0);
  cpu->advance(3000);
  gpu->advance(3000);
  const ParticleSnapshot a = cpu->snapshot(), b = gpu->snapshot();
  double worst = 0;
  for (std::size_t i = 0; i < a.position.size(); ++i)
    worst = std::max(worst, double(norm(a.position[i] - b.position[i])));
  EXPECT_LT(worst, 1e-6 * 0.0025);
  const double ta = cpu->take_mean_wall_torque(), tb = gpu->take_mean_wall_torque();
  EXPECT_NEAR(ta, tb, 1e-6 * std::abs(ta));
  const CollisionSpectrum sa = cpu->spectrum(), sb = gpu->spectrum();
  unsigned long long ca = 0, cb = 0;
  for (auto c : sa.count)
    ca += c;
  for (auto c : sb.count)
    cb += c;
  EXPECT_GT(ca, 1000u);
  EXPECT_NEAR(double(ca), double(cb), 1e-6 * double(ca) + 2);
  EXPECT_EQ(cpu->statistics().list_builds, gpu->statistics().list_builds);
  // The state a benchmark rate belongs to: the same contacts on both (a pair or two may open or
  // close a step apart where the trajectories differ by round-off).
  const ContactCounts na = cpu->contact_counts(), nb = gpu->contact_counts();
  EXPECT_GT(na.particle_pairs + na.wall_contacts, 0);
  EXPECT_NEAR(double(na.particle_pairs), double(nb.particle_pairs), 2);
  EXPECT_NEAR(double(na.wall_contacts), double(nb.wall_contacts), 2);
}

// The load a charge puts on a deforming liner: each wall vertex's impulse, summed from its
// contacts' corners in wall-list entry order on both backends. After a short run (the drum above)
// the vertices' impulses agree within 1e-6 of the largest, and their total within 1e-6 of itself
// (the parity test's tolerance for the torque).
TEST(VertexImpulseGpu, CpuAndCudaLoadTheWallAlike) {
  if (!cuda_device_available())
    GTEST_SKIP() << "no CUDA device: the parity test runs on a CUDA host";
  ChargeSetup s = drum_case();
  s.record_vertex_impulse = true;
  auto cpu = make_charge_solver(s, Backend::cpu);
  auto gpu = make_charge_solver(s, Backend::cuda);
  std::vector<Vec3> a(s.wall_vertex.size(), Vec3{0, 0, 0}), b = a;
  for (auto* solver : {cpu.get(), gpu.get()})
    solver->set_shell_omega(3.0);
  for (int block = 0; block < 30; ++block) {  // taken every 100 steps, as a coupler would
    cpu->advance(100);
    gpu->advance(100);
    const std::vector<Vec3> ja = cpu->take_vertex_impulse(), jb = gpu->take_vertex_impulse();
    for (std::size_t v = 0; v < a.size(); ++v) {
      a[v] += ja[v];
      b[v] += jb[v];
    }
  }
  double largest = 0;
  Vec3 ta{0, 0, 0}, tb{0, 0, 0};
  for (std::size_t v = 0; v < a.size(); ++v) {
    largest = std::max(largest, double(norm(a[v])));
    ta += a[v];
    tb += b[v];
  }
  ASSERT_GT(largest, 0.0);
  for (std::size_t v = 0; v < a.size(); ++v)
    EXPECT_LT(double(norm(a[v] - b[v])), 1e-6 * largest) << v;
  EXPECT_LT(double(norm(ta - tb)), 1e-6 * double(norm(ta)));
}

// The CPU backend's particles each sum their own contacts, its reductions (the wall torque) add
// in fixed blocks, and the wall vertices sum their corners' impulses in entry order: a run, and
// the load it puts on a liner, must be the same bit for bit on one thread and on two.
TEST(CpuThreadCount, OneAndTwoThreadsGiveTheSameRunBitForBit) {
  ChargeSetup s = drum_case();
  s.record_vertex_impulse = true;  // the liner's load: each vertex sums its corners in entry order
  ParticleSnapshot snap[2];
  double torque[2];
  std::uint64_t builds[2];
  std::vector<Vec3> impulse[2];
  const int threads_before = omp_get_max_threads();
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(k + 1);
    auto cpu = make_charge_solver(s, Backend::cpu);
    cpu->set_shell_omega(3.0);
    cpu->advance(3000);
    snap[k] = cpu->snapshot();
    torque[k] = cpu->take_mean_wall_torque();
    builds[k] = cpu->statistics().list_builds;
    impulse[k] = cpu->take_vertex_impulse();
  }
  omp_set_num_threads(threads_before);
  ASSERT_NE(torque[0], 0.0);  // the heap has reached the drum
  EXPECT_EQ(torque[0], torque[1]);
  EXPECT_EQ(builds[0], builds[1]);
  ASSERT_EQ(impulse[0].size(), impulse[1].size());
  double largest = 0;
  for (std::size_t v = 0; v < impulse[0].size(); ++v) {
    largest = std::max(largest, double(norm(impulse[0][v])));
    EXPECT_EQ(impulse[0][v].x, impulse[1][v].x) << v;
    EXPECT_EQ(impulse[0][v].y, impulse[1][v].y) << v;
    EXPECT_EQ(impulse[0][v].z, impulse[1][v].z) << v;
  }
  EXPECT_GT(largest, 0.0);
  ASSERT_EQ(snap[0].position.size(), snap[1].position.size());
  for (std::size_t i = 0; i < snap[0].position.size(); ++i) {
    ASSERT_EQ(snap[0].position[i].x, snap[1].position[i].x) << i;
    ASSERT_EQ(snap[0].position[i].y, snap[1].position[i].y) << i;
    ASSERT_EQ(snap[0].position[i].z, snap[1].position[i].z) << i;
  }
}

// The reduction itself: one value of 1e16 and a thousand ones, where the order of additions
// decides what survives (1e16 + 1 rounds back to 1e16). Per-thread partial sums would keep the
// second thread's ones; the fixed blocks give one answer for any thread count.
TEST(CpuThreadCount, SumsDoNotDependOnTheThreadCount) {
  const int n = 5000;
  auto value = [](int i) { return i == 0 ? 1e16 : 1.0; };
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);
  const double one = execution::CpuExecution::sum_of(n, value);
  omp_set_num_threads(2);
  const double two = execution::CpuExecution::sum_of(n, value);
  omp_set_num_threads(threads_before);
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace tumbler::charge::test
