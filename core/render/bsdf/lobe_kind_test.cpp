// The light passes' split of a BSDF by lobe kind (lobe_kind.h): sampled and evaluated values
// split into Diffuse / Glossy / Transmission sum to the whole, each event lands in its kind, and
// the colours are the lobes' weights.
#include "render/bsdf/lobe_kind.h"

#include <gtest/gtest.h>

#include "optics/fresnel.h"
#include "render/sampling.h"
#include "render/bsdf/bsdf_at.h"
#include "render/bsdf/bsdf_test_util.h"
#include "render/bsdf/clearcoat.h"

namespace morpho {
namespace {

using test::Inactive;
using test::point_facing;

Material mixture() {
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.6f, 0.3f, 0.2f)}});
  m.elements.push_back(GlossyElement{Tint{Rgb(0.8f, 0.8f, 0.9f)}, FresnelModel::None, 1.5f, 0.2f});
  m.elements.push_back(GlassElement{Tint{Rgb(0.9f, 1.0f, 0.8f)}, 1.5f, -1, 0.3f});
  m.finalize();
  return m;
}

Rgb total(const BsdfValue& v) { return v.rgb + Rgb(v.grey); }

TEST(LobeKind, EventsAreClassifiedAsCycles) {
  EXPECT_EQ(lobe_kind(kLobeReflection | kLobeDiffuse), LobeKind::Diffuse);
  EXPECT_EQ(lobe_kind(kLobeReflection | kLobeGlossy), LobeKind::Glossy);
  EXPECT_EQ(lobe_kind(kLobeReflection | kLobeSpecular), LobeKind::Glossy);  // a mirror is glossy
  EXPECT_EQ(lobe_kind(kLobeTransmission | kLobeSpecular), LobeKind::Transmission);
  EXPECT_EQ(lobe_kind(kLobeReflection | kLobeTransmission | kLobeGlossy, false), LobeKind::Glossy);
  EXPECT_EQ(lobe_kind(kLobeReflection | kLobeTransmission | kLobeGlossy, true), LobeKind::Transmission);
}

TEST(LobeKind, SplitValuesSumToTheBsdfAndLieInTheirKind) {
  Inactive none;
  const Material m = mixture();
  const SurfacePoint sp = point_facing({0.3f, 0.1f, 1.0f});
  const Bsdf bsdf = bsdf_at(m, sp, none.ctx);
  Pcg32 rng(3, 5);
  int reflected = 0, transmitted = 0;
  for (int i = 0; i < 2000; ++i) {
    BsdfSample s;
    BsdfValue f, by_kind[kLobeKindCount];
    if (!bsdf.sample(sp.wo, rng.next_float(), rng.next_float(), {rng.next_float(), rng.next_float()}, none.ctx, s, f, by_kind)) {
      continue;
    }
    const Rgb sum = total(by_kind[0]) + total(by_kind[1]) + total(by_kind[2]);
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(sum[c], total(f)[c], 1e-5f * std::max(1.0f, total(f)[c]));
    if (dot(s.wi, sp.ng) > 0.0f) {
      ++reflected;
      EXPECT_TRUE(total(by_kind[int(LobeKind::Transmission)]).is_black());
    } else {
      ++transmitted;
      EXPECT_TRUE(total(by_kind[int(LobeKind::Diffuse)]).is_black() && total(by_kind[int(LobeKind::Glossy)]).is_black());
    }
    // eval's split agrees with sample's.
    BsdfValue g, g_kind[kLobeKindCount];
    float pdf;
    bsdf.eval(sp.wo, s.wi, none.ctx, g, pdf, g_kind);
    for (int k = 0; k < kLobeKindCount; ++k) {
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(total(g_kind[k])[c], total(by_kind[k])[c], 2e-4f * std::max(1.0f, total(g)[c]));
    }
  }
  EXPECT_GT(reflected, 500);
  EXPECT_GT(transmitted, 100);
}

TEST(LobeKind, ColorsAreTheLobesWeights) {
  Inactive none;
  const Material m = mixture();
  const Vec3 wo = normalize(Vec3(0.0f, 0.6f, 0.8f));
  const Bsdf bsdf = bsdf_at(m, point_facing(wo), none.ctx);
  BsdfValue colors[kLobeKindCount];
  const Vec3 local = bsdf.frame().to_local(wo);
  for (int i = 0; i < bsdf.lobe_count(); ++i) add_lobe_colors(bsdf.lobe(i), local, none.ctx, colors);
  const float fr = fresnel_dielectric(0.8f, 1.5f);
  const Rgb diffuse = total(colors[0]), glossy = total(colors[1]), transmission = total(colors[2]);
  EXPECT_NEAR(diffuse.r, 0.6f, 1e-6f);
  EXPECT_NEAR(diffuse.b, 0.2f, 1e-6f);
  EXPECT_NEAR(glossy.b, 0.9f + fr, 1e-5f);              // the glossy tint + the glass's reflection
  EXPECT_NEAR(transmission.g, 1.0f - fr, 1e-5f);        // the glass's tint times 1 - F
  EXPECT_NEAR(transmission.b, 0.8f * (1.0f - fr), 1e-5f);
}

