//! Topic `ode` of `talus report`: error against run time of the steady problems, eqs. (66),
//! (70) and (74)-(75).
//!
//! # The sweep
//!
//! One definition serves `talus report ode` and the benchmarks in `benches/` (`cargo bench -p
//! talus-benches`): the list of [`Case`]s ([`cases`]: problem × method × scalar × setting), the
//! work that is timed ([`Case::run`]) and the error of its result against an independent truth
//! ([`accuracy`]).
//!
//! | problem | equations | truth |
//! |---|---|---|
//! | solitary wave, F0 = 1.5, K = 1.667 (φ = 30°, eq. 68), α = 3, χ ∈ [0, 4] | (66) | closed form [`exact::solitary`] |
//! | solitary wave, F0 = 1.5, K = 1, α = 3, χ ∈ [0, 4] | (66) | closed form (67), [`exact::solitary_k1`] |
//! | free overfall, K = 0.75, α = 3, y(−3.5) = 0.998, ς ∈ [−3.5, 0] | (70) | closed form (72), [`exact::overfall`] |
//! | hump, the Sivakumaran case of Figure 6 ([`HumpInputs::default`]) | (74)-(75) | converged f64 reference, [`hump_reference`] |
//!
//! Each problem is solved by RK4 over a range of steps and by Dormand-Prince 5(4) over a range of
//! relative tolerances (absolute tolerance rtol/100, the command line's default), in f64, in
//! f32 and in fixed point I32F32 (the kernel's `Fx32`; its tolerances stop at 1e-7, where
//! atol = 1e-9 is 4 units of its resolution). The solitary wave and the overfall are written at [`PROFILE_POINTS`] evenly spaced
//! abscissae; their error is the largest relative error |y − y_exact|/|y_exact| over those
//! points, the closed form evaluated at the abscissa the run used and with the inputs as the run's
//! scalar represents them (so an f32 error measures the integration in f32, not the rounding of
//! 0.998 or of K to f32).
//!
//! # The hump error
//!
//! The hump has no closed form. Its truth is the same solver in f64 with Dormand-Prince at
//! rtol = [`HUMP_REFERENCE_RTOL`](crate::report::common::HUMP_REFERENCE_RTOL) (the tightest
//! tolerance that leaves a margin over the floor 4 ε = 8.9e-16 of f64). [`hump_reference_check`]
//! measures its distance to the solutions at rtol 1e-13 and 1e-15 with the error measure below: a
//! few 1e-15 in h0 and below 1e-13 in h on this machine (`talus report ode` prints it), and a unit
//! test keeps it below 1e-12. The error of a run is the larger of
//!
//! * the relative error of the upstream depth h0 (what the shooting solves for), and
//! * the largest relative error of h over the output points with x ≤ [`HUMP_PROFILE_END`]
//!   (0.2 m downstream of the crest), as far as both the run and the reference are valid. Every
//!   f64 run and the reference are valid to x ≈ 0.8 m, the f32 runs to x ≈ 0.24 m at best (to
//!   −0.05 m and 0.13 m at rtol 1e-3 and 1e-4; the report names the runs compared over a shorter
//!   range). Near the end of a valid range the difference is no longer the integrator's: the two
//!   bracketing shots of every solve part there by design, by
//!   [`Shooting::profile_tol`](talus_kernel::steady::Shooting) × h_c. Downstream of the crest the
//!   flow is supercritical and every deviation from the separatrix grows like e^(kx); that, and
//!   not the step, is what limits an f32 profile there.
//!
//! The reference is computed with the run's inputs as the run's scalar represents them; an f32
//! run's abscissae are f32 numbers, and the reference depth is carried to them with its own slope
//! h_x (a shift of at most 6e-8 m, so the neglected term h_xx δx²/2 is below 1e-13 m).
//! [`f32_input_rounding`] measures how far rounding the inputs to f32 alone moves the truth.
//!
//! # Timing
//!
//! [`time_case`] runs a case once (warm-up, and the outcome whose error is reported), then takes
//! the median of up to `repeats` timed samples, each a batch of runs of at least 1 ms, and no more
//! samples than fit in [`CASE_BUDGET`] seconds (at least 3). Times are `std::time::Instant`
use crate::failure::Failure;
use crate::io::plot::{Axis, LegendPosition, Line, LineChart, Marker, PALETTE, Series};
use crate::report::common::{
    SCALARS, format_time, hump_reference, hump_reference_at, median, method_name, represent,
    scalar_name,
};
use crate::steady::numerics::{AnyMethod, MethodKind, ScalarKind};
use crate::steady::{self, HumpInputs, HumpModel, HumpRun};
use std::fmt::Write as _;
use std::time::Instant;
use talus_kernel::ode::{DormandPrince, Rk4};
use talus_kernel::scalar::{Fx32, Mf32};
use talus_kernel::{Error, Real, exact, material};

/// Froude number F0 of both solitary waves (eq. 66).
pub const SOLITARY_FROUDE: f64 = 1.5;
/// Dispersion coefficient α of both solitary waves: the paper's theory.
pub const SOLITARY_ALPHA: f64 = 3.0;
/// The solitary waves run from the crest χ = 0 to this χ.
pub const SOLITARY_CHI_MAX: f64 = 4.0;
/// Earth pressure coefficient K of the overfall (eq. 70, Figure 5).
pub const OVERFALL_K: f64 = 0.75;
/// Dispersion coefficient α of the overfall.
pub const OVERFALL_ALPHA: f64 = 3.0;
/// Boundary point (ς, y) of the overfall: y(−3.5) = 0.998.
pub const OVERFALL_BC: (f64, f64) = (-3.5, 0.998);
/// The overfall runs from the boundary point to the brink ς = 0.
pub const OVERFALL_TO: f64 = 0.0;
/// Output points of the solitary waves and the overfall.
pub const PROFILE_POINTS: usize = 201;

