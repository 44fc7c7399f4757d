#include "scene_desc.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include "base/error.h"
#include "color/colorimetry.h"
#include "color/upsampling.h"
#include "program_desc.h"
#include "spectrum_desc.h"

namespace morpho::bindings {

DictReader::DictReader(const py::handle& obj, std::string what) : what_(std::move(what)) {
  if (!py::isinstance<py::dict>(obj)) throw py::value_error(what_ + ": expected a dict");
  dict_ = py::reinterpret_borrow<py::dict>(obj);
}

bool DictReader::has(const char* key) const { return dict_.contains(key) && !dict_[key].is_none(); }

py::object DictReader::get(const char* key) const {
  return has(key) ? py::reinterpret_borrow<py::object>(dict_[key]) : py::none();
}

void DictReader::fail(const char* key, const std::string& message) const {
  throw py::value_error(what_ + ": '" + key + "' " + message);
}

float DictReader::get_float(const char* key, float fallback) const {
  if (!has(key)) return fallback;
  float v;
  try {
    v = py::cast<float>(dict_[key]);
  } catch (const py::cast_error&) {
    fail(key, "must be a number");
  }
  if (!std::isfinite(v)) fail(key, "must be finite (got " + py::str(dict_[key]).cast<std::string>() + ")");
  return v;
}

int DictReader::get_int(const char* key, int fallback) const {
  if (!has(key)) return fallback;
  try {
    return py::cast<int>(dict_[key]);
  } catch (const py::cast_error&) {
    fail(key, "must be an integer");
  }
}

bool DictReader::get_bool(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  return py::bool_(dict_[key]);
}

std::string DictReader::get_string(const char* key, const std::string& fallback) const {
  if (!has(key)) return fallback;
  if (!py::isinstance<py::str>(dict_[key])) fail(key, "must be a string");
  return py::cast<std::string>(dict_[key]);
}

Rgb DictReader::get_rgb(const char* key, Rgb fallback) const {
  if (!has(key)) return fallback;
  py::sequence seq;
  try {
    seq = py::reinterpret_borrow<py::sequence>(dict_[key]);
    if (py::len(seq) < 3) fail(key, "must have 3 components");
    const Rgb c{py::cast<float>(seq[0]), py::cast<float>(seq[1]), py::cast<float>(seq[2])};
    if (!c.is_finite()) fail(key, "must be finite");
    return c;
  } catch (const py::cast_error&) {
    fail(key, "must be a sequence of 3 numbers");
  }
}

Transform transform_from_object(const py::handle& obj, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> m;
  try {
    m = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!m || m.ndim() != 2 || m.shape(0) != 4 || m.shape(1) != 4) throw py::value_error(what + ": expected a 4x4 matrix");
  Transform t;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.m[r][c] = float(m.at(r, c));
  return t;
}

Transform DictReader::get_transform(const char* key) const {
  return has(key) ? transform_from_object(dict_[key], what_ + ": '" + key + "'") : Transform{};
}

namespace {

FresnelModel fresnel_from_string(const DictReader& d) {
  const std::string f = d.get_string("fresnel", "none");
  if (f == "none") return FresnelModel::None;
  if (f == "schlick") return FresnelModel::Schlick;
  if (f == "dielectric") return FresnelModel::Dielectric;
  d.fail("fresnel", "must be 'none', 'schlick' or 'dielectric' (got '" + f + "')");
}

float positive_ior(const DictReader& d, float fallback) {
  const float ior = d.get_float("ior", fallback);
  if (!(ior > 0.0f)) d.fail("ior", "must be positive");
  return ior;
}

Rgb nonnegative_rgb(const DictReader& d, const char* key, Rgb fallback) {
  const Rgb c = d.get_rgb(key, fallback);
  if (c.r < 0.0f || c.g < 0.0f || c.b < 0.0f) d.fail(key, "must not be negative");
  return c;
}

float roughness_alpha(const DictReader& d, float fallback_roughness) {
  const float roughness = clamp(d.get_float("roughness", fallback_roughness), 0.0f, 1.0f);
  return roughness * roughness;  // Blender's roughness -> GGX alpha
}

// The element's colour: RGB "color" (times weight), or a "spectrum" description added to the
// scene's spectra table (the element is then spectral).
Tint tint_from_dict(const DictReader& d, Scene& scene, Rgb fallback, float weight, bool emission) {
  if (d.has("spectrum")) {
    const DenseSpectrum s = spectrum_from_desc(d.get("spectrum"), d.what() + " spectrum");
    if (s.min_value() < 0.0f) d.fail("spectrum", "has negative values");
    if (!emission && s.max_value() > 1.0f) d.fail("spectrum", "is a reflectance above 1 (max " + std::to_string(s.max_value()) + ")");
    if (emission) {
      // Emission spectra are normalised to luminance 1, like SPD lights: strength sets brightness.
      const float y = xyz_from_emission(s).y;
      if (!(y > 0.0f)) d.fail("spectrum", "has no visible luminance");
      return Tint{Rgb(1.0f), scene.add_spectrum(s * (1.0f / y)), weight};
    }
    return Tint{Rgb(1.0f), scene.add_spectrum(s), weight};
  }
  return Tint{nonnegative_rgb(d, "color", fallback), -1, weight};
}

// Reads one element; its per-hit "inputs" (if any) are appended to `bindings`.
Element element_from_dict(const py::handle& obj, Scene& scene, const std::string& material_name, size_t index,
                          std::vector<InputBinding>& bindings) {
  const DictReader d(obj, "material '" + material_name + "' element " + std::to_string(index));
  if (d.has("inputs")) bindings_from_dict(d.get("inputs"), uint32_t(index), d.what(), bindings);
  const std::string type = d.get_string("type", "");
  const float weight = d.get_float("weight", 1.0f);
  if (weight < 0.0f) d.fail("weight", "must not be negative");
  if (type == "diffuse") return DiffuseElement{tint_from_dict(d, scene, Rgb(0.8f), weight, false)};
  if (type == "spectral_diffuse") {
    if (!d.has("reflectance")) d.fail("reflectance", "is required (a spectrum)");
    py::dict with_spectrum;
    with_spectrum["spectrum"] = d.get("reflectance");
    return DiffuseElement{tint_from_dict(DictReader(with_spectrum, d.what()), scene, Rgb(0.8f), weight, false)};
  }
  if (type == "glossy") {
    return GlossyElement{tint_from_dict(d, scene, Rgb(1.0f), weight, false), fresnel_from_string(d), positive_ior(d, 1.5f),
                         roughness_alpha(d, 0.5f)};
  }
  if (type == "mirror") {
    return MirrorElement{tint_from_dict(d, scene, Rgb(1.0f), weight, false), fresnel_from_string(d), positive_ior(d, 1.5f)};
  }
  if (type == "glass") {
    // Blender's Glass BSDF: roughness 0 (the default) is smooth; rough glass is GGX (alpha = r^2).
    return GlassElement{tint_from_dict(d, scene, Rgb(1.0f), weight, false), positive_ior(d, 1.45f), -1, roughness_alpha(d, 0.0f)};
  }
  if (type == "spectral_dielectric") {
    // A dispersive dielectric: n(lambda) per wavelength; RGB modes use n at 550 nm.
    RefractiveIndex n = refractive_index_from_desc(d.get("n"), d.what() + " n");
    const float ior = float(n.at(550.0).real());
    return GlassElement{tint_from_dict(d, scene, Rgb(1.0f), weight, false), ior, scene.add_dispersion(std::move(n))};
  }
  if (type == "emission") {
    const float strength = d.get_float("strength", 1.0f);
    if (strength < 0.0f) d.fail("strength", "must not be negative");
    return EmissionElement{tint_from_dict(d, scene, Rgb(1.0f), strength * weight, true)};
  }
  if (type == "transparent") return TransparentElement{tint_from_dict(d, scene, Rgb(1.0f), weight, false)};
  if (type == "thin_film" || type == "conductor") {
    ThinFilm film = type == "thin_film"
                        ? film_from_desc(obj, d.what())
                        : ThinFilm({}, refractive_index_from_desc(d.get("n"), d.what() + " n"));
    Tint tint = tint_from_dict(d, scene, Rgb(1.0f), weight, false);
    if (!tint.spectral() && !(tint.rgb.r == tint.rgb.g && tint.rgb.g == tint.rgb.b)) {
      // A coloured factor on a spectral film must itself be spectral: upsample it once here.
      tint = Tint{Rgb(1.0f), scene.add_spectrum(spectrum_from_linear_srgb(tint.rgb)), tint.scale};
    }
    return FilmElement{scene.add_film(std::move(film)), roughness_alpha(d, 0.0f), tint};
  }
  d.fail("type", "is unknown: '" + type +
                     "' (expected diffuse, glossy, mirror, glass, emission, transparent, thin_film, conductor, spectral_diffuse or "
                     "spectral_dielectric)");
}

}  // namespace

Material material_from_dict(const py::handle& desc, Scene& scene) {
  const DictReader d(desc, "material");
  Material m;
  m.name = d.get_string("name", "Material");
  m.pass_index = d.get_int("pass_index", 0);
  const py::object elements = d.get("elements");
  MaterialProgram inputs;
  if (!elements.is_none()) {
    size_t i = 0;
    for (const py::handle e : py::iter(elements)) m.elements.push_back(element_from_dict(e, scene, m.name, i++, inputs.bindings));
  }
  // Per-hit inputs: a shader program whose slots drive element fields (docs/ARCHITECTURE.md).
  if (d.has("program")) {
    inputs.program = program_from_dict(d.get("program"), &scene, "material '" + m.name + "'");
    inputs.normal_slot = d.get_int("normal", -1);
    attach_material_program(m, std::move(inputs));
  } else if (!inputs.bindings.empty() || d.has("normal")) {
    d.fail("program", "is required when elements have 'inputs' (or the material a 'normal')");
  }
  return m;
}

LightDesc light_from_dict(const py::handle& desc) {
  const DictReader d(desc, "light");
  LightDesc l;
  const std::string type = d.get_string("type", "POINT");
  if (type == "POINT") l.type = LightType::Point;
  else if (type == "SPOT") l.type = LightType::Spot;
  else if (type == "SUN") l.type = LightType::Sun;
  else if (type == "AREA") l.type = LightType::Area;
  else d.fail("type", "must be POINT, SPOT, SUN or AREA (got '" + type + "')");
  l.world_from_light = d.get_transform("matrix");
  l.color = d.get_rgb("color", Rgb(1.0f));
  // Blender stores the sun's irradiance in the same `energy` property; accept either name.
  l.energy = d.has("strength") ? d.get_float("strength", 1.0f) : d.get_float("energy", 10.0f);
  l.radius = d.get_float("radius", 0.0f);
  l.angle = d.get_float("angle", 0.0f);
  l.spot_size = d.get_float("spot_size", l.spot_size);
  l.spot_blend = d.get_float("spot_blend", l.spot_blend);
  const std::string shape = d.get_string("shape", "SQUARE");
  if (shape == "SQUARE") l.shape = AreaShape::Square;
  else if (shape == "RECTANGLE") l.shape = AreaShape::Rectangle;
  else if (shape == "DISK") l.shape = AreaShape::Disk;
  else if (shape == "ELLIPSE") l.shape = AreaShape::Ellipse;
  else d.fail("shape", "must be SQUARE, RECTANGLE, DISK or ELLIPSE (got '" + shape + "')");
  l.size = d.get_float("size", 1.0f);
  l.size_y = d.get_float("size_y", l.size);
  if (d.has("spectrum")) l.spectrum = spectrum_from_desc(d.get("spectrum"), "light spectrum");
  l.name = d.get_string("name", "");
  l.visible_camera = d.get_bool("visible_camera", l.visible_camera);
  return l;
}

WorldDesc world_from_dict(const py::handle& desc, Scene& scene) {
  const DictReader d(desc, "world");
  WorldDesc w;
  w.color = d.get_rgb("color", w.color);
  w.strength = d.get_float("strength", 1.0f);
  if (d.has("spectrum")) w.spectrum = spectrum_from_desc(d.get("spectrum"), "world spectrum");
  if (d.has("program")) {
    auto program = program_from_dict(d.get("program"), &scene, "world");
    w.radiance_slot = d.get_int("radiance", -1);
    if (w.radiance_slot < 0 || size_t(w.radiance_slot) + 3 > program->slot_count()) d.fail("radiance", "must be the program's vector slot of the world's radiance");
    w.program = std::move(program);
  }
  if (w.strength < 0.0f || w.color.r < 0.0f || w.color.g < 0.0f || w.color.b < 0.0f) {
    throw py::value_error("world: colour and strength must not be negative");
  }
  return w;
}

std::vector<Transform> transforms_from_object(const py::handle& obj, const std::string& what) {
  std::vector<Transform> out;
  if (obj.is_none()) return out;
  if (!py::isinstance<py::sequence>(obj) && !py::isinstance<py::array>(obj)) {
    throw py::value_error(what + ": expected a sequence of 4x4 matrices");
  }
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  for (size_t i = 0; i < size_t(py::len(seq)); ++i) {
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
  c.lens_mm = d.get_float("lens", c.lens_mm);
  c.sensor_width_mm = d.get_float("sensor_width", c.sensor_width_mm);
  c.sensor_height_mm = d.get_float("sensor_height", c.sensor_height_mm);
  const std::string fit = d.get_string("sensor_fit", "AUTO");
  if (fit == "AUTO") c.sensor_fit = SensorFit::Auto;
  else if (fit == "HORIZONTAL") c.sensor_fit = SensorFit::Horizontal;
  else if (fit == "VERTICAL") c.sensor_fit = SensorFit::Vertical;
  else d.fail("sensor_fit", "must be AUTO, HORIZONTAL or VERTICAL");
  c.ortho_scale = d.get_float("ortho_scale", c.ortho_scale);
  c.shift_x = d.get_float("shift_x", 0.0f);
  c.shift_y = d.get_float("shift_y", 0.0f);
  c.clip_start = d.get_float("clip_start", c.clip_start);
  c.clip_end = d.get_float("clip_end", c.clip_end);
  c.resolution_x = d.get_int("resolution_x", c.resolution_x);
  c.resolution_y = d.get_int("resolution_y", c.resolution_y);
  c.resolution_percentage = d.get_int("resolution_percentage", 100);
  c.pixel_aspect_x = d.get_float("pixel_aspect_x", 1.0f);
  c.pixel_aspect_y = d.get_float("pixel_aspect_y", 1.0f);

  // Panoramic cameras: Cycles 3.4's camera.data.cycles settings, Blender's names.
  PanoramaDesc& p = c.panorama;
  p.type = panorama_type_from_string(d);
  p.fisheye_fov = d.get_float("fisheye_fov", p.fisheye_fov);
  p.fisheye_lens_mm = d.get_float("fisheye_lens", p.fisheye_lens_mm);
  p.latitude_min = d.get_float("latitude_min", p.latitude_min);
  p.latitude_max = d.get_float("latitude_max", p.latitude_max);
  p.longitude_min = d.get_float("longitude_min", p.longitude_min);
  p.longitude_max = d.get_float("longitude_max", p.longitude_max);
  static const char* const kPolynomial[5] = {"fisheye_polynomial_k0", "fisheye_polynomial_k1", "fisheye_polynomial_k2",
                                             "fisheye_polynomial_k3", "fisheye_polynomial_k4"};
  for (int i = 0; i < 5; ++i) p.polynomial[i] = d.get_float(kPolynomial[i], p.polynomial[i]);

  // Depth of field: Blender's camera.data.dof; focus_distance along the view axis (the export
  // measures a focus object there).
  DepthOfField& dof = c.dof;
  dof.enabled = d.get_bool("use_dof", false);
  dof.focus_distance = d.get_float("focus_distance", dof.focus_distance);
  dof.fstop = d.get_float("aperture_fstop", dof.fstop);
  dof.blades = d.get_int("aperture_blades", dof.blades);
  dof.rotation = d.get_float("aperture_rotation", dof.rotation);
  dof.ratio = d.get_float("aperture_ratio", dof.ratio);

  // Motion blur: camera keys over the shutter, and the shutter curve.
  c.motion = transforms_from_object(d.get("motion"), "camera: 'motion'");
  if (d.has("shutter_curve")) {
    try {
      c.shutter_curve = py::cast<std::vector<float>>(d.get("shutter_curve"));
    } catch (const py::cast_error&) {
      d.fail("shutter_curve", "must be a sequence of numbers");
    }
  }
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
  }
  p.cryptomatte_levels = d.get_int("cryptomatte_levels", p.cryptomatte_levels);
  p.ao_distance = d.get_float("ao_distance", p.ao_distance);
  if (!(p.ao_distance >= 0.0f)) d.fail("ao_distance", "must not be negative");
  return p;
}

}  // namespace

