use super::fault::{Clock, Fault, FaultInjector, Field, Schedule, Spike};
use super::*;
use crate::Error;
extern crate std;
use std::vec::Vec;

#[test]
fn flags_and_configuration_are_validated() {
    let g = Gauge::new(5.0_f64, 10.0, 30.0).unwrap();
    assert!(Gauge::new(0.0_f64, 10.0, 30.0).is_err());
    assert!(g.with_velocity_rule(0.0, 1.0).is_err());
    assert!(g.with_velocity_rule(1.0, 11.0).is_err());
    assert!(Forecast::new(0.0_f64, 10, InflowForecast::Hold).is_err());
    assert!(Forecast::new(10.0_f64, 0, InflowForecast::Hold).is_err());
    assert!(Channel::<f64, 10>::uniform(1.0, 0.1, 10.0).is_err());
    assert!(Channel::<f64, 10>::from_profile(&[[0.0, 0.0]], 1.0).is_err());
    assert!(Channel::<f64, 10>::from_profile(&[[0.0, 0.0], [0.0, 1.0]], 1.0).is_err());
    let c = Channel::<f64, 4>::from_profile(&[[0.0, 0.0], [2.0, -2.0], [4.0, -2.0]], 3.0).unwrap();
    assert_eq!(c.bed(), &[-0.5, -1.5, -2.0, -2.0]);
    assert_eq!(c.target(), 3);
    assert!(ReadingFlag::Gap { dt: 1.0 }.accepted());
    assert!(!ReadingFlag::TimeBackwards { dt: 0.0 }.accepted());
}

#[test]
fn the_gauge_accepts_by_its_rule() {
    let g = Gauge::new(5.0_f64, 10.0, 30.0).unwrap();
    let r = |depth, velocity| Reading {
        t: 1.0,
        depth,
        velocity,
    };
    // The Froude rule, F = 1: u = (g h)^½.
    let a = g.accept(&r(0.4, None), 9.0).unwrap();
    let u = (9.0_f64 * 0.4).sqrt();
    assert_eq!((a.velocity, a.q, a.measured), (u, 0.4 * u, false));
    let a = g.accept(&r(0.0, Some(3.0)), 9.0).unwrap();
    assert_eq!((a.velocity, a.q, a.measured), (0.0, 0.0, true));
    assert_eq!(
        g.accept(&r(0.5, Some(f64::NAN)), 9.0),
        Err(ReadingFlag::NotFinite { param: "velocity" })
    );
    assert_eq!(g.check(&r(6.0, None)).name(), "out-of-range");
}

/// The name of the parameter an error is about.
fn param(e: Result<FaultInjector<f64>, Error>) -> &'static str {
    match e {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    }
}

#[test]
fn fault_parameters_are_validated_by_name() {
    let f = || FaultInjector::<f64>::new(1).unwrap();
    let every0 = Schedule::Every { first: 0, every: 0 };
    let rate = Schedule::Rate { per_mille: 1001 };
    assert_eq!(param(FaultInjector::new(0)), "seed");
    assert_eq!(
        param(f().with_not_finite(rate, Field::Time)),
        "not_finite_per_mille"
    );
    assert_eq!(
        param(f().with_not_finite(every0, Field::Time)),
        "not_finite_every"
    );
    assert_eq!(
        param(f().with_spike(rate, Spike::DepthTo(1.0))),
        "spike_per_mille"
    );
    assert_eq!(
        param(f().with_spike(Schedule::Never, Spike::DepthTimes(f64::NAN))),
        "spike_factor"
    );
    assert_eq!(
        param(f().with_spike(Schedule::Never, Spike::VelocityTo(f64::INFINITY))),
        "spike_value"
    );
    assert_eq!(param(f().with_outage(every0, 3)), "outage_every");
    assert_eq!(
        param(f().with_outage(Schedule::Never, 0)),
        "outage_readings"
    );
    assert_eq!(
        param(f().with_clock_back(Schedule::Never, 0.0, Clock::Glitch)),
        "clock_back"
    );
    assert_eq!(
        param(f().with_clock_ahead(Schedule::Never, f64::NAN, Clock::Step)),
        "clock_ahead"
    );
    assert_eq!(
        param(f().with_clock_ahead(rate, 1.0, Clock::Step)),
        "clock_ahead_per_mille"
    );
    assert!(
        f().with_not_finite(Schedule::Rate { per_mille: 1000 }, Field::Depth)
            .is_ok()
    );
}

fn clean(n: u32) -> impl Iterator<Item = Reading<f64>> {
    (0..n).map(|k| Reading {
        t: 2.0 * f64::from(k),
        depth: 0.01 * f64::from(k),
        velocity: if k % 3 == 0 { None } else { Some(1.5) },
    })
}

