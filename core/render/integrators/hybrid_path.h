// The hybrid colour along a stochastic path (Dong et al. 2006, Sec. 3, generalised to global
// illumination; docs/ARCHITECTURE.md, "The hybrid colour along paths").
//
// The radiance leaving vertex k of a path is L_k = C_k + T_k(L_{k+1}): C_k what the vertex adds
// (its emission and next-event estimation), T_k its continuation factor f cos / pdf split by the
// domain of the lobes: T(L) = c (.) RGB(L) + g L + f (x) Spec(L). An RGB factor c converts the
// light it gathers to RGB (RGB(L) = L.rgb + XYZ->RGB of L.spectral, linear); a grey factor g
// scales both parts; a spectral factor f converts it to a spectrum (Spec(L) = U(L.rgb) +
// L.spectral with U the smooth linear basis of color/smooth_rgb_basis.h). Both conversions are
// linear, so T_0(T_1(...)) of a one-sample estimate is an unbiased estimate of the recursive
// definition: the image converges to it.
//
// Light from a light source (lamp, world, emission) that has met only grey factors is kept in
// BOTH forms (the source's RGB form and its precomputed spectral form; Dong et al.: lights carry
// both), and the first non-grey factor takes the form it needs: an RGB lobe the RGB form, a
// spectral lobe the spectral form. No light is converted. At the camera that light shows in the
// source's own form: SPD lights, an SPD world and spectral emission (everything in spectral
// mode) in the spectral part, RGB sources in the RGB part.
//
// Paths that never meet a spectral lobe (the common case) stay on the forward RGB throughput of
// the path integrator; only from the first spectral vertex on are vertices recorded and folded
// back from the last one.
#pragma once

#include <vector>

#include "base/rgb.h"
#include "color/spectrum_sampled.h"
#include "render/radiance.h"
#include "render/render_settings.h"
#include "render/spectral_sample.h"

namespace morpho {

// A radiance as the fold-back carries it. Empty spectra (size 0) are zero.
struct PathRadiance {
  Rgb rgb;                    // the RGB part (light converted by RGB factors)
  SampledSpectrum spectral;   // the spectral part (light converted by spectral factors)
  // Light that met only grey factors since its source, in both forms...
  Rgb light_rgb;
  SampledSpectrum light_spectral;
  // ...and in the form it shows at the camera: RGB sources' RGB form, spectral sources'
  // spectral form (a sub-part of the above).
  Rgb shown_rgb;
  SampledSpectrum shown_spectral;

  void clear();
  // Adds a source's light times `scale`: rgb/spectral are its two forms (spectral may be null when
  // no spectral work is done); spectral_source says which one the camera shows.
  void add_light(Rgb rgb, const SampledSpectrum* spectral, bool spectral_source, float scale);
  void add(const PathRadiance& o);
  void scale(float s);
  // Times an RGB filter (a coloured shadow through transparent surfaces): the RGB forms channel
  // by channel, the spectral forms by the filter's luminance (an RGB filter has no spectrum; grey
  // filters, the alpha cut-outs, go through scale() exactly).
  void filter(Rgb f);
  bool is_black() const;
};

// A path vertex's continuation factor T, split by lobe domain.
struct PathFactor {
  Rgb rgb;                   // c
  float grey = 0.0f;         // g
  SampledSpectrum spectral;  // f (coefficients; empty: none)
};

struct PathVertexRecord {
  PathRadiance contribution;  // C_k
  PathFactor factor;          // T_k
};

// What an RGB and a spectral factor gather from a radiance L: the same for every factor applied
// to one L (the light passes apply each lobe kind's share of one factor to the same light).
struct GatheredLight {
  Rgb rgb;                   // RGB(L): every part as RGB, the light part in its RGB form
  SampledSpectrum spectrum;  // Spec(L): every part as a spectrum, the light part in its spectral form (empty: zero)
};

// The conversions for one camera sample. The method picks U: the smooth linear basis (the
// default), the upsampled primaries (linear) or Jakob-Hanika per conversion (not additive: kept
// only to measure the bias it brings).
class HybridFold {
 public:
  HybridFold(SpectralSample& spectral, RgbToSpectrumMethod method) : spectral_(spectral), method_(method) {}

  // L = C_k + T_k(L) for k = records.size() - 1 .. 0; L starts empty.
  void fold_back(const PathVertexRecord* records, int count, PathRadiance& L);
  // L <- T(L).
  void apply(const PathFactor& factor, PathRadiance& L);
  // What T(L) gathers of L (rgb / spectrum: only where some factor to apply has an RGB / a
  // spectral part; else left zero), and L <- T(L) from it: apply(T, L) is gather() then this,
  // bit for bit.
  void gather(const PathRadiance& L, bool rgb, bool spectrum, GatheredLight& out);
  void apply(const PathFactor& factor, const GatheredLight& gathered, PathRadiance& L);
  // The camera side of a recorded path: a forward prefix of RGB and grey factors with total
  // throughput beta (RGB) of which `grey` is the all-grey product. Adds the pixel's parts.
  void add_through_prefix(const PathRadiance& L, Rgb beta, float grey, Radiance& pixel);
  // The same into two radiances at once, `also` a light pass that takes exactly the pixel's
  // share of L: each gets the increments add_through_prefix(L, beta, grey, .) adds, in its order,
  // made once.
  void add_through_prefix(const PathRadiance& L, Rgb beta, float grey, Radiance& pixel, Radiance& also);
  // The same with RGB(L) = rgb_total(L) given (one L through several prefixes).
  void add_through_prefix(const PathRadiance& L, Rgb rgb_total_of_L, Rgb beta, float grey, Radiance& pixel);
  // RGB of every part (what an RGB factor gathers).
  Rgb rgb_total(const PathRadiance& L) const;
  // U(rgb) added to out (empty: starts at zero).
  void add_spectrum_from_rgb(Rgb rgb, SampledSpectrum& out);

 private:
  SpectralSample& spectral_;
  RgbToSpectrumMethod method_;
  GatheredLight scratch_;
};

}  // namespace morpho
