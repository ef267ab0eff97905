// ProgressiveMesh against StreamDecoder: every level's views, the deltas, the
// level choice, the allocator, and clean failures on missing or bad bytes.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <map>

#include "loader_test_assets.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/loader.h"

namespace pwmesh {
namespace {

// What the loader must output after one level: StreamDecoder's mesh, one glTF vertex per wedge.
struct Expected {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  std::vector<std::vector<float>> attributes;
};

Expected expectedOf(const codec::StreamDecoder& d) {
  Expected e;
  const codec::MeshState& m = d.mesh();
  const std::vector<float> vertices = d.positionsAsFloat();
  for (uint32_t w = 0; w < m.wedgeCount(); ++w) {
    const uint32_t v = m.hasWedges() ? m.wedgeVertex[w] : w;
    e.positions.insert(e.positions.end(), &vertices[3 * size_t(v)], &vertices[3 * size_t(v)] + 3);
  }
  e.indices = m.hasWedges() ? m.cornerWedges : m.triangles;
  for (size_t a = 0; a < d.header().attributes.size(); ++a) e.attributes.push_back(d.attributeAsFloat(a));
  return e;
}

void expectViewMatches(const MeshView& v, const Expected& e, const codec::StreamHeader& header) {
  ASSERT_EQ(size_t(v.vertexCount) * 3, e.positions.size());
  ASSERT_EQ(size_t(v.triangleCount) * 3, e.indices.size());
  ASSERT_NE(v.positions, nullptr);
  EXPECT_EQ(std::memcmp(v.positions, e.positions.data(), e.positions.size() * 4), 0);
  EXPECT_EQ(std::memcmp(v.indices, e.indices.data(), e.indices.size() * 4), 0);
  ASSERT_EQ(v.attributeCount, header.attributes.size());
  for (size_t a = 0; a < v.attributeCount; ++a) {
    const AttributeView& av = v.attributes[a];
    SCOPED_TRACE(std::string(av.name));
    EXPECT_EQ(av.name, header.attributes[a].name);
    EXPECT_EQ(v.findAttribute(av.name), &av);
    ASSERT_EQ(size_t(v.vertexCount) * av.components, e.attributes[a].size());
    if (av.name.rfind("WEIGHTS_", 0) == 0) {
      // Renormalized: each vertex sums to 1, in the same proportions as decoded.
      for (uint32_t w = 0; w < v.vertexCount; ++w) {
        float sum = 0, decodedSum = 0;
        for (uint32_t c = 0; c < av.components; ++c) {
          sum += av.data[w * av.components + c];
          decodedSum += e.attributes[a][w * av.components + c];
        }
        ASSERT_NEAR(sum, 1.0f, 1e-5f);
        for (uint32_t c = 0; c < av.components; ++c)
          ASSERT_NEAR(av.data[w * av.components + c], e.attributes[a][w * av.components + c] / decodedSum, 1e-5f);
      }
    } else {
      EXPECT_EQ(std::memcmp(av.data, e.attributes[a].data(), e.attributes[a].size() * 4), 0);
    }
  }
}

struct Streams {
  EncodedStream plain = test::encodeTestMesh(test::makeTorus(24, 12));
  EncodedStream attributed = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12));
};

// Streams whose coarse levels lift (bitstream 6's kFlagLifting): their deltas move old vertices.
struct LiftedStreams {
  EncodedStream plain = test::encodeTestMesh(test::makeTorus(24, 12), 12, true);
  EncodedStream attributed = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12), true);
};

Result<ProgressiveAsset> assetOf(const std::vector<uint8_t>& glb, const LoaderOptions& options = {}) {
  return ProgressiveAsset::fromBytes(glb.data(), glb.size(), options);
}

