// pwmesh decode IN.pwm OUT.ply|obj [--level K]: writes one level as a plain mesh.
// pwmesh decode IN.glb OUT.glb [--level K]: a converted asset as a plain glTF of one level.
#include <cstdio>

#include "command.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/scene_reader.h"
#include "pwmesh/mesh_writer.h"
#include "stream_file.h"

namespace pwmesh::cli {
namespace {

struct DecodeArgs {
  std::string input, output;
  int level = -1;  // -1: the last level
};

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void runDecodeGltf(const DecodeArgs& args, Context& ctx) {
  Result<Scene> scene = readGltf(args.input);
  if (!scene) return fail(ctx, scene.status().message());
  const uint32_t level = args.level < 0 ? UINT32_MAX : static_cast<uint32_t>(args.level);
  Result<std::vector<uint8_t>> glb = exportProgressiveLevel(*scene->gltf, level);
  if (!glb) return fail(ctx, args.input + ": " + glb.status().message());
  Status written = writeStreamFile(args.output, *glb);
  if (!written) return fail(ctx, written.message());
  std::printf("%s: level %s -> %s\n", args.input.c_str(), args.level < 0 ? "last" : std::to_string(args.level).c_str(),
              args.output.c_str());
}

void runDecode(const DecodeArgs& args, Context& ctx) {
  if (endsWith(args.input, ".glb") || endsWith(args.input, ".gltf")) return runDecodeGltf(args, ctx);
  Result<std::vector<uint8_t>> bytes = readStreamFile(args.input);
  if (!bytes) return fail(ctx, bytes.status().message());
  codec::StreamDecoder decoder;
  const uint32_t last = args.level < 0 ? UINT32_MAX : static_cast<uint32_t>(args.level);
  Status status = decoder.decodeStream(bytes->data(), bytes->size(), last);
  if (!status) return fail(ctx, args.input + ": " + status.message());
  if (args.level >= 0 && uint32_t(args.level) >= decoder.levelCount())
    return fail(ctx, args.input + ": has levels 0.." + std::to_string(decoder.levelCount() - 1) + ", not " + std::to_string(args.level),
                kExitUsage);
  const std::vector<float> positions = decoder.positionsAsFloat();
  const codec::MeshState& mesh = decoder.mesh();
  Status written = writeMeshFile(args.output, positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount());
  if (!written) return fail(ctx, written.message());
  std::printf("%s: level %u of %u: %u vertices, %u triangles -> %s\n", args.input.c_str(), decoder.levelsDecoded() - 1,
              decoder.levelCount() - 1, mesh.vertexCount(), mesh.triangleCount(), args.output.c_str());
}

}  // namespace

void addDecodeCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<DecodeArgs>();
  auto* cmd = app.add_subcommand("decode", "Decode a .pwm stream (all levels, or up to --level) to PLY or OBJ, or a converted .glb to a plain .glb");
  cmd->add_option("input", args->input, "input .pwm stream")->required();
  cmd->add_option("output", args->output, "output mesh (.ply or .obj)")->required();
  cmd->add_option("--level", args->level, "the level to write (0 is the base mesh; default: the last)")->check(CLI::NonNegativeNumber);
  cmd->callback([args, &ctx]() { runDecode(*args, ctx); });
}

}  // namespace pwmesh::cli
