#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "render/camera.h"

namespace morpho {

// A packet's camera rays (render/integrators/integrator_types.h: PrimaryPacket) for the usual
// camera, a pinhole that does not move: generate_ray's perspective case with no lens offset,
// with one ray in each SSE lane. Every lane computes what the scalar code computes, operation for
// operation and in its order (packed IEEE divisions, square roots, adds and multiplies round as
// the scalar ones do; this file and camera.cpp are built with -ffp-contract=off,
// core/render/CMakeLists.txt, so that no -march contracts either side into FMA): the rays are
// generate_ray's bit for bit (CameraPacket.* checks it). The scalar call was ~150 instructions
// per ray, an eighth of Fig. 2a's render thread (docs/PERFORMANCE.md, session 13).
void Camera::generate_pinhole_rays(const float* x, const float* y, const float* time_samples, int count, RayPacket8& rays) const {
  const Vec3 right = right_, up = up_, forward = forward_, position = desc_.world_from_camera.translation();
  // The origin: generate_ray's expression with the lens offset (0, 0), the same for every ray.
  const Vec3 origin_c(0.0f, 0.0f, 0.0f);
  const Vec3 origin = position + right * origin_c.x + up * origin_c.y + forward * origin_c.z;
#if defined(__SSE2__)
  const __m128 width = _mm_set1_ps(float(width_)), height = _mm_set1_ps(float(height_));
  const __m128 xmin = _mm_set1_ps(xmin_), x_extent = _mm_set1_ps(xmax_ - xmin_);
  const __m128 ymax = _mm_set1_ps(ymax_), y_extent = _mm_set1_ps(ymax_ - ymin_);
  const __m128 one = _mm_set1_ps(1.0f), zero = _mm_setzero_ps();
  const __m128 clip_start = _mm_set1_ps(desc_.clip_start), clip_end = _mm_set1_ps(desc_.clip_end);
  const __m128 r[3] = {_mm_set1_ps(right.x), _mm_set1_ps(right.y), _mm_set1_ps(right.z)};
  const __m128 u_axis[3] = {_mm_set1_ps(up.x), _mm_set1_ps(up.y), _mm_set1_ps(up.z)};
  const __m128 f[3] = {_mm_set1_ps(forward.x * 1.0f), _mm_set1_ps(forward.y * 1.0f), _mm_set1_ps(forward.z * 1.0f)};
  const __m128 o[3] = {_mm_set1_ps(origin.x), _mm_set1_ps(origin.y), _mm_set1_ps(origin.z)};
  float* const direction_rows[3] = {rays.dir_x, rays.dir_y, rays.dir_z};
  float* const origin_rows[3] = {rays.org_x, rays.org_y, rays.org_z};
  const bool time_sampled = time_sampled_;
  for (int k0 = 0; k0 < count; k0 += 4) {
    // Lanes past count compute from the caller's padding (inactive lanes: never traced).
    // u = xmin + (xmax - xmin) (x / width), v = ymax - (ymax - ymin) (y / height).
    const __m128 u = _mm_add_ps(xmin, _mm_mul_ps(x_extent, _mm_div_ps(_mm_loadu_ps(x + k0), width)));
    const __m128 v = _mm_sub_ps(ymax, _mm_mul_ps(y_extent, _mm_div_ps(_mm_loadu_ps(y + k0), height)));
    // The clipping scale length((u, v, 1)) = sqrt((u u + v v) + 1 1).
    const __m128 scale = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(u, u), _mm_mul_ps(v, v)), _mm_mul_ps(one, one)));
    // right u + up v + forward 1, component by component, then normalize(): d / |d|, or +Z.
    __m128 d[3];
    for (int c = 0; c < 3; ++c) d[c] = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r[c], u), _mm_mul_ps(u_axis[c], v)), f[c]);
    const __m128 len = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(d[0], d[0]), _mm_mul_ps(d[1], d[1])), _mm_mul_ps(d[2], d[2])));
    const __m128 positive = _mm_cmpgt_ps(len, zero);
    const __m128 fallback[3] = {zero, zero, one};
    for (int c = 0; c < 3; ++c) {
      const __m128 unit = _mm_div_ps(d[c], len);
      _mm_store_ps(direction_rows[c] + k0, _mm_or_ps(_mm_and_ps(positive, unit), _mm_andnot_ps(positive, fallback[c])));
      _mm_store_ps(origin_rows[c] + k0, o[c]);
    }
    _mm_store_ps(rays.t_min + k0, _mm_mul_ps(clip_start, scale));
    _mm_store_ps(rays.t_max + k0, _mm_mul_ps(clip_end, scale));
    const int n = count - k0 < 4 ? count - k0 : 4;
    for (int i = 0; i < 4; ++i) rays.time[k0 + i] = time_sampled && i < n ? time_from_sample(time_samples[k0 + i]) : 0.5f;
  }
#else
  for (int k = 0; k < count; ++k) {
    Ray ray;
    generate_ray(x[k], y[k], Vec2{0.5f, 0.5f}, time_samples[k], ray);
    rays.set(k, ray);
  }
#endif
}

}  // namespace morpho
