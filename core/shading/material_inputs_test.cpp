// Per-hit material inputs: bindings that fold to constants are applied once; varying ones are
// evaluated per hit from the authored element (never from the last hit's values), clamped as the
// element needs; a bound normal is turned back above the surface as Cycles' closures do.
#include "shading/material_inputs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

#include "base/error.h"
#include "shading/program_builder_test_util.h"

namespace morpho {
namespace {

// A program whose slot `position` holds the shading point and `half` a constant 0.5.
struct PositionProgram {
  TestProgram p;
  int32_t position = p.slot(3), half = p.constant({0.5f}), x = p.slot(1), y = p.slot(1), z = p.slot(1);
  PositionProgram() {
    p.emit("geometry", {0, position});
    p.emit("separate_xyz", {position, x, y, z});
  }
  std::shared_ptr<const ShaderProgram> build() const { return std::make_shared<ShaderProgram>(p.build()); }
};

ShaderGlobals at(Vec3 p) {
  ShaderGlobals ctx;
  ctx.p = p;
  ctx.n = ctx.ng = ctx.incoming = Vec3(0, 0, 1);
  return ctx;
}

TEST(MaterialInputs, VaryingBindingsAreEvaluatedPerHit) {
  PositionProgram prog;
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.8f), -1, 0.7f}});
  m.elements.push_back(GlossyElement{Tint{Rgb(1.0f)}, FresnelModel::None, 1.5f, 0.25f});
  m.elements.push_back(EmissionElement{Tint{Rgb(1.0f), -1, 2.0f}});
  MaterialProgram inputs;
  inputs.program = prog.build();
  inputs.bindings = {{0, BoundField::Color, prog.position}, {0, BoundField::Weight, prog.x},
                     {1, BoundField::Roughness, prog.y}, {2, BoundField::Color, prog.position}};
  attach_material_program(m, inputs);
  ASSERT_TRUE(m.program);
  ShadingScratch scratch;
  for (int hit = 0; hit < 2; ++hit) {  // the second hit starts from the authored values again
    const ShadingInputs in = evaluate_material_inputs(m, at(Vec3(0.5f, 0.3f, -0.2f)), scratch);
    const auto& d = std::get<DiffuseElement>(in.material->elements[0]);
    EXPECT_FLOAT_EQ(d.albedo.rgb.r, 0.5f);
    EXPECT_FLOAT_EQ(d.albedo.rgb.b, 0.0f);       // a reflectance stays >= 0
    EXPECT_FLOAT_EQ(d.albedo.scale, 0.7f * 0.5f);  // authored weight times the per-hit one
    EXPECT_FLOAT_EQ(std::get<GlossyElement>(in.material->elements[1]).alpha, 0.3f * 0.3f);
    EXPECT_FLOAT_EQ(in.material->emission_rgb.b, -0.2f * 2.0f);  // emission may go negative, as in Cycles
  }
  const ShadingInputs smooth = evaluate_material_inputs(m, at(Vec3(0.5f, 0.0f, 0.0f)), scratch);
  EXPECT_FLOAT_EQ(std::get<GlossyElement>(smooth.material->elements[1]).alpha, kMinGlossyAlpha);  // stays a lobe
}

