//! The fixed-point scalar (`Fx32` = I32F32, and I16F16 for comparison) and the micromath-backed
//! f32 (`Mf32`) against independent truths: the closed forms (66), (67), (72), a converged f64
//! hump, Ritter's dam break, and libm's f64 functions.
//!
//! # The bounds
//!
//! ε = 2⁻³² = 2.3e-10 is the resolution of I32F32; + and − are exact, × and ÷ and √ round to
//! nearest (0.5 ε). One RK4 step of the translation waves ends with y₁ = y + (Σ h)/6: two
//! roundings, ≤ ε; the stage values enter Σ multiplied by h ≤ 0.05 and add well below ε. So
//! every step adds at most ε_step = 1.5 ε (a margin of 0.5 ε) to the state v, and the output
//! (Hermite interpolation, y = 1 + gap/K) adds at most 4 ε.
//!
//! * Solitary wave: v′ = (r/2)(e − v(v + 2b̃)) has ∂v′/∂v = −r s ≤ 0 (s = v + b̃ ≥ 0): errors
//!   do not grow, so after N steps |δv| ≤ N ε_step, and |δy| = |∂y/∂v| |δv| ≤ (2 b̃/K) N ε_step.
//! * Overfall: ∂v′/∂v = +r s > 0, errors grow: an error made at ς_k is amplified by
//!   G_k = exp(∫_{ς_k}^{ς} r s dς′) by ς. With s from the closed form (72),
//!   |δy(ς)| ≤ (2 s/K) ε_step Σ_k G_k + 4 ε.
//! * Hump h0: upstream of the crest the flow is a centre (perturbations neither grow nor decay),
//!   so the N_up steps to the crest move the state by at most N_up ε_step · c with c the largest
//!   of |M|, |h|, |h_x| scales (1 here), and the separatrix's h0 by the same order; the bisection
//!   adds one ε. Bound: N_up ε_step + ε relative to h0 (h0 ≈ 0.34, so this is conservative by 3).
//! * Hump validity: a deviation δ from the separatrix grows like e^(k x) downstream, k ≤ 40/m, so
//!   a profile valid while δ < tol is valid ln(δ₃₂/δ_fx)/k further with a smaller starting δ: from
//!   f32's δ ≈ ulp₃₂(h0) = 3e-8 to I32F32's ε = 2.3e-10 that is ln(130)/40 = 0.12 m. Asserted:
//!   at least half of it beyond the f32 profile's end.
//!
//! The bounds of the translation waves add to the f64 run's own error against the closed form
//! (the truncation error of RK4, the same steps in both scalars).

#![allow(clippy::unwrap_used)]

use talus_host::steady::numerics::AnyMethod;
use talus_host::steady::{self, HumpInputs, HumpModel};
use talus_kernel::Real;
use talus_kernel::exact;
use talus_kernel::fv::{
    Bc, Boundaries, Cell, Frictionless, Grid, Hllc, Hydrostatic, Model, Muscl, Physics, Scheme,
    VanLeer, Water, unobserved,
};
use talus_kernel::ode::{OdeSystem, Rk4, State, Stop, integrate};
use talus_kernel::scalar::{Fx16, Fx32, Mf32};
use talus_kernel::steady::SolitaryWave;
use talus_kernel::{Error, NoSolution};

const EPS: f64 = 2.3283064365386963e-10; // 2^-32
const EPS_STEP: f64 = 1.5 * EPS;

/// The largest relative error of a profile against `truth`, and the profile's abscissae.
fn errors(x: &[f64], y: &[f64], truth: impl Fn(f64) -> f64) -> Vec<f64> {
    x.iter()
        .zip(y)
        .map(|(&x, &y)| ((y - truth(x)) / truth(x)).abs())
        .collect()
}

fn solitary_profile<T: Real>(k: f64, h: f64) -> steady::Profile {
    steady::solitary::<T, _>(1.5, k, 3.0, 4.0, 201, &Rk4::new(T::from_f64(h))).unwrap()
}

