//! The 2-D finite-volume solver against truths that do not come from it: the lake at rest (the
//! exact solution is the initial state), Ritter's (1892) dam break, the granular dam break on an
//! incline of Mangeney, Heinrich & Roche (2000) (both closed forms, quoted in
//! `talus_host::scene::cases`), conservation of volume between walls, the Coulomb threshold's promise
//! that a mass stops and stays stopped, the symmetry of a collapsing cylinder, and the rounding
//! of f32 against f64.
//!
//! Every scene is a canonical case (`talus_host::scene::cases::scene`), changed here only where a test
//! needs it (resolution, domain, end time, material), built with `Scene::build` and advanced by
//! the kernel's `Model::advance_to` (`talus_tests::fv::run_to`, `lockstep`) on the host's grid
//! or the kernel's. Every test
//! prints what it measured (`--nocapture` shows it) before it asserts.
//!
//! Where the granular material's active/passive switch of K (eq. 41) is involved, a control runs
//! the same checks with K = 1 (the `coulomb` material, Mangeney et al.'s isotropic model, the same
//! Coulomb friction), so that a failure of the switch can be told apart from the rest of the
//! scheme.

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use std::path::Path;
use std::sync::OnceLock;
use talus_host::fv::HostGrid;
use talus_host::fv::any::{AnyRecon, AnyRiemann};
use talus_host::scene::cases;
use talus_host::scene::{Material, Scene};
use talus_kernel::flow::G;
use talus_kernel::fv::{
    Boundaries, Cell, Frictionless, Hllc, Hydrostatic, Minmod, Model, Muscl, Physics, Scheme,
    StepReport, Water,
};
use talus_tests::fv::{
    Cells, HostSim, Sim, assert_kernel_matches_host, cell_average, kernel_grid, kernel_sim,
    last_crossing, lockstep, radius_classes, run_to, run_with_steps, symmetry_errors,
};
use talus_tests::loglog_slope;

/// Step budget of every run: far above what any run here takes (at most a few thousand).
const MAX_STEPS: usize = 200_000;

fn scene(name: &str) -> Scene {
    cases::scene(name).unwrap()
}

/// Largest |u|, |v| over the cells with h > 0 (m/s).
fn max_speed(cells: &[Cell<f64>]) -> f64 {
    cells
        .iter()
        .filter(|c| c.h > 0.0)
        .map(|c| (c.hu / c.h).abs().max((c.hv / c.h).abs()))
        .fold(0.0, f64::max)
}

/// Numbers in scientific notation, 4 digits.
fn sci(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| format!("{x:.4e}")).collect();
    format!("[{}]", s.join(", "))
}

fn depths(cells: &[Cell<f64>]) -> Vec<f64> {
    cells.iter().map(|c| c.h).collect()
}

fn at_rest(cells: &[Cell<f64>]) -> bool {
    cells.iter().all(|c| c.hu == 0.0 && c.hv == 0.0)
}

/// Cell-centre abscissae of a 1-D grid.
fn centres(x0: f64, dx: f64, nx: usize) -> Vec<f64> {
    (0..nx).map(|i| x0 + (i as f64 + 0.5) * dx).collect()
}

/// Ritter's depth at ξ = (x − x_dam)/t for a reservoir of depth h0 (the formula of the
/// `ritter-dam-break` case): h0 behind the rarefaction, (2c0 − ξ)²/(9g) in it, 0 beyond the front.
fn ritter_h(h0: f64, xi: f64) -> f64 {
    let c0 = (G * h0).sqrt();
    if xi <= -c0 {
        h0
    } else if xi >= 2.0 * c0 {
        0.0
    } else {
        (2.0 * c0 - xi).powi(2) / (9.0 * G)
    }
}

/// Where Ritter's depth equals `level` (0 < level < h0), in ξ: 2c0 − (9 g level)^½.
fn ritter_xi_of(h0: f64, level: f64) -> f64 {
    2.0 * (G * h0).sqrt() - (9.0 * G * level).sqrt()
}

// ---------------------------------------------------------------------------------------------
// 1. Lake at rest

/// Every flux × reconstruction combination keeps the lake (with islands and a sloping shore:
/// wet/dry margins) at rest. The exact solution is the initial state for all time.
///
/// Tolerances: the hydrostatic reconstruction balances the pressure flux against the bed source
/// up to rounding, so each step leaves a residual velocity of about an ulp of g Δt, the same
/// every step for a state at rest (it adds up rather than averaging out): after the case's N =
/// 541 steps, N ε g Δt ≈ 1.1e-14 m/s (measured ≤ 1.3e-14 over all eight combinations).
/// 1e-12 m/s (the bound) leaves a margin of ~80 and still fails for any balance error
/// larger than rounding.
/// Volume: between walls the mass fluxes telescope and are themselves rounding noise here;
/// measured ≤ 3e-16 relative, bound 1e-13 (the issue's).
#[test]
fn lake_at_rest_stays_at_rest_with_every_flux_and_reconstruction() {
    for flux in [AnyRiemann::Hll, AnyRiemann::Hllc] {
        for recon in [
            AnyRecon::FirstOrder,
            AnyRecon::Minmod,
            AnyRecon::VanLeer,
            AnyRecon::Superbee,
        ] {
            let mut sc = scene("lake-at-rest");
            sc.numerics.flux = flux;
            sc.numerics.reconstruction = recon;
            let mut sim = HostSim::from_scene(&sc).unwrap();
            let h0 = depths(&sim.state());
            let dry = h0.iter().filter(|&&h| h == 0.0).count();
            let v0 = sim.volume();
            let (mut worst_u, mut worst_dv, mut worst_dh) = (0.0f64, 0.0f64, 0.0f64);
            let run = run_to(
                &mut sim,
                0.0,
                sc.run.t_end,
                sc.run.dt_max,
                MAX_STEPS,
                |s, _, _| {
                    let cells = s.state();
                    worst_u = worst_u.max(max_speed(&cells));
                    worst_dv = worst_dv.max(((s.volume() - v0) / v0).abs());
                    for (c, h) in cells.iter().zip(&h0) {
                        worst_dh = worst_dh.max((c.h - h).abs());
                    }
                },
            )
            .unwrap();
            eprintln!(
                "lake {flux:?}/{recon:?}: {} steps to t = {} s, {dry} dry cells of {}: max |u|,|v| \
                 {worst_u:.2e} m/s, max |h - h(0)| {worst_dh:.2e} m, max |dV/V| {worst_dv:.2e}",
                run.steps,
                run.t,
                h0.len()
            );
            assert!(run.steps >= 200, "{} steps", run.steps);
            assert!(
                dry > 10 && dry < h0.len() / 2,
                "{dry} dry cells: no margins"
            );
            assert!(worst_u < 1e-12, "{flux:?}/{recon:?}: |u| {worst_u:e} m/s");
            assert!(worst_dv < 1e-13, "{flux:?}/{recon:?}: dV/V {worst_dv:e}");
            assert_eq!(run.clamped, 0);
        }
    }
}

/// The kernel's fixed-size `Grid<f64, 60, 40>`, with the concrete kernel types of the case's
/// scheme (HLLC, MUSCL minmod, water), takes the same steps as the host's parallel solver with
/// its run-time enums, to the last bit: the same operations in the same order, so any
/// difference at all is a defect (tolerance 0).
#[test]
fn lake_at_rest_on_the_kernel_grid_is_bit_identical_to_the_host() {
    let sc = scene("lake-at-rest");
    assert_eq!(
        (
            sc.numerics.flux,
            sc.numerics.reconstruction,
            sc.material,
            sc.grid.nx,
            sc.grid.ny
        ),
        (
            AnyRiemann::Hllc,
            AnyRecon::Minmod,
            Material::Water {
                g: G,
                density: 1000.0,
            },
            60,
            40
        )
    );
    let built = sc.build(Path::new(".")).unwrap();
    let mut kernel = Sim {
        grid: kernel_grid::<f64, 60, 40>(&built.grid).unwrap(),
        model: Model::of(
            Scheme::new(Hllc, Muscl(Minmod), sc.numerics.cfl).unwrap(),
            Physics::new(G, Water, Frictionless, sc.numerics.h_dry).unwrap(),
            Hydrostatic,
            built.model.boundaries().clone(),
        )
        .with_dt_max(sc.run.dt_max)
        .unwrap(),
    };
    let mut host = HostSim::from_built(built);
    assert_eq!(kernel.state(), host.state());
    let steps = lockstep(
        &mut kernel,
        &mut host,
        sc.run.t_end,
        MAX_STEPS,
        |_, _, a, b| {
            assert_eq!(a, b);
        },
    )
    .unwrap();
    let u = max_speed(&kernel.state());
    eprintln!("lake kernel vs host: {steps} steps bit-identical, kernel max |u| {u:.2e} m/s");
    assert_eq!(kernel.state(), host.state());
    assert_eq!(kernel.volume(), host.volume());
    assert!(u < 1e-12, "{u:e}");
}

// ---------------------------------------------------------------------------------------------
// 2. Ritter's dam break

/// One Ritter run at one resolution.
#[derive(Debug, Clone)]
struct RitterRun {
    recon: AnyRecon,
    nx: usize,
    dx: f64,
    steps: usize,
    /// L1 error of h against the exact cell averages (m²).
    l1: f64,
    /// Mean depth of the two cells next to the dam and its exact value (m).
    dam: (f64, f64),
    /// (level, computed, exact) positions where h falls through `level` (m).
    fronts: Vec<(f64, f64, f64)>,
}

