//! An unsteady run of the depth-averaged model (25)-(26) with the hydrostatic granular closure
//! (39)-(43): the step loop, what it records, its checkpoints, and its progress on stderr
//! ([`crate::progress`]). `talus run SCENE --out DIR` is this run and its outputs; `talus run
//! --resume DIR` continues one from its checkpoint.
//!
//! The run is split in three, so that tests and benchmarks can run a scene without the command
//! line and the step loop does no I/O of its own:
//!
//! 1. [`simulate`] advances a [`Built`] scene's grid with its model
//!    ([`talus_kernel::fv::Model::advance_to`], the kernel's step; with `pressure =
//!    "boussinesq"`, `summary.json`'s `nh_worst_residual` is the correction's worst residual)
//!    from t = 0 to `run.t_end` on a rayon pool of the requested size, one record time at a
//!    time, recording the probes, the snapshots, the peak fields of every cell and the step
//!    statistics ([`RunState`]) into a [`RunResult`]; [`simulate_from`] does the same from a
//!    given state, handing the state to a checkpoint writer at the checkpoint times;
//! 2. [`outputs::render_outputs`] renders every output file in memory (the PNG map through a
//!    temporary file, see [`crate::io::maps`]);
//! 3. [`outputs::write_outputs`] creates the output directory and writes all files as one
//!    ([`write_all_atomic`](crate::io::output::write_all_atomic)): either all appear, whole,
//!    or none does.
//!
//! # Early stops
//!
//! A run that stops before t_end (a non-finite state, `NoSolution::NonFinite`, or more than
//! `run.max_steps` steps: exit status 3; SIGINT or SIGTERM, [`INTERRUPT`]: 128 + the signal)
//! keeps its last good state: the outputs are written from it, marked incomplete in
//! `summary.json` (`complete: false`, `stopped`), and so is a checkpoint, from which `talus run
//! --resume DIR` continues.
//!
//! # Time stepping
//!
//! Each step is the kernel's SSP-RK2 step with its CFL time step, capped at `run.dt_max` and so
//! that it lands exactly on the next record time: every probe time k · `probe_interval`, every
//! one of `run.snapshot_times`, and `t_end` (Δt_max = min(run.dt_max, t_record − t)). Probe and
//! snapshot times within 10⁻⁹ t_end of t_end are merged with it, and a snapshot time within
//! 10⁻⁹ t_end of a probe time is taken at the probe time (so 0.3 s is taken at 3 × 0.1 s, with
//! no extra step). Checkpoints ([`checkpoint`]) are written at record times only, so they change
//! no step.
//!
//! # Resuming
//!
//! The state between two steps is the grid's [`crate::fv::Carried`] (time, cells, erodible
//! layer, the nonhydrostatic solve's warm start) and the run's [`RunState`] (counters,
//! accumulators, records, the next record times); the next step depends on nothing else. A run
//! restored from both into a grid built afresh from the same scene therefore takes the same
//! steps and ends with the same numbers, bit for bit, whether it was checkpointed at a record
//! time or stopped between two (`host/tests/resume.rs`).
//!
//! The outputs, and what their velocities and pressure heads are, are described in
//! [`outputs`].

pub mod checkpoint;
pub mod outputs;
pub mod runout;

use crate::failure::Failure;
use crate::fv::HostGrid;
use crate::fv::any::AnyDispersion;
use crate::progress::Progress;
use crate::scene::Built;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;
use std::time::Instant;
use talus_kernel::fv::Dispersion;
use talus_kernel::fv::cell::velocity;
use talus_kernel::fv::{Cell, EarthPressureLaw, FrictionLaw, Physics, StepReport, Stop};

/// Largest accepted `--threads`.
pub const MAX_THREADS: usize = 1024;

/// Probe and snapshot times closer than this fraction of t_end to t_end, and snapshot times
/// this close to a probe time, are merged with it.
const MERGE_FRACTION: f64 = 1e-9;

/// How [`simulate`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Options {
    /// Worker threads; `None`: all cores (rayon's default).
    pub threads: Option<usize>,
    /// Report progress on stderr (a bar on a terminal, plain lines otherwise).
    pub progress: bool,
}

/// One probe record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProbeSample {
    /// Time (s).
    pub t: f64,
    /// Index of the probe in `scene.probes`.
    pub probe: usize,
    /// Depth (m).
    pub h: f64,
    /// Velocity along x (m/s).
    pub u: f64,
    /// Velocity along y (m/s).
    pub v: f64,
    /// Bed pressure head (m).
    pub pb: f64,
}

