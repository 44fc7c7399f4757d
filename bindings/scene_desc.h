// Plain-data descriptions (Python dicts, see docs/ARCHITECTURE.md) to core structs, read with
// DictReader (dict_reader.h): materials, lights and the world in scene_desc.cpp, the camera and
// the render settings in render_desc.cpp. Every error names the object and the key, so a
// Blender report can say what to fix.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "dict_reader.h"
#include "render/camera.h"
#include "render/light.h"
#include "render/material.h"
#include "render/render_settings.h"
#include "render/scene.h"

namespace morpho::bindings {

namespace py = pybind11;

// A sequence of up to limits::kMaxMotionKeys 4x4 matrices (motion keys), each finite as
// transform_from_object's; empty for None.
std::vector<Transform> transforms_from_object(const py::handle& obj, const std::string& what);
// Adds the spectra and films the material refers to to `scene`.
Material material_from_dict(const py::handle& desc, Scene& scene);
LightDesc light_from_dict(const py::handle& desc);
WorldDesc world_from_dict(const py::handle& desc, Scene& scene);
CameraDesc camera_from_dict(const py::handle& desc);
RenderSettings settings_from_dict(const py::handle& desc);

}  // namespace morpho::bindings
