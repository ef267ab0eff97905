// Hostile streams cannot make the loader allocate much more than the output
// they declare. Every operator new of this test process is counted (the output
// buffers, the codec's working state, std containers), not only what goes
// through the allocation callback, so this executable replaces operator new.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "counting_heap.h"
#include "loader_test_assets.h"
#include "pwmesh/loader.h"

namespace pwmesh {
namespace {

using test::CountingAllocator;
using test::HeapWindow;

// What the loader's output for a level takes: positions and every attribute as
// floats per glTF vertex, three uint32 indices per triangle. The Quantized
// output format never takes more (at most 4 bytes per coded integer, padding
// included).
size_t declaredOutputBytes(const codec::StreamHeader& h, size_t level) {
  size_t perVertex = 12;
  for (const codec::AttributeDescriptor& a : h.attributes) perVertex += 4 * size_t(a.components);
  return size_t(h.levels[level].wedgeCount) * perVertex + size_t(h.levels[level].triangleCount) * 12;
}

struct Hostile {
  EncodedStream stream;
  codec::StreamHeader header;
};

// A stream whose level 0 is a real base mesh and whose later levels declare
// growth as fast as the header rules allow (each added vertex may add two
// triangles and a wedge, up to three vertices per existing triangle), up to
// `targetVertices`; every later level is `levelBytes` of noise.
Hostile makeHostile(const EncodedStream& real, uint32_t targetVertices, uint32_t levelBytes) {
  Hostile h;
  Result<codec::StreamHeader> header = codec::readStreamHeader(real.bytes.data(), real.bytes.size());
  if (!header) return h;
  h.header = *header;
  const size_t payload = real.levels[0].bytes - header->headerBytes;
  h.header.levels.resize(1);
  const bool wedges = !h.header.attributes.empty();
  while (h.header.levels.back().vertexCount < targetVertices && h.header.levels.size() < codec::kMaxLevels) {
    const codec::LevelEntry p = h.header.levels.back();
    const uint32_t added = uint32_t(std::min<uint64_t>(3ull * p.triangleCount, targetVertices - p.vertexCount));
    codec::LevelEntry e;
    e.vertexCount = p.vertexCount + added;
    e.triangleCount = p.triangleCount + 2 * added;
    e.wedgeCount = wedges ? p.wedgeCount + 2 * added : e.vertexCount;
    e.byteLength = levelBytes;
    h.header.levels.push_back(e);
  }
  std::vector<uint8_t>& bytes = h.stream.bytes;
  bytes = codec::writeStreamHeader(h.header, payload);
  bytes.insert(bytes.end(), real.bytes.begin() + ptrdiff_t(header->headerBytes), real.bytes.begin() + ptrdiff_t(real.levels[0].bytes));
  uint32_t noise = 12345;
  for (size_t k = 1; k < h.header.levels.size(); ++k)
    for (uint32_t i = 0; i < levelBytes; ++i) {
      noise = noise * 1664525u + 1013904223u;
      bytes.push_back(uint8_t(noise >> 24));
    }
  h.stream.attributes = h.header.attributes;
  for (const codec::LevelEntry& e : h.header.levels) {
    EncodedLevel l;
    l.vertices = e.vertexCount;
    l.triangles = e.triangleCount;
    l.bytes = e.byteLength;
    h.stream.levels.push_back(l);
  }
  return h;
}

constexpr uint32_t kTargetVertices = 400000;
// What a decode may take on the heap beyond its output: the codec's working
// state, about as large again, and the loader's bookkeeping.
constexpr size_t kHeapFactor = 3;
constexpr size_t kSlackBytes = 1 << 20;

void checkHostile(const EncodedStream& real, OutputFormat format = OutputFormat::Float32) {
  const Hostile h = makeHostile(real, kTargetVertices, 256);
  ASSERT_GE(h.header.levels.size(), 3u);
  const size_t last = h.header.levels.size() - 1;
  const size_t declared = declaredOutputBytes(h.header, last);
  ASSERT_GT(declared, size_t(8) << 20) << "the hostile stream must declare a large mesh";
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &h.stream}}).glb();
  ASSERT_LT(glb.size(), size_t(64) << 10) << "a small file";

  CountingAllocator counter;
  LoaderOptions options;
  options.allocator = counter.allocator();
  options.outputFormat = format;
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size(), options);
  ASSERT_TRUE(asset.isOk()) << asset.status().message();

  // decodeTo(last) sizes the output for the last level up front; the noise then fails to decode.
  {
    const HeapWindow window;
    Result<ProgressiveMesh> mesh = asset->createMesh(0);
    ASSERT_TRUE(mesh.isOk());
    Status st = mesh->decodeTo(uint32_t(last));
    ASSERT_FALSE(st.isOk());
    EXPECT_TRUE(st.code() == StatusCode::Corrupt || st.code() == StatusCode::Truncated) << st.message();
    EXPECT_FALSE(st.message().empty());
    ASSERT_GE(mesh->decodedLevels(), 1u) << "the real base mesh decodes";
    ASSERT_LT(mesh->decodedLevels(), mesh->levelCount());
    const MeshView v = mesh->view();
    EXPECT_EQ(v.vertexCount, mesh->level(mesh->decodedLevels() - 1).vertexCount);
    for (size_t i = 0; i < 3 * size_t(v.triangleCount); ++i) ASSERT_LT(v.indices[i], v.vertexCount);
    EXPECT_LE(counter.peak, declared + declaredOutputBytes(h.header, 0)) << "output: the last level's buffers, plus the base's while they move";
    EXPECT_LE(window.peak(), kHeapFactor * declared + kSlackBytes) << "heap peak " << window.peak() << " for " << declared << " declared";
  }
  EXPECT_EQ(counter.live, 0u);

  // decodeNext takes only what the level it decodes declares.
  {
    const HeapWindow window;
    Result<ProgressiveMesh> mesh = asset->createMesh(0);
    ASSERT_TRUE(mesh.isOk());
    ASSERT_TRUE(mesh->decodeNext(asset->levelBytes(0, 0)).isOk());
    Status st = mesh->decodeNext(asset->levelBytes(0, 1));
    ASSERT_FALSE(st.isOk());
    EXPECT_EQ(mesh->decodedLevels(), 1u);
    EXPECT_EQ(mesh->view().vertexCount, mesh->level(0).vertexCount);
    const size_t declaredNext = declaredOutputBytes(h.header, 1);
    EXPECT_LE(window.peak(), kHeapFactor * declaredNext + kSlackBytes)
        << "heap peak " << window.peak() << " for level 1's " << declaredNext << " declared bytes";
  }

  // Limits set to what the engine expects refuse the file before any output exists.
  options.limits.maxVertices = kTargetVertices / 2;
  counter.calls = 0;
  Result<ProgressiveAsset> limited = ProgressiveAsset::fromBytes(glb.data(), glb.size(), options);
  ASSERT_FALSE(limited.isOk());
  EXPECT_EQ(limited.status().code(), StatusCode::LimitExceeded);
  EXPECT_EQ(counter.calls, 0u);
}

