"""Spectral lights and world (Color Source, Spectrum nodes in their trees), the spectral render
settings, and the builder's fallbacks for what the core rejects."""
import os
import pathlib
import sys
from types import SimpleNamespace

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.engine.builder import build_scene  # noqa: E402
from morpho.engine.session import core_accepts_auto, summary_line  # noqa: E402
from morpho.export import lights, settings, world  # noqa: E402
from morpho.export.scene_data import SceneData  # noqa: E402
from test_export_scene_parts import morpho_settings, output_to, shader_node, socket  # noqa: E402

morpho_core = pytest.importorskip("morpho_core")

D65 = {"source": "ILLUMINANT", "illuminant": "D65"}
SPECTRUM = {"color_source": "SPECTRUM", "spectrum": D65}


def spectrum_node(**settings_):
    return {"type": "MorphoNodeSpectrum", "kind": "Spectrum", "inputs": {}, "outputs": {},
            "properties": settings_}


def sun(energy=3.0, color=(1.0, 0.5, 0.25)):
    return SimpleNamespace(type="SUN", color=color, energy=energy, angle=0.01)


def test_rgb_light_is_unchanged_by_morpho_settings():
    tint, spectrum, warnings = lights.light_tint("Sun", None, {"color_source": "RGB", "spectrum": D65})
    assert spectrum is None and warnings == [] and tint == [1.0, 1.0, 1.0]
    desc = lights.light_desc(sun(), np.eye(4), tint, spectrum)
    assert "spectrum" not in desc and desc["color"] == [1.0, 0.5, 0.25] and desc["strength"] == 3.0


def test_spectrum_light_from_its_settings_keeps_blenders_power():
    tint, spectrum, warnings = lights.light_tint("Sun", None, SPECTRUM)
    desc = lights.light_desc(sun(), np.eye(4), tint, spectrum)
    assert desc["spectrum"] == {"kind": "illuminant", "name": "D65"} and desc["strength"] == 3.0
    assert warnings == []


def test_spectrum_node_in_the_light_tree_sets_the_spectrum_and_strength_scales_it():
    graph = {"output": "Out", "nodes": {
        "Out": output_to("Emission", "OUTPUT_LIGHT"),
        "Emission": shader_node("EMISSION", strength=2.0, color_link=("Spectrum", "Spectrum")),
        "Spectrum": spectrum_node(source="BLACKBODY", temperature=3000.0)}}
    tint, spectrum, warnings = lights.light_tint("Lamp", graph, {"color_source": "RGB", "spectrum": D65})
    assert warnings == [] and spectrum == {"kind": "blackbody", "temperature": 3000.0}
    desc = lights.light_desc(SimpleNamespace(type="POINT", color=(1, 1, 1), energy=100.0,
                                             shadow_soft_size=0.1), np.eye(4), tint, spectrum)
    assert desc["energy"] == pytest.approx(200.0)


def test_light_spectrum_is_normalised_to_the_luminance_of_an_rgb_white_light():
    """ARCHITECTURE.md: switching a white light to D65 does not change its brightness."""
    rgb = lights.light_desc(sun(color=(1, 1, 1)), np.eye(4))
    tint, spectrum, _ = lights.light_tint("Sun", None, SPECTRUM)
    spd = lights.light_desc(sun(color=(1, 1, 1)), np.eye(4), tint, spectrum)
    images = []
    for light in (rgb, spd):
        import render_scenes
        scene = render_scenes.lambert_plane_scene(0.5)
        scene.add_light(light)
        images.append(scene.render({"samples": 1})["combined"][..., :3])
    assert np.allclose(images[0], images[1], rtol=2e-3)


def test_world_spectrum_from_settings_keeps_the_backgrounds_brightness():
    graph = {"output": "Out", "nodes": {"Out": output_to("Bg"),
                                        "Bg": shader_node("BACKGROUND", (0.5, 0.5, 0.5, 1.0), 2.0)}}
    desc, warnings = world.world_from_graph("W", graph, {"color_source": "SPECTRUM", "spectrum": {
        "source": "DAYLIGHT", "cct": 5000.0}})
    assert warnings == []
    assert desc == {"color": [1.0, 1.0, 1.0], "strength": pytest.approx(1.0), "spectrum": {"kind": "daylight", "cct": 5000.0}}
    morpho_core.Scene().set_world(desc)


def test_coloured_world_with_a_spectrum_warns_that_only_brightness_is_kept():
    desc, warnings = world.world_from_color((0.2, 0.4, 0.8), SPECTRUM, "Sky")
    assert desc["spectrum"]["name"] == "D65" and len(warnings) == 1 and "brightness" in warnings[0]


