"""The Table 1 and accuracy tooling (bench/) on tiny inputs, so it cannot rot. These check the
tools (dumps round-trip exactly, the Python-driven render is the Blender render, noise and
Pareto maths, the CSV shape), never a timing."""
import csv
import pathlib
import shutil
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "tests" / "python"))

import accuracy  # noqa: E402
import docs_block  # noqa: E402
import bench_harness as harness  # noqa: E402
import noise  # noqa: E402
import pareto  # noqa: E402
import scene_io  # noqa: E402
import table1  # noqa: E402
from morpho.export.scene_data import InstanceData, MeshData, SceneData  # noqa: E402
from recorded_scene import recorded_scene_data  # noqa: E402

try:
    import morpho_core
    import render_scenes
    HAS_CORE = hasattr(morpho_core, "Scene")
except ImportError:
    HAS_CORE = False
needs_core = pytest.mark.skipif(not HAS_CORE, reason="morpho_core is not built (make build)")


def small_scene_data():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], np.float32)
    data = SceneData()
    data.meshes["quad#0"] = MeshData("quad", vertices, np.array([[0, 1, 2], [1, 3, 2]], np.uint32),
                                     corner_uvs=np.zeros((6, 2), np.float32))
    data.meshes["tri#1"] = MeshData("tri", vertices[:3].copy(), np.array([[0, 1, 2]], np.uint32),
                                    material_indices=np.array([1], np.uint32))
    data.instances = [InstanceData("quad#0", np.eye(4), ["Film"], 3, "Quad"),
                      InstanceData("tri#1", np.diag([2.0, 2.0, 2.0, 1.0]), [None, "Film"], 0, "Tri")]
    data.materials = {"Film": {"name": "Film", "elements": [
        {"type": "thin_film", "layers": [{"n": "Au", "thickness_nm": 500.0}, {"n": complex(1.9, 0.01), "thickness_nm": 90.0}],
         "substrate": "Cu", "roughness": 0.2},
        {"type": "diffuse", "spectrum": {"kind": "tabulated", "wavelengths_nm": [400, 700], "values": [0.1, 0.9]}}]}}
    data.lights = [{"type": "SUN", "matrix": np.eye(4), "strength": 3.0, "spectrum": {"kind": "illuminant", "name": "D65"}}]
    data.world = {"color": [0.1, 0.2, 0.3], "strength": 1.0}
    data.camera = {"type": "PERSP", "matrix": np.eye(4), "lens": 50.0, "resolution_x": 40, "resolution_y": 30,
                   "resolution_percentage": 50}
    data.settings = {"samples": 4, "max_depth": 2, "spectral": {"representation": "sampled", "samples": 8}}
    data.warnings = ["a warning"]
    return data


def test_scene_dump_round_trips_arrays_dicts_and_dtypes(tmp_path):
    data = small_scene_data()
    scene_io.save_scene_data(tmp_path / "scene.npz", data, {"export_seconds": 0.25})
    loaded, meta = scene_io.load_scene_data(tmp_path / "scene.npz")
    assert meta == {"export_seconds": 0.25}
    assert list(loaded.meshes) == list(data.meshes)
    for key, mesh in data.meshes.items():
        for name in ("vertices", "triangles", "corner_normals", "corner_uvs", "material_indices"):
            a, b = getattr(mesh, name), getattr(loaded.meshes[key], name)
            assert (a is None) == (b is None), name
            if a is not None:
                assert a.dtype == b.dtype and np.array_equal(a, b), name
    assert [(i.mesh_key, i.material_keys, i.object_id, i.name) for i in loaded.instances] == \
        [(i.mesh_key, i.material_keys, i.object_id, i.name) for i in data.instances]
    assert np.array_equal(loaded.instances[1].matrix, data.instances[1].matrix)
    assert isinstance(loaded.lights[0]["matrix"], np.ndarray) and loaded.lights[0]["matrix"].dtype == np.float64
    assert loaded.materials == data.materials and loaded.settings == data.settings
    assert isinstance(loaded.materials["Film"]["elements"][0]["layers"][1]["n"], complex)   # a test card's films
    assert loaded.warnings == data.warnings and loaded.num_triangles == 3
    assert scene_io.resolution(loaded) == (20, 15)
    assert scene_io.resolution(scene_io.with_resolution(loaded, 8, 6)) == (8, 6)


