"""The color and optics API: one argument odd, the others valid."""

import copy

import numpy as np

from .case import Case
from .values import INF, NAN, odd_value


W = np.linspace(400.0, 700.0, 7)
API = [
    ("illuminant", [("name", "D65", "string"), ("wavelengths_nm", W, "array")]),
    ("blackbody", [("temperature_K", 5000.0, "number"), ("wavelengths_nm", W, "array")]),
    ("daylight", [("cct_K", 6500.0, "number"), ("wavelengths_nm", W, "array")]),
    ("cmf", [("wavelengths_nm", W, "array"), ("observer", "1931_2", "string")]),
    ("xyz_from_reflectance", [("wavelengths_nm", W, "array"), ("reflectance", np.full(7, 0.5), "array"),
                              ("illuminant", "D65", "string"), ("observer", "1931_2", "string")]),
    ("xyz_from_emission", [("wavelengths_nm", W, "array"), ("spd", np.ones(7), "array"), ("observer", "1931_2", "string")]),
    ("linear_srgb_from_xyz", [("xyz", np.array([0.3, 0.4, 0.5]), "array")]),
    ("xyz_from_linear_srgb", [("rgb", np.array([0.3, 0.4, 0.5]), "array")]),
    ("reflectance", [("name", "CC01", "string"), ("wavelengths_nm", W, "array")]),
    ("nk", [("name", "Au", "string"), ("wavelengths_nm", W, "array")]),
    ("spectral_grid_centers", [("lambda_min", 380.0, "number"), ("lambda_max", 780.0, "number"), ("n", 16, "int")]),
    ("sampled_from_spectrum", [("wavelengths_nm", W, "array"), ("values", np.ones(7), "array"), ("lambda_min", 380.0, "number"),
                               ("lambda_max", 780.0, "number"), ("n", 16, "int"), ("mode", "box", "string")]),
    ("xyz_weights", [("lambda_min", 380.0, "number"), ("lambda_max", 780.0, "number"), ("n", 16, "int"), ("observer", "1931_2", "string")]),
    ("xyz_from_sampled", [("values", np.ones(16), "array"), ("lambda_min", 380.0, "number"), ("lambda_max", 780.0, "number")]),
    ("clamp_nonnegative_sampled", [("values", np.ones(16) - 0.5, "array")]),
    ("spectrum_from_linear_srgb", [("rgb", np.array([0.2, 0.5, 0.9]), "array"), ("wavelengths_nm", W, "array"),
                                   ("method", "jakob_hanika", "string"), ("kind", "reflectance", "string")]),
    ("jakob_hanika_coefficients", [("rgb", np.array([0.2, 0.5, 0.9]), "array"), ("refined", False, "bool")]),
    ("sun_clamped_energy", [("rgb", np.array([0.2, 0.5, 0.9]), "array"), ("kind", "reflectance", "string")]),
    ("detect_spikes", [("wavelengths_nm", W, "array"), ("spd", np.ones(7), "array"), ("lambda_min", 380, "int"),
                       ("lambda_max", 780, "int"), ("baseline_window_nm", 24.0, "number"), ("max_spike_width_nm", 40.0, "number"),
                       ("min_peak_fraction", 0.02, "number"), ("min_contrast", 0.5, "number"), ("nodes_per_spike", 2, "int")]),
    ("fresnel_dielectric", [("cos_theta", 0.5, "number"), ("eta", 1.5, "number")]),
    ("fresnel_conductor", [("cos_theta", 0.5, "number"), ("eta", complex(0.2, 3.0), "number")]),
    ("thin_film_reflectance", [("wavelengths_nm", W, "array"), ("angle_rad", 0.3, "number"), ("layers", [(1.5, 300.0)], "layers"),
                               ("substrate", "Au", "index"), ("ambient", 1.0, "index"), ("polarization", "unpolarized", "string")]),
    ("thin_film_transmittance", [("wavelengths_nm", W, "array"), ("angle_rad", 0.3, "number"), ("layers", [(1.5, 300.0)], "layers"),
                                 ("substrate", 1.5, "index"), ("ambient", 1.0, "index"), ("polarization", "s", "string")]),
    ("thin_film_preset", [("name", "gold_500nm_on_copper", "string"), ("design_wavelength_nm", 0.0, "number"), ("pairs", 0, "int")]),
    ("PreparedThinFilm", [("wavelengths_nm", W, "array"), ("layers", [(1.5, 300.0)], "layers"), ("substrate", "Au", "index"),
                          ("ambient", 1.0, "index"), ("samples_per_value", 1, "int")]),
    ("DenseThinFilm", [("layers", [(1.5, 300.0)], "layers"), ("substrate", "Au", "index"), ("ambient", 1.0, "index"),
                       ("lambda_min_nm", 360.0, "number"), ("lambda_max_nm", 830.0, "number"), ("step_nm", 1.0, "number")]),
    ("CompositeSpectrum", [("background", np.ones(8), "array"), ("spikes", np.array([[546.1, 2.0]]), "array"),
                           ("lambda_min", 380.0, "number"), ("lambda_max", 780.0, "number")]),
    ("CompositeSpectrum.fit", [("wavelengths_nm", W, "array"), ("values", np.ones(7), "array"), ("num_background", 8, "int"),
                               ("lambda_min", 380.0, "number"), ("lambda_max", 780.0, "number")]),
    ("CompositeBasis", [("num_background", 8, "int"), ("spike_wavelengths_nm", np.array([546.1]), "array"),
                        ("lambda_min", 380.0, "number"), ("lambda_max", 780.0, "number"), ("num_projection_nodes", 0, "int")]),
    ("parse_csv", [("text", "w,v\n400,1\n500,2\n", "string"), ("name", "x", "string")]),
]

