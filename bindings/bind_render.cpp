// morpho_core.Scene: build a scene from numpy arrays and dicts, render it with the GIL released.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "base/error.h"
#include "base/limits.h"
#include "bindings.h"
#include "numpy_arrays.h"
#include "render/cryptomatte.h"
#include "render/ray_benchmark.h"
#include "render/render_mode.h"
#include "render/renderer.h"
#include "scene_desc.h"
#include "shading/image_table.h"
#include "spectrum_desc.h"

namespace morpho::bindings {
namespace {

// The core scene plus references to every numpy array it reads in place.
class PyScene {
 public:
  uint32_t add_mesh(const std::string& name, const py::object& vertices, const py::object& triangles,
                    const py::object& corner_normals, const py::object& corner_uvs,
                    const py::object& material_indices, const py::object& attributes,
                    const py::object& texture_space, const py::object& motion_vertices) {
    const py::array v = require_array<float>(vertices, "vertices", "float32", -1, 3);
    const py::array t = require_array<uint32_t>(triangles, "triangles", "uint32", -1, 3);
    MeshArrays a;
    a.vertices = static_cast<const float*>(v.data());
    a.num_vertices = uint32_t(v.shape(0));
    a.triangles = static_cast<const uint32_t*>(t.data());
    a.num_triangles = uint32_t(t.shape(0));
    a.vertices_padded = has_readable_tail(v, 4);
    std::vector<py::object> keep{v, t};
    const py::ssize_t corners = 3 * t.shape(0);
    if (!corner_normals.is_none()) {
      const py::array n = require_array<float>(corner_normals, "corner_normals", "float32", corners, 3);
      a.corner_normals = static_cast<const float*>(n.data());
      keep.push_back(n);
    }
    if (!corner_uvs.is_none()) {
      const py::array uv = require_array<float>(corner_uvs, "corner_uvs", "float32", corners, 2);
      a.corner_uvs = static_cast<const float*>(uv.data());
      keep.push_back(uv);
    }
    if (!material_indices.is_none()) {
      const py::array m = require_array<uint32_t>(material_indices, "material_indices", "uint32", t.shape(0), -1);
      a.material_indices = static_cast<const uint32_t*>(m.data());
      keep.push_back(m);
    }
    if (!motion_vertices.is_none()) {
      // (steps, V, 3) float32: the deformed positions at the motion steps.
      if (!py::isinstance<py::array_t<float>>(motion_vertices) ||
          !py::reinterpret_borrow<py::array>(motion_vertices).dtype().is(py::dtype::of<float>())) {
        throw py::value_error("motion_vertices: expected a float32 numpy array of shape (steps, V, 3)");
      }
      const py::array m = py::reinterpret_borrow<py::array>(motion_vertices);
      if (m.ndim() != 3 || m.shape(0) < 2 || py::ssize_t(m.shape(0)) > py::ssize_t(limits::kMaxMotionKeys) ||
          m.shape(1) != v.shape(0) || m.shape(2) != 3) {
        throw py::value_error("motion_vertices: expected shape (steps, " + std::to_string(v.shape(0)) + ", 3) with 2 to " +
                              std::to_string(limits::kMaxMotionKeys) + " steps, got " + shape_string(m));
      }
      if (!(m.flags() & py::array::c_style)) throw py::value_error("motion_vertices: must be C-contiguous");
      a.motion_vertices = static_cast<const float*>(m.data());
      a.motion_steps = uint32_t(m.shape(0));
      a.motion_vertices_padded = has_readable_tail(m, 4);
      keep.push_back(m);
    }
    if (!attributes.is_none()) {
      if (!py::isinstance<py::dict>(attributes)) throw py::value_error("attributes: expected a dict of name -> float32 (T*3, C)");
      for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(attributes)) {
        const std::string attribute = py::str(key).cast<std::string>();
        const std::string what = "attribute '" + attribute + "'";
        const py::array arr = require_array<float>(py::reinterpret_borrow<py::object>(value), what.c_str(), "float32", corners, -2);
        a.attributes.push_back({attribute, int(arr.shape(1)), static_cast<const float*>(arr.data())});
        keep.push_back(arr);
      }
    }
    if (!texture_space.is_none()) {
      // [location, size] of Blender's texture space -> Cycles' generated = co * scale - offset.
      const py::array_t<float, py::array::c_style | py::array::forcecast> ts =
          py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(texture_space);
      if (!ts || ts.size() != 6) throw py::value_error("texture_space: expected [location (3), size (3)]");
      const float* t = ts.data();
      for (int i = 0; i < 3; ++i) {
        const float scale = t[3 + i] != 0.0f ? 0.5f / t[3 + i] : 0.0f;
        a.texture_space_scale[i] = scale;
        a.texture_space_offset[i] = t[i] * scale - 0.5f;
      }
      a.has_texture_space = true;
    }
    const uint32_t id = scene_.add_mesh(name, a);  // validates the index range (InputError)
    // The core reads these buffers in place at every render: make them read-only, so that
    // changing them afterwards is an error in Python rather than a silent change of the render
    // (or, for indices, a read out of bounds; those are checked again before each render).
    for (py::object& array : keep) array.attr("setflags")(py::arg("write") = false);
    keep_alive_.insert(keep_alive_.end(), keep.begin(), keep.end());
    return id;
  }

