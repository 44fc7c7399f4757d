// The camera hit's normals as the path integrator's hit set-up made them (render/surface_point.h),
// handed to the data passes (render/data_passes.h) with the sample's PassContributions, so that the
// Normal pass does not look the triangle up and carry its normals to world space a second time.
#pragma once

#include "base/math.h"

namespace morpho {

struct CameraHitNormals {
  bool set = false;  // the integrator built the camera hit's point (else the data passes make their own)
  Vec3 n;   // Cycles' sd->N (SurfacePoint::n_interpolated): the interpolated normal, on the ray's side
  Vec3 ng;  // SurfacePoint::ng: the normalised cross product of the world-space edges, on the same side
};

}  // namespace morpho
