// Whitted-style integrator carrying the hybrid colour (Dong et al. 2006): direct light with
// shadow rays from every light (soft shadows by sampling lights with a size), light from the
// world, and perfect specular reflection and refraction followed to a maximum depth.
//
// At every interaction each element takes the form of the light it needs: an RGB element uses
// the lights' RGB form and converts a gathered spectral part to RGB; a spectral element uses the
// lights' spectral form and converts a gathered RGB part to a spectrum; an achromatic (grey) RGB
// element scales both parts as they are. The same code runs every render mode.
#pragma once

#include <cstdint>
#include <numeric>

#include "geometry/embree_scene.h"
#include "render/radiance.h"
#include "render/render_settings.h"
#include "render/sampling.h"
#include "render/scene.h"
#include "render/spectral_sample.h"
#include "render/spectral_scene.h"

namespace morpho {

struct RayCounters {
  uint64_t primary = 0, shadow = 0, secondary = 0;
  uint64_t spectral_shading = 0;  // shading points that did spectral work
  uint64_t shading = 0;           // all shading points
  double clamped_energy = 0.0;    // energy added making spectral radiance non-negative (value * nm)
  uint64_t truncated = 0;         // rays not traced: the camera sample's ray budget was spent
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

// Sample dimensions for one camera sample. Each dimension takes the pixel's R2 low-discrepancy
// points (well stratified in 2D for any count) in its own order: the sample index is permuted
// per (pixel, dimension) by an affine map modulo the sample count, and the points are shifted
// by a per-(pixel, dimension) rotation. The permutation keeps every dimension stratified over
// the pixel's samples while decorrelating dimensions (with one shared order, the wavelength of
// a sample would be tied to its position in the pixel and its point on a light).
class SampleStream {
 public:
  uint64_t pixel_seed = 0;
  uint32_t sample_index = 0;
  uint32_t sample_count = 1;
  Vec2 get(uint32_t dimension) const {
    const uint64_t h = mix_bits(pixel_seed ^ (uint64_t(dimension + 1) * 0x9e3779b97f4a7c15ull));
    const Vec2 rotation{float(h >> 40) * 0x1p-24f, float((h >> 8) & 0xffffffu) * 0x1p-24f};
    return r2_sample(dimension == 0 ? sample_index : permuted_index(h), rotation);
  }
  // A 1D dimension: the golden-ratio Kronecker sequence, permuted and rotated like get(). (R2's
  // x coordinate steps by 0.7549, almost 3/4: with hero wavelengths spaced 1/4 apart nearly the
  // same wavelengths would come back for tens of samples.)
  float get_1d(uint32_t dimension) const {
    const uint64_t h = mix_bits(pixel_seed ^ (uint64_t(dimension + 1) * 0xd1b54a32d192ed03ull));
    const double v = double(h >> 40) * 0x1p-24 + (permuted_index(h) + 1) * 0.6180339887498949;
    return float(v - std::floor(v));
  }

 private:
  uint32_t permuted_index(uint64_t h) const {
    if (sample_count <= 1) return sample_index;
    uint64_t a = (mix_bits(h) % sample_count) | 1u;
    while (std::gcd(a, uint64_t(sample_count)) != 1) a += 2;  // a coprime multiplier: a permutation
    return uint32_t((uint64_t(sample_index) * a + (h >> 20)) % sample_count);
  }
};

// Up to eight camera rays along one row (pixels x0 .. x1-1 of row y), traced as one packet:
// primary rays are coherent, so Embree's packet traversal is faster than single rays.
struct PrimaryPacket {
  Ray rays[8];
  bool active[8];
  Hit hits[8];
  // streams: one per ray, for the jitter inside the pixel; null means pixel centres.
  void generate(const Camera& camera, int x0, int x1, int y, const SampleStream* streams) {
    for (int k = 0; k < 8; ++k) {
      active[k] = x0 + k < x1;
      if (!active[k]) continue;
      const Vec2 jitter = streams ? streams[k].get(0) : Vec2{0.5f, 0.5f};
      rays[k] = camera.generate_ray(float(x0 + k) + jitter.x, float(y) + jitter.y);
    }
  }
};

// A hit turned into what shading needs; normals face the incoming ray's side.
struct SurfacePoint {
  Vec3 p;
  Vec3 ng;        // geometric normal, on the side of wo
  Vec3 ns;        // shading normal, on the side of wo
  Vec3 wo;        // unit direction towards the ray origin
  bool front = true;  // the ray hit the side the geometric normal points to (entering glass)
  const Material* material = nullptr;
  float offset = 0.0f;  // ray origin offset along ng against self-intersection
  Vec3 p_shadow;        // shadow-ray origin: p moved towards the smooth surface (terminator fix)
  Vec3 offset_origin(Vec3 direction) const { return p + ng * (dot(direction, ng) >= 0.0f ? offset : -offset); }
  Vec3 shadow_origin(Vec3 direction) const { return p_shadow + ng * (dot(direction, ng) >= 0.0f ? offset : -offset); }
};

// Builds the shading point of a hit: world-space position and normals (facing the ray's side),
// material, ray offset. False for hits that cannot be shaded (degenerate triangle).
bool surface_point_from_hit(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp);

// Sample dimension used to pick the camera sample's wavelengths (Hero).
inline constexpr uint32_t kWavelengthDimension = 0xffffu;

class Integrator {
 public:
  // spectral may be null when the scene has no films and the render does no spectral work.
  Integrator(const Scene& scene, const RenderSettings& settings, const SpectralScene* spectral);

  // Shades a primary hit found by the packet tracer; `hit` may be invalid (a miss). coverage is
  // 1 for a hit, 0 for a miss.
  Radiance shade_primary(const Ray& ray, const Hit& hit, const SampleStream& samples, SpectralSample& spectral,
                         RayCounters& counters, float& coverage) const;

 private:
  struct Context;  // per call: samples, spectral sample, counters
  struct LobeSum;  // sum of the non-delta lobes towards one direction, RGB and spectral

  // `spectral_caller`: every factor the caller puts on this ray's radiance is spectral (a
  // mirror-like film or spectral mirror), so the world it sees arrives in its precomputed
  // spectral form, as direct light does at spectral elements, instead of as RGB converted there.
  Radiance trace(const Ray& ray, int depth, Context& ctx, bool spectral_caller = false) const;
  Radiance shade(const Ray& ray, const Hit& hit, int depth, Context& ctx) const;
  Radiance miss(int depth, Context& ctx, bool spectral_caller = false) const;
  void direct_light(const SurfacePoint& sp, int depth, Context& ctx, Radiance& L) const;
  void specular(const SurfacePoint& sp, int depth, Context& ctx, Radiance& L) const;
  void eval_lobes(const SurfacePoint& sp, const Frame& frame, Vec3 wi, Context& ctx, LobeSum& sum) const;
  // A film reduced to RGB (the RGB modes) at incidence cosine c.
  Rgb reduced_film(const FilmElement& film, float c) const;

  const Scene& scene_;
  RenderSettings settings_;
  const SpectralScene* spectral_scene_;
  Rgb world_rgb_;
  bool world_spectral_ = false;  // the world's radiance goes into the spectral part
};

}  // namespace morpho
