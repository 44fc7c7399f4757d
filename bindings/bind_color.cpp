// Python face of core/color: spectra, CIE colorimetry, RGB <-> spectrum, optical constants and
// Sun's composite model. The names are a contract (docs/SPECTRAL.md "Python API"); arrays come
// in as anything numpy can convert to float64 and go out as new float64 (complex128) arrays.
// Bad arguments raise ValueError with the core's message.
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "bindings.h"
#include "color/blackbody.h"
#include "color/colorimetry.h"
#include "color/composite_basis.h"
#include "color/csv.h"
#include "color/daylight.h"
#include "color/illuminant.h"
#include "color/optical_constants.h"
#include "color/reference_reflectances.h"
#include "color/spectrum_composite.h"
#include "color/spectrum_sampled.h"
#include "color/spectrum_tabulated.h"
#include "color/spike_detection.h"
#include "color/upsampling.h"
#include "color/upsampling_jakob_hanika.h"
#include "color/upsampling_sun.h"

namespace py = pybind11;

namespace morpho::bindings {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
// Array arguments default to None, never to Array(): a default is made when the module is
// imported, and an array would import numpy into every process that imports morpho_core
// (a farm tile does not need it: numpy_arrays.h).

[[noreturn]] void value_error(const std::string& message) { throw py::value_error(message); }

std::vector<double> to_vector(const Array& a) { return std::vector<double>(a.data(), a.data() + a.size()); }

Observer observer_arg(const std::string& name) { return about("observer", [&] { return observer_from_name(name); }); }

// Every value of an array argument finite, or a ValueError naming the argument.
const Array& finite(const Array& a, const char* name) {
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a.data()[i])) value_error(std::string(name) + " must be finite (non-finite entry " + std::to_string(i) + ": " + std::to_string(a.data()[i]) + ")");
  }
  return a;
}

// A new float64 array shaped like `shape_of` (wavelengths, in nm), filled by f(i) for each flat index.
template <class F>
py::array_t<double> map_array(const Array& shape_of, F&& f) {
  finite(shape_of, "wavelengths_nm");
  py::array_t<double> out(std::vector<py::ssize_t>(shape_of.shape(), shape_of.shape() + shape_of.ndim()));
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < shape_of.size(); ++i) o[i] = f(shape_of.data()[i]);
  return out;
}

py::array_t<double> vec3_array(Vec3 v) {
  py::array_t<double> out(3);
  out.mutable_at(0) = v.x;
  out.mutable_at(1) = v.y;
  out.mutable_at(2) = v.z;
  return out;
}

py::array_t<float> float_array(const float* values, size_t count) {
  py::array_t<float> out(static_cast<py::ssize_t>(count));
  std::copy(values, values + count, out.mutable_data());
  return out;
}

// (wavelengths, values) -> 1 nm DenseSpectrum by linear interpolation, 0 outside the given range.
DenseSpectrum dense_from_arrays(const Array& wavelengths_nm, const Array& values, const char* what, const char* values_name = "values") {
  if (wavelengths_nm.ndim() != 1 || values.ndim() != 1)
    value_error(std::string(what) + ": wavelengths_nm and " + values_name + " must be 1-D arrays");
  if (wavelengths_nm.size() != values.size())
    value_error(std::string(what) + ": wavelengths_nm has " + std::to_string(wavelengths_nm.size()) + " entries but " +
                values_name + " has " + std::to_string(values.size()));
  finite(wavelengths_nm, (std::string(what) + ": wavelengths_nm").c_str());
  finite(values, (std::string(what) + ": " + values_name).c_str());
  try {
    return DenseSpectrum(TabulatedSpectrum(to_vector(wavelengths_nm), to_vector(values)));
  } catch (const InputError& e) {
    value_error(std::string(what) + ": wavelengths_nm and " + values_name + ": " + e.what());
  }
}

// float32 vector of the expected size for a CompositeBasis.
std::vector<float> basis_vector(const Array& a, int size, const char* name) {
  if (a.ndim() != 1 || a.size() != size)
    value_error(std::string(name) + " must be a 1-D array of " + std::to_string(size) + " coefficients");
  return std::vector<float>(a.data(), a.data() + a.size());
}

