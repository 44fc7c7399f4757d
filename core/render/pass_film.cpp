#include "render/pass_film.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>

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

// Whether a light pass's pixel resolves to +0 without the arithmetic: its RGB (and XYZ) sums are
// +0 (every bit 0: no sample wrote it, the sums start at +0), and the colour it is divided by
// (if any) is not negative, not NaN. Then rgb = +0 * inv = +0; the XYZ part's RGB is +0 too
// (each row of the XYZ -> RGB matrix has a positive entry, and +0 + -0 = +0); +0 / w = +0 for
// w > 0, and divide_even's zero components borrow the others' +0; their sum is +0. So the
// outputs are the +0 the RGB and XYZ sums already hold, bit for bit what the arithmetic gives.
bool unwritten(const float* rgb, const float* xyz, const float* color) {
  uint32_t bits[3], any = 0;
  std::memcpy(bits, rgb, sizeof bits);
  any |= bits[0] | bits[1] | bits[2];
  if (xyz) {
    std::memcpy(bits, xyz, sizeof bits);
    any |= bits[0] | bits[1] | bits[2];
  }
  if (any != 0) return false;
  if (color) {
    for (int c = 0; c < 3; ++c)
      if (!(color[c] >= 0.0f) || std::signbit(color[c])) return false;
  }
  return true;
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
  // Where each level lies in the one block (render/pass_pixels.h), each on a 64-byte line; the
  // light passes' totals last, as resolve_lights writes every pixel of them (not zeroed). Each
  // level starts one line further along the cache's sets than the last: a frame of n pixels with
  // n a multiple of 1024 (384x384, 256x256) puts pixel i of every level of one stride on the same
  // set otherwise (n * 12 bytes is a multiple of 4 KiB), and add_pixel and resolve_lights touch
  // pixel i of some thirty levels at once, more than the L1's 8 or 12 ways.
  const auto line_floats = [](size_t floats) { return (floats + 15) / 16 * 16 + 16; };
  std::vector<std::vector<size_t>> level_offsets;
  std::vector<size_t> total_offsets;
  size_t sums_floats = 0;
  for (PassKind k : kinds) {
    const PassInfo& info = pass_info(k);
    Buffer b{k};
    int levels = 1;
    if (info.rule == PassRule::Cryptomatte) levels = crypto_slots_ / 2;
    if (info.light) {
      b.stride = (keep_parts_ && has_parts(k)) ? 6 : 3;
      b.offset = light_stride_;
      light_stride_ += b.stride;
      levels = b.stride / 3;  // its RGB sums, and its XYZ sums where it keeps the parts
    } else {
      b.stride = info.channels();
    }
    b.level_floats = n * size_t(info.light ? 3 : b.stride);
    level_offsets.emplace_back();
    for (int l = 0; l < levels; ++l) {
      level_offsets.back().push_back(sums_floats);
      sums_floats += line_floats(b.level_floats);
    }
    needs_centre_ |= info.rule == PassRule::CentreSample;
    needs_samples_ |= info.rule != PassRule::CentreSample;
    if (info.light) light_mask_ |= light_pass_bit(k);
    buffers_.push_back(std::move(b));
  }
  size_t block_floats = sums_floats;
  for (const Buffer& b : buffers_) {
    total_offsets.push_back(block_floats);
    if (b.stride == 6) block_floats += line_floats(n * 3);
  }
  block_ = std::make_shared<PixelBuffer>();
  block_->resize(block_floats);  // uninitialised: the sums are zeroed below, in parallel
  float* const block = block_->data();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, sums_floats, 1 << 16), [&](const tbb::blocked_range<size_t>& r) {
    std::fill(block + r.begin(), block + r.end(), 0.0f);
  });
  for (size_t j = 0; j < buffers_.size(); ++j) {
    Buffer& b = buffers_[j];
    for (size_t offset : level_offsets[j]) b.levels.push_back(block + offset);
    if (b.stride == 6) b.total = block + total_offsets[j];
    by_kind_[int(b.kind)] = &b;
    base_[int(b.kind)] = b.levels[0];
    if (pass_info(b.kind).light) light_buffers_.push_back(&b);
  }
  requested_ = settings.passes;
  // Sampled spectra sum bin by bin into the same XYZ (xyz_from_sampled is linear, no clamp, no
  // per-sample wavelengths): a pixel's samples add 16 floats per pass instead of an XYZ each.
  sum_spectra_ = basis_ && basis_->settings().representation == SpectralRepresentation::Sampled;
  pixel_light_floats_ = light_stride_;
  std::fill(std::begin(spectrum_offset_), std::end(spectrum_offset_), -1);
  for (const Buffer& b : buffers_) {
    if (sum_spectra_ && pass_info(b.kind).light && has_parts(b.kind)) {
      spectrum_offset_[int(b.kind)] = pixel_light_floats_;
      pixel_light_floats_ += basis_->size();
    }
  }
  for (const Buffer& b : buffers_) {
    if (!pass_info(b.kind).light) continue;
    light_targets_[int(b.kind) - kFirstLightPass] = {b.offset, spectrum_offset_[int(b.kind)], b.stride == 6};
  }
  if (needs_samples_) count_.assign(n, 0u);
  if (by_kind_[int(PassKind::Vector)]) vector_weight_.assign(n, 0u);
}

