"""talus.sweep against truths known by construction and against itself: a 16-member sweep of
Ritter's dam break (the reservoir depth over a list, the Courant number by a Latin hypercube)
gives the same files, byte for byte, in one process without Dask, on a LocalCluster of two
worker processes and through the command line; where the rarefaction has not arrived the peak
depth is the reservoir's, so the probability of exceeding 0.5 m there is the fraction of the
listed depths above it and its quantiles are NumPy's of those depths. A worker process killed
mid-sweep does not lose or double a member.

Run by scripts/check after the wheel is installed: python -m pytest python/tests. TALUS_BIN
names the talus binary."""

import csv
import filecmp
import os
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np

import talus

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TALUS = os.environ.get("TALUS_BIN", os.path.join(ROOT, "target", "release", "talus"))

DEPTHS = [0.25, 0.5, 0.75, 1.0]
PLAN = """base = "base.toml"
members = 4
seed = 3
{set}
[[vary]]
key = "release.0.depth"
values = [0.25, 0.5, 0.75, 1.0]
[[vary]]
key = "numerics.cfl"
range = [0.3, 0.45]
[maps]
depth = [0.5]
speed = [1.0]
pressure = [1.0]
quantiles = [0.5, 0.9]
"""
# A finer grid (2000 cells of 1 cm, about 0.5 s a member on one core) so that a worker can be
# killed mid-sweep.
FINE = '[set]\n"grid.nx" = 2000\n"grid.dx" = 0.01\n"grid.dy" = 0.05\n'
RESERVOIR_X = 2.0  # (m): the rarefaction's head is at 10 - sqrt(g h0) t >= 6.9 m at t = 1 s


# A sweep on a real DEM: a 300 m crop of the avaKot GeoTIFF (EPSG:31287) at 20 m cells, the
# release depth over a list.
KOT_DEPTHS = [0.5, 1.0, 2.0, 3.0]
KOT_BASE = """name = "kot-tif"
[terrain]
kind = "dem"
path = "{dem}"
bbox = [177700.0, 376500.0, 178000.0, 376800.0]
cellsize = 20.0
nodata = "wall"
[material]
kind = "voellmy"
mu = 0.25
xi = 1500.0
[[release]]
shape = "box"
x_min = 177764.3
x_max = 177906.8
y_min = 376563.9
y_max = 376716.4
depth = {depth}
[boundaries]
west = "open"
east = "open"
south = "open"
north = "open"
[run]
t_end = 5.0
"""


def asc(path):
    """An ESRI ASCII grid's values, north row first, NaN for NODATA."""
    with open(path) as f:
        head = [next(f).split() for _ in range(6)]
    meta = {k.lower(): float(v) for k, v in head}
    data = np.loadtxt(path, skiprows=6, ndmin=2)
    data[data == meta["nodata_value"]] = np.nan
    return meta, data


def at_x(path, x):
    meta, data = asc(path)
    i = int((x - meta["xllcorner"]) // meta["cellsize"])
    return data[-1, i]


def rows(out):
    with open(os.path.join(out, "members.csv")) as f:
        return list(csv.DictReader(f))


def same_files(a, b):
    names = sorted(os.listdir(a))
    assert sorted(os.listdir(b)) == names, (names, sorted(os.listdir(b)))
    match, mismatch, errors = filecmp.cmpfiles(a, b, names, shallow=False)
    return mismatch + errors


def local_cluster():
    from dask.distributed import LocalCluster

    return LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )


