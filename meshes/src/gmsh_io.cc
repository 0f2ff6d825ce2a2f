#include "tumbler/meshes/gmsh_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hex_cell_geometry.h"

namespace tumbler::meshes {
namespace {

using detail::Vec3;

/// Gmsh element types: node count, dimension and name, for the types a liner file may hold.
struct ElementType {
  int type;
  int nodes;
  int dim;
  const char* name;
};
constexpr ElementType kTypes[] = {{1, 2, 1, "2-node line"},
                                  {2, 3, 2, "3-node triangle"},
                                  {3, 4, 2, "4-node quadrangle"},
                                  {4, 4, 3, "4-node tetrahedron"},
                                  {5, 8, 3, "8-node hexahedron"},
                                  {6, 6, 3, "6-node prism"},
                                  {7, 5, 3, "5-node pyramid"},
                                  {8, 3, 1, "3-node line"},
                                  {9, 6, 2, "6-node triangle"},
                                  {10, 9, 2, "9-node quadrangle"},
                                  {11, 10, 3, "10-node tetrahedron"},
                                  {12, 27, 3, "27-node hexahedron"},
                                  {13, 18, 3, "18-node prism"},
                                  {14, 14, 3, "14-node pyramid"},
                                  {15, 1, 0, "point"},
                                  {16, 8, 2, "8-node quadrangle"},
                                  {17, 20, 3, "20-node hexahedron"},
                                  {18, 15, 3, "15-node prism"},
                                  {19, 13, 3, "13-node pyramid"},
                                  {20, 9, 2, "9-node triangle"},
                                  {21, 10, 2, "10-node triangle"},
                                  {26, 4, 1, "4-node line"},
                                  {27, 5, 1, "5-node line"},
                                  {28, 6, 1, "6-node line"},
                                  {29, 20, 3, "20-node tetrahedron"},
                                  {30, 35, 3, "35-node tetrahedron"},
                                  {31, 56, 3, "56-node tetrahedron"},
                                  {92, 64, 3, "64-node hexahedron"},
                                  {93, 125, 3, "125-node hexahedron"}};

const ElementType* element_type(long long type) {
  for (const ElementType& t : kTypes) {
    if (t.type == type)
      return &t;
  }
  return nullptr;
}

constexpr const char* kMaterialNames[] = {"lifter", "plate", "steel"};
constexpr const char* kBoundaryNames[] = {"bolted_face", "contact_surface", "axial_front",
                                          "axial_back"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// 1-based id of `name` in `names`, 0 if absent.
template <std::size_t N>
int id_of(const char* const (&names)[N], const std::string& name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i])
      return static_cast<int>(i) + 1;
  }
  return 0;
}

/// Whitespace-separated tokens of the file with line numbers; a token that starts with '"' runs
/// to the closing quote (physical names may hold spaces) and is returned without the quotes.
class Tokens {
 public:
  Tokens(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  bool next(std::string_view& token) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n')
        ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size())
      return false;
    token_line_ = line_;
    if (text_[pos_] == '"') {
      const std::size_t end = text_.find('"', pos_ + 1);
      if (end == std::string::npos)
        fail("unterminated quoted name");
      token = std::string_view(text_).substr(pos_ + 1, end - pos_ - 1);
      line_ += static_cast<std::size_t>(std::count(token.begin(), token.end(), '\n'));
      pos_ = end + 1;
      return true;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    token = std::string_view(text_).substr(start, pos_ - start);
    return true;
  }

  std::string_view word(const char* what) {
    std::string_view t;
    if (!next(t))
      fail(std::string("file ends where ") + what + " was expected (truncated?)");
    return t;
  }

