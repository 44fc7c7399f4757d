"""The light passes of the path integrator (core/render/pass_contributions.h), as Cycles 3.4
defines them: classified by the first scattering event's lobe kind, Direct = scattered once,
Color = the lobes' weights; they must sum to Combined per pixel,
    Combined = sum_kinds (Direct + Indirect) * Color + Emit + Env,
and, with the hybrid passes on, each pass's RGB and spectral parts must sum to Combined's parts."""
import numpy as np
import pytest

import morpho_core
from render_scenes import box_room, gold_bug_scene, lambert_plane_scene, quad_arrays, top_down_camera
from spectral_reference import xyz_of_rgb

KINDS = ("Diff", "Gloss", "Trans")
LIGHT = [f"{k}{p}" for k in ("Diff", "Gloss", "Trans") for p in ("Dir", "Ind", "Col")] + ["Emit", "Env"]
GLASS_BALL = {"name": "Glass", "elements": [{"type": "glass", "color": [0.9, 0.95, 1.0], "ior": 1.45}]}
ALPHA_SHELL = {"name": "Card", "elements": [{"type": "diffuse", "color": [0.6, 0.5, 0.4], "weight": 0.5},
                                            {"type": "transparent", "color": [1, 1, 1], "weight": 0.5}]}
ALPHA_FILM_SHELL = {"name": "Film card", "elements": [
    {"type": "thin_film", "preset": "gold_500nm_on_copper", "roughness": 0.25, "weight": 0.6},
    {"type": "transparent", "color": [1, 1, 1], "weight": 0.4}]}


def passes_sum(p, part=""):
    """(Direct + Indirect) * Color over the kinds + Emit + Env, from the resolved passes (the
    compositor's sum); part: "" for the passes, " RGB Part" / " Spectral Part" for their parts."""
    def get(name):
        return p[f"Morpho {name}{part}"] if part else p[name]
    total = get("Emit") + get("Env")
    for k in KINDS:
        total = total + (get(f"{k}Dir") + get(f"{k}Ind")) * p[f"{k}Col"]
    return total


def worst_relative(a, b):
    """max |a - b| over the image, relative to the image's brightest value."""
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-12))


SCENES = {
    # RGB: diffuse walls, a GGX sphere, an area light, an emissive panel (Emit seen directly).
    "room": lambda: box_room(24, glossy_sphere=True),
    # Hybrid: the thin-film shell (spectral lobes at the camera's hit), a D65 sun, a world (Env).
    "film bug": lambda: gold_bug_scene(24, 20),
    # Glass (reflection Glossy, refraction Transmission) in front of the room's back wall.
    "glass bug": lambda: gold_bug_scene(24, 20, shell=GLASS_BALL),
    # Alpha (Transparent BSDF): the camera crosses a half-transparent shell before its first
    # scattering event, RGB (a grey card) and spectral (a film), so the per-kind throughputs must
    # start from what the crossings let through.
    "alpha bug": lambda: gold_bug_scene(24, 20, shell=ALPHA_SHELL),
    "alpha film bug": lambda: gold_bug_scene(24, 20, shell=ALPHA_FILM_SHELL),
}


SUM_CASES = [(name, mode) for name in SCENES for mode in ("rgb", "hybrid", "spectral")]


@pytest.mark.parametrize("scene_name,mode", SUM_CASES)
def test_light_passes_sum_to_combined_per_pixel(scene_name, mode):
    """Measured: at most 3.9e-7 of the image's peak (float rounding) in every scene and mode.
    Vertex 1's direct light dropped from paths recorded at the camera's hit is off by 3.7e-2 to
    2.8e-1 here (the Direct/Indirect split itself leaves the sum unchanged: the plane and mirror
    tests below catch a split moved by a bounce). Paths recorded at the camera's hit that cross
    the alpha shell before vertex 1, their light filed with one prefix for all of vertex 1's
    records (before the light-pass accounting kept each record's light apart): 3.4e-3 to 7.3e-2."""
    result = SCENES[scene_name]().render({"samples": 8, "mode": mode, "passes": LIGHT, "max_bounces": 6})
    p = result["passes"]
    assert set(LIGHT) <= set(p)
    combined = result["combined"][..., :3]
    worst = worst_relative(passes_sum(p), combined)
    assert worst < 1e-4, f"{scene_name}, {mode}: passes vs Combined {worst:.2e} of the peak"
    # Every pass the scene lights is there, none is negative light: RGB passes per channel; where
    # spectral light reaches a pass (the gold film's reflection is outside the sRGB gamut, its
    # blue below 0) the light (Direct and Indirect times their Color) in XYZ, which a sum of
    # non-negative spectra keeps non-negative.
    for name in LIGHT:
        if mode == "rgb":
            value = p[name]
        elif name.endswith("Col"):
            continue  # a spectral lobe's colour may be outside the gamut too
        else:
            value = xyz_of_rgb(p[name] * p[name[:-3] + "Col"] if name[-3:] in ("Dir", "Ind") else p[name])
        assert value.min() >= -1e-6 * max(1.0, np.abs(value).max()), name
    assert p["DiffDir"].max() > 0.01 and p["DiffInd"].max() > 0.001 and p["Env" if scene_name != "room" else "Emit"].max() > 0.01
    if scene_name.startswith("alpha"):
        assert p["Env"].max() > 0.01  # the world seen through the shell
    if scene_name == "glass bug":
        assert p["TransInd"].max() > 0.01 and p["GlossDir"].max() > 0.01 and p["TransCol"].max() > 0.5


