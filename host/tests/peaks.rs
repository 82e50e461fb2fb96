//! The peak rasters and the coordinate system of a run's outputs, against truths outside the
//! solver: Ritter's dam break for the arrival time and the peak speed, the hydrostatic basal
//! pressure of the reservoir, and the DEM's own `.prj` for the outputs' coordinate system.
#![allow(clippy::unwrap_used)]

use std::path::Path;
use talus_host::scene::{Scene, cases};
use talus_host::simulate::outputs::{peak_rasters, render_outputs};
use talus_host::simulate::{Options, simulate};

const G: f64 = 9.81;

fn quiet() -> Options {
    Options {
        threads: Some(2),
        progress: false,
    }
}

#[test]
fn ritter_arrival_time_and_peak_speed_follow_the_closed_form() {
    // 1 m of water released at x_d = 10 m: the depth h_a = flow depth (1 cm) reaches x > x_d at
    // t_a = (x − x_d) / (2 c0 − 3 (g h_a)^½), moving at u = 2 (c0 − (g h_a)^½) there: the fastest
    // the water is at x while deeper than h_a (behind the front it slows).
    let sc = cases::scene("ritter-dam-break").unwrap();
    let mut built = sc.build(Path::new(".")).unwrap();
    let r = simulate(&mut built, &quiet()).unwrap();
    assert_eq!(r.flow_depth, 0.01);
    let [_, speed, _, basal, arrival] = peak_rasters(&built, &r);
    let (c0, ca) = ((G * 1.0f64).sqrt(), (G * r.flow_depth).sqrt());
    let dx = sc.grid.dx;
    let x_d = 10.0;
    let mut worst = (0.0f64, 0.0f64);
    for x in [13.0, 14.0, 15.0] {
        let k = ((x - sc.grid.x0) / dx) as usize;
        let xc = sc.grid.x0 + (k as f64 + 0.5) * dx;
        let t_a = (xc - x_d) / (2.0 * c0 - 3.0 * ca);
        let u_peak = 2.0 * (c0 - ca);
        // The lag in cells of the exact front's travel.
        let (et, eu) = (
            (arrival.data[k] - t_a) * (2.0 * c0 - 3.0 * ca) / dx,
            (speed.data[k] - u_peak).abs() / u_peak,
        );
        eprintln!(
            "x = {xc:.3} m: arrival {:.4} s (exact {t_a:.4}), peak speed {:.3} m/s (exact {u_peak:.3})",
            arrival.data[k], speed.data[k]
        );
        assert!(et > 0.0, "x = {xc}: arrived before the exact front");
        worst = (worst.0.max(et), worst.1.max(eu));
    }
    // The numerical front, smeared over a few cells, arrives late by what the exact front
    // covers in under 4 cells (3.1, 2.5 and 2.2 here), and its speed there is within 2 %.
    assert!(worst.0 < 4.0 && worst.1 < 0.02, "{worst:?}");
    // Behind the dam the peak basal pressure is the reservoir's, ρ g h0 (water, 1000 kg/m³).
    let k = ((5.0 - sc.grid.x0) / dx) as usize;
    assert!((basal.data[k] - 1000.0 * G).abs() < 1e-9 * 1000.0 * G);
    // Beyond the front at t_end nothing arrived.
    let far = ((19.9 - sc.grid.x0) / dx) as usize;
    assert!(arrival.data[far].is_nan() && speed.data[far] == 0.0);
}

#[test]
fn outputs_on_a_dem_carry_its_coordinate_system() {
    // A small crop of the avaKot DEM (MGI / Austria Lambert) with a release, run for 2 s: every
    // raster gets a .prj equal to the DEM's.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut sc = Scene::read(&dir.join("avakot.toml")).unwrap();
    if let talus_host::scene::Terrain::Dem { crop, .. } = &mut sc.terrain {
        *crop = Some([150, 200, 55, 105]);
    }
    sc.run.t_end = 2.0;
    sc.probes.clear();
    let mut built = sc.build(&dir).unwrap();
    let r = simulate(&mut built, &quiet()).unwrap();
    let files = render_outputs(&built, &r).unwrap();
    let dem_prj =
        std::fs::read_to_string(dir.join("../data/avaframe_avaKot_dem/avaKot.prj")).unwrap();
    let asc: Vec<&String> = files
        .iter()
        .map(|(n, _)| n)
        .filter(|n| n.ends_with(".asc"))
        .collect();
    assert_eq!(asc.len(), 6);
    for name in asc {
        let prj = name.replace(".asc", ".prj");
        let (_, bytes) = files.iter().find(|(n, _)| *n == prj).unwrap();
        assert_eq!(std::str::from_utf8(bytes).unwrap(), dem_prj, "{prj}");
    }
    let summary: serde_json::Value = serde_json::from_slice(&files[0].1).unwrap();
    let peak = &summary["peaks"]["speed_m_s"];
    assert!(peak["value"].as_f64().unwrap() > 1.0, "{peak}");
    assert!(peak["beside_wall_or_edge"].is_boolean());
}
