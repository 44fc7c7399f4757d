// The per-hit BSDF: bsdf_at() turns every element into its lobe with its domain, and the lobe
// mixture samples its own mixture density (chi-square), for reflection and transmission.
#include "render/bsdf/bsdf.h"

#include <cstring>

#include <gtest/gtest.h>

#include "render/bsdf/bsdf_at.h"
#include "render/bsdf/bump_shadowing.h"
#include "render/bsdf/bsdf_test_util.h"
#include "render/bsdf/chi2_test_util.h"
#include "shading/material_inputs.h"

namespace morpho {
namespace {

using test::Inactive;
using test::point_facing;

TEST(Bsdf, BsdfAtMakesOneLobePerElementWithItsDomain) {
  Inactive none;
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.8f, 0.2f, 0.1f)}});
  m.elements.push_back(GlossyElement{Tint{Rgb(1.0f)}, FresnelModel::Dielectric, 1.5f, 0.2f});
  m.elements.push_back(MirrorElement{Tint{Rgb(0.5f)}});
  m.elements.push_back(GlassElement{Tint{Rgb(0.9f, 1.0f, 0.9f)}, 1.5f, -1, 0.3f});
  m.elements.push_back(EmissionElement{Tint{Rgb(2.0f)}});
  m.finalize();
  const Bsdf bsdf = bsdf_at(m, point_facing({0.2f, 0.1f, 1.0f}), none.ctx);
  ASSERT_EQ(bsdf.lobe_count(), 4);  // emission is not a lobe
  EXPECT_TRUE(std::holds_alternative<LambertLobe>(bsdf.lobe(0)));
  EXPECT_EQ(lobe_domain(bsdf.lobe(0)), LobeDomain::Rgb);
  EXPECT_TRUE(std::holds_alternative<GlossyLobe>(bsdf.lobe(1)));
  EXPECT_EQ(lobe_domain(bsdf.lobe(1)), LobeDomain::Grey);
  EXPECT_EQ(lobe_flags(bsdf.lobe(2)), kLobeReflection | kLobeSpecular);
  EXPECT_EQ(lobe_flags(bsdf.lobe(3)), kLobeReflection | kLobeTransmission | kLobeGlossy);  // rough glass
  EXPECT_TRUE(bsdf.has_delta() && bsdf.has_non_delta() && !bsdf.has_spectral());
  // Seen from inside, the glass lobe's relative index inverts.
  SurfacePoint inside = point_facing({0.0f, 0.0f, 1.0f});
  inside.front = false;
  EXPECT_FLOAT_EQ(std::get<DielectricLobe>(bsdf_at(m, inside, none.ctx).lobe(3)).eta, 1.0f / 1.5f);
}

TEST(Bsdf, MixtureSamplingMatchesTheMixturePdf) {
  Inactive none;
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.5f)}});
  m.elements.push_back(GlossyElement{Tint{Rgb(1.0f)}, FresnelModel::Schlick, 1.5f, 0.15f});
  m.elements.push_back(GlassElement{Tint{Rgb(1.0f)}, 1.5f, -1, 0.4f});
  m.finalize();
  for (Vec3 wo : {Vec3(0.3f, 0.0f, 1.0f), Vec3(1.0f, 0.4f, 0.3f)}) {
    const SurfacePoint sp = point_facing(wo);
    const Bsdf bsdf = bsdf_at(m, sp, none.ctx);
    Pcg32 rng(7, 7);
    auto sample = [&](Vec2 u, Vec3& wi) {
      BsdfSample s;
      BsdfValue f;
      if (!bsdf.sample(sp.wo, rng.next_float(), rng.next_float(), u, none.ctx, s, f)) return false;
      // The reported density is the mixture's, and f is the sum over the lobes there.
      BsdfValue g;
      float pdf;
      bsdf.eval(sp.wo, s.wi, none.ctx, g, pdf);
      EXPECT_NEAR(s.pdf, pdf, 2e-3f * std::max(1.0f, pdf));
      EXPECT_NEAR(f.average(), g.average(), 1e-4f * std::max(1.0f, g.average()));
      wi = s.wi;
      return true;
    };
    auto pdf = [&](Vec3 wi) {
      BsdfValue g;
      float p;
      bsdf.eval(sp.wo, wi, none.ctx, g, p);
      return double(p);
    };
    const test::Chi2Result r = test::chi2_direction_test(sample, pdf, 200000, 16, 32, 3);
    EXPECT_GT(r.p_value, 1e-3) << r.statistic;
    EXPECT_NEAR(r.integrated_pdf, r.sampled_fraction, 0.01);
    std::printf("[ chi2 ] diffuse + glossy + rough glass mixture   p = %.3f\n", r.p_value);
  }
}

