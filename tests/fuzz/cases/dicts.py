"""Dict mutations of every description (settings, camera, lights, world, materials) and spectra."""

import math
import random

import numpy as np

from .case import Case
from .scenes import LIGHT_PATH_INTS, REFLECTANCES, SPECTRA, base_parts, render
from .values import NAN, odd_value


# ---------------------------------------------------------------------------------------------
# Dict mutations: every key of a description, replaced, deleted, misspelt or joined by a stranger

KEY_KINDS = {
    "integrator": "string", "direct_light_sampling": "string", "rgb_to_spectrum": "string",
    "type": "string", "mode": "string", "upsampling": "string", "representation": "string", "sensor_fit": "string",
    "shape": "string", "fresnel": "string", "name": "string", "kind": "string", "method": "string", "preset": "string",
    "spectral_exr": "string", "path": "string", "column": "string",
    "transparent": "bool", "rows_bottom_up": "bool", "world_lighting": "bool", "spectrum_output": "bool",
    "hybrid_passes": "bool",
    "color": "color", "rgb": "color", "matrix": "matrix",
    "elements": "list", "parts": "list", "layers": "list", "wavelengths_nm": "list", "values": "list", "region": "list",
    "k": "list",  # an n,k table's extinction per wavelength
    "spectral": "dict", "spectrum": "dict", "reflectance": "dict",
    "n": "index", "substrate": "index", "ambient": "index",
    "panorama_type": "string", "use_dof": "bool", "motion": "motion", "shutter_curve": "numbers", "passes": "list",
    "aperture_blades": "int", "world_map_resolution": "int", "frame": "int", "seed": "int",
}


def misspell(rng, key):
    ops = [lambda k: k[:-1], lambda k: k + "s", lambda k: k.replace("_", ""), lambda k: k.upper(),
           lambda k: k[1:] + k[0], lambda k: "x_" + k]
    word = rng.choice(ops)(key)
    return word if word != key else key + "_"


def paths(value, prefix=()):
    """Every (path, key) of the nested dicts and lists under `value`."""
    out = []
    if isinstance(value, dict):
        for key, item in value.items():
            out.append((prefix + (key,), key))
            if key not in ("matrix", "vertices", "triangles", "material_indices"):
                out.extend(paths(item, prefix + (key,)))
    elif isinstance(value, list) and value and isinstance(value[0], (dict, list)):
        for i, item in enumerate(value):
            out.extend(paths(item, prefix + (i,)))
    return out


def container(root, path):
    node = root
    for step in path[:-1]:
        node = node[step]
    return node


