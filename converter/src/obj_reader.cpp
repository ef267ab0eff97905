// Wavefront OBJ reader: v (with optional r g b), vt, vn and f in every index
// form (v, v/vt, v//vn, v/vt/vn, negative = relative). All faces of all
// groups and objects go into one Primitive; polygons are fan-triangulated.
//
// OBJ indexes positions, texture coordinates and normals separately, glTF
// does not. When no face uses vt or vn, the vertices are exactly the file's
// v lines, in order (unreferenced ones included). Otherwise a vertex is a
// distinct (v, vt, vn) triple, numbered in order of first use.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "pwmesh/file_io.h"
#include "pwmesh/scene_reader.h"
#include "single_mesh_scene.h"
#include "text_cursor.h"

namespace pwmesh {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
// Every index must fit in a uint32 triangle list, with kNone to spare.
constexpr uint64_t kMaxElements = uint64_t(kNone) - 1;

struct Corner {
  uint32_t v, vt, vn;  // 0-based; vt and vn may be kNone
  bool operator==(const Corner& o) const { return v == o.v && vt == o.vt && vn == o.vn; }
};

struct CornerHash {
  size_t operator()(const Corner& c) const {
    uint64_t h = c.v * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t(c.vt) << 32 | c.vn) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    return size_t(h ^ (h >> 29));
  }
};

// Everything one pass over the text collects; vertices are built afterwards,
// because faces may use v lines that come after them.
struct ObjData {
  std::vector<float> positions;  // 3 per v line
  std::vector<float> colors;     // 3 per v line, or empty if no v line has a colour
  std::vector<float> texcoords;  // 2 per vt line (u, v as in the file)
  std::vector<float> normals;    // 3 per vn line
  std::vector<Corner> corners;
  std::vector<uint32_t> faceEnd;   // one past each face's last corner
  std::vector<uint32_t> faceLine;  // source line of each face, for errors

  uint64_t verticesWithoutColor = 0;  // v lines without r g b in a file where some have them
  uint64_t homogeneousW = 0;          // v lines with a fourth (w) value
  uint64_t shortFaces = 0;            // f lines with fewer than 3 corners
  std::set<std::string> groups, objects;
  std::map<std::string, uint64_t> skipped;  // statement kind -> count (ignored or dropped)
};

class ObjParser {
 public:
  explicit ObjParser(std::string_view text) : cur_(text) {}

  Status parse() {
    while (!cur_.atEnd()) {
      cur_.skipBlanks();
      if (cur_.atLineEnd()) {
        cur_.nextLine();
        continue;
      }
      std::string_view kw = cur_.word();
      Status st;
      if (kw == "v") st = parseVertex();
      else if (kw == "vt") st = parseTexcoord();
      else if (kw == "vn") st = parseNormal();
      else if (kw == "f") st = parseFace();
      else if (kw[0] == '#') {}  // comment
      else if (kw == "g") data.groups.insert(restOfLine());
      else if (kw == "o") data.objects.insert(restOfLine());
      else st = skipStatement(kw);
      PWMESH_RETURN_IF_ERROR(st);
      cur_.nextLine();
    }
    return Status::ok();
  }

  ObjData data;

 private:
  Status error(const std::string& message) const {
    return errorStatus(StatusCode::ParseError, "line " + std::to_string(cur_.line()) + ": " + message);
  }

  // The numbers after a keyword, up to the end of the line or a '#' comment.
  template <int kMax>
  Result<int> readNumbers(std::string_view kw, float (&out)[kMax]) {
    int n = 0;
    for (;;) {
      cur_.skipBlanks();
      if (cur_.atLineEnd() || cur_.peek() == '#') break;
      std::string_view w = cur_.word();
      if (n == kMax) return error("'" + std::string(kw) + "' has more than " + std::to_string(kMax) + " values");
      if (w == "\\") return error("line continuation ('\\') is not supported");
      if (!parseFloat(w, out[n])) return error("expected a number, found " + quoteWord(w));
      if (!std::isfinite(out[n])) return error("'" + std::string(kw) + "' has a non-finite value " + quoteWord(w));
      ++n;
    }
    return n;
  }

  Status parseVertex() {
    float v[6];
    Result<int> n = readNumbers("v", v);
    if (!n) return n.status();
    if (*n < 3 || *n == 5) return error("'v' needs x y z, x y z w or x y z r g b; found " + std::to_string(*n) + " values");
    if (data.positions.size() / 3 >= kMaxElements) return error("too many vertices");
    data.positions.insert(data.positions.end(), v, v + 3);
    if (*n == 4) ++data.homogeneousW;
    if (*n == 6) {
      // The first coloured vertex: the ones before it had none.
      if (data.colors.empty()) {
        data.verticesWithoutColor = data.positions.size() / 3 - 1;
        data.colors.assign(data.positions.size() - 3, 1.0f);
      }
      data.colors.insert(data.colors.end(), v + 3, v + 6);
    } else if (!data.colors.empty()) {
      ++data.verticesWithoutColor;
      data.colors.insert(data.colors.end(), {1.0f, 1.0f, 1.0f});
    }
    return Status::ok();
  }

