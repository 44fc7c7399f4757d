"""`make bench-textures` (memory part): 16 textures of 4096 x 4096 (8-bit RGB) render with the
image texture cache bounded by its limit (issue 11: RSS growth <= limit + 10 %). A bench, never a
CI pass/fail.

    /usr/bin/python3 bench/textures_memory.py [--limits 64 256] [--formats png tif packed] [--update-docs]

The images are made here (oiiotool, a checker of its own colours and size per image, no
downloads) into build/bench/textures. The scene (the core's Python API, no Blender): 16 strips
side by side on a floor, each a Diffuse whose Color is an Image Texture of its own image (UV, Linear,
Repeat), seen by a low perspective camera, so that each strip runs from magnified texels at the
bottom of the frame to the horizon: every MIP level of every image is read. Lit by a sun and a grey
world, path traced.

Formats: `png` and `tif` (scanline files, as artists have them: the core reads each from a tiled,
MIP-mapped copy it makes once, shading/tiled_texture.h; the first render of a format here makes
them, so its scene-build time is that cost), `tx` (tiled, MIP-mapped TIFF made by maketx
beforehand) and `packed` (the pixels as Blender hands over packed and generated images: uint8
arrays, read once through the core's memory ImageInput into a tiled, MIP-mapped copy named by
their content; with --keep-copies a later run reuses the copies).

Measured per (format, limit), each render in a fresh process (bench/textures_memory.py --child):
RSS from /proc/self/status before the render (scene built, images registered, pixel arrays of
`packed` already held) and its peak during it (VmHWM after resetting it through
/proc/self/clear_refs, and a 2 ms poll of VmRSS as a check); the same scene with the images'
constant mean colours instead (no texture) gives the render's own growth (film, threads, BVH),
subtracted. texture growth = (peak - before) - (control peak - control before); floor:
<= 1.1 x limit. Also the cache's own count (stats texture_cache_bytes), the CPU seconds and, with
glibc, what the texture growth is made of: heap in use (mallinfo2's live allocations) and freed
memory malloc still holds (its arenas' growth beyond that), each minus the untextured scene's, at
the end of the render.
"""
import argparse
import datetime
import json
import os
import pathlib
import shutil
import subprocess
import sys
import threading
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import bench_harness as harness  # noqa: E402
from docs_block import replace_block  # noqa: E402

ROOT = harness.ROOT
COUNT, SIZE = 16, 4096
OUT_DIR = harness.BUILD_DIR / "bench" / "textures"
DOCS = ROOT / "docs" / "PERFORMANCE.md"


def image_colors(i):
    """Two colours and a checker size per image, distinct for each."""
    rng = np.random.default_rng(100 + i)
    a, b = rng.uniform(0.05, 0.95, 3), rng.uniform(0.05, 0.95, 3)
    return a, b, 8 + 7 * i


def make_images(fmt):
    """The 16 images of a format (made once, reused while the file exists)."""
    OUT_DIR.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(COUNT):
        path = OUT_DIR / f"tex_{i:02d}.{fmt}"
        if not path.exists():
            a, b, cell = image_colors(i)
            c1, c2 = ",".join(f"{x:.4f}" for x in a), ",".join(f"{x:.4f}" for x in b)
            if fmt == "tx":
                source = make_images("tif")[i]
                subprocess.run(["maketx", "--filter", "box", "-o", str(path), str(source)], check=True)
            else:
                # A checker plus a little noise, so the file is not trivially compressible.
                subprocess.run(["oiiotool", "--pattern", f"checker:width={cell}:height={cell}:color1={c1}:color2={c2}",
                                f"{SIZE}x{SIZE}", "3", "--pattern", "noise:type=uniform:min=0:max=0.05", f"{SIZE}x{SIZE}", "3",
                                "--add", "-d", "uint8", "-o", str(path)], check=True)
        paths.append(path)
    return paths