/// The hump profile error is measured over x_start ≤ x ≤ this abscissa (m).
pub const HUMP_PROFILE_END: f64 = 0.2;
/// The error the summary asks for: the fastest setting reaching a relative error ≤ 1e-6.
pub const TARGET_ERROR: f64 = 1e-6;
/// Timing budget of one case (s): no more timed samples than fit in it, and at least 3.
pub const CASE_BUDGET: f64 = 1.0;

/// RK4 steps of the dimensionless problems (χ or ς).
const STEPS: &[f64] = &[0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001];
/// RK4 steps of the quick sweep: successive halvings, for the order test.
const STEPS_QUICK: &[f64] = &[0.04, 0.02, 0.01];
/// RK4 steps of the hump (m).
const HUMP_STEPS: &[f64] = &[4e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4];
/// RK4 steps of the hump in the quick sweep (m).
const HUMP_STEPS_QUICK: &[f64] = &[4e-3, 2e-3, 1e-3];
/// Dormand-Prince tolerances in f64.
const RTOL_F64: &[f64] = &[
    1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13,
];
/// Dormand-Prince tolerances in f32 (rtol ≥ 4 ε = 4.8e-7).
const RTOL_F32: &[f64] = &[1e-3, 1e-4, 1e-5, 1e-6, 5e-7];
/// Dormand-Prince tolerances in fixed point (atol = rtol/100 ≥ 1e-9, 4 units of I32F32).
const RTOL_FIXED: &[f64] = &[1e-3, 1e-4, 1e-5, 1e-6, 1e-7];
/// Dormand-Prince tolerances in fixed point, quick sweep.
const RTOL_FIXED_QUICK: &[f64] = &[1e-3, 1e-5];
/// Dormand-Prince tolerances in f64, quick sweep.
const RTOL_F64_QUICK: &[f64] = &[1e-3, 1e-6, 1e-9];
/// Dormand-Prince tolerances in f32, quick sweep.
const RTOL_F32_QUICK: &[f64] = &[1e-3, 1e-5];

/// The earth pressure coefficient of the granular solitary wave: eq. (68) for φ_int = φ_bed = 30°
/// (1.6667, the paper's 1.667).
pub fn granular_k() -> f64 {
    // 30° is inside the kernel's valid range 0 <= φ < 90°, so it cannot refuse it; a NaN would
    // surface as a failed run (K is validated again by the solver).
    material::k_equal_friction(std::f64::consts::FRAC_PI_6).unwrap_or(f64::NAN)
}

/// One of the steady problems of the sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Problem {
    /// Eq. (66) for a granular wave: F0 = 1.5, K = 1.667 (eq. 68, φ = 30°), α = 3; truth the
    /// closed form [`exact::solitary`].
    SolitaryGranular,
    /// Eq. (66) for water: F0 = 1.5, K = 1, α = 3; truth the closed form (67).
    SolitaryWater,
    /// Eq. (70): K = 0.75, α = 3, y(−3.5) = 0.998 to the brink; truth the closed form (72).
    Overfall,
    /// Eqs. (74)-(75), the Sivakumaran case, by shooting; truth [`hump_reference`].
    Hump,
}

impl Problem {
    /// Every problem, in report order.
    pub const ALL: [Problem; 4] = [
        Problem::SolitaryGranular,
        Problem::SolitaryWater,
        Problem::Overfall,
        Problem::Hump,
    ];

    /// A short name without spaces (benchmark groups, CSV).
    pub fn id(&self) -> &'static str {
        match self {
            Problem::SolitaryGranular => "solitary-k1.667",
            Problem::SolitaryWater => "solitary-k1",
            Problem::Overfall => "overfall-k0.75",
            Problem::Hump => "hump",
        }
    }

    /// The stem of its work-precision diagram in `talus report all` (`ode_hump` → `ode_hump.png`).
    pub fn file_stem(&self) -> &'static str {
        match self {
            Problem::SolitaryGranular => "ode_solitary_granular",
            Problem::SolitaryWater => "ode_solitary_water",
            Problem::Overfall => "ode_overfall",
            Problem::Hump => "ode_hump",
        }
    }

    /// The problem with its parameters, for the summary.
    pub fn title(&self) -> &'static str {
        match self {
            Problem::SolitaryGranular => {
                "solitary wave (66), F0 = 1.5, K = 1.667 (φ = 30°), α = 3, χ ∈ [0, 4]"
            }
            Problem::SolitaryWater => "solitary wave (66), F0 = 1.5, K = 1, α = 3, χ ∈ [0, 4]",
            Problem::Overfall => {
                "free overfall (70), K = 0.75, α = 3, y(−3.5) = 0.998, ς ∈ [−3.5, 0]"
            }
            Problem::Hump => "hump (74)-(75), Sivakumaran case, h0 by shooting",
        }
    }

    /// What the error is measured against.
    pub fn truth(&self) -> &'static str {
        match self {
            Problem::SolitaryGranular => "closed form (66)",
            Problem::SolitaryWater => "closed form (67)",
            Problem::Overfall => "closed form (72)",
            Problem::Hump => "converged f64 reference",
        }
    }

    /// The unit of an RK4 step: "" for the dimensionless problems, "m" for the hump.
    pub fn step_unit(&self) -> &'static str {
        match self {
            Problem::Hump => " m",
            _ => "",
        }
    }

    /// RK4 steps of the sweep (χ, ς, or m for the hump).
    pub fn steps(&self, quick: bool) -> &'static [f64] {
        match (self, quick) {
            (Problem::Hump, false) => HUMP_STEPS,
            (Problem::Hump, true) => HUMP_STEPS_QUICK,
            (_, false) => STEPS,
            (_, true) => STEPS_QUICK,
        }
    }

    /// Dormand-Prince relative tolerances of the sweep in `scalar`.
    pub fn tolerances(&self, scalar: ScalarKind, quick: bool) -> &'static [f64] {
        match (scalar, quick) {
            (ScalarKind::F64, false) => RTOL_F64,
            (ScalarKind::F64, true) => RTOL_F64_QUICK,
            (ScalarKind::F32 | ScalarKind::Micromath, false) => RTOL_F32,
            (ScalarKind::F32 | ScalarKind::Micromath, true) => RTOL_F32_QUICK,
            (ScalarKind::Fixed, false) => RTOL_FIXED,
            (ScalarKind::Fixed, true) => RTOL_FIXED_QUICK,
        }
    }
}

