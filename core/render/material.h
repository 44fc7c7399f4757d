// Materials are lists of elements (Dong et al. 2006, section 3): each element is a lobe with a
// colour, and the material's response is the sum of its elements' responses. An element is RGB
// or spectral:
//   - its Tint is an RGB triple, or a reflectance/emission spectrum from the scene's table;
//   - a FilmElement's reflectance comes from the wave-optics stack (thin film, or a bare
//     conductor: a film with no layers), evaluated per wavelength at each shading point.
// The render modes rewrite elements when a render starts (render_mode.h): the integrator only
// asks each element which domain it is in.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "base/math.h"
#include "base/rgb.h"

namespace morpho {

struct MaterialProgram;  // shading/material_inputs.h

// How a lobe's colour depends on the angle of incidence.
enum class FresnelModel {
  None,        // the tint as it is (Blender's Glossy BSDF)
  Schlick,     // tint is F0 (Principled metallic, and the dielectric specular with F0 = 0.08 * specular)
  Dielectric,  // exact dielectric Fresnel with `ior`, multiplied by the tint
  // Cycles 3.4's Principled v1 specular (interpolate_fresnel_color, bsdf_util.h): tint is cspec0,
  // F = cspec0 (1 - FH) + FH with FH = (F_dielectric(cos, ior) - F0) / (1 - F0), F0 =
  // F_dielectric(1, ior): the dielectric curve renormalised to run from cspec0 to white.
  PrincipledV1,
};

// FH of FresnelModel::PrincipledV1: the dielectric Fresnel at cos_theta rescaled to [0, 1].
float principled_fresnel_blend(float ior, float cos_theta);

// An RGB colour, or (spectrum >= 0) a spectrum of the scene's spectral table; `scale` (the
// element's weight, or an emission's strength) multiplies the element's response after its
// Fresnel term, so a half-weight Schlick lobe is half as bright at every angle.
//
// A tint whose RGB comes per hit from the material's program (a texture) may be upsampled at each
// shading point instead (`per_hit`): spectral mode's textured colours, and a Spectrum node whose
// From RGB colour is linked. Its RGB is the hit's colour; render/bsdf/bsdf_at.cpp turns it into
// Jakob–Hanika reflectance values at the sample's wavelengths (table coefficients, cached by
// exact RGB: color/jakob_hanika_cache.h), as spectral mode upsamples a constant colour once.
enum class PerHitUpsampling : uint8_t {
  None,
  Reflectance,       // spectral: the sigmoid at the evaluation wavelengths
  ThreeWavelengths,  // the Rgb mode's shortcut: the sigmoid at 700, 546.1 and 435.8 nm, as RGB
};
struct Tint {
  Rgb rgb{1.0f, 1.0f, 1.0f};
  int spectrum = -1;
  float scale = 1.0f;
  PerHitUpsampling per_hit = PerHitUpsampling::None;
  bool spectral() const { return spectrum >= 0; }  // a spectrum of the scene's table
  // Spectral at every hit: a table spectrum, or RGB upsampled per hit.
  bool spectral_domain() const { return spectrum >= 0 || per_hit == PerHitUpsampling::Reflectance; }
};

// scale * Fresnel(tint) at cos_theta for an RGB tint (for Schlick the tint is F0).
Rgb rgb_reflectance(const Tint& tint, FresnelModel fresnel, float ior, float cos_theta);
// Fresnel(tint) for one tint value (one wavelength); the caller applies the scale.
float scalar_reflectance(float tint, FresnelModel fresnel, float ior, float cos_theta);

// Blender's Diffuse BSDF (Lambert) or the Principled BSDF's diffuse (Burley's, with the
// retro-reflection its roughness brings: render/bsdf/principled_diffuse.h).
enum class DiffuseModel { Lambert, PrincipledBurley };
struct DiffuseElement {
  Tint albedo{Rgb(0.8f)};  // Lambert: f = albedo / pi
  DiffuseModel model = DiffuseModel::Lambert;
  float roughness = 0.0f;  // PrincipledBurley: Blender's Roughness (not squared)
};
// The Principled BSDF's sheen (render/bsdf/sheen.h): tint = sheen x sheen colour x diffuse weight.
struct SheenElement {
  Tint tint{Rgb(0.0f)};
};
// The Principled BSDF's clearcoat (render/bsdf/clearcoat.h): GTR1, dielectric Fresnel at IOR 1.5;
// tint.scale = the closure weight (Cycles' bsdf_alloc weight: the Principled node's mix weight),
// coat = 0.25 * Clearcoat (Cycles' factor in extra->fresnel_color); the lobe reflects
// tint.scale * coat, and its Glossy Color is the closure weight. alpha = clearcoat roughness^2.
struct ClearcoatElement {
  Tint tint;
  float alpha = 0.0009f;
  float coat = 1.0f;
  // The Principled BSDF's Clearcoat Normal (world space, facing wo), set per hit from the
  // material's program; without it the coat uses the shading normal.
  Vec3 normal;
  bool has_normal = false;
};
// Blender's Translucent BSDF (render/bsdf/translucent.h): Lambertian transmission.
struct TranslucentElement {
  Tint tint{Rgb(0.8f)};
};
struct GlossyElement {
  Tint tint;
  FresnelModel fresnel = FresnelModel::None;
  float ior = 1.5f;
  float alpha = 0.25f;  // GGX alpha = roughness^2 (> 0; smoother lobes become mirrors)
  // The Principled BSDF's Anisotropic (0..1) and Anisotropic Rotation (turns about the normal),
  // with its Tangent (world space, set per hit from the material's program). Anisotropic > 0
  // without a tangent renders isotropic (render/bsdf/anisotropic_glossy.h).
  float anisotropy = 0.0f;
  float rotation = 0.0f;
  Vec3 tangent;
  bool has_tangent = false;
};
struct MirrorElement {
  Tint tint;
  FresnelModel fresnel = FresnelModel::None;
  float ior = 1.5f;
};
struct GlassElement {  // dielectric: Fresnel-weighted reflection plus tinted refraction
  Tint tint;
  float ior = 1.45f;
  int dispersion = -1;  // >= 0: index of a refractive-index table n(lambda) (spectral dielectric, smooth)
  float alpha = 0.0f;   // GGX alpha of a rough glass (Blender's Glass BSDF roughness^2); 0 = smooth
  // >= 0: the Principled BSDF's transmission (render/bsdf/principled_glass.h): `alpha` for the
  // reflection, this for the refraction ((1 - (1 - Roughness)(1 - Transmission Roughness))^2).
  float refraction_alpha = -1.0f;
  // The Principled BSDF's Specular Tint: how much the tint colours the glass's reflection
  // (Cycles 3.4; add_principled_glass_reflection in render/bsdf/fresnel_tint.h).
  float specular_tint = 0.0f;
};
struct EmissionElement {
  Tint radiance;  // colour * strength; a strength-1 white surface has radiance 1 (Cycles)
};
// Blender's Transparent BSDF (and Principled's 1 - Alpha): light passes straight through,
// times the colour. Not a lobe: the integrators continue the ray through the surface (a
// transparent bounce, capped by transparent_max_bounces) and shadow rays pass it (Cycles'
// transparent shadows). RGB in every mode.
struct TransparentElement {
  Tint tint;
};

// How a spectral reflectance becomes RGB in the RGB-only modes (render_mode.h).
enum class SpectralReduction {
  None,              // spectral element
  ThreeWavelengths,  // the classic shortcut: evaluated at R, G and B wavelengths
  CmfIntegrated,     // integrated against the CMFs under D65 at each shading point (Cycles 4.2 style)
};

// Reflectance from a multilayer film (Hirayama et al.) or a bare conductor (a film with no
// layers on an n,k substrate): a mirror lobe (alpha == 0) or a GGX lobe with the film as its
// Fresnel term, evaluated at the microfacet half vector.
struct FilmElement {
  int film = 0;         // index into the scene's film table
  float alpha = 0.0f;
  // Multiplies the film's layer thicknesses (its table holds the authored stack): a per-hit
  // Thickness Scale from the material's program (spatially varying iridescence); 1 otherwise.
  float thickness_scale = 1.0f;
  Tint tint;            // an RGB or spectral factor on top of the film (usually white)
  SpectralReduction reduction = SpectralReduction::None;
};

using Element =
    std::variant<DiffuseElement, GlossyElement, MirrorElement, GlassElement, EmissionElement, FilmElement, TransparentElement,
                 SheenElement, TranslucentElement, ClearcoatElement>;

// Roughness below this becomes a perfect mirror: GGX with alpha -> 0 is a delta lobe, which a
// Whitted integrator follows with one reflected ray.
inline constexpr float kMinGlossyAlpha = 1e-4f;

bool is_spectral(const Element& element);
// An RGB element whose factor is the same in every channel: it may scale a spectral part
// without converting it (exact), instead of collapsing it to RGB.
bool is_achromatic(const Element& element);
bool is_delta(const Element& element);  // followed by reflected/refracted rays, not lit directly

struct Material {
  std::string name;
  int pass_index = 0;  // Material > Settings > Pass Index (the Material Index pass)
  std::vector<Element> elements;

