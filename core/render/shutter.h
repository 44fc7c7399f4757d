// The shutter: when within the exposure a camera sample is taken. Cycles draws a uniform sample
// through the inverted CDF of Blender's shutter curve (render.motion_blur_shutter_curve); this is
// the same table (Cycles scene/camera.cpp, util_cdf_inverted with SHUTTER_TABLE_SIZE 256, and
// lookup_table_read), so the time density follows the curve exactly as there.
#pragma once

#include <vector>

namespace morpho {

class Shutter {
 public:
  static constexpr int kTableSize = 256;

  // `curve`: the shutter curve's values at i / (n - 1) (Blender samples it at 256 points); empty
  // means the flat curve. Throws InputError for negative, non-finite or all-zero values.
  explicit Shutter(const std::vector<float>& curve = {});

  // The time within the shutter, in [0, 1], for a uniform sample u in [0, 1).
  float time(float u) const;
  const std::vector<float>& table() const { return table_; }

 private:
  std::vector<float> table_;  // inverted CDF at (i + 0.5) / kTableSize
};

}  // namespace morpho