#[test]
fn an_injector_without_faults_passes_readings_unchanged() {
    let out: Vec<_> = FaultInjector::new(9).unwrap().inject(clean(50)).collect();
    assert!(
        out.iter()
            .zip(clean(50))
            .all(|(i, r)| i.fault.is_none() && i.reading == Some(r))
    );
}

#[test]
fn schedules_strike_where_they_say() {
    let every = Schedule::Every { first: 3, every: 7 };
    let inj = FaultInjector::new(5)
        .unwrap()
        .with_spike(every, Spike::DepthTo(99.0))
        .unwrap();
    let struck: Vec<usize> = inj
        .inject(clean(40))
        .enumerate()
        .filter(|(_, i)| i.fault.is_some())
        .map(|(k, _)| k)
        .collect();
    assert_eq!(struck, [3, 10, 17, 24, 31, 38]);
    // A rate of 100 per mille over 20 000 readings: 2000 ± 3 sigma (sigma = 42).
    let inj = FaultInjector::new(12345)
        .unwrap()
        .with_not_finite(Schedule::Rate { per_mille: 100 }, Field::Depth)
        .unwrap();
    let n = inj
        .inject(clean(20_000))
        .filter(|i| i.fault.is_some())
        .count();
    assert!((1873..=2127).contains(&n), "{n}");
}

#[test]
fn faults_are_deterministic_and_kinds_do_not_move_each_other() {
    let spikes = |inj: FaultInjector<f64>| -> Vec<usize> {
        inj.inject(clean(2000))
            .enumerate()
            .filter(|(_, i)| matches!(i.fault, Some(Fault::Spike { .. })))
            .map(|(k, _)| k)
            .collect()
    };
    let base = FaultInjector::new(77)
        .unwrap()
        .with_spike(Schedule::Rate { per_mille: 50 }, Spike::VelocityTo(40.0))
        .unwrap();
    let alone = spikes(base.clone());
    assert_eq!(alone, spikes(base.clone()));
    assert!(alone.len() > 50);
    // With NaN faults too, the spikes are where they were, except where a NaN took precedence.
    let both = base
        .with_not_finite(Schedule::Every { first: 0, every: 5 }, Field::Time)
        .unwrap();
    let expected: Vec<usize> = alone.iter().copied().filter(|k| k % 5 != 0).collect();
    assert_eq!(spikes(both), expected);
}

#[test]
fn outages_drop_runs_and_clock_steps_last() {
    let inj = FaultInjector::new(3)
        .unwrap()
        .with_outage(
            Schedule::Every {
                first: 2,
                every: 10,
            },
            3,
        )
        .unwrap()
        .with_clock_back(
            Schedule::Every {
                first: 7,
                every: 100,
            },
            5.0,
            Clock::Step,
        )
        .unwrap()
        .with_clock_ahead(
            Schedule::Every {
                first: 8,
                every: 100,
            },
            30.0,
            Clock::Glitch,
        )
        .unwrap();
    let out: Vec<_> = inj.inject(clean(14)).collect();
    let dropped: Vec<usize> = (0..14).filter(|&k| out[k].reading.is_none()).collect();
    assert_eq!(dropped, [2, 3, 4, 12, 13]);
    assert_eq!(out[3].fault, Some(Fault::Dropped { left: 1 }));
    let t = |k: usize| out[k].reading.unwrap().t;
    // Back 5 s from reading 7 on; reading 8 also 30 s ahead, for itself only.
    assert_eq!(
        [t(6), t(7), t(8), t(9)],
        [12.0, 9.0, 16.0 - 5.0 + 30.0, 13.0]
    );
    assert_eq!(
        out[7].fault,
        Some(Fault::ClockJump {
            by: -5.0,
            clock: Clock::Step
        })
    );
    assert_eq!(out[9].fault, None);
}

#[test]
fn not_finite_and_spikes_set_the_field() {
    let r = Reading {
        t: 1.0,
        depth: 0.5,
        velocity: None,
    };
    let all = Schedule::Every { first: 0, every: 1 };
    let one = |inj: FaultInjector<f64>| {
        let mut inj = inj;
        inj.apply(r)
    };
    let f = || FaultInjector::<f64>::new(1).unwrap();
    let v = one(f().with_not_finite(all, Field::Velocity).unwrap());
    assert!(v.reading.unwrap().velocity.unwrap().is_nan());
    assert_eq!(v.fault, Some(Fault::NotFinite { param: "velocity" }));
    let d = one(f().with_spike(all, Spike::DepthTimes(30.0)).unwrap());
    assert_eq!(d.reading.unwrap().depth, 15.0);
    assert_eq!(
        d.fault,
        Some(Fault::Spike {
            param: "depth",
            value: 15.0
        })
    );
    // No velocity to multiply: no fault.
    let u = one(f().with_spike(all, Spike::VelocityTimes(30.0)).unwrap());
    assert_eq!((u.reading, u.fault), (Some(r), None));
}