CryptomattePixel PassFilm::crypto_pixel(Buffer& b, size_t i) const {
  CryptomattePixel pixel;
  pixel.ranks = crypto_slots_;
  for (size_t l = 0; l < b.levels.size(); ++l) pixel.level[l] = b.levels[l] + 4 * i;
  return pixel;
}

void PassFilm::add_centre(int x, int y, const PrimaryData& d) {
  const size_t i = size_t(y) * width_ + x;
  // Misses keep the zeros the buffers start with (Cycles' background values; Depth's 0 reads as
  // 1e10 at resolve).
  if (!d.hit) return;
  if (Buffer* b = find(PassKind::Depth)) b->levels[0][i] = d.depth;
  if (Buffer* b = find(PassKind::Position)) {
    for (int c = 0; c < 3; ++c) b->levels[0][3 * i + size_t(c)] = d.position[c];
  }
  if (Buffer* b = find(PassKind::ObjectIndex)) b->levels[0][i] = d.object_index;
  if (Buffer* b = find(PassKind::MaterialIndex)) b->levels[0][i] = d.material_index;
}

PassFilm::PixelSums PassFilm::make_pixel_sums() const {
  PixelSums sums;
  sums.light.assign(size_t(pixel_light_floats_), 0.0f);
  return sums;
}

void PassFilm::add_sample(PixelSums& sums, int x, int y, const DataPasses& data, const Ray& ray, const Hit& hit,
                          const CameraHitNormals* normals, const PassContributions* light, const PathWavelengths* wavelengths) {
  if (!needs_samples_) return;
  ++sums.count;
  float crypto[3];
  if (data.add_sample(ray, hit, normals, sums.data, crypto)) add_ranks(size_t(y) * width_ + x, crypto);
  if (light) add_light(sums, *light, wavelengths);
}

void PassFilm::add_sample(PixelSums& sums, int x, int y, const PrimaryData& d, const PassContributions* light,
                          const PathWavelengths* wavelengths) {
  if (!needs_samples_) return;
  ++sums.count;
  if (d.hit) {
    SampleDataSums& s = sums.data;
    if (base_[int(PassKind::Mist)]) s.mist += 1.0f - d.mist;  // Cycles accumulates 1 - mist
    if (base_[int(PassKind::Normal)]) {
      for (int c = 0; c < 3; ++c) s.normal[c] += d.normal[c];
    }
    // A hit without a UV map adds 0, and a still frame's motion is 0 at every hit: neither
    // adds (the sums stay 0 and resolve to the same 0).
    if (base_[int(PassKind::UV)] && d.has_uv) {
      for (int c = 0; c < 3; ++c) s.uv[c] += d.uv[c];
    }
    if (base_[int(PassKind::Vector)] && d.frame_moves) {
      for (int c = 0; c < 4; ++c) s.motion[c] += d.motion[c];
      ++s.vector_weight;  // Cycles' pass_motion_weight: the samples that hit
    }
    add_ranks(size_t(y) * width_ + x, d.crypto);
  }
  if (light) add_light(sums, *light, wavelengths);
}

void PassFilm::add_ranks(size_t i, const float (&crypto)[3]) {
  for (int t = 0; t < 3; ++t) {
    float* first = base_[int(kCryptoKinds[t])];
    if (!first) continue;
    if (first[4 * i] == crypto[t]) first[4 * i + 1] += 1.0f;  // most samples: the pixel's first ID
    else cryptomatte_add(crypto_pixel(*find(kCryptoKinds[t]), i), crypto[t], 1.0f);
  }
}

