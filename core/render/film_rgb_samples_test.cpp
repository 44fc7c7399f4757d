#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "render/film.h"
#include "render/spectral_basis.h"

namespace morpho {
namespace {

// Every value of two resolved films, bit for bit (a signed zero or a last-ulp change fails).
void expect_same_passes(const FilmPasses& a, const FilmPasses& b) {
  const PixelBuffer FilmPasses::*buffers[] = {&FilmPasses::combined, &FilmPasses::rgb_part, &FilmPasses::spectral_part,
                                              &FilmPasses::spectral_mask, &FilmPasses::spectrum};
  for (const auto buffer : buffers) {
    const PixelBuffer &x = a.*buffer, &y = b.*buffer;
    ASSERT_EQ(x.size(), y.size());
    for (size_t i = 0; i < x.size(); ++i) ASSERT_EQ(std::memcmp(&x[i], &y[i], sizeof(float)), 0) << "value " << i << ": " << x[i] << " vs " << y[i];
  }
}

// The sky samples' inline writes (the tile loop's constant-world shortcut) are add_sample's of a
// radiance with no spectral part at coverage 0, bit for bit: per sample (add_rgb_sample) and per
// packet of lanes (add_rgb_samples), in films with no basis, with the parts kept apart and with
// the spectrum kept, mixed with ordinary samples (RGB and spectral) in the same pixels.
TEST(Film, RgbSamplesAreAddSamplesOfASpectrumFreeRadianceBitForBit) {
  const SpectralBasis basis(SpectralSettings{});
  struct Case {
    const SpectralBasis* basis;
    bool keep_parts, keep_spectrum;
  };
  const Case cases[] = {{nullptr, false, false}, {&basis, false, false}, {&basis, true, false}, {&basis, true, true}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int packets = 0;
  for (const Case& c : cases) {
    const int w = 19, h = 5;
    Film reference(w, h, c.basis, c.keep_parts, c.keep_spectrum), lanes(w, h, c.basis, c.keep_parts, c.keep_spectrum),
        single(w, h, c.basis, c.keep_parts, c.keep_spectrum);
    for (int round = 0; round < 40; ++round) {
      Radiance sky;
      sky.rgb = Rgb(unit(rng) * 3.0f, unit(rng), round % 5 == 0 ? 0.0f : unit(rng) * 1e4f);
      const int y = round % h, x0 = (round * 7) % (w - 8);
      const uint32_t mask = uint32_t(rng()) & 0xffu;
      for (int k = 0; k < 8; ++k) {
        if (mask >> k & 1u) {
          EXPECT_EQ(reference.add_sample(x0 + k, y, sky, 0.0f, nullptr), 0.0f);
          single.add_rgb_sample(x0 + k, y, sky.rgb, 0.0f);
        } else {
          // The packet's other lanes: shaded samples, some with a spectral part.
          Radiance L;
          L.rgb = Rgb(unit(rng), unit(rng), unit(rng));
          if (c.basis && k % 2) L.spectral = SampledSpectrum(c.basis->size(), unit(rng));
          const float coverage = unit(rng);
          reference.add_sample(x0 + k, y, L, coverage, nullptr);
          lanes.add_sample(x0 + k, y, L, coverage, nullptr);
          single.add_sample(x0 + k, y, L, coverage, nullptr);
        }
      }
      lanes.add_rgb_samples(x0, y, mask, sky.rgb);
      ++packets;
    }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(lanes.samples(x, y), reference.samples(x, y));
        ASSERT_EQ(single.samples(x, y), reference.samples(x, y));
      }
    for (bool transparent : {false, true}) {
      expect_same_passes(lanes.resolve(transparent), reference.resolve(transparent));
      expect_same_passes(single.resolve(transparent), reference.resolve(transparent));
    }
  }
  EXPECT_EQ(packets, 160);
}

}  // namespace
}  // namespace morpho
