//! Each law on the grid against its exact solution for a uniform layer on a plane: the whole
//! step (hyperbolic part, bed source, friction) must reproduce the law's history, stop a mass
//! exactly where the law says and never reverse it.

extern crate std;
use super::{Coulomb, FrictionLaw, MuI, Voellmy};
use crate::Error;
use crate::exact::{
    entrainment_state, mu_i_froude, mu_i_h_stop, sliding_acceleration, voellmy_speed,
};
use crate::flow::G;
use crate::fv::{
    Bc, Boundaries, Cell, ConstantK, Entraining, Erodible, ErodibleStore, Grid, Hll, Hydrostatic,
    Minmod, Model, Muscl, Parts, Physics, Scheme, Stop,
};
use core::ops::ControlFlow;
use std::vec::Vec;

const NX: usize = 240;

type Plane<F> = Parts<f64, Hll, Muscl<Minmod>, ConstantK<f64>, F, Hydrostatic>;

/// A uniform layer `h` (m) deep moving at `u0` (m/s) down a plane of slope `tan_theta`, NX
/// cells of `dx` (m), open at both ends, K = 1, with `law` and steps of at most `dt_max` (s).
fn plane<F: FrictionLaw<f64>>(
    law: F,
    tan_theta: f64,
    h: f64,
    u0: f64,
    dx: f64,
    dt_max: f64,
) -> (Model<Plane<F>>, Grid<f64, NX, 1>) {
    plane_on(law, tan_theta, h, u0, dx, dt_max)
}

/// [`plane`] on a grid with the erodible layer `B`.
fn plane_on<F: FrictionLaw<f64>, B: ErodibleStore<f64>>(
    law: F,
    tan_theta: f64,
    h: f64,
    u0: f64,
    dx: f64,
    dt_max: f64,
) -> (Model<Plane<F>>, Grid<f64, NX, 1, (), B>) {
    let mut zb = [[0.0; NX]; 1];
    for (i, z) in zb[0].iter_mut().enumerate() {
        *z = 1000.0 - tan_theta * (i as f64 + 0.5) * dx;
    }
    let mut g = Grid::<f64, NX, 1, (), B>::new(dx, dx, zb).unwrap();
    for i in 0..NX {
        g.set(
            i,
            0,
            Cell {
                h,
                hu: h * u0,
                hv: 0.0,
            },
        )
        .unwrap();
    }
    let phys = Physics::new(G, ConstantK::new(1.0).unwrap(), law, 1e-9).unwrap();
    let bcs = Boundaries {
        west: Bc::Open,
        east: Bc::Open,
        south: Bc::Wall,
        north: Bc::Wall,
    };
    let scheme = Scheme::new(Hll, Muscl(Minmod), 0.45).unwrap();
    let m = Model::of(scheme, phys, Hydrostatic, bcs)
        .with_dt_max(dt_max)
        .unwrap();
    (m, g)
}

/// The speed history (t, u) of the cell `probe` every `every` s up to `t_end`.
fn history<F: FrictionLaw<f64>, B: ErodibleStore<f64>>(
    m: &Model<Plane<F>>,
    g: &mut Grid<f64, NX, 1, (), B>,
    probe: usize,
    every: f64,
    t_end: f64,
) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < t_end {
        t += every;
        let a = m
            .advance_to(g, t, 1_000_000, |_, _| ControlFlow::Continue(()))
            .unwrap();
        assert_eq!(a.stop, Stop::Reached);
        let c = g.cells()[0][probe];
        out.push((t, if c.h > 0.0 { c.hu / c.h } else { 0.0 }));
    }
    out
}

