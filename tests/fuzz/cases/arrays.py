"""Arrays of add_mesh and add_instance, and mutations after they were added."""

import random

import numpy as np

from .case import Case
from .scenes import base_parts, box_arrays, build, render
from .values import INF, NAN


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


