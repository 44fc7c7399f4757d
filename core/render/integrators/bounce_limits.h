// Cycles 3.4's bounce counting (kernel/integrator/path_state.h, path_state_next; the kernel keeps
// each user cap + 1, scene/integrator.cpp): after every scattering event the total count and the
// event's own kind count go up; once either passes its cap the path only takes the emission of
// the next surface, lamp or world it reaches (PATH_RAY_TERMINATE_AFTER_TRANSPARENT), then ends.
// Glossy counts glossy and perfectly specular reflection; transmission counts every refraction.
// Russian roulette starts at vertices past bounce min_light_bounces + 1, with survival
// probability min(1, sqrt(max throughput)) (path_state_continuation_probability).
#pragma once

#include <algorithm>
#include <cmath>

#include "base/rgb.h"
#include "render/bsdf/lobe.h"
#include "render/render_settings.h"

namespace morpho {

struct PathBounces {
  int bounce = 0, diffuse = 0, glossy = 0, transmission = 0, transparent = 0;
  bool terminate_after_next_hit = false;  // a bounce cap: transparent surfaces are still passed
  bool terminate_on_next_surface = false;  // the transparent cap (Cycles' PATH_RAY_TERMINATE_ON_NEXT_SURFACE)

  // A pass straight through a transparent surface: not a scattering event (Cycles'
  // LABEL_TRANSPARENT), counted against transparent_max_bounces alone.
  void next_transparent(const LightPathSettings& limits) {
    if (++transparent > limits.transparent_max_bounces) terminate_on_next_surface = true;
  }

  // Counts the event sampled at a vertex (LobeFlags of the BSDF sample).
  void next(uint8_t event, const LightPathSettings& limits) {
    ++bounce;
    if (bounce > limits.max_bounces) terminate_after_next_hit = true;
    if (event & kLobeTransmission) {
      if (++transmission > limits.transmission_bounces) terminate_after_next_hit = true;
    } else if (event & kLobeDiffuse) {
      if (++diffuse > limits.diffuse_bounces) terminate_after_next_hit = true;
    } else {
      if (++glossy > limits.glossy_bounces) terminate_after_next_hit = true;
    }
  }
};

// Cycles' continuation probability at a vertex reached after `bounce` scattering events.
inline float continuation_probability(int bounce, Rgb throughput, const LightPathSettings& limits) {
  if (bounce <= limits.min_light_bounces + 1) return 1.0f;
  const float m = std::max({std::abs(throughput.r), std::abs(throughput.g), std::abs(throughput.b)});
  return std::min(1.0f, std::sqrt(m));
}

}  // namespace morpho