REC709_LUMINANCE = (0.2126, 0.7152, 0.0722)   # ITU-R BT.709 Y of linear R, G, B
SKY = (0.2, 0.4, 0.8)                          # luminance 0.386, max 0.8: the two rules differ 2x


def rec709_luminance(rgb):
    return sum(w * c for w, c in zip(REC709_LUMINANCE, rgb))


def plane_luminance(light=None, world_desc=None, albedo=0.5):
    """Mean Y of a grey Lambert plane lit by `light` and/or a uniform world (each cosine sample
    of a uniform world gives albedo x L exactly, a sun albedo / pi x E: no noise)."""
    import render_scenes
    scene = render_scenes.lambert_plane_scene(albedo)
    if light is not None:
        scene.add_light(light)
    if world_desc is not None:
        scene.set_world(world_desc)
    image = scene.render({"samples": 4})["combined"][..., :3].astype(float)
    return float((image @ np.array(REC709_LUMINANCE)).mean())


def test_coloured_world_switched_to_a_spectrum_keeps_its_luminance():
    """docs/BLENDER.md, "Lights and world": a coloured world replaced by a spectrum keeps its
    brightness, the luminance of colour x strength (not its largest component)."""
    rgb_world, _ = world.world_from_color(SKY)
    spd_world, warnings = world.world_from_color(SKY, SPECTRUM)
    assert spd_world["strength"] == pytest.approx(rec709_luminance(SKY), rel=1e-6) and len(warnings) == 1
    rgb, spd = plane_luminance(world_desc=rgb_world), plane_luminance(world_desc=spd_world)
    # Measured 4e-8 apart, tolerance 1e-4 (max(rgb) would make the spectral world 2.07x brighter).
    assert spd == pytest.approx(rgb, rel=1e-4), (spd, rgb)


def test_coloured_background_node_switched_to_a_spectrum_keeps_its_luminance():
    graph = {"output": "Out", "nodes": {"Out": output_to("Bg"), "Bg": shader_node("BACKGROUND", (*SKY, 1.0), 2.0)}}
    rgb_world, _ = world.world_from_graph("W", graph)
    spd_world, _ = world.world_from_graph("W", graph, SPECTRUM)
    assert spd_world["strength"] == pytest.approx(2.0 * rec709_luminance(SKY), rel=1e-6)
    assert plane_luminance(world_desc=spd_world) == pytest.approx(plane_luminance(world_desc=rgb_world), rel=1e-4)


def test_coloured_emission_of_a_spectral_light_keeps_its_luminance():
    """A light whose Emission colour is coloured and whose Color Source is Spectrum: the spectrum
    gives the colour, the Emission colour x strength only its luminance."""
    graph = {"output": "Out", "nodes": {
        "Out": output_to("Emission", "OUTPUT_LIGHT"),
        "Emission": shader_node("EMISSION", (1.0, 0.5, 0.25, 1.0), 2.0)}}
    rgb_tint, rgb_spectrum, _ = lights.light_tint("Lamp", graph, {"color_source": "RGB", "spectrum": D65})
    spd_tint, spd_spectrum, _ = lights.light_tint("Lamp", graph, SPECTRUM)
    assert rgb_spectrum is None and spd_spectrum == {"kind": "illuminant", "name": "D65"}
    lamp = sun(energy=3.0, color=(1.0, 1.0, 1.0))
    rgb = lights.light_desc(lamp, np.eye(4), rgb_tint, rgb_spectrum)
    spd = lights.light_desc(lamp, np.eye(4), spd_tint, spd_spectrum)
    assert spd["strength"] == pytest.approx(3.0 * rec709_luminance((2.0, 1.0, 0.5)), rel=1e-6)
    # Measured 1e-7 apart, tolerance 1e-4 (max(rgb) would make the spectral light 1.7x brighter).
    assert plane_luminance(light=spd) == pytest.approx(plane_luminance(light=rgb), rel=1e-4)


def test_spectrum_node_on_the_background_makes_the_world_spectral():
    graph = {"output": "Out", "nodes": {"Out": output_to("Bg"),
                                        "Bg": shader_node("BACKGROUND", strength=0.5, color_link=("S", "Spectrum")),
                                        "S": spectrum_node(source="ILLUMINANT", illuminant="A")}}
    desc, warnings = world.world_from_graph("W", graph)
    assert warnings == [] and desc["spectrum"] == {"kind": "illuminant", "name": "A"}
    assert desc["strength"] == pytest.approx(0.5)


def test_unusable_light_spectrum_falls_back_to_rgb_with_a_warning():
    settings_ = {"color_source": "SPECTRUM", "spectrum": {"source": "CSV", "csv_path": "//gone.csv"}}
    tint, spectrum, warnings = lights.light_tint("Lamp", None, settings_, "/tmp")
    assert spectrum is None and "Light 'Lamp'" in warnings[0] and "gone.csv" in warnings[0]


