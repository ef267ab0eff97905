#include "pwmesh/gltf_accessor.h"

#include <algorithm>
#include <cstring>

#include "gltf_json.h"

namespace pwmesh {
namespace {

using gltf_json::Json;

Status parseError(std::string message) { return errorStatus(StatusCode::ParseError, std::move(message)); }

bool toComponentType(uint64_t value, ComponentType* out) {
  switch (value) {
    case 5120: case 5121: case 5122: case 5123: case 5125: case 5126:
      *out = static_cast<ComponentType>(value);
      return true;
    default:
      return false;  // 5124 (INT) is not allowed in glTF 2.0
  }
}

// Where a bufferView's bytes are, after checking them against the buffer.
struct ViewSpan {
  size_t buffer = 0;
  uint64_t offset = 0;  // in the buffer
  uint64_t length = 0;
  uint64_t stride = 0;  // 0: not given
};

Status viewSpan(const Json& document, uint64_t viewIndex, const std::vector<uint64_t>& bufferSizes, ViewSpan* out) {
  const std::string name = "bufferView " + std::to_string(viewIndex);
  const Json* views = gltf_json::findArray(document, "bufferViews");
  if (!views || viewIndex >= views->size()) return parseError(name + " does not exist");
  const Json& view = (*views)[viewIndex];
  if (!view.is_object()) return parseError(name + " is not an object");
  uint64_t buffer = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(view, "buffer", &buffer).withContext(name));
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(view, "byteOffset", 0, &out->offset).withContext(name));
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(view, "byteLength", &out->length).withContext(name));
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(view, "byteStride", 0, &out->stride).withContext(name));
  if (buffer >= bufferSizes.size())
    return parseError(name + " refers to buffer " + std::to_string(buffer) + ", which does not exist");
  if (out->length == 0) return parseError(name + " has byteLength 0");
  if (gltf_json::has(view, "byteStride") && (out->stride < 4 || out->stride > 252 || out->stride % 4 != 0))
    return parseError(name + " has byteStride " + std::to_string(out->stride) +
                      "; it must be a multiple of 4 in 4..252");
  const uint64_t bufferSize = bufferSizes[buffer];
  if (out->offset > bufferSize || out->length > bufferSize - out->offset)
    return parseError(name + " (byteOffset " + std::to_string(out->offset) + ", byteLength " +
                      std::to_string(out->length) + ") runs past the end of buffer " + std::to_string(buffer) +
                      " (" + std::to_string(bufferSize) + " bytes)");
  out->buffer = static_cast<size_t>(buffer);
  return Status::ok();
}

// Checks that [offset, offset + size) lies inside the view.
Status checkInsideView(const std::string& what, uint64_t offset, uint64_t size, uint64_t viewIndex,
                       const ViewSpan& view) {
  if (offset > view.length || size > view.length - offset)
    return parseError(what + " (bytes " + std::to_string(offset) + ".." + std::to_string(offset + size) +
                      ") runs past the end of bufferView " + std::to_string(viewIndex) + " (" +
                      std::to_string(view.length) + " bytes)");
  return Status::ok();
}

// The byte layout of one accessor, fully checked against its bufferViews.
struct AccessorLayout {
  std::string type;
  ComponentType componentType = ComponentType::Float;
  bool normalized = false;
  int components = 0;
  int rows = 0;               // components per column (== components for non-matrices)
  uint64_t columnStride = 0;  // bytes between matrix columns (4-byte aligned)
  uint64_t elementSize = 0;
  uint64_t count = 0;

  bool hasView = false;
  size_t buffer = 0;
  uint64_t offset = 0;  // absolute, in the buffer
  uint64_t stride = 0;

  bool sparse = false;
  uint64_t sparseCount = 0;
  ComponentType sparseIndexType = ComponentType::UInt32;
  size_t sparseIndexBuffer = 0;
  uint64_t sparseIndexOffset = 0;
  size_t sparseValueBuffer = 0;
  uint64_t sparseValueOffset = 0;
};

