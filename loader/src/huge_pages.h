// A hint that a large buffer be backed by huge pages (2 MB on x86-64 Linux),
// where the system gives them only on request (transparent_hugepage set to
// "madvise", Debian's default). On a mesh of millions of triangles the
// decoder's walks reach all over its positions, triangles and twins; with
// 4 kB pages nearly every such step misses the TLB as well as the cache.
#pragma once

#include <cstddef>
#include <vector>

namespace pwmesh::codec {

// Asks for huge pages over the whole 2 MB pages inside [data, data + bytes),
// when there are at least two. Only a hint: where the system has no such
// call (or refuses), nothing changes, and the decoded bytes never do.
void adviseHugePages(const void* data, size_t bytes);

// v.reserve(n), with the hint on the new block when it had to grow (an
// unchanged block was advised when it was made).
template <class T>
void reserveWithHugePages(std::vector<T>& v, size_t n) {
  if (v.capacity() >= n) return;
  v.reserve(n);
  adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace pwmesh::codec