// Applies a 3x3 matrix to the last axis of a (..., 3) array.
py::array_t<double> apply_matrix(const Array& v, const double m[3][3], const char* name) {
  if (v.ndim() < 1 || v.shape(v.ndim() - 1) != 3) value_error(std::string(name) + " must have shape (..., 3)");
  py::array_t<double> out(std::vector<py::ssize_t>(v.shape(), v.shape() + v.ndim()));
  const double* in = v.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < v.size(); i += 3)
    for (int r = 0; r < 3; ++r) o[i + r] = m[r][0] * in[i] + m[r][1] * in[i + 1] + m[r][2] * in[i + 2];
  return out;
}

Rgb rgb_from(const double* p) { return {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])}; }

// One upsampled spectrum at arbitrary wavelengths. Jakob-Hanika is evaluated analytically (its
// sigmoid is defined everywhere; illuminants times the D65 table / Y_D65); Sun's spectrum is
// interpolated from its 1 nm form.
std::vector<double> upsample(Rgb rgb, const Array& wavelengths_nm, UpsamplingMethod method, SpectrumKind kind) {
  std::vector<double> out(wavelengths_nm.size());
  const double* w = wavelengths_nm.data();
  if (method == UpsamplingMethod::JakobHanika) {
    if (kind == SpectrumKind::Reflectance) {
      const SigmoidPolynomial c = jakob_hanika_coefficients_refined(rgb);
      for (size_t i = 0; i < out.size(); ++i) out[i] = c(static_cast<float>(w[i]));
    } else {
      const RgbIlluminantSpectrum s = jakob_hanika_illuminant(rgb);
      const double inv_y = 1.0 / d65_luminance();
      for (size_t i = 0; i < out.size(); ++i)
        out[i] = s.scale * s.shape(static_cast<float>(w[i])) * illuminant_value("D65", w[i]) * inv_y;
    }
    return out;
  }
  const DenseSpectrum s = spectrum_from_linear_srgb(rgb, method, kind);
  for (size_t i = 0; i < out.size(); ++i) out[i] = s(static_cast<float>(w[i]));
  return out;
}

SpikeDetectionOptions spike_options(float window, float max_width, float min_peak, float contrast, int nodes) {
  SpikeDetectionOptions o;
  o.baseline_window_nm = window;
  o.max_width_nm = max_width;
  o.min_peak_fraction = min_peak;
  o.min_contrast = contrast;
  o.nodes_per_spike = nodes;
  return o;
}

py::array_t<double> spikes_array(std::span<const Spike> spikes) {
  py::array_t<double> out({static_cast<py::ssize_t>(spikes.size()), py::ssize_t{2}});
  for (size_t k = 0; k < spikes.size(); ++k) {
    out.mutable_at(k, 0) = spikes[k].wavelength_nm;
    out.mutable_at(k, 1) = spikes[k].height;
  }
  return out;
}

// `n_name`: the argument that gives the bin count ("n", or "values" through its length).
SpectralGrid grid_of(float lambda_min, float lambda_max, int n, const char* n_name = "n") {
  if (n < 1 || n > kMaxSpectralSamples) {
    value_error(std::string(n_name) + ": must be within 1 to " + std::to_string(kMaxSpectralSamples) + " bins (got " +
                std::to_string(n) + ")");
  }
  SpectralGrid g{lambda_min, lambda_max, n};
  about("lambda_min, lambda_max", [&] { g.validate(); return 0; });
  return g;
}

SampledSpectrum sampled_from_array(const Array& values, const SpectralGrid& grid) {
  if (values.ndim() != 1 || values.size() != grid.n)
    value_error("values must be a 1-D array of " + std::to_string(grid.n) + " bin values");
  SampledSpectrum s = SampledSpectrum::uninitialized(grid.n);
  for (int i = 0; i < grid.n; ++i) s[i] = static_cast<float>(values.data()[i]);
  return s;
}

py::array_t<double> sampled_array(const SampledSpectrum& s) {
  py::array_t<double> out(s.size());
  for (int i = 0; i < s.size(); ++i) out.mutable_at(i) = s[i];
  return out;
}

py::tuple csv_tuple(const CsvTable& t) {
  py::array_t<double> rows({static_cast<py::ssize_t>(t.rows.size()), static_cast<py::ssize_t>(t.columns.size())});
  for (size_t i = 0; i < t.rows.size(); ++i)
    for (size_t j = 0; j < t.columns.size(); ++j) rows.mutable_at(i, j) = t.rows[i][j];
  return py::make_tuple(t.columns, rows);
}

