#include "render/renderer.h"

#include <sys/resource.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <new>
#include <stdexcept>
#include <thread>

#include "base/error.h"
#include "base/limits.h"
#include "render/film.h"
#include "render/render_outputs.h"
#include "render/spectral_auto.h"
#include "render/spectral_exr.h"
#include "render/spectral_sample.h"
#include "render/spectral_scene.h"

namespace morpho {

TileGrid make_tiles(int width, int height, const RenderSettings& settings) {
  Tile area{0, 0, width, height};
  if (settings.region_x1 > settings.region_x0 && settings.region_y1 > settings.region_y0) {
    area = {std::clamp(settings.region_x0, 0, width), std::clamp(settings.region_y0, 0, height),
            std::clamp(settings.region_x1, 0, width), std::clamp(settings.region_y1, 0, height)};
    if (area.x1 <= area.x0 || area.y1 <= area.y0) {
      throw InputError("render settings: 'region' [" + std::to_string(settings.region_x0) + ", " +
                       std::to_string(settings.region_y0) + ", " + std::to_string(settings.region_x1) + ", " +
                       std::to_string(settings.region_y1) + "] lies outside the " + std::to_string(width) + " x " +
                       std::to_string(height) + " image");
    }
  }
  const int size = settings.tile_size;
  TileGrid grid{area, size, int((int64_t(area.x1 - area.x0) + size - 1) / size), int((int64_t(area.y1 - area.y0) + size - 1) / size)};
  return grid;
}

namespace {

// Per-tile tallies of what the film did not take as it came.
struct SampleTally {
  uint64_t dropped = 0;  // non-finite samples, replaced by black
  uint64_t clamped = 0;  // samples above limits::kMaxSampleValue, scaled down to it
};

float largest_magnitude(const Radiance& L) {
  float m = std::max({std::abs(L.rgb.r), std::abs(L.rgb.g), std::abs(L.rgb.b)});
  for (int i = 0; i < L.spectral.size(); ++i) m = std::max(m, std::abs(L.spectral[i]));
  return m;
}

// The CentreSample passes' own ray per pixel, through its centre, as Cycles' first sample.
// The films hold the render area only (a tile of a farm frame does not pay for the whole frame's
// buffers): pixel (x, y) of the frame is (x - area.x0, y - area.y0) of the films. Seeds and
// camera rays use the frame's pixel.
void trace_pixel_centres(const Tile& tile, const Tile& area, const Scene& scene, const Camera& camera, const PassTargets& passes,
                         RayCounters& counters) {
  PrimaryPacket packet;
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x0 = tile.x0; x0 < tile.x1; x0 += 8) {
      const int x1 = std::min(x0 + 8, tile.x1);
      packet.generate(camera, x0, x1, y, nullptr);
      scene.embree().intersect8(packet.rays, packet.active, packet.hits);
      counters.primary += uint64_t(x1 - x0);
      for (int k = 0; k < x1 - x0; ++k) passes.film->add_centre(x0 + k - area.x0, y - area.y0, passes.data->evaluate(packet.ray(k), packet.hits[k], true));
    }
  }
}