#[test]
fn voellmy_follows_the_tanh_law_at_first_order_and_reaches_the_terminal_speed_exactly() {
    // tan θ = 0.5, μ = 0.2, ξ = 500 m/s², h = 1 m: u∞ = (500 · 0.3)^½ = 12.25 m/s, reached on
    // the time scale u∞ / (g (tan θ − μ)) = 4.2 s. The open west edge lets a rarefaction in at
    // u + c ≤ 15.4 m/s: after 8 s it is 123 m in; the probe is at 220 m.
    let (tan, mu, xi, h) = (0.5, 0.2, 500.0, 1.0);
    let law = Voellmy::new(mu, xi).unwrap();
    let mut errs = Vec::new();
    for dt_max in [0.008, 0.004] {
        let (m, mut g) = plane(law, tan, h, 0.0, 1.0, dt_max);
        let hist = history(&m, &mut g, 220, 0.5, 8.0);
        let worst = hist
            .iter()
            .map(|&(t, u)| {
                (u - voellmy_speed(G, tan, mu, xi, h, t)).abs() / (xi * h * 0.3f64).sqrt()
            })
            .fold(0.0, f64::max);
        errs.push(worst);
    }
    // Within 1e-3 of u∞ at Δt ≤ 4 ms, and first order: halving Δt halves the error.
    std::println!("Voellmy tanh law, worst |u - u_exact| / u_inf at dt 8 / 4 ms: {errs:?}");
    assert!(errs[1] < 1e-3, "{errs:?}");
    let order = libm::log2(errs[0] / errs[1]);
    assert!((order - 1.0).abs() < 0.15, "order {order} ({errs:?})");
    // Started at u∞ the layer stays at u∞ to round-off, at the CFL time step (≈ 29 ms).
    let u_inf = (xi * h * (tan - mu)).sqrt();
    let (m, mut g) = plane(law, tan, h, u_inf, 1.0, 1.0);
    let hist = history(&m, &mut g, 220, 1.0, 4.0);
    for (t, u) in hist {
        assert!((u - u_inf).abs() < 1e-12 * u_inf, "t = {t}: {u} vs {u_inf}");
    }
}

#[test]
fn voellmy_stops_a_decelerating_layer_at_the_exact_time_and_holds_it() {
    // tan θ = 0.1 < μ = 0.3: du/dt = −a − k u², a = g (μ − tan θ), k = g / (ξ h), from
    // u0 = 8 m/s; exact stop at t_s = atan(u0 (k/a)^½) / (a k)^½ = 3.93 s.
    let (tan, mu, xi, h, u0) = (0.1, 0.3, 1000.0, 1.0, 8.0);
    let (a, k) = (G * (mu - tan), G / (xi * h));
    let t_stop = libm::atan(u0 * (k / a).sqrt()) / (a * k).sqrt();
    let exact = |t: f64| {
        if t >= t_stop {
            0.0
        } else {
            (a / k).sqrt() * libm::tan(libm::atan(u0 * (k / a).sqrt()) - (a * k).sqrt() * t)
        }
    };
    let (m, mut g) = plane(Voellmy::new(mu, xi).unwrap(), tan, h, u0, 1.0, 0.005);
    let hist = history(&m, &mut g, 220, 0.25, 8.0);
    let mut last = f64::INFINITY;
    for &(t, u) in &hist {
        assert!(
            u >= 0.0 && u <= last,
            "t = {t}: {u} after {last} (reversed or rose)"
        );
        assert!(
            (u - exact(t)).abs() < 2e-3 * u0,
            "t = {t}: {u} vs {}",
            exact(t)
        );
        if t > t_stop + 0.05 {
            assert_eq!(u, 0.0, "t = {t}: still moving");
        }
        last = u;
    }
}

#[test]
fn a_voellmy_layer_below_its_yield_depth_stays_at_rest_and_one_above_moves() {
    // tan θ − μ = 0.3, τ_y/ρ = 1.5 m²/s² (3 kPa at 2000 kg/m³): h_y = 0.51 m.
    let law = Voellmy::new(0.2, 1000.0).unwrap().with_yield(1.5).unwrap();
    let h_y = 1.5 / (G * 0.3);
    for (h, moves) in [(0.9 * h_y, false), (1.1 * h_y, true)] {
        let (m, mut g) = plane(law, 0.5, h, 0.0, 1.0, 1.0);
        let hist = history(&m, &mut g, 120, 0.5, 2.0);
        let moving = hist.iter().any(|&(_, u)| u != 0.0);
        assert_eq!(moving, moves, "h = {h} against h_y = {h_y}: {hist:?}");
        if moves {
            // The yield stress acts as extra Coulomb friction τ_y/(ρ h) per unit depth.
            let acc = G * 0.3 - 1.5 / h;
            let (t, u) = hist[0];
            assert!((u / t - acc).abs() < 0.02 * acc, "{} vs {acc}", u / t);
        }
    }
}

