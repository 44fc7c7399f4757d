#include "render/spectral_auto.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "color/color_difference.h"
#include "color/colorimetry.h"
#include "color/composite_basis.h"
#include "color/spike_detection.h"
#include "color/upsampling.h"
#include "color/upsampling_jakob_hanika.h"

namespace morpho {
namespace {

// A function on the 1 nm grid of the render's range.
using Curve = std::vector<double>;

struct Pairs {
  int lo = 380, hi = 780;  // whole nm covered by the reference
  std::vector<Curve> lights, reflectances;
  std::vector<DenseSpectrum> light_spectra;  // for the candidate bases
  int per_hit_bounds = 0;  // reflectances standing for per-hit colours
  double at(const Curve& c, double nm) const {
    const double x = std::clamp(nm - lo, 0.0, double(c.size() - 1));
    const size_t i = std::min(size_t(x), c.size() - 2);
    const double t = x - double(i);
    return c[i] * (1.0 - t) + c[i + 1] * t;
  }
};

Curve curve_of(const DenseSpectrum& s, int lo, int hi) {
  Curve c;
  for (int l = lo; l <= hi; ++l) c.push_back(s(float(l)));
  return c;
}

// The sRGB cube's saturated corners and the midpoints of the edges between them.
constexpr Rgb kPerHitColourBounds[] = {
    {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 1.0f}, {1.0f, 1.0f, 0.0f},
    {1.0f, 0.5f, 0.0f}, {0.5f, 1.0f, 0.0f}, {0.0f, 1.0f, 0.5f}, {0.0f, 0.5f, 1.0f}, {0.5f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.5f}};

// Light x reflectance pairs of the scene as this render would see them.
Pairs collect_pairs(const Scene& scene, const RenderSettings& settings) {
  Pairs p;
  p.lo = int(std::ceil(settings.spectral.lambda_min_nm));
  p.hi = int(std::floor(settings.spectral.lambda_max_nm));
  auto upsample = [&](Rgb rgb) { return spectrum_from_linear_srgb(rgb, settings.upsampling, SpectrumKind::Illuminant); };
  for (const Light& light : scene.lights()) p.light_spectra.push_back(light.spectrum() ? *light.spectrum() : upsample(light.rgb()));
  if (!scene.world_radiance().is_black()) {
    p.light_spectra.push_back(scene.world_spectrum() ? *scene.world_spectrum() : upsample(scene.world_radiance()));
  }

  std::set<const Material*> materials;
  for (const PreparedInstance& inst : scene.instances())
    for (const Material* m : inst.slot_materials) materials.insert(m);
  std::vector<double> lambda;
  for (int l = p.lo; l <= p.hi; ++l) lambda.push_back(l);
  std::vector<double> film_values(lambda.size());
  std::set<int> spectra;
  bool per_hit_colours = false;
  const auto note_tint = [&](const Tint& tint) {
    if (tint.spectral()) spectra.insert(tint.spectrum);
    else if (tint.per_hit == PerHitUpsampling::Reflectance) per_hit_colours = true;
  };
  for (const Material* m : materials) {
    if (m->emission_spectral.spectral()) p.light_spectra.push_back(scene.spectra()[size_t(m->emission_spectral.spectrum)]);
    for (const Element& e : m->elements) {
      if (!is_spectral(e)) continue;
      if (const auto* film = std::get_if<FilmElement>(&e)) {
        // The interference pattern shifts with the angle, fastest towards grazing incidence.
        for (double c : {1.0, 0.8, 0.6, 0.4, 0.2, 0.1, 0.05, 0.02}) {
          scene.films()[size_t(film->film)].reflectance(lambda, c, film_values);
          p.reflectances.emplace_back(film_values.begin(), film_values.end());
        }
        note_tint(film->tint);
        continue;
      }
      std::visit(
          [&](const auto& el) {
            using T = std::decay_t<decltype(el)>;
            if constexpr (std::is_same_v<T, DiffuseElement>) {
              note_tint(el.albedo);
            } else if constexpr (!std::is_same_v<T, EmissionElement> && !std::is_same_v<T, FilmElement>) {
              note_tint(el.tint);
            }
          },
          e);
    }
  }
  for (int id : spectra) p.reflectances.push_back(curve_of(scene.spectra()[size_t(id)], p.lo, p.hi));
  if (per_hit_colours) {
    // Colours known only per hit (textures, linked From RGB colours) are upsampled there by the
    // Jakob-Hanika table (bsdf_at.cpp). Any colour of the sRGB cube may come: the pairs hold the
    // steepest sigmoids it gives, those of its saturated corners and edge midpoints.
    for (const Rgb rgb : kPerHitColourBounds) {
      const SigmoidPolynomial c = jakob_hanika_coefficients(rgb);
      Curve curve;
      for (int l = p.lo; l <= p.hi; ++l) curve.push_back(c(float(l)));
      p.reflectances.push_back(std::move(curve));
    }
    p.per_hit_bounds = int(std::size(kPerHitColourBounds));
  }
  if (p.reflectances.empty()) p.reflectances.push_back(Curve(lambda.size(), 1.0));  // emission only
  for (const DenseSpectrum& s : p.light_spectra) p.lights.push_back(curve_of(s, p.lo, p.hi));
  return p;
}

struct Candidate {
  SpectralSettings settings;
  double cost = 0.0;
};

// Colour of every pair through a candidate, as XYZ (same order: light-major).
std::vector<Vec3> candidate_xyz(const Pairs& p, const SpectralSettings& s, const std::vector<float>& spikes) {
  std::vector<Vec3> out;
  if (s.representation == SpectralRepresentation::Composite) {
    CompositeBasis basis(s.fourier_terms, spikes, s.lambda_min_nm, s.lambda_max_nm, 2 * s.fourier_terms);
    const std::span<const float> eval = basis.evaluation_wavelengths();
    std::vector<float> light(size_t(basis.size())), refl(size_t(basis.size())), prod(size_t(basis.size())), values(eval.size());
    std::vector<std::vector<float>> reflectances;
    for (const Curve& r : p.reflectances) {
      for (size_t i = 0; i < eval.size(); ++i) values[i] = float(p.at(r, eval[i]));
      basis.coefficients_from_values(values.data(), refl.data());
      reflectances.push_back(refl);
    }
    for (const DenseSpectrum& l : p.light_spectra) {
      basis.coefficients_from_emission(l, light.data());
      for (const auto& r : reflectances) {
        basis.multiply(light.data(), r.data(), prod.data());
        out.push_back(basis.xyz(prod.data()));
      }
    }
    return out;
  }
  const SpectralGrid grid{s.lambda_min_nm, s.lambda_max_nm, s.samples};
  const SpectralXyzWeights w = xyz_weights(grid);
  std::vector<std::vector<double>> reflectances;
  const int k = std::max(1, s.film_samples_per_bin);
  for (const Curve& r : p.reflectances) {
    std::vector<double> bins(size_t(grid.n));
    for (int i = 0; i < grid.n; ++i) {
      double sum = 0.0;  // stratified midpoints within the bin (k = 1: the centre)
      for (int j = 0; j < k; ++j) sum += p.at(r, grid.lambda_min_nm + (i + (j + 0.5) / k) * grid.bin_width_nm());
      bins[size_t(i)] = sum / k;
    }
    reflectances.push_back(std::move(bins));
  }
  for (const DenseSpectrum& l : p.light_spectra) {
    const SampledSpectrum light = sampled_from_dense_box(l, grid);
    for (const auto& r : reflectances) {
      Vec3 xyz;
      for (int i = 0; i < grid.n; ++i) xyz += Vec3(w.x[i], w.y[i], w.z[i]) * float(light[i] * r[size_t(i)]);
      out.push_back(xyz);
    }
  }
  return out;
}

}  // namespace

SpectralChoice choose_spectral_settings(const Scene& scene, const RenderSettings& settings) {
  const Pairs pairs = collect_pairs(scene, settings);
  const ColorMatchingFunctions& cmf = color_matching_functions();

  // The 1 nm reference colour of every pair and its white (a perfect reflector under the light).
  std::vector<Vec3> reference, white;
  for (const Curve& l : pairs.lights) {
    Vec3 w;
    for (int x = pairs.lo; x <= pairs.hi; ++x) w += Vec3(cmf.x[x - 360], cmf.y[x - 360], cmf.z[x - 360]) * float(l[size_t(x - pairs.lo)]);
    for (const Curve& r : pairs.reflectances) {
      Vec3 xyz;
      for (int x = pairs.lo; x <= pairs.hi; ++x) {
        const size_t i = size_t(x - pairs.lo);
        xyz += Vec3(cmf.x[x - 360], cmf.y[x - 360], cmf.z[x - 360]) * float(l[i] * r[i]);
      }
      reference.push_back(xyz);
      white.push_back(w);
    }
  }

  std::vector<float> spikes;
  const SpectralSettings base = settings.spectral;
  for (const DenseSpectrum& l : pairs.light_spectra) {
    const std::vector<float> s = detect_spikes(l, {}, pairs.lo, pairs.hi);
    spikes.insert(spikes.end(), s.begin(), s.end());
  }
  spikes = merge_spike_wavelengths(std::move(spikes));
  if (int(spikes.size()) > base.max_spikes) spikes.resize(size_t(std::max(0, base.max_spikes)));

  // Candidates with a rough relative cost per spectral shading point: the film evaluations
  // dominate (one per value; bin averaging multiplies them), the composite adds its O(M^2)
  // product (measured: M = 16 costs about 4.5x sampled 16 on the gold-bug scene).
  std::vector<Candidate> candidates;
  for (int n : {4, 6, 8, 10, 12, 16, 20, 24, 32, 40, 48, 64, 80, 96, 128, 160, 200}) {
    for (int k : {1, 4}) {
      SpectralSettings s = base;
      s.representation = SpectralRepresentation::Sampled;
      s.samples = n;
      s.film_samples_per_bin = k;
      candidates.push_back({s, n * (0.3 + 0.7 * k)});
    }
  }
  if (!spikes.empty()) {
    for (int m : {4, 6, 8, 12, 16}) {
      SpectralSettings s = base;
      s.representation = SpectralRepresentation::Composite;
      s.fourier_terms = m;
      candidates.push_back({s, 2.0 * m + double(spikes.size()) + m * m / 4.0});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });

  SpectralChoice best;
  best.predicted_delta_e = 1e30;
  best.pairs = int(reference.size());
  for (const Candidate& c : candidates) {
    const std::vector<Vec3> xyz = candidate_xyz(pairs, c.settings, spikes);
    double worst = 0.0;
    for (size_t i = 0; i < xyz.size(); ++i) {
      if (!(white[i].y > 0.0f)) continue;
      worst = std::max(worst, delta_e2000(lab_from_xyz(xyz[i], white[i]), lab_from_xyz(reference[i], white[i])));
    }
    if (worst < best.predicted_delta_e) {
      best.settings = c.settings;
      best.predicted_delta_e = worst;
    }
    if (worst <= base.auto_tolerance) {
      best.settings = c.settings;
      best.predicted_delta_e = worst;
      break;  // sorted by cost: the first that meets the tolerance is the cheapest
    }
  }

  char text[384];
  const SpectralSettings& s = best.settings;
  const std::string what = s.representation == SpectralRepresentation::Composite
                               ? "composite M=" + std::to_string(s.fourier_terms) + " + " + std::to_string(spikes.size()) + " spikes"
                               : "sampled " + std::to_string(s.samples) + " bins" +
                                     (s.film_samples_per_bin > 1 ? " (films averaged x" + std::to_string(s.film_samples_per_bin) + ")" : "");
  const std::string per_hit =
      pairs.per_hit_bounds > 0 ? ", per-hit colours bounded by " + std::to_string(pairs.per_hit_bounds) + " saturated sRGB colours" : "";
  std::snprintf(text, sizeof(text), "auto: %s, worst dE2000 %.2f over %d light x reflectance pairs (tolerance %.2f%s%s)",
                what.c_str(), best.predicted_delta_e, best.pairs, double(base.auto_tolerance), per_hit.c_str(),
                best.predicted_delta_e > base.auto_tolerance ? "; not met, best available" : "");
  best.reason = text;
  return best;
}

}  // namespace morpho
