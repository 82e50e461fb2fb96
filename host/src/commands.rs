//! The steady commands: `talus solitary`, `talus overfall`, `talus hump`.
//!
//! Each validates its inputs through the kernel's validated types, computes the whole result,
//! renders it in memory and only then writes it (see [`crate::io::output`]).

use crate::cli::{HumpArgs, OverfallArgs, SolitaryArgs};
use crate::failure::Failure;
use crate::io::output::{Table, emit, write_all_atomic, write_atomic};
use crate::steady::numerics::{Numerics, ScalarKind};
use crate::steady::{self, HumpInputs, HumpRun, Profile};

/// Default RK4 step of the dimensionless problems (χ or ς).
pub const DIMENSIONLESS_STEP: f64 = 1e-3;
/// Default RK4 step of the hump (m).
pub const HUMP_STEP: f64 = 1e-4;

fn profile_csv(header: [&str; 2], p: &Profile, f32_values: bool) -> Vec<u8> {
    let mut t = Table::new(&header, f32_values);
    for (x, y) in p.x.iter().zip(&p.y) {
        t.row(&[*x, *y]);
    }
    t.into_bytes()
}

fn is_f32(n: &Numerics) -> bool {
    n.scalar == ScalarKind::F32
}

/// Runs `$body` with `$m` bound to the method of `$n` in the scalar `$n.scalar` selects (the
/// kernel's functions infer the scalar from the method).
macro_rules! per_scalar {
    ($n:expr, $step:expr, |$m:ident| $body:expr) => {
        match $n.scalar {
            ScalarKind::F64 => {
                let $m = &$n.method::<f64>($step)?;
                $body
            }
            ScalarKind::F32 => {
                let $m = &$n.method::<f32>($step)?;
                $body
            }
            ScalarKind::Fixed => {
                let $m = &$n.method::<talus_kernel::scalar::Fx32>($step)?;
                $body
            }
            ScalarKind::Micromath => {
                let $m = &$n.method::<talus_kernel::scalar::Mf32>($step)?;
                $body
            }
        }
    };
}

/// `talus solitary`.
pub fn solitary(a: &SolitaryArgs) -> Result<(), Failure> {
    let n = &a.numerics;
    let p = per_scalar!(n, DIMENSIONLESS_STEP, |m| steady::solitary(
        a.froude, a.k, a.alpha, a.chi_max, a.points, m
    ))?;
    emit(a.out.as_deref(), &profile_csv(["chi", "y"], &p, is_f32(n)))
}

/// `talus overfall`.
pub fn overfall(a: &OverfallArgs) -> Result<(), Failure> {
    let n = &a.numerics;
    let (s, y) = a.bc;
    let p = per_scalar!(n, DIMENSIONLESS_STEP, |m| steady::overfall(
        a.k, a.alpha, s, y, a.to, a.points, m
    ))?;
    emit(a.out.as_deref(), &profile_csv(["s", "y"], &p, is_f32(n)))
}

/// The inputs of `talus hump` as the host's [`HumpInputs`].
pub fn hump_inputs(a: &HumpArgs) -> HumpInputs {
    HumpInputs {
        q: a.q,
        amplitude: a.amplitude,
        sigma: a.sigma,
        k: a.k,
        alpha: a.alpha,
        g: a.g,
        x_start: a.x_start,
        x_end: a.x_end,
        points: a.points,
    }
}

/// Solves the hump flow as `talus hump` would.
pub fn hump_run(a: &HumpArgs) -> Result<HumpRun, Failure> {
    let inputs = hump_inputs(a);
    let n = &a.numerics;
    Ok(per_scalar!(n, HUMP_STEP, |m| steady::hump(
        &inputs, a.model, m
    ))?)
}

/// `talus hump`.
pub fn hump(a: &HumpArgs) -> Result<(), Failure> {
    let run = hump_run(a)?;
    let mut t = Table::new(&["x", "zb", "h", "eta", "pb"], is_f32(&a.numerics));
    for p in &run.points {
        t.row(&[p.x, p.zb, p.h, p.eta, p.pb]);
    }
    let csv = t.into_bytes();
    let mut summary = serde_json::to_value(&run.summary)
        .map_err(|e| Failure::io(format!("cannot render the summary: {e}")))?;
    if let Some(obj) = summary.as_object_mut() {
        obj.insert("method".into(), a.numerics.describe(HUMP_STEP).into());
    }
    let json = serde_json::to_vec_pretty(&summary)
        .map_err(|e| Failure::io(format!("cannot render the summary: {e}")))?;
    // Both outputs are rendered before either is written, and written as one.
    match (&a.summary, &a.out) {
        (Some(s), Some(o)) => write_all_atomic(&[(s.as_path(), &json), (o.as_path(), &csv)])?,
        (Some(s), None) => {
            write_atomic(s, &json)?;
            emit(None, &csv)?;
        }
        (None, out) => emit(out.as_deref(), &csv)?,
    }
    let s = &run.summary;
    if s.x_valid < s.x_end {
        eprintln!(
            "note: the profile is reported to x = {:.4} m, where the two bracketing shots part (the precision limit of {}); requested x_end = {:.4} m",
            s.x_valid, s.scalar, s.x_end
        );
    }
    Ok(())
}
