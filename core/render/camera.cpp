#include "render/camera.h"

#include <cmath>

#include "base/error.h"
#include "base/limits.h"

namespace morpho {

int scaled_resolution(int resolution, int percentage) {
  return int((int64_t(resolution) * percentage) / 100);
}

Camera::Camera(const CameraDesc& desc) : desc_(desc) {
  width_ = scaled_resolution(desc.resolution_x, desc.resolution_percentage);
  height_ = scaled_resolution(desc.resolution_y, desc.resolution_percentage);
  if (width_ < 1 || height_ < 1) {
    throw InputError("camera: the render resolution ('resolution_x', 'resolution_y' at 'resolution_percentage') is " +
                     std::to_string(width_) + " x " + std::to_string(height_) + " pixels; it must be at least 1 x 1");
  }
  if (width_ > limits::kMaxResolution || height_ > limits::kMaxResolution ||
      int64_t(width_) * height_ > limits::kMaxPixels) {
    throw InputError("camera: the render resolution ('resolution_x', 'resolution_y' at 'resolution_percentage') is " +
                     std::to_string(width_) + " x " + std::to_string(height_) + " pixels; at most " +
                     std::to_string(limits::kMaxResolution) + " per side and " + std::to_string(limits::kMaxPixels) +
                     " pixels in all are supported: lower the resolution");
  }
  if (!(desc.pixel_aspect_x > 0.0f) || !(desc.pixel_aspect_y > 0.0f) || !std::isfinite(desc.pixel_aspect_x) ||
      !std::isfinite(desc.pixel_aspect_y)) {
    throw InputError("camera: pixel aspect ('pixel_aspect_x', 'pixel_aspect_y') must be positive");
  }
  if (desc.projection == Projection::Perspective && !(desc.lens_mm > 0.0f && std::isfinite(desc.lens_mm))) {
    throw InputError("camera: focal length ('lens') must be positive");
  }
  if (desc.projection == Projection::Perspective &&
      !(desc.sensor_width_mm > 0.0f && desc.sensor_height_mm > 0.0f && std::isfinite(desc.sensor_width_mm) &&
        std::isfinite(desc.sensor_height_mm))) {
    throw InputError("camera: the sensor size ('sensor_width', 'sensor_height') must be positive");
  }
  if (desc.projection == Projection::Orthographic && !(desc.ortho_scale > 0.0f && desc.ortho_scale <= limits::kMaxCoordinate)) {
    throw InputError("camera: orthographic scale ('ortho_scale') must be positive and at most 1e12");
  }
  if (!(desc.clip_end > desc.clip_start) || !(desc.clip_start >= 0.0f) || !std::isfinite(desc.clip_end)) {
    throw InputError("camera: clip end ('clip_end') must be finite and greater than clip start ('clip_start', not negative)");
  }
  // Every ray starts at the camera (or on its ortho view plane): a position Embree accepts.
  for (const auto& row : desc.world_from_camera.m) {
    for (float v : row) {
      if (!(std::abs(v) <= limits::kMaxCoordinate)) {
        throw InputError("camera: 'matrix' must be finite with entries within -1e12 to 1e12");
      }
    }
  }
  const Vec3 x = desc.world_from_camera.column(0), y = desc.world_from_camera.column(1), z = desc.world_from_camera.column(2);
  if (!(length(x) > 0.0f && length(y) > 0.0f && length(z) > 0.0f) ||
      !(std::abs(dot(normalize(x), cross(normalize(y), normalize(z)))) > 1e-6f)) {
    throw InputError("camera: 'matrix' has a zero-length or degenerate axis (scale 0): the camera has no view direction");
  }

  // BKE_camera_params_compute_viewplane, with winx/winy the pixel counts and ycor the
  // pixel aspect correction.
  const float winx = float(width_), winy = float(height_);
  const float aspx = desc.pixel_aspect_x, aspy = desc.pixel_aspect_y;
  const float ycor = aspy / aspx;

  SensorFit fit = desc.sensor_fit;
  if (fit == SensorFit::Auto) fit = (aspx * winx >= aspy * winy) ? SensorFit::Horizontal : SensorFit::Vertical;
  // BKE_camera_sensor_size: AUTO and HORIZONTAL use the sensor width, VERTICAL its height.
  const float sensor_size = desc.sensor_fit == SensorFit::Vertical ? desc.sensor_height_mm : desc.sensor_width_mm;

  // Perspective view plane at unit distance (Blender's is at clip_start; only the ratio matters).
  float pixsize = desc.projection == Projection::Orthographic ? desc.ortho_scale : sensor_size / desc.lens_mm;
  const float viewfac = fit == SensorFit::Horizontal ? winx : ycor * winy;
  pixsize /= viewfac;

  float xmin = -0.5f * winx, ymin = -0.5f * ycor * winy;
  float xmax = -xmin, ymax = -ymin;
  const float dx = desc.shift_x * viewfac, dy = desc.shift_y * viewfac;
  xmin_ = (xmin + dx) * pixsize;
  xmax_ = (xmax + dx) * pixsize;
  ymin_ = (ymin + dy) * pixsize;
  ymax_ = (ymax + dy) * pixsize;

  if (!(std::abs(xmin_) <= limits::kMaxCoordinate && std::abs(xmax_) <= limits::kMaxCoordinate &&
        std::abs(ymin_) <= limits::kMaxCoordinate && std::abs(ymax_) <= limits::kMaxCoordinate && xmax_ > xmin_ &&
        ymax_ > ymin_)) {
    throw InputError("camera: the view plane of this 'lens', 'sensor_width'/'sensor_height', 'ortho_scale' and "
                     "'shift_x'/'shift_y' is degenerate or beyond +-1e12 (" +
                     std::to_string(xmin_) + " to " + std::to_string(xmax_) + " by " + std::to_string(ymin_) + " to " +
                     std::to_string(ymax_) + ")");
  }

  // Camera axes; the matrix may carry scale, which Blender ignores for the view.
  right_ = normalize(desc.world_from_camera.column(0));
  up_ = normalize(desc.world_from_camera.column(1));
  forward_ = -normalize(desc.world_from_camera.column(2));
}

Ray Camera::generate_ray(float x, float y) const {
  const float vx = xmin_ + (xmax_ - xmin_) * (x / float(width_));
  const float vy = ymax_ - (ymax_ - ymin_) * (y / float(height_));
  Ray ray;
  if (desc_.projection == Projection::Perspective) {
    const Vec3 d = right_ * vx + up_ * vy + forward_;  // z component 1 along the view axis
    const float inv_len = 1.0f / length(d);
    ray.origin = position();
    ray.direction = d * inv_len;
    // Near and far clipping are planes perpendicular to the view axis (as in Cycles).
    ray.t_min = desc_.clip_start * length(d);
    ray.t_max = desc_.clip_end * length(d);
  } else {
    ray.origin = position() + right_ * vx + up_ * vy;
    ray.direction = forward_;
    ray.t_min = desc_.clip_start;
    ray.t_max = desc_.clip_end;
  }
  return ray;
}

Vec3 Camera::cycles_camera_from_world(Vec3 p) const {
  const Vec3 d = p - position();
  return {dot(d, right_), dot(d, up_), dot(d, forward_)};
}

Vec3 Camera::ndc_from_world(Vec3 p) const {
  const Vec3 c = cycles_camera_from_world(p);
  float vx = c.x, vy = c.y;
  if (!orthographic()) {
    if (!(c.z != 0.0f)) return {};
    vx /= c.z;
    vy /= c.z;
  }
  return {(vx - xmin_) / (xmax_ - xmin_), (vy - ymin_) / (ymax_ - ymin_), 0.0f};
}

float Camera::pixel_footprint(Vec3 p) const {
  const float pixel = (xmax_ - xmin_) / float(width_);
  if (orthographic()) return pixel;
  return pixel * std::max(dot(p - position(), forward_), desc_.clip_start);
}

}  // namespace morpho
