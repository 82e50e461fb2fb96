//! # Talus on the host
//!
//! The `talus` command line and everything a workstation adds to the kernel: storage (`Vec`),
//! run-time choice of integrator and scalar, CSV/JSON output written whole or not at all, the
//! laboratory data, figures and reports. The physics is the kernel's ([`talus_kernel`]); nothing
//! here re-implements a formula.
//!
//! | module | role |
//! |---|---|
//! | [`cli`] | the command-line interface (clap) |
//! | [`commands`] | `solitary`, `overfall`, `hump` |
//! | [`steady`] | the kernel's steady solvers with `Vec` storage, in f64 or f32 |
//! | [`steady::numerics`] | run-time choice of method and scalar |
//! | [`fv`] | the full 2-D solver: the kernel's finite-volume operations on `Vec` storage, all cores |
//! | [`io::output`] | atomic files, CSV tables |
//! | [`failure`] | exit statuses and one-line messages |
//! | [`export`] | `talus export-firmware`: a scene as a Rust module for a firmware build |
//! | [`io::data`] | embedded laboratory data and comparisons |
//! | [`paper`] | `talus paper`: the paper's figures |
//! | [`io::plot`] | figure helpers: axes, lines, points, the embedded font |
//! | [`report`] | `talus report`: error against run time |
//! | [`scene`] | scene files (TOML): terrain, material, release, boundaries, numerics, run |
//! | [`io::raster`] | ESRI ASCII grids: DEMs in, depth maps out |
//! | [`scene::cases`] | `talus case`: the canonical scenes of the tests |
//! | [`simulate`] | `talus run`: an unsteady run and its outputs |
//! | [`io::maps`] | PNG maps: maximum depth over a hillshade |
//! | [`replay`] | `talus replay`: recorded gauge readings through the kernel's station loop |

pub mod cli;
pub mod commands;
pub mod export;
pub mod failure;
pub mod fv;
pub mod io;
pub mod replay;
pub mod report;
pub mod scene;
pub mod simulate;
pub mod steady;

use cli::{Cli, Command};
use failure::Failure;

/// Runs a parsed command line.
pub fn run(cli: &Cli) -> Result<(), Failure> {
    match &cli.command {
        Command::Solitary(a) => commands::solitary(a),
        Command::Overfall(a) => commands::overfall(a),
        Command::Hump(a) => commands::hump(a),
        Command::Paper(a) => report::paper::run(a),
        Command::Report(a) => report::run(a),
        Command::Case(a) => scene::cases::run(a),
        Command::Run(a) => simulate::run(a),
        Command::Replay(a) => replay::run_command(a),
        Command::ExportFirmware(a) => export::run(a),
    }
}
