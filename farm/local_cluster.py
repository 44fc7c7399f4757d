#!/usr/bin/python3
"""A single-node Slurm cluster on this machine, for tests and for trying the farm out
(`make farm-up`, `make farm-down`): real munged, slurmctld and slurmd, every file of it in one
directory (default build/farm), so it touches nothing of the system's own Slurm or munge.

    local_cluster.py up   [--dir D]   start it (idempotent: a running cluster is left as it is)
    local_cluster.py down [--dir D]   cancel its jobs and stop it
    local_cluster.py env  [--dir D]   print the SLURM_CONF line for the client commands

The node is this machine as `slurmd -C` sees it (CPUs, cores, memory). Without usable cgroups
(containers, CI) processes are tracked by /proc (proctrack/linuxproc, task/none), as
shared/TOOLCHAIN.md "Slurm on one machine" verified; where cgroups look usable (systemd, a
writable cgroup v2 with cpuset and memory) the cgroup plugins are tried first, and /proc
tracking is used if slurmd does not come up with them. Ports are chosen free when the cluster
starts, so two checkouts can each run their own. Standard library only.
"""

import argparse
import hashlib
import os
import pwd
import re
import shutil
import signal
import socket
import subprocess
import sys
import time

DEFAULT_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "farm")
PARTITION = "morpho"
START_TIMEOUT_S = 60
STOP_TIMEOUT_S = 60
ROOT_PATH_MAX = 48   # leaves a step socket "<node>_<job>.<step>" in state/slurmd within 108 bytes


class ClusterError(RuntimeError):
    pass


class Paths:
    def __init__(self, root):
        self.root = os.path.abspath(root)
        self.conf = os.path.join(self.root, "slurm.conf")
        self.munge_dir = os.path.join(self.root, "munge")
        self.munge_key = os.path.join(self.munge_dir, "munge.key")
        # munged's socket and slurmd's spool (where each job step gets a socket named
        # "<node>_<job>.<step>") need short paths: a Unix socket's name holds 108 bytes. In a deep
        # checkout (CI) they go to a directory of their own in /tmp, named after this one.
        sockets = self.root
        if len(self.root) > ROOT_PATH_MAX:
            sockets = os.path.join("/tmp", "morpho-farm-" + hashlib.sha1(self.root.encode()).hexdigest()[:10])
        self.socket_root = sockets
        self.munge_socket_dir = os.path.join(sockets, "munge") if sockets != self.root else self.munge_dir
        self.munge_socket = os.path.join(self.munge_socket_dir, "munge.socket")
        self.munge_pid = os.path.join(self.munge_dir, "munged.pid")
        self.munge_log = os.path.join(self.munge_dir, "munged.log")
        self.munge_seed = os.path.join(self.munge_dir, "munged.seed")
        self.run = os.path.join(self.root, "run")
        self.log = os.path.join(self.root, "log")
        self.ctld_state = os.path.join(self.root, "state", "slurmctld")
        self.slurmd_spool = os.path.join(sockets, "state", "slurmd")
        self.ctld_pid = os.path.join(self.run, "slurmctld.pid")
        self.slurmd_pid = os.path.join(self.run, "slurmd.pid")
        self.ctld_log = os.path.join(self.log, "slurmctld.log")
        self.slurmd_log = os.path.join(self.log, "slurmd.log")


def require_tools():
    missing = [tool for tool in ("munged", "slurmctld", "slurmd", "scontrol", "sinfo", "squeue", "scancel")
               if shutil.which(tool) is None and not os.path.exists(os.path.join("/usr/sbin", tool))]
    if missing:
        raise ClusterError("missing " + ", ".join(missing) + ": install the Debian packages slurm-wlm and munge "
                           "(scripts/install_deps.sh does)")


def tool(name):
    return shutil.which(name) or os.path.join("/usr/sbin", name)