def packed_pixels(i):
    """What Blender's export hands over for a packed 8-bit image: (H, W, 4) uint8, rows bottom-up."""
    a, b, cell = image_colors(i)
    y, x = np.mgrid[0:SIZE, 0:SIZE]
    odd = ((x // cell + y // cell) % 2).astype(bool)
    rgb = np.where(odd[..., None], b, a)
    pixels = np.empty((SIZE, SIZE, 4), np.uint8)
    pixels[..., :3] = np.round(rgb * 255.0)
    pixels[..., 3] = 255
    return pixels


def graph_node(node_type, inputs, outputs, properties=None):
    sockets = {}
    for name, (kind, value) in inputs.items():
        if isinstance(value, tuple) and value[:1] == ("link",):
            sockets[name] = {"name": name, "type": kind, "link": {"node": value[1], "socket": value[2]},
                             "value": None if kind == "SHADER" else (0.0, 0.0, 0.0)}
        else:
            sockets[name] = {"name": name, "type": kind, "value": value}
    return {"type": node_type, "kind": node_type.title(), "inputs": sockets, "outputs": {},
            "output_types": outputs, "properties": properties or {}}


def textured_material(name, image):
    """Diffuse <- Image Texture (the export's graph form, compiled by the add-on's compiler)."""
    from morpho.export import materials
    nodes = {
        "Image": graph_node("TEX_IMAGE", {"Vector": ("VECTOR", (0.0, 0.0, 0.0))}, {"Color": "RGBA", "Alpha": "VALUE"},
                            {"image": image, "interpolation": "Linear", "extension": "REPEAT", "projection": "FLAT"}),
        "Diffuse": graph_node("BSDF_DIFFUSE", {"Color": ("RGBA", ("link", "Image", "Color")), "Roughness": ("VALUE", 0.0),
                                                "Normal": ("VECTOR", (0.0, 0.0, 0.0))}, {"BSDF": "SHADER"}),
        "Material Output": graph_node("OUTPUT_MATERIAL", {"Surface": ("SHADER", ("link", "Diffuse", "BSDF"))}, {}),
    }
    desc, warnings = materials.material_from_graph(name, {"output": "Material Output", "nodes": nodes})
    if warnings or "program" not in desc:
        raise RuntimeError(f"material {name}: {warnings}")
    return desc


def build_scene(core, fmt, resolution):
    """16 strips x in [i - 8, i - 7], y in [0, 64] with UV u in [0, 1] across, v in [0, 16] along."""
    scene = core.Scene()
    for i in range(COUNT):
        x0 = float(i - COUNT // 2)
        vertices = np.zeros((5, 3), np.float32)
        vertices[:4] = [(x0, 0, 0), (x0 + 1, 0, 0), (x0 + 1, 64, 0), (x0, 64, 0)]
        triangles = np.uint32([[0, 1, 2], [0, 2, 3]])
        uvs = np.float32([(0, 0), (1, 0), (1, 16), (0, 0), (1, 16), (0, 16)])
        if fmt == "none":
            a, b, _ = image_colors(i)
            mat = {"name": f"strip{i}", "elements": [{"type": "diffuse", "color": list((a + b) / 2)}]}
        else:
            image = {"name": f"tex_{i:02d}", "colorspace": "sRGB", "alpha": "STRAIGHT"}
            if fmt == "packed":
                image["pixels"] = packed_pixels(i)
                image["premultiplied"] = False
            else:
                image["path"] = str(OUT_DIR / f"tex_{i:02d}.{fmt}")
            mat = textured_material(f"strip{i}", image)
        material = scene.add_material(mat)
        mesh = scene.add_mesh(f"strip{i}", vertices[:4], triangles, corner_uvs=uvs)
        scene.add_instance(mesh, np.eye(4), [material])
    sun = np.eye(4)
    scene.add_light({"type": "SUN", "matrix": sun, "energy": 3.0, "angle": 0.0})
    scene.set_world({"color": [0.3, 0.3, 0.3]})
    camera = np.eye(4)
    # At (0, -1.5, 0.6), looking along +y tilted 12 degrees down.
    tilt = np.radians(90.0 - 12.0)
    camera[:3, :3] = [[1, 0, 0], [0, np.cos(tilt), -np.sin(tilt)], [0, np.sin(tilt), np.cos(tilt)]]
    camera[:3, 3] = (0.0, -1.5, 0.6)
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 20.0, "sensor_width": 36.0,
                      "resolution_x": resolution, "resolution_y": resolution // 2, "clip_start": 0.01, "clip_end": 1000.0})
    return scene


def status_kib(key):
    for line in pathlib.Path("/proc/self/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return int(line.split()[1])
    raise KeyError(key)


def malloc_mib():
    """glibc's heap counters summed over its arenas (mallinfo2), MiB: `in_use` (live allocations,
    mmap'd blocks included) and `held` (obtained from the system: arenas + mmap'd blocks). held -
    in_use is freed memory malloc keeps, which RSS still counts. None without glibc."""
    import ctypes

    class MallInfo2(ctypes.Structure):
        _fields_ = [(name, ctypes.c_size_t) for name in
                    ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks", "uordblks", "fordblks", "keepcost")]
    try:
        libc = ctypes.CDLL("libc.so.6")
        libc.mallinfo2.restype = MallInfo2
    except (OSError, AttributeError):
        return None
    m = libc.mallinfo2()
    return {"in_use": (m.uordblks + m.hblkhd) / 2 ** 20, "held": (m.arena + m.hblkhd) / 2 ** 20}


def child(args):
    sys.path.insert(0, str(harness.BUILD_DIR / "python"))
    sys.path.insert(0, str(ROOT / "python_addon"))
    import morpho_core
    t_build = os.times()
    scene = build_scene(morpho_core, args.format, args.resolution)
    t_built = os.times()
    build_peak = status_kib("VmHWM")
    settings = {"samples": args.samples, "integrator": "path", "mode": "rgb", "texture_memory_mb": float(args.limit),
                "max_bounces": 2, "diffuse_bounces": 2, "seed": 1}
    # Warm-up: Embree and the thread pool make their allocations once, before the measurement.
    warm = build_scene(morpho_core, "none", 16)
    warm.render(dict(settings, samples=1))
    del warm
    heap_before = malloc_mib()
    before = status_kib("VmRSS")
    pathlib.Path("/proc/self/clear_refs").write_text("5")  # resets VmHWM to the current RSS
    polled = [before]
    stop = threading.Event()

    def poll():
        while not stop.is_set():
            polled.append(status_kib("VmRSS"))
            time.sleep(0.002)

    thread = threading.Thread(target=poll, daemon=True)
    thread.start()
    t0 = os.times()
    result = scene.render(settings)
    t1 = os.times()
    stop.set()
    thread.join()
    peak = max(status_kib("VmHWM"), max(polled))
    heap_after = malloc_mib()  # at the end of the render, the scene (and its texture cache) still alive
    image = result["combined"][..., :3]
    print("TEXMEM " + json.dumps({
        "format": args.format, "limit_mb": args.limit, "before_mib": before / 1024, "peak_mib": peak / 1024,
        "polled_peak_mib": max(polled) / 1024, "growth_mib": (peak - before) / 1024,
        "cache_mib": result["stats"].get("texture_cache_bytes", 0) / 2 ** 20,
        "cpu_seconds": (t1.user - t0.user) + (t1.system - t0.system), "wall_seconds": t1.elapsed - t0.elapsed,
        "build_cpu_seconds": (t_built.user - t_build.user) + (t_built.system - t_build.system),
        "build_peak_mib": build_peak / 1024,
        "heap_in_use_growth_mib": heap_after["in_use"] - heap_before["in_use"] if heap_before else None,
        "heap_held_growth_mib": heap_after["held"] - heap_before["held"] if heap_before else None,
        "mean": float(image.mean()), "finite": bool(np.isfinite(image).all()),
        "warnings": list(result.get("warnings", [])) + list(scene.warnings())}), flush=True)


def measure(fmt, limit, args):
    command = [sys.executable, __file__, "--child", "--format", fmt, "--limit", str(limit),
               "--samples", str(args.samples), "--resolution", str(args.resolution)]
    output = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return json.loads([line for line in output.splitlines() if line.startswith("TEXMEM ")][-1][7:])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--limits", type=float, nargs="+", default=[8.0, 64.0])
    parser.add_argument("--formats", nargs="+", default=["png", "tif", "packed"])
    parser.add_argument("--samples", type=int, default=4)
    parser.add_argument("--resolution", type=int, default=960)
    parser.add_argument("--update-docs", action="store_true")
    parser.add_argument("--keep-copies", action="store_true", help="reuse the tiled copies of an earlier run")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--format", default="png", help=argparse.SUPPRESS)
    parser.add_argument("--limit", type=float, default=64.0, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args)
        return 0
    for fmt in args.formats:
        if fmt != "packed":
            make_images(fmt)
    # The tiled copies of the scanline files (shading/tiled_texture.h) go to a folder of the
    # bench's own, emptied first so that the first render of each format shows their cost.
    copies = OUT_DIR / "tx"
    os.environ["MORPHO_TEXTURE_CACHE_DIR"] = str(copies)
    if not args.keep_copies and copies.exists():
        shutil.rmtree(copies)
    rows, failures = [], []
    for limit in args.limits:
        control = measure("none", limit, args)
        for fmt in args.formats:
            r = measure(fmt, limit, args)
            r["texture_growth_mib"] = r["growth_mib"] - control["growth_mib"]
            r["control_growth_mib"] = control["growth_mib"]
            # What the texture growth is made of (glibc): live allocations, and freed memory malloc holds.
            r["texture_heap_in_use_mib"] = r["texture_heap_held_free_mib"] = None
            if r.get("heap_in_use_growth_mib") is not None and control.get("heap_in_use_growth_mib") is not None:
                r["texture_heap_in_use_mib"] = r["heap_in_use_growth_mib"] - control["heap_in_use_growth_mib"]
                r["texture_heap_held_free_mib"] = ((r["heap_held_growth_mib"] - r["heap_in_use_growth_mib"])
                                                   - (control["heap_held_growth_mib"] - control["heap_in_use_growth_mib"]))
            r["ok"] = r["texture_growth_mib"] <= 1.1 * limit and r["finite"]
            rows.append(r)
            print(f"{fmt:7s} scene build {r['build_cpu_seconds']:6.1f} s CPU, peak RSS {r['build_peak_mib']:6.0f} MiB; limit {limit:6.0f} MiB: RSS growth {r['growth_mib']:7.1f} MiB (control {control['growth_mib']:5.1f}),"
                  f" texture {r['texture_growth_mib']:7.1f} MiB = {r['texture_growth_mib'] / limit:5.2f} x limit,"
                  f" cache {r['cache_mib']:6.1f} MiB, {r['cpu_seconds']:6.1f} s CPU {'ok' if r['ok'] else 'OVER'}"
                  + (f"; heap: texture in use {r['texture_heap_in_use_mib']:+.1f} MiB, freed but held {r['texture_heap_held_free_mib']:+.1f} MiB"
                     if r["texture_heap_in_use_mib"] is not None else "")
                  + (f"  warnings: {r['warnings']}" if r["warnings"] else ""), flush=True)
            if not r["ok"]:
                failures.append(f"{fmt} at {limit} MiB")
    (OUT_DIR / "memory.json").write_text(json.dumps(rows, indent=1))
    if args.update_docs:
        lines = [f"16 images of {SIZE}² 8-bit RGB (768 MiB of texels at level 0) on 16 floor strips seen to the "
                 f"horizon ({args.resolution}x{args.resolution // 2}, {args.samples} spp, path, RGB), "
                 f"{datetime.date.today()}, {harness.machine_description()}.",
                 "`/usr/bin/python3 bench/textures_memory.py --update-docs` (part of `make bench-textures`); "
                 "texture growth = peak RSS growth during the render − that of the same scene untextured. Floor: ≤ 1.1 × limit.",
                 "", "| images | limit MiB | RSS growth MiB | untextured MiB | texture growth MiB | × limit | cache MiB | texture heap in use / freed but held MiB | render CPU s | scene build CPU s (peak RSS MiB) | floor |",
                 "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
        for r in rows:
            lines.append(f"| {r['format']} | {r['limit_mb']:.0f} | {r['growth_mib']:.1f} | {r['control_growth_mib']:.1f} | "
                         f"{r['texture_growth_mib']:.1f} | {r['texture_growth_mib'] / r['limit_mb']:.2f} | {r['cache_mib']:.1f} | "
                         + (f"{r['texture_heap_in_use_mib']:.1f} / {r['texture_heap_held_free_mib']:.1f} | " if r["texture_heap_in_use_mib"] is not None else "– | ")
                         + f"{r['cpu_seconds']:.1f} | {r['build_cpu_seconds']:.1f} ({r['build_peak_mib']:.0f}) | {'met' if r['ok'] else 'NOT met'} |")
        replace_block(DOCS, "textures-memory", "\n".join(lines), heading="## Image textures: memory (issue 11)")
    if failures:
        print("over the floor: " + ", ".join(failures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