#[test]
fn mu_i_flows_at_the_flow_rule_above_h_stop_and_stops_below() {
    // Pouliquen & Forterre's glass beads (δ1 = 21°, δ2 = 30.7°, β = 0.136, L = 0.65 mm) on
    // 25°: h_stop = 1.0 mm. A 3 mm layer tends to Fr = β h / h_stop = 0.41 (u = 0.070 m/s).
    let d = core::f64::consts::PI / 180.0;
    let (mu1, mu2, beta, l) = (libm::tan(21.0 * d), libm::tan(30.7 * d), 0.136, 0.65e-3);
    let tan = libm::tan(25.0 * d);
    let law = MuI::new(mu1, mu2, beta, l).unwrap();
    let h_stop = mu_i_h_stop(mu1, mu2, l, tan);
    assert!((h_stop - 1.0e-3).abs() < 0.05e-3, "{h_stop}");
    // The steady flow is a fixed point of the step: started on it, the layer stays on it, to
    // the round-off of the bed's 1 mm drops per cell taken from elevations near 1000 m (1e-10).
    let h = 3.0 * h_stop;
    let fr = mu_i_froude(mu1, mu2, beta, l, tan, h);
    let u_steady = fr * (G * h).sqrt();
    let (m, mut g) = plane(law, tan, h, u_steady, 2e-3, 1.0);
    for (t, u) in history(&m, &mut g, 220, 0.1, 0.5) {
        assert!(
            (u - u_steady).abs() < 1e-9 * u_steady,
            "t = {t}: {u} vs {u_steady}"
        );
    }
    // From rest it reaches the flow rule (relaxing at about 7 /s; the west edge's rarefaction,
    // at u + c = 0.24 m/s, is 0.6 m in at 2.5 s, the probe 0.88 m).
    let (m, mut g) = plane(law, tan, h, 0.0, 4e-3, 1.0);
    let hist = history(&m, &mut g, 220, 0.25, 2.5);
    let (_, u_end) = hist[hist.len() - 1];
    assert!(
        (u_end - u_steady).abs() < 1e-6 * u_steady,
        "{u_end} vs {u_steady}"
    );
    // Thinner than h_stop: never moves; a moving thin layer stops and stays stopped. At
    // 0.5 h_stop μ_stop = 0.502 holds the slope's 0.466 with a margin of 8 %; at 0.8 h_stop
    // (a margin of 2.5 %) the numerical viscosity of the scheme at the front of motion coming
    // from the open west edge (momentum carried into a resting cell by the flux's diffusion)
    // sets the stopped layer moving again, one cell per stage.
    for u0 in [0.0, 0.05] {
        let (m, mut g) = plane(law, tan, 0.5 * h_stop, u0, 2e-3, 1.0);
        let hist = history(&m, &mut g, 220, 0.1, 1.0);
        let mut last = f64::INFINITY;
        for &(t, u) in &hist {
            assert!(u >= 0.0 && u <= last, "t = {t}: {u} after {last}");
            last = u;
        }
        assert_eq!(last, 0.0, "u0 = {u0}: {hist:?}");
    }
}

#[test]
fn coulomb_on_the_plane_keeps_the_exact_acceleration() {
    // The law through the new signature: a uniform layer slides at g (tan θ − μ), to round-off
    // on this mild slope at second order.
    let (tan, mu) = (0.5, 0.3);
    let (m, mut g) = plane(Coulomb::new(mu).unwrap(), tan, 1.0, 0.0, 1.0, 0.01);
    for (t, u) in history(&m, &mut g, 220, 0.5, 2.0) {
        let exact = sliding_acceleration(G, tan, mu) * t;
        assert!((u - exact).abs() < 1e-9 * exact, "t = {t}: {u} vs {exact}");
    }
}

type Eroding = Grid<f64, NX, 1, (), Erodible<f64, NX, 1>>;