// A binding that changes nothing finalize() derives (a diffuse colour) leaves the per-hit copy
// the material's derived fields (MaterialProgram::refinalize false): each must be what
// finalize() of that copy gives, even where the scratch's material held another material's.
TEST(MaterialInputs, APerHitCopyThatIsNotFinalizedAgainHasTheMaterialsDerivedFields) {
  PositionProgram prog;
  Material other;  // fills the scratch's derived fields with other values first
  other.elements.push_back(MirrorElement{});
  other.elements.push_back(EmissionElement{Tint{Rgb(1.0f)}});
  MaterialProgram other_inputs;
  other_inputs.program = prog.build();
  other_inputs.bindings = {{1, BoundField::Color, prog.position}};
  attach_material_program(other, other_inputs);
  ASSERT_TRUE(other.program && other.program->refinalize);

  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.8f)}});
  m.elements.push_back(GlossyElement{Tint{Rgb(1.0f)}, FresnelModel::None, 1.5f, 0.09f});
  m.elements.push_back(EmissionElement{Tint{Rgb(0.5f, 1.0f, 2.0f), -1, 3.0f}});
  m.elements.push_back(TransparentElement{Tint{Rgb(0.25f)}});
  m.elements.push_back(FilmElement{0, 0.2f});  // rough: a lobe, not a delta
  MaterialProgram inputs;
  inputs.program = prog.build();
  inputs.bindings = {{0, BoundField::Color, prog.position}};
  attach_material_program(m, inputs);
  ASSERT_TRUE(m.program);
  ASSERT_FALSE(m.program->refinalize);

  ShadingScratch scratch;
  evaluate_material_inputs(other, at(Vec3(0.1f, 0.2f, 0.3f)), scratch);
  const ShadingInputs in = evaluate_material_inputs(m, at(Vec3(0.5f, 0.3f, 0.2f)), scratch);
  ASSERT_NE(in.material, &m);
  EXPECT_FLOAT_EQ(std::get<DiffuseElement>(in.material->elements[0]).albedo.rgb.r, 0.5f);  // per hit
  Material expected = *in.material;
  expected.finalize();
  const auto same = [](Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; };
  EXPECT_TRUE(same(in.material->emission_rgb, expected.emission_rgb));
  EXPECT_TRUE(same(in.material->emission_spectral.rgb, expected.emission_spectral.rgb));
  EXPECT_EQ(in.material->emission_spectral.scale, expected.emission_spectral.scale);
  EXPECT_EQ(in.material->emission_spectral.spectrum, expected.emission_spectral.spectrum);
  EXPECT_TRUE(same(in.material->transparency, expected.transparency));
  EXPECT_EQ(in.material->has_delta, expected.has_delta);
  EXPECT_EQ(in.material->has_lobes, expected.has_lobes);
  EXPECT_EQ(in.material->has_spectral, expected.has_spectral);
  EXPECT_EQ(in.material->glossy_alpha, expected.glossy_alpha);
  // The values themselves (not two wrong ones agreeing): from the authored elements.
  EXPECT_TRUE(in.material->has_lobes && in.material->has_spectral && !in.material->has_delta);
  EXPECT_FLOAT_EQ(in.material->emission_rgb.b, 6.0f);
  EXPECT_FLOAT_EQ(in.material->transparency.g, 0.25f);
  EXPECT_FLOAT_EQ(in.material->glossy_alpha, 0.09f);
}

// A scratch keeps a material's per-hit copy from hit to hit (PerHitMaterial) and writes only its
// bound fields: at every hit each bound field must be that hit's value (not the last hit's), a
// field bound to a constant (folded into the material when attached) and an unbound field the
// material's, also with another material shaded in the same scratch in between; elements changed
// under a new stamp are taken up.
TEST(MaterialInputs, AKeptPerHitCopyWritesEveryBoundFieldAtEveryHit) {
  PositionProgram prog;
  Material m;
  m.id = 0;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.8f), -1, 0.7f}});
  m.elements.push_back(GlossyElement{Tint{Rgb(0.2f, 0.3f, 0.4f)}, FresnelModel::None, 1.5f, 0.25f});
  MaterialProgram inputs;
  inputs.program = prog.build();
  inputs.bindings = {{0, BoundField::Color, prog.position}, {1, BoundField::Roughness, prog.x},
                     {0, BoundField::Weight, prog.half}};  // the weight folds: 0.7 x 0.5
  attach_material_program(m, inputs);
  ASSERT_TRUE(m.program && m.program->bindings.size() == 2u);
  Material other;
  other.id = 1;
  other.elements.push_back(DiffuseElement{Tint{Rgb(0.1f)}});
  MaterialProgram other_inputs;
  other_inputs.program = prog.build();
  other_inputs.bindings = {{0, BoundField::Color, prog.position}};
  attach_material_program(other, other_inputs);

  ShadingScratch scratch;
  const Material* kept = nullptr;
  for (const Vec3 p : {Vec3(0.5f, 0.3f, 0.2f), Vec3(0.1f, 0.9f, 0.6f), Vec3(0.7f, 0.0f, 0.4f)}) {
    const ShadingInputs in = evaluate_material_inputs(m, at(p), scratch);
    if (kept == nullptr) kept = in.material;
    ASSERT_EQ(in.material, kept);  // the same copy: the case under test
    const auto& d = std::get<DiffuseElement>(in.material->elements[0]);
    EXPECT_EQ(d.albedo.rgb.r, p.x);  // this hit's texture value
    EXPECT_EQ(d.albedo.rgb.g, p.y);
    EXPECT_EQ(d.albedo.rgb.b, p.z);
    EXPECT_EQ(d.albedo.scale, 0.7f * 0.5f);  // bound to a constant: folded
    const auto& g = std::get<GlossyElement>(in.material->elements[1]);
    EXPECT_EQ(g.alpha, std::max(p.x * p.x, kMinGlossyAlpha));
    EXPECT_EQ(in.material->glossy_alpha, g.alpha);  // refinalized from this hit's roughness
    EXPECT_EQ(g.tint.rgb.r, 0.2f);  // unbound: the material's
    EXPECT_EQ(g.tint.rgb.b, 0.4f);
    EXPECT_EQ(g.ior, 1.5f);
    const ShadingInputs between = evaluate_material_inputs(other, at(Vec3(0.9f)), scratch);
    EXPECT_EQ(std::get<DiffuseElement>(between.material->elements[0]).albedo.rgb.g, 0.9f);
  }
  std::get<GlossyElement>(m.elements[1]).tint.rgb = Rgb(1.0f);
  m.shading_stamp = new_shading_stamp();
  const ShadingInputs in = evaluate_material_inputs(m, at(Vec3(0.5f)), scratch);
  EXPECT_EQ(std::get<GlossyElement>(in.material->elements[1]).tint.rgb.g, 1.0f);
  EXPECT_EQ(std::get<DiffuseElement>(in.material->elements[0]).albedo.rgb.g, 0.5f);
}

