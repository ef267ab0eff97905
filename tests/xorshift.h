// A small fixed pseudo-random generator for the mutation tests: xorshift64,
// the same sequence on every platform and standard library.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pwmesh::test {

struct XorShift {
  uint64_t state;
  uint64_t next() {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  }
  size_t below(size_t n) { return n ? static_cast<size_t>(next() % n) : 0; }
};

}  // namespace pwmesh::test