Status sparseLayout(const Json& sparse, const std::string& name, const Json& document,
                    const std::vector<uint64_t>& bufferSizes, AccessorLayout* layout) {
  if (!sparse.is_object()) return parseError(name + ": 'sparse' is not an object");
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(sparse, "count", &layout->sparseCount).withContext(name + " sparse"));
  if (layout->sparseCount == 0 || layout->sparseCount > layout->count)
    return parseError(name + ": sparse count " + std::to_string(layout->sparseCount) + " must be in 1.." +
                      std::to_string(layout->count));
  if (!gltf_json::has(sparse, "indices") || !sparse.at("indices").is_object())
    return parseError(name + ": sparse 'indices' is missing");
  if (!gltf_json::has(sparse, "values") || !sparse.at("values").is_object())
    return parseError(name + ": sparse 'values' is missing");
  const Json& indices = sparse.at("indices");
  const Json& values = sparse.at("values");

  uint64_t indexView = 0, indexOffset = 0, indexType = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(indices, "bufferView", &indexView).withContext(name + " sparse indices"));
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(indices, "byteOffset", 0, &indexOffset).withContext(name + " sparse indices"));
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(indices, "componentType", &indexType).withContext(name + " sparse indices"));
  if (indexType != 5121 && indexType != 5123 && indexType != 5125)
    return parseError(name + ": sparse indices componentType " + std::to_string(indexType) +
                      " must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  layout->sparseIndexType = static_cast<ComponentType>(indexType);
  ViewSpan span;
  PWMESH_RETURN_IF_ERROR(viewSpan(document, indexView, bufferSizes, &span).withContext(name + " sparse indices"));
  PWMESH_RETURN_IF_ERROR(checkInsideView(name + " sparse indices", indexOffset,
                                         layout->sparseCount * uint64_t(componentByteSize(layout->sparseIndexType)),
                                         indexView, span));
  layout->sparseIndexBuffer = span.buffer;
  layout->sparseIndexOffset = span.offset + indexOffset;

  uint64_t valueView = 0, valueOffset = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(values, "bufferView", &valueView).withContext(name + " sparse values"));
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(values, "byteOffset", 0, &valueOffset).withContext(name + " sparse values"));
  PWMESH_RETURN_IF_ERROR(viewSpan(document, valueView, bufferSizes, &span).withContext(name + " sparse values"));
  // Sparse values are tightly packed elements (byteStride does not apply).
  PWMESH_RETURN_IF_ERROR(checkInsideView(name + " sparse values", valueOffset,
                                         layout->sparseCount * layout->elementSize, valueView, span));
  layout->sparseValueBuffer = span.buffer;
  layout->sparseValueOffset = span.offset + valueOffset;
  layout->sparse = true;
  return Status::ok();
}

