// The Principled BSDF's lobes (Burley diffuse, sheen, clearcoat, transmission) and the Translucent BSDF against independent references: Burley's
// original (unsplit) diffuse formula and closed-form albedos, each sampler against its pdf
// (chi-square), reciprocity, and the white furnace.
#include <gtest/gtest.h>

#include <cmath>

#include "render/bsdf/bsdf.h"
#include "render/bsdf/bsdf_at.h"
#include "render/bsdf/bsdf_test_util.h"
#include "render/bsdf/lobe_test_util.h"
#include "optics/fresnel.h"

namespace morpho {
namespace {

using namespace test;

// Burley 2012 (B.1), as written there: (1 + (FD90 - 1) FL)(1 + (FD90 - 1) FV) / pi, with
// FD90 = 0.5 + 2 roughness cos^2(theta_d), theta_d the angle between wi and the half vector.
double burley_reference(Vec3 wo, Vec3 wi, double roughness) {
  const Vec3 h = normalize(wo + wi);
  const double cos_d = dot(wi, h);
  const double fd90 = 0.5 + 2.0 * roughness * cos_d * cos_d;
  const double fl = std::pow(1.0 - wi.z, 5.0), fv = std::pow(1.0 - wo.z, 5.0);
  return (1.0 + (fd90 - 1.0) * fl) * (1.0 + (fd90 - 1.0) * fv) / M_PI;
}

// 2 pi integral over theta of g(theta) sin(theta) for a function of the polar angle alone.
template <class G>
double polar_integral(G g, double from, double to, int n = 100000) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = from + (i + 0.5) / n * (to - from);
    sum += g(t) * std::sin(t);
  }
  return sum * 2.0 * M_PI * (to - from) / n;
}

TEST(PrincipledLobes, BurleyDiffuseIsBurleysFormula) {
  Inactive none;
  Pcg32 rng(21, 4);
  for (float roughness : {0.0f, 0.3f, 1.0f}) {
    const PrincipledDiffuseLobe lobe{grey(1.0f), roughness};
    for (int i = 0; i < 500; ++i) {
      const Vec3 wo = sample_cosine_hemisphere(rng.next_2d()), wi = sample_cosine_hemisphere(rng.next_2d());
      BsdfValue f;
      lobe.eval(wo, wi, none.ctx, f);
      const double reference = burley_reference(wo, wi, roughness);
      EXPECT_NEAR(f.grey / wi.z, reference, 1e-5 * std::max(1.0, reference)) << roughness;
      // Reciprocal: f(wo, wi) = f(wi, wo).
      EXPECT_NEAR(lobe.shape(wo, wi) / wi.z, lobe.shape(wi, wo) / wo.z, 1e-5);
    }
    // Nothing below the surface, and never from below.
    BsdfValue below;
    lobe.eval(direction(0.4f), Vec3(0.3f, 0.1f, -0.9f), none.ctx, below);
    lobe.eval(Vec3(0.3f, 0.1f, -0.9f), direction(0.4f), none.ctx, below);
    EXPECT_TRUE(below.is_black());
  }
}

