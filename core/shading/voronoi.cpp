#include "shading/voronoi.h"

#include <cmath>

#include "shading/noise.h"
#include "shading/svm_math.h"

namespace morpho::voronoi {
namespace {

using noise::hash_float2_to_float;
using noise::hash_float3_to_float;
using noise::hash_float4_to_float;
using noise::hash_float_to_float;

template <int D>
struct V {
  float c[D] = {};
  V operator+(const V& o) const { V r; for (int i = 0; i < D; ++i) r.c[i] = c[i] + o.c[i]; return r; }
  V operator-(const V& o) const { V r; for (int i = 0; i < D; ++i) r.c[i] = c[i] - o.c[i]; return r; }
  V operator*(float s) const { V r; for (int i = 0; i < D; ++i) r.c[i] = c[i] * s; return r; }
  V operator/(float s) const { V r; for (int i = 0; i < D; ++i) r.c[i] = c[i] / s; return r; }
};

template <int D>
float dot(const V<D>& a, const V<D>& b) {
  float s = 0.0f;
  for (int i = 0; i < D; ++i) s += a.c[i] * b.c[i];
  return s;
}
template <int D>
float length(const V<D>& a) { return std::sqrt(dot(a, a)); }

// The jitter of a cell's feature point (Cycles' hash_floatN_to_floatN).
V<1> point_hash(const V<1>& k) { return {{hash_float_to_float(k.c[0])}}; }
V<2> point_hash(const V<2>& k) {
  return {{hash_float2_to_float(k.c[0], k.c[1]), hash_float3_to_float(k.c[0], k.c[1], 1.0f)}};
}
V<3> point_hash(const V<3>& k) {
  const float x = k.c[0], y = k.c[1], z = k.c[2];
  return {{hash_float3_to_float(x, y, z), hash_float4_to_float(x, y, z, 1.0f), hash_float4_to_float(x, y, z, 2.0f)}};
}
V<4> point_hash(const V<4>& k) {
  const float x = k.c[0], y = k.c[1], z = k.c[2], w = k.c[3];
  return {{hash_float4_to_float(x, y, z, w), hash_float4_to_float(w, x, y, z), hash_float4_to_float(z, w, x, y),
           hash_float4_to_float(y, z, w, x)}};
}

// A cell's colour (Cycles' hash_floatN_to_float3).
Vec3 color_hash(const V<1>& k) {
  const float x = k.c[0];
  return {hash_float_to_float(x), hash_float2_to_float(x, 1.0f), hash_float2_to_float(x, 2.0f)};
}
Vec3 color_hash(const V<2>& k) {
  const float x = k.c[0], y = k.c[1];
  return {hash_float2_to_float(x, y), hash_float3_to_float(x, y, 1.0f), hash_float3_to_float(x, y, 2.0f)};
}
Vec3 color_hash(const V<3>& k) {
  const V<3> h = point_hash(k);
  return {h.c[0], h.c[1], h.c[2]};
}
Vec3 color_hash(const V<4>& k) {
  const float x = k.c[0], y = k.c[1], z = k.c[2], w = k.c[3];
  return {hash_float4_to_float(x, y, z, w), hash_float4_to_float(z, x, w, y), hash_float4_to_float(w, z, y, x)};
}

template <int D>
float distance(const V<D>& a, const V<D>& b, Metric metric, float exponent) {
  if (D == 1) return std::fabs(b.c[0] - a.c[0]);
  float r = 0.0f;
  switch (metric) {
    case kEuclidean: return length(a - b);
    case kManhattan:
      for (int i = 0; i < D; ++i) r += std::fabs(a.c[i] - b.c[i]);
      return r;
    case kChebychev:
      for (int i = 0; i < D; ++i) r = std::max(r, std::fabs(a.c[i] - b.c[i]));
      return r;
    case kMinkowski:
      for (int i = 0; i < D; ++i) r += std::pow(std::fabs(a.c[i] - b.c[i]), exponent);
      return std::pow(r, 1.0f / exponent);
  }
  return 0.0f;
}

// The offset of cell `index` of a (2r+1)^D window, the first axis varying fastest (Cycles' loop
// order, which decides ties).
template <int D>
V<D> window_offset(int index, int r) {
  V<D> o;
  for (int i = 0; i < D; ++i) {
    o.c[i] = float(index % (2 * r + 1) - r);
    index /= 2 * r + 1;
  }
  return o;
}

constexpr int window_size(int d, int r) { return d == 1 ? 2 * r + 1 : (2 * r + 1) * window_size(d - 1, r); }

template <int D>
V<D> feature_point(const V<D>& cell, const V<D>& offset, float randomness) {
  return offset + point_hash(cell + offset) * randomness;
}

template <int D>
void store_position(Result& out, const V<D>& p) {
  for (int i = 0; i < D; ++i) out.position[i] = p.c[i];
}

template <int D>
Result f1_or_f2(const V<D>& cell, const V<D>& local, bool second, Metric metric, float exponent, float randomness) {
  float d1 = 8.0f, d2 = 8.0f;
  V<D> off1, pos1, off2, pos2;
  for (int k = 0; k < window_size(D, 1); ++k) {
    const V<D> offset = window_offset<D>(k, 1);
    const V<D> point = feature_point(cell, offset, randomness);
    const float d = distance(point, local, metric, exponent);
    if (d < d1) {
      d2 = d1, off2 = off1, pos2 = pos1;
      d1 = d, off1 = offset, pos1 = point;
    } else if (d < d2) {
      d2 = d, off2 = offset, pos2 = point;
    }
  }
  Result out;
  out.distance = second ? d2 : d1;
  out.color = color_hash(cell + (second ? off2 : off1));
  store_position(out, (second ? pos2 : pos1) + cell);
  return out;
}

template <int D>
Result smooth_f1(const V<D>& cell, const V<D>& local, float smoothness, Metric metric, float exponent, float randomness) {
  float smooth_distance = 8.0f;
  Vec3 smooth_color;
  V<D> smooth_position;
  for (int k = 0; k < window_size(D, 2); ++k) {
    const V<D> offset = window_offset<D>(k, 2);
    const V<D> point = feature_point(cell, offset, randomness);
    const float d = distance(point, local, metric, exponent);
    const float h = svm::smoothstepf(0.0f, 1.0f, 0.5f + 0.5f * (smooth_distance - d) / smoothness);
    float correction = smoothness * h * (1.0f - h);
    smooth_distance = svm::mix(smooth_distance, d, h) - correction;
    correction /= 1.0f + 3.0f * smoothness;
    smooth_color = svm::mix(smooth_color, color_hash(cell + offset), h) - Vec3(correction);
    for (int i = 0; i < D; ++i) smooth_position.c[i] = svm::mix(smooth_position.c[i], point.c[i], h) - correction;
  }
  Result out;
  out.distance = smooth_distance;
  out.color = smooth_color;
  store_position(out, cell + smooth_position);
  return out;
}

float distance_to_edge(const V<1>& cell, const V<1>& local, float randomness) {
  const float c = cell.c[0], x = local.c[0];
  const float mid = hash_float_to_float(c) * randomness;
  const float left = -1.0f + hash_float_to_float(c - 1.0f) * randomness;
  const float right = 1.0f + hash_float_to_float(c + 1.0f) * randomness;
  return std::min(std::fabs((mid + left) / 2.0f - x), std::fabs((mid + right) / 2.0f - x));
}

template <int D>
float distance_to_edge(const V<D>& cell, const V<D>& local, float randomness) {
  V<D> to_closest;
  float min_distance = 8.0f;
  for (int k = 0; k < window_size(D, 1); ++k) {
    const V<D> to_point = feature_point(cell, window_offset<D>(k, 1), randomness) - local;
    const float d = dot(to_point, to_point);
    if (d < min_distance) min_distance = d, to_closest = to_point;
  }
  min_distance = 8.0f;
  for (int k = 0; k < window_size(D, 1); ++k) {
    const V<D> to_point = feature_point(cell, window_offset<D>(k, 1), randomness) - local;
    const V<D> perpendicular = to_point - to_closest;
    if (dot(perpendicular, perpendicular) > 0.0001f) {
      const float d = dot((to_closest + to_point) / 2.0f, perpendicular / length(perpendicular));
      min_distance = std::min(min_distance, d);
    }
  }
  return min_distance;
}

template <int D>
float n_sphere_radius(const V<D>& cell, const V<D>& local, float randomness) {
  V<D> closest, closest_offset;
  float min_distance = 8.0f;
  for (int k = 0; k < window_size(D, 1); ++k) {
    const V<D> offset = window_offset<D>(k, 1);
    const V<D> point = feature_point(cell, offset, randomness);
    const float d = D == 1 ? std::fabs(point.c[0] - local.c[0]) : length(point - local);
    if (d < min_distance) min_distance = d, closest = point, closest_offset = offset;
  }
  min_distance = 8.0f;
  V<D> closest_to_closest;
  const int centre = window_size(D, 1) / 2;  // the (0, ..., 0) offset
  for (int k = 0; k < window_size(D, 1); ++k) {
    if (k == centre) continue;
    const V<D> offset = window_offset<D>(k, 1) + closest_offset;
    const V<D> point = feature_point(cell, offset, randomness);
    const float d = D == 1 ? std::fabs(closest.c[0] - point.c[0]) : length(closest - point);
    if (d < min_distance) min_distance = d, closest_to_closest = point;
  }
  return (D == 1 ? std::fabs(closest_to_closest.c[0] - closest.c[0]) : length(closest_to_closest - closest)) / 2.0f;
}

template <int D>
Result evaluate_d(const float* p, Feature feature, Metric metric, float smoothness, float exponent, float randomness) {
  V<D> cell, local;
  for (int i = 0; i < D; ++i) {
    cell.c[i] = std::floor(p[i]);
    local.c[i] = p[i] - cell.c[i];
  }
  Result out;
  switch (feature) {
    case kF1: return f1_or_f2(cell, local, false, metric, exponent, randomness);
    case kF2: return f1_or_f2(cell, local, true, metric, exponent, randomness);
    case kSmoothF1: return smooth_f1(cell, local, smoothness, metric, exponent, randomness);
    case kDistanceToEdge: out.distance = distance_to_edge(cell, local, randomness); break;
    case kNSphereRadius: out.radius = n_sphere_radius(cell, local, randomness); break;
  }
  return out;
}

}  // namespace

Result evaluate(int dimensions, const float* p, Feature feature, Metric metric, float smoothness, float exponent,
                float randomness) {
  switch (dimensions) {
    case 1: return evaluate_d<1>(p, feature, metric, smoothness, exponent, randomness);
    case 2: return evaluate_d<2>(p, feature, metric, smoothness, exponent, randomness);
    case 4: return evaluate_d<4>(p, feature, metric, smoothness, exponent, randomness);
    default: return evaluate_d<3>(p, feature, metric, smoothness, exponent, randomness);
  }
}

}  // namespace morpho::voronoi
