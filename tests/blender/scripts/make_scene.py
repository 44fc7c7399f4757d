"""Inside Blender: builds a named test scene and saves it as a .blend, for command-line renders
(`blender -b scene.blend -E MORPHO -f 1`) as farms run them.

Usage: blender -b --factory-startup --python make_scene.py -- <path.blend> <variant> [w h]
"""

import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402


def basic(scene):
    """A grey ground, a red sphere on it, a sun, a dim world: every pixel gets some light."""
    kit.add_camera(scene, (0.0, -6.0, 3.0), (0.0, 0.0, 0.6))
    kit.add_object(scene, "Ground", kit.plane_mesh("Ground", 20.0),
                   material=kit.diffuse_material("Grey"))
    kit.add_object(scene, "Ball", kit.sphere_mesh("Ball", 1.0), (0.0, 0.0, 1.0),
                   material=kit.diffuse_material("Red", (0.8, 0.1, 0.1)))
    kit.add_light(scene, "SUN", (2.0, -2.0, 5.0), name="Sun", energy=3.0, angle=math.radians(1.0))
    kit.world_color(scene, (0.05, 0.05, 0.08), 1.0)


def no_camera(scene):
    basic(scene)
    bpy.data.objects.remove(scene.camera)


def slow(scene):
    """The basic scene with enough samples to take tens of seconds at full HD."""
    basic(scene)
    scene.morpho.samples = 64


DATA_PASSES = ("z", "mist", "position", "normal", "vector", "uv", "object_index", "material_index",
               "cryptomatte_object", "cryptomatte_material", "cryptomatte_asset")


def all_passes(scene):
    """Every data and Cryptomatte pass of the view layer on; pass indices left at 0."""
    for name in DATA_PASSES:
        setattr(scene.view_layers[0], f"use_pass_{name}", True)


def film(scene):
    """The basic scene with a thin-film ball under a D65 sun and a spectral EXR output path;
    the view layer's data and Cryptomatte passes on (the spectral EXR carries them too)."""
    import morpho_kit

    basic(scene)
    scene.objects["Ball"].data.materials[0] = morpho_kit.film_material("BallFilm")
    sun = scene.objects["Sun"].data
    sun.morpho.color_source = "SPECTRUM"
    sun.morpho.spectrum.illuminant = "D65"
    scene.morpho.samples = 4
    scene.morpho.spectral_exr = "//spectral_####"
    scene.view_layers[0].morpho.use_pass_hybrid = True
    all_passes(scene)


def film_part_only(scene):
    """The film scene with the spectral EXR's part-only layout (the spectral part alone)."""
    film(scene)
    scene.morpho.spectral_exr_content = "spectral_part"


def basic_all_passes(scene):
    basic(scene)
    all_passes(scene)


def no_camera_passes(scene):
    no_camera(scene)
    all_passes(scene)


def unwritable_spectral(scene):
    """Every pass on and a spectral EXR in a folder no one can write to (/proc)."""
    basic_all_passes(scene)
    scene.morpho.spectral_exr = "/proc/morpho_spectral_####"


def passes(scene):
    """The basic (RGB-only) scene with the hybrid passes switched on (they are off by default)."""
    basic(scene)
    scene.view_layers[0].morpho.use_pass_hybrid = True


def _image_texture_material(name, image):
    material = kit.diffuse_material(name)
    tree = material.node_tree
    texture = tree.nodes.new("ShaderNodeTexImage")
    texture.image = image
    tree.links.new(texture.outputs["Color"], tree.nodes["Diffuse BSDF"].inputs["Color"])
    return material, texture


