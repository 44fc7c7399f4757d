#include "dict_reader.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "base/limits.h"
#include "numpy_arrays.h"

namespace morpho::bindings {

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

std::string range_text(double lo, double hi) { return number_text(lo) + " to " + number_text(hi); }

std::string value_text(const py::handle& v) {
  std::string s;
  try {
    s = py::repr(v).cast<std::string>();
  } catch (const std::exception&) {
    s = "<unprintable>";
  }
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_distance) best_distance = d, best = c;
  }
  return best;
}

DictReader::DictReader(const py::handle& obj, std::string what) : what_(std::move(what)) {
  if (!py::isinstance<py::dict>(obj)) throw py::value_error(what_ + ": expected a dict, got " + value_text(obj));
  dict_ = py::reinterpret_borrow<py::dict>(obj);
}

void DictReader::mark(const char* key) const {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
}

void DictReader::allow(std::initializer_list<const char*> keys) const {
  for (const char* k : keys) mark(k);
}

py::handle DictReader::value(const char* key) const {
  mark(key);
  PyObject* v = PyDict_GetItemString(dict_.ptr(), key);  // borrowed; no exception on a miss
  return v == nullptr || v == Py_None ? py::handle() : py::handle(v);
}

bool DictReader::has(const char* key) const { return bool(value(key)); }

py::object DictReader::get(const char* key) const {
  const py::handle v = value(key);
  return v ? py::reinterpret_borrow<py::object>(v) : py::none();
}

void DictReader::fail(const char* key, const std::string& message) const {
  throw py::value_error(what_ + ": '" + key + "' " + message);
}

void DictReader::reject_unknown() const {
  for (const auto& item : dict_) {
    if (!py::isinstance<py::str>(item.first)) {
      throw py::value_error(what_ + ": key " + value_text(item.first) + " is not a string");
    }
    const std::string key = py::reinterpret_borrow<py::str>(item.first).cast<std::string>();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::vector<std::string> sorted = known_;
    std::sort(sorted.begin(), sorted.end());
    const std::string suggestion = closest_name(key, sorted);
    std::string list;
    for (const std::string& k : sorted) list += (list.empty() ? "" : ", ") + k;
    throw py::value_error(what_ + ": unknown key '" + key + "'" +
                          (suggestion.empty() ? std::string() : " (did you mean '" + suggestion + "'?)") +
                          "; known keys: " + list);
  }
}

bool is_real_number(const py::handle& v) {
  return !py::isinstance<py::str>(v) && !py::isinstance<py::bytes>(v) && PyNumber_Check(v.ptr()) &&
         !PyComplex_Check(v.ptr()) && !is_numpy_array(v);
}

float DictReader::get_float(const char* key, float fallback) const {
  return get_float(key, fallback, -std::numeric_limits<float>::max(), std::numeric_limits<float>::max());
}

float DictReader::get_float(const char* key, float fallback, float lo, float hi) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  double v = 0.0;
  try {
    if (!is_real_number(h)) throw py::cast_error();
    v = py::cast<double>(h);
  } catch (const py::cast_error&) {
    fail(key, "must be a number (got " + value_text(h) + ")");
  } catch (const py::error_already_set&) {
    fail(key, "must be a number (got " + value_text(h) + ")");
  }
  if (!std::isfinite(v) || std::abs(v) > double(std::numeric_limits<float>::max())) {
    fail(key, "must be a finite number (got " + value_text(h) + ")");
  }
  if (v < 0.0 && lo == 0.0f) fail(key, "must not be negative (got " + value_text(h) + ")");
  const float f = float(v);  // compared as float: 0.001 is within [0.001f, ...]
  if (!(f >= lo && f <= hi)) fail(key, "must be within " + range_text(lo, hi) + " (got " + value_text(h) + ")");
  return f;
}

