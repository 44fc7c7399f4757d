// Spectrum, refractive-index and film descriptions (plain dicts from the add-on's nodes) to
// core objects. The dict shapes are documented in docs/ARCHITECTURE.md. Every dict is read by a
// DictReader (unknown keys are errors) and every limit is in base/limits.h.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "color/spectrum_dense.h"
#include "optics/refractive_index.h"
#include "optics/thin_film.h"

namespace morpho::bindings {

namespace py = pybind11;
class DictReader;

// {"kind": "illuminant" | "blackbody" | "daylight" | "tabulated" | "csv" | "rgb" | "reference"
//  | "gaussian" | "constant" | "sum", ...}. "sum" nests at most limits::kMaxSpectrumNesting deep
// (a description that contains itself is an error) with limits::kMaxSpectrumParts parts in all;
// the result is finite with |values| <= limits::kMaxSpectrumValue.
DenseSpectrum spectrum_from_desc(const py::handle& desc, const std::string& what);
// A number (real or complex), a material name ("Au", "SiO2", ...), or
// {"wavelengths_nm": [...], "n": [...], "k": [...]}; |Re n|, |Im n| <= limits::kMaxRefractiveIndex.
RefractiveIndex refractive_index_from_desc(const py::handle& desc, const std::string& what);
// The film keys of a thin_film element: {"preset": name, "design_wavelength_nm", "pairs"} or
// {"layers": [{"n", "thickness_nm"}, ...], "substrate", "ambient"}, optionally "thickness_scale".
ThinFilm film_from_desc(const DictReader& d);

}  // namespace morpho::bindings