/// The depth and speed fields at one of `run.snapshot_times`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// The time as the scene gives it (s); it names the files ([`outputs::snapshot_labels`]).
    pub at: f64,
    /// The time of the state (s): `at`, or the probe time or t_end it was merged with.
    pub t: f64,
    /// Depth of every cell (m), row-major from the south.
    pub depth: Vec<f64>,
    /// Speed (u² + v²)^½ of every cell (m/s; 0 where dry, h ≤ h_dry), row-major.
    pub speed: Vec<f64>,
}

/// Where a run stands and what it has recorded, besides the grid's state
/// ([`crate::fv::Carried`]): with it a run continues exactly as it would have
/// ([`simulate_from`]), and a checkpoint holds both ([`checkpoint`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunState {
    /// Steps taken.
    pub steps: u64,
    /// Index k of the next probe time k · `probe_interval`.
    pub next_probe: u64,
    /// Index of the next of `run.snapshot_times`.
    pub next_snapshot: usize,
    /// The first record time at which the next checkpoint is written (s).
    pub next_checkpoint: f64,
    /// Σ h dx dy at t = 0 (m³).
    pub mass_initial: f64,
    /// Σ e dx dy of the erodible layer at t = 0 (m³).
    pub erodible_initial: f64,
    /// [`RunResult::flow_depth`] (m).
    pub flow_depth: f64,
    /// [`RunResult::max_courant`].
    pub max_courant: f64,
    /// [`RunResult::clamped`].
    pub clamped: u64,
    /// [`RunResult::retries`].
    pub retries: u64,
    /// [`RunResult::outflow`] (m³).
    pub outflow: f64,
    /// Smallest Δt of the steps not cut to land on a record time (s).
    pub dt_min: f64,
    /// Smallest Δt of the steps cut to land on a record time (s).
    pub dt_min_landing: f64,
    /// [`RunResult::dt_max`] (s).
    pub dt_max: f64,
    /// [`RunResult::max_depth`] (m).
    pub max_depth: Vec<f64>,
    /// [`RunResult::peak_speed`] (m/s).
    pub peak_speed: Vec<f64>,
    /// [`RunResult::peak_basal`] (m²/s²).
    pub peak_basal: Vec<f64>,
    /// [`RunResult::arrival`] (s).
    pub arrival: Vec<f64>,
    /// [`RunResult::probes`].
    pub probes: Vec<ProbeSample>,
    /// [`RunResult::snapshots`].
    pub snapshots: Vec<Snapshot>,
}

impl RunState {
    /// The state of a run at t = 0 of the built scene: nothing stepped, the probes recorded and
    /// the peaks set from the initial state.
    pub fn start(built: &Built) -> Result<RunState, Failure> {
        let mut probes = Vec::new();
        record(built, &probe_cells(built), &mut probes)?;
        let max_depth: Vec<f64> = built.grid.cells().iter().map(|c| c.h).collect();
        let initial_max = max_depth.iter().fold(0.0_f64, |a, &h| a.max(h));
        let phys = *built.model.physics();
        let flow_depth = flow_depth(initial_max, phys.h_dry());
        let cells = built.grid.cells();
        Ok(RunState {
            steps: 0,
            next_probe: 1,
            next_snapshot: 0,
            next_checkpoint: built.scene.run.checkpoint_interval.unwrap_or(f64::INFINITY),
            mass_initial: built.grid.volume(),
            erodible_initial: built.grid.erodible_volume(),
            flow_depth,
            max_courant: 0.0,
            clamped: 0,
            retries: 0,
            outflow: 0.0,
            dt_min: f64::INFINITY,
            dt_min_landing: f64::INFINITY,
            dt_max: 0.0,
            peak_speed: cells
                .iter()
                .map(|c| flowing_speed(c, flow_depth, phys.h_dry()))
                .collect(),
            peak_basal: cells.iter().map(|c| phys.bed_pressure(c, 0.0)).collect(),
            arrival: cells
                .iter()
                .map(|c| if c.h > flow_depth { 0.0 } else { f64::NAN })
                .collect(),
            max_depth,
            probes,
            snapshots: Vec::new(),
        })
    }

