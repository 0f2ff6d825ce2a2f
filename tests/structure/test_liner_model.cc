// The finite-element liner model: homogeneous states against closed forms, the patch test, the
// three internal-force evaluations against each other, explicit dynamics (energy, settling onto
// the static answer, the turning frame, the critical step), sensors and reactions, point probes
// and stress maxima, bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>

#include "block_mesh.h"
#include "test_work_dir.h"
#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/meshes/profile_outline.h"
#include "tumbler/structure/kernel/hex_cell_kernel.h"
#include "tumbler/structure/liner_model.h"
#include "tumbler/structure/surface_load.h"

namespace tumbler::structure {
namespace {

using meshes::LinerBoundary;
using testing::block_mesh;
using testing::coarse_liner;

std::array<MaterialParameters, 3> all(const MaterialParameters& p) {
  return {p, p, steel()};
}

MaterialParameters rubber(double f, double nu) {
  MaterialParameters p;
  p.model = MaterialModel::blatz_ko;
  p.shear_modulus = 1.5e6;
  p.poisson_ratio = nu;
  p.blatz_ko_f = f;
  p.density = 1150;
  return p;
}

/// Symmetry rollers on x = 0 (u_x), y = 0 (u_y), z = 0 (u_z): the block may stretch freely.
StructureOptions roller_options() {
  StructureOptions o;
  o.axial = AxialConstraint::free;
  o.dirichlet = {{LinerBoundary::bolted_face, 1u},
                 {LinerBoundary::axial_front, 2u},
                 {LinerBoundary::axial_back, 4u}};
  o.newton_tolerance = 1e-13;
  return o;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

// ---- Homogeneous uniaxial stress of a block (closed forms, closed_forms.md) -------------------

/// Nominal stress of Blatz-Ko rubber (shear modulus mu) in uniaxial stress at stretch lambda; the
/// lateral stretch is lambda^-nu.
double uniaxial_nominal_stress(double mu, double f, double nu, double lambda) {
  return mu * (f * (lambda - std::pow(lambda, -2 * nu - 1)) +
               (1 - f) * (std::pow(lambda, 2 * nu - 1) - std::pow(lambda, -3.0)));
}

/// The homogeneous uniaxial-stress displacement: stretch lambda along x, t across.
std::function<Vector3(const Vector3&)> uniaxial_field(double lambda, double t) {
  return [=](const Vector3& X) {
    return Vector3{(lambda - 1) * X[0], (t - 1) * X[1], (t - 1) * X[2]};
  };
}

class UniaxialBlock : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(UniaxialBlock, StretchAndLateralContractionMatchClosedForm) {
  const auto [f, nu] = GetParam();
  const double L = 1.0, W = 0.5, H = 0.4, mu = 1.5e6;
  const meshes::HexMesh mesh = block_mesh(L, W, H, 3, 2, 2, 0.15);
  LinerModel model(mesh, all(rubber(f, nu)), roller_options(), MPI_COMM_WORLD);
  model.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  for (double lambda : {1.3, 0.8}) {
    // Nominal stress of uniaxial stress at stretch lambda; the lateral stretch is lambda^-nu.
    const double t = std::pow(lambda, -nu);
    const double P = uniaxial_nominal_stress(mu, f, nu, lambda);
    const auto forces = traction_forces(
        mesh, model.contact_surface(),
        [&](const meshes::BoundaryFace& face) {
          return std::abs(mesh.vertices[face.vertices[0]][0] - L) < 1e-12 &&
                 std::abs(mesh.vertices[face.vertices[3]][0] - L) < 1e-12;
        },
        [&](const Vector3&, const Vector3&) {
          return Vector3{P, 0, 0};
        });
    model.set_displacement([](const Vector3&) { return Vector3{0, 0, 0}; });
    // Load in steps: Blatz-Ko rubber stiffens steeply in compression.
    for (int s = 1; s <= 4; ++s) {
      std::vector<double> part(forces);
      for (double& x : part)
        x *= s / 4.0;
      model.set_surface_forces(part);
      model.solve_static();
    }
    for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v) {
      const auto& X = mesh.vertices[v];
      const Vector3 u = model.vertex_displacement(v);
      EXPECT_NEAR(u[0], (lambda - 1) * X[0], 1e-8 * L) << "lambda " << lambda << " vertex " << v;
      EXPECT_NEAR(u[1], (t - 1) * X[1], 1e-8 * L);
      EXPECT_NEAR(u[2], (t - 1) * X[2], 1e-8 * L);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BlatzKo,
                         UniaxialBlock,
                         ::testing::Values(std::make_pair(1.0, 0.463),
                                           std::make_pair(0.0, 0.25),
                                           std::make_pair(0.4, 0.3)));

// ---- Patch test: a linear displacement field on a distorted mesh --------------------------------

TEST(PatchTest, HomogeneousDeformationLeavesInteriorNodesInEquilibrium) {
  const meshes::HexMesh mesh = block_mesh(1.0, 0.7, 0.6, 4, 3, 3, 0.2);
  StructureOptions o;
  o.axial = AxialConstraint::free;
  o.dirichlet = {{LinerBoundary::bolted_face, 1u}};  // held, though the internal force ignores it
  LinerModel model(mesh, all(rubber(1.0, 0.463)), o, MPI_COMM_WORLD);
  // Row x keeps u_x = 0 on the held face x = 0; the other rows are general.
  const double G[3][3] = {{0.05, 0.0, 0.0}, {0.01, -0.03, 0.02}, {0.015, 0.0, 0.04}};
  model.set_displacement([&](const Vector3& X) {
    Vector3 u{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        u[i] += G[i][j] * X[j];
    return u;
  });
  const auto f = model.internal_force(InternalForceMethod::cell_loop);
  const double scale = max_abs(f);
  ASSERT_GT(scale, 0);
  for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v) {
    const auto& X = mesh.vertices[v];
    const bool interior = X[0] > 1e-9 && X[0] < 1 - 1e-9 && X[1] > 1e-9 && X[1] < 0.7 - 1e-9 &&
                          X[2] > 1e-9 && X[2] < 0.6 - 1e-9;
    if (interior) {
      for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(f[3 * v + d], 0.0, 1e-12 * scale) << "vertex " << v;
    }
  }
  // The nodal forces sum to zero (the cell forces are self-equilibrated).
  for (int d = 0; d < 3; ++d) {
    double s = 0;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
      s += f[3 * v + d];
    EXPECT_NEAR(s, 0.0, 1e-12 * scale * mesh.vertices.size());
  }
}

// ---- Three evaluations of the internal force ----------------------------------------------------

TEST(CellKernelMath, RatioCubeRootIsStdCbrtToRoundOff) {
  EXPECT_EQ(detail::ratio_cube_root(1.0), 1.0);
  for (double x = 0.5; x < 2.0; x += 1.37e-4) {
    const double exact = std::cbrt(x);
    EXPECT_NEAR(detail::ratio_cube_root(x), exact,
                4 * std::numeric_limits<double>::epsilon() * exact)
        << x;
  }
  // The dual pass keeps the derivative (cbrt x)' = 1 / (3 x^(2/3)).
  const Dual<double> y = detail::ratio_cube_root(Dual<double>(1.1, 1.0));
  EXPECT_NEAR(y.d, 1.0 / (3.0 * std::cbrt(1.1 * 1.1)), 1e-15);
}

TEST(CellKernelMath, VolumePowerIsStdPowToRoundOff) {
  // The Blatz-Ko exponents of nu = 0.3, 0.463 (MAT_007), 0.49 and 0.4995, both signs, and a
  // fraction; relative error against std::pow within (4 + 2 |e ln x|) ulp.
  const double eps = std::numeric_limits<double>::epsilon();
  for (double e : {-2.5, -13.456, 11.456, -49.0, 0.37, -999.0})
    for (double x = 0.7501; x < 1.25; x += 1.1e-4) {
      const double exact = std::pow(x, e);
      const double ulps = 4.0 + 2.0 * std::abs(e * std::log(x));
      ASSERT_NEAR(volume_power(x, e), exact, ulps * eps * exact) << x << " ^ " << e;
    }
  EXPECT_EQ(volume_power(1.0, -13.456), 1.0);
  // Beyond the near range (|x - 1| >= 1/4, or |e| >= 2000) it is std::pow itself.
  for (double x : {0.5, 0.75, 1.25, 3.0})
    EXPECT_EQ(volume_power(x, -13.456), std::pow(x, -13.456)) << x;
  EXPECT_EQ(volume_power(1.001, -2001.0), std::pow(1.001, -2001.0));
  // The dual pass: (x^e)' = e x^(e - 1), the value the scalar's.
  const Dual<double> y = volume_power(Dual<double>(1.03, 1.0), -13.456);
  EXPECT_EQ(y.v, volume_power(1.03, -13.456));
  EXPECT_NEAR(y.d, -13.456 * std::pow(1.03, -14.456), 8 * eps * std::abs(y.d));
}

TEST(InternalForce, CellLoopMatrixFreeAndAssembledResidualAgree) {
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  StructureOptions o;
  o.element = ElementFormulation::full_integration;  // what the FEValues assembly integrates
  LinerModel model(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  model.set_displacement([](const Vector3& X) {
    return Vector3{2e-3 * std::sin(7 * X[1]) + 1e-3 * X[2], -1.5e-3 * std::cos(5 * X[0]),
                   1e-3 * X[0] * X[1]};
  });
  const auto a = model.internal_force(InternalForceMethod::cell_loop);
  const auto b = model.internal_force(InternalForceMethod::matrix_free);
  const auto c = model.internal_force(InternalForceMethod::cell_loop, true);
  const double scale = max_abs(c);
  ASSERT_GT(scale, 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i], c[i], 1e-12 * scale) << i;
    EXPECT_NEAR(b[i], c[i], 1e-12 * scale) << i;
  }
}

TEST(InternalForce, MeanDilatationCellLoopAndMatrixFreeAgree) {
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  LinerModel model(mesh, all(mat007_rubber(1.5e6)), StructureOptions{}, MPI_COMM_WORLD);
  model.set_displacement([](const Vector3& X) {
    return Vector3{2e-3 * std::sin(7 * X[1]) + 1e-3 * X[2], -1.5e-3 * std::cos(5 * X[0]),
                   1e-3 * X[0] * X[1]};
  });
  const auto a = model.internal_force(InternalForceMethod::cell_loop);
  const auto b = model.internal_force(InternalForceMethod::matrix_free);
  const double scale = max_abs(a);
  ASSERT_GT(scale, 0);
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], 1e-12 * scale) << i;
  EXPECT_THROW(model.internal_force(InternalForceMethod::cell_loop, true), std::logic_error);
}

class CellKernel : public ::testing::TestWithParam<bool> {};

TEST_P(CellKernel, StiffnessIsTheDerivativeOfTheForceAndForceOfTheEnergy) {
  const bool mean_dilatation = GetParam();
  // A distorted cell under a general deformation.
  double x[8][3];
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d)
      x[a][d] = ((a >> d) & 1) * (0.01 + 0.002 * d) + 0.0007 * std::sin(3.0 * a + d);
  double Jinv[detail::kInverseJacobianPerCell], w[8], vol[8];
  ASSERT_GT(detail::cell_geometry(x, Jinv, w, vol), 0);
  double u[24];
  for (int i = 0; i < 24; ++i)
    u[i] = 4e-4 * std::cos(1.7 * i);
  const MaterialConstants mat = make_constants(mat007_rubber(1.5e6));
  double K[576], f[24];
  ASSERT_EQ(detail::cell_stiffness(mat, mean_dilatation, Jinv, w, u, K, f), -1);
  double kmax = 0;
  for (double k : K)
    kmax = std::max(kmax, std::abs(k));
  const double h = 1e-8;
  for (int j = 0; j < 24; ++j) {
    double up[24], um[24], fp[24], fm[24];
    std::copy(u, u + 24, up);
    std::copy(u, u + 24, um);
    up[j] += h;
    um[j] -= h;
    detail::cell_elastic_force(mat, mean_dilatation, Jinv, w, up, fp);
    detail::cell_elastic_force(mat, mean_dilatation, Jinv, w, um, fm);
    for (int i = 0; i < 24; ++i)
      EXPECT_NEAR(K[24 * i + j], (fp[i] - fm[i]) / (2 * h), 1e-6 * kmax) << i << ", " << j;
  }
  // The force is the gradient of the cell's strain energy (W at the deformation the law sees).
  for (int j = 0; j < 24; j += 5) {
    double up[24], um[24];
    std::copy(u, u + 24, up);
    std::copy(u, u + 24, um);
    up[j] += 1e-7;
    um[j] -= 1e-7;
    detail::CellStress sp, sm;
    ASSERT_TRUE(detail::cell_stress(mat, mean_dilatation, Jinv, w, up, &sp));
    ASSERT_TRUE(detail::cell_stress(mat, mean_dilatation, Jinv, w, um, &sm));
    EXPECT_NEAR(f[j], (sp.energy - sm.energy) / 2e-7, 1e-5 * std::abs(f[j]) + 1e-9) << j;
  }
}

