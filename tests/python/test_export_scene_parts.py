"""World, lights, camera and render settings: Blender's fields -> the dicts of ARCHITECTURE.md.

Blender datablocks are replaced by SimpleNamespace objects carrying the same attribute names
(the export reads nothing else from them).
"""
import math
import pathlib
import sys
from types import SimpleNamespace

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python_addon"))
from morpho.export import camera, lights, settings, world  # noqa: E402
from morpho.export.scene_data import ExportError, Warnings  # noqa: E402


def socket(name, value, link=None):
    entry = {"name": name, "value": value}
    if link:
        entry["link"] = {"node": link[0], "socket": link[1]}
    return entry


def shader_node(node_type, color=(1.0, 1.0, 1.0, 1.0), strength=1.0, color_link=None):
    return {"type": node_type, "kind": node_type.title(), "outputs": {}, "properties": {},
            "inputs": {"Color": socket("Color", color, color_link), "Strength": socket("Strength", strength)}}


def output_to(node, output_type="OUTPUT_WORLD"):
    return {"type": output_type, "kind": "Output", "outputs": {}, "properties": {},
            "inputs": {"Surface": socket("Surface", None, (node, "Background"))}}


def test_world_background_is_colour_times_strength():
    graph = {"output": "Out", "nodes": {
        "Out": output_to("Bg"), "Bg": shader_node("BACKGROUND", (0.2, 0.4, 0.8, 1.0), 2.5)}}
    desc, warnings = world.world_from_graph("W", graph)
    assert warnings == []
    assert np.allclose(np.array(desc["color"]) * desc["strength"], [0.5, 1.0, 2.0])


def test_world_backgrounds_add_through_add_shader():
    add = {"type": "ADD_SHADER", "kind": "Add Shader", "outputs": {}, "properties": {}, "inputs": {
        "Shader": socket("Shader", None, ("A", "Background")),
        "Shader_001": socket("Shader", None, ("B", "Background"))}}
    graph = {"output": "Out", "nodes": {"Out": output_to("Add"), "Add": add,
                                        "A": shader_node("BACKGROUND", (1, 0, 0, 1), 1.0),
                                        "B": shader_node("BACKGROUND", (0, 1, 0, 1), 3.0)}}
    desc, _ = world.world_from_graph("W", graph)
    assert np.allclose(np.array(desc["color"]) * desc["strength"], [1.0, 3.0, 0.0])


def test_world_texture_warns_and_uses_the_background_colour():
    texture = {"type": "TEX_SKY", "kind": "Sky Texture", "outputs": {}, "properties": {}, "inputs": {}}
    graph = {"output": "Out", "nodes": {
        "Out": output_to("Bg"), "Sky": texture,
        "Bg": shader_node("BACKGROUND", (0.5, 0.5, 0.5, 1.0), 1.0, color_link=("Sky", "Color"))}}
    desc, warnings = world.world_from_graph("W", graph)
    assert np.allclose(desc["color"], [0.5] * 3)
    assert len(warnings) == 1 and "'Sky' (Sky Texture)" in warnings[0] and "World 'W'" in warnings[0]


def test_world_without_nodes_and_black_world():
    assert world.world_from_color((0.1, 0.2, 0.3))[0] == {"color": pytest.approx([0.1, 0.2, 0.3]),
                                                       "strength": 1.0}
    assert world.world_from_color((0.0, 0.0, 0.0))[0]["strength"] == 0.0
    assert world.black_world()["strength"] == 0.0


def blender_light(light_type, **fields):
    base = dict(type=light_type, color=(1.0, 0.5, 0.25), energy=100.0, shadow_soft_size=0.25,
                angle=math.radians(0.526), spot_size=math.radians(45), spot_blend=0.15,
                shape="SQUARE", size=2.0, size_y=0.5)
    base.update(fields)
    return SimpleNamespace(**base)


def test_lights_carry_blenders_own_units():
    matrix = np.eye(4)
    matrix[:3, 3] = (1, 2, 3)
    point = lights.light_desc(blender_light("POINT"), matrix)
    assert point["type"] == "POINT" and point["energy"] == 100.0 and point["radius"] == 0.25
    assert point["color"] == [1.0, 0.5, 0.25] and np.array_equal(point["matrix"], matrix)
    sun = lights.light_desc(blender_light("SUN", energy=3.0), matrix)
    assert sun["strength"] == 3.0 and sun["angle"] == pytest.approx(math.radians(0.526))
    assert "energy" not in sun
    spot = lights.light_desc(blender_light("SPOT"), matrix)
    assert spot["spot_size"] == pytest.approx(math.radians(45)) and spot["spot_blend"] == 0.15
    assert spot["radius"] == 0.25


@pytest.mark.parametrize("shape,size_y", [("SQUARE", 2.0), ("DISK", 2.0), ("RECTANGLE", 0.5),
                                          ("ELLIPSE", 0.5)])
