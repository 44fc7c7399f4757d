// GGX / Trowbridge-Reitz microfacet distribution (Walter et al. 2007, "Microfacet Models for
// Refraction through Rough Surfaces") with the separable Smith shadowing term, as Cycles 3.4's
// GGX. Directions are in the local shading frame, +Z the normal. Blender's roughness r maps to
// alpha = r^2. Sampling follows the distribution of visible normals (Heitz 2018, "Sampling the
// GGX Distribution of Visible Normals", JCGT 7(4)), whose weights stay near G(wi) / 1.
#pragma once

#include <cmath>

#include "base/math.h"

namespace morpho {

inline float ggx_d(float cos_h, float alpha) {
  const float a2 = alpha * alpha;
  const float c2 = cos_h * cos_h;
  // sin^2 + cos^2 a^2, not c2 (a2 - 1) + 1: for alpha <= ~2e-4 (roughness 0.014), a2 - 1 rounds to
  // -1 in float and the peak's denominator to 0, an infinite D (issue 13, lobes_limits_test.cpp).
  const float denom = (1.0f - c2) + c2 * a2;
  return a2 / (kPi * denom * denom);
}

// Smith masking for one direction, Walter et al. eq. 34 (exact for GGX: 1 / (1 + Lambda)).
inline float ggx_g1(float cos_theta, float alpha) {
  if (cos_theta <= 0.0f) return 0.0f;
  const float c2 = cos_theta * cos_theta;
  const float tan2 = std::max(0.0f, 1.0f - c2) / c2;
  return 2.0f / (1.0f + std::sqrt(1.0f + alpha * alpha * tan2));
}

// D * G / (4 cos_o): the scalar part of f * cos_i for a reflection lobe (the Fresnel factor,
// evaluated at the half vector, is applied by the caller). Zero below the horizon.
inline float ggx_reflection_shape(Vec3 wo, Vec3 wi, float alpha, float& cos_half_out) {
  cos_half_out = 0.0f;
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const Vec3 h = normalize(wo + wi);
  cos_half_out = dot(wo, h);
  return ggx_d(h.z, alpha) * ggx_g1(wo.z, alpha) * ggx_g1(wi.z, alpha) / (4.0f * wo.z);
}

// Samples a half vector from D(h) cos(theta_h) (Walter et al. eq. 35-36); local frame. Used by
// the Whitted integrator's world sampling (its pinned images).
inline Vec3 ggx_sample_half(Vec2 u, float alpha) {
  const float tan2 = alpha * alpha * u.x / std::max(1e-7f, 1.0f - u.x);
  const float cos_t = 1.0f / std::sqrt(1.0f + tan2);
  const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
  const float phi = kTwoPi * u.y;
  return {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
}

// Solid-angle pdf of wi = reflect(wo, h) with h from ggx_sample_half: D cos_h / (4 wo.h).
inline float ggx_reflection_pdf(Vec3 wo, Vec3 wi, float alpha) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const Vec3 h = normalize(wo + wi);
  const float wo_h = dot(wo, h);
  return wo_h > 0.0f ? ggx_d(h.z, alpha) * h.z / (4.0f * wo_h) : 0.0f;
}

// A microfacet normal from the visible normals seen from wo (wo.z > 0), Heitz 2018, listing 1:
// stretch the view direction to the unit-roughness configuration, sample the projected disk,
// unstretch; along and across the local x axis with their own roughness (ax, ay). Density
// D_wo(h) = G1(wo) max(0, wo.h) D(h) / wo.z.
inline Vec3 ggx_sample_visible_normal_aniso(Vec3 wo, Vec2 u, float ax, float ay) {
  const Vec3 vh = normalize(Vec3(ax * wo.x, ay * wo.y, wo.z));
  const float len2 = vh.x * vh.x + vh.y * vh.y;
  const Vec3 t1 = len2 > 0.0f ? Vec3(-vh.y, vh.x, 0.0f) / std::sqrt(len2) : Vec3(1.0f, 0.0f, 0.0f);
  const Vec3 t2 = cross(vh, t1);
  const float r = std::sqrt(u.x);
  const float phi = kTwoPi * u.y;
  const float p1 = r * std::cos(phi);
  float p2 = r * std::sin(phi);
  const float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
  const Vec3 nh = t1 * p1 + t2 * p2 + vh * std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2));
  return normalize(Vec3(ax * nh.x, ay * nh.y, std::max(1e-6f, nh.z)));
}