// decodeNext level by level gives StreamDecoder's mesh after every level, and
// applying each delta to a copy of the previous buffers reproduces the view.
void checkLevelByLevel(const EncodedStream& s) {
  ASSERT_GE(s.levels.size(), 3u);
  uint32_t levelsThatMoved = 0;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s}}).glb();
  Result<ProgressiveAsset> asset = assetOf(glb);
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk()) << mesh.status().message();
  EXPECT_EQ(mesh->decodedLevels(), 0u);
  EXPECT_EQ(mesh->view().vertexCount, 0u);

  codec::StreamDecoder reference;
  std::vector<float> gpuPositions;  // an engine's buffers, patched from deltas
  std::vector<uint32_t> gpuIndices;
  for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    const ByteSpan bytes = asset->levelBytes(0, k);
    ASSERT_NE(bytes.data, nullptr);
    Status st = mesh->decodeNext(bytes);
    ASSERT_TRUE(st.isOk()) << st.message();
    Status rst = k == 0 ? reference.decodeBase(bytes.data, bytes.size) : reference.decodeNext(bytes.data, bytes.size);
    ASSERT_TRUE(rst.isOk());
    EXPECT_EQ(mesh->decodedLevels(), k + 1);
    const MeshView v = mesh->view();
    expectViewMatches(v, expectedOf(reference), reference.header());
    EXPECT_EQ(v.vertexCount, mesh->level(k).vertexCount);
    EXPECT_EQ(v.triangleCount, mesh->level(k).triangleCount);

    const MeshDelta d = mesh->delta();
    EXPECT_EQ(d.firstLevel, k);
    EXPECT_EQ(d.levelsDecoded, 1u);
    if (!s.lifted) {
      EXPECT_EQ(d.changedVertices.count, 0u) << "only lifting moves old vertices";
    }
    ASSERT_LE(d.changedVertices.first + d.changedVertices.count, d.appendedVertices.first);
    levelsThatMoved += d.changedVertexCount > 0 ? 1 : 0;
    EXPECT_EQ(d.changedVertexCount == 0, d.changedVertices.count == 0);
    for (uint32_t i = 0; i < d.changedVertexCount; ++i) {
      const uint32_t w = d.changedVertexList[i];
      ASSERT_GE(w, d.changedVertices.first);
      ASSERT_LT(w, d.changedVertices.first + d.changedVertices.count);
      if (i > 0) {
        ASSERT_LT(d.changedVertexList[i - 1], w);
      }
    }
    if (d.changedVertexCount > 0) {
      EXPECT_EQ(d.changedVertexList[0], d.changedVertices.first);
      EXPECT_EQ(d.changedVertexList[d.changedVertexCount - 1] + 1, d.changedVertices.first + d.changedVertices.count);
    }
    EXPECT_EQ(d.appendedVertices.first, gpuPositions.size() / 3);
    EXPECT_EQ(d.appendedVertices.first + d.appendedVertices.count, v.vertexCount);
    EXPECT_EQ(d.appendedTriangles.first, gpuIndices.size() / 3);
    EXPECT_EQ(d.appendedTriangles.first + d.appendedTriangles.count, v.triangleCount);
    if (k == 0) {
      EXPECT_EQ(d.rewrittenTriangleCount, 0u);
    } else {
      EXPECT_GT(d.rewrittenTriangleCount, 0u);
    }
    // Only the listed positions are uploaded again: the rest must not have moved.
    for (uint32_t i = 0; i < d.changedVertexCount; ++i) {
      const size_t w = d.changedVertexList[i];
      std::memcpy(gpuPositions.data() + 3 * w, v.positions + 3 * w, 12);
    }
    gpuPositions.insert(gpuPositions.end(), v.positions + 3 * size_t(d.appendedVertices.first), v.positions + 3 * size_t(v.vertexCount));
    for (uint32_t i = 0; i < d.rewrittenTriangleCount; ++i) {
      const uint32_t t = d.rewrittenTriangles[i];
      ASSERT_LT(t, d.appendedTriangles.first);
      if (i > 0) {
        ASSERT_LT(d.rewrittenTriangles[i - 1], t);
      }
      std::memcpy(&gpuIndices[3 * size_t(t)], v.indices + 3 * size_t(t), 12);
    }
    gpuIndices.insert(gpuIndices.end(), v.indices + 3 * size_t(d.appendedTriangles.first), v.indices + 3 * size_t(v.triangleCount));
    EXPECT_EQ(std::memcmp(gpuPositions.data(), v.positions, gpuPositions.size() * 4), 0);
    EXPECT_EQ(std::memcmp(gpuIndices.data(), v.indices, gpuIndices.size() * 4), 0) << "patching the index buffer must equal rebuilding it";
  }
  EXPECT_FALSE(mesh->decodeNext(asset->levelBytes(0, 0)).isOk()) << "every level is decoded";
  if (s.lifted) {
    EXPECT_GT(levelsThatMoved, 0u) << "a lifted stream whose deltas never move a vertex";
  }
}

