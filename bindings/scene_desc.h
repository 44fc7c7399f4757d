// Plain-data descriptions (Python dicts, see docs/ARCHITECTURE.md) to core structs. Every
// error names the object and the key, so a Blender report can say what to fix.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "render/camera.h"
#include "render/light.h"
#include "render/material.h"
#include "render/render_settings.h"
#include "render/scene.h"

namespace morpho::bindings {

namespace py = pybind11;

class DictReader {
 public:
  DictReader(const py::handle& obj, std::string what);

  bool has(const char* key) const;
  float get_float(const char* key, float fallback) const;
  int get_int(const char* key, int fallback) const;
  bool get_bool(const char* key, bool fallback) const;
  std::string get_string(const char* key, const std::string& fallback) const;
  Rgb get_rgb(const char* key, Rgb fallback) const;
  Transform get_transform(const char* key) const;  // identity when missing
  py::object get(const char* key) const;            // None when missing
  const std::string& what() const { return what_; }
  [[noreturn]] void fail(const char* key, const std::string& message) const;

 private:
  py::dict dict_;
  std::string what_;
};

Transform transform_from_object(const py::handle& obj, const std::string& what);
// A sequence of 4x4 matrices (motion keys); empty for None.
std::vector<Transform> transforms_from_object(const py::handle& obj, const std::string& what);
// Adds the spectra and films the material refers to to `scene`.
Material material_from_dict(const py::handle& desc, Scene& scene);
LightDesc light_from_dict(const py::handle& desc);
WorldDesc world_from_dict(const py::handle& desc, Scene& scene);
CameraDesc camera_from_dict(const py::handle& desc);
RenderSettings settings_from_dict(const py::handle& desc);

}  // namespace morpho::bindings
