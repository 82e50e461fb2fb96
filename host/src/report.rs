//! `talus report ode`: error against run time of the steady problems (to be written).

use crate::failure::Failure;
use clap::Args;

/// Flags of `talus report`.
#[derive(Debug, Clone, Args)]
pub struct ReportArgs {
    /// Which report.
    pub topic: String,
}

/// `talus report`.
pub fn run(_args: &ReportArgs) -> Result<(), Failure> {
    Err(Failure::io("talus report: not yet implemented"))
}
