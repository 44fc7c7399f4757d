// Shared declarations of the pybind11 module: each bind_*.cpp registers one area.
#pragma once

#include <pybind11/pybind11.h>

namespace morpho::bindings {

void bind_color(pybind11::module_& m);   // spectra, colorimetry, RGB <-> spectrum, n,k
void bind_optics(pybind11::module_& m);  // Fresnel, multilayer thin film
void bind_render(pybind11::module_& m);   // scene building, editing and rendering
void bind_session(pybind11::module_& m);  // the progressive render session (viewport)
void bind_shading(pybind11::module_& m);  // shader programs: operation table, evaluation for tests

}  // namespace morpho::bindings
