#include "base/pixel_buffer.h"

#include <gtest/gtest.h>

namespace morpho {
namespace {

// Frees every kept block, and restores the limit, around each test.
class PixelBufferCacheTest : public ::testing::Test {
 protected:
  void SetUp() override { pixel_buffer_cache::release_beyond(0); }
  void TearDown() override {
    pixel_buffer_cache::set_limit(kPixelBufferCacheBytes);
    pixel_buffer_cache::release_beyond(0);
  }
};

TEST_F(PixelBufferCacheTest, AFreedFrameBufferIsReusedByTheNextOfItsSize) {
  const size_t n = 3 * kHugePageBytes / sizeof(float) + 5;  // 4 huge pages once rounded
  const float* first;
  {
    PixelBuffer a;
    parallel_zero(a, n);
    first = a.data();
    a[7] = 3.0f;
  }
  EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 4 * kHugePageBytes);
  PixelBuffer b;
  parallel_zero(b, n);
  EXPECT_EQ(b.data(), first);  // no fresh pages: the same block
  EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 0u);
  EXPECT_EQ(b[7], 0.0f);  // zeroed again by parallel_zero
  PixelBuffer other;
  other.resize(2 * kHugePageBytes / sizeof(float));  // another size: a block of its own
  EXPECT_NE(other.data(), first);
}

TEST_F(PixelBufferCacheTest, KeepsAtMostItsLimitOldestFreedFirst) {
  pixel_buffer_cache::set_limit(3 * kHugePageBytes);
  const size_t one_page = kHugePageBytes / sizeof(float);
  const float* pc;
  {
    PixelBuffer c(one_page);
    pc = c.data();
    {
      PixelBuffer b(2 * one_page), a(one_page);
    }  // a freed, then b: both kept (3 pages)
    EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 3 * kHugePageBytes);
  }  // c: the oldest (a) makes room
  EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 3 * kHugePageBytes);
  PixelBuffer first(one_page);
  EXPECT_EQ(first.data(), pc);  // the newest block of its size
  EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 2 * kHugePageBytes);
  PixelBuffer second(one_page);  // a was freed: a fresh block, b stays kept
  EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 2 * kHugePageBytes);
  { PixelBuffer too_big(8 * one_page); }  // above the limit: freed, nothing evicted
  EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 2 * kHugePageBytes);
  pixel_buffer_cache::set_limit(kHugePageBytes);  // a lower limit frees what no longer fits
  EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 0u);
}

TEST_F(PixelBufferCacheTest, SmallBuffersUseTheHeap) {
  { PixelBuffer small(1000); }
  EXPECT_EQ(pixel_buffer_cache::cached_bytes(), 0u);
}

}  // namespace
}  // namespace morpho