// capZeroFill: false for an accessor whose values come from elsewhere (a
// Draco bufferView), which is never zero-filled.
Status accessorLayout(const Json& document, size_t index, const std::vector<uint64_t>& bufferSizes,
                      AccessorLayout* layout, bool capZeroFill = true) {
  const std::string name = "accessor " + std::to_string(index);
  const Json* accessors = gltf_json::findArray(document, "accessors");
  if (!accessors || index >= accessors->size()) return parseError(name + " does not exist");
  const Json& accessor = (*accessors)[index];
  if (!accessor.is_object()) return parseError(name + " is not an object");

  uint64_t componentType = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(accessor, "componentType", &componentType).withContext(name));
  if (!toComponentType(componentType, &layout->componentType))
    return parseError(name + ": componentType " + std::to_string(componentType) + " is not a glTF 2.0 component type");
  PWMESH_RETURN_IF_ERROR(gltf_json::getString(accessor, "type", &layout->type).withContext(name));
  layout->components = componentCountOf(layout->type);
  if (layout->components == 0) return parseError(name + ": type '" + layout->type + "' is not an accessor type");
  if (gltf_json::has(accessor, "normalized") && !accessor.at("normalized").is_boolean())
    return parseError(name + ": 'normalized' must be a boolean");
  layout->normalized = gltf_json::getBool(accessor, "normalized", false);
  if (layout->normalized &&
      (layout->componentType == ComponentType::Float || layout->componentType == ComponentType::UInt32))
    return parseError(name + ": FLOAT and UNSIGNED_INT accessors cannot be normalized");
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(accessor, "count", &layout->count).withContext(name));
  if (layout->count == 0) return parseError(name + " has count 0");
  if (layout->count > UINT32_MAX) return errorStatus(StatusCode::LimitExceeded, name + " has more than 2^32 elements");

  // Matrix columns start on 4-byte boundaries (matters for 1- and 2-byte components).
  const uint64_t componentSize = uint64_t(componentByteSize(layout->componentType));
  const bool matrix = layout->type.rfind("MAT", 0) == 0;
  layout->rows = matrix ? layout->type[3] - '0' : layout->components;
  const uint64_t columns = matrix ? uint64_t(layout->rows) : 1;
  layout->columnStride = matrix ? (uint64_t(layout->rows) * componentSize + 3) / 4 * 4
                                : uint64_t(layout->rows) * componentSize;
  layout->elementSize = columns * layout->columnStride;

  uint64_t byteOffset = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(accessor, "byteOffset", 0, &byteOffset).withContext(name));
  layout->hasView = gltf_json::has(accessor, "bufferView");
  if (layout->hasView) {
    uint64_t viewIndex = 0;
    PWMESH_RETURN_IF_ERROR(gltf_json::getUint(accessor, "bufferView", &viewIndex).withContext(name));
    ViewSpan span;
    PWMESH_RETURN_IF_ERROR(viewSpan(document, viewIndex, bufferSizes, &span).withContext(name));
    layout->stride = span.stride != 0 ? span.stride : layout->elementSize;
    if (layout->stride < layout->elementSize)
      return parseError(name + ": byteStride " + std::to_string(layout->stride) + " is smaller than its element size " +
                        std::to_string(layout->elementSize));
    PWMESH_RETURN_IF_ERROR(checkInsideView(name, byteOffset, layout->stride * (layout->count - 1) + layout->elementSize,
                                           viewIndex, span));
    layout->buffer = span.buffer;
    layout->offset = span.offset + byteOffset;
  } else if (capZeroFill && layout->count * uint64_t(layout->components) > kMaxZeroFilledAccessorValues) {
    return errorStatus(StatusCode::LimitExceeded,
                       name + " has no bufferView, so it reads as zeros, and its " + std::to_string(layout->count) + " " +
                           layout->type + " elements are " + std::to_string(layout->count * uint64_t(layout->components)) +
                           " values: more than the " + std::to_string(kMaxZeroFilledAccessorValues) + " pwmesh zero-fills");
  }
  if (gltf_json::has(accessor, "sparse"))
    PWMESH_RETURN_IF_ERROR(sparseLayout(accessor.at("sparse"), name, document, bufferSizes, layout));
  return Status::ok();
}

// Little-endian reads that do not depend on the host's byte order or alignment.
uint32_t readLe32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint16_t readLe16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | p[1] << 8); }

double readComponent(const uint8_t* p, ComponentType type) {
  switch (type) {
    case ComponentType::Int8: return static_cast<int8_t>(p[0]);
    case ComponentType::UInt8: return p[0];
    case ComponentType::Int16: return static_cast<int16_t>(readLe16(p));
    case ComponentType::UInt16: return readLe16(p);
    case ComponentType::UInt32: return readLe32(p);
    case ComponentType::Float: {
      const uint32_t bits = readLe32(p);
      float f;
      std::memcpy(&f, &bits, sizeof f);
      return f;
    }
  }
  return 0.0;
}

void readElement(const uint8_t* element, const AccessorLayout& layout, double* out) {
  const uint64_t componentSize = uint64_t(componentByteSize(layout.componentType));
  for (int c = 0; c < layout.components; ++c) {
    const uint64_t column = uint64_t(c / layout.rows), row = uint64_t(c % layout.rows);
    out[c] = readComponent(element + column * layout.columnStride + row * componentSize, layout.componentType);
  }
}

}  // namespace

int componentByteSize(ComponentType type) {
  switch (type) {
    case ComponentType::Int8:
    case ComponentType::UInt8: return 1;
    case ComponentType::Int16:
    case ComponentType::UInt16: return 2;
    case ComponentType::UInt32:
    case ComponentType::Float: return 4;
  }
  return 4;
}

