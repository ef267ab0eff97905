// Golden streams: the bitstream is frozen. Encoding the same generated meshes
// must give these exact bytes, and the frozen bytes must decode to the meshes.
// After an intended format change, bump the version in format.h, then
// regenerate with PWMESH_UPDATE_GOLDEN=1 and review the diff.
#include <gtest/gtest.h>

#include <cstdlib>

#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/encoder.h"
#include "pwmesh/lossless_check.h"
#include "pwmesh/position_quantizer.h"
#include "attribute_inputs.h"
#include "byte_files.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

std::string goldenPath(const std::string& name) { return test::sourceDir() + "/tests/golden/v11/" + name; }
// Streams of the same format that an earlier encoder wrote (its choices, not
// the format, changed): they must still decode to the same meshes.
std::string earlierEncoderPath(const std::string& name) { return test::sourceDir() + "/tests/golden/v11/earlier-encoder/" + name; }

// The frozen stream at `path` decodes, at this major version, to `mesh` on its grid.
void expectDecodesTo(const std::string& path, const test::TestMesh& mesh) {
  SCOPED_TRACE(path);
  const std::vector<uint8_t> stream = test::readBytes(path);
  ASSERT_FALSE(stream.empty()) << "missing golden file";
  codec::StreamDecoder decoder;
  ASSERT_TRUE(decoder.decodeStream(stream.data(), stream.size()).isOk());
  EXPECT_EQ(decoder.header().versionMajor, codec::kVersionMajor);
  GridMesh source{quantizePositions(mesh.positions.data(), mesh.vertexCount(), decoder.header().grid), mesh.indices};
  Status same = checkSameOnGrid(source, {decoder.mesh().positions, decoder.mesh().triangles});
  EXPECT_TRUE(same.isOk()) << same.message();
}

// `lifted`, when given, says whether the encoder lifted the stream.
void checkGolden(const std::string& name, const test::TestMesh& mesh, const EncodeOptions& options,
                 const std::vector<AttributeInput>& attributes = {}, bool* lifted = nullptr) {
  SCOPED_TRACE(name);
  auto encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount(), options, attributes);
  ASSERT_TRUE(encoded.isOk()) << encoded.status().message();
  if (lifted) *lifted = encoded->lifted;
  if (std::getenv("PWMESH_UPDATE_GOLDEN")) {
    ASSERT_TRUE(test::writeBytes(goldenPath(name), encoded->bytes));
  }
  const std::vector<uint8_t> golden = test::readBytes(goldenPath(name));
  ASSERT_FALSE(golden.empty()) << "missing golden file " << goldenPath(name);
  EXPECT_EQ(encoded->bytes, golden) << "the encoder no longer writes the frozen bitstream";
  expectDecodesTo(goldenPath(name), mesh);
}

TEST(GoldenStream, UniformTorus) { checkGolden("torus_q12.pwm", test::makeTorus(24, 12), {}); }

// A 1:4 subdivision, which the encoder undoes at once with a subdivision
// level (subdivision_level.h): the other kind of level.
TEST(GoldenStream, SubdividedIcosahedron) {
  const test::TestMesh mesh = test::makeSubdividedIcosahedron(3);
  auto encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount());
  ASSERT_TRUE(encoded.isOk());
  EXPECT_GT(encoded->subdivisionMidpoints, 0u) << "the stream no longer comes from the subdivision level";
  checkGolden("icosahedron_subdivided_q12.pwm", mesh, {});
}

// The attribute models have their own starting guess: a texture coordinate
// freezes it too. A planar projection has no seam, so every vertex is one wedge.
std::vector<float> planarTexcoords(const test::TestMesh& mesh) {
  std::vector<float> uvs;
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v)
    for (int k = 0; k < 2; ++k) uvs.push_back((mesh.positions[3 * size_t(v) + size_t(k)] + 1.35f) / 2.7f);
  return uvs;
}

TEST(GoldenStream, TorusWithTexcoords) {
  const test::TestMesh torus = test::makeTorus(24, 12);
  const std::vector<float> uvs = planarTexcoords(torus);
  checkGolden("torus_texcoord_q12.pwm", torus, {}, {test::texcoordInput(uvs.data())});
}

