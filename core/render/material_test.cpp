#include "render/material.h"

#include <gtest/gtest.h>

#include "optics/fresnel.h"
#include "render/bsdf/microfacet.h"
#include "render/sampling.h"

namespace morpho {
namespace {

TEST(Reflectance, SchlickIsF0AtNormalIncidenceAndOneAtGrazing) {
  const Tint tint{{0.9f, 0.6f, 0.2f}};
  EXPECT_FLOAT_EQ(rgb_reflectance(tint, FresnelModel::Schlick, 1.5f, 1.0f).g, 0.6f);
  EXPECT_FLOAT_EQ(rgb_reflectance(tint, FresnelModel::Schlick, 1.5f, 0.0f).b, 1.0f);
}

TEST(Reflectance, DielectricUsesExactFresnel) {
  const Tint tint{{1.0f, 0.5f, 1.0f}};
  EXPECT_NEAR(rgb_reflectance(tint, FresnelModel::Dielectric, 1.5f, 1.0f).r, 0.04f, 1e-6f);  // ((1.5-1)/(1.5+1))^2
  EXPECT_NEAR(rgb_reflectance(tint, FresnelModel::Dielectric, 1.5f, 0.5f).g, 0.5f * fresnel_dielectric(0.5f, 1.5f), 1e-7f);
  EXPECT_FLOAT_EQ(scalar_reflectance(0.5f, FresnelModel::Dielectric, 1.5f, 0.5f), 0.5f * fresnel_dielectric(0.5f, 1.5f));
}

TEST(Material, SmoothGlossyBecomesAMirrorAndFinalizeSummarises) {
  Material m;
  GlossyElement smooth;
  smooth.alpha = 0.0f;
  m.elements.push_back(smooth);
  m.elements.push_back(EmissionElement{Tint{{1, 2, 3}}});
  m.elements.push_back(FilmElement{.film = 0, .alpha = 0.1f});
  m.finalize();
  EXPECT_TRUE(std::holds_alternative<MirrorElement>(m.elements[0]));
  EXPECT_TRUE(m.has_delta);
  EXPECT_TRUE(m.has_lobes);     // the rough film is lit directly
  EXPECT_TRUE(m.has_spectral);  // ... and is spectral
  EXPECT_FLOAT_EQ(m.emission_rgb.b, 3.0f);
}

TEST(Material, DomainsOfElements) {
  EXPECT_FALSE(is_spectral(DiffuseElement{Tint{Rgb(0.5f)}}));
  EXPECT_TRUE(is_achromatic(DiffuseElement{Tint{Rgb(0.5f)}}));
  EXPECT_FALSE(is_achromatic(DiffuseElement{Tint{{0.5f, 0.4f, 0.5f}}}));
  EXPECT_TRUE(is_spectral(DiffuseElement{Tint{Rgb(1.0f), 0}}));
  FilmElement reduced{0, 0.0f};
  reduced.reduction = SpectralReduction::ThreeWavelengths;
  EXPECT_FALSE(is_spectral(reduced));
  EXPECT_FALSE(is_achromatic(reduced));
  GlassElement dispersive;
  dispersive.dispersion = 0;
  EXPECT_TRUE(is_spectral(dispersive));
  EXPECT_TRUE(is_delta(dispersive));
}

// At normal incidence the GGX albedo reduces to a 1D integral over the half-vector angle
// (wi = reflect(n) about h, dw_i = 4 cos(theta_h) dw_h): an independent reference.
double ggx_albedo_normal_incidence(float alpha) {
  const int n = 200000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double th = (i + 0.5) / n * (kPi / 4);  // theta_h beyond 45 degrees sends wi below the horizon
    sum += ggx_d(float(std::cos(th)), alpha) * ggx_g1(float(std::cos(2 * th)), alpha) * std::cos(th) *
           std::sin(th) * 2 * kPi * (kPi / 4 / n);
  }
  return sum;
}

// White furnace for the GGX lobe without Fresnel: the directional albedo never exceeds 1
// (Smith masking loses energy, never creates it) and matches the 1D reference at normal incidence.
TEST(Microfacet, GgxConservesEnergy) {
  for (float alpha : {0.2f, 0.4f, 0.8f}) {
    for (float cos_o : {1.0f, 0.5f, 0.1f}) {
      const Vec3 wo{std::sqrt(1.0f - cos_o * cos_o), 0.0f, cos_o};
      Pcg32 rng(3, 5);
      double sum = 0.0;
      const int n = 1 << 18;
      for (int i = 0; i < n; ++i) {  // uniform hemisphere sampling, pdf = 1 / (2 pi)
        const Vec2 u = rng.next_2d();
        const float z = u.x, r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        const Vec3 wi{r * std::cos(kTwoPi * u.y), r * std::sin(kTwoPi * u.y), z};
        float cos_h;
        sum += ggx_reflection_shape(wo, wi, alpha, cos_h) * kTwoPi;
      }
      const double albedo = sum / n;
      EXPECT_LE(albedo, 1.01) << alpha << " " << cos_o;
      if (cos_o == 1.0f) {
        const double reference = ggx_albedo_normal_incidence(alpha);
        EXPECT_NEAR(albedo, reference, 0.01 * reference) << alpha;
      }
    }
  }
  EXPECT_GT(ggx_albedo_normal_incidence(0.05f), 0.99);  // smooth lobes lose almost nothing
}

}  // namespace
}  // namespace morpho
