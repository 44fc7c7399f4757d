#include "color/smooth_rgb_basis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "color/colorimetry.h"
#include "color/illuminant.h"
#include "color/upsampling.h"

namespace morpho {
namespace {

Rgb rgb_of(const DenseSpectrum& emission) { return linear_srgb_from_xyz(xyz_from_emission(emission)); }

TEST(SmoothRgbBasis, EachPrimaryReproducesItsChannelExactly) {
  for (int c = 0; c < 3; ++c) {
    const Rgb rgb = rgb_of(smooth_rgb_basis(c));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rgb[k], c == k ? 1.0f : 0.0f, 2e-5f) << c << " " << k;
  }
}

TEST(SmoothRgbBasis, IsAPartitionOfTheWhiteAndNonNegative) {
  const DenseSpectrum& white = srgb_white_emission();
  for (int i = 0; i < DenseSpectrum::size(); ++i) {
    float sum = 0.0f;
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(smooth_rgb_basis(c)[i], 0.0f);
      sum += smooth_rgb_basis(c)[i];
    }
    EXPECT_NEAR(sum, white[i], 1e-5f * white[i] + 1e-9f);
  }
}

TEST(SmoothRgbBasis, IsLinearAndRoundTripsEveryColour) {
  const Rgb a(0.3f, 0.7f, 0.1f), b(0.05f, 0.2f, 0.9f);
  const DenseSpectrum sum = spectrum_from_linear_srgb_smooth(a + b);
  const DenseSpectrum parts = spectrum_from_linear_srgb_smooth(a) + spectrum_from_linear_srgb_smooth(b);
  for (int i = 0; i < DenseSpectrum::size(); ++i) EXPECT_NEAR(sum[i], parts[i], 1e-6f);
  for (const Rgb& c : {a, b, Rgb(1.0f), Rgb(0.8f, 0.1f, 0.05f)}) {
    const Rgb back = rgb_of(spectrum_from_linear_srgb_smooth(c));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], c[k], 3e-5f);
  }
}

TEST(SmoothRgbBasis, KeepsWhiteLightWhiteWhereThePrimariesDoNot) {
  // U(1, 1, 1) is the white's own spectrum; the sum of the upsampled primaries (the Whitted
  // integrator's linear basis) is another metamer of white, off by tens of percent in places.
  const DenseSpectrum& white = srgb_white_emission();
  const DenseSpectrum smooth = spectrum_from_linear_srgb_smooth(Rgb(1.0f));
  DenseSpectrum primaries;
  for (int c = 0; c < 3; ++c) {
    Rgb unit(0.0f);
    unit[c] = 1.0f;
    primaries += spectrum_from_linear_srgb(unit, UpsamplingMethod::JakobHanika, SpectrumKind::Illuminant);
  }
  float smooth_error = 0.0f, primaries_error = 0.0f;
  for (int i = 20; i <= 420; ++i) {  // 380-780 nm
    smooth_error = std::max(smooth_error, std::abs(smooth[i] / white[i] - 1.0f));
    primaries_error = std::max(primaries_error, std::abs(primaries[i] / white[i] - 1.0f));
  }
  EXPECT_LT(smooth_error, 1e-4f);
  EXPECT_GT(primaries_error, 0.1f);
}

}  // namespace
}  // namespace morpho