def read_pid(path):
    try:
        with open(path) as handle:
            return int(handle.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def alive(pid):
    if pid is None:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    # A zombie (exited, not yet reaped) is not a running daemon.
    try:
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def daemon_user():
    """munged and Slurm run as root when we are root (munged then as the munge user, as Debian's
    service does), else as the calling user (a cluster for one user's own jobs)."""
    if os.geteuid() == 0:
        try:
            pwd.getpwnam("munge")
            return "root", "munge"
        except KeyError:
            return "root", "root"
    name = pwd.getpwuid(os.geteuid()).pw_name
    return name, name


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def node_line():
    """`slurmd -C`: this machine's NodeName, CPUs, sockets, cores, threads and RealMemory."""
    text = subprocess.run([tool("slurmd"), "-C"], capture_output=True, text=True, check=True).stdout
    line = next((line for line in text.splitlines() if line.startswith("NodeName=")), None)
    if line is None:
        raise ClusterError(f"slurmd -C printed no node line:\n{text}")
    fields = dict(item.split("=", 1) for item in line.split())
    return fields


def cgroups_usable():
    """Whether Slurm's cgroup plugins could work here: a writable cgroup v2 hierarchy with the
    cpuset and memory controllers and systemd as PID 1. Containers (like CI) have none of it."""
    try:
        with open("/sys/fs/cgroup/cgroup.controllers") as handle:
            controllers = handle.read().split()
        with open("/proc/1/comm") as handle:
            init = handle.read().strip()
    except OSError:
        return False
    return ("cpuset" in controllers and "memory" in controllers and init == "systemd"
            and os.access("/sys/fs/cgroup", os.W_OK))


def write_conf(paths, slurm_user, use_cgroups):
    node = node_line()
    name = node["NodeName"]
    cluster = "morpho" + hashlib.sha1(paths.root.encode()).hexdigest()[:6]
    resources = " ".join(f"{key}={node[key]}" for key in
                         ("CPUs", "Boards", "SocketsPerBoard", "CoresPerSocket", "ThreadsPerCore", "RealMemory")
                         if key in node)
    lines = [
        "# Generated by farm/local_cluster.py: a single-node cluster for this checkout.",
        f"ClusterName={cluster}",
        f"SlurmctldHost={name}(127.0.0.1)",
        f"SlurmctldPort={free_port()}",
        f"SlurmdPort={free_port()}",
        f"SlurmUser={slurm_user}",
        f"SlurmdUser={slurm_user}",
        "AuthType=auth/munge",
        "CredType=cred/munge",
        f"AuthInfo=socket={paths.munge_socket}",
        f"StateSaveLocation={paths.ctld_state}",
        f"SlurmdSpoolDir={paths.slurmd_spool}",
        f"SlurmctldPidFile={paths.ctld_pid}",
        f"SlurmdPidFile={paths.slurmd_pid}",
        f"SlurmctldLogFile={paths.ctld_log}",
        f"SlurmdLogFile={paths.slurmd_log}",
        "ProctrackType=" + ("proctrack/cgroup" if use_cgroups else "proctrack/linuxproc"),
        "TaskPlugin=" + ("task/cgroup,task/affinity" if use_cgroups else "task/none"),
        "JobAcctGatherType=jobacct_gather/none",
        "AccountingStorageType=accounting_storage/none",
        "SelectType=select/cons_tres",
        "SelectTypeParameters=CR_Core",
        "SchedulerType=sched/backfill",
        "ReturnToService=2",
        "MpiDefault=none",
        "MailProg=/bin/true",
        # A node that stops answering is declared down (and its --requeue jobs requeued) after this.
        "SlurmdTimeout=60",
        "KillWait=10",
        "MinJobAge=600",
        "MaxArraySize=10001",
        f"NodeName={name} NodeAddr=127.0.0.1 {resources} State=UNKNOWN",
        f"PartitionName={PARTITION} Nodes={name} Default=YES MaxTime=INFINITE State=UP",
    ]
    cgroup_conf = os.path.join(paths.root, "cgroup.conf")
    if use_cgroups:
        with open(cgroup_conf, "w") as handle:
            handle.write("ConstrainCores=yes\n")
    elif os.path.exists(cgroup_conf):
        os.remove(cgroup_conf)
    with open(paths.conf, "w") as handle:
        handle.write("\n".join(lines) + "\n")
    return name


def client_env(paths):
    return dict(os.environ, SLURM_CONF=paths.conf)


def scontrol(paths, *args, check=False, timeout=20):
    return subprocess.run([tool("scontrol"), *args], capture_output=True, text=True, env=client_env(paths),
                          check=check, timeout=timeout)


def node_state(paths):
    result = subprocess.run([tool("sinfo"), "-h", "-N", "-o", "%T"], capture_output=True, text=True,
                            env=client_env(paths), timeout=20)
    return result.stdout.strip().lower() if result.returncode == 0 else ""


def running(paths):
    """(munged, slurmctld, slurmd) alive, from their pid files."""
    return (alive(read_pid(paths.munge_pid)), alive(read_pid(paths.ctld_pid)), alive(read_pid(paths.slurmd_pid)))


def tail(path, lines=15):
    try:
        with open(path, errors="replace") as handle:
            return "".join(handle.readlines()[-lines:])
    except OSError:
        return f"(no {path})\n"


def start_munged(paths, munge_user):
    os.makedirs(paths.munge_dir, exist_ok=True)
    entry = pwd.getpwnam(munge_user)
    os.chmod(paths.munge_dir, 0o755)  # munged: the socket directory must be searchable by all
    os.chown(paths.munge_dir, entry.pw_uid, entry.pw_gid)
    if paths.munge_socket_dir != paths.munge_dir:
        os.makedirs(paths.munge_socket_dir, exist_ok=True)
        os.chmod(paths.socket_root, 0o755)
        os.chmod(paths.munge_socket_dir, 0o755)
        os.chown(paths.munge_socket_dir, entry.pw_uid, entry.pw_gid)
    if not os.path.exists(paths.munge_key):
        descriptor = os.open(paths.munge_key, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o400)
        with os.fdopen(descriptor, "wb") as handle:
            handle.write(os.urandom(1024))
    os.chown(paths.munge_key, entry.pw_uid, entry.pw_gid)
    os.chmod(paths.munge_key, 0o400)
    for stale in (paths.munge_socket, paths.munge_socket + ".lock", paths.munge_pid):
        if os.path.exists(stale):
            os.remove(stale)
    command = [tool("munged"), f"--socket={paths.munge_socket}", f"--key-file={paths.munge_key}",
               f"--pid-file={paths.munge_pid}", f"--log-file={paths.munge_log}", f"--seed-file={paths.munge_seed}"]
    as_other = os.geteuid() == 0 and munge_user != "root"
    result = subprocess.run(command, capture_output=True, text=True,
                            user=entry.pw_uid if as_other else None, group=entry.pw_gid if as_other else None,
                            extra_groups=[] if as_other else None)
    if result.returncode != 0:
        raise ClusterError(f"munged did not start: {result.stderr.strip()}\n{tail(paths.munge_log)}")
    wait_for(lambda: os.path.exists(paths.munge_socket), 10, "munged's socket", paths.munge_log)


def wait_for(condition, timeout, what, log):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.25)
    raise ClusterError(f"timed out after {timeout} s waiting for {what}; last lines of {log}:\n{tail(log)}")