    /// Whether the arrays fit a grid of `n` cells.
    pub fn fits(&self, n: usize) -> bool {
        [
            self.max_depth.len(),
            self.peak_speed.len(),
            self.peak_basal.len(),
            self.arrival.len(),
        ]
        .iter()
        .all(|&l| l == n)
            && self
                .snapshots
                .iter()
                .all(|s| s.depth.len() == n && s.speed.len() == n)
    }
}

/// What a run recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The end time reached (s): `run.t_end`.
    pub t_end: f64,
    /// Steps taken.
    pub steps: u64,
    /// Worker threads used.
    pub threads: usize,
    /// Σ h dx dy at t = 0 (m³).
    pub mass_initial: f64,
    /// Σ h dx dy at t_end (m³).
    pub mass_final: f64,
    /// The volume entrained from the erodible bed over the run, Σ (e₀ − e) dx dy (m³; 0
    /// without entrainment).
    pub entrained: f64,
    /// The net volume that left through the open and inflow edges, Σ of the steps'
    /// [`StepReport::outflow`] (m³; negative where more came in).
    pub outflow: f64,
    /// Largest Courant number of any step.
    pub max_courant: f64,
    /// Smallest time step (s), landing steps (cut to a record time) excluded when there are others.
    pub dt_min: f64,
    /// Largest time step (s).
    pub dt_max: f64,
    /// Cells clamped to h = 0 by round-off, summed over all steps and stages (expected: 0).
    pub clamped: u64,
    /// Steps redone with a smaller Δt because the second stage was too fast, summed over the run.
    pub retries: u64,
    /// Maximum depth of every cell over the run, t = 0 included (m), row-major from the south.
    pub max_depth: Vec<f64>,
    /// The depth (m) above which a cell counts as flowing for [`Self::peak_speed`] and
    /// [`Self::arrival`]: [`flow_depth`] of the initial state.
    pub flow_depth: f64,
    /// Largest speed (u² + v²)^½ of every cell over the run while deeper than
    /// [`Self::flow_depth`] (m/s), t = 0 included.
    pub peak_speed: Vec<f64>,
    /// Largest basal normal stress per unit density of every cell over the run, g h + p_nh
    /// (m²/s², the stress the friction presses with; p_nh of each step's last solve).
    pub peak_basal: Vec<f64>,
    /// The first time each cell was deeper than [`Self::flow_depth`] (s); NaN: never.
    pub arrival: Vec<f64>,
    /// Probe records in time order, probes in scene order within one time.
    pub probes: Vec<ProbeSample>,
    /// The fields at the `run.snapshot_times` reached, in time order.
    pub snapshots: Vec<Snapshot>,
    /// With the Boussinesq correction: the largest relative residual of its elliptic solves over
    /// the run (`pressure = "boussinesq"`; a measure of what the fixed sweep budget left).
    pub nh_worst_residual: Option<f64>,
    /// Wall-clock time of the step loop (s; of a resumed run, since it was resumed).
    pub wall_seconds: f64,
    /// Why the run stopped before `run.t_end`, if it did: the step budget, a stalled or
    /// non-finite step, a signal ([`INTERRUPT`]) or a checkpoint that could not be written. The
    /// grid then holds the last good state, `t_end` is the time reached, and the outputs are
    /// written marked incomplete.
    pub stopped: Option<Failure>,
}

/// The number of the signal (SIGINT, SIGTERM) that asked the run to stop, 0: none. `talus run`
/// registers its handlers on it; a run checks it after every step and stops at the next step's
/// end, keeping what it has.
pub static INTERRUPT: std::sync::LazyLock<std::sync::Arc<std::sync::atomic::AtomicUsize>> =
    std::sync::LazyLock::new(|| std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0)));

/// The depth (m) above which a cell counts as flowing (its speed enters the peak speed, its
/// first time above it is its arrival): min(1 cm, 1 % of the deepest initial cell), at least
/// `h_dry`, so that films at the margins, whose speed is noise, do not set the peaks.
pub fn flow_depth(initial_max_depth: f64, h_dry: f64) -> f64 {
    0.01_f64.min(0.01 * initial_max_depth).max(h_dry)
}