void bind_spectra_and_colorimetry(py::module_& m) {
  m.def("illuminant_names", [] { return std::vector<std::string>(illuminant_names().begin(), illuminant_names().end()); });
  m.def(
      "illuminant",
      [](const std::string& name, const Array& wavelengths_nm) {
        about("name", [&] { return illuminant_value(name, 560.0); });  // validates the name once
        return map_array(wavelengths_nm, [&](double nm) { return illuminant_value(name, nm); });
      },
      py::arg("name"), py::arg("wavelengths_nm"),
      "CIE illuminant (D65, D50, A, E, F1..F12) at the given wavelengths: table values (D65 = 100 at "
      "560 nm), linear interpolation between rows, 0 outside the table; E is 100 everywhere.");
  m.def(
      "blackbody",
      [](double temperature_K, const Array& wavelengths_nm) {
        about("temperature_K", [&] { return blackbody_radiance(temperature_K, 560.0); });
        return about("wavelengths_nm", [&] {
          return map_array(wavelengths_nm, [&](double nm) { return blackbody_radiance(temperature_K, nm); });
        });
      },
      py::arg("temperature_K"), py::arg("wavelengths_nm"), "Planck spectral radiance in W sr^-1 m^-2 nm^-1.");
  m.def(
      "daylight",
      [](double cct_K, const Array& wavelengths_nm) {
        const DenseSpectrum d = about("cct_K", [&] { return daylight_spectrum(cct_K); });
        return map_array(wavelengths_nm, [&](double nm) { return d(static_cast<float>(nm)); });
      },
      py::arg("cct_K"), py::arg("wavelengths_nm"),
      "CIE daylight of a correlated colour temperature (4000-25000 K) from S0, S1, S2; 100 at 560 nm.");
  m.def(
      "cmf",
      [](const Array& wavelengths_nm, const std::string& observer) {
        const ColorMatchingFunctions& c = color_matching_functions(observer_arg(observer));
        py::array_t<double> out({wavelengths_nm.size(), py::ssize_t{3}});
        for (py::ssize_t i = 0; i < wavelengths_nm.size(); ++i)
          for (int k = 0; k < 3; ++k) out.mutable_at(i, k) = c[k](static_cast<float>(wavelengths_nm.data()[i]));
        return out;
      },
      py::arg("wavelengths_nm"), py::arg("observer") = "1931_2",
      "CIE colour-matching functions (N, 3) at the given wavelengths; observer '1931_2' or '1964_10'.");
  m.def(
      "xyz_from_reflectance",
      [](const Array& wavelengths_nm, const Array& reflectance, const std::string& illuminant,
         const std::string& observer) {
        const DenseSpectrum r = dense_from_arrays(wavelengths_nm, reflectance, "xyz_from_reflectance", "reflectance");
        const DenseSpectrum light = about("illuminant", [&] { return illuminant_spectrum(illuminant); });
        return vec3_array(xyz_from_reflectance(r, light, observer_arg(observer)));
      },
      py::arg("wavelengths_nm"), py::arg("reflectance"), py::arg("illuminant") = "D65", py::arg("observer") = "1931_2",
      "XYZ of a reflectance under an illuminant, perfect reflector Y = 1; inputs interpolated onto the "
      "1 nm grid over 360-830 nm (0 outside the given range).");
  m.def(
      "xyz_from_emission",
      [](const Array& wavelengths_nm, const Array& spd, const std::string& observer) {
        return vec3_array(xyz_from_emission(dense_from_arrays(wavelengths_nm, spd, "xyz_from_emission", "spd"),
                                            observer_arg(observer)));
      },
      py::arg("wavelengths_nm"), py::arg("spd"), py::arg("observer") = "1931_2",
      "XYZ = sum spd(l) cmf(l) * 1 nm over 360-830 nm (no normalisation).");
  m.def(
      "linear_srgb_from_xyz", [](const Array& xyz) { return apply_matrix(xyz, kLinearSrgbFromXyz, "xyz"); },
      py::arg("xyz"), "Linear sRGB (Rec.709 primaries, D65 white, no transfer curve) of (..., 3) XYZ.");
  m.def(
      "xyz_from_linear_srgb", [](const Array& rgb) { return apply_matrix(rgb, kXyzFromLinearSrgb, "rgb"); },
      py::arg("rgb"), "XYZ of (..., 3) linear sRGB.");
  m.def(
      "reflectance_names",
      [] { return std::vector<std::string>(reference_reflectance_names().begin(), reference_reflectance_names().end()); });
  m.def(
      "reflectance",
      [](const std::string& name, const Array& wavelengths_nm) {
        const DenseSpectrum r = about("name", [&] { return reference_reflectance(name); });
        return map_array(wavelengths_nm, [&](double nm) { return r(static_cast<float>(nm)); });
      },
      py::arg("name"), py::arg("wavelengths_nm"),
      "Measured reflectance: 'TCS01'..'TCS14' (CIE 13.3) or 'CC01'..'CC24' (ColorChecker, Ohta 1997).");
  m.def("nk_names", [] { return std::vector<std::string>(optical_constant_names().begin(), optical_constant_names().end()); });
  m.def(
      "nk",
      [](const std::string& name, const Array& wavelengths_nm) {
        const OpticalConstantTable& t = about("name", [&]() -> const OpticalConstantTable& { return optical_constant_table(name); });
        finite(wavelengths_nm, "wavelengths_nm");
        py::array_t<std::complex<double>> out(std::vector<py::ssize_t>(wavelengths_nm.shape(), wavelengths_nm.shape() + wavelengths_nm.ndim()));
        about("wavelengths_nm", [&] {
          for (py::ssize_t i = 0; i < wavelengths_nm.size(); ++i) out.mutable_data()[i] = t.at(wavelengths_nm.data()[i]);
          return 0;
        });
        return out;
      },
      py::arg("name"), py::arg("wavelengths_nm"),
      "Complex refractive index n + i k (k >= 0 absorbs), linear interpolation of the table; ValueError "
      "outside its range. TiO2 = ALD film (Siefke 2016), MgF2 = ordinary ray (Dodge 1984).");
  m.def(
      "parse_csv",
      [](const std::string& text, const std::string& name) { return csv_tuple(parse_csv(text, name)); },
      py::arg("text"), py::arg("name") = "<string>",
      "Parses spectral CSV text ('#' comments, one header, numeric rows with increasing first column) "
      "into (columns, rows); errors read 'name:line: reason'.");
  m.def(
      "read_csv",
      [](const std::string& path) { return csv_tuple(read_csv_file(path)); },
      py::arg("path"), "Reads a spectral CSV file; see parse_csv.");
}

