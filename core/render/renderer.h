// Renders a prepared scene in tiles on TBB worker threads. Progress and cancellation go
// through callbacks that are only ever called on the thread that called render(), so a Python
// caller re-takes its GIL only there.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "render/data_passes.h"
#include "render/film.h"
#include "render/integrator.h"
#include "render/pass_film.h"
#include "render/render_settings.h"
#include "render/scene.h"

namespace morpho {

struct RenderCallbacks {
  std::function<void(int done_tiles, int total_tiles)> progress;  // may be empty
  std::function<bool()> cancel;                                     // may be empty; true = stop
};

struct RenderStats {
  double bvh_seconds = 0.0;
  double spectral_setup_seconds = 0.0;  // building the spectral tables of this render
  double render_seconds = 0.0;
  RayCounters rays;
  uint64_t dropped_samples = 0;  // non-finite radiance samples discarded
  uint64_t clamped_samples = 0;  // samples above limits::kMaxSampleValue, scaled down to it
  int threads = 0;
  int tiles = 0;
};

struct RenderResult {
  // Every image below is the rendered area: the render region (settings.region_*) or the whole
  // frame, width x height pixels at (x0, y0) of the frame_width x frame_height frame (rows from
  // the top).
  int width = 0, height = 0;
  int x0 = 0, y0 = 0, frame_width = 0, frame_height = 0;
  FilmPasses passes;                     // row 0 at the top
  std::vector<float> film_wavelengths_nm;  // wavelengths of passes.spectrum (empty: no spectral work)
  std::vector<NamedPass> named_passes;     // Depth, Normal, CryptoObject00, ... (settings.passes)
  std::vector<CryptomatteManifest> cryptomatte;  // one per Cryptomatte type asked for
  // What was asked for but could not be done (the rest is intact) and what the render changed or
  // left out: clamped settings, dropped or clamped samples, cut paths, spikes beyond the basis.
  std::vector<std::string> warnings;
  SpectralImageStats spectral_exr;       // the complete spectral EXR's correction (spectral_image.h)
  std::string spectral_description;      // what the spectral part was, for the stats line
  RenderStats stats;
  bool cancelled = false;
};

// Prepares the scene (BVH) if needed and renders it. Throws InputError for scenes that cannot
// be rendered (no camera, invalid settings), BusyError while the scene renders already (the
// scene is locked for the whole call: render/scene.h), std::bad_alloc naming the frame size when
// its buffers do not fit, and whatever a callback throws (after the tiles have stopped).
RenderResult render(Scene& scene, const RenderSettings& settings, const RenderCallbacks& callbacks = {});

}  // namespace morpho
