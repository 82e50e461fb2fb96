//! The monitoring-station loop (`talus_kernel::station`) against truths that do not come from it:
//!
//! * arrival time: constant supercritical inflow (h0, u0) into a dry channel where the bed drive
//!   and the Coulomb friction cancel (tan δ = tan θ) or on a flat frictionless bed. For u > 0 the
//!   equations are then those of a flat frictionless channel, whose solution is a centred
//!   rarefaction onto the dry bed (the Ritter solution moved by u0): with c = (K g h)^½,
//!   u + 2c = u0 + 2c0 across it, so the depth h_a is reached at x/t = u0 + 2c0 − 3 (K g h_a)^½.
//!   Because u0 ≥ c0 the whole wave lies in x > 0 and the inflow is the exact boundary;
//! * peak depth: a long constant inflow reaches the steady state, q_in = q_out. With tan δ =
//!   tan θ the steady flow is uniform at the inflow depth; on a frictionless slope it accelerates,
//!   and the depth at the target is the supercritical root of Bernoulli's equation
//!   K h + q²/(2 g h²) + z_b = const (solved here by bisection);
//! * peak basal pressure: hydrostatically ρ g h at the bed (eq. 32 without its nonhydrostatic
//!   part), of the peak depth;
//! * bad readings of every kind leave the station exactly as it was; a gap routes the held
//!   inflow; the replay command reproduces the flags the example data was built with;
//! * the firmware's demo station (`kernel/firmware/src/station_demo.rs`) warns of a surge;
//! * faults injected into a clean surge by `station::fault::FaultInjector` get their flags, the
//!   rejected ones change nothing, and with only those the warnings are the clean stream's.
//!
//! Every test prints what it measured (`--nocapture`) before it asserts.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use talus_kernel::flow::G;
use talus_kernel::fv::{
    Bc, Boundaries, Boussinesq, ConstantK, Coulomb, EarthPressureLaw, FixedScratch, FrictionLaw,
    Frictionless, Grid, Hllc, Hydrostatic, Minmod, Model, Muscl, Parts, Physics, Scheme,
};
use talus_kernel::station::fault::{Clock, Fault, FaultInjector, Field, Schedule, Spike};
use talus_kernel::station::{
    Channel, Forecast, Gauge, InflowForecast, Prediction, Reading, ReadingFlag, Station,
    Thresholds, WarningLevel,
};

const RHO: f64 = 2000.0;

type Sch = Scheme<f64, Hllc, Muscl<Minmod>>;

fn scheme() -> Sch {
    Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap()
}

fn gauge() -> Gauge<f64> {
    Gauge::new(10.0, 50.0, 30.0).unwrap()
}

fn thresholds(arrival: f64) -> Thresholds<f64> {
    Thresholds::new(arrival, 0.5, 2.0, 30.0).unwrap()
}

/// The config of the stations here: HLLC, MUSCL-minmod, the laws `E`, `F` and dispersion `D`.
type Cfg<E, F, D> = Parts<f64, Hllc, Muscl<Minmod>, E, F, D>;

/// The model of a station: the scheme with `phys` and `disp` (the station sets the boundaries).
fn model<E: EarthPressureLaw<f64>, F: FrictionLaw<f64>, D: FixedScratch<f64, 1, 1>>(
    phys: Physics<f64, E, F>,
    disp: D,
) -> Model<Cfg<E, F, D>> {
    Model::of(scheme(), phys, disp, Boundaries::all(Bc::Wall))
}

/// A station on `channel` with the physics `phys`, dispersion `disp` and a forecast of
/// `horizon` seconds.
fn station<E, F, D, const NX: usize>(
    channel: &Channel<f64, NX>,
    phys: Physics<f64, E, F>,
    disp: D,
    horizon: f64,
    arrival: f64,
) -> Station<Cfg<E, F, D>, 64, NX>
where
    E: EarthPressureLaw<f64>,
    F: FrictionLaw<f64>,
    D: FixedScratch<f64, NX, 1> + FixedScratch<f64, 1, 1>,
{
    Station::new(
        channel,
        model(phys, disp),
        gauge(),
        Forecast::new(horizon, 1_000_000, InflowForecast::Hold).unwrap(),
        thresholds(arrival),
        RHO,
    )
    .unwrap()
}

/// The rarefaction's arrival time of depth `ha` at `x` for inflow (h0, u0), c² = K g h.
fn arrival_closed_form(k: f64, h0: f64, u0: f64, ha: f64, x: f64) -> f64 {
    let c0 = (k * G * h0).sqrt();
    x / (u0 + 2.0 * c0 - 3.0 * (k * G * ha).sqrt())
}

/// The first prediction of a station fed a constant reading (h0, u0) at t = 0: the forecast
/// alone routes the inflow down the dry channel.
fn first_prediction<E, F, D, const NX: usize>(
    st: &mut Station<Cfg<E, F, D>, 64, NX>,
    h0: f64,
    u0: f64,
) -> Prediction<f64>
where
    E: EarthPressureLaw<f64>,
    F: FrictionLaw<f64>,
    D: FixedScratch<f64, NX, 1>,
{
    let up = st
        .push(Reading {
            t: 0.0,
            depth: h0,
            velocity: Some(u0),
        })
        .unwrap();
    assert_eq!(up.flag, ReadingFlag::Ok);
    up.prediction.unwrap()
}

