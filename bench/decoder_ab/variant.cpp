// One side of scripts/decoder_ab.sh: a whole-stream decode with the loader
// sources it is compiled against. The script compiles this file, and those
// sources, twice: with -Dpwmesh=pwmesh_ab_A -DPWMESH_AB_SIDE=A for one tree
// and ..._B for the other, so that both decoders live in one process.
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "pwmesh/codec/stream_decoder.h"

#define PWMESH_AB_JOIN2(a, b) a##b
#define PWMESH_AB_JOIN(a, b) PWMESH_AB_JOIN2(a, b)

// Milliseconds for one decode of every level, or -1 when the stream does not
// decode; `hash` gets an FNV-1a hash of the last level's triangles and positions.
double PWMESH_AB_JOIN(decodeWith, PWMESH_AB_SIDE)(const uint8_t* data, size_t size, uint64_t* hash) {
  const auto start = std::chrono::steady_clock::now();
  pwmesh::codec::StreamDecoder decoder;
  if (!decoder.decodeStream(data, size)) return -1;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  uint64_t h = 1469598103934665603ull;
  for (uint32_t v : decoder.mesh().triangles) h = (h ^ v) * 1099511628211ull;
  for (int32_t v : decoder.mesh().positions) h = (h ^ static_cast<uint32_t>(v)) * 1099511628211ull;
  *hash = h;
  return ms;
}
