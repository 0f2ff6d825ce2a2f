// STL input and output, declared in surface_mesh.h.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::meshes {
namespace {

using Point = std::array<double, 3>;

/// Triangles as read, before their corners are merged into shared vertices.
struct RawFacets {
  std::vector<std::array<Point, 3>> corners;
  std::vector<std::int32_t> tags;
};

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw std::runtime_error("STL file '" + path + "': " + problem);
}

std::uint32_t le_u32(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

float le_f32(const unsigned char* b) {
  // STL floats are little-endian IEEE 754; going through the integer keeps this independent of
  // the host's byte order.
  const std::uint32_t u = le_u32(b);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

RawFacets parse_binary(const std::string& data, std::uint64_t count) {
  RawFacets raw;
  raw.corners.reserve(count);
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  for (std::uint64_t i = 0; i < count; ++i) {
    const unsigned char* f = bytes + 84 + 50 * i + 12;  // skip the facet normal
    std::array<Point, 3> tri;
    for (int c = 0; c < 3; ++c) {
      for (int d = 0; d < 3; ++d)
        tri[c][d] = le_f32(f + 12 * c + 4 * d);
    }
    raw.corners.push_back(tri);
    raw.tags.push_back(0);
  }
  return raw;
}

/// The ASCII grammar, word for word:
///   solid [name]
///     facet normal nx ny nz
///       outer loop
///         vertex x y z      (three times)
///       endloop
///     endfacet              (any number of facets)
///   endsolid [name]         (any number of solids; each one's facets carry its index as tag)
/// A deviation is an error naming its line and what was expected there.
RawFacets parse_ascii(const std::string& path, const std::string& data) {
  enum class Expect { solid, facet_or_endsolid, outer_loop, vertex, endloop, endfacet };
  auto expected = [](Expect e, std::size_t corners) -> std::string {
    switch (e) {
      case Expect::solid:
        return "'solid'";
      case Expect::facet_or_endsolid:
        return "'facet normal' or 'endsolid'";
      case Expect::outer_loop:
        return "'outer loop'";
      case Expect::vertex:
        return "'vertex' (corner " + std::to_string(corners + 1) + " of 3)";
      case Expect::endloop:
        return "'endloop'";
      case Expect::endfacet:
        return "'endfacet'";
    }
    return "";
  };
  RawFacets raw;
  std::istringstream in(data);
  std::string line;
  std::size_t line_no = 0, facet_line = 0;
  std::int32_t solid = -1;
  Expect expect = Expect::solid;
  std::vector<Point> loop;
  auto lower = [](std::string w) {
    std::transform(w.begin(), w.end(), w.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return w;
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key))
      continue;
    key = lower(key);
    const std::string where = "line " + std::to_string(line_no) + ": ";
    auto numbers = [&](const char* what) {
      Point p;
      std::string extra;
      if (!(words >> p[0] >> p[1] >> p[2]))
        fail(path, where + "cannot read the three numbers of '" + what + "'");
      if (words >> extra)
        fail(path, where + "'" + extra + "' after the three numbers of '" + what + "'");
      return p;
    };
    auto nothing_after = [&](const std::string& what) {
      std::string extra;
      if (words >> extra)
        fail(path, where + "'" + extra + "' after '" + what + "'");
    };
    auto unexpected = [&]() {
      fail(path, where + "'" + key + "' where " + expected(expect, loop.size()) +
                     (facet_line ? " is expected (facet started on line " +
                                       std::to_string(facet_line) + ")"
                                 : " is expected"));
    };
    if (key == "solid" && expect == Expect::solid) {
      ++solid;  // the rest of the line is the solid's name
      expect = Expect::facet_or_endsolid;
    } else if (key == "endsolid" && expect == Expect::facet_or_endsolid) {
      expect = Expect::solid;
    } else if (key == "facet" && expect == Expect::facet_or_endsolid) {
      std::string normal;
      if (!(words >> normal) || lower(normal) != "normal")
        fail(path, where + "'facet' without 'normal'");
      numbers("facet normal");
      facet_line = line_no;
      loop.clear();
      expect = Expect::outer_loop;
    } else if (key == "outer" && expect == Expect::outer_loop) {
      std::string word;
      if (!(words >> word) || lower(word) != "loop")
        fail(path, where + "'outer' without 'loop'");
      nothing_after("outer loop");
      expect = Expect::vertex;
    } else if (key == "vertex" && expect == Expect::vertex) {
      loop.push_back(numbers("vertex"));
      if (loop.size() == 3)
        expect = Expect::endloop;
    } else if (key == "endloop" && expect == Expect::endloop) {
      nothing_after("endloop");
      expect = Expect::endfacet;
    } else if (key == "endfacet" && expect == Expect::endfacet) {
      nothing_after("endfacet");
      raw.corners.push_back({loop[0], loop[1], loop[2]});
      raw.tags.push_back(solid);
      facet_line = 0;
      expect = Expect::facet_or_endsolid;
    } else if (key == "vertex" && expect == Expect::endloop) {
      fail(path, where + "a fourth 'vertex' in the facet started on line " +
                     std::to_string(facet_line) + "; only triangles are supported");
    } else {
      unexpected();
    }
  }
  if (expect != Expect::solid)
    fail(path, "truncated: the file ends where " + expected(expect, loop.size()) + " is expected" +
                   (facet_line ? " (facet started on line " + std::to_string(facet_line) + ")"
                               : std::string()));
  if (solid < 0)
    fail(path, "no 'solid' in the file");
  return raw;
}

struct CellKey {
  std::int64_t i, j, k;
  bool operator==(const CellKey& o) const { return i == o.i && j == o.j && k == o.k; }
};
struct CellHash {
  std::size_t operator()(const CellKey& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.i) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(c.j) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.k) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

/// Merges corners closer than 1e-9 of the bounding box diagonal and checks every facet.
SurfaceMesh merge(const std::string& path, const RawFacets& raw) {
  if (raw.corners.empty())
    fail(path, "no facets");
  Point lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Point hi{-lo[0], -lo[1], -lo[2]};
  for (std::size_t t = 0; t < raw.corners.size(); ++t) {
    for (const Point& p : raw.corners[t]) {
      for (int d = 0; d < 3; ++d) {
        if (!std::isfinite(p[d]))
          fail(path, "facet " + std::to_string(t + 1) + " has a non-finite coordinate");
        lo[d] = std::min(lo[d], p[d]);
        hi[d] = std::max(hi[d], p[d]);
      }
    }
  }
  const double diag = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  if (!(diag > 0.0))
    fail(path, "degenerate: all corners coincide");
  const double tol = 1e-9 * diag;

  // Hash grid with cells of the merge tolerance: a match can only be in the 27 cells around.
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> grid;
  SurfaceMesh m;
  auto vertex_of = [&](const Point& p) -> std::uint32_t {
    const CellKey c{static_cast<std::int64_t>(std::floor((p[0] - lo[0]) / tol)),
                    static_cast<std::int64_t>(std::floor((p[1] - lo[1]) / tol)),
                    static_cast<std::int64_t>(std::floor((p[2] - lo[2]) / tol))};
    for (std::int64_t di = -1; di <= 1; ++di) {
      for (std::int64_t dj = -1; dj <= 1; ++dj) {
        for (std::int64_t dk = -1; dk <= 1; ++dk) {
          const auto it = grid.find({c.i + di, c.j + dj, c.k + dk});
          if (it == grid.end())
            continue;
          for (std::uint32_t v : it->second) {
            const Point& q = m.vertices[v];
            if (std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) <= tol)
              return v;
          }
        }
      }
    }
    if (m.vertices.size() >= std::numeric_limits<std::uint32_t>::max())
      fail(path, "too many vertices");
    const auto v = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.push_back(p);
    grid[c].push_back(v);
    return v;
  };

  m.triangles.reserve(raw.corners.size());
  for (std::size_t t = 0; t < raw.corners.size(); ++t) {
    const auto& tri = raw.corners[t];
    const std::array<std::uint32_t, 3> ids{vertex_of(tri[0]), vertex_of(tri[1]), vertex_of(tri[2])};
    const std::string facet = "facet " + std::to_string(t + 1);
    if (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2]) {
      fail(path, "degenerate " + facet + ": two of its corners coincide");
    }
    double e[3][3];  // edges a->b, a->c, b->c
    for (int d = 0; d < 3; ++d) {
      e[0][d] = tri[1][d] - tri[0][d];
      e[1][d] = tri[2][d] - tri[0][d];
      e[2][d] = tri[2][d] - tri[1][d];
    }
    const double cross =
        std::hypot(e[0][1] * e[1][2] - e[0][2] * e[1][1], e[0][2] * e[1][0] - e[0][0] * e[1][2],
                   e[0][0] * e[1][1] - e[0][1] * e[1][0]);
    double longest2 = 0.0;
    for (const auto& ed : e)
      longest2 = std::max(longest2, ed[0] * ed[0] + ed[1] * ed[1] + ed[2] * ed[2]);
    // Collinear up to round-off of its own size: no normal can be defined.
    if (cross <= 1e-12 * longest2)
      fail(path, "degenerate " + facet + ": its corners are collinear");
    m.triangles.push_back(ids);
    m.triangle_tag.push_back(raw.tags[t]);
  }
  return m;
}

