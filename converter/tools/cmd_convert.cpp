// pwmesh convert IN OUT.glb: every triangle primitive becomes an
// EXT_mesh_progressive_wavelet stream inside one GLB.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.h"
#include "pwmesh/draco_baseline.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/scene_reader.h"
#include "stream_file.h"

namespace pwmesh::cli {
namespace {

// A progress bar on stderr, drawn only when stderr is a terminal and the work
// has taken longer than `delaySeconds` (short conversions print nothing).
class ProgressBar {
 public:
  ProgressBar(bool enabled, double delaySeconds)
      : enabled_(enabled && isatty(STDERR_FILENO)), delay_(delaySeconds), start_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { clear(); }

  void update(uint64_t done, uint64_t total) {
    if (!enabled_ || total == 0) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (!shown_ && elapsed < delay_) return;
    shown_ = true;
    const int width = 30, filled = static_cast<int>(width * done / total);
    std::fprintf(stderr, "\rpwmesh: converting [%s%s] %3d%%", std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), ' ').c_str(), static_cast<int>(100 * done / total));
    std::fflush(stderr);
  }
  // Erases the bar so that what follows starts on a clean line.
  void clear() {
    if (!shown_) return;
    std::fprintf(stderr, "\r%60s\r", "");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
  double delay_;
  std::chrono::steady_clock::time_point start_;
};

struct ConvertArgs {
  std::string input, output;
  ConvertOptions options;
  std::string fallback = "base";
  bool json = false;
  bool quiet = false;
  double progressDelay = 1.0;  // seconds of work before the progress bar appears
};

// Draco at the same quantization, for scale: the whole primitive, attributes included.
long long dracoBytes(const Primitive& primitive, const ConvertOptions& options) {
  draco_baseline::DracoOptions d;
  d.quantPosition = options.encode.quantBits;
  d.quantNormal = options.quantNormal;
  d.quantTexcoord = options.quantTexcoord;
  d.quantColor = options.quantColor;
  d.quantGeneric = options.quantWeights;
  d.positionsOnly = false;
  Result<std::vector<uint8_t>> bytes = draco_baseline::encodePrimitive(primitive, d);
  return bytes ? static_cast<long long>(bytes->size()) : -1;
}

// A .gltf's external buffers and images count as input too.
size_t externalBytes(const GltfSource& source) {
  size_t total = 0;
  const nlohmann::json& d = source.document;
  for (size_t i = 0; i < source.buffers.size(); ++i)
    if (d.contains("buffers") && i < d["buffers"].size() && d["buffers"][i].contains("uri")) total += source.buffers[i].size();
  for (size_t i = 0; i < source.images.size(); ++i)
    if (d.contains("images") && i < d["images"].size() && d["images"][i].contains("uri")) total += source.images[i].bytes.size();
  return total;
}

void runConvert(ConvertArgs& args, Context& ctx) {
  if (args.fallback == "base") args.options.fallback = FallbackMode::Base;
  else if (args.fallback == "full") args.options.fallback = FallbackMode::Full;
  else if (args.fallback == "none") args.options.fallback = FallbackMode::None;
  else return fail(ctx, "--fallback must be base, full or none, not '" + args.fallback + "'", kExitUsage);

  const std::filesystem::path output(args.output);
  args.options.splitLevelsStem = output.stem().string();

  Result<Scene> scene = readScene(args.input);
  if (!scene) return fail(ctx, scene.status().message());
  ProgressBar bar(!args.quiet, args.progressDelay);
  args.options.progress = [&bar](uint64_t done, uint64_t total) { bar.update(done, total); };
  Result<ConvertResult> converted = convertScene(*scene, args.options);
  bar.clear();
  if (!converted) return fail(ctx, args.input + ": " + converted.status().message());
  Status written = writeStreamFile(args.output, converted->glb);
  if (!written) return fail(ctx, written.message());
  size_t outputSize = converted->glb.size();
  std::vector<std::string> levelFiles;
  for (const ConvertedFile& file : converted->levelFiles) {
    const std::string path = (output.parent_path() / file.name).string();
    Status levelWritten = writeStreamFile(path, file.bytes);
    if (!levelWritten) return fail(ctx, levelWritten.message());
    outputSize += file.bytes.size();
    levelFiles.push_back(path);
  }
  Result<std::vector<uint8_t>> inputBytes = readStreamFile(args.input);
  size_t inputSize = inputBytes ? inputBytes->size() : 0;
  if (scene->gltf && !scene->gltf->binary) inputSize += externalBytes(*scene->gltf);

  std::vector<long long> draco;
  for (const ConvertedPrimitive& p : converted->primitives)
    draco.push_back(dracoBytes(scene->primitives[p.sceneIndex], args.options));

  if (args.json) {
    nlohmann::json j;
    j["input"] = args.input;
    j["output"] = args.output;
    j["inputBytes"] = inputSize;
    j["outputBytes"] = outputSize;  // the GLB and, with --split-levels, the level files
    j["levelFiles"] = levelFiles;
    j["fallback"] = args.fallback;
    j["primitives"] = nlohmann::json::array();
    for (size_t i = 0; i < converted->primitives.size(); ++i) {
      const ConvertedPrimitive& p = converted->primitives[i];
      const uint32_t vertices = p.levels.back().positions;
      nlohmann::json levels = nlohmann::json::array();
      for (const ConvertedLevel& l : p.levels)
        levels.push_back({{"vertices", l.vertices}, {"triangles", l.triangles}, {"bytes", l.bytes}, {"error", l.error}});
      j["primitives"].push_back({{"mesh", p.mesh},
                                 {"primitive", p.primitive},
                                 {"vertices", vertices},
                                 {"unreferencedVertices", p.unreferencedVertices},
                                 {"triangles", p.levels.back().triangles},
                                 {"levels", levels},
                                 {"bytes", p.bytes},
                                 {"bpv", vertices ? double(p.bytes) * 8 / vertices : 0.0},
                                 {"subdivisionMidpoints", p.subdivisionMidpoints},
                                 {"lifting", p.lifted},
                                 {"dracoBytes", draco[i]}});
    }
    j["passedThrough"] = nlohmann::json::array();
    for (const GltfPassThroughPrimitive& p : converted->passedThrough)
      j["passedThrough"].push_back({{"mesh", p.mesh}, {"primitive", p.primitive}, {"reason", p.reason}});
    j["warnings"] = converted->warnings;
    std::cout << j.dump() << "\n";
    return;
  }
  for (const std::string& w : converted->warnings) std::fprintf(stderr, "pwmesh: warning: %s\n", w.c_str());
  if (args.quiet) return;
  std::printf("%s -> %s: %zu -> %zu bytes, %zu progressive primitives, %zu passed through\n", args.input.c_str(),
              args.output.c_str(), inputSize, outputSize, converted->primitives.size(), converted->passedThrough.size());
  for (size_t i = 0; i < converted->primitives.size(); ++i) {
    const ConvertedPrimitive& p = converted->primitives[i];
    std::printf("mesh %d primitive %d: %u vertices, %u triangles, %zu attributes\n", p.mesh, p.primitive, p.sourceVertices,
                p.sourceTriangles, p.attributes.size());
    if (p.subdivisionMidpoints)
      std::printf("a 1:4 subdivision: %u of its vertices taken out first\n", p.subdivisionMidpoints);
    std::printf("%6s %10s %10s %10s %12s\n", "level", "vertices", "triangles", "kB", "error");
    uint64_t cumulative = 0;
    for (size_t k = 0; k < p.levels.size(); ++k) {
      cumulative += p.levels[k].bytes;
      std::printf("%6zu %10u %10u %10.2f %12.6g\n", k, p.levels[k].vertices, p.levels[k].triangles, double(cumulative) / 1024,
                  p.levels[k].error);
    }
    if (draco[i] > 0)
      std::printf("pwmesh %llu bytes, Draco %lld bytes (%.2fx)\n", static_cast<unsigned long long>(p.bytes), draco[i],
                  double(p.bytes) / double(draco[i]));
  }
}

}  // namespace

void addConvertCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<ConvertArgs>();
  ConvertOptions& o = args->options;
  auto* cmd = app.add_subcommand("convert", "Convert a glTF/GLB/OBJ/PLY/OFF into a GLB with EXT_mesh_progressive_wavelet");
  cmd->add_option("input", args->input, "input scene or mesh")->required();
  cmd->add_option("output", args->output, "output .glb")->required();
  cmd->add_option("--quant,--quant-position", o.encode.quantBits, "position quantization bits (4-20)")->check(CLI::Range(4, 20));
  cmd->add_option("--quant-normal", o.quantNormal, "NORMAL octahedral bits (default 10)")->check(CLI::Range(2, 16));
  cmd->add_option("--quant-tangent", o.quantTangent, "TANGENT octahedral bits (default 10)")->check(CLI::Range(2, 16));
  cmd->add_option("--quant-texcoord", o.quantTexcoord, "TEXCOORD_n bits (default 12)")->check(CLI::Range(1, 24));
  cmd->add_option("--quant-color", o.quantColor, "COLOR_n bits (default 10)")->check(CLI::Range(1, 24));
  cmd->add_option("--quant-weights", o.quantWeights, "WEIGHTS_n bits (default 8)")->check(CLI::Range(1, 24));
  cmd->add_option("--quant-generic", o.quantGeneric, "non-integer custom attribute bits (default 12)")->check(CLI::Range(1, 24));
  cmd->add_option("--fallback", args->fallback, "what plain accessors hold: base (level 0, default), full or none");
  cmd->add_flag("--split-levels", o.splitLevels,
                "write each level to its own .bin next to the output (OUT_m<mesh>_p<primitive>_level<k>.bin)");
  cmd->add_flag("--wgc", o.encode.wgc, "Wavelet Geometric Criterion: keep sharp features in coarse levels");
  cmd->add_option("--base-vertices", o.encode.baseVertices, "stop simplifying at this many vertices");
  cmd->add_flag("--adaptive", o.encode.adaptive, "per-vertex adaptive precision; --quant is then the maximum precision");
  cmd->add_option("--threshold", o.encode.threshold, "adaptive: squared quantized nearest-neighbour distance to keep")
      ->check(CLI::Range(1, 1 << 30));
  addNeighboursOption(*cmd, o.encode.neighbours);
  addSubdivisionOption(*cmd, o.encode.subdivisionAware);
  addLiftingOption(*cmd, o.encode.lifting);
  cmd->add_option("--threads", o.threads, "threads for the primitives and their levels (default 0: one per core); the output is the same");
  cmd->add_flag("--json", args->json, "print a JSON report");
  cmd->add_flag("--quiet", args->quiet, "print only warnings and errors (and no progress bar)");
  // For tests: the progress bar's delay (it is drawn only on a terminal).
  cmd->add_option("--progress-delay", args->progressDelay, "")->group("");
  cmd->footer(kExitCodesHelp);
  cmd->callback([args, &ctx]() { runConvert(*args, ctx); });
}

}  // namespace pwmesh::cli
