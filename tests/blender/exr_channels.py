"""Reads every channel of a (multilayer or spectral) EXR with oiiotool (openimageio-tools), as
{channel name: (H, W) float array, row 0 = top}: an independent reader, not Blender's (nor the
core's)."""
import re
import subprocess

import numpy as np


def read_exr_channels(path):
    info = subprocess.run(["oiiotool", "--info", "-v", str(path)], capture_output=True, text=True, check=True).stdout
    width, height = map(int, re.search(r":\s+(\d+) x\s+(\d+)", info).groups())
    names = [n.strip() for n in re.search(r"channel list: (.*)", info).group(1).split(", ")]
    dump = subprocess.run(["oiiotool", "--dumpdata", str(path)], capture_output=True, text=True, check=True).stdout
    rows = [list(map(float, line.split(":", 1)[1].split())) for line in dump.splitlines()
            if line.strip().startswith("Pixel (")]
    data = np.array(rows, dtype=np.float64).reshape(height, width, len(names))
    return {name: data[..., i] for i, name in enumerate(names)}


def read_spectral_exr(path):
    """A spectral EXR (Fichet et al. 2021: channels S0.<wavelength with a decimal comma>nm) as
    (wavelengths in increasing order, (H, W, C) bands in that order, (H, W, 3) RGB). The order
    comes from the channel names, not from their order in the file (EXR sorts them by name)."""
    channels = read_exr_channels(path)
    bands = {}
    for name, values in channels.items():
        match = re.fullmatch(r"S0\.(\d+),(\d+)nm", name)
        if match:
            bands[float(f"{match.group(1)}.{match.group(2)}")] = values
    wavelengths = sorted(bands)
    return (np.array(wavelengths), np.stack([bands[w] for w in wavelengths], axis=-1),
            np.stack([channels[c] for c in "RGB"], axis=-1))
