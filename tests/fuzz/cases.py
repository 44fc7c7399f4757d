"""The fuzz cases: malformed scenes, dicts, arrays, CSV files, API arguments and callback misuse,
each generated from (seed, index) alone, so that a failing case is rebuilt by its number.

A case says what it expects: "reject" (an exception of an allowed type whose message names the
offending key or argument, one of `tokens`), "accept" (no exception; a render must be finite and
every dropped or clamped sample announced in its warnings) or "either" (the input is odd but may be
valid: whichever happens must follow the rule that applies). The worker (fuzz.py) checks these;
crashes and hangs are caught by the driver, which runs the worker in a subprocess.
"""

import copy
import math
import os
import random
import tempfile
import threading
import time

import numpy as np


class Case:
    def __init__(self, category, name, run, expect="either", tokens=(), errors=(ValueError, TypeError),
                 warn=()):
        self.category = category
        self.name = name
        self.run = run              # run(core) -> None, a render result dict, or a list of them
        self.expect = expect        # "reject" | "accept" | "either"
        self.tokens = tuple(tokens)  # a rejection's message must contain one of these
        self.errors = tuple(errors)  # exception types a rejection may raise
        self.warn = tuple(warn)     # an accepted render's warnings must contain each of these


# ---------------------------------------------------------------------------------------------
# Values that break things

NAN, INF = float("nan"), float("inf")
BAD_NUMBERS = [NAN, INF, -INF, np.float32("nan"), np.float64("inf")]
ODD_NUMBERS = [0.0, -0.0, -1.0, -1e-30, 1e-30, 1e-11, 1e11, 1e30, -1e30, 1e38, 3.5e38, 1e300, -1e300,
               2 ** 31, 2 ** 63, 10 ** 30, -(2 ** 31), 7, 0.5, 1.0, 100000, np.int64(3), np.float32(2.5)]
NOT_NUMBERS = ["1.0", "", "\0", b"bytes", [1.0], {}, object(), complex(1, 2), [NAN], (1, 2)]
ODD_STRINGS = ["", "nonsense", "\0", "PERSP\0", "ü", "\ud800", "x" * 10000, "D65 ", "d65", "POINT"]


def odd_value(rng, kind="number"):
    """A value that is wrong for `kind` with certainty (True) or maybe (False), and which."""
    roll = rng.random()
    if kind == "number":
        if roll < 0.35:
            return rng.choice(BAD_NUMBERS), True
        if roll < 0.55:
            return rng.choice(NOT_NUMBERS), True
        return rng.choice(ODD_NUMBERS), False
    if kind == "string":
        if roll < 0.4:
            return rng.choice([5, 1.5, None, [], {}, b"AREA", True]), roll < 0.3
        return rng.choice(ODD_STRINGS), False
    if kind == "bool":
        if roll < 0.6:
            return rng.choice(["no", "yes", 2, -1, 0.5, [], {}, NAN]), True
        return rng.choice([True, False, 0, 1, np.bool_(True)]), False
    if kind == "color":
        choices = [([NAN, 0, 0], True), ([1, 1], True), ([1, 1, 1, 1, 1, 1, 1], True), ("red", True),
                   ([INF] * 3, True), ([-1, 0.5, 0.5], False), ([2.0, 2.0, 2.0], False), ([1e30] * 3, False),
                   ([1e39] * 3, True), (5.0, True), ([[1], [2], [3]], True), (np.array([0.5, 0.5, 0.5]), False),
                   ([0.5, "g", 0.5], True), ([0, 0, 0], False), ([1e-40] * 3, False)]
        return rng.choice(choices)
    if kind == "matrix":
        return odd_matrix(rng)
    if kind == "index":  # a refractive index: number, complex, material name or n,k table
        return rng.choice([(NAN, True), (INF, True), (-1.0, True), (complex(1, -1), True), (1e30, True), (0.0, True),
                           ("unobtainium", True), ({}, True), ([1.5], True), (complex(2, 0.5), False), (1e-30, False),
                           (999.0, False), ("water", False), ({"wavelengths_nm": [300.0, 900.0], "n": [1.4, 1.6]}, False),
                           ({"wavelengths_nm": [500.0, 400.0], "n": [1, 1], "k": [0, 0]}, True)])
    if kind == "list":
        return rng.choice([(5, True), ("abc", True), ({}, True), ([], False), ([None], True), ([5], True)])
    if kind == "numbers":  # a list of non-negative numbers (the shutter curve)
        return rng.choice([([NAN, 1.0], True), ([-1.0, 1.0], True), ([0.0, 0.0], True), ([1e39], True), ("curve", True),
                           ([1.0] * 5000, True), ([1.0, "a"], True), ([], False), ([0.0, 1e6], False), ([1e300], True),
                           (np.linspace(0, 1, 256), False), ([INF], True), (5.0, True)])
    if kind == "int":
        return rng.choice([(1.5, True), ("3", True), (NAN, True), (None, False), (-1, False), (2 ** 40, True),
                           (np.int64(2), False), (16384, False), (16385, False), (0, False), ([1], True), (True, False)])
    if kind == "motion":  # motion keys: a list of 2..129 finite 4x4 matrices
        return odd_motion(rng)
    if kind == "dict":
        return rng.choice([(5, True), ("abc", True), ([], True), ({}, False), ({"kind": None}, False)])
    return None, False


def odd_matrix(rng):
    """(matrix, certainly invalid as a camera or light matrix)."""
    m = np.eye(4)
    roll = rng.randrange(12)
    if roll == 0:
        return np.full((4, 4), NAN), True
    if roll == 1:
        m[0, 3] = 1e30
        return m, True
    if roll == 2:
        return np.zeros((4, 4)), True
    if roll == 3:
        m[:3, :3] *= 1e-11
        return m, False
    if roll == 4:
        m[2, 2] = INF
        return m, True
    if roll == 5:
        return np.eye(3), True
    if roll == 6:
        return "identity", True
    if roll == 7:
        return [[1, 0, 0, 0]] * 4, False  # singular but finite
    if roll == 8:
        m[:3, :3] *= 1e11
        return m, False
    if roll == 9:
        m[3] = [1, 2, 3, 4]
        return m, False
    if roll == 10:
        return np.eye(4, dtype=np.float32)[:, ::-1], False
    return [[None] * 4] * 4, True


