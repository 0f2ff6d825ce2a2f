#pragma once
/// @file explicit_liner_test_fields.h
/// The explicit liner tests' materials, states, loads and comparison.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "block_mesh.h"
#include "tumbler/structure/explicit/explicit_liner.h"

namespace tumbler::structure::testing {

inline std::array<MaterialParameters, 3> pilot_materials() {
  return {mat007_rubber(1.5e6), mat007_rubber(1.8e6), steel()};
}

inline double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

/// |a - b| within `relative` of the largest |a| (which must exceed `floor`), recorded.
inline void expect_close(const std::vector<double>& a,
                         const std::vector<double>& b,
                         double relative,
                         double floor,
                         const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  const double largest = max_abs(a);
  ASSERT_GT(largest, floor) << what;
  EXPECT_LE(worst, relative * largest) << what << ": largest " << largest << ", worst " << worst;
  std::ostringstream ratio;
  ratio << std::scientific << worst / largest;
  ::testing::Test::RecordProperty(std::string(what) + "_relative_difference", ratio.str());
}

/// A smooth displacement of a few per cent strain with a rougher part, and a velocity field.
inline Vector3 test_displacement(const Vector3& X) {
  const double s = std::sin(40 * X[0] + 17 * X[1] + 90 * X[2]);
  return {2e-3 * s + 1e-3 * X[1], -1.5e-3 * std::cos(31 * X[1] - 11 * X[2]), 8e-4 * s * s};
}
inline Vector3 test_velocity(const Vector3& X) {
  return {0.1 * std::cos(23 * X[1]), -0.05 * std::sin(19 * X[0] + 40 * X[2]), 0.02};
}

/// Surface forces that vary from vertex to vertex (a few newtons).
inline std::vector<double> test_surface_forces(const ContactSurface& s) {
  std::vector<double> f(3 * s.vertex_count());
  for (std::size_t i = 0; i < s.vertex_count(); ++i) {
    const Vector3& X = s.reference_position[i];
    f[3 * i] = 5.0 * std::sin(50 * X[0] + 3 * X[2]);
    f[3 * i + 1] = -4.0 * std::cos(45 * X[1]);
    f[3 * i + 2] = 1.0 * std::sin(70 * X[2]);
  }
  return f;
}

}  // namespace tumbler::structure::testing
