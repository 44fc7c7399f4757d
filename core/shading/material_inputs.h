// Per-hit material inputs: a material's elements whose colour, weight or roughness (and the
// material's shading normal) come from its shader program, evaluated at each shading point.
//
// This is the seam to the integrator: evaluate_material_inputs() turns a material and a shading
// point into the material as seen at that point (pbrt-v4's GetBSDF evaluates its textures the
// same way before building a BSDF). A material without varying inputs costs nothing: the
// function returns it as it is.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "render/material.h"
#include "shading/program.h"
#include "shading/shader_globals.h"

namespace morpho {

// Which element field a program slot drives.
enum class BoundField : uint8_t {
  Color,      // the tint's RGB (vector slot), clamped to >= 0 (emission: any finite value, as Cycles)
  Weight,     // multiplies the tint's scale (float slot), clamped to >= 0
  Roughness,  // glossy or film roughness (float slot): alpha = clamp(r, 0, 1)^2
  ThicknessScale,  // a film's layer thicknesses times this (float slot), clamped to [0, 1e3]
  Anisotropy, // a glossy element's Anisotropic (float slot), clamped to [0, 1]
  Rotation,   // a glossy element's Anisotropic Rotation (float slot, turns)
  Tangent,    // a glossy element's tangent (vector slot, world space)
  Normal,     // a clearcoat's own normal (vector slot, world space; Clearcoat Normal)
  Ior,        // a glossy element's Fresnel IOR (float slot; a linked Principled Specular)
  Clearcoat,  // a clearcoat's coat, 0.25 * Clearcoat (float slot), clamped to >= 0
};

// Slots a field reads: 3 for colours and directions, 1 for numbers.
inline int bound_width(BoundField field) {
  return field == BoundField::Color || field == BoundField::Tangent || field == BoundField::Normal ? 3 : 1;
}

struct InputBinding {
  uint32_t element = 0;
  BoundField field = BoundField::Color;
  int32_t slot = 0;
};

struct MaterialProgram {
  std::shared_ptr<const ShaderProgram> program;
  std::vector<InputBinding> bindings;
  int32_t normal_slot = -1;  // a linked Normal input (Normal Map, Bump): world-space shading normal
  // Whether a per-hit binding can change what Material::finalize derives (a roughness, an
  // emission's or a transparency's colour or weight); if not, the per-hit copy takes the
  // material's derived fields as they are (set by attach_material_program).
  bool refinalize = true;
};

// Attaches per-hit inputs to `material`: bindings whose slots folded to constants are applied to
// the elements now; the program is kept only if something still varies per hit. Throws
// InputError for a binding that does not fit its element (index, field, slot range).
void attach_material_program(Material& material, MaterialProgram inputs);

// A material's per-hit copy in a scratch. Made from the material when first needed (its elements
// and derived fields); every later hit on the same material writes only the bound fields (the
// program's outputs), so the unbound ones stay the material's folded constants without a copy of
// every element per hit. Valid while `source` and its shading stamp are the ones it was made from
// (Material::shading_stamp: a new one whenever the elements may have changed).
// A binding resolved against the copy's elements when the copy is made: the field it writes and
// the clamp it takes for the element's kind (material_inputs.cpp bound_target), so a hit does no
// variant dispatch.
struct BoundTarget {
  enum class Kind : uint8_t {
    ReflectanceColor,  // rgb = finite, >= 0
    EmissionColor,     // rgb = finite
    Weight,            // value = authored scale * (finite, >= 0)
    DiffuseRoughness,  // value = clamp(finite >= 0, 0, 1)
    GlossyAlpha,       // value = max(r^2, kMinGlossyAlpha), r as DiffuseRoughness
    ThicknessScale,    // value = min(finite >= 0, 1e3)
    Anisotropy,        // value = clamp(finite >= 0, 0, 1)
    Ior,               // value = clamp(finite, 1e-5, 1e3)
    Clearcoat,         // value = finite >= 0
    Rotation,          // value = finite
    Direction,         // a tangent or coat normal: apply_direction() with the hit's globals
  };
  Kind kind = Kind::Direction;
  int32_t slot = 0;
  float authored_scale = 0.0f;  // Weight: the material's own scale of the element's tint
  float* value = nullptr;
  Rgb* rgb = nullptr;
  uint32_t binding = 0;  // Direction: the index in MaterialProgram::bindings
};

struct PerHitMaterial {
  const Material* source = nullptr;
  const MaterialProgram* program = nullptr;
  uint64_t stamp = 0;
  Material material;
  std::vector<BoundTarget> targets;  // into material.elements (made with it)
  // The program's stack, kept from hit to hit where ShaderProgram::keeps_stack() (its constants
  // written once, with the copy): the evaluation writes its outputs here, without a copy per hit.
  std::vector<float> stack;
};

// Per-thread working memory for one shading depth (reused: no allocation per hit).
struct ShadingScratch {
  std::vector<float> stack;
  std::vector<std::unique_ptr<PerHitMaterial>> per_material;  // by Material::id + 1 (0: id -1)
};
// This thread's scratch for a path depth (each depth keeps its own per-hit material alive while
// deeper hits are shaded).
ShadingScratch& shading_scratch(int depth);

struct ShadingInputs {
  const Material* material = nullptr;  // the material, or its per-hit copy in the scratch (valid
                                       // until the scratch evaluates this material again)
  bool has_normal = false;
  Vec3 normal;  // world space, unit length (Normal Map / Bump into the BSDF's Normal)
};

ShadingInputs evaluate_material_inputs(const Material& material, const ShaderGlobals& ctx, ShadingScratch& scratch);

// The world's radiance towards a direction from its program (RGB, finite, >= 0).
Rgb evaluate_world_program(const ShaderProgram& program, int32_t radiance_slot, const ShaderGlobals& ctx,
                           ShadingScratch& scratch);

}  // namespace morpho