/// One run of the sweep: a problem, a method, a scalar and the method's setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// The problem.
    pub problem: Problem,
    /// RK4 or Dormand-Prince.
    pub method: MethodKind,
    /// The scalar the kernel computes in.
    pub scalar: ScalarKind,
    /// The RK4 step (in the problem's length unit) or the Dormand-Prince relative tolerance.
    pub setting: f64,
}

/// The whole sweep (`quick`: a reduced one, for tests): for each problem, RK4 over its steps and
/// Dormand-Prince over its tolerances, each in f64, f32 and fixed point (I32F32).
pub fn cases(quick: bool) -> Vec<Case> {
    let mut all = Vec::new();
    for problem in Problem::ALL {
        for method in [MethodKind::Rk4, MethodKind::Dopri] {
            for scalar in SCALARS {
                let settings = match method {
                    MethodKind::Rk4 => problem.steps(quick),
                    MethodKind::Dopri => problem.tolerances(scalar, quick),
                };
                all.extend(settings.iter().map(|&setting| Case {
                    problem,
                    method,
                    scalar,
                    setting,
                }));
            }
        }
    }
    all
}

/// What a run produced: the profile (in f64) and the cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Abscissae: χ, ς, or x in m for the hump (only as far as the hump profile is valid).
    pub x: Vec<f64>,
    /// Depths: y = h/h0, y = h/h_c, or h in m for the hump.
    pub y: Vec<f64>,
    /// The hump's upstream depth h0 (m); `None` for the other problems.
    pub upstream_depth: Option<f64>,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

impl Outcome {
    fn from_profile(p: steady::Profile) -> Self {
        Outcome {
            x: p.x,
            y: p.y,
            upstream_depth: None,
            evaluations: p.stats.evaluations as u64,
        }
    }

    fn from_hump(run: HumpRun) -> Self {
        Outcome {
            x: run.points.iter().map(|p| p.x).collect(),
            y: run.points.iter().map(|p| p.h).collect(),
            upstream_depth: Some(run.summary.upstream_depth),
            evaluations: run.summary.evaluations,
        }
    }
}

impl Case {
    /// The integrator of this case in the scalar `T`: RK4 with step `setting`, or Dormand-Prince
    /// with rtol = `setting` and atol = rtol/100.
    pub fn method_in<T: Real>(&self) -> AnyMethod<T> {
        match self.method {
            MethodKind::Rk4 => AnyMethod::Rk4(Rk4::new(T::from_f64(self.setting))),
            MethodKind::Dopri => AnyMethod::Dopri(DormandPrince::new(
                T::from_f64(self.setting),
                T::from_f64(self.setting / 100.0),
            )),
        }
    }

    /// The setting as a table shows it: `h = 0.01`, `h = 0.0001 m` or `rtol = 1e-6`.
    pub fn setting_label(&self) -> String {
        match self.method {
            MethodKind::Rk4 => format!("h = {}{}", self.setting, self.problem.step_unit()),
            MethodKind::Dopri => format!("rtol = {:e}", self.setting),
        }
    }

    /// A benchmark name: `rk4/f64/h=0.01`, `dopri/f32/rtol=1e-6`.
    pub fn bench_name(&self) -> String {
        let setting = match self.method {
            MethodKind::Rk4 => format!("h={}", self.setting),
            MethodKind::Dopri => format!("rtol={:e}", self.setting),
        };
        format!(
            "{}/{}/{}",
            method_name(self.method),
            scalar_name(self.scalar),
            setting
        )
    }

    /// Solves the case: the work that is timed. The host's steady solvers ([`steady::solitary`],
    /// [`steady::overfall`], [`steady::hump`]) with this case's method and scalar, including
    /// their storage and the conversion of the result to f64.
    pub fn run(&self) -> Result<Outcome, Error> {
        match self.scalar {
            ScalarKind::F64 => self.run_in::<f64>(),
            ScalarKind::F32 => self.run_in::<f32>(),
            ScalarKind::Fixed => self.run_in::<Fx32>(),
            ScalarKind::Micromath => self.run_in::<Mf32>(),
        }
    }

    fn run_in<T: Real>(&self) -> Result<Outcome, Error> {
        let method = self.method_in::<T>();
        match self.problem {
            Problem::SolitaryGranular | Problem::SolitaryWater => {
                let k = solitary_k(self.problem);
                steady::solitary::<T, _>(
                    SOLITARY_FROUDE,
                    k,
                    SOLITARY_ALPHA,
                    SOLITARY_CHI_MAX,
                    PROFILE_POINTS,
                    &method,
                )
                .map(Outcome::from_profile)
            }
            Problem::Overfall => steady::overfall::<T, _>(
                OVERFALL_K,
                OVERFALL_ALPHA,
                OVERFALL_BC.0,
                OVERFALL_BC.1,
                OVERFALL_TO,
                PROFILE_POINTS,
                &method,
            )
            .map(Outcome::from_profile),
            Problem::Hump => {
                steady::hump::<T>(&HumpInputs::default(), HumpModel::Boussinesq, &method)
                    .map(Outcome::from_hump)
            }
        }
    }
}

fn solitary_k(problem: Problem) -> f64 {
    match problem {
        Problem::SolitaryWater => 1.0,
        _ => granular_k(),
    }
}

