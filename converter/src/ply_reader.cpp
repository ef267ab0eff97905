// PLY reader (ascii, binary_little_endian, binary_big_endian).
//
// vertex: x y z -> POSITION, nx ny nz -> NORMAL, red green blue [alpha] ->
// COLOR_0 (uchar and ushort normalized to [0, 1]), u v / s t / texture_u
// texture_v / texture_s texture_t -> TEXCOORD_0 (t flipped, as for OBJ).
// face: the vertex_indices (or vertex_index) list, fan-triangulated.
// tristrips: vertex_indices lists with -1 restarts, alternating winding.
// Every other element and property is skipped, lists included.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "pwmesh/file_io.h"
#include "ply_header.h"
#include "pwmesh/scene_reader.h"
#include "single_mesh_scene.h"
#include "text_cursor.h"

namespace pwmesh {
namespace {

constexpr uint64_t kMaxVertices = 0xFFFFFFFEull;  // indices are uint32

// Bounds-checked reading of binary PLY values, in either byte order.
class BinarySource {
 public:
  BinarySource(std::string_view data, bool bigEndian)
      : data_(reinterpret_cast<const unsigned char*>(data.data())), size_(data.size()), bigEndian_(bigEndian) {}

  bool read(PlyType type, double& out) {
    uint64_t raw = 0;
    if (!readRaw(type, raw)) return false;
    switch (type) {
      case PlyType::Int8: out = static_cast<int8_t>(static_cast<uint8_t>(raw)); break;
      case PlyType::UInt8: out = static_cast<uint8_t>(raw); break;
      case PlyType::Int16: out = static_cast<int16_t>(static_cast<uint16_t>(raw)); break;
      case PlyType::UInt16: out = static_cast<uint16_t>(raw); break;
      case PlyType::Int32: out = static_cast<int32_t>(static_cast<uint32_t>(raw)); break;
      case PlyType::UInt32: out = static_cast<uint32_t>(raw); break;
      case PlyType::Float32: {
        uint32_t bits = static_cast<uint32_t>(raw);
        float f;
        std::memcpy(&f, &bits, sizeof f);
        out = f;
        break;
      }
      case PlyType::Float64: std::memcpy(&out, &raw, sizeof out); break;
    }
    return true;
  }
  // Integer types only (the header parser and the readers make sure).
  bool readInteger(PlyType type, int64_t& out) {
    double d = 0;
    if (!read(type, d)) return false;
    out = static_cast<int64_t>(d);  // exact: every PLY integer type fits a double
    return true;
  }
  bool skip(PlyType type, uint64_t count = 1) {
    uint64_t n = uint64_t(plyTypeSize(type));
    if (count > (size_ - pos_) / n) return false;
    pos_ += size_t(count * n);
    return true;
  }
  Status failure(const std::string& where) const {
    return errorStatus(StatusCode::Truncated, "the file ends inside " + where);
  }
  size_t remaining() const { return size_ - pos_; }
  void addTrailingWarning(std::vector<std::string>& warnings) const {
    if (pos_ < size_) warnings.push_back("ignored " + std::to_string(size_ - pos_) + " bytes after the last element");
  }

 private:
  bool readRaw(PlyType type, uint64_t& raw) {
    size_t n = size_t(plyTypeSize(type));
    if (size_ - pos_ < n) return false;
    const unsigned char* p = data_ + pos_;
    for (size_t i = 0; i < n; ++i) raw = (raw << 8) | p[bigEndian_ ? i : n - 1 - i];
    pos_ += n;
    return true;
  }

  const unsigned char* data_;
  size_t size_;
  size_t pos_ = 0;
  bool bigEndian_;
};

// Whitespace-separated ASCII PLY values; entries need not be one per line.
class AsciiSource {
 public:
  AsciiSource(std::string_view data, size_t firstLine) : cur_(data), firstLine_(firstLine) {}

