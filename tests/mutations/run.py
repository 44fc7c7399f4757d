"""`make test-mutations`: deliberate bugs against the test suite, and which tests catch each.

A bench, not CI (it runs pytest once per mutation). Three kinds of mutation:

- runtime: the render core perturbed while the tests run (tests/mutations/hooks.py): render
  results after Scene.render (the spectrum pass x 1.05, its bands reversed, the spectral EXR
  rewritten so, a hybrid render's spectral pixels 3 % brighter), scene inputs before the core
  takes them (lights' size, materials' constants), module functions; in the pytest process by
  the plugin tests/mutations/pytest_plugin.py, inside Blender by the copy's core_loader;
- addon: one function of python_addon/ changed in a copy of the repository, whose tests then run
  against the copy (tests/blender/harness.py takes the add-on from MORPHO_BUILD_DIR/addon and its
  source from the copy's python_addon/, so the packaged add-on is the mutated one);
- cpp (with --cpp): one line of core/ changed in a copy under build/mutant/ (inside the worktree,
  so ccache reuses the main build's objects), rebuilt, its gtest binary and the tests run.

Improvements (kind "improve") are the opposite: a method made better must fail no test (an
xfail(strict=False) may turn into XPASS). The report is a Markdown table (stdout, build/mutations/
report.md; --update-docs writes it into docs/TESTING.md between its mutation markers).

    /usr/bin/python3 tests/mutations/run.py [--only NAME ...] [--cpp] [--all-tests] [--update-docs]
"""
import argparse
import dataclasses
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build")).resolve()
PYTHON = "/usr/bin/python3"
HERE = pathlib.Path(__file__).resolve().parent
DOCS = ROOT / "docs" / "TESTING.md"
BEGIN, END = "<!-- mutation-table:begin -->", "<!-- mutation-table:end -->"

PY = "tests/python/"
BL = "tests/blender/"
SPECTRAL_TESTS = [PY + "test_spectrum_pass.py", PY + "test_hybrid.py", PY + "test_stability_render_bounds.py",
                  PY + "test_stability_films.py", PY + "test_export_nodes_emitters.py",
                  BL + "test_blender_passes.py", BL + "test_blender_nodes.py"]
LIGHT_TESTS = [PY + "test_render_light_size.py", PY + "test_render_closed_forms.py", PY + "test_export_nodes_emitters.py",
               PY + "test_export_scene_parts.py", BL + "test_blender_parity.py", BL + "test_blender_export.py"]
MATERIAL_TESTS = [PY + "test_render_material_values.py", PY + "test_stability_render_bounds.py", PY + "test_stability_films.py",
                  PY + "test_hybrid.py", PY + "test_thin_film.py", PY + "test_fresnel.py", PY + "test_export_nodes_material.py"]
EMITTER_TESTS = [PY + "test_export_nodes_emitters.py", PY + "test_export_scene_parts.py", PY + "test_export_builder.py",
                 BL + "test_blender_export.py", BL + "test_blender_nodes.py"]
SETTINGS_TESTS = [PY + "test_export_nodes_emitters.py", PY + "test_export_scene_parts.py", PY + "test_export_builder.py",
                  BL + "test_blender_render.py"]
FILM_NODE_TESTS = [PY + "test_export_nodes_material.py", PY + "test_export_materials.py", BL + "test_blender_nodes.py"]
STABILITY_TESTS = [PY + "test_stability_films.py", PY + "test_stability_upsampling.py", PY + "test_stability_spiky_lights.py",
                   PY + "test_hybrid.py", PY + "test_color_upsampling.py"]


@dataclasses.dataclass
class Mutation:
    name: str
    kind: str                 # runtime | addon | cpp | improve
    what: str
    tests: list
    patch: tuple = ()         # (path, old text, new text) for addon and cpp mutations
    gtest: str = ""           # cpp: the gtest filter to run as well


