#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "pwmesh/bare_mesh.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/encoder.h"
#include "pwmesh/lossless_check.h"
#include "pwmesh/position_quantizer.h"
#include "pwmesh/scene_reader.h"
#include "attribute_inputs.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

using test::TestMesh;

GridMesh sourceOnGrid(const TestMesh& m, const EncodedStream& s) {
  GridMesh g;
  g.positions = quantizePositions(m.positions.data(), m.vertexCount(), s.grid);
  g.triangles = m.indices;
  return g;
}

GridMesh decodedMesh(const codec::StreamDecoder& d) { return {d.mesh().positions, d.mesh().triangles}; }

// Checks a level: indices in range and no edge shared by more than two triangles
// unless the source already had such edges.
void expectValidLevel(const codec::MeshState& m, bool sourceIsManifold) {
  for (uint32_t v : m.triangles) ASSERT_LT(v, m.vertexCount());
  if (!sourceIsManifold) return;
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t f = 0; f < m.triangles.size(); f += 3)
    for (int k = 0; k < 3; ++k) ++directed[{m.triangles[f + k], m.triangles[f + (k + 1) % 3]}];
  for (const auto& [edge, count] : directed) EXPECT_EQ(count, 1) << "directed edge used twice";
}

// The twins a refinement keeps up to date (released after the final level):
// each pairs two half-edges that run between the same vertices in opposite
// directions, and they are what the base mesh's rule gives (spec A.7.2).
void expectConsistentTwins(const codec::MeshState& m) {
  if (m.twins.empty()) return;
  codec::MeshState rebuilt;
  rebuilt.triangles = m.triangles;
  codec::buildTwins(rebuilt);
  EXPECT_EQ(rebuilt.twins, m.twins) << "the twins differ from what the rule gives for these triangles";
  ASSERT_EQ(m.twins.size(), m.triangles.size());
  for (uint32_t h = 0; h < m.twins.size(); ++h) {
    const int32_t t = m.twins[h];
    if (t < 0) continue;
    ASSERT_LT(static_cast<size_t>(t), m.twins.size());
    EXPECT_EQ(m.twins[static_cast<uint32_t>(t)], static_cast<int32_t>(h));
    EXPECT_EQ(m.from(h), m.to(static_cast<uint32_t>(t)));
    EXPECT_EQ(m.to(h), m.from(static_cast<uint32_t>(t)));
  }
}

void roundTrip(const TestMesh& mesh, const EncodeOptions& options, bool manifold, const char* name) {
  SCOPED_TRACE(name);
  Result<EncodedStream> encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount(), options);
  ASSERT_TRUE(encoded.isOk()) << encoded.status().message();
  const EncodedStream& s = *encoded;
  ASSERT_GE(s.levels.size(), 1u);
  EXPECT_EQ(s.levels.back().vertices, mesh.vertexCount());

  codec::StreamDecoder decoder;
  ASSERT_TRUE(decoder.decodeBase(s.bytes.data(), s.bytes.size()).isOk());
  expectValidLevel(decoder.mesh(), manifold);
  for (uint32_t level = 1; level < decoder.levelCount(); ++level) {
    const uint64_t offset = decoder.levelOffset(level);
    Status st = decoder.decodeNext(s.bytes.data() + offset, s.bytes.size() - offset);
    ASSERT_TRUE(st.isOk()) << st.message();
    EXPECT_EQ(decoder.mesh().vertexCount(), s.levels[level].vertices);
    EXPECT_EQ(decoder.mesh().triangleCount(), s.levels[level].triangles);
    expectValidLevel(decoder.mesh(), manifold);
    if (level + 1 < decoder.levelCount()) expectConsistentTwins(decoder.mesh());
    else EXPECT_TRUE(decoder.mesh().twins.empty()) << "twins are released after the final level";
  }
  Status same = checkSameOnGrid(sourceOnGrid(mesh, s), decodedMesh(decoder));
  EXPECT_TRUE(same.isOk()) << same.message();
}

// An open grid, a torus, a sphere, several components and a non-manifold book.
void roundTripGeneratedMeshes(const EncodeOptions& options) {
  roundTrip(test::makeGrid(24), options, true, "open grid");
  roundTrip(test::makeTorus(40, 24), options, true, "torus");
  roundTrip(test::makeSphere(20, 32), options, true, "sphere");
  TestMesh several = test::makeTorus(20, 12);
  several.append(test::makeGrid(10));
  several.append(test::makeSphere(8, 12));
  roundTrip(several, options, true, "several components");
  roundTrip(test::makeNonManifoldBook(3, 8), options, false, "non-manifold book");
}

