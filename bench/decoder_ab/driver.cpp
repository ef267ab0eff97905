// scripts/decoder_ab.sh's driver: decodes each stream with decoder A and
// decoder B in turn, A first on even rounds and B first on odd ones, and
// prints the medians and the median of the per-round ratios B / A. On a
// machine whose speed drifts by tens of percent from minute to minute, pairs
// taken milliseconds apart are what can show a change of a few percent.
//
//   decoder_ab PAIRS STREAM.pwm...
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

double decodeWithA(const uint8_t* data, size_t size, uint64_t* hash);
double decodeWithB(const uint8_t* data, size_t size, uint64_t* hash);

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || std::atoi(argv[1]) <= 0) {
    std::fprintf(stderr, "usage: decoder_ab PAIRS STREAM.pwm...\n");
    return 2;
  }
  const int pairs = std::atoi(argv[1]);
  std::printf("| stream | A ms | B ms | B / A | same output |\n|---|--:|--:|--:|---|\n");
  for (int f = 2; f < argc; ++f) {
    std::ifstream in(argv[f], std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) {
      std::fprintf(stderr, "decoder_ab: %s: cannot read\n", argv[f]);
      return 1;
    }
    std::vector<double> a, b, ratio;
    uint64_t hashA = 0, hashB = 0;
    for (int i = 0; i < pairs; ++i) {
      double ta, tb;
      if (i % 2 == 0) {
        ta = decodeWithA(bytes.data(), bytes.size(), &hashA);
        tb = decodeWithB(bytes.data(), bytes.size(), &hashB);
      } else {
        tb = decodeWithB(bytes.data(), bytes.size(), &hashB);
        ta = decodeWithA(bytes.data(), bytes.size(), &hashA);
      }
      if (ta < 0 || tb < 0) {
        std::fprintf(stderr, "decoder_ab: %s: decoder %s cannot decode it\n", argv[f], ta < 0 ? "A" : "B");
        return 1;
      }
      a.push_back(ta);
      b.push_back(tb);
      ratio.push_back(tb / ta);
    }
    std::printf("| %s | %.2f | %.2f | %.3f | %s |\n", argv[f], median(a), median(b), median(ratio), hashA == hashB ? "yes" : "NO");
  }
  return 0;
}
