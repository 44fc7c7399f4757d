// Issue 13 for the path integrator's lobes: every lobe at the limits the bindings let through
// (roughness 0.01 to 1, i.e. alpha kMinGlossyAlpha to 1; ior 1e-5 to 1e3 and exactly 1; wo from
// normal incidence to grazing, cos 1e-6) returns finite, non-negative values and sample weights,
// never a NaN the renderer would have to drop. And an index-matched interface (ior 1) is no
// interface: rough glass of ior 1 passes all light straight through, like smooth glass.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/bsdf/bsdf.h"
#include "render/sampling.h"

namespace morpho {
namespace {

LobeTint grey(float v) { return LobeTint{LobeDomain::Grey, Rgb(v), nullptr, 0, 1.0f}; }

struct Inactive {
  SpectralSample sample{nullptr};
  ShadingContext ctx{sample, nullptr};
};

Vec3 uniform_sphere(Vec2 u) {
  const float z = 1.0f - 2.0f * u.x;
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return {r * std::cos(kTwoPi * u.y), r * std::sin(kTwoPi * u.y), z};
}

Vec3 at_angle(float cos_theta, float phi = 0.7f) {
  const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
  return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
}

// Samples and evaluates `lobe` from wo; returns the number of failures (and reports them).
template <class L>
int non_finite_results(const L& lobe, Vec3 wo, ShadingContext& ctx, const std::string& what) {
  Pcg32 rng(7, 11);
  int failures = 0;
  for (int i = 0; i < 2000; ++i) {
    LobeSample s;
    BsdfValue f;
    const float uc = rng.next_float();
    if (lobe.sample(wo, uc, rng.next_2d(), ctx, s, f)) {
      const bool ok = std::isfinite(s.pdf) && s.pdf > 0.0f && f.is_finite() && f.average() >= 0.0f &&
                      std::isfinite(f.average() / s.pdf) && is_finite(s.wi);
      if (!ok && failures++ < 3) {
        ADD_FAILURE() << what << ": sample " << i << " pdf " << s.pdf << " f " << f.average() << " wi " << s.wi.x << " "
                      << s.wi.y << " " << s.wi.z;
      }
    }
    // eval/pdf at arbitrary directions, both hemispheres, grazing ones included.
    const Vec3 wi = i % 3 == 0 ? at_angle(1e-6f * float(i % 2 ? 1 : -1), rng.next_float() * 6.0f)
                               : uniform_sphere(rng.next_2d());
    BsdfValue v;
    lobe.eval(wo, wi, ctx, v);
    const float p = lobe.pdf(wo, wi);
    if (!(v.is_finite() && v.average() >= 0.0f && std::isfinite(p) && p >= 0.0f) && failures++ < 3) {
      ADD_FAILURE() << what << ": eval " << v.average() << " pdf " << p << " at wi " << wi.x << " " << wi.y << " " << wi.z;
    }
  }
  return failures;
}

TEST(LobeLimits, EveryLobeStaysFiniteAtTheInputLimits) {
  Inactive none;
  int failures = 0;
  for (float cos_o : {1.0f, 0.5f, 1e-3f, 1e-6f}) {
    const Vec3 wo = at_angle(cos_o);
    const std::string at = " at cos_o " + std::to_string(cos_o);
    failures += non_finite_results(LambertLobe{grey(1.0f)}, wo, none.ctx, "lambert" + at);
    for (float ior : {1e-5f, 0.5f, 1.0f, 1.5f, 1e3f}) {
      for (FresnelModel fresnel : {FresnelModel::None, FresnelModel::Schlick, FresnelModel::Dielectric}) {
        failures += non_finite_results(MirrorLobe{FresnelTint{grey(1.0f), fresnel, ior}}, wo, none.ctx, "mirror" + at);
      }
      for (float alpha : {kMinGlossyAlpha, 0.01f, 1.0f}) {
        const std::string a = " ior " + std::to_string(ior) + " alpha " + std::to_string(alpha) + at;
        failures += non_finite_results(GlossyLobe{FresnelTint{grey(1.0f), FresnelModel::Dielectric, ior}, alpha}, wo, none.ctx, "ggx" + a);
        failures += non_finite_results(DielectricLobe{grey(1.0f), ior, alpha}, wo, none.ctx, "rough glass" + a);
        failures += non_finite_results(DielectricLobe{grey(1.0f), 1.0f / ior, alpha}, wo, none.ctx, "rough glass leaving" + a);
      }
      failures += non_finite_results(DielectricLobe{grey(1.0f), ior, 0.0f}, wo, none.ctx, "smooth glass" + at);
    }
  }
  EXPECT_EQ(failures, 0);
}

// Mean sample weight f cos / pdf over many samples: the lobe's albedo at wo.
template <class L>
double albedo(const L& lobe, Vec3 wo, ShadingContext& ctx) {
  Pcg32 rng(3, 5);
  double sum = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    LobeSample s;
    BsdfValue f;
    const float uc = rng.next_float();
    if (lobe.sample(wo, uc, rng.next_2d(), ctx, s, f)) sum += f.average() / s.pdf;
  }
  return sum / n;
}

TEST(LobeLimits, GlassOfIndexOneIsNoInterfaceRoughOrSmooth) {
  // With eta = 1 every microfacet refracts wo straight on (wi = -wo): the generalised half
  // vector wo + eta wi is zero and the rough lobe has no density there. It must pass the light
  // on as the smooth interface does, not absorb it.
  Inactive none;
  for (float cos_o : {1.0f, 0.4f}) {
    const Vec3 wo = at_angle(cos_o);
    for (float alpha : {0.0f, 0.09f, 1.0f}) {
      const DielectricLobe glass{grey(1.0f), 1.0f, alpha};
      EXPECT_NEAR(albedo(glass, wo, none.ctx), 1.0, 1e-4) << "alpha " << alpha << " cos_o " << cos_o;
      LobeSample s;
      BsdfValue f;
      ASSERT_TRUE(glass.sample(wo, 0.5f, {0.3f, 0.6f}, none.ctx, s, f));
      EXPECT_NEAR(s.wi.x, -wo.x, 1e-6f);
      EXPECT_NEAR(s.wi.z, -wo.z, 1e-6f);
    }
  }
}

}  // namespace
}  // namespace morpho
