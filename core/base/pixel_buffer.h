// Large per-pixel arrays that are filled in parallel: a vector whose elements start
// uninitialised, so the first (parallel) write is also the first touch of each page instead of
// a serial zero-fill (an 8K frame is gigabytes of page faults).
#pragma once

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace morpho {

// Frame-sized buffers are asked for transparent huge pages (Linux, where THP is "madvise"): on
// this kind of (virtual) machine a 4 KiB page fault costs microseconds, and a 2 MiB page covers
// 512 of them. Measured: the Cryptomatte passes' buffers of a 256x256 frame cost 57 ms of page
// faults with 4 KiB pages.
inline constexpr size_t kHugePageBytes = size_t(1) << 21;
inline constexpr size_t kHugePageThresholdBytes = size_t(1) << 19;  // smaller buffers: the usual heap

// Freed frame-sized blocks are kept for the next buffer of the same size (a re-render, the next
// frame of an animation, the passes of the next render): fresh pages cost a page fault and the
// kernel's zeroing each, which on this kind of virtual machine was 0.15 s of a 0.4 s pass
// overhead (gold bug 384x384 with every pass; docs/PERFORMANCE.md). At most this many bytes are
// kept, the oldest blocks freed first.
inline constexpr size_t kPixelBufferCacheBytes = size_t(512) << 20;

namespace pixel_buffer_cache {
void* take(size_t bytes);           // a kept block of exactly `bytes`, or null
void give(void* p, size_t bytes);   // keeps the block (p from std::aligned_alloc), or frees it
size_t cached_bytes();
size_t set_limit(size_t bytes);     // returns the previous limit; frees what no longer fits
void release_beyond(size_t keep_bytes);  // frees the oldest blocks until at most keep_bytes stay
}  // namespace pixel_buffer_cache

template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kHugePageThresholdBytes) return std::allocator<T>::allocate(n);
    const size_t rounded = rounded_bytes(bytes);
    if (void* kept = pixel_buffer_cache::take(rounded)) return static_cast<T*>(kept);
    void* p = std::aligned_alloc(kHugePageBytes, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without THP the pages stay 4 KiB
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < kHugePageThresholdBytes) std::allocator<T>::deallocate(p, n);
    else pixel_buffer_cache::give(p, rounded_bytes(n * sizeof(T)));
  }
  static size_t rounded_bytes(size_t bytes) { return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes; }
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
