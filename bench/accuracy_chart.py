"""The speed-vs-accuracy chart (docs/accuracy.png): one column per scene, mean CIEDE2000 over
all pixels (top) and over the spectral pixels (bottom) against render seconds, log-log, the
Pareto front drawn as a step line. Uses Debian's python3-matplotlib, headless."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from pareto import pareto_front  # noqa: E402

# family -> (marker, colour); families come from accuracy.Config.family.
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


def _points(scene, attribute):
    chart = [m for m in scene.measured if m.config.role in ("chart", "reference")]
    return chart, [(m.seconds, max(getattr(m, attribute).get("mean", 0.0), ERROR_FLOOR)) for m in chart]


def plot(scenes, path):
    columns = max(1, len(scenes))
    figure, axes = plt.subplots(2, columns, figsize=(5.2 * columns, 9.0), squeeze=False)
    for column, scene in enumerate(scenes):
        for row, (attribute, title) in enumerate((("de", "all pixels"), ("de_spectral", "spectral pixels"))):
            ax = axes[row][column]
            chart, points = _points(scene, attribute)
            for m, (seconds, error) in zip(chart, points):
                family = "auto" if m.config.spectral and m.config.spectral.get("representation") == "auto" \
                    else m.config.family
                marker, colour = STYLE.get(family, ("x", "k"))
                ax.scatter(seconds, error, marker=marker, color=colour, s=90 if family == "auto" else 36,
                           label=family, zorder=3, edgecolors="k" if m.config.mode == "hybrid" else "none",
                           linewidths=0.5)
                ax.annotate(m.config.label.replace("hybrid ", "h ").replace("spectral ", "s ")
                            .replace("composite ", "comp ").replace(" (reference)", " ref"),
                            (seconds, error), fontsize=6, xytext=(3, 2), textcoords="offset points")
            front = [points[i] for i in pareto_front(points)]
            xs, ys = [p[0] for p in front], [p[1] for p in front]
            ax.step(xs, ys, where="post", color="k", lw=1.0, alpha=0.6, zorder=2, label="Pareto front")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.axhline(0.5, color="tab:green", lw=0.8, ls="--", zorder=1)
            ax.set_xlabel("render seconds (core: build + BVH + setup + tracing)")
            ax.set_ylabel(f"mean CIEDE2000, {title}")
            ax.set_title(f"{scene.name}: {title}")
            ax.grid(True, which="both", alpha=0.2)
            handles, labels = ax.get_legend_handles_labels()
            unique = dict(zip(labels, handles))
            ax.legend(unique.values(), unique.keys(), fontsize=7, loc="upper right")
    figure.suptitle("Morpho: time vs mean CIEDE2000 against full spectral at 1 nm (same samples and seed)\n"
                    "dashed: dE 0.5; the reference (error 0) drawn at 1e-3; black edge: hybrid mode", fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