def test_scene_dump_of_another_format_version_is_refused(tmp_path):
    path = tmp_path / "old.npz"
    np.savez(path, document=np.array('{"version": 0}'))
    with pytest.raises(ValueError, match="dump the scene again"):
        scene_io.load_scene_data(path)


@needs_core
def test_recorded_scene_renders_exactly_as_the_hand_built_scene():
    settings = {"samples": 2, "max_depth": 4, "seed": 3, "spectral": {"representation": "sampled", "samples": 8}}
    direct = render_scenes.gold_bug_scene(16, 12).render(settings)
    data = recorded_scene_data(render_scenes, render_scenes.gold_bug_scene, 16, 12)
    _, replayed = harness.time_core_render(morpho_core, data, harness.core_settings(data, "hybrid", **settings))
    assert np.array_equal(direct["combined"], replayed["combined"])
    assert replayed["stats"]["spectral_share"] > 0.0


def test_core_settings_set_the_mode_and_drop_the_spectral_exr():
    data = small_scene_data()
    data.settings = dict(data.settings, spectral_exr="/tmp/x.exr")
    settings = harness.core_settings(data, "spectral", {"representation": "hero", "samples": 4}, seed=5)
    assert settings["mode"] == "spectral" and settings["seed"] == 5 and "spectral_exr" not in settings
    assert settings["spectral"] == {"representation": "hero", "samples": 4}
    assert harness.core_settings(data, "rgb")["spectral"] == data.settings["spectral"]


def test_relative_noise_recovers_a_known_noise_level_and_sample_scaling():
    rng = np.random.default_rng(1)
    mean, sigma = 0.5, 0.05
    a = mean + sigma * rng.standard_normal((200, 200, 4))
    b = mean + sigma * rng.standard_normal((200, 200, 4))
    assert noise.relative_noise(a, b) == pytest.approx(sigma / mean, rel=0.02)
    assert noise.samples_for_noise(16, 0.2, 0.1) == 64
    assert noise.samples_for_noise(16, 0.05, 0.1) == 4
    with pytest.raises(ValueError):
        noise.relative_noise(np.zeros((4, 4, 3)), np.zeros((4, 4, 3)))


def test_hero_samples_to_match_measured_or_extrapolated():
    ladder = [(16, 1.0, 8.0), (32, 2.0, 4.0), (64, 4.0, 2.0)]  # error ~ 1 / spp
    assert accuracy.hero_to_match(ladder, 4.0) == (32, 2.0, True)
    spp, seconds, measured = accuracy.hero_to_match(ladder, 0.5)
    assert not measured and spp == pytest.approx(256) and seconds == pytest.approx(16.0)
    assert accuracy.hero_to_match([(16, 1.0, 2.0), (32, 2.0, 2.5)], 0.5) is None


def test_pareto_front_and_fastest_as_accurate():
    points = [(1.0, 5.0), (2.0, 1.0), (1.5, 6.0), (3.0, 1.0), (4.0, 0.1), (2.0, 0.9)]
    assert pareto.pareto_front(points) == [0, 5, 4]
    assert pareto.fastest_at_least_as_accurate(points, 1.0) == 5
    assert pareto.fastest_at_least_as_accurate(points, 0.05) is None


def test_done_line_phases_in_seconds():
    output = ("Fra:1 | Rendering 50%\nFra:1 Mem:15M | Time:00:01.04 | Done | Export 5 ms | Build 0 ms | "
              "BVH 10 ms | Render 1.31 s | 6.9 Mrays/s\n")
    assert harness.parse_done_line(output) == {"export": 0.005, "build": 0.0, "bvh": 0.010, "render": 1.31}
    with pytest.raises(ValueError):
        harness.parse_done_line("Blender quit")


def test_docs_block_is_created_then_replaced_leaving_the_rest(tmp_path):
    path = tmp_path / "doc.md"
    path.write_text("# Title\n\nHand-written.\n")
    docs_block.replace_block(path, "t1", "first", heading="## Table")
    docs_block.replace_block(path, "t1", "second\n")
    text = path.read_text()
    assert text.startswith("# Title\n\nHand-written.\n\n## Table\n\n") and "first" not in text
    assert docs_block.read_block(path, "t1") == "second"
    path.write_text("<!-- t1:begin -->\nno end")
    with pytest.raises(ValueError):
        docs_block.replace_block(path, "t1", "x")