TEST(PrincipledLobes, BurleyDiffuseAlbedoHasItsClosedForms) {
  Inactive none;
  // Roughness 0, seen head-on: FV = 0, albedo = 2 int (1 - (1 - c)^5 / 2) c dc = 1 - B(2, 6) = 41/42.
  const auto [smooth, se] = white_furnace(PrincipledDiffuseLobe{grey(1.0f), 0.0f}, Vec3(0, 0, 1), none.ctx, 400000);
  EXPECT_NEAR(smooth, 41.0 / 42.0, 4.0 * se + 1e-4);
  // Roughness 1, head-on: wi.wo = cos t, so f pi = 1 - FL/2 + (1 + c)(FL + FL * c) ... integrated
  // over the polar angle by quadrature (the lobe is isotropic about n when wo = n).
  const double rough_reference = polar_integral(
      [](double t) {
        const double c = std::cos(t), fl = std::pow(1.0 - c, 5.0), rr = 1.0 + c;
        return (1.0 - 0.5 * fl + rr * fl) / M_PI * c;  // FV = 0
      },
      0.0, M_PI / 2);
  const auto [rough, se_rough] = white_furnace(PrincipledDiffuseLobe{grey(1.0f), 1.0f}, Vec3(0, 0, 1), none.ctx, 400000);
  EXPECT_NEAR(rough, rough_reference, 4.0 * se_rough + 1e-4);
  // Smooth Burley loses energy at grazing view (the Fresnel darkening); the retro-reflection of a
  // rough one gives some back, above Lambert near grazing (Burley's Fig. 9 "retro-reflection").
  const Vec3 grazing = direction(1.45f);
  const double smooth_grazing = white_furnace(PrincipledDiffuseLobe{grey(1.0f), 0.0f}, grazing, none.ctx).first;
  const double rough_grazing = white_furnace(PrincipledDiffuseLobe{grey(1.0f), 1.0f}, grazing, none.ctx).first;
  EXPECT_LT(smooth_grazing, 0.75);
  EXPECT_GT(rough_grazing, 1.0);
}

TEST(PrincipledLobes, SamplingMatchesThePdf) {
  Inactive none;
  for (float theta : {0.3f, 1.25f}) {
    const Vec3 wo = direction(theta);
    const std::string at = " at theta " + std::to_string(theta);
    expect_sampling_matches_pdf(PrincipledDiffuseLobe{grey(0.8f), 0.7f}, wo, none.ctx, "burley diffuse" + at);
    expect_sampling_matches_pdf(SheenLobe{grey(0.5f)}, wo, none.ctx, "sheen" + at);
    expect_sampling_matches_pdf(TranslucentLobe{grey(0.8f)}, wo, none.ctx, "translucent" + at);
  }
}

TEST(PrincipledLobes, SheenIsBurleysGrazingTerm) {
  Inactive none;
  const SheenLobe lobe{grey(1.0f)};
  Pcg32 rng(8, 1);
  for (int i = 0; i < 500; ++i) {
    const Vec3 wo = sample_cosine_hemisphere(rng.next_2d()), wi = sample_cosine_hemisphere(rng.next_2d());
    BsdfValue f;
    lobe.eval(wo, wi, none.ctx, f);
    const double cos_d = dot(wi, normalize(wo + wi));
    EXPECT_NEAR(f.grey / wi.z, std::pow(1.0 - cos_d, 5.0), 1e-5);  // no 1/pi (Burley's, Cycles')
    EXPECT_NEAR(lobe.shape(wo, wi) / wi.z, lobe.shape(wi, wo) / wo.z, 1e-5);
  }
  // Seen head-on, wi.h = cos(t / 2): albedo = 2 pi int (1 - cos(t/2))^5 cos t sin t dt.
  const double reference = polar_integral([](double t) { return std::pow(1.0 - std::cos(t / 2), 5.0) * std::cos(t); }, 0.0, M_PI / 2);
  const auto [mean, se] = white_furnace(lobe, Vec3(0, 0, 1), none.ctx, 400000);
  EXPECT_NEAR(mean, reference, 4.0 * se + 1e-5);
  // A rim: far more at grazing view than head-on.
  EXPECT_GT(white_furnace(lobe, direction(1.45f), none.ctx).first, 10.0 * mean);
}

TEST(PrincipledLobes, TranslucentIsLambertOnTheFarSide) {
  Inactive none;
  const TranslucentLobe lobe{grey(1.0f)};
  for (float theta : {0.0f, 0.8f, 1.4f}) {
    const Vec3 wo = direction(theta);
    EXPECT_NEAR(white_furnace(lobe, wo, none.ctx).first, 1.0, 1e-5);  // every weight is the tint
    BsdfValue reflected, transmitted;
    lobe.eval(wo, direction(0.5f), none.ctx, reflected);
    EXPECT_TRUE(reflected.is_black());
    const Vec3 below = -direction(0.5f, 1.0f);
    lobe.eval(wo, below, none.ctx, transmitted);
    EXPECT_NEAR(transmitted.grey, -below.z / M_PI, 1e-6);
  }
}