/// The error of one run against its truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accuracy {
    /// The error of the table: the profile error, or for the hump the larger of the profile and
    /// the upstream-depth errors.
    pub error: f64,
    /// Largest relative error of the depth over the compared points.
    pub profile_error: f64,
    /// Relative error of the hump's upstream depth h0; `None` for the other problems.
    pub upstream_error: Option<f64>,
    /// First and last compared abscissa.
    pub range: (f64, f64),
    /// Number of compared points.
    pub points: usize,
}

/// The closed form of a dimensionless problem at `x` (χ or ς), with the inputs as `scalar`
/// represents them: eq. (66) ([`exact::solitary`]), eq. (67) ([`exact::solitary_k1`]) or
/// eq. (72) ([`exact::overfall`]). `None` for the hump, which has none, and where the closed form
/// has no real depth.
pub fn closed_form(problem: Problem, scalar: ScalarKind, x: f64) -> Option<f64> {
    let r = |v: f64| represent(scalar, v);
    match problem {
        Problem::SolitaryGranular => Some(exact::solitary(
            r(SOLITARY_FROUDE),
            r(granular_k()),
            r(SOLITARY_ALPHA),
            x,
        )),
        Problem::SolitaryWater => {
            Some(exact::solitary_k1(r(SOLITARY_FROUDE), r(SOLITARY_ALPHA), x))
        }
        Problem::Overfall => exact::overfall(
            r(OVERFALL_K),
            r(OVERFALL_ALPHA),
            r(OVERFALL_BC.0),
            r(OVERFALL_BC.1),
            x,
        ),
        Problem::Hump => None,
    }
}

/// The error of `out`, the outcome of `case`, against the case's truth (module documentation).
///
/// Errors: only from computing the hump reference (the first call per scalar computes it).
pub fn accuracy(case: &Case, out: &Outcome) -> Result<Accuracy, Error> {
    match case.problem {
        Problem::Hump => {
            let reference = hump_reference(case.scalar)?;
            Ok(hump_accuracy(
                &out.x,
                &out.y,
                out.upstream_depth.unwrap_or(f64::NAN),
                &reference.run,
            ))
        }
        p => Ok(profile_accuracy(&out.x, &out.y, |x| {
            closed_form(p, case.scalar, x)
        })),
    }
}

/// How far the truth itself moves when the inputs of `problem` are rounded to f32, measured like
/// a run's error: the f32-input truth against the f64-input truth (for the hump, the two
/// references). An f32 run, exact for its own inputs, is this far from the f64 problem.
pub fn f32_input_rounding(problem: Problem) -> Result<f64, Error> {
    input_rounding(problem, ScalarKind::F32)
}

/// [`f32_input_rounding`] for any scalar.
pub fn input_rounding(problem: Problem, scalar: ScalarKind) -> Result<f64, Error> {
    match problem {
        Problem::Hump => {
            let r32 = &hump_reference(scalar)?.run;
            let r64 = &hump_reference(ScalarKind::F64)?.run;
            let x: Vec<f64> = r32.points.iter().map(|p| p.x).collect();
            let h: Vec<f64> = r32.points.iter().map(|p| p.h).collect();
            Ok(hump_accuracy(&x, &h, r32.summary.upstream_depth, r64).error)
        }
        p => {
            let (a, b) = match p {
                Problem::Overfall => (OVERFALL_BC.0, OVERFALL_TO),
                _ => (0.0, SOLITARY_CHI_MAX),
            };
            let x = steady::linspace::<f64>(a, b, PROFILE_POINTS);
            let y: Vec<f64> = x
                .iter()
                .map(|&v| closed_form(p, scalar, v).unwrap_or(f64::NAN))
                .collect();
            Ok(profile_accuracy(&x, &y, |v| closed_form(p, ScalarKind::F64, v)).error)
        }
    }
}

/// Largest relative error of `y` against `truth(x)`; a point without a truth counts as an
/// infinite error.
fn profile_accuracy(x: &[f64], y: &[f64], truth: impl Fn(f64) -> Option<f64>) -> Accuracy {
    let mut worst = 0.0_f64;
    for (&xi, &yi) in x.iter().zip(y) {
        let e = match truth(xi) {
            Some(t) => ((yi - t) / t).abs(),
            None => f64::INFINITY,
        };
        // NaN (a broken run) must not vanish in max().
        worst = if e.is_nan() {
            f64::INFINITY
        } else {
            worst.max(e)
        };
    }
    if x.is_empty() {
        worst = f64::INFINITY;
    }
    Accuracy {
        error: worst,
        profile_error: worst,
        upstream_error: None,
        range: (
            x.first().copied().unwrap_or(f64::NAN),
            x.last().copied().unwrap_or(f64::NAN),
        ),
        points: x.len(),
    }
}

/// The hump error of a profile (`x`, `h`) with upstream depth `h0` against `reference`
/// (module documentation): both on the same grid of output points, compared for
/// x ≤ [`HUMP_PROFILE_END`] as far as both are valid.
pub fn hump_accuracy(x: &[f64], h: &[f64], h0: f64, reference: &HumpRun) -> Accuracy {
    let h0_ref = reference.summary.upstream_depth;
    let upstream = ((h0 - h0_ref) / h0_ref).abs();
    let mut worst = 0.0_f64;
    let mut points = 0;
    let mut last = f64::NAN;
    for ((&xi, &hi), p) in x.iter().zip(h).zip(&reference.points) {
        if xi > HUMP_PROFILE_END {
            break;
        }
        // The reference carried to the run's abscissa with its own slope (module docs).
        let href = p.h + p.hx * (xi - p.x);
        let e = ((hi - href) / href).abs();
        worst = if e.is_nan() {
            f64::INFINITY
        } else {
            worst.max(e)
        };
        points += 1;
        last = xi;
    }
    // A run or reference that ends before HUMP_PROFILE_END is compared as far as it goes, and
    // `range` says so; one with no valid point has no profile to compare.
    if points == 0 {
        worst = f64::INFINITY;
    }
    let upstream = if upstream.is_nan() {
        f64::INFINITY
    } else {
        upstream
    };
    Accuracy {
        error: worst.max(upstream),
        profile_error: worst,
        upstream_error: Some(upstream),
        range: (x.first().copied().unwrap_or(f64::NAN), last),
        points,
    }
}

