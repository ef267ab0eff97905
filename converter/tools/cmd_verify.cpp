// pwmesh verify ORIGINAL IN.pwm: exit 0 iff the last level is the original on the grid.
#include <cstdio>

#include "command.h"
#include "pwmesh/bare_mesh.h"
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

void runVerify(const VerifyArgs& args, Context& ctx) {
  Result<Scene> scene = readScene(args.original);
  if (!scene) return fail(ctx, scene.status().message());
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
  auto* cmd = app.add_subcommand("verify", "Check that a .pwm stream's last level is the original mesh on its grid (exit 3 if not)");
  cmd->add_option("original", args->original, "the original mesh")->required();
  cmd->add_option("stream", args->stream, "the .pwm stream")->required();
  cmd->add_option("--quant", args->quant, "also require this many quantization bits")->check(CLI::Range(4, 20));
  cmd->callback([args, &ctx]() { runVerify(*args, ctx); });
}

}  // namespace pwmesh::cli
