// Opens a converted .glb or .gltf and decodes each progressive primitive level
// by level, printing every level's counts, bytes and error as it goes. With
// --quantized it asks for the codec's integers instead of floats and prints,
// for the last level, how an engine would upload them with KHR_mesh_quantization.
//
//   decode_levels [--quantized] model.glb
#include <cstdio>
#include <cstring>
#include <string_view>

#include "pwmesh/loader.h"

namespace {

const char* typeName(uint16_t componentType) {
  switch (componentType) {
    case pwmesh::kComponentByte: return "BYTE";
    case pwmesh::kComponentUnsignedByte: return "UNSIGNED_BYTE";
    case pwmesh::kComponentShort: return "SHORT";
    case pwmesh::kComponentUnsignedShort: return "UNSIGNED_SHORT";
    default: return "UNSIGNED_INT";
  }
}

// One line per attribute: its integer type, byteStride and dequantization.
void printQuantized(std::string_view name, const pwmesh::QuantizedData& q) {
  std::printf("    %.*s: %u x %s, byteStride %zu, ", int(name.size()), name.data(), q.components, typeName(q.componentType), q.vertexBytes());
  if (q.encoding == pwmesh::QuantizedEncoding::Octahedral) {
    std::printf("octahedral, %d bits\n", q.bits);
    return;
  }
  std::printf("value = offset + scale * q with offset (");
  for (uint32_t c = 0; c < q.components; ++c) std::printf(c ? ", %g" : "%g", static_cast<double>(q.offset[c]));
  std::printf(") scale %g\n", static_cast<double>(q.scale[0]));
}

}  // namespace

int main(int argc, char** argv) {
  const bool quantized = argc == 3 && std::strcmp(argv[1], "--quantized") == 0;
  if (argc != 2 && !quantized) {
    std::fprintf(stderr, "usage: decode_levels [--quantized] model.glb\n");
    return 2;
  }
  pwmesh::LoaderOptions options;
  if (quantized) options.outputFormat = pwmesh::OutputFormat::Quantized;
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::openFile(argv[argc - 1], options);
  if (!asset) {
    std::fprintf(stderr, "decode_levels: %s\n", asset.status().message().c_str());
    return 1;
  }
  int exitCode = 0;
  for (size_t p = 0; p < asset->primitives().size(); ++p) {
    const pwmesh::PrimitiveInfo& info = asset->primitives()[p];
    std::printf("mesh %u primitive %u: %zu levels\n", info.mesh, info.primitive, info.levels.size());
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(p);
    if (!mesh) {
      std::fprintf(stderr, "decode_levels: %s\n", mesh.status().message().c_str());
      exitCode = 1;
      continue;
    }
    for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
      // All bytes are in memory: decodeTo fetches level k from the asset.
      pwmesh::Status status = mesh->decodeTo(k);
      if (!status) {
        std::fprintf(stderr, "decode_levels: %s\n", status.message().c_str());
        exitCode = 1;
        break;
      }
      const pwmesh::MeshView view = mesh->view();
      const pwmesh::LevelInfo& level = mesh->level(k);
      std::printf("  level %u: %u vertices, %u triangles, %llu bytes, error %g\n", k, view.vertexCount, view.triangleCount,
                  static_cast<unsigned long long>(level.byteLength), static_cast<double>(level.error));
      if (quantized && k + 1 == mesh->levelCount()) {
        // POSITION's offset and scale are the node's translation and uniform scale.
        printQuantized("POSITION", view.quantizedPositions);
        for (size_t a = 0; a < view.attributeCount; ++a)
          printQuantized(view.attributes[a].name, view.attributes[a].quantized);
      }
    }
  }
  return exitCode;
}
