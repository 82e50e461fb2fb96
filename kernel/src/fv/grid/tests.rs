use super::*;
extern crate std;
use crate::exact::ritter;
use crate::flow::G;
use crate::fv::{
    Bc, Boundaries, COURANT_LIMIT, Coulomb, FirstOrder, Frictionless, Granular, Hll, Hllc,
    Hydrostatic, Minmod, Model, Muscl, Physics, Reconstruction, Riemann, Scheme, Stop, Superbee,
    VanLeer, Water,
};
use core::ops::ControlFlow;

/// Steps the grid until t_end, in at most `budget` steps.
fn run_to<C: crate::fv::Config, G: Storage<C::T>>(
    m: &Model<C>,
    g: &mut G,
    t_end: C::T,
    budget: u64,
) {
    let a = m
        .advance_to(g, t_end, budget, |_, _| ControlFlow::Continue(()))
        .unwrap();
    assert_eq!(a.stop, Stop::Reached, "{a:?}");
}

fn walls() -> Boundaries<f64> {
    Boundaries::all(Bc::Wall)
}

#[test]
fn a_lake_at_rest_with_islands_stays_at_rest() {
    // Bumps rising above the still-water level η = 0.5 m: wet/dry margins all around them.
    const NX: usize = 24;
    const NY: usize = 16;
    let mut zb = [[0.0; NX]; NY];
    for (j, row) in zb.iter_mut().enumerate() {
        for (i, z) in row.iter_mut().enumerate() {
            let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
            *z = 0.8 * libm::exp(-((x - 8.0).powi(2) + (y - 8.0).powi(2)) / 8.0)
                + 0.4 * libm::exp(-((x - 17.0).powi(2) + (y - 5.0).powi(2)) / 4.0)
                + 0.02 * x;
        }
    }
    let phys = Physics::new(G, Water, Frictionless, 1e-12).unwrap();
    fn run<R: Riemann<f64>, Rc: Reconstruction<f64>>(
        zb: [[f64; NX]; NY],
        scheme: Scheme<f64, R, Rc>,
        phys: &Physics<f64, Water, Frictionless>,
    ) {
        let mut g = Grid::<f64, NX, NY>::new(0.5, 0.5, zb).unwrap();
        let mut dry = 0;
        for (j, row) in zb.iter().enumerate() {
            for (i, z) in row.iter().enumerate() {
                let h = (0.5 - z).max(0.0);
                dry += (h == 0.0) as usize;
                g.set(i, j, Cell::at_rest(h)).unwrap();
            }
        }
        assert!(dry > 10 && dry < NX * NY / 2, "{dry} dry cells");
        let v0 = g.volume();
        let m = Model::of(scheme, *phys, Hydrostatic, walls());
        for _ in 0..200 {
            m.step(&mut g, 0.05).unwrap();
        }
        let worst = g
            .cells()
            .iter()
            .flatten()
            .map(|c| {
                if c.h > 0.0 {
                    (c.hu.abs() + c.hv.abs()) / c.h
                } else {
                    0.0
                }
            })
            .fold(0.0, f64::max);
        let names = (scheme.riemann().name(), scheme.recon().name());
        assert!(worst < 1e-12, "{names:?}: |u| {worst:e}");
        assert!(((g.volume() - v0) / v0).abs() < 1e-13);
    }
    run(zb, Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap(), &phys);
    run(zb, Scheme::new(Hll, Muscl(Superbee), 0.45).unwrap(), &phys);
    run(zb, Scheme::new(Hllc, Muscl(VanLeer), 0.45).unwrap(), &phys);
    run(zb, Scheme::new(Hll, FirstOrder, 0.45).unwrap(), &phys);
}

fn dam_break_l1<const NX: usize>() -> f64 {
    let dx = 20.0 / NX as f64;
    let mut g = Grid::<f64, NX, 1>::new(dx, dx, [[0.0; NX]; 1]).unwrap();
    for i in 0..NX / 2 {
        g.set(i, 0, Cell::at_rest(1.0)).unwrap();
    }
    let phys = Physics::new(G, Water, Frictionless, 1e-12).unwrap();
    let scheme = Scheme::new(Hllc, Muscl(VanLeer), 0.45).unwrap();
    let bcs = Boundaries {
        west: Bc::Open,
        east: Bc::Open,
        south: Bc::Wall,
        north: Bc::Wall,
    };
    let t = 1.0;
    run_to(
        &Model::of(scheme, phys, Hydrostatic, bcs),
        &mut g,
        t,
        100_000,
    );
    g.cells()[0]
        .iter()
        .enumerate()
        .map(|(i, c)| (c.h - ritter(G, 1.0, (i as f64 + 0.5) * dx - 10.0, t)).abs() * dx)
        .sum()
}