def test_area_light_shapes(shape, size_y):
    desc = lights.light_desc(blender_light("AREA", shape=shape), np.eye(4))
    assert desc["shape"] == shape and desc["size"] == 2.0 and desc["size_y"] == size_y
    assert desc["energy"] == 100.0


def test_light_node_tree_tints_the_light():
    graph = {"output": "Out", "nodes": {
        "Out": output_to("Em", "OUTPUT_LIGHT"), "Em": shader_node("EMISSION", (1.0, 0.5, 1.0, 1.0), 2.0)}}
    tint, warnings = lights.node_tree_tint("L", graph)
    assert tint == pytest.approx([2.0, 1.0, 2.0]) and warnings == []
    desc = lights.light_desc(blender_light("POINT"), np.eye(4), tint)
    assert desc["color"] == pytest.approx([2.0, 0.5, 0.5])


def blender_camera(**fields):
    base = dict(type="PERSP", lens=35.0, sensor_width=32.0, sensor_height=18.0, sensor_fit="VERTICAL",
                ortho_scale=4.0, shift_x=0.1, shift_y=-0.2, clip_start=0.5, clip_end=50.0)
    base.update(fields)
    return SimpleNamespace(**base)


RENDER = SimpleNamespace(resolution_x=640, resolution_y=360, resolution_percentage=50,
                         pixel_aspect_x=1.0, pixel_aspect_y=2.0, threads=2, film_transparent=True)


def test_camera_passes_blenders_raw_parameters():
    desc = camera.camera_desc("Cam", np.eye(4), blender_camera(), RENDER)
    expected = dict(type="PERSP", lens=35.0, sensor_width=32.0, sensor_height=18.0,
                    sensor_fit="VERTICAL", ortho_scale=4.0, shift_x=0.1, shift_y=-0.2,
                    clip_start=0.5, clip_end=50.0, resolution_x=640, resolution_y=360,
                    resolution_percentage=50, pixel_aspect_x=1.0, pixel_aspect_y=2.0)
    for key, value in expected.items():
        assert desc[key] == (value if isinstance(value, str) else pytest.approx(value)), key


def test_camera_scale_is_removed_and_translation_kept():
    rotation = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    matrix = np.eye(4)
    matrix[:3, :3] = rotation @ np.diag([2.0, 3.0, 0.5])
    matrix[:3, 3] = (4, 5, 6)
    desc = camera.camera_desc("Cam", matrix, blender_camera(), RENDER)
    assert np.allclose(desc["matrix"][:3, :3], rotation)
    assert np.allclose(desc["matrix"][:3, 3], (4, 5, 6))


def test_camera_errors_and_defaults():
    with pytest.raises(ExportError, match="zero scale"):
        camera.camera_desc("Cam", np.diag([0.0, 1.0, 1.0, 1.0]), blender_camera(), RENDER)
    desc = camera.camera_desc("Empty", np.eye(4), None, RENDER)  # an Empty as the scene camera
    assert desc["lens"] == 50.0 and desc["sensor_fit"] == "AUTO" and desc["type"] == "PERSP"
    assert camera.depth_of_field("Empty", None, np.eye(4)) == ({"use_dof": False}, [])


def cycles_camera(**fields):
    values = dict(camera.PANORAMA_DEFAULTS, panorama_type="EQUIRECTANGULAR")
    values.update(fields)
    return SimpleNamespace(**values)


def test_panoramic_camera_reads_cycles_settings():
    cam = blender_camera(type="PANO", cycles=cycles_camera(latitude_min=-0.5, longitude_max=2.0))
    params, warnings = camera.panorama_params("Cam", cam)
    assert params["panorama_type"] == "EQUIRECTANGULAR" and warnings == []
    assert params["latitude_min"] == -0.5 and params["longitude_max"] == 2.0
    assert set(params) == set(camera.PANORAMA_DEFAULTS)
    # An empty latitude range renders (one latitude over the whole image) and says so.
    params, warnings = camera.panorama_params("Cam", blender_camera(
        type="PANO", cycles=cycles_camera(latitude_min=0.3, latitude_max=0.3)))
    assert len(warnings) == 1 and "latitude range is empty" in warnings[0] and "17.1887" in warnings[0]
    # Without Cycles' properties: Cycles' defaults, with a warning.
    params, warnings = camera.panorama_params("Cam", blender_camera(type="PANO"))
    assert params["panorama_type"] == "FISHEYE_EQUISOLID" and "Cycles add-on" in warnings[0]
    with pytest.raises(ExportError, match="panorama type"):
        camera.panorama_params("Cam", blender_camera(type="PANO", cycles=cycles_camera(panorama_type="CUBE")))


def dof(**fields):
    values = dict(use_dof=True, focus_distance=3.0, aperture_fstop=2.8, aperture_blades=5,
                  aperture_rotation=0.2, aperture_ratio=1.5)
    values.update(fields)
    return SimpleNamespace(**values)


