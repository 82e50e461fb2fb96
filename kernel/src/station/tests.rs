use super::*;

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
