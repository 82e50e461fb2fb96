//! The monitoring station: random gauge streams into a small hydrostatic station.
//!
//! A station of 40 cells (a uniform slope or a surveyed profile, any flux, reconstruction and
//! hydrostatic physics, any gauge, forecast and thresholds) takes a stream of readings whose
//! times mostly increase, with repeats, steps back, gaps, jumps far ahead and times beyond the
//! kernel's limits, whose depths are sometimes NaN, infinite, negative or beyond the gauge's
//! range, with or without a surface velocity (sometimes bad too). In f64 and f32.
//!
//! What each `push` must do, from the documentation of `talus_kernel::station`:
//! * never panic; return the flag the documented checks give, in their documented order (a
//!   reading the nowcast cannot route within the step budget may be `TooLong`), or an error;
//! * a rejected reading (`!flag.accepted()`) leaves the station equal to its clone from before;
//!   an error leaves it as it was, or (an error of the forecast) with the reading routed and
//!   the previous prediction standing;
//! * an accepted reading is the latest in the history, whose times increase, and its prediction
//!   is the station's, made now, all finite: the peak depth at least 0 and at least the target's
//!   depth now, at a time within what the forecast covered (at most its horizon, in at most its
//!   steps), the peak basal pressure ρ g h of the peak depth (hydrostatic, eq. 32 at the bed);
//! * the arrival, if any, has reached the arrival depth (the peak is at least that deep); it is
//!   not after now exactly when the target is that deep now ("already passed if the flow is
//!   there now: the time it first reached it"), and then it lies in the nowcast that began the
//!   current stretch of readings with the target that deep: after the reading before the
//!   stretch, at the latest at its first reading; otherwise it lies within the forecast. The
//!   lead is arrival − now, at least 0; no arrival, no lead and the level `None`; the level
//!   follows the table of `Thresholds` from the peak and the lead.

use crate::checks::check_error;
use crate::{R, config};
use proptest::prelude::*;
use proptest::sample::select;
use talus_host::fv::any::{AnyEarth, AnyFriction, AnyRecon, AnyRiemann};
use talus_kernel::fv::{
    Bc, Boundaries, ConstantK, Coulomb, Granular, Hydrostatic, Model, Parts, Physics, Scheme,
};
use talus_kernel::station::{
    Channel, Forecast, Gauge, InflowForecast, Reading, ReadingFlag, Station, Thresholds,
    WarningLevel,
};
use talus_kernel::{Real, limits};

/// Cells of the channel.
const NX: usize = 40;
/// Readings the station keeps: fewer than a stream has, so that the history wraps.
const N_HIST: usize = 6;

type Cfg<T> = Parts<T, AnyRiemann, AnyRecon, AnyEarth<T>, AnyFriction<T>, Hydrostatic>;

/// The bed: a uniform slope (tan θ), or a profile of points (distance from the gauge, fraction
/// of the length, and elevation).
#[derive(Debug, Clone)]
enum Bed {
    Uniform(f64),
    Profile(Vec<(f64, f64)>),
}

#[derive(Debug, Clone, Copy)]
enum Material {
    Water,
    Coulomb { k: f64, tan_phi: f64 },
    Granular { phi_int: f64, phi_bed: f64 },
}

/// One reading as the stream makes it: the time step from the previous reading's time (or an
/// absolute time), depth and velocity.
#[derive(Debug, Clone, Copy)]
enum Clock {
    After(f64),
    At(f64),
}

#[derive(Debug, Clone)]
struct Spec {
    dx: f64,
    bed: Bed,
    target: f64,
    riemann: AnyRiemann,
    recon: AnyRecon,
    cfl: f64,
    material: Material,
    /// max depth (m), max speed (m/s), max gap (s), surface factor, Froude number.
    gauge: (f64, f64, f64, f64, f64),
    /// horizon (s), step budget, trend window (s) or hold.
    forecast: (f64, u32, Option<f64>),
    /// arrival depth (m), warning depth above it, alarm depth above that (m), alarm lead (s).
    thresholds: (f64, f64, f64, f64),
    density: f64,
    t0: f64,
    readings: Vec<(Clock, f64, Option<f64>)>,
}

