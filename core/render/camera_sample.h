// The camera sample of one camera ray: where in the pixel, where on the lens, when in the
// shutter, each read from its named dimension of the pixel's sample stream (render/sample_stream.h:
// kFilmDimension, kLensDimension, kTimeDimension), stratified like every other dimension.
#pragma once

#include "render/camera.h"
#include "render/sample_stream.h"

namespace morpho {

// `Sampler` has get(dimension) -> Vec2 and get_1d(dimension) -> float (SampleStream).
template <class Sampler>
CameraSample draw_camera_sample(const Sampler& samples, const Camera& camera) {
  CameraSample s;
  s.film = samples.get(kFilmDimension);
  if (camera.has_aperture()) s.lens = samples.get(kLensDimension);
  if (camera.time_sampled()) s.time = samples.get_1d(kTimeDimension);
  return s;
}

}  // namespace morpho
