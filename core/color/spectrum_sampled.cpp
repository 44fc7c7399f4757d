#include "color/spectrum_sampled.h"

#include <string>

#include "base/error.h"

namespace morpho {

void SpectralGrid::validate() const {
  if (n < 1 || n > kMaxSpectralSamples)
    throw InputError("spectral grid needs 1-" + std::to_string(kMaxSpectralSamples) + " bins, got " + std::to_string(n));
  if (!(lambda_min_nm >= DenseSpectrum::kMinWavelengthNm && lambda_max_nm <= DenseSpectrum::kMaxWavelengthNm &&
        lambda_min_nm < lambda_max_nm))
    throw InputError("spectral grid range must satisfy 360 <= min < max <= 830 nm, got " +
                     std::to_string(lambda_min_nm) + "-" + std::to_string(lambda_max_nm));
}

float SampledSpectrum::min_value() const {
  float m = size_ > 0 ? values_[0] : 0.0f;
  for (int i = 1; i < size_; ++i) m = std::min(m, values_[i]);
  return m;
}

float SampledSpectrum::max_value() const {
  float m = size_ > 0 ? values_[0] : 0.0f;
  for (int i = 1; i < size_; ++i) m = std::max(m, values_[i]);
  return m;
}

float SampledSpectrum::sum() const {
  float s = 0.0f;
  for (int i = 0; i < size_; ++i) s += values_[i];
  return s;
}

bool SampledSpectrum::is_black() const {
  for (int i = 0; i < size_; ++i)
    if (values_[i] != 0.0f) return false;
  return true;
}

float SampledSpectrum::clamp_nonnegative() {
  float removed = 0.0f;
  for (int i = 0; i < size_; ++i) {
    const float negative = std::min(values_[i], 0.0f);
    removed -= negative;
    values_[i] -= negative;
  }
  return removed;
}

SampledSpectrum sampled_from_dense_box(const DenseSpectrum& dense, const SpectralGrid& grid) {
  grid.validate();
  SampledSpectrum s = SampledSpectrum::uninitialized(grid.n);
  const double width = grid.bin_width_nm();
  for (int i = 0; i < grid.n; ++i) {
    const double a = grid.lambda_min_nm + i * width;
    s[i] = static_cast<float>(dense.integral(a, a + width) / width);
  }
  return s;
}

SampledSpectrum sampled_from_dense_point(const DenseSpectrum& dense, const SpectralGrid& grid) {
  grid.validate();
  SampledSpectrum s = SampledSpectrum::uninitialized(grid.n);
  for (int i = 0; i < grid.n; ++i) s[i] = dense(grid.center_nm(i));
  return s;
}

DenseSpectrum dense_from_sampled(const SampledSpectrum& sampled, const SpectralGrid& grid) {
  grid.validate();
  if (sampled.size() != grid.n) throw InputError("sampled spectrum size does not match its grid");
  return DenseSpectrum::from_function([&](float nm) {
    if (nm < grid.lambda_min_nm || nm > grid.lambda_max_nm) return 0.0f;
    const int i = std::clamp(static_cast<int>((nm - grid.lambda_min_nm) / grid.bin_width_nm()), 0, grid.n - 1);
    return sampled[i];
  });
}

SpectralXyzWeights xyz_weights(const SpectralGrid& grid, Observer observer) {
  grid.validate();
  const ColorMatchingFunctions& cmf = color_matching_functions(observer);
  SpectralXyzWeights w{grid, observer, SampledSpectrum::uninitialized(grid.n), SampledSpectrum::uninitialized(grid.n),
                       SampledSpectrum::uninitialized(grid.n)};
  const double width = grid.bin_width_nm();
  for (int i = 0; i < grid.n; ++i) {
    const double a = grid.lambda_min_nm + i * width;
    w.x[i] = static_cast<float>(cmf.x.integral(a, a + width));
    w.y[i] = static_cast<float>(cmf.y.integral(a, a + width));
    w.z[i] = static_cast<float>(cmf.z.integral(a, a + width));
  }
  return w;
}

}  // namespace morpho