void bind_sampled(py::module_& m) {
  m.def(
      "spectral_grid_centers",
      [](float lambda_min, float lambda_max, int n) {
        const SpectralGrid g = grid_of(lambda_min, lambda_max, n);
        py::array_t<double> out(n);
        for (int i = 0; i < n; ++i) out.mutable_at(i) = g.center_nm(i);
        return out;
      },
      py::arg("lambda_min") = 380.0f, py::arg("lambda_max") = 780.0f, py::arg("n") = 32,
      "Bin centres min + (i + 0.5) (max - min) / n of the render-time sampled spectrum.");
  m.def(
      "sampled_from_spectrum",
      [](const Array& wavelengths_nm, const Array& values, float lambda_min, float lambda_max, int n,
         const std::string& mode) {
        const SpectralGrid g = grid_of(lambda_min, lambda_max, n);
        const DenseSpectrum d = dense_from_arrays(wavelengths_nm, values, "sampled_from_spectrum");
        if (mode == "box") return sampled_array(sampled_from_dense_box(d, g));
        if (mode == "point") return sampled_array(sampled_from_dense_point(d, g));
        value_error("mode must be 'box' (bin averages) or 'point' (values at bin centres), got '" + mode + "'");
      },
      py::arg("wavelengths_nm"), py::arg("values"), py::arg("lambda_min") = 380.0f, py::arg("lambda_max") = 780.0f,
      py::arg("n") = 32, py::arg("mode") = "box", "N-bin sampled spectrum (float32 at render time) as float64.");
  m.def(
      "xyz_weights",
      [](float lambda_min, float lambda_max, int n, const std::string& observer) {
        const SpectralXyzWeights w = xyz_weights(grid_of(lambda_min, lambda_max, n), observer_arg(observer));
        py::array_t<double> out({py::ssize_t{3}, static_cast<py::ssize_t>(n)});
        for (int i = 0; i < n; ++i) {
          out.mutable_at(0, i) = w.x[i];
          out.mutable_at(1, i) = w.y[i];
          out.mutable_at(2, i) = w.z[i];
        }
        return out;
      },
      py::arg("lambda_min") = 380.0f, py::arg("lambda_max") = 780.0f, py::arg("n") = 32, py::arg("observer") = "1931_2",
      "(3, n) per-bin weights w_i = integral over bin i of the CMFs, so XYZ = weights @ values.");
  m.def(
      "xyz_from_sampled",
      [](const Array& values, float lambda_min, float lambda_max, const std::string& observer) {
        const SpectralGrid g = grid_of(lambda_min, lambda_max, static_cast<int>(std::min<py::ssize_t>(values.size(), 1 << 20)), "values");
        return vec3_array(xyz_from_sampled(sampled_from_array(values, g), xyz_weights(g, observer_arg(observer))));
      },
      py::arg("values"), py::arg("lambda_min") = 380.0f, py::arg("lambda_max") = 780.0f, py::arg("observer") = "1931_2");
  m.def(
      "clamp_nonnegative_sampled",
      [](const Array& values) {
        const SpectralGrid g = grid_of(380.0f, 780.0f, static_cast<int>(std::min<py::ssize_t>(values.size(), 1 << 20)), "values");
        SampledSpectrum s = sampled_from_array(values, g);
        const float removed = s.clamp_nonnegative();
        return py::make_tuple(sampled_array(s), removed);
      },
      py::arg("values"), "(clamped values, sum of the removed negative parts).");
}

