// The loader on the shared models: feline, armadillo, horse, fandisk (read with
// pwmesh::readScene) and SheenCloth (glTF, with NORMAL, TANGENT, TEXCOORD_0),
// each converted by pwmesh::convertScene exactly as `pwmesh convert` does (12-bit
// positions, the converter's attribute bits), decoded from the in-memory .glb:
//   * BM_DecodeAll: createMesh + decodeTo(last), every level (triangles/s of the
//     final mesh);
//   * BM_CodecOnly: codec::StreamDecoder::decodeStream on the same bytes, the
//     codec without the loader's output buffers (the loader's own cost is the
//     difference);
//   * BM_DecodeLastLevel: decodeNext of the last level alone, the levels before
//     it decoded outside the timing;
//   * BM_DracoDecode_cl7 / _cl10: Draco 1.5.5 decoding the same primitive at the
//     same quantization (positions 12 bits, and the converter's bits for each
//     attribute), all at once;
//   * BM_TimeToFirstPixel: the .glb prefix up to its JSON parsed, then level 0
//     decoded: what a streaming viewer waits for before drawing;
//   * BM_IndexPatch / BM_IndexDirtySpan / BM_IndexRebuild: bringing an index
//     buffer (a memcpy stand-in for a GPU buffer) through every level by patching
//     the rewritten and appended triangles, by re-uploading from the lowest
//     rewritten slot, or by re-uploading it whole.
// After the benchmarks, untimed passes measure peak memory (see measureMemory)
// and the bytes each level's delta uploads against re-uploading everything.
//
//   loader_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true [--markdown=FILE]
// --markdown writes the tables of scripts/loader_report.sh (medians, Draco ratios).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/draco_baseline.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/loader.h"
#include "pwmesh/scene_reader.h"

// Heap accounting: every operator new in this process is counted (counting_heap.h).
#include "counting_heap.h"

