#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "base/limits.h"

namespace morpho {
namespace {

CameraDesc perspective(int w, int h) {
  CameraDesc d;
  d.lens_mm = 50.0f;
  d.sensor_width_mm = 36.0f;
  d.sensor_height_mm = 24.0f;
  d.resolution_x = w;
  d.resolution_y = h;
  return d;
}

// Direction scaled so its view-axis component is 1 (camera at the identity: forward is -Z).
Vec3 on_unit_plane(const Ray& r) { return r.direction / -r.direction.z; }

TEST(Camera, HorizontalFitMatchesLensAndSensor) {
  CameraDesc d = perspective(200, 100);
  d.sensor_fit = SensorFit::Horizontal;
  Camera cam(d);
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(0.0f, 50.0f)).x, -18.0f / 50.0f, 1e-6f);  // left edge
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(200.0f, 50.0f)).x, 18.0f / 50.0f, 1e-6f);
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(100.0f, 0.0f)).y, 0.18f, 1e-6f);  // top edge: half the width
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(100.0f, 100.0f)).y, -0.18f, 1e-6f);
}

TEST(Camera, VerticalFitUsesSensorHeight) {
  CameraDesc d = perspective(200, 100);
  d.sensor_fit = SensorFit::Vertical;
  Camera cam(d);
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(100.0f, 0.0f)).y, 12.0f / 50.0f, 1e-6f);
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(0.0f, 50.0f)).x, -0.48f, 1e-6f);
}

TEST(Camera, AutoFitOnPortraitUsesSensorWidthVertically) {
  CameraDesc d = perspective(100, 200);
  d.sensor_fit = SensorFit::Auto;  // the larger image side takes the sensor width (36 mm)
  Camera cam(d);
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(50.0f, 0.0f)).y, 0.36f, 1e-6f);
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(0.0f, 100.0f)).x, -0.18f, 1e-6f);
}

TEST(Camera, ShiftMovesTheFrameByFractionsOfTheFittedSide) {
  CameraDesc d = perspective(200, 100);
  d.shift_x = 0.1f;
  d.shift_y = -0.05f;
  Camera cam(d);
  const Vec3 c = on_unit_plane(cam.generate_ray(100.0f, 50.0f));
  EXPECT_NEAR(c.x, 0.1f * 0.72f, 1e-6f);
  EXPECT_NEAR(c.y, -0.05f * 0.72f, 1e-6f);  // shift is relative to the larger (fitted) side
}

TEST(Camera, PixelAspectSqueezesTheOtherAxis) {
  CameraDesc d = perspective(200, 100);
  d.pixel_aspect_x = 2.0f;
  Camera cam(d);
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(0.0f, 50.0f)).x, -0.36f, 1e-6f);
  EXPECT_NEAR(on_unit_plane(cam.generate_ray(100.0f, 0.0f)).y, 0.09f, 1e-6f);
}

TEST(Camera, ResolutionPercentageAndClipping) {
  CameraDesc d = perspective(333, 201);
  d.resolution_percentage = 50;
  d.clip_start = 0.5f;
  d.clip_end = 20.0f;
  Camera cam(d);
  EXPECT_EQ(cam.width(), 166);  // integer division, as Blender
  EXPECT_EQ(cam.height(), 100);
  const Ray corner = cam.generate_ray(0.0f, 0.0f);
  const float cos_axis = -corner.direction.z;  // clipping planes are perpendicular to the axis
  EXPECT_NEAR(corner.t_min * cos_axis, 0.5f, 1e-5f);
  EXPECT_NEAR(corner.t_max * cos_axis, 20.0f, 1e-4f);
}

TEST(Camera, OrthographicRaysAreParallelAndSpanTheScale) {
  CameraDesc d = perspective(200, 100);
  d.projection = Projection::Orthographic;
  d.ortho_scale = 4.0f;
  d.world_from_camera.m[0][3] = 1.0f;  // camera at (1, 0, 5)
  d.world_from_camera.m[2][3] = 5.0f;
  Camera cam(d);
  const Ray left = cam.generate_ray(0.0f, 50.0f), top = cam.generate_ray(100.0f, 0.0f);
  EXPECT_NEAR(left.origin.x, 1.0f - 2.0f, 1e-6f);
  EXPECT_NEAR(top.origin.y, 1.0f, 1e-6f);
  EXPECT_NEAR(left.direction.z, -1.0f, 1e-6f);
  EXPECT_NEAR(top.origin.z, 5.0f, 1e-6f);
}

TEST(Camera, RotatedCameraLooksAlongItsMinusZ) {
  CameraDesc d = perspective(64, 64);
  // Rotate 90 degrees about X: camera -Z becomes world +Y... columns are the camera axes.
  d.world_from_camera.m[1][1] = 0.0f;
  d.world_from_camera.m[1][2] = -1.0f;
  d.world_from_camera.m[2][1] = 1.0f;
  d.world_from_camera.m[2][2] = 0.0f;
  Camera cam(d);
  const Ray r = cam.generate_ray(32.0f, 32.0f);
  EXPECT_NEAR(r.direction.y, 1.0f, 1e-6f);
}

TEST(Camera, RejectsZeroResolutionAndBadClipping) {
  CameraDesc d = perspective(0, 100);
  EXPECT_THROW(Camera{d}, InputError);
  d = perspective(10, 10);
  d.clip_end = d.clip_start;
  EXPECT_THROW(Camera{d}, InputError);
}

// Issue 13: a matrix or a lens/sensor pair that makes rays Embree rejects aborted inside it.
TEST(Camera, RejectsMatricesAndViewPlanesThatGiveInvalidRays) {
  CameraDesc d = perspective(8, 8);
  d.world_from_camera.m[0][3] = std::nanf("");
  EXPECT_THROW(Camera{d}, InputError);
  d = perspective(8, 8);
  d.world_from_camera.m[0][3] = 1e30f;  // a ray origin beyond Embree's range
  EXPECT_THROW(Camera{d}, InputError);
  d = perspective(8, 8);
  for (auto& row : d.world_from_camera.m) row[0] = row[1] = row[2] = 0.0f;  // scale 0: no view direction
  EXPECT_THROW(Camera{d}, InputError);
  d = perspective(8, 8);
  d.sensor_width_mm = 0.0f;
  EXPECT_THROW(Camera{d}, InputError);
  d = perspective(8, 8);
  d.lens_mm = 1e-30f;
  d.sensor_width_mm = 1e30f;  // the view plane overflows
  EXPECT_THROW(Camera{d}, InputError);
}

TEST(Camera, RejectsFramesBeyondThePixelLimit) {
  CameraDesc d = perspective(limits::kMaxResolution, limits::kMaxResolution / 2);  // 2^31 pixels
  try {
    Camera{d};
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lower the resolution"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Camera{perspective(16384, 16384)});  // 2^28: the largest frame
}

}  // namespace
}  // namespace morpho