int64_t DictReader::get_int64(const char* key, int64_t fallback, int64_t lo, int64_t hi) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  long long v = 0;
  if (PyFloat_Check(h.ptr()) || !is_real_number(h)) fail(key, "must be an integer (got " + value_text(h) + ")");
  try {
    v = py::cast<long long>(h);
  } catch (const py::cast_error&) {
    fail(key, "must be an integer within " + std::to_string(lo) + " to " + std::to_string(hi) + " (got " + value_text(h) + ")");
  }
  if (v < lo || v > hi) {
    fail(key, "must be within " + std::to_string(lo) + " to " + std::to_string(hi) + " (got " + std::to_string(v) + ")");
  }
  return v;
}

int DictReader::get_int(const char* key, int fallback, int lo, int hi) const {
  return int(get_int64(key, fallback, lo, hi));
}

bool DictReader::get_bool(const char* key, bool fallback) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  if (PyBool_Check(h.ptr())) return h.ptr() == Py_True;
  // numpy.bool_, and the integers 0 and 1 (C-style flags)
  const std::string type = py::str(py::type::of(h).attr("__name__")).cast<std::string>();
  if (type == "bool_" || type == "bool") return PyObject_IsTrue(h.ptr()) == 1;
  if (PyLong_Check(h.ptr())) {
    const long long v = py::cast<long long>(h);
    if (v == 0 || v == 1) return v == 1;
  }
  fail(key, "must be True or False (got " + value_text(h) + ")");
}

std::string DictReader::get_string(const char* key, const std::string& fallback) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  if (!py::isinstance<py::str>(h)) fail(key, "must be a string (got " + value_text(h) + ")");
  std::string s;
  try {
    s = py::cast<std::string>(h);
  } catch (const py::cast_error&) {
    fail(key, "is not valid text (it cannot be encoded as UTF-8)");
  }
  if (s.find('\0') != std::string::npos) fail(key, "contains a NUL character");
  return s;
}

Rgb DictReader::get_rgb(const char* key, Rgb fallback, float lo, float hi) const {
  const py::handle h = value(key);
  if (!h) return fallback;
  if (py::isinstance<py::str>(h) || !py::isinstance<py::sequence>(h)) {
    fail(key, "must be a sequence of 3 numbers (r, g, b), got " + value_text(h));
  }
  const auto seq = py::reinterpret_borrow<py::sequence>(h);
  const size_t n = py::len(seq);
  if (n != 3) fail(key, "must have exactly 3 components (r, g, b), got " + std::to_string(n));
  Rgb c;
  for (int i = 0; i < 3; ++i) {
    const py::object item = seq[size_t(i)];
    double v = 0.0;
    try {
      if (!is_real_number(item)) throw py::cast_error();
      v = py::cast<double>(item);
    } catch (const py::cast_error&) {
      fail(key, "must be a sequence of 3 numbers (r, g, b), got " + value_text(h));
    }
    if (!std::isfinite(v) || std::abs(v) > double(std::numeric_limits<float>::max())) {
      fail(key, "must be finite (got " + value_text(h) + ")");
    }
    if (v < 0.0 && lo >= 0.0f) fail(key, "must not be negative (got " + value_text(h) + ")");
    if (!(v >= lo && v <= hi)) {
      fail(key, "components must be within " + range_text(lo, hi) + (hi == 1.0f ? " (a reflectance)" : "") + " (got " + value_text(h) + ")");
    }
    c[i] = float(v);
  }
  return c;
}

std::vector<py::object> DictReader::get_list(const char* key, size_t max_items) const {
  const py::handle h = value(key);
  std::vector<py::object> out;
  if (!h) return out;
  if (py::isinstance<py::str>(h) || py::isinstance<py::dict>(h) || !py::isinstance<py::sequence>(h)) {
    fail(key, "must be a list (got " + value_text(h) + ")");
  }
  const auto seq = py::reinterpret_borrow<py::sequence>(h);
  const size_t n = py::len(seq);
  if (n > max_items) fail(key, "has " + std::to_string(n) + " entries; at most " + std::to_string(max_items) + " are supported");
  for (size_t i = 0; i < n; ++i) out.push_back(seq[i]);
  return out;
}

