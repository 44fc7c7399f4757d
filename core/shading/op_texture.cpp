// Procedural textures: Noise, Voronoi, Checker and Gradient (Cycles' svm/noisetex.h, voronoi.h,
// checker.h, gradient.h). The Vector input arrives already computed (the add-on links the
// Generated coordinates when it is unlinked, as Cycles does).
#include "shading/op_families.h"

#include <cmath>
#include <cstdlib>

#include "shading/noise.h"
#include "shading/svm_math.h"
#include "shading/voronoi.h"

namespace morpho {
namespace {

using namespace svm;

// (dimensions, vector, w, scale, detail, roughness, distortion) -> (fac, color)
void op_noise_texture(const int32_t* a, EvalState& s) {
  const int dims = a[0];
  const float scale = s.f(a[3]);
  const Vec3 v = s.v(a[1]) * scale;
  const float w = s.f(a[2]) * scale;
  float p[4];
  switch (dims) {
    case 1: p[0] = w; break;
    case 2: p[0] = v.x, p[1] = v.y; break;
    case 4: p[0] = v.x, p[1] = v.y, p[2] = v.z, p[3] = w; break;
    default: p[0] = v.x, p[1] = v.y, p[2] = v.z; break;
  }
  Vec3 color;
  const bool need_color = s.used(a[8]);
  const float fac = noise::noise_texture(dims, p, s.f(a[4]), s.f(a[5]), s.f(a[6]), need_color ? &color : nullptr);
  s.set(a[7], fac);
  s.set(a[8], color);
}

constexpr const char* kVoronoiFeatures[] = {"F1", "F2", "SMOOTH_F1", "DISTANCE_TO_EDGE", "N_SPHERE_RADIUS"};

// (feature, dimensions, metric, vector, w, scale, smoothness, exponent, randomness)
//   -> (distance, color, position, w, radius)
void op_voronoi_texture(const int32_t* a, EvalState& s) {
  const int dims = a[1];
  const float scale = s.f(a[5]);
  const Vec3 v = s.v(a[3]) * scale;
  const float w = s.f(a[4]) * scale;
  float p[4] = {v.x, v.y, v.z, w};
  if (dims == 1) p[0] = w;
  const float smoothness = clamp(s.f(a[6]) / 2.0f, 0.0f, 0.5f);
  const float randomness = clamp(s.f(a[8]), 0.0f, 1.0f);
  const auto feature = voronoi::Feature(clamp(a[0], 0, 4));
  const auto metric = voronoi::Metric(clamp(a[2], 0, 3));
  const voronoi::Result r = voronoi::evaluate(dims, p, feature, metric, smoothness, s.f(a[7]), randomness);
  Vec3 position;
  float w_out = 0.0f;
  switch (dims) {
    case 1: w_out = safe_divide(r.position[0], scale); break;
    case 2: position = Vec3(safe_divide(r.position[0], scale), safe_divide(r.position[1], scale), 0.0f); break;
    case 4:
      position = Vec3(safe_divide(r.position[0], scale), safe_divide(r.position[1], scale), safe_divide(r.position[2], scale));
      w_out = safe_divide(r.position[3], scale);
      break;
    default: position = safe_divide(Vec3(r.position[0], r.position[1], r.position[2]), scale); break;
  }
  s.set(a[9], r.distance);
  s.set(a[10], r.color);
  s.set(a[11], position);
  s.set(a[12], w_out);
  s.set(a[13], r.radius);
}

// (vector, color1, color2, scale) -> (color, fac)
void op_checker_texture(const int32_t* a, EvalState& s) {
  Vec3 p = s.v(a[0]) * s.f(a[3]);
  // Cycles' bias against precision issues on unit coordinates.
  p = Vec3((p.x + 0.000001f) * 0.999999f, (p.y + 0.000001f) * 0.999999f, (p.z + 0.000001f) * 0.999999f);
  const int xi = std::abs(int(std::floor(p.x))), yi = std::abs(int(std::floor(p.y))), zi = std::abs(int(std::floor(p.z)));
  const bool first = ((xi % 2 == yi % 2) == bool(zi % 2));
  s.set(a[4], first ? s.v(a[1]) : s.v(a[2]));
  s.set(a[5], first ? 1.0f : 0.0f);
}

constexpr const char* kGradientTypes[] = {"LINEAR", "QUADRATIC", "EASING", "DIAGONAL", "SPHERICAL", "QUADRATIC_SPHERE", "RADIAL"};

float gradient(int type, Vec3 p) {
  const float x = p.x, y = p.y, z = p.z;
  switch (type) {
    case 0: return x;
    case 1: {
      const float r = std::fmax(x, 0.0f);
      return r * r;
    }
    case 2: {
      const float r = std::fmin(std::fmax(x, 0.0f), 1.0f);
      const float t = r * r;
      return 3.0f * t - 2.0f * t * r;
    }
    case 3: return (x + y) * 0.5f;
    case 6: return std::atan2(y, x) / kTwoPi + 0.5f;
    default: {
      // Biased so that a unit vector gives exactly 0 (Cycles).
      const float r = std::fmax(0.999999f - std::sqrt(x * x + y * y + z * z), 0.0f);
      return type == 5 ? r * r : r;
    }
  }
}

// (type, vector) -> (fac, color)
void op_gradient_texture(const int32_t* a, EvalState& s) {
  const float f = saturatef(gradient(a[0], s.v(a[1])));
  s.set(a[2], f);
  s.set(a[3], Vec3(f));
}

constexpr OpDef kNoise{"noise_texture", "pvfffffFV", op_noise_texture};
constexpr OpDef kVoronoi{"voronoi_texture", "pppvfffffFVVFF", op_voronoi_texture, false, kVoronoiFeatures};
constexpr OpDef kChecker{"checker_texture", "vvvfVF", op_checker_texture};
constexpr OpDef kGradient{"gradient_texture", "pvFV", op_gradient_texture, false, kGradientTypes};
constexpr const OpDef* kOps[] = {&kNoise, &kVoronoi, &kChecker, &kGradient};

}  // namespace

std::span<const OpDef* const> texture_ops() { return kOps; }

}  // namespace morpho