void bind_upsampling(py::module_& m) {
  m.def(
      "spectrum_from_linear_srgb",
      [](const Array& rgb, const Array& wavelengths_nm, const std::string& method, const std::string& kind) {
        const UpsamplingMethod um = about("method", [&] { return upsampling_method_from_name(method); });
        const SpectrumKind sk = about("kind", [&] { return spectrum_kind_from_name(kind); });
        if (rgb.ndim() < 1 || rgb.shape(rgb.ndim() - 1) != 3) value_error("rgb must have shape (3,) or (..., 3)");
        if (wavelengths_nm.ndim() != 1) value_error("wavelengths_nm must be a 1-D array");
        for (py::ssize_t i = 0; i < rgb.size(); ++i)
          if (!std::isfinite(rgb.data()[i])) value_error("rgb has a non-finite component");
        std::vector<py::ssize_t> shape(rgb.shape(), rgb.shape() + rgb.ndim() - 1);
        shape.push_back(wavelengths_nm.size());
        py::array_t<double> out(shape);
        const py::ssize_t n = wavelengths_nm.size();
        for (py::ssize_t c = 0; c < rgb.size() / 3; ++c) {
          const std::vector<double> s = upsample(rgb_from(rgb.data() + 3 * c), wavelengths_nm, um, sk);
          std::copy(s.begin(), s.end(), out.mutable_data() + c * n);
        }
        return out;
      },
      py::arg("rgb"), py::arg("wavelengths_nm"), py::arg("method") = "jakob_hanika", py::arg("kind") = "reflectance",
      "Spectrum of a linear sRGB colour (shape (3,) or (..., 3)); method 'jakob_hanika' or 'sun'; kind "
      "'reflectance' (rgb clamped to [0, 1], values in [0, 1]) or 'illuminant' (rgb clamped to >= 0, "
      "(1, 1, 1) -> D65 / Y_D65, so xyz_from_emission + linear_srgb_from_xyz give the rgb back).");
  m.def(
      "jakob_hanika_coefficients",
      [](const Array& rgb, bool refined) {
        if (rgb.size() != 3) value_error("rgb must have 3 components");
        finite(rgb, "rgb");
        const Rgb c = rgb_from(rgb.data());
        const SigmoidPolynomial p = refined ? jakob_hanika_coefficients_refined(c) : jakob_hanika_coefficients(c);
        return py::make_tuple(p.c0, p.c1, p.c2);
      },
      py::arg("rgb"), py::arg("refined") = false,
      "(c0, c1, c2) of s(c0 u^2 + c1 u + c2), u = (l - 595) / 235: table lookup, or refined to exact.");
  m.def(
      "sun_clamped_energy",
      [](const Array& rgb, const std::string& kind) {
        if (rgb.size() != 3) value_error("rgb must have 3 components");
        finite(rgb, "rgb");
        const Rgb c = rgb_from(rgb.data());
        return about("kind", [&] { return spectrum_kind_from_name(kind); }) == SpectrumKind::Reflectance ? sun_reflectance_from_linear_srgb(c).clamped
                                                                          : sun_illuminant_from_linear_srgb(c).clamped;
      },
      py::arg("rgb"), py::arg("kind") = "reflectance",
      "Sum over 1 nm samples of what Sun's method had to clamp (0: the colour is reproduced exactly).");
}