TEST(Bsdf, LightBelowTheGeometricSurfaceDoesNotLeakThroughReflectionLobes) {
  Inactive none;
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.8f)}});
  m.finalize();
  SurfacePoint sp = point_facing({0.0f, 0.3f, 1.0f});
  sp.ng = normalize(Vec3(0.0f, 0.5f, 1.0f));  // a bumpy shading normal
  const Bsdf bsdf = bsdf_at(m, sp, none.ctx);
  BsdfValue f;
  float pdf;
  bsdf.eval(sp.wo, normalize(Vec3(0.0f, -1.0f, 0.3f)), none.ctx, f, pdf);  // above ns, below ng
  EXPECT_TRUE(f.is_black());
  EXPECT_EQ(pdf, 0.0f);
}

// Cycles 3.4's bump terminator term on diffuse lobes (bump_shadowing.h): a normal bent 30 degrees
// off the smooth one towards +x; light grazing the smooth surface from +x is dimmed though the
// bent normal faces it; light along the bent normal is not dimmed; glossy lobes never are.
TEST(Bsdf, BumpedDiffuseLobesTakeCyclesTerminatorTerm) {
  Inactive none;
  const float t = 0.5235988f;
  const Vec3 smooth(0, 0, 1), bent(std::sin(t), 0.0f, std::cos(t));
  Material m;
  m.elements = {DiffuseElement{Tint{Rgb(0.8f)}}};
  m.finalize();
  SurfacePoint sp = point_facing(Vec3(0.0f, 0.0f, 1.0f));
  sp.ns = bent;
  const Bsdf flat = bsdf_at(m, sp, none.ctx);
  sp.ns_smooth = smooth;
  sp.bumped = true;
  const Bsdf bumped = bsdf_at(m, sp, none.ctx);
  const Vec3 wo = normalize(Vec3(0.0f, 0.2f, 1.0f));
  auto value = [&](const Bsdf& b, Vec3 wi) {
    BsdfValue f;
    float pdf;
    b.eval(wo, wi, none.ctx, f, pdf);
    return f.grey + f.rgb.g;
  };
  // Along the bent normal: g = cos t / (1 * cos t) = 1, undimmed.
  EXPECT_FLOAT_EQ(value(bumped, bent), value(flat, bent));
  // Grazing the smooth surface from -x at 80 degrees: the bent normal sees it at 50 degrees
  // (the unbumped lobe lights it), the term darkens it to Chiang et al.'s cubic of g.
  const Vec3 low = normalize(Vec3(std::sin(1.396f), 0.0f, std::cos(1.396f)));
  const Vec3 grazing(low.x, 0.0f, low.z);
  const float g = dot(smooth, grazing) / (dot(bent, grazing) * dot(smooth, bent));
  ASSERT_GT(g, 0.0f);
  ASSERT_LT(g, 1.0f);
  EXPECT_NEAR(value(bumped, grazing), value(flat, grazing) * (-g * g * g + g * g + g), 1e-6f);
  EXPECT_LT(value(bumped, grazing), 0.6f * value(flat, grazing));
  EXPECT_NEAR(bump_shadowing_term(smooth, bent, Vec3(0, 0, 1)), 1.0f, 1e-6f);  // g = 1 / cos^2 t > 1
  // Glossy lobes keep their value.
  Material gm;
  gm.elements = {GlossyElement{Tint{Rgb(0.8f)}, FresnelModel::None, 1.5f, 0.3f}};
  gm.finalize();
  const Bsdf glossy_bumped = bsdf_at(gm, sp, none.ctx);
  sp.bumped = false;
  EXPECT_FLOAT_EQ(value(glossy_bumped, grazing), value(bsdf_at(gm, sp, none.ctx), grazing));
}