  uint32_t add_instance(uint32_t mesh, const py::object& matrix, const std::vector<int32_t>& materials, int32_t object_id,
                        const std::string& name, float terminator_offset, const std::string& asset_name,
                        const py::object& motion, const py::object& motion_pass) {
    if (!(terminator_offset >= 0.0f && terminator_offset <= 1.0f)) {
      throw py::value_error("add_instance: 'terminator_offset' must be within 0 to 1 (got " + number_text(terminator_offset) + ")");
    }
    InstanceDesc d;
    d.motion = transforms_from_object(motion, "instance motion");
    d.motion_pass = transforms_from_object(motion_pass, "instance motion_pass");
    if (!d.motion_pass.empty() && d.motion_pass.size() != 2) {
      throw py::value_error("instance motion_pass: expected 2 matrices (the previous and the next frame), got " +
                            std::to_string(d.motion_pass.size()));
    }
    d.name = name;
    d.asset_name = asset_name;
    d.terminator_offset = terminator_offset;
    d.mesh = mesh;
    // Any 4x4 numbers: a non-finite or zero-scale matrix is kept, and the scene skips that
    // instance with a warning (Blender's scale 0, NaN-driven objects).
    d.world_from_object = matrix_from_object(matrix, "add_instance" + (name.empty() ? std::string() : " '" + name + "'") + ": 'matrix'", false);
    d.materials = materials;
    d.object_id = object_id;
    return scene_.add_instance(d);
  }