#[test]
fn the_ritter_dam_break_converges() {
    // The exact solution has a kink at the rarefaction head and a square-root front: first order
    // in L1 is what any scheme achieves; the error must fall by at least 1.6 per halving.
    let (e1, e2, e3) = (
        dam_break_l1::<100>(),
        dam_break_l1::<200>(),
        dam_break_l1::<400>(),
    );
    std::println!("Ritter L1: {e1:e} {e2:e} {e3:e}");
    assert!(e1 < 0.1, "{e1}");
    assert!(e1 / e2 > 1.6 && e2 / e3 > 1.6, "{e1} {e2} {e3}");
}

fn slope_grid<const NX: usize>(tan: f64) -> Grid<f64, NX, 1> {
    let dx = 0.1;
    let mut zb = [[0.0; NX]; 1];
    for (i, z) in zb[0].iter_mut().enumerate() {
        *z = -tan * (i as f64 + 0.5) * dx + 10.0;
    }
    let mut g = Grid::new(dx, dx, zb).unwrap();
    // A layer 0.1 m deep with ends tapering over 2 m: the surface slope there adds at most
    // K 0.05 to the bed slope, which keeps the 20° case below tan 30°.
    for i in 5..NX - 5 {
        let h = 0.1 * ((i - 4).min(NX - 5 - i) as f64 / 20.0).min(1.0);
        g.set(i, 0, Cell::at_rest(h)).unwrap();
    }
    g
}

#[test]
fn coulomb_friction_holds_a_mass_on_a_gentler_slope_and_lets_it_go_on_a_steeper_one() {
    const NX: usize = 60;
    let d = core::f64::consts::PI / 180.0;
    // φ_bed = 30°: tan = 0.577. The slope 20° (tan 0.364) holds, 40° (tan 0.839) does not.
    let phys = Physics::new(
        G,
        Granular::from_angles(35.0 * d, 30.0 * d).unwrap(),
        Coulomb::new(libm::tan(30.0 * d)).unwrap(),
        1e-9,
    )
    .unwrap();
    let scheme = Scheme::new(Hll, Muscl(Minmod), 0.4).unwrap();
    for (deg, moves) in [(20.0, false), (40.0, true)] {
        let mut g = slope_grid::<NX>(libm::tan(deg * d));
        let v0 = g.volume();
        let before = *g.cells();
        let m = Model::of(scheme, phys, Hydrostatic, walls());
        for _ in 0..300 {
            m.step(&mut g, 0.01).unwrap();
        }
        let moved = g.cells()[0]
            .iter()
            .zip(before[0].iter())
            .any(|(a, b)| a.hu != 0.0 || a.h != b.h);
        assert_eq!(moved, moves, "slope {deg}");
        if !moves {
            // Exactly at rest: bit for bit the initial state.
            assert_eq!(g.cells(), &before);
        }
        assert!(((g.volume() - v0) / v0).abs() < 1e-13);
    }
}

#[test]
fn a_front_advances_over_a_dry_bed_and_depths_stay_positive() {
    const NX: usize = 80;
    let mut g = Grid::<f32, NX, 1>::new(0.05, 0.05, [[0.0; NX]; 1]).unwrap();
    for i in 0..20 {
        g.set(i, 0, Cell::at_rest(0.5)).unwrap();
    }
    let phys = Physics::new(9.81f32, Water, Frictionless, 1e-6).unwrap();
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let m = Model::of(scheme, phys, Hydrostatic, Boundaries::all(Bc::<f32>::Wall));
    for _ in 0..60 {
        assert_eq!(m.step(&mut g, 0.01).unwrap().clamped, 0);
    }
    let t = g.time();
    let wet = g.cells()[0].iter().rposition(|c| c.h > 1e-4).unwrap();
    // The front has moved beyond the dam (cell 20) but not past 2 c0 t.
    let front = (wet as f32 + 0.5) * 0.05 - 1.0;
    assert!(
        front > 0.3 && front < 2.0 * (9.81f32 * 0.5).sqrt() * t,
        "{front} at t {t}"
    );
    assert!(g.cells()[0].iter().all(|c| c.h >= 0.0));
}