ODD_ARRAYS = [np.array([NAN]), np.array([]), np.array([INF, 1.0]), np.full(7, 1e300), np.full(7, -1.0), np.zeros((2, 2, 2)),
              np.array(["a", "b"]), np.arange(10 ** 5, dtype=float), np.array([[1, 2], [3, 4]], float), 5.0, "abc", None,
              np.full(7, 1e-300), np.array([1 + 2j])]
ODD_INDICES = [-1.0, 0.0, complex(1, -1), complex(NAN, 0), 1e30, "unobtainium", {"wavelengths_nm": [400], "n": [1.5]},
               {"wavelengths_nm": [400.0, 300.0], "n": [1, 2], "k": [0, 0]}, None, [1.5] * 3, complex(0, 0), 1e-30]
ODD_LAYERS = [[(NAN, 100.0)], [(1.5, -1.0)], [(1.5, 1e30)], [(1.5,)], "layers", [(1.5, 100.0)] * 5000, [{"n": 1.5}],
              [{"n": 1.5, "thickness_nm": "x"}], [(None, 100.0)], [], [(complex(2, -1), 10.0)]]


def api_case(rng):
    name, args = rng.choice(API)
    values = {arg: (copy.deepcopy(default) if not isinstance(default, np.ndarray) else default.copy()) for arg, default, _ in args}
    arg, _, kind = rng.choice(args)
    if kind == "array":
        values[arg] = rng.choice(ODD_ARRAYS)
    elif kind == "index":
        values[arg] = rng.choice(ODD_INDICES)
    elif kind == "layers":
        values[arg] = rng.choice(ODD_LAYERS)
    elif kind == "int":
        values[arg] = rng.choice([-1, 0, 1, 2 ** 31, 10 ** 9, 417, 64, 65, 1.5, "3", None])
    elif kind in ("number", "string", "bool"):
        values[arg] = odd_value(rng, kind)[0]

    def call(core):
        target = core
        for part in name.split("."):
            target = getattr(target, part)
        result = target(**values)
        if name == "PreparedThinFilm":
            return result.reflectance(rng.choice([0.5, 1.0, 0.0]))
        if name == "DenseThinFilm":
            return result.reflectance(np.array([450.0, 1e9, 200.0]), 0.5)
        if name in ("CompositeSpectrum", "CompositeSpectrum.fit"):
            return (result.evaluate(W), result.xyz(), result.to_sampled(), result.multiply(result))
        if name == "CompositeBasis":
            return result.xyz(np.ones(result.size))
        return result

    tokens = (arg,) + ((arg[:-1],) if arg.endswith("s") else ())
    if name == "parse_csv":  # its messages read "name:line: reason"
        tokens += (str(values.get("name")),)
    return Case("api", f"{name}({arg}=odd)", call, "either", tokens, errors=(ValueError, TypeError))


