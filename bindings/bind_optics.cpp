// Python face of core/optics: Fresnel helpers, the multilayer thin film and its presets.
// Every index argument ("n", "substrate", "ambient") accepts a number (complex n + ik, k >= 0
// absorbs), an array with one value per wavelength, a material name of
// morpho_core's optical constants ("Au", "Cu", "SiO2", ...), or a table
// {"wavelengths_nm": [...], "n": [...], "k": [...]} (the nk form of docs/ARCHITECTURE.md).
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "base/error.h"
#include "bindings.h"
#include "optics/fresnel.h"
#include "optics/thin_film.h"
#include "optics/thin_film_dense.h"
#include "optics/thin_film_prepared.h"
#include "optics/thin_film_presets.h"

namespace py = pybind11;

namespace morpho::bindings {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using ComplexArray = py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>;

// numpy's conversion, with a message naming the argument instead of numpy's own ("could not
// convert string to float: ''").
DoubleArray double_array(const py::handle& object, const char* name, const char* what) {
  try {
    return py::cast<DoubleArray>(object);
  } catch (const std::exception&) {
    PyErr_Clear();
    throw InputError(std::string(name) + " must be " + what);
  }
}

std::vector<double> wavelengths_from(const py::handle& object) {
  const DoubleArray array = double_array(object, "wavelengths_nm", "an array of numbers");
  if (array.ndim() != 1) throw InputError("wavelengths_nm must be a 1-D array");
  if (array.size() == 0) throw InputError("wavelengths_nm is empty");
  std::vector<double> w(array.data(), array.data() + array.size());
  for (double v : w) {
    if (!std::isfinite(v) || v <= 0.0) throw InputError("wavelengths_nm must be finite and > 0, got " + std::to_string(v));
  }
  return w;
}

double thickness_from(const py::handle& object, const std::string& what) {
  double d = 0.0;
  try {
    d = py::cast<double>(object);
  } catch (const py::cast_error&) {
    throw InputError(what + ": thickness_nm must be a number");
  }
  if (!std::isfinite(d) || d < 0.0) throw InputError(what + ": thickness must be finite and >= 0 nm, got " + std::to_string(d));
  return d;
}

// A layer as (n, thickness_nm) or as the material-element dict {"n": ..., "thickness_nm": ...}.
std::pair<py::object, double> layer_parts(const py::handle& layer, const std::string& what) {
  if (py::isinstance<py::dict>(layer)) {
    const auto d = py::cast<py::dict>(layer);
    if (!d.contains("n") || !d.contains("thickness_nm")) {
      throw InputError(what + ": a layer dict needs \"n\" and \"thickness_nm\"");
    }
    return {py::reinterpret_borrow<py::object>(d["n"]), thickness_from(d["thickness_nm"], what)};
  }
  if (!py::isinstance<py::sequence>(layer) || py::isinstance<py::str>(layer) || py::len(layer) != 2) {
    throw InputError(what + ": expected (n, thickness_nm) or {\"n\": ..., \"thickness_nm\": ...}");
  }
  const auto pair = py::reinterpret_borrow<py::sequence>(layer);
  return {pair[0], thickness_from(pair[1], what)};
}

// A RefractiveIndex from a name, an nk table or a number; nullopt for a per-wavelength array.
std::optional<RefractiveIndex> index_from(const py::handle& object, const std::string& what) {
  if (py::isinstance<py::str>(object)) {
    try {
      return RefractiveIndex::material(py::cast<std::string>(object));
    } catch (const InputError& e) {
      throw InputError(what + ": " + e.what());
    }
  }
  if (py::isinstance<py::dict>(object)) {
    const auto table = py::cast<py::dict>(object);
    for (const char* key : {"wavelengths_nm", "n", "k"}) {
      if (!table.contains(key)) throw InputError(what + ": an nk table needs \"wavelengths_nm\", \"n\" and \"k\"");
    }
    const auto w = py::cast<std::vector<double>>(table["wavelengths_nm"]);
    const auto n = py::cast<std::vector<double>>(table["n"]);
    const auto k = py::cast<std::vector<double>>(table["k"]);
    if (n.size() != w.size() || k.size() != w.size()) {
      throw InputError(what + ": nk table columns have different lengths");
    }
    std::vector<ComplexIndex> values(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) values[i] = {n[i], k[i]};
    return RefractiveIndex::tabulated(w, values, what);
  }
  const auto array = py::cast<ComplexArray>(object);
  if (array.ndim() == 0) {
    const ComplexIndex value = *array.data();
    validate_refractive_index(value, what);
    return RefractiveIndex(value);
  }
  return std::nullopt;
}

// The index of `object` at every wavelength.
std::vector<ComplexIndex> index_values(const py::handle& object, const std::vector<double>& wavelengths,
                                       const std::string& what) {
  if (const auto index = index_from(object, what)) {
    std::vector<ComplexIndex> values(wavelengths.size());
    try {
      for (std::size_t i = 0; i < wavelengths.size(); ++i) values[i] = index->at(wavelengths[i]);
    } catch (const InputError& e) {
      throw InputError(what + " at these wavelengths_nm: " + e.what());
    }
    return values;
  }
  const auto array = py::cast<ComplexArray>(object);
  if (array.ndim() != 1 || static_cast<std::size_t>(array.size()) != wavelengths.size()) {
    throw InputError(what + ": expected a scalar or one value per wavelength (" + std::to_string(wavelengths.size()) +
                     "), got shape with " + std::to_string(array.size()) + " values");
  }
  return std::vector<ComplexIndex>(array.data(), array.data() + array.size());
}

// One film evaluated at every wavelength, per-wavelength arrays of the stack's indices.
struct EvaluatedFilm {
  std::vector<double> wavelengths;
  std::vector<double> cos_theta;
  std::vector<double> ambient;
  std::vector<std::vector<ComplexIndex>> layer_n;  // [layer][wavelength]
  std::vector<double> thickness_nm;
  std::vector<ComplexIndex> substrate;
};

EvaluatedFilm evaluate(const py::object& wavelengths_nm, const py::object& angle_rad, const py::sequence& layers,
                       const py::object& substrate, const py::object& ambient) {
  EvaluatedFilm f;
  f.wavelengths = wavelengths_from(wavelengths_nm);
  const std::size_t n = f.wavelengths.size();
  const DoubleArray angles = double_array(angle_rad, "angle_rad", "a number or an array of numbers (radians)");
  if (angles.ndim() > 1 || (angles.ndim() == 1 && static_cast<std::size_t>(angles.size()) != n)) {
    throw InputError("angle_rad: expected a scalar or one angle per wavelength (" + std::to_string(n) + ")");
  }
  for (py::ssize_t i = 0; i < angles.size(); ++i) {
    const double a = angles.data()[i];
    if (!(a >= 0.0 && a <= std::numbers::pi / 2)) {
      throw InputError("angle_rad must be in [0, pi/2] (angle of incidence in the ambient), got " + std::to_string(a));
    }
  }
  f.cos_theta.resize(n);
  for (std::size_t i = 0; i < n; ++i) f.cos_theta[i] = std::cos(angles.data()[angles.ndim() == 0 ? 0 : i]);
  for (const ComplexIndex a : index_values(ambient, f.wavelengths, "ambient")) {
    if (a.imag() != 0.0 && !py::isinstance<py::str>(ambient)) {
      throw InputError("ambient must be non-absorbing (a real index)");
    }
    f.ambient.push_back(a.real());  // a named ambient (e.g. "water") uses its real part
  }
  std::size_t j = 0;
  for (const py::handle& layer : layers) {
    const std::string what = "layer " + std::to_string(j++);
    const auto [n, d] = layer_parts(layer, what);
    f.layer_n.push_back(index_values(n, f.wavelengths, what));
    f.thickness_nm.push_back(d);
  }
  f.substrate = index_values(substrate, f.wavelengths, "substrate");
  return f;
}

std::vector<FilmResponse> solve(const EvaluatedFilm& f) {
  std::vector<FilmResponse> out(f.wavelengths.size());
  std::vector<ComplexIndex> n(f.layer_n.size());
  for (std::size_t i = 0; i < f.wavelengths.size(); ++i) {
    for (std::size_t j = 0; j < n.size(); ++j) n[j] = f.layer_n[j][i];
    out[i] = film_response({f.wavelengths[i], f.ambient[i], n, f.thickness_nm, f.substrate[i]}, f.cos_theta[i]);
  }
  return out;
}

py::array_t<double> film_quantity(const py::object& wavelengths_nm, const py::object& angle_rad,
                                  const py::sequence& layers, const py::object& substrate, const py::object& ambient,
                                  const std::string& polarization, bool transmittance) {
  const Polarization pol = polarization_from_name(polarization);
  const std::vector<FilmResponse> responses = solve(evaluate(wavelengths_nm, angle_rad, layers, substrate, ambient));
  py::array_t<double> out(static_cast<py::ssize_t>(responses.size()));
  for (std::size_t i = 0; i < responses.size(); ++i) {
    out.mutable_data()[i] = transmittance ? responses[i].transmittance(pol) : responses[i].reflectance(pol);
  }
  return out;
}

py::object index_to_python(const RefractiveIndex& n) {
  switch (n.kind()) {
    case RefractiveIndex::Kind::kMaterial: return py::str(n.name());
    case RefractiveIndex::Kind::kConstant: return py::cast(n.constant_value());
    case RefractiveIndex::Kind::kTabulated: break;
  }
  py::dict table;
  std::vector<double> re, im;
  for (const ComplexIndex v : n.table_values()) re.push_back(v.real()), im.push_back(v.imag());
  table["wavelengths_nm"] = n.table_wavelengths_nm();
  table["n"] = re;
  table["k"] = im;
  return table;
}

// A ThinFilm from Python arguments (indices as numbers, names or nk tables; no arrays).
ThinFilm film_from(const py::sequence& layers, const py::object& substrate, const py::object& ambient) {
  std::vector<FilmLayer> film_layers;
  std::size_t j = 0;
  for (const py::handle& layer : layers) {
    const std::string what = "layer " + std::to_string(j++);
    const auto [object, d] = layer_parts(layer, what);
    const auto n = index_from(object, what);
    if (!n) throw InputError(what + ": a prepared film needs a number, a material name or an nk table");
    film_layers.push_back({*n, d});
  }
  const auto s = index_from(substrate, "substrate");
  const auto a = index_from(ambient, "ambient");
  if (!s || !a) throw InputError("a prepared film needs substrate and ambient as numbers, names or nk tables");
  return ThinFilm(std::move(film_layers), *s, *a);
}

const char* kFilmDoc =
    "Specular {what} of a multilayer thin film at each wavelength (nm).\n"
    "angle_rad: angle of incidence in the ambient, scalar or one per wavelength, in [0, pi/2].\n"
    "layers: [(n, thickness_nm), ...] from the ambient side; n: complex n + ik (k >= 0 absorbs),\n"
    "an array with one value per wavelength, a material name ('Au', 'SiO2', ...) or an nk table.\n"
    "substrate, ambient: the same without thickness (ambient real). polarization: 's', 'p',\n"
    "'unpolarized'. {extra}";

std::string film_doc(const std::string& what, const std::string& extra) {
  std::string doc = kFilmDoc;
  doc.replace(doc.find("{what}"), 6, what);
  doc.replace(doc.find("{extra}"), 7, extra);
  return doc;
}

}  // namespace

