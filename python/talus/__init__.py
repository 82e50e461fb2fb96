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
"""

import json
import os

import numpy as np

from ._talus import InputError, NoSolution, __version__
from ._talus import case as _case
from ._talus import case_names as _case_names
from ._talus import run as _run

__all__ = ["run", "Result", "cases", "case_toml", "InputError", "NoSolution", "__version__"]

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
