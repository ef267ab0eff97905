#include "draco_primitive_decoder.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <new>

#include "gltf_json.h"

namespace pwmesh {
namespace {

using gltf_json::Json;

Status corrupt(std::string message) { return errorStatus(StatusCode::Corrupt, std::move(message)); }
Status parseError(std::string message) { return errorStatus(StatusCode::ParseError, std::move(message)); }

// One Draco component as a double, whatever its stored type.
double readDracoComponent(const uint8_t* p, draco::DataType type) {
  auto as = [p](auto zero) {
    decltype(zero) v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (type) {
    case draco::DT_INT8: return as(int8_t{});
    case draco::DT_UINT8: return as(uint8_t{});
    case draco::DT_INT16: return as(int16_t{});
    case draco::DT_UINT16: return as(uint16_t{});
    case draco::DT_INT32: return as(int32_t{});
    case draco::DT_UINT32: return as(uint32_t{});
    case draco::DT_INT64: return as(int64_t{});
    case draco::DT_UINT64: return as(uint64_t{});
    case draco::DT_FLOAT32: return as(float{});
    case draco::DT_FLOAT64: return as(double{});
    case draco::DT_BOOL: return as(uint8_t{});
    default: return 0.0;
  }
}

// The largest code of an integer type, the divisor of its normalized form;
// signed types also have the smallest code.
struct IntegerRange {
  double lowest = 0, highest = 0;
};

IntegerRange rangeOfDraco(draco::DataType type) {
  switch (type) {
    case draco::DT_INT8: return {-128, 127};
    case draco::DT_UINT8: return {0, 255};
    case draco::DT_INT16: return {-32768, 32767};
    case draco::DT_UINT16: return {0, 65535};
    case draco::DT_INT32: return {-2147483648.0, 2147483647.0};
    case draco::DT_UINT32: return {0, 4294967295.0};
    default: return {0, 1};
  }
}

IntegerRange rangeOfGltf(ComponentType type) {
  switch (type) {
    case ComponentType::Int8: return {-128, 127};
    case ComponentType::UInt8: return {0, 255};
    case ComponentType::Int16: return {-32768, 32767};
    case ComponentType::UInt16: return {0, 65535};
    case ComponentType::UInt32: return {0, 4294967295.0};
    case ComponentType::Float: break;
  }
  return {};
}

bool isDracoFloat(draco::DataType type) { return type == draco::DT_FLOAT32 || type == draco::DT_FLOAT64; }

// What the primitive's accessor says the decoded values are.
struct AccessorForm {
  std::string type;
  ComponentType componentType = ComponentType::Float;
  bool normalized = false;
  int components = 0;
  uint64_t count = 0;
};

// readGltf's layout check has already validated every accessor; this only
// picks the fields out.
Status accessorForm(const Json& document, uint64_t index, AccessorForm* out) {
  const Json* accessors = gltf_json::findArray(document, "accessors");
  if (!accessors || index >= accessors->size()) return parseError("accessor " + std::to_string(index) + " does not exist");
  const Json& accessor = (*accessors)[static_cast<size_t>(index)];
  uint64_t componentType = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(accessor, "componentType", &componentType));
  PWMESH_RETURN_IF_ERROR(gltf_json::getString(accessor, "type", &out->type));
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(accessor, "count", &out->count));
  out->componentType = static_cast<ComponentType>(componentType);
  out->normalized = gltf_json::getBool(accessor, "normalized", false);
  out->components = componentCountOf(out->type);
  return Status::ok();
}

// One Draco attribute as the accessor describes it: floats stay the value
// Draco stands for (normalized integers mapped to [0,1] or [-1,1]); integer
// accessors get the integer codes, from Draco's codes or, for normalized
// accessors over Draco floats, by scaling the floats back.
Result<AccessorValues> convertAttribute(const draco::Mesh& mesh, const draco::PointAttribute& attribute,
                                        const AccessorForm& form) {
  const draco::DataType dracoType = attribute.data_type();
  const int componentSize = draco::DataTypeLength(dracoType);
  if (componentSize <= 0) return corrupt("the Draco attribute has an unknown data type");
  if (attribute.num_components() != form.components)
    return corrupt("the Draco attribute has " + std::to_string(attribute.num_components()) +
                   " components but the accessor is " + form.type);
  AccessorValues out;
  out.type = form.type;
  out.componentType = form.componentType;
  out.normalized = form.normalized;
  out.components = form.components;
  out.count = mesh.num_points();
  out.values.reserve(out.count * size_t(form.components));

  const IntegerRange dracoRange = rangeOfDraco(dracoType);
  const IntegerRange gltfRange = rangeOfGltf(form.componentType);
  const bool integerAccessor = form.componentType != ComponentType::Float;
  const uint64_t bufferSize = attribute.buffer() ? attribute.buffer()->data_size() : 0;
  for (draco::PointIndex point(0); point < mesh.num_points(); ++point) {
    const draco::AttributeValueIndex value = attribute.mapped_index(point);
    if (value.value() >= attribute.size()) return corrupt("a Draco point maps to a missing attribute value");
    const int64_t at = attribute.GetBytePos(value);
    if (at < 0 || uint64_t(at) + uint64_t(componentSize) * uint64_t(form.components) > bufferSize)
      return corrupt("a Draco attribute value lies outside its buffer");
    const uint8_t* p = attribute.GetAddress(value);
    for (int c = 0; c < form.components; ++c) {
      double x = readDracoComponent(p + c * componentSize, dracoType);
      if (!std::isfinite(x)) return corrupt("the Draco attribute decodes to a value that is not finite");
      const bool dracoNormalized = attribute.normalized() && !isDracoFloat(dracoType);
      if (!integerAccessor) {
        if (dracoNormalized) x = std::max(x / dracoRange.highest, -1.0);
      } else if (isDracoFloat(dracoType)) {
        if (form.normalized) x = std::round(std::min(1.0, std::max(-1.0, x)) * gltfRange.highest);
        else if (std::floor(x) != x) return corrupt("the Draco attribute decodes to fractions but the accessor is an integer type");
      }
      if (integerAccessor && (x < gltfRange.lowest || x > gltfRange.highest))
        return corrupt("the Draco attribute decodes to " + std::to_string(x) + ", outside the accessor's componentType");
      out.values.push_back(x);
    }
  }
  return out;
}

Result<std::unique_ptr<draco::Mesh>> decodeMesh(const uint8_t* data, size_t size) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  const auto geometry = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!geometry.ok()) return corrupt("not a Draco bitstream: " + geometry.status().error_msg_string());
  if (geometry.value() != draco::TRIANGULAR_MESH)
    return errorStatus(StatusCode::Unsupported, "the Draco data is a point cloud, not a triangle mesh");
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) return corrupt("Draco cannot decode it: " + decoded.status().error_msg_string());
  std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (!mesh || mesh->num_faces() == 0 || mesh->num_points() == 0) return corrupt("the Draco mesh is empty");
  return mesh;
}