def start_daemon(paths, name, pid_file, log):
    for directory in (paths.run, paths.log, paths.ctld_state, paths.slurmd_spool):
        os.makedirs(directory, exist_ok=True)
    command = [tool(name), "-f", paths.conf]
    if name == "slurmd":
        command += ["-N", node_line()["NodeName"]]
    result = subprocess.run(command, capture_output=True, text=True, env=client_env(paths))
    if result.returncode != 0:
        raise ClusterError(f"{name} did not start ({result.returncode}): {result.stderr.strip()}\n{tail(log)}")
    wait_for(lambda: alive(read_pid(pid_file)), 15, name, log)


def start(paths, use_cgroups):
    """Writes slurm.conf and starts munged, slurmctld and slurmd; returns the node's name once
    it is idle."""
    slurm_user, munge_user = daemon_user()
    node = write_conf(paths, slurm_user, use_cgroups)
    start_munged(paths, munge_user)
    start_daemon(paths, "slurmctld", paths.ctld_pid, paths.ctld_log)
    wait_for(lambda: scontrol(paths, "ping").returncode == 0 and "UP" in scontrol(paths, "ping").stdout,
             START_TIMEOUT_S, "slurmctld to answer", paths.ctld_log)
    start_daemon(paths, "slurmd", paths.slurmd_pid, paths.slurmd_log)
    # A node that was down when the cluster stopped comes back with ReturnToService=2, but one
    # left DRAINED by a kill keeps its state in the saved state: resume it.
    deadline = time.monotonic() + START_TIMEOUT_S
    while time.monotonic() < deadline:
        state = node_state(paths)
        if state in ("idle", "mixed", "allocated"):
            return node
        if "drain" in state or state.startswith("down"):
            scontrol(paths, "update", f"NodeName={node}", "State=RESUME")
        time.sleep(0.5)
    raise ClusterError(f"node {node} is '{node_state(paths)}', not idle, after {START_TIMEOUT_S} s:\n"
                       f"{scontrol(paths, 'show', 'node', node).stdout}\n{tail(paths.slurmd_log)}")


