//! Releases as practitioners give them: polygons from GeoJSON and ESRI shapefiles (several per
//! scene, each volume reported), thicknesses measured normal to the bed, AvaFrame's own release
//! area for the avaKot DEM, and the terrain's crop widened by a buffer.
//!
//! The truths: cell counts of rectangles whose edges lie between cell centres (exact), the
//! vertical depth of a slope-normal thickness on a plane, 1 / cos θ (closed form), volumes placed
//! to round-off, and the extent of a crop in whole cells (exact). Every test writes its files in a
//! directory of its own under the system's temporary directory, removed when the test ends.

use std::path::{Path, PathBuf};
use std::process::Command;
use talus_host::scene::{Built, Release, Scene, Terrain};

mod common;
use common::Scratch;

/// The shipped scenes' directory.
fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

/// AvaFrame's release shapefile for the avaKot DEM.
fn rel_kot() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/avaframe_avaKot_rel/relKot.shp")
}

/// A release read from its TOML table.
fn release(toml: &str) -> Release {
    toml::from_str(toml).expect("a release table")
}

/// A polygon release of the file `path` with the rest of its keys in `rest`.
fn polygon(path: &Path, rest: &str) -> Release {
    release(&format!(
        "shape = \"polygon\"\npath = {:?}\n{rest}",
        path.display().to_string()
    ))
}

/// A scene of water on `nx` × `ny` cells of `dx` × `dy` m from the origin, terrain `terrain`
/// (a TOML table body), no release yet.
fn analytic(nx: usize, ny: usize, dx: f64, dy: f64, terrain: &str) -> Scene {
    let text = format!(
        "name = \"releases\"\n[grid]\nnx = {nx}\nny = {ny}\ndx = {dx:?}\ndy = {dy:?}\n\
         [terrain]\n{terrain}\n[material]\nkind = \"water\"\n[run]\nt_end = 1.0\n"
    );
    Scene::from_toml(&text, "test").expect("the test scene")
}

fn build(sc: &Scene, base: &Path) -> Built {
    sc.build(base).expect("the scene builds")
}

/// The message of the error that building `sc` gives.
fn error(sc: &Scene, base: &Path) -> String {
    match sc.build(base) {
        Ok(_) => panic!("the scene was accepted"),
        Err(e) => e.to_string(),
    }
}

/// A ring of `(x, y)` corners of the rectangle [x0, x1] × [y0, y1], counter-clockwise and closed.
fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<(f64, f64)> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
}

/// A GeoJSON file at `path` of one polygon: `outer` with the holes `holes`.
fn write_geojson(path: &Path, outer: &[(f64, f64)], holes: &[Vec<(f64, f64)>]) {
    let ring = |r: &[(f64, f64)]| {
        let pts: Vec<String> = r.iter().map(|(x, y)| format!("[{x:?}, {y:?}]")).collect();
        format!("[{}]", pts.join(", "))
    };
    let rings: Vec<String> = std::iter::once(ring(outer))
        .chain(holes.iter().map(|h| ring(h)))
        .collect();
    let text = format!(
        r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "properties": {{}},
        "geometry": {{"type": "Polygon", "coordinates": [{}]}}}}]}}"#,
        rings.join(", ")
    );
    std::fs::write(path, text).expect("write the GeoJSON file");
}

/// A polygon: its outer ring and its holes, rings of (x, y) corners (m).
type Rings = (Vec<(f64, f64)>, Vec<Vec<(f64, f64)>>);

/// A shapefile at `path` (.shp, .shx, .dbf) of one polygon per entry of `polygons`: an outer
/// ring with its holes, in whatever orientation (the crate orders them as the format wants).
fn write_shapefile(path: &Path, polygons: &[Rings]) {
    use shapefile::dbase::{FieldName, FieldValue, Record, TableWriterBuilder};
    use shapefile::{Point, Polygon, PolygonRing};
    let name = FieldName::try_from("name").expect("a field name");
    let table = TableWriterBuilder::new().add_character_field(name, 16);
    let mut w = shapefile::Writer::from_path(path, table).expect("create the shapefile");
    let points = |r: &[(f64, f64)]| r.iter().map(|&(x, y)| Point::new(x, y)).collect();
    for (k, (outer, holes)) in polygons.iter().enumerate() {
        let mut rings = vec![PolygonRing::Outer(points(outer))];
        rings.extend(holes.iter().map(|h| PolygonRing::Inner(points(h))));
        let mut record = Record::default();
        record.insert(
            "name".to_string(),
            FieldValue::Character(Some(format!("p{k}"))),
        );
        w.write_shape_and_record(&Polygon::with_rings(rings), &record)
            .expect("write a polygon");
    }
}

