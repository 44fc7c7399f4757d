"""The paper's scenes (Dong et al. 2006, Figs. 1, 2a, 2b): a film-coated scarab on a plant,
under a CIE D65 parallel light and a sky. fig1.py, fig2a.py and fig2b.py each describe their
scene as a `Figure` and call `main`.

A textured figure (fig2a_textured.py, fig2b_textured.py) is the same plant, insect and camera
as an artist would texture it: leaves and petals from images with alpha cut-outs and a
tangent-space normal map (textures.py, on the blades' UVs), lit by an HDR world made here
(sky_model.py: Preetham's sky and a sun disc of the figure's sun direction and strength) in
place of the sun lamp and the uniform sky. Its images are written to --texture-dir (default:
the .blend's folder / textures) and read back from those files.
"""

import math
import os
import time
from dataclasses import dataclass

import numpy as np
from mathutils import Vector

import beetle
import garden
import materials
import plants as pl
import sky_model
import spectral_materials
import scene_kit as kit
import textures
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
    textured: bool = False      # image-textured blades under an HDR world (module docstring)
    turbidity: float = 3.0      # the HDR sky's (sky_model.Sky)


DEFAULT_COLOURS = {pl.LEAF: (0.045, 0.15, 0.02), pl.PETAL: (0.75, 0.12, 0.3)}   # materials.py's
TEXTURED_SLOTS = (pl.LEAF, pl.PETAL)


def _textured_blades(plant, figure, args):
    """The textured figure's leaf and petal materials, from images written to the texture
    folder: {slot: material}."""
    folder = kit.texture_dir(args)
    colour = {slot: plant.colours.get(slot, DEFAULT_COLOURS[slot]) for slot in TEXTURED_SLOTS}
    relief = kit.image_file("Leaf relief", textures.leaf_normal_map(),
                            os.path.join(folder, "leaf_normal.png"), "Non-Color")
    leaf = kit.image_file(f"Leaf {figure.plant}", textures.leaf_albedo(colour[pl.LEAF]),
                          os.path.join(folder, f"leaf_{figure.plant}.png"))
    blades = {pl.LEAF: materials.textured_blade("Leaf (textured)", leaf, relief,
                                                viewport_rgb=colour[pl.LEAF])}
    _, _, _, quad_slots, triangle_slots = plant.polygons.arrays()
    if (quad_slots == pl.PETAL).any() or (triangle_slots == pl.PETAL).any():
        petal = kit.image_file(f"Petal {figure.plant}", textures.petal_albedo(colour[pl.PETAL]),
                               os.path.join(folder, f"petal_{figure.plant}.png"))
        blades[pl.PETAL] = materials.textured_blade("Petal (textured)", petal, roughness=0.4,
                                                    specular=0.3, viewport_rgb=colour[pl.PETAL])
    return blades


def _hdr_sky(scene, figure, args):
    """The figure's sun and sky as one HDR environment (sky_model.py), written as EXR."""
    sky = sky_model.Sky(sun_direction=figure.sun_direction, turbidity=figure.turbidity,
                        sun_irradiance=figure.sun_strength)
    name = figure.name.lower().replace(". ", "").replace(" ", "_")
    path = os.path.join(kit.texture_dir(args), f"sky_{name}.exr")
    return kit.hdr_world(scene, kit.image_file(f"Sky {figure.name}", sky_model.equirectangular(sky), path))


def _plant_objects(scene, plant, textured=None):
    """One object per material slot of the plant; `textured` ({slot: material}) replaces those
    slots' materials, their meshes with UVs."""
    into = kit.collection(scene, kit.PLANT_COLLECTION)
    makers = (materials.stem, materials.leaf, materials.petal, materials.disc, materials.vein)
    textured = textured or {}
    slots = [textured[slot] if slot in textured
             else make(colour=plant.colours[slot]) if slot in plant.colours else make()
             for slot, make in enumerate(makers)]
    # One object per material keeps each mesh's slot list short and the export simple.
    vertices, quads, triangles, quad_slots, triangle_slots = plant.polygons.arrays()
    uvs = plant.polygons.uvs()
    objects = []
    for slot, name in enumerate(("Stems", "Leaves", "Petals", "Discs", "Veins")):
        part = Polygons()
        quad_ids, triangle_ids = quads[quad_slots == slot], triangles[triangle_slots == slot]
        if len(quad_ids) + len(triangle_ids) == 0:
            continue
        used = np.unique(np.concatenate([quad_ids.ravel(), triangle_ids.ravel()]))
        remap = np.full(len(vertices), -1)
        remap[used] = np.arange(len(used))
        with_uvs = slot in textured
        part.add(vertices[used], remap[quad_ids], remap[triangle_ids], 0,
                 uvs[used] if with_uvs else None)
        objects.append(kit.mesh_object(f"Plant {name}", part, [slots[slot]], into, uvs=with_uvs))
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
    _plant_objects(scene, plant, _textured_blades(plant, figure, args) if figure.textured else None)
    # The insect's placement also frames the camera, so the scene without it looks the same.
    placement = kit.placed_on(plant.perch, math.radians(figure.insect_yaw_deg))
    if not args.no_insect:
        _insect_object(scene, figure, placement)
    target = placement @ Vector(figure.camera_target)
    offset = placement.to_3x3() @ Vector(figure.camera_offset)
    kit.camera(scene, target + offset, target, figure.camera_lens)
    if figure.textured:
        _hdr_sky(scene, figure, args)
    else:
        kit.sun(scene, figure.sun_direction, figure.sun_strength, "D65")
        kit.sky(scene)
    kit.render_settings(scene, args, *figure.resolution)
    # Path traced with 8 bounces (issue 10: the figures with GI); the paper's own tracer is
    # integrator WHITTED with max depth 6 (bench/table1.py renders both).
    kit.light_paths(scene)
    scene["morpho_figure"] = figure.name
    scene["morpho_insect"] = not args.no_insect
    scene["morpho_textured"] = figure.textured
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