TEST(LoaderDecode, LevelByLevelWithoutAttributes) { checkLevelByLevel(Streams().plain); }
TEST(LoaderDecode, LevelByLevelWithAttributes) { checkLevelByLevel(Streams().attributed); }
TEST(LoaderDecode, LevelByLevelLiftedWithoutAttributes) {
  const LiftedStreams s;
  ASSERT_TRUE(s.plain.lifted);
  checkLevelByLevel(s.plain);
}
TEST(LoaderDecode, LevelByLevelLiftedWithAttributes) {
  const LiftedStreams s;
  ASSERT_TRUE(s.attributed.lifted);
  checkLevelByLevel(s.attributed);
}

// A subdivision level rewrites every coarse triangle it splits, and general
// levels follow it (the misfits'); lifted, it moves old vertices too.
TEST(LoaderDecode, LevelByLevelThroughASubdivisionLevel) {
  for (bool lifting : {false, true}) {
    SCOPED_TRACE(lifting ? "lifted" : "plain");
    const EncodedStream s = test::encodeTestMesh(test::makeFlippedSubdivision(3, 6), 12, lifting);
    ASSERT_TRUE(std::any_of(s.levels.begin(), s.levels.end(), [](const EncodedLevel& l) { return l.subdivision; }));
    checkLevelByLevel(s);
  }
}

TEST(LoaderDecode, DecodeToMatchesLevelByLevelAndItsDeltaCoversEveryLevel) {
  Streams s;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s.attributed}}).glb();
  Result<ProgressiveAsset> asset = assetOf(glb);
  ASSERT_TRUE(asset.isOk());
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk());
  const uint32_t last = mesh->levelCount() - 1;
  ASSERT_TRUE(mesh->decodeTo(0).isOk());
  std::vector<uint32_t> before(mesh->view().indices, mesh->view().indices + 3 * size_t(mesh->view().triangleCount));
  Status st = mesh->decodeTo(last);
  ASSERT_TRUE(st.isOk()) << st.message();
  EXPECT_EQ(mesh->decodedLevels(), last + 1);
  codec::StreamDecoder reference;
  ASSERT_TRUE(reference.decodeStream(s.attributed.bytes.data(), s.attributed.bytes.size()).isOk());
  const MeshView v = mesh->view();
  expectViewMatches(v, expectedOf(reference), reference.header());
  // One delta for levels 1..last: the slots that differ from the base are all listed.
  const MeshDelta d = mesh->delta();
  EXPECT_EQ(d.firstLevel, 1u);
  EXPECT_EQ(d.levelsDecoded, last);
  std::vector<uint8_t> listed(before.size() / 3, 0);
  for (uint32_t i = 0; i < d.rewrittenTriangleCount; ++i) {
    ASSERT_LT(d.rewrittenTriangles[i], listed.size());
    // Ascending and each slot once, though later levels rewrite slots again.
    if (i > 0) {
      ASSERT_LT(d.rewrittenTriangles[i - 1], d.rewrittenTriangles[i]);
    }
    listed[d.rewrittenTriangles[i]] = 1;
  }
  for (size_t t = 0; t < listed.size(); ++t)
    if (std::memcmp(&before[3 * t], v.indices + 3 * t, 12) != 0) {
      EXPECT_TRUE(listed[t]) << "slot " << t << " changed but is not listed";
    }
  // Already decoded: no-op, empty delta.
  ASSERT_TRUE(mesh->decodeTo(1).isOk());
  EXPECT_EQ(mesh->delta().levelsDecoded, 0u);
  EXPECT_EQ(mesh->delta().appendedVertices.count, 0u);
  EXPECT_FALSE(mesh->decodeTo(last + 1).isOk());
}

TEST(LoaderDecode, LevelForErrorPicksTheCoarsestLevelWithinTheError) {
  Streams s;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s.plain}}).glb();
  Result<ProgressiveAsset> asset = assetOf(glb);
  ASSERT_TRUE(asset.isOk());
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk());
  const uint32_t n = mesh->levelCount();
  for (uint32_t k = 0; k < n; ++k) {
    EXPECT_EQ(mesh->levelForError(mesh->level(k).error), k);
    if (k + 1 < n) {
      EXPECT_EQ(mesh->levelForError((mesh->level(k).error + mesh->level(k + 1).error) / 2), k + 1);
    }
  }
  EXPECT_EQ(mesh->levelForError(1e9f), 0u);
  EXPECT_EQ(mesh->levelForError(-1.0f), n - 1);
}

