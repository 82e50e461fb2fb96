//! Walls on sloping terrain: a wall stands on the terrain, it does not fold it.
//!
//! The truths are exact. A uniform granular layer on a plane gentler than its bed friction angle
//! is held by the Coulomb threshold (eq. 44): the exact solution is the initial state for all
//! time, next to the walls of the grid's edges and next to solid (NODATA) cells as anywhere else.
//! A plane steeper than φ_bed must set the same layer moving (the control that shows the test can
//! fail). Still water against walls and NODATA cells on a sloping bed stays still (the lake at
//! rest), and the walls keep the volume to round-off.
//!
//! Each case is run with every reconstruction, since the defect lived in the limiter: with the
//! bed mirrored at a wall the wall cell's surface had a local extremum there, its slope and with it
//! the cell's bed drive were zeroed, and the layer crept away from both walls (0.4848–0.5084 m
//! from 0.5 m in 5 s on 25°; on 27° the whole layer moved).

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use std::path::Path;
use talus_host::scene::Scene;
use talus_kernel::fv::Cell;
use talus_tests::fv::{Cells, HostSim, run_to};

const RECONSTRUCTIONS: [&str; 4] = ["first-order", "minmod", "van-leer", "superbee"];

/// A scene over `terrain` (TOML of the `[terrain]` table) with the given grid (none for a DEM),
/// material, release and reconstruction; every edge a wall.
fn scene(grid: &str, terrain: &str, material: &str, release: &str, recon: &str) -> Scene {
    let grid = if grid.is_empty() {
        String::new()
    } else {
        format!("[grid]\n{grid}\n")
    };
    let text = format!(
        "name = \"walls\"\ndescription = \"walls on a slope\"\n{grid}[terrain]\n{terrain}\n\
         [material]\n{material}\n[[release]]\n{release}\n[numerics]\nreconstruction = \"{recon}\"\n\
         [run]\nt_end = 5.0\nprobe_interval = 1.0\ndt_max = 0.01\n"
    );
    Scene::from_toml(&text, "walls.toml").unwrap()
}

/// Runs `scene` (built against `base`) to `t_end` and returns the initial and final cells.
fn run(scene: &Scene, base: &Path, t_end: f64) -> (Vec<Cell<f64>>, Vec<Cell<f64>>) {
    let built = scene.build(base).unwrap();
    let mut sim = HostSim::from_built(built);
    let start = sim.state();
    run_to(&mut sim, 0.0, t_end, 0.01, 100_000, |_, _, _| {}).unwrap();
    (start, sim.state())
}

/// Largest |h − h0| (m) and largest |u|, |v| (m/s) over the cells.
fn change(start: &[Cell<f64>], end: &[Cell<f64>]) -> (f64, f64) {
    let dh = start
        .iter()
        .zip(end)
        .map(|(a, b)| (a.h - b.h).abs())
        .fold(0.0, f64::max);
    let speed = end
        .iter()
        .filter(|c| c.h > 0.0)
        .map(|c| (c.hu / c.h).abs().max((c.hv / c.h).abs()))
        .fold(0.0, f64::max);
    (dh, speed)
}

fn volume(cells: &[Cell<f64>]) -> f64 {
    cells.iter().map(|c| c.h).sum()
}

const GRANULAR: &str = "kind = \"granular\"\nphi_int_deg = 34.0\nphi_bed_deg = 28.0";
const COULOMB: &str = "kind = \"coulomb\"\nk = 1.0\nphi_bed_deg = 28.0";
const LAYER_1D: &str = "shape = \"box\"\nx_min = 0.0\nx_max = 10.0\ndepth = 0.5";

#[test]
fn a_layer_held_by_friction_rests_against_the_edge_walls() {
    for material in [GRANULAR, COULOMB] {
        for slope in [25.0, 27.0] {
            for recon in RECONSTRUCTIONS {
                let s = scene(
                    "nx = 40\nny = 1\ndx = 0.25",
                    &format!("kind = \"plane\"\nslope_x_deg = {slope}"),
                    material,
                    LAYER_1D,
                    recon,
                );
                let (start, end) = run(&s, Path::new("."), 5.0);
                let (dh, speed) = change(&start, &end);
                println!("{slope}° {recon} {material:?}: max |dh| {dh:.3e} m, max |u| {speed:.3e}");
                assert!(dh <= 1e-12, "{slope}° {recon}: the layer moved by {dh:e} m");
                assert_eq!(speed, 0.0, "{slope}° {recon}: the layer moves");
            }
        }
    }
}

