// Blender's perspective and orthographic cameras, exactly as Blender computes the view plane
// (BKE_camera_params_compute_viewplane): sensor fit, lens, shift, clipping planes, pixel aspect
// and resolution percentage.
#pragma once

#include <cstdint>
#include <string>

#include "base/math.h"
#include "geometry/embree_scene.h"

namespace morpho {

enum class Projection { Perspective, Orthographic };
enum class SensorFit { Auto, Horizontal, Vertical };

struct CameraDesc {
  Projection projection = Projection::Perspective;
  Transform world_from_camera;  // camera looks down its -Z axis, +Y is up
  float lens_mm = 50.0f;
  float sensor_width_mm = 36.0f;
  float sensor_height_mm = 24.0f;
  SensorFit sensor_fit = SensorFit::Auto;
  float ortho_scale = 6.0f;
  float shift_x = 0.0f, shift_y = 0.0f;
  float clip_start = 0.1f, clip_end = 100.0f;
  int resolution_x = 1920, resolution_y = 1080;
  int resolution_percentage = 100;
  float pixel_aspect_x = 1.0f, pixel_aspect_y = 1.0f;
};

class Camera {
 public:
  explicit Camera(const CameraDesc& desc);  // throws InputError on invalid parameters

  int width() const { return width_; }
  int height() const { return height_; }
  // A ray through film position (x, y) in pixels, x to the right, y DOWN from the top edge
  // (row 0 is the top row). Clipping is applied as Blender/Cycles do: along the view axis, so
  // t_min/t_max are the distances to the near and far planes along this ray.
  Ray generate_ray(float x, float y) const;
  // View plane extent at unit distance (perspective) or in world units (orthographic):
  // x in [xmin, xmax] left to right, y in [ymin, ymax] bottom to top.
  float view_xmin() const { return xmin_; }
  float view_xmax() const { return xmax_; }
  float view_ymin() const { return ymin_; }
  float view_ymax() const { return ymax_; }
  Vec3 position() const { return desc_.world_from_camera.translation(); }
  Vec3 forward() const { return forward_; }  // unit view axis in world space
  bool orthographic() const { return desc_.projection == Projection::Orthographic; }

  // For shader nodes (Texture Coordinate): camera space as Cycles defines it (+Z forward, +Y up),
  // and normalised device coordinates of the frame (x, y in [0, 1] from the bottom left; Window).
  Vec3 cycles_camera_from_world(Vec3 p) const;
  Vec3 ndc_from_world(Vec3 p) const;
  // Width of one pixel's footprint at p, on a plane facing the camera (pbrt-v4's
  // Approximate_dp_dxy in its compact form): texture filtering and bump use it.
  float pixel_footprint(Vec3 p) const;

 private:
  CameraDesc desc_;
  int width_ = 0, height_ = 0;
  float xmin_ = 0, xmax_ = 0, ymin_ = 0, ymax_ = 0;
  Vec3 right_, up_, forward_;  // unit camera axes in world space (forward = -Z)
};

// Resolution Blender renders at: resolution * percentage / 100, integer division as in
// BKE_render_resolution.
int scaled_resolution(int resolution, int percentage);

// The same view (view plane, clipping, transform) at 1/divider of the resolution, rounded up:
// the viewport's first, coarse pictures. The view plane is kept exactly, so the pixels may be
// slightly non-square when the resolution is not a multiple of the divider.
CameraDesc camera_at_resolution_divider(const CameraDesc& desc, int divider);

}  // namespace morpho
