// Renders a prepared scene in tiles on TBB worker threads. Progress and cancellation go
// through callbacks that are only ever called on the thread that called render(), so a Python
// caller re-takes its GIL only there.
//
// The pieces of a render are public so that the progressive viewport session
// (render_session.h) renders exactly what render() renders: a RenderFrame (the per-scene-state
// preparation) and render_samples() (a range of camera samples of some tiles into a film).
#pragma once

#include <atomic>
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
  int threads = 0;
  int tiles = 0;
};

struct RenderResult {
  int width = 0, height = 0;
  FilmPasses passes;                     // row 0 at the top
  std::vector<float> film_wavelengths_nm;  // wavelengths of passes.spectrum (empty: no spectral work)
  std::vector<NamedPass> named_passes;     // Depth, Normal, CryptoObject00, ... (settings.passes)
  std::vector<CryptomatteManifest> cryptomatte;  // one per Cryptomatte type asked for
  std::vector<std::string> warnings;     // what was asked for but could not be done; the rest is intact
  SpectralImageStats spectral_exr;       // the complete spectral EXR's correction (spectral_image.h)
  std::string spectral_description;      // what the spectral part was, for the stats line
  RenderStats stats;
  bool cancelled = false;
};

struct Tile {
  int x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1), rows from the top
};
// The tiles covering a width x height film, or only settings' region of it.
std::vector<Tile> make_tiles(int width, int height, const RenderSettings& settings);

// What a render prepares once for a state of the scene and its settings: the BVH (built or
// brought up to date after edits), the shading of the render mode, "auto" resolved, the
// spectral tables and the integrator. Films of any size are rendered with it.
// Where a frame's preparation went (seconds), for the viewport's latency decomposition.
struct FrameTimings {
  double bvh = 0.0;         // Scene::ensure_prepared: a full build, or the commit of edits since
  double shading = 0.0;     // materials rewritten for the mode, "auto" resolved
  double spectral = 0.0;    // SpectralScene: basis, upsampled spectra, film tables
  double integrator = 0.0;  // the integrator: the path tracer's light sampler (SceneLights)
};

class RenderFrame {
 public:
  RenderFrame(Scene& scene, const RenderSettings& requested);  // throws InputError
  ~RenderFrame();
  const Scene& scene() const { return scene_; }
  const RenderSettings& settings() const { return settings_; }  // "auto" resolved
  const SpectralScene* spectral_scene() const { return spectral_scene_.get(); }
  const SpectralBasis* basis() const;  // null without spectral work
  const Integrator& integrator() const { return *integrator_; }
  std::string spectral_description() const;
  double setup_seconds() const { return timings_.shading + timings_.spectral + timings_.integrator; }
  const FrameTimings& timings() const { return timings_; }

 private:
  Scene& scene_;
  RenderSettings settings_;
  std::string auto_reason_;
  std::unique_ptr<SpectralScene> spectral_scene_;
  std::unique_ptr<Integrator> integrator_;
  FrameTimings timings_;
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
// for callers that run their own threads (the viewport session).
void render_tile(const RenderFrame& frame, const Camera& camera, Film& film, const Tile& tile, SampleRange samples,
                 const std::atomic<bool>& cancel, RenderStats& stats, const PassTargets& passes = {});

// Renders `samples` of every tile into `film` (the camera's size) through the frame's
// integrator, in parallel in the calling thread's TBB arena. Stops early, between pixel rows,
// once `cancel` is set; `done_tiles` (optional) counts finished tiles. Adds to `stats.rays` and
// `stats.dropped_samples`. `passes` (render()'s passes beyond Combined) takes the same samples;
// the centre-sample passes are traced with the range that starts at sample 0.
void render_samples(const RenderFrame& frame, const Camera& camera, Film& film, const std::vector<Tile>& tiles,
                    SampleRange samples, const std::atomic<bool>& cancel, RenderStats& stats,
                    std::atomic<int>* done_tiles = nullptr, const PassTargets& passes = {});

// Prepares the scene (BVH) if needed and renders it. Throws InputError for scenes that cannot
// be rendered (no camera, invalid settings).
RenderResult render(Scene& scene, const RenderSettings& settings, const RenderCallbacks& callbacks = {});

}  // namespace morpho
