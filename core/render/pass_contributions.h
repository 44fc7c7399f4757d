// What one camera sample adds to the light passes (Cycles 3.4's DiffDir ... Shadow): the seam
// between the integrator and the pass film. The renderer gives the integrator one
// PassContributions per camera sample, cleared, with the passes the render asked for; the
// integrator adds into them while it shades that sample; the film averages them per pixel over
// the samples, as it does Combined, and keeps each pass's RGB and spectral parts apart when the
// hybrid passes are on (Dong et al. 2006: a compositor can grade a film's reflection alone).
//
// The integrator's contract, Cycles' definitions (kernel/film/light_passes.h, film/read.h):
// - add(XDirect / XIndirect, c): c is what the sample's lobe of kind X (diffuse, glossy,
//   transmission) at the PRIMARY hit adds to Combined, lobe colour included: light that
//   scattered once (direct: lights, emissive surfaces, world) or more (indirect) before it.
// - add_color(XColor, rgb): the lobe's colour (weight) at the primary hit, once per sample.
//   At resolve, Direct and Indirect are divided by Color (where Color > 0), so
//   (Direct + Indirect) * Color is the lobe's share of Combined, as in Cycles' compositor setup.
// - add(Emission, c): emission of the primary hit; add(Environment, c): the world seen by the
//   camera ray (nothing with Film > Transparent, as Combined).
// - AmbientOcclusion and Shadow: as Cycles (AO with the world's AO distance; the shadow ratio).
// Then Combined = sum over kinds of (Direct + Indirect) * Color + Emission + Environment.
// Passes not asked for cost nothing: add() returns at once; wants() lets the integrator skip
// work (e.g. separate direct from indirect) that only a pass needs.
#pragma once

#include <array>
#include <cstdint>

#include "base/rgb.h"
#include "render/passes.h"
#include "render/radiance.h"

namespace morpho {

// The light passes are PassKind::DiffuseDirect ... PassKind::Shadow (passes.h); bit i of a mask
// is the light pass kFirstLightPass + i.
inline constexpr bool is_light_pass(PassKind k) { return int(k) >= kFirstLightPass && int(k) < kFirstLightPass + kLightPassCount; }
inline constexpr bool is_color_pass(PassKind k) {
  return k == PassKind::DiffuseColor || k == PassKind::GlossyColor || k == PassKind::TransmissionColor;
}
inline constexpr uint32_t light_pass_bit(PassKind k) { return 1u << (int(k) - kFirstLightPass); }

class PassContributions {
 public:
  // requested: light_pass_bit of each pass asked for (PassFilm::light_mask()).
  explicit PassContributions(uint32_t requested = 0) : requested_(requested) {}

  bool wants(PassKind p) const { return is_light_pass(p) && (requested_ & light_pass_bit(p)); }
  bool any() const { return requested_ != 0; }

  // The hybrid colour a light pass receives from this sample (see the contract above).
  void add(PassKind p, const Radiance& contribution, float scale = 1.0f) {
    if (!wants(p)) return;
    Radiance& r = at(p);
    r.add_scaled(contribution, scale);
  }
  // A colour pass (RGB: a reflectance's colour, not a radiance).
  void add_color(PassKind p, Rgb color) {
    if (!wants(p)) return;
    at(p).rgb += color;
  }

  // For the film and the renderer.
  uint32_t written() const { return written_; }
  const Radiance& value(PassKind p) const { return values_[index(p)]; }
  void clear() {
    for (int i = 0; i < kLightPassCount; ++i)
      if (written_ & (1u << i)) values_[size_t(i)] = Radiance{};
    written_ = 0;
  }

 private:
  static constexpr size_t index(PassKind p) { return size_t(int(p) - kFirstLightPass); }
  Radiance& at(PassKind p) {
    written_ |= light_pass_bit(p);
    return values_[index(p)];
  }
  uint32_t requested_ = 0, written_ = 0;
  std::array<Radiance, kLightPassCount> values_{};
};

}  // namespace morpho
