"""Inside Blender WITH a window: steps a generator from a timer, as a user acting at the UI's
pace (the viewport suite and bench/blender_viewport.py). A yielded number waits that many
seconds; a yielded callable waits until it returns True, failing after `wait_s`."""

import os
import time
import traceback

import bpy


def process_status():
    """Threads named morpho-wave (the viewport's render threads), all threads, resident bytes."""
    waves = 0
    for task in os.listdir("/proc/self/task"):
        with open(f"/proc/self/task/{task}/comm") as comm:
            waves += comm.read().strip() == "morpho-wave"
    with open("/proc/self/status") as status:
        rss = next(int(line.split()[1]) * 1024 for line in status if line.startswith("VmRSS:"))
    return {"wave_threads": waves, "threads": len(os.listdir("/proc/self/task")), "rss": rss}


def sessions():
    from morpho.engine import viewport
    return viewport.live_sessions()


def trace():
    """The events of the one live viewport session (ViewportSession.trace), or []."""
    live = sessions()
    return list(live[0].trace) if len(live) == 1 else []


def stopped():
    return not sessions() and process_status()["wave_threads"] == 0


class Runner:
    """finish(error or None) runs once at the end (then Blender quits, maybe while rendering)."""

    def __init__(self, steps, finish, wait_s, poll_s=0.005):
        self.steps, self.finish, self.wait_s, self.poll_s = steps, finish, wait_s, poll_s
        self.condition = None
        self.deadline = 0.0

    def tick(self):
        error = None
        try:
            if self.condition is not None:
                if not self.condition():
                    if time.monotonic() > self.deadline:
                        raise TimeoutError(f"waited {self.wait_s:.0f} s for {getattr(self.condition, '__name__', 'a condition')}")
                    return self.poll_s
                self.condition = None
            step = next(self.steps)
            if callable(step):
                self.condition, self.deadline = step, time.monotonic() + self.wait_s
                return self.poll_s
            return max(float(step), 0.001)
        except StopIteration:
            pass
        except Exception:
            error = traceback.format_exc()
            print(error, flush=True)
        self.finish(error)
        bpy.ops.wm.quit_blender()
        return None

    def start(self):
        bpy.app.timers.register(self.tick, first_interval=1.0, persistent=True)
