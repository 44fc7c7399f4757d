// Every lobe against its own density and against physics (pbrt-v4 bsdfs_test.cpp): a chi-square
// test of its sampling against pdf(), energy conservation in a white furnace (the mean weight
// f cos / pdf is at most 1, exactly 1 for a lossless mirror and glass), reciprocity of the
// reflection lobes, and sample() agreeing with eval() and pdf().
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "optics/fresnel.h"
#include "optics/thin_film_presets.h"
#include "render/bsdf/bsdf.h"
#include "render/bsdf/chi2_test_util.h"
#include "render/bsdf/lobe_test_util.h"
#include "render/bsdf/microfacet.h"
#include "render/render_settings.h"
#include "render/scene.h"
#include "render/spectral_scene.h"

namespace morpho {
namespace {

using namespace test;  // lobe_test_util.h

// A scene with one film, for the film lobes' spectral values (hybrid mode, 16 bins).
struct FilmFixture {
  Scene scene;
  RenderSettings settings;
  std::unique_ptr<SpectralScene> spectral_scene;
  std::unique_ptr<SpectralSample> sample;
  std::unique_ptr<ShadingContext> ctx;
  int film = 0;
  explicit FilmFixture(const char* preset = "gold_500nm_on_copper") {
    film = scene.add_film(thin_film_preset(preset));
    Material m;
    m.elements.push_back(FilmElement{.film = film, .alpha = 0.3f, .tint = Tint{}, .reduction = SpectralReduction::None});
    scene.add_material(m);
    CameraDesc camera;
    camera.resolution_x = camera.resolution_y = 4;
    scene.set_camera(camera);
    scene.prepare();
    scene.prepare_shading(settings);
    spectral_scene = std::make_unique<SpectralScene>(scene, settings);
    sample = std::make_unique<SpectralSample>(spectral_scene.get());
    sample->begin(0.5f);
    ctx = std::make_unique<ShadingContext>(*sample, spectral_scene.get());
  }
};

struct Inactive {
  SpectralSample sample{nullptr};
  ShadingContext ctx{sample, nullptr};
};

TEST(Lobes, SamplingMatchesThePdf) {
  Inactive none;
  FilmFixture films;
  for (float theta : {0.3f, 1.25f}) {
    const Vec3 wo = direction(theta);
    const std::string at = " at theta " + std::to_string(theta);
    expect_sampling_matches_pdf(LambertLobe{grey(0.8f)}, wo, none.ctx, "lambert" + at);
    for (float alpha : {0.15f, 0.5f}) {
      const std::string a = " alpha " + std::to_string(alpha) + at;
      expect_sampling_matches_pdf(GlossyLobe{FresnelTint{grey(1.0f), FresnelModel::Dielectric, 1.5f}, alpha}, wo, none.ctx, "ggx" + a);
      expect_sampling_matches_pdf(DielectricLobe{grey(1.0f), 1.5f, alpha}, wo, none.ctx, "rough glass entering" + a);
      expect_sampling_matches_pdf(DielectricLobe{grey(1.0f), 1.0f / 1.5f, alpha}, wo, none.ctx, "rough glass leaving" + a);
    }
    expect_sampling_matches_pdf(ThinFilmLobe{films.film, SpectralReduction::None, grey(1.0f), 0.3f}, wo, *films.ctx, "rough film" + at);
  }
}

TEST(Lobes, ChiSquareRejectsAWrongPdf) {
  // The test can fail: a GGX sampler checked against the density of a different roughness.
  Inactive none;
  const GlossyLobe sampled{FresnelTint{grey(1.0f)}, 0.3f}, claimed{FresnelTint{grey(1.0f)}, 0.36f};
  const Vec3 wo = direction(0.6f);
  Pcg32 c(1, 1);
  auto sample = [&](Vec2 u, Vec3& wi) {
    LobeSample s;
    BsdfValue f;
    if (!sampled.sample(wo, 0.5f, u, none.ctx, s, f)) return false;
    wi = s.wi;
    return true;
  };
  const test::Chi2Result r = test::chi2_direction_test(sample, [&](Vec3 wi) { return double(claimed.pdf(wo, wi)); });
  EXPECT_LT(r.p_value, 1e-6);
}

TEST(Lobes, WhiteFurnaceConservesEnergy) {
  Inactive none;
  FilmFixture films;
  for (float theta : {0.0f, 0.7f, 1.4f}) {
    const Vec3 wo = direction(theta);
    // Lossless: every sample's weight is exactly 1.
    EXPECT_NEAR(white_furnace(LambertLobe{grey(1.0f)}, wo, none.ctx).first, 1.0, 1e-5);
    EXPECT_NEAR(white_furnace(MirrorLobe{FresnelTint{grey(1.0f)}}, wo, none.ctx).first, 1.0, 1e-6);
    EXPECT_NEAR(white_furnace(DielectricLobe{grey(1.0f), 1.5f, 0.0f}, wo, none.ctx).first, 1.0, 1e-5);
    EXPECT_NEAR(white_furnace(DielectricLobe{grey(1.0f), 1.0f / 1.5f, 0.0f}, wo, none.ctx).first, 1.0, 1e-5);
    // Single-scattering microfacet lobes lose energy to masking, never gain it.
    for (float alpha : {0.1f, 0.4f, 0.9f}) {
      const auto [glossy, se] = white_furnace(GlossyLobe{FresnelTint{grey(1.0f)}, alpha}, wo, none.ctx);
      EXPECT_LE(glossy, 1.0 + 4.0 * se) << alpha;
      EXPECT_GT(glossy, 0.3) << alpha;
      for (float eta : {1.5f, 1.0f / 1.5f}) {
        const auto [glass, se_glass] = white_furnace(DielectricLobe{grey(1.0f), eta, alpha}, wo, none.ctx);
        EXPECT_LE(glass, 1.0 + 4.0 * se_glass) << alpha << " " << eta;
        EXPECT_GT(glass, 0.3) << alpha << " " << eta;
      }
    }
    const auto [film, se_film] = white_furnace(ThinFilmLobe{films.film, SpectralReduction::None, grey(1.0f), 0.3f}, wo, *films.ctx);
    EXPECT_LE(film, 1.0 + 4.0 * se_film);
  }
}

TEST(Lobes, GlossyAlbedoAtNormalIncidenceMatchesAnIndependentIntegral) {
  // rho(wo = n) = integral over theta_h of D G1(wi) cos_h sin_h 2 pi (wi = reflect(n, h),
  // dw_i = 4 cos_h dw_h), the reference of tests/python/test_render_closed_forms.py.
  Inactive none;
  const float alpha = 0.25f;
  double reference = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double th = (i + 0.5) / n * (M_PI / 4);
    const double c = std::cos(th), zi = std::cos(2 * th);
    reference += ggx_d(float(c), alpha) * ggx_g1(float(zi), alpha) * c * std::sin(th) * 2 * M_PI * (M_PI / 4 / n);
  }
  const auto [mean, se] = white_furnace(GlossyLobe{FresnelTint{grey(1.0f)}, alpha}, Vec3(0, 0, 1), none.ctx, 400000);
  EXPECT_NEAR(mean, reference, 4.0 * se + 1e-4);
}

TEST(Lobes, ReflectionLobesAreReciprocal) {
  Inactive none;
  FilmFixture films;
  Pcg32 rng(5, 5);
  const GlossyLobe schlick{FresnelTint{LobeTint{LobeDomain::Rgb, Rgb(0.9f, 0.6f, 0.2f)}, FresnelModel::Schlick, 1.5f}, 0.3f};
  const DielectricLobe glass{grey(1.0f), 1.5f, 0.4f};
  const ThinFilmLobe film{films.film, SpectralReduction::None, grey(1.0f), 0.35f};
  const LambertLobe lambert{LobeTint{LobeDomain::Rgb, Rgb(0.2f, 0.5f, 0.8f)}};
  for (int i = 0; i < 200; ++i) {
    const Vec3 a = sample_cosine_hemisphere(rng.next_2d()), b = sample_cosine_hemisphere(rng.next_2d());
    auto f = [&](const auto& lobe, ShadingContext& ctx, Vec3 wo, Vec3 wi) {
      BsdfValue v;
      lobe.eval(wo, wi, ctx, v);
      return v.average() / wi.z;  // f without the cosine
    };
    EXPECT_NEAR(f(lambert, none.ctx, a, b), f(lambert, none.ctx, b, a), 1e-6);
    const double s_ab = f(schlick, none.ctx, a, b), s_ba = f(schlick, none.ctx, b, a);
    EXPECT_NEAR(s_ab, s_ba, 1e-4 * std::max(1.0, s_ab));
    const double g_ab = f(glass, none.ctx, a, b), g_ba = f(glass, none.ctx, b, a);
    EXPECT_NEAR(g_ab, g_ba, 1e-4 * std::max(1.0, g_ab));
    const double t_ab = f(film, *films.ctx, a, b), t_ba = f(film, *films.ctx, b, a);
    EXPECT_NEAR(t_ab, t_ba, 1e-4 * std::max(1.0, t_ab));
  }
}

TEST(Lobes, SampleAgreesWithEvalAndPdf) {
  Inactive none;
  Pcg32 rng(9, 9);
  const GlossyLobe glossy{FresnelTint{grey(1.0f), FresnelModel::Dielectric, 1.5f}, 0.3f};
  const DielectricLobe glass{grey(0.9f), 1.5f, 0.3f};
  for (int i = 0; i < 2000; ++i) {
    const Vec3 wo = sample_cosine_hemisphere(rng.next_2d());
    auto check = [&](const auto& lobe) {
      LobeSample s;
      BsdfValue sampled, evaluated;
      if (!lobe.sample(wo, rng.next_float(), rng.next_2d(), none.ctx, s, sampled)) return;
      lobe.eval(wo, s.wi, none.ctx, evaluated);
      EXPECT_NEAR(sampled.average(), evaluated.average(), 1e-5 * std::max(1.0f, evaluated.average()));
      EXPECT_NEAR(s.pdf, lobe.pdf(wo, s.wi), 2e-3f * std::max(1.0f, s.pdf));
    };
    check(glossy);
    check(glass);
  }
}

TEST(Lobes, SmoothGlassChoosesReflectionWithTheFresnelProbability) {
  Inactive none;
  const DielectricLobe glass{grey(1.0f), 1.5f, 0.0f};
  const Vec3 wo = direction(1.1f);
  Pcg32 rng(3, 3);
  int reflected = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    LobeSample s;
    BsdfValue f;
    ASSERT_TRUE(glass.sample(wo, rng.next_float(), rng.next_2d(), none.ctx, s, f));
    if (s.flags & kLobeReflection) {
      ++reflected;
      EXPECT_NEAR(s.wi.z, wo.z, 1e-6f);
    } else {
      // Snell: sin_t = sin_i / eta.
      EXPECT_NEAR(std::sqrt(1.0f - s.wi.z * s.wi.z), std::sin(1.1f) / 1.5f, 1e-5f);
    }
  }
  const double fr = fresnel_dielectric(wo.z, 1.5f);
  EXPECT_NEAR(double(reflected) / n, fr, 4.0 * std::sqrt(fr * (1 - fr) / n));
}

TEST(Lobes, DispersiveGlassIsUnbiasedPerWavelength) {
  // E[weight] at every evaluation wavelength is F_i + (1 - F_i) = 1 for a white tint.
  FilmFixture fixture;
  const RefractiveIndex index = RefractiveIndex::material("SiO2");
  const DispersiveDielectricLobe lobe{grey(1.0f), &index, true};
  ShadingContext& ctx = *fixture.ctx;
  const int n = ctx.n();
  std::vector<double> sum(size_t(n), 0.0);
  Pcg32 rng(11, 2);
  const int samples = 200000;
  const Vec3 wo = direction(0.9f);
  for (int i = 0; i < samples; ++i) {
    LobeSample s;
    BsdfValue f;
    if (!lobe.sample(wo, rng.next_float(), rng.next_2d(), ctx, s, f)) continue;
    for (int k = 0; k < n; ++k) sum[size_t(k)] += f.spectral[k] / s.pdf;
  }
  for (int k = 0; k < n; ++k) EXPECT_NEAR(sum[size_t(k)] / samples, 1.0, 0.03) << k;
}

}  // namespace
}  // namespace morpho
