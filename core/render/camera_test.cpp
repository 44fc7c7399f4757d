#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "base/limits.h"
#include "geometry/motion.h"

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

// Motion keys are placements of the camera too: each one meets the matrix's checks.
TEST(Camera, RejectsMotionKeysThatGiveInvalidRays) {
  CameraDesc d = perspective(8, 8);
  d.motion = {Transform{}, Transform{}};
  EXPECT_NO_THROW(Camera{d});
  d.motion[1].m[2][3] = 1e30f;  // beyond Embree's range
  EXPECT_THROW(Camera{d}, InputError);
  d.motion[1] = Transform{};
  for (auto& row : d.motion[1].m) row[0] = row[1] = row[2] = 0.0f;  // scale 0 mid-shutter
  try {
    Camera{d};
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'motion' key 1"), std::string::npos) << e.what();
  }
  d.motion.assign(limits::kMaxMotionKeys + 1, Transform{});
  EXPECT_THROW(Camera{d}, InputError);
}

// ---- Depth of field -------------------------------------------------------------------------

// Where a ray meets the plane at depth z along the view axis (camera at the identity: -Z).
Vec3 at_depth(const Ray& r, float z) { return r.origin + r.direction * ((z - -r.origin.z) / -r.direction.z); }

// The film x (pixels) whose ray from aperture sample `lens` passes through the axis point at
// depth d: the ray's x at depth d is affine in the film x, so two rays find it.
float film_x_seeing_axis_point(const Camera& cam, float d, Vec2 lens, float y) {
  Ray a, b;
  EXPECT_TRUE(cam.generate_ray(10.0f, y, lens, 0.5f, a));
  EXPECT_TRUE(cam.generate_ray(90.0f, y, lens, 0.5f, b));
  const float xa = at_depth(a, d).x, xb = at_depth(b, d).x;
  return 10.0f + (0.0f - xa) * (80.0f / (xb - xa));
}

TEST(CameraDof, CircleOfConfusionMatchesTheThinLens) {
  // f = 50 mm at f/2 focused at 3 m: a point on the axis at distance d is spread over a disk of
  // diameter c = f^2 / N |1/s - 1/d| on the sensor (thin lens with s, d >> f, Cycles' model).
  CameraDesc desc = perspective(100, 100);
  desc.sensor_fit = SensorFit::Horizontal;
  desc.dof.enabled = true;
  desc.dof.fstop = 2.0f;
  desc.dof.focus_distance = 3.0f;
  const Camera cam(desc);
  EXPECT_NEAR(cam.aperture_radius(), 0.050f / (2.0f * 2.0f), 1e-7f);  // Cycles: lens in metres / 2N
  const float pixels_per_mm = 100.0f / 36.0f;
  for (float d : {1.0f, 2.0f, 3.0f, 5.0f, 20.0f}) {
    // The horizontal diameter of the disk: the aperture's left and right rim (concentric map).
    const float left = film_x_seeing_axis_point(cam, d, {0.0f, 0.5f}, 50.0f);
    const float right = film_x_seeing_axis_point(cam, d, {1.0f, 0.5f}, 50.0f);
    const float expected_mm = 50.0f * 50.0f / 2.0f * std::abs(1.0f / 3000.0f - 1.0f / (d * 1000.0f));
    EXPECT_NEAR(std::abs(right - left), expected_mm * pixels_per_mm, 1e-3f + 1e-4f * expected_mm * pixels_per_mm)
        << "d = " << d;
  }
  // Every lens ray of a pixel meets its pinhole ray on the plane of focus.
  const Ray pinhole = cam.generate_ray(70.0f, 20.0f);
  for (Vec2 lens : {Vec2{0.1f, 0.2f}, Vec2{0.9f, 0.6f}, Vec2{0.5f, 0.0f}}) {
    Ray r;
    ASSERT_TRUE(cam.generate_ray(70.0f, 20.0f, lens, 0.5f, r));
    EXPECT_GT(length(r.origin - pinhole.origin), 1e-3f);
    const Vec3 a = at_depth(r, 3.0f), b = at_depth(pinhole, 3.0f);
    EXPECT_NEAR(length(a - b), 0.0f, 1e-5f);
  }
}

