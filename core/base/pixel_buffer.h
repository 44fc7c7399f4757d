// Large per-pixel arrays that are filled in parallel: a vector whose elements start
// uninitialised, so the first (parallel) write is also the first touch of each page instead of
// a serial zero-fill (an 8K frame is gigabytes of page faults).
#pragma once

#include <tbb/parallel_for.h>

#include <algorithm>
#include <memory>
#include <vector>

namespace morpho {

template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialise: no zeroing for float
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

using PixelBuffer = std::vector<float, UninitializedAllocator<float>>;

// Sizes and zero-fills in parallel, so the pages are first touched by many threads.
inline void parallel_zero(PixelBuffer& buffer, size_t size) {
  buffer.resize(size);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
    std::fill(buffer.begin() + std::ptrdiff_t(r.begin()), buffer.begin() + std::ptrdiff_t(r.end()), 0.0f);
  });
}

}  // namespace morpho