// Counts what goes through the user allocator.
struct CountingAllocator {
  size_t live = 0, peak = 0, calls = 0;
  std::map<void*, size_t> blocks;
  static void* allocate(void* user, size_t bytes, size_t alignment) {
    auto* self = static_cast<CountingAllocator*>(user);
    void* p = ::operator new(bytes, std::align_val_t(alignment));
    self->blocks[p] = bytes;
    self->live += bytes;
    self->peak = std::max(self->peak, self->live);
    ++self->calls;
    return p;
  }
  static void deallocate(void* user, void* p, size_t bytes) {
    auto* self = static_cast<CountingAllocator*>(user);
    EXPECT_EQ(self->blocks[p], bytes);
    self->blocks.erase(p);
    self->live -= bytes;
    ::operator delete(p, std::align_val_t(16));
  }
  Allocator allocator() { return {&allocate, &deallocate, this}; }
};

TEST(LoaderDecode, OutputBuffersComeFromTheAllocatorAndAreSizedForTheTarget) {
  Streams s;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s.attributed}}).glb();
  CountingAllocator counter;
  LoaderOptions options;
  options.allocator = counter.allocator();
  Result<ProgressiveAsset> asset = assetOf(glb, options);
  ASSERT_TRUE(asset.isOk());
  {
    Result<ProgressiveMesh> mesh = asset->createMesh(0);
    ASSERT_TRUE(mesh.isOk());
    ASSERT_TRUE(mesh->decodeTo(mesh->levelCount() - 1).isOk());
    const MeshView v = mesh->view();
    EXPECT_GT(counter.calls, 0u);
    // Exactly the final output: positions, indices and each attribute, once each after the base.
    size_t output = size_t(v.vertexCount) * 12 + size_t(v.triangleCount) * 12;
    for (size_t a = 0; a < v.attributeCount; ++a) output += size_t(v.vertexCount) * v.attributes[a].components * 4;
    EXPECT_EQ(counter.live, output);
    EXPECT_LE(counter.peak, output + output / 2) << "the base level's buffers are freed when the target's replace them";
    for (const auto& [p, bytes] : counter.blocks) EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % 16, 0u);
    EXPECT_GE(mesh->memoryBytes(), output);
  }
  EXPECT_EQ(counter.live, 0u) << "destroying the mesh frees every output buffer";
  // Half an allocator is a usage error.
  LoaderOptions half;
  half.allocator.allocate = &CountingAllocator::allocate;
  Result<ProgressiveAsset> halfAsset = assetOf(glb, half);
  ASSERT_TRUE(halfAsset.isOk());
  EXPECT_EQ(halfAsset->createMesh(0).status().code(), StatusCode::InvalidArgument);
}

// decodeTo sizes the output for its target before decoding, which may move the
// attribute buffers; if a level then fails, the view must still point at the
// buffers the mesh holds, not at the ones freed (found by tests/fuzz/loader_fuzzer).
TEST(LoaderDecode, AFailedLevelAfterTheOutputGrewKeepsTheViewOnLiveBuffers) {
  Streams s;
  const std::vector<uint8_t> good = test::makeTestAsset({{0, &s.attributed}}).glb();
  int failures = 0;
  for (OutputFormat format : {OutputFormat::Float32, OutputFormat::Quantized}) {
    Result<ProgressiveAsset> reference = assetOf(good);
    ASSERT_TRUE(reference.isOk());
    const LevelInfo& level1 = reference->primitives()[0].levels.at(1);
    for (uint64_t where : {uint64_t(0), level1.byteLength / 3, level1.byteLength / 2, level1.byteLength - 1}) {
      std::vector<uint8_t> glb = good;
      glb.at(size_t(level1.byteOffset + where)) ^= 0x5A;
      CountingAllocator counter;
      LoaderOptions options;
      options.allocator = counter.allocator();
      options.outputFormat = format;
      Result<ProgressiveAsset> asset = assetOf(glb, options);
      ASSERT_TRUE(asset.isOk());
      Result<ProgressiveMesh> mesh = asset->createMesh(0);
      ASSERT_TRUE(mesh.isOk());
      ASSERT_TRUE(mesh->decodeTo(0).isOk());
      if (mesh->decodeTo(mesh->levelCount() - 1).isOk()) continue;
      ++failures;
      // A flip need not be caught in level 1 itself: a level can read as
      // well-formed and leave a later one that does not fit the mesh.
      ASSERT_GE(mesh->decodedLevels(), 1u);
      ASSERT_LT(mesh->decodedLevels(), mesh->levelCount());
      const MeshView v = mesh->view();
      ASSERT_GT(v.attributeCount, 0u);
      auto live = [&](const void* p) { return counter.blocks.count(const_cast<void*>(p)) == 1; };
      for (size_t a = 0; a < v.attributeCount; ++a) {
        SCOPED_TRACE(std::string(v.attributes[a].name));
        EXPECT_TRUE(live(format == OutputFormat::Float32 ? static_cast<const void*>(v.attributes[a].data) : v.attributes[a].quantized.data));
      }
      EXPECT_TRUE(live(format == OutputFormat::Float32 ? static_cast<const void*>(v.positions) : v.quantizedPositions.data));
      EXPECT_TRUE(live(v.indices));
    }
  }
  EXPECT_GT(failures, 0) << "some flips must be detected";
}