def odd_motion(rng, still=None):
    """(motion keys, certainly invalid for any camera or object), around the placement `still`."""
    roll = rng.randrange(12)
    still = look_down(6.0) if still is None else still
    if roll == 0:
        return [still, np.full((4, 4), NAN)], True
    if roll == 1:
        return [still], True  # one key
    if roll == 2:
        return [still] * 130, True  # beyond Embree's 129 time steps
    if roll == 3:
        return [still] * 129, False
    if roll == 4:
        m = still.copy()
        m[0, 3] = 1e30
        return [still, m], True
    if roll == 5:
        m = still.copy()
        m[:3, :3] = 0.0  # scale 0 mid-shutter: a camera rejects it, an object renders still
        return [still, m], False
    if roll == 6:
        return "keys", True
    if roll == 7:
        return [still, np.eye(3)], True
    if roll == 8:
        return np.stack([still, still, still]), False  # a (3, 4, 4) array
    if roll == 9:
        m = still.copy()
        m[2, 2] = INF
        return [m, still], True
    if roll == 10:
        return {"keys": [still, still]}, True
    m = still.copy()
    m[:3, :3] *= 1e-11
    return [still, m], False


def translation(x=0.0, y=0.0, z=0.0):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def look_down(height):
    """A camera matrix at (0, 0, height) looking down -Z (Blender's default camera axes)."""
    return translation(0.0, 0.0, height)


# ---------------------------------------------------------------------------------------------
# Valid scenes, as plain parts (dicts and arrays), built and rendered small

def box_arrays(half=1.0, z=0.0):
    v = np.array([[x, y, zz] for zz in (z - half, z + half) for y in (-half, half) for x in (-half, half)], np.float32)
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    t = np.array([tri for a, b, c, d in faces for tri in ((a, b, c), (a, c, d))], np.uint32)
    return v, t


def plane_arrays(half=4.0, z=-1.0):
    storage = np.zeros((5, 3), np.float32)  # one padding row: Embree may share the buffer
    storage[:4] = [(-half, -half, z), (half, -half, z), (half, half, z), (-half, half, z)]
    return storage[:4], np.array([[0, 1, 2], [0, 2, 3]], np.uint32)


SPECTRA = [
    lambda rng: {"kind": "illuminant", "name": rng.choice(["D65", "A", "F2", "F11", "E", "D50"])},
    lambda rng: {"kind": "blackbody", "temperature": rng.uniform(1500, 12000)},
    lambda rng: {"kind": "daylight", "cct": rng.uniform(4000, 25000)},
    lambda rng: {"kind": "tabulated", "wavelengths_nm": [380.0, 500.0, 600.0, 780.0],
                 "values": [rng.uniform(0.1, 1.0) for _ in range(4)]},
    lambda rng: {"kind": "gaussian", "center_nm": rng.uniform(400, 700), "width_nm": rng.uniform(5, 60), "height": 1.0},
    lambda rng: {"kind": "constant", "value": rng.uniform(0.1, 1.0)},
    lambda rng: {"kind": "rgb", "rgb": [rng.random(), rng.random(), rng.random()], "method": rng.choice(["jakob_hanika", "sun"]),
                 "type": "illuminant"},
    lambda rng: {"kind": "sum", "parts": [{"kind": "illuminant", "name": "D65"}, {"kind": "constant", "value": 0.2}]},
]
REFLECTANCES = [
    lambda rng: {"kind": "reference", "name": rng.choice(["CC01", "CC05", "CC13", "TCS08"])},
    lambda rng: {"kind": "constant", "value": rng.uniform(0.0, 1.0)},
    lambda rng: {"kind": "rgb", "rgb": [rng.random(), rng.random(), rng.random()]},
    lambda rng: {"kind": "tabulated", "wavelengths_nm": [380.0, 780.0], "values": [rng.random(), rng.random()]},
]


def random_element(rng, spectral):
    kinds = ["diffuse", "glossy", "mirror", "glass", "emission", "transparent"]
    if spectral:
        kinds += ["thin_film", "thin_film_preset", "conductor", "spectral_diffuse", "spectral_dielectric"]
    kind = rng.choice(kinds)
    color = [round(rng.random(), 3) for _ in range(3)]
    if kind == "diffuse":
        e = {"type": "diffuse", "color": color, "weight": rng.uniform(0.2, 1.0)}
        if spectral and rng.random() < 0.3:
            del e["color"]
            e["spectrum"] = rng.choice(REFLECTANCES)(rng)
        return e
    if kind == "glossy":
        return {"type": "glossy", "color": color, "roughness": rng.random(), "fresnel": rng.choice(["none", "schlick", "dielectric"]),
                "ior": rng.uniform(1.0, 2.5)}
    if kind == "mirror":
        return {"type": "mirror", "color": color, "fresnel": rng.choice(["none", "schlick"])}
    if kind == "glass":
        return {"type": "glass", "color": color, "ior": rng.uniform(1.1, 2.0)}
    if kind == "emission":
        return {"type": "emission", "color": color, "strength": rng.uniform(0.0, 5.0)}
    if kind == "transparent":
        return {"type": "transparent", "color": color, "weight": rng.uniform(0.2, 1.0)}
    if kind == "thin_film":
        return {"type": "thin_film", "layers": [{"n": rng.choice([1.5, "SiO2", complex(2.0, 0.1)]), "thickness_nm": rng.uniform(0, 800)}],
                "substrate": rng.choice(["Au", "Cu", 1.5, complex(0.2, 3.0)]), "ambient": 1.0, "roughness": rng.choice([0.0, 0.3])}
    if kind == "thin_film_preset":
        return {"type": "thin_film", "preset": rng.choice(["gold_500nm_on_copper", "soap_film_400nm"]),
                "roughness": rng.choice([0.0, 0.2]), "thickness_scale": rng.uniform(0.5, 1.5)}
    if kind == "conductor":
        return {"type": "conductor", "n": rng.choice(["Au", "Ag", "Al", complex(0.2, 3.0),
                                                      {"wavelengths_nm": [360.0, 830.0], "n": [0.5, 0.3], "k": [2.0, 4.0]}]),
                "roughness": rng.random()}
    if kind == "spectral_diffuse":
        return {"type": "spectral_diffuse", "reflectance": rng.choice(REFLECTANCES)(rng)}
    return {"type": "spectral_dielectric", "n": rng.choice(["SiO2", "water", 1.5])}


