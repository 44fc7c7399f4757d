// The "auto" spectral setting: model no more than the scene needs. Before a render, the
// scene's own light x reflectance pairs (every light and the world, in the spectral form the
// render would use; every spectral reflectance, films at several angles of incidence; where a
// colour is upsampled per hit, from a texture, the steepest Jakob-Hanika sigmoids any sRGB
// colour gives, those of the cube's saturated corners and edge midpoints) are
// pushed through each candidate representation and compared with a 1 nm reference; the
// cheapest candidate whose worst CIEDE2000 error stays within the tolerance wins.
//
// What makes a scene expensive is visible in the pairs: a thick film's optical path difference
// puts fringes closer than a coarse grid can resolve (a fine grid, or bin-averaged film
// reflectance, is then needed); a spiky light needs its lines resolved (the composite
// representation puts spikes exactly there); smooth gold or pigments need few bins.
#pragma once

#include <string>

#include "render/render_settings.h"
#include "render/scene.h"

namespace morpho {

struct SpectralChoice {
  SpectralSettings settings;   // a deterministic representation (Sampled or Composite)
  double predicted_delta_e = 0.0;  // its worst error over the pairs
  int pairs = 0;
  std::string reason;          // for the stats line
};

// `scene` must be prepared for shading (Scene::prepare_shading) so the mode's rewrites are in.
SpectralChoice choose_spectral_settings(const Scene& scene, const RenderSettings& settings);

}  // namespace morpho
