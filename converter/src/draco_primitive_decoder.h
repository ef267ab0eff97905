// Decoding a KHR_draco_mesh_compression primitive with libdraco (internal to
// the converter library; no Draco header leaks out of it).
//
// The extension object is {"bufferView": V, "attributes": {SEMANTIC: id}}:
// V holds a Draco mesh, and each id is the unique id of one Draco attribute.
// The primitive's own accessors (which usually have no bufferView) describe
// the decoded data: their componentType, normalized and type say what the
// values are, so Draco's values (often dequantized floats) are brought to
// that form here. Draco numbers the points itself; every attribute and the
// indices come out in that numbering.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/status.h"

namespace pwmesh {

inline constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";

struct DracoPrimitive {
  uint32_t pointCount = 0;
  std::vector<uint32_t> indices;  // 3 per triangle, each < pointCount
  // For every semantic that both the primitive's `attributes` and the
  // extension's `attributes` name: raw values as AccessorValues holds them
  // (integers exact, not normalized), count == pointCount. Semantics that only
  // the primitive names are stored uncompressed and are not in here.
  std::map<std::string, AccessorValues> attributes;
  std::vector<std::string> warnings;
};

// The primitive's KHR_draco_mesh_compression object, or nullptr.
const nlohmann::json* dracoExtensionOf(const nlohmann::json& primitive);

// Decodes the Draco bufferView of `primitive`. Errors say what is wrong
// (without the file, mesh or primitive: the caller adds those).
Result<DracoPrimitive> decodeDracoPrimitive(const GltfSource& source, const nlohmann::json& primitive);

}  // namespace pwmesh
