"""Valid scenes as plain parts (dicts and arrays), built and rendered small."""

import math
import os
import tempfile
import time

import numpy as np

from .values import look_down, translation


# The Light Paths settings that are integers (Cycles' names).
LIGHT_PATH_INTS = ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces", "transparent_max_bounces",
                   "min_light_bounces")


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