def up(paths, quiet=False):
    require_tools()
    os.makedirs(paths.root, exist_ok=True)
    states = running(paths)
    if all(states) and node_state(paths) in ("idle", "mixed", "allocated", "completing"):
        if not quiet:
            print(f"farm: the cluster in {paths.root} is already up (node {node_state(paths)})")
        return
    if any(states):  # half up (a daemon died): start again from nothing
        down(paths, quiet=True)
    use_cgroups = cgroups_usable()
    try:
        node = start(paths, use_cgroups)
    except ClusterError as error:
        if not use_cgroups:
            raise
        # Slurm's cgroup plugins want more than a writable hierarchy (systemd scopes, dbus):
        # where they fail, /proc tracking does what a one-node test cluster needs.
        print(f"farm: Slurm's cgroup plugins did not start ({str(error).splitlines()[0]}); "
              "using proctrack/linuxproc and task/none", file=sys.stderr)
        down(paths, quiet=True)
        node = start(paths, False)
    if not quiet:
        print(f"farm: single-node Slurm up in {paths.root} (node {node}, partition {PARTITION})")
        print(f"export SLURM_CONF={paths.conf}")


def our_jobs(paths):
    result = subprocess.run([tool("squeue"), "-h", "-o", "%A"], capture_output=True, text=True,
                            env=client_env(paths), timeout=20)
    return result.stdout.split() if result.returncode == 0 else []


def stop_pid(pid_file, what):
    pid = read_pid(pid_file)
    if not alive(pid):
        return
    os.kill(pid, signal.SIGTERM)
    deadline = time.monotonic() + 20
    while alive(pid) and time.monotonic() < deadline:
        time.sleep(0.2)
    if alive(pid):
        print(f"farm: {what} (pid {pid}) ignored SIGTERM; killing it", file=sys.stderr)
        os.kill(pid, signal.SIGKILL)


def down(paths, quiet=False):
    _, ctld, slurmd = running(paths)
    if ctld:
        # Jobs first: a job step outlives slurmd (it is not slurmd's child), so cancel and wait.
        jobs = our_jobs(paths)
        if jobs:
            subprocess.run([tool("scancel"), *jobs], env=client_env(paths), capture_output=True, timeout=30)
            deadline = time.monotonic() + STOP_TIMEOUT_S
            while our_jobs(paths) and time.monotonic() < deadline:
                time.sleep(0.5)
        scontrol(paths, "shutdown")
    stop_pid(paths.slurmd_pid, "slurmd")
    stop_pid(paths.ctld_pid, "slurmctld")
    stop_pid(paths.munge_pid, "munged")
    if not quiet:
        print(f"farm: the cluster in {paths.root} is down")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("action", choices=("up", "down", "env", "status"))
    parser.add_argument("--dir", default=os.environ.get("MORPHO_FARM_DIR", DEFAULT_DIR),
                        help="where the cluster keeps its configuration, state and logs (default: build/farm)")
    args = parser.parse_args(argv)
    paths = Paths(args.dir)
    try:
        if args.action == "up":
            up(paths)
        elif args.action == "down":
            down(paths)
        elif args.action == "env":
            print(f"export SLURM_CONF={paths.conf}")
        else:
            states = running(paths)
            print("munged %s, slurmctld %s, slurmd %s; node: %s" % (
                *("up" if s else "down" for s in states), node_state(paths) if states[1] else "-"))
            return 0 if all(states) else 1
    except (ClusterError, subprocess.SubprocessError, OSError) as error:
        print(f"farm: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