def scene_data(material=None, light=None, world_desc=None):
    import render_scenes
    data = SceneData()
    data.materials = {"M": material or {"name": "M", "elements": [{"type": "diffuse", "color": [0.5] * 3}]}}
    data.lights = [light or {"type": "SUN", "matrix": np.eye(4), "strength": 1.0, "name": "Sun"}]
    data.world = world_desc or {"color": [0.1, 0.1, 0.1], "strength": 1.0}
    data.camera = render_scenes.top_down_camera(size=2)
    return data


def test_builder_leaves_out_elements_the_core_rejects_and_says_why(tmp_path):
    bad_csv = tmp_path / "bad.csv"
    bad_csv.write_text("nm,r\n400,0.5\n390,0.2\n")
    material = {"name": "Shell", "elements": [
        {"type": "diffuse", "color": [0.5] * 3},
        {"type": "spectral_diffuse", "reflectance": {"kind": "csv", "path": str(bad_csv)}},
        {"type": "spectral_diffuse", "reflectance": {"kind": "illuminant", "name": "D65"}}]}
    with pytest.raises(ValueError):
        build_scene(morpho_core, scene_data(material))
    messages = []
    scene = build_scene(morpho_core, scene_data(material), warn=messages.append)
    assert len(messages) == 2
    assert "bad.csv:3" in messages[0] and "left out" in messages[0]
    assert "reflectance above 1" in messages[1]
    assert np.isfinite(scene.render({"samples": 1})["combined"]).all()


def test_builder_renders_a_light_with_a_rejected_spectrum_in_rgb(tmp_path):
    empty = tmp_path / "zero.csv"
    empty.write_text("nm,v\n400,0\n700,0\n")
    light = {"type": "SUN", "matrix": np.eye(4), "strength": 1.0, "color": [1, 1, 1], "name": "Sun",
             "spectrum": {"kind": "csv", "path": str(empty)}}
    world_desc = {"color": [1, 1, 1], "strength": 1.0, "spectrum": {"kind": "constant", "value": 0.0}}
    messages = []
    build_scene(morpho_core, scene_data(light=light, world_desc=world_desc), warn=messages.append)
    assert "Light 'Sun'" in messages[0] and "RGB colour is used" in messages[0]
    assert messages[1].startswith("the world:") and "luminance" in messages[1]


@pytest.mark.parametrize("light, world_desc, message", [
    ({"type": "POINT", "matrix": np.eye(4), "energy": float("nan"), "name": "NaNLamp"}, None,
     "'energy' must be a finite number (got nan); the light is left out"),
    ({"type": "POINT", "matrix": np.eye(4), "energy": 1e30, "name": "Blinding"}, None, "the light is left out"),
    (None, {"color": [0.1, 0.1, 0.1], "strength": float("nan")}, "'strength' must be a finite number (got nan); the world is black"),
])
def test_builder_leaves_out_a_light_or_world_the_core_rejects_and_says_why(light, world_desc, message):
    # Issue 13: a NaN strength (a broken driver) or one beyond what an image holds failed the
    # whole frame; a NaN-driven light matrix was already left out.
    with pytest.raises(ValueError):
        build_scene(morpho_core, scene_data(light=light, world_desc=world_desc))
    messages = []
    scene = build_scene(morpho_core, scene_data(light=light, world_desc=world_desc), warn=messages.append)
    assert len(messages) == 1 and message in messages[0], messages
    assert np.isfinite(scene.render({"samples": 1})["combined"]).all()


def test_spectral_settings_reach_the_core():
    desc = settings.render_settings(morpho_settings(mode="spectral", representation="hero", spectral_samples=8,
                                                    lambda_min_nm=400, lambda_max_nm=700, upsampling="sun"),
                                    SimpleNamespace(threads=1, film_transparent=False))
    assert desc["mode"] == "spectral" and desc["upsampling"] == "sun"
    assert desc["spectral"] == {"representation": "hero", "samples": 8, "fourier_terms": 8, "max_spikes": 16,
                                "lambda_min_nm": 400.0, "lambda_max_nm": 700.0}
    scene = scene_data(material={"name": "M", "elements": [{"type": "thin_film", "preset": "soap_film_400nm"}]})
    output = build_scene(morpho_core, scene).render(desc)
    assert output["stats"]["mode"] == "spectral" and "hero" in output["stats"]["spectral"]
    assert output["rgb_part"].shape == (2, 2, 3)