void bind_optics(py::module_& m) {

  m.def("fresnel_dielectric", py::vectorize([](double cos_theta, double eta) {
          if (!(cos_theta >= -1.0 && cos_theta <= 1.0)) {
            throw InputError("fresnel_dielectric: cos_theta must be within -1 to 1 (got " + std::to_string(cos_theta) + ")");
          }
          if (!(eta > 0.0 && eta < 1e30)) throw InputError("fresnel_dielectric: eta must be positive and finite (got " + std::to_string(eta) + ")");
          return static_cast<double>(fresnel_dielectric(static_cast<float>(cos_theta), static_cast<float>(eta)));
        }),
        py::arg("cos_theta"), py::arg("eta"),
        "Unpolarised Fresnel reflectance of a dielectric interface, eta = n_t / n_i (float precision).");
  m.def("fresnel_conductor", py::vectorize([](double cos_theta, std::complex<double> eta) {
          if (!(cos_theta >= -1.0 && cos_theta <= 1.0)) {
            throw InputError("fresnel_conductor: cos_theta must be within -1 to 1 (got " + std::to_string(cos_theta) + ")");
          }
          validate_refractive_index(eta, "fresnel_conductor: eta");
          return fresnel_complex(cos_theta, eta);
        }),
        py::arg("cos_theta"), py::arg("eta"),
        "Unpolarised Fresnel reflectance of an interface with complex relative index eta = (n + ik) / n_ambient.");

  auto film_args = [](bool transmittance) {
    return [transmittance](const py::object& wavelengths_nm, const py::object& angle_rad, const py::sequence& layers,
                           const py::object& substrate, const py::object& ambient, const std::string& polarization) {
      return film_quantity(wavelengths_nm, angle_rad, layers, substrate, ambient, polarization, transmittance);
    };
  };
  m.def("thin_film_reflectance", film_args(false), py::arg("wavelengths_nm"), py::arg("angle_rad"),
        py::arg("layers"), py::arg("substrate"), py::arg("ambient") = 1.0, py::arg("polarization") = "unpolarized",
        film_doc("reflectance", "").c_str());
  m.def("thin_film_transmittance", film_args(true), py::arg("wavelengths_nm"), py::arg("angle_rad"),
        py::arg("layers"), py::arg("substrate"), py::arg("ambient") = 1.0, py::arg("polarization") = "unpolarized",
        film_doc("transmittance",
                 "Transmittance is the power flux entering the substrate: the transmitted power for a\n"
                 "non-absorbing substrate, the power the substrate absorbs for an absorbing one.")
            .c_str());

  m.def("thin_film_preset_names", &thin_film_preset_names, "Names accepted by thin_film_preset().");
  m.def(
      "thin_film_preset",
      [](const std::string& name, double design_wavelength_nm, int pairs) {
        const ThinFilmPresetInfo& info = about("name", [&]() -> const ThinFilmPresetInfo& { return thin_film_preset_info(name); });
        const ThinFilm film = about("design_wavelength_nm, pairs", [&] { return thin_film_preset(name, {design_wavelength_nm, pairs}); });
        py::list layers;
        for (const FilmLayer& layer : film.layers()) layers.append(py::make_tuple(index_to_python(layer.n), layer.thickness_nm));
        py::dict out;
        out["name"] = name;
        out["description"] = std::string(info.description);
        out["source"] = std::string(info.source);
        out["layers"] = layers;
        out["substrate"] = index_to_python(film.substrate());
        out["ambient"] = index_to_python(film.ambient());
        return out;
      },
      py::arg("name"), py::arg("design_wavelength_nm") = 0.0, py::arg("pairs") = 0,
      "A named stack as {'name', 'description', 'source', 'layers': [(n, thickness_nm)], 'substrate',\n"
      "'ambient'}; pass layers/substrate/ambient to thin_film_reflectance. design_wavelength_nm and\n"
      "pairs (0 = default) apply to designed stacks (quarter-wave mirrors, biological stacks).");

  py::class_<PreparedThinFilm>(m, "PreparedThinFilm",
                               "The render-time film: indices evaluated once at fixed wavelengths, float kernel.")
      .def(py::init([](const py::object& wavelengths_nm, const py::sequence& layers, const py::object& substrate,
                       const py::object& ambient, int samples_per_value) {
             const ThinFilm film = film_from(layers, substrate, ambient);
             const std::vector<double> wavelengths = wavelengths_from(wavelengths_nm);
             return about("wavelengths_nm, samples_per_value", [&] { return PreparedThinFilm(film, wavelengths, samples_per_value); });
           }),
           py::arg("wavelengths_nm"), py::arg("layers"), py::arg("substrate"), py::arg("ambient") = 1.0,
           py::arg("samples_per_value") = 1,
           "Consecutive groups of samples_per_value wavelengths are averaged into one value.")
      .def_property_readonly("wavelengths_nm", &PreparedThinFilm::wavelengths_nm)
      .def("reflectance",
           [](const PreparedThinFilm& film, float cos_theta) {
             if (!(cos_theta >= 0.0f && cos_theta <= 1.0f)) throw InputError("cos_theta must be within 0 to 1 (got " + std::to_string(cos_theta) + ")");
             py::array_t<float> out(static_cast<py::ssize_t>(film.value_count()));
             film.reflectance(cos_theta, std::span<float>(out.mutable_data(), film.value_count()));
             return out;
           },
           py::arg("cos_theta"), "Unpolarised reflectance (float32), one value per group of wavelengths.");

  py::class_<DenseThinFilm>(m, "DenseThinFilm",
                            "The render-time film for wavelengths that change every sample: indices tabulated on a\n"
                            "dense grid, float kernel.")
      .def(py::init([](const py::sequence& layers, const py::object& substrate, const py::object& ambient,
                       double lambda_min_nm, double lambda_max_nm, double step_nm) {
             const ThinFilm film = film_from(layers, substrate, ambient);
             return about("lambda_min_nm, lambda_max_nm, step_nm", [&] { return DenseThinFilm(film, lambda_min_nm, lambda_max_nm, step_nm); });
           }),
           py::arg("layers"), py::arg("substrate"), py::arg("ambient") = 1.0, py::arg("lambda_min_nm") = 360.0,
           py::arg("lambda_max_nm") = 830.0, py::arg("step_nm") = 1.0)
      .def("reflectance",
           [](const DenseThinFilm& film, const py::array_t<float, py::array::c_style | py::array::forcecast>& w,
              float cos_theta) {
             if (w.ndim() != 1) throw InputError("wavelengths_nm must be a 1-D array");
             for (py::ssize_t i = 0; i < w.size(); ++i) {
               if (!std::isfinite(w.data()[i])) throw InputError("wavelengths_nm must be finite (entry " + std::to_string(i) + ")");
             }
             if (!(cos_theta >= 0.0f && cos_theta <= 1.0f)) throw InputError("cos_theta must be within 0 to 1 (got " + std::to_string(cos_theta) + ")");
             py::array_t<float> out(w.size());
             film.reflectance({w.data(), static_cast<std::size_t>(w.size())}, cos_theta,
                              {out.mutable_data(), static_cast<std::size_t>(w.size())});
             return out;
           },
           py::arg("wavelengths_nm"), py::arg("cos_theta"),
           "Unpolarised reflectance (float32) at any wavelengths (clamped into the table range).");
}

}  // namespace morpho::bindings
