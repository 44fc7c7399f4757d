"""The core's passes beyond Combined (core/render/passes.h): data passes against closed forms,
Cryptomatte ranks and IDs, the complete spectral EXR's colour in every mode (read back with
oiiotool), and bad input that must leave the other passes intact."""
import json
import pathlib
import shutil
import sys

import numpy as np
import pytest

import morpho_core
from render_scenes import gold_bug_scene, quad_arrays, rotation_x, translation, uv_sphere

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python_addon"))
sys.path.insert(0, str(ROOT / "tests" / "blender"))
from exr_channels import read_exr_channels  # noqa: E402  (oiiotool: an independent reader)
from morpho.export import passes as addon_passes  # noqa: E402

DATA = ["Depth", "Mist", "Position", "Normal", "UV", "IndexOB", "IndexMA", "Vector"]
CENTRE = (0.5 + 1 / 2048, 0.5 - 1 / 2048)  # Cycles' first-sample point in a pixel (x right, y down)


def plane_scene(camera, flip=False, uvs=True, pass_index=4, object_id=3):
    """A 20 m square at z = 0 (facing +Z, or -Z when flipped) with UV = (x, y) / 20 + 0.5."""
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(10.0)
    if flip:
        triangles = triangles[:, ::-1].copy()
    corners = vertices[triangles.reshape(-1)]
    corner_uvs = (corners[:, :2] / 20.0 + 0.5).astype(np.float32) if uvs else None
    mesh = scene.add_mesh("plane", vertices, triangles, corner_uvs=corner_uvs)
    material = scene.add_material({"name": "Paint", "pass_index": pass_index,
                                   "elements": [{"type": "diffuse", "color": [0.5] * 3}]})
    scene.add_instance(mesh, np.eye(4), [material], object_id=object_id, name="Plane")
    scene.set_world({"color": [0.1, 0.1, 0.1], "strength": 1.0})
    scene.set_camera(camera)
    return scene


def ortho_down(size=8, scale=4.0):
    return {"type": "ORTHO", "matrix": translation(0.3, -0.2, 3.0), "ortho_scale": scale,
            "resolution_x": size, "resolution_y": size, "clip_start": 0.01, "clip_end": 100.0}


def persp_down(width=12, height=8):
    return {"type": "PERSP", "matrix": translation(0.0, 0.0, 3.0), "lens": 20.0,
            "resolution_x": width, "resolution_y": height, "clip_start": 0.01, "clip_end": 100.0}


MIST = {"start": 1.0, "depth": 4.0, "falloff": 2.0}


def test_data_passes_of_a_plane_seen_from_above_are_its_closed_forms():
    size, scale = 8, 4.0
    result = plane_scene(ortho_down(size, scale)).render(
        {"samples": 4, "passes": DATA, "mist": MIST, "filter_width": 0.0})
    p = result["passes"]
    assert set(p) == set(DATA) and all(p[n].dtype == np.float32 for n in DATA)
    assert np.allclose(p["Depth"], 3.0, atol=1e-6)               # along the view axis
    assert np.allclose(p["Mist"], ((3.0 - 1.0) / 4.0) ** 2)       # orthographic: the axis distance
    assert np.allclose(p["Normal"], [0, 0, 1], atol=1e-6)
    assert p["IndexOB"].min() == 3 and p["IndexMA"].max() == 4
    assert not p["Vector"].any()
    # Position: the pixel's sample point (rows from the top) on the plane; UV follows it.
    cols, rows = np.meshgrid(np.arange(size), np.arange(size))
    pixel = scale / size
    x = 0.3 - scale / 2 + (cols + CENTRE[0]) * pixel
    y = -0.2 + scale / 2 - (rows + CENTRE[1]) * pixel
    assert np.allclose(p["Position"][..., 0], x, atol=1e-5) and np.allclose(p["Position"][..., 1], y, atol=1e-5)
    assert np.allclose(p["UV"][..., 0], x / 20 + 0.5, atol=1e-5) and np.allclose(p["UV"][..., 2], 1.0)


def test_perspective_depth_is_along_the_axis_and_mist_is_euclidean():
    camera = persp_down()
    result = plane_scene(camera).render({"samples": 1, "passes": ["Depth", "Mist", "Position"], "mist": MIST,
                                         "filter_width": 0.0})  # Mist averages samples: put them at the centre
    p = result["passes"]
    assert np.allclose(p["Depth"], 3.0, atol=1e-5)  # Cycles' camera_z_depth, not the ray length
    distance = np.linalg.norm(p["Position"] - np.array([0.0, 0.0, 3.0]), axis=-1, keepdims=True)
    assert distance.max() > 3.5                     # the corners are far off the axis
    assert np.allclose(p["Mist"], np.clip((distance - 1.0) / 4.0, 0, 1) ** 2, atol=1e-5)