// Without an allocator the index buffer is the decoder's own, with one a copy
// in its memory: the same indices at every level either way, and the copy
// shows in memoryBytes().
TEST(LoaderDecode, IndicesAreSharedWithoutAnAllocatorAndCopiedWithOne) {
  Streams s;
  for (const EncodedStream* stream : {&s.plain, &s.attributed}) {
    const std::vector<uint8_t> glb = test::makeTestAsset({{0, stream}}).glb();
    CountingAllocator counter;
    LoaderOptions withAllocator;
    withAllocator.allocator = counter.allocator();
    Result<ProgressiveAsset> shared = assetOf(glb), copied = assetOf(glb, withAllocator);
    ASSERT_TRUE(shared.isOk() && copied.isOk());
    Result<ProgressiveMesh> a = shared->createMesh(0), b = copied->createMesh(0);
    ASSERT_TRUE(a.isOk() && b.isOk());
    for (uint32_t k = 0; k < a->levelCount(); ++k) {
      SCOPED_TRACE("level " + std::to_string(k));
      ASSERT_TRUE(a->decodeNext(shared->levelBytes(0, k)).isOk());
      ASSERT_TRUE(b->decodeNext(copied->levelBytes(0, k)).isOk());
      const MeshView va = a->view(), vb = b->view();
      ASSERT_EQ(va.triangleCount, vb.triangleCount);
      EXPECT_EQ(std::memcmp(va.indices, vb.indices, 12 * size_t(va.triangleCount)), 0);
    }
    EXPECT_LE(a->memoryBytes() + 12 * size_t(a->view().triangleCount), b->memoryBytes());
  }
}

TEST(LoaderDecode, ARefusingAllocatorFailsCleanly) {
  Streams s;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s.plain}}).glb();
  LoaderOptions options;
  options.allocator = {[](void*, size_t, size_t) -> void* { return nullptr; }, [](void*, void*, size_t) {}, nullptr};
  Result<ProgressiveAsset> asset = assetOf(glb, options);
  ASSERT_TRUE(asset.isOk());
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk());
  Status st = mesh->decodeTo(1);
  EXPECT_EQ(st.code(), StatusCode::LimitExceeded) << st.message();
  EXPECT_EQ(mesh->decodedLevels(), 0u);
}

TEST(LoaderDecode, ATruncatedFileDecodesUpToItsLastCompleteLevel) {
  Streams s;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s.plain}}).glb();
  Result<ProgressiveAsset> whole = assetOf(glb);
  ASSERT_TRUE(whole.isOk());
  const PrimitiveInfo& info = whole->primitives()[0];
  const uint32_t n = static_cast<uint32_t>(info.levels.size());
  // Cut inside each level in turn: the levels before it decode, it does not.
  for (uint32_t cutLevel = 0; cutLevel < n; ++cutLevel) {
    SCOPED_TRACE("cut in level " + std::to_string(cutLevel));
    const size_t cut = size_t(info.levels[cutLevel].byteOffset + info.levels[cutLevel].byteLength / 2);
    const std::vector<uint8_t> prefix(glb.begin(), glb.begin() + ptrdiff_t(cut));
    Result<ProgressiveAsset> asset = assetOf(prefix);
    ASSERT_TRUE(asset.isOk()) << asset.status().message();
    Result<ProgressiveMesh> mesh = asset->createMesh(0);
    ASSERT_TRUE(mesh.isOk());
    Status st = mesh->decodeTo(n - 1);
    EXPECT_EQ(st.code(), StatusCode::Truncated) << st.message();
    EXPECT_EQ(mesh->decodedLevels(), cutLevel);
    if (cutLevel > 0) {
      EXPECT_EQ(mesh->view().vertexCount, info.levels[cutLevel - 1].vertexCount);
      EXPECT_EQ(mesh->delta().levelsDecoded, cutLevel);
    }
    // decodeNext with the partial bytes of that level fails the same way.
    const uint8_t* partial = prefix.data() + info.levels[cutLevel].byteOffset;
    EXPECT_EQ(mesh->decodeNext(partial, prefix.size() - size_t(info.levels[cutLevel].byteOffset)).code(), StatusCode::Truncated);
    // And the rest arrives later: decoding goes on from there.
    const ByteSpan rest = whole->levelBytes(0, cutLevel);
    ASSERT_TRUE(mesh->decodeNext(rest).isOk());
    EXPECT_EQ(mesh->decodedLevels(), cutLevel + 1);
  }
}

