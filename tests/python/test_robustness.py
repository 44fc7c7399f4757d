"""Issue 13: every failure class of the first fuzz run, as a test of its own. Each input below
crashed Blender, hung, or was silently accepted before; now it is rejected with a message that
names the key or argument (and the allowed range), or handled with a warning. The fuzzer
(tests/fuzz) covers the variants; these pin the classes and the messages."""
import threading
import time

import numpy as np
import pytest

import morpho_core as mc
from render_scenes import quad_arrays, top_down_camera, translation

SUN = {"type": "SUN", "matrix": np.eye(4), "strength": 3.0}


def plane_scene(matrix=None, **camera):
    scene = mc.Scene()
    v, t = quad_arrays(4.0)
    scene.add_instance(scene.add_mesh("plane", v, t), np.eye(4) if matrix is None else matrix, [], name="Plane")
    scene.add_light(SUN)
    scene.set_camera(dict(top_down_camera(size=8), **camera))
    return scene


def assert_finite(result):
    for key in ("combined", "rgb_part", "spectral_part", "spectral_mask", "spectrum"):
        if result.get(key) is not None:
            assert np.all(np.isfinite(result[key])), key


# --- unknown keys (issue 10): every description dict names a key nothing reads ----------------

@pytest.mark.parametrize("call, key, suggestion", [
    (lambda s: s.render({"samles": 1}), "samles", "samples"),
    (lambda s: s.render({"samples": 1, "spectral": {"representaton": "hero"}}), "representaton", "representation"),
    (lambda s: s.add_material({"name": "m", "elemnts": []}), "elemnts", "elements"),
    (lambda s: s.add_material({"elements": [{"type": "diffuse", "colour": [1, 0, 0]}]}), "colour", "color"),
    (lambda s: s.add_material({"elements": [{"type": "glossy", "roughnes": 0.2}]}), "roughnes", "roughness"),
    (lambda s: s.add_light({"type": "POINT", "enrgy": 10}), "enrgy", "energy"),
    (lambda s: s.set_world({"colr": [0, 0, 0]}), "colr", "color"),
    (lambda s: s.set_camera({"lens": 50, "resolution_x": 8, "resolution_y": 8, "sensor_widht": 36}), "sensor_widht", "sensor_width"),
    (lambda s: s.set_world({"spectrum": {"kind": "blackbody", "temprature": 5000}}), "temprature", "temperature"),
    (lambda s: mc.spectrum_values({"kind": "sum", "parts": [{"kind": "constant", "valu": 1}]}, [500.0]), "valu", "value"),
])
def test_an_unknown_key_is_rejected_with_a_suggestion(call, key, suggestion):
    with pytest.raises(ValueError, match=f"unknown key '{key}' \\(did you mean '{suggestion}'\\?\\)"):
        call(plane_scene())


def test_keys_of_another_element_type_are_unknown_but_the_add_ons_keys_are_not():
    scene = plane_scene()
    with pytest.raises(ValueError, match="unknown key 'ior'"):
        scene.add_material({"elements": [{"type": "diffuse", "color": [0.5] * 3, "ior": 1.5}]})
    # What the add-on exports: a light's "name", a glossy's ior, a spectral element's colour.
    scene.add_light({"type": "SUN", "name": "Sun", "strength": 1.0, "angle": 0.1, "color": [1, 1, 1], "matrix": np.eye(4)})
    scene.add_material({"name": "m", "elements": [
        {"type": "glossy", "color": [1, 1, 1], "roughness": 0.2, "fresnel": "dielectric", "ior": 1.5, "weight": 0.5},
        {"type": "diffuse", "spectrum": {"kind": "reference", "name": "CC01"}, "color": [1, 1, 1]}]})


# --- recursion without a limit ---------------------------------------------------------------