/// How far the f64 hump reference is from the solutions at a looser and a tighter tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceCheck {
    /// The reference's rtol.
    pub rtol: f64,
    /// (rtol, difference) for the looser and the tighter neighbour, measured like a run's error.
    pub neighbours: [(f64, Accuracy); 2],
}

/// Compares the f64 hump reference with the solutions at rtol 1e-13 and 1e-15 (the floor of
/// Dormand-Prince in f64 is 4 ε = 8.9e-16), with the hump error measure.
pub fn hump_reference_check() -> Result<ReferenceCheck, Error> {
    let reference = hump_reference(ScalarKind::F64)?;
    let compare = |rtol: f64| -> Result<(f64, Accuracy), Error> {
        let other = hump_reference_at(ScalarKind::F64, rtol)?;
        let x: Vec<f64> = other.run.points.iter().map(|p| p.x).collect();
        let h: Vec<f64> = other.run.points.iter().map(|p| p.h).collect();
        Ok((
            rtol,
            hump_accuracy(&x, &h, other.run.summary.upstream_depth, &reference.run),
        ))
    };
    Ok(ReferenceCheck {
        rtol: reference.rtol,
        neighbours: [compare(1e-13)?, compare(1e-15)?],
    })
}

/// A median run time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Median time of one run (s).
    pub median: f64,
    /// Timed samples taken.
    pub samples: usize,
    /// Runs per sample.
    pub batch: usize,
}

/// Times `case` (module documentation): the median of up to `repeats` samples. Returns the
/// timing and the outcome of the first (untimed) run.
pub fn time_case(case: &Case, repeats: usize) -> Result<(Timing, Outcome), Error> {
    let start = Instant::now();
    let outcome = case.run()?;
    let first = start.elapsed().as_secs_f64().max(1e-9);
    let batch = ((1e-3 / first).ceil() as usize).clamp(1, 1_000_000);
    let sample = first * batch as f64;
    let samples = repeats.min(((CASE_BUDGET / sample) as usize).max(3)).max(1);
    let mut times = Vec::with_capacity(samples);
    for _ in 0..samples {
        let t = Instant::now();
        for _ in 0..batch {
            std::hint::black_box(case.run()?);
        }
        times.push(t.elapsed().as_secs_f64() / batch as f64);
    }
    Ok((
        Timing {
            median: median(&mut times),
            samples,
            batch,
        },
        outcome,
    ))
}

/// One measured case: its error and median time, or why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The case.
    pub case: Case,
    /// The measurement, or the one-line reason the run failed.
    pub result: Result<Measured, String>,
}

/// Error and cost of a case that ran.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// The error against the truth.
    pub accuracy: Accuracy,
    /// The median time.
    pub timing: Timing,
    /// Right-hand-side evaluations of one run.
    pub evaluations: u64,
}

/// Measures every case of the sweep; `done(k, n)` is told after each that k of the n cases
/// are done.
pub fn measure(cases: &[Case], repeats: usize, done: &mut dyn FnMut(usize, usize)) -> Vec<Row> {
    let n = cases.len();
    cases
        .iter()
        .enumerate()
        .map(|(k, case)| {
            let result = time_case(case, repeats)
                .and_then(|(timing, out)| {
                    Ok(Measured {
                        accuracy: accuracy(case, &out)?,
                        timing,
                        evaluations: out.evaluations,
                    })
                })
                .map_err(|e| Failure::from(e).message);
            done(k + 1, n);
            Row {
                case: *case,
                result,
            }
        })
        .collect()
}

/// The summary of one problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// The problem.
    pub problem: Problem,
    /// The fastest case with error ≤ [`TARGET_ERROR`], with its measurement.
    pub fastest: Option<(Case, Measured)>,
    /// The f32 case with the smallest error (the f32 floor), with its measurement.
    pub f32_floor: Option<(Case, Measured)>,
    /// The fixed-point case with the smallest error (the I32F32 floor), with its measurement.
    pub fixed_floor: Option<(Case, Measured)>,
    /// The micromath case with the smallest error (its floor), with its measurement.
    pub micromath_floor: Option<(Case, Measured)>,
}

/// The summary of each problem present in `rows`.
pub fn summarize(rows: &[Row]) -> Vec<Summary> {
    Problem::ALL
        .iter()
        .filter(|p| rows.iter().any(|r| r.case.problem == **p))
        .map(|&problem| {
            let ok = || {
                rows.iter().filter_map(move |r| match &r.result {
                    Ok(m) if r.case.problem == problem => Some((r.case, *m)),
                    _ => None,
                })
            };
            let fastest = ok()
                .filter(|(_, m)| m.accuracy.error <= TARGET_ERROR)
                .min_by(|a, b| a.1.timing.median.total_cmp(&b.1.timing.median));
            let floor = |scalar: ScalarKind| {
                ok().filter(move |(c, _)| c.scalar == scalar)
                    .min_by(|a, b| a.1.accuracy.error.total_cmp(&b.1.accuracy.error))
            };
            Summary {
                problem,
                fastest,
                f32_floor: floor(ScalarKind::F32),
                fixed_floor: floor(ScalarKind::Fixed),
                micromath_floor: floor(ScalarKind::Micromath),
            }
        })
        .collect()
}

fn case_short(case: &Case) -> String {
    format!(
        "{} {} {}",
        method_name(case.method),
        scalar_name(case.scalar),
        case.setting_label()
    )
}

