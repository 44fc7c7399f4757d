"""Motion blur as Cycles 3.4 exports it (blender/sync.cpp sync_motion, blender/object.cpp,
blender/util.h object_motion_steps), as plain functions: which shutter times each object is
sampled at, and the frames those times are, so depsgraph.py only has to move Blender there and
read matrices and vertices.

Times: the shutter is `shutter` frames long (render.motion_blur_shutter). Its middle is the
current frame (position CENTER), or half a shutter later or earlier (START: the shutter opens at
the current frame; END: it closes there). An object with n motion keys is sampled at the
"relative times" 2 k / (n - 1) - 1, k = 0 .. n-1, spanning the shutter from -1 (open) to +1
(close); the core spreads the keys evenly over its shutter time [0, 1].
"""

import math

import numpy as np

POSITIONS = ("START", "CENTER", "END")
RAMP_TABLE_SIZE = 256  # points at which Cycles samples the shutter curve (curvemapping_to_array)
MAX_MOTION_STEPS = 7    # the largest object.cycles.motion_steps (129 keys)


def motion_keys(use_motion_blur, motion_steps, parent=None):
    """Cycles' object_motion_steps: 0 without motion blur, else 2^steps + 1 keys (an odd count, so
    one key is the current frame, and powers of two so objects with different step counts share
    times). `parent` is the instancer's (use_motion_blur, motion_steps) for instances: both must
    have motion blur on and the larger step count wins."""
    if not use_motion_blur:
        return 0
    steps = max(1, int(motion_steps))
    if parent is not None:
        parent_use, parent_steps = parent
        if not parent_use:
            return 0
        steps = max(steps, int(parent_steps))
    steps = min(steps, MAX_MOTION_STEPS)
    return (2 << (steps - 1)) + 1


def relative_times(keys):
    """The relative shutter times of `keys` evenly spaced keys, from -1 to 1."""
    return [2.0 * k / (keys - 1) - 1.0 for k in range(keys)] if keys >= 2 else [0.0]


def center_delta(shutter, position):
    """Frames from the current frame to the shutter's middle."""
    if position == "START":
        return 0.5 * shutter
    if position == "END":
        return -0.5 * shutter
    return 0.0


def frame_at(frame, subframe, shutter, position, relative_time):
    """(frame, subframe) for Blender's frame_set at a relative shutter time."""
    time = frame + subframe + center_delta(shutter, position) + 0.5 * relative_time * shutter
    whole = math.floor(time)
    return int(whole), float(time - whole)


def shutter_problems(use_motion_blur, shutter, position, rolling_shutter="NONE"):
    """(blur on, messages) for the render's motion blur settings."""
    if not use_motion_blur:
        return False, []
    messages = []
    if not shutter > 0.0:
        return False, [f"Motion Blur Shutter is {shutter:g} frames: the shutter never opens, so "
                       "nothing is blurred (set a Shutter above 0)"]
    if shutter > 1.0:
        messages.append(f"Motion Blur Shutter is {shutter:g} frames, longer than a frame: "
                        f"objects blur over {shutter:g} frames (as in Cycles)")
    if position not in POSITIONS:
        messages.append(f"unknown Motion Blur Position '{position}'; using Center on Frame")
    if rolling_shutter not in ("NONE", None):
        messages.append("Rolling Shutter is not rendered by Morpho yet: the whole frame is "
                        "exposed at once")
    return True, messages


def shutter_curve_samples(evaluate):
    """The shutter curve at i / (n - 1), n = 256, through evaluate(x) (CurveMapping.evaluate)."""
    values = [max(0.0, float(evaluate(i / (RAMP_TABLE_SIZE - 1)))) for i in range(RAMP_TABLE_SIZE)]
    if not any(v > 0.0 for v in values):
        return None
    return values


def stacked_keys(center, keys_by_time, times):
    """(n, 4, 4) float64 motion keys from the matrices recorded at each relative time (the
    centre, time 0, from the main export), or None when they are all equal (Cycles keeps no
    motion for objects that do not move)."""
    keys = [np.asarray(center if t == 0.0 else keys_by_time[t], dtype=np.float64) for t in times]
    if all(np.array_equal(k, keys[0]) for k in keys[1:]):
        return None
    return np.stack(keys)


def stacked_vertices(center, vertices_by_time, times):
    """(n, V, 3) float32 deformation steps as a view into a buffer padded by one vertex (Embree
    reads past the last one), or None when the mesh does not deform."""
    center = np.asarray(center, dtype=np.float32)
    steps = [center if t == 0.0 else vertices_by_time[t] for t in times]
    if all(np.array_equal(s, center) for s in steps):
        return None
    count = len(center)
    storage = np.zeros((len(steps) * count + 1) * 3, dtype=np.float32)
    view = storage[:len(steps) * count * 3].reshape(len(steps), count, 3)
    for k, s in enumerate(steps):
        view[k] = s
    return view


def topology_warning(name, center_count, other_count):
    return (f"object '{name}': its mesh has {other_count} vertices at another time of the shutter "
            f"but {center_count} now (the topology changes): its deformation motion blur is off, "
            "as in Cycles")