TEST(LoaderHostileMemory, FastGrowthWithoutAttributes) { checkHostile(test::encodeTestMesh(test::makeTorus(24, 12))); }
TEST(LoaderHostileMemory, FastGrowthWithAttributes) { checkHostile(test::encodeAttributedMesh(test::makeAttributedTorus(24, 12))); }
TEST(LoaderHostileMemory, FastGrowthWithAttributesQuantizedOutput) {
  checkHostile(test::encodeAttributedMesh(test::makeAttributedTorus(24, 12)), OutputFormat::Quantized);
}

// An honest stream in a GLB, opened, and its last level's declared output bytes.
struct Honest {
  std::vector<uint8_t> glb;
  Result<ProgressiveAsset> asset = Status(StatusCode::Internal, "not opened");
  size_t finalBytes = 0;
};

Honest openHonest(const EncodedStream& s) {
  Honest h;
  h.glb = test::makeTestAsset({{0, &s}}).glb();
  Result<codec::StreamHeader> header = codec::readStreamHeader(s.bytes.data(), s.bytes.size());
  if (!header) return h;
  h.finalBytes = declaredOutputBytes(*header, header->levels.size() - 1);
  h.asset = ProgressiveAsset::fromBytes(h.glb.data(), h.glb.size());
  return h;
}

// An honest stream, for scale: decoding every level stays within the factor
// the hostile checks allow.
TEST(LoaderHostileMemory, HonestStreamStaysWithinTheSameFactor) {
  Honest h = openHonest(test::encodeAttributedMesh(test::makeAttributedTorus(96, 48)));
  ASSERT_TRUE(h.asset.isOk());
  const HeapWindow window;
  Result<ProgressiveMesh> mesh = h.asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk());
  ASSERT_TRUE(mesh->decodeTo(mesh->levelCount() - 1).isOk());
  const size_t declared = h.finalBytes;
  EXPECT_LE(window.peak(), kHeapFactor * declared + kSlackBytes) << "heap peak " << window.peak() << " for " << declared;
  EXPECT_GT(window.peak(), declared) << "the output alone is this big";
}

