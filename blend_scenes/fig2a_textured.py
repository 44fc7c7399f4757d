"""Fig. 2a textured: the plant, insect and camera of fig2a.py with leaves and petals from images
(colour with alpha cut-outs: serrated margins, bites, holes; a tangent-space normal map of the
veins) under an HDR world made by sky_model.py (Preetham's sky, turbidity 3, and a sun disc of
Fig. 2a's sun: 3.5 W/m^2 from the same direction) instead of the D65 sun lamp and uniform sky.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --python \\
        blend_scenes/fig2a_textured.py -- --output build/scenes/fig2a_textured.blend \\
        [--texture-dir DIR] [--resolution-percentage P] [--samples N] [--no-insect]
"""
import dataclasses
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bug_scene  # noqa: E402
import fig2a  # noqa: E402

FIGURE = dataclasses.replace(fig2a.FIGURE, name="Fig. 2a textured", description=__doc__, textured=True)

if __name__ == "__main__":
    bug_scene.main(FIGURE)
