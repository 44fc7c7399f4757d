"""Slurm's own commands (sbatch, squeue, scancel, sacct, scontrol), run as subprocesses: the
farm keeps no scheduler state of its own beyond the job directory.

Task states come from squeue (which also lists finished jobs until Slurm forgets them,
MinJobAge), then sacct where accounting is enabled; clusters without accounting ("Slurm
accounting storage is disabled") are told apart and the job directory's records answer."""

import shutil
import subprocess


class SlurmError(RuntimeError):
    pass


def available():
    return shutil.which("sbatch") is not None


def run(command, check=True, timeout=60):
    try:
        result = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except FileNotFoundError:
        raise SlurmError(f"'{command[0]}' not found: is Slurm installed on this machine (Debian: slurm-client)?")
    if check and result.returncode != 0:
        raise SlurmError(f"{' '.join(command[:2])} failed ({result.returncode}): "
                         f"{(result.stderr or result.stdout).strip()}")
    return result


def sbatch(script, options=(), script_args=()):
    """Submits `script` (with its arguments), returns the job id (sbatch --parsable prints
    'id[;cluster]')."""
    result = run(["sbatch", "--parsable", *options, script, *script_args])
    return result.stdout.strip().split(";")[0]


def max_array_size():
    """The cluster's MaxArraySize: array indices run 0 .. MaxArraySize - 1 (Slurm's default 1001)."""
    result = run(["scontrol", "show", "config"], check=False)
    for line in result.stdout.splitlines():
        key, _, value = line.partition("=")
        if key.strip() == "MaxArraySize":
            try:
                return int(value.strip())
            except ValueError:
                break
    return 1001


def queue_states(job_ids):
    """{'123_4' or '125': (STATE, node list, reason)} for every task of these jobs Slurm still
    knows (pending, running, and finished ones not yet forgotten)."""
    if not job_ids:
        return {}
    result = run(["squeue", "-h", "-r", "-t", "all", "-j", ",".join(job_ids), "-o", "%i|%T|%N|%r"], check=False)
    states = {}
    for line in result.stdout.splitlines():
        parts = line.strip().split("|")
        if len(parts) == 4:
            states[parts[0]] = (parts[1], parts[2], parts[3])
    return states


def accounting_states(job_ids):
    """(states like queue_states, None) from sacct, or ({}, why not) when accounting is off."""
    if not job_ids or shutil.which("sacct") is None:
        return {}, "sacct is not installed"
    result = run(["sacct", "-n", "-P", "-X", "-j", ",".join(job_ids), "-o", "JobID,State,NodeList,Reason"],
                 check=False)
    if result.returncode != 0 or "accounting storage is disabled" in (result.stdout + result.stderr).lower():
        return {}, (result.stderr or result.stdout).strip() or "sacct failed"
    states = {}
    for line in result.stdout.splitlines():
        parts = line.strip().split("|")
        if len(parts) >= 3:
            states[parts[0]] = (parts[1].split()[0], parts[2], parts[3] if len(parts) > 3 else "")
    return states, None


def cancel(job_ids):
    if job_ids:
        run(["scancel", *job_ids], check=False)


def job_command(job_id):
    """The batch script of a job Slurm still knows (scontrol's Command=), or None."""
    result = run(["scontrol", "show", "job", str(job_id)], check=False)
    for field in result.stdout.split():
        if field.startswith("Command="):
            return field.split("=", 1)[1]
    return None
