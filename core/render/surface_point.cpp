#include "render/surface_point.h"

#include <algorithm>
#include <cmath>

#include "base/limits.h"
#include "render/scene.h"

namespace morpho {

bool surface_point_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  const PreparedInstance& inst = scene.instances()[hit.instance];
  // Where the triangle was at the ray's time (motion blur; the static placement otherwise).
  const TriangleAtTime tri = inst.triangle_at(hit.triangle, ray.time);
  const Vec3 p0 = tri.p0, p1 = tri.p1, p2 = tri.p2;
  const Vec3 ng_object = tri.ng_object;
  const float w = 1.0f - hit.u - hit.v;
  sp.p = p0 * w + p1 * hit.u + p2 * hit.v;
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const Vec3 ng_raw = cross(e1, e2);
  // Non-finite or beyond the coordinate limit (a vertex array changed after add_mesh): no
  // ray may start there (Embree rejects origins beyond ~1.8e18).
  const float extent = std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z)});
  if (!(dot(ng_raw, ng_raw) > 0.0f) || !(extent <= limits::kMaxCoordinate)) return false;
  const Vec3 ng = normalize(ng_raw);
  // The shading normal goes through the normal matrix, as the corner normals are object space.
  Vec3 ns = normalize(tri.normal_to_world(inst.mesh->shading_normal(hit.triangle, hit.u, hit.v, ng_object)));
  if (!is_finite(ns)) ns = ng;

  sp.wo = -normalize(ray.direction);
  sp.front = dot(ng, sp.wo) >= 0.0f;
  sp.ng = sp.front ? ng : -ng;
  const Vec3 n_interpolated = sp.front ? ns : -ns;  // Cycles' sd->N, before the turns below
  if (dot(ns, ng) < 0.0f) ns = -ns;  // corner normals pointing against the face
  sp.ns = sp.front ? ns : -ns;
  if (dot(sp.ns, sp.wo) <= 0.0f) sp.ns = sp.ng;  // interpolated normal facing away from the viewer
  const float scale = std::max({std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z), 1.0f});
  sp.offset = 2e-5f * scale;
  sp.material = inst.material(inst.mesh->material_slot(hit.triangle));
  sp.instance = hit.instance;
  sp.triangle = hit.triangle;
  sp.u = hit.u;
  sp.v = hit.v;
  // Only a node program reads them (shader_globals_from_hit): plain materials skip the stores.
  if (sp.material->program) {
    sp.n_interpolated = n_interpolated;
    sp.edge1 = e1;
    sp.edge2 = e2;
  }

  // Hanika 2021, "Hacking the Shadow Terminator" (Ray Tracing Gems II, ch. 4): project p onto the
  // tangent plane of each vertex normal it lies below and interpolate, so shadow rays of coarse
  // smooth-shaded meshes leave from the curved surface the normals describe, not the flat facet.
  sp.p_shadow = sp.p;
  if (inst.terminator_offset > 0.0f && inst.mesh->has_normals()) {
    const Vec3 corners[3] = {p0, p1, p2};
    const float bary[3] = {w, hit.u, hit.v};
    Vec3 shift;
    for (int c = 0; c < 3; ++c) {
      Vec3 n = normalize(tri.normal_to_world(inst.mesh->corner_normal(hit.triangle, c)));
      if (!is_finite(n)) continue;
      if (dot(n, sp.ng) < 0.0f) n = -n;
      shift -= n * (std::min(0.0f, dot(sp.p - corners[c], n)) * bary[c]);
    }
    if (is_finite(shift)) sp.p_shadow = sp.p + shift * inst.terminator_offset;
  }
  return true;
}

}  // namespace morpho
