// The "safe" scalar and vector functions Blender's nodes are defined with (Cycles'
// util/math.h): division by zero gives 0, logarithms of non-positive numbers give 0, and so on.
// The shader operations use these so their values equal Cycles'.
#pragma once

#include <cfloat>
#include <cmath>

#include "base/math.h"

namespace morpho::svm {

inline float safe_divide(float a, float b) { return b != 0.0f ? a / b : 0.0f; }
inline Vec3 safe_divide(Vec3 a, Vec3 b) { return {safe_divide(a.x, b.x), safe_divide(a.y, b.y), safe_divide(a.z, b.z)}; }
inline Vec3 safe_divide(Vec3 a, float b) { return b != 0.0f ? a / b : Vec3(); }
inline float safe_powf(float a, float b) {
  if (a < 0.0f && b != float(int(b))) return 0.0f;
  return std::pow(a, b);
}
inline float safe_logf(float a, float b) {
  if (a <= 0.0f || b <= 0.0f) return 0.0f;
  return safe_divide(std::log(a), std::log(b));
}
inline float safe_sqrtf(float a) { return std::sqrt(std::max(a, 0.0f)); }
inline float inverse_sqrtf(float a) { return a > 0.0f ? 1.0f / std::sqrt(a) : 0.0f; }
inline float safe_asinf(float a) { return std::asin(clamp(a, -1.0f, 1.0f)); }
inline float safe_acosf(float a) { return std::acos(clamp(a, -1.0f, 1.0f)); }
inline float safe_modulo(float a, float b) { return b != 0.0f ? std::fmod(a, b) : 0.0f; }
inline float fractf(float a) { return a - std::floor(a); }
inline float wrapf(float value, float max, float min) {
  const float range = max - min;
  return range != 0.0f ? value - range * std::floor((value - min) / range) : min;
}
inline float pingpongf(float a, float b) {
  return b != 0.0f ? std::fabs(fractf((a - b) / (b * 2.0f)) * b * 2.0f - b) : 0.0f;
}
inline float smoothminf(float a, float b, float k) {
  if (k == 0.0f) return std::fmin(a, b);
  const float h = std::fmax(k - std::fabs(a - b), 0.0f) / k;
  return std::fmin(a, b) - h * h * h * k * (1.0f / 6.0f);
}
inline float compatible_signf(float f) { return f == 0.0f ? 0.0f : (f < 0.0f ? -1.0f : 1.0f); }
inline float signf(float f) { return f < 0.0f ? -1.0f : 1.0f; }
// fmin(fmax(a, 0), 1) without the two libm calls (fminf and fmaxf are calls through the PLT at
// -O3 without -ffast-math: ~30 instructions a Principled BSDF evaluation spent on its clamps):
// the same float for every one of the 2^32 inputs, -0 -> +0 and quiet NaN -> 0 included; only an
// unordered input (a NaN: glibc's fmaxf passes a signalling one on) takes the library's path.
inline float saturatef(float a) {
  if (a > 0.0f) return a < 1.0f ? a : 1.0f;
  return a == a ? 0.0f : std::fmin(std::fmax(a, 0.0f), 1.0f);
}
inline Vec3 saturate(Vec3 a) { return {saturatef(a.x), saturatef(a.y), saturatef(a.z)}; }
inline float mix(float a, float b, float t) { return a + t * (b - a); }
inline Vec3 mix(Vec3 a, Vec3 b, float t) { return a + (b - a) * t; }
// Cycles' interp(a, b, t) = (1 - t) a + t b, a different rounding from mix.
inline Vec3 interp(Vec3 a, Vec3 b, float t) { return a * (1.0f - t) + b * t; }
// Cycles' smoothstep: 0 below edge0, 1 from edge1 on (its own edge handling).
inline float smoothstepf(float edge0, float edge1, float x) {
  if (x < edge0) return 0.0f;
  if (x >= edge1) return 1.0f;
  const float t = (x - edge0) / (edge1 - edge0);
  return (3.0f - 2.0f * t) * (t * t);
}
inline float ensure_finite(float v) { return std::isfinite(v) ? v : 0.0f; }
inline Vec3 safe_normalize(Vec3 a) {
  const float t = length(a);
  return t != 0.0f ? a * (1.0f / t) : a;
}
inline Vec3 fabs(Vec3 a) { return {std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)}; }
inline Vec3 floor(Vec3 a) { return {std::floor(a.x), std::floor(a.y), std::floor(a.z)}; }
inline bool is_zero(Vec3 a) { return a.x == 0.0f && a.y == 0.0f && a.z == 0.0f; }
inline float average(Vec3 a) { return (a.x + a.y + a.z) * (1.0f / 3.0f); }
// Scene-linear luminance as Cycles converts colour to float (linear_rgb_to_gray with the Y row
// of Blender's Linear -> XYZ matrix).
inline float linear_rgb_to_gray(Vec3 c) { return 0.2126729f * c.x + 0.7151522f * c.y + 0.0721750f * c.z; }
inline float floorfrac(float x, int* i) {
  const float f = std::floor(x);
  *i = int(f);
  return x - f;
}

}  // namespace morpho::svm
