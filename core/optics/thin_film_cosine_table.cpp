#include "optics/thin_film_cosine_table.h"

#include <algorithm>
#include <cmath>
#include <span>

namespace morpho {

FilmCosineTable::FilmCosineTable(const PreparedThinFilm& film, float tolerance) : values_(film.value_count()) {
  std::vector<float> exact(values_), interpolated(values_);
  for (int n = kMinIntervals; n <= kMaxIntervals; n *= 2) {
    std::vector<float> table((size_t(n) + 1) * values_);
    for (int i = 0; i <= n; ++i) film.reflectance(float(i) / float(n), std::span<float>(&table[size_t(i) * values_], values_));
    intervals_ = n;
    table_ = std::move(table);
    float worst = 0.0f;
    for (int i = 0; i < n && worst <= tolerance; ++i) {
      for (const float t : {0.25f, 0.5f, 0.75f}) {
        const float c = (float(i) + t) / float(n);
        film.reflectance(c, exact);
        reflectance(c, interpolated.data());
        for (size_t k = 0; k < values_; ++k) worst = std::max(worst, std::abs(exact[k] - interpolated[k]));
      }
    }
    if (worst <= tolerance) {
      build_error_ = worst;
      return;
    }
  }
  intervals_ = 0;  // too fast an oscillation for kMaxIntervals: no table
  table_.clear();
}

void FilmCosineTable::reflectance(float cos_theta, float* out) const {
  const float c = cos_theta > 0.0f ? std::min(cos_theta, 1.0f) : 0.0f;
  const float x = c * float(intervals_);
  const int i = std::min(int(x), intervals_ - 1);
  const float t = x - float(i);
  const float* a = &table_[size_t(i) * values_];
  const float* b = a + values_;
  for (size_t k = 0; k < values_; ++k) out[k] = a[k] + t * (b[k] - a[k]);
}

}  // namespace morpho