#[test]
fn solitary_waves_in_i32f32_within_the_rounding_bound() {
    for k in [5.0 / 3.0, 1.0] {
        for h in [0.05, 0.01, 0.002] {
            let p64 = solitary_profile::<f64>(k, h);
            let pfx = solitary_profile::<Fx32>(k, h);
            let truth = |x: f64| exact::solitary(1.5, k, 3.0, x);
            let e64 = errors(&p64.x, &p64.y, truth);
            let efx = errors(&pfx.x, &pfx.y, truth);
            let n = (4.0 / h).ceil();
            let b = (2.25 - k).sqrt();
            let bound = (2.0 * b / k) * n * EPS_STEP + 4.0 * EPS;
            let worst = efx.iter().zip(&e64).map(|(f, d)| f - d).fold(0.0, f64::max);
            let max_fx = efx.iter().cloned().fold(0.0, f64::max);
            println!(
                "solitary K = {k:.3}, h = {h}: I32F32 error {max_fx:.2e}, beyond f64 {worst:.2e}, bound {bound:.2e}"
            );
            assert!(worst <= bound, "K {k} h {h}: {worst:e} > {bound:e}");
        }
    }
}

#[test]
fn the_overfall_in_i32f32_within_its_conditioning_bound() {
    let (k, alpha, s0, y0) = (0.75, 3.0, -3.5, 0.998);
    let r = (3.0 / (3.0 * k / alpha)).sqrt();
    let s_of = |y: f64| (1.0 - k * y).sqrt();
    let truth = |x: f64| exact::overfall(k, alpha, s0, y0, x).unwrap();
    for h in [0.05, 0.01, 0.002] {
        let run = |m: &Rk4<f64>| steady::overfall::<f64, _>(k, alpha, s0, y0, 0.0, 201, m);
        let p64 = run(&Rk4::new(h)).unwrap();
        let pfx =
            steady::overfall::<Fx32, _>(k, alpha, s0, y0, 0.0, 201, &Rk4::new(Fx32::from_f64(h)))
                .unwrap();
        // G_k from the closed form on a fine grid: ∫ r s dς by the trapezoidal rule.
        let n = (3.5 / h).ceil() as usize;
        let hs = 3.5 / n as f64;
        let mut worst_ratio = 0.0_f64;
        let (e64, efx) = (errors(&p64.x, &p64.y, truth), errors(&pfx.x, &pfx.y, truth));
        for (j, &xj) in pfx.x.iter().enumerate() {
            let steps = ((xj - s0) / hs).round() as usize;
            let mut sum_g = 0.0;
            let mut integral = 0.0; // from ς_j back to ς_k
            for kk in (0..steps).rev() {
                let (a, b) = (s0 + kk as f64 * hs, s0 + (kk + 1) as f64 * hs);
                integral += 0.5 * r * (s_of(truth(a)) + s_of(truth(b))) * hs;
                sum_g += integral.exp();
            }
            let yj = truth(xj);
            let bound = ((2.0 * s_of(yj) / k) * EPS_STEP * sum_g + 4.0 * EPS) / yj;
            worst_ratio = worst_ratio.max((efx[j] - e64[j]) / bound);
        }
        let max_fx = efx.iter().cloned().fold(0.0, f64::max);
        println!(
            "overfall h = {h}: I32F32 error {max_fx:.2e}; largest (error beyond f64) / bound {worst_ratio:.3}"
        );
        assert!(worst_ratio <= 1.0, "h {h}: {worst_ratio}");
    }
}

