//! The command line: `talus <command> [flags]`, as the README's "Command line" section states it.

use clap::{Parser, Subcommand};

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
    Solitary(crate::commands::steady::SolitaryArgs),
    /// Free overfall with critical approach, eq. (70): CSV `s,y` with s = x/h_c, y = h/h_c.
    Overfall(crate::commands::steady::OverfallArgs),
    /// Steady flow over a Gaussian hump, eqs. (74)-(75): CSV `x,zb,h,eta,pb` in metres.
    Hump(crate::commands::steady::HumpArgs),
    /// Redraws the paper's Figures 2 to 6 and a table of the key numbers into a directory.
    Paper(crate::report::paper::PaperArgs),
    /// Error against run time of the steady problems (integrators, tolerances, scalars).
    Report(crate::report::ReportArgs),
    /// Prints a canonical scene as TOML, or lists them with --list.
    Case(crate::commands::case::CaseArgs),
    /// Runs a scene: writes summary.json, probes.csv, final.csv, the peak depth, speed, impact and
    /// basal pressure and arrival-time rasters and final_depth (.tif with the DEM's GeoKeys for a
    /// GeoTIFF DEM, else .asc with the DEM's .prj) and maps into the output directory; or, with
    /// --resume DIR, continues a stopped run from its checkpoint.
    Run(crate::commands::run::RunArgs),
    /// Replays recorded gauge readings (CSV t,depth,velocity) through the station loop: per
    /// reading its flag, the prediction at the target and the warning level.
    Replay(crate::commands::replay::ReplayArgs),
    /// Writes a scene as a Rust module for a firmware build: terrain and initial state as
    /// constant tables, the physics as types.
    ExportFirmware(crate::commands::export::ExportArgs),
    /// Writes a station file as a Rust module for a station's firmware: the surveyed channel as
    /// a constant table, the physics as types, the gauge, forecast and warnings in `station()`.
    ExportStation(crate::commands::export_station::ExportStationArgs),
    /// Runs the members of a sweep plan (a base scene with keys varied) on the local cores and
    /// writes members.csv, probability-of-exceedance and quantile maps of the peak depth, speed
    /// and pressure, and sweep.json into the output directory; --example prints a plan.
    Sweep(crate::commands::sweep::SweepArgs),
}
