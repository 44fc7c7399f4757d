// Checks on array arguments: dtype, shape and layout, with errors that name the argument.
// Arrays that pass are used in place (no copy).
//
// An array is a numpy array or any other object with the buffer protocol (PEP 3118: a
// memoryview of a mapped file, ...). pybind11's numpy checks import numpy, 0.15-0.2 CPU s in a
// fresh interpreter, which a farm tile (farm/morpho_farm/tile_render.py) does not otherwise
// need: without numpy imported no object can be a numpy array, so every check asks
// numpy_imported() first and reads other objects through the buffer protocol.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "render/pass_pixels.h"

#include <optional>
#include <string>
#include <vector>

namespace morpho::bindings {

namespace py = pybind11;

// Whether this interpreter has imported numpy (never imports it).
inline bool numpy_imported() { return PyDict_GetItemString(PyImport_GetModuleDict(), "numpy") != nullptr; }
inline bool is_numpy_array(const py::handle& h) { return numpy_imported() && py::isinstance<py::array>(h); }

inline std::string shape_string(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}
inline std::string shape_string(const py::array& a) {
  return shape_string(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
}

inline std::string dtype_string(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// The numpy name of a buffer item format (PEP 3118 struct syntax: "f", "<f", "=I", ...), e.g.
// "float32"; big-endian formats get a '>' in front ("the bytes are not this machine's order"),
// anything else is returned as "'<format>'".
std::string dtype_name_of_format(const char* format, py::ssize_t itemsize);

template <class T>
constexpr const char* dtype_name() {
  if constexpr (std::is_same_v<T, float>) return "float32";
  else if constexpr (std::is_same_v<T, double>) return "float64";
  else if constexpr (std::is_same_v<T, uint32_t>) return "uint32";
  else if constexpr (std::is_same_v<T, int32_t>) return "int32";
  else if constexpr (std::is_same_v<T, uint8_t>) return "uint8";
  else static_assert(sizeof(T) == 0, "no dtype name");
}

// An array argument as the core reads it: its memory and shape, and `owner`, the Python object
// that keeps that memory alive and unchanged (the numpy array itself, or a capsule holding the
// buffer the exporter gave: a memoryview's memory cannot move or be resized while it is held).
struct ArrayView {
  py::object owner;
  const void* data = nullptr;
  std::vector<py::ssize_t> shape;
  size_t nbytes = 0;

  py::ssize_t ndim() const { return py::ssize_t(shape.size()); }
  py::ssize_t dim(size_t i) const { return shape[i]; }
};

// A C-contiguous buffer of an object that is not a numpy array, held (PyBUF_RECORDS_RO) until
// the view's owner is released, its item format named as numpy names it; nullopt for an object
// without the buffer protocol. `name` words the errors.
struct HeldBuffer {
  ArrayView view;
  std::string dtype;  // dtype_name_of_format
  bool readonly = true;
  bool c_contiguous = true;
};
std::optional<HeldBuffer> hold_buffer(const py::handle& obj);

// `columns` of -1 means a 1-D array; rows of -1 means any; columns -2: 1 to 4 columns
// (attributes). Returns the array in place (no copy). A buffer that is not a numpy array must
// be read-only (memoryview.toreadonly()): the core reads it at every render.
ArrayView require_array(const py::object& obj, const char* name, const char* expected_dtype, const char* want_dtype,
                        py::ssize_t rows, py::ssize_t columns);
template <class T>
ArrayView require_array(const py::object& obj, const char* name, const char* expected_dtype, py::ssize_t rows,
                        py::ssize_t columns) {
  return require_array(obj, name, expected_dtype, dtype_name<T>(), rows, columns);
}

// True when the bytes just past the array's end belong to the same allocation (the array is
// a view into a larger base: a numpy array's `base`, a memoryview's `obj`, e.g. a mapped
// file), so Embree may read a little beyond the last element.
bool has_readable_tail(const ArrayView& a, size_t extra_bytes);

// The numbers of `obj` with its shape, row-major: a buffer of any real or integer format
// (not a numpy array) or nested sequences of real numbers, rectangular; nullopt for anything
// else. What reads small arrays (matrices, program constants) without numpy.
struct Numbers {
  std::vector<py::ssize_t> shape;
  std::vector<double> values;
};
std::optional<Numbers> numbers_from_object(const py::handle& obj);

// A float32 numpy array that owns `values` (moved, not copied).
template <class Allocator>
py::array_t<float> array_from_vector(std::vector<float, Allocator>&& values, std::vector<py::ssize_t> shape) {
  using Vector = std::vector<float, Allocator>;
  auto* owned = new Vector(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<Vector*>(p); });
  return py::array_t<float>(shape, owned->data(), free_when_done);
}

// float32 pixels owned by the core's result, exposed through the buffer protocol
// (morpho_core.FloatBuffer, bind_render.cpp): what Scene.render(arrays="memoryview") returns
// inside a memoryview, for a process that does not import numpy.
struct FloatBuffer {
  std::shared_ptr<void> holder;
  float* data = nullptr;
  std::vector<py::ssize_t> shape;
};

template <class Allocator>
py::object memoryview_from_vector(std::vector<float, Allocator>&& values, std::vector<py::ssize_t> shape) {
  auto owned = std::make_shared<std::vector<float, Allocator>>(std::move(values));
  FloatBuffer buffer{owned, owned->data(), std::move(shape)};
  return py::memoryview(py::cast(std::move(buffer)));
}

// The render's images as numpy arrays (the default) or memoryviews.
enum class ArrayKind { Numpy, Memoryview };
ArrayKind array_kind_from_name(const std::string& name);

// A resolved pass (render/pass_pixels.h): its array keeps the pass film's block alive.
inline py::object image_from_pass_pixels(ArrayKind kind, const PassPixels& pixels, std::vector<py::ssize_t> shape) {
  if (kind == ArrayKind::Memoryview) {
    FloatBuffer buffer{std::shared_ptr<void>(pixels.block()), pixels.data(), std::move(shape)};
    return py::memoryview(py::cast(std::move(buffer)));
  }
  auto* owner = new std::shared_ptr<PixelBuffer>(pixels.block());
  py::capsule free_when_done(owner, [](void* p) { delete static_cast<std::shared_ptr<PixelBuffer>*>(p); });
  return py::array_t<float>(shape, pixels.data(), free_when_done);
}
template <class Allocator>
py::object image_from_vector(ArrayKind kind, std::vector<float, Allocator>&& values, std::vector<py::ssize_t> shape) {
  if (kind == ArrayKind::Memoryview) return memoryview_from_vector(std::move(values), std::move(shape));
  return array_from_vector(std::move(values), std::move(shape));
}

}  // namespace morpho::bindings
