#include "geometry/motion.h"

#include <cmath>

#include "base/error.h"

namespace morpho {
namespace {

bool finite_transform(const Transform& t) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(t.m[r][c])) return false;
  return true;
}

float dot4(const Quaternion& a, const Quaternion& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

Quaternion normalized(Quaternion q) {
  const float len = std::sqrt(dot4(q, q));
  if (!(len > 0.0f)) return {};
  return {q.w / len, q.x / len, q.y / len, q.z / len};
}

}  // namespace

Quaternion quaternion_from_rotation(const float r[3][3]) {
  // Shepperd's method: divide by the largest of the four candidate magnitudes.
  const float trace = r[0][0] + r[1][1] + r[2][2];
  Quaternion q;
  if (trace > 0.0f) {
    const float s = 2.0f * std::sqrt(1.0f + trace);
    q = {0.25f * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s};
  } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
    const float s = 2.0f * std::sqrt(1.0f + r[0][0] - r[1][1] - r[2][2]);
    q = {(r[2][1] - r[1][2]) / s, 0.25f * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s};
  } else if (r[1][1] > r[2][2]) {
    const float s = 2.0f * std::sqrt(1.0f + r[1][1] - r[0][0] - r[2][2]);
    q = {(r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25f * s, (r[1][2] + r[2][1]) / s};
  } else {
    const float s = 2.0f * std::sqrt(1.0f + r[2][2] - r[0][0] - r[1][1]);
    q = {(r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25f * s};
  }
  return normalized(q);
}

void rotation_from_quaternion(const Quaternion& q, float r[3][3]) {
  const float w = q.w, x = q.x, y = q.y, z = q.z;
  r[0][0] = 1 - 2 * (y * y + z * z);
  r[0][1] = 2 * (x * y - w * z);
  r[0][2] = 2 * (x * z + w * y);
  r[1][0] = 2 * (x * y + w * z);
  r[1][1] = 1 - 2 * (x * x + z * z);
  r[1][2] = 2 * (y * z - w * x);
  r[2][0] = 2 * (x * z - w * y);
  r[2][1] = 2 * (y * z + w * x);
  r[2][2] = 1 - 2 * (x * x + y * y);
}

Quaternion slerp(const Quaternion& a, const Quaternion& b, float t) {
  const float cos_theta = dot4(a, b);
  if (cos_theta > 0.9995f) {
    return normalized({a.w + (b.w - a.w) * t, a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t});
  }
  const float theta = std::acos(clamp(cos_theta, -1.0f, 1.0f));
  // The unit quaternion orthogonal to a in the plane of a and b.
  const Quaternion perp =
      normalized({b.w - a.w * cos_theta, b.x - a.x * cos_theta, b.y - a.y * cos_theta, b.z - a.z * cos_theta});
  const float c = std::cos(theta * t), s = std::sin(theta * t);
  return {a.w * c + perp.w * s, a.x * c + perp.x * s, a.y * c + perp.y * s, a.z * c + perp.z * s};
}

bool decompose(const Transform& m, DecomposedTransform& out) {
  if (!finite_transform(m)) return false;
  Vec3 c0 = m.column(0), c1 = m.column(1), c2 = m.column(2);
  // Modified Gram-Schmidt: columns = Q U, U upper triangular with a positive diagonal.
  const float u00 = length(c0);
  if (!(u00 > 0.0f)) return false;
  const Vec3 q0 = c0 / u00;
  const float u01 = dot(q0, c1);
  c1 -= q0 * u01;
  const float u11 = length(c1);
  if (!(u11 > 0.0f)) return false;
  const Vec3 q1 = c1 / u11;
  const float u02 = dot(q0, c2);
  c2 -= q0 * u02;
  const float u12 = dot(q1, c2);
  c2 -= q1 * u12;
  float u22 = length(c2);
  if (!(u22 > 1e-30f * u00 * u11)) return false;
  Vec3 q2 = c2 / u22;
  if (dot(cross(q0, q1), q2) < 0.0f) {  // a mirror: keep R proper, the scale takes the sign
    q2 = -q2;
    u22 = -u22;
  }
  const float r[3][3] = {{q0.x, q1.x, q2.x}, {q0.y, q1.y, q2.y}, {q0.z, q1.z, q2.z}};
  out.rotation = quaternion_from_rotation(r);
  out.sxx = u00;
  out.sxy = u01;
  out.sxz = u02;
  out.syy = u11;
  out.syz = u12;
  out.szz = u22;
  out.translation = m.translation();
  return true;
}

Transform compose(const DecomposedTransform& d) {
  float r[3][3];
  rotation_from_quaternion(d.rotation, r);
  const float s[3][3] = {{d.sxx, d.sxy, d.sxz}, {0.0f, d.syy, d.syz}, {0.0f, 0.0f, d.szz}};
  Transform t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t.m[i][j] = r[i][0] * s[0][j] + r[i][1] * s[1][j] + r[i][2] * s[2][j];
  t.m[0][3] = d.translation.x;
  t.m[1][3] = d.translation.y;
  t.m[2][3] = d.translation.z;
  return t;
}

MotionTransform::MotionTransform(const std::vector<Transform>& keys, const std::string& what) {
  if (keys.size() < 2) throw InputError(what + ": motion needs at least two keys (got " + std::to_string(keys.size()) + ")");
  keys_.resize(keys.size());
  for (size_t k = 0; k < keys.size(); ++k) {
    if (!decompose(keys[k], keys_[k])) {
      throw InputError(what + ": motion key " + std::to_string(k) + " is singular (zero scale) or not finite");
    }
    // One hemisphere for consecutive keys, so slerp takes the short way (Cycles'
    // transform_motion_decompose does the same).
    if (k > 0 && dot4(keys_[k - 1].rotation, keys_[k].rotation) < 0.0f) {
      Quaternion& q = keys_[k].rotation;
      q = {-q.w, -q.x, -q.y, -q.z};
    }
  }
}

Transform MotionTransform::at(float time) const {
  uint32_t step;
  float t;
  motion_segment(time, uint32_t(keys_.size()), step, t);
  const DecomposedTransform& a = keys_[step];
  const DecomposedTransform& b = keys_[step + 1];
  DecomposedTransform d;
  d.rotation = slerp(a.rotation, b.rotation, t);
  d.sxx = lerp(t, a.sxx, b.sxx);
  d.sxy = lerp(t, a.sxy, b.sxy);
  d.sxz = lerp(t, a.sxz, b.sxz);
  d.syy = lerp(t, a.syy, b.syy);
  d.syz = lerp(t, a.syz, b.syz);
  d.szz = lerp(t, a.szz, b.szz);
  d.translation = lerp(t, a.translation, b.translation);
  return compose(d);
}

}  // namespace morpho
