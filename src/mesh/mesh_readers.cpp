// Strict mesh readers: every count is checked against the bytes left before anything is allocated or read.
#include "mesh/mesh_readers_internal.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

#include "bestpick/core/error.hpp"

namespace bestpick::mesh::internal {

namespace {

constexpr std::int64_t kMaxPolygonVertices = 1 << 16;  // a polygon longer than this is a corrupt count
constexpr std::size_t kMaxPlyHeaderBytes = 1 << 20;

[[noreturn]] void Fail(const std::string& what, const std::string& why) {
  throw InputError(what + ": not a readable mesh (" + why + ")");
}

std::string Count(std::int64_t n) { return std::to_string(n); }

// Collects vertices and fans of polygons, with the limits and the index checks of every format.
class Builder {
 public:
  Builder(RawMesh& out, std::string what) : out_(out), what_(std::move(what)) {}

  // Reserves for `count` vertices and polygons, no more than the bytes left could describe.
  void Reserve(std::int64_t vertices, std::int64_t polygons, std::size_t bytes_left, std::size_t bytes_each) {
    const auto fits = static_cast<std::int64_t>(bytes_left / std::max<std::size_t>(bytes_each, 1));
    out_.vertices.reserve(3 * static_cast<std::size_t>(std::min(vertices, fits)));
    out_.triangles.reserve(3 * static_cast<std::size_t>(std::min(polygons, fits)));
  }

  void AddVertex(double x, double y, double z) {
    if (NumVertices() >= kMaxMeshTriangles) TooLarge("vertices");
    // Single precision, as the first version's reader (assimp) had it: the content hashes stay the same.
    for (const double c : {x, y, z}) out_.vertices.push_back(static_cast<double>(static_cast<float>(c)));
  }

  std::int64_t NumVertices() const { return static_cast<std::int64_t>(out_.vertices.size() / 3); }

  // A polygon of n indices into the vertices (checked against `num_vertices`), as a fan of n − 2 triangles;
  // points and lines (n < 3) carry no surface and are skipped.
  void AddPolygon(const std::int64_t* index, std::int64_t n, std::int64_t num_vertices, const std::string& where) {
    for (std::int64_t i = 0; i < n; ++i)
      if (index[i] < 0 || index[i] >= num_vertices)
        Fail(what_, where + " refers to vertex " + Count(index[i]) + ", but there are " + Count(num_vertices));
    for (std::int64_t i = 2; i < n; ++i) {
      if (static_cast<std::int64_t>(out_.triangles.size() / 3) >= kMaxMeshTriangles) TooLarge("triangles");
      out_.triangles.push_back(static_cast<std::int32_t>(index[0]));
      out_.triangles.push_back(static_cast<std::int32_t>(index[i - 1]));
      out_.triangles.push_back(static_cast<std::int32_t>(index[i]));
    }
  }

  [[noreturn]] void TooLarge(const char* what) const {
    throw InputError(what_ + ": the file holds more than " + Count(kMaxMeshTriangles) + " " + what +
                     ", the limit of a mesh (50 million)");
  }

 private:
  RawMesh& out_;
  std::string what_;
};

// A text cursor: whitespace-separated tokens, lines counted for messages.
class Text {
 public:
  explicit Text(std::string_view bytes) : s_(bytes) {}

  bool AtEnd() {
    SkipSpace(true);
    return pos_ >= s_.size();
  }
  int line() const { return line_; }
  std::size_t left() const { return s_.size() - std::min(pos_, s_.size()); }

  // The next token on the current line (empty at its end), or across lines when `any_line`.
  std::string_view Token(bool any_line = false) {
    SkipSpace(any_line);
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !IsSpace(s_[pos_])) ++pos_;
    return s_.substr(start, pos_ - start);
  }

  // Skips to the start of the next line.
  void NextLine() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    if (pos_ < s_.size()) {
      ++pos_;
      ++line_;
    }
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
  void SkipSpace(bool any_line) {
    while (pos_ < s_.size() && IsSpace(s_[pos_]) && (any_line || s_[pos_] != '\n')) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view s_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// A whole token as a number, or false ("1,5" is not one).
bool ParseDouble(std::string_view token, double* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), *value);
  return error == std::errc() && end == token.data() + token.size();
}

bool ParseInt(std::string_view token, std::int64_t* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), *value);
  return error == std::errc() && end == token.data() + token.size();
}

