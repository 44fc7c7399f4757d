"""Image comparisons for the Cycles parity suite (pure numpy; no Blender)."""
from dataclasses import dataclass, field

import numpy as np

LIGHT_CASES = ["sun", "point", "spot", "area_square", "area_rectangle", "area_disk", "area_ellipse",
               "world", "sun_textured", "sun_alpha", "hdr_world", "sun_principled_diffuse",
               "sun_principled_clearcoat", "world_principled_sheen", "sun_principled_specular",
               "sun_principled_anisotropic", "sun_clearcoat_smooth_over_bump", "sun_clearcoat_normal",
               "world_rough_transmission", "world_tinted_glass_smooth", "world_tinted_glass_rough"]
# Whole textured scenes from files (a PNG Image Texture, a tangent-space Normal Map from a PNG):
# issue 11's floor, 3 % per block at the 90th percentile.
TEXTURED_SCENE_CASES = ["sun_image_png", "sun_normal_map"]
SILHOUETTE_CASES = ["persp_auto_wide", "persp_auto_tall", "persp_horizontal_tall",
                    "persp_vertical_wide", "persp_shift", "persp_clipped", "ortho_auto_wide",
                    "ortho_vertical_tall", "ortho_horizontal_shift"]
BLOCKS = (4, 4)
# Blocks darker than this fraction of the brightest block are compared in absolute terms: a
# relative error there says nothing, but light where Cycles has none must still fail.
DARK_FRACTION = 0.05


def load_pair(out, results, case):
    errors = results[case]["errors"]
    assert not errors, f"{case}: render failed: {errors}"
    return np.load(out / f"{case}_cycles.npy"), np.load(out / f"{case}_morpho.npy")


def image_blocks(image, blocks):
    """(row, col, pixels (n, 3)) of each block of a rows x cols grid over the image's RGB."""
    rows, cols = blocks
    height, width = image.shape[:2]
    for i in range(rows):
        for j in range(cols):
            yield i, j, image[i * height // rows:(i + 1) * height // rows,
                              j * width // cols:(j + 1) * width // cols, :3].reshape(-1, 3)


def block_means(image, blocks):
    """(rows, cols, 3) mean RGB of each block of the image."""
    means = np.empty((*blocks, 3))
    for i, j, block in image_blocks(image, blocks):
        means[i, j] = block.mean(axis=0)
    return means


@dataclass
class BlockReport:
    compared: int = 0
    failures: list = field(default_factory=list)


def compare_blocks(reference, test, blocks, tolerance):
    """Per block and channel: |test - reference| <= tolerance * reference for lit blocks,
    <= tolerance * brightest block for dark ones."""
    ref, got = block_means(reference, blocks), block_means(test, blocks)
    brightest = ref.max()
    report = BlockReport()
    for (i, j, c), value in np.ndenumerate(ref):
        lit = value > DARK_FRACTION * brightest
        allowed = tolerance * (value if lit else brightest)
        report.compared += int(lit)
        if abs(got[i, j, c] - value) > allowed:
            report.failures.append((i, j, c, round(float(value), 5), round(float(got[i, j, c]), 5)))
    return report


def block_errors(reference, test, blocks):
    """Relative error of every block's mean, per channel (as compare_blocks measures it: against
    the reference block when lit, against DARK_FRACTION of the brightest block when dark)."""
    ref, got = block_means(reference, blocks), block_means(test, blocks)
    floor = DARK_FRACTION * ref.max()
    return np.abs(got - ref) / np.maximum(ref, floor)


def block_p90(reference, test, blocks):
    """90th percentile of block_errors: most of the image agrees to this."""
    return float(np.percentile(block_errors(reference, test, blocks), 90))


def mask_iou(alpha_a, alpha_b, threshold=0.5):
    a, b = alpha_a > threshold, alpha_b > threshold
    union = np.count_nonzero(a | b)
    return np.count_nonzero(a & b) / union if union else 1.0


def write_comparison(out, case, reference, test, channel=None):
    """Side by side: reference | test | 4 x |difference|, as an 8-bit PNG; returns the path."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image

    def view(image):
        data = image[..., channel:channel + 1].repeat(3, axis=2) if channel is not None else image[..., :3]
        return np.clip(data / max(float(reference[..., :3].max()), 1e-6), 0.0, 1.0) ** (1 / 2.2)

    difference = np.abs(test - reference)
    panel = np.concatenate([view(reference), view(test), np.clip(4 * view(difference), 0, 1)], axis=1)
    path = out / f"{case}_compare.png"
    matplotlib.image.imsave(str(path), panel)
    return path