  Status parseTexcoord() {
    float t[3] = {0, 0, 0};
    Result<int> n = readNumbers("vt", t);
    if (!n) return n.status();
    if (*n < 1) return error("'vt' needs at least a u value");
    if (data.texcoords.size() / 2 >= kMaxElements) return error("too many texture coordinates");
    data.texcoords.insert(data.texcoords.end(), {t[0], t[1]});
    return Status::ok();
  }

  Status parseNormal() {
    float v[3];
    Result<int> n = readNumbers("vn", v);
    if (!n) return n.status();
    if (*n != 3) return error("'vn' needs x y z; found " + std::to_string(*n) + " values");
    if (data.normals.size() / 3 >= kMaxElements) return error("too many normals");
    data.normals.insert(data.normals.end(), v, v + 3);
    return Status::ok();
  }

  // Turns a 1-based or negative (relative) OBJ index into a 0-based one.
  // Positive indices are checked against the final counts later.
  Status resolve(int64_t index, uint64_t definedSoFar, const char* what, uint32_t& out) const {
    if (index == 0) return error(std::string("face uses ") + what + " 0, but OBJ indices start at 1");
    if (index < 0) {
      if (uint64_t(-(index + 1)) >= definedSoFar)
        return error(std::string("face uses ") + what + " " + std::to_string(index) + ", but only " +
                     std::to_string(definedSoFar) + " are defined before it");
      out = uint32_t(definedSoFar - uint64_t(-(index + 1)) - 1);
      return Status::ok();
    }
    if (uint64_t(index) > kMaxElements)
      return error(std::string("face uses ") + what + " " + std::to_string(index) + ", beyond the supported 2^32 - 2");
    out = uint32_t(index - 1);
    return Status::ok();
  }

  Status parseCorner(std::string_view w, Corner& c) const {
    const char* p = w.data();
    const char* e = p + w.size();
    auto bad = [&] { return error("bad face vertex " + quoteWord(w)); };
    auto readIndex = [&](const char* what, uint64_t count, uint32_t& out) -> Status {
      int64_t value = 0;
      if (p < e && *p == '+') ++p;
      auto r = std::from_chars(p, e, value);
      if (r.ec != std::errc()) return bad();
      p = r.ptr;
      return resolve(value, count, what, out);
    };
    c = {kNone, kNone, kNone};
    PWMESH_RETURN_IF_ERROR(readIndex("vertex", data.positions.size() / 3, c.v));
    if (p < e && *p == '/') {
      ++p;
      if (p < e && *p != '/') PWMESH_RETURN_IF_ERROR(readIndex("texture coordinate", data.texcoords.size() / 2, c.vt));
      if (p < e && *p == '/') {
        ++p;
        PWMESH_RETURN_IF_ERROR(readIndex("normal", data.normals.size() / 3, c.vn));
      }
    }
    if (p != e) return bad();
    return Status::ok();
  }

  Status parseFace() {
    size_t first = data.corners.size();
    for (;;) {
      cur_.skipBlanks();
      if (cur_.atLineEnd() || cur_.peek() == '#') break;
      std::string_view w = cur_.word();
      if (w == "\\") return error("line continuation ('\\') is not supported");
      Corner c;
      PWMESH_RETURN_IF_ERROR(parseCorner(w, c));
      data.corners.push_back(c);
    }
    size_t n = data.corners.size() - first;
    if (n < 3) {
      data.corners.resize(first);
      ++data.shortFaces;
      return Status::ok();
    }
    if (data.corners.size() > kMaxElements) return error("too many face corners");
    data.faceEnd.push_back(uint32_t(data.corners.size()));
    data.faceLine.push_back(uint32_t(cur_.line() < kNone ? cur_.line() : kNone));
    return Status::ok();
  }

  std::string restOfLine() {
    cur_.skipBlanks();
    std::string_view w = cur_.word();
    std::string name(w);
    for (;;) {
      cur_.skipBlanks();
      if (cur_.atLineEnd()) break;
      name += ' ';
      name += cur_.word();
    }
    return name;
  }

