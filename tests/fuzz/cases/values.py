"""Values that break things: numbers, strings, matrices and motion keys, wrong with certainty or maybe."""

import numpy as np


NAN, INF = float("nan"), float("inf")
BAD_NUMBERS = [NAN, INF, -INF, np.float32("nan"), np.float64("inf")]
ODD_NUMBERS = [0.0, -0.0, -1.0, -1e-30, 1e-30, 1e-11, 1e11, 1e30, -1e30, 1e38, 3.5e38, 1e300, -1e300,
               2 ** 31, 2 ** 63, 10 ** 30, -(2 ** 31), 7, 0.5, 1.0, 100000, np.int64(3), np.float32(2.5)]
NOT_NUMBERS = ["1.0", "", "\0", b"bytes", [1.0], {}, object(), complex(1, 2), [NAN], (1, 2)]
ODD_STRINGS = ["", "nonsense", "\0", "PERSP\0", "ü", "\ud800", "x" * 10000, "D65 ", "d65", "POINT"]


def odd_value(rng, kind="number"):
    """A value that is wrong for `kind` with certainty (True) or maybe (False), and which."""
    roll = rng.random()
    if kind == "number":
        if roll < 0.35:
            return rng.choice(BAD_NUMBERS), True
        if roll < 0.55:
            return rng.choice(NOT_NUMBERS), True
        return rng.choice(ODD_NUMBERS), False
    if kind == "string":
        if roll < 0.4:
            return rng.choice([5, 1.5, None, [], {}, b"AREA", True]), roll < 0.3
        return rng.choice(ODD_STRINGS), False
    if kind == "bool":
        if roll < 0.6:
            return rng.choice(["no", "yes", 2, -1, 0.5, [], {}, NAN]), True
        return rng.choice([True, False, 0, 1, np.bool_(True)]), False
    if kind == "color":
        choices = [([NAN, 0, 0], True), ([1, 1], True), ([1, 1, 1, 1, 1, 1, 1], True), ("red", True),
                   ([INF] * 3, True), ([-1, 0.5, 0.5], False), ([2.0, 2.0, 2.0], False), ([1e30] * 3, False),
                   ([1e39] * 3, True), (5.0, True), ([[1], [2], [3]], True), (np.array([0.5, 0.5, 0.5]), False),
                   ([0.5, "g", 0.5], True), ([0, 0, 0], False), ([1e-40] * 3, False)]
        return rng.choice(choices)
    if kind == "matrix":
        return odd_matrix(rng)
    if kind == "index":  # a refractive index: number, complex, material name or n,k table
        return rng.choice([(NAN, True), (INF, True), (-1.0, True), (complex(1, -1), True), (1e30, True), (0.0, True),
                           ("unobtainium", True), ({}, True), ([1.5], True), (complex(2, 0.5), False), (1e-30, False),
                           (999.0, False), ("water", False), ({"wavelengths_nm": [300.0, 900.0], "n": [1.4, 1.6]}, False),
                           ({"wavelengths_nm": [500.0, 400.0], "n": [1, 1], "k": [0, 0]}, True)])
    if kind == "list":
        return rng.choice([(5, True), ("abc", True), ({}, True), ([], False), ([None], True), ([5], True)])
    if kind == "numbers":  # a list of non-negative numbers (the shutter curve)
        return rng.choice([([NAN, 1.0], True), ([-1.0, 1.0], True), ([0.0, 0.0], True), ([1e39], True), ("curve", True),
                           ([1.0] * 5000, True), ([1.0, "a"], True), ([], False), ([0.0, 1e6], False), ([1e300], True),
                           (np.linspace(0, 1, 256), False), ([INF], True), (5.0, True)])
    if kind == "int":
        return rng.choice([(1.5, True), ("3", True), (NAN, True), (None, False), (-1, False), (2 ** 40, True),
                           (np.int64(2), False), (16384, False), (16385, False), (0, False), ([1], True), (True, False)])
    if kind == "motion":  # motion keys: a list of 2..129 finite 4x4 matrices
        return odd_motion(rng)
    if kind == "dict":
        return rng.choice([(5, True), ("abc", True), ([], True), ({}, False), ({"kind": None}, False)])
    return None, False


def odd_matrix(rng):
    """(matrix, certainly invalid as a camera or light matrix)."""
    m = np.eye(4)
    roll = rng.randrange(12)
    if roll == 0:
        return np.full((4, 4), NAN), True
    if roll == 1:
        m[0, 3] = 1e30
        return m, True
    if roll == 2:
        return np.zeros((4, 4)), True
    if roll == 3:
        m[:3, :3] *= 1e-11
        return m, False
    if roll == 4:
        m[2, 2] = INF
        return m, True
    if roll == 5:
        return np.eye(3), True
    if roll == 6:
        return "identity", True
    if roll == 7:
        return [[1, 0, 0, 0]] * 4, False  # singular but finite
    if roll == 8:
        m[:3, :3] *= 1e11
        return m, False
    if roll == 9:
        m[3] = [1, 2, 3, 4]
        return m, False
    if roll == 10:
        return np.eye(4, dtype=np.float32)[:, ::-1], False
    return [[None] * 4] * 4, True


def odd_motion(rng, still=None):
    """(motion keys, certainly invalid for any camera or object), around the placement `still`."""
    roll = rng.randrange(12)
    still = look_down(6.0) if still is None else still
    if roll == 0:
        return [still, np.full((4, 4), NAN)], True
    if roll == 1:
        return [still], True  # one key
    if roll == 2:
        return [still] * 130, True  # beyond Embree's 129 time steps
    if roll == 3:
        return [still] * 129, False
    if roll == 4:
        m = still.copy()
        m[0, 3] = 1e30
        return [still, m], True
    if roll == 5:
        m = still.copy()
        m[:3, :3] = 0.0  # scale 0 mid-shutter: a camera rejects it, an object renders still
        return [still, m], False
    if roll == 6:
        return "keys", True
    if roll == 7:
        return [still, np.eye(3)], True
    if roll == 8:
        return np.stack([still, still, still]), False  # a (3, 4, 4) array
    if roll == 9:
        m = still.copy()
        m[2, 2] = INF
        return [m, still], True
    if roll == 10:
        return {"keys": [still, still]}, True
    m = still.copy()
    m[:3, :3] *= 1e-11
    return [still, m], False


def translation(x=0.0, y=0.0, z=0.0):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def look_down(height):
    """A camera matrix at (0, 0, height) looking down -Z (Blender's default camera axes)."""
    return translation(0.0, 0.0, height)


