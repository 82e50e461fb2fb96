"""The Python package against the command line and the closed forms: the same scene through
``talus.run`` and through ``talus run`` gives the same numbers bit for bit; Ritter's dam break
against its closed form; errors raised with the key, the value and the range.

Run by scripts/check after the wheel is built and installed: python3 -m unittest discover
python/tests. TALUS_BIN names the talus binary to compare with."""

import csv
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np

import talus

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TALUS = os.environ.get("TALUS_BIN", os.path.join(ROOT, "target", "release", "talus"))


def ritter(h0, x, t, g=9.81):
    """Ritter's dam break of depth h0 at x = 0, t > 0: the depth at x."""
    c0 = math.sqrt(g * h0)
    if x <= -c0 * t:
        return h0
    if x >= 2 * c0 * t:
        return 0.0
    return (2 * c0 - x / t) ** 2 / (9 * g)


class Talus(unittest.TestCase):
    def test_the_same_scene_gives_the_command_line_numbers_bit_for_bit(self):
        text = talus.case_toml("ritter-dam-break")
        r = talus.run(text, threads=2)
        with tempfile.TemporaryDirectory() as d:
            scene = os.path.join(d, "s.toml")
            with open(scene, "w") as f:
                f.write(text)
            subprocess.run([TALUS, "run", scene, "--out", os.path.join(d, "out"), "--quiet"], check=True)
            with open(os.path.join(d, "out", "final.csv")) as f:
                rows = list(csv.DictReader(f))
            import json

            with open(os.path.join(d, "out", "summary.json")) as f:
                cli = json.load(f)
        # final.csv: rows from the south, x fastest; the arrays: north row first.
        ny, nx = r.final_depth.shape
        assert (ny, nx) == (cli["ny"], cli["nx"]) == (1, 400)
        h = np.array([float(row["h"]) for row in rows]).reshape(ny, nx)[::-1]
        # The rasters write a dry cell (h <= h_dry) as 0, as final_depth.asc does.
        h_dry = cli["scheme"]["h_dry"]
        np.testing.assert_array_equal(r.final_depth, np.where(h > h_dry, h, 0.0))
        for key in ("mass_initial", "mass_final", "steps", "dt_min", "max_depth", "peaks"):
            self.assertEqual(r.summary[key], cli[key], key)
        self.assertEqual(r.x[0], float(rows[0]["x"]))

    def test_ritter_against_its_closed_form_and_a_dict_scene_equals_its_toml(self):
        text = talus.case_toml("ritter-dam-break")
        r = talus.run(text)
        t = r.summary["t_end"]
        dx = r.transform[1]
        err = sum(abs(h - ritter(1.0, x - 10.0, t)) * dx for x, h in zip(r.x, r.final_depth[0]))
        self.assertLess(err, 0.5 * dx)  # L1 within half a cell of h0 (van Leer, 400 cells)
        import tomllib

        d = tomllib.loads(text)
        r2 = talus.run(d)
        np.testing.assert_array_equal(r.peak_speed, r2.peak_speed)
        # The peak pressure is rho |u|^2 of the peak speed, rho = 1000 kg/m^3 for water.
        np.testing.assert_array_equal(r.peak_pressure, (1000.0 * r.peak_speed) * r.peak_speed)

    def test_errors_name_the_key_the_value_and_the_range(self):
        import tomllib

        d = tomllib.loads(talus.case_toml("ritter-dam-break"))
        d["numerics"]["cfl"] = 0.9
        with self.assertRaises(talus.InputError) as e:
            talus.run(d)
        self.assertIn("cfl", str(e.exception))
        self.assertIn("0.9", str(e.exception))
        self.assertIn("0.5", str(e.exception))
        self.assertTrue(issubclass(talus.InputError, ValueError))
        d = tomllib.loads(talus.case_toml("ritter-dam-break"))
        d["run"]["max_steps"] = 3
        with self.assertRaises(talus.NoSolution) as e:
            talus.run(d)
        self.assertIn("max_steps", str(e.exception))
        with self.assertRaises(talus.InputError):
            talus.case_toml("no-such-case")
        self.assertIn("ritter-dam-break", [n for n, _ in talus.cases()])

    def test_a_shipped_dem_scene_runs_from_its_path_with_its_georeference(self):
        path = os.path.join(ROOT, "host", "scenes", "avakot-release.toml")
        import tomllib

        with open(path, "rb") as f:
            d = tomllib.load(f)
        d["run"]["t_end"] = 5.0
        r = talus.run(d, base=os.path.dirname(path))
        s = r.summary
        self.assertAlmostEqual(s["release_volumes"][0], s["mass_initial"])
        self.assertEqual(r.transform[0], s["xllcorner"])
        self.assertEqual(r.transform[3], s["yllcorner"] + s["ny"] * s["dy"])
        self.assertTrue(np.isnan(r.peak_depth).any())  # NODATA walls


if __name__ == "__main__":
    unittest.main()
