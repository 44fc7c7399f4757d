"""An interior lit only through a window (issue 10): a closed room (walls, floor and ceiling as
Diffuse BSDF) with one opening in its left wall, a sun whose patch falls on the floor through it,
and a uniform sky (the world's colour) seen through the opening; inside, a table-like block, a
Glossy GGX sphere and an orange cube. Everything the camera sees away from the sun's patch is
bounced light. Path tracing, 8 bounces of every kind, no clamps (scene_kit.light_paths);
320 x 240. The sun is an RGB light (Cycles sees every light in RGB).

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --python blend_scenes/interior.py \
        -- --output build/scenes/interior.blend [--samples N] [--width W --height H]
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
RESOLUTION = (320, 240)
SAMPLES = 64
ROOM_LO, ROOM_HI = (-2.5, -2.0, 0.0), (2.5, 2.0, 2.8)
WINDOW = (1.2, 0.8, 2.8, 2.2)      # in the left wall (x = -2.5): y from -2 + 1.2 to -2 + 2.8, z 0.8 to 2.2
SUN_DIRECTION = (-1.0, -0.35, 0.75)  # towards the sun: it shines in through the window, onto the floor


def _room():
    room = Polygons()
    mk.cuboid(room, ROOM_LO, ROOM_HI, faces=("+x", "-y", "+y"), inward=True, slot=0)
    mk.cuboid(room, ROOM_LO, ROOM_HI, faces=("-z",), inward=True, slot=1)
    mk.cuboid(room, ROOM_LO, ROOM_HI, faces=("+z",), inward=True, slot=2)
    x0, y0, z0 = ROOM_LO
    width, height = ROOM_HI[1] - y0, ROOM_HI[2] - z0
    mk.wall_with_opening(room, (x0, y0, z0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (width, height), WINDOW, slot=0)
    return room


def build(args):
    scene = kit.empty_scene()
    into = kit.collection(scene, "Interior")
    wall = materials.diffuse("Interior wall", (0.7, 0.68, 0.62))
    floor = materials.diffuse("Interior floor", (0.45, 0.3, 0.18))
    ceiling = materials.diffuse("Interior ceiling", (0.8, 0.8, 0.8))
    kit.mesh_object("Room", _room(), [wall, floor, ceiling], into, smooth=False)

    table = Polygons()
    mk.cuboid(table, (-0.6, -0.4, 0.0), (0.6, 0.4, 0.75),
              matrix=mk.matrix_from(mk.euler_matrix(z=math.radians(10.0)), (0.3, 0.9, 0.0)))
    kit.mesh_object("Table", table, [materials.diffuse("Interior table", (0.25, 0.35, 0.5))], into, smooth=False)

    cube = Polygons()
    mk.cuboid(cube, (-0.25, -0.25, 0.0), (0.25, 0.25, 0.5),
              matrix=mk.matrix_from(mk.euler_matrix(z=math.radians(-25.0)), (1.3, -0.6, 0.0)))
    kit.mesh_object("Cube", cube, [materials.diffuse("Interior orange", (0.8, 0.35, 0.08))], into, smooth=False)

    sphere = Polygons()
    mk.superellipsoid(sphere, (0.3, 0.3, 0.3), rings=32, segments=64,
                      matrix=mk.matrix_from(translation=(0.3, 0.9, 1.05)))
    kit.mesh_object("Glossy sphere", sphere, [materials.glossy("Interior glossy", (0.8, 0.8, 0.8), 0.2)], into)

    kit.sun(scene, SUN_DIRECTION, 4.0, None, angle_deg=0.53, colour=(1.0, 0.93, 0.85))
    kit.sky(scene, colour=(0.55, 0.7, 1.0), strength=1.0)
    kit.camera(scene, (2.2, -1.75, 1.55), (-1.2, 0.8, 0.7), lens=22.0)
    kit.render_settings(scene, args, *RESOLUTION)
    kit.light_paths(scene)
    scene["morpho_figure"] = "Interior"
    return kit.report_triangles(scene, "Interior")


def main(argv=None):
    return kit.run_script(build, DESCRIPTION, SAMPLES, argv=argv)


if __name__ == "__main__":
    main()
