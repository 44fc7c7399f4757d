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

std::vector<Tile> make_tiles(int width, int height, const RenderSettings& settings) {
  Tile area{0, 0, width, height};
  if (settings.region_x1 > settings.region_x0 && settings.region_y1 > settings.region_y0) {
    area = {std::clamp(settings.region_x0, 0, width), std::clamp(settings.region_y0, 0, height),
            std::clamp(settings.region_x1, 0, width), std::clamp(settings.region_y1, 0, height)};
  }
  const int size = settings.tile_size;
  std::vector<Tile> tiles;
  for (int y = area.y0; y < area.y1; y += size)
    for (int x = area.x0; x < area.x1; x += size) tiles.push_back({x, y, std::min(x + size, area.x1), std::min(y + size, area.y1)});
  return tiles;
}

namespace {

// The CentreSample passes' own ray per pixel, through its centre, as Cycles' first sample.
void trace_pixel_centres(const Tile& tile, const Scene& scene, const Camera& camera, const PassTargets& passes,
                         RayCounters& counters) {
  PrimaryPacket packet;
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x0 = tile.x0; x0 < tile.x1; x0 += 8) {
      const int x1 = std::min(x0 + 8, tile.x1);
      packet.generate(camera, x0, x1, y, nullptr);
      scene.embree().intersect8(packet.rays, packet.active, packet.hits);
      counters.primary += uint64_t(x1 - x0);
      for (int k = 0; k < x1 - x0; ++k) passes.film->add_centre(x0 + k, y, passes.data->evaluate(packet.rays[k], packet.hits[k], true));
    }
  }
}

