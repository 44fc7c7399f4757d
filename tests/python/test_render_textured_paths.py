"""Node-driven materials and worlds in the path integrator: a texture's values feed every lobe at
every bounce (next-event, continuation, MIS), node-driven emission lights the scene where it is
sampled, and a world program is evaluated per direction for escaped rays and for world light
samples. Each checked against a closed form or against the same scene made of constant pieces."""
import math
import pathlib
import sys

import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, translation
from test_shader_compiler import RGBA, SHADER, VALUE, VECTOR, link, node

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export import materials, world  # noqa: E402

RED, BLUE = (0.9, 0.2, 0.1), (0.1, 0.3, 0.8)


def position_split_nodes(axis="X"):
    """Fac = (position.axis > 0), from the Geometry node: a per-hit value (never folded)."""
    return {
        "Geometry": node("NEW_GEOMETRY", outputs={"Position": VECTOR}),
        "Sep": node("SEPXYZ", {"Vector": (VECTOR, link("Geometry", "Position"))}, {"X": VALUE, "Y": VALUE, "Z": VALUE}),
        "Step": node("MATH", {"Value": (VALUE, link("Sep", axis)), "Value_001": (VALUE, 0.0), "Value_002": (VALUE, 0.0)},
                     {"Value": VALUE}, {"operation": "GREATER_THAN", "use_clamp": False}),
    }


def split_color_nodes(a, b):
    nodes = position_split_nodes()
    nodes["Mix"] = node("MIX_RGB", {"Fac": (VALUE, link("Step", "Value")), "Color1": (RGBA, (*b, 1.0)),
                                    "Color2": (RGBA, (*a, 1.0))}, {"Color": RGBA}, {"blend_type": "MIX", "use_clamp": False})
    return nodes


def compiled_material(nodes, shader):
    nodes["Material Output"] = node("OUTPUT_MATERIAL", {"Surface": (SHADER, link(shader, shader.split()[0]))})
    desc, warnings = materials.material_from_graph("Textured", {"output": "Material Output", "nodes": nodes})
    assert warnings == [] and "program" in desc, (warnings, desc.keys())
    return desc


def split_diffuse_material():
    """Diffuse whose colour is RED where x > 0 and BLUE where x < 0 (authored colour: grey)."""
    nodes = split_color_nodes(RED, BLUE)
    nodes["Diffuse"] = node("BSDF_DIFFUSE", {"Color": (RGBA, link("Mix", "Color")), "Roughness": (VALUE, 0.0),
                                              "Normal": (VECTOR, (0.0, 0.0, 0.0))}, {"BSDF": SHADER})
    return compiled_material(nodes, "Diffuse")


