"""Inside Blender: the farm tests' scene, saved as a .blend. A thin-film ball (the spectral
part, a spectral EXR per frame) rolls across a grey ground over frames 1-3, so every frame is a
different picture; the hybrid passes are on, so the multilayer EXR has passes beyond Combined, and Cryptomatte its manifests.

Usage: blender -b --factory-startup --python farm_scene.py -- <path.blend> <width> <height> <samples>
"""

import os
import sys

import bpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "blender", "scripts"))
import kit  # noqa: E402
import morpho_kit  # noqa: E402


def main():
    path, width, height, samples = kit.script_args()[:4]
    kit.enable_morpho()
    scene = kit.reset_startup_scene(int(width), int(height))
    kit.add_camera(scene, (0.0, -6.0, 3.0), (0.0, 0.0, 0.6))
    kit.add_object(scene, "Ground", kit.plane_mesh("Ground", 20.0), material=kit.diffuse_material("Grey"))
    ball = kit.add_object(scene, "Ball", kit.sphere_mesh("Ball", 1.0), (-0.6, 0.0, 1.0),
                          material=morpho_kit.film_material("BallFilm"))
    for frame, x in ((1, -0.6), (3, 0.6)):
        ball.location.x = x
        ball.keyframe_insert("location", index=0, frame=frame)
    sun = kit.add_light(scene, "SUN", (2.0, -2.0, 5.0), name="Sun", energy=3.0)
    sun.data.morpho.color_source = "SPECTRUM"
    sun.data.morpho.spectrum.illuminant = "D65"
    kit.world_color(scene, (0.05, 0.05, 0.08), 1.0)
    scene.frame_start, scene.frame_end = 1, 3
    scene.morpho.samples = int(samples)
    scene.morpho.spectral_exr = "//spectral/beetle_####"
    scene.view_layers[0].morpho.use_pass_hybrid = True
    scene.view_layers[0].use_pass_cryptomatte_object = True   # manifests in the header, read by the merge
    bpy.ops.wm.save_as_mainfile(filepath=path)


main()
