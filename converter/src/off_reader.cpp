// OFF reader (Geomview's Object File Format, text form): OFF, COFF, NOFF,
// CNOFF, STOFF and their combinations ([ST][C][N]OFF). 4OFF, nOFF and OFF
// BINARY are refused as unsupported.
//
// Vertex lines hold x y z, then nx ny nz (N), then r g b [a] (C), then s t
// (ST). Colours are floats in [0, 1] unless some component is above 1, in
// which case the file is taken to use 0..255 integers. Face lines hold
// "n i0 .. i(n-1)", fan-triangulated; anything after the indices (a face
// colour) is ignored with one warning. '#' starts a comment anywhere.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "pwmesh/file_io.h"
#include "pwmesh/scene_reader.h"
#include "single_mesh_scene.h"
#include "text_cursor.h"

namespace pwmesh {
namespace {

constexpr uint64_t kMaxVertices = 0xFFFFFFFEull;  // indices are uint32
constexpr int kMaxValuesPerVertex = 16;

struct OffLayout {
  bool texcoords = false, colors = false, normals = false;
  int fixedValues() const { return 3 + (normals ? 3 : 0) + (texcoords ? 2 : 0); }
};

Result<OffLayout> parseKeyword(std::string_view kw) {
  OffLayout l;
  std::string_view k = kw;
  auto take = [&](std::string_view prefix) {
    if (k.substr(0, prefix.size()) != prefix) return false;
    k.remove_prefix(prefix.size());
    return true;
  };
  l.texcoords = take("ST");
  l.colors = take("C");
  l.normals = take("N");
  bool homogeneous = take("4");
  bool anyDimension = take("n");
  if (k != "OFF")
    return errorStatus(StatusCode::ParseError,
                       "not an OFF file: expected a header such as OFF, COFF or NOFF, found " + quoteWord(kw));
  if (homogeneous) return errorStatus(StatusCode::Unsupported, quoteWord(kw) + " files (homogeneous 4D vertices) are not supported");
  if (anyDimension)
    return errorStatus(StatusCode::Unsupported, quoteWord(kw) + " files (vertices of a dimension other than 3) are not supported");
  return l;
}

class OffParser {
 public:
  explicit OffParser(std::string_view text) : cur_(text) {}

  Status parse() {
    skipCommentsAndBlankLines();
    std::string_view kw = cur_.word();
    Result<OffLayout> layout = parseKeyword(kw);
    if (!layout) return layout.status();
    layout_ = *layout;
    cur_.skipBlanks();
    if (cur_.peek() != '#' && !cur_.atLineEnd()) {
      // The counts may follow the keyword on its line, but BINARY may too.
      std::string_view after = cur_.word();
      if (after == "BINARY") return errorStatus(StatusCode::Unsupported, "binary OFF files are not supported");
      PWMESH_RETURN_IF_ERROR(readCount(after, "vertex count", vertexCount_));
    } else {
      PWMESH_RETURN_IF_ERROR(readCount(nextWord(), "vertex count", vertexCount_));
    }
    PWMESH_RETURN_IF_ERROR(readCount(nextWord(), "face count", faceCount_));
    // The edge count is optional and unused; it must be on the same line.
    cur_.skipBlanks();
    if (cur_.peek() != '#' && !cur_.atLineEnd()) {
      uint64_t edges = 0;
      PWMESH_RETURN_IF_ERROR(readCount(cur_.word(), "edge count", edges));
    }
    cur_.nextLine();
    PWMESH_RETURN_IF_ERROR(checkCountsFitFile());
    PWMESH_RETURN_IF_ERROR(readVertices());
    PWMESH_RETURN_IF_ERROR(readFaces());
    skipCommentsAndBlankLines();
    if (!cur_.atEnd()) warnings.push_back("ignored the data after the last face (from line " + std::to_string(cur_.line()) + ")");
    return Status::ok();
  }

  Primitive primitive;
  std::vector<std::string> warnings;

 private:
  Status error(const std::string& message) const {
    return errorStatus(StatusCode::ParseError, "line " + std::to_string(cur_.line()) + ": " + message);
  }

  void skipCommentsAndBlankLines() {
    for (;;) {
      cur_.skipWhitespace();
      if (cur_.peek() != '#') return;
      cur_.nextLine();
    }
  }
  std::string_view nextWord() {
    skipCommentsAndBlankLines();
    return cur_.word();
  }

