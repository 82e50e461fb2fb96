//! Talus's rasters as GDAL sees them (through rasterio, `tests/gdal_check.py`): every output
//! raster of `talus run` on each shipped DEM opens with the input's CRS and the geotransform that
//! the scene's crop and cell size give; the GeoTIFF outputs of the avaKot GeoTIFF hold the very
//! numbers of the ESRI ASCII outputs of avaKot.asc; a release raster given as a GeoTIFF (GDAL's
//! copy of the Ryggfonn one) gives the run of the ESRI ASCII one, byte for byte; and GeoTIFFs
//! that GDAL writes (planes of exactly representable values, 16-bit integers to 64-bit floats,
//! strips and tiles, NODATA holes, PixelIsArea and PixelIsPoint) are read by Talus to the exact
//! values and georeference.
//!
//! Python 3 with rasterio is required: without it these tests fail, saying `pip install
//! rasterio` (.ci/run installs it).

use std::path::{Path, PathBuf};
use std::process::Command;
use talus_host::io::geotiff;
use talus_host::io::raster::{Georef, Raster};

mod common;
use common::Scratch;

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(rel)
}

/// Runs `gdal_check.py MODE SPEC` (SPEC written to `dir`), failing the test with the checker's
/// message, or with how to install rasterio when Python or rasterio is missing.
fn gdal_check(dir: &Scratch, mode: &str, spec: &serde_json::Value) {
    let probe = Command::new("python3")
        .args(["-c", "import rasterio"])
        .output();
    match probe {
        Ok(o) if o.status.success() => {}
        Ok(o) => panic!(
            "python3 cannot import rasterio ({}): pip install rasterio",
            String::from_utf8_lossy(&o.stderr).trim()
        ),
        Err(e) => panic!("python3 does not run ({e}): install Python 3, then pip install rasterio"),
    }
    let path = dir.file(&format!("{mode}-spec.json"));
    std::fs::write(&path, spec.to_string()).expect("write the spec");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gdal_check.py");
    let out = Command::new("python3")
        .arg(&script)
        .arg(mode)
        .arg(&path)
        .output()
        .expect("python3 runs");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    eprint!("{stdout}");
    assert!(out.status.success(), "{stdout}{stderr}");
}

/// `talus run SCENE --out OUT --quiet` in `dir`, which must succeed.
fn talus_run(dir: &Scratch, scene: &str, out: &str) -> PathBuf {
    std::fs::write(dir.file(&format!("{out}.toml")), scene).expect("write the scene");
    let o = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["run", &format!("{out}.toml"), "--out", out, "--quiet"])
        .current_dir(&dir.0)
        .output()
        .expect("talus runs");
    assert!(
        o.status.success(),
        "talus run {out}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    dir.file(out)
}

/// A short granular run (2 s) on a DEM: the `[terrain]` keys given, a release, open boundaries.
fn scene(terrain: &str, release: &str) -> String {
    format!(
        "name = \"gdal\"\n[terrain]\nkind = \"dem\"\n{terrain}\n\
         [material]\nkind = \"granular\"\nphi_int_deg = 35.0\nphi_bed_deg = 25.0\n\
         [[release]]\n{release}\n\
         [boundaries]\nwest = \"open\"\neast = \"open\"\nsouth = \"open\"\nnorth = \"open\"\n\
         [numerics]\nh_dry = 1e-3\n[run]\nt_end = 2.0\n"
    )
}

/// The avaKot release of host/scenes/avakot.toml (1 m over 29 x 31 cells below the ridge).
const AVAKOT_RELEASE: &str = "shape = \"box\"\nx_min = 177764.3\nx_max = 177906.8\n\
                              y_min = 376563.9\ny_max = 376716.4\ndepth = 1.0";
/// A crop around it (60 x 60 cells of 5 m).
const AVAKOT_BBOX: [f64; 4] = [177700.0, 376500.0, 178000.0, 376800.0];
/// Around the Ryggfonn release raster's cells (409875-410085 m E, 6870412-6870592 m N).
const RYGGFONN_BBOX: [f64; 4] = [409850.0, 6870380.0, 410120.0, 6870620.0];

