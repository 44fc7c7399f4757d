// The render-time spectrum: N values on uniform bins of a SpectralGrid, N chosen per render
// (<= kMaxSpectralSamples). Values live in a fixed-capacity aligned float array inside the
// object: no heap allocation, construction does not touch the unused capacity, and copies move
// only size() floats. The elementwise loops are written for auto-vectorisation.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "base/math.h"
#include "base/rgb.h"
#include "color/colorimetry.h"
#include "color/kernels.h"
#include "color/spectrum_dense.h"

namespace morpho {

inline constexpr int kMaxSpectralSamples = 416;  // 401 = 1 nm over 380-780 nm must fit

// Uniform bins over [lambda_min_nm, lambda_max_nm]; bin i is centred at min + (i + 0.5) width.
struct SpectralGrid {
  float lambda_min_nm = 380.0f;
  float lambda_max_nm = 780.0f;
  int n = 32;

  float bin_width_nm() const { return (lambda_max_nm - lambda_min_nm) / static_cast<float>(n); }
  float center_nm(int i) const { return lambda_min_nm + (static_cast<float>(i) + 0.5f) * bin_width_nm(); }
  // Throws InputError unless 1 <= n <= kMaxSpectralSamples and 360 <= min < max <= 830.
  void validate() const;
  bool operator==(const SpectralGrid&) const = default;
};

class SampledSpectrum {
 public:
  SampledSpectrum() = default;  // size 0
  // n values, all equal to `value` (only those n floats are written).
  SampledSpectrum(int n, float value) : size_(n) {
    assert(n >= 0 && n <= kMaxSpectralSamples);
    std::fill_n(values_, n, value);
  }
  // n values left uninitialised, for code that writes every one of them (a prvalue: no copy).
  static SampledSpectrum uninitialized(int n) { return SampledSpectrum(Uninitialized{}, n); }
  // Changes the size without writing any value; values past the old size are unspecified until
  // written (for kernels that fill an output in place).
  void resize_uninitialized(int n) {
    assert(n >= 0 && n <= kMaxSpectralSamples);
    size_ = n;
  }
  SampledSpectrum(const SampledSpectrum& o) : size_(o.size_) { std::copy_n(o.values_, o.size_, values_); }
  SampledSpectrum& operator=(const SampledSpectrum& o) {
    size_ = o.size_;
    std::copy_n(o.values_, o.size_, values_);
    return *this;
  }

  int size() const { return size_; }
  float operator[](int i) const { return values_[i]; }
  float& operator[](int i) { return values_[i]; }
  const float* data() const { return values_; }
  float* data() { return values_; }

  SampledSpectrum& operator+=(const SampledSpectrum& o) { return apply(o, [](float a, float b) { return a + b; }); }
  SampledSpectrum& operator-=(const SampledSpectrum& o) { return apply(o, [](float a, float b) { return a - b; }); }
  SampledSpectrum& operator*=(const SampledSpectrum& o) { return apply(o, [](float a, float b) { return a * b; }); }
  SampledSpectrum& operator*=(float s) {
    float* __restrict v = values_;
    for (int i = 0; i < size_; ++i) v[i] *= s;
    return *this;
  }
  SampledSpectrum& operator/=(float s) { return *this *= 1.0f / s; }
  // this += a * b (elementwise): the light-times-throughput accumulation of a path tracer.
  SampledSpectrum& add_product(const SampledSpectrum& a, const SampledSpectrum& b) {
    assert(a.size_ == size_ && b.size_ == size_);
    float* __restrict v = values_;
    const float* __restrict pa = a.values_;
    const float* __restrict pb = b.values_;
    for (int i = 0; i < size_; ++i) v[i] += pa[i] * pb[i];
    return *this;
  }
  // this += s * a.
  SampledSpectrum& add_scaled(const SampledSpectrum& a, float s) {
    assert(a.size_ == size_);
    float* __restrict v = values_;
    const float* __restrict pa = a.values_;
    for (int i = 0; i < size_; ++i) v[i] += pa[i] * s;
    return *this;
  }
  // The same where an empty spectrum is zero (the hybrid colour's spectral parts start empty):
  // an empty one takes a's size and a * s + 0, the floats of filling zeros and adding, in one
  // pass (no fill and copy of a zero spectrum first). The + 0 stays: it turns -0 into +0.
  SampledSpectrum& add_scaled_from_empty(const SampledSpectrum& a, float s) {
    if (size_ != 0) return add_scaled(a, s);
    size_ = a.size_;
    float* __restrict v = values_;
    const float* __restrict pa = a.values_;
    for (int i = 0; i < size_; ++i) v[i] = pa[i] * s + 0.0f;
    return *this;
  }

