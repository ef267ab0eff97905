// The loader on the shared models (feline, armadillo, horse, fandisk, read with
// pwmesh::readScene), encoded at 12-bit positions and wrapped in an in-memory .glb:
//   * BM_DecodeAll: createMesh + decodeTo(last), the whole stream (MB/s of
//     compressed bytes), with the peak heap during it against the final
//     uncompressed output (positions + indices);
//   * BM_DracoDecode_cl7 / _cl10: Draco 1.5.5 decoding the same mesh at the
//     same quantization (12 bits), all at once;
//   * BM_TimeToFirstPixel: the .glb prefix up to its JSON parsed, then level 0
//     decoded: what a streaming viewer waits for before drawing;
//   * BM_IndexPatch / BM_IndexDirtySpan / BM_IndexRebuild: bringing an index
//     buffer (a stand-in for a GPU buffer) through every level by patching the
//     rewritten and appended triangles, by re-uploading from the lowest
//     rewritten slot, or by re-uploading it whole;
//   * after the benchmarks, a table per model: each level's decode time
//     (median of 7 runs) and the bytes a delta upload sends against a full one.
// A level cannot be decoded without the ones before it, so "the last level
// alone" is measured as that level's row of the table, not as a benchmark.
//   loader_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "pwmesh/draco_baseline.h"
#include "pwmesh/encoder.h"
#include "pwmesh/loader.h"
#include "pwmesh/scene_reader.h"

// ---- Heap accounting: every operator new in this process goes through here.
namespace {
std::atomic<size_t> gLiveBytes{0}, gPeakBytes{0};
void* track(void* p) {
  if (!p) return p;
  const size_t live = gLiveBytes += malloc_usable_size(p);
  size_t peak = gPeakBytes.load();
  while (live > peak && !gPeakBytes.compare_exchange_weak(peak, live)) {
  }
  return p;
}
void untrack(void* p) {
  if (p) gLiveBytes -= malloc_usable_size(p);
  std::free(p);
}
void* allocateOrThrow(size_t n, size_t alignment) {
  void* p = alignment <= alignof(std::max_align_t) ? std::malloc(n ? n : 1) : std::aligned_alloc(alignment, (n + alignment - 1) / alignment * alignment);
  if (!p) throw std::bad_alloc();
  return track(p);
}
}  // namespace