fn spec() -> BoxedStrategy<Spec> {
    fn deg(d: f64) -> f64 {
        d.to_radians()
    }
    let bed = prop_oneof![
        3 => prop_oneof![1 => Just(0.0), 3 => 0.0..0.5f64].prop_map(Bed::Uniform),
        1 => proptest::collection::vec((0.0..1.0f64, -30.0..5.0f64), 0..6).prop_map(Bed::Profile),
    ];
    let material = prop_oneof![
        1 => Just(Material::Water),
        2 => (0.5..2.0f64, 0.0..0.4f64).prop_map(|(k, tan_phi)| Material::Coulomb { k, tan_phi }),
        1 => (deg(25.0)..deg(40.0), 0.2..0.9f64).prop_map(|(phi_int, f)| Material::Granular {
            phi_int,
            phi_bed: f * phi_int,
        }),
    ];
    // An ordinary gauge, or one whose range lets the discharge h u exceed the kernel's 1e4 m²/s.
    let gauge = prop_oneof![
        5 => (2.0..8.0f64, 5.0..30.0f64, 5.0..60.0f64, 0.5..1.5f64, 0.5..3.0f64),
        1 => (Just(500.0), Just(100.0), 5.0..60.0f64, Just(1.0), Just(1.0)),
    ];
    let forecast = (
        prop_oneof![1 => Just(1e6), 6 => 2.0..40.0f64],
        prop_oneof![1 => 1u32..10, 6 => 50u32..800],
        prop_oneof![1 => Just(None), 1 => (1.0..60.0f64).prop_map(Some)],
    );
    let thresholds = (
        prop_oneof![3 => 0.01..0.5f64, 1 => Just(1e-6)],
        prop_oneof![1 => Just(0.0), 3 => 0.0..3.0f64],
        prop_oneof![1 => Just(0.0), 3 => 0.0..4.0f64],
        0.0..60.0f64,
    );
    (
        (
            prop_oneof![1 => Just(10.0), 3 => 2.0..25.0f64],
            bed,
            0.0..1.0f64,
            select(vec![AnyRiemann::Hll, AnyRiemann::Hllc]),
            select(vec![
                AnyRecon::FirstOrder,
                AnyRecon::Minmod,
                AnyRecon::VanLeer,
                AnyRecon::Superbee,
                AnyRecon::GeneralizedMinmod,
            ]),
            prop_oneof![3 => Just(0.45), 1 => 0.1..0.5f64],
        ),
        (material, gauge, forecast, thresholds, 1.0..3000.0f64),
        (
            prop_oneof![3 => Just(0.0), 1 => -1e4..1e4f64, 1 => Just(1e12 - 30.0)],
            proptest::collection::vec(reading(), 1..20),
        ),
    )
        .prop_map(
            |(
                (dx, bed, target, riemann, recon, cfl),
                (material, gauge, forecast, thresholds, density),
                (t0, readings),
            )| Spec {
                dx,
                bed,
                target,
                riemann,
                recon,
                cfl,
                material,
                gauge,
                forecast,
                thresholds,
                density,
                t0,
                readings,
            },
        )
        .boxed()
}

fn reading() -> BoxedStrategy<(Clock, f64, Option<f64>)> {
    let nan = f64::NAN;
    let clock = prop_oneof![
        20 => (0.1..15.0f64).prop_map(Clock::After),
        1 => Just(Clock::After(0.0)),
        1 => (-20.0..0.0f64).prop_map(Clock::After),
        2 => (30.0..200.0f64).prop_map(Clock::After),
        1 => select(vec![1e3, 1e5, 1e7]).prop_map(Clock::After),
        1 => select(vec![nan, f64::INFINITY, -f64::INFINITY, 2e12]).prop_map(Clock::At),
    ];
    // Depth and velocity as fractions of the gauge's range (> 1: beyond it), or bad values.
    let depth = prop_oneof![
        2 => Just(0.0),
        10 => 0.0..1.0f64,
        1 => 1.0..2.0f64,
        1 => select(vec![nan, f64::INFINITY, -0.1, -0.0, 1.0]),
    ];
    let velocity = prop_oneof![
        4 => Just(None),
        5 => (0.0..1.0f64).prop_map(Some),
        1 => select(vec![nan, -0.2, 1.5, f64::INFINITY, 1.0]).prop_map(Some),
    ];
    (clock, depth, velocity).boxed()
}

