#!/usr/bin/env python3
"""Morpho's fuzzer: malformed input for morpho_core, every case in a subprocess.

    /usr/bin/python3 tests/fuzz/fuzz.py --cases 10000 --seed 1 [--jobs 2] [--first N]

The driver starts worker processes (this file with --worker) and hands them case numbers; a
worker rebuilds case N of the seed (the package tests/fuzz/cases/), prints START N, runs it and prints one
result line. A worker that dies (a signal: segfault, abort) or stays in one case longer than
--hang-seconds is recorded as a crash or a hang for that case; the driver starts a new worker and
goes on with the next case. Inside the worker each case is checked against its expectation:
 - a rejection must be an allowed exception type whose message is not empty, leaks no C++ text
   (std::..., vector::_M_...) and names the offending key or argument;
 - an accepted render must be finite in every pass, and every dropped, clamped or cut sample must
   be announced in the result's warnings;
 - input that is certainly invalid must be rejected.
Exit status 1 when any case crashed, hung or broke a rule; the summary gives the case numbers to
rerun alone (--only N).
"""

import argparse
import json
import os
import pathlib
import queue
import resource
import shutil
import subprocess
import sys
import threading
import time
import traceback

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
BUILD_DIR = pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", ROOT / "build"))
PYTHON = "/usr/bin/python3"

LEAKED_CPP = ("std::", "_M_", "basic_string", "vector::", "bad_alloc", "bad_cast", "bad_function_call",
              "unspecified", "Unable to convert function return value")
# A worker's address-space limit: a valid but huge frame must fail with a clear MemoryError,
# not take the shared machine's memory.
MEMORY_LIMIT_BYTES = 6 << 30


# ---------------------------------------------------------------------------------------------
# Worker side

def check_render(result, case):
    """Rules for an accepted render result (dict) or any other return value."""
    problems = []
    results = result if isinstance(result, list) else [result]
    import numpy as np
    for r in results:
        if not isinstance(r, dict) or "combined" not in r:
            continue
        for key in ("combined", "rgb_part", "spectral_part", "spectral_mask", "spectrum"):
            image = r.get(key)
            if image is not None and not np.all(np.isfinite(image)):
                problems.append(f"non-finite values in '{key}'")
        # Data and light passes (Depth may hold a far value for the background, never NaN).
        for name, image in (r.get("passes") or {}).items():
            if isinstance(image, np.ndarray) and image.dtype.kind == "f" and np.isnan(image).any():
                problems.append(f"NaN in pass '{name}'")
        stats, warnings = r.get("stats", {}), " | ".join(r.get("warnings", []))
        for counter, word in (("dropped_samples", "dropped"), ("clamped_samples", "clamped"), ("truncated_rays", "cut")):
            if stats.get(counter, 0) and word not in warnings:
                problems.append(f"{stats[counter]} {counter} without a warning (warnings: {warnings!r})")
        for word in case.warn:
            if word not in warnings and word not in " | ".join(r.get("scene_warnings", [])):
                problems.append(f"expected a warning about {word!r}, got {warnings!r}")
    return problems


def check_rejection(error, case):
    problems = []
    message = str(error)
    if not isinstance(error, case.errors):
        problems.append(f"raised {type(error).__name__} (allowed: {', '.join(e.__name__ for e in case.errors)}): {message[:300]}")
        return problems
    if isinstance(error, KeyboardInterrupt):
        return problems
    if not message.strip():
        problems.append(f"empty {type(error).__name__} message")
    for leak in LEAKED_CPP:
        if leak in message:
            problems.append(f"message leaks C++ text {leak!r}: {message[:300]}")
    if case.tokens and not any(token in message for token in case.tokens):
        problems.append(f"message names none of {case.tokens}: {message[:300]}")
    if case.expect == "accept":
        problems.append(f"valid input rejected: {type(error).__name__}: {message[:300]}")
    return problems


def run_case(core, cases, seed, index, directory):
    try:
        case = cases.make_case(seed, index, directory)
    except Exception:  # a bug of the fuzzer itself
        return {"status": "fail", "name": f"#{index}", "problems": ["case generation failed: " + traceback.format_exc()]}
    problems = []
    outcome = "accepted"
    try:
        result = case.run(core)
    except BaseException as error:  # KeyboardInterrupt included: some cases expect it
        if isinstance(error, (SystemExit,)):
            raise
        outcome = f"rejected ({type(error).__name__}: {str(error)[:160]})"
        problems += check_rejection(error, case)
        if isinstance(error, AssertionError):
            problems.append(f"case check failed: {error}")
    else:
        problems += check_render(result, case)
        if case.expect == "reject":
            problems.append("invalid input accepted (expected a rejection naming " + repr(case.tokens) + ")")
    return {"status": "fail" if problems else "ok", "name": case.name, "category": case.category, "outcome": outcome,
            "problems": problems}


def under_sanitizer():
    return "libasan" in os.environ.get("LD_PRELOAD", "")


def worker(seed):
    # AddressSanitizer reserves terabytes of address space for its shadow: no limit then (the
    # cases leave out the valid-but-huge frames under a sanitizer, see cases/extreme.py).
    if not under_sanitizer():
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT_BYTES, MEMORY_LIMIT_BYTES))
    sys.path.insert(0, str(BUILD_DIR / "python"))
    sys.path.insert(0, str(HERE))
    import cases
    import morpho_core
    directory = cases.scratch_directory()
    try:
        for line in sys.stdin:
            index = int(line)
            print(f"START {index}", flush=True)
            record = run_case(morpho_core, cases, seed, index, directory)
            print("RESULT " + json.dumps(record), flush=True)
    finally:
        shutil.rmtree(directory, ignore_errors=True)


