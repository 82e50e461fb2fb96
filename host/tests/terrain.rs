//! Terrain preparation in the scene: a crop given as a bounding box in the DEM's coordinates,
//! and resampling to a cell size, on the shipped avaKot DEM.
#![allow(clippy::unwrap_used)]

use std::path::Path;
use talus_host::scene::{Scene, Terrain};

fn avakot() -> (Scene, std::path::PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    (Scene::read(&dir.join("avakot.toml")).unwrap(), dir)
}

fn set(sc: &mut Scene, crop: Option<[usize; 4]>, bbox: Option<[f64; 4]>, cellsize: Option<f64>) {
    if let Terrain::Dem {
        crop: c,
        bbox: b,
        cellsize: s,
        ..
    } = &mut sc.terrain
    {
        (*c, *b, *s) = (crop, bbox, cellsize);
    }
}

#[test]
fn a_bounding_box_crops_as_the_indices_do() {
    let (mut by_index, dir) = avakot();
    let (mut by_box, _) = avakot();
    // The scene's crop, columns 0..360 and rows 30..480 of cells 4.997688906601 m from the
    // corner (176973.4379983592, 376237.8363761630): the same box in metres, inside its cells.
    let (xll, yll, c) = (176973.4379983592, 376237.836376163, 4.997688906601);
    set(&mut by_index, Some([0, 360, 30, 480]), None, None);
    set(
        &mut by_box,
        None,
        Some([
            xll + 0.2 * c,
            yll + 30.1 * c,
            xll + 359.9 * c,
            yll + 479.5 * c,
        ]),
        None,
    );
    let (a, b) = (by_index.build(&dir).unwrap(), by_box.build(&dir).unwrap());
    assert_eq!(a.grid.size(), b.grid.size());
    assert_eq!(a.georef, b.georef);
    assert_eq!(a.grid.bed(), b.grid.bed());
    assert_eq!(a.grid.volume(), b.grid.volume());
    set(
        &mut by_box,
        Some([0, 360, 30, 480]),
        Some([0.0, 0.0, 1.0, 1.0]),
        None,
    );
    assert!(by_box.build(&dir).is_err(), "crop and bbox together");
}

#[test]
fn a_cell_size_resamples_the_dem_and_its_release() {
    // avaKot at 10 m instead of 5 m: half the cells each way, the same corner, the bed within
    // the DEM's range, and the release box (a shape, placed on the new cells) about as large.
    let (mut sc, dir) = avakot();
    let fine = sc.build(&dir).unwrap();
    set(&mut sc, Some([0, 360, 30, 480]), None, Some(10.0));
    let coarse = sc.build(&dir).unwrap();
    assert_eq!(coarse.grid.size(), (179, 224));
    assert_eq!(coarse.georef.cellsize, 10.0);
    assert_eq!(
        (coarse.georef.xll, coarse.georef.yll),
        (fine.georef.xll, fine.georef.yll)
    );
    let range = |b: &[f64]| {
        b.iter()
            .zip(fine.solid.iter().chain(std::iter::repeat(&false)))
            .filter(|(z, _)| z.is_finite())
            .fold((f64::MAX, f64::MIN), |(lo, hi), (&z, _)| {
                (lo.min(z), hi.max(z))
            })
    };
    let ((lo, hi), (clo, chi)) = (range(fine.grid.bed()), range(coarse.grid.bed()));
    assert!(
        clo >= lo - 1e-9 && chi <= hi + 1e-9,
        "{clo}..{chi} outside {lo}..{hi}"
    );
    let (v0, v1) = (fine.grid.volume(), coarse.grid.volume());
    assert!((v1 - v0).abs() < 0.1 * v0, "{v0} -> {v1}");
    assert!(sc.build(&dir).is_ok());
    set(&mut sc, None, None, Some(-1.0));
    assert!(sc.build(&dir).is_err());
}

