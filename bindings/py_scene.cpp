#include "py_scene.h"

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cmath>

#include "base/error.h"
#include "base/limits.h"
#include "numpy_arrays.h"
#include "render/cryptomatte.h"
#include "render/ray_benchmark.h"
#include "render/render_mode.h"
#include "render/renderer.h"
#include "scene_desc.h"
#include "shading/images.h"

namespace morpho::bindings {

PyScene::Edit::Edit(PyScene& scene, unsigned changes) : session_(scene.session_), changes_(changes) {
  if (session_) {
    py::gil_scoped_release release;  // the wave in flight stops at its tiles' next row
    session_->begin_edit();
  }
}

PyScene::Edit::~Edit() {
  // Always a change: even an edit that threw may have added table entries (spectra, films).
  if (session_) session_->end_edit(changes_);
}

void PyScene::attach(RenderSession* session) {
  if (session_ && session) throw BusyError("RenderSession: this scene is already rendered by a RenderSession");
  session_ = session;
}

MeshArrays PyScene::mesh_arrays(const py::object& vertices, const py::object& triangles, const py::object& corner_normals,
                                const py::object& corner_uvs, const py::object& material_indices,
                                const py::object& attributes, const py::object& texture_space,
                                const py::object& motion_vertices, std::vector<py::object>& keep) {
  const ArrayView v = require_array<float>(vertices, "vertices", "float32", -1, 3);
  const ArrayView t = require_array<uint32_t>(triangles, "triangles", "uint32", -1, 3);
  MeshArrays a;
  a.vertices = static_cast<const float*>(v.data);
  a.num_vertices = uint32_t(v.dim(0));
  a.triangles = static_cast<const uint32_t*>(t.data);
  a.num_triangles = uint32_t(t.dim(0));
  a.vertices_padded = has_readable_tail(v, 4);
  keep = {v.owner, t.owner};
  const py::ssize_t corners = 3 * t.dim(0);
  if (!corner_normals.is_none()) {
    const ArrayView n = require_array<float>(corner_normals, "corner_normals", "float32", corners, 3);
    a.corner_normals = static_cast<const float*>(n.data);
    keep.push_back(n.owner);
  }
  if (!corner_uvs.is_none()) {
    const ArrayView uv = require_array<float>(corner_uvs, "corner_uvs", "float32", corners, 2);
    a.corner_uvs = static_cast<const float*>(uv.data);
    keep.push_back(uv.owner);
  }
  if (!material_indices.is_none()) {
    const ArrayView m = require_array<uint32_t>(material_indices, "material_indices", "uint32", t.dim(0), -1);
    a.material_indices = static_cast<const uint32_t*>(m.data);
    keep.push_back(m.owner);
  }
  if (!motion_vertices.is_none()) {
    // (steps, V, 3) float32: the deformed positions at the motion steps.
    ArrayView m;
    const char* expected = "motion_vertices: expected a float32 numpy array of shape (steps, V, 3)";
    if (is_numpy_array(motion_vertices)) {
      const py::array array = py::reinterpret_borrow<py::array>(motion_vertices);
      if (!array.dtype().is(py::dtype::of<float>())) throw py::value_error(expected);
      if (!(array.flags() & py::array::c_style)) throw py::value_error("motion_vertices: must be C-contiguous");
      m = ArrayView{array, array.data(), std::vector<py::ssize_t>(array.shape(), array.shape() + array.ndim()),
                    size_t(array.nbytes())};
    } else if (std::optional<HeldBuffer> held = hold_buffer(motion_vertices)) {  // a farm tile's memoryview
      if (held->dtype != "float32") throw py::value_error(expected);
      if (!held->c_contiguous) throw py::value_error("motion_vertices: must be C-contiguous");
      if (!held->readonly) throw py::value_error("motion_vertices: a writable buffer cannot be read in place (memoryview.toreadonly())");
      m = held->view;
    } else {
      throw py::value_error(expected);
    }
    if (m.ndim() != 3 || m.dim(0) < 2 || m.dim(0) > py::ssize_t(limits::kMaxMotionKeys) || m.dim(1) != v.dim(0) ||
        m.dim(2) != 3) {
      throw py::value_error("motion_vertices: expected shape (steps, " + std::to_string(v.dim(0)) + ", 3) with 2 to " +
                            std::to_string(limits::kMaxMotionKeys) + " steps, got " + shape_string(m.shape));
    }
    a.motion_vertices = static_cast<const float*>(m.data);
    a.motion_steps = uint32_t(m.dim(0));
    a.motion_vertices_padded = has_readable_tail(m, 4);
    keep.push_back(m.owner);
  }
  if (!attributes.is_none()) {
    if (!py::isinstance<py::dict>(attributes)) throw py::value_error("attributes: expected a dict of name -> float32 (T*3, C)");
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(attributes)) {
      const std::string attribute = py::str(key).cast<std::string>();
      const std::string what = "attribute '" + attribute + "'";
      const ArrayView arr = require_array<float>(py::reinterpret_borrow<py::object>(value), what.c_str(), "float32", corners, -2);
      a.attributes.push_back({attribute, int(arr.dim(1)), static_cast<const float*>(arr.data)});
      keep.push_back(arr.owner);
    }
  }
  if (!texture_space.is_none()) {
    // [location, size] of Blender's texture space -> Cycles' generated = co * scale - offset.
    std::vector<double> location_size;
    if (numpy_imported()) {
      const py::array_t<float, py::array::c_style | py::array::forcecast> ts =
          py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(texture_space);
      if (ts) location_size.assign(ts.data(), ts.data() + ts.size());
    } else if (const std::optional<Numbers> n = numbers_from_object(texture_space)) {  // a farm tile
      for (double value : n->values) location_size.push_back(double(float(value)));
    }
    if (location_size.size() != 6) throw py::value_error("texture_space: expected [location (3), size (3)]");
    for (int i = 0; i < 3; ++i) {
      const float scale = float(location_size[3 + i]) != 0.0f ? 0.5f / float(location_size[3 + i]) : 0.0f;
      a.texture_space_scale[i] = scale;
      a.texture_space_offset[i] = float(location_size[i]) * scale - 0.5f;
    }
    a.has_texture_space = true;
  }
  return a;
}

