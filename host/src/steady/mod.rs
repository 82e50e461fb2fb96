//! The steady problems on the host: the kernel's solvers with `Vec` storage, in f64 or f32.
//!
//! These functions add storage and conversion, nothing else: every formula is the kernel's. They
//! are what the commands, the figures, the reports, the benchmarks and the tests call.

pub mod numerics;

use crate::steady::numerics::AnyMethod;
use serde::Serialize;
use talus_kernel::bed::GaussianHump;
use talus_kernel::flow::{G, SteadyFlow};
use talus_kernel::ode::Method;
use talus_kernel::steady::{
    HumpPoint, HumpProblem, Overfall, ProfileStats, Shooting, SolitaryWave,
};
use talus_kernel::{Error, Real, limits};

/// `n` evenly spaced abscissae from `a` to `b` inclusive (n ≥ 2), in the scalar `T`.
pub fn linspace<T: Real>(a: f64, b: f64, n: usize) -> Vec<T> {
    let n = n.max(2);
    (0..n)
        .map(|i| {
            let x = if i + 1 == n {
                b
            } else {
                a + (b - a) * i as f64 / (n - 1) as f64
            };
            T::from_f64(x)
        })
        .collect()
}

/// Checks a point count given on the command line ([`limits::POINTS`]).
pub fn check_points(points: usize) -> Result<usize, Error> {
    limits::POINTS.check_count("points", points)
}

/// A dimensionless profile: abscissae, depths and the integrator's statistics.
#[derive(Debug, Clone)]
pub struct Profile {
    /// χ or ς.
    pub x: Vec<f64>,
    /// y = h/h0 or h/h_c.
    pub y: Vec<f64>,
    /// Steps and evaluations.
    pub stats: ProfileStats,
}

/// Eq. (66): the solitary wave from the crest to `chi_max` at `points` abscissae.
pub fn solitary<T: Real, M: Method<T>>(
    froude: f64,
    k: f64,
    alpha: f64,
    chi_max: f64,
    points: usize,
    method: &M,
) -> Result<Profile, Error> {
    let wave = SolitaryWave::new(T::from_f64(froude), T::from_f64(k), T::from_f64(alpha))?;
    limits::CHI_MAX.check("chi_max", chi_max)?;
    let chi = linspace::<T>(0.0, chi_max, check_points(points)?);
    let mut y = vec![T::ZERO; chi.len()];
    let stats = wave.profile(method, &chi, &mut y)?;
    Ok(Profile {
        x: chi.iter().map(|v| v.to_f64()).collect(),
        y: y.iter().map(|v| v.to_f64()).collect(),
        stats,
    })
}

/// Eq. (70): the overfall from the boundary point (`bc_s`, `bc_y`) to `to` at `points` abscissae.
pub fn overfall<T: Real, M: Method<T>>(
    k: f64,
    alpha: f64,
    bc_s: f64,
    bc_y: f64,
    to: f64,
    points: usize,
    method: &M,
) -> Result<Profile, Error> {
    let fall = Overfall::new(
        T::from_f64(k),
        T::from_f64(alpha),
        T::from_f64(bc_s),
        T::from_f64(bc_y),
    )?;
    if !to.is_finite() || to.abs() > 1e4 {
        return Err(Error::invalid("to", to, "-1e4 <= to <= 1e4"));
    }
    let s = linspace::<T>(bc_s, to, check_points(points)?);
    let mut y = vec![T::ZERO; s.len()];
    let stats = fall.profile(method, &s, &mut y)?;
    Ok(Profile {
        x: s.iter().map(|v| v.to_f64()).collect(),
        y: y.iter().map(|v| v.to_f64()).collect(),
        stats,
    })
}

/// The theory a hump run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HumpModel {
    /// The Boussinesq theory, eqs. (74)-(75), by shooting.
    Boussinesq,
    /// The hydrostatic Saint-Venant theory of the same flow.
    SaintVenant,
}

/// Inputs of a hump run (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HumpInputs {
    /// Discharge per unit width (m²/s).
    pub q: f64,
    /// Hump amplitude a (m).
    pub amplitude: f64,
    /// Hump width σ (m).
    pub sigma: f64,
    /// Earth pressure coefficient.
    pub k: f64,
    /// Dispersion coefficient.
    pub alpha: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Start of the domain (m); `None`: 10 h_c upstream of the crest.
    pub x_start: Option<f64>,
    /// End of the domain (m); `None`: 10 h_c downstream.
    pub x_end: Option<f64>,
    /// Output points.
    pub points: usize,
}

impl Default for HumpInputs {
    /// The Sivakumaran et al. (1983) case of Figure 6.
    fn default() -> Self {
        HumpInputs {
            q: talus_kernel::flow::SIVAKUMARAN_Q,
            amplitude: talus_kernel::bed::SIVAKUMARAN_AMPLITUDE,
            sigma: talus_kernel::bed::SIVAKUMARAN_SIGMA,
            k: 1.0,
            alpha: 3.0,
            g: G,
            x_start: None,
            x_end: None,
            points: 401,
        }
    }
}

impl HumpInputs {
    /// h_c = (q²/g)^(1/3) (m), the length scale of eq. (69).
    pub fn critical_depth(&self) -> f64 {
        (self.q * self.q / self.g).cbrt()
    }
}

/// A solved hump flow.
#[derive(Debug, Clone)]
pub struct HumpRun {
    /// The profile, only as far as it is valid.
    pub points: Vec<HumpPoint<f64>>,
    /// The key numbers.
    pub summary: HumpSummary,
}

