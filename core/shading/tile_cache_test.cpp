// The image table's tile cache: tiles read once while held, evicted by the CLOCK rule within
// the slots the budget gives, never while pinned, and what a pin returns is the tile asked for,
// also while two threads evict each other's tiles.
#include "shading/tile_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

namespace morpho {
namespace {

constexpr size_t kTileBytes = 64;

// A level whose tile i holds the bytes (i, i + 1, ...) mod 251, the read counted.
int add_numbered_level(TileCache& cache, int tiles, std::atomic<int>& reads) {
  return cache.add_level(tiles, kTileBytes, [&reads](int tile, void* texels) {
    auto* bytes = static_cast<uint8_t*>(texels);
    for (size_t i = 0; i < kTileBytes; ++i) bytes[i] = uint8_t((size_t(tile) + i) % 251u);
    reads.fetch_add(1);
    return true;
  });
}

bool holds_tile(const void* texels, int tile) {
  const auto* bytes = static_cast<const uint8_t*>(texels);
  for (size_t i = 0; i < kTileBytes; ++i) {
    if (bytes[i] != uint8_t((size_t(tile) + i) % 251u)) return false;
  }
  return true;
}

TEST(TileCache, TilesAreReadOnceWhileHeldAndEvictedWithinTheBudget) {
  TileCache cache;
  std::atomic<int> reads{0};
  const int level = add_numbered_level(cache, 100, reads);
  const int64_t budget = 3000;  // the tables, then some 30 slots for 100 tiles
  cache.configure(budget);
  ASSERT_GE(cache.slot_count(), 10);
  ASSERT_LT(cache.slot_count(), 50);
  for (int round = 0; round < 3; ++round) {
    for (int tile = 0; tile < 10; ++tile) {
      int32_t slot = -1;
      const void* texels = cache.pin(level, tile, slot);
      ASSERT_NE(texels, nullptr);
      EXPECT_TRUE(holds_tile(texels, tile));
      cache.unpin(slot);
    }
  }
  EXPECT_EQ(reads.load(), 10);  // 10 tiles fit: read once each
  for (int tile = 0; tile < 100; ++tile) {
    int32_t slot = -1;
    const void* texels = cache.pin(level, tile, slot);
    ASSERT_NE(texels, nullptr);
    EXPECT_TRUE(holds_tile(texels, tile)) << tile;
    cache.unpin(slot);
  }
  EXPECT_EQ(reads.load(), 100);
  EXPECT_EQ(cache.bytes(), cache.slot_count() * int64_t(kTileBytes));
  EXPECT_LE(cache.bytes(), budget);
  // A smaller budget (a new limit) drops the tiles: none is found in a slot that is gone.
  cache.configure(0);
  ASSERT_EQ(cache.slot_count(), TileCache::kMinSlots);
  for (int tile = 99; tile >= 0; --tile) {
    int32_t slot = -1;
    const void* texels = cache.pin(level, tile, slot);
    ASSERT_NE(texels, nullptr);
    EXPECT_TRUE(holds_tile(texels, tile)) << tile;
    EXPECT_LT(slot, TileCache::kMinSlots);
    cache.unpin(slot);
  }
  EXPECT_EQ(cache.reads(), 100);  // counted from the new configuration
  EXPECT_EQ(reads.load(), 200);
}

TEST(TileCache, APinnedTileIsNeverEvicted) {
  TileCache cache;
  std::atomic<int> reads{0};
  const int level = add_numbered_level(cache, 100, reads);
  cache.configure(0);  // the minimum: kMinSlots
  ASSERT_EQ(cache.slot_count(), TileCache::kMinSlots);
  std::vector<int32_t> slots;
  for (int tile = 0; tile < TileCache::kMinSlots; ++tile) {
    int32_t slot = -1;
    ASSERT_NE(cache.pin(level, tile, slot), nullptr);
    slots.push_back(slot);
  }
  int32_t slot = -1;
  EXPECT_EQ(cache.pin(level, 50, slot), nullptr);  // every slot pinned: the caller reads elsewhere
  cache.unpin(slots[3]);
  const void* texels = cache.pin(level, 50, slot);
  ASSERT_NE(texels, nullptr);
  EXPECT_TRUE(holds_tile(texels, 50));
  EXPECT_EQ(slot, slots[3]);  // the only unpinned slot
  for (int tile = 0; tile < TileCache::kMinSlots; ++tile) {
    if (tile == 3) continue;
    int32_t again = -1;
    const void* held = cache.pin(level, tile, again);  // still there: pinned while 50 came in
    EXPECT_TRUE(holds_tile(held, tile));
    EXPECT_EQ(again, slots[size_t(tile)]);
    cache.unpin(again);
  }
}

TEST(TileCache, TwoThreadsEvictingEachOthersTilesAlwaysReadTheTileTheyPinned) {
  TileCache cache;
  std::atomic<int> reads{0};
  const int a = add_numbered_level(cache, 300, reads), b = add_numbered_level(cache, 50, reads);
  cache.configure(24 * int64_t(kTileBytes));  // below the tables' size: kMinSlots
  std::atomic<int> wrong{0}, missing{0};
  auto work = [&](uint32_t seed) {
    for (int i = 0; i < 200000; ++i) {
      seed = seed * 1664525u + 1013904223u;
      const int level = (seed >> 30) == 0 ? b : a;
      const int tile = int((seed >> 8) % (level == a ? 300u : 50u));
      int32_t slot = -1;
      const void* texels = cache.pin(level, tile, slot);
      if (texels == nullptr) {
        missing.fetch_add(1);
        continue;
      }
      wrong.fetch_add(holds_tile(texels, tile) ? 0 : 1);
      cache.unpin(slot);
    }
  };
  std::thread one(work, 1u), two(work, 2u);
  one.join();
  two.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(missing.load(), 0);  // 2 threads pin 1 tile each of 16 slots
  EXPECT_GT(reads.load(), 1000);  // they did evict
  EXPECT_LE(cache.bytes(), TileCache::kMinSlots * int64_t(kTileBytes));
}

}  // namespace
}  // namespace morpho
