"""Transparent surfaces (Transparent BSDF, Principled Alpha) in both integrators: what the camera
sees through a card of alpha a is (1 - a) of what lies behind, stacked cards multiply,
transparent_max_bounces cuts the stack as Cycles does, shadows pass through (times the
transparency, shaped by a per-hit alpha), and Film > Transparent counts cut-outs as uncovered."""
import numpy as np
import pytest

import morpho_core
from render_scenes import quad_arrays, translation
from test_render_textured_paths import compiled_material, position_split_nodes
from test_shader_compiler import RGBA, SHADER, VALUE, VECTOR, link, materials, materials_defaults, node

INTEGRATORS = ["path", "whitted"]


def card(alpha, albedo=0.0):
    """A card of the given alpha: a Lambertian of weight alpha plus a transparent part 1 - alpha
    (Principled Alpha's split)."""
    return {"elements": [{"type": "diffuse", "color": [albedo] * 3, "weight": alpha},
                         {"type": "transparent", "color": [1, 1, 1], "weight": 1.0 - alpha}]}


def down_camera(height, size=8, scale=1.0):
    return {"type": "ORTHO", "matrix": translation(0, 0, height), "ortho_scale": scale, "resolution_x": size,
            "resolution_y": size, "clip_start": 0.01, "clip_end": 100.0}


def glowing_floor_under_cards(cards):
    """An emissive floor (radiance 1) under cards at z = 1, 2, ...; black world, no lamps."""
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=10.0)
    glow = scene.add_material({"elements": [{"type": "emission", "color": [1, 1, 1], "strength": 1.0}]})
    scene.add_instance(scene.add_mesh("floor", v, t), np.eye(4), [glow])
    cv, ct = quad_arrays(half=2.0)
    mesh = scene.add_mesh("card", cv, ct)
    for k, desc in enumerate(cards):
        scene.add_instance(mesh, translation(0, 0, 1.0 + k), [scene.add_material(desc)])
    scene.set_world({"color": [0, 0, 0]})
    scene.set_camera(down_camera(len(cards) + 1.0))
    return scene


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_the_camera_sees_one_minus_alpha_of_what_is_behind(integrator):
    scene = glowing_floor_under_cards([card(0.3)])
    image = scene.render({"samples": 64, "max_bounces": 0, "integrator": integrator})["combined"][..., :3]
    assert image.mean() == pytest.approx(0.7, rel=0.03)


@pytest.mark.parametrize("integrator", INTEGRATORS)
@pytest.mark.parametrize("cap, expected", [(8, 0.125), (2, 0.125), (1, 0.0)])
def test_stacked_cards_multiply_until_the_transparent_cap(integrator, cap, expected):
    """Three cards of alpha 0.5: 0.5^3 of the floor. Cycles' cap N: N passes, and after the
    (N+1)-th only the emission of the surface reached (the floor's here), so cap 2 still sees it
    and cap 1 ends on a black card."""
    scene = glowing_floor_under_cards([card(0.5)] * 3)
    settings = {"samples": 256, "max_bounces": 0, "integrator": integrator, "transparent_max_bounces": cap}
    image = scene.render(settings)["combined"][..., :3]
    assert image.mean() == pytest.approx(expected, rel=0.05, abs=1e-6)


