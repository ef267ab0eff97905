// Heap accounting for the loader's memory tests and benchmarks: replaces every
// operator new and delete of the process so that live and peak heap bytes are
// known (as malloc_usable_size counts them: what a block really takes, at
// least what was asked for), and a loader Allocator that counts its own calls.
//
// It defines the replacement operators, so include it in exactly one source
// file of an executable (tests/loader_hostile_memory_test.cpp,
// bench/loader_bench.cpp).
#pragma once

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "pwmesh/loader.h"

namespace pwmesh::test {

inline std::atomic<size_t> gLiveHeapBytes{0}, gPeakHeapBytes{0};
// Failure injection: allocations are counted from 1, and allocation number
// gFailAllocation fails (throws std::bad_alloc, or returns null for the
// nothrow forms), and every later one too while gFailLater is set. 0: none fails.
inline std::atomic<size_t> gAllocationCount{0}, gFailAllocation{0};
inline std::atomic<bool> gFailLater{false};

// The heap's peak above what was live when the window opened.
struct HeapWindow {
  size_t base = gLiveHeapBytes.load();
  HeapWindow() { gPeakHeapBytes = base; }
  size_t peak() const { return gPeakHeapBytes.load() - base; }
  size_t held() const { return gLiveHeapBytes.load() - base; }  // live now, above the base
};

// The loader's allocation callback, counting the bytes it is asked for.
struct CountingAllocator {
  size_t live = 0, peak = 0, calls = 0;
  static void* allocate(void* user, size_t bytes, size_t alignment) {
    auto* self = static_cast<CountingAllocator*>(user);
    self->live += bytes;
    self->peak = std::max(self->peak, self->live);
    ++self->calls;
    return ::operator new(bytes, std::align_val_t(alignment), std::nothrow);
  }
  static void deallocate(void* user, void* p, size_t bytes) {
    static_cast<CountingAllocator*>(user)->live -= bytes;
    ::operator delete(p, std::align_val_t(16));
  }
  Allocator allocator() { return {&allocate, &deallocate, this}; }
};

namespace heap_detail {

inline void* track(void* p) {
  if (!p) return p;
  const size_t live = gLiveHeapBytes += malloc_usable_size(p);
  size_t peak = gPeakHeapBytes.load();
  while (live > peak && !gPeakHeapBytes.compare_exchange_weak(peak, live)) {
  }
  return p;
}
inline void untrack(void* p) {
  if (p) gLiveHeapBytes -= malloc_usable_size(p);
  std::free(p);
}
inline void* alignedMalloc(size_t n, size_t alignment) {
  const size_t count = ++gAllocationCount, failAt = gFailAllocation.load();
  if (failAt != 0 && (count == failAt || (count > failAt && gFailLater.load()))) return nullptr;
  if (alignment <= alignof(std::max_align_t)) return std::malloc(n ? n : 1);
  return std::aligned_alloc(alignment, (n + alignment - 1) / alignment * alignment);
}
inline void* allocateOrThrow(size_t n, size_t alignment) {
  void* p = track(alignedMalloc(n, alignment));
  if (!p) throw std::bad_alloc();
  return p;
}

}  // namespace heap_detail
}  // namespace pwmesh::test

void* operator new(size_t n) { return pwmesh::test::heap_detail::allocateOrThrow(n, 0); }
void* operator new[](size_t n) { return pwmesh::test::heap_detail::allocateOrThrow(n, 0); }
void* operator new(size_t n, std::align_val_t a) { return pwmesh::test::heap_detail::allocateOrThrow(n, size_t(a)); }
void* operator new[](size_t n, std::align_val_t a) { return pwmesh::test::heap_detail::allocateOrThrow(n, size_t(a)); }
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  return pwmesh::test::heap_detail::track(pwmesh::test::heap_detail::alignedMalloc(n, 0));
}
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return pwmesh::test::heap_detail::track(pwmesh::test::heap_detail::alignedMalloc(n, size_t(a)));
}
void operator delete(void* p) noexcept { pwmesh::test::heap_detail::untrack(p); }
void operator delete[](void* p) noexcept { pwmesh::test::heap_detail::untrack(p); }
void operator delete(void* p, size_t) noexcept { pwmesh::test::heap_detail::untrack(p); }
void operator delete[](void* p, size_t) noexcept { pwmesh::test::heap_detail::untrack(p); }
void operator delete(void* p, std::align_val_t) noexcept { pwmesh::test::heap_detail::untrack(p); }
void operator delete[](void* p, std::align_val_t) noexcept { pwmesh::test::heap_detail::untrack(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { pwmesh::test::heap_detail::untrack(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { pwmesh::test::heap_detail::untrack(p); }
