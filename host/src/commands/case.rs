//! `talus case [NAME | --list]`: prints a canonical scene ([`crate::scene::cases`]) as TOML, or
//! lists them, one a line: name, then description.

use crate::failure::Failure;
use crate::io::output::emit;
use crate::scene::cases::{CASES, case};
use clap::Args;

/// Flags of `talus case`.
#[derive(Debug, Clone, Args)]
pub struct CaseArgs {
    /// The case to print (see --list).
    pub name: Option<String>,
    /// List the cases, one a line: name, then description.
    #[arg(long)]
    pub list: bool,
}

/// `talus case`.
pub fn run(a: &CaseArgs) -> Result<(), Failure> {
    let mut out = String::new();
    match (&a.name, a.list) {
        (None, true) | (None, false) => {
            for c in CASES {
                out.push_str(&format!("{:<20} {}\n", c.name, c.description));
            }
        }
        (Some(n), false) => match case(n) {
            Some(c) => out.push_str(c.toml),
            None => {
                let names: Vec<&str> = CASES.iter().map(|c| c.name).collect();
                return Err(Failure::input(format!(
                    "invalid case: {n} (valid: {})",
                    names.join(", ")
                )));
            }
        },
        (Some(_), true) => {
            return Err(Failure::input(
                "invalid case: give a NAME or --list, not both".to_string(),
            ));
        }
    }
    emit(None, out.as_bytes())
}
