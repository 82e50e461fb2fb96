"""GDAL's view of Talus's rasters, for host/tests/gdal.rs (run there with python3; needs rasterio).

  python3 gdal_check.py check SPEC.json   every output raster of a run against the input DEM
  python3 gdal_check.py plane SPEC.json   writes GeoTIFF planes for Talus to read

check: SPEC gives the run's output directory, the DEM (and the .prj the scene names, if any), the
scene's bbox and cellsize, the format Talus should have written, h_dry, and optionally the output
directory of a run on the same data whose rasters must be identical. Each raster must open in GDAL
with the DEM's CRS as GDAL reads it, the geotransform that the crop and the cell size give (computed
here from the DEM as GDAL reads it, not from Talus's numbers), the shape in summary.json, NODATA
set; final_depth must hold final.csv's depths at the centres final.csv gives. Exits non-zero with a
message on the first failure.

plane: SPEC lists files to write (and ESRI ASCII grids to copy as GeoTIFFs): a plane z = z0 + a (x - x0) + b (y - y0) at the pixel centres of
a grid from its upper-left corner (x0, y_top) with pixels dx by dy, NODATA at the listed (row, col)
holes, in the dtype, compression, tiling and AREA_OR_POINT given, with EPSG:25832.
"""

import csv
import json
import math
import os
import sys

try:
    import numpy as np
    import rasterio
    from rasterio.crs import CRS
    from rasterio.transform import Affine
except ImportError as e:  # the Rust test turns this into its failure message
    sys.exit(f"rasterio is missing ({e}): pip install rasterio")

STEMS = [
    "peak_depth",
    "final_depth",
    "peak_speed",
    "peak_pressure",
    "peak_basal_pressure",
    "arrival_time",
]


def fail(msg):
    sys.exit(f"gdal_check: {msg}")


def open_raster(path):
    # GDAL reads an ESRI ASCII grid with decimals as 32-bit floats unless told otherwise.
    if path.endswith(".asc"):
        return rasterio.open(path, DATATYPE="Float64")
    return rasterio.open(path)


def expected_grid(spec):
    """The transform and shape of the run's grid from the DEM as GDAL reads it: the bbox crop
    (widened to whole cells), then square cells of `cellsize` (else of the smaller side)."""
    with rasterio.open(spec["dem"]) as d:
        t, (h, w) = d.transform, d.shape
    if t.b != 0 or t.d != 0:
        fail(f"the DEM is rotated: {t}")
    dx, dy = t.a, -t.e
    xll, yll = t.c, t.f - h * dy
    i0, i1, j0, j1 = 0, w, 0, h
    if spec.get("bbox"):
        x_min, y_min, x_max, y_max = spec["bbox"]
        col = lambda x: min(max((x - xll) / dx, 0.0), w)
        row = lambda y: min(max((y - yll) / dy, 0.0), h)
        i0, i1 = math.floor(col(x_min)), math.ceil(col(x_max))
        j0, j1 = math.floor(row(y_min)), math.ceil(row(y_max))
    nx, ny = i1 - i0, j1 - j0
    x0, y0 = xll + i0 * dx, yll + j0 * dy
    cell = spec.get("cellsize") or min(dx, dy)
    if spec.get("cellsize") or dx != dy:
        nx = math.floor(nx * dx / cell + 1e-9)
        ny = math.floor(ny * dy / cell + 1e-9)
    return Affine(cell, 0.0, x0, 0.0, -cell, y0 + ny * cell), (ny, nx)


def dem_crs(spec):
    if spec.get("prj"):
        with open(spec["prj"]) as f:
            return CRS.from_wkt(f.read())
    with rasterio.open(spec["dem"]) as d:
        return d.crs


def close(a, b, tol):
    return all(abs(p - q) <= tol for p, q in zip(a, b))