/// ASCII STL: begins with "solid" and is text. Binary files often begin with "solid" too, but
/// they contain NUL bytes (the facet count's high byte, for one, below 16 million facets).
bool looks_ascii(const std::string& data) {
  std::size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i])))
    ++i;
  return data.compare(i, 5, "solid") == 0 && data.find('\0') == std::string::npos;
}

}  // namespace

SurfaceMesh read_stl(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    fail(path, "does not exist");
  std::ifstream file(path, std::ios::binary);
  if (!file)
    fail(path, "cannot be opened for reading");
  std::string data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad())
    fail(path, "read error");

  const std::uint64_t size = data.size();
  std::uint64_t count = 0, expected = 0;
  if (size >= 84) {
    count = le_u32(reinterpret_cast<const unsigned char*>(data.data()) + 80);
    expected = 84 + 50 * count;
  }
  RawFacets raw;
  if (size >= 84 && size == expected) {
    raw = parse_binary(data, count);
  } else if (looks_ascii(data)) {
    raw = parse_ascii(path, data);
  } else if (size < 84) {
    fail(path, "truncated: " + std::to_string(size) +
                   " bytes, shorter than the 84-byte binary STL header");
  } else if (size < expected) {
    fail(path, "truncated: the binary header announces " + std::to_string(count) + " facets (" +
                   std::to_string(expected) + " bytes) but the file has " + std::to_string(size) +
                   " bytes");
  } else {
    // Some exporters pad binary files; the announced facets are all there.
    raw = parse_binary(data, count);
  }
  return merge(path, raw);
}

void write_stl_ascii(const SurfaceMesh& mesh, const std::string& path) {
  std::ofstream out(path);
  if (!out)
    throw std::runtime_error("STL file '" + path + "': cannot be opened for writing");
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "solid tumbler\n";
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tr = mesh.triangles[t];
    const auto& a = mesh.vertices.at(tr[0]);
    const auto& b = mesh.vertices.at(tr[1]);
    const auto& c = mesh.vertices.at(tr[2]);
    double n[3] = {(b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
                   (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
                   (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& x : n)
      x = len > 0.0 ? x / len : 0.0;
    out << "  facet normal " << n[0] << ' ' << n[1] << ' ' << n[2] << "\n    outer loop\n";
    for (const auto* v : {&a, &b, &c}) {
      out << "      vertex " << (*v)[0] << ' ' << (*v)[1] << ' ' << (*v)[2] << '\n';
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid tumbler\n";
  out.flush();
  if (!out)
    throw std::runtime_error("STL file '" + path + "': write failed");
}

}  // namespace tumbler::meshes
