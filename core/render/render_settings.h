// Per-render settings, from Blender's render properties.
#pragma once

#include <cstdint>
#include <string>

#include "color/upsampling.h"
#include "render/passes.h"
#include "render/spectral_basis.h"
#include "render/spectral_image.h"

namespace morpho {

// One scene, one integrator, four ways to treat spectral content (render_mode.h):
enum class RenderMode {
  Hybrid,         // Dong et al.: spectral work only for spectral elements and the light they scatter
  Spectral,       // everything spectral, RGB inputs upsampled when the render starts (the paper's baseline)
  Rgb,            // spectral elements reduced to RGB by evaluating them at three wavelengths
  RgbIntegrated,  // spectral reflectances integrated against the CMFs per shading point (Cycles 4.2 style)
};
RenderMode render_mode_from_name(const std::string& name);  // "hybrid", "spectral", "rgb", "rgb_integrated"
const char* render_mode_name(RenderMode mode);

enum class IntegratorKind {
  Path,     // unidirectional path tracing with next-event estimation and MIS (the default)
  Whitted,  // the paper's tracer: direct light + specular recursion to max_depth (Table 1)
};
IntegratorKind integrator_kind_from_name(const std::string& name);  // "path", "whitted"
const char* integrator_kind_name(IntegratorKind kind);

// How the path integrator turns gathered RGB light into a spectrum at a spectral element
// (integrators/hybrid_path.h): the smooth linear basis (default), the upsampled primaries, or
// Jakob-Hanika per conversion (not additive, hence biased on stochastic sums: for measuring).
enum class RgbToSpectrumMethod { Smooth, Primaries, JakobHanika };

// Cycles 3.4's Light Paths (scene.cycles): the same names and meanings. A bounce is a scattering
// event; max_bounces caps all of them, the others each kind (diffuse reflection, glossy and
// specular reflection, transmission). When a cap is passed the path still takes the emission of
// the next surface or light it reaches (so max_bounces 0 is direct light with MIS), then ends.
// Clamps: the most one sample's contribution may add, as the sum of its RGB channels over 3 (0 =
// off); direct = light reaching the camera after at most one scattering, indirect = the rest.
inline constexpr int kMaxPathBounces = 1024;  // the most any bounce setting may ask for

struct LightPathSettings {
  int max_bounces = 12;
  int diffuse_bounces = 4;
  int glossy_bounces = 4;
  int transmission_bounces = 12;
  int transparent_max_bounces = 8;  // passes through transparent surfaces (and shadow-ray crossings)
  float sample_clamp_direct = 0.0f;
  float sample_clamp_indirect = 10.0f;
  int min_light_bounces = 0;  // Russian roulette starts after bounce min_light_bounces + 1
  // Cycles' debug direct_light_sampling_type: both strategies weighted by MIS (the default), or
  // only one of them (for checking that each alone converges to the same image).
  enum class DirectLight { MultipleImportance, NextEventOnly, ForwardOnly } direct_light = DirectLight::MultipleImportance;
};

struct RenderSettings {
  int samples = 16;         // camera samples per pixel, stratified over the pixel
  IntegratorKind integrator = IntegratorKind::Path;
  LightPathSettings light_paths;  // the path integrator's bounces and clamps
  RgbToSpectrumMethod rgb_to_spectrum = RgbToSpectrumMethod::Smooth;
  int max_depth = 8;        // Whitted: specular reflection/refraction bounces
  int threads = 0;          // 0 = all cores
  bool transparent = false; // Film > Transparent: background not shown, alpha = coverage
  int tile_size = 32;
  bool rows_bottom_up = false;  // output rows in Blender's order (row 0 at the bottom)
  // Render Region: only pixels x in [x0, x1), y in [y0, y1) (y down from the top) are traced,
  // and the result is that region's size (RenderResult). Empty (x1 <= x0): the whole frame.
  int region_x0 = 0, region_y0 = 0, region_x1 = 0, region_y1 = 0;
  // Width in pixels of the box the camera samples jitter over, centred on the pixel (Cycles'
  // Film > Pixel Filter width for a box); 0 puts every sample at the pixel centre.
  float filter_width = 1.0f;
  uint32_t seed = 0;
  // The frame whose sample pattern this render draws (with the seed, sampling.h pixel_seed):
  // the add-on passes Blender's frame when Animated Seed is on, else 0 (one pattern for all).
  int32_t frame = 0;
  bool world_lighting = true;  // the world colour lights surfaces (one shadow ray per hit)

  RenderMode mode = RenderMode::Hybrid;
  SpectralSettings spectral;  // the representation of the spectral part
  // RGB -> spectrum for RGB inputs that meet spectral work (upsampled lights, world, materials
  // in spectral mode, and the RGB part arriving at a spectral element).
  UpsamplingMethod upsampling = UpsamplingMethod::JakobHanika;
  // When set, the intermediate image is also written as a spectral EXR (spectral_exr.h): the
  // whole pixel's spectrum or its spectral part only (spectral_image.h), plus `passes`.
  std::string spectral_exr_path;
  SpectralExrContent spectral_exr_content = SpectralExrContent::Complete;
  // Data, light and Cryptomatte passes (render/passes.h).
  PassSettings passes;
  // Outputs beyond Combined. The intermediate image always keeps each pixel's RGB part and its
  // spectral part as XYZ (exact for every representation); the per-pixel spectrum itself (the
  // basis's film channels, tens of floats per pixel) is kept only when asked for or when a
  // spectral EXR is written: on this machine page faults make a 600x600x16 buffer cost ~0.1 s.
  bool spectrum_output = false;
  bool hybrid_passes = true;  // rgb_part, spectral_part, spectral_mask
  // Bound of the texture cache (OpenImageIO's max_memory_MB) for image textures.
  float texture_memory_mb = 1024.0f;
  // Width of the importance map of a world that varies (Cycles' World > Settings > Map
  // Resolution, 1024); 0: BSDF sampling only (Sampling > None).
  int world_map_resolution = 1024;
};

}  // namespace morpho
