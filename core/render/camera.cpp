#include "render/camera.h"

#include <cmath>

#include "base/error.h"

namespace morpho {

int scaled_resolution(int resolution, int percentage) {
  return int((int64_t(resolution) * percentage) / 100);
}

Camera::Camera(const CameraDesc& desc) : desc_(desc) {
  width_ = scaled_resolution(desc.resolution_x, desc.resolution_percentage);
  height_ = scaled_resolution(desc.resolution_y, desc.resolution_percentage);
  if (width_ < 1 || height_ < 1) {
    throw InputError("camera: the render resolution is " + std::to_string(width_) + " x " + std::to_string(height_) +
                     " pixels; it must be at least 1 x 1");
  }
  if (!(desc.pixel_aspect_x > 0.0f) || !(desc.pixel_aspect_y > 0.0f)) {
    throw InputError("camera: pixel aspect must be positive");
  }
  if (desc.projection == Projection::Perspective && !(desc.lens_mm > 0.0f)) {
    throw InputError("camera: focal length must be positive");
  }
  if (desc.projection == Projection::Orthographic && !(desc.ortho_scale > 0.0f)) {
    throw InputError("camera: orthographic scale must be positive");
  }
  if (!(desc.clip_end > desc.clip_start) || desc.clip_start < 0.0f) {
    throw InputError("camera: clip end must be greater than clip start (and clip start not negative)");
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

CameraDesc camera_at_resolution_divider(const CameraDesc& desc, int divider) {
  const Camera full(desc);
  if (divider <= 1) return desc;
  CameraDesc out = desc;
  out.resolution_x = (full.width() + divider - 1) / divider;
  out.resolution_y = (full.height() + divider - 1) / divider;
  out.resolution_percentage = 100;
  // Horizontal fit: the view plane's width is sensor/lens (or the ortho scale) and both shifts
  // are in units of it; the pixel aspect carries the height (BKE_camera_params_compute_viewplane).
  const float width = full.view_xmax() - full.view_xmin(), height = full.view_ymax() - full.view_ymin();
  out.sensor_fit = SensorFit::Horizontal;
  if (desc.projection == Projection::Perspective) out.lens_mm = out.sensor_width_mm / width;
  else out.ortho_scale = width;
  out.shift_x = 0.5f * (full.view_xmin() + full.view_xmax()) / width;
  out.shift_y = 0.5f * (full.view_ymin() + full.view_ymax()) / width;
  out.pixel_aspect_x = 1.0f;
  out.pixel_aspect_y = (height / width) * float(out.resolution_x) / float(out.resolution_y);
  return out;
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
