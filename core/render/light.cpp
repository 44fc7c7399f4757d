#include "render/light.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "base/error.h"
#include "base/limits.h"
#include "color/colorimetry.h"
#include "render/lights/lamp.h"

namespace morpho {

Light::Light(const LightDesc& desc) : type_(desc.type), name_(desc.name), visible_camera_(desc.visible_camera) {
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
      area_ = length(cross(axis_u_, axis_v_)) * (round_ ? kPi / 4.0f : 1.0f);
      inverse_area_ = area_ > 0.0f ? 1.0f / area_ : 0.0f;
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
  float luminance = 0.0f;
  if (desc.spectrum) {
    luminance = xyz_from_emission(*desc.spectrum).y;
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
    char text[160];
    if (desc.spectrum) {
      // A spectrum is normalised to luminance 1: a nearly black one (1e-40) is scaled up past the limit.
      std::snprintf(text, sizeof(text), "light: 'energy' x 'spectrum' exceeds %g (it would overflow the image): the "
                    "spectrum's luminance %g is too small to be normalised", double(limits::kMaxEmission), double(luminance));
    } else {
      std::snprintf(text, sizeof(text), "light: 'energy' x 'color' exceeds %g (it would overflow the image)",
                    double(limits::kMaxEmission));
    }
    throw InputError(text);
  }
}

float Light::spot_attenuation(Vec3 direction_from_light) const {
  // Cycles 3.4 spot_light_attenuation: cos to the axis, smoothed over the blend region.
  float attenuation = dot(axis_, direction_from_light);
  if (attenuation <= cos_half_spot_) return 0.0f;
  const float s = attenuation - cos_half_spot_;
  if (s < spot_smooth_ && spot_smooth_ != 0.0f) attenuation *= smoothstep(0.0f, 1.0f, s / spot_smooth_);
  return attenuation;
}

bool Light::sample(Vec3 p, Vec2 u, LightSample& out) const {
  LampSample s;
  if (!sample_lamp(*this, p, u, s)) return false;
  out = {s.wi, s.distance, s.delta ? s.emission : s.emission / s.pdf};
  return out.weight > 0.0f;
}

}  // namespace morpho