def test_a_deeply_nested_or_self_containing_sum_is_rejected_not_a_stack_overflow():
    d = {"kind": "constant", "value": 1.0}
    for _ in range(31):
        d = {"kind": "sum", "parts": [d]}
    assert mc.spectrum_values(d, [500.0])[0] == pytest.approx(1.0)  # 32 levels: the limit
    for _ in range(5000):
        d = {"kind": "sum", "parts": [d]}
    with pytest.raises(ValueError, match="nest more than 32"):
        mc.spectrum_values(d, [500.0])
    loop = {"kind": "sum", "parts": []}
    loop["parts"].append({"kind": "sum", "parts": [loop]})
    with pytest.raises(ValueError, match="contains itself"):
        mc.spectrum_values(loop, [500.0])
    with pytest.raises(ValueError, match="'parts' is required"):
        mc.spectrum_values({"kind": "sum"}, [500.0])


# --- non-finite and extreme transforms ------------------------------------------------------

@pytest.mark.parametrize("matrix", [np.full((4, 4), np.nan), translation(1e30, 0, 0), np.zeros((4, 4))])
def test_a_non_finite_far_or_zero_camera_matrix_is_rejected(matrix):
    with pytest.raises(ValueError, match="camera: 'matrix'"):
        plane_scene().set_camera(dict(top_down_camera(), matrix=matrix))


def test_a_lens_and_sensor_that_overflow_are_rejected():
    with pytest.raises(ValueError, match="'lens' must be within"):
        plane_scene().set_camera({"lens": 1e-30, "sensor_width": 1e30, "resolution_x": 4, "resolution_y": 4})
    with pytest.raises(ValueError, match="'sensor_width' must be within"):
        plane_scene().set_camera({"sensor_width": 0.0, "resolution_x": 4, "resolution_y": 4})


@pytest.mark.parametrize("scale", [0.0, 1e-11, np.nan, np.inf, 1e13])
def test_an_unusable_instance_is_skipped_with_a_warning_and_renders(scale):
    # Blender's scale 0 (a common way to hide an object) crashed render() here.
    matrix = np.diag([scale, scale, scale, 1.0])
    scene = plane_scene(matrix)
    assert any("'Plane'" in w and "skipped" in w for w in scene.warnings()), scene.warnings()
    result = scene.render({"samples": 1, "transparent": True})
    assert result["combined"][..., 3].max() == 0.0  # nothing was drawn
    assert result["stats"]["triangles"] == 0


def test_zero_and_all_zero_light_matrices():
    scene = plane_scene()
    with pytest.raises(ValueError, match="'matrix' has a zero-length Z axis"):
        scene.add_light({"type": "SUN", "matrix": np.diag([1.0, 1.0, 0.0, 1.0])})
    with pytest.raises(ValueError, match="'matrix' must be an affine transform"):
        scene.add_light({"type": "POINT", "matrix": np.zeros((4, 4))})
    scene.add_light({"type": "POINT", "matrix": np.diag([0.0, 0.0, 0.0, 1.0])})  # a point needs no direction


# --- unbounded counts -----------------------------------------------------------------------

def test_threads_and_benchmark_repeats_are_bounded():
    scene = plane_scene()
    with pytest.raises(ValueError, match="'threads' must be within 0 to 1024"):
        scene.render({"threads": 100000})
    with pytest.raises(ValueError, match="'threads' must be within 0 to 1024"):
        scene.render({"threads": -1})
    result = scene.render({"samples": 1, "threads": 1024})  # clamped to what the process may run
    assert result["stats"]["threads"] <= 1024
    for repeats in (0, -1):
        with pytest.raises(ValueError, match="'repeats' must be within 1 to 1000"):
            scene.benchmark_rays(repeats=repeats)
        with pytest.raises(ValueError, match="benchmark_path_rays: 'repeats' must be within 1 to 1000"):
            scene.benchmark_path_rays({"samples": 1}, repeats=repeats)
    with pytest.raises(ValueError, match="'resolution_x' x 'resolution_y' x 'samples' must be at most"):
        scene.benchmark_path_rays({"samples": 1 << 22}, repeats=1)
    assert scene.benchmark_path_rays({"samples": 1}, repeats=1)["rays"] > 0
    assert not scene.rendering  # the lock of the logging pass is released


