use super::*;

/// y'' = −y as a first-order system: y = (sin x, cos x).
struct Oscillator;
impl OdeSystem<f64, 2> for Oscillator {
    type Event = ();
    fn rhs(&self, _x: f64, y: &State<f64, 2>) -> Option<State<f64, 2>> {
        Some(State::<f64, 2>::new(y.y, -y.x))
    }
}

/// y' = −1 from y = 1, with the event y < 1/2 (reached at x = 1/2) and singular for y < 0.
struct Falling;
impl OdeSystem<f64, 1> for Falling {
    type Event = u8;
    fn rhs(&self, _x: f64, y: &State<f64, 1>) -> Option<State<f64, 1>> {
        (y.x >= 0.0).then(|| State::<f64, 1>::new(-1.0))
    }
    fn check(&self, _x: f64, y: &State<f64, 1>) -> Option<u8> {
        (y.x < 0.5).then_some(7)
    }
}

/// y' = −1/(2y) from y = 1: y = sqrt(1 − x), singular at x = 1.
struct SqrtEnd;
impl OdeSystem<f64, 1> for SqrtEnd {
    type Event = ();
    fn rhs(&self, _x: f64, y: &State<f64, 1>) -> Option<State<f64, 1>> {
        (y.x > 0.0).then(|| State::<f64, 1>::new(-0.5 / y.x))
    }
}

fn grid(a: f64, b: f64, n: usize) -> [f64; 64] {
    let mut xs = [b; 64];
    for (i, x) in xs.iter_mut().enumerate().take(n) {
        *x = a + (b - a) * i as f64 / (n - 1) as f64;
    }
    xs
}

#[test]
fn rk4_converges_at_fourth_order_on_the_oscillator() {
    let xs = [core::f64::consts::PI];
    let mut errs = [0.0; 3];
    for (k, n) in [20.0, 40.0, 80.0].iter().enumerate() {
        let mut ys = [State::<f64, 2>::zeros()];
        let run = integrate(
            &Rk4::new(xs[0] / n),
            &Oscillator,
            0.0,
            State::<f64, 2>::new(0.0, 1.0),
            xs[0],
            &xs,
            &mut ys,
        )
        .unwrap();
        assert!(run.reached());
        assert_eq!(run.steps, *n as u32);
        assert_eq!(run.evaluations, 1 + 4 * *n as u32);
        errs[k] = (ys[0].x - 0.0).abs() + (ys[0].y + 1.0).abs();
    }
    for w in errs.windows(2) {
        let order = libm::log2(w[0] / w[1]);
        assert!((order - 4.0).abs() < 0.1, "order {order}");
    }
}

#[test]
fn dopri_meets_its_tolerance_at_dense_output_points() {
    let xs = grid(0.0, 10.0, 64);
    let mut ys = [State::<f64, 2>::zeros(); 64];
    for tol in [1e-6, 1e-9, 1e-12] {
        let run = integrate(
            &DormandPrince::new(tol, tol),
            &Oscillator,
            0.0,
            State::<f64, 2>::new(0.0, 1.0),
            10.0,
            &xs,
            &mut ys,
        )
        .unwrap();
        assert!(run.reached());
        assert_eq!(run.written, 64);
        let worst = xs
            .iter()
            .zip(ys.iter())
            .map(|(x, y)| (y.x - libm::sin(*x)).abs().max((y.y - libm::cos(*x)).abs()))
            .fold(0.0, f64::max);
        // Global error over ten radians stays within a small multiple of the tolerance.
        assert!(worst < 50.0 * tol, "tol {tol}: worst {worst}");
        assert!(worst > 0.0);
    }
}

