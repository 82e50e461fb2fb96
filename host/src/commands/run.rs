//! `talus run SCENE --out DIR`: reads and builds the scene file, runs it ([`crate::simulate`])
//! and writes its outputs into DIR ([`crate::simulate::outputs`]); on stderr a progress bar and a
//! closing line, unless `--quiet`.

use crate::failure::Failure;
use crate::scene::{Built, Scene};
use crate::simulate::outputs::write_outputs;
use crate::simulate::{INTERRUPT, MAX_THREADS, Options, simulate_until_stopped};
use clap::Args;
use std::path::{Path, PathBuf};

/// Flags of `talus run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// The scene file (TOML; `talus case NAME` prints one). Relative paths in it are resolved
    /// against the scene file's directory.
    pub scene: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Progress on stderr: a bar on a terminal, else a line every few seconds (the default;
    /// the flag is kept for scripts that give it).
    #[arg(long, conflicts_with = "quiet")]
    pub progress: bool,
    /// No progress and no closing summary line on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// Reads and builds a scene file, relative paths resolved against its directory.
pub fn build_scene(path: &Path) -> Result<Built, Failure> {
    let scene = Scene::read(path)?;
    let base = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    scene.build(&base)
}

/// `talus run`.
pub fn run(a: &RunArgs) -> Result<(), Failure> {
    if let Some(n) = a.threads
        && !(1..=MAX_THREADS).contains(&n)
    {
        return Err(Failure::input(format!(
            "invalid --threads: {n} (valid: 1 <= threads <= {MAX_THREADS})"
        )));
    }
    let mut built = build_scene(&a.scene)?;
    let opts = Options {
        threads: a.threads,
        progress: !a.quiet,
    };
    // SIGINT and SIGTERM stop the run at the end of its step; what it has is written.
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_usize(signal, INTERRUPT.clone(), signal as usize)
            .map_err(|e| Failure::io(format!("cannot install the signal handler: {e}")))?;
    }
    let r = simulate_until_stopped(&mut built, &opts)?;
    write_outputs(&built, &r, &a.out)?;
    if let Some(f) = &r.stopped {
        if !a.quiet {
            eprintln!(
                "talus run: stopped at t = {} s after {} steps; the outputs in {} hold the run up to there, marked incomplete in summary.json",
                r.t_end,
                r.steps,
                a.out.display()
            );
        }
        return Err(f.clone());
    }
    if !a.quiet {
        let rel = if r.mass_initial > 0.0 {
            (r.mass_final - r.mass_initial) / r.mass_initial
        } else {
            0.0
        };
        eprintln!(
            "talus run: {} to t = {} s in {} steps, {:.1} s on {} threads; volume {:.6e} -> {:.6e} m^3 ({rel:+.2e}); outputs in {}",
            built.scene.name,
            r.t_end,
            r.steps,
            r.wall_seconds,
            r.threads,
            r.mass_initial,
            r.mass_final,
            a.out.display()
        );
    }
    Ok(())
}