def random_light(rng, spectral):
    kind = rng.choice(["POINT", "SUN", "SPOT", "AREA"])
    m = translation(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(2, 4))
    light = {"type": kind, "matrix": m, "color": [1.0, rng.uniform(0.5, 1), rng.uniform(0.5, 1)], "name": f"L{rng.randrange(100)}"}
    if kind == "SUN":
        light.update(strength=rng.uniform(0.5, 5), angle=rng.uniform(0, 0.3))
    elif kind == "POINT":
        light.update(energy=rng.uniform(10, 500), radius=rng.uniform(0, 0.5))
    elif kind == "SPOT":
        light.update(energy=rng.uniform(10, 500), radius=0.1, spot_size=rng.uniform(0.2, 2.5), spot_blend=rng.random())
    else:
        light.update(energy=rng.uniform(10, 500), shape=rng.choice(["SQUARE", "RECTANGLE", "DISK", "ELLIPSE"]),
                     size=rng.uniform(0.1, 2), size_y=rng.uniform(0.1, 2))
    if spectral and rng.random() < 0.4:
        light["spectrum"] = rng.choice(SPECTRA)(rng)
    return light


PASS_NAMES = ["Depth", "Mist", "Position", "Normal", "Vector", "UV", "IndexOB", "IndexMA", "DiffDir", "DiffInd", "DiffCol",
              "GlossDir", "GlossInd", "GlossCol", "TransDir", "TransInd", "TransCol", "Emit", "Env", "AO"]
PANORAMA_TYPES = ["EQUIRECTANGULAR", "FISHEYE_EQUIDISTANT", "FISHEYE_EQUISOLID", "FISHEYE_LENS_POLYNOMIAL", "MIRRORBALL",
                  "EQUIANGULAR_CUBEMAP_FACE"]


def rotation_z(angle):
    m = np.eye(4)
    m[:2, :2] = [[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]]
    return m


def random_panorama(rng):
    """Cycles' panoramic camera keys, valid."""
    p = {"type": "PANO", "panorama_type": rng.choice(PANORAMA_TYPES)}
    if rng.random() < 0.5:
        p.update(fisheye_fov=rng.uniform(0.2, 2 * math.pi), fisheye_lens=rng.uniform(1.0, 20.0))
    if rng.random() < 0.5:
        p.update(latitude_min=-rng.uniform(0, math.pi / 2), latitude_max=rng.uniform(0, math.pi / 2),
                 longitude_min=-rng.uniform(0, math.pi), longitude_max=rng.uniform(0, math.pi))
    if rng.random() < 0.3:
        p.update({f"fisheye_polynomial_k{i}": rng.uniform(-0.1, 0.1) for i in range(5)})
    return p


def random_dof(rng):
    """Blender's camera.data.dof, valid."""
    return {"use_dof": rng.random() < 0.8, "focus_distance": rng.uniform(0.5, 20.0), "aperture_fstop": rng.choice([0.5, 2.8, 16.0]),
            "aperture_blades": rng.choice([0, 3, 5, 16]), "aperture_rotation": rng.uniform(-math.pi, math.pi),
            "aperture_ratio": rng.choice([0.5, 1.0, 2.0])}


def base_parts(rng, flavour=None):
    """A small valid scene: settings, camera, lights, world, materials, meshes and instances."""
    flavour = flavour or rng.choice(["rgb", "hybrid", "spectral", "composite", "hero", "auto"])
    spectral = flavour != "rgb"
    settings = {"samples": rng.choice([1, 2]), "max_depth": rng.choice([1, 3]), "threads": rng.choice([0, 1, 2]),
                "tile_size": rng.choice([4, 8, 16]), "seed": rng.randrange(100), "transparent": rng.random() < 0.2}
    if flavour in ("spectral", "hybrid", "composite", "hero", "auto"):
        settings["mode"] = "spectral" if flavour == "spectral" else "hybrid"
        rep = {"composite": "composite", "hero": "hero", "auto": "auto"}.get(flavour, "sampled")
        settings["spectral"] = {"representation": rep, "samples": rng.choice([4, 8, 16]), "fourier_terms": 8,
                                "max_spikes": 8, "lambda_min_nm": 380.0, "lambda_max_nm": 780.0}
    elif rng.random() < 0.3:
        # Spectral settings are validated whether or not the scene does spectral work.
        settings["spectral"] = {"representation": rng.choice(["sampled", "hero", "composite", "auto"]), "samples": 8,
                                "lambda_min_nm": 400.0, "lambda_max_nm": 700.0, "tolerance": 0.5, "film_samples_per_bin": 1}
    if rng.random() < 0.2:
        settings["mode"] = rng.choice(["rgb", "rgb_integrated", "hybrid", "spectral"])
    # The path integrator (the default) and its light path settings; the Whitted tracer.
    if rng.random() < 0.3:
        settings["integrator"] = rng.choice(["path", "whitted"])
    if rng.random() < 0.4:
        for key in LIGHT_PATH_INTS:
            if rng.random() < 0.5:
                settings[key] = rng.choice([0, 1, 2, 4, 12])
        for key in ("sample_clamp_direct", "sample_clamp_indirect"):
            if rng.random() < 0.3:
                settings[key] = rng.choice([0.0, 0.5, 10.0])
        if rng.random() < 0.3:
            settings["direct_light_sampling"] = rng.choice(["multiple_importance", "next_event_estimation", "forward_path_tracing"])
        if rng.random() < 0.3:
            settings["rgb_to_spectrum"] = rng.choice(["smooth", "primaries", "jakob_hanika"])
    if rng.random() < 0.15:
        settings["region"] = [1, 1, 4, 4]
    if rng.random() < 0.05:
        settings["spectral_exr"] = os.path.join(tempfile.gettempdir(), f"morpho_fuzz_{os.getpid()}.exr")
    if rng.random() < 0.1:
        settings.update(rows_bottom_up=True, world_lighting=rng.random() < 0.5, hybrid_passes=True, spectrum=True)
    # farm's frame seeds, the HDR world's importance map, the light and data passes with AO.
    if rng.random() < 0.3:
        settings["frame"] = rng.choice([0, 1, 250, -7, 2 ** 31 - 1])
    if rng.random() < 0.2:
        settings["world_map_resolution"] = rng.choice([0, 2, 16, 64])
    if rng.random() < 0.2:
        settings["passes"] = rng.sample(PASS_NAMES, rng.randint(1, 4))
        settings["ao_distance"] = rng.choice([0.0, 0.5, 10.0, 1e6])
    if rng.random() < 0.1:
        settings["filter_width"] = rng.choice([0.0, 1.5, 10.0])
    camera = {"type": rng.choice(["PERSP", "ORTHO"]), "matrix": look_down(6.0), "lens": 35.0, "sensor_width": 36.0,
              "sensor_height": 24.0, "sensor_fit": "AUTO", "ortho_scale": 8.0, "shift_x": 0.0, "shift_y": 0.0,
              "clip_start": 0.1, "clip_end": 100.0, "resolution_x": rng.choice([6, 9, 12]), "resolution_y": rng.choice([5, 8, 10]),
              "resolution_percentage": 100, "pixel_aspect_x": 1.0, "pixel_aspect_y": 1.0}
    if rng.random() < 0.15:
        camera.update(random_panorama(rng))
    if rng.random() < 0.2:
        camera.update(random_dof(rng))
    if rng.random() < 0.15:
        camera["motion"] = [look_down(6.0), translation(rng.uniform(-0.5, 0.5), 0.0, 6.0)]
        if rng.random() < 0.5:
            camera["shutter_curve"] = [rng.random() for _ in range(rng.choice([2, 16]))] + [1.0]
    materials = [{"name": f"M{i}", "elements": [random_element(rng, spectral) for _ in range(rng.randint(1, 3))]}
                 for i in range(2)]
    world = {"color": [0.05, 0.06, 0.08], "strength": 1.0}
    if spectral and rng.random() < 0.3:
        world["spectrum"] = rng.choice(SPECTRA)(rng)
    plane_v, plane_t = plane_arrays()
    box_v, box_t = box_arrays(0.8)
    meshes = [{"name": "plane", "vertices": plane_v, "triangles": plane_t},
              {"name": "box", "vertices": box_v, "triangles": box_t,
               "material_indices": np.array([i % 2 for i in range(len(box_t))], np.uint32)}]
    instances = [{"mesh": 0, "matrix": np.eye(4), "materials": [0], "name": "Ground"},
                 {"mesh": 1, "matrix": translation(0, 0, 0.5), "materials": [1, 0], "name": "Box"}]
    if rng.random() < 0.15:  # object motion blur: the box slides and turns over the shutter
        instances[1]["motion"] = [translation(0, 0, 0.5), translation(rng.uniform(0, 1), 0, 0.5) @ rotation_z(rng.uniform(0, 1))]
    if rng.random() < 0.1:  # deformation motion blur: the box's vertices at 2..3 steps
        steps = rng.choice([2, 3])
        meshes[1]["motion_vertices"] = np.stack([box_v * (1.0 + 0.2 * k) for k in range(steps)]).astype(np.float32)
    return {"settings": settings, "camera": camera, "lights": [random_light(rng, spectral) for _ in range(rng.randint(1, 2))],
            "world": world, "materials": materials, "meshes": meshes, "instances": instances}


