//! The `talus` binary: parse, run, and exit with the status of [`talus_host::failure`].

use clap::Parser;
use clap::error::ErrorKind;
use talus_host::commands::cli::Cli;

fn main() {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => match e.kind() {
            ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => e.exit(),
            _ => {
                // One line: clap's message up to its first blank line (which names the flag, the
                // value and, for a choice, the possible values), without the usage that follows.
                let text = e.render().to_string();
                let line: Vec<&str> = text
                    .lines()
                    .take_while(|l| !l.trim().is_empty())
                    .map(str::trim)
                    .collect();
                eprintln!("{}", line.join(" "));
                std::process::exit(2);
            }
        },
    };
    if let Err(f) = talus_host::run(&cli) {
        eprintln!("error: {f}");
        std::process::exit(f.code);
    }
}