MUTATIONS = [
    # Issue 16's blind spots, at run time.
    Mutation("spectrum_scaled", "runtime", "spectrum pass x 1.05", SPECTRAL_TESTS),
    Mutation("spectrum_reversed", "runtime", "spectrum pass in reversed wavelength order", SPECTRAL_TESTS),
    Mutation("exr_bands_scaled", "runtime", "spectral EXR bands x 1.05", SPECTRAL_TESTS),
    Mutation("exr_bands_reversed", "runtime", "spectral EXR bands in reversed wavelength order", SPECTRAL_TESTS),
    Mutation("hybrid_shell_brighter", "runtime", "hybrid render: spectral pixels 3 % brighter", SPECTRAL_TESTS),
    Mutation("sun_angle_zero", "runtime", "core takes every sun's angle as 0", LIGHT_TESTS),
    Mutation("sphere_radius_zero", "runtime", "core takes point/spot radius as 0", LIGHT_TESTS),
    Mutation("ellipse_as_rectangle", "runtime", "core takes an ellipse area light as a rectangle", LIGHT_TESTS),
    Mutation("glass_ior_ignored", "runtime", "core takes every glass at ior 1.45", MATERIAL_TESTS),
    Mutation("dispersion_reversed", "runtime", "a dispersive n(l) table read in reverse order", MATERIAL_TESTS),
    Mutation("gold_as_copper", "runtime", "conductor/film 'Au' read as copper's n, k", MATERIAL_TESTS),
    Mutation("rough_lobes_sharper", "runtime", "film/conductor roughness read as half", MATERIAL_TESTS),
    # The add-on's Python, mutated in a copy.
    Mutation("luminance_is_max", "addon", "brightness kept as max(rgb), not luminance (world, lights)", EMITTER_TESTS,
             ("python_addon/morpho/export/world.py", "    return sum(w * c for w, c in zip(LUMINANCE_REC709, rgb))",
              "    return max(rgb)")),
    Mutation("auto_fallback_disabled", "addon", "'auto' passed on where the core lacks it", SETTINGS_TESTS,
             ("python_addon/morpho/export/settings.py", 'if spectral["representation"] != "auto" or accepts_auto:',
              "if True:")),
    Mutation("auto_probe_always_true", "addon", "the probe says every core takes 'auto'", SETTINGS_TESTS,
             ("python_addon/morpho/engine/session.py", "            _auto_accepted[id(core)] = False",
              "            _auto_accepted[id(core)] = True")),
    Mutation("film_thickness_x10", "addon", "Thin Film node layers exported 10x thicker", FILM_NODE_TESTS,
             ("python_addon/morpho/export/morpho_nodes.py", 'layers.append({"n": n, "thickness_nm": thickness})',
              'layers.append({"n": n, "thickness_nm": 10.0 * thickness})')),
    Mutation("export_sun_angle_zero", "addon", "lights export the sun's angle as 0", LIGHT_TESTS,
             ("python_addon/morpho/export/lights.py", "angle=float(light.angle)", "angle=0.0")),
    Mutation("export_ellipse_as_rectangle", "addon", "lights export an ellipse as a rectangle", LIGHT_TESTS,
             ("python_addon/morpho/export/lights.py", 'shape = light.shape if light.shape in AREA_SHAPES else "SQUARE"',
              'shape = {"ELLIPSE": "RECTANGLE"}.get(light.shape, light.shape)')),
    # The core's C++, patched in a copy (--cpp).
    Mutation("cpp_ellipse_as_rectangle", "cpp", "light.cpp: an ellipse sampled as a rectangle", LIGHT_TESTS,
             ("core/render/light.cpp", "round_ = desc.shape == AreaShape::Disk || desc.shape == AreaShape::Ellipse;",
              "round_ = desc.shape == AreaShape::Disk;"), "Light*"),
    Mutation("cpp_sun_angle_ignored", "cpp", "light.cpp: the sun's angle ignored", LIGHT_TESTS,
             ("core/render/light.cpp", "tan_half_angle_ = std::tan(0.5f * clamp(desc.angle, 0.0f, kPi * 0.999f));",
              "tan_half_angle_ = 0.0f;"), "Light*"),
    Mutation("cpp_glass_no_internal_reflection", "cpp", "whitted.cpp: glass reflects only from outside", MATERIAL_TESTS,
             ("core/render/integrators/whitted.cpp",
              "reflected.add_grey(fr * glass->transmission.scale);  // the tint colours transmission only",
              "reflected.add_grey((sp.front ? fr : 0.0f) * glass->transmission.scale);"), "Integrator*:Material*:Lobes*:Bsdf*"),
    Mutation("cpp_dispersion_at_550", "cpp", "dispersive_dielectric.cpp: Fresnel at n(550 nm) for every wavelength",
             MATERIAL_TESTS, ("core/render/bsdf/dispersive_dielectric.cpp",
                              "const float ni = float(index->at(lambda[size_t(i)]).real());",
                              "const float ni = float(index->at(550.0f).real());"), "Integrator*:Material*:Lobes*:Bsdf*"),
    Mutation("cpp_rough_film_fresnel_at_normal", "cpp", "thin_film.cpp: rough film's Fresnel at wo.n, not wo.h",
             MATERIAL_TESTS, ("core/render/bsdf/thin_film.cpp", "add_reflectance(cos_h, shape, ctx, f_cos);",
                              "add_reflectance(wo.z, shape, ctx, f_cos);"), "Integrator*:Material*:Lobes*:Bsdf*"),
    Mutation("cpp_exr_bands_reversed", "cpp", "spectral_exr.cpp: bands written in reverse order", SPECTRAL_TESTS,
             ("core/render/spectral_exr.cpp", "dst = std::copy_n(spectrum.data() + i * bands, bands, dst);",
              "dst = std::reverse_copy(spectrum.data() + i * bands, spectrum.data() + (i + 1) * bands, dst);"),
             "SpectralExr*"),
    Mutation("cpp_burley_without_retro_reflection", "cpp", "principled_diffuse.cpp: no retro-reflection term",
             MATERIAL_TESTS, ("core/render/bsdf/principled_diffuse.cpp",
                              "const float retro = rr * (fl + fv + fl * fv * (rr - 1.0f));",
                              "const float retro = 0.0f;"), "PrincipledLobes*"),
    Mutation("cpp_clearcoat_ggx_not_gtr1", "cpp", "clearcoat.cpp: GGX distribution instead of GTR1",
             MATERIAL_TESTS, ("core/render/bsdf/clearcoat.cpp",
                              "return fresnel_dielectric(dot(wi, h), kClearcoatIor) * gtr1_d(h.z, alpha) * g / (4.0f * wo.z);",
                              "return fresnel_dielectric(dot(wi, h), kClearcoatIor) * ggx_d(h.z, alpha) * g / (4.0f * wo.z);"),
             "PrincipledLobes*"),
    # Improvements: no test may fail.
    Mutation("rgb_mode_exact", "improve", "mode rgb rendered exactly (hybrid, 400 bins)", STABILITY_TESTS),
    Mutation("sun_upsampling_exact", "improve", "Sun's upsampling replaced by an exact one", STABILITY_TESTS),
]