  Status readCount(std::string_view w, const char* what, uint64_t& out) const {
    int64_t value = 0;
    if (w.empty()) return errorStatus(StatusCode::Truncated, std::string("the file ends before the ") + what);
    if (!parseInt(w, value) || value < 0) return error(std::string("bad ") + what + " " + quoteWord(w));
    out = uint64_t(value);
    return Status::ok();
  }

  // Before allocating: a vertex line takes at least "0 0 0\n" (6 bytes), a
  // face line "0\n" (2 bytes), and the very last line needs no newline.
  Status checkCountsFitFile() const {
    const uint64_t left = cur_.remaining();
    if (vertexCount_ > kMaxVertices)
      return errorStatus(StatusCode::LimitExceeded, "the header declares " + std::to_string(vertexCount_) + " vertices, more than pwmesh supports");
    if (vertexCount_ > left || faceCount_ > left || vertexCount_ * 6 + faceCount_ * 2 > left + 1)
      return errorStatus(StatusCode::Truncated, "the header declares " + std::to_string(vertexCount_) + " vertices and " +
                                                    std::to_string(faceCount_) + " faces, but only " + std::to_string(left) +
                                                    " bytes follow, too few to hold them");
    return Status::ok();
  }

  Status readVertices() {
    const size_t n = size_t(vertexCount_);
    primitive.positions.reserve(n * 3);
    std::vector<float> normals, colors, texcoords;
    std::vector<uint8_t> colorComponents;  // 3 or 4 per vertex; RGB gets alpha 1 below
    if (layout_.normals) normals.reserve(n * 3);
    if (layout_.colors) colors.reserve(n * 4);
    if (layout_.texcoords) texcoords.reserve(n * 2);
    const int fixed = layout_.fixedValues();
    const int minValues = fixed + (layout_.colors ? 3 : 0);
    const int maxValues = fixed + (layout_.colors ? 4 : 0);
    uint64_t linesWithExtras = 0;
    bool anyAlpha = false;
    float maxColor = 0;

    for (uint64_t i = 0; i < vertexCount_; ++i) {
      skipCommentsAndBlankLines();
      if (cur_.atEnd())
        return errorStatus(StatusCode::Truncated, "the file ends after " + std::to_string(i) + " of " + std::to_string(vertexCount_) + " vertices");
      float v[kMaxValuesPerVertex];
      int count = 0;
      for (;;) {
        cur_.skipBlanks();
        if (cur_.atLineEnd() || cur_.peek() == '#') break;
        std::string_view w = cur_.word();
        if (count == kMaxValuesPerVertex) continue;  // counted as extras below
        if (!parseFloat(w, v[count])) return error("vertex " + std::to_string(i) + ": expected a number, found " + quoteWord(w));
        if (!std::isfinite(v[count])) return error("vertex " + std::to_string(i) + " has a non-finite value " + quoteWord(w));
        ++count;
      }
      if (count < minValues)
        return error("vertex " + std::to_string(i) + " has " + std::to_string(count) + " values, but this OFF variant needs " +
                     std::to_string(minValues));
      int colorCount = layout_.colors ? (count >= maxValues ? 4 : 3) : 0;
      if (count > fixed + colorCount) ++linesWithExtras;
      // x y z, [normal], [colour], [texture coordinate], in that order.
      const float* p = v;
      primitive.positions.insert(primitive.positions.end(), p, p + 3);
      p += 3;
      if (layout_.normals) {
        normals.insert(normals.end(), p, p + 3);
        p += 3;
      }
      if (layout_.colors) {
        for (int c = 0; c < colorCount; ++c) maxColor = std::max(maxColor, p[c]);
        colors.insert(colors.end(), p, p + colorCount);
        if (colorCount == 3) colors.push_back(-1.0f);  // no alpha: filled in below
        anyAlpha |= colorCount == 4;
        p += colorCount;
      }
      if (layout_.texcoords) texcoords.insert(texcoords.end(), {p[0], 1.0f - p[1]});  // glTF puts t = 0 at the top
      cur_.nextLine();
    }
    if (linesWithExtras)
      warnings.push_back("ignored extra values on " + std::to_string(linesWithExtras) + " vertex line" + (linesWithExtras == 1 ? "" : "s"));

    auto attribute = [](const char* name, int components, std::vector<float> values) {
      VertexAttribute a;
      a.name = name;
      a.components = components;
      a.values = std::move(values);
      return a;
    };
    if (layout_.normals) primitive.attributes.push_back(attribute("NORMAL", 3, std::move(normals)));
    if (layout_.colors) {
      // Any component above 1 means the file writes colours as 0..255.
      const bool bytes = maxColor > 1.0f;
      std::vector<float> values;
      values.reserve(n * (anyAlpha ? 4 : 3));
      for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < (anyAlpha ? 4 : 3); ++c) {
          float x = colors[4 * i + size_t(c)];
          if (c == 3 && x < 0) values.push_back(1.0f);
          else values.push_back(bytes ? x / 255.0f : x);
        }
      }
      VertexAttribute color = attribute("COLOR_0", anyAlpha ? 4 : 3, std::move(values));
      if (bytes) {
        color.sourceType = ComponentType::UInt8;
        color.normalized = true;
      }
      primitive.attributes.push_back(std::move(color));
    }
    if (layout_.texcoords) primitive.attributes.push_back(attribute("TEXCOORD_0", 2, std::move(texcoords)));
    return Status::ok();
  }

