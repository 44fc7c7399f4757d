// Measures Morpho's own primary and shadow ray stages against a bare Embree loop on the same
// rays (issue "Spine": the renderer's primary-ray rate should stay close to raw Embree).
#pragma once

#include "render/scene.h"

namespace morpho {

struct RayBenchmark {
  double bvh_build_seconds = 0.0;
  long long primary_rays = 0, shadow_rays = 0;
  // Morpho: camera ray generation + intersection through the wrapper + building the shading point.
  double primary_mrays_per_s = 0.0;
  double shadow_mrays_per_s = 0.0;  // shadow rays from each primary hit towards the first light
  // Bare Embree on the same, precomputed rays: rtcIntersect1 / rtcOccluded1 in a TBB loop, and
  // rtcIntersect8 on coherent 8-ray packets for the primary rays.
  double bare_embree_primary_mrays_per_s = 0.0;
  double bare_embree_primary8_mrays_per_s = 0.0;
  double bare_embree_shadow_mrays_per_s = 0.0;
};

// Runs each stage `repeats` times over one ray per pixel and keeps the median rate.
RayBenchmark benchmark_rays(Scene& scene, int threads = 0, int repeats = 5);

// The path integrator's whole render against bare Embree on the same rays (issue 10: path rays
// >= 60 % of the bare rate): the render's rays per second (camera, bounce and shadow rays, all
// shading and sampling included), and rtcIntersect1 / rtcOccluded1 over exactly those rays,
// recorded from the same samples, in the same thread arena.
struct PathRayBenchmark {
  long long rays = 0, bounce_rays = 0, shadow_rays = 0;
  double render_seconds = 0.0, bare_seconds = 0.0;  // medians of wall-clock time
  double render_cpu_seconds = 0.0, bare_cpu_seconds = 0.0;  // medians of process CPU time (all threads)
  double path_mrays_per_s = 0.0, bare_embree_mrays_per_s = 0.0;
  double path_cpu_mrays_per_s = 0.0, bare_embree_cpu_mrays_per_s = 0.0;  // per CPU second
  long long logged_rays = 0;  // rays the replay recorded: equals `rays` when it traced the render's rays
  // The stricter baseline: the camera rays through rtcIntersect8 in the render's own packets.
  double bare_packet_seconds = 0.0, bare_packet_cpu_seconds = 0.0;
  double bare_embree_packet_cpu_mrays_per_s = 0.0;
};
PathRayBenchmark benchmark_path_rays(Scene& scene, const struct RenderSettings& settings, int repeats = 3);

}  // namespace morpho
