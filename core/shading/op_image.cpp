// Image Texture and Environment Texture (Cycles' svm/image.h): projections (flat, box, sphere,
// tube; equirectangular, mirror ball) and lookups through the scene's Images (shading/images.h). The add-on
// compiles the Vector input three times, at the point and at dP.dx and dP.dy, so the lookup
// gets its footprint in texture space from finite differences.
#include <algorithm>
#include <cmath>

#include "shading/images.h"
#include "shading/op_families.h"
#include "shading/surface_access.h"

namespace morpho {
namespace {

using namespace svm;

constexpr const char* kInterpolations[] = {"Linear", "Closest", "Cubic", "Smart"};
enum Projection { kFlat, kBox, kSphere, kTube };

Vec3 remap_square(Vec3 co) { return (co - Vec3(0.5f)) * 2.0f; }

Vec2 map_to_sphere(Vec3 co) {
  const float l = dot(co, co);
  if (!(l > 0.0f)) return {};
  const float u = (co.x == 0.0f && co.y == 0.0f) ? 0.0f : 0.5f - std::atan2(co.x, co.y) / kTwoPi;
  return {u, 1.0f - safe_acosf(co.z / std::sqrt(l)) / kPi};
}

Vec2 map_to_tube(Vec3 co) {
  const float len = std::sqrt(co.x * co.x + co.y * co.y);
  if (!(len > 0.0f)) return {};
  return {(1.0f - std::atan2(co.x / len, co.y / len) / kPi) * 0.5f, (co.z + 1.0f) * 0.5f};
}

// Inlined (with lookup_at and image_lookup) into op_image_texture, where the flat projection of
// nearly every image lookup is then two moves: out of line the three calls per lookup and the
// TextureLookup built in memory cost ~140 instructions a lookup (callgrind, the textured room).
[[gnu::always_inline]] inline Vec2 project(int projection, Vec3 co) {
  switch (projection) {
    case kSphere: return map_to_sphere(remap_square(co));
    case kTube: return map_to_tube(remap_square(co));
    default: return {co.x, co.y};
  }
}

// A difference of texture coordinates across a wrapping seam (sphere, tube, equirectangular):
// the short way round.
float wrapped(float d) { return d - std::round(d); }

[[gnu::always_inline]] inline TextureLookup lookup_at(Vec2 uv, Vec2 uv_dx, Vec2 uv_dy, bool periodic) {
  TextureLookup at;
  at.u = uv.x;
  at.v = uv.y;
  at.dudx = uv_dx.x - uv.x, at.dvdx = uv_dx.y - uv.y;
  at.dudy = uv_dy.x - uv.x, at.dvdy = uv_dy.y - uv.y;
  if (periodic) {
    at.dudx = wrapped(at.dudx), at.dudy = wrapped(at.dudy);
    at.dvdx = wrapped(at.dvdx), at.dvdy = wrapped(at.dvdy);
  }
  if (!(std::isfinite(at.dudx) && std::isfinite(at.dvdx) && std::isfinite(at.dudy) && std::isfinite(at.dvdy))) {
    at.dudx = at.dvdx = at.dudy = at.dvdy = 0.0f;
  }
  return at;
}

[[gnu::always_inline]] inline void image_lookup(const EvalState& s, int32_t image, TextureLookup& at, int interpolation,
                                                int extension, bool unassociate, float rgba[4]) {
  // The node's enums in the lookup's numbering (Linear, Closest, Cubic; Smart = 3 is Cubic;
  // Repeat, Extend, Clip), without a branch each.
  static_assert(int(TextureInterpolation::Closest) == 1 && int(TextureInterpolation::Cubic) == 2);
  static_assert(int(TextureExtension::Extend) == 1 && int(TextureExtension::Clip) == 2);
  at.interpolation = TextureInterpolation(std::clamp(interpolation, 0, 2));
  at.extension = TextureExtension(unsigned(extension) <= 2u ? extension : 0);
  at.unassociate_alpha = unassociate;
  const Images* table = s.program.image_table();
  if (table == nullptr) {
    rgba[0] = rgba[2] = rgba[3] = 1.0f, rgba[1] = 0.0f;  // not bound to a scene: missing
    return;
  }
  table->lookup(s.program.image_id(image), at, rgba);
}

// Cycles' svm_node_tex_image_box: blend weights of the three axis projections from the
// object-space normal.
Vec3 box_weights(Vec3 n, float blend) {
  Vec3 w;
  const float limit = 0.5f * (1.0f + blend);
  if (n.x > limit * (n.x + n.y) && n.x > limit * (n.x + n.z)) {
    w.x = 1.0f;
  } else if (n.y > limit * (n.x + n.y) && n.y > limit * (n.y + n.z)) {
    w.y = 1.0f;
  } else if (n.z > limit * (n.x + n.z) && n.z > limit * (n.y + n.z)) {
    w.z = 1.0f;
  } else if (blend > 0.0f) {
    if (n.z < (1.0f - limit) * (n.y + n.x)) {
      w.x = saturatef((n.x / (n.x + n.y) - 0.5f * (1.0f - blend)) / blend);
      w.y = 1.0f - w.x;
    } else if (n.x < (1.0f - limit) * (n.y + n.z)) {
      w.y = saturatef((n.y / (n.y + n.z) - 0.5f * (1.0f - blend)) / blend);
      w.z = 1.0f - w.y;
    } else if (n.y < (1.0f - limit) * (n.x + n.z)) {
      w.x = saturatef((n.x / (n.x + n.z) - 0.5f * (1.0f - blend)) / blend);
      w.z = 1.0f - w.x;
    } else {
      w = (Vec3(2.0f - limit) * n + Vec3(limit - 1.0f)) / (2.0f * limit - 1.0f);
    }
  } else {
    w.x = 1.0f;
  }
  return w;
}

// (image, interpolation, extension, projection, unassociate alpha, box blend, vector, vector at
// dP.dx, vector at dP.dy) -> (color, alpha)
void op_image_texture(const int32_t* a, EvalState& s) {
  const Vec3 co = s.v(a[6]), co_dx = s.v(a[7]), co_dy = s.v(a[8]);
  float rgba[4] = {0, 0, 0, 0};
  if (a[3] == kBox) {
    const Vec3 signed_n = object_normal(s.ctx, s.ctx.n);
    Vec3 n = fabs(signed_n);
    n = n / (n.x + n.y + n.z);
    const Vec3 w = box_weights(n, s.f(a[5]));
    // Each axis' (u, v) from the vector, flipped so no face is mirrored (Cycles' choice).
    auto face_uv = [&](int axis, Vec3 c) -> Vec2 {
      if (axis == 0) return {signed_n.x < 0.0f ? 1.0f - c.y : c.y, c.z};
      if (axis == 1) return {signed_n.y > 0.0f ? 1.0f - c.x : c.x, c.z};
      return {signed_n.z > 0.0f ? 1.0f - c.y : c.y, c.x};
    };
    for (int axis = 0; axis < 3; ++axis) {
      if (!(w[axis] > 0.0f)) continue;
      TextureLookup at = lookup_at(face_uv(axis, co), face_uv(axis, co_dx), face_uv(axis, co_dy), false);
      float texel[4];
      image_lookup(s, a[0], at, a[1], a[2], a[4] != 0, texel);
      for (int c = 0; c < 4; ++c) rgba[c] += w[axis] * texel[c];
    }
  } else {
    const bool periodic = a[3] == kSphere || a[3] == kTube;
    TextureLookup at = lookup_at(project(a[3], co), project(a[3], co_dx), project(a[3], co_dy), periodic);
    image_lookup(s, a[0], at, a[1], a[2], a[4] != 0, rgba);
  }
  s.set(a[9], Vec3(rgba[0], rgba[1], rgba[2]));
  s.set(a[10], rgba[3]);
}

// Blender's equirectangular convention (Cycles' direction_to_equirectangular): +X at the image
// centre, Z up, u = (atan2(y, x) - pi) / -2 pi, v = 1 - acos(z) / pi.
Vec2 equirectangular(Vec3 d) {
  if (is_zero(d)) return {};
  return {(std::atan2(d.y, d.x) - kPi) / (-kTwoPi), 1.0f - std::acos(clamp(d.z / length(d), -1.0f, 1.0f)) / kPi};
}

Vec2 mirror_ball(Vec3 d) {
  d.y -= 1.0f;
  const float div = 2.0f * std::sqrt(std::max(-0.5f * d.y, 0.0f));
  if (div > 0.0f) d = d / div;
  return {0.5f * (d.x + 1.0f), 0.5f * (d.z + 1.0f)};
}

constexpr const char* kEnvironmentProjections[] = {"EQUIRECTANGULAR", "MIRROR_BALL"};

// (image, interpolation, projection, unassociate alpha, vector, at dP.dx, at dP.dy) -> (color, alpha)
void op_environment_texture(const int32_t* a, EvalState& s) {
  auto uv_of = [&](Vec3 d) { return a[2] == 1 ? mirror_ball(safe_normalize(d)) : equirectangular(safe_normalize(d)); };
  TextureLookup at = lookup_at(uv_of(s.v(a[4])), uv_of(s.v(a[5])), uv_of(s.v(a[6])), a[2] == 0);
  float rgba[4];
  image_lookup(s, a[0], at, a[1], 0, a[3] != 0, rgba);
  s.set(a[7], Vec3(rgba[0], rgba[1], rgba[2]));
  s.set(a[8], rgba[3]);
}

constexpr OpDef kImage{"image_texture", "ippppfvvvVF", op_image_texture, true, kInterpolations};
constexpr OpDef kEnvironment{"environment_texture", "ipppvvvVF", op_environment_texture, true, kInterpolations};
constexpr const OpDef* kOps[] = {&kImage, &kEnvironment};

}  // namespace

std::span<const OpDef* const> image_ops() { return kOps; }

}  // namespace morpho
