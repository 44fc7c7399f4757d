#include "optics/thin_film_dense.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "base/error.h"
#include "base/limits.h"
#include "optics/thin_film_kernel.h"

namespace morpho {
namespace {

constexpr int kLanes = 8;
using Lanes = FilmLayerLanes<float, kLanes>;

struct Table {
  const float* n_re;
  const float* n_im;
  const float* eps_offset_re;
  const float* ambient_n;
  const double* thickness_nm;
  std::size_t layers, points;
  float lambda_min, step, inv_step;
};

// Interpolates every layer's (and the substrate's) data at one block of wavelengths: first the
// per-lane table positions, then per layer a gather and lerp across the lanes (vectorisable).
inline void fill_block(const Table& t, Lanes* lanes, const float (&lambda)[kLanes], float (&ambient)[kLanes]) {
  int p[kLanes];
  float f[kLanes], four_pi_over_lambda[kLanes];
  for (int i = 0; i < kLanes; ++i) {
    // Out-of-range wavelengths clamp to the table; NaN compares false and becomes its start.
    const float raw = (lambda[i] - t.lambda_min) * t.inv_step;
    const float x = raw > 0.0f ? std::min(raw, static_cast<float>(t.points - 1)) : 0.0f;
    p[i] = std::min(static_cast<int>(x), static_cast<int>(t.points) - 2);
    f[i] = x - static_cast<float>(p[i]);
    four_pi_over_lambda[i] = static_cast<float>(4.0 * std::numbers::pi) / (t.lambda_min + x * t.step);
    ambient[i] = t.ambient_n[p[i]] + f[i] * (t.ambient_n[p[i] + 1] - t.ambient_n[p[i]]);
  }
  for (std::size_t j = 0; j <= t.layers; ++j) {
    const float* re = t.n_re + j * t.points;
    const float* im = t.n_im + j * t.points;
    const float* offset = t.eps_offset_re + j * t.points;
    const float kd = j < t.layers ? static_cast<float>(t.thickness_nm[j]) : 0.0f;
    Lanes& l = lanes[j];
    for (int i = 0; i < kLanes; ++i) {
      const float nr = re[p[i]] + f[i] * (re[p[i] + 1] - re[p[i]]);
      const float ni = im[p[i]] + f[i] * (im[p[i] + 1] - im[p[i]]);
      const float er = nr * nr - ni * ni, ei = 2.0f * nr * ni;
      const float inv_norm = 1.0f / (er * er + ei * ei);
      l.eps_re[i] = er;
      l.eps_im[i] = ei;
      l.eps_offset_re[i] = offset[p[i]] + f[i] * (offset[p[i] + 1] - offset[p[i]]);
      l.inv_eps_re[i] = er * inv_norm;
      l.inv_eps_im[i] = -ei * inv_norm;
      l.phase_per_q[i] = four_pi_over_lambda[i] * kd;
    }
  }
}

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void dense_reflectance(const Table& t, Lanes* lanes, const float* wavelengths, std::size_t count, float cos_theta,
                       float* out, float thickness_scale) {
  for (std::size_t first = 0; first < count; first += kLanes) {
    const std::size_t n = std::min<std::size_t>(kLanes, count - first);
    float lambda[kLanes], n0[kLanes];
    // Padding lanes repeat the last wavelength so that they compute finite values.
    for (int i = 0; i < kLanes; ++i) lambda[i] = wavelengths[first + std::min<std::size_t>(i, n - 1)];
    fill_block(t, lanes, lambda, n0);
    FilmIncidenceLanes<float, kLanes> incidence;
    for (int i = 0; i < kLanes; ++i) {
      incidence.q0[i] = n0[i] * cos_theta;
      incidence.y0_p[i] = cos_theta / n0[i];
      incidence.q0_squared[i] = incidence.q0[i] * incidence.q0[i];
    }
    FilmBlockResult<float, kLanes> result;
    solve_film_block<float, lane::FastMath, kLanes, false>(std::span<const Lanes>(lanes, t.layers), lanes[t.layers],
                                                           incidence, result, thickness_scale);
    for (std::size_t i = 0; i < n; ++i) {
      out[first + i] = std::clamp(0.5f * (result.reflectance_s[i] + result.reflectance_p[i]), 0.0f, 1.0f);
    }
  }
}

}  // namespace

DenseThinFilm::DenseThinFilm(const ThinFilm& film, double lambda_min_nm, double lambda_max_nm, double step_nm)
    : lambda_min_nm_(lambda_min_nm), lambda_max_nm_(lambda_max_nm), step_nm_(step_nm) {
  if (!(lambda_min_nm > 0.0 && lambda_max_nm > lambda_min_nm && step_nm > 0.0 && std::isfinite(lambda_max_nm))) {
    throw InputError("thin film: a dense table needs 0 < lambda_min_nm < lambda_max_nm and step_nm > 0");
  }
  const double points = std::ceil((lambda_max_nm - lambda_min_nm) / step_nm - 1e-9) + 1.0;
  if (!(points <= double(limits::kMaxTableEntries))) {
    throw InputError("thin film: a dense table from lambda_min_nm = " + std::to_string(lambda_min_nm) + " to lambda_max_nm = " +
                     std::to_string(lambda_max_nm) + " in steps of step_nm = " + std::to_string(step_nm) + " has more than " +
                     std::to_string(limits::kMaxTableEntries) + " points");
  }
  points_ = static_cast<std::size_t>(points);
  points_ = std::max<std::size_t>(points_, 2);
  const std::size_t layers = film.layers().size(), stride = layers + 1;  // + substrate
  for (const FilmLayer& layer : film.layers()) thickness_nm_.push_back(layer.thickness_nm);
  n_re_.resize(points_ * stride);
  n_im_.resize(points_ * stride);
  eps_offset_re_.resize(points_ * stride);
  ambient_n_.resize(points_);
  std::vector<ComplexIndex> layer_n(layers);
  for (std::size_t p = 0; p < points_; ++p) {
    const double lambda = std::min(lambda_min_nm + static_cast<double>(p) * step_nm, lambda_max_nm);
    for (std::size_t j = 0; j < layers; ++j) layer_n[j] = film.layers()[j].n.at(lambda);
    const FilmAtWavelength slice{lambda, film.ambient().at(lambda).real(), layer_n, thickness_nm_,
                                 film.substrate().at(lambda)};
    validate_film(slice);
    for (std::size_t j = 0; j <= layers; ++j) {
      const ComplexIndex n = j < layers ? layer_n[j] : slice.substrate_n;
      n_re_[j * points_ + p] = static_cast<float>(n.real());
      n_im_[j * points_ + p] = static_cast<float>(n.imag());
      eps_offset_re_[j * points_ + p] = static_cast<float>((n * n).real() - slice.ambient_n * slice.ambient_n);
    }
    ambient_n_[p] = static_cast<float>(slice.ambient_n);
  }
}

void DenseThinFilm::reflectance(std::span<const float> wavelengths_nm, float cos_theta, std::span<float> out,
                                float thickness_scale) const {
  if (out.size() != wavelengths_nm.size()) {
    throw InputError("thin film: output has " + std::to_string(out.size()) + " values for " +
                     std::to_string(wavelengths_nm.size()) + " wavelengths");
  }
  if (wavelengths_nm.empty()) return;
  const Table t{n_re_.data(), n_im_.data(), eps_offset_re_.data(), ambient_n_.data(), thickness_nm_.data(),
                thickness_nm_.size(),
                points_, static_cast<float>(lambda_min_nm_), static_cast<float>(step_nm_),
                static_cast<float>(1.0 / step_nm_)};
  std::array<FilmLayerLanes<float, kLanes>, kInlineLayers + 1> inline_lanes;
  thread_local std::vector<FilmLayerLanes<float, kLanes>> deep_lanes;
  FilmLayerLanes<float, kLanes>* lanes = inline_lanes.data();
  if (t.layers + 1 > inline_lanes.size()) {
    if (deep_lanes.size() < t.layers + 1) deep_lanes.resize(t.layers + 1);
    lanes = deep_lanes.data();
  }
  // NaN compares false: it becomes 0 (grazing), where R = 1 exactly.
  const float c = cos_theta > 0.0f ? std::min(cos_theta, 1.0f) : 0.0f;
  dense_reflectance(t, lanes, wavelengths_nm.data(), wavelengths_nm.size(), c, out.data(),
                    std::isfinite(thickness_scale) && thickness_scale > 0.0f ? thickness_scale : 0.0f);
}

}  // namespace morpho
