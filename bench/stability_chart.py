"""Stability where methods fail: the measurements, and the chart of them.

The error of each spectral representation against an independent reference, on the cases known
to break spectral renderers (docs/STABILITY.md): spiky lights (CIE F2, F11, an RGB LED, a
532 nm laser line) on measured reflectances, thick films (0.1-10 um), oblique to grazing
incidence, films seen from inside glass. The tests in tests/python/test_stability_*.py import
the measurement functions from here; run as a script, it writes docs/stability.csv and
docs/stability.png:

    make bench-stability     # = /usr/bin/python3 bench/stability_chart.py

References are computed here, not by the renderer: light x reflectance colours as 1 nm sums of
the CIE tables (the render range, 380-780 nm), film colours from the double-precision film solver
on a 0.02 nm grid (films of 10 um at 89.9 deg have reflectance dips ~0.1 nm wide).
"""
import csv
import os
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build")) / "python"))
sys.path.insert(0, str(ROOT / "tests" / "python"))
sys.path.insert(0, str(ROOT / "bench"))

import morpho_core  # noqa: E402
from metrics import XYZ_FROM_LINEAR_SRGB, delta_e2000, lab_from_linear_srgb, lab_from_xyz  # noqa: E402
from render_scenes import quad_arrays, rotation_x, translation, uv_sphere  # noqa: E402

LAMBDA_MIN, LAMBDA_MAX = 380, 780  # the render's default spectral range
WAVELENGTHS = np.arange(LAMBDA_MIN, LAMBDA_MAX + 1, 1.0)
CHECKER = ["CC%02d" % i for i in range(1, 25)]
TEST_COLOURS = CHECKER + ["TCS%02d" % i for i in range(1, 15)]
AUTO_TOLERANCE = 0.5  # the default of render setting spectral.tolerance (CIEDE2000)


def gaussian_line(centre_nm, sigma_nm):
    return np.exp(-0.5 * ((WAVELENGTHS - centre_nm) / sigma_nm) ** 2)


def spiky_lights():
    """SPDs on WAVELENGTHS: D65 (the smooth control), two CIE fluorescent lamps, an RGB LED
    (three bands of 19 nm FWHM) and a 532 nm laser (the narrowest line a 1 nm table holds)."""
    laser = np.where(WAVELENGTHS == 532.0, 1.0, 0.0)
    led = gaussian_line(455, 8) + 0.8 * gaussian_line(530, 8) + 0.9 * gaussian_line(625, 8)
    lights = {name: morpho_core.illuminant(name, WAVELENGTHS) for name in ("D65", "F2", "F11")}
    lights.update({"LED": led, "laser 532": laser})
    return lights


def tabulated(spd):
    return {"kind": "tabulated", "wavelengths_nm": WAVELENGTHS.tolist(), "values": np.asarray(spd).tolist()}


def reflectances(names=TEST_COLOURS):
    return np.array([morpho_core.reflectance(n, WAVELENGTHS) for n in names])


def cmf():
    return morpho_core.cmf(WAVELENGTHS)


def reference_xyz(light, refl):
    """1 nm XYZ of light x reflectance and of the light's perfect white, white Y = 1."""
    white = light @ cmf()
    return (refl * light) @ cmf() / white[1], white / white[1]


def delta_e(xyz, reference, white):
    return delta_e2000(lab_from_xyz(xyz, white), lab_from_xyz(reference, white))


def sampled_xyz(light, refl, n):
    """What the sampled representation computes: lights as bin averages, reflectances at the bin
    centres, XYZ by per-bin CMF integrals (docs/SPECTRAL.md)."""
    weights = morpho_core.xyz_weights(LAMBDA_MIN, LAMBDA_MAX, n)
    box = morpho_core.sampled_from_spectrum(WAVELENGTHS, light, LAMBDA_MIN, LAMBDA_MAX, n, "box")
    point = np.array([morpho_core.sampled_from_spectrum(WAVELENGTHS, r, LAMBDA_MIN, LAMBDA_MAX, n, "point") for r in refl])
    return (point * box) @ weights.T / (light @ cmf())[1]


