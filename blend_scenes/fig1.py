"""Fig. 1 "Gold Bug" of Dong et al. 2006: a scarab (about 50k triangles) coated with the paper's
500 nm gold film on copper, an RGB specular highlight over an RGB base, on a leafy plant (about
18k triangles), under a CIE D65 sun and a sky; 680 x 680.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --python blend_scenes/fig1.py -- \
        --output build/scenes/fig1.blend [--resolution-percentage P] [--samples N] [--no-insect]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bug_scene  # noqa: E402

FIGURE = bug_scene.Figure(
    name="Fig. 1", description=__doc__, plant="leafy", film_preset="gold_500nm_on_copper",
    resolution=(680, 680), samples=16, camera_offset=(-1.9, 2.5, 1.3), camera_lens=50.0,
    camera_target=(0.0, 0.0, 0.35),
    insect_yaw_deg=-20.0)

if __name__ == "__main__":
    bug_scene.main(FIGURE)