// A subdivision level through the wedge path.
TEST(GoldenStream, SubdividedIcosahedronWithTexcoords) {
  const test::TestMesh mesh = test::makeSubdividedIcosahedron(3);
  const std::vector<float> uvs = planarTexcoords(mesh);
  checkGolden("icosahedron_subdivided_texcoord_q12.pwm", mesh, {}, {test::texcoordInput(uvs.data())});
  auto encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount(), {}, {test::texcoordInput(uvs.data())});
  ASSERT_TRUE(encoded.isOk());
  EXPECT_TRUE(encoded->levels.back().subdivision) << "the stream no longer ends with a subdivision level";
}

// The lifting update step (kFlagLifting): a smooth sphere, whose coarse levels
// lift, and the textured torus, through the wedge path.
TEST(GoldenStream, LiftedSphere) {
  EncodeOptions options;
  options.lifting = true;
  options.subdivisionAware = false;
  bool lifted = false;
  checkGolden("sphere_lifted_q12.pwm", test::makeSphere(16, 24), options, {}, &lifted);
  EXPECT_TRUE(lifted) << "no level of the sphere lifts any more";
}

TEST(GoldenStream, LiftedTorusWithTexcoords) {
  EncodeOptions options;
  options.lifting = true;
  const test::TestMesh torus = test::makeTorus(24, 12);
  const std::vector<float> uvs = planarTexcoords(torus);
  bool lifted = false;
  checkGolden("torus_texcoord_lifted_q12.pwm", torus, options, {test::texcoordInput(uvs.data())}, &lifted);
  EXPECT_TRUE(lifted) << "no level of the torus lifts any more";
}

TEST(GoldenStream, OpenGridWgcQ10) {
  EncodeOptions options;
  options.quantBits = 10;
  options.wgc = true;
  checkGolden("grid_q10_wgc.pwm", test::makeGrid(16), options);
}

TEST(GoldenStream, AdaptiveSphere) {
  EncodeOptions options;
  options.adaptive = true;
  // The encoder would now undo this sphere as a 1:4 subdivision from its
  // poles; the frozen stream is the general analysis's, which is just as valid.
  options.subdivisionAware = false;
  const test::TestMesh sphere = test::makeSphere(16, 24);
  auto encoded = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), options);
  ASSERT_TRUE(encoded.isOk());
  if (std::getenv("PWMESH_UPDATE_GOLDEN")) {
    ASSERT_TRUE(test::writeBytes(goldenPath("sphere_adaptive.pwm"), encoded->bytes));
  }
  EXPECT_EQ(encoded->bytes, test::readBytes(goldenPath("sphere_adaptive.pwm")));
}

