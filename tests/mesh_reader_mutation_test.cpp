// Mutated OBJ, PLY (ASCII and binary) and OFF files through readScene: small
// valid files with a few bytes changed (bits flipped, bytes overwritten, digits
// changed, text such as "-1", "nan" or "4294967295" inserted, runs deleted, the
// file cut short). Each read must either give a scene whose every index is in
// range and every position finite, or fail with a one-line message that names
// the file. The ASan+UBSan build runs this too. Deterministic: a fixed seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "gltf_test_assets.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"
#include "xorshift.h"

namespace pwmesh {
namespace {

std::vector<uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

// A quad and a triangle over five vertices, with per-vertex colours.
std::vector<uint8_t> binaryPly() {
  std::vector<uint8_t> out = bytesOf(
      "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n");
  const float xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 1}};
  for (int v = 0; v < 5; ++v) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(xyz[v]);
    out.insert(out.end(), p, p + 12);
    out.push_back(static_cast<uint8_t>(50 * v));
  }
  auto face = [&out](std::initializer_list<int32_t> ids) {
    out.push_back(static_cast<uint8_t>(ids.size()));
    for (int32_t i : ids) {
      const uint8_t* p = reinterpret_cast<const uint8_t*>(&i);
      out.insert(out.end(), p, p + 4);
    }
  };
  face({0, 1, 2, 3});
  face({3, 2, 4});
  return out;
}

struct Seed {
  const char* extension;
  std::vector<uint8_t> bytes;
};

std::vector<Seed> seeds() {
  return {
      {".obj", bytesOf("# a quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nvt 0 0\nvt 1 0\nvt 1 1\n"
                       "vn 0 0 1\no part\ng group\nusemtl m\nf 1/1/1 2/2/1 3/3/1 4/1/1\nf -2//1 -3//1 -1//1\n")},
      {".ply", bytesOf("ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 1 2 3\n3 3 2 4\n")},
      {".ply", binaryPly()},
      {".off", bytesOf("OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 1 2 3\n3 3 2 4\n")},
  };
}

struct Mutator : test::XorShift {

  void mutate(std::vector<uint8_t>& b) {
    static const char* kInserts[] = {"-1", "0", "4294967295", "99999999999", "nan", "inf", "1e39", "2147483648", " ", "\n", "/", "//", "#"};
    const int edits = 1 + static_cast<int>(below(3));
    for (int k = 0; k < edits && !b.empty(); ++k) {
      const size_t at = below(b.size());
      switch (below(6)) {
        case 0: b[at] ^= static_cast<uint8_t>(1u << below(8)); break;
        case 5:  // a digit for another: indices step just past the vertex count
          if (b[at] >= '0' && b[at] <= '9') b[at] = static_cast<uint8_t>('0' + below(10));
          break;
        case 1: b[at] = static_cast<uint8_t>(next()); break;
        case 2: b.resize(at); break;
        case 3: {
          const std::string text = kInserts[below(sizeof(kInserts) / sizeof(*kInserts))];
          b.insert(b.begin() + static_cast<long>(at), text.begin(), text.end());
          break;
        }
        default: b.erase(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(std::min(b.size(), at + 1 + below(8))));
      }
    }
  }
};

TEST(MeshReaderMutation, MutatedFilesReadToValidScenesOrFailWithOneLine) {
  const std::vector<Seed> all = seeds();
  for (const Seed& seed : all) {  // the seeds themselves are valid
    const std::string path = test::tempPath(std::string("mutation_seed") + seed.extension);
    test::writeBytes(path, seed.bytes);
    Result<Scene> scene = readScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    ASSERT_EQ(scene->primitives.size(), 1u);
    EXPECT_EQ(scene->primitives[0].indices.size(), 9u);  // the quad is two triangles
  }

  Mutator mutator{{0xD1B54A32D192ED03ull}};
  int readable = 0, failed = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Seed& seed = all[mutator.below(all.size())];
    std::vector<uint8_t> bytes = seed.bytes;
    mutator.mutate(bytes);
    const std::string name = std::string("mutated") + seed.extension;
    const std::string path = test::tempPath(name);
    test::writeBytes(path, bytes);
    Result<Scene> scene = readScene(path);
    if (!scene.isOk()) {
      const std::string& message = scene.status().message();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_NE(message.find(name), std::string::npos) << message;
      ++failed;
      continue;
    }
    ++readable;
    for (const Primitive& p : scene->primitives) {
      const size_t vertices = p.positions.size() / 3;
      ASSERT_EQ(p.positions.size() % 3, 0u);
      ASSERT_EQ(p.indices.size() % 3, 0u);
      for (uint32_t i : p.indices) ASSERT_LT(i, vertices);
      for (float x : p.positions) ASSERT_TRUE(std::isfinite(x));
      for (const VertexAttribute& a : p.attributes) ASSERT_EQ(a.values.size(), vertices * a.components);
    }
  }
  // Both outcomes happen: the mutations reach the parsers' checks and past them.
  EXPECT_GT(readable, 100);
  EXPECT_GT(failed, 100);
}

}  // namespace
}  // namespace pwmesh
