// The Glossy Color pass's film colour from a table against cos, against the chain applied to the
// film's interpolated reflectance (what add_primary computed per camera hit before).
#include "render/film_white_response.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "optics/thin_film_presets.h"

namespace morpho {
namespace {

struct FilmAtBins {
  SpectralBasis basis;
  PreparedThinFilm film;
  FilmCosineTable cosine;
  SampledSpectrum white;
  FilmAtBins(const std::string& preset, int bins)
      : basis(settings(bins)), film(thin_film_preset(preset), wavelengths(basis)), cosine(film), white(bins, 0.0f) {
    // A smooth, not flat white (the smooth basis' S_r + S_g + S_b is near 1 and varies by bin).
    for (int i = 0; i < bins; ++i) white[i] = 0.9f + 0.2f * std::sin(0.7f * float(i));
  }
  static SpectralSettings settings(int bins) {
    SpectralSettings s;
    s.samples = bins;
    return s;
  }
  static std::vector<double> wavelengths(const SpectralBasis& b) {
    return {b.evaluation_wavelengths().begin(), b.evaluation_wavelengths().end()};
  }
};

// Largest |table - chain(R(cos))| over a dense sweep of cos (both ends and beyond) and random
// cosines, and the largest |chain| seen.
void worst_difference(const FilmAtBins& s, const FilmWhiteResponseTable& table, float& worst, float& largest) {
  std::vector<float> values(s.film.value_count());
  worst = largest = 0.0f;
  auto compare = [&](float c) {
    s.cosine.reflectance(c, values.data());
    const Rgb exact = rgb_of_white_response(s.basis, s.white, values.data());
    const Rgb tabulated = table.at(c);
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, std::abs(exact[k] - tabulated[k]));
      largest = std::max(largest, std::abs(exact[k]));
    }
  };
  for (int i = -100; i <= 10100; ++i) compare(float(i) * 1e-4f);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 4000; ++i) compare(u(rng));
}

// The chain (reflectance coefficients, times white, to XYZ, to RGB) is linear in R and the cosine
// table interpolates R linearly between the nodes this table holds the chain of, so the two are one
// value in exact arithmetic and differ only by float rounding: a 16- or 32-term weighted sum per
// XYZ component (each term within half an ulp, sum within ~n ulps of the largest) and a lerp: a few
// 1e-7 of the largest value (up to 8e-7 measured over the presets). 2e-6 of it leaves a margin over that
// and is 10x below the 2e-5 the cosine table itself allows against the film's kernel; a
// wrong node, weight or interval (as a broken table would have) is off by ~1e-3 or more.
TEST(FilmWhiteResponseTable, EqualsTheChainOfTheInterpolatedReflectanceToFloatRounding) {
  int tables = 0;
  for (const ThinFilmPresetInfo& info : thin_film_presets()) {
    const std::string preset(info.name);
    for (int bins : {16, 32}) {
      const FilmAtBins s(preset, bins);
      if (!s.cosine.valid()) continue;
      ++tables;
      const FilmWhiteResponseTable table(s.cosine, s.basis, s.white);
      float worst, largest;
      worst_difference(s, table, worst, largest);
      EXPECT_GT(largest, 0.0f) << preset;  // a film that reflects: the bound is not vacuous
      EXPECT_LE(worst, 2e-6f * largest) << preset << " " << bins << " bins, largest " << largest;
    }
  }
  EXPECT_GT(tables, 0);
}

// At a node the table holds the chain of that node's values exactly (t = 0: a + 0 * (b - a)).
TEST(FilmWhiteResponseTable, NodesAreTheChainOfTheCosineTablesNodes) {
  const FilmAtBins s("gold_500nm_on_copper", 16);
  ASSERT_TRUE(s.cosine.valid());
  const FilmWhiteResponseTable table(s.cosine, s.basis, s.white);
  for (int i = 0; i < s.cosine.intervals(); i += 37) {
    const float c = float(i) / float(s.cosine.intervals());
    if (int(c * float(s.cosine.intervals())) != i) continue;  // c rounds into the previous interval
    const Rgb exact = rgb_of_white_response(s.basis, s.white, s.cosine.row(i));
    const Rgb tabulated = table.at(c);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(tabulated[k], exact[k]) << "node " << i;
  }
}

}  // namespace
}  // namespace morpho