// Streams of earlier encoders (same format, different choices of vertices and
// chords): those before the simplifier scored a chord by its midpoint's
// distance, the grid of the one before the roughness cap, every stream of the
// one before the hole-error budget (suffix _roughness_cap), and those that
// changed when the hole error began to count folds and to measure both ways
// (suffix _hole_budget; the subdivided icosahedra kept their bytes), every
// stream of the one before the coarser passes preferred low-error candidates
// (suffix _two_way), and every stream of the one before the budget started at
// two grid units and retried passes of less than 22% (suffix _low_error), and
// the one grid stream that changed when coarse passes under a small limit
// were kept from 12% (grid_q10_wgc_two_unit; the others kept their bytes),
// and every stream of the one before the hole error weighed the vertices a
// candidate stands for (suffix _thin_pass), and every stream of the one
// before the coarse passes weighed the hole error 3 x (suffix _carried), and
// the torus streams that changed when folded options stopped scoring NaN
// (suffix _coarse_weight; the others kept their bytes), and the uniform
// streams of the one before the coarsest passes weighed the hole error 6 x
// (suffix _coarsest; the adaptive sphere kept its bytes).
TEST(GoldenStream, EarlierEncoderStreamsStillDecode) {
  const test::TestMesh torus = test::makeTorus(24, 12), icosahedron = test::makeSubdividedIcosahedron(3);
  const test::TestMesh sphere = test::makeSphere(16, 24), grid = test::makeGrid(16);
  for (const char* suffix : {"", "_roughness_cap", "_two_way", "_low_error", "_thin_pass", "_carried", "_coarsest"}) {
    auto path = [suffix](const std::string& stem) { return earlierEncoderPath(stem + suffix + ".pwm"); };
    expectDecodesTo(path("torus_q12"), torus);
    expectDecodesTo(path("torus_texcoord_q12"), torus);
    expectDecodesTo(path("torus_texcoord_lifted_q12"), torus);
    expectDecodesTo(path("icosahedron_subdivided_q12"), icosahedron);
    expectDecodesTo(path("icosahedron_subdivided_texcoord_q12"), icosahedron);
    expectDecodesTo(path("sphere_lifted_q12"), sphere);
    expectDecodesTo(path("grid_q10_wgc"), grid);
  }
  expectDecodesTo(earlierEncoderPath("grid_q10_wgc_chord_score.pwm"), grid);
  expectDecodesTo(earlierEncoderPath("torus_q12_hole_budget.pwm"), torus);
  expectDecodesTo(earlierEncoderPath("torus_texcoord_q12_hole_budget.pwm"), torus);
  expectDecodesTo(earlierEncoderPath("torus_texcoord_lifted_q12_hole_budget.pwm"), torus);
  expectDecodesTo(earlierEncoderPath("sphere_lifted_q12_hole_budget.pwm"), sphere);
  expectDecodesTo(earlierEncoderPath("grid_q10_wgc_hole_budget.pwm"), grid);
  expectDecodesTo(earlierEncoderPath("grid_q10_wgc_two_unit.pwm"), grid);
  expectDecodesTo(earlierEncoderPath("torus_q12_coarse_weight.pwm"), torus);
  expectDecodesTo(earlierEncoderPath("torus_texcoord_q12_coarse_weight.pwm"), torus);
  expectDecodesTo(earlierEncoderPath("torus_texcoord_lifted_q12_coarse_weight.pwm"), torus);
  // Adaptive precision is lossy, but a vertex's precision comes from its
  // nearest neighbour in the final mesh, not from the analysis: the earlier
  // streams decode to the same mesh as the current one.
  const std::vector<uint8_t> now = test::readBytes(goldenPath("sphere_adaptive.pwm"));
  codec::StreamDecoder b;
  ASSERT_TRUE(b.decodeStream(now.data(), now.size()).isOk());
  for (const char* name :
       {"sphere_adaptive.pwm", "sphere_adaptive_roughness_cap.pwm", "sphere_adaptive_hole_budget.pwm", "sphere_adaptive_two_way.pwm",
        "sphere_adaptive_low_error.pwm", "sphere_adaptive_thin_pass.pwm", "sphere_adaptive_carried.pwm"}) {
    SCOPED_TRACE(name);
    const std::vector<uint8_t> earlier = test::readBytes(earlierEncoderPath(name));
    codec::StreamDecoder a;
    ASSERT_TRUE(a.decodeStream(earlier.data(), earlier.size()).isOk());
    EXPECT_NE(earlier, now);
    Status same = checkSameOnGrid({b.mesh().positions, b.mesh().triangles}, {a.mesh().positions, a.mesh().triangles});
    EXPECT_TRUE(same.isOk()) << same.message();
  }
}

// Streams of older major versions stay in tests/golden/v1 to v10. This
// decoder must refuse them as an unknown version, not as corrupt data or a crash.
TEST(GoldenStream, OlderMajorVersionIsRefusedAsUnsupported) {
  for (int major : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}) {
    for (const char* name : {"torus_q12.pwm", "grid_q10_wgc.pwm", "sphere_adaptive.pwm"}) {
      SCOPED_TRACE(std::to_string(major) + "/" + name);
      const std::vector<uint8_t> old = test::readBytes(test::sourceDir() + "/tests/golden/v" + std::to_string(major) + "/" + name);
      ASSERT_GT(old.size(), 6u);
      EXPECT_EQ(old[4], major) << "tests/golden/vN holds version-N streams";
      codec::StreamDecoder decoder;
      const Status status = decoder.decodeStream(old.data(), old.size());
      EXPECT_EQ(status.code(), StatusCode::UnsupportedVersion) << status.message();
    }
  }
}

}  // namespace
}  // namespace pwmesh