  py::dict render(const py::object& settings_obj, const py::object& progress, const py::object& cancel) {
    const RenderSettings settings = settings_from_dict(settings_obj);
    if (!progress.is_none() && !PyCallable_Check(progress.ptr())) throw py::type_error("render: 'progress' must be callable or None");
    if (!cancel.is_none() && !PyCallable_Check(cancel.ptr())) throw py::type_error("render: 'cancel' must be callable or None");
    RenderCallbacks callbacks;
    // The callbacks run on this (the calling) thread while the tiles render elsewhere; they take
    // the GIL back only for the call. An exception they raise stops the render and reaches the
    // caller as it was raised (a KeyboardInterrupt stays a KeyboardInterrupt; an edit of this
    // scene from a callback raises RuntimeError: the scene is locked while it renders).
    if (!progress.is_none()) {
      callbacks.progress = [progress](int done, int total) {
        py::gil_scoped_acquire gil;
        progress(done, total);
      };
    }
    if (!cancel.is_none()) {
      callbacks.cancel = [cancel]() {
        py::gil_scoped_acquire gil;
        return py::bool_(cancel()).cast<bool>();
      };
    }
    RenderResult result;
    {
      py::gil_scoped_release release;
      result = morpho::render(scene_, settings, callbacks);
    }
    py::dict out;
    const int w = result.width, h = result.height;
    FilmPasses& p = result.passes;
    out["combined"] = array_from_vector(std::move(p.combined), {h, w, 4});
    // Passes not produced (no spectral work, or not asked for) are None.
    const py::ssize_t channels = py::ssize_t(result.film_wavelengths_nm.size());
    const bool passes = !p.rgb_part.empty();
    out["rgb_part"] = passes ? py::object(array_from_vector(std::move(p.rgb_part), {h, w, 3})) : py::none();
    out["spectral_part"] = passes ? py::object(array_from_vector(std::move(p.spectral_part), {h, w, 3})) : py::none();
    out["spectral_mask"] = passes ? py::object(array_from_vector(std::move(p.spectral_mask), {h, w})) : py::none();
    out["spectrum"] = !p.spectrum.empty() ? py::object(array_from_vector(std::move(p.spectrum), {h, w, channels})) : py::none();
    out["wavelengths_nm"] = array_from_vector(std::move(result.film_wavelengths_nm), {channels});
    py::dict named;
    for (NamedPass& pass : result.named_passes) {
      named[py::str(pass.name)] = array_from_vector(std::move(pass.pixels), {h, w, pass.channels()});
    }
    out["passes"] = named;
    py::dict manifests;
    for (const CryptomatteManifest& m : result.cryptomatte) manifests[py::str(pass_info(m.kind).name)] = m.manifest;
    out["cryptomatte"] = manifests;
    out["warnings"] = result.warnings;
    // The images are this part of the frame: [x0, y0, x1, y1], rows from the top.
    out["region"] = std::vector<int>{result.x0, result.y0, result.x0 + w, result.y0 + h};
    py::dict stats;
    stats["bvh_seconds"] = result.stats.bvh_seconds;
    stats["render_seconds"] = result.stats.render_seconds;
    stats["primary_rays"] = result.stats.rays.primary;
    stats["shadow_rays"] = result.stats.rays.shadow;
    stats["secondary_rays"] = result.stats.rays.secondary;
    stats["dropped_samples"] = result.stats.dropped_samples;
    stats["clamped_samples"] = result.stats.clamped_samples;
    stats["truncated_rays"] = result.stats.rays.truncated;
    stats["clamped_spectral_energy"] = result.stats.rays.clamped_energy;
    stats["threads"] = result.stats.threads;
    stats["tiles"] = result.stats.tiles;
    stats["triangles"] = scene_.num_triangles();
    stats["spectral_setup_seconds"] = result.stats.spectral_setup_seconds;
    stats["shading_points"] = result.stats.rays.shading;
    stats["spectral_shading_points"] = result.stats.rays.spectral_shading;
    stats["spectral_share"] = result.stats.rays.shading ? double(result.stats.rays.spectral_shading) / double(result.stats.rays.shading) : 0.0;
    stats["spectral"] = result.spectral_description;
    stats["mode"] = render_mode_name(settings.mode);
    stats["texture_cache_bytes"] = scene_.image_table() ? scene_.image_table()->cache_memory_bytes() : int64_t(0);
    stats["integrator"] = integrator_kind_name(settings.integrator);
    if (!settings.spectral_exr_path.empty()) {
      stats["spectral_exr_error_before_correction"] = result.spectral_exr.max_relative_error_before;
      stats["spectral_exr_rgb_correction"] = result.spectral_exr.max_rgb_correction;
      stats["spectral_exr_spectral_correction"] = result.spectral_exr.max_spectral_correction;
    }
    out["stats"] = stats;
    out["cancelled"] = result.cancelled;
    out["warnings"] = result.warnings;
    return out;
  }

  py::dict benchmark(int threads, int repeats) {
    RayBenchmark b;
    {
      py::gil_scoped_release release;
      b = benchmark_rays(scene_, threads, repeats);
    }
    py::dict out;
    out["bvh_build_seconds"] = b.bvh_build_seconds;
    out["primary_rays"] = b.primary_rays;
    out["shadow_rays"] = b.shadow_rays;
    out["primary_mrays_per_s"] = b.primary_mrays_per_s;
    out["shadow_mrays_per_s"] = b.shadow_mrays_per_s;
    out["bare_embree_primary_mrays_per_s"] = b.bare_embree_primary_mrays_per_s;
    out["bare_embree_primary8_mrays_per_s"] = b.bare_embree_primary8_mrays_per_s;
    out["bare_embree_shadow_mrays_per_s"] = b.bare_embree_shadow_mrays_per_s;
    return out;
  }

