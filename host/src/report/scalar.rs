//! `talus report scalar`: the kernel's scalar backends side by side: f32 through libm, f32 with
//! micromath's functions ([`Mf32`]), fixed point I32F32 ([`Fx32`], the kernel's) and I16F16
//! ([`Fx16`]).
//!
//! Two tables, every number computed by the run:
//!
//! * [`function_errors`]: the error of `sqrt`, `exp` and `cos` of each backend over the ranges the
//!   kernel feeds them, against the f64 function (std) of the same (represented) input;
//! * [`physics_errors`]: what each backend makes of the paper's steady problems (eqs. 66, 70,
//!   74-75) with RK4, against the closed forms (67), (66), (72) and the converged f64 hump, with
//!   the inputs as f64 numbers (so the rounding of the inputs to the backend is part of its
//!   error).
//!
//! Their speed is measured by `cargo bench -p talus-benches --bench scalar`, not here.

use crate::report::common::hump_reference;
use crate::report::ode::{
    self, HUMP_PROFILE_END, OVERFALL_BC, OVERFALL_TO, PROFILE_POINTS, Problem,
};
use crate::steady::numerics::{AnyMethod, ScalarKind};
use crate::steady::{self, HumpInputs, HumpModel};
use std::fmt::Write as _;
use talus_kernel::ode::Rk4;
use talus_kernel::scalar::{Fx16, Fx32, Mf32};
use talus_kernel::{Error, Real};

/// One of the backends compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// f64 through libm (the reference for the physics table).
    F64,
    /// f32 through libm.
    F32,
    /// f32 with micromath's sqrt, exp, cos.
    Micromath,
    /// I32F32 fixed point.
    Fx32,
    /// I16F16 fixed point.
    Fx16,
}

impl Backend {
    /// The backends with functions to measure (f64 is the truth).
    pub const MEASURED: [Backend; 4] = [
        Backend::F32,
        Backend::Micromath,
        Backend::Fx32,
        Backend::Fx16,
    ];

    /// The spelling in tables.
    pub fn name(self) -> &'static str {
        match self {
            Backend::F64 => "f64 (libm)",
            Backend::F32 => "f32 (libm)",
            Backend::Micromath => "f32 (micromath)",
            Backend::Fx32 => "I32F32 (Fx32)",
            Backend::Fx16 => "I16F16 (Fx16)",
        }
    }
}

/// A function of the [`Real`] trait.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    /// √x on [1e-6, 1e6]: wave speeds √(K g h), the translation waves' set-up, error norms.
    Sqrt,
    /// e^x on [−30, 0]: the Gaussian bed exp(−x²/(2σ²)), eq. (73).
    Exp,
    /// cos x on [0, π/2]: earth pressure from friction angles, eqs. (41), (68).
    Cos,
}

impl Function {
    /// All three.
    pub const ALL: [Function; 3] = [Function::Sqrt, Function::Exp, Function::Cos];

    /// Name and range as the table shows them.
    pub fn label(self) -> &'static str {
        match self {
            Function::Sqrt => "sqrt on [1e-6, 1e6]",
            Function::Exp => "exp on [−30, 0]",
            Function::Cos => "cos on [0, π/2]",
        }
    }

    /// The `n` sample inputs (n ≥ 2): log-spaced for sqrt, even for exp and cos.
    pub fn inputs(self, n: usize) -> Vec<f64> {
        let n = n.max(2);
        (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                match self {
                    Function::Sqrt => 10f64.powf(-6.0 + 12.0 * t),
                    Function::Exp => -30.0 * (1.0 - t),
                    Function::Cos => std::f64::consts::FRAC_PI_2 * t,
                }
            })
            .collect()
    }

    fn f64(self, x: f64) -> f64 {
        match self {
            Function::Sqrt => x.sqrt(),
            Function::Exp => x.exp(),
            Function::Cos => x.cos(),
        }
    }

    fn eval<T: Real>(self, x: T) -> T {
        match self {
            Function::Sqrt => x.sqrt(),
            Function::Exp => x.exp(),
            Function::Cos => x.cos(),
        }
    }
}

