#include "render/camera.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "render/integrators/integrator_types.h"
#include "render/scene_test_util.h"

namespace morpho {
namespace {

// Every field of the ray, bit for bit (a signed zero or a last-ulp change fails).
void expect_same_ray(const Ray& a, const Ray& b, const char* what) {
  const float fa[9] = {a.origin.x, a.origin.y, a.origin.z, a.direction.x, a.direction.y, a.direction.z, a.t_min, a.t_max, a.time};
  const float fb[9] = {b.origin.x, b.origin.y, b.origin.z, b.direction.x, b.direction.y, b.direction.z, b.t_min, b.t_max, b.time};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(std::bit_cast<uint32_t>(fa[i]), std::bit_cast<uint32_t>(fb[i])) << what << ": field " << i << " " << fa[i] << " vs " << fb[i];
}

CameraDesc camera(int w, int h, float lens_mm) {
  CameraDesc d;
  d.lens_mm = lens_mm;
  d.resolution_x = w;
  d.resolution_y = h;
  return d;
}

// The packet's rays are generate_ray's bit for bit, for every count 1..8, film positions inside,
// on the edges of and beyond the frame, shifted and clipped frames, a turned and moved camera (a
// zero translation component and exact zeros in the matrix keep the signed-zero cases in)
// and a sampled shutter time.
TEST(CameraPacket, PinholeRaysAreGenerateRaysBitForBit) {
  std::vector<CameraDesc> descs;
  descs.push_back(camera(160, 160, 35.0f));
  CameraDesc wide = camera(333, 77, 18.0f);
  wide.shift_x = 0.13f;
  wide.shift_y = -0.07f;
  wide.clip_start = 0.013f;
  wide.clip_end = 731.0f;
  // The benchmark rooms' camera: a quarter turn about X (-Z looks along +Y), at (0, -3.4, 1).
  wide.world_from_camera.m[1][1] = 0.0f;
  wide.world_from_camera.m[1][2] = -1.0f;
  wide.world_from_camera.m[2][1] = 1.0f;
  wide.world_from_camera.m[2][2] = 0.0f;
  wide.world_from_camera.m[1][3] = -3.4f;
  wide.world_from_camera.m[2][3] = 1.0f;
  descs.push_back(wide);
  CameraDesc tall = camera(64, 257, 85.0f);
  tall.sensor_fit = SensorFit::Vertical;
  tall.pixel_aspect_x = 1.3f;
  tall.world_from_camera = test::turn_z(-0.3f, {-2.5f, 0.0f, -0.0f});
  descs.push_back(tall);
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int compared = 0;
  for (const CameraDesc& desc : descs) {
    for (bool time_sampled : {false, true}) {
      Camera cam(desc);
      cam.set_time_sampled(time_sampled);
      ASSERT_TRUE(cam.plain_pinhole());
      for (int trial = 0; trial < 200; ++trial) {
        const int count = 1 + trial % 8;
        float x[8] = {}, y[8] = {}, t[8] = {};
        for (int k = 0; k < count; ++k) {
          // Mostly inside the frame, some on its edges and centre lines, some beyond it.
          const int kind = (trial + k) % 5;
          x[k] = kind == 0 ? 0.0f : kind == 1 ? float(cam.width()) * 0.5f : (unit(rng) * 1.2f - 0.1f) * float(cam.width());
          y[k] = kind == 0 ? float(cam.height()) : kind == 1 ? float(cam.height()) * 0.5f : (unit(rng) * 1.2f - 0.1f) * float(cam.height());
          t[k] = unit(rng);
        }
        // The rows start filled with a marker: the lanes past count rounded up to 4 keep it.
        RayPacket8 packet;
        for (float* row : {packet.org_x, packet.org_y, packet.org_z, packet.dir_x, packet.dir_y, packet.dir_z, packet.t_min,
                           packet.t_max, packet.time})
          for (int k = 0; k < 8; ++k) row[k] = -7.0f;
        cam.generate_pinhole_rays(x, y, t, count, packet);
        Ray scalar[8];
        for (int k = 0; k < count; ++k) {
          ASSERT_TRUE(cam.generate_ray(x[k], y[k], Vec2{unit(rng), unit(rng)}, t[k], scalar[k]));
          expect_same_ray(packet.ray(k), scalar[k], "pinhole packet");
          ++compared;
        }
        for (int k = (count + 3) / 4 * 4; k < 8; ++k) EXPECT_EQ(packet.dir_x[k], -7.0f) << "lane " << k << " written";
      }
    }
  }
  EXPECT_EQ(compared, 3 * 2 * 25 * 36);
}

// The renderer's packet for a plain pinhole (PrimaryPacket::generate_pinhole: the film position
// and time read once per lane, the jitter, then generate_pinhole_rays) is what every other camera
// gets from the general loop, draw_camera_sample + generate_ray per lane, bit for bit: every
// count 1..8, pixel seeds and sample indices of a render, filter widths, a sampled shutter, and
// the streamless centre packet (PrimaryPacket with null streams).
TEST(CameraPacket, APinholePacketIsDrawCameraSampleAndGenerateRayBitForBit) {
  CameraDesc desc = camera(97, 41, 28.0f);
  desc.shift_x = -0.21f;
  desc.world_from_camera = test::turn_z(0.7f, {1.5f, -2.0f, 0.25f});
  int compared = 0;
  for (bool time_sampled : {false, true}) {
    Camera cam(desc);
    cam.set_time_sampled(time_sampled);
    ASSERT_TRUE(cam.plain_pinhole());
    SampleStream streams[8];
    for (int trial = 0; trial < 60; ++trial) {
      const int x0 = (trial * 13) % 90, y = (trial * 7) % 41, x1 = x0 + 1 + trial % 8;
      const uint32_t count = trial % 3 == 0 ? 12u : 16u;
      const float filter_width = trial % 4 == 0 ? 1.0f : 1.5f + 0.25f * float(trial % 3);
      for (int k = 0; k < 8; ++k) streams[k].set_pixel(pixel_seed(5u, 0, uint64_t(y) * 97u + uint64_t(x0 + k)), count);
      for (uint32_t s : {0u, 3u, count - 1}) {
        for (SampleStream& stream : streams) stream.sample_index = s;
        for (const SampleStream* lanes : {static_cast<const SampleStream*>(streams), static_cast<const SampleStream*>(nullptr)}) {
          PrimaryPacket packet;
          packet.generate(cam, x0, x1, y, lanes, filter_width);
          for (int k = 0; k < 8; ++k) {
            ASSERT_EQ(packet.active[k], x0 + k < x1) << "lane " << k;
            if (!packet.active[k]) continue;
            const CameraSample cs = lanes ? draw_camera_sample(lanes[k], cam) : CameraSample{};
            const Vec2 jitter = kPixelCentre + Vec2{(cs.film.x - 0.5f) * filter_width, (cs.film.y - 0.5f) * filter_width};
            Ray expected;
            ASSERT_TRUE(cam.generate_ray(float(x0 + k) + jitter.x, float(y) + jitter.y, cs.lens, cs.time, expected));
            expect_same_ray(packet.ray(k), expected, "pinhole primary packet");
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 1000);
}

// Only the cameras whose rays generate_pinhole_rays makes take the packet path.
TEST(CameraPacket, OnlyAStillPinholePerspectiveCameraIsPlain) {
  EXPECT_TRUE(Camera(camera(64, 64, 50.0f)).plain_pinhole());
  CameraDesc lens = camera(64, 64, 50.0f);
  lens.dof.enabled = true;
  lens.dof.fstop = 2.0f;
  EXPECT_FALSE(Camera(lens).plain_pinhole());
  CameraDesc ortho = camera(64, 64, 50.0f);
  ortho.projection = Projection::Orthographic;
  EXPECT_FALSE(Camera(ortho).plain_pinhole());
  CameraDesc panorama = camera(64, 64, 50.0f);
  panorama.projection = Projection::Panoramic;
  EXPECT_FALSE(Camera(panorama).plain_pinhole());
  CameraDesc moving = camera(64, 64, 50.0f);
  moving.motion = {test::turn_z(0.0f, {0.0f, 0.0f, 0.0f}), test::turn_z(0.2f, {0.0f, 1.0f, 0.0f})};
  EXPECT_FALSE(Camera(moving).plain_pinhole());
}

}  // namespace
}  // namespace morpho