  // Derived by finalize(), so the per-hit path need not scan the elements.
  Rgb emission_rgb;
  Tint emission_spectral;         // the (one) spectral emission element, if any
  Rgb transparency;               // the transparent elements' sum: what passes straight through
  bool has_delta = false;
  bool has_lobes = false;         // diffuse or glossy lobes that gather direct light
  bool has_spectral = false;
  float glossy_alpha = 0.0f;      // the sharpest rough-glossy lobe's alpha (0: none), for sampling
  int id = -1;                    // index among the scene's shading materials (Scene::prepare_shading)
  // A per-hit copy (evaluate_material_inputs): emission_rgb may differ from the material's, so its
  // spectral form is upsampled at the hit, not taken from the material's precomputed one.
  bool emission_per_hit = false;
  bool emissive() const { return !emission_rgb.is_black() || emission_spectral.spectral(); }
  void finalize();
  // What finalize() derives, taken from `finalized` instead of derived again: for a per-hit copy
  // whose element types, roughnesses, emissions and transparencies are `finalized`'s
  // (evaluate_material_inputs, when MaterialProgram::refinalize is false).
  void copy_derived_from(const Material& finalized);

  // Whose elements these are: a value no other material's elements ever had (new_shading_stamp),
  // renewed by whatever changes the elements of a material with a program (attach_material_program,
  // Scene::prepare_shading). A scratch keeps its per-hit copy of the material while the stamp is
  // the same (shading/material_inputs.h PerHitMaterial); 0: never kept.
  uint64_t shading_stamp = 0;

  // Inputs that vary per hit (textures, node programs): evaluated by evaluate_material_inputs
  // (shading/material_inputs.h). Null when every input is constant.
  std::shared_ptr<const MaterialProgram> program;
  // True when element `index`'s colour comes from the program (spectral mode upsamples it per hit).
  bool has_bound_color(size_t index) const;
};

// A process-wide new Material::shading_stamp (never 0; thread-safe).
uint64_t new_shading_stamp();

// The grey Lambertian used for objects without a material (Blender's default surface).
Material default_material();

}  // namespace morpho