#[test]
fn dopri_dense_output_is_fourth_order_between_steps() {
    // One fixed first step of size h; the interpolant's error at θ = 1/2 must fall like h⁵.
    let mut errs = [0.0; 2];
    for (k, h) in [0.2, 0.1].iter().enumerate() {
        let m = DormandPrince {
            h_init: Some(*h),
            h_max: *h,
            ..DormandPrince::new(1e-3, 1e-3)
        };
        let xs = [h / 2.0, *h];
        let mut ys = [State::<f64, 2>::zeros(); 2];
        integrate(
            &m,
            &Oscillator,
            0.0,
            State::<f64, 2>::new(0.0, 1.0),
            *h,
            &xs,
            &mut ys,
        )
        .unwrap();
        errs[k] = (ys[0].x - libm::sin(h / 2.0)).abs();
    }
    let order = libm::log2(errs[0] / errs[1]);
    assert!(order > 4.7, "local order of the interpolant {order}");
}

#[test]
fn events_are_located_by_bisection_and_nothing_past_them_is_written() {
    let xs = grid(0.0, 2.0, 21);
    let mut ys = [State::<f64, 1>::new(-99.0); 64];
    for method in [0, 1] {
        ys.iter_mut().for_each(|y| y.x = -99.0);
        let y0 = State::<f64, 1>::new(1.0);
        let run = if method == 0 {
            integrate(
                &Rk4::new(0.3),
                &Falling,
                0.0,
                y0,
                2.0,
                &xs[..21],
                &mut ys[..21],
            )
        } else {
            integrate(
                &DormandPrince::new(1e-8, 1e-8),
                &Falling,
                0.0,
                y0,
                2.0,
                &xs[..21],
                &mut ys[..21],
            )
        }
        .unwrap();
        assert_eq!(run.stop, Stop::Event(7));
        assert!((run.x - 0.5).abs() < 1e-12, "event at {}", run.x);
        // Outputs at x = 0, 0.1, ..., 0.4 are written (x = 0.5 is the boundary itself).
        assert!(run.written == 5 || run.written == 6, "{}", run.written);
        assert!(ys[..run.written].iter().all(|y| y.x >= 0.5 - 1e-12));
        assert!(ys[run.written..21].iter().all(|y| y.x == -99.0));
    }
}

#[test]
fn a_singular_right_hand_side_stops_cleanly() {
    let xs = [2.0];
    let mut ys = [State::<f64, 1>::zeros()];
    let y0 = State::<f64, 1>::new(1.0);
    let run = integrate(
        &DormandPrince::new(1e-10, 1e-10),
        &SqrtEnd,
        0.0,
        y0,
        2.0,
        &xs,
        &mut ys,
    )
    .unwrap();
    assert!(
        matches!(run.stop, Stop::Singular | Stop::StepSizeUnderflow),
        "{:?}",
        run.stop
    );
    assert!(run.x < 1.0 + 1e-6 && run.x > 0.99, "stopped at {}", run.x);
    assert!(run.y.x > 0.0);
    assert!(run.y.x.is_finite());
    assert_eq!(run.written, 0);
    let run = integrate(&Rk4::new(0.01), &SqrtEnd, 0.0, y0, 2.0, &xs, &mut ys).unwrap();
    assert_eq!(run.stop, Stop::Singular);
    assert!(run.x < 1.0 + 1e-6);
}

#[test]
fn integrates_backwards() {
    let xs = [-1.0, -core::f64::consts::PI];
    let mut ys = [State::<f64, 2>::zeros(); 2];
    let run = integrate(
        &DormandPrince::new(1e-11, 1e-11),
        &Oscillator,
        0.0,
        State::<f64, 2>::new(0.0, 1.0),
        -core::f64::consts::PI,
        &xs,
        &mut ys,
    )
    .unwrap();
    assert!(run.reached());
    assert!((ys[0].x - libm::sin(-1.0)).abs() < 1e-9);
    assert!((ys[1].y + 1.0).abs() < 1e-9);
}