/// The cells (i, j) of a `nx` × `ny` grid holding mass.
fn wet(b: &Built) -> Vec<(usize, usize)> {
    let nx = b.grid.size().0;
    let cells = b.grid.cells();
    (0..cells.len())
        .filter(|&k| cells[k].h > 0.0)
        .map(|k| (k % nx, k / nx))
        .collect()
}

#[test]
fn a_shapefile_and_a_geojson_of_one_polygon_with_a_hole_fill_the_same_exact_cells() {
    // On cells of 1 m from the origin, centres at (i + ½, j + ½): the rectangle [5, 25] × [3, 13]
    // holds the centres of columns 5..25 and rows 3..13 (200 cells); its hole [10, 15] × [6, 9]
    // those of columns 10..15, rows 6..9 (15 cells): 185 cells, known without the code.
    let s = Scratch::new("same-cells");
    let outer = rectangle(5.0, 3.0, 25.0, 13.0);
    let hole = rectangle(10.0, 6.0, 15.0, 9.0);
    write_geojson(&s.file("a.geojson"), &outer, std::slice::from_ref(&hole));
    write_shapefile(&s.file("a.shp"), &[(outer.clone(), vec![hole.clone()])]);
    let expected: Vec<(usize, usize)> = (3..13)
        .flat_map(|j| (5..25).map(move |i| (i, j)))
        .filter(|&(i, j)| !((10..15).contains(&i) && (6..9).contains(&j)))
        .collect();
    assert_eq!(expected.len(), 185);
    let mut sc = analytic(40, 30, 1.0, 1.0, "kind = \"flat\"");
    let mut placed = Vec::new();
    for file in ["a.geojson", "a.shp"] {
        sc.releases = vec![polygon(&s.file(file), "depth = 2.0\n")];
        let b = build(&sc, &s.0);
        assert_eq!(wet(&b), expected, "{file}");
        assert!(b.grid.cells().iter().all(|c| c.h == 0.0 || c.h == 2.0));
        assert_eq!(b.release_volumes, vec![2.0 * 185.0]);
        placed.push(b.grid.cells().iter().map(|c| c.h).collect::<Vec<f64>>());
    }
    assert_eq!(
        placed[0], placed[1],
        "the two formats place different depths"
    );
}