def composite_basis(light, m, spikes=True):
    """The renderer's composite basis for one light: M cosine terms, Q = 2M projection nodes,
    spikes at the light's detected lines (none: Fourier only, Sun's background alone)."""
    lines = morpho_core.detect_spikes(WAVELENGTHS, light, LAMBDA_MIN, LAMBDA_MAX) if spikes else []
    return morpho_core.CompositeBasis(m, np.asarray(lines, float), LAMBDA_MIN, LAMBDA_MAX, 2 * m)


def composite_xyz(light, refl, m, spikes=True):
    """XYZ of light x reflectance in the composite basis, clamped as the film clamps a sample;
    also the energy each clamp added (value x nm)."""
    basis = composite_basis(light, m, spikes)
    light_coeffs = basis.coefficients_from_emission(WAVELENGTHS, light).astype(float)
    nodes = np.asarray(basis.evaluation_wavelengths, float)
    xyz, added = [], []
    for r in refl:
        product = basis.multiply(light_coeffs, basis.coefficients_from_values(np.interp(nodes, WAVELENGTHS, r)).astype(float))
        clamped, energy = basis.clamp_nonnegative(product.astype(float))
        xyz.append(basis.xyz(np.asarray(clamped, float)))
        added.append(energy)
    return np.array(xyz) / (light @ cmf())[1], np.array(added)


def light_reflectance_delta_e(light, refl, representation, size):
    """CIEDE2000 per reflectance of one representation ('sampled' N, 'composite' M with spikes,
    'fourier' M without) against the 1 nm reference."""
    reference, white = reference_xyz(light, refl)
    if representation == "sampled":
        xyz = sampled_xyz(light, refl, size)
    else:
        xyz = composite_xyz(light, refl, size, spikes=representation == "composite")[0]
    return delta_e(xyz, reference, white)


def checker_scene(spd):
    """ColorChecker 24 as a 6 x 4 plane of spectral_diffuse patches, one pixel per patch (row 0 =
    patches 1-6), lit by an overhead sun of strength pi with the given SPD: a patch's pixel is
    then XYZ(light x reflectance) with white Y = 1. No world light, so it is deterministic for
    the sampled and composite representations at one sample per pixel."""
    scene = morpho_core.Scene()
    corners, triangles, slots = [], [], []
    for j in range(4):
        for i in range(6):
            x, y, base = i - 3.0, 1.0 - j, len(corners)
            corners += [(x, y, 0), (x + 1, y, 0), (x + 1, y + 1, 0), (x, y + 1, 0)]
            triangles += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
            slots += [6 * j + i] * 2
    storage = np.zeros((len(corners) + 1, 3), np.float32)  # one row of padding for Embree
    storage[:-1] = corners
    mesh = scene.add_mesh("checker", storage[:-1], np.array(triangles, np.uint32), material_indices=np.array(slots, np.uint32))
    materials = [scene.add_material({"name": n, "elements": [
        {"type": "spectral_diffuse", "reflectance": {"kind": "reference", "name": n}}]}) for n in CHECKER]
    scene.add_instance(mesh, np.eye(4), materials)
    scene.add_light({"type": "SUN", "matrix": np.eye(4), "strength": np.pi, "angle": 0.0, "spectrum": tabulated(spd)})
    scene.set_world({"color": [0, 0, 0], "strength": 0.0})
    scene.set_camera({"type": "ORTHO", "matrix": translation(0, 0, 5), "ortho_scale": 6.0, "resolution_x": 6,
                      "resolution_y": 4, "clip_start": 0.01, "clip_end": 100.0})
    return scene


def checker_delta_e(result, light):
    """CIEDE2000 of each patch's pixel against the 1 nm reference of the light x its reflectance."""
    reference, white = reference_xyz(light, reflectances(CHECKER))
    xyz = result["combined"][..., :3].reshape(-1, 3).astype(float) @ XYZ_FROM_LINEAR_SRGB.T
    return delta_e(xyz, reference, white)