#[test]
fn bad_settings_and_grids_are_errors() {
    let y0 = State::<f64, 2>::new(0.0, 1.0);
    let mut ys = [State::<f64, 2>::zeros(); 2];
    let osc = &Oscillator;
    let rk = Rk4::new(0.1);
    let run = integrate(&rk, osc, 0.0, y0, 1.0, &[], &mut ys[..0]).unwrap();
    assert!(run.reached() && run.written == 0);
    assert!((run.y.x - libm::sin(1.0)).abs() < 1e-5);
    let e = integrate(&rk, osc, 0.0, y0, 2.0, &[1.0, 2.0], &mut ys[..1]);
    assert!(matches!(e, Err(Error::Storage { needed: 2, .. })));
    let e = integrate(&rk, osc, 0.0, y0, 2.0, &[2.0, 1.0], &mut ys);
    assert!(matches!(e, Err(Error::InvalidParameter { name: "xs", .. })));
    let e = integrate(&rk, osc, 0.0, y0, 1.0, &[0.5, 1.5], &mut ys);
    assert!(matches!(e, Err(Error::InvalidParameter { name: "xs", .. })));
    let e = integrate(&rk, osc, 0.0, y0, f64::NAN, &[], &mut ys[..0]);
    assert!(matches!(
        e,
        Err(Error::InvalidParameter { name: "x_end", .. })
    ));
    let e = integrate(&Rk4::new(-0.1), osc, 0.0, y0, 1.0, &[1.0], &mut ys[..1]);
    assert!(matches!(
        e,
        Err(Error::InvalidParameter { name: "step", .. })
    ));
    let e = integrate(&Rk4::new(1e-9), osc, 0.0, y0, 1.0, &[1.0], &mut ys[..1]);
    assert!(matches!(
        e,
        Err(Error::InvalidParameter { name: "step", .. })
    ));
    let e = integrate(
        &DormandPrince::new(0.0, 1e-9),
        &Oscillator,
        0.0,
        y0,
        1.0,
        &[1.0],
        &mut ys[..1],
    );
    assert!(matches!(
        e,
        Err(Error::InvalidParameter { name: "rtol", .. })
    ));
    let e = integrate(
        &DormandPrince::new(1e-9, f64::NAN),
        &Oscillator,
        0.0,
        y0,
        1.0,
        &[1.0],
        &mut ys[..1],
    );
    assert!(matches!(
        e,
        Err(Error::InvalidParameter { name: "atol", .. })
    ));
    let e = integrate(
        &Rk4::new(0.1),
        &Oscillator,
        0.0,
        State::<f64, 2>::new(f64::NAN, 1.0),
        1.0,
        &[1.0],
        &mut ys[..1],
    );
    assert!(matches!(e, Err(Error::InvalidParameter { name: "y0", .. })));
}

#[test]
fn the_step_budget_is_reported() {
    let m = DormandPrince {
        max_steps: 5,
        ..DormandPrince::new(1e-12, 1e-12)
    };
    let mut ys = [State::<f64, 2>::zeros()];
    let run = integrate(
        &m,
        &Oscillator,
        0.0,
        State::<f64, 2>::new(0.0, 1.0),
        100.0,
        &[100.0],
        &mut ys,
    )
    .unwrap();
    assert_eq!(run.stop, Stop::StepLimit);
    assert_eq!(run.written, 0);
}

#[test]
fn works_in_f32() {
    struct Osc32;
    impl OdeSystem<f32, 2> for Osc32 {
        type Event = ();
        fn rhs(&self, _x: f32, y: &State<f32, 2>) -> Option<State<f32, 2>> {
            Some(State::<f32, 2>::new(y.y, -y.x))
        }
    }
    let mut ys = [State::<f32, 2>::zeros()];
    integrate(
        &DormandPrince::new(1e-5_f32, 1e-6),
        &Osc32,
        0.0,
        State::<f32, 2>::new(0.0, 1.0),
        1.0,
        &[1.0],
        &mut ys,
    )
    .unwrap();
    assert!((ys[0].x - libm::sinf(1.0)).abs() < 2e-5);
}
