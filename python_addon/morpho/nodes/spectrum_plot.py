"""The curve of a spectrum dict as a small RGBA image, for the Spectrum node's preview (Blender's
Python cannot draw curve widgets). Pure numpy plus the core module passed in; no bpy.

Rows of the image are bottom-up, as Blender's image and preview pixels are.
"""

import numpy as np

# 1 nm, so that emission lines (1 nm wide) show; each image column shows its bin's maximum.
PLOT_WAVELENGTHS_NM = np.arange(380.0, 781.0, 1.0)
BACKGROUND = (0.06, 0.06, 0.06, 1.0)
GRID = (0.16, 0.16, 0.16, 1.0)
CURVE = (0.95, 0.95, 0.95, 1.0)


def spectrum_values(core, desc, wavelengths_nm):
    """Values of a spectrum dict (docs/ARCHITECTURE.md) at the wavelengths, evaluated by the core
    exactly as a render builds it. Raises ValueError (the core's message) for bad data, e.g. a
    malformed CSV file."""
    return np.asarray(core.spectrum_values(desc, np.asarray(wavelengths_nm, dtype=np.float64)), dtype=np.float64)


def band_colors(core, wavelengths_nm):
    """A displayable colour per wavelength (the CMFs in linear sRGB, clipped and normalised), to
    fill the area under the curve with the colours of the spectrum."""
    rgb = core.linear_srgb_from_xyz(core.cmf(np.asarray(wavelengths_nm, dtype=np.float64)))
    rgb = np.clip(rgb, 0.0, None)
    peak = rgb.max(axis=1, keepdims=True)
    return np.where(peak > 0.0, rgb / np.maximum(peak, 1e-12), 0.0) * 0.8


def plot_rgba(values, colors, width=128, height=128, y_max=None):
    """(height * width * 4) float32 pixels, bottom row first: the area under the curve in the
    wavelengths' colours, the curve on top, grid lines at every 100 nm of 380-780 nm.

    `values` (and `colors`, (N, 3)) are sampled at even steps (PLOT_WAVELENGTHS_NM); each
    column shows the maximum of its share of them. `y_max` fixes the top of the plot (1 for
    reflectances), else it is the curve's maximum."""
    values = np.nan_to_num(np.asarray(values, dtype=np.float64), nan=0.0, posinf=0.0, neginf=0.0)
    values = np.maximum(values, 0.0)
    top = y_max if y_max else float(values.max())
    top = top if top > 0.0 else 1.0
    bins = np.array_split(np.arange(len(values)), width)
    curve = np.array([values[b].max() if len(b) else 0.0 for b in bins]) / top * (height - 2)
    column_colors = np.array([colors[b].mean(axis=0) if len(b) else (0.0, 0.0, 0.0) for b in bins])

    image = np.empty((height, width, 4), dtype=np.float32)
    image[...] = BACKGROUND
    for step in range(1, 4):  # 480, 580, 680 nm: the grid of a 380-780 nm plot
        image[:, int(round(step * 100.0 / 400.0 * (width - 1)))] = GRID
    rows = np.arange(height)[:, None]
    under = rows < curve[None, :]
    image[..., :3] = np.where(under[..., None], column_colors[None, :, :], image[..., :3])
    line = np.clip(np.round(curve).astype(int), 0, height - 1)
    image[line, np.arange(width)] = CURVE
    # Join steep steps of the curve with vertical strokes, so that spikes stay visible.
    previous = np.concatenate(([line[0]], line[:-1]))
    for x in np.nonzero(np.abs(line - previous) > 1)[0]:
        low, high = sorted((line[x], previous[x]))
        image[low:high + 1, x] = CURVE
    return image.reshape(-1)