  Status readFaces() {
    // A triangle line takes at least 8 bytes ("3 0 1 2\n"): reserve no more than fit.
    primitive.indices.reserve(size_t(std::min<uint64_t>(faceCount_, cur_.remaining() / 8 + 1)) * 3);
    uint64_t facesWithColor = 0, shortFaces = 0;
    for (uint64_t f = 0; f < faceCount_; ++f) {
      skipCommentsAndBlankLines();
      if (cur_.atEnd())
        return errorStatus(StatusCode::Truncated, "the file ends after " + std::to_string(f) + " of " + std::to_string(faceCount_) + " faces");
      std::string_view w = cur_.word();
      int64_t n = 0;
      if (!parseInt(w, n) || n < 0) return error("face " + std::to_string(f) + ": bad vertex count " + quoteWord(w));
      if (n < 3) ++shortFaces;
      uint32_t first = 0, prev = 0;
      for (int64_t k = 0; k < n; ++k) {
        cur_.skipBlanks();
        if (cur_.atLineEnd() || cur_.peek() == '#')
          return error("face " + std::to_string(f) + " lists " + std::to_string(k) + " of its " + std::to_string(n) + " vertices");
        w = cur_.word();
        int64_t index = 0;
        if (!parseInt(w, index)) return error("face " + std::to_string(f) + ": bad vertex index " + quoteWord(w));
        if (index < 0 || uint64_t(index) >= vertexCount_)
          return errorStatus(StatusCode::Corrupt, vertexOutOfRange("face " + std::to_string(f), index, vertexCount_));
        uint32_t v = uint32_t(index);
        if (k >= 2) primitive.indices.insert(primitive.indices.end(), {first, prev, v});
        if (k == 0) first = v;
        prev = v;
      }
      cur_.skipBlanks();
      if (!cur_.atLineEnd() && cur_.peek() != '#') ++facesWithColor;
      cur_.nextLine();
    }
    if (facesWithColor)
      warnings.push_back("ignored the colours (values after the indices) of " + std::to_string(facesWithColor) + " face" +
                         (facesWithColor == 1 ? "" : "s"));
    warnShortFaces(warnings, shortFaces);
    return Status::ok();
  }

  TextCursor cur_;
  OffLayout layout_;
  uint64_t vertexCount_ = 0, faceCount_ = 0;
};

}  // namespace

Result<Scene> readOff(const std::string& path) {
  Result<std::string> bytes = loadFileBytes(path);
  if (!bytes) return bytes.status();
  if (bytes->empty()) return errorStatus(StatusCode::ParseError, path + ": the file is empty");
  OffParser parser(*bytes);
  Status st = parser.parse();
  if (!st) return st.withContext(path);
  Result<Scene> scene = finishSingleMeshScene(path, "off", std::move(parser.primitive), std::move(parser.warnings));
  if (!scene) return scene.status().withContext(path);
  return scene;
}

}  // namespace pwmesh