  long long integer(const char* what) {
    const std::string_view t = word(what);
    long long v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size())
      fail(std::string("expected ") + what + " (an integer), found '" + std::string(t) + "'");
    return v;
  }

  /// An integer that must lie in [0, max] (counts and tags used as sizes).
  long long count(const char* what, long long max = std::numeric_limits<std::int32_t>::max()) {
    const long long v = integer(what);
    if (v < 0 || v > max)
      fail(std::string(what) + " = " + std::to_string(v) + " is out of range");
    return v;
  }

  double real(const char* what) {
    const std::string_view t = word(what);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size())
      fail(std::string("expected ") + what + " (a number), found '" + std::string(t) + "'");
    return v;
  }

  void expect(std::string_view marker) {
    const std::string_view t = word(std::string(marker).c_str());
    if (t != marker)
      fail("expected " + std::string(marker) + ", found '" + std::string(t) + "'");
  }

  /// Skips an unknown section up to its $End marker.
  void skip_section(std::string_view name) {
    const std::string end = "$End" + std::string(name.substr(1));
    std::string_view t;
    while (next(t)) {
      if (t == end)
        return;
    }
    fail("section " + std::string(name) + " has no " + end);
  }

  std::size_t line() const { return token_line_; }

  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error("Gmsh file '" + path_ + "', line " + std::to_string(token_line_) +
                             ": " + problem);
  }

 private:
  std::string path_;
  std::string text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t token_line_ = 1;
};

/// A hexahedron or quadrangle as read: its element tag, Gmsh node tags, the physical tags of its
/// group (an index into Raw::groups) and the line it was read from.
template <std::size_t N>
struct RawElement {
  long long tag;
  std::array<long long, N> nodes;
  std::size_t group;
  std::size_t line;
};

struct Raw {
  int major = 0;
  bool have_format = false;
  std::map<std::pair<int, long long>, std::string> names;         ///< (dim, tag) -> lower-case name
  std::map<std::pair<int, long long>, std::size_t> entity_group;  ///< 4.1 entity -> groups index
  std::vector<std::vector<long long>> groups;                     ///< lists of physical tags
  std::unordered_map<long long, std::size_t> node_index;          ///< node tag -> coords index
  std::vector<Vec3> coords;
  std::vector<RawElement<8>> hexes;
  std::vector<RawElement<4>> quads;
};

std::size_t group_of(Raw& raw, std::vector<long long> tags) {
  raw.groups.push_back(std::move(tags));
  return raw.groups.size() - 1;
}

void read_format(Tokens& in, Raw& raw) {
  const std::string_view version = in.word("the format version");
  const long long file_type = in.integer("the file type");
  in.count("the data size");
  if (file_type != 0) {
    in.fail(
        "binary .msh files are not supported; save the mesh as ASCII (Gmsh: File > Export, "
        "or Mesh.Binary = 0), format 4.1 or 2.2");
  }
  if (version.substr(0, 2) == "2.") {
    raw.major = 2;
  } else if (version == "4.1") {
    raw.major = 4;
  } else {
    in.fail("format version " + std::string(version) +
            " is not supported; save the mesh in format 4.1 or 2.2");
  }
  in.expect("$EndMeshFormat");
  raw.have_format = true;
}

void read_physical_names(Tokens& in, Raw& raw) {
  const long long n = in.count("the number of physical names");
  for (long long i = 0; i < n; ++i) {
    const auto dim = static_cast<int>(in.count("a physical dimension", 3));
    const long long tag = in.integer("a physical tag");
    raw.names[{dim, tag}] = lower(std::string(in.word("a physical name")));
  }
  in.expect("$EndPhysicalNames");
}

void read_entities(Tokens& in, Raw& raw) {
  long long counts[4];
  for (long long& c : counts)
    c = in.count("an entity count");
  for (int dim = 0; dim < 4; ++dim) {
    for (long long e = 0; e < counts[dim]; ++e) {
      const long long tag = in.integer("an entity tag");
      for (int k = 0; k < (dim == 0 ? 3 : 6); ++k)
        in.real("an entity coordinate");
      const long long np = in.count("the number of physical tags");
      std::vector<long long> phys;
      for (long long k = 0; k < np; ++k)
        phys.push_back(in.integer("a physical tag"));
      raw.entity_group[{dim, tag}] = group_of(raw, std::move(phys));
      if (dim > 0) {
        const long long nb = in.count("the number of bounding entities");
        for (long long k = 0; k < nb; ++k)
          in.integer("a bounding entity tag");
      }
    }
  }
  in.expect("$EndEntities");
}

