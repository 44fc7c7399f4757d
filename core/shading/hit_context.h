// The shader globals of a mesh hit and of a world direction, as the integrators build them for
// shader programs, and the two calls the integrators make: the material as seen at a hit, and
// the world's radiance towards a direction.
#pragma once

#include "geometry/embree_scene.h"
#include "render/scene.h"
#include "render/surface_point.h"
#include "shading/material_inputs.h"
#include "shading/shader_globals.h"

namespace morpho {

// The shader globals of the hit `sp` was built from (surface_point_from_hit carries the triangle's
// barycentrics, sd->N and edges: no second triangle lookup). `camera_ray`: seen directly by the camera.
ShaderGlobals shader_globals_from_hit(const Scene& scene, const Ray& ray, const SurfacePoint& sp, bool camera_ray);
// The world seen along `direction` (Cycles' background shader data: P = D, N = Ng = I = -D).
ShaderGlobals shader_globals_for_world(const Scene& scene, const Ray& ray, bool camera_ray);

// Once per path vertex, right after surface_point_from_hit: when sp's material has per-hit inputs
// (a node program), sp.material becomes its copy with this point's colours, weights and
// roughness (held in `scratch`, valid until the scratch is used again) and sp.ns the program's
// normal (Normal Map, Bump) where it faces the viewer. bsdf_at() then builds every lobe of this
// vertex (next-event, continuation, MIS pdfs) from those values. Without a program: nothing.
void apply_material_inputs(const Scene& scene, const Ray& ray, bool camera_ray, SurfacePoint& sp, ShadingScratch& scratch);

// The world's RGB radiance towards `direction` from `origin`: its program per direction, or its
// constant colour. Uses its own per-thread scratch (a vertex's per-hit material stays valid).
Rgb world_rgb_towards(const Scene& scene, Vec3 origin, Vec3 direction, bool camera_ray);

}  // namespace morpho
