"""Inside Blender: renders small scenes with Morpho (bpy.ops.render.render, as the UI does) and
writes <out>/<case>.npy (the image read back from its EXR, row 0 = top) and
<out>/results.json ({case: {"error", "seconds", "shape"}}). Each case's output starts with a
line "@@case <name>" so the test can find its warnings.

Usage: blender -b --factory-startup --python render_cases.py -- <out_dir> [case ...]
"""

import math
import os
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402


def front_ortho_camera(scene):
    """Looks along +Y at the XZ plane; the frame is x in [-2, 2], z in [-h, h] with h = 2 H/W."""
    camera = kit.add_camera(scene, (0.0, -5.0, 0.0), (0.0, 0.0, 0.0), type="ORTHO", ortho_scale=4.0)
    return camera


def quad(name, x0, x1, z0, z1, y=0.0):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([(x0, y, z0), (x1, y, z0), (x1, y, z1), (x0, y, z1)], [], [(0, 1, 2, 3)])
    return mesh


def top_left_emitter(scene):
    front_ortho_camera(scene)
    kit.add_object(scene, "Emitter", quad("TopLeft", -2.5, 0.0, 0.0, 2.0), material=kit.emission_material("Glow"))


def case_orientation(scene):
    top_left_emitter(scene)


def case_transparent(scene):
    top_left_emitter(scene)
    kit.world_color(scene, (0.3, 0.3, 0.3))
    scene.render.film_transparent = True


def case_empty(scene):
    kit.add_camera(scene)
    kit.world_color(scene, (0.2, 0.3, 0.4))


def case_unlit(scene):
    kit.add_camera(scene)
    kit.add_object(scene, "Cube", kit.cube_mesh("UnlitCube"), material=kit.diffuse_material("White"))


def sunlit_ground(scene, material=None):
    kit.add_camera(scene, (0.0, -6.0, 3.0), (0.0, 0.0, 0.0))
    kit.add_object(scene, "Ground", kit.plane_mesh("Ground", 40.0), material=material)
    kit.add_light(scene, "SUN", (0.0, 0.0, 10.0), name="Sun", energy=2.0)


def case_bad_geometry(scene):
    sunlit_ground(scene, kit.diffuse_material("BadGrey"))
    mesh = bpy.data.meshes.new("Broken")
    nan, inf = float("nan"), float("inf")
    mesh.from_pydata(
        [(0, 0, 1), (1, 0, 1), (0, 1, 1), (2, 2, 1), (3, 3, 1), (4, 4, 1), (nan, 0, 1), (inf, 0, 1)],
        [], [(0, 1, 2), (3, 4, 5), (0, 0, 1), (0, 1, 6), (1, 2, 7)])
    kit.add_object(scene, "Broken", mesh, material=kit.diffuse_material("BrokenGrey"))


def case_no_material(scene):
    sunlit_ground(scene, None)


def sunlit_ground_at(scene, width, height, percentage=100):
    sunlit_ground(scene, kit.diffuse_material(f"Grey{width}x{height}"))
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = percentage


def case_tiny(scene):
    sunlit_ground_at(scene, 4, 4, 25)    # Blender's smallest resolution is 4: 25 % gives 1x1


def case_huge(scene):
    sunlit_ground_at(scene, 65536, 65536)


def case_8k(scene):
    sunlit_ground_at(scene, 7680, 4320)
    scene.morpho.samples = 1


def case_region_full(scene):
    sunlit_ground(scene, kit.diffuse_material("RegionGrey"))
    kit.add_object(scene, "Ball", kit.sphere_mesh("RegionBall", 1.0), (0.0, 0.0, 1.0),
                   material=kit.diffuse_material("RegionRed", (0.8, 0.1, 0.1)))


def case_region(scene):
    """Render Region x 0.25-0.75, y 0.5-1.0 (the top half), cropped."""
    case_region_full(scene)
    render = scene.render
    render.use_border, render.use_crop_to_border = True, True
    render.border_min_x, render.border_max_x = 0.25, 0.75
    render.border_min_y, render.border_max_y = 0.5, 1.0