/// Arrival at x = 500 m of a 1 m inflow at F = 1.5, K = `k`, on three resolutions of a 1 km
/// channel; returns the relative errors.
fn arrival_errors<E: EarthPressureLaw<f64>, F: FrictionLaw<f64>>(
    name: &str,
    k: f64,
    tan_theta: f64,
    phys: Physics<f64, E, F>,
) -> ([f64; 3], f64) {
    let (h0, ha, x) = (1.0, 0.05, 500.0);
    let u0 = 1.5 * (k * G * h0).sqrt();
    fn one<E: EarthPressureLaw<f64>, F: FrictionLaw<f64>, const NX: usize>(
        tan_theta: f64,
        phys: Physics<f64, E, F>,
        (h0, u0, ha, x): (f64, f64, f64, f64),
    ) -> (f64, f64) {
        let dx = 1000.0 / NX as f64;
        let ch = Channel::<f64, NX>::uniform(dx, tan_theta, x).unwrap();
        // The target cell's centre is where the arrival is measured.
        let xc = ch.target_x();
        let mut st = station(&ch, phys, Hydrostatic, 120.0, ha);
        let p = first_prediction(&mut st, h0, u0);
        (p.arrival.unwrap(), xc)
    }
    let args = (h0, u0, ha, x);
    let runs = [
        one::<E, F, 100>(tan_theta, phys, args),
        one::<E, F, 200>(tan_theta, phys, args),
        one::<E, F, 400>(tan_theta, phys, args),
    ];
    let errs = runs.map(|(t, xc)| {
        let truth = arrival_closed_form(k, h0, u0, ha, xc);
        (t - truth) / truth
    });
    let truth = arrival_closed_form(k, h0, u0, ha, runs[2].1);
    // The three targets are cell centres 5, 2.5 and 1.25 m past 500 m: compare the arrival
    // speeds x/t, which the rarefaction makes independent of x.
    let speed = |(t, xc): (f64, f64)| xc / t;
    let rich = (2.0 * speed(runs[2]) - speed(runs[1])) / (truth.recip() * runs[2].1) - 1.0;
    println!(
        "{name}: arrival of {ha} m at {x} m, closed form {truth:.3} s; model {:.3} / {:.3} / {:.3} s at dx = 10 / 5 / 2.5 m; relative errors {:+.2e} {:+.2e} {:+.2e}; orders {:.2} {:.2}; Richardson extrapolated speed {rich:+.1e}",
        runs[0].0,
        runs[1].0,
        runs[2].0,
        errs[0],
        errs[1],
        errs[2],
        (errs[0] / errs[1]).abs().log2(),
        (errs[1] / errs[2]).abs().log2(),
    );
    (errs, rich)
}

#[test]
fn arrival_time_converges_to_the_rarefaction_front() {
    let d = 10f64.to_radians().tan();
    let cases = [
        arrival_errors(
            "water, flat, frictionless",
            1.0,
            0.0,
            Physics::new(G, ConstantK::new(1.0).unwrap(), Frictionless, 1e-8).unwrap(),
        ),
        arrival_errors(
            "K = 1.5, 10 degree slope, tan delta = tan theta",
            1.5,
            d,
            Physics::new(
                G,
                ConstantK::new(1.5).unwrap(),
                Coulomb::new(d).unwrap(),
                1e-8,
            )
            .unwrap(),
        ),
    ];
    for (errs, richardson) in cases {
        assert!(errs[2].abs() < 0.04, "finest error {:e}", errs[2]);
        // Refining dx fourfold shrinks the error at least fourfold, and the first-order
        // Richardson extrapolation of the two finest runs is within 0.5 % of the closed form.
        assert!(errs[2].abs() < errs[0].abs() / 4.0, "{errs:?}");
        assert!(richardson.abs() < 5e-3, "Richardson {richardson:e}");
    }
}

/// Peak depth at 500 m of a 1 km channel on three resolutions for a long constant inflow
/// (1 m at F = 1.5, K = 1), with the physics `phys` on the slope `tan_theta`, against the steady
/// depth `steady(x)`; returns the relative errors and the first-order Richardson extrapolation's.
fn steady_errors<F: FrictionLaw<f64>>(
    name: &str,
    horizon: f64,
    tan_theta: f64,
    friction: F,
    steady: impl Fn(f64) -> f64,
) -> ([f64; 3], f64) {
    let (h0, u0) = (1.0, 1.5 * G.sqrt());
    fn one<F: FrictionLaw<f64>, const NX: usize>(
        horizon: f64,
        tan: f64,
        f: F,
        h0: f64,
        u0: f64,
    ) -> (f64, Prediction<f64>) {
        let phys = Physics::new(G, ConstantK::new(1.0).unwrap(), f, 1e-8).unwrap();
        let ch = Channel::<f64, NX>::uniform(1000.0 / NX as f64, tan, 500.0).unwrap();
        let mut st = station(&ch, phys, Hydrostatic, horizon, 0.05);
        (ch.target_x(), first_prediction(&mut st, h0, u0))
    }
    let runs = [
        one::<F, 100>(horizon, tan_theta, friction, h0, u0),
        one::<F, 200>(horizon, tan_theta, friction, h0, u0),
        one::<F, 400>(horizon, tan_theta, friction, h0, u0),
    ];
    let mut errs = [0.0; 3];
    for (e, (xc, p)) in errs.iter_mut().zip(&runs) {
        let hs = steady(*xc);
        *e = (p.peak_depth - hs) / hs;
        let identity = (p.peak_bed_pressure - RHO * G * p.peak_depth) / p.peak_bed_pressure;
        println!(
            "{name}, dx = {:.1} m: peak depth {:.5} m against the steady {hs:.5} m ({e:+.2e}); peak bed pressure {:.1} Pa, rho g h_peak {:.1} Pa ({identity:+.0e}), rho g h_steady {:.1} Pa",
            2.0 * (*xc - 500.0),
            p.peak_depth,
            p.peak_bed_pressure,
            RHO * G * p.peak_depth,
            RHO * G * hs
        );
        // Hydrostatic: ρ g h at the bed, of the same cell at the same time (eq. 32, p_nh = 0).
        assert!(identity.abs() < 1e-14);
    }
    let rich = 2.0 * errs[2] - errs[1];
    println!(
        "{name}: orders {:.2} {:.2}; Richardson {rich:+.1e}",
        (errs[0] / errs[1]).abs().log2(),
        (errs[1] / errs[2]).abs().log2()
    );
    (errs, rich)
}