def build(core, parts):
    scene = core.Scene()
    ids = [scene.add_material(m) for m in parts["materials"]]
    meshes = [scene.add_mesh(m["name"], m["vertices"], m["triangles"], corner_normals=m.get("corner_normals"),
                             corner_uvs=m.get("corner_uvs"), material_indices=m.get("material_indices"),
                             motion_vertices=m.get("motion_vertices"))
              for m in parts["meshes"]]
    for inst in parts["instances"]:
        mesh = meshes[inst["mesh"]] if isinstance(inst["mesh"], int) and 0 <= inst["mesh"] < len(meshes) else inst["mesh"]
        scene.add_instance(mesh, inst["matrix"],
                           materials=[ids[i] if isinstance(i, int) and 0 <= i < len(ids) else i for i in inst["materials"]],
                           name=inst.get("name", ""), terminator_offset=inst.get("terminator_offset", 0.1),
                           motion=inst.get("motion"))
    for light in parts["lights"]:
        scene.add_light(light)
    scene.set_world(parts["world"])
    scene.set_camera(parts["camera"])
    return scene


def deadline(seconds):
    """A cancel callback: valid but slow inputs (10^5 samples) stop after `seconds`."""
    start = time.monotonic()
    return lambda: time.monotonic() - start > seconds


def render(core, parts, **callbacks):
    scene = build(core, parts)
    callbacks.setdefault("cancel", deadline(3.0))
    result = scene.render(parts["settings"], **callbacks)
    result["scene_warnings"] = scene.warnings()
    return result


# ---------------------------------------------------------------------------------------------
# Dict mutations: every key of a description, replaced, deleted, misspelt or joined by a stranger

LIGHT_PATH_INTS = ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces", "transparent_max_bounces",
                   "min_light_bounces")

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


# ---------------------------------------------------------------------------------------------
# Arrays of add_mesh and add_instance

def array_case(rng):
    parts = base_parts(rng, "rgb")
    mesh = parts["meshes"][1]
    key = rng.choice(["vertices", "triangles", "corner_normals", "corner_uvs", "material_indices"])
    n_tri = len(mesh["triangles"])
    roll = rng.randrange(12)
    expect = "either"
    base = {"vertices": mesh["vertices"], "triangles": mesh["triangles"],
            "corner_normals": np.tile(np.float32([0, 0, 1]), (n_tri * 3, 1)),
            "corner_uvs": np.zeros((n_tri * 3, 2), np.float32), "material_indices": mesh["material_indices"]}[key]
    if roll == 0:
        value, expect = base.astype(np.float64 if base.dtype != np.float64 else np.float32), "reject"
    elif roll == 1:
        value, expect = base.reshape(-1), ("reject" if base.ndim == 2 else "accept")
    elif roll == 2:
        value = base.copy()
        if value.dtype.kind == "f":
            value.flat[rng.randrange(value.size)] = rng.choice([NAN, INF, 1e30, 1e20, -1e13, 0.0])
        else:
            value.flat[rng.randrange(value.size)] = rng.choice([2 ** 32 - 1, 8, 9, 1000, 7])
        expect = "either"
    elif roll == 3:
        value, expect = (base.T if base.ndim == 2 else base[::-1]), "either"
        if base.ndim == 2:
            expect = "reject"
    elif roll == 4:
        value, expect = base.tolist(), "reject"
    elif roll == 5:
        value = base[:0]
        expect = "either"
    elif roll == 6:
        value, expect = np.concatenate([base, base]), ("either" if key == "vertices" else "reject")
    elif roll == 7:
        value, expect = None, ("reject" if key in ("vertices", "triangles") else "accept")
    elif roll == 8:
        value, expect = base.astype(np.int32) if base.dtype.kind == "u" else base.astype(np.float16), "reject"
    elif roll == 9:
        strided = np.zeros((base.shape[0] * 2,) + base.shape[1:], base.dtype)
        strided[::2] = base
        value, expect = strided[::2], "reject"
    elif roll == 10:
        value = np.full_like(base, rng.choice([NAN, 0.0, -0.0]) if base.dtype.kind == "f" else 0)
        expect = "either"
    else:
        value, expect = "array", "reject"
    mesh[key] = value
    # The shapes of the per-corner and per-triangle arrays follow from 'triangles'.
    tokens = (key, "index", "vertex") + (("corner_normals", "corner_uvs", "material_indices") if key == "triangles" else ())
    return Case("array", f"{key} variant {roll}", lambda core: render(core, parts), expect, tokens)


