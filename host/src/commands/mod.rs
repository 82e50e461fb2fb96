//! The commands of `talus`: [`cli`] defines the command line (clap), [`dispatch`] runs a parsed
//! one. A command's code is in its module here, except for `talus paper` and `talus report`,
//! which are the figures' and the reports' own:
//!
//! | command | module |
//! |---|---|
//! | `solitary`, `overfall`, `hump` | [`steady`] |
//! | `paper` | [`crate::report::paper`] |
//! | `report` | [`crate::report`] |
//! | `case` | [`case`]; `case --reference` renders [`mod@reference`] |
//! | `run` | [`run`] |
//! | `replay` | [`replay`] |
//! | `export-firmware` | [`export`] |
//! | `export-station` | [`export_station`] |
//! | `sweep` | [`sweep`] (the plan and the reduction: [`crate::sweep`]) |
//!
//! The flags of a command are defined next to its code and gathered by [`cli`].

pub mod case;
pub mod cli;
pub mod export;
pub mod export_station;
pub mod reference;
pub mod replay;
pub mod run;
pub mod steady;
pub mod sweep;

use crate::failure::Failure;
use crate::report;
use cli::{Cli, Command};

/// Runs a parsed command line.
pub fn dispatch(cli: &Cli) -> Result<(), Failure> {
    match &cli.command {
        Command::Solitary(a) => steady::solitary(a),
        Command::Overfall(a) => steady::overfall(a),
        Command::Hump(a) => steady::hump(a),
        Command::Paper(a) => report::paper::run(a),
        Command::Report(a) => report::run(a),
        Command::Case(a) => case::run(a),
        Command::Run(a) => run::run(a),
        Command::Replay(a) => replay::run_command(a),
        Command::ExportFirmware(a) => export::run(a),
        Command::ExportStation(a) => export_station::run(a),
        Command::Sweep(a) => sweep::run(a),
    }
}