#[test]
fn two_polygon_releases_a_geojson_and_a_shapefile_each_report_their_volume() {
    // On cells of 2 m × 1.5 m: [4, 20] × [3, 12] holds columns 2..10, rows 2..8 (48 cells, by
    // volume 100 m³); the shapefile's two rectangles [30, 38] × [0, 6] (columns 15..19, rows
    // 0..4: 16 cells) and [30, 38] × [15, 21] (rows 10..14: 16 cells) at depth 0.5 m: 0.5 × 32 ×
    // 3 m² = 48 m³.
    let s = Scratch::new("two");
    write_geojson(&s.file("a.geojson"), &rectangle(4.0, 3.0, 20.0, 12.0), &[]);
    write_shapefile(
        &s.file("b.shp"),
        &[
            (rectangle(30.0, 0.0, 38.0, 6.0), vec![]),
            (rectangle(30.0, 15.0, 38.0, 21.0), vec![]),
        ],
    );
    let mut sc = analytic(25, 16, 2.0, 1.5, "kind = \"flat\"");
    sc.releases = vec![
        polygon(&s.file("a.geojson"), "volume = 100.0\n"),
        polygon(&s.file("b.shp"), "depth = 0.5\n"),
    ];
    let b = build(&sc, &s.0);
    let [va, vb] = b.release_volumes[..] else {
        panic!("{:?}", b.release_volumes);
    };
    assert!((va - 100.0).abs() < 1e-12 * 100.0, "{va}");
    assert!((vb - 48.0).abs() < 1e-12 * 48.0, "{vb}");
    let cells = wet(&b);
    assert_eq!(cells.len(), 48 + 32);
    let h = |i: usize, j: usize| b.grid.cells()[j * 25 + i].h;
    assert!((h(2, 2) - 100.0 / (48.0 * 3.0)).abs() < 1e-15);
    assert_eq!(
        (h(15, 0), h(18, 13), h(19, 13), h(15, 5)),
        (0.5, 0.5, 0.0, 0.0)
    );
    assert!((b.grid.volume() - 148.0).abs() < 1e-12 * 148.0);

    // And through `talus run`: summary.json's mass_initial is the volume placed, and
    // release_volumes lists each.
    let scene = s.file("two.toml");
    std::fs::write(&scene, sc.to_toml()).expect("write the scene");
    let out = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["run", "two.toml", "--out", "out", "--quiet"])
        .current_dir(&s.0)
        .output()
        .expect("talus runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(s.file("out/summary.json")).expect("summary.json");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("summary.json is JSON");
    let initial = summary["mass_initial"].as_f64().expect("mass_initial");
    assert!((initial - 148.0).abs() < 1e-12 * 148.0, "{initial}");
    let volumes: Vec<f64> = summary["release_volumes"]
        .as_array()
        .expect("release_volumes")
        .iter()
        .map(|v| v.as_f64().expect("a volume"))
        .collect();
    assert_eq!(volumes, vec![va, vb]);
}

#[test]
fn a_slope_normal_thickness_on_a_plane_is_placed_as_its_vertical_depth() {
    // A plane falling 30° along x and 20° along y: cos θ = (1 + tan² 30° + tan² 20°)^-½, on
    // every cell including the grid's edges (one-sided differences are exact on a plane).
    let plane = "kind = \"plane\"\nelevation = 500.0\nslope_x_deg = 30.0\nslope_y_deg = 20.0";
    let (t30, t20) = (30f64.to_radians().tan(), 20f64.to_radians().tan());
    let sec = (1.0 + t30 * t30 + t20 * t20).sqrt();
    let mut sc = analytic(12, 9, 2.0, 1.5, plane);
    sc.releases = vec![release(
        "shape = \"box\"\nx_min = 0.0\nx_max = 24.0\ndepth = 1.0\nthickness = \"slope-normal\"\n",
    )];
    let b = build(&sc, Path::new("."));
    for c in b.grid.cells() {
        assert!((c.h - sec).abs() < 1e-13, "{} against {sec}", c.h);
    }
    // Along x alone: 1 / cos 30°.
    let mut sc = analytic(
        12,
        9,
        2.0,
        1.5,
        "kind = \"plane\"\nelevation = 500.0\nslope_x_deg = 30.0",
    );
    sc.releases = vec![release(
        "shape = \"box\"\nx_min = 0.0\nx_max = 24.0\ndepth = 1.0\nthickness = \"slope-normal\"\n\
         u = 2.0\n",
    )];
    let b = build(&sc, Path::new("."));
    let want = 1.0 / 30f64.to_radians().cos();
    for c in b.grid.cells() {
        assert!((c.h - want).abs() < 1e-13, "{} against {want}", c.h);
        assert!((c.hu - 2.0 * want).abs() < 1e-13);
    }
    // Vertical, the default: as given.
    sc.releases = vec![release(
        "shape = \"box\"\nx_min = 0.0\nx_max = 24.0\ndepth = 1.0\n",
    )];
    assert!(
        build(&sc, Path::new("."))
            .grid
            .cells()
            .iter()
            .all(|c| c.h == 1.0)
    );
}

