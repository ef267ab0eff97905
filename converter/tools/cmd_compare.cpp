// pwmesh compare IN | --all DIR: rate-distortion and speed against Draco, in one run.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "command.h"
#include "pwmesh/bare_mesh.h"
#include "pwmesh/rate_distortion.h"
#include "pwmesh/referenced_vertices.h"
#include "pwmesh/scene_reader.h"

namespace pwmesh::cli {
namespace {

namespace fs = std::filesystem;

struct CompareArgs {
  std::string input, all, out = "compare-report.md", plot;
  int quant = 12, threshold = 200;
  EncodeOptions::Neighbours neighbours = EncodeOptions::Neighbours::FinalMesh;
  bool adaptive = true, lifting = true, json = false;
  uint64_t samples = 50000;
  int runs = 7;
};

// The mesh both codecs get: without the vertices no triangle uses, which
// Draco leaves out of its stream (and the LOD chain out of its meshes), so
// that pwmesh is not charged for them alone. *unreferenced: how many.
Result<BareMesh> loadMesh(const std::string& path, uint32_t* unreferenced) {
  Result<Scene> scene = readScene(path);
  if (!scene) return scene.status();
  if (scene->primitives.size() != 1) return Status(StatusCode::Unsupported, path + ": compare takes a file with one mesh");
  Primitive storage;
  return bareMeshOf(referencedVerticesOf(scene->primitives[0], storage, unreferenced));
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A "below LOD chain" cell of the --all table: "b of c", and for the uniform
// curve how many of those levels are beyond reach (CurveBelow::referenceBelowLast).
std::string belowCell(const CurveBelow& c, bool beyondReach) {
  std::string cell = std::to_string(c.below) + " of " + std::to_string(c.compared);
  if (beyondReach && c.referenceBelowLast > 0) cell += ", " + std::to_string(c.referenceBelowLast) + " beyond reach";
  return cell;
}

void printHuman(const CompareReport& r, const std::string& input) {
  std::printf("%s: %u vertices, %u triangles, Q=%d\n", input.c_str(), r.vertices, r.triangles, r.quant);
  std::printf("pwmesh levels (cumulative):\n%8s %10s %8s %12s %12s\n", "level", "vertices", "bpv", "rms/diag", "hausdorff/diag");
  for (size_t i = 0; i < r.ours.size(); ++i)
    std::printf("%8zu %10u %8.2f %12.3e %12.3e\n", i, r.ours[i].vertices, r.ours[i].bpv, r.ours[i].rmsDiag, r.ours[i].hausdorffDiag);
  std::printf("  final: %.2f bpv (connectivity %.2f, geometry %.2f)\n", r.ours.back().bpv, r.oursConnectivityBpv, r.oursGeometryBpv);
  if (!r.oursLifted.empty()) {
    std::printf("pwmesh lifted (cumulative):\n%8s %10s %8s %12s %12s\n", "level", "vertices", "bpv", "rms/diag", "hausdorff/diag");
    for (size_t i = 0; i < r.oursLifted.size(); ++i)
      std::printf("%8zu %10u %8.2f %12.3e %12.3e\n", i, r.oursLifted[i].vertices, r.oursLifted[i].bpv, r.oursLifted[i].rmsDiag,
                  r.oursLifted[i].hausdorffDiag);
    std::printf("  final: %.2f bpv (%+.1f%% against the unlifted stream)\n", r.oursLifted.back().bpv, 100 * r.liftedBpvIncrease);
  }
  if (!r.oursAdaptive.empty())
    std::printf("pwmesh adaptive: %.2f bpv, rms/diag %.3e, error bound %.3g per axis\n", r.oursAdaptive.back().bpv,
                r.oursAdaptive.back().rmsDiag, r.adaptiveErrorBound);
  std::printf("Draco (single rate):\n%6s %10s %12s %10s %12s\n", "qp", "cl10 bpv", "cl10 rms", "cl7 bpv", "cl7 rms");
  for (size_t i = 0; i < r.dracoCl10.size(); ++i)
    std::printf("%6d %10.2f %12.3e %10.2f %12.3e\n", r.dracoCl10[i].qp, r.dracoCl10[i].bpv, r.dracoCl10[i].rmsDiag, r.dracoCl7[i].bpv,
                r.dracoCl7[i].rmsDiag);
  if (!r.lodChain.empty()) {
    std::printf("LOD chain (meshoptimizer + Draco cl10, cumulative):\n");
    for (const RdPoint& p : r.lodChain) std::printf("  %8u triangles %8.2f bpv %12.3e\n", p.triangles, p.bpv, p.rmsDiag);
  }
  std::printf("levels below the LOD chain at equal cumulative bytes: %d of the %d in its range\n", r.levelsBelowLodChain.below,
              r.levelsBelowLodChain.compared);
  if (r.levelsBelowLodChain.referenceBelowLast > 0)
    std::printf("  at %d of them the chain is already closer to the original than pwmesh's final level\n",
                r.levelsBelowLodChain.referenceBelowLast);
  if (!r.oursLifted.empty())
    std::printf("lifted levels below the LOD chain: %d of the %d in its range; BD-rate vs Draco cl10 %s\n",
                r.liftedLevelsBelowLodChain.below, r.liftedLevelsBelowLodChain.compared,
                r.bdRateLiftedVsDraco ? fmt("%+.1f%%", *r.bdRateLiftedVsDraco).c_str() : "n/a");
  if (!r.oursAdaptive.empty())
    std::printf("adaptive levels below the LOD chain: %d of the %d in its range\n", r.adaptiveLevelsBelowLodChain.below,
                r.adaptiveLevelsBelowLodChain.compared);
  std::printf("BD-rate vs Draco cl10: %s (adaptive: %s)\n", r.bdRateVsDraco ? fmt("%+.1f%%", *r.bdRateVsDraco).c_str() : "n/a",
              r.bdRateAdaptiveVsDraco ? fmt("%+.1f%%", *r.bdRateAdaptiveVsDraco).c_str() : "n/a");
  const SpeedReport& s = r.speed;
  std::printf("decode (median of runs): pwmesh %.2f ms (%.2f M triangles/s), Draco cl7 %.2f ms, cl10 %.2f ms; pwmesh/cl7 speed %.2fx\n",
              s.oursDecodeMs, s.triangles / (s.oursDecodeMs * 1e3), s.dracoCl7DecodeMs, s.dracoCl10DecodeMs,
              s.dracoCl7DecodeMs / s.oursDecodeMs);
  std::printf("encode: pwmesh %.1f ms, Draco cl10 %.1f ms (%.1fx)\n", s.oursEncodeMs, s.dracoCl10EncodeMs, s.oursEncodeMs / s.dracoCl10EncodeMs);
}

CompareOptions optionsOf(const CompareArgs& a) {
  CompareOptions o;
  o.quant = a.quant;
  o.adaptive = a.adaptive;
  o.lifting = a.lifting;
  o.threshold = a.threshold;
  o.neighbours = a.neighbours;
  o.distanceSamples = a.samples;
  o.speedRuns = a.runs;
  return o;
}

void runOne(const CompareArgs& args, Context& ctx) {
  uint32_t unreferenced = 0;
  Result<BareMesh> mesh = loadMesh(args.input, &unreferenced);
  if (!mesh) return fail(ctx, mesh.status().message());
  if (unreferenced)
    std::fprintf(stderr, "pwmesh: %s: %u vertices that no triangle uses are left out, as Draco leaves them out\n",
                 args.input.c_str(), unreferenced);
  Result<CompareReport> r = compareMesh(*mesh, optionsOf(args));
  if (!r) return fail(ctx, args.input + ": " + r.status().message());
  if (!args.plot.empty()) {
    std::ofstream f(args.plot);
    f << compareReportSvg(*r, fs::path(args.input).filename().string() + ", Q=" + std::to_string(args.quant));
    if (!f) return fail(ctx, args.plot + ": cannot write");
  }
  if (args.json) std::cout << compareReportJson(*r, args.input) << "\n";
  else printHuman(*r, args.input);
}

void runAll(const CompareArgs& args, Context& ctx) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(args.all, ec)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".obj" || ext == ".ply" || ext == ".off") files.push_back(e.path());
  }
  if (ec) return fail(ctx, args.all + ": " + ec.message());
  std::sort(files.begin(), files.end());
  const fs::path outDir = fs::path(args.out).parent_path();
  // The command that reproduces the report: the adaptive curve's options when they are not the defaults.
  std::string command = "pwmesh compare --all " + args.all + " --quant " + std::to_string(args.quant);
  if (args.threshold != CompareArgs{}.threshold) command += " --threshold " + std::to_string(args.threshold);
  if (args.neighbours != CompareArgs{}.neighbours) command += " --adaptive-neighbours " + neighboursName(args.neighbours);
  std::string md = "# pwmesh against Draco, Q=" + std::to_string(args.quant) + "\n\nProduced by `" + command +
                   "`. bpv = bytes x 8 / vertices. RMS is the symmetric RMS surface distance to the original over the "
                   "bounding-box diagonal. BD-rate: average rate difference against Draco cl10's qp sweep at equal RMS "
                   "(negative: pwmesh needs fewer bits). Below LOD chain: of pwmesh's levels within the cumulative rates of the discrete "
                   "LOD chain (meshoptimizer simplification at 1/16, 1/8, ..., 1, each LOD Draco cl10 at Q), those with less error "
                   "than the chain at the same cumulative rate (\"k beyond reach\": at k of them the chain is already closer to the original "
                   "than pwmesh's final level, the mesh quantized at Q, so that no level short of the final can be expected below it); "
                   "adaptive: the same count for the adaptive stream. Lifted: the same stream with the lifting update step (`--lifting`), "
                   "its size against the unlifted one, its BD-rate and its levels below the LOD chain. Speeds are medians of this "
                   "run, single thread.\n\n"
                   "| model | V | pwmesh bpv | conn / geom | adaptive bpv | Draco cl7 | Draco cl10 | pwmesh / cl10 | BD-rate | BD-rate adaptive | below LOD chain | adaptive: below LOD chain | lifted: size | lifted: BD-rate | lifted: below LOD chain | decode Mtri/s | vs cl7 |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string leftOut;  // "model (count)" for each model with vertices no triangle uses
  for (const fs::path& file : files) {
    uint32_t unreferenced = 0;
    Result<BareMesh> mesh = loadMesh(file.string(), &unreferenced);
    if (!mesh) {
      std::cerr << "pwmesh: " << mesh.status().message() << " (skipped)\n";
      continue;
    }
    Result<CompareReport> r = compareMesh(*mesh, optionsOf(args));
    if (!r) {
      std::cerr << "pwmesh: " << file.string() << ": " << r.status().message() << " (skipped)\n";
      continue;
    }
    const std::string stem = file.stem().string();
    if (unreferenced) leftOut += (leftOut.empty() ? "" : ", ") + stem + " " + std::to_string(unreferenced);
    std::ofstream(outDir / (stem + "-q" + std::to_string(args.quant) + ".svg"))
        << compareReportSvg(*r, stem + ", Q=" + std::to_string(args.quant));
    const RdPoint* d7 = nullptr;
    const RdPoint* d10 = nullptr;
    for (size_t i = 0; i < r->dracoCl10.size(); ++i)
      if (r->dracoCl10[i].qp == args.quant) {
        d10 = &r->dracoCl10[i];
        d7 = &r->dracoCl7[i];
      }
    const double ours = r->ours.back().bpv;
    const SpeedReport& s = r->speed;
    md += "| " + stem + " | " + std::to_string(r->vertices) + " | " + fmt("%.2f", ours) + " | " + fmt("%.2f", r->oursConnectivityBpv) +
          " / " + fmt("%.2f", r->oursGeometryBpv) + " | " + (r->oursAdaptive.empty() ? "-" : fmt("%.2f", r->oursAdaptive.back().bpv)) +
          " | " + (d7 ? fmt("%.2f", d7->bpv) : "-") + " | " + (d10 ? fmt("%.2f", d10->bpv) : "-") + " | " +
          (d10 ? fmt("%.2f", ours / d10->bpv) : "-") + " | " + (r->bdRateVsDraco ? fmt("%+.1f%%", *r->bdRateVsDraco) : "n/a") + " | " +
          (r->bdRateAdaptiveVsDraco ? fmt("%+.1f%%", *r->bdRateAdaptiveVsDraco) : "n/a") + " | " +
          belowCell(r->levelsBelowLodChain, true) + " | " +
          (r->oursAdaptive.empty() ? std::string("-") : belowCell(r->adaptiveLevelsBelowLodChain, false)) + " | " +
          (r->oursLifted.empty() ? std::string("- | - | -")
                                 : fmt("%+.1f%%", 100 * r->liftedBpvIncrease) + " | " +
                                       (r->bdRateLiftedVsDraco ? fmt("%+.1f%%", *r->bdRateLiftedVsDraco) : "n/a") + " | " +
                                       belowCell(r->liftedLevelsBelowLodChain, false)) +
          " | " + fmt("%.2f", s.triangles / (s.oursDecodeMs * 1e3)) + " | " + fmt("%.2fx", s.dracoCl7DecodeMs / s.oursDecodeMs) + " |\n";
    std::fprintf(stderr, "compare: %s done\n", stem.c_str());
  }
  if (!leftOut.empty())
    md += "\nV counts the vertices that triangles use. Those that none uses were left out of every codec's input, since "
          "Draco leaves them out of its stream and no client draws them: " + leftOut + ".\n";
  md += "\nPlots: one `<model>-q" + std::to_string(args.quant) + ".svg` per model next to this report.\n";
  std::ofstream f(args.out);
  f << md;
  if (!f) return fail(ctx, args.out + ": cannot write");
  std::printf("%s: %zu models\n", args.out.c_str(), files.size());
}

}  // namespace

void addCompareCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand("compare", "Rate-distortion and speed of pwmesh against Draco and a discrete LOD chain");
  cmd->add_option("input", args->input, "input mesh (OBJ, PLY, OFF)");
  cmd->add_option("--all", args->all, "compare every OBJ/PLY/OFF in this folder and write a Markdown report");
  cmd->add_option("--out", args->out, "--all: the report's path (plots go next to it)");
  cmd->add_option("--quant", args->quant, "quantization bits (4-20)")->check(CLI::Range(4, 20));
  cmd->add_option("--plot", args->plot, "write an SVG plot of RMS/diag against bpv");
  cmd->add_option("--samples", args->samples, "area samples per direction for each distance");
  cmd->add_option("--runs", args->runs, "decode timing runs (the median is reported)");
  cmd->add_flag("!--no-adaptive", args->adaptive, "skip the adaptive-precision curve");
  cmd->add_flag("!--no-lifting", args->lifting, "skip the lifted curve");
  cmd->add_option("--threshold", args->threshold, "adaptive curve: squared quantized nearest-neighbour distance to keep (default 200)")
      ->check(CLI::Range(1, 1 << 30));
  addNeighboursOption(*cmd, args->neighbours);
  cmd->add_flag("--json", args->json, "print a JSON report");
  cmd->callback([args, &ctx]() {
    if (args->all.empty() == args->input.empty()) return fail(ctx, "compare: give an input mesh or --all DIR", kExitUsage);
    if (!args->all.empty()) return runAll(*args, ctx);
    runOne(*args, ctx);
  });
}

}  // namespace pwmesh::cli