def test_check_render_settings_names_the_key_without_a_scene():
    mc.check_render_settings({"samples": 4, "integrator": "whitted", "max_bounces": 0})
    with pytest.raises(ValueError, match="unknown key 'max_bounce' \\(did you mean 'max_bounces'\\?\\)"):
        mc.check_render_settings({"max_bounce": 4})
    with pytest.raises(ValueError, match="'glossy_bounces' must be within 0 to 1024"):
        mc.check_render_settings({"glossy_bounces": -1})
    with pytest.raises(ValueError, match="'integrator'.*'path' or 'whitted'"):
        mc.check_render_settings({"integrator": "bdpt"})


def mirror_box(settings, glass=False):
    scene = mc.Scene()
    half = 3.0
    v = np.array([[x, y, z] for z in (-half, half) for y in (-half, half) for x in (-half, half)], np.float32)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    t = np.array([tri for a, b, c, d in quads for tri in ((a, b, c), (a, c, d))], np.uint32)
    mirror = scene.add_material({"elements": [{"type": "mirror", "color": [1, 1, 1]}]})
    scene.add_instance(scene.add_mesh("room", v, t), np.eye(4), [mirror])
    if glass:
        g = scene.add_material({"elements": [{"type": "glass", "ior": 1.5}]})
        small = scene.add_mesh("ball", v * 0.2, t)
        for s in (1.0, 0.5):
            scene.add_instance(small, np.diag([s, s, s, 1.0]), [g])
    scene.add_light({"type": "POINT", "matrix": translation(1, 1, 1), "energy": 100.0})
    scene.set_camera({"type": "PERSP", "matrix": translation(0, 0, 2), "resolution_x": 8, "resolution_y": 8})
    return scene.render(dict({"samples": 1}, **settings))


@pytest.mark.parametrize("glass", [False, True])
def test_a_huge_max_depth_in_a_closed_mirror_box_terminates_with_a_warning(glass):
    # The Whitted integrator recurses once per specular bounce: its depth is capped and warned of.
    start = time.monotonic()
    result = mirror_box({"integrator": "whitted", "max_depth": 1024}, glass)
    assert time.monotonic() - start < 60
    assert any("max_depth 1024" in w for w in result["warnings"]), result["warnings"]
    assert_finite(result)
    with pytest.raises(ValueError, match="'max_depth' must be within 0 to 1024"):
        mirror_box({"integrator": "whitted", "max_depth": 1025})
    if glass:  # glass inside glass doubles the rays per bounce: the per-sample budget cuts them
        assert result["stats"]["truncated_rays"] > 0
        assert any("cut" in w for w in result["warnings"])


@pytest.mark.parametrize("glass", [False, True])
def test_the_path_integrator_ends_every_bounce_cap_at_1024_in_a_closed_mirror_box(glass):
    # A loop, not a recursion: every cap at its largest value ends (a white mirror never loses
    # energy, so only the caps end the path) in bounded time, with a finite image.
    caps = {k: 1024 for k in ("max_bounces", "glossy_bounces", "transmission_bounces", "diffuse_bounces",
                              "transparent_max_bounces", "min_light_bounces")}
    start = time.monotonic()
    result = mirror_box(dict(caps, samples=2), glass)
    assert time.monotonic() - start < 60
    assert_finite(result)
    assert result["stats"]["secondary_rays"] >= 64 * 2 * 1000  # the caps were reached, not skipped
    for key in caps:
        with pytest.raises(ValueError, match=f"'{key}' must be within 0 to 1024"):
            mirror_box(dict(caps, **{key: 1025}))


def test_composite_with_more_emission_lines_than_it_holds_keeps_the_strongest_with_a_warning():
    scene = plane_scene()
    for i in range(1, 13):
        scene.add_light({"type": "SUN", "matrix": np.eye(4), "strength": 0.5, "spectrum": {"kind": "illuminant", "name": f"F{i}"}})
    film = scene.add_material({"elements": [{"type": "thin_film", "preset": "soap_film_400nm"}]})
    v, t = quad_arrays(2.0, z=0.1)
    scene.add_instance(scene.add_mesh("film", v, t), np.eye(4), [film])
    result = scene.render({"samples": 1, "spectral": {"representation": "composite", "fourier_terms": 8, "max_spikes": 4}})
    assert any("emission lines" in w and "left out" in w for w in result["warnings"]), result["warnings"]
    assert "composite M=8 + 4 spikes" == result["stats"]["spectral"]
    assert_finite(result)
    with pytest.raises(ValueError, match="'max_spikes' must be within 0 to 256"):
        scene.render({"spectral": {"representation": "composite", "max_spikes": 1000}})


