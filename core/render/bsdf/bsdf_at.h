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

// An element's colour as a lobe sees it: RGB, grey (r == g == b) or spectral values.
LobeTint lobe_tint(const Tint& tint, ShadingContext& ctx);

}  // namespace morpho
