// pwmesh verify ORIGINAL IN.pwm: exit 0 iff the last level is the original on the grid.
// pwmesh verify ORIGINAL OUT.glb: the same for every primitive of a converted
// glTF, and the rest of the document unchanged (pwmesh/converted_check.h).
#include <cstdio>
#include <cstring>

#include "command.h"
#include "pwmesh/bare_mesh.h"
#include "pwmesh/converted_check.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/lossless_check.h"
#include "pwmesh/position_quantizer.h"
#include "pwmesh/scene_reader.h"
#include "stream_file.h"

namespace pwmesh::cli {
namespace {

struct VerifyArgs {
  std::string original, stream;
  int quant = 0;  // 0: take it from the stream
};

bool isGltfPath(const std::string& path) {
  for (const char* ext : {".glb", ".gltf"})
    if (path.size() >= std::strlen(ext) && path.compare(path.size() - std::strlen(ext), std::strlen(ext), ext) == 0) return true;
  return false;
}

void runVerifyGltf(const VerifyArgs& args, const Scene& original, Context& ctx) {
  Result<Scene> converted = readGltf(args.stream);
  if (!converted) return fail(ctx, converted.status().message());
  Result<ConvertedCheck> checked = checkConverted(original, *converted);
  if (!checked) {
    const bool mismatch = checked.status().code() == StatusCode::Corrupt;
    return fail(ctx, args.stream + ": " + (mismatch ? "differs from " + args.original + ": " : "") + checked.status().message(),
                mismatch ? kExitMismatch : kExitError);
  }
  for (const ConvertedPrimitiveCheck& p : checked->progressive) {
    if (args.quant != 0 && args.quant != p.quantBits)
      return fail(ctx, args.stream + ": mesh " + std::to_string(p.mesh) + " primitive " + std::to_string(p.primitive) +
                           " is quantized at " + std::to_string(p.quantBits) + " bits, not " + std::to_string(args.quant),
                  kExitMismatch);
    std::printf("mesh %d primitive %d: %u levels, last level matches on the %d-bit grid%s: %u vertices, %u triangles\n", p.mesh,
                p.primitive, p.levels, p.quantBits, p.adaptive ? " (within its adaptive precision)" : "", p.vertices, p.triangles);
  }
  std::printf("%s matches %s: %zu progressive primitives, %zu passed through, the rest of the document unchanged\n",
              args.stream.c_str(), args.original.c_str(), checked->progressive.size(), checked->passedThrough);
}

void runVerify(const VerifyArgs& args, Context& ctx) {
  Result<Scene> scene = readScene(args.original);
  if (!scene) return fail(ctx, scene.status().message());
  if (isGltfPath(args.stream)) return runVerifyGltf(args, *scene, ctx);
  if (scene->primitives.size() != 1)
    return fail(ctx, args.original + ": verify of a bare stream takes a file with one mesh");
  Result<std::vector<uint8_t>> bytes = readStreamFile(args.stream);
  if (!bytes) return fail(ctx, bytes.status().message());
  codec::StreamDecoder decoder;
  Status status = decoder.decodeStream(bytes->data(), bytes->size());
  if (!status) return fail(ctx, args.stream + ": " + status.message());
  const codec::QuantGrid& grid = decoder.header().grid;
  if (args.quant != 0 && args.quant != grid.bits)
    return fail(ctx, args.stream + ": quantized at " + std::to_string(grid.bits) + " bits, not " + std::to_string(args.quant), kExitMismatch);

  const BareMesh mesh = bareMeshOf(scene->primitives[0]);
  const codec::QuantGrid expected = computeQuantGrid(mesh.positions.data(), mesh.vertexCount(), grid.bits);
  if (expected.range != grid.range || expected.origin[0] != grid.origin[0] || expected.origin[1] != grid.origin[1] ||
      expected.origin[2] != grid.origin[2])
    return fail(ctx, args.stream + ": its quantization grid is not the one of " + args.original, kExitMismatch);
  GridMesh source{quantizePositions(mesh.positions.data(), mesh.vertexCount(), grid), mesh.triangles};
  GridMesh decoded{decoder.mesh().positions, decoder.mesh().triangles};
  if (decoder.mesh().adaptive) {
    // Adaptive precision: every vertex within half a cell of its own precision.
    double maxErrorGrid = 0;
    Status within = checkWithinPrecision(source, decoded, decoder.mesh().precisionShift, maxErrorGrid);
    if (!within) return fail(ctx, args.stream + ": differs from " + args.original + ": " + within.message(), kExitMismatch);
    std::printf("%s is within its adaptive precision bound of %s: max error %.0f grid units (%.6g in mesh units), %u vertices, %u triangles\n",
                args.stream.c_str(), args.original.c_str(), maxErrorGrid, maxErrorGrid * double(grid.delta()), decoder.mesh().vertexCount(),
                decoder.mesh().triangleCount());
    return;
  }
  Status same = checkSameOnGrid(source, decoded);
  if (!same) return fail(ctx, args.stream + ": differs from " + args.original + ": " + same.message(), kExitMismatch);
  std::printf("%s matches %s on the %d-bit grid: %u vertices, %u triangles, %u levels\n", args.stream.c_str(), args.original.c_str(),
              grid.bits, decoder.mesh().vertexCount(), decoder.mesh().triangleCount(), decoder.levelCount());
}

}  // namespace

void addVerifyCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<VerifyArgs>();
  auto* cmd = app.add_subcommand("verify", "Check that a .pwm stream's last level, or every primitive of a converted .glb, is the original on its grid (exit 3 if not)");
  cmd->add_option("original", args->original, "the original mesh")->required();
  cmd->add_option("stream", args->stream, "the .pwm stream, or the .glb/.gltf pwmesh convert wrote")->required();
  cmd->add_option("--quant", args->quant, "also require this many quantization bits")->check(CLI::Range(4, 20));
  cmd->callback([args, &ctx]() { runVerify(*args, ctx); });
}

}  // namespace pwmesh::cli