TEST(MaterialInputs, ConstantBindingsFoldIntoTheMaterial) {
  PositionProgram prog;
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.8f)}});
  MaterialProgram inputs;
  inputs.program = prog.build();
  inputs.bindings = {{0, BoundField::Weight, prog.half}};
  attach_material_program(m, inputs);
  EXPECT_FALSE(m.program);  // nothing varies: no per-hit cost
  EXPECT_FLOAT_EQ(std::get<DiffuseElement>(m.elements[0]).albedo.scale, 0.5f);
  ShadingScratch scratch;
  EXPECT_EQ(evaluate_material_inputs(m, at(Vec3()), scratch).material, &m);
}

TEST(MaterialInputs, BoundNormalsAreKeptAboveTheSurface) {
  TestProgram p;
  const int32_t normal = p.slot(3);
  p.emit("geometry", {0, normal});  // the position as a "normal", to steer it from the test
  Material m;
  m.elements.push_back(DiffuseElement{});
  MaterialProgram inputs;
  inputs.program = std::make_shared<ShaderProgram>(p.build());
  inputs.normal_slot = normal;
  attach_material_program(m, inputs);
  ShadingScratch scratch;
  ShaderGlobals ctx = at(Vec3(0.0f, 0.5f, 1.0f));
  ShadingInputs in = evaluate_material_inputs(m, ctx, scratch);
  ASSERT_TRUE(in.has_normal);
  EXPECT_NEAR(length(in.normal), 1.0f, 1e-5f);
  EXPECT_NEAR(in.normal.y, 0.5f / std::sqrt(1.25f), 1e-5f);  // reflects above the surface: as given
  ctx.p = Vec3(0.0f, 1.0f, -0.2f);  // below the surface: tilted back towards Ng
  in = evaluate_material_inputs(m, ctx, scratch);
  const Vec3 r = in.normal * (2.0f * dot(in.normal, ctx.incoming)) - ctx.incoming;
  EXPECT_GE(dot(r, ctx.ng), 0.0f);
}

TEST(MaterialInputs, BindingsThatDoNotFitAreRejected) {
  PositionProgram prog;
  Material m;
  m.name = "Leaf";
  m.elements.push_back(DiffuseElement{});
  MaterialProgram outside;
  outside.program = prog.build();
  outside.bindings = {{3, BoundField::Color, prog.position}};
  EXPECT_THROW(attach_material_program(m, outside), InputError);
  MaterialProgram roughness;
  roughness.program = prog.build();
  roughness.bindings = {{0, BoundField::Roughness, prog.x}};  // a diffuse element has none
  EXPECT_THROW(attach_material_program(m, roughness), InputError);
  MaterialProgram slot;
  slot.program = prog.build();
  slot.bindings = {{0, BoundField::Color, 1000}};
  EXPECT_THROW(attach_material_program(m, slot), InputError);
}

