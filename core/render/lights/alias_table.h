// Walker's alias method (Vose 1991, "A Linear Algorithm for Generating Random Numbers with a
// Given Distribution"): picks index i with probability w_i / sum w in O(1), whatever the number
// of entries, so next-event estimation never loops over the lights (pbrt-v4 PowerLightSampler
// uses the same table over light powers).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace morpho {

class AliasTable {
 public:
  AliasTable() = default;
  // Non-negative weights; entries of weight 0 are never picked. All zero (or empty): empty().
  explicit AliasTable(std::span<const float> weights);

  bool empty() const { return entries_.empty(); }
  size_t size() const { return entries_.size(); }
  // The index for u in [0, 1) and its probability.
  uint32_t sample(float u, float& pmf) const;
  float pmf(uint32_t index) const { return index < entries_.size() ? entries_[index].pmf : 0.0f; }

 private:
  struct Entry {
    float threshold;  // keep this index when the fraction inside the bucket is below it
    uint32_t alias;
    float pmf;
  };
  std::vector<Entry> entries_;
};

}  // namespace morpho
