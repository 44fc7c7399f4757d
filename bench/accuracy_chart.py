"""The speed-vs-accuracy chart (docs/accuracy.png): one column per scene, mean CIEDE2000 over
all pixels (top) and over the spectral pixels (bottom) against render seconds, log-log, both
integrators (Whitted filled, path hollow), each one's Pareto front drawn as a step line. Uses Debian's python3-matplotlib, headless.

Drawn from the rows of docs/accuracy.csv, so the chart can be redrawn without rendering:
    /usr/bin/python3 bench/accuracy_chart.py docs/accuracy.csv docs/accuracy.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from pareto import pareto_front  # noqa: E402

# family (the CSV's column) -> (marker, colour)
STYLE = {
    "rgb": ("s", "0.35"),
    "hybrid sampled": ("o", "tab:blue"),
    "hybrid composite": ("D", "tab:cyan"),
    "hybrid hero": ("^", "tab:purple"),
    "spectral sampled": ("o", "tab:red"),
    "spectral composite": ("D", "tab:orange"),
    "spectral hero": ("^", "tab:brown"),
    "auto": ("*", "tab:green"),
}
ERROR_FLOOR = 1e-3  # the reference (error 0) is drawn here on the log axis
METRICS = (("de_mean", "all pixels"), ("de_spectral_mean", "spectral pixels"))


def chart_points(rows):
    """{scene: [row]} of the plotted rows (not the 2x-samples convergence checks)."""
    scenes = {}
    for row in rows:
        if row["family"] not in ("check", "bias") and row["seconds"] not in ("", None):
            scenes.setdefault(row["scene"], []).append(row)
    return scenes


def short_label(label):
    return (label.replace("hybrid ", "h ").replace("spectral ", "s ").replace("composite ", "comp ")
            .replace(" (reference)", " ref").replace(" (3 wavelengths)", "").replace(" (scene settings)", " scene"))


def plot(rows, path):
    """Whitted tracer's points filled, the path integrator's hollow (rows without an integrator
    column are the Whitted tracer's), each with its own Pareto front: solid and dashed."""
    scenes = chart_points(rows)
    columns = max(1, len(scenes))
    figure, axes = plt.subplots(2, columns, figsize=(5.4 * columns, 9.6), squeeze=False)
    handles = {}
    for column, (scene, points) in enumerate(scenes.items()):
        for row_index, (metric, title) in enumerate(METRICS):
            ax = axes[row_index][column]
            for integrator, front_style in (("whitted", "-"), ("path", "--")):
                mine = [p for p in points if p.get("integrator", "whitted") == integrator]
                if not mine:
                    continue
                xy = [(float(p["seconds"]), max(float(p[metric]), ERROR_FLOOR)) for p in mine]
                for p, (seconds, error) in zip(mine, xy):
                    marker, colour = STYLE.get(p["family"], ("x", "k"))
                    size = 110 if p["family"] == "auto" else 36
                    if integrator == "path":
                        handles[p["family"]] = ax.scatter(seconds, error, marker=marker, facecolors="none",
                                                          edgecolors=colour, s=size, zorder=3, linewidths=1.2)
                    else:
                        handles[p["family"]] = ax.scatter(
                            seconds, error, marker=marker, color=colour, s=size, zorder=3,
                            edgecolors="k" if p["mode"] == "hybrid" else "none", linewidths=0.6)
                    ax.annotate(short_label(p["label"]), (seconds, error), fontsize=6, xytext=(3, 2),
                                textcoords="offset points")
                front = [xy[i] for i in pareto_front(xy)]
                (handles[f"Pareto front ({integrator})"],) = ax.step(
                    [p[0] for p in front], [p[1] for p in front], where="post", color="k", lw=1.0, alpha=0.6,
                    ls=front_style, zorder=2)
            ax.axhline(0.5, color="tab:green", lw=0.8, ls=":", zorder=1)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("seconds (core: build + BVH + setup + tracing + film)")
            ax.set_ylabel(f"mean CIEDE2000, {title}")
            ax.set_title(f"{scene}: {title}")
            ax.grid(True, which="both", alpha=0.2)
    figure.legend(handles.values(), handles.keys(), loc="lower center", ncol=min(10, len(handles)), fontsize=8)
    figure.suptitle("Morpho: time vs mean CIEDE2000 against full spectral at 1 nm (same samples and seed, same "
                    "integrator); filled: Whitted tracer (black edge: hybrid), hollow: path integrator (8 bounces); "
                    "dotted: dE 0.5; references drawn at 1e-3", fontsize=9)
    figure.tight_layout(rect=(0, 0.04, 1, 0.97))
    figure.savefig(path, dpi=110)
    plt.close(figure)


def main():
    if len(sys.argv) != 3:
        raise SystemExit("usage: accuracy_chart.py accuracy.csv accuracy.png")
    with open(sys.argv[1]) as f:
        plot(list(csv.DictReader(f)), sys.argv[2])


if __name__ == "__main__":
    main()