void add_node(Tokens& in, Raw& raw, long long tag, const Vec3& x) {
  if (!raw.node_index.emplace(tag, raw.coords.size()).second)
    in.fail("node " + std::to_string(tag) + " is defined twice");
  raw.coords.push_back(x);
}

void read_nodes(Tokens& in, Raw& raw) {
  if (raw.major == 2) {
    const long long n = in.count("the number of nodes");
    for (long long i = 0; i < n; ++i) {
      const long long tag = in.integer("a node tag");
      Vec3 x;
      for (double& c : x)
        c = in.real("a node coordinate");
      add_node(in, raw, tag, x);
    }
  } else {
    const long long blocks = in.count("the number of node blocks");
    in.count("the number of nodes");
    in.integer("the smallest node tag");
    in.integer("the largest node tag");
    for (long long b = 0; b < blocks; ++b) {
      const long long dim = in.count("an entity dimension", 3);
      in.integer("an entity tag");
      const long long parametric = in.count("the parametric flag", 1);
      const long long n = in.count("the number of nodes in a block");
      std::vector<long long> tags(static_cast<std::size_t>(n));
      for (long long& t : tags)
        t = in.integer("a node tag");
      for (long long t : tags) {
        Vec3 x;
        for (double& c : x)
          c = in.real("a node coordinate");
        for (long long k = 0; k < (parametric ? dim : 0); ++k)
          in.real("a parametric coordinate");
        add_node(in, raw, t, x);
      }
    }
  }
  in.expect("$EndNodes");
}

/// Files one element: hexahedra and quadrangles are kept, other volume elements refused, other
/// surface elements refused when they are on a physical surface, points and lines ignored.
void add_element(Tokens& in,
                 Raw& raw,
                 long long tag,
                 const ElementType& type,
                 std::size_t group,
                 const std::vector<long long>& nodes,
                 std::size_t line) {
  if (type.dim == 3 && type.type != 5) {
    in.fail("element " + std::to_string(tag) + " is a " + type.name + " (Gmsh type " +
            std::to_string(type.type) +
            "): only 8-node hexahedra (type 5) can be cells of a liner mesh");
  }
  if (type.type == 5) {
    RawElement<8> e{tag, {}, group, line};
    std::copy(nodes.begin(), nodes.end(), e.nodes.begin());
    raw.hexes.push_back(e);
  } else if (type.dim == 2 && !raw.groups[group].empty()) {
    if (type.type != 3) {
      in.fail("element " + std::to_string(tag) + " is a " + type.name + " (Gmsh type " +
              std::to_string(type.type) +
              ") on a physical surface: boundary faces of a hex mesh must be 4-node quadrangles "
              "(type 3)");
    }
    RawElement<4> e{tag, {}, group, line};
    std::copy(nodes.begin(), nodes.end(), e.nodes.begin());
    raw.quads.push_back(e);
  }
}

