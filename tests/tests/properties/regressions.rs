//! Explicit regression cases: the classic traps.

use crate::checks::{finite, rel};
use crate::ode::Wild;
use talus_kernel::bed::{Bed, GaussianHump};
use talus_kernel::flow::{G, SteadyFlow};
use talus_kernel::material::{EarthPressure, check_k, k_equal_friction};
use talus_kernel::ode::{DormandPrince, OdeSystem, Rk4, State, integrate};
use talus_kernel::scalar::nth_root;
use talus_kernel::steady::{HumpPoint, HumpProblem, Overfall, Shooting, SolitaryWave};
use talus_kernel::{Error, NoSolution, Real};

/// The name of an `InvalidParameter` error (its valid range non-empty); panics on anything else.
fn invalid_name<X: std::fmt::Debug>(r: Result<X, Error>) -> &'static str {
    match r {
        Err(Error::InvalidParameter { name, valid, .. }) => {
            assert!(!name.is_empty() && !valid.is_empty());
            name
        }
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

fn dopri<T: Real>(rtol: f64, atol: f64) -> DormandPrince<T> {
    DormandPrince::new(T::from_f64(rtol), T::from_f64(atol))
}

/// `m` with each of its settings in turn set to `v`, with the setting's name.
fn with_each_setting<T: Real>(m: DormandPrince<T>, v: T) -> [(DormandPrince<T>, &'static str); 4] {
    [
        (DormandPrince { rtol: v, ..m }, "rtol"),
        (DormandPrince { atol: v, ..m }, "atol"),
        (DormandPrince { h_max: v, ..m }, "h_max"),
        (
            DormandPrince {
                h_init: Some(v),
                ..m
            },
            "h_init",
        ),
    ]
}

/// The system y' = −y with none of [`Wild`]'s traps in reach.
fn tame<T: Real>() -> Wild<T> {
    let c = T::from_f64;
    Wild {
        rate: -T::ONE,
        none_below: c(f64::NEG_INFINITY),
        nan_beyond: c(f64::INFINITY),
        inf_below: c(f64::NEG_INFINITY),
        event_above: c(f64::INFINITY),
    }
}

pub(crate) fn paper_wave<T: Real>() -> SolitaryWave<T> {
    SolitaryWave::new(T::from_f64(1.5), T::ONE, T::from_f64(3.0)).unwrap()
}

pub(crate) fn paper_overfall<T: Real>() -> Overfall<T> {
    let c = T::from_f64;
    Overfall::new(T::ONE, c(3.0), c(-3.5), c(0.958)).unwrap()
}

fn sivakumaran<T: Real>() -> HumpProblem<T, GaussianHump<T>> {
    let c = T::from_f64;
    let flow = SteadyFlow::new(c(0.11197), c(G), T::ONE, c(3.0)).unwrap();
    HumpProblem::new(flow, GaussianHump::sivakumaran(), c(-1.0852), c(1.0852)).unwrap()
}

fn nan_everywhere<T: Real>() {
    let c = T::from_f64;
    let n = c(f64::NAN);
    assert_eq!(
        invalid_name(EarthPressure::from_angles(n, c(0.3))),
        "phi_int"
    );
    assert_eq!(
        invalid_name(EarthPressure::from_angles(c(0.5), n)),
        "phi_bed"
    );
    assert_eq!(invalid_name(EarthPressure::from_angles(n, n)), "phi_int");
    assert_eq!(invalid_name(k_equal_friction(n)), "phi");
    assert_eq!(invalid_name(check_k(n)), "k");
    assert_eq!(invalid_name(GaussianHump::new(n, c(0.24))), "amplitude");
    assert_eq!(invalid_name(GaussianHump::new(c(0.2), n)), "sigma");

    let flow = [c(0.11197), c(G), T::ONE, c(3.0)];
    for (i, name) in ["q", "g", "k", "alpha"].into_iter().enumerate() {
        let mut a = flow;
        a[i] = n;
        assert_eq!(invalid_name(SteadyFlow::new(a[0], a[1], a[2], a[3])), name);
    }
    let wave = [c(1.5), T::ONE, c(3.0)];
    for (i, name) in ["froude", "k", "alpha"].into_iter().enumerate() {
        let mut a = wave;
        a[i] = n;
        assert_eq!(invalid_name(SolitaryWave::new(a[0], a[1], a[2])), name);
    }
    let fall = [T::ONE, c(3.0), c(-3.5), c(0.958)];
    for (i, name) in ["k", "alpha", "bc_s", "bc_y"].into_iter().enumerate() {
        let mut a = fall;
        a[i] = n;
        assert_eq!(invalid_name(Overfall::new(a[0], a[1], a[2], a[3])), name);
    }
    let p = sivakumaran::<T>();
    let (flow, bed) = (*p.flow(), *p.bed());
    assert_eq!(
        invalid_name(HumpProblem::new(flow, bed, n, c(1.0))),
        "x_start"
    );
    assert_eq!(
        invalid_name(HumpProblem::new(flow, bed, c(-1.0), n)),
        "x_end"
    );

    // Grids with a NaN first, in the middle and last.
    let m = dopri::<T>(1e-6, 1e-8);
    for at in 0..3 {
        let mut chi = [T::ZERO, c(1.0), c(2.0)];
        chi[at] = n;
        let mut y = [T::ZERO; 3];
        let name = invalid_name(paper_wave::<T>().profile(&m, &chi, &mut y));
        assert!(
            ["chi", "xs"].contains(&name),
            "chi {chi:?}: error names {name:?}"
        );
        let mut s = [c(-3.5), c(-2.0), c(0.0)];
        s[at] = n;
        let name = invalid_name(paper_overfall::<T>().profile(&m, &s, &mut y));
        assert!(["s", "xs"].contains(&name), "s {s:?}: error names {name:?}");
    }
    // NaN in every setting of the methods.
    let chi = [T::ZERO, c(1.0), c(2.0)];
    let mut y = [T::ZERO; 3];
    let wave = paper_wave::<T>();
    let name = invalid_name(wave.profile(&Rk4::new(n), &chi, &mut y));
    assert_eq!(name, "step");
    for (method, name) in with_each_setting(m, n) {
        assert_eq!(invalid_name(wave.profile(&method, &chi, &mut y)), name);
    }
    // integrate: every argument.
    let sys = tame::<T>();
    let y0 = State::<T, 2>::new(T::ONE, T::ZERO);
    let xs = [T::ZERO, T::ONE];
    let mut ys = [State::<T, 2>::from_element(T::ZERO); 2];
    let call = |x0: T, y0: State<T, 2>, x_end: T, xs: &[T], ys: &mut [State<T, 2>]| {
        integrate(&m, &sys, x0, y0, x_end, xs, ys).map(|r| r.stop)
    };
    assert_eq!(invalid_name(call(n, y0, T::ONE, &xs, &mut ys)), "x0");
    assert_eq!(invalid_name(call(T::ZERO, y0, n, &xs, &mut ys)), "x_end");
    let y0n = State::<T, 2>::new(n, T::ZERO);
    assert_eq!(invalid_name(call(T::ZERO, y0n, T::ONE, &xs, &mut ys)), "y0");
    let y0n = State::<T, 2>::new(T::ZERO, n);
    assert_eq!(invalid_name(call(T::ZERO, y0n, T::ONE, &xs, &mut ys)), "y0");
    assert_eq!(
        invalid_name(call(T::ZERO, y0, T::ONE, &[n, T::ONE], &mut ys)),
        "xs"
    );
    assert_eq!(
        invalid_name(call(T::ZERO, y0, T::ONE, &[T::ZERO, n], &mut ys)),
        "xs"
    );

    // The hump solvers.
    let mut out = [HumpPoint::<T>::default(); 2];
    assert_eq!(
        invalid_name(p.solve_saint_venant(&[n, T::ZERO], &mut out)),
        "xs"
    );
    assert_eq!(
        invalid_name(p.solve_saint_venant(&[T::ZERO, n], &mut out)),
        "xs"
    );
    assert_eq!(invalid_name(p.shoot(&m, &Shooting::default(), n)), "h0");
    let floor = Shooting {
        floor: n,
        ..Shooting::default()
    };
    assert_eq!(
        invalid_name(p.solve_boussinesq(&m, &floor, &[T::ZERO], &mut out[..1])),
        "floor"
    );
    let tol = Shooting {
        profile_tol: n,
        ..Shooting::default()
    };
    assert_eq!(
        invalid_name(p.solve_boussinesq(&m, &tol, &[T::ZERO], &mut out[..1])),
        "profile_tol"
    );

    // Roots of NaN are 0, as documented.
    for k in 2..=8 {
        assert_eq!(nth_root(n, k).to_f64(), 0.0);
    }
    assert_eq!(Real::cbrt(n).to_f64(), 0.0);
    assert_eq!(Real::fifth_root(n).to_f64(), 0.0);
}

#[test]
fn nan_in_every_position_is_an_error_naming_it() {
    nan_everywhere::<f64>();
    nan_everywhere::<f32>();
}

#[test]
fn nan_in_the_boussinesq_grid_is_an_error_naming_it() {
    // The first abscissa NaN passes the range test (every comparison with NaN is false); the
    // grid must still be rejected, wherever the NaN is.
    let p = sivakumaran::<f64>();
    let m = dopri::<f64>(1e-6, 1e-8);
    for xs in [
        [f64::NAN, 0.0, 1.0],
        [-1.0, f64::NAN, 1.0],
        [-1.0, 0.0, f64::NAN],
    ] {
        let mut out = [HumpPoint::<f64>::default(); 3];
        let name = invalid_name(p.solve_boussinesq(&m, &Shooting::default(), &xs, &mut out));
        assert_eq!(name, "xs", "{xs:?}");
        // Also when the shooting itself fails (a step budget of 10): the grid is an input and is
        // checked before any work, not reported as "no solution".
        let short = DormandPrince { max_steps: 10, ..m };
        let name = invalid_name(p.solve_boussinesq(&short, &Shooting::default(), &xs, &mut out));
        assert_eq!(name, "xs", "{xs:?} with a step budget of 10");
    }
}

fn negative_zero<T: Real>() {
    let c = T::from_f64;
    let z = c(-0.0);
    // −0 is 0: valid where 0 is, invalid where 0 is.
    assert_eq!(k_equal_friction(z).unwrap().to_f64(), 1.0);
    let ep = EarthPressure::from_angles(c(0.5), z).unwrap();
    let s = 0.5f64.sin();
    let tol = 1e3 * T::EPSILON.to_f64();
    // φ_bed = 0: Rankine, K_act = (1 − sin φ)/(1 + sin φ) and K_pas its inverse.
    assert!(
        rel(ep.active.to_f64(), (1.0 - s) / (1.0 + s)) < tol,
        "{ep:?}"
    );
    assert!(
        rel(ep.passive.to_f64(), (1.0 + s) / (1.0 - s)) < tol,
        "{ep:?}"
    );
    assert_eq!(invalid_name(EarthPressure::from_angles(z, z)), "phi_int");
    assert_eq!(invalid_name(check_k(z)), "k");
    let flat = GaussianHump::new(z, c(0.24)).unwrap();
    assert_eq!(flat.at(T::ZERO).zb.to_f64(), 0.0);
    assert_eq!(invalid_name(GaussianHump::new(c(0.2), z)), "sigma");
    assert_eq!(invalid_name(SteadyFlow::new(z, c(G), T::ONE, c(3.0))), "q");
    assert_eq!(
        invalid_name(SteadyFlow::new(c(0.1), z, T::ONE, c(3.0))),
        "g"
    );
    assert_eq!(invalid_name(SteadyFlow::new(c(0.1), c(G), z, c(3.0))), "k");
    assert_eq!(
        invalid_name(SteadyFlow::new(c(0.1), c(G), T::ONE, z)),
        "alpha"
    );
    assert_eq!(invalid_name(SolitaryWave::new(z, T::ONE, c(3.0))), "froude");
    // χ = −0 is the crest.
    let wave = paper_wave::<T>();
    let mut y = [T::ZERO; 2];
    wave.profile(&dopri::<T>(1e-6, 1e-8), &[z, T::ONE], &mut y)
        .unwrap();
    let eps = T::EPSILON.to_f64();
    assert!((y[0] - wave.crest()).to_f64().abs() <= 8.0 * eps * wave.crest().to_f64());
    // ς_bc = −0 is a boundary point like any other; y_bc = −0 is not a depth.
    assert!(Overfall::new(T::ONE, c(3.0), z, c(0.958)).is_ok());
    assert_eq!(
        invalid_name(Overfall::new(T::ONE, c(3.0), c(-3.5), z)),
        "bc_y"
    );
    // The crest of the hump is at 0: x_start = −0 is not upstream of it, x_end = −0 not downstream.
    let p = sivakumaran::<T>();
    let (flow, bed) = (*p.flow(), *p.bed());
    assert_eq!(
        invalid_name(HumpProblem::new(flow, bed, z, c(1.0))),
        "x_start"
    );
    assert_eq!(
        invalid_name(HumpProblem::new(flow, bed, c(-1.0), z)),
        "x_end"
    );
    let chi = [T::ZERO, T::ONE];
    assert_eq!(
        invalid_name(wave.profile(&Rk4::new(z), &chi, &mut y)),
        "step"
    );
    let m = dopri::<T>(1e-6, 1e-8);
    for (method, name) in with_each_setting(m, z) {
        assert_eq!(invalid_name(wave.profile(&method, &chi, &mut y)), name);
    }
    // An interval from −0 to +0 is empty: the output at 0 is the initial state.
    let sys = tame::<T>();
    let y0 = State::<T, 2>::new(T::ONE, T::ZERO);
    let mut ys = [State::<T, 2>::from_element(T::ZERO); 1];
    let run = integrate(&m, &sys, z, y0, T::ZERO, &[T::ZERO], &mut ys).unwrap();
    assert!(run.reached());
    assert_eq!(run.written, 1);
    assert_eq!(ys[0], y0);
    for k in 2..=8 {
        assert_eq!(nth_root(z, k).to_f64(), 0.0);
    }
}

#[test]
fn negative_zero_is_zero() {
    negative_zero::<f64>();
    negative_zero::<f32>();
}

/// A call that must either reject `name` or give a usable result, checked by `ok`.
fn rejected_or<X: std::fmt::Debug>(
    what: &str,
    r: Result<X, Error>,
    name: &str,
    ok: impl FnOnce(X) -> Result<(), String>,
) -> Result<(), String> {
    match r {
        Err(Error::InvalidParameter { name: n, .. }) if n == name => Ok(()),
        Err(e) => Err(format!(
            "{what}: expected Ok or an error naming {name}, got {e:?}"
        )),
        Ok(x) => ok(x).map_err(|m| format!("{what}: {m}")),
    }
}

/// A profile result is usable: Ok with finite depths, or a reason why there is no profile.
fn usable_profile<T: Real>(r: Result<(), Error>, y: &[T]) -> Result<(), String> {
    match r {
        Ok(()) if finite(y) => Ok(()),
        Ok(()) => Err(format!("non-finite depths {y:?}")),
        Err(Error::NoSolution(_)) => Ok(()),
        Err(e) => Err(format!(
            "the profile of a validated problem failed with {e:?}"
        )),
    }
}

/// The smallest positive values of the scalar: accepted parameters must give finite results
/// (or be rejected by the constructor, naming them).
fn subnormal<T: Real>(tiny: f64) -> Vec<String> {
    let c = T::from_f64;
    let t = c(tiny);
    assert!(t > T::ZERO, "{tiny} is zero in {}", T::NAME);
    let mut failures = Vec::new();
    let mut record = |r: Result<(), String>| {
        if let Err(m) = r {
            failures.push(format!("{} {tiny:e}: {m}", T::NAME));
        }
    };
    let m = dopri::<T>(1e-6, 1e-8);
    let chi: Vec<T> = (0..5).map(|i| c(i as f64)).collect();
    let s: Vec<T> = (0..8).map(|i| c(-3.5 + 0.5 * i as f64)).collect();

    let k = k_equal_friction(t).unwrap().to_f64();
    record(if k.is_finite() && k >= 1.0 {
        Ok(())
    } else {
        Err(format!("K = {k}"))
    });
    let ep = EarthPressure::from_angles(t, T::ZERO).unwrap();
    record(if finite(&[ep.active, ep.passive]) && ep.active > T::ZERO {
        Ok(())
    } else {
        Err(format!("{ep:?}"))
    });
    // Tiny K is outside limits::K (1e-4 and up): rejected, naming k.
    assert_eq!(invalid_name(check_k(t)), "k");

    // Tiny K in the solitary wave: the crest F0²/K.
    record(rejected_or(
        "solitary, tiny K",
        SolitaryWave::new(c(1.5), t, c(3.0)),
        "k",
        |w| {
            let mut y = vec![T::ZERO; chi.len()];
            if !w.crest().is_finite() {
                return Err(format!("crest {:?}", w.crest()));
            }
            usable_profile(w.profile(&m, &chi, &mut y).map(|_| ()), &y)
        },
    ));
    // Tiny α in the solitary wave: λ = 3K/α.
    record(rejected_or(
        "solitary, tiny alpha",
        SolitaryWave::new(c(1.5), T::ONE, t),
        "alpha",
        |w| {
            if !(w.lambda().is_finite() && w.length_scale().is_finite()) {
                return Err(format!("lambda {:?}", w.lambda()));
            }
            let mut y = vec![T::ZERO; chi.len()];
            usable_profile(w.profile(&m, &chi, &mut y).map(|_| ()), &y)
        },
    ));
    // Tiny K and α in the overfall.
    for (name, k, a) in [("k", t, c(3.0)), ("alpha", T::ONE, t)] {
        let r = Overfall::new(k, a, c(-3.5), c(0.958));
        record(rejected_or(
            &format!("overfall, tiny {name}"),
            r,
            name,
            |f| {
                let mut y = vec![T::ZERO; s.len()];
                usable_profile(f.profile(&m, &s, &mut y).map(|_| ()), &y)
            },
        ));
    }
    // Tiny q, g in a flow: the critical depth (q²/(K g))^(1/3) is positive and representable.
    for (name, q, g) in [("q", t, c(G)), ("g", c(0.11197), t)] {
        let r = SteadyFlow::new(q, g, T::ONE, c(3.0));
        record(rejected_or(&format!("flow, tiny {name}"), r, name, |f| {
            let hc = f.critical_depth();
            if hc.is_finite() && hc > T::ZERO {
                Ok(())
            } else {
                Err(format!("critical depth {hc:?}"))
            }
        }));
    }
    // Tiny σ in the hump: z_bxx = −a/σ² at the crest.
    record(rejected_or(
        "hump, tiny sigma",
        GaussianHump::new(c(0.2), t),
        "sigma",
        |b| {
            let p = b.at(T::ZERO);
            if finite(&[p.zb, p.zbx, p.zbxx]) {
                Ok(())
            } else {
                Err(format!("at(0) = {p:?}"))
            }
        },
    ));
    // Tiny tolerances and steps: rejected, or a usable profile.
    let wave = paper_wave::<T>();
    let mut y = vec![T::ZERO; chi.len()];
    record(match wave.profile(&dopri::<T>(1e-6, tiny), &chi, &mut y) {
        Err(Error::InvalidParameter { name: "atol", .. }) => Ok(()),
        r => usable_profile(r.map(|_| ()), &y),
    });
    assert_eq!(
        invalid_name(wave.profile(&dopri::<T>(tiny, 1e-8), &chi, &mut y)),
        "rtol"
    );
    assert_eq!(
        invalid_name(wave.profile(&Rk4::new(t), &chi, &mut y)),
        "step"
    );
    for k in 2..=8 {
        let r = nth_root(t, k).to_f64();
        record(if r.is_finite() && r > 0.0 {
            Ok(())
        } else {
            Err(format!("nth_root(tiny, {k}) = {r}"))
        });
    }
    failures
}

#[test]
fn subnormal_parameters_are_rejected_or_give_finite_results() {
    let mut failures = Vec::new();
    for tiny in [5e-324, 1e-310, 1e-200] {
        failures.extend(subnormal::<f64>(tiny));
    }
    for tiny in [1.4e-45, 1e-40] {
        failures.extend(subnormal::<f32>(tiny));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_step_larger_than_the_interval() {
    // RK4 with a step of 10 over χ in [0, 4]: one step; the result is coarse but a result.
    let wave = paper_wave::<f64>();
    let chi: Vec<f64> = (0..9).map(|i| 0.5 * i as f64).collect();
    let mut y = vec![0.0; chi.len()];
    usable_profile(wave.profile(&Rk4::new(10.0), &chi, &mut y).map(|_| ()), &y).unwrap();
    // Dormand-Prince starting with (or allowed) a step of 100: clamped to the interval, and the
    // error control still meets the tolerance. Eq. (66) for K = 1, α = 3, F0 = 1.5 is
    // y = 1 + 1.25 sech²(χ) (eq. 67); with rtol 1e-10 the error, amplified at most e⁴ ≈ 55 along
    // the saddle at y = 1, is ≲ 1e-8, so 1e-6 is safe.
    for m in [
        DormandPrince {
            h_init: Some(100.0),
            ..dopri::<f64>(1e-10, 1e-12)
        },
        DormandPrince {
            h_max: 100.0,
            ..dopri::<f64>(1e-10, 1e-12)
        },
    ] {
        wave.profile(&m, &chi, &mut y).unwrap();
        for (c, v) in chi.iter().zip(&y) {
            let exact = talus_kernel::exact::solitary(1.5, 1.0, 3.0, *c);
            assert!((v - exact).abs() < 1e-6, "chi {c}: {v} vs {exact}");
        }
    }
    // One RK4 step on y' = r y is the Taylor polynomial of degree 4 of e^(r h), exactly.
    let sys = Wild {
        rate: -0.7,
        none_below: f64::NEG_INFINITY,
        nan_beyond: f64::INFINITY,
        inf_below: f64::NEG_INFINITY,
        event_above: f64::INFINITY,
    };
    let mut ys = [State::<f64, 2>::zeros(); 1];
    let run = integrate(
        &Rk4::new(100.0),
        &sys,
        0.0,
        State::<f64, 2>::new(1.0, 0.0),
        1.0,
        &[1.0],
        &mut ys,
    )
    .unwrap();
    assert!(run.reached());
    assert_eq!(run.steps, 1);
    let z: f64 = -0.7;
    let taylor = 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
    assert!((ys[0].x - taylor).abs() < 1e-15, "{} vs {taylor}", ys[0].x);
    assert!((ys[0].y - 1.0).abs() < 1e-15);
    // The overfall with one RK4 step of 1000 over [−3.5, 0].
    let fall = paper_overfall::<f64>();
    let s = [-3.5, -2.0, 0.0];
    let mut y = [0.0; 3];
    usable_profile(fall.profile(&Rk4::new(1e3), &s, &mut y).map(|_| ()), &y).unwrap();
}

fn tolerance_floor<T: Real>() {
    // DormandPrince documents rtol in [4 ε, 0.1].
    let eps = T::EPSILON.to_f64();
    let wave = paper_wave::<T>();
    let chi = [T::ZERO, T::from_f64(0.25), T::from_f64(0.5)];
    let mut y = [T::ZERO; 3];
    let four = T::from_f64(4.0 * eps);
    let m = DormandPrince::new(four, T::from_f64(1e-8));
    wave.profile(&m, &chi, &mut y).unwrap();
    assert!(finite(&y));
    for rtol in [3.9 * eps, 2.0 * eps, eps, 0.0] {
        let m = DormandPrince::new(T::from_f64(rtol), T::from_f64(1e-8));
        assert_eq!(
            invalid_name(wave.profile(&m, &chi, &mut y)),
            "rtol",
            "rtol {rtol:e}"
        );
    }
    let below = DormandPrince::new(T::from_f64((4.0 * eps).next_down()), T::from_f64(1e-8));
    if T::from_f64((4.0 * eps).next_down()) < four {
        assert_eq!(invalid_name(wave.profile(&below, &chi, &mut y)), "rtol");
    }
    // The bounds are compared in T: the f32 nearest to 0.1 is valid, the next one above it not.
    let above = DormandPrince::new(T::from_f64(0.1f64.next_up()), T::from_f64(1e-8));
    if T::from_f64(0.1f64.next_up()) > T::from_f64(0.1) {
        assert_eq!(invalid_name(wave.profile(&above, &chi, &mut y)), "rtol");
    }
}

#[test]
fn tolerance_below_four_epsilon_is_rejected() {
    tolerance_floor::<f64>();
    tolerance_floor::<f32>();
}

fn chi_below_zero<T: Real>() {
    let c = T::from_f64;
    let wave = paper_wave::<T>();
    let m = dopri::<T>(1e-6, 1e-8);
    let mut y = [T::ZERO; 3];
    for start in [-1e-300, -5e-324, -1.4e-45, -1e-9, -1.0] {
        let chi = [c(start), c(0.5), c(1.0)];
        if chi[0] == T::ZERO {
            continue; // flushed to −0 in this scalar: the crest
        }
        assert_eq!(
            invalid_name(wave.profile(&m, &chi, &mut y)),
            "chi",
            "start {start:e}"
        );
    }
    // Negative χ after a start at the crest: the documentation asks for chi ≥ 0 and states the
    // symmetry y(−χ) = y(χ). Either the grid is rejected (naming it), or the profile is the
    // mirror image; never "no solution" (the wave exists there). Both runs meet rtol 1e-6: the
    // mirror agrees to 1e-5 of the crest.
    let mut back = [T::ZERO; 3];
    match wave.profile(&m, &[T::ZERO, c(-0.5), c(-1.0)], &mut back) {
        Err(Error::InvalidParameter { name, .. }) => {
            assert!(["chi", "xs"].contains(&name), "{name}")
        }
        Ok(_) => {
            wave.profile(&m, &[T::ZERO, c(0.5), c(1.0)], &mut y)
                .unwrap();
            for (a, b) in back.iter().zip(&y) {
                let d = (a.to_f64() - b.to_f64()).abs();
                assert!(d <= 1e-5 * wave.crest().to_f64(), "{a:?} vs {b:?}");
            }
        }
        Err(e) => panic!("negative chi: {e:?}"),
    }
}

#[test]
fn chi_grid_starting_below_zero_is_rejected() {
    chi_below_zero::<f64>();
    chi_below_zero::<f32>();
}

fn bc_y_limits<T: Real>() {
    let c = T::from_f64;
    let m = dopri::<T>(1e-6, 1e-8);
    let s: Vec<T> = (0..8).map(|i| c(-3.5 + 0.5 * i as f64)).collect();
    let fall = |k: T, y: T| Overfall::new(k, c(3.0), c(-3.5), y);
    // y = 1: the depth must be below critical, for every K.
    for k in [0.6, 1.0, 1.25, 3.0] {
        assert_eq!(invalid_name(fall(c(k), T::ONE)), "bc_y", "K {k}");
    }
    // y = 1/K for K > 1: 1 − K y must be positive. Where K·(1/K) rounds to 1 it is exactly
    // the limit; where it does not, the test decides with the same product.
    for k in [1.25, 3.0, 7.0, 1.1] {
        let (kt, inv) = (c(k), T::ONE / c(k));
        let r = fall(kt, inv);
        if T::ONE - kt * inv > T::ZERO {
            assert!(r.is_ok(), "K {k}, y = 1/K: {r:?}");
        } else {
            assert_eq!(invalid_name(r), "bc_y", "K {k}");
        }
    }
    // Just inside the limits: valid, and the profile is a profile or a reason.
    let just_below_one = T::ONE - T::EPSILON;
    for (k, y) in [(T::ONE, just_below_one), (c(0.6), just_below_one)] {
        let f = fall(k, y).unwrap();
        let mut out = vec![T::ZERO; s.len()];
        usable_profile(f.profile(&m, &s, &mut out).map(|_| ()), &out).unwrap();
        assert!((out[0] - y).to_f64().abs() <= 32.0 * T::EPSILON.to_f64() / k.to_f64());
    }
    let k3 = c(3.0);
    let mut y = T::ONE / k3;
    while !(T::ONE - k3 * y > T::ZERO) {
        y -= T::EPSILON * y;
    }
    let f = fall(k3, y).unwrap();
    let mut out = vec![T::ZERO; s.len()];
    usable_profile(f.profile(&m, &s, &mut out).map(|_| ()), &out).unwrap();
}

#[test]
fn bc_y_at_exactly_one_or_one_over_k() {
    bc_y_limits::<f64>();
    bc_y_limits::<f32>();
}

fn solitary_existence_limits<T: Real>() {
    let c = T::from_f64;
    let a = c(3.0);
    let no_wave = |r: Result<SolitaryWave<T>, Error>| {
        matches!(r, Err(Error::NoSolution(NoSolution::NoSolitaryWave { .. })))
    };
    // F0 = 1: no wave; the next number above 1 with K = 1: a wave (F0² > 1 in T).
    assert!(no_wave(SolitaryWave::new(T::ONE, T::ONE, a)));
    let f = T::ONE + T::EPSILON;
    assert_eq!(no_wave(SolitaryWave::new(f, T::ONE, a)), !(f * f > T::ONE));
    // F0² = K exactly: no wave; K just below F0²: a wave.
    let f = c(1.2);
    assert!(no_wave(SolitaryWave::new(f, f * f, a)));
    let k = f * f * (T::ONE - T::EPSILON);
    assert!(SolitaryWave::new(f, k, a).is_ok());
    // F0 > 1 but F0² < K (the paper's Figure 3 regime needs F0² > K = 1.667).
    assert!(no_wave(SolitaryWave::new(c(1.2), c(1.667), a)));
    assert!(no_wave(SolitaryWave::new(c(0.9), c(0.5), a)));
}

#[test]
fn no_solitary_wave_exactly_at_the_limits() {
    solitary_existence_limits::<f64>();
    solitary_existence_limits::<f32>();
}

#[test]
fn shoot_validates_its_settings() {
    // Shooting documents 0 < floor < 1; `shoot` takes the settings and must reject a bad floor as
    // `solve_boussinesq` does, whatever h0 (a floor of 0 never detects a collapse; NaN makes
    // every shot collapse at once).
    let p = sivakumaran::<f64>();
    let m = dopri::<f64>(1e-6, 1e-8);
    for floor in [0.0, 1.0, -0.1, f64::NAN, f64::INFINITY] {
        let settings = Shooting {
            floor,
            ..Shooting::default()
        };
        for h0 in [0.2, 0.35, 0.5] {
            let r = p.shoot(&m, &settings, h0);
            assert!(
                matches!(r, Err(Error::InvalidParameter { name: "floor", .. })),
                "floor {floor}, h0 {h0}: {r:?}"
            );
        }
    }
}

fn small_atol_from_the_crest<T: Real>(atol: f64) {
    // rtol 1e-6 (the command line's f32 default) and a small atol are both valid; the wave
    // exists. The starting-step heuristic must not propose a first step below the driver's
    // minimum (16 ε max(|x|, 1)), which ends the profile at χ = 0 with StepSizeUnderflow: the
    // slope component starts at 0, so its error scale is atol alone.
    let wave = paper_wave::<T>();
    let chi = [0.0, 0.25, 0.5].map(T::from_f64);
    let mut y = [T::ZERO; 3];
    let r = wave.profile(&dopri::<T>(1e-6, atol), &chi, &mut y);
    assert!(r.is_ok(), "{} atol {atol:e}: {r:?}", T::NAME);
    for (c, v) in chi.iter().zip(&y) {
        // Eq. (67): y = 1 + 1.25 sech²(χ) for F0 = 1.5, α = 3; rtol 1e-6 over χ ≤ 0.5: 1e-4.
        let exact = talus_kernel::exact::solitary_k1(1.5, 3.0, c.to_f64());
        assert!(
            (v.to_f64() - exact).abs() < 1e-4,
            "chi {c:?}: {v:?} vs {exact}"
        );
    }
}

#[test]
fn dormand_prince_with_a_small_atol_leaves_the_crest() {
    small_atol_from_the_crest::<f32>(1e-12);
    small_atol_from_the_crest::<f64>(1e-30);
}

#[test]
fn f32_rk4_reaches_the_end_of_its_interval() {
    // RK4 divides [0, 1] into ceil(1/step) equal steps; in f32 the sum of the steps falls short of
    // the end by a few units in the last place, and the remaining sliver (≈ 1.8e-6) is below the
    // driver's minimum step (16 ε ≈ 1.9e-6), so the profile "ends" at χ = 0.999998. A fixed-step
    // method must land on the end of its interval.
    let wave = paper_wave::<f32>();
    let mut y = [0.0f32; 2];
    for step in [1.001e-4f32, 1.046e-4] {
        let r = wave.profile(&Rk4::new(step), &[0.0, 1.0], &mut y);
        assert!(r.is_ok(), "step {step}: {r:?}");
        // Eq. (67) at χ = 1; RK4 with h ≈ 1e-4 in f32 is limited by round-off: 1e-4.
        let exact = talus_kernel::exact::solitary_k1(1.5, 3.0, 1.0);
        assert!((y[1] as f64 - exact).abs() < 1e-4, "{} vs {exact}", y[1]);
    }
}

#[test]
fn boussinesq_with_valid_tolerances_never_reports_an_input_error() {
    // atol 1e-30 is valid. With it every shot stops at once (StepSizeUnderflow, see
    // `dormand_prince_with_a_small_atol_leaves_the_crest`) and counts as Low, and the bracket
    // grows by 1.25 a shot until h0 leaves (0, 1e6] m: the call then fails with
    // InvalidParameter { name: "h0" } (the command line says "invalid --h0", a flag that does not
    // exist). A valid call must give the solution, which does not depend on atol beyond the
    // tolerance: compare with rtol 1e-8, atol 1e-10 (agreement to 1e-6 m).
    let p = sivakumaran::<f64>();
    let xs: Vec<f64> = (0..5).map(|i| -1.0852 + 0.5 * i as f64).collect();
    let mut out = vec![HumpPoint::<f64>::default(); xs.len()];
    let reference = p
        .solve_boussinesq(
            &dopri::<f64>(1e-8, 1e-10),
            &Shooting::default(),
            &xs,
            &mut out,
        )
        .unwrap();
    let r = p.solve_boussinesq(
        &dopri::<f64>(1e-8, 1e-30),
        &Shooting::default(),
        &xs,
        &mut out,
    );
    match r {
        Ok(sol) => assert!(
            (sol.upstream_depth - reference.upstream_depth).abs() < 1e-6,
            "{} vs {}",
            sol.upstream_depth,
            reference.upstream_depth
        ),
        Err(e) => panic!("valid settings gave {e:?}"),
    }
}

fn first_step_with_a_small_atol<T: Real>(atol: f64) {
    // The oscillator y1' = y2, y2' = −y1 from (1, 0): the second component starts at 0, so its
    // error scale in Hairer's starting-step heuristic is atol alone, and the heuristic proposes
    // h ≈ 100 × 0.01 atol/rtol, far below the driver's minimum step 16 ε max(|x|, 1): the run
    // stops at x = 0 with StepSizeUnderflow. Valid tolerances must integrate a smooth system;
    // the result is (cos x, −sin x) to ≈ rtol (1e-6 over one radian: 1e-4 allowed).
    struct Oscillator;
    impl<T: Real> OdeSystem<T, 2> for Oscillator {
        type Event = ();
        fn rhs(&self, _x: T, y: &State<T, 2>) -> Option<State<T, 2>> {
            Some(State::<T, 2>::new(y.y, -y.x))
        }
    }
    let mut ys = [State::<T, 2>::from_element(T::ZERO); 1];
    let run = integrate(
        &dopri::<T>(1e-6, atol),
        &Oscillator,
        T::ZERO,
        State::<T, 2>::new(T::ONE, T::ZERO),
        T::ONE,
        &[T::ONE],
        &mut ys,
    )
    .unwrap();
    assert!(run.reached(), "{} atol {atol:e}: {run:?}", T::NAME);
    assert!((ys[0].x.to_f64() - 1f64.cos()).abs() < 1e-4, "{:?}", ys[0]);
    assert!((ys[0].y.to_f64() + 1f64.sin()).abs() < 1e-4, "{:?}", ys[0]);
}

#[test]
fn dormand_prince_first_step_is_not_below_the_minimum_step() {
    first_step_with_a_small_atol::<f64>(1e-30);
    first_step_with_a_small_atol::<f32>(1e-12);
}

/// The case that found the blind spot of local error control (see
/// `solitary_accuracy_case`): one step 3.7 times too long is accepted at χ ≈ 0.24 because the
/// embedded estimate happens to vanish there. The error stays inside the stated bound, and a
/// neighbouring atol, which rejects that step, is 1000 times more accurate.
#[test]
fn solitary_wave_dense_output_after_a_blind_step() {
    let (f, k, a) = (2.1125786729725173, 1.3295831278899992, 4.499710514497667);
    let w = SolitaryWave::new(f, k, a).unwrap();
    let chi: Vec<f64> = (0..8).map(|i| 2.0 * f64::from(i) / 7.0).collect();
    let rtol = 2.427036492518012e-13;
    let crest = f * f / k;
    let error = |atol: f64| {
        let mut y = vec![0.0; chi.len()];
        let m = DormandPrince {
            rtol,
            atol,
            h_max: f64::MAX,
            h_init: None,
            max_steps: 200_000,
        };
        w.profile(&m, &chi, &mut y).unwrap();
        chi.iter()
            .zip(&y)
            .map(|(c, v)| (v - talus_kernel::exact::solitary(f, k, a, *c)).abs())
            .fold(0.0, f64::max)
            / (rtol * crest)
    };
    let (blind, normal) = (error(6.449375128217802e-14), error(6.4e-14));
    assert!(blind > 100.0 && blind < 1e4, "blind step: {blind} rtol");
    assert!(normal < 10.0, "normal steps: {normal} rtol");
}