#[test]
fn bad_settings_are_errors() {
    assert!(Grid::<f64, 4, 4>::new(0.0, 1.0, [[0.0; 4]; 4]).is_err());
    assert!(Grid::<f64, 4, 4>::new(1.0, 1.0, [[f64::NAN; 4]; 4]).is_err());
    let mut g = Grid::<f64, 4, 4>::new(1.0, 1.0, [[0.0; 4]; 4]).unwrap();
    assert!(
        g.set(
            0,
            0,
            Cell {
                h: -1.0,
                hu: 0.0,
                hv: 0.0
            }
        )
        .is_err()
    );
    assert!(g.set(9, 0, Cell::at_rest(1.0)).is_err());
    assert!(
        g.set(
            0,
            0,
            Cell {
                h: 0.0,
                hu: 1.0,
                hv: 0.0
            }
        )
        .is_err()
    );
    assert!(Scheme::new(Hll, FirstOrder, 0.6).is_err());
    assert!(Physics::new(G, Water, Frictionless, 0.0).is_err());
    let phys = Physics::new(G, Water, Frictionless, 1e-9).unwrap();
    let s = Scheme::new(Hll, FirstOrder, 0.4).unwrap();
    let m = Model::of(s, phys, Hydrostatic, walls());
    assert!(m.step(&mut g, -1.0).is_err());
    assert!(g.set_time(f64::NAN).is_err());
    assert!(m.clone().with_dt_max(0.0).is_err());
    let bad = m.advance_to(&mut g, f64::INFINITY, 10, |_, _| ControlFlow::Continue(()));
    assert!(bad.is_err());
}

/// A layer of uniform depth on an inclined plane (periodic in effect: far from its ends) moves
/// as a block at the acceleration a = g (tan θ − tan δ) of eq. (43). The interior cells must
/// show it after one step, on a mild slope and on one whose drop per cell exceeds the depth.
fn slope_acceleration<Rc: Reconstruction<f64>>(rc: Rc, deg: f64, dx: f64, h: f64) -> (f64, f64) {
    const NX: usize = 80;
    let d = core::f64::consts::PI / 180.0;
    let tan = libm::tan(deg * d);
    let mut zb = [[0.0; NX]; 1];
    for (i, z) in zb[0].iter_mut().enumerate() {
        *z = -tan * (i as f64 + 0.5) * dx + 1000.0;
    }
    let mut g = Grid::<f64, NX, 1>::new(dx, dx, zb).unwrap();
    for i in 0..NX {
        g.set(i, 0, Cell::at_rest(h)).unwrap();
    }
    let mu = libm::tan(15.0 * d);
    let phys = Physics::new(G, Water, Coulomb::new(mu).unwrap(), 1e-9).unwrap();
    let scheme = Scheme::new(Hll, rc, 0.4).unwrap();
    let bcs = Boundaries {
        west: Bc::Open,
        east: Bc::Open,
        south: Bc::Wall,
        north: Bc::Wall,
    };
    let m = Model::of(scheme, phys, Hydrostatic, bcs);
    // Two steps: the first moves momentum only (static faces), the second the mass as well.
    for _ in 0..2 {
        m.step(&mut g, 1e-3).unwrap();
    }
    let t = g.time();
    let c = g.cells()[0][NX / 2];
    (c.hu / c.h / t, G * (tan - mu))
}

#[test]
fn a_uniform_layer_slides_at_the_exact_acceleration_even_on_steep_coarse_slopes() {
    // Mild (drop per cell 0.036 m < h) and steep (drop 0.84 m and 7.1 m > h): the hydrostatic
    // reconstruction of Audusse et al. caps the bed force at g h^2/(2 dx) when the drop exceeds
    // the depth, and the steep cases would not move at all against friction.
    for (deg, dx, h) in [(20.0, 0.1, 0.5), (40.0, 1.0, 0.5), (55.0, 5.0, 1.0)] {
        // Second order: the centred source carries the whole slope: within 2 %.
        let (a, exact) = slope_acceleration(Muscl(Minmod), deg, dx, h);
        assert!(
            (a - exact).abs() < 0.02 * exact,
            "{deg} deg, dx {dx}: {a} vs {exact}"
        );
        // First order: its bed force is low by about drop/(2h) where the drop per cell is below
        // the depth and by about h/(2 drop) above it, so it converges at first order only once
        // the drop per cell is below the depth (the mild case); on the steep ones it must move.
        let (a1, _) = slope_acceleration(FirstOrder, deg, dx, h);
        assert!(
            a1 > 0.3 * exact,
            "{deg} deg, dx {dx}: first order moves at {a1} of {exact}"
        );
        let drop = libm::tan(deg * core::f64::consts::PI / 180.0) * dx;
        if drop < h {
            let (a2, _) = slope_acceleration(FirstOrder, deg, dx / 2.0, h);
            let order = libm::log2((a1 - exact).abs() / (a2 - exact).abs());
            assert!(
                (order - 1.0).abs() < 0.2,
                "{deg} deg, dx {dx}: order {order}"
            );
        }
    }
}