def test_chart_configurations_cover_the_issue_and_equal_settings_compare_equal():
    configs = accuracy.chart_configs(hero_factors=(2,), default_spectral={"representation": "sampled", "samples": 16,
                                                                          "fourier_terms": 3})
    assert configs[0].role == "reference" and configs[0].spectral == accuracy.REFERENCE_SPECTRAL
    labels = {c.label for c in configs}
    for mode in ("hybrid", "spectral"):
        for name in ("hero 4", "sampled 8", "sampled 16", "sampled 32", "sampled 81", "composite M=4",
                     "composite M=8", "composite M=16", "auto", "hero 4, 2x spp"):
            assert f"{mode} {name}" in labels
    assert {"rgb (3 wavelengths)", "rgb_integrated"} <= labels
    assert "hybrid (scene settings)" not in labels  # sampled 16 is already there (fourier terms unused)
    assert len({c.key() for c in configs}) == len(configs)


def tiny_run_settings(data):
    data.settings = dict(data.settings, samples=2)
    return data


@needs_core
def test_accuracy_measures_against_the_reference_and_writes_csv_and_chart(tmp_path):
    data = tiny_run_settings(recorded_scene_data(render_scenes, render_scenes.gold_bug_scene, 20, 20))
    scene = accuracy.SceneAccuracy(morpho_core, "tiny", data, runs=1, hero_factors=(4,))
    scene.run()
    reference = scene.measured[0]
    # The reference against itself: 0 up to rounding. numpy's SIMD maths gives the same values a
    # last-bit difference when their arrays sit at other alignments (measured: 1.6e-15 dE for one
    # image against its copy), so "== 0" failed now and then.
    assert reference.de["mean"] < 1e-9 and reference.pareto
    assert scene.mask is not None and 0 < scene.mask.sum() < scene.mask.size
    coarse = accuracy.find(scene.measured, "spectral", {"representation": "sampled", "samples": 4})
    fine = accuracy.find(scene.measured, "spectral", {"representation": "sampled", "samples": 81})
    assert fine.de_spectral["mean"] < coarse.de_spectral["mean"]
    assert scene.references[4][1].startswith("spectral sampled 81")
    rows = accuracy.csv_rows([scene])
    accuracy.write_csv(tmp_path / "a.csv", rows)
    with open(tmp_path / "a.csv") as f:
        assert tuple(next(csv.reader(f))) == accuracy.CSV_COLUMNS
    assert "floor <= 0.5" in accuracy.scene_markdown(scene)
    import accuracy_chart
    accuracy_chart.plot(rows, tmp_path / "a.png")
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@needs_core
def test_accuracy_with_the_path_integrator_has_its_own_reference_and_keeps_the_other_rows(tmp_path):
    """The path integrator's chart is measured against a reference it rendered itself (the
    Whitted tracer's differs by the bounced light), and a run of one integrator keeps the other's
    rows of an existing CSV."""
    data = tiny_run_settings(recorded_scene_data(render_scenes, render_scenes.gold_bug_scene, 20, 20))
    scenes = {g: accuracy.SceneAccuracy(morpho_core, "tiny", data, runs=1, hero_factors=(4,), integrator=g)
              for g in ("whitted", "path")}
    scenes["path"].run()
    path_reference = scenes["path"].references[1][0]
    whitted_reference = scenes["whitted"].render(scenes["whitted"].configs[0])[1]["combined"]
    # Its own reference: 0 up to numpy's rounding (see the test above). The Whitted reference
    # would differ by the bounced light, orders of magnitude more.
    assert scenes["path"].measured[0].de["mean"] < 1e-9
    assert float(np.mean(path_reference[..., :3])) > 1.02 * float(np.mean(whitted_reference[..., :3]))
    assert {m.config.mode for m in scenes["path"].measured} == {"rgb", "hybrid", "spectral"}
    rows = accuracy.csv_rows([scenes["path"]])
    assert {r["integrator"] for r in rows} == {"path"}
    old = [dict(r, integrator="whitted", scene="old") for r in rows]
    accuracy.write_csv(tmp_path / "a.csv", old + rows)
    kept = accuracy.kept_rows(tmp_path / "a.csv", ["path"])
    assert len(kept) == len(old) and {r["integrator"] for r in kept} == {"whitted"}
    assert "path integrator" in accuracy.scene_markdown(scenes["path"])


