// Color Ramp, RGB/Vector Curves and Float Curve: lookups in tables the add-on bakes with Blender's
// own evaluation (ColorRamp.evaluate, CurveMapping.evaluate at 256 points), as Cycles bakes them
// (svm/ramp.h; the Color Ramp's interpolation mode lives in the table, Constant turns the
// lookup's linear interpolation off).
#include "shading/op_ramp.h"
#include "shading/op_families.h"

#include <algorithm>

#include "shading/svm_math.h"

namespace morpho {

namespace {

// Constants layout: ramp: N x RGBA; curves: min_x, max_x, then N x RGB; float curve: min, max, N x value.
void op_color_ramp(const int32_t* a, EvalState& s) {
  const float* table = s.program.constants().data() + a[2];
  const int n = a[3] / 4;
  float rgba[4];
  ramp_lookup(table, 4, n, s.f(a[1]), a[0] != 0, false, rgba);
  s.set(a[4], Vec3(rgba[0], rgba[1], rgba[2]));
  s.set(a[5], rgba[3]);
}

void op_rgb_curves(const int32_t* a, EvalState& s) {
  const float* data = s.program.constants().data() + a[3];
  const int n = (a[4] - 2) / 3;
  const float min_x = data[0], range_x = data[1] - data[0];
  const float fac = s.f(a[1]);
  const Vec3 color = s.v(a[2]);
  Vec3 out;
  for (int c = 0; c < 3; ++c) {
    float rgb[3];
    ramp_lookup(data + 2, 3, n, (color[c] - min_x) / range_x, true, a[0] != 0, rgb);
    out[c] = rgb[c];
  }
  s.set(a[5], color * (1.0f - fac) + out * fac);
}

void op_float_curve(const int32_t* a, EvalState& s) {
  const float* data = s.program.constants().data() + a[3];
  const int n = a[4] - 2;
  const float fac = s.f(a[1]), in = s.f(a[2]);
  float v;
  ramp_lookup(data + 2, 1, n, (in - data[0]) / (data[1] - data[0]), true, a[0] != 0, &v);
  s.set(a[5], (1.0f - fac) * in + fac * v);
}

constexpr OpDef kColorRamp{"color_ramp", "pfcnVF", op_color_ramp};
constexpr OpDef kRgbCurves{"rgb_curves", "pfvcnV", op_rgb_curves};
constexpr OpDef kFloatCurve{"float_curve", "pffcnF", op_float_curve};
constexpr const OpDef* kOps[] = {&kColorRamp, &kRgbCurves, &kFloatCurve};

}  // namespace

void ramp_lookup(const float* table, int width, int n, float f, bool interpolate, bool extrapolate, float* out) {
  if (n < 1) {
    std::fill_n(out, width, 0.0f);
    return;
  }
  if (extrapolate && n >= 2 && (f < 0.0f || f > 1.0f)) {
    const float* t0 = f < 0.0f ? table : table + size_t(n - 1) * size_t(width);
    const float* t1 = f < 0.0f ? table + width : table + size_t(n - 2) * size_t(width);
    const float d = f < 0.0f ? -f : f - 1.0f;
    for (int c = 0; c < width; ++c) out[c] = t0[c] + (t0[c] - t1[c]) * d * float(n - 1);
    return;
  }
  f = svm::saturatef(f) * float(n - 1);
  const int i = std::clamp(int(f), 0, n - 1);  // NaN becomes entry 0
  const float t = f - float(i);
  const float* a = table + size_t(i) * size_t(width);
  for (int c = 0; c < width; ++c) out[c] = a[c];
  if (interpolate && t > 0.0f) {
    const float* b = a + width;
    for (int c = 0; c < width; ++c) out[c] = (1.0f - t) * a[c] + t * b[c];
  }
}

std::span<const OpDef* const> ramp_ops() { return kOps; }

}  // namespace morpho
