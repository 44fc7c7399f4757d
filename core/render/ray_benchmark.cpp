#include "render/ray_benchmark.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/limits.h"
#include "render/integrator.h"
#include "render/renderer.h"
#include "render/spectral_scene.h"

namespace morpho {
namespace {

// Median wall-clock and median process CPU seconds (all threads) of `repeats` runs of f. On a
// shared, oversubscribed machine the wall time mostly measures the other processes; the CPU time
// is the work this process did.
struct Timing {
  double wall = 0.0, cpu = 0.0;
};
template <class F>
Timing median_timing(int repeats, F&& f) {
  std::vector<double> walls, cpus;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    f();
    cpus.push_back(double(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(walls.begin(), walls.end());
  std::sort(cpus.begin(), cpus.end());
  return {walls[walls.size() / 2], cpus[cpus.size() / 2]};
}

template <class F>
double median_seconds(int repeats, F&& f) {
  return median_timing(repeats, f).wall;
}

// A median needs at least one timing; a bounded count keeps a benchmark from running for ever.
void check_repeats(const char* what, int repeats) {
  if (repeats < 1 || repeats > limits::kMaxBenchmarkRepeats) {
    throw InputError(std::string(what) + ": 'repeats' must be within 1 to " + std::to_string(limits::kMaxBenchmarkRepeats) +
                     " (got " + std::to_string(repeats) + ")");
  }
}

}  // namespace

RayBenchmark benchmark_rays(Scene& scene, int threads, int repeats) {
  const Scene::RenderScope scope(scene, "benchmark_rays");
  check_repeats("benchmark_rays", repeats);
  if (threads < 0 || threads > limits::kMaxThreads) {
    throw InputError("benchmark_rays: 'threads' must be within 0 to " + std::to_string(limits::kMaxThreads) + " (0 = all cores)");
  }
  scene.check_meshes();
  if (!scene.prepared()) scene.prepare();
  RayBenchmark out;
  out.bvh_build_seconds = scene.bvh_build_seconds();
  const Camera& camera = scene.camera();
  const int w = camera.width(), h = camera.height();
  const size_t n = size_t(w) * h;
  tbb::task_arena arena(threads > 0 ? std::min(threads, std::max(1, tbb::this_task_arena::max_concurrency()))
                                    : tbb::task_arena::automatic);

  // Untimed: the rays every stage below traces, one per pixel centre.
  std::vector<Ray> primary, shadow;
  std::vector<char> has_shadow;
  try {
    primary.resize(n);
    shadow.resize(n);
    has_shadow.assign(n, 0);
  } catch (const std::bad_alloc&) {
    throw InputError("benchmark_rays: the " + std::to_string(w) + " x " + std::to_string(h) +
                     " camera needs more memory for its rays than there is: lower the resolution");
  }
  const Light* light = scene.lights().empty() ? nullptr : &scene.lights().front();
  arena.execute([&] {
    tbb::parallel_for(0, h, [&](int y) {
      for (int x = 0; x < w; ++x) {
        const size_t i = size_t(y) * w + x;
        primary[i] = camera.generate_ray(x + 0.5f, y + 0.5f);
        Hit hit;
        SurfacePoint sp;
        LightSample ls;
        if (light && scene.embree().intersect(primary[i], hit) && surface_point_from_hit(scene, primary[i], hit, sp) &&
            light->sample(sp.p, {0.5f, 0.5f}, ls)) {
          const float t_max = std::isinf(ls.distance) ? std::numeric_limits<float>::infinity() : ls.distance * 0.9999f;
          shadow[i] = {sp.offset_origin(ls.wi), ls.wi, 0.0f, t_max};
          has_shadow[i] = 1;
        }
      }
    });
  });
  // Morpho's primary stage as the renderer runs it: camera rays in packets of eight along a
  // row, intersected together, each hit turned into a shading point.
  const double t_primary = median_seconds(repeats, [&] {
    arena.execute([&] {
      tbb::parallel_for(0, h, [&](int y) {
        for (int x0 = 0; x0 < w; x0 += 8) {
          PrimaryPacket packet;
          packet.generate(camera, x0, std::min(x0 + 8, w), y, nullptr);
          scene.embree().intersect8(packet.rays, packet.active, packet.hits);
          for (int k = 0; k < 8; ++k) {
            SurfacePoint sp;
            if (packet.active[k] && packet.hits[k].valid()) (void)surface_point_from_hit(scene, packet.ray(k), packet.hits[k], sp);
          }
        }
      });
    });
  });
  std::vector<Ray> shadow_rays;
  for (size_t i = 0; i < n; ++i)
    if (has_shadow[i]) shadow_rays.push_back(shadow[i]);
  out.primary_rays = (long long)n;
  out.shadow_rays = (long long)shadow_rays.size();

  // Morpho's shadow stage and the bare loops run the same rays in the same TBB chunks.
  const EmbreeScene& embree = scene.embree();
  auto run_chunks = [&](size_t count, size_t grain, auto&& body) {
    return median_seconds(repeats, [&] {
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, count, grain),
                          [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end() - r.begin()); });
      });
    });
  };
  const double t_shadow = run_chunks(shadow_rays.size(), 4096, [&](size_t b, size_t c) {
    for (size_t i = b; i < b + c; ++i) (void)embree.occluded(shadow_rays[i]);
  });
  const double t_bare_primary = run_chunks(n, 4096, [&](size_t b, size_t c) { embree.bare_intersect1(&primary[b], c); });
  const double t_bare_primary8 = run_chunks(n / 8, 512, [&](size_t b, size_t c) { embree.bare_intersect8(&primary[8 * b], 8 * c); });
  const double t_bare_shadow =
      run_chunks(shadow_rays.size(), 4096, [&](size_t b, size_t c) { embree.bare_occluded1(&shadow_rays[b], c); });

  auto mrays = [](size_t count, double seconds) { return seconds > 0.0 ? count / seconds * 1e-6 : 0.0; };
  out.primary_mrays_per_s = mrays(n, t_primary);
  out.shadow_mrays_per_s = mrays(shadow_rays.size(), t_shadow);
  out.bare_embree_primary_mrays_per_s = mrays(n, t_bare_primary);
  out.bare_embree_primary8_mrays_per_s = mrays(n / 8 * 8, t_bare_primary8);
  out.bare_embree_shadow_mrays_per_s = mrays(shadow_rays.size(), t_bare_shadow);
  return out;
}