#[test]
fn the_hump_in_i32f32_against_the_f64_solution() {
    let method = |h: f64| AnyMethod::Rk4(Rk4::new(h));
    let run64 =
        steady::hump::<f64>(&HumpInputs::default(), HumpModel::Boussinesq, &method(1e-3)).unwrap();
    let runfx = steady::hump::<Fx32>(
        &HumpInputs::default(),
        HumpModel::Boussinesq,
        &AnyMethod::Rk4(Rk4::new(Fx32::from_f64(1e-3))),
    )
    .unwrap();
    let run32 = steady::hump::<f32>(
        &HumpInputs::default(),
        HumpModel::Boussinesq,
        &AnyMethod::Rk4(Rk4::new(1e-3_f32)),
    )
    .unwrap();
    let (h64, hfx) = (run64.summary.upstream_depth, runfx.summary.upstream_depth);
    let n_up = (-run64.summary.x_start / 1e-3).ceil();
    let bound = n_up * EPS_STEP + EPS;
    let rel = ((hfx - h64) / h64).abs();
    println!(
        "hump h0: f64 {h64:.12} m, I32F32 {hfx:.12} m, relative {rel:.2e} (bound {bound:.2e}); \
         valid to x = {:.3} m (f32 {:.3} m, f64 {:.3} m)",
        runfx.summary.x_valid, run32.summary.x_valid, run64.summary.x_valid
    );
    assert!(rel <= bound, "{rel:e} > {bound:e}");
    let gain = (3e-8 / EPS).ln() / 40.0;
    assert!(
        runfx.summary.x_valid >= run32.summary.x_valid + 0.5 * gain,
        "{} vs {}",
        runfx.summary.x_valid,
        run32.summary.x_valid
    );
    // The fixed-point profile against the f64 one up to the crest, within the same bound in h.
    let worst = runfx
        .points
        .iter()
        .zip(&run64.points)
        .filter(|(p, _)| p.x <= 0.0)
        .map(|(p, q)| ((p.h - q.h - q.hx * (p.x - q.x)) / q.h).abs())
        .fold(0.0, f64::max);
    println!("hump profile to the crest: largest relative difference {worst:.2e}");
    assert!(worst <= bound, "{worst:e}");
}

/// A Ritter dam break of `h0` on 200 cells of 0.1 m to t = (1 m/h0)^½ s in `T`: the L1 error in
/// units of h0 Δx, or the error of the step.
fn dam_break<T: Real>(h0: f64, h_dry: f64) -> Result<f64, Error> {
    const NX: usize = 200;
    let dx = T::from_f64(0.1);
    let mut g = Box::new(Grid::<T, NX, 1>::new(dx, dx, [[T::ZERO; NX]; 1])?);
    for i in 0..NX / 2 {
        g.set(i, 0, Cell::at_rest(T::from_f64(h0)))?;
    }
    let before = g.cells()[0];
    let phys = Physics::new(T::from_f64(9.81), Water, Frictionless, T::from_f64(h_dry))?;
    let scheme = Scheme::new(Hllc, Muscl(VanLeer), T::from_f64(0.45))?;
    let model = Model::of(scheme, phys, Hydrostatic, Boundaries::all(Bc::Wall));
    let t_end = T::from_f64((1.0 / h0).sqrt());
    let t = match model.advance_to(&mut *g, t_end, 10_000, unobserved) {
        Ok(a) => a.t.to_f64(),
        Err(e) => {
            // The failed step is undone: the grid holds the last finite state.
            if g.time() == T::ZERO {
                assert!(g.cells()[0] == before, "the failed step was not undone");
            }
            assert!(g.cells()[0].iter().all(|c| c.is_finite()));
            return Err(e);
        }
    };
    let dx = dx.to_f64();
    Ok(g.cells()[0]
        .iter()
        .enumerate()
        .map(|(i, c)| {
            (c.h.to_f64() - talus_kernel::exact::ritter(9.81, h0, (i as f64 + 0.5) * dx - 10.0, t))
                .abs()
                * dx
        })
        .sum::<f64>()
        / (h0 * dx))
}