void* operator new(size_t n) { return allocateOrThrow(n, 0); }
void* operator new[](size_t n) { return allocateOrThrow(n, 0); }
void* operator new(size_t n, std::align_val_t a) { return allocateOrThrow(n, size_t(a)); }
void* operator new[](size_t n, std::align_val_t a) { return allocateOrThrow(n, size_t(a)); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return track(std::malloc(n ? n : 1)); }
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return track(std::aligned_alloc(size_t(a), (n + size_t(a) - 1) / size_t(a) * size_t(a)));
}
void operator delete(void* p) noexcept { untrack(p); }
void operator delete[](void* p) noexcept { untrack(p); }
void operator delete(void* p, size_t) noexcept { untrack(p); }
void operator delete[](void* p, size_t) noexcept { untrack(p); }
void operator delete(void* p, std::align_val_t) noexcept { untrack(p); }
void operator delete[](void* p, std::align_val_t) noexcept { untrack(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { untrack(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { untrack(p); }

namespace {

std::string sharedModel(const std::string& name) {
  const char* env = std::getenv("PWMESH_SHARED_MODELS");
  const std::filesystem::path dir = env ? std::filesystem::path(env) : std::filesystem::path(PWMESH_SOURCE_DIR).parent_path() / "shared" / "models";
  const std::filesystem::path p = dir / name;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

// ---- A .glb holding one progressive primitive, levels at the end of its BIN chunk.
std::vector<uint8_t> makeGlb(const pwmesh::EncodedStream& s, const pwmesh::codec::StreamHeader& header) {
  std::string levels, views;
  size_t offset = 0;
  for (size_t k = 0; k < s.levels.size(); ++k) {
    levels += std::string(k ? "," : "") + "{\"bufferView\":" + std::to_string(k) + ",\"vertexCount\":" + std::to_string(header.levels[k].wedgeCount) +
              ",\"triangleCount\":" + std::to_string(s.levels[k].triangles) + ",\"byteLength\":" + std::to_string(s.levels[k].bytes) +
              ",\"error\":" + std::to_string(double(s.levels.size() - 1 - k)) + "}";
    views += std::string(k ? "," : "") + "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) + ",\"byteLength\":" + std::to_string(s.levels[k].bytes) + "}";
    offset += s.levels[k].bytes;
  }
  std::string json = "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":" + std::to_string(s.bytes.size()) + "}],\"bufferViews\":[" + views +
                     "],\"accessors\":[{\"componentType\":5126,\"type\":\"VEC3\",\"count\":1}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},"
                     "\"extensions\":{\"EXT_mesh_progressive_wavelet\":{\"version\":1,\"levels\":[" +
                     levels + "],\"attributes\":{\"POSITION\":0}}}}]}]}";
  while (json.size() % 4) json.push_back(' ');
  std::vector<uint8_t> bin = s.bytes;
  while (bin.size() % 4) bin.push_back(0);
  std::vector<uint8_t> out;
  auto u32 = [&](size_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
  };
  u32(0x46546C67);
  u32(2);
  u32(12 + 8 + json.size() + 8 + bin.size());
  u32(json.size());
  u32(0x4E4F534A);
  out.insert(out.end(), json.begin(), json.end());
  u32(bin.size());
  u32(0x004E4942);
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

// ---- Per model: the .glb, and for each level the index buffer and delta.
struct LevelRecord {
  std::vector<uint32_t> indices;      // the whole index buffer after the level
  std::vector<uint32_t> rewritten;    // the level's rewritten triangle slots
  uint32_t appendedFirst = 0, vertexCount = 0, appendedVertices = 0;
};

struct Model {
  std::string name;
  bool ok = false;
  std::vector<uint8_t> glb;
  size_t streamBytes = 0;
  std::vector<LevelRecord> levels;
  std::vector<uint8_t> draco[2];  // the same mesh through Draco at 12 bits, cl 7 and cl 10
};

Model& model(const std::string& file) {
  static std::map<std::string, Model> cache;
  auto it = cache.find(file);
  if (it != cache.end()) return it->second;
  Model& m = cache[file];
  m.name = file;
  const std::string path = sharedModel(file);
  if (path.empty()) return m;
  pwmesh::Result<pwmesh::Scene> scene = pwmesh::readScene(path);
  if (!scene || scene->primitives.empty()) return m;
  const pwmesh::Primitive& mesh = scene->primitives[0];
  pwmesh::Result<pwmesh::EncodedStream> s = pwmesh::encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount());
  if (!s) return m;
  for (int i = 0; i < 2; ++i) {
    pwmesh::draco_baseline::DracoOptions options;
    options.quantPosition = 12;  // pwmesh's EncodeOptions default
    options.compressionLevel = i == 0 ? 7 : 10;
    pwmesh::Result<std::vector<uint8_t>> d =
        pwmesh::draco_baseline::encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount(), options);
    if (d) m.draco[i] = std::move(*d);
  }
  pwmesh::Result<pwmesh::codec::StreamHeader> header = pwmesh::codec::readStreamHeader(s->bytes.data(), s->bytes.size());
  if (!header) return m;
  m.glb = makeGlb(*s, *header);
  m.streamBytes = s->bytes.size();
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::fromBytes(m.glb.data(), m.glb.size());
  if (!asset) return m;
  pwmesh::Result<pwmesh::ProgressiveMesh> decoder = asset->createMesh(0);
  for (uint32_t k = 0; decoder && k < decoder->levelCount(); ++k) {
    if (!decoder->decodeNext(asset->levelBytes(0, k))) return m;
    const pwmesh::MeshView v = decoder->view();
    const pwmesh::MeshDelta d = decoder->delta();
    LevelRecord r;
    r.indices.assign(v.indices, v.indices + 3 * size_t(v.triangleCount));
    r.rewritten.assign(d.rewrittenTriangles, d.rewrittenTriangles + d.rewrittenTriangleCount);
    r.appendedFirst = d.appendedTriangles.first;
    r.vertexCount = v.vertexCount;
    r.appendedVertices = d.appendedVertices.count;
    m.levels.push_back(std::move(r));
  }
  m.ok = decoder.isOk();
  return m;
}

const char* const kModels[] = {"feline.off", "armadillo.obj", "horse.off", "fandisk.obj"};

void BM_DecodeAll(benchmark::State& state, const char* file) {
  const Model& m = model(file);
  if (!m.ok) return state.SkipWithError("model missing or not encodable");
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::fromBytes(m.glb.data(), m.glb.size());
  size_t peak = 0, final = 0, held = 0;
  for (auto _ : state) {
    const size_t base = gLiveBytes.load();
    gPeakBytes = base;
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(0);
    if (!mesh || !mesh->decodeTo(mesh->levelCount() - 1)) return state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(mesh->view().indices);
    peak = gPeakBytes.load() - base;
    final = size_t(mesh->view().vertexCount) * 12 + size_t(mesh->view().triangleCount) * 12;
    held = mesh->memoryBytes();
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(m.streamBytes));
  state.counters["levels"] = double(m.levels.size());
  state.counters["peak_MB"] = double(peak) / 1e6;
  state.counters["output_MB"] = double(final) / 1e6;
  state.counters["peak_x_output"] = double(peak) / double(final);
  state.counters["held_x_output"] = double(held) / double(final);  // after decoding: output + codec state
}

void BM_TimeToFirstPixel(benchmark::State& state, const char* file) {
  const Model& m = model(file);
  if (!m.ok) return state.SkipWithError("model missing or not encodable");
  const size_t prefix = size_t(*pwmesh::glbPrefixSize(m.glb.data(), m.glb.size()));
  pwmesh::Result<pwmesh::ProgressiveAsset> whole = pwmesh::ProgressiveAsset::fromBytes(m.glb.data(), m.glb.size());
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

// Draco decoding the same mesh at the same 12-bit quantization, for comparison
// with BM_DecodeAll (Draco has no levels: it is all or nothing).
void BM_DracoDecode(benchmark::State& state, const char* file, int which) {
  const Model& m = model(file);
  if (!m.ok || m.draco[which].empty()) return state.SkipWithError("model missing or not encodable");
  for (auto _ : state) {
    pwmesh::Result<pwmesh::draco_baseline::DracoDecoded> d = pwmesh::draco_baseline::decodeMesh(m.draco[which].data(), m.draco[which].size());
    if (!d) return state.SkipWithError("draco decode failed");
    benchmark::DoNotOptimize(d->indices.data());
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(m.draco[which].size()));
  state.counters["draco_bytes"] = double(m.draco[which].size());
  state.counters["pwmesh_bytes"] = double(m.streamBytes);
}

// The three ways to bring an index buffer from level to level.
enum class Upload { Patch, DirtySpan, Rebuild };

void BM_IndexUpload(benchmark::State& state, const char* file, Upload how) {
  const Model& m = model(file);
  if (!m.ok) return state.SkipWithError("model missing or not encodable");
  std::vector<uint32_t> gpu(m.levels.back().indices.size());
  size_t bytes = 0, calls = 0;
  for (auto _ : state) {
    bytes = calls = 0;
    for (const LevelRecord& r : m.levels) {
      const uint32_t* src = r.indices.data();
      const size_t end = r.indices.size();
      if (how == Upload::Rebuild || r.rewritten.empty()) {
        const size_t from = how == Upload::Rebuild ? 0 : 3 * size_t(r.appendedFirst);
        std::memcpy(gpu.data() + from, src + from, (end - from) * 4);
        bytes += (end - from) * 4;
        ++calls;
      } else if (how == Upload::DirtySpan) {
        const size_t from = 3 * size_t(r.rewritten.front());
        std::memcpy(gpu.data() + from, src + from, (end - from) * 4);
        bytes += (end - from) * 4;
        ++calls;
      } else {
        for (uint32_t t : r.rewritten) std::memcpy(gpu.data() + 3 * size_t(t), src + 3 * size_t(t), 12);
        const size_t from = 3 * size_t(r.appendedFirst);
        std::memcpy(gpu.data() + from, src + from, (end - from) * 4);
        bytes += (r.rewritten.size() * 3 + end - from) * 4;
        calls += r.rewritten.size() + 1;
      }
    }
    benchmark::DoNotOptimize(gpu.data());
    benchmark::ClobberMemory();
  }
  state.counters["upload_calls"] = double(calls);
  state.counters["upload_MB"] = double(bytes) / 1e6;
}

// Per level: decode time (median of 7 runs) and upload bytes, delta against full.
void printLevelTable(const char* file) {
  const Model& m = model(file);
  if (!m.ok) {
    std::printf("\n%s: missing or not encodable, skipped\n", file);
    return;
  }
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::fromBytes(m.glb.data(), m.glb.size());
  const size_t n = m.levels.size();
  std::vector<std::vector<double>> times(n);
  for (int run = 0; run < 7; ++run) {
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(0);
    for (uint32_t k = 0; k < n; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      if (!mesh->decodeNext(asset->levelBytes(0, k))) return;
      times[k].push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  std::printf("\n%s (%zu levels, %zu stream bytes)\n", file, n, m.streamBytes);
  std::printf("level  vertices triangles   bytes  decode_us  delta_upload  span_upload  full_upload\n");
  size_t deltaTotal = 0, spanTotal = 0, fullTotal = 0, appendRebuildTotal = 0;
  for (size_t k = 0; k < n; ++k) {
    std::sort(times[k].begin(), times[k].end());
    const LevelRecord& r = m.levels[k];
    const size_t triangles = r.indices.size() / 3;
    const size_t vertexBytes = size_t(r.appendedVertices) * 12;
    const size_t delta = vertexBytes + (r.rewritten.size() + triangles - r.appendedFirst) * 12;
    const size_t span = vertexBytes + (triangles - (r.rewritten.empty() ? r.appendedFirst : r.rewritten.front())) * 12;
    const size_t full = size_t(r.vertexCount) * 12 + triangles * 12;
    deltaTotal += delta;
    spanTotal += span;
    fullTotal += full;
    appendRebuildTotal += vertexBytes + triangles * 12;  // new vertices, whole index buffer
    std::printf("%5zu %9u %9zu %7u %10.1f %13zu %12zu %12zu\n", k, r.vertexCount, triangles,
                unsigned(asset->primitives()[0].levels[k].byteLength), times[k][times[k].size() / 2], delta, span, full);
  }
  std::printf("total upload bytes: delta %zu, from lowest rewritten slot %zu, new vertices + whole index buffer %zu, "
              "everything each level %zu (%.2fx the delta, %.2fx append+rebuild)\n",
              deltaTotal, spanTotal, appendRebuildTotal, fullTotal, double(fullTotal) / double(deltaTotal),
              double(fullTotal) / double(appendRebuildTotal));
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* file : kModels) {
    const std::string name = std::string(file).substr(0, std::string(file).find('.'));
    benchmark::RegisterBenchmark(("BM_DecodeAll/" + name).c_str(), BM_DecodeAll, file)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_DracoDecode_cl7/" + name).c_str(), BM_DracoDecode, file, 0)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_DracoDecode_cl10/" + name).c_str(), BM_DracoDecode, file, 1)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_TimeToFirstPixel/" + name).c_str(), BM_TimeToFirstPixel, file)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_IndexPatch/" + name).c_str(), BM_IndexUpload, file, Upload::Patch)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_IndexDirtySpan/" + name).c_str(), BM_IndexUpload, file, Upload::DirtySpan)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_IndexRebuild/" + name).c_str(), BM_IndexUpload, file, Upload::Rebuild)->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const char* file : kModels) printLevelTable(file);
  return 0;
}
