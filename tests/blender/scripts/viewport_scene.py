"""Inside Blender (headless): the viewport suite's scene, saved as a .blend so the UI run opens
it on the command line (no splash screen). Flat-lit diffuse objects and a thin-film sphere under
a sun and a dim world: colours at probe points are steady at a few samples.

Usage: blender -b --factory-startup --python viewport_scene.py -- <path.blend> [other.blend]
"""

import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(__file__))
import kit  # noqa: E402
import morpho_kit  # noqa: E402

# Probe points on sunlit faces, in their object's space (the cube is 1 wide, the balls' radii
# 0.6 and 0.55): ground, the cube's top and front, the balls where they face the camera.
PROBES = {
    "ground": ("Ground", (-0.6, -1.6, 0.0)),
    "cube_top": ("Cube", (0.1, -0.1, 0.5)),
    "cube_front": ("Cube", (0.05, -0.5, -0.05)),
    "ball": ("Ball", (0.2, -0.45, 0.35)),
    "film": ("Film", (0.25, -0.4, 0.28)),
}


def build(scene):
    kit.add_camera(scene, (5.5, -6.5, 4.2), (0.1, 0.0, 0.4), lens=40.0)
    kit.add_object(scene, "Ground", kit.plane_mesh("Ground", 12.0), material=kit.diffuse_material("Grey", (0.5, 0.5, 0.5)))
    kit.add_object(scene, "Cube", kit.cube_mesh("Cube", 1.0), (0.0, 0.0, 0.5),
                   material=kit.diffuse_material("Red", (0.8, 0.08, 0.05)))
    kit.add_object(scene, "Ball", kit.sphere_mesh("Ball", 0.6), (1.9, 0.5, 0.6),
                   material=kit.diffuse_material("Blue", (0.1, 0.2, 0.8)))
    kit.add_object(scene, "Film", kit.sphere_mesh("FilmBall", 0.55), (-1.6, 0.6, 0.55),
                   material=morpho_kit.film_material("Film", roughness=0.2))
    kit.add_light(scene, "SUN", (3.0, -2.0, 6.0), target=(0.0, 0.0, 0.0), name="Sun", energy=3.0, angle=math.radians(0.5))
    kit.world_color(scene, (0.04, 0.045, 0.05), 1.0)
    morpho = scene.morpho
    morpho.samples = 16
    morpho.preview_samples = 16
    morpho.preview_pixel_size = "2"
    morpho.max_depth = 4


def main():
    kit.enable_morpho()
    path, *others = kit.script_args()
    scene = kit.reset_startup_scene(200, 150)
    build(scene)
    bpy.ops.wm.save_as_mainfile(filepath=path)
    for other in others:  # the file the suite loads while the viewport renders: one more ball
        kit.add_object(scene, "Second", kit.sphere_mesh("Second", 0.4), (0.0, 1.8, 0.4),
                       material=kit.diffuse_material("Yellow", (0.8, 0.7, 0.1)))
        bpy.ops.wm.save_as_mainfile(filepath=other, copy=True)


if __name__ == "__main__":
    main()
