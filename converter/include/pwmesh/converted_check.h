// Checking a converted glTF against the file it was converted from, for
// `pwmesh verify ORIGINAL OUT.glb`:
//   * every triangle primitive of the original carries EXT_mesh_progressive_wavelet
//     (or was passed through unchanged); its levels decode from their
//     bufferViews with the vertex and triangle counts the JSON declares, and
//     the last level is the original on the quantization grid, attributes
//     within their quantization, the same triangles;
//   * everything else is unchanged: scenes, nodes, materials, textures,
//     samplers, cameras, skins and animations (their accessors by value),
//     image bytes, passed-through primitives (by value), top-level extras.
// Works whatever the fallback mode (base, full, none) and with levels in the
// BIN chunk or in external buffers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/codec/format.h"
#include "pwmesh/lossless_check.h"
#include "pwmesh/mesh.h"
#include "pwmesh/status.h"

namespace pwmesh {

struct ConvertedPrimitiveCheck {
  int mesh = 0;
  int primitive = 0;
  uint32_t levels = 0;
  uint32_t vertices = 0;   // glTF vertices of the last level
  uint32_t triangles = 0;
  int quantBits = 0;
  bool adaptive = false;
};

struct ConvertedCheck {
  std::vector<ConvertedPrimitiveCheck> progressive;
  size_t passedThrough = 0;  // primitives compared by value
};

// Ok when `converted` is a faithful conversion of `original`; otherwise the
// first difference in one line (StatusCode::Corrupt), or why a file could not
// be read.
Result<ConvertedCheck> checkConverted(const Scene& original, const Scene& converted);

// The original primitive as the codec must reproduce it: the vertices its
// triangles use (the converter encodes no others), positions on the stream's
// grid, attributes quantized as the stream's descriptors say. Sets
// *status (Corrupt) when the stream's attributes are not the primitive's.
WedgeGridMesh originalOnGrid(const Primitive& p, const codec::StreamHeader& header, Status* status);

}  // namespace pwmesh