def test_back_faces_turn_their_normal_to_the_viewer_and_misses_read_as_cycles():
    flipped = plane_scene(ortho_down(), flip=True, uvs=False).render({"samples": 2, "passes": ["Normal", "UV"]})
    assert np.allclose(flipped["passes"]["Normal"], [0, 0, 1], atol=1e-6)
    assert not flipped["passes"]["UV"].any()  # no UV map: 0, as Cycles
    camera = dict(ortho_down(), matrix=translation(0.0, 0.0, 3.0) @ np.diag([1.0, -1.0, -1.0, 1.0]))  # looking up
    missed = plane_scene(camera).render({"samples": 2, "passes": ["Depth", "Mist", "Normal", "IndexOB"]})["passes"]
    assert np.all(missed["Depth"] == 1e10) and np.all(missed["Mist"] == 1.0)
    assert not missed["Normal"].any() and not missed["IndexOB"].any()


def two_quads_scene(width=16, height=8):
    """Two unit-wide quads side by side, 'Left' and 'Right' (a child of asset 'Rig'), the seam
    between them through the middle of a pixel column."""
    scene = morpho_core.Scene()
    materials = [scene.add_material({"name": n, "elements": [{"type": "diffuse", "color": [0.5] * 3}]})
                 for n in ("Red", "Green")]
    seam = 0.25 * 2.0 / width  # 1/4 pixel right of a pixel boundary (the view is 2 m wide)
    for i, (name, asset) in enumerate((("Left", ""), ("Right", "Rig"))):
        x0, x1 = (-1.5, seam) if i == 0 else (seam, 1.5)
        vertices = np.array([(x0, -1.5, 0), (x1, -1.5, 0), (x1, 1.5, 0), (x0, 1.5, 0)], np.float32)
        mesh = scene.add_mesh(name, vertices, np.array([[0, 1, 2], [0, 2, 3]], np.uint32))
        scene.add_instance(mesh, np.eye(4), [materials[i]], object_id=i + 1, name=name, asset_name=asset)
    scene.set_world({"color": [0, 0, 0], "strength": 1.0})
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 3), "ortho_scale": 2.0,
                      "resolution_x": width, "resolution_y": height, "clip_start": 0.01, "clip_end": 100.0})
    return scene


def test_cryptomatte_ranks_coverage_by_name_hash():
    result = two_quads_scene().render({"samples": 64, "passes": ["CryptoObject", "CryptoMaterial", "CryptoAsset"],
                                       "cryptomatte_levels": 3})
    p = result["passes"]
    assert sorted(p) == ["CryptoAsset00", "CryptoAsset01", "CryptoMaterial00", "CryptoMaterial01",
                         "CryptoObject00", "CryptoObject01"]
    first = p["CryptoObject00"]
    left, right = morpho_core.cryptomatte_id("Left"), morpho_core.cryptomatte_id("Right")
    ids = set(np.unique(first[..., [0, 2]]))
    assert ids <= {0.0, left, right} and left in ids and right in ids
    # Every pixel is covered: the ranks' coverage sums to one, highest first.
    coverage = first[..., 1] + first[..., 3] + p["CryptoObject01"][..., 1]
    assert np.allclose(coverage, 1.0, atol=1e-6) and np.all(first[..., 1] >= first[..., 3])
    seam = (first[..., 3] > 0).any(axis=0)
    assert seam.sum() == 1                         # one column holds both quads
    assert np.allclose(first[:, seam, 1], 0.75, atol=0.05)  # 3/4 of it is the quad on its side
    # Asset: the right quad belongs to "Rig"; the left one is its own asset.
    assert morpho_core.cryptomatte_id("Rig") in p["CryptoAsset00"][..., 0]
    manifests = {k: json.loads(v) for k, v in result["cryptomatte"].items()}
    assert manifests["CryptoObject"] == {"Left": "%08x" % morpho_core.cryptomatte_hash("Left"),
                                         "Right": "%08x" % morpho_core.cryptomatte_hash("Right")}
    assert set(manifests["CryptoMaterial"]) == {"Red", "Green"} and set(manifests["CryptoAsset"]) == {"Left", "Rig"}


