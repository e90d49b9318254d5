"""Schedules the runs on Dask distributed and stores their rows as they arrive.

- Cluster: a LocalCluster of `workers` processes with one thread each (a run is CPU-bound: one
  run per core, and a crash or a kill takes down one run, not the client), or an existing cluster
  by its scheduler address.
- Resumable: runs whose key is already stored are not submitted.
- Fault tolerant: a run problem comes back as an error row (campaign/worker.py); a lost worker's
  tasks are rescheduled by the scheduler (and `retries` resubmits a task that raised, e.g. a
  worker killed mid-task past the scheduler's own allowance); a task that still fails is stored
  as an error row. Rows are written only here, once per completed future, so each run is stored
  exactly once.
"""

import logging
import math
import os
import sys
import time

from .store import Store
from .worker import _nan_row


def _error_row(spec, message):
    return {
        "run_key": spec["run_key"], "grade": spec["grade"], "profile": spec["profile"],
        "method": int(spec["method"]), "method_name": spec["method_name"],
        "seed": int(spec["seed"]), "step_s": float(spec["step"]),
        "parameters": spec["parameters_json"], **_nan_row(), "run_time_s": math.nan,
        "status": "error", "error": message, "worker": "",
    }


class Progress:
    """A one-line bar on a terminal; elsewhere a line at every tenth of the runs."""

    def __init__(self, total, stream=sys.stderr, enabled=True):
        self.total, self.stream, self.enabled = total, stream, enabled
        self.done = self.errors = 0
        self.start = time.monotonic()
        self.tty = getattr(stream, "isatty", lambda: False)()
        self._last_tenth = 0

    def update(self, ok):
        self.done += 1
        self.errors += 0 if ok else 1
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        eta = elapsed / self.done * (self.total - self.done)
        text = (f"{self.done}/{self.total} runs, {self.errors} errors, "
                f"{elapsed:.0f} s elapsed, ETA {eta:.0f} s")
        if self.tty:
            width = 30
            fill = int(width * self.done / self.total)
            self.stream.write(f"\rcampaign [{'=' * fill}{' ' * (width - fill)}] {text}")
            if self.done == self.total:
                self.stream.write("\n")
        else:
            tenth = self.done * 10 // self.total
            if tenth > self._last_tenth or self.done == self.total:
                self._last_tenth = tenth
                self.stream.write(f"campaign: {text}\n")
        self.stream.flush()


def pending(runs, store, retry_errors=False):
    """The runs still to do: not stored, or (with retry_errors) stored as an error."""
    stored = store.status_by_key()
    return [r for r in runs
            if r["run_key"] not in stored or (retry_errors and stored[r["run_key"]] != "ok")]


def open_client(scheduler=None, workers=2):
    """A Dask client on an existing scheduler, or on a new LocalCluster (closed with the client)."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler, timeout="30s")
        ship_code(client)
        return client
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR)
    client = Client(cluster)
    # Closing the client closes the cluster it made.
    client._fogmwd_cluster = cluster
    return client


def ship_code(client):
    """Uploads the run function's module (campaign/worker.py, in a zip as `campaign.worker`) to
    the scheduler and the workers, present and future: a cluster started elsewhere then needs
    fmpy, not this repository on its Python path. (The scheduler unpickles the task graph too,
    so the module must be importable there; Client.upload_file serves both.)"""
    import tempfile
    import zipfile

    here = os.path.dirname(os.path.abspath(__file__))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "fogmwd_campaign.zip")
        with zipfile.ZipFile(path, "w") as z:
            z.writestr("campaign/__init__.py", "")
            z.write(os.path.join(here, "worker.py"), "campaign/worker.py")
        client.upload_file(path)


def close_client(client):
    cluster = getattr(client, "_fogmwd_cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()


def run_campaign(runs, store, fmu_path, client, *, retries=2, batch=50, flush_s=30.0,
                 progress=True, on_result=None):
    """Runs `runs` (grid.expand's specs, already filtered by `pending`) on `client` and stores
    every row. Returns the number of rows written. `on_result(row, done)` is called after each
    row (tests use it to kill a worker mid-campaign)."""
    from dask.distributed import as_completed

    from . import worker

    if not runs:
        return 0
    store = store if isinstance(store, Store) else Store(store)
    specs = {r["run_key"]: r for r in runs}
    futures = client.map(worker.run_one, runs, fmu_path=fmu_path,
                         key=[f"fogmwd-run-{r['run_key']}" for r in runs],
                         retries=retries, pure=False)
    key_of = {f.key: r["run_key"] for f, r in zip(futures, runs)}
    bar = Progress(len(runs), enabled=progress)
    buffer, written, last_flush = [], 0, time.monotonic()
    try:
        for future in as_completed(futures):
            spec = specs[key_of[future.key]]
            if future.status == "finished":
                row = future.result()
            else:
                # The task itself failed (e.g. its worker died more often than the scheduler
                # allows, KilledWorker): store it as an error rather than lose it.
                exc = future.exception()
                row = _error_row(spec, f"task failed: {type(exc).__name__}: {exc}")
            future.release()
            buffer.append(row)
            bar.update(row["status"] == "ok")
            if on_result is not None:
                on_result(row, bar.done)
            if len(buffer) >= batch or time.monotonic() - last_flush > flush_s:
                store.write(buffer)
                written += len(buffer)
                buffer, last_flush = [], time.monotonic()
    finally:
        # Whatever stops the loop (Ctrl-C, a lost scheduler), the rows already received are kept.
        if buffer:
            store.write(buffer)
            written += len(buffer)
    return written