@pytest.mark.parametrize("mode", ["hybrid", "spectral"])
def test_hybrid_parts_of_the_light_passes_sum_to_combineds_parts(mode):
    """Each radiance pass's RGB part + spectral part is the pass; the parts of all passes sum to
    Combined's RGB part and spectral part separately (the film's reflection stays in the spectral
    part: gradable alone). Measured within 3e-7 of the peak; dropping vertex 1's direct light of
    the film's paths leaves the RGB part 1.2e-2 and the spectral part 6.3e-2 off."""
    result = gold_bug_scene(24, 20).render({"samples": 8, "mode": mode, "passes": LIGHT, "hybrid_passes": True})
    p = result["passes"]
    for name in ("DiffDir", "DiffInd", "GlossDir", "GlossInd", "TransDir", "TransInd", "Emit", "Env"):
        assert worst_relative(p[f"Morpho {name} RGB Part"] + p[f"Morpho {name} Spectral Part"], p[name]) < 1e-5, name
    assert "Morpho DiffCol RGB Part" not in p
    rgb, spectral = passes_sum(p, " RGB Part"), passes_sum(p, " Spectral Part")
    peak = np.abs(result["combined"][..., :3]).max()
    assert np.abs(rgb - result["rgb_part"]).max() / peak < 1e-4
    assert np.abs(spectral - result["spectral_part"]).max() / peak < 1e-4
    film = result["spectral_mask"] > 0.5
    assert p["Morpho GlossDir Spectral Part"][film].max() > 0.01     # the film's reflection
    if mode == "hybrid":   # the RGB ground's diffuse light is RGB
        assert p["Morpho DiffDir Spectral Part"][~film].max() < 1e-6 < p["Morpho DiffDir RGB Part"][~film].max()


def test_lambert_plane_under_a_uniform_world_is_direct_diffuse_light():
    """An infinite-looking Lambert plane of albedo a under a uniform world L: DiffCol = a, DiffDir
    = L (all light scattered once), DiffInd = 0 (the plane cannot see itself), Glossy and
    Transmission empty, no Env where the camera sees only the plane."""
    albedo, world = 0.6, 0.8
    scene = lambert_plane_scene(albedo, half=50.0)
    scene.set_world({"color": [world] * 3, "strength": 1.0})
    p = scene.render({"samples": 64, "passes": LIGHT})["passes"]
    np.testing.assert_allclose(p["DiffCol"], albedo, rtol=1e-6)
    assert abs(p["DiffDir"].mean() - world) < 0.01 * world
    assert p["DiffInd"].max() == 0.0 and p["GlossCol"].max() == 0.0 and p["TransDir"].max() == 0.0
    assert p["Env"].max() == 0.0 and p["Emit"].max() == 0.0


def test_a_mirror_at_the_camera_hit_files_its_light_as_glossy_as_cycles():
    """Cycles classifies by the first event, a perfect mirror included (glossy): the Lambert
    plane seen in a mirror is GlossInd (it scattered twice), the world in the mirror GlossDir."""
    scene = morpho_core.Scene()
    mv, mt = quad_arrays(4.0)
    mirror = scene.add_material({"name": "Mirror", "elements": [{"type": "mirror", "color": [0.9] * 3}]})
    scene.add_instance(scene.add_mesh("mirror", mv, mt), np.eye(4), [mirror])
    scene.set_world({"color": [0.5] * 3, "strength": 1.0})
    scene.set_camera(top_down_camera(size=8, scale=1.0))
    p = scene.render({"samples": 4, "passes": LIGHT})["passes"]
    np.testing.assert_allclose(p["GlossCol"], 0.9, rtol=1e-6)
    np.testing.assert_allclose(p["GlossDir"], 0.5, rtol=1e-5)      # the world, reflected once
    assert p["DiffDir"].max() == 0.0 and p["Env"].max() == 0.0 and p["GlossInd"].max() == 0.0


# The floor's material decides how the AO pass gets its ray: a diffuse floor's continuation ray
# is a cosine sample about the normal and answers the AO question itself; a glossy floor traces an
# AO ray of its own; a mix does either, by the lobe the path picks.
AO_FLOORS = {
    "diffuse": [{"type": "diffuse", "color": [0.5] * 3}],
    "glossy": [{"type": "glossy", "color": [0.8] * 3, "roughness": 0.3}],
    "diffuse + glossy": [{"type": "diffuse", "color": [0.5] * 3}, {"type": "glossy", "color": [0.8] * 3, "roughness": 0.3}],
}