def film_camera(angle_deg, size=2):
    """An orthographic camera that sees the plane z = 0 at `angle_deg` from its normal; a tiny
    footprint, so even at 89.9 deg every pixel sees the same angle."""
    a = np.radians(angle_deg)
    m = rotation_x(a)
    m[:3, 3] = (0.0, -10.0 * np.sin(a), 10.0 * np.cos(a))
    return {"type": "ORTHO", "matrix": m, "ortho_scale": 0.01, "resolution_x": size, "resolution_y": size,
            "clip_start": 0.01, "clip_end": 100.0}


def film_scene(layers, substrate=1.0, ambient=1.0, angle_deg=0.0):
    """A smooth (mirror) thin film on a large plane under a uniform D65 world: every pixel is
    R(angle) x D65, whose colour is the film's colour under D65 (white = (1, 1, 1)); one sample
    per pixel is exact for the deterministic representations."""
    scene = morpho_core.Scene()
    vertices, triangles = quad_arrays(1e4)
    film = {"type": "thin_film", "layers": [{"n": n, "thickness_nm": d} for n, d in layers],
            "substrate": substrate, "ambient": ambient, "roughness": 0.0}
    material = scene.add_material({"name": "Film", "elements": [film]})
    scene.add_instance(scene.add_mesh("plane", vertices, triangles), np.eye(4), [material])
    scene.set_world({"color": [1, 1, 1], "strength": 1.0, "spectrum": {"kind": "illuminant", "name": "D65"}})
    scene.set_camera(film_camera(angle_deg))
    return scene


def film_reference_rgb(layers, angle_deg=0.0, substrate=1.0, ambient=1.0, step_nm=0.02):
    """Linear sRGB of the film under D65 (perfect reflector = 1) from the double-precision solver
    on a fine grid over the render range."""
    grid = np.arange(LAMBDA_MIN, LAMBDA_MAX + step_nm / 2, step_nm)
    r = morpho_core.thin_film_reflectance(grid, np.radians(angle_deg), layers, substrate, ambient)
    d65, c = morpho_core.illuminant("D65", grid), morpho_core.cmf(grid)
    return morpho_core.linear_srgb_from_xyz((r * d65) @ c / (d65 @ c[:, 1]))


def pixel_delta_e(result, reference_rgb):
    """CIEDE2000 of the first pixel against a reference linear sRGB colour (white Y = 1)."""
    pixel = result["combined"][0, 0, :3].astype(float)
    return float(delta_e2000(lab_from_linear_srgb(pixel), lab_from_linear_srgb(reference_rgb)))


# Render settings of the film comparison; sampled 16 is the default hybrid setting.
FILM_CONFIGS = {
    "rgb (3 wavelengths)": {"mode": "rgb"},
    "rgb_integrated": {"mode": "rgb_integrated"},
    "sampled 16": {"spectral": {"samples": 16}},
    "sampled 16, films x4": {"spectral": {"samples": 16, "film_samples_per_bin": 4}},
    "composite 16": {"spectral": {"representation": "composite", "fourier_terms": 16}},
    "auto": {"spectral": {"representation": "auto"}},
}


def render_film(layers, config, angle_deg=0.0, substrate=1.0, ambient=1.0):
    return film_scene(layers, substrate, ambient, angle_deg).render({"samples": 1, "max_depth": 2, "spectrum": True,
                                                                     **FILM_CONFIGS[config]})