int componentCountOf(std::string_view accessorType) {
  if (accessorType == "SCALAR") return 1;
  if (accessorType == "VEC2") return 2;
  if (accessorType == "VEC3") return 3;
  if (accessorType == "VEC4") return 4;
  if (accessorType == "MAT2") return 4;
  if (accessorType == "MAT3") return 9;
  if (accessorType == "MAT4") return 16;
  return 0;
}

float normalizedValue(double raw, ComponentType type) {
  switch (type) {
    case ComponentType::Int8: return static_cast<float>(std::max(raw / 127.0, -1.0));
    case ComponentType::UInt8: return static_cast<float>(raw / 255.0);
    case ComponentType::Int16: return static_cast<float>(std::max(raw / 32767.0, -1.0));
    case ComponentType::UInt16: return static_cast<float>(raw / 65535.0);
    case ComponentType::UInt32:
    case ComponentType::Float: break;  // never normalized
  }
  return static_cast<float>(raw);
}

Result<AccessorValues> decodeAccessor(const GltfSource& source, size_t index) {
  std::vector<uint64_t> bufferSizes;
  for (const auto& buffer : source.buffers) bufferSizes.push_back(buffer.size());
  AccessorLayout layout;
  PWMESH_RETURN_IF_ERROR(accessorLayout(source.document, index, bufferSizes, &layout));

  AccessorValues result;
  result.type = layout.type;
  result.componentType = layout.componentType;
  result.normalized = layout.normalized;
  result.components = layout.components;
  result.count = static_cast<size_t>(layout.count);
  const size_t components = static_cast<size_t>(layout.components);
  result.values.assign(result.count * components, 0.0);  // no bufferView: zeros

  if (layout.hasView) {
    const uint8_t* base = source.buffers[layout.buffer].data() + layout.offset;
    for (size_t e = 0; e < result.count; ++e)
      readElement(base + e * layout.stride, layout, &result.values[e * components]);
  }
  if (layout.sparse) {
    const uint8_t* indices = source.buffers[layout.sparseIndexBuffer].data() + layout.sparseIndexOffset;
    const uint8_t* values = source.buffers[layout.sparseValueBuffer].data() + layout.sparseValueOffset;
    const size_t indexSize = static_cast<size_t>(componentByteSize(layout.sparseIndexType));
    for (size_t k = 0; k < layout.sparseCount; ++k) {
      const double target = readComponent(indices + k * indexSize, layout.sparseIndexType);
      if (target >= static_cast<double>(result.count))
        return parseError("accessor " + std::to_string(index) + ": sparse index " +
                          std::to_string(static_cast<uint64_t>(target)) + " is out of range (count " +
                          std::to_string(result.count) + ")");
      readElement(values + k * layout.elementSize, layout, &result.values[static_cast<size_t>(target) * components]);
    }
  }
  return result;
}

Status checkGltfLayout(const nlohmann::json& document, const std::vector<uint64_t>& bufferSizes,
                       const std::set<uint64_t>& notZeroFilled) {
  for (size_t i = 0; i < gltf_json::arraySize(document, "bufferViews"); ++i) {
    ViewSpan span;
    PWMESH_RETURN_IF_ERROR(viewSpan(document, i, bufferSizes, &span));
  }
  for (size_t i = 0; i < gltf_json::arraySize(document, "accessors"); ++i) {
    AccessorLayout layout;
    PWMESH_RETURN_IF_ERROR(accessorLayout(document, i, bufferSizes, &layout, !notZeroFilled.count(i)));
  }
  const size_t viewCount = gltf_json::arraySize(document, "bufferViews");
  for (size_t i = 0; i < gltf_json::arraySize(document, "images"); ++i) {
    const Json& image = document.at("images")[i];
    if (!gltf_json::has(image, "bufferView")) continue;
    uint64_t view = 0;
    PWMESH_RETURN_IF_ERROR(gltf_json::getUint(image, "bufferView", &view).withContext("image " + std::to_string(i)));
    if (view >= viewCount)
      return parseError("image " + std::to_string(i) + " refers to bufferView " + std::to_string(view) +
                        ", which does not exist");
  }
  return Status::ok();
}

}  // namespace pwmesh
