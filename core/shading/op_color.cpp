// Colour nodes: Mix (colour, float, vector; every blend mode of Cycles' svm/color_util.h),
// Invert, Hue/Saturation/Value, Bright/Contrast, Gamma, Separate/Combine Color (RGB, HSV, HSL)
// and XYZ, Blackbody, Wavelength.
#include "shading/op_color.h"
#include "shading/op_families.h"

#include <cmath>

#include "shading/color_util.h"
#include "shading/svm_math.h"

namespace morpho {
namespace {

using namespace svm;

constexpr const char* kBlendModes[] = {"MIX",        "DARKEN",       "MULTIPLY",   "BURN",       "LIGHTEN", "SCREEN",
                                       "DODGE",      "ADD",          "OVERLAY",    "SOFT_LIGHT", "LINEAR_LIGHT",
                                       "DIFFERENCE", "SUBTRACT",     "DIVIDE",     "HUE",        "SATURATION",
                                       "COLOR",      "VALUE"};
enum BlendMode {
  kMix, kDarken, kMultiply, kBurn, kLighten, kScreen, kDodge, kAdd, kOverlay, kSoftLight, kLinearLight,
  kDifference, kSubtract, kDivide, kHue, kSaturation, kColor, kValue
};

// Per channel of the blend modes that treat channels alike.
template <class F>
Vec3 per_channel(Vec3 a, Vec3 b, F f) {
  return {f(a.x, b.x), f(a.y, b.y), f(a.z, b.z)};
}

float overlay(float t, float c1, float c2) {
  const float tm = 1.0f - t;
  return c1 < 0.5f ? c1 * (tm + 2.0f * t * c2) : 1.0f - (tm + 2.0f * t * (1.0f - c2)) * (1.0f - c1);
}

float dodge(float t, float c1, float c2) {
  if (c1 == 0.0f) return c1;
  const float tmp = 1.0f - t * c2;
  if (tmp <= 0.0f) return 1.0f;
  const float r = c1 / tmp;
  return r > 1.0f ? 1.0f : r;
}

float burn(float t, float c1, float c2) {
  const float tmp = (1.0f - t) + t * c2;
  if (tmp <= 0.0f) return 0.0f;
  const float r = 1.0f - (1.0f - c1) / tmp;
  return r < 0.0f ? 0.0f : (r > 1.0f ? 1.0f : r);
}

void op_mix_color(const int32_t* a, EvalState& s) {
  float t = s.f(a[3]);
  if (a[1]) t = saturatef(t);
  Vec3 r = shader_mix(a[0], t, s.v(a[4]), s.v(a[5]));
  if (a[2]) r = saturate(r);
  s.set(a[6], r);
}

void op_mix_float(const int32_t* a, EvalState& s) {
  float t = s.f(a[1]);
  if (a[0]) t = saturatef(t);
  s.set(a[4], s.f(a[2]) * (1.0f - t) + s.f(a[3]) * t);
}

void op_mix_vector(const int32_t* a, EvalState& s) {
  float t = s.f(a[1]);
  if (a[0]) t = saturatef(t);
  s.set(a[4], s.v(a[2]) * (1.0f - t) + s.v(a[3]) * t);
}

void op_mix_vector_non_uniform(const int32_t* a, EvalState& s) {
  Vec3 t = s.v(a[1]);
  if (a[0]) t = saturate(t);
  s.set(a[4], s.v(a[2]) * (Vec3(1.0f) - t) + s.v(a[3]) * t);
}

void op_invert(const int32_t* a, EvalState& s) {
  const float f = s.f(a[0]);
  const Vec3 c = s.v(a[1]);
  s.set(a[2], per_channel(c, c, [f](float x, float) { return f * (1.0f - x) + (1.0f - f) * x; }));
}

// Cycles' svm_node_hsv: (hue, saturation, value, fac, colour) -> colour.
void op_hue_saturation(const int32_t* a, EvalState& s) {
  const float hue = s.f(a[0]), sat = s.f(a[1]), val = s.f(a[2]), fac = s.f(a[3]);
  const Vec3 in = s.v(a[4]);
  Vec3 c = rgb_to_hsv(in);
  c.x = std::fmod(c.x + hue + 0.5f, 1.0f);  // fmod, not a wrap: as Cycles (negative hues stay)
  c.y = saturatef(c.y * sat);
  c.z *= val;
  c = hsv_to_rgb(c);
  c = c * fac + in * (1.0f - fac);
  s.set(a[5], max(c, Vec3(0.0f)));
}

void op_bright_contrast(const int32_t* a, EvalState& s) {
  const Vec3 c = s.v(a[0]);
  const float bright = s.f(a[1]), contrast = s.f(a[2]);
  const float m = 1.0f + contrast, b = bright - contrast * 0.5f;
  s.set(a[3], per_channel(c, c, [m, b](float x, float) { return std::max(m * x + b, 0.0f); }));
}

void op_gamma(const int32_t* a, EvalState& s) {
  Vec3 c = s.v(a[0]);
  const float gamma = s.f(a[1]);
  if (gamma == 0.0f) c = Vec3(1.0f);
  else c = per_channel(c, c, [gamma](float x, float) { return x > 0.0f ? std::pow(x, gamma) : x; });
  s.set(a[2], c);
}

constexpr const char* kColorModels[] = {"RGB", "HSV", "HSL"};

void op_separate_color(const int32_t* a, EvalState& s) {
  Vec3 c = s.v(a[1]);
  if (a[0] == 1) c = rgb_to_hsv(c);
  else if (a[0] == 2) c = rgb_to_hsl(c);
  s.set(a[2], c.x);
  s.set(a[3], c.y);
  s.set(a[4], c.z);
}

void op_combine_color(const int32_t* a, EvalState& s) {
  Vec3 c(s.f(a[1]), s.f(a[2]), s.f(a[3]));
  if (a[0] == 1) c = hsv_to_rgb(c);
  else if (a[0] == 2) c = hsl_to_rgb(c);
  s.set(a[4], c);
}

void op_separate_xyz(const int32_t* a, EvalState& s) {
  const Vec3 v = s.v(a[0]);
  s.set(a[1], v.x);
  s.set(a[2], v.y);
  s.set(a[3], v.z);
}

void op_combine_xyz(const int32_t* a, EvalState& s) { s.set(a[3], Vec3(s.f(a[0]), s.f(a[1]), s.f(a[2]))); }
void op_blackbody(const int32_t* a, EvalState& s) { s.set(a[1], blackbody_rgb(s.f(a[0]))); }
void op_wavelength(const int32_t* a, EvalState& s) { s.set(a[1], wavelength_rgb(s.f(a[0]))); }

constexpr OpDef kMixColor{"mix_color", "pppfvvV", op_mix_color, false, kBlendModes};
constexpr OpDef kMixFloat{"mix_float", "pfffF", op_mix_float};
constexpr OpDef kMixVector{"mix_vector", "pfvvV", op_mix_vector};
constexpr OpDef kMixVectorNonUniform{"mix_vector_non_uniform", "pvvvV", op_mix_vector_non_uniform};
constexpr OpDef kInvert{"invert", "fvV", op_invert};
constexpr OpDef kHueSaturation{"hue_saturation", "ffffvV", op_hue_saturation};
constexpr OpDef kBrightContrast{"bright_contrast", "vffV", op_bright_contrast};
constexpr OpDef kGamma{"gamma", "vfV", op_gamma};
constexpr OpDef kSeparateColor{"separate_color", "pvFFF", op_separate_color, false, kColorModels};
constexpr OpDef kCombineColor{"combine_color", "pfffV", op_combine_color, false, kColorModels};
constexpr OpDef kSeparateXyz{"separate_xyz", "vFFF", op_separate_xyz};
constexpr OpDef kCombineXyz{"combine_xyz", "fffV", op_combine_xyz};
constexpr OpDef kBlackbody{"blackbody", "fV", op_blackbody};
constexpr OpDef kWavelength{"wavelength", "fV", op_wavelength};
constexpr const OpDef* kOps[] = {&kMixColor,    &kMixFloat,      &kMixVector,    &kMixVectorNonUniform, &kInvert,
                                 &kHueSaturation, &kBrightContrast, &kGamma,       &kSeparateColor,      &kCombineColor,
                                 &kSeparateXyz, &kCombineXyz,    &kBlackbody,    &kWavelength};

}  // namespace

Vec3 shader_mix(int mode, float t, Vec3 c1, Vec3 c2) {
  const float tm = 1.0f - t;
  switch (BlendMode(mode)) {
    case kMix: return interp(c1, c2, t);
    case kAdd: return interp(c1, c1 + c2, t);
    case kMultiply: return interp(c1, c1 * c2, t);
    case kScreen: return Vec3(1.0f) - (Vec3(tm) + t * (Vec3(1.0f) - c2)) * (Vec3(1.0f) - c1);
    case kOverlay: return per_channel(c1, c2, [t](float x, float y) { return overlay(t, x, y); });
    case kSubtract: return interp(c1, c1 - c2, t);
    case kDivide:
      return per_channel(c1, c2, [t, tm](float x, float y) { return y != 0.0f ? tm * x + t * x / y : x; });
    case kDifference: return interp(c1, fabs(c1 - c2), t);
    case kDarken: return interp(c1, min(c1, c2), t);
    case kLighten: return interp(c1, max(c1, c2), t);
    case kDodge: return per_channel(c1, c2, [t](float x, float y) { return dodge(t, x, y); });
    case kBurn: return per_channel(c1, c2, [t](float x, float y) { return burn(t, x, y); });
    case kHue: {
      const Vec3 hsv2 = rgb_to_hsv(c2);
      if (hsv2.y == 0.0f) return c1;
      Vec3 hsv = rgb_to_hsv(c1);
      hsv.x = hsv2.x;
      return interp(c1, hsv_to_rgb(hsv), t);
    }
    case kSaturation: {
      Vec3 hsv = rgb_to_hsv(c1);
      if (hsv.y == 0.0f) return c1;
      hsv.y = tm * hsv.y + t * rgb_to_hsv(c2).y;
      return hsv_to_rgb(hsv);
    }
    case kValue: {
      Vec3 hsv = rgb_to_hsv(c1);
      hsv.z = tm * hsv.z + t * rgb_to_hsv(c2).z;
      return hsv_to_rgb(hsv);
    }
    case kColor: {
      const Vec3 hsv2 = rgb_to_hsv(c2);
      if (hsv2.y == 0.0f) return c1;
      Vec3 hsv = rgb_to_hsv(c1);
      hsv.x = hsv2.x;
      hsv.y = hsv2.y;
      return interp(c1, hsv_to_rgb(hsv), t);
    }
    case kSoftLight: {
      const Vec3 one(1.0f);
      const Vec3 scr = one - (one - c2) * (one - c1);
      return tm * c1 + t * ((one - c1) * c2 * c1 + c1 * scr);
    }
    case kLinearLight: return c1 + t * (2.0f * c2 + Vec3(-1.0f));
  }
  return Vec3();
}

std::span<const OpDef* const> color_ops() { return kOps; }

}  // namespace morpho
