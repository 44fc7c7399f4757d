#include "scene_desc.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "base/limits.h"
#include "color/colorimetry.h"
#include "color/spectrum_sampled.h"
#include "color/upsampling.h"
#include "render/spectral_basis.h"
#include "program_desc.h"
#include "spectrum_desc.h"

namespace morpho::bindings {

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

std::string range_text(double lo, double hi) { return number_text(lo) + " to " + number_text(hi); }

std::string value_text(const py::handle& v) {
  std::string s;
  try {
    s = py::repr(v).cast<std::string>();
  } catch (const std::exception&) {
    s = "<unprintable>";
  }
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_distance) best_distance = d, best = c;
  }
  return best;
}

DictReader::DictReader(const py::handle& obj, std::string what) : what_(std::move(what)) {
  if (!py::isinstance<py::dict>(obj)) throw py::value_error(what_ + ": expected a dict, got " + value_text(obj));
  dict_ = py::reinterpret_borrow<py::dict>(obj);
}

void DictReader::mark(const char* key) const {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
}

void DictReader::allow(std::initializer_list<const char*> keys) const {
  for (const char* k : keys) mark(k);
}

py::handle DictReader::value(const char* key) const {
  mark(key);
  PyObject* v = PyDict_GetItemString(dict_.ptr(), key);  // borrowed; no exception on a miss
  return v == nullptr || v == Py_None ? py::handle() : py::handle(v);
}

bool DictReader::has(const char* key) const { return bool(value(key)); }

py::object DictReader::get(const char* key) const {
  const py::handle v = value(key);
  return v ? py::reinterpret_borrow<py::object>(v) : py::none();
}

void DictReader::fail(const char* key, const std::string& message) const {
  throw py::value_error(what_ + ": '" + key + "' " + message);
}

void DictReader::reject_unknown() const {
  for (const auto& item : dict_) {
    if (!py::isinstance<py::str>(item.first)) {
      throw py::value_error(what_ + ": key " + value_text(item.first) + " is not a string");
    }
    const std::string key = py::reinterpret_borrow<py::str>(item.first).cast<std::string>();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::vector<std::string> sorted = known_;
    std::sort(sorted.begin(), sorted.end());
    const std::string suggestion = closest_name(key, sorted);
    std::string list;
    for (const std::string& k : sorted) list += (list.empty() ? "" : ", ") + k;
    throw py::value_error(what_ + ": unknown key '" + key + "'" +
                          (suggestion.empty() ? std::string() : " (did you mean '" + suggestion + "'?)") +
                          "; known keys: " + list);
  }
}

bool is_real_number(const py::handle& v) {
  return !py::isinstance<py::str>(v) && !py::isinstance<py::bytes>(v) && PyNumber_Check(v.ptr()) &&
         !PyComplex_Check(v.ptr()) && !py::isinstance<py::array>(v);
}

float DictReader::get_float(const char* key, float fallback) const {
  return get_float(key, fallback, -std::numeric_limits<float>::max(), std::numeric_limits<float>::max());
}

float DictReader::get_float(const char* key, float fallback, float lo, float hi) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  double v = 0.0;
  try {
    if (!is_real_number(h)) throw py::cast_error();
    v = py::cast<double>(h);
  } catch (const py::cast_error&) {
    fail(key, "must be a number (got " + value_text(h) + ")");
  } catch (const py::error_already_set&) {
    fail(key, "must be a number (got " + value_text(h) + ")");
  }
  if (!std::isfinite(v) || std::abs(v) > double(std::numeric_limits<float>::max())) {
    fail(key, "must be a finite number (got " + value_text(h) + ")");
  }
  if (v < 0.0 && lo == 0.0f) fail(key, "must not be negative (got " + value_text(h) + ")");
  const float f = float(v);  // compared as float: 0.001 is within [0.001f, ...]
  if (!(f >= lo && f <= hi)) fail(key, "must be within " + range_text(lo, hi) + " (got " + value_text(h) + ")");
  return f;
}

int64_t DictReader::get_int64(const char* key, int64_t fallback, int64_t lo, int64_t hi) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  long long v = 0;
  if (PyFloat_Check(h.ptr()) || !is_real_number(h)) fail(key, "must be an integer (got " + value_text(h) + ")");
  try {
    v = py::cast<long long>(h);
  } catch (const py::cast_error&) {
    fail(key, "must be an integer within " + std::to_string(lo) + " to " + std::to_string(hi) + " (got " + value_text(h) + ")");
  }
  if (v < lo || v > hi) {
    fail(key, "must be within " + std::to_string(lo) + " to " + std::to_string(hi) + " (got " + std::to_string(v) + ")");
  }
  return v;
}

int DictReader::get_int(const char* key, int fallback, int lo, int hi) const {
  return int(get_int64(key, fallback, lo, hi));
}

bool DictReader::get_bool(const char* key, bool fallback) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  if (PyBool_Check(h.ptr())) return h.ptr() == Py_True;
  // numpy.bool_, and the integers 0 and 1 (C-style flags)
  const std::string type = py::str(py::type::of(h).attr("__name__")).cast<std::string>();
  if (type == "bool_" || type == "bool") return PyObject_IsTrue(h.ptr()) == 1;
  if (PyLong_Check(h.ptr())) {
    const long long v = py::cast<long long>(h);
    if (v == 0 || v == 1) return v == 1;
  }
  fail(key, "must be True or False (got " + value_text(h) + ")");
}

