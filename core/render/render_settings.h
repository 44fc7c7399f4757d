// Per-render settings, from Blender's render properties.
#pragma once

#include <cstdint>
#include <string>

#include "color/upsampling.h"
#include "render/spectral_basis.h"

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

struct RenderSettings {
  int samples = 16;         // camera samples per pixel, stratified over the pixel
  int max_depth = 8;        // specular reflection/refraction bounces
  int threads = 0;          // 0 = all cores
  bool transparent = false; // Film > Transparent: background not shown, alpha = coverage
  int tile_size = 32;
  bool rows_bottom_up = false;  // output rows in Blender's order (row 0 at the bottom)
  // Render Region: only pixels x in [x0, x1), y in [y0, y1) (y down from the top) are traced;
  // the rest of the frame stays black with alpha 0. Empty (x1 <= x0) means the whole frame.
  int region_x0 = 0, region_y0 = 0, region_x1 = 0, region_y1 = 0;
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
  // When set, the intermediate image is also written as a spectral EXR (spectral_exr.h).
  std::string spectral_exr_path;
  // Outputs beyond Combined. The intermediate image always keeps each pixel's RGB part and its
  // spectral part as XYZ (exact for every representation); the per-pixel spectrum itself (the
  // basis's film channels, tens of floats per pixel) is kept only when asked for or when a
  // spectral EXR is written: on this machine page faults make a 600x600x16 buffer cost ~0.1 s.
  bool spectrum_output = false;
  bool hybrid_passes = true;  // rgb_part, spectral_part, spectral_mask
};

}  // namespace morpho
