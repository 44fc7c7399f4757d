"""Valid but extreme scenes, motion blur and lens parameters, random valid scenes."""

import math
import os
import random

import numpy as np

from .case import Case
from .scenes import LIGHT_PATH_INTS, base_parts, box_arrays, random_dof, random_panorama, render, rotation_z
from .values import BAD_NUMBERS, INF, NAN, odd_motion, translation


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