std::string DictReader::get_string(const char* key, const std::string& fallback) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  if (!py::isinstance<py::str>(h)) fail(key, "must be a string (got " + value_text(h) + ")");
  std::string s;
  try {
    s = py::cast<std::string>(h);
  } catch (const py::cast_error&) {
    fail(key, "is not valid text (it cannot be encoded as UTF-8)");
  }
  if (s.find('\0') != std::string::npos) fail(key, "contains a NUL character");
  return s;
}

Rgb DictReader::get_rgb(const char* key, Rgb fallback, float lo, float hi) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  if (py::isinstance<py::str>(h) || !py::isinstance<py::sequence>(h)) {
    fail(key, "must be a sequence of 3 numbers (r, g, b), got " + value_text(h));
  }
  const auto seq = py::reinterpret_borrow<py::sequence>(h);
  const size_t n = py::len(seq);
  if (n != 3) fail(key, "must have exactly 3 components (r, g, b), got " + std::to_string(n));
  Rgb c;
  for (int i = 0; i < 3; ++i) {
    const py::object item = seq[size_t(i)];
    double v = 0.0;
    try {
      if (!is_real_number(item)) throw py::cast_error();
      v = py::cast<double>(item);
    } catch (const py::cast_error&) {
      fail(key, "must be a sequence of 3 numbers (r, g, b), got " + value_text(h));
    }
    if (!std::isfinite(v) || std::abs(v) > double(std::numeric_limits<float>::max())) {
      fail(key, "must be finite (got " + value_text(h) + ")");
    }
    if (v < 0.0 && lo >= 0.0f) fail(key, "must not be negative (got " + value_text(h) + ")");
    if (!(v >= lo && v <= hi)) {
      fail(key, "components must be within " + range_text(lo, hi) + (hi == 1.0f ? " (a reflectance)" : "") + " (got " + value_text(h) + ")");
    }
    c[i] = float(v);
  }
  return c;
}

std::vector<py::object> DictReader::get_list(const char* key, size_t max_items) const {
  const py::handle h = value(key);
  std::vector<py::object> out;
  if (!h) return out;
  if (py::isinstance<py::str>(h) || py::isinstance<py::dict>(h) || !py::isinstance<py::sequence>(h)) {
    fail(key, "must be a list (got " + value_text(h) + ")");
  }
  const auto seq = py::reinterpret_borrow<py::sequence>(h);
  const size_t n = py::len(seq);
  if (n > max_items) fail(key, "has " + std::to_string(n) + " entries; at most " + std::to_string(max_items) + " are supported");
  for (size_t i = 0; i < n; ++i) out.push_back(seq[i]);
  return out;
}

std::vector<float> DictReader::get_floats(const char* key, size_t max_items, float lo, float hi) const {
  std::vector<float> out;
  const std::vector<py::object> items = get_list(key, max_items);
  for (size_t i = 0; i < items.size(); ++i) {
    double v = 0.0;
    try {
      if (!is_real_number(items[i])) throw py::cast_error();
      v = py::cast<double>(items[i]);
    } catch (const py::cast_error&) {
      fail(key, "must be a list of numbers (entry " + std::to_string(i) + " is " + value_text(items[i]) + ")");
    }
    if (!(v >= double(lo) && v <= double(hi))) {
      fail(key, "entries must be finite numbers within " + range_text(lo, hi) + " (entry " + std::to_string(i) + " is " +
                    value_text(items[i]) + ")");
    }
    out.push_back(float(v));
  }
  return out;
}

Transform matrix_from_object(const py::handle& obj, const std::string& what, bool require_finite) {
  py::array_t<double, py::array::c_style | py::array::forcecast> m;
  try {
    m = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!m || m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4) {
    PyErr_Clear();
    throw py::value_error(what + ": expected a 4x4 matrix of numbers, got " + value_text(obj));
  }
  Transform t;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double v = m.at(r, c);
      if (require_finite && !(std::abs(v) <= double(limits::kMaxCoordinate))) {
        throw py::value_error(what + ": entries must be finite numbers within " +
                              range_text(-limits::kMaxCoordinate, limits::kMaxCoordinate) + " (row " + std::to_string(r) +
                              ", column " + std::to_string(c) + " is " + number_text(v) + ")");
      }
      // An instance's non-finite matrix is kept (beyond float range: Inf): the scene skips it
      // with a warning.
      t.m[r][c] = std::abs(v) <= double(std::numeric_limits<float>::max()) || std::isnan(v)
                      ? float(v)
                      : (v > 0 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
    }
  }
  return t;
}

Transform transform_from_object(const py::handle& obj, const std::string& what) { return matrix_from_object(obj, what, true); }

Transform DictReader::get_transform(const char* key) const {
  const py::handle h = value(key);
  if (!h) return Transform{};
  const Transform t = matrix_from_object(h, what_ + ": '" + key + "'", true);
  // Blender's matrix_world is affine; an all-zero matrix (or a projective one) is not a placement.
  if (std::abs(t.m[3][0]) > 1e-6f || std::abs(t.m[3][1]) > 1e-6f || std::abs(t.m[3][2]) > 1e-6f || std::abs(t.m[3][3] - 1.0f) > 1e-6f) {
    fail(key, "must be an affine transform: its bottom row must be 0, 0, 0, 1 (got " + number_text(t.m[3][0]) + ", " +
                  number_text(t.m[3][1]) + ", " + number_text(t.m[3][2]) + ", " + number_text(t.m[3][3]) + ")");
  }
  return t;
}