# --- concurrency: a Scene is locked while it renders ------------------------------------------

def slow_render(scene, stop):
    return scene.render({"samples": 1 << 20, "tile_size": 4096}, cancel=stop.is_set)


def test_edits_and_a_second_render_from_another_thread_raise_while_rendering():
    scene = plane_scene()
    stop, outcome = threading.Event(), {}
    thread = threading.Thread(target=lambda: outcome.update(result=slow_render(scene, stop)))
    thread.start()
    try:
        while not scene.rendering:
            time.sleep(0.001)
        edits = [lambda: scene.add_light(SUN), lambda: scene.set_world({"color": [1, 1, 1]}),
                 lambda: scene.set_camera(top_down_camera()), lambda: scene.add_material({"elements": []}),
                 lambda: scene.add_mesh("m", *quad_arrays()), lambda: scene.add_instance(0, np.eye(4)),
                 lambda: scene.render(), lambda: scene.benchmark_rays(repeats=1)]
        for edit in edits:
            with pytest.raises(RuntimeError, match="rendering"):
                edit()
        assert scene.warnings() is not None  # reading is allowed
    finally:
        stop.set()
        thread.join()
    assert outcome["result"]["cancelled"]
    scene.add_light(SUN)  # unlocked once render() returned
    assert not scene.rendering


def test_a_progress_callback_that_edits_the_scene_gets_a_clear_error():
    scene = plane_scene()
    with pytest.raises(RuntimeError, match="add_light: the scene is rendering"):
        scene.render({"samples": 1}, progress=lambda done, total: scene.add_light(SUN))
    scene.add_light(SUN)


# --- cancel inside a tile; exceptions of callbacks ------------------------------------------

def test_cancel_stops_inside_one_huge_tile():
    scene = plane_scene(resolution_x=64, resolution_y=64)
    start = time.monotonic()
    result = scene.render({"samples": 1 << 24, "tile_size": 4096},
                          cancel=lambda: time.monotonic() - start > 0.3)
    assert result["cancelled"] and time.monotonic() - start < 10
    assert_finite(result)


def test_a_keyboard_interrupt_in_cancel_propagates_as_keyboard_interrupt():
    def cancel():
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        plane_scene().render({"samples": 4}, cancel=cancel)
    with pytest.raises(TypeError, match="'progress' must be callable"):
        plane_scene().render({"samples": 1}, progress=5)


# --- overflow to inf --------------------------------------------------------------------------

@pytest.mark.parametrize("call, message", [
    (lambda s: s.add_material({"elements": [{"type": "emission", "strength": 1e19, "weight": 1e6}]}), "'strength' x 'weight'"),
    (lambda s: s.add_light({"type": "SUN", "strength": 1e15, "color": [1e10, 1, 1]}), "'strength' x 'color'"),
    (lambda s: s.set_world({"color": [1e15, 1, 1], "strength": 1e15}), "'strength' x 'color'"),
    (lambda s: s.set_world({"spectrum": {"kind": "tabulated", "wavelengths_nm": [400, 700], "values": [1e300, 1]}}),
     "'values' values must be finite and within"),
    (lambda s: s.add_material({"elements": [{"type": "conductor", "n": 1e30}]}), "n and k within 0 to 1000"),
    (lambda s: s.add_material({"elements": [{"type": "thin_film", "layers": [], "substrate": "Au", "ambient": 1e-30}]}),
     "'ambient' must be a non-absorbing index within 0.01"),
])
def test_products_that_overflow_are_rejected(call, message):
    with pytest.raises(ValueError, match=message):
        call(plane_scene())


def test_bright_samples_are_clamped_and_counted_with_a_warning():
    scene = plane_scene()
    scene.add_light({"type": "POINT", "matrix": translation(0, 0, 1e-6), "energy": 9e19})
    result = scene.render({"samples": 1})
    assert_finite(result)
    if result["stats"]["clamped_samples"]:
        assert any("clamped" in w for w in result["warnings"])