// A BSDF of one diffuse or one GGX lobe skips the visit and the mixture (Bsdf::eval and sample's
// one-lobe path): its values must be the lobe's own, bit for bit, as the mixture code gives them
// (probability 1: f_cos unchanged, pdf = 0 + 1 * the lobe's pdf), at front, grazing and
// below-the-surface directions.
TEST(Bsdf, OneDiffuseOrGgxLobeGivesTheLobesOwnValuesBitForBit) {
  Inactive none;
  Material diffuse, glossy;
  diffuse.elements.push_back(DiffuseElement{Tint{Rgb(0.7f, 0.3f, 0.2f)}});
  glossy.elements.push_back(GlossyElement{Tint{Rgb(0.9f)}, FresnelModel::None, 1.5f, 0.3f});
  diffuse.finalize();
  glossy.finalize();
  const auto bits = test::float_bits;
  const auto same = test::same_bits;
  int checked = 0;
  for (const Material* m : {&diffuse, &glossy}) {
    for (Vec3 wo : {Vec3(0.3f, 0.1f, 1.0f), Vec3(1.0f, -0.4f, 0.2f)}) {
      const SurfacePoint sp = point_facing(wo);
      const Bsdf bsdf = bsdf_at(*m, sp, none.ctx);
      ASSERT_EQ(bsdf.lobe_count(), 1);
      const Vec3 wo_local = bsdf.frame().to_local(sp.wo);
      Pcg32 rng(3, 11);
      for (int i = 0; i < 64; ++i) {
        const Vec2 u{rng.next_float(), rng.next_float()};
        const float uc = rng.next_float();
        // eval towards a cosine-distributed direction, and its mirror image below the surface.
        const float r = std::sqrt(u.x), phi = 6.2831853f * u.y;
        for (float side : {1.0f, -1.0f}) {
          const Vec3 wi = normalize(Vec3(r * std::cos(phi), r * std::sin(phi), side * std::sqrt(std::max(0.0f, 1.0f - u.x))));
          BsdfValue f, expected;
          float pdf = -1.0f, expected_pdf = 0.0f;
          bsdf.eval(sp.wo, wi, none.ctx, f, pdf);
          const Vec3 wi_local = bsdf.frame().to_local(wi);
          std::visit(
              [&](const auto& l) {
                if (wi_local.z > 0.0f && dot(wi, bsdf.ng()) > 0.0f) {
                  l.eval(wo_local, wi_local, none.ctx, expected);
                  expected_pdf += 1.0f * l.pdf(wo_local, wi_local);
                }
              },
              bsdf.lobe(0));
          EXPECT_TRUE(same(f, expected)) << i;
          EXPECT_EQ(bits(pdf), bits(expected_pdf)) << i;
        }
        // sample: the lobe's direction, value and density.
        BsdfSample s;
        BsdfValue f, expected;
        const bool ok = bsdf.sample(sp.wo, rng.next_float(), uc, u, none.ctx, s, f);
        LobeSample ls;
        const bool lobe_ok =
            std::visit([&](const auto& l) { return l.sample(wo_local, uc, u, none.ctx, ls, expected); }, bsdf.lobe(0));
        const Vec3 wi = bsdf.frame().to_world(ls.wi);
        ASSERT_EQ(ok, lobe_ok && ls.pdf > 0.0f && dot(wi, bsdf.ng()) > 0.0f) << i;
        if (!ok) continue;
        EXPECT_EQ(bits(s.wi.x), bits(wi.x));
        EXPECT_EQ(bits(s.wi.y), bits(wi.y));
        EXPECT_EQ(bits(s.wi.z), bits(wi.z));
        EXPECT_EQ(bits(s.pdf), bits(1.0f * ls.pdf));
        EXPECT_EQ(s.flags, ls.flags);
        EXPECT_TRUE(same(f, expected)) << i;
        // The path loop draws no lobe or component number for such a BSDF: the sample is the same without.
        ASSERT_TRUE(bsdf.samples_one_event());
        BsdfSample s0;
        BsdfValue f0;
        ASSERT_TRUE(bsdf.sample(sp.wo, 0.0f, 0.0f, u, none.ctx, s0, f0));
        EXPECT_TRUE(bits(s0.wi.x) == bits(s.wi.x) && bits(s0.wi.y) == bits(s.wi.y) && bits(s0.wi.z) == bits(s.wi.z) &&
                    bits(s0.pdf) == bits(s.pdf) && same(f0, f));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 200);
  // Glass picks reflection or refraction with u_component, and a mixture picks its lobe with u_lobe.
  Material glass, mixture;
  glass.elements.push_back(GlassElement{Tint{Rgb(1.0f)}, 1.5f, -1, 0.0f});
  mixture.elements = {diffuse.elements[0], glossy.elements[0]};
  glass.finalize();
  mixture.finalize();
  EXPECT_FALSE(bsdf_at(glass, point_facing({0.0f, 0.0f, 1.0f}), none.ctx).samples_one_event());
  EXPECT_FALSE(bsdf_at(mixture, point_facing({0.0f, 0.0f, 1.0f}), none.ctx).samples_one_event());
}


// A material whose lobes are the same at every hit (has_constant_lobes) gets them copied from a
// set made once (the path loop's per-material cache) instead of bsdf_at per hit: the Bsdf must
// be bsdf_at's, bit for bit, in every value the integrators read (eval's f and pdf, sample's
// direction, value, density, flags and cosine_reflection, the type facts), at tilted, bumped and
// back-facing shading points; and every material whose lobes depend on the point or the sample
// must be refused.
TEST(Bsdf, ConstantLobesGiveBsdfAtsBsdfBitForBit) {
  Inactive none;
  const auto bits = test::float_bits;
  const auto same = test::same_bits;
  auto same_vec = [&](Vec3 a, Vec3 b) { return bits(a.x) == bits(b.x) && bits(a.y) == bits(b.y) && bits(a.z) == bits(b.z); };
  Material diffuse, mixture, mirror_diffuse, glossy;
  diffuse.elements = {DiffuseElement{Tint{Rgb(0.65f, 0.05f, 0.05f)}}};
  mixture.elements = {DiffuseElement{Tint{Rgb(0.5f, 0.6f, 0.2f)}, DiffuseModel::PrincipledBurley, 0.4f},
                      SheenElement{Tint{Rgb(0.2f)}},
                      GlossyElement{Tint{Rgb(1.0f)}, FresnelModel::Dielectric, 1.45f, 0.1f},
                      ClearcoatElement{Tint{Rgb(0.04f)}, 0.01f, 0.5f},
                      TranslucentElement{Tint{Rgb(0.3f, 0.2f, 0.1f)}}};
  mirror_diffuse.elements = {MirrorElement{Tint{Rgb(0.9f, 0.8f, 0.5f)}, FresnelModel::Schlick, 1.5f},
                             DiffuseElement{Tint{Rgb(0.3f)}}, EmissionElement{Tint{Rgb(1.0f)}}};
  glossy.elements = {GlossyElement{Tint{Rgb(0.9f)}, FresnelModel::None, 1.5f, 0.09f}};
  int checked = 0;
  for (Material* m : {&diffuse, &mixture, &mirror_diffuse, &glossy}) {
    m->finalize();
    ASSERT_TRUE(has_constant_lobes(*m));
    const Bsdf lobes = constant_lobes(*m, none.ctx);
    for (int variant = 0; variant < 4; ++variant) {
      SurfacePoint sp = point_facing(variant == 2 ? Vec3(-0.7f, 0.2f, 0.3f) : Vec3(0.3f, 0.1f, 1.0f));
      if (variant >= 1) sp.ns = normalize(Vec3(0.3f, -0.2f, 1.0f));  // a smooth-shading tilt
      if (variant == 3) {
        sp.ns_smooth = Vec3(0.0f, 0.0f, 1.0f);  // a bump map's bent normal
        sp.bumped = true;
        sp.front = false;
      }
      const Bsdf expected = bsdf_at(*m, sp, none.ctx);
      const Bsdf copied = bsdf_from_constant_lobes(lobes, sp, none.ctx);
      ASSERT_EQ(copied.lobe_count(), expected.lobe_count());
      EXPECT_EQ(copied.has_delta(), expected.has_delta());
      EXPECT_EQ(copied.has_non_delta(), expected.has_non_delta());
      EXPECT_EQ(copied.has_spectral(), expected.has_spectral());
      EXPECT_EQ(copied.samples_one_event(), expected.samples_one_event());
      Pcg32 rng(5, 17);
      for (int i = 0; i < 64; ++i) {
        const Vec2 u{rng.next_float(), rng.next_float()};
        const float u_lobe = rng.next_float(), u_component = rng.next_float();
        const float r = std::sqrt(u.x), phi = 6.2831853f * u.y;
        const Vec3 wi = normalize(Vec3(r * std::cos(phi), r * std::sin(phi), (i % 3 == 0 ? -1.0f : 1.0f) * std::sqrt(1.0f - u.x)));
        BsdfValue fa, fb;
        float pa = -1.0f, pb = -2.0f;
        copied.eval(sp.wo, wi, none.ctx, fa, pa);
        expected.eval(sp.wo, wi, none.ctx, fb, pb);
        EXPECT_TRUE(same(fa, fb)) << i;
        EXPECT_EQ(bits(pa), bits(pb)) << i;
        BsdfSample sa, sb;
        BsdfValue ga, gb;
        const bool oka = copied.sample(sp.wo, u_lobe, u_component, u, none.ctx, sa, ga);
        const bool okb = expected.sample(sp.wo, u_lobe, u_component, u, none.ctx, sb, gb);
        ASSERT_EQ(oka, okb) << i;
        EXPECT_EQ(sa.cosine_reflection, sb.cosine_reflection) << i;
        if (!okb) continue;
        EXPECT_TRUE(same_vec(sa.wi, sb.wi) && bits(sa.pdf) == bits(sb.pdf) && sa.flags == sb.flags && same(ga, gb)) << i;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 600);
  // cosine_reflection (the AO pass shares such a ray) for each lobe type, noted when it is added:
  // diffuse-type reflection lobes (Lambert, Burley's diffuse, sheen) only.
  auto cosine = [&](Element e) {
    Material m;
    m.elements = {e};
    m.finalize();
    const SurfacePoint sp = point_facing({0.2f, 0.1f, 1.0f});
    BsdfSample s;
    BsdfValue f;
    bsdf_at(m, sp, none.ctx).sample(sp.wo, 0.5f, 0.5f, {0.3f, 0.6f}, none.ctx, s, f);
    return s.cosine_reflection;
  };
  EXPECT_TRUE(cosine(DiffuseElement{Tint{Rgb(0.5f)}}));
  EXPECT_TRUE(cosine(DiffuseElement{Tint{Rgb(0.5f)}, DiffuseModel::PrincipledBurley, 0.5f}));
  EXPECT_TRUE(cosine(SheenElement{Tint{Rgb(0.5f)}}));
  EXPECT_FALSE(cosine(GlossyElement{Tint{Rgb(0.9f)}}));
  EXPECT_FALSE(cosine(TranslucentElement{Tint{Rgb(0.5f)}}));
  EXPECT_FALSE(cosine(ClearcoatElement{Tint{Rgb(0.04f)}}));
  // Lobes that depend on the hit or the camera sample: refused.
  auto constant = [](Element e, bool program = false) {
    Material m;
    m.elements = {DiffuseElement{Tint{Rgb(0.5f)}}, e};
    if (program) m.program = std::make_shared<MaterialProgram>();
    m.finalize();
    return has_constant_lobes(m);
  };
  Tint spectral{Rgb(0.5f)};
  spectral.spectrum = 0;
  Tint per_hit{Rgb(0.5f, 0.2f, 0.1f)};
  per_hit.per_hit = PerHitUpsampling::Reflectance;
  ClearcoatElement tilted_coat{Tint{Rgb(0.04f)}};
  tilted_coat.has_normal = true;
  tilted_coat.normal = Vec3(0.1f, 0.0f, 1.0f);
  GlossyElement anisotropic{Tint{Rgb(0.9f)}};
  anisotropic.anisotropy = 0.5f;
  anisotropic.has_tangent = true;
  anisotropic.tangent = Vec3(1.0f, 0.0f, 0.0f);
  EXPECT_TRUE(constant(EmissionElement{Tint{Rgb(1.0f)}}));
  EXPECT_FALSE(constant(GlassElement{Tint{Rgb(1.0f)}, 1.5f, -1, 0.0f}));  // its index flips with the side
  EXPECT_FALSE(constant(DiffuseElement{spectral}));
  EXPECT_FALSE(constant(SheenElement{per_hit}));
  EXPECT_FALSE(constant(tilted_coat));
  EXPECT_FALSE(constant(anisotropic));
  EXPECT_TRUE(constant(GlossyElement{Tint{Rgb(0.9f)}}));
  EXPECT_FALSE(constant(MirrorElement{Tint{Rgb(0.9f)}}, /*program=*/true));
}

}  // namespace
}  // namespace morpho