const RITTER_LEVELS: [f64; 3] = [1e-2, 1e-3, 1e-6];

/// Ritter's case at `nx` cells over the same 20 m (dam at 10 m) with reconstruction `recon`, run
/// to t_end = 1 s.
fn ritter_run(recon: AnyRecon, nx: usize) -> RitterRun {
    let mut sc = scene("ritter-dam-break");
    sc.numerics.reconstruction = recon;
    sc.grid.nx = nx;
    sc.grid.dx = 20.0 / nx as f64;
    // dy = dx, so that the grid is the case's at every resolution (a line: dy does not enter
    // its time step); the probes (not used here) would fall outside the thinner grids.
    sc.probes.clear();
    let (dx, t) = (sc.grid.dx, sc.run.t_end);
    let h0 = 1.0;
    let c0 = (G * h0).sqrt();
    let mut sim = HostSim::from_scene(&sc).unwrap();
    let run = run_to(&mut sim, 0.0, t, sc.run.dt_max, MAX_STEPS, |_, _, _| {}).unwrap();
    assert_eq!(run.clamped, 0);
    let h = depths(&sim.state());
    let exact = |x: f64| ritter_h(h0, (x - 10.0) / t);
    let kinks = [10.0 - c0 * t, 10.0 + 2.0 * c0 * t];
    let l1 = (0..nx)
        .map(|i| {
            let a = i as f64 * dx;
            (h[i] - cell_average(exact, a, a + dx, &kinks)).abs() * dx
        })
        .sum();
    let dam = (
        0.5 * (h[nx / 2 - 1] + h[nx / 2]),
        cell_average(exact, 10.0 - dx, 10.0 + dx, &kinks),
    );
    let xs = centres(0.0, dx, nx);
    let fronts = RITTER_LEVELS
        .iter()
        .map(|&l| {
            let x = last_crossing(&xs, &h, l).unwrap();
            (l, x, 10.0 + ritter_xi_of(h0, l) * t)
        })
        .collect();
    RitterRun {
        recon,
        nx,
        dx,
        steps: run.steps,
        l1,
        dam,
        fronts,
    }
}

const RITTER_NX: [usize; 4] = [100, 200, 400, 800];

/// First order and MUSCL (van Leer, the case's) at 100, 200, 400 and 800 cells, run once for
/// both Ritter tests.
fn ritter_runs() -> &'static [RitterRun] {
    static RUNS: OnceLock<Vec<RitterRun>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let mut v = Vec::new();
        for recon in [AnyRecon::FirstOrder, AnyRecon::VanLeer] {
            for nx in RITTER_NX {
                let r = ritter_run(recon, nx);
                eprintln!(
                    "ritter {:?} nx {:4} dx {:.4} m: {} steps, L1 {:.4e} m² = {:.3} h0 dx, dam \
                     h {:.5} (exact {:.5}) m, fronts [level, computed - exact in cells] {:?}",
                    r.recon,
                    r.nx,
                    r.dx,
                    r.steps,
                    r.l1,
                    r.l1 / r.dx,
                    r.dam.0,
                    r.dam.1,
                    r.fronts
                        .iter()
                        .map(|f| (f.0, ((f.1 - f.2) / r.dx * 100.0).round() / 100.0))
                        .collect::<Vec<_>>()
                );
                v.push(r);
            }
        }
        v
    })
}

fn ritter_of(recon: AnyRecon) -> Vec<&'static RitterRun> {
    ritter_runs().iter().filter(|r| r.recon == recon).collect()
}

/// An independent first-order scheme for the same problem, written here from the textbook: HLL
/// with Davis' wave speeds and the exact dry-front speeds u ± 2c, forward Euler, transmissive
/// ends, Courant number 0.3 (the case steps at 0.45, a line). It shares no code with the
/// solver; it tells what order a first-order scheme reaches on this problem at these grids.
fn reference_first_order_l1(nx: usize) -> f64 {
    let flux = |(hl, ql): (f64, f64), (hr, qr): (f64, f64)| -> [f64; 2] {
        if hl <= 0.0 && hr <= 0.0 {
            return [0.0; 2];
        }
        let u = |h: f64, q: f64| if h > 0.0 { q / h } else { 0.0 };
        let (ul, ur) = (u(hl, ql), u(hr, qr));
        let (cl, cr) = ((G * hl).sqrt(), (G * hr).sqrt());
        let sl = if hl <= 0.0 {
            ur - 2.0 * cr
        } else {
            (ul - cl).min(ur - cr)
        };
        let sr = if hr <= 0.0 {
            ul + 2.0 * cl
        } else {
            (ul + cl).max(ur + cr)
        };
        let fl = [ql, ql * ul + 0.5 * G * hl * hl];
        let fr = [qr, qr * ur + 0.5 * G * hr * hr];
        if sl >= 0.0 {
            fl
        } else if sr <= 0.0 {
            fr
        } else {
            let d = sr - sl;
            [
                (sr * fl[0] - sl * fr[0] + sl * sr * (hr - hl)) / d,
                (sr * fl[1] - sl * fr[1] + sl * sr * (qr - ql)) / d,
            ]
        }
    };
    let dx = 20.0 / nx as f64;
    let xs = centres(0.0, dx, nx);
    let mut h: Vec<f64> = xs
        .iter()
        .map(|&x| if x < 10.0 { 1.0 } else { 0.0 })
        .collect();
    let mut q = vec![0.0; nx];
    let mut t = 0.0;
    while t < 1.0 {
        let s = h
            .iter()
            .zip(&q)
            .filter(|(h, _)| **h > 0.0)
            .map(|(&h, &q)| (q / h).abs() + 2.0 * (G * h).sqrt())
            .fold(0.0, f64::max);
        let dt = (0.3 * dx / s).min(1.0 - t);
        let f: Vec<[f64; 2]> = (0..=nx)
            .map(|k| {
                let (l, r) = (k.saturating_sub(1), k.min(nx - 1));
                flux((h[l], q[l]), (h[r], q[r]))
            })
            .collect();
        for i in 0..nx {
            h[i] = (h[i] - dt / dx * (f[i + 1][0] - f[i][0])).max(0.0);
            q[i] = if h[i] > 1e-10 {
                q[i] - dt / dx * (f[i + 1][1] - f[i][1])
            } else {
                0.0
            };
        }
        t += dt;
    }
    let c0 = G.sqrt();
    (0..nx)
        .map(|i| {
            let a = i as f64 * dx;
            let e = cell_average(
                |x| ritter_h(1.0, x - 10.0),
                a,
                a + dx,
                &[10.0 - c0, 10.0 + 2.0 * c0],
            );
            (h[i] - e).abs() * dx
        })
        .sum()
}

/// The L1 error of h at t = 1 s falls at the order this solution allows, for first order and for
/// MUSCL, and MUSCL is the more accurate at every resolution.
///
/// The solution has a kink at the head of the rarefaction and a weak singularity at the dry
/// front, so no scheme exceeds first order in L1.
/// * MUSCL: order 1 is what it reaches; the band 0.8-1.3 (measured 1.04) allows the
///   pre-asymptotic wobble of four grids. Its error is also at most half a cell of the full depth,
///   L1 ≤ h0 Δx/2 (measured 0.32-0.34 h0 Δx): the error lives in a few cells at each kink and at
///   the front.
/// * First order: a monotone first-order scheme on a centred rarefaction that starts from a jump
///   has an L1 error ~ C Δx log(L/Δx), so the order observed on coarse grids is below 1 and
///   creeps up (measured 0.64, 0.67, 0.71 between successive grids, 0.67 fitted). The independent
///   first-order HLL code above shows the same (0.60, 0.63, 0.68): the solver's fitted order must
///   agree with it to 0.1 and lie in 0.5-1.0, and its errors with the reference's to 15% (both
///   forward Euler, at different Courant numbers and wave speeds; measured 0.3-7 %).
#[test]
fn ritter_dam_break_l1_error_falls_at_the_expected_order() {
    let first = ritter_of(AnyRecon::FirstOrder);
    let muscl = ritter_of(AnyRecon::VanLeer);
    let dx: Vec<f64> = first.iter().map(|r| r.dx).collect();
    let e1: Vec<f64> = first.iter().map(|r| r.l1).collect();
    let e2: Vec<f64> = muscl.iter().map(|r| r.l1).collect();
    let eref: Vec<f64> = RITTER_NX
        .iter()
        .map(|&n| reference_first_order_l1(n))
        .collect();
    let pairwise = |e: &[f64]| -> Vec<f64> { e.windows(2).map(|w| (w[0] / w[1]).log2()).collect() };
    let (p1, p2, pref) = (
        loglog_slope(&dx, &e1),
        loglog_slope(&dx, &e2),
        loglog_slope(&dx, &eref),
    );
    eprintln!(
        "ritter L1 (m²) at nx {RITTER_NX:?}: first order {} (order {p1:.3}, pairwise {:.3?}); \
         reference first-order HLL {} (order {pref:.3}, pairwise {:.3?}); MUSCL van Leer {} \
         (order {p2:.3}, pairwise {:.3?})",
        sci(&e1),
        pairwise(&e1),
        sci(&eref),
        pairwise(&eref),
        sci(&e2),
        pairwise(&e2)
    );
    assert!((0.8..=1.3).contains(&p2), "MUSCL order {p2}");
    assert!((0.5..=1.0).contains(&p1), "first order: order {p1}");
    assert!(
        (p1 - pref).abs() <= 0.1,
        "first order {p1}, reference {pref}"
    );
    for i in 0..dx.len() {
        assert!(
            e2[i] < e1[i],
            "nx {}: MUSCL {} first {}",
            RITTER_NX[i],
            e2[i],
            e1[i]
        );
        assert!(
            e2[i] <= 0.5 * dx[i],
            "nx {}: MUSCL L1 {}",
            RITTER_NX[i],
            e2[i]
        );
        let r = e1[i] / eref[i];
        assert!(
            (0.85..=1.15).contains(&r),
            "nx {}: first/reference {r}",
            RITTER_NX[i]
        );
    }
}