def floor_and_wall(scene, floor_materials):
    """A floor (z = 0, two halves split at x = 0) and a white wall (y = 1) facing -y, under a sun
    that lights the floor only (the wall sees bounce light from the floor)."""
    for half, material in zip((-1.0, 1.0), floor_materials):
        v = np.float32([(0, -4, 0), (4 * half, -4, 0), (4 * half, 4, 0), (0, 4, 0)])
        t = np.uint32([[0, 1, 2], [0, 2, 3]]) if half > 0 else np.uint32([[0, 2, 1], [0, 3, 2]])
        scene.add_instance(scene.add_mesh(f"floor{half:+.0f}", v, t), np.eye(4), [material])
    white = scene.add_material({"elements": [{"type": "diffuse", "color": [0.8, 0.8, 0.8]}]})
    wv = np.float32([(-4, 1, 0), (4, 1, 0), (4, 1, 3), (-4, 1, 3)])
    scene.add_instance(scene.add_mesh("wall", wv, np.uint32([[0, 2, 1], [0, 3, 2]])), np.eye(4), [white])
    # The sun shines along the wall (down and towards -x): the wall gets none of it directly.
    sun = np.eye(4)
    angle = math.radians(40.0)
    sun[:3, :3] = [[math.cos(angle), 0, math.sin(angle)], [0, 1, 0], [-math.sin(angle), 0, math.cos(angle)]]
    scene.add_light({"type": "SUN", "matrix": sun, "energy": 3.0, "angle": 0.0})
    scene.set_world({"color": [0, 0, 0]})
    camera = np.eye(4)
    camera[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # looks along +y
    camera[:3, 3] = (0.0, -3.0, 1.5)
    scene.set_camera({"type": "ORTHO", "matrix": camera, "ortho_scale": 6.0, "resolution_x": 24,
                      "resolution_y": 12, "clip_start": 0.01, "clip_end": 100.0})


@pytest.mark.parametrize("integrator", ["path", "whitted"])
def test_textured_floor_lights_the_wall_as_the_same_floor_in_constant_pieces(integrator):
    """The wall is lit only by the floor's bounce light: red on the right, blue on the left. A
    texture used only at camera hits (or its authored grey at later bounces) gives a grey wall."""
    settings = {"samples": 64, "max_bounces": 2, "integrator": integrator}
    textured = morpho_core.Scene()
    mat = textured.add_material(split_diffuse_material())
    floor_and_wall(textured, [mat, mat])
    pieces = morpho_core.Scene()
    floor_and_wall(pieces, [pieces.add_material({"elements": [{"type": "diffuse", "color": list(c)}]})
                            for c in (BLUE, RED)])
    a = textured.render(settings)["combined"][..., :3]
    b = pieces.render(settings)["combined"][..., :3]
    assert np.isfinite(a).all()
    wall = slice(0, 4)  # rows that see the wall (the top of the image)
    if integrator == "path":
        left, right = a[wall, :8].mean(axis=(0, 1)), a[wall, -8:].mean(axis=(0, 1))
        assert right[0] > 1.5 * right[2] and left[2] > 1.5 * left[0], (left, right)  # coloured bounce light
    # Same paths (per-pixel sample streams), same values: equal up to float rounding.
    assert np.abs(a - b).max() <= 1e-3 * max(float(b.max()), 1e-6) + 1e-6, np.abs(a - b).max()


def test_node_driven_emission_is_evaluated_where_a_light_sample_lands():
    """An emissive panel whose strength is 2 for x > 0 and 0 elsewhere lights a floor point below
    its lit half and not below its dark half: next-event samples must read the program at the
    sampled point (the constant authored strength is 1 everywhere)."""
    nodes = position_split_nodes()
    nodes["Twice"] = node("MATH", {"Value": (VALUE, link("Step", "Value")), "Value_001": (VALUE, 2.0),
                                   "Value_002": (VALUE, 0.0)}, {"Value": VALUE}, {"operation": "MULTIPLY", "use_clamp": False})
    nodes["Emission"] = node("EMISSION", {"Color": (RGBA, (1.0, 1.0, 1.0, 1.0)), "Strength": (VALUE, link("Twice", "Value"))},
                             {"Emission": SHADER})
    panel_material = compiled_material(nodes, "Emission")

    def render(strategy):
        scene = morpho_core.Scene()
        v, t = quad_arrays(half=20.0)
        floor = scene.add_material({"elements": [{"type": "diffuse", "color": [0.5, 0.5, 0.5]}]})
        scene.add_instance(scene.add_mesh("floor", v, t), np.eye(4), [floor])
        qv, qt = quad_arrays(half=1.0, z=0.0)
        scene.add_instance(scene.add_mesh("panel", qv, qt), translation(0, 0, 0.5), [scene.add_material(panel_material)])
        scene.set_world({"color": [0, 0, 0]})
        scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 0.25), "ortho_scale": 1.6, "resolution_x": 16,
                          "resolution_y": 2, "clip_start": 0.01, "clip_end": 10.0})
        return scene.render({"samples": 256, "max_bounces": 0, "direct_light_sampling": strategy})["combined"][..., 1]

    mis, nee, forward = (render(s) for s in ("multiple_importance", "next_event_estimation", "forward_path_tracing"))
    for image in (mis, nee, forward):
        assert image[:, 2:6].mean() < 0.25 * image[:, -6:-2].mean()  # dark half (x < 0) vs lit half
    # Each strategy alone converges to the same image (MIS with per-point emission is consistent).
    assert nee.mean() == pytest.approx(forward.mean(), rel=0.05)
    assert mis.mean() == pytest.approx(forward.mean(), rel=0.05)