TEST(CameraDof, ClippingPlanesStayPerpendicularToTheViewAxis) {
  CameraDesc desc = perspective(100, 100);
  desc.dof.enabled = true;
  desc.dof.fstop = 0.5f;
  desc.clip_start = 1.0f;
  Camera cam(desc);
  Ray r;
  ASSERT_TRUE(cam.generate_ray(0.0f, 0.0f, {0.9f, 0.1f}, 0.5f, r));
  const Ray pinhole = cam.generate_ray(0.0f, 0.0f);
  // Cycles scales the near distance by the pinhole ray's 1 / cos, also for lens rays.
  EXPECT_NEAR(r.t_min, pinhole.t_min, 1e-6f);
}

TEST(CameraDof, OrthographicLensRaysConvergeBeyondTheNearPlane) {
  CameraDesc desc = perspective(100, 100);
  desc.projection = Projection::Orthographic;
  desc.ortho_scale = 4.0f;
  desc.clip_start = 0.5f;
  desc.dof.enabled = true;
  desc.dof.fstop = 1.0f;  // radius 1 / (2 N) = 0.5 scene units: no focal length for ortho
  desc.dof.focus_distance = 2.0f;
  const Camera cam(desc);
  EXPECT_NEAR(cam.aperture_radius(), 0.5f, 1e-7f);
  const Ray pinhole = cam.generate_ray(30.0f, 60.0f);
  for (Vec2 lens : {Vec2{0.1f, 0.2f}, Vec2{0.9f, 0.6f}}) {
    Ray r;
    ASSERT_TRUE(cam.generate_ray(30.0f, 60.0f, lens, 0.5f, r));
    EXPECT_NEAR(r.origin.z, -0.5f, 1e-6f);  // starts on the near plane
    // Cycles' convention: focus_distance counted from the near plane's rays.
    EXPECT_NEAR(length(at_depth(r, 2.5f) - at_depth(pinhole, 2.5f)), 0.0f, 1e-5f);
  }
}

TEST(CameraDof, DiskApertureIsUniform) {
  CameraDesc desc = perspective(10, 10);
  desc.dof.enabled = true;
  const Camera cam(desc);
  const int n = 256;
  double inside_half = 0.0, r2 = 0.0, mx = 0.0, my = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 p = cam.aperture_point({(i + 0.5f) / n, (j + 0.5f) / n});
      const float rr = p.x * p.x + p.y * p.y;
      ASSERT_LE(rr, 1.0f + 1e-6f);
      inside_half += rr < 0.25f;
      r2 += rr;
      mx += p.x;
      my += p.y;
    }
  const double count = double(n) * n;
  EXPECT_NEAR(inside_half / count, 0.25, 0.005);  // area fraction of the half-radius disk
  EXPECT_NEAR(r2 / count, 0.5, 0.003);            // E[r^2] of the uniform unit disk
  EXPECT_NEAR(mx / count, 0.0, 1e-3);
  EXPECT_NEAR(my / count, 0.0, 1e-3);
}

TEST(CameraDof, BladesMakeARotatedRegularPolygonFilledUniformly) {
  CameraDesc desc = perspective(10, 10);
  desc.dof.enabled = true;
  desc.dof.blades = 5;
  desc.dof.rotation = 0.3f;
  const Camera cam(desc);
  const int n = 256;
  const float apothem = std::cos(kPi / 5.0f);
  double in_circle = 0.0;
  float far_r = 0.0f, far_angle = 0.0f;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 p = cam.aperture_point({(i + 0.5f) / n, (j + 0.5f) / n});
      // Inside all five edges: the edge midpoints (apothem) are at rotation + k 2 pi / 5.
      for (int k = 0; k < 5; ++k) {
        const float a = 0.3f + k * kTwoPi / 5.0f;
        ASSERT_LE(p.x * std::cos(a) + p.y * std::sin(a), apothem + 1e-5f);
      }
      const float r = std::sqrt(p.x * p.x + p.y * p.y);
      in_circle += r < apothem;
      if (r > far_r) {
        far_r = r;
        far_angle = std::atan2(p.y, p.x);
      }
    }
  // Uniform: the inscribed circle holds pi a^2 / (5/2 sin 72 deg) of the samples.
  const double expected = kPi * apothem * apothem / (2.5 * std::sin(kTwoPi / 5.0));
  EXPECT_NEAR(in_circle / (double(n) * n), expected, 0.005);
  EXPECT_GT(far_r, 0.98f);  // vertices at circumradius 1, between the edge midpoints
  const float offset = std::remainder(far_angle - 0.3f - kPi / 5.0f, kTwoPi / 5.0f);
  EXPECT_NEAR(offset, 0.0f, 0.05f);
}

