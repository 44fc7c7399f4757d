#include "render/spectral_image.h"

#include <gtest/gtest.h>

#include <random>

#include "base/error.h"
#include "color/colorimetry.h"
#include "color/spectrum_sampled.h"

namespace morpho {
namespace {

Vec3 file_xyz(const float* s, const std::vector<float>& wavelengths) {
  const float width = wavelengths[1] - wavelengths[0];
  const SpectralGrid grid{wavelengths.front() - 0.5f * width, wavelengths.back() + 0.5f * width, int(wavelengths.size())};
  const SpectralXyzWeights w = xyz_weights(grid);
  Vec3 xyz;
  for (size_t c = 0; c < wavelengths.size(); ++c) xyz += Vec3(w.x[int(c)], w.y[int(c)], w.z[int(c)]) * s[c];
  return xyz;
}

double relative(Vec3 a, Vec3 b) {
  const double norm = std::max({std::abs(b.x), std::abs(b.y), std::abs(b.z)});
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)}) / norm;
}

TEST(SpectralImage, CompleteSpectrumHasCombinedsXyzForAnyRgb) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 3.0f);
  const int pixels = 200;
  const std::vector<float> wl = uniform_bin_centres_nm(380.0f, 780.0f, 16);
  std::vector<float> combined(size_t(pixels) * 4);
  for (int i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) combined[size_t(4 * i + c)] = u(rng) * (i % 5 == 0 ? 0.0f : 1.0f) + (c == i % 3 ? 0.0f : 0.001f);
    combined[size_t(4 * i + 3)] = 1.0f;
  }
  const SpectralImage image = spectral_image(SpectralExrContent::Complete, combined, {}, {}, wl);
  ASSERT_EQ(image.values.size(), size_t(pixels) * wl.size());
  EXPECT_FLOAT_EQ(image.bin_width_nm, 25.0f);
  for (int i = 0; i < pixels; ++i) {
    const Vec3 want = xyz_from_linear_srgb(Rgb(combined[size_t(4 * i)], combined[size_t(4 * i + 1)], combined[size_t(4 * i + 2)]));
    if (want.y <= 0.0f) continue;
    EXPECT_LT(relative(file_xyz(&image.values[size_t(i) * wl.size()], wl), want), 1e-4) << "pixel " << i;
    for (size_t c = 0; c < wl.size(); ++c) EXPECT_GE(image.values[size_t(i) * wl.size() + c], 0.0f);
  }
  // The upsampling alone is already close (the correction is small, not a rewrite).
  EXPECT_GT(image.stats.max_relative_error_before, 0.0);
  EXPECT_LT(image.stats.max_relative_error_before, 0.05);
  EXPECT_LT(image.stats.max_rgb_correction, 0.1);
  EXPECT_EQ(image.stats.max_spectral_correction, 0.0);  // no spectral part
}

TEST(SpectralImage, SpectralPartIsAddedAndThePartOnlyLayoutKeepsItAlone) {
  const std::vector<float> wl = uniform_bin_centres_nm(400.0f, 700.0f, 12);
  // One pixel: RGB part (0.2, 0.3, 0.1) and a flat spectral part whose XYZ goes into Combined.
  std::vector<float> spectral(wl.size(), 0.002f);
  const Vec3 spectral_xyz = file_xyz(spectral.data(), wl);
  const Rgb rgb_part(0.2f, 0.3f, 0.1f);
  const Rgb total = rgb_part + linear_srgb_from_xyz(spectral_xyz);
  const std::vector<float> combined{total.r, total.g, total.b, 1.0f};
  const std::vector<float> parts{rgb_part.r, rgb_part.g, rgb_part.b};
  const SpectralImage complete = spectral_image(SpectralExrContent::Complete, combined, parts, spectral, wl);
  EXPECT_LT(relative(file_xyz(complete.values.data(), wl), xyz_from_linear_srgb(total)), 1e-4);
  const SpectralImage part = spectral_image(SpectralExrContent::SpectralPart, combined, parts, spectral, wl);
  for (size_t c = 0; c < wl.size(); ++c) EXPECT_EQ(part.values[c], spectral[c]);
  EXPECT_EQ(spectral_exr_content_from_name("spectral_part"), SpectralExrContent::SpectralPart);
  EXPECT_THROW(spectral_exr_content_from_name("rgb"), InputError);
}

}  // namespace
}  // namespace morpho