/// The peak `peak` (m/s) raised to the cell's [`flowing_speed`] where that is higher. Where
/// |u|² is below peak² by more than its rounding can explain (a relative 1e-9) the speed's
/// square root is not taken: |u| < peak then, and the peak is the same to the bit (most cells,
/// most steps).
#[inline]
fn peak_speed(peak: f64, c: &Cell<f64>, flow_depth: f64, h_dry: f64) -> f64 {
    // |u|² = (hu² + hv²)/h² below peak²: the test without the two divisions.
    let ph = peak * c.h;
    if c.h > flow_depth && c.hu * c.hu + c.hv * c.hv <= ph * ph * (1.0 - 1e-9) {
        return peak;
    }
    peak.max(flowing_speed(c, flow_depth, h_dry))
}

/// The peak bed pressures (m²/s²) of a hydrostatic run from its peak depths: the bed pressure
/// is then g h ([`talus_kernel::fv::Physics::bed_pressure`] with p_nh = 0), and max_t fl(g h_t) =
/// fl(g max_t h_t) since rounding is monotone, so these are the peaks of the bed pressures of
/// every step, to the bit.
fn peak_basal_of_depth<E: EarthPressureLaw<f64>, F: FrictionLaw<f64>>(
    st: &mut RunState,
    phys: &Physics<f64, E, F>,
) {
    for (b, &h) in st.peak_basal.iter_mut().zip(&st.max_depth) {
        *b = phys.bed_pressure(
            &Cell {
                h,
                hu: 0.0,
                hv: 0.0,
            },
            0.0,
        );
    }
}

/// The speed (m/s) of a cell deeper than `flow_depth`, else 0.
fn flowing_speed(c: &Cell<f64>, flow_depth: f64, h_dry: f64) -> f64 {
    if c.h > flow_depth {
        velocity(c.hu, c.h, h_dry).hypot(velocity(c.hv, c.h, h_dry))
    } else {
        0.0
    }
}

/// The cell containing (x, y), clamped to the grid (a probe on the east or north edge belongs to
/// the last cell).
pub fn cell_index(built: &Built, x: f64, y: f64) -> usize {
    let (nx, ny) = built.grid.size();
    let g = &built.georef;
    let index = |v: f64, n: usize| -> usize {
        if v.is_finite() && v > 0.0 {
            (v.floor() as usize).min(n - 1)
        } else {
            0
        }
    };
    let i = index((x - g.xll) / g.cellsize, nx);
    let j = index((y - g.yll) / built.dy, ny);
    j * nx + i
}

/// Velocities (u, v) of a cell, zero where it is dry (the kernel's [`velocity`]).
pub fn velocities(built: &Built, c: &Cell<f64>) -> (f64, f64) {
    let hd = built.model.physics().h_dry();
    (velocity(c.hu, c.h, hd), velocity(c.hv, c.h, hd))
}

/// The cells of the scene's probes, in scene order.
fn probe_cells(built: &Built) -> Vec<usize> {
    built
        .scene
        .probes
        .iter()
        .map(|p| cell_index(built, p.x, p.y))
        .collect()
}

fn record(built: &Built, cells: &[usize], out: &mut Vec<ProbeSample>) -> Result<(), Failure> {
    if cells.is_empty() {
        return Ok(());
    }
    let t = built.grid.time();
    let pb = built.bed_pressure_heads()?;
    for (probe, &k) in cells.iter().enumerate() {
        let c = built.grid.cells().get(k).copied().unwrap_or_default();
        let (u, v) = velocities(built, &c);
        out.push(ProbeSample {
            t,
            probe,
            h: c.h,
            u,
            v,
            pb: pb.get(k).copied().unwrap_or_default(),
        });
    }
    Ok(())
}

/// The depth and speed fields of the grid's current state, for the snapshot time `at` (s).
fn snapshot(built: &Built, at: f64) -> Snapshot {
    let cells = built.grid.cells();
    Snapshot {
        at,
        t: built.grid.time(),
        depth: cells.iter().map(|c| c.h).collect(),
        speed: cells
            .iter()
            .map(|c| {
                let (u, v) = velocities(built, c);
                u.hypot(v)
            })
            .collect(),
    }
}

/// What a run calls at each checkpoint ([`simulate_from`]): it gets the scene with the grid's
/// state and the run's; an error stops the run as an early stop does.
pub type CheckpointSink<'a> = dyn FnMut(&Built, &RunState) -> Result<(), Failure> + Send + 'a;