/// The measured error of one function of one backend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FnError {
    /// The function and its range.
    pub function: Function,
    /// The backend.
    pub backend: Backend,
    /// Largest |f − f_exact| / |f_exact| over the inputs with |f_exact| ≥ 1e-3.
    pub relative: f64,
    /// Largest |f − f_exact| over all inputs.
    pub absolute: f64,
}

fn errors_in<T: Real>(function: Function, backend: Backend, n: usize) -> FnError {
    let (mut relative, mut absolute) = (0.0_f64, 0.0_f64);
    for x in function.inputs(n) {
        let xt = T::from_f64(x);
        let exact = function.f64(xt.to_f64());
        let e = (function.eval(xt).to_f64() - exact).abs();
        let e = if e.is_nan() { f64::INFINITY } else { e };
        absolute = absolute.max(e);
        if exact.abs() >= 1e-3 {
            relative = relative.max(e / exact.abs());
        }
    }
    FnError {
        function,
        backend,
        relative,
        absolute,
    }
}

/// The error of one function of one backend over `n` inputs of its range.
pub fn function_error(function: Function, backend: Backend, n: usize) -> FnError {
    match backend {
        Backend::F64 => errors_in::<f64>(function, backend, n),
        Backend::F32 => errors_in::<f32>(function, backend, n),
        Backend::Micromath => errors_in::<Mf32>(function, backend, n),
        Backend::Fx32 => errors_in::<Fx32>(function, backend, n),
        Backend::Fx16 => errors_in::<Fx16>(function, backend, n),
    }
}

/// Every function of every measured backend, 20 001 inputs each.
pub fn function_errors() -> Vec<FnError> {
    Function::ALL
        .iter()
        .flat_map(|&f| {
            Backend::MEASURED
                .iter()
                .map(move |&b| function_error(f, b, 20_001))
        })
        .collect()
}

/// What one backend makes of the steady problems.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsRow {
    /// The backend.
    pub backend: Backend,
    /// Largest relative error of each translation wave (granular solitary wave, water solitary
    /// wave, overfall) against its closed form, or why it failed.
    pub waves: [Result<f64, String>; 3],
    /// The hump: relative error of h0 and the last valid abscissa (m), or why it failed.
    pub hump: Result<(f64, f64), String>,
}

/// RK4 step of the translation waves in [`physics_errors`].
pub const WAVE_STEP: f64 = 0.01;
/// RK4 step of the hump in [`physics_errors`] (m).
pub const HUMP_STEP: f64 = 1e-3;

fn physics_in<T: Real>(backend: Backend) -> PhysicsRow {
    let fail = |e: Error| crate::failure::Failure::from(e).message;
    let wave = |problem: Problem| -> Result<f64, String> {
        let rk4 = Rk4::new(T::from_f64(WAVE_STEP));
        let p = match problem {
            Problem::Overfall => steady::overfall::<T, _>(
                ode::OVERFALL_K,
                ode::OVERFALL_ALPHA,
                OVERFALL_BC.0,
                OVERFALL_BC.1,
                OVERFALL_TO,
                PROFILE_POINTS,
                &rk4,
            ),
            _ => steady::solitary::<T, _>(
                ode::SOLITARY_FROUDE,
                if problem == Problem::SolitaryWater {
                    1.0
                } else {
                    ode::granular_k()
                },
                ode::SOLITARY_ALPHA,
                ode::SOLITARY_CHI_MAX,
                PROFILE_POINTS,
                &rk4,
            ),
        }
        .map_err(fail)?;
        let mut worst = 0.0_f64;
        for (x, y) in p.x.iter().zip(&p.y) {
            let truth = ode::closed_form(problem, ScalarKind::F64, *x).unwrap_or(f64::NAN);
            let e = ((y - truth) / truth).abs();
            worst = if e.is_nan() {
                f64::INFINITY
            } else {
                worst.max(e)
            };
        }
        Ok(worst)
    };
    let hump = (|| -> Result<(f64, f64), String> {
        let reference = hump_reference(ScalarKind::F64).map_err(fail)?;
        let run = steady::hump::<T>(
            &HumpInputs::default(),
            HumpModel::Boussinesq,
            &AnyMethod::Rk4(Rk4::new(T::from_f64(HUMP_STEP))),
        )
        .map_err(fail)?;
        let h0 = reference.run.summary.upstream_depth;
        Ok((
            ((run.summary.upstream_depth - h0) / h0).abs(),
            run.summary.x_valid,
        ))
    })();
    PhysicsRow {
        backend,
        waves: [
            wave(Problem::SolitaryGranular),
            wave(Problem::SolitaryWater),
            wave(Problem::Overfall),
        ],
        hump,
    }
}