class Sweep(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.dir = self._tmp.name
        with open(os.path.join(self.dir, "base.toml"), "w") as f:
            f.write(talus.case_toml("ritter-dam-break"))

    def tearDown(self):
        self._tmp.cleanup()

    def plan(self, name, set_=""):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(PLAN.format(set=set_))
        return path

    def test_one_process_a_local_cluster_and_the_cli_write_the_same_bytes(self):
        from dask.distributed import Client

        plan = self.plan("plan.toml")
        serial = os.path.join(self.dir, "serial")
        r = talus.sweep(plan, serial, client="local-serial")
        self.assertEqual((r["members"], r["failed"]), (16, 0))
        with local_cluster() as cluster, Client(cluster) as client:
            talus.sweep(plan, os.path.join(self.dir, "dask"), client=client)
        cli = os.path.join(self.dir, "cli")
        subprocess.run([TALUS, "sweep", plan, "--out", cli, "--quiet"], check=True)
        self.assertEqual(same_files(serial, os.path.join(self.dir, "dask")), [])
        self.assertEqual(same_files(serial, cli), [])
        # Known by construction: the reservoir cell keeps h0; 2 of the 4 depths (each 4
        # members) are above 0.5 m.
        p = at_x(os.path.join(serial, "p_depth_gt_0.5.asc"), RESERVOIR_X)
        self.assertEqual(p, sum(d > 0.5 for d in DEPTHS) / len(DEPTHS))
        peaks = np.repeat(DEPTHS, 4)
        for q in (0.5, 0.9):
            got = at_x(os.path.join(serial, "q_depth_%s.asc" % q), RESERVOIR_X)
            self.assertAlmostEqual(got, np.quantile(peaks, q), places=12)
        ids = [row["id"] for row in rows(serial)]
        self.assertEqual(ids, ["m%04d" % i for i in range(16)])

    def test_a_worker_killed_mid_sweep_loses_no_member_and_doubles_none(self):
        from dask.distributed import Client

        plan = self.plan("fine.toml", FINE)
        out = os.path.join(self.dir, "killed")
        killed = []
        with local_cluster() as cluster, Client(cluster) as client:
            pids = client.run(os.getpid)  # worker address -> process id
            done = threading.Event()

            def kill_one_busy_worker():
                started = time.time()
                while not done.is_set() and time.time() - started < 60:
                    busy = [a for a, keys in client.processing().items() if keys and a in pids]
                    if time.time() - started > 0.5 and busy:
                        os.kill(pids[busy[0]], signal.SIGKILL)
                        killed.append((busy[0], time.time()))
                        return
                    time.sleep(0.05)

            killer = threading.Thread(target=kill_one_busy_worker)
            killer.start()
            try:
                r = talus.sweep(plan, out, client=client)
            finally:
                done.set()
                killer.join()
            ended = time.time()
        self.assertEqual(len(killed), 1, "a worker was killed")
        self.assertLess(killed[0][1], ended, "before the sweep ended")
        self.assertEqual((r["members"], r["failed"]), (16, 0))
        got = rows(out)
        self.assertEqual([row["id"] for row in got], ["m%04d" % i for i in range(16)])
        self.assertTrue(all(row["status"] == "ok" for row in got), got)
        # And the files are those of an undisturbed sweep.
        serial = os.path.join(self.dir, "serial")
        talus.sweep(plan, serial, client="local-serial")
        self.assertEqual(same_files(serial, out), [])

    def test_maps_on_a_geotiff_dem_open_in_gdal_as_the_members_counted_one_by_one(self):
        """GDAL (rasterio) opens the probability and quantile maps of a sweep on the avaKot
        GeoTIFF with the DEM's CRS and the grid of a run of the base scene, and each cell's
        probability and quantile equal NumPy's count and quantile over the members' own peak
        maps, each member run alone through talus.run."""
        import rasterio

        dem = os.path.join(ROOT, "host", "data", "avaframe_avaKot_dem", "avaKot.tif")
        base = KOT_BASE.format(dem=dem, depth=1.0)
        with open(os.path.join(self.dir, "kot.toml"), "w") as f:
            f.write(base)
        plan = os.path.join(self.dir, "kot-plan.toml")
        with open(plan, "w") as f:
            f.write(
                'base = "kot.toml"\n[[vary]]\nkey = "release.0.depth"\n'
                "values = %r\n[maps]\ndepth = [0.5, 1.5]\nquantiles = [0.25, 0.5]\n"
                % KOT_DEPTHS
            )
        out = os.path.join(self.dir, "kot")
        r = talus.sweep(plan, out, client="local-serial")
        self.assertEqual((r["members"], r["failed"]), (len(KOT_DEPTHS), 0))
        peaks = np.array(
            [talus.run(KOT_BASE.format(dem=dem, depth=d), base=self.dir).peak_depth for d in KOT_DEPTHS]
        )
        one = talus.run(base, base=self.dir)
        with rasterio.open(dem) as d:
            crs = d.crs
        wet = ~np.isnan(peaks[0])
        for t in (0.5, 1.5):
            with rasterio.open(os.path.join(out, "p_depth_gt_%s.tif" % t)) as m:
                self.assertEqual(m.crs, crs)
                self.assertEqual(m.transform.to_gdal(), one.transform)
                p = m.read(1, masked=True)
            self.assertTrue(np.array_equal(np.ma.getmaskarray(p), ~wet))
            np.testing.assert_array_equal(p.data[wet], (peaks > t).mean(axis=0)[wet])
            self.assertGreater(p.max(), 0.0)
            self.assertTrue(os.path.getsize(os.path.join(out, "p_depth_gt_%s.png" % t)) > 0)
        for q in (0.25, 0.5):
            with rasterio.open(os.path.join(out, "q_depth_%s.tif" % q)) as m:
                self.assertEqual(m.crs, crs)
                got = m.read(1, masked=True)
            np.testing.assert_allclose(
                got.data[wet], np.quantile(peaks, q, axis=0)[wet], rtol=0, atol=1e-12
            )

    def test_a_bad_plan_raises_input_error_naming_the_key(self):
        path = os.path.join(self.dir, "bad.toml")
        with open(path, "w") as f:
            f.write('base = "base.toml"\n[[vary]]\nkey = "release.0.depth"\nrange = [1.0, 0.5]\n')
        with self.assertRaises(talus.InputError) as e:
            talus.sweep(path, os.path.join(self.dir, "out"), client="local-serial")
        self.assertIn("release.0.depth", str(e.exception))
        self.assertIn("[1, 0.5]", str(e.exception))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "out")))


if __name__ == "__main__":
    unittest.main()