namespace {

// An RGB value into a light pass's sums at dst. A zero adds nothing (a sum starts at +0, and
// x + 0 == x for every x, +0 included), and a non-finite value never reaches a pass (Combined
// drops such samples too). Both in one test of the largest |component|'s bits: 0 for black
// (either sign), 0x7f800000 or more for an infinity or a NaN.
inline void add_rgb_light(Rgb rgb, float* dst) {
  uint32_t bits[3];
  std::memcpy(bits, &rgb, sizeof bits);
  const uint32_t largest = std::max({bits[0] & 0x7fffffffu, bits[1] & 0x7fffffffu, bits[2] & 0x7fffffffu});
  if (largest - 1u >= 0x7f7fffffu) return;
  dst[0] += rgb.r;
  dst[1] += rgb.g;
  dst[2] += rgb.b;
}

}  // namespace

void PassFilm::add_light(PixelSums& sums, const PassContributions& light, const PathWavelengths* wavelengths) {
  // Only passes with a buffer (the integrator writes no other: light_mask_ is what it was given).
  const uint32_t written = light.written() & light_mask_;
  float* const local = sums.light.data();
  // The RGB-only passes (colours, AO) from their compact array.
  for (uint32_t rgb_only = written & kRgbOnlyPassBits; rgb_only; rgb_only &= rgb_only - 1) {
    const int j = __builtin_ctz(rgb_only);
    add_rgb_light(light.rgb_value(PassKind(kFirstLightPass + j)), local + light_targets_[j].offset);
  }
  for (uint32_t radiance = written & ~kRgbOnlyPassBits; radiance; radiance &= radiance - 1) {
    const int j = __builtin_ctz(radiance);
    const Radiance& r = light.value_at(j);
    const LightTarget& target = light_targets_[j];
    float* dst = local + target.offset;
    if (!r.has_spectral()) {  // RGB only: most samples' light
      add_rgb_light(r.rgb, dst);
      continue;
    }
    if (!r.is_finite()) continue;  // never a NaN in a pass (Combined drops such samples too)
    Rgb rgb = r.rgb;
    if (basis_) {
      if (target.spectrum >= 0) {
        float* __restrict spectrum = local + target.spectrum;
        const float* __restrict values = r.spectral.data();
        const int bins = std::min(r.spectral.size(), basis_->size());
        for (int k = 0; k < bins; ++k) spectrum[k] += values[k];
        sums.spectra |= 1u << j;
      } else {
        Vec3 xyz;
        if (basis_->can_go_negative()) {
          SampledSpectrum spectral = r.spectral;
          basis_->clamp_nonnegative(spectral);
          xyz = basis_->xyz(spectral, wavelengths);
        } else {
          xyz = basis_->xyz(r.spectral, wavelengths);  // nothing to clamp: no copy
        }
        if (target.xyz) {
          dst[3] += xyz.x;
          dst[4] += xyz.y;
          dst[5] += xyz.z;
        } else {
          rgb += linear_srgb_from_xyz(xyz);
        }
      }
    }
    dst[0] += rgb.r;
    dst[1] += rgb.g;
    dst[2] += rgb.b;
  }
}