namespace {

FresnelModel fresnel_from_string(const DictReader& d) {
  const std::string f = d.get_string("fresnel", "none");
  if (f == "none") return FresnelModel::None;
  if (f == "schlick") return FresnelModel::Schlick;
  if (f == "dielectric") return FresnelModel::Dielectric;
  if (f == "principled_v1") return FresnelModel::PrincipledV1;
  d.fail("fresnel", "must be 'none', 'schlick', 'dielectric' or 'principled_v1' (got '" + f + "')");
}

float positive_ior(const DictReader& d, float fallback) { return d.get_float("ior", fallback, 1e-5f, 1e3f); }

float roughness_alpha(const DictReader& d, float fallback_roughness) {
  const float roughness = d.get_float("roughness", fallback_roughness, 0.0f, 1.0f);
  return roughness * roughness;  // Blender's roughness -> GGX alpha
}

// The element's colour: RGB "color" (times weight), or a "spectrum" description added to the
// scene's spectra table (the element is then spectral). Reflectances (every element but
// emission) must lie within [0, 1], as RGB and as a spectrum.
// A From RGB spectrum ({"kind": "rgb", ...}) on an element whose colour is bound (inputs
// "color"): the bound colour is its RGB source, upsampled per hit (Tint::per_hit; a Spectrum
// node's linked Color). Reflectances only, by the Jakob–Hanika table.
Tint per_hit_rgb_spectrum(const DictReader& element, const char* spectrum_key, float weight, bool emission) {
  const DictReader s(element.get(spectrum_key), element.what() + " '" + spectrum_key + "'");
  if (emission) {
    element.fail(spectrum_key, "of kind 'rgb' with a bound colour is not supported on an emission: bind the emission's colour "
                               "(spectral mode upsamples it per hit)");
  }
  if (s.get_string("type", "reflectance") != "reflectance") s.fail("type", "must be 'reflectance' when the colour is bound");
  if (s.get_string("method", "jakob_hanika") != "jakob_hanika") {
    s.fail("method", "must be 'jakob_hanika' when the colour is bound (per-hit upsampling uses the Jakob-Hanika table)");
  }
  const Rgb fallback = s.get_rgb("rgb", Rgb(1.0f), 0.0f, 1.0f);  // until the program's value replaces it
  s.allow({"kind"});
  s.reject_unknown();
  return Tint{fallback, -1, weight, PerHitUpsampling::Reflectance};
}

bool is_rgb_spectrum(const DictReader& d, const char* key) {
  const py::object s = d.get(key);
  if (!py::isinstance<py::dict>(s)) return false;
  const py::dict dict = py::reinterpret_borrow<py::dict>(s);
  return dict.contains("kind") && py::isinstance<py::str>(dict["kind"]) && dict["kind"].cast<std::string>() == "rgb";
}

Tint tint_from_dict(const DictReader& d, Scene& scene, bool color_bound, Rgb fallback, float weight, bool emission,
                    const char* spectrum_key = "spectrum") {
  if (d.has(spectrum_key) && color_bound && is_rgb_spectrum(d, spectrum_key)) {
    d.allow({"color"});
    return per_hit_rgb_spectrum(d, spectrum_key, weight, emission);
  }
  if (d.has(spectrum_key)) {
    d.allow({"color"});  // the add-on may keep the colour beside the spectrum
    const DenseSpectrum s = spectrum_from_desc(d.get(spectrum_key), d.what() + " '" + spectrum_key + "'");
    if (s.min_value() < 0.0f) d.fail(spectrum_key, "has negative values");
    if (!emission && s.max_value() > 1.0f) {
      d.fail(spectrum_key, "is a reflectance above 1 (max " + number_text(s.max_value()) + "); reflectances lie within 0 to 1");
    }
    if (emission) {
      // Emission spectra are normalised to luminance 1, like SPD lights: strength sets brightness.
      const float y = xyz_from_emission(s).y;
      if (!(y > 0.0f) || !std::isfinite(y)) d.fail(spectrum_key, "has no visible (finite, non-zero) luminance");
      return Tint{Rgb(1.0f), d.with_key(spectrum_key, [&] { return scene.add_spectrum(s * (1.0f / y)); }), weight};
    }
    return Tint{Rgb(1.0f), d.with_key(spectrum_key, [&] { return scene.add_spectrum(s); }), weight};
  }
  const Rgb c = emission ? d.get_rgb("color", fallback, 0.0f, limits::kMaxEmission) : d.get_rgb("color", fallback, 0.0f, 1.0f);
  return Tint{c, -1, weight};
}

Element element_of_type(const DictReader& d, const std::string& type, Scene& scene, float weight, bool color_bound) {
  if (type == "diffuse") return DiffuseElement{tint_from_dict(d, scene, color_bound, Rgb(0.8f), weight, false)};
  if (type == "principled_diffuse") {
    // The Principled BSDF's Burley diffuse; "roughness" is Blender's (not squared).
    DiffuseElement e{tint_from_dict(d, scene, color_bound, Rgb(0.8f), weight, false), DiffuseModel::PrincipledBurley};
    e.roughness = d.get_float("roughness", 0.5f, 0.0f, 1.0f);
    return e;
  }
  if (type == "sheen") return SheenElement{tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false)};
  if (type == "clearcoat") {
    // The Principled BSDF's clearcoat: weight = 0.25 * Clearcoat, "roughness" = Clearcoat Roughness.
    return ClearcoatElement{tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false), roughness_alpha(d, 0.03f)};
  }
  if (type == "translucent") return TranslucentElement{tint_from_dict(d, scene, color_bound, Rgb(0.8f), weight, false)};
  if (type == "spectral_diffuse") {
    if (!d.has("reflectance")) d.fail("reflectance", "is required (a spectrum)");
    return DiffuseElement{tint_from_dict(d, scene, color_bound, Rgb(0.8f), weight, false, "reflectance")};
  }
  if (type == "glossy") {
    GlossyElement glossy{tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false), fresnel_from_string(d), positive_ior(d, 1.5f),
                         roughness_alpha(d, 0.5f)};
    // The Principled BSDF's anisotropy (its tangent comes per hit: inputs "tangent").
    glossy.anisotropy = d.get_float("anisotropy", 0.0f, 0.0f, 1.0f);
    glossy.rotation = d.get_float("rotation", 0.0f, -1e6f, 1e6f);
    return glossy;
  }
  if (type == "mirror") {
    return MirrorElement{tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false), fresnel_from_string(d), positive_ior(d, 1.5f)};
  }
  if (type == "glass") {
    // Blender's Glass BSDF: roughness 0 (the default) is smooth; rough glass is GGX (alpha = r^2).
    GlassElement glass{tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false), positive_ior(d, 1.45f), -1, roughness_alpha(d, 0.0f)};
    // The Principled BSDF's transmission: its refraction has a roughness of its own (Cycles 3.4).
    if (d.has("refraction_roughness")) {
      const float r = d.get_float("refraction_roughness", 0.0f, 0.0f, 1.0f);
      glass.refraction_alpha = r * r;
    }
    // The Principled BSDF's Specular Tint (0: a white reflection, as the Glass BSDF's).
    glass.specular_tint = d.get_float("specular_tint", 0.0f, 0.0f, 1.0f);
    return glass;
  }
  if (type == "spectral_dielectric") {
    // A dispersive dielectric: n(lambda) per wavelength; RGB modes use n at 550 nm.
    if (!d.has("n")) d.fail("n", "is required (a refractive index)");
    RefractiveIndex n = refractive_index_from_desc(d.get("n"), d.what() + " 'n'");
    const float ior = d.with_key("n", [&] { return float(n.at(550.0).real()); });
    if (!(ior >= 1e-5f)) d.fail("n", "must have a positive real part at 550 nm (got " + number_text(ior) + ")");
    return GlassElement{tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false), ior, scene.add_dispersion(std::move(n))};
  }
  if (type == "emission") {
    const float strength = d.get_float("strength", 1.0f, 0.0f, limits::kMaxEmission);
    const Tint tint = tint_from_dict(d, scene, color_bound, Rgb(1.0f), strength * weight, true);
    const double radiance = double(strength) * weight * (tint.spectral() ? 1.0 : tint.rgb.max_component());
    if (!(radiance <= limits::kMaxEmission)) {
      d.fail("strength", "x 'weight' x 'color' = " + number_text(radiance) + " exceeds " + number_text(limits::kMaxEmission));
    }
    return EmissionElement{tint};
  }
  if (type == "transparent") return TransparentElement{tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false)};
  if (type == "thin_film" || type == "conductor") {
    if (type == "conductor" && !d.has("n")) d.fail("n", "is required (a refractive index)");
    ThinFilm film = type == "thin_film" ? film_from_desc(d)
                                        : ThinFilm({}, refractive_index_from_desc(d.get("n"), d.what() + " 'n'"));
    Tint tint = tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false);
    if (!tint.spectral_domain() && !(tint.rgb.r == tint.rgb.g && tint.rgb.g == tint.rgb.b)) {
      // A coloured factor on a spectral film must itself be spectral: upsample it once here.
      tint = Tint{Rgb(1.0f), scene.add_spectrum(spectrum_from_linear_srgb(tint.rgb)), tint.scale};
    }
    return FilmElement{.film = scene.add_film(std::move(film)), .alpha = roughness_alpha(d, 0.0f), .tint = tint};
  }
  d.fail("type", "is unknown: '" + type +
                     "' (expected diffuse, principled_diffuse, sheen, clearcoat, translucent, glossy, mirror, glass, emission, transparent, "
                     "thin_film, conductor, spectral_diffuse or spectral_dielectric)");
}