/// Every backend, f64 included, on the steady problems.
pub fn physics_errors() -> Vec<PhysicsRow> {
    vec![
        physics_in::<f64>(Backend::F64),
        physics_in::<f32>(Backend::F32),
        physics_in::<Mf32>(Backend::Micromath),
        physics_in::<Fx32>(Backend::Fx32),
        physics_in::<Fx16>(Backend::Fx16),
    ]
}

/// Both tables as markdown.
pub fn render_markdown(functions: &[FnError], physics: &[PhysicsRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Scalar backends: error of the functions and of the physics\n"
    );
    let _ = writeln!(
        s,
        "Written by `talus report scalar`. Function errors against the f64 function (std) of the \
         same (represented) input, over the range the kernel feeds the function; relative error \
         where |f| ≥ 1e-3. Speed: `cargo bench -p talus-benches --bench scalar`.\n"
    );
    let _ = writeln!(
        s,
        "| function and range | backend | max relative error | max absolute error |"
    );
    let _ = writeln!(s, "|---|---|---|---|");
    for e in functions {
        let _ = writeln!(
            s,
            "| {} | {} | {:.1e} | {:.1e} |",
            e.function.label(),
            e.backend.name(),
            e.relative,
            e.absolute
        );
    }
    let _ = writeln!(
        s,
        "\nThe steady problems with RK4 (h = {WAVE_STEP} for the translation waves, {HUMP_STEP} m \
         for the hump), against the f64 problem: the closed forms (66), (67), (72) and the \
         converged f64 hump (h0 = upstream depth; x_valid: where the profile stops being \
         valid, data to 0.55 m; f64 to about 0.85 m). The input rounding to the backend is part \
         of its error.\n"
    );
    let _ = writeln!(
        s,
        "| backend | solitary K = 1.667 | solitary K = 1 | overfall K = 0.75 | hump: error of h0 | hump: valid to |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let cell = |r: &Result<f64, String>| match r {
        Ok(e) => format!("{e:.1e}"),
        Err(m) => format!("failed: {m}"),
    };
    for r in physics {
        let (h0, xv) = match &r.hump {
            Ok((e, x)) => (format!("{e:.1e}"), format!("x = {x:.3} m")),
            Err(m) => (format!("failed: {m}"), "–".into()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            r.backend.name(),
            cell(&r.waves[0]),
            cell(&r.waves[1]),
            cell(&r.waves[2]),
            h0,
            xv
        );
    }
    let _ = writeln!(
        s,
        "\n(The hump profile is compared up to x = {HUMP_PROFILE_END} m by `talus report ode`.)"
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inputs_span_the_ranges() {
        let x = Function::Sqrt.inputs(5);
        assert!((x[0] - 1e-6).abs() < 1e-20 && (x[4] - 1e6).abs() < 1e-6);
        assert_eq!(Function::Exp.inputs(3), vec![-30.0, -15.0, 0.0]);
        // libm's f64 cos against std's: within one unit of the last place.
        let e = function_error(Function::Cos, Backend::F64, 11);
        assert!(
            e.relative <= f64::EPSILON && e.absolute <= f64::EPSILON,
            "{e:?}"
        );
    }
}
