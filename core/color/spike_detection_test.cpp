#include "color/spike_detection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "base/error.h"
#include "color/illuminant.h"
#include "color/spectrum_dense.h"

namespace morpho {
namespace {

TEST(SpikeDetection, FindsTheLinesOfF11) {
  // Hg 405 and 436 nm, Tb 487 and 545 nm, Hg 577/579 with Eu, Eu 611 nm, Eu 707 nm.
  const SpikeDecomposition d = decompose_spikes(illuminant_spectrum("F11"));
  const double expected[] = {405.0, 436.0, 489.0, 545.0, 586.0, 614.0, 709.0};
  ASSERT_EQ(d.regions.size(), std::size(expected));
  for (size_t i = 0; i < d.regions.size(); ++i) EXPECT_NEAR(d.regions[i].centroid_nm, expected[i], 3.0) << i;
  EXPECT_EQ(d.spikes.size(), 2 * d.regions.size());
  // Power is conserved: background + spikes = spectrum.
  double total = 0.0, split = 0.0;
  const DenseSpectrum f11 = illuminant_spectrum("F11");
  for (int i = 0; i < DenseSpectrum::kSize; ++i) {
    total += f11[i];
    split += d.background[i];
  }
  for (const Spike& s : d.spikes) split += s.height;
  EXPECT_NEAR(split / total, 1.0, 1e-5);
  EXPECT_GE(d.background.min_value(), 0.0f);
}

TEST(SpikeDetection, TwoNodesMatchTheRegionsMoments) {
  const SpikeDecomposition d = decompose_spikes(illuminant_spectrum("F2"));
  for (size_t r = 0; r < d.regions.size(); ++r) {
    const Spike a = d.spikes[2 * r], b = d.spikes[2 * r + 1];
    EXPECT_GT(a.height, 0.0f);
    EXPECT_GT(b.height, 0.0f);
    EXPECT_NEAR(a.height + b.height, d.regions[r].power, 1e-3 * d.regions[r].power);
    EXPECT_NEAR((a.height * a.wavelength_nm + b.height * b.wavelength_nm) / (a.height + b.height),
                d.regions[r].centroid_nm, 1e-3);
  }
}

TEST(SpikeDetection, SmoothSpectraHaveNoSpikes) {
  for (const char* name : {"D65", "A", "E", "D50"}) EXPECT_TRUE(detect_spikes(illuminant_spectrum(name)).empty()) << name;
  EXPECT_TRUE(detect_spikes(DenseSpectrum(0.0f)).empty());
}

TEST(SpikeDetection, AnIsolatedLineIsOneRegionAtItsWavelength) {
  DenseSpectrum s(1.0f);
  s[532 - 360] = 50.0f;  // a 532 nm laser line on a flat background
  SpikeDetectionOptions one;
  one.nodes_per_spike = 1;
  const SpikeDecomposition d = decompose_spikes(s, 380, 780, one);
  ASSERT_EQ(d.spikes.size(), 1u);
  EXPECT_NEAR(d.spikes[0].wavelength_nm, 532.0f, 1e-4);
  EXPECT_NEAR(d.spikes[0].height, 49.0f, 1e-3);  // excess over the flat baseline, times 1 nm
  EXPECT_NEAR(d.background(532.0f), 1.0f, 1e-6);
}

TEST(SpikeDetection, MergesWavelengthsOfSeveralLights) {
  const std::vector<float> merged = merge_spike_wavelengths({545.0f, 405.0f, 545.2f, 611.0f});
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0], 405.0f);
  EXPECT_EQ(merged[1], 545.0f);
}

TEST(SpikeDetection, RejectsBadOptions) {
  SpikeDetectionOptions bad;
  bad.nodes_per_spike = 3;
  EXPECT_THROW(decompose_spikes(DenseSpectrum(1.0f), 380, 780, bad), InputError);
  EXPECT_THROW(decompose_spikes(DenseSpectrum(1.0f), 700, 400), InputError);
}

// Issue 13: a spectrum with NaN (an overflowed tabulated light) looped forever here.
TEST(SpikeDetection, ANonFiniteSpectrumTerminates) {
  std::vector<float> values(DenseSpectrum::size(), 1.0f);
  values[200] = std::numeric_limits<float>::infinity();
  values[201] = std::nanf("");
  const DenseSpectrum spd(values);
  EXPECT_NO_THROW(detect_spikes(spd, {}, 380, 780));
}

}  // namespace
}  // namespace morpho