/// A GeoJSON file with one polygon (a pentagon around (x, y) of radius `r`), in a directory of
/// its own; returns its path.
fn pentagon(name: &str, x: f64, y: f64, r: f64) -> std::path::PathBuf {
    let ring: Vec<String> = (0..=5)
        .map(|k| {
            let a = std::f64::consts::TAU * (k % 5) as f64 / 5.0;
            format!("[{}, {}]", x + r * a.cos(), y + r * a.sin())
        })
        .collect();
    let text = format!(
        r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "properties": {{}},
        "geometry": {{"type": "Polygon", "coordinates": [[{}]]}}}}]}}"#,
        ring.join(", ")
    );
    let dir = std::env::temp_dir().join(format!("talus-polygon-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("release.geojson");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_polygon_release_by_volume_places_its_volume_on_each_shipped_dem() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for (scene, x, y) in [
        ("avakot.toml", 177835.5, 376640.2),
        ("ryggfonn-2021.toml", 409969.0, 6870496.0),
    ] {
        let mut sc = Scene::read(&dir.join(scene)).unwrap();
        let path = pentagon(scene, x, y, 80.0);
        let toml = format!(
            "shape = \"polygon\"\npath = {:?}\nvolume = 100000.0\n",
            path.display().to_string()
        );
        sc.releases = vec![toml::from_str(&toml).unwrap()];
        let built = sc.build(&dir).unwrap();
        let placed = built.grid.volume();
        let err = (placed - 1e5).abs() / 1e5;
        eprintln!("{scene}: {placed:.6} m^3 placed ({err:.1e}) over the pentagon");
        assert!(err < 1e-9, "{scene}: {placed}");
        assert_eq!(built.release_volumes.len(), 1);
        assert!((built.release_volumes[0] - 1e5).abs() < 1e-9 * 1e5);
        // The cells filled are those whose centre lies inside: the pentagon's area
        // (5/2 r² sin 72°) to within its perimeter's cells.
        let (dx, dy) = (built.georef.cellsize, built.dy);
        let cells = built.grid.cells().iter().filter(|c| c.h > 0.0).count() as f64;
        let area = 2.5 * 80.0f64.powi(2) * (72.0f64).to_radians().sin();
        assert!(
            (cells * dx * dy - area).abs() < 5.0 * 80.0 * 1.18 * dx,
            "{cells} cells"
        );
        // By depth instead: 2 m everywhere inside.
        let toml = format!(
            "shape = \"polygon\"\npath = {:?}\ndepth = 2.0\n",
            path.display().to_string()
        );
        sc.releases = vec![toml::from_str(&toml).unwrap()];
        let built = sc.build(&dir).unwrap();
        assert!((built.grid.volume() - 2.0 * cells * dx * dy).abs() < 1e-6);
        let both = format!("{toml}volume = 5.0\n");
        sc.releases = vec![toml::from_str(&both).unwrap()];
        assert!(sc.build(&dir).is_err(), "depth and volume together");
    }
}

#[test]
fn a_release_raster_off_the_terrains_grid_is_an_error_that_says_how() {
    // Ryggfonn's release raster is on the DEM's 5 m grid; the same numbers stated as 5.01 m
    // cells are not, and the error gives both grids.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let sc = Scene::read(&dir.join("ryggfonn-2021.toml")).unwrap();
    assert!(sc.build(&dir).is_ok());
    let src = dir.join("../data/ngi_ryggfonn_2021-04-11/Ryggfonn_2021-04-11_05m_1.0m_h0.asc");
    let text = std::fs::read_to_string(src).unwrap();
    let off: String = text
        .lines()
        .map(|l| {
            if l.to_ascii_lowercase().starts_with("cellsize") {
                "cellsize 5.01".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let tmp = std::env::temp_dir().join(format!("talus-raster-{}.asc", std::process::id()));
    std::fs::write(&tmp, off).unwrap();
    let mut bad = sc.clone();
    bad.releases = vec![
        toml::from_str(&format!(
            "shape = \"raster\"\npath = {:?}\n",
            tmp.display().to_string()
        ))
        .unwrap(),
    ];
    let Err(e) = bad.build(&dir) else {
        panic!("a raster of 5.01 m cells on a 5 m grid was accepted");
    };
    let msg = e.to_string();
    assert!(
        msg.contains("not on the DEM's grid") && msg.contains("5.01"),
        "{msg}"
    );
    let _ = std::fs::remove_file(tmp);
}