#[test]
fn the_two_d_step_in_i32f32_holds_100_m_and_reports_overflow_beyond() {
    // 100 m: g h²/2 = 4.9e4, h u² ≤ 100 (2 c0)² = 3.9e6, far inside ±2.1e9. Same L1 error as
    // f64 to within the rounding of 192 steps × 200 cells (h0 Δx units).
    let l64 = dam_break::<f64>(100.0, 1e-9).unwrap();
    let lfx = dam_break::<Fx32>(100.0, 1e-9).unwrap();
    println!("Ritter 100 m: L1 f64 {l64:.6}, I32F32 {lfx:.6} (h0 Δx)");
    assert!(lfx <= 0.5 && (lfx - l64).abs() < 1e-4, "{lfx} {l64}");
    // 10 km: at the dam u = c0 = 313 m/s and h u² = 4/9 h0 · c0² ≈ 4.4e8 at first, 4e9 at the
    // wave front: beyond I32F32. The step must fail with a non-finite state, never wrap.
    let r = dam_break::<Fx32>(1e4, 1e-9);
    println!("Ritter 10 km in I32F32: {r:?}");
    assert!(
        matches!(r, Err(Error::NoSolution(NoSolution::NonFinite { .. }))),
        "{r:?}"
    );
    // I16F16: g h²/2 = 4.9e4 at 100 m is beyond its 32768 already; 1 m works.
    let r = dam_break::<Fx16>(100.0, 1e-4);
    assert!(
        matches!(r, Err(Error::NoSolution(NoSolution::NonFinite { .. }))),
        "{r:?}"
    );
    let l16 = dam_break::<Fx16>(1.0, 1e-4).unwrap();
    println!("Ritter 1 m in I16F16: L1 {l16:.4} h0 Δx; 100 m: overflow reported");
    assert!(l16 <= 0.5, "{l16}");
}

/// y′ = y², y(0) = 1: y = 1/(1 − x), which passes the I32F32 range 2.1e9 at 1 − x = 4.7e-10.
struct Blowup;
impl<T: Real> OdeSystem<T, 1> for Blowup {
    type Event = ();
    fn rhs(&self, _x: T, y: &State<T, 1>) -> Option<State<T, 1>> {
        Some(State::<T, 1>::new(y.x * y.x))
    }
}

#[test]
fn an_overflowing_integration_stops_with_the_last_finite_state() {
    let xs = [Fx32::from_f64(0.5), Fx32::from_f64(2.0)];
    let mut ys = [State::<Fx32, 1>::new(Fx32::ZERO); 2];
    let run = integrate(
        &Rk4::new(Fx32::from_f64(1e-3)),
        &Blowup,
        Fx32::ZERO,
        State::<Fx32, 1>::new(Fx32::ONE),
        Fx32::from_f64(2.0),
        &xs,
        &mut ys,
    )
    .unwrap();
    println!(
        "y' = y² in I32F32: stopped {:?} at x = {}, y = {}",
        run.stop,
        run.x.to_f64(),
        run.y.x.to_f64()
    );
    assert_eq!(run.stop, Stop::Singular);
    // The last state is finite, positive and large (a wrapped number would be negative or
    // small); only the output before the blow-up is written, and it is right: y(0.5) = 2.
    // (The stop comes at y ≈ 2e3, not 2e9: a stage beyond the last step's y squares it.)
    assert!(run.y.x.is_finite() && run.y.x.to_f64() > 100.0);
    assert!(run.x.to_f64() < 1.0);
    assert_eq!(run.written, 1);
    // 500 steps of at most ε_step each, amplified by (y(0.5)/y(x))² ≤ 4 (∂f/∂y = 2y).
    let bound = 500.0 * EPS_STEP * 4.0;
    println!("y(0.5) = {} (exact 2, bound {bound:.1e})", ys[0].x.to_f64());
    assert!((ys[0].x.to_f64() - 2.0).abs() <= bound);
    // The same through the kernel's solitary wave: a crest beyond the range is an input error
    // naming the parameter, in f64 it is a valid wave.
    let e = SolitaryWave::<Fx32>::new(
        Fx32::from_f64(1000.0),
        Fx32::from_f64(1e-4),
        Fx32::from_f64(3.0),
    );
    assert!(
        matches!(e, Err(Error::InvalidParameter { name: "froude", .. })),
        "{e:?}"
    );
    assert!(SolitaryWave::<f64>::new(1000.0, 1e-4, 3.0).is_ok());
}

