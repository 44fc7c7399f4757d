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


VARIANTS = {"basic": basic, "no_camera": no_camera, "slow": slow, "film": film, "film_part_only": film_part_only,
            "passes": passes,
            "all_passes": basic_all_passes, "no_camera_passes": no_camera_passes,
            "unwritable_spectral": unwritable_spectral}


def main():
    args = kit.script_args()
    path, variant = args[0], args[1]
    width, height = (int(args[2]), int(args[3])) if len(args) >= 4 else (64, 48)
    kit.enable_morpho()
    VARIANTS[variant](kit.reset_startup_scene(width, height))
    bpy.ops.wm.save_as_mainfile(filepath=path)


main()