std::vector<float> DictReader::get_floats(const char* key, size_t max_items, float lo, float hi) const {
  std::vector<float> out;
  const std::vector<py::object> items = get_list(key, max_items);
  for (size_t i = 0; i < items.size(); ++i) {
    double v = 0.0;
    try {
      if (!is_real_number(items[i])) throw py::cast_error();
      v = py::cast<double>(items[i]);
    } catch (const py::cast_error&) {
      fail(key, "must be a list of numbers (entry " + std::to_string(i) + " is " + value_text(items[i]) + ")");
    }
    if (!(v >= double(lo) && v <= double(hi))) {
      fail(key, "entries must be finite numbers within " + range_text(lo, hi) + " (entry " + std::to_string(i) + " is " +
                    value_text(items[i]) + ")");
    }
    out.push_back(float(v));
  }
  return out;
}

Transform matrix_from_object(const py::handle& obj, const std::string& what, bool require_finite) {
  // With numpy imported, numpy converts (any array-like); without it (a farm tile), a buffer or
  // nested sequences of numbers (numbers_from_object).
  std::vector<double> values;
  if (numpy_imported()) {
    py::array_t<double, py::array::c_style | py::array::forcecast> m;
    try {
      m = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    } catch (const py::error_already_set&) {
    }
    if (m && m.ndim() == 2 && m.shape(0) == 4 && m.shape(1) == 4) values.assign(m.data(), m.data() + 16);
  } else if (const std::optional<Numbers> n = numbers_from_object(obj);
             n && n->shape == std::vector<py::ssize_t>{4, 4}) {
    values = n->values;
  }
  if (values.size() != 16) {
    PyErr_Clear();
    throw py::value_error(what + ": expected a 4x4 matrix of numbers, got " + value_text(obj));
  }
  return matrix_from_values(values.data(), what, require_finite);
}

Transform matrix_from_values(const double* values, const std::string& what, bool require_finite) {
  Transform t;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double v = values[size_t(4 * r + c)];
      if (require_finite && !(std::abs(v) <= double(limits::kMaxCoordinate))) {
        throw py::value_error(what + ": entries must be finite numbers within " +
                              range_text(-limits::kMaxCoordinate, limits::kMaxCoordinate) + " (row " + std::to_string(r) +
                              ", column " + std::to_string(c) + " is " + number_text(v) + ")");
      }
      // An instance's non-finite matrix is kept (beyond float range: Inf): the scene skips it
      // with a warning.
      t.m[r][c] = std::abs(v) <= double(std::numeric_limits<float>::max()) || std::isnan(v)
                      ? float(v)
                      : (v > 0 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
    }
  }
  return t;
}

Transform transform_from_object(const py::handle& obj, const std::string& what) { return matrix_from_object(obj, what, true); }

Transform DictReader::get_transform(const char* key) const {
  const py::handle h = value(key);
  if (!h) return Transform{};
  const Transform t = matrix_from_object(h, what_ + ": '" + key + "'", true);
  // Blender's matrix_world is affine; an all-zero matrix (or a projective one) is not a placement.
  if (std::abs(t.m[3][0]) > 1e-6f || std::abs(t.m[3][1]) > 1e-6f || std::abs(t.m[3][2]) > 1e-6f || std::abs(t.m[3][3] - 1.0f) > 1e-6f) {
    fail(key, "must be an affine transform: its bottom row must be 0, 0, 0, 1 (got " + number_text(t.m[3][0]) + ", " +
                  number_text(t.m[3][1]) + ", " + number_text(t.m[3][2]) + ", " + number_text(t.m[3][3]) + ")");
  }
  return t;
}

}  // namespace morpho::bindings
