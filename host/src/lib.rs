//! # Talus on the host
//!
//! The `talus` command line and everything a workstation adds to the kernel: storage (`Vec`),
//! run-time choice of integrator and scalar, CSV/JSON output written whole or not at all, the
//! laboratory data, figures and reports. The physics is the kernel's ([`talus_kernel`]); nothing
//! here re-implements a formula.
//!
//! # The folders, from the ground up
//!
//! | module | role |
//! |---|---|
//! | [`failure`] | exit statuses and one-line messages |
//! | [`io`] | files in and out |
//! | [`io::output`] | atomic files, CSV tables |
//! | [`io::raster`] | rasters and their CRS; ESRI ASCII grids: DEMs in, depth maps out |
//! | [`io::geotiff`] | GeoTIFF rasters in and out, with their GeoKeys |
//! | [`io::data`] | embedded laboratory data and comparisons |
//! | [`io::plot`] | figure helpers: axes, lines, points, the embedded font |
//! | [`io::maps`] | PNG maps: maximum depth over a hillshade |
//! | [`progress`] | progress of a long command on stderr: a bar or lines, an ETA, `--quiet` |
//! | [`fv`] | the full 2-D solver: the kernel's finite-volume operations on `Vec` storage, all cores |
//! | [`steady`] | the kernel's steady solvers with `Vec` storage, in f64 or f32 |
//! | [`steady::numerics`] | run-time choice of method and scalar |
//! | [`scene`] | scene files (TOML): terrain, material, release, boundaries, numerics, run |
//! | [`scene::cases`] | the canonical scenes of the tests (`talus case` prints them) |
//! | [`simulate`] | an unsteady run: the step loop and what it records |
//! | [`simulate::outputs`] | a run's output files: summary, probes, final state, rasters, map |
//! | [`simulate::checkpoint`] | a run's whole state in `checkpoint.bin`, for `talus run --resume` |
//! | [`report`] | `talus report`: its topics, and `talus report all` |
//! | [`report::common`] | what several topics share: scalars and their names, times, the hump reference |
//! | [`report::ode`] | topic `ode`: error against run time of the steady problems |
//! | [`report::fv`] | topic `fv`: error against run time of the 2-D step |
//! | [`report::scalar`] | topic `scalar`: the scalar backends |
//! | [`report::stability`] | topic `stability`: the stability matrix on stiff and extreme cases |
//! | [`report::lab`] | topic `lab`: the dispersive laboratory cases (Dingemans's bar, Synolakis's beach) |
//! | [`report::kernel_host`] | the kernel's grid against the host's (`talus report all`) |
//! | [`report::paper`] | `talus paper`: the paper's figures |
//! | [`sweep`] | ensembles: sweep plans, members, probability and quantile maps |
//! | [`commands`] | the commands: dispatch of a parsed command line |
//! | [`commands::cli`] | the command-line interface (clap) |
//! | [`commands::steady`] | `talus solitary`, `overfall`, `hump` |
//! | [`commands::case`] | `talus case`: prints a canonical scene |
//! | [`commands::run`] | `talus run`: a scene run and its outputs written |
//! | [`commands::replay`] | `talus replay`: recorded gauge readings through the kernel's station loop |
//! | [`commands::export`] | `talus export-firmware`: a scene as a Rust module for a firmware build |
//! | [`commands::export_station`] | `talus export-station`: a station file as a Rust module for a station's firmware |
//! | [`commands::sweep`] | `talus sweep`: a sweep plan's members on the local cores, reduced to maps |
//!
//! # Who may import whom
//!
//! Every import runs down the layers; nothing imports a folder above it, so there is no import
//! loop between folders.
//!
//! | folder | may import |
//! |---|---|
//! | `failure` | nothing |
//! | `io` | failure |
//! | `progress` | nothing of the crate |
//! | `fv` | nothing of the crate |
//! | `steady` | failure, io |
//! | `scene` | fv, io, failure |
//! | `simulate` | scene, fv, io, progress, failure |
//! | `report` | simulate, scene, steady, fv, io, progress, failure |
//! | `sweep` | simulate, scene, io, failure |
//! | `commands` | everything |
//! | `lib.rs` | commands (and failure, for the type of [`run`]) |
//!
//! Inside a folder the files import each other without a loop too: `report/mod.rs` and
//! `commands/mod.rs` import their files and are imported by none of them (the topics share
//! [`report::common`], not the dispatcher; a command's flags live next to its code and
//! [`commands::cli`] gathers them); `scene/cases.rs` and `simulate/outputs.rs` import their
//! `mod.rs`, which does not import them.

pub mod commands;
pub mod failure;
pub mod fv;
pub mod io;
pub mod progress;
pub mod report;
pub mod scene;
pub mod simulate;
pub mod steady;
pub mod sweep;

use commands::cli::Cli;
use failure::Failure;

/// Runs a parsed command line ([`commands::dispatch`]).
pub fn run(cli: &Cli) -> Result<(), Failure> {
    commands::dispatch(cli)
}
