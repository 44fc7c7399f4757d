// Motion blur transforms. A key (a 4x4 affine matrix at one shutter time) is decomposed into a
// translation T, a rotation R (unit quaternion) and an upper-triangular scale/skew S, M = T R S:
// exactly Embree's RTCQuaternionDecomposition, so the instance transform Embree traverses and the
// one the shading point is built from are the same function of time. Between keys T and S are
// interpolated linearly and R by slerp, as Cycles does (util/transform.h,
// transform_motion_array_interpolate); for rigid motion of a scaled object (the usual case) S is
// constant and this equals Cycles' polar decomposition, because a constant rotation factored out
// of S commutes with slerp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/math.h"

namespace morpho {

struct Quaternion {
  float w = 1.0f, x = 0.0f, y = 0.0f, z = 0.0f;  // w + xi + yj + zk
};

struct DecomposedTransform {
  Quaternion rotation;
  // Upper triangle of S, row-major: S = [[sxx, sxy, sxz], [0, syy, syz], [0, 0, szz]].
  float sxx = 1, sxy = 0, sxz = 0, syy = 1, syz = 0, szz = 1;
  Vec3 translation;
};

// QR (Gram-Schmidt on the columns) of the 3x3 part: R proper (det +1); a mirrored matrix gets
// a negative szz. False when the matrix is singular or not finite.
bool decompose(const Transform& m, DecomposedTransform& out);
Transform compose(const DecomposedTransform& d);
Quaternion quaternion_from_rotation(const float r[3][3]);  // r orthonormal, det +1
void rotation_from_quaternion(const Quaternion& q, float r[3][3]);
// Spherical interpolation without the sign flip (keys are matched to one hemisphere up front),
// normalised linear interpolation when the keys are nearly equal (as Cycles' quat_interpolate).
Quaternion slerp(const Quaternion& a, const Quaternion& b, float t);

// Keys evenly spaced over the shutter: key k at time k / (n - 1), time in [0, 1].
class MotionTransform {
 public:
  MotionTransform() = default;
  // Throws InputError (naming `what`) for fewer than two keys or a singular / non-finite key.
  MotionTransform(const std::vector<Transform>& keys, const std::string& what);

  bool empty() const { return keys_.empty(); }
  size_t size() const { return keys_.size(); }
  const std::vector<DecomposedTransform>& keys() const { return keys_; }
  Transform at(float time) const;

 private:
  std::vector<DecomposedTransform> keys_;
};

// Which pair of keys a time falls between, and where: Embree's and Cycles' convention
// (step = min(floor(time (n-1)), n-2), t = time (n-1) - step), time clamped to [0, 1].
inline void motion_segment(float time, uint32_t keys, uint32_t& step, float& t) {
  const float f = clamp(time, 0.0f, 1.0f) * float(keys - 1);
  step = std::min(uint32_t(f), keys - 2);
  t = f - float(step);
}

}  // namespace morpho