#[test]
fn a_polygon_by_volume_with_slope_normal_thickness_places_it_on_a_plane() {
    // [4, 20] × [3, 12] on cells of 2 m × 1.5 m is 48 cells; on the 30° plane the uniform
    // slope-normal thickness that places 100 m³ is d = 100 cos 30° / (48 × 3 m²), the vertical
    // depth d / cos 30° = 100 / 144 m.
    let s = Scratch::new("plane-volume");
    write_shapefile(
        &s.file("a.shp"),
        &[(rectangle(4.0, 3.0, 20.0, 12.0), vec![])],
    );
    let mut sc = analytic(
        25,
        16,
        2.0,
        1.5,
        "kind = \"plane\"\nelevation = 500.0\nslope_x_deg = 30.0",
    );
    sc.releases = vec![polygon(
        &s.file("a.shp"),
        "volume = 100.0\nthickness = \"slope-normal\"\n",
    )];
    let b = build(&sc, &s.0);
    assert_eq!(wet(&b).len(), 48);
    assert!((b.release_volumes[0] - 100.0).abs() < 1e-12 * 100.0);
    for c in b.grid.cells().iter().filter(|c| c.h > 0.0) {
        assert!((c.h - 100.0 / 144.0).abs() < 1e-14, "{}", c.h);
    }
    // By depth: 1 m normal to the bed is 1 / cos 30° m of vertical depth on each of the 48.
    sc.releases = vec![polygon(
        &s.file("a.shp"),
        "depth = 1.0\nthickness = \"slope-normal\"\n",
    )];
    let b = build(&sc, &s.0);
    let want = 48.0 * 3.0 / 30f64.to_radians().cos();
    assert!((b.release_volumes[0] - want).abs() < 1e-12 * want);
}

#[test]
fn next_to_a_wall_the_slope_is_taken_one_sided_from_the_fluid_cells() {
    // A DEM plane falling 30° along x (cells of 2 m) with a NODATA hole made a wall: the wall's
    // bed is raised to the DEM's highest elevation, so a difference across it would be wrong;
    // its neighbours get 1 / cos 30° exactly as everywhere else.
    let s = Scratch::new("wall");
    let (nx, ny, c) = (10usize, 6usize, 2.0f64);
    let t = 30f64.to_radians().tan();
    let mut rows = Vec::new();
    for r in 0..ny {
        let j = ny - 1 - r;
        let row: Vec<String> = (0..nx)
            .map(|i| {
                if (i, j) == (4, 3) || (i, j) == (9, 2) {
                    "-9999".to_string()
                } else {
                    format!("{:?}", 100.0 - t * (i as f64 + 0.5) * c)
                }
            })
            .collect();
        rows.push(row.join(" "));
    }
    let text = format!(
        "ncols {nx}\nnrows {ny}\nxllcorner 0\nyllcorner 0\ncellsize {c}\nNODATA_value -9999\n{}\n",
        rows.join("\n")
    );
    std::fs::write(s.file("plane.asc"), text).expect("write the DEM");
    let mut sc = analytic(
        1,
        1,
        1.0,
        1.0,
        "kind = \"dem\"\npath = \"plane.asc\"\nnodata = \"wall\"",
    );
    sc.releases = vec![release(
        "shape = \"box\"\nx_min = 0.0\nx_max = 20.0\ndepth = 1.0\nthickness = \"slope-normal\"\n",
    )];
    let b = build(&sc, &s.0);
    let want = 1.0 / 30f64.to_radians().cos();
    for (k, cell) in b.grid.cells().iter().enumerate() {
        if b.solid[k] {
            continue;
        }
        assert!((cell.h - want).abs() < 1e-12, "cell {k}: {}", cell.h);
    }
    assert_eq!(b.solid.iter().filter(|s| **s).count(), 2);
}

/// 1 / cos θ = (1 + z_x² + z_y²)^½ of cell (i, j) of `b` from the bed's central differences, or
/// `None` at the grid's edge or beside a wall.
fn secant(b: &Built, i: usize, j: usize) -> Option<f64> {
    let (nx, ny) = b.grid.size();
    if i == 0 || j == 0 || i + 1 == nx || j + 1 == ny {
        return None;
    }
    let k = j * nx + i;
    if [k - 1, k + 1, k - nx, k + nx].iter().any(|&n| b.solid[n]) {
        return None;
    }
    let zb = b.grid.bed();
    let zx = (zb[k + 1] - zb[k - 1]) / (2.0 * b.georef.cellsize);
    let zy = (zb[k + nx] - zb[k - nx]) / (2.0 * b.dy);
    Some((1.0 + zx * zx + zy * zy).sqrt())
}

