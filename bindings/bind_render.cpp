// morpho_core.Scene: build a scene from numpy arrays and dicts, edit it, render it with the GIL
// released (py_scene.h).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/error.h"
#include "base/limits.h"
#include "base/pixel_buffer.h"
#include "bindings.h"
#include "numpy_arrays.h"
#include "py_scene.h"
#include "render/cryptomatte.h"
#include "render/lights/scene_lights.h"
#include "render/lights/world_map.h"
#include "render/renderer.h"
#include "scene_desc.h"
#include "shading/held_image.h"
#include "shading/images.h"
#include "spectrum_desc.h"

namespace morpho::bindings {

void bind_render(py::module_& m) {
  py::class_<FloatBuffer>(m, "FloatBuffer", py::buffer_protocol(),
                          "float32 pixels of a render result (Scene.render(arrays='memoryview') returns them in "
                          "memoryviews): the buffer protocol without numpy.")
      .def_buffer([](FloatBuffer& b) {
        std::vector<py::ssize_t> strides(b.shape.size());
        py::ssize_t stride = sizeof(float);
        for (size_t i = b.shape.size(); i-- > 0;) {
          strides[i] = stride;
          stride *= b.shape[i];
        }
        return py::buffer_info(b.data, sizeof(float), py::format_descriptor<float>::format(), py::ssize_t(b.shape.size()),
                               b.shape, strides);
      });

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

  m.def(
      "exr_zip_prepass",
      [](const py::buffer& source, const py::buffer& destination) {
        // OpenEXR's ZIP pre-pass (ImfZip.cpp Zip::compress), for the farm's merge
        // (farm/morpho_farm/exr.py writes what Blender writes): the even bytes, then the odd
        // bytes, then each byte minus the one before plus 128, modulo 256.
        const py::buffer_info in = source.request();
        py::buffer_info out = destination.request(true);
        auto contiguous = [](const py::buffer_info& b) {
          py::ssize_t stride = b.itemsize;
          for (size_t i = b.shape.size(); i-- > 0;) {
            if (b.shape[i] > 1 && b.strides[i] != stride) return false;
            stride *= b.shape[i];
          }
          return true;
        };
        if (!contiguous(in) || !contiguous(out)) throw py::value_error("exr_zip_prepass: the buffers must be C-contiguous");
        const size_t n = size_t(in.size * in.itemsize);
        if (size_t(out.size * out.itemsize) != n) throw py::value_error("exr_zip_prepass: the two buffers differ in size");
        const auto* raw = static_cast<const uint8_t*>(in.ptr);
        auto* split = static_cast<uint8_t*>(out.ptr);
        {
          py::gil_scoped_release release;
          const size_t half = (n + 1) / 2;
          for (size_t i = 0; i < half; ++i) split[i] = raw[2 * i];
          for (size_t i = 0; i < n / 2; ++i) split[half + i] = raw[2 * i + 1];
          uint8_t previous = n ? split[0] : 0;
          for (size_t i = 1; i < n; ++i) {
            const uint8_t value = split[i];
            split[i] = uint8_t(value - previous + 128);
            previous = value;
          }
        }
      },
      py::arg("source"), py::arg("destination"),
      "OpenEXR's ZIP pre-pass of `source`'s bytes (even bytes, odd bytes, then delta + 128) into the writable "
      "`destination` of the same size: what exr.py deflates, in C instead of numpy.");
  m.def(
      "exr_paste_rows",
      [](const py::buffer& rows, int first, int channels, int width, const py::list& pieces) {
        // The farm's merge (farm/morpho_farm/merge_render.py) without numpy: its tiles' pixels
        // pasted into one ZIP chunk of the file's layout, non-finite values as 0.
        py::buffer_info out = rows.request(true);
        if (out.itemsize != sizeof(float) || out.format != py::format_descriptor<float>::format() || channels < 1 ||
            width < 1 || out.size % (int64_t(channels) * width) != 0) {
          throw py::value_error("exr_paste_rows: 'rows' must be a writable float32 buffer of rows x channels x width");
        }
        const int count = int(out.size / (int64_t(channels) * width));
        auto* target = static_cast<float*>(out.ptr);
        std::fill_n(target, size_t(out.size), 0.0f);
        uint64_t non_finite = 0;
        for (const py::handle& item : pieces) {
          const auto piece = item.cast<py::tuple>();
          if (piece.size() != 7) throw py::value_error("exr_paste_rows: a piece is (y0, y1, x0, x1, pixels, bottom_up, places)");
          const int y0 = piece[0].cast<int>(), y1 = piece[1].cast<int>(), x0 = piece[2].cast<int>(), x1 = piece[3].cast<int>();
          const py::buffer_info in = piece[4].cast<py::buffer>().request();
          const bool bottom_up = piece[5].cast<bool>();
          const auto places = piece[6].cast<std::vector<std::pair<int, int>>>();
          const int h = y1 - y0, w = x1 - x0;
          if (in.itemsize != sizeof(float) || in.format != py::format_descriptor<float>::format() || in.ndim != 3 ||
              in.shape[0] != h || in.shape[1] != w || x0 < 0 || x1 > width || h < 0 || w < 0 ||
              in.strides[2] != sizeof(float) || in.strides[1] != in.shape[2] * py::ssize_t(sizeof(float)) ||
              in.strides[0] != in.shape[1] * in.strides[1]) {
            throw py::value_error("exr_paste_rows: a piece's pixels must be a C-contiguous float32 (y1 - y0, x1 - x0, C) buffer "
                                  "inside the frame's width");
          }
          const int c = int(in.shape[2]);
          for (const auto& [place, channel] : places) {
            if (place < 0 || place >= channels || channel < 0 || channel >= c) {
              throw py::value_error("exr_paste_rows: a place or channel is out of range");
            }
          }
          const auto* pixels = static_cast<const float*>(in.ptr);
          const int top = std::max(first, y0), bottom = std::min(first + count, y1);
          for (int y = top; y < bottom; ++y) {
            const int r = bottom_up ? h - 1 - (y - y0) : y - y0;
            const float* source = pixels + size_t(r) * size_t(w) * size_t(c);
            for (const auto& [place, channel] : places) {
              float* to = target + (size_t(y - first) * size_t(channels) + size_t(place)) * size_t(width) + size_t(x0);
              for (int x = 0; x < w; ++x) {
                const float v = source[size_t(x) * size_t(c) + size_t(channel)];
                const bool finite = std::isfinite(v);
                non_finite += finite ? 0 : 1;
                to[x] = finite ? v : 0.0f;
              }
            }
          }
        }
        return non_finite;
      },
      py::arg("rows"), py::arg("first"), py::arg("channels"), py::arg("width"), py::arg("pieces"),
      "Zeroes `rows` (a writable float32 buffer: n rows x `channels` x `width`, an EXR chunk's layout, rows from "
      "`first`) and pastes into it the rows of each piece (y0, y1, x0, x1, pixels: a C-contiguous float32 (y1 - y0, "
      "x1 - x0, C) buffer, bottom_up: its rows stored from the bottom, places: [(channel place in the file, channel of "
      "pixels)]) that fall in it, non-finite values as 0; returns how many were not finite. The farm's merge, in C "
      "instead of numpy.");
  m.def("cryptomatte_hash", [](const std::string& name) { return murmur_hash3_32(name); }, py::arg("name"),
        "MurmurHash3_x86_32 (seed 0) of a name: its Cryptomatte hash (the manifest's hex value).");
  m.def("cryptomatte_id", [](const std::string& name) { return cryptomatte_id(name); }, py::arg("name"),
        "The float a Cryptomatte channel stores for a name (the hash's bits, exponent kept finite).");
  m.def("cryptomatte_metadata_prefix", [](const std::string& layer) { return cryptomatte_metadata_prefix(layer); },
        py::arg("layer_name"), "'cryptomatte/<7 hex digits>/' for a layer such as 'ViewLayer.CryptoObject'.");
  m.def(
      "keep_world_map",
      [](uint64_t key, int width, const py::object& cells) {
        if (width < 2) throw py::value_error("keep_world_map: 'width' must be at least 2");
        const ArrayView view = require_array<float>(cells, "cells", "float32", width / 2, width);
        const float* values = static_cast<const float*>(view.data);
        std::vector<float> copied(values, values + size_t(width / 2) * size_t(width));
        try {
          keep_world_map(key, std::make_shared<const WorldMap>(width, std::move(copied)));
        } catch (const std::invalid_argument& error) {
          throw py::value_error(std::string("keep_world_map: ") + error.what());
        }
      },
      py::arg("key"), py::arg("width"), py::arg("cells"),
      "Keeps a world importance map (Scene.world_map's 'key', 'width' and 'cells': float32 (width / 2, width), "
      "numpy or a read-only buffer) as if this process had built it: a render whose world has that key reads it "
      "instead of evaluating the world (a farm tile, from its frame's export).");
  m.def(
      "keep_image_levels",
      [](const std::string& key, int channels, int colorspace, int alpha, bool associated, const py::list& levels) {
        if (channels < 1 || channels > 4) throw py::value_error("keep_image_levels: 'channels' must be 1 to 4");
        if (colorspace < 0 || colorspace > int(ImageColorSpace::NonColor) || alpha < 0 || alpha > int(ImageAlpha::None)) {
          throw py::value_error("keep_image_levels: unknown 'colorspace' or 'alpha'");
        }
        if (levels.empty()) throw py::value_error("keep_image_levels: no levels");
        auto held = std::make_shared<HeldImage>();
        held->meaning = {channels, ImageColorSpace(colorspace), ImageAlpha(alpha), associated};
        py::list owners;
        for (size_t m = 0; m < levels.size(); ++m) {
          const py::sequence level = levels[m].cast<py::sequence>();
          if (level.size() != 3) throw py::value_error("keep_image_levels: a level is (width, height, texels)");
          const int width = level[0].cast<int>(), height = level[1].cast<int>();
          const py::object texels = level[2];
          const std::string format = py::str(texels.attr("format")).cast<std::string>();
          const bool u8 = format == "B" || format == "<B" || format == "=B";
          if (m == 0) held->levels_u8 = u8;
          if (width < 1 || height < 1 || u8 != held->levels_u8) throw py::value_error("keep_image_levels: bad level");
          const ArrayView view = u8 ? require_array<uint8_t>(texels, "texels", "uint8", height, py::ssize_t(width) * channels)
                                    : require_array<float>(texels, "texels", "float32", height, py::ssize_t(width) * channels);
          HeldImage::Level l;
          l.width = width, l.height = height;
          if (u8) l.texels_u8 = static_cast<const uint8_t*>(view.data);
          else l.texels_f32 = static_cast<const float*>(view.data);
          held->levels.push_back(l);
          owners.append(view.owner);
        }
        // Keeps the buffers (a tile's read-only map of its export) alive; released under the GIL.
        auto* owner = new py::object(std::move(owners));
        held->owner = std::shared_ptr<const void>(owner, [](const void* p) {
          py::gil_scoped_acquire gil;
          delete static_cast<const py::object*>(p);
        });
        keep_held_image(key, std::move(held));
      },
      py::arg("key"), py::arg("channels"), py::arg("colorspace"), py::arg("alpha"), py::arg("associated"), py::arg("levels"),
      "Keeps an image's every MIP level (Scene.held_images' entries: 'key' its version, the texel meaning, 'levels' "
      "[(width, height, texels: float32 or uint8 (height, width x channels), numpy or a read-only buffer)]) so that "
      "a scene adding the image of that version reads them instead of loading OpenImageIO (a farm tile, from its "
      "frame's export): the lookups are the image table's held-level reads, bit for bit.");
  m.def("world_maps_built", [] { return world_maps_built(); },
        "How many world importance maps this process has built by evaluating a world (keep_world_map's do not count).");
  // Frame-sized buffers freed by a render are kept for the next render of the same size
  // (base/pixel_buffer.h): what a process holds between renders, and the way to give it back.
  m.def("kept_buffer_bytes", [] { return pixel_buffer_cache::cached_bytes(); },
        "Bytes of freed frame and pass buffers kept for the next render of the same size.");
  m.def("release_kept_buffers", [] { pixel_buffer_cache::release_beyond(0); },
        "Frees the kept frame and pass buffers (the next render faults in fresh pages instead).");
  m.def(
      "set_kept_buffer_limit", [](size_t bytes) { return pixel_buffer_cache::set_limit(bytes); }, py::arg("bytes"),
      "At most this many bytes of freed buffers are kept (the oldest freed first; 0 keeps none); returns the "
      "previous limit.");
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

  py::class_<PyScene>(m, "Scene",
                      "A scene built from plain data (numpy arrays and dicts); see docs/ARCHITECTURE.md. While a "
                      "RenderSession renders it, every edit pauses the session for its duration.")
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
      .def("replace_mesh", &PyScene::replace_mesh, py::arg("mesh"), py::arg("name"), py::arg("vertices"),
           py::arg("triangles"), py::arg("corner_normals") = py::none(), py::arg("corner_uvs") = py::none(),
           py::arg("material_indices") = py::none(), py::arg("attributes") = py::none(),
           py::arg("texture_space") = py::none(), py::arg("motion_vertices") = py::none(),
           "Replaces a mesh's arrays (the arguments of add_mesh); its instances stay. Rebuilds that mesh's BVH only.")
      .def("remove_mesh", &PyScene::remove_mesh, py::arg("mesh"),
           "Frees a mesh no instance uses any more; its id is reused by add_mesh.")
      .def("add_instance", &PyScene::add_instance, py::arg("mesh"), py::arg("matrix"),
           py::arg("materials") = std::vector<int32_t>{}, py::arg("object_id") = 0, py::arg("name") = "",
           py::arg("terminator_offset") = 0.1f, py::arg("asset_name") = "", py::arg("motion") = py::none(),
           py::arg("motion_pass") = py::none(),
           "Places a mesh with a 4x4 world-from-object matrix; materials maps slots to material ids. name and "
           "asset_name (the top-most parent's name; empty: name) give the Cryptomatte IDs. motion: "
           "world-from-object matrices at 2..129 times evenly spaced over the shutter (motion blur), or None. "
           "motion_pass: world-from-object at the previous and the next frame (the Vector pass), or None. "
           "Returns the instance id.")
      .def("update_instance", &PyScene::update_instance, py::arg("instance"), py::arg("mesh"), py::arg("matrix"),
           py::arg("materials") = std::vector<int32_t>{}, py::arg("object_id") = 0, py::arg("name") = "",
           py::arg("terminator_offset") = 0.1f, py::arg("asset_name") = "", py::arg("motion") = py::none(),
           py::arg("motion_pass") = py::none(),
           "Changes everything about an instance (the arguments of add_instance, checked as there), keeping its id.")
      .def("set_instance_transform", &PyScene::set_instance_transform, py::arg("instance"), py::arg("matrix"),
           py::arg("motion") = py::none(), py::arg("motion_pass") = py::none(),
           "Moves an instance (its matrix, motion keys and Vector-pass keys; None: none): no mesh BVH is rebuilt, "
           "only the top level over the instances.")
      .def("remove_instance", &PyScene::remove_instance, py::arg("instance"),
           "Removes an instance; its id is reused by add_instance.")
      .def("add_material", &PyScene::add_material, py::arg("desc"),
           "Adds a material (a dict with a list of elements); returns its id.")
      .def("replace_material", &PyScene::replace_material, py::arg("material"), py::arg("desc"),
           "Replaces a material in place (its instances keep it); spectra and films nothing uses are dropped.")
      .def("add_light", &PyScene::add_light, py::arg("desc"), "Adds a light; returns its index.")
      .def("replace_light", &PyScene::replace_light, py::arg("light"), py::arg("desc"))
      .def("remove_light", &PyScene::remove_light, py::arg("light"), "Removes a light; later lights move down by one.")
      .def("set_world", &PyScene::set_world, py::arg("desc"))
      .def("set_camera", &PyScene::set_camera, py::arg("desc"))
      .def("warnings", [](PyScene& s) { return s.scene().warnings(); },
           "Problems that do not stop a render: skipped degenerate or non-finite triangles, no lights, ...")
      .def("counts", [](PyScene& s) {
             py::dict out;
             out["meshes"] = s.scene().num_meshes();
             out["instances"] = s.scene().num_instances();
             out["lights"] = s.scene().num_lights();
             out["spectra"] = s.scene().spectra_table_size();
             out["films"] = s.scene().films_table_size();
             const EmbreeScene* bvh = s.scene().embree_if_prepared();
             out["mesh_bvh_builds"] = bvh ? bvh->mesh_builds() : 0;
             out["top_level_commits"] = bvh ? bvh->top_commits() : 0;
             return out;
           },
           "What the scene holds, and how many BVHs it built (tells what an edit rebuilt).")
      .def_property_readonly("rendering", [](PyScene& s) { return s.scene().rendering(); },
                             "True while render() or benchmark_rays() runs (edits then raise RuntimeError) or a "
                             "RenderSession's wave reads the scene (edits then pause the session).")
      .def("render", &PyScene::render, py::arg("settings") = py::none(), py::arg("progress") = py::none(),
           py::arg("cancel") = py::none(), py::kw_only(), py::arg("arrays") = "numpy",
           "Renders with the GIL released. Returns float32 passes, row 0 at the top: 'combined' (H, W, 4), "
           "'rgb_part' and 'spectral_part' (H, W, 3), 'spectral_mask' (H, W), 'spectrum' (H, W, C) at "
           "'wavelengths_nm' (C,), 'passes' ({Blender pass name: (H, W, C)} for settings 'passes'), "
           "'cryptomatte' ({type: manifest JSON}), 'region' ([x0, y0, x1, y1]: the part of the frame the images hold), plus 'stats' (dict), 'warnings' (list of str: clamped settings, dropped "
           "or clamped samples) and 'cancelled' (bool). arrays='memoryview' returns the images as float32 memoryviews of the "
           "same shapes (no numpy needed). progress(done_tiles, total_tiles) and cancel() -> bool are called on "
           "this thread; what they raise stops the render and propagates. The scene is locked while it renders: edits and "
           "a second render raise RuntimeError.")
      .def(
          "world_map",
          [](PyScene& s, const py::object& settings_obj, const std::string& arrays) -> py::object {
            const ArrayKind kind = array_kind_from_name(arrays);
            const RenderSettings settings = settings_from_dict(settings_obj);
            Scene& scene = s.scene();
            // What the path integrator's lights build (scene_lights.cpp), and only where they would.
            if (settings.integrator != IntegratorKind::Path || !settings.world_lighting ||
                settings.world_map_resolution <= 0 || scene.world_program() == nullptr) {
              return py::none();
            }
            uint64_t key = 0;
            std::shared_ptr<const WorldMap> map;
            {
              const Scene::RenderScope scope(scene, "world_map");
              py::gil_scoped_release release;
              scene.check_meshes();
              scene.ensure_prepared();  // the camera: the map's origin
              scene.prepare_shading(settings);
              map = scene_world_map(scene, settings.world_map_resolution, &key);
            }
            if (!map) return py::none();
            py::dict out;
            out["key"] = key;
            out["width"] = map->width();
            std::vector<float> cells = map->cells();
            out["cells"] = image_from_vector(kind, std::move(cells), {map->height(), map->width()});
            return out;
          },
          py::arg("settings") = py::none(), py::kw_only(), py::arg("arrays") = "numpy",
          "The world's importance map as render(settings) builds it (None where it builds none: a world without "
          "a node program, world lighting off, Map Resolution 0, or not the path integrator): {'key': the hash of "
          "what it is made from, 'width': W, 'cells': float32 (W / 2, W)}. A farm's export builds it once and its "
          "tiles give it to keep_world_map, so no tile evaluates the world again.")
      .def(
          "held_images",
          [](PyScene& s, const py::object& settings_obj) -> py::object {
            const RenderSettings settings = settings_from_dict(settings_obj);
            Scene& scene = s.scene();
            std::vector<std::shared_ptr<const HeldImage>> held;
            std::vector<std::string> keys;
            bool whole = true;
            {
              const Scene::RenderScope scope(scene, "held_images");
              py::gil_scoped_release release;
              scene.check_meshes();
              scene.ensure_prepared();
              scene.prepare_shading(settings);  // the limit, and with it which levels the table holds
              const Images* images = scene.image_table();
              for (size_t id = 0; whole && images != nullptr && id < images->size(); ++id) {
                held.push_back(images->held_image(int32_t(id)));
                keys.push_back(images->version(int32_t(id)));
                whole = held.back() != nullptr;
              }
            }
            if (!whole) return py::none();
            py::list out;
            for (size_t i = 0; i < held.size(); ++i) {
              const HeldImage& h = *held[i];
              py::list levels;
              for (const HeldImage::Level& l : h.levels) {
                const std::vector<py::ssize_t> shape{l.height, py::ssize_t(l.width) * h.meaning.channels};
                py::object texels = h.levels_u8 ? py::object(py::array_t<uint8_t>(shape, l.texels_u8))
                                                : py::object(py::array_t<float>(shape, l.texels_f32));
                levels.append(py::make_tuple(l.width, l.height, texels));
              }
              py::dict d;
              d["key"] = keys[i];
              d["channels"] = h.meaning.channels;
              d["colorspace"] = int(h.meaning.colorspace);
              d["alpha"] = int(h.meaning.alpha);
              d["associated"] = h.meaning.associated;
              d["levels"] = levels;
              out.append(d);
            }
            return out;
          },
          py::arg("settings") = py::none(),
          "The scene's images with every MIP level as the image table holds them for render(settings) (a list of "
          "keep_image_levels' arguments, numpy arrays; [] without images), or None when some image is not held whole "
          "(a larger image, a smaller texture limit, UDIM). A farm's export writes them beside the scene so that its "
          "tiles, given them through keep_image_levels, never load OpenImageIO for them.")
      .def("benchmark_rays", &PyScene::benchmark, py::arg("threads") = 0, py::arg("repeats") = 5,
           "Primary and shadow ray rates of Morpho's own stages and of a bare Embree loop on the same rays.")
      .def("benchmark_path_rays", &PyScene::benchmark_path, py::arg("settings") = py::none(), py::arg("repeats") = 3,
           "The render's rays per second (path integrator, shading included) and bare Embree's on the same "
           "recorded rays (rtcIntersect1 / rtcOccluded1, same threads).");
}

}  // namespace morpho::bindings