@needs_core
def test_accuracy_bias_check_renders_the_spectral_pixels_region_as_the_whole_frame():
    """The path integrator's bias check renders only the spectral pixels' bounding box at more
    samples: its errors must be those of whole-frame renders at that count (same pixels, same
    seeds, the whole frame's white), also with rows bottom-up (the region is in render rows)."""
    from metrics import image_delta_e, reference_white
    data = tiny_run_settings(recorded_scene_data(render_scenes, render_scenes.gold_bug_scene, 20, 20))
    data.settings = dict(data.settings, rows_bottom_up=True)
    scene = accuracy.SceneAccuracy(morpho_core, "tiny", data, runs=1, hero_factors=(), integrator="path",
                                   bias_factors=(2,))
    scene.run()
    (factor, spp, errors, noise, _, region), = scene.bias
    assert (factor, spp) == (2, 4) and noise > 0.0
    x0, y0, x1, y1 = region
    assert 0 < (x1 - x0) * (y1 - y0) < scene.mask.size
    white = reference_white(scene.references[1][0])
    whole = {label: scene.render(accuracy.Config("hybrid", spectral, samples_factor=2))[1]["combined"]
             for label, spectral in (("hybrid (scene settings)", scene.default_spectral),)}
    reference = scene.render(accuracy.Config("spectral", accuracy.REFERENCE_SPECTRAL, samples_factor=2))[1]["combined"]
    for label, image in whole.items():
        expected = image_delta_e(image, reference, mask=scene.mask, white=white)
        assert errors[label]["mean"] == pytest.approx(expected["mean"], rel=1e-6)
    rows = [r for r in accuracy.csv_rows([scene]) if r["family"] == "bias"]
    assert len(rows) == len(errors) and rows[0]["spp"] == 4
    assert "bias check, 2x the samples" in accuracy.scene_markdown(scene)


def test_table1_csv_has_exactly_the_issue_columns(tmp_path):
    args = type("A", (), {"work_dir": str(tmp_path), "scenes": ["fig2a"], "integrators": ["whitted", "path"]})()
    run = table1.Table1Run(None, args)
    data = small_scene_data()
    for g, integrator in enumerate(args.integrators):   # the path integrator's runs 10 s slower
        for insect in (True, False):
            run.data["fig2a", insect] = data
            for i, mode in enumerate(table1.MODES):
                job = ("fig2a", insect, mode, integrator)
                run.core_times[job] = [1.0 + i + 10 * g, 2.0 + i + 10 * g, 3.0 + i + 10 * g]
                # CPU seconds: half the wall, but the path integrator's hybrid with the insect
                # costs 9 s of CPU (the floor is on CPU seconds: met on wall, not on CPU).
                run.core_cpu[job] = [9.0] * 3 if (integrator, mode, insect) == ("path", "hybrid", True) else [
                    t / 2 for t in run.core_times[job]]
                run.core_phases[job] = [{"build": 0.0, "bvh": 0.1, "setup": 0.0, "tracing": 1.5 + i + 10 * g,
                                         "film": 0.4}] * 3
                run.core_stats[job] = {"primary_rays": 10, "shadow_rays": 5, "secondary_rays": 0,
                                       "spectral_share": 0.5, "spectral": "sampled 16 bins"}
    rows = run.csv_rows()
    table1.write_csv(tmp_path / "t.csv", rows)
    with open(tmp_path / "t.csv") as f:
        reader = csv.DictReader(f)
        assert tuple(reader.fieldnames) == ("scene", "integrator", "mode", "insect", "seconds", "triangles", "width",
                                            "height")
        rows = list(reader)
    assert rows[0] == {"scene": "fig2a", "integrator": "whitted", "mode": "hybrid", "insect": "yes",
                       "seconds": "2.0000", "triangles": "3", "width": "20", "height": "15"}
    assert {"scene": "fig2a", "integrator": "path", "mode": "hybrid", "insect": "yes", "seconds": "12.0000",
            "triangles": "3", "width": "20", "height": "15"} in rows
    assert "| Fig. 2a | 20x15 |" in table1.table_markdown(run, "whitted")
    assert "| 12.000 |" in table1.table_markdown(run, "path") and "| 12.000 |" not in table1.table_markdown(run, "whitted")
    breakdown = table1.breakdown_markdown(run)
    assert "| whitted | fig2a | yes | hybrid | 2.000 | 0.000 | 0.100 | 0.000 | 1.500 | 0.400 |" in breakdown
    assert "| path | fig2a | yes | hybrid | 12.000 | 0.000 | 0.100 | 0.000 | 11.500 | 0.400 |" in breakdown
    floors = table1.floor_lines(run)
    # Whitted: hybrid with insect 2.0 s / rgb without 4.0 s (CPU 1.0 / 2.0); tracing 1.5 / 3.5. Path: 12 / 14
    # (CPU 9 / 7), 11.5 / 13.5.
    assert ("whitted, fig2a: hybrid with insect / rgb without = 0.500 CPU (floor <= 1.10: met), 0.500 wall; "
            "tracing only: 0.429") in floors
    assert ("path, fig2a: hybrid with insect / rgb without = 1.286 CPU (floor <= 1.10: NOT met), 0.857 wall; "
            "tracing only: 0.852") in floors


