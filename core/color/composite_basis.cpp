#include "color/composite_basis.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "color/kernels.h"
#include "color/spike_detection.h"

namespace morpho {

CompositeBasis::CompositeBasis(int num_background, std::vector<float> spike_wavelengths_nm, float lambda_min_nm,
                               float lambda_max_nm, int num_projection_nodes, Observer observer)
    : num_background_(num_background), num_nodes_(num_projection_nodes > 0 ? num_projection_nodes : num_background),
      domain_(CosineDomain::from_range(lambda_min_nm, lambda_max_nm)), observer_(observer),
      spike_wavelengths_(std::move(spike_wavelengths_nm)) {
  if (num_background_ < 1 || num_background_ > 256) throw InputError("composite basis needs 1-256 background terms");
  if (num_nodes_ < num_background_ || num_nodes_ > 1024)
    throw InputError("composite basis: projection nodes must be at least the number of background terms");
  for (float w : spike_wavelengths_)
    if (!(domain_.contains(w)))
      throw InputError("composite basis: spike wavelength " + std::to_string(w) + " nm is outside the range");
  const int m_count = num_background_, q_count = num_nodes_, k_count = num_spikes();

  evaluation_wavelengths_.resize(q_count + k_count);
  for (int q = 0; q < q_count; ++q)
    evaluation_wavelengths_[q] = static_cast<float>(domain_.lambda_min_nm + (q + 0.5) / q_count * domain_.intervals());
  std::copy(spike_wavelengths_.begin(), spike_wavelengths_.end(), evaluation_wavelengths_.begin() + q_count);

  // DCT-II: on the midpoints the cosines m < Q are orthogonal with norm Q (m = 0) or Q / 2.
  projection_.resize(static_cast<size_t>(m_count) * q_count);
  synthesis_.resize(static_cast<size_t>(q_count) * m_count);
  for (int m = 0; m < m_count; ++m)
    for (int q = 0; q < q_count; ++q) {
      const double c = std::cos(M_PI * m * (q + 0.5) / q_count);
      projection_[static_cast<size_t>(m) * q_count + q] = static_cast<float>(c * (m == 0 ? 1.0 : 2.0) / q_count);
      synthesis_[static_cast<size_t>(q) * m_count + m] = static_cast<float>(c);
    }

  const CosineXyzWeights& w = cosine_xyz_weights(m_count, domain_, observer_);
  const ColorMatchingFunctions& cmf = color_matching_functions(observer_);
  const int n = size();
  weights_.resize(3 * static_cast<size_t>(n));
  for (int m = 0; m < m_count; ++m) {
    weights_[m] = w.x[m];
    weights_[n + m] = w.y[m];
    weights_[2 * n + m] = w.z[m];
  }
  for (int k = 0; k < k_count; ++k) {
    const Vec3 c = cmf_value(cmf, spike_wavelengths_[k]);
    weights_[m_count + k] = c.x;
    weights_[n + m_count + k] = c.y;
    weights_[2 * n + m_count + k] = c.z;
  }
}

void CompositeBasis::coefficients_from_values(const float* values, float* coeffs) const {
  const int q_count = num_nodes_;
  for (int m = 0; m < num_background_; ++m) {
    coeffs[m] = dot(projection_.data() + static_cast<size_t>(m) * q_count, values, q_count);
  }
  for (int k = 0; k < num_spikes(); ++k) coeffs[num_background_ + k] = values[q_count + k];
}

void CompositeBasis::coefficients_from_function(const DenseSpectrum& f, float* coeffs) const {
  std::vector<float> values(evaluation_wavelengths_.size());
  for (size_t i = 0; i < values.size(); ++i) values[i] = f(evaluation_wavelengths_[i]);
  coefficients_from_values(values.data(), coeffs);
}

void CompositeBasis::coefficients_from_emission(const DenseSpectrum& spd, float* coeffs) const {
  SpikeDecomposition parts = decompose_spikes(spd, domain_.lambda_min_nm, domain_.lambda_max_nm);
  float* spikes = coeffs + num_background_;
  std::fill(spikes, spikes + num_spikes(), 0.0f);
  DenseSpectrum background = parts.background;
  for (const SpikeRegion& region : parts.regions) {
    // The basis wavelengths nearest below and above the centroid, inside the region.
    int below = -1, above = -1;
    for (int k = 0; k < num_spikes(); ++k) {
      const float w = spike_wavelengths_[k];
      if (w < region.begin_nm || w > region.end_nm) continue;
      if (w <= region.centroid_nm && (below < 0 || w > spike_wavelengths_[below])) below = k;
      if (w > region.centroid_nm && (above < 0 || w < spike_wavelengths_[above])) above = k;
    }
    if (below < 0 && above < 0) {  // no basis spike here: the region stays in the background
      for (int nm = region.begin_nm; nm <= region.end_nm; ++nm)
        background[nm - DenseSpectrum::kMinWavelengthNm] += parts.excess[nm - DenseSpectrum::kMinWavelengthNm];
      continue;
    }
    if (below < 0 || above < 0) {
      spikes[below >= 0 ? below : above] += static_cast<float>(region.power);
      continue;
    }
    // Two deltas with the region's power and centroid: h_a + h_b = P, h_a l_a + h_b l_b = P c.
    const double la = spike_wavelengths_[below], lb = spike_wavelengths_[above];
    const double hb = region.power * (region.centroid_nm - la) / (lb - la);
    spikes[below] += static_cast<float>(region.power - hb);
    spikes[above] += static_cast<float>(hb);
  }
  const std::vector<float> b = cosine_series_project(background, num_background_, domain_);
  std::copy(b.begin(), b.end(), coeffs);
  // Keep the light's XYZ over the range exact.
  DenseSpectrum inside;
  for (int nm = domain_.lambda_min_nm; nm <= domain_.lambda_max_nm; ++nm)
    inside[nm - DenseSpectrum::kMinWavelengthNm] = spd[nm - DenseSpectrum::kMinWavelengthNm];
  Vec3 target = xyz_from_emission(inside, observer_);
  const int n = size();
  for (int k = 0; k < num_spikes(); ++k)
    target -= Vec3(weights_[num_background_ + k], weights_[n + num_background_ + k],
                   weights_[2 * n + num_background_ + k]) * spikes[k];
  correct_background_xyz(coeffs, num_background_, domain_, observer_, target);
}

void CompositeBasis::multiply(const float* radiance, const float* reflectance, float* out) const {
  cosine_series_multiply(radiance, num_background_, reflectance, num_background_, out, num_background_);
  const int m = num_background_;
  const float* __restrict a = radiance + m;
  const float* __restrict b = reflectance + m;
  float* __restrict o = out + m;
  for (int k = 0; k < num_spikes(); ++k) o[k] = a[k] * b[k];
}

Vec3 CompositeBasis::xyz(const float* radiance) const {
  const int n = size();
  return dot3(radiance, weights_.data(), weights_.data() + n, weights_.data() + 2 * n, n);
}

float CompositeBasis::background_value(const float* coeffs, float wavelength_nm) const {
  return cosine_series_value(coeffs, num_background_, domain_, wavelength_nm);
}

float CompositeBasis::clamp_nonnegative(float* coeffs) const {
  float added = 0.0f;
  for (int k = 0; k < num_spikes(); ++k) {
    float& s = coeffs[num_background_ + k];
    if (s < 0.0f) {
      added -= s;
      s = 0.0f;
    }
  }
  // Node values f_q = S a; while any is negative, clamp and project back (alternating
  // projections onto "non-negative at the nodes" and the background space: one pass is exact
  // for Q = M, a few passes for the least-squares Q > M). A stack buffer: Q <= 1024.
  const int q_count = num_nodes_, m_count = num_background_;
  float values[1024];
  const float energy_before = coeffs[0];
  for (int pass = 0; pass < 16; ++pass) {
    bool negative = false;
    float peak = 0.0f;
    for (int q = 0; q < q_count; ++q) {
      const float v = dot(synthesis_.data() + static_cast<size_t>(q) * m_count, coeffs, m_count);
      values[q] = v;
      peak = std::max(peak, v);
    }
    for (int q = 0; q < q_count; ++q) negative |= values[q] < -1e-6f * peak;
    if (!negative) break;
    for (int q = 0; q < q_count; ++q) values[q] = std::max(values[q], 0.0f);
    for (int m = 0; m < m_count; ++m) coeffs[m] = dot(projection_.data() + static_cast<size_t>(m) * q_count, values, q_count);
  }
  return added + (coeffs[0] - energy_before) * static_cast<float>(domain_.intervals());  // integral of B = a_0 N
}

CompositeSpectrum CompositeBasis::to_composite(const float* radiance) const {
  std::vector<Spike> spikes;
  for (int k = 0; k < num_spikes(); ++k) spikes.push_back({spike_wavelengths_[k], radiance[num_background_ + k]});
  return CompositeSpectrum(std::vector<float>(radiance, radiance + num_background_), std::move(spikes),
                           static_cast<float>(domain_.lambda_min_nm), static_cast<float>(domain_.lambda_max_nm));
}

}  // namespace morpho
