// Small float kernels shared by the render-time spectral types. Written for GCC/Clang's
// auto-vectoriser without -ffast-math: reductions keep 8 independent partial sums (a fixed,
// deterministic summation order) so they map onto SIMD lanes, and there is no std::fma (on the
// baseline x86-64 target it is a slow library call; a * b + c contracts to an FMA where the
// target has one).
#pragma once

#include "base/math.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace morpho {

inline constexpr int kKernelLanes = 8;

// sum_i a[i] b[i].
inline float dot(const float* __restrict a, const float* __restrict b, int n) {
  float lanes[kKernelLanes] = {};
  int i = 0;
  for (; i + kKernelLanes <= n; i += kKernelLanes)
    for (int j = 0; j < kKernelLanes; ++j) lanes[j] += a[i + j] * b[i + j];
  float sum = 0.0f;
  for (; i < n; ++i) sum += a[i] * b[i];
  for (int j = 0; j < kKernelLanes; ++j) sum += lanes[j];
  return sum;
}

// (sum v wx, sum v wy, sum v wz): XYZ of a spectrum by per-sample (or per-coefficient) weights.
// Where SSE2 is there (every x86-64) the 8 lanes are written out as two 4-float registers per
// component: the same products and sums in the same order as the portable loop, so the same
// floats bit for bit, where GCC vectorised that loop across i with shuffles (about 580
// instructions a call for 16 bins, one call per Combined sample and per spectral pass value).
inline Vec3 dot3(const float* __restrict v, const float* __restrict wx, const float* __restrict wy,
                 const float* __restrict wz, int n) {
  float lx[kKernelLanes] = {}, ly[kKernelLanes] = {}, lz[kKernelLanes] = {};
  int i = 0;
#if defined(__SSE2__)
  static_assert(kKernelLanes == 8);
  __m128 x0 = _mm_setzero_ps(), x1 = _mm_setzero_ps(), y0 = _mm_setzero_ps(), y1 = _mm_setzero_ps();
  __m128 z0 = _mm_setzero_ps(), z1 = _mm_setzero_ps();
  for (; i + kKernelLanes <= n; i += kKernelLanes) {
    const __m128 v0 = _mm_loadu_ps(v + i), v1 = _mm_loadu_ps(v + i + 4);
    x0 = _mm_add_ps(x0, _mm_mul_ps(v0, _mm_loadu_ps(wx + i)));
    x1 = _mm_add_ps(x1, _mm_mul_ps(v1, _mm_loadu_ps(wx + i + 4)));
    y0 = _mm_add_ps(y0, _mm_mul_ps(v0, _mm_loadu_ps(wy + i)));
    y1 = _mm_add_ps(y1, _mm_mul_ps(v1, _mm_loadu_ps(wy + i + 4)));
    z0 = _mm_add_ps(z0, _mm_mul_ps(v0, _mm_loadu_ps(wz + i)));
    z1 = _mm_add_ps(z1, _mm_mul_ps(v1, _mm_loadu_ps(wz + i + 4)));
  }
  _mm_storeu_ps(lx, x0);
  _mm_storeu_ps(lx + 4, x1);
  _mm_storeu_ps(ly, y0);
  _mm_storeu_ps(ly + 4, y1);
  _mm_storeu_ps(lz, z0);
  _mm_storeu_ps(lz + 4, z1);
#else
  for (; i + kKernelLanes <= n; i += kKernelLanes)
    for (int j = 0; j < kKernelLanes; ++j) {
      lx[j] += v[i + j] * wx[i + j];
      ly[j] += v[i + j] * wy[i + j];
      lz[j] += v[i + j] * wz[i + j];
    }
#endif
  Vec3 sum;
  for (; i < n; ++i) sum += Vec3(v[i] * wx[i], v[i] * wy[i], v[i] * wz[i]);
  for (int j = 0; j < kKernelLanes; ++j) sum += Vec3(lx[j], ly[j], lz[j]);
  return sum;
}

}  // namespace morpho