def glass_scene(light_spectrum, size=24):
    """A dispersive flint-like glass ball (Cauchy n = 1.6 + 0.012 um^2 / l^2: 1.675 at 400 nm,
    1.625 at 700 nm) on a spectral ColorChecker-white ground under a sun with the given spectrum:
    refraction, total internal reflection inside the ball, caustic-free direct light."""
    scene = morpho_core.Scene()
    gv, gt = quad_arrays(half=4.0, z=-1.0)
    ground = scene.add_material({"name": "Ground", "elements": [
        {"type": "spectral_diffuse", "reflectance": {"kind": "reference", "name": "CC19"}}]})
    scene.add_instance(scene.add_mesh("ground", gv, gt), np.eye(4), [ground])
    lam = np.arange(360.0, 831.0, 10.0)
    n = {"wavelengths_nm": lam.tolist(), "n": (1.6 + 0.012 / (lam / 1000.0) ** 2).tolist(), "k": [0.0] * len(lam)}
    glass = scene.add_material({"name": "Glass", "elements": [{"type": "spectral_dielectric", "n": n}]})
    sv, st, sn = uv_sphere(1.0, 20, 40)
    scene.add_instance(scene.add_mesh("ball", sv, st, corner_normals=sn), np.eye(4), [glass])
    scene.add_light({"type": "SUN", "matrix": rotation_x(0.3), "strength": 3.0, "spectrum": light_spectrum})
    scene.set_world({"color": [0.1, 0.1, 0.1], "strength": 1.0})
    camera = rotation_x(1.1)
    camera[:3, 3] = (0.0, -4.2, 2.4)
    scene.set_camera({"type": "PERSP", "matrix": camera, "lens": 40.0, "resolution_x": size, "resolution_y": size})
    return scene


RGB_PASSES = ("combined", "rgb_part", "spectral_part")


def pass_bounds(result):
    """What "in bounds" means for a render: every pass finite; every RGB pass a realisable colour
    (its XYZ >= 0: linear sRGB itself goes negative for colours outside the sRGB gamut, such as a
    laser line's, without any negative energy); the spectrum pass >= 0; no dropped samples. Also
    the energy the composite clamp added, as a fraction of the spectral energy of the image."""
    passes = RGB_PASSES + ("spectrum",)
    finite = all(result[p] is None or bool(np.all(np.isfinite(result[p]))) for p in passes)
    min_xyz, peak_y = 0.0, 0.0
    for p in RGB_PASSES:
        if result[p] is not None:
            xyz = result[p][..., :3].reshape(-1, 3).astype(float) @ XYZ_FROM_LINEAR_SRGB.T
            min_xyz, peak_y = min(min_xyz, float(xyz.min())), max(peak_y, float(xyz[:, 1].max()))
    spectrum = result["spectrum"]
    min_spectrum, peak_spectrum, clamped_fraction = 0.0, 0.0, 0.0
    if spectrum is not None:
        s = spectrum.astype(float)
        min_spectrum, peak_spectrum = float(s.min()), float(s.max())
        channel_nm = (LAMBDA_MAX - LAMBDA_MIN) / s.shape[-1]
        samples = result["stats"]["primary_rays"]  # camera samples; each one splats once
        energy = s.sum() * channel_nm * samples / (s.shape[0] * s.shape[1])
        clamped_fraction = result["stats"]["clamped_spectral_energy"] / max(energy, 1e-30)
    return {"finite": finite, "min_xyz": min_xyz, "peak_y": peak_y, "min_spectrum": min_spectrum,
            "peak_spectrum": peak_spectrum, "dropped": result["stats"]["dropped_samples"],
            "clamped_fraction": clamped_fraction}


def auto_choice(result):
    """The configuration auto chose, from the stats line ('auto: sampled 64 bins, worst ...')."""
    text = result["stats"]["spectral"]
    return text.split(",")[0].replace("auto: ", "") if text.startswith("auto:") else text


def chosen_bins(result):
    choice = auto_choice(result)
    return int(choice.split("sampled ")[1].split(" bins")[0]) if choice.startswith("sampled") else None


def upsampling_round_trip(rgb, method, kind):
    """(spectrum on the CIE domain 360-830 nm, the RGB it reproduces, the RGB it should: the
    input clamped as docs/SPECTRAL.md says, [0, 1] for reflectances, >= 0 for illuminants)."""
    wl = np.arange(360.0, 831.0)
    s = morpho_core.spectrum_from_linear_srgb(np.asarray(rgb, float), wl, method, kind)
    if kind == "reflectance":
        back = morpho_core.linear_srgb_from_xyz(morpho_core.xyz_from_reflectance(wl, s, "D65"))
        target = np.clip(rgb, 0.0, 1.0)
    else:
        back = morpho_core.linear_srgb_from_xyz(morpho_core.xyz_from_emission(wl, s))
        target = np.maximum(rgb, 0.0)
    return s, back, target