// The tile in packets of eight pixels along a row, each packet's samples one after the other
// (pixel-block-major): every pixel still takes its samples in order, so the film's sums are
// those of a sample-major loop bit for bit, while the packet's seeds are hashed once and its
// rays, film and scene data stay in cache from one sample to the next. Cancellation is checked
// before every sample of every packet, so a tile with a huge sample count stops within one
// packet's work.
void trace_tile(const Tile& tile, const Tile& area, const Scene& scene, const Camera& camera, const Integrator& integrator,
                const RenderSettings& settings, const SpectralScene* spectral_scene, SampleRange samples, Film& film,
                const PassTargets& passes, const std::atomic<bool>& cancel, RayCounters& counters, SampleTally& tally) {
  SampleStream streams[8];
  PrimaryPacket packet;
  SpectralSample spectral(spectral_scene);
  // The centre ray once per pixel: with the first range of samples.
  if (passes.film && passes.film->needs_centre() && samples.first == 0) trace_pixel_centres(tile, area, scene, camera, passes, counters);
  const bool sample_passes = passes.film && passes.film->needs_samples();
  PassContributions light_passes(sample_passes ? passes.film->light_mask() : 0u);
  // The data passes read the camera hit's normals from the integrator's point of it.
  light_passes.want_camera_normals(sample_passes && passes.data->reads_camera_hit());
  const bool integrator_passes = light_passes.any() || light_passes.wants_camera_normals();
  // Each packet pixel's passes summed over its samples, added to the pass film once per pixel.
  PassFilm::PixelSums pixel_sums[8];
  if (sample_passes)
    for (PassFilm::PixelSums& sums : pixel_sums) sums = passes.film->make_pixel_sums();
  // A sky sample's radiance where it is one value for the render (and a finite one below the
  // film's limit, so the checks below would pass it unchanged): added without shading it.
  // With passes its light passes are known too: the Environment pass takes that radiance (where
  // the integrator files it there) and no other light pass gets anything; the data passes read
  // the miss as they do after shading it.
  const Radiance* sky = integrator.constant_camera_miss();
  if (sky && (!sky->is_finite() || largest_magnitude(*sky) > limits::kMaxSampleValue)) sky = nullptr;
  const bool sky_environment =
      sky && sample_passes && integrator.camera_miss_files_environment() && light_passes.wants(PassKind::Environment);
  // Without a spectral part the sky adds its RGB and no clamped energy (Film::add_rgb_sample);
  // without passes a packet's sky samples go to the film together (Film::add_rgb_samples).
  const bool sky_rgb = sky && !sky->has_spectral();
  const bool sky_packets = sky_rgb && !sample_passes;
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x0 = tile.x0; x0 < tile.x1; x0 += 8) {
      const int x1 = std::min(x0 + 8, tile.x1);
      for (int k = 0; k < x1 - x0; ++k) {
        const uint64_t pixel = uint64_t(y) * uint64_t(camera.width()) + uint64_t(x0 + k);
        streams[k].set_pixel(pixel_seed(settings.seed, settings.frame, pixel), uint32_t(samples.total));
      }
      const auto add_pixel_passes = [&] {
        if (sample_passes)
          for (int k = 0; k < x1 - x0; ++k) passes.film->add_pixel(x0 + k - area.x0, y - area.y0, pixel_sums[k]);
      };
      for (int s = samples.first; s < samples.first + samples.count; ++s) {
        if (cancel.load(std::memory_order_relaxed)) {  // deep paths: a packet's sample at a time
          add_pixel_passes();  // the passes keep the samples the film took
          return;
        }
        for (int k = 0; k < x1 - x0; ++k) streams[k].sample_index = uint32_t(s);
        packet.generate(camera, x0, x1, y, streams, settings.filter_width);
        scene.embree().intersect8(packet.rays, packet.active, packet.hits);
        counters.primary += uint64_t(x1 - x0);
        const int film_x = x0 - area.x0, film_y = y - area.y0;
        if (sky_packets) {
          uint32_t sky_lanes = 0;
          for (int k = 0; k < x1 - x0; ++k) sky_lanes |= uint32_t(packet.active[k] && !packet.hits[k].valid()) << k;
          film.add_rgb_samples(film_x, film_y, sky_lanes, sky->rgb);
        }
        // Data passes read the hit; the light passes are what was filed for the sample (none for
        // a dropped or scaled sample, as Combined).
        const auto add_sample_passes = [&](int k, bool light_usable) {
          passes.film->add_sample(pixel_sums[k], film_x + k, film_y, *passes.data, packet.ray(k), packet.hits[k],
                                  light_passes.camera_normals(), light_passes.any() && light_usable ? &light_passes : nullptr,
                                  spectral.wavelengths());
        };
        for (int k = 0; k < x1 - x0; ++k) {
          if (!packet.active[k]) {
            // No camera ray (outside a fisheye's circle): no light, and nothing made transparent,
            // as in Cycles (the sample adds black with full coverage).
            film.add_sample(film_x + k, film_y, Radiance{}, 1.0f, nullptr);
            continue;
          }
          if (sky && !packet.hits[k].valid()) {
            if (sky_packets) continue;  // added above
            if (sky_rgb) film.add_rgb_sample(film_x + k, film_y, sky->rgb, 0.0f);
            else counters.clamped_energy += film.add_sample(film_x + k, film_y, *sky, 0.0f, spectral.wavelengths());
            if (sample_passes) {
              light_passes.clear();
              if (sky_environment) *light_passes.slot(PassKind::Environment) = *sky;
              add_sample_passes(k, true);
            }
            continue;
          }
          // Only Hero reads the wavelength dimension: the other bases skip hashing it.
          if (spectral.draws_wavelengths()) spectral.begin(streams[k].get_1d(kWavelengthDimension));
          float coverage = 0.0f;
          light_passes.clear();
          const Radiance L = integrator.shade_primary(packet.ray(k), packet.hits[k], streams[k], spectral, counters, coverage,
                                                      integrator_passes ? &light_passes : nullptr);
          bool passes_usable = false;  // light passes of a dropped or scaled sample are left out
          if (!L.is_finite()) {
            ++tally.dropped;  // never let a NaN reach the image
            film.add_sample(film_x + k, film_y, Radiance{}, coverage, nullptr);
          } else if (const float magnitude = largest_magnitude(L); magnitude > limits::kMaxSampleValue) {
            // The film sums floats: a sample above the limit is scaled down so that no sum overflows.
            ++tally.clamped;
            Radiance scaled;
            scaled.add_scaled(L, limits::kMaxSampleValue / magnitude);
            counters.clamped_energy += film.add_sample(film_x + k, film_y, scaled, coverage, spectral.wavelengths());
          } else {
            counters.clamped_energy += film.add_sample(film_x + k, film_y, L, coverage, spectral.wavelengths());
            passes_usable = true;
          }
          if (sample_passes) add_sample_passes(k, passes_usable);
        }
      }
      add_pixel_passes();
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
    case SpectralRepresentation::Auto:
      // A basis is always built from a resolved representation (the renderer picks one and keeps
      // its reason in auto_reason_), so this names the request rather than a basis.
      return "auto";
  }
  return "";
}

