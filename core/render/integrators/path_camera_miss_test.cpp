// The tile loop's sky shortcut (renderer.cpp trace_tile): where PathIntegrator::
// constant_camera_miss() is set, a camera sample that escapes takes that radiance without a call
// per sample, and with light passes on its Environment pass takes the same radiance wherever
// camera_miss_files_environment() says the path would file it there. Both must be what the full
// path loop (shade_primary with the light passes asked for) gives, bit for bit: Combined, the
// Environment pass, and no other light pass written.
#include <gtest/gtest.h>

#include <cstring>

#include "color/illuminant.h"
#include "render/integrator_test_util.h"
#include "render/pass_contributions.h"
#include "render/scene_test_util.h"

namespace morpho {
namespace {

bool same_bits(const Radiance& a, const Radiance& b) {
  if (std::memcmp(&a.rgb, &b.rgb, sizeof(Rgb)) != 0 || a.spectral.size() != b.spectral.size()) return false;
  return a.spectral.size() == 0 || std::memcmp(a.spectral.data(), b.spectral.data(), sizeof(float) * size_t(a.spectral.size())) == 0;
}

struct MissCase {
  RenderMode mode;
  SpectralRepresentation representation;
  bool spd_world;
  bool transparent;
};

void expect_sky_shortcut_is_the_path_loop(const MissCase& c) {
  const test::Quad quad(1.0f);
  Scene scene;
  InstanceDesc inst;
  inst.mesh = scene.add_mesh("ground", quad.arrays());
  inst.materials = {int32_t(scene.add_material(test::lambert(0.5f)))};
  scene.add_instance(inst);
  WorldDesc world;
  world.color = Rgb(0.3f, 0.5f, 0.9f);
  world.strength = 1.5f;
  if (c.spd_world) world.spectrum = illuminant_spectrum("D65");
  scene.set_world(world);
  scene.set_camera(test::camera_on_z_axis(4.0f, 8));

  RenderSettings settings;
  settings.mode = c.mode;
  settings.transparent = c.transparent;
  settings.spectral.representation = c.representation;
  settings.spectral.samples = 16;
  scene.prepare();
  scene.prepare_shading(settings);
  test::ShadingHarness shading(scene, settings);
  auto& [spectral_scene, integrator, spectral, counters] = shading;
  const Radiance* sky = integrator.constant_camera_miss();
  ASSERT_NE(sky, nullptr);
  EXPECT_EQ(integrator.camera_miss_files_environment(), !c.transparent);

  const uint32_t asked = light_pass_bit(PassKind::Environment) | light_pass_bit(PassKind::Emission) |
                         light_pass_bit(PassKind::DiffuseDirect) | light_pass_bit(PassKind::DiffuseIndirect) |
                         light_pass_bit(PassKind::DiffuseColor) | light_pass_bit(PassKind::AmbientOcclusion);
  PassContributions passes(asked);
  int misses = 0;
  for (const Vec3 direction : {Vec3{0.3f, 0.2f, 1.0f}, Vec3{-2.0f, 1.0f, 0.5f}, Vec3{0.0f, 0.0f, 1.0f}}) {
    const Ray ray{{0.0f, 0.0f, 4.0f}, direction, 0.0f, 1e30f, 0.5f};
    Hit hit;
    ASSERT_FALSE(scene.embree().intersect(ray, hit));
    SampleStream stream;
    stream.set_pixel(7, 1);
    passes.clear();
    float coverage = 1.0f;
    const Radiance loop = integrator.shade_primary(ray, hit, stream, spectral, counters, coverage, &passes);
    EXPECT_EQ(coverage, 0.0f);
    EXPECT_TRUE(same_bits(loop, *sky));
    if (c.transparent) {
      EXPECT_EQ(passes.written(), 0u);
    } else {
      EXPECT_EQ(passes.written(), light_pass_bit(PassKind::Environment));
      EXPECT_TRUE(same_bits(passes.value(PassKind::Environment), *sky));
    }
    ++misses;
  }
  EXPECT_EQ(misses, 3);
}

TEST(PathCameraMiss, TheSkyShortcutGivesWhatThePathLoopGivesCombinedAndEnvironmentBitForBit) {
  for (const bool transparent : {false, true}) {
    for (const bool spd_world : {false, true}) {
      for (const RenderMode mode : {RenderMode::Hybrid, RenderMode::Spectral, RenderMode::Rgb}) {
        for (const SpectralRepresentation r : {SpectralRepresentation::Sampled, SpectralRepresentation::Composite}) {
          SCOPED_TRACE(std::string(render_mode_name(mode)) + (spd_world ? " SPD world" : " RGB world") +
                       (transparent ? " transparent" : "") + (r == SpectralRepresentation::Composite ? " composite" : " sampled"));
          expect_sky_shortcut_is_the_path_loop({mode, r, spd_world, transparent});
        }
      }
    }
  }
}

}  // namespace
}  // namespace morpho