TEST(ProgressiveCodec, LosslessOnGeneratedMeshes) { roundTripGeneratedMeshes({}); }

// Squared edge lengths (the contexts) pass 2^32 from Q = 16: every grid size must decode exactly.
TEST(ProgressiveCodec, LosslessFromCoarseToFineGrids) {
  for (int q : {8, 15, 16, 20}) {
    EncodeOptions options;
    options.quantBits = q;
    roundTrip(test::makeTorus(40, 24), options, true, ("torus at Q=" + std::to_string(q)).c_str());
  }
}

TEST(ProgressiveCodec, SimplifiesIntoSeveralLevels) {
  TestMesh torus = test::makeTorus(64, 32);
  auto s = encodeMesh(torus.positions.data(), torus.vertexCount(), torus.indices.data(), torus.triangleCount());
  ASSERT_TRUE(s.isOk());
  EXPECT_GE(s->levels.size(), 5u);
  EXPECT_LT(s->levels.front().vertices, torus.vertexCount() / 8);
}

TEST(ProgressiveCodec, WgcStaysLossless) {
  EncodeOptions options;
  options.wgc = true;
  roundTrip(test::makeTorus(40, 24), options, true, "torus wgc");
  roundTrip(test::makeGrid(20), options, true, "grid wgc");
}

// A 1:4 subdivision is undone first, all of the last split's vertices in one
// subdivision level: the stream is smaller than the general analysis's, and
// still lossless and deterministic.
TEST(ProgressiveCodec, UndoesASubdivisionFirst) {
  uint32_t firstAdded = 0;
  const TestMesh m = test::makeSubdividedIcosahedron(4, &firstAdded);
  EncodeOptions options;
  roundTrip(m, options, true, "subdivided icosahedron");
  auto aware = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  auto again = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  options.subdivisionAware = false;
  auto general = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  ASSERT_TRUE(aware.isOk() && again.isOk() && general.isOk());
  const uint32_t added = m.vertexCount() - firstAdded;
  EXPECT_EQ(aware->subdivisionMidpoints, added);
  EXPECT_EQ(general->subdivisionMidpoints, 0u);
  EXPECT_LT(aware->bytes.size(), general->bytes.size());
  EXPECT_EQ(aware->bytes, again->bytes);
  // The finest level is the subdivision level, and the only one.
  ASSERT_GE(aware->levels.size(), 2u);
  EXPECT_TRUE(aware->levels.back().subdivision);
  EXPECT_EQ(aware->levels.back().vertices - aware->levels[aware->levels.size() - 2].vertices, added);
  for (size_t i = 0; i + 1 < aware->levels.size(); ++i) EXPECT_FALSE(aware->levels[i].subdivision) << "level " << i;
  for (const EncodedLevel& l : general->levels) EXPECT_FALSE(l.subdivision);
}

// Two triangles on the same three corners (a two-sided face, here a closed
// pillow of its own) beside a subdivision: they stay coarse triangles of their
// own through the subdivision level, and none is lost.
TEST(ProgressiveCodec, SubdivisionKeepsATwoSidedFace) {
  TestMesh m = test::makeSubdividedIcosahedron(3);
  TestMesh pillow;
  pillow.positions = {2.0f, 0.0f, 0.0f, 2.5f, 0.0f, 0.0f, 2.2f, 0.4f, 0.0f};
  pillow.indices = {0, 1, 2, 1, 0, 2};
  m.append(pillow);
  roundTrip(m, {}, true, "subdivision and a pillow");
  auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount());
  ASSERT_TRUE(s.isOk());
  EXPECT_TRUE(std::any_of(s->levels.begin(), s->levels.end(), [](const EncodedLevel& l) { return l.subdivision; }));
  EXPECT_EQ(s->levels.back().triangles, m.triangleCount());
}

