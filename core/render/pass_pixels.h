// One resolved pass's pixels: a range of the pass film's one frame block, which every pass of
// the render shares (render/pass_film.h). Fresh memory costs a page fault and the kernel's
// zeroing per page, and frame-sized buffers are on 2 MiB transparent huge pages
// (base/pixel_buffer.h) that fault whole: a 1-channel pass of a 384x384 frame (0.59 MB) in a
// buffer of its own faulted 2 MiB, a 4-channel Cryptomatte level (2.36 MB) 4 MiB, so every pass
// at once faulted 124 MB for 81 MB of pixels (gold bug, docs/PERFORMANCE.md, session 13). In one
// block the passes fault their own bytes, rounded once. The block lives while any of its passes
// does (a Python array keeps its pass's block).
#pragma once

#include <cstddef>
#include <memory>

#include "base/pixel_buffer.h"

namespace morpho {

class PassPixels {
 public:
  PassPixels() = default;
  PassPixels(std::shared_ptr<PixelBuffer> block, float* first, size_t count)
      : block_(std::move(block)), first_(first), count_(count) {}
  // A pass of its own (tests, a single buffer).
  explicit PassPixels(PixelBuffer pixels)
      : block_(std::make_shared<PixelBuffer>(std::move(pixels))), first_(block_->data()), count_(block_->size()) {}

  float* data() const { return first_; }
  size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  float* begin() const { return first_; }
  float* end() const { return first_ + count_; }
  float& operator[](size_t i) const { return first_[i]; }
  // What keeps the pixels alive (the block of every pass of the render).
  const std::shared_ptr<PixelBuffer>& block() const { return block_; }

 private:
  std::shared_ptr<PixelBuffer> block_;
  float* first_ = nullptr;
  size_t count_ = 0;
};

}  // namespace morpho