  py::dict benchmark_path(const py::object& settings_obj, int repeats) {
    const RenderSettings settings = settings_from_dict(settings_obj);
    PathRayBenchmark b;
    {
      py::gil_scoped_release release;
      b = benchmark_path_rays(scene_, settings, repeats);
    }
    py::dict out;
    out["rays"] = b.rays;
    out["bounce_rays"] = b.bounce_rays;
    out["shadow_rays"] = b.shadow_rays;
    out["render_seconds"] = b.render_seconds;
    out["bare_seconds"] = b.bare_seconds;
    out["render_cpu_seconds"] = b.render_cpu_seconds;
    out["bare_cpu_seconds"] = b.bare_cpu_seconds;
    out["path_mrays_per_s"] = b.path_mrays_per_s;
    out["bare_embree_mrays_per_s"] = b.bare_embree_mrays_per_s;
    out["path_cpu_mrays_per_s"] = b.path_cpu_mrays_per_s;
    out["bare_embree_cpu_mrays_per_s"] = b.bare_embree_cpu_mrays_per_s;
    out["logged_rays"] = b.logged_rays;
    out["bare_packet_seconds"] = b.bare_packet_seconds;
    out["bare_packet_cpu_seconds"] = b.bare_packet_cpu_seconds;
    out["bare_embree_packet_cpu_mrays_per_s"] = b.bare_embree_packet_cpu_mrays_per_s;
    return out;
  }

  Scene& scene() { return scene_; }

 private:
  Scene scene_;
  std::vector<py::object> keep_alive_;
};

}  // namespace

