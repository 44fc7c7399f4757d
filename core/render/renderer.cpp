#include "render/renderer.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "base/error.h"
#include "render/film.h"
#include "render/render_outputs.h"
#include "render/spectral_auto.h"
#include "render/spectral_exr.h"
#include "render/spectral_sample.h"
#include "render/spectral_scene.h"

namespace morpho {
namespace {

struct Tile {
  int x0, y0, x1, y1;
};

// The pixels this render traces: the render region clamped to the frame, or the whole frame.
Tile render_area(int width, int height, const RenderSettings& settings) {
  if (settings.region_x1 > settings.region_x0 && settings.region_y1 > settings.region_y0) {
    const Tile area{std::clamp(settings.region_x0, 0, width), std::clamp(settings.region_y0, 0, height),
                    std::clamp(settings.region_x1, 0, width), std::clamp(settings.region_y1, 0, height)};
    if (area.x1 <= area.x0 || area.y1 <= area.y0) {
      throw InputError("render: the region [" + std::to_string(settings.region_x0) + ", " + std::to_string(settings.region_y0) +
                       ", " + std::to_string(settings.region_x1) + ", " + std::to_string(settings.region_y1) + "] lies outside the " +
                       std::to_string(width) + "x" + std::to_string(height) + " frame");
    }
    return area;
  }
  return {0, 0, width, height};
}

std::vector<Tile> make_tiles(const Tile& area, int size) {
  std::vector<Tile> tiles;
  for (int y = area.y0; y < area.y1; y += size)
    for (int x = area.x0; x < area.x1; x += size) tiles.push_back({x, y, std::min(x + size, area.x1), std::min(y + size, area.y1)});
  return tiles;
}

// The passes beyond Combined (render/pass_film.h); film is null when none is asked for.
struct PassTargets {
  const DataPasses* data = nullptr;
  PassFilm* film = nullptr;
};

// The CentreSample passes' own ray per pixel, through its centre, as Cycles' first sample.
// The films hold the render area only (a tile of a farm frame does not pay for the whole frame's
// buffers): pixel (x, y) of the frame is (x - area.x0, y - area.y0) of the films. Seeds and
// camera rays use the frame's pixel.
void trace_pixel_centres(const Tile& tile, const Tile& area, const Scene& scene, const PassTargets& passes, RayCounters& counters) {
  PrimaryPacket packet;
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x0 = tile.x0; x0 < tile.x1; x0 += 8) {
      const int x1 = std::min(x0 + 8, tile.x1);
      packet.generate(scene.camera(), x0, x1, y, nullptr);
      scene.embree().intersect8(packet.rays, packet.active, packet.hits);
      counters.primary += uint64_t(x1 - x0);
      for (int k = 0; k < x1 - x0; ++k) passes.film->add_centre(x0 + k - area.x0, y - area.y0, passes.data->evaluate(packet.rays[k], packet.hits[k], true));
    }
  }
}

void render_tile(const Tile& tile, const Tile& area, const Scene& scene, const Integrator& integrator, const RenderSettings& settings,
                 const SpectralScene* spectral_scene, Film& film, const PassTargets& passes, RayCounters& counters,
                 uint64_t& dropped, const std::atomic<bool>& cancel) {
  const Camera& camera = scene.camera();
  SampleStream streams[8];
  PrimaryPacket packet;
  SpectralSample spectral(spectral_scene);
  if (passes.film && passes.film->needs_centre()) trace_pixel_centres(tile, area, scene, passes, counters);
  const bool sample_passes = passes.film && passes.film->needs_samples();
  PassContributions light_passes(sample_passes ? passes.film->light_mask() : 0u);
  for (int s = 0; s < settings.samples; ++s) {
    for (int y = tile.y0; y < tile.y1; ++y) {
      if (cancel.load(std::memory_order_relaxed)) return;  // deep paths: a row at a time
      for (int x0 = tile.x0; x0 < tile.x1; x0 += 8) {
        const int x1 = std::min(x0 + 8, tile.x1);
        for (int k = 0; k < x1 - x0; ++k) {
          const uint64_t pixel = uint64_t(y) * uint64_t(camera.width()) + uint64_t(x0 + k);
          streams[k].pixel_seed = pixel_seed(settings.seed, settings.frame, pixel);
          streams[k].sample_index = uint32_t(s);
          streams[k].sample_count = uint32_t(settings.samples);
        }
        packet.generate(camera, x0, x1, y, streams, settings.filter_width);
        scene.embree().intersect8(packet.rays, packet.active, packet.hits);
        counters.primary += uint64_t(x1 - x0);
        const int film_x = x0 - area.x0, film_y = y - area.y0;
        for (int k = 0; k < x1 - x0; ++k) {
          if (!packet.active[k]) {
            // No camera ray (outside a fisheye's circle): no light, and nothing made transparent,
            // as in Cycles (the sample adds black with full coverage).
            film.add_sample(film_x + k, film_y, Radiance{}, 1.0f, nullptr);
            continue;
          }
          // Only Hero reads the wavelength dimension: the other bases skip hashing it.
          if (spectral.draws_wavelengths()) spectral.begin(streams[k].get_1d(kWavelengthDimension));
          float coverage = 0.0f;
          light_passes.clear();
          const Radiance L = integrator.shade_primary(packet.rays[k], packet.hits[k], streams[k], spectral, counters, coverage,
                                                      light_passes.any() ? &light_passes : nullptr);
          const bool finite = L.is_finite();
          if (finite) {
            counters.clamped_energy += film.add_sample(film_x + k, film_y, L, coverage, spectral.wavelengths());
          } else {
            ++dropped;  // never let a NaN reach the image
            film.add_sample(film_x + k, film_y, Radiance{}, coverage, nullptr);
          }
          // Data passes read the hit; the light passes are what the path integrator filed (none
          // for a dropped sample, as Combined).
          if (sample_passes) {
            passes.film->add_sample(film_x + k, film_y, passes.data->evaluate(packet.rays[k], packet.hits[k], false),
                                    light_passes.any() && finite ? &light_passes : nullptr, spectral.wavelengths());
          }
        }
      }
    }
  }
}

