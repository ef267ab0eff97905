// libFuzzer target for the loader: everything an engine hands it is untrusted.
// The first byte picks the entry point, the rest is the input:
//   0 glTF/GLB -> ProgressiveAsset::fromBytes -> decodeTo every level, Float32
//   1 the same with OutputFormat::Quantized
//   2 glTF/GLB -> decodeNext level by level from levelBytes (the streaming path)
//   3 a raw .pwm stream -> codec::StreamDecoder::decodeStream, then its outputs
//   4 the extension JSON alone -> ProgressiveMesh::fromExtensionJson
// Limits are smaller than the defaults so that a stream that declares a huge
// mesh is refused rather than allocated: within them, any large allocation,
// sanitizer report or trap is a bug. Every view handed out must index only its
// own vertices (the loader's promise), checked by abort().
// Built by scripts/fuzz.sh with clang; replay_main.cpp runs it in every build.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/loader.h"

namespace {

constexpr uint32_t kMaxVertices = 1u << 18, kMaxTriangles = 1u << 19;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "loader_fuzzer: broken invariant: %s\n", what);
    std::abort();
  }
}

void checkView(const pwmesh::MeshView& v) {
  check(v.vertexCount <= kMaxVertices && v.triangleCount <= kMaxTriangles, "view within the limits");
  for (size_t i = 0; i < 3 * size_t(v.triangleCount); ++i) check(v.indices[i] < v.vertexCount, "index < vertexCount");
  // Touch every output so ASan sees a short buffer.
  volatile float sink = 0;
  if (v.positions && v.vertexCount) sink = v.positions[3 * size_t(v.vertexCount) - 1];
  for (size_t a = 0; a < v.attributeCount; ++a)
    if (v.attributes[a].data && v.vertexCount) sink = v.attributes[a].data[size_t(v.vertexCount) * v.attributes[a].components - 1];
  (void)sink;
}

void decodeAsset(const uint8_t* data, size_t size, pwmesh::OutputFormat format, bool streaming) {
  pwmesh::LoaderOptions options;
  options.limits.maxVertices = kMaxVertices;
  options.limits.maxTriangles = kMaxTriangles;
  options.outputFormat = format;
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::fromBytes(data, size, options);
  if (!asset) return;
  for (size_t p = 0; p < asset->primitives().size(); ++p) {
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(p);
    if (!mesh) continue;
    for (uint32_t level = 0; level < mesh->levelCount(); ++level) {
      const uint32_t before = mesh->decodedLevels();
      pwmesh::Status status;
      if (streaming) {
        const pwmesh::ByteSpan bytes = asset->levelBytes(p, level);
        status = mesh->decodeNext(bytes);
      } else {
        status = mesh->decodeTo(level);
      }
      checkView(mesh->view());
      (void)mesh->delta();
      if (!status) {
        check(mesh->decodedLevels() == before, "a failed level keeps the mesh");
        break;
      }
    }
    (void)mesh->levelForError(0.01f);
  }
}

void decodeRawStream(const uint8_t* data, size_t size) {
  pwmesh::codec::DecodeLimits limits;
  limits.maxVertices = kMaxVertices;
  limits.maxTriangles = kMaxTriangles;
  pwmesh::codec::StreamDecoder decoder(limits);
  (void)decoder.decodeStream(data, size);
  if (decoder.levelsDecoded() == 0) return;
  (void)decoder.positionsAsFloat();
  for (size_t a = 0; a < decoder.header().attributes.size(); ++a) (void)decoder.attributeAsFloat(a);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t mode = data[0];
  ++data, --size;
  switch (mode % 5) {
    case 0: decodeAsset(data, size, pwmesh::OutputFormat::Float32, false); break;
    case 1: decodeAsset(data, size, pwmesh::OutputFormat::Quantized, false); break;
    case 2: decodeAsset(data, size, (mode & 0x80) ? pwmesh::OutputFormat::Quantized : pwmesh::OutputFormat::Float32, true); break;
    case 3: decodeRawStream(data, size); break;
    case 4:
      (void)pwmesh::ProgressiveMesh::fromExtensionJson(std::string_view(reinterpret_cast<const char*>(data), size));
      (void)pwmesh::glbPrefixSize(data, size);
      break;
  }
  return 0;
}
