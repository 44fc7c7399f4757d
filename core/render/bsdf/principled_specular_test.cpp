// The Principled BSDF's specular as Cycles 3.4 evaluates it: the Principled v1 Fresnel
// (interpolate_fresnel_color) against an independent transcription of Cycles' formula, the
// anisotropic GGX lobe (anisotropic_glossy.h) against the isotropic one and closed forms, its
// sampler against its pdf (chi-square), reciprocity and the furnace; the Clearcoat Normal's
// tilted coat; bsdf_at's Cycles mapping of Anisotropic, Anisotropic Rotation and the tangent.
#include <gtest/gtest.h>

#include <cmath>

#include "render/bsdf/bsdf.h"
#include "render/bsdf/bsdf_at.h"
#include "render/bsdf/bsdf_test_util.h"
#include "render/bsdf/lobe_test_util.h"
#include "render/bsdf/microfacet.h"

namespace morpho {
namespace {

using namespace test;

// Cycles' fresnel_dielectric_cos (kernel/closure/bsdf_util.h), in double: a different algebraic
// form from optics/fresnel.h's (no refracted cosine).
double cycles_fresnel_dielectric_cos(double cosi, double eta) {
  const double c = std::fabs(cosi);
  double g = eta * eta - 1 + c * c;
  if (g <= 0) return 1.0;
  g = std::sqrt(g);
  const double a = (g - c) / (g + c);
  const double b = (c * (g + c) - 1) / (c * (g - c) + 1);
  return 0.5 * a * a * (1 + b * b);
}

// interpolate_fresnel_color for one channel.
double cycles_principled_fresnel(double cspec0, double specular, double cos_h) {
  const double ior = 2.0 / (1.0 - std::sqrt(0.08 * specular)) - 1.0;
  const double f0 = cycles_fresnel_dielectric_cos(1.0, ior);
  const double fh = (cycles_fresnel_dielectric_cos(cos_h, ior) - f0) / (1.0 - f0);
  return cspec0 * (1.0 - fh) + fh;
}

float specular_ior(float specular) { return 2.0f / (1.0f - std::sqrt(0.08f * specular)) - 1.0f; }

TEST(PrincipledSpecular, FresnelIsCyclesInterpolatedFresnel) {
  for (float specular : {0.0f, 0.2f, 0.5f, 1.0f}) {
    for (float cspec0 : {0.0f, 0.04f, 0.3f, 0.9f}) {
      for (float c : {1.0f, 0.9f, 0.6f, 0.3f, 0.1f, 0.01f}) {
        const double reference = cycles_principled_fresnel(cspec0, specular, c);
        EXPECT_NEAR(scalar_reflectance(cspec0, FresnelModel::PrincipledV1, specular_ior(specular), c), reference, 2e-6)
            << specular << " " << cspec0 << " " << c;
      }
      // Head-on the colour is cspec0 (F0 = 0.08 specular for the dielectric part); at grazing white.
      EXPECT_NEAR(scalar_reflectance(cspec0, FresnelModel::PrincipledV1, specular_ior(specular), 1.0f), cspec0, 1e-6);
      EXPECT_NEAR(scalar_reflectance(cspec0, FresnelModel::PrincipledV1, specular_ior(specular), 0.0f), 1.0, 1e-5);
    }
  }
  // Specular 0.5 is IOR 1.5, F0 = 0.04: the dielectric curve itself.
  EXPECT_NEAR(specular_ior(0.5f), 1.5f, 1e-6f);
  EXPECT_NEAR(scalar_reflectance(0.04f, FresnelModel::PrincipledV1, 1.5f, 0.5f), cycles_fresnel_dielectric_cos(0.5, 1.5), 1e-6);
  // Not Schlick: at 60 degrees the two differ by more than 1 % of white.
  EXPECT_GT(std::fabs(scalar_reflectance(0.04f, FresnelModel::PrincipledV1, 1.5f, 0.5f) - fresnel_schlick(0.5f, 0.04f)), 0.01f);
  // RGB, scaled, and the selection average agree with the per-channel value.
  const Tint tint{Rgb(0.2f, 0.5f, 0.8f), -1, 0.7f};
  const Rgb rgb = rgb_reflectance(tint, FresnelModel::PrincipledV1, 1.5f, 0.4f);
  EXPECT_NEAR(rgb.g, 0.7 * cycles_principled_fresnel(0.5, 0.5, 0.4), 2e-6);
  FresnelTint ft{LobeTint{LobeDomain::Rgb, Rgb(0.2f, 0.5f, 0.8f), nullptr, 0, 0.7f}, FresnelModel::PrincipledV1, 1.5f};
  EXPECT_NEAR(ft.average(0.4f), (rgb.r + rgb.g + rgb.b) / 3.0f, 1e-6f);
}

AnisotropicGlossyLobe aniso(float ax, float ay, float tangent_angle = 0.0f, FresnelModel fresnel = FresnelModel::None) {
  AnisotropicGlossyLobe l{FresnelTint{grey(1.0f), fresnel, 1.5f}};
  l.alpha_x = ax;
  l.alpha_y = ay;
  l.tangent_cos = std::cos(tangent_angle);
  l.tangent_sin = std::sin(tangent_angle);
  return l;
}

TEST(PrincipledSpecular, AnisotropicGgxWithEqualAlphasIsTheIsotropicLobe) {
  Inactive none;
  Pcg32 rng(5, 17);
  for (float alpha : {0.05f, 0.3f, 0.8f}) {
    const GlossyLobe iso{FresnelTint{grey(1.0f), FresnelModel::PrincipledV1, 1.5f}, alpha};
    const AnisotropicGlossyLobe an = aniso(alpha, alpha, 0.7f, FresnelModel::PrincipledV1);
    for (int i = 0; i < 300; ++i) {
      const Vec3 wo = sample_cosine_hemisphere(rng.next_2d()), wi = sample_cosine_hemisphere(rng.next_2d());
      BsdfValue a, b;
      iso.eval(wo, wi, none.ctx, a);
      an.eval(wo, wi, none.ctx, b);
      EXPECT_NEAR(b.grey, a.grey, 1e-4f * std::max(1.0f, a.grey));
      EXPECT_NEAR(an.pdf(wo, wi), iso.pdf(wo, wi), 1e-4f * std::max(1.0f, iso.pdf(wo, wi)));
    }
  }
}

TEST(PrincipledSpecular, AnisotropicDistributionIsNormalisedAndStretchedAlongTheTangent) {
  for (auto [ax, ay] : {std::pair{0.4f, 0.1f}, std::pair{0.15f, 0.6f}}) {
    // Projected-area normalisation: the integral of D(h) cos(theta_h) over the hemisphere is 1.
    double area = 0.0;
    const int nt = 2000, np = 400;
    for (int i = 0; i < nt; ++i) {
      for (int j = 0; j < np; ++j) {
        const float t = float((i + 0.5) / nt * M_PI / 2), p = float((j + 0.5) / np * 2 * M_PI);
        const Vec3 h = direction(t, p);
        area += ggx_d_aniso(h, ax, ay) * h.z * std::sin(t);
      }
    }
    area *= (M_PI / 2 / nt) * (2 * M_PI / np);
    EXPECT_NEAR(area, 1.0, 2e-3) << ax << " " << ay;
    // The closed form at the peak: D(n) = 1 / (pi ax ay).
    EXPECT_NEAR(ggx_d_aniso(Vec3(0, 0, 1), ax, ay), 1.0 / (M_PI * ax * ay), 1e-3);
  }
  // With alpha_x > alpha_y the highlight spreads along the tangent: tilting wi off the mirror
  // direction along the tangent keeps more light than across it.
  Inactive none;
  const Vec3 wo = direction(0.3f, 0.0f);
  const Vec3 mirror(-wo.x, -wo.y, wo.z);
  const float tilt = 0.25f;
  for (float angle : {0.0f, 0.9f}) {
    const AnisotropicGlossyLobe l = aniso(0.5f, 0.05f, angle);
    const Vec3 along = normalize(mirror + Vec3(std::cos(angle), std::sin(angle), 0.0f) * tilt);
    const Vec3 across = normalize(mirror + Vec3(-std::sin(angle), std::cos(angle), 0.0f) * tilt);
    BsdfValue fa, fc;
    l.eval(wo, along, none.ctx, fa);
    l.eval(wo, across, none.ctx, fc);
    EXPECT_GT(fa.grey, 5.0f * fc.grey) << angle;
  }
}

TEST(PrincipledSpecular, AnisotropicSamplingMatchesPdfAndConservesEnergy) {
  Inactive none;
  Pcg32 rng(8, 3);
  for (auto [ax, ay, angle] : {std::tuple{0.4f, 0.08f, 0.0f}, std::tuple{0.1f, 0.7f, 1.1f}, std::tuple{0.9f, 0.3f, -2.0f}}) {
    const AnisotropicGlossyLobe l = aniso(ax, ay, angle);
    for (float theta : {0.2f, 1.2f}) {
      const Vec3 wo = direction(theta, 0.8f);
      const std::string what = "aniso ggx " + std::to_string(ax) + "x" + std::to_string(ay) + " at " + std::to_string(theta);
      expect_sampling_matches_pdf(l, wo, none.ctx, what);
      // White furnace without Fresnel: the importance-sampled albedo equals a plain quadrature of
      // f cos over the hemisphere, and single-scattering GGX loses energy to masking, never gains.
      double quadrature = 0.0;
      const int nt = 800, np = 800;
      for (int i = 0; i < nt; ++i) {
        for (int j = 0; j < np; ++j) {
          const float t = float((i + 0.5) / nt * M_PI / 2), p = float((j + 0.5) / np * 2 * M_PI);
          BsdfValue f;
          l.eval(wo, direction(t, p), none.ctx, f);
          quadrature += f.grey * std::sin(t);
        }
      }
      quadrature *= (M_PI / 2 / nt) * (2 * M_PI / np);
      const auto [mean, se] = white_furnace(l, wo, none.ctx, 200000);
      EXPECT_NEAR(mean, quadrature, 4.0 * se + 3e-3 * quadrature) << what;
      EXPECT_LE(mean, 1.0 + 3.0 * se) << what;
      EXPECT_GT(mean, 0.4) << what;
    }
    for (int i = 0; i < 300; ++i) {
      const Vec3 a = sample_cosine_hemisphere(rng.next_2d()), b = sample_cosine_hemisphere(rng.next_2d());
      BsdfValue fab, fba;
      l.eval(a, b, none.ctx, fab);
      l.eval(b, a, none.ctx, fba);
      EXPECT_NEAR(fab.grey / b.z, fba.grey / a.z, 1e-4 * std::max(1.0, double(fab.grey / b.z)));  // reciprocal
    }
  }
}

TEST(PrincipledSpecular, BsdfAtMapsAnisotropicRotationAndTangentAsCycles) {
  Inactive none;
  Material m;
  GlossyElement g{Tint{Rgb(1.0f)}, FresnelModel::None, 1.5f, 0.09f};  // roughness 0.3
  g.anisotropy = 0.8f;
  g.tangent = Vec3(1.0f, 0.0f, 0.3f);  // not in the shading plane: projected
  g.has_tangent = true;
  m.elements = {g};
  m.finalize();
  const SurfacePoint sp = point_facing(Vec3(0.1f, 0.2f, 1.0f));
  const Bsdf bsdf = bsdf_at(m, sp, none.ctx);
  ASSERT_EQ(bsdf.lobe_count(), 1);
  const auto* lobe = std::get_if<AnisotropicGlossyLobe>(&bsdf.lobe(0));
  ASSERT_NE(lobe, nullptr);
  const float aspect = std::sqrt(1.0f - 0.8f * 0.9f);
  EXPECT_NEAR(lobe->alpha_x, 0.09f / aspect, 1e-6f);
  EXPECT_NEAR(lobe->alpha_y, 0.09f * aspect, 1e-6f);
  // The lobe's x axis is the world tangent projected on the shading plane.
  const Vec3 x_world = bsdf.frame().to_world(lobe->from_tangent(Vec3(1, 0, 0)));
  EXPECT_NEAR(x_world.x, 1.0f, 1e-5f);
  EXPECT_NEAR(x_world.y, 0.0f, 1e-5f);
  // A quarter turn of rotation about N: the tangent becomes N x T (right-handed, as Cycles'
  // rotate_around_axis).
  m.elements = {g};
  std::get<GlossyElement>(m.elements[0]).rotation = 0.25f;
  const Bsdf turned = bsdf_at(m, sp, none.ctx);
  const auto* t = std::get_if<AnisotropicGlossyLobe>(&turned.lobe(0));
  ASSERT_NE(t, nullptr);
  const Vec3 y_world = turned.frame().to_world(t->from_tangent(Vec3(1, 0, 0)));
  EXPECT_NEAR(y_world.y, 1.0f, 1e-5f);
  // No anisotropy, or no tangent: the isotropic lobe.
  g.anisotropy = 0.0f;
  m.elements = {g};
  EXPECT_TRUE(std::holds_alternative<GlossyLobe>(bsdf_at(m, sp, none.ctx).lobe(0)));
  g.anisotropy = 0.5f;
  g.has_tangent = false;
  m.elements = {g};
  EXPECT_TRUE(std::holds_alternative<GlossyLobe>(bsdf_at(m, sp, none.ctx).lobe(0)));
}

TEST(PrincipledSpecular, ClearcoatNormalTiltsTheCoat) {
  Inactive none;
  const Vec3 n_world = normalize(Vec3(0.4f, -0.2f, 1.0f));
  Material m;
  ClearcoatElement coat{Tint{Rgb(0.25f)}, 0.04f};
  coat.normal = n_world;
  coat.has_normal = true;
  m.elements = {coat};
  m.finalize();
  const SurfacePoint sp = point_facing(Vec3(0.0f, 0.3f, 1.0f));
  const Bsdf bsdf = bsdf_at(m, sp, none.ctx);
  const auto& tilted = std::get<ClearcoatLobe>(bsdf.lobe(0));
  ASSERT_TRUE(tilted.tilted);
  // The tilted coat is the untilted one seen in the coat normal's frame: its highlight is the
  // mirror direction about the coat normal, not about the shading normal.
  const ClearcoatLobe flat{grey(0.25f), 0.04f};
  const Frame coat_frame = Frame::from_normal(n_world);
  Pcg32 rng(12, 1);
  for (int i = 0; i < 200; ++i) {
    const Vec3 wo_c = sample_cosine_hemisphere(rng.next_2d()), wi_c = sample_cosine_hemisphere(rng.next_2d());
    const Vec3 wo = coat_frame.to_world(wo_c), wi = coat_frame.to_world(wi_c);  // world = shading frame here
    if (wo.z <= 0.0f || wi.z <= 0.0f) continue;
    BsdfValue a, b;
    tilted.eval(wo, wi, none.ctx, a);
    flat.eval(wo_c, wi_c, none.ctx, b);
    EXPECT_NEAR(a.grey, b.grey, 1e-4f * std::max(1.0f, b.grey));
  }
  const Vec3 wo = normalize(Vec3(0.0f, 0.3f, 1.0f));
  const Vec3 mirror_coat = reflect(wo, n_world), mirror_shading = reflect(wo, Vec3(0, 0, 1));
  BsdfValue at_coat, at_shading;
  tilted.eval(wo, mirror_coat, none.ctx, at_coat);
  tilted.eval(wo, mirror_shading, none.ctx, at_shading);
  EXPECT_GT(at_coat.grey, 20.0f * at_shading.grey);
  expect_sampling_matches_pdf(tilted, wo, none.ctx, "tilted clearcoat");
}

}  // namespace
}  // namespace morpho
