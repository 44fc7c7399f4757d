// What every integrator shares: ray counters for the stats, the primary-ray packet the renderer
// traces, and the includes of a shading step (radiance, samples, shading points).
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/embree_scene.h"
#include "geometry/ray_packet.h"
#include "render/camera.h"
#include "render/camera_sample.h"
#include "render/radiance.h"
#include "render/sample_stream.h"
#include "render/spectral_sample.h"
#include "render/surface_point.h"

namespace morpho {

// Every ray a path traces, for replaying them through bare Embree (ray_benchmark.h); off unless a
// benchmark sets RayCounters::log.
struct RayLog {
  std::vector<Ray> intersect, occluded;
};

struct RayCounters {
  uint64_t primary = 0, shadow = 0, secondary = 0;
  uint64_t spectral_shading = 0;  // shading points that did spectral work
  uint64_t shading = 0;           // all shading points
  double clamped_energy = 0.0;    // energy added making spectral radiance non-negative (value * nm)
  uint64_t truncated = 0;         // rays not traced: the camera sample's ray budget was spent
  RayLog* log = nullptr;          // not summed
  RayCounters& operator+=(const RayCounters& o) {
    truncated += o.truncated;
    clamped_energy += o.clamped_energy;
    primary += o.primary;
    shadow += o.shadow;
    secondary += o.secondary;
    spectral_shading += o.spectral_shading;
    shading += o.shading;
    return *this;
  }
};

// Where in a pixel (x right, y down) Cycles' first camera sample lands, which its Depth,
// Position and index passes show: "the centre" (init_from_camera.h uses filter u = v = 0.5),
// read from its 1024-entry filter table, half an entry (1/2048 px) right of and above the
// centre (measured on an orthographic plane: 0.00049 px in both axes). Morpho's centre ray and
// its jitter box are centred on the same point, so the passes match Cycles' pixel for pixel.
inline constexpr Vec2 kPixelCentre{0.5f + 1.0f / 2048.0f, 0.5f - 1.0f / 2048.0f};

// Up to eight camera rays along one row (pixels x0 .. x1-1 of row y), traced as one packet:
// primary rays are coherent, so Embree's packet traversal is faster than single rays. The rays
// are kept in Embree's row layout (geometry/ray_packet.h); ray(k) is lane k as a Ray.
struct PrimaryPacket {
  RayPacket8 rays;
  bool active[8];
  Hit hits[8];
  Ray ray(int k) const { return rays.ray(k); }
  // streams: one per ray, for the camera's dimensions (pixel jitter, lens, time:
  // render/camera_sample.h); null means pixel centres through the lens centre at the shutter's
  // centre. The jitter covers a box of filter_width pixels around the centre (kPixelCentre). A
  // ray the camera cannot make (outside a fisheye's circle) is inactive.
  // A plain pinhole camera (the usual one) makes the packet's rays in SSE lanes, the same rays.
  void generate(const Camera& camera, int x0, int x1, int y, const SampleStream* streams, float filter_width = 1.0f) {
    if (camera.plain_pinhole()) {
      generate_pinhole(camera, x0, x1, y, streams, filter_width);
      return;
    }
    for (int k = 0; k < 8; ++k) {
      active[k] = x0 + k < x1;
      if (!active[k]) continue;
      const CameraSample cs = streams ? draw_camera_sample(streams[k], camera) : CameraSample{};
      const Vec2 jitter = kPixelCentre + Vec2{(cs.film.x - 0.5f) * filter_width, (cs.film.y - 0.5f) * filter_width};
      Ray ray;
      active[k] = camera.generate_ray(float(x0 + k) + jitter.x, float(y) + jitter.y, cs.lens, cs.time, ray);
      rays.set(k, ray);
    }
  }

 private:
  // The plain pinhole's packet: draw_camera_sample's film position and time (a pinhole reads no
  // lens sample) and the same jitter, in one loop with the camera's tests made once, then the
  // rays in SSE lanes (~85 instructions a camera sample before, with the tests in every lane).
  void generate_pinhole(const Camera& camera, int x0, int x1, int y, const SampleStream* streams, float filter_width) {
    const int count = x1 - x0 < 8 ? (x1 - x0 > 0 ? x1 - x0 : 0) : 8;
    const bool timed = streams && camera.time_sampled();
    float xs[8] = {}, ys[8] = {}, times[8] = {};
    for (int k = 0; k < 8; ++k) active[k] = k < count;
    for (int k = 0; k < count; ++k) {
      const Vec2 film = streams ? streams[k].get(kFilmDimension) : CameraSample{}.film;
      const Vec2 jitter = kPixelCentre + Vec2{(film.x - 0.5f) * filter_width, (film.y - 0.5f) * filter_width};
      xs[k] = float(x0 + k) + jitter.x;
      ys[k] = float(y) + jitter.y;
      times[k] = timed ? streams[k].get_1d(kTimeDimension) : CameraSample{}.time;
    }
    if (count > 0) camera.generate_pinhole_rays(xs, ys, times, count, rays);
  }
};

}  // namespace morpho
