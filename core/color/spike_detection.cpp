#include "color/spike_detection.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"

namespace morpho {

namespace {

// Running minimum / maximum / mean over [i - h, i + h], clipped to the array (O(n h), n <= 471).
std::vector<double> running(const std::vector<double>& v, int h, int mode) {
  const int n = static_cast<int>(v.size());
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - h), b = std::min(n - 1, i + h);
    double acc = mode == 2 ? 0.0 : v[a];
    for (int j = a; j <= b; ++j) {
      if (mode == 0) acc = std::min(acc, v[j]);
      else if (mode == 1) acc = std::max(acc, v[j]);
      else acc += v[j];
    }
    out[i] = mode == 2 ? acc / (b - a + 1) : acc;
  }
  return out;
}

void validate(int lambda_min_nm, int lambda_max_nm, const SpikeDetectionOptions& o) {
  if (!(lambda_min_nm >= DenseSpectrum::kMinWavelengthNm && lambda_max_nm <= DenseSpectrum::kMaxWavelengthNm &&
        lambda_min_nm < lambda_max_nm))
    throw InputError("spike detection range must satisfy 360 <= min < max <= 830 nm");
  if (!(o.baseline_window_nm >= 2.0f && o.max_width_nm >= 1.0f && o.min_peak_fraction >= 0.0f &&
        o.min_contrast >= 0.0f && (o.nodes_per_spike == 1 || o.nodes_per_spike == 2)))
    throw InputError("spike detection options out of range (window >= 2 nm, width >= 1 nm, fractions >= 0, "
                     "nodes_per_spike 1 or 2)");
}

// Nodes and weights of the spike(s) of one region's excess e_k at wavelengths l_k.
void region_spikes(const std::vector<double>& e, int first_nm, int nodes, std::vector<Spike>& out, double& power,
                   double& centroid) {
  double m0 = 0.0, m1 = 0.0;
  for (size_t k = 0; k < e.size(); ++k) {
    m0 += e[k];
    m1 += e[k] * (first_nm + static_cast<double>(k));
  }
  power = m0;
  centroid = m1 / m0;
  double m2 = 0.0, m3 = 0.0;  // central moments / m0
  for (size_t k = 0; k < e.size(); ++k) {
    const double d = first_nm + static_cast<double>(k) - centroid;
    m2 += e[k] * d * d / m0;
    m3 += e[k] * d * d * d / m0;
  }
  if (nodes == 1 || m2 < 1e-6) {
    out.push_back({static_cast<float>(centroid), static_cast<float>(m0)});
    return;
  }
  // Two-point Gauss rule of the measure: nodes are the roots of p(x) = x^2 - (m3 / m2) x - m2
  // (orthogonal to 1 and x), weights from the power and the zero first central moment.
  const double alpha = m3 / m2;
  const double root = std::sqrt(alpha * alpha + 4.0 * m2);
  const double x1 = 0.5 * (alpha - root), x2 = 0.5 * (alpha + root);
  const double w1 = m0 * x2 / (x2 - x1), w2 = -m0 * x1 / (x2 - x1);
  out.push_back({static_cast<float>(centroid + x1), static_cast<float>(w1)});
  out.push_back({static_cast<float>(centroid + x2), static_cast<float>(w2)});
}

}  // namespace

SpikeDecomposition decompose_spikes(const DenseSpectrum& spd, int lambda_min_nm, int lambda_max_nm,
                                    const SpikeDetectionOptions& options) {
  validate(lambda_min_nm, lambda_max_nm, options);
  const int offset = lambda_min_nm - DenseSpectrum::kMinWavelengthNm;
  const int n = lambda_max_nm - lambda_min_nm + 1;
  std::vector<double> s(n);
  double peak = 0.0;
  for (int k = 0; k < n; ++k) {
    s[k] = spd[offset + k];
    peak = std::max(peak, s[k]);
  }
  const int h = std::max(1, static_cast<int>(std::lround(options.baseline_window_nm / 2.0f)));
  std::vector<double> baseline = running(running(running(s, h, 0), h, 1), h, 2);
  std::vector<double> excess(n);
  for (int k = 0; k < n; ++k) {
    baseline[k] = std::min(baseline[k], s[k]);
    excess[k] = s[k] - baseline[k];
  }

  SpikeDecomposition result;
  for (int k = 0; k < n; ++k) result.background[offset + k] = static_cast<float>(s[k]);
  const double threshold = 1e-3 * peak;
  for (int k = 0; k < n;) {
    if (!(peak > 0.0) || !(excess[k] > threshold)) {  // NaN excess too: it would never advance
      ++k;
      continue;
    }
    int end = k;
    while (end < n && excess[end] > threshold) ++end;
    const int a = std::max(0, k - 1), b = std::min(n - 1, end);  // include the samples where it rises
    const auto top = std::max_element(excess.begin() + a, excess.begin() + b + 1);
    const int top_k = static_cast<int>(top - excess.begin());
    const bool spike = (b - a) <= options.max_width_nm && *top >= options.min_peak_fraction * peak &&
                       *top >= options.min_contrast * baseline[top_k];
    if (spike) {
      const std::vector<double> e(excess.begin() + a, excess.begin() + b + 1);
      SpikeRegion region{lambda_min_nm + a, lambda_min_nm + b, 0.0, 0.0};
      region_spikes(e, lambda_min_nm + a, options.nodes_per_spike, result.spikes, region.power, region.centroid_nm);
      result.regions.push_back(region);
      for (int j = a; j <= b; ++j) {
        result.background[offset + j] = static_cast<float>(baseline[j]);
        result.excess[offset + j] = static_cast<float>(excess[j]);
      }
    }
    k = end;
  }
  // Outside the range the background is zero (the composite's domain).
  for (int i = 0; i < DenseSpectrum::kSize; ++i)
    if (i < offset || i >= offset + n) result.background[i] = 0.0f;
  return result;
}

std::vector<float> detect_spikes(const DenseSpectrum& spd, const SpikeDetectionOptions& options, int lambda_min_nm,
                                 int lambda_max_nm) {
  std::vector<float> wavelengths;
  for (const Spike& s : decompose_spikes(spd, lambda_min_nm, lambda_max_nm, options).spikes)
    wavelengths.push_back(s.wavelength_nm);
  return wavelengths;
}

std::vector<float> merge_spike_wavelengths(std::vector<float> wavelengths_nm, float tolerance_nm) {
  std::sort(wavelengths_nm.begin(), wavelengths_nm.end());
  std::vector<float> merged;
  for (float w : wavelengths_nm)
    if (merged.empty() || w - merged.back() > tolerance_nm) merged.push_back(w);
  return merged;
}

}  // namespace morpho