  friend SampledSpectrum operator+(SampledSpectrum a, const SampledSpectrum& b) { return a += b; }
  friend SampledSpectrum operator-(SampledSpectrum a, const SampledSpectrum& b) { return a -= b; }
  friend SampledSpectrum operator*(SampledSpectrum a, const SampledSpectrum& b) { return a *= b; }
  friend SampledSpectrum operator*(SampledSpectrum a, float s) { return a *= s; }
  friend SampledSpectrum operator*(float s, SampledSpectrum a) { return a *= s; }
  friend SampledSpectrum operator/(SampledSpectrum a, float s) { return a /= s; }
  friend SampledSpectrum min(SampledSpectrum a, const SampledSpectrum& b) {
    return a.apply(b, [](float x, float y) { return std::min(x, y); });
  }
  friend SampledSpectrum max(SampledSpectrum a, const SampledSpectrum& b) {
    return a.apply(b, [](float x, float y) { return std::max(x, y); });
  }

  float min_value() const;
  float max_value() const;
  float sum() const;
  float average() const { return size_ > 0 ? sum() / static_cast<float>(size_) : 0.0f; }
  bool is_black() const;
  bool has_nonfinite() const {
    // A float is inf or NaN when its 8 exponent bits are all ones; adding one unit of the
    // exponent's lowest bit then carries into bit 31. Integer and/add/or over the bits, which
    // the compiler vectorises (std::isfinite per element is a scalar classification); inline,
    // as the pass film checks every light pass of every sample.
    constexpr uint32_t kExponent = 0x7f800000u, kExponentLsb = 0x00800000u;
    uint32_t carry = 0;
    for (int i = 0; i < size_; ++i) {
      uint32_t bits;
      std::memcpy(&bits, &values_[i], sizeof bits);
      carry |= (bits & kExponent) + kExponentLsb;
    }
    return (carry & 0x80000000u) != 0;
  }
  // Sets negative values to 0 and returns what was removed, sum of max(0, -s_i) (multiply by
  // the bin width for the integrated energy), so callers can count it instead of hiding it.
  float clamp_nonnegative();

 private:
  struct Uninitialized {};
  SampledSpectrum(Uninitialized, int n) : size_(n) { assert(n >= 0 && n <= kMaxSpectralSamples); }

  template <class Op>
  SampledSpectrum& apply(const SampledSpectrum& o, Op op) {
    assert(o.size_ == size_);
    float* __restrict v = values_;
    const float* __restrict p = o.values_;
    for (int i = 0; i < size_; ++i) v[i] = op(v[i], p[i]);
    return *this;
  }

  alignas(64) float values_[kMaxSpectralSamples];
  int size_ = 0;
};

// Bin averages (1 / width) * integral over the bin of the dense spectrum's linear interpolant.
SampledSpectrum sampled_from_dense_box(const DenseSpectrum& dense, const SpectralGrid& grid);
// Values at the bin centres.
SampledSpectrum sampled_from_dense_point(const DenseSpectrum& dense, const SpectralGrid& grid);
// Piecewise-constant dense spectrum from bin values (each nm takes its bin's value; 0 outside).
DenseSpectrum dense_from_sampled(const SampledSpectrum& sampled, const SpectralGrid& grid);

// Per-bin colour-matching weights w_i = integral over bin i of cmf(l) dl, so that
// XYZ = sum_i S_i w_i for a spectrum of bin values S_i (consistent with XYZ = sum S cmf dl).
struct SpectralXyzWeights {
  SpectralGrid grid;
  Observer observer = Observer::Cie1931_2deg;
  SampledSpectrum x, y, z;
};
SpectralXyzWeights xyz_weights(const SpectralGrid& grid, Observer observer = Observer::Cie1931_2deg);

inline Vec3 xyz_from_sampled(const SampledSpectrum& s, const SpectralXyzWeights& w) {
  assert(s.size() == w.grid.n);
  return dot3(s.data(), w.x.data(), w.y.data(), w.z.data(), s.size());
}
inline Rgb linear_srgb_from_sampled(const SampledSpectrum& s, const SpectralXyzWeights& w) {
  return linear_srgb_from_xyz(xyz_from_sampled(s, w));
}

}  // namespace morpho