def test_the_math_functions_reject_nan_and_nonsense():
    with pytest.raises(ValueError, match="eta must be positive"):
        mc.fresnel_dielectric(0.5, -1.0)
    with pytest.raises(ValueError, match="rgb must be finite"):
        mc.jakob_hanika_coefficients([np.nan, 0.5, 0.5])
    with pytest.raises(ValueError, match="'wavelengths_nm' must be finite"):
        mc.spectrum_values({"kind": "constant", "value": 1.0}, [np.nan])
    # numpy's own text ("could not convert string to float: ''") named no argument.
    with pytest.raises(ValueError, match="^angle_rad must be a number or an array of numbers"):
        mc.thin_film_transmittance([500.0], "", [{"n": 1.5, "thickness_nm": 100.0}], 1.5)


# --- accepted nonsense ------------------------------------------------------------------------

@pytest.mark.parametrize("call, message", [
    (lambda s: s.set_camera({"sensor_width": -1.0}), "'sensor_width' must be within 0.001 to 1e\\+06"),
    (lambda s: s.add_material({"elements": [{"type": "diffuse", "color": [1.5, 0.5, 0.5]}]}), "'color' components must be within 0 to 1"),
    (lambda s: s.add_material({"elements": [{"type": "diffuse", "color": [0.5] * 7}]}), "exactly 3 components"),
    (lambda s: s.render({"transparent": "no"}), "'transparent' must be True or False"),
    (lambda s: s.render({"region": [100, 100, 200, 200]}), "'region' .* lies outside the 8 x 8 image"),
    (lambda s: s.render({"spectral": {"samples": 0}}), "'samples' must be within 1 to 416"),
    (lambda s: s.render({"spectral": {"lambda_min_nm": 500, "lambda_max_nm": 500.0001}}), "at least 1 nm above 'lambda_min_nm'"),
    (lambda s: s.set_world({"spectrum": {"kind": "csv", "path": "/tmp/a\0b.csv"}}), "'path' contains a NUL character"),
])
def test_nonsense_is_rejected_naming_the_key(call, message):
    with pytest.raises(ValueError, match=message):
        call(plane_scene())


def test_material_slots_beyond_the_objects_use_the_last_slot_with_a_warning():
    scene = mc.Scene()
    v, t = quad_arrays(4.0)
    red = scene.add_material({"elements": [{"type": "diffuse", "color": [1, 0, 0]}]})
    green = scene.add_material({"elements": [{"type": "diffuse", "color": [0, 1, 0]}]})
    mesh = scene.add_mesh("plane", v, t, material_indices=np.array([7, 7], np.uint32))
    scene.add_instance(mesh, np.eye(4), [red, green], name="Quad")
    scene.add_light(SUN)
    scene.set_camera(top_down_camera(size=4))
    assert any("slot 7" in w and "last slot" in w for w in scene.warnings()), scene.warnings()
    pixel = scene.render({"samples": 1})["combined"][2, 2]
    assert pixel[1] > 0 and pixel[0] == 0  # the last slot (green), as Blender clamps it


def test_arrays_are_read_only_after_add_mesh_and_indices_are_checked_again():
    scene = mc.Scene()
    storage = np.zeros(9, np.uint32)
    triangles = storage[:6].reshape(2, 3)
    triangles[:] = [[0, 1, 2], [0, 2, 3]]
    v, _ = quad_arrays(4.0)
    scene.add_instance(scene.add_mesh("plane", v, triangles), np.eye(4))
    scene.add_light(SUN)
    scene.set_camera(top_down_camera(size=4))
    with pytest.raises(ValueError, match="read-only"):
        triangles[0, 0] = 9
    storage[1] = 10 ** 6  # through the base array: the render checks again instead of reading out of bounds
    with pytest.raises(ValueError, match="vertex index 1000000 .* changed after add_mesh"):
        scene.render({"samples": 1})


# --- unclear messages -------------------------------------------------------------------------

