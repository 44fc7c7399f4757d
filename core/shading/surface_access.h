// Reading the shading point's object and mesh from operations: attributes at the evaluation's
// offset, and Cycles' object-space transforms (kernel/geom/object.h).
#pragma once

#include "geometry/mesh.h"
#include "render/scene.h"
#include "shading/program.h"
#include "shading/svm_math.h"

namespace morpho {

// Attribute `index` of the program, interpolated at the state's offset; false when the point is
// not on a mesh or the mesh lacks the attribute. `components` receives its component count.
inline bool read_attribute(const EvalState& s, int32_t index, float out[4], int* components = nullptr) {
  const ShaderGlobals& ctx = s.ctx;
  if (ctx.mesh == nullptr) return false;
  const MeshAttribute* attribute = ctx.mesh->attribute_by_id(s.program.attribute_id(index));
  if (attribute == nullptr) return false;
  ctx.mesh->interpolate(*attribute, ctx.triangle, s.bary_u(), s.bary_v(), out);
  if (components) *components = attribute->components;
  return true;
}

// World -> object position (object_inverse_position_transform); the world has no object.
inline Vec3 object_point(const ShaderGlobals& ctx, Vec3 p) {
  return ctx.instance ? ctx.instance->object_from_world.point(p) : p;
}
// World -> object normal, normalised (object_inverse_normal_transform).
inline Vec3 object_normal(const ShaderGlobals& ctx, Vec3 n) {
  return ctx.instance ? svm::safe_normalize(ctx.instance->normal_to_object(n)) : n;
}
// Object -> world normal, normalised (object_normal_transform).
inline Vec3 world_normal(const ShaderGlobals& ctx, Vec3 n) {
  return ctx.instance ? svm::safe_normalize(ctx.instance->normal_to_world(n)) : n;
}

}  // namespace morpho
