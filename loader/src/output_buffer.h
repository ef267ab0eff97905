// A growable array of trivially copyable elements in memory from the user's
// Allocator: the loader's output buffers (positions, attributes, indices).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <new>
#include <string>
#include <type_traits>
#include <utility>

#include "pwmesh/loader.h"

namespace pwmesh::detail {

constexpr size_t kOutputAlignment = 16;

inline void* allocateBytes(const Allocator& a, size_t bytes) {
  if (a.allocate) return a.allocate(a.user, bytes, kOutputAlignment);
  return ::operator new(bytes, std::align_val_t(kOutputAlignment), std::nothrow);
}

inline void deallocateBytes(const Allocator& a, void* p, size_t bytes) {
  if (!p) return;
  if (a.deallocate) a.deallocate(a.user, p, bytes);
  else ::operator delete(p, std::align_val_t(kOutputAlignment));
}

template <class T>
class OutputBuffer {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  OutputBuffer() = default;
  explicit OutputBuffer(const Allocator& allocator) : allocator_(allocator) {}
  OutputBuffer(OutputBuffer&& o) noexcept { *this = std::move(o); }
  OutputBuffer& operator=(OutputBuffer&& o) noexcept {
    if (this != &o) {
      release();
      allocator_ = o.allocator_;
      data_ = std::exchange(o.data_, nullptr);
      size_ = std::exchange(o.size_, 0);
      capacity_ = std::exchange(o.capacity_, 0);
    }
    return *this;
  }
  OutputBuffer(const OutputBuffer&) = delete;
  OutputBuffer& operator=(const OutputBuffer&) = delete;
  ~OutputBuffer() { release(); }

  // Makes room for `count` elements; the ones held are kept. Grows by half
  // the capacity at least (so that level after level does not copy everything
  // each time), but never beyond max(count, limit): the caller passes the
  // stream's declared final size as the limit, so a hostile stream cannot make
  // the buffer larger than it declares. The caller has checked both against
  // the decode limits.
  Status reserve(size_t count, size_t limit = 0) {
    if (count <= capacity_) return Status::ok();
    const size_t geometric = capacity_ + capacity_ / 2;
    const size_t grown = std::max(count, std::min(geometric, limit));
    if (grown > SIZE_MAX / sizeof(T)) return Status(StatusCode::LimitExceeded, "output buffer size overflows");
    T* data = static_cast<T*>(allocateBytes(allocator_, grown * sizeof(T)));
    if (!data)
      return Status(StatusCode::LimitExceeded, "the allocator refused " + std::to_string(grown * sizeof(T)) + " bytes");
    if (size_) std::memcpy(data, data_, size_ * sizeof(T));
    deallocateBytes(allocator_, data_, capacity_ * sizeof(T));
    data_ = data;
    capacity_ = grown;
    return Status::ok();
  }
  // Sets the size within the capacity reserved (new elements are uninitialized).
  void resize(size_t count) { size_ = count <= capacity_ ? count : capacity_; }

  T* data() { return data_; }
  const T* data() const { return data_; }
  size_t size() const { return size_; }
  size_t capacityBytes() const { return capacity_ * sizeof(T); }
  T& operator[](size_t i) { return data_[i]; }

 private:
  void release() {
    deallocateBytes(allocator_, data_, capacity_ * sizeof(T));
    data_ = nullptr;
    size_ = capacity_ = 0;
  }

  Allocator allocator_;
  T* data_ = nullptr;
  size_t size_ = 0;
  size_t capacity_ = 0;
};

}  // namespace pwmesh::detail