#[test]
fn entrainment_follows_the_growth_law_at_first_order() {
    // Coulomb μ = 0.3 on tan θ = 0.5 (a = 1.96 m/s²) over 100 m of erodible bed, E_s = 0.01 /m:
    // u∞ = (a / E_s)^½ = 14.0 m/s, time scale u∞ / a = 7.1 s; in 8 s h grows from 1 to 1.71 m.
    let (tan, mu, e_s, h0) = (0.5, 0.3, 0.01, 1.0);
    let law = Entraining::new(Coulomb::new(mu).unwrap(), e_s).unwrap();
    let mut errs = Vec::new();
    for dt_max in [0.008, 0.004] {
        let (m, mut g) = plane_on::<_, Erodible<f64, NX, 1>>(law, tan, h0, 0.0, 1.0, dt_max);
        for i in 0..NX {
            g.set_erodible(i, 0, 100.0).unwrap();
        }
        let mut worst = 0.0f64;
        for k in 1..=16 {
            let t = 0.5 * k as f64;
            m.advance_to(&mut g, t, 1_000_000, |_, _| ControlFlow::Continue(()))
                .unwrap();
            let c = g.cells()[0][220];
            let (h, u) = entrainment_state(G, tan, mu, e_s, h0, t);
            let u_inf = (G * (tan - mu) / e_s).sqrt();
            worst = worst
                .max((c.h - h).abs() / h)
                .max((c.hu / c.h - u).abs() / u_inf);
            // What the cell gained its bed lost, to round-off.
            let e = g.erodible()[220];
            assert!((c.h + e - (h0 + 100.0)).abs() < 1e-12 * 101.0, "t = {t}");
        }
        errs.push(worst);
    }
    std::println!("entrainment growth law, worst relative error at dt 8 / 4 ms: {errs:?}");
    assert!(errs[1] < 1e-3, "{errs:?}");
    let order = libm::log2(errs[0] / errs[1]);
    assert!((order - 1.0).abs() < 0.15, "order {order} ({errs:?})");
}

#[test]
fn entrainment_stops_at_the_erodible_depth_and_conserves_the_volume() {
    // The same layer over 0.2 m of erodible bed, in a closed basin (walls): each cell gains
    // exactly its 0.2 m and no more, and Σ h + Σ e never changes (to round-off).
    let law = Entraining::new(Coulomb::new(0.3).unwrap(), 0.05).unwrap();
    let (m, mut g) = plane_on::<_, Erodible<f64, NX, 1>>(law, 0.5, 1.0, 0.0, 1.0, 1.0);
    for i in 0..NX {
        g.set_erodible(i, 0, 0.2).unwrap();
    }
    let m = m.with_boundaries(Boundaries::all(Bc::Wall));
    let total = |g: &Eroding| g.volume() + g.erodible().iter().sum::<f64>();
    let before = total(&g);
    for k in 1..=20 {
        m.advance_to(
            &mut g,
            k as f64,
            1_000_000,
            |_, _| ControlFlow::Continue(()),
        )
        .unwrap();
        assert!((total(&g) - before).abs() < 1e-13 * before, "t = {k}");
        assert!(g.erodible().iter().all(|&e| (0.0..=0.2).contains(&e)));
    }
    // In the middle of the plane the bed is gone: the cell moved fast enough for long enough.
    assert_eq!(g.erodible()[120], 0.0);
    // A law without entrainment leaves the layer alone; one with it needs the layer.
    let (m, mut g) =
        plane_on::<_, Erodible<f64, NX, 1>>(Coulomb::new(0.3).unwrap(), 0.5, 1.0, 0.0, 1.0, 1.0);
    g.set_erodible(5, 0, 0.2).unwrap();
    m.advance_to(&mut g, 1.0, 1000, |_, _| ControlFlow::Continue(()))
        .unwrap();
    assert_eq!(g.erodible()[5], 0.2);
    let (m, mut g) = plane(law, 0.5, 1.0, 0.0, 1.0, 1.0);
    assert!(matches!(m.step(&mut g, 0.1), Err(Error::Storage { .. })));
    let mut plain = Grid::<f64, 4, 1>::new(1.0, 1.0, [[0.0; 4]]).unwrap();
    assert!(plain.set_erodible(0, 0, 1.0).is_err());
}