namespace {

// The core reads these buffers in place at every render: make them read-only, so that changing
// them afterwards is an error in Python rather than a silent change of the render (or, for
// indices, a read out of bounds; those are checked again before each render).
void make_read_only(std::vector<py::object>& arrays) {
  // A buffer that is not a numpy array is held read-only already (numpy_arrays.h).
  for (py::object& array : arrays) {
    if (!py::isinstance<py::capsule>(array)) array.attr("setflags")(py::arg("write") = false);
  }
}

// Vector-pass keys: None, or the previous and the next frame's world-from-object.
std::vector<Transform> motion_pass_keys(const py::object& motion_pass, const std::string& what) {
  std::vector<Transform> keys = transforms_from_object(motion_pass, what + " motion_pass");
  if (!keys.empty() && keys.size() != 2) {
    throw py::value_error(what + " motion_pass: expected 2 matrices (the previous and the next frame), got " +
                          std::to_string(keys.size()));
  }
  return keys;
}

// Any 4x4 numbers: a non-finite or zero-scale matrix is kept, and the scene skips that instance
// with a warning (Blender's scale 0, NaN-driven objects).
Transform placement_matrix(const py::object& matrix, const char* what, const std::string& name) {
  return matrix_from_object(matrix, std::string(what) + (name.empty() ? std::string() : " '" + name + "'") + ": 'matrix'", false);
}

}  // namespace

uint32_t PyScene::add_mesh(const std::string& name, const py::object& vertices, const py::object& triangles,
                           const py::object& corner_normals, const py::object& corner_uvs,
                           const py::object& material_indices, const py::object& attributes,
                           const py::object& texture_space, const py::object& motion_vertices) {
  std::vector<py::object> keep;
  const MeshArrays a = mesh_arrays(vertices, triangles, corner_normals, corner_uvs, material_indices, attributes,
                                   texture_space, motion_vertices, keep);
  Edit edit(*this);
  const uint32_t id = scene_.add_mesh(name, a);  // validates the index range (InputError)
  make_read_only(keep);
  if (mesh_arrays_.size() <= id) mesh_arrays_.resize(id + 1);
  mesh_arrays_[id] = std::move(keep);
  return id;
}

void PyScene::replace_mesh(uint32_t mesh, const std::string& name, const py::object& vertices, const py::object& triangles,
                           const py::object& corner_normals, const py::object& corner_uvs,
                           const py::object& material_indices, const py::object& attributes,
                           const py::object& texture_space, const py::object& motion_vertices) {
  std::vector<py::object> keep;
  const MeshArrays a = mesh_arrays(vertices, triangles, corner_normals, corner_uvs, material_indices, attributes,
                                   texture_space, motion_vertices, keep);
  Edit edit(*this);
  scene_.replace_mesh(mesh, name, a);
  make_read_only(keep);
  mesh_arrays_[mesh].swap(keep);  // the old arrays are released here: nothing reads them any more
}

void PyScene::remove_mesh(uint32_t mesh) {
  Edit edit(*this);
  scene_.remove_mesh(mesh);
  mesh_arrays_[mesh].clear();
}

InstanceDesc PyScene::instance_desc(const char* what, uint32_t mesh, const py::object& matrix,
                                    const std::vector<int32_t>& materials, int32_t object_id, const std::string& name,
                                    float terminator_offset, const std::string& asset_name, const py::object& motion,
                                    const py::object& motion_pass) {
  if (!(terminator_offset >= 0.0f && terminator_offset <= 1.0f)) {
    throw py::value_error(std::string(what) + ": 'terminator_offset' must be within 0 to 1 (got " +
                          number_text(terminator_offset) + ")");
  }
  InstanceDesc d;
  d.motion = transforms_from_object(motion, "instance motion");
  d.motion_pass = motion_pass_keys(motion_pass, "instance");
  d.name = name;
  d.asset_name = asset_name;
  d.terminator_offset = terminator_offset;
  d.mesh = mesh;
  d.world_from_object = placement_matrix(matrix, what, name);
  d.materials = materials;
  d.object_id = object_id;
  return d;
}