def copy_tree(destination, patch=()):
    """The repository's files (tracked and untracked, not ignored) copied to `destination`, with
    the add-on's core_loader calling the run-time hooks, and `patch` applied."""
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT, check=True,
                           capture_output=True).stdout.decode().split("\0")
    for name in filter(None, files):
        source = ROOT / name
        if source.is_file():
            target = destination / name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)
    addon = destination / "python_addon" / "morpho"
    shutil.copy2(HERE / "hooks.py", addon / "_mutation_hooks.py")
    edit(addon / "core_loader.py", '        _module = module\n',
         '        from . import _mutation_hooks  # the mutation run\'s copy only\n'
         '        _mutation_hooks.apply(module)\n        _module = module\n')
    if patch:
        edit(destination / patch[0], patch[1], patch[2])


def edit(path, old, new):
    text = path.read_text()
    if text.count(old) != 1:
        raise SystemExit(f"mutation patch: {path} holds {text.count(old)} copies of {old!r}, not one")
    path.write_text(text.replace(old, new))


def prepare_mutant(tree, patch=()):
    """The mutant copy with the unpatched sources plus `patch`, and every file a C++ mutation
    patches touched: copies keep the original times, and make must rebuild both the file a
    previous mutation patched (restored) and the one patched now."""
    copy_tree(tree, patch)
    for mutation in MUTATIONS:
        if mutation.kind == "cpp":
            (tree / mutation.patch[0]).touch()


def build_dir_for(tree, real_build):
    """MORPHO_BUILD_DIR for a copied tree: the real module, the copy's add-on packaged with it."""
    build = tree / "build"
    (build / "addon" / "addons").mkdir(parents=True, exist_ok=True)
    if not (build / "python").exists():
        (build / "python").symlink_to(real_build / "python", target_is_directory=True)
    package = build / "addon" / "addons" / "morpho"
    shutil.copytree(tree / "python_addon" / "morpho", package)
    for module in [*(real_build / "python").glob("morpho_core*.so"), *(real_build / "python").glob("libmorpho_oiio.so")]:
        shutil.copy2(module, package / module.name)  # the module and its OpenImageIO plugin
    return build


