// A bounded cache of image tiles for the image table's own lookups (shading/image_table.cpp) of
// the MIP levels it does not hold whole: the finest levels of large images (a 4096^2 floor's
// levels 0-1 near the camera), read tile by tile from the tiled copy (shading/tiled_texture.h) on
// first touch. OpenImageIO's ImageCache served these lookups at ~1 us each (tile find, micro-cache,
// its sampling) against ~0.13 us for a resident level (docs/PERFORMANCE.md, textures speed); here a
// lookup pins the one to four tiles its texels lie in and reads them with the resident levels' own
// arithmetic.
//
// Memory: `slots` buffers of one size (the largest tile of the levels registered), allocated on
// first use and never freed while the cache is configured, so eviction reuses a buffer in place:
// no freed tiles for malloc to keep in the render threads' arenas (which cost OIIO's cache 20-25 %
// above its limit, bench/textures_memory.py), and what is held is at most slots x slot bytes.
//
// Threads: lookups pin and unpin without a lock: a slot's state word holds the key of the tile it
// holds and a pin count; a reader adds a pin and keeps it only if the key is the one it wants. A
// miss takes the cache's mutex, evicts an unpinned slot by the CLOCK rule (second chance for tiles
// used since the hand last passed) through a compare-and-swap from (key, 0 pins) to (empty, 0),
// reads the tile and publishes it. A reader holding a stale slot index sees another key and drops
// its pin, so a slot's buffer is never written while a reader that kept its pin reads it.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace morpho {

class TileCache {
 public:
  // Fills one tile (the level's tile number `tile`, texels contiguous in a full tile's layout) into
  // `texels`; false when it cannot (the lookup then goes through OpenImageIO). Called with the
  // cache's mutex held: one read at a time.
  using TileReader = std::function<bool(int tile, void* texels)>;

  // At least this many slots whatever the budget: the lookups of the render threads pin up to 4
  // tiles each at once (bilinear and bicubic reads of tiles at least 4 texels wide), and a
  // lookup that finds every slot pinned goes through OpenImageIO instead.
  static constexpr int64_t kMinSlots = 16;

  TileCache() = default;
  TileCache(const TileCache&) = delete;
  TileCache& operator=(const TileCache&) = delete;
  ~TileCache();

  // Drops every level and tile (not while lookups run).
  void clear();
  // A level of `tiles` tiles of `tile_bytes` each; returns its number for pin(). Before configure().
  int add_level(int tiles, size_t tile_bytes, TileReader read);
  // Sizes the slots to at most `budget_bytes` (kMinSlots at least), the tables and slot states
  // included. After the levels are added; again (not while lookups run) drops every tile.
  void configure(int64_t budget_bytes);
  int levels() const { return int(levels_.size()); }
  // Bytes of tile buffers allocated now.
  int64_t bytes() const { return allocated_slots_.load(std::memory_order_relaxed) * int64_t(slot_bytes_); }
  int64_t slot_count() const { return slot_count_; }
  size_t slot_bytes() const { return slot_bytes_; }

  // The texels of `level`'s tile `tile`, read now if not held; null when it cannot be read or every
  // slot is pinned. `slot` is what unpin() takes.
  const void* pin(int level, int tile, int32_t& slot) const {
    const Level& l = *levels_[size_t(level)];
    const uint64_t key = key_of(level, tile);
    const int32_t s = l.slot_of[size_t(tile)].load(std::memory_order_acquire);
    if (s >= 0 && try_pin(s, key)) {
      slot = s;
      return slots_[size_t(s)].texels;
    }
    return pin_on_miss(level, tile, slot);
  }
  void unpin(int32_t slot) const { slots_[size_t(slot)].state.fetch_sub(1, std::memory_order_release); }

  // Tile reads since configure() (tests, diagnostics).
  int64_t reads() const { return reads_.load(std::memory_order_relaxed); }

 private:
  static constexpr int kPinBits = 24;  // the state word: key << kPinBits | pins
  static constexpr uint64_t kPinMask = (uint64_t(1) << kPinBits) - 1;
  // Keys: (level + 1) << 24 | tile, never 0 (0 is an empty slot).
  static uint64_t key_of(int level, int tile) { return (uint64_t(level) + 1) << 24 | uint64_t(tile); }

  struct Level {
    int tiles = 0;
    size_t tile_bytes = 0;
    TileReader read;
    std::unique_ptr<std::atomic<int32_t>[]> slot_of;  // tile -> slot holding it, -1: none
  };
  struct Slot {
    std::atomic<uint64_t> state{0};
    std::atomic<uint8_t> used{0};  // the CLOCK rule's reference bit
    uint8_t* texels = nullptr;     // into buffer_, written only while the slot is empty and unpinned
  };

  bool try_pin(int32_t s, uint64_t key) const {
    Slot& slot = slots_[size_t(s)];
    const uint64_t before = slot.state.fetch_add(1, std::memory_order_acquire);
    if ((before >> kPinBits) == key) {
      if (slot.used.load(std::memory_order_relaxed) == 0) slot.used.store(1, std::memory_order_relaxed);
      return true;
    }
    slot.state.fetch_sub(1, std::memory_order_release);
    return false;
  }
  const void* pin_on_miss(int level, int tile, int32_t& slot) const;
  int32_t take_victim() const;  // with mutex_ held: an empty, unpinned slot, or -1

  std::vector<std::unique_ptr<Level>> levels_;
  std::unique_ptr<Slot[]> slots_;
  std::unique_ptr<uint8_t[]> buffer_;  // slot_count_ x slot_bytes_, its pages touched as slots are first used
  int64_t slot_count_ = 0;
  size_t slot_bytes_ = 0;
  mutable std::mutex mutex_;
  mutable int64_t next_unused_ = 0;  // slots never used yet: [next_unused_, slot_count_)
  mutable int64_t hand_ = 0;
  mutable std::atomic<int64_t> allocated_slots_{0};
  mutable std::atomic<int64_t> reads_{0};
};

}  // namespace morpho