// What a frame's buffers need, for the out-of-memory message.
double film_gigabytes(int width, int height, const SpectralBasis* basis, const RenderSettings& settings) {
  double per_pixel = 20.0 + 16.0;  // sums (RGB, coverage, count) and the RGBA result
  if (basis && (settings.hybrid_passes || settings.spectral_exr_content == SpectralExrContent::Complete)) per_pixel += 16.0 + 28.0;
  if (basis && (settings.spectrum_output || !settings.spectral_exr_path.empty())) {
    per_pixel += 4.0 * double(basis->film_size() + basis->film_wavelengths_nm().size());
  }
  return per_pixel * double(width) * double(height) / double(1 << 30);
}

// Memory this process may still take: Linux's MemAvailable, and what an address-space limit
// (ulimit -v) leaves. Infinity where neither can be read.
double available_bytes() {
  double available = std::numeric_limits<double>::infinity();
  if (std::FILE* meminfo = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    while (std::fgets(line, sizeof(line), meminfo)) {
      unsigned long long kib = 0;
      if (std::sscanf(line, "MemAvailable: %llu kB", &kib) == 1) available = double(kib) * 1024.0;
    }
    std::fclose(meminfo);
  }
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    double used = 0.0;
    if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
      unsigned long long pages = 0;
      if (std::fscanf(statm, "%llu", &pages) == 1) used = double(pages) * double(sysconf(_SC_PAGESIZE));
      std::fclose(statm);
    }
    available = std::min(available, double(limit.rlim_cur) - used);
  }
  return available;
}