def run_pytest(tree, build, tests, mutation_name, report_path, timeout):
    """pytest on `tests` in `tree`; returns {nodeid: outcome} from the plugin's report."""
    environment = dict(os.environ, MORPHO_BUILD_DIR=str(build), MORPHO_MUTATION=mutation_name,
                       MORPHO_MUTATION_REPORT=str(report_path),
                       PYTHONPATH=os.pathsep.join([str(tree / "tests" / "mutations"), os.environ.get("PYTHONPATH", "")]))
    command = [PYTHON, "-m", "pytest", "-q", "-p", "pytest_plugin", "-p", "no:cacheprovider", *tests]
    completed = subprocess.run(command, cwd=tree, env=environment, capture_output=True, text=True, timeout=timeout)
    if not report_path.exists():
        raise RuntimeError(f"pytest wrote no report (exit {completed.returncode}):\n{completed.stdout[-3000:]}{completed.stderr[-3000:]}")
    return json.loads(report_path.read_text())


def run_gtest(build, pattern):
    binary = build / "morpho_tests"
    completed = subprocess.run([str(binary), f"--gtest_filter={pattern}", "--gtest_brief=1"], capture_output=True, text=True)
    # "[  FAILED  ] Light.AreaEllipseMatchesItsOnAxisClosedForm (14 ms)"; the summary lines
    # ("[  FAILED  ] 1 test, listed below:") name no test.
    names = [line.split("]", 1)[1].split()[0] for line in completed.stdout.splitlines() if line.startswith("[  FAILED  ]")]
    return sorted({name for name in names if "." in name})


