// Draco 1.5.5 decode and encode speed on the shared models at qp 12, cl 7 and
// cl 10, through pwmesh's Draco baseline. Models that are absent are skipped.
//   draco_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Times are for a warm heap: see keepHeapWarm().
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pwmesh/draco_baseline.h"
#include "bench_models.h"

namespace {

using pwmesh::draco_baseline::DracoOptions;

struct BenchMesh {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  size_t vertexCount() const { return positions.size() / 3; }
  size_t triangleCount() const { return indices.size() / 3; }
};

using pwmesh_bench::modelsDir;

DracoOptions options(int level) {
  DracoOptions o;
  o.quantPosition = 12;
  o.compressionLevel = level;
  return o;
}

void setCounters(benchmark::State& state, const BenchMesh& mesh, size_t bytes) {
  state.counters["triangles/s"] =
      benchmark::Counter(static_cast<double>(mesh.triangleCount()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["bpv"] = 8.0 * static_cast<double>(bytes) / static_cast<double>(mesh.vertexCount());
}

void decodeBench(benchmark::State& state, const BenchMesh* mesh, const std::vector<uint8_t>* encoded) {
  for (auto _ : state) {
    auto decoded = pwmesh::draco_baseline::decodeMesh(encoded->data(), encoded->size());
    if (!decoded) {
      state.SkipWithError(decoded.status().message().c_str());
      break;
    }
    benchmark::DoNotOptimize(decoded->positions.data());
  }
  setCounters(state, *mesh, encoded->size());
}

void encodeBench(benchmark::State& state, const BenchMesh* mesh, int level) {
  size_t bytes = 0;
  for (auto _ : state) {
    auto encoded = pwmesh::draco_baseline::encodeMesh(mesh->positions.data(), mesh->vertexCount(),
                                                      mesh->indices.data(), mesh->triangleCount(), options(level));
    if (!encoded) {
      state.SkipWithError(encoded.status().message().c_str());
      break;
    }
    bytes = encoded->size();
    benchmark::DoNotOptimize(encoded->data());
  }
  setCounters(state, *mesh, bytes);
}

// By default glibc gives large freed blocks back to the OS, so each decode
// page-faults its buffers in again, and how often depends on what ran before:
// the first benchmark of a run came out 2-3x slower than the same one
// run later. Keeping freed memory in the heap measures the codec, the same
// for every benchmark and in any order. Use it for pwmesh's benchmarks too.
void keepHeapWarm() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the largest value glibc accepts
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

struct Model {
  std::string name;
  BenchMesh mesh;
  std::vector<uint8_t> encoded[2];  // cl 7, cl 10
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  keepHeapWarm();

  const int levels[2] = {7, 10};
  std::vector<Model> models;
  models.reserve(4);
  for (const char* file : {"feline.off", "armadillo.obj", "horse.off", "fandisk.obj"}) {
    const std::string path = modelsDir() + "/" + file;
    Model model;
    model.name = std::filesystem::path(file).stem().string();
    if (!std::filesystem::exists(path)) {
      std::fprintf(stderr, "draco_bench: %s is absent, skipped\n", path.c_str());
      continue;
    }
    if (!pwmesh_bench::readSingleMesh(path, model.mesh.positions, model.mesh.indices)) {
      std::fprintf(stderr, "draco_bench: %s could not be read, skipped\n", path.c_str());
      continue;
    }
    bool ok = true;
    for (int i = 0; i < 2 && ok; ++i) {
      auto encoded = pwmesh::draco_baseline::encodeMesh(model.mesh.positions.data(), model.mesh.vertexCount(),
                                                        model.mesh.indices.data(), model.mesh.triangleCount(),
                                                        options(levels[i]));
      if (!encoded) {
        std::fprintf(stderr, "draco_bench: %s: %s, skipped\n", path.c_str(), encoded.status().message().c_str());
        ok = false;
      } else {
        model.encoded[i] = std::move(*encoded);
      }
    }
    if (ok) models.push_back(std::move(model));
  }

  // models no longer grows, so pointers into it stay valid while benchmarks run.
  for (const Model& model : models)
    for (int i = 0; i < 2; ++i) {
      const std::string suffix = model.name + "/qp12/cl" + std::to_string(levels[i]);
      benchmark::RegisterBenchmark(("DracoDecode/" + suffix).c_str(), decodeBench, &model.mesh, &model.encoded[i])
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("DracoEncode/" + suffix).c_str(), encodeBench, &model.mesh, levels[i])
          ->Unit(benchmark::kMillisecond);
    }

  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
