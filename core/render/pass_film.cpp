#include "render/pass_film.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "color/colorimetry.h"
#include "render/cryptomatte.h"

namespace morpho {
namespace {

constexpr PassKind kCryptoKinds[3] = {PassKind::CryptoObject, PassKind::CryptoMaterial, PassKind::CryptoAsset};

// The colour pass a Direct or Indirect light pass is divided by (Cycles' divide_type).
bool color_pass_of(PassKind kind, PassKind& color) {
  switch (kind) {
    case PassKind::DiffuseDirect:
    case PassKind::DiffuseIndirect: color = PassKind::DiffuseColor; return true;
    case PassKind::GlossyDirect:
    case PassKind::GlossyIndirect: color = PassKind::GlossyColor; return true;
    case PassKind::TransmissionDirect:
    case PassKind::TransmissionIndirect: color = PassKind::TransmissionColor; return true;
    default: return false;
  }
}

// Cycles' safe_divide_even_color (util/math_float3.h): component-wise a / b, and where b has a
// zero component the quotient borrows the others' so a grey light stays grey.
Rgb divide_even(Rgb a, Rgb b) {
  Rgb q((b.r != 0.0f) ? a.r / b.r : 0.0f, (b.g != 0.0f) ? a.g / b.g : 0.0f, (b.b != 0.0f) ? a.b / b.b : 0.0f);
  if (b.r == 0.0f) {
    if (b.g == 0.0f) q.r = q.g = q.b;
    else if (b.b == 0.0f) q.r = q.b = q.g;
    else q.r = 0.5f * (q.g + q.b);
  } else if (b.g == 0.0f) {
    if (b.b == 0.0f) q.g = q.b = q.r;
    else q.g = 0.5f * (q.r + q.b);
  } else if (b.b == 0.0f) {
    q.b = 0.5f * (q.r + q.g);
  }
  return q;
}

std::string two_digits(int i) { return std::string(1, char('0' + i / 10)) + char('0' + i % 10); }

}  // namespace

PassFilm::PassFilm(int width, int height, const PassSettings& settings, const SpectralBasis* basis, bool keep_parts)
    : width_(width), height_(height), basis_(basis), keep_parts_(basis != nullptr && keep_parts) {
  const size_t n = size_t(width) * height;
  crypto_slots_ = 2 * ((std::clamp(settings.cryptomatte_levels, 1, kMaxCryptomatteLevels) + 1) / 2);
  std::vector<PassKind> kinds = settings.passes;
  // Direct and Indirect light are stored with their lobe colour and divided by it at resolve,
  // so the colour is accumulated even when it is not asked for.
  for (PassKind k : settings.passes) {
    PassKind color;
    if (color_pass_of(k, color) && std::find(kinds.begin(), kinds.end(), color) == kinds.end()) kinds.push_back(color);
  }
  std::sort(kinds.begin(), kinds.end());
  kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
  buffers_.reserve(kinds.size());
  for (PassKind k : kinds) {
    const PassInfo& info = pass_info(k);
    Buffer b{k};
    if (info.rule == PassRule::Cryptomatte) b.stride = 2 * crypto_slots_;
    else if (info.light) b.stride = (keep_parts_ && !is_color_pass(k)) ? 6 : 3;
    else b.stride = info.channels();
    parallel_zero(b.data, n * size_t(b.stride));
    needs_centre_ |= info.rule == PassRule::CentreSample;
    needs_samples_ |= info.rule != PassRule::CentreSample;
    if (info.light) light_mask_ |= light_pass_bit(k);
    buffers_.push_back(std::move(b));
  }
  for (Buffer& b : buffers_) by_kind_[int(b.kind)] = &b;
  requested_ = settings.passes;
  if (needs_samples_) count_.assign(n, 0u);
}

PassFilm::Buffer* PassFilm::find(PassKind kind) { return by_kind_[int(kind)]; }
const PassFilm::Buffer* PassFilm::find(PassKind kind) const { return by_kind_[int(kind)]; }

void PassFilm::add_centre(int x, int y, const PrimaryData& d) {
  const size_t i = size_t(y) * width_ + x;
  // Misses keep the zeros the buffers start with (Cycles' background values; Depth's 0 reads as
  // 1e10 at resolve).
  if (!d.hit) return;
  if (Buffer* b = find(PassKind::Depth)) b->data[i] = d.depth;
  if (Buffer* b = find(PassKind::Position)) {
    b->data[3 * i] = d.position.x;
    b->data[3 * i + 1] = d.position.y;
    b->data[3 * i + 2] = d.position.z;
  }
  if (Buffer* b = find(PassKind::ObjectIndex)) b->data[i] = d.object_index;
  if (Buffer* b = find(PassKind::MaterialIndex)) b->data[i] = d.material_index;
}

void PassFilm::add_sample(int x, int y, const PrimaryData& d, const PassContributions* light,
                          const PathWavelengths* wavelengths) {
  if (!needs_samples_) return;
  const size_t i = size_t(y) * width_ + x;
  ++count_[i];
  if (d.hit) {
    if (Buffer* b = find(PassKind::Mist)) b->data[i] += 1.0f - d.mist;  // Cycles accumulates 1 - mist
    if (Buffer* b = find(PassKind::Normal)) {
      for (int c = 0; c < 3; ++c) b->data[3 * i + c] += d.normal[c];
    }
    if (Buffer* b = find(PassKind::UV)) {
      for (int c = 0; c < 3; ++c) b->data[3 * i + c] += d.uv[c];
    }
    // Vector: a static scene moves by 0 (the motion itself comes with the camera's motion work).
    for (int t = 0; t < 3; ++t) {
      if (Buffer* b = find(kCryptoKinds[t])) cryptomatte_add(&b->data[i * size_t(b->stride)], crypto_slots_, d.crypto[t], 1.0f);
    }
  }
  if (!light) return;
  uint32_t written = light->written();
  while (written) {
    const PassKind kind = PassKind(kFirstLightPass + __builtin_ctz(written));
    written &= written - 1;
    Buffer* b = find(kind);
    if (!b) continue;
    const Radiance& r = light->value(kind);
    float* dst = &b->data[i * size_t(b->stride)];
    Rgb rgb = r.rgb;
    if (basis_ && r.has_spectral()) {
      SampledSpectrum spectral = r.spectral;
      basis_->clamp_nonnegative(spectral);
      const Vec3 xyz = basis_->xyz(spectral, wavelengths);
      if (b->stride == 6) {
        dst[3] += xyz.x;
        dst[4] += xyz.y;
        dst[5] += xyz.z;
      } else {
        rgb += linear_srgb_from_xyz(xyz);
      }
    }
    dst[0] += rgb.r;
    dst[1] += rgb.g;
    dst[2] += rgb.b;
  }
}

std::vector<NamedPass> PassFilm::resolve(bool rows_bottom_up) const {
  std::vector<NamedPass> out;
  auto for_each_pixel = [&](auto&& body) {
    tbb::parallel_for(0, height_, [&](int y) {
      const int out_y = rows_bottom_up ? height_ - 1 - y : y;
      for (int x = 0; x < width_; ++x) body(size_t(y) * width_ + x, size_t(out_y) * width_ + x);
    });
  };
  auto inverse_count = [&](size_t i) { return count_[i] ? 1.0f / float(count_[i]) : 0.0f; };
  std::vector<PassKind> kinds = requested_;
  std::sort(kinds.begin(), kinds.end());
  for (PassKind kind : kinds) {
    const PassInfo& info = pass_info(kind);
    const Buffer& b = *find(kind);
    if (info.light) {
      resolve_light(kind, out, rows_bottom_up);
      continue;
    }
    if (info.rule == PassRule::Cryptomatte) {
      // Ranks sorted by coverage, weights as fractions of the pixel's samples; two ranks per pass.
      const int passes = crypto_slots_ / 2;
      const size_t first = out.size();
      for (int p = 0; p < passes; ++p) out.push_back({info.name + two_digits(p), info.channel_ids, PixelBuffer(size_t(width_) * height_ * 4)});
      for_each_pixel([&](size_t i, size_t o) {
        float slots[2 * kMaxCryptomatteLevels + 2];
        std::copy_n(&b.data[i * size_t(b.stride)], b.stride, slots);
        cryptomatte_sort(slots, crypto_slots_);
        const float inv = inverse_count(i);
        for (int s = 0; s < crypto_slots_; ++s) {
          float* dst = &out[first + size_t(s / 2)].pixels[4 * o + 2 * size_t(s % 2)];
          dst[0] = slots[2 * s];
          dst[1] = slots[2 * s + 1] * inv;
        }
      });
      continue;
    }
    const int channels = info.channels();
    NamedPass pass{info.name, info.channel_ids, PixelBuffer(size_t(width_) * height_ * size_t(channels))};
    for_each_pixel([&](size_t i, size_t o) {
      const float* src = &b.data[i * size_t(b.stride)];
      float* dst = &pass.pixels[o * size_t(channels)];
      switch (info.rule) {
        case PassRule::CentreSample:
          std::copy_n(src, channels, dst);
          if (kind == PassKind::Depth && src[0] == 0.0f) dst[0] = 1e10f;  // Cycles: no hit reads as 1e10
          break;
        case PassRule::Mist: dst[0] = std::clamp(1.0f - src[0] * inverse_count(i), 0.0f, 1.0f); break;
        default: {
          const float inv = inverse_count(i);
          for (int c = 0; c < channels; ++c) dst[c] = src[c] * inv;
        }
      }
    });
    out.push_back(std::move(pass));
  }
  return out;
}

void PassFilm::resolve_light(PassKind kind, std::vector<NamedPass>& out, bool rows_bottom_up) const {
  const PassInfo& info = pass_info(kind);
  const Buffer& b = *find(kind);
  PassKind color_kind;
  const Buffer* color = color_pass_of(kind, color_kind) ? find(color_kind) : nullptr;
  const bool parts = b.stride == 6;
  const size_t n = size_t(width_) * height_;
  NamedPass total{info.name, "RGB", PixelBuffer(n * 3)};
  NamedPass rgb_part{std::string("Morpho ") + info.name + " RGB Part", "RGB", PixelBuffer(parts ? n * 3 : 0)};
  NamedPass spectral_part{std::string("Morpho ") + info.name + " Spectral Part", "RGB", PixelBuffer(parts ? n * 3 : 0)};
  tbb::parallel_for(0, height_, [&](int y) {
    const int out_y = rows_bottom_up ? height_ - 1 - y : y;
    for (int x = 0; x < width_; ++x) {
      const size_t i = size_t(y) * width_ + x, o = size_t(out_y) * width_ + x;
      const float inv = count_[i] ? 1.0f / float(count_[i]) : 0.0f;
      const float* src = &b.data[i * size_t(b.stride)];
      Rgb rgb(src[0] * inv, src[1] * inv, src[2] * inv);
      Rgb spectral = parts ? linear_srgb_from_xyz(Vec3(src[3], src[4], src[5]) * inv) : Rgb(0.0f);
      if (color) {
        const float* c = &color->data[3 * i];
        const Rgb weight(c[0] * inv, c[1] * inv, c[2] * inv);
        rgb = divide_even(rgb, weight);
        spectral = divide_even(spectral, weight);
      }
      const Rgb sum = rgb + spectral;
      for (int k = 0; k < 3; ++k) {
        total.pixels[3 * o + k] = sum[k];
        if (parts) {
          rgb_part.pixels[3 * o + k] = rgb[k];
          spectral_part.pixels[3 * o + k] = spectral[k];
        }
      }
    }
  });
  out.push_back(std::move(total));
  if (parts) {
    out.push_back(std::move(rgb_part));
    out.push_back(std::move(spectral_part));
  }
}

}  // namespace morpho