void read_elements(Tokens& in, Raw& raw) {
  std::vector<long long> nodes;
  auto type_of = [&](long long t) {
    const ElementType* type = element_type(t);
    if (type == nullptr)
      in.fail("unsupported Gmsh element type " + std::to_string(t));
    return type;
  };
  if (raw.major == 2) {
    std::map<long long, std::size_t> phys_group;  // physical tag -> groups index
    const long long n = in.count("the number of elements");
    for (long long i = 0; i < n; ++i) {
      const long long tag = in.integer("an element tag");
      const std::size_t line = in.line();
      const ElementType* type = type_of(in.integer("an element type"));
      const long long ntags = in.count("the number of element tags");
      long long phys = 0;
      for (long long k = 0; k < ntags; ++k) {
        const long long t = in.integer("an element tag");
        if (k == 0)
          phys = t;  // the first tag is the physical group, 0 for none
      }
      auto it = phys_group.find(phys);
      if (it == phys_group.end()) {
        std::vector<long long> list;
        if (phys != 0)
          list.push_back(phys);
        it = phys_group.emplace(phys, group_of(raw, std::move(list))).first;
      }
      nodes.resize(static_cast<std::size_t>(type->nodes));
      for (long long& v : nodes)
        v = in.integer("a node tag");
      add_element(in, raw, tag, *type, it->second, nodes, line);
    }
  } else {
    const long long blocks = in.count("the number of element blocks");
    in.count("the number of elements");
    in.integer("the smallest element tag");
    in.integer("the largest element tag");
    for (long long b = 0; b < blocks; ++b) {
      const auto dim = static_cast<int>(in.count("an entity dimension", 3));
      const long long entity = in.integer("an entity tag");
      const ElementType* type = type_of(in.integer("an element type"));
      const long long n = in.count("the number of elements in a block");
      const auto found = raw.entity_group.find({dim, entity});
      const std::size_t group = found != raw.entity_group.end() ? found->second : group_of(raw, {});
      nodes.resize(static_cast<std::size_t>(type->nodes));
      for (long long i = 0; i < n; ++i) {
        const long long tag = in.integer("an element tag");
        const std::size_t line = in.line();
        for (long long& v : nodes)
          v = in.integer("a node tag");
        add_element(in, raw, tag, *type, group, nodes, line);
      }
    }
  }
  in.expect("$EndElements");
}

/// "the groups found: "lifter" (volume 1), ..." for messages.
std::string groups_found(const Raw& raw) {
  std::string s;
  for (const auto& [key, name] : raw.names) {
    static const char* const kDim[] = {"point", "curve", "surface", "volume"};
    s += (s.empty() ? "" : ", ") + ("\"" + name + "\" (") + kDim[key.first] + " " +
         std::to_string(key.second) + ")";
  }
  return s.empty() ? "none" : s;
}

