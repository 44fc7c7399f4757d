"""A mirrored object (negative scale, as Blender's Ctrl+M or a scale of -1) keeps its outside.

The cross product of a mirrored triangle's world-space edges points into the mesh (it is
det(M) M^-T times the object edges' one); Cycles flips Ng for such objects
(SD_OBJECT_NEGATIVE_SCALE), and so must the hit set-up, or a glass object would refract with the
inverse index of refraction wherever it is mirrored. A UV sphere is symmetric under x -> -x, so
the mirrored and the plain sphere are the same surface: every integrator must render them alike.
"""
import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, rotation_x, uv_sphere


def sphere_scene(x_scale, material):
    scene = morpho_core.Scene()
    gv, gt = quad_arrays(half=4.0, z=-1.0)
    ground = scene.add_material({"elements": [{"type": "diffuse", "color": [0.8, 0.3, 0.2]}]})
    scene.add_instance(scene.add_mesh("ground", gv, gt), np.eye(4), [ground])
    sv, st, sn = uv_sphere(1.0, 24, 48)
    sphere = scene.add_material(material)
    scene.add_instance(scene.add_mesh("sphere", sv, st, corner_normals=sn), np.diag([x_scale, 1.0, 1.0, 1.0]), [sphere])
    scene.set_world({"color": [0.3, 0.5, 0.9], "strength": 1.0})
    camera = rotation_x(1.1)
    camera[:3, 3] = (0.0, -4.2, 2.4)
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 35.0, "resolution_x": 40, "resolution_y": 40})
    return scene


GLASS = {"elements": [{"type": "glass", "ior": 1.5, "roughness": 0.0}]}
ROUGH_GLASS = {"elements": [{"type": "glass", "ior": 1.45, "roughness": 0.3}]}


@pytest.mark.parametrize("integrator", ["path", "whitted"])
@pytest.mark.parametrize("material", [GLASS, ROUGH_GLASS], ids=["glass", "rough_glass"])
def test_a_mirrored_glass_sphere_renders_as_the_plain_one(integrator, material):
    settings = {"samples": 8, "threads": 1, "integrator": integrator}
    plain = sphere_scene(1.0, material).render(settings)["combined"]
    mirrored = sphere_scene(-1.0, material).render(settings)["combined"]
    assert np.all(np.isfinite(plain))
    # The glass must show: the sphere's pixels differ from the bare ground's and sky's.
    bare = sphere_scene(1.0, {"elements": [{"type": "transparent", "color": [1, 1, 1]}]}).render(settings)["combined"]
    assert np.abs(plain - bare)[..., :3].mean() > 0.01
    # The same surface, traced by the same samples: equal but for the triangulation's rounding
    # (the mirrored sphere's corners are the same points, its triangles the same ones reversed).
    # Before the fix the inverted index moved the mean by 2.6 % and single pixels by up to 0.78.
    assert np.abs(plain - mirrored)[..., :3].max() <= 1e-5
