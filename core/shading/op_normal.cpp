// Normal-dependent nodes: Layer Weight, Fresnel, Normal Map and Bump, as Cycles evaluates them
// (svm/fresnel.h, tex_coord.h svm_node_normal_map, displace.h svm_node_set_bump).
#include "shading/op_normal.h"

#include <cmath>

#include "shading/op_families.h"
#include "shading/surface_access.h"

namespace morpho {
namespace {

using namespace svm;

// Cycles' fresnel_dielectric_cos: unpolarised dielectric reflectance at cos(theta), eta = n2 / n1.
float fresnel_dielectric_cos(float cosi, float eta) {
  const float c = std::fabs(cosi);
  float g = eta * eta - 1.0f + c * c;
  if (g <= 0.0f) return 1.0f;  // total internal reflection
  g = std::sqrt(g);
  const float A = (g - c) / (g + c);
  const float B = (c * (g + c) - 1.0f) / (c * (g - c) + 1.0f);
  return 0.5f * A * A * (1.0f + B * B);
}

constexpr const char* kLayerWeightModes[] = {"FRESNEL", "FACING"};

// (mode, blend, normal) -> value
void op_layer_weight(const int32_t* a, EvalState& s) {
  float blend = s.f(a[1]);
  const Vec3 n = s.v(a[2]);
  float f;
  if (a[0] == 0) {
    float eta = std::fmax(1.0f - blend, 1e-5f);
    eta = s.ctx.backfacing ? eta : 1.0f / eta;
    f = fresnel_dielectric_cos(dot(s.ctx.incoming, n), eta);
  } else {
    f = std::fabs(dot(s.ctx.incoming, n));
    if (blend != 0.5f) {
      blend = clamp(blend, 0.0f, 1.0f - 1e-5f);
      blend = blend < 0.5f ? 2.0f * blend : 0.5f / (1.0f - blend);
      f = std::pow(f, blend);
    }
    f = 1.0f - f;
  }
  s.set(a[3], f);
}

// (ior, normal) -> fac
void op_fresnel(const int32_t* a, EvalState& s) {
  float eta = std::fmax(s.f(a[0]), 1e-5f);
  eta = s.ctx.backfacing ? 1.0f / eta : eta;
  s.set(a[2], fresnel_dielectric_cos(dot(s.ctx.incoming, s.v(a[1])), eta));
}

constexpr const char* kNormalMapSpaces[] = {"TANGENT", "OBJECT", "WORLD", "BLENDER_OBJECT", "BLENDER_WORLD"};

// The unnormalised object-space normal the tangent frame is built on (Cycles: the smooth normal,
// or the true face normal, not flipped towards the viewer).
Vec3 object_frame_normal(const ShaderGlobals& ctx) {
  const TriangleMesh& mesh = *ctx.mesh;
  Vec3 p0, p1, p2;
  mesh.triangle_vertices(ctx.triangle, p0, p1, p2);
  const Vec3 face = normalize(cross(p1 - p0, p2 - p0));
  return mesh.has_normals() ? mesh.shading_normal(ctx.triangle, ctx.u, ctx.v, face) : face;
}

// The tangent attribute at the state's offset (read_attribute's values): a 4-component one (the
// add-on's tangent and sign) interpolated inline with TriangleMesh::interpolate's arithmetic, the
// call and its component loop were ~80 instructions of the ~350 the operation cost a hit
// (callgrind, the textured room's floor).
bool read_tangent(const EvalState& s, int32_t index, float t[4]) {
  const ShaderGlobals& ctx = s.ctx;
  if (ctx.mesh == nullptr) return false;
  const MeshAttribute* attribute = ctx.mesh->attribute_by_id(s.program.attribute_id(index));
  if (attribute == nullptr) return false;
  const float u = s.bary_u(), v = s.bary_v();
  if (attribute->components != 4) {
    ctx.mesh->interpolate(*attribute, ctx.triangle, u, v, t);
    return true;
  }
  const float* c = attribute->data + size_t(ctx.triangle) * 12;
  const float w = 1.0f - u - v;
  for (int i = 0; i < 4; ++i) t[i] = w * c[i] + u * c[4 + i] + v * c[8 + i];
  return true;
}

// (space, tangent attribute, colour, strength) -> normal
void op_normal_map(const int32_t* a, EvalState& s) {
  const ShaderGlobals& ctx = s.ctx;
  Vec3 color = s.v(a[2]);
  color = (color - Vec3(0.5f)) * 2.0f;
  Vec3 n;
  if (a[0] == 0) {
    float t[4];
    if (!read_tangent(s, a[1], t)) {
      s.set(a[4], ctx.n);  // no tangents: the unperturbed normal
      return;
    }
    const Vec3 tangent(t[0], t[1], t[2]);
    const Vec3 normal = object_frame_normal(ctx);
    const Vec3 bitangent = cross(normal, tangent) * t[3];
    n = world_normal(ctx, safe_normalize(tangent * color.x + bitangent * color.y + normal * color.z));
  } else {
    if (a[0] == 3 || a[0] == 4) color = Vec3(color.x, -color.y, -color.z);  // Blender's convention
    n = (a[0] == 1 || a[0] == 3) ? world_normal(ctx, color) : safe_normalize(color);
  }
  if (ctx.backfacing) n = -n;
  float strength = s.f(a[3]);
  if (strength != 1.0f) {
    strength = std::max(strength, 0.0f);
    n = safe_normalize(ctx.n + (n - ctx.n) * strength);
  }
  if (is_zero(n)) n = ctx.n;
  s.set(a[4], n);
}

// (invert, object space, height at p, p + dP.dx, p + dP.dy, strength, distance, normal) -> normal
void op_bump(const int32_t* a, EvalState& s) {
  const ShaderGlobals& ctx = s.ctx;
  Vec3 normal_in = s.v(a[7]);
  Vec3 dx = ctx.offsets[1], dy = ctx.offsets[2];
  const bool object_space = a[1] != 0 && ctx.instance != nullptr;
  if (object_space) {
    normal_in = object_normal(ctx, normal_in);
    dx = ctx.instance->object_from_world.vector(dx);
    dy = ctx.instance->object_from_world.vector(dy);
  }
  // Surface tangents from the normal and the surface gradient (Cycles after Mikkelsen 2008).
  const Vec3 rx = cross(dy, normal_in), ry = cross(normal_in, dx);
  const float h_c = s.f(a[2]), h_x = s.f(a[3]), h_y = s.f(a[4]);
  const float det = dot(dx, rx);
  const Vec3 surfgrad = rx * (h_x - h_c) + ry * (h_y - h_c);
  float scale = s.f(a[6]);
  if (a[0]) scale = -scale;
  const float strength = std::max(s.f(a[5]), 0.0f);
  Vec3 out = safe_normalize(normal_in * std::fabs(det) - surfgrad * (scale * signf(det)));
  out = is_zero(out) ? normal_in : normalize(out * strength + normal_in * (1.0f - strength));
  if (object_space) out = world_normal(ctx, out);
  s.set(a[8], ensure_valid_reflection(ctx.ng, ctx.incoming, out));
}

constexpr OpDef kLayerWeight{"layer_weight", "pfvF", op_layer_weight, true, kLayerWeightModes};
constexpr OpDef kFresnel{"fresnel", "fvF", op_fresnel, true};
constexpr OpDef kNormalMap{"normal_map", "pavfV", op_normal_map, true, kNormalMapSpaces};
constexpr OpDef kBump{"bump", "ppfffffvV", op_bump, true};
constexpr const OpDef* kOps[] = {&kLayerWeight, &kFresnel, &kNormalMap, &kBump};

}  // namespace

Vec3 ensure_valid_reflection(Vec3 ng, Vec3 i, Vec3 n) {
  const Vec3 r = n * (2.0f * dot(n, i)) - i;
  // Reflection rays may always be at least as shallow as the incoming ray.
  const float threshold = std::min(0.9f * dot(ng, i), 0.01f);
  if (dot(ng, r) >= threshold) return n;
  // In the frame (X, Ng) with N in the X-Z plane, find the N' that lifts R' to the threshold.
  const float n_dot_ng = dot(n, ng);
  const Vec3 x = normalize(n - ng * n_dot_ng);
  const float ix = dot(i, x), iz = dot(i, ng);
  const float ix2 = ix * ix, iz2 = iz * iz;
  const float a = ix2 + iz2;
  const float b = safe_sqrtf(ix2 * (a - threshold * threshold));
  const float c = iz * threshold + a;
  const float fac = 0.5f / a;
  const float n1_z2 = fac * (b + c), n2_z2 = fac * (-b + c);
  bool valid1 = n1_z2 > 1e-5f && n1_z2 <= 1.0f + 1e-5f;
  bool valid2 = n2_z2 > 1e-5f && n2_z2 <= 1.0f + 1e-5f;
  float nx, nz;
  if (valid1 && valid2) {
    const float n1x = safe_sqrtf(1.0f - n1_z2), n1z = safe_sqrtf(n1_z2);
    const float n2x = safe_sqrtf(1.0f - n2_z2), n2z = safe_sqrtf(n2_z2);
    const float r1 = 2.0f * (n1x * ix + n1z * iz) * n1z - iz;
    const float r2 = 2.0f * (n2x * ix + n2z * iz) * n2z - iz;
    valid1 = r1 >= 1e-5f;
    valid2 = r2 >= 1e-5f;
    const bool first = (valid1 && valid2) ? r1 < r2 : r1 > r2;
    nx = first ? n1x : n2x;
    nz = first ? n1z : n2z;
  } else if (valid1 || valid2) {
    const float z2 = valid1 ? n1_z2 : n2_z2;
    nx = safe_sqrtf(1.0f - z2);
    nz = safe_sqrtf(z2);
  } else {
    return ng;
  }
  return x * nx + ng * nz;
}

std::span<const OpDef* const> normal_ops() { return kOps; }

}  // namespace morpho