struct FaceKeyHash {
  std::size_t operator()(const std::array<std::uint32_t, 4>& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint32_t v : k)
      h = (h ^ v) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

struct FaceUse {
  std::uint32_t cell;
  std::uint8_t local;
  std::uint8_t count;
  std::int64_t tagged_by;  ///< element tag of the quadrangle that tagged it, -1 if none
};

std::array<std::uint32_t, 4> sorted(std::array<std::uint32_t, 4> k) {
  std::sort(k.begin(), k.end());
  return k;
}

[[noreturn]] void fail_file(const std::string& path, const std::string& problem) {
  throw std::runtime_error("Gmsh file '" + path + "': " + problem);
}

HexMesh assemble(const std::string& path, Raw& raw) {
  auto fail = [&](const std::string& problem) { fail_file(path, problem); };
  // Every named volume and surface group must be one we know, so a misspelt name is not silently
  // dropped.
  for (const auto& [key, name] : raw.names) {
    if (key.first == 3 && id_of(kMaterialNames, name) == 0) {
      fail("unknown physical volume group \"" + name +
           "\"; volume groups must be named lifter, plate or steel");
    }
    if (key.first == 2 && id_of(kBoundaryNames, name) == 0) {
      fail("unknown physical surface group \"" + name +
           "\"; surface groups must be named bolted_face, contact_surface, axial_front or "
           "axial_back");
    }
  }
  for (const char* required : {"bolted_face", "contact_surface"}) {
    bool present = false;
    for (const auto& [key, name] : raw.names)
      present = present || (key.first == 2 && name == required);
    if (!present) {
      fail(std::string("the required physical surface group \"") + required +
           "\" is missing; the groups found: " + groups_found(raw));
    }
  }
  if (raw.hexes.empty())
    fail("no 8-node hexahedra (Gmsh type 5) found");

  // Cells and faces in element tag order; file order among equal tags.
  auto by_tag = [](const auto& a, const auto& b) { return a.tag < b.tag; };
  std::stable_sort(raw.hexes.begin(), raw.hexes.end(), by_tag);
  std::stable_sort(raw.quads.begin(), raw.quads.end(), by_tag);

  auto node_at = [&](long long tag, long long element) {
    const auto it = raw.node_index.find(tag);
    if (it == raw.node_index.end()) {
      fail("element " + std::to_string(element) + " uses node " + std::to_string(tag) +
           ", which is not in $Nodes");
    }
    return it->second;
  };
  // Keep the nodes hexahedra use, in the file's order.
  std::vector<std::int64_t> compact(raw.coords.size(), -1);
  for (const auto& h : raw.hexes) {
    for (long long t : h.nodes)
      compact[node_at(t, h.tag)] = 0;
  }
  HexMesh mesh;
  for (std::size_t i = 0; i < compact.size(); ++i) {
    if (compact[i] == 0) {
      compact[i] = static_cast<std::int64_t>(mesh.vertices.size());
      mesh.vertices.push_back(raw.coords[i]);
    }
  }
  if (mesh.vertices.size() > std::numeric_limits<std::uint32_t>::max())
    fail("too many nodes for 32-bit vertex indices");

  auto material_of = [&](const RawElement<8>& h) {
    int id = 0;
    for (long long phys : raw.groups[h.group]) {
      const auto it = raw.names.find({3, phys});
      if (it == raw.names.end()) {
        fail("hexahedron " + std::to_string(h.tag) + " (line " + std::to_string(h.line) +
             ") is in physical volume group " + std::to_string(phys) +
             ", which has no name in $PhysicalNames; name it lifter, plate or steel");
      }
      const int m = id_of(kMaterialNames, it->second);
      if (id != 0 && m != id) {
        fail("hexahedron " + std::to_string(h.tag) + " is in two material groups, \"" +
             kMaterialNames[id - 1] + "\" and \"" + it->second + "\"");
      }
      id = m;
    }
    if (id == 0) {
      fail("hexahedron " + std::to_string(h.tag) + " (line " + std::to_string(h.line) +
           ") is in no physical volume group; put every hexahedron in lifter, plate or steel");
    }
    return static_cast<LinerMaterial>(id);
  };

  for (const auto& h : raw.hexes) {
    std::array<std::uint32_t, 8> lex;
    for (int v = 0; v < 8; ++v)
      lex[v] = static_cast<std::uint32_t>(compact[node_at(h.nodes[detail::kHexToGmsh[v]], h.tag)]);
    std::array<Vec3, 8> x;
    for (int v = 0; v < 8; ++v)
      x[v] = mesh.vertices[lex[v]];
    if (detail::centre_jacobian(x) < 0.0) {
      // Mirror in i: the other orientation of the same cell.
      for (int v = 0; v < 8; v += 2) {
        std::swap(lex[v], lex[v + 1]);
        std::swap(x[v], x[v + 1]);
      }
    }
    for (int corner = 0; corner < 8; ++corner) {
      const double det = detail::corner_jacobian(x, corner);
      if (!(det > 0.0)) {
        std::ostringstream msg;
        msg << "hexahedron " << h.tag << " (line " << h.line
            << ") has a non-positive Jacobian at corner " << corner << " (det J = " << det
            << " m^3): it is degenerate or tangled";
        fail(msg.str());
      }
    }
    mesh.cells.push_back(lex);
    mesh.cell_material.push_back(material_of(h));
    mesh.cell_lifter.push_back(-1);
  }

  std::unordered_map<std::array<std::uint32_t, 4>, FaceUse, FaceKeyHash> faces;
  faces.reserve(6 * mesh.cells.size());
  for (std::size_t c = 0; c < mesh.cells.size(); ++c) {
    for (std::uint8_t f = 0; f < 6; ++f) {
      std::array<std::uint32_t, 4> k;
      for (int i = 0; i < 4; ++i)
        k[i] = mesh.cells[c][detail::kHexFaces[f][i]];
      auto [it, added] = faces.emplace(sorted(k), FaceUse{static_cast<std::uint32_t>(c), f, 0, -1});
      if (++it->second.count > 2) {
        fail("a face of hexahedron " + std::to_string(raw.hexes[c].tag) +
             " is shared by more than two hexahedra");
      }
    }
  }

  for (const auto& q : raw.quads) {
    int id = 0;
    for (long long phys : raw.groups[q.group]) {
      const auto it = raw.names.find({2, phys});
      if (it == raw.names.end()) {
        fail("quadrangle " + std::to_string(q.tag) + " (line " + std::to_string(q.line) +
             ") is in physical surface group " + std::to_string(phys) +
             ", which has no name in $PhysicalNames");
      }
      const int b = id_of(kBoundaryNames, it->second);
      if (id != 0 && b != id) {
        fail("quadrangle " + std::to_string(q.tag) + " is in two boundary groups, \"" +
             kBoundaryNames[id - 1] + "\" and \"" + it->second + "\"");
      }
      id = b;
    }
    std::array<std::uint32_t, 4> v;
    bool on_hexes = true;
    for (int i = 0; i < 4; ++i) {
      const std::int64_t n = compact[node_at(q.nodes[detail::kQuadToCyclic[i]], q.tag)];
      on_hexes = on_hexes && n >= 0;
      v[i] = static_cast<std::uint32_t>(n);
    }
    const auto it = on_hexes ? faces.find(sorted(v)) : faces.end();
    if (it == faces.end()) {
      fail("boundary quadrangle " + std::to_string(q.tag) + " (line " + std::to_string(q.line) +
           ", group \"" + kBoundaryNames[id - 1] + "\") is not a face of any hexahedron");
    }
    FaceUse& use = it->second;
    if (use.count != 1) {
      fail("boundary quadrangle " + std::to_string(q.tag) + " (line " + std::to_string(q.line) +
           ") is an interior face, shared by two hexahedra");
    }
    if (use.tagged_by >= 0) {
      fail("boundary quadrangle " + std::to_string(q.tag) + " repeats quadrangle " +
           std::to_string(use.tagged_by) + " (the same four nodes)");
    }
    use.tagged_by = q.tag;

    // Keep the file's order if it walks round the face, else take the cell's; then point it out
    // of the cell.
    const auto& cell = mesh.cells[use.cell];
    std::array<std::uint32_t, 4> local;
    for (int i = 0; i < 4; ++i)
      local[i] = cell[detail::kHexFaces[use.local][i]];
    auto is_edge = [&](std::uint32_t a, std::uint32_t b) {
      // Edges of a lexicographic quad: 0-1, 1-3, 3-2, 2-0.
      constexpr int kQuadEdges[4][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}};
      for (const auto& e : kQuadEdges) {
        const std::uint32_t p = local[e[0]], q = local[e[1]];
        if ((p == a && q == b) || (p == b && q == a))
          return true;
      }
      return false;
    };
    if (!(is_edge(v[0], v[1]) && is_edge(v[1], v[3]) && is_edge(v[3], v[2]) &&
          is_edge(v[2], v[0]))) {
      v = local;
    }
    Vec3 cell_centre{0, 0, 0}, face_centre{0, 0, 0};
    for (std::uint32_t n : cell) {
      for (int d = 0; d < 3; ++d)
        cell_centre[d] += mesh.vertices[n][d] / 8.0;
    }
    for (std::uint32_t n : v) {
      for (int d = 0; d < 3; ++d)
        face_centre[d] += mesh.vertices[n][d] / 4.0;
    }
    const Vec3& x0 = mesh.vertices[v[0]];
    const Vec3 normal =
        detail::cross(detail::sub(mesh.vertices[v[1]], x0), detail::sub(mesh.vertices[v[2]], x0));
    if (detail::dot(normal, detail::sub(face_centre, cell_centre)) < 0.0)
      std::swap(v[1], v[2]);
    mesh.faces.push_back({v, static_cast<LinerBoundary>(id), -1, -1});
  }

