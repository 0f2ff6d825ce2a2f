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
#include "tumbler/structure/explicit/explicit_liner_measures.h"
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

/// a and b component by component within `tolerance`.
void expect_near3(const Vector3& a, const Vector3& b, double tolerance, const char* what) {
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(a[std::size_t(k)], b[std::size_t(k)], tolerance) << what << " component " << k;
}

TEST(ExplicitLinerMeasures, SensorsProbesStressesAndStepMarginAreTheDealIIModels) {
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  const meshes::LinerProfile profile;
  StructureOptions o;
  LinerModel model(mesh, pilot_materials(), o, MPI_COMM_WORLD);
  ExplicitLiner liner(mesh, pilot_materials(), o);
  ExplicitLinerMeasures measures(liner);
  model.set_displacement(test_displacement);
  liner.set_displacement(test_displacement);

  for (unsigned k : {0u, 5u}) {
    const LifterSensorDefinition def = lifter_sensor_definition(profile, k, 0.025, 0.02);
    const LifterSensorReading a = model.read_lifter_sensor(model.add_lifter_sensor(def));
    const LifterSensorReading b = measures.read_lifter_sensor(measures.add_lifter_sensor(def));
    ASSERT_GT(std::abs(a.deflection), 1e-5);
    EXPECT_NEAR(b.deflection, a.deflection, 1e-13 * std::abs(a.deflection)) << "lifter " << k;
    expect_near3(a.tip_displacement, b.tip_displacement, 1e-15, "tip");
    expect_near3(a.base_displacement, b.base_displacement, 1e-15, "base");
    const double f = std::hypot(a.section_force[0], a.section_force[1], a.section_force[2]);
    ASSERT_GT(f, 1.0);
    expect_near3(a.section_force, b.section_force, 1e-12 * f, "section force");
    EXPECT_EQ(a.section_nodes, b.section_nodes);

    // A strain gauge inside the lifter, along its tangential direction.
    Vector3 point;
    for (int d = 0; d < 3; ++d)
      point[std::size_t(d)] = 0.37 * def.tip[std::size_t(d)] + 0.63 * def.base[std::size_t(d)];
    const PointProbeDefinition gauge{point, def.tangential};
    const PointProbeReading pa = model.read_point_probe(model.add_point_probe(gauge));
    const PointProbeReading pb = measures.read_point_probe(measures.add_point_probe(gauge));
    ASSERT_GT(std::abs(pa.strain), 1e-4);
    EXPECT_NEAR(pb.strain, pa.strain, 1e-12 * std::abs(pa.strain));
    EXPECT_NEAR(pb.von_mises, pa.von_mises, 1e-12 * pa.von_mises);
    EXPECT_NEAR(pb.pressure, pa.pressure, 1e-12 * pa.von_mises);
    expect_near3(pa.displacement, pb.displacement, 1e-15, "probe displacement");
  }
  // A point on the axis is in no cell: both say so, naming the point.
  const PointProbeDefinition outside{{0.0, 0.0, 0.025}, {1.0, 0.0, 0.0}};
  for (LinerMeasures* m :
       {static_cast<LinerMeasures*>(&model), static_cast<LinerMeasures*>(&measures)}) {
    try {
      m->add_point_probe(outside);
      ADD_FAILURE() << "a probe on the axis was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("(0, 0, 0.025) is outside the rubber"),
                std::string::npos)
          << e.what();
    }
  }

  const StressSummary a = model.stress_summary(), b = measures.stress_summary();
  ASSERT_GT(a.max_von_mises, 1e3);
  EXPECT_NEAR(b.max_von_mises, a.max_von_mises, 1e-12 * a.max_von_mises);
  expect_near3(a.max_von_mises_at, b.max_von_mises_at, 1e-15, "largest von Mises at");
  EXPECT_NEAR(b.strain_energy, a.strain_energy, 1e-12 * a.strain_energy);
  EXPECT_NEAR(b.max_strain_energy_density, a.max_strain_energy_density,
              1e-12 * a.max_strain_energy_density);
  EXPECT_NEAR(b.smallest_volume_ratio, a.smallest_volume_ratio, 1e-14);
  expect_near3(a.smallest_volume_ratio_at, b.smallest_volume_ratio_at, 1e-15, "least det F at");

  model.reset_stress_maxima();
  model.update_stress_maxima();
  measures.update_stress_maxima();
  EXPECT_NEAR(measures.stress_maxima().max_von_mises, model.stress_maxima().max_von_mises,
              1e-12 * a.max_von_mises);
  // The deal.II model shows the explicit liner's maxima in its output (mesh cell order there).
  model.reset_stress_maxima();
  std::vector<double> doubled = measures.cell_max_von_mises();
  for (double& x : doubled)
    x *= 2;
  model.set_stress_maxima(doubled, measures.cell_max_abs_pressure());
  EXPECT_NEAR(model.stress_maxima().max_von_mises, 2 * a.max_von_mises, 1e-12 * a.max_von_mises);
  expect_near3(model.stress_maxima().max_von_mises_at, a.max_von_mises_at, 1e-15,
               "tracked maximum at");

  const StepMargin ma = model.step_margin(2e6, 40.0), mb = measures.step_margin(2e6, 40.0);
  ASSERT_GT(ma.strained_cells, 0u);
  EXPECT_EQ(mb.strained_cells, ma.strained_cells);
  EXPECT_NEAR(mb.critical_time_step, ma.critical_time_step, 1e-12 * ma.critical_time_step);
  EXPECT_NEAR(mb.largest_stiffening, ma.largest_stiffening, 1e-10 * ma.largest_stiffening);
  expect_near3(ma.critical_node, mb.critical_node, 1e-15, "critical node");

  // After a step the measures read the new state, not their copy of the old one.
  liner.set_time_step(0.8 * liner.critical_time_step());
  liner.set_surface_forces(test_surface_forces(liner.contact_surface()));
  liner.step();
  model.set_state(liner.displacements(), liner.velocities());
  EXPECT_NE(measures.stress_summary().strain_energy, b.strain_energy);
  EXPECT_NEAR(measures.stress_summary().strain_energy, model.stress_summary().strain_energy,
              1e-12 * a.strain_energy);
}

}  // namespace
}  // namespace tumbler::structure
