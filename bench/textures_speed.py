"""`make bench-textures-speed`: what image textures cost in Morpho against Cycles (issue 11: texture
lookups do not cost more than Cycles' on the same textured scene). A bench, never a CI pass/fail.

    /usr/bin/python3 bench/textures_speed.py [--samples 4 16] [--runs 3] [--update-docs]

The images are made here with oiiotool (checkers of their own colours and sizes plus 5 % noise,
no downloads) into build/bench/textures_speed: a 4096² PNG (floor), a 2048² PNG normal map, a
4096² scanline TIFF (walls), a 2048² half-float EXR (sphere), a 2048² PNG (cube). The scene and
the renders are bench/textures_speed_render.py's, in one Blender: Morpho and Cycles (CPU, same
threads, no denoising, no adaptive sampling, light threshold 0, same bounces), textured and with
the textures replaced by constant colours, at each sample count, interleaved render by render,
--runs times.

Reported (medians over the runs of the Blender process's user + system CPU seconds around
bpy.ops.render.render(); the load average beside): per engine the textured and untextured
render, the texture cost = textured - untextured, the whole-render ratio Morpho / Cycles and the
texture-cost ratio; and from the two sample counts the per-sample part (slope) and the fixed
part (intercept: export / sync, image loading, BVH) of each, so the cost of the lookups is seen
apart from loading the images.
"""
import argparse
import datetime
import json
import os
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import bench_harness as harness  # noqa: E402
from docs_block import replace_block  # noqa: E402

ROOT = harness.ROOT
OUT_DIR = harness.BUILD_DIR / "bench" / "textures_speed"
DOCS = ROOT / "docs" / "PERFORMANCE.md"

# file -> (size, channels, checker cell, colour 1, colour 2, bit depth); the colours are display
# values (sRGB for the sRGB images); the normal map is a tilted-normal checker around +Z.
IMAGES = {
    "floor_4k.png": ("floor", 4096, 3, 64, (0.55, 0.45, 0.35), (0.25, 0.22, 0.20), "uint8"),
    "floor_normal_2k.png": ("floor_normal", 2048, 3, 32, (0.60, 0.50, 0.95), (0.40, 0.55, 0.95), "uint8"),
    "wall_4k.tif": ("wall", 4096, 3, 96, (0.70, 0.68, 0.62), (0.45, 0.40, 0.38), "uint8"),
    "sphere_2k.exr": ("sphere", 2048, 3, 128, (0.60, 0.10, 0.05), (0.05, 0.20, 0.60), "half"),
    "cube_2k.png": ("cube", 2048, 3, 256, (0.20, 0.55, 0.25), (0.80, 0.75, 0.20), "uint8"),
}
NOISE = 0.05


def srgb_to_linear(c):
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def make_images(directory):
    """The images (made once, kept while they exist) and means.json: each role's mean colour in
    scene-linear (the untextured variant's constant)."""
    directory.mkdir(parents=True, exist_ok=True)
    means = {}
    for filename, (role, size, channels, cell, c1, c2, depth) in IMAGES.items():
        path = directory / filename
        if not path.exists():
            part = directory / (path.stem + ".part" + path.suffix)
            subprocess.run(["oiiotool", "--pattern", f"checker:width={cell}:height={cell}:color1={','.join(map(str, c1))}:"
                            f"color2={','.join(map(str, c2))}", f"{size}x{size}", str(channels),
                            "--pattern", f"noise:type=uniform:min=0:max={NOISE}", f"{size}x{size}", str(channels),
                            "--add", "-d", depth, "-o", str(part)], check=True)
            part.rename(path)
        linear = role == "sphere"
        means[role] = [0.5 * sum((x + NOISE / 2) if linear else srgb_to_linear(x + NOISE / 2) for x in pair)
                       for pair in zip(c1, c2)]
    (directory / "means.json").write_text(json.dumps(means, indent=1))


def fit(points):
    """Least-squares seconds = a + b * samples: (a, b)."""
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    b = sum((x - mx) * (y - my) for x, y in points) / sxx if sxx > 0 else 0.0
    return my - b * mx, b


def summarize(records, samples):
    """{(engine, variant, spp): median CPU seconds}, plus wall and load medians."""
    table = {}
    for r in records:
        table.setdefault((r["engine"], r["variant"], r["samples"]), []).append(r)
    return {key: {"cpu": harness.median([r["cpu_seconds"] for r in rs]), "wall": harness.median([r["seconds"] for r in rs]),
                  "load": harness.median([r["load"] for r in rs]), "n": len(rs)} for key, rs in table.items()}