#[test]
fn a_layer_on_a_plane_steeper_than_its_friction_slides() {
    // The control: the same layer where friction cannot hold it accelerates at
    // g (tan θ − tan δ) (the drive g h ∂z_b/∂x against μ g h), 0.2217 m/s² on 29° against 28°,
    // until the waves from the walls reach it: checked mid-layer with K = 1 (`coulomb`), whose
    // waves travel at √(g h) = 2.2 m/s and are 2.8 m from the middle after 1 s. First order
    // underestimates the drive on these coarse cells, g tan θ (h − Δz/2) with Δz = Δx tan θ (the
    // hydrostatic reconstruction's O(Δx) error), so it is checked on 35°.
    let cases = [
        ("first-order", 35.0),
        ("minmod", 29.0),
        ("van-leer", 29.0),
        ("superbee", 29.0),
    ];
    for material in [COULOMB, GRANULAR] {
        for (recon, slope) in cases {
            let s = scene(
                "nx = 40\nny = 1\ndx = 0.25",
                &format!("kind = \"plane\"\nslope_x_deg = {slope}"),
                material,
                LAYER_1D,
                recon,
            );
            let (start, end) = run(&s, Path::new("."), 1.0);
            let tan = |deg: f64| deg.to_radians().tan();
            let exact = 9.81 * (tan(slope) - tan(28.0));
            let u = end[20].hu / end[20].h;
            println!("{slope}° {recon}: u {u:.4} m/s mid-layer after 1 s, exact {exact:.4}");
            if recon != "first-order" && material == COULOMB {
                assert!(
                    (u - exact).abs() < 1e-3 * exact,
                    "{recon}: u = {u} m/s, exact {exact}"
                );
            } else {
                // The granular layer's K switches with its deformation, and its passive waves
                // (√(g K h)) reach the middle within the second: it must move, that is all.
                assert!(u > 0.2 * exact, "{recon}: u = {u} m/s, exact {exact}");
            }
            let dv = (volume(&end) - volume(&start)).abs() / volume(&start);
            assert!(dv < 1e-13, "{recon}: the walls leak, |dV/V| = {dv:e}");
        }
    }
}

#[test]
fn a_layer_held_by_friction_rests_on_a_tilted_plane_in_a_walled_box() {
    // Falling 20° towards +x and 12° towards +y: the steepest descent is 22.9° < 28°.
    for recon in RECONSTRUCTIONS {
        let s = scene(
            "nx = 16\nny = 12\ndx = 0.25",
            "kind = \"plane\"\nslope_x_deg = 20.0\nslope_y_deg = 12.0",
            GRANULAR,
            "shape = \"box\"\nx_min = 0.0\nx_max = 4.0\ny_min = 0.0\ny_max = 3.0\ndepth = 0.5",
            recon,
        );
        let (start, end) = run(&s, Path::new("."), 3.0);
        let (dh, speed) = change(&start, &end);
        println!("tilted box {recon}: max |dh| {dh:.3e} m, max |u|,|v| {speed:.3e} m/s");
        assert!(dh <= 1e-12, "{recon}: the layer moved by {dh:e} m");
        assert_eq!(speed, 0.0, "{recon}: the layer moves");
    }
}

/// An ESRI ASCII DEM of a plane falling `slope` degrees towards +x, cells of `dx`, with NODATA
/// cells where `hole(i, j)` (i from the west, j from the south).
fn plane_dem(
    dir: &Path,
    nx: usize,
    ny: usize,
    dx: f64,
    slope: f64,
    hole: impl Fn(usize, usize) -> bool,
) {
    let mut text = format!(
        "ncols {nx}\nnrows {ny}\nxllcorner 0\nyllcorner 0\ncellsize {dx}\nNODATA_value -9999\n"
    );
    for row in 0..ny {
        let j = ny - 1 - row;
        let line: Vec<String> = (0..nx)
            .map(|i| {
                if hole(i, j) {
                    "-9999".to_string()
                } else {
                    let x = (i as f64 + 0.5) * dx;
                    format!("{:.17}", -x * slope.to_radians().tan())
                }
            })
            .collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("plane.asc"), text).unwrap();
}