def test_cryptomatte_follows_instance_edits():
    # The viewport's edits (update_instance, remove_instance) on a prepared scene: the asset name
    # of an updated instance, and no name for a removed instance's id.
    scene = two_quads_scene()
    settings = {"samples": 4, "passes": ["CryptoObject", "CryptoAsset"]}
    scene.render(settings)
    scene.update_instance(1, 1, np.eye(4), [1], object_id=2, name="Right", asset_name="Rig2")
    manifests = {k: json.loads(v) for k, v in scene.render(settings)["cryptomatte"].items()}
    assert set(manifests["CryptoAsset"]) == {"Left", "Rig2"}
    scene.remove_instance(0)
    result = scene.render(settings)
    manifests = {k: json.loads(v) for k, v in result["cryptomatte"].items()}
    assert set(manifests["CryptoObject"]) == {"Right"} and set(manifests["CryptoAsset"]) == {"Rig2"}
    assert morpho_core.cryptomatte_id("Rig2") in result["passes"]["CryptoAsset00"][..., 0]


def test_passes_leave_combined_unchanged():
    plain = gold_bug_scene(24, 16).render({"samples": 4})
    with_passes = gold_bug_scene(24, 16).render({"samples": 4, "passes": DATA + ["CryptoObject"]})
    assert np.array_equal(plain["combined"], with_passes["combined"])


def spectral_xyz(path):
    """XYZ per pixel of a spectral EXR read by oiiotool: sum over channels of the value times
    the CIE 1931 CMFs integrated over the channel's bin (the file's morphoSpectrumBins)."""
    channels = read_exr_channels(path)
    names = sorted((n for n in channels if n.startswith("S0.")), key=lambda n: float(n[3:-2].replace(",", ".")))
    wavelengths = np.array([float(n[3:-2].replace(",", ".")) for n in names])
    width = wavelengths[1] - wavelengths[0]
    grid = {"lambda_min_nm": float(wavelengths[0] - width / 2), "lambda_max_nm": float(wavelengths[-1] + width / 2),
            "n": len(names)}
    weights = np.asarray(morpho_core.xyz_weights(grid["lambda_min_nm"], grid["lambda_max_nm"], grid["n"]))
    bands = np.stack([channels[n] for n in names], -1)
    return bands @ weights.reshape(3, -1).T, channels


needs_oiiotool = pytest.mark.skipif(shutil.which("oiiotool") is None, reason="oiiotool (openimageio-tools) missing")


@needs_oiiotool
@pytest.mark.parametrize("mode,representation", [("hybrid", "sampled"), ("spectral", "sampled"), ("rgb", "sampled"),
                                                 ("rgb_integrated", "sampled"), ("hybrid", "hero"),
                                                 ("hybrid", "composite")])
def test_complete_spectral_exr_has_combineds_xyz_in_every_mode(tmp_path, mode, representation):
    path = tmp_path / "bug.exr"
    result = gold_bug_scene(20, 16).render({"samples": 2, "mode": mode, "spectral_exr": str(path),
                                            "spectral": {"representation": representation, "samples": 8}})
    xyz_file, channels = spectral_xyz(path)
    combined = np.stack([channels[c] for c in "RGB"], -1)
    assert np.allclose(combined, result["combined"][..., :3], rtol=1e-6, atol=0)  # oiiotool prints ~7 digits
    xyz_combined = np.asarray(morpho_core.xyz_from_linear_srgb(combined))
    relative = np.abs(xyz_file - xyz_combined).max(-1) / np.abs(xyz_combined).max(-1)
    assert relative.max() < 1e-3, f"{mode}/{representation}: worst pixel {relative.max():.2e}"
    stats = result["stats"]
    assert stats["spectral_exr_rgb_correction"] < 0.05   # the upsampled RGB part was already close
    if representation == "sampled":                       # the file's bins are the basis's own
        assert stats["spectral_exr_spectral_correction"] < 1e-4
    assert "morphoSpectrumContent" in "".join(read_info(path))


def read_info(path):
    import subprocess
    return subprocess.run(["oiiotool", "--info", "-v", str(path)], capture_output=True, text=True, check=True).stdout


@needs_oiiotool
def test_spectral_part_layout_keeps_the_part_only(tmp_path):
    path = tmp_path / "part.exr"
    result = gold_bug_scene(16, 12).render({"samples": 2, "spectral_exr": str(path), "spectral_exr_content": "spectral_part"})
    xyz_file, channels = spectral_xyz(path)
    # The spectral part alone: its XYZ is that of the hybrid pass, and the RGB ground is empty.
    spectral = np.asarray(morpho_core.xyz_from_linear_srgb(result["spectral_part"]))
    assert np.allclose(xyz_file, spectral, rtol=1e-4, atol=1e-6)
    assert not xyz_file[result["spectral_mask"] == 0].any()
    assert "spectral_part" in read_info(path)


