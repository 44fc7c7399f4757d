// The three kinds Cycles' light passes split a BSDF into (DiffDir/GlossDir/TransDir ...), and
// each lobe's colour for the Color passes. Cycles classifies closures (CLOSURE_IS_BSDF_DIFFUSE,
// _GLOSSY, _TRANSMISSION; kernel/film/light_passes.h bsdf_eval_accum): diffuse lobes are
// Diffuse; reflection by any other lobe, perfectly specular included, is Glossy; refraction is
// Transmission. A dielectric lobe scatters into both Glossy (its reflection) and Transmission
// (its refraction), as Cycles' Glass BSDF allocates a reflection and a refraction closure.
#pragma once

#include <cstdint>

#include "render/bsdf/bsdf.h"

namespace morpho {

enum class LobeKind : uint8_t { Diffuse, Glossy, Transmission };
inline constexpr int kLobeKindCount = 3;

// The kind of a sampled event, from its LobeFlags (reflection or transmission, not both).
inline LobeKind lobe_kind(uint8_t event_flags) {
  if (event_flags & kLobeDiffuse) return LobeKind::Diffuse;
  if (event_flags & kLobeTransmission) return LobeKind::Transmission;
  return LobeKind::Glossy;
}
// The kind of an evaluated event: a lobe's flags and whether wi lies across the surface.
inline LobeKind lobe_kind(uint8_t lobe_flags, bool transmitted) {
  if (lobe_flags & kLobeDiffuse) return LobeKind::Diffuse;
  return transmitted ? LobeKind::Transmission : LobeKind::Glossy;
}

// Bit k set for each kind k a lobe with these flags can scatter into (what lobe_kind gives for
// its events: an event's flags are a subset of its lobe's): a diffuse lobe Diffuse, any other its
// reflection Glossy and its refraction Transmission.
inline uint8_t lobe_kinds(uint8_t lobe_flags) {
  if (lobe_flags & kLobeDiffuse) return uint8_t(1u << int(LobeKind::Diffuse));
  return uint8_t((lobe_flags & kLobeReflection ? 1u << int(LobeKind::Glossy) : 0u) |
                 (lobe_flags & kLobeTransmission ? 1u << int(LobeKind::Transmission) : 0u));
}

// The colour (Cycles' closure weight, shader_bsdf_diffuse/glossy/transmission) of a lobe seen
// from wo (local frame), added to colors[kind] in the lobe's domain: a diffuse lobe's albedo, a
// glossy or mirror lobe's tint with its Fresnel term at cos_o, a dielectric's F(cos_o) (Glossy)
// and its tint times 1 - F(cos_o) (Transmission), a thin film's reflectance R(lambda, cos_o) (from its
// cosine table where it has one, as the path's own evaluations: optics/thin_film_cosine_table.h).
// films_as_white_rgb: a film whose colour has a table against cos (ShadingContext::
// film_white_response) adds the RGB of its response to white (what the light passes make of a
// spectral colour) to colors' RGB instead of its R(lambda) to their spectral values.
void add_lobe_colors(const Lobe& lobe, Vec3 wo, ShadingContext& ctx, BsdfValue (&colors)[kLobeKindCount],
                     bool films_as_white_rgb = false);

}  // namespace morpho