  bool read(PlyType type, double& out) {
    std::string_view w = nextWord();
    if (w.empty()) return false;
    bool ok;
    if (type == PlyType::Float32) {
      float f = 0;
      ok = parseFloat(w, f);
      out = f;
    } else {
      ok = parseDouble(w, out);
    }
    if (!ok) bad_ = w;
    return ok;
  }
  bool readInteger(PlyType, int64_t& out) {
    std::string_view w = nextWord();
    if (w.empty()) return false;
    if (!parseInt(w, out)) {
      bad_ = w;
      return false;
    }
    return true;
  }
  bool skip(PlyType, uint64_t count = 1) {
    for (uint64_t i = 0; i < count; ++i)
      if (nextWord().empty()) return false;
    return true;
  }
  size_t remaining() const { return cur_.remaining(); }
  Status failure(const std::string& where) const {
    if (bad_.empty()) return errorStatus(StatusCode::Truncated, "the file ends inside " + where);
    return errorStatus(StatusCode::ParseError, "line " + std::to_string(cur_.line() + firstLine_ - 1) + ": bad value " +
                                                   quoteWord(bad_) + " in " + where);
  }
  void addTrailingWarning(std::vector<std::string>& warnings) {
    cur_.skipWhitespace();
    if (!cur_.atEnd()) warnings.push_back("ignored the text after the last element (from line " +
                                          std::to_string(cur_.line() + firstLine_ - 1) + ")");
  }

 private:
  std::string_view nextWord() {
    cur_.skipWhitespace();
    return cur_.word();
  }