double NumberOrFail(Text& text, const std::string& what, const char* field, bool any_line = false) {
  const std::string_view token = text.Token(any_line);
  double value = 0;
  if (!ParseDouble(token, &value))
    Fail(what, "line " + std::to_string(text.line()) + ": " + field + ": expected a number, got '" +
                   std::string(token.substr(0, 32)) + "'");
  return value;
}

std::int64_t IntOrFail(Text& text, const std::string& what, const char* field, bool any_line = false) {
  const std::string_view token = text.Token(any_line);
  std::int64_t value = 0;
  if (!ParseInt(token, &value))
    Fail(what, "line " + std::to_string(text.line()) + ": " + field + ": expected a whole number, got '" +
                   std::string(token.substr(0, 32)) + "'");
  return value;
}

// ---------------------------------------------------------------------------------------------------------------
// PLY

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ParsePlyType(std::string_view name, PlyType* type) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [text, t] : kTypes)
    if (name == text) {
      *type = t;
      return true;
    }
  return false;
}

std::size_t PlySize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8: return 1;
    case PlyType::kInt16:
    case PlyType::kUint16: return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kLittle, kBig };

// Binary values with bounds checks; `big` swaps bytes.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::size_t pos, bool big) : s_(bytes), pos_(pos), big_(big) {}
  std::size_t left() const { return s_.size() - pos_; }
  bool Read(PlyType type, double* value) {
    const std::size_t n = PlySize(type);
    if (left() < n) return false;
    unsigned char b[8];
    std::memcpy(b, s_.data() + pos_, n);
    pos_ += n;
    if (big_) std::reverse(b, b + n);
    switch (type) {
      case PlyType::kInt8: {
        std::int8_t v;
        std::memcpy(&v, b, 1);
        *value = v;
        break;
      }
      case PlyType::kUint8: {
        std::uint8_t v;
        std::memcpy(&v, b, 1);
        *value = v;
        break;
      }
      case PlyType::kInt16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        *value = v;
        break;
      }
      case PlyType::kUint16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        *value = v;
        break;
      }
      case PlyType::kInt32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        *value = v;
        break;
      }
      case PlyType::kUint32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        *value = v;
        break;
      }
      case PlyType::kFloat32: {
        float v;
        std::memcpy(&v, b, 4);
        *value = v;
        break;
      }
      case PlyType::kFloat64: {
        double v;
        std::memcpy(&v, b, 8);
        *value = v;
        break;
      }
    }
    return true;
  }

 private:
  std::string_view s_;
  std::size_t pos_;
  bool big_;
};