impl Spec {
    fn channel<T: Real>(&self) -> Channel<T, NX> {
        let c = T::from_f64;
        let length = self.dx * NX as f64;
        // Inside the channel: at most the last cell's centre.
        let target = self.target * (length - self.dx / 2.0);
        match &self.bed {
            Bed::Uniform(tan) => Channel::uniform(c(self.dx), c(*tan), c(target)).unwrap(),
            Bed::Profile(inner) => {
                let mut xs: Vec<f64> = inner.iter().map(|p| p.0 * length).collect();
                xs.sort_by(f64::total_cmp);
                let mut points = vec![[T::ZERO, T::ZERO]];
                for (x, (_, z)) in xs.iter().zip(inner) {
                    if *x > points.last().unwrap()[0].to_f64() + 1e-3 && *x < length - 1e-3 {
                        points.push([c(*x), c(*z)]);
                    }
                }
                points.push([c(length), c(-0.1 * length)]);
                Channel::from_profile(&points, c(target)).unwrap()
            }
        }
    }

    fn physics<T: Real>(&self) -> Physics<T, AnyEarth<T>, AnyFriction<T>> {
        let c = T::from_f64;
        let (earth, friction) = match self.material {
            Material::Water => (AnyEarth::Water, AnyFriction::None),
            Material::Coulomb { k, tan_phi } => (
                AnyEarth::Constant(ConstantK::new(c(k)).unwrap()),
                AnyFriction::Coulomb(Coulomb::new(c(tan_phi)).unwrap()),
            ),
            Material::Granular { phi_int, phi_bed } => (
                AnyEarth::Granular(Granular::from_angles(c(phi_int), c(phi_bed)).unwrap()),
                AnyFriction::Coulomb(Coulomb::new(c(phi_bed.tan())).unwrap()),
            ),
        };
        Physics::new(c(9.81), earth, friction, c(1e-6)).unwrap()
    }

    fn gauge<T: Real>(&self) -> Gauge<T> {
        let c = T::from_f64;
        let (max_depth, max_speed, max_gap, cs, froude) = self.gauge;
        Gauge::new(c(max_depth), c(max_speed), c(max_gap))
            .unwrap()
            .with_velocity_rule(c(cs), c(froude))
            .unwrap()
    }

    fn thresholds<T: Real>(&self) -> (T, T, T, T) {
        let c = T::from_f64;
        let (arrival, warning, alarm, lead) = self.thresholds;
        (
            c(arrival),
            c(arrival + warning),
            c(arrival + warning + alarm),
            c(lead),
        )
    }

    fn station<T: Real>(&self) -> Station<Cfg<T>, N_HIST, NX> {
        let c = T::from_f64;
        let scheme = Scheme::new(self.riemann, self.recon, c(self.cfl)).unwrap();
        let model = Model::of(
            scheme,
            self.physics(),
            Hydrostatic,
            Boundaries::all(Bc::Wall),
        );
        let (horizon, steps, window) = self.forecast;
        let inflow = window.map_or(InflowForecast::Hold, |w| InflowForecast::Trend {
            window: c(w),
        });
        let (a, w, al, lead) = self.thresholds::<T>();
        Station::new(
            &self.channel(),
            model,
            self.gauge(),
            Forecast::new(c(horizon), steps, inflow).unwrap(),
            Thresholds::new(a, w, al, lead).unwrap(),
            c(self.density),
        )
        .unwrap()
    }

    /// The readings in `T`: times from `t0`, depths and velocities scaled by the gauge's range.
    fn readings<T: Real>(&self) -> Vec<Reading<T>> {
        let c = T::from_f64;
        let (max_depth, max_speed, ..) = self.gauge;
        let mut t = self.t0;
        self.readings
            .iter()
            .map(|&(clock, depth, velocity)| {
                let at = match clock {
                    Clock::After(dt) => {
                        t += dt;
                        t
                    }
                    Clock::At(t) => t,
                };
                Reading {
                    t: c(at),
                    depth: c(depth * max_depth),
                    velocity: velocity.map(|v| c(v * max_speed)),
                }
            })
            .collect()
    }
}

