// Test-only helpers shared by the lobe tests (lobes_test.cpp, principled_lobes_test.cpp): local
// directions, grey tints, and each lobe checked against its own pdf (chi-square) and in a white
// furnace.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>

#include "render/bsdf/chi2_test_util.h"
#include "render/bsdf/lobe.h"
#include "render/bsdf/shading_context.h"

namespace morpho::test {

constexpr double kSignificance = 1e-3;  // per test, with ~25 chi-square tests in the suite

inline Vec3 direction(float theta, float phi = 0.3f) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

inline LobeTint grey(float v) { return LobeTint{LobeDomain::Grey, Rgb(v), nullptr, 0, 1.0f}; }

template <class L>
Chi2Result chi2_of(const L& lobe, Vec3 wo, ShadingContext& ctx, uint64_t seed) {
  Pcg32 component(seed, 99);
  auto sample = [&](Vec2 u, Vec3& wi) {
    LobeSample s;
    BsdfValue f;
    if (!lobe.sample(wo, component.next_float(), u, ctx, s, f)) return false;
    wi = s.wi;
    return true;
  };
  auto pdf = [&](Vec3 wi) { return double(lobe.pdf(wo, wi)); };
  return chi2_direction_test(sample, pdf, 250000, 16, 32, seed);
}

template <class L>
void expect_sampling_matches_pdf(const L& lobe, Vec3 wo, ShadingContext& ctx, const std::string& what) {
  const Chi2Result r = chi2_of(lobe, wo, ctx, std::hash<std::string>{}(what));
  EXPECT_GT(r.p_value, kSignificance) << what << ": chi2 " << r.statistic << " dof " << r.degrees_of_freedom;
  // The density integrates to the fraction of samples that produce a direction.
  EXPECT_NEAR(r.integrated_pdf, r.sampled_fraction, 0.01) << what;
  std::printf("[ chi2 ] %-40s p = %.3f  (chi2 %.1f, dof %d)\n", what.c_str(), r.p_value, r.statistic, r.degrees_of_freedom);
}

// Mean of f cos / pdf over samples (grey + RGB mean + spectral mean), and its standard error.
template <class L>
std::pair<double, double> white_furnace(const L& lobe, Vec3 wo, ShadingContext& ctx, int n = 200000) {
  Pcg32 rng(42, 3);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    LobeSample s;
    BsdfValue f;
    const float uc = rng.next_float();
    if (!lobe.sample(wo, uc, rng.next_2d(), ctx, s, f)) continue;
    const double w = f.average() / s.pdf;
    sum += w;
    sum2 += w * w;
  }
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n)};
}

}  // namespace morpho::test
