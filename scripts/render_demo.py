"""`make demo`: builds the paper's Fig. 1 "Gold Bug" (blend_scenes/fig1.py: a scarab with the
500 nm gold film on copper on a leafy plant, D65 sun, 680 x 680), renders it headless through
the real Blender with the built add-on (`blender -b fig1.blend -E MORPHO -f 1`), checks that
Morpho really rendered it, and writes the PNG.

    /usr/bin/python3 scripts/render_demo.py --blender blender --output out/demo.png \
        [--samples N] [--resolution-percentage P] [--width W --height H]

The add-on comes from $MORPHO_BUILD_DIR/addon (default build/addon), as `make build` leaves it.
The default of 128 samples takes 30-50 s on 2 cores, build included (docs/SCENES.md).
"""
import argparse
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
# Lines that mean the render did not come from Morpho, or not completely.
FAILURE_MARKERS = ("Traceback (most recent call last)", "Error:", "Segmentation fault",
                   "blender.crash.txt")


def run(command, env, what):
    print("+", " ".join(map(str, command)), flush=True)
    completed = subprocess.run(list(map(str, command)), env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
    problems = [m for m in FAILURE_MARKERS if m in completed.stdout]
    if completed.returncode != 0 or problems:
        sys.exit(f"{what} failed (exit {completed.returncode}, {problems}):\n"
                 f"{completed.stdout[-4000:]}")
    return completed.stdout


def check_image(path):
    """The frame must be a real picture: the right size and not one flat colour."""
    import numpy as np
    from PIL import Image

    with Image.open(path) as image:
        pixels = np.asarray(image.convert("RGB"), dtype=np.float32) / 255.0
    if pixels.std() < 0.02 or pixels.max() - pixels.min() < 0.2:
        sys.exit(f"{path} looks blank (std {pixels.std():.4f}): Morpho did not render the scene")
    return pixels.shape[1], pixels.shape[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--blender", default="blender")
    parser.add_argument("--output", default="out/demo.png", type=pathlib.Path)
    parser.add_argument("--build-dir", type=pathlib.Path,
                        default=pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build")))
    parser.add_argument("--samples", type=int, default=128)
    parser.add_argument("--resolution-percentage", type=int, default=100)
    parser.add_argument("--width", type=int, help="override Fig. 1's 680 x 680")
    parser.add_argument("--height", type=int, help="override Fig. 1's 680 x 680")
    args = parser.parse_args()

    blender = shutil.which(args.blender)
    if blender is None:
        sys.exit(f"Blender not found: {args.blender!r} (scripts/install_deps.sh installs it)")
    scripts = args.build_dir.resolve() / "addon"
    if not list((scripts / "addons" / "morpho").glob("morpho_core*.so")):
        sys.exit(f"no built add-on with its core in {scripts}: run 'make build'")
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(scripts))

    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="morpho_demo_") as tmp:
        blend = pathlib.Path(tmp) / "fig1.blend"
        size = [option for name in ("width", "height") if getattr(args, name)
                for option in (f"--{name}", getattr(args, name))]
        built = run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                     ROOT / "blend_scenes" / "fig1.py", "--", "--output", blend,
                     "--samples", args.samples, "--resolution-percentage",
                     args.resolution_percentage, *size],
                    env, "building Fig. 1")
        output = run([blender, "-b", "--factory-startup", "--addons", "morpho", blend,
                      "-E", "MORPHO", "-o", pathlib.Path(tmp) / "frame_#", "-F", "PNG", "-f", "1"],
                     env, "rendering Fig. 1")
        done = [line for line in output.splitlines() if "Done | Export" in line]
        frame = pathlib.Path(tmp) / "frame_1.png"
        if not done or not frame.exists():
            sys.exit(f"Blender finished without a Morpho render:\n{output[-4000:]}")
        width, height = check_image(frame)
        args.output.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(frame, args.output)
    for line in built.splitlines() + output.splitlines():
        if line.startswith(("Morpho scene Fig. 1:", "Warning: Morpho:")):
            print(line)
    print(done[-1].split("| ", 2)[-1])
    print(f"{width}x{height} at {args.samples} samples in {time.perf_counter() - start:.1f} s "
          "(build + render)")
    print(f"demo written to {args.output.resolve()}")


if __name__ == "__main__":
    main()
