//! Boundaries that impose what the user gives, against the steady flows over a bump that
//! Bernoulli's head gives exactly (`talus_kernel::exact::bernoulli_depth`, the cases of Goutal &
//! Maurel 1997 in SWASHES, Delestre et al. 2013, over a Gaussian bump 0.2 m high): a
//! subcritical flow between an imposed discharge and an imposed level, a transcritical one
//! between a discharge and free (critical) outflow, and a transcritical one with a hydraulic
//! jump set by the level downstream. Each runs to its steady state on three grids; the test
//! prints the discharge error and the depth error away from the jump, and asserts the discharge
//! to a tolerance, the depth to the truncation error and its order.

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use talus_host::scene::Scene;
use talus_kernel::exact::{bernoulli_depth, bump_jump};
use talus_kernel::fv::Cell;
use talus_tests::fv::{Cells, HostSim, run_to};

const G: f64 = 9.81;
const LENGTH: f64 = 25.0;
const BUMP_X: f64 = 10.0;
const BUMP_HEIGHT: f64 = 0.2;
const BUMP_RADIUS: f64 = 0.75;

fn bed(x: f64) -> f64 {
    BUMP_HEIGHT * (-(x - BUMP_X) * (x - BUMP_X) / (2.0 * BUMP_RADIUS * BUMP_RADIUS)).exp()
}

/// The 1-D scene of `n` cells over the bump, water at rest to `level`, with the given west and
/// east boundaries (TOML values) and reconstruction, run to `t_end`.
fn scene(n: usize, level: f64, west: &str, east: &str, recon: &str, t_end: f64) -> Scene {
    let dx = LENGTH / n as f64;
    let text = format!(
        "name = \"bump\"\ndescription = \"steady flow over a bump\"\n\
         [grid]\nnx = {n}\nny = 1\ndx = {dx}\n\
         [terrain]\nkind = \"bumps\"\n[[terrain.bumps]]\nx = {BUMP_X}\ny = {y}\nheight = {BUMP_HEIGHT}\nradius = {BUMP_RADIUS}\n\
         [material]\nkind = \"water\"\n[[release]]\nshape = \"lake\"\nlevel = {level}\n\
         [boundaries]\nwest = {west}\neast = {east}\n\
         [numerics]\nreconstruction = \"{recon}\"\n\
         [run]\nt_end = {t_end}\nprobe_interval = {t_end}\n",
        y = 0.5 * dx
    );
    Scene::from_toml(&text, "bump.toml").unwrap()
}

/// The cells at `t_end`.
fn steady(scene: &Scene) -> Vec<Cell<f64>> {
    let mut sim = HostSim::from_scene(scene).unwrap();
    run_to(
        &mut sim,
        0.0,
        scene.run.t_end,
        1.0,
        10_000_000,
        |_, _, _| {},
    )
    .unwrap();
    sim.state()
}

struct Errors {
    /// Largest |q − q0| / q0.
    q: f64,
    /// L1 error of h per unit length (m), cells within `skip` of the jump left out.
    h_l1: f64,
}

fn errors(
    cells: &[Cell<f64>],
    q0: f64,
    exact: impl Fn(f64) -> f64,
    jump: Option<f64>,
    skip: f64,
) -> Errors {
    let n = cells.len();
    let dx = LENGTH / n as f64;
    let mut q = 0.0_f64;
    let (mut l1, mut len) = (0.0, 0.0);
    for (i, c) in cells.iter().enumerate() {
        let x = (i as f64 + 0.5) * dx;
        if jump.is_some_and(|xs| (x - xs).abs() < skip) {
            continue;
        }
        q = q.max((c.hu - q0).abs() / q0);
        l1 += (c.h - exact(x)).abs() * dx;
        len += dx;
    }
    Errors { q, h_l1: l1 / len }
}

