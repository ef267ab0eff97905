// The range coder on its own: every symbol kind round-trips, the short flush
// of bitstream 4 decodes whatever follows a level's bytes, and a level cut
// short is reported as overrun.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "pwmesh/codec/range_decoder.h"
#include "pwmesh/codec/range_encoder.h"

namespace pwmesh {
namespace {

// One coded symbol: a modelled bit, a block of direct bits, or a frequency-model symbol.
struct Symbol {
  int kind;
  uint32_t value;
  int width;  // direct bits
};

std::vector<Symbol> randomSymbols(uint32_t seed, size_t count) {
  std::mt19937 engine(seed);
  auto rng = [&engine] { return static_cast<uint32_t>(engine()); };
  std::vector<Symbol> out;
  for (size_t i = 0; i < count; ++i) {
    const int kind = static_cast<int>(rng() % 3);
    if (kind == 0) out.push_back({0, rng() % 10 < 8 ? 0u : 1u, 0});  // skewed, so the models matter
    else if (kind == 1) {
      const int width = 1 + static_cast<int>(rng() % 24);
      out.push_back({1, rng() & ((1u << width) - 1u), width});
    } else out.push_back({2, rng() % 5, 0});
  }
  return out;
}

template <class Coder>
std::vector<uint32_t> run(Coder& coder, const std::vector<Symbol>& symbols) {
  codec::BitModel bits[4];
  codec::FrequencyModel frequencies(5);
  std::vector<uint32_t> out;
  for (size_t i = 0; i < symbols.size(); ++i) {
    const Symbol& s = symbols[i];
    if (s.kind == 0) out.push_back(static_cast<uint32_t>(coder.codeBit(bits[i % 4], static_cast<int>(s.value))));
    else if (s.kind == 1) out.push_back(coder.codeDirect(s.width, s.value));
    else out.push_back(static_cast<uint32_t>(coder.codeSymbol(frequencies, static_cast<int>(s.value))));
  }
  return out;
}

std::vector<uint8_t> encode(const std::vector<Symbol>& symbols) {
  codec::RangeEncoder encoder;
  run(encoder, symbols);
  return encoder.finish();
}

std::vector<uint32_t> values(const std::vector<Symbol>& symbols) {
  std::vector<uint32_t> out;
  for (const Symbol& s : symbols) out.push_back(s.value);
  return out;
}

TEST(RangeCoder, EverySymbolKindRoundTrips) {
  for (uint32_t seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE(seed);
    const std::vector<Symbol> symbols = randomSymbols(seed, seed % 7 == 0 ? 0 : 5 * seed);
    const std::vector<uint8_t> bytes = encode(symbols);
    codec::RangeDecoder decoder(bytes.data(), bytes.size());
    EXPECT_EQ(run(decoder, symbols), values(symbols));
    EXPECT_FALSE(decoder.overran());
  }
}

// A later minor version may put data after a level's symbols: the flush must
// leave the decoded symbols the same whatever bytes follow.
TEST(RangeCoder, AnyBytesAfterTheFlushDecodeTheSame) {
  std::mt19937 rng(7);
  for (uint32_t seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE(seed);
    const std::vector<Symbol> symbols = randomSymbols(seed, 3 * seed);
    std::vector<uint8_t> bytes = encode(symbols);
    for (int i = 0; i < 3; ++i) bytes.push_back(seed % 2 ? 0xFF : static_cast<uint8_t>(rng()));
    codec::RangeDecoder decoder(bytes.data(), bytes.size());
    EXPECT_EQ(run(decoder, symbols), values(symbols));
  }
}

// The flush leaves out two or three zero bytes, so a decoder that reads more
// than three past the end was given a level cut short.
TEST(RangeCoder, ALevelCutByTwoBytesOverruns) {
  for (uint32_t seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE(seed);
    const std::vector<Symbol> symbols = randomSymbols(seed, 4 * seed);
    const std::vector<uint8_t> bytes = encode(symbols);
    ASSERT_GE(bytes.size(), 1u);
    const size_t cut = bytes.size() >= 2 ? bytes.size() - 2 : 0;
    codec::RangeDecoder decoder(bytes.data(), cut);
    run(decoder, symbols);
    EXPECT_TRUE(decoder.overran());
  }
}

TEST(RangeCoder, AnEmptyLevelIsOneByte) {
  codec::RangeEncoder encoder;
  EXPECT_EQ(encoder.finish().size(), 1u);
}

}  // namespace
}  // namespace pwmesh