TEST(PrincipledLobes, BsdfAtBuildsTheLobesOfTheElements) {
  Inactive none;
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.5f)}});
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.5f, 0.2f, 0.1f)}, DiffuseModel::PrincipledBurley, 0.4f});
  m.elements.push_back(SheenElement{Tint{Rgb(0.3f)}});
  m.elements.push_back(TranslucentElement{Tint{Rgb(0.2f, 0.6f, 0.2f)}});
  m.finalize();
  EXPECT_TRUE(m.has_lobes);
  const Bsdf bsdf = bsdf_at(m, point_facing(Vec3(0.2f, 0.0f, 1.0f)), none.ctx);
  ASSERT_EQ(bsdf.lobe_count(), 4);
  EXPECT_TRUE(std::holds_alternative<LambertLobe>(bsdf.lobe(0)));
  ASSERT_TRUE(std::holds_alternative<PrincipledDiffuseLobe>(bsdf.lobe(1)));
  EXPECT_FLOAT_EQ(std::get<PrincipledDiffuseLobe>(bsdf.lobe(1)).roughness, 0.4f);
  EXPECT_EQ(std::get<PrincipledDiffuseLobe>(bsdf.lobe(1)).domain(), LobeDomain::Rgb);
  EXPECT_EQ(std::get<SheenLobe>(bsdf.lobe(2)).domain(), LobeDomain::Grey);  // grey passes both parts
  EXPECT_TRUE(std::holds_alternative<TranslucentLobe>(bsdf.lobe(3)));
  EXPECT_TRUE(bsdf.has_non_delta());
}

TEST(PrincipledLobes, Gtr1IsANormalisedDistribution) {
  // integral of D(h) cos_h over the hemisphere of half vectors is 1 (Burley 2012, B.2).
  for (float alpha : {0.01f, 0.1f, 0.5f, 0.9f}) {
    const double total = polar_integral([&](double t) { return gtr1_d(float(std::cos(t)), alpha) * std::cos(t); }, 0.0, M_PI / 2, 400000);
    EXPECT_NEAR(total, 1.0, 2e-3) << alpha;
  }
}