def rgb_delta_e(rgb, reference_rgb, white_luminance=1.0):
    return float(delta_e2000(lab_from_linear_srgb(rgb, white_luminance), lab_from_linear_srgb(reference_rgb, white_luminance)))


# ---------------------------------------------------------------------------------------------
# The chart: `python3 bench/stability_chart.py [--out-dir docs]`.

SAMPLED_SIZES = [4, 6, 8, 12, 16, 20, 24, 32, 40, 48, 64, 81]
COMPOSITE_SIZES = [4, 8, 16]
FILM_THICKNESSES_NM = sorted(set(np.round(np.geomspace(100, 10000, 31)).astype(int)) | {300, 2000, 3000, 5000})
TABLE_THICKNESSES_NM = [100, 300, 1000, 2000, 3000, 5000, 10000]
AUTO_ANGLES_DEG = [0, 15, 30, 45, 55, 60, 65, 70, 75, 78, 80, 82, 84, 85, 86, 87, 88, 89, 89.5, 89.9]
SATURATED = {"red (1,0,0)": (1, 0, 0), "green (0,1,0)": (0, 1, 0), "blue (0,0,1)": (0, 0, 1),
             "yellow (1,1,0)": (1, 1, 0), "cyan (0,1,1)": (0, 1, 1), "magenta (1,0,1)": (1, 0, 1)}


def spiky_rows():
    rows, refl = [], reflectances()
    for name, light in spiky_lights().items():
        for n in SAMPLED_SIZES:
            d = light_reflectance_delta_e(light, refl, "sampled", n)
            rows.append(("spiky light", name, "sampled", n, d.mean(), d.max()))
        for rep in ("composite", "fourier"):
            for m in COMPOSITE_SIZES:
                d = light_reflectance_delta_e(light, refl, rep, m)
                rows.append(("spiky light", name, rep, m, d.mean(), d.max()))
        for wavelengths in (4, 5) if name == "D65" else (4,):
            for spp in (1, 4, 16, 64, 256):
                result = checker_scene(light).render({"samples": spp, "spectral": {"representation": "hero", "samples": wavelengths}})
                d = checker_delta_e(result, light)
                rows.append(("spiky light, hero render", name, "hero %d @ spp" % wavelengths, spp, d.mean(), d.max()))
        d = checker_delta_e(checker_scene(light).render({"samples": 1, "spectral": {"representation": "auto"}}), light)
        rows.append(("spiky light, auto render", name, "auto", 0, d.mean(), d.max()))
    return rows


def film_rows():
    rows = []
    for d_nm in FILM_THICKNESSES_NM:
        layers = [(1.5, float(d_nm))]
        reference = film_reference_rgb(layers)
        for config in FILM_CONFIGS:
            result = render_film(layers, config)
            note = auto_choice(result) if config == "auto" else ""
            rows.append(("film thickness, 0 deg", "n 1.5 free-standing", config, int(d_nm), pixel_delta_e(result, reference), note))
    for d_nm in (1000, 3000, 5000):
        layers = [(1.5, float(d_nm))]
        for angle in AUTO_ANGLES_DEG:
            reference = film_reference_rgb(layers, angle)
            for config in ("sampled 16", "auto"):
                result = render_film(layers, config, angle)
                note = auto_choice(result) if config == "auto" else ""
                rows.append(("film angle", "n 1.5, %d nm" % d_nm, config, angle, pixel_delta_e(result, reference), note))
    return rows