void bind_composite(py::module_& m) {
  const auto options_doc =
      "Spike options: baseline_window_nm, max_spike_width_nm, min_peak_fraction, min_contrast, "
      "nodes_per_spike (1 or 2); see docs/SPECTRAL.md.";
  m.def(
      "detect_spikes",
      [](const Array& wavelengths_nm, const Array& spd, int lambda_min, int lambda_max, float window, float width,
         float peak, float contrast, int nodes) {
        const DenseSpectrum d = dense_from_arrays(wavelengths_nm, spd, "detect_spikes", "spd");
        const std::vector<float> w = about("lambda_min, lambda_max, baseline_window_nm, max_spike_width_nm, min_peak_fraction, min_contrast, nodes_per_spike", [&] {
          return detect_spikes(d, spike_options(window, width, peak, contrast, nodes), lambda_min, lambda_max);
        });
        return float_array(w.data(), w.size());
      },
      py::arg("wavelengths_nm"), py::arg("spd"), py::arg("lambda_min") = 380, py::arg("lambda_max") = 780,
      py::arg("baseline_window_nm") = 24.0f, py::arg("max_spike_width_nm") = 40.0f, py::arg("min_peak_fraction") = 0.02f,
      py::arg("min_contrast") = 0.5f, py::arg("nodes_per_spike") = 2, options_doc);

  py::class_<CompositeSpectrum>(m, "CompositeSpectrum",
                                "Sun's composite spectrum: cosine-series background (M coefficients over "
                                "[lambda_min, lambda_max]) plus spikes (wavelength_nm, height = integrated power).")
      .def(py::init([](const Array& background, const std::optional<Array>& given_spikes, float lambda_min, float lambda_max) {
             const Array spikes = given_spikes ? *given_spikes : Array();
             if (background.ndim() != 1) value_error("background must be a 1-D array of coefficients");
             if (spikes.size() > 0 && (spikes.ndim() != 2 || spikes.shape(1) != 2))
               value_error("spikes must have shape (K, 2): wavelength_nm, height");
             finite(background, "background");
             finite(spikes, "spikes");
             std::vector<Spike> s;
             for (py::ssize_t k = 0; k < (spikes.size() > 0 ? spikes.shape(0) : 0); ++k)
               s.push_back({static_cast<float>(spikes.at(k, 0)), static_cast<float>(spikes.at(k, 1))});
             return about("background, spikes, lambda_min, lambda_max", [&] {
               return CompositeSpectrum(std::vector<float>(background.data(), background.data() + background.size()),
                                        std::move(s), lambda_min, lambda_max);
             });
           }),
           py::arg("background"), py::arg("spikes") = py::none(), py::arg("lambda_min") = 380.0f,
           py::arg("lambda_max") = 780.0f)
      .def_static(
          "fit",
          [](const Array& wavelengths_nm, const Array& values, int num_background, float lambda_min, float lambda_max,
             bool spikes, bool preserve_xyz, const std::string& observer, float window, float width, float peak,
             float contrast, int nodes) {
            CompositeFitOptions o;
            o.num_background = num_background;
            o.lambda_min_nm = lambda_min;
            o.lambda_max_nm = lambda_max;
            o.detect_spikes = spikes;
            o.preserve_xyz = preserve_xyz;
            o.observer = observer_arg(observer);
            o.spikes = spike_options(window, width, peak, contrast, nodes);
            const DenseSpectrum d = dense_from_arrays(wavelengths_nm, values, "CompositeSpectrum.fit");
            return about("num_background, lambda_min, lambda_max, baseline_window_nm, max_spike_width_nm, min_peak_fraction, min_contrast, nodes_per_spike", [&] { return CompositeSpectrum::fit(d, o); });
          },
          py::arg("wavelengths_nm"), py::arg("values"), py::arg("num_background") = 16, py::arg("lambda_min") = 380.0f,
          py::arg("lambda_max") = 780.0f, py::arg("detect_spikes") = true, py::arg("preserve_xyz") = true,
          py::arg("observer") = "1931_2", py::arg("baseline_window_nm") = 24.0f, py::arg("max_spike_width_nm") = 40.0f,
          py::arg("min_peak_fraction") = 0.02f, py::arg("min_contrast") = 0.5f, py::arg("nodes_per_spike") = 2,
          "Fits a spectrum: spike detection (unless detect_spikes=False: Fourier only), projection of the "
          "background, and with preserve_xyz the smallest background change that keeps the input's XYZ.")
      .def_property_readonly("background", [](const CompositeSpectrum& c) { return float_array(c.background().data(), c.background().size()); })
      .def_property_readonly("spikes", [](const CompositeSpectrum& c) { return spikes_array(c.spikes()); })
      .def_property_readonly("num_background", &CompositeSpectrum::num_background)
      .def_property_readonly("lambda_min", [](const CompositeSpectrum& c) { return c.domain().lambda_min_nm; })
      .def_property_readonly("lambda_max", [](const CompositeSpectrum& c) { return c.domain().lambda_max_nm; })
      .def(
          "background_value",
          [](const CompositeSpectrum& c, const Array& w) {
            return map_array(w, [&](double nm) { return c.background_value(static_cast<float>(nm)); });
          },
          py::arg("wavelengths_nm"), "The smooth background B(l) (spikes are deltas, not values).")
      .def(
          "evaluate",
          [](const CompositeSpectrum& c, const Array& w) {
            const DenseSpectrum d = c.to_dense();
            return map_array(w, [&](double nm) { return d(static_cast<float>(nm)); });
          },
          py::arg("wavelengths_nm"),
          "Back to a spectrum: the 1 nm form (B plus each spike split between its two neighbouring nm), "
          "linearly interpolated; its xyz_from_emission equals xyz().")
      .def("min_background_value", &CompositeSpectrum::min_background_value)
      .def(
          "to_sampled",
          [](const CompositeSpectrum& c, float lo, float hi, int n) { return sampled_array(c.to_sampled(grid_of(lo, hi, n))); },
          py::arg("lambda_min") = 380.0f, py::arg("lambda_max") = 780.0f, py::arg("n") = 32)
      .def(
          "xyz", [](const CompositeSpectrum& c, const std::string& o) { return vec3_array(c.xyz(observer_arg(o))); },
          py::arg("observer") = "1931_2", "XYZ by precomputed weights (background) plus spikes x cmf.")
      .def(py::self + py::self)
      .def(py::self * float())
      .def(float() * py::self)
      .def("multiply", py::overload_cast<const CompositeSpectrum&, int>(&CompositeSpectrum::multiply, py::const_),
           py::arg("other"), py::arg("num_background") = 0,
           "Product (light x reflectance); background truncated to max(M1, M2) terms unless num_background is given.")
      .def(
          "multiply_function",
          [](const CompositeSpectrum& c, const Array& w, const Array& v) {
            return c.multiply(dense_from_arrays(w, v, "multiply_function"));
          },
          py::arg("wavelengths_nm"), py::arg("values"), "Product with a tabulated function (spikes see exact values).")
      .def(
          "multiply_sampled",
          [](const CompositeSpectrum& c, const Array& values, float lo, float hi) {
            const SpectralGrid g = grid_of(lo, hi, static_cast<int>(std::min<py::ssize_t>(values.size(), 1 << 20)), "values");
            return c.multiply(sampled_from_array(values, g), g);
          },
          py::arg("values"), py::arg("lambda_min") = 380.0f, py::arg("lambda_max") = 780.0f,
          "Product with an N-bin sampled spectrum (piecewise linear through the bin centres).")
      .def("clamp_nonnegative", &CompositeSpectrum::clamp_nonnegative,
           "Makes the spectrum non-negative in place; returns the energy added (value * nm).");

  py::class_<CompositeBasis>(m, "CompositeBasis",
                             "Fixed composite basis for rendering: spectra are float vectors [background M | spikes K].")
      .def(py::init([](int m_count, const std::optional<Array>& given_spikes, float lo, float hi, int q) {
             const Array spikes = given_spikes ? *given_spikes : Array();
             finite(spikes, "spike_wavelengths_nm");
             return about("num_background, spike_wavelengths_nm, lambda_min, lambda_max, num_projection_nodes", [&] {
               return CompositeBasis(m_count, std::vector<float>(spikes.data(), spikes.data() + spikes.size()), lo, hi, q);
             });
           }),
           py::arg("num_background"), py::arg("spike_wavelengths_nm") = py::none(), py::arg("lambda_min") = 380.0f,
           py::arg("lambda_max") = 780.0f, py::arg("num_projection_nodes") = 0)
      .def_property_readonly("size", &CompositeBasis::size)
      .def_property_readonly("num_background", &CompositeBasis::num_background)
      .def_property_readonly("num_spikes", &CompositeBasis::num_spikes)
      .def_property_readonly("evaluation_wavelengths", [](const CompositeBasis& b) {
        return float_array(b.evaluation_wavelengths().data(), b.evaluation_wavelengths().size());
      })
      .def(
          "coefficients_from_values",
          [](const CompositeBasis& b, const Array& values) {
            const std::vector<float> v = basis_vector(values, static_cast<int>(b.evaluation_wavelengths().size()), "values");
            std::vector<float> c(b.size());
            b.coefficients_from_values(v.data(), c.data());
            return float_array(c.data(), c.size());
          },
          py::arg("values"), "Smooth function (reflectance) from its values at evaluation_wavelengths.")
      .def(
          "coefficients_from_function",
          [](const CompositeBasis& b, const Array& w, const Array& v) {
            std::vector<float> c(b.size());
            b.coefficients_from_function(dense_from_arrays(w, v, "coefficients_from_function"), c.data());
            return float_array(c.data(), c.size());
          },
          py::arg("wavelengths_nm"), py::arg("values"))
      .def(
          "coefficients_from_emission",
          [](const CompositeBasis& b, const Array& w, const Array& v) {
            std::vector<float> c(b.size());
            b.coefficients_from_emission(dense_from_arrays(w, v, "coefficients_from_emission", "spd"), c.data());
            return float_array(c.data(), c.size());
          },
          py::arg("wavelengths_nm"), py::arg("spd"), "Light: spikes as integrated heights, XYZ kept exact.")
      .def(
          "multiply",
          [](const CompositeBasis& b, const Array& radiance, const Array& reflectance) {
            const std::vector<float> r = basis_vector(radiance, b.size(), "radiance");
            const std::vector<float> f = basis_vector(reflectance, b.size(), "reflectance");
            std::vector<float> out(b.size());
            b.multiply(r.data(), f.data(), out.data());
            return float_array(out.data(), out.size());
          },
          py::arg("radiance"), py::arg("reflectance"))
      .def(
          "xyz",
          [](const CompositeBasis& b, const Array& radiance) {
            return vec3_array(b.xyz(basis_vector(radiance, b.size(), "radiance").data()));
          },
          py::arg("radiance"))
      .def(
          "clamp_nonnegative",
          [](const CompositeBasis& b, const Array& coeffs) {
            std::vector<float> c = basis_vector(coeffs, b.size(), "coeffs");
            const float added = b.clamp_nonnegative(c.data());
            return py::make_tuple(float_array(c.data(), c.size()), added);
          },
          py::arg("coeffs"), "(clamped coefficients, energy added).")
      .def(
          "background_value",
          [](const CompositeBasis& b, const Array& coeffs, const Array& w) {
            const std::vector<float> c = basis_vector(coeffs, b.size(), "coeffs");
            return map_array(w, [&](double nm) { return b.background_value(c.data(), static_cast<float>(nm)); });
          },
          py::arg("coeffs"), py::arg("wavelengths_nm"));
}

}  // namespace

void bind_color(py::module_& m) {
  bind_spectra_and_colorimetry(m);
  bind_sampled(m);
  bind_upsampling(m);
  bind_composite(m);
}

}  // namespace morpho::bindings