  TextCursor cur_;
  size_t firstLine_;
  std::string_view bad_;
};

// Which vertex properties feed which attribute.
enum Slot { kX, kY, kZ, kNx, kNy, kNz, kRed, kGreen, kBlue, kAlpha, kU, kV, kSlotCount, kIgnored = -1 };

struct VertexLayout {
  std::vector<int> slotOf;  // per property
  bool normals = false, colors = false, alpha = false, texcoords = false;
  PlyType colorType[4] = {};
  std::vector<std::string> ignored;  // property names
};

// The first pair of names present in the element, or false.
bool findPair(const PlyElement& e, const char* const (*pairs)[2], size_t count, int& first, int& second) {
  for (size_t i = 0; i < count; ++i) {
    int a = e.findProperty(pairs[i][0]), b = e.findProperty(pairs[i][1]);
    if (a >= 0 && b >= 0 && !e.properties[size_t(a)].isList && !e.properties[size_t(b)].isList) {
      first = a;
      second = b;
      return true;
    }
  }
  return false;
}

Result<VertexLayout> planVertices(const PlyElement& e, std::vector<std::string>& warnings) {
  VertexLayout l;
  l.slotOf.assign(e.properties.size(), kIgnored);
  auto scalar = [&](const char* name) {
    int i = e.findProperty(name);
    return i >= 0 && !e.properties[size_t(i)].isList ? i : -1;
  };
  int x = scalar("x"), y = scalar("y"), z = scalar("z");
  if (x < 0 || y < 0 || z < 0) return errorStatus(StatusCode::ParseError, "the vertex element has no x, y and z properties");
  l.slotOf[size_t(x)] = kX;
  l.slotOf[size_t(y)] = kY;
  l.slotOf[size_t(z)] = kZ;
  for (int i : {x, y, z})
    if (e.properties[size_t(i)].type == PlyType::Float64) {
      warnings.push_back("rounded double-precision vertex positions to float");
      break;
    }

  int nx = scalar("nx"), ny = scalar("ny"), nz = scalar("nz");
  if (nx >= 0 && ny >= 0 && nz >= 0) {
    l.normals = true;
    l.slotOf[size_t(nx)] = kNx;
    l.slotOf[size_t(ny)] = kNy;
    l.slotOf[size_t(nz)] = kNz;
  }

  int rgba[4] = {scalar("red"), scalar("green"), scalar("blue"), scalar("alpha")};
  if (rgba[0] < 0) {
    rgba[0] = scalar("diffuse_red");
    rgba[1] = scalar("diffuse_green");
    rgba[2] = scalar("diffuse_blue");
    rgba[3] = scalar("diffuse_alpha");
  }
  if (rgba[0] >= 0 && rgba[1] >= 0 && rgba[2] >= 0) {
    bool supported = true;
    for (int c = 0; c < 4; ++c) {
      if (rgba[c] < 0) continue;
      PlyType t = e.properties[size_t(rgba[c])].type;
      supported &= t == PlyType::UInt8 || t == PlyType::UInt16 || t == PlyType::Float32 || t == PlyType::Float64;
      l.colorType[c] = t;
    }
    if (supported) {
      l.colors = true;
      l.alpha = rgba[3] >= 0;
      for (int c = 0; c < 4; ++c)
        if (rgba[c] >= 0) l.slotOf[size_t(rgba[c])] = kRed + c;
    } else {
      warnings.push_back(std::string("ignored vertex colours of type ") + plyTypeName(l.colorType[0]) +
                         " (only uchar, ushort, float and double colours are read)");
    }
  }

  static const char* const kTexcoordNames[][2] = {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
  int u = -1, v = -1;
  if (findPair(e, kTexcoordNames, 4, u, v)) {
    l.texcoords = true;
    l.slotOf[size_t(u)] = kU;
    l.slotOf[size_t(v)] = kV;
  }

  for (size_t i = 0; i < e.properties.size(); ++i)
    if (l.slotOf[i] == kIgnored) l.ignored.push_back(e.properties[i].name);
  return l;
}

// uchar and ushort colours are normalized integers; float ones are kept.
float colorValue(double value, PlyType type) {
  if (type == PlyType::UInt8) return float(value / 255.0);
  if (type == PlyType::UInt16) return float(value / 65535.0);
  return toFloatSaturating(value);
}

// The colour types planVertices accepts: uchar, ushort, float, double.
ComponentType colorSourceType(PlyType type) {
  if (type == PlyType::UInt8) return ComponentType::UInt8;
  if (type == PlyType::UInt16) return ComponentType::UInt16;
  return ComponentType::Float;
}

std::string entryName(const char* what, uint64_t i, uint64_t count) {
  return std::string(what) + " " + std::to_string(i) + " of " + std::to_string(count);
}

// False when the data ends (or, in ASCII, a value is malformed).
template <class Source>
bool skipProperty(Source& src, const PlyProperty& p) {
  if (!p.isList) return src.skip(p.type);
  int64_t n = 0;
  return src.readInteger(p.countType, n) && n >= 0 && src.skip(p.type, uint64_t(n));
}

class PlyBodyReader {
 public:
  PlyBodyReader(const PlyHeader& header, std::vector<std::string>& warnings) : header_(header), warnings_(warnings) {}

  template <class Source>
  Status read(Source& src) {
    int vertexElement = -1;
    for (size_t i = 0; i < header_.elements.size(); ++i) {
      if (header_.elements[i].name == "vertex") {
        vertexElement = int(i);
        break;
      }
    }
    if (vertexElement < 0) return errorStatus(StatusCode::ParseError, "the file has no vertex element");
    vertexCount_ = header_.elements[size_t(vertexElement)].count;
    if (vertexCount_ > kMaxVertices)
      return errorStatus(StatusCode::LimitExceeded, "the file declares " + std::to_string(vertexCount_) + " vertices, more than pwmesh supports");

    bool sawFaces = false, sawStrips = false;
    for (size_t i = 0; i < header_.elements.size(); ++i) {
      const PlyElement& e = header_.elements[i];
      if (int(i) == vertexElement) {
        PWMESH_RETURN_IF_ERROR(readVertices(src, e));
      } else if (e.name == "face" && !sawFaces) {
        sawFaces = true;
        PWMESH_RETURN_IF_ERROR(readFaces(src, e, false));
      } else if (e.name == "tristrips" && !sawStrips) {
        sawStrips = true;
        PWMESH_RETURN_IF_ERROR(readFaces(src, e, true));
      } else {
        PWMESH_RETURN_IF_ERROR(skipElement(src, e));
        if (e.count) warnings_.push_back("ignored the '" + e.name + "' element (" + std::to_string(e.count) + " entries)");
      }
    }
    if (sawStrips && !sawFaces) primitive.sourceMode = 5;
    warnShortFaces(warnings_, shortFaces_);
    src.addTrailingWarning(warnings_);
    return Status::ok();
  }

  Primitive primitive;

 private:
  template <class Source>
  Status readVertices(Source& src, const PlyElement& e) {
    Result<VertexLayout> planned = planVertices(e, warnings_);
    if (!planned) return planned.status();
    const VertexLayout& l = *planned;
    if (!l.ignored.empty()) {
      std::string names;
      for (const std::string& n : l.ignored) names += (names.empty() ? "" : ", ") + n;
      warnings_.push_back("ignored vertex properties: " + names);
    }
    const size_t n = size_t(e.count);
    std::vector<float> normals, colors, texcoords;
    primitive.positions.reserve(n * 3);
    if (l.normals) normals.reserve(n * 3);
    if (l.colors) colors.reserve(n * (l.alpha ? 4 : 3));
    if (l.texcoords) texcoords.reserve(n * 2);

    double v[kSlotCount] = {};
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        int slot = l.slotOf[p];
        bool ok = slot == kIgnored ? skipProperty(src, prop) : src.read(prop.type, v[slot]);
        if (!ok) return src.failure(entryName("vertex", i, e.count));
      }
      float xyz[3] = {toFloatSaturating(v[kX]), toFloatSaturating(v[kY]), toFloatSaturating(v[kZ])};
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        return errorStatus(StatusCode::ParseError, "vertex " + std::to_string(i) + " has a non-finite position");
      primitive.positions.insert(primitive.positions.end(), xyz, xyz + 3);
      if (l.normals) {
        for (int s : {kNx, kNy, kNz}) normals.push_back(toFloatSaturating(v[s]));
        if (!std::isfinite(normals[normals.size() - 1]) || !std::isfinite(normals[normals.size() - 2]) ||
            !std::isfinite(normals[normals.size() - 3]))
          return errorStatus(StatusCode::ParseError, "vertex " + std::to_string(i) + " has a non-finite normal");
      }
      if (l.colors) {
        for (int c = 0; c < (l.alpha ? 4 : 3); ++c) {
          float value = colorValue(v[kRed + c], l.colorType[c]);
          if (!std::isfinite(value))
            return errorStatus(StatusCode::ParseError, "vertex " + std::to_string(i) + " has a non-finite colour");
          colors.push_back(value);
        }
      }
      if (l.texcoords) {
        // PLY, like OBJ, puts t = 0 at the bottom of the image, glTF at the top.
        float uv[2] = {toFloatSaturating(v[kU]), 1.0f - toFloatSaturating(v[kV])};
        if (!std::isfinite(uv[0]) || !std::isfinite(uv[1]))
          return errorStatus(StatusCode::ParseError, "vertex " + std::to_string(i) + " has a non-finite texture coordinate");
        texcoords.insert(texcoords.end(), uv, uv + 2);
      }
    }

    // Attributes in the order their first property appears in the file.
    struct Pending {
      size_t order;
      VertexAttribute attribute;
    };
    std::vector<Pending> pending;
    auto firstProperty = [&](int slotA) {
      for (size_t p = 0; p < l.slotOf.size(); ++p)
        if (l.slotOf[p] == slotA) return p;
      return l.slotOf.size();
    };
    auto add = [&](int slot, const char* name, int components, ComponentType type, bool normalized, std::vector<float>& values) {
      VertexAttribute a;
      a.name = name;
      a.components = components;
      a.sourceType = type;
      a.normalized = normalized;
      a.values = std::move(values);
      pending.push_back({firstProperty(slot), std::move(a)});
    };
    if (l.normals) add(kNx, "NORMAL", 3, ComponentType::Float, false, normals);
    if (l.colors)
      add(kRed, "COLOR_0", l.alpha ? 4 : 3, colorSourceType(l.colorType[0]), plyTypeIsInteger(l.colorType[0]), colors);
    if (l.texcoords) add(kU, "TEXCOORD_0", 2, ComponentType::Float, false, texcoords);
    std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) { return a.order < b.order; });
    for (Pending& p : pending) primitive.attributes.push_back(std::move(p.attribute));
    return Status::ok();
  }

  // Faces (fan-triangulated polygons) or triangle strips with -1 restarts.
  template <class Source>
  Status readFaces(Source& src, const PlyElement& e, bool strips) {
    const char* what = strips ? "tristrip" : "face";
    int list = e.findProperty("vertex_indices");
    if (list < 0) list = e.findProperty("vertex_index");
    if (list < 0 || !e.properties[size_t(list)].isList)
      return errorStatus(StatusCode::ParseError, std::string("the ") + e.name + " element has no vertex_indices list");
    if (!plyTypeIsInteger(e.properties[size_t(list)].type))
      return errorStatus(StatusCode::Unsupported, std::string("the ") + e.name + " vertex_indices list has non-integer items");
    std::string ignored;
    for (size_t p = 0; p < e.properties.size(); ++p)
      if (int(p) != list) ignored += (ignored.empty() ? "" : ", ") + e.properties[p].name;
    if (!ignored.empty()) warnings_.push_back(std::string("ignored ") + what + " properties: " + ignored);

    // Room for one triangle per face, as far as the bytes left can hold one
    // (the count itself was checked against the file size, this bounds it tighter).
    if (!strips) {
      const PlyProperty& indices = e.properties[size_t(list)];
      uint64_t triangleBytes = header_.format == PlyFormat::Ascii
                                   ? 8
                                   : uint64_t(plyTypeSize(indices.countType) + 3 * plyTypeSize(indices.type));
      uint64_t faces = std::min<uint64_t>(e.count, src.remaining() / triangleBytes + 1);
      primitive.indices.reserve(primitive.indices.size() + size_t(faces) * 3);
    }
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        if (int(p) != list) {
          if (!skipProperty(src, prop)) return src.failure(entryName(what, i, e.count));
          continue;
        }
        int64_t n = 0;
        if (!src.readInteger(prop.countType, n)) return src.failure(entryName(what, i, e.count));
        if (n < 0) return errorStatus(StatusCode::Corrupt, std::string(what) + " " + std::to_string(i) + " has " + std::to_string(n) + " vertices");
        if (!strips && n < 3) ++shortFaces_;
        // Fan: first corner and previous one. Strip: the two previous corners.
        int64_t first = -1, prev = -1;
        int64_t run = 0;  // corners since the start or the last restart
        for (int64_t k = 0; k < n; ++k) {
          int64_t index = 0;
          if (!src.readInteger(prop.type, index)) return src.failure(entryName(what, i, e.count));
          // -1 restarts a strip (written as 0xFFFFFFFF when the list is unsigned).
          if (strips && (index == -1 || (prop.type == PlyType::UInt32 && index == 0xFFFFFFFFll))) {
            run = 0;
            continue;
          }
          if (index < 0 || uint64_t(index) >= vertexCount_)
            return errorStatus(StatusCode::Corrupt, vertexOutOfRange(std::string(what) + " " + std::to_string(i), index, vertexCount_));
          if (run >= 2) {
            uint32_t a = uint32_t(first), b = uint32_t(prev), c = uint32_t(index);
            // Every other strip triangle is reversed to keep the winding.
            if (strips && run % 2 == 1) std::swap(a, b);
            primitive.indices.insert(primitive.indices.end(), {a, b, c});
          }
          if (strips) {
            first = prev;
            prev = index;
          } else if (run == 0) {
            first = index;
          } else {
            prev = index;
          }
          ++run;
        }
      }
    }
    return Status::ok();
  }

  template <class Source>
  Status skipElement(Source& src, const PlyElement& e) {
    for (uint64_t i = 0; i < e.count && !e.properties.empty(); ++i)
      for (const PlyProperty& p : e.properties)
        if (!skipProperty(src, p)) return src.failure(entryName(("'" + e.name + "'").c_str(), i, e.count));
    return Status::ok();
  }

  const PlyHeader& header_;
  std::vector<std::string>& warnings_;
  uint64_t vertexCount_ = 0;
  uint64_t shortFaces_ = 0;
};

