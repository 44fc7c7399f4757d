// The conversion at a spectral element (Dong et al. 2006, Sec. 3): the RGB part it gathers
// becomes the spectrum spectral mode gives an RGB light of that colour (Jakob–Hanika
// illuminant), reproduces its RGB, stays non-negative, and falls back to the linear primaries
// for negative components and for Sun's method.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "color/colorimetry.h"
#include "optics/thin_film_presets.h"
#include "render/spectral_sample.h"
#include "render/spectral_scene.h"

namespace morpho {
namespace {

// A scene whose only spectral content is a film (so the render has a basis) and whose world
// has the colour under test: SpectralScene::world() is then spectral mode's upsampling of it.
struct ConversionScene {
  float vertices[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  uint32_t triangles[6] = {0, 1, 2, 0, 2, 3};
  Scene scene;
  RenderSettings settings;
  ConversionScene(Rgb world, SpectralRepresentation representation, UpsamplingMethod upsampling = UpsamplingMethod::JakobHanika) {
    Material shell;
    shell.elements.push_back(FilmElement{.film = scene.add_film(thin_film_preset("soap_film_400nm")), .alpha = 0.0f});
    MeshArrays quad;
    quad.vertices = vertices;
    quad.num_vertices = 4;
    quad.triangles = triangles;
    quad.num_triangles = 2;
    scene.add_instance({scene.add_mesh("film", quad), Transform{}, {int32_t(scene.add_material(shell))}, 1});
    scene.set_world({world, 1.0f});
    CameraDesc camera;
    camera.world_from_camera.m[2][3] = 4.0f;
    camera.resolution_x = camera.resolution_y = 4;
    scene.set_camera(camera);
    scene.prepare();
    settings.spectral.representation = representation;
    settings.spectral.samples = representation == SpectralRepresentation::Hero ? 4 : 16;
    settings.upsampling = upsampling;
    scene.prepare_shading(settings);
  }
};

Rgb rgb_of(const SpectralSample& sample, const SampledSpectrum& s) { return sample.rgb_from_spectral(s); }

TEST(SpectralSample, RgbPartBecomesTheSpectrumSpectralModeGivesThatColour) {
  for (const Rgb colour : {Rgb(0.2f, 0.5f, 0.1f), Rgb(0.9f, 0.8f, 0.7f), Rgb(0.0f, 0.0f, 1.0f), Rgb(10.0f, 0.3f, 0.0f)}) {
    ConversionScene c(colour, SpectralRepresentation::Sampled);
    SpectralScene spectral_scene(c.scene, c.settings);
    SpectralSample sample(&spectral_scene);
    ASSERT_TRUE(spectral_scene.converts_rgb_by_sigmoid());
    const SampledSpectrum converted = sample.spectral_from_rgb(colour);
    const SampledSpectrum& world = sample.world();  // build-time upsampling of the same RGB
    ASSERT_EQ(converted.size(), world.size());
    const float peak = colour.max_component();
    float world_peak = 0.0f;
    for (int i = 0; i < world.size(); ++i) world_peak = std::max(world_peak, world[i]);
    for (int i = 0; i < converted.size(); ++i) {
      EXPECT_GE(converted[i], 0.0f);
      // Table coefficients and a bin-centre sigmoid against refined coefficients averaged over
      // the bin: equal to a few per cent of the spectrum's peak.
      EXPECT_NEAR(converted[i], world[i], 0.03f * world_peak) << "bin " << i;
    }
    const Rgb back = rgb_of(sample, converted), reference = rgb_of(sample, world);
    // 16 bins reproduce a saturated colour to a few per cent, both ways alike.
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(back[ch], reference[ch], 0.02f * peak) << "channel " << ch;
      EXPECT_NEAR(back[ch], colour[ch], 0.03f * peak) << "channel " << ch;
    }
  }
}

TEST(SpectralSample, RgbPartConversionIsHomogeneousAndNonNegativeForEveryRepresentation) {
  for (const auto representation : {SpectralRepresentation::Sampled, SpectralRepresentation::Hero,
                                    SpectralRepresentation::Composite}) {
    ConversionScene c(Rgb(0.3f, 0.6f, 0.2f), representation);
    SpectralScene spectral_scene(c.scene, c.settings);
    SpectralSample sample(&spectral_scene);
    sample.begin(0.37f);
    const SampledSpectrum once = sample.spectral_from_rgb(Rgb(0.3f, 0.6f, 0.2f));
    const SampledSpectrum thrice = sample.spectral_from_rgb(Rgb(0.9f, 1.8f, 0.6f));
    for (int i = 0; i < once.size(); ++i) EXPECT_NEAR(thrice[i], 3.0f * once[i], 1e-5f + 1e-5f * std::fabs(once[i]));
    if (representation != SpectralRepresentation::Composite) {  // composite coefficients may be negative
      for (int i = 0; i < once.size(); ++i) EXPECT_GE(once[i], 0.0f);
    }
    EXPECT_EQ(sample.spectral_from_rgb(Rgb(0.0f)).size(), once.size());
  }
}

TEST(SpectralSample, NegativeComponentsAndSunsMethodUseTheLinearPrimaries) {
  ConversionScene c(Rgb(0.5f), SpectralRepresentation::Sampled, UpsamplingMethod::Sun);
  SpectralScene sun_scene(c.scene, c.settings);
  EXPECT_FALSE(sun_scene.converts_rgb_by_sigmoid());
  ConversionScene jh(Rgb(0.5f), SpectralRepresentation::Sampled);
  SpectralScene jh_scene(jh.scene, jh.settings);
  SpectralSample sample(&jh_scene);
  // A negative component (a colour outside the gamut): exactly r Br + g Bg + b Bb.
  const Rgb negative(0.4f, -0.05f, 0.2f);
  SampledSpectrum expected(jh_scene.basis().size(), 0.0f);
  for (int ch = 0; ch < 3; ++ch) expected.add_scaled(jh_scene.primary(ch), negative[ch]);
  const SampledSpectrum converted = sample.spectral_from_rgb(negative);
  for (int i = 0; i < converted.size(); ++i) EXPECT_FLOAT_EQ(converted[i], expected[i]);
}

}  // namespace
}  // namespace morpho
