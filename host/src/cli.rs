//! The command line: `talus <command> [flags]`, as `SPEC.md` fixes it.

use crate::steady::HumpModel;
use crate::steady::numerics::Numerics;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Talus: nonhydrostatic (Boussinesq-type) granular flow, after Castro-Orgaz et al. (2015).
#[derive(Debug, Parser)]
#[command(name = "talus", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solitary (translation) wave, eq. (66): CSV `chi,y` with χ = x/x0, y = h/h0.
    Solitary(SolitaryArgs),
    /// Free overfall with critical approach, eq. (70): CSV `s,y` with s = x/h_c, y = h/h_c.
    Overfall(OverfallArgs),
    /// Steady flow over a Gaussian hump, eqs. (74)-(75): CSV `x,zb,h,eta,pb` in metres.
    Hump(HumpArgs),
    /// Redraws the paper's Figures 2 to 6 and a table of the key numbers into a directory.
    Paper(crate::report::paper::PaperArgs),
    /// Error against run time of the steady problems (integrators, tolerances, scalars).
    Report(crate::report::ReportArgs),
    /// Prints a canonical scene as TOML, or lists them with --list.
    Case(crate::scene::cases::CaseArgs),
    /// Runs a scene: writes summary.json, probes.csv, final.csv, max_depth.asc, final_depth.asc and
    /// a map into the output directory.
    Run(crate::simulate::RunArgs),
    /// Replays recorded gauge readings (CSV t,depth,velocity) through the station loop: per
    /// reading its flag, the prediction at the target and the warning level.
    Replay(crate::replay::ReplayArgs),
    /// Writes a scene as a Rust module for a firmware build: terrain and initial state as
    /// constant tables, the physics as types.
    ExportFirmware(crate::export::ExportArgs),
}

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