void bind_render(py::module_& m) {

  m.def(
      "check_render_settings", [](const py::object& settings) { (void)settings_from_dict(settings); }, py::arg("settings"),
      "Raises ValueError, naming the key, for render settings that Scene.render would reject (an unknown or misspelt "
      "key, a value out of range); checks nothing that needs a scene. The add-on calls it before it builds the scene.");
  m.def(
      "spectrum_values",
      [](const py::object& desc, const py::array_t<double, py::array::c_style | py::array::forcecast>& wavelengths) {
        const double* in = wavelengths.data();
        for (py::ssize_t i = 0; i < wavelengths.size(); ++i) {
          if (!std::isfinite(in[i])) throw py::value_error("spectrum_values: 'wavelengths_nm' must be finite (entry " + std::to_string(i) + ")");
        }
        const DenseSpectrum s = spectrum_from_desc(desc, "spectrum");
        py::array_t<double> out(wavelengths.request().shape);
        double* o = out.mutable_data();
        for (py::ssize_t i = 0; i < wavelengths.size(); ++i) o[i] = s(float(in[i]));
        return out;
      },
      py::arg("desc"), py::arg("wavelengths_nm"),
      "Values of a spectrum description (the dicts of docs/ARCHITECTURE.md: illuminant, blackbody, "
      "tabulated, csv, rgb, ...) at the wavelengths, exactly as the renderer builds it (1 nm "
      "resolution, linear interpolation, 0 outside 360-830 nm). Bad data raises ValueError.");

  m.def("cryptomatte_hash", [](const std::string& name) { return murmur_hash3_32(name); }, py::arg("name"),
        "MurmurHash3_x86_32 (seed 0) of a name: its Cryptomatte hash (the manifest's hex value).");
  m.def("cryptomatte_id", [](const std::string& name) { return cryptomatte_id(name); }, py::arg("name"),
        "The float a Cryptomatte channel stores for a name (the hash's bits, exponent kept finite).");
  m.def("cryptomatte_metadata_prefix", [](const std::string& layer) { return cryptomatte_metadata_prefix(layer); },
        py::arg("layer_name"), "'cryptomatte/<7 hex digits>/' for a layer such as 'ViewLayer.CryptoObject'.");
  m.def(
      "pass_catalogue",
      [] {
        py::list out;
        const char* rules[] = {"centre_sample", "average", "mist", "cryptomatte"};
        for (const PassInfo& info : pass_catalogue()) {
          out.append(py::make_tuple(info.name, info.channel_ids, rules[int(info.rule)], info.light));
        }
        return out;
      },
      "The passes the core can write: (Blender name, channel ids, accumulation rule, is a light pass).");

  py::class_<PyScene>(m, "Scene", "A scene built from plain data (numpy arrays and dicts); see docs/ARCHITECTURE.md.")
      .def(py::init<>())
      .def("add_mesh", &PyScene::add_mesh, py::arg("name"), py::arg("vertices"), py::arg("triangles"),
           py::arg("corner_normals") = py::none(), py::arg("corner_uvs") = py::none(),
           py::arg("material_indices") = py::none(), py::arg("attributes") = py::none(),
           py::arg("texture_space") = py::none(), py::arg("motion_vertices") = py::none(),
           "Adds a triangle mesh; the arrays are used in place and kept alive. Returns the mesh id. "
           "attributes: {name: float32 (T*3, C)} per-corner UV maps, colours, tangents and other attributes "
           "shader programs read; texture_space: [location, size] for Generated coordinates; motion_vertices "
           "(steps, V, 3) float32: the deformed vertex positions at steps evenly spaced over the shutter (motion "
           "blur).")
      .def("add_instance", &PyScene::add_instance, py::arg("mesh"), py::arg("matrix"),
           py::arg("materials") = std::vector<int32_t>{}, py::arg("object_id") = 0, py::arg("name") = "",
           py::arg("terminator_offset") = 0.1f, py::arg("asset_name") = "", py::arg("motion") = py::none(),
           py::arg("motion_pass") = py::none(),
           "Places a mesh with a 4x4 world-from-object matrix; materials maps slots to material ids. name and "
           "asset_name (the top-most parent's name; empty: name) give the Cryptomatte IDs. motion: "
           "world-from-object matrices at 2..129 times evenly spaced over the shutter (motion blur), or None. "
           "motion_pass: world-from-object at the previous and the next frame (the Vector pass), or None.")
      .def("add_material", [](PyScene& s, const py::object& d) { return s.scene().add_material(material_from_dict(d, s.scene())); },
           py::arg("desc"), "Adds a material (a dict with a list of elements); returns its id.")
      .def("add_light", [](PyScene& s, const py::object& d) { s.scene().add_light(light_from_dict(d)); }, py::arg("desc"))
      .def("set_world", [](PyScene& s, const py::object& d) { s.scene().set_world(world_from_dict(d, s.scene())); }, py::arg("desc"))
      .def("set_camera", [](PyScene& s, const py::object& d) { s.scene().set_camera(camera_from_dict(d)); }, py::arg("desc"))
      .def("warnings", [](PyScene& s) { return s.scene().warnings(); },
           "Problems that do not stop a render: skipped degenerate or non-finite triangles, no lights, ...")
      .def_property_readonly("rendering", [](PyScene& s) { return s.scene().rendering(); },
                             "True while render() or benchmark_rays() runs; edits then raise RuntimeError.")
      .def("render", &PyScene::render, py::arg("settings") = py::none(), py::arg("progress") = py::none(),
           py::arg("cancel") = py::none(),
           "Renders with the GIL released. Returns float32 passes, row 0 at the top: 'combined' (H, W, 4), "
           "'rgb_part' and 'spectral_part' (H, W, 3), 'spectral_mask' (H, W), 'spectrum' (H, W, C) at "
           "'wavelengths_nm' (C,), 'passes' ({Blender pass name: (H, W, C)} for settings 'passes'), "
           "'cryptomatte' ({type: manifest JSON}), plus 'stats' (dict), 'warnings' (list of str: clamped settings, dropped "
           "or clamped samples) and 'cancelled' (bool). progress(done_tiles, total_tiles) and cancel() -> bool are called on "
           "this thread; what they raise stops the render and propagates. The scene is locked while it renders: edits and "
           "a second render raise RuntimeError.")
      .def("benchmark_rays", &PyScene::benchmark, py::arg("threads") = 0, py::arg("repeats") = 5,
           "Primary and shadow ray rates of Morpho's own stages and of a bare Embree loop on the same rays.")
      .def("benchmark_path_rays", &PyScene::benchmark_path, py::arg("settings") = py::none(), py::arg("repeats") = 3,
           "The render's rays per second (path integrator, shading included) and bare Embree's on the same "
           "recorded rays (rtcIntersect1 / rtcOccluded1, same threads).");
}

}  // namespace morpho::bindings