/// A granular mass with Coulomb friction on a flat bed, at rest with the surface slope
/// ∂h/∂x = 0.2 x/L rising from 0 to 0.2. At rest K is K_act (the relaxation of [`Granular`]),
/// and a cell's pressure force K_act g h ∂h/∂x exceeds the friction μ g h where the slope
/// exceeds μ/K_act, set to 0.1: in the middle. Which cells start must not depend on the time
/// step.
fn started_cells(dt_max: f64) -> ([bool; 60], f64) {
    const NX: usize = 60;
    let (dx, len) = (0.05, 3.0);
    let mut g = Grid::<f64, NX, 1>::new(dx, dx, [[0.0; NX]; 1]).unwrap();
    for i in 0..NX {
        let x = (i as f64 + 0.5) * dx;
        g.set(i, 0, Cell::at_rest(1.0 + 0.1 * x * x / len)).unwrap();
    }
    let d = core::f64::consts::PI / 180.0;
    let earth = Granular::from_angles(35.0 * d, 30.0 * d).unwrap();
    let mu = 0.1 * earth.coefficients().active;
    let phys = Physics::new(G, earth, Coulomb::new(mu).unwrap(), 1e-9).unwrap();
    let scheme = Scheme::new(Hll, Muscl(Minmod), 0.45).unwrap();
    let r = Model::of(scheme, phys, Hydrostatic, walls())
        .step(&mut g, dt_max)
        .unwrap();
    let mut moved = [false; NX];
    for (m, c) in moved.iter_mut().zip(g.cells()[0].iter()) {
        *m = c.hu != 0.0;
    }
    (moved, r.dt)
}

#[test]
fn whether_a_resting_cell_starts_does_not_depend_on_the_time_step() {
    let (reference, _) = started_cells(1e-6);
    // The threshold K_act |∂h/∂x| = μ lies at x = L/2 = 1.5 m, cell 30: the first moving interior
    // cell is within two cells of it, and the walls' cells (their force is the wall's) aside,
    // nothing below it moves.
    let first = reference[1..59].iter().position(|&m| m).unwrap() + 1;
    assert!((28..=32).contains(&first), "first moving cell {first}");
    assert!(reference[first..59].iter().all(|&m| m));
    for dt in [1e-5, 1e-4, 1e-3, 1.0] {
        let (moved, taken) = started_cells(dt);
        assert_eq!(moved, reference, "dt_max {dt} (took {taken})");
    }
}

#[test]
fn a_step_whose_second_stage_is_too_fast_is_retried() {
    // A 1 m layer released from rest on a 55° slope of 5 m cells (a DEM's resolution): the start
    // state's speed is c = 3.1 m/s, so cfl 0.45 allows Δt = 0.72 s, in which gravity adds
    // g (tan θ − tan δ) Δt ≈ 8 m/s: the second stage's Courant number would be near 1.7.
    const NX: usize = 40;
    let d = core::f64::consts::PI / 180.0;
    let (dx, tan) = (5.0, libm::tan(55.0 * d));
    let mut zb = [[0.0; NX]; 1];
    for (i, z) in zb[0].iter_mut().enumerate() {
        *z = -tan * (i as f64 + 0.5) * dx + 1000.0;
    }
    let mut g = Grid::<f64, NX, 1>::new(dx, dx, zb).unwrap();
    for i in 10..30 {
        g.set(i, 0, Cell::at_rest(1.0)).unwrap();
    }
    let phys = Physics::new(G, Water, Coulomb::new(libm::tan(15.0 * d)).unwrap(), 1e-9).unwrap();
    let scheme = Scheme::new(Hll, Muscl(Minmod), 0.45).unwrap();
    let m = Model::of(scheme, phys, Hydrostatic, walls());
    for n in 0..20 {
        let r = m.step(&mut g, 10.0).unwrap();
        assert!(
            r.courant <= COURANT_LIMIT,
            "step {n}: Courant {}",
            r.courant
        );
        if n == 0 {
            assert!(r.retries >= 1 && r.dt < 0.5, "{r:?}");
        }
    }
}

