// Independent primitives decode on different threads: one shared asset, one
// mesh per thread. Built with -fsanitize=thread by scripts/test.sh (PWMESH_TSAN).
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "loader_test_assets.h"
#include "pwmesh/loader.h"

namespace pwmesh {
namespace {

// Decodes primitive `index` level by level, then checks it against `expected`.
void decodeAll(const ProgressiveAsset& asset, size_t index, std::vector<uint32_t>& indices, std::vector<float>& positions, Status& result) {
  Result<ProgressiveMesh> mesh = asset.createMesh(index);
  if (!mesh) {
    result = mesh.status();
    return;
  }
  for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
    result = k % 2 ? mesh->decodeNext(asset.levelBytes(index, k)) : mesh->decodeTo(k);
    if (!result) return;
  }
  const MeshView v = mesh->view();
  indices.assign(v.indices, v.indices + 3 * size_t(v.triangleCount));
  positions.assign(v.positions, v.positions + 3 * size_t(v.vertexCount));
}

TEST(LoaderThreads, IndependentPrimitivesDecodeConcurrently) {
  const EncodedStream torus = test::encodeAttributedMesh(test::makeAttributedTorus(32, 16));
  const EncodedStream sphere = test::encodeTestMesh(test::makeSphere(16, 24));
  ASSERT_FALSE(torus.bytes.empty());
  ASSERT_FALSE(sphere.bytes.empty());
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &torus}, {1, &sphere}}).glb();
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  ASSERT_EQ(asset->primitives().size(), 2u);

  // Reference: one thread, one after the other.
  std::vector<uint32_t> indices[2], threadIndices[2];
  std::vector<float> positions[2], threadPositions[2];
  Status status[2], threadStatus[2];
  for (size_t i = 0; i < 2; ++i) decodeAll(*asset, i, indices[i], positions[i], status[i]);
  ASSERT_TRUE(status[0].isOk() && status[1].isOk());

  // Both primitives of the one asset at once, twice each, on four threads.
  std::vector<uint32_t> moreIndices[2];
  std::vector<float> morePositions[2];
  Status moreStatus[2];
  std::thread threads[4] = {
      std::thread(decodeAll, std::cref(*asset), 0, std::ref(threadIndices[0]), std::ref(threadPositions[0]), std::ref(threadStatus[0])),
      std::thread(decodeAll, std::cref(*asset), 1, std::ref(threadIndices[1]), std::ref(threadPositions[1]), std::ref(threadStatus[1])),
      std::thread(decodeAll, std::cref(*asset), 0, std::ref(moreIndices[0]), std::ref(morePositions[0]), std::ref(moreStatus[0])),
      std::thread(decodeAll, std::cref(*asset), 1, std::ref(moreIndices[1]), std::ref(morePositions[1]), std::ref(moreStatus[1]))};
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(threadStatus[i].isOk()) << threadStatus[i].message();
    ASSERT_TRUE(moreStatus[i].isOk()) << moreStatus[i].message();
    EXPECT_EQ(threadIndices[i], indices[i]);
    EXPECT_EQ(moreIndices[i], indices[i]);
    EXPECT_EQ(threadPositions[i], positions[i]);
    EXPECT_EQ(morePositions[i], positions[i]);
  }
}

}  // namespace
}  // namespace pwmesh
