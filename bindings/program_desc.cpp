#include "program_desc.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include "base/error.h"
#include "bindings.h"
#include "numpy_arrays.h"
#include "scene_desc.h"

namespace morpho::bindings {
namespace {

template <class T>
std::vector<T> numbers(const DictReader& d, const char* key) {
  if (!d.has(key)) return {};
  if (!numpy_imported()) {  // a farm tile: a buffer or a list, read without numpy
    const std::optional<Numbers> n = numbers_from_object(d.get(key));
    if (!n || n->shape.size() != 1) d.fail(key, "must be a flat sequence of numbers");
    std::vector<T> out;
    out.reserve(n->values.size());
    for (double v : n->values) out.push_back(static_cast<T>(v));
    return out;
  }
  py::array_t<T, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(d.get(key));
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1) d.fail(key, "must be a flat sequence of numbers");
  return std::vector<T>(a.data(), a.data() + a.size());
}

std::vector<std::string> strings(const DictReader& d, const char* key) {
  if (!d.has(key)) return {};
  try {
    return py::cast<std::vector<std::string>>(d.get(key));
  } catch (const py::cast_error&) {
    d.fail(key, "must be a list of strings");
  }
}

ImageColorSpace colorspace_from_name(const DictReader& d, const std::string& what) {
  // Blender's colour space names (colorspace_settings.name) as Cycles groups them.
  const std::string name = d.get_string("colorspace", "sRGB");
  if (name == "sRGB") return ImageColorSpace::Srgb;
  if (name == "Non-Color" || name == "Raw") return ImageColorSpace::NonColor;
  if (name == "Linear" || name == "Linear ACES" || name == "XYZ" || name == "Linear ACEScg") return ImageColorSpace::Linear;
  if (name == "Filmic Log") return ImageColorSpace::FilmicLog;
  throw py::value_error(what + ": 'colorspace' is not one Morpho reads ('" + name +
                        "'; expected sRGB, Non-Color, Raw, Linear or Filmic Log)");
}

ImageAlpha alpha_from_name(const DictReader& d, const std::string& what) {
  const std::string name = d.get_string("alpha", "STRAIGHT");
  if (name == "STRAIGHT") return ImageAlpha::Straight;
  if (name == "PREMUL") return ImageAlpha::Premultiplied;
  if (name == "CHANNEL_PACKED") return ImageAlpha::ChannelPacked;
  if (name == "NONE") return ImageAlpha::None;
  throw py::value_error(what + ": 'alpha' must be STRAIGHT, PREMUL, CHANNEL_PACKED or NONE (Blender's alpha_mode)");
}

}  // namespace

ImageDesc image_from_dict(const py::handle& obj) {
  const DictReader d(obj, "image");
  ImageDesc desc;
  desc.name = d.get_string("name", "Image");
  const std::string what = "image '" + desc.name + "'";
  auto fail = [&](const char* key, const std::string& message) { throw py::value_error(what + ": '" + key + "' " + message); };
  desc.path = d.get_string("path", "");
  desc.tiles = numbers<int>(d, "tiles");
  desc.colorspace = colorspace_from_name(d, what);
  desc.alpha = alpha_from_name(d, what);
  desc.pixels_premultiplied = d.get_bool("premultiplied", false);
  if (d.has("pixels")) {
    const py::object pixels = d.get("pixels");
    ArrayView a;
    bool u8 = false;
    if (is_numpy_array(pixels)) {
      const py::array array = py::reinterpret_borrow<py::array>(pixels);
      u8 = array.dtype().is(py::dtype::of<uint8_t>());
      if (!u8 && !array.dtype().is(py::dtype::of<float>())) fail("pixels", "must be float32 or uint8");
      if (array.ndim() != 3 || !(array.flags() & py::array::c_style)) {
        fail("pixels", "must be a C-contiguous (height, width, channels) array");
      }
      a = ArrayView{array, array.data(), std::vector<py::ssize_t>(array.shape(), array.shape() + 3), size_t(array.nbytes())};
    } else if (std::optional<HeldBuffer> held = hold_buffer(pixels)) {  // a farm tile's memoryview
      u8 = held->dtype == "uint8";
      if (!u8 && held->dtype != "float32") fail("pixels", "must be float32 or uint8");
      if (held->view.ndim() != 3 || !held->c_contiguous) fail("pixels", "must be a C-contiguous (height, width, channels) array");
      a = held->view;
    } else {
      fail("pixels", "must be a numpy array (height, width, channels)");
    }
    desc.height = int(a.dim(0));
    desc.width = int(a.dim(1));
    desc.channels = int(a.dim(2));
    // Keeps the array alive as long as the image table reads it; released under the GIL.
    auto* held = new py::object(a.owner);
    desc.pixels = std::shared_ptr<const void>(held, [](const void* p) {
      py::gil_scoped_acquire gil;
      delete static_cast<const py::object*>(p);
    });
    if (u8) desc.pixels_u8 = static_cast<const uint8_t*>(a.data);
    else desc.pixels_f32 = static_cast<const float*>(a.data);
  }
  return desc;
}