void trace_tile(const Tile& tile, const Scene& scene, const Camera& camera, const Integrator& integrator,
                const RenderSettings& settings, const SpectralScene* spectral_scene, SampleRange samples, Film& film,
                const PassTargets& passes, const std::atomic<bool>& cancel, RayCounters& counters, uint64_t& dropped) {
  SampleStream streams[8];
  PrimaryPacket packet;
  SpectralSample spectral(spectral_scene);
  // The centre ray once per pixel: with the first range of samples.
  if (passes.film && passes.film->needs_centre() && samples.first == 0) trace_pixel_centres(tile, scene, camera, passes, counters);
  const bool sample_passes = passes.film && passes.film->needs_samples();
  PassContributions light_passes(sample_passes ? passes.film->light_mask() : 0u);
  for (int s = samples.first; s < samples.first + samples.count; ++s) {
    for (int y = tile.y0; y < tile.y1; ++y) {
      if (cancel.load(std::memory_order_relaxed)) return;  // deep paths: a row at a time
      for (int x0 = tile.x0; x0 < tile.x1; x0 += 8) {
        const int x1 = std::min(x0 + 8, tile.x1);
        for (int k = 0; k < x1 - x0; ++k) {
          const uint64_t pixel = uint64_t(y) * uint64_t(camera.width()) + uint64_t(x0 + k);
          streams[k].pixel_seed = pixel_seed(settings.seed, settings.frame, pixel);
          streams[k].sample_index = uint32_t(s);
          streams[k].sample_count = uint32_t(samples.total);
        }
        packet.generate(camera, x0, x1, y, streams, settings.filter_width);
        scene.embree().intersect8(packet.rays, packet.active, packet.hits);
        counters.primary += uint64_t(x1 - x0);
        for (int k = 0; k < x1 - x0; ++k) {
          if (!packet.active[k]) {
            // No camera ray (outside a fisheye's circle): no light, and nothing made transparent,
            // as in Cycles (the sample adds black with full coverage).
            film.add_sample(x0 + k, y, Radiance{}, 1.0f, nullptr);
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
            counters.clamped_energy += film.add_sample(x0 + k, y, L, coverage, spectral.wavelengths());
          } else {
            ++dropped;  // never let a NaN reach the image
            film.add_sample(x0 + k, y, Radiance{}, coverage, nullptr);
          }
          // Data passes read the hit; the light passes are what the path integrator filed (none
          // for a dropped sample, as Combined).
          if (sample_passes) {
            passes.film->add_sample(x0 + k, y, passes.data->evaluate(packet.rays[k], packet.hits[k], false),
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

RenderFrame::RenderFrame(Scene& scene, const RenderSettings& requested) : scene_(scene), settings_(requested) {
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
  using Clock = std::chrono::steady_clock;
  auto lap = [start = Clock::now()]() mutable {
    const Clock::time_point now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - start).count();
    start = now;
    return seconds;
  };
  scene.ensure_prepared();
  timings_.bvh = lap();
  scene.prepare_shading(requested);

  // "auto" becomes the cheapest representation that meets its tolerance on this scene.
  if (settings_.spectral.representation == SpectralRepresentation::Auto) {
    if (render_needs_spectral_basis(scene, settings_)) {
      const SpectralChoice choice = choose_spectral_settings(scene, settings_);
      settings_.spectral = choice.settings;
      auto_reason_ = choice.reason;
    } else {
      settings_.spectral.representation = SpectralRepresentation::Sampled;  // RGB-mode film reductions
    }
  }
  timings_.shading = lap();
  // Spectral tables are built when the render does spectral work or reduces films to RGB.
  if (render_needs_spectral_basis(scene, settings_) || !scene.films().empty()) {
    spectral_scene_ = std::make_unique<SpectralScene>(scene, settings_);
  }
  timings_.spectral = lap();
  integrator_ = std::make_unique<Integrator>(scene, settings_, spectral_scene_.get());
  timings_.integrator = lap();
}

RenderFrame::~RenderFrame() = default;

const SpectralBasis* RenderFrame::basis() const {
  return spectral_scene_ && spectral_scene_->has_basis() ? &spectral_scene_->basis() : nullptr;
}

std::string RenderFrame::spectral_description() const {
  if (const SpectralBasis* b = basis()) return auto_reason_.empty() ? describe(*b) : auto_reason_;
  return settings_.mode == RenderMode::Hybrid ? "off (no spectral elements)" : "off";
}

void render_tile(const RenderFrame& frame, const Camera& camera, Film& film, const Tile& tile, SampleRange samples,
                 const std::atomic<bool>& cancel, RenderStats& stats, const PassTargets& passes) {
  RayCounters counters;
  uint64_t dropped = 0;
  trace_tile(tile, frame.scene(), camera, frame.integrator(), frame.settings(), frame.spectral_scene(), samples, film,
             passes, cancel, counters, dropped);
  stats.rays += counters;
  stats.dropped_samples += dropped;
}

void render_samples(const RenderFrame& frame, const Camera& camera, Film& film, const std::vector<Tile>& tiles,
                    SampleRange samples, const std::atomic<bool>& cancel, RenderStats& stats,
                    std::atomic<int>* done_tiles, const PassTargets& passes) {
  std::mutex mutex;
  tbb::parallel_for(size_t(0), tiles.size(), [&](size_t i) {
    if (cancel.load(std::memory_order_relaxed)) return;  // checked per tile and per row inside it
    RenderStats tile_stats;
    render_tile(frame, camera, film, tiles[i], samples, cancel, tile_stats, passes);
    {
      std::lock_guard<std::mutex> lock(mutex);
      stats.rays += tile_stats.rays;
      stats.dropped_samples += tile_stats.dropped_samples;
    }
    if (done_tiles) done_tiles->fetch_add(1, std::memory_order_relaxed);
  });
}

RenderResult render(Scene& scene, const RenderSettings& requested, const RenderCallbacks& callbacks) {
  const RenderFrame frame(scene, requested);
  const RenderSettings& settings = frame.settings();
  const SpectralBasis* basis = frame.basis();

  const Camera& camera = scene.camera();
  RenderResult result;
  result.width = camera.width();
  result.height = camera.height();
  // The complete spectral EXR upsamples the RGB part alone, so it keeps the parts apart.
  const bool spectral_exr = !settings.spectral_exr_path.empty();
  const bool complete_exr = spectral_exr && settings.spectral_exr_content == SpectralExrContent::Complete;
  Film film(result.width, result.height, basis, settings.hybrid_passes || complete_exr, settings.spectrum_output || spectral_exr);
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
  const std::vector<Tile> tiles = make_tiles(result.width, result.height, settings);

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
        render_samples(frame, camera, film, tiles, SampleRange{0, settings.samples, settings.samples}, cancel, stats, &done,
                       pass_targets);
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
  stats.spectral_setup_seconds = frame.setup_seconds();
  stats.threads = threads;
  stats.tiles = total;
  result.stats = stats;
  result.cancelled = cancel.load();
  result.passes = film.resolve(settings.transparent, settings.rows_bottom_up);
  if (basis && !result.passes.spectrum.empty()) result.film_wavelengths_nm = basis->film_wavelengths_nm();
  result.spectral_description = frame.spectral_description();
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
