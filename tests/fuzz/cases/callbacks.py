"""Callbacks and threads: the concurrency contract."""

import random
import threading
import time

import numpy as np

from .case import Case
from .scenes import base_parts, box_arrays, build, render


def slow_parts(samples=4096):
    parts = base_parts(random.Random(3), "rgb")
    parts["settings"].update(samples=samples, tile_size=4096, threads=2)
    parts["camera"].update(resolution_x=32, resolution_y=32)
    return parts


def callback_case(rng):
    roll = rng.randrange(11)

    if roll == 0:
        calls = rng.randrange(0, 4)

        def run(core):
            count = [0]

            def cancel():
                count[0] += 1
                if count[0] > calls:
                    raise KeyboardInterrupt
                return False
            return render(core, slow_parts(), cancel=cancel)
        return Case("callback", f"KeyboardInterrupt in cancel at call {calls}", run, "reject", ("",), errors=(KeyboardInterrupt,))
    if roll == 1:
        def run(core):
            def progress(done, total):
                raise KeyError("raised by progress")
            return render(core, slow_parts(), progress=progress)
        return Case("callback", "progress raises KeyError", run, "reject", ("raised by progress",), errors=(KeyError,))
    if roll == 2:
        edit = rng.choice(["add_light", "set_world", "set_camera", "add_material", "add_mesh", "render", "benchmark_rays",
                           "add_instance"])

        def run(core):
            parts = slow_parts()
            scene = build(core, parts)

            def progress(done, total):
                if edit == "add_light":
                    scene.add_light({"type": "SUN", "strength": 1.0})
                elif edit == "set_world":
                    scene.set_world({"color": [1, 0, 0], "strength": 1.0})
                elif edit == "set_camera":
                    scene.set_camera(parts["camera"])
                elif edit == "add_material":
                    scene.add_material({"name": "x", "elements": [{"type": "diffuse"}]})
                elif edit == "add_mesh":
                    v, t = box_arrays()
                    scene.add_mesh("m", v, t)
                elif edit == "add_instance":
                    scene.add_instance(0, np.eye(4))
                elif edit == "render":
                    scene.render({"samples": 1})
                else:
                    scene.benchmark_rays(repeats=1)
            return scene.render(parts["settings"], progress=progress)
        return Case("callback", f"progress calls {edit}", run, "reject", ("rendering",), errors=(RuntimeError,))
    if roll == 3:
        class Bad:
            def __bool__(self):
                raise ZeroDivisionError("bool of cancel's result")

        def run(core):
            return render(core, slow_parts(), cancel=lambda: Bad())
        return Case("callback", "cancel's result cannot be bool()", run, "reject", ("bool",), errors=(ZeroDivisionError,))
    if roll == 4:
        def run(core):
            parts = slow_parts(64)
            scene = build(core, parts)
            results, errors = [], []

            def worker():
                try:
                    results.append(scene.render(parts["settings"]))
                except RuntimeError as error:
                    errors.append(str(error))
            threads = [threading.Thread(target=worker) for _ in range(2)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            if errors and not all("rendering" in e for e in errors):
                raise AssertionError(f"unclear error: {errors}")
            if not results:
                raise AssertionError("neither render finished")
            return results
        return Case("callback", "two renders of one scene on two threads", run, "accept")
    if roll == 5:
        edit = rng.choice(["add_light", "set_world", "add_material", "set_camera", "add_mesh"])

        def run(core):
            parts = slow_parts(100000)
            scene = build(core, parts)
            outcome = {}
            stop = threading.Event()

            def target():
                outcome["result"] = scene.render(parts["settings"], cancel=stop.is_set)
            thread = threading.Thread(target=target)
            thread.start()
            deadline = time.monotonic() + 15.0  # a loaded machine may start the thread late
            while not scene.rendering and thread.is_alive() and time.monotonic() < deadline:
                time.sleep(0.001)
            refused = 0
            for _ in range(20):
                try:
                    if edit == "add_light":
                        scene.add_light({"type": "POINT", "energy": 1.0})
                    elif edit == "set_world":
                        scene.set_world({"color": [0.2, 0.2, 0.2]})
                    elif edit == "add_material":
                        scene.add_material({"elements": []})
                    elif edit == "add_mesh":
                        v, t = box_arrays()
                        scene.add_mesh("m", v, t)
                    else:
                        scene.set_camera(parts["camera"])
                except RuntimeError as error:
                    if "rendering" not in str(error):
                        raise
                    refused += 1
                time.sleep(0.005)
            stop.set()
            thread.join()
            if refused == 0:
                raise AssertionError("no edit was refused while the scene rendered")
            if not outcome["result"]["cancelled"]:
                raise AssertionError("the render was not cancelled")
            scene.add_light({"type": "POINT", "energy": 1.0})  # accepted again once it returned
            return outcome["result"]
        return Case("callback", f"{edit} from another thread while rendering", run, "accept")
    if roll == 6:
        after = rng.uniform(0.0, 0.5)

        def run(core):
            parts = slow_parts(10 ** 6)
            start = time.monotonic()
            result = render(core, parts, cancel=lambda: time.monotonic() - start > after)
            if time.monotonic() - start > after + 8.0:
                raise AssertionError(f"cancel took {time.monotonic() - start - after:.1f} s inside one tile")
            if not result["cancelled"]:
                raise AssertionError("not cancelled")
            return result
        return Case("callback", "cancel inside one huge tile", run, "accept")
    if roll == 7:
        bad = rng.choice([5, "cancel", [], object()])
        key = rng.choice(["progress", "cancel"])
        return Case("callback", f"{key} not callable", lambda core: render(core, base_parts(random.Random(4), "rgb"), **{key: bad}),
                    "reject", (key,), errors=(TypeError,))
    if roll == 8:
        return Case("callback", "progress with the wrong signature",
                    lambda core: render(core, base_parts(random.Random(5), "rgb"), progress=lambda: None), "reject",
                    ("positional", "argument"), errors=(TypeError,))
    if roll == 9:
        repeats = rng.choice([0, -1, 1, 2, 10 ** 6, 2 ** 40])
        threads = rng.choice([0, 1, -1, 10 ** 5])

        def run(core):
            scene = build(core, base_parts(random.Random(6), "rgb"))
            return scene.benchmark_rays(threads=threads, repeats=repeats)
        return Case("callback", f"benchmark_rays(threads={threads}, repeats={repeats})", run, "either", ("repeats", "threads"))

    def run(core):  # roll == 10: progress that sleeps: the render goes on and finishes
        return render(core, slow_parts(8), progress=lambda d, t: time.sleep(0.01))
    return Case("callback", "slow progress callback", run, "accept")


