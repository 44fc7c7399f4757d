#include "shading/memory_image_input.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace morpho {
namespace {

namespace oiio = OIIO;

class MemoryImageInput final : public oiio::ImageInput {
 public:
  const char* format_name() const override { return "morpho_memory"; }
  bool open(const std::string& name, oiio::ImageSpec& newspec) override {
    pixels_ = MemoryRegistry::get().find(name);
    if (!pixels_) {
      errorfmt("no pixels registered as {}", name);
      return false;
    }
    const ImageDesc& d = pixels_->desc;
    m_spec = oiio::ImageSpec(d.width, d.height, d.channels, d.pixels_u8 ? oiio::TypeDesc::UINT8 : oiio::TypeDesc::FLOAT);
    newspec = m_spec;
    return true;
  }
  bool close() override {
    pixels_.reset();
    return true;
  }
  // OIIO's row 0 is the top; Blender's is the bottom.
  bool read_native_scanline(int subimage, int miplevel, int y, int z, void* data) override {
    if (!pixels_ || subimage != 0 || miplevel != 0 || y < 0 || y >= m_spec.height) return false;
    const ImageDesc& d = pixels_->desc;
    const size_t row = size_t(d.height - 1 - y), n = size_t(d.width) * size_t(d.channels);
    const bool alpha = d.channels == 2 || d.channels >= 4;
    const int alpha_channel = d.channels == 2 ? 1 : 3;
    if (d.pixels_u8) {
      auto* out = static_cast<uint8_t*>(data);
      std::memcpy(out, d.pixels_u8 + row * n, n);
      // Byte buffers are straight; Cycles premultiplies them in 8 bits (util_image_multiply_native).
      if (alpha && pixels_->associate) {
        for (int x = 0; x < d.width; ++x) {
          uint8_t* p = out + size_t(x) * size_t(d.channels);
          for (int c = 0; c < d.channels; ++c) {
            if (c != alpha_channel) p[c] = uint8_t((uint32_t(p[c]) * uint32_t(p[alpha_channel])) / 255u);
          }
        }
      }
      return true;
    }
    auto* out = static_cast<float*>(data);
    std::memcpy(out, d.pixels_f32 + row * n, n * sizeof(float));
    for (int x = 0; x < d.width; ++x) {
      float* p = out + size_t(x) * size_t(d.channels);
      bool finite = true;
      for (int c = 0; c < d.channels; ++c) finite &= std::isfinite(p[c]);
      if (!finite) {
        std::fill_n(p, d.channels, 0.0f);  // as Cycles: a pixel with any NaN/Inf becomes 0
        continue;
      }
      if (!alpha) continue;
      const float a = p[alpha_channel];
      for (int c = 0; c < d.channels; ++c) {
        if (c == alpha_channel) continue;
        if (pixels_->associate && !d.pixels_premultiplied) p[c] *= a;
        else if (!pixels_->associate && d.pixels_premultiplied && a != 0.0f && a != 1.0f) p[c] /= a;
      }
    }
    return true;
  }

 private:
  std::shared_ptr<const MemoryPixels> pixels_;
};

}  // namespace

MemoryRegistry& MemoryRegistry::get() {
  static MemoryRegistry registry;
  return registry;
}

void MemoryRegistry::add(const std::string& name, std::shared_ptr<const MemoryPixels> pixels) {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_[name] = std::move(pixels);
}

void MemoryRegistry::remove(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.erase(name);
}

std::shared_ptr<const MemoryPixels> MemoryRegistry::find(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = entries_.find(name);
  return it == entries_.end() ? nullptr : it->second;
}

oiio::ImageInput* create_memory_input() { return new MemoryImageInput; }

}  // namespace morpho
