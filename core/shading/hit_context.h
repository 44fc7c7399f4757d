// The shading context of a mesh hit and of a world direction, as the integrator builds them for
// shader programs.
#pragma once

#include "geometry/embree_scene.h"
#include "render/integrator.h"
#include "render/scene.h"
#include "shading/shading_context.h"

namespace morpho {

// `camera_ray`: the hit is seen directly by the camera.
ShadingContext shading_context_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, const SurfacePoint& sp,
                                        bool camera_ray);
// The world seen along `direction` (Cycles' background shader data: P = D, N = Ng = I = -D).
ShadingContext shading_context_for_world(const Scene& scene, const Ray& ray, bool camera_ray);

}  // namespace morpho