def cpp_build(tree, jobs):
    """Configures (once) and builds the mutant copy under build/mutant/ (ccache-friendly)."""
    build = tree / "build"
    env = dict(os.environ, CMAKE_CXX_COMPILER_LAUNCHER=os.environ.get("CMAKE_CXX_COMPILER_LAUNCHER", "ccache"),
               CCACHE_BASEDIR=os.environ.get("CCACHE_BASEDIR", str(ROOT.parent)))
    if not (build / "CMakeCache.txt").exists():
        subprocess.run(["cmake", "-S", str(tree), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DPython_EXECUTABLE=/usr/bin/python3.11"], check=True, env=env, capture_output=True)
    completed = subprocess.run(["cmake", "--build", str(build), f"-j{jobs}", "--target", "addon", "morpho_tests"],
                               env=env, capture_output=True, text=True)
    if completed.returncode != 0:
        raise RuntimeError(f"mutant build failed:\n{completed.stdout[-3000:]}{completed.stderr[-3000:]}")
    return build


def failures(outcomes):
    return sorted(n for n, o in outcomes.items() if o in ("failed", "error"))


def short(nodeid):
    """tests/python/test_x.py::test_name[param] -> test_x::test_name[param]."""
    path, _, test = nodeid.partition("::")
    return f"{pathlib.Path(path).stem}::{test}"


def table(rows):
    lines = ["| mutation | kind | what | caught by (failing tests) |", "|---|---|---|---|"]
    for row in rows:
        if row["kind"] == "improve":
            verdict = ("**fails** " + ", ".join(map(short, row["failed"]))) if row["failed"] else "no failure (as it must)"
            if row["xpassed"]:
                verdict += "; XPASS " + ", ".join(map(short, row["xpassed"]))
        elif row["failed"]:
            names = list(map(short, row["failed"]))
            verdict = f"{len(names)}: " + ", ".join(names[:6]) + (f", ... (+{len(names) - 6})" if len(names) > 6 else "")
        else:
            verdict = "**NOT CAUGHT**"
        lines.append(f"| `{row['name']}` | {row['kind']} | {row['what']} | {verdict} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", nargs="*", help="mutation names")
    parser.add_argument("--cpp", action="store_true", help="also the C++ mutations (rebuilds a copy)")
    parser.add_argument("--all-tests", action="store_true", help="run all of tests/ per mutation, not the relevant files")
    parser.add_argument("--no-baseline", action="store_true", help="skip the unmutated run of the selected tests")
    parser.add_argument("--update-docs", action="store_true", help="write the table into docs/TESTING.md")
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=int, default=3600, help="seconds per pytest run")
    args = parser.parse_args()
    selected = [m for m in MUTATIONS if (not args.only or m.name in args.only) and (m.kind != "cpp" or args.cpp or args.only)]
    if args.list:
        for m in MUTATIONS:
            print(f"{m.name:34} {m.kind:8} {m.what}")
        return 0
    if not list((BUILD / "python").glob("morpho_core*.so")):
        raise SystemExit(f"no morpho_core in {BUILD / 'python'}: run 'make build' first")

    out_dir = BUILD / "mutations"
    out_dir.mkdir(parents=True, exist_ok=True)
    work = pathlib.Path(tempfile.mkdtemp(prefix="morpho-mutations-"))
    rows, started = [], time.monotonic()
    try:
        base_tree = work / "runtime"
        copy_tree(base_tree)
        base_build = build_dir_for(base_tree, BUILD)
        baseline_failed = set()
        if not args.no_baseline:
            tests = ["tests"] if args.all_tests else sorted({t for m in selected for t in m.tests})
            outcomes = run_pytest(base_tree, base_build, tests, "", work / "baseline.json", args.timeout)
            baseline_failed = set(failures(outcomes))
            print(f"baseline: {len(outcomes)} tests, {len(baseline_failed)} failing"
                  + (": " + ", ".join(sorted(baseline_failed)) if baseline_failed else ""), flush=True)
        mutant_tree = ROOT / "build" / "mutant"    # under the worktree: ccache hits for the unchanged files
        for number, mutation in enumerate(selected, start=1):
            tick = time.monotonic()
            tests = ["tests"] if args.all_tests else mutation.tests
            gtest_failed = []
            if mutation.kind in ("runtime", "improve"):
                tree, build, runtime_name = base_tree, base_build, mutation.name
            elif mutation.kind == "addon":
                tree = work / mutation.name
                copy_tree(tree, mutation.patch)
                build, runtime_name = build_dir_for(tree, BUILD), ""
            else:
                prepare_mutant(mutant_tree, mutation.patch)
                build, tree, runtime_name = cpp_build(mutant_tree, args.jobs), mutant_tree, ""
                gtest_failed = [f"morpho_tests::{name}" for name in run_gtest(build, mutation.gtest)] if mutation.gtest else []
            outcomes = run_pytest(tree, build, tests, runtime_name, work / f"{mutation.name}.json", args.timeout)
            failed = gtest_failed + [n for n in failures(outcomes) if n not in baseline_failed]
            xpassed = sorted(n for n, o in outcomes.items() if o == "xpassed")
            rows.append({"name": mutation.name, "kind": mutation.kind, "what": mutation.what, "failed": failed,
                         "xpassed": xpassed, "tests": len(outcomes), "seconds": round(time.monotonic() - tick, 1)})
            print(f"[{number}/{len(selected)}] {mutation.name}: {len(failed)} failing of {len(outcomes)} "
                  f"({rows[-1]['seconds']} s)", flush=True)
        if mutant_tree.exists():
            prepare_mutant(mutant_tree)    # the sources unpatched again (rebuilt at the next run)
    finally:
        shutil.rmtree(work, ignore_errors=True)

    report = table(rows)
    minutes = (time.monotonic() - started) / 60
    summary = (f"{sum(1 for r in rows if r['kind'] != 'improve' and r['failed'])} of "
               f"{sum(1 for r in rows if r['kind'] != 'improve')} mutations caught; "
               f"{sum(1 for r in rows if r['kind'] == 'improve' and not r['failed'])} of "
               f"{sum(1 for r in rows if r['kind'] == 'improve')} improvements fail no test ({minutes:.1f} min)")
    print("\n" + report + "\n\n" + summary)
    (out_dir / "report.md").write_text(report + "\n\n" + summary + "\n")
    (out_dir / "report.json").write_text(json.dumps(rows, indent=1))
    if args.update_docs:
        text = DOCS.read_text()
        head, _, rest = text.partition(BEGIN)
        _, _, tail = rest.partition(END)
        DOCS.write_text(f"{head}{BEGIN}\n{report}\n\n{summary}\n{END}{tail}")
    missed = [r["name"] for r in rows if (r["kind"] == "improve") == bool(r["failed"])]
    if missed:
        print("not as expected: " + ", ".join(missed))
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