// The loader's memory target: with the default allocator (the index buffer is
// the decoder's own), the heap peak while decoding every level stays within 3
// times the final mesh as floats and uint32 indices, whether decodeTo sizes
// everything once or decodeNext grows it level by level. No slack here: this
// mesh is large enough that the models and small buffers do not matter.
void expectPeakWithinThreeTimesTheFinalMesh(const EncodedStream& stream) {
  Honest h = openHonest(stream);
  ASSERT_TRUE(h.asset.isOk());
  const size_t final = h.finalBytes;
  for (int streaming = 0; streaming < 2; ++streaming) {
    SCOPED_TRACE(streaming ? "decodeNext" : "decodeTo");
    const HeapWindow window;
    Result<ProgressiveMesh> mesh = h.asset->createMesh(0);
    ASSERT_TRUE(mesh.isOk());
    if (streaming) {
      for (uint32_t k = 0; k < mesh->levelCount(); ++k) ASSERT_TRUE(mesh->decodeNext(h.asset->levelBytes(0, k)).isOk());
    } else {
      ASSERT_TRUE(mesh->decodeTo(mesh->levelCount() - 1).isOk());
    }
    EXPECT_LE(window.peak(), 3 * final) << "heap peak " << window.peak() << " for a final mesh of " << final << " bytes";
    std::printf("[ memory   ] %s: heap peak %.2f x the final mesh\n", streaming ? "decodeNext" : "decodeTo", double(window.peak()) / double(final));
  }
}

// Any heap allocation of opening an asset or of a decode may fail. Each failure
// must come back as a status, never as an exception through the API nor an end
// of the process, whichever allocation it is: allocation n fails, for every n
// up to the count opening and a whole decode make, alone or with every
// allocation after it (the heap is exhausted from there on).
TEST(LoaderHostileMemory, EachFailedAllocationIsAStatusNotAnException) {
  Honest h = openHonest(test::encodeAttributedMesh(test::makeAttributedTorus(12, 8)));
  ASSERT_TRUE(h.asset.isOk());
  for (int mode = 0; mode < 4; ++mode) {
    const bool streaming = mode % 2 == 1, exhausted = mode >= 2;
    SCOPED_TRACE(std::string(streaming ? "decodeNext" : "decodeTo") + (exhausted ? ", heap exhausted" : ", one allocation"));
    // Opens the asset and decodes every level; false when a call reports a failure.
    auto decodeAll = [&]() {
      Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(h.glb.data(), h.glb.size());
      if (!asset) return false;
      Result<ProgressiveMesh> mesh = asset->createMesh(0);
      if (!mesh) return false;
      if (!streaming) return mesh->decodeTo(mesh->levelCount() - 1).isOk();
      for (uint32_t k = 0; k < mesh->levelCount(); ++k)
        if (!mesh->decodeNext(asset->levelBytes(0, k))) return false;
      return true;
    };
    test::gAllocationCount = 0;
    ASSERT_TRUE(decodeAll());
    const size_t allocations = test::gAllocationCount.load();
    ASSERT_GT(allocations, 10u);
    size_t reported = 0;
    for (size_t n = 1; n <= allocations; ++n) {
      test::gAllocationCount = 0;
      test::gFailLater = exhausted;
      test::gFailAllocation = n;
      bool threw = false, ok = false;
      try {
        ok = decodeAll();
      } catch (...) {
        threw = true;
      }
      test::gFailAllocation = 0;
      test::gFailLater = false;
      ASSERT_FALSE(threw) << "an exception left the loader when allocation " << n << " of " << allocations << " failed";
      reported += ok ? 0 : 1;
    }
    EXPECT_GT(reported, allocations / 2) << "most failed allocations must be reported";
  }
}

TEST(LoaderHostileMemory, HonestPeakIsAtMostThreeTimesTheFinalMesh) {
  expectPeakWithinThreeTimesTheFinalMesh(test::encodeTestMesh(test::makeTorus(200, 100)));
}

// The same with a subdivision level followed by general ones, whose twins it links.
TEST(LoaderHostileMemory, HonestPeakWithASubdivisionLevelIsAtMostThreeTimesTheFinalMesh) {
  const EncodedStream s = test::encodeTestMesh(test::makeFlippedSubdivision(5, 40));
  ASSERT_TRUE(std::any_of(s.levels.begin(), s.levels.end(), [](const EncodedLevel& l) { return l.subdivision; }));
  ASSERT_FALSE(s.levels.back().subdivision);
  expectPeakWithinThreeTimesTheFinalMesh(s);
}

// And with a subdivision level last, after general levels' buffers.
TEST(LoaderHostileMemory, HonestPeakWithASubdivisionLevelLastIsAtMostThreeTimesTheFinalMesh) {
  const EncodedStream s = test::encodeTestMesh(test::makeSubdividedIcosahedron(5));
  ASSERT_TRUE(s.levels.back().subdivision);
  expectPeakWithinThreeTimesTheFinalMesh(s);
}

