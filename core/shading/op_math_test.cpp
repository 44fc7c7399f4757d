// Math, Vector Math, Map Range and Mapping against their closed forms (Blender's manual and
// Cycles' definitions, including the "safe" cases: division by zero, logarithms of negatives).
#include <gtest/gtest.h>

#include <cmath>

#include "shading/op_math.h"
#include "shading/program_builder_test_util.h"

namespace morpho {
namespace {

int mode(const char* op, const std::string& name) {
  const OpDef* def = find_shader_op(op);
  for (size_t i = 0; i < def->modes.size(); ++i) {
    if (name == def->modes[i]) return int(i);
  }
  ADD_FAILURE() << op << " has no mode " << name;
  return 0;
}

float math(const std::string& name, float a, float b = 0.0f, float c = 0.0f) { return shader_math(mode("math", name), a, b, c); }

TEST(ShaderMath, ClosedFormsOfEveryOperation) {
  EXPECT_FLOAT_EQ(math("ADD", 2, 3), 5);
  EXPECT_FLOAT_EQ(math("SUBTRACT", 2, 3), -1);
  EXPECT_FLOAT_EQ(math("MULTIPLY", 2, 3), 6);
  EXPECT_FLOAT_EQ(math("DIVIDE", 3, 2), 1.5f);
  EXPECT_FLOAT_EQ(math("DIVIDE", 3, 0), 0);  // safe division
  EXPECT_FLOAT_EQ(math("MULTIPLY_ADD", 2, 3, 4), 10);
  EXPECT_FLOAT_EQ(math("POWER", 2, 10), 1024);
  EXPECT_FLOAT_EQ(math("POWER", -2, 3), -8);    // integer exponent of a negative base
  EXPECT_FLOAT_EQ(math("POWER", -2, 0.5f), 0);  // non-integer: 0
  EXPECT_FLOAT_EQ(math("LOGARITHM", 8, 2), 3);
  EXPECT_FLOAT_EQ(math("LOGARITHM", -8, 2), 0);
  EXPECT_FLOAT_EQ(math("SQRT", 16), 4);
  EXPECT_FLOAT_EQ(math("SQRT", -16), 0);
  EXPECT_FLOAT_EQ(math("INVERSE_SQRT", 4), 0.5f);
  EXPECT_FLOAT_EQ(math("INVERSE_SQRT", 0), 0);
  EXPECT_FLOAT_EQ(math("ABSOLUTE", -3), 3);
  EXPECT_FLOAT_EQ(math("EXPONENT", 1), std::exp(1.0f));
  EXPECT_FLOAT_EQ(math("MINIMUM", 2, -1), -1);
  EXPECT_FLOAT_EQ(math("MAXIMUM", 2, -1), 2);
  EXPECT_FLOAT_EQ(math("LESS_THAN", 1, 2), 1);
  EXPECT_FLOAT_EQ(math("GREATER_THAN", 1, 2), 0);
  EXPECT_FLOAT_EQ(math("SIGN", -0.3f), -1);
  EXPECT_FLOAT_EQ(math("SIGN", 0), 0);
  EXPECT_FLOAT_EQ(math("COMPARE", 1.0f, 1.05f, 0.1f), 1);
  EXPECT_FLOAT_EQ(math("COMPARE", 1.0f, 1.2f, 0.1f), 0);
  // Smooth minimum: min(a, b) - h^3 k / 6 with h = max(k - |a - b|, 0) / k.
  EXPECT_FLOAT_EQ(math("SMOOTH_MIN", 1.0f, 1.2f, 0.5f), 1.0f - std::pow(0.6f, 3.0f) * 0.5f / 6.0f);
  EXPECT_FLOAT_EQ(math("SMOOTH_MAX", 1.0f, 1.2f, 0.5f), 1.2f + std::pow(0.6f, 3.0f) * 0.5f / 6.0f);
  EXPECT_FLOAT_EQ(math("ROUND", 2.5f), 3);
  EXPECT_FLOAT_EQ(math("ROUND", -2.5f), -2);  // floor(a + 0.5)
  EXPECT_FLOAT_EQ(math("FLOOR", -1.5f), -2);
  EXPECT_FLOAT_EQ(math("CEIL", -1.5f), -1);
  EXPECT_FLOAT_EQ(math("TRUNC", -1.7f), -1);
  EXPECT_FLOAT_EQ(math("FRACT", -1.25f), 0.75f);
  EXPECT_FLOAT_EQ(math("MODULO", -5, 3), -2);  // fmod keeps the dividend's sign
  EXPECT_FLOAT_EQ(math("MODULO", 5, 0), 0);
  EXPECT_FLOAT_EQ(math("WRAP", 7, 5, 2), 4);   // wraps into [min, max) = [2, 5)
  EXPECT_FLOAT_EQ(math("SNAP", 7.3f, 2), 6);
  EXPECT_FLOAT_EQ(math("PINGPONG", 3.5f, 2), 0.5f);
  EXPECT_FLOAT_EQ(math("SINE", kPi / 2), 1);
  EXPECT_FLOAT_EQ(math("COSINE", 0), 1);
  EXPECT_FLOAT_EQ(math("TANGENT", kPi / 4), std::tan(kPi / 4));
  EXPECT_FLOAT_EQ(math("ARCSINE", 2), kPi / 2);  // clamped argument
  EXPECT_FLOAT_EQ(math("ARCCOSINE", -2), kPi);
  EXPECT_FLOAT_EQ(math("ARCTANGENT", 1), kPi / 4);
  EXPECT_FLOAT_EQ(math("ARCTAN2", 1, -1), 3 * kPi / 4);
  EXPECT_FLOAT_EQ(math("SINH", 1), std::sinh(1.0f));
  EXPECT_FLOAT_EQ(math("COSH", 1), std::cosh(1.0f));
  EXPECT_FLOAT_EQ(math("TANH", 1), std::tanh(1.0f));
  EXPECT_FLOAT_EQ(math("RADIANS", 180), kPi);
  EXPECT_FLOAT_EQ(math("DEGREES", kPi), 180);
}

Vec3 vmath(const std::string& name, Vec3 a, Vec3 b = {}, Vec3 c = {}, float scale = 1.0f) {
  float value = 0.0f;
  const Vec3 v = shader_vector_math(mode("vector_math", name), a, b, c, scale, value);
  return name == "DOT_PRODUCT" || name == "DISTANCE" || name == "LENGTH" ? Vec3(value) : v;
}

void expect_vec(Vec3 a, Vec3 b) {
  EXPECT_NEAR(a.x, b.x, 1e-6f);
  EXPECT_NEAR(a.y, b.y, 1e-6f);
  EXPECT_NEAR(a.z, b.z, 1e-6f);
}

TEST(ShaderVectorMath, ClosedForms) {
  const Vec3 a(1, 2, 3), b(-2, 0.5f, 4);
  expect_vec(vmath("CROSS_PRODUCT", a, b), cross(a, b));
  expect_vec(vmath("PROJECT", a, b), b * (dot(a, b) / dot(b, b)));
  expect_vec(vmath("REFLECT", Vec3(1, -1, 0), Vec3(0, 2, 0)), Vec3(1, 1, 0));
  expect_vec(vmath("REFRACT", Vec3(0, 0, -1), Vec3(0, 0, 1), {}, 1.0f / 1.5f), Vec3(0, 0, -1));
  expect_vec(vmath("REFRACT", normalize(Vec3(1, 0, -0.1f)), Vec3(0, 0, 1), {}, 1.5f), Vec3());  // total internal reflection
  expect_vec(vmath("FACEFORWARD", a, Vec3(0, 0, 1), Vec3(0, 0, 1)), -a);
  expect_vec(vmath("DOT_PRODUCT", a, b), Vec3(dot(a, b)));
  expect_vec(vmath("DISTANCE", a, b), Vec3(length(a - b)));
  expect_vec(vmath("NORMALIZE", Vec3()), Vec3());  // safe
  expect_vec(vmath("DIVIDE", a, Vec3(2, 0, 4)), Vec3(0.5f, 0, 0.75f));
  expect_vec(vmath("WRAP", Vec3(7, 7, 7), Vec3(5, 5, 5), Vec3(2, 2, 2)), Vec3(4, 4, 4));
  expect_vec(vmath("SNAP", Vec3(7.3f, -1.2f, 0.4f), Vec3(2, 1, 0)), Vec3(6, -2, 0));
  expect_vec(vmath("SCALE", a, {}, {}, -2.0f), a * -2.0f);
}

TEST(ShaderMapRange, InterpolationModesAndClamp) {
  auto map = [](const char* kind, float value, bool clamp_result, float steps = 4.0f) {
    TestProgram p;
    const int32_t v = p.constant({value}), fmin = p.constant({0.2f}), fmax = p.constant({0.6f});
    const int32_t tmin = p.constant({1.0f}), tmax = p.constant({3.0f}), s = p.constant({steps}), out = p.slot(1);
    p.emit("map_range", {mode("map_range", kind), clamp_result ? 1 : 0, v, fmin, fmax, tmin, tmax, s, out});
    return p.build().initial_value(out);
  };
  EXPECT_FLOAT_EQ(map("LINEAR", 0.4f, false), 2.0f);
  EXPECT_FLOAT_EQ(map("LINEAR", 1.0f, false), 5.0f);
  EXPECT_FLOAT_EQ(map("LINEAR", 1.0f, true), 3.0f);
  EXPECT_FLOAT_EQ(map("STEPPED", 0.45f, false), 1.0f + 2.0f * std::floor(0.625f * 5.0f) / 4.0f);
  const float t = 0.25f;  // (0.3 - 0.2) / 0.4
  EXPECT_NEAR(map("SMOOTHSTEP", 0.3f, false), 1.0f + 2.0f * t * t * (3 - 2 * t), 1e-6f);
  EXPECT_NEAR(map("SMOOTHERSTEP", 0.3f, false), 1.0f + 2.0f * t * t * t * (t * (6 * t - 15) + 10), 1e-6f);
  EXPECT_FLOAT_EQ(map("SMOOTHSTEP", 2.0f, false), 3.0f);  // saturates by itself
}

TEST(ShaderMapping, PointAndTextureAreInverses) {
  TestProgram p;
  const int32_t v = p.constant({0.3f, -1.2f, 0.7f}), loc = p.constant({1, 2, 3}), rot = p.constant({0.4f, -0.2f, 1.1f});
  const int32_t scale = p.constant({2.0f, 0.5f, 1.5f}), point = p.slot(3), back = p.slot(3);
  p.emit("mapping", {mode("mapping", "POINT"), v, loc, rot, scale, point});
  p.emit("mapping", {mode("mapping", "TEXTURE"), point, loc, rot, scale, back});
  const ShaderProgram program = p.build();
  expect_vec(program.initial_vector(back), Vec3(0.3f, -1.2f, 0.7f));
}

}  // namespace
}  // namespace morpho