#[test]
fn a_release_raster_read_as_slope_normal_is_each_depth_over_cos_theta() {
    // Ryggfonn's release raster, read vertical and then slope-normal: cell by cell the second is
    // the first times 1 / cos θ of the bed (worked here from the bed).
    let dir = scenes();
    let mut sc = Scene::read(&dir.join("ryggfonn-2021.toml")).expect("ryggfonn-2021.toml");
    let vertical = build(&sc, &dir);
    let Release::Raster { thickness, .. } = &mut sc.releases[0] else {
        panic!("ryggfonn-2021.toml's release is a raster");
    };
    *thickness = talus_host::scene::release::Thickness::SlopeNormal;
    let normal = build(&sc, &dir);
    let (nx, ny) = vertical.grid.size();
    let mut checked = 0;
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let (hv, hn) = (vertical.grid.cells()[k].h, normal.grid.cells()[k].h);
            match secant(&vertical, i, j) {
                Some(f) => {
                    assert!((hn - hv * f).abs() <= 1e-12 * hn.max(1.0), "{hv} {hn} {f}");
                    checked += usize::from(hv > 0.0);
                }
                None => assert_eq!(hn > 0.0, hv > 0.0),
            }
        }
    }
    assert!(checked > 100, "{checked}");
    assert!(normal.release_volumes[0] > vertical.release_volumes[0]);
}

#[test]
fn a_scaled_release_raster_is_each_depth_times_the_scale() {
    // Ryggfonn's release raster at scale 2.5: cell by cell 2.5 times the depth, and the volume
    // 2.5 times; a scale outside (0, 100] is refused naming the key.
    let dir = scenes();
    let mut sc = Scene::read(&dir.join("ryggfonn-2021.toml")).expect("ryggfonn-2021.toml");
    let once = build(&sc, &dir);
    let Release::Raster { scale, .. } = &mut sc.releases[0] else {
        panic!("ryggfonn-2021.toml's release is a raster");
    };
    *scale = 2.5;
    let scaled = build(&sc, &dir);
    let mut wet = 0;
    for (a, b) in once.grid.cells().iter().zip(scaled.grid.cells()) {
        assert!(
            (b.h - 2.5 * a.h).abs() <= 4.0 * f64::EPSILON * b.h,
            "{} {}",
            a.h,
            b.h
        );
        wet += usize::from(a.h > 0.0);
    }
    assert!(wet > 100, "{wet}");
    let ratio = scaled.release_volumes[0] / once.release_volumes[0];
    assert!((ratio - 2.5).abs() < 1e-12, "{ratio}");
    for bad in [0.0, -1.0, 101.0, f64::NAN] {
        let Release::Raster { scale, .. } = &mut sc.releases[0] else {
            unreachable!()
        };
        *scale = bad;
        let e = error(&sc, &dir);
        assert!(e.contains("scale") && e.contains("0 < scale <= 100"), "{e}");
    }
}

