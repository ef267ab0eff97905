// Hand-made streams: cases a decoder must accept although pwmesh's encoder
// never writes them. The encoder splits only edges whose midpoint has a
// closed valence-6 ring, so its subdivision levels never split a boundary
// edge or an edge of a two-triangle pillow (two triangles with the same three
// corners), where the spec's local twin linking gives way to A.7.2's rule.
//
// tests/golden/v11/hand-made/ holds the streams and, beside each, what an
// independent decoder written from the spec alone (Python, Appendix A only)
// decoded at every level: positions, triangles, corner wedges and wedge
// values. The streams were written by a range encoder that asked that
// decoder for every context, so no C++ code chose their symbols. A decoder
// that links a pillow's twins locally instead of by the rule fails here (its
// inner edges get four half-edges, which the rule marks non-manifold), as
// does one that flips a 1:3 diagonal.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/file_io.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

constexpr size_t kMaxStreamBytes = 1u << 20;  // the streams are under a kilobyte

std::string handMadePath(const std::string& name) { return test::sourceDir() + "/tests/golden/v11/hand-made/" + name; }

// Rows of n integers, as the spec decoder wrote them.
template <class T>
std::vector<T> flatten(const nlohmann::json& rows) {
  std::vector<T> out;
  for (const auto& row : rows)
    for (const auto& x : row) out.push_back(x.get<T>());
  return out;
}

struct Case {
  const char* name;
  const char* covers;
};

// What each stream is there for (its levels are 0 to 3).
const Case kCases[] = {
    {"pillow_one_split", "a pillow split on one edge (1:2), a boundary edge split, then a 1:4 level and a general one"},
    {"pillow_two_splits", "a pillow split on two edges (1:3, both diagonals), general, then 1:4"},
    {"pillow_subdivided_twice", "two 1:4 subdivisions of a pillow and a patch, then a general level"},
    {"pillow_general_first", "a general level on a pillow (sides of one triangle), then a subdivision"},
    {"flipped_triple_edge", "triangles of both orientations and an edge of three triangles, sides longer than one"},
    {"hourglass", "two closed fans at one vertex: the curvature term's one-ring walks one of them"},
    {"lifted_subdivisions", "lifted subdivision levels (lambda 8 and 4) with a curvature term, then a lifted general level"},
    {"pillow_seam", "a texture seam on a pillow's edge through its subdivisions"},
    {"pillow_seam_lifted", "the same, lifted, with partial subdivisions"},
    {"pillow_twin_rule", "a pillow split on two edges, then a general level whose walk stops at the non-manifold edge between"},
};

TEST(HandMadeStream, EveryLevelDecodesAsTheSpecDecoderDid) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.name) + ": " + c.covers);
    const Result<std::vector<uint8_t>> read = readFileBytes(handMadePath(std::string(c.name) + ".pwm"), kMaxStreamBytes);
    ASSERT_TRUE(read.isOk()) << read.status().message();
    const std::vector<uint8_t>& stream = *read;
    std::ifstream expectedFile(handMadePath(std::string(c.name) + ".json"));
    ASSERT_TRUE(expectedFile.good()) << "missing expected levels";
    const nlohmann::json expected = nlohmann::json::parse(expectedFile);
    const auto& levels = expected.at("levels");
    ASSERT_EQ(levels.size(), 4u);
    for (uint32_t k = 0; k < levels.size(); ++k) {
      SCOPED_TRACE("level " + std::to_string(k));
      codec::StreamDecoder decoder;
      const Status st = decoder.decodeStream(stream.data(), stream.size(), k);
      ASSERT_TRUE(st.isOk()) << st.message();
      const codec::MeshState& m = decoder.mesh();
      EXPECT_EQ(m.positions, flatten<int32_t>(levels[k].at("pos")));
      EXPECT_EQ(m.triangles, flatten<uint32_t>(levels[k].at("tri")));
      EXPECT_EQ(m.hasWedges() ? m.cornerWedges : std::vector<uint32_t>(), flatten<uint32_t>(levels[k].at("cw")));
      EXPECT_EQ(m.attributeStride > 0 ? m.wedgeValues : std::vector<int32_t>(), flatten<int32_t>(levels[k].at("wval")));
    }
  }
}

// A general level's split sides must be made of distinct vertices (A.7.4); a
// pillow's edge fails that, since both of its triangles end at the same apex.
TEST(HandMadeStream, APillowEdgeSplitInAGeneralLevelIsCorrupt) {
  const Result<std::vector<uint8_t>> read = readFileBytes(handMadePath("pillow_edge_in_general_level.pwm"), kMaxStreamBytes);
  ASSERT_TRUE(read.isOk()) << read.status().message();
  const std::vector<uint8_t>& stream = *read;
  codec::StreamDecoder base;
  ASSERT_TRUE(base.decodeStream(stream.data(), stream.size(), 0).isOk());
  codec::StreamDecoder all;
  const Status st = all.decodeStream(stream.data(), stream.size());
  ASSERT_FALSE(st.isOk());
  EXPECT_EQ(st.code(), StatusCode::Corrupt) << st.message();
}

}  // namespace
}  // namespace pwmesh
