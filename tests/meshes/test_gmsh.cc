// Tests of Gmsh .msh input and output: round trip of a generated liner mesh, hand-written 4.1 and
// 2.2 files (node order conversion, orientation, physical groups), and the errors a user's file
// can cause.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry_test_util.h"
#include "test_work_dir.h"
#include "text_mutations.h"
#include "tumbler/meshes/gmsh_io.h"
#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/liner_hex_mesh.h"

namespace tumbler::meshes {
namespace {

using test::cross;
using test::dot;
using test::sub;
using test::V3;

std::string temp_path(const std::string& name) {
  return tumbler::test::test_file(name);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

/// The runtime_error message of read_gmsh (empty if it did not throw).
std::string read_error(const std::string& path) {
  try {
    read_gmsh(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

/// det of the three edges leaving lexicographic corner (i, j, k) along +i, +j, +k.
double det_at(const HexMesh& m, std::size_t c, int corner) {
  V3 e[3];
  for (int a = 0; a < 3; ++a) {
    e[a] =
        sub(m.vertices[m.cells[c][corner | (1 << a)]], m.vertices[m.cells[c][corner & ~(1 << a)]]);
  }
  return dot(cross(e[0], e[1]), e[2]);
}

// write_gmsh then read_gmsh gives back the vertices, the cells with the same vertex order, the
// materials and the faces with their boundary ids, in the same order, bit for bit.
TEST(Gmsh, RoundTripOfGeneratedMesh) {
  HexMeshControls c;
  c.steel = LifterSteel::insert;
  c.z1 = 0.025;
  LinerProfile p;
  p.lifter_corner_radius = 0.005;
  const HexMesh m = make_liner_hex_mesh(p, c);
  const std::string path = temp_path("roundtrip.msh");
  write_gmsh(m, path);
  EXPECT_FALSE(std::ifstream(path + ".partial").good());
  const HexMesh r = read_gmsh(path);
  EXPECT_EQ(r.vertices, m.vertices);
  EXPECT_EQ(r.cells, m.cells);
  EXPECT_EQ(r.cell_material, m.cell_material);
  ASSERT_EQ(r.faces.size(), m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    EXPECT_EQ(r.faces[f].vertices, m.faces[f].vertices) << f;
    EXPECT_EQ(r.faces[f].boundary, m.faces[f].boundary) << f;
    EXPECT_EQ(r.faces[f].part, -1);
    EXPECT_EQ(r.faces[f].lifter, -1);
  }
  ASSERT_EQ(r.cell_lifter.size(), r.cells.size());
  for (std::int32_t k : r.cell_lifter)
    EXPECT_EQ(k, -1);
}

// Two unit cubes side by side along x: nodes 1 + i + 3 j + 6 k at (i, j, k); Gmsh hexahedra
// walk the bottom counterclockwise (1 2 5 4) and then the top (7 8 11 10).
const char* const kNodes41 =
    "$Nodes\n1 12 1 12\n3 1 0 12\n1\n2\n3\n4\n5\n6\n7\n8\n9\n10\n11\n12\n"
    "0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n0 0 1\n1 0 1\n2 0 1\n0 1 1\n1 1 1\n2 1 1\n"
    "$EndNodes\n";

const std::string kTwoHexes41 = std::string(
                                    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                                    "$PhysicalNames\n6\n"
                                    "2 11 \"bolted_face\"\n2 12 \"Contact_Surface\"\n"
                                    "2 13 \"axial_front\"\n2 14 \"axial_back\"\n"
                                    "3 1 \"lifter\"\n3 2 \"PLATE\"\n"
                                    "$EndPhysicalNames\n"
                                    "$Entities\n0 0 4 2\n"
                                    "1 0 0 0 2 0 1 1 11 0\n"
                                    "2 0 1 0 2 1 1 1 12 0\n"
                                    "3 0 0 0 2 1 0 1 13 0\n"
                                    "4 0 0 1 2 1 1 1 14 0\n"
                                    "1 0 0 0 1 1 1 1 1 0\n"
                                    "2 1 0 0 2 1 1 1 2 0\n"
                                    "$EndEntities\n") +
                                kNodes41 +
                                "$Elements\n6 12 1 12\n"
                                "3 1 5 1\n1 1 2 5 4 7 8 11 10\n"
                                "3 2 5 1\n2 2 3 6 5 8 9 12 11\n"
                                "2 1 3 2\n3 1 2 8 7\n4 2 3 9 8\n"
                                "2 2 3 4\n5 4 5 11 10\n6 5 6 12 11\n7 1 4 10 7\n8 3 6 12 9\n"
                                "2 3 3 2\n9 1 2 5 4\n10 2 3 6 5\n"
                                "2 4 3 2\n11 7 8 11 10\n12 8 9 12 11\n"
                                "$EndElements\n";

/// Checks the two-cube mesh as read from either format. A cell that was mirrored may start its
/// lexicographic order elsewhere; then only its vertex set and orientation are checked.
void expect_two_hexes(const HexMesh& m, bool second_mirrored) {
  ASSERT_EQ(m.vertex_count(), 12u);
  ASSERT_EQ(m.cell_count(), 2u);
  for (std::uint32_t v = 0; v < 12; ++v)
    EXPECT_EQ(m.vertices[v], (V3{double(v % 3), double(v / 3 % 2), double(v / 6)}));
  // Lexicographic: i along x, j along y, k along z.
  EXPECT_EQ(m.cells[0], (std::array<std::uint32_t, 8>{0, 1, 3, 4, 6, 7, 9, 10}));
  const std::array<std::uint32_t, 8> second{1, 2, 4, 5, 7, 8, 10, 11};
  if (second_mirrored) {
    auto sorted = m.cells[1];
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, second);
    EXPECT_NE(m.cells[1], second);
  } else {
    EXPECT_EQ(m.cells[1], second);
  }
  EXPECT_EQ(m.cell_material[0], LinerMaterial::lifter);
  EXPECT_EQ(m.cell_material[1], LinerMaterial::plate);
  for (std::size_t c = 0; c < 2; ++c) {
    for (int corner = 0; corner < 8; ++corner)
      EXPECT_GT(det_at(m, c, corner), 0) << "cell " << c << " corner " << corner;
  }
  ASSERT_EQ(m.faces.size(), 10u);
  std::map<LinerBoundary, int> count;
  for (const BoundaryFace& f : m.faces) {
    ++count[f.boundary];
    EXPECT_EQ(f.part, -1);
    EXPECT_EQ(f.lifter, -1);
    // Outward: away from the centre of the two cubes' cell it bounds.
    const V3& x0 = m.vertices[f.vertices[0]];
    const V3 n = cross(sub(m.vertices[f.vertices[1]], x0), sub(m.vertices[f.vertices[2]], x0));
    V3 centre{0, 0, 0};
    for (std::uint32_t v : f.vertices) {
      for (int d = 0; d < 3; ++d)
        centre[d] += m.vertices[v][d] / 4;
    }
    const V3 cell_centre{centre[0] < 1 ? 0.5 : 1.5, 0.5, 0.5};
    EXPECT_GT(dot(n, sub(centre, cell_centre)), 0);
  }
  EXPECT_EQ(count[LinerBoundary::bolted_face], 2);
  EXPECT_EQ(count[LinerBoundary::contact_surface], 4);
  EXPECT_EQ(count[LinerBoundary::axial_front], 2);
  EXPECT_EQ(count[LinerBoundary::axial_back], 2);
  for (const BoundaryFace& f : m.faces) {
    if (f.boundary == LinerBoundary::bolted_face) {
      for (std::uint32_t v : f.vertices)
        EXPECT_EQ(m.vertices[v][1], 0.0);
    }
  }
}

TEST(Gmsh, ReadsHandWritten41) {
  expect_two_hexes(read_gmsh(write_temp("two41.msh", kTwoHexes41)), false);
}

/// A 2.2 file of the two cubes with the given extra elements and physical names. The second
/// hexahedron walks its bottom clockwise (negative orientation), which the reader must mirror.
std::string two_hexes_22(const std::string& names,
                         const std::string& extra_elements,
                         bool with_back = true) {
  std::string elements =
      "1 15 2 0 1 1\n"   // a point: ignored
      "2 1 2 0 1 1 2\n"  // a line: ignored
      "3 5 2 1 1 1 2 5 4 7 8 11 10\n"
      "4 5 2 2 2 2 5 6 3 8 11 12 9\n"
      "5 3 2 11 1 1 2 8 7\n6 3 2 11 1 2 3 9 8\n"
      "7 3 2 12 2 4 5 11 10\n8 3 2 12 2 5 6 12 11\n9 3 2 12 2 1 4 10 7\n10 3 2 12 2 3 6 12 9\n"
      "11 3 2 13 3 1 2 5 4\n12 3 2 13 3 2 3 6 5\n"
      "13 3 2 0 5 1 2 5 4\n";  // a quadrangle in no physical group: ignored
  int count = 13;
  if (with_back) {
    elements += "14 3 2 14 4 7 8 11 10\n15 3 2 14 4 8 9 12 11\n";
    count += 2;
  }
  for (char ch : extra_elements)
    count += ch == '\n' ? 1 : 0;
  std::string nodes = "$Nodes\n12\n";
  for (int v = 0; v < 12; ++v) {
    nodes += std::to_string(v + 1) + " " + std::to_string(v % 3) + " " + std::to_string(v / 3 % 2) +
             " " + std::to_string(v / 6) + "\n";
  }
  int name_count = 0;
  for (char ch : names)
    name_count += ch == '\n' ? 1 : 0;
  return "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n" + std::to_string(name_count) +
         "\n" + names + "$EndPhysicalNames\n" + nodes + "$EndNodes\n$Elements\n" +
         std::to_string(count) + "\n" + elements + extra_elements + "$EndElements\n";
}

const std::string kNames22 =
    "2 11 \"bolted_face\"\n2 12 \"contact_surface\"\n2 13 \"axial_front\"\n"
    "2 14 \"axial_back\"\n3 1 \"lifter\"\n3 2 \"plate\"\n";

TEST(Gmsh, ReadsHandWritten22AndReordersNegativeCells) {
  expect_two_hexes(read_gmsh(write_temp("two22.msh", two_hexes_22(kNames22, ""))), true);
}

TEST(Gmsh, RejectsTetrahedron) {
  const std::string path = write_temp("tet.msh", two_hexes_22(kNames22, "16 4 2 1 1 1 2 4 7\n"));
  const std::string e = read_error(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("tetrahedron"), std::string::npos) << e;
  EXPECT_NE(e.find("type 4"), std::string::npos) << e;
}

TEST(Gmsh, RejectsMissingContactSurface) {
  const std::string names =
      "2 11 \"bolted_face\"\n2 13 \"axial_front\"\n2 14 \"axial_back\"\n3 1 \"lifter\"\n"
      "3 2 \"plate\"\n";
  const std::string path = write_temp("nocontact.msh", two_hexes_22(names, ""));
  const std::string e = read_error(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("\"contact_surface\" is missing"), std::string::npos) << e;
  EXPECT_NE(e.find("\"bolted_face\" (surface 11)"), std::string::npos) << e;  // groups found
  EXPECT_NE(e.find("\"lifter\" (volume 1)"), std::string::npos) << e;
}

TEST(Gmsh, RejectsUnknownGroupName) {
  std::string names = kNames22;
  names.replace(names.find("axial_back"), 10, "axial_rear");
  const std::string path = write_temp("unknown.msh", two_hexes_22(names, ""));
  const std::string e = read_error(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("unknown physical surface group \"axial_rear\""), std::string::npos) << e;

  names = kNames22;
  names.replace(names.find("\"plate\""), 7, "\"rubber\"");
  const std::string e2 = read_error(write_temp("unknown3.msh", two_hexes_22(names, "")));
  EXPECT_NE(e2.find("unknown physical volume group \"rubber\""), std::string::npos) << e2;
}

TEST(Gmsh, RejectsMissingFile) {
  const std::string path = temp_path("does_not_exist.msh");
  std::remove(path.c_str());
  const std::string e = read_error(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

// Further problems of users' files, each named in the message.
TEST(Gmsh, RejectsOtherProblems) {
  struct Case {
    const char* name;
    std::string text;
    const char* problem;
  };
  std::string binary = kTwoHexes41;
  binary.replace(binary.find("4.1 0 8"), 7, "4.1 1 8");
  std::string v40 = kTwoHexes41;
  v40.replace(v40.find("4.1 0 8"), 7, "4.0 0 8");
  std::string truncated = kTwoHexes41.substr(0, kTwoHexes41.find("$EndNodes") - 20);
  std::string no_group = two_hexes_22(kNames22, "");
  no_group.replace(no_group.find("4 5 2 2 2"), 9, "4 5 2 0 2");
  std::string unnamed = two_hexes_22(kNames22, "");
  unnamed.replace(unnamed.find("4 5 2 2 2"), 9, "4 5 2 7 2");
  std::string tangled = two_hexes_22(kNames22, "");
  tangled.replace(tangled.find("7 8 11 10\n4"), 9, "7 11 8 10");
  const Case cases[] = {
      {"binary", binary, "binary"},
      {"version 4.0", v40, "format version 4.0"},
      {"truncated", truncated, "truncated"},
      {"not a face", two_hexes_22(kNames22, "16 3 2 12 2 1 2 6 4\n"),
       "not a face of any hexahedron"},
      {"interior face", two_hexes_22(kNames22, "16 3 2 12 2 2 5 11 8\n"), "interior face"},
      {"untagged boundary", two_hexes_22(kNames22, "", false), "in no physical surface group"},
      {"hex in no group", no_group, "in no physical volume group"},
      {"hex in unnamed group", unnamed, "group 7, which has no name"},
      {"tangled hex", tangled, "non-positive Jacobian"},
      {"triangle on a boundary", two_hexes_22(kNames22, "16 2 2 12 2 1 2 4\n"), "triangle"},
      {"not gmsh", "solid x\nendsolid x\n", "expected a section"},
  };
  for (const Case& k : cases) {
    const std::string path = write_temp(std::string("bad_") + k.name + ".msh", k.text);
    const std::string e = read_error(path);
    EXPECT_NE(e.find(path), std::string::npos) << k.name << ": " << e;
    EXPECT_NE(e.find(k.problem), std::string::npos) << k.name << ": " << e;
  }
}

TEST(Gmsh, WriteFailsOnBadPath) {
  HexMeshControls c;
  c.z1 = 0.0125;
  const HexMesh m = make_liner_hex_mesh(LinerProfile{}, c);
  EXPECT_THROW(write_gmsh(m, "/nonexistent-dir/x.msh"), std::runtime_error);
}

// Every malformed variant of a well-formed file (tests/support/text_mutations.h): a clear error
// naming the file, or a mesh whose cells and faces index existing vertices at finite
// coordinates, read from a file where a number became another number or a field the reader
// does not use (`ignored`: the entities' bounding boxes) changed. Nothing crashes.
void fuzz_gmsh(const std::string& name,
               const std::string& good,
               const std::function<bool(std::size_t line, std::size_t token)>& ignored) {
  int errors = 0, read = 0;
  for (const tumbler::test::Mutation& m : tumbler::test::text_mutations(good)) {
    const std::string path = write_temp(name, m.text);
    try {
      const HexMesh mesh = read_gmsh(path);
      ++read;
      EXPECT_TRUE(m.numeric || (m.token > 0 && ignored(m.line, m.token)))
          << m.what << " was read as a valid mesh";
      for (const auto& c : mesh.cells)
        for (std::uint32_t v : c)
          ASSERT_LT(v, mesh.vertex_count()) << m.what;
      for (const BoundaryFace& f : mesh.faces)
        for (std::uint32_t v : f.vertices)
          ASSERT_LT(v, mesh.vertex_count()) << m.what;
      for (const auto& x : mesh.vertices)
        for (double d : x)
          ASSERT_TRUE(std::isfinite(d)) << m.what;
    } catch (const std::runtime_error& e) {
      ++errors;
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << m.what << ": " << e.what();
    }
  }
  std::printf("  %s: %d variants refused, %d read as valid\n", name.c_str(), errors, read);
}

TEST(Gmsh, MalformedVariantsAreRefusedOrReadValid) {
  // 4.1: lines 15-20 are the entities, tokens 2-7 their bounding boxes.
  fuzz_gmsh("fuzz41.msh", kTwoHexes41, [](std::size_t line, std::size_t token) {
    return line >= 15 && line <= 20 && token >= 2 && token <= 7;
  });
  fuzz_gmsh("fuzz22.msh", two_hexes_22(kNames22, ""),
            [](std::size_t, std::size_t) { return false; });
}

}  // namespace
}  // namespace tumbler::meshes
