//! The integrator and scalar a command runs with, chosen at run time on the host.
//!
//! The kernel picks methods and scalars at compile time (generic parameters); the host offers all
//! of them behind flags. [`AnyMethod`] is the run-time choice, and it implements the kernel's own
//! [`Method`] trait by delegation, so the physics is never duplicated here.

use clap::{Args, ValueEnum};
use talus_kernel::ode::{Attempt, DormandPrince, FirstStep, Method, OdeSystem, Rk4, State};
use talus_kernel::{Error, Real};

/// Which integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodKind {
    /// Dormand-Prince 5(4) with error control (default).
    Dopri,
    /// Classic RK4 with a fixed step (the paper's method).
    Rk4,
}

/// Which scalar type the kernel computes in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ScalarKind {
    /// 64-bit IEEE float.
    F64,
    /// 32-bit IEEE float, as on a Cortex-M4F.
    F32,
    /// Fixed point I32F32 (the kernel's `Fx32`), for chips without an FPU: range ±2.1e9,
    /// resolution 2.3e-10, overflow reported as an error.
    Fixed,
    /// f32 with micromath's sqrt, exp and cos (the kernel's `Mf32`): measured in the report's
    /// sweep and rejected for the physics, so not offered on the command line.
    #[value(skip)]
    Micromath,
}

impl ScalarKind {
    /// The default Dormand-Prince rtol in this scalar: 1e-12 (f64), 1e-6 (f32), 1e-7 (fixed
    /// point, whose atol = rtol/100 = 1e-9 is still 4 units of its resolution).
    pub fn default_rtol(self) -> f64 {
        match self {
            ScalarKind::F64 => 1e-12,
            ScalarKind::F32 | ScalarKind::Micromath => 1e-6,
            ScalarKind::Fixed => 1e-7,
        }
    }

    /// The scalar whose [`Real::NAME`] is `name` (`None` for the kernel's other types).
    pub fn of_name(name: &str) -> Option<Self> {
        match name {
            "f64" => Some(ScalarKind::F64),
            "f32" => Some(ScalarKind::F32),
            "i32f32" => Some(ScalarKind::Fixed),
            "f32-micromath" => Some(ScalarKind::Micromath),
            _ => None,
        }
    }
}

/// Integrator flags shared by the steady commands.
#[derive(Debug, Clone, Args)]
pub struct Numerics {
    /// Integrator.
    #[arg(long, value_enum, default_value_t = MethodKind::Dopri)]
    pub method: MethodKind,
    /// RK4 step, in the problem's own length unit (default: 1e-3, or 1e-4 m for the hump).
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<f64>,
    /// Relative tolerance of Dormand-Prince (default 1e-12 in f64, 1e-6 in f32).
    #[arg(long, allow_hyphen_values = true)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of Dormand-Prince (default rtol / 100).
    #[arg(long, allow_hyphen_values = true)]
    pub atol: Option<f64>,
    /// Scalar type.
    #[arg(long, value_enum, default_value_t = ScalarKind::F64)]
    pub scalar: ScalarKind,
}

impl Numerics {
    /// The method for scalar `T`, with `default_step` for RK4 when `--step` is not given.
    ///
    /// Every flag that is given is validated, also those the chosen method does not use: a bad
    /// `--rtol` with `--method rk4` is still an error, not silently ignored.
    pub fn method<T: Real>(&self, default_step: f64) -> Result<AnyMethod<T>, Error> {
        let rk4 = Rk4::new(T::from_f64(self.step.unwrap_or(default_step)));
        let scalar = ScalarKind::of_name(T::NAME).unwrap_or(ScalarKind::F64);
        let rtol = self.rtol.unwrap_or(scalar.default_rtol());
        let atol = self.atol.unwrap_or(rtol / 100.0);
        let dopri = DormandPrince::new(T::from_f64(rtol), T::from_f64(atol));
        if self.step.is_some() {
            rk4.validate()?;
        }
        if self.rtol.is_some() || self.atol.is_some() {
            dopri.validate()?;
        }
        Ok(match self.method {
            MethodKind::Rk4 => AnyMethod::Rk4(rk4),
            MethodKind::Dopri => AnyMethod::Dopri(dopri),
        })
    }

    /// A short description for summaries: `dopri(rtol=1e-12, atol=1e-14)` or `rk4(step=0.001)`.
    pub fn describe(&self, default_step: f64) -> String {
        match self.method {
            MethodKind::Rk4 => format!("rk4(step={})", self.step.unwrap_or(default_step)),
            MethodKind::Dopri => {
                let rtol = self.rtol.unwrap_or(self.scalar.default_rtol());
                format!(
                    "dopri(rtol={rtol:e}, atol={:e})",
                    self.atol.unwrap_or(rtol / 100.0)
                )
            }
        }
    }
}

/// A method chosen at run time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyMethod<T> {
    /// Classic RK4.
    Rk4(Rk4<T>),
    /// Dormand-Prince 5(4).
    Dopri(DormandPrince<T>),
}

impl<T: Real> Method<T> for AnyMethod<T> {
    fn max_steps(&self) -> u32 {
        match self {
            AnyMethod::Rk4(m) => m.max_steps(),
            AnyMethod::Dopri(m) => m.max_steps(),
        }
    }

    fn validate(&self) -> Result<(), Error> {
        match self {
            AnyMethod::Rk4(m) => m.validate(),
            AnyMethod::Dopri(m) => m.validate(),
        }
    }

    fn check_interval(&self, x0: T, x_end: T) -> Result<(), Error> {
        match self {
            AnyMethod::Rk4(m) => m.check_interval(x0, x_end),
            AnyMethod::Dopri(m) => m.check_interval(x0, x_end),
        }
    }

    fn first_step<S: OdeSystem<T, N>, const N: usize>(
        &self,
        sys: &S,
        x0: T,
        y0: &State<T, N>,
        f0: &State<T, N>,
        x_end: T,
    ) -> Result<FirstStep<T>, Error> {
        match self {
            AnyMethod::Rk4(m) => m.first_step(sys, x0, y0, f0, x_end),
            AnyMethod::Dopri(m) => m.first_step(sys, x0, y0, f0, x_end),
        }
    }

    fn attempt<S: OdeSystem<T, N>, const N: usize>(
        &self,
        sys: &S,
        x: T,
        y: &State<T, N>,
        f: &State<T, N>,
        h: T,
    ) -> Attempt<T, N> {
        match self {
            AnyMethod::Rk4(m) => m.attempt(sys, x, y, f, h),
            AnyMethod::Dopri(m) => m.attempt(sys, x, y, f, h),
        }
    }
}