/// The flag of a reading by the documented checks, in their documented order, given the time
/// of the last accepted reading: `Ok` or `Gap` for a reading to route.
fn expected_flag<T: Real>(s: &Spec, r: &Reading<T>, last: Option<T>) -> ReadingFlag {
    let c = T::from_f64;
    let (max_depth, max_speed, max_gap, cs, froude) = s.gauge;
    let v = r.velocity.unwrap_or(T::ZERO);
    let value = |x: T| x.to_f64();
    if !r.t.is_finite() {
        return ReadingFlag::NotFinite { param: "t" };
    }
    if !r.depth.is_finite() {
        return ReadingFlag::NotFinite { param: "depth" };
    }
    if !v.is_finite() {
        return ReadingFlag::NotFinite { param: "velocity" };
    }
    if r.depth < T::ZERO {
        let value = value(r.depth);
        return ReadingFlag::Negative {
            param: "depth",
            value,
        };
    }
    if v < T::ZERO {
        let value = value(v);
        return ReadingFlag::Negative {
            param: "velocity",
            value,
        };
    }
    if r.depth > c(max_depth) {
        let (value, max) = (value(r.depth), value(c(max_depth)));
        return ReadingFlag::OutOfRange {
            param: "depth",
            value,
            max,
        };
    }
    if v > c(max_speed) {
        let (value, max) = (value(v), value(c(max_speed)));
        return ReadingFlag::OutOfRange {
            param: "velocity",
            value,
            max,
        };
    }
    if !limits::TIME.contains(r.t) {
        let value = value(r.t);
        return ReadingFlag::OutOfRange {
            param: "t",
            value,
            max: limits::TIME.hi,
        };
    }
    // The discharge per unit width h u, u = c_s u_s or F (g h)^½.
    let u = match r.velocity {
        Some(us) => c(cs) * us,
        None => c(froude) * (c(9.81) * r.depth).sqrt(),
    };
    let q = r.depth * u;
    if !limits::DISCHARGE.contains(q) {
        return ReadingFlag::OutOfRange {
            param: "discharge",
            value: value(q),
            max: limits::DISCHARGE.hi,
        };
    }
    let Some(last) = last else {
        return ReadingFlag::Ok;
    };
    let dt = r.t - last;
    if !(dt > T::ZERO) {
        ReadingFlag::TimeBackwards { dt: value(dt) }
    } else if dt > c(max_gap) {
        ReadingFlag::Gap { dt: value(dt) }
    } else {
        ReadingFlag::Ok
    }
}

/// The level of the table in the documentation of `Thresholds`, from the peak and the lead.
fn expected_level<T: Real>(s: &Spec, peak: T, lead: Option<T>) -> WarningLevel {
    let (_, warning, alarm, alarm_lead) = s.thresholds::<T>();
    match lead {
        None => WarningLevel::None,
        Some(lead) if peak >= alarm || (peak >= warning && lead <= alarm_lead) => {
            WarningLevel::Alarm
        }
        Some(_) if peak >= warning => WarningLevel::Warning,
        Some(_) => WarningLevel::Watch,
    }
}

