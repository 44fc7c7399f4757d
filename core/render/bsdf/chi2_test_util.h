// Pearson's chi-square test of a direction sampler against its density (pbrt-v4 bsdfs_test.cpp,
// Mitsuba's chi2 tests): histogram many sampled directions over (theta, phi) bins of the sphere,
// integrate the density over each bin, pool bins expecting fewer than 5 samples, and compare.
// Test-only header.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "base/math.h"
#include "render/sampling.h"

namespace morpho::test {

// Regularised upper incomplete gamma Q(a, x) (Numerical Recipes 6.2: series below a + 1,
// continued fraction above).
inline double incomplete_gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double gln = std::lgamma(a);
  if (x < a + 1.0) {
    double sum = 1.0 / a, del = sum, ap = a;
    for (int n = 0; n < 10000; ++n) {
      ap += 1.0;
      del *= x / ap;
      sum += del;
      if (std::abs(del) < std::abs(sum) * 1e-14) break;
    }
    return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
  }
  double b = x + 1.0 - a, c = 1e300, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::abs(c) < 1e-300) c = 1e-300;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-14) break;
  }
  return std::exp(-x + a * std::log(x) - gln) * h;
}

struct Chi2Result {
  double statistic = 0.0;
  int degrees_of_freedom = 0;
  double p_value = 1.0;
  double sampled_fraction = 0.0;   // samples that produced a direction
  double integrated_pdf = 0.0;     // the density's integral over the sphere
};

// sample(u, wi) -> false when no direction was produced; pdf(wi) the solid angle density.
inline Chi2Result chi2_direction_test(const std::function<bool(Vec2, Vec3&)>& sample, const std::function<double(Vec3)>& pdf,
                                      int samples = 400000, int theta_bins = 16, int phi_bins = 32, uint64_t seed = 1,
                                      int sub = 12) {
  std::vector<double> observed(size_t(theta_bins * phi_bins), 0.0), expected(observed.size(), 0.0);
  Pcg32 rng(seed, 7);
  int produced = 0;
  for (int i = 0; i < samples; ++i) {
    Vec3 wi;
    if (!sample(rng.next_2d(), wi)) continue;
    ++produced;
    const double theta = std::acos(std::clamp(double(wi.z), -1.0, 1.0));
    double phi = std::atan2(double(wi.y), double(wi.x));
    if (phi < 0.0) phi += 2.0 * M_PI;
    const int t = std::min(theta_bins - 1, int(theta / M_PI * theta_bins));
    const int p = std::min(phi_bins - 1, int(phi / (2.0 * M_PI) * phi_bins));
    observed[size_t(t * phi_bins + p)] += 1.0;
  }
  // Expected counts: the density integrated over each bin by a midpoint rule on sub x sub cells,
  // with the sin(theta) Jacobian of the sphere (densities with edges need a finer rule).
  const double dt = M_PI / theta_bins, dp = 2.0 * M_PI / phi_bins;
  double total = 0.0;
  for (int t = 0; t < theta_bins; ++t) {
    for (int p = 0; p < phi_bins; ++p) {
      double integral = 0.0;
      for (int i = 0; i < sub; ++i) {
        const double theta = (t + (i + 0.5) / sub) * dt;
        for (int j = 0; j < sub; ++j) {
          const double phi = (p + (j + 0.5) / sub) * dp;
          const Vec3 w(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
          integral += pdf(w) * std::sin(theta);
        }
      }
      integral *= dt * dp / (sub * sub);
      total += integral;
      expected[size_t(t * phi_bins + p)] = integral * samples;
    }
  }
  // Pool the bins that expect few samples into one.
  Chi2Result r;
  double pooled_observed = 0.0, pooled_expected = 0.0;
  int cells = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    if (expected[i] < 5.0) {
      pooled_observed += observed[i];
      pooled_expected += expected[i];
      continue;
    }
    r.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++cells;
  }
  if (pooled_expected >= 5.0) {
    r.statistic += (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) / pooled_expected;
    ++cells;
  } else if (pooled_observed > 0.0) {
    r.statistic += pooled_observed * pooled_observed / std::max(pooled_expected, 1e-3);  // samples where none belong
  }
  r.degrees_of_freedom = std::max(1, cells - 1);
  r.p_value = incomplete_gamma_q(0.5 * r.degrees_of_freedom, 0.5 * r.statistic);
  r.sampled_fraction = double(produced) / samples;
  r.integrated_pdf = total;
  return r;
}

}  // namespace morpho::test
