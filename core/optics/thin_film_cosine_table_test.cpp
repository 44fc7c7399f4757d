// The colour passes' table of a film's reflectance against cos(theta), against the exact kernel.
#include "optics/thin_film_cosine_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "optics/thin_film_presets.h"

namespace morpho {
namespace {

// Largest |table - kernel| over a dense sweep of cos (every 1e-4, both ends) and random cosines.
float max_difference(const PreparedThinFilm& film, const FilmCosineTable& table) {
  std::vector<float> exact(film.value_count()), tabulated(film.value_count());
  float worst = 0.0f;
  auto compare = [&](float c) {
    film.reflectance(c, exact);
    table.reflectance(c, tabulated.data());
    for (size_t k = 0; k < exact.size(); ++k) worst = std::max(worst, std::abs(exact[k] - tabulated[k]));
  };
  for (int i = 0; i <= 10000; ++i) compare(float(i) * 1e-4f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 4000; ++i) compare(u(rng));
  return worst;
}

// Every preset at the hybrid mode's 16 bins (point and bin-averaged) and at 32 bins: where a table
// is made it is within the tolerance everywhere, not only where it was checked while built.
TEST(FilmCosineTable, MatchesTheKernelWithinItsToleranceForEveryPreset) {
  const SpectralGrid grids[] = {{380.0f, 720.0f, 16}, {360.0f, 830.0f, 32}};
  int tables = 0;
  for (const ThinFilmPresetInfo& info : thin_film_presets()) {
    const ThinFilm film = thin_film_preset(info.name);
    for (const SpectralGrid& grid : grids) {
      for (int per_bin : {1, 4}) {
        const PreparedThinFilm prepared(film, grid, per_bin);
        const FilmCosineTable table(prepared);
        if (!table.valid()) continue;
        ++tables;
        const float worst = max_difference(prepared, table);
        EXPECT_LE(worst, 1.5f * FilmCosineTable::kDefaultTolerance)
            << info.name << " " << grid.n << " bins x" << per_bin << ", " << table.intervals() << " intervals";
        EXPECT_LE(table.build_error(), FilmCosineTable::kDefaultTolerance);
      }
    }
  }
  EXPECT_GT(tables, 0);
}

// The gold bug's film (the bench scene) gets a table, within 2e-5 of the kernel.
TEST(FilmCosineTable, TheGoldFilmIsTabulated) {
  const PreparedThinFilm prepared(thin_film_preset("gold_500nm_on_copper"), SpectralGrid{380.0f, 720.0f, 16});
  const FilmCosineTable table(prepared);
  ASSERT_TRUE(table.valid());
  EXPECT_LE(max_difference(prepared, table), 2e-5f);
  // Ends and out-of-range cosines clamp as the kernel does.
  std::vector<float> exact(prepared.value_count()), tabulated(prepared.value_count());
  for (float c : {0.0f, 1.0f, -0.5f, 2.0f, std::nanf("")}) {
    prepared.reflectance(c, exact);
    table.reflectance(c, tabulated.data());
    for (size_t k = 0; k < exact.size(); ++k) EXPECT_NEAR(tabulated[k], exact[k], 1e-6f) << c;
  }
}

// A stack 0.4 mm thick oscillates in cos faster than the finest table follows: no table.
TEST(FilmCosineTable, AFilmTooThickForTheTableGetsNone) {
  const ThinFilm thick({{ComplexIndex(2.4, 0.0), 400000.0}}, ComplexIndex(1.5, 0.0), ComplexIndex(1.0, 0.0));
  const PreparedThinFilm prepared(thick, SpectralGrid{380.0f, 720.0f, 16});
  const FilmCosineTable table(prepared);
  EXPECT_FALSE(table.valid());
  // A looser tolerance accepts a coarser table.
  const PreparedThinFilm gold(thin_film_preset("gold_500nm_on_copper"), SpectralGrid{380.0f, 720.0f, 16});
  EXPECT_LT(FilmCosineTable(gold, 1e-3f).intervals(), FilmCosineTable(gold).intervals());
}

}  // namespace
}  // namespace morpho