def test_csv_messages_say_what_is_wrong(tmp_path):
    bad = tmp_path / "latin1.csv"
    bad.write_bytes("wavelength_nm,valeur\n400,1\n500,2\n# \xe9t\xe9\n".encode("latin-1"))
    with pytest.raises(ValueError, match="latin1.csv:4: not UTF-8 text"):
        mc.read_csv(str(bad))
    with pytest.raises(ValueError, match="it is a directory"):
        mc.read_csv(str(tmp_path))
    with pytest.raises(ValueError, match="NUL character"):
        mc.read_csv(str(tmp_path) + "/a\0b")
    with pytest.raises(ValueError, match="not a regular file"):
        mc.read_csv("/dev/zero")
    huge = tmp_path / "huge.csv"
    with open(huge, "wb") as stream:
        stream.truncate(65 << 20)
    start = time.monotonic()
    with pytest.raises(ValueError, match="larger than 64 MiB"):
        mc.read_csv(str(huge))
    assert time.monotonic() - start < 1.0  # the size is checked before reading


def test_an_impossible_frame_is_named_not_std_bad_alloc():
    with pytest.raises(ValueError, match="at most 65536 per side and 268435456 pixels"):
        plane_scene().set_camera({"resolution_x": 65536, "resolution_y": 32768})


# --- camera issue 14, HDR worlds, AO, farm keys: read with ranges, named when wrong -----------

def camera_with(**keys):
    return lambda s: s.set_camera(dict(top_down_camera(size=8), **keys))


def zero_scale(height=3.0):
    m = translation(0, 0, height)
    m[:3, :3] = 0.0
    return m


@pytest.mark.parametrize("call, message", [
    (camera_with(use_dof=True, aperture_fstop=0.0), "'aperture_fstop' must be within 1e-05 to 1e\\+06"),
    (camera_with(aperture_blades=17), "'aperture_blades' must be within 0 to 16"),
    (camera_with(use_dof=True, focus_distance=-1.0), "'focus_distance' must be within 1e-06 to 1e\\+30"),
    (camera_with(aperture_ratio=float("inf")), "'aperture_ratio' must be a finite number"),
    (camera_with(type="PANO", fisheye_fov=float("nan")), "'fisheye_fov' must be a finite number"),
    (camera_with(type="PANO", latitude_min=2.0), "'latitude_min' must be within -1.5708 to 1.5708"),
    (camera_with(type="PANO", fisheye_polynomial_k4=1e7), "'fisheye_polynomial_k4' must be within -1e\\+06 to 1e\\+06"),
    (camera_with(type="PANO", panorama_type="CUBE"), "'panorama_type' must be EQUIRECTANGULAR"),
    (camera_with(aperture_fstp=2.0), "unknown key 'aperture_fstp' \\(did you mean 'aperture_fstop'\\?\\)"),
    (camera_with(shutter_curve=[0.5, float("nan")]), "'shutter_curve' entries must be finite numbers within 0 to 1e\\+06 \\(entry 1"),
    (camera_with(shutter_curve=[0.0, 0.0]), "'shutter_curve'.*zero everywhere"),
    (camera_with(shutter_curve="flat"), "'shutter_curve' must be a list"),
    (camera_with(motion=[translation(0, 0, 3)]), "'motion': needs 2 to 129 motion keys \\(got 1\\)"),
    (camera_with(motion=[translation(0, 0, 3)] * 130), "'motion': needs 2 to 129 motion keys \\(got 130\\)"),
    (camera_with(motion=[translation(0, 0, 3), np.full((4, 4), np.nan)]), "'motion' key 1: entries must be finite"),
    (camera_with(motion=[translation(0, 0, 3), translation(1e30, 0, 3)]), "'motion' key 1: entries must be finite"),
    (camera_with(motion=[translation(0, 0, 3), zero_scale()]), "'motion' key 1 has a zero-length or degenerate axis"),
    (lambda s: s.render({"world_map_resolution": 16385}), "'world_map_resolution' must be within 0 to 16384"),
    (lambda s: s.render({"world_map_resolution": 64.0}), "'world_map_resolution' must be an integer"),
    (lambda s: s.render({"ao_distance": -1.0}), "'ao_distance' must not be negative"),
    (lambda s: s.render({"frame": 2 ** 31}), "'frame' must be within -2147483648 to 2147483647"),
    (lambda s: s.render({"frame": 1.5}), "'frame' must be an integer"),
    (lambda s: s.add_material({"elements": [{"type": "transparent", "color": [1.5, 1, 1]}]}), "'color' components must be within 0 to 1"),
    (lambda s: s.add_material({"elements": [{"type": "transparent", "roughness": 0.5}]}), "unknown key 'roughness'"),
])
def test_new_keys_are_range_checked_naming_the_key(call, message):
    with pytest.raises(ValueError, match=message):
        call(plane_scene())