#[test]
fn a_thin_strip_between_dry_ground_slides_at_the_exact_acceleration() {
    // A 2 cm strip 2 m long on a 35° slope of 0.1 m cells (drop 7 cm a cell, above the depth),
    // dry ground above and below, δ = 28°: its centre of mass accelerates at g (tan θ − tan δ)
    // (eq. 43 summed over the mass: the pressure forces cancel), margins included.
    const NX: usize = 200;
    let d = core::f64::consts::PI / 180.0;
    let (dx, tan, mu) = (0.1, libm::tan(35.0 * d), libm::tan(28.0 * d));
    let mut zb = [[0.0; NX]; 1];
    for (i, z) in zb[0].iter_mut().enumerate() {
        *z = -tan * (i as f64 + 0.5) * dx + 100.0;
    }
    let mut g = Grid::<f64, NX, 1>::new(dx, dx, zb).unwrap();
    for i in 20..40 {
        g.set(i, 0, Cell::at_rest(0.02)).unwrap();
    }
    let earth = Granular::from_angles(35.0 * d, 28.0 * d).unwrap();
    let phys = Physics::new(G, earth, Coulomb::new(mu).unwrap(), 1e-9).unwrap();
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let t = 1.0;
    run_to(
        &Model::of(scheme, phys, Hydrostatic, walls()),
        &mut g,
        t,
        10_000,
    );
    let (m, p) = g.cells()[0]
        .iter()
        .fold((0.0, 0.0), |(m, p), c| (m + c.h, p + c.hu));
    let (u, exact) = (p / m, G * (tan - mu) * t);
    assert!((u - exact).abs() < 0.02 * exact, "{u} vs {exact} m/s");
}

#[test]
fn a_thin_cell_above_a_lower_dry_cell_drains_on_terrain_that_steepens_downhill() {
    // A row of the avaKot DEM (5 m cells) where both cells' limited slopes pick the same
    // difference: without the wet/dry η rule the reconstructed surface of the 9 cm cell met
    // the dry cell's face bed exactly, h* = 0, and the cell kept its mass while the bed source
    // accelerated it without bound (2500 m/s measured).
    let zb = [[1731.4, 1727.1, 1720.1, 1709.7, 1700.4, 1686.7, 1678.5]];
    let mut g = Grid::<f64, 7, 1>::new(5.0, 5.0, zb).unwrap();
    g.set(
        3,
        0,
        Cell {
            h: 0.088,
            hu: 0.088 * 124.0,
            hv: 0.0,
        },
    )
    .unwrap();
    let d = core::f64::consts::PI / 180.0;
    let earth = Granular::from_angles(35.0 * d, 25.0 * d).unwrap();
    let phys = Physics::new(G, earth, Coulomb::new(libm::tan(25.0 * d)).unwrap(), 1e-3).unwrap();
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let bcs = Boundaries::all(Bc::Open);
    let m = Model::of(scheme, phys, Hydrostatic, bcs);
    for _ in 0..2 {
        m.step(&mut g, 1.0).unwrap();
    }
    let t = g.time();
    // Two steps at a Courant number near 0.45: a first-order upwind cell would keep
    // (1 − 0.45)² = 30 % of its mass; the outflow face's h* = min(η − z*, h) may throttle it
    // somewhat, but a third must have left (blocked, all of it stayed, and the blocked face's
    // zero wave speed let Δt grow to 1 s).
    let c = g.cells()[0][3];
    assert!(c.h < 0.67 * 0.088, "h {} after {t} s", c.h);
    assert!(c.hu / c.h < 130.0, "u {}", c.hu / c.h);
}

#[test]
fn reset_in_place_is_new_and_leaves_the_grid_alone_on_bad_input() {
    let zb = [[0.5, 0.25, 0.0], [0.1, 0.2, 0.3]];
    let made = Grid::<f64, 3, 2>::new(0.2, 0.4, zb).unwrap();
    let mut g = Grid::<f64, 3, 2>::blank();
    g.set(1, 1, Cell::at_rest(2.0)).unwrap();
    g.reset(0.2, 0.4, &zb).unwrap();
    assert_eq!(g, made);
    // A non-finite bed is refused and nothing is written.
    g.set(0, 0, Cell::at_rest(1.0)).unwrap();
    let before = g.clone();
    let bad = [[0.0, f64::NAN, 0.0], [0.0; 3]];
    assert!(g.reset(0.1, 0.1, &bad).is_err());
    assert!(g.reset(-1.0, 0.1, &zb).is_err());
    assert_eq!(g, before);
}

