// Reading one plain-data description dict (docs/ARCHITECTURE.md) strictly: every key known,
// every value checked, every error naming the object and the key (a Blender report says what to
// fix). The readers of materials, lights, cameras and settings (scene_desc.h) are built on it.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "base/math.h"
#include "base/rgb.h"

namespace morpho::bindings {

namespace py = pybind11;

// Reads one description dict. Every key it is asked for (has, get, get_*, allow) becomes known;
// reject_unknown() then names any other key of the dict ("did you mean ...?"), so a misspelt
// key is an error instead of a silently ignored setting, and a key added later is accepted by
// reading it. Values are checked strictly: numbers must be finite (and within the range given),
// booleans must be bool, colours exactly 3 numbers.
class DictReader {
 public:
  DictReader(const py::handle& obj, std::string what);

  bool has(const char* key) const;
  py::object get(const char* key) const;  // None when missing
  float get_float(const char* key, float fallback) const;
  float get_float(const char* key, float fallback, float lo, float hi) const;  // lo <= v <= hi
  int get_int(const char* key, int fallback, int lo = std::numeric_limits<int>::min(),
              int hi = std::numeric_limits<int>::max()) const;
  int64_t get_int64(const char* key, int64_t fallback, int64_t lo, int64_t hi) const;
  bool get_bool(const char* key, bool fallback) const;
  std::string get_string(const char* key, const std::string& fallback) const;
  // Colour of exactly 3 finite numbers, each within [lo, hi].
  Rgb get_rgb(const char* key, Rgb fallback, float lo = 0.0f, float hi = std::numeric_limits<float>::max()) const;
  Transform get_transform(const char* key) const;  // identity when missing; finite, or an error
  // A list of up to max_items entries (None when missing); anything else is an error.
  std::vector<py::object> get_list(const char* key, size_t max_items) const;
  // A list of up to max_items finite numbers, each within [lo, hi] (empty when missing).
  std::vector<float> get_floats(const char* key, size_t max_items, float lo, float hi) const;
  // Keys read by another reader of the same dict (or ignored on purpose).
  void allow(std::initializer_list<const char*> keys) const;
  // ValueError naming the first key that nothing asked for.
  void reject_unknown() const;

  const std::string& what() const { return what_; }
  [[noreturn]] void fail(const char* key, const std::string& message) const;
  // Runs f; an InputError it throws (a core check) is re-raised naming this dict and `key`.
  template <class F>
  auto with_key(const char* key, F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const InputError& e) {
      fail(key, std::string("(") + e.what() + ")");
    }
  }

 private:
  py::handle value(const char* key) const;  // marks the key known; null when missing or None
  void mark(const char* key) const;

  py::dict dict_;
  std::string what_;
  mutable std::vector<std::string> known_;
};

// Message helpers: a number as %g, "lo to hi", and a value's repr() cut to 60 characters.
std::string number_text(double v);
std::string range_text(double lo, double hi);
std::string value_text(const py::handle& v);
// True for Python and numpy real numbers (not str, bytes, complex).
bool is_real_number(const py::handle& v);

// The closest of `candidates` to `word` by edit distance, or "" when none is close.
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);

// A 4x4 matrix of numbers; with require_finite every entry must be finite and at most
// limits::kMaxCoordinate in size (else ValueError naming `what`).
Transform matrix_from_object(const py::handle& obj, const std::string& what, bool require_finite);
// The same from 16 numbers, row-major.
Transform matrix_from_values(const double* values, const std::string& what, bool require_finite);
Transform transform_from_object(const py::handle& obj, const std::string& what);  // require_finite

}  // namespace morpho::bindings