blender_ready = pytest.mark.skipif(
    shutil.which(harness.BLENDER) is None or not (harness.BUILD_DIR / "addon" / "addons" / "morpho").exists()
    or not HAS_CORE, reason="needs blender and the built add-on (make build)")


@blender_ready
def test_dump_then_core_render_equals_the_blender_render(tmp_path):
    blend = tmp_path / "cube.blend"
    harness.run_blender(["--python-exit-code", "1", "--python-expr",
                         "import bpy; s = bpy.context.scene; s.render.engine = 'MORPHO'; "
                         "s.render.resolution_x, s.render.resolution_y = 32, 24; s.morpho.samples = 2; "
                         f"bpy.ops.wm.save_as_mainfile(filepath={str(blend)!r})"])
    record = harness.dump_scene(blend, tmp_path / "cube.npz")
    assert record["triangles"] == 12
    data, meta = scene_io.load_scene_data(tmp_path / "cube.npz")
    assert meta["blend"] == str(blend) and meta["export_seconds"] > 0.0
    renders = harness.blender_renders(blend, "MORPHO", save_dir=tmp_path / "img")
    blender_image = np.load(renders[0]["image"])
    settings = harness.core_settings(data, data.settings.get("mode", "hybrid"), rows_bottom_up=False)
    _, result = harness.time_core_render(morpho_core, data, settings)
    assert blender_image.shape == result["combined"].shape == (24, 32, 4)
    np.testing.assert_allclose(blender_image, result["combined"], atol=1e-5)
    seconds, phases = harness.morpho_command_render(blend, tmp_path / "frames")
    assert seconds > phases["render"] > 0.0 and {"export", "build", "bvh"} <= set(phases)


def test_tagged_records_read_only_their_tag():
    output = 'noise\n@@render {"seconds": 1.5}\n@@dump {"x": 1}\n@@render {"seconds": 2}\n'
    assert harness.tagged_records(output, "render") == [{"seconds": 1.5}, {"seconds": 2}]


def test_profile_report_lines_fall_into_categories():
    import profile_render
    report = ("# comment\n"
              "    39.20%  libembree3.so.3.13.5   [.] 0x00000000021ecf4e\n"
              "    13.70%  morpho_core.cpython-311-x86_64-linux-gnu.so  [.] morpho::SpectralBasis::xyz   -      -\n"
              "     6.20%  [kernel.kallsyms]       [k] pvm_irq_enable\n"
              "     4.20%  libm.so.6               [.] __fmaf_fma3\n")
    shares, symbols = profile_render.parse_report(report)
    assert shares["Embree traversal"] == pytest.approx(39.2)
    assert shares["spectral: XYZ, products, coefficients"] == pytest.approx(13.7)
    assert shares["kernel (page faults, scheduling)"] == pytest.approx(6.2)
    assert shares["libm calls (fmaf, sincosf, expf)"] == pytest.approx(4.2)
    assert symbols[1] == (13.7, "morpho_core.cpython-311-x86_64-linux-gnu.so", "morpho::SpectralBasis::xyz")


