"""On a farm node, without Blender: renders one tile of a split frame from the frame's export.

    python3 tile_render.py REQUEST.json

REQUEST (written by task.py): the tile's pixel rectangle (rows from the top), the task's CPUs,
for each view layer the export file the frame's export task wrote (export/frame_file.py) and
how this tile names its spectral EXR (or null), the add-on's folder the export task's Blender
loaded (morpho/, with its morpho_core), where to write each layer's tile file and OUTPUTS.

The tile builds the exported scene with the add-on's own builder, renders the tile as a core
Render Region (only its pixels are traced, with the whole frame's per-pixel samples) and saves
the view layer's passes as Blender's result would hold them (engine/result.py layer_passes) for
the merge, which pastes them into Blender's render result. What a render in Blender prints, it
prints: warnings as "Warning: Morpho: ...", an error as "Error: Morpho: ..." (exit 1), and the
final "Done | ..." line with the phases' times (task.py reads them)."""

import os
import sys
import time

try:    # imported by task.py (the package morpho_farm)
    from . import plain_json
except ImportError:     # run as a script (python3 tile_render.py, runpy.run_path): the module beside it
    if os.path.dirname(os.path.abspath(__file__)) not in sys.path:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plain_json


def fail(message):
    print(f"Error: Morpho: {message}", flush=True)
    sys.exit(1)


def warn(message):
    print(f"Warning: Morpho: {message}", flush=True)


def seconds_text(seconds):
    return f"{seconds * 1000:.0f} ms" if seconds < 1.0 else f"{seconds:.2f} s"


# None of these imports numpy: the tile reads its export as memoryviews and takes the core's
# images as memoryviews (0.15-0.2 CPU s less per tile than with numpy, docs/FARM.md).
TILE_MODULES = ("engine.builder", "engine.layer_passes", "export.frame_file")


def import_addon(addon, modules=TILE_MODULES):
    """The add-on's plain modules `modules` (no bpy) and its core, from the folder the export
    used: ([modules], core)."""
    if not os.path.isfile(os.path.join(addon, "__init__.py")):
        fail(f"the Morpho add-on the export used ({addon}) is not on this node: install it at the same path "
             "(a shared home or filesystem) or submit with --addon")
    sys.path.insert(0, os.path.dirname(addon))
    package = os.path.basename(addon)
    try:
        import importlib
        loaded = [importlib.import_module(f"{package}.{name}") for name in modules]
        core_loader = importlib.import_module(f"{package}.core_loader")
    except ImportError as error:
        fail(f"this node's Python ({sys.executable}, {sys.version.split()[0]}) cannot load the Morpho add-on "
             f"in {addon}: {error} (tiles need the Python Blender's add-on is built for, with numpy: "
             "submit with --python /usr/bin/python3)")
    try:
        core = core_loader.load_core()
    except core_loader.CoreUnavailable as error:
        fail(f"{error} (this node's Python: {sys.executable})")
    return loaded, core


def debug_pause(name):
    """For the farm's tests: MORPHO_FARM_DEBUG_PAUSE="<task name>:<seconds>" holds that tile
    before it renders (as engine/session.py's MORPHO_DEBUG_PAUSE holds a render), so a test can
    kill it while it runs."""
    task, _, seconds = os.environ.get("MORPHO_FARM_DEBUG_PAUSE", "").partition(":")
    if task == name:
        time.sleep(float(seconds or 30.0))


def main(request_path=None):
    """Renders the tile of REQUEST (`request_path`, or the command line's); task.py also calls
    it in a forked child of the task's own process (task.run_in_fork)."""
    with open(request_path or sys.argv[1]) as handle:
        request = plain_json.load(handle)
    debug_pause(request["name"])
    (builder, result_writer, frame_file), core = import_addon(request["addon"])
    tile = request["tile"]
    region = [tile["x0"], tile["y0"], tile["x1"], tile["y1"]]
    expected = (tile["y1"] - tile["y0"], tile["x1"] - tile["x0"])
    files, timings = {}, {"export": 0.0, "build": 0.0, "render": 0.0}
    stats, spectral_files = {}, []
    for layer in request["layers"]:
        start = time.perf_counter()
        try:
            data, settings, info = frame_file.load_frame_export(layer["file"], arrays="memoryview")
        except (frame_file.FrameFileError, OSError) as error:
            fail(f"cannot read the frame's export: {error}")
        timings["export"] += time.perf_counter() - start
        world_map = info.get("world_map")
        if world_map:    # the frame's world map, built once by the export (a render would build it again)
            core.keep_world_map(world_map["key"], world_map["width"], world_map["cells"])
        for image in info.get("held_images", ()):   # its images' levels: no OpenImageIO for them
            core.keep_image_levels(image["key"], image["channels"], image["colorspace"], image["alpha"],
                                   image["associated"], image["levels"])
        settings = dict(settings, region=region, threads=request["cpus"])
        settings.pop("spectral_exr", None)
        if layer["spectral"]:          # the tile's own file, named as the frame's (export/settings.py)
            (morpho_settings,), _ = import_addon(request["addon"], ("export.settings",))
            spectral = layer["spectral"]
            settings["spectral_exr"] = morpho_settings.spectral_exr_path(spectral["template"], None, request["frame"],
                                                                         spectral["suffix"])
            spectral_files.append({"written": settings["spectral_exr"], "final": spectral["final"]})
        try:
            start = time.perf_counter()
            scene = builder.build_scene(core, data, warn=warn)
            timings["build"] += time.perf_counter() - start
            start = time.perf_counter()
            output = scene.render(settings, arrays="memoryview")
            timings["render"] += time.perf_counter() - start
        except MemoryError as error:
            fail(f"cannot render this scene: {error}")
        except ValueError as error:
            fail(f"cannot render this scene: {error}")
        for text in list(scene.warnings()) + list(output.get("warnings", [])):
            warn(text)
        names = [name for name, _, _ in info["passes"]]
        passes, missing = result_writer.layer_passes(output, names, info["use_pass_hybrid"])
        if missing:
            warn(f"this morpho_core did not write the passes {', '.join(missing)}")
        if passes["Combined"].shape[:2] != expected:
            fail(f"the core rendered {passes['Combined'].shape[1]}x{passes['Combined'].shape[0]} pixels for a "
                 f"{expected[1]}x{expected[0]} tile")
        path = request["tile_files"][layer["layer"]]
        frame_file.write_plain(path, {"passes": passes, "region": region, "rows_bottom_up": settings["rows_bottom_up"],
                                      "cryptomatte": output.get("cryptomatte", {}), "layer": layer["layer"]}, "tile")
        files[layer["layer"]] = path
        stats = output.get("stats", {})
    with open(request["outputs"], "w") as handle:
        plain_json.dump({"tile_files": files, "spectral": spectral_files}, handle)
    parts = [f"Export {seconds_text(timings['export'])}", f"Build {seconds_text(timings['build'])}"]
    if "bvh_seconds" in stats:
        parts.append(f"BVH {seconds_text(stats['bvh_seconds'])}")
    parts.append(f"Render {seconds_text(timings['render'])}")
    print("Done | " + " | ".join(parts), flush=True)


if __name__ == "__main__":
    main()
