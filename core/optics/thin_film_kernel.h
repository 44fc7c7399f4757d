// The multilayer kernel: reflectance (and optionally transmittance) of a stack for a block of B
// wavelengths at once, s and p polarisation. Shared by the reference solver (double, StdMath,
// B = 1) and the render paths PreparedThinFilm / DenseThinFilm (float, FastMath, B lanes that
// GCC vectorises).
//
// Formulation: the characteristic (Abeles) matrix of each layer, scaled so that it never holds
// a growing exponential (see docs/THIN_FILM.md). Fields e^{i(kz - wt)}, index n + ik with k >= 0
// absorbing, q_j = n_j cos(theta_j) = sqrt(n_j^2 - n0^2 sin^2(theta_0)) with Im q_j >= 0.
// In layer j the tangential fields (E, H) at its top follow from those at its bottom by
//   (E, H)_top = e^{-i delta} * 1/2 [[1 + X, (1 - X)/Y], [Y (1 - X), 1 + X]] (E, H)_bottom,
// delta = 2 pi d q / lambda, X = e^{2 i delta} (|X| <= 1), Y the layer's tilted admittance:
// Y = q for s (E is the primary field) and Y = q / n^2 for p (H is the primary field; this dual
// choice stays finite at q = 0). Born & Wolf ch. 1.6; Macleod, "Thin-Film Optical Filters", ch. 2.
// The factor e^{-i delta} and the 1/2 only scale the state; R needs ratios alone, T tracks them.
// (1 - X)/Y is evaluated as -expm1(z)/q (times n^2 for p), z = 2 i delta: exact as q -> 0 and
// in the critical-angle case q = 0 (limit -i 4 pi d / lambda), where the up/down wave basis of
// the Airy/Rouard recursion degenerates.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>

#include "optics/lane_math.h"

// The kernel must be inlined into each ISA clone of its callers (thin_film_prepared.cpp,
// thin_film_dense.cpp), or the AVX2 clone would call the baseline-ISA kernel.
#if defined(__GNUC__)
#define MORPHO_FILM_INLINE [[gnu::always_inline]] inline
#else
#define MORPHO_FILM_INLINE inline
#endif