// The header's counts must fit in the bytes that follow it, before anything
// is allocated for them: a 1 KB file cannot hold 2^31 vertices.
Status checkCountsFitFile(const PlyHeader& h, uint64_t dataBytes) {
  uint64_t budget = h.format == PlyFormat::Ascii ? dataBytes + 1 : dataBytes;  // the last value needs no separator
  for (const PlyElement& e : h.elements) {
    uint64_t entry = e.minimumEntryBytes(h.format);
    if (entry == 0 || e.count == 0) continue;
    if (e.count > budget / entry)
      return errorStatus(StatusCode::Truncated, "the header declares " + std::to_string(e.count) + " '" + e.name +
                                                    "' entries, which need at least " + std::to_string(entry) +
                                                    " bytes each, but only " + std::to_string(dataBytes) + " bytes of data follow");
    budget -= e.count * entry;
  }
  return Status::ok();
}

Result<Scene> parsePly(const std::string& path, std::string_view file) {
  Result<PlyHeader> header = parsePlyHeader(file);
  if (!header) return header.status();
  std::string_view data = file.substr(header->dataOffset);
  PWMESH_RETURN_IF_ERROR(checkCountsFitFile(*header, data.size()));
  std::vector<std::string> warnings;
  PlyBodyReader body(*header, warnings);
  if (header->format == PlyFormat::Ascii) {
    AsciiSource src(data, header->dataLine);
    PWMESH_RETURN_IF_ERROR(body.read(src));
  } else {
    BinarySource src(data, header->format == PlyFormat::BinaryBigEndian);
    PWMESH_RETURN_IF_ERROR(body.read(src));
  }
  return finishSingleMeshScene(path, "ply", std::move(body.primitive), std::move(warnings));
}

}  // namespace

Result<Scene> readPly(const std::string& path) {
  Result<std::string> bytes = loadFileBytes(path);
  if (!bytes) return bytes.status();
  if (bytes->empty()) return errorStatus(StatusCode::ParseError, path + ": the file is empty");
  Result<Scene> scene = parsePly(path, *bytes);
  if (!scene) return scene.status().withContext(path);
  return scene;
}

}  // namespace pwmesh
