"""Morpho's export on Blender's real render depsgraph: one Blender process builds every case
(scripts/export_cases.py), the tests check what export_scene produced."""
import math

import numpy as np
import pytest

import harness


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    out = tmp_path_factory.mktemp("export")
    results, _ = harness.run_script("export_cases.py", out)
    results["_dir"] = out
    return results


def case(cases, name):
    result = cases[name]
    assert "error" not in result, result.get("error")
    return result


def arrays(cases, name, mesh_key):
    index = cases[name]["meshes"][mesh_key]["index"]
    with np.load(cases["_dir"] / f"{name}.npz") as data:
        return {k.split("_", 1)[1]: data[k] for k in data.files if k.startswith(f"{index}_")}


def mesh_named(result, name):
    keys = [k for k, m in result["meshes"].items() if m["name"] == name]
    assert len(keys) == 1, (name, list(result["meshes"]))
    return keys[0]


def test_a_geometry_edit_replaces_the_objects_mesh_in_place_with_or_without_modifiers(cases):
    # The Subdivision cube's evaluated mesh moves at each evaluation: its edits must still be
    # one mesh replacement, not a new mesh + an instance update + a removal.
    edits = cases["geometry_edits"]
    assert [(e["object"], e["step"]) for e in edits] == [(o, s) for o in ("Plain", "Modified") for s in range(4)]
    for edit in edits:
        assert len(edit["syncs"]) == 1, edit
        assert edit["syncs"][0] == {"meshes": 1, "removed_meshes": 0, "instances": 0, "moved_instances": 0,
                                    "removed_instances": 0}, edit


def test_modifiers_are_applied_at_render_levels(cases):
    result = case(cases, "modifiers")
    (mesh,) = result["meshes"].values()
    assert mesh["num_triangles"] == 6 * 16 * 2   # render_levels 2, not the viewport's 1
    assert mesh["vertices"] == ["float32", [mesh["num_vertices"], 3]]
    assert mesh["triangles"] == ["uint32", [mesh["num_triangles"], 3]]


def test_linked_duplicates_share_one_mesh_and_modified_objects_get_their_own(cases):
    result = case(cases, "sharing")
    assert len(result["meshes"]) == 2 and len(result["instances"]) == 3
    by_name = {i["name"]: i for i in result["instances"]}
    assert by_name["A"]["mesh"] == by_name["B"]["mesh"] != by_name["C"]["mesh"]
    assert result["meshes"][by_name["C"]["mesh"]]["num_triangles"] == 24   # array of 2
    assert [row[3] for row in by_name["B"]["matrix"][:3]] == [3.0, 0.0, 0.0]


def test_geometry_nodes_instances_are_exported_with_their_matrices(cases):
    result = case(cases, "geometry_nodes")
    sphere_key = mesh_named(result, "SourceMesh")
    spheres = [i for i in result["instances"] if i["mesh"] == sphere_key]
    positions = sorted(tuple(row[3] for row in i["matrix"][:3]) for i in spheres)
    assert positions == [(-2.0, -2.0, 0.0), (-2.0, 2.0, 0.0), (2.0, -2.0, 0.0), (2.0, 2.0, 0.0)]
    assert all(i["materials"] == ["SourceGreen"] for i in spheres)   # the instanced object's
    carrier = [i for i in result["instances"] if i["mesh"] == mesh_named(result, "CarrierMesh")]
    assert len(carrier) == 1 and len(result["instances"]) == 5  # the hidden source is not drawn


def test_collection_instances_compose_the_instancer_and_object_matrices(cases):
    result = case(cases, "collection_instances")
    assert len(result["meshes"]) == 1
    positions = sorted(tuple(row[3] for row in i["matrix"][:3]) for i in result["instances"])
    assert positions == [(10.0, 0.0, 1.0), (20.0, 0.0, 1.0)]


def test_hidden_and_excluded_objects_are_not_exported(cases):
    result = case(cases, "visibility")
    assert [i["name"] for i in result["instances"]] == ["Visible"]


