"""Where a farm job stands, frame by frame: the job directory's own records (what each task
did, written by the task itself) joined with what Slurm says about each task (pending, running,
or finished without a record: killed, cancelled, its node lost)."""

from . import slurm

# Slurm states of a task that has not finished (squeue's long names).
ACTIVE = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "REQUEUED", "REQUEUE_FED", "REQUEUE_HOLD",
          "RESIZING", "SUSPENDED", "SIGNALING", "STAGE_OUT", "STOPPED", "RESV_DEL_HOLD", "SPECIAL_EXIT"}
TERMINAL_STATES = ("done", "failed", "cancelled")


def slurm_ids(manifest):
    """The job ids that were submitted: arrays and merges."""
    submitted = manifest.get("slurm", {})
    return [array["job_id"] for array in submitted.get("arrays", [])] + list(submitted.get("merges", {}).values())


def task_status(job, record_name, slurm_id, slurm_states, cancelled):
    """{'state': pending|running|done|failed|cancelled, 'message', 'node', 'record'} of one task."""
    record = job.state(record_name)
    state = record.get("state")
    slurm_state, node, reason = slurm_states.get(slurm_id, (None, "", ""))
    if state in ("done", "failed"):
        return {"state": state, "message": record.get("message", ""), "node": record.get("node", ""), "record": record}
    if slurm_state in ACTIVE:
        if slurm_state == "RUNNING" or state == "running":
            return {"state": "running", "message": "", "node": node or record.get("node", ""), "record": record}
        why = "" if reason in ("None", "") else f" ({reason})"
        requeued = " again (requeued)" if record.get("attempt") else ""
        return {"state": "pending", "message": f"waiting{requeued}{why}", "node": "", "record": record}
    if slurm_state is not None:   # Slurm finished it but the task wrote no result
        if slurm_state.startswith("CANCELLED") or state == "cancelled":
            return {"state": "cancelled", "message": f"Slurm: {slurm_state}", "node": node, "record": record}
        log = record.get("log", "its log")
        return {"state": "failed", "node": node, "record": record,
                "message": f"Slurm says {slurm_state}{'' if reason in ('None', '') else ' (' + reason + ')'} "
                           f"but the task recorded no result: it was killed (memory? time limit?); see {log}"}
    if cancelled or state == "cancelled":
        return {"state": "cancelled", "message": "cancelled", "node": "", "record": record}
    if state == "running":
        return {"state": "failed", "node": record.get("node", ""), "record": record,
                "message": f"started on {record.get('node')} but never finished, and Slurm no longer knows the "
                           f"task; see {record.get('log')}"}
    return {"state": "pending", "message": "not started (Slurm does not list it yet)", "node": "", "record": record}


def frame_statuses(job, manifest, slurm_states):
    """[{frame, state, message, node, seconds, image}] in frame order."""
    cancelled = bool(manifest.get("cancelled"))
    by_frame = {}
    for task in manifest["tasks"]:
        by_frame.setdefault(task["frame"], []).append(task)
    rows = []
    for frame in manifest["frames"]:
        tasks = by_frame[frame]
        statuses = [task_status(job, task["name"], task.get("slurm_id"), slurm_states, cancelled) for task in tasks]
        merge = manifest.get("merges", {}).get(str(frame))
        row = {"frame": frame, "image": tasks[0]["image"] if merge is None else merge["image"],
               "node": statuses[0]["node"], "tasks": len(tasks)}
        seconds = sum(status["record"].get("seconds", 0.0) for status in statuses)
        failed = [status["message"] for status in statuses if status["state"] == "failed"]
        if merge is None:
            row.update(state=statuses[0]["state"], message=statuses[0]["message"])
        else:
            tiles = [status for status, task in zip(statuses, tasks) if task.get("kind", "tile") == "tile"]
            done = sum(status["state"] == "done" for status in tiles)
            merge_status = task_status(job, merge["name"], merge.get("slurm_id"), slurm_states, cancelled)
            seconds += merge_status["record"].get("seconds", 0.0)
            if merge_status["state"] == "done":
                row.update(state="done", message="", node=merge_status["node"])
            elif failed:
                row.update(state="failed", message="; ".join(failed) + "; the frame was not assembled")
            elif merge_status["state"] == "failed":
                row.update(state="failed", message=merge_status["message"])
            elif merge_status["state"] == "cancelled" or any(s["state"] == "cancelled" for s in statuses):
                row.update(state="cancelled", message=f"{done}/{len(tiles)} tiles done")
            elif merge_status["state"] == "running" or any(s["state"] == "running" for s in statuses):
                row.update(state="running", message=f"{done}/{len(tiles)} tiles done"
                           + (", merging" if merge_status["state"] == "running" else ""))
            else:
                row.update(state="pending", message=f"{done}/{len(tiles)} tiles done")
        row["seconds"] = seconds
        rows.append(row)
    return rows


def gather(job, manifest):
    """(rows, note): the frames' states and a line about where Slurm's answers came from."""
    ids = slurm_ids(manifest)
    states = slurm.queue_states(ids)
    note = None
    known = {key.split("_")[0] for key in states}
    forgotten = [job_id for job_id in ids if job_id not in known]
    if forgotten:
        accounting, why = slurm.accounting_states(forgotten)
        states.update(accounting)
        if why:
            note = (f"sacct: {why}; Slurm has forgotten jobs {','.join(forgotten)}, so their states come from "
                    "the job directory's own records")
    return frame_statuses(job, manifest, states), note


def active(manifest):
    """Whether any of the job's Slurm jobs is still pending or running."""
    states = slurm.queue_states(slurm_ids(manifest))
    return any(state in ACTIVE for state, _, _ in states.values())
