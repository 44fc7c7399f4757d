// Renders a prepared scene in tiles on TBB worker threads. Progress and cancellation go
// through callbacks that are only ever called on the thread that called render(), so a Python
// caller re-takes its GIL only there.
//
// The pieces of a render are public so that the progressive viewport session
// (render_session.h) renders exactly what render() renders: a RenderFrame (the per-scene-state
// preparation) and render_samples() (a range of camera samples of some tiles into a film).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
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

struct Tile {
  int x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1), rows from the top
};

// The tiles of the frame (or of its render region), row by row, computed from their index: a
// 1-pixel tile size on a large frame is hundreds of millions of tiles, too many to store.
struct TileGrid {
  Tile area;  // the frame, or its region
  int size = 1;
  int columns = 0, rows = 0;
  int64_t count() const { return int64_t(columns) * rows; }
  Tile at(int64_t i) const {
    const int x = area.x0 + int(i % columns) * size, y = area.y0 + int(i / columns) * size;
    return {x, y, std::min(x + size, area.x1), std::min(y + size, area.y1)};
  }
};
// The tiles covering a width x height frame, or only settings' region of it; throws InputError
// for a region outside the frame.
TileGrid make_tiles(int width, int height, const RenderSettings& settings);

// Where a frame's preparation went (seconds), for the viewport's latency decomposition.
struct FrameTimings {
  double bvh = 0.0;         // Scene::ensure_prepared: a full build, or the commit of edits since
  double shading = 0.0;     // materials rewritten for the mode, "auto" resolved
  double spectral = 0.0;    // SpectralScene: basis, upsampled spectra, film tables
  double integrator = 0.0;  // the integrator: the path tracer's light sampler (SceneLights)
};

// What a render prepares once for a state of the scene and its settings: the settings checked,
// the BVH (built or brought up to date after edits), the shading of the render mode, "auto"
// resolved, the spectral tables and the integrator. Films of any size are rendered with it.
// The caller holds the scene's Scene::RenderScope (render/scene.h) while it exists.
class RenderFrame {
 public:
  RenderFrame(Scene& scene, const RenderSettings& requested);  // throws InputError naming the key
  ~RenderFrame();
  const Scene& scene() const { return scene_; }
  const RenderSettings& settings() const { return settings_; }  // "auto" resolved
  const SpectralScene* spectral_scene() const { return spectral_scene_.get(); }
  const SpectralBasis* basis() const;  // null without spectral work
  const Integrator& integrator() const { return *integrator_; }
  std::string spectral_description() const;
  double setup_seconds() const { return timings_.shading + timings_.spectral + timings_.integrator; }
  const FrameTimings& timings() const { return timings_; }
  // What the frame changed or left out (a Whitted depth clamped, emission lines beyond the basis).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  Scene& scene_;
  RenderSettings settings_;
  std::string auto_reason_;
  std::unique_ptr<SpectralScene> spectral_scene_;
  std::unique_ptr<Integrator> integrator_;
  FrameTimings timings_;
  std::vector<std::string> warnings_;
};

// Camera samples [first, first + count) of `total` per pixel (the stratification's count).
struct SampleRange {
  int first = 0, count = 1, total = 1;
};

// The passes beyond Combined (render/pass_film.h); film is null when none is asked for.
struct PassTargets {
  const DataPasses* data = nullptr;
  PassFilm* film = nullptr;
};

// One tile of render_samples() on the calling thread, adding to `stats` (not synchronised):
// for callers that run their own threads (the viewport session). `film` (and the passes' film)
// holds the frame pixels of `film_area`: frame pixel (x, y) is film pixel (x - x0, y - y0).
// Seeds and camera rays use the frame's pixel.
void render_tile(const RenderFrame& frame, const Camera& camera, Film& film, const Tile& film_area, const Tile& tile,
                 SampleRange samples, const std::atomic<bool>& cancel, RenderStats& stats, const PassTargets& passes = {});

// Renders `samples` of every tile into `film` (the size of tiles.area, the frame or its region)
// through the frame's integrator, in parallel in the calling thread's TBB arena. Stops early,
// between pixel rows, once `cancel` is set; `done_tiles` (optional) counts finished tiles. Adds
// to `stats.rays`, `stats.dropped_samples` and `stats.clamped_samples`. `passes` (render()'s
// passes beyond Combined) takes the same samples; the centre-sample passes are traced with the
// range that starts at sample 0.
void render_samples(const RenderFrame& frame, const Camera& camera, Film& film, const TileGrid& tiles, SampleRange samples,
                    const std::atomic<bool>& cancel, RenderStats& stats, std::atomic<int>* done_tiles = nullptr,
                    const PassTargets& passes = {});

// Prepares the scene (BVH) if needed and renders it. Throws InputError for scenes that cannot
// be rendered (no camera, invalid settings), BusyError while the scene renders already (the
// scene is locked for the whole call: render/scene.h), std::bad_alloc naming the frame size when
// its buffers do not fit, and whatever a callback throws (after the tiles have stopped).
RenderResult render(Scene& scene, const RenderSettings& settings, const RenderCallbacks& callbacks = {});

}  // namespace morpho