def sunlit_floor(card_desc=None, compiled=None):
    """A white Lambertian floor under a vertical sun, a card at z = 2 between them; the camera at
    z = 1 (below the card) looks down at the floor."""
    scene = morpho_core.Scene()
    v, t = quad_arrays(half=10.0)
    white = scene.add_material({"elements": [{"type": "diffuse", "color": [0.8, 0.8, 0.8]}]})
    scene.add_instance(scene.add_mesh("floor", v, t), np.eye(4), [white])
    if card_desc or compiled:
        cv, ct = quad_arrays(half=3.0)
        scene.add_instance(scene.add_mesh("card", cv, ct), translation(0, 0, 2.0),
                           [scene.add_material(card_desc or compiled)])
    scene.add_light({"type": "SUN", "matrix": np.eye(4), "energy": 2.0, "angle": 0.0})
    scene.set_world({"color": [0, 0, 0]})
    scene.set_camera(down_camera(1.0, size=16, scale=2.0))
    return scene


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_shadows_pass_through_transparency(integrator):
    settings = {"samples": 16, "max_bounces": 0, "integrator": integrator}
    lit = sunlit_floor().render(settings)["combined"][..., 1].mean()
    assert lit == pytest.approx(0.8 * 2.0 / np.pi, rel=1e-3)  # rho E / pi
    through = sunlit_floor(card(0.25, albedo=0.5)).render(settings)["combined"][..., 1].mean()
    assert through == pytest.approx(0.75 * lit, rel=1e-3)
    opaque = sunlit_floor(card(1.0, albedo=0.5)).render(settings)["combined"][..., 1].mean()
    assert opaque == 0.0


def split_alpha_card():
    """Principled BSDF whose Alpha is 0 where x < 0 and 1 where x > 0 (a per-hit cut-out)."""
    nodes = position_split_nodes()
    inputs = {k: (RGBA if isinstance(v, tuple) else VALUE, v) for k, v in materials_defaults().items()}
    inputs["Alpha"] = (VALUE, link("Step", "Value"))
    inputs["Normal"] = (VECTOR, (0.0, 0.0, 0.0))
    nodes["Principled"] = node("BSDF_PRINCIPLED", inputs, {"BSDF": SHADER})
    return compiled_material(nodes, "Principled")


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_a_per_hit_alpha_casts_a_cut_out_shadow(integrator):
    desc = split_alpha_card()
    assert [e["type"] for e in desc["elements"]][-1] == "transparent"
    settings = {"samples": 16, "max_bounces": 0, "integrator": integrator}
    image = sunlit_floor(compiled=desc).render(settings)["combined"][..., 1]
    lit = 0.8 * 2.0 / np.pi
    assert image[:, :7].mean() == pytest.approx(lit, rel=1e-3)  # x < 0: cut out, the sun passes
    assert image[:, 9:].max() == 0.0                           # x > 0: the card's shadow


def test_film_transparent_counts_cut_outs_as_uncovered():
    scene = glowing_floor_under_cards([card(0.3)])
    # Looking up at the card from below it: nothing behind it but the world.
    up = np.eye(4)
    up[:3, :3] = np.diag([1.0, -1.0, -1.0])
    up[:3, 3] = (0.0, 0.0, 0.5)
    scene.set_camera({"type": "ORTHO", "matrix": up, "ortho_scale": 1.0, "resolution_x": 8, "resolution_y": 8,
                      "clip_start": 0.01, "clip_end": 100.0})
    result = scene.render({"samples": 64, "max_bounces": 0, "transparent": True})
    alpha = result["combined"][..., 3]
    assert alpha.mean() == pytest.approx(0.3, abs=0.03)


def test_constant_principled_alpha_splits_into_weights():
    inputs = {k: (RGBA if isinstance(v, tuple) else VALUE, v) for k, v in materials_defaults().items()}
    inputs["Alpha"] = (VALUE, 0.25)
    inputs["Normal"] = (VECTOR, (0.0, 0.0, 0.0))
    nodes = {"Principled": node("BSDF_PRINCIPLED", inputs, {"BSDF": SHADER}),
             "Material Output": node("OUTPUT_MATERIAL", {"Surface": (SHADER, link("Principled", "BSDF"))})}
    desc, warnings = materials.material_from_graph("Card", {"output": "Material Output", "nodes": nodes})
    assert warnings == [] and "program" not in desc
    by_type = {e["type"]: e for e in desc["elements"]}
    assert by_type["transparent"]["weight"] == pytest.approx(0.75)
    assert by_type["principled_diffuse"]["weight"] == pytest.approx(0.25)   # (1 - metallic)(1 - transmission) * alpha
    assert by_type["glossy"]["weight"] == pytest.approx(0.25)
