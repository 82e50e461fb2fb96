//! Shared helpers for the comparison tests in `tests/tests/`.
//!
//! The tests compare the kernel (`talus_kernel`) and the host (`talus_host`) with truths that do
//! not come from them: closed forms ([`talus_kernel::exact`]), laboratory data, convergence
//! orders, conservation laws and an independent ODE library. These helpers hold the bookkeeping
//! those comparisons share: error norms, a log-log slope fit, a bisection root finder and the
//! spacing of floating-point numbers. None of them contains any physics.

pub mod fv;
use talus_kernel::Real;

/// Largest `|ys[i] − truth(xs[i])|` over a profile (`xs`, `ys`).
///
/// Returns `f64::INFINITY` if the lengths differ or any computed value is not finite, so that a
/// broken profile can never pass a bound.
pub fn max_abs_error(xs: &[f64], ys: &[f64], truth: impl Fn(f64) -> f64) -> f64 {
    max_abs_error_opt(xs, ys, |x| Some(truth(x)))
}

/// Like [`max_abs_error`] for a closed form that may have no value at some abscissae (`None`):
/// a computed point where the truth has no value counts as an infinite error.
pub fn max_abs_error_opt(xs: &[f64], ys: &[f64], truth: impl Fn(f64) -> Option<f64>) -> f64 {
    if xs.len() != ys.len() || xs.is_empty() {
        return f64::INFINITY;
    }
    xs.iter()
        .zip(ys)
        .map(|(&x, &y)| match truth(x) {
            Some(t) if y.is_finite() => (y - t).abs(),
            _ => f64::INFINITY,
        })
        .fold(0.0, f64::max)
}

/// Least-squares slope of log(e) against log(h): the measured order of a method whose error
/// behaves like C hᵖ. Returns NaN for fewer than two points or non-positive values.
pub fn loglog_slope(h: &[f64], e: &[f64]) -> f64 {
    if h.len() != e.len() || h.len() < 2 || h.iter().chain(e).any(|&v| !(v > 0.0)) {
        return f64::NAN;
    }
    let n = h.len() as f64;
    let lx: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = e.iter().map(|v| v.ln()).collect();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The step a fixed-step method really takes when it divides `span` evenly into steps of at
/// most `step` (as the kernel's RK4 does): span / ⌈span/step⌉.
pub fn even_step(span: f64, step: f64) -> f64 {
    let n = (span.abs() / step * (1.0 - 1e-12)).ceil().max(1.0);
    span.abs() / n
}

/// The point between `a` and `b` where the predicate `side` changes value (`side(a) != side(b)`),
/// by bisection down to neighbouring numbers (at most 200 halvings). A predicate rather than a
/// function value, so that a function undefined past its root (a closed form returning `None`)
/// can count that region as the far side.
pub fn bisect(mut a: f64, mut b: f64, side: impl Fn(f64) -> bool) -> f64 {
    let sa = side(a);
    for _ in 0..200 {
        let m = a + (b - a) / 2.0;
        if m == a || m == b {
            break;
        }
        if side(m) == sa {
            a = m;
        } else {
            b = m;
        }
    }
    a + (b - a) / 2.0
}

/// The spacing of `f64` numbers at `x` (one unit in the last place): the distance from |x| to the
/// next larger number.
pub fn ulp(x: f64) -> f64 {
    let a = x.abs();
    f64::from_bits(a.to_bits() + 1) - a
}

/// The spacing of `f32` numbers at `x`, as an `f64`.
pub fn ulp_f32(x: f32) -> f64 {
    let a = x.abs();
    (f32::from_bits(a.to_bits() + 1) - a) as f64
}

/// Values of any kernel scalar as `f64` (exact: every f32 is an f64).
pub fn to_f64<T: Real>(v: &[T]) -> Vec<f64> {
    v.iter().map(|x| x.to_f64()).collect()
}

/// Froude number squared, F² = q²/(g h³), of a flow of discharge `q` (m²/s) at depth `h` (m).
pub fn froude2(q: f64, g: f64, h: f64) -> f64 {
    q * q / (g * h * h * h)
}

/// Degrees to radians.
pub fn deg(d: f64) -> f64 {
    d.to_radians()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_an_exact_power_law() {
        let h = [0.04, 0.02, 0.01, 0.005];
        let e: Vec<f64> = h.iter().map(|v| 3.0 * v * v * v * v).collect();
        assert!((loglog_slope(&h, &e) - 4.0).abs() < 1e-12);
        assert!(loglog_slope(&h[..1], &e[..1]).is_nan());
    }

    #[test]
    fn bisection_and_errors() {
        let r = bisect(0.0, 2.0, |x| x * x - 2.0 > 0.0);
        assert!((r - 2f64.sqrt()).abs() <= 2.0 * ulp(2f64.sqrt()));
        assert_eq!(ulp(1.0), f64::EPSILON);
        assert_eq!(ulp_f32(1.0), f32::EPSILON as f64);
        let xs = [0.0, 1.0];
        assert_eq!(max_abs_error(&xs, &[0.5, 1.0], |x| x), 0.5);
        assert_eq!(max_abs_error(&xs, &[f64::NAN, 1.0], |x| x), f64::INFINITY);
        assert_eq!(max_abs_error_opt(&xs, &[0.0, 1.0], |_| None), f64::INFINITY);
        assert_eq!(even_step(4.0, 0.04), 0.04);
    }
}
