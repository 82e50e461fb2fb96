//! The summary's hazard numbers against Ritter's dam break: the run-out along the flow, the
//! fall height and travel angle, and the areas above depth thresholds.
#![allow(clippy::unwrap_used)]

use std::path::Path;
use talus_host::scene::cases;
use talus_host::simulate::outputs::summary;
use talus_host::simulate::{Options, simulate};

const G: f64 = 9.81;

#[test]
fn ritter_run_out_and_areas_follow_the_closed_form() {
    // 1 m of water over [0, 10] m released at t = 0 on a flat bed. Behind the front of Ritter's
    // solution h = (2 c0 − (x − x_d)/t)² / (9 g), so the depth h_r first exceeds the run-out
    // depth at x − x_d = t (2 c0 − 3 (g h_r)^½); at t_end = 1 s with h_r = 1 cm that is
    // 5.969 m past the dam. The crown is the westmost release cell (the bed is flat: the
    // highest cell is the first), so L = x_d + 5.969 − x_crown, H = 0, α = 0.
    let mut sc = cases::scene("ritter-dam-break").unwrap();
    sc.summary.runout_depth = Some(0.01);
    sc.summary.depth_thresholds = vec![0.1, 0.5];
    let mut built = sc.build(Path::new(".")).unwrap();
    let r = simulate(
        &mut built,
        &Options {
            threads: Some(1),
            progress: false,
        },
    )
    .unwrap();
    let s = summary(&built, &r).unwrap();
    let dx = sc.grid.dx;
    let c0 = G.sqrt();
    let reach = |h: f64| 10.0 + 1.0 * (2.0 * c0 - 3.0 * (G * h).sqrt());
    let ro = &s["runout"];
    let crown = ro["crown"][0].as_f64().unwrap();
    assert_eq!(crown, 0.5 * dx);
    let length = ro["length_m"].as_f64().unwrap();
    let exact = reach(0.01) - crown;
    // The numerical front at 1 cm lags the exact one by under 4 cells (see the arrival test in
    // peaks.rs); the tip is the centre of the last cell reached.
    let lag = (exact - length) / dx;
    eprintln!("run-out {length} m, exact {exact} m: {lag:.2} cells short");
    assert!((0.0..4.0).contains(&lag), "{lag}");
    assert_eq!(ro["fall_height_m"].as_f64().unwrap(), 0.0);
    assert_eq!(ro["travel_angle_deg"].as_f64().unwrap(), 0.0);
    // The tip is 4 m short of the east edge (the strip's long sides do not count in 1-D).
    assert!(!ro["tip_beside_wall_or_edge"].as_bool().unwrap());
    // Depth above 0.5 m: only the reservoir (past the dam the depth never exceeds 4/9 m), so
    // exactly 10 m of the one-cell-wide strip; above 0.1 m, the reservoir and the front's reach
    // at 10 cm, to within a few cells.
    let area = |k: usize| s["area_above"]["depth_m"][k]["area_m2"].as_f64().unwrap();
    let strip = sc.grid.dx; // dy = dx, one row
    assert!((area(1) - 10.0 * strip).abs() < 1e-9, "{}", area(1));
    let cells = (area(0) / strip - reach(0.1)).abs() / dx;
    eprintln!(
        "area above 0.1 m: {} m^2, {cells:.2} cells from Ritter's",
        area(0)
    );
    assert!(cells < 4.0, "{cells}");
    // The pressure and speed thresholds are reported for every default threshold.
    assert_eq!(s["area_above"]["pressure_kpa"].as_array().unwrap().len(), 4);
    assert_eq!(s["area_above"]["speed_m_s"].as_array().unwrap().len(), 3);
}

#[test]
fn bad_thresholds_are_refused_by_key() {
    let mut sc = cases::scene("ritter-dam-break").unwrap();
    sc.summary.pressure_thresholds_kpa = vec![3.0, 1.0];
    let e = sc.build(Path::new(".")).err().unwrap();
    assert!(
        e.message.contains("summary.pressure_thresholds_kpa"),
        "{}",
        e.message
    );
    assert!(e.message.contains("increasing"), "{}", e.message);
    let mut sc = cases::scene("ritter-dam-break").unwrap();
    sc.summary.runout_depth = Some(f64::NAN);
    let e = sc.build(Path::new(".")).err().unwrap();
    assert!(e.message.contains("summary.runout_depth"), "{}", e.message);
}
