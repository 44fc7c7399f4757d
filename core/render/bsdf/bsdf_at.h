// The material -> BSDF step (pbrt-v4's Material::GetBSDF): evaluates a material at one shading
// point into a Bsdf of lobes with concrete parameters. Today the parameters are the elements'
// constants; a shader-node program will fill them per shading point here (issue 11). This is the
// one place that dispatches on the element type: the integrators see only the Bsdf.
#pragma once

#include "render/bsdf/bsdf.h"
#include "render/surface_point.h"

namespace morpho {

// The lobes of `material` at `sp` (emission is not a lobe: Material::emission_*), prepared for
// sampling from sp.wo.
Bsdf bsdf_at(const Material& material, const SurfacePoint& sp, ShadingContext& ctx);

// Whether bsdf_at gives `material` the same lobes at every hit and camera sample: no program,
// every colour an RGB one (not a table spectrum, not upsampled per hit), and no element whose
// lobe depends on the point (glass: its relative index flips with the side; a tilted coat or an
// anisotropic tangent: the shading frame). Only the frame, the bump and the lobe probabilities
// (prepare, from wo) then change from hit to hit.
bool has_constant_lobes(const Material& material);
// Such a material's lobes, made once (bsdf_at at a neutral point); and bsdf_at(material, sp, ctx)
// from them: the same lobes in the same order, the same frame, bump and prepare, so the same
// Bsdf as bsdf_at builds, without the element visits and the colours' lobe_tint per hit (~100
// instructions of a diffuse room's hit).
Bsdf constant_lobes(const Material& material, ShadingContext& ctx);
Bsdf bsdf_from_constant_lobes(const Bsdf& lobes, const SurfacePoint& sp, ShadingContext& ctx);

// An element's colour as a lobe sees it: RGB, grey (r == g == b) or spectral values.
LobeTint lobe_tint(const Tint& tint, ShadingContext& ctx);

}  // namespace morpho