// Reads one element; its per-hit "inputs" (if any) are appended to `bindings`.
Element element_from_dict(const py::handle& obj, Scene& scene, const std::string& material_name, size_t index,
                          std::vector<InputBinding>& bindings) {
  const DictReader d(obj, "material '" + material_name + "' element " + std::to_string(index));
  if (d.has("inputs")) d.with_key("inputs", [&] { bindings_from_dict(d.get("inputs"), uint32_t(index), d.what(), bindings); });
  if (!d.has("type")) d.fail("type", "is required (diffuse, glossy, mirror, glass, emission, thin_film, ...)");
  const std::string type = d.get_string("type", "");
  const float weight = d.get_float("weight", 1.0f, 0.0f, 1e6f);
  bool color_bound = false;
  for (const InputBinding& b : bindings) color_bound |= b.element == index && b.field == BoundField::Color;
  Element e = element_of_type(d, type, scene, weight, color_bound);
  d.reject_unknown();
  return e;
}

}  // namespace

Material material_from_dict(const py::handle& desc, Scene& scene) {
  const DictReader d(desc, "material");
  Material m;
  m.name = d.get_string("name", "Material");
  const DictReader named(desc, "material '" + m.name + "'");
  m.pass_index = named.get_int("pass_index", 0, 0, 32767);  // Blender's Pass Index range
  MaterialProgram inputs;
  size_t i = 0;
  for (const py::object& e : named.get_list("elements", limits::kMaxMaterialElements)) {
    m.elements.push_back(element_from_dict(e, scene, m.name, i++, inputs.bindings));
  }
  // Per-hit inputs: a shader program whose slots drive element fields (docs/ARCHITECTURE.md).
  if (named.has("program")) {
    inputs.program = named.with_key("program", [&] { return program_from_dict(named.get("program"), &scene, "material '" + m.name + "'"); });
    inputs.normal_slot = named.get_int("normal", -1, -1, std::numeric_limits<int>::max());
    attach_material_program(m, std::move(inputs));
  } else if (!inputs.bindings.empty() || named.has("normal")) {
    named.fail("program", "is required when elements have 'inputs' (or the material a 'normal')");
  }
  named.allow({"name"});
  named.reject_unknown();
  return m;
}