def _viewport_run(drawn, ready, pictures_per_s, rss_after):
    status = {"wave_threads": 2, "threads": 20, "rss": 100}
    import viewport_stages

    edit = {"drawn": drawn, "ready": ready, "divider": 16, "sync": 0.01, "update": 0.005,
            "edits": {"meshes": 0, "materials": 1, "moved_instances": 1},
            "stages": viewport_stages.stages(0.0, *_viewport_events(0.0))}
    return {"region": [1280, 720], "pixel_size": 1, "viewport_samples": 32, "start_pixels": 64,
            "first_picture": [{"drawn": 0.5, "ready": 0.4, "divider": 16, "export": 0.05}] * 3,
            "move": [edit] * 3, "colour": [edit] * 3,
            "orbit": [{"pictures_per_s": pictures_per_s, "views_per_s": pictures_per_s, "dividers": [16, 8],
                       "view_draw": 0.01}],
            "edits200": {"before": status, "after": dict(status, rss=rss_after), "stopped": dict(status, wave_threads=0)},
            "idle_redraw_interval": 0.02, "idle_view_draw": 0.001, "quit_cleanly": True,
            "solid_orbit_pictures_per_s": 30.0}


def _viewport_events(t0):
    sync = {"event": "sync", "t": t0 + 0.050, "seconds": 0.030, "export_seconds": 0.010, "pause_seconds": 0.015,
            "apply_seconds": 0.005}
    timings = {"requested_at": t0 + 0.051, "restart_at": t0 + 0.055, "frame_built": True, "bvh_seconds": 0.002,
               "shading_seconds": 0.001, "spectral_seconds": 0.003, "integrator_seconds": 0.004, "waves": 2,
               "wave_seconds": 0.020, "publish_seconds": 0.001}
    draw = {"event": "draw", "t": t0 + 0.200, "published_at": t0 + 0.100, "timings": timings}
    return sync, draw


def test_viewport_stages_add_up_to_the_drawn_latency():
    import viewport_stages

    sync, draw = _viewport_events(10.0)
    stages = viewport_stages.stages(10.0, sync, draw)
    assert list(stages) == list(viewport_stages.KEYS)
    assert sum(stages.values()) == pytest.approx(0.200)
    assert stages["until_view_update"] == pytest.approx(0.020) and stages["pause"] == pytest.approx(0.015)
    assert stages["queue"] == pytest.approx(0.004) and stages["until_drawn"] == pytest.approx(0.100)
    assert stages["earlier_waves"] == pytest.approx(0.045 - 0.010 - 0.021)
    core = viewport_stages.core_stages(10.04, {"published_at": 10.1, "timings": draw["timings"]})
    assert sum(core.values()) == pytest.approx(0.06)
    lines = viewport_stages.table([("move", stages, 0.2), ("core", core, 0.06)])
    assert lines[-1] == "| **total** (median of the totals) | **200** | **60** |"
    assert not any("Blender: the action" in line and "| 0 | 0 |" in line for line in lines)


def test_viewport_bench_summary_and_floor_verdicts():
    import bench_viewport

    good = bench_viewport.summarise([_viewport_run(0.08, 0.03, 12.0, 104)])
    assert good["move_drawn"] == pytest.approx(0.08) and good["rss_growth"] == pytest.approx(0.04)
    block = bench_viewport.docs_block(good, pathlib.Path("fig1.blend"), 1.0, 1.0, 1)
    assert "not met" not in block and "1280x720" in block
    assert "| frame: integrator and light sampler (SceneLights) | 4 | 4 |" in block  # move and colour columns
    assert "Workbench: 30.0/s" in block
    slow = bench_viewport.summarise([_viewport_run(0.3, 0.2, 4.0, 110)])
    block = bench_viewport.docs_block(slow, pathlib.Path("fig1.blend"), 1.0, 1.0, 1)
    assert block.count("**not met**") == 4  # move, colour, orbit, memory