PathRayBenchmark benchmark_path_rays(Scene& scene, const RenderSettings& settings, int repeats) {
  check_repeats("benchmark_path_rays", repeats);
  {
    // The camera (read for the limit below) exists once the scene is prepared; a fresh scene is
    // not yet (render() would prepare it, after this check).
    const Scene::RenderScope scope(scene, "benchmark_path_rays");
    scene.check_meshes();
    if (!scene.prepared()) scene.prepare();
  }
  // Every ray is logged after the render: a bounded number of camera samples keeps the log in memory.
  const int64_t camera_samples = int64_t(scene.camera().width()) * scene.camera().height() * settings.samples;
  if (camera_samples > limits::kMaxBenchmarkCameraSamples) {
    throw InputError("benchmark_path_rays: 'resolution_x' x 'resolution_y' x 'samples' must be at most " +
                     std::to_string(limits::kMaxBenchmarkCameraSamples) + " (got " + std::to_string(camera_samples) + ")");
  }
  PathRayBenchmark out;
  // The render as users run it (its median time over the repeats); it validates the settings.
  RenderResult result;
  const Timing render_timing = median_timing(repeats, [&] { result = render(scene, settings); });
  out.render_seconds = render_timing.wall;
  out.render_cpu_seconds = render_timing.cpu;
  out.rays = (long long)(result.stats.rays.primary + result.stats.rays.secondary + result.stats.rays.shadow);
  const Scene::RenderScope scope(scene, "benchmark_path_rays");  // render() released its own

  // The same samples again, one thread, logging every ray: render_tile's loop (its tiles, its
  // packets of eight camera rays with each packet's samples in a row, the filter's jitter,
  // intersect8, the wavelength draw only where the basis reads it), so the log holds exactly the
  // rays the render traced, in the order one thread of the render traces them.
  RenderSettings s = settings;
  if (s.spectral.representation == SpectralRepresentation::Auto) s.spectral.representation = SpectralRepresentation::Sampled;
  std::unique_ptr<SpectralScene> spectral_scene;
  if (render_needs_spectral_basis(scene, s) || !scene.films().empty()) spectral_scene = std::make_unique<SpectralScene>(scene, s);
  const Integrator integrator(scene, s, spectral_scene.get());
  SpectralSample spectral(spectral_scene.get());
  RayLog log;
  RayCounters counters;
  counters.log = &log;
  const Camera& camera = scene.camera();
  std::vector<Ray> primary, packets;  // packets: the camera rays in the render's packets of eight
  SampleStream streams[8];
  PrimaryPacket packet;
  const TileGrid tiles = make_tiles(camera.width(), camera.height(), s);
  for (int64_t t = 0; t < tiles.count(); ++t) {
    const Tile tile = tiles.at(t);
    for (int y = tile.y0; y < tile.y1; ++y) {
      for (int x0 = tile.x0; x0 < tile.x1; x0 += 8) {
        const int x1 = std::min(x0 + 8, tile.x1);
        for (int k = 0; k < x1 - x0; ++k) {
          streams[k].set_pixel(pixel_seed(s.seed, s.frame, uint64_t(y) * uint64_t(camera.width()) + uint64_t(x0 + k)),
                               uint32_t(s.samples));
        }
        for (int sample = 0; sample < s.samples; ++sample) {
          for (int k = 0; k < x1 - x0; ++k) streams[k].sample_index = uint32_t(sample);
          packet.generate(camera, x0, x1, y, streams, s.filter_width);
          scene.embree().intersect8(packet.rays, packet.active, packet.hits);
          for (int k = 0; k < 8; ++k) {
            Ray r = packet.ray(k);
            if (!packet.active[k]) r.t_max = -1.0f;  // Embree skips a ray whose t_max < t_min
            packets.push_back(r);
            if (!packet.active[k]) continue;
            primary.push_back(packet.ray(k));
            if (spectral.draws_wavelengths()) spectral.begin(streams[k].get_1d(kWavelengthDimension));
            float coverage;
            (void)integrator.shade_primary(packet.ray(k), packet.hits[k], streams[k], spectral, counters, coverage);
          }
        }
      }
    }
  }
  const std::vector<Ray> bounce = log.intersect;
  log.intersect.insert(log.intersect.end(), primary.begin(), primary.end());
  out.bounce_rays = (long long)bounce.size();
  out.shadow_rays = (long long)log.occluded.size();
  out.logged_rays = (long long)(log.intersect.size() + log.occluded.size());

  const EmbreeScene& embree = scene.embree();
  const int threads = settings.threads > 0 ? settings.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  auto occluded = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, log.occluded.size(), 4096),
                      [&](const tbb::blocked_range<size_t>& r) { embree.bare_occluded1(&log.occluded[r.begin()], r.size()); });
  };
  // The baseline: rtcIntersect1 / rtcOccluded1 on every ray.
  const Timing bare_timing = median_timing(repeats, [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, log.intersect.size(), 4096),
                        [&](const tbb::blocked_range<size_t>& r) { embree.bare_intersect1(&log.intersect[r.begin()], r.size()); });
      occluded();
    });
  });
  // A stricter one: the camera rays in the render's coherent packets (rtcIntersect8, as the
  // render traces them), the rest as above.
  const Timing packet_timing = median_timing(repeats, [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, packets.size() / 8, 512),
                        [&](const tbb::blocked_range<size_t>& r) { embree.bare_intersect8(&packets[8 * r.begin()], 8 * r.size()); });
      tbb::parallel_for(tbb::blocked_range<size_t>(0, bounce.size(), 4096),
                        [&](const tbb::blocked_range<size_t>& r) { embree.bare_intersect1(&bounce[r.begin()], r.size()); });
      occluded();
    });
  });
  out.bare_packet_seconds = packet_timing.wall;
  out.bare_packet_cpu_seconds = packet_timing.cpu;
  out.bare_seconds = bare_timing.wall;
  out.bare_cpu_seconds = bare_timing.cpu;
  const size_t logged = log.intersect.size() + log.occluded.size();
  out.path_mrays_per_s = out.render_seconds > 0.0 ? out.rays / out.render_seconds * 1e-6 : 0.0;
  out.bare_embree_mrays_per_s = out.bare_seconds > 0.0 ? logged / out.bare_seconds * 1e-6 : 0.0;
  out.path_cpu_mrays_per_s = out.render_cpu_seconds > 0.0 ? out.rays / out.render_cpu_seconds * 1e-6 : 0.0;
  out.bare_embree_cpu_mrays_per_s = out.bare_cpu_seconds > 0.0 ? logged / out.bare_cpu_seconds * 1e-6 : 0.0;
  out.bare_embree_packet_cpu_mrays_per_s = out.bare_packet_cpu_seconds > 0.0 ? logged / out.bare_packet_cpu_seconds * 1e-6 : 0.0;
  return out;
}

}  // namespace morpho