TEST(PrincipledLobes, ClearcoatSamplingAndEnergy) {
  Inactive none;
  Pcg32 rng(31, 7);
  for (float alpha : {0.05f, 0.3f}) {
    const ClearcoatLobe lobe{grey(1.0f), alpha};
    for (float theta : {0.3f, 1.25f}) {
      const Vec3 wo = direction(theta);
      const std::string what = "clearcoat alpha " + std::to_string(alpha) + " at theta " + std::to_string(theta);
      expect_sampling_matches_pdf(lobe, wo, none.ctx, what);
      // The furnace (importance-sampled) against a plain quadrature of f cos over the hemisphere.
      double quadrature = 0.0;
      const int nt = 1000, np = 400;
      for (int i = 0; i < nt; ++i) {
        for (int j = 0; j < np; ++j) {
          const float t = float((i + 0.5) / nt * M_PI / 2), p = float((j + 0.5) / np * 2 * M_PI);
          quadrature += lobe.shape(wo, direction(t, p)) * std::sin(t);
        }
      }
      quadrature *= (M_PI / 2 / nt) * (2 * M_PI / np);
      const auto [mean, se] = white_furnace(lobe, wo, none.ctx, 400000);
      EXPECT_NEAR(mean, quadrature, 4.0 * se + 2e-3 * quadrature) << what;
      // A dielectric coat at IOR 1.5 reflects about 4 % head-on (less what masking and GTR1's long
      // tail send below the horizon), more towards grazing; never more than all.
      EXPECT_GT(mean, 0.02) << what;
      EXPECT_LT(mean, 1.0) << what;
    }
    for (int i = 0; i < 300; ++i) {
      const Vec3 a = sample_cosine_hemisphere(rng.next_2d()), b = sample_cosine_hemisphere(rng.next_2d());
      const double ab = lobe.shape(a, b) / b.z, ba = lobe.shape(b, a) / a.z;
      EXPECT_NEAR(ab, ba, 1e-4 * std::max(1.0, ab));  // reciprocal
      LobeSample s;
      BsdfValue sampled, evaluated;
      if (!lobe.sample(a, rng.next_float(), rng.next_2d(), none.ctx, s, sampled)) continue;
      lobe.eval(a, s.wi, none.ctx, evaluated);
      EXPECT_NEAR(sampled.grey, evaluated.grey, 1e-5f * std::max(1.0f, evaluated.grey));
      EXPECT_NEAR(s.pdf, lobe.pdf(a, s.wi), 1e-3f * std::max(1.0f, s.pdf));
    }
  }
  // Head-on, a sharp coat reflects F = 0.04 (IOR 1.5) except where its facets tilt beyond 45
  // degrees and reflect below the horizon: GTR1's CDF puts ln 2 / ln(1 / a^2) of them there.
  const float a = 0.001f;
  const auto [sharp, se] = white_furnace(ClearcoatLobe{grey(1.0f), a}, Vec3(0, 0, 1), none.ctx);
  EXPECT_NEAR(sharp, 0.04 * (1.0 - std::log(2.0) / std::log(1.0 / (double(a) * a))), 1e-3 + 4.0 * se);
}

TEST(PrincipledLobes, PrincipledGlassSamplingAndEnergy) {
  Inactive none;
  for (float eta : {1.5f, 1.0f / 1.5f}) {
    for (float theta : {0.3f, 1.1f}) {
      const Vec3 wo = direction(theta);
      const PrincipledGlassLobe lobe{grey(1.0f), eta, 0.15f * 0.15f, 0.6f * 0.6f};
      const std::string what = "principled glass eta " + std::to_string(eta) + " at theta " + std::to_string(theta);
      expect_sampling_matches_pdf(lobe, wo, none.ctx, what);
      // Lossless apart from microfacet masking (and total internal reflection leaving).
      const auto [mean, se] = white_furnace(lobe, wo, none.ctx);
      EXPECT_LE(mean, 1.0 + 4.0 * se) << what;
      EXPECT_GT(mean, 0.5) << what;
      // Its reflection alone is F(n.wo) times a GGX lobe's albedo (Cycles 3.4's closure weight).
      const float fr = fresnel_dielectric(wo.z, eta);
      const PrincipledGlassLobe reflection_only{LobeTint{LobeDomain::Grey, Rgb(0.0f), nullptr, 0, 1.0f}, eta,
                                                0.15f * 0.15f, 0.6f * 0.6f};
      const auto [reflected, se_r] = white_furnace(reflection_only, wo, none.ctx);
      const auto [glossy, se_g] = white_furnace(GlossyLobe{FresnelTint{grey(1.0f)}, 0.15f * 0.15f}, wo, none.ctx);
      EXPECT_NEAR(reflected, fr * glossy, 4.0 * (se_r + fr * se_g) + 1e-4) << what;
    }
  }
  // The refraction is rougher than the reflection: the transmitted lobe spreads further.
  const Vec3 wo = direction(0.2f);
  Pcg32 rng(2, 2);
  double spread_sharp = 0.0, spread_rough = 0.0;
  const PrincipledGlassLobe sharp{grey(1.0f), 1.5f, 0.01f, 0.01f}, rough{grey(1.0f), 1.5f, 0.01f, 0.36f};
  for (int i = 0; i < 20000; ++i) {
    LobeSample s;
    BsdfValue f;
    const float uc = 0.999f;  // refraction
    const Vec2 u = rng.next_2d();
    if (sharp.sample(wo, uc, u, none.ctx, s, f)) spread_sharp += 1.0 + s.wi.z;  // 0 straight down
    if (rough.sample(wo, uc, u, none.ctx, s, f)) spread_rough += 1.0 + s.wi.z;
  }
  EXPECT_GT(spread_rough, 3.0 * spread_sharp);
}

