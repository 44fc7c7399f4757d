#include "render/panorama.h"

#include <cmath>

namespace morpho {
namespace {

// A direction theta off the +X axis towards the film offset (a, b) (a right = -Y, b up = +Z) of
// length r: the common form of the fisheye projections.
Vec3 off_axis(float theta, float a, float b, float r) {
  const float s = std::sin(theta);
  if (!(r > 0.0f)) return {std::cos(theta), 0.0f, 0.0f};
  return {std::cos(theta), -s * a / r, s * b / r};
}

// The inverse: polar angle off +X and the unit film offset (a, b) of a unit direction.
float polar_angle(Vec3 d, float& a, float& b) {
  const float side = std::sqrt(d.y * d.y + d.z * d.z);
  if (side > 0.0f) {
    a = -d.y / side;
    b = d.z / side;
  } else {
    a = b = 0.0f;
  }
  return std::atan2(side, d.x);
}

}  // namespace

Panorama::Panorama(const PanoramaDesc& desc, float sensor_width_mm, float sensor_height_mm)
    : desc_(desc), sensor_width_(sensor_width_mm), sensor_height_(sensor_height_mm) {}

float Panorama::polynomial_theta(float r) const {
  const float* k = desc_.polynomial;
  return -(k[0] + r * (k[1] + r * (k[2] + r * (k[3] + r * k[4]))));
}

bool Panorama::direction_from_uv(Vec2 uv, Vec3& d) const {
  switch (desc_.type) {
    case PanoramaType::Equirectangular: {
      // Longitude grows to the right from longitude_min, latitude upwards from latitude_min.
      const float longitude = desc_.longitude_min + (desc_.longitude_max - desc_.longitude_min) * uv.x;
      const float latitude = desc_.latitude_min + (desc_.latitude_max - desc_.latitude_min) * uv.y;
      const float c = std::cos(latitude);
      d = {c * std::cos(longitude), -c * std::sin(longitude), std::sin(latitude)};
      return true;
    }
    case PanoramaType::FisheyeEquidistant: {
      // The unit disk inscribed in the view plane (the sensor is ignored); angle grows linearly
      // with the radius up to half the field of view at the rim.
      const float a = 2.0f * uv.x - 1.0f, b = 2.0f * uv.y - 1.0f;
      const float r = std::sqrt(a * a + b * b);
      if (r > 1.0f) return false;
      d = off_axis(0.5f * r * desc_.fisheye_fov, a, b, r);
      return true;
    }
    case PanoramaType::FisheyeEquisolid: {
      // r = 2 f sin(theta / 2) on the sensor, cut off at half the field of view.
      const float a = (uv.x - 0.5f) * sensor_width_, b = (uv.y - 0.5f) * sensor_height_;
      const float r = std::sqrt(a * a + b * b);
      const float f = desc_.fisheye_lens_mm;
      if (r > 2.0f * f * std::sin(0.25f * desc_.fisheye_fov)) return false;
      d = off_axis(2.0f * std::asin(clamp(r / (2.0f * f), -1.0f, 1.0f)), a, b, r);
      return true;
    }
    case PanoramaType::FisheyeLensPolynomial: {
      const float a = (uv.x - 0.5f) * sensor_width_, b = (uv.y - 0.5f) * sensor_height_;
      const float r = std::sqrt(a * a + b * b);
      const float theta = polynomial_theta(r);
      if (!(std::abs(theta) <= 0.5f * desc_.fisheye_fov)) return false;  // NaN too: no ray
      d = off_axis(theta, a, b, r);
      return true;
    }
    case PanoramaType::MirrorBall: {
      // The image is a unit mirror ball seen orthographically from -Y: the ball's normal at the
      // film position reflects the view ray, so the centre looks straight back along -Y.
      const float x = 2.0f * uv.x - 1.0f, z = 2.0f * uv.y - 1.0f;
      if (x * x + z * z > 1.0f) return false;
      const Vec3 n(x, -std::sqrt(std::max(0.0f, 1.0f - x * x - z * z)), z);
      const Vec3 incoming(0.0f, -1.0f, 0.0f);
      d = n * (2.0f * dot(n, incoming)) - incoming;
      return true;
    }
    case PanoramaType::EquiangularCubemapFace: {
      // Angles, not tangents, are uniform over the face: 90 degrees across each axis.
      const float a = std::tan((1.0f - uv.x) * 0.5f * kPi - 0.25f * kPi);
      const float b = std::tan(uv.y * 0.5f * kPi - 0.25f * kPi);
      d = normalize(Vec3(1.0f, a, b));
      return true;
    }
  }
  return false;
}

bool Panorama::uv_from_direction(Vec3 d, Vec2& uv) const {
  const float len = length(d);
  if (!(len > 0.0f)) return false;
  d = d / len;
  switch (desc_.type) {
    case PanoramaType::Equirectangular: {
      const float range_lon = desc_.longitude_max - desc_.longitude_min;
      const float range_lat = desc_.latitude_max - desc_.latitude_min;
      if (range_lon == 0.0f || range_lat == 0.0f) return false;
      uv = {(std::atan2(-d.y, d.x) - desc_.longitude_min) / range_lon,
            (std::asin(clamp(d.z, -1.0f, 1.0f)) - desc_.latitude_min) / range_lat};
      return true;
    }
    case PanoramaType::FisheyeEquidistant: {
      float a, b;
      const float r = 2.0f * polar_angle(d, a, b) / desc_.fisheye_fov;
      if (r > 1.0f) return false;
      uv = {0.5f + 0.5f * r * a, 0.5f + 0.5f * r * b};
      return true;
    }
    case PanoramaType::FisheyeEquisolid: {
      float a, b;
      const float theta = polar_angle(d, a, b);
      if (theta > 0.5f * desc_.fisheye_fov) return false;
      const float r = 2.0f * desc_.fisheye_lens_mm * std::sin(0.5f * theta);
      uv = {0.5f + r * a / sensor_width_, 0.5f + r * b / sensor_height_};
      return true;
    }
    case PanoramaType::FisheyeLensPolynomial: {
      float a, b;
      const float theta = polar_angle(d, a, b);
      if (theta > 0.5f * desc_.fisheye_fov) return false;
      // Solve polynomial_theta(r) = theta for the radius: Newton from the linear term's root
      // (the polynomial is monotonic over a lens's field of view).
      const float* k = desc_.polynomial;
      float r = k[1] != 0.0f ? (-theta - k[0]) / k[1] : 0.0f;
      for (int i = 0; i < 30; ++i) {
        const float f = polynomial_theta(r) - theta;
        const float df = -(k[1] + r * (2.0f * k[2] + r * (3.0f * k[3] + r * 4.0f * k[4])));
        if (df == 0.0f) break;
        const float step = f / df;
        r -= step;
        if (std::abs(step) <= 1e-7f * std::max(1.0f, std::abs(r))) break;
      }
      if (r < 0.0f && r > -1e-2f) r = 0.0f;  // the centre, where k0 leaves a hair of angle
      if (!(r >= 0.0f) || std::abs(polynomial_theta(r) - theta) > 1e-4f) return false;
      uv = {0.5f + r * a / sensor_width_, 0.5f + r * b / sensor_height_};
      return true;
    }
    case PanoramaType::MirrorBall: {
      // The ball's normal halves the angle between the reflected direction and the view back.
      const Vec3 h(d.x, d.y - 1.0f, d.z);
      const float hl = length(h);
      if (!(hl > 1e-6f)) return false;  // straight behind the ball
      uv = {0.5f * (h.x / hl + 1.0f), 0.5f * (h.z / hl + 1.0f)};
      return true;
    }
    case PanoramaType::EquiangularCubemapFace: {
      if (!(d.x > 0.0f)) return false;
      uv = {1.0f - (std::atan2(d.y, d.x) * 2.0f / kPi + 0.5f), std::atan2(d.z, d.x) * 2.0f / kPi + 0.5f};
      return true;
    }
  }
  return false;
}

}  // namespace morpho