LightDesc light_from_dict(const py::handle& desc) {
  const DictReader unnamed(desc, "light");
  const std::string name = unnamed.get_string("name", "");
  const DictReader d(desc, name.empty() ? std::string("light") : "light '" + name + "'");
  d.allow({"name"});
  LightDesc l;
  const std::string type = d.get_string("type", "POINT");
  if (type == "POINT") l.type = LightType::Point;
  else if (type == "SPOT") l.type = LightType::Spot;
  else if (type == "SUN") l.type = LightType::Sun;
  else if (type == "AREA") l.type = LightType::Area;
  else d.fail("type", "must be POINT, SPOT, SUN or AREA (got '" + type + "')");
  l.world_from_light = d.get_transform("matrix");
  l.color = d.get_rgb("color", Rgb(1.0f), 0.0f, limits::kMaxEmission);
  // Blender stores the sun's irradiance in the same `energy` property; accept either name.
  const char* energy_key = d.has("strength") ? "strength" : "energy";
  d.allow({"energy"});
  l.energy = d.get_float(energy_key, d.has("strength") ? 1.0f : 10.0f, 0.0f, limits::kMaxEmission);
  const double radiance = double(l.energy) * l.color.max_component();
  if (!(radiance <= limits::kMaxEmission)) {
    d.fail(energy_key, "x 'color' = " + number_text(radiance) + " exceeds " + number_text(limits::kMaxEmission));
  }
  l.radius = d.get_float("radius", 0.0f, 0.0f, limits::kMaxCoordinate);
  l.angle = d.get_float("angle", 0.0f, 0.0f, float(kPi));
  l.spot_size = d.get_float("spot_size", l.spot_size, 0.0f, float(kPi));
  l.spot_blend = d.get_float("spot_blend", l.spot_blend, 0.0f, 1.0f);
  const std::string shape = d.get_string("shape", "SQUARE");
  if (shape == "SQUARE") l.shape = AreaShape::Square;
  else if (shape == "RECTANGLE") l.shape = AreaShape::Rectangle;
  else if (shape == "DISK") l.shape = AreaShape::Disk;
  else if (shape == "ELLIPSE") l.shape = AreaShape::Ellipse;
  else d.fail("shape", "must be SQUARE, RECTANGLE, DISK or ELLIPSE (got '" + shape + "')");
  l.size = d.get_float("size", 1.0f, 0.0f, limits::kMaxCoordinate);
  l.size_y = d.get_float("size_y", l.size, 0.0f, limits::kMaxCoordinate);
  if (d.has("spectrum")) l.spectrum = spectrum_from_desc(d.get("spectrum"), d.what() + " 'spectrum'");
  l.name = d.get_string("name", "");
  l.visible_camera = d.get_bool("visible_camera", l.visible_camera);
  d.reject_unknown();
  if (l.type != LightType::Point && !(length(l.world_from_light.column(2)) > 0.0f)) {
    d.fail("matrix", "has a zero-length Z axis (scale 0): a " + type + " light needs the direction it points in");
  }
  return l;
}

WorldDesc world_from_dict(const py::handle& desc, Scene& scene) {
  const DictReader d(desc, "world");
  WorldDesc w;
  w.color = d.get_rgb("color", w.color, 0.0f, limits::kMaxEmission);
  w.strength = d.get_float("strength", 1.0f, 0.0f, limits::kMaxEmission);
  const double radiance = double(w.strength) * w.color.max_component();
  if (!(radiance <= limits::kMaxEmission)) {
    d.fail("strength", "x 'color' = " + number_text(radiance) + " exceeds " + number_text(limits::kMaxEmission));
  }
  if (d.has("program")) {
    auto program = d.with_key("program", [&] { return program_from_dict(d.get("program"), &scene, "world"); });
    w.radiance_slot = d.get_int("radiance", -1);
    if (w.radiance_slot < 0 || size_t(w.radiance_slot) + 3 > program->slot_count()) d.fail("radiance", "must be the program's vector slot of the world's radiance");
    w.program = std::move(program);
  }
  if (d.has("spectrum")) w.spectrum = spectrum_from_desc(d.get("spectrum"), "world 'spectrum'");
  d.reject_unknown();
  return w;
}

std::vector<Transform> transforms_from_object(const py::handle& obj, const std::string& what) {
  std::vector<Transform> out;
  if (obj.is_none()) return out;
  if (py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj) || py::isinstance<py::dict>(obj) ||
      !py::isinstance<py::sequence>(obj)) {
    throw py::value_error(what + ": expected a sequence of 4x4 matrices (motion keys), got " + value_text(obj));
  }
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  const size_t n = size_t(py::len(seq));
  if (n == 1 || n > limits::kMaxMotionKeys) {
    throw py::value_error(what + ": needs 2 to " + std::to_string(limits::kMaxMotionKeys) + " motion keys (got " +
                          std::to_string(n) + ")");
  }
  for (size_t i = 0; i < n; ++i) {
    out.push_back(transform_from_object(seq[i], what + " key " + std::to_string(i)));
  }
  return out;
}