namespace {

std::string sharedModel(const std::string& name) {
  const char* env = std::getenv("PWMESH_SHARED_MODELS");
  const std::filesystem::path dir = env ? std::filesystem::path(env) : std::filesystem::path(PWMESH_SOURCE_DIR).parent_path() / "shared" / "models";
  const std::filesystem::path p = dir / name;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

using pwmesh::test::CountingAllocator;

// ---- Per model: the converted .glb, its Draco twins, and each level's index buffer and delta.
struct LevelRecord {
  std::vector<uint32_t> indices;    // the whole index buffer after the level
  std::vector<uint32_t> rewritten;  // the level's rewritten triangle slots
  uint32_t appendedFirst = 0, vertexCount = 0, appendedVertices = 0;
  uint32_t changedVertices = 0;  // old vertices whose positions a lifted level moved (MeshDelta::changedVertexList)
  uint64_t bytes = 0;  // the level's compressed bytes
};

struct Model {
  std::string file, name, error;  // error: why the model is skipped
  std::vector<uint8_t> glb;
  std::vector<uint8_t> stream;  // the levels' bytes back to back
  uint64_t streamBytes = 0;
  uint32_t vertices = 0, triangles = 0;  // the last level (glTF vertices)
  size_t vertexStride = 12;              // output bytes per vertex: positions and every attribute as floats
  std::string attributes;                // the attribute names, for the table
  std::vector<LevelRecord> levels;
  std::vector<uint8_t> draco[2];  // the same primitive through Draco, cl 7 and cl 10
  uint32_t dracoTriangles = 0;
  bool ok() const { return error.empty(); }
  size_t finalBytes() const { return size_t(vertices) * vertexStride + size_t(triangles) * 12; }
  // What level r uploads under the delta API: its new vertices, the positions
  // it moved (12 bytes each), and its rewritten and new triangles.
  size_t deltaBytes(const LevelRecord& r) const {
    return size_t(r.appendedVertices) * vertexStride + size_t(r.changedVertices) * 12 +
           (r.rewritten.size() + r.indices.size() / 3 - r.appendedFirst) * 12;
  }
  // What re-uploading every buffer after level r costs.
  size_t fullBytes(const LevelRecord& r) const { return size_t(r.vertexCount) * vertexStride + r.indices.size() / 3 * 12; }
};

const char* const kModels[] = {"feline.off", "armadillo.obj", "horse.off", "fandisk.obj", "SheenCloth.glb"};
// The same converted with the lifting update step (`pwmesh convert --lifting`).
constexpr const char* kLiftedSuffix = "+lifting";
const char* const kLiftedModels[] = {"feline.off+lifting", "horse.off+lifting", "fandisk.obj+lifting", "SheenCloth.glb+lifting"};

void buildModel(Model& m) {
  const bool lifted = m.file.size() > std::strlen(kLiftedSuffix) && m.file.compare(m.file.size() - std::strlen(kLiftedSuffix), std::string::npos, kLiftedSuffix) == 0;
  const std::string path = sharedModel(lifted ? m.file.substr(0, m.file.size() - std::strlen(kLiftedSuffix)) : m.file);
  if (path.empty()) return void(m.error = "not in the shared models");
  pwmesh::Result<pwmesh::Scene> scene = pwmesh::readScene(path);
  if (!scene) return void(m.error = scene.status().message());
  if (scene->primitives.size() != 1) return void(m.error = "not a single primitive");
  pwmesh::ConvertOptions convert;  // what `pwmesh convert` uses
  convert.encode.lifting = lifted;
  pwmesh::Result<pwmesh::ConvertResult> converted = pwmesh::convertScene(*scene, convert);
  if (!converted) return void(m.error = converted.status().message());
  m.glb = std::move(converted->glb);

  pwmesh::draco_baseline::DracoOptions draco;
  draco.quantPosition = convert.encode.quantBits;
  draco.quantNormal = convert.quantNormal;
  draco.quantTexcoord = convert.quantTexcoord;
  draco.quantColor = convert.quantColor;
  draco.quantGeneric = convert.quantTangent;  // TANGENT is SheenCloth's only generic attribute
  draco.positionsOnly = false;
  for (int i = 0; i < 2; ++i) {
    draco.compressionLevel = i == 0 ? 7 : 10;
    pwmesh::Result<std::vector<uint8_t>> d = pwmesh::draco_baseline::encodePrimitive(scene->primitives[0], draco);
    if (!d) return void(m.error = "Draco: " + d.status().message());
    m.draco[i] = std::move(*d);
  }
  pwmesh::Result<pwmesh::draco_baseline::DracoDecoded> decoded = pwmesh::draco_baseline::decodeMesh(m.draco[0].data(), m.draco[0].size());
  if (!decoded) return void(m.error = "Draco: " + decoded.status().message());
  m.dracoTriangles = uint32_t(decoded->indices.size() / 3);

  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::fromBytes(m.glb.data(), m.glb.size());
  if (!asset) return void(m.error = asset.status().message());
  if (asset->primitives().size() != 1) return void(m.error = "the converted file has no progressive primitive");
  pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(0);
  if (!mesh) return void(m.error = mesh.status().message());
  for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
    const pwmesh::ByteSpan bytes = asset->levelBytes(0, k);
    pwmesh::Status st = mesh->decodeNext(bytes);
    if (!st) return void(m.error = st.message());
    const pwmesh::MeshView v = mesh->view();
    const pwmesh::MeshDelta d = mesh->delta();
    LevelRecord r;
    r.indices.assign(v.indices, v.indices + 3 * size_t(v.triangleCount));
    r.rewritten.assign(d.rewrittenTriangles, d.rewrittenTriangles + d.rewrittenTriangleCount);
    r.appendedFirst = d.appendedTriangles.first;
    r.vertexCount = v.vertexCount;
    r.appendedVertices = d.appendedVertices.count;
    r.changedVertices = d.changedVertexCount;
    r.bytes = bytes.size;
    m.streamBytes += bytes.size;
    m.stream.insert(m.stream.end(), bytes.data, bytes.data + bytes.size);
    m.levels.push_back(std::move(r));
  }
  const pwmesh::MeshView v = mesh->view();
  m.vertices = v.vertexCount;
  m.triangles = v.triangleCount;
  for (size_t a = 0; a < v.attributeCount; ++a) {
    m.vertexStride += 4 * size_t(v.attributes[a].components);
    m.attributes += (m.attributes.empty() ? "" : " ") + std::string(v.attributes[a].name);
  }
}

Model& model(const std::string& file) {
  static std::map<std::string, Model> cache;
  auto it = cache.find(file);
  if (it != cache.end()) return it->second;
  Model& m = cache[file];
  m.file = file;
  m.name = file.substr(0, file.find('.')) + (file.find(kLiftedSuffix) != std::string::npos ? "_lifted" : "");
  buildModel(m);
  if (!m.ok()) std::fprintf(stderr, "loader_bench: %s: %s, skipped\n", file.c_str(), m.error.c_str());
  return m;
}

pwmesh::Result<pwmesh::ProgressiveAsset> assetOf(const Model& m, const pwmesh::LoaderOptions& options = {}) {
  return pwmesh::ProgressiveAsset::fromBytes(m.glb.data(), m.glb.size(), options);
}

void BM_DecodeAll(benchmark::State& state, const char* file) {
  const Model& m = model(file);
  if (!m.ok()) return state.SkipWithError(m.error.c_str());
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = assetOf(m);
  for (auto _ : state) {
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(0);
    if (!mesh || !mesh->decodeTo(mesh->levelCount() - 1)) return state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(mesh->view().indices);
  }
  state.counters["triangles/s"] = benchmark::Counter(double(m.triangles), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["levels"] = double(m.levels.size());
}

void BM_CodecOnly(benchmark::State& state, const char* file) {
  const Model& m = model(file);
  if (!m.ok()) return state.SkipWithError(m.error.c_str());
  for (auto _ : state) {
    pwmesh::codec::StreamDecoder decoder;
    if (!decoder.decodeStream(m.stream.data(), m.stream.size())) return state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(decoder.mesh().triangles.data());
  }
  state.counters["triangles/s"] = benchmark::Counter(double(m.triangles), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_DecodeLastLevel(benchmark::State& state, const char* file) {
  const Model& m = model(file);
  if (!m.ok()) return state.SkipWithError(m.error.c_str());
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = assetOf(m);
  const uint32_t last = uint32_t(m.levels.size() - 1);
  const pwmesh::ByteSpan lastBytes = asset->levelBytes(0, last);
  for (auto _ : state) {
    state.PauseTiming();
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(0);
    if (!mesh || (last > 0 && !mesh->decodeTo(last - 1))) return state.SkipWithError("decode failed");
    state.ResumeTiming();
    if (!mesh->decodeNext(lastBytes)) return state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(mesh->view().indices);
    state.PauseTiming();
    mesh = pwmesh::Status(pwmesh::StatusCode::Internal, "freed outside the timing");
    state.ResumeTiming();
  }
  state.counters["added_triangles/s"] = benchmark::Counter(double(m.triangles - m.levels[last].appendedFirst),
                                                           benchmark::Counter::kIsIterationInvariantRate);
}

void BM_TimeToFirstPixel(benchmark::State& state, const char* file) {
  const Model& m = model(file);
  if (!m.ok()) return state.SkipWithError(m.error.c_str());
  const size_t prefix = size_t(*pwmesh::glbPrefixSize(m.glb.data(), m.glb.size()));
  pwmesh::Result<pwmesh::ProgressiveAsset> whole = assetOf(m);
  const pwmesh::ByteSpan level0 = whole->levelBytes(0, 0);
  for (auto _ : state) {
    pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::fromBytes(m.glb.data(), prefix);
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(0);
    if (!mesh || !mesh->decodeNext(level0)) return state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(mesh->view().positions);
  }
  state.counters["base_bytes"] = double(level0.size);
  state.counters["base_triangles"] = double(m.levels[0].indices.size() / 3);
}

// Draco decoding the same primitive at the same quantization, for comparison
// with BM_DecodeAll (Draco has no levels: it is all or nothing). Draco decodes
// every attribute; the baseline then copies out positions and indices only.
void BM_DracoDecode(benchmark::State& state, const char* file, int which) {
  const Model& m = model(file);
  if (!m.ok()) return state.SkipWithError(m.error.c_str());
  for (auto _ : state) {
    pwmesh::Result<pwmesh::draco_baseline::DracoDecoded> d = pwmesh::draco_baseline::decodeMesh(m.draco[which].data(), m.draco[which].size());
    if (!d) return state.SkipWithError("draco decode failed");
    benchmark::DoNotOptimize(d->indices.data());
  }
  state.counters["triangles/s"] = benchmark::Counter(double(m.dracoTriangles), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["draco_bytes"] = double(m.draco[which].size());
}

// The three ways to bring an index buffer from level to level.
enum class Upload { Patch, DirtySpan, Rebuild };

struct UploadCost {
  size_t bytes = 0, calls = 0;
};

// Copies what `how` uploads after each level into `gpu` (skipped when null).
UploadCost uploadIndices(const Model& m, Upload how, uint32_t* gpu) {
  UploadCost c;
  auto write = [&](const uint32_t* src, size_t from, size_t count) {
    if (gpu) std::memcpy(gpu + from, src + from, count * 4);
    c.bytes += count * 4;
    ++c.calls;
  };
  for (const LevelRecord& r : m.levels) {
    const uint32_t* src = r.indices.data();
    const size_t end = r.indices.size();
    if (how == Upload::Rebuild) {
      write(src, 0, end);
    } else if (how == Upload::DirtySpan || r.rewritten.empty()) {
      const size_t from = 3 * size_t(r.rewritten.empty() ? r.appendedFirst : r.rewritten.front());
      write(src, from, end - from);
    } else {
      for (uint32_t t : r.rewritten) write(src, 3 * size_t(t), 3);
      const size_t from = 3 * size_t(r.appendedFirst);
      write(src, from, end - from);
    }
  }
  return c;
}

void BM_IndexUpload(benchmark::State& state, const char* file, Upload how) {
  const Model& m = model(file);
  if (!m.ok()) return state.SkipWithError(m.error.c_str());
  std::vector<uint32_t> gpu(m.levels.back().indices.size());
  for (auto _ : state) {
    uploadIndices(m, how, gpu.data());
    benchmark::DoNotOptimize(gpu.data());
    benchmark::ClobberMemory();
  }
  const UploadCost c = uploadIndices(m, how, nullptr);
  state.counters["upload_calls"] = double(c.calls);
  state.counters["upload_MB"] = double(c.bytes) / 1e6;
}

// ---- Peak memory, untimed. Counted from the moment the mesh is created (the
// asset, holding a copy of the compressed file, exists before and is not
// counted) to its last decode call: every operator new in the process
// (output buffers, through the allocation callback or not, the codec's
// working state, std containers, the delta's slot list) and, separately, the
// bytes asked of the allocation callback. Both allocator modes are measured:
// without one, the index buffer is the decoder's own; with one, a copy.
struct MemoryRecord {
  size_t heapPeak = 0, held = 0;  // decodeTo(last), no allocator
  size_t memoryBytes = 0;         // what ProgressiveMesh::memoryBytes() says it holds then
  size_t streamHeapPeak = 0;      // decodeNext level by level, no allocator
  size_t allocatorHeapPeak = 0, allocatorOutputPeak = 0;  // decodeTo(last) with a counting allocator
  size_t allocatorStreamHeapPeak = 0;
};

MemoryRecord measureMemory(const Model& m) {
  MemoryRecord r;
  for (int withAllocator = 0; withAllocator < 2; ++withAllocator) {
    CountingAllocator counter;
    pwmesh::LoaderOptions options;
    if (withAllocator) options.allocator = counter.allocator();
    pwmesh::Result<pwmesh::ProgressiveAsset> asset = assetOf(m, options);
    if (!asset) return r;
    for (int streaming = 0; streaming < 2; ++streaming) {
      const pwmesh::test::HeapWindow window;
      counter.peak = counter.live;
      pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(0);
      if (!mesh) return r;
      if (streaming) {
        for (uint32_t k = 0; k < mesh->levelCount(); ++k)
          if (!mesh->decodeNext(asset->levelBytes(0, k))) return r;
        (withAllocator ? r.allocatorStreamHeapPeak : r.streamHeapPeak) = window.peak();
      } else {
        if (!mesh->decodeTo(mesh->levelCount() - 1)) return r;
        if (withAllocator) {
          r.allocatorHeapPeak = window.peak();
          r.allocatorOutputPeak = counter.peak;
        } else {
          r.heapPeak = window.peak();
          r.held = window.held();
          r.memoryBytes = mesh->memoryBytes();
        }
      }
    }
  }
  return r;
}

// ---- Reporting: the console output, plus the medians kept for the Markdown tables.
struct Sample {
  double cpuSeconds = 0;
  std::map<std::string, double> counters;
};

class KeepingReporter : public benchmark::ConsoleReporter {
 public:
  // Colours only on a terminal, as the default reporter does.
  KeepingReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_Defaults : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type == Run::RT_Aggregate && !median) continue;
      const std::string name = run.run_name.function_name;
      if (!median && medians_.count(name)) continue;  // without repetitions: the one run
      Sample s;
      s.cpuSeconds = run.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
      for (const auto& [key, counter] : run.counters) s.counters[key] = counter.value;
      medians_[name] = s;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const Sample* find(const std::string& name) const {
    auto it = medians_.find(name);
    return it == medians_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, Sample> medians_;
};

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string format(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// "12.3" from seconds in `scale` units, or "n/a" when the benchmark did not run.
std::string timeOf(const Sample* s, double scale, const char* f = "%.2f") { return s ? format(f, s->cpuSeconds * scale) : "n/a"; }
double counterOf(const Sample* s, const char* key) {
  if (!s) return 0;
  auto it = s->counters.find(key);
  return it == s->counters.end() ? 0 : it->second;
}
std::string mtps(const Sample* s, const char* key = "triangles/s") { return s ? format("%.2f", counterOf(s, key) / 1e6) : "n/a"; }
std::string ratio(double a, double b) { return a > 0 && b > 0 ? format("%.2f", a / b) : "n/a"; }
std::string mb(size_t bytes) { return format("%.2f", double(bytes) / 1e6); }

void writeMarkdown(std::FILE* out, const KeepingReporter& rep, const std::string& command, const std::string& loadBefore) {
  std::fprintf(out, "Command: `%s`. CPU-time medians of the repetitions; one thread; load average (1, 5, 15 min) %s before, %s after "
                    "the benchmarks, %u cores.\n\n",
               command.c_str(), loadBefore.c_str(), loadAverage().c_str(), std::max(1u, unsigned(sysconf(_SC_NPROCESSORS_ONLN))));
  std::fprintf(out, "### Decode throughput (M triangles/s of the final mesh) against libdraco %s, same run\n\n",
               pwmesh::draco_baseline::version().c_str());
  std::fprintf(out, "| model | attributes | triangles | levels | pwmesh kB | Draco cl7 / cl10 kB | pwmesh all levels ms | M tri/s | "
                    "codec alone ms | last level alone ms | Draco cl7 ms | M tri/s | Draco cl10 ms | M tri/s | pwmesh / cl7 | pwmesh / cl10 | first pixel µs |\n");
  std::fprintf(out, "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
  for (const char* file : kModels) {
    const Model& m = model(file);
    if (!m.ok()) {
      std::fprintf(out, "| %s | skipped: %s ||||||||||||||||\n", m.name.c_str(), m.error.c_str());
      continue;
    }
    const Sample* all = rep.find("BM_DecodeAll/" + m.name);
    const Sample* codec = rep.find("BM_CodecOnly/" + m.name);
    const Sample* last = rep.find("BM_DecodeLastLevel/" + m.name);
    const Sample* cl7 = rep.find("BM_DracoDecode_cl7/" + m.name);
    const Sample* cl10 = rep.find("BM_DracoDecode_cl10/" + m.name);
    const Sample* first = rep.find("BM_TimeToFirstPixel/" + m.name);
    const double ours = counterOf(all, "triangles/s");
    std::fprintf(out, "| %s | %s | %u | %zu | %.1f | %.1f / %.1f | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", m.name.c_str(),
                 m.attributes.empty() ? "—" : m.attributes.c_str(), m.triangles, m.levels.size(), double(m.streamBytes) / 1e3,
                 double(m.draco[0].size()) / 1e3, double(m.draco[1].size()) / 1e3, timeOf(all, 1e3).c_str(), mtps(all).c_str(),
                 timeOf(codec, 1e3).c_str(), timeOf(last, 1e3).c_str(), timeOf(cl7, 1e3).c_str(), mtps(cl7).c_str(), timeOf(cl10, 1e3).c_str(), mtps(cl10).c_str(),
                 ratio(ours, counterOf(cl7, "triangles/s")).c_str(), ratio(ours, counterOf(cl10, "triangles/s")).c_str(),
                 timeOf(first, 1e6, "%.0f").c_str());
  }

  std::fprintf(out, "\n### Lifted streams (`pwmesh convert --lifting`) against the same models without lifting, same run\n\n");
  std::fprintf(out, "| model | kB (lifted / plain) | all levels ms (lifted / plain) | time ratio | codec alone ms (lifted / plain) | "
                    "moved positions re-uploaded over all levels MB | delta MB (lifted / plain) |\n|---|--:|--:|--:|--:|--:|--:|\n");
  for (const char* file : kLiftedModels) {
    const Model& l = model(file);
    const Model& m = model(std::string(file).substr(0, std::string(file).size() - std::strlen(kLiftedSuffix)));
    if (!l.ok() || !m.ok()) continue;
    auto deltaBytes = [](const Model& x) {
      size_t d = 0;
      for (const LevelRecord& r : x.levels) d += x.deltaBytes(r);
      return d;
    };
    size_t moved = 0;
    for (const LevelRecord& r : l.levels) moved += size_t(r.changedVertices) * 12;
    const Sample* la = rep.find("BM_DecodeAll/" + l.name);
    const Sample* ma = rep.find("BM_DecodeAll/" + m.name);
    std::fprintf(out, "| %s | %.1f / %.1f | %s / %s | %s | %s / %s | %s | %s / %s |\n", m.name.c_str(), double(l.streamBytes) / 1e3,
                 double(m.streamBytes) / 1e3, timeOf(la, 1e3).c_str(), timeOf(ma, 1e3).c_str(),
                 ratio(counterOf(ma, "triangles/s"), counterOf(la, "triangles/s")).c_str(), timeOf(rep.find("BM_CodecOnly/" + l.name), 1e3).c_str(),
                 timeOf(rep.find("BM_CodecOnly/" + m.name), 1e3).c_str(), mb(moved).c_str(), mb(deltaBytes(l)).c_str(), mb(deltaBytes(m)).c_str());
  }

  std::fprintf(out, "\n### Peak memory while decoding, against the final mesh uncompressed\n\n");
  std::fprintf(out, "Without an allocator (the default: the index buffer is the decoder's own), and with a counting allocator (indices copied into its memory; its bytes are in the heap peak too).\n\n");
  std::fprintf(out, "| model | final mesh MB | decodeTo(last): heap peak MB | × final | held after MB | × final | memoryBytes() MB | "
                    "decodeNext per level: heap peak MB | × final | with an allocator: decodeTo peak MB | × final | of it, callback MB | decodeNext peak MB | × final |\n");
  std::fprintf(out, "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
  for (const char* file : kModels) {
    const Model& m = model(file);
    if (!m.ok()) continue;
    const MemoryRecord r = measureMemory(m);
    const double fin = double(m.finalBytes());
    std::fprintf(out, "| %s | %s | %s | %.2f | %s | %.2f | %s | %s | %.2f | %s | %.2f | %s | %s | %.2f |\n", m.name.c_str(), mb(m.finalBytes()).c_str(),
                 mb(r.heapPeak).c_str(), double(r.heapPeak) / fin, mb(r.held).c_str(), double(r.held) / fin, mb(r.memoryBytes).c_str(),
                 mb(r.streamHeapPeak).c_str(), double(r.streamHeapPeak) / fin, mb(r.allocatorHeapPeak).c_str(), double(r.allocatorHeapPeak) / fin,
                 mb(r.allocatorOutputPeak).c_str(), mb(r.allocatorStreamHeapPeak).c_str(), double(r.allocatorStreamHeapPeak) / fin);
  }

  std::fprintf(out, "\n### Upload bytes over all levels, and what the index buffer costs (memcpy into a CPU buffer)\n\n");
  std::fprintf(out, "| model | delta MB | new vertices + whole index MB | everything each level MB | everything / delta | "
                    "index patch: writes, MB, µs | index from lowest dirty slot: MB, µs | index rebuild: MB, µs |\n");
  std::fprintf(out, "|---|--:|--:|--:|--:|--:|--:|--:|\n");
  for (const char* file : kModels) {
    const Model& m = model(file);
    if (!m.ok()) continue;
    size_t delta = 0, appendRebuild = 0, full = 0;
    for (const LevelRecord& r : m.levels) {
      delta += m.deltaBytes(r);
      appendRebuild += size_t(r.appendedVertices) * m.vertexStride + r.indices.size() / 3 * 12;
      full += m.fullBytes(r);
    }
    const UploadCost patch = uploadIndices(m, Upload::Patch, nullptr), span = uploadIndices(m, Upload::DirtySpan, nullptr),
                     rebuild = uploadIndices(m, Upload::Rebuild, nullptr);
    std::fprintf(out, "| %s | %s | %s | %s | %.2f | %zu, %s, %s | %s, %s | %s, %s |\n", m.name.c_str(), mb(delta).c_str(),
                 mb(appendRebuild).c_str(), mb(full).c_str(), double(full) / double(delta), patch.calls, mb(patch.bytes).c_str(),
                 timeOf(rep.find("BM_IndexPatch/" + m.name), 1e6, "%.0f").c_str(), mb(span.bytes).c_str(),
                 timeOf(rep.find("BM_IndexDirtySpan/" + m.name), 1e6, "%.0f").c_str(), mb(rebuild.bytes).c_str(),
                 timeOf(rep.find("BM_IndexRebuild/" + m.name), 1e6, "%.0f").c_str());
  }

  std::fprintf(out, "\n### Upload bytes per level (delta: new vertices, rewritten and new triangles; full: every buffer again)\n");
  for (const char* file : kModels) {
    const Model& m = model(file);
    if (!m.ok()) continue;
    std::fprintf(out, "\n%s (%zu output bytes per vertex)\n\n| level | vertices | triangles | level bytes | rewritten triangles | delta bytes | full bytes |\n"
                      "|--:|--:|--:|--:|--:|--:|--:|\n",
                 m.name.c_str(), m.vertexStride);
    for (size_t k = 0; k < m.levels.size(); ++k) {
      const LevelRecord& r = m.levels[k];
      const size_t triangles = r.indices.size() / 3;
      std::fprintf(out, "| %zu | %u | %zu | %llu | %zu | %zu | %zu |\n", k, r.vertexCount, triangles, (unsigned long long)r.bytes,
                   r.rewritten.size(), m.deltaBytes(r), m.fullBytes(r));
    }
  }
}

// By default glibc gives large freed blocks back to the OS, so each decode
// page-faults its buffers in again, depending on what ran before (see
// draco_bench.cpp). Keeping freed memory in the heap measures the codecs.
void keepHeapWarm() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  keepHeapWarm();
  std::string command = "loader_bench", markdownPath;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--markdown=", 11) == 0) {
      markdownPath = argv[i] + 11;
      continue;
    }
    if (i > 0) command += std::string(" ") + argv[i];
    args.push_back(argv[i]);
  }
  int count = int(args.size());
  const std::string loadBefore = loadAverage();
  for (const char* file : kModels) {
    const std::string name = std::string(file).substr(0, std::string(file).find('.'));
    benchmark::RegisterBenchmark(("BM_DecodeAll/" + name).c_str(), BM_DecodeAll, file)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_CodecOnly/" + name).c_str(), BM_CodecOnly, file)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_DecodeLastLevel/" + name).c_str(), BM_DecodeLastLevel, file)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_DracoDecode_cl7/" + name).c_str(), BM_DracoDecode, file, 0)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_DracoDecode_cl10/" + name).c_str(), BM_DracoDecode, file, 1)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_TimeToFirstPixel/" + name).c_str(), BM_TimeToFirstPixel, file)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_IndexPatch/" + name).c_str(), BM_IndexUpload, file, Upload::Patch)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_IndexDirtySpan/" + name).c_str(), BM_IndexUpload, file, Upload::DirtySpan)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_IndexRebuild/" + name).c_str(), BM_IndexUpload, file, Upload::Rebuild)->Unit(benchmark::kMicrosecond);
  }
  for (const char* file : kLiftedModels) {
    const std::string base(file, std::strlen(file) - std::strlen(kLiftedSuffix));
    const std::string name = base.substr(0, base.find('.')) + "_lifted";
    benchmark::RegisterBenchmark(("BM_DecodeAll/" + name).c_str(), BM_DecodeAll, file)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_CodecOnly/" + name).c_str(), BM_CodecOnly, file)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  KeepingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (!markdownPath.empty()) {
    std::FILE* out = markdownPath == "-" ? stdout : std::fopen(markdownPath.c_str(), "w");
    if (!out) {
      std::fprintf(stderr, "loader_bench: cannot write %s\n", markdownPath.c_str());
      return 1;
    }
    writeMarkdown(out, reporter, command, loadBefore);
    if (out != stdout) std::fclose(out);
  }
  return 0;
}