/// The depth at the dam and the front against Ritter's solution.
///
/// * Depth at the dam, x = 10 m (the mean of the two cells beside it against the exact mean over
///   the same two cells, 4h0/9 + O(Δx²)): the flow there is critical (u = c = 2c0/3), smooth, with
///   slope ∂h/∂x = −4c0/(9 g t). MUSCL must be within one cell's change of depth, |∂h/∂x| Δx
///   (measured 0.2 of it). First order smears the sonic point like the rest of the fan, with the
///   same log factor as its L1 error (measured 1.2, 1.4, 1.6, 1.8 cells' change): within 2.5.
/// * Front (MUSCL, the case's scheme): where the depth falls through 1 cm, against the exact
///   position 10 + (2c0 − (9 g · 0.01)^½) t, within 4 cells (measured 2.0-3.3 cells behind). The
///   thinner tip lags more, as it does for MUSCL-HLL schemes in general (an independent MUSCL-HLL
///   code written for this test's development gave the same lags to 0.2 cell: the limiter makes
///   the last wet cells first order and their velocity lags the front's 2c0): the 1e-6 m point
///   lags 0.46-0.96 m, but the lag must shrink at every refinement (the front converges), and no
///   depth above 1e-6 m may run ahead of the exact front 10 + 2c0 t (nothing outruns 2c0).
#[test]
fn ritter_dam_break_depth_at_the_dam_and_front_position() {
    let c0 = G.sqrt();
    let t = 1.0;
    let slope = 4.0 * c0 / (9.0 * G * t);
    for r in ritter_runs() {
        let cells = (r.dam.0 - r.dam.1).abs() / (slope * r.dx);
        let bound = match r.recon {
            AnyRecon::FirstOrder => 2.5,
            _ => 1.0,
        };
        eprintln!(
            "ritter {:?} nx {}: depth at the dam {:.5} m, exact {:.5} m (4h0/9 = {:.5}): off by \
             {cells:.2} cells' change of depth (bound {bound})",
            r.recon,
            r.nx,
            r.dam.0,
            r.dam.1,
            4.0 / 9.0
        );
        assert!((r.dam.1 - 4.0 / 9.0).abs() < 1e-3);
        assert!(cells <= bound, "{:?} nx {}: {cells} cells", r.recon, r.nx);
    }
    let muscl = ritter_of(AnyRecon::VanLeer);
    let front = 10.0 + 2.0 * c0 * t;
    let mut tip_lag = Vec::new();
    for r in &muscl {
        let (_, x1, e1) = r.fronts[0];
        let (_, x6, _) = r.fronts[2];
        eprintln!(
            "ritter MUSCL nx {}: h = 1 cm at {x1:.3} m (exact {e1:.3}, {:.2} cells), h = 1e-6 m at \
             {x6:.3} m, exact front {front:.3} m: tip lag {:.3} m",
            r.nx,
            (x1 - e1) / r.dx,
            front - x6
        );
        assert!((x1 - e1).abs() <= 4.0 * r.dx, "nx {}: {x1} vs {e1}", r.nx);
        assert!(x6 <= front, "nx {}: 1e-6 m at {x6} beyond {front}", r.nx);
        tip_lag.push(front - x6);
    }
    assert!(
        tip_lag.windows(2).all(|w| w[1] < w[0]),
        "tip lags {tip_lag:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// 3. Granular dam break on an incline (Mangeney et al. 2000)

/// What a granular-incline run gave at one observation time.
#[derive(Debug, Clone)]
struct InclineObs {
    dx: f64,
    t: f64,
    /// Position where h falls through 1 cm, computed and exact (m).
    front: (f64, f64),
    /// Mean and largest |h − exact| over −c0 ≤ ξ ≤ 1.5 c0 (m).
    h_err: (f64, f64),
    /// Mean and largest |u − exact| there (m/s).
    u_err: (f64, f64),
    /// ξ/c0 where the largest depth and velocity errors are.
    worst_at: (f64, f64),
    /// Where h falls through 1e-6 m (the tip) and the exact front x_d + 2c0 t + a t²/2 (m).
    tip: (f64, f64),
}

/// Runs a 1-D scene to each of `times`, returning its depth profile there and the first Δt.
fn profiles(sc: &Scene, times: &[f64]) -> (Vec<Vec<Cell<f64>>>, f64) {
    let mut sim = HostSim::from_scene(sc).unwrap();
    let (mut t, mut out, mut dt1) = (0.0, Vec::new(), 0.0);
    for &t_obs in times {
        let run = run_to(&mut sim, t, t_obs, sc.run.dt_max, MAX_STEPS, |_, _, _| {}).unwrap();
        assert_eq!(run.clamped, 0);
        if t == 0.0 {
            dt1 = run.dts[0];
        }
        t = t_obs;
        out.push(sim.state());
    }
    (out, dt1)
}

/// The granular-incline case at cell size `dx` over the same 100 m, observed at 1 and 2.5 s, and
/// the front errors of the same dam break on a flat frictionless bed (the same solution in the
/// frame moving with the mass, without static faces) at the same grid, for the lag.
fn incline_run(dx: f64) -> (Vec<InclineObs>, f64, Vec<f64>) {
    let h0 = 1.0;
    let c0 = (G * h0).sqrt();
    let d = std::f64::consts::PI / 180.0;
    let a = G * ((30.0 * d).tan() - (20.0 * d).tan());
    let mut sc = scene("granular-incline");
    let nx = (100.0 / dx).round() as usize;
    sc.grid.nx = nx;
    sc.grid.dx = dx;
    let times = [1.0, 2.5];
    let (states, dt1) = profiles(&sc, &times);
    let xs = centres(sc.grid.x0, dx, nx);
    let obs = states
        .iter()
        .zip(times)
        .map(|(cells, t)| {
            let h = depths(cells);
            let shift = 20.0 + a * t * t / 2.0;
            let front = (
                last_crossing(&xs, &h, 0.01).unwrap(),
                shift + ritter_xi_of(h0, 0.01) * t,
            );
            let (mut sh, mut mh, mut su, mut mu, mut n) = (0.0, 0.0f64, 0.0, 0.0f64, 0);
            let mut worst_at = (0.0, 0.0);
            for (i, &x) in xs.iter().enumerate() {
                let xi = (x - shift) / t;
                if (-c0..=1.5 * c0).contains(&xi) {
                    let lo = x - dx / 2.0;
                    let eh = cell_average(
                        |x| ritter_h(h0, (x - shift) / t),
                        lo,
                        lo + dx,
                        &[shift - c0 * t],
                    );
                    let eu = 2.0 * (xi + c0) / 3.0 + a * t;
                    let (dh, du) = ((h[i] - eh).abs(), (cells[i].hu / h[i] - eu).abs());
                    sh += dh;
                    su += du;
                    if dh > mh {
                        (mh, worst_at.0) = (dh, xi / c0);
                    }
                    if du > mu {
                        (mu, worst_at.1) = (du, xi / c0);
                    }
                    n += 1;
                }
            }
            InclineObs {
                dx,
                t,
                front,
                h_err: (sh / n as f64, mh),
                u_err: (su / n as f64, mu),
                worst_at,
                tip: (last_crossing(&xs, &h, 1e-6).unwrap(), shift + 2.0 * c0 * t),
            }
        })
        .collect();
    // The same dam break on a flat frictionless bed: the Ritter case on the incline's grid, with
    // its reservoir and the same scheme.
    let mut flat = scene("ritter-dam-break");
    flat.grid = sc.grid;
    flat.numerics = sc.numerics;
    flat.releases = sc.releases.clone();
    flat.probes.clear();
    let (flat_states, _) = profiles(&flat, &times);
    let flat_err = flat_states
        .iter()
        .zip(times)
        .map(|(cells, t)| {
            let x = last_crossing(&xs, &depths(cells), 0.01).unwrap();
            x - (20.0 + ritter_xi_of(h0, 0.01) * t)
        })
        .collect();
    (obs, dt1, flat_err)
}

/// Front position, depth profile and velocity in the rarefaction fan against Mangeney et al.'s
/// solution at t = 1 and 2.5 s, at the case's Δx = 0.1 m and at 0.05 m.
///
/// Tolerances, with Δx and the fan's own gradients ∂h/∂x ≤ 6c0/(9 g t), ∂u/∂x = 2/(3t):
/// * Front (h = 1 cm against x_d + (2c0 − (9 g · 0.01)^½) t + a t²/2): the dry front is where
///   MUSCL falls back to first order and lags; on Ritter's problem (the same solution in the
///   moving frame) the same scheme lags up to 5 cells at this depth: within 6 cells (measured
///   2.3-5.0), and closer at the finer grid. The tip (1e-6 m) lags 0.5-1.2 m as on Ritter's
///   problem, but never runs ahead of x_d + 2c0 t + a t²/2.
/// * The static faces (kernel/src/fv/ops.rs) make a mass released from rest move its mass one
///   step after its momentum: a delay of Δt₁ that moves the front back by at most (2c0 + a t) Δt₁
///   (0.4-0.55 cells here). It is quantified against the flat frictionless dam break on the same
///   grid (no friction law, so no static faces), whose front error must agree with the incline's
///   within one cell (measured: 0.09-0.52 cells, of either sign: the lag does not show above the
///   scheme's own front error).
/// * Depth: mean error ≤ ½ Δx max|∂h/∂x| (measured 0.23-0.28 of it). The largest error sits at
///   the kink at the tail of the fan (ξ = −c0), which numerical diffusion ν ~ c0 Δx/2 rounds
///   over a width (ν t)^½: it scales as Δx^½ (measured: 1.50e-2 → 1.06e-2 m at 2.5 s, a factor
///   √2), so it is bounded by ½ [∂h/∂x] (c0 Δx t)^½, [∂h/∂x] = 6c0/(9 g t) the jump of the slope
///   there (measured 0.40-0.43 of it).
/// * Velocity: mean error ≤ Δx ∂u/∂x (measured 0.40-0.48 of it), largest ≤ ½ [∂u/∂x]
///   (c0 Δx t)^½ as for the depth (measured 0.40-0.59; at the kink except at Δx = 0.1 m, 1 s,
///   where it sits at the thin end of the region, ξ = 1.47 c0).
/// * Convergence: halving Δx divides the mean errors by at least 1.6 (first order: 2, less the
///   log factor of Ritter's problem; measured 1.95-2.11).
#[test]
fn granular_dam_break_on_an_incline_matches_mangeney() {
    let c0 = G.sqrt();
    let d = std::f64::consts::PI / 180.0;
    let a = G * ((30.0 * d).tan() - (20.0 * d).tan());
    let mut all = Vec::new();
    for dx in [0.1, 0.05] {
        let (obs, dt1, flat_err) = incline_run(dx);
        for (o, fe) in obs.iter().zip(&flat_err) {
            let t = o.t;
            let (hx, ux) = (6.0 * c0 / (9.0 * G * t), 2.0 / (3.0 * t));
            let kink = (c0 * dx * t).sqrt();
            let ferr = o.front.0 - o.front.1;
            let lag = (2.0 * c0 + a * t) * dt1;
            eprintln!(
                "incline dx {dx} t {t}: front (1 cm) {:.3} m, exact {:.3} m ({:.2} cells; flat \
                 bed {:.2} cells; static-face lag bound {lag:.3} m = {:.2} cells, first dt \
                 {dt1:.2e} s); tip (1e-6 m) {:.3} m, exact front {:.3} m; h error mean {:.2e} m \
                 ({:.2} dx|h_x|) max {:.2e} m ({:.2} of the kink bound, at xi = {:.2} c0); u error \
                 mean {:.2e} m/s ({:.2} dx u_x) max {:.2e} m/s ({:.2} of the kink bound, at xi = \
                 {:.2} c0)",
                o.front.0,
                o.front.1,
                ferr / dx,
                fe / dx,
                lag / dx,
                o.tip.0,
                o.tip.1,
                o.h_err.0,
                o.h_err.0 / (dx * hx),
                o.h_err.1,
                o.h_err.1 / (0.5 * hx * kink),
                o.worst_at.0,
                o.u_err.0,
                o.u_err.0 / (dx * ux),
                o.u_err.1,
                o.u_err.1 / (0.5 * ux * kink),
                o.worst_at.1
            );
            assert!(o.tip.0 <= o.tip.1, "dx {dx} t {t}: tip {:?}", o.tip);
            assert!(ferr.abs() <= 6.0 * dx, "dx {dx} t {t}: front {ferr} m");
            assert!(
                (ferr - fe).abs() <= dx,
                "dx {dx} t {t}: {ferr} vs flat {fe}"
            );
            assert!(o.h_err.0 <= 0.5 * dx * hx, "dx {dx} t {t}: {:?}", o.h_err);
            assert!(o.h_err.1 <= 0.5 * hx * kink, "dx {dx} t {t}: {:?}", o.h_err);
            assert!(o.u_err.0 <= dx * ux, "dx {dx} t {t}: {:?}", o.u_err);
            assert!(o.u_err.1 <= 0.5 * ux * kink, "dx {dx} t {t}: {:?}", o.u_err);
        }
        all.extend(obs);
    }
    for k in 0..2 {
        let (c, f) = (&all[k], &all[k + 2]);
        assert_eq!((c.t, c.dx, f.dx), (f.t, 0.1, 0.05));
        let (rh, ru) = (c.h_err.0 / f.h_err.0, c.u_err.0 / f.u_err.0);
        eprintln!(
            "incline t {}: halving dx divides the mean errors by {rh:.2} (h), {ru:.2} (u)",
            c.t
        );
        assert!(rh >= 1.6 && ru >= 1.6, "t {}: {rh} {ru}", c.t);
        assert!(
            (f.front.0 - f.front.1).abs() < (c.front.0 - c.front.1).abs(),
            "t {}: the front error does not shrink",
            c.t
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Granular mass released on a slope, stopping on the floor

/// What the granular-stop run recorded.
#[derive(Debug, Clone)]
struct StopRun {
    label: &'static str,
    dx: f64,
    x_break: f64,
    t_end: f64,
    h_dry: f64,
    steps: usize,
    clamped: u64,
    /// Largest |V(t) − V(0)|/V(0) over every step.
    worst_dv: f64,
    /// Smallest depth of any cell at any step (m).
    min_h: f64,
    /// Largest x of a cell with h > h_dry at any time (m).
    reach: f64,
    /// Time and step from which every cell had zero momentum up to the end, if any.
    rest_since: Option<(f64, usize)>,
    /// Steps after the first at-rest state at which the state differed from it.
    changed_after_rest: usize,
    /// How many times the mass, having been at rest, moved again.
    restarts: usize,
    /// Largest |u| in the last second (m/s).
    late_speed: f64,
    /// The final state.
    cells: Vec<Cell<f64>>,
}

fn stop_run(label: &'static str, sc: &Scene) -> StopRun {
    let mut sim = HostSim::from_scene(sc).unwrap();
    let v0 = sim.volume();
    let dx = sc.grid.dx;
    let x_break = match sc.terrain {
        talus_host::scene::Terrain::SlopeToFlat { x_break, .. } => x_break,
        _ => panic!("granular-stop has a slope-to-flat terrain"),
    };
    let t_end = sc.run.t_end;
    let mut rec = StopRun {
        label,
        dx,
        x_break,
        t_end,
        h_dry: sc.numerics.h_dry,
        steps: 0,
        clamped: 0,
        worst_dv: 0.0,
        min_h: f64::INFINITY,
        reach: 0.0,
        rest_since: None,
        changed_after_rest: 0,
        restarts: 0,
        late_speed: 0.0,
        cells: Vec::new(),
    };
    let mut first_rest: Option<Vec<Cell<f64>>> = None;
    let mut step = 0;
    let run = run_to(&mut sim, 0.0, t_end, sc.run.dt_max, MAX_STEPS, |s, t, _| {
        step += 1;
        let cells = s.state();
        rec.worst_dv = rec.worst_dv.max(((s.volume() - v0) / v0).abs());
        for (i, c) in cells.iter().enumerate() {
            rec.min_h = rec.min_h.min(c.h);
            if c.h > rec.h_dry {
                rec.reach = rec.reach.max((i as f64 + 0.5) * dx);
            }
        }
        if t > t_end - 1.0 {
            rec.late_speed = rec.late_speed.max(max_speed(&cells));
        }
        let resting = at_rest(&cells);
        match (&first_rest, resting) {
            (None, true) => first_rest = Some(cells.clone()),
            (Some(r0), _) if *r0 != cells => rec.changed_after_rest += 1,
            _ => {}
        }
        match (rec.rest_since, resting) {
            (None, true) => rec.rest_since = Some((t, step)),
            (Some(_), false) => {
                rec.rest_since = None;
                rec.restarts += 1;
            }
            _ => {}
        }
    })
    .unwrap();
    rec.steps = run.steps;
    rec.clamped = run.clamped;
    rec.cells = sim.state();
    eprintln!(
        "{label}: {} steps to {t_end} s; max |dV/V| {:.2e}; min h {:e}; reach {:.3} m; at rest \
         since {:?} (changed after first rest: {} steps, restarts {}); max |u| in the last second \
         {:.3e} m/s",
        rec.steps,
        rec.worst_dv,
        rec.min_h,
        rec.reach,
        rec.rest_since,
        rec.changed_after_rest,
        rec.restarts,
        rec.late_speed
    );
    rec
}

/// The canonical case (granular: K active/passive, eq. 41).
fn stop_granular() -> &'static StopRun {
    static RUN: OnceLock<StopRun> = OnceLock::new();
    RUN.get_or_init(|| stop_run("granular-stop", &scene("granular-stop")))
}

/// The same with an isotropic K = 1 and the same Coulomb friction (the `coulomb` material).
fn stop_fixed_k() -> &'static StopRun {
    static RUN: OnceLock<StopRun> = OnceLock::new();
    RUN.get_or_init(|| stop_run("granular-stop, K = 1", &fixed_k(scene("granular-stop"))))
}

/// A granular scene's material replaced by the isotropic Coulomb material of the same bed
/// friction (K = 1, as in Mangeney et al. 2000).
fn fixed_k(mut sc: Scene) -> Scene {
    let Material::Granular {
        phi_bed_deg,
        g,
        density,
        ..
    } = sc.material
    else {
        panic!("not a granular scene")
    };
    sc.material = Material::Coulomb {
        k: 1.0,
        phi_bed_deg,
        g,
        density,
    };
    sc
}

/// Volume between walls and depths never negative.
///
/// Walls: every mass flux leaves one cell and enters its neighbour, so V is constant up to the
/// rounding of the depth updates, ~ε per wet cell and step, which mostly cancels (measured
/// 1.8e-15 over 3284 steps): |V(t) − V(0)|/V(0) < 1e-13 at every step (the bound). The
/// hydrostatic reconstruction keeps h ≥ 0 under the CFL condition: min h ≥ 0 exactly and no
/// cell ever clamped.
fn check_conservation(r: &StopRun) {
    assert!(r.worst_dv < 1e-13, "{}: dV/V {:e}", r.label, r.worst_dv);
    assert!(r.min_h >= 0.0, "{}: min h {}", r.label, r.min_h);
    assert_eq!(r.clamped, 0, "{}", r.label);
}

/// Runs out, stops, stays stopped, deposit on the floor.
///
/// * Runs out: the mass, released between 2 and 4 m, reaches beyond the toe x_break = 10 m by
///   more than a metre.
/// * Stops: the Coulomb threshold (Lie-split friction) stops a cell exactly, so from some time
///   on every cell has exactly zero momentum; it must be reached at least one second before
///   t_end so that holding is tested over hundreds of steps.
/// * Stays stopped: from the first moment at rest the state is bit-identical at every later step
///   (static faces carry no mass flux, friction cancels the momentum the pressure gives): any
///   change at all is a failure.
/// * Deposit: on the floor, its centre of mass beyond the toe and ≥ 90% of the volume at
///   x > x_break. A wedge may rest against the toe on the slope (friction tan 28° can hold a
///   surface that thickens towards the toe), but nothing more than a dry film (h ≤ h_dry, which
///   carries no velocity by design) may stay further than 1 m up the slope.
fn check_stop(r: &StopRun) {
    let v: f64 = r.cells.iter().map(|c| c.h).sum();
    let xs = centres(0.0, r.dx, r.cells.len());
    let on_floor: f64 = r
        .cells
        .iter()
        .zip(&xs)
        .filter(|(_, x)| **x > r.x_break)
        .map(|(c, _)| c.h)
        .sum();
    let centre = r.cells.iter().zip(&xs).map(|(c, x)| c.h * x).sum::<f64>() / v;
    let upslope = r
        .cells
        .iter()
        .zip(&xs)
        .filter(|(_, x)| **x < r.x_break - 1.0)
        .map(|(c, _)| c.h)
        .fold(0.0, f64::max);
    eprintln!(
        "{}: deposit centre of mass {centre:.3} m, {:.2}% of the volume on the floor, max h \
         further than 1 m up the slope {upslope:e} m",
        r.label,
        100.0 * on_floor / v
    );
    assert!(r.reach > r.x_break + 1.0, "{}: reach {}", r.label, r.reach);
    let Some((t_rest, _)) = r.rest_since else {
        panic!(
            "{}: never at rest: max |u| in the last second {:.3e} m/s",
            r.label, r.late_speed
        )
    };
    assert!(
        t_rest <= r.t_end - 1.0,
        "{}: at rest only from {t_rest} s",
        r.label
    );
    assert_eq!(r.restarts, 0, "{}: moved again after stopping", r.label);
    assert_eq!(
        r.changed_after_rest, 0,
        "{}: changed after stopping",
        r.label
    );
    assert!(centre > r.x_break, "{}: centre {centre}", r.label);
    assert!(on_floor >= 0.9 * v, "{}: {on_floor} of {v}", r.label);
    assert!(
        upslope <= r.h_dry,
        "{}: {upslope} m left on the slope",
        r.label
    );
}

#[test]
fn granular_stop_conserves_volume_and_depths_stay_non_negative() {
    check_conservation(stop_granular());
}

#[test]
fn granular_stop_runs_out_stops_and_stays_stopped() {
    check_stop(stop_granular());
}

/// The control: the same checks with K = 1, isolating the earth-pressure switch.
#[test]
fn granular_stop_with_fixed_k_runs_out_stops_stays_stopped_and_conserves_volume() {
    let r = stop_fixed_k();
    check_conservation(r);
    check_stop(r);
}

// ---------------------------------------------------------------------------------------------
// 5. Collapse of a granular cylinder

/// What a cylinder run showed at one time.
#[derive(Debug, Clone, Copy)]
struct CylinderObs {
    t: f64,
    /// Largest |h(i, j) − h(n−1−i, j)|, |h(i, j) − h(i, n−1−j)|, |h(i, j) − h(j, i)| (m).
    mirror_x: f64,
    mirror_y: f64,
    diagonal: f64,
    /// Largest depth difference among cells at the same radius (`radius_classes`) (m).
    radial_spread: f64,
    /// Largest change of depth from a cell to its neighbour along x or y (m).
    steepest: f64,
    /// Radius where h falls through 1 mm along the row next to the centre and along the
    /// diagonal i = j (m).
    front_axis: f64,
    front_diagonal: f64,
    /// Largest depth in the cells along the walls (m).
    at_walls: f64,
}

/// Symmetry and rest of one cylinder run.
#[derive(Debug, Clone)]
struct CylinderRun {
    label: &'static str,
    dx: f64,
    t_end: f64,
    obs: Vec<CylinderObs>,
    rest_since: Option<f64>,
    changed_after_rest: usize,
    late_speed: f64,
}

/// The observation times (s).
const CYL_TIMES: [f64; 4] = [0.25, 0.5, 1.0, 2.0];

/// The cylinder-collapse case on a 9 m × 9 m grid of 120 × 120 cells (Δx = 7.5 cm), the cylinder
/// in its centre: the case's 6 m domain is smaller than the deposit (which reaches ~3.3 m from
/// the centre with K active/passive and ~4.1 m with K = 1), and walls would break the radial
/// symmetry. Same cost as the case's grid.
fn cylinder_scene() -> Scene {
    scene("cylinder-collapse")
}

fn cylinder_obs(t: f64, cells: &[Cell<f64>], n: usize, dx: f64) -> CylinderObs {
    let h = depths(cells);
    let (mirror_x, mirror_y, diagonal) = symmetry_errors(&h, n);
    let mut radial_spread = 0.0f64;
    for (_, idx) in radius_classes(n) {
        let hi = idx.iter().map(|&k| h[k]).fold(f64::MIN, f64::max);
        let lo = idx.iter().map(|&k| h[k]).fold(f64::MAX, f64::min);
        radial_spread = radial_spread.max(hi - lo);
    }
    let (mut steepest, mut at_walls) = (0.0f64, 0.0f64);
    for j in 0..n {
        for i in 0..n {
            let c = h[j * n + i];
            if i + 1 < n {
                steepest = steepest.max((h[j * n + i + 1] - c).abs());
            }
            if j + 1 < n {
                steepest = steepest.max((h[(j + 1) * n + i] - c).abs());
            }
            if i == 0 || j == 0 || i == n - 1 || j == n - 1 {
                at_walls = at_walls.max(c);
            }
        }
    }
    let r: Vec<f64> = (0..n)
        .map(|k| ((k as f64 + 0.5) - n as f64 / 2.0) * dx)
        .collect();
    let row: Vec<f64> = (0..n).map(|i| h[(n / 2) * n + i]).collect();
    let diag: Vec<f64> = (0..n).map(|i| h[i * n + i]).collect();
    CylinderObs {
        t,
        mirror_x,
        mirror_y,
        diagonal,
        radial_spread,
        steepest,
        front_axis: last_crossing(&r, &row, 1e-3).unwrap_or(0.0),
        front_diagonal: last_crossing(&r, &diag, 1e-3).unwrap_or(0.0) * 2f64.sqrt(),
        at_walls,
    }
}

fn cylinder_run(label: &'static str, sc: &Scene) -> CylinderRun {
    let mut sim = HostSim::from_scene(sc).unwrap();
    let (n, ny) = sim.size();
    assert_eq!(n, ny);
    let dx = sc.grid.dx;
    let mut obs = vec![cylinder_obs(0.0, &sim.state(), n, dx)];
    let (mut t, mut rest_since, mut first_rest) = (0.0, None, None::<Vec<Cell<f64>>>);
    let (mut changed, mut late) = (0, 0.0f64);
    let t_end = sc.run.t_end;
    for t_obs in CYL_TIMES {
        let run = run_to(&mut sim, t, t_obs, sc.run.dt_max, MAX_STEPS, |s, tt, _| {
            let cells = s.state();
            let resting = at_rest(&cells);
            match (&first_rest, resting) {
                (None, true) => first_rest = Some(cells.clone()),
                (Some(r0), _) if *r0 != cells => changed += 1,
                _ => {}
            }
            match (rest_since, resting) {
                (None, true) => rest_since = Some(tt),
                (Some(_), false) => rest_since = None,
                _ => {}
            }
            if tt > t_end - 0.5 {
                late = late.max(max_speed(&cells));
            }
        })
        .unwrap();
        assert_eq!(run.clamped, 0);
        t = t_obs;
        obs.push(cylinder_obs(t, &sim.state(), n, dx));
    }
    assert_eq!(t, t_end);
    for o in &obs {
        eprintln!(
            "{label} t {:.2}: mirror x {:.2e} y {:.2e} diagonal {:.2e} m; radial spread {:.2e} m \
             = {:.2} of the steepest one-cell change {:.2e} m; front radius (1 mm) axis {:.3} \
             diagonal {:.3} m ({:.2} cells apart); max h at the walls {:.1e} m",
            o.t,
            o.mirror_x,
            o.mirror_y,
            o.diagonal,
            o.radial_spread,
            o.radial_spread / o.steepest,
            o.steepest,
            o.front_axis,
            o.front_diagonal,
            (o.front_diagonal - o.front_axis).abs() / dx,
            o.at_walls
        );
    }
    eprintln!(
        "{label}: at rest since {rest_since:?} s (changed after first rest: {changed} steps), max \
         |u| in the last 0.5 s {late:.3e} m/s"
    );
    CylinderRun {
        label,
        dx,
        t_end,
        obs,
        rest_since,
        changed_after_rest: changed,
        late_speed: late,
    }
}

fn cylinder_granular() -> &'static CylinderRun {
    static RUN: OnceLock<CylinderRun> = OnceLock::new();
    RUN.get_or_init(|| cylinder_run("cylinder", &cylinder_scene()))
}

fn cylinder_fixed_k() -> &'static CylinderRun {
    static RUN: OnceLock<CylinderRun> = OnceLock::new();
    RUN.get_or_init(|| cylinder_run("cylinder, K = 1", &fixed_k(cylinder_scene())))
}

/// Symmetry of the depth on the grid, at t = 0, 0.25, 0.5, 1 and 2 s.
///
/// * Mirror symmetry about x = 4.5 m and y = 4.5 m: exact in exact arithmetic; in floating point
///   the mirrored cell's sums are formed in another order (its west face is the other's east
///   face), so each step may differ by ulps (measured ≤ 2.2e-16 m with K = 1, for h ≤ 1 m). A
///   stable scheme keeps such differences at rounding level: bound 1e-12 m, ~5000 ulps of h0,
///   which fails only if something amplifies rounding. The active/passive switch does, a
///   little: K jumps where a cell's velocity difference changes sign, so an ulp between mirror
///   cells at a switching point becomes a difference of K (measured 8.4e-13 m at t = 0.5 s).
/// * Symmetry about the diagonal: the y sweep is the x sweep's code on the transposed state and
///   the two are added as gx + gy (commutative in IEEE arithmetic), dt from each cell's
///   max(s_w, s_e)/Δx + max(s_s, s_n)/Δy likewise: transposition is exact, so the bound is 0.
/// * Radial symmetry: the Cartesian fluxes carry the profile at slightly different speeds along
///   the axes and the diagonals, an anisotropy of O(Δx). Cells at the same distance from the
///   centre but at different angles (the exact ties of `radius_classes`) must differ by less than
///   the steepest change of depth between neighbouring cells, i.e. the profile is displaced by
///   less than one cell between directions (measured ≤ 0.68 of it with K = 1, 0.73 with the
///   switch); the front (h = 1 mm) along an axis and along a diagonal within 2 cells (measured
///   ≤ 1.64 cells at 2 s with K = 1, 1.38 with the switch: ~3% of the runout).
/// * The premise: the mass does not reach the walls. The dry-bed front of the Riemann solvers
///   runs ahead of the deposit as a film thinning towards h_dry = 1e-10 m, and such a film may
///   touch the walls (measured ≤ 1.7e-10 m with K = 1); what must hold is that the walls reflect
///   nothing into the deposit: h ≤ 1 µm in every wall cell, whose pressure g h²/2 is 1e-12 of the
///   deposit's.
fn check_symmetry(r: &CylinderRun) {
    const WALL_FILM: f64 = 1e-6;
    for o in &r.obs {
        let (l, t) = (r.label, o.t);
        assert!(
            o.at_walls <= WALL_FILM,
            "{l} t {t}: {} m at the walls",
            o.at_walls
        );
        assert!(
            o.mirror_x <= 1e-12 && o.mirror_y <= 1e-12,
            "{l} t {t}: mirror {:e} {:e}",
            o.mirror_x,
            o.mirror_y
        );
        assert_eq!(o.diagonal, 0.0, "{l} t {t}: diagonal");
        assert!(
            o.radial_spread <= o.steepest,
            "{l} t {t}: radial spread {} > {}",
            o.radial_spread,
            o.steepest
        );
        assert!(
            (o.front_axis - o.front_diagonal).abs() <= 2.0 * r.dx,
            "{l} t {t}: fronts {} {}",
            o.front_axis,
            o.front_diagonal
        );
    }
}

/// Comes to rest: every cell exactly zero momentum by 1.5 s at the latest (K = 1: measured 1.31
/// s), and the state bit-identical from then on (see the granular-stop test).
fn check_rest(r: &CylinderRun) {
    let Some(t) = r.rest_since else {
        panic!(
            "{}: not at rest at {} s: max |u| in the last 0.5 s {:.3e} m/s",
            r.label, r.t_end, r.late_speed
        )
    };
    assert!(t <= r.t_end - 0.5, "{}: at rest only from {t} s", r.label);
    assert_eq!(
        r.changed_after_rest, 0,
        "{}: changed after stopping",
        r.label
    );
}

#[test]
fn cylinder_collapse_keeps_its_symmetry() {
    check_symmetry(cylinder_granular());
}

#[test]
fn cylinder_collapse_comes_to_rest() {
    check_rest(cylinder_granular());
}

/// The control: the same checks with K = 1, isolating the earth-pressure switch.
#[test]
fn cylinder_collapse_with_fixed_k_keeps_its_symmetry_and_comes_to_rest() {
    let r = cylinder_fixed_k();
    check_symmetry(r);
    check_rest(r);
}

// ---------------------------------------------------------------------------------------------
// 6. Kernel f32 against host f64

fn max_dh(a: &[Cell<f32>], b: &[Cell<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (f64::from(x.h) - y.h).abs())
        .fold(0.0, f64::max)
}

const EPS32: f64 = f32::EPSILON as f64;

/// Ritter's case on the kernel's `Grid<f32, 200, 1>` against the host in f64 on the same 200
/// cells, to t = 1 s, two ways: each with its own CFL steps to the same end time, and both with
/// the same fixed Δt below either's CFL limit (checked: no step was shortened).
///
/// Bound: a stable scheme accumulates the rounding of each step at most linearly, so after N
/// steps |h32 − h64| ≤ N ε32 h0 and |V32 − V64|/V ≤ (N + nx) ε32 (the f32 volume sum adds up to
/// nx roundings). Measured: growth factors of 2-5 ε32, against N ≈ 200-300.
#[test]
fn kernel_f32_ritter_against_host_f64() {
    let mut sc = scene("ritter-dam-break");
    sc.grid.nx = 200;
    sc.grid.dx = 0.1;
    sc.probes.clear();
    let built = sc.build(Path::new(".")).unwrap();
    let h0 = 1.0;
    let mut k = kernel_sim::<f32, 200, 1>(&built).unwrap();
    let mut k_fixed = k.clone();
    let mut h = HostSim::from_built(built);
    let mut h_fixed = h.clone();
    let rh = run_to(&mut h, 0.0, 1.0, sc.run.dt_max, MAX_STEPS, |_, _, _| {}).unwrap();
    let rk = run_to(
        &mut k,
        0.0,
        1.0f32,
        sc.run.dt_max as f32,
        MAX_STEPS,
        |_, _, _| {},
    )
    .unwrap();
    let (dh, dv) = (
        max_dh(&k.state(), &h.state()),
        (f64::from(k.volume()) - h.volume()).abs() / h.volume(),
    );
    eprintln!(
        "ritter f32 kernel vs f64 host, own CFL steps ({} f32, {} f64) to t = 1 s: max |dh| \
         {dh:.2e} m = {:.1} eps32 h0, |dV|/V {dv:.2e} = {:.1} eps32",
        rk.steps,
        rh.steps,
        dh / (EPS32 * h0),
        dv / EPS32
    );
    let n = rh.steps.max(rk.steps) as f64;
    assert!(dh <= n * EPS32 * h0, "{dh:e}");
    assert!(dv <= (n + 200.0) * EPS32, "{dv:e}");
    // The same fixed step for both, 0.9 of the smallest CFL step the host took.
    let min_dt = rh.dts.iter().copied().fold(f64::MAX, f64::min);
    let steps = (1.0 / (0.9 * min_dt)).ceil() as usize;
    let dt = 1.0 / steps as f64;
    let r64 = run_with_steps(&mut h_fixed, 0.0, &vec![dt; steps]).unwrap();
    let r32 = run_with_steps(&mut k_fixed, 0.0, &vec![dt as f32; steps]).unwrap();
    let short64 = r64.iter().filter(|r| r.dt != dt).count();
    let short32 = r32.iter().filter(|r| r.dt != dt as f32).count();
    let (dh, dv) = (
        max_dh(&k_fixed.state(), &h_fixed.state()),
        (f64::from(k_fixed.volume()) - h_fixed.volume()).abs() / h_fixed.volume(),
    );
    eprintln!(
        "ritter f32 vs f64, {steps} fixed steps of {dt:.4e} s (shortened by the CFL condition: \
         f64 {short64}, f32 {short32}): max |dh| {dh:.2e} m = {:.1} eps32 h0, |dV|/V {dv:.2e} = \
         {:.1} eps32",
        dh / (EPS32 * h0),
        dv / EPS32
    );
    assert_eq!((short64, short32), (0, 0));
    assert!(dh <= steps as f64 * EPS32 * h0, "{dh:e}");
    assert!(dv <= (steps + 200) as f64 * EPS32, "{dv:e}");
}

/// The lake at rest on the kernel's `Grid<f32, 60, 40>` against the host in f64, to the case's
/// t_end = 5 s.
///
/// The f32 lake is balanced to f32 rounding. Each step leaves a residual velocity of about an ulp
/// of g Δt, and for a state at rest it is the same residual every step (it does not average
/// out), so after N steps |u| ≲ N ε g Δt (measured: 0.83 of it in f32, 1.1 of N ε64 g Δt in f64):
/// bound 4 N ε32 g Δt_max (2.3e-5 m/s). Depths: the f32 state starts within ½ ulp of the f64 one
/// and moves by rounding only: |h32 − h64| ≤ N ε32 h_max; volume (N + cells) ε32 as for Ritter.
#[test]
fn kernel_f32_lake_against_host_f64() {
    let sc = scene("lake-at-rest");
    let built = sc.build(Path::new(".")).unwrap();
    let mut k = kernel_sim::<f32, 60, 40>(&built).unwrap();
    let mut h = HostSim::from_built(built);
    let h_max = h.state().iter().map(|c| c.h).fold(0.0, f64::max);
    let rh = run_to(
        &mut h,
        0.0,
        sc.run.t_end,
        sc.run.dt_max,
        MAX_STEPS,
        |_, _, _| {},
    )
    .unwrap();
    let mut u32max = 0.0f64;
    let rk = run_to(
        &mut k,
        0.0,
        sc.run.t_end as f32,
        sc.run.dt_max as f32,
        MAX_STEPS,
        |s, _, _| {
            for c in s.state() {
                if c.h > 0.0 {
                    u32max = u32max.max(f64::from((c.hu / c.h).abs().max((c.hv / c.h).abs())));
                }
            }
        },
    )
    .unwrap();
    let dh = max_dh(&k.state(), &h.state());
    let dv = (f64::from(k.volume()) - h.volume()).abs() / h.volume();
    let dt = rh.dts.iter().copied().fold(0.0, f64::max);
    let n = rh.steps.max(rk.steps) as f64;
    eprintln!(
        "lake f32 kernel vs f64 host ({} f32 steps, {} f64 steps): f32 max |u|,|v| {u32max:.2e} \
         m/s (bound {:.2e}), max |dh| {dh:.2e} m = {:.1} eps32 h_max, |dV|/V {dv:.2e}",
        rk.steps,
        rh.steps,
        4.0 * n * EPS32 * G * dt,
        dh / (EPS32 * h_max)
    );
    assert!(u32max <= 4.0 * n * EPS32 * G * dt, "{u32max:e}");
    assert!(dh <= n * EPS32 * h_max, "{dh:e}");
    assert!(dv <= (n + 2400.0) * EPS32, "{dv:e}");
}

/// The cylinder on 40 × 40 cells (the case's 6 m domain, Δx = 15 cm) on the kernel's
/// `Grid<f32, 40, 40>` against the host in f64, both with the same fixed Δt below either's CFL
/// limit, to t = 1 s; bound as for Ritter's case, N ε32 h0 for the depth and (N + cells) ε32 for
/// the volume.
fn f32_cylinder(label: &str, sc: &Scene) {
    let built = sc.build(Path::new(".")).unwrap();
    let mut k = kernel_sim::<f32, 40, 40>(&built).unwrap();
    let mut h = HostSim::from_built(built);
    let mut probe = h.clone();
    let t_end = 1.0;
    let rp = run_to(
        &mut probe,
        0.0,
        t_end,
        sc.run.dt_max,
        MAX_STEPS,
        |_, _, _| {},
    )
    .unwrap();
    let min_dt = rp.dts.iter().copied().fold(f64::MAX, f64::min);
    let steps = (t_end / (0.9 * min_dt)).ceil() as usize;
    let dt = t_end / steps as f64;
    let r64 = run_with_steps(&mut h, 0.0, &vec![dt; steps]).unwrap();
    let r32 = run_with_steps(&mut k, 0.0, &vec![dt as f32; steps]).unwrap();
    let short = (
        r64.iter().filter(|r| r.dt != dt).count(),
        r32.iter().filter(|r| r.dt != dt as f32).count(),
    );
    let dh = max_dh(&k.state(), &h.state());
    let dv = (f64::from(k.volume()) - h.volume()).abs() / h.volume();
    eprintln!(
        "{label} f32 kernel vs f64 host, {steps} fixed steps of {dt:.3e} s (shortened: {short:?}): \
         max |dh| {dh:.2e} m = {:.3e} eps32 h0 (bound {steps} eps32 h0), |dV|/V {dv:.2e}",
        dh / EPS32
    );
    assert_eq!(short, (0, 0));
    assert!(dh <= steps as f64 * EPS32, "{label}: {dh:e}");
    assert!(dv <= (steps + 1600) as f64 * EPS32, "{label}: {dv:e}");
}

fn small_cylinder() -> Scene {
    let mut sc = scene("cylinder-collapse");
    sc.grid.nx = 40;
    sc.grid.ny = 40;
    sc.grid.dx = 0.15;
    sc
}

#[test]
fn kernel_f32_granular_cylinder_against_host_f64() {
    f32_cylinder("cylinder 40x40", &small_cylinder());
}

/// The control: the same with K = 1, isolating the earth-pressure switch.
#[test]
fn kernel_f32_fixed_k_cylinder_against_host_f64() {
    f32_cylinder("cylinder 40x40, K = 1", &fixed_k(small_cylinder()));
}

/// The kernel's `Grid<f64, 40, 40>` and the host take the same steps on the granular cylinder to
/// the last bit (tolerance 0: the same operations in the same order), over the run to t = 1 s:
/// the earth-pressure switch, friction and static faces included.
#[test]
fn kernel_f64_granular_cylinder_is_bit_identical_to_the_host() {
    let steps = assert_kernel_matches_host::<40, 40>(&small_cylinder(), 1.0);
    eprintln!("cylinder 40x40 kernel f64 vs host: {steps} steps bit-identical");
}

// ---------------------------------------------------------------------------------------------
// 7. A line: one row between walls

/// `name`'s case on `ny` rows (the release and the bed do not depend on y: every 1-D case), its
/// probes dropped (they stand in the first row, which every `ny` has).
fn rows_of(name: &str, ny: usize) -> HostSim {
    let mut sc = scene(name);
    assert_eq!(sc.grid.ny, 1, "{name} is a line");
    sc.grid.ny = ny;
    sc.probes.clear();
    HostSim::from_scene(&sc).unwrap()
}

/// How many cells of `b` (`rows` rows) differ from the line `a` in some row, and the largest
/// differences of depth (m) and momentum (m²/s).
fn line_differences(a: &[Cell<f64>], b: &[Cell<f64>], rows: usize) -> (usize, f64, f64) {
    let nx = a.len();
    let (mut n, mut dh, mut dq) = (0, 0.0f64, 0.0f64);
    for j in 0..rows {
        for (p, q) in a.iter().zip(&b[j * nx..(j + 1) * nx]) {
            n += usize::from(p != q);
            dh = dh.max((p.h - q.h).abs());
            dq = dq.max((p.hu - q.hu).abs()).max((p.hv - q.hv).abs());
        }
    }
    (n, dh, dq)
}

/// A grid one cell wide between walls (ny = 1) is stepped as a line: no y faces and no y wave
/// speed (`talus_kernel::fv::step`). With the same fixed Δt (below both CFL limits) its step is
/// the 2-D step's on the same grid (`Model::with_line(false)`) to the bit, for every 1-D case:
/// water (HLLC, van Leer, open edges), a granular mass (K active/passive, Coulomb friction,
/// minmod, walls), Voellmy friction with entrainment, the Boussinesq correction. On one row the
/// two walls' y faces are mirror images that cancel; what they added was the y wave speed.
///
/// On three rows of the same water flows (y-uniform, v = 0) the 2-D step gives every row the
/// line's state to the bit too. A mass held by friction is not compared there: a dry film cell
/// at rest gets the pressure of its neighbour through a wall face but not through a static face
/// between two resting cells (`talus_kernel::fv::ops`, static faces), so the rows next to the
/// walls take a y momentum of 1e-22 m²/s, which the Coulomb threshold and the K switch of a
/// stopping mass amplify (measured: 2e-3 m after 300 steps of granular-stop).
#[test]
fn a_line_steps_as_the_2d_step() {
    for (name, dt, steps) in LINE_CASES {
        let mut line = rows_of(name, 1);
        let mut plane = rows_of(name, 1);
        plane.model = plane.model.clone().with_line(false);
        let dts = vec![dt; steps];
        let r1 = run_with_steps(&mut line, 0.0, &dts).unwrap();
        let r2 = run_with_steps(&mut plane, 0.0, &dts).unwrap();
        let a = line.state();
        let moving = a.iter().filter(|c| c.hu != 0.0).count();
        let (n, dh, dq) = line_differences(&a, &plane.state(), 1);
        let courant = |r: &[StepReport<f64>]| r.iter().map(|r| r.courant).fold(0.0, f64::max);
        eprintln!(
            "{name}: {steps} steps of {dt} s, {moving} of {} cells moving: {n} cells of the 2-D \
             step differ (|dh| {dh:e} m, |dq| {dq:e} m²/s); largest Courant number {:.3} (line), \
             {:.3} (2-D)",
            a.len(),
            courant(&r1),
            courant(&r2),
        );
        assert!(moving > 10, "{name}: {moving} cells moving");
        assert_eq!(n, 0, "{name}");
        assert!(
            r1.iter()
                .zip(&r2)
                .all(|(x, y)| x.retries == 0 && y.retries == 0)
        );
        assert!(r1.iter().zip(&r2).all(|(x, y)| x.outflow == y.outflow));
        if name == "ritter-dam-break" || name == "solitary-water" {
            let mut wide = rows_of(name, 3);
            run_with_steps(&mut wide, 0.0, &dts).unwrap();
            let (n, dh, dq) = line_differences(&a, &wide.state(), 3);
            eprintln!("{name} on 3 rows: {n} cells differ (|dh| {dh:e} m, |dq| {dq:e} m²/s)");
            assert_eq!(n, 0, "{name} on 3 rows");
        }
    }
}

/// A line's time step counts no y wave speed: Ritter's dam break (the case: 400 cells of
/// Δx = 5 cm, its own CFL steps to t = 1 s) as a line and as the 2-D step on the same row
/// (`Model::with_line(false)`). The 2-D step's wall faces carry the celerity into each cell's
/// rate: a cell of the still reservoir (which the rarefaction does not empty by t = 1 s) has
/// the rate c0/Δx + c0/Δy = 2 c0/Δx (c0 = (g h0)^½), so each of its steps is at most
/// cfl Δx/(2 c0) and it takes at least t · 2 c0/(cfl Δx) = 278.4 steps. The line's rate is its
/// largest x-face speed, at most Ritter's front speed 2 c0 (the Riemann invariant u + 2c), and
/// it takes fewer (measured 255 against 285). The line's largest Courant number, at either stage,
/// is at least the case's cfl = 0.45 and below the 0.5 that makes a step retry. Both runs
/// converge to Ritter's solution (`ritter_dam_break_l1_error_falls_at_the_expected_order` runs
/// the line).
#[test]
fn a_line_takes_no_y_wave_speed_into_its_time_step() {
    let sc = scene("ritter-dam-break");
    let steps = |line: bool| {
        let mut sim = rows_of("ritter-dam-break", 1);
        sim.model = sim.model.clone().with_line(line);
        run_to(
            &mut sim,
            0.0,
            sc.run.t_end,
            sc.run.dt_max,
            MAX_STEPS,
            |_, _, _| {},
        )
        .unwrap()
    };
    let (line, plane) = (steps(true), steps(false));
    eprintln!(
        "ritter to t = {} s: {} steps as a line (largest Courant number {:.4}), {} as the 2-D \
         step ({:.4}): ratio {:.3}",
        sc.run.t_end,
        line.steps,
        line.max_courant,
        plane.steps,
        plane.max_courant,
        plane.steps as f64 / line.steps as f64
    );
    let c0 = (9.81f64 * 1.0).sqrt(); // the case's g and h0
    let least = sc.run.t_end * 2.0 * c0 / (sc.numerics.cfl * sc.grid.dx);
    assert!(plane.steps as f64 >= least, "{} < {least}", plane.steps);
    assert!((line.steps as f64) < least, "{} >= {least}", line.steps);
    assert!((0.45..0.5).contains(&line.max_courant));
}

/// `row`, a line along x (one row between walls), turned into a line along y: one column of
/// the same cells (hu and hv exchanged), bed and erodible depths, Δy its Δx and Δx its Δy, each
/// edge's condition on the edge it turns to (west to south, east to north, and back), the same
/// model.
fn column_of(row: &HostSim) -> HostSim {
    column_as(row, true)
}

/// [`column_of`] stepped as a line along y (`line`) or as the 2-D step on the column.
fn column_as(row: &HostSim, line: bool) -> HostSim {
    let (n, _) = row.grid.size();
    let (dx, dy) = row.grid.spacing();
    let mut grid = HostGrid::new(1, n, dy, dx, row.grid.bed().to_vec())
        .unwrap()
        .with_dispersion();
    if !row.grid.erodible().is_empty() {
        grid.set_erodible(row.grid.erodible().to_vec()).unwrap();
    }
    for (j, c) in row.grid.cells().iter().enumerate() {
        grid.set(0, j, turned(c)).unwrap();
    }
    let b = row.model.boundaries().clone();
    let bcs = Boundaries {
        west: b.south,
        east: b.north,
        south: b.west,
        north: b.east,
    };
    Sim {
        grid,
        model: row.model.clone().with_boundaries(bcs).with_line(line),
    }
}

/// A cell turned by a quarter: hu and hv exchanged.
fn turned(c: &Cell<f64>) -> Cell<f64> {
    Cell {
        h: c.h,
        hu: c.hv,
        hv: c.hu,
    }
}

/// The 1-D cases the line tests step with a fixed Δt: (case, Δt (s), steps).
const LINE_CASES: [(&str, f64, usize); 4] = [
    ("ritter-dam-break", 1e-3, 300),
    ("granular-stop", 2e-3, 300),
    ("entrainment-slide", 2e-3, 300),
    ("solitary-water", 4e-3, 200),
];

/// A grid one cell wide along x between walls (nx = 1) is a line along y, as one row is along x:
/// no x faces and no x wave speed (`talus_kernel::fv::step`). Every 1-D case turned into a
/// column steps as its row does, to the bit (the state with hu and hv exchanged), both with a
/// fixed Δt and with its own CFL steps (the same Δt at every step: no x wave speed enters
/// them); and with the same fixed Δt the column's step is the 2-D step's on the same grid
/// (`Model::with_line(false)`), whose two x wall faces cancel, while the 2-D step with its own
/// CFL steps takes more (the celerity through the wall faces).
#[test]
fn a_column_steps_as_its_row() {
    for (name, dt, steps) in LINE_CASES {
        let mut row = rows_of(name, 1);
        let mut column = column_of(&row);
        let mut plane = column_as(&row, false);
        let dts = vec![dt; steps];
        let r1 = run_with_steps(&mut row, 0.0, &dts).unwrap();
        let r2 = run_with_steps(&mut column, 0.0, &dts).unwrap();
        let r3 = run_with_steps(&mut plane, 0.0, &dts).unwrap();
        let (a, b, c) = (row.state(), column.state(), plane.state());
        let moving = a.iter().filter(|c| c.hu != 0.0).count();
        let row_turned = a.iter().map(turned).collect::<Vec<_>>();
        let differ =
            |x: &[Cell<f64>], y: &[Cell<f64>]| x.iter().zip(y).filter(|(p, q)| p != q).count();
        eprintln!(
            "{name}: {steps} steps of {dt} s, {moving} of {} cells moving: the column differs from \
             the row in {} cells, from the 2-D step in {}",
            a.len(),
            differ(&row_turned, &b),
            differ(&b, &c),
        );
        assert!(moving > 10, "{name}: {moving} cells moving");
        assert_eq!(differ(&row_turned, &b), 0, "{name}: column against row");
        assert_eq!(differ(&b, &c), 0, "{name}: column against the 2-D step");
        assert!(r1.iter().zip(&r2).all(|(x, y)| x.outflow == y.outflow));
        assert!(r2.iter().zip(&r3).all(|(x, y)| x.outflow == y.outflow));
    }
    // Its own CFL steps: Ritter's dam break to the case's end, as the row takes them.
    let sc = scene("ritter-dam-break");
    let run = |sim: &mut HostSim| {
        run_to(
            sim,
            0.0,
            sc.run.t_end,
            sc.run.dt_max,
            MAX_STEPS,
            |_, _, _| {},
        )
        .unwrap()
    };
    let mut row = rows_of("ritter-dam-break", 1);
    let mut column = column_of(&row);
    let mut plane = column_as(&row, false);
    let (r, c, p) = (run(&mut row), run(&mut column), run(&mut plane));
    eprintln!(
        "ritter to t = {} s: {} steps as a row, {} as a column, {} as the 2-D step on the column",
        sc.run.t_end, r.steps, c.steps, p.steps
    );
    assert_eq!(r.dts, c.dts);
    assert!(row.state().iter().map(turned).eq(column.state()));
    assert!(p.steps > c.steps);
}
