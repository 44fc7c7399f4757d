"""A farm job on disk: one directory on the filesystem the nodes share, holding

    job.json           the plan: scene, frames, tiles, every task and merge, Slurm job ids
    tool/              a copy of farm/ (the nodes run this code, whatever the checkout does later)
    *.sbatch           the batch scripts that were submitted
    logs/<task>.log    each task's Blender output (appended per attempt), logs/slurm/ Slurm's own
    state/<task>.json  what each task did: running/done/failed, node, attempt, times, message
    render/            images while they render (a frame moves to its output when it is complete)

Every file is written whole and renamed into place, so a reader never sees half a file and a
task killed mid-write leaves the previous version."""

import itertools
import os
import time

from . import plain_json

MANIFEST = "job.json"


_TEMPORARY = itertools.count()


def hostname():
    """This node's name (socket.gethostname() is the kernel's node name; os.uname spares every
    task process the socket module's import)."""
    return os.uname().nodename


def create_unique(directory, prefix):
    """(descriptor, path) of a new file in `directory` that no other process or node creates
    (tempfile.mkstemp without the tempfile module's import: every task pays its imports)."""
    while True:
        path = os.path.join(directory, f"{prefix}{hostname()}-{os.getpid()}-{next(_TEMPORARY)}")
        try:
            return os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600), path
        except FileExistsError:   # left by an earlier process of the same id
            continue


def write_json(path, data, readable=False):
    """`data` as JSON, keys sorted: one line (what a task writes: plain_json, no json import), or
    indented for people (`readable`: the job's plan, written by submit)."""
    directory = os.path.dirname(path) or "."
    descriptor, temporary = create_unique(directory, ".tmp-")
    with os.fdopen(descriptor, "w") as handle:
        if readable:
            import json
            json.dump(data, handle, indent=1, sort_keys=True)
        else:
            plain_json.dump(data, handle, sort_keys=True)
        handle.write("\n")
    os.chmod(temporary, 0o644)
    os.replace(temporary, path)


def read_json(path, default=None):
    try:
        with open(path) as handle:
            return plain_json.load(handle)
    except FileNotFoundError:
        return default


class JobDir:
    def __init__(self, root):
        self.root = os.path.abspath(root)

    @property
    def manifest_path(self):
        return os.path.join(self.root, MANIFEST)

    def path(self, *parts):
        return os.path.join(self.root, *parts)

    def exists(self):
        return os.path.isfile(self.manifest_path)

    def load(self):
        manifest = read_json(self.manifest_path)
        if manifest is None:
            raise FileNotFoundError(f"{self.root} is not a farm job directory (no {MANIFEST})")
        return manifest

    def save(self, manifest):
        write_json(self.manifest_path, manifest, readable=True)

    def create(self):
        for part in ("logs", "logs/slurm", "state", "render"):
            os.makedirs(self.path(part), exist_ok=True)

    def log_path(self, name):
        return self.path("logs", f"{name}.log")

    def state_path(self, name):
        return self.path("state", f"{name}.json")

    def state(self, name):
        return read_json(self.state_path(name), {})

    def set_state(self, name, state, **fields):
        record = self.state(name)
        record.update(fields, state=state, node=hostname(), updated=time.time())
        write_json(self.state_path(name), record)
        return record
