// The camera and render-settings descriptions (docs/ARCHITECTURE.md) to core structs.
#include "scene_desc.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "base/limits.h"
#include "render/spectral_basis.h"

namespace morpho::bindings {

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
