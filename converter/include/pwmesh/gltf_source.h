// The glTF document a Scene was read from, kept whole so that writing it back
// loses nothing: the original JSON (as parsed by nlohmann, not tinygltf's
// re-serialization, which drops bufferView/accessor/buffer extensions), the
// bytes of every buffer and the encoded bytes of every image.
//
// A converter that re-encodes some primitives copies this document, replaces
// those primitives' `attributes`/`indices` with new accessors, adds its
// extension, and copies everything else verbatim (see gltf_passthrough.h).
// Indices into document["accessors"], ["bufferViews"], ["images"], ... are the
// source's; buffers[i] and images[i] line up with document["buffers"][i] and
// document["images"][i].
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pwmesh {

// One image's encoded bytes (PNG, JPEG, KTX2, WebP, ...). Never decoded.
struct GltfImage {
  std::vector<uint8_t> bytes;
  // From the JSON `mimeType`, else the data URI, else sniffed from the bytes,
  // else guessed from the file extension; empty if none of those tells.
  std::string mimeType;
};

// A primitive readGltf did not put into Scene::primitives. It stays in the
// document untouched, so a writer copies it through as it was.
struct GltfPassThroughPrimitive {
  int mesh = 0;
  int primitive = 0;
  std::string reason;  // e.g. "mode 1 (LINES) is not a triangle mode"
};

struct GltfSource {
  std::string path;       // the .gltf or .glb that was read
  std::string directory;  // the directory relative URIs were resolved against
  bool binary = false;    // true for .glb
  nlohmann::json document;  // the source JSON, unchanged
  // buffers[i]: exactly document["buffers"][i]["byteLength"] bytes (for a GLB
  // the BIN chunk without its padding; external files and data URIs resolved).
  std::vector<std::vector<uint8_t>> buffers;
  // images[i] for document["images"][i], whether it came from a bufferView, a
  // data URI or an external file.
  std::vector<GltfImage> images;
  // Primitives that are not encodable (points, lines, morph targets, ...), in
  // document order.
  std::vector<GltfPassThroughPrimitive> passedThrough;
};

}  // namespace pwmesh
