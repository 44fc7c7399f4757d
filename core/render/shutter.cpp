#include "render/shutter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "base/math.h"

namespace morpho {
namespace {

// Cycles' shutter_curve_eval: the curve is read at position x * n - 1 (so its first sample
// stands at x = 1/n), linearly interpolated. At x = 0 Cycles reads one element before the table;
// the first element is used there instead.
float curve_at(const std::vector<float>& curve, float x) {
  if (curve.empty()) return 1.0f;
  const float position = clamp(x, 0.0f, 1.0f) * float(curve.size()) - 1.0f;
  const int index = std::max(0, int(position));
  const float frac = position - float(index);
  if (index < int(curve.size()) - 1) return lerp(frac, curve[size_t(index)], curve[size_t(index) + 1]);
  return curve.back();
}

}  // namespace

Shutter::Shutter(const std::vector<float>& curve) {
  for (size_t i = 0; i < curve.size(); ++i) {
    if (!std::isfinite(curve[i]) || curve[i] < 0.0f) {
      throw InputError("shutter curve ('shutter_curve'): value " + std::to_string(i) + " is negative or not finite");
    }
  }
  // CDF of |curve| at kTableSize - 1 points x_i = i / (kTableSize - 2) (util_cdf_evaluate with
  // resolution kTableSize - 1).
  const int resolution = kTableSize - 1;
  std::vector<float> cdf(size_t(resolution) + 1, 0.0f);
  for (int i = 0; i < resolution; ++i) {
    const float x = float(i) / float(resolution - 1);
    cdf[size_t(i) + 1] = cdf[size_t(i)] + std::abs(curve_at(curve, x));
  }
  const float total = cdf.back();
  if (!(total > 0.0f)) throw InputError("shutter curve ('shutter_curve'): it is zero everywhere, so the shutter never opens");
  for (float& c : cdf) c /= total;
  cdf.back() = 1.0f;

  // Inverted at the centres of kTableSize cells (util_cdf_invert, not symmetric).
  table_.resize(kTableSize);
  for (int i = 0; i < kTableSize; ++i) {
    const float x = (float(i) + 0.5f) / float(kTableSize);
    int index = int(std::upper_bound(cdf.begin(), cdf.end(), x) - cdf.begin()) - 1;
    float t = 0.0f;
    if (index < int(cdf.size()) - 1) {
      const float width = cdf[size_t(index) + 1] - cdf[size_t(index)];
      t = width > 0.0f ? (x - cdf[size_t(index)]) / width : 0.0f;
    } else {
      index = kTableSize;
    }
    table_[size_t(i)] = (float(index) + t) / float(kTableSize);
  }
}

float Shutter::time(float u) const {
  // lookup_table_read: linear between the table's entries, u spread over its full length.
  const float x = clamp(u, 0.0f, 1.0f) * float(kTableSize - 1);
  const int index = std::min(int(x), kTableSize - 1);
  const int next = std::min(index + 1, kTableSize - 1);
  const float t = x - float(index);
  return lerp(t, table_[size_t(index)], table_[size_t(next)]);
}

}  // namespace morpho
