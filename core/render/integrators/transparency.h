// Transparent surfaces (Blender's Transparent BSDF, Principled Alpha) along rays: whether a scene
// has any, and what a shadow ray keeps after crossing them (Cycles' transparent shadows,
// kernel/integrator/intersect_shadow.h: the shadow's throughput times each crossed surface's
// transparency, opaque past transparent_max_bounces crossings).
#pragma once

#include "base/rgb.h"
#include "geometry/embree_scene.h"
#include "render/integrators/integrator_types.h"
#include "render/scene.h"

namespace morpho {

// Whether any material of the scene has a transparent element (constant or driven per hit).
bool scene_has_transparency(const Scene& scene);

// What reaches the end of `shadow` (a unit direction; t_max its length): 1 when nothing is in the
// way, the product of the transparencies of the surfaces it crosses (their node inputs evaluated
// at each crossing, so an alpha-textured leaf casts a leaf-shaped shadow), 0 at an opaque
// surface or at the (max_crossings + 1)-th transparent one.
Rgb shadow_transmittance(const Scene& scene, Ray shadow, int max_crossings, RayCounters& counters);

}  // namespace morpho