namespace {

PanoramaType panorama_type_from_string(const DictReader& d) {
  const std::string t = d.get_string("panorama_type", "FISHEYE_EQUISOLID");  // Cycles' default
  if (t == "EQUIRECTANGULAR") return PanoramaType::Equirectangular;
  if (t == "FISHEYE_EQUIDISTANT") return PanoramaType::FisheyeEquidistant;
  if (t == "FISHEYE_EQUISOLID") return PanoramaType::FisheyeEquisolid;
  if (t == "FISHEYE_LENS_POLYNOMIAL") return PanoramaType::FisheyeLensPolynomial;
  if (t == "MIRRORBALL") return PanoramaType::MirrorBall;
  if (t == "EQUIANGULAR_CUBEMAP_FACE") return PanoramaType::EquiangularCubemapFace;
  d.fail("panorama_type", "must be EQUIRECTANGULAR, FISHEYE_EQUIDISTANT, FISHEYE_EQUISOLID, FISHEYE_LENS_POLYNOMIAL, "
                          "MIRRORBALL or EQUIANGULAR_CUBEMAP_FACE (got '" + t + "')");
}

}  // namespace

CameraDesc camera_from_dict(const py::handle& desc) {
  const DictReader d(desc, "camera");
  CameraDesc c;
  const std::string type = d.get_string("type", "PERSP");
  if (type == "PERSP") c.projection = Projection::Perspective;
  else if (type == "ORTHO") c.projection = Projection::Orthographic;
  else if (type == "PANO") c.projection = Projection::Panoramic;
  else d.fail("type", "must be PERSP, ORTHO or PANO (got '" + type + "')");
  c.world_from_camera = d.get_transform("matrix");
  c.lens_mm = d.get_float("lens", c.lens_mm, 1e-3f, 1e6f);
  c.sensor_width_mm = d.get_float("sensor_width", c.sensor_width_mm, 1e-3f, 1e6f);
  c.sensor_height_mm = d.get_float("sensor_height", c.sensor_height_mm, 1e-3f, 1e6f);
  const std::string fit = d.get_string("sensor_fit", "AUTO");
  if (fit == "AUTO") c.sensor_fit = SensorFit::Auto;
  else if (fit == "HORIZONTAL") c.sensor_fit = SensorFit::Horizontal;
  else if (fit == "VERTICAL") c.sensor_fit = SensorFit::Vertical;
  else d.fail("sensor_fit", "must be AUTO, HORIZONTAL or VERTICAL (got '" + fit + "')");
  c.ortho_scale = d.get_float("ortho_scale", c.ortho_scale, 1e-6f, limits::kMaxCoordinate);
  c.shift_x = d.get_float("shift_x", 0.0f, -1e3f, 1e3f);
  c.shift_y = d.get_float("shift_y", 0.0f, -1e3f, 1e3f);
  c.clip_start = d.get_float("clip_start", c.clip_start, 0.0f, limits::kMaxCoordinate);
  c.clip_end = d.get_float("clip_end", c.clip_end, 0.0f, 1e30f);
  if (!(c.clip_end > c.clip_start)) {
    d.fail("clip_end", "must be greater than 'clip_start' (" + number_text(c.clip_start) + "; got " + number_text(c.clip_end) + ")");
  }
  c.resolution_x = d.get_int("resolution_x", c.resolution_x, 1, limits::kMaxResolution);
  c.resolution_y = d.get_int("resolution_y", c.resolution_y, 1, limits::kMaxResolution);
  c.resolution_percentage = d.get_int("resolution_percentage", 100, 1, limits::kMaxResolutionPercentage);
  c.pixel_aspect_x = d.get_float("pixel_aspect_x", 1.0f, 1e-3f, 1e3f);
  c.pixel_aspect_y = d.get_float("pixel_aspect_y", 1.0f, 1e-3f, 1e3f);

  // Panoramic cameras: Cycles 3.4's camera.data.cycles settings, Blender's names and ranges
  // (angles in radians).
  PanoramaDesc& p = c.panorama;
  p.type = panorama_type_from_string(d);
  p.fisheye_fov = d.get_float("fisheye_fov", p.fisheye_fov, 1e-3f, float(10.0 * kPi));
  p.fisheye_lens_mm = d.get_float("fisheye_lens", p.fisheye_lens_mm, 1e-3f, 1e6f);
  p.latitude_min = d.get_float("latitude_min", p.latitude_min, float(-0.5 * kPi), float(0.5 * kPi));
  p.latitude_max = d.get_float("latitude_max", p.latitude_max, float(-0.5 * kPi), float(0.5 * kPi));
  p.longitude_min = d.get_float("longitude_min", p.longitude_min, float(-2.0 * kPi), float(2.0 * kPi));
  p.longitude_max = d.get_float("longitude_max", p.longitude_max, float(-2.0 * kPi), float(2.0 * kPi));
  static const char* const kPolynomial[5] = {"fisheye_polynomial_k0", "fisheye_polynomial_k1", "fisheye_polynomial_k2",
                                             "fisheye_polynomial_k3", "fisheye_polynomial_k4"};
  // Bounded so that the polynomial stays finite over any sensor within the limits above.
  for (int i = 0; i < 5; ++i) p.polynomial[i] = d.get_float(kPolynomial[i], p.polynomial[i], -1e6f, 1e6f);

  // Depth of field: Blender's camera.data.dof; focus_distance along the view axis (the export
  // measures a focus object there).
  DepthOfField& dof = c.dof;
  dof.enabled = d.get_bool("use_dof", false);
  // Up to 1e30: a focus object may lie beyond the coordinate limit; the focus point is only a direction.
  dof.focus_distance = d.get_float("focus_distance", dof.focus_distance, 1e-6f, 1e30f);
  dof.fstop = d.get_float("aperture_fstop", dof.fstop, 1e-5f, 1e6f);
  dof.blades = d.get_int("aperture_blades", dof.blades, 0, 16);  // Blender's range; below 3: round
  dof.rotation = d.get_float("aperture_rotation", dof.rotation, float(-2.0 * kPi), float(2.0 * kPi));
  dof.ratio = d.get_float("aperture_ratio", dof.ratio, 1e-3f, 1e3f);

  // Motion blur: camera keys over the shutter (finite matrices, as 'matrix'), and the shutter curve.
  c.motion = transforms_from_object(d.get("motion"), "camera: 'motion'");
  c.motion_pass = transforms_from_object(d.get("motion_pass"), "camera: 'motion_pass'");
  if (!c.motion_pass.empty() && c.motion_pass.size() != 2) {
    d.fail("motion_pass", "expected 2 matrices (the previous and the next frame), got " + std::to_string(c.motion_pass.size()));
  }
  c.shutter_curve = d.get_floats("shutter_curve", limits::kMaxShutterCurvePoints, 0.0f, 1e6f);
  d.reject_unknown();
  return c;
}

