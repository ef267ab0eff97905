// Test assets for the loader tests: meshes encoded with pwmesh::encodeMesh and
// wrapped in a minimal .glb / .gltf, written here (not by the converter) so the
// loader is tested on files whose every byte the test knows.
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "byte_files.h"
#include "node_tools.h"
#include "pwmesh/encoder.h"
#include "pwmesh/loader.h"
#include "test_meshes.h"

namespace pwmesh::test {

// A torus as glTF exports it (seam vertices duplicated) with NORMAL, TANGENT,
// TEXCOORD_0, COLOR_0, JOINTS_0 and WEIGHTS_0, so that every attribute kind is covered.
struct AttributedMesh {
  std::vector<float> positions, normals, tangents, uvs, colors, joints, weights;
  std::vector<uint32_t> indices;
  uint32_t vertexCount() const { return static_cast<uint32_t>(positions.size() / 3); }
};

inline AttributedMesh makeAttributedTorus(int ring, int tube) {
  AttributedMesh m;
  const float kPi = 3.14159265f, R = 1.0f, r = 0.35f;
  for (int i = 0; i <= ring; ++i)
    for (int j = 0; j <= tube; ++j) {
      const float u = 2 * kPi * float(i % ring) / float(ring), v = 2 * kPi * float(j % tube) / float(tube);
      m.positions.insert(m.positions.end(), {(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
      m.normals.insert(m.normals.end(), {std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)});
      m.tangents.insert(m.tangents.end(), {-std::sin(u), std::cos(u), 0, i < ring / 2 ? 1.0f : -1.0f});
      m.uvs.insert(m.uvs.end(), {float(i) / float(ring), float(j) / float(tube)});
      m.colors.insert(m.colors.end(), {0.5f + 0.5f * std::sin(u), 0.5f + 0.5f * std::cos(v), 0.25f, 1});
      // Two bones blended around the ring: the weights vary smoothly, sum to 1.
      const float t = 0.5f + 0.5f * std::cos(u);
      m.joints.insert(m.joints.end(), {float(i % ring < ring / 2 ? 0 : 2), 1, 3, 0});
      m.weights.insert(m.weights.end(), {t, 1 - t, 0, 0});
    }
  for (int i = 0; i < ring; ++i)
    for (int j = 0; j < tube; ++j) {
      const uint32_t a = uint32_t(i * (tube + 1) + j), b = uint32_t((i + 1) * (tube + 1) + j);
      m.indices.insert(m.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
    }
  return m;
}

inline std::vector<AttributeInput> attributeInputs(const AttributedMesh& m) {
  auto input = [](const char* name, codec::AttributeKind kind, int components, int bits, const std::vector<float>& values) {
    AttributeInput a;
    a.descriptor.name = name;
    a.descriptor.kind = kind;
    a.descriptor.components = static_cast<uint8_t>(components);
    a.descriptor.bits = static_cast<uint8_t>(bits);
    a.values = values.data();
    return a;
  };
  std::vector<AttributeInput> inputs = {input("NORMAL", codec::AttributeKind::Octahedral, 3, 10, m.normals),
                                        input("TANGENT", codec::AttributeKind::Octahedral, 4, 10, m.tangents),
                                        input("TEXCOORD_0", codec::AttributeKind::Quantized, 2, 12, m.uvs),
                                        input("COLOR_0", codec::AttributeKind::Quantized, 4, 8, m.colors),
                                        input("JOINTS_0", codec::AttributeKind::Integer, 4, 0, m.joints),
                                        input("WEIGHTS_0", codec::AttributeKind::Quantized, 4, 8, m.weights)};
  inputs[3].descriptor.componentType = 5121;  // normalized unsigned byte colours
  inputs[3].descriptor.normalized = true;
  inputs[4].descriptor.componentType = 5123;  // unsigned short joints
  return inputs;
}

inline EncodedStream encodeTestMesh(const TestMesh& mesh, int quantBits = 12, bool lifting = false) {
  EncodeOptions options;
  options.quantBits = quantBits;
  options.lifting = lifting;
  Result<EncodedStream> s = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount(), options);
  return s.isOk() ? std::move(*s) : EncodedStream{};
}

inline EncodedStream encodeAttributedMesh(const AttributedMesh& mesh, bool lifting = false) {
  EncodeOptions options;
  options.lifting = lifting;
  Result<EncodedStream> s = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(),
                                       static_cast<uint32_t>(mesh.indices.size() / 3), options, attributeInputs(mesh));
  return s.isOk() ? std::move(*s) : EncodedStream{};
}

// A made-up error per level, decreasing to 0 at the last level.
inline double testLevelError(size_t level, size_t levelCount) { return 0.125 * double(levelCount - 1 - level); }

// One primitive of the asset: a progressive stream, or a plain primitive without the extension.
struct AssetPrimitive {
  uint32_t mesh = 0;
  const EncodedStream* stream = nullptr;  // nullptr: a primitive without the extension
  uint32_t version = kExtensionVersion;
};

enum class AssetLayout {
  Glb,              // levels at the end of the BIN chunk
  GltfSplitLevels,  // a .gltf and one .bin per level (the converter's --split-levels)
  GltfDataUri,      // a .gltf with one base64 buffer
};

// The asset's JSON and binary parts. Level bufferViews are contiguous at the end
// of the binary data, after `fillerBytes` standing in for the fallback accessors.
struct TestAsset {
  nlohmann::json json;
  std::vector<uint8_t> bin;                 // Glb and GltfDataUri
  std::vector<std::vector<uint8_t>> files;  // GltfSplitLevels: one per level, in buffer order
  std::vector<std::string> fileNames;

  std::vector<uint8_t> glb() const { return glbWithJsonText(json.dump()); }
  // The GLB with `text` as its JSON chunk instead of json's.
  std::vector<uint8_t> glbWithJsonText(std::string text) const {
    while (text.size() % 4) text.push_back(' ');
    std::vector<uint8_t> binPadded = bin;
    while (binPadded.size() % 4) binPadded.push_back(0);
    std::vector<uint8_t> out;
    auto u32 = [&](uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
    };
    const size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + binPadded.size());
    u32(0x46546C67);
    u32(2);
    u32(uint32_t(total));
    u32(uint32_t(text.size()));
    u32(0x4E4F534A);
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
      u32(uint32_t(binPadded.size()));
      u32(0x004E4942);
      out.insert(out.end(), binPadded.begin(), binPadded.end());
    }
    return out;
  }
};