/// A channel whose ends are solid cells is the channel between edge walls, bit for bit: a dam
/// break of N cells between walls against the same N cells with two solid cells at each end
/// (and open edges beyond them), along x and along y (each as a line, and as the 2-D step on
/// the same row or column); the channel along y is the one along x with the momenta exchanged.
#[test]
fn solid_cells_are_walls_bit_for_bit() {
    const N: usize = 40;
    const M: usize = N + 4;
    let bed = |k: usize| 0.02 * libm::sin(k as f64);
    let depth = |k: usize| if k < N / 3 { 1.0 } else { 0.1 };
    let phys = Physics::new(G, Water, Frictionless, 1e-9).unwrap();
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let mw = Model::of(scheme, phys, Hydrostatic, walls());
    // Along x: open beyond the solid ends, walls south and north (a line).
    let along_x = |line: bool| {
        let mut zb = [[0.0; N]; 1];
        for (k, z) in zb[0].iter_mut().enumerate() {
            *z = bed(k);
        }
        let mut walls_x = Grid::<f64, N, 1>::new(0.1, 0.1, zb).unwrap();
        let mut zb = [[0.0; M]; 1];
        for (k, z) in zb[0].iter_mut().enumerate().skip(2).take(N) {
            *z = bed(k - 2);
        }
        let mut solid_x = Grid::<f64, M, 1>::new(0.1, 0.1, zb).unwrap();
        for k in [0, 1, M - 2, M - 1] {
            solid_x.set_solid(k, 0, true).unwrap();
        }
        for k in 0..N {
            walls_x.set(k, 0, Cell::at_rest(depth(k))).unwrap();
            solid_x.set(k + 2, 0, Cell::at_rest(depth(k))).unwrap();
        }
        assert!(solid_x.set(0, 0, Cell::at_rest(1.0)).is_err());
        let open_ends = Boundaries {
            west: Bc::Open,
            east: Bc::Open,
            ..walls()
        };
        let mw = mw.clone().with_line(line);
        let ms = Model::of(scheme, phys, Hydrostatic, open_ends).with_line(line);
        for n in 0..60 {
            let (a, b) = (
                mw.step(&mut walls_x, 0.05).unwrap(),
                ms.step(&mut solid_x, 0.05).unwrap(),
            );
            assert_eq!(a, b, "line {line}, step {n}");
            assert_eq!(
                &walls_x.cells()[0][..],
                &solid_x.cells()[0][2..M - 2],
                "line {line}, step {n}"
            );
        }
        assert!(solid_x.cells()[0][..2].iter().all(|c| *c == Cell::DRY));
        assert_eq!(walls_x.volume(), solid_x.volume());
        walls_x
    };
    // Along y: open beyond the solid ends, walls west and east (a line).
    let along_y = |line: bool| {
        let mut zb = [[0.0; 1]; N];
        for (k, z) in zb.iter_mut().enumerate() {
            z[0] = bed(k);
        }
        let mut walls_y = Grid::<f64, 1, N>::new(0.1, 0.1, zb).unwrap();
        let mut zb = [[0.0; 1]; M];
        for (k, z) in zb.iter_mut().enumerate().skip(2).take(N) {
            z[0] = bed(k - 2);
        }
        let mut solid_y = Grid::<f64, 1, M>::new(0.1, 0.1, zb).unwrap();
        for k in [0, 1, M - 2, M - 1] {
            solid_y.set_solid(0, k, true).unwrap();
        }
        for k in 0..N {
            walls_y.set(0, k, Cell::at_rest(depth(k))).unwrap();
            solid_y.set(0, k + 2, Cell::at_rest(depth(k))).unwrap();
        }
        let open_ends = Boundaries {
            south: Bc::Open,
            north: Bc::Open,
            ..walls()
        };
        let mw = mw.clone().with_line(line);
        let ms = Model::of(scheme, phys, Hydrostatic, open_ends).with_line(line);
        for n in 0..60 {
            let (a, b) = (
                mw.step(&mut walls_y, 0.05).unwrap(),
                ms.step(&mut solid_y, 0.05).unwrap(),
            );
            assert_eq!(a, b, "line {line}, step {n}");
            for k in 0..N {
                assert_eq!(
                    walls_y.cells()[k][0],
                    solid_y.cells()[k + 2][0],
                    "line {line}, step {n}, cell {k}"
                );
            }
        }
        walls_y
    };
    for line in [true, false] {
        let (walls_x, walls_y) = (along_x(line), along_y(line));
        for k in 0..N {
            let (x, y) = (walls_x.cells()[0][k], walls_y.cells()[k][0]);
            assert_eq!(
                (x.h, x.hu, x.hv),
                (y.h, y.hv, y.hu),
                "line {line}, cell {k}"
            );
        }
    }
}

