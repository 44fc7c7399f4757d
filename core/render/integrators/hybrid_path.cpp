#include "render/integrators/hybrid_path.h"

namespace morpho {
namespace {

// dst += s * src, where an empty spectrum is zero.
void add_scaled(SampledSpectrum& dst, const SampledSpectrum& src, float s) {
  if (src.size() == 0 || s == 0.0f) return;
  dst.add_scaled_from_empty(src, s);
}

void scale_spectrum(SampledSpectrum& s, float k) {
  if (s.size() == 0) return;
  if (k == 0.0f) s = SampledSpectrum();
  else s *= k;
}

}  // namespace

void PathRadiance::clear() {
  rgb = light_rgb = shown_rgb = Rgb();
  spectral = light_spectral = shown_spectral = SampledSpectrum();
}

void PathRadiance::add_light(Rgb form_rgb, const SampledSpectrum* form_spectral, bool spectral_source, float s) {
  light_rgb += form_rgb * s;
  if (form_spectral) add_scaled(light_spectral, *form_spectral, s);
  if (spectral_source && form_spectral) add_scaled(shown_spectral, *form_spectral, s);
  else shown_rgb += form_rgb * s;
}

void PathRadiance::add(const PathRadiance& o) {
  rgb += o.rgb;
  light_rgb += o.light_rgb;
  shown_rgb += o.shown_rgb;
  add_scaled(spectral, o.spectral, 1.0f);
  add_scaled(light_spectral, o.light_spectral, 1.0f);
  add_scaled(shown_spectral, o.shown_spectral, 1.0f);
}

void PathRadiance::filter(Rgb f) {
  rgb = rgb * f;
  light_rgb = light_rgb * f;
  shown_rgb = shown_rgb * f;
  const float y = f.luminance();
  scale_spectrum(spectral, y);
  scale_spectrum(light_spectral, y);
  scale_spectrum(shown_spectral, y);
}

void PathRadiance::scale(float s) {
  rgb *= s;
  light_rgb *= s;
  shown_rgb *= s;
  scale_spectrum(spectral, s);
  scale_spectrum(light_spectral, s);
  scale_spectrum(shown_spectral, s);
}

bool PathRadiance::is_black() const {
  return rgb.is_black() && light_rgb.is_black() && shown_rgb.is_black() && spectral.size() == 0 &&
         light_spectral.size() == 0 && shown_spectral.size() == 0;
}

Rgb HybridFold::rgb_total(const PathRadiance& L) const {
  Rgb total = L.rgb + L.light_rgb;
  if (L.spectral.size() > 0) total += spectral_.rgb_from_spectral(L.spectral);
  return total;
}

void HybridFold::add_spectrum_from_rgb(Rgb rgb, SampledSpectrum& out) {
  switch (method_) {
    case RgbToSpectrumMethod::Smooth: spectral_.add_spectral_from_rgb_linear(rgb, out); break;
    case RgbToSpectrumMethod::Primaries: spectral_.add_spectral_from_rgb(rgb, out, /*primaries=*/true); break;
    case RgbToSpectrumMethod::JakobHanika: spectral_.add_spectral_from_rgb(rgb, out, /*primaries=*/false); break;
  }
}

void HybridFold::apply(const PathFactor& T, PathRadiance& L) {
  gather(L, !T.rgb.is_black(), T.spectral.size() > 0, scratch_);
  apply(T, scratch_, L);
}

void HybridFold::gather(const PathRadiance& L, bool rgb, bool spectrum, GatheredLight& out) {
  // RGB factor: gathers everything as RGB, the light part in its RGB form.
  out.rgb = rgb ? rgb_total(L) : Rgb();
  // Spectral factor: gathers everything as a spectrum, the light part in its spectral form.
  out.spectrum = SampledSpectrum();
  if (spectrum) {
    if (!L.rgb.is_black()) add_spectrum_from_rgb(L.rgb, out.spectrum);
    add_scaled(out.spectrum, L.spectral, 1.0f);
    add_scaled(out.spectrum, L.light_spectral, 1.0f);
  }
}

void HybridFold::apply(const PathFactor& T, const GatheredLight& g, PathRadiance& L) {
  const Rgb gathered = T.rgb.is_black() ? Rgb() : g.rgb;
  SampledSpectrum converted;
  if (T.spectral.size() > 0 && g.spectrum.size() > 0) spectral_.basis().add_product(converted, g.spectrum, T.spectral, 1.0f);
  // Grey factor: scales every part as it is.
  L.rgb = T.rgb * gathered + L.rgb * T.grey;
  scale_spectrum(L.spectral, T.grey);
  add_scaled(L.spectral, converted, 1.0f);
  L.light_rgb *= T.grey;
  L.shown_rgb *= T.grey;
  scale_spectrum(L.light_spectral, T.grey);
  scale_spectrum(L.shown_spectral, T.grey);
}

void HybridFold::fold_back(const PathVertexRecord* records, int count, PathRadiance& L) {
  L.clear();
  for (int k = count - 1; k >= 0; --k) {
    if (k < count - 1) apply(records[k].factor, L);
    L.add(records[k].contribution);
  }
}

void HybridFold::add_through_prefix(const PathRadiance& L, Rgb beta, float grey, Radiance& pixel) {
  const Rgb rgb_factor = beta - Rgb(grey);
  add_through_prefix(L, rgb_factor.is_black() ? Rgb() : rgb_total(L), beta, grey, pixel);
}

void HybridFold::add_through_prefix(const PathRadiance& L, Rgb beta, float grey, Radiance& pixel, Radiance& also) {
  const Rgb rgb_factor = beta - Rgb(grey);
  if (!rgb_factor.is_black()) {
    const Rgb through = rgb_factor * rgb_total(L);
    pixel.rgb += through;
    also.rgb += through;
  }
  if (grey != 0.0f) {
    const Rgb through = (L.rgb + L.shown_rgb) * grey;
    pixel.rgb += through;
    also.rgb += through;
    for (const SampledSpectrum* part : {&L.spectral, &L.shown_spectral}) {
      if (part->size() == 0) continue;
      pixel.add_spectral(*part, grey);
      also.add_spectral(*part, grey);
    }
  }
}

void HybridFold::add_through_prefix(const PathRadiance& L, Rgb rgb_total_of_L, Rgb beta, float grey, Radiance& pixel) {
  // The prefix is c (.) RGB(.) + grey * (.): its RGB factors take everything as RGB, the grey
  // product passes each part through to the camera as it is.
  const Rgb rgb_factor = beta - Rgb(grey);
  if (!rgb_factor.is_black()) pixel.rgb += rgb_factor * rgb_total_of_L;
  if (grey != 0.0f) {
    pixel.rgb += (L.rgb + L.shown_rgb) * grey;
    if (L.spectral.size() > 0) pixel.add_spectral(L.spectral, grey);
    if (L.shown_spectral.size() > 0) pixel.add_spectral(L.shown_spectral, grey);
  }
}

}  // namespace morpho