INSTANTIATE_TEST_SUITE_P(Formulations, CellKernel, ::testing::Values(true, false));

// The cell loop takes the deformation gradient at the Gauss points by sum factorization from the
// inverse Jacobians, and its force by the transpose: both must equal the direct forms with the
// shape gradients dN_a/dX at each Gauss point (reference_gradients), to round-off.
TEST(CellKernelGradients, SumFactorizationEqualsTheShapeGradients) {
  double x[8][3];
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d)
      x[a][d] = ((a >> d) & 1) * (0.012 + 0.003 * d) + 0.0011 * std::sin(2.3 * a + 1.1 * d);
  double Jinv[detail::kInverseJacobianPerCell], w[8], vol[8];
  ASSERT_GT(detail::cell_geometry(x, Jinv, w, vol), 0);
  double u[24];
  for (int i = 0; i < 24; ++i)
    u[i] = 3e-4 * std::cos(1.3 * i + 0.4) + 1e-4 * (i % 5);
  Mat3 F[8], P[8];
  detail::deformation_gradients(Jinv, u, F);
  double f[24] = {}, f_direct[24] = {};
  for (int q = 0; q < 8; ++q)
    for (int k = 0; k < 9; ++k)
      P[q].m[k] = std::sin(0.7 * k + 1.9 * q) * 1e5;  // any field: the transpose is linear
  detail::add_stress_work(Jinv, w, P, f);
  double scale = 0;
  for (int q = 0; q < 8; ++q) {
    double xi[3], G[24];
    detail::gauss_point(q, xi);
    detail::reference_gradients(x, xi, G);
    const Mat3 F_direct = detail::point_deformation_gradient(G, u);
    for (int k = 0; k < 9; ++k)
      EXPECT_NEAR(F[q].m[k], F_direct.m[k], 1e-15) << "q " << q << " entry " << k;
    for (int a = 0; a < 8; ++a)
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d)
          f_direct[3 * a + c] += w[q] * P[q].m[3 * c + d] * G[3 * a + d];
  }
  for (double fi : f_direct)
    scale = std::max(scale, std::abs(fi));
  ASSERT_GT(scale, 0);
  for (int i = 0; i < 24; ++i)
    EXPECT_NEAR(f[i], f_direct[i], 1e-14 * scale) << i;
}

