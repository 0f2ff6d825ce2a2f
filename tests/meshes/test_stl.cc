// Tests of STL input and output.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_work_dir.h"
#include "text_mutations.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::meshes {
namespace {

std::string temp_path(const std::string& name) {
  return tumbler::test::test_file(name);
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void put_f32(std::string& s, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(s, u);
}

/// Binary STL by hand: 80-byte header (here starting with "solid", as many exporters write),
/// little-endian facet count, and per facet a normal, three corners and a 2-byte attribute.
std::string binary_stl(const std::vector<std::array<std::array<float, 3>, 3>>& facets,
                       std::uint32_t announced) {
  std::string s = "solid written by the test";
  s.resize(80, ' ');
  put_u32(s, announced);
  for (const auto& f : facets) {
    for (int i = 0; i < 3; ++i)
      put_f32(s, 0.0f);
    for (const auto& c : f) {
      for (float x : c)
        put_f32(s, x);
    }
    s.push_back('\0');
    s.push_back('\0');
  }
  return s;
}

/// Runs read_stl and returns the error message (empty if it did not throw).
std::string read_error(const std::string& path) {
  try {
    read_stl(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

// Round trip of the extruded liner: the ASCII file lists every corner per facet; merging must
// recover exactly the shared vertices (the mesh has no coincident vertices), and with 17-digit
// coordinates every triangle's corners come back bit for bit, in the same order.
TEST(Stl, AsciiRoundTrip) {
  const SurfaceMesh m = extrude_outline(make_outline(LinerProfile{}), 0.0, 0.5, 2);
  const std::string path = temp_path("roundtrip.stl");
  write_stl_ascii(m, path);
  const SurfaceMesh r = read_stl(path);
  ASSERT_EQ(r.vertex_count(), m.vertex_count());
  ASSERT_EQ(r.triangle_count(), m.triangle_count());
  ASSERT_EQ(r.triangle_tag.size(), r.triangle_count());
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(r.vertices[r.triangles[t][k]], m.vertices[m.triangles[t][k]]) << t;
    }
  }
}

// Two triangles of the unit square share two corners: 6 listed corners merge into 4 vertices.
// The header begins with "solid", yet the size 84 + 50 * 2 marks the file as binary.
TEST(Stl, HandWrittenBinary) {
  const std::string path = temp_path("square.stl");
  write_file(
      path,
      binary_stl({{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}, {{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}}}, 2));
  const SurfaceMesh m = read_stl(path);
  ASSERT_EQ(m.vertex_count(), 4u);
  ASSERT_EQ(m.triangle_count(), 2u);
  EXPECT_EQ(m.vertices[m.triangles[1][2]], (std::array<double, 3>{0, 1, 0}));
  EXPECT_DOUBLE_EQ(triangle_area(m, 0) + triangle_area(m, 1), 1.0);
  EXPECT_EQ(m.triangle_tag, (std::vector<std::int32_t>{0, 0}));
}

// Corners within 1e-9 of the bounding-box diagonal (here sqrt(2)) are one vertex; 1e-6 apart
// they are distinct.
TEST(Stl, MergeTolerance) {
  const std::string path = temp_path("merge.stl");
  write_file(path,
             "solid a\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
             "   vertex 1 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n"
             "   vertex 1e-12 0 0\n   vertex 1 1 1e-12\n   vertex 0 1 0\n  endloop\n endfacet\n"
             "endsolid a\nsolid b\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
             "   vertex 1 1e-6 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid b\n");
  const SurfaceMesh m = read_stl(path);
  EXPECT_EQ(m.vertex_count(), 5u);
  EXPECT_EQ(m.triangle_tag, (std::vector<std::int32_t>{0, 0, 1}));  // solid index
}

// Error cases: each message names the file and the problem.
TEST(Stl, Errors) {
  const std::string missing = temp_path("does_not_exist.stl");
  std::string msg = read_error(missing);
  EXPECT_NE(msg.find(missing), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;

  // Header announces 5 facets, only 2 follow.
  const std::string truncated = temp_path("truncated.stl");
  write_file(
      truncated,
      binary_stl({{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}, {{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}}}, 5));
  msg = read_error(truncated);
  EXPECT_NE(msg.find(truncated), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  const std::string tiny = temp_path("tiny.stl");
  write_file(tiny, std::string(40, '\x01'));
  msg = read_error(tiny);
  EXPECT_NE(msg.find(tiny), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  const std::string empty = temp_path("empty.stl");
  write_file(empty, "solid nothing\nendsolid nothing\n");
  msg = read_error(empty);
  EXPECT_NE(msg.find(empty), std::string::npos) << msg;
  EXPECT_NE(msg.find("no facets"), std::string::npos) << msg;

  const std::string zero = temp_path("zero_facets.stl");
  write_file(zero, binary_stl({}, 0));
  EXPECT_NE(read_error(zero).find("no facets"), std::string::npos);

  const std::string degenerate = temp_path("degenerate.stl");
  write_file(degenerate,
             "solid d\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
             "   vertex 2 0 0\n  endloop\n endfacet\nendsolid d\n");
  msg = read_error(degenerate);
  EXPECT_NE(msg.find(degenerate), std::string::npos) << msg;
  EXPECT_NE(msg.find("degenerate"), std::string::npos) << msg;

  const std::string repeated = temp_path("repeated.stl");
  write_file(
      repeated,
      "solid d\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
      "   vertex 1 0 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n"
      "   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid d\n");
  EXPECT_NE(read_error(repeated).find("degenerate facet 1"), std::string::npos);

  const std::string cut = temp_path("cut.stl");
  write_file(cut, "solid c\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n");
  msg = read_error(cut);
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  const std::string garbled = temp_path("garbled.stl");
  write_file(garbled, "solid g\n facet normal 0 0 1\n  outer loop\n   vertex 0 zero 0\n");
  msg = read_error(garbled);
  EXPECT_NE(msg.find("line 4"), std::string::npos) << msg;

  EXPECT_THROW(write_stl_ascii(SurfaceMesh{}, temp_path("no_such_dir/x.stl")), std::runtime_error);
}

// The ASCII grammar word for word: every deviation is an error naming its line and what was
// expected there.
TEST(Stl, AsciiFollowsTheGrammar) {
  const std::string head = "solid s\n facet normal 0 0 1\n  outer loop\n";
  const std::string corners = "   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n";
  const std::string tail = "  endloop\n endfacet\nendsolid s\n";
  const std::string good = temp_path("good.stl");
  write_file(good, head + corners + tail);
  EXPECT_EQ(read_stl(good).triangles.size(), 1u);
  struct Bad {
    const char* name;
    std::string text, says;
  };
  const Bad bad[] = {
      {"no_endloop", head + corners + " endfacet\nendsolid s\n",
       "line 7: 'endfacet' where 'endloop'"},
      {"no_outer_loop", "solid s\n facet normal 0 0 1\n" + corners + tail,
       "line 3: 'vertex' where 'outer loop'"},
      {"no_endfacet", head + corners + "  endloop\nendsolid s\n",
       "line 8: 'endsolid' where 'endfacet'"},
      {"no_endsolid", head + corners + "  endloop\n endfacet\n", "truncated"},
      {"no_normal", "solid s\n facet 0 0 1\n  outer loop\n" + corners + tail,
       "line 2: 'facet' without 'normal'"},
      {"short_normal", "solid s\n facet normal 0 1\n  outer loop\n" + corners + tail, "line 2"},
      {"two_corners", head + "   vertex 0 0 0\n   vertex 1 0 0\n" + tail,
       "line 6: 'endloop' where 'vertex' (corner 3 of 3)"},
      {"four_corners", head + corners + "   vertex 1 1 0\n" + tail, "a fourth 'vertex'"},
      {"extra_word", head + "   vertex 0 0 0 7\n   vertex 1 0 0\n   vertex 0 1 0\n" + tail,
       "line 4: '7' after the three numbers of 'vertex'"},
      {"facet_after_endsolid", head + corners + tail + " facet normal 0 0 1\n",
       "line 10: 'facet' where 'solid'"},
      {"stray_word", head + corners + "  endloop\n endfacet\n banana\nendsolid s\n",
       "line 9: 'banana'"},
  };
  for (const Bad& b : bad) {
    const std::string path = temp_path(std::string(b.name) + ".stl");
    write_file(path, b.text);
    const std::string msg = read_error(path);
    EXPECT_NE(msg.find(path), std::string::npos) << b.name << ": " << msg;
    EXPECT_NE(msg.find(b.says), std::string::npos) << b.name << ": " << msg;
  }
}

// Every malformed variant of a well-formed ASCII file (tests/support/text_mutations.h), and the
// binary file cut at every byte: a clear error naming the file, or a valid mesh from a file
// where a number became another number or the solid's name changed. Nothing crashes.
TEST(Stl, MalformedVariantsAreRefusedOrReadValid) {
  const std::string good =
      "solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
      "   vertex 0 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n"
      "   vertex 1 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid s\n";
  auto check = [](const std::string& what, const std::string& path, int& errors, int& read,
                  bool may_be_valid) {
    try {
      const SurfaceMesh m = read_stl(path);
      ++read;
      EXPECT_TRUE(may_be_valid) << what << " was read as a valid mesh";
      for (const auto& t : m.triangles)
        for (std::uint32_t v : t)
          ASSERT_LT(v, m.vertex_count()) << what;
      for (const auto& x : m.vertices)
        for (double d : x)
          ASSERT_TRUE(std::isfinite(d)) << what;
    } catch (const std::runtime_error& e) {
      ++errors;
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << what << ": " << e.what();
    }
  };
  int errors = 0, read = 0;
  const std::string path = temp_path("fuzz.stl");
  for (const tumbler::test::Mutation& m : tumbler::test::text_mutations(good)) {
    write_file(path, m.text);
    const bool solid_name = (m.line == 1 || m.line == 16) && m.token == 2;
    check(m.what, path, errors, read, m.numeric || solid_name);
  }
  const std::string binary =
      binary_stl({{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}, {{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}}}, 2);
  for (std::size_t n = 0; n < binary.size(); ++n) {
    write_file(path, binary.substr(0, n));
    check("binary cut at byte " + std::to_string(n), path, errors, read, false);
  }
  std::printf("  %d variants refused, %d read as valid\n", errors, read);
}

}  // namespace
}  // namespace tumbler::meshes
