// Shared declarations of the pybind11 module: each bind_*.cpp registers one area.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "base/error.h"

namespace morpho::bindings {

// Runs f; an InputError it throws (a core check) becomes a ValueError that names the argument(s)
// it is about, so every rejected input's message says what to fix.
template <class F>
auto about(const char* argument, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw pybind11::value_error(std::string(argument) + ": " + e.what());
  }
}

void bind_color(pybind11::module_& m);   // spectra, colorimetry, RGB <-> spectrum, n,k
void bind_optics(pybind11::module_& m);  // Fresnel, multilayer thin film
void bind_render(pybind11::module_& m);   // scene building, editing and rendering
void bind_session(pybind11::module_& m);  // the progressive render session (viewport)
void bind_shading(pybind11::module_& m);  // shader programs: operation table, evaluation for tests

}  // namespace morpho::bindings