std::string describe(const SpectralBasis& basis) {
  const SpectralSettings& s = basis.settings();
  switch (s.representation) {
    case SpectralRepresentation::Sampled: return "sampled " + std::to_string(s.samples) + " bins";
    case SpectralRepresentation::Hero: return "hero " + std::to_string(s.samples) + " wavelengths";
    case SpectralRepresentation::Composite:
      return "composite M=" + std::to_string(s.fourier_terms) + " + " + std::to_string(basis.size() - s.fourier_terms) + " spikes";
  }
  return "";
}

}  // namespace

RenderResult render(Scene& scene, const RenderSettings& requested, const RenderCallbacks& callbacks) {
  if (requested.samples < 1) throw InputError("render: samples must be at least 1");
  if (requested.max_depth < 0) throw InputError("render: max depth must not be negative");
  if (requested.tile_size < 1) throw InputError("render: tile size must be at least 1");
  const LightPathSettings& lp = requested.light_paths;
  for (int bounces : {lp.max_bounces, lp.diffuse_bounces, lp.glossy_bounces, lp.transmission_bounces, lp.transparent_max_bounces,
                      lp.min_light_bounces}) {
    if (bounces < 0 || bounces > kMaxPathBounces) throw InputError("render: bounce limits must be within 0-1024");
  }
  if (!(lp.sample_clamp_direct >= 0.0f) || !(lp.sample_clamp_indirect >= 0.0f)) {
    throw InputError("render: sample clamps must not be negative (0 turns them off)");
  }
  if (!scene.prepared()) scene.prepare();
  const auto setup_start = std::chrono::steady_clock::now();
  scene.prepare_shading(requested);

  // "auto" becomes the cheapest representation that meets its tolerance on this scene.
  RenderSettings settings = requested;
  std::string auto_reason;
  if (settings.spectral.representation == SpectralRepresentation::Auto) {
    if (render_needs_spectral_basis(scene, settings)) {
      const SpectralChoice choice = choose_spectral_settings(scene, settings);
      settings.spectral = choice.settings;
      auto_reason = choice.reason;
    } else {
      settings.spectral.representation = SpectralRepresentation::Sampled;  // RGB-mode film reductions
    }
  }
  // Spectral tables are built when the render does spectral work or reduces films to RGB.
  std::unique_ptr<SpectralScene> spectral_scene;
  if (render_needs_spectral_basis(scene, settings) || !scene.films().empty()) {
    spectral_scene = std::make_unique<SpectralScene>(scene, settings);
  }
  const SpectralBasis* basis = spectral_scene && spectral_scene->has_basis() ? &spectral_scene->basis() : nullptr;
  const double setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();

  const Camera& camera = scene.camera();
  RenderResult result;
  const Tile area = render_area(camera.width(), camera.height(), settings);
  result.frame_width = camera.width();
  result.frame_height = camera.height();
  result.x0 = area.x0;
  result.y0 = area.y0;
  result.width = area.x1 - area.x0;
  result.height = area.y1 - area.y0;
  // The complete spectral EXR upsamples the RGB part alone, so it keeps the parts apart.
  const bool spectral_exr = !settings.spectral_exr_path.empty();
  const bool complete_exr = spectral_exr && settings.spectral_exr_content == SpectralExrContent::Complete;
  Film film(result.width, result.height, basis, settings.hybrid_passes || complete_exr, settings.spectrum_output || spectral_exr);
  Integrator integrator(scene, settings, spectral_scene.get());
  PassSettings pass_settings = settings.passes;
  drop_unavailable_passes(pass_settings, settings.integrator, result.warnings);
  std::unique_ptr<DataPasses> data_passes;
  std::unique_ptr<PassFilm> pass_film;
  if (!pass_settings.passes.empty()) {
    data_passes = std::make_unique<DataPasses>(scene, pass_settings);
    pass_film = std::make_unique<PassFilm>(result.width, result.height, pass_settings, basis, settings.hybrid_passes);
    result.warnings.insert(result.warnings.end(), data_passes->warnings().begin(), data_passes->warnings().end());
  }
  const PassTargets pass_targets{data_passes.get(), pass_film.get()};
  const std::vector<Tile> tiles = make_tiles(area, settings.tile_size);

  std::atomic<bool> cancel{false};
  std::atomic<int> done{0};
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool finished = false;
  RenderStats stats;
  std::exception_ptr failure;
  const int total = int(tiles.size());

  // Preparation (BVH, spectral tables) cannot be interrupted; ask once after it, before any
  // tile, so a Ctrl-C during a long BVH build stops right there.
  if (callbacks.cancel && callbacks.cancel()) cancel.store(true);
  if (callbacks.progress) callbacks.progress(0, total);

  const int threads = settings.threads > 0 ? settings.threads : tbb::this_task_arena::max_concurrency();
  const auto start = std::chrono::steady_clock::now();
  // The tiles run on a separate thread inside an arena sized by the thread setting; this
  // thread only reports progress and polls for cancellation.
  std::thread worker([&] {
    try {
      tbb::task_arena arena(threads);
      arena.execute([&] {
        tbb::parallel_for(size_t(0), tiles.size(), [&](size_t i) {
          if (cancel.load(std::memory_order_relaxed)) return;  // checked once per tile
          RayCounters counters;
          uint64_t dropped = 0;
          render_tile(tiles[i], area, scene, integrator, settings, spectral_scene.get(), film, pass_targets, counters, dropped,
                      cancel);
          {
            std::lock_guard<std::mutex> lock(mutex);
            stats.rays += counters;
            stats.dropped_samples += dropped;
          }
          done.fetch_add(1, std::memory_order_relaxed);
        });
      });
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    finished = true;
    finished_cv.notify_all();
  });

  std::exception_ptr callback_failure;  // a throwing callback stops the render, then rethrows
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex);
    if (finished_cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return finished; })) break;
    lock.unlock();
    if (callback_failure) continue;
    try {
      if (callbacks.progress) callbacks.progress(done.load(), total);
      if (callbacks.cancel && !cancel.load() && callbacks.cancel()) cancel.store(true);
    } catch (...) {
      callback_failure = std::current_exception();
      cancel.store(true);
    }
  }
  worker.join();
  if (failure) std::rethrow_exception(failure);
  if (callback_failure) std::rethrow_exception(callback_failure);
  if (callbacks.progress) callbacks.progress(done.load(), total);

  stats.render_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.bvh_seconds = scene.bvh_build_seconds();
  stats.spectral_setup_seconds = setup_seconds;
  stats.threads = threads;
  stats.tiles = total;
  result.stats = stats;
  result.cancelled = cancel.load();
  result.passes = film.resolve(settings.transparent, settings.rows_bottom_up);
  if (basis) {
    if (!result.passes.spectrum.empty()) result.film_wavelengths_nm = basis->film_wavelengths_nm();
    result.spectral_description = auto_reason.empty() ? describe(*basis) : auto_reason;
  } else {
    result.spectral_description = settings.mode == RenderMode::Hybrid ? "off (no spectral elements)" : "off";
  }
  if (pass_film) {
    result.named_passes = pass_film->resolve(settings.rows_bottom_up);
    for (const CryptomatteManifest& m : data_passes->manifests())
      if (pass_settings.has(m.kind)) result.cryptomatte.push_back(m);
  }
  if (spectral_exr) {
    // An unwritable file is reported; the render and its other outputs stay intact.
    try {
      write_spectral_output(settings, result);
    } catch (const InputError& e) {
      result.warnings.push_back(e.what());
    }
  }
  return result;
}

}  // namespace morpho
