#include "spectrum_desc.h"

#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "base/limits.h"
#include "color/blackbody.h"
#include "color/csv.h"
#include "color/daylight.h"
#include "color/illuminant.h"
#include "color/reference_reflectances.h"
#include "color/spectrum_tabulated.h"
#include "color/upsampling.h"
#include "optics/thin_film_presets.h"
#include "scene_desc.h"

namespace morpho::bindings {
namespace {

// A list of at most limits::kMaxTableEntries finite numbers.
std::vector<double> number_list(const DictReader& d, const char* key, double max_abs) {
  if (!d.has(key)) d.fail(key, "is required (a list of numbers)");
  const std::vector<py::object> items = d.get_list(key, size_t(limits::kMaxTableEntries));
  std::vector<double> out;
  out.reserve(items.size());
  for (const py::object& item : items) {
    if (!is_real_number(item)) d.fail(key, "must be a list of numbers (found " + value_text(item) + ")");
    double v = 0.0;
    try {
      v = py::cast<double>(item);
    } catch (const py::cast_error&) {
      d.fail(key, "must be a list of numbers (found " + value_text(item) + ")");
    }
    if (!(std::abs(v) <= max_abs)) d.fail(key, "values must be finite and within " + range_text(-max_abs, max_abs) + " (found " + number_text(v) + ")");
    out.push_back(v);
  }
  return out;
}

// Guards against descriptions that nest without end: depth, parts in all, and the chain of dicts
// being read (a description that contains itself).
struct SpectrumWalk {
  int parts = 0;
  std::vector<PyObject*> chain;
};

DenseSpectrum spectrum_of_kind(const DictReader& d, const std::string& kind, const std::string& what, SpectrumWalk& walk);

// The description's name without its " 'parts' i" path.
std::string walk_root(const std::string& what) {
  return what.substr(0, std::min(what.find(" 'parts' "), what.find(" (nesting level ")));
}

DenseSpectrum read_spectrum(const py::handle& desc, const std::string& what, SpectrumWalk& walk) {
  if (std::find(walk.chain.begin(), walk.chain.end(), desc.ptr()) != walk.chain.end()) {
    throw py::value_error(what + ": the spectrum contains itself (a 'sum' whose 'parts' lead back to it)");
  }
  if (int(walk.chain.size()) >= limits::kMaxSpectrumNesting) {
    throw py::value_error(what + ": 'parts' nest more than " + std::to_string(limits::kMaxSpectrumNesting) + " 'sum' spectra deep");
  }
  if (++walk.parts > limits::kMaxSpectrumParts) {
    throw py::value_error(what + ": 'parts' has more than " + std::to_string(limits::kMaxSpectrumParts) + " spectra in all");
  }
  const DictReader d(desc, what);
  walk.chain.push_back(desc.ptr());
  if (!d.has("kind")) d.fail("kind", "is required (illuminant, blackbody, daylight, tabulated, csv, rgb, reference, gaussian, constant or sum)");
  const std::string kind = d.get_string("kind", "");
  const DenseSpectrum s = spectrum_of_kind(d, kind, what, walk);
  walk.chain.pop_back();
  d.reject_unknown();
  for (int i = 0; i < DenseSpectrum::size(); ++i) {
    if (!(std::abs(s[i]) <= limits::kMaxSpectrumValue)) {
      d.fail("kind", "'" + kind + "' gives values that are not finite or exceed " + number_text(limits::kMaxSpectrumValue) +
                         " (at " + std::to_string(int(DenseSpectrum::kMinWavelengthNm) + i) + " nm: " + number_text(s[i]) + ")");
    }
  }
  return s;
}

DenseSpectrum spectrum_of_kind(const DictReader& d, const std::string& kind, const std::string& what, SpectrumWalk& walk) {
  if (kind == "illuminant") {
    const std::string name = d.get_string("name", "D65");
    return d.with_key("name", [&] { return illuminant_spectrum(name); });
  }
  if (kind == "blackbody") {
    const float t = d.get_float("temperature", 6500.0f, 1.0f, 1e6f);
    return d.with_key("temperature", [&] { return blackbody_spectrum(t); });
  }
  if (kind == "daylight") {
    const float cct = d.get_float("cct", 6504.0f, 4000.0f, 25000.0f);  // the CIE daylight locus
    return d.with_key("cct", [&] { return daylight_spectrum(cct); });
  }
  if (kind == "reference") {
    const std::string name = d.get_string("name", "");
    return d.with_key("name", [&] { return reference_reflectance(name); });
  }
  if (kind == "constant") return DenseSpectrum(d.get_float("value", 1.0f, -limits::kMaxSpectrumValue, limits::kMaxSpectrumValue));
  if (kind == "tabulated") {
    std::vector<double> wl = number_list(d, "wavelengths_nm", 1e6);
    std::vector<double> values = number_list(d, "values", limits::kMaxSpectrumValue);
    if (wl.size() != values.size()) {
      d.fail("values", "has " + std::to_string(values.size()) + " entries but 'wavelengths_nm' has " + std::to_string(wl.size()));
    }
    return d.with_key("wavelengths_nm", [&] { return DenseSpectrum(TabulatedSpectrum(std::move(wl), std::move(values))); });
  }
  if (kind == "csv") {
    if (!d.has("path")) d.fail("path", "is required (a CSV file)");
    const CsvTable table = d.with_key("path", [&] { return read_csv_file(d.get_string("path", "")); });
    const std::string column = d.get_string("column", table.columns.size() > 1 ? table.columns[1] : "");
    return d.with_key("column", [&] { return DenseSpectrum(TabulatedSpectrum::from_csv(table, column)); });
  }
  if (kind == "rgb") {
    const Rgb rgb = d.get_rgb("rgb", Rgb(1.0f), 0.0f, limits::kMaxEmission);
    const UpsamplingMethod method = d.with_key("method", [&] { return upsampling_method_from_name(d.get_string("method", "jakob_hanika")); });
    const SpectrumKind type = d.with_key("type", [&] { return spectrum_kind_from_name(d.get_string("type", "reflectance")); });
    return d.with_key("rgb", [&] { return spectrum_from_linear_srgb(rgb, method, type); });
  }
  if (kind == "gaussian") {
    const float centre = d.get_float("center_nm", 550.0f, 0.0f, 1e4f);
    const float width = d.get_float("width_nm", 20.0f, 1e-3f, 1e4f);
    const float height = d.get_float("height", 1.0f, -limits::kMaxSpectrumValue, limits::kMaxSpectrumValue);
    return DenseSpectrum::from_function([&](float l) {
      const float x = (l - centre) / width;
      return height * std::exp(-0.5f * x * x);
    });
  }
  if (kind == "sum") {
    if (!d.has("parts")) d.fail("parts", "is required (a list of spectra)");
    const std::vector<py::object> parts = d.get_list("parts", size_t(limits::kMaxSpectrumParts));
    DenseSpectrum total(0.0f);
    // Names the path of the part for the first levels; deeper ones say how deep they are.
    const size_t depth = walk.chain.size();
    const std::string base = depth <= 3 ? what : walk_root(what) + " (nesting level " + std::to_string(depth) + ")";
    for (size_t i = 0; i < parts.size(); ++i) total += read_spectrum(parts[i], base + " 'parts' " + std::to_string(i), walk);
    return total;
  }
  d.fail("kind", "is unknown: '" + kind +
                     "' (expected illuminant, blackbody, daylight, tabulated, csv, rgb, reference, gaussian, constant or sum)");
}

ComplexIndex bounded_index(ComplexIndex n, const std::string& what) {
  validate_refractive_index(n, what);
  if (!(n.real() <= limits::kMaxRefractiveIndex && n.imag() <= limits::kMaxRefractiveIndex)) {
    throw InputError(what + ": refractive index n + ik must have n and k within 0 to " + number_text(limits::kMaxRefractiveIndex) +
                     " (got " + number_text(n.real()) + " + " + number_text(n.imag()) + "i)");
  }
  return n;
}

}  // namespace

DenseSpectrum spectrum_from_desc(const py::handle& desc, const std::string& what) {
  SpectrumWalk walk;
  return read_spectrum(desc, what, walk);
}

RefractiveIndex refractive_index_from_desc(const py::handle& desc, const std::string& what) {
  if (py::isinstance<py::str>(desc)) {
    const std::string name = py::cast<std::string>(desc);
    try {
      return RefractiveIndex::material(name);
    } catch (const InputError& e) {
      throw py::value_error(what + ": " + e.what());
    }
  }
  if (is_real_number(desc) || PyComplex_Check(desc.ptr())) {
    std::complex<double> n;
    try {
      n = py::cast<std::complex<double>>(desc);
    } catch (const py::cast_error&) {
      throw py::value_error(what + ": must be a number, a material name or an n,k table (got " + value_text(desc) + ")");
    }
    try {
      return RefractiveIndex(bounded_index(n, what));
    } catch (const InputError& e) {
      throw py::value_error(e.what());
    }
  }
  if (!py::isinstance<py::dict>(desc)) {
    throw py::value_error(what + ": must be a number, a material name or an n,k table (got " + value_text(desc) + ")");
  }
  const DictReader d(desc, what);
  const std::vector<double> wl = number_list(d, "wavelengths_nm", 1e6);
  const std::vector<double> n = number_list(d, "n", limits::kMaxRefractiveIndex);
  const std::vector<double> k = d.has("k") ? number_list(d, "k", limits::kMaxRefractiveIndex) : std::vector<double>(n.size(), 0.0);
  d.reject_unknown();
  if (wl.size() != n.size() || k.size() != n.size() || wl.empty()) {
    d.fail("n", "and 'k' must have as many entries as 'wavelengths_nm' (at least one)");
  }
  std::vector<ComplexIndex> values;
  for (size_t i = 0; i < n.size(); ++i) values.emplace_back(n[i], k[i]);
  return d.with_key("n", [&] { return RefractiveIndex::tabulated(wl, values, what); });
}

ThinFilm film_from_desc(const DictReader& d) {
  const std::string& what = d.what();
  const float scale = d.get_float("thickness_scale", 1.0f, 0.0f, 1e3f);
  ThinFilm film = [&] {
    if (d.has("preset")) {
      ThinFilmPresetOptions options;
      options.design_wavelength_nm = d.get_float("design_wavelength_nm", 0.0f, 0.0f, 1e4f);
      options.pairs = d.get_int("pairs", 0, 0, limits::kMaxFilmLayers / 2);
      const std::string preset = d.get_string("preset", "");
      return d.with_key("preset", [&] { return thin_film_preset(preset, options); });
    }
    std::vector<FilmLayer> layers;
    const std::vector<py::object> list = d.get_list("layers", size_t(limits::kMaxFilmLayers));
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string lw = what + " 'layers' " + std::to_string(i);
      const DictReader l(list[i], lw);
      const float t = l.get_float("thickness_nm", 0.0f, 0.0f, 1e6f);
      if (!l.has("n")) l.fail("n", "is required (a refractive index)");
      layers.push_back({refractive_index_from_desc(l.get("n"), lw + " 'n'"), t});
      l.reject_unknown();
    }
    if (!d.has("substrate")) d.fail("substrate", "is required (or a 'preset')");
    RefractiveIndex ambient(1.0);
    if (d.has("ambient")) {
      ambient = refractive_index_from_desc(d.get("ambient"), what + " 'ambient'");
      if (ambient.is_constant()) {
        const ComplexIndex a = ambient.constant_value();
        if (a.imag() != 0.0 || a.real() < limits::kMinAmbientIndex) {
          d.fail("ambient", "must be a non-absorbing index within " + range_text(limits::kMinAmbientIndex, limits::kMaxRefractiveIndex) +
                                " (got " + number_text(a.real()) + " + " + number_text(a.imag()) + "i)");
        }
      }
    }
    RefractiveIndex substrate = refractive_index_from_desc(d.get("substrate"), what + " 'substrate'");
    return d.with_key("layers", [&] { return ThinFilm(std::move(layers), std::move(substrate), ambient); });
  }();
  if (scale != 1.0f) {
    std::vector<FilmLayer> layers = film.layers();
    for (FilmLayer& l : layers) {
      l.thickness_nm *= scale;
      if (l.thickness_nm > 1e6) d.fail("thickness_scale", "makes a layer " + number_text(l.thickness_nm) + " nm thick; at most 1e+06 nm");
    }
    film = ThinFilm(std::move(layers), film.substrate(), film.ambient());
  }
  return film;
}

}  // namespace morpho::bindings
