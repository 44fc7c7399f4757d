#include "base/pixel_buffer.h"

#include <cstdlib>
#include <deque>
#include <mutex>

namespace morpho {
namespace {

struct CachedBlock {
  void* p;
  size_t bytes;
};

// The blocks kept, oldest first, and their total size. Never destroyed (a buffer may be freed
// by a static's destructor after this file's statics would be).
struct BlockCache {
  std::mutex mutex;
  std::deque<CachedBlock> blocks;
  size_t bytes = 0;
  size_t limit = kPixelBufferCacheBytes;
};

BlockCache& cache() {
  static BlockCache* c = new BlockCache;
  return *c;
}

}  // namespace

namespace pixel_buffer_cache {

void* take(size_t bytes) {
  BlockCache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  // The newest block of this size: the one most likely still in the caches of the machine.
  for (auto it = c.blocks.rbegin(); it != c.blocks.rend(); ++it) {
    if (it->bytes != bytes) continue;
    void* p = it->p;
    c.bytes -= bytes;
    c.blocks.erase(std::next(it).base());
    return p;
  }
  return nullptr;
}

void give(void* p, size_t bytes) {
  std::deque<CachedBlock> evicted;
  {
    BlockCache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    if (bytes > c.limit) {
      evicted.push_back({p, bytes});
    } else {
      while (c.bytes + bytes > c.limit) {
        c.bytes -= c.blocks.front().bytes;
        evicted.push_back(c.blocks.front());
        c.blocks.pop_front();
      }
      c.blocks.push_back({p, bytes});
      c.bytes += bytes;
    }
  }
  for (const CachedBlock& b : evicted) std::free(b.p);  // outside the lock: munmap takes time
}

size_t cached_bytes() {
  BlockCache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.bytes;
}

size_t set_limit(size_t bytes) {
  BlockCache& c = cache();
  size_t previous;
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    previous = c.limit;
    c.limit = bytes;
  }
  release_beyond(bytes);
  return previous;
}

void release_beyond(size_t keep_bytes) {
  std::deque<CachedBlock> evicted;
  {
    BlockCache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    while (c.bytes > keep_bytes) {
      c.bytes -= c.blocks.front().bytes;
      evicted.push_back(c.blocks.front());
      c.blocks.pop_front();
    }
  }
  for (const CachedBlock& b : evicted) std::free(b.p);
}

}  // namespace pixel_buffer_cache
}  // namespace morpho
