//! `talus run SCENE --out DIR`: reads and builds the scene file, runs it ([`crate::simulate`])
//! and writes its outputs into DIR ([`crate::simulate::outputs`]); on stderr a progress bar and a
//! closing line, unless `--quiet`.
//!
//! `talus run --resume DIR` continues the run whose checkpoint is `DIR/checkpoint.bin`
//! ([`crate::simulate::checkpoint`]) to its t_end and writes the outputs into DIR (or `--out`):
//! the uninterrupted run's, byte for byte, except `wall_seconds` (and `threads`, if another
//! number is given) in `summary.json`. Without SCENE the scene is the checkpoint's own text,
//! its relative paths resolved against the directory of the scene file it was read from; with
//! SCENE that file must have the same text. Either way the input files must be unchanged.

use crate::failure::Failure;
use crate::scene::Built;
use crate::simulate::checkpoint::{self, Checkpoint, Origin};
use crate::simulate::outputs::write_outputs;
use crate::simulate::{INTERRUPT, MAX_THREADS, Options, RunState, simulate_in, worker_pool};
use clap::Args;
use std::path::{Path, PathBuf};

/// Flags of `talus run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// The scene file (TOML; `talus case NAME` prints one). Relative paths in it are resolved
    /// against the scene file's directory. With `--resume` optional: the checkpoint holds the
    /// scene.
    #[arg(required_unless_present = "resume")]
    pub scene: Option<PathBuf>,
    /// Output directory (created if missing); with `--resume`, default: the resumed directory.
    #[arg(long, required_unless_present = "resume")]
    pub out: Option<PathBuf>,
    /// Continue the run whose checkpoint is DIR/checkpoint.bin to its end.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// With `--resume`: the step budget of the resumed run, replacing the scene's
    /// `run.max_steps` (steps counted from the run's start), so that a run stopped by its
    /// budget can go on; the budget changes no step.
    #[arg(long, requires = "resume", value_name = "N")]
    pub max_steps: Option<u64>,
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
    let (origin, scene) = Origin::read(path)?;
    scene.build(&origin.base)
}

/// The scene of a checkpoint's origin, read again: from `scene` if given, else from the text
/// the checkpoint holds (relative paths against its base), with its input files hashed anew.
fn origin_again(
    ck: &Checkpoint,
    scene: Option<&Path>,
) -> Result<(Origin, crate::scene::Scene), Failure> {
    match scene {
        Some(path) => Origin::read(path),
        None => {
            let o = &ck.origin;
            let parsed = crate::scene::Scene::from_toml(&o.text, &o.path.display().to_string())?;
            let inputs = checkpoint::input_files(&parsed, &o.base)?;
            Ok((
                Origin {
                    inputs,
                    ..o.clone()
                },
                parsed,
            ))
        }
    }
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
    let (origin, mut built, from, out): (Origin, Built, Option<RunState>, PathBuf) = match &a.resume
    {
        Some(dir) => {
            let source = dir.join(checkpoint::FILE).display().to_string();
            let ck = Checkpoint::read(dir)?;
            let (origin, scene) = origin_again(&ck, a.scene.as_deref())?;
            ck.check_origin(&origin, &source)?;
            let mut built = scene.build(&origin.base)?;
            if let Some(n) = a.max_steps {
                if n == 0 {
                    return Err(Failure::input(
                        "invalid --max-steps: 0 (valid: a step budget >= 1)",
                    ));
                }
                built.scene.run.max_steps = n;
            }
            let state = ck.restore(&mut built, &source)?;
            let out = a.out.clone().unwrap_or_else(|| dir.clone());
            (origin, built, Some(state), out)
        }
        None => {
            let (Some(scene), Some(out)) = (&a.scene, &a.out) else {
                return Err(Failure::input(
                    "talus run needs SCENE and --out DIR, or --resume DIR",
                ));
            };
            let (origin, parsed) = Origin::read(scene)?;
            let built = parsed.build(&origin.base)?;
            (origin, built, None, out.clone())
        }
    };
    let opts = Options {
        threads: a.threads,
        progress: !a.quiet,
    };
    // SIGINT and SIGTERM stop the run at the end of its step; what it has is written.
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_usize(signal, INTERRUPT.clone(), signal as usize)
            .map_err(|e| Failure::io(format!("cannot install the signal handler: {e}")))?;
    }
    let mut write_checkpoint = |b: &Built, s: &RunState| {
        std::fs::create_dir_all(&out)
            .map_err(|e| Failure::io(format!("cannot create directory {}: {e}", out.display())))?;
        Checkpoint::of(&origin, b, s).write(&out)
    };
    let pool = worker_pool(opts.threads)?;
    let r = simulate_in(&pool, &mut built, &opts, from, &mut write_checkpoint)?;
    pool.install(|| write_outputs(&built, &r, &out))?;
    if let Some(f) = &r.stopped {
        if !a.quiet {
            eprintln!(
                "talus run: stopped at t = {} s after {} steps; the outputs in {} hold the run up to there, marked incomplete in summary.json; talus run --resume {} continues it",
                r.t_end,
                r.steps,
                out.display(),
                out.display()
            );
        }
        return Err(f.clone());
    }
    // Complete: nothing to resume.
    let stale = out.join(checkpoint::FILE);
    if stale.exists() {
        std::fs::remove_file(&stale)
            .map_err(|e| Failure::io(format!("cannot remove {}: {e}", stale.display())))?;
    }
    if !a.quiet && built.scene.numerics.cfl > 0.47 && r.retries.saturating_mul(4) > r.steps {
        // A cfl at the second stage's limit leaves no headroom for speeds that grow within a
        // step (README, Stability): each such step is done twice. (Below 0.47 the retries are
        // the flow's own accelerations: a mass released on steep terrain is redone at any cfl.)
        eprintln!(
            "talus run: warning: {} of {} steps were redone because the second stage's Courant number exceeded {} (numerics.cfl = {}): a cfl of 0.45-0.47 takes less work",
            r.retries,
            r.steps,
            talus_kernel::fv::COURANT_LIMIT,
            built.scene.numerics.cfl
        );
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
            out.display()
        );
    }
    Ok(())
}
