//! What the topics of `talus report` share: the scalars of a sweep and the spelling of scalars
//! and methods in tables, a value as a scalar represents it, a median, a time in engineering
//! units, and the converged f64 hump reference against which the ODE sweep ([`super::ode`]),
//! the scalar backends ([`super::scalar`]) and the stability matrix ([`super::stability`])
//! measure the hump.

use crate::steady::numerics::{AnyMethod, MethodKind, ScalarKind};
use crate::steady::{self, HumpInputs, HumpModel, HumpRun};
use std::sync::OnceLock;
use talus_kernel::ode::DormandPrince;
use talus_kernel::scalar::Fx32;
use talus_kernel::{Error, Real};

/// Relative tolerance of the converged f64 hump reference (absolute tolerance rtol/100).
pub const HUMP_REFERENCE_RTOL: f64 = 1e-14;

/// `value` as the scalar `scalar` represents it, back in f64.
pub fn represent(scalar: ScalarKind, value: f64) -> f64 {
    match scalar {
        ScalarKind::F64 => value,
        ScalarKind::F32 | ScalarKind::Micromath => value as f32 as f64,
        ScalarKind::Fixed => Fx32::from_f64(value).to_f64(),
    }
}

/// The spelling of a scalar in tables.
pub fn scalar_name(scalar: ScalarKind) -> &'static str {
    match scalar {
        ScalarKind::F64 => "f64",
        ScalarKind::F32 => "f32",
        ScalarKind::Fixed => "i32f32",
        ScalarKind::Micromath => "f32-micromath",
    }
}

/// The scalars of the sweep, in report order.
pub const SCALARS: [ScalarKind; 4] = [
    ScalarKind::F64,
    ScalarKind::F32,
    ScalarKind::Fixed,
    ScalarKind::Micromath,
];

/// The spelling of a method in tables.
pub fn method_name(method: MethodKind) -> &'static str {
    match method {
        MethodKind::Rk4 => "rk4",
        MethodKind::Dopri => "dopri",
    }
}

/// The converged f64 solution of the hump as one scalar represents it.
#[derive(Debug, Clone)]
pub struct HumpReference {
    /// Dormand-Prince relative tolerance it was computed with (atol = rtol/100).
    pub rtol: f64,
    /// The inputs, rounded to the scalar the runs it serves compute in.
    pub inputs: HumpInputs,
    /// The solution, in f64.
    pub run: HumpRun,
}

/// The hump inputs of the sweep as `scalar` represents them: the Sivakumaran case with q, a, σ,
/// K, α, g and the domain ends x = ∓10 h_c rounded to the scalar (an f32 run computes with these
/// numbers).
pub fn hump_inputs(scalar: ScalarKind) -> HumpInputs {
    let base = HumpInputs::default();
    let hc = base.critical_depth();
    let r = |v: f64| represent(scalar, v);
    HumpInputs {
        q: r(base.q),
        amplitude: r(base.amplitude),
        sigma: r(base.sigma),
        k: r(base.k),
        alpha: r(base.alpha),
        g: r(base.g),
        x_start: Some(r(base.x_start.unwrap_or(-10.0 * hc))),
        x_end: Some(r(base.x_end.unwrap_or(10.0 * hc))),
        points: base.points,
    }
}

/// The hump solved in f64 by Dormand-Prince at `rtol` (atol = rtol/100) for the inputs as
/// `scalar` represents them. Not cached; see [`hump_reference`].
pub fn hump_reference_at(scalar: ScalarKind, rtol: f64) -> Result<HumpReference, Error> {
    let inputs = hump_inputs(scalar);
    let method = AnyMethod::Dopri(DormandPrince::new(rtol, rtol / 100.0));
    let run = steady::hump::<f64>(&inputs, HumpModel::Boussinesq, &method)?;
    Ok(HumpReference { rtol, inputs, run })
}

/// The reference of the hump runs in `scalar`: [`hump_reference_at`] with
/// [`HUMP_REFERENCE_RTOL`], computed once per process.
pub fn hump_reference(scalar: ScalarKind) -> Result<&'static HumpReference, Error> {
    static F64: OnceLock<Result<HumpReference, Error>> = OnceLock::new();
    static F32: OnceLock<Result<HumpReference, Error>> = OnceLock::new();
    static FIXED: OnceLock<Result<HumpReference, Error>> = OnceLock::new();
    static MICRO: OnceLock<Result<HumpReference, Error>> = OnceLock::new();
    let cell = match scalar {
        ScalarKind::F64 => &F64,
        ScalarKind::F32 => &F32,
        ScalarKind::Fixed => &FIXED,
        ScalarKind::Micromath => &MICRO,
    };
    cell.get_or_init(|| hump_reference_at(scalar, HUMP_REFERENCE_RTOL))
        .as_ref()
        .map_err(|e| *e)
}

/// The median of `v` (sorted in place); NaN for none.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// A time in engineering units with three significant digits: `12.3 µs`, `1.23 ms`.
pub fn format_time(seconds: f64) -> String {
    let (v, unit) = if seconds < 1e-6 {
        (seconds * 1e9, "ns")
    } else if seconds < 1e-3 {
        (seconds * 1e6, "µs")
    } else if seconds < 1.0 {
        (seconds * 1e3, "ms")
    } else {
        (seconds, "s")
    };
    let digits = if v >= 100.0 {
        0
    } else if v >= 10.0 {
        1
    } else {
        2
    };
    format!("{v:.digits$} {unit}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_are_medians() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(format_time(1.234e-5), "12.3 µs");
        assert_eq!(format_time(0.5), "500 ms");
    }
}