def test_depth_of_field_passes_blenders_settings():
    keys, warnings = camera.depth_of_field("Cam", blender_camera(dof=dof()), np.eye(4))
    assert warnings == []
    assert keys == {"use_dof": True, "focus_distance": 3.0, "aperture_fstop": 2.8, "aperture_blades": 5,
                    "aperture_rotation": pytest.approx(0.2), "aperture_ratio": 1.5}
    off = camera.depth_of_field("Cam", blender_camera(dof=dof(use_dof=False)), np.eye(4))
    assert off == ({"use_dof": False}, [])


def test_focus_object_distance_is_along_the_view_axis():
    cam = np.eye(4)
    cam[:3, 3] = (1.0, 2.0, 5.0)  # looking down -Z
    target = np.eye(4)
    target[:3, 3] = (4.0, -3.0, 1.0)  # 4 in front, off to the side
    keys, warnings = camera.depth_of_field("Cam", blender_camera(dof=dof()), cam, target, "Bug")
    assert keys["focus_distance"] == pytest.approx(4.0) and warnings == []
    target[2, 3] = 7.0  # 2 behind: Cycles focuses at the absolute distance
    keys, warnings = camera.depth_of_field("Cam", blender_camera(dof=dof()), cam, target, "Bug")
    assert keys["focus_distance"] == pytest.approx(2.0)
    assert len(warnings) == 1 and "'Bug' is behind the camera" in warnings[0]


def test_bad_apertures_render_as_cycles_with_a_message():
    keys, warnings = camera.depth_of_field("Cam", blender_camera(dof=dof(aperture_fstop=0.0)), np.eye(4))
    assert keys["aperture_fstop"] == camera.CYCLES_MIN_FSTOP and "F-Stop 0" in warnings[0]
    keys, warnings = camera.depth_of_field("Cam", blender_camera(dof=dof(focus_distance=0.0)), np.eye(4))
    assert keys["focus_distance"] == camera.CYCLES_MIN_FOCUS and "Focus Distance is 0" in warnings[0]
    target = np.eye(4)  # the focus object in the camera's plane
    target[0, 3] = 3.0
    keys, warnings = camera.depth_of_field("Cam", blender_camera(dof=dof()), np.eye(4), target, "Flat")
    assert keys["focus_distance"] == camera.CYCLES_MIN_FOCUS and "'Flat' lies in the camera's plane" in warnings[0]


def morpho_settings(**changes):
    values = dict(samples=4, max_depth=3, threads=0, seed=7, use_animated_seed=True, mode="hybrid",
                  upsampling="jakob_hanika", representation="sampled", spectral_samples=16,
                  fourier_terms=8, max_spikes=16, lambda_min_nm=380, lambda_max_nm=780, spectral_exr="",
                  filter_width=1.0, spectral_exr_content="complete")
    values.update(changes)
    return SimpleNamespace(**values)


def test_render_settings_follow_blenders_threads_and_film():
    morpho = morpho_settings()
    desc = settings.render_settings(morpho, RENDER)
    assert {k: desc[k] for k in ("samples", "max_depth", "threads", "transparent", "tile_size", "seed")} == {
        "samples": 4, "max_depth": 3, "threads": 2, "transparent": True,
        "tile_size": settings.DEFAULT_TILE_SIZE, "seed": 7}
    assert desc["rows_bottom_up"] is True and "spectral_exr" not in desc
    morpho.threads = 1
    assert settings.render_settings(morpho, RENDER)["threads"] == 1


def test_animated_seed_puts_the_frame_into_the_seed():
    morpho = morpho_settings()
    assert settings.render_settings(morpho, RENDER, frame=12)["frame"] == 12
    morpho.use_animated_seed = False   # one pattern for every frame (Cycles' default)
    assert settings.render_settings(morpho, RENDER, frame=12)["frame"] == 0


def test_light_paths_are_exported_with_cycles_names_and_defaults():
    desc = settings.render_settings(morpho_settings(), RENDER)
    assert {k: desc[k] for k in settings.LIGHT_PATH_DEFAULTS} == {
        "integrator": "path", "max_bounces": 12, "diffuse_bounces": 4, "glossy_bounces": 4,
        "transmission_bounces": 12, "transparent_max_bounces": 8, "sample_clamp_direct": 0.0,
        "sample_clamp_indirect": 10.0}
    whitted = settings.render_settings(morpho_settings(integrator="WHITTED", max_bounces=0), RENDER)
    assert whitted["integrator"] == "whitted" and whitted["max_bounces"] == 0


def test_warnings_are_kept_once_in_order():
    warnings = Warnings()
    warnings.extend(["b", "a", "b"])
    warnings.add("a")
    assert warnings.messages == ["b", "a"]
