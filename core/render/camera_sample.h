// The camera's sample dimensions: where in the pixel, where on the lens, when in the shutter
// (Cycles' PRNG_FILTER_U/V, PRNG_LENS_U/V, PRNG_TIME). Each is a stratified dimension of the
// pixel's sample stream like every other (integrator.h, SampleStream); lens and time are drawn
// only when the camera has an aperture / something moves, so a static pinhole render draws
// exactly what it drew before depth of field and motion blur existed.
#pragma once

#include <cstdint>

#include "render/camera.h"

namespace morpho {

inline constexpr uint32_t kFilterDimension = 0;     // 2D: position inside the pixel
inline constexpr uint32_t kLensDimension = 0xfffeu;  // 2D: point on the aperture
inline constexpr uint32_t kTimeDimension = 0xfffdu;  // 1D: time within the shutter

// `Sampler` has get(dimension) -> Vec2 and get_1d(dimension) -> float (SampleStream).
template <class Sampler>
CameraSample draw_camera_sample(const Sampler& samples, const Camera& camera) {
  CameraSample s;
  s.film = samples.get(kFilterDimension);
  if (camera.has_aperture()) s.lens = samples.get(kLensDimension);
  if (camera.time_sampled()) s.time = samples.get_1d(kTimeDimension);
  return s;
}

}  // namespace morpho