// Where flipped edges break the pattern, general passes take the misfits out
// first; the subdivision level takes the rest, and every level stays valid.
TEST(ProgressiveCodec, SubdivisionWithMisfitsStaysLossless) {
  const TestMesh m = test::makeFlippedSubdivision(4, 12);
  EncodeOptions options;
  roundTrip(m, options, true, "flipped subdivision");
  auto aware = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  options.subdivisionAware = false;
  auto general = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  ASSERT_TRUE(aware.isOk() && general.isOk());
  const auto subdivisionLevels =
      std::count_if(aware->levels.begin(), aware->levels.end(), [](const EncodedLevel& l) { return l.subdivision; });
  EXPECT_EQ(subdivisionLevels, 1);
  ASSERT_GE(aware->levels.size(), 3u);
  EXPECT_FALSE(aware->levels.back().subdivision) << "the misfits' passes are the finest levels";
  EXPECT_LT(aware->bytes.size(), general->bytes.size());

  // Lifted: the subdivision level, coarser than the misfits', lifts too.
  options.subdivisionAware = true;
  options.lifting = true;
  roundTrip(m, options, true, "lifted flipped subdivision");
  auto lifted = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  ASSERT_TRUE(lifted.isOk());
  EXPECT_TRUE(lifted->lifted);
  const auto liftedSubdivision = std::find_if(lifted->levels.begin(), lifted->levels.end(), [](const EncodedLevel& l) { return l.subdivision; });
  ASSERT_NE(liftedSubdivision, lifted->levels.end());
  EXPECT_GT(liftedSubdivision->liftingWeight, 0) << "the subdivision level no longer lifts";
}

// The subdivision's passes are kept only when they give the smaller stream;
// meshes whose interior vertices all have valence 6 (no coarse vertex to
// start from) or that have no interior get the general analysis alone. A UV
// sphere is, topologically, a subdivision from its poles.
TEST(ProgressiveCodec, SubdivisionPassesNeverCostBytes) {
  struct Case {
    const char* name;
    TestMesh mesh;
    bool mayHaveOne;
  };
  const Case cases[] = {{"torus", test::makeTorus(40, 24), false},
                        {"grid", test::makeGrid(24), false},
                        {"book", test::makeNonManifoldBook(3, 8), false},
                        {"uv sphere", test::makeSphere(20, 32), true},
                        {"icosahedron", test::makeSubdividedIcosahedron(3), true}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const TestMesh& m = c.mesh;
    EncodeOptions options;
    auto aware = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
    options.subdivisionAware = false;
    auto general = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
    ASSERT_TRUE(aware.isOk() && general.isOk());
    if (!c.mayHaveOne) {
      EXPECT_EQ(aware->subdivisionMidpoints, 0u);
    }
    if (aware->subdivisionMidpoints == 0) {
      EXPECT_EQ(aware->bytes, general->bytes);
    } else {
      EXPECT_LT(aware->bytes.size(), general->bytes.size());
    }
  }
}

TEST(ProgressiveCodec, IsolatedAndDegenerate) {
  TestMesh m = test::makeGrid(12);
  m.positions.insert(m.positions.end(), {5, 5, 5, 6, 6, 6});  // two isolated vertices
  m.indices.insert(m.indices.end(), {0, 0, 1});                // a degenerate triangle
  auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount());
  ASSERT_TRUE(s.isOk());
  EXPECT_EQ(s->droppedDegenerateTriangles, 1u);
  codec::StreamDecoder d;
  ASSERT_TRUE(d.decodeStream(s->bytes.data(), s->bytes.size()).isOk());
  Status same = checkSameOnGrid(sourceOnGrid(m, *s), decodedMesh(d));
  EXPECT_TRUE(same.isOk()) << same.message();
}

TEST(ProgressiveCodec, AdaptivePrecisionStaysWithinItsBound) {
  TestMesh m = test::makeTorus(48, 24);
  EncodeOptions options;
  options.adaptive = true;
  auto adaptive = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  auto uniform = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount());
  ASSERT_TRUE(adaptive.isOk() && uniform.isOk());
  EXPECT_GT(adaptive->maxErrorGridUnits, 0.0);
  EXPECT_LT(adaptive->bytes.size(), uniform->bytes.size());
  codec::StreamDecoder d;
  ASSERT_TRUE(d.decodeStream(adaptive->bytes.data(), adaptive->bytes.size()).isOk());
  ASSERT_TRUE(d.mesh().adaptive);
  double maxError = 0;
  Status within = checkWithinPrecision(sourceOnGrid(m, *adaptive), decodedMesh(d), d.mesh().precisionShift, maxError);
  EXPECT_TRUE(within.isOk()) << within.message();
  EXPECT_LE(maxError, adaptive->maxErrorGridUnits);
  // The uniform stream is not within an adaptive check's bound by accident: it is exact.
  EXPECT_FALSE(checkSameOnGrid(sourceOnGrid(m, *adaptive), decodedMesh(d)).isOk());
}

