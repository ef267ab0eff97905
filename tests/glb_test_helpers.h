// For the conversion tests: the assets they convert, and reading back what
// the converter wrote (a GLB's document and BIN chunk, and the open edges of a
// triangle list, where a cracked seam would show).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pwmesh/file_io.h"
#include "pwmesh/glb_container.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// Writes a converted GLB to the temporary file `name` and reads it back as a
// scene, as a user of the converter would open it.
inline Result<Scene> readBackGlb(const std::vector<uint8_t>& glb, const std::string& name) {
  const std::string path = tempPath(name);
  if (Status written = writeFileBytes(path, glb); !written) return written;
  return readGltf(path);
}

struct ConversionAsset {
  std::string name, path;
};

// The samples, and the shared glTF models when present (the large ones not
// under sanitizers, to keep the run short).
inline std::vector<ConversionAsset> conversionAssets() {
  std::vector<ConversionAsset> out;
  for (const char* s : {"Fox.glb", "BoxTextured.glb", "spot.obj"}) out.push_back({s, samplePath(s)});
  const std::pair<const char*, bool> shared[] = {{"Duck.glb", false},
                                                 {"SheenCloth.glb", true},
                                                 {"FlightHelmet/FlightHelmet.gltf", true},
                                                 {"MorphStressTest/MorphStressTest.gltf", false}};
  for (const auto& [name, large] : shared) {
    const std::string path = sharedModel(name);
    if (!path.empty() && !(large && kSanitized)) out.push_back({name, path});
  }
  return out;
}

// An asset name as part of a file name.
inline std::string safeName(std::string s) {
  for (char& c : s)
    if (c == '/' || c == '.') c = '_';
  return s;
}

// The GLB's document and BIN chunk as a GltfSource (enough for decodeAccessor).
inline GltfSource glbSource(const std::vector<uint8_t>& glb) {
  GltfSource source;
  Result<GlbChunks> chunks = parseGlb(glb.data(), glb.size());
  EXPECT_TRUE(chunks) << chunks.status().message();
  if (!chunks) return source;
  source.binary = true;
  source.document = nlohmann::json::parse(chunks->json);
  if (chunks->bin) {
    const size_t length = source.document["buffers"][0]["byteLength"].get<size_t>();
    EXPECT_LE(length, chunks->binSize);
    source.buffers.emplace_back(chunks->bin, chunks->bin + std::min(length, chunks->binSize));
  }
  return source;
}

// Directed edges without their opposite: 0 for a closed, consistently oriented surface.
inline size_t openEdges(const std::vector<uint32_t>& triangles) {
  std::set<std::pair<uint32_t, uint32_t>> directed;
  for (size_t f = 0; f + 2 < triangles.size(); f += 3)
    for (int k = 0; k < 3; ++k) directed.insert({triangles[f + size_t(k)], triangles[f + size_t((k + 1) % 3)]});
  size_t open = 0;
  for (const auto& e : directed)
    if (!directed.count({e.second, e.first})) ++open;
  return open;
}

}  // namespace pwmesh::test