def upsampling_rows():
    rows = []
    for label, rgb in SATURATED.items():
        for method in ("jakob_hanika", "sun"):
            for kind in ("reflectance", "illuminant"):
                s, back, target = upsampling_round_trip(rgb, method, kind)
                rows.append(("saturated rgb", label, method + " " + kind, 0, rgb_delta_e(back, target),
                             "max |rgb error| %.2e; spectrum in [%.3g, %.3g]" % (np.abs(back - target).max(), s.min(), s.max())))
    return rows


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def series(case, name, config):
        pts = [(r[3], r[4]) for r in rows if r[0] == case and r[1] == name and r[2] == config]
        return np.array(pts).T if pts else (np.array([]), np.array([]))

    def finish(ax, legend_size=8, **labels):  # axes labels, the auto tolerance line, the legend
        ax.set(**labels)
        ax.axhline(AUTO_TOLERANCE, color="grey", ls=":", lw=1)
        ax.legend(fontsize=legend_size, ncol=2 if legend_size < 7 else 1)  # the 10-entry legend in two columns

    fig, axes = plt.subplots(2, 3, figsize=(16, 9.5))
    lights = list(spiky_lights())
    colours = dict(zip(lights, ["k", "tab:blue", "tab:red", "tab:green", "tab:purple"]))
    ax = axes[0, 0]
    for name in lights:
        x, y = series("spiky light", name, "sampled")
        ax.plot(x, y, "o-", color=colours[name], label=name, ms=3)
    finish(ax, xscale="log", yscale="log", xlabel="sampled bins N", ylabel="mean CIEDE2000 over 38 colours",
           title="Sampled N: light x reflectance vs 1 nm")
    ax = axes[0, 1]
    for name in lights:
        for config, style in (("composite", "o-"), ("fourier", "x--")):
            x, y = series("spiky light", name, config)
            ax.plot(x, np.maximum(y, 1e-3), style, color=colours[name], ms=4,
                    label=name + (" with spikes" if config == "composite" else " Fourier only"))
    finish(ax, 6, xscale="log", yscale="log", xlabel="background terms M", ylabel="mean CIEDE2000 over 38 colours",
           title="Composite (Sun) with / without spikes (exact = 1e-3)")
    ax.set_xticks(COMPOSITE_SIZES, [str(m) for m in COMPOSITE_SIZES])
    ax.minorticks_off()
    ax = axes[0, 2]
    for name in lights:
        x, y = series("spiky light, hero render", name, "hero 4 @ spp")
        ax.plot(x, y, "o-", color=colours[name], label=name + ", 4 wavelengths", ms=3)
    x, y = series("spiky light, hero render", "D65", "hero 5 @ spp")
    ax.plot(x, y, "s--", color="k", label="D65, 5 wavelengths", ms=3)
    finish(ax, xscale="log", yscale="log", xlabel="samples per pixel", ylabel="mean CIEDE2000 (ColorChecker render)",
           title="Hero (render): 4 wavelengths stall below ~50 spp")
    ax = axes[1, 0]
    for config in FILM_CONFIGS:
        x, y = series("film thickness, 0 deg", "n 1.5 free-standing", config)
        label = config + (" (= sampled 16)" if config == "rgb_integrated" else "")
        ax.plot(x / 1000.0, np.maximum(y, 1e-3), "o-", ms=3, label=label, lw=2.5 if config == "rgb_integrated" else 1.2)
    finish(ax, xscale="log", yscale="log", xlabel="film thickness (um), n = 1.5, normal incidence",
           ylabel="CIEDE2000 vs 0.02 nm", title="Thick films alias (render)")
    ax = axes[1, 1]
    for d_nm, colour in ((1000, "tab:blue"), (3000, "tab:orange"), (5000, "tab:red")):
        for config, style in (("auto", "o-"), ("sampled 16", "x:")):
            x, y = series("film angle", "n 1.5, %d nm" % d_nm, config)
            ax.plot(x, np.maximum(y, 1e-3), style, color=colour, ms=3, label="%s, %.0f um" % (config, d_nm / 1000))
    finish(ax, 7, yscale="log", xlabel="incidence angle (deg)", ylabel="CIEDE2000 vs 0.02 nm",
           title="Oblique to grazing: auto checks cos 1..0.2 only")
    ax = axes[1, 2]
    labels = list(SATURATED)
    for k, (config, colour) in enumerate((("jakob_hanika reflectance", "tab:blue"), ("sun reflectance", "tab:orange"),
                                          ("jakob_hanika illuminant", "tab:cyan"), ("sun illuminant", "tab:red"))):
        y = [next(r[4] for r in rows if r[0] == "saturated rgb" and r[1] == lab and r[2] == config) for lab in labels]
        ax.bar(np.arange(len(labels)) + 0.2 * k - 0.3, np.maximum(y, 1e-4), 0.2, color=colour, label=config)
    ax.set(yscale="log", ylabel="round-trip CIEDE2000 (< 1e-4 drawn at 1e-4)", title="Saturated RGB -> spectrum -> RGB")
    ax.set_xticks(np.arange(len(labels)), labels, rotation=30, fontsize=8)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=72)


