//! The Boussinesq step (α = 3) against laboratory measurements of dispersive waves, read from
//! the repository's copies in `tests/data/` (each folder's SOURCE.txt says where they come
//! from):
//!
//! * Dingemans's submerged bar (Dingemans 1994, case A, Froude-scaled ×2 as distributed by
//!   Ranocha & Ricchiuto): η (m) at six gauges of a regular wave (period 2.857 s, amplitude
//!   0.02 m, 0.8 m of still water) made by the wave-maker edge, over a bar 0.6 m high; the
//!   hydrostatic step as the control, which cannot make the free harmonics behind the bar.
//! * Synolakis's solitary wave on a 1:19.85 beach (Synolakis 1987; NTHMP benchmark BP4):
//!   profiles η/d against x/d at T = t (g/d)^½ and the run-up R/d, at H/d = 0.0185 (no breaking)
//!   and H/d = 0.3 (breaking: the correction switched off above a Froude number), with a
//!   turbulent bed friction (Chézy's C = 50 m^½/s, `lab::BEACH_CHEZY`).
//!
//! The cases, their geometry and the error measures are `talus_host::report::lab` (the same
//! runs make the report's section). Every test prints what it measured (`--nocapture`) before
//! it asserts. SI units; d = 1 m for Synolakis's case.

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use talus_host::report::lab::{
    self, BEACH_COT, Beach, BeachCase, DINGEMANS_DX, DINGEMANS_GAUGES, DINGEMANS_PERIOD, Dingemans,
    RUNUP_DEPTHS, RUNUP_WET,
};

