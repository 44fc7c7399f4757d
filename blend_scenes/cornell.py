"""A Cornell box for global illumination (issue 10): white floor, ceiling and back wall, a red
left and a green right wall (Diffuse BSDF, roughness 0: Lambertian, as Cycles'), a tall white
block, a Glossy GGX sphere, a square area light under the ceiling and an emissive panel (an
Emission shader on a quad, a mesh light) on the back wall; open at the front, where the camera
is. Path tracing, 8 bounces of every kind, no clamps (scene_kit.light_paths); 256 x 256.

The colour bleeding (red and green on the floor, the block and the sphere), the ceiling lit
only by bounced light and the panel's light are what a Whitted tracer cannot show.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --python blend_scenes/cornell.py \
        -- --output build/scenes/cornell.blend [--samples N] [--width W --height H]
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import materials  # noqa: E402
import meshkit as mk  # noqa: E402
import scene_kit as kit  # noqa: E402
from meshkit import Polygons  # noqa: E402

DESCRIPTION = __doc__
RESOLUTION = (256, 256)
SAMPLES = 64
# Reflectances of the classic box (linear RGB, Cornell University's measured walls in sRGB primaries).
WHITE, RED, GREEN = (0.73, 0.73, 0.73), (0.63, 0.065, 0.05), (0.14, 0.45, 0.091)
HALF, HEIGHT = 1.0, 2.0           # the room: x, y in [-1, 1], z in [0, 2]; open at y = -1


def _room():
    room = Polygons()
    mk.cuboid(room, (-HALF, -HALF, 0.0), (HALF, HALF, HEIGHT), faces=("-z", "+z", "+y"), inward=True, slot=0)
    mk.cuboid(room, (-HALF, -HALF, 0.0), (HALF, HALF, HEIGHT), faces=("-x",), inward=True, slot=1)
    mk.cuboid(room, (-HALF, -HALF, 0.0), (HALF, HALF, HEIGHT), faces=("+x",), inward=True, slot=2)
    return room


def build(args):
    scene = kit.empty_scene()
    into = kit.collection(scene, "Cornell box")
    white, red, green = (materials.diffuse(n, c) for n, c in (("Cornell white", WHITE), ("Cornell red", RED),
                                                                ("Cornell green", GREEN)))
    kit.mesh_object("Room", _room(), [white, red, green], into, smooth=False)

    block = Polygons()
    turn = mk.matrix_from(mk.euler_matrix(z=math.radians(17.0)), (-0.38, 0.32, 0.0))
    mk.cuboid(block, (-0.3, -0.3, 0.0), (0.3, 0.3, 1.2), matrix=turn)
    kit.mesh_object("Tall block", block, [white], into, smooth=False)

    sphere = Polygons()
    mk.superellipsoid(sphere, (0.38, 0.38, 0.38), rings=48, segments=96,
                      matrix=mk.matrix_from(translation=(0.45, -0.22, 0.38)))
    kit.mesh_object("Glossy sphere", sphere, [materials.glossy("Cornell glossy", (0.85, 0.85, 0.85), 0.25)], into)

    panel = Polygons()   # on the back wall, facing the camera (-y); emits from both sides
    y = HALF - 0.02
    mk.quad(panel, [(0.75, y, 1.25), (0.25, y, 1.25), (0.25, y, 1.55), (0.75, y, 1.55)])
    kit.mesh_object("Emissive panel", panel, [materials.emission("Panel light", (1.0, 0.62, 0.3), 6.0)], into,
                    smooth=False)

    kit.area_light(scene, (0.0, 0.0, HEIGHT - 0.01), (0.0, 0.0, 0.0), energy=40.0, size=0.5, name="Ceiling light")
    camera = kit.camera(scene, (0.0, -3.75, 1.0), (0.0, 0.0, 1.0), lens=45.0)
    camera.data.sensor_fit = "AUTO"
    kit.render_settings(scene, args, *RESOLUTION)
    kit.light_paths(scene)
    scene["morpho_figure"] = "Cornell box"
    return kit.report_triangles(scene, "Cornell box")


def main(argv=None):
    return kit.run_script(build, DESCRIPTION, SAMPLES, argv=argv)


if __name__ == "__main__":
    main()