def summary(rows):
    """The tables of docs/STABILITY.md, as markdown, from the rows."""
    def pick(case, subject, config, x):
        return next(r for r in rows if r[0] == case and r[1] == subject and r[2] == config and r[3] == x)
    lights = list(spiky_lights())
    out = ["| representation | " + " | ".join(lights) + " |", "|---" * (len(lights) + 1) + "|"]
    for config, sizes in (("sampled", [4, 8, 16, 24, 32, 48, 64, 81]), ("composite", COMPOSITE_SIZES), ("fourier", COMPOSITE_SIZES)):
        for n in sizes:
            cells = ["%.2f / %.2f" % pick("spiky light", light, config, n)[4:6] for light in lights]
            out.append("| %s %d | %s |" % (config, n, " | ".join(cells)))
    for spp in (1, 4, 16, 64, 256):
        cells = ["%.2f / %.2f" % pick("spiky light, hero render", light, "hero 4 @ spp", spp)[4:6] for light in lights]
        out.append("| hero 4, %d spp (render) | %s |" % (spp, " | ".join(cells)))
    cells = ["%.2f / %.2f" % pick("spiky light, auto render", light, "auto", 0)[4:6] for light in lights]
    out += ["| auto (render) | %s |" % " | ".join(cells), ""]
    out += ["| film (n 1.5), 0 deg | " + " | ".join(FILM_CONFIGS) + " |", "|---" * (len(FILM_CONFIGS) + 1) + "|"]
    for d_nm in TABLE_THICKNESSES_NM:
        cells = ["%.2f" % pick("film thickness, 0 deg", "n 1.5 free-standing", c, d_nm)[4] for c in FILM_CONFIGS]
        cells[-1] += " (%s)" % pick("film thickness, 0 deg", "n 1.5 free-standing", "auto", d_nm)[5].replace("sampled ", "")
        out.append("| %.1f um | %s |" % (d_nm / 1000, " | ".join(cells)))
    out += ["", "| angle (deg) | " + " | ".join("%d um: sampled 16 / auto" % d for d in (1, 3, 5)) + " |", "|---" * 4 + "|"]
    for angle in AUTO_ANGLES_DEG:
        cells = ["%.2f / %.2f" % (pick("film angle", "n 1.5, %d nm" % d, "sampled 16", angle)[4],
                                  pick("film angle", "n 1.5, %d nm" % d, "auto", angle)[4]) for d in (1000, 3000, 5000)]
        out.append("| %g | %s |" % (angle, " | ".join(cells)))
    return "\n".join(out)


def main(argv):
    out_dir = pathlib.Path(argv[argv.index("--out-dir") + 1]) if "--out-dir" in argv else ROOT / "docs"
    rows = spiky_rows() + film_rows() + upsampling_rows()
    with open(out_dir / "stability.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "subject", "configuration", "x", "delta_e", "delta_e_max_or_note"])
        for r in rows:
            w.writerow([r[0], r[1], r[2], r[3], "%.4f" % r[4], ("%.4f" % r[5]) if isinstance(r[5], float) else r[5]])
    plot(rows, out_dir / "stability.png")
    print(summary(rows))
    print("wrote", out_dir / "stability.csv", "and", out_dir / "stability.png", "(%d rows)" % len(rows))


if __name__ == "__main__":
    main(sys.argv)
