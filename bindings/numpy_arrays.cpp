#include "numpy_arrays.h"

#include <cstring>

namespace morpho::bindings {

std::string dtype_name_of_format(const char* format, py::ssize_t itemsize) {
  std::string f = format ? format : "B";
  std::string order;
  // '@' and '=' are native; '<' is little-endian with standard sizes (x86-64 is little-endian;
  // the size is the buffer's itemsize either way); '>' and '!' are big-endian.
  if (!f.empty() && (f[0] == '@' || f[0] == '=' || f[0] == '<' || f[0] == '>' || f[0] == '!')) {
    if (f[0] == '>' || f[0] == '!') order = ">";
    f = f.substr(1);
  }
  if (f.size() != 1) return "'" + std::string(format ? format : "") + "'";
  const std::string bits = std::to_string(8 * itemsize);
  const char c = f[0];
  if (c == '?') return order + "bool";
  if (std::strchr("efd", c)) return order + "float" + bits;
  if (std::strchr("bhilqn", c)) return order + "int" + bits;
  if (std::strchr("BHILQN", c)) return order + "uint" + bits;
  return "'" + std::string(format) + "'";
}

std::optional<HeldBuffer> hold_buffer(const py::handle& obj) {
  if (!PyObject_CheckBuffer(obj.ptr())) return std::nullopt;
  auto* view = new Py_buffer;
  if (PyObject_GetBuffer(obj.ptr(), view, PyBUF_RECORDS_RO) != 0) {
    delete view;
    PyErr_Clear();
    return std::nullopt;
  }
  HeldBuffer held;
  held.view.owner = py::capsule(view, [](void* p) {
    auto* v = static_cast<Py_buffer*>(p);
    PyBuffer_Release(v);
    delete v;
  });
  held.view.data = view->buf;
  held.view.shape.assign(view->shape, view->shape + view->ndim);
  held.view.nbytes = size_t(view->len);
  held.dtype = dtype_name_of_format(view->format, view->itemsize);
  held.readonly = view->readonly != 0;
  held.c_contiguous = PyBuffer_IsContiguous(view, 'C') != 0;
  return held;
}

namespace {

std::string type_name(const py::handle& obj) { return py::str(py::type::of(obj).attr("__name__")).cast<std::string>(); }

void check_shape(const std::vector<py::ssize_t>& shape, const char* name, py::ssize_t rows, py::ssize_t columns) {
  const size_t want_ndim = columns == -1 ? 1 : 2;
  const bool columns_ok = columns >= 0 ? shape.size() == 2 && shape[1] == columns
                                       : columns != -2 || (shape.size() == 2 && shape[1] >= 1 && shape[1] <= 4);
  if (shape.size() != want_ndim || (rows >= 0 && shape[0] != rows) || !columns_ok) {
    std::string want = "(" + (rows >= 0 ? std::to_string(rows) : std::string("N")) +
                       (columns >= 0 ? ", " + std::to_string(columns) + ")" : columns == -2 ? ", 1..4)" : ",)");
    throw py::value_error(std::string(name) + ": expected shape " + want + ", got " + shape_string(shape));
  }
}

}  // namespace

ArrayView require_array(const py::object& obj, const char* name, const char* expected_dtype, const char* want_dtype,
                        py::ssize_t rows, py::ssize_t columns) {
  if (is_numpy_array(obj)) {
    py::array a = py::reinterpret_borrow<py::array>(obj);
    if (dtype_string(a) != want_dtype) {
      throw py::value_error(std::string(name) + ": expected dtype " + expected_dtype + ", got " + dtype_string(a) +
                            " (convert with .astype(np." + expected_dtype + "))");
    }
    const std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
    check_shape(shape, name, rows, columns);
    if (!(a.flags() & py::array::c_style)) {
      throw py::value_error(std::string(name) + ": must be C-contiguous (use np.ascontiguousarray)");
    }
    return ArrayView{a, a.data(), shape, size_t(a.nbytes())};
  }
  std::optional<HeldBuffer> held = hold_buffer(obj);
  if (!held) {
    throw py::value_error(std::string(name) + ": expected a numpy array of " + expected_dtype + ", got " + type_name(obj));
  }
  if (held->dtype != want_dtype) {
    throw py::value_error(std::string(name) + ": expected dtype " + expected_dtype + ", got " + held->dtype + " (a " +
                          type_name(obj) + ")");
  }
  check_shape(held->view.shape, name, rows, columns);
  if (!held->c_contiguous) throw py::value_error(std::string(name) + ": must be C-contiguous");
  if (!held->readonly) {
    throw py::value_error(std::string(name) + ": a writable " + type_name(obj) +
                          " cannot be read in place (the core reads it at every render): pass a numpy array or a "
                          "read-only buffer (memoryview.toreadonly())");
  }
  return held->view;
}

bool has_readable_tail(const ArrayView& a, size_t extra_bytes) {
  const char* begin = static_cast<const char*>(a.data);
  const char* end = begin + a.nbytes;
  // The owner is the array, or the capsule of a held buffer: the exporter is the view's obj.
  py::object object = a.owner;
  if (py::isinstance<py::capsule>(object)) {
    auto* view = static_cast<Py_buffer*>(py::reinterpret_borrow<py::capsule>(object).get_pointer());
    object = view->obj ? py::reinterpret_borrow<py::object>(view->obj) : py::object(py::none());
  }
  for (int depth = 0; depth < 16 && !object.is_none(); ++depth) {
    const char* attribute = py::hasattr(object, "base") ? "base" : py::hasattr(object, "obj") ? "obj" : nullptr;
    if (attribute == nullptr) return false;
    py::object base = object.attr(attribute);
    if (base.is_none() || base.ptr() == object.ptr()) return false;
    Py_buffer whole;
    if (PyObject_CheckBuffer(base.ptr()) && PyObject_GetBuffer(base.ptr(), &whole, PyBUF_SIMPLE) == 0) {
      const char* b_begin = static_cast<const char*>(whole.buf);
      const bool inside = b_begin <= begin && end + extra_bytes <= b_begin + whole.len;
      PyBuffer_Release(&whole);
      if (inside) return true;
    } else {
      PyErr_Clear();
    }
    object = base;
  }
  return false;
}

namespace {

// A buffer item as a double; false for a format that is not a real or integer number.
bool read_item(const char* format, const char* at, double& out) {
  std::string f = format ? format : "B";
  if (!f.empty() && (f[0] == '@' || f[0] == '=' || f[0] == '<')) f = f.substr(1);
  if (f.size() != 1) return false;
  switch (f[0]) {
    case 'f': { float v; std::memcpy(&v, at, 4); out = v; return true; }
    case 'd': { double v; std::memcpy(&v, at, 8); out = v; return true; }
    case 'b': out = double(*reinterpret_cast<const int8_t*>(at)); return true;
    case 'B': out = double(*reinterpret_cast<const uint8_t*>(at)); return true;
    case 'h': { int16_t v; std::memcpy(&v, at, 2); out = v; return true; }
    case 'H': { uint16_t v; std::memcpy(&v, at, 2); out = v; return true; }
    case 'i': { int32_t v; std::memcpy(&v, at, 4); out = v; return true; }
    case 'I': { uint32_t v; std::memcpy(&v, at, 4); out = v; return true; }
    case 'l': case 'q': { int64_t v; std::memcpy(&v, at, 8); out = double(v); return true; }
    case 'L': case 'Q': { uint64_t v; std::memcpy(&v, at, 8); out = double(v); return true; }
    default: return false;
  }
}

bool real_number(const py::handle& v) {
  return !py::isinstance<py::str>(v) && !py::isinstance<py::bytes>(v) && PyNumber_Check(v.ptr()) &&
         !PyComplex_Check(v.ptr()) && !PyObject_CheckBuffer(v.ptr());
}

// Nested sequences: appends the numbers, records the shape at `depth` (false when ragged or
// not numbers).
bool read_nested(const py::handle& obj, size_t depth, Numbers& out) {
  if (real_number(obj)) {
    if (depth != out.shape.size()) return false;
    const double v = PyFloat_AsDouble(obj.ptr());
    if (v == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      return false;
    }
    out.values.push_back(v);
    return true;
  }
  if (py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj) || py::isinstance<py::dict>(obj) ||
      !PySequence_Check(obj.ptr())) {
    return false;
  }
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  const py::ssize_t n = py::ssize_t(py::len(seq));
  if (depth == out.shape.size()) {
    if (!out.values.empty() || depth > 8) return false;  // a sequence where a number was before
    out.shape.push_back(n);
  } else if (depth > out.shape.size() || out.shape[depth] != n) {
    return false;
  }
  for (py::ssize_t i = 0; i < n; ++i) {
    if (!read_nested(seq[size_t(i)], depth + 1, out)) return false;
  }
  return true;
}

}  // namespace

