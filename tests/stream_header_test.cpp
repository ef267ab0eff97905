// The stream header's level table (spec A.3): every kind of entry round-trips
// through writeStreamHeader and readStreamHeader, however far its counts and
// length are from the predictions they are coded against, and entries that
// add no vertices or give a negative length are refused.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "pwmesh/codec/format.h"

namespace pwmesh {
namespace {

codec::StreamHeader headerWith(bool attributes) {
  codec::StreamHeader h;
  h.grid.bits = 12;
  h.grid.range = 1;
  if (attributes) {
    codec::AttributeDescriptor a;
    a.name = "TEXCOORD_0";
    a.components = 2;
    h.attributes.push_back(a);
  }
  return h;
}

codec::LevelEntry entry(uint32_t vertices, uint32_t triangles, uint32_t wedges, uint32_t bytes) {
  codec::LevelEntry e;
  e.vertexCount = vertices;
  e.triangleCount = triangles;
  e.wedgeCount = wedges;
  e.byteLength = bytes;
  return e;
}

void expectRoundTrip(codec::StreamHeader h, size_t basePayload) {
  const std::vector<uint8_t> bytes = codec::writeStreamHeader(h, basePayload);
  Result<codec::StreamHeader> read = codec::readStreamHeader(bytes.data(), bytes.size());
  ASSERT_TRUE(read.isOk()) << read.status().message();
  ASSERT_EQ(read->levels.size(), h.levels.size());
  EXPECT_EQ(read->headerBytes, bytes.size());
  for (size_t k = 0; k < h.levels.size(); ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    EXPECT_EQ(read->levels[k].vertexCount, h.levels[k].vertexCount);
    EXPECT_EQ(read->levels[k].triangleCount, h.levels[k].triangleCount);
    EXPECT_EQ(read->levels[k].wedgeCount, h.attributes.empty() ? h.levels[k].vertexCount : h.levels[k].wedgeCount);
    EXPECT_EQ(read->levels[k].byteLength, h.levels[k].byteLength);
  }
}

TEST(StreamHeader, ClosedOpenAndSeamedEntriesRoundTrip) {
  for (bool attributes : {false, true}) {
    SCOPED_TRACE(attributes ? "with attributes" : "without");
    codec::StreamHeader h = headerWith(attributes);
    h.levels.push_back(entry(8, 12, 9, 0));
    // Closed (two triangles per vertex), as predicted (3/8 of 8), no seams.
    h.levels.push_back(entry(11, 18, 12, 30));
    // Open (one triangle for one of the vertices), with a seam, far more vertices than predicted.
    h.levels.push_back(entry(61, 117, 64, 900));
    // Fewer vertices than predicted, and far fewer bytes.
    h.levels.push_back(entry(62, 119, 65, 1));
    expectRoundTrip(h, 40);
  }
}

TEST(StreamHeader, LongLevelsRoundTrip) {
  // Predictions past 32 bits on the way (added x length x 7).
  codec::StreamHeader h = headerWith(true);
  h.levels.push_back(entry(1000000, 2000000, 1000001, 0));
  h.levels.push_back(entry(1375000, 2750000, 1375001, 4000000000u));
  h.levels.push_back(entry(1875000, 3749999, 1375003 + 500000, 7));
  h.levels.push_back(entry(2500000, 4999999, 1875003 + 625000, 4294967295u));
  expectRoundTrip(h, 123456);
}

TEST(StreamHeader, ABaseOfNoPayloadRoundTrips) {
  codec::StreamHeader h = headerWith(false);
  h.levels.push_back(entry(4, 4, 4, 0));
  h.levels.push_back(entry(5, 6, 5, 3));
  expectRoundTrip(h, 0);
}

// A header with one refinement entry written by hand: `growth` and
// `lengthResidual` as given (spec A.3), on a base of 8 vertices and 12
// triangles with a payload of 40 bytes.
std::vector<uint8_t> handWritten(std::vector<uint8_t> refinement) {
  codec::StreamHeader h = headerWith(false);
  h.levels.push_back(entry(8, 12, 8, 0));
  std::vector<uint8_t> bytes = codec::writeStreamHeader(h, 40);
  bytes[24] = 2;  // levelCount
  bytes.insert(bytes.end(), refinement.begin(), refinement.end());
  return bytes;
}

TEST(StreamHeader, AHandWrittenEntryReadsAsTheSpecSays) {
  // growth: zigzag(+2) = 4, shifted past the closed flag, with the flag: 9.
  // Predicted added = (3 * 8 + 4) / 8 = 3, so 5 vertices and 10 more triangles;
  // predicted length 5 * 40 * 7 / (8 * 8) = 21, less zigzag(5) = 9's 5: 16.
  const std::vector<uint8_t> bytes = handWritten({9, 9});
  Result<codec::StreamHeader> h = codec::readStreamHeader(bytes.data(), bytes.size());
  ASSERT_TRUE(h.isOk()) << h.status().message();
  EXPECT_EQ(h->levels[1].vertexCount, 13u);
  EXPECT_EQ(h->levels[1].triangleCount, 22u);
  EXPECT_EQ(h->levels[1].byteLength, 16u);
}

TEST(StreamHeader, AnEntryThatAddsNoVerticesIsCorrupt) {
  // zigzag(-3) = 5: 3 - 3 = 0 vertices.
  const std::vector<uint8_t> bytes = handWritten({5 << 1 | 1, 0});
  Result<codec::StreamHeader> h = codec::readStreamHeader(bytes.data(), bytes.size());
  ASSERT_FALSE(h.isOk());
  EXPECT_EQ(h.status().code(), StatusCode::Corrupt);
  EXPECT_NE(h.status().message().find("adds no vertices"), std::string::npos) << h.status().message();
}

TEST(StreamHeader, ANegativeLengthIsCorrupt) {
  // 3 vertices as predicted; predicted length 3 * 40 * 7 / 64 = 13, less 14.
  const std::vector<uint8_t> bytes = handWritten({1, 27});
  Result<codec::StreamHeader> h = codec::readStreamHeader(bytes.data(), bytes.size());
  ASSERT_FALSE(h.isOk());
  EXPECT_EQ(h.status().code(), StatusCode::Corrupt);
  EXPECT_NE(h.status().message().find("byte length"), std::string::npos) << h.status().message();
}

TEST(StreamHeader, AnOverlongGrowthIsCorruptNotTruncated) {
  // Ten bytes for a 9-byte varint: no more bytes would make it readable.
  const std::vector<uint8_t> bytes = handWritten({0x81, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x01, 0});
  Result<codec::StreamHeader> h = codec::readStreamHeader(bytes.data(), bytes.size());
  ASSERT_FALSE(h.isOk());
  EXPECT_EQ(h.status().code(), StatusCode::Corrupt);
  EXPECT_NE(h.status().message().find("malformed"), std::string::npos) << h.status().message();
}

TEST(StreamHeader, ABaseWedgeCountPast32BitsIsCorrupt) {
  codec::StreamHeader h = headerWith(true);
  h.levels.push_back(entry(UINT32_MAX, 12, UINT32_MAX, 0));
  std::vector<uint8_t> bytes = codec::writeStreamHeader(h, 40);
  // The table ends: vertices (5 bytes), triangles 12, extra wedges 0, payload 40.
  ASSERT_EQ(bytes[bytes.size() - 2], 0);
  bytes[bytes.size() - 2] = 5;  // UINT32_MAX + 5 wedges
  Result<codec::StreamHeader> read = codec::readStreamHeader(bytes.data(), bytes.size(), codec::DecodeLimits{UINT32_MAX, UINT32_MAX});
  ASSERT_FALSE(read.isOk());
  EXPECT_EQ(read.status().code(), StatusCode::Corrupt);
  EXPECT_NE(read.status().message().find("wedge count"), std::string::npos) << read.status().message();
}

TEST(StreamHeader, EveryCutOfTheTableIsTruncated) {
  codec::StreamHeader h = headerWith(true);
  h.levels.push_back(entry(8, 12, 9, 0));
  h.levels.push_back(entry(11, 17, 13, 300));
  const std::vector<uint8_t> bytes = codec::writeStreamHeader(h, 40);
  for (size_t n = codec::kHeaderFixedBytes; n < bytes.size(); ++n) {
    Result<codec::StreamHeader> cut = codec::readStreamHeader(bytes.data(), n);
    ASSERT_FALSE(cut.isOk()) << n;
    EXPECT_EQ(cut.status().code(), StatusCode::Truncated) << n;
  }
}

}  // namespace
}  // namespace pwmesh