// Neighbours from each vertex's own level: the sparse coarse levels get fewer
// bits than any vertex does with neighbours from the final mesh, and the
// check still finds every vertex within its bound, though a coarse cell may
// now hold the sources of finer vertices too (spot has such cells).
TEST(ProgressiveCodec, AdaptiveNeighboursFromEachLevelStayWithinTheirBound) {
  Result<Scene> scene = readScene(test::sourceDir() + "/samples/spot.obj");
  ASSERT_TRUE(scene.isOk()) << scene.status().message();
  const BareMesh bare = bareMeshOf(scene->primitives[0]);
  TestMesh m;
  m.positions = bare.positions;
  m.indices = bare.triangles;
  EncodeOptions options;
  options.adaptive = true;
  auto final = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  options.neighbours = EncodeOptions::Neighbours::OwnLevel;
  auto own = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  ASSERT_TRUE(final.isOk() && own.isOk());
  const uint8_t finalMax = *std::max_element(final->precisionShifts.begin(), final->precisionShifts.end());
  const uint8_t ownMax = *std::max_element(own->precisionShifts.begin(), own->precisionShifts.end());
  EXPECT_GT(ownMax, finalMax);
  codec::StreamDecoder d;
  ASSERT_TRUE(d.decodeStream(own->bytes.data(), own->bytes.size()).isOk());
  EXPECT_EQ(d.mesh().precisionShift, own->precisionShifts);
  double maxError = 0;
  Status within = checkWithinPrecision(sourceOnGrid(m, *own), decodedMesh(d), d.mesh().precisionShift, maxError);
  EXPECT_TRUE(within.isOk()) << within.message();
  EXPECT_LE(maxError, own->maxErrorGridUnits);
  EXPECT_GT(maxError, final->maxErrorGridUnits);
}

TEST(ProgressiveCodec, Deterministic) {
  TestMesh m = test::makeSphere(24, 40);
  auto a = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount());
  auto b = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount());
  ASSERT_TRUE(a.isOk() && b.isOk());
  EXPECT_EQ(a->bytes, b->bytes);
}

// A general stream, and one with a subdivision level.
TEST(ProgressiveCodec, TruncatedStreamsFailCleanly) {
  for (const TestMesh& m : {test::makeTorus(24, 16), test::makeFlippedSubdivision(3, 4)}) {
    auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount());
    ASSERT_TRUE(s.isOk());
    const std::vector<uint8_t>& bytes = s->bytes;
    for (size_t n = 0; n < bytes.size(); ++n) {
      codec::StreamDecoder d;
      Status st = d.decodeStream(bytes.data(), n);
      ASSERT_FALSE(st.isOk()) << "prefix of " << n << " bytes decoded completely";
      // Whatever was decoded is a valid mesh.
      for (uint32_t v : d.mesh().triangles) ASSERT_LT(v, d.mesh().vertexCount());
    }
  }
}

// The lifting update step (bitstream 6, kFlagLifting) on every generated mesh:
// lossless at the last level, valid at every level, and deterministic.
TEST(ProgressiveCodec, LiftingStaysLossless) {
  EncodeOptions options;
  options.lifting = true;
  roundTripGeneratedMeshes(options);
  for (int q : {6, 16, 20}) {
    options.quantBits = q;
    roundTrip(test::makeTorus(40, 24), options, true, ("lifted torus at Q=" + std::to_string(q)).c_str());
  }
  const TestMesh sphere = test::makeSphere(20, 32);
  options.quantBits = 12;
  auto a = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), options);
  auto b = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), options);
  ASSERT_TRUE(a.isOk() && b.isOk());
  EXPECT_TRUE(a->lifted) << "a smooth sphere should lift";
  EXPECT_EQ(a->bytes, b->bytes);
  EXPECT_EQ(a->bytes[7] & codec::kFlagLifting, codec::kFlagLifting);
}