uint32_t PyScene::add_instance(uint32_t mesh, const py::object& matrix, const std::vector<int32_t>& materials,
                               int32_t object_id, const std::string& name, float terminator_offset,
                               const std::string& asset_name, const py::object& motion, const py::object& motion_pass) {
  const InstanceDesc d = instance_desc("add_instance", mesh, matrix, materials, object_id, name, terminator_offset,
                                       asset_name, motion, motion_pass);
  Edit edit(*this);
  return scene_.add_instance(d);
}

void PyScene::update_instance(uint32_t instance, uint32_t mesh, const py::object& matrix,
                              const std::vector<int32_t>& materials, int32_t object_id, const std::string& name,
                              float terminator_offset, const std::string& asset_name, const py::object& motion,
                              const py::object& motion_pass) {
  const InstanceDesc d = instance_desc("update_instance", mesh, matrix, materials, object_id, name, terminator_offset,
                                       asset_name, motion, motion_pass);
  Edit edit(*this);
  scene_.update_instance(instance, d);
}

void PyScene::set_instance_transform(uint32_t instance, const py::object& matrix, const py::object& motion,
                                     const py::object& motion_pass) {
  const Transform t = placement_matrix(matrix, "set_instance_transform", "");
  const std::vector<Transform> keys = transforms_from_object(motion, "instance motion");
  const std::vector<Transform> pass_keys = motion_pass_keys(motion_pass, "instance");
  Edit edit(*this);
  scene_.set_instance_transform(instance, t, keys, pass_keys);
}

void PyScene::remove_instance(uint32_t instance) {
  Edit edit(*this);
  scene_.remove_instance(instance);
}

uint32_t PyScene::add_material(const py::object& desc) {
  Edit edit(*this);  // the material's spectra and films enter the scene's tables as it is read
  return scene_.add_material(material_from_dict(desc, scene_));
}

void PyScene::replace_material(uint32_t material, const py::object& desc) {
  Edit edit(*this);
  scene_.replace_material(material, material_from_dict(desc, scene_));
}

uint32_t PyScene::add_light(const py::object& desc) {
  const LightDesc light = light_from_dict(desc);
  Edit edit(*this);
  return scene_.add_light(light);
}

void PyScene::replace_light(uint32_t index, const py::object& desc) {
  const LightDesc light = light_from_dict(desc);
  Edit edit(*this);
  scene_.replace_light(index, light);
}

void PyScene::remove_light(uint32_t index) {
  Edit edit(*this);
  scene_.remove_light(index);
}

void PyScene::set_world(const py::object& desc) {
  Edit edit(*this);  // a world program's images enter the scene's image table as it is read
  scene_.set_world(world_from_dict(desc, scene_));
}

void PyScene::set_camera(const py::object& desc) {
  const CameraDesc camera = camera_from_dict(desc);
  Edit edit(*this, kSessionViewChanged);
  scene_.set_camera(camera);
}

py::dict PyScene::render(const py::object& settings_obj, const py::object& progress, const py::object& cancel,
                         const std::string& arrays) {
  const ArrayKind kind = array_kind_from_name(arrays);
  // The concurrency contract (render/scene.h): a scene a session draws is rendering.
  if (session_) throw BusyError("render: this scene is being rendered by a RenderSession: stop() it before Scene.render()");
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
  out["combined"] = image_from_vector(kind, std::move(p.combined), {h, w, 4});
  // Passes not produced (no spectral work, or not asked for) are None.
  const py::ssize_t channels = py::ssize_t(result.film_wavelengths_nm.size());
  const bool passes = !p.rgb_part.empty();
  out["rgb_part"] = passes ? image_from_vector(kind, std::move(p.rgb_part), {h, w, 3}) : py::none();
  out["spectral_part"] = passes ? image_from_vector(kind, std::move(p.spectral_part), {h, w, 3}) : py::none();
  out["spectral_mask"] = passes ? image_from_vector(kind, std::move(p.spectral_mask), {h, w}) : py::none();
  out["spectrum"] = !p.spectrum.empty() ? image_from_vector(kind, std::move(p.spectrum), {h, w, channels}) : py::none();
  out["wavelengths_nm"] = image_from_vector(kind, std::move(result.film_wavelengths_nm), {channels});
  py::dict named;
  for (NamedPass& pass : result.named_passes) {
    named[py::str(pass.name)] = image_from_pass_pixels(kind, pass.pixels, {h, w, pass.channels()});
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

py::dict PyScene::benchmark(int threads, int repeats) {
  if (session_) throw BusyError("benchmark_rays: this scene is being rendered by a RenderSession: stop() it first");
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

py::dict PyScene::benchmark_path(const py::object& settings_obj, int repeats) {
  if (session_) throw BusyError("benchmark_path_rays: this scene is being rendered by a RenderSession: stop() it first");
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

}  // namespace morpho::bindings