def test_every_camera_effect_at_the_ends_of_its_range_renders_finite():
    ends = [dict(use_dof=True, aperture_fstop=1e-5, focus_distance=1e-6, aperture_blades=16, aperture_ratio=1e3),
            dict(use_dof=True, aperture_fstop=1e6, focus_distance=1e30, aperture_rotation=-2 * np.pi, aperture_ratio=1e-3),
            dict(type="PANO", panorama_type="EQUIRECTANGULAR", latitude_min=-np.pi / 2, latitude_max=np.pi / 2,
                 longitude_min=-2 * np.pi, longitude_max=2 * np.pi, matrix=translation(0, 0, 3)),
            dict(type="PANO", panorama_type="FISHEYE_LENS_POLYNOMIAL", fisheye_fov=10 * np.pi,
                 **{f"fisheye_polynomial_k{i}": (-1) ** i * 1e6 for i in range(5)}, matrix=translation(0, 0, 3)),
            dict(type="PANO", panorama_type="FISHEYE_EQUISOLID", fisheye_lens=1e-3, fisheye_fov=1e-3, matrix=translation(0, 0, 3)),
            dict(motion=[translation(0, 0, 3), translation(0.5, 0, 3)], shutter_curve=[0.0, 1e6, 0.0])]
    for keys in ends:
        scene = plane_scene(**keys)
        assert_finite(scene.render({"samples": 2, "passes": ["AO", "Depth"], "ao_distance": 1e12}))


def test_object_motion_keys_are_finite_or_rejected_and_a_scale_0_key_renders_still():
    scene = mc.Scene()
    v, t = quad_arrays(4.0)
    mesh = scene.add_mesh("plane", v, t)
    with pytest.raises(ValueError, match="instance motion key 1: entries must be finite"):
        scene.add_instance(mesh, np.eye(4), [], name="P", motion=[np.eye(4), np.full((4, 4), np.inf)])
    with pytest.raises(ValueError, match="instance motion: needs 2 to 129 motion keys \\(got 1\\)"):
        scene.add_instance(mesh, np.eye(4), [], name="P", motion=[np.eye(4)])
    with pytest.raises(ValueError, match="motion_vertices: expected shape \\(steps, 4, 3\\) with 2 to 129 steps"):
        scene.add_mesh("plane", v, t, motion_vertices=np.stack([v] * 130))
    # Blender's "animate the scale to 0 to hide it", inside the shutter: rendered without blur.
    scene.add_instance(mesh, np.eye(4), [], name="Hiding", motion=[np.eye(4), np.diag([0.0, 0.0, 0.0, 1.0])])
    scene.add_light(SUN)
    scene.set_camera(top_down_camera(size=8, scale=8.0))
    assert any("object 'Hiding': motion key 1 has a zero-scale" in w for w in scene.warnings())
    result = scene.render({"samples": 2, "transparent": True})
    assert_finite(result)
    assert np.all(result["combined"][..., 3] == 1.0)  # the plane, still, covers the frame


def test_a_nearly_black_light_spectrum_is_named_when_its_normalisation_overflows():
    # Found by `make fuzz` seed 2 (#21240): a spectrum of luminance ~1e-40 is scaled to luminance
    # 1 past the emission limit; the message named 'color', which that light does not have.
    black = {"kind": "rgb", "rgb": [1e-40] * 3, "method": "jakob_hanika", "type": "illuminant"}
    with pytest.raises(ValueError, match="'energy' x 'spectrum' exceeds 1e\\+20 .*luminance"):
        plane_scene().add_light({"type": "POINT", "matrix": np.eye(4), "energy": 100.0, "spectrum": black})