// Lossless with lifting on real meshes too, when the shared models are here.
TEST(ProgressiveCodec, LiftedSharedModelsStayLossless) {
  int checked = 0;
  for (const char* name : {"fandisk.obj", "horse.off", "cow.obj", "venus_body.off", "mannequin.off"}) {
    const std::string path = test::sharedModel(name);
    if (path.empty()) continue;
    SCOPED_TRACE(name);
    Result<Scene> scene = readScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    const BareMesh mesh = bareMeshOf(scene->primitives[0]);
    EncodeOptions options;
    options.lifting = true;
    auto s = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), options);
    ASSERT_TRUE(s.isOk()) << s.status().message();
    EXPECT_TRUE(s->lifted);
    codec::StreamDecoder decoder;
    ASSERT_TRUE(decoder.decodeStream(s->bytes.data(), s->bytes.size()).isOk());
    GridMesh source{quantizePositions(mesh.positions.data(), mesh.vertexCount(), s->grid), mesh.triangles};
    const Status same = checkSameOnGrid(source, decodedMesh(decoder));
    EXPECT_TRUE(same.isOk()) << same.message();
    ++checked;
  }
  if (checked == 0) GTEST_SKIP() << "no shared model found";
}

TEST(ProgressiveCodec, LiftingNeedsUniformPrecision) {
  const TestMesh sphere = test::makeSphere(8, 12);
  EncodeOptions options;
  options.lifting = true;
  options.adaptive = true;
  auto s = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), options);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.status().code(), StatusCode::InvalidArgument);
}

// Finite positions whose extent overflows a float, or is so small that grid
// units per mesh unit overflow, are refused instead of quantized through inf
// (undefined float-to-int; found by tests/fuzz/mesh_reader_fuzzer).
TEST(ProgressiveCodec, PositionsAGridCannotHoldAreRefused) {
  const TestMesh sphere = test::makeSphere(8, 12);  // a unit sphere: encodes
  ASSERT_TRUE(encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount()).isOk());
  for (float scale : {3e38f, 1e-40f}) {  // extent 6e38 (inf as a float); 2e-40 (4095 / extent overflows)
    std::vector<float> positions = sphere.positions;
    for (float& x : positions) x *= scale;
    auto s = encodeMesh(positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount());
    ASSERT_FALSE(s.isOk()) << scale;
    EXPECT_EQ(s.status().code(), StatusCode::InvalidArgument);
    EXPECT_NE(s.status().message().find("cannot quantize"), std::string::npos) << s.status().message();
  }
}

// A direction coded octahedrally needs x, y, z: a NORMAL of two components is
// refused, not read past its values (found by tests/fuzz/mesh_reader_fuzzer).
TEST(ProgressiveCodec, AnOctahedralAttributeOfTwoComponentsIsRefused) {
  const TestMesh sphere = test::makeSphere(8, 12);
  const std::vector<float> normals(2 * size_t(sphere.vertexCount()), 0.5f);
  auto s = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), {},
                      {test::normalInput(normals.data(), 2)});
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(s.status().message().find("a direction needs 3 or 4"), std::string::npos) << s.status().message();
}

// The same for a quantized attribute whose values span more than a float holds.
TEST(ProgressiveCodec, AnAttributeRangeTooWideToQuantizeIsRefused) {
  const TestMesh sphere = test::makeSphere(8, 12);
  std::vector<float> uvs(2 * size_t(sphere.vertexCount()), 0.0f);
  uvs[0] = -3e38f;
  uvs[2] = 3e38f;
  auto s = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), {},
                      {test::texcoordInput(uvs.data())});
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(s.status().message().find("cannot be quantized"), std::string::npos) << s.status().message();
}