// Cycles 3.4's Glossy Color of a clearcoat is its closure weight, the Principled node's mix
// weight, whatever the Clearcoat, at every view angle and whatever the Clearcoat Normal (measured
// in Blender 3.4: 1.0 everywhere for Clearcoat 0.2, 0.5 and 1; tests/blender/
// test_blender_clearcoat_passes.py): the 0.25 * Clearcoat and the Fresnel are in its evaluation,
// which reflects closure weight x coat. A Clearcoat at Cycles' cutoff makes no closure: no colour.
TEST(LobeKind, ClearcoatColorIsItsClosureWeightAtEveryAngleAndCoatNormal) {
  Inactive none;
  const float clearcoat = 0.7f, mix_weight = 0.6f;
  for (bool tilted : {false, true}) {
    for (float z : {1.0f, 0.5f, 0.1f}) {
      Material m;
      ClearcoatElement coat{Tint{Rgb(1.0f), -1, mix_weight}, 0.04f, kClearcoatWeightScale * clearcoat};
      const Vec3 wo = normalize(Vec3(std::sqrt(1.0f - z * z), 0.0f, z));
      if (tilted) {
        coat.normal = normalize(Vec3(0.5f, 0.2f, 1.0f));
        coat.has_normal = true;
      }
      m.elements.push_back(coat);
      m.finalize();
      const Bsdf bsdf = bsdf_at(m, point_facing({0.0f, 0.0f, 1.0f}), none.ctx);
      BsdfValue colors[kLobeKindCount];
      for (int i = 0; i < bsdf.lobe_count(); ++i) add_lobe_colors(bsdf.lobe(i), bsdf.frame().to_local(wo), none.ctx, colors);
      EXPECT_NEAR(total(colors[int(LobeKind::Glossy)]).g, mix_weight, 1e-6f) << "tilted " << tilted << ", cos " << z;
      EXPECT_TRUE(total(colors[int(LobeKind::Diffuse)]).is_black());
      // What the lobe reflects: closure weight x 0.25 Clearcoat.
      EXPECT_FLOAT_EQ(std::get<ClearcoatLobe>(bsdf.lobe(0)).weight.scale, mix_weight * kClearcoatWeightScale * clearcoat);
    }
  }
  Material none_coat;
  none_coat.elements.push_back(ClearcoatElement{Tint{Rgb(1.0f), -1, mix_weight}, 0.04f, kClearcoatWeightScale * kClearcoatCutoff});
  none_coat.finalize();
  const Bsdf bsdf = bsdf_at(none_coat, point_facing({0.0f, 0.0f, 1.0f}), none.ctx);
  BsdfValue colors[kLobeKindCount];
  add_lobe_colors(bsdf.lobe(0), Vec3(0, 0, 1), none.ctx, colors);
  EXPECT_TRUE(total(colors[int(LobeKind::Glossy)]).is_black());
}

// Cycles 3.4's Glossy Color of the Principled specular is its closure weight (grey), not its
// Fresnel-blended cspec0: measured in Blender 3.4, GlossCol 1.0 for Specular 0.5 on a blue base
// (tests/blender/test_blender_clearcoat_passes.py's specular case).
TEST(LobeKind, PrincipledSpecularColorIsItsWeightAtEveryAngle) {
  Inactive none;
  const float weight = 0.6f;
  for (float z : {1.0f, 0.5f, 0.1f}) {
    Material m;
    m.elements.push_back(GlossyElement{Tint{Rgb(0.02f, 0.05f, 0.08f), -1, weight}, FresnelModel::PrincipledV1,
                                       1.45f, 0.09f});
    m.finalize();
    const Vec3 wo = normalize(Vec3(std::sqrt(1.0f - z * z), 0.0f, z));
    const Bsdf bsdf = bsdf_at(m, point_facing({0.0f, 0.0f, 1.0f}), none.ctx);
    BsdfValue colors[kLobeKindCount];
    for (int i = 0; i < bsdf.lobe_count(); ++i) add_lobe_colors(bsdf.lobe(i), bsdf.frame().to_local(wo), none.ctx, colors);
    const Rgb glossy = total(colors[int(LobeKind::Glossy)]);
    EXPECT_NEAR(glossy.r, weight, 1e-6f) << "cos " << z;
    EXPECT_NEAR(glossy.b, weight, 1e-6f) << "cos " << z;
  }
}

}  // namespace
}  // namespace morpho
