#include "shading/tile_cache.h"

#include <algorithm>

namespace morpho {

TileCache::~TileCache() = default;

void TileCache::clear() {
  levels_.clear();
  slots_.reset();
  buffer_.reset();
  slot_count_ = 0;
  slot_bytes_ = 0;
  next_unused_ = 0;
  hand_ = 0;
  allocated_slots_.store(0, std::memory_order_relaxed);
  reads_.store(0, std::memory_order_relaxed);
}

int TileCache::add_level(int tiles, size_t tile_bytes, TileReader read) {
  auto level = std::make_unique<Level>();
  level->tiles = tiles;
  level->tile_bytes = tile_bytes;
  level->read = std::move(read);
  level->slot_of = std::make_unique<std::atomic<int32_t>[]>(size_t(tiles));
  for (int i = 0; i < tiles; ++i) level->slot_of[size_t(i)].store(-1, std::memory_order_relaxed);
  levels_.push_back(std::move(level));
  return int(levels_.size()) - 1;
}

void TileCache::configure(int64_t budget_bytes) {
  slot_bytes_ = 0;
  for (const auto& level : levels_) slot_bytes_ = std::max(slot_bytes_, level->tile_bytes);
  slot_count_ = 0;
  slots_.reset();
  buffer_.reset();
  next_unused_ = hand_ = 0;
  allocated_slots_.store(0, std::memory_order_relaxed);
  reads_.store(0, std::memory_order_relaxed);
  int64_t tiles = 0;
  for (const auto& level : levels_) {
    for (int i = 0; i < level->tiles; ++i) level->slot_of[size_t(i)].store(-1, std::memory_order_relaxed);  // the slots go
    tiles += level->tiles;
  }
  if (levels_.empty() || slot_bytes_ == 0) return;
  // The budget covers the cache's own bookkeeping too (the tile -> slot tables and the slots'
  // states: at an 8 MiB limit with 16 images of 4096^2, 0.35 MiB of tables); no more slots than
  // tiles (the whole pyramid then fits), no fewer than kMinSlots.
  const int64_t bookkeeping = tiles * int64_t(sizeof(std::atomic<int32_t>));
  const int64_t per_slot = int64_t(slot_bytes_ + sizeof(Slot));
  slot_count_ = std::min(tiles, std::max(kMinSlots, (budget_bytes - bookkeeping) / per_slot));
  slot_count_ = std::max<int64_t>(slot_count_, std::min<int64_t>(tiles, kMinSlots));
  slots_ = std::make_unique<Slot[]>(size_t(slot_count_));
  // Uninitialised (new[] of a trivial type): the pages become resident as the slots are filled.
  buffer_.reset(new uint8_t[size_t(slot_count_) * slot_bytes_]);
  for (int64_t i = 0; i < slot_count_; ++i) slots_[size_t(i)].texels = buffer_.get() + size_t(i) * slot_bytes_;
}

int32_t TileCache::take_victim() const {
  if (next_unused_ < slot_count_) {
    allocated_slots_.fetch_add(1, std::memory_order_relaxed);
    return int32_t(next_unused_++);
  }
  // CLOCK: two sweeps at most (the first may only clear reference bits).
  for (int64_t step = 0; step < 2 * slot_count_ + 1; ++step) {
    const int64_t i = hand_;
    hand_ = hand_ + 1 == slot_count_ ? 0 : hand_ + 1;
    Slot& slot = slots_[size_t(i)];
    uint64_t state = slot.state.load(std::memory_order_relaxed);
    if ((state & kPinMask) != 0) continue;
    if (slot.used.load(std::memory_order_relaxed) != 0) {
      slot.used.store(0, std::memory_order_relaxed);
      continue;
    }
    // Empty it only if nobody pinned it in between (a reader's transient pin makes this fail).
    if (!slot.state.compare_exchange_strong(state, 0, std::memory_order_acq_rel)) continue;
    const uint64_t key = state >> kPinBits;
    if (key != 0) {
      const Level& old = *levels_[size_t((key >> 24) - 1)];
      old.slot_of[size_t(key & 0xFFFFFF)].store(-1, std::memory_order_relaxed);
    }
    return int32_t(i);
  }
  return -1;
}

const void* TileCache::pin_on_miss(int level, int tile, int32_t& slot) const {
  const Level& l = *levels_[size_t(level)];
  const uint64_t key = key_of(level, tile);
  std::lock_guard<std::mutex> lock(mutex_);
  // Another thread may have read it while this one waited.
  const int32_t held = l.slot_of[size_t(tile)].load(std::memory_order_acquire);
  if (held >= 0 && try_pin(held, key)) {
    slot = held;
    return slots_[size_t(held)].texels;
  }
  const int32_t v = take_victim();
  if (v < 0) return nullptr;
  Slot& s = slots_[size_t(v)];
  reads_.fetch_add(1, std::memory_order_relaxed);
  if (!l.read(tile, s.texels)) return nullptr;  // the slot stays empty
  s.used.store(1, std::memory_order_relaxed);
  // Publish the key with this thread's pin; readers' transient pins on the empty slot are kept
  // in the count (added, not stored) and dropped by them.
  s.state.fetch_add((key << kPinBits) + 1, std::memory_order_acq_rel);
  l.slot_of[size_t(tile)].store(v, std::memory_order_release);
  slot = v;
  return s.texels;
}

}  // namespace morpho