@pytest.mark.parametrize("floor", list(AO_FLOORS))
def test_ao_pass_between_two_planes_is_the_cosine_closed_form(floor):
    """A floor under a ceiling at height h, the AO distance d: a cosine-distributed ray escapes
    when cos(theta) < h / d, so AO = (h / d)^2 for d > h and 1 for d < h (Cycles' AO pass)."""
    h = 1.0
    scene = morpho_core.Scene()
    fv, ft = quad_arrays(40.0)
    cv, ct = quad_arrays(40.0, z=h)
    grey = scene.add_material({"elements": [{"type": "diffuse", "color": [0.5] * 3}]})
    scene.add_instance(scene.add_mesh("floor", fv, ft), np.eye(4), [scene.add_material({"elements": AO_FLOORS[floor]})])
    scene.add_instance(scene.add_mesh("ceiling", cv, ct[:, ::-1].copy()), np.eye(4), [grey])
    scene.set_world({"color": [1, 1, 1], "strength": 1.0})
    scene.set_camera(top_down_camera(height=0.5, size=16, scale=2.0))
    for d, expected in ((0.9, 1.0), (2.0, 0.25), (4.0, 1.0 / 16.0)):
        ao = scene.render({"samples": 64, "passes": ["AO"], "ao_distance": d})["passes"]["AO"]
        assert np.allclose(ao[..., 0], ao[..., 1]) and np.allclose(ao[..., 0], ao[..., 2])   # grey
        assert abs(ao.mean() - expected) < 0.01, (floor, d, ao.mean())


def test_ao_pass_shares_the_continuation_ray_of_a_diffuse_surface():
    """Where the path continues by a diffuse lobe its ray is the AO pass's cosine sample, so the AO
    pass traces no shadow ray there; a glossy surface traces one AO ray per camera sample."""
    def shadow_rays(material, passes):
        scene = morpho_core.Scene()
        fv, ft = quad_arrays(40.0)
        scene.add_instance(scene.add_mesh("floor", fv, ft), np.eye(4), [scene.add_material({"elements": material})])
        scene.set_world({"color": [1, 1, 1], "strength": 1.0})
        scene.set_camera(top_down_camera(height=0.5, size=8, scale=2.0))
        result = scene.render({"samples": 4, "passes": passes, "max_depth": 0})
        return result["stats"]["shadow_rays"], result
    diffuse, glossy = AO_FLOORS["diffuse"], AO_FLOORS["glossy"]
    assert shadow_rays(diffuse, ["AO"])[0] == shadow_rays(diffuse, [])[0]
    rays, result = shadow_rays(glossy, ["AO"])
    assert rays == shadow_rays(glossy, [])[0] + 8 * 8 * 4
    np.testing.assert_array_equal(result["passes"]["AO"], 1.0)   # nothing above the floor
    np.testing.assert_array_equal(shadow_rays(diffuse, ["AO"])[1]["passes"]["AO"], 1.0)


def test_light_passes_leave_combined_unchanged_and_whitted_says_why_it_has_none():
    plain = gold_bug_scene(16, 12).render({"samples": 4})
    with_passes = gold_bug_scene(16, 12).render({"samples": 4, "passes": LIGHT + ["AO"]})
    assert np.array_equal(plain["combined"], with_passes["combined"])
    whitted = gold_bug_scene(16, 12).render({"samples": 1, "integrator": "whitted", "passes": ["Depth", "DiffDir"]})
    assert list(whitted["passes"]) == ["Depth"]
    assert any("Path Tracing integrator only" in w for w in whitted["warnings"])
    with pytest.raises(ValueError, match="ao_distance"):
        gold_bug_scene(8, 8).render({"passes": ["AO"], "ao_distance": -1.0})
    with pytest.raises(ValueError, match="unknown pass 'Shadow'"):   # Cycles 3.4 has none
        gold_bug_scene(8, 8).render({"passes": ["Shadow"]})


def test_light_passes_and_their_parts_come_bottom_up_when_asked_as_the_top_down_rows_reversed():
    # The light passes are resolved in place and flipped afterwards (pass_film.cpp): every pass,
    # every part, bit for bit the top-down image upside down.
    scene = gold_bug_scene(40, 24)
    settings = {"samples": 2, "mode": "hybrid", "threads": 1, "hybrid_passes": True,
                "passes": LIGHT + ["AO"]}
    top_down = scene.render(settings)["passes"]
    bottom_up = scene.render(dict(settings, rows_bottom_up=True))["passes"]
    assert set(top_down) == set(bottom_up) and "Morpho GlossDir Spectral Part" in top_down
    for name, pixels in top_down.items():
        assert np.array_equal(np.asarray(pixels)[::-1], np.asarray(bottom_up[name])), name
