#include "render/integrators/primary_lobes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/sampling.h"
#include "render/bsdf/bsdf_at.h"
#include "render/bsdf/bsdf_test_util.h"

namespace morpho {
namespace {

using test::Inactive;
using test::point_facing;

bool same_bits(Rgb a, Rgb b) {
  return test::float_bits(a.r) == test::float_bits(b.r) && test::float_bits(a.g) == test::float_bits(b.g) &&
         test::float_bits(a.b) == test::float_bits(b.b);
}

// The camera hit's kinds and Color values made once per constant material must be what every
// camera hit computes (add_primary's per-hit path): bit for bit at any view direction, tilt, bump
// or back face. The view-dependent lobes (a Fresnel term, a film) are refused, and they must be:
// their colour changes with the angle.
TEST(PrimaryLobes, FixedColoursAreEveryCameraHitsColoursBitForBit) {
  Inactive none;
  Material diffuse, mixture, glossy, principled, schlick_mirror, dielectric_glossy;
  diffuse.elements = {DiffuseElement{Tint{Rgb(0.65f, 0.05f, 0.05f)}}};
  mixture.elements = {DiffuseElement{Tint{Rgb(0.5f, 0.6f, 0.2f)}, DiffuseModel::PrincipledBurley, 0.4f},
                      SheenElement{Tint{Rgb(0.2f)}}, ClearcoatElement{Tint{Rgb(0.04f)}, 0.01f, 0.5f},
                      TranslucentElement{Tint{Rgb(0.3f, 0.2f, 0.1f)}}};
  glossy.elements = {GlossyElement{Tint{Rgb(0.9f, 0.7f, 0.4f)}, FresnelModel::None, 1.5f, 0.09f}};
  principled.elements = {DiffuseElement{Tint{Rgb(0.3f, 0.4f, 0.5f)}},
                         GlossyElement{Tint{Rgb(0.5f)}, FresnelModel::PrincipledV1, 1.45f, 0.2f}};
  schlick_mirror.elements = {MirrorElement{Tint{Rgb(0.9f, 0.8f, 0.5f)}, FresnelModel::Schlick, 1.5f},
                             DiffuseElement{Tint{Rgb(0.3f)}}};
  dielectric_glossy.elements = {DiffuseElement{Tint{Rgb(0.2f)}}, GlossyElement{Tint{Rgb(1.0f)}, FresnelModel::Dielectric, 1.5f, 0.1f}};
  int fixed = 0, checked = 0;
  for (Material* m : {&diffuse, &mixture, &glossy, &principled, &schlick_mirror, &dielectric_glossy}) {
    m->finalize();
    ASSERT_TRUE(has_constant_lobes(*m));
    const Bsdf lobes = constant_lobes(*m, none.ctx);
    const PrimaryLobes once = primary_lobes(lobes, none.ctx, none.sample);
    const bool view_dependent = m == &schlick_mirror || m == &dielectric_glossy;
    EXPECT_EQ(once.fixed_colors, !view_dependent);
    fixed += once.fixed_colors;
    Pcg32 rng(3, 11);
    Rgb first[kLobeKindCount];
    bool varies = false;
    for (int i = 0; i < 48; ++i) {
      const float r = std::sqrt(rng.next_float()), phi = 6.2831853f * rng.next_float();
      SurfacePoint sp = point_facing(Vec3(r * std::cos(phi), r * std::sin(phi), 0.05f + std::sqrt(1.0f - r * r)));
      if (i % 3 >= 1) sp.ns = normalize(Vec3(0.3f, -0.2f, 1.0f));  // a smooth-shading tilt
      if (i % 3 == 2) {
        sp.ns_smooth = Vec3(0.0f, 0.0f, 1.0f);  // a bump map's bent normal
        sp.bumped = true;
        sp.front = false;
      }
      const Bsdf hit = bsdf_from_constant_lobes(lobes, sp, none.ctx);
      const PrimaryLobes kinds = primary_kinds(hit);
      EXPECT_EQ(kinds.kinds, once.kinds);
      EXPECT_EQ(kinds.single_kind, once.single_kind);
      Rgb colors[kLobeKindCount];
      primary_colors(hit, sp.wo, none.ctx, none.sample, (1u << kLobeKindCount) - 1u, colors);
      for (int k = 0; k < kLobeKindCount; ++k) {
        if (once.fixed_colors) {
          EXPECT_TRUE(same_bits(colors[k], once.colors[k])) << i << " kind " << k;
        }
        if (i == 0) first[k] = colors[k];
        varies = varies || !same_bits(colors[k], first[k]);
      }
      ++checked;
    }
    EXPECT_EQ(varies, view_dependent);  // a refused material's colour does change with the angle
  }
  EXPECT_EQ(fixed, 4);
  EXPECT_EQ(checked, 6 * 48);
}

}  // namespace
}  // namespace morpho