#[test]
fn avaframes_kot_release_is_placed_slope_normal_on_the_avakot_dem() {
    // AvaFrame's relKot polygon on the 5 m avaKot grid of avakot.toml. By depth, 1 m normal to
    // the bed: each cell with no wall beside it gets the vertical depth (1 + z_x² + z_y²)^½, z_x
    // and z_y the bed's central differences (worked here from the bed); the volume (21,681 m³)
    // is within 0.5 % of the 21,640 m³ of AvaFrame's benchmark of the same release (its initial
    // mass 4,328,073.73 kg at 200 kg/m³, on its own 5 m mesh), where a vertical 1 m would give
    // 15,236 m³. By volume, 30 000 m³ placed to 1e-9.
    let dir = scenes();
    let mut sc = Scene::read(&dir.join("avakot.toml")).expect("avakot.toml");
    sc.releases = vec![polygon(
        &rel_kot(),
        "depth = 1.0\nthickness = \"slope-normal\"\n",
    )];
    let b = build(&sc, &dir);
    let (dx, dy) = (b.georef.cellsize, b.dy);
    let cells = b.grid.cells();
    let mut inner = 0;
    for (i, j) in wet(&b) {
        let Some(want) = secant(&b, i, j) else {
            continue;
        };
        let h = cells[j * b.grid.size().0 + i].h;
        assert!((h - want).abs() < 1e-12 * want, "{h} {want}");
        assert!(want > 1.0);
        inner += 1;
    }
    let v = b.release_volumes[0];
    let vertical = wet(&b).len() as f64 * dx * dy;
    eprintln!(
        "relKot: {} cells, {inner} checked, {v:.1} m^3 slope-normal, {vertical:.1} m^3 vertical",
        wet(&b).len()
    );
    assert!(inner > 500, "{inner}");
    assert!((v - 21_640.4).abs() < 0.005 * 21_640.4, "{v}");
    sc.releases = vec![polygon(
        &rel_kot(),
        "volume = 30000.0\nthickness = \"slope-normal\"\n",
    )];
    let b = build(&sc, &dir);
    let placed = b.grid.volume();
    assert!((placed - 3e4).abs() < 1e-9 * 3e4, "{placed}");
    assert!((b.release_volumes[0] - 3e4).abs() < 1e-9 * 3e4);
}

#[test]
fn the_shipped_avakot_release_scene_builds_with_avaframes_polygon() {
    let dir = scenes();
    let sc = Scene::read(&dir.join("avakot-release.toml")).expect("avakot-release.toml");
    let b = build(&sc, &dir);
    // bbox [177600, 376600, 178550, 378000] widened by 100 m, on the DEM's cells of
    // 4.997688906601 m from (176973.4379983592, 376237.836376163): columns 105..336, rows
    // 52..373 (231 × 321 cells of 5 m), resampled to 10 m: 115 × 160.
    assert_eq!(b.grid.size(), (115, 160));
    assert_eq!(b.georef.cellsize, 10.0);
    assert_eq!(b.release_volumes.len(), 1);
    assert!((b.release_volumes[0] - b.grid.volume()).abs() < 1e-9 * b.grid.volume());
}

/// The avaKot scene with `bbox` and `buffer` in place of its crop.
fn avakot_boxed(bbox: Option<[f64; 4]>, buffer: Option<f64>) -> Scene {
    let mut sc = Scene::read(&scenes().join("avakot.toml")).expect("avakot.toml");
    if let Terrain::Dem {
        crop,
        bbox: b,
        buffer: w,
        ..
    } = &mut sc.terrain
    {
        (*crop, *b, *w) = (None, bbox, buffer);
    }
    sc.probes.clear();
    sc
}

#[test]
fn a_buffer_widens_the_bounding_box_by_whole_cells_on_every_side() {
    // DEM cells of c = 4.997688906601 m from (xll, yll). The box spans columns 100.2..200.7 and
    // rows 50.3..300.1 (in cells); a buffer of 3.5 c makes that 96.7..204.2 and 46.8..303.6,
    // whole cells 96..205 and 46..304: 109 × 258 cells from (xll + 96 c, yll + 46 c).
    let (xll, yll, c) = (176973.4379983592, 376237.83637616294, 4.997688906601);
    let bbox = [
        xll + 100.2 * c,
        yll + 50.3 * c,
        xll + 200.7 * c,
        yll + 300.1 * c,
    ];
    let dir = scenes();
    let b = build(&avakot_boxed(Some(bbox), Some(3.5 * c)), &dir);
    assert_eq!(b.grid.size(), (109, 258));
    assert!((b.georef.xll - (xll + 96.0 * c)).abs() < 1e-6);
    assert!((b.georef.yll - (yll + 46.0 * c)).abs() < 1e-6);
    // No buffer: 100..201 and 50..301.
    let b = build(&avakot_boxed(Some(bbox), None), &dir);
    assert_eq!(b.grid.size(), (101, 251));
    // A buffer past the DEM's edges is clamped to them: the whole DEM, 439 × 517.
    let b = build(&avakot_boxed(Some(bbox), Some(1e5)), &dir);
    assert_eq!(b.grid.size(), (439, 517));
    assert_eq!((b.georef.xll, b.georef.yll), (xll, yll));
}

