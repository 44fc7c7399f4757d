#include "geometry/motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"

namespace morpho {
namespace {

Transform rotation_z(float angle, Vec3 translation = {}, Vec3 scale = Vec3(1.0f)) {
  Transform t;
  const float c = std::cos(angle), s = std::sin(angle);
  t.m[0][0] = c * scale.x;
  t.m[0][1] = -s * scale.y;
  t.m[1][0] = s * scale.x;
  t.m[1][1] = c * scale.y;
  t.m[2][2] = scale.z;
  t.m[0][3] = translation.x;
  t.m[1][3] = translation.y;
  t.m[2][3] = translation.z;
  return t;
}

void expect_near(const Transform& a, const Transform& b, float tolerance) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a.m[r][c], b.m[r][c], tolerance) << "row " << r << " col " << c;
}

TEST(Motion, DecomposeComposeRoundTripsAffineMatrices) {
  Transform m;  // rotation, non-uniform scale, shear and translation
  const float values[3][4] = {{0.8f, -1.1f, 0.3f, 2.0f}, {0.5f, 0.9f, -0.7f, -1.0f}, {-0.2f, 0.4f, 1.6f, 0.5f}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = values[r][c];
  DecomposedTransform d;
  ASSERT_TRUE(decompose(m, d));
  expect_near(compose(d), m, 1e-5f);
  // A mirror keeps a proper rotation and moves the sign into the scale.
  Transform mirrored = m;
  for (int r = 0; r < 3; ++r) mirrored.m[r][2] = -m.m[r][2];
  ASSERT_TRUE(decompose(mirrored, d));
  EXPECT_LT(d.szz, 0.0f);
  expect_near(compose(d), mirrored, 1e-5f);
}

TEST(Motion, SingularKeysAreRejected) {
  Transform flat;
  flat.m[2][2] = 0.0f;
  DecomposedTransform d;
  EXPECT_FALSE(decompose(flat, d));
  EXPECT_THROW(MotionTransform({Transform{}, flat}, "object 'Flat'"), InputError);
  EXPECT_THROW(MotionTransform({Transform{}}, "object 'One'"), InputError);
}

TEST(Motion, RotationInterpolatesAtConstantAngularSpeed) {
  // A quarter turn about Z with a translation: the middle key is the eighth turn (slerp), not the
  // shrunken average of the two matrices (which linear interpolation of matrices would give).
  const MotionTransform motion({rotation_z(0.0f, {0, 0, 0}), rotation_z(kPi / 2, {2, 0, 0})}, "test");
  for (float t : {0.0f, 0.25f, 0.5f, 0.8f, 1.0f}) {
    expect_near(motion.at(t), rotation_z(t * kPi / 2, {2 * t, 0, 0}), 2e-6f);
  }
}

TEST(Motion, ThreeKeysInterpolatePiecewiseAndScaleStaysRigid) {
  const Vec3 scale(2.0f, 0.5f, 1.5f);
  const MotionTransform motion(
      {rotation_z(0.0f, {}, scale), rotation_z(0.6f, {0, 1, 0}, scale), rotation_z(0.7f, {0, 1, 3}, scale)}, "test");
  expect_near(motion.at(0.25f), rotation_z(0.3f, {0, 0.5f, 0}, scale), 1e-5f);  // first half: keys 0-1
  expect_near(motion.at(0.5f), rotation_z(0.6f, {0, 1, 0}, scale), 1e-5f);
  expect_near(motion.at(0.75f), rotation_z(0.65f, {0, 1, 1.5f}, scale), 1e-5f);
  expect_near(motion.at(1.0f), rotation_z(0.7f, {0, 1, 3}, scale), 1e-5f);
  expect_near(motion.at(7.0f), motion.at(1.0f), 0.0f);  // times clamp to the shutter
}

TEST(Motion, KeysAreMatchedToOneHemisphereSoSlerpTakesTheShortWay) {
  // 170 degrees then 190 degrees: the quaternions of the two keys have opposite signs unless
  // matched, and the unmatched slerp would swing back through 0 degrees.
  const MotionTransform motion({rotation_z(kPi * 170 / 180), rotation_z(kPi * 190 / 180)}, "test");
  expect_near(motion.at(0.5f), rotation_z(kPi), 2e-6f);
}

TEST(Motion, SegmentsFollowEmbreeTimeSteps) {
  uint32_t step;
  float t;
  motion_segment(0.0f, 3, step, t);
  EXPECT_EQ(step, 0u);
  EXPECT_FLOAT_EQ(t, 0.0f);
  motion_segment(0.5f, 3, step, t);
  EXPECT_EQ(step, 1u);
  EXPECT_FLOAT_EQ(t, 0.0f);
  motion_segment(1.0f, 3, step, t);
  EXPECT_EQ(step, 1u);
  EXPECT_FLOAT_EQ(t, 1.0f);
  motion_segment(0.6f, 5, step, t);
  EXPECT_EQ(step, 2u);
  EXPECT_NEAR(t, 0.4f, 1e-6f);
}

}  // namespace
}  // namespace morpho