def test_normals_follow_blenders_shading(cases):
    result = case(cases, "normals")
    flat = arrays(cases, "normals", mesh_named(result, "FlatMesh"))
    assert "corner_normals" not in flat                      # flat: the core uses Ng

    smooth = arrays(cases, "normals", mesh_named(result, "SmoothMesh"))
    corners = smooth["vertices"][smooth["triangles"].reshape(-1)]
    radial = corners / np.linalg.norm(corners, axis=1, keepdims=True)
    assert smooth["corner_normals"].shape == (3 * len(smooth["triangles"]), 3)
    cosines = np.sum(smooth["corner_normals"] * radial, axis=1)
    assert cosines.min() > math.cos(math.radians(3.0))   # vertex normals of a sphere: radial

    mixed = arrays(cases, "normals", mesh_named(result, "MixedMesh"))
    normals = mixed["corner_normals"].reshape(-1, 3, 3)
    v = mixed["vertices"][mixed["triangles"]]
    face = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    face /= np.linalg.norm(face, axis=1, keepdims=True)
    flat_corners = np.all(np.abs(normals - face[:, None, :]).max(axis=2) < 1e-4, axis=1)
    assert 1 <= flat_corners.sum() <= 2          # the one flat face (a triangle or a quad)

    # Morpho sums Blender's vertex-normal formula itself, in a fixed order (Blender's threaded
    # atomic sum varies by an ulp between runs): the same normals within float rounding.
    for name in ("SmoothMesh", "MixedMesh", "NgonMesh", "NgonCylinder"):
        mesh = arrays(cases, "normals", mesh_named(result, name))
        blender = mesh["blender_vertex_normals"][mesh["triangles"].reshape(-1)]
        ours = mesh["corner_normals"]
        if name == "MixedMesh":
            ours, blender = ours.reshape(-1, 3, 3)[~flat_corners], blender.reshape(-1, 3, 3)[~flat_corners]
        assert np.abs(ours - blender).max() < 1e-6, name

    custom = arrays(cases, "normals", mesh_named(result, "CustomMesh"))
    tilted = [0.0, math.sin(0.3), math.cos(0.3)]
    assert np.allclose(custom["corner_normals"], tilted, atol=1e-3)


def test_material_slots_indices_and_uvs(cases):
    result = case(cases, "slots_and_uvs")
    (instance,) = result["instances"]
    assert instance["materials"] == ["SlotA", "SlotB"]
    data = arrays(cases, "slots_and_uvs", instance["mesh"])
    assert data["material_indices"].dtype == np.uint32
    assert sorted(set(data["material_indices"].tolist())) == [0, 1]   # index 5 clamped to 1
    uvs = data["corner_uvs"]
    assert uvs.shape == (3 * len(data["triangles"]), 2) and uvs.min() >= 0.0 and uvs.max() <= 1.0
    assert len(np.unique(uvs, axis=0)) > 4


def test_materials_from_nodes_viewport_colour_and_missing(cases):
    result = case(cases, "materials")
    materials = result["materials"]
    principled = [e["type"] for e in materials["DefaultPrincipled"]["elements"]]
    assert principled == ["principled_diffuse", "glossy"]
    assert materials["NoNodes"]["elements"] == [
        {"type": "diffuse", "color": pytest.approx([0.1, 0.2, 0.3]), "weight": 1.0}]
    by_name = {i["name"]: i for i in result["instances"]}
    assert by_name["Bare"]["materials"] == []       # the core gives it the default grey
    # An Image Texture without an image is compiled like any texture: its image has no path, and
    # the core renders it magenta (as Cycles does) with a warning naming the node.
    assert result["warnings"] == []
    textured = materials["Textured"]
    assert any("color" in e.get("inputs", {}) for e in textured["elements"])
    (image,) = textured["program"]["images"]
    assert image["path"] == "" and "Image Texture" in image["name"]


