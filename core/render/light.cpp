#include "render/light.h"

#include <cmath>
#include <limits>

#include "base/error.h"
#include "base/limits.h"
#include "color/colorimetry.h"
#include "render/sampling.h"

namespace morpho {

Light::Light(const LightDesc& desc) : type_(desc.type) {
  if (!desc.color.is_finite() || !std::isfinite(desc.energy)) throw InputError("light: 'color' and 'energy' must be finite");
  if (desc.energy < 0.0f || desc.color.r < 0.0f || desc.color.g < 0.0f || desc.color.b < 0.0f) {
    throw InputError("light: negative 'color' or 'energy'");
  }
  for (const auto& row : desc.world_from_light.m) {
    for (float v : row) {
      if (!(std::abs(v) <= limits::kMaxCoordinate)) throw InputError("light: 'matrix' must be finite with entries within -1e12 to 1e12");
    }
  }
  // Suns, spots and area lights shine along -Z: a matrix that scales it to 0 leaves no direction.
  if (desc.type != LightType::Point && !(length(desc.world_from_light.column(2)) > 0.0f)) {
    throw InputError("light: 'matrix' has a zero-length Z axis (scale 0): the light has no direction");
  }
  if (!(std::isfinite(desc.radius) && std::isfinite(desc.angle) && std::isfinite(desc.size) && std::isfinite(desc.size_y) &&
        std::isfinite(desc.spot_size) && std::isfinite(desc.spot_blend))) {
    throw InputError("light: 'radius', 'angle', 'size', 'size_y', 'spot_size' and 'spot_blend' must be finite");
  }
  position_ = desc.world_from_light.translation();
  axis_ = desc.type == LightType::Point ? Vec3(0.0f, 0.0f, -1.0f) : -normalize(desc.world_from_light.column(2));
  radius_ = std::max(0.0f, desc.radius);
  float unit_factor = 1.0f;
  switch (desc.type) {
    case LightType::Point:
    case LightType::Spot:
      unit_factor = 1.0f / (4.0f * kPi);  // W -> W/sr
      break;
    case LightType::Sun:
      tan_half_angle_ = std::tan(0.5f * clamp(desc.angle, 0.0f, kPi * 0.999f));
      break;
    case LightType::Area: {
      const bool square = desc.shape == AreaShape::Square || desc.shape == AreaShape::Disk;
      axis_u_ = desc.world_from_light.column(0) * desc.size;
      axis_v_ = desc.world_from_light.column(1) * (square ? desc.size : desc.size_y);
      round_ = desc.shape == AreaShape::Disk || desc.shape == AreaShape::Ellipse;
      unit_factor = 0.25f;  // Cycles: eval_fac = 0.25 / area, with uniform sampling pdf 1 / area
      if (!(length(axis_u_) * length(axis_v_) > 0.0f)) unit_factor = 0.0f;  // zero-size: emits nothing
      break;
    }
  }
  if (desc.type == LightType::Spot) {
    cos_half_spot_ = std::cos(0.5f * clamp(desc.spot_size, 0.0f, kPi));
    spot_smooth_ = (1.0f - cos_half_spot_) * clamp(desc.spot_blend, 0.0f, 1.0f);
  }
  const float scale = desc.energy * unit_factor;
  if (desc.spectrum) {
    const float luminance = xyz_from_emission(*desc.spectrum).y;
    if (!(luminance > 0.0f) || !std::isfinite(luminance) || desc.spectrum->min_value() < 0.0f) {
      throw InputError("light: its 'spectrum' must be non-negative with a visible (non-zero) luminance");
    }
    spectrum_ = *desc.spectrum * (scale / luminance);
    rgb_ = linear_srgb_from_xyz(xyz_from_emission(*spectrum_));
  } else {
    rgb_ = desc.color * scale;
  }
  // Premultiplied radiance: overflow-safe products downstream (base/limits.h).
  if (!(rgb_.is_finite() && rgb_.max_component() <= limits::kMaxEmission && (!spectrum_ || spectrum_->max_value() <= limits::kMaxEmission))) {
    throw InputError("light: 'energy' x 'color' exceeds " + std::to_string(limits::kMaxEmission) + " (it would overflow the image)");
  }
}

bool Light::sample(Vec3 p, Vec2 u, LightSample& out) const {
  switch (type_) {
    case LightType::Point:
    case LightType::Spot: {
      const Vec3 to_p = p - position_;
      const float d = length(to_p);
      if (!(d > 0.0f)) return false;
      const Vec3 light_n = to_p / d;
      Vec3 q = position_;
      if (radius_ > 0.0f) {  // disk facing the shading point
        const Frame f = Frame::from_normal(light_n);
        const Vec2 disk = sample_uniform_disk(u);
        q = q + (f.s * disk.x + f.t * disk.y) * radius_;
      }
      Vec3 wi = q - p;
      const float t = length(wi);
      if (!(t > 0.0f)) return false;
      wi = wi / t;
      const float cos_light = dot(light_n, -wi);
      float weight = cos_light / (t * t);
      if (type_ == LightType::Spot) {
        // Cycles 3.4 spot_light_attenuation: cos to the axis, smoothed over the blend region.
        float attenuation = dot(axis_, -wi);
        if (attenuation <= cos_half_spot_) return false;
        const float s = attenuation - cos_half_spot_;
        if (s < spot_smooth_ && spot_smooth_ != 0.0f) attenuation *= smoothstep(0.0f, 1.0f, s / spot_smooth_);
        weight *= attenuation;
      }
      out = {wi, t, weight};
      return weight > 0.0f;
    }
    case LightType::Sun: {
      Vec3 wi = -axis_;
      if (tan_half_angle_ > 0.0f) {
        const Frame f = Frame::from_normal(wi);
        const Vec2 disk = sample_uniform_disk(u);
        wi = normalize(wi + (f.s * disk.x + f.t * disk.y) * tan_half_angle_);
      }
      out = {wi, std::numeric_limits<float>::infinity(), 1.0f};
      return true;
    }
    case LightType::Area: {
      Vec2 c;
      if (round_) {
        const Vec2 disk = sample_uniform_disk(u);
        c = {0.5f * disk.x, 0.5f * disk.y};
      } else {
        c = {u.x - 0.5f, u.y - 0.5f};
      }
      const Vec3 q = position_ + axis_u_ * c.x + axis_v_ * c.y;
      Vec3 wi = q - p;
      const float t = length(wi);
      if (!(t > 0.0f)) return false;
      wi = wi / t;
      const float cos_light = dot(axis_, -wi);  // emits from the front side only
      if (cos_light <= 0.0f) return false;
      // Uniform area sampling: radiance * A * cos_light / t^2 with the radiance's 1/A folded
      // into the premultiplied colour.
      out = {wi, t, cos_light / (t * t)};
      return true;
    }
  }
  return false;
}

}  // namespace morpho
