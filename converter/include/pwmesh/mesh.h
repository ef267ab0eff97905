// The in-memory mesh model the converter works on: one triangle list per
// primitive, with every vertex attribute kept as floats in source order.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pwmesh {

// glTF accessor component types, with their glTF enum values.
enum class ComponentType : uint32_t {
  Int8 = 5120,
  UInt8 = 5121,
  Int16 = 5122,
  UInt16 = 5123,
  UInt32 = 5125,
  Float = 5126,
};

struct VertexAttribute {
  std::string name;        // glTF semantic: NORMAL, TEXCOORD_0, COLOR_0, JOINTS_0, _CUSTOM, ...
  int components = 0;      // 1..4 (SCALAR..VEC4)
  ComponentType sourceType = ComponentType::Float;
  bool normalized = false; // normalized integers are stored here already mapped to [0,1] or [-1,1]
  std::vector<float> values;  // vertexCount * components; integer attributes are exact
};

struct Primitive {
  int mesh = 0;        // index of the mesh in the source document (0 for OBJ/PLY/OFF)
  int primitive = 0;   // index of the primitive within that mesh
  std::vector<float> positions;             // x, y, z per vertex
  std::vector<VertexAttribute> attributes;  // every attribute but POSITION, in source order
  std::vector<uint32_t> indices;            // triangle list, 3 per triangle
  int sourceMode = 4;  // glTF mode of the source: strips (5) and fans (6) arrive here as lists
  bool sourceIndexed = true;

  uint32_t vertexCount() const { return static_cast<uint32_t>(positions.size() / 3); }
  uint32_t triangleCount() const { return static_cast<uint32_t>(indices.size() / 3); }
  const VertexAttribute* findAttribute(std::string_view name) const {
    for (const auto& a : attributes)
      if (a.name == name) return &a;
    return nullptr;
  }
};

struct GltfSource;  // converter/include/pwmesh/gltf_source.h

// Everything read from one input file.
struct Scene {
  std::string sourcePath;
  std::string format;  // "obj", "ply", "off", "gltf" or "glb"
  std::vector<Primitive> primitives;  // every triangle primitive, in document order
  std::vector<std::string> warnings;  // what was read but is not represented above
  // For glTF input: the source document, so that writing it back loses nothing.
  std::shared_ptr<const GltfSource> gltf;
};

}  // namespace pwmesh
