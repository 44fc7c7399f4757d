// A ray's hit turned into what shading needs: position, normals facing the incoming ray's side,
// the material and the ray offsets. The camera/motion-blur work changes how it is built (time,
// differentials); shading only reads the result.
#pragma once

#include "base/math.h"
#include "geometry/embree_scene.h"
#include "render/material.h"

namespace morpho {

class Scene;

// A Vec3 kept in a struct without a default value (Vec3's members default to zero).
struct StoredVec3 {
  float x, y, z;
  StoredVec3& operator=(Vec3 v) {
    x = v.x;
    y = v.y;
    z = v.z;
    return *this;
  }
  operator Vec3() const { return {x, y, z}; }
};

struct SurfacePoint {
  Vec3 p;
  Vec3 ng;        // geometric normal, on the side of wo
  Vec3 ns;        // shading normal, on the side of wo
  Vec3 ns_smooth; // the interpolated normal when a Normal Map or Bump replaced ns (bumped)
  bool bumped = false;
  Vec3 wo;        // unit direction towards the ray origin
  bool front = true;  // the ray hit the side the geometric normal points to (entering glass)
  const Material* material = nullptr;
  uint32_t instance = 0, triangle = 0;  // which triangle (emissive meshes are lights)
  float u = 0.0f, v = 0.0f;  // the hit's barycentrics (Embree's: p = (1 - u - v) p0 + u p1 + v p2)
  // What shader programs read of the triangle (shader_globals_from_hit), kept from the one
  // triangle_at of this hit: Cycles' sd->N (the interpolated normal flipped with the face on a
  // back face, ng where it is degenerate, without the turn towards the viewer that ns gets) and
  // the world-space edges p1 - p0, p2 - p0 at the ray's time (the barycentrics' gradients).
  // Set only where the hit's material has a program (material->program) or the caller asks for
  // them (surface_point_with_globals_from_hit: the camera hit, for the Normal pass); unset (no
  // stores, not even zeros: every path vertex builds a SurfacePoint) otherwise.
  StoredVec3 n_interpolated;
  StoredVec3 edge1, edge2;
  float offset = 0.0f;  // ray origin offset along ng against self-intersection
  Vec3 p_shadow;        // shadow-ray origin: p moved towards the smooth surface (terminator fix)
  Vec3 offset_origin(Vec3 direction) const { return p + ng * (dot(direction, ng) >= 0.0f ? offset : -offset); }
  Vec3 shadow_origin(Vec3 direction) const { return p_shadow + ng * (dot(direction, ng) >= 0.0f ? offset : -offset); }
};

// Builds the shading point of a hit: world-space position and normals (facing the ray's side),
// material, ray offset, and what the hit's shader globals need (barycentrics, sd->N, edges), so
// the triangle is looked up once per hit. False for hits that cannot be shaded (degenerate
// triangle).
// A static instance's hit is set up in SSE registers where the target has them, with the floats
// of surface_point_from_triangle bit for bit.
bool surface_point_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp);
// The same, with n_interpolated and the edges set whatever the material (the camera hit's normals
// for the data passes: render/camera_hit_normals.h).
bool surface_point_with_globals_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp);
// The same from PreparedInstance::triangle_at, in scalar code: the path of moving instances, and
// the reference the SSE path is tested against.
bool surface_point_from_triangle(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp);

}  // namespace morpho