def case_all_elements(scene):
    """Every element type on one sphere row: renders finite and without errors."""
    sunlit_ground(scene, kit.diffuse_material("ElementsGround"))
    kit.world_color(scene, (0.1, 0.1, 0.1))
    nodes = [("ShaderNodeBsdfPrincipled", {"Metallic": 1.0, "Roughness": 0.2}),
             ("ShaderNodeBsdfPrincipled", {"Transmission": 1.0, "Roughness": 0.0}),
             ("ShaderNodeBsdfPrincipled", {"Clearcoat": 1.0}),
             ("ShaderNodeBsdfGlossy", {"Roughness": 0.0}),
             ("ShaderNodeBsdfGlass", {}),
             ("ShaderNodeEmission", {"Strength": 3.0})]
    for index, (node_type, inputs) in enumerate(nodes):
        material = bpy.data.materials.new(f"Element{index}")
        material.use_nodes = True
        tree = material.node_tree
        tree.nodes.clear()
        node = tree.nodes.new(node_type)
        for key, value in inputs.items():
            node.inputs[key].default_value = value
        tree.links.new(node.outputs[0], tree.nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
        kit.add_object(scene, f"Sphere{index}", kit.sphere_mesh(f"S{index}", 0.4),
                       (index - 2.5, 0.0, 0.4), material=material)
    scene.morpho.max_depth = 6


def case_degenerate_lights(scene):
    """A sun lights the ground; an area light of size 0 and a point light of power 0 are skipped
    with a warning each (issue 10, bad input)."""
    sunlit_ground(scene, kit.diffuse_material("LightsGrey"))
    kit.add_light(scene, "AREA", (0.0, 0.0, 3.0), name="Flat area", energy=100.0, size=0.0)
    kit.add_light(scene, "POINT", (1.0, 0.0, 2.0), name="Dark point", energy=0.0, shadow_soft_size=0.1)


def wall_beside_ground(scene, bounces):
    """The sunlit ground and a wall whose camera-facing side the sun does not reach: with GI
    that side is lit by the ground, with every bounce cap at 0 it is black."""
    kit.add_camera(scene, (0.0, -6.0, 3.0), (0.0, 0.0, 0.0))
    kit.add_object(scene, "Ground", kit.plane_mesh("Ground", 40.0), material=kit.diffuse_material(f"BounceGround{bounces}"))
    kit.add_object(scene, "Wall", quad(f"Wall{bounces}", -1.5, 1.5, 0.0, 2.0, y=0.0),
                   material=kit.diffuse_material(f"BounceWall{bounces}"))
    # Shining towards -y and down from behind the wall (+y): its front (-y) side is in shadow.
    kit.add_light(scene, "SUN", (0.0, 8.4, 7.0), name="BounceSun", energy=2.0)
    for name in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
                 "transparent_max_bounces"):
        setattr(scene.morpho, name, bounces)
    scene.morpho.samples = 16


def case_bounces_zero(scene):
    wall_beside_ground(scene, 0)


def case_bounces_eight(scene):
    wall_beside_ground(scene, 8)


def case_mirror_box(scene):
    """The camera and a small point light inside a closed box of perfect white mirrors, at the
    largest bounce caps: every path bounces until the cap (Russian roulette keeps a throughput
    of 1) and must still end, finite."""
    mirror = bpy.data.materials.new("PerfectMirror")
    mirror.use_nodes = True
    tree = mirror.node_tree
    tree.nodes.clear()
    glossy = tree.nodes.new("ShaderNodeBsdfGlossy")
    glossy.distribution = "SHARP"
    glossy.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    tree.links.new(glossy.outputs[0], tree.nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
    box = kit.add_object(scene, "MirrorBox", kit.cube_mesh("MirrorBox", 4.0), material=mirror)
    box.location = (0.0, 0.0, 0.0)
    kit.add_camera(scene, (0.0, -1.5, 0.0), (0.0, 0.0, 0.0))
    kit.add_light(scene, "POINT", (0.5, 0.5, 0.5), name="BoxLight", energy=50.0, shadow_soft_size=0.1)
    for name in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
                 "transparent_max_bounces"):
        setattr(scene.morpho, name, 1024)
    scene.morpho.samples = 2
    scene.render.resolution_percentage = 50     # 24 x 16: a million rays


CASES = {name[len("case_"):]: function for name, function in globals().items()
         if name.startswith("case_")}
SAVE_IMAGE = {"8k": False}


def main():
    args = kit.script_args()
    out_dir, names = args[0], args[1:] or list(CASES)
    kit.enable_morpho()
    results = {}
    for name in names:
        scene = kit.new_scene(name, 48, 32)
        scene.morpho.samples = 4
        CASES[name](scene)
        print(f"@@case {name}", flush=True)
        path = os.path.join(out_dir, f"{name}.exr")
        start = time.perf_counter()
        if SAVE_IMAGE.get(name, True):
            error = kit.render_exr(scene, path)
        else:
            error = kit.render_only(scene)
        results[name] = {"error": error, "seconds": time.perf_counter() - start}
        if error is None and SAVE_IMAGE.get(name, True):
            image = kit.load_pixels(path)
            np.save(os.path.join(out_dir, f"{name}.npy"), image)
            results[name]["shape"] = list(image.shape)
        print(f"@@end {name}", flush=True)
    kit.write_json(os.path.join(out_dir, "results.json"), results)


main()