#[test]
fn a_bad_buffer_is_one_error_naming_the_key_the_value_and_the_range() {
    let dir = scenes();
    let bbox = Some([177700.0, 376600.0, 178000.0, 376900.0]);
    for w in [-5.0, f64::NAN, f64::INFINITY] {
        let msg = error(&avakot_boxed(bbox, Some(w)), &dir);
        assert!(
            msg.contains("buffer") && msg.contains(">= 0") && !msg.contains('\n'),
            "{msg}"
        );
    }
    assert!(error(&avakot_boxed(bbox, Some(-5.0)), &dir).contains("-5"));
    let msg = error(&avakot_boxed(None, Some(50.0)), &dir);
    assert!(msg.contains("buffer = 50") && msg.contains("bbox"), "{msg}");
}

#[test]
fn a_bad_polygon_file_is_one_error_naming_the_file_and_the_key() {
    let s = Scratch::new("bad");
    let mut sc = analytic(20, 10, 1.0, 1.0, "kind = \"flat\"");
    let check = |sc: &mut Scene, file: &Path, says: &str| {
        sc.releases = vec![polygon(file, "depth = 1.0\n")];
        let msg = error(sc, &s.0);
        assert!(
            msg.contains("release path")
                && msg.contains(&file.display().to_string())
                && msg.contains(says)
                && !msg.contains('\n')
                && !msg.contains("  "),
            "{msg}"
        );
    };
    // Missing .shx, then missing .dbf.
    let shp = s.file("a.shp");
    write_shapefile(&shp, &[(rectangle(2.0, 2.0, 6.0, 6.0), vec![])]);
    sc.releases = vec![polygon(&shp, "depth = 1.0\n")];
    assert_eq!(wet(&build(&sc, &s.0)).len(), 16, "the whole shapefile");
    std::fs::rename(s.file("a.shx"), s.file("a.shx.away")).expect("move the index away");
    check(&mut sc, &shp, "a.shx is missing");
    std::fs::rename(s.file("a.shx.away"), s.file("a.shx")).expect("put the index back");
    std::fs::remove_file(s.file("a.dbf")).expect("remove the table");
    check(&mut sc, &shp, "a.dbf is missing");
    // An empty shapefile.
    let empty = s.file("empty.shp");
    write_shapefile(&empty, &[]);
    check(&mut sc, &empty, "no polygon in it");
    // A shapefile of lines.
    let lines = s.file("lines.shp");
    {
        use shapefile::dbase::{FieldName, FieldValue, Record, TableWriterBuilder};
        let name = FieldName::try_from("name").expect("a field name");
        let table = TableWriterBuilder::new().add_character_field(name, 16);
        let mut w = shapefile::Writer::from_path(&lines, table).expect("create the shapefile");
        let line = shapefile::Polyline::new(vec![
            shapefile::Point::new(1.0, 1.0),
            shapefile::Point::new(5.0, 5.0),
        ]);
        let mut record = Record::default();
        record.insert("name".to_string(), FieldValue::Character(None));
        w.write_shape_and_record(&line, &record)
            .expect("write a line");
    }
    check(&mut sc, &lines, "Polyline");
    // A polygon off the grid (the grid spans x 0..20, y 0..10).
    let off = s.file("off.geojson");
    write_geojson(&off, &rectangle(30.0, 2.0, 40.0, 6.0), &[]);
    check(&mut sc, &off, "no fluid cell");
    // One that lies between cell centres: [2.6, 3.4] × [2.6, 3.4] holds none.
    let thin = s.file("thin.shp");
    write_shapefile(&thin, &[(rectangle(2.6, 2.6, 3.4, 3.4), vec![])]);
    check(&mut sc, &thin, "no fluid cell");
    // No such file.
    check(&mut sc, &s.file("none.shp"), "no such file");
    check(&mut sc, &s.file("none.geojson"), "no such file");
    // A file of another kind.
    let other = s.file("a.kml");
    std::fs::write(&other, "<kml/>").expect("write the file");
    check(&mut sc, &other, ".geojson");
}
