// Inputs from the shading point: Texture Coordinate, UV Map, Attribute, Color Attribute, Geometry,
// with Cycles' meanings (svm/tex_coord.h, attribute.h, vertex_color.h, geometry.h). Positions
// are read at the evaluation's offset, so Bump and texture footprints see displaced values.
#include <cmath>

#include "render/camera.h"
#include "shading/op_families.h"
#include "shading/surface_access.h"

namespace morpho {
namespace {

using namespace svm;

constexpr const char* kTexCoordModes[] = {"GENERATED", "NORMAL", "OBJECT", "CAMERA", "WINDOW", "REFLECTION"};

Vec3 generated(const EvalState& s) {
  const ShaderGlobals& ctx = s.ctx;
  const Vec3 p = object_point(ctx, s.position());
  if (ctx.mesh == nullptr || !ctx.mesh->arrays().has_texture_space) return p;  // Cycles: object coordinates
  const MeshArrays& m = ctx.mesh->arrays();
  return p * m.texture_space_scale - m.texture_space_offset;
}

Vec3 camera_point(const EvalState& s) {
  const ShaderGlobals& ctx = s.ctx;
  Vec3 p = s.position();
  if (ctx.background && ctx.camera) p = p + ctx.camera->position();  // a direction, seen from the camera
  return ctx.camera ? ctx.camera->cycles_camera_from_world(p) : p;
}

Vec3 window(const EvalState& s) {
  const ShaderGlobals& ctx = s.ctx;
  if (!ctx.camera) return {};
  Vec3 p = s.position();
  if (ctx.background) p = (ctx.camera_ray && ctx.camera->orthographic()) ? ctx.ray_origin : p + ctx.camera->position();
  Vec3 ndc = ctx.camera->ndc_from_world(p);
  ndc.z = 0.0f;
  return ndc;
}

Vec3 reflection(const ShaderGlobals& ctx) {
  if (ctx.background) return ctx.incoming;
  return ctx.n * (2.0f * dot(ctx.n, ctx.incoming)) - ctx.incoming;
}

void op_texture_coordinate(const int32_t* a, EvalState& s) {
  Vec3 out;
  switch (a[0]) {
    case 0: out = generated(s); break;
    case 1: out = object_normal(s.ctx, s.ctx.n); break;
    case 2: out = object_point(s.ctx, s.position()); break;
    case 3: out = camera_point(s); break;
    case 4: out = window(s); break;
    case 5: out = reflection(s.ctx); break;
    default: break;
  }
  s.set(a[1], out);
}

// Texture Coordinate > Object with an Object chosen: its world -> object transform, 3 x 4 rows.
void op_object_coordinate(const int32_t* a, EvalState& s) {
  const float* m = s.program.constants().data() + a[0];
  const Vec3 p = s.position();
  s.set(a[2], Vec3(m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
                   m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]));
}

// UV Map (and Texture Coordinate > UV): (u, v, 0); zero without the map (Cycles).
void op_uv_map(const int32_t* a, EvalState& s) {
  float v[4];
  if (!read_attribute(s, a[0], v)) v[0] = v[1] = 0.0f;
  s.set(a[1], Vec3(v[0], v[1], 0.0f));
}

// UV Map at the point and at the two footprint offsets (dP.dx, dP.dy) in one operation: what
// `uv_map; set_offset 1; uv_map; set_offset 2; uv_map; set_offset 0` of one map computes, the
// sequence the add-on emits for an image's footprint (the program loader fuses it,
// ShaderProgram::fuse_footprint_uv_maps), with the attribute found once and a 2-component map
// interpolated inline. Per offset the arithmetic of op_uv_map (EvalState::bary_u/v,
// TriangleMesh::interpolate): the same values bit for bit. (attribute) -> (uv, uv at dP.dx, at dP.dy)
void op_uv_map_footprint(const int32_t* a, EvalState& s) {
  const ShaderGlobals& ctx = s.ctx;
  const MeshAttribute* attribute = ctx.mesh != nullptr ? ctx.mesh->attribute_by_id(s.program.attribute_id(a[0])) : nullptr;
  // The three values first, then the three writes: a write into the state's slots may alias the
  // shading globals for the compiler, which reloaded them at each offset (~40 instructions of
  // the ~190 a footprint cost, callgrind of the textured room). EvalState::bary_u / bary_v's
  // arithmetic at each offset, without moving s.offset.
  Vec3 out[3];
  for (int k = 0; k < 3; ++k) {
    float v[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    const float u = ctx.u + dot(ctx.offsets[k], ctx.du_dp), w = ctx.v + dot(ctx.offsets[k], ctx.dv_dp);
    if (attribute != nullptr && attribute->components == 2) {
      const float r = 1.0f - u - w;
      const float* c = attribute->data + size_t(ctx.triangle) * 6;
      v[0] = r * c[0] + u * c[2] + w * c[4];
      v[1] = r * c[1] + u * c[3] + w * c[5];
    } else if (attribute != nullptr) {
      ctx.mesh->interpolate(*attribute, ctx.triangle, u, w, v);
    }
    out[k] = Vec3(v[0], v[1], 0.0f);
  }
  for (int k = 0; k < 3; ++k) s.set(a[1 + k], out[k]);
}

// Attribute node: Color/Vector, Fac, Alpha (svm_node_attr).
void op_attribute(const int32_t* a, EvalState& s) {
  float v[4];
  int n = 0;
  if (!read_attribute(s, a[0], v, &n)) {
    s.set(a[1], Vec3());
    s.set(a[2], 0.0f);
    s.set(a[3], 1.0f);
    return;
  }
  const Vec3 c = n == 2 ? Vec3(v[0], v[1], 0.0f) : n == 1 ? Vec3(v[0]) : Vec3(v[0], v[1], v[2]);
  s.set(a[1], c);
  s.set(a[2], n <= 2 ? v[0] : average(c));
  s.set(a[3], n == 4 ? v[3] : 1.0f);
}

// Color Attribute node: Color, Alpha; black and transparent without the attribute.
void op_color_attribute(const int32_t* a, EvalState& s) {
  float v[4];
  int n = 0;
  if (!read_attribute(s, a[0], v, &n)) {
    s.set(a[1], Vec3());
    s.set(a[2], 0.0f);
    return;
  }
  s.set(a[1], Vec3(v[0], v[1], v[2]));
  s.set(a[2], n == 4 ? v[3] : 1.0f);
}

constexpr const char* kGeometryModes[] = {"POSITION", "NORMAL", "TANGENT", "TRUE_NORMAL", "INCOMING", "PARAMETRIC"};

// Cycles' primitive_tangent: around the Generated coordinates' Z axis.
Vec3 tangent(const EvalState& s) {
  const Vec3 g = generated(s);
  const Vec3 t = world_normal(s.ctx, Vec3(-(g.y - 0.5f), g.x - 0.5f, 0.0f));
  const Vec3 n = s.ctx.n;
  return cross(n, safe_normalize(cross(t, n)));
}

void op_geometry(const int32_t* a, EvalState& s) {
  const ShaderGlobals& ctx = s.ctx;
  Vec3 out;
  switch (a[0]) {
    case 0: out = s.position(); break;
    case 1: out = ctx.n; break;
    case 2: out = ctx.mesh ? tangent(s) : Vec3(); break;
    case 3: out = ctx.ng; break;
    case 4: out = ctx.incoming; break;
    case 5: out = Vec3(1.0f - s.bary_u() - s.bary_v(), s.bary_u(), 0.0f); break;
    default: break;
  }
  s.set(a[1], out);
}

constexpr const char* kTangentAxes[] = {"X", "Y", "Z"};

// Tangent node (Cycles 3.4 svm_node_tangent): to world space as a normal, then made
// perpendicular to the shading normal, cross(N, normalize(cross(T, N))).
Vec3 shading_tangent(const ShaderGlobals& ctx, Vec3 object_tangent) {
  const Vec3 t = world_normal(ctx, object_tangent);
  return cross(ctx.n, safe_normalize(cross(t, ctx.n)));
}

// Radial: around the Generated coordinates' X, Y or Z axis (the Principled BSDF's default).
void op_tangent_radial(const int32_t* a, EvalState& s) {
  if (s.ctx.mesh == nullptr) {
    s.set(a[1], Vec3());
    return;
  }
  const Vec3 g = generated(s) - Vec3(0.5f);
  const Vec3 t = a[0] == 0 ? Vec3(0.0f, -g.z, g.y) : a[0] == 1 ? Vec3(-g.z, 0.0f, g.x) : Vec3(-g.y, g.x, 0.0f);
  s.set(a[1], shading_tangent(s.ctx, t));
}

// UV Map: the map's MikkTSpace tangent; zero without it (as Cycles).
void op_tangent_uv(const int32_t* a, EvalState& s) {
  float v[4];
  if (s.ctx.mesh == nullptr || !read_attribute(s, a[0], v)) {
    s.set(a[1], Vec3());
    return;
  }
  s.set(a[1], shading_tangent(s.ctx, Vec3(v[0], v[1], v[2])));
}

void op_backfacing(const int32_t* a, EvalState& s) { s.set(a[0], s.ctx.backfacing ? 1.0f : 0.0f); }

// Selects which displacement position-reading operations see (0: none, 1: dP.dx, 2: dP.dy):
// the add-on compiles a Bump's Height, and an image's Vector, three times around it.
void op_set_offset(const int32_t* a, EvalState& s) { s.offset = clamp(a[0], 0, 2); }

constexpr OpDef kTexCoord{"texture_coordinate", "pV", op_texture_coordinate, true, kTexCoordModes};
constexpr OpDef kObjectCoord{"object_coordinate", "cnV", op_object_coordinate, true};
constexpr OpDef kUvMap{"uv_map", "aV", op_uv_map, true};
constexpr OpDef kUvMapFootprint{"uv_map_footprint", "aVVV", op_uv_map_footprint, true};
constexpr OpDef kAttribute{"attribute", "aVFF", op_attribute, true};
constexpr OpDef kColorAttribute{"color_attribute", "aVF", op_color_attribute, true};
constexpr OpDef kGeometry{"geometry", "pV", op_geometry, true, kGeometryModes};
constexpr OpDef kTangentRadial{"tangent_radial", "pV", op_tangent_radial, true, kTangentAxes};
constexpr OpDef kTangentUv{"tangent_uv", "aV", op_tangent_uv, true};
constexpr OpDef kBackfacing{"backfacing", "F", op_backfacing, true};
constexpr OpDef kSetOffset{"set_offset", "p", op_set_offset, true};
constexpr const OpDef* kOps[] = {&kTexCoord,      &kObjectCoord,    &kUvMap,    &kUvMapFootprint,
                                 &kAttribute,     &kColorAttribute, &kGeometry, &kTangentRadial,
                                 &kTangentUv,     &kBackfacing,     &kSetOffset};

}  // namespace

std::span<const OpDef* const> geometry_ops() { return kOps; }

}  // namespace morpho
