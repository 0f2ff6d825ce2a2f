// The explicit liner's backends: a run the same bit for bit on any thread count, an inverted cell
// named with the state kept, bad input, and the CUDA backend against the CPU one where a device is
// present (the deal.II comparisons are in test_explicit_liner.cc). Needs no deal.II.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <string>
#include <vector>

#include "explicit_liner_test_fields.h"

namespace tumbler::structure {
namespace {

using testing::block_mesh;
using testing::coarse_liner;
using testing::expect_close;
using testing::pilot_materials;
using testing::test_displacement;
using testing::test_surface_forces;
using testing::test_velocity;

TEST(ExplicitLiner, ARunIsTheSameBitForBitOnAnyThreadCount) {
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  StructureOptions o;
  o.rayleigh_alpha = 30;
  std::vector<std::vector<double>> u;
  std::vector<double> work;
  const int threads = omp_get_max_threads();
  for (int t : {1, std::max(2, threads)}) {
    omp_set_num_threads(t);
    ExplicitLiner liner(mesh, pilot_materials(), o);
    liner.set_frame(FrameState{0.2, 2.0, 0.0, {0, -9.81, 0}});
    liner.set_velocity(test_velocity);
    liner.set_surface_forces(test_surface_forces(liner.contact_surface()));
    liner.set_time_step(0.9 * liner.critical_time_step());
    for (int s = 0; s < 60; ++s)
      liner.step();
    u.push_back(liner.displacements());
    work.push_back(liner.energies().external_work);
  }
  omp_set_num_threads(threads);
  EXPECT_EQ(u[0], u[1]);
  EXPECT_EQ(work[0], work[1]);
}

TEST(ExplicitLiner, AnInvertedCellIsNamedAndTheStateKept) {
  const meshes::HexMesh mesh = block_mesh(0.1, 0.06, 0.05, 5, 4, 3, 0.0);
  StructureOptions o;
  ExplicitLiner liner(mesh, pilot_materials(), o);
  // Fold the block's far half through itself along x.
  liner.set_displacement([](const Vector3& X) {
    return Vector3{X[0] > 0.05 ? -2.5 * (X[0] - 0.05) : 0.0, 0, 0};
  });
  liner.set_time_step(0.5 * liner.critical_time_step());
  const std::vector<double> before = liner.displacements();
  try {
    liner.step();
    FAIL() << "no InvertedElementError";
  } catch (const InvertedElementError& e) {
    EXPECT_NE(std::string(e.what()).find("inverts the rubber"), std::string::npos) << e.what();
    EXPECT_GT(e.where()[0], 0.04);  // a cell of the folded half (or the one it starts in)
  }
  EXPECT_EQ(liner.displacements(), before);
  EXPECT_EQ(liner.step_count(), 0u);
  // The energies of that state: the same error, naming a cell of the folded half.
  try {
    liner.energies();
    FAIL() << "no InvertedElementError from energies()";
  } catch (const InvertedElementError& e) {
    EXPECT_GT(e.where()[0], 0.04) << e.what();
  }
}

/// A block whose far half is driven together along x fast enough to invert a cell within some
/// tens of steps; its time step and the steps until the step() that throws.
struct Crush {
  std::uint64_t steps = 0;
  double time = 0;
  Vector3 where{0, 0, 0};
  std::vector<double> u;
};
Crush crush_until_inverted(ExplicitLiner& liner, double dt) {
  liner.set_time_step(dt);
  const double rate = 1.0 / (12 * dt);  // du/dX would reach -1 in 12 steps without the rubber
  liner.set_velocity([rate](const Vector3& X) {
    return Vector3{X[0] > 0.05 ? -rate * (X[0] - 0.05) : 0.0, 0, 0};
  });
  Crush c;
  for (int s = 0; s < 400; ++s) {
    try {
      liner.step();
    } catch (const InvertedElementError& e) {
      c.where = e.where();
      c.steps = liner.step_count();
      c.time = liner.time();
      c.u = liner.displacements();
      return c;
    }
  }
  ADD_FAILURE() << "no InvertedElementError in 400 steps";
  return c;
}

TEST(ExplicitLiner, AVerdictReadEveryFewStepsStopsAtTheStepThatInverted) {
  // The host's verdict read at once, and every 16 steps as a device reads it: the same step, time,
  // cell and state, the steps after the inversion having changed nothing.
  const meshes::HexMesh mesh = block_mesh(0.1, 0.06, 0.05, 5, 4, 3, 0.0);
  ExplicitLiner at_once(mesh, pilot_materials(), StructureOptions{});
  ExplicitLiner deferred(mesh, pilot_materials(), StructureOptions{});
  deferred.set_inversion_check_steps(16);
  const double dt = 0.5 * at_once.critical_time_step();
  const Crush a = crush_until_inverted(at_once, dt), b = crush_until_inverted(deferred, dt);
  ASSERT_GT(a.steps, 16u);      // the inversion comes after the first read
  EXPECT_NE(a.steps % 16, 0u);  // and between two reads
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.time, a.time);
  EXPECT_EQ(b.where[0], a.where[0]);
  EXPECT_EQ(b.where[1], a.where[1]);
  EXPECT_EQ(b.u, a.u);
  EXPECT_THROW(deferred.set_inversion_check_steps(0), std::invalid_argument);
}

TEST(ExplicitLiner, BadInputIsNamed) {
  meshes::HexMesh empty;
  EXPECT_THROW(ExplicitLiner(empty, pilot_materials(), StructureOptions{}), std::invalid_argument);
  StructureOptions o;
  o.time_step_safety = 1.5;
  try {
    ExplicitLiner(coarse_liner(), pilot_materials(), o);
    FAIL() << "no error for Structure/Time step safety";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Structure/Time step safety"), std::string::npos);
  }
  if (!explicit_liner_cuda_available()) {
    EXPECT_THROW(ExplicitLiner(coarse_liner(), pilot_materials(), StructureOptions{},
                               execution::Backend::cuda),
                 std::invalid_argument);
  }
}

// ---- The CUDA backend against the CPU (skips without a device) ---------------------------------

TEST(ExplicitLinerGpu, ForcesAndHundredStepsAreTheCpus) {
  if (!explicit_liner_cuda_available())
    GTEST_SKIP() << "no CUDA device";
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.06, 3);
  for (const AxialConstraint axial : {AxialConstraint::plane_strain, AxialConstraint::periodic}) {
    StructureOptions o;
    o.axial = axial;
    o.rayleigh_alpha = 30;
    o.rayleigh_beta = axial == AxialConstraint::plane_strain ? 1e-6 : 0.0;
    ExplicitLiner cpu(mesh, pilot_materials(), o, execution::Backend::cpu);
    ExplicitLiner gpu(mesh, pilot_materials(), o, execution::Backend::cuda);
    for (ExplicitLiner* l : {&cpu, &gpu}) {
      l->set_frame(FrameState{0.7, 2.1, 0.3, {0, -9.81, 0}});
      l->set_displacement(test_displacement);
      l->set_velocity(test_velocity);
      l->set_surface_forces(test_surface_forces(l->contact_surface()));
    }
    expect_close(cpu.internal_force(), gpu.internal_force(), 1e-12, 1.0, "gpu_internal_force");
    // The cells' stresses, evaluated on the device for the sensors' stress summary.
    const std::vector<ExplicitLiner::CellStressValues> sc = cpu.cell_stresses(),
                                                       sg = gpu.cell_stresses();
    ASSERT_EQ(sc.size(), sg.size());
    using Field = double ExplicitLiner::CellStressValues::*;
    for (const Field f :
         {&ExplicitLiner::CellStressValues::von_mises, &ExplicitLiner::CellStressValues::pressure,
          &ExplicitLiner::CellStressValues::energy,
          &ExplicitLiner::CellStressValues::smallest_volume_ratio}) {
      std::vector<double> a, b;
      for (std::size_t c = 0; c < sc.size(); ++c) {
        a.push_back(sc[c].*f);
        b.push_back(sg[c].*f);
      }
      expect_close(a, b, 1e-12, 0.0, "gpu_cell_stresses");
    }
    const double dt = 0.8 * cpu.critical_time_step();
    cpu.set_time_step(dt);
    gpu.set_time_step(dt);
    for (int s = 0; s < 100; ++s) {
      cpu.step();
      gpu.step();
    }
    expect_close(cpu.displacements(), gpu.displacements(), 1e-12, 1e-5, "gpu_displacement");
    const EnergyReport a = cpu.energies(), b = gpu.energies();
    EXPECT_NEAR(a.kinetic + a.strain, b.kinetic + b.strain, 1e-10 * (a.kinetic + a.strain));
    EXPECT_NEAR(a.external_work, b.external_work, 1e-10 * std::abs(a.external_work) + 1e-15);
  }
}

