// The per-sample path allocates nothing (path and Whitted integrators): count heap allocations
// while shading camera samples of a hybrid scene (a diffuse ground textured by a shader program,
// a spectral film, a D65 sun, a world whose program varies per direction) in every representation.
#include <gtest/gtest.h>

#include "color/illuminant.h"
#include "optics/thin_film_presets.h"
#include "render/integrator_test_util.h"
#include "shading/material_inputs.h"
#include "shading/program_builder_test_util.h"

// The test binary counts every heap allocation (core/color/spectrum_sampled_test.cpp).
long morpho_test_heap_allocations();

namespace morpho {
namespace {

struct Geometry {
  std::vector<float> ground{-5, -5, 0, 5, -5, 0, 5, 5, 0, -5, 5, 0};
  std::vector<uint32_t> quad{0, 1, 2, 0, 2, 3};
  std::vector<float> film{-1, -1, 0.5f, 1, -1, 0.5f, 1, 1, 0.5f, -1, 1, 0.5f};
  MeshArrays arrays(const std::vector<float>& v) const {
    MeshArrays a;
    a.vertices = v.data();
    a.num_vertices = 4;
    a.triangles = quad.data();
    a.num_triangles = 2;
    return a;
  }
};

long allocations_while_shading(SpectralRepresentation representation, IntegratorKind kind) {
  Geometry g;
  Scene scene;
  Material ground;
  ground.elements.push_back(DiffuseElement{Tint{Rgb(0.5f)}});
  // Its colour: Noise of the position (a per-hit program).
  TestProgram texture;
  const int32_t position = texture.slot(3), w = texture.constant({0.0f}), scale = texture.constant({3.0f});
  const int32_t detail = texture.constant({2.0f}), roughness = texture.constant({0.5f}), color = texture.slot(3);
  texture.emit("geometry", {0, position});
  texture.emit("noise_texture", {3, position, w, scale, detail, roughness, w, -1, color});
  MaterialProgram inputs;
  inputs.program = std::make_shared<ShaderProgram>(texture.build());
  inputs.bindings = {{0, BoundField::Color, color}};
  attach_material_program(ground, inputs);
  Material shell;
  shell.elements.push_back(FilmElement{.film = scene.add_film(thin_film_preset("soap_film_400nm")), .alpha = 0.2f});
  shell.elements.push_back(MirrorElement{Tint{Rgb(0.3f)}});
  scene.add_instance({scene.add_mesh("ground", g.arrays(g.ground)), Transform{}, {int32_t(scene.add_material(ground))}, 1});
  scene.add_instance({scene.add_mesh("film", g.arrays(g.film)), Transform{}, {int32_t(scene.add_material(shell))}, 2});
  LightDesc sun;
  sun.type = LightType::Sun;
  sun.energy = 3.0f;
  sun.spectrum = illuminant_spectrum("D65");
  scene.add_light(sun);
  TestProgram sky;
  const int32_t direction = sky.slot(3), fac = sky.slot(1), radiance = sky.slot(3);
  sky.emit("geometry", {0, direction});
  sky.emit("gradient_texture", {0, direction, fac, radiance});
  WorldDesc world{Rgb(0.2f), 1.0f};
  world.program = std::make_shared<ShaderProgram>(sky.build());
  world.radiance_slot = radiance;
  scene.set_world(world);
  scene.set_camera(test::camera_on_z_axis(4.0f, 16));

  RenderSettings settings;
  settings.integrator = kind;
  settings.spectral.representation = representation;
  settings.spectral.samples = representation == SpectralRepresentation::Hero ? 4 : 16;
  scene.prepare();
  scene.prepare_shading(settings);
  test::ShadingHarness shading(scene, settings);
  auto& [spectral_scene, integrator, spectral, counters] = shading;

  auto shade_all = [&] {
    for (int y = 0; y < 16; ++y) {
      SampleStream streams[8];
      PrimaryPacket packet;
      for (int x0 = 0; x0 < 16; x0 += 8) {
        for (int k = 0; k < 8; ++k) streams[k].set_pixel(uint64_t(y * 16 + x0 + k), 1);
        packet.generate(scene.camera(), x0, x0 + 8, y, streams);
        scene.embree().intersect8(packet.rays, packet.active, packet.hits);
        for (int k = 0; k < 8; ++k) {
          spectral.begin(streams[k].get_1d(kWavelengthDimension));
          float coverage;
          (void)integrator.shade_primary(packet.ray(k), packet.hits[k], streams[k], spectral, counters, coverage);
        }
      }
    }
  };
  shade_all();  // warm-up: lazily built tables (CMFs, per-thread scratch)
  const long before = morpho_test_heap_allocations();
  shade_all();
  const long allocations = morpho_test_heap_allocations() - before;
  EXPECT_GT(counters.spectral_shading, 0u);
  return allocations;
}

TEST(Integrator, ShadingSamplesAllocatesNothing) {
  for (IntegratorKind integrator : {IntegratorKind::Path, IntegratorKind::Whitted}) {
    EXPECT_EQ(allocations_while_shading(SpectralRepresentation::Sampled, integrator), 0);
    EXPECT_EQ(allocations_while_shading(SpectralRepresentation::Hero, integrator), 0);
    EXPECT_EQ(allocations_while_shading(SpectralRepresentation::Composite, integrator), 0);
  }
}

}  // namespace
}  // namespace morpho