RenderSettings settings_from_dict(const py::handle& desc) {
  RenderSettings s;
  if (desc.is_none()) return s;
  const DictReader d(desc, "render settings");
  s.samples = d.get_int("samples", s.samples);
  s.max_depth = d.get_int("max_depth", s.max_depth);
  // Cycles' Light Paths (render_settings.h, LightPathSettings).
  LightPathSettings& lp = s.light_paths;
  lp.max_bounces = d.get_int("max_bounces", lp.max_bounces);
  lp.diffuse_bounces = d.get_int("diffuse_bounces", lp.diffuse_bounces);
  lp.glossy_bounces = d.get_int("glossy_bounces", lp.glossy_bounces);
  lp.transmission_bounces = d.get_int("transmission_bounces", lp.transmission_bounces);
  lp.transparent_max_bounces = d.get_int("transparent_max_bounces", lp.transparent_max_bounces);
  lp.min_light_bounces = d.get_int("min_light_bounces", lp.min_light_bounces);
  lp.sample_clamp_direct = d.get_float("sample_clamp_direct", lp.sample_clamp_direct);
  lp.sample_clamp_indirect = d.get_float("sample_clamp_indirect", lp.sample_clamp_indirect);
  for (const char* key : {"max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces", "transparent_max_bounces",
                          "min_light_bounces"}) {
    if (d.get_int(key, 0) < 0) d.fail(key, "must not be negative");
    if (d.get_int(key, 0) > kMaxPathBounces) d.fail(key, "must be at most " + std::to_string(kMaxPathBounces));
  }
  for (const char* key : {"sample_clamp_direct", "sample_clamp_indirect"}) {
    if (d.get_float(key, 0.0f) < 0.0f) d.fail(key, "must not be negative (0 turns the clamp off)");
  }
  const std::string direct = d.get_string("direct_light_sampling", "multiple_importance");
  if (direct == "multiple_importance") lp.direct_light = LightPathSettings::DirectLight::MultipleImportance;
  else if (direct == "next_event_estimation") lp.direct_light = LightPathSettings::DirectLight::NextEventOnly;
  else if (direct == "forward_path_tracing") lp.direct_light = LightPathSettings::DirectLight::ForwardOnly;
  else d.fail("direct_light_sampling", "must be 'multiple_importance', 'next_event_estimation' or 'forward_path_tracing'");
  const std::string rgb_to_spectrum = d.get_string("rgb_to_spectrum", "smooth");
  if (rgb_to_spectrum == "smooth") s.rgb_to_spectrum = RgbToSpectrumMethod::Smooth;
  else if (rgb_to_spectrum == "primaries") s.rgb_to_spectrum = RgbToSpectrumMethod::Primaries;
  else if (rgb_to_spectrum == "jakob_hanika") s.rgb_to_spectrum = RgbToSpectrumMethod::JakobHanika;
  else d.fail("rgb_to_spectrum", "must be 'smooth', 'primaries' or 'jakob_hanika' (got '" + rgb_to_spectrum + "')");
  s.threads = d.get_int("threads", s.threads);
  s.transparent = d.get_bool("transparent", s.transparent);
  s.tile_size = d.get_int("tile_size", s.tile_size);
  s.rows_bottom_up = d.get_bool("rows_bottom_up", s.rows_bottom_up);
  if (d.has("region")) {
    std::vector<int> r;
    try {
      r = py::cast<std::vector<int>>(d.get("region"));
    } catch (const py::cast_error&) {
      d.fail("region", "must be [x0, y0, x1, y1] in pixels");
    }
    if (r.size() != 4 || r[2] <= r[0] || r[3] <= r[1]) d.fail("region", "must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0");
    s.region_x0 = r[0];
    s.region_y0 = r[1];
    s.region_x1 = r[2];
    s.region_y1 = r[3];
  }
  s.seed = uint32_t(d.get_int("seed", int(s.seed)));
  s.frame = int32_t(d.get_int("frame", s.frame));
  s.world_lighting = d.get_bool("world_lighting", s.world_lighting);
  try {
    s.mode = render_mode_from_name(d.get_string("mode", "hybrid"));
    s.integrator = integrator_kind_from_name(d.get_string("integrator", "path"));
    s.upsampling = upsampling_method_from_name(d.get_string("upsampling", "jakob_hanika"));
  } catch (const InputError& e) {
    throw py::value_error(std::string("render settings: ") + e.what());
  }
  s.spectral_exr_path = d.get_string("spectral_exr", "");
  s.filter_width = d.get_float("filter_width", s.filter_width);
  if (s.filter_width < 0.0f) d.fail("filter_width", "must not be negative (pixels)");
  try {
    s.spectral_exr_content = spectral_exr_content_from_name(d.get_string("spectral_exr_content", "complete"));
  } catch (const InputError& e) {
    d.fail("spectral_exr_content", e.what());
  }
  s.passes = pass_settings_from_dict(d);
  s.spectrum_output = d.get_bool("spectrum", s.spectrum_output);
  s.hybrid_passes = d.get_bool("hybrid_passes", s.hybrid_passes);
  s.texture_memory_mb = d.get_float("texture_memory_mb", s.texture_memory_mb);
  if (!(s.texture_memory_mb > 0.0f)) d.fail("texture_memory_mb", "must be positive");
  s.world_map_resolution = d.get_int("world_map_resolution", s.world_map_resolution);
  if (s.world_map_resolution < 0 || s.world_map_resolution > 16384) d.fail("world_map_resolution", "must be within [0, 16384]");
  if (d.has("spectral")) {
    const DictReader sp(d.get("spectral"), "render settings 'spectral'");
    const std::string rep = sp.get_string("representation", "sampled");
    if (rep == "sampled") s.spectral.representation = SpectralRepresentation::Sampled;
    else if (rep == "hero") s.spectral.representation = SpectralRepresentation::Hero;
    else if (rep == "composite") s.spectral.representation = SpectralRepresentation::Composite;
    else if (rep == "auto") s.spectral.representation = SpectralRepresentation::Auto;
    else sp.fail("representation", "must be 'sampled', 'hero', 'composite' or 'auto' (got '" + rep + "')");
    s.spectral.samples = sp.get_int("samples", s.spectral.samples);
    s.spectral.fourier_terms = sp.get_int("fourier_terms", s.spectral.fourier_terms);
    s.spectral.max_spikes = sp.get_int("max_spikes", s.spectral.max_spikes);
    s.spectral.lambda_min_nm = sp.get_float("lambda_min_nm", s.spectral.lambda_min_nm);
    s.spectral.lambda_max_nm = sp.get_float("lambda_max_nm", s.spectral.lambda_max_nm);
    s.spectral.film_samples_per_bin = sp.get_int("film_samples_per_bin", s.spectral.film_samples_per_bin);
    s.spectral.auto_tolerance = sp.get_float("tolerance", s.spectral.auto_tolerance);
    if (s.spectral.film_samples_per_bin < 1) sp.fail("film_samples_per_bin", "must be at least 1");
    if (!(s.spectral.auto_tolerance > 0.0f)) sp.fail("tolerance", "must be positive (a CIEDE2000 difference)");
  }
  if (s.samples < 1) d.fail("samples", "must be at least 1");
  if (s.max_depth < 0) d.fail("max_depth", "must not be negative");
  if (s.tile_size < 1) d.fail("tile_size", "must be at least 1");
  return s;
}

}  // namespace morpho::bindings