def test_lights_in_blender_units(cases):
    lights = case(cases, "lights")["lights"]
    by_type = {}
    for light in lights:
        by_type.setdefault(light["type"], []).append(light)
    point = by_type["POINT"][0]
    assert point["energy"] == 123.0 and point["radius"] == pytest.approx(0.3)
    assert point["color"] == pytest.approx([1.0, 0.5, 0.25])
    assert [row[3] for row in point["matrix"][:3]] == pytest.approx([1, 2, 3])
    sun = by_type["SUN"][0]
    assert sun["strength"] == 4.0 and sun["angle"] == pytest.approx(math.radians(2.0))
    spot = by_type["SPOT"][0]
    assert spot["spot_size"] == pytest.approx(math.radians(40)) and spot["spot_blend"] == pytest.approx(0.3)
    shapes = {a["shape"]: (a["size"], a["size_y"]) for a in by_type["AREA"]}
    assert shapes == {"SQUARE": (1.5, 1.5), "DISK": (1.5, 1.5), "RECTANGLE": (1.5, 0.5),
                      "ELLIPSE": (1.5, 0.5)}
    # A light's -Z axis points at its target (the origin) in the exported matrix.
    matrix = np.array(by_type["AREA"][0]["matrix"])
    direction = -matrix[:3, 2]
    assert np.allclose(direction, -matrix[:3, 3] / np.linalg.norm(matrix[:3, 3]), atol=1e-6)
    noded = by_type["POINT"][1]
    assert noded["color"] == pytest.approx([2.0, 2.0, 2.0])   # Emission strength 2 in its tree
    # Blender 3.4's light objects are invisible to camera rays unless Visibility > Camera is on,
    # as Cycles renders them (the lamps still show in reflections).
    assert {light["visible_camera"] for light in lights} == {False}


def test_world_from_nodes_and_from_colour(cases):
    world = case(cases, "world")["world"]
    assert world["color"] == pytest.approx([0.2, 0.3, 0.4]) and world["strength"] == 2.0
    plain = case(cases, "world_without_nodes")["world"]
    assert plain["color"] == pytest.approx([0.05, 0.1, 0.15]) and plain["strength"] == 1.0
    assert case(cases, "modifiers")["world"]["strength"] == 0.0   # no world at all


def test_camera_raw_parameters_without_scale(cases):
    camera = case(cases, "camera")["camera"]
    expected = {"type": "ORTHO", "ortho_scale": 3.5, "sensor_fit": "VERTICAL", "shift_x": 0.1,
                "shift_y": -0.05, "clip_start": 0.2, "clip_end": 30.0, "lens": 70.0,
                "sensor_width": 30.0, "sensor_height": 20.0, "resolution_x": 8,
                "resolution_y": 6, "resolution_percentage": 50, "pixel_aspect_y": 2.0}
    for key, value in expected.items():
        assert camera[key] == (value if isinstance(value, str) else pytest.approx(value)), key
    rotation = np.array(camera["matrix"])[:3, :3]
    assert np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-6)   # scale 2 removed
    assert np.array(camera["matrix"])[:3, 3] == pytest.approx([1, -5, 2])


def test_text_objects_render_through_their_evaluated_mesh(cases):
    result = case(cases, "text")
    assert len(result["meshes"]) == 1 and len(result["instances"]) == 1
    assert next(iter(result["meshes"].values()))["num_triangles"] > 10


def test_bad_geometry_is_passed_to_the_core_and_empty_meshes_skipped(cases):
    result = case(cases, "bad_geometry")
    assert [i["name"] for i in result["instances"]] == ["Bad"]
    data = arrays(cases, "bad_geometry", result["instances"][0]["mesh"])
    assert np.isnan(data["vertices"]).any() and len(data["triangles"]) == 3


def test_render_settings_come_from_the_scene(cases):
    settings = case(cases, "modifiers")["settings"]
    assert settings["samples"] == 16 and settings["max_depth"] == 8
    assert settings["threads"] >= 1 and settings["transparent"] is False


def test_every_render_setting_the_add_on_sends_is_accepted_by_the_core(cases):
    # Every scene.morpho / view_layer.morpho property at each enum item, both booleans and its
    # hard limits, one at a time, through the add-on's own settings path: the core rejects
    # unknown keys, so a property whose key the core does not read (yet) fails here.
    sweep = cases["settings_sweep"]
    swept = {o["property"] for o in sweep}
    assert {"scene.morpho.integrator", "scene.morpho.max_bounces", "scene.morpho.sample_clamp_indirect",
            "scene.morpho.representation", "scene.morpho.spectral_exr", "view_layer.morpho.use_pass_hybrid"} <= swept
    assert not [o for o in sweep if o["outcome"].startswith("ValueError")]
    # The add-on's own checks answer only what the UI allows but cannot work: an empty range.
    refused = [o for o in sweep if o["outcome"] != "ok"]
    assert all("wavelength range" in o["outcome"] for o in refused), refused
    assert len(refused) <= 2 and len(sweep) - len(refused) > 40