fn data(path: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(path);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn print_gauges(name: &str, d: &Dingemans) {
    println!(
        "{name}: dx {DINGEMANS_DX} m, {} steps in {:.1} s, clock shift {:.3} s",
        d.run.steps, d.run.seconds, d.shift
    );
    for (g, e) in d.errors.iter().enumerate() {
        println!(
            "  gauge {} (x = {:.2} m): nRMS {:.3}, amplitude ratio {:.3}, lag {:+.3} s = {:+.3} T",
            g + 1,
            DINGEMANS_GAUGES[g],
            e.nrms,
            e.amplitude,
            e.lag,
            e.lag / DINGEMANS_PERIOD
        );
    }
}

/// The tolerance on nRMS at each gauge (Boussinesq, α = 3): the wave before and on the bar
/// (gauges 1-4) within 0.2-0.3 of the measured RMS; behind it (5, 6), where the wave has split
/// into free second and third harmonics of kh ≈ 1.7 and 3.6, beyond the range in which α = 3
/// disperses them as the Airy relation does, within 0.7 and 0.95.
const NRMS_TOL: [f64; 6] = [0.1, 0.2, 0.2, 0.3, 0.7, 0.95];

/// Dingemans's gauges (η in m, t in s): with the correction the model follows the measured η at
/// every gauge: nRMS (RMS of η_model − η_data over the gauge's 10 s window, over the RMS of
/// η_data) within [`NRMS_TOL`], the ratio of the RMS values within 15 % of 1, the lag of best
/// correlation within 0.1 T; the model's clock is shifted once, fitted at gauge 1 (the data's
/// clock is that of an initial wave train, not of a wave maker). The hydrostatic step, the
/// control, is clearly worse behind the bar (gauges 4-6): its mean nRMS there is more than 1.5
/// times the Boussinesq one, its RMS falls below 0.8 of the measured (its harmonics steepen
/// into bores that dissipate) and it leads by more than 0.1 T at gauges 4 and 5.
#[test]
fn dingemans_bar_gauges_with_and_without_dispersion() {
    let gauges = lab::parse_gauges(&data("dingemans_bar/data_dingemans.csv")).unwrap();
    assert_eq!(gauges.t.len(), 1201);
    let (bq, hy) = lab::dingemans_pair(DINGEMANS_DX, &gauges);
    let (bq, hy) = (bq.unwrap(), hy.unwrap());
    print_gauges("Boussinesq alpha = 3", &bq);
    print_gauges("hydrostatic", &hy);
    let behind = |d: &Dingemans| d.errors[3..].iter().map(|e| e.nrms).sum::<f64>() / 3.0;
    println!(
        "mean nRMS at gauges 4-6: Boussinesq {:.3}, hydrostatic {:.3} (ratio {:.2})",
        behind(&bq),
        behind(&hy),
        behind(&hy) / behind(&bq)
    );
    for (g, e) in bq.errors.iter().enumerate() {
        assert!(e.nrms < NRMS_TOL[g], "gauge {}: nRMS {}", g + 1, e.nrms);
        assert!(
            (e.amplitude - 1.0).abs() < 0.15,
            "gauge {}: amplitude {}",
            g + 1,
            e.amplitude
        );
        assert!(
            e.lag.abs() < 0.1 * DINGEMANS_PERIOD,
            "gauge {}: lag {} s",
            g + 1,
            e.lag
        );
    }
    assert!(behind(&hy) > 1.5 * behind(&bq));
    for g in 3..6 {
        assert!(hy.errors[g].amplitude < 0.8, "gauge {}", g + 1);
    }
    for g in 3..5 {
        assert!(
            hy.errors[g].lag.abs() > 0.1 * DINGEMANS_PERIOD,
            "gauge {}",
            g + 1
        );
    }
}

/// Runs a beach case against the repository's data and prints everything it measured.
fn beach(case: BeachCase) -> Beach {
    let runup = lab::parse_pairs(&data("synolakis1987_solitary_beach/Lab_runup.txt")).unwrap();
    assert!(runup.len() > 70, "{} run-up measurements", runup.len());
    let tag = if case.height < 0.1 { "0185" } else { "3" };
    let profiles: Vec<Vec<(f64, f64)>> = case
        .times
        .iter()
        .map(|t| {
            lab::parse_pairs(&data(&format!(
                "synolakis1987_solitary_beach/Case0_{tag}.t={t:.0}"
            )))
            .unwrap()
        })
        .collect();
    let b = lab::beach(case, profiles, &runup).unwrap();
    println!(
        "H/d {}: dx {} d, {} steps in {:.1} s, Froude switch-off {:?}, Chezy C^2 {:?} m/s^2, \
         boussinesq {}",
        b.case.height,
        b.case.dx,
        b.run.steps,
        b.run.seconds,
        b.case.froude_off,
        b.case.chezy,
        b.case.boussinesq
    );
    for ((t, e), d) in b.case.times.iter().zip(&b.errors).zip(&b.data) {
        println!("  T = {t}: RMS error over {} points / H {e:.3}", d.len());
    }
    println!(
        "  run-up R/d (wet: h > {RUNUP_WET} m): model {:.4}, lab {:.4} (line through {} \
         measurements within {} of H/d), relative difference {:+.3}",
        b.run.runup,
        b.lab_runup.0,
        b.lab_runup.1,
        lab::runup_band(b.case.height),
        b.run.runup / b.lab_runup.0 - 1.0
    );
    println!(
        "  run-up at wet depths {RUNUP_DEPTHS:?} m: {:?}; largest |u| {:.3} m/s",
        b.run.runup_at.map(|r| (r * 1e4).round() / 1e4),
        b.run.max_speed
    );
    b
}

/// Synolakis's non-breaking case, H/d = 0.0185: the profiles at T = 30-70 within 0.2 H (RMS over
/// the data points; 0.35 H at T = 70, the backwash, whose small levels the lab's friction sets)
/// and the run-up R/d within 15 % of the lab's (0.073 from the 11 measurements at
/// H/d = 0.0185 ± 0.006). Synolakis's run-up law for non-breaking waves,
/// R/d = 2.831 (cot β)^½ (H/d)^{5/4}, printed alongside.
#[test]
fn synolakis_non_breaking_solitary_wave() {
    let b = beach(lab::beach_cases(true)[0].clone());
    let law = 2.831 * BEACH_COT.sqrt() * b.case.height.powf(1.25);
    println!("  run-up law 2.831 (cot beta)^1/2 (H/d)^5/4 = {law:.4}");
    let tol = [0.2, 0.2, 0.2, 0.2, 0.35];
    for ((t, e), tol) in b.case.times.iter().zip(&b.errors).zip(tol) {
        assert!(*e < tol, "T = {t}: {e}");
    }
    assert!((b.run.runup / b.lab_runup.0 - 1.0).abs() < 0.15);
}

/// Synolakis's breaking case, H/d = 0.3, broken by the default breaking criterion alone (no
/// Froude switch-off): the profiles at T = 15-30 within 0.2, 0.25 (the plunging front at
/// T = 20), 0.1 and 0.1 H, and the run-up within 10 % of the lab's (0.543 from the 10
/// measurements at H/d = 0.3 ± 0.04). Measured: 0.125, 0.161, 0.061, 0.055 and R/d 0.561
/// (+3.2 %); without the criterion 0.131, 0.221, 0.057, 0.053 and 0.571 (+5.0 %), with the
/// Froude switch-off at 0.6 that the case used before 0.131, 0.244, 0.096, 0.065 and 0.608.
#[test]
fn synolakis_breaking_solitary_wave() {
    let b = beach(lab::beach_cases(true)[1].clone());
    assert_eq!(b.case.froude_off, None);
    let tol = [0.2, 0.25, 0.1, 0.1];
    for ((t, e), tol) in b.case.times.iter().zip(&b.errors).zip(tol) {
        assert!(*e < tol, "T = {t}: {e}");
    }
    assert!((b.run.runup / b.lab_runup.0 - 1.0).abs() < 0.1);
}

/// The README's frictionless H/d = 0.3 run (`--ignored`, 40 s): the breaking criterion does not
/// stop the frictionless uprush's thin tongue (R/d 1.006 with and without it, against 0.543).
#[test]
#[ignore = "a measurement for the README: the frictionless H/d = 0.3 beach"]
fn synolakis_breaking_without_friction() {
    let mut case = lab::beach_cases(true)[1].clone();
    case.chezy = None;
    let b = beach(case);
    assert!(b.run.runup > 1.5 * b.lab_runup.0);
}