/// NODATA: a 3 × 3 block in the middle and the cells of a notch on the south edge.
fn hole(i: usize, j: usize) -> bool {
    ((10..13).contains(&i) && (4..7).contains(&j)) || (j == 0 && (4..6).contains(&i))
}

#[test]
fn a_layer_held_by_friction_rests_against_nodata_cells() {
    let dir = std::env::temp_dir().join(format!("talus-walls-{}", std::process::id()));
    plane_dem(&dir, 24, 10, 0.25, 25.0, hole);
    for recon in RECONSTRUCTIONS {
        let s = scene(
            "",
            "kind = \"dem\"\npath = \"plane.asc\"\nnodata = \"wall\"",
            GRANULAR,
            "shape = \"box\"\nx_min = 0.0\nx_max = 6.0\ny_min = 0.0\ny_max = 2.5\ndepth = 0.5",
            recon,
        );
        let (start, end) = run(&s, &dir, 3.0);
        let (dh, speed) = change(&start, &end);
        println!("NODATA {recon}: max |dh| {dh:.3e} m, max |u|,|v| {speed:.3e} m/s");
        assert!(dh <= 1e-12, "{recon}: the layer moved by {dh:e} m");
        assert_eq!(speed, 0.0, "{recon}: the layer moves");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn still_water_against_walls_and_nodata_cells_on_a_slope_stays_still() {
    let dir = std::env::temp_dir().join(format!("talus-walls-lake-{}", std::process::id()));
    plane_dem(&dir, 24, 10, 0.25, 10.0, hole);
    for recon in RECONSTRUCTIONS {
        // The plane falls from −0.02 m to −1.04 m: the level −0.5 m leaves its upper part dry.
        let s = scene(
            "",
            "kind = \"dem\"\npath = \"plane.asc\"\nnodata = \"wall\"",
            "kind = \"water\"",
            "shape = \"lake\"\nlevel = -0.5",
            recon,
        );
        let (start, end) = run(&s, &dir, 3.0);
        let (dh, speed) = change(&start, &end);
        let dv = (volume(&end) - volume(&start)).abs() / volume(&start);
        println!("lake {recon}: max |dh| {dh:.3e} m, max |u|,|v| {speed:.3e} m/s, |dV/V| {dv:.1e}");
        assert!(dh <= 1e-12, "{recon}: the lake moved by {dh:e} m");
        assert!(speed <= 1e-10, "{recon}: the lake flows at {speed:e} m/s");
        assert!(dv < 1e-13, "{recon}: the walls leak, |dV/V| = {dv:e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn still_water_in_a_pit_against_a_wall_stays_still() {
    // The lake at rest property's smallest case: 12 × 8 cells of 1 m, flat but for one pit of
    // 0.328 m at the north wall, water only in the pit. A continued bed beyond the wall would
    // give the pit's surface a slope towards the wall, between dry ground inside and the
    // ghost's lower bed; where the cell inside is dry the wall mirrors the bed.
    let dir = std::env::temp_dir().join(format!("talus-walls-pit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut text = "ncols 12\nnrows 8\nxllcorner 0\nyllcorner 0\ncellsize 1\n".to_string();
    for row in 0..8 {
        let line: Vec<&str> = (0..12)
            .map(|i| {
                if row == 0 && i == 9 {
                    "-0.3278495532025758"
                } else {
                    "0"
                }
            })
            .collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    std::fs::write(dir.join("pit.asc"), text).unwrap();
    for recon in RECONSTRUCTIONS {
        let s = scene(
            "",
            "kind = \"dem\"\npath = \"pit.asc\"",
            "kind = \"water\"",
            "shape = \"lake\"\nlevel = -0.3185",
            recon,
        );
        let (start, end) = run(&s, &dir, 3.0);
        let (dh, speed) = change(&start, &end);
        println!("pit {recon}: max |dh| {dh:.3e} m, max |u|,|v| {speed:.3e} m/s");
        assert!(volume(&start) > 0.0);
        assert!(dh <= 1e-12, "{recon}: the pit's water moved by {dh:e} m");
        assert!(
            speed <= 1e-10,
            "{recon}: the pit's water flows at {speed:e} m/s"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