fn toml_path(p: &Path) -> String {
    format!("{:?}", p.display().to_string())
}

fn bbox(b: [f64; 4]) -> String {
    format!("bbox = [{:?}, {:?}, {:?}, {:?}]", b[0], b[1], b[2], b[3])
}

#[test]
fn every_output_of_each_shipped_dem_opens_in_gdal_with_its_crs_and_geotransform() {
    let s = Scratch::new("outputs");
    let (kot_asc, kot_tif) = (
        data("avaframe_avaKot_dem/avaKot.asc"),
        data("avaframe_avaKot_dem/avaKot.tif"),
    );
    let (rygg, rygg_prj, rygg_release) = (
        data("ngi_ryggfonn_2021-04-11/dhm.asc"),
        data("ngi_ryggfonn_2021-04-11/RA20210411_01.prj"),
        data("ngi_ryggfonn_2021-04-11/Ryggfonn_2021-04-11_05m_1.0m_h0.asc"),
    );
    let wall = "nodata = \"wall\"";
    let runs = [
        // avaKot.asc with its .prj beside it.
        (
            "kot-asc",
            scene(
                &format!(
                    "path = {}\n{}\n{wall}",
                    toml_path(&kot_asc),
                    bbox(AVAKOT_BBOX)
                ),
                AVAKOT_RELEASE,
            ),
            &kot_asc,
            None,
            None,
            "asc",
            Some(31287),
        ),
        // The same DEM as a GeoTIFF: GeoTIFF outputs, the same numbers.
        (
            "kot-tif",
            scene(
                &format!(
                    "path = {}\n{}\n{wall}",
                    toml_path(&kot_tif),
                    bbox(AVAKOT_BBOX)
                ),
                AVAKOT_RELEASE,
            ),
            &kot_tif,
            None,
            None,
            "tif",
            Some(31287),
        ),
        // The GeoTIFF resampled to 10 m cells: a geotransform of its own.
        (
            "kot-tif-10m",
            scene(
                &format!(
                    "path = {}\n{}\ncellsize = 10.0\n{wall}",
                    toml_path(&kot_tif),
                    bbox(AVAKOT_BBOX)
                ),
                AVAKOT_RELEASE,
            ),
            &kot_tif,
            None,
            Some(10.0),
            "tif",
            Some(31287),
        ),
        // Ryggfonn: the DEM's CRS given by the scene's prj, a release raster cropped alike.
        (
            "rygg-asc",
            scene(
                &format!(
                    "path = {}\nprj = {}\n{}",
                    toml_path(&rygg),
                    toml_path(&rygg_prj),
                    bbox(RYGGFONN_BBOX)
                ),
                &format!("shape = \"raster\"\npath = {}", toml_path(&rygg_release)),
            ),
            &rygg,
            Some(&rygg_prj),
            None,
            "asc",
            None,
        ),
    ];
    // The Ryggfonn release raster as a GeoTIFF (GDAL's copy), for a run that must be the one with
    // the ESRI ASCII release bit for bit.
    let rygg_release_tif = s.file("release.tif");
    gdal_check(
        &s,
        "plane",
        &serde_json::json!({ "files": [], "copies": [{ "src": rygg_release, "dst": rygg_release_tif }] }),
    );
    let rygg_tif_run = talus_run(
        &s,
        &scene(
            &format!(
                "path = {}\nprj = {}\n{}",
                toml_path(&rygg),
                toml_path(&rygg_prj),
                bbox(RYGGFONN_BBOX)
            ),
            &format!(
                "shape = \"raster\"\npath = {}",
                toml_path(&rygg_release_tif)
            ),
        ),
        "rygg-tif-release",
    );
    for (out, text, dem, prj, cellsize, format, epsg) in &runs {
        let dir = talus_run(&s, text, out);
        let b = if out.starts_with("rygg") {
            RYGGFONN_BBOX
        } else {
            AVAKOT_BBOX
        };
        let mut spec = serde_json::json!({
            "out": dir,
            "dem": dem,
            "prj": prj,
            "bbox": b,
            "cellsize": cellsize,
            "format": format,
            "h_dry": 1e-3,
            "epsg": epsg,
        });
        if *out == "kot-tif" {
            spec["same_as"] = serde_json::json!(s.file("kot-asc"));
            spec["same_as_format"] = "asc".into();
        }
        gdal_check(&s, "check", &spec);
    }
    // A release raster read from a GeoTIFF places what the ESRI ASCII one does: the same run.
    for name in ["peak_depth.asc", "final_depth.asc", "final.csv"] {
        let read = |dir: &Path| std::fs::read(dir.join(name)).expect("an output");
        assert!(
            read(&rygg_tif_run) == read(&s.file("rygg-asc")),
            "{name} differs with the release as a GeoTIFF"
        );
    }
    // Talus reads the GeoTIFF DEM to the numbers and georeference of the ESRI ASCII one.
    let asc = Raster::read(&kot_asc).expect("avaKot.asc");
    let (tif, keys) = geotiff::read(&kot_tif).expect("avaKot.tif");
    assert_eq!((tif.ncols, tif.nrows), (asc.ncols, asc.nrows));
    assert_eq!(
        (tif.georef.xll, tif.georef.cellsize),
        (asc.georef.xll, asc.georef.cellsize)
    );
    assert!(
        (tif.georef.yll - asc.georef.yll).abs() < 1e-9,
        "{} {}",
        tif.georef.yll,
        asc.georef.yll
    );
    assert!(
        tif.data
            .iter()
            .zip(&asc.data)
            .all(|(a, b)| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()))
    );
    // Its GeoKeys name EPSG 31287 (ProjectedCSTypeGeoKey, 3072).
    assert!(
        keys.directory[4..]
            .chunks(4)
            .any(|k| k == [3072, 0, 1, 31287]),
        "{:?}",
        keys.directory
    );
    // The outputs carry those keys verbatim.
    let (_, out_keys) = geotiff::read(&s.file("kot-tif/peak_depth.tif")).expect("peak_depth.tif");
    assert_eq!(out_keys, keys);
}

