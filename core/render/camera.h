// Blender's cameras as Cycles 3.4 renders them: perspective and orthographic view planes exactly
// as Blender computes them (BKE_camera_params_compute_viewplane: sensor fit, lens, shift,
// clipping planes, pixel aspect, resolution percentage), Cycles' panoramic projections
// (render/panorama.h), a thin lens for depth of field, and the camera's motion over the shutter
// (kernel/camera/camera.h: camera_sample_perspective / _orthographic / _panorama).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/math.h"
#include "geometry/embree_scene.h"
#include "geometry/ray_packet.h"
#include "geometry/motion.h"
#include "render/panorama.h"
#include "render/shutter.h"

namespace morpho {

enum class Projection { Perspective, Orthographic, Panoramic };
enum class SensorFit { Auto, Horizontal, Vertical };

// Blender's camera.data.dof.
struct DepthOfField {
  bool enabled = false;
  float focus_distance = 10.0f;  // along the view axis (Cycles focuses a focus object there too)
  float fstop = 2.8f;            // aperture radius = focal length / (2 f-stop), ortho 1 / (2 f-stop)
  int blades = 0;                // fewer than 3: a round aperture
  float rotation = 0.0f;         // rad, of the polygonal aperture
  float ratio = 1.0f;            // anamorphic: the bokeh's height over its width
};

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
  PanoramaDesc panorama;  // Projection::Panoramic
  DepthOfField dof;
  // Camera motion blur: world_from_camera at 2..129 times evenly spaced over the shutter (the
  // camera's motion steps); empty for a camera that does not move.
  std::vector<Transform> motion;
  // Blender's shutter curve at i / (n - 1) (render.motion_blur_shutter_curve); empty: flat.
  std::vector<float> shutter_curve;
  // The Vector pass: world_from_camera at the previous and the next frame (2), or empty.
  std::vector<Transform> motion_pass;
};

// The camera's uniform sample dimensions for one camera ray (render/camera_sample.h draws them).
struct CameraSample {
  Vec2 film{0.5f, 0.5f};  // position inside the pixel
  Vec2 lens{0.5f, 0.5f};  // point on the aperture (used when the camera has one)
  float time = 0.5f;      // through the shutter curve to a time within the shutter
};

class Camera {
 public:
  explicit Camera(const CameraDesc& desc);  // throws InputError on invalid parameters

  int width() const { return width_; }
  int height() const { return height_; }
  // The ray through film position (x, y) in pixels, x to the right, y DOWN from the top edge (row
  // 0 is the top row), from aperture point `lens` at shutter sample `time`. Clipping is applied
  // as Cycles does: along the view axis for perspective cameras (t_min/t_max are the distances to
  // the near and far planes along this ray), along the ray for panoramic ones. False where the
  // camera sees nothing (outside a fisheye's circle): Cycles adds no light there.
  bool generate_ray(float x, float y, Vec2 lens, float time, Ray& ray) const;
  // A pinhole ray (through the centre of the aperture) in the middle of the shutter; an invalid
  // film position gives a ray with t_max = 0.
  Ray generate_ray(float x, float y) const;
  // A pinhole perspective camera that does not move: the one generate_pinhole_rays serves.
  bool plain_pinhole() const {
    return desc_.projection == Projection::Perspective && !(aperture_radius_ > 0.0f) && motion_.empty();
  }
  // generate_ray(x[k], y[k], any lens sample, time_samples[k], ray k) for k < count (at most 8)
  // of a plain_pinhole() camera (every such ray is made: no false), four rays at a time in SSE
  // lanes (render/camera_packet.cpp), written into the packet's rows: the same floats bit for
  // bit. x and y hold count rounded up to a multiple of 4 values; the lanes from count to that
  // multiple get the padding's rays (finite, for inactive lanes), the lanes past it are left alone.
  void generate_pinhole_rays(const float* x, const float* y, const float* time_samples, int count, RayPacket8& rays) const;

  bool has_aperture() const { return aperture_radius_ > 0.0f; }
  float aperture_radius() const { return aperture_radius_; }  // scene units
  float focus_distance() const { return focus_distance_; }
  // A point of the unit aperture for a uniform sample u (a disk, or the regular polygon of the
  // blades with circumradius 1, squeezed horizontally by the anamorphic ratio), as Cycles
  // samples it (camera_sample_aperture); times aperture_radius() it is the lens offset.
  Vec2 aperture_point(Vec2 u) const;
  // Whether camera samples draw a time (set by the scene when something moves); otherwise every
  // ray is in the middle of the shutter.
  void set_time_sampled(bool sampled) { time_sampled_ = sampled; }
  bool time_sampled() const { return time_sampled_; }
  float time_from_sample(float u) const { return time_sampled_ ? shutter_.time(u) : 0.5f; }
  bool moves() const { return !motion_.empty(); }
  const Panorama* panorama() const { return panorama_valid_ ? &panorama_ : nullptr; }

  // View plane extent at unit distance (perspective) or in world units (orthographic), or the
  // panorama's film range [0, 1] shifted: x in [xmin, xmax] left to right, y in [ymin, ymax]
  // bottom to top.
  float view_xmin() const { return xmin_; }
  float view_xmax() const { return xmax_; }
  float view_ymin() const { return ymin_; }
  float view_ymax() const { return ymax_; }
  Vec3 position() const { return desc_.world_from_camera.translation(); }
  Vec3 forward() const { return forward_; }  // unit view axis in world space
  bool orthographic() const { return desc_.projection == Projection::Orthographic; }
  const CameraDesc& desc() const { return desc_; }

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
  float aperture_radius_ = 0.0f, focus_distance_ = 10.0f;
  MotionTransform motion_;
  Shutter shutter_;
  bool time_sampled_ = false;
  Panorama panorama_{PanoramaDesc{}, 36.0f, 24.0f};
  bool panorama_valid_ = false;
};

// Resolution Blender renders at: resolution * percentage / 100, integer division as in
// BKE_render_resolution.
int scaled_resolution(int resolution, int percentage);

// The same view (view plane, clipping, transform) at 1/divider of the resolution, rounded up:
// the viewport's first, coarse pictures. The view plane is kept exactly, so the pixels may be
// slightly non-square when the resolution is not a multiple of the divider.
CameraDesc camera_at_resolution_divider(const CameraDesc& desc, int divider);

}  // namespace morpho