TEST(CameraDof, AnamorphicRatioSqueezesTheBokehHorizontally) {
  CameraDesc desc = perspective(10, 10);
  desc.dof.enabled = true;
  desc.dof.ratio = 2.0f;
  const Camera cam(desc);
  const Vec2 right = cam.aperture_point({1.0f, 0.5f}), top = cam.aperture_point({0.5f, 1.0f});
  EXPECT_NEAR(right.x, 0.5f, 1e-6f);
  EXPECT_NEAR(top.y, 1.0f, 1e-6f);
}

TEST(CameraDof, RejectsApertureValuesThatMakeNoLens) {
  CameraDesc desc = perspective(10, 10);
  desc.dof.enabled = true;
  desc.dof.fstop = 0.0f;
  EXPECT_THROW(Camera{desc}, InputError);
  desc.dof.fstop = 2.8f;
  desc.dof.focus_distance = 0.0f;
  EXPECT_THROW(Camera{desc}, InputError);
  desc.dof.focus_distance = 1.0f;
  desc.dof.ratio = -1.0f;
  EXPECT_THROW(Camera{desc}, InputError);
}

// ---- Panoramic cameras -----------------------------------------------------------------------

CameraDesc panoramic(PanoramaType type, int w, int h) {
  CameraDesc d = perspective(w, h);
  d.projection = Projection::Panoramic;
  d.panorama.type = type;
  return d;
}

TEST(CameraPanorama, ImageCentreLooksAlongTheViewAxisForEveryType) {
  for (PanoramaType type : {PanoramaType::Equirectangular, PanoramaType::FisheyeEquidistant,
                            PanoramaType::FisheyeEquisolid, PanoramaType::FisheyeLensPolynomial,
                            PanoramaType::MirrorBall, PanoramaType::EquiangularCubemapFace}) {
    const Camera cam(panoramic(type, 64, 64));
    const Ray centre = cam.generate_ray(32.0f, 32.0f);
    EXPECT_NEAR(centre.direction.z, -1.0f, 1e-5f) << int(type);
    // Up on the film is up (+Y), right is right (+X).
    EXPECT_GT(cam.generate_ray(32.0f, 28.0f).direction.y, 0.0f) << int(type);
    EXPECT_GT(cam.generate_ray(36.0f, 32.0f).direction.x, 0.0f) << int(type);
  }
}

TEST(CameraPanorama, EquirectangularCameraRendersAnEnvironmentMapAsItIs) {
  // A camera turned to look along world +X with +Z up (how Cycles' documentation points an
  // environment camera) sees the world's Environment Texture texel (u, v) at film (u, v):
  // u = (atan2(y, x) - pi) / (-2 pi), v = 1 - acos(z) / pi (shared/TOOLCHAIN.md).
  CameraDesc desc = panoramic(PanoramaType::Equirectangular, 200, 100);
  Transform& m = desc.world_from_camera;  // columns: right = -Y, up = +Z, back = -X
  m.m[0][0] = 0; m.m[1][0] = -1; m.m[2][0] = 0;
  m.m[0][1] = 0; m.m[1][1] = 0; m.m[2][1] = 1;
  m.m[0][2] = -1; m.m[1][2] = 0; m.m[2][2] = 0;
  const Camera cam(desc);
  for (float x : {5.5f, 50.0f, 100.0f, 171.0f})
    for (float y : {10.0f, 50.0f, 80.0f}) {
      const Vec3 d = cam.generate_ray(x, y).direction;
      const float u = (std::atan2(d.y, d.x) - kPi) / (-2.0f * kPi), v = 1.0f - std::acos(d.z) / kPi;
      EXPECT_NEAR(u, x / 200.0f, 1e-5f);
      EXPECT_NEAR(v, 1.0f - y / 100.0f, 1e-5f);
    }
}