void ReadPly(std::string_view bytes, const std::string& what, RawMesh& out) {
  // The header: its lines up to end_header, within the first MiB (a cut header must not be searched forever).
  if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n") Fail(what, "a PLY file starts with 'ply'");
  const std::size_t limit = std::min(bytes.size(), kMaxPlyHeaderBytes);
  std::size_t end = std::string_view::npos;
  for (std::size_t at = bytes.find("end_header", 0); at != std::string_view::npos && at < limit;
       at = bytes.find("end_header", at + 1)) {
    if (at > 0 && bytes[at - 1] != '\n') continue;
    std::size_t eol = at + 10;
    while (eol < bytes.size() && (bytes[eol] == ' ' || bytes[eol] == '\r' || bytes[eol] == '\t')) ++eol;
    if (eol < bytes.size() && bytes[eol] == '\n') {
      end = eol + 1;
      break;
    }
  }
  if (end == std::string_view::npos) Fail(what, "the PLY header has no end_header line in its first MiB");

  Text header(bytes.substr(0, end));
  header.NextLine();  // "ply"
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  while (!header.AtEnd()) {
    const std::string_view keyword = header.Token();
    const std::string at = "header line " + std::to_string(header.line());
    if (keyword == "format") {
      const std::string_view kind = header.Token();
      if (kind == "ascii")
        format = PlyFormat::kAscii;
      else if (kind == "binary_little_endian")
        format = PlyFormat::kLittle;
      else if (kind == "binary_big_endian")
        format = PlyFormat::kBig;
      else
        Fail(what, at + ": unknown PLY format '" + std::string(kind.substr(0, 32)) + "'");
      have_format = true;
    } else if (keyword == "element") {
      PlyElement e;
      e.name = std::string(header.Token().substr(0, 64));
      e.count = IntOrFail(header, what, "element count");
      if (e.count < 0) Fail(what, at + ": element '" + e.name + "' has a negative count");
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) Fail(what, at + ": a property before any element");
      PlyProperty p;
      std::string_view type = header.Token();
      if (type == "list") {
        p.list = true;
        if (!ParsePlyType(header.Token(), &p.count_type) || !ParsePlyType(header.Token(), &p.type))
          Fail(what, at + ": a list property needs two known types");
        if (p.count_type == PlyType::kFloat32 || p.count_type == PlyType::kFloat64)
          Fail(what, at + ": a list's count must be an integer type");
      } else if (!ParsePlyType(type, &p.type)) {
        Fail(what, at + ": unknown property type '" + std::string(type.substr(0, 32)) + "'");
      }
      p.name = std::string(header.Token().substr(0, 64));
      elements.back().properties.push_back(p);
    } else if (keyword == "end_header") {
      break;
    } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
      Fail(what, at + ": unknown PLY header keyword '" + std::string(keyword.substr(0, 32)) + "'");
    }
    header.NextLine();
  }
  if (!have_format) Fail(what, "the PLY header has no format line");

  Builder build(out, what);
  const PlyElement* vertex_element = nullptr;
  for (const PlyElement& e : elements)
    if (e.name == "vertex") vertex_element = &e;
  if (!vertex_element) Fail(what, "the PLY file has no vertex element");
  int xyz[3] = {-1, -1, -1};
  for (size_t k = 0; k < vertex_element->properties.size(); ++k)
    for (int c = 0; c < 3; ++c)
      if (!vertex_element->properties[k].list && vertex_element->properties[k].name == std::string(1, "xyz"[c]))
        xyz[c] = static_cast<int>(k);
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) Fail(what, "the PLY vertex element lacks an x, y or z property");

  const std::string_view body = bytes.substr(end);
  BinaryReader binary(bytes, end, format == PlyFormat::kBig);
  Text text(body);
  const bool ascii = format == PlyFormat::kAscii;
  std::vector<double> values;
  std::vector<std::int64_t> polygon;
  for (const PlyElement& e : elements) {
    // The least each instance takes: its scalars and list counts (binary), or a character and a separator per
    // value (ASCII). A count the bytes left cannot hold is refused before anything is read.
    std::size_t least = 0;
    for (const PlyProperty& p : e.properties) least += ascii ? 2 : PlySize(p.list ? p.count_type : p.type);
    const std::size_t left = ascii ? text.left() : binary.left();
    if (least > 0 && static_cast<std::uint64_t>(e.count) > left / least)
      Fail(what, "element '" + e.name + "' declares " + Count(e.count) + " entries, more than the " +
                     Count(static_cast<std::int64_t>(left)) + " bytes left can hold");
    if (e.count > kMaxMeshTriangles && (e.name == "vertex" || e.name == "face"))
      build.TooLarge(e.name == "vertex" ? "vertices" : "faces");
    const bool is_vertex = &e == vertex_element, is_face = e.name == "face";
    if (least == 0) continue;  // an element without properties holds no data, however many it declares
    if (is_vertex) build.Reserve(e.count, 0, left, least);
    for (std::int64_t i = 0; i < e.count; ++i) {
      const std::string entry = "element '" + e.name + "' entry " + Count(i) + " of " + Count(e.count);
      values.clear();
      polygon.clear();
      bool have_polygon = false;
      for (const PlyProperty& p : e.properties) {
        const auto read = [&](PlyType type) {
          double v = 0;
          if (ascii) {
            const std::string_view token = text.Token(true);
            if (!ParseDouble(token, &v))
              Fail(what, entry + ": expected a number, got '" + std::string(token.substr(0, 32)) + "'");
          } else if (!binary.Read(type, &v)) {
            Fail(what, "the file ends in " + entry);
          }
          return v;
        };
        if (!p.list) {
          values.push_back(read(p.type));
          continue;
        }
        values.push_back(0);  // a list holds no scalar: keeps values[k] the k-th property's for xyz[]
        const double n = read(p.count_type);
        if (!(n >= 0 && n <= kMaxPolygonVertices) || n != std::floor(n))
          Fail(what,
               entry + ": a list of " + std::to_string(n) + " values, expected 0 to " + Count(kMaxPolygonVertices));
        const bool indices = is_face && !have_polygon && (p.name == "vertex_indices" || p.name == "vertex_index");
        have_polygon = have_polygon || indices;
        for (std::int64_t k = 0; k < static_cast<std::int64_t>(n); ++k) {
          const double v = read(p.type);
          if (!indices) continue;
          if (v != std::floor(v)) Fail(what, entry + ": a vertex index must be whole, got " + std::to_string(v));
          polygon.push_back(static_cast<std::int64_t>(std::max(-1.0, std::min(v, 9.0e18))));
        }
      }
      if (is_vertex) {
        build.AddVertex(values[xyz[0]], values[xyz[1]], values[xyz[2]]);
      } else if (have_polygon) {
        // Against the vertices read so far: faces before the vertices are refused, not read out of range.
        build.AddPolygon(polygon.data(), static_cast<std::int64_t>(polygon.size()), build.NumVertices(), entry);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------------------------
// STL

void ReadStl(std::string_view bytes, const std::string& what, RawMesh& out) {
  Builder build(out, what);
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    const std::uint64_t needed = 84 + 50 * static_cast<std::uint64_t>(n);
    const bool ascii = bytes.substr(0, 5) == "solid" && needed != bytes.size();
    if (!ascii) {
      if (needed > bytes.size())
        Fail(what, "a binary STL of " + Count(n) + " triangles needs " + Count(static_cast<std::int64_t>(needed)) +
                       " bytes, the file has " + Count(static_cast<std::int64_t>(bytes.size())));
      if (n > kMaxMeshTriangles) build.TooLarge("triangles");
      build.Reserve(3 * std::int64_t{n}, n, bytes.size(), 1);
      for (std::uint32_t t = 0; t < n; ++t) {
        const char* facet = bytes.data() + 84 + 50 * static_cast<std::size_t>(t) + 12;  // after the normal
        for (int c = 0; c < 3; ++c) {
          float p[3];
          std::memcpy(p, facet + 12 * c, 12);
          build.AddVertex(p[0], p[1], p[2]);
        }
        const std::int64_t corners[3] = {3 * std::int64_t{t}, 3 * std::int64_t{t} + 1, 3 * std::int64_t{t} + 2};
        build.AddPolygon(corners, 3, build.NumVertices(), "triangle " + Count(t));
      }
      return;
    }
  } else if (bytes.substr(0, 5) != "solid") {
    Fail(what, "a binary STL has at least 84 bytes and an ASCII one starts with 'solid'");
  }
  // ASCII: solid, then facets of three vertices each, endsolid; several solids may follow each other.
  Text text(bytes);
  const auto expect = [&](const char* keyword) {
    const std::string_view token = text.Token(true);
    if (token != keyword)
      Fail(what, "line " + std::to_string(text.line()) + ": expected '" + keyword + "', got '" +
                     std::string(token.substr(0, 32)) + "'");
  };
  while (!text.AtEnd()) {
    expect("solid");
    text.NextLine();  // the solid's name
    for (;;) {
      const std::string_view token = text.Token(true);
      if (token == "endsolid") {
        text.NextLine();
        break;
      }
      if (token != "facet")
        Fail(what, "line " + std::to_string(text.line()) + ": expected 'facet' or 'endsolid', got '" +
                       std::string(token.substr(0, 32)) + "'");
      text.NextLine();  // "normal nx ny nz": recomputed from the corners
      expect("outer");
      expect("loop");
      for (int c = 0; c < 3; ++c) {
        expect("vertex");
        const double x = NumberOrFail(text, what, "vertex x", true), y = NumberOrFail(text, what, "vertex y", true),
                     z = NumberOrFail(text, what, "vertex z", true);
        build.AddVertex(x, y, z);
      }
      expect("endloop");
      expect("endfacet");
      const std::int64_t v = build.NumVertices();
      const std::int64_t corners[3] = {v - 3, v - 2, v - 1};
      build.AddPolygon(corners, 3, v, "a facet");
    }
  }
}

// ---------------------------------------------------------------------------------------------------------------
// OBJ: v and f lines; everything else (normals, texture coordinates, groups, materials, lines, points) is skipped.

void ReadObj(std::string_view bytes, const std::string& what, RawMesh& out) {
  Builder build(out, what);
  Text text(bytes);
  std::vector<std::int64_t> polygon;
  std::vector<std::pair<std::vector<std::int64_t>, int>> faces;  // indices as written, and their line
  while (!text.AtEnd()) {
    const std::string_view keyword = text.Token();
    if (keyword == "v") {
      const double x = NumberOrFail(text, what, "x"), y = NumberOrFail(text, what, "y"),
                   z = NumberOrFail(text, what, "z");
      build.AddVertex(x, y, z);
    } else if (keyword == "f") {
      polygon.clear();
      for (std::string_view ref = text.Token(); !ref.empty(); ref = text.Token()) {
        std::int64_t index = 0;
        if (!ParseInt(ref.substr(0, ref.find('/')), &index) || index == 0)
          Fail(what, "line " + std::to_string(text.line()) + ": '" + std::string(ref.substr(0, 32)) +
                         "' is not a vertex reference");
        // Negative: relative to the vertices defined so far.
        polygon.push_back(index > 0 ? index - 1 : build.NumVertices() + index);
        if (static_cast<std::int64_t>(polygon.size()) > kMaxPolygonVertices)
          Fail(what, "line " + std::to_string(text.line()) + ": a face of more than " + Count(kMaxPolygonVertices) +
                         " vertices");
      }
      faces.push_back({polygon, text.line()});
      if (static_cast<std::int64_t>(faces.size()) > kMaxMeshTriangles) build.TooLarge("faces");
    }
    text.NextLine();
  }
  // Faces may name vertices defined after them: checked once all are known.
  for (const auto& [indices, line] : faces)
    build.AddPolygon(indices.data(), static_cast<std::int64_t>(indices.size()), build.NumVertices(),
                     "the face of line " + std::to_string(line));
}

// ---------------------------------------------------------------------------------------------------------------
// OFF: "OFF", the counts "vertices faces edges", the vertices, then "n i1 … in" per face (colours after ignored).

void ReadOff(std::string_view bytes, const std::string& what, RawMesh& out) {
  Builder build(out, what);
  Text text(bytes);
  const auto skip_comments = [&] {
    while (!text.AtEnd()) {
      Text probe = text;
      if (probe.Token(true).substr(0, 1) != "#") return;
      text.Token(true);
      text.NextLine();
    }
  };
  skip_comments();
  const std::string_view magic = text.Token(true);
  if (magic != "OFF" && magic != "COFF" && magic != "NOFF" && magic != "CNOFF")
    Fail(what, "an OFF file starts with 'OFF'");
  skip_comments();
  const std::int64_t nv = IntOrFail(text, what, "vertex count", true), nf = IntOrFail(text, what, "face count", true);
  text.NextLine();
  if (nv < 0 || nf < 0) Fail(what, "negative counts");
  if (nv > kMaxMeshTriangles) build.TooLarge("vertices");
  if (nf > kMaxMeshTriangles) build.TooLarge("faces");
  // Each vertex takes at least 6 characters ("0 0 0\n"), each face 8 ("3 0 1 2\n").
  if (static_cast<std::uint64_t>(nv) * 6 + static_cast<std::uint64_t>(nf) * 8 > text.left())
    Fail(what, "it declares " + Count(nv) + " vertices and " + Count(nf) + " faces, more than the " +
                   Count(static_cast<std::int64_t>(text.left())) + " bytes left can hold");
  build.Reserve(nv, nf, text.left(), 6);
  for (std::int64_t i = 0; i < nv; ++i) {
    skip_comments();
    const double x = NumberOrFail(text, what, "x", true), y = NumberOrFail(text, what, "y", true),
                 z = NumberOrFail(text, what, "z", true);
    build.AddVertex(x, y, z);
    text.NextLine();
  }
  std::vector<std::int64_t> polygon;
  for (std::int64_t f = 0; f < nf; ++f) {
    skip_comments();
    const std::int64_t n = IntOrFail(text, what, "face size", true);
    if (n < 0 || n > kMaxPolygonVertices) Fail(what, "face " + Count(f) + " has " + Count(n) + " vertices");
    polygon.resize(static_cast<std::size_t>(n));
    for (std::int64_t k = 0; k < n; ++k) polygon[static_cast<std::size_t>(k)] = IntOrFail(text, what, "vertex index");
    build.AddPolygon(polygon.data(), n, nv, "face " + Count(f));
    text.NextLine();
  }
}

}  // namespace

bool ReadsExtension(const std::string& extension) {
  return extension == ".ply" || extension == ".stl" || extension == ".obj" || extension == ".off";
}

RawMesh ReadMeshBytes(const std::string& bytes, const std::string& extension, const std::string& what) {
  RawMesh out;
  const std::string_view view(bytes);
  if (extension == ".ply")
    ReadPly(view, what, out);
  else if (extension == ".stl")
    ReadStl(view, what, out);
  else if (extension == ".obj")
    ReadObj(view, what, out);
  else if (extension == ".off")
    ReadOff(view, what, out);
  else
    Fail(what, "no reader of our own for '" + extension + "'");
  return out;
}

}  // namespace bestpick::mesh::internal
