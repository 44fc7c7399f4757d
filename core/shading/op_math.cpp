// Math, Vector Math, Clamp, Map Range and the implicit socket conversions, with the semantics of
// Cycles' svm/math_util.h, map_range.h, clamp.h and convert.h.
#include "shading/op_math.h"
#include "shading/op_families.h"

#include <cmath>

#include "shading/svm_math.h"

namespace morpho {
namespace {

using namespace svm;

// Modes in Blender's enum identifiers; the index is the op's first parameter.
constexpr const char* kMathModes[] = {
    "ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "POWER", "LOGARITHM", "SQRT", "INVERSE_SQRT",
    "ABSOLUTE", "EXPONENT", "MINIMUM", "MAXIMUM", "LESS_THAN", "GREATER_THAN", "SIGN", "COMPARE",
    "SMOOTH_MIN", "SMOOTH_MAX", "ROUND", "FLOOR", "CEIL", "TRUNC", "FRACT", "MODULO", "WRAP", "SNAP",
    "PINGPONG", "SINE", "COSINE", "TANGENT", "ARCSINE", "ARCCOSINE", "ARCTANGENT", "ARCTAN2", "SINH",
    "COSH", "TANH", "RADIANS", "DEGREES"};

enum MathMode {
  kAdd, kSubtract, kMultiply, kDivide, kMultiplyAdd, kPower, kLogarithm, kSqrt, kInverseSqrt, kAbsolute,
  kExponent, kMinimum, kMaximum, kLessThan, kGreaterThan, kSign, kCompare, kSmoothMin, kSmoothMax, kRound,
  kFloor, kCeil, kTrunc, kFract, kModulo, kWrap, kSnap, kPingpong, kSine, kCosine, kTangent, kArcsine,
  kArccosine, kArctangent, kArctan2, kSinh, kCosh, kTanh, kRadians, kDegrees
};

constexpr const char* kVectorMathModes[] = {
    "ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "CROSS_PRODUCT", "PROJECT", "REFLECT", "REFRACT",
    "FACEFORWARD", "DOT_PRODUCT", "DISTANCE", "LENGTH", "SCALE", "NORMALIZE", "ABSOLUTE", "MINIMUM", "MAXIMUM",
    "FLOOR", "CEIL", "FRACTION", "MODULO", "WRAP", "SNAP", "SINE", "COSINE", "TANGENT"};

enum VectorMode {
  vAdd, vSubtract, vMultiply, vDivide, vMultiplyAdd, vCross, vProject, vReflect, vRefract, vFaceforward,
  vDot, vDistance, vLength, vScale, vNormalize, vAbsolute, vMinimum, vMaximum, vFloor, vCeil, vFraction,
  vModulo, vWrap, vSnap, vSine, vCosine, vTangent
};

constexpr const char* kClampModes[] = {"MINMAX", "RANGE"};
constexpr const char* kMapRangeModes[] = {"LINEAR", "STEPPED", "SMOOTHSTEP", "SMOOTHERSTEP"};
enum MapRangeMode { kLinear, kStepped, kSmoothstep, kSmootherstep };

Vec3 map3(Vec3 a, float (*fn)(float)) { return {fn(a.x), fn(a.y), fn(a.z)}; }

void op_math(const int32_t* a, EvalState& s) {
  float r = shader_math(a[0], s.f(a[2]), s.f(a[3]), s.f(a[4]));
  if (a[1]) r = saturatef(r);
  s.set(a[5], r);
}

void op_vector_math(const int32_t* a, EvalState& s) {
  float value = 0.0f;
  const Vec3 vector = shader_vector_math(a[0], s.v(a[1]), s.v(a[2]), s.v(a[3]), s.f(a[4]), value);
  s.set(a[5], value);
  s.set(a[6], vector);
}

// Cycles' svm_node_clamp; RANGE swaps min and max when min > max.
void op_clamp(const int32_t* a, EvalState& s) {
  const float value = s.f(a[1]), lo = s.f(a[2]), hi = s.f(a[3]);
  // Cycles' clamp(a, mn, mx) = min(max(a, mn), mx): with min > max, MINMAX gives max.
  auto cycles_clamp = [](float v, float mn, float mx) { return std::fmin(std::fmax(v, mn), mx); };
  s.set(a[4], (a[0] == 1 && lo > hi) ? cycles_clamp(value, hi, lo) : cycles_clamp(value, lo, hi));
}

float smootherstep(float edge0, float edge1, float x) {
  x = clamp(safe_divide(x - edge0, edge1 - edge0), 0.0f, 1.0f);
  return x * x * x * (x * (x * 6.0f - 15.0f) + 10.0f);
}

float clamp_range(float v, float a, float b) { return a > b ? clamp(v, b, a) : clamp(v, a, b); }

// Cycles' svm_node_map_range; "Clamp" (Cycles adds a Clamp node in RANGE mode) applies to the
// linear and stepped modes only, as in Blender.
void op_map_range(const int32_t* a, EvalState& s) {
  const float value = s.f(a[2]), from_min = s.f(a[3]), from_max = s.f(a[4]), to_min = s.f(a[5]), to_max = s.f(a[6]),
              steps = s.f(a[7]);
  float result = 0.0f;
  if (from_max != from_min) {
    float factor = value;
    switch (a[0]) {
      case kStepped:
        factor = (value - from_min) / (from_max - from_min);
        factor = steps > 0.0f ? std::floor(factor * (steps + 1.0f)) / steps : 0.0f;
        break;
      case kSmoothstep:
        factor = from_min > from_max ? 1.0f - smoothstepf(from_max, from_min, factor) : smoothstepf(from_min, from_max, factor);
        break;
      case kSmootherstep:
        factor = from_min > from_max ? 1.0f - smootherstep(from_max, from_min, factor) : smootherstep(from_min, from_max, factor);
        break;
      default:
        factor = (value - from_min) / (from_max - from_min);
    }
    result = to_min + factor * (to_max - to_min);
  }
  if (a[1] && (a[0] == kLinear || a[0] == kStepped)) result = clamp_range(result, to_min, to_max);
  s.set(a[8], result);
}

float stepped(float factor, float steps) { return steps > 0.0f ? std::floor(factor * (steps + 1.0f)) / steps : 0.0f; }

void op_map_range_vector(const int32_t* a, EvalState& s) {
  const Vec3 value = s.v(a[2]), from_min = s.v(a[3]), from_max = s.v(a[4]), to_min = s.v(a[5]), to_max = s.v(a[6]),
             steps = s.v(a[7]);
  Vec3 factor = safe_divide(value - from_min, from_max - from_min);
  switch (a[0]) {
    case kStepped:
      factor = {stepped(factor.x, steps.x), stepped(factor.y, steps.y), stepped(factor.z, steps.z)};
      break;
    case kSmoothstep:
      factor = min(max(factor, Vec3(0.0f)), Vec3(1.0f));
      factor = (Vec3(3.0f) - 2.0f * factor) * (factor * factor);
      break;
    case kSmootherstep:
      factor = min(max(factor, Vec3(0.0f)), Vec3(1.0f));
      factor = factor * factor * factor * (factor * (factor * 6.0f - Vec3(15.0f)) + Vec3(10.0f));
      break;
    default:
      break;
  }
  Vec3 result = to_min + factor * (to_max - to_min);
  if (a[1] && (a[0] == kLinear || a[0] == kStepped)) {
    for (int i = 0; i < 3; ++i) result[i] = clamp_range(result[i], to_min[i], to_max[i]);
  }
  s.set(a[8], result);
}

constexpr const char* kMappingTypes[] = {"POINT", "TEXTURE", "VECTOR", "NORMAL"};

// Cycles' euler_to_transform rows (XYZ Euler, as Blender's Mapping node rotates).
struct Rotation {
  Vec3 rows[3];
  explicit Rotation(Vec3 e) {
    const float cx = std::cos(e.x), cy = std::cos(e.y), cz = std::cos(e.z);
    const float sx = std::sin(e.x), sy = std::sin(e.y), sz = std::sin(e.z);
    rows[0] = Vec3(cy * cz, sy * sx * cz - cx * sz, sy * cx * cz + sx * sz);
    rows[1] = Vec3(cy * sz, sy * sx * sz + cx * cz, sy * cx * sz - sx * cz);
    rows[2] = Vec3(-sy, cy * sx, cy * cx);
  }
  Vec3 apply(Vec3 v) const { return {dot(rows[0], v), dot(rows[1], v), dot(rows[2], v)}; }
  Vec3 apply_transposed(Vec3 v) const { return rows[0] * v.x + rows[1] * v.y + rows[2] * v.z; }
};

// Cycles' svm_mapping: (type, vector, location, rotation, scale) -> vector.
void op_mapping(const int32_t* a, EvalState& s) {
  const Vec3 v = s.v(a[1]), location = s.v(a[2]), scale = s.v(a[4]);
  const Rotation r(s.v(a[3]));
  Vec3 out;
  switch (a[0]) {
    case 0: out = r.apply(v * scale) + location; break;
    case 1: out = safe_divide(r.apply_transposed(v - location), scale); break;
    case 2: out = r.apply(v * scale); break;
    case 3: out = safe_normalize(r.apply(safe_divide(v, scale))); break;
    default: break;
  }
  s.set(a[5], out);
}

// Implicit conversions between linked sockets of different types (Cycles' svm_node_convert).
void op_float_from_color(const int32_t* a, EvalState& s) { s.set(a[1], linear_rgb_to_gray(s.v(a[0]))); }
void op_float_from_vector(const int32_t* a, EvalState& s) { s.set(a[1], average(s.v(a[0]))); }
void op_vector_from_float(const int32_t* a, EvalState& s) { s.set(a[1], Vec3(s.f(a[0]))); }
// Copies a vector (a group output or a reroute whose value is used at another type).
void op_copy_vector(const int32_t* a, EvalState& s) { s.set(a[1], s.v(a[0])); }

constexpr OpDef kMath{"math", "ppfffF", op_math, false, kMathModes};
constexpr OpDef kVectorMath{"vector_math", "pvvvfFV", op_vector_math, false, kVectorMathModes};
constexpr OpDef kClamp{"clamp", "pfffF", op_clamp, false, kClampModes};
constexpr OpDef kMapRange{"map_range", "ppffffffF", op_map_range, false, kMapRangeModes};
constexpr OpDef kMapRangeVector{"map_range_vector", "ppvvvvvvV", op_map_range_vector, false, kMapRangeModes};
constexpr OpDef kMapping{"mapping", "pvvvvV", op_mapping, false, kMappingTypes};
constexpr OpDef kFloatFromColor{"float_from_color", "vF", op_float_from_color};
constexpr OpDef kFloatFromVector{"float_from_vector", "vF", op_float_from_vector};
constexpr OpDef kVectorFromFloat{"vector_from_float", "fV", op_vector_from_float};
constexpr OpDef kCopyVector{"copy_vector", "vV", op_copy_vector};
constexpr const OpDef* kOps[] = {&kMath, &kVectorMath, &kClamp, &kMapRange, &kMapRangeVector, &kMapping,
                                 &kFloatFromColor, &kFloatFromVector, &kVectorFromFloat, &kCopyVector};

}  // namespace

float shader_math(int mode, float a, float b, float c) {
  switch (MathMode(mode)) {
    case kAdd: return a + b;
    case kSubtract: return a - b;
    case kMultiply: return a * b;
    case kDivide: return safe_divide(a, b);
    case kMultiplyAdd: return a * b + c;
    case kPower: return safe_powf(a, b);
    case kLogarithm: return safe_logf(a, b);
    case kSqrt: return safe_sqrtf(a);
    case kInverseSqrt: return inverse_sqrtf(a);
    case kAbsolute: return std::fabs(a);
    case kExponent: return std::exp(a);
    case kMinimum: return std::fmin(a, b);
    case kMaximum: return std::fmax(a, b);
    case kLessThan: return a < b ? 1.0f : 0.0f;
    case kGreaterThan: return a > b ? 1.0f : 0.0f;
    case kSign: return compatible_signf(a);
    case kCompare: return (a == b || std::fabs(a - b) <= std::fmax(c, FLT_EPSILON)) ? 1.0f : 0.0f;
    case kSmoothMin: return smoothminf(a, b, c);
    case kSmoothMax: return -smoothminf(-a, -b, c);
    case kRound: return std::floor(a + 0.5f);
    case kFloor: return std::floor(a);
    case kCeil: return std::ceil(a);
    case kTrunc: return a >= 0.0f ? std::floor(a) : std::ceil(a);
    case kFract: return a - std::floor(a);
    case kModulo: return safe_modulo(a, b);
    case kWrap: return wrapf(a, b, c);
    case kSnap: return std::floor(safe_divide(a, b)) * b;
    case kPingpong: return pingpongf(a, b);
    case kSine: return std::sin(a);
    case kCosine: return std::cos(a);
    case kTangent: return std::tan(a);
    case kArcsine: return safe_asinf(a);
    case kArccosine: return safe_acosf(a);
    case kArctangent: return std::atan(a);
    case kArctan2: return std::atan2(a, b);
    case kSinh: return std::sinh(a);
    case kCosh: return std::cosh(a);
    case kTanh: return std::tanh(a);
    case kRadians: return a * (kPi / 180.0f);
    case kDegrees: return a * (180.0f / kPi);
  }
  return 0.0f;
}

Vec3 shader_vector_math(int mode, Vec3 a, Vec3 b, Vec3 c, float scale, float& value) {
  switch (VectorMode(mode)) {
    case vAdd: return a + b;
    case vSubtract: return a - b;
    case vMultiply: return a * b;
    case vDivide: return safe_divide(a, b);
    case vMultiplyAdd: return a * b + c;
    case vCross: return cross(a, b);
    case vProject: {
      const float len2 = dot(b, b);
      return len2 != 0.0f ? b * (dot(a, b) / len2) : Vec3();
    }
    case vReflect: {
      const Vec3 n = b / length(b);
      return a - n * (2.0f * dot(a, n));
    }
    case vRefract: {
      const Vec3 n = b / length(b);
      const float k = 1.0f - scale * scale * (1.0f - dot(n, a) * dot(n, a));
      return k < 0.0f ? Vec3() : a * scale - n * (scale * dot(n, a) + std::sqrt(k));
    }
    case vFaceforward: return dot(c, b) < 0.0f ? a : -a;
    case vDot: value = dot(a, b); return Vec3();
    case vDistance: value = length(a - b); return Vec3();
    case vLength: value = length(a); return Vec3();
    case vScale: return a * scale;
    case vNormalize: return safe_normalize(a);
    case vAbsolute: return fabs(a);
    case vMinimum: return min(a, b);
    case vMaximum: return max(a, b);
    case vFloor: return floor(a);
    case vCeil: return {std::ceil(a.x), std::ceil(a.y), std::ceil(a.z)};
    case vFraction: return a - floor(a);
    case vModulo: return {safe_modulo(a.x, b.x), safe_modulo(a.y, b.y), safe_modulo(a.z, b.z)};
    case vWrap: return {wrapf(a.x, b.x, c.x), wrapf(a.y, b.y, c.y), wrapf(a.z, b.z, c.z)};
    case vSnap: return floor(safe_divide(a, b)) * b;
    case vSine: return map3(a, [](float x) { return std::sin(x); });
    case vCosine: return map3(a, [](float x) { return std::cos(x); });
    case vTangent: return map3(a, [](float x) { return std::tan(x); });
  }
  return Vec3();
}

std::span<const OpDef* const> math_ops() { return kOps; }

}  // namespace morpho