/// The markdown report: the table, the hump's error range and reference check, the summary.
pub fn render_markdown(
    rows: &[Row],
    repeats: usize,
    check: Option<&Result<ReferenceCheck, Error>>,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| problem | method | scalar | setting | error | truth | median time | RHS evaluations |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for row in rows {
        let c = &row.case;
        let (error, time, evals) = match &row.result {
            Ok(m) => (
                format!("{:.2e}", m.accuracy.error),
                format_time(m.timing.median),
                m.evaluations.to_string(),
            ),
            Err(e) => (format!("failed: {e}"), "–".to_string(), "–".to_string()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            c.problem.id(),
            method_name(c.method),
            scalar_name(c.scalar),
            c.setting_label(),
            error,
            c.problem.truth(),
            time,
            evals
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "Error: the largest relative error of the depth over the {PROFILE_POINTS} output points, \
         against the truth for the inputs as the run's scalar represents them (hump: the larger \
         of the relative error of h0 and of h over the compared range). Time: median of up to \
         {repeats} samples (at least 3, no more than fit in {CASE_BUDGET} s per case; a sample \
         is at least 1 ms of runs). Dormand-Prince: atol = rtol/100. RK4: h is the nominal \
         step; the interval is divided evenly."
    );
    let hump_rows: Vec<(&Case, &Measured)> = rows
        .iter()
        .filter(|r| r.case.problem == Problem::Hump)
        .filter_map(|r| r.result.as_ref().ok().map(|m| (&r.case, m)))
        .collect();
    if !hump_rows.is_empty() {
        // The common range, and the runs whose valid profile ends before it.
        let end = |m: &Measured| m.accuracy.range.1;
        let x0 = hump_rows
            .iter()
            .map(|(_, m)| m.accuracy.range.0)
            .fold(f64::INFINITY, f64::min);
        let full = hump_rows
            .iter()
            .map(|(_, m)| end(m))
            .fold(f64::NEG_INFINITY, f64::max);
        let short: Vec<String> = hump_rows
            .iter()
            .filter(|(_, m)| end(m) < full - 1e-6)
            .map(|(c, m)| format!("{} to x = {:.4} m", case_short(c), end(m)))
            .collect();
        let except = if short.is_empty() {
            String::new()
        } else {
            format!(
                "; shorter, as far as their profile is valid: {}",
                short.join(", ")
            )
        };
        let _ = writeln!(
            s,
            "\nHump: h compared at the output points with x ≤ {HUMP_PROFILE_END} m, \
             x ∈ [{x0:.4}, {full:.4}] m{except}. The f32 profiles are valid to x ≈ 0.24 m at best, \
             the I32F32 profiles to x ≈ 0.43 m."
        );
    }
    match check {
        Some(Ok(c)) => {
            let [(r1, a1), (r2, a2)] = c.neighbours;
            let _ = writeln!(
                s,
                "Hump reference: Dormand-Prince f64, rtol = {:e}; against rtol = {r1:e}: h0 differs \
                 by {:.1e}, h by {:.1e}; against rtol = {r2:e}: h0 by {:.1e}, h by {:.1e} (relative).",
                c.rtol,
                a1.upstream_error.unwrap_or(f64::NAN),
                a1.profile_error,
                a2.upstream_error.unwrap_or(f64::NAN),
                a2.profile_error,
            );
        }
        Some(Err(e)) => {
            let _ = writeln!(
                s,
                "Hump reference check failed: {}",
                Failure::from(*e).message
            );
        }
        None => {}
    }
    let _ = writeln!(s, "\nSummary:\n");
    for sum in summarize(rows) {
        let fastest = match sum.fastest {
            Some((c, m)) => format!(
                "fastest to a relative error ≤ {TARGET_ERROR:e}: {} ({:.2e}) in {}",
                case_short(&c),
                m.accuracy.error,
                format_time(m.timing.median)
            ),
            None => format!("no setting reaches a relative error ≤ {TARGET_ERROR:e}"),
        };
        let rounding = match f32_input_rounding(sum.problem) {
            Ok(0.0) => "; the inputs are exact in f32".to_string(),
            Ok(e) => format!("; rounding the inputs to f32 alone moves the truth by {e:.1e}"),
            Err(_) => String::new(),
        };
        let floor = match sum.f32_floor {
            Some((c, m)) => format!(
                "f32 floor {:.2e} ({}{rounding})",
                m.accuracy.error,
                case_short(&c)
            ),
            None => "no f32 run succeeded".to_string(),
        };
        let fixed = match sum.fixed_floor {
            Some((c, m)) => {
                let rounding = match input_rounding(sum.problem, ScalarKind::Fixed) {
                    Ok(0.0) => "; the inputs are exact in I32F32".to_string(),
                    Ok(e) => format!("; rounding the inputs to I32F32 moves the truth by {e:.1e}"),
                    Err(_) => String::new(),
                };
                format!(
                    "; I32F32 floor {:.2e} ({}{rounding})",
                    m.accuracy.error,
                    case_short(&c)
                )
            }
            None => String::new(),
        };
        let micro = match sum.micromath_floor {
            Some((c, m)) => format!(
                "; micromath floor {:.2e} ({}: its sqrt, exp and cos)",
                m.accuracy.error,
                case_short(&c)
            ),
            None => String::new(),
        };
        let _ = writeln!(
            s,
            "- {}: {fastest}; {floor}{fixed}{micro}.",
            sum.problem.title()
        );
    }
    s
}

/// The work-precision diagram of `problem`: error against median run time on logarithmic axes,
/// one series per integrator × scalar (colour: the scalar; solid with circles: RK4 over its steps,
/// dashed with triangles: Dormand-Prince over its tolerances), and the summary's target error
/// dotted. Failed runs and errors of exactly 0 (not drawable on a logarithmic axis) are left out.
pub fn work_precision_chart(rows: &[Row], problem: Problem) -> LineChart {
    let mut chart = LineChart::new(
        format!("{}: error against run time", problem.id()),
        Axis::new("median run time (s)").log(),
        Axis::new(match problem {
            Problem::Hump => "relative error of h0 and h (–)",
            _ => "largest relative error of the depth (–)",
        })
        .log(),
    )
    .subtitle(problem.title())
    .subtitle(format!(
        "against the {}; RK4 over its steps, Dormand-Prince over rtol (atol = rtol/100)",
        problem.truth()
    ))
    .legend(LegendPosition::LowerLeft);
    let (mut t_lo, mut t_hi) = (f64::INFINITY, 0.0_f64);
    for method in [MethodKind::Rk4, MethodKind::Dopri] {
        for (k, scalar) in SCALARS.iter().enumerate() {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| {
                    r.case.problem == problem && r.case.method == method && r.case.scalar == *scalar
                })
                .filter_map(|r| r.result.as_ref().ok())
                .map(|m| (m.timing.median, m.accuracy.error))
                .filter(|&(t, e)| t > 0.0 && e > 0.0 && t.is_finite() && e.is_finite())
                .collect();
            if points.is_empty() {
                continue;
            }
            for &(t, _) in &points {
                t_lo = t_lo.min(t);
                t_hi = t_hi.max(t);
            }
            let label = format!("{} {}", method_name(method), scalar_name(*scalar));
            let color = PALETTE[1 + k];
            chart.push(match method {
                MethodKind::Rk4 => Series::line(label, points, color).with_marker(Marker::Circle),
                MethodKind::Dopri => {
                    Series::dashed(label, points, color).with_marker(Marker::Triangle)
                }
            });
        }
    }
    if t_hi > 0.0 {
        chart.push(
            Series::line(
                format!("target {TARGET_ERROR:e}"),
                vec![(t_lo, TARGET_ERROR), (t_hi, TARGET_ERROR)],
                PALETTE[7],
            )
            .with_line(Line::Dotted),
        );
    }
    chart
}

/// The table as CSV: `problem,method,scalar,setting_kind,setting,error,truth,median_time_s,
/// evaluations,failure` (error and time empty for a failed run).
pub fn render_csv(rows: &[Row]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record([
        "problem",
        "method",
        "scalar",
        "setting_kind",
        "setting",
        "error",
        "truth",
        "median_time_s",
        "evaluations",
        "failure",
    ]);
    for row in rows {
        let c = &row.case;
        let kind = match c.method {
            MethodKind::Rk4 => "step",
            MethodKind::Dopri => "rtol",
        };
        let (error, time, evals, failure) = match &row.result {
            Ok(m) => (
                format!("{:e}", m.accuracy.error),
                format!("{:e}", m.timing.median),
                m.evaluations.to_string(),
                String::new(),
            ),
            Err(e) => (String::new(), String::new(), String::new(), e.clone()),
        };
        let _ = w.write_record([
            c.problem.id(),
            method_name(c.method),
            scalar_name(c.scalar),
            kind,
            &format!("{:e}", c.setting),
            &error,
            c.problem.truth(),
            &time,
            &evals,
            &failure,
        ]);
    }
    w.into_inner().unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::common::HUMP_REFERENCE_RTOL;

    /// Runs `cases` and measures their errors (no timing).
    fn errors(cases: impl Iterator<Item = Case>) -> Vec<(Case, Accuracy)> {
        cases
            .map(|c| {
                let out = c.run().unwrap();
                (c, accuracy(&c, &out).unwrap())
            })
            .collect()
    }

    fn quick(problem: Problem, method: MethodKind, scalar: ScalarKind) -> Vec<(Case, Accuracy)> {
        errors(
            cases(true)
                .into_iter()
                .filter(move |c| c.problem == problem && c.method == method && c.scalar == scalar),
        )
    }

    /// Observed orders of convergence between successive RK4 steps.
    fn orders(runs: &[(Case, Accuracy)]) -> Vec<f64> {
        runs.windows(2)
            .map(|w| {
                let (a, b) = (&w[0], &w[1]);
                (a.1.error / b.1.error).ln() / (a.0.setting / b.0.setting).ln()
            })
            .collect()
    }

    #[test]
    fn rk4_converges_at_order_four_against_the_closed_forms() {
        // RK4 is fourth order, and so is the cubic Hermite interpolant that writes the output
        // points between steps: halving h divides the error by 2⁴. The quick steps 0.04, 0.02,
        // 0.01 are in the asymptotic range of all three problems; ±0.3 allows the remaining
        // higher-order terms (the coarsest pair of the water wave, the steepest, is the farthest).
        for problem in [
            Problem::SolitaryGranular,
            Problem::SolitaryWater,
            Problem::Overfall,
        ] {
            let runs = quick(problem, MethodKind::Rk4, ScalarKind::F64);
            assert_eq!(runs.len(), 3);
            // The errors must be far above the f64 rounding floor (~1e-14) for the order to mean
            // anything.
            assert!(runs.iter().all(|(_, a)| a.error > 1e-12), "{runs:?}");
            for p in orders(&runs) {
                assert!((p - 4.0).abs() < 0.3, "{problem:?}: order {p}, {runs:?}");
            }
        }
    }

    #[test]
    fn hump_rk4_converges_at_order_four_to_the_reference() {
        // The same order against the Dormand-Prince reference: an error in the reference larger
        // than the RK4 errors (1e-8 to 1e-10 here) would flatten the ratios and fail this.
        let runs = quick(Problem::Hump, MethodKind::Rk4, ScalarKind::F64);
        assert_eq!(runs.len(), 3);
        for p in orders(&runs) {
            assert!((p - 4.0).abs() < 0.3, "order {p}, {runs:?}");
        }
    }

    #[test]
    fn dopri_error_falls_with_the_tolerance() {
        for problem in Problem::ALL {
            // f64, rtol 1e-3, 1e-6, 1e-9: the global error of an error-controlled method scales
            // about like rtol (a factor near 1000 per step here). At rtol = 1e-3 the 1-D overfall
            // takes only a handful of steps, far from the asymptotic regime (measured factor 73
            // there, 300 and more elsewhere), so at least 30 per step.
            let runs = quick(problem, MethodKind::Dopri, ScalarKind::F64);
            assert_eq!(runs.len(), 3);
            for w in runs.windows(2) {
                assert!(
                    w[1].1.error < w[0].1.error / 30.0,
                    "{problem:?}: {:?}",
                    runs
                );
            }
            // f32, rtol 1e-3 and 1e-5: a factor 100 in rtol with the f32 rounding (1e-7) still
            // below both errors; at least 10.
            let runs = quick(problem, MethodKind::Dopri, ScalarKind::F32);
            assert_eq!(runs.len(), 2);
            assert!(
                runs[1].1.error < runs[0].1.error / 10.0,
                "{problem:?}: {runs:?}"
            );
        }
    }

    #[test]
    fn the_hump_reference_is_converged() {
        // The reference (rtol 1e-14) against rtol 1e-13 and 1e-15: converged to well below the
        // smallest error the sweep reports for a run (~3e-14 relative in h is the profile's
        // rounding floor; 1e-12 is the agreement the report claims).
        let check = hump_reference_check().unwrap();
        assert_eq!(check.rtol, HUMP_REFERENCE_RTOL);
        for (rtol, a) in check.neighbours {
            assert!(a.error < 1e-12, "rtol {rtol}: {a:?}");
            // The comparison covers the whole range up to HUMP_PROFILE_END (within one output
            // spacing, 2.17/400 m).
            assert!(a.range.1 > HUMP_PROFILE_END - 2.2 / 400.0, "{a:?}");
        }
        // Both references are valid past the compared range.
        for scalar in [ScalarKind::F64, ScalarKind::F32] {
            let r = hump_reference(scalar).unwrap();
            assert!(r.run.summary.x_valid > HUMP_PROFILE_END, "{scalar:?}");
        }
    }

    #[test]
    fn the_error_measure_sees_a_known_perturbation() {
        // A closed-form profile scaled by (1 + 1e-5) has a relative error of exactly 1e-5.
        let case = Case {
            problem: Problem::SolitaryGranular,
            method: MethodKind::Rk4,
            scalar: ScalarKind::F64,
            setting: 0.01,
        };
        let x = steady::linspace::<f64>(0.0, SOLITARY_CHI_MAX, PROFILE_POINTS);
        let y = x
            .iter()
            .map(|&c| exact::solitary(1.5, 5.0 / 3.0, 3.0, c) * (1.0 + 1e-5))
            .collect();
        let out = Outcome {
            x,
            y,
            upstream_depth: None,
            evaluations: 0,
        };
        let a = accuracy(&case, &out).unwrap();
        // K of eq. (68) for 30° is 5/3 to rounding (1 + sin²φ)/(1 − sin²φ) = 1.25/0.75.
        assert!((a.error - 1e-5).abs() < 1e-12, "{a:?}");
        assert_eq!(a.points, PROFILE_POINTS);
        // A broken run (NaN) is an infinite error, not a small one.
        let mut bad = out.clone();
        bad.y[7] = f64::NAN;
        assert_eq!(accuracy(&case, &bad).unwrap().error, f64::INFINITY);
    }

    fn measured(error: f64, median: f64) -> Result<Measured, String> {
        Ok(Measured {
            accuracy: Accuracy {
                error,
                profile_error: error,
                upstream_error: None,
                range: (0.0, 1.0),
                points: 2,
            },
            timing: Timing {
                median,
                samples: 3,
                batch: 1,
            },
            evaluations: 10,
        })
    }

    #[test]
    fn the_summary_picks_the_fastest_setting_under_the_target_and_the_f32_floor() {
        let case = |method, scalar, setting| Case {
            problem: Problem::Overfall,
            method,
            scalar,
            setting,
        };
        let rows = vec![
            // Fast but not accurate enough.
            Row {
                case: case(MethodKind::Dopri, ScalarKind::F64, 1e-3),
                result: measured(2e-6, 1e-6),
            },
            // Accurate, slower than the next.
            Row {
                case: case(MethodKind::Rk4, ScalarKind::F64, 0.01),
                result: measured(1e-9, 5e-6),
            },
            // Accurate and the fastest of those, in f32.
            Row {
                case: case(MethodKind::Rk4, ScalarKind::F32, 0.05),
                result: measured(9e-7, 3e-6),
            },
            Row {
                case: case(MethodKind::Dopri, ScalarKind::F32, 1e-5),
                result: measured(4e-7, 4e-6),
            },
            Row {
                case: case(MethodKind::Dopri, ScalarKind::F32, 5e-7),
                result: Err("failed".to_string()),
            },
        ];
        let s = summarize(&rows);
        assert_eq!(s.len(), 1);
        let (fast, m) = s[0].fastest.unwrap();
        assert_eq!(
            (fast.method, fast.scalar, fast.setting),
            (MethodKind::Rk4, ScalarKind::F32, 0.05)
        );
        assert_eq!(m.timing.median, 3e-6);
        let (floor, m) = s[0].f32_floor.unwrap();
        assert_eq!(floor.setting, 1e-5);
        assert_eq!(m.accuracy.error, 4e-7);
        // The failed row is in the table, and the CSV has one record per row.
        let md = render_markdown(&rows, 3, None);
        assert!(md.contains("failed: failed"));
        assert_eq!(
            md.lines().filter(|l| l.starts_with("| overfall")).count(),
            5
        );
        let csv = String::from_utf8(render_csv(&rows)).unwrap();
        assert_eq!(csv.lines().count(), 6);
    }
}