fn station_case<T: Real>(s: &Spec) -> R {
    let mut st = s.station::<T>();
    let target = s.channel::<T>().target();
    let (arrival_depth, ..) = s.thresholds::<T>();
    let (horizon, max_steps, _) = s.forecast;
    let (rho, g) = (T::from_f64(s.density), T::from_f64(9.81));
    let eps = T::EPSILON.to_f64();
    let depth_at_target = |st: &Station<Cfg<T>, N_HIST, NX>| st.grid().cells()[0][target].h;
    // The times of the routed readings, and where the current stretch of them with the target
    // at least the arrival depth began (an index into `routed`).
    let mut routed: Vec<T> = Vec::new();
    let mut stretch: Option<usize> = None;
    for (n, r) in s.readings::<T>().into_iter().enumerate() {
        let before = st.clone();
        let last = st.latest().map(|a| a.t);
        let expected = expected_flag(s, &r, last);
        let pushed = st.push(r);
        let update = match pushed {
            Err(e) => {
                check_error(&e)?;
                // Errors come only from routing and forecasting, after the checks.
                prop_assert!(
                    expected.accepted(),
                    "reading {n} {r:?} ({expected:?}) gave {e:?}"
                );
                if st != before {
                    // An error of the forecast: the reading is routed, the prediction stands.
                    prop_assert_eq!(st.latest().map(|a| a.t), Some(r.t));
                    prop_assert_eq!(st.prediction(), before.prediction());
                    routed.push(r.t);
                    if depth_at_target(&st) >= arrival_depth {
                        stretch = stretch.or(Some(routed.len() - 1));
                    } else {
                        stretch = None;
                    }
                }
                continue;
            }
            Ok(u) => u,
        };
        let flag = update.flag;
        let too_long = |f: &ReadingFlag| matches!((f, last), (ReadingFlag::TooLong { dt }, Some(l)) if *dt == (r.t - l).to_f64());
        prop_assert!(
            flag == expected || (expected.accepted() && too_long(&flag)),
            "reading {n} {r:?} after {last:?}: flag {flag:?}, documented {expected:?}"
        );
        if !flag.accepted() {
            prop_assert!(update.prediction.is_none());
            if let ReadingFlag::TooLong { .. } = flag {
                // Skipped with the history, the latest reading and the prediction as they were;
                // what the channel keeps of the interval (a second one in a row keeps what it
                // routed) is the catch-up rule's, tested on its own (tests/tests/station.rs,
                // tests/tests/station_export.rs): the documented model here ends.
                prop_assert_eq!(st.latest(), before.latest());
                prop_assert_eq!(st.prediction(), before.prediction());
                prop_assert!(st.history().eq(before.history()));
                break;
            }
            prop_assert!(
                st == before,
                "rejected reading {n} {r:?} ({flag:?}) changed the station"
            );
            continue;
        }
        // Accepted: the latest reading, the history in increasing time, the prediction.
        let latest = st.latest().copied();
        prop_assert_eq!(latest.map(|a| (a.t, a.depth)), Some((r.t, r.depth)));
        prop_assert_eq!(latest.map(|a| a.measured), Some(r.velocity.is_some()));
        let times: Vec<T> = st.history().map(|a| a.t).collect();
        prop_assert!(
            times.len() <= N_HIST && times.windows(2).all(|w| w[0] < w[1]),
            "{times:?}"
        );
        let Some(p) = update.prediction else {
            prop_assert!(false, "accepted reading {n} without a prediction");
            continue;
        };
        prop_assert_eq!(st.prediction(), Some(&p));
        routed.push(r.t);
        let now = r.t;
        let h_now = depth_at_target(&st);
        if h_now >= arrival_depth {
            stretch = stretch.or(Some(routed.len() - 1));
        } else {
            stretch = None;
        }
        prop_assert_eq!(p.time, now);
        let numbers = [p.peak_depth, p.peak_time, p.peak_bed_pressure, p.covered];
        prop_assert!(
            numbers.iter().all(|x| x.is_finite()) && p.arrival.is_none_or(|a| a.is_finite()),
            "reading {n}: {p:?}"
        );
        prop_assert!(
            p.peak_depth >= T::ZERO && p.peak_depth >= h_now,
            "{p:?}, depth now {h_now:?}"
        );
        prop_assert!(p.covered >= T::ZERO, "{p:?}");
        // The forecast's end, up to the rounding of covered = end − now.
        let end = now.to_f64() + p.covered.to_f64();
        let within =
            |x: T| x >= now && x.to_f64() <= end + 2.0 * eps * end.abs().max(now.to_f64().abs());
        // The horizon, up to the rounding of (now + horizon) − now.
        let reach = horizon * (1.0 + 4.0 * eps) + 4.0 * eps * now.to_f64().abs();
        prop_assert!(p.covered.to_f64() <= reach, "{p:?}: horizon {horizon}");
        prop_assert!(p.steps <= max_steps, "{p:?}");
        prop_assert!(within(p.peak_time), "{p:?}");
        // Hydrostatic: the largest ρ (g h + p_nh) is ρ g h of the largest h, to the last bit
        // (a product with positive factors is monotone in h).
        prop_assert_eq!(p.peak_bed_pressure, rho * (g * p.peak_depth), "{:?}", p);
        match p.arrival {
            None => {
                prop_assert!(
                    h_now < arrival_depth,
                    "{p:?}: the target is {h_now:?} deep now"
                );
                prop_assert_eq!(p.level, WarningLevel::None);
                prop_assert_eq!(p.lead(), None);
            }
            Some(a) => {
                prop_assert!(p.peak_depth >= arrival_depth, "{p:?}");
                // The forecast runs on a clock of its own from now; its arrival is reported on
                // the readings' clock, now + the time into the forecast, which rounds to now
                // where that clock is coarser than the time (1e12 s in f32 resolves 65536 s).
                // Allowed only where the clock resolves no better than 1/8 s.
                let coarse = now.to_f64().abs() * eps >= 0.125;
                prop_assert!(
                    (a <= now) == (h_now >= arrival_depth)
                        || (a == now && coarse && h_now < arrival_depth),
                    "{:?}, depth now {:?}",
                    p,
                    h_now
                );
                if a > now || h_now < arrival_depth {
                    prop_assert!(within(a), "{p:?}: arrival after the forecast's end");
                } else {
                    // The first crossing in the nowcast that began the stretch: after the
                    // reading before it, at the latest at its own.
                    let first = stretch.unwrap_or(0);
                    prop_assert!(first >= 1, "arrival {a:?} before any nowcast: {routed:?}");
                    prop_assert!(
                        a > routed[first - 1] && a <= routed[first],
                        "arrival {a:?} outside ({:?}, {:?}]: {p:?}",
                        routed[first - 1],
                        routed[first]
                    );
                }
                prop_assert_eq!(p.lead(), Some((a - now).max(T::ZERO)));
            }
        }
        prop_assert_eq!(
            p.level,
            expected_level(s, p.peak_depth, p.lead()),
            "{:?}",
            p
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(100))]

    #[test]
    fn station_readings_f64(s in spec()) {
        station_case::<f64>(&s)?;
    }

    #[test]
    fn station_readings_f32(s in spec()) {
        station_case::<f32>(&s)?;
    }
}

