#include "shading/hit_context.h"

#include <cmath>

namespace morpho {

ShaderGlobals shader_globals_from_hit(const Scene& scene, const Ray& ray, const SurfacePoint& sp, bool camera_ray) {
  ShaderGlobals c;
  const PreparedInstance& inst = scene.instances()[sp.instance];
  c.instance = &inst;
  c.mesh = inst.mesh;
  c.triangle = sp.triangle;
  c.u = sp.u;
  c.v = sp.v;
  c.p = sp.p;
  c.ng = sp.ng;
  c.incoming = sp.wo;
  c.backfacing = !sp.front;
  c.camera_ray = camera_ray;
  c.ray_origin = ray.origin;
  // Cycles' sd->N, from the triangle where it was at the ray's time (motion blur), as
  // surface_point_from_hit looked it up. (Object-space coordinates and transforms of the
  // operations still use the frame's placement.)
  c.n = sp.n_interpolated;

  // Gradients of the barycentrics over the world-space triangle, for attributes at offsets.
  const Vec3 e1 = sp.edge1, e2 = sp.edge2;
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

ShaderGlobals shader_globals_for_world(const Scene& scene, const Ray& ray, bool camera_ray) {
  ShaderGlobals c;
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

namespace morpho {

void apply_material_inputs(const Scene& scene, const Ray& ray, bool camera_ray, SurfacePoint& sp, ShadingScratch& scratch) {
  if (!sp.material->program) return;
  const ShadingInputs in = evaluate_material_inputs(*sp.material, shader_globals_from_hit(scene, ray, sp, camera_ray), scratch);
  sp.material = in.material;
  const bool differs = in.normal.x != sp.ns.x || in.normal.y != sp.ns.y || in.normal.z != sp.ns.z;
  if (in.has_normal && dot(in.normal, sp.wo) > 0.0f && differs) {
    sp.ns_smooth = sp.ns;
    sp.bumped = true;
    sp.ns = in.normal;
  }
}

Rgb world_rgb_towards(const Scene& scene, Vec3 origin, Vec3 direction, bool camera_ray) {
  const ShaderProgram* program = scene.world_program();
  if (program == nullptr) return scene.world_radiance();
  thread_local ShadingScratch scratch;
  return evaluate_world_program(*program, scene.world_radiance_slot(),
                                shader_globals_for_world(scene, {origin, direction, 0.0f, 1e30f}, camera_ray), scratch);
}

}  // namespace morpho
