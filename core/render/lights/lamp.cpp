#include "render/lights/lamp.h"

#include <cmath>
#include <limits>

#include "render/sampling.h"

namespace morpho {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

float mean(Rgb c) { return (c.r + c.g + c.b) / 3.0f; }

// Point on an area light for u, relative to its centre.
Vec3 area_offset(const Light& light, Vec2 u) {
  Vec2 c;
  if (light.round()) {
    const Vec2 disk = sample_uniform_disk(u);
    c = {0.5f * disk.x, 0.5f * disk.y};
  } else {
    c = {u.x - 0.5f, u.y - 0.5f};
  }
  return light.axis_u() * c.x + light.axis_v() * c.y;
}

}  // namespace

bool sample_lamp(const Light& light, Vec3 p, Vec2 u, LampSample& out) {
  switch (light.type()) {
    case LightType::Point:
    case LightType::Spot: {
      const Vec3 to_p = p - light.position();
      const float d = length(to_p);
      if (!(d > 0.0f)) return false;
      const Vec3 light_n = to_p / d;  // the disk faces the shading point
      Vec3 q = light.position();
      const float r = light.radius();
      if (r > 0.0f) {
        const Frame f = Frame::from_normal(light_n);
        const Vec2 disk = sample_uniform_disk(u);
        q = q + (f.s * disk.x + f.t * disk.y) * r;
      }
      Vec3 wi = q - p;
      const float t = length(wi);
      if (!(t > 0.0f)) return false;
      wi = wi / t;
      float attenuation = 1.0f;
      if (light.type() == LightType::Spot) {
        attenuation = light.spot_attenuation(-wi);
        if (!(attenuation > 0.0f)) return false;
      }
      out.wi = wi;
      out.distance = t;
      if (r > 0.0f) {
        const float cos_light = dot(light_n, -wi);
        if (!(cos_light > 0.0f)) return false;
        const float area = kPi * r * r;
        out.pdf = t * t / (area * cos_light);
        out.emission = attenuation / area;
        out.delta = false;
      } else {
        out.pdf = 0.0f;
        out.emission = attenuation / (t * t);
        out.delta = true;
      }
      return true;
    }
    case LightType::Sun: {
      const Vec3 to_sun = -light.axis();
      out.distance = kInfinity;
      const float tan_half = light.tan_half_angle();
      if (!(tan_half > 0.0f)) {
        out.wi = to_sun;
        out.pdf = 0.0f;
        out.emission = 1.0f;
        out.delta = true;
        return true;
      }
      const Frame f = Frame::from_normal(to_sun);
      const Vec2 disk = sample_uniform_disk(u);
      out.wi = normalize(to_sun + (f.s * disk.x + f.t * disk.y) * tan_half);
      const float c = dot(out.wi, to_sun);
      // Uniform on the tangent disk at unit distance: dA = dw * t^2 / cos, t = 1 / cos.
      out.pdf = 1.0f / (kPi * tan_half * tan_half * c * c * c);
      out.emission = out.pdf;  // radiance E pdf: the sample's weight is E (Cycles' eval_fac = pdf)
      out.delta = false;
      return true;
    }
    case LightType::Area: {
      const float area = light.area();
      if (!(area > 0.0f)) return false;
      const Vec3 q = light.position() + area_offset(light, u);
      Vec3 wi = q - p;
      const float t = length(wi);
      if (!(t > 0.0f)) return false;
      wi = wi / t;
      const float cos_light = dot(light.axis(), -wi);  // emits from the front side only
      if (!(cos_light > 0.0f)) return false;
      out.wi = wi;
      out.distance = t;
      out.pdf = t * t / (area * cos_light);
      out.emission = light.inverse_area();  // 1 / area, made once
      out.delta = false;
      return true;
    }
  }
  return false;
}

bool intersect_lamp(const Light& light, Vec3 o, Vec3 d, float t_max, LampSample& out) {
  switch (light.type()) {
    case LightType::Point:
    case LightType::Spot: {
      const float r = light.radius();
      if (!(r > 0.0f)) return false;
      const Vec3 to_o = o - light.position();
      const float dist = length(to_o);
      if (!(dist > 0.0f)) return false;
      const Vec3 light_n = to_o / dist;  // faces the ray's origin
      const float denom = dot(d, light_n);
      if (!(denom < 0.0f)) return false;
      const float t = -dot(to_o, light_n) / denom;
      if (!(t > 0.0f) || !(t < t_max)) return false;
      const Vec3 q = o + d * t;
      const Vec3 rel = q - light.position();
      if (dot(rel, rel) > r * r) return false;
      float attenuation = 1.0f;
      if (light.type() == LightType::Spot) {
        attenuation = light.spot_attenuation(-d);
        if (!(attenuation > 0.0f)) return false;
      }
      const float area = kPi * r * r;
      const float cos_light = -denom;
      out.wi = d;
      out.distance = t;
      out.pdf = t * t / (area * cos_light);
      out.emission = attenuation / area;
      out.delta = false;
      return true;
    }
    case LightType::Sun: {
      const float tan_half = light.tan_half_angle();
      if (!(tan_half > 0.0f) || t_max < kInfinity) return false;
      const float c = dot(d, -light.axis());
      if (!(c > 0.0f)) return false;
      const float tan2 = std::max(0.0f, 1.0f - c * c) / (c * c);
      if (tan2 > tan_half * tan_half) return false;
      out.wi = d;
      out.distance = kInfinity;
      out.pdf = 1.0f / (kPi * tan_half * tan_half * c * c * c);
      out.emission = out.pdf;
      out.delta = false;
      return true;
    }
    case LightType::Area: {
      const float area = light.area();
      if (!(area > 0.0f)) return false;
      const float denom = dot(d, light.axis());
      if (!(denom < 0.0f)) return false;  // one-sided: the ray must arrive at the front
      const float t = dot(light.position() - o, light.axis()) / denom;
      if (!(t > 0.0f) || !(t < t_max)) return false;
      const Vec3 rel = o + d * t - light.position();
      const Vec3 u = light.axis_u(), v = light.axis_v();
      const float x = dot(rel, u) / dot(u, u), y = dot(rel, v) / dot(v, v);
      if (light.round() ? x * x + y * y > 0.25f : std::abs(x) > 0.5f || std::abs(y) > 0.5f) return false;
      out.wi = d;
      out.distance = t;
      out.pdf = t * t / (area * -denom);
      out.emission = light.inverse_area();  // 1 / area, made once
      out.delta = false;
      return true;
    }
  }
  return false;
}

float lamp_power(const Light& light, float scene_radius) {
  const float c = mean(light.rgb());
  switch (light.type()) {
    case LightType::Point: return 4.0f * kPi * c;
    case LightType::Spot: return 4.0f * kPi * c;  // an upper bound: the cone is part of the sphere
    case LightType::Sun: return kPi * scene_radius * scene_radius * c;
    case LightType::Area: return light.area() > 0.0f ? kPi * c : 0.0f;  // pi A L with L = rgb / A
  }
  return 0.0f;
}

}  // namespace morpho
