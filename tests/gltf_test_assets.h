// Small glTF documents built inside the tests: a JSON document plus one
// binary buffer, written as .gltf (data URI or external .bin) or as .glb by
// hand, independent of pwmesh's own GLB writer.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "byte_files.h"
#include "test_paths.h"

namespace pwmesh::test {

using Json = nlohmann::json;

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline void appendLe32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

// The test machine is little-endian, like glTF.
template <class T>
void appendRaw(std::vector<uint8_t>& out, const std::vector<T>& values) {
  const size_t at = out.size();
  out.resize(at + values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(out.data() + at, values.data(), values.size() * sizeof(T));
}

// A fake PNG: the signature and a few bytes; never decoded by pwmesh.
inline std::vector<uint8_t> fakePng(uint8_t seed) {
  return {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, seed, 1, 2, 3, uint8_t(seed + 1)};
}

class TestAsset {
 public:
  Json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<uint8_t> bin;

  // Appends raw bytes on a 4-byte boundary; returns their offset.
  size_t addBytes(const std::vector<uint8_t>& bytes) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    const size_t offset = bin.size();
    bin.insert(bin.end(), bytes.begin(), bytes.end());
    return offset;
  }
  template <class T>
  size_t add(const std::vector<T>& values) {
    std::vector<uint8_t> bytes;
    appendRaw(bytes, values);
    return addBytes(bytes);
  }
  int addView(size_t offset, size_t length, int stride = 0) {
    Json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
    if (stride) view["byteStride"] = stride;
    doc["bufferViews"].push_back(view);
    return static_cast<int>(doc["bufferViews"].size() - 1);
  }
  template <class T>
  int addViewOf(const std::vector<T>& values, int stride = 0) {
    const size_t offset = add(values);
    return addView(offset, values.size() * sizeof(T), stride);
  }
  int addAccessor(Json accessor) {
    doc["accessors"].push_back(accessor);
    return static_cast<int>(doc["accessors"].size() - 1);
  }
  // An accessor over a whole new bufferView holding `values`.
  template <class T>
  int addAccessorOf(const std::vector<T>& values, int componentType, const char* type, int components,
                    bool normalized = false) {
    Json accessor = {{"bufferView", addViewOf(values)},
                     {"componentType", componentType},
                     {"count", values.size() / size_t(components)},
                     {"type", type}};
    if (normalized) accessor["normalized"] = true;
    return addAccessor(accessor);
  }
  void addPrimitive(Json primitive, size_t mesh = 0) {
    while (doc["meshes"].size() <= mesh) doc["meshes"].push_back({{"primitives", Json::array()}});
    doc["meshes"][mesh]["primitives"].push_back(primitive);
  }
  void requireExtension(const std::string& name) {
    doc["extensionsUsed"].push_back(name);
    doc["extensionsRequired"].push_back(name);
  }

  Json documentWithBuffer(const Json& buffer) const {
    Json out = doc;
    if (!bin.empty()) out["buffers"] = Json::array({buffer});
    return out;
  }
  std::string writeGltfDataUri(const std::string& name) const {
    const std::string path = tempPath(name + ".gltf");
    writeText(path, documentWithBuffer({{"byteLength", bin.size()},
                                        {"uri", "data:application/octet-stream;base64," + base64(bin)}})
                        .dump());
    return path;
  }
  std::string writeGltfExternal(const std::string& name) const {
    const std::string path = tempPath(name + ".gltf");
    writeBytes(tempPath(name + ".bin"), bin);
    writeText(path, documentWithBuffer({{"byteLength", bin.size()}, {"uri", name + ".bin"}}).dump());
    return path;
  }
  // declaredByteLength: what buffers[0].byteLength says (default: the truth).
  std::vector<uint8_t> glbBytes(size_t declaredByteLength = 0) const {
    std::string json =
        documentWithBuffer({{"byteLength", declaredByteLength ? declaredByteLength : bin.size()}}).dump();
    while (json.size() % 4) json.push_back(' ');
    std::vector<uint8_t> padded = bin;
    while (padded.size() % 4) padded.push_back(0);
    std::vector<uint8_t> out;
    appendLe32(out, 0x46546C67);
    appendLe32(out, 2);
    appendLe32(out, static_cast<uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + padded.size())));
    appendLe32(out, static_cast<uint32_t>(json.size()));
    appendLe32(out, 0x4E4F534A);
    out.insert(out.end(), json.begin(), json.end());
    if (!bin.empty()) {
      appendLe32(out, static_cast<uint32_t>(padded.size()));
      appendLe32(out, 0x004E4942);
      out.insert(out.end(), padded.begin(), padded.end());
    }
    return out;
  }
  std::string writeGlb(const std::string& name) const {
    const std::string path = tempPath(name + ".glb");
    writeBytes(path, glbBytes());
    return path;
  }
};

}  // namespace pwmesh::test