/// A lake at rest around a solid block (an island of wall cells, one cell thick in places)
/// stays at rest, and a wave released beside it goes round it without losing mass.
#[test]
fn water_goes_round_a_solid_block_without_losing_mass() {
    const NX: usize = 20;
    const NY: usize = 12;
    let mut zb = [[0.0; NX]; NY];
    for (j, row) in zb.iter_mut().enumerate() {
        for (i, z) in row.iter_mut().enumerate() {
            *z = 0.01 * i as f64 + 0.02 * libm::cos(j as f64);
        }
    }
    let block =
        |i: usize, j: usize| (8..11).contains(&i) && (3..9).contains(&j) || (i, j) == (11, 5);
    let phys = Physics::new(G, Water, Frictionless, 1e-9).unwrap();
    let m = Model::of(
        Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap(),
        phys,
        Hydrostatic,
        walls(),
    );
    let mut g = Grid::<f64, NX, NY>::new(0.2, 0.2, zb).unwrap();
    for (j, row) in zb.iter().enumerate() {
        for (i, z) in row.iter().enumerate() {
            if block(i, j) {
                g.set_solid(i, j, true).unwrap();
            } else {
                g.set(i, j, Cell::at_rest(0.5 - z)).unwrap();
            }
        }
    }
    for _ in 0..100 {
        m.step(&mut g, 0.05).unwrap();
    }
    let worst = g
        .cells()
        .iter()
        .flatten()
        .zip(zb.iter().flatten())
        .map(|(c, z)| {
            if c.h > 0.0 {
                (c.hu.abs() + c.hv.abs()).max((c.h + z - 0.5).abs())
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max);
    std::println!("lake at rest round a solid block: {worst:.1e}");
    assert!(worst < 1e-12, "{worst:e}");
    // A wave west of the block: it reaches the east side round the block, the volume stays.
    for (j, row) in zb.iter().enumerate() {
        for (i, z) in row.iter().enumerate().take(3) {
            g.set(i, j, Cell::at_rest(1.0 - z)).unwrap();
        }
    }
    let v0 = g.volume();
    let t_end = g.time() + 3.0;
    run_to(&m, &mut g, t_end, 10_000);
    let east: f64 = (0..NY)
        .map(|j| g.cells()[j][NX - 1].h + zb[j][NX - 1] - 0.5)
        .sum();
    let dv = ((g.volume() - v0) / v0).abs();
    std::println!("wave round a solid block: |dV/V| {dv:.1e}, east edge rise {east:.3} m");
    assert!(dv < 1e-13, "{dv:e}");
    assert!(east > 0.05, "{east}");
    assert!((0..NY).all(|j| (0..NX).all(|i| !block(i, j) || g.cells()[j][i] == Cell::DRY)));
}

#[test]
fn the_edge_outflow_closes_the_volume_balance_with_inflow_and_outflow() {
    // Water flowing in at the west edge (q = 0.5 m²/s, h = 0.5 m) over a dry 2 % slope and out
    // through the open east edge: Σ h changes by exactly what the reports' outflow says.
    const NX: usize = 60;
    let mut zb = [[0.0; NX]; 2];
    for row in zb.iter_mut() {
        for (i, z) in row.iter_mut().enumerate() {
            *z = 10.0 - 0.02 * (i as f64 + 0.5) * 0.5;
        }
    }
    let mut g = Grid::<f64, NX, 2>::new(0.5, 0.5, zb).unwrap();
    let phys = Physics::new(G, Water, Frictionless, 1e-9).unwrap();
    let bcs = Boundaries {
        west: Bc::Inflow(crate::fv::Hydrograph::constant(0.5, 0.5).unwrap()),
        east: Bc::Open,
        south: Bc::Wall,
        north: Bc::Wall,
    };
    let m = Model::of(
        Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap(),
        phys,
        Hydrostatic,
        bcs,
    );
    let v0 = g.volume();
    let (mut net, mut came_in, mut went_out) = (0.0, false, false);
    m.advance_to(&mut g, 30.0, 100_000, |_, r| {
        net += r.outflow;
        came_in |= r.outflow < 0.0;
        went_out |= r.outflow > 0.0;
        ControlFlow::Continue(())
    })
    .unwrap();
    let v1 = g.volume();
    // In at 0.5 m²/s over the 1 m wide edge for 30 s: 15 m³, less what left at the east edge.
    assert!(came_in && went_out, "in {came_in}, out {went_out}");
    assert!((v0 - net - v1).abs() < 1e-12 * 15.0, "{v0} - {net} vs {v1}");
    assert!(net < 0.0 && -net < 15.0 + 1e-9, "{net}");
}

/// A first-order step is one forward-Euler stage of Godunov's scheme: on a flat channel between
/// walls, every cell of a first-order HLL step is U_i − Δt/Δx (F_i+½ − F_i−½), with the fluxes
/// written here from Toro's formulas (two-rarefaction wave speeds; a wall is the mirror image
/// of its cell), to round-off. The step's Δt is checked against cfl / max_i max(s_w, s_e)/Δx as
/// well. Heun's two stages differ from it by O(Δt²): here by 8e-2 m.
#[test]
fn a_first_order_step_is_one_euler_stage_of_godunovs_scheme() {
    const NX: usize = 12;
    let (dx, cfl) = (0.5, 0.45);
    let cell = |i: usize| {
        let x = i as f64;
        let h = 1.0 + 0.4 * libm::sin(0.7 * x) + if i >= NX / 2 { 0.3 } else { 0.0 };
        Cell {
            h,
            hu: h * (0.8 * libm::cos(0.4 * x) - 0.2),
            hv: 0.0,
        }
    };
    let mut g = Grid::<f64, NX, 1>::new(dx, dx, [[0.0; NX]; 1]).unwrap();
    for i in 0..NX {
        g.set(i, 0, cell(i)).unwrap();
    }
    let phys = Physics::new(G, Water, Frictionless, 1e-12).unwrap();
    let scheme = Scheme::new(Hll, FirstOrder, cfl).unwrap();
    let m = Model::of(scheme, phys, Hydrostatic, walls());
    let r = m.step(&mut g, 10.0).unwrap();
    // The textbook scheme: states (h, q), ghosts mirrored at both walls.
    let flux = |(hl, ql): (f64, f64), (hr, qr): (f64, f64)| -> ([f64; 2], f64) {
        let (ul, ur) = (ql / hl, qr / hr);
        let (cl, cr) = ((G * hl).sqrt(), (G * hr).sqrt());
        let u_star = (ul + ur) / 2.0 + cl - cr;
        let c_star = ((cl + cr) / 2.0 + (ul - ur) / 4.0).max(0.0);
        let sl = (ul - cl).min(u_star - c_star);
        let sr = (ur + cr).max(u_star + c_star);
        let fl = [ql, ql * ul + G * hl * hl / 2.0];
        let fr = [qr, qr * ur + G * hr * hr / 2.0];
        let f = if sl >= 0.0 {
            fl
        } else if sr <= 0.0 {
            fr
        } else {
            let d = sr - sl;
            [
                (sr * fl[0] - sl * fr[0] + sl * sr * (hr - hl)) / d,
                (sr * fl[1] - sl * fr[1] + sl * sr * (qr - ql)) / d,
            ]
        };
        (f, sl.abs().max(sr.abs()))
    };
    let state = |k: isize| {
        let c = cell(k.clamp(0, NX as isize - 1) as usize);
        let mirrored = k < 0 || k >= NX as isize;
        (c.h, if mirrored { -c.hu } else { c.hu })
    };
    let faces: std::vec::Vec<([f64; 2], f64)> = (0..=NX as isize)
        .map(|f| flux(state(f - 1), state(f)))
        .collect();
    let rate = (0..NX)
        .map(|i| faces[i].1.max(faces[i + 1].1) / dx)
        .fold(0.0, f64::max);
    let dt = cfl / rate;
    assert!((r.dt - dt).abs() <= 1e-14 * dt, "Δt {} against {dt}", r.dt);
    let (mut worst, mut change) = (0.0f64, 0.0f64);
    for (i, got) in g.cells()[0].iter().enumerate() {
        let (h0, q0) = state(i as isize);
        let ([f0w, f1w], _) = faces[i];
        let ([f0e, f1e], _) = faces[i + 1];
        let h = h0 - r.dt / dx * (f0e - f0w);
        let q = q0 - r.dt / dx * (f1e - f1w);
        worst = worst.max((got.h - h).abs()).max((got.hu - q).abs());
        change = change.max((h - h0).abs());
        assert_eq!(got.hv, 0.0);
    }
    assert!(
        worst < 1e-14,
        "first-order step against Godunov-HLL: {worst:e}"
    );
    // The test sees a step that moves the state: Heun's second stage would show.
    assert!(change > 1e-2, "largest change of depth {change:e}");
}