// The explicit loop runs the law on kLanes cells at once (cell_lanes.h): each lane must give its
// own cell's force, whatever the law, the formulation and the other lanes' cells.
TEST(CellKernelLanes, EachLaneGivesItsOwnCellsForce) {
  using detail::kLanes;
  using detail::Lanes;
  std::vector<MaterialParameters> laws = {mat007_rubber(1.5e6), blatz_ko_foam(1e6), steel()};
  MaterialParameters neo = mat007_rubber(1.5e6), mixed = mat007_rubber(1.5e6);
  neo.model = MaterialModel::neo_hookean;
  mixed.blatz_ko_f = 0.4;
  laws.push_back(neo);
  laws.push_back(mixed);
  double Jinv[kLanes][detail::kInverseJacobianPerCell], w[kLanes][8], u[kLanes][24];
  Lanes Jinvl[detail::kInverseJacobianPerCell], wl[8], ul[24];
  for (int l = 0; l < kLanes; ++l) {
    double x[8][3], vol[8];
    for (int a = 0; a < 8; ++a)
      for (int d = 0; d < 3; ++d)
        x[a][d] = ((a >> d) & 1) * (0.01 + 0.002 * d + 0.001 * l) +
                  0.0007 * std::sin(3.0 * a + d + 1.3 * l);
    ASSERT_GT(detail::cell_geometry(x, Jinv[l], w[l], vol), 0);
    for (int i = 0; i < 24; ++i)
      u[l][i] = 4e-4 * std::cos(1.7 * i + 0.9 * l) * (1 + l);  // lane 0 small, the last large
    for (int i = 0; i < detail::kInverseJacobianPerCell; ++i)
      Jinvl[i].set(l, Jinv[l][i]);
    for (int q = 0; q < 8; ++q)
      wl[q].set(l, w[l][q]);
    for (int i = 0; i < 24; ++i)
      ul[i].set(l, u[l][i]);
  }
  for (const MaterialParameters& law : laws)
    for (bool mean_dilatation : {true, false}) {
      const MaterialConstants mat = make_constants(law);
      Lanes fl[24];
      ASSERT_EQ(detail::cell_elastic_force(mat, mean_dilatation, Jinvl, wl, ul, fl), -1);
      for (int l = 0; l < kLanes; ++l) {
        double f[24];
        ASSERT_EQ(detail::cell_elastic_force(mat, mean_dilatation, Jinv[l], w[l], u[l], f), -1);
        double scale = 0;
        for (double fi : f)
          scale = std::max(scale, std::abs(fi));
        ASSERT_GT(scale, 0);
        for (int i = 0; i < 24; ++i)
          EXPECT_NEAR(fl[i][l], f[i], 1e-14 * scale)
              << to_string(law.model) << " f " << law.blatz_ko_f << " lane " << l;
      }
    }
  // One inverted cell rejects the group, which the loop then evaluates cell by cell.
  for (int a = 0; a < 8; ++a)
    ul[3 * a].set(kLanes - 1, -0.05 * (a & 1));  // folds the last lane's cell through itself
  Lanes fl[24];
  EXPECT_GE(
      detail::cell_elastic_force(make_constants(mat007_rubber(1.5e6)), true, Jinvl, wl, ul, fl), 0);
  // The cube root of the volume ratio lane by lane, the branch beyond |x - 1| < 0.25 included.
  Lanes x;
  for (int l = 0; l < kLanes; ++l)
    x.set(l, 0.6 + 0.9 * l / (kLanes - 1));
  const Lanes y = detail::ratio_cube_root(x);
  for (int l = 0; l < kLanes; ++l)  // within an ulp: the compiler may fold the scalar's std::cbrt
    EXPECT_DOUBLE_EQ(y[l], detail::ratio_cube_root(x[l])) << x[l];
  // The volume power lane by lane is the scalar's bit for bit near 1; std::pow beyond.
  Lanes j;
  for (int l = 0; l < kLanes; ++l)
    j.set(l, l + 1 < kLanes ? 0.8 + 0.4 * l / (kLanes - 1) : 1.6);
  const Lanes p = volume_power(j, -13.456);
  for (int l = 0; l < kLanes; ++l)
    EXPECT_EQ(p[l], volume_power(j[l], -13.456)) << j[l];
}

TEST(InternalForce, InvertedCellIsAnErrorThatSaysWhere) {
  const meshes::HexMesh mesh = block_mesh(1, 1, 1, 2, 2, 2);
  LinerModel model(mesh, all(mat007_rubber(1.5e6)), roller_options(), MPI_COMM_WORLD);
  // Fold the block through itself beyond x = 0.5.
  model.set_displacement([](const Vector3& X) {
    return Vector3{X[0] > 0.6 ? -1.5 * X[0] : 0.0, 0, 0};
  });
  try {
    model.internal_force(InternalForceMethod::cell_loop);
    FAIL() << "no error for an inverted cell";
  } catch (const InvertedElementError& e) {
    EXPECT_NE(std::string(e.what()).find("det F <= 0"), std::string::npos) << e.what();
    EXPECT_GT(e.where()[0], 0.5);
  }
}