std::shared_ptr<ShaderProgram> program_from_dict(const py::handle& obj, Scene* scene, const std::string& owner) {
  const DictReader d(obj, owner + " program");
  ProgramDesc desc;
  desc.op_names = strings(d, "ops");
  desc.code = numbers<int32_t>(d, "code");
  desc.stack = numbers<float>(d, "stack");
  desc.constants = numbers<float>(d, "constants");
  desc.attribute_names = strings(d, "attributes");
  std::vector<ImageDesc> images;
  if (d.has("images")) {
    for (const py::handle image : py::iter(d.get("images"))) images.push_back(image_from_dict(image));
  }
  desc.image_count = images.size();
  auto program = std::make_shared<ShaderProgram>(desc, owner);
  if (scene != nullptr) {
    std::vector<int32_t> ids;
    for (const std::string& name : desc.attribute_names) ids.push_back(scene->attribute_id(name));
    program->bind_attributes(std::move(ids));
    if (!images.empty()) {
      Images& table = scene->images();
      std::vector<int32_t> image_ids;
      for (const ImageDesc& image : images) image_ids.push_back(table.add(image));
      program->bind_images(&table, std::move(image_ids));
    }
  }
  return program;
}

void bindings_from_dict(const py::handle& obj, uint32_t element, const std::string& what, std::vector<InputBinding>& out) {
  const DictReader d(obj, what + " inputs");
  const std::pair<const char*, BoundField> fields[] = {
      {"color", BoundField::Color},          {"weight", BoundField::Weight},     {"roughness", BoundField::Roughness},
      {"anisotropy", BoundField::Anisotropy}, {"rotation", BoundField::Rotation}, {"tangent", BoundField::Tangent},
      {"normal", BoundField::Normal},         {"ior", BoundField::Ior},           {"thickness_scale", BoundField::ThicknessScale},
      {"clearcoat", BoundField::Clearcoat}};
  for (const auto& [key, field] : fields) {
    if (d.has(key)) out.push_back({element, field, d.get_int(key, 0)});
  }
}

namespace {

// Evaluates a program at points without a mesh (tests of the add-on's compiler against the core).
py::array_t<float> run_shader_program(const py::object& program_desc, const std::vector<std::pair<int, int>>& outputs,
                                      const py::object& position, const py::object& normal, const py::object& incoming,
                                      bool backfacing) {
  const std::shared_ptr<ShaderProgram> program = program_from_dict(program_desc, nullptr, "run_shader_program");
  const ArrayView p = require_array<float>(position, "position", "float32", -1, 3);
  const py::ssize_t n = p.dim(0);
  const ArrayView nn = require_array<float>(normal, "normal", "float32", n, 3);
  const ArrayView in = require_array<float>(incoming, "incoming", "float32", n, 3);
  int width = 0;
  for (const auto& [slot, w] : outputs) {
    if (slot < 0 || w < 1 || size_t(slot) + size_t(w) > program->slot_count()) throw py::value_error("outputs: slot out of range");
    width += w;
  }
  py::array_t<float> result({n, py::ssize_t(width)});
  float* r = result.mutable_data();
  const float* pp = static_cast<const float*>(p.data);
  const float* np_ = static_cast<const float*>(nn.data);
  const float* ip = static_cast<const float*>(in.data);
  std::vector<float> stack(program->stack_size());
  for (py::ssize_t i = 0; i < n; ++i) {
    ShaderGlobals ctx;
    ctx.p = Vec3(pp[3 * i], pp[3 * i + 1], pp[3 * i + 2]);
    ctx.n = ctx.ng = Vec3(np_[3 * i], np_[3 * i + 1], np_[3 * i + 2]);
    ctx.incoming = Vec3(ip[3 * i], ip[3 * i + 1], ip[3 * i + 2]);
    ctx.backfacing = backfacing;
    ctx.set_offsets();
    program->evaluate(ctx, stack.data());
    for (const auto& [slot, w] : outputs) {
      for (int k = 0; k < w; ++k) *r++ = stack[size_t(slot + k)];
    }
  }
  return result;
}

}  // namespace

void bind_shading(py::module_& m) {
  m.def(
      "shader_ops",
      []() {
        py::list out;
        for (const OpDef* op : shader_ops()) {
          py::dict d;
          d["name"] = op->name;
          d["signature"] = op->signature;
          d["reads_context"] = op->reads_context;
          py::list modes;
          for (const char* mode : op->modes) modes.append(mode);
          d["modes"] = modes;
          out.append(d);
        }
        return out;
      },
      "The shader VM's operations: name, signature (one character per argument: p parameter, f/v "
      "float/vector input slot, F/V output slot, c/n constants offset and count, i image, a "
      "attribute) and the names of their first parameter's modes.");
  m.def(
      "shader_program_info",
      [](const py::object& desc) {
        const std::shared_ptr<ShaderProgram> program = program_from_dict(desc, nullptr, "shader_program_info");
        py::dict d;
        d["instructions"] = program->instruction_count();
        d["folded"] = program->folded_count();
        d["slots"] = program->slot_count();
        py::list constant;
        for (size_t s = 0; s < program->slot_count(); ++s) constant.append(program->is_constant(int32_t(s)));
        d["constant_slots"] = constant;
        return d;
      },
      py::arg("program"), "Loads a program dict (validated, constant-folded): instruction counts and which slots are constant.");
  m.def("run_shader_program", &run_shader_program, py::arg("program"), py::arg("outputs"), py::arg("position"),
        py::arg("normal"), py::arg("incoming"), py::arg("backfacing") = false,
        "Evaluates a program dict at points off any mesh (no attributes, no images); outputs is a list of "
        "(slot, width). Returns float32 (N, sum of widths).");
}

}  // namespace morpho::bindings