inline Vec3 ggx_sample_visible_normal(Vec3 wo, Vec2 u, float alpha) {
  return ggx_sample_visible_normal_aniso(wo, u, alpha, alpha);
}

// Density of the visible normal h seen from wo: G1(wo) max(0, wo.h) D(h) / wo.z.
inline float ggx_visible_normal_pdf(Vec3 wo, Vec3 h, float alpha) {
  const float wo_h = dot(wo, h);
  if (wo.z <= 0.0f || wo_h <= 0.0f || h.z <= 0.0f) return 0.0f;
  return ggx_g1(wo.z, alpha) * wo_h * ggx_d(h.z, alpha) / wo.z;
}

// Solid-angle pdf of wi = reflect(wo, h) with h a visible normal: D_wo(h) / (4 wo.h)
// = G1(wo) D(h) / (4 wo.z).
inline float ggx_visible_reflection_pdf(Vec3 wo, Vec3 wi, float alpha) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const Vec3 h = normalize(wo + wi);
  if (dot(wo, h) <= 0.0f) return 0.0f;
  return ggx_g1(wo.z, alpha) * ggx_d(h.z, alpha) / (4.0f * wo.z);
}

// Anisotropic GGX (Walter et al. 2007 with Heitz 2014, "Understanding the Masking-Shadowing
// Function", eq. 85-86), local frame with +X the tangent: alpha_x along the tangent, alpha_y
// across it. Cycles 3.4's anisotropic branch of bsdf_microfacet_ggx_eval writes the same D in
// slopes, 1 / (pi ax ay cos^4 (1 + (hx / (hz ax))^2 + (hy / (hz ay))^2)^2).
inline float ggx_d_aniso(Vec3 h, float ax, float ay) {
  if (h.z <= 0.0f) return 0.0f;
  const float x = h.x / ax, y = h.y / ay;
  const float d = x * x + y * y + h.z * h.z;
  return 1.0f / (kPi * ax * ay * d * d);
}

// Smith masking for one direction with the roughness projected on its azimuth (Heitz 2014
// eq. 80: alpha_o^2 tan^2 = (ax^2 wx^2 + ay^2 wy^2) / wz^2), as Cycles' alphaO2 * tanThetaO2.
inline float ggx_g1_aniso(Vec3 w, float ax, float ay) {
  if (w.z <= 0.0f) return 0.0f;
  const float t = (ax * ax * w.x * w.x + ay * ay * w.y * w.y) / (w.z * w.z);
  return 2.0f / (1.0f + std::sqrt(1.0f + t));
}

// Solid-angle pdf of wi = reflect(wo, h), h an anisotropic visible normal: G1(wo) D(h) / (4 wo.z).
inline float ggx_visible_reflection_pdf_aniso(Vec3 wo, Vec3 wi, float ax, float ay) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  const Vec3 h = normalize(wo + wi);
  if (dot(wo, h) <= 0.0f) return 0.0f;
  return ggx_g1_aniso(wo, ax, ay) * ggx_d_aniso(h, ax, ay) / (4.0f * wo.z);
}

// Refraction of wo (pointing away from the surface, on the side of n) through normal n;
// eta = n_transmitted / n_incident. False on total internal reflection.
inline bool refract(Vec3 wo, Vec3 n, float eta, Vec3& wt) {
  const float cos_i = dot(wo, n);
  const float sin2_t = std::max(0.0f, 1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return false;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  wt = normalize(-wo / eta + n * (cos_i / eta - cos_t));
  return true;
}

}  // namespace morpho