// ---------------------------------------------------------------------------------------------
// The station's configuration

/// The constructors of a station's parts name the input outside its documented range: the
/// gauge (depth range in (0, 1e6] m, speed range in (0, 1e4] m/s, a gap > 0 s, c_s in (0, 1.5],
/// F in (0, 10]), the forecast (horizon in (0, 1e6] s, 1 to 1e7 steps, a trend window > 0 s),
/// the thresholds (0 < arrival ≤ warning ≤ alarm ≤ 1e4 m, 0 ≤ lead ≤ 1e12 s), the channel
/// (tan θ in [0, 100], dx in [1e-6, 1e6] m, the target inside it) and the station (density in
/// [1, 1e5] kg/m³).
fn configuration_case<T: Real>(v: [f64; 5], steps: u32, target: f64) -> R {
    let c = T::from_f64;
    let t = v.map(c);
    let pos = |x: T, hi: f64| x > T::ZERO && x <= c(hi);
    let one = |r: Result<(), talus_kernel::Error>, bad: &[(bool, &'static str)]| {
        let mut known = crate::checks::Known::default();
        for &(b, name) in bad {
            known.bad_if(b, name);
        }
        crate::checks::judge(&r, &known)
    };
    one(
        Gauge::new(t[0], t[1], t[2]).map(|_| ()),
        &[
            (!limits::H0.contains(t[0]), "max_depth"),
            (
                !(t[1] > T::ZERO && limits::SPEED.contains(t[1])),
                "max_speed",
            ),
            (!limits::STEP.contains(t[2]), "max_gap"),
        ],
    )?;
    let gauge = Gauge::new(c(5.0), c(10.0), c(30.0)).unwrap();
    one(
        gauge.with_velocity_rule(t[3], t[4]).map(|_| ()),
        &[
            (!pos(t[3], 1.5), "surface_factor"),
            (!pos(t[4], 10.0), "froude"),
        ],
    )?;
    one(
        Forecast::new(t[2], steps, InflowForecast::Trend { window: t[0] }).map(|_| ()),
        &[
            (!pos(t[2], 1e6), "horizon"),
            (!(1..=10_000_000).contains(&steps), "max_steps"),
            (!limits::STEP.contains(t[0]), "trend_window"),
        ],
    )?;
    let depth = |x: T| limits::DEPTH.contains(x);
    one(
        Thresholds::new(t[0], t[1], t[2], t[3]).map(|_| ()),
        &[
            (!limits::H0.contains(t[0]), "arrival_depth"),
            (!(t[1] >= t[0] && depth(t[1])), "warning_depth"),
            (!(t[2] >= t[1] && depth(t[2])), "alarm_depth"),
            (
                !(t[3] >= T::ZERO && limits::TIME.contains(t[3])),
                "alarm_lead",
            ),
        ],
    )?;
    let (dx, tan) = (t[1], t[3]);
    let length = dx.to_f64() * NX as f64;
    let target_x = c(target * length);
    let ch = Channel::<T, NX>::uniform(dx, tan, target_x);
    let k = (target_x / dx).to_f64();
    // The lowest cell centre, (NX − ½) dx below the gauge's level by tan θ, within the limits
    // of elevations (within 1e-6 of them either answer).
    let lowest = (NX as f64 - 0.5) * dx.to_f64() * tan.to_f64();
    let mut known = crate::checks::Known::default();
    known.bad_if(!limits::TAN_PHI.contains(tan), "tan_theta");
    known.bad_if(!limits::DX.contains(dx), "dx");
    known.bad_if(!(k >= 0.0 && k < NX as f64), "target_x");
    known.bad_if(lowest > 1e6 * (1.0 + 1e-6), "zb");
    if lowest > 1e6 * (1.0 - 1e-6) {
        known.maybe("zb");
    }
    crate::checks::judge(&ch, &known)?;
    if let Ok(ch) = ch {
        // The bed falls at tan θ from the gauge: z_b = −x tan θ at the cell centres.
        for (i, z) in ch.bed().iter().enumerate() {
            let x = (i as f64 + 0.5) * dx.to_f64();
            let eps = T::EPSILON.to_f64();
            let exact = -x * tan.to_f64();
            // (Below 1e-30 m the subnormals of f32 round coarsely: 0 to within 1e-30.)
            prop_assert!(
                (z.to_f64() - exact).abs() <= 4.0 * (i as f64 + 2.0) * eps * exact.abs() + 1e-30,
                "cell {i}: z_b {z:?}, -x tan = {exact}"
            );
        }
        prop_assert!(ch.target() < NX);
        let model = Model::of(
            Scheme::new(AnyRiemann::Hll, AnyRecon::Minmod, c(0.45)).unwrap(),
            Physics::new(c(9.81), AnyEarth::Water, AnyFriction::None, c(1e-6)).unwrap(),
            Hydrostatic,
            Boundaries::all(Bc::Wall),
        );
        let forecast = Forecast::new(c(10.0), 10, InflowForecast::Hold).unwrap();
        let thresholds = Thresholds::new(c(0.1), c(0.5), c(1.0), c(10.0)).unwrap();
        let st = Station::<Cfg<T>, N_HIST, NX>::new(&ch, model, gauge, forecast, thresholds, t[4]);
        let rho = t[4];
        one(
            st.map(|_| ()),
            &[(!(rho >= T::ONE && rho <= c(1e5)), "density")],
        )?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn station_configuration_is_validated_f64(
        v in proptest::array::uniform5(crate::strategies::around(0.0, 20.0)),
        steps in prop_oneof![3 => 1u32..1000, 1 => Just(0u32), 1 => Just(10_000_001u32)],
        target in prop_oneof![4 => 0.0..1.0f64, 1 => -0.5..1.5f64],
    ) {
        configuration_case::<f64>(v, steps, target)?;
    }

    #[test]
    fn station_configuration_is_validated_f32(
        v in proptest::array::uniform5(crate::strategies::around(0.0, 20.0)),
        steps in prop_oneof![3 => 1u32..1000, 1 => Just(0u32), 1 => Just(10_000_001u32)],
        target in prop_oneof![4 => 0.0..1.0f64, 1 => -0.5..1.5f64],
    ) {
        configuration_case::<f32>(v, steps, target)?;
    }

    /// The warning level rises with the peak and with a shorter lead (the levels are ordered
    /// by severity, and the table of `Thresholds` only ever raises the level for a deeper peak
    /// or a closer arrival); without an arrival it is `None`, with one at least `Watch`.
    #[test]
    fn warning_levels_rise_with_the_peak_and_the_nearness(
        th in (0.01..1.0f64, 0.0..2.0f64, 0.0..2.0f64, 0.0..60.0f64),
        peaks in (0.0..5.0f64, 0.0..5.0f64),
        leads in (0.0..120.0f64, 0.0..120.0f64),
    ) {
        let t = Thresholds::new(th.0, th.0 + th.1, th.0 + th.1 + th.2, th.3).unwrap();
        let (p1, p2) = (peaks.0.min(peaks.1), peaks.0.max(peaks.1));
        let (near, far) = (leads.0.min(leads.1), leads.0.max(leads.1));
        prop_assert_eq!(t.level(p2, None), WarningLevel::None);
        let low = t.level(p1, Some(far));
        prop_assert!(low >= WarningLevel::Watch);
        prop_assert!(t.level(p2, Some(far)) >= low);
        prop_assert!(t.level(p1, Some(near)) >= low);
        prop_assert!(t.level(p2, Some(near)) >= t.level(p2, Some(far)).max(t.level(p1, Some(near))));
    }
}