/// The supercritical depth of Bernoulli's equation h + q²/(2 g h²) = e, by bisection between
/// 1e-6 m and the critical depth (q²/g)^(1/3).
fn supercritical_depth(q: f64, e: f64) -> f64 {
    let hc = (q * q / G).cbrt();
    let f = |h: f64| h + q * q / (2.0 * G * h * h) - e;
    let (mut lo, mut hi) = (1e-6, hc);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

#[test]
fn peak_depth_and_bed_pressure_reach_the_steady_flow() {
    let (h0, u0) = (1.0, 1.5 * G.sqrt());
    // Flat and frictionless: the steady flow is uniform at the inflow depth (q_in = q_out).
    // The rarefaction's tail, behind which the flow is steady, passes 500 m at t = 500 m /
    // (u0 − c0) = 319 s on the flat channel; 600 s covers it.
    let (flat, _) = steady_errors("flat, frictionless", 600.0, 0.0, Frictionless, |_| h0);
    assert!(flat.iter().all(|e| e.abs() < 1e-4), "{flat:?}");
    // Accelerating: frictionless 2 % slope; energy at the gauge (x = 0, z_b = 0) against x.
    let e0 = h0 + u0 * u0 / (2.0 * G);
    let (errs, rich) = steady_errors("frictionless 2 % slope", 600.0, 0.02, Frictionless, |x| {
        supercritical_depth(h0 * u0, e0 + 0.02 * x)
    });
    assert!(
        errs[1].abs() < errs[0].abs() && errs[2].abs() < errs[1].abs(),
        "{errs:?}"
    );
    assert!(
        errs[2].abs() < 3e-3 && rich.abs() < 2e-3,
        "{errs:?}, Richardson {rich:e}"
    );
}

/// The same with Coulomb friction on a 10° slope, tan δ = tan θ: the steady flow is uniform at
/// the inflow depth. The inflow's rarefaction tail moves at u0 − c0 = 1.57 m/s and passes 500 m
/// after 318 s, so the horizon is 600 s. (Before the open and inflow ghosts continued the bed's
/// slope, the edges choked this flow: 0.364 / 0.497 / 0.580 m at dx = 10 / 5 / 2.5 m.)
#[test]
fn peak_depth_reaches_the_uniform_flow_on_a_coulomb_slope() {
    let d = 10f64.to_radians().tan();
    let (errs, rich) = steady_errors(
        "10 degrees, tan delta = tan theta",
        600.0,
        d,
        Coulomb::new(d).unwrap(),
        |_| 1.0,
    );
    assert!(
        errs[2].abs() < 2e-2 && rich.abs() < 1e-2,
        "{errs:?}, Richardson {rich:e}"
    );
}

#[test]
fn boussinesq_station_has_hydrostatic_pressure_in_uniform_flow() {
    // In the uniform steady flow the nonhydrostatic bed pressure vanishes (no curvature, no
    // acceleration): the Boussinesq station's peak basal pressure is that of its peak depth.
    let (h0, k) = (1.0, 1.0);
    let u0 = 1.5 * (k * G * h0).sqrt();
    let phys = Physics::new(G, ConstantK::new(k).unwrap(), Frictionless, 1e-8).unwrap();
    let ch = Channel::<f64, 200>::uniform(5.0, 0.0, 500.0).unwrap();
    let mut st = station(&ch, phys, Boussinesq::new(3.0).unwrap(), 200.0, 0.05);
    let p = first_prediction(&mut st, h0, u0);
    // Let the front pass, then predict again from the steady flow.
    for i in 1..=40 {
        st.push(Reading {
            t: 5.0 * i as f64,
            depth: h0,
            velocity: Some(u0),
        })
        .unwrap();
    }
    let later = *st.prediction().unwrap();
    let ratio = later.peak_bed_pressure / (RHO * G * later.peak_depth);
    println!(
        "Boussinesq: first peak {:.5} m, {:.1} Pa; from t = 200 s: peak {:.6} m, bed pressure / rho g h = {ratio:.6}",
        p.peak_depth, p.peak_bed_pressure, later.peak_depth
    );
    assert!((later.peak_depth - h0).abs() < 1e-3);
    assert!((ratio - 1.0).abs() < 1e-3);
}

type WaterStation = Station<Cfg<ConstantK<f64>, Frictionless, Hydrostatic>, 8, 50>;

fn small_station(max_gap: f64) -> WaterStation {
    let ch = Channel::<f64, 50>::uniform(10.0, 0.05, 300.0).unwrap();
    let phys = Physics::new(G, ConstantK::new(1.0).unwrap(), Frictionless, 1e-8).unwrap();
    Station::new(
        &ch,
        model(phys, Hydrostatic),
        Gauge::new(5.0, 20.0, max_gap).unwrap(),
        Forecast::new(60.0, 100_000, InflowForecast::Hold).unwrap(),
        Thresholds::new(0.05, 0.3, 1.0, 20.0).unwrap(),
        RHO,
    )
    .unwrap()
}

fn reading(t: f64, depth: f64, velocity: Option<f64>) -> Reading<f64> {
    Reading { t, depth, velocity }
}

#[test]
fn bad_readings_are_flagged_and_change_nothing() {
    let mut st = small_station(30.0);
    for (t, h) in [(0.0, 0.2), (2.0, 0.4), (4.0, 0.5)] {
        assert_eq!(
            st.push(reading(t, h, Some(2.0))).unwrap().flag,
            ReadingFlag::Ok
        );
    }
    let bad = [
        (reading(f64::NAN, 0.5, None), "not-finite"),
        (reading(6.0, f64::NAN, None), "not-finite"),
        (reading(6.0, f64::INFINITY, None), "not-finite"),
        (reading(6.0, 0.5, Some(f64::NAN)), "not-finite"),
        (reading(6.0, -0.01, None), "negative"),
        (reading(6.0, 0.5, Some(-1.0)), "negative"),
        (reading(6.0, 5.5, None), "out-of-range"),
        (reading(6.0, 0.5, Some(25.0)), "out-of-range"),
        (reading(2e12, 0.5, None), "out-of-range"),
        (reading(3.0, 0.5, None), "time-backwards"),
        (reading(4.0, 0.5, None), "time-backwards"),
        (reading(6.0, 1e-300, Some(1e-300)), "ok"),
    ];
    for (r, name) in bad {
        let before = st.clone();
        let before_bytes = format!("{before:?}");
        let up = st.push(r).unwrap();
        println!("{r:?}: {:?}", up.flag);
        assert_eq!(up.flag.name(), name);
        if name == "ok" {
            continue;
        }
        assert!(up.prediction.is_none());
        assert!(st == before, "{r:?} changed the station");
        assert_eq!(format!("{st:?}"), before_bytes);
    }
    // A clock jump far ahead that the step budget cannot route: skipped, the state unchanged,
    // and the true reading after it is routed as if it had not come.
    let mut tight = small_station(1e9);
    tight.push(reading(0.0, 0.5, Some(2.0))).unwrap();
    tight.push(reading(1.0, 0.5, Some(2.0))).unwrap();
    let mut control = tight.clone();
    let up = tight.push(reading(1e9, 0.5, Some(2.0))).unwrap();
    println!("clock jump: {:?}", up.flag);
    assert_eq!(up.flag.name(), "too-long");
    let a = tight.push(reading(2.0, 0.5, Some(2.0))).unwrap();
    let b = control.push(reading(2.0, 0.5, Some(2.0))).unwrap();
    assert_eq!(a, b, "the reading after the jump");
    assert!(tight == control, "the jump changed the station");
    // Two in a row: the readings go on after the jump; the channel keeps what it routed, the
    // readings behind it are skipped, and the next after it routes on.
    assert_eq!(
        tight
            .push(reading(1e9, 0.5, Some(2.0)))
            .unwrap()
            .flag
            .name(),
        "too-long"
    );
    assert_eq!(
        tight
            .push(reading(1e9 + 1.0, 0.5, Some(2.0)))
            .unwrap()
            .flag
            .name(),
        "too-long"
    );
    let mut t = 3.0;
    let after = loop {
        let up = tight.push(reading(t, 0.5, Some(2.0))).unwrap();
        if up.flag.name() != "time-backwards" {
            break up;
        }
        t += 1.0;
        assert!(t < 1e5, "the readings never pass the routed time");
    };
    println!(
        "true readings skipped up to t = {t} s; then {:?}",
        after.flag
    );
    assert!(t > 3.0 && after.flag.accepted(), "{:?}", after.flag);
    assert_eq!(after.prediction.unwrap().time, t);
}

#[test]
fn a_gap_routes_the_held_inflow_and_the_station_carries_on() {
    // Readings every 2 s, an outage from 10 s to 70 s (max_gap 30 s), then readings again.
    let series = |after: f64| -> Vec<Reading<f64>> {
        let mut v: Vec<Reading<f64>> = (0..=5)
            .map(|i| reading(2.0 * i as f64, 0.1 * (i + 1) as f64, Some(2.0)))
            .collect();
        v.push(reading(70.0, after, Some(2.5)));
        v.extend((1..=5).map(|i| reading(70.0 + 2.0 * i as f64, 0.3, None)));
        v
    };
    let mut a = small_station(30.0);
    let flags: Vec<ReadingFlag> = series(0.8)
        .into_iter()
        .map(|r| a.push(r).unwrap().flag)
        .collect();
    println!(
        "flags: {:?}",
        flags.iter().map(|f| f.name()).collect::<Vec<_>>()
    );
    assert_eq!(flags[6], ReadingFlag::Gap { dt: 60.0 });
    assert!(
        flags
            .iter()
            .enumerate()
            .all(|(i, f)| i == 6 || *f == ReadingFlag::Ok)
    );
    assert_eq!(a.latest().unwrap().t, 80.0);
    // Across the gap the inflow of the reading before it (0.6 m, 2 m/s) is held: the same
    // channel as a station whose last reading before the gap is repeated at 70 s.
    let mut a = small_station(30.0);
    let mut b = small_station(1e3);
    for r in series(0.8).into_iter().take(7) {
        a.push(r).unwrap();
    }
    for r in series(0.8).into_iter().take(6) {
        b.push(r).unwrap();
    }
    // The last reading before the gap, as the series computes it (0.1 · 6).
    b.push(reading(70.0, 0.1 * 6.0, Some(2.0))).unwrap();
    assert_eq!(a.grid().cells(), b.grid().cells());
    let (pa, pb) = (a.prediction().unwrap(), b.prediction().unwrap());
    println!(
        "after the gap: peak {:.4} m (held before: {:.4} m), level {:?}",
        pa.peak_depth, pb.peak_depth, pa.level
    );
}

#[test]
fn history_is_bounded_and_keeps_the_newest() {
    let mut st = small_station(30.0);
    for i in 0..20 {
        st.push(reading(i as f64, 0.1, None)).unwrap();
    }
    let h: Vec<f64> = st.history().map(|a| a.t).collect();
    assert_eq!(h, (12..20).map(|i| i as f64).collect::<Vec<_>>());
    // The Froude rule: u = F (g h)^½ with F = 1.
    let a = st.latest().unwrap();
    assert!(!a.measured);
    assert!((a.velocity - (G * 0.1_f64).sqrt()).abs() < 1e-15);
    assert!((a.q - 0.1 * (G * 0.1_f64).sqrt()).abs() < 1e-15);
}

#[test]
fn warning_levels_follow_the_thresholds() {
    let th = Thresholds::new(0.1, 1.0, 2.0, 60.0).unwrap();
    assert_eq!(th.level(5.0, None), WarningLevel::None);
    assert_eq!(th.level(0.5, Some(10.0)), WarningLevel::Watch);
    assert_eq!(th.level(1.5, Some(120.0)), WarningLevel::Warning);
    assert_eq!(th.level(1.5, Some(60.0)), WarningLevel::Alarm);
    assert_eq!(th.level(2.0, Some(600.0)), WarningLevel::Alarm);
    assert!(Thresholds::new(0.1, 0.05, 2.0, 60.0).is_err());
    assert!(Thresholds::new(0.0, 1.0, 2.0, 60.0).is_err());
    assert!(Thresholds::new(0.1, 1.0, 0.5, 60.0).is_err());
    assert!(Thresholds::new(0.1, 1.0, 2.0, -1.0).is_err());
}

#[test]
fn a_station_fits_in_a_microcontrollers_ram() {
    type S = Station<
        Parts<f32, Hllc, Muscl<Minmod>, ConstantK<f32>, Coulomb<f32>, Hydrostatic>,
        64,
        200,
    >;
    let size = std::mem::size_of::<S>();
    let grid = std::mem::size_of::<Grid<f32, 200, 1>>();
    println!(
        "size_of Station<f32, .., Hydrostatic, 64, 200> = {size} bytes (two grids: {})",
        2 * grid
    );
    // Two channel grids (state and working copy) and at most 4 kB of history and configuration.
    assert!(size <= 2 * grid + 4096);
}

/// The example readings of `tests/data/station/`: the synthetic surge of its SOURCE.txt with
/// faults injected, and the flag each reading must get.
fn example() -> (String, Vec<&'static str>) {
    // h(t) = h_p (t/t_p)^m exp(m (1 − t/t_p)), h_p = 2.5 m, t_p = 120 s, m = 4, every 10 s from
    // 0 to 600 s; surface velocity u_s = 1.2 (g h)^½ until 290 s, none after (the Froude rule).
    let (hp, tp, m) = (2.5_f64, 120.0_f64, 4.0_f64);
    let mut rows: Vec<(String, &'static str)> = Vec::new();
    for k in 0..=60u32 {
        let t = 10.0 * k as f64;
        let h = hp * (t / tp).powf(m) * (m * (1.0 - t / tp)).exp();
        let v = if t < 300.0 {
            format!("{:.3}", 1.2 * (G * h).sqrt())
        } else {
            String::new()
        };
        // The injected faults, and an outage from 410 s to 460 s: 470 s follows a 70 s gap.
        let (row, flag) = match k * 10 {
            50 => (format!("{t},nan,{v}"), "not-finite"),
            80 => (format!("{t},-0.05,{v}"), "negative"),
            110 => (format!("{t},{h:.3},35.0"), "out-of-range"),
            130 => (format!("{t},42.0,{v}"), "out-of-range"),
            410..=460 => continue,
            470 => (format!("{t},{h:.3},{v}"), "gap"),
            _ => (format!("{t},{h:.3},{v}"), "ok"),
        };
        rows.push((row, flag));
        // A repeated time stamp after 200 s and a clock going backwards after 250 s.
        if k == 20 {
            rows.push((format!("200,{:.3},{v}", h + 0.1), "time-backwards"));
        }
        if k == 25 {
            rows.push((format!("240,{h:.3},{v}"), "time-backwards"));
        }
    }
    let mut text = String::from("t,depth,velocity\n");
    for (r, _) in &rows {
        text.push_str(r);
        text.push('\n');
    }
    (text, rows.into_iter().map(|(_, f)| f).collect())
}

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/station")
}

#[test]
fn the_example_readings_are_the_documented_surge() {
    let (text, _) = example();
    let path = data_dir().join("readings.csv");
    if std::env::var_os("TALUS_WRITE_EXAMPLE").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
}

#[test]
fn replay_gives_the_flags_the_example_was_built_with() {
    let (_, flags) = example();
    let out = std::env::temp_dir().join(format!("talus-replay-{}", std::process::id()));
    let dir = data_dir();
    talus_host::commands::replay::run_command(&talus_host::commands::replay::ReplayArgs {
        readings: dir.join("readings.csv"),
        station: dir.join("station.toml"),
        out: out.clone(),
        quiet: true,
    })
    .unwrap();
    let csv = std::fs::read_to_string(out.join("predictions.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "flag").unwrap();
    let level = header.iter().position(|h| *h == "level").unwrap();
    let got: Vec<String> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().to_string())
        .collect();
    assert_eq!(got, flags);
    let levels: Vec<String> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(level).unwrap().to_string())
        .collect();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    println!("levels: {levels:?}\nsummary: {summary:#}");
    assert_eq!(summary["readings"], flags.len());
    assert_eq!(
        summary["accepted"],
        flags.iter().filter(|f| **f == "ok" || **f == "gap").count()
    );
    std::fs::remove_dir_all(&out).unwrap();
}

/// The firmware's demo station (`kernel/firmware/src/station_demo.rs`), built here from the
/// public API: 32 cells of 25 m on a 10° slope, K = 1, Coulomb tan δ = 0.140541, hydrostatic,
/// 8 readings of history.
type DemoCfg = Parts<f32, Hllc, Muscl<Minmod>, ConstantK<f32>, Coulomb<f32>, Hydrostatic>;

fn demo_station() -> Station<DemoCfg, 8, 32> {
    let channel = Channel::<f32, 32>::uniform(25.0, 0.176_327, 600.0).unwrap();
    let model = Model::<DemoCfg>::new(
        Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap(),
        Physics::new(
            9.81,
            ConstantK::new(1.0).unwrap(),
            Coulomb::new(0.140_541).unwrap(),
            1e-6,
        )
        .unwrap(),
        Hydrostatic,
        Boundaries::all(Bc::Wall),
    );
    Station::new(
        &channel,
        model,
        Gauge::new(10.0, 30.0, 30.0).unwrap(),
        Forecast::new(120.0, 20_000, InflowForecast::Trend { window: 60.0 }).unwrap(),
        Thresholds::new(0.1, 0.5, 1.5, 60.0).unwrap(),
        2000.0,
    )
    .unwrap()
}

#[test]
fn the_demo_station_warns_of_a_surge() {
    let surge: [[f32; 3]; 6] = [
        [0.0, 0.0, f32::NAN],
        [10.0, 0.5, 2.0],
        [20.0, f32::NAN, 2.0],
        [30.0, 1.5, 4.0],
        [25.0, 1.5, 4.0],
        [40.0, 2.0, f32::NAN],
    ];
    let mut st = demo_station();
    let mut flags = Vec::new();
    for [t, depth, v] in surge {
        let velocity = if v.is_nan() { None } else { Some(v) };
        flags.push(st.push(Reading { t, depth, velocity }).unwrap().flag.name());
    }
    let p = st.prediction().unwrap();
    println!(
        "demo station: flags {flags:?}; arrival at {:?} s (lead {:?} s), peak {:.3} m at {:.1} s, level {:?}",
        p.arrival,
        p.lead(),
        p.peak_depth,
        p.peak_time,
        p.level
    );
    // 2 m at the gauge, rising: the flow reaches the target within the horizon, deeper than the
    // warning depth and within the alarm lead.
    assert_eq!(p.level, WarningLevel::Alarm);
    assert_eq!(
        flags,
        ["ok", "ok", "not-finite", "ok", "time-backwards", "ok"]
    );
    assert!(demo_station().prediction().is_none());
}

/// The equations do not depend on the time of day: a station whose clock reads a year of uptime
/// (3.0e7 s, where f32 resolves 2 s) routes the same readings, shifted, exactly as one whose clock
/// starts at 0: the same flags, depths and warning levels, bit for bit, and arrival and peak
/// times shifted by the offset (to the 2 s the clock resolves there). Readings every 10 s are
/// exact in f32 at both offsets.
#[test]
fn a_station_after_a_year_of_uptime_routes_as_one_started_now() {
    let offset = 3.0e7_f32;
    assert_eq!(offset as f64, 3.0e7);
    let surge = |t0: f32| {
        (0..=12).map(move |k| {
            let t = 10.0 * k as f32;
            let h = 2.5 * (t / 60.0).powi(4) * (4.0 * (1.0 - t / 60.0)).exp();
            Reading {
                t: t0 + t,
                depth: h,
                velocity: Some(1.2 * (9.81 * h).sqrt()),
            }
        })
    };
    let (mut now, mut later) = (demo_station(), demo_station());
    for (a, b) in surge(0.0).zip(surge(offset)) {
        assert_eq!(b.t - offset, a.t, "the readings' times are exact");
        let (ua, ub) = (now.push(a).unwrap(), later.push(b).unwrap());
        println!(
            "t = {:>5} s: {:?} / {:?}, {:?} / {:?}",
            a.t,
            ua.flag,
            ub.flag,
            ua.prediction.map(|p| (p.level, p.peak_depth)),
            ub.prediction.map(|p| (p.level, p.peak_depth)),
        );
        assert_eq!(ua.flag, ub.flag, "t = {} s", a.t);
        let (pa, pb) = (ua.prediction.unwrap(), ub.prediction.unwrap());
        assert_eq!(pa.level, pb.level, "t = {} s", a.t);
        assert_eq!(
            pa.peak_depth.to_bits(),
            pb.peak_depth.to_bits(),
            "t = {} s",
            a.t
        );
        assert_eq!(
            pa.peak_bed_pressure.to_bits(),
            pb.peak_bed_pressure.to_bits()
        );
        assert_eq!(
            (pa.steps, pa.covered),
            (pb.steps, pb.covered),
            "t = {} s",
            a.t
        );
        assert!((pb.peak_time - offset - pa.peak_time).abs() <= 2.0);
        assert_eq!(pa.arrival.is_some(), pb.arrival.is_some());
        if let (Some(x), Some(y)) = (pa.arrival, pb.arrival) {
            assert!((y - offset - x).abs() <= 2.0, "arrival {x} s against {y} s");
        }
    }
    assert_eq!(
        now.grid().cells(),
        later.grid().cells(),
        "the channels' states"
    );
}

/// A clean surge at the gauge of `small_station`: h(t) = h_p (t/t_p)^m exp(m (1 − t/t_p)) with
/// h_p = 2.5 m, t_p = 60 s, m = 4, every 2 s from 0 to 300 s, with the surface velocity
/// u_s = 1.2 (g h)^½.
fn clean_surge() -> Vec<Reading<f64>> {
    (0..=150)
        .map(|k| {
            let t = 2.0 * k as f64;
            let h = 2.5 * (t / 60.0).powi(4) * (4.0 * (1.0 - t / 60.0)).exp();
            reading(t, h, Some(1.2 * (G * h).sqrt()))
        })
        .collect()
}

/// One reading of a stream through a fault injector into a station.
struct Passed {
    /// The fault injected.
    fault: Option<Fault<f64>>,
    /// The reading sent (`None`: dropped).
    sent: Option<Reading<f64>>,
    /// The station's flag.
    flag: Option<ReadingFlag>,
    /// The warning level of the new prediction (after an accepted reading).
    level: Option<WarningLevel>,
}

/// The clean surge through `faulty` into `st`, asserting that every rejected reading leaves the
/// station equal to (and printing as) its copy from before the reading.
fn through(faulty: FaultInjector<f64>, st: &mut WaterStation) -> Vec<Passed> {
    faulty
        .inject(clean_surge())
        .map(|i| {
            let mut p = Passed {
                fault: i.fault,
                sent: i.reading,
                flag: None,
                level: None,
            };
            if let Some(r) = i.reading {
                let before = st.clone();
                let up = st.push(r).unwrap();
                if !up.flag.accepted() {
                    assert!(*st == before, "{r:?} ({:?}) changed the station", up.flag);
                    assert_eq!(format!("{st:?}"), format!("{before:?}"));
                }
                p.flag = Some(up.flag);
                p.level = up.prediction.map(|p| p.level);
            }
            p
        })
        .collect()
}

/// The warning levels of a stream: after its last reading, and the highest.
fn levels(passed: &[Passed]) -> (WarningLevel, WarningLevel) {
    let all = passed.iter().filter_map(|p| p.level);
    (
        all.clone().next_back().unwrap(),
        all.max().unwrap_or(WarningLevel::None),
    )
}

#[test]
fn injected_faults_are_flagged_and_rejected_ones_change_nothing() {
    let (max_depth, max_speed, max_gap) = (5.0, 20.0, 30.0);
    let mut st = small_station(max_gap);
    let clean = through(FaultInjector::new(1).unwrap(), &mut st);
    assert!(clean.iter().all(|p| p.flag == Some(ReadingFlag::Ok)));
    let (clean_last, clean_max) = levels(&clean);
    let rate = |per_mille| Schedule::Rate { per_mille };
    // (a), (b): every kind of fault, with NaN in each of t, depth and velocity in turn and
    // spikes of the depth or the velocity beyond the gauge's range.
    let mut seen: Vec<&str> = Vec::new();
    for (seed, field, spike) in [
        (1, Field::Time, Spike::DepthTo(12.0)),
        (2, Field::Depth, Spike::VelocityTo(45.0)),
        (3, Field::Velocity, Spike::VelocityTimes(50.0)),
    ] {
        let faulty = FaultInjector::new(seed)
            .unwrap()
            .with_not_finite(rate(40), field)
            .unwrap()
            .with_spike(rate(40), spike)
            .unwrap()
            // 20 readings (40 s) missing: the next follows a 42 s gap.
            .with_outage(
                Schedule::Every {
                    first: 20,
                    every: 60,
                },
                20,
            )
            .unwrap()
            // 100 s back: before the last accepted reading, however many were skipped.
            .with_clock_back(rate(30), 100.0, Clock::Glitch)
            .unwrap()
            // 60 s ahead once: a gap, then the true readings behind it run backwards.
            .with_clock_ahead(
                Schedule::Every {
                    first: 110,
                    every: 1000,
                },
                60.0,
                Clock::Glitch,
            )
            .unwrap();
        let mut st = small_station(max_gap);
        let passed = through(faulty, &mut st);
        // The flag each reading must get: by its fault, else by its time against the last
        // accepted reading.
        let mut last_t: Option<f64> = None;
        let mut after_outage = false;
        let mut pairs: Vec<(&str, &str)> = Vec::new();
        for p in &passed {
            let Some(r) = p.sent else {
                assert!(matches!(p.fault, Some(Fault::Dropped { .. })) && p.flag.is_none());
                after_outage = true;
                continue;
            };
            let flag = p.flag.unwrap();
            let by_time = || match last_t {
                Some(tl) if r.t <= tl => ReadingFlag::TimeBackwards { dt: r.t - tl },
                Some(tl) if r.t - tl > max_gap => ReadingFlag::Gap { dt: r.t - tl },
                _ => ReadingFlag::Ok,
            };
            let expected = match p.fault {
                Some(Fault::NotFinite { param }) => ReadingFlag::NotFinite { param },
                Some(Fault::Spike { param, value }) => {
                    let max = if param == "depth" {
                        max_depth
                    } else {
                        max_speed
                    };
                    if value > max {
                        ReadingFlag::OutOfRange { param, value, max }
                    } else {
                        // A multiplied small value stays within the range: a plausible spike,
                        // which no check can tell from the flow.
                        by_time()
                    }
                }
                // Back: before the last accepted reading; ahead: beyond the gap. (Before the
                // first accepted reading a clock is neither.)
                Some(Fault::ClockJump { by, .. }) => {
                    let e = by_time();
                    let kind = if by < 0.0 { "time-backwards" } else { "gap" };
                    if last_t.is_some() {
                        assert_eq!(e.name(), kind, "{r:?}");
                    }
                    e
                }
                Some(Fault::Dropped { .. }) => unreachable!("a dropped reading was sent"),
                None => {
                    let e = by_time();
                    if after_outage {
                        assert_eq!(e.name(), "gap", "{r:?} after an outage");
                    }
                    e
                }
            };
            assert_eq!(flag, expected, "{r:?} with {:?}", p.fault);
            if let Some(f) = p.fault {
                pairs.push((f.name(), flag.name()));
            }
            if flag.accepted() {
                last_t = Some(r.t);
                after_outage = false;
            }
            seen.push(flag.name());
        }
        pairs.sort();
        pairs.dedup();
        let n = |name: &str| {
            passed
                .iter()
                .filter(|p| p.flag.is_some_and(|f| f.name() == name))
                .count()
        };
        println!(
            "seed {seed}, NaN in {field:?}, {spike:?}: {} readings, {} sent; ok {}, gap {}, not-finite {}, out-of-range {}, time-backwards {}; fault -> flag {pairs:?}; levels (last, highest) {:?}",
            passed.len(),
            passed.iter().filter(|p| p.sent.is_some()).count(),
            n("ok"),
            n("gap"),
            n("not-finite"),
            n("out-of-range"),
            n("time-backwards"),
            levels(&passed),
        );
    }
    for flag in ["not-finite", "out-of-range", "time-backwards", "gap"] {
        assert!(seen.contains(&flag), "no {flag} flag");
    }
    // (c): only faults the station rejects. It sees the clean stream less the faulted readings,
    // and warns as it does on the clean stream.
    let faulty = FaultInjector::new(2026)
        .unwrap()
        .with_not_finite(rate(50), Field::Depth)
        .unwrap()
        .with_spike(rate(50), Spike::VelocityTo(45.0))
        .unwrap()
        .with_clock_back(rate(50), 100.0, Clock::Glitch)
        .unwrap();
    let mut st = small_station(max_gap);
    let passed = through(faulty, &mut st);
    assert!(
        passed
            .iter()
            .all(|p| p.fault.is_some() != p.flag.unwrap().accepted())
    );
    let rejected = passed.iter().filter(|p| p.fault.is_some()).count();
    let faulted = levels(&passed);
    println!(
        "rejected-kind faults only: {rejected} of {} readings rejected; levels (last, highest) {faulted:?}, clean {:?}",
        passed.len(),
        (clean_last, clean_max)
    );
    assert!(rejected > 10);
    assert_eq!(faulted, (clean_last, clean_max));
    let differ: Vec<_> = passed
        .iter()
        .zip(&clean)
        .filter_map(|(p, c)| Some((p.sent?.t, p.level?, c.level?)))
        .filter(|(_, a, b)| a != b)
        .collect();
    // And at every reading it accepted, the level is the clean stream's at that reading.
    assert!(differ.is_empty(), "levels (t, faulted, clean) {differ:?}");
}