/// Largest relative error of f (for |f| ≥ 1e-3) and absolute error over `xs`, against f64.
fn fn_error<T: Real>(xs: &[f64], f: impl Fn(T) -> T, exact: impl Fn(f64) -> f64) -> (f64, f64) {
    let (mut rel, mut abs) = (0.0_f64, 0.0_f64);
    for &x in xs {
        let xt = T::from_f64(x);
        let e = exact(xt.to_f64());
        let d = (f(xt).to_f64() - e).abs();
        abs = abs.max(d);
        if e.abs() >= 1e-3 {
            rel = rel.max(d / e.abs());
        }
    }
    (rel, abs)
}

#[test]
fn functions_of_each_backend_over_the_kernels_ranges() {
    let sqrt_x: Vec<f64> = (0..=4000)
        .map(|i| 10f64.powf(-6.0 + 12.0 * i as f64 / 4000.0))
        .collect();
    let exp_x: Vec<f64> = (0..=4000)
        .map(|i| -30.0 + 30.0 * i as f64 / 4000.0)
        .collect();
    let cos_x: Vec<f64> = (0..=4000)
        .map(|i| std::f64::consts::FRAC_PI_2 * i as f64 / 4000.0)
        .collect();
    // I32F32: correctly rounded to within one unit (ε = 2.3e-10) in absolute terms.
    let (_, a) = fn_error::<Fx32>(&sqrt_x, |x| x.sqrt(), f64::sqrt);
    assert!(a <= 0.5 * EPS * 1.0001, "sqrt {a:e}");
    let (_, a) = fn_error::<Fx32>(&exp_x, |x| x.exp(), f64::exp);
    assert!(a <= EPS, "exp {a:e}");
    let (_, a) = fn_error::<Fx32>(&cos_x, |x| x.cos(), f64::cos);
    assert!(a <= EPS, "cos {a:e}");
    // exp at the top of the range: e^21 = 1.3e9 within 1e-9 relative; e^22 overflows.
    let e21 = Fx32::from_f64(21.0).exp().to_f64();
    assert!((e21 / 21f64.exp() - 1.0).abs() < 1e-9, "{e21}");
    assert!(!Fx32::from_f64(22.0).exp().is_finite());
    // libm f32: within 1 ulp (1.2e-7 relative).
    for (r, name) in [
        (fn_error::<f32>(&sqrt_x, |x| x.sqrt(), f64::sqrt).0, "sqrt"),
        (fn_error::<f32>(&exp_x, |x| x.exp(), f64::exp).0, "exp"),
        (fn_error::<f32>(&cos_x, |x| x.cos(), f64::cos).0, "cos"),
    ] {
        assert!(r <= f32::EPSILON as f64, "libm {name}: {r:e}");
    }
    // micromath: the errors that reject it (sqrt 6 %, exp 2.4e-3, cos 1.3e-2 relative); if a
    // release of it became accurate, this fails and the verdict has to be measured again.
    let (rs, _) = fn_error::<Mf32>(&sqrt_x, |x| x.sqrt(), f64::sqrt);
    let (re, _) = fn_error::<Mf32>(&exp_x, |x| x.exp(), f64::exp);
    let (rc, _) = fn_error::<Mf32>(&cos_x, |x| x.cos(), f64::cos);
    println!("micromath relative errors: sqrt {rs:.2e}, exp {re:.2e}, cos {rc:.2e}");
    assert!(rs > 0.01 && re > 1e-3 && rc > 1e-3, "{rs} {re} {rc}");
}

#[test]
fn micromath_is_rejected_for_the_solitary_wave() {
    // The wave's set-up takes sqrt of r² and of b² = F0² − K: micromath's 6 % there distorts the
    // whole profile, independently of the step; libm f32 at the same step is at its rounding.
    for k in [5.0 / 3.0, 1.0] {
        let truth = |x: f64| exact::solitary(1.5, k, 3.0, x);
        let worst = |p: steady::Profile| errors(&p.x, &p.y, truth).into_iter().fold(0.0, f64::max);
        let e32 = worst(solitary_profile::<f32>(k, 0.01));
        let emm = worst(solitary_profile::<Mf32>(k, 0.01));
        println!("solitary K = {k:.3}: libm f32 {e32:.2e}, micromath {emm:.2e}");
        assert!(e32 < 1e-6, "{e32}");
        assert!(emm > 1e-3, "{emm}");
    }
}
