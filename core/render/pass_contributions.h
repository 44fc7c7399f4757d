// What one camera sample adds to the light passes (Cycles 3.4's DiffDir ... AO): the seam between
// the path integrator and the pass film. The renderer gives the integrator one PassContributions
// per camera sample, cleared, with the passes the render asked for; the integrator adds into
// them while it shades that sample; the film averages them per pixel over the samples, as it
// does Combined, and keeps each pass's RGB and spectral parts apart when the hybrid passes are
// on (Dong et al. 2006: a compositor can grade a film's reflection alone).
//
// The integrator's contract, Cycles' definitions (kernel/film/light_passes.h,
// integrator/shade_surface.h, film/read.h). A path is classified by its FIRST scattering event
// at the camera ray's hit, specular events included (Cycles counts a mirror as glossy), and by
// the kind of the lobe that scattered there (render/bsdf/lobe_kind.h):
// - slot(XDirect): light that scattered exactly once, at the primary hit, by a lobe of kind X
//   (next-event estimation there; lamps, emission and the world reached by its BSDF ray);
//   slot(XIndirect): light that scattered more than once, the first time by kind X. Both
//   include the lobe's colour (Cycles' pass_diffuse_weight / pass_glossy_weight split).
// - add_rgb(XColor, rgb): the colour (closure weight) of the primary hit's lobes of kind X, once
//   per sample. At resolve Direct and Indirect are divided by Color (where Color > 0), so
//   (Direct + Indirect) * Color is the kind's share of Combined, as in Cycles' compositor setup.
// - slot(Emission): emission of the primary hit; slot(Environment): the world seen by the camera
//   ray (nothing with Film > Transparent, as Combined).
// - add_rgb(AmbientOcclusion, 1): the primary hit's cosine-sampled ray along the shading normal
//   is unoccluded within the world's AO distance (Cycles' integrate_surface_ao_pass).
// Then Combined = sum over kinds of (Direct + Indirect) * Color + Emission + Environment.
// Passes not asked for cost nothing: slot() returns null; wants() lets the integrator skip work
// that only a pass needs.
#pragma once

#include <array>
#include <cstdint>

#include "base/rgb.h"
#include "render/camera_hit_normals.h"
#include "render/passes.h"
#include "render/radiance.h"

namespace morpho {

// The light passes are PassKind::DiffuseDirect ... PassKind::Shadow (passes.h); bit i of a mask
// is the light pass kFirstLightPass + i.
inline constexpr bool is_light_pass(PassKind k) { return int(k) >= kFirstLightPass && int(k) < kFirstLightPass + kLightPassCount; }
inline constexpr bool is_color_pass(PassKind k) {
  return k == PassKind::DiffuseColor || k == PassKind::GlossyColor || k == PassKind::TransmissionColor;
}
// Radiance passes keep the hybrid colour's parts apart; colours and AO are plain RGB.
inline constexpr bool has_parts(PassKind k) { return is_light_pass(k) && !is_color_pass(k) && k != PassKind::AmbientOcclusion; }
inline constexpr uint32_t light_pass_bit(PassKind k) { return 1u << (int(k) - kFirstLightPass); }

// The RGB-only light passes (the three Color passes and AO) are kept in a compact array of their
// own (rgb_value): a sample's colours and AO are 12 bytes each to write, clear and read, where a
// Radiance slot (RGB and a spectral part of up to kMaxSpectralSamples floats) is 1.7 KB apart
// from the next and its visit a spectral-size test.
inline constexpr int kRgbOnlyPassCount = 4;
// Its index in that array (DiffCol, GlossCol, TransCol, AO), -1 for a radiance pass.
inline constexpr int rgb_only_index(PassKind k) {
  switch (k) {
    case PassKind::DiffuseColor: return 0;
    case PassKind::GlossyColor: return 1;
    case PassKind::TransmissionColor: return 2;
    case PassKind::AmbientOcclusion: return 3;
    default: return -1;
  }
}
inline constexpr uint32_t kRgbOnlyPassBits = light_pass_bit(PassKind::DiffuseColor) | light_pass_bit(PassKind::GlossyColor) |
                                             light_pass_bit(PassKind::TransmissionColor) |
                                             light_pass_bit(PassKind::AmbientOcclusion);

static_assert(int(PassKind::GlossyDirect) == int(PassKind::DiffuseDirect) + 3 &&
                  int(PassKind::TransmissionColor) == int(PassKind::DiffuseDirect) + 8,
              "each lobe kind's Direct, Indirect and Color passes follow each other (split_kinds)");

class PassContributions {
 public:
  // requested: light_pass_bit of each pass asked for (PassFilm::light_mask()).
  explicit PassContributions(uint32_t requested = 0) : requested_(requested) {
    // Per lobe kind k (render/bsdf/lobe_kind.h: Diffuse, Glossy, Transmission), whose passes are
    // three apart from DiffuseDirect: once here, not for every camera sample.
    for (int k = 0; k < 3; ++k) {
      const int direct = int(PassKind::DiffuseDirect) + 3 * k;
      if (wants(PassKind(direct)) || wants(PassKind(direct + 1))) split_kinds_ |= uint8_t(1u << k);
      if (wants(PassKind(direct + 2))) color_kinds_ |= uint8_t(1u << k);
    }
  }