/// The key numbers of a hump run (the JSON summary of `talus hump`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HumpSummary {
    /// Theory used.
    pub model: HumpModel,
    /// Scalar type the kernel computed in.
    pub scalar: &'static str,
    /// Inputs.
    pub inputs: HumpInputs,
    /// h_c = (q²/g)^(1/3) (m).
    pub critical_depth: f64,
    /// Upstream depth at x_start (m).
    pub upstream_depth: f64,
    /// Depth at the crest (m).
    pub crest_depth: f64,
    /// Bed pressure head at the crest (m).
    pub crest_bed_pressure_head: f64,
    /// Free-surface elevation at the crest (m).
    pub crest_eta: f64,
    /// Domain start (m).
    pub x_start: f64,
    /// Requested domain end (m).
    pub x_end: f64,
    /// Last abscissa of the reported profile (m).
    pub x_valid: f64,
    /// Shooting residual: width of the final bracket of h0 (m); 0 for Saint-Venant.
    pub residual: f64,
    /// Shots taken (0 for Saint-Venant).
    pub shots: usize,
    /// Right-hand-side evaluations (0 for Saint-Venant).
    pub evaluations: u64,
    /// Specific energy of the Saint-Venant solution (m); `null` for Boussinesq.
    pub energy: Option<f64>,
    /// The least bed pressure head p_b of the reported profile (m), eq. (75).
    pub min_bed_pressure_head: f64,
    /// Where p_b is least (m).
    pub x_min_bed_pressure_head: f64,
    /// Points of the profile where p_b < 0: the bed would have to pull the flow down, so the flow
    /// separates from the bed there and the theory of eqs. (74)-(75), which keeps it attached,
    /// does not describe it (0 for a valid profile).
    pub separated_points: usize,
}

/// The least p_b of `points`, where it is, and how many points have p_b < 0 (the flow
/// separates from the bed there).
pub fn bed_separation(points: &[HumpPoint<f64>]) -> (f64, f64, usize) {
    let (mut least, mut at) = (f64::INFINITY, f64::NAN);
    for p in points {
        if p.pb < least {
            (least, at) = (p.pb, p.x);
        }
    }
    (least, at, points.iter().filter(|p| p.pb < 0.0).count())
}

fn point_to_f64<T: Real>(p: &HumpPoint<T>) -> HumpPoint<f64> {
    HumpPoint {
        x: p.x.to_f64(),
        zb: p.zb.to_f64(),
        h: p.h.to_f64(),
        hx: p.hx.to_f64(),
        hxx: p.hxx.to_f64(),
        eta: p.eta.to_f64(),
        pb: p.pb.to_f64(),
        m: p.m.to_f64(),
    }
}

/// Solves the hump flow with `model` in the scalar `T`.
pub fn hump<T: Real>(
    inputs: &HumpInputs,
    model: HumpModel,
    method: &AnyMethod<T>,
) -> Result<HumpRun, Error> {
    let flow = SteadyFlow::new(
        T::from_f64(inputs.q),
        T::from_f64(inputs.g),
        T::from_f64(inputs.k),
        T::from_f64(inputs.alpha),
    )?;
    let bed = GaussianHump::new(T::from_f64(inputs.amplitude), T::from_f64(inputs.sigma))?;
    let hc = inputs.critical_depth();
    let x_start = inputs.x_start.unwrap_or(-10.0 * hc);
    let x_end = inputs.x_end.unwrap_or(10.0 * hc);
    let problem = HumpProblem::new(flow, bed, T::from_f64(x_start), T::from_f64(x_end))?;
    let xs = linspace::<T>(x_start, x_end, check_points(inputs.points)?);
    let mut out = vec![HumpPoint::<T>::default(); xs.len()];
    let summary_base = |upstream: T, crest: &HumpPoint<T>, x_valid: f64| HumpSummary {
        model,
        scalar: T::NAME,
        inputs: *inputs,
        critical_depth: hc,
        upstream_depth: upstream.to_f64(),
        crest_depth: crest.h.to_f64(),
        crest_bed_pressure_head: crest.pb.to_f64(),
        crest_eta: crest.eta.to_f64(),
        x_start,
        x_end,
        x_valid,
        residual: 0.0,
        shots: 0,
        evaluations: 0,
        energy: None,
        min_bed_pressure_head: f64::NAN,
        x_min_bed_pressure_head: f64::NAN,
        separated_points: 0,
    };
    let with_separation = |points: Vec<HumpPoint<f64>>, mut summary: HumpSummary| {
        (
            summary.min_bed_pressure_head,
            summary.x_min_bed_pressure_head,
            summary.separated_points,
        ) = bed_separation(&points);
        HumpRun { points, summary }
    };
    match model {
        HumpModel::Boussinesq => {
            let sol = problem.solve_boussinesq(method, &Shooting::default(), &xs, &mut out)?;
            let points = out[..sol.valid].iter().map(point_to_f64).collect();
            let mut summary = summary_base(sol.upstream_depth, &sol.crest, sol.x_valid.to_f64());
            summary.residual = sol.residual.to_f64();
            summary.shots = sol.shots.len();
            summary.evaluations = sol.evaluations;
            Ok(with_separation(points, summary))
        }
        HumpModel::SaintVenant => {
            let sol = problem.solve_saint_venant(&xs, &mut out)?;
            let points = out.iter().map(point_to_f64).collect();
            let mut summary = summary_base(sol.upstream_depth, &sol.crest, x_end);
            summary.energy = Some(sol.energy.to_f64());
            Ok(with_separation(points, summary))
        }
    }
}
