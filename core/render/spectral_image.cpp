#include "render/spectral_image.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "color/colorimetry.h"
#include "color/illuminant.h"
#include "color/spectrum_sampled.h"
#include "color/upsampling_jakob_hanika.h"

namespace morpho {
namespace {

// Solves m x = r (3x3, Cramer's rule in double); false when m is (nearly) singular.
bool solve3(const double m[3][3], const double r[3], double x[3]) {
  auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det3(m);
  double scale = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) scale = std::max(scale, std::abs(m[i][j]));
  if (!(std::abs(d) > 1e-12 * scale * scale * scale)) return false;
  for (int k = 0; k < 3; ++k) {
    double mk[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) mk[i][j] = j == k ? r[i] : m[i][j];
    x[k] = det3(mk) / d;
  }
  return true;
}

struct Bins {
  SpectralGrid grid;
  SpectralXyzWeights weights;
  SampledSpectrum white;    // D65 / Y_D65 averaged over each bin
  SampledSpectrum shape[3];  // w_k / max w_k: the correction's basis
};

Bins bins_for(const std::vector<float>& wavelengths_nm) {
  Bins b;
  const int n = int(wavelengths_nm.size());
  const float width = n > 1 ? wavelengths_nm[1] - wavelengths_nm[0] : 400.0f;
  b.grid = {wavelengths_nm.front() - 0.5f * width, wavelengths_nm.front() - 0.5f * width + float(n) * width, n};
  b.grid.validate();
  b.weights = xyz_weights(b.grid);
  b.white = sampled_from_dense_box(srgb_white_emission(), b.grid);
  const SampledSpectrum* w[3] = {&b.weights.x, &b.weights.y, &b.weights.z};
  for (int k = 0; k < 3; ++k) {
    b.shape[k] = *w[k];
    float peak = 0.0f;
    for (int c = 0; c < n; ++c) peak = std::max(peak, (*w[k])[c]);
    for (int c = 0; c < n; ++c) b.shape[k][c] /= peak;
  }
  return b;
}

Vec3 xyz_of(const float* s, const Bins& b) {
  Vec3 xyz;
  for (int c = 0; c < b.grid.n; ++c) xyz += Vec3(b.weights.x[c], b.weights.y[c], b.weights.z[c]) * s[c];
  return xyz;
}

// Scales `part` by 1 + sum_k c_k shape_k so that its XYZ is `target`. Returns the largest
// |factor - 1|, or -1 when the system is singular (the part is zero).
double correct(float* part, Vec3 target, const Bins& b) {
  const int n = b.grid.n;
  const SampledSpectrum* w[3] = {&b.weights.x, &b.weights.y, &b.weights.z};
  const Vec3 now = xyz_of(part, b);
  const double r[3] = {double(target.x) - now.x, double(target.y) - now.y, double(target.z) - now.z};
  double m[3][3] = {};
  for (int c = 0; c < n; ++c)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) m[j][k] += double((*w[j])[c]) * part[c] * b.shape[k][c];
  double coefficients[3];
  if (!solve3(m, r, coefficients)) return -1.0;
  double largest = 0.0;
  for (int c = 0; c < n; ++c) {
    const double change = coefficients[0] * b.shape[0][c] + coefficients[1] * b.shape[1][c] + coefficients[2] * b.shape[2][c];
    if (part[c] != 0.0f) largest = std::max(largest, std::abs(change));
    part[c] = float(part[c] * (1.0 + change));
  }
  return largest;
}

double relative_error(Vec3 got, Vec3 want) {
  const double norm = std::max({std::abs(want.x), std::abs(want.y), std::abs(want.z)});
  if (norm == 0.0) return 0.0;
  return std::max({std::abs(got.x - want.x), std::abs(got.y - want.y), std::abs(got.z - want.z)}) / norm;
}

}  // namespace

SpectralExrContent spectral_exr_content_from_name(const std::string& name) {
  if (name == "complete") return SpectralExrContent::Complete;
  if (name == "spectral_part") return SpectralExrContent::SpectralPart;
  throw InputError("spectral EXR content must be 'complete' or 'spectral_part' (got '" + name + "')");
}