// ---- Explicit dynamics --------------------------------------------------------------------------

TEST(ExplicitDynamics, UndampedEnergyDriftIsBelowHalfAPercentOver1e4Steps) {
  const meshes::HexMesh mesh = block_mesh(0.1, 0.1, 0.2, 3, 3, 6);
  StructureOptions o;
  o.axial = AxialConstraint::free;
  o.dirichlet = {{LinerBoundary::axial_back, 7u}};  // clamped at z = 0
  LinerModel model(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  model.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  model.set_velocity([](const Vector3& X) {
    return Vector3{2.0 * X[2] / 0.2, 0.5 * X[2] / 0.2, 0};
  });
  model.set_time_step(0.9 * model.critical_time_step());
  const double e0 = model.energies().kinetic;
  ASSERT_GT(e0, 0);
  double worst = 0;
  for (int s = 1; s <= 10000; ++s) {
    model.step();
    if (s % 100 == 0) {
      const EnergyReport e = model.energies();
      worst = std::max(worst, std::abs(e.kinetic + e.strain - e0) / e0);
    }
  }
  EXPECT_LT(worst, 5e-3);
  RecordProperty("max_relative_energy_error", std::to_string(worst));
}

/// A rubber column clamped at z = 0 with a tangential load on its top, static and damped dynamic.
struct Column {
  meshes::HexMesh mesh = block_mesh(
      0.1,
      0.1,
      0.2,
      3,
      3,
      6,
      0.0,
      testing::BlockBoundaries{LinerBoundary::contact_surface, LinerBoundary::contact_surface,
                               LinerBoundary::contact_surface, LinerBoundary::contact_surface,
                               LinerBoundary::bolted_face, LinerBoundary::contact_surface});
  std::vector<double> top_load(const LinerModel& model, double fx) const {
    return traction_forces(
        mesh, model.contact_surface(),
        [&](const meshes::BoundaryFace& f) {
          return std::abs(mesh.vertices[f.vertices[0]][2] - 0.2) < 1e-12 &&
                 std::abs(mesh.vertices[f.vertices[3]][2] - 0.2) < 1e-12;
        },
        [&](const Vector3&, const Vector3&) {
          return Vector3{fx / 0.01, 0, 0};
        });
  }
  std::uint32_t tip() const {
    for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v)
      if (std::abs(mesh.vertices[v][0] - 0.1) < 1e-12 &&
          std::abs(mesh.vertices[v][1] - 0.1) < 1e-12 &&
          std::abs(mesh.vertices[v][2] - 0.2) < 1e-12)
        return v;
    return 0;
  }
};

