#include "extension_json.h"

#include <algorithm>
#include <cmath>

namespace pwmesh::detail {
namespace {

Status parseError(const std::string& where, const std::string& what) { return Status(StatusCode::ParseError, where + ": " + what); }

}  // namespace

Result<std::optional<uint64_t>> readUnsigned(const KeptJson& object, const char* key, uint64_t max, const std::string& where) {
  const KeptJson* it = object.find(key);
  if (!it) return std::optional<uint64_t>();
  if (!it->isUnsigned()) return parseError(where, std::string(key) + " is not a non-negative integer");
  const uint64_t value = it->unsignedValue;
  if (value > max) return parseError(where, std::string(key) + " = " + std::to_string(value) + " is out of range");
  return std::optional<uint64_t>(value);
}

Status parseExtensionObject(const KeptJson& object, const std::string& where, const DecodeLimits& limits, PrimitiveInfo& out) {
  if (!object.isObject()) return parseError(where, "is not a JSON object");
  Result<std::optional<uint64_t>> version = readUnsigned(object, "version", UINT32_MAX, where);
  if (!version) return version.status();
  if (!*version) return parseError(where, "has no version");
  out.version = static_cast<uint32_t>(**version);
  if (!out.supported()) return Status::ok();

  const KeptJson* levels = object.find("levels");
  if (!levels || !levels->isArray()) return parseError(where, "has no levels array");
  // gltf_json_scan.h keeps one level past the limit, so a longer list shows as that.
  const std::string levelLimit = std::to_string(codec::kMaxLevels);
  if (levels->size() == 0) return parseError(where, "has no levels, not 1.." + levelLimit);
  if (levels->size() > codec::kMaxLevels) return parseError(where, "has more than " + levelLimit + " levels");
  out.levels.clear();
  for (size_t k = 0; k < levels->size(); ++k) {
    const KeptJson& entry = levels->elements[k];
    const std::string at = where + ".levels[" + std::to_string(k) + "]";
    if (!entry.isObject()) return parseError(at, "is not a JSON object");
    LevelInfo level;
    struct Field {
      const char* key;
      uint64_t max;
      uint64_t* value;
    };
    uint64_t bufferView = 0, vertexCount = 0, triangleCount = 0, byteLength = 0;
    for (const Field& f : {Field{"bufferView", UINT32_MAX, &bufferView}, Field{"vertexCount", UINT32_MAX, &vertexCount},
                           Field{"triangleCount", UINT32_MAX, &triangleCount}, Field{"byteLength", UINT32_MAX, &byteLength}}) {
      Result<std::optional<uint64_t>> v = readUnsigned(entry, f.key, f.max, at);
      if (!v) return v.status();
      if (!*v) return parseError(at, std::string("has no ") + f.key);
      *f.value = **v;
    }
    if (vertexCount > limits.maxVertices || triangleCount > limits.maxTriangles)
      return Status(StatusCode::LimitExceeded, at + ": declares " + std::to_string(vertexCount) + " vertices and " +
                                                   std::to_string(triangleCount) + " triangles, over the decoder's limits");
    if (byteLength == 0) return parseError(at, "byteLength is 0");
    const KeptJson* error = entry.find("error");
    if (!error || !error->isNumber()) return parseError(at, "has no numeric error");
    const double e = error->number();
    if (!std::isfinite(e) || e < 0) return parseError(at, "error is not a finite non-negative number");
    level.bufferView = static_cast<uint32_t>(bufferView);
    level.vertexCount = static_cast<uint32_t>(vertexCount);
    level.triangleCount = static_cast<uint32_t>(triangleCount);
    level.byteLength = byteLength;
    level.error = static_cast<float>(e);
    level.byteOffset = k == 0 ? 0 : out.levels[k - 1].byteOffset + out.levels[k - 1].byteLength;
    out.levels.push_back(level);
  }

  const KeptJson* attributes = object.find("attributes");
  if (!attributes || !attributes->isObject() || attributes->size() == 0)
    return parseError(where, "has no attributes object");
  if (attributes->size() > kMaxExtensionAttributes)
    return parseError(where, "has more than " + std::to_string(kMaxExtensionAttributes) + " attributes (POSITION and " +
                                 std::to_string(codec::kMaxAttributes) + " more)");
  out.attributes.clear();
  for (size_t a = 0; a < attributes->size(); ++a) {
    const KeptJson& index = attributes->elements[a];
    const std::string& name = attributes->keys[a];
    if (!index.isUnsigned() || index.unsignedValue >= UINT32_MAX) return parseError(where, "attributes." + name + " is not an accessor index");
    out.attributes.emplace_back(name, static_cast<uint32_t>(index.unsignedValue));
  }
  std::sort(out.attributes.begin(), out.attributes.end());  // by name, whatever the document's order
  return Status::ok();
}

}  // namespace pwmesh::detail
