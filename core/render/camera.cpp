#include "render/camera.h"

#include <cmath>

#include "base/error.h"
#include "base/limits.h"
#include "render/sampling.h"

namespace morpho {
namespace {

// Cycles' regular_polygon_sample: pick one of the `corners` triangles fanning out from the
// centre with the first coordinate, a uniform point in it with both; vertices at circumradius 1,
// the first edge's midpoint at angle `rotation`.
Vec2 regular_polygon_point(int corners, float rotation, Vec2 u) {
  const float n = float(corners);
  const float corner = std::floor(u.x * n);
  float a = std::sqrt(u.x * n - corner);  // barycentric weights, uniform over the triangle
  const float b = u.y * a;
  a = 1.0f - a;
  const float half = kPi / n;
  const Vec2 p((a + b) * std::cos(half), (a - b) * std::sin(half));
  const float angle = rotation + corner * 2.0f * half;
  const float c = std::cos(angle), s = std::sin(angle);
  return {c * p.x - s * p.y, s * p.x + c * p.y};
}

Vec3 axis(const Transform& t, int column) { return normalize(t.column(column)); }

// Every ray starts at the camera (or on its ortho view plane): a position Embree accepts, and
// axes that give a view direction.
void check_camera_matrix(const Transform& m, const std::string& what) {
  for (const auto& row : m.m) {
    for (float v : row) {
      if (!(std::abs(v) <= limits::kMaxCoordinate)) {
        throw InputError("camera: " + what + " must be finite with entries within -1e12 to 1e12");
      }
    }
  }
  const Vec3 x = m.column(0), y = m.column(1), z = m.column(2);
  if (!(length(x) > 0.0f && length(y) > 0.0f && length(z) > 0.0f) ||
      !(std::abs(dot(normalize(x), cross(normalize(y), normalize(z)))) > 1e-6f)) {
    throw InputError("camera: " + what + " has a zero-length or degenerate axis (scale 0): the camera has no view direction");
  }
}

}  // namespace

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
  // Panoramic cameras read the lens and the sensor too (the fisheyes' sensor, the view plane).
  if (desc.projection != Projection::Orthographic && !(desc.lens_mm > 0.0f && std::isfinite(desc.lens_mm))) {
    throw InputError("camera: focal length ('lens') must be positive");
  }
  if (desc.projection != Projection::Orthographic &&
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
  check_camera_matrix(desc.world_from_camera, "'matrix'");
  for (size_t k = 0; k < desc.motion.size(); ++k) check_camera_matrix(desc.motion[k], "'motion' key " + std::to_string(k));
  const DepthOfField& dof = desc.dof;
  if (dof.enabled) {
    if (!(dof.fstop > 0.0f) || !std::isfinite(dof.fstop)) {
      throw InputError("camera: the depth of field's f-stop ('aperture_fstop') must be positive (got " + std::to_string(dof.fstop) + ")");
    }
    if (!(dof.focus_distance > 0.0f) || !std::isfinite(dof.focus_distance)) {
      throw InputError("camera: the depth of field's focus distance ('focus_distance') must be positive (got " +
                       std::to_string(dof.focus_distance) + ")");
    }
    if (!(dof.ratio > 0.0f) || !std::isfinite(dof.ratio)) {
      throw InputError("camera: the aperture ratio ('aperture_ratio') must be positive (got " + std::to_string(dof.ratio) + ")");
    }
    // Cycles (blender/camera.cpp): the radius in scene units with the focal length taken in
    // metres, whatever the scene's unit scale; an orthographic camera has no focal length.
    aperture_radius_ = desc.projection == Projection::Orthographic ? 1.0f / (2.0f * dof.fstop)
                                                                   : desc.lens_mm * 1e-3f / (2.0f * dof.fstop);
    focus_distance_ = dof.focus_distance;
  }
  if (desc.motion.size() == 1 || desc.motion.size() > limits::kMaxMotionKeys) {
    throw InputError("camera: 'motion' needs 2 to " + std::to_string(limits::kMaxMotionKeys) + " keys (got " +
                     std::to_string(desc.motion.size()) + ")");
  }
  if (!desc.motion.empty()) motion_ = MotionTransform(desc.motion, "camera");
  shutter_ = Shutter(desc.shutter_curve);

  // BKE_camera_params_compute_viewplane, with winx/winy the pixel counts and ycor the
  // pixel aspect correction.
  const float winx = float(width_), winy = float(height_);
  const float aspx = desc.pixel_aspect_x, aspy = desc.pixel_aspect_y;
  const float ycor = aspy / aspx;

  SensorFit fit = desc.sensor_fit;
  if (fit == SensorFit::Auto) fit = (aspx * winx >= aspy * winy) ? SensorFit::Horizontal : SensorFit::Vertical;
  // BKE_camera_sensor_size: AUTO and HORIZONTAL use the sensor width, VERTICAL its height.
  const float sensor_size = desc.sensor_fit == SensorFit::Vertical ? desc.sensor_height_mm : desc.sensor_width_mm;

  if (desc.projection == Projection::Panoramic) {
    // Cycles' panoramic view plane is [0, 1]^2 moved by the shift (blender_camera_viewplane).
    xmin_ = desc.shift_x;
    xmax_ = 1.0f + desc.shift_x;
    ymin_ = desc.shift_y;
    ymax_ = 1.0f + desc.shift_y;
    // The sensor of the equisolid and polynomial fisheyes (blender_camera_sync): the fitted side
    // takes the sensor size, the other side follows the image's aspect.
    const float xratio = winx * aspx, yratio = winy * aspy;
    const bool horizontal = desc.sensor_fit == SensorFit::Auto ? xratio > yratio : desc.sensor_fit == SensorFit::Horizontal;
    const float sensor_w = horizontal ? sensor_size : sensor_size * xratio / yratio;
    const float sensor_h = horizontal ? sensor_size * yratio / xratio : sensor_size;
    const PanoramaDesc& p = desc.panorama;
    if (!(p.fisheye_fov > 0.0f) || !(p.fisheye_lens_mm > 0.0f)) {
      throw InputError("camera: the fisheye field of view and lens ('fisheye_fov', 'fisheye_lens') must be positive");
    }
    panorama_ = Panorama(p, sensor_w, sensor_h);
    panorama_valid_ = true;
  } else {
    // Perspective view plane at unit distance (Blender's is at clip_start; only the ratio matters).
    float pixsize = desc.projection == Projection::Orthographic ? desc.ortho_scale : sensor_size / desc.lens_mm;
    const float viewfac = fit == SensorFit::Horizontal ? winx : ycor * winy;
    pixsize /= viewfac;

    const float xmin = -0.5f * winx, ymin = -0.5f * ycor * winy;
    const float xmax = -xmin, ymax = -ymin;
    const float dx = desc.shift_x * viewfac, dy = desc.shift_y * viewfac;
    xmin_ = (xmin + dx) * pixsize;
    xmax_ = (xmax + dx) * pixsize;
    ymin_ = (ymin + dy) * pixsize;
    ymax_ = (ymax + dy) * pixsize;
  }

  if (!(std::abs(xmin_) <= limits::kMaxCoordinate && std::abs(xmax_) <= limits::kMaxCoordinate &&
        std::abs(ymin_) <= limits::kMaxCoordinate && std::abs(ymax_) <= limits::kMaxCoordinate && xmax_ > xmin_ &&
        ymax_ > ymin_)) {
    throw InputError("camera: the view plane of this 'lens', 'sensor_width'/'sensor_height', 'ortho_scale' and "
                     "'shift_x'/'shift_y' is degenerate or beyond +-1e12 (" +
                     std::to_string(xmin_) + " to " + std::to_string(xmax_) + " by " + std::to_string(ymin_) + " to " +
                     std::to_string(ymax_) + ")");
  }

  // Camera axes; the matrix may carry scale, which Blender ignores for the view.
  right_ = axis(desc.world_from_camera, 0);
  up_ = axis(desc.world_from_camera, 1);
  forward_ = -axis(desc.world_from_camera, 2);
}

Vec2 Camera::aperture_point(Vec2 u) const {
  const int blades = desc_.dof.blades;
  Vec2 p = blades >= 3 ? regular_polygon_point(blades, desc_.dof.rotation, u) : sample_uniform_disk(u);
  p.x /= desc_.dof.ratio;  // anamorphic bokeh
  return p;
}

Ray Camera::generate_ray(float x, float y) const {
  Ray ray;
  if (!generate_ray(x, y, Vec2{0.5f, 0.5f}, 0.5f, ray)) ray.t_min = ray.t_max = 0.0f;
  return ray;
}

bool Camera::generate_ray(float x, float y, Vec2 lens_sample, float time_sample, Ray& ray) const {
  ray.time = time_from_sample(time_sample);
  // Camera space as Cycles has it for perspective and orthographic cameras: x right, y up,
  // z forward (the view axis). Panoramic directions are converted from Cycles' panorama space.
  Vec3 right = right_, up = up_, forward = forward_, position = desc_.world_from_camera.translation();
  if (!motion_.empty()) {
    const Transform at = motion_.at(ray.time);
    right = axis(at, 0);
    up = axis(at, 1);
    forward = -axis(at, 2);
    position = at.translation();
  }
  const bool lens = aperture_radius_ > 0.0f;
  const Vec2 offset = lens ? aperture_point(lens_sample) * aperture_radius_ : Vec2{};
  Vec3 origin_c, direction_c;  // camera space (x right, y up, z forward)

  const float u = xmin_ + (xmax_ - xmin_) * (x / float(width_));
  const float v = ymax_ - (ymax_ - ymin_) * (y / float(height_));
  switch (desc_.projection) {
    case Projection::Perspective: {
      // Thin lens: the ray from the lens point through where the pinhole ray meets the plane of
      // focus, focus_distance along the view axis.
      const Vec3 pinhole(u, v, 1.0f);  // view-axis component 1
      direction_c = lens ? pinhole * focus_distance_ - Vec3(offset.x, offset.y, 0.0f) : pinhole;
      origin_c = Vec3(offset.x, offset.y, 0.0f);
      // Clipping planes perpendicular to the view axis, measured along the pinhole ray (Cycles
      // scales by 1 / cos of the pinhole ray, also for lens rays).
      const float scale = length(pinhole);
      ray.t_min = desc_.clip_start * scale;
      ray.t_max = desc_.clip_end * scale;
      break;
    }
    case Projection::Orthographic: {
      // Rays start on the near plane. A lens ray leaves from the lens point moved onto the near
      // plane towards (0, 0, focus_distance) - lens point, so it meets its pinhole ray
      // clip_start + focus_distance in front of the camera: Cycles' orthographic thin lens
      // (focus measured from the camera, rays started at the near plane).
      if (lens) {
        origin_c = Vec3(u + offset.x, v + offset.y, desc_.clip_start);
        direction_c = Vec3(-offset.x, -offset.y, focus_distance_);
        ray.t_min = 0.0f;
        ray.t_max = (desc_.clip_end - desc_.clip_start) * length(direction_c) / focus_distance_;
      } else {  // the same rays, started on the camera plane (hit distances from the camera)
        origin_c = Vec3(u, v, 0.0f);
        direction_c = Vec3(0.0f, 0.0f, 1.0f);
        ray.t_min = desc_.clip_start;
        ray.t_max = desc_.clip_end;
      }
      break;
    }
    case Projection::Panoramic: {
      Vec3 d;  // Cycles' panorama space: +X forward, +Y left, +Z up
      if (!panorama_.direction_from_uv({u, v}, d)) {
        ray.t_min = ray.t_max = 0.0f;
        return false;
      }
      Vec3 p;
      if (lens) {
        // The lens is the disk perpendicular to this ray's direction (Cycles'
        // camera_sample_panorama): every direction has its own plane of focus.
        const Vec3 focus = normalize(d) * focus_distance_;
        const Vec3 tu = normalize(Vec3(1.0f, 0.0f, 0.0f) - d * d.x);
        const Vec3 tv = normalize(cross(d, tu));
        p = tu * offset.x + tv * offset.y;
        d = focus - p;
      }
      // Panorama space -> camera space: the image centre looks along the view axis (Cycles'
      // blender_camera_matrix); the mirror ball's -Y becomes the view axis.
      if (desc_.panorama.type == PanoramaType::MirrorBall) {
        origin_c = Vec3(p.x, p.z, -p.y);
        direction_c = Vec3(d.x, d.z, -d.y);
      } else {
        origin_c = Vec3(-p.y, p.z, p.x);
        direction_c = Vec3(-d.y, d.z, d.x);
      }
      // Clipping along the ray, from the lens point.
      ray.t_min = desc_.clip_start;
      ray.t_max = desc_.clip_end;
      break;
    }
  }
  ray.origin = position + right * origin_c.x + up * origin_c.y + forward * origin_c.z;
  ray.direction = normalize(right * direction_c.x + up * direction_c.y + forward * direction_c.z);
  return true;
}

CameraDesc camera_at_resolution_divider(const CameraDesc& desc, int divider) {
  const Camera full(desc);
  if (divider <= 1) return desc;
  CameraDesc out = desc;
  out.resolution_x = (full.width() + divider - 1) / divider;
  out.resolution_y = (full.height() + divider - 1) / divider;
  out.resolution_percentage = 100;
  out.pixel_aspect_x = 1.0f;
  if (desc.projection == Projection::Panoramic) {
    // The panoramic film range does not depend on the resolution; the fisheye sensor follows the
    // image's aspect (pixels times pixel aspect), which the pixel aspect keeps exactly.
    const float aspect = (float(full.width()) * desc.pixel_aspect_x) / (float(full.height()) * desc.pixel_aspect_y);
    out.pixel_aspect_y = float(out.resolution_x) / (float(out.resolution_y) * aspect);
    return out;
  }
  // Horizontal fit: the view plane's width is sensor/lens (or the ortho scale) and both shifts
  // are in units of it; the pixel aspect carries the height (BKE_camera_params_compute_viewplane).
  const float width = full.view_xmax() - full.view_xmin(), height = full.view_ymax() - full.view_ymin();
  out.sensor_fit = SensorFit::Horizontal;
  if (desc.projection == Projection::Perspective) {
    out.lens_mm = out.sensor_width_mm / width;
    // The aperture radius is lens / (2 f-stop): keep it as the full-resolution camera has it.
    out.dof.fstop = desc.dof.fstop * (out.lens_mm / desc.lens_mm);
  } else {
    out.ortho_scale = width;
  }
  out.shift_x = 0.5f * (full.view_xmin() + full.view_xmax()) / width;
  out.shift_y = 0.5f * (full.view_ymin() + full.view_ymax()) / width;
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