// decodeNext level by level: the output buffers grow by half at a time, not
// once per level, and never past the last level's declared size.
TEST(LoaderHostileMemory, DecodeNextGrowsGeometricallyUpToTheDeclaredSize) {
  const EncodedStream s = test::encodeAttributedMesh(test::makeAttributedTorus(96, 48));
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s}}).glb();
  Result<codec::StreamHeader> header = codec::readStreamHeader(s.bytes.data(), s.bytes.size());
  ASSERT_TRUE(header.isOk());
  const size_t levels = header->levels.size(), buffers = 2 + header->attributes.size();  // positions, indices, attributes
  ASSERT_GE(levels, 8u);
  CountingAllocator counter;
  LoaderOptions options;
  options.allocator = counter.allocator();
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size(), options);
  ASSERT_TRUE(asset.isOk());
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk());
  for (uint32_t k = 0; k < levels; ++k) {
    ASSERT_TRUE(mesh->decodeNext(asset->levelBytes(0, k)).isOk());
    EXPECT_LE(counter.live, declaredOutputBytes(*header, levels - 1)) << "level " << k;
    EXPECT_LE(counter.live, declaredOutputBytes(*header, k) * 3 / 2 + 64) << "level " << k;
    EXPECT_GE(mesh->memoryBytes(), counter.live) << "memoryBytes counts capacity";
  }
  // Growing by half at least, a buffer is allocated at most log1.5(last / base) + 1
  // times; growing exactly, once per level.
  const double growth = std::max(double(header->levels.back().wedgeCount) / header->levels[0].wedgeCount,
                                 double(header->levels.back().triangleCount) / header->levels[0].triangleCount);
  const size_t perBuffer = size_t(std::ceil(std::log(growth) / std::log(1.5))) + 1;
  EXPECT_LE(counter.calls, buffers * perBuffer) << counter.calls << " allocations for " << levels << " levels";
  EXPECT_LT(counter.calls, buffers * levels) << counter.calls << " allocations for " << levels << " levels";
  EXPECT_EQ(counter.live, declaredOutputBytes(*header, levels - 1)) << "the last level fills the declared size exactly";
}

// The glTF JSON is never held as a whole tree: megabytes of values the loader
// does not read, flat or deeply nested, at the top, in the extension object or
// in a level's bufferView, cost it its own copy of the file plus the parser's
// token buffer (nlohmann's lexer keeps the brackets between two strings or
// numbers, up to twice the text): at most three times the file. A parsed
// nlohmann::json tree of the same text took 20 to 40 times its size.
TEST(LoaderHostileMemory, JsonTheLoaderDoesNotReadCostsNoTree) {
  const EncodedStream s = test::encodeTestMesh(test::makeSphere(12, 16));
  const test::TestAsset asset = test::makeTestAsset({{0, &s}});
  const std::string text = asset.json.dump();
  const size_t n = 400000;
  std::string flat = "[";
  for (size_t i = 0; i < n; ++i) flat += "[],";
  flat += "{}]";
  const std::string junk = "\"extras\":{\"flat\":" + flat + ",\"deep\":" + std::string(n, '[') + std::string(n, ']') + "},";
  const std::string extension = std::string("\"") + kExtensionName + "\":{";
  for (const std::string& after : {std::string("{"), extension, std::string("\"bufferViews\":[{")}) {
    SCOPED_TRACE(after);
    std::string edited = text;
    const size_t at = edited.find(after);
    ASSERT_NE(at, std::string::npos);
    edited.insert(at + after.size(), junk);
    const std::vector<uint8_t> glb = asset.glbWithJsonText(edited);
    HeapWindow window;
    {
      Result<ProgressiveAsset> opened = ProgressiveAsset::fromBytes(glb.data(), glb.size());
      ASSERT_TRUE(opened.isOk()) << opened.status().message();
      ASSERT_EQ(opened->primitives().size(), 1u);
      EXPECT_EQ(opened->primitives()[0].levels.size(), s.levels.size());
      Result<ProgressiveMesh> mesh = opened->createMesh(0);
      ASSERT_TRUE(mesh.isOk()) << mesh.status().message();
      const Status decoded = mesh->decodeTo(uint32_t(s.levels.size() - 1));
      ASSERT_TRUE(decoded.isOk()) << decoded.message();
      EXPECT_EQ(mesh->view().triangleCount, s.levels.back().triangles);
    }
    EXPECT_LT(window.peak(), 3 * glb.size() + (1u << 20)) << "for a " << glb.size() << "-byte file";
  }
}

}  // namespace
}  // namespace pwmesh