TEST(CameraPanorama, PixelsRoundTripThroughWorldDirections) {
  for (PanoramaType type : {PanoramaType::Equirectangular, PanoramaType::FisheyeEquidistant,
                            PanoramaType::FisheyeEquisolid, PanoramaType::FisheyeLensPolynomial,
                            PanoramaType::MirrorBall, PanoramaType::EquiangularCubemapFace}) {
    CameraDesc desc = panoramic(type, 96, 64);
    desc.shift_x = 0.05f;
    desc.world_from_camera.m[0][0] = std::cos(0.4f);  // turned about Y, moved
    desc.world_from_camera.m[0][2] = std::sin(0.4f);
    desc.world_from_camera.m[2][0] = -std::sin(0.4f);
    desc.world_from_camera.m[2][2] = std::cos(0.4f);
    desc.world_from_camera.m[1][3] = 2.0f;
    const Camera cam(desc);
    const Transform& w = desc.world_from_camera;
    int checked = 0;
    for (float x = 3.5f; x < 96.0f; x += 9.0f)
      for (float y = 2.5f; y < 64.0f; y += 7.0f) {
        Ray r;
        if (!cam.generate_ray(x, y, {0.5f, 0.5f}, 0.5f, r)) continue;
        // World -> Blender camera space (x right, y up, z back) -> Cycles' panorama space.
        const Vec3 d = r.direction;
        const Vec3 c(dot(d, w.column(0)), dot(d, w.column(1)), dot(d, w.column(2)));
        const Vec3 p = type == PanoramaType::MirrorBall ? Vec3(c.x, c.z, c.y) : Vec3(-c.z, -c.x, c.y);
        Vec2 uv;
        ASSERT_TRUE(cam.panorama()->uv_from_direction(p, uv));
        float u = uv.x;
        if (type == PanoramaType::Equirectangular) u += std::round(x / 96.0f + 0.05f - u);  // longitude wraps
        EXPECT_NEAR((u - 0.05f) * 96.0f, x, 0.02f) << int(type);
        EXPECT_NEAR((1.0f - uv.y) * 64.0f, y, 0.02f) << int(type);
        ++checked;
      }
    EXPECT_GT(checked, 30) << int(type);
  }
}

TEST(CameraPanorama, OutsideTheFisheyeCircleThereIsNoRay) {
  const Camera cam(panoramic(PanoramaType::FisheyeEquidistant, 64, 64));
  Ray r;
  EXPECT_FALSE(cam.generate_ray(1.0f, 1.0f, {0.5f, 0.5f}, 0.5f, r));
  EXPECT_TRUE(cam.generate_ray(32.0f, 1.0f, {0.5f, 0.5f}, 0.5f, r));
  EXPECT_NEAR(r.t_min, 0.1f, 1e-6f);  // clipping along the ray
}

TEST(CameraPanorama, LensRaysMeetOnTheSphereOfFocus) {
  CameraDesc desc = panoramic(PanoramaType::Equirectangular, 64, 32);
  desc.dof.enabled = true;
  desc.dof.fstop = 1.0f;
  desc.dof.focus_distance = 4.0f;
  const Camera cam(desc);
  const Ray pinhole = cam.generate_ray(20.0f, 10.0f);
  for (Vec2 lens : {Vec2{0.2f, 0.3f}, Vec2{0.8f, 0.9f}}) {
    Ray r;
    ASSERT_TRUE(cam.generate_ray(20.0f, 10.0f, lens, 0.5f, r));
    const Vec3 focus = pinhole.origin + pinhole.direction * 4.0f;
    const Vec3 to = focus - r.origin;
    EXPECT_NEAR(length(cross(to, r.direction)), 0.0f, 1e-5f);  // the lens ray passes through it
    EXPECT_NEAR(dot(r.origin - pinhole.origin, pinhole.direction), 0.0f, 1e-6f);  // lens disk is perpendicular
  }
}

// ---- Camera motion and the shutter -----------------------------------------------------------