/// The jump's position in `cells` (m): the face of the largest rise in depth downstream of the
/// crest.
fn jump_position(cells: &[Cell<f64>]) -> f64 {
    let dx = LENGTH / cells.len() as f64;
    let first = (BUMP_X / dx) as usize;
    let (i, _) = cells
        .windows(2)
        .enumerate()
        .skip(first)
        .map(|(i, w)| (i, w[1].h - w[0].h))
        .fold((0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
    (i + 1) as f64 * dx
}

/// Runs `case` on 100 and 200 cells and returns the errors on each, printed.
fn converge(
    name: &str,
    case: impl Fn(usize) -> Scene,
    q0: f64,
    exact: impl Fn(f64) -> f64 + Copy,
    jump: Option<f64>,
) -> [Errors; 2] {
    [100, 200].map(|n| {
        let cells = steady(&case(n));
        let e = errors(&cells, q0, exact, jump, 1.0);
        println!(
            "{name}, {n} cells: largest |q - q0|/q0 {:.2e}, L1 error of h {:.2e} m{}",
            e.q,
            e.h_l1,
            jump.map_or(String::new(), |xs| format!(
                " (1 m either side of the jump left out); jump at {:.3} m, exact {xs:.3} m",
                jump_position(&cells)
            ))
        );
        if let Some(xs) = jump {
            let dx = LENGTH / n as f64;
            assert!(
                (jump_position(&cells) - xs).abs() <= 2.0 * dx,
                "{name}: the jump stands at {} m, not {xs} m",
                jump_position(&cells)
            );
        }
        e
    })
}

/// One run of a control on 100 cells, its errors printed under `name`.
fn control(name: &str, scene: &Scene, q0: f64, exact: impl Fn(f64) -> f64) -> Errors {
    let e = errors(&steady(scene), q0, exact, None, 0.0);
    println!(
        "{name}, 100 cells: largest |q - q0|/q0 {:.2e}, L1 error of h {:.2e} m",
        e.q, e.h_l1
    );
    e
}

fn order(coarse: f64, fine: f64) -> f64 {
    (coarse / fine).log2()
}

/// Subcritical flow, q = 4.42 m²/s with the level 2 m downstream: a discharge in and a level
/// out reach Bernoulli's profile at second order. The controls: an inflow hydrograph with the
/// natural depth (the initial level) imposes the same discharge, and an open (zero-gradient)
/// outlet, which cannot know the level, leaves the whole reach 0.76 m off.
#[test]
fn a_subcritical_flow_between_a_discharge_and_a_level_is_bernoulli_s() {
    let q0 = 4.42;
    let head = q0 * q0 / (2.0 * G * 4.0) + 2.0 + bed(LENGTH);
    let exact = |x: f64| bernoulli_depth(q0, G, head - bed(x), true).unwrap();
    let level = "{ level = [[0.0, 2.0]] }";
    let discharge = format!("{{ discharge = [[0.0, {q0}]] }}");
    let [a, b] = converge(
        "subcritical, discharge and level",
        |n| scene(n, 2.0, &discharge, level, "minmod", 300.0),
        q0,
        exact,
        None,
    );
    assert!(a.q < 6e-3 && b.q < 2e-3, "the discharge: {} {}", a.q, b.q);
    assert!(
        b.h_l1 < 2e-4 && order(a.h_l1, b.h_l1) > 1.8,
        "{} {}",
        a.h_l1,
        b.h_l1
    );
    // The inflow hydrograph of the same discharge at the initial depth: the discharge enters.
    let inflow = format!("{{ inflow = [[0.0, {q0}, 2.0]] }}");
    let e = control(
        "subcritical, inflow and level",
        &scene(100, 2.0, &inflow, level, "minmod", 300.0),
        q0,
        exact,
    );
    assert!(e.q < 6e-3 && e.h_l1 < 1e-3);
    // An open outlet keeps what the transient left.
    let e = control(
        "subcritical, discharge and open",
        &scene(100, 2.0, &discharge, "\"open\"", "minmod", 300.0),
        q0,
        exact,
    );
    assert!(e.h_l1 > 0.5, "an open outlet does not impose the level");
}

/// Transcritical flow, q = 1.53 m²/s, critical at the crest, from water at rest 0.66 m deep:
/// free (critical) outflow lets the flow go critical and reach Bernoulli's profile at second
/// order; an open outlet keeps the reach drowned (0.39 m off).
#[test]
fn a_transcritical_flow_to_free_outflow_passes_critical_at_the_crest() {
    let q0 = 1.53;
    let head = 1.5 * (q0 * q0 / G).cbrt() + BUMP_HEIGHT;
    let exact = |x: f64| bernoulli_depth(q0, G, head - bed(x), x < BUMP_X).unwrap();
    let discharge = format!("{{ discharge = [[0.0, {q0}]] }}");
    let [a, b] = converge(
        "transcritical, discharge and critical outflow",
        |n| scene(n, 0.66, &discharge, "\"critical\"", "minmod", 100.0),
        q0,
        exact,
        None,
    );
    assert!(a.q < 4e-3 && b.q < 1.5e-3, "the discharge: {} {}", a.q, b.q);
    assert!(
        b.h_l1 < 6e-4 && order(a.h_l1, b.h_l1) > 1.5,
        "{} {}",
        a.h_l1,
        b.h_l1
    );
    let e = control(
        "transcritical, discharge and open",
        &scene(100, 0.66, &discharge, "\"open\"", "minmod", 100.0),
        q0,
        exact,
    );
    assert!(e.h_l1 > 0.3, "an open outlet keeps the flow drowned");
}

/// Transcritical flow with a hydraulic jump, q = 0.18 m²/s with the level 0.33 m downstream:
/// the jump stands where the momentum fluxes of the two heads are equal (within two cells),
/// and away from it the profile converges.
#[test]
fn a_jump_stands_where_the_level_downstream_puts_it() {
    let q0 = 0.18;
    let h_out = 0.33;
    let head0 = 1.5 * (q0 * q0 / G).cbrt() + BUMP_HEIGHT;
    let head1 = q0 * q0 / (2.0 * G * h_out * h_out) + h_out;
    let xs = bump_jump(q0, G, bed, (BUMP_X, BUMP_HEIGHT), (LENGTH, 0.0, h_out)).unwrap();
    let exact = move |x: f64| {
        if x < xs {
            bernoulli_depth(q0, G, head0 - bed(x), x < BUMP_X).unwrap()
        } else {
            bernoulli_depth(q0, G, head1 - bed(x), true).unwrap()
        }
    };
    let discharge = format!("{{ discharge = [[0.0, {q0}]] }}");
    let level = format!("{{ level = [[0.0, {h_out}]] }}");
    let [a, b] = converge(
        "transcritical with a jump, discharge and level",
        |n| scene(n, h_out, &discharge, &level, "minmod", 300.0),
        q0,
        exact,
        Some(xs),
    );
    assert!(
        a.q < 2e-2 && b.q < 5e-3,
        "the discharge away from the jump: {} {}",
        a.q,
        b.q
    );
    assert!(
        b.h_l1 < 2e-4 && order(a.h_l1, b.h_l1) > 1.5,
        "{} {}",
        a.h_l1,
        b.h_l1
    );
}

/// The same jump with van Leer's limiter, which steepens it most: the faces of a stencil where
/// supercritical flow meets subcritical flow take first order (`talus_kernel::fv::ops`), so the
/// discharge behind the jump settles. Without that rule, on 250 cells the discharge away from
/// the jump was 2.4 % off and on 1000 cells 0.174-0.223 m²/s stood in the ten cells behind it.
#[test]
fn a_jump_with_van_leer_settles_to_its_discharge() {
    let (q0, h_out) = (0.18, 0.33);
    let xs = bump_jump(q0, G, bed, (BUMP_X, BUMP_HEIGHT), (LENGTH, 0.0, h_out)).unwrap();
    let discharge = format!("{{ discharge = [[0.0, {q0}]] }}");
    let level = format!("{{ level = [[0.0, {h_out}]] }}");
    let cells = steady(&scene(250, h_out, &discharge, &level, "van-leer", 300.0));
    let dx = LENGTH / 250.0;
    let (mut away, mut behind) = (0.0_f64, 0.0_f64);
    for (i, c) in cells.iter().enumerate() {
        let x = (i as f64 + 0.5) * dx;
        let e = (c.hu - q0).abs() / q0;
        if (x - xs).abs() > 1.0 {
            away = away.max(e);
        } else if x > xs {
            behind = behind.max(e);
        }
    }
    println!(
        "van Leer, 250 cells: largest |q - q0|/q0 {away:.2e} away from the jump, {behind:.2e} in the metre behind it; jump at {:.3} m, exact {xs:.3} m",
        jump_position(&cells)
    );
    assert!(away < 5e-3, "{away}");
}

/// The README's table of limiters over the bump on finer grids than the tests above use: the
/// transcritical flow's L∞ and L1 errors of h on 200, 400 and 800 cells, and the jump's discharge
/// away from it and in the 0.5 m behind it on 500 and 1000 cells. Printed, and asserted only
/// where the README draws a conclusion: minmod's sonic-point glitch (its L∞ converging at under
/// order 1 while the generalised minmod's converges at order 2). About 25 minutes.
#[test]
#[ignore = "about 25 minutes: the README's limiter table"]
fn limiters() {
    let q = 1.53;
    let head = 1.5 * (q * q / G).cbrt() + BUMP_HEIGHT;
    let exact = |x: f64| bernoulli_depth(q, G, head - bed(x), x < BUMP_X).unwrap();
    let discharge = format!("{{ discharge = [[0.0, {q}]] }}");
    let mut linf = std::collections::HashMap::new();
    for recon in ["minmod", "generalized-minmod", "van-leer", "superbee"] {
        for n in [200, 400, 800] {
            let cells = steady(&scene(n, 0.66, &discharge, "\"critical\"", recon, 100.0));
            let dx = LENGTH / n as f64;
            let (mut worst, mut at, mut l1) = (0.0_f64, 0.0, 0.0);
            for (i, c) in cells.iter().enumerate() {
                let x = (i as f64 + 0.5) * dx;
                let e = (c.h - exact(x)).abs();
                if e > worst {
                    (worst, at) = (e, x);
                }
                l1 += e * dx / LENGTH;
            }
            println!(
                "transcritical, {recon}, {n} cells: L∞ {worst:.2e} m at x = {at:.2} m, L1 {l1:.2e} m"
            );
            linf.insert((recon, n), worst);
        }
    }
    let (q0, h_out) = (0.18, 0.33);
    let xs = bump_jump(q0, G, bed, (BUMP_X, BUMP_HEIGHT), (LENGTH, 0.0, h_out)).unwrap();
    let (inflow, level) = (
        format!("{{ discharge = [[0.0, {q0}]] }}"),
        format!("{{ level = [[0.0, {h_out}]] }}"),
    );
    for recon in ["minmod", "generalized-minmod", "van-leer", "superbee"] {
        for n in [500, 1000] {
            let cells = steady(&scene(n, h_out, &inflow, &level, recon, 300.0));
            let dx = LENGTH / n as f64;
            let (mut lo, mut hi, mut away) = (f64::MAX, f64::MIN, 0.0_f64);
            for (i, c) in cells.iter().enumerate() {
                let x = (i as f64 + 0.5) * dx;
                if x > xs && x < xs + 0.5 {
                    (lo, hi) = (lo.min(c.hu), hi.max(c.hu));
                }
                if (x - xs).abs() > 1.0 {
                    away = away.max((c.hu - q0).abs() / q0);
                }
            }
            println!(
                "jump, {recon}, {n} cells: q {lo:.4}..{hi:.4} m^2/s in the 0.5 m behind it, |q - q0|/q0 {away:.2e} more than 1 m from it"
            );
        }
    }
    let rate = |r: &str| (linf[&(r, 200)] / linf[&(r, 800)]).log2() / 2.0;
    assert!(
        rate("minmod") < 1.0,
        "minmod's glitch: order {}",
        rate("minmod")
    );
    assert!(
        rate("generalized-minmod") > 1.8,
        "order {}",
        rate("generalized-minmod")
    );
}