def check(spec):
    out = spec["out"]
    ext = spec["format"]
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    transform, shape = expected_grid(spec)
    crs = dem_crs(spec)
    if crs is None:
        fail(f"{spec['dem']}: GDAL reads no CRS for the input DEM")
    if (summary["ny"], summary["nx"]) != shape:
        fail(f"summary.json has {summary['nx']} x {summary['ny']} cells, expected {shape[1]} x {shape[0]}")
    rasters = sorted(n for n in os.listdir(out) if n.endswith((".asc", ".tif")))
    want = sorted(f"{s}.{ext}" for s in STEMS)
    if rasters != want:
        fail(f"{out}: rasters {rasters}, expected {want}")
    cell_tol = 1e-6  # m: the coordinates of a 5 m grid to a micrometre
    for name in rasters:
        path = os.path.join(out, name)
        if ext == "asc" and not os.path.exists(path[:-4] + ".prj"):
            fail(f"{name}: no .prj beside it")
        with open_raster(path) as r:
            if r.count != 1:
                fail(f"{name}: {r.count} bands")
            if r.crs != crs:
                fail(f"{name}: CRS {r.crs} is not the DEM's {crs}")
            if spec.get("epsg") and r.crs.to_epsg() != spec["epsg"]:
                fail(f"{name}: EPSG {r.crs.to_epsg()}, expected {spec['epsg']}")
            if not close(r.transform, transform, cell_tol):
                fail(f"{name}: transform {tuple(r.transform)}, expected {tuple(transform)}")
            if r.shape != shape:
                fail(f"{name}: shape {r.shape}, expected {shape}")
            if r.nodata is None:
                fail(f"{name}: no NODATA value")
            if r.dtypes[0] != "float64":
                fail(f"{name}: {r.dtypes[0]} samples (Talus writes float64)")
            data = r.read(1, masked=True)
        if spec.get("same_as"):
            other = os.path.join(spec["same_as"], STEM_OF(name) + "." + spec["same_as_format"])
            with open_raster(other) as o:
                ref = o.read(1, masked=True)
            if not (np.array_equal(data.mask, ref.mask)
                    and np.array_equal(data.filled(0.0), ref.filled(0.0))):
                diff = np.abs(data.filled(0.0) - ref.filled(0.0)).max()
                fail(f"{name}: differs from {other} (largest difference {diff})")
    # final_depth against final.csv: the depth of each cell, at the centre the CSV gives.
    with open_raster(os.path.join(out, f"final_depth.{ext}")) as r:
        depth = r.read(1, masked=True)
        t = r.transform
    with open(os.path.join(out, "final.csv")) as f:
        rows = list(csv.DictReader(f))
    ny, nx = shape
    if len(rows) != nx * ny:
        fail(f"final.csv has {len(rows)} rows for {nx} x {ny} cells")
    h_dry = spec["h_dry"]
    wet = 0
    for k, row in enumerate(rows):
        i, j = k % nx, k // nx
        r_ = ny - 1 - j  # GDAL's rows run from the north
        x, y = t * (i + 0.5, r_ + 0.5)
        if not close((x, y), (float(row["x"]), float(row["y"])), cell_tol):
            fail(f"cell {i}, {j}: final.csv centre ({row['x']}, {row['y']}), GDAL's ({x}, {y})")
        h = float(row["h"])
        if depth.mask[r_, i]:
            if h != 0.0:
                fail(f"cell {i}, {j}: NODATA (a wall) in final_depth, h = {h} in final.csv")
            continue
        want_h = h if h > h_dry else 0.0
        if depth[r_, i] != want_h:
            fail(f"cell {i}, {j}: final_depth {depth[r_, i]}, final.csv h = {h}")
        wet += h > h_dry
    if wet == 0:
        fail("no wet cell at t_end: the run checks nothing")
    print(f"gdal_check: {len(rasters)} rasters in {out} open with {crs.to_string()[:40]}..., "
          f"{transform.a} m cells from ({transform.c}, {transform.f}), {nx} x {ny}; {wet} wet cells")


def STEM_OF(name):
    return name.rsplit(".", 1)[0]


def plane(spec):
    for f in spec["files"]:
        rows, cols = f["rows"], f["cols"]
        dx, dy = f["dx"], f["dy"]
        x0, y_top = f["x0"], f["y_top"]
        z0, a, b = f["z0"], f["a"], f["b"]
        # Pixel centres: x = x0 + (i + 1/2) dx, y = y_top - (r + 1/2) dy (r from the north).
        i = np.arange(cols)[None, :]
        r = np.arange(rows)[:, None]
        x = x0 + (i + 0.5) * dx
        y = y_top - (r + 0.5) * dy
        z = z0 + a * (x - x0) + b * (y - (y_top - rows * dy))
        nodata = f["nodata"]
        z = z.astype(f["dtype"])
        for hr, hc in f["holes"]:
            z[hr, hc] = nodata
        profile = {
            "driver": "GTiff",
            "width": cols,
            "height": rows,
            "count": 1,
            "dtype": f["dtype"],
            "crs": CRS.from_epsg(25832),
            "transform": Affine(dx, 0.0, x0, 0.0, -dy, y_top),
            "nodata": nodata,
            "compress": f["compress"],
        }
        if f.get("tiled"):
            profile |= {"tiled": True, "blockxsize": 16, "blockysize": 16}
        with rasterio.open(f["path"], "w", **profile) as dst:
            dst.write(z, 1)
            dst.update_tags(AREA_OR_POINT=f["area_or_point"])
    for c in spec.get("copies", []):
        # An ESRI ASCII grid as a 64-bit GeoTIFF, values and georeference as GDAL reads them.
        with open_raster(c["src"]) as src:
            profile = src.profile | {"driver": "GTiff", "compress": "deflate"}
            with rasterio.open(c["dst"], "w", **profile) as dst:
                dst.write(src.read(1), 1)
    print(f"gdal_check: wrote {len(spec['files'])} GeoTIFF planes, "
          f"{len(spec.get('copies', []))} copies")


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("check", "plane"):
        sys.exit("usage: gdal_check.py check|plane SPEC.json")
    with open(sys.argv[2]) as f:
        spec = json.load(f)
    {"check": check, "plane": plane}[sys.argv[1]](spec)
