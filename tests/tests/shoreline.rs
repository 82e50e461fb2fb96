//! A moving shoreline against Thacker's (1981) planar surface oscillating in a parabolic bowl,
//! in its 1-D form (SWASHES, Delestre et al. 2013): water over the bed b(x) = h0 x²/a² moves as
//! a whole at u(t) = U sin(ωt), ω = (2 g h0)^½ / a, with the plane surface
//! η(x, t) = h0 + U² sin²(ωt)/(2g) − (U ω/g) cos(ωt) x, exactly, the shorelines included. Each
//! reconstruction runs two periods on three grids; the test prints the L1 error of h, its
//! order, the largest speed of any wet cell against U, and the smallest time step against the
//! first one, and asserts them.

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use talus_host::fv::HostGrid;
use talus_host::scene::Scene;
use talus_kernel::fv::Cell;
use talus_tests::fv::{Cells, HostSim, run_to};

const G: f64 = 9.81;
/// The bowl: b = H0 x²/A² (m), water H0 deep at its centre, on [−HALF, HALF] (m).
const H0: f64 = 0.5;
const A: f64 = 1.0;
const HALF: f64 = 2.0;
/// The speed amplitude (m/s).
const U: f64 = 0.5;

fn omega() -> f64 {
    (2.0 * G * H0).sqrt() / A
}

fn bed(x: f64) -> f64 {
    H0 * x * x / (A * A)
}

/// Thacker's depth (m) at x (m) and t (s).
fn exact_h(x: f64, t: f64) -> f64 {
    let w = omega();
    let eta = H0 + U * U * (w * t).sin().powi(2) / (2.0 * G) - U * w / G * (w * t).cos() * x;
    (eta - bed(x)).max(0.0)
}

struct Outcome {
    l1: f64,
    speed: f64,
    dt_ratio: f64,
}

/// Runs `recon` on `n` cells for two periods.
fn run(recon: &str, n: usize) -> Outcome {
    let dx = 2.0 * HALF / n as f64;
    let text = format!(
        "name = \"bowl\"\ndescription = \"Thacker's bowl\"\n[grid]\nnx = {n}\nny = 1\ndx = {dx}\n\
         [terrain]\nkind = \"flat\"\n[material]\nkind = \"water\"\n[[release]]\nshape = \"lake\"\nlevel = 1.0\n\
         [numerics]\nreconstruction = \"{recon}\"\n[run]\nt_end = 1.0\n"
    );
    let scene = Scene::from_toml(&text, "bowl.toml").unwrap();
    let mut sim = HostSim::from_scene(&scene).unwrap();
    let x = |i: usize| -HALF + (i as f64 + 0.5) * dx;
    let mut grid = HostGrid::new(n, 1, dx, dx, (0..n).map(|i| bed(x(i))).collect()).unwrap();
    for i in 0..n {
        let h = exact_h(x(i), 0.0);
        grid.set(
            i,
            0,
            Cell {
                h,
                hu: 0.0,
                hv: 0.0,
            },
        )
        .unwrap();
    }
    sim.grid = grid;
    let t_end = 2.0 * 2.0 * std::f64::consts::PI / omega();
    let hd = sim.model.physics().h_dry();
    let mut speed = 0.0_f64;
    let r = run_to(&mut sim, 0.0, t_end, 1.0, 1_000_000, |g, _, _| {
        for c in g.cells() {
            if c.h > hd {
                speed = speed.max((c.hu / c.h).abs());
            }
        }
    })
    .unwrap();
    let l1 = sim
        .state()
        .iter()
        .enumerate()
        .map(|(i, c)| (c.h - exact_h(x(i), t_end)).abs() * dx)
        .sum::<f64>();
    let dt_min = r.dts.iter().copied().fold(f64::MAX, f64::min);
    Outcome {
        l1,
        speed,
        dt_ratio: r.dts[0] / dt_min,
    }
}

/// Every reconstruction converges at the moving shoreline, and the films ahead of it stay slow
/// enough not to set the time step: superbee, which steepens them (24 m/s against U = 0.5 m/s,
/// the L1 error on 400 cells 35 times minmod's), is minmod at a shoreline
/// (`talus_kernel::fv::reconstruct::SHORE_RATIO`).
#[test]
fn a_moving_shoreline_converges_with_every_reconstruction() {
    for recon in [
        "first-order",
        "minmod",
        "generalized-minmod",
        "van-leer",
        "superbee",
    ] {
        let runs = [100, 200, 400].map(|n| (n, run(recon, n)));
        for (k, (n, o)) in runs.iter().enumerate() {
            let order = k.checked_sub(1).map(|p| (runs[p].1.l1 / o.l1).log2());
            println!(
                "{recon}, {n} cells: L1 error of h {:.2e} m^2{}, largest speed of a wet cell {:.2} m/s (U = {U} m/s), first dt / smallest dt {:.1}",
                o.l1,
                order.map_or(String::new(), |p| format!(" (order {p:.2})")),
                o.speed,
                o.dt_ratio
            );
        }
        let (a, b) = (runs[1].1.l1, runs[2].1.l1);
        let (speed_200, speed_400) = (runs[1].1.speed, runs[2].1.speed);
        let min_order = if recon == "first-order" { 0.9 } else { 1.4 };
        assert!(
            (a / b).log2() > min_order,
            "{recon}: order {}",
            (a / b).log2()
        );
        let bound = if recon == "first-order" { 1.5e-2 } else { 1e-3 };
        assert!(b < bound, "{recon}: L1 {b} on 400 cells");
        assert!(
            speed_200 < 10.0 * U && speed_400 < 10.0 * U,
            "{recon}: films at {speed_200} and {speed_400} m/s"
        );
    }
}