TEST(LoaderDecode, CorruptBytesFailCleanlyAndKeepThePreviousLevel) {
  Streams s;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s.attributed}}).glb();
  Result<ProgressiveAsset> asset = assetOf(glb);
  ASSERT_TRUE(asset.isOk());
  const uint32_t n = static_cast<uint32_t>(asset->primitives()[0].levels.size());
  // Flip bytes of every refinement level at several places; whatever decodes
  // must be a valid mesh, whatever fails must leave the previous level intact.
  int failures = 0;
  for (uint32_t k = 1; k < n; ++k) {
    const ByteSpan good = asset->levelBytes(0, k);
    for (size_t where : {size_t(0), good.size / 3, good.size / 2, good.size - 1}) {
      Result<ProgressiveMesh> mesh = asset->createMesh(0);
      ASSERT_TRUE(mesh.isOk());
      ASSERT_TRUE(mesh->decodeTo(k - 1).isOk());
      const MeshView before = mesh->view();
      const std::vector<uint32_t> indices(before.indices, before.indices + 3 * size_t(before.triangleCount));
      const std::vector<float> positions(before.positions, before.positions + 3 * size_t(before.vertexCount));
      std::vector<uint8_t> bad(good.data, good.data + good.size);
      bad[where] ^= 0x5A;
      Status st = mesh->decodeNext(bad.data(), bad.size());
      const MeshView after = mesh->view();
      for (size_t i = 0; i < 3 * size_t(after.triangleCount); ++i) ASSERT_LT(after.indices[i], after.vertexCount);
      if (!st.isOk()) {
        ++failures;
        EXPECT_TRUE(st.code() == StatusCode::Corrupt || st.code() == StatusCode::Truncated) << st.message();
        EXPECT_EQ(mesh->decodedLevels(), k);
        ASSERT_EQ(after.triangleCount, before.triangleCount);
        EXPECT_EQ(std::memcmp(after.indices, indices.data(), indices.size() * 4), 0);
        ASSERT_EQ(after.vertexCount, before.vertexCount);
        EXPECT_EQ(std::memcmp(after.positions, positions.data(), positions.size() * 4), 0);
        EXPECT_EQ(mesh->delta().levelsDecoded, 0u);
        // The right bytes still decode after a failure, to what a fresh decode gives.
        ASSERT_TRUE(mesh->decodeNext(good).isOk());
        codec::StreamDecoder reference;
        for (uint32_t j = 0; j <= k; ++j) {
          const ByteSpan b = asset->levelBytes(0, j);
          ASSERT_TRUE((j == 0 ? reference.decodeBase(b.data, b.size) : reference.decodeNext(b.data, b.size)).isOk());
        }
        expectViewMatches(mesh->view(), expectedOf(reference), reference.header());
      }
    }
  }
  EXPECT_GT(failures, 0) << "some flips must be detected";
  // A corrupt header is caught before anything is allocated.
  std::vector<uint8_t> base(asset->levelBytes(0, 0).data, asset->levelBytes(0, 0).data + asset->levelBytes(0, 0).size);
  base[0] = 'X';
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk());
  EXPECT_EQ(mesh->decodeNext(base.data(), base.size()).code(), StatusCode::Corrupt);
  EXPECT_EQ(mesh->decodedLevels(), 0u);
  // Sizes other than the level's are refused.
  const ByteSpan level0 = asset->levelBytes(0, 0);
  EXPECT_EQ(mesh->decodeNext(level0.data, level0.size - 1).code(), StatusCode::Truncated);
  std::vector<uint8_t> longer(level0.data, level0.data + level0.size);
  longer.push_back(0);
  EXPECT_EQ(mesh->decodeNext(longer.data(), longer.size()).code(), StatusCode::InvalidArgument);
  EXPECT_TRUE(mesh->decodeNext(level0).isOk());
}