def report(stats, samples, args, loads):
    lines = []
    top = max(samples)
    engines = ("MORPHO", "CYCLES")
    lines.append(f"Textured room ({args.width}x{args.height}, {args.bounces} bounces, path, RGB, {args.threads} threads, "
                 f"5 images: 4096² PNG + 2048² PNG normal map, 4096² TIFF Cubic, 2048² half EXR, 2048² PNG Cubic), "
                 f"{datetime.date.today()}, {harness.machine_description()}; load average during the renders "
                 f"{min(loads):.1f}–{max(loads):.1f} (median {harness.median(loads):.1f}).")
    lines.append(f"`/usr/bin/python3 bench/textures_speed.py --samples {' '.join(map(str, samples))} --runs {args.runs} "
                 f"--update-docs` (`make bench-textures-speed`): medians of {args.runs} interleaved runs of the Blender "
                 "process's CPU seconds (user + system) per render; texture cost = textured − untextured (Image Textures "
                 "replaced by their mean colours, the Normal Map unlinked). Floor: Morpho's texture cost ≤ Cycles'.")
    lines.append("")
    lines.append("| spp | Morpho textured s | Morpho untextured s | Morpho texture cost s | Cycles textured s | "
                 "Cycles untextured s | Cycles texture cost s | textured Morpho/Cycles | texture cost Morpho/Cycles |")
    lines.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    costs = {}
    for spp in samples:
        row = [str(spp)]
        for engine in engines:
            t, u = stats[(engine, "textured", spp)]["cpu"], stats[(engine, "untextured", spp)]["cpu"]
            costs[(engine, spp)] = t - u
            row += [f"{t:.2f}", f"{u:.2f}", f"{t - u:+.2f}"]
        ratio = stats[("MORPHO", "textured", spp)]["cpu"] / stats[("CYCLES", "textured", spp)]["cpu"]
        cost_ratio = costs[("MORPHO", spp)] / costs[("CYCLES", spp)] if costs[("CYCLES", spp)] > 0 else float("nan")
        row += [f"{ratio:.2f}", f"{cost_ratio:.2f}"]
        lines.append("| " + " | ".join(row) + " |")
    if len(samples) >= 2:
        lines.append("")
        lines.append("Per sample and fixed (fit of CPU seconds = fixed + per-sample × spp over the sample counts' medians):")
        lines.append("")
        lines.append("| engine | textured fixed s | untextured fixed s | textured per spp s | untextured per spp s | "
                     "texture cost per spp s | texture cost fixed s |")
        lines.append("|---|---:|---:|---:|---:|---:|---:|")
        for engine in engines:
            ft = fit([(spp, stats[(engine, "textured", spp)]["cpu"]) for spp in samples])
            fu = fit([(spp, stats[(engine, "untextured", spp)]["cpu"]) for spp in samples])
            lines.append(f"| {engine.title()} | {ft[0]:.3f} | {fu[0]:.3f} | {ft[1]:.4f} | {fu[1]:.4f} | {ft[1] - fu[1]:+.4f} | "
                         f"{ft[0] - fu[0]:+.3f} |")
    met = costs[("MORPHO", top)] <= costs[("CYCLES", top)]
    lines.append("")
    lines.append(f"At {top} spp: texture cost Morpho {costs[('MORPHO', top)]:+.2f} s vs Cycles {costs[('CYCLES', top)]:+.2f} s: "
                 f"floor {'met' if met else 'NOT met'}.")
    return "\n".join(lines), met


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, nargs="+", default=[4, 16])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--width", type=int, default=480)
    parser.add_argument("--height", type=int, default=270)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--bounces", type=int, default=4)
    parser.add_argument("--save-images", action="store_true", help="keep every render as .npy in build/bench/textures_speed/renders")
    parser.add_argument("--update-docs", action="store_true")
    args = parser.parse_args()
    make_images(OUT_DIR)
    # Morpho's tiled copies of the scanline images go to a folder of the bench's own (made by
    # the warm-up render, kept for later runs).
    os.environ["MORPHO_TEXTURE_CACHE_DIR"] = str(OUT_DIR / "tx")
    command = ["--python-exit-code", "1", "--python", ROOT / "bench" / "textures_speed_render.py", "--",
               "--images", OUT_DIR, "--samples", *args.samples, "--runs", args.runs, "--width", args.width,
               "--height", args.height, "--threads", args.threads, "--bounces", args.bounces]
    if args.save_images:
        command += ["--out-dir", OUT_DIR / "renders"]
    print(f"rendering: {args.runs} runs x {args.samples} spp x (textured, untextured) x (Morpho, Cycles)", flush=True)
    _, output = harness.run_blender(command)
    records = harness.tagged_records(output, "render")
    (OUT_DIR / "records.json").write_text(json.dumps(records, indent=1))
    stats = summarize(records, args.samples)
    text, met = report(stats, args.samples, args, [r["load"] for r in records])
    print(text)
    if args.update_docs:
        replace_block(DOCS, "textures-speed", text, heading="## Image textures: speed against Cycles (issue 11, `make bench-textures-speed`)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