def sky_world(power=1.0):
    """A world program: radiance max(z, 0)^power (a sky brighter towards the zenith, black below)."""
    nodes = {
        "Geometry": node("NEW_GEOMETRY", outputs={"Position": VECTOR}),
        "Sep": node("SEPXYZ", {"Vector": (VECTOR, link("Geometry", "Position"))}, {"X": VALUE, "Y": VALUE, "Z": VALUE}),
        "Up": node("MATH", {"Value": (VALUE, link("Sep", "Z")), "Value_001": (VALUE, 0.0), "Value_002": (VALUE, 0.0)},
                   {"Value": VALUE}, {"operation": "MAXIMUM", "use_clamp": False}),
        "Pow": node("MATH", {"Value": (VALUE, link("Up", "Value")), "Value_001": (VALUE, power), "Value_002": (VALUE, 0.0)},
                    {"Value": VALUE}, {"operation": "POWER", "use_clamp": False}),
        "Background": node("BACKGROUND", {"Color": (RGBA, link("Pow", "Value")), "Strength": (VALUE, 1.0)},
                           {"Background": SHADER}),
    }
    nodes["World Output"] = node("OUTPUT_WORLD", {"Surface": (SHADER, link("Background", "Background"))})
    desc, warnings = world.world_from_graph("Sky", {"output": "World Output", "nodes": nodes})
    assert warnings == [] and "program" in desc
    return desc


@pytest.mark.parametrize("strategy", ["multiple_importance", "next_event_estimation", "forward_path_tracing"])
def test_a_plane_under_a_cosine_sky_has_the_closed_form_radiance(strategy):
    """L(w) = max(cos theta, 0) over an upward Lambertian plane: E = int cos^2 dw = 2 pi / 3, so
    L_o = rho E / pi = 2 rho / 3. The sky's mean (1/4) as a constant world would give rho / 4."""
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=50.0)
    albedo = 0.5
    scene.add_instance(scene.add_mesh("plane", v, t), np.eye(4),
                       [scene.add_material({"elements": [{"type": "diffuse", "color": [albedo] * 3}]})])
    scene.set_world(sky_world())
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 1.0), "ortho_scale": 0.5, "resolution_x": 8,
                      "resolution_y": 8, "clip_start": 0.01, "clip_end": 10.0})
    image = scene.render({"samples": 256, "max_bounces": 0, "direct_light_sampling": strategy})["combined"][..., :3]
    assert image.mean() == pytest.approx(2.0 * albedo / 3.0, rel=0.02)


def test_camera_rays_see_the_world_program_per_direction():
    scene = morpho_core.Scene()
    scene.set_world(sky_world(power=2.0))
    camera = np.eye(4)  # looking down -z: a black ground half, the sky seen upwards by no pixel
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 10.0, "sensor_width": 36.0, "resolution_x": 8,
                      "resolution_y": 8, "clip_start": 0.01, "clip_end": 10.0})
    down = scene.render({"samples": 1})["combined"][..., 1]
    assert np.abs(down).max() == 0.0
    up = np.eye(4)
    up[:3, :3] = np.diag([1.0, -1.0, -1.0])  # looking up +z
    scene.set_camera({"type": "PERSP", "matrix": up, "lens": 50.0, "sensor_width": 36.0, "resolution_x": 9,
                      "resolution_y": 9, "clip_start": 0.01, "clip_end": 10.0})
    zenith = scene.render({"samples": 1, "filter_width": 0.0})["combined"][4, 4, 1]
    assert zenith == pytest.approx(1.0, abs=1e-4)  # the centre pixel looks straight up: z^2 = 1
