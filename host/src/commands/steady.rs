//! The steady commands: `talus solitary`, `talus overfall`, `talus hump`.
//!
//! Each validates its inputs through the kernel's validated types, computes the whole result,
//! renders it in memory and only then writes it (see [`crate::io::output`]).

use crate::failure::Failure;
use crate::io::output::{Table, emit, write_all_atomic, write_atomic};
use crate::steady::numerics::{Numerics, ScalarKind};
use crate::steady::{self, HumpInputs, HumpModel, HumpRun, Profile};
use clap::Args;
use std::path::PathBuf;

/// Flags of `talus solitary`.
#[derive(Debug, Clone, Args)]
pub struct SolitaryArgs {
    /// Undisturbed Froude number F0 = q (g h0³)^(-1/2); a wave needs F0 > 1 and F0² > K.
    #[arg(long, allow_hyphen_values = true)]
    pub froude: f64,
    /// Earth pressure coefficient K (1 for water; 1.667 for φ_int = φ_bed = 30°).
    #[arg(long, allow_hyphen_values = true)]
    pub k: f64,
    /// Dispersion coefficient α: 3 for the paper's theory, 4 for Denlinger & Iverson.
    #[arg(long, allow_hyphen_values = true)]
    pub alpha: f64,
    /// End of the profile, χ = x/x0 (it starts at the crest, χ = 0).
    #[arg(long, default_value_t = 4.0, allow_hyphen_values = true)]
    pub chi_max: f64,
    /// Number of output points.
    #[arg(long, default_value_t = 201, allow_hyphen_values = true)]
    pub points: usize,
    /// Output CSV (stdout if absent).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Integrator and scalar.
    #[command(flatten)]
    pub numerics: Numerics,
}

/// Flags of `talus overfall`.
#[derive(Debug, Clone, Args)]
pub struct OverfallArgs {
    /// Earth pressure coefficient K (active, K < 1, approaching a fall).
    #[arg(long, allow_hyphen_values = true)]
    pub k: f64,
    /// Dispersion coefficient α: 3 for the paper's theory, 4 for Denlinger & Iverson.
    #[arg(long, allow_hyphen_values = true)]
    pub alpha: f64,
    /// Boundary point S,Y: y(S) = Y, with s = x/h_c and y = h/h_c (the paper: -3.5,0.958).
    #[arg(long, value_parser = parse_pair, allow_hyphen_values = true)]
    pub bc: (f64, f64),
    /// End of the profile, s = x/h_c (the brink is at 0).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub to: f64,
    /// Number of output points.
    #[arg(long, default_value_t = 201, allow_hyphen_values = true)]
    pub points: usize,
    /// Output CSV (stdout if absent).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Integrator and scalar.
    #[command(flatten)]
    pub numerics: Numerics,
}

/// Flags of `talus hump`; the defaults are the Sivakumaran et al. (1983) case of Figure 6.
#[derive(Debug, Clone, Args)]
pub struct HumpArgs {
    /// Discharge per unit width q (m²/s).
    #[arg(long, default_value_t = talus_kernel::flow::SIVAKUMARAN_Q, allow_hyphen_values = true)]
    pub q: f64,
    /// Hump amplitude a (m): z_b = a exp(-½ (x/σ)²).
    #[arg(long, default_value_t = talus_kernel::bed::SIVAKUMARAN_AMPLITUDE, allow_hyphen_values = true)]
    pub amplitude: f64,
    /// Hump width σ (m).
    #[arg(long, default_value_t = talus_kernel::bed::SIVAKUMARAN_SIGMA, allow_hyphen_values = true)]
    pub sigma: f64,
    /// Theory.
    #[arg(long, value_enum, default_value_t = HumpModel::Boussinesq)]
    pub model: HumpModel,
    /// Earth pressure coefficient K (1 for water).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub k: f64,
    /// Dispersion coefficient α (3: the paper's theory; 4: Denlinger & Iverson).
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    pub alpha: f64,
    /// Gravity g (m/s²).
    #[arg(long, default_value_t = talus_kernel::flow::G, allow_hyphen_values = true)]
    pub g: f64,
    /// Start of the domain (m); default 10 h_c upstream of the crest, h_c = (q²/g)^(1/3).
    #[arg(long, allow_hyphen_values = true)]
    pub x_start: Option<f64>,
    /// End of the domain (m); default 10 h_c downstream. The profile stops earlier where the
    /// precision of the scalar runs out (the summary's `x_valid`).
    #[arg(long, allow_hyphen_values = true)]
    pub x_end: Option<f64>,
    /// Number of output points over [x-start, x-end].
    #[arg(long, default_value_t = 401, allow_hyphen_values = true)]
    pub points: usize,
    /// Output CSV (stdout if absent).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// JSON summary: upstream_depth, crest_depth, crest_bed_pressure_head and more (m).
    #[arg(long)]
    pub summary: Option<PathBuf>,
    /// Integrator and scalar.
    #[command(flatten)]
    pub numerics: Numerics,
}

/// Parses `A,B` into two numbers.
pub fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("expected S,Y (two numbers separated by a comma), got '{s}'"))?;
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|e| format!("'{t}' is not a number: {e}"))
    };
    Ok((num(a)?, num(b)?))
}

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
    if s.separated_points > 0 {
        eprintln!(
            "warning: the bed pressure head is negative at {} of {} points (least p_b = {:.5e} m at x = {:.4} m): the flow separates from the bed there, and eqs. (74)-(75) do not describe it (summary: separated_points)",
            s.separated_points,
            run.points.len(),
            s.min_bed_pressure_head,
            s.x_min_bed_pressure_head
        );
    }
    if s.x_valid < s.x_end {
        eprintln!(
            "note: the profile is reported to x = {:.4} m, where the two bracketing shots part (the precision limit of {}); requested x_end = {:.4} m",
            s.x_valid, s.scalar, s.x_end
        );
    }
    Ok(())
}
