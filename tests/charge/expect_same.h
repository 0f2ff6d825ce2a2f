#pragma once
// Bit-for-bit comparison of vector arrays, for the tests of runs that must repeat exactly
// (restored checkpoints).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tumbler/charge/vec3.h"

namespace tumbler::charge::test {

/// Every component of a the same bits as b's; the first that differs is named with `what`.
inline void expect_same_vectors(const std::vector<Vec3>& a,
                                const std::vector<Vec3>& b,
                                const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].x, b[i].x) << what << " " << i;
    ASSERT_EQ(a[i].y, b[i].y) << what << " " << i;
    ASSERT_EQ(a[i].z, b[i].z) << what << " " << i;
  }
}

}  // namespace tumbler::charge::test
