#include "shading/hit_context.h"

#include <cmath>

namespace morpho {

ShadingContext shading_context_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, const SurfacePoint& sp,
                                        bool camera_ray) {
  ShadingContext c;
  const PreparedInstance& inst = scene.instances()[hit.instance];
  const TriangleMesh& mesh = *inst.mesh;
  c.instance = &inst;
  c.mesh = &mesh;
  c.triangle = hit.triangle;
  c.u = hit.u;
  c.v = hit.v;
  c.p = sp.p;
  c.ng = sp.ng;
  c.incoming = sp.wo;
  c.backfacing = !sp.front;
  c.camera_ray = camera_ray;
  c.ray_origin = ray.origin;

  Vec3 p0, p1, p2;
  mesh.triangle_vertices(hit.triangle, p0, p1, p2);
  const Vec3 ng_object = cross(p1 - p0, p2 - p0);
  // Cycles' sd->N: the interpolated normal, flipped with the face for backfacing hits (without
  // the integrator's turn towards the viewer).
  Vec3 n = normalize(inst.normal_to_world(mesh.shading_normal(hit.triangle, hit.u, hit.v, ng_object)));
  if (!is_finite(n)) n = sp.ng;
  else if (!sp.front) n = -n;
  c.n = n;

  // Gradients of the barycentrics over the world-space triangle, for attributes at offsets.
  const Vec3 e1 = inst.world_from_object.vector(p1 - p0), e2 = inst.world_from_object.vector(p2 - p0);
  const Vec3 normal = cross(e1, e2);
  const float area2 = dot(normal, normal);
  if (area2 > 0.0f) {
    c.du_dp = cross(e2, normal) / area2;
    c.dv_dp = cross(normal, e1) / area2;
  }
  if (scene.has_camera()) {
    c.camera = &scene.camera();
    c.footprint = scene.camera().pixel_footprint(sp.p);
  }
  c.set_offsets();
  return c;
}

ShadingContext shading_context_for_world(const Scene& scene, const Ray& ray, bool camera_ray) {
  ShadingContext c;
  c.background = true;
  c.camera_ray = camera_ray;
  c.ray_origin = ray.origin;
  const Vec3 d = normalize(ray.direction);
  c.p = d;
  c.n = c.ng = c.incoming = -d;
  if (scene.has_camera()) {
    c.camera = &scene.camera();
    // A pixel's angular size: the footprint of a direction on the unit sphere.
    c.footprint = scene.camera().orthographic() ? 0.0f : scene.camera().pixel_footprint(scene.camera().position() + d);
  }
  c.set_offsets();
  return c;
}

}  // namespace morpho
