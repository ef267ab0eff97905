// pwmesh convert encodes a scene's primitives on several threads
// (ConvertOptions::threads, converter/src/parallel_for.h). scripts/test.sh also
// runs this test under ThreadSanitizer.
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "byte_files.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

// Primitives encode on several threads, and the file is the same as on one:
// three copies of spot (moved apart, the last with fewer triangles so that the
// largest-first order differs from the scene's), spot alone (whose levels'
// errors are measured on the threads), and a GLB whose primitives are
// progressive already.
TEST(ConverterThreads, ThreadCountDoesNotChangeTheOutput) {
  Result<Scene> spot = readScene(test::samplePath("spot.obj"));
  ASSERT_TRUE(spot) << spot.status().message();
  Scene scene = *spot;
  for (int copy = 1; copy <= 2; ++copy) {
    Primitive p = spot->primitives[0];
    for (size_t i = 0; i < p.positions.size(); i += 3) p.positions[i] += 3.0f * float(copy);
    if (copy == 2) p.indices.resize(p.indices.size() / 2);
    scene.primitives.push_back(std::move(p));
  }
  std::vector<uint8_t> single;
  for (unsigned threads : {1u, 2u, 3u, 0u}) {
    SCOPED_TRACE(threads);
    ConvertOptions options;
    options.threads = threads;
    std::vector<std::pair<uint64_t, uint64_t>> calls;
    std::mutex callsMutex;
    options.progress = [&](uint64_t done, uint64_t total) {
      std::lock_guard<std::mutex> lock(callsMutex);
      calls.emplace_back(done, total);
    };
    Result<ConvertResult> converted = convertScene(scene, options);
    ASSERT_TRUE(converted) << converted.status().message();
    ASSERT_EQ(converted->primitives.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(converted->primitives[size_t(i)].primitive, i) << "primitives must stay in scene order";
    if (single.empty()) single = converted->glb;
    else EXPECT_EQ(converted->glb, single) << "the output must not depend on the thread count";
    // Progress never goes back, and ends at the whole.
    ASSERT_GE(calls.size(), 2u);
    const uint64_t total = calls.back().second;
    EXPECT_EQ(total, uint64_t(scene.primitives[0].triangleCount()) * 2 + scene.primitives[2].triangleCount());
    EXPECT_EQ(calls.back().first, total);
    for (size_t c = 1; c < calls.size(); ++c) EXPECT_GE(calls[c].first, calls[c - 1].first) << "call " << c;
  }
  // One primitive: its levels' errors are measured on the threads instead, to the same file.
  Scene one = *spot;
  std::vector<uint8_t> alone;
  for (unsigned threads : {1u, 2u, 4u}) {
    ConvertOptions options;
    options.threads = threads;
    Result<ConvertResult> converted = convertScene(one, options);
    ASSERT_TRUE(converted) << converted.status().message();
    ASSERT_EQ(converted->primitives.size(), 1u);
    EXPECT_GT(converted->primitives[0].levels.front().error, 0.0);
    if (alone.empty()) alone = converted->glb;
    else EXPECT_EQ(converted->glb, alone) << threads << " threads";
  }

  // That file converted again: every primitive is progressive already and
  // passes through, in scene order, on any thread count.
  const std::string path = test::tempPath("convert_threads/three_spots.glb");
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  ASSERT_TRUE(test::writeBytes(path, single));
  Result<Scene> converted = readScene(path);
  ASSERT_TRUE(converted) << converted.status().message();
  std::vector<uint8_t> first;
  for (unsigned threads : {1u, 3u}) {
    ConvertOptions options;
    options.threads = threads;
    Result<ConvertResult> again = convertScene(*converted, options);
    ASSERT_TRUE(again) << again.status().message();
    EXPECT_TRUE(again->primitives.empty());
    ASSERT_EQ(again->passedThrough.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(again->passedThrough[size_t(i)].primitive, i);
    if (first.empty()) first = again->glb;
    else EXPECT_EQ(again->glb, first);
  }
}

}  // namespace
}  // namespace pwmesh
