"""Fig. 2b textured: the bush, insect and camera of fig2b.py with its leaves from images (colour
with alpha cut-outs: serrated margins, bites, holes; a tangent-space normal map of the veins)
under an HDR world made by sky_model.py (Preetham's sky, turbidity 3, and a sun disc of
Fig. 2b's sun) instead of the D65 sun lamp and uniform sky.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --python \\
        blend_scenes/fig2b_textured.py -- --output build/scenes/fig2b_textured.blend \\
        [--texture-dir DIR] [--resolution-percentage P] [--samples N] [--no-insect]
"""
import dataclasses
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bug_scene  # noqa: E402
import fig2b  # noqa: E402

FIGURE = dataclasses.replace(fig2b.FIGURE, name="Fig. 2b textured", description=__doc__, textured=True)

if __name__ == "__main__":
    bug_scene.main(FIGURE)