/// Runs a built scene from its initial state to `run.t_end` (see the module documentation for
/// the time stepping). On success the grid holds the state at t_end; on failure (exit status 3:
/// a non-finite state, or the step budget `run.max_steps` exhausted) it holds the last good state.
pub fn simulate(built: &mut Built, opts: &Options) -> Result<RunResult, Failure> {
    let mut r = simulate_until_stopped(built, opts)?;
    match r.stopped.take() {
        Some(f) => Err(f),
        None => Ok(r),
    }
}

/// [`simulate`], but a run that stops before `run.t_end` (the step budget, a stalled or
/// non-finite step, a signal) returns what it recorded up to its last good state, with the
/// reason in [`RunResult::stopped`]; only a failure before the first step is an error.
pub fn simulate_until_stopped(built: &mut Built, opts: &Options) -> Result<RunResult, Failure> {
    simulate_from(built, opts, None, &mut |_, _| Ok(()))
}

/// The worker threads of a run: `threads` of them (`--threads`; `None`: one per core). A run
/// steps on a pool of its own ([`simulate_from`]) or the one it is given ([`simulate_in`]),
/// and `talus run` renders its outputs on the same one (the bed pressure of `final.csv` is a
/// Boussinesq solve), so that `--threads` holds for the whole process and rayon's global
/// pool is never started.
pub fn worker_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Failure> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if !(1..=MAX_THREADS).contains(&n) {
            return Err(Failure::input(format!(
                "invalid --threads: {n} (valid: 1 <= threads <= {MAX_THREADS})"
            )));
        }
        pool = pool.num_threads(n);
    }
    pool.build()
        .map_err(|e| Failure::io(format!("cannot start the worker threads: {e}")))
}

/// [`simulate_until_stopped`] from `from` (a run's state, with the grid holding the state it
/// goes with; `None`: from the start, [`RunState::start`]), calling `checkpoint` at the
/// checkpoint times (module documentation) and, with the last good state, when the run stops
/// early. A run resumed from the state at some step ends with the same grid and the same
/// [`RunResult`], bit for bit, as the run it was taken from (`wall_seconds` and `threads`
/// aside).
pub fn simulate_from(
    built: &mut Built,
    opts: &Options,
    from: Option<RunState>,
    checkpoint: &mut CheckpointSink<'_>,
) -> Result<RunResult, Failure> {
    simulate_in(&worker_pool(opts.threads)?, built, opts, from, checkpoint)
}

/// [`simulate_from`] on the worker threads `pool` (made by [`worker_pool`]; `opts.threads` is
/// not read), for a caller that works on them after the run too.
pub fn simulate_in(
    pool: &rayon::ThreadPool,
    built: &mut Built,
    opts: &Options,
    from: Option<RunState>,
    checkpoint: &mut CheckpointSink<'_>,
) -> Result<RunResult, Failure> {
    let threads = pool.current_num_threads();
    let state = match from {
        Some(s) => s,
        None => RunState::start(built)?,
    };
    if !state.fits(built.grid.cells().len()) {
        return Err(Failure::input(
            "the run's state does not fit the scene's grid (another scene's?)",
        ));
    }
    let t_end = built.scene.run.t_end;
    let mut progress =
        Progress::new(opts.progress, "talus run").resumed_at(built.grid.time() / t_end);
    let result = pool.install(|| step_loop(built, state, threads, &mut progress, checkpoint));
    progress.finish();
    result
}

/// The stop of a run halted by the signal in [`INTERRUPT`] at `t` (s): exit status 128 + the
/// signal.
fn interrupted(t: f64, t_end: f64) -> Failure {
    let signal = INTERRUPT.load(std::sync::atomic::Ordering::Relaxed);
    Failure {
        code: 128 + signal as i32,
        message: format!("interrupted by signal {signal} at t = {t} s, before t_end = {t_end} s"),
    }
}