# Keys whose number 0 (or a negative) is a certain error wherever they occur.
def number_certainly_bad(key, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        return True
    if math.isnan(v) or math.isinf(v):
        return True
    if key in ("samples", "tile_size", "resolution_x", "resolution_y", "resolution_percentage") and v < 1:
        return True
    if key in ("lens", "sensor_width", "sensor_height", "width_nm", "pixel_aspect_x", "pixel_aspect_y") and v <= 0:
        return True
    if key in LIGHT_PATH_INTS + ("sample_clamp_direct", "sample_clamp_indirect") and v < 0:
        return True
    if key in ("max_depth", "threads", "energy", "strength", "radius", "size", "size_y", "thickness_nm", "weight") and v < 0:
        return True
    # Camera issue 14, HDR worlds, AO (bindings/scene_desc.cpp: camera_from_dict, settings_from_dict).
    if key in ("focus_distance", "aperture_fstop", "aperture_ratio", "fisheye_fov", "fisheye_lens") and v <= 0:
        return True
    if key in ("ao_distance", "filter_width", "world_map_resolution", "aperture_blades") and v < 0:
        return True
    if key == "world_map_resolution" and v > 16384 or key == "aperture_blades" and v > 16:
        return True
    if key in ("latitude_min", "latitude_max") and abs(v) > math.pi / 2 + 1e-6:
        return True
    if key in ("longitude_min", "longitude_max", "aperture_rotation") and abs(v) > 2 * math.pi + 1e-6:
        return True
    if key.startswith("fisheye_polynomial_k") and abs(v) > 1e6:
        return True
    if abs(v) > 3.5e38:
        return True
    return False


def mutate_parts(rng, parts, section):
    """Mutates one key under parts[section]; returns (expect, tokens, warn). A rejection's
    message must name the key (or, for a list of dicts, its singular: 'elements' -> 'element')."""
    expect, tokens, warn, path = _mutate_parts(rng, parts, section)
    # A value inside a nested description (a spectrum's 'parts', a film's 'layers') may be
    # rejected where the description is used: naming any enclosing key is naming it.
    enclosing = tuple(step for step in path[1:-1] if isinstance(step, str) and step != "elements")
    tokens = tuple(tokens) + enclosing
    return expect, tokens + tuple(t[:-1] for t in tokens if t.endswith("s")), warn


def _mutate_parts(rng, parts, section):
    root = parts
    candidates = [p for p in paths(parts[section], (section,))]
    if not candidates or rng.random() < 0.12:
        # the whole section replaced by something that is not a dict / list
        bad = rng.choice([5, "text", None, [], {"unknown": 1}, NAN])
        if section in ("lights", "materials", "instances", "meshes"):
            if section == "lights" and parts["lights"]:
                parts["lights"][0] = bad
                return "reject", ("light",), (), ()
            return "either", (), (), ()
        parts[section] = bad
        tokens = {"settings": ("settings",), "camera": ("camera",), "world": ("world",)}.get(section, ("spectrum",))
        if bad is None:
            return ("reject" if section == "camera" else "either"), tokens + ("NoneType", "dict"), (), ()
        return "reject", tokens + ("unknown",), (), ()
    path, key = rng.choice(candidates)
    node = container(root, path)
    if isinstance(key, int):
        return "either", (), (), path
    op = rng.random()
    if op < 0.15:
        stranger = misspell(rng, key)
        if stranger in node:
            return "either", (), (), path
        node[stranger] = node[key]
        return "reject", (stranger,), (), ()  # the message must name the stranger itself
    if op < 0.25:
        del node[key]
        return "either", (key,), (), path
    kind = "bool" if (section, key) == ("settings", "spectrum") else KEY_KINDS.get(key, "number")
    value, certain = odd_value(rng, kind)
    node[key] = value
    if kind in ("number", "int") and not isinstance(value, (list, str)):
        certain = certain or number_certainly_bad(key, value)
    if value is None:
        certain = False
    if key == "matrix" and section == "instances":
        return "either", ("matrix",), (), path
    if key == "name" and isinstance(value, str) and "\0" not in value:
        certain = False
    return ("reject" if certain else "either"), (key,), (), path


def dict_case(rng, section):
    parts = base_parts(rng)
    expect, tokens, warn = mutate_parts(rng, parts, section)
    return Case("dict:" + section, f"{section} mutated", lambda core: render(core, parts), expect, tokens, warn=warn)


# ---------------------------------------------------------------------------------------------
# Spectra: nesting, self-reference, sizes, values

def deep_sum(depth):
    d = {"kind": "constant", "value": 0.5}
    for _ in range(depth):
        d = {"kind": "sum", "parts": [d]}
    return d


def spectrum_case(rng):
    roll = rng.randrange(10)
    if roll == 0:
        depth = rng.choice([10, 31, 32, 33, 100, 5000])
        desc = deep_sum(depth)
        expect = "accept" if depth < 32 else "reject"
        tokens = ("parts", "nest")
    elif roll == 1:
        desc = {"kind": "sum", "parts": []}
        desc["parts"].append(desc if rng.random() < 0.5 else {"kind": "sum", "parts": [desc]})
        expect, tokens = "reject", ("itself", "parts")
    elif roll == 2:
        desc = {"kind": "sum", "parts": [{"kind": "constant", "value": 0.001}] * rng.choice([10, 4095, 5000])}
        expect, tokens = ("accept" if len(desc["parts"]) < 4095 else "either"), ("parts",)
    elif roll == 3:
        n = rng.choice([0, 1, 2, 3, 100000])
        w = sorted(rng.uniform(300, 900) for _ in range(n))
        desc = {"kind": "tabulated", "wavelengths_nm": w, "values": [rng.choice([1.0, 1e300, NAN, -1.0, 1e30]) for _ in range(n)]}
        expect, tokens = "either", ("values", "wavelengths_nm")
    elif roll == 4:
        desc = {"kind": "sum"}
        expect, tokens = "reject", ("parts",)
    else:
        parts = {"d": rng.choice(SPECTRA + REFLECTANCES)(rng)}
        expect, tokens, _ = mutate_parts(rng, parts, "d")
        desc = parts["d"]
    use = rng.choice(["values", "world", "light", "element"])
    wavelengths = np.array(rng.choice([[400.0, 550.0, 700.0], [NAN], [], [1e30], np.linspace(360, 830, 50)]), float)

    def run(core):
        if use == "values":
            return core.spectrum_values(desc, wavelengths)
        parts = base_parts(random.Random(1), "spectral")
        if use == "world":
            parts["world"]["spectrum"] = desc
        elif use == "light":
            parts["lights"][0]["spectrum"] = desc
        else:
            parts["materials"][0]["elements"] = [{"type": "spectral_diffuse", "reflectance": desc}]
        return render(core, parts)

    if use == "values" and wavelengths.size and not np.all(np.isfinite(wavelengths)):
        expect, tokens = "reject", tokens + ("wavelengths_nm",)
    if use != "values" and expect == "accept":
        expect = "either"  # a valid spectrum may still be negative, above 1 or black for its use
    return Case("spectrum", f"spectrum {roll} via {use}", run, expect, tokens + ("spectrum", "reflectance"))