// Cycles 3.4's principled glass reflection colour (svm_closure.h + interpolate_fresnel_color),
// written out in double: cspec0 = base * tint + (1 - tint), F0 = F(1), FH = (F(cos_h) - F0) /
// (1 - F0), colour = cspec0 (1 - FH) + FH; F the unpolarised dielectric Fresnel.
double dielectric_fresnel(double c, double eta) {
  const double g2 = eta * eta - 1.0 + c * c;
  if (g2 < 0.0) return 1.0;  // total internal reflection
  const double g = std::sqrt(g2);
  const double a = (g - c) / (g + c), b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
  return 0.5 * a * a * (1.0 + b * b);
}
double cycles_glass_reflection_colour(double base, double tint, double eta, double cos_h) {
  const double f0 = dielectric_fresnel(1.0, eta);
  const double fh = (dielectric_fresnel(cos_h, eta) - f0) / (1.0 - f0);
  const double cspec0 = base * tint + (1.0 - tint);
  return cspec0 * (1.0 - fh) + fh;
}

TEST(PrincipledLobes, GlassSpecularTintColoursTheReflectionAsCycles) {
  Inactive none;
  const Rgb base(0.9f, 0.3f, 0.1f);
  const LobeTint tint{LobeDomain::Rgb, base, nullptr, 0, 1.0f};
  for (float specular_tint : {0.5f, 1.0f}) {
    for (float theta : {0.2f, 1.2f}) {
      const Vec3 wo = direction(theta);
      const Vec3 wi = normalize(Vec3(0.3f, -0.2f, 0.9f));
      const float cos_h = dot(wi, normalize(wo + wi));
      // Rough (PrincipledGlassLobe) against the untinted lobe: the ratio is the colour.
      BsdfValue tinted, white;
      tinted.clear(), white.clear();
      PrincipledGlassLobe{tint, 1.45f, 0.3f, 0.3f, specular_tint}.eval(wo, wi, none.ctx, tinted);
      PrincipledGlassLobe{tint, 1.45f, 0.3f, 0.3f}.eval(wo, wi, none.ctx, white);
      ASSERT_GT(white.grey, 0.0f);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(tinted.rgb[c] / white.grey, cycles_glass_reflection_colour(base[c], specular_tint, 1.45, cos_h), 2e-5)
            << "channel " << c << " tint " << specular_tint << " theta " << theta;
      }
      // Smooth (DielectricLobe, the delta reflection: the facet is the normal).
      BsdfValue mirror, plain;
      mirror.clear(), plain.clear();
      LobeSample s;
      ASSERT_TRUE((DielectricLobe{tint, 1.45f, 0.0f, specular_tint}.sample(wo, 0.0f, Vec2(0.5f, 0.5f), none.ctx, s, mirror)));
      ASSERT_TRUE((DielectricLobe{tint, 1.45f, 0.0f}.sample(wo, 0.0f, Vec2(0.5f, 0.5f), none.ctx, s, plain)));
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(mirror.rgb[c] / plain.grey, cycles_glass_reflection_colour(base[c], specular_tint, 1.45, wo.z), 2e-5);
      }
    }
  }
  // No tint: white, grey domain, as before.
  BsdfValue f;
  f.clear();
  PrincipledGlassLobe{tint, 1.45f, 0.3f, 0.3f, 0.0f}.eval(direction(0.3f), direction(0.5f), none.ctx, f);
  EXPECT_TRUE(f.rgb.is_black());
}

}  // namespace
}  // namespace morpho
