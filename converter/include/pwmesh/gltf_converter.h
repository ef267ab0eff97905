// Converting a scene into a GLB whose triangle primitives carry the
// EXT_mesh_progressive_wavelet extension (see extension-spec/ and
// /work/extension-decisions.md for the layout).
//
// Each triangle primitive is encoded as one progressive stream; its levels
// become bufferViews placed in order at the end of the BIN chunk. The
// primitive's ordinary attributes/indices hold a fallback (the base level, the
// full mesh, or nothing). Everything else in the document is carried over as
// rewriteAsGlb does; primitives the codec cannot take (points, lines, morph
// targets, failed encodes) are passed through unchanged with a warning.
// OBJ/PLY/OFF scenes become a one-node, one-mesh glTF.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pwmesh/codec/format.h"
#include "pwmesh/encoder.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/mesh.h"
#include "pwmesh/status.h"

namespace pwmesh {

inline constexpr const char* kProgressiveExtension = "EXT_mesh_progressive_wavelet";

enum class FallbackMode { Base, Full, None };

struct ConvertOptions {
  EncodeOptions encode;  // position bits, WGC, adaptive, base vertices
  int quantNormal = 10;
  int quantTexcoord = 12;
  int quantColor = 10;
  int quantTangent = 10;
  int quantWeights = 8;
  int quantGeneric = 12;  // custom attributes that are not exact integers
  FallbackMode fallback = FallbackMode::Base;
  // --split-levels: every level goes into a .bin file of its own instead of the
  // BIN chunk, named levelFileName(splitLevelsStem, ...) (see below); the GLB
  // refers to them by relative URI, one buffer per level.
  bool splitLevels = false;
  std::string splitLevelsStem = "levels";  // the output's file name without extension
  // Called as the work goes on (before each primitive and after each of its
  // levels) with the triangles done so far and in all, for a progress
  // display; may be empty.
  std::function<void(uint64_t done, uint64_t total)> progress;
  // Area samples per direction for each level's Hausdorff error: enough to be
  // stable, few enough that many levels stay cheap.
  uint64_t errorSamples = 20000;
  // Threads: 0 for one per core, 1 for this thread alone. Primitives encode at
  // once, and the threads they leave measure each primitive's levels (all of
  // them, for a scene of one). The output is the same whatever the count;
  // progress may then be called from any of the threads (one call at a time).
  unsigned threads = 0;
};

struct ConvertedLevel {
  uint32_t vertices = 0;   // glTF vertices (wedges) after this level
  uint32_t positions = 0;  // codec vertices (welded positions)
  uint32_t triangles = 0;
  uint32_t bytes = 0;
  double error = 0;  // Hausdorff distance to the last level, mesh units
};

struct ConvertedPrimitive {
  int mesh = 0;
  int primitive = 0;
  size_t sceneIndex = 0;  // in Scene::primitives
  uint32_t sourceVertices = 0;
  uint32_t sourceTriangles = 0;
  uint32_t unreferencedVertices = 0;  // of sourceVertices, not encoded: no triangle uses them (referenced_vertices.h)
  std::vector<ConvertedLevel> levels;
  uint64_t bytes = 0;  // the whole stream
  std::vector<codec::AttributeDescriptor> attributes;
  uint32_t subdivisionMidpoints = 0;  // as EncodedStream's: vertices of an undone 1:4 subdivision
  bool lifted = false;                // as EncodedStream's: the stream lifts (EncodeOptions::lifting)
};

// A file the GLB refers to, written next to it.
struct ConvertedFile {
  std::string name;  // the file name, without a directory
  std::string uri;   // as the GLB's buffer writes it (name, percent-encoded)
  std::vector<uint8_t> bytes;
};

struct ConvertResult {
  std::vector<uint8_t> glb;
  std::vector<ConvertedFile> levelFiles;  // --split-levels: one per level, in buffer order
  std::vector<ConvertedPrimitive> primitives;
  std::vector<GltfPassThroughPrimitive> passedThrough;
  std::vector<std::string> warnings;
};

// The codec descriptor (kind, bits, output componentType) a glTF attribute gets.
codec::AttributeDescriptor attributeDescriptorFor(const VertexAttribute& attribute, const ConvertOptions& options);

// The file name of one level with --split-levels: "<stem>_m<mesh>_p<primitive>_level<level>.bin".
std::string levelFileName(const std::string& stem, int mesh, int primitive, size_t level);

Result<ConvertResult> convertScene(const Scene& scene, const ConvertOptions& options = {});

// A converted document as a plain GLB of one level: every progressive
// primitive's attributes/indices replaced by level `level` decoded from its
// bufferViews (its last level if it has fewer), the extension removed.
Result<std::vector<uint8_t>> exportProgressiveLevel(const GltfSource& source, uint32_t level);

}  // namespace pwmesh