/// The planes of `gdal_check.py plane`: z = z0 + a (x − x0) + b (y − y_ll) at pixel centres, all
/// values exact binary fractions, so every reader and every order of operations gets them exactly.
struct Plane {
    name: &'static str,
    dtype: &'static str,
    compress: &'static str,
    tiled: bool,
    point: bool,
    cols: usize,
    rows: usize,
    dx: f64,
    dy: f64,
    z0: f64,
    a: f64,
    b: f64,
    nodata: f64,
}

const X0: f64 = 409_000.0;
const Y_TOP: f64 = 6_871_000.0;
/// (row from the north, column) of the NODATA pixels.
const HOLES: [(usize, usize); 3] = [(0, 0), (4, 7), (11, 3)];

impl Plane {
    fn z(&self, i: usize, j: usize) -> f64 {
        let x = X0 + (i as f64 + 0.5) * self.dx;
        let y_ll = Y_TOP - self.rows as f64 * self.dy;
        let y = y_ll + (j as f64 + 0.5) * self.dy;
        self.z0 + self.a * (x - X0) + self.b * (y - y_ll)
    }
}

const PLANES: [Plane; 3] = [
    Plane {
        name: "plane-f64.tif",
        dtype: "float64",
        compress: "deflate",
        tiled: true,
        point: false,
        cols: 40,
        rows: 30,
        dx: 2.0,
        dy: 3.0,
        z0: 500.0,
        a: -0.25,
        b: 0.125,
        nodata: -9999.0,
    },
    Plane {
        name: "plane-f32.tif",
        dtype: "float32",
        compress: "lzw",
        tiled: false,
        point: true,
        cols: 24,
        rows: 18,
        dx: 2.5,
        dy: 2.5,
        z0: 1200.0,
        a: 0.5,
        b: -0.75,
        nodata: -3.0e38,
    },
    Plane {
        name: "plane-i16.tif",
        dtype: "int16",
        compress: "none",
        tiled: true,
        point: false,
        cols: 20,
        rows: 17,
        dx: 2.0,
        dy: 3.0,
        z0: 100.0,
        a: 1.0,
        b: 2.0,
        nodata: -32768.0,
    },
];