  // Statements pwmesh does not read. OBJ keywords are printable ASCII; other
  // bytes mean this is not an OBJ file at all (binary data, say).
  Status skipStatement(std::string_view kw) {
    for (char ch : kw) {
      unsigned char c = static_cast<unsigned char>(ch);
      if (c < 0x20 || c >= 0x7f) return error("unexpected binary data " + quoteWord(kw) + "; this is not an OBJ text file");
    }
    auto it = data.skipped.find(std::string(kw));
    if (it != data.skipped.end()) {
      ++it->second;
    } else {
      constexpr size_t kMaxKinds = 32;
      if (data.skipped.size() >= kMaxKinds) return error("too many unknown statements (" + quoteWord(kw) + "); is this an OBJ file?");
      data.skipped.emplace(std::string(kw), 1);
    }
    return Status::ok();
  }

  TextCursor cur_;
};

std::string plural(uint64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

void addSkippedWarnings(const ObjData& d, std::vector<std::string>& w) {
  for (const auto& [kind, count] : d.skipped) {
    std::string lines = plural(count, ("'" + kind + "' line").c_str(), ("'" + kind + "' lines").c_str());
    if (kind == "mtllib" || kind == "usemtl")
      w.push_back("ignored " + lines + ": materials are not read from OBJ files");
    else if (kind == "s")
      w.push_back("ignored " + lines + ": smoothing groups are not read");
    else if (kind == "l")
      w.push_back("dropped " + lines + ": line elements are not triangles, and an OBJ file has no document to keep them in");
    else if (kind == "p")
      w.push_back("dropped " + lines + ": point elements are not triangles, and an OBJ file has no document to keep them in");
    else
      w.push_back("ignored " + lines + ": unsupported OBJ statement");
  }
}

Status checkFaceIndices(const ObjData& d) {
  const uint64_t nv = d.positions.size() / 3, nvt = d.texcoords.size() / 2, nvn = d.normals.size() / 3;
  size_t begin = 0;
  for (size_t f = 0; f < d.faceEnd.size(); ++f) {
    std::string where = "line " + std::to_string(d.faceLine[f]) + ": face";
    for (size_t i = begin; i < d.faceEnd[f]; ++i) {
      const Corner& c = d.corners[i];
      if (c.v >= nv) return errorStatus(StatusCode::Corrupt, vertexOutOfRange(where, int64_t(c.v) + 1, nv));
      if (c.vt != kNone && c.vt >= nvt)
        return errorStatus(StatusCode::Corrupt, where + " uses texture coordinate " + std::to_string(uint64_t(c.vt) + 1) +
                                                    ", but only " + std::to_string(nvt) + " exist");
      if (c.vn != kNone && c.vn >= nvn)
        return errorStatus(StatusCode::Corrupt, where + " uses normal " + std::to_string(uint64_t(c.vn) + 1) +
                                                    ", but only " + std::to_string(nvn) + " exist");
    }
    begin = d.faceEnd[f];
  }
  return Status::ok();
}

// Fan-triangulates every face; vertexOf maps a corner number to its vertex.
template <class VertexOf>
std::vector<uint32_t> triangulate(const ObjData& d, VertexOf vertexOf) {
  std::vector<uint32_t> indices;
  indices.reserve((d.corners.size() - 2 * d.faceEnd.size()) * 3);
  size_t begin = 0;
  for (uint32_t end : d.faceEnd) {
    for (size_t i = begin + 1; i + 1 < end; ++i) {
      indices.push_back(vertexOf(begin));
      indices.push_back(vertexOf(i));
      indices.push_back(vertexOf(i + 1));
    }
    begin = end;
  }
  return indices;
}

VertexAttribute floatAttribute(const char* name, int components) {
  VertexAttribute a;
  a.name = name;
  a.components = components;
  a.sourceType = ComponentType::Float;
  return a;
}

Result<Scene> buildScene(const std::string& path, ObjData& d) {
  PWMESH_RETURN_IF_ERROR(checkFaceIndices(d));
  std::vector<std::string> warnings;
  bool usesTexcoords = false, usesNormals = false;
  uint64_t cornersWithoutTexcoord = 0, cornersWithoutNormal = 0;
  for (const Corner& c : d.corners) {
    usesTexcoords |= c.vt != kNone;
    usesNormals |= c.vn != kNone;
  }
  for (const Corner& c : d.corners) {
    cornersWithoutTexcoord += usesTexcoords && c.vt == kNone;
    cornersWithoutNormal += usesNormals && c.vn == kNone;
  }
  if (!d.texcoords.empty() && !usesTexcoords)
    warnings.push_back("ignored " + plural(d.texcoords.size() / 2, "texture coordinate ('vt')", "texture coordinates ('vt')") +
                       " that no face uses");
  if (!d.normals.empty() && !usesNormals)
    warnings.push_back("ignored " + plural(d.normals.size() / 3, "normal ('vn')", "normals ('vn')") + " that no face uses");

  Primitive prim;
  const bool hasColors = !d.colors.empty();
  if (!usesTexcoords && !usesNormals) {
    // The vertices are the v lines, so counts and order match the file.
    prim.positions = std::move(d.positions);
    prim.indices = triangulate(d, [&](size_t i) { return d.corners[i].v; });
    if (hasColors) {
      VertexAttribute color = floatAttribute("COLOR_0", 3);
      color.values = std::move(d.colors);
      prim.attributes.push_back(std::move(color));
    }
  } else {
    // One vertex per distinct (v, vt, vn), in order of first use.
    std::unordered_map<Corner, uint32_t, CornerHash> vertexOfCorner;
    vertexOfCorner.reserve(d.corners.size());
    std::vector<uint32_t> cornerVertex(d.corners.size());
    std::vector<Corner> vertexSource;
    for (size_t i = 0; i < d.corners.size(); ++i) {
      auto [it, isNew] = vertexOfCorner.emplace(d.corners[i], uint32_t(vertexSource.size()));
      if (isNew) vertexSource.push_back(d.corners[i]);
      cornerVertex[i] = it->second;
    }
    prim.indices = triangulate(d, [&](size_t i) { return cornerVertex[i]; });
    VertexAttribute normal = floatAttribute("NORMAL", 3), texcoord = floatAttribute("TEXCOORD_0", 2),
                    color = floatAttribute("COLOR_0", 3);
    std::vector<char> positionUsed(d.positions.size() / 3, 0);
    prim.positions.reserve(vertexSource.size() * 3);
    for (const Corner& c : vertexSource) {
      positionUsed[c.v] = 1;
      prim.positions.insert(prim.positions.end(), &d.positions[3 * size_t(c.v)], &d.positions[3 * size_t(c.v)] + 3);
      if (usesNormals) {
        if (c.vn == kNone) normal.values.insert(normal.values.end(), {0.0f, 0.0f, 1.0f});
        else normal.values.insert(normal.values.end(), &d.normals[3 * size_t(c.vn)], &d.normals[3 * size_t(c.vn)] + 3);
      }
      if (usesTexcoords) {
        // OBJ puts t = 0 at the bottom of the image, glTF at the top.
        if (c.vt == kNone) texcoord.values.insert(texcoord.values.end(), {0.0f, 0.0f});
        else texcoord.values.insert(texcoord.values.end(), {d.texcoords[2 * size_t(c.vt)], 1.0f - d.texcoords[2 * size_t(c.vt) + 1]});
      }
      if (hasColors) color.values.insert(color.values.end(), &d.colors[3 * size_t(c.v)], &d.colors[3 * size_t(c.v)] + 3);
    }
    if (usesNormals) prim.attributes.push_back(std::move(normal));
    if (usesTexcoords) prim.attributes.push_back(std::move(texcoord));
    if (hasColors) prim.attributes.push_back(std::move(color));
    uint64_t unused = 0;
    for (char used : positionUsed) unused += !used;
    if (unused)
      warnings.push_back("dropped " + plural(unused, "vertex ('v')", "vertices ('v')") +
                         " that no face uses (vertices are built from the v/vt/vn triples of the faces)");
    if (cornersWithoutTexcoord)
      warnings.push_back(plural(cornersWithoutTexcoord, "face corner has", "face corners have") +
                         " no texture coordinate; TEXCOORD_0 is (0, 0) there");
    if (cornersWithoutNormal)
      warnings.push_back(plural(cornersWithoutNormal, "face corner has", "face corners have") + " no normal; NORMAL is (0, 0, 1) there");
  }

  if (d.verticesWithoutColor)
    warnings.push_back(plural(d.verticesWithoutColor, "vertex has", "vertices have") + " no colour while others do; COLOR_0 is white there");
  if (d.homogeneousW) warnings.push_back("ignored the w coordinate of " + plural(d.homogeneousW, "vertex", "vertices"));
  if (d.groups.size() > 1 || d.objects.size() > 1)
    warnings.push_back("merged the faces of " + plural(d.groups.size(), "group", "groups") + " and " +
                       plural(d.objects.size(), "object", "objects") + " into one primitive");
  addSkippedWarnings(d, warnings);
  warnShortFaces(warnings, d.shortFaces);
  return finishSingleMeshScene(path, "obj", std::move(prim), std::move(warnings));
}

}  // namespace

Result<Scene> readObj(const std::string& path) {
  Result<std::string> bytes = loadFileBytes(path);
  if (!bytes) return bytes.status();
  if (bytes->empty()) return errorStatus(StatusCode::ParseError, path + ": the file is empty");
  ObjParser parser(*bytes);
  Status st = parser.parse();
  if (!st) return st.withContext(path);
  Result<Scene> scene = buildScene(path, parser.data);
  if (!scene) return scene.status().withContext(path);
  return scene;
}

}  // namespace pwmesh
