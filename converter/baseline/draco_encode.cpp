// Encoding with libdraco, with the options draco_encoder's command line sets.
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <string_view>

#include "pwmesh/draco_baseline.h"

namespace pwmesh::draco_baseline {
namespace {

// Draco counts points in 32-bit indices (signed in places), and the mesh starts
// with one point per corner: 3 * 2^29 stays below 2^31.
constexpr size_t kMaxElements = size_t{1} << 29;

Status checkBits(const char* what, int bits) {
  if (bits < 0 || bits > 30)
    return errorStatus(StatusCode::InvalidArgument,
                       std::string(what) + " quantization must be 0..30 bits, got " + std::to_string(bits));
  return Status::ok();
}

Status checkOptions(const DracoOptions& options) {
  if (options.compressionLevel < 0 || options.compressionLevel > 10)
    return errorStatus(StatusCode::InvalidArgument,
                       "compression level must be 0..10, got " + std::to_string(options.compressionLevel));
  PWMESH_RETURN_IF_ERROR(checkBits("position", options.quantPosition));
  PWMESH_RETURN_IF_ERROR(checkBits("normal", options.quantNormal));
  PWMESH_RETURN_IF_ERROR(checkBits("texcoord", options.quantTexcoord));
  PWMESH_RETURN_IF_ERROR(checkBits("color", options.quantColor));
  PWMESH_RETURN_IF_ERROR(checkBits("generic", options.quantGeneric));
  return Status::ok();
}

Status checkGeometry(const float* positions, size_t vertexCount, const uint32_t* indices, size_t triangleCount) {
  if (vertexCount == 0 || triangleCount == 0)
    return errorStatus(StatusCode::InvalidArgument, "a Draco mesh needs at least one vertex and one triangle");
  if (vertexCount > kMaxElements || triangleCount > kMaxElements)
    return errorStatus(StatusCode::LimitExceeded, "mesh too large for Draco: " + std::to_string(vertexCount) +
                                                      " vertices, " + std::to_string(triangleCount) + " triangles");
  if (positions == nullptr || indices == nullptr)
    return errorStatus(StatusCode::InvalidArgument, "null positions or indices");
  for (size_t i = 0; i < 3 * vertexCount; ++i)
    if (!std::isfinite(positions[i]))
      return errorStatus(StatusCode::InvalidArgument, "position " + std::to_string(i / 3) + " is not finite");
  for (size_t i = 0; i < 3 * triangleCount; ++i)
    if (indices[i] >= vertexCount)
      return errorStatus(StatusCode::InvalidArgument, "triangle " + std::to_string(i / 3) + " refers to vertex " +
                                                          std::to_string(indices[i]) + " of " +
                                                          std::to_string(vertexCount));
  return Status::ok();
}

// Adds an attribute holding one value per vertex, mapped to the mesh's points,
// which are the triangle corners, and returns its id.
int addAttribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, int components, draco::DataType dataType,
                 bool normalized, const void* values, size_t vertexCount, const uint32_t* indices) {
  const int64_t stride = components * draco::DataTypeLength(dataType);
  draco::GeometryAttribute attribute;
  attribute.Init(type, nullptr, static_cast<uint8_t>(components), dataType, normalized, stride, 0);
  const int id = mesh.AddAttribute(attribute, /*identity_mapping=*/false, static_cast<uint32_t>(vertexCount));
  if (id < 0) return id;
  draco::PointAttribute* added = mesh.attribute(id);
  added->buffer()->Write(0, values, static_cast<size_t>(stride) * vertexCount);
  for (draco::PointIndex corner(0); corner < mesh.num_points(); ++corner)
    added->SetPointMapEntry(corner, draco::AttributeValueIndex(indices[corner.value()]));
  return id;
}

// The mesh as Draco's OBJ loader builds it: one point per triangle corner,
// each attribute holding the vertex values in input order. encode() then
// merges the points, numbering them in order of first use, as the loader
// does; the sequential coder (cl 0) writes points in that order.
std::unique_ptr<draco::Mesh> buildPositionMesh(const float* positions, size_t vertexCount, const uint32_t* indices,
                                               size_t triangleCount) {
  auto mesh = std::make_unique<draco::Mesh>();
  mesh->set_num_points(static_cast<uint32_t>(3 * triangleCount));
  if (addAttribute(*mesh, draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32, false, positions, vertexCount,
                   indices) < 0)
    return nullptr;
  mesh->SetNumFaces(triangleCount);
  for (uint32_t f = 0; f < triangleCount; ++f)
    mesh->SetFace(draco::FaceIndex(f), {draco::PointIndex(3 * f), draco::PointIndex(3 * f + 1),
                                        draco::PointIndex(3 * f + 2)});
  return mesh;
}

// glTF semantics to Draco attribute types, as Draco's own glTF support maps them.
draco::GeometryAttribute::Type dracoType(std::string_view name) {
  if (name == "NORMAL") return draco::GeometryAttribute::NORMAL;
  if (name.substr(0, 9) == "TEXCOORD_") return draco::GeometryAttribute::TEX_COORD;
  if (name.substr(0, 6) == "COLOR_") return draco::GeometryAttribute::COLOR;
  return draco::GeometryAttribute::GENERIC;
}

struct IntegerType {
  draco::DataType dracoType;
  size_t bytes;
  double lowest, highest;
};

IntegerType integerType(ComponentType type) {
  switch (type) {
    case ComponentType::Int8: return {draco::DT_INT8, 1, -128.0, 127.0};
    case ComponentType::UInt8: return {draco::DT_UINT8, 1, 0.0, 255.0};
    case ComponentType::Int16: return {draco::DT_INT16, 2, -32768.0, 32767.0};
    case ComponentType::UInt16: return {draco::DT_UINT16, 2, 0.0, 65535.0};
    case ComponentType::UInt32: return {draco::DT_UINT32, 4, 0.0, 4294967295.0};
    case ComponentType::Float: break;
  }
  return {draco::DT_INVALID, 0, 0.0, 0.0};
}

// Writes one integer of `bytes` bytes, little-endian as the host (x86, ARM).
void storeInteger(uint8_t* out, size_t bytes, double value) {
  if (bytes == 1) {
    const auto v = value < 0 ? static_cast<uint8_t>(static_cast<int8_t>(value)) : static_cast<uint8_t>(value);
    *out = v;
  } else if (bytes == 2) {
    const auto v = value < 0 ? static_cast<uint16_t>(static_cast<int16_t>(value)) : static_cast<uint16_t>(value);
    std::memcpy(out, &v, 2);
  } else {
    const auto v = static_cast<uint32_t>(value);
    std::memcpy(out, &v, 4);
  }
}

// Integer attributes go to Draco in their source type, so Draco codes them
// losslessly, as glTF tools do. Normalized values are mapped back to integers.
Result<std::vector<uint8_t>> integerValues(const VertexAttribute& attribute) {
  const IntegerType type = integerType(attribute.sourceType);
  const double scale = !attribute.normalized ? 1.0 : type.highest;
  std::vector<uint8_t> bytes(attribute.values.size() * type.bytes);
  for (size_t i = 0; i < attribute.values.size(); ++i) {
    double value = static_cast<double>(attribute.values[i]) * scale;
    if (attribute.normalized) value = std::round(value);
    if (!(value >= type.lowest && value <= type.highest) || value != std::floor(value))
      return errorStatus(StatusCode::InvalidArgument, attribute.name + ": value " + std::to_string(i) +
                                                          " does not fit its integer type");
    storeInteger(bytes.data() + i * type.bytes, type.bytes, value);
  }
  return bytes;
}

Status addPrimitiveAttribute(draco::Mesh& mesh, const VertexAttribute& attribute, size_t vertexCount,
                             const uint32_t* indices) {
  if (attribute.components < 1 || attribute.components > 4)
    return errorStatus(StatusCode::InvalidArgument,
                       attribute.name + ": " + std::to_string(attribute.components) + " components");
  if (attribute.values.size() != vertexCount * static_cast<size_t>(attribute.components))
    return errorStatus(StatusCode::InvalidArgument, attribute.name + ": " + std::to_string(attribute.values.size()) +
                                                        " values for " + std::to_string(vertexCount) + " vertices");
  const draco::GeometryAttribute::Type type = dracoType(attribute.name);
  int id = -1;
  if (attribute.sourceType == ComponentType::Float) {
    for (size_t i = 0; i < attribute.values.size(); ++i)
      if (!std::isfinite(attribute.values[i]))
        return errorStatus(StatusCode::InvalidArgument,
                           attribute.name + ": value " + std::to_string(i) + " is not finite");
    id = addAttribute(mesh, type, attribute.components, draco::DT_FLOAT32, false, attribute.values.data(), vertexCount,
                      indices);
  } else {
    Result<std::vector<uint8_t>> bytes = integerValues(attribute);
    if (!bytes) return bytes.status();
    id = addAttribute(mesh, type, attribute.components, integerType(attribute.sourceType).dracoType,
                      attribute.normalized, bytes->data(), vertexCount, indices);
  }
  if (id < 0) return errorStatus(StatusCode::Internal, attribute.name + ": Draco refused the attribute");
  return Status::ok();
}

Result<std::vector<uint8_t>> encode(draco::Mesh& mesh, const DracoOptions& options) {
  // What Draco's OBJ loader does before draco_encoder sees the mesh.
  if (!mesh.DeduplicateAttributeValues())
    return errorStatus(StatusCode::Internal, "Draco could not deduplicate the attribute values");
  mesh.DeduplicatePointIds();

  draco::Encoder encoder;
  // As draco_encoder: a quantization of 0 leaves the attribute unquantized.
  if (options.quantPosition > 0)
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, options.quantPosition);
  if (!options.positionsOnly) {
    if (options.quantNormal > 0) encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, options.quantNormal);
    if (options.quantTexcoord > 0)
      encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, options.quantTexcoord);
    if (options.quantColor > 0) encoder.SetAttributeQuantization(draco::GeometryAttribute::COLOR, options.quantColor);
    if (options.quantGeneric > 0)
      encoder.SetAttributeQuantization(draco::GeometryAttribute::GENERIC, options.quantGeneric);
  }
  const int speed = 10 - options.compressionLevel;
  encoder.SetSpeedOptions(speed, speed);

  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) return errorStatus(StatusCode::Internal, "Draco encoder: " + status.error_msg_string());
  const auto* begin = reinterpret_cast<const uint8_t*>(buffer.data());
  return std::vector<uint8_t>(begin, begin + buffer.size());
}

}  // namespace