  std::size_t untagged = 0;
  Vec3 first{};
  for (const auto& [key, use] : faces) {
    if (use.count == 1 && use.tagged_by < 0) {
      if (untagged++ == 0)
        first = mesh.vertices[key[0]];
    }
  }
  if (untagged > 0) {
    std::ostringstream msg;
    msg << untagged << " boundary faces of the hexahedra are in no physical surface group (one "
        << "has a corner at (" << first[0] << ", " << first[1] << ", " << first[2]
        << ")); every boundary face needs one of bolted_face, contact_surface, axial_front, "
           "axial_back";
    fail(msg.str());
  }
  std::array<std::size_t, 5> per_boundary{};
  for (const BoundaryFace& f : mesh.faces)
    ++per_boundary[static_cast<int>(f.boundary)];
  for (int b : {1, 2}) {
    if (per_boundary[b] == 0) {
      fail(std::string("the required physical surface group \"") + kBoundaryNames[b - 1] +
           "\" holds no quadrangles; the groups found: " + groups_found(raw));
    }
  }
  return mesh;
}

}  // namespace

HexMesh read_gmsh(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file)
    throw std::runtime_error("Gmsh file '" + path + "': cannot open it (missing or unreadable)");
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad())
    throw std::runtime_error("Gmsh file '" + path + "': reading it failed");

  Tokens in(path, std::move(text));
  Raw raw;
  std::string_view t;
  while (in.next(t)) {
    if (t.empty() || t[0] != '$')
      in.fail("expected a section such as $MeshFormat, found '" + std::string(t) + "'");
    if (t == "$MeshFormat") {
      read_format(in, raw);
      continue;
    }
    if (!raw.have_format)
      in.fail("the file does not start with $MeshFormat: it is not a Gmsh .msh file");
    if (t == "$PhysicalNames")
      read_physical_names(in, raw);
    else if (t == "$Entities" && raw.major == 4)
      read_entities(in, raw);
    else if (t == "$Nodes")
      read_nodes(in, raw);
    else if (t == "$Elements")
      read_elements(in, raw);
    else
      in.skip_section(t);
  }
  if (!raw.have_format)
    throw std::runtime_error("Gmsh file '" + path + "': no $MeshFormat section (empty file?)");
  return assemble(path, raw);
}