// Every bound field, written through its target (BoundTarget: resolved once per per-hit copy),
// takes the clamp its field documents (BoundField) at every hit, for values in and far out of
// range, infinite and NaN: colours finite (reflectances also >= 0), a weight the authored scale
// times a finite factor >= 0, a roughness clamped to [0, 1] (a GGX alpha its square, at least
// kMinGlossyAlpha), a thickness scale in [0, 1e3], an anisotropy in [0, 1], an IOR in
// [1e-5, 1e3], a coat >= 0, a rotation finite.
TEST(MaterialInputs, EveryBoundFieldTakesItsClampAtEveryHit) {
  PositionProgram prog;
  Material m;
  m.elements.push_back(DiffuseElement{Tint{Rgb(0.8f), -1, 0.7f}, DiffuseModel::PrincipledBurley, 0.5f});
  m.elements.push_back(GlossyElement{Tint{Rgb(1.0f)}, FresnelModel::None, 1.5f, 0.25f});
  m.elements.push_back(EmissionElement{Tint{Rgb(1.0f), -1, 2.0f}});
  m.elements.push_back(FilmElement{0, 0.2f});
  m.elements.push_back(ClearcoatElement{});
  MaterialProgram inputs;
  inputs.program = prog.build();
  inputs.bindings = {{0, BoundField::Color, prog.position},  {0, BoundField::Weight, prog.x},
                     {0, BoundField::Roughness, prog.y},     {1, BoundField::Roughness, prog.x},
                     {1, BoundField::Anisotropy, prog.y},    {1, BoundField::Ior, prog.z},
                     {1, BoundField::Rotation, prog.x},      {1, BoundField::Color, prog.position},
                     {2, BoundField::Color, prog.position},  {3, BoundField::ThicknessScale, prog.y},
                     {3, BoundField::Roughness, prog.z},     {4, BoundField::Clearcoat, prog.z}};
  attach_material_program(m, inputs);
  ASSERT_TRUE(m.program);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  const float values[] = {0.3f, -0.4f, 0.0f, 1.0f, 2.5f, 1e5f, 1e-7f, inf, -inf, nan};
  const size_t n = std::size(values);
  auto finite = [](float v) { return std::isfinite(v) ? v : 0.0f; };
  auto non_negative = [](float v) { return std::isfinite(v) && v > 0.0f ? v : 0.0f; };
  auto unit = [&](float v) { return std::min(non_negative(v), 1.0f); };
  auto alpha = [&](float v) { return std::max(unit(v) * unit(v), kMinGlossyAlpha); };
  ShadingScratch scratch;
  for (size_t i = 0; i < 3 * n; ++i) {  // each value in each component, three rounds over one copy
    const float x = values[i % n], y = values[(i + 3) % n], z = values[(i + 7) % n];
    const ShadingInputs in = evaluate_material_inputs(m, at(Vec3(x, y, z)), scratch);
    ASSERT_NE(in.material, &m);
    const std::string where = "at (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ")";
    const auto& d = std::get<DiffuseElement>(in.material->elements[0]);
    EXPECT_EQ(d.albedo.rgb.r, non_negative(x)) << where;
    EXPECT_EQ(d.albedo.rgb.g, non_negative(y)) << where;
    EXPECT_EQ(d.albedo.rgb.b, non_negative(z)) << where;
    EXPECT_EQ(d.albedo.scale, 0.7f * non_negative(x)) << where;
    EXPECT_EQ(d.roughness, unit(y)) << where;  // Burley's roughness, not squared
    const auto& g = std::get<GlossyElement>(in.material->elements[1]);
    EXPECT_EQ(g.alpha, alpha(x)) << where;
    EXPECT_EQ(g.anisotropy, unit(y)) << where;
    EXPECT_EQ(g.ior, std::clamp(finite(z), 1e-5f, 1e3f)) << where;
    EXPECT_EQ(g.rotation, finite(x)) << where;
    EXPECT_EQ(g.tint.rgb.g, non_negative(y)) << where;
    const auto& e = std::get<EmissionElement>(in.material->elements[2]);
    EXPECT_EQ(e.radiance.rgb.r, finite(x)) << where;  // an emission may be negative, as in Cycles
    EXPECT_EQ(e.radiance.rgb.g, finite(y)) << where;
    EXPECT_EQ(e.radiance.rgb.b, finite(z)) << where;
    EXPECT_EQ(in.material->emission_rgb.g, finite(y) * 2.0f) << where;  // refinalized: a roughness is bound
    const auto& f = std::get<FilmElement>(in.material->elements[3]);
    EXPECT_EQ(f.thickness_scale, std::min(non_negative(y), 1e3f)) << where;
    EXPECT_EQ(f.alpha, alpha(z)) << where;
    EXPECT_EQ(std::get<ClearcoatElement>(in.material->elements[4]).coat, non_negative(z)) << where;
  }
}

}  // namespace
}  // namespace morpho