Transform yaw(float angle, float x = 0.0f) {
  Transform t;
  t.m[0][0] = std::cos(angle);
  t.m[0][2] = std::sin(angle);
  t.m[2][0] = -std::sin(angle);
  t.m[2][2] = std::cos(angle);
  t.m[0][3] = x;
  return t;
}

TEST(CameraMotion, RaysFollowTheInterpolatedCameraTransform) {
  CameraDesc desc = perspective(64, 64);
  desc.motion = {yaw(0.0f), yaw(0.2f, 1.0f), yaw(0.3f, 1.5f)};
  Camera cam(desc);
  cam.set_time_sampled(true);
  for (float u : {0.0f, 0.3f, 0.5f, 0.9f}) {
    Ray r;
    ASSERT_TRUE(cam.generate_ray(32.0f, 32.0f, {0.5f, 0.5f}, u, r));
    const MotionTransform motion(desc.motion, "camera");
    const Transform at = motion.at(r.time);
    EXPECT_NEAR(r.time, Shutter().time(u), 1e-6f);
    EXPECT_NEAR(length(r.origin - at.translation()), 0.0f, 1e-6f);
    EXPECT_NEAR(dot(r.direction, -at.column(2)), 1.0f, 1e-6f);
  }
  // Without motion in the scene, rays stay in the middle of the shutter.
  cam.set_time_sampled(false);
  Ray r;
  ASSERT_TRUE(cam.generate_ray(32.0f, 32.0f, {0.5f, 0.5f}, 0.9f, r));
  EXPECT_EQ(r.time, 0.5f);
  EXPECT_NEAR(length(r.origin - Vec3(1.0f, 0.0f, 0.0f)), 0.0f, 1e-6f);
}

// The viewport's coarse pictures (camera_at_resolution_divider) see what the full camera sees at
// the same film position: the view plane, the lens (aperture radius and focus) and a panorama's
// projection (whose fisheye sensor follows the image's aspect) are kept, whatever the rounding.
void expect_same_rays(const CameraDesc& desc, int divider) {
  const Camera full(desc);
  const Camera coarse(camera_at_resolution_divider(desc, divider));
  ASSERT_EQ(coarse.width(), (full.width() + divider - 1) / divider);
  EXPECT_NEAR(coarse.aperture_radius(), full.aperture_radius(), 1e-7f);
  EXPECT_NEAR(coarse.focus_distance(), full.focus_distance(), 1e-6f);
  for (float fx : {0.1f, 0.5f, 0.83f}) {
    for (float fy : {0.2f, 0.5f, 0.9f}) {
      for (Vec2 lens : {Vec2{0.5f, 0.5f}, Vec2{0.9f, 0.3f}}) {
        Ray a, b;
        const bool sees_a = full.generate_ray(fx * float(full.width()), fy * float(full.height()), lens, 0.5f, a);
        const bool sees_b = coarse.generate_ray(fx * float(coarse.width()), fy * float(coarse.height()), lens, 0.5f, b);
        ASSERT_EQ(sees_a, sees_b) << fx << " " << fy;
        if (!sees_a) continue;
        EXPECT_NEAR(dot(a.direction, b.direction), 1.0f, 1e-6f) << fx << " " << fy;
        EXPECT_NEAR(length(a.origin - b.origin), 0.0f, 1e-5f) << fx << " " << fy;
      }
    }
  }
}

TEST(CameraDivider, CoarseCameraKeepsTheViewTheLensAndThePanorama) {
  CameraDesc dof = perspective(1000, 700);
  dof.sensor_fit = SensorFit::Vertical;  // the coarse camera fits horizontally: another lens
  dof.shift_x = 0.1f;
  dof.dof.enabled = true;
  dof.dof.fstop = 2.0f;
  dof.dof.focus_distance = 3.0f;
  dof.dof.blades = 5;
  expect_same_rays(dof, 16);
  for (PanoramaType type : {PanoramaType::FisheyeEquisolid, PanoramaType::FisheyeEquidistant, PanoramaType::Equirectangular}) {
    CameraDesc pano = panoramic(type, 1000, 700);
    pano.panorama.fisheye_fov = 3.0f;
    pano.dof = dof.dof;
    expect_same_rays(pano, 16);
    expect_same_rays(pano, 3);
  }
}

}  // namespace
}  // namespace morpho
