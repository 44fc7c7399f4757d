#include "render/integrators/transparency.h"

#include "shading/hit_context.h"

namespace morpho {

bool scene_has_transparency(const Scene& scene) {
  for (const Material* m : scene.shading_materials()) {
    for (const Element& e : m->elements) {
      if (std::holds_alternative<TransparentElement>(e)) return true;
    }
  }
  return false;
}

Rgb shadow_transmittance(const Scene& scene, Ray shadow, int max_crossings, RayCounters& counters) {
  // Its own scratch: the vertex that casts the shadow (and the Whitted tracer's shallower ones)
  // keep their per-hit materials.
  thread_local ShadingScratch scratch;
  Rgb transmittance(1.0f);
  for (int crossing = 0;; ++crossing) {
    Hit hit;
    if (!scene.embree().intersect(shadow, hit)) return transmittance;
    SurfacePoint sp;
    if (crossing >= max_crossings || !surface_point_from_hit(scene, shadow, hit, sp)) return {};
    apply_material_inputs(scene, shadow, false, sp, scratch);
    transmittance = transmittance * sp.material->transparency;
    if (transmittance.is_black()) return {};
    // On past the surface, for what is left of the segment.
    const Vec3 origin = sp.offset_origin(shadow.direction);
    shadow.t_max -= length(origin - shadow.origin);
    shadow.origin = origin;
    if (!(shadow.t_max > 0.0f)) return transmittance;
    ++counters.shadow;
  }
}

}  // namespace morpho
