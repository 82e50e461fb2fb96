//! `talus sweep PLAN --out DIR`: runs the members of a sweep plan ([`crate::sweep`]) on the
//! local cores, each member on one thread, and writes the probability and quantile maps,
//! `members.csv` and `sweep.json` into DIR; `talus sweep --example` prints a commented plan
//! over a shipped scene (`host/scenes/sweeps/avakot-sweep.toml`).
//!
//! A member that fails is recorded in `members.csv` and `sweep.json`; the sweep goes on and
//! exits 0 if at least one member succeeded, 3 (no solution) if none did. A bad plan exits 2
//! before any member runs.

use crate::failure::Failure;
use crate::io::output::emit;
use crate::simulate::MAX_THREADS;
use crate::sweep::plan::Plan;
use crate::sweep::reduce::Reducer;
use crate::sweep::run_member;
use clap::Args;
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::Mutex;

/// The example plan printed by `talus sweep --example`.
pub const EXAMPLE: &str = include_str!("../../scenes/sweeps/avakot-sweep.toml");

/// Flags of `talus sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// The plan file (TOML; `talus sweep --example` prints one). Its `base` is relative to it.
    #[arg(required_unless_present = "example")]
    pub plan: Option<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long, required_unless_present = "example")]
    pub out: Option<PathBuf>,
    /// Members run at once, one thread each (default: all cores). The outputs are the same
    /// bytes on any number.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print a commented example plan over the shipped Kot terrain and exit.
    #[arg(long, conflicts_with_all = ["plan", "out"])]
    pub example: bool,
    /// No line per member on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// `talus sweep`.
pub fn run(a: &SweepArgs) -> Result<(), Failure> {
    if a.example {
        return emit(None, EXAMPLE.as_bytes());
    }
    let (Some(path), Some(out)) = (&a.plan, &a.out) else {
        return Err(Failure::input(
            "talus sweep needs PLAN and --out DIR, or --example",
        ));
    };
    if let Some(n) = a.threads
        && !(1..=MAX_THREADS).contains(&n)
    {
        return Err(Failure::input(format!(
            "invalid --threads: {n} (valid: 1 <= threads <= {MAX_THREADS})"
        )));
    }
    let plan = std::sync::Arc::new(Plan::read(path)?);
    let reducer = Mutex::new(Reducer::new(plan.clone())?);
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = a.threads {
        pool = pool.num_threads(n);
    }
    let pool = pool
        .build()
        .map_err(|e| Failure::io(format!("cannot start the worker threads: {e}")))?;
    let total = plan.members.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let started = std::time::Instant::now();
    pool.install(|| {
        plan.members
            .par_iter()
            .try_for_each(|m| -> Result<(), Failure> {
                let outcome = run_member(&m.text, &plan.base_dir);
                let status = match &outcome {
                    Ok(_) => "ok".to_string(),
                    Err(e) => format!("failed: {e}"),
                };
                reducer
                    .lock()
                    .map_err(|_| Failure::io("a member's thread panicked"))?
                    .add(&m.id, outcome)?;
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if !a.quiet {
                    eprintln!("talus sweep: {} {status} ({n}/{total})", m.id);
                }
                Ok(())
            })
    })?;
    let reducer = reducer
        .into_inner()
        .map_err(|_| Failure::io("a member's thread panicked"))?;
    let f = reducer.finish(out)?;
    if !a.quiet {
        eprintln!(
            "talus sweep: {} members, {} failed, {:.1} s on {} threads; {} files in {}",
            f.members,
            f.failed,
            started.elapsed().as_secs_f64(),
            pool.current_num_threads(),
            f.files.len(),
            out.display()
        );
    }
    if f.failed == f.members {
        return Err(Failure::no_solution(format!(
            "every member of the sweep failed (see {})",
            out.join("members.csv").display()
        )));
    }
    Ok(())
}
