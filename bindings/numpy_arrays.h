// Checks on numpy arguments: dtype, shape and layout, with errors that name the argument.
// Arrays that pass are used in place (no copy).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace morpho::bindings {

namespace py = pybind11;

inline std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

inline std::string dtype_string(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// `columns` of -1 means a 1-D array; rows of -1 means any. Returns the array itself (no copy).
template <class T>
py::array require_array(const py::object& obj, const char* name, const char* expected_dtype, py::ssize_t rows,
                        py::ssize_t columns) {
  if (!py::isinstance<py::array>(obj)) {
    throw py::value_error(std::string(name) + ": expected a numpy array of " + expected_dtype + ", got " +
                          py::str(py::type::of(obj).attr("__name__")).cast<std::string>());
  }
  py::array a = py::reinterpret_borrow<py::array>(obj);
  if (!py::isinstance<py::array_t<T>>(a) || !a.dtype().is(py::dtype::of<T>())) {
    throw py::value_error(std::string(name) + ": expected dtype " + expected_dtype + ", got " + dtype_string(a) +
                          " (convert with .astype(np." + expected_dtype + "))");
  }
  // columns == -2: any number of columns from 1 to 4 (attributes).
  const py::ssize_t want_ndim = columns == -1 ? 1 : 2;
  const bool columns_ok = columns >= 0 ? a.ndim() == 2 && a.shape(1) == columns
                                       : columns != -2 || (a.ndim() == 2 && a.shape(1) >= 1 && a.shape(1) <= 4);
  if (a.ndim() != want_ndim || (rows >= 0 && a.shape(0) != rows) || !columns_ok) {
    std::string want = "(" + (rows >= 0 ? std::to_string(rows) : std::string("N")) +
                       (columns >= 0 ? ", " + std::to_string(columns) + ")" : columns == -2 ? ", 1..4)" : ",)");
    throw py::value_error(std::string(name) + ": expected shape " + want + ", got " + shape_string(a));
  }
  if (!(a.flags() & py::array::c_style)) {
    throw py::value_error(std::string(name) + ": must be C-contiguous (use np.ascontiguousarray)");
  }
  return a;
}

// True when the bytes just past the array's end belong to the same allocation (the array is
// a view into a larger base array), so Embree may read a little beyond the last element.
inline bool has_readable_tail(const py::array& a, size_t extra_bytes) {
  const char* begin = static_cast<const char*>(a.data());
  const char* end = begin + a.nbytes();
  py::object base = a.attr("base");
  while (!base.is_none() && py::isinstance<py::array>(base)) {
    py::array b = py::reinterpret_borrow<py::array>(base);
    const char* b_begin = static_cast<const char*>(b.data());
    if ((b.flags() & py::array::c_style) && b_begin <= begin && end + extra_bytes <= b_begin + b.nbytes()) return true;
    base = b.attr("base");
  }
  return false;
}

// A float32 numpy array that owns `values` (moved, not copied).
template <class Allocator>
py::array_t<float> array_from_vector(std::vector<float, Allocator>&& values, std::vector<py::ssize_t> shape) {
  using Vector = std::vector<float, Allocator>;
  auto* owned = new Vector(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<Vector*>(p); });
  return py::array_t<float>(shape, owned->data(), free_when_done);
}

}  // namespace morpho::bindings