const char* spectral_exr_content_name(SpectralExrContent content) {
  return content == SpectralExrContent::Complete ? "complete" : "spectral_part";
}

std::vector<float> uniform_bin_centres_nm(float lambda_min_nm, float lambda_max_nm, int bins) {
  const SpectralGrid grid{lambda_min_nm, lambda_max_nm, bins};
  grid.validate();
  std::vector<float> out;
  for (int i = 0; i < bins; ++i) out.push_back(grid.center_nm(i));
  return out;
}

SpectralImage spectral_image(SpectralExrContent content, std::span<const float> combined, std::span<const float> rgb_part,
                             std::span<const float> spectral, const std::vector<float>& wavelengths_nm) {
  SpectralImage image;
  image.wavelengths_nm = wavelengths_nm;
  const size_t bands = wavelengths_nm.size(), pixels = combined.size() / 4;
  if (bands == 0 || (!spectral.empty() && spectral.size() != pixels * bands) || (!rgb_part.empty() && rgb_part.size() != pixels * 3)) {
    throw InputError("spectral EXR: image and spectrum sizes do not match");
  }
  const Bins bins = bins_for(wavelengths_nm);
  image.bin_width_nm = bins.grid.bin_width_nm();
  if (content == SpectralExrContent::SpectralPart) {
    if (spectral.empty()) image.values.assign(pixels * bands, 0.0f);
    else image.values.assign(spectral.begin(), spectral.end());
    return image;
  }
  image.values.resize(pixels * bands);
  struct Worst {
    double before = 0.0, rgb = 0.0, spectral = 0.0;
  };
  tbb::enumerable_thread_specific<Worst> worst;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels, 1024), [&](const tbb::blocked_range<size_t>& range) {
    Worst& w = worst.local();
    SampledSpectrum upsampled;
    float spectral_part[kMaxSpectralSamples];
    for (size_t i = range.begin(); i < range.end(); ++i) {
      const Rgb combined_rgb(combined[4 * i], combined[4 * i + 1], combined[4 * i + 2]);
      const Rgb rgb = rgb_part.empty() ? combined_rgb : Rgb(rgb_part[3 * i], rgb_part[3 * i + 1], rgb_part[3 * i + 2]);
      // Each part meets its own share of Combined's XYZ: the RGB part exactly its RGB's, the
      // spectral part the rest (what the basis already gives it, for deterministic bases).
      const Vec3 target = xyz_from_linear_srgb(combined_rgb), rgb_target = xyz_from_linear_srgb(rgb);
      // The RGB part as an illuminant (pbrt-v4's RGBIlluminantSpectrum); negative components,
      // which the sigmoid cannot hold, are left to the correction.
      jakob_hanika_illuminant(rgb, /*refined=*/false).evaluate(bins.grid, bins.white, upsampled);
      float* total = &image.values[i * bands];
      for (size_t c = 0; c < bands; ++c) {
        spectral_part[c] = spectral.empty() ? 0.0f : spectral[i * bands + c];
        total[c] = upsampled[int(c)] + spectral_part[c];
      }
      w.before = std::max(w.before, relative_error(xyz_of(total, bins), target));
      w.rgb = std::max(w.rgb, correct(upsampled.data(), rgb_target, bins));
      if (!spectral.empty()) w.spectral = std::max(w.spectral, correct(spectral_part, target - rgb_target, bins));
      for (size_t c = 0; c < bands; ++c) total[c] = upsampled[int(c)] + spectral_part[c];
    }
  });
  for (const Worst& w : worst) {
    image.stats.max_relative_error_before = std::max(image.stats.max_relative_error_before, w.before);
    image.stats.max_rgb_correction = std::max(image.stats.max_rgb_correction, w.rgb);
    image.stats.max_spectral_correction = std::max(image.stats.max_spectral_correction, w.spectral);
  }
  return image;
}

}  // namespace morpho
