// pwmesh encode IN.obj|ply|off OUT.pwm: the progressive codec on a bare mesh.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.h"
#include "pwmesh/bare_mesh.h"
#include "pwmesh/encoder.h"
#include "pwmesh/scene_reader.h"
#include "stream_file.h"

namespace pwmesh::cli {
namespace {

struct EncodeArgs {
  std::string input, output;
  int quant = 12;
  bool wgc = false;
  uint32_t baseVertices = 0;
  bool adaptive = false;
  int threshold = 200;
  EncodeOptions::Neighbours neighbours = EncodeOptions::Neighbours::FinalMesh;
  bool subdivisionAware = true;
  bool lifting = false;
  bool json = false;
};

void runEncode(const EncodeArgs& args, Context& ctx) {
  Result<Scene> scene = readScene(args.input);
  if (!scene) return fail(ctx, scene.status().message());
  if (scene->primitives.size() != 1)
    return fail(ctx, args.input + ": has " + std::to_string(scene->primitives.size()) +
                         " triangle primitives; encode takes one mesh (use convert for glTF assets)");
  const BareMesh mesh = bareMeshOf(scene->primitives[0]);
  EncodeOptions options;
  options.quantBits = args.quant;
  options.wgc = args.wgc;
  options.baseVertices = args.baseVertices;
  options.adaptive = args.adaptive;
  options.threshold = args.threshold;
  options.neighbours = args.neighbours;
  options.subdivisionAware = args.subdivisionAware;
  options.lifting = args.lifting;
  Result<EncodedStream> encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), options);
  if (!encoded) return fail(ctx, args.input + ": " + encoded.status().message());
  Status written = writeStreamFile(args.output, encoded->bytes);
  if (!written) return fail(ctx, written.message());

  const EncodedStream& s = *encoded;
  const double V = mesh.vertexCount();
  double connectivity = 0, geometry = 0;
  for (const EncodedLevel& l : s.levels) {
    connectivity += l.connectivityBits;
    geometry += l.geometryBits;
  }
  if (args.json) {
    nlohmann::json j;
    j["input"] = args.input;
    j["output"] = args.output;
    j["vertices"] = mesh.vertexCount();
    j["triangles"] = mesh.triangleCount() - s.droppedDegenerateTriangles;
    j["droppedDegenerateTriangles"] = s.droppedDegenerateTriangles;
    j["quant"] = args.quant;
    j["wgc"] = args.wgc;
    j["adaptive"] = args.adaptive;
    if (args.adaptive) {
      j["threshold"] = args.threshold;
      j["adaptiveNeighbours"] = neighboursName(args.neighbours);
      j["errorBound"] = s.maxError;  // per axis, mesh units, on top of the Q-bit grid
    }
    j["subdivisionMidpoints"] = s.subdivisionMidpoints;
    j["lifting"] = s.lifted;
    j["levels"] = nlohmann::json::array();
    for (const EncodedLevel& l : s.levels)
      j["levels"].push_back({{"vertices", l.vertices},
                             {"triangles", l.triangles},
                             {"bytes", l.bytes},
                             {"connectivityBits", l.connectivityBits},
                             {"geometryBits", l.geometryBits},
                             {"subdivision", l.subdivision}});
    j["bytes"] = s.bytes.size();
    j["bpv"] = double(s.bytes.size()) * 8 / V;
    j["connectivityBits"] = connectivity;
    j["geometryBits"] = geometry;
    std::cout << j.dump() << "\n";
    return;
  }
  std::printf("%s -> %s: %u vertices, %u triangles, Q=%d%s\n", args.input.c_str(), args.output.c_str(), mesh.vertexCount(),
              mesh.triangleCount() - s.droppedDegenerateTriangles, args.quant, args.wgc ? ", WGC" : "");
  if (s.droppedDegenerateTriangles) std::printf("dropped %u degenerate triangles (a repeated vertex)\n", s.droppedDegenerateTriangles);
  if (args.lifting && !s.lifted) std::printf("lifting left out: a lifted position would have left the grid's bounds\n");
  if (s.subdivisionMidpoints)
    std::printf("a 1:4 subdivision: %u of its vertices taken out first\n", s.subdivisionMidpoints);
  std::printf("%6s %10s %10s %10s %8s\n", "level", "vertices", "triangles", "bytes", "bpv");
  uint64_t cumulative = 0;
  for (size_t i = 0; i < s.levels.size(); ++i) {
    cumulative += s.levels[i].bytes;
    std::printf("%6zu %10u %10u %10llu %8.2f%s\n", i, s.levels[i].vertices, s.levels[i].triangles,
                static_cast<unsigned long long>(cumulative), double(cumulative) * 8 / V,
                s.levels[i].subdivision ? "  subdivision level" : "");
  }
  if (args.adaptive) std::printf("adaptive precision: error bound %.6g per axis (mesh units)\n", s.maxError);
  std::printf("total %zu bytes, %.2f bpv (connectivity %.2f, geometry %.2f)\n", s.bytes.size(), double(s.bytes.size()) * 8 / V,
              connectivity / V, geometry / V);
}

}  // namespace

void addEncodeCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<EncodeArgs>();
  auto* cmd = app.add_subcommand("encode", "Encode a bare mesh (OBJ, PLY, OFF) as a progressive .pwm stream");
  cmd->add_option("input", args->input, "input mesh")->required();
  cmd->add_option("output", args->output, "output .pwm stream")->required();
  cmd->add_option("--quant", args->quant, "position quantization bits (4-20)")->check(CLI::Range(4, 20));
  cmd->add_flag("--wgc", args->wgc, "Wavelet Geometric Criterion: keep sharp features in coarse levels");
  cmd->add_option("--base-vertices", args->baseVertices, "stop simplifying at this many vertices");
  cmd->add_flag("--adaptive", args->adaptive, "per-vertex adaptive precision; --quant is then the maximum precision Qm");
  cmd->add_option("--threshold", args->threshold, "adaptive: squared quantized nearest-neighbour distance to keep (default 200)")
      ->check(CLI::Range(1, 1 << 30));
  addNeighboursOption(*cmd, args->neighbours);
  addSubdivisionOption(*cmd, args->subdivisionAware);
  addLiftingOption(*cmd, args->lifting);
  cmd->add_flag("--json", args->json, "print a JSON report");
  cmd->callback([args, &ctx]() { runEncode(*args, ctx); });
}

}  // namespace pwmesh::cli
