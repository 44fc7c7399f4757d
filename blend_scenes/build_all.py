"""Builds every scene into one folder, in one Blender process: fig1, fig2a, fig2b and the textured
fig2a_textured, fig2b_textured (each with and without the insect), test_card_d65, test_card_f11
and test_card_hdr (under an HDR sky), the global illumination scenes cornell and interior, plus
scenes.json with each file's triangle counts. The textured scenes' images (leaf and petal
textures, normal map, HDR skies) are written by the scripts into <output-dir>/textures.

    BLENDER_USER_SCRIPTS=build/addon blender -b --factory-startup --python blend_scenes/build_all.py \
        -- [--output-dir build/scenes] [--resolution-percentage P] [--samples N]
"""
import argparse
import json
import os
import pathlib
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bug_scene  # noqa: E402
import cornell  # noqa: E402
import fig1  # noqa: E402
import fig2a  # noqa: E402
import fig2a_textured  # noqa: E402
import fig2b  # noqa: E402
import fig2b_textured  # noqa: E402
import interior  # noqa: E402
import scene_kit as kit  # noqa: E402
import test_card  # noqa: E402

FIGURES = {"fig1": fig1.FIGURE, "fig2a": fig2a.FIGURE, "fig2b": fig2b.FIGURE,
           "fig2a_textured": fig2a_textured.FIGURE, "fig2b_textured": fig2b_textured.FIGURE}
# The test cards: file suffix -> their script's extra arguments.
TEST_CARDS = {illuminant.lower(): ("--illuminant", illuminant) for illuminant in test_card.ILLUMINANTS}
TEST_CARDS["hdr"] = ("--world", "hdr")
GI_SCENES = {"cornell": cornell, "interior": interior}


def scene_arguments(output, options, extra=()):
    """The arguments a scene script would get on its own command line."""
    argv = ["--output", str(output), *extra]
    if options.resolution_percentage is not None:
        argv += ["--resolution-percentage", str(options.resolution_percentage)]
    if options.samples is not None:
        argv += ["--samples", str(options.samples)]
    return argv


def main():
    parser = argparse.ArgumentParser(prog="blender -b --python build_all.py --",
                                     description=__doc__)
    parser.add_argument("--output-dir", type=pathlib.Path, default=pathlib.Path("build/scenes"))
    parser.add_argument("--resolution-percentage", type=int)
    parser.add_argument("--samples", type=int)
    options = parser.parse_args(kit.script_argv())
    options.output_dir.mkdir(parents=True, exist_ok=True)
    kit.enable_morpho()
    manifest = {}
    for name, figure in FIGURES.items():
        for suffix, extra in (("", ()), ("_no_insect", ("--no-insect",))):
            path = options.output_dir / f"{name}{suffix}.blend"
            args = kit.parse_args(scene_arguments(path, options, extra), figure.description,
                                  figure.samples)
            manifest[path.name] = bug_scene.build(figure, args)
            kit.save(path)
    for suffix, extra in TEST_CARDS.items():
        path = options.output_dir / f"test_card_{suffix}.blend"
        args = kit.parse_args(scene_arguments(path, options, extra),
                              test_card.__doc__, 16, test_card._add_illuminant_option)
        manifest[path.name] = test_card.build(args)
        kit.save(path)
    for name, module in GI_SCENES.items():
        path = options.output_dir / f"{name}.blend"
        args = kit.parse_args(scene_arguments(path, options), module.DESCRIPTION, module.SAMPLES)
        manifest[path.name] = module.build(args)
        kit.save(path)
    (options.output_dir / "scenes.json").write_text(json.dumps(manifest, indent=1))
    print(f"Morpho scenes: {len(manifest)} files in {options.output_dir.resolve()}", flush=True)


if __name__ == "__main__":
    main()
