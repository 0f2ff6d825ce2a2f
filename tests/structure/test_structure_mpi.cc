// Distributed from the start: the same static solve and 100 explicit steps on a liner split over
// all ranks of MPI_COMM_WORLD (a parallel::distributed triangulation) and on one rank
// (MPI_COMM_SELF) agree to 1e-10 relative; so do a point probe and the stress maxima, and every
// rank reads the same. Run under `mpirun -np 2`.

#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/meshes/profile_outline.h"
#include "tumbler/structure/liner_model.h"
#include "tumbler/structure/surface_load.h"

namespace tumbler::structure {
namespace {

meshes::HexMesh liner() {
  meshes::HexMeshControls c;
  c.profile_element_size = 0.03;
  c.thickness_element_size = 0.02;
  c.axial_element_size = 0.025;
  c.z1 = 0.05;
  return meshes::make_liner_hex_mesh(meshes::LinerProfile{}, c);
}

std::vector<double> lifter_pressure(const meshes::HexMesh& mesh, const LinerModel& model) {
  return traction_forces(
      mesh, model.contact_surface(),
      [](const meshes::BoundaryFace& f) {
        return f.lifter == 2 && f.part == static_cast<int>(meshes::SurfacePart::leading_side);
      },
      [](const Vector3&, const Vector3& n) {
        return Vector3{-5e4 * n[0], -5e4 * n[1], -5e4 * n[2]};
      });
}

double relative_difference(const LinerModel& a, const LinerModel& b, std::size_t vertices) {
  double diff = 0, scale = 0;
  for (std::uint32_t v = 0; v < vertices; ++v) {
    const Vector3 x = a.vertex_displacement(v), y = b.vertex_displacement(v);
    for (int d = 0; d < 3; ++d) {
      diff = std::max(diff, std::abs(x[d] - y[d]));
      scale = std::max(scale, std::abs(y[d]));
    }
  }
  EXPECT_GT(scale, 0.0);
  return diff / scale;
}

TEST(Distributed, StaticSolveAndExplicitStepsMatchOneRank) {
  const unsigned ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  if (ranks < 2)
    GTEST_SKIP() << "run with mpirun -np 2 (or more) to compare a distributed liner with one rank";
  const meshes::HexMesh mesh = liner();
  const std::array<MaterialParameters, 3> mats{mat007_rubber(1.5e6), mat007_rubber(1.5e6), steel()};
  StructureOptions o;
  o.newton_tolerance = 1e-12;
  o.rayleigh_alpha = 5.0;
  o.rayleigh_beta = 1e-5;
  LinerModel split(mesh, mats, o, MPI_COMM_WORLD), whole(mesh, mats, o, MPI_COMM_SELF);
  EXPECT_LT(split.locally_owned_dof_count(), split.dof_count());
  EXPECT_EQ(whole.locally_owned_dof_count(), whole.dof_count());
  EXPECT_EQ(split.dof_count(), whole.dof_count());

  const FrameState frame{0.7, 2.7, 0.0, {0.0, -9.81, 0.0}};
  for (LinerModel* m : {&split, &whole}) {
    m->set_frame(frame);
    m->set_surface_forces(lifter_pressure(mesh, *m));
    m->solve_static();
  }
  const double static_difference = relative_difference(split, whole, mesh.vertices.size());
  EXPECT_LT(static_difference, 1e-10);

  // 100 explicit steps from the static state with the load doubled, turning and damped.
  for (LinerModel* m : {&split, &whole}) {
    auto f = lifter_pressure(mesh, *m);
    for (double& x : f)
      x *= 2.0;
    m->set_surface_forces(f);
    m->set_time_step(0.5 * m->critical_time_step());
    for (int s = 0; s < 100; ++s) {
      FrameState moving = frame;
      moving.angle = frame.angle + frame.omega * m->time();
      m->set_frame(moving);
      m->step();
    }
  }
  const double dynamic_difference = relative_difference(split, whole, mesh.vertices.size());
  EXPECT_LT(dynamic_difference, 1e-10);
  const auto ps = split.surface_velocities(), pw = whole.surface_velocities();
  double dv = 0, sv = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    dv = std::max(dv, std::abs(ps[i] - pw[i]));
    sv = std::max(sv, std::abs(pw[i]));
  }
  EXPECT_LT(dv, 1e-10 * sv);
  const LifterSensorDefinition def =
      lifter_sensor_definition(meshes::LinerProfile{}, 2, 0.025, 0.02);
  const auto a = split.read_lifter_sensor(split.add_lifter_sensor(def));
  const auto b = whole.read_lifter_sensor(whole.add_lifter_sensor(def));
  EXPECT_NEAR(a.deflection, b.deflection, 1e-10 * std::abs(b.deflection));
  EXPECT_NEAR(a.section_tangential, b.section_tangential, 1e-9 * std::abs(b.section_tangential));

  // A strain gauge inside lifter 2, between its tip and base, away from the cell faces.
  const Vector3 inside{0.47 * def.tip[0] + 0.53 * def.base[0],
                       0.47 * def.tip[1] + 0.53 * def.base[1], 0.0213};
  const PointProbeDefinition gauge{inside, def.tangential};
  const PointProbeReading pa = split.read_point_probe(split.add_point_probe(gauge));
  const PointProbeReading pb = whole.read_point_probe(whole.add_point_probe(gauge));
  ASSERT_GT(std::abs(pb.strain), 0.0);
  EXPECT_NEAR(pa.strain, pb.strain, 1e-10 * std::abs(pb.strain));
  EXPECT_NEAR(pa.von_mises, pb.von_mises, 1e-10 * pb.von_mises);
  EXPECT_NEAR(pa.pressure, pb.pressure, 1e-10 * pb.von_mises);
  for (int d = 0; d < 3; ++d)
    EXPECT_NEAR(pa.displacement[d], pb.displacement[d], 1e-10 * std::abs(b.deflection));
  auto same_on_every_rank = [](double x) {
    return dealii::Utilities::MPI::min(x, MPI_COMM_WORLD) ==
           dealii::Utilities::MPI::max(x, MPI_COMM_WORLD);
  };
  EXPECT_TRUE(same_on_every_rank(pa.strain));
  EXPECT_TRUE(same_on_every_rank(pa.von_mises));
  EXPECT_TRUE(same_on_every_rank(pa.pressure));
  EXPECT_TRUE(same_on_every_rank(pa.displacement[0]));
  split.update_stress_maxima();
  whole.update_stress_maxima();
  const StressSummary ma = split.stress_maxima(), mb = whole.stress_maxima();
  ASSERT_GT(mb.max_von_mises, 0.0);
  EXPECT_NEAR(ma.max_von_mises, mb.max_von_mises, 1e-10 * mb.max_von_mises);
  // The liner and its load are mirror-symmetric about the slice's mid-plane, so mirrored cells
  // tie to round-off and either may hold the maximum (here z = 0.0125 or 0.0375 m): the place
  // must agree across the section, not along the axis.
  for (int d = 0; d < 2; ++d)
    EXPECT_DOUBLE_EQ(ma.max_von_mises_at[d], mb.max_von_mises_at[d]);
  EXPECT_TRUE(same_on_every_rank(ma.max_von_mises));
  RecordProperty("static_difference", std::to_string(static_difference));
  RecordProperty("dynamic_difference", std::to_string(dynamic_difference));
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("ranks %u: static max relative difference %.3e, after 100 steps %.3e\n", ranks,
                static_difference, dynamic_difference);
}

}  // namespace
}  // namespace tumbler::structure