def broken(scene):
    """The basic scene plus what a new user's file may hold (issue 13): an object animated to
    scale 0 (to hide it), one whose location is NaN (a broken driver), a light at NaN, a deleted
    and a missing image texture, a group node whose group was deleted and an empty group."""
    basic(scene)
    red = kit.diffuse_material("HiddenRed", (0.8, 0.1, 0.1))
    hidden = kit.add_object(scene, "Hidden", kit.cube_mesh("HiddenCube", 1.0), (1.5, 0.0, 0.5), material=red)
    hidden.scale = (1.0, 1.0, 1.0)
    hidden.keyframe_insert("scale", frame=0)
    hidden.scale = (0.0, 0.0, 0.0)
    hidden.keyframe_insert("scale", frame=1)
    driven = kit.add_object(scene, "Driven", kit.cube_mesh("DrivenCube", 0.5), (0.0, 1.5, 0.5), material=red)
    driver = driven.driver_add("scale", 2).driver
    driver.type = "SCRIPTED"
    driver.expression = "frame * 0"  # a simple expression: evaluated without auto-run scripts
    nan_ball = kit.add_object(scene, "NaNBall", kit.sphere_mesh("NaNSphere", 0.3), (-1.5, 0.0, 0.5))
    nan_ball.location.x = float("nan")
    spot = kit.add_light(scene, "SPOT", (0.0, 0.0, 4.0), name="NaNSpot", energy=100.0)
    spot.location.y = float("nan")

    deleted = bpy.data.images.new("Deleted", 4, 4)
    material, _ = _image_texture_material("DeletedImage", deleted)
    bpy.data.images.remove(deleted)
    kit.add_object(scene, "DeletedImagePlane", kit.plane_mesh("P1", 0.5), (-1.0, -1.0, 0.05), material=material)
    missing = bpy.data.images.new("Missing", 4, 4)
    missing.source = "FILE"
    missing.filepath = "//no_such_texture.png"
    material, _ = _image_texture_material("MissingImage", missing)
    kit.add_object(scene, "MissingImagePlane", kit.plane_mesh("P2", 0.5), (1.0, -1.0, 0.05), material=material)

    material = kit.diffuse_material("BrokenGroups")
    tree = material.node_tree
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(mix.outputs["Shader"], tree.nodes["Material Output"].inputs["Surface"])
    gone, empty = tree.nodes.new("ShaderNodeGroup"), tree.nodes.new("ShaderNodeGroup")
    for node, name in ((gone, "DeletedGroup"), (empty, "EmptyGroup")):
        group = bpy.data.node_groups.new(name, "ShaderNodeTree")
        group.outputs.new("NodeSocketShader", "Shader")
        group.nodes.new("NodeGroupOutput")  # nothing linked into it
        group.use_fake_user = True
        node.node_tree = group
    tree.links.new(gone.outputs["Shader"], mix.inputs[1])
    tree.links.new(empty.outputs["Shader"], mix.inputs[2])
    bpy.data.node_groups.remove(gone.node_tree)  # the node keeps pointing at nothing
    kit.add_object(scene, "GroupPlane", kit.plane_mesh("P3", 0.5), (0.0, -1.5, 0.05), material=material)

    # A mesh collapsed to one point (every face degenerate), NaN colours and strengths (a broken
    # driver or script), a lamp far brighter than a float image holds.
    collapsed = kit.cube_mesh("CollapsedCube", 1.0)
    for vertex in collapsed.vertices:
        vertex.co = (0.25, 0.25, 0.25)
    kit.add_object(scene, "Collapsed", collapsed, (0.5, 0.5, 0.5))
    nan_colour = kit.diffuse_material("NaNColour", (0.5, 0.5, 0.5))
    nan_colour.node_tree.nodes["Diffuse BSDF"].inputs["Color"].default_value = (float("nan"), 0.5, 0.5, 1.0)
    kit.add_object(scene, "NaNColourPlane", kit.plane_mesh("P4", 0.5), (1.5, 1.5, 0.05), material=nan_colour)
    nan_lamp = kit.add_light(scene, "POINT", (1.0, 1.0, 3.0), name="NaNLamp", energy=100.0)
    nan_lamp.data.energy = float("nan")
    kit.add_light(scene, "POINT", (-1.0, 1.0, 3.0), name="BlindingLamp", energy=1e30)


def enormous(scene):
    """Blender's largest resolution: 65536 x 65536 pixels (4.3 billion)."""
    basic(scene)
    scene.render.resolution_x = scene.render.resolution_y = 65536


VARIANTS = {"basic": basic, "no_camera": no_camera, "slow": slow, "film": film, "film_part_only": film_part_only,
            "passes": passes,
            "all_passes": basic_all_passes, "no_camera_passes": no_camera_passes,
            "unwritable_spectral": unwritable_spectral, "broken": broken, "enormous": enormous}


def main():
    args = kit.script_args()
    path, variant = args[0], args[1]
    width, height = (int(args[2]), int(args[3])) if len(args) >= 4 else (64, 48)
    kit.enable_morpho()
    VARIANTS[variant](kit.reset_startup_scene(width, height))
    bpy.ops.wm.save_as_mainfile(filepath=path)


main()
