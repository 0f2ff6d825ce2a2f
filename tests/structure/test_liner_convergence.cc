// A lifter as a cantilever (plane strain slice of the pilot-mill liner, bolted face fixed) under a
// small tangential load spread over its top: the Blatz-Ko tip deflection matches the converged
// linear-elastic reference within 2% at half the default element size (5% at the default), and
// the deflection converges under refinement (the observed order is printed).
//
// The linear-elastic reference: St. Venant-Kirchhoff with the same small-strain mu and nu at a
// load so small (1e-3 of the Blatz-Ko case's, strains about 1e-6) that it is linear elasticity, solved on
// three meshes (h, h/2, h/4) and extrapolated to h -> 0 (Richardson, with the observed order).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/meshes/profile_outline.h"
#include "tumbler/structure/liner_model.h"
#include "tumbler/structure/surface_load.h"

namespace tumbler::structure {
namespace {

/// Tip deflection of lifter 3 per newton of tangential load, for element size h.
double compliance(double h,
                  const MaterialParameters& rubber,
                  double traction,
                  ElementFormulation element = ElementFormulation::mean_dilatation) {
  meshes::LinerProfile profile;
  meshes::HexMeshControls c;
  c.profile_element_size = h;
  c.thickness_element_size = h;
  c.axial_element_size = 0.02;
  c.z1 = 0.02;
  const meshes::HexMesh mesh = meshes::make_liner_hex_mesh(profile, c);
  StructureOptions o;
  o.newton_tolerance = 1e-12;
  o.element = element;
  LinerModel model(mesh, {rubber, rubber, steel()}, o, MPI_COMM_WORLD);
  model.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  const unsigned k = 3;
  const LifterSensorDefinition def = lifter_sensor_definition(profile, k, 0.01, 0.0);
  const unsigned sensor = model.add_lifter_sensor(def);
  // A uniform shear traction on the top face, against the rotation.
  const auto forces = traction_forces(
      mesh, model.contact_surface(),
      [&](const meshes::BoundaryFace& f) {
        return f.lifter == static_cast<int>(k) &&
               f.part == static_cast<int>(meshes::SurfacePart::top);
      },
      [&](const Vector3&, const Vector3&) {
        return Vector3{-traction * def.tangential[0], -traction * def.tangential[1], 0.0};
      });
  const Vector3 total = total_force(forces);
  model.set_surface_forces(forces);
  model.solve_static();
  return model.read_lifter_sensor(sensor).deflection / std::hypot(total[0], total[1]);
}

TEST(LifterCantilever, BlatzKoMatchesTheLinearElasticReferenceAndConverges) {
  const double mu = 1.5e6;
  MaterialParameters linear = steel();
  linear.shear_modulus = mu;
  linear.poisson_ratio = 0.463;
  linear.density = 1150;
  const double h = 0.015;  // the default profile element size
  const double c1 = compliance(h, linear, 5.0), c2 = compliance(h / 2, linear, 5.0),
               c4 = compliance(h / 4, linear, 5.0);
  const double order = std::log2((c1 - c2) / (c2 - c4));
  const double reference = c4 + (c4 - c2) / (std::pow(2.0, order) - 1.0);
  // A load of 5 kPa shear over the top: tip strain of order 1e-3, small for the rubber.
  const double blatz_ko = compliance(h, mat007_rubber(mu), 5e3);
  const double blatz_ko_fine = compliance(h / 2, mat007_rubber(mu), 5e3);
  const double full_integration =
      compliance(h, mat007_rubber(mu), 5e3, ElementFormulation::full_integration);
  std::printf(
      "lifter tip compliance [m/N]: h = %.4f %.6e, h/2 %.6e, h/4 %.6e; observed order %.2f; "
      "extrapolated %.6e; Blatz-Ko at h %.6e (%.2f%% off), at h/2 %.6e (%.2f%% off); "
      "full integration at h %.6e (%.2f%% off)\n",
      h, c1, c2, c4, order, reference, blatz_ko, 100 * (blatz_ko / reference - 1), blatz_ko_fine,
      100 * (blatz_ko_fine / reference - 1), full_integration,
      100 * (full_integration / reference - 1));
  RecordProperty("observed_order", std::to_string(order));
  EXPECT_LT(c1, 0.0);  // bends against the rotation, as pushed
  // Monotone convergence from the stiff side (trilinear elements are too stiff).
  EXPECT_GT(std::abs(c2), std::abs(c1));
  EXPECT_GT(std::abs(c4), std::abs(c2));
  EXPECT_GT(order, 0.8);
  // The same mesh gives the same answer at small load (the laws linearise to the same elasticity).
  EXPECT_NEAR(blatz_ko, c1, 1e-4 * std::abs(c1));
  // Against the converged linear-elastic reference: within 2% at half the default element size
  // (7.5 mm), within 5% at the default 15 mm (the error is that of the discretisation: trilinear
  // mean-dilatation hexahedra, order about 1.2 because of the re-entrant corners at the foot).
  EXPECT_NEAR(blatz_ko_fine, reference, 0.02 * std::abs(reference));
  EXPECT_NEAR(blatz_ko, reference, 0.05 * std::abs(reference));
  // Plain full integration locks volumetrically (nu = 0.463): stiffer than mean dilatation.
  EXPECT_LT(std::abs(full_integration), std::abs(blatz_ko));
}

}  // namespace
}  // namespace tumbler::structure
