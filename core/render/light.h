// Blender lights with the units and conventions of Cycles (Blender 3.4,
// intern/cycles/kernel/light/light.h and scene/light.cpp):
//   point, spot: power P [W] -> radiant intensity P / (4 pi) [W/sr]; a radius makes a disk
//                facing the shading point (soft shadows) with the same intensity;
//   spot:        Cycles' attenuation cos(angle to axis) * smoothstep over the blend region;
//   sun:         strength E [W/m^2] is the irradiance on a surface facing it; the angle is the
//                full apparent diameter (directions sampled on a disk of radius tan(angle/2));
//   area:        power P [W] -> radiance P / (4 A) from the front (-Z) side, A the area of the
//                square, rectangle, disk or ellipse including the object's scale.
// Every light points down its local -Z axis. A light's colour is stored premultiplied by its
// strength and unit factor, so a sample returns only a geometric weight.
#pragma once

#include <optional>
#include <string>

#include "base/math.h"
#include "base/rgb.h"
#include "color/spectrum_dense.h"

namespace morpho {

enum class LightType { Point, Spot, Sun, Area };
enum class AreaShape { Square, Rectangle, Disk, Ellipse };

struct LightDesc {
  LightType type = LightType::Point;
  Transform world_from_light;
  Rgb color{1.0f, 1.0f, 1.0f};
  float energy = 10.0f;      // W for point/spot/area, W/m^2 for sun
  float radius = 0.0f;       // point/spot (Blender's shadow_soft_size)
  float angle = 0.0f;        // sun, radians
  float spot_size = 0.785398f, spot_blend = 0.15f;
  AreaShape shape = AreaShape::Square;
  float size = 1.0f, size_y = 1.0f;
  // An SPD light (illuminant preset, blackbody, CSV, ...): the spectrum's shape; it is
  // normalised to luminance 1 and replaces `color`, so a white light switched to "D65" keeps
  // its brightness.
  std::optional<DenseSpectrum> spectrum;
  std::string name;  // for messages
  // Ray visibility to camera rays (Blender's Object > Visibility > Camera, SHADER_EXCLUDE_CAMERA
  // in Cycles): a light object in Blender 3.4 is invisible to the camera by default; the path
  // integrator still shows it in reflections and weights it by MIS there.
  bool visible_camera = false;
};

struct LightSample {
  Vec3 wi;          // unit direction from the shading point towards the light
  float distance;   // to the sampled point; infinity for the sun
  float weight;     // multiply the light's premultiplied colour by this (includes 1/pdf)
};

class Light {
 public:
  explicit Light(const LightDesc& desc);  // throws InputError for invalid parameters

  LightType type() const { return type_; }
  // Premultiplied RGB form: colour * strength * unit factor (see the header comment); for an
  // SPD light the colour is the RGB of its normalised spectrum.
  Rgb rgb() const { return rgb_; }
  // Premultiplied spectral form of an SPD light in the radiometric convention
  // (XYZ = integral S cmf dl); null for an RGB light (the renderer upsamples rgb() instead).
  const DenseSpectrum* spectrum() const { return spectrum_ ? &*spectrum_ : nullptr; }
  bool is_delta_position() const { return (type_ == LightType::Point || type_ == LightType::Spot) && radius_ == 0.0f; }
  // Samples the light as seen from p; false when it cannot contribute (behind an area light,
  // outside a spot cone). The Whitted integrator's form (lights/lamp.h has the path tracer's,
  // with densities for MIS).
  bool sample(Vec3 p, Vec2 u, LightSample& out) const;

  // Geometry, for lights/lamp.h.
  const std::string& name() const { return name_; }
  bool visible_camera() const { return visible_camera_; }
  Vec3 position() const { return position_; }
  Vec3 axis() const { return axis_; }  // the direction it shines along
  Vec3 axis_u() const { return axis_u_; }
  Vec3 axis_v() const { return axis_v_; }
  bool round() const { return round_; }
  float radius() const { return radius_; }
  float tan_half_angle() const { return tan_half_angle_; }
  // Cycles 3.4 spot_light_attenuation for a direction leaving the light: 0 outside the cone.
  float spot_attenuation(Vec3 direction_from_light) const;
  // Emitting area of an area light (0 when it has none): |u x v|, times pi/4 for disks/ellipses.
  float area() const { return area_; }
  // 1 / area() (0 without an area), made once: every light sample and lamp hit's emission.
  float inverse_area() const { return inverse_area_; }

 private:
  LightType type_;
  Rgb rgb_;
  std::optional<DenseSpectrum> spectrum_;
  std::string name_;
  bool visible_camera_ = false;
  Vec3 position_;
  Vec3 axis_;            // unit direction the light shines along (-Z of the light)
  Vec3 axis_u_, axis_v_; // area light edges (full length, world space)
  float radius_ = 0.0f;
  float tan_half_angle_ = 0.0f;
  float cos_half_spot_ = 0.0f, spot_smooth_ = 0.0f;
  bool round_ = false;
  float area_ = 0.0f;
  float inverse_area_ = 0.0f;
};

}  // namespace morpho
