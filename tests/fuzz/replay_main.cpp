// Runs a libFuzzer target's LLVMFuzzerTestOneInput over files, so that the fuzz
// bodies build and run in every build (gcc too) and the inputs in
// tests/data/fuzz/ stay fixed. Usage:
//   replay [--modes N] FILE...
// --modes N runs each file N times, with each first byte 0..N-1 put before it
// (the targets take their mode from the first byte), for seed files that are
// plain assets or streams. Fails if no file was given or one cannot be read; a
// crash or broken invariant in the target aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  int modes = 0;
  size_t files = 0, runs = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--modes") == 0 && i + 1 < argc) {
      modes = std::atoi(argv[++i]);
      continue;
    }
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "replay: cannot read %s\n", argv[i]);
      return 1;
    }
    const std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (modes == 0) {
      LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
      ++runs;
    }
    for (int m = 0; m < modes; ++m) {
      std::vector<uint8_t> input(1, static_cast<uint8_t>(m));
      input.insert(input.end(), bytes.begin(), bytes.end());
      LLVMFuzzerTestOneInput(input.data(), input.size());
      ++runs;
    }
    ++files;
  }
  std::printf("replay: %zu files, %zu runs\n", files, runs);
  return files > 0 ? 0 : 1;
}