namespace {

// "passes": [Blender pass names], "mist": {"start", "depth", "falloff"}, "cryptomatte_levels", "ao_distance".
PassSettings pass_settings_from_dict(const DictReader& d) {
  PassSettings p;
  if (d.has("passes")) {
    std::vector<std::string> names;
    try {
      names = py::cast<std::vector<std::string>>(d.get("passes"));
    } catch (const py::cast_error&) {
      d.fail("passes", "must be a list of pass names");
    }
    for (const std::string& name : names) {
      PassKind kind;
      try {
        kind = pass_kind_from_name(name);
      } catch (const InputError& e) {
        d.fail("passes", e.what());
      }
      if (!p.has(kind)) p.passes.push_back(kind);
    }
  }
  if (d.has("mist")) {
    const DictReader m(d.get("mist"), d.what() + " 'mist'");
    p.mist.start = m.get_float("start", p.mist.start);
    p.mist.depth = m.get_float("depth", p.mist.depth);
    p.mist.falloff = m.get_float("falloff", p.mist.falloff);
    if (p.mist.depth < 0.0f) m.fail("depth", "must not be negative");
    if (!(p.mist.falloff > 0.0f)) m.fail("falloff", "must be positive (2 quadratic, 1 linear, 0.5 inverse quadratic)");
    m.reject_unknown();
  }
  p.cryptomatte_levels = d.get_int("cryptomatte_levels", p.cryptomatte_levels, 0, 16);  // 0: the pass is dropped with a warning
  p.ao_distance = d.get_float("ao_distance", p.ao_distance, 0.0f, limits::kMaxCoordinate);  // scene units
  return p;
}

}  // namespace