TEST(ExplicitLinerGpu, AnInversionStopsTheDeviceAtTheCpusStepWithItsState) {
  // The device reading its verdict every 64 steps (its default) against reading it every step, and
  // against the CPU: the same step, time and cell. Against the device read every step the state is
  // the same bit for bit; against the CPU it is close only: at the brink of inverting the rubber's
  // stiffness grows without bound, and the backends' round-off with it (1.2e-4 of the largest
  // displacement on an H200, against 1e-12 in ForcesAndHundredStepsAreTheCpus).
  if (!explicit_liner_cuda_available())
    GTEST_SKIP() << "no CUDA device";
  const meshes::HexMesh mesh = block_mesh(0.1, 0.06, 0.05, 5, 4, 3, 0.0);
  ExplicitLiner cpu(mesh, pilot_materials(), StructureOptions{}, execution::Backend::cpu);
  ExplicitLiner gpu(mesh, pilot_materials(), StructureOptions{}, execution::Backend::cuda);
  ExplicitLiner gpu_at_once(mesh, pilot_materials(), StructureOptions{}, execution::Backend::cuda);
  gpu_at_once.set_inversion_check_steps(1);
  const double dt = 0.5 * cpu.critical_time_step();
  const Crush a = crush_until_inverted(cpu, dt), b = crush_until_inverted(gpu, dt),
              c = crush_until_inverted(gpu_at_once, dt);
  ASSERT_GT(a.steps, 0u);
  EXPECT_EQ(b.steps, c.steps);
  EXPECT_EQ(b.time, c.time);
  EXPECT_EQ(b.u, c.u);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.time, a.time);
  EXPECT_EQ(b.where[0], a.where[0]);
  expect_close(a.u, b.u, 1e-3, 1e-5, "gpu_displacement_at_inversion");
}

}  // namespace
}  // namespace tumbler::structure
