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
#include "numpy_arrays.h"
#include "render/spectral_basis.h"
#include "program_desc.h"
#include "spectrum_desc.h"

namespace morpho::bindings {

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
    // The Principled BSDF's clearcoat: weight = the closure weight (its Glossy Color), "clearcoat" =
    // 0.25 * Clearcoat (the lobe reflects weight x clearcoat; default 1: the weight is all of it),
    // "roughness" = Clearcoat Roughness.
    ClearcoatElement coat{tint_from_dict(d, scene, color_bound, Rgb(1.0f), weight, false), roughness_alpha(d, 0.03f)};
    coat.coat = d.get_float("clearcoat", 1.0f, 0.0f, 1e6f);
    return coat;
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
  if (!is_numpy_array(obj) && PyObject_CheckBuffer(obj.ptr())) {
    // A (keys, 4, 4) buffer (a farm tile's memoryview): a memoryview has no sub-views to index.
    const std::optional<Numbers> n = numbers_from_object(obj);
    if (!n || n->shape.size() != 3 || n->shape[1] != 4 || n->shape[2] != 4) {
      throw py::value_error(what + ": expected a sequence of 4x4 matrices (motion keys), got " + value_text(obj));
    }
    const size_t keys = size_t(n->shape[0]);
    if (keys == 1 || keys > limits::kMaxMotionKeys) {
      throw py::value_error(what + ": needs 2 to " + std::to_string(limits::kMaxMotionKeys) + " motion keys (got " +
                            std::to_string(keys) + ")");
    }
    for (size_t i = 0; i < keys; ++i) {
      out.push_back(matrix_from_values(&n->values[16 * i], what + " key " + std::to_string(i), true));
    }
    return out;
  }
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

}  // namespace morpho::bindings