namespace morpho {

// One layer's precomputed optical data at B wavelengths (structure of arrays).
template <class Real, int B>
struct FilmLayerLanes {
  Real eps_re[B], eps_im[B];          // n^2
  Real eps_offset_re[B];              // Re(n^2) - n0^2, see FilmIncidenceLanes
  Real inv_eps_re[B], inv_eps_im[B];  // 1 / n^2
  Real phase_per_q[B];                // 4 pi d / lambda: z = 2 i delta = i * phase_per_q * q
};

// Per-lane incidence: q0 = n0 cos(theta0), y0_p = cos(theta0) / n0, q0_squared = q0^2.
// q^2 = n^2 - n0^2 sin^2 is formed as (n^2 - n0^2) + q0^2: the first term is exact (0 for a
// layer of the ambient's index) and prepared in double, so grazing incidence does not cancel.
template <class Real, int B>
struct FilmIncidenceLanes {
  Real q0[B], y0_p[B], q0_squared[B];
};

template <class Real, int B>
struct FilmBlockResult {
  Real reflectance_s[B], reflectance_p[B];
  Real transmittance_s[B], transmittance_p[B];  // filled only with kWithTransmittance
};

namespace film_detail {

// The projective field states (E, H) of B lanes, structure of arrays so the lane loops vectorise.
template <class Real, int B>
struct LaneStates {
  Real e_re[B], e_im[B], h_re[B], h_im[B];
  int exponent[B];  // the true state is this one times 2^exponent
};

// (E, H) <- [[d, m12], [m21, d]] (E, H) in lane i, then rescaled by a power of two so that
// deep stacks never overflow (the factor is exact and tracked for T).
template <class Real, int B>
MORPHO_FILM_INLINE void apply_layer(LaneStates<Real, B>& st, int i, lane::Complex<Real> d, lane::Complex<Real> m12,
                        lane::Complex<Real> m21) {
  const lane::Complex<Real> e0{st.e_re[i], st.e_im[i]}, h0{st.h_re[i], st.h_im[i]};
  const lane::Complex<Real> e = d * e0 + m12 * h0;
  const lane::Complex<Real> h = m21 * e0 + d * h0;
  const Real m = std::abs(e.re) + std::abs(e.im) + std::abs(h.re) + std::abs(h.im);
  int step = 0;
  const Real scale = lane::inverse_power_of_two(m, step);
  st.exponent[i] += step;
  st.e_re[i] = scale * e.re;
  st.e_im[i] = scale * e.im;
  st.h_re[i] = scale * h.re;
  st.h_im[i] = scale * h.im;
}

// |r|^2 with r = (Y0 E - H) / (Y0 E + H) for a real ambient admittance Y0, without a complex
// division; R = 1 where the denominator vanishes (grazing incidence, Y0 = 0).
template <class Real, int B>
MORPHO_FILM_INLINE Real reflectance_of(Real y0, const LaneStates<Real, B>& st, int i, Real& denominator) {
  const lane::Complex<Real> ye{y0 * st.e_re[i], y0 * st.e_im[i]}, h{st.h_re[i], st.h_im[i]};
  denominator = lane::norm(ye + h);
  const Real ratio = lane::norm(ye - h) / std::max(denominator, std::numeric_limits<Real>::min());
  return denominator > Real(0) ? ratio : Real(1);
}

}  // namespace film_detail

// Evaluates a stack: layers[0] touches the ambient, substrate below layers.back().
// Every lane is independent and every branch is a select, so the lane loops vectorise.
// `thickness_scale` multiplies every layer's thickness (a per-hit Thickness Scale, as glTF's
// iridescence thickness texture): the phases 4 pi d / lambda scale with it, nothing else does.
template <class Real, class Math, int B, bool kWithTransmittance>
MORPHO_FILM_INLINE void solve_film_block(std::span<const FilmLayerLanes<Real, B>> layers,
                             const FilmLayerLanes<Real, B>& substrate,
                             const FilmIncidenceLanes<Real, B>& incidence,
                             FilmBlockResult<Real, B>& out, Real thickness_scale = Real(1)) {
  using C = lane::Complex<Real>;
  film_detail::LaneStates<Real, B> s, p;
  Real log_attenuation[B];  // sum of Re z = -2 Im delta over the layers (for T)
  Real y_sub_s_re[B], y_sub_p_re[B];

  for (int i = 0; i < B; ++i) {
    const C q = lane::sqrt_decaying(C{substrate.eps_offset_re[i] + incidence.q0_squared[i], substrate.eps_im[i]});
    const C y_p = q * C{substrate.inv_eps_re[i], substrate.inv_eps_im[i]};
    y_sub_s_re[i] = q.re;
    y_sub_p_re[i] = y_p.re;
    s.e_re[i] = p.e_re[i] = Real(1);
    s.e_im[i] = p.e_im[i] = Real(0);
    s.h_re[i] = q.re;
    s.h_im[i] = q.im;
    p.h_re[i] = y_p.re;
    p.h_im[i] = y_p.im;
    s.exponent[i] = p.exponent[i] = 0;
    log_attenuation[i] = Real(0);
  }

  for (std::size_t j = layers.size(); j-- > 0;) {
    const FilmLayerLanes<Real, B>& layer = layers[j];
    for (int i = 0; i < B; ++i) {
      const C eps{layer.eps_re[i], layer.eps_im[i]};
      const C inv_eps{layer.inv_eps_re[i], layer.inv_eps_im[i]};
      const Real kd = layer.phase_per_q[i] * thickness_scale;
      const C q = lane::sqrt_decaying(C{layer.eps_offset_re[i] + incidence.q0_squared[i], eps.im});
      // z = i kd q; Re z <= 0 because Im q >= 0.
      const Real x = -kd * q.im;
      const Real half_y = Real(0.5) * kd * q.re;
      Real sin_half, cos_half;
      Math::sincos(half_y, sin_half, cos_half);
      const Real em1_x = Math::expm1(x);
      const Real exp_x = Real(1) + em1_x;
      // expm1(z) = e^x cos y - 1 + i e^x sin y, with cos y - 1 = -2 sin^2(y/2): no cancellation.
      const C em1{em1_x - Real(2) * sin_half * sin_half * exp_x, Real(2) * sin_half * cos_half * exp_x};
      // -(expm1 z) / q, or its limit -i kd when q is (numerically) zero.
      const Real qq = lane::norm(q);
      const bool q_is_zero = qq < Real(1e-30);
      const Real inv_qq = Real(1) / (q_is_zero ? Real(1) : qq);
      const C minus_em1_over_q = inv_qq * C{-(em1.re * q.re + em1.im * q.im), em1.re * q.im - em1.im * q.re};
      const C m12_s{q_is_zero ? Real(0) : minus_em1_over_q.re, q_is_zero ? -kd : minus_em1_over_q.im};
      const C m12_p = eps * m12_s;
      const C m21_s = C{-q.re, -q.im} * em1;
      const C m21_p = m21_s * inv_eps;
      const C d{Real(2) + em1.re, em1.im};
      film_detail::apply_layer(s, i, d, m12_s, m21_s);
      film_detail::apply_layer(p, i, d, m12_p, m21_p);
      log_attenuation[i] += x;
    }
  }

  for (int i = 0; i < B; ++i) {
    Real den_s, den_p;
    out.reflectance_s[i] = film_detail::reflectance_of(incidence.q0[i], s, i, den_s);
    out.reflectance_p[i] = film_detail::reflectance_of(incidence.y0_p[i], p, i, den_p);
    if constexpr (kWithTransmittance) {
      // T = 4 Y0 Re(Y_sub) / |Y0 E + H|^2 for the true top state, which is the normalised one
      // times 2^(exponent - L) prod e^{Im delta_j}: see docs/THIN_FILM.md.
      constexpr Real kLn2 = Real(0.693147180559945309);
      const Real base = log_attenuation[i] + Real(2) * kLn2 * static_cast<Real>(layers.size());
      const Real t_s = Real(4) * incidence.q0[i] * y_sub_s_re[i] / den_s *
                       std::exp(base - Real(2) * kLn2 * static_cast<Real>(s.exponent[i]));
      const Real t_p = Real(4) * incidence.y0_p[i] * y_sub_p_re[i] / den_p *
                       std::exp(base - Real(2) * kLn2 * static_cast<Real>(p.exponent[i]));
      out.transmittance_s[i] = den_s > Real(0) ? t_s : Real(0);
      out.transmittance_p[i] = den_p > Real(0) ? t_p : Real(0);
    }
  }
}

}  // namespace morpho
