#include "primitive_levels.h"

#include <mutex>
#include <string>

#include "parallel_for.h"
#include "pwmesh/referenced_vertices.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/surface_distance.h"

namespace pwmesh {
namespace {

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

bool isIntegerType(ComponentType type) { return type != ComponentType::Float; }

}  // namespace

DecodedLevel decodedLevelOf(const codec::StreamDecoder& decoder) {
  DecodedLevel out;
  const codec::MeshState& mesh = decoder.mesh();
  const std::vector<float> positions = decoder.positionsAsFloat();
  if (!mesh.hasWedges()) {
    out.vertexCount = mesh.vertexCount();
    out.positions = positions;
    out.indices = mesh.triangles;
    return out;
  }
  out.vertexCount = mesh.wedgeCount();
  out.positions.resize(size_t(out.vertexCount) * 3);
  for (uint32_t w = 0; w < out.vertexCount; ++w)
    for (int c = 0; c < 3; ++c) out.positions[3 * size_t(w) + size_t(c)] = positions[3 * size_t(mesh.wedgeVertex[w]) + size_t(c)];
  for (size_t a = 0; a < decoder.header().attributes.size(); ++a) out.attributes.push_back(decoder.attributeAsFloat(a));
  out.indices = mesh.cornerWedges;
  return out;
}

namespace {

struct LevelSurface {
  std::vector<float> positions;
  std::vector<uint32_t> triangles;
};

}  // namespace

codec::AttributeDescriptor attributeDescriptorFor(const VertexAttribute& a, const ConvertOptions& options) {
  codec::AttributeDescriptor d;
  d.name = a.name;
  d.components = static_cast<uint8_t>(a.components);
  d.normalized = false;
  d.componentType = static_cast<uint16_t>(ComponentType::Float);
  auto quantized = [&](int bits) {
    d.kind = codec::AttributeKind::Quantized;
    d.bits = static_cast<uint8_t>(bits);
  };
  if (a.name == "NORMAL" || a.name == "TANGENT") {
    d.kind = codec::AttributeKind::Octahedral;
    d.bits = static_cast<uint8_t>(a.name == "NORMAL" ? options.quantNormal : options.quantTangent);
  } else if (startsWith(a.name, "TEXCOORD_")) {
    quantized(options.quantTexcoord);
  } else if (startsWith(a.name, "COLOR_")) {
    quantized(options.quantColor);
  } else if (startsWith(a.name, "WEIGHTS_")) {
    quantized(options.quantWeights);
  } else if (startsWith(a.name, "JOINTS_")) {
    d.kind = codec::AttributeKind::Integer;
    d.bits = 16;
    d.componentType = static_cast<uint16_t>(a.sourceType == ComponentType::UInt8 ? ComponentType::UInt8 : ComponentType::UInt16);
  } else if (isIntegerType(a.sourceType) && !a.normalized) {
    d.kind = codec::AttributeKind::Integer;
    d.bits = 32;
    d.componentType = static_cast<uint16_t>(a.sourceType);
  } else {
    quantized(options.quantGeneric);
  }
  return d;
}

Result<PrimitiveLevels> encodePrimitiveLevels(const Primitive& source, const ConvertOptions& options,
                                              const std::function<void(double fraction)>& progress, unsigned levelThreads) {
  uint32_t unreferenced = 0;
  Primitive storage;
  const Primitive& primitive = referencedVerticesOf(source, storage, &unreferenced);
  std::vector<AttributeInput> inputs;
  for (const VertexAttribute& a : primitive.attributes) {
    if (a.components < 1 || a.components > 4 || a.values.size() != size_t(primitive.vertexCount()) * size_t(a.components))
      return errorStatus(StatusCode::Unsupported, "attribute " + a.name + " has an unsupported shape");
    AttributeInput input;
    input.descriptor = attributeDescriptorFor(a, options);
    input.values = a.values.data();
    inputs.push_back(input);
  }
  Result<EncodedStream> encoded = encodeMesh(primitive.positions.data(), primitive.vertexCount(), primitive.indices.data(),
                                             primitive.triangleCount(), options.encode, inputs);
  if (!encoded) return encoded.status();

  PrimitiveLevels out;
  out.stream = std::move(encoded->bytes);
  ConvertedPrimitive& summary = out.summary;
  summary.mesh = primitive.mesh;
  summary.primitive = primitive.primitive;
  summary.sourceVertices = source.vertexCount();
  summary.unreferencedVertices = unreferenced;
  summary.sourceTriangles = primitive.triangleCount();
  summary.bytes = out.stream.size();
  summary.attributes = encoded->attributes;
  summary.subdivisionMidpoints = encoded->subdivisionMidpoints;
  summary.lifted = encoded->lifted;

  // Decode our own stream level by level: what a loader sees is what we report.
  codec::StreamDecoder decoder;
  std::vector<LevelSurface> surfaces;
  uint64_t offset = 0;
  const size_t levelCount = encoded->levels.size();
  const size_t fallbackLevel = options.fallback == FallbackMode::Base ? 0 : levelCount - 1;
  for (size_t k = 0; k < levelCount; ++k) {
    const uint32_t size = encoded->levels[k].bytes;
    if (offset + size > out.stream.size()) return errorStatus(StatusCode::Internal, "the encoder's level table overruns its stream");
    const Status status = k == 0 ? decoder.decodeBase(out.stream.data(), size) : decoder.decodeNext(out.stream.data() + offset, size);
    if (!status) return status.withContext("decoding level " + std::to_string(k) + " of our own stream");
    out.levelOffsets.push_back(offset);
    offset += size;
    const codec::MeshState& mesh = decoder.mesh();
    ConvertedLevel level;
    level.vertices = mesh.wedgeCount();
    level.positions = mesh.vertexCount();
    level.triangles = mesh.triangleCount();
    level.bytes = size;
    summary.levels.push_back(level);
    surfaces.push_back({decoder.positionsAsFloat(), mesh.triangles});
    if (k == fallbackLevel) out.fallback = decodedLevelOf(decoder);
  }

  // The error measurements take most of the time, about the same for each level.
  constexpr double kEncodedShare = 0.05;
  if (progress) progress(kEncodedShare);
  const LevelSurface& last = surfaces.back();
  const TriangleMeshView lastView{last.positions.data(), last.positions.size() / 3, last.triangles.data(), last.triangles.size() / 3};
  SurfaceDistanceOptions distanceOptions;
  distanceOptions.areaSamples = options.errorSamples;
  if (levelCount < 2) return out;
  Result<HausdorffReference> reference = HausdorffReference::make(lastView, distanceOptions);
  if (!reference) return reference.status().withContext("measuring against the last level");
  // Each level against the same reference, which only reads: the levels
  // measure at once, the finest (the largest) first.
  std::vector<size_t> order;
  for (size_t k = levelCount - 1; k-- > 0;) order.push_back(k);
  std::vector<Status> failures(levelCount, Status::ok());
  std::mutex progressMutex;
  size_t measured = 0;
  parallelFor(order, levelThreads, [&](size_t k) {
    const LevelSurface& s = surfaces[k];
    const TriangleMeshView view{s.positions.data(), s.positions.size() / 3, s.triangles.data(), s.triangles.size() / 3};
    Result<double> distance = reference->distanceFrom(view);
    if (distance) summary.levels[k].error = *distance;
    else failures[k] = distance.status().withContext("measuring level " + std::to_string(k));
    std::lock_guard<std::mutex> lock(progressMutex);
    ++measured;
    if (progress) progress(kEncodedShare + (1 - kEncodedShare) * double(measured) / double(levelCount - 1));
  });
  for (const Status& failure : failures) PWMESH_RETURN_IF_ERROR(failure);
  return out;
}

}  // namespace pwmesh
