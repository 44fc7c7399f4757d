// The conversion at a spectral element (Dong et al. 2006, Sec. 3): the RGB part it gathers
// becomes the spectrum spectral mode gives an RGB light of that colour (Jakob–Hanika
// illuminant), reproduces its RGB, stays non-negative, and falls back to the linear primaries
// for negative components and for Sun's method.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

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
  ConversionScene(Rgb world, SpectralRepresentation representation, UpsamplingMethod upsampling = UpsamplingMethod::JakobHanika,
                  const char* film = "soap_film_400nm") {
    Material shell;
    shell.elements.push_back(FilmElement{.film = scene.add_film(thin_film_preset(film)), .alpha = 0.0f});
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

namespace morpho {
namespace {

// Every film evaluation at deterministic wavelengths (the path's, next-event estimation's, the
// colour passes') reads the film's cosine table: within 3e-5 (1.5 x the table's 2e-5 build
// tolerance, optics/thin_film_cosine_table.h) of the exact kernel at every cosine (every 1e-4,
// both ends) and every evaluation wavelength, for the gold bug's film and a soap film, in the
// sampled and composite bases. A Thickness Scale other than 1 and Hero wavelengths keep the
// exact kernel, bit for bit.
TEST(SpectralSample, FilmValuesFollowTheKernelWithinTheCosineTableBound) {
  for (const char* preset : {"gold_500nm_on_copper", "soap_film_400nm"}) {
    for (const auto representation : {SpectralRepresentation::Sampled, SpectralRepresentation::Composite}) {
      ConversionScene c(Rgb(0.5f), representation, UpsamplingMethod::JakobHanika, preset);
      SpectralScene spectral_scene(c.scene, c.settings);
      SpectralSample sample(&spectral_scene);
      sample.begin(0.37f);
      ASSERT_NE(spectral_scene.film_cosine_table(0), nullptr) << preset;
      const PreparedThinFilm& kernel = spectral_scene.film_at_evaluation(0);
      const size_t n = kernel.value_count();
      ASSERT_EQ(n, sample.evaluation_wavelengths().size());
      std::vector<float> got(n), exact(n);
      float worst = 0.0f;
      for (int i = 0; i <= 10000; ++i) {
        const float cos_theta = float(i) * 1e-4f;
        sample.film_values(0, cos_theta, got.data());
        kernel.reflectance(cos_theta, exact);
        for (size_t k = 0; k < n; ++k) worst = std::max(worst, std::abs(got[k] - exact[k]));
      }
      EXPECT_LE(worst, 3e-5f) << preset;
      EXPECT_GT(worst, 0.0f) << preset << ": the table is read, not the kernel";
      for (const float cos_theta : {0.05f, 0.5f, 0.93f}) {
        sample.film_values(0, cos_theta, got.data(), 0.8f);
        kernel.reflectance(cos_theta, exact, 0.8f);
        for (size_t k = 0; k < n; ++k) EXPECT_EQ(got[k], exact[k]) << preset << " scaled, cos " << cos_theta;
      }
    }
  }
  ConversionScene hero(Rgb(0.5f), SpectralRepresentation::Hero, UpsamplingMethod::JakobHanika, "gold_500nm_on_copper");
  SpectralScene spectral_scene(hero.scene, hero.settings);
  SpectralSample sample(&spectral_scene);
  sample.begin(0.37f);
  const std::span<const float> lambda = sample.evaluation_wavelengths();
  std::vector<float> got(lambda.size()), exact(lambda.size());
  for (const float cos_theta : {0.05f, 0.5f, 0.93f}) {
    sample.film_values(0, cos_theta, got.data());
    spectral_scene.film_dense(0).reflectance(lambda, cos_theta, exact, 1.0f);
    for (size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k], exact[k]) << "Hero, cos " << cos_theta;
  }
}

}  // namespace
}  // namespace morpho