TEST(LoaderDecode, HostileCountsAreRefusedBeforeAllocating) {
  Streams s;
  CountingAllocator counter;
  LoaderOptions options;
  options.allocator = counter.allocator();
  // JSON counts over the limits: refused at open.
  options.limits.maxVertices = s.plain.levels.back().vertices - 1;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s.plain}}).glb();
  Result<ProgressiveAsset> refused = assetOf(glb, options);
  ASSERT_FALSE(refused.isOk());
  EXPECT_EQ(refused.status().code(), StatusCode::LimitExceeded);
  // JSON that understates the stream's counts: the header check catches the mismatch.
  options.limits = {};
  test::TestAsset lying = test::makeTestAsset({{0, &s.plain}});
  auto& levels = lying.json["meshes"][0]["primitives"][0]["extensions"][kExtensionName]["levels"];
  levels[0]["vertexCount"] = 3;
  const std::vector<uint8_t> lyingGlb = lying.glb();
  Result<ProgressiveAsset> asset = assetOf(lyingGlb, options);
  ASSERT_TRUE(asset.isOk());
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk());
  Status st = mesh->decodeTo(0);
  EXPECT_EQ(st.code(), StatusCode::Corrupt) << st.message();
  EXPECT_EQ(counter.calls, 0u);
  // A stream header that declares a huge last level (and JSON that agrees): the
  // limits refuse it before the decoder allocates for it. The header is
  // rewritten in front of the unchanged base mesh payload.
  Result<codec::StreamHeader> header = codec::readStreamHeader(s.plain.bytes.data(), s.plain.bytes.size());
  ASSERT_TRUE(header.isOk());
  const size_t oldHeaderBytes = header->headerBytes, payload = s.plain.levels[0].bytes - oldHeaderBytes;
  const uint32_t huge = 50000000;
  header->levels.back().vertexCount = huge;
  header->levels.back().wedgeCount = huge;
  std::vector<uint8_t> level0 = codec::writeStreamHeader(*header, payload);
  level0.insert(level0.end(), s.plain.bytes.begin() + ptrdiff_t(oldHeaderBytes), s.plain.bytes.begin() + ptrdiff_t(s.plain.levels[0].bytes));
  EncodedStream hostile = s.plain;
  hostile.bytes = level0;
  hostile.bytes.insert(hostile.bytes.end(), s.plain.bytes.begin() + ptrdiff_t(s.plain.levels[0].bytes), s.plain.bytes.end());
  hostile.levels[0].bytes = static_cast<uint32_t>(level0.size());
  test::TestAsset big = test::makeTestAsset({{0, &hostile}});
  // The JSON agrees with the hostile header (the test writer cannot read it back: it is inconsistent).
  auto& bigLevels = big.json["meshes"][0]["primitives"][0]["extensions"][kExtensionName]["levels"];
  for (size_t k = 0; k < bigLevels.size(); ++k) bigLevels[k]["vertexCount"] = levels[k]["vertexCount"];
  bigLevels[0]["vertexCount"] = header->levels[0].wedgeCount;
  bigLevels.back()["vertexCount"] = huge;
  const std::vector<uint8_t> bigGlb = big.glb();
  options.limits.maxVertices = 10000000;
  Result<ProgressiveAsset> bigAsset = assetOf(bigGlb, options);
  ASSERT_FALSE(bigAsset.isOk());
  EXPECT_EQ(bigAsset.status().code(), StatusCode::LimitExceeded);
  options.limits = {};
  Result<ProgressiveAsset> allowed = assetOf(bigGlb, options);
  ASSERT_TRUE(allowed.isOk());
  Result<ProgressiveMesh> bigMesh = allowed->createMesh(0);
  ASSERT_TRUE(bigMesh.isOk());
  // Within the limits but inconsistent: the header check refuses it, still before any output allocation.
  EXPECT_EQ(bigMesh->decodeTo(0).code(), StatusCode::Corrupt);
  EXPECT_EQ(bigMesh->decodedLevels(), 0u);
  LoaderOptions tight;
  tight.allocator = counter.allocator();
  tight.limits.maxVertices = 10000000;
  Result<ProgressiveMesh> viaJson = ProgressiveMesh::fromExtensionJson(
      big.json["meshes"][0]["primitives"][0]["extensions"][kExtensionName].dump(), {}, tight);
  EXPECT_EQ(viaJson.status().code(), StatusCode::LimitExceeded);
  EXPECT_EQ(counter.calls, 0u);
}

