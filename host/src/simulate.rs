//! `talus run SCENE --out DIR`: an unsteady run and its outputs (to be written).

use crate::failure::Failure;
use clap::Args;
use std::path::PathBuf;

/// Flags of `talus run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// The scene file (TOML; `talus case NAME` prints one).
    pub scene: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// `talus run`.
pub fn run(_a: &RunArgs) -> Result<(), Failure> {
    Err(Failure::io("talus run: not yet implemented"))
}