  bool wants(PassKind p) const { return is_light_pass(p) && (requested_ & light_pass_bit(p)); }
  bool any() const { return requested_ != 0; }
  // Bit k: lobe kind k's Direct or Indirect pass is asked for; its Color pass is.
  uint8_t split_kinds() const { return split_kinds_; }
  uint8_t color_kinds() const { return color_kinds_; }

  // The data passes' request for the camera hit's normals (render/camera_hit_normals.h): the path
  // integrator sets them where it builds that hit's SurfacePoint; a sample without them (a miss, a
  // hit it could not shade, another integrator) leaves the data passes to make their own.
  void want_camera_normals(bool wanted) { wants_camera_normals_ = wanted; }
  bool wants_camera_normals() const { return wants_camera_normals_; }
  void set_camera_normals(Vec3 n, Vec3 ng) { camera_normals_ = {true, n, ng}; }
  const CameraHitNormals* camera_normals() const { return camera_normals_.set ? &camera_normals_ : nullptr; }

  // The hybrid colour a radiance light pass (not a Color pass, not AO) receives from this sample
  // (see the contract above), or null when the pass is not asked for.
  Radiance* slot(PassKind p) { return wants(p) ? &at(p) : nullptr; }
  void add(PassKind p, const Radiance& contribution, float scale = 1.0f) {
    if (Radiance* r = slot(p)) r->add_scaled(contribution, scale);
  }
  // An RGB-only pass: a colour pass (a reflectance's colour, not a radiance) or AO.
  void add_rgb(PassKind p, Rgb value) {
    if (!wants(p)) return;
    written_ |= light_pass_bit(p);
    rgb_[size_t(rgb_only_index(p))] += value;
  }

  // For the film and the renderer. written(): light_pass_bit of every pass this sample wrote,
  // RGB-only ones (kRgbOnlyPassBits) included.
  uint32_t written() const { return written_; }
  const Radiance& value(PassKind p) const { return values_[index(p)]; }  // a radiance pass
  const Radiance& value_at(int bit) const { return values_[size_t(bit)]; }  // bit i of written(): pass kFirstLightPass + i
  Rgb rgb_value(PassKind p) const { return rgb_[size_t(rgb_only_index(p))]; }  // an RGB-only pass
  Rgb rgb_value_at(int i) const { return rgb_[size_t(i)]; }  // rgb_only_index i
  void clear() {
    for (uint32_t w = written_ & ~kRgbOnlyPassBits; w; w &= w - 1) values_[size_t(__builtin_ctz(w))] = Radiance{};
    if (written_ & kRgbOnlyPassBits) rgb_ = {};
    written_ = 0;
    camera_normals_.set = false;
  }

 private:
  static constexpr size_t index(PassKind p) { return size_t(int(p) - kFirstLightPass); }
  Radiance& at(PassKind p) {
    written_ |= light_pass_bit(p);
    return values_[index(p)];
  }
  uint32_t requested_ = 0, written_ = 0;
  uint8_t split_kinds_ = 0, color_kinds_ = 0;
  bool wants_camera_normals_ = false;
  CameraHitNormals camera_normals_;
  std::array<Rgb, kRgbOnlyPassCount> rgb_{};
  std::array<Radiance, kLightPassCount> values_{};
};

}  // namespace morpho
