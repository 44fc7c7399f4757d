// Blender's lamps as the path integrator samples and hits them, with the densities MIS needs
// (Cycles 3.4 kernel/light/light.h: light_sample, lights_intersect, light_sample_from_intersection):
//   point, spot: radius 0 is a delta light; radius r > 0 is a disk of radius r facing the shading
//     point, radiance I / (pi r^2) (times the spot's attenuation), hit from either side;
//   sun: angle 0 is a delta direction; an angle makes a disk of radius tan(angle / 2) at unit
//     distance, radiance E / (pi tan^2) / cos^3 (Cycles' distant light), seen by rays that miss;
//   area: square, rectangle, disk or ellipse, radiance P / (4 A) from the front (-Z) side.
// Every sample is uniform in area on the light (uniform on the sun's tangent disk), so its solid
// angle density is t^2 / (A cos_light).
#pragma once

#include "render/light.h"

namespace morpho {

struct LampSample {
  Vec3 wi;                // unit direction from the shading point
  float distance = 0.0f;  // to the sampled point; infinity for the sun
  float pdf = 0.0f;       // solid angle density; 0 for a delta light
  // Multiplies the lamp's premultiplied colour (Light::rgb(), or its spectrum): the radiance
  // arriving along wi, or for a delta light the irradiance factor (I cos / t^2 without the cos).
  float emission = 0.0f;
  bool delta = false;
};

// A sample of the lamp seen from p; false where it sends nothing (behind an area light, outside a
// spot cone, zero size or power).
bool sample_lamp(const Light& light, Vec3 p, Vec2 u, LampSample& out);

// The ray (origin o, unit direction d) against the lamp, nearer than t_max: distance, radiance
// scale and the density sample_lamp() would have had for that direction. The sun is tested by
// rays that miss every surface (t_max infinite). Delta lights are never hit.
bool intersect_lamp(const Light& light, Vec3 o, Vec3 d, float t_max, LampSample& out);

// Emitted power (RGB mean) for choosing between lights; infinite lights scale with the scene's
// bounding radius.
float lamp_power(const Light& light, float scene_radius);

}  // namespace morpho