Result<std::vector<uint8_t>> encodeMesh(const float* positions, size_t vertexCount, const uint32_t* indices,
                                        size_t triangleCount, const DracoOptions& options) {
  PWMESH_RETURN_IF_ERROR(checkOptions(options));
  PWMESH_RETURN_IF_ERROR(checkGeometry(positions, vertexCount, indices, triangleCount));
  try {
    std::unique_ptr<draco::Mesh> mesh = buildPositionMesh(positions, vertexCount, indices, triangleCount);
    if (!mesh) return errorStatus(StatusCode::Internal, "Draco refused the position attribute");
    return encode(*mesh, options);
  } catch (const std::bad_alloc&) {
    return errorStatus(StatusCode::LimitExceeded, "out of memory in the Draco encoder");
  }
}

Result<std::vector<uint8_t>> encodePrimitive(const Primitive& primitive, const DracoOptions& options) {
  PWMESH_RETURN_IF_ERROR(checkOptions(options));
  if (primitive.positions.size() % 3 != 0 || primitive.indices.size() % 3 != 0)
    return errorStatus(StatusCode::InvalidArgument, "positions or indices are not a multiple of 3");
  const size_t vertexCount = primitive.positions.size() / 3;
  const size_t triangleCount = primitive.indices.size() / 3;
  PWMESH_RETURN_IF_ERROR(
      checkGeometry(primitive.positions.data(), vertexCount, primitive.indices.data(), triangleCount));
  try {
    std::unique_ptr<draco::Mesh> mesh =
        buildPositionMesh(primitive.positions.data(), vertexCount, primitive.indices.data(), triangleCount);
    if (!mesh) return errorStatus(StatusCode::Internal, "Draco refused the position attribute");
    if (!options.positionsOnly)
      for (const VertexAttribute& attribute : primitive.attributes)
        PWMESH_RETURN_IF_ERROR(addPrimitiveAttribute(*mesh, attribute, vertexCount, primitive.indices.data()));
    return encode(*mesh, options);
  } catch (const std::bad_alloc&) {
    return errorStatus(StatusCode::LimitExceeded, "out of memory in the Draco encoder");
  }
}

}  // namespace pwmesh::draco_baseline