inline TestAsset makeTestAsset(const std::vector<AssetPrimitive>& primitives, AssetLayout layout = AssetLayout::Glb,
                               const std::string& baseName = "asset", size_t fillerBytes = 100) {
  using nlohmann::json;
  TestAsset a;
  json bufferViews = json::array(), accessors = json::array(), meshes = json::array(), buffers = json::array();
  // The stand-in for fallback data.
  a.bin.assign(fillerBytes, 0xAB);
  if (fillerBytes) bufferViews.push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", fillerBytes}});
  for (const AssetPrimitive& p : primitives) {
    while (meshes.size() <= p.mesh) meshes.push_back({{"primitives", json::array()}});
    json primitive = {{"mode", 4}};
    json attributes = json::object();
    const auto addAccessor = [&](const std::string& name, const char* type, int componentType, uint32_t count) {
      attributes[name] = accessors.size();
      accessors.push_back({{"componentType", componentType}, {"type", type}, {"count", count}});
    };
    const uint32_t last = p.stream && !p.stream->levels.empty() ? p.stream->levels.back().vertices : 3;
    addAccessor("POSITION", "VEC3", 5126, last);
    if (p.stream) {
      static const char* kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
      for (const codec::AttributeDescriptor& d : p.stream->attributes) addAccessor(d.name, kTypes[d.components], d.componentType, last);
    }
    primitive["attributes"] = attributes;
    if (p.stream) {
      json levels = json::array();
      size_t offset = 0;
      for (size_t k = 0; k < p.stream->levels.size(); ++k) {
        const uint32_t length = p.stream->levels[k].bytes;
        const uint8_t* bytes = p.stream->bytes.data() + offset;
        uint32_t bufferIndex = 0;
        size_t viewOffset = a.bin.size();
        if (layout == AssetLayout::GltfSplitLevels) {
          bufferIndex = static_cast<uint32_t>(a.files.size() + 1);  // buffer 0 holds the filler
          viewOffset = 0;
          a.files.emplace_back(bytes, bytes + length);
          a.fileNames.push_back(baseName + ".mesh" + std::to_string(p.mesh) + ".level" + std::to_string(k) + ".bin");
        } else {
          a.bin.insert(a.bin.end(), bytes, bytes + length);
        }
        levels.push_back({{"bufferView", bufferViews.size()},
                          {"vertexCount", 0},  // filled below from the stream header
                          {"triangleCount", p.stream->levels[k].triangles},
                          {"byteLength", length},
                          {"error", testLevelError(k, p.stream->levels.size())}});
        bufferViews.push_back({{"buffer", bufferIndex}, {"byteOffset", viewOffset}, {"byteLength", length}});
        offset += length;
      }
      // The header's level table holds the wedge counts.
      Result<codec::StreamHeader> header = codec::readStreamHeader(p.stream->bytes.data(), p.stream->bytes.size());
      for (size_t k = 0; header.isOk() && k < levels.size(); ++k) levels[k]["vertexCount"] = header->levels[k].wedgeCount;
      json ext = {{"version", p.version}, {"levels", levels}, {"attributes", attributes}};
      primitive["extensions"] = {{kExtensionName, ext}};
    }
    meshes[p.mesh]["primitives"].push_back(primitive);
  }
  json buffer0 = {{"byteLength", a.bin.size()}};
  if (layout != AssetLayout::Glb) buffer0["uri"] = "data:application/octet-stream;base64," + base64(a.bin);
  buffers.push_back(buffer0);
  for (size_t f = 0; f < a.files.size(); ++f) buffers.push_back({{"byteLength", a.files[f].size()}, {"uri", a.fileNames[f]}});
  a.json = {{"asset", {{"version", "2.0"}}},
            {"extensionsUsed", {kExtensionName}},
            {"buffers", buffers},
            {"bufferViews", bufferViews},
            {"accessors", accessors},
            {"meshes", meshes}};
  return a;
}

