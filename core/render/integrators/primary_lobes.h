// The camera hit's lobe kinds and Color pass values (render/pass_contributions.h: XColor is the
// colour, Cycles' closure weight, of the primary hit's lobes of kind X), and their form made once
// per render for a material whose lobes are constant (bsdf/bsdf_at.h's constant_lobes: the
// same lobes at every hit, only the frame changes).
//
// A lobe's colour depends on the view angle only through its Fresnel term or film (Glossy with
// Schlick or dielectric Fresnel, glass, dispersive glass, thin film); the others' (Lambert,
// Principled Diffuse, Sheen, Translucent, Clearcoat, Glossy without Fresnel or with the
// Principled specular's) is their tint. Where every lobe of a constant material is of those, and
// its colours have no spectral part or the basis draws no wavelengths per sample, the values
// add_primary computes at every camera hit are the same floats each time (the same lobe values
// summed in the same order, converted by the same basis): computed once here.
#pragma once

#include <cstdint>

#include "base/rgb.h"
#include "render/bsdf/bsdf.h"
#include "render/bsdf/lobe_kind.h"
#include "render/spectral_sample.h"

namespace morpho {

// Bit k: a lobe of bsdf scatters into kind k (lobe_kinds).
uint8_t lobe_kinds_of(const Bsdf& bsdf);

// The Color passes' values of bsdf's lobes seen from wo (world space), for the kinds in `kinds`
// (others left as they are): a spectral lobe's colour as the RGB of its response to white light,
// a film's as the RGB of its response from its table against cos (render/film_white_response.h).
void primary_colors(const Bsdf& bsdf, Vec3 wo, ShadingContext& ctx, SpectralSample& spectral, uint32_t kinds,
                    Rgb (&colors)[kLobeKindCount]);

struct PrimaryLobes {
  uint8_t kinds = 0;            // lobe_kinds_of the material's lobes
  int8_t single_kind = -1;      // the one kind of `kinds`, -1 for none or several
  bool fixed_colors = false;    // colors[] are every camera hit's values
  Rgb colors[kLobeKindCount];   // primary_colors for every kind
};

// `kinds` and `single_kind` of a BSDF's lobes.
PrimaryLobes primary_kinds(const Bsdf& bsdf);
// A constant material's (lobes: constant_lobes, made with ctx and spectral).
PrimaryLobes primary_lobes(const Bsdf& lobes, ShadingContext& ctx, SpectralSample& spectral);

}  // namespace morpho
