"""Talus from Python: run a scene, get its fields as NumPy arrays and its summary as a dict.

    import talus
    r = talus.run("host/scenes/avakot-release.toml")
    r.summary["runout"]["travel_angle_deg"]
    r.peak_pressure.max()            # Pa; arrays are (rows, columns), north row first

A scene is a path to a TOML file (relative paths in it against the file's directory), TOML text,
or a dict with the same keys (``talus.case_toml(name)`` prints a canonical one; the README's
scene reference lists every key). Validation is the command line's: a bad scene raises
``talus.InputError`` (a ``ValueError``) naming the key, the value and the valid range; a run
with no solution raises ``talus.NoSolution`` (a ``RuntimeError``).

Sweeps: ``talus.sweep("host/scenes/sweeps/avakot-sweep.toml", "runs/sweep")`` runs the members of a
plan (``talus sweep --example`` prints one) as Dask tasks on a LocalCluster of this machine, or
on the cluster of a ``dask.distributed.Client`` given as ``client``, and writes the files that
``talus sweep`` writes, the same bytes.
"""

import json
import os

import numpy as np

from ._talus import InputError, NoSolution, __version__
from ._talus import case as _case
from ._talus import case_names as _case_names
from ._talus import run as _run
from ._talus import SweepReducer as _SweepReducer
from ._talus import sweep_failed_outcome as _sweep_failed_outcome
from ._talus import sweep_members as _sweep_members
from ._talus import sweep_run_member as _sweep_run_member

__all__ = [
    "run",
    "sweep",
    "Result",
    "cases",
    "case_toml",
    "InputError",
    "NoSolution",
    "__version__",
]

class Result:
    """One run: ``summary`` (the dict of ``summary.json``), the fields as (rows, columns) float64
    arrays with the north row first, as rasterio reads the run's rasters (``peak_depth`` m,
    ``peak_speed`` m/s, ``peak_pressure`` ρ|u|² Pa, ``peak_basal_pressure`` Pa,
    ``arrival_time`` s, ``final_depth`` m, ``bed`` m; NaN where there is no data), ``transform``
    (GDAL's geotransform: x0, dx, 0, y_top, 0, -dy) and the cell centres ``x`` (west to east) and
    ``y`` (north to south)."""

    def __init__(self, raw):
        self.summary = json.loads(raw["summary_json"])
        # The extension names the fields; each is also an attribute.
        self.fields = dict(raw["fields"])
        for name, values in self.fields.items():
            setattr(self, name, values)
        self.transform = tuple(raw["transform"])
        ny, nx = raw["shape"]
        x0, dx, _, ytop, _, mdy = self.transform
        self.x = x0 + (np.arange(nx) + 0.5) * dx
        self.y = ytop + (np.arange(ny) + 0.5) * mdy

    def __repr__(self):
        s = self.summary
        return "<talus.Result {} t_end={} s, {} x {} cells, volume {:.6g} m^3>".format(
            s["name"], s["t_end"], s["nx"], s["ny"], s["mass_final"]
        )


def run(scene, base=None, threads=None):
    """Runs ``scene`` (a path to a .toml file, TOML text, or a dict) to its ``run.t_end`` and
    returns a :class:`Result`. Relative paths in the scene resolve against ``base`` (default: the
    scene file's directory, else the current directory). ``threads``: worker threads (default
    all cores); the result is the same bit for bit on any number."""
    if isinstance(scene, dict):
        text, fmt = json.dumps(scene), "json"
        base = base or os.getcwd()
    elif isinstance(scene, os.PathLike) or (
        isinstance(scene, str) and scene.endswith(".toml") and "\n" not in scene
    ):
        path = os.fspath(scene)
        with open(path, encoding="utf-8") as f:
            text, fmt = f.read(), "toml"
        base = base or os.path.dirname(os.path.abspath(path))
    elif isinstance(scene, str):
        text, fmt = scene, "toml"
        base = base or os.getcwd()
    else:
        raise TypeError("scene: a path to a .toml file, TOML text or a dict, not %r" % type(scene))
    return Result(_run(text, fmt, os.fspath(base), threads))


def cases():
    """The canonical scenes: a list of (name, description)."""
    return list(_case_names())


def case_toml(name):
    """A canonical scene as commented TOML text (``talus case NAME`` on the command line)."""
    return _case(name)


def run_member(text, base):
    """One member of a sweep (its scene text, relative paths against ``base``) run on one
    thread: its outcome as bytes for the reducer. A pure function of its arguments, so a Dask
    task that runs it can be retried anywhere; a member that fails is an outcome, not an
    exception."""
    return _sweep_run_member(text, base)


def sweep(plan, out_dir, client=None):
    """Runs the members of the sweep plan ``plan`` (a path to its TOML file) and writes into
    ``out_dir`` the files of ``talus sweep PLAN --out DIR``, byte for byte: members.csv, the
    probability and quantile rasters with their maps, and sweep.json. Returns a dict: members,
    failed, files.

    ``client``: None starts a ``dask.distributed.LocalCluster`` on this machine (one process of
    one thread per core) for the sweep and closes it after; a ``dask.distributed.Client`` runs
    the members on its cluster (its workers need ``talus`` installed and the plan's input files
    at the same paths); ``"local-serial"`` runs them one after the other in this process,
    without Dask. Each member is one task (``talus.run_member``), submitted with its id in its
    key and reduced as it completes, in any order: the outputs do not depend on it. A task that
    fails (its worker lost more often than the scheduler allows) is recorded as a failed member.
    """
    plan = os.fspath(plan)
    out_dir = os.fspath(out_dir)
    members = _sweep_members(plan)
    reducer = _SweepReducer(plan)
    if isinstance(client, str):
        if client != "local-serial":
            raise ValueError("client: a dask.distributed.Client, None or 'local-serial', not %r" % client)
        for mid, text, base in members:
            reducer.add(mid, run_member(text, base))
        return reducer.finish(out_dir)
    from dask.distributed import Client, LocalCluster, as_completed

    owned = []
    if client is None:
        cluster = LocalCluster(
            n_workers=os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
        )
        owned.append(cluster)
        client = Client(cluster)
        owned.append(client)
    try:
        futures = {}
        for mid, text, base in members:
            # The key names the member and its scene, so a retried or repeated task is the same.
            key = "talus-member-%s-%s" % (mid, _digest(text, base))
            futures[client.submit(run_member, text, base, key=key, pure=True)] = mid
        for future in as_completed(futures):
            mid = futures[future]
            try:
                outcome = future.result()
            except Exception as e:  # the task, not the member, failed
                outcome = _sweep_failed_outcome("the Dask task failed: %s: %s" % (type(e).__name__, e))
            reducer.add(mid, outcome)
            future.release()
    finally:
        for thing in reversed(owned):
            thing.close()
    return reducer.finish(out_dir)


def _digest(*parts):
    import hashlib

    h = hashlib.sha256()
    for p in parts:
        h.update(p.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()[:16]