def test_bad_pass_input_is_reported_and_the_rest_renders(tmp_path):
    scene = two_quads_scene()
    with pytest.raises(ValueError, match="unknown pass 'Zdepth'.*Depth"):
        scene.render({"passes": ["Zdepth"]})
    with pytest.raises(ValueError, match="falloff"):
        scene.render({"passes": ["Mist"], "mist": {"falloff": 0.0}})
    with pytest.raises(ValueError, match="filter_width"):
        scene.render({"filter_width": -1.0})
    result = scene.render({"samples": 2, "passes": ["Depth", "CryptoObject", "DiffDir"], "cryptomatte_levels": 0,
                           "integrator": "whitted",  # which writes no light passes
                           "spectral_exr": "/proc/morpho_unwritable.exr"})
    text = " | ".join(result["warnings"])
    assert "Cryptomatte with 0 levels" in text and "light passes (DiffDir)" in text
    assert "cannot write '/proc/morpho_unwritable.exr'" in text
    assert list(result["passes"]) == ["Depth"] and np.allclose(result["passes"]["Depth"], 3.0)
    assert result["combined"][..., 3].min() == 1.0


def test_index_passes_of_objects_with_index_zero_say_why_they_are_black():
    result = plane_scene(ortho_down(), pass_index=0, object_id=0).render({"samples": 1, "passes": ["IndexOB", "IndexMA"]})
    assert not result["passes"]["IndexOB"].any()
    assert any("Object Index pass is 0 everywhere" in w for w in result["warnings"])
    assert any("Material Index pass is 0 everywhere" in w for w in result["warnings"])


def test_the_addons_pass_table_is_the_cores():
    core = {name: (ids, light) for name, ids, _, light in morpho_core.pass_catalogue()}
    for _, name, ids, _ in addon_passes.DATA_PASSES + addon_passes.LIGHT_PASSES:
        assert core[name][0] == ids, name
    assert all(core[name][1] for _, name, _, _ in addon_passes.LIGHT_PASSES)
    for _, name in addon_passes.CRYPTOMATTE_PASSES:
        assert core[name][0] == "rgba"


def smooth_instances_scene(size=48):
    """Coarse smooth spheres under rotated, non-uniformly scaled and mirrored transforms (their
    normal matrices are not rotations), one emission-only, on a tilted quad seen at grazing angles:
    silhouettes where Cycles' valid-reflection bend turns the Normal pass."""
    scene = morpho_core.Scene()
    vertices, triangles, normals = uv_sphere(1.0, rings=6, segments=10)
    sphere = scene.add_mesh("sphere", vertices, triangles, corner_normals=normals)
    paint = scene.add_material({"name": "Paint", "elements": [{"type": "diffuse", "color": [0.5] * 3}]})
    gloss = scene.add_material({"name": "Gloss", "elements": [{"type": "glossy", "color": [0.9] * 3, "roughness": 0.2,
                                                               "fresnel": "none"}]})
    lamp = scene.add_material({"name": "Lamp", "elements": [{"type": "emission", "color": [1.0] * 3, "strength": 1.0}]})
    for i, (scale, material) in enumerate((((1.7, 0.6, 1.1), paint), ((-0.8, 1.3, 0.9), gloss), ((0.7, 0.7, 1.6), lamp))):
        placement = translation(-2.2 + 2.2 * i, 0.3 * i, 0.0) @ rotation_x(0.4 + 0.5 * i) @ np.diag(scale + (1.0,))
        scene.add_instance(sphere, placement, [material], name=f"Sphere{i}")
    ground, quad = quad_arrays(6.0, z=-1.2)
    scene.add_instance(scene.add_mesh("ground", ground, quad), rotation_x(0.15), [paint], name="Ground")
    scene.set_world({"color": [0.2, 0.2, 0.2], "strength": 1.0})
    scene.set_camera({"type": "PERSP", "matrix": translation(0.0, -9.0, 0.2) @ rotation_x(np.pi / 2), "lens": 30.0,
                      "resolution_x": size, "resolution_y": size // 2, "clip_start": 0.01, "clip_end": 100.0})
    return scene


def test_data_passes_from_the_integrators_camera_hit_are_their_own():
    # The path integrator hands the data passes its SurfacePoint's normals of the camera hit
    # (render/camera_hit_normals.h); the Whitted integrator does not, so there they look the
    # triangle up themselves. The camera rays are the same, so every data pass must be the same
    # floats, grazing hits, mirrored instances and emission-only materials included.
    scene = smooth_instances_scene()
    settings = {"samples": 4, "passes": DATA, "mist": MIST}
    shared = scene.render(dict(settings, integrator="path"))["passes"]
    own = scene.render(dict(settings, integrator="whitted"))["passes"]
    assert (np.abs(shared["Normal"]).sum(axis=-1) > 0).mean() > 0.5  # most of the frame is hit
    for name in DATA:
        assert shared[name].tobytes() == own[name].tobytes(), name