void PassFilm::add_pixel(int x, int y, PixelSums& sums) {
  if (!needs_samples_ || sums.count == 0) return;
  const size_t i = size_t(y) * width_ + x;
  count_[i] += sums.count;
  const SampleDataSums& data = sums.data;
  if (float* mist = base_[int(PassKind::Mist)]) mist[i] += data.mist;
  if (float* normal = base_[int(PassKind::Normal)]) {
    for (int c = 0; c < 3; ++c) normal[3 * i + size_t(c)] += data.normal[c];
  }
  if (float* uv = base_[int(PassKind::UV)]) {
    for (int c = 0; c < 3; ++c) uv[3 * i + size_t(c)] += data.uv[c];
  }
  if (float* motion = base_[int(PassKind::Vector)]) {
    for (int c = 0; c < 4; ++c) motion[4 * i + size_t(c)] += data.motion[c];
    vector_weight_[i] += data.vector_weight;
  }
  if (light_stride_ > 0) {
    float* local = sums.light.data();
    // The pixel's spectra to XYZ once (linear: the XYZ of the sum is the sum of the XYZs up to
    // float rounding); only those that got a spectral sample.
    for (uint32_t spectra = sums.spectra; spectra; spectra &= spectra - 1) {
      const Buffer& b = *find(PassKind(kFirstLightPass + __builtin_ctz(spectra)));
      SampledSpectrum spectrum = SampledSpectrum::uninitialized(basis_->size());
      std::copy_n(local + spectrum_offset_[int(b.kind)], basis_->size(), spectrum.data());
      const Vec3 xyz = basis_->xyz(spectrum, nullptr);
      float* dst = local + b.offset;
      if (b.stride == 6) {
        dst[3] += xyz.x;
        dst[4] += xyz.y;
        dst[5] += xyz.z;
      } else {
        const Rgb rgb = linear_srgb_from_xyz(xyz);
        dst[0] += rgb.r;
        dst[1] += rgb.g;
        dst[2] += rgb.b;
      }
    }
    for (Buffer* b : light_buffers_) {
      const float* src = local + b->offset;
      float* rgb = &b->levels[0][3 * i];
      for (int c = 0; c < 3; ++c) rgb[c] += src[c];
      if (b->stride == 6) {
        float* xyz = &b->levels[1][3 * i];
        for (int c = 0; c < 3; ++c) xyz[c] += src[3 + c];
      }
    }
    std::fill_n(sums.light.begin(), light_stride_, 0.0f);
    for (uint32_t spectra = sums.spectra; spectra; spectra &= spectra - 1) {
      const int offset = spectrum_offset_[kFirstLightPass + __builtin_ctz(spectra)];
      std::fill_n(sums.light.begin() + offset, basis_->size(), 0.0f);
    }
  }
  sums.count = sums.spectra = 0;
  sums.data = SampleDataSums{};
}

void PassFilm::add_sample(int x, int y, const PrimaryData& d, const PassContributions* light, const PathWavelengths* wavelengths) {
  PixelSums sums = make_pixel_sums();
  add_sample(sums, x, y, d, light, wavelengths);
  add_pixel(x, y, sums);
}

namespace {

// Reverses the row order of a width*height*stride buffer in place.
void flip_rows(float* buffer, int width, int height, int stride) {
  const size_t row = size_t(width) * size_t(stride);
  tbb::parallel_for(0, height / 2, [&](int y) {
    std::swap_ranges(buffer + size_t(y) * row, buffer + size_t(y + 1) * row, buffer + size_t(height - 1 - y) * row);
  });
}

}  // namespace

std::vector<NamedPass> PassFilm::resolve(bool rows_bottom_up) {
  std::vector<NamedPass> out;
  const size_t n = size_t(width_) * height_;
  auto inverse_count = [&](size_t i) { return count_[i] ? 1.0f / float(count_[i]) : 0.0f; };
  std::vector<PassKind> kinds = requested_;
  std::sort(kinds.begin(), kinds.end());
  std::vector<PassKind> light_kinds;
  for (PassKind kind : kinds)
    if (pass_info(kind).light) light_kinds.push_back(kind);
  std::vector<NamedPass> light = resolve_lights(light_kinds, rows_bottom_up);
  size_t next_light = 0;
  for (PassKind kind : kinds) {
    const PassInfo& info = pass_info(kind);
    if (info.light) {
      // Its total, then its RGB and spectral parts where it keeps them (resolve_lights' order).
      const size_t outputs = find(kind)->stride == 6 ? 3 : 1;
      for (size_t k = 0; k < outputs; ++k) out.push_back(std::move(light[next_light++]));
      continue;
    }
    Buffer& b = *find(kind);
    const int channels = info.channels();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i < r.end(); ++i) {
        float* v = &b.levels[0][i * size_t(channels)];
        switch (info.rule) {
          case PassRule::CentreSample:
            if (kind == PassKind::Depth && v[0] == 0.0f) v[0] = 1e10f;  // Cycles: no hit reads as 1e10
            break;
          case PassRule::Mist: v[0] = std::clamp(1.0f - v[0] * inverse_count(i), 0.0f, 1.0f); break;
          case PassRule::Average: {
            // Vector is divided by the samples that hit (Cycles' motion weight), the others by all.
            const float inv = kind == PassKind::Vector ? (vector_weight_[i] ? 1.0f / float(vector_weight_[i]) : 0.0f)
                                                       : inverse_count(i);
            for (int c = 0; c < channels; ++c) v[c] *= inv;
            break;
          }
          case PassRule::Cryptomatte: {
            // Ranks sorted by coverage, weights as fractions of the pixel's samples.
            const CryptomattePixel pixel = crypto_pixel(b, i);
            cryptomatte_sort(pixel);
            const float inv = inverse_count(i);
            for (int k = 0; k < pixel.ranks; ++k) pixel.rank(k)[1] *= inv;
            break;
          }
        }
      }
    });
    for (size_t l = 0; l < b.levels.size(); ++l) {
      if (rows_bottom_up) flip_rows(b.levels[l], width_, height_, b.stride);
      const std::string name = info.rule == PassRule::Cryptomatte ? info.name + two_digits(int(l)) : std::string(info.name);
      out.push_back({name, info.channel_ids, PassPixels(block_, b.levels[l], b.level_floats)});
    }
  }
  return out;
}