Result<DracoPrimitive> decode(const GltfSource& source, const Json& primitive) {
  const Json* extension = dracoExtensionOf(primitive);
  if (!extension || !extension->is_object()) return parseError("the extension is not an object");
  uint64_t view = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(*extension, "bufferView", &view));
  if (!gltf_json::has(*extension, "attributes") || !extension->at("attributes").is_object())
    return parseError("'attributes' is missing or not an object");
  const Json& ids = extension->at("attributes");

  // The view's bytes; the layout check proved the view lies inside its buffer.
  const Json* views = gltf_json::findArray(source.document, "bufferViews");
  if (!views || view >= views->size()) return parseError("bufferView " + std::to_string(view) + " does not exist");
  uint64_t buffer = 0, offset = 0, length = 0;
  const Json& viewJson = (*views)[static_cast<size_t>(view)];
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(viewJson, "buffer", &buffer));
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(viewJson, "byteOffset", 0, &offset));
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(viewJson, "byteLength", &length));
  if (buffer >= source.buffers.size() || offset > source.buffers[buffer].size() ||
      length > source.buffers[buffer].size() - offset)
    return parseError("bufferView " + std::to_string(view) + " lies outside its buffer");

  Result<std::unique_ptr<draco::Mesh>> decoded = decodeMesh(source.buffers[buffer].data() + offset, size_t(length));
  if (!decoded) return decoded.status().withContext("bufferView " + std::to_string(view));
  const draco::Mesh& mesh = **decoded;

  DracoPrimitive out;
  out.pointCount = mesh.num_points();
  out.indices.reserve(size_t(mesh.num_faces()) * 3);
  for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f)
    for (const draco::PointIndex& corner : mesh.face(f)) {
      if (corner.value() >= out.pointCount) return corrupt("a Draco face refers to a missing point");
      out.indices.push_back(corner.value());
    }

  const Json& attributes = primitive.at("attributes");
  for (const auto& [semantic, id] : ids.items()) {
    if (!attributes.contains(semantic)) continue;  // nothing to describe it
    uint64_t uniqueId = 0, accessor = 0;
    if (!gltf_json::asUint(id, &uniqueId) || uniqueId > std::numeric_limits<uint32_t>::max())
      return parseError("attribute " + semantic + " must be a Draco attribute id");
    PWMESH_RETURN_IF_ERROR(gltf_json::getUint(attributes, semantic.c_str(), &accessor).withContext(semantic));
    const draco::PointAttribute* attribute = mesh.GetAttributeByUniqueId(static_cast<uint32_t>(uniqueId));
    if (!attribute)
      return corrupt("the Draco mesh has no attribute with id " + std::to_string(uniqueId) + " (" + semantic + ")");
    AccessorForm form;
    PWMESH_RETURN_IF_ERROR(accessorForm(source.document, accessor, &form).withContext(semantic));
    Result<AccessorValues> values = convertAttribute(mesh, *attribute, form);
    if (!values) return values.status().withContext(semantic);
    if (form.count != out.pointCount)
      out.warnings.push_back(semantic + ": accessor " + std::to_string(accessor) + " says " + std::to_string(form.count) +
                             " elements, the Draco data has " + std::to_string(out.pointCount) + "; used Draco's");
    out.attributes.emplace(semantic, std::move(*values));
  }
  return out;
}

}  // namespace

const Json* dracoExtensionOf(const Json& primitive) {
  if (!gltf_json::has(primitive, "extensions") || !gltf_json::has(primitive.at("extensions"), kDracoExtension))
    return nullptr;
  return &primitive.at("extensions").at(kDracoExtension);
}

Result<DracoPrimitive> decodeDracoPrimitive(const GltfSource& source, const Json& primitive) {
  try {
    return decode(source, primitive);
  } catch (const std::bad_alloc&) {
    return errorStatus(StatusCode::LimitExceeded, "out of memory while decoding the Draco data");
  }
}

}  // namespace pwmesh
