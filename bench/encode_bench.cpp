// Encode time of pwmesh against libdraco cl10 on the same mesh at the same
// quantization, in the same run: the codec issue asks for at most 10 x.
//   encode_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   encode_bench --table [--runs=N]
// --table times each model N times (default 5) alternating pwmesh and Draco,
// and prints a Markdown table of the medians and their ratio: alternating keeps
// a noisy machine's drift out of the ratio. Models that are absent are skipped.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pwmesh/draco_baseline.h"
#include "pwmesh/encoder.h"
#include "bench_models.h"

namespace {

struct BenchMesh {
  std::string name;
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  uint32_t vertexCount() const { return static_cast<uint32_t>(positions.size() / 3); }
  uint32_t triangleCount() const { return static_cast<uint32_t>(indices.size() / 3); }
};

// The models with a row in baselines.md, at Q = 12.
struct ModelFile {
  const char* file;
  int quant;
};
constexpr ModelFile kModels[] = {{"fandisk.obj", 12},   {"cow.obj", 12},       {"venus_body.off", 12}, {"nefertiti.off", 12},
                                 {"mannequin.off", 12}, {"horse.off", 12},     {"feline.off", 12},     {"rocker-arm.obj", 12},
                                 {"armadillo.obj", 12}, {"bunny.off", 12},     {"spot.obj", 12},       {"venus_body_closed.off", 12}};

using pwmesh_bench::modelsDir;

// One encode; the stream's size, or 0 on failure.
size_t encodeOurs(const BenchMesh& m, int quant) {
  pwmesh::EncodeOptions options;
  options.quantBits = quant;
  auto stream = pwmesh::encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  return stream ? stream->bytes.size() : 0;
}
size_t encodeDraco(const BenchMesh& m, int quant) {
  pwmesh::draco_baseline::DracoOptions options;
  options.quantPosition = quant;
  options.compressionLevel = 10;
  auto encoded = pwmesh::draco_baseline::encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  return encoded ? encoded->size() : 0;
}

void encodeBench(benchmark::State& state, const BenchMesh* mesh, int quant, bool draco) {
  size_t bytes = 0;
  for (auto _ : state) {
    bytes = draco ? encodeDraco(*mesh, quant) : encodeOurs(*mesh, quant);
    if (bytes == 0) {
      state.SkipWithError("encoding failed");
      break;
    }
  }
  state.counters["triangles/s"] =
      benchmark::Counter(static_cast<double>(mesh->triangleCount()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bpv"] = 8.0 * static_cast<double>(bytes) / mesh->vertexCount();
}

double msOf(size_t (*encode)(const BenchMesh&, int), const BenchMesh& m, int quant) {
  const auto t0 = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(encode(m, quant));
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void printTable(const std::vector<std::pair<BenchMesh, int>>& models, int runs) {
  std::printf("| model | Q | triangles | pwmesh ms | Draco cl10 ms | pwmesh / Draco cl10 |\n|---|--:|--:|--:|--:|--:|\n");
  for (const auto& [mesh, quant] : models) {
    std::vector<double> ours, draco;
    encodeOurs(mesh, quant);  // warm the heap and the caches for both
    encodeDraco(mesh, quant);
    for (int r = 0; r < runs; ++r) {
      ours.push_back(msOf(encodeOurs, mesh, quant));
      draco.push_back(msOf(encodeDraco, mesh, quant));
    }
    const double o = median(ours), d = median(draco);
    std::printf("| %s | %d | %u | %.1f | %.1f | %.1f x |\n", mesh.name.c_str(), quant, mesh.triangleCount(), o, d, o / d);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool table = false;
  int runs = 5;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--table") == 0) table = true;
    else if (std::strncmp(argv[i], "--runs=", 7) == 0) runs = std::max(1, std::atoi(argv[i] + 7));
    else rest.push_back(argv[i]);
  }
  int restCount = static_cast<int>(rest.size());
  benchmark::Initialize(&restCount, rest.data());
  if (benchmark::ReportUnrecognizedArguments(restCount, rest.data())) return 1;
  // Freed blocks stay in the heap, as in draco_bench (keepHeapWarm there).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);

  std::vector<std::pair<BenchMesh, int>> models;
  for (const ModelFile& f : kModels) {
    const std::string path = modelsDir() + "/" + f.file;
    BenchMesh mesh;
    mesh.name = std::filesystem::path(f.file).stem().string();
    if (!std::filesystem::exists(path) || !pwmesh_bench::readSingleMesh(path, mesh.positions, mesh.indices)) {
      std::fprintf(stderr, "encode_bench: %s is absent or unreadable, skipped\n", path.c_str());
      continue;
    }
    models.emplace_back(std::move(mesh), f.quant);
  }
  if (table) {
    printTable(models, runs);
    return 0;
  }
  // models no longer grows, so pointers into it stay valid while benchmarks run.
  for (const auto& [mesh, quant] : models) {
    const std::string suffix = mesh.name + "/q" + std::to_string(quant);
    benchmark::RegisterBenchmark(("PwmeshEncode/" + suffix).c_str(), encodeBench, &mesh, quant, false)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("DracoEncode/" + suffix + "/cl10").c_str(), encodeBench, &mesh, quant, true)->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