def mutation_after_add_case(rng):
    """The borrowed arrays changed after add_mesh: the views are read-only; written through their
    base array the next render must still check the indices (and never read out of bounds)."""
    through_base = rng.random() < 0.5
    which = rng.choice(["triangles", "vertices"])

    def run(core):
        parts = base_parts(random.Random(2), "rgb")
        box_v, box_t = box_arrays(0.8)
        tri_storage = np.zeros(box_t.size + 3, np.uint32)
        tri = tri_storage[:box_t.size].reshape(box_t.shape)
        tri[:] = box_t
        vertex_storage = np.zeros(box_v.size + 3, np.float32)
        vertices = vertex_storage[:box_v.size].reshape(box_v.shape)
        vertices[:] = box_v
        parts["meshes"][1].update(vertices=vertices, triangles=tri)
        scene = build(core, parts)
        scene.render(parts["settings"])
        if through_base:
            if which == "triangles":
                tri_storage[4] = 10 ** 6
            else:
                vertex_storage[:6] = 1e30
        else:
            (tri if which == "triangles" else vertices)[0, 0] = 1  # read-only: ValueError
        return scene.render(parts["settings"])

    expect = "reject" if (which == "triangles" or not through_base) else "either"
    return Case("array", f"mutate {which} after add_mesh ({'base' if through_base else 'view'})", run, expect,
                ("index", "read-only"))


def instance_case(rng):
    parts = base_parts(rng, "rgb")
    inst = parts["instances"][1]
    roll = rng.randrange(8)
    expect, tokens, warn = "either", ("matrix",), ()
    if roll < 4:
        m = np.eye(4)
        variant = rng.randrange(9)
        if variant == 0:
            m[:] = NAN
        elif variant == 1:
            m[:3, :3] = 0.0  # Blender's scale 0
        elif variant == 2:
            m[:3, :3] *= 1e-11
        elif variant == 3:
            m[:3, 3] = 1e30
        elif variant == 4:
            m[:3, :3] *= 1e13
        elif variant == 5:
            m[0, 0] = INF
        elif variant == 6:
            m[:3, :3] *= rng.choice([1e-9, 1e-6, 1e6])
        elif variant == 7:
            m[2] = m[1]  # singular: two equal rows
        else:
            m[:3, :3] = -m[:3, :3]
        inst["matrix"] = m
        if variant in (0, 1, 2, 3, 4, 5, 7):
            expect, warn = "accept", ("skipped",)
    elif roll == 4:
        inst["mesh"] = rng.choice([5, -1, 2 ** 40, "box", 1.5])
        expect, tokens = "reject", ("mesh",)
    elif roll == 5:
        inst["materials"] = rng.choice([[99], [-5, 0], ["a"], [2 ** 40], [0] * 1000])
        expect, tokens = "either", ("material",)
    elif roll == 6:
        inst["terminator_offset"] = rng.choice([NAN, -1.0, 2.0, 0.5, INF])
        tokens = ("terminator_offset",)
    else:
        parts["meshes"][1]["material_indices"] = np.array([rng.choice([0, 1, 5, 2 ** 31]) for _ in range(12)], np.uint32)
        expect, tokens = "accept", ()

    def run(core):
        result = render(core, parts)
        if warn and not any(w in text for text in result["scene_warnings"] for w in warn):
            raise AssertionError(f"no warning {warn} in {result['scene_warnings']}")
        return result

    return Case("instance", f"instance variant {roll}", run, expect, tokens)


# ---------------------------------------------------------------------------------------------
# CSV files and paths

def csv_case(rng, directory):
    roll = rng.randrange(14)
    path = os.path.join(directory, f"fuzz_{rng.randrange(10 ** 9)}.csv")
    good = "# comment\nwavelength_nm,value\n380,0.5\n500,0.7\n780,0.2\n"
    content, expect = None, "either"
    if roll == 0:
        content = good.encode()
        expect = "accept"
    elif roll == 1:
        content = good.encode().replace(b"0.7", b"\xff\xfe")
        expect = "reject"
    elif roll == 2:
        content = b"\xef\xbb\xbf" + good.encode().replace(b"\n", b"\r\n")
        expect = "accept"
    elif roll == 3:
        content = good.encode().replace(b"500", b"300")
        expect = "reject"
    elif roll == 4:
        content = b"wavelength_nm,value\n380,nan\n400,1e400\n"
        expect = "reject"
    elif roll == 5:
        content = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 400)))
    elif roll == 6:
        content = b""
        expect = "reject"
    elif roll == 7:
        content = ("wavelength_nm,value\n" + "\n".join(f"{380 + i * 0.001},{i}" for i in range(20000))).encode()
        expect = "accept"
    elif roll == 8:
        path = directory  # a directory
        expect = "reject"
    elif roll == 9:
        path = os.path.join(directory, "missing.csv")
        expect = "reject"
    elif roll == 10:
        path = directory + "/a\0b.csv"
        expect = "reject"
    elif roll == 11:
        path = os.path.join(directory, "huge.csv")
        if not os.path.exists(path):
            with open(path, "wb") as stream:
                stream.truncate(80 << 20)  # sparse: 80 MiB of NUL bytes, above the 64 MiB limit
        content = None
        expect = "reject"
    elif roll == 12:
        path = "/dev/zero"
        expect = "reject"
    else:
        content = good.encode().replace(b"wavelength_nm,value", b"wavelength_nm,value,extra")
        expect = "reject"
    via = rng.choice(["read_csv", "spectrum", "parse_csv"])
    if via == "parse_csv" and (content is None or roll in (8, 9, 10, 12)):
        via = "read_csv"
    column = rng.choice([None, "value", "nope"])
    if column == "nope" and via == "spectrum" and expect == "accept":
        expect = "reject"

    def run(core):
        if content is not None:
            with open(path, "wb") as stream:
                stream.write(content)
        if via == "read_csv":
            return core.read_csv(path)
        if via == "parse_csv":
            return core.parse_csv(content.decode("utf-8", "surrogateescape"), "fuzz.csv")
        desc = {"kind": "csv", "path": path}
        if column:
            desc["column"] = column
        return core.spectrum_values(desc, np.array([400.0, 500.0]))

    return Case("csv", f"csv {roll} via {via}", run, expect, (path[:20], "path", "fuzz.csv", "column", "text", "CSV", "csv"))