void write_gmsh(const HexMesh& mesh, const std::string& path) {
  // One entity per material and per boundary id present, its tag the id.
  std::map<int, std::vector<std::size_t>> volumes, surfaces;
  for (std::size_t c = 0; c < mesh.cells.size(); ++c)
    volumes[static_cast<int>(mesh.cell_material.at(c))].push_back(c);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    surfaces[static_cast<int>(mesh.faces[f].boundary)].push_back(f);
  for (const auto& [id, list] : volumes) {
    if (id < 1 || id > 3)
      throw std::runtime_error("Gmsh file '" + path + "': unknown material id " +
                               std::to_string(id));
  }
  for (const auto& [id, list] : surfaces) {
    if (id < 1 || id > 4)
      throw std::runtime_error("Gmsh file '" + path + "': unknown boundary id " +
                               std::to_string(id));
  }

  auto bbox = [&](auto&& corners_of, const std::vector<std::size_t>& list) {
    std::array<double, 6> b{};
    for (int d = 0; d < 3; ++d) {
      b[d] = std::numeric_limits<double>::infinity();
      b[d + 3] = -b[d];
    }
    for (std::size_t e : list) {
      for (std::uint32_t v : corners_of(e)) {
        for (int d = 0; d < 3; ++d) {
          b[d] = std::min(b[d], mesh.vertices[v][d]);
          b[d + 3] = std::max(b[d + 3], mesh.vertices[v][d]);
        }
      }
    }
    return b;
  };
  auto cell_corners = [&](std::size_t c) { return mesh.cells[c]; };
  auto face_corners = [&](std::size_t f) { return mesh.faces[f].vertices; };

  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    if (!out) {
      throw std::runtime_error("Gmsh file '" + path + "': cannot open '" + partial +
                               "' for writing");
    }
    out.precision(17);
    out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
    out << "$PhysicalNames\n" << volumes.size() + surfaces.size() << '\n';
    for (const auto& [id, list] : volumes)
      out << "3 " << id << " \"" << kMaterialNames[id - 1] << "\"\n";
    for (const auto& [id, list] : surfaces)
      out << "2 " << id << " \"" << kBoundaryNames[id - 1] << "\"\n";
    out << "$EndPhysicalNames\n";

    out << "$Entities\n0 0 " << surfaces.size() << ' ' << volumes.size() << '\n';
    for (const auto& [id, list] : surfaces) {
      const auto b = bbox(face_corners, list);
      out << id << ' ' << b[0] << ' ' << b[1] << ' ' << b[2] << ' ' << b[3] << ' ' << b[4] << ' '
          << b[5] << " 1 " << id << " 0\n";
    }
    for (const auto& [id, list] : volumes) {
      const auto b = bbox(cell_corners, list);
      out << id << ' ' << b[0] << ' ' << b[1] << ' ' << b[2] << ' ' << b[3] << ' ' << b[4] << ' '
          << b[5] << " 1 " << id << " 0\n";
    }
    out << "$EndEntities\n";

    // All nodes in one block on the first volume entity.
    const std::size_t nv = mesh.vertices.size();
    out << "$Nodes\n";
    if (volumes.empty() || nv == 0) {
      out << "0 0 0 0\n";
    } else {
      out << "1 " << nv << " 1 " << nv << '\n'
          << "3 " << volumes.begin()->first << " 0 " << nv << '\n';
      for (std::size_t v = 0; v < nv; ++v)
        out << v + 1 << '\n';
      for (const auto& x : mesh.vertices)
        out << x[0] << ' ' << x[1] << ' ' << x[2] << '\n';
    }
    out << "$EndNodes\n";

    // Element tags: cell c is c + 1, face f is cells + f + 1, so the reader restores the order.
    const std::size_t total = mesh.cells.size() + mesh.faces.size();
    out << "$Elements\n"
        << volumes.size() + surfaces.size() << ' ' << total << " 1 " << total << '\n';
    for (const auto& [id, list] : volumes) {
      out << "3 " << id << " 5 " << list.size() << '\n';
      for (std::size_t c : list) {
        out << c + 1;
        for (std::uint8_t v : detail::kHexToGmsh)
          out << ' ' << mesh.cells[c][v] + 1;
        out << '\n';
      }
    }
    for (const auto& [id, list] : surfaces) {
      out << "2 " << id << " 3 " << list.size() << '\n';
      for (std::size_t f : list) {
        out << mesh.cells.size() + f + 1;
        for (std::uint8_t v : detail::kQuadToCyclic)
          out << ' ' << mesh.faces[f].vertices[v] + 1;
        out << '\n';
      }
    }
    out << "$EndElements\n";
    out.close();
    if (!out) {
      std::remove(partial.c_str());
      throw std::runtime_error("Gmsh file '" + path + "': writing '" + partial + "' failed");
    }
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error("Gmsh file '" + path + "': cannot rename '" + partial + "' to it");
  }
}

}  // namespace tumbler::meshes