std::optional<Numbers> numbers_from_object(const py::handle& obj) {
  if (PyObject_CheckBuffer(obj.ptr()) && !py::isinstance<py::str>(obj) && !py::isinstance<py::bytes>(obj)) {
    std::optional<HeldBuffer> held = hold_buffer(obj);
    if (!held) return std::nullopt;
    auto* view = static_cast<Py_buffer*>(py::reinterpret_borrow<py::capsule>(held->view.owner).get_pointer());
    Numbers out;
    out.shape = held->view.shape;
    const py::ssize_t count = view->itemsize ? view->len / view->itemsize : 0;
    out.values.resize(size_t(count));
    if (!held->c_contiguous) return std::nullopt;
    for (py::ssize_t i = 0; i < count; ++i) {
      if (!read_item(view->format, static_cast<const char*>(view->buf) + i * view->itemsize, out.values[size_t(i)])) {
        return std::nullopt;
      }
    }
    return out;
  }
  Numbers out;
  if (!read_nested(obj, 0, out)) return std::nullopt;
  // A ragged list that happened to fill values: the product of the shape must match.
  size_t count = 1;
  for (py::ssize_t n : out.shape) count *= size_t(n);
  if (count != out.values.size()) return std::nullopt;
  return out;
}

ArrayKind array_kind_from_name(const std::string& name) {
  if (name == "numpy") return ArrayKind::Numpy;
  if (name == "memoryview") return ArrayKind::Memoryview;
  throw py::value_error("arrays: expected 'numpy' or 'memoryview', got '" + name + "'");
}

}  // namespace morpho::bindings
