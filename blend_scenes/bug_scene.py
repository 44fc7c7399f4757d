"""The paper's scenes (Dong et al. 2006, Figs. 1, 2a, 2b): a film-coated scarab on a plant,
under a CIE D65 parallel light and a sky. fig1.py, fig2a.py and fig2b.py each describe their
scene as a `Figure` and call `main`.
"""

import math
import time
from dataclasses import dataclass

import numpy as np
from mathutils import Vector

import beetle
import garden
import materials
import spectral_materials
import scene_kit as kit
from meshkit import Polygons


@dataclass
class Figure:
    name: str                   # "Fig. 1"
    description: str
    plant: str                  # a key of garden.PLANTS
    film_preset: str            # a morpho_core thin-film preset
    resolution: tuple           # (x, y) at 100 %
    samples: int                # default samples per pixel
    camera_offset: tuple        # camera position in the insect's frame (x right, y ahead, z up)
    camera_lens: float          # mm
    insect_yaw_deg: float = 0.0
    sun_direction: tuple = (0.35, -0.45, 1.0)
    sun_strength: float = 3.5
    camera_target: tuple = (0.0, 0.0, 0.15)   # where the camera aims, in the insect's frame


def _plant_objects(scene, plant):
    into = kit.collection(scene, kit.PLANT_COLLECTION)
    makers = (materials.stem, materials.leaf, materials.petal, materials.disc, materials.vein)
    slots = [make(colour=plant.colours[slot]) if slot in plant.colours else make()
             for slot, make in enumerate(makers)]
    # One object per material keeps each mesh's slot list short and the export simple.
    vertices, quads, triangles, quad_slots, triangle_slots = plant.polygons.arrays()
    objects = []
    for slot, name in enumerate(("Stems", "Leaves", "Petals", "Discs", "Veins")):
        part = Polygons()
        quad_ids, triangle_ids = quads[quad_slots == slot], triangles[triangle_slots == slot]
        if len(quad_ids) + len(triangle_ids) == 0:
            continue
        used = np.unique(np.concatenate([quad_ids.ravel(), triangle_ids.ravel()]))
        remap = np.full(len(vertices), -1)
        remap[used] = np.arange(len(used))
        part.add(vertices[used], remap[quad_ids], remap[triangle_ids], 0)
        objects.append(kit.mesh_object(f"Plant {name}", part, [slots[slot]], into))
    return objects


def _insect_object(scene, figure, placement):
    into = kit.collection(scene, kit.INSECT_COLLECTION)
    slots = [spectral_materials.film_shell(figure.film_preset), materials.beetle_body(),
             materials.beetle_eyes()]
    obj = kit.mesh_object("Gold bug", beetle.beetle(), slots, into,
                          pass_index=kit.INSECT_PASS_INDEX)
    obj.matrix_world = placement
    return obj


def build(figure, args):
    start = time.perf_counter()
    spectral_materials.require_morpho_nodes()
    scene = kit.empty_scene()
    plant = garden.PLANTS[figure.plant]()
    _plant_objects(scene, plant)
    # The insect's placement also frames the camera, so the scene without it looks the same.
    placement = kit.placed_on(plant.perch, math.radians(figure.insect_yaw_deg))
    if not args.no_insect:
        _insect_object(scene, figure, placement)
    target = placement @ Vector(figure.camera_target)
    offset = placement.to_3x3() @ Vector(figure.camera_offset)
    kit.camera(scene, target + offset, target, figure.camera_lens)
    kit.sun(scene, figure.sun_direction, figure.sun_strength, "D65")
    kit.sky(scene)
    kit.render_settings(scene, args, *figure.resolution)
    # Path traced with 8 bounces (issue 10: the figures with GI); the paper's own tracer is
    # integrator WHITTED with max depth 6 (bench/table1.py renders both).
    kit.light_paths(scene)
    scene["morpho_figure"] = figure.name
    scene["morpho_insect"] = not args.no_insect
    counts = kit.report_triangles(scene, figure.name)
    print(f"Morpho scene {figure.name}: built in {time.perf_counter() - start:.2f} s", flush=True)
    return counts


def main(figure, argv=None):
    args = kit.parse_args(kit.script_argv() if argv is None else argv, figure.description,
                          figure.samples)
    kit.enable_morpho()
    build(figure, args)
    kit.save(args.output)
    return args
