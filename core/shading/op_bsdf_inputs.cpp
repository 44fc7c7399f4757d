// Principled BSDF inputs -> the per-hit colours and weights of Morpho's current Principled v1
// approximation (its element list). The same formulas as export/materials.py
// principled_elements, which handles constant inputs; this operation runs when an input is
// linked (tests/python/test_shader_programs.py checks the two agree).
#include <algorithm>
#include <bit>
#include <initializer_list>

#include "shading/op_families.h"
#include "shading/svm_math.h"

namespace morpho {
namespace {

using namespace svm;

// The add-on's LUMINANCE_REC709 (export/shader_graph.py): Cycles' linear_rgb_to_gray, the sheen
// tint's hue.
float luminance(Vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }
// Cycles 3.4's "luminance approx." for the specular tint's hue (svm_closure.h, m_cdlum).
float specular_luminance(Vec3 c) { return 0.3f * c.x + 0.6f * c.y + 0.1f * c.z; }

// (base, subsurface, subsurface colour, metallic, specular, specular tint, roughness,
//  transmission, clearcoat) -> (diffuse colour, diffuse weight, specular F0, specular weight,
//  glass weight, glass colour, roughness, clearcoat weight, specular IOR)
void op_principled_v1(const int32_t* a, EvalState& s) {
  // Only the outputs something reads per hit are computed: a constant one (every input it
  // depends on constant, kPrincipledOutputInputs) was moved to the scratch area by ShaderProgram,
  // which holds its value from loading. A Principled BSDF with only Base Color linked computes
  // its three colours and nothing else (at loading, every output is written: all are used).
  const Vec3 base = max(s.v(a[0]), Vec3(0.0f));
  const float metallic = saturatef(s.f(a[3]));
  if (s.used(a[9])) s.set(a[9], mix(base, max(s.v(a[2]), Vec3(0.0f)), saturatef(s.f(a[1]))));
  if (s.used(a[11])) {
    // Cycles' cspec0: lerp(0.08 specular tint_colour, base, metallic), tint_colour =
    // lerp(1, base / luminance(base), specular_tint), luminance 0.3 r + 0.6 g + 0.1 b.
    const float specular = std::max(s.f(a[4]), 0.0f);
    const float lum = specular_luminance(base);
    const Vec3 hue = lum > 0.0f ? base / lum : Vec3(1.0f);
    const Vec3 tint = mix(Vec3(1.0f), hue, saturatef(s.f(a[5])));
    s.set(a[11], mix(tint * (0.08f * specular), base, metallic));
  }
  if (s.used(a[10]) || s.used(a[12]) || s.used(a[13])) {
    const float transmission = saturatef(s.f(a[7]));
    const float glass_weight = transmission * (1.0f - metallic);
    s.set(a[10], (1.0f - metallic) * (1.0f - transmission));
    s.set(a[12], 1.0f - glass_weight);
    s.set(a[13], glass_weight);
  }
  if (s.used(a[14])) s.set(a[14], base);
  if (s.used(a[15])) s.set(a[15], saturatef(s.f(a[6])));
  if (s.used(a[16])) s.set(a[16], 0.25f * std::max(s.f(a[8]), 0.0f));
  // The specular's IOR: F0 = 0.08 specular (bsdf->ior = 2 / (1 - sqrt(0.08 specular)) - 1),
  // specular below 12.5 so that the IOR stays finite.
  if (s.used(a[17])) s.set(a[17], 2.0f / (1.0f - std::sqrt(0.08f * std::min(std::max(s.f(a[4]), 0.0f), 12.0f))) - 1.0f);
}

// op_principled_v1 where only Base Color varies per hit (a textured Principled BSDF, the common
// case): the outputs read per hit are then the diffuse colour, the specular F0 and the glass
// colour (every other one is constant, in the scratch area), and the clamped constant inputs are
// the loader's words after the arguments (principled_specialize), so a hit does the base-colour
// arithmetic alone. The expressions are op_principled_v1's, term by term: the same bits.
enum : int { kSaturatedSubsurface = 18, kSubsurfaceColor0, kSaturatedMetallic = 22, kSaturatedSpecularTint, kSpecularTimes008 };
float word_float(const int32_t* a, int k) { return std::bit_cast<float>(a[k]); }

void op_principled_v1_base(const int32_t* a, EvalState& s) {
  const Vec3 base = max(s.v(a[0]), Vec3(0.0f));
  const float metallic = word_float(a, kSaturatedMetallic);
  const Vec3 subsurface_color(word_float(a, kSubsurfaceColor0), word_float(a, kSubsurfaceColor0 + 1), word_float(a, kSubsurfaceColor0 + 2));
  s.set(a[9], mix(base, subsurface_color, word_float(a, kSaturatedSubsurface)));
  const float lum = specular_luminance(base);
  const Vec3 hue = lum > 0.0f ? base / lum : Vec3(1.0f);
  const Vec3 tint = mix(Vec3(1.0f), hue, word_float(a, kSaturatedSpecularTint));
  s.set(a[11], mix(tint * word_float(a, kSpecularTimes008), base, metallic));
  s.set(a[14], base);
}

// (base, sheen, sheen tint, metallic, transmission) -> the sheen lobe's colour, Cycles 3.4's
// sheen closure weight (svm_closure.h): sheen * diffuse weight * lerp(1, base / luminance(base),
// sheen tint); export/materials.py principled_sheen_color for constant inputs.
void op_principled_sheen(const int32_t* a, EvalState& s) {
  const Vec3 base = max(s.v(a[0]), Vec3(0.0f));
  const float sheen = std::max(s.f(a[1]), 0.0f);
  const float diffuse_weight = (1.0f - saturatef(s.f(a[3]))) * (1.0f - saturatef(s.f(a[4])));
  const float lum = luminance(base);
  const Vec3 hue = lum > 0.0f ? base / lum : Vec3(1.0f);
  s.set(a[5], mix(Vec3(1.0f), hue, saturatef(s.f(a[2]))) * (sheen * diffuse_weight));
}

// What each output of principled_v1 reads (bit k: argument k), as op_principled_v1 computes it.
constexpr uint32_t bits(std::initializer_list<int> args) {
  uint32_t m = 0;
  for (int a : args) m |= 1u << a;
  return m;
}
enum : int { kBase, kSubsurface, kSubsurfaceColor, kMetallic, kSpecular, kSpecularTint, kRoughness, kTransmission, kClearcoat };
constexpr uint32_t kPrincipledOutputInputs[] = {
    0, 0, 0, 0, 0, 0, 0, 0, 0,                                 // the inputs
    bits({kBase, kSubsurface, kSubsurfaceColor}),              // diffuse colour
    bits({kMetallic, kTransmission}),                          // diffuse weight
    bits({kBase, kMetallic, kSpecular, kSpecularTint}),        // specular F0
    bits({kMetallic, kTransmission}),                          // specular weight
    bits({kMetallic, kTransmission}),                          // glass weight
    bits({kBase}),                                             // glass colour
    bits({kRoughness}),                                        // roughness
    bits({kClearcoat}),                                        // clearcoat weight
    bits({kSpecular}),                                         // specular IOR
};
// Base Color alone varying, with the three outputs that depend on it read: op_principled_v1_base,
// its words the constant inputs clamped as op_principled_v1 clamps them per hit.
OpFn principled_specialize(const int32_t* a, uint32_t varying_inputs, const float* stack, std::vector<int32_t>& extra) {
  // The other outputs depend on constant inputs only: the loader moved them to the scratch
  // area, where op_principled_v1 skips them; these three it writes when read, as this form does.
  if (varying_inputs != bits({kBase})) return nullptr;
  auto word = [&](float x) { extra.push_back(std::bit_cast<int32_t>(x)); };
  word(saturatef(stack[a[1]]));
  word(std::max(stack[a[2]], 0.0f));
  word(std::max(stack[a[2] + 1], 0.0f));
  word(std::max(stack[a[2] + 2], 0.0f));
  word(saturatef(stack[a[3]]));
  word(saturatef(stack[a[5]]));
  word(0.08f * std::max(stack[a[4]], 0.0f));
  return op_principled_v1_base;
}
constexpr OpDef kPrincipled{"principled_v1", "vfvffffffVFVFFVFFF", op_principled_v1, false, {}, kPrincipledOutputInputs,
                            principled_specialize};
constexpr OpDef kPrincipledSheen{"principled_sheen", "vffffV", op_principled_sheen};
constexpr const OpDef* kOps[] = {&kPrincipled, &kPrincipledSheen};

}  // namespace

std::span<const OpDef* const> bsdf_input_ops() { return kOps; }

}  // namespace morpho