// std::bad_alloc with a message that names the cause (pybind11 maps it to MemoryError).
class FrameTooLarge : public std::bad_alloc {
 public:
  explicit FrameTooLarge(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

}  // namespace

RenderFrame::RenderFrame(Scene& scene, const RenderSettings& requested) : scene_(scene), settings_(requested) {
  if (requested.samples < 1 || requested.samples > limits::kMaxSamples) {
    throw InputError("render settings: 'samples' must be within 1 to " + std::to_string(limits::kMaxSamples));
  }
  if (requested.max_depth < 0 || requested.max_depth > limits::kMaxDepth) {
    throw InputError("render settings: 'max_depth' must be within 0 to " + std::to_string(limits::kMaxDepth));
  }
  if (requested.tile_size < 1) throw InputError("render settings: 'tile_size' must be at least 1");
  if (requested.threads < 0) throw InputError("render settings: 'threads' must not be negative (0 = all cores)");
  using Clock = std::chrono::steady_clock;
  auto lap = [start = Clock::now()]() mutable {
    const Clock::time_point now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - start).count();
    start = now;
    return seconds;
  };
  scene.check_meshes();  // the borrowed index arrays may have changed since add_mesh
  scene.ensure_prepared();
  timings_.bvh = lap();
  scene.prepare_shading(requested);

