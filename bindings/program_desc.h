// Shader programs from the add-on's dicts (docs/ARCHITECTURE.md, "Shader programs"): the flat
// program, its images (files or pixel arrays) and the per-element input bindings.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "render/scene.h"
#include "shading/images.h"
#include "shading/material_inputs.h"
#include "shading/program.h"

namespace morpho::bindings {

namespace py = pybind11;

// A program dict -> a validated, folded program whose images and attributes are bound to
// `scene` (or to nothing when scene is null: images then read as missing).
std::shared_ptr<ShaderProgram> program_from_dict(const py::handle& desc, Scene* scene, const std::string& owner);
ImageDesc image_from_dict(const py::handle& desc);
// The "inputs" dict of an element -> its bindings (element index `element`).
void bindings_from_dict(const py::handle& inputs, uint32_t element, const std::string& what,
                        std::vector<InputBinding>& out);

}  // namespace morpho::bindings