RenderSettings settings_from_dict(const py::handle& desc) {
  RenderSettings s;
  if (desc.is_none()) return s;
  const DictReader d(desc, "render settings");
  s.samples = d.get_int("samples", s.samples, 1, limits::kMaxSamples);
  s.max_depth = d.get_int("max_depth", s.max_depth, 0, limits::kMaxDepth);
  s.threads = d.get_int("threads", s.threads, 0, limits::kMaxThreads);
  s.integrator = d.with_key("integrator", [&] { return integrator_kind_from_name(d.get_string("integrator", "path")); });
  // Cycles' Light Paths (render_settings.h, LightPathSettings).
  LightPathSettings& lp = s.light_paths;
  lp.max_bounces = d.get_int("max_bounces", lp.max_bounces, 0, kMaxPathBounces);
  lp.diffuse_bounces = d.get_int("diffuse_bounces", lp.diffuse_bounces, 0, kMaxPathBounces);
  lp.glossy_bounces = d.get_int("glossy_bounces", lp.glossy_bounces, 0, kMaxPathBounces);
  lp.transmission_bounces = d.get_int("transmission_bounces", lp.transmission_bounces, 0, kMaxPathBounces);
  lp.transparent_max_bounces = d.get_int("transparent_max_bounces", lp.transparent_max_bounces, 0, kMaxPathBounces);
  lp.min_light_bounces = d.get_int("min_light_bounces", lp.min_light_bounces, 0, kMaxPathBounces);
  // 0 turns a clamp off.
  lp.sample_clamp_direct = d.get_float("sample_clamp_direct", lp.sample_clamp_direct, 0.0f, limits::kMaxSampleValue);
  lp.sample_clamp_indirect = d.get_float("sample_clamp_indirect", lp.sample_clamp_indirect, 0.0f, limits::kMaxSampleValue);
  const std::string direct = d.get_string("direct_light_sampling", "multiple_importance");
  if (direct == "multiple_importance") lp.direct_light = LightPathSettings::DirectLight::MultipleImportance;
  else if (direct == "next_event_estimation") lp.direct_light = LightPathSettings::DirectLight::NextEventOnly;
  else if (direct == "forward_path_tracing") lp.direct_light = LightPathSettings::DirectLight::ForwardOnly;
  else d.fail("direct_light_sampling", "must be 'multiple_importance', 'next_event_estimation' or 'forward_path_tracing' (got '" + direct + "')");
  const std::string rgb_to_spectrum = d.get_string("rgb_to_spectrum", "smooth");
  if (rgb_to_spectrum == "smooth") s.rgb_to_spectrum = RgbToSpectrumMethod::Smooth;
  else if (rgb_to_spectrum == "primaries") s.rgb_to_spectrum = RgbToSpectrumMethod::Primaries;
  else if (rgb_to_spectrum == "jakob_hanika") s.rgb_to_spectrum = RgbToSpectrumMethod::JakobHanika;
  else d.fail("rgb_to_spectrum", "must be 'smooth', 'primaries' or 'jakob_hanika' (got '" + rgb_to_spectrum + "')");
  s.transparent = d.get_bool("transparent", s.transparent);
  s.tile_size = d.get_int("tile_size", s.tile_size, 1, limits::kMaxTileSize);
  s.rows_bottom_up = d.get_bool("rows_bottom_up", s.rows_bottom_up);
  if (d.has("region")) {
    const std::vector<py::object> items = d.get_list("region", 4);
    std::vector<int> r;
    for (const py::object& item : items) {
      // Python and numpy integers (PyIndex_Check), not floats or booleans.
      if (PyFloat_Check(item.ptr()) || PyBool_Check(item.ptr()) || !PyIndex_Check(item.ptr())) {
        d.fail("region", "must be 4 integers [x0, y0, x1, y1] in pixels (got " + value_text(d.get("region")) + ")");
      }
      long long v = 0;
      try {
        v = py::cast<long long>(item);
      } catch (const py::cast_error&) {
        d.fail("region", "must be 4 integers [x0, y0, x1, y1] in pixels");
      }
      if (v < 0 || v > limits::kMaxResolution) d.fail("region", "coordinates must be within 0 to " + std::to_string(limits::kMaxResolution));
      r.push_back(int(v));
    }
    if (r.size() != 4 || r[2] <= r[0] || r[3] <= r[1]) d.fail("region", "must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0");
    s.region_x0 = r[0];
    s.region_y0 = r[1];
    s.region_x1 = r[2];
    s.region_y1 = r[3];
  }
  s.seed = uint32_t(d.get_int64("seed", int64_t(s.seed), 0, 4294967295LL));
  s.frame = int32_t(d.get_int("frame", s.frame));  // any int32: it only seeds the frame's samples
  s.world_lighting = d.get_bool("world_lighting", s.world_lighting);
  s.mode = d.with_key("mode", [&] { return render_mode_from_name(d.get_string("mode", "hybrid")); });
  s.upsampling = d.with_key("upsampling", [&] { return upsampling_method_from_name(d.get_string("upsampling", "jakob_hanika")); });
  s.spectral_exr_path = d.get_string("spectral_exr", "");
  if (!s.spectral_exr_path.empty()) {
    // Checked now, not after the render: an EXR file.
    const std::filesystem::path path(s.spectral_exr_path);
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (extension != ".exr") d.fail("spectral_exr", "must be a path ending in .exr (got '" + s.spectral_exr_path + "')");
    // A folder that cannot be written is reported after the render (a warning; the render stays).
  }
  s.spectral_exr_content = d.with_key("spectral_exr_content",
                                       [&] { return spectral_exr_content_from_name(d.get_string("spectral_exr_content", "complete")); });
  s.filter_width = d.get_float("filter_width", s.filter_width, 0.0f, 1e3f);  // pixels
  s.passes = pass_settings_from_dict(d);
  s.spectrum_output = d.get_bool("spectrum", s.spectrum_output);
  s.hybrid_passes = d.get_bool("hybrid_passes", s.hybrid_passes);
  // Any positive size (Blender's property has no maximum); beyond 1e9 MB (a petabyte) it bounds
  // nothing, and OIIO converts it to bytes: kept at 1e9 so that the conversion stays in range.
  s.texture_memory_mb = std::min(d.get_float("texture_memory_mb", s.texture_memory_mb, 1e-3f, std::numeric_limits<float>::max()), 1e9f);
  // The world's importance map: 0 picks a size from the world's texture, else the long side.
  s.world_map_resolution = d.get_int("world_map_resolution", s.world_map_resolution, 0, 16384);
  // The spectral settings are checked whether or not this scene does spectral work.
  if (d.has("spectral")) {
    const DictReader sp(d.get("spectral"), "render settings 'spectral'");
    const std::string rep = sp.get_string("representation", "sampled");
    if (rep == "sampled") s.spectral.representation = SpectralRepresentation::Sampled;
    else if (rep == "hero") s.spectral.representation = SpectralRepresentation::Hero;
    else if (rep == "composite") s.spectral.representation = SpectralRepresentation::Composite;
    else if (rep == "auto") s.spectral.representation = SpectralRepresentation::Auto;
    else sp.fail("representation", "must be 'sampled', 'hero', 'composite' or 'auto' (got '" + rep + "')");
    const int max_samples = rep == "hero" ? kMaxHeroWavelengths : kMaxSpectralSamples;
    s.spectral.samples = sp.get_int("samples", s.spectral.samples, 1, max_samples);
    s.spectral.fourier_terms = sp.get_int("fourier_terms", s.spectral.fourier_terms, 1, 64);
    s.spectral.max_spikes = sp.get_int("max_spikes", s.spectral.max_spikes, 0, 256);
    s.spectral.lambda_min_nm = sp.get_float("lambda_min_nm", s.spectral.lambda_min_nm, 360.0f, 829.0f);
    s.spectral.lambda_max_nm = sp.get_float("lambda_max_nm", s.spectral.lambda_max_nm, 361.0f, 830.0f);
    if (!(s.spectral.lambda_max_nm - s.spectral.lambda_min_nm >= 1.0f)) {
      sp.fail("lambda_max_nm", "must be at least 1 nm above 'lambda_min_nm' (got " + number_text(s.spectral.lambda_min_nm) + "-" +
                                   number_text(s.spectral.lambda_max_nm) + " nm)");
    }
    s.spectral.film_samples_per_bin = sp.get_int("film_samples_per_bin", s.spectral.film_samples_per_bin, 1, 64);
    s.spectral.auto_tolerance = sp.get_float("tolerance", s.spectral.auto_tolerance, 1e-3f, 100.0f);
    sp.reject_unknown();
  }
  d.reject_unknown();
  return s;
}

}  // namespace morpho::bindings