# ---------------------------------------------------------------------------------------------
# The color and optics API: one argument odd, the others valid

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


# ---------------------------------------------------------------------------------------------
# Callbacks and threads: the concurrency contract

def slow_parts(samples=4096):
    parts = base_parts(random.Random(3), "rgb")
    parts["settings"].update(samples=samples, tile_size=4096, threads=2)
    parts["camera"].update(resolution_x=32, resolution_y=32)
    return parts


def callback_case(rng):
    roll = rng.randrange(11)

    if roll == 0:
        calls = rng.randrange(0, 4)

        def run(core):
            count = [0]

            def cancel():
                count[0] += 1
                if count[0] > calls:
                    raise KeyboardInterrupt
                return False
            return render(core, slow_parts(), cancel=cancel)
        return Case("callback", f"KeyboardInterrupt in cancel at call {calls}", run, "reject", ("",), errors=(KeyboardInterrupt,))
    if roll == 1:
        def run(core):
            def progress(done, total):
                raise KeyError("raised by progress")
            return render(core, slow_parts(), progress=progress)
        return Case("callback", "progress raises KeyError", run, "reject", ("raised by progress",), errors=(KeyError,))
    if roll == 2:
        edit = rng.choice(["add_light", "set_world", "set_camera", "add_material", "add_mesh", "render", "benchmark_rays",
                           "add_instance"])

        def run(core):
            parts = slow_parts()
            scene = build(core, parts)

            def progress(done, total):
                if edit == "add_light":
                    scene.add_light({"type": "SUN", "strength": 1.0})
                elif edit == "set_world":
                    scene.set_world({"color": [1, 0, 0], "strength": 1.0})
                elif edit == "set_camera":
                    scene.set_camera(parts["camera"])
                elif edit == "add_material":
                    scene.add_material({"name": "x", "elements": [{"type": "diffuse"}]})
                elif edit == "add_mesh":
                    v, t = box_arrays()
                    scene.add_mesh("m", v, t)
                elif edit == "add_instance":
                    scene.add_instance(0, np.eye(4))
                elif edit == "render":
                    scene.render({"samples": 1})
                else:
                    scene.benchmark_rays(repeats=1)
            return scene.render(parts["settings"], progress=progress)
        return Case("callback", f"progress calls {edit}", run, "reject", ("rendering",), errors=(RuntimeError,))
    if roll == 3:
        class Bad:
            def __bool__(self):
                raise ZeroDivisionError("bool of cancel's result")

        def run(core):
            return render(core, slow_parts(), cancel=lambda: Bad())
        return Case("callback", "cancel's result cannot be bool()", run, "reject", ("bool",), errors=(ZeroDivisionError,))
    if roll == 4:
        def run(core):
            parts = slow_parts(64)
            scene = build(core, parts)
            results, errors = [], []

            def worker():
                try:
                    results.append(scene.render(parts["settings"]))
                except RuntimeError as error:
                    errors.append(str(error))
            threads = [threading.Thread(target=worker) for _ in range(2)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            if errors and not all("rendering" in e for e in errors):
                raise AssertionError(f"unclear error: {errors}")
            if not results:
                raise AssertionError("neither render finished")
            return results
        return Case("callback", "two renders of one scene on two threads", run, "accept")
    if roll == 5:
        edit = rng.choice(["add_light", "set_world", "add_material", "set_camera", "add_mesh"])

        def run(core):
            parts = slow_parts(100000)
            scene = build(core, parts)
            outcome = {}
            stop = threading.Event()

            def target():
                outcome["result"] = scene.render(parts["settings"], cancel=stop.is_set)
            thread = threading.Thread(target=target)
            thread.start()
            deadline = time.monotonic() + 15.0  # a loaded machine may start the thread late
            while not scene.rendering and thread.is_alive() and time.monotonic() < deadline:
                time.sleep(0.001)
            refused = 0
            for _ in range(20):
                try:
                    if edit == "add_light":
                        scene.add_light({"type": "POINT", "energy": 1.0})
                    elif edit == "set_world":
                        scene.set_world({"color": [0.2, 0.2, 0.2]})
                    elif edit == "add_material":
                        scene.add_material({"elements": []})
                    elif edit == "add_mesh":
                        v, t = box_arrays()
                        scene.add_mesh("m", v, t)
                    else:
                        scene.set_camera(parts["camera"])
                except RuntimeError as error:
                    if "rendering" not in str(error):
                        raise
                    refused += 1
                time.sleep(0.005)
            stop.set()
            thread.join()
            if refused == 0:
                raise AssertionError("no edit was refused while the scene rendered")
            if not outcome["result"]["cancelled"]:
                raise AssertionError("the render was not cancelled")
            scene.add_light({"type": "POINT", "energy": 1.0})  # accepted again once it returned
            return outcome["result"]
        return Case("callback", f"{edit} from another thread while rendering", run, "accept")
    if roll == 6:
        after = rng.uniform(0.0, 0.5)

        def run(core):
            parts = slow_parts(10 ** 6)
            start = time.monotonic()
            result = render(core, parts, cancel=lambda: time.monotonic() - start > after)
            if time.monotonic() - start > after + 8.0:
                raise AssertionError(f"cancel took {time.monotonic() - start - after:.1f} s inside one tile")
            if not result["cancelled"]:
                raise AssertionError("not cancelled")
            return result
        return Case("callback", "cancel inside one huge tile", run, "accept")
    if roll == 7:
        bad = rng.choice([5, "cancel", [], object()])
        key = rng.choice(["progress", "cancel"])
        return Case("callback", f"{key} not callable", lambda core: render(core, base_parts(random.Random(4), "rgb"), **{key: bad}),
                    "reject", (key,), errors=(TypeError,))
    if roll == 8:
        return Case("callback", "progress with the wrong signature",
                    lambda core: render(core, base_parts(random.Random(5), "rgb"), progress=lambda: None), "reject",
                    ("positional", "argument"), errors=(TypeError,))
    if roll == 9:
        repeats = rng.choice([0, -1, 1, 2, 10 ** 6, 2 ** 40])
        threads = rng.choice([0, 1, -1, 10 ** 5])

        def run(core):
            scene = build(core, base_parts(random.Random(6), "rgb"))
            return scene.benchmark_rays(threads=threads, repeats=repeats)
        return Case("callback", f"benchmark_rays(threads={threads}, repeats={repeats})", run, "either", ("repeats", "threads"))

    def run(core):  # roll == 10: progress that sleeps: the render goes on and finishes
        return render(core, slow_parts(8), progress=lambda d, t: time.sleep(0.01))
    return Case("callback", "slow progress callback", run, "accept")


# ---------------------------------------------------------------------------------------------
# Valid but extreme: deep mirrors, nested glass, bright lights, many spikes, odd sizes

def mirror_box(rng, glass):
    parts = base_parts(rng, "rgb")
    v, t = box_arrays(3.0)
    t = t[:, ::-1].copy()  # facing inwards
    parts["meshes"] = [{"name": "room", "vertices": v, "triangles": t}, {"name": "ball", "vertices": box_arrays(0.5)[0],
                                                                         "triangles": box_arrays(0.5)[1]}]
    parts["materials"] = [{"name": "mirror", "elements": [{"type": "mirror", "color": [1, 1, 1]}]},
                          {"name": "glass", "elements": [{"type": "glass", "color": [1, 1, 1], "ior": 1.5}]}]
    parts["instances"] = [{"mesh": 0, "matrix": np.eye(4), "materials": [0]}]
    if glass:
        parts["instances"] += [{"mesh": 1, "matrix": translation(0, 0, 0), "materials": [1]},
                               {"mesh": 1, "matrix": translation(0, 0, 0) @ np.diag([0.6, 0.6, 0.6, 1]), "materials": [1]}]
    parts["camera"]["matrix"] = translation(0, 0, 2.0)
    parts["lights"] = [{"type": "POINT", "matrix": translation(1, 1, 1), "energy": 100.0}]
    if rng.random() < 0.5:
        parts["settings"].update(integrator="whitted", max_depth=rng.choice([8, 128, 129, 600, 1024]), samples=1)
    else:  # the path integrator loops: every cap up to 1024 ends
        caps = rng.choice([8, 128, 1024])
        parts["settings"].update({key: caps for key in LIGHT_PATH_INTS}, integrator="path", samples=1)
    return parts


def extreme_case(rng):
    roll = rng.randrange(12)
    warn = ()
    if roll in (0, 1):
        parts = mirror_box(rng, roll == 1)
        if parts["settings"]["integrator"] == "whitted" and parts["settings"]["max_depth"] > 128:
            warn = ("max_depth",)
    elif roll == 2:
        parts = base_parts(rng, "composite")
        parts["lights"] = [{"type": "SUN", "matrix": np.eye(4), "strength": 1.0, "spectrum": {"kind": "illuminant", "name": f"F{i}"}}
                           for i in range(1, 13)]
        parts["settings"]["spectral"].update(max_spikes=rng.choice([0, 16, 256]), fourier_terms=rng.choice([1, 8, 64]))
        parts["materials"][0]["elements"] = [{"type": "thin_film", "preset": "soap_film_400nm"}]
    elif roll == 3:
        parts = base_parts(rng, "rgb")
        parts["lights"] = [{"type": "POINT", "matrix": translation(0, 0, 0.5 + 1e-4), "energy": rng.choice([1e19, 9.9e19]),
                            "radius": 0.0}]
        parts["materials"][0]["elements"] = [{"type": "emission", "color": [1, 1, 1], "strength": 1e19}]
    elif roll == 4:
        parts = base_parts(rng)
        parts["camera"].update(resolution_x=rng.choice([1, 2, 700]), resolution_y=rng.choice([1, 3]), resolution_percentage=rng.choice([100, 300]))
        parts["settings"]["tile_size"] = rng.choice([1, 65536])
        parts["settings"].pop("region", None)  # a region beyond a 1-pixel frame is rightly rejected
    elif roll == 5:
        parts = base_parts(rng)
        # 60000 x 4097 is within the pixel limit: it fails on memory, under the worker's address-space
        # limit, which a sanitizer run cannot set; there only frames beyond the pixel limit.
        sizes = [65536, 40000] if "libasan" in os.environ.get("LD_PRELOAD", "") else [65536, 40000, 4097]
        parts["camera"].update(resolution_x=rng.choice([65536, 60000]), resolution_y=rng.choice(sizes))
        return Case("extreme", "enormous resolution", lambda core: render(core, parts), "either", ("resolution",),
                    errors=(ValueError, MemoryError))
    elif roll == 6:
        parts = base_parts(rng, "spectral")
        parts["settings"]["spectral"].update(samples=rng.choice([1, 416]), lambda_min_nm=rng.choice([360.0, 500.0]),
                                             lambda_max_nm=rng.choice([501.0, 830.0]))
        if rng.random() < 0.3:
            parts["settings"]["spectral"].update(lambda_min_nm=500.0, lambda_max_nm=500.0001)
            return Case("extreme", "a 0.0001 nm spectral range", lambda core: render(core, parts), "reject", ("lambda_max_nm",))
    elif roll == 7:
        parts = base_parts(rng, "hero")
        parts["settings"]["spectral"]["samples"] = rng.choice([1, 64])
    elif roll == 8:
        parts = base_parts(rng)
        parts["settings"].update(threads=rng.choice([1, 1024]), samples=rng.choice([1, 3]), seed=rng.choice([0, 2 ** 32 - 1]))
    elif roll == 9:
        parts = base_parts(rng)
        w, h = parts["camera"]["resolution_x"], parts["camera"]["resolution_y"]
        parts["settings"]["region"] = rng.choice([[0, 0, 1, 1], [w - 1, h - 1, w, h], [0, 0, w + 100, h + 100], [2, 1, 3, 2]])
    elif roll == 10:
        parts = base_parts(rng)
        parts["camera"].update(lens=rng.choice([1e-3, 1e6]), sensor_width=rng.choice([1e-3, 1e6]),
                               shift_x=rng.choice([-1e3, 0.0, 1e3]), clip_end=rng.choice([1e30, 0.2]),
                               type=rng.choice(["PERSP", "ORTHO"]), ortho_scale=rng.choice([1e-6, 1e12]))
        # Each within its range; together the view plane may still exceed the coordinate limit.
        return Case("extreme", "extreme camera", lambda core: render(core, parts), "either", ("view plane",))
    else:
        parts = base_parts(rng)
        for inst in parts["instances"]:
            inst["matrix"] = inst["matrix"] @ np.diag([rng.choice([1e-9, 1e-4, 1e4]), 1.0, 1.0, 1.0])
    return Case("extreme", f"extreme {roll}", lambda core: render(core, parts), "accept", (), warn=warn)


# ---------------------------------------------------------------------------------------------
# Motion blur (camera issue 14): camera and object keys, deforming meshes

def motion_case(rng):
    parts = base_parts(rng, rng.choice(["rgb", "hybrid"]))
    target = rng.choice(["camera", "object", "object", "vertices"])
    if target == "camera":
        keys, certain = odd_motion(rng, parts["camera"]["matrix"])
        parts["camera"]["motion"] = keys
        return Case("motion", "camera motion", lambda core: render(core, parts), "reject" if certain else "either", ("motion",))
    if target == "object":
        inst = parts["instances"][1]
        roll = rng.randrange(12)
        keys, certain = odd_motion(random.Random(roll), inst["matrix"])
        inst["motion"] = keys
        warn = ("without motion blur",) if roll in (5, 11) else ()  # scale 0 or 1e-11 mid-shutter: still
        expect = "reject" if certain else ("accept" if roll in (3, 5, 8, 11) else "either")

        def run(core):
            result = render(core, parts)
            if warn and not any(w in text for text in result["scene_warnings"] for w in warn):
                raise AssertionError(f"no warning {warn} in {result['scene_warnings']}")
            return result

        return Case("motion", f"object motion variant {roll}", run, expect, ("motion",))
    box = parts["meshes"][1]
    v = box["vertices"]
    roll = rng.randrange(10)
    steps = np.stack([v, v * 1.1]).astype(np.float32)
    expect, warn = "reject", ()
    if roll == 0:
        steps[1, rng.randrange(len(v))] = rng.choice([NAN, INF])
        expect, warn = "accept", ("NaN/Inf",)
    elif roll == 1:
        steps = steps[:1]
    elif roll == 2:
        steps = np.stack([v] * 130).astype(np.float32)
    elif roll == 3:
        steps = steps.astype(np.float64)
    elif roll == 4:
        steps = np.zeros((2, len(v) + 1, 3), np.float32)
    elif roll == 5:
        steps[1, 0] = 1e30
        expect = "either"
    elif roll == 6:
        steps = steps.tolist()
    elif roll == 7:
        steps = np.stack([v * (1.0 + k / 128.0) for k in range(129)]).astype(np.float32)
        expect = "accept"
    elif roll == 8:
        steps = np.zeros((2, len(v), 6), np.float32)[:, :, ::2]
    else:
        steps = np.zeros((2, len(v), 3), np.float32)  # collapsed at every step: nothing to hit
        expect = "accept"
    box["motion_vertices"] = steps
    return Case("motion", f"motion_vertices variant {roll}", lambda core: render(core, parts), expect,
                ("motion_vertices", "motion"), warn=warn)


# Depth of field and panoramic cameras: every parameter at the ends of its range (accepted, and
# finite), and beyond them (rejected, naming the key).
LENS_LIMITS = {
    "focus_distance": ([1e-6, 1e12, 1e30], [0.0, -1.0, 1e31]),
    "aperture_fstop": ([1e-5, 1e6], [0.0, -2.8, 1e7]),
    "aperture_blades": ([0, 3, 16], [-1, 17, 2.5]),
    "aperture_rotation": ([-2 * math.pi, 2 * math.pi], [7.0, -100.0]),
    "aperture_ratio": ([1e-3, 1e3], [0.0, -1.0, 1e4]),
    "fisheye_fov": ([1e-3, 10 * math.pi], [0.0, -1.0, 40.0]),
    "fisheye_lens": ([1e-3, 1e6], [0.0, -10.5, 1e7]),
    "latitude_min": ([-math.pi / 2, math.pi / 2], [-2.0, 2.0]),
    "latitude_max": ([-math.pi / 2, math.pi / 2], [2.0, -1.6]),
    "longitude_min": ([-2 * math.pi, 2 * math.pi], [-7.0, 7.0]),
    "longitude_max": ([-2 * math.pi, 2 * math.pi], [7.0, -7.0]),
    **{f"fisheye_polynomial_k{i}": ([-1e6, 1e6, 0.0], [1e7, -1e7]) for i in range(5)},
}


def lens_case(rng):
    parts = base_parts(rng, "rgb")
    camera = parts["camera"]
    camera.update(random_dof(rng), use_dof=True)
    if rng.random() < 0.6:
        camera.update(random_panorama(rng))
    key = rng.choice(sorted(LENS_LIMITS))
    good, bad = LENS_LIMITS[key]
    if rng.random() < 0.5:
        camera[key] = rng.choice(good)
        expect = "accept"
    else:
        camera[key] = rng.choice(bad + BAD_NUMBERS + ["2", None])
        expect = "either" if camera[key] is None else "reject"
    if rng.random() < 0.3:
        camera["motion"] = [camera["matrix"], camera["matrix"] @ rotation_z(rng.uniform(-3, 3))]
    return Case("lens", f"camera '{key}' = {camera[key]!r}", lambda core: render(core, parts), expect, (key,))


def valid_case(rng):
    parts = base_parts(rng)
    return Case("valid", "random valid scene", lambda core: render(core, parts), "accept")


# ---------------------------------------------------------------------------------------------

CATEGORIES = [
    ("settings", 10, lambda rng, d: dict_case(rng, "settings")),
    ("camera", 8, lambda rng, d: dict_case(rng, "camera")),
    ("lights", 8, lambda rng, d: dict_case(rng, "lights")),
    ("world", 5, lambda rng, d: dict_case(rng, "world")),
    ("materials", 14, lambda rng, d: dict_case(rng, "materials")),
    ("spectrum", 10, lambda rng, d: spectrum_case(rng)),
    ("array", 8, lambda rng, d: array_case(rng)),
    ("array_after", 2, lambda rng, d: mutation_after_add_case(rng)),
    ("instance", 6, lambda rng, d: instance_case(rng)),
    ("motion", 6, lambda rng, d: motion_case(rng)),
    ("lens", 5, lambda rng, d: lens_case(rng)),
    ("csv", 6, csv_case),
    ("api", 14, lambda rng, d: api_case(rng)),
    ("callback", 3, lambda rng, d: callback_case(rng)),
    ("extreme", 4, lambda rng, d: extreme_case(rng)),
    ("valid", 2, lambda rng, d: valid_case(rng)),
]


def make_case(seed, index, directory):
    """Case number `index` of the fuzz run `seed` (deterministic)."""
    rng = random.Random(f"{seed}:{index}")
    total = sum(weight for _, weight, _ in CATEGORIES)
    # Cycle through the categories first so that every short run covers each of them.
    if index < len(CATEGORIES):
        name, _, make = CATEGORIES[index]
    else:
        pick = rng.uniform(0, total)
        for name, weight, make in CATEGORIES:
            pick -= weight
            if pick <= 0:
                break
    case = make(rng, directory)
    case.name = f"#{index} [{name}] {case.name}"
    return case


def scratch_directory():
    return tempfile.mkdtemp(prefix="morpho_fuzz_")
