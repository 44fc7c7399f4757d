#include "render/bsdf/shading_context.h"

namespace morpho {

Rgb ShadingContext::reduced_film(int film, SpectralReduction reduction, float c, float thickness_scale) const {
  if (reduction == SpectralReduction::ThreeWavelengths) {
    float r[3];
    scene_->film_rgb3(film).reflectance(c, std::span<float>(r, 3), thickness_scale);
    return Rgb(r[0], r[1], r[2]);
  }
  // Integrated against the CMFs under D65 (Cycles 4.2 style): rgb = sum_i R(l_i) w_i.
  const PreparedThinFilm& prepared = scene_->film_integrated(film);
  float values[kMaxSpectralSamples];
  prepared.reflectance(c, {values, prepared.value_count()}, thickness_scale);
  const std::span<const Rgb> w = scene_->integration_weights();
  Rgb sum;
  for (size_t i = 0; i < w.size(); ++i) sum += w[i] * values[i];
  return sum;
}

}  // namespace morpho
