// Mutated assets through the whole loader: thousands of .glb files, each a
// valid asset with a few bytes changed (bits flipped, bytes and words
// overwritten, the file cut short, a number in the JSON replaced), opened and
// decoded level by level. Whatever the bytes, the loader must return a status
// instead of crashing (the ASan+UBSan build runs this too), every view it hands
// out must be a valid mesh, and a failed level must leave the mesh as it was.
// Deterministic: the mutations come from a fixed-seed generator.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "loader_test_assets.h"
#include "pwmesh/loader.h"
#include "xorshift.h"

namespace pwmesh {
namespace {

struct Mutator : test::XorShift {

  // Replaces one run of digits in the JSON chunk with a number a decoder must
  // not trust (0, a count past 32 bits, ...), padded with spaces to keep every
  // offset of the .glb valid.
  void replaceJsonNumber(std::vector<uint8_t>& glb) {
    if (glb.size() < 20) return;
    uint32_t length;
    std::memcpy(&length, &glb[12], 4);
    if (20 + size_t(length) > glb.size()) return;
    auto digit = [&](size_t i) { return glb[i] >= '0' && glb[i] <= '9'; };
    std::vector<size_t> starts;
    for (size_t i = 21; i < 20 + size_t(length); ++i)
      if (digit(i) && !digit(i - 1)) starts.push_back(i);
    if (starts.empty()) return;
    const size_t at = starts[below(starts.size())];
    size_t end = at;
    while (end < 20 + size_t(length) && digit(end)) ++end;
    static const char* kValues[] = {"0", "1", "2", "3", "255", "65535", "4294967295", "4294967296", "99999999999"};
    const std::string v = kValues[below(sizeof(kValues) / sizeof(*kValues))];
    if (v.size() > end - at) return;
    std::memcpy(&glb[at], v.data(), v.size());
    std::fill(glb.begin() + static_cast<long>(at + v.size()), glb.begin() + static_cast<long>(end), uint8_t(' '));
  }

  void mutate(std::vector<uint8_t>& b) {
    const int edits = 1 + static_cast<int>(below(3));
    for (int k = 0; k < edits && !b.empty(); ++k) {
      switch (below(6)) {
        case 0: b[below(b.size())] ^= static_cast<uint8_t>(1u << below(8)); break;
        case 1: b[below(b.size())] = static_cast<uint8_t>(next()); break;
        case 2: b.resize(below(b.size())); break;
        case 3:
          if (b.size() > 4) {
            const uint32_t word = below(2) ? 0xFFFFFFFFu : static_cast<uint32_t>(below(1000));
            std::memcpy(&b[below(b.size() - 4)], &word, 4);
          }
          break;
        default: replaceJsonNumber(b); break;  // twice as likely: the JSON is a small part of the file
      }
    }
  }
};

void expectValidView(const MeshView& v) {
  for (size_t i = 0; i < 3 * size_t(v.triangleCount); ++i) ASSERT_LT(v.indices[i], v.vertexCount);
}

bool expectedFailure(StatusCode code) {
  return code == StatusCode::Corrupt || code == StatusCode::Truncated || code == StatusCode::ParseError ||
         code == StatusCode::LimitExceeded || code == StatusCode::UnsupportedVersion || code == StatusCode::Unsupported ||
         code == StatusCode::InvalidArgument;
}

TEST(LoaderMutation, MutatedAssetsFailCleanlyOrDecodeToValidMeshes) {
  const EncodedStream attributed = test::encodeAttributedMesh(test::makeAttributedTorus(16, 8));
  const EncodedStream plain = test::encodeTestMesh(test::makeTorus(20, 10), 10);
  EncodeOptions adaptiveOptions;
  adaptiveOptions.adaptive = true;
  const test::TestMesh sphere = test::makeSphere(12, 18);
  Result<EncodedStream> adaptive =
      encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), adaptiveOptions);
  ASSERT_TRUE(adaptive.isOk());
  const EncodedStream lifted = test::encodeAttributedMesh(test::makeAttributedTorus(16, 8), true);
  ASSERT_TRUE(lifted.lifted);
  ASSERT_GE(attributed.levels.size(), 3u);
  ASSERT_GE(plain.levels.size(), 3u);
  // Two primitives in one asset, and each stream on its own.
  const std::vector<std::vector<uint8_t>> originals = {
      test::makeTestAsset({{0, &attributed}, {1, &plain}}).glb(),
      test::makeTestAsset({{0, &*adaptive}}).glb(),
      test::makeTestAsset({{0, &lifted}}).glb(),
  };

  Mutator mutator{{0x9E3779B97F4A7C15ull}};
  int complete = 0, failed = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<uint8_t> glb = originals[mutator.below(originals.size())];
    mutator.mutate(glb);
    LoaderOptions options;
    if (mutator.below(2)) options.outputFormat = OutputFormat::Quantized;
    Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size(), options);
    if (!asset.isOk()) {
      EXPECT_TRUE(expectedFailure(asset.status().code())) << asset.status().message();
      EXPECT_FALSE(asset.status().message().empty());
      ++failed;
      continue;
    }
    for (size_t p = 0; p < asset->primitives().size(); ++p) {
      Result<ProgressiveMesh> mesh = asset->createMesh(p);
      if (!mesh.isOk()) {
        EXPECT_TRUE(expectedFailure(mesh.status().code())) << mesh.status().message();
        ++failed;
        continue;
      }
      bool ok = true;
      for (uint32_t level = 0; level < mesh->levelCount() && ok; ++level) {
        const MeshView before = mesh->view();
        const uint32_t decodedBefore = mesh->decodedLevels();
        const Status st = mesh->decodeTo(level);
        const MeshView after = mesh->view();
        expectValidView(after);
        if (!st.isOk()) {
          EXPECT_TRUE(expectedFailure(st.code())) << st.message();
          EXPECT_FALSE(st.message().empty());
          // A failed level keeps the mesh of the levels before it.
          EXPECT_EQ(mesh->decodedLevels(), decodedBefore);
          EXPECT_EQ(after.vertexCount, before.vertexCount);
          EXPECT_EQ(after.triangleCount, before.triangleCount);
          ok = false;
        }
        (void)mesh->levelForError(0.1f);
      }
      ok ? ++complete : ++failed;
    }
  }
  // Both outcomes happen, so the loop exercises the decoder and its checks.
  EXPECT_GT(complete, 100);
  EXPECT_GT(failed, 100);
}

}  // namespace
}  // namespace pwmesh