TEST(ExplicitDynamics, DampedStepLoadSettlesOnTheStaticNewtonAnswer) {
  Column col;
  StructureOptions o;
  o.axial = AxialConstraint::free;
  LinerModel statics(col.mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  statics.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  statics.set_surface_forces(col.top_load(statics, 200.0));
  statics.solve_static();
  const double reference = statics.vertex_displacement(col.tip())[0];
  ASSERT_GT(reference, 1e-4);

  o.rayleigh_alpha = 250.0;  // about critical for the first bending mode (about 150 rad/s)
  LinerModel dynamics(col.mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  dynamics.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  dynamics.set_surface_forces(col.top_load(dynamics, 200.0));
  dynamics.set_time_step(0.9 * dynamics.critical_time_step());
  while (dynamics.time() < 0.25)
    dynamics.step();
  EXPECT_NEAR(dynamics.vertex_displacement(col.tip())[0], reference, 0.01 * reference);
  // Energy balance of the damped run: work in = stored + kinetic + dissipated.
  const EnergyReport e = dynamics.energies();
  EXPECT_NEAR(e.external_work, e.strain + e.kinetic + e.damping_dissipation,
              0.01 * e.external_work);
}

TEST(ExplicitDynamics, TurningFrameDeflectsAsTheStaticSolveWithTheSameBodyForces) {
  const meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  const FrameState spin{0.3, 20.0, 0.0, {0, 0, 0}};  // 20 rad/s, gravity off: a steady state
  StructureOptions o;
  LinerModel statics(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  statics.set_frame(spin);
  statics.solve_static();

  o.rayleigh_alpha = 400.0;
  LinerModel dynamics(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  dynamics.set_frame(spin);
  dynamics.set_time_step(0.9 * dynamics.critical_time_step());
  while (dynamics.time() < 0.08)
    dynamics.step();
  double worst = 0, scale = 0;
  for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vector3 a = statics.vertex_displacement(v), b = dynamics.vertex_displacement(v);
    for (int d = 0; d < 3; ++d) {
      worst = std::max(worst, std::abs(a[d] - b[d]));
      scale = std::max(scale, std::abs(a[d]));
    }
  }
  ASSERT_GT(scale, 1e-6);
  EXPECT_LT(worst, 0.01 * scale);
}

TEST(ExplicitDynamics, TimeStepAboveTheStableOneIsAnErrorWithTheStableValue) {
  Column col;
  StructureOptions o;
  o.axial = AxialConstraint::free;
  LinerModel model(col.mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  const double critical = model.critical_time_step();
  try {
    model.set_time_step(1.01 * o.time_step_safety * critical);
    FAIL() << "no error";
  } catch (const TimeStepError& e) {
    EXPECT_NEAR(e.stable(), o.time_step_safety * critical, 1e-15);
    EXPECT_NE(std::string(e.what()).find("stable step"), std::string::npos);
  }
  // Adding contact stiffness shortens the step.
  EXPECT_LT(model.critical_time_step(1e8), critical);
  // The bound is rigorous: at exactly the critical step (safety 1) a vibrating column stays bounded.
  StructureOptions o1 = o;
  o1.time_step_safety = 1.0;
  LinerModel m(col.mesh, all(mat007_rubber(1.5e6)), o1, MPI_COMM_WORLD);
  m.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  m.set_velocity([](const Vector3& X) {
    return Vector3{0.01 * std::sin(40 * X[0] + 17 * X[1]) * X[2], 0, 0};
  });
  m.set_time_step(critical);
  const double e0 = m.energies().kinetic;
  for (int s = 0; s < 3000; ++s)
    m.step();
  const EnergyReport e = m.energies();
  EXPECT_LT(e.kinetic + e.strain, 1.1 * e0);
}

TEST(ExplicitDynamics, NodeWiseIronsBoundIsRigorousOnADistortedColumn) {
  // Cells of unequal size give unequal lambda_e; the node-wise bound max_i C_i / m_i must still
  // hold the largest mode: at exactly the critical step (safety 1) the column stays bounded.
  const meshes::HexMesh mesh = block_mesh(
      0.1, 0.1, 0.2, 3, 3, 6, 0.35,
      testing::BlockBoundaries{LinerBoundary::contact_surface, LinerBoundary::contact_surface,
                               LinerBoundary::contact_surface, LinerBoundary::contact_surface,
                               LinerBoundary::bolted_face, LinerBoundary::contact_surface});
  StructureOptions o;
  o.axial = AxialConstraint::free;
  o.time_step_safety = 1.0;
  LinerModel m(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  m.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  // Rough initial velocity: every node against its neighbours, so the highest modes are in it.
  m.set_velocity([](const Vector3& X) {
    const double s = std::sin(311 * X[0] + 173 * X[1] + 97 * X[2]);
    return Vector3{0.01 * s, -0.01 * s, 0.005 * s};
  });
  m.set_time_step(m.critical_time_step());
  const double e0 = m.energies().kinetic;
  for (int s = 0; s < 3000; ++s)
    m.step();
  const EnergyReport e = m.energies();
  EXPECT_LT(e.kinetic + e.strain, 1.1 * e0);
}

TEST(ExplicitDynamics, ContactSurfaceMassScalingMakesTheStepStableWithTheContactDashpot) {
  Column col;
  StructureOptions o;
  o.axial = AxialConstraint::free;
  LinerModel model(col.mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  const double k = 8e5, c = 120;
  const double with_spring = model.critical_time_step(k),
               with_dashpot = model.critical_time_step(k, c);
  EXPECT_LT(with_dashpot, with_spring);
  // A step between the contact-loaded one and the cells' own: the surface needs mass.
  const double dt =
      0.5 * (o.time_step_safety * with_dashpot + o.time_step_safety * model.critical_time_step());
  EXPECT_THROW(model.set_time_step(dt, k, c), TimeStepError);
  const double needed = model.contact_surface_mass_needed(dt, k, c), before = model.mass();
  ASSERT_TRUE(std::isfinite(needed));
  EXPECT_GT(needed, 0);
  EXPECT_EQ(model.contact_surface_mass_needed(0.5 * o.time_step_safety * with_dashpot, k, c), 0.0);
  const double added = model.scale_contact_surface_mass(dt, k, c);
  EXPECT_NEAR(added, needed, 1e-12 * needed);
  EXPECT_NEAR(model.mass(), before + added, 1e-12 * before);
  EXPECT_NEAR(model.added_mass(), added, 0.0);
  EXPECT_GE(o.time_step_safety * model.critical_time_step(k, c), dt * (1 - 1e-12));
  EXPECT_NO_THROW(model.set_time_step(dt, k, c));
  EXPECT_NEAR(model.contact_surface_mass_needed(dt, k, c), 0.0, 1e-15 * before);
  // Above what the cells inside allow no surface mass will do; after the first step the masses
  // are fixed.
  EXPECT_TRUE(
      std::isinf(model.contact_surface_mass_needed(1.01 * model.critical_time_step(), k, c)));
  model.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  model.step();
  EXPECT_THROW(model.scale_contact_surface_mass(dt, k, c), std::logic_error);
}

// ---- The periodic slice and the step at the current state ----------------------------------------

/// The vertex pairs (front, back) of a liner slice's two axial faces with equal (x, y).
std::vector<std::pair<std::uint32_t, std::uint32_t>> axial_twins(const meshes::HexMesh& mesh,
                                                                 double length) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> twins;
  for (std::uint32_t a = 0; a < mesh.vertices.size(); ++a) {
    if (std::abs(mesh.vertices[a][2]) > 1e-12)
      continue;
    for (std::uint32_t b = 0; b < mesh.vertices.size(); ++b)
      if (std::abs(mesh.vertices[b][2] - length) < 1e-12 &&
          std::hypot(mesh.vertices[b][0] - mesh.vertices[a][0],
                     mesh.vertices[b][1] - mesh.vertices[a][1]) < 1e-12)
        twins.emplace_back(a, b);
  }
  return twins;
}

/// The plane-strain (a) and periodic (b) slices' vertex displacements: the largest of a over
/// 1e-5 m, and their largest difference within `relative` of it (recorded).
void expect_same_displacements(const std::vector<Vector3>& a,
                               const std::vector<Vector3>& b,
                               double relative) {
  double largest = 0, worst = 0;
  for (std::size_t v = 0; v < a.size(); ++v)
    for (int d = 0; d < 3; ++d) {
      largest = std::max(largest, std::abs(a[v][d]));
      worst = std::max(worst, std::abs(b[v][d] - a[v][d]));
    }
  ASSERT_GT(largest, 1e-5);
  EXPECT_LT(worst, relative * largest);
  ::testing::Test::RecordProperty("largest_difference_relative", std::to_string(worst / largest));
}

TEST(ExplicitDynamics, PeriodicSliceMovesItsEndsAsOneAndKeepsItsEnergy) {
  const double length = 0.06;
  const meshes::HexMesh mesh = coarse_liner(0.03, length, 3);
  StructureOptions o;
  o.axial = AxialConstraint::periodic;
  LinerModel model(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  model.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  // Free vibration from a velocity that varies along the axis (the ties overwrite its back-face
  // values with the front face's).
  model.set_velocity([](const Vector3& X) {
    const double s = std::sin(30 * X[2] + 7 * X[0]);
    return Vector3{0.2 * s, -0.1 * s, 0.05 * std::cos(60 * X[2])};
  });
  model.set_time_step(0.9 * model.critical_time_step());
  const auto twins = axial_twins(mesh, length);
  ASSERT_GT(twins.size(), 20u);
  const EnergyReport start = model.energies();
  const double e0 = start.kinetic + start.strain;
  ASSERT_GT(e0, 0);
  double worst = 0, largest_end_motion = 0;
  for (int s = 1; s <= 3000; ++s) {
    model.step();
    if (s % 300 != 0)
      continue;
    for (const auto& [front, back] : twins) {
      const Vector3 a = model.vertex_displacement(front), b = model.vertex_displacement(back);
      for (int d = 0; d < 3; ++d)
        ASSERT_EQ(a[d], b[d]) << "step " << s << ", vertices " << front << " and " << back;
      largest_end_motion = std::max(largest_end_motion, std::hypot(a[0], a[1], a[2]));
    }
    // Undamped and unloaded: kinetic + strain energy stays, to the scheme's error (its measure of
    // the kinetic energy at v^n oscillates by about 1.4% for this rough field at 0.9 of the critical
    // step); a tie that lost or made force would drift.
    const EnergyReport e = model.energies();
    worst = std::max(worst, std::abs(e.kinetic + e.strain - e0) / e0);
  }
  EXPECT_GT(largest_end_motion, 1e-5);  // the ends do move: the ties are not a clamp
  EXPECT_LT(worst, 2e-2);
  RecordProperty("largest_end_displacement_m", std::to_string(largest_end_motion));
  RecordProperty("max_relative_energy_error", std::to_string(worst));
}

TEST(ExplicitDynamics, PeriodicSliceUnderAnAxiallyUniformLoadIsThePlaneStrainSlice) {
  // Loads and motion the same at every z, in the x-y plane: by symmetry u_z = 0 everywhere, so the
  // tied slice must move as the plane-strain one (each tied pair as one node of both masses and
  // both forces), to round-off.
  const double length = 0.05;
  const meshes::HexMesh mesh = coarse_liner(0.03, length, 2);
  std::vector<Vector3> u[2];
  for (int periodic = 0; periodic < 2; ++periodic) {
    StructureOptions o;
    o.axial = periodic ? AxialConstraint::periodic : AxialConstraint::plane_strain;
    LinerModel model(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
    model.set_frame(FrameState{0.3, 2.7, 0, {0, -9.81, 0}});
    model.set_velocity([](const Vector3& X) {
      return Vector3{0.3 * std::sin(9 * X[1]), -0.2 * std::cos(7 * X[0]), 0};
    });
    std::vector<double> forces(3 * model.contact_surface().mesh_vertex.size(), 0.0);
    for (std::size_t i = 0; i < model.contact_surface().mesh_vertex.size(); ++i) {
      const Vector3& X = model.contact_surface().reference_position[i];
      forces[3 * i] =
          20 * std::cos(5 * X[1]);  // a vertex at either end carries half a layer's load
      forces[3 * i + 1] = -15 * std::sin(3 * X[0]);
      if (std::abs(X[2]) < 1e-12 || std::abs(X[2] - length) < 1e-12) {
        forces[3 * i] *= 0.5;
        forces[3 * i + 1] *= 0.5;
      }
    }
    model.set_surface_forces(forces);
    model.set_time_step(2e-6);
    for (int s = 0; s < 1500; ++s)
      model.step();
    for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v)
      u[periodic].push_back(model.vertex_displacement(v));
  }
  expect_same_displacements(u[0], u[1], 1e-9);
}

TEST(ExplicitDynamics, PeriodicSliceNeedsAxialFacesThatMatch) {
  meshes::HexMesh mesh = coarse_liner(0.03, 0.05);
  StructureOptions o;
  o.axial = AxialConstraint::periodic;
  for (auto& x : mesh.vertices)
    if (std::abs(x[2] - 0.05) < 1e-12 && x[1] > 0.3) {
      x[0] += 1e-4;  // one node of the back face off its twin
      break;
    }
  try {
    LinerModel model(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
    FAIL() << "a periodic slice whose faces do not match";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("match node for node"), std::string::npos) << e.what();
  }
}

TEST(Statics, PeriodicSliceUnderAnAxiallyUniformLoadIsThePlaneStrainSlice) {
  // The static solve with the ties as constraints: under loads the same at every z the periodic
  // slice has u_z = 0 by symmetry, the plane-strain slice's answer; under a load at one end only
  // its two ends still move alike.
  const double length = 0.05;
  const meshes::HexMesh mesh = coarse_liner(0.03, length, 2);
  auto loads = [&](const LinerModel& model, bool one_end) {
    std::vector<double> f(3 * model.contact_surface().mesh_vertex.size(), 0.0);
    for (std::size_t i = 0; i < model.contact_surface().mesh_vertex.size(); ++i) {
      const Vector3& X = model.contact_surface().reference_position[i];
      const bool end = std::abs(X[2]) < 1e-12 || std::abs(X[2] - length) < 1e-12;
      const double share = one_end ? (std::abs(X[2]) < 1e-12 ? 1.0 : 0.0) : (end ? 0.5 : 1.0);
      f[3 * i] = share * 40 * std::cos(5 * X[1]);
      f[3 * i + 1] = -share * 30 * std::sin(3 * X[0]);
    }
    return f;
  };
  std::vector<Vector3> u[2];
  for (int periodic = 0; periodic < 2; ++periodic) {
    StructureOptions o;
    o.axial = periodic ? AxialConstraint::periodic : AxialConstraint::plane_strain;
    o.linear_solver = LinearSolverKind::direct;
    LinerModel model(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
    model.set_frame(FrameState{0.3, 2.7, 0, {0, -9.81, 0}});
    model.set_surface_forces(loads(model, false));
    ASSERT_TRUE(model.solve_static().converged);
    for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v)
      u[periodic].push_back(model.vertex_displacement(v));
    if (periodic) {
      model.set_surface_forces(loads(model, true));
      ASSERT_TRUE(model.solve_static().converged);
      double end_motion = 0;
      for (const auto& [front, back] : axial_twins(mesh, length)) {
        const Vector3 a = model.vertex_displacement(front), b = model.vertex_displacement(back);
        for (int d = 0; d < 3; ++d)
          EXPECT_EQ(a[d], b[d]) << "vertices " << front << " and " << back;
        end_motion = std::max(end_motion, std::hypot(a[0], a[1], a[2]));
      }
      EXPECT_GT(end_motion, 1e-5);
    }
  }
  expect_same_displacements(u[0], u[1], 1e-8);
}

TEST(ExplicitDynamics, StepMarginFollowsTheRubbersCompressionAndIgnoresRotation) {
  const meshes::HexMesh mesh = block_mesh(0.1, 0.1, 0.2, 2, 2, 4);
  StructureOptions o;
  o.axial = AxialConstraint::free;
  o.dirichlet = {{LinerBoundary::axial_back, 4u}};  // u_z = 0 at z = 0: rotation about z is free
  LinerModel model(mesh, all(mat007_rubber(1.5e6)), o, MPI_COMM_WORLD);
  const double k = 8e5, c = 120, reference = model.critical_time_step(k, c);
  const StepMargin at_rest = model.step_margin(k, c);
  EXPECT_NEAR(at_rest.critical_time_step, reference, 1e-12 * reference);
  EXPECT_EQ(at_rest.strained_cells, 0u);
  // A rigid rotation by 40 degrees about z strains nothing: the step is the reference one.
  const double a = 40 * 3.14159265358979323846 / 180;
  model.set_displacement([&](const Vector3& X) {
    return Vector3{std::cos(a) * X[0] - std::sin(a) * X[1] - X[0],
                   std::sin(a) * X[0] + std::cos(a) * X[1] - X[1], 0};
  });
  const StepMargin rotated = model.step_margin(k, c);
  EXPECT_EQ(rotated.strained_cells, 0u);
  EXPECT_NEAR(rotated.critical_time_step, reference, 1e-12 * reference);
  // Volumetric compression stiffens Blatz-Ko rubber as about J^(-2 beta - 1) (beta = 6.3 for
  // nu = 0.463): the stable step shrinks, more the more it is compressed.
  double previous = reference;
  for (double J : {0.95, 0.85, 0.75}) {
    const double s = std::cbrt(J) - 1;
    model.set_displacement([&](const Vector3& X) { return Vector3{s * X[0], s * X[1], s * X[2]}; });
    const StepMargin m = model.step_margin(k, c);
    EXPECT_EQ(m.strained_cells, model.cell_count()) << "J = " << J;
    EXPECT_LT(m.critical_time_step, previous) << "J = " << J;
    EXPECT_GT(m.largest_stiffening, 1.0) << "J = " << J;
    previous = m.critical_time_step;
  }
  // At J = 0.75 the cells are many times stiffer than at rest: the reference step would be
  // unstable there.
  EXPECT_LT(previous, 0.6 * reference);
  RecordProperty("step_ratio_at_J_0_75", std::to_string(previous / reference));
}

// ---- Sensors, section force, reaction -----------------------------------------------------------

TEST(Measures, SectionForceAndBoltedReactionCarryTheLoadOnALifter) {
  meshes::LinerProfile profile;
  const meshes::HexMesh mesh = coarse_liner(0.02, 0.05);
  LinerModel model(mesh, all(mat007_rubber(1.5e6)), StructureOptions{}, MPI_COMM_WORLD);
  model.set_frame(FrameState{0, 0, 0, {0, 0, 0}});
  const unsigned k = 3;
  const unsigned sensor =
      model.add_lifter_sensor(lifter_sensor_definition(profile, k, 0.025, 0.02));
  // A uniform pressure of 20 kPa on lifter k's leading faces (side and chamfer).
  const auto forces = traction_forces(
      mesh, model.contact_surface(),
      [&](const meshes::BoundaryFace& f) {
        return f.lifter == static_cast<int>(k) &&
               (f.part == static_cast<int>(meshes::SurfacePart::leading_side) ||
                f.part == static_cast<int>(meshes::SurfacePart::leading_chamfer));
      },
      [](const Vector3&, const Vector3& n) {
        return Vector3{-2e4 * n[0], -2e4 * n[1], -2e4 * n[2]};
      });
  const Vector3 load = total_force(forces);
  ASSERT_GT(std::hypot(load[0], load[1]), 10.0);
  model.set_surface_forces(forces);
  model.solve_static();
  const LifterSensorReading r = model.read_lifter_sensor(sensor);
  const LifterSensorDefinition def = lifter_sensor_definition(profile, k, 0.025, 0.02);
  // Pushed on its leading face, the lifter bends backwards (against the rotation).
  EXPECT_LT(r.deflection, 0);
  const double load_t = load[0] * def.tangential[0] + load[1] * def.tangential[1];
  EXPECT_LT(load_t, 0);
  // The section behind the lifter carries most of the tangential load; the rest goes sideways
  // through the plate beside the footprint.
  EXPECT_LT(r.section_tangential, 0);
  EXPECT_GT(r.section_tangential / load_t, 0.3);
  EXPECT_LT(r.section_tangential / load_t, 1.2);
  // The bolted face carries all of it (plane strain holds u_z only).
  const Vector3 reaction = model.bolted_face_reaction();
  for (int d = 0; d < 2; ++d)
    EXPECT_NEAR(reaction[d], load[d], 1e-6 * std::hypot(load[0], load[1]));
}

// ---- Point probes and stress maxima -------------------------------------------------------------

class UniaxialProbes : public ::testing::TestWithParam<ElementFormulation> {};

TEST_P(UniaxialProbes, UniaxialStretchReadsTheGaugeStrainsAndTheClosedFormCauchyStress) {
  const double L = 1.0, W = 0.5, H = 0.4, mu = 1.5e6, f = 1.0, nu = 0.463;
  const meshes::HexMesh mesh = block_mesh(L, W, H, 3, 2, 2, 0.15);
  StructureOptions o = roller_options();
  o.element = GetParam();
  LinerModel model(mesh, all(rubber(f, nu)), o, MPI_COMM_WORLD);
  const Vector3 at{0.37, 0.21,
                   0.13};  // inside a distorted cell: F comes from its own trilinear map
  const unsigned along = model.add_point_probe({at, {1, 0, 0}});
  const unsigned across = model.add_point_probe({at, {0, 2, 0}});  // normalised by the model
  const unsigned diagonal = model.add_point_probe({at, {1, 1, 0}});
  for (double lambda : {1.3, 0.8}) {
    const double t = std::pow(lambda, -nu);
    model.set_displacement(uniaxial_field(lambda, t));
    // The Cauchy stress of uniaxial stress: sigma_xx = P lambda / J with J = lambda t^2, the rest 0.
    const double sigma = uniaxial_nominal_stress(mu, f, nu, lambda) / (t * t);
    const PointProbeReading x = model.read_point_probe(along), y = model.read_point_probe(across),
                            d = model.read_point_probe(diagonal);
    EXPECT_NEAR(x.strain, lambda - 1, 1e-12) << "lambda " << lambda;
    EXPECT_NEAR(y.strain, t - 1, 1e-12);
    EXPECT_NEAR(d.strain, std::sqrt(0.5 * (lambda * lambda + t * t)) - 1, 1e-12);
    for (const PointProbeReading& r : {x, y, d}) {
      EXPECT_NEAR(r.von_mises, std::abs(sigma), 1e-9 * std::abs(sigma));
      EXPECT_NEAR(r.pressure, -sigma / 3, 1e-9 * std::abs(sigma));
      EXPECT_NEAR(r.displacement[0], (lambda - 1) * at[0], 1e-12);
      EXPECT_NEAR(r.displacement[1], (t - 1) * at[1], 1e-12);
      EXPECT_NEAR(r.displacement[2], (t - 1) * at[2], 1e-12);
    }
    // The same cell average as the stress summary (and the VTU output).
    EXPECT_NEAR(x.von_mises, model.stress_summary().max_von_mises, 1e-9 * std::abs(sigma));
  }
}

INSTANTIATE_TEST_SUITE_P(Formulations,
                         UniaxialProbes,
                         ::testing::Values(ElementFormulation::mean_dilatation,
                                           ElementFormulation::full_integration));

TEST(PointProbes, NonUniformFieldIsReadAtThePointItself) {
  // u_x = a X Y is trilinear, so the box cells interpolate it exactly: F at the point, not a cell
  // average, gives the gauge strains a Y (along x) and sqrt(1 + a^2 X^2) - 1 (along y).
  const meshes::HexMesh mesh = block_mesh(1.0, 0.5, 0.4, 3, 2, 2);
  LinerModel model(mesh, all(rubber(1.0, 0.463)), roller_options(), MPI_COMM_WORLD);
  const double a = 0.1;
  const Vector3 at{0.37, 0.21, 0.13};
  const unsigned along = model.add_point_probe({at, {1, 0, 0}}),
                 across = model.add_point_probe({at, {0, 1, 0}});
  model.set_displacement([a](const Vector3& X) { return Vector3{a * X[0] * X[1], 0, 0}; });
  const PointProbeReading x = model.read_point_probe(along), y = model.read_point_probe(across);
  EXPECT_NEAR(x.strain, a * at[1], 1e-12);
  EXPECT_NEAR(y.strain, std::sqrt(1 + a * a * at[0] * at[0]) - 1, 1e-12);
  EXPECT_NEAR(x.displacement[0], a * at[0] * at[1], 1e-12);
}

/// The message of the std::invalid_argument that adding the probe throws, or "no error".
std::string probe_error(LinerModel& model, const PointProbeDefinition& definition) {
  try {
    model.add_point_probe(definition);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(PointProbes, PointOutsideTheRubberOrInSteelOrWithoutDirectionIsAnError) {
  // A 1 x 0.5 x 0.4 block of 0.25 m cells whose half x > 0.5 is a steel insert.
  meshes::HexMesh mesh = block_mesh(1.0, 0.5, 0.4, 4, 2, 2);
  for (std::size_t c = 0; c < mesh.cells.size(); ++c)
    if (mesh.vertices[mesh.cells[c][0]][0] >= 0.5 - 1e-12)
      mesh.cell_material[c] = meshes::LinerMaterial::steel;
  LinerModel model(mesh, all(rubber(1.0, 0.463)), roller_options(), MPI_COMM_WORLD);
  const std::string outside = probe_error(model, {{1.5, 0.2, 0.1}, {1, 0, 0}});
  EXPECT_NE(outside.find("(1.5, 0.2, 0.1) is outside the rubber"), std::string::npos) << outside;
  const std::string steel = probe_error(model, {{0.75, 0.2, 0.1}, {1, 0, 0}});
  EXPECT_NE(steel.find("outside the rubber"), std::string::npos) << steel;
  EXPECT_NE(steel.find("steel"), std::string::npos) << steel;
  const std::string zero = probe_error(model, {{0.25, 0.2, 0.1}, {0, 0, 0}});
  EXPECT_NE(zero.find("direction"), std::string::npos) << zero;
  // The tolerance is about 1e-9 of a cell: 4e-12 of a cell outside the corner is in, 4e-7 is out.
  EXPECT_EQ(probe_error(model, {{-1e-12, 0.0, 0.0}, {1, 0, 0}}), "no error");
  EXPECT_NE(probe_error(model, {{-1e-7, 0.0, 0.0}, {1, 0, 0}}).find("outside the rubber"),
            std::string::npos);
  // On the rubber-steel interface the rubber cell holds the point.
  EXPECT_EQ(probe_error(model, {{0.5, 0.2, 0.1}, {0, 1, 0}}), "no error");
  EXPECT_THROW(model.read_point_probe(99), std::out_of_range);
}

TEST(StressMaxima, TheLargestSampleIsKeptUntilReset) {
  const meshes::HexMesh mesh = block_mesh(1.0, 0.5, 0.4, 3, 2, 2, 0.15);
  LinerModel model(mesh, all(rubber(1.0, 0.463)), roller_options(), MPI_COMM_WORLD);
  EXPECT_EQ(model.stress_maxima().max_von_mises, 0.0);  // never updated
  // A non-uniform stretch, so that one cell holds the largest stress.
  const auto stretch = [](double a) {
    return [a](const Vector3& X) { return Vector3{a * X[0] * X[0], 0, 0}; };
  };
  model.set_displacement(stretch(0.2));
  const StressSummary loaded = model.stress_summary();
  ASSERT_GT(loaded.max_von_mises, 1e4);
  model.update_stress_maxima();
  model.set_displacement(stretch(0.1));
  model.update_stress_maxima();
  model.set_displacement([](const Vector3&) { return Vector3{0, 0, 0}; });
  model.update_stress_maxima();
  const StressSummary kept = model.stress_maxima();
  EXPECT_DOUBLE_EQ(kept.max_von_mises, loaded.max_von_mises);
  for (int d = 0; d < 3; ++d)
    EXPECT_DOUBLE_EQ(kept.max_von_mises_at[d], loaded.max_von_mises_at[d]);
  EXPECT_LT(model.stress_summary().max_von_mises, 1e-6);  // the state itself is unloaded

  // The VTU frame carries the tracked maxima as cell fields.
  const std::string directory = tumbler::test::test_file("frames");
  const std::string record = model.write_vtu(directory, "liner", 0);
  std::ifstream file(directory + "/" + std::filesystem::path(record).filename().string());
  ASSERT_TRUE(file) << record;
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find("\"max_von_mises\""), std::string::npos);
  EXPECT_NE(text.str().find("\"max_abs_pressure\""), std::string::npos);

  model.reset_stress_maxima();
  model.update_stress_maxima();
  EXPECT_LT(model.stress_maxima().max_von_mises, 1e-6);
}

TEST(BadInput, MaterialAndMeshErrorsNameTheParameter) {
  const meshes::HexMesh mesh = block_mesh(1, 1, 1, 1, 1, 1);
  MaterialParameters bad = rubber(1.0, 0.5);
  try {
    LinerModel model(mesh, all(bad), StructureOptions{}, MPI_COMM_WORLD);
    FAIL();
  } catch (const MaterialError& e) {
    EXPECT_EQ(e.parameter(), "Rubber/Poisson's ratio");
  }
  // A liner held nowhere floats free: an error naming the bolted face.
  StructureOptions floating;
  floating.dirichlet = {{LinerBoundary::axial_front, 0u}};
  EXPECT_THROW(LinerModel(mesh, all(rubber(1, 0.463)), floating, MPI_COMM_WORLD),
               std::invalid_argument);
  meshes::HexMesh wrong = mesh;
  wrong.cell_material[0] = static_cast<meshes::LinerMaterial>(7);
  EXPECT_THROW(LinerModel(wrong, all(rubber(1, 0.463)), StructureOptions{}, MPI_COMM_WORLD),
               std::invalid_argument);
  StructureOptions o;
  o.time_step_safety = 1.5;
  EXPECT_THROW(LinerModel(mesh, all(rubber(1, 0.463)), o, MPI_COMM_WORLD), std::invalid_argument);
  meshes::LinerProfile p;
  EXPECT_THROW(lifter_sensor_definition(p, 12, 0, 0.02), std::invalid_argument);
  EXPECT_THROW(lifter_sensor_definition(p, 0, 0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace tumbler::structure