// A lifted level that fails (bad bytes) after moving its coarse vertices back
// must put them where they were: the mesh of the last good level stays intact.
TEST(ProgressiveCodec, FailedLiftedLevelLeavesTheMeshAlone) {
  const TestMesh sphere = test::makeSphere(20, 32);
  EncodeOptions options;
  options.lifting = true;
  auto s = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), options);
  ASSERT_TRUE(s.isOk() && s->lifted);
  const std::vector<uint8_t>& bytes = s->bytes;
  codec::StreamDecoder probe;
  ASSERT_TRUE(probe.decodeBase(bytes.data(), bytes.size()).isOk());
  const uint32_t levels = probe.levelCount();
  uint32_t seed = 777;
  int failures = 0;
  for (uint32_t level = 2; level < levels; ++level) {
    for (int trial = 0; trial < 40; ++trial) {
      codec::StreamDecoder d;
      ASSERT_TRUE(d.decodeStream(bytes.data(), bytes.size(), level - 1).isOk());
      const codec::MeshState before = d.mesh();
      const uint64_t offset = d.levelOffset(level);
      const size_t length = s->levels[level].bytes;
      std::vector<uint8_t> bad(bytes.begin() + std::ptrdiff_t(offset), bytes.begin() + std::ptrdiff_t(offset + length));
      seed = seed * 1664525u + 1013904223u;
      bad[seed % bad.size()] ^= static_cast<uint8_t>(1u << (seed >> 29));
      if (d.decodeNext(bad.data(), bad.size()).isOk()) continue;
      ++failures;
      EXPECT_EQ(d.mesh().positions, before.positions) << "level " << level;
      EXPECT_EQ(d.mesh().triangles, before.triangles) << "level " << level;
      EXPECT_EQ(d.mesh().twins, before.twins) << "level " << level;
    }
  }
  EXPECT_GT(failures, 0);
}

TEST(ProgressiveCodec, TruncatedLiftedStreamsFailCleanly) {
  TestMesh m = test::makeSphere(16, 24);
  EncodeOptions options;
  options.lifting = true;
  auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), options);
  ASSERT_TRUE(s.isOk() && s->lifted);
  for (size_t n = 0; n < s->bytes.size(); ++n) {
    codec::StreamDecoder d;
    ASSERT_FALSE(d.decodeStream(s->bytes.data(), n).isOk()) << "prefix of " << n << " bytes decoded completely";
    for (uint32_t v : d.mesh().triangles) ASSERT_LT(v, d.mesh().vertexCount());
  }
}

TEST(ProgressiveCodec, CorruptBytesNeverCrash) {
  // A general stream, one that ends with a subdivision level, and one with general levels after it.
  for (const TestMesh& m : {test::makeTorus(24, 16), test::makeSubdividedIcosahedron(3), test::makeFlippedSubdivision(3, 4)}) {
    auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount());
    ASSERT_TRUE(s.isOk());
    uint32_t seed = 12345;
    int failures = 0;
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<uint8_t> bytes = s->bytes;
      seed = seed * 1664525u + 1013904223u;
      const size_t at = codec::kHeaderFixedBytes + seed % (bytes.size() - codec::kHeaderFixedBytes);
      bytes[at] ^= static_cast<uint8_t>(1u << (seed >> 29));
      codec::StreamDecoder d;
      if (!d.decodeStream(bytes.data(), bytes.size()).isOk()) ++failures;
      for (uint32_t v : d.mesh().triangles) ASSERT_LT(v, d.mesh().vertexCount());
    }
    EXPECT_GT(failures, 0);
  }
}

// A subdivision level that fails (bad bytes) leaves the mesh of the last good
// level as it was.
TEST(ProgressiveCodec, FailedSubdivisionLevelLeavesTheMeshAlone) {
  const TestMesh m = test::makeSubdividedIcosahedron(3);
  auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount());
  ASSERT_TRUE(s.isOk());
  ASSERT_TRUE(s->levels.back().subdivision);
  const uint32_t level = static_cast<uint32_t>(s->levels.size() - 1);
  uint32_t seed = 99;
  int failures = 0;
  for (int trial = 0; trial < 200; ++trial) {
    codec::StreamDecoder d;
    ASSERT_TRUE(d.decodeStream(s->bytes.data(), s->bytes.size(), level - 1).isOk());
    const codec::MeshState before = d.mesh();
    const uint64_t offset = d.levelOffset(level);
    std::vector<uint8_t> bad(s->bytes.begin() + std::ptrdiff_t(offset), s->bytes.end());
    seed = seed * 1664525u + 1013904223u;
    bad[seed % bad.size()] ^= static_cast<uint8_t>(1u << (seed >> 29));
    if (d.decodeNext(bad.data(), bad.size()).isOk()) continue;
    ++failures;
    EXPECT_EQ(d.mesh().positions, before.positions);
    EXPECT_EQ(d.mesh().triangles, before.triangles);
    EXPECT_EQ(d.mesh().twins, before.twins);
    // The good bytes still decode the level.
    EXPECT_TRUE(d.decodeNext(s->bytes.data() + offset, s->bytes.size() - offset).isOk());
  }
  EXPECT_GT(failures, 0);
}

}  // namespace
}  // namespace pwmesh