  if (settings_.integrator == IntegratorKind::Whitted && settings_.max_depth > limits::kMaxRecursionDepth) {
    warnings_.push_back("max_depth " + std::to_string(settings_.max_depth) + " is more than the Whitted integrator follows; " +
                        "specular paths stop after " + std::to_string(limits::kMaxRecursionDepth) + " bounces");
    settings_.max_depth = limits::kMaxRecursionDepth;
  }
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
  if (spectral_scene_ && spectral_scene_->dropped_spikes() > 0) {
    warnings_.push_back("composite: the " + std::to_string(spectral_scene_->dropped_spikes()) +
                        " weakest emission lines of the lights are left out (at most 'max_spikes' = " +
                        std::to_string(settings_.spectral.max_spikes) + " and " +
                        std::to_string(kMaxSpectralSamples - 2 * settings_.spectral.fourier_terms) + " fit the basis)");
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

void render_tile(const RenderFrame& frame, const Camera& camera, Film& film, const Tile& film_area, const Tile& tile,
                 SampleRange samples, const std::atomic<bool>& cancel, RenderStats& stats, const PassTargets& passes) {
  RayCounters counters;
  SampleTally tally;
  trace_tile(tile, film_area, frame.scene(), camera, frame.integrator(), frame.settings(), frame.spectral_scene(), samples,
             film, passes, cancel, counters, tally);
  stats.rays += counters;
  stats.dropped_samples += tally.dropped;
  stats.clamped_samples += tally.clamped;
}

void render_samples(const RenderFrame& frame, const Camera& camera, Film& film, const TileGrid& tiles, SampleRange samples,
                    const std::atomic<bool>& cancel, RenderStats& stats, std::atomic<int>* done_tiles,
                    const PassTargets& passes) {
  std::mutex mutex;
  tbb::parallel_for(int64_t(0), tiles.count(), [&](int64_t i) {
    if (cancel.load(std::memory_order_relaxed)) return;  // and inside the tile, per row
    RenderStats tile_stats;
    render_tile(frame, camera, film, tiles.area, tiles.at(i), samples, cancel, tile_stats, passes);
    {
      std::lock_guard<std::mutex> lock(mutex);
      stats.rays += tile_stats.rays;
      stats.dropped_samples += tile_stats.dropped_samples;
      stats.clamped_samples += tile_stats.clamped_samples;
    }
    if (done_tiles) done_tiles->fetch_add(1, std::memory_order_relaxed);
  });
}

RenderResult render(Scene& scene, const RenderSettings& requested, const RenderCallbacks& callbacks) {
  // The concurrency contract (render/scene.h): no edit and no second render until this returns.
  const Scene::RenderScope scope(scene, "render");
  const RenderFrame frame(scene, requested);
  const RenderSettings& settings = frame.settings();
  const SpectralBasis* basis = frame.basis();
  std::vector<std::string> warnings = frame.warnings();

  const Camera& camera = scene.camera();
  RenderResult result;
  // The films hold the render area only (a farm tile does not pay for the whole frame's buffers).
  const TileGrid tiles = make_tiles(camera.width(), camera.height(), settings);
  const Tile area = tiles.area;
  result.frame_width = camera.width();
  result.frame_height = camera.height();
  result.x0 = area.x0;
  result.y0 = area.y0;
  result.width = area.x1 - area.x0;
  result.height = area.y1 - area.y0;
  // The complete spectral EXR upsamples the RGB part alone, so it keeps the parts apart.
  const bool spectral_exr = !settings.spectral_exr_path.empty();
  const bool complete_exr = spectral_exr && settings.spectral_exr_content == SpectralExrContent::Complete;
  auto out_of_memory = [&] {
    char gigabytes[32];
    std::snprintf(gigabytes, sizeof(gigabytes), "%.1f", film_gigabytes(result.width, result.height, basis, settings));
    return FrameTooLarge("render: not enough memory for the " + std::to_string(result.width) + " x " +
                         std::to_string(result.height) + " frame ('resolution_x', 'resolution_y'; its buffers need about " +
                         gigabytes + " GiB): lower the resolution, or turn off the spectrum output and hybrid passes");
  };
  // A frame that cannot fit fails now, with its size, instead of after paging in gigabytes.
  if (film_gigabytes(result.width, result.height, basis, settings) * double(1 << 30) > available_bytes()) throw out_of_memory();
  std::unique_ptr<Film> film_storage;
  try {
    film_storage = std::make_unique<Film>(result.width, result.height, basis, settings.hybrid_passes || complete_exr,
                                          settings.spectrum_output || spectral_exr);
  } catch (const std::bad_alloc&) {
    throw out_of_memory();
  } catch (const std::length_error&) {
    throw out_of_memory();
  }
  Film& film = *film_storage;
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

  std::atomic<bool> cancel{false};
  std::atomic<int> done{0};
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool finished = false;
  RenderStats stats;
  std::exception_ptr failure;
  const int total = int(tiles.count());  // at most limits::kMaxPixels

  // Preparation (BVH, spectral tables) cannot be interrupted; ask once after it, before any
  // tile, so a Ctrl-C during a long BVH build stops right there. A callback that throws (a
  // Python KeyboardInterrupt included) ends the render with its own exception.
  if (callbacks.cancel && callbacks.cancel()) cancel.store(true);
  if (callbacks.progress) callbacks.progress(0, total);

  // More threads than the process may run only cost memory (and 10^5 of them exhaust it).
  const int available = std::max(1, tbb::this_task_arena::max_concurrency());
  const int threads = settings.threads > 0 ? std::min(settings.threads, available) : available;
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
      cancel.store(true);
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
  if (stats.dropped_samples > 0) {
    warnings.push_back(std::to_string(stats.dropped_samples) +
                       " samples were not finite (NaN or Inf) and were dropped (rendered black)");
  }
  if (stats.clamped_samples > 0) {
    warnings.push_back(std::to_string(stats.clamped_samples) + " samples were brighter than " +
                       std::to_string(limits::kMaxSampleValue) + " and were clamped to it");
  }
  if (stats.rays.truncated > 0) {
    warnings.push_back(std::to_string(stats.rays.truncated) + " ray branches were cut: a camera sample may trace at most " +
                       std::to_string(limits::kMaxRaysPerCameraSample) + " rays (glass inside glass splits every bounce)");
  }
  result.stats = stats;
  result.cancelled = cancel.load();
  try {
    result.passes = film.resolve(settings.transparent, settings.rows_bottom_up);
  } catch (const std::bad_alloc&) {
    throw out_of_memory();
  } catch (const std::length_error&) {
    throw out_of_memory();
  }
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
  result.warnings.insert(result.warnings.begin(), warnings.begin(), warnings.end());
  return result;
}

}  // namespace morpho
