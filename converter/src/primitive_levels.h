// One primitive through the codec for the converter: encoded, then decoded
// level by level to measure each level's error and to build the fallback.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "pwmesh/gltf_converter.h"
#include "pwmesh/mesh.h"
#include "pwmesh/status.h"

namespace pwmesh {

// A decoded level as glTF vertices: one per wedge.
struct DecodedLevel {
  uint32_t vertexCount = 0;
  std::vector<float> positions;                // 3 per vertex
  std::vector<std::vector<float>> attributes;  // per stream attribute, its components per vertex
  std::vector<uint32_t> indices;               // 3 per triangle
};

struct PrimitiveLevels {
  std::vector<uint8_t> stream;
  std::vector<uint64_t> levelOffsets;  // byte offset of each level in stream
  ConvertedPrimitive summary;
  DecodedLevel fallback;  // the level the fallback mode asks for (the last one for None)
};

namespace codec { class StreamDecoder; }
// The decoder's current mesh as glTF vertices.
DecodedLevel decodedLevelOf(const codec::StreamDecoder& decoder);

// progress, if set, is called with the fraction of the work done (0..1] as it
// goes: once the stream is encoded and decoded, then after each level's error
// is measured, which is most of the time. The levels' errors are measured on
// up to `levelThreads` threads (progress is then called from any of them, one
// call at a time); they are the same on any count.
Result<PrimitiveLevels> encodePrimitiveLevels(const Primitive& primitive, const ConvertOptions& options,
                                              const std::function<void(double fraction)>& progress = {}, unsigned levelThreads = 1);

}  // namespace pwmesh
