//! The `talus` binary: parse, run, and exit with the status of [`talus_host::failure`].

use clap::Parser;
use clap::error::ErrorKind;
use talus_host::cli::Cli;

fn main() {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => match e.kind() {
            ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => e.exit(),
            _ => {
                // One line: clap's first line names the flag and the problem.
                let text = e.render().to_string();
                let line = text.lines().next().unwrap_or("error: invalid arguments");
                eprintln!("{line}");
                std::process::exit(2);
            }
        },
    };
    if let Err(f) = talus_host::run(&cli) {
        eprintln!("error: {f}");
        std::process::exit(f.code);
    }
}