# ---------------------------------------------------------------------------------------------
# Driver side

class Worker:
    def __init__(self, seed, extra_env=None):
        env = dict(os.environ, PYTHONFAULTHANDLER="1", **(extra_env or {}))
        self.process = subprocess.Popen([PYTHON, str(pathlib.Path(__file__).resolve()), "--worker", "--seed", str(seed)],
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                        text=True, bufsize=1, env=env)
        self.stderr_lines = []
        self._stderr_thread = threading.Thread(target=self._drain_stderr, daemon=True)
        self._stderr_thread.start()
        # Lines through a queue: select() on a buffered pipe misses lines already read ahead.
        self.lines = queue.Queue()
        threading.Thread(target=self._read_stdout, daemon=True).start()

    def _read_stdout(self):
        for line in self.process.stdout:
            self.lines.put(line)
        self.lines.put("")  # end of file: the worker is gone

    def _drain_stderr(self):
        for line in self.process.stderr:
            self.stderr_lines.append(line)
            del self.stderr_lines[:-40]

    def run(self, index, hang_seconds):
        """('ok'|'fail', record) or ('crash'|'hang', description)."""
        try:
            self.process.stdin.write(f"{index}\n")
            self.process.stdin.flush()
        except BrokenPipeError:
            return "crash", {"name": f"#{index}", "problems": ["worker gone before the case started"]}
        started = None
        deadline = time.monotonic() + hang_seconds + 60.0  # start-up (imports) does not count as a hang
        while True:
            timeout = (started + hang_seconds if started else deadline) - time.monotonic()
            if timeout <= 0:
                self.kill()
                return "hang", {"name": f"#{index}", "problems": [f"no result after {hang_seconds} s"]}
            try:
                line = self.lines.get(timeout=timeout)
            except queue.Empty:
                continue
            if not line:
                code = self.process.wait()
                self._stderr_thread.join(timeout=2)
                tail = "".join(self.stderr_lines[-12:])
                return "crash", {"name": f"#{index}", "problems": [f"worker died with status {code} "
                                                                  f"(signal {-code if code < 0 else 'none'}):\n{tail}"]}
            if line.startswith("START"):
                started = time.monotonic()
            elif line.startswith("RESULT "):
                record = json.loads(line[7:])
                record["seconds"] = time.monotonic() - (started or time.monotonic())
                return record["status"], record

    def kill(self):
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()

    def close(self):
        try:
            self.process.stdin.close()
        except OSError:
            pass
        try:
            self.process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.kill()


def run_fuzz(cases=1000, seed=1, jobs=1, hang_seconds=20.0, only=None, first=0, extra_env=None, log=print):
    """Runs the cases; returns a summary dict (counts, failures, seconds)."""
    indices = list(only) if only else list(range(first, first + cases))
    work = queue.Queue()
    for i in indices:
        work.put(i)
    lock = threading.Lock()
    summary = {"cases": 0, "ok": 0, "crash": 0, "hang": 0, "fail": 0, "failures": [], "slowest": [], "by_category": {}}
    start = time.monotonic()

    def lane():
        w = Worker(seed, extra_env)
        try:
            while True:
                try:
                    index = work.get_nowait()
                except queue.Empty:
                    return
                status, record = w.run(index, hang_seconds)
                if status in ("crash", "hang"):
                    w.kill()
                    w = Worker(seed, extra_env)
                with lock:
                    summary["cases"] += 1
                    summary[status] += 1
                    tally = summary["by_category"].setdefault(record.get("category", "?"), {"accepted": 0, "rejected": 0, "other": 0})
                    outcome = record.get("outcome", "")
                    tally["accepted" if outcome == "accepted" else "rejected" if outcome.startswith("rejected") else "other"] += 1
                    if status != "ok":
                        summary["failures"].append({"index": index, "status": status, **record})
                        log(f"{status.upper()} {record.get('name')}: " + " / ".join(record.get("problems", []))[:2000])
                    summary["slowest"].append((record.get("seconds", 0.0), record.get("name", "")))
                    summary["slowest"] = sorted(summary["slowest"], reverse=True)[:5]
                    if summary["cases"] % 500 == 0:
                        log(f"... {summary['cases']} cases, {summary['crash']} crashes, {summary['hang']} hangs, "
                            f"{summary['fail']} rule failures, {time.monotonic() - start:.0f} s")
        finally:
            w.close()

    lanes = [threading.Thread(target=lane) for _ in range(max(1, jobs))]
    for t in lanes:
        t.start()
    for t in lanes:
        t.join()
    summary["seconds"] = time.monotonic() - start
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=10000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--first", type=int, default=0, help="number of the first case")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--hang-seconds", type=float, default=20.0)
    parser.add_argument("--only", type=int, nargs="*", help="run only these case numbers")
    parser.add_argument("--json", help="write the summary here")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker(args.seed)
        return 0
    summary = run_fuzz(args.cases, args.seed, args.jobs, args.hang_seconds, args.only, args.first)
    print(f"fuzz seed {args.seed}: {summary['cases']} cases in {summary['seconds']:.0f} s: {summary['ok']} ok, "
          f"{summary['crash']} crashes, {summary['hang']} hangs, {summary['fail']} rule failures")
    print("slowest: " + "; ".join(f"{s:.1f} s {n}" for s, n in summary["slowest"]))
    print("accepted / rejected by category: " + ", ".join(
        f"{c} {t['accepted']}/{t['rejected']}" + (f" (+{t['other']} crashed or hung)" if t["other"] else "")
        for c, t in sorted(summary["by_category"].items())))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(summary, indent=1, default=str))
    return 1 if summary["crash"] or summary["hang"] or summary["fail"] else 0


if __name__ == "__main__":
    sys.exit(main())
