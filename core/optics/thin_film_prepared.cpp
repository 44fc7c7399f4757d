#include "optics/thin_film_prepared.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/error.h"

namespace morpho {
namespace {

constexpr int kLanes = PreparedThinFilm::kLanes;
using Lanes = FilmLayerLanes<float, kLanes>;

void set_lane(Lanes& lanes, int i, ComplexIndex n, double thickness_nm, double wavelength_nm, double ambient_n) {
  const ComplexIndex eps = n * n;
  const ComplexIndex inv_eps = 1.0 / eps;
  lanes.eps_re[i] = static_cast<float>(eps.real());
  lanes.eps_im[i] = static_cast<float>(eps.imag());
  lanes.eps_offset_re[i] = static_cast<float>(eps.real() - ambient_n * ambient_n);
  lanes.inv_eps_re[i] = static_cast<float>(inv_eps.real());
  lanes.inv_eps_im[i] = static_cast<float>(inv_eps.imag());
  lanes.phase_per_q[i] = static_cast<float>(4.0 * std::numbers::pi * thickness_nm / wavelength_nm);
}

// The per-sample loop over blocks. On x86-64 GCC also builds an AVX2+FMA clone of it (8 float
// lanes per instruction) and picks the clone at load time; the default build targets SSE2.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void reflectance_blocks(const Lanes* lanes, std::size_t layer_count, std::size_t block_count,
                        const float* ambient_n, float cos_theta, int samples_per_value, float* out,
                        std::size_t count, float thickness_scale) {
  // count = evaluated wavelengths; out gets count / samples_per_value means.
  const float weight = 1.0f / static_cast<float>(samples_per_value);
  if (samples_per_value > 1) std::fill_n(out, count / samples_per_value, 0.0f);
  for (std::size_t b = 0; b < block_count; ++b) {
    const Lanes* block = lanes + b * (layer_count + 1);
    FilmIncidenceLanes<float, kLanes> incidence;
    for (int i = 0; i < kLanes; ++i) {
      const float n0 = ambient_n[b * kLanes + i];
      incidence.q0[i] = n0 * cos_theta;
      incidence.y0_p[i] = cos_theta / n0;
      incidence.q0_squared[i] = incidence.q0[i] * incidence.q0[i];
    }
    FilmBlockResult<float, kLanes> result;
    solve_film_block<float, lane::FastMath, kLanes, false>(std::span<const Lanes>(block, layer_count),
                                                           block[layer_count], incidence, result, thickness_scale);
    const std::size_t first = b * kLanes;
    const std::size_t n = std::min<std::size_t>(kLanes, count - first);
    for (std::size_t i = 0; i < n; ++i) {
      const float r = std::clamp(0.5f * (result.reflectance_s[i] + result.reflectance_p[i]), 0.0f, 1.0f);
      if (samples_per_value == 1) {
        out[first + i] = r;
      } else {
        out[(first + i) / samples_per_value] += weight * r;
      }
    }
  }
}

std::vector<double> stratified_wavelengths(const SpectralGrid& grid, int samples_per_bin) {
  grid.validate();
  if (samples_per_bin < 1) throw InputError("thin film: samples per bin must be >= 1");
  std::vector<double> w;
  const double width = (double(grid.lambda_max_nm) - double(grid.lambda_min_nm)) / grid.n;
  for (int i = 0; i < grid.n; ++i) {
    for (int k = 0; k < samples_per_bin; ++k) {
      w.push_back(grid.lambda_min_nm + (i + (k + 0.5) / samples_per_bin) * width);
    }
  }
  return w;
}

}  // namespace

PreparedThinFilm::PreparedThinFilm(const ThinFilm& film, const SpectralGrid& grid, int samples_per_bin)
    : PreparedThinFilm(film, stratified_wavelengths(grid, samples_per_bin), samples_per_bin) {}

PreparedThinFilm::PreparedThinFilm(const ThinFilm& film, std::span<const double> wavelengths_nm,
                                   int samples_per_value)
    : wavelengths_nm_(wavelengths_nm.begin(), wavelengths_nm.end()),
      samples_per_value_(samples_per_value),
      layer_count_(film.layers().size()) {
  if (wavelengths_nm_.empty()) throw InputError("thin film: the wavelength list is empty");
  if (samples_per_value < 1 || wavelengths_nm_.size() % samples_per_value != 0) {
    throw InputError("thin film: " + std::to_string(wavelengths_nm_.size()) +
                     " wavelengths do not divide into groups of " + std::to_string(samples_per_value));
  }
  const std::size_t blocks = (wavelengths_nm_.size() + kLanes - 1) / kLanes;
  lanes_.resize(blocks * (layer_count_ + 1));
  ambient_n_.resize(blocks * kLanes);
  std::vector<ComplexIndex> layer_n(layer_count_);
  std::vector<double> thickness_nm(layer_count_);
  for (std::size_t j = 0; j < layer_count_; ++j) thickness_nm[j] = film.layers()[j].thickness_nm;
  for (std::size_t w = 0; w < blocks * kLanes; ++w) {
    // Padding lanes repeat the last wavelength so that they compute finite values.
    const double lambda = wavelengths_nm_[std::min(w, wavelengths_nm_.size() - 1)];
    for (std::size_t j = 0; j < layer_count_; ++j) layer_n[j] = film.layers()[j].n.at(lambda);
    const FilmAtWavelength slice{lambda, film.ambient().at(lambda).real(), layer_n, thickness_nm,
                                 film.substrate().at(lambda)};
    validate_film(slice);
    Lanes* block = &lanes_[(w / kLanes) * (layer_count_ + 1)];
    const int i = static_cast<int>(w % kLanes);
    for (std::size_t j = 0; j < layer_count_; ++j) {
      set_lane(block[j], i, layer_n[j], thickness_nm[j], lambda, slice.ambient_n);
    }
    set_lane(block[layer_count_], i, slice.substrate_n, 0.0, lambda, slice.ambient_n);
    ambient_n_[w] = static_cast<float>(slice.ambient_n);
  }
}

void PreparedThinFilm::reflectance(float cos_theta, std::span<float> out, float thickness_scale) const {
  if (out.size() != value_count()) {
    throw InputError("thin film: output has " + std::to_string(out.size()) + " values for " +
                     std::to_string(value_count()) + " prepared values");
  }
  // NaN compares false: it becomes 0 (grazing), where R = 1 exactly.
  const float c = cos_theta > 0.0f ? std::min(cos_theta, 1.0f) : 0.0f;
  reflectance_blocks(lanes_.data(), layer_count_, lanes_.size() / (layer_count_ + 1), ambient_n_.data(), c,
                     samples_per_value_, out.data(), wavelengths_nm_.size(),
                     std::isfinite(thickness_scale) && thickness_scale > 0.0f ? thickness_scale : 0.0f);
}

}  // namespace morpho
