//! `talus case [NAME | --list | --reference]`: prints a canonical scene ([`crate::scene::cases`])
//! as TOML, lists them, one a line: name, then description, or prints the scene reference.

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
    /// Print the scene reference (every key: type, default, valid range, meaning) as Markdown,
    /// generated from the scene types ([`crate::commands::reference`]).
    #[arg(long, conflicts_with_all = ["name", "list"])]
    pub reference: bool,
}

/// The scene reference as Markdown (`talus case --reference`).
pub fn reference() -> String {
    let schema = schemars::schema_for!(crate::scene::Scene);
    crate::commands::reference::markdown(&schema.to_value())
}

/// `talus case`.
pub fn run(a: &CaseArgs) -> Result<(), Failure> {
    let mut out = String::new();
    if a.reference {
        return emit(None, reference().as_bytes());
    }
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
