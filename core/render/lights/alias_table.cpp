#include "render/lights/alias_table.h"

#include <algorithm>
#include <cmath>

namespace morpho {

AliasTable::AliasTable(std::span<const float> weights) {
  double total = 0.0;
  for (float w : weights) total += (std::isfinite(w) && w > 0.0f) ? double(w) : 0.0;
  if (!(total > 0.0)) return;
  const size_t n = weights.size();
  entries_.resize(n);
  std::vector<double> scaled(n);
  std::vector<uint32_t> small, large;
  for (size_t i = 0; i < n; ++i) {
    const double w = (std::isfinite(weights[i]) && weights[i] > 0.0f) ? double(weights[i]) : 0.0;
    entries_[i].pmf = float(w / total);
    scaled[i] = w / total * double(n);
    (scaled[i] < 1.0 ? small : large).push_back(uint32_t(i));
  }
  while (!small.empty() && !large.empty()) {
    const uint32_t s = small.back(), l = large.back();
    small.pop_back();
    entries_[s].threshold = float(scaled[s]);
    entries_[s].alias = l;
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left has weight 1 up to rounding.
  for (uint32_t i : large) entries_[i] = {1.0f, i, entries_[i].pmf};
  for (uint32_t i : small) entries_[i] = {1.0f, i, entries_[i].pmf};
}

uint32_t AliasTable::sample(float u, float& pmf) const {
  // One entry (a scene with one light): that entry, without the bucket arithmetic (the same index
  // and pmf the table gives: its threshold is 1 and u < 1).
  if (entries_.size() == 1) {
    pmf = entries_[0].pmf;
    return 0;
  }
  const float x = u * float(entries_.size());
  const uint32_t bucket = std::min(uint32_t(x), uint32_t(entries_.size() - 1));
  const float fraction = x - float(bucket);
  const Entry& e = entries_[bucket];
  const uint32_t index = fraction < e.threshold ? bucket : e.alias;
  pmf = entries_[index].pmf;
  return index;
}

}  // namespace morpho