def test_enum_orders_are_stable():
    assert [m for m, _, _ in settings.MODES] == ["hybrid", "spectral", "rgb", "rgb_integrated"]
    assert [r for r, _, _ in settings.REPRESENTATIONS] == ["sampled", "hero", "composite", "auto"]
    assert [u for u, _, _ in settings.UPSAMPLING] == ["jakob_hanika", "sun"]


def auto_settings():
    return settings.render_settings(morpho_settings(representation="auto"), SimpleNamespace(threads=1, film_transparent=False))


def test_auto_falls_back_to_sampled_where_the_core_lacks_it():
    """A core that rejects "auto" gets Sampled (same bins) and the user a warning; the input
    settings are not changed."""
    desc = auto_settings()
    changed, warning = settings.with_supported_representation(desc, False)
    assert changed["spectral"]["representation"] == "sampled" == settings.FALLBACK_REPRESENTATION
    assert warning is not None and "Sampled" in warning and "auto" in warning
    assert {k: v for k, v in changed["spectral"].items() if k != "representation"} == \
        {k: v for k, v in desc["spectral"].items() if k != "representation"}
    assert desc["spectral"]["representation"] == "auto"          # the input is not changed
    # The fallback's settings render where the core would reject "auto" (here it is accepted).
    scene = scene_data(material={"name": "M", "elements": [{"type": "thin_film", "preset": "soap_film_400nm"}]})
    stats = build_scene(morpho_core, scene).render(changed)["stats"]
    assert stats["spectral"] == "sampled 16 bins"
    # Already supported settings pass unchanged and silently.
    same, warning = settings.with_supported_representation(changed, False)
    assert warning is None and same == changed
    kept, warning = settings.with_supported_representation(desc, True)
    assert warning is None and kept["spectral"]["representation"] == "auto"


def test_auto_is_kept_for_this_core_which_chooses_itself():
    assert core_accepts_auto(morpho_core)
    desc = auto_settings()
    kept, warning = settings.with_supported_representation(desc, core_accepts_auto(morpho_core))
    assert warning is None and kept == desc
    scene = scene_data(material={"name": "M", "elements": [{"type": "thin_film", "preset": "soap_film_400nm"}]})
    assert build_scene(morpho_core, scene).render(kept)["stats"]["spectral"].startswith("auto: ")


class CoreWithoutAuto:
    """An older morpho_core: its Scene rejects the representation "auto" as unknown."""
    class Scene(morpho_core.Scene):
        def render(self, render_settings, *args, **kwargs):
            if render_settings.get("spectral", {}).get("representation") == "auto":
                raise ValueError("spectral.representation: unknown 'auto'")
            return super().render(render_settings, *args, **kwargs)


def test_the_probe_finds_a_core_that_rejects_auto():
    assert core_accepts_auto(CoreWithoutAuto) is False
    assert core_accepts_auto(morpho_core) is True


def test_empty_wavelength_range_is_a_clear_problem():
    desc = settings.render_settings(morpho_settings(lambda_min_nm=700, lambda_max_nm=500),
                                    SimpleNamespace(threads=1, film_transparent=False))
    (problem,) = settings.settings_problems(desc)
    assert "700-500 nm" in problem


@pytest.mark.parametrize("template, layer, expected", [
    ("//spectral_####.exr", "", "BLEND/spectral_0007.exr"),
    ("//out/spectral", "", "BLEND/out/spectral0007.exr"),
    ("/abs/s_##.EXR", "", "/abs/s_07.EXR"),
    ("//s_###.exr", "Fg", "BLEND/s_Fg_007.exr"),
    ("  ", "", None),
])
def test_spectral_exr_paths_follow_blenders_output_rules(template, layer, expected):
    path = settings.spectral_exr_path(template, "BLEND", 7, layer)
    assert path == (expected if expected is None else os.path.normpath(expected) if expected.startswith("BLEND")
                    else expected)


def test_core_writes_the_spectral_exr_where_the_settings_say(tmp_path):
    desc = settings.render_settings(morpho_settings(spectral_exr=str(tmp_path / "spec_#")),
                                    SimpleNamespace(threads=1, film_transparent=False), frame=3)
    scene = scene_data(material={"name": "M", "elements": [{"type": "thin_film", "preset": "soap_film_400nm"}]})
    build_scene(morpho_core, scene).render(desc)
    assert (tmp_path / "spec_3.exr").stat().st_size > 0


def test_summary_line_shows_mode_and_spectral_share():
    line = summary_line({"export": 0.01, "build": 0.0, "render": 1.0},
                        {"render_seconds": 1.0, "mode": "hybrid", "spectral_share": 0.237,
                         "spectral": "sampled 16 bins"})
    assert line.endswith("| Mode hybrid | Spectral 23.7% (sampled 16 bins)")