std::vector<NamedPass> PassFilm::resolve_lights(const std::vector<PassKind>& kinds, bool rows_bottom_up) {
  // In place, in one sweep over the pixels: a pass's RGB sums become its RGB part (or its total,
  // without parts), its XYZ sums its spectral part, and the totals of the passes with parts take
  // their ranges at the block's end (fresh pages cost a page fault each on a render's first frame). The colour
  // passes come last in each pixel: the Direct and Indirect passes divide by their sums.
  struct Target {
    Buffer* pass;
    const Buffer* color;  // the colour it is divided by, or null
    float* total;         // the total of a pass with parts, else null (its RGB sums in place)
  };
  const size_t n = size_t(width_) * height_;
  std::vector<Target> targets;
  for (size_t k = 0; k < kinds.size(); ++k) {
    Buffer& b = *find(kinds[k]);
    PassKind color_kind;
    const Buffer* color = color_pass_of(kinds[k], color_kind) ? find(color_kind) : nullptr;
    targets.push_back({&b, color, b.total});
  }
  if (targets.empty()) return {};
  std::stable_partition(targets.begin(), targets.end(), [](const Target& t) { return !is_color_pass(t.pass->kind); });
  tbb::parallel_for(0, height_, [&](int y) {
    for (int x = 0; x < width_; ++x) {
      const size_t i = size_t(y) * width_ + x;
      const float inv = count_[i] ? 1.0f / float(count_[i]) : 0.0f;
      for (const Target& t : targets) {
        const bool parts = t.pass->stride == 6;
        float* src = &t.pass->levels[0][3 * i];
        float* xyz = parts ? &t.pass->levels[1][3 * i] : nullptr;
        if (unwritten(src, xyz, t.color ? &t.color->levels[0][3 * i] : nullptr)) {
          // Nothing reached this pass in this pixel (Transmission on an opaque scene, Emission
          // off the lamps): its sums stay the +0 they are, and only a total is written.
          if (parts) std::fill_n(&t.total[3 * i], 3, 0.0f);
          continue;
        }
        Rgb rgb(src[0] * inv, src[1] * inv, src[2] * inv);
        Rgb spectral = parts ? linear_srgb_from_xyz(Vec3(xyz[0], xyz[1], xyz[2]) * inv) : Rgb(0.0f);
        if (t.color) {
          const float* c = &t.color->levels[0][3 * i];
          const Rgb weight(c[0] * inv, c[1] * inv, c[2] * inv);
          rgb = divide_even(rgb, weight);
          spectral = divide_even(spectral, weight);
        }
        const Rgb sum = rgb + spectral;
        for (int k = 0; k < 3; ++k) {
          if (parts) {
            t.total[3 * i + k] = sum[k];
            src[k] = rgb[k];
            xyz[k] = spectral[k];
          } else {
            src[k] = sum[k];
          }
        }
      }
    }
  });
  std::vector<NamedPass> out;
  out.reserve(kinds.size() * 3);
  for (size_t k = 0; k < kinds.size(); ++k) {
    const PassInfo& info = pass_info(kinds[k]);
    Buffer& b = *find(kinds[k]);
    if (b.stride == 6) {
      out.push_back({info.name, "RGB", PassPixels(block_, b.total, n * 3)});
      out.push_back({std::string("Morpho ") + info.name + " RGB Part", "RGB", PassPixels(block_, b.levels[0], n * 3)});
      out.push_back({std::string("Morpho ") + info.name + " Spectral Part", "RGB", PassPixels(block_, b.levels[1], n * 3)});
    } else {
      out.push_back({info.name, "RGB", PassPixels(block_, b.levels[0], n * 3)});
    }
  }
  if (rows_bottom_up)
    for (NamedPass& pass : out) flip_rows(pass.pixels.data(), width_, height_, 3);
  return out;
}

}  // namespace morpho
