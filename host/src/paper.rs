//! `talus paper --out DIR`: the paper's Figures 2 to 6 redrawn from the code (to be written).

use crate::failure::Failure;
use clap::Args;
use std::path::PathBuf;

/// Flags of `talus paper`.
#[derive(Debug, Clone, Args)]
pub struct PaperArgs {
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// `talus paper`.
pub fn run(_args: &PaperArgs) -> Result<(), Failure> {
    Err(Failure::io("talus paper: not yet implemented"))
}
