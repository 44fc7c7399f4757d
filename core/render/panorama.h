// Cycles 3.4's panoramic projections (camera.data.cycles.panorama_type; Cycles
// kernel/camera/projection.h), both ways: a film position to a direction for rendering, and the
// inverse for tests and tools.
//
// Coordinates are Cycles' panorama camera space: +X is the direction the image centre looks at,
// +Y is to the left, +Z is up (the camera maps them onto Blender's camera axes; the mirror ball
// looks along -Y, see Camera). Film positions (u, v) are in [0, 1] over the view plane, u to the
// right and v UP from the bottom edge, as Cycles' raster space.
#pragma once

#include "base/math.h"

namespace morpho {

enum class PanoramaType {
  Equirectangular,
  FisheyeEquidistant,
  FisheyeEquisolid,
  FisheyeLensPolynomial,
  MirrorBall,
  EquiangularCubemapFace,  // one face of an equi-angular cube map (90 degrees each way)
};

struct PanoramaDesc {
  PanoramaType type = PanoramaType::Equirectangular;
  float fisheye_fov = kPi;        // rad: equidistant and polynomial field of view, equisolid cut-off
  float fisheye_lens_mm = 10.5f;  // equisolid focal length
  float latitude_min = -0.5f * kPi, latitude_max = 0.5f * kPi;  // rad, equirectangular
  float longitude_min = -kPi, longitude_max = kPi;               // rad, equirectangular
  // Lens polynomial: theta = -(k0 + k1 r + k2 r^2 + k3 r^3 + k4 r^4), r in mm on the sensor.
  float polynomial[5] = {-1.1735143712967577e-05f, -0.019988736953434998f, -3.3525322965709175e-06f,
                         3.099275275886036e-06f, -2.6064646454854524e-08f};  // Cycles' defaults
};

class Panorama {
 public:
  // sensor_width/height_mm: the fitted sensor (Cycles sets it for equisolid and polynomial from
  // the sensor fit; equidistant, equirectangular and mirror ball ignore it).
  Panorama(const PanoramaDesc& desc, float sensor_width_mm, float sensor_height_mm);

  const PanoramaDesc& desc() const { return desc_; }
  // Unit direction for film position uv, or false outside the lens (a fisheye's circle, the
  // mirror ball's disk): Cycles renders nothing there.
  bool direction_from_uv(Vec2 uv, Vec3& direction) const;
  // The film position a direction lands on; false where no film position sees it (outside the
  // field of view, an empty latitude or longitude range, straight behind a mirror ball).
  bool uv_from_direction(Vec3 direction, Vec2& uv) const;

 private:
  float polynomial_theta(float r) const;
  PanoramaDesc desc_;
  float sensor_width_ = 36.0f, sensor_height_ = 24.0f;
};

}  // namespace morpho