// Writes the asset: a .glb, or a .gltf (plus its level files) in `directory`. Returns the main file's path.
inline std::string writeTestAsset(const TestAsset& a, AssetLayout layout, const std::string& directory, const std::string& baseName) {
  if (layout == AssetLayout::Glb) {
    const std::string path = directory + "/" + baseName + ".glb";
    return writeBytes(path, a.glb()) ? path : std::string();
  }
  const std::string text = a.json.dump(1);
  const std::string path = directory + "/" + baseName + ".gltf";
  if (!writeBytes(path, std::vector<uint8_t>(text.begin(), text.end()))) return {};
  for (size_t f = 0; f < a.files.size(); ++f)
    if (!writeBytes(directory + "/" + a.fileNames[f], a.files[f])) return {};
  return path;
}

// Runs a command (a sample, the pwmesh tool); returns its exit code, and what it
// printed (stdout and stderr) in `output`.
inline int runTool(const std::string& command, std::string& output) {
  CommandResult r = runCommand(command);
  output = std::move(r.output);
  return r.exitCode;
}

// How many lines of `text` start with `prefix`.
inline size_t countLines(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  size_t n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) ++n;
  return n;
}

// The lines with "->", each from the arrow on: what the stream_levels sample
// says of every level, without the byte ranges.
inline std::string linesFromArrow(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find("->") != std::string::npos) out += line.substr(line.find("->")) + "\n";
  return out;
}

}  // namespace pwmesh::test
