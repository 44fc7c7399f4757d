#include "color/spectrum_sampled.h"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>

#include "base/error.h"
#include "color/illuminant.h"

// Counts every heap allocation in the test binary, to check that the render-time spectrum
// operations allocate nothing.
static std::atomic<long> g_heap_allocations{0};
void* operator new(std::size_t size) {
  ++g_heap_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
long morpho_test_heap_allocations() { return g_heap_allocations.load(); }

namespace morpho {
namespace {

TEST(SpectralGrid, BinsAndCentres) {
  const SpectralGrid g{380.0f, 780.0f, 40};
  EXPECT_FLOAT_EQ(g.bin_width_nm(), 10.0f);
  EXPECT_FLOAT_EQ(g.center_nm(0), 385.0f);
  EXPECT_FLOAT_EQ(g.center_nm(39), 775.0f);
  EXPECT_NO_THROW((SpectralGrid{380.0f, 780.0f, 401}.validate()));
  EXPECT_THROW((SpectralGrid{380.0f, 780.0f, 0}.validate()), InputError);
  EXPECT_THROW((SpectralGrid{380.0f, 780.0f, kMaxSpectralSamples + 1}.validate()), InputError);
  EXPECT_THROW((SpectralGrid{350.0f, 780.0f, 10}.validate()), InputError);
  EXPECT_THROW((SpectralGrid{600.0f, 500.0f, 10}.validate()), InputError);
}

TEST(SampledSpectrum, ArithmeticIsElementwise) {
  SampledSpectrum a(5, 2.0f), b(5, 3.0f);
  a[1] = -1.0f;
  EXPECT_FLOAT_EQ((a + b)[0], 5.0f);
  EXPECT_FLOAT_EQ((a - b)[1], -4.0f);
  EXPECT_FLOAT_EQ((a * b)[1], -3.0f);
  EXPECT_FLOAT_EQ((2.0f * a)[0], 4.0f);
  EXPECT_FLOAT_EQ((a / 2.0f)[0], 1.0f);
  EXPECT_FLOAT_EQ(min(a, b)[1], -1.0f);
  EXPECT_FLOAT_EQ(max(a, b)[1], 3.0f);
  SampledSpectrum c(5, 1.0f);
  c.add_product(a, b);
  EXPECT_FLOAT_EQ(c[0], 7.0f);
  c.add_scaled(b, 0.5f);
  EXPECT_FLOAT_EQ(c[0], 8.5f);
  EXPECT_FLOAT_EQ(a.sum(), 7.0f);
  EXPECT_FLOAT_EQ(a.min_value(), -1.0f);
  EXPECT_FLOAT_EQ(a.max_value(), 2.0f);
  EXPECT_FALSE(a.is_black());
  EXPECT_TRUE(SampledSpectrum(3, 0.0f).is_black());
}

TEST(SampledSpectrum, ClampCountsTheRemovedEnergy) {
  SampledSpectrum s(4, 1.0f);
  s[1] = -0.25f;
  s[3] = -0.5f;
  EXPECT_FLOAT_EQ(s.clamp_nonnegative(), 0.75f);
  EXPECT_FLOAT_EQ(s.min_value(), 0.0f);
  EXPECT_FLOAT_EQ(s.sum(), 2.0f);
  EXPECT_FLOAT_EQ(s.clamp_nonnegative(), 0.0f);
}

TEST(SampledSpectrum, DetectsNonFiniteValues) {
  SampledSpectrum s(8, 1.0f);
  EXPECT_FALSE(s.has_nonfinite());
  s[7] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(s.has_nonfinite());
  s[7] = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(s.has_nonfinite());
}

TEST(SampledSpectrum, FindsANonFiniteValueAtEveryPositionAndNoFiniteOne) {
  // Every size through two vector widths and a tail, every position: each kind of non-finite
  // value is found, and no finite value (the largest, denormals, signed zeros) is taken for one.
  using limits = std::numeric_limits<float>;
  const float bad[] = {limits::infinity(), -limits::infinity(), limits::quiet_NaN(), -limits::quiet_NaN(),
                       limits::signaling_NaN()};
  const float good[] = {limits::max(), -limits::max(), limits::denorm_min(), -limits::min(), -0.0f, 0.0f, 1.0f};
  for (int n = 1; n <= 21; ++n) {
    for (int i = 0; i < n; ++i) {
      for (float g : good) {
        SampledSpectrum s(n, 0.5f);
        s[i] = g;
        EXPECT_FALSE(s.has_nonfinite()) << "n " << n << " at " << i << " value " << g;
      }
      for (float b : bad) {
        SampledSpectrum s(n, limits::max());
        s[i] = b;
        EXPECT_TRUE(s.has_nonfinite()) << "n " << n << " at " << i << " value " << b;
      }
    }
  }
}

TEST(SampledSpectrum, AddScaledFromEmptyIsFillingZerosThenAdding) {
  // The same floats, bit for bit, as SampledSpectrum(n, 0) followed by add_scaled: -0 products
  // become +0 (0 + -0), as the zero-filled sum makes them; a non-empty spectrum just adds.
  SampledSpectrum a(5, 0.0f);
  a[0] = 1.5f, a[1] = -0.0f, a[2] = -2.25f, a[3] = 3e-39f, a[4] = 0.0f;
  for (float s : {1.0f, -1.0f, 0.3f}) {
    SampledSpectrum expected(5, 0.0f);
    expected.add_scaled(a, s);
    SampledSpectrum got;
    got.add_scaled_from_empty(a, s);
    ASSERT_EQ(got.size(), 5);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(std::bit_cast<uint32_t>(got[i]), std::bit_cast<uint32_t>(expected[i])) << "s " << s << " bin " << i;
    }
    expected.add_scaled(a, 2.0f);
    got.add_scaled_from_empty(a, 2.0f);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(std::bit_cast<uint32_t>(got[i]), std::bit_cast<uint32_t>(expected[i]));
  }
  SampledSpectrum zero;
  zero.add_scaled_from_empty(a, -1.0f);
  EXPECT_FALSE(std::signbit(zero[4]));  // -1 * +0 = -0, and 0 + -0 = +0
}

TEST(SampledSpectrum, TouchesOnlyItsSizeAndNeverAllocates) {
  // Assignment copies size() floats only: the destination's capacity beyond keeps its values.
  SampledSpectrum destination(8, 5.0f);
  destination = SampledSpectrum(4, 1.0f);
  EXPECT_EQ(destination.size(), 4);
  EXPECT_EQ(destination[3], 1.0f);
  EXPECT_EQ(destination.data()[5], 5.0f);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(destination.data()) % 64, 0u);

  const long before = g_heap_allocations.load();
  SampledSpectrum a(401, 0.5f), b(401, 2.0f), acc(401, 0.0f);
  for (int bounce = 0; bounce < 10; ++bounce) {
    SampledSpectrum t = a * b + a;
    t = max(t, b) - min(t, a);
    acc.add_product(t, b);
    acc *= 0.5f;
  }
  EXPECT_EQ(g_heap_allocations.load(), before);
  EXPECT_GT(acc[0], 0.0f);
}

TEST(SampledSpectrum, BoxAndPointSamplingOfDenseSpectra) {
  const DenseSpectrum ramp = DenseSpectrum::from_function([](float nm) { return nm; });
  const SpectralGrid g{400.0f, 700.0f, 3};
  const SampledSpectrum box = sampled_from_dense_box(ramp, g);
  const SampledSpectrum point = sampled_from_dense_point(ramp, g);
  EXPECT_NEAR(box[0], 450.0f, 1e-3);  // average of a linear function = value at the centre
  EXPECT_NEAR(point[2], 650.0f, 1e-3);
  const DenseSpectrum square = DenseSpectrum::from_function([](float nm) { return (nm - 400.0f) * (nm - 400.0f); });
  // Mean over [0, 100] of the 1 nm linear interpolant of x^2: 100^2 / 3 + 1 / 6 (exact integration).
  EXPECT_NEAR(sampled_from_dense_box(square, g)[0], 100.0f * 100.0f / 3.0f + 1.0f / 6.0f, 0.01f);
  const DenseSpectrum back = dense_from_sampled(box, g);
  EXPECT_FLOAT_EQ(back(420.0f), box[0]);
  EXPECT_FLOAT_EQ(back(699.0f), box[2]);
  EXPECT_EQ(back(399.0f), 0.0f);
}

TEST(SampledSpectrum, XyzWeightsIntegrateTheColourMatchingFunctions) {
  const DenseSpectrum white = srgb_white_emission();
  const Vec3 exact = xyz_from_emission(white);
  for (int n : {401, 64, 32, 16}) {
    const SpectralGrid g{380.0f, 780.0f, n};
    const SpectralXyzWeights w = xyz_weights(g);
    const Vec3 xyz = xyz_from_sampled(sampled_from_dense_box(white, g), w);
    // Bins cover 380-780 nm only: the CIE tails beyond hold < 1e-4 of D65's XYZ. The box
    // average times the bin integral of the CMF is second order in the bin width.
    const double tolerance = n >= 64 ? 2e-3 : 2e-2;
    EXPECT_NEAR(xyz.x / exact.x, 1.0, tolerance) << n;
    EXPECT_NEAR(xyz.y / exact.y, 1.0, tolerance) << n;
    EXPECT_NEAR(xyz.z / exact.z, 1.0, tolerance) << n;
    const Rgb rgb = linear_srgb_from_sampled(sampled_from_dense_box(white, g), w);
    EXPECT_NEAR(rgb.g, 1.0, tolerance) << n;
  }
  // Over the full CIE domain with 1 nm bins the weights are the CMF table integrals.
  const SpectralGrid full{360.0f, 830.0f, 410};
  const SpectralXyzWeights w = xyz_weights(full, Observer::Cie1964_10deg);
  const Vec3 e = xyz_from_sampled(SampledSpectrum(410, 1.0f), w);
  const Vec3 ref = xyz_from_emission(DenseSpectrum(1.0f), Observer::Cie1964_10deg);
  EXPECT_NEAR(e.y / ref.y, 1.0, 1e-4);
}

}  // namespace
}  // namespace morpho