#[test]
fn geotiffs_written_by_gdal_are_read_to_the_exact_values_and_georeference() {
    let s = Scratch::new("planes");
    let files: Vec<serde_json::Value> = PLANES
        .iter()
        .map(|p| {
            serde_json::json!({
                "path": s.file(p.name), "dtype": p.dtype, "compress": p.compress,
                "tiled": p.tiled, "area_or_point": if p.point { "Point" } else { "Area" },
                "cols": p.cols, "rows": p.rows, "dx": p.dx, "dy": p.dy, "x0": X0,
                "y_top": Y_TOP, "z0": p.z0, "a": p.a, "b": p.b, "nodata": p.nodata,
                "holes": HOLES,
            })
        })
        .collect();
    gdal_check(&s, "plane", &serde_json::json!({ "files": files }));
    for p in &PLANES {
        let (r, keys) = geotiff::read(&s.file(p.name)).expect("read the plane");
        assert_eq!(keys.pixel_is_point(), p.point, "{}", p.name);
        assert_eq!((r.ncols, r.nrows), (p.cols, p.rows), "{}", p.name);
        assert_eq!(
            r.georef,
            Georef {
                xll: X0,
                yll: Y_TOP - p.rows as f64 * p.dy,
                cellsize: p.dx,
                dy: p.dy,
            },
            "{}",
            p.name
        );
        for j in 0..p.rows {
            for i in 0..p.cols {
                let v = r.data[j * p.cols + i];
                if HOLES.contains(&(p.rows - 1 - j, i)) {
                    assert!(v.is_nan(), "{} ({i}, {j}): {v} is not NODATA", p.name);
                } else {
                    assert_eq!(v, p.z(i, j), "{} ({i}, {j})", p.name);
                }
            }
        }
        // Raster::read takes the same path for .tif.
        assert_eq!(
            Raster::read(&s.file(p.name)).expect("Raster::read").georef,
            r.georef
        );
    }
    // The non-square 64-bit plane as a DEM: resampled to square 2 m cells (40 x 45), its holes
    // walls, the outputs GeoTIFFs with its CRS (EPSG 25832) and that grid.
    let dem = s.file(PLANES[0].name);
    let text = scene(
        &format!("path = {}\nnodata = \"wall\"", toml_path(&dem)),
        "shape = \"box\"\nx_min = 409020.0\nx_max = 409060.0\ny_min = 6870940.0\n\
         y_max = 6870980.0\ndepth = 1.0",
    );
    let dir = talus_run(&s, &text, "plane-run");
    gdal_check(
        &s,
        "check",
        &serde_json::json!({
            "out": dir, "dem": dem, "prj": null, "bbox": null, "cellsize": null,
            "format": "tif", "h_dry": 1e-3, "epsg": 25832,
        }),
    );
}

#[test]
fn a_geotiff_dem_with_a_prj_key_is_refused_by_name() {
    // A GeoTIFF carries its coordinate system; a .prj beside it would be a second, silent one.
    let text = scene(
        &format!(
            "path = {}\nprj = \"other.prj\"\n{}\nnodata = \"wall\"",
            toml_path(&data("avaframe_avaKot_dem/avaKot.tif")),
            bbox(AVAKOT_BBOX)
        ),
        AVAKOT_RELEASE,
    );
    let e = talus_host::scene::Scene::from_toml(&text, "t")
        .expect("parses")
        .build(Path::new("."))
        .err()
        .expect("refused");
    assert_eq!(e.code, 2);
    assert!(
        e.message.contains("prj = \"other.prj\"") && e.message.contains("GeoKeys"),
        "{}",
        e.message
    );
}