TEST(LoaderDecode, ExtensionJsonWithABufferViewCallback) {
  Streams s;
  const test::TestAsset a = test::makeTestAsset({{0, &s.attributed}});
  const std::vector<uint8_t> glb = a.glb();
  Result<ProgressiveAsset> asset = assetOf(glb);
  ASSERT_TRUE(asset.isOk());
  // The engine's glTF library resolved bufferViews; here, from the asset's BIN copy.
  const nlohmann::json& views = a.json["bufferViews"];
  int calls = 0;
  uint32_t available = 2;  // bufferViews 1..2 (levels 0 and 1) have "arrived"
  BufferViewSource source = [&](uint32_t view) -> ByteSpan {
    ++calls;
    if (view > available) return {};
    const size_t offset = views[view]["byteOffset"].get<size_t>(), length = views[view]["byteLength"].get<size_t>();
    return {a.bin.data() + offset, length};
  };
  const std::string ext = a.json["meshes"][0]["primitives"][0]["extensions"][kExtensionName].dump();
  Result<ProgressiveMesh> mesh = ProgressiveMesh::fromExtensionJson(ext, source);
  ASSERT_TRUE(mesh.isOk()) << mesh.status().message();
  const uint32_t last = mesh->levelCount() - 1;
  EXPECT_EQ(mesh->decodeTo(last).code(), StatusCode::Truncated);
  EXPECT_EQ(mesh->decodedLevels(), 2u);
  available = 1000;
  ASSERT_TRUE(mesh->decodeTo(last).isOk());
  EXPECT_EQ(calls, 2 + 1 + int(last) - 1);
  codec::StreamDecoder reference;
  ASSERT_TRUE(reference.decodeStream(s.attributed.bytes.data(), s.attributed.bytes.size()).isOk());
  expectViewMatches(mesh->view(), expectedOf(reference), reference.header());
  // The accessor indices come from the extension's attribute map.
  const AttributeView* normal = mesh->view().findAttribute("NORMAL");
  ASSERT_NE(normal, nullptr);
  EXPECT_EQ(normal->accessor, a.json["meshes"][0]["primitives"][0]["attributes"]["NORMAL"].get<uint32_t>());
  const AttributeView* joints = mesh->view().findAttribute("JOINTS_0");
  ASSERT_NE(joints, nullptr);
  EXPECT_EQ(joints->componentType, 5123);
  const AttributeView* color = mesh->view().findAttribute("COLOR_0");
  ASSERT_NE(color, nullptr);
  EXPECT_TRUE(color->normalized);
  // Tangents keep their handedness in w.
  const AttributeView* tangent = mesh->view().findAttribute("TANGENT");
  ASSERT_NE(tangent, nullptr);
  ASSERT_EQ(tangent->components, 4u);
  for (uint32_t v = 0; v < mesh->view().vertexCount; ++v) ASSERT_EQ(std::fabs(tangent->data[4 * v + 3]), 1.0f);
  // Without a source, only decodeNext works.
  Result<ProgressiveMesh> bare = ProgressiveMesh::fromExtensionJson(ext);
  ASSERT_TRUE(bare.isOk());
  EXPECT_EQ(bare->decodeTo(0).code(), StatusCode::InvalidArgument);
}

TEST(LoaderDecode, MovedMeshKeepsDecoding) {
  Streams s;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s.plain}}).glb();
  Result<ProgressiveMesh> mesh = Status(StatusCode::Internal, "unset");
  {
    Result<ProgressiveAsset> asset = assetOf(glb);
    ASSERT_TRUE(asset.isOk());
    mesh = asset->createMesh(0);
    ASSERT_TRUE(mesh.isOk());
  }  // the asset is gone; the mesh keeps its bytes alive
  ProgressiveMesh moved = std::move(*mesh);
  ASSERT_TRUE(moved.decodeTo(moved.levelCount() - 1).isOk());
  EXPECT_EQ(moved.view().vertexCount, s.plain.levels.back().vertices);
}

}  // namespace
}  // namespace pwmesh
