#include "render/pass_film.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <limits>

#include "color/colorimetry.h"
#include "render/cryptomatte.h"

namespace morpho {
namespace {

PassSettings with_passes(std::vector<PassKind> kinds, int levels = 6) {
  PassSettings s;
  s.passes = std::move(kinds);
  s.cryptomatte_levels = levels;
  return s;
}

const NamedPass& find(const std::vector<NamedPass>& passes, const std::string& name) {
  for (const NamedPass& p : passes)
    if (p.name == name) return p;
  throw std::runtime_error("no pass " + name);
}

PrimaryData hit_at(float depth, float object_index, float object_id = 0.0f) {
  PrimaryData d;
  d.hit = true;
  d.depth = depth;
  d.position = {1.0f, 2.0f, depth};
  d.normal = {0.0f, 0.0f, 1.0f};
  d.uv = {0.25f, 0.75f, 1.0f};
  d.has_uv = true;
  d.mist = 0.5f;
  d.object_index = object_index;
  d.crypto[0] = object_id;
  return d;
}

TEST(PassFilm, CentreSamplePassesKeepTheCentreRayAndMissesReadAsCycles) {
  PassFilm film(2, 1, with_passes({PassKind::Depth, PassKind::ObjectIndex, PassKind::Position}), nullptr, false);
  EXPECT_TRUE(film.needs_centre());
  EXPECT_FALSE(film.needs_samples());
  film.add_centre(0, 0, hit_at(3.5f, 7.0f));
  film.add_centre(1, 0, PrimaryData{});  // a miss
  const std::vector<NamedPass> out = film.resolve();
  const NamedPass& depth = find(out, "Depth");
  EXPECT_EQ(depth.channel_ids, "Z");
  EXPECT_EQ(depth.pixels[0], 3.5f);
  EXPECT_EQ(depth.pixels[1], 1e10f);  // Cycles' depth of the background
  EXPECT_EQ(find(out, "IndexOB").pixels[0], 7.0f);
  EXPECT_EQ(find(out, "IndexOB").pixels[1], 0.0f);
  EXPECT_EQ(find(out, "Position").pixels[2], 3.5f);
}

TEST(PassFilm, AveragedPassesAreMeansAndMistCountsMissesAsOne) {
  PassFilm film(1, 1, with_passes({PassKind::Normal, PassKind::UV, PassKind::Mist, PassKind::Vector}), nullptr, false);
  film.add_sample(0, 0, hit_at(1.0f, 0.0f), nullptr, nullptr);
  film.add_sample(0, 0, PrimaryData{}, nullptr, nullptr);  // half the samples miss
  const std::vector<NamedPass> out = film.resolve();
  EXPECT_FLOAT_EQ(find(out, "Normal").pixels[2], 0.5f);
  EXPECT_FLOAT_EQ(find(out, "UV").pixels[0], 0.125f);
  EXPECT_FLOAT_EQ(find(out, "UV").pixels[2], 0.5f);  // UV's A: the share of samples with a UV map
  EXPECT_FLOAT_EQ(find(out, "Mist").pixels[0], 0.75f);  // (0.5 + 1) / 2
  EXPECT_EQ(find(out, "Vector").channels(), 4);
}

TEST(PassFilm, VectorIsTheMeanOverTheHitsOfAMovingFrame) {
  PassFilm film(1, 1, with_passes({PassKind::Vector, PassKind::UV}), nullptr, false);
  PrimaryData moving = hit_at(1.0f, 0.0f);
  moving.frame_moves = true;
  for (int c = 0; c < 4; ++c) moving.motion[c] = 2.0f * float(c + 1);
  PrimaryData still = hit_at(1.0f, 0.0f);  // a static object of the same moving frame
  still.frame_moves = true;
  still.has_uv = false;  // and a mesh without a UV map
  film.add_sample(0, 0, moving, nullptr, nullptr);
  film.add_sample(0, 0, still, nullptr, nullptr);
  film.add_sample(0, 0, PrimaryData{}, nullptr, nullptr);  // a miss: not in Vector's weight
  const std::vector<NamedPass> out = film.resolve();
  for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(find(out, "Vector").pixels[size_t(c)], float(c + 1)) << c;
  EXPECT_FLOAT_EQ(find(out, "UV").pixels[0], 0.25f / 3.0f);
  EXPECT_FLOAT_EQ(find(out, "UV").pixels[2], 1.0f / 3.0f);  // one sample in three had a UV map
}

TEST(PassFilm, CryptomatteWritesRankedCoveragePairsPerLevelPair) {
  PassFilm film(1, 1, with_passes({PassKind::CryptoObject}, 3), nullptr, false);
  const float a = cryptomatte_id("A"), b = cryptomatte_id("B");
  for (int s = 0; s < 3; ++s) film.add_sample(0, 0, hit_at(1.0f, 0.0f, b), nullptr, nullptr);
  film.add_sample(0, 0, hit_at(1.0f, 0.0f, a), nullptr, nullptr);
  const std::vector<NamedPass> out = film.resolve();
  ASSERT_EQ(out.size(), 2u);  // 3 levels round up to two passes of two ranks
  const NamedPass& first = find(out, "CryptoObject00");
  EXPECT_EQ(first.channel_ids, "rgba");
  EXPECT_EQ(first.pixels[0], b);
  EXPECT_FLOAT_EQ(first.pixels[1], 0.75f);
  EXPECT_EQ(first.pixels[2], a);
  EXPECT_FLOAT_EQ(first.pixels[3], 0.25f);
  EXPECT_EQ(find(out, "CryptoObject01").pixels[0], 0.0f);  // no third ID
}

TEST(PassFilm, LightPassesAreDividedByTheirColourSoTheySumToTheLobe) {
  // The integrator's contract (pass_contributions.h): Direct and Indirect carry the lobe colour,
  // the film divides by the mean colour, so (Direct + Indirect) * Color is the lobe's light.
  PassFilm film(1, 1, with_passes({PassKind::DiffuseDirect, PassKind::DiffuseIndirect, PassKind::Emission}), nullptr, false);
  const uint32_t mask = film.light_mask();
  EXPECT_TRUE(mask & light_pass_bit(PassKind::DiffuseColor));  // accumulated even though not asked for
  PassContributions c(mask);
  Radiance direct, indirect, emitted;
  direct.rgb = Rgb(0.4f, 0.2f, 0.0f);
  indirect.rgb = Rgb(0.1f, 0.1f, 0.0f);
  emitted.rgb = Rgb(2.0f);
  const Rgb albedo(0.5f, 0.25f, 0.0f);  // blue 0: divide_even borrows the other channels
  c.add(PassKind::DiffuseDirect, direct);
  c.add(PassKind::DiffuseIndirect, indirect);
  c.add_rgb(PassKind::DiffuseColor, albedo);
  c.add(PassKind::Emission, emitted);
  c.add(PassKind::GlossyDirect, direct);  // not asked for: ignored
  EXPECT_FALSE(c.written() & light_pass_bit(PassKind::GlossyDirect));
  film.add_sample(0, 0, PrimaryData{}, &c, nullptr);
  const std::vector<NamedPass> out = film.resolve();
  ASSERT_EQ(out.size(), 3u);  // DiffCol itself is not output
  const NamedPass& dir = find(out, "DiffDir");
  const NamedPass& ind = find(out, "DiffInd");
  for (int k = 0; k < 2; ++k) EXPECT_FLOAT_EQ((dir.pixels[size_t(k)] + ind.pixels[size_t(k)]) * albedo[k], direct.rgb[k] + indirect.rgb[k]);
  EXPECT_FLOAT_EQ(dir.pixels[2], 0.5f * (0.8f + 0.8f));  // (0.4/0.5 + 0.2/0.25) / 2
  EXPECT_FLOAT_EQ(find(out, "Emit").pixels[0], 2.0f);
  c.clear();
  EXPECT_EQ(c.written(), 0u);
  EXPECT_EQ(c.value(PassKind::Emission).rgb.r, 0.0f);
}

TEST(PassFilm, RgbLightSamplesThatAreBlackOrNotFiniteAddNothing) {
  // An RGB-only light value (a colour, AO, most samples' light) is added unless every component
  // is 0 (either sign: it would add nothing) or one is infinite or NaN (never in a pass, as
  // Combined drops such samples); negative, denormal and largest finite components count.
  PassFilm film(2, 1, with_passes({PassKind::Emission}), nullptr, false);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const float big = std::numeric_limits<float>::max(), tiny = std::numeric_limits<float>::denorm_min();
  const Rgb samples[] = {{1.0f, 2.0f, 3.0f}, {inf, 0.0f, 0.0f}, {0.0f, -inf, 0.0f}, {0.0f, 0.0f, nan}, {-0.0f, -0.0f, -0.0f},
                         {-0.5f, tiny, 0.0f}, {big * 0.25f, 0.0f, 0.0f}, {0.0f, 0.0f, -nan}};
  PassContributions c(film.light_mask());
  for (const Rgb& rgb : samples) {
    c.clear();
    Radiance r;
    r.rgb = rgb;
    *c.slot(PassKind::Emission) = r;
    film.add_sample(0, 0, PrimaryData{}, &c, nullptr);
  }
  for (int i = 0; i < 3; ++i) {  // a pixel only black samples reached: +0
    c.clear();
    c.slot(PassKind::Emission)->rgb = Rgb(-0.0f, -0.0f, -0.0f);
    film.add_sample(1, 0, PrimaryData{}, &c, nullptr);
  }
  const std::vector<NamedPass> out = film.resolve();
  const NamedPass& emit = find(out, "Emit");
  const float n = float(std::size(samples));
  EXPECT_FLOAT_EQ(emit.pixels[0], (1.0f + big * 0.25f - 0.5f) / n);
  EXPECT_FLOAT_EQ(emit.pixels[1], (2.0f + tiny) / n);
  EXPECT_FLOAT_EQ(emit.pixels[2], 3.0f / n);
  for (int k = 3; k < 6; ++k) {
    EXPECT_EQ(emit.pixels[size_t(k)], 0.0f);
    EXPECT_FALSE(std::signbit(emit.pixels[size_t(k)]));
  }
}

TEST(PassFilm, HybridLightPassesKeepTheSpectralPartApart) {
  SpectralSettings ss;
  ss.samples = 8;
  const SpectralBasis basis(ss);
  PassFilm film(1, 1, with_passes({PassKind::Emission}), &basis, true);
  PassContributions c(film.light_mask());
  Radiance r;
  r.rgb = Rgb(0.25f);
  r.spectral = SampledSpectrum(8, 0.01f);
  c.add(PassKind::Emission, r);
  film.add_sample(0, 0, PrimaryData{}, &c, nullptr);
  const std::vector<NamedPass> out = film.resolve();
  ASSERT_EQ(out.size(), 3u);
  const Rgb spectral = linear_srgb_from_xyz(basis.xyz(r.spectral, nullptr));
  EXPECT_FLOAT_EQ(find(out, "Morpho Emit RGB Part").pixels[1], 0.25f);
  EXPECT_NEAR(find(out, "Morpho Emit Spectral Part").pixels[1], spectral.g, 1e-6f);
  EXPECT_NEAR(find(out, "Emit").pixels[1], 0.25f + spectral.g, 1e-6f);
}

}  // namespace
}  // namespace morpho