fn step_loop(
    built: &mut Built,
    mut st: RunState,
    threads: usize,
    progress: &mut Progress,
    checkpoint: &mut CheckpointSink<'_>,
) -> Result<RunResult, Failure> {
    let started = Instant::now();
    let run = built.scene.run.clone();
    let t_end = run.t_end;
    let probe_cells = probe_cells(built);
    let merge_after = t_end * (1.0 - MERGE_FRACTION);
    let near = t_end * MERGE_FRACTION;
    // The k-th probe time, or t_end once the probe times reach it.
    let probe_time = |k: u64| -> f64 {
        let tk = k as f64 * run.probe_interval;
        if tk < merge_after { tk } else { t_end }
    };
    // The s-th snapshot time, t_end where it is within `near` of it.
    let snapshot_time = |s: usize| -> Option<f64> {
        let ts = *run.snapshot_times.get(s)?;
        Some(if ts < merge_after { ts } else { t_end })
    };
    let phys = *built.model.physics();
    let hd = phys.h_dry();
    let flow_depth = st.flow_depth;
    let disp = *built.model.dispersion();
    // Without a nonhydrostatic part the bed pressure is g h, whose peak is g times the peak
    // depth to the bit (rounding is monotone): made from the peak depths after each leg of
    // steps (`peak_basal_of_depth`), not at each cell and step.
    let hydrostatic = matches!(disp, AnyDispersion::Hydrostatic);
    let mut stopped: Option<Failure> = None;
    // Whether a checkpoint of the last good state is to be written when the run stops early.
    let mut checkpoint_at_stop = true;
    while built.grid.time() < t_end {
        let probe_at = probe_time(st.next_probe);
        // A snapshot time before the next probe time is landed on; one within `near` of it is
        // taken there.
        let target = match snapshot_time(st.next_snapshot) {
            Some(ts) if ts < probe_at - near => ts,
            _ => probe_at,
        };
        let budget = run.max_steps.saturating_sub(st.steps);
        let on_step = |g: &HostGrid<f64>, report: &StepReport<f64>| {
            let t = g.time();
            st.steps += 1;
            st.max_courant = st.max_courant.max(report.courant);
            st.clamped += u64::from(report.clamped);
            st.retries += u64::from(report.retries);
            st.outflow += report.outflow;
            st.dt_max = st.dt_max.max(report.dt);
            // A step shortened to land on the record time is not the CFL's.
            if t == target && report.cap < run.dt_max {
                st.dt_min_landing = st.dt_min_landing.min(report.dt);
            } else {
                st.dt_min = st.dt_min.min(report.dt);
            }
            // The peaks of the cells the step worked on (its active region): every other cell
            // kept the state it had after the step before, whose peaks are taken (and a
            // dispersive step works on every cell).
            let nh = g.nh();
            let nx = g.size().0.max(1);
            st.max_depth
                .par_chunks_mut(nx)
                .zip(st.peak_speed.par_chunks_mut(nx))
                .zip(st.peak_basal.par_chunks_mut(nx))
                .zip(st.arrival.par_chunks_mut(nx))
                .zip(g.cells().par_chunks(nx))
                .zip(g.active_spans().par_iter())
                .enumerate()
                .for_each(|(j, (((((m, s), b), a), c), &[lo, hi]))| {
                    let hi = hi.min(nx);
                    let span = lo.min(hi)..hi;
                    // The span's cells of each array, zipped: one bounds test per array and row.
                    let cells = m[span.clone()]
                        .iter_mut()
                        .zip(&mut s[span.clone()])
                        .zip(&mut b[span.clone()])
                        .zip(&mut a[span.clone()])
                        .zip(&c[span.clone()]);
                    for (i, ((((m, s), b), a), c)) in span.zip(cells) {
                        if c.h > *m {
                            *m = c.h;
                        }
                        *s = peak_speed(*s, c, flow_depth, hd);
                        if !hydrostatic {
                            let p_nh = disp.bed_pressure_nh(&nh, j * nx + i);
                            *b = b.max(phys.bed_pressure(c, p_nh));
                        }
                        if a.is_nan() && c.h > flow_depth {
                            *a = t;
                        }
                    }
                });
            let (steps, dt) = (st.steps, report.dt);
            progress.update(t / t_end, || {
                let wet = g.cells().iter().filter(|c| c.h > hd).count();
                format!("t = {t:.3} s of {t_end} s, {steps} steps, dt {dt:.2e} s, {wet} wet cells")
            });
            if INTERRUPT.load(std::sync::atomic::Ordering::Relaxed) != 0 {
                return ControlFlow::Break(());
            }
            ControlFlow::Continue(())
        };
        let done =
            crate::fv::any::advance_to(&built.model, &mut built.grid, target, budget, on_step);
        if hydrostatic {
            peak_basal_of_depth(&mut st, &phys);
        }
        let done = match done {
            Ok(d) => d,
            Err(e) => {
                // The step left the grid as it was before it: the last good state.
                let mut f = Failure::from(e);
                f.message = format!("{} (at t = {} s)", f.message, built.grid.time());
                stopped = Some(f);
                break;
            }
        };
        // A signal that arrives on the step landing on the record time stops the run after
        // the record is taken, so that the outputs and the checkpoint hold it (and one on
        // the step landing on t_end stops nothing).
        let halted = done.stop == Stop::Halted;
        match done.stop {
            Stop::Reached => {}
            Stop::Halted if done.t >= target => {}
            Stop::Halted => {
                stopped = Some(interrupted(done.t, t_end));
                break;
            }
            Stop::Budget => {
                stopped = Some(Failure::no_solution(format!(
                    "no solution: the step budget run.max_steps = {} is spent at t = {} s, before t_end = {t_end} s (raise max_steps)",
                    run.max_steps, done.t
                )));
                break;
            }
            Stop::Stalled => {
                stopped = Some(Failure::no_solution(format!(
                    "no solution: the time step fell below the resolution of t at t = {} s, before t_end = {t_end} s",
                    done.t
                )));
                break;
            }
        }
        if target == probe_at {
            record(built, &probe_cells, &mut st.probes)?;
            st.next_probe += 1;
        }
        while let Some(ts) = snapshot_time(st.next_snapshot)
            && (ts - target).abs() <= near
        {
            let at = run
                .snapshot_times
                .get(st.next_snapshot)
                .copied()
                .unwrap_or(ts);
            st.snapshots.push(snapshot(built, at));
            st.next_snapshot += 1;
        }
        if halted && done.t < t_end {
            stopped = Some(interrupted(done.t, t_end));
            break;
        }
        if let Some(every) = run.checkpoint_interval
            && target >= st.next_checkpoint
            && target < t_end
        {
            st.next_checkpoint = target + every;
            if let Err(f) = checkpoint(built, &st) {
                stopped = Some(Failure {
                    code: f.code,
                    message: format!(
                        "{} (at t = {target} s, before t_end = {t_end} s)",
                        f.message
                    ),
                });
                checkpoint_at_stop = false;
                break;
            }
        }
    }
    if checkpoint_at_stop
        && let Some(f) = &mut stopped
        && let Err(e) = checkpoint(built, &st)
    {
        f.message = format!(
            "{}; no checkpoint could be written: {}",
            f.message, e.message
        );
    }
    let dt_min = if st.dt_min.is_finite() {
        st.dt_min
    } else {
        st.dt_min_landing
    };
    Ok(RunResult {
        t_end: built.grid.time(),
        steps: st.steps,
        threads,
        mass_initial: st.mass_initial,
        mass_final: built.grid.volume(),
        entrained: st.erodible_initial - built.grid.erodible_volume(),
        outflow: st.outflow,
        max_courant: st.max_courant,
        dt_min,
        dt_max: st.dt_max,
        clamped: st.clamped,
        retries: st.retries,
        max_depth: st.max_depth,
        flow_depth,
        peak_speed: st.peak_speed,
        peak_basal: st.peak_basal,
        arrival: st.arrival,
        probes: st.probes,
        snapshots: st.snapshots,
        nh_worst_residual: built.nh_worst_residual(),
        wall_seconds: started.elapsed().as_secs_f64(),
        stopped,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// The cylinder collapse on 40 × 40 cells of 0.225 m takes steps capped at run.dt_max =
    /// 0.01 s once the flow slows down; some of them add up, by rounding, to a probe time exactly
    /// or just past it while shorter than the time left to it. Such a step lands on the probe
    /// time, and the probes are recorded at exactly k × probe_interval, once each, to t_end (before
    /// the fix the next step was asked for Δt_max = 0 and the run failed).
    #[test]
    fn steps_that_round_onto_a_record_time_land_on_it() {
        let mut scene = crate::scene::cases::scene("cylinder-collapse").unwrap();
        scene.grid.nx = 40;
        scene.grid.ny = 40;
        scene.grid.dx = 0.225;
        assert_eq!((scene.run.t_end, scene.run.probe_interval), (2.0, 0.1));
        let mut built = scene.build(Path::new(".")).unwrap();
        let opts = Options {
            threads: Some(1),
            progress: false,
        };
        let r = simulate(&mut built, &opts).unwrap();
        let times: Vec<f64> = r
            .probes
            .iter()
            .filter(|p| p.probe == 0)
            .map(|p| p.t)
            .collect();
        let expected: Vec<f64> = (0..=20).map(|k| k as f64 * 0.1).collect();
        assert_eq!(times, expected);
    }
}
