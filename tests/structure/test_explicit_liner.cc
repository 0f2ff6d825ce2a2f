// The explicit liner (no deal.II, over the execution policies) against the deal.II model's
// explicit step: the setup (mass, critical step, mass scaling, contact surface), the internal
// forces on a distorted block, and 100 steps with Rayleigh damping, the turning frame and surface
// loads, on the liner mesh (plane strain and periodic) and a distorted block.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "explicit_liner_test_fields.h"
#include "tumbler/structure/liner_model.h"

namespace tumbler::structure {
namespace {

using testing::block_mesh;
using testing::coarse_liner;
using testing::expect_close;
using testing::pilot_materials;
using testing::test_displacement;
using testing::test_surface_forces;
using testing::test_velocity;

/// The deal.II model's field per mesh vertex (3 each), from vertex_displacement.
std::vector<double> model_displacements(const LinerModel& model, std::size_t vertices) {
  std::vector<double> u(3 * vertices);
  for (std::uint32_t v = 0; v < vertices; ++v) {
    const Vector3 d = model.vertex_displacement(v);
    for (int k = 0; k < 3; ++k)
      u[3 * v + std::size_t(k)] = d[std::size_t(k)];
  }
  return u;
}

TEST(ExplicitLinerSetup, MassCriticalStepAndSurfaceAreTheDealIIModels) {
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  StructureOptions o;
  o.rayleigh_alpha = 50;
  o.rayleigh_beta = 2e-6;
  LinerModel model(mesh, pilot_materials(), o, MPI_COMM_WORLD);
  ExplicitLiner liner(mesh, pilot_materials(), o);
  EXPECT_EQ(liner.dof_count(), model.dof_count());
  EXPECT_EQ(liner.cell_count(), model.cell_count());
  EXPECT_NEAR(liner.mass(), model.mass(), 1e-12 * model.mass());
  for (const auto& [k, c] : {std::pair{0.0, 0.0}, std::pair{2e6, 40.0}})
    EXPECT_NEAR(liner.critical_time_step(k, c), model.critical_time_step(k, c),
                1e-12 * model.critical_time_step(k, c));
  const ContactSurface &a = liner.contact_surface(), &b = model.contact_surface();
  EXPECT_EQ(a.mesh_vertex, b.mesh_vertex);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_face, b.triangle_face);
  // Mass scaling for a step the surface cannot take with its own mass.
  const double dt = 1.5 * model.critical_time_step(2e6, 40.0);
  const double need = model.contact_surface_mass_needed(dt, 2e6, 40.0);
  ASSERT_GT(need, 0);
  EXPECT_NEAR(liner.contact_surface_mass_needed(dt, 2e6, 40.0), need, 1e-10 * need);
  EXPECT_NEAR(liner.scale_contact_surface_mass(dt, 2e6, 40.0),
              model.scale_contact_surface_mass(dt, 2e6, 40.0), 1e-10 * need);
  EXPECT_NEAR(liner.mass(), model.mass(), 1e-12 * model.mass());
  EXPECT_NO_THROW(liner.set_time_step(dt, 2e6, 40.0));
  EXPECT_THROW(liner.set_time_step(3 * dt, 2e6, 40.0), TimeStepError);
}

TEST(ExplicitLiner, InternalForceIsTheDealIIModelsOnADistortedBlock) {
  const meshes::HexMesh mesh = block_mesh(0.1, 0.06, 0.05, 5, 4, 3, 0.2);
  for (const ElementFormulation element :
       {ElementFormulation::mean_dilatation, ElementFormulation::full_integration}) {
    StructureOptions o;
    o.element = element;
    LinerModel model(mesh, pilot_materials(), o, MPI_COMM_WORLD);
    ExplicitLiner liner(mesh, pilot_materials(), o);
    model.set_displacement(test_displacement);
    liner.set_displacement(test_displacement);
    expect_close(model_displacements(model, mesh.vertex_count()), liner.displacements(), 0.0, 1e-4,
                 "displacement");
    expect_close(model.internal_force(InternalForceMethod::cell_loop), liner.internal_force(),
                 1e-12, 1.0, "internal_force");
  }
}

/// 100 steps of both models from the same state under the same loads and frame.
void expect_same_hundred_steps(const meshes::HexMesh& mesh, const StructureOptions& o) {
  LinerModel model(mesh, pilot_materials(), o, MPI_COMM_WORLD);
  ExplicitLiner liner(mesh, pilot_materials(), o);
  const FrameState frame{0.7, 2.1, 0.3, {0, -9.81, 0}};
  model.set_frame(frame);
  liner.set_frame(frame);
  model.set_displacement(test_displacement);
  model.set_velocity(test_velocity);
  liner.set_displacement(test_displacement);
  liner.set_velocity(test_velocity);
  const std::vector<double> forces = test_surface_forces(model.contact_surface());
  model.set_surface_forces(forces);
  liner.set_surface_forces(forces);
  const double dt = 0.8 * model.critical_time_step();
  model.set_time_step(dt);
  liner.set_time_step(dt);
  for (int s = 0; s < 100; ++s) {
    model.step();
    liner.step();
    if (s == 49) {  // a change of step keeps both second order alike
      model.set_time_step(0.9 * dt);
      liner.set_time_step(0.9 * dt);
    }
  }
  EXPECT_DOUBLE_EQ(liner.time(), model.time());
  const std::vector<double> u = model_displacements(model, mesh.vertex_count());
  expect_close(u, liner.displacements(), 1e-12, 1e-5, "displacement_after_100_steps");
  expect_close(model.surface_velocities(), liner.surface_velocities(), 1e-12, 1e-3,
               "surface_velocity_after_100_steps");
  expect_close(model.surface_positions(), liner.surface_positions(), 1e-14, 0.1,
               "surface_position_after_100_steps");
  const EnergyReport a = model.energies(), b = liner.energies();
  const double scale = std::abs(a.kinetic) + std::abs(a.strain) + std::abs(a.external_work) +
                       std::abs(a.body_force_work) + std::abs(a.damping_dissipation);
  ASSERT_GT(scale, 0);
  for (const auto& [x, y, name] :
       {std::tuple{a.kinetic, b.kinetic, "kinetic"}, std::tuple{a.strain, b.strain, "strain"},
        std::tuple{a.external_work, b.external_work, "external work"},
        std::tuple{a.body_force_work, b.body_force_work, "body work"},
        std::tuple{a.damping_dissipation, b.damping_dissipation, "damping"}})
    EXPECT_NEAR(x, y, 1e-10 * scale) << name;
}

TEST(ExplicitLiner, HundredStepsAreTheDealIIModelsWithDampingAndTheTurningFrame) {
  StructureOptions o;
  o.rayleigh_alpha = 30;
  o.rayleigh_beta = 1e-6;
  expect_same_hundred_steps(coarse_liner(0.03, 0.05), o);
}

TEST(ExplicitLiner, HundredStepsAreTheDealIIModelsOnADistortedBlock) {
  StructureOptions o;
  o.rayleigh_alpha = 10;
  expect_same_hundred_steps(block_mesh(0.1, 0.06, 0.05, 5, 4, 3, 0.2), o);
}

TEST(ExplicitLiner, HundredStepsAreTheDealIIModelsOnAPeriodicSlice) {
  StructureOptions o;
  o.axial = AxialConstraint::periodic;
  o.rayleigh_alpha = 20;
  expect_same_hundred_steps(coarse_liner(0.03, 0.06, 3), o);
}

}  // namespace
}  // namespace tumbler::structure
