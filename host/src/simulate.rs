//! `talus run SCENE --out DIR`: an unsteady run of the depth-averaged model (25)-(26) with the
//! hydrostatic granular closure (39)-(43), and its outputs.
//!
//! The run is split in three, so that tests and benchmarks can run a scene without the command
//! line and the step loop does no I/O:
//!
//! 1. [`simulate`] advances a [`Built`] scene's grid with its model
//!    ([`talus_kernel::fv::Model::advance_to`], the kernel's step; with `pressure =
//!    "boussinesq"`, `summary.json`'s `nh_worst_residual` is the correction's worst residual)
//!    from t = 0 to `run.t_end` on a rayon pool of the requested size, one record time at a
//!    time, recording the probes, the maximum depth of every cell and the step statistics into
//!    a [`RunResult`];
//! 2. [`render_outputs`] renders every output file in memory (the PNG map through a temporary
//!    file, see [`crate::io::maps`]);
//! 3. [`write_outputs`] creates the output directory and writes all files as one
//!    ([`write_all_atomic`]): either all six appear, whole, or none does.
//!
//! A run that fails (a non-finite state, `NoSolution::NonFinite`, or more than `run.max_steps`
//! steps) exits with status 3 and writes nothing.
//!
//! # Time stepping
//!
//! Each step is the kernel's SSP-RK2 step with its CFL time step, capped at `run.dt_max` and so
//! that it lands exactly on the next record time: every probe time k · `probe_interval` and
//! `t_end` (Δt_max = min(run.dt_max, t_record − t)). Probe times within 10⁻⁹ t_end of t_end
//! are merged with it.
//!
//! # Outputs (in DIR)
//!
//! | file | content |
//! |---|---|
//! | `summary.json` | the scene, the scheme, the step statistics, volumes, maximum depth, affected area, run-out extent, wall time |
//! | `probes.csv` | `t,probe,x,y,h,u,v,pb`: the cell containing each probe at t = 0, every `probe_interval` and t_end |
//! | `final.csv` | `x,y,zb,h,u,v,pb` for every cell at t_end, rows from south to north, x fastest |
//! | `max_depth.asc` | maximum depth over the run (m), ESRI ASCII on the scene's grid and georeference |
//! | `final_depth.asc` | depth at t_end (m), same grid |
//! | `max_depth.png` | map of the maximum depth over a hillshade of the bed ([`crate::io::maps`]) |
//!
//! Velocities are u = hU/h, v = hV/h, zero in dry cells (h ≤ h_dry), as the kernel defines them;
//! `pb` is the bed pressure head (τ_zz)_b/(ρ g) (m) of the physics,
//! [`Built::bed_pressure_heads`](crate::scene::Built::bed_pressure_heads) (hydrostatic: h; with
//! `pressure = "boussinesq"`, (g h + p_nh)/g of eq. 32 at the bed, clamped at 0). In the
//! `.asc` files a dry cell (h ≤ h_dry) is 0, not NODATA, so that a GIS shows the extent of the
//! flow against a defined background; only wall cells (a DEM's NODATA with `nodata = "wall"`) are
//! NODATA, as in the input, and `final.csv` gives them their wall elevation. The ESRI ASCII format has
//! one cell size: on a grid with dy ≠ dx it is dx (a note says so).

use crate::failure::Failure;
use crate::fv::HostGrid;
use crate::io::maps::{self, DepthMap};
use crate::io::output::{Table, write_all_atomic};
use crate::io::raster::Raster;
use crate::scene::{Built, Scene};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use talus_kernel::fv::cell::velocity;
use talus_kernel::fv::{Cell, StepReport, Stop};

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
    /// Show the progress bar also when stderr is not a terminal (then as plain lines).
    #[arg(long, conflicts_with = "quiet")]
    pub progress: bool,
    /// No progress bar and no closing summary line on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// Largest accepted `--threads`.
pub const MAX_THREADS: usize = 1024;

/// Probe times closer than this fraction of t_end to t_end are merged with t_end.
const MERGE_FRACTION: f64 = 1e-9;

/// The depth above which a cell counts as reached by the flow (affected area, run-out extent,
/// coloured on the map): min(1 cm, 1 % of the maximum depth), and at least h_dry.
pub const EXTENT_DEPTH: f64 = 0.01;

/// Fraction of the maximum depth in [`EXTENT_DEPTH`].
pub const EXTENT_FRACTION: f64 = 0.01;

/// A cell moving faster than this (m/s) at t_end counts as still moving (`moving_volume_final`).
pub const MOVING_SPEED: f64 = 0.1;

/// Progress updates are at least this far apart.
const PROGRESS_EVERY: Duration = Duration::from_millis(250);

/// Plain progress lines (stderr not a terminal, `--progress`) are at least this far apart.
const LINES_EVERY: Duration = Duration::from_secs(5);

/// A bar is only shown once a run has taken this long (short runs stay silent).
const BAR_AFTER: Duration = Duration::from_millis(500);

/// How [`simulate`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Options {
    /// Worker threads; `None`: all cores (rayon's default).
    pub threads: Option<usize>,
    /// Report progress on stderr (a bar on a terminal, plain lines otherwise).
    pub progress: bool,
}

/// One probe record.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// Probe records in time order, probes in scene order within one time.
    pub probes: Vec<ProbeSample>,
    /// With the Boussinesq correction: the largest relative residual of its elliptic solves over
    /// the run (`pressure = "boussinesq"`; a measure of what the fixed sweep budget left).
    pub nh_worst_residual: Option<f64>,
    /// Wall-clock time of the step loop (s).
    pub wall_seconds: f64,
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

/// Progress reporting on stderr.
enum Progress {
    Off,
    /// A bar on a terminal, made once the run has taken [`BAR_AFTER`].
    Bar(Option<ProgressBar>),
    /// Plain lines.
    Lines(Instant),
}

/// Resolution of the bar (per mille of t_end).
const BAR_LENGTH: u64 = 1000;

impl Progress {
    fn new(on: bool) -> Self {
        match (on, std::io::stderr().is_terminal()) {
            (false, _) => Progress::Off,
            (true, true) => Progress::Bar(None),
            (true, false) => Progress::Lines(Instant::now()),
        }
    }

    fn update(&mut self, started: Instant, t: f64, t_end: f64, steps: u64) {
        match self {
            Progress::Off => {}
            Progress::Bar(bar) => {
                if bar.is_none() && started.elapsed() >= BAR_AFTER {
                    let b = ProgressBar::with_draw_target(
                        Some(BAR_LENGTH),
                        ProgressDrawTarget::stderr_with_hz(4),
                    );
                    let style = ProgressStyle::with_template(
                        "{elapsed_precise} [{wide_bar}] {percent:>3}% {msg} (eta {eta})",
                    )
                    .unwrap_or_else(|_| ProgressStyle::default_bar());
                    b.set_style(style.progress_chars("=> "));
                    *bar = Some(b.with_elapsed(started.elapsed()));
                }
                if let Some(b) = bar {
                    b.set_message(format!("t = {t:.3} s of {t_end} s, {steps} steps"));
                    b.set_position(((t / t_end) * BAR_LENGTH as f64) as u64);
                }
            }
            Progress::Lines(last) => {
                if last.elapsed() >= LINES_EVERY {
                    *last = Instant::now();
                    eprintln!(
                        "talus run: t = {t:.3} s of {t_end} s ({:.0} %), {steps} steps, {:.1} s",
                        100.0 * t / t_end,
                        started.elapsed().as_secs_f64()
                    );
                }
            }
        }
    }

    fn finish(self) {
        if let Progress::Bar(Some(b)) = self {
            b.finish_and_clear();
        }
    }
}

/// Runs a built scene from its initial state to `run.t_end` (see the module documentation for
/// the time stepping). On success the grid holds the state at t_end; on failure (exit status 3:
/// a non-finite state, or the step budget `run.max_steps` exhausted) it holds the last good state.
pub fn simulate(built: &mut Built, opts: &Options) -> Result<RunResult, Failure> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = opts.threads {
        if !(1..=MAX_THREADS).contains(&n) {
            return Err(Failure::input(format!(
                "invalid --threads: {n} (valid: 1 <= threads <= {MAX_THREADS})"
            )));
        }
        pool = pool.num_threads(n);
    }
    let pool = pool
        .build()
        .map_err(|e| Failure::io(format!("cannot start the worker threads: {e}")))?;
    let threads = pool.current_num_threads();
    let mut progress = Progress::new(opts.progress);
    let result = pool.install(|| step_loop(built, threads, &mut progress));
    progress.finish();
    result
}

fn step_loop(
    built: &mut Built,
    threads: usize,
    progress: &mut Progress,
) -> Result<RunResult, Failure> {
    let started = Instant::now();
    let run = built.scene.run;
    let t_end = run.t_end;
    let probe_cells: Vec<usize> = built
        .scene
        .probes
        .iter()
        .map(|p| cell_index(built, p.x, p.y))
        .collect();
    let merge_after = t_end * (1.0 - MERGE_FRACTION);
    // The k-th probe time, or t_end once the probe times reach it.
    let record_time = |k: u64| -> f64 {
        let tk = k as f64 * run.probe_interval;
        if tk < merge_after { tk } else { t_end }
    };
    let mut probes = Vec::new();
    record(built, &probe_cells, &mut probes)?;
    let mut max_depth: Vec<f64> = built.grid.cells().iter().map(|c| c.h).collect();
    let mass_initial = built.grid.volume();
    let (mut steps, mut next) = (0_u64, 1_u64);
    let (mut max_courant, mut clamped, mut retries) = (0.0_f64, 0_u64, 0_u64);
    let (mut dt_min, mut dt_min_landing, mut dt_max) = (f64::INFINITY, f64::INFINITY, 0.0_f64);
    let mut last_report = started;
    while built.grid.time() < t_end {
        let target = record_time(next);
        let budget = run.max_steps.saturating_sub(steps);
        let on_step = |g: &HostGrid<f64>, report: &StepReport<f64>| {
            let t = g.time();
            steps += 1;
            max_courant = max_courant.max(report.courant);
            clamped += u64::from(report.clamped);
            retries += u64::from(report.retries);
            dt_max = dt_max.max(report.dt);
            // A step shortened to land on the record time is not the CFL's.
            if t == target && report.cap < run.dt_max {
                dt_min_landing = dt_min_landing.min(report.dt);
            } else {
                dt_min = dt_min.min(report.dt);
            }
            max_depth
                .par_iter_mut()
                .zip(g.cells().par_iter())
                .for_each(|(m, c)| {
                    if c.h > *m {
                        *m = c.h;
                    }
                });
            if last_report.elapsed() >= PROGRESS_EVERY {
                last_report = Instant::now();
                progress.update(started, t, t_end, steps);
            }
            ControlFlow::Continue(())
        };
        let done = built
            .model
            .advance_to(&mut built.grid, target, budget, on_step)
            .map_err(Failure::from)?;
        match done.stop {
            Stop::Reached | Stop::Halted => {}
            Stop::Budget => {
                return Err(Failure::no_solution(format!(
                    "no solution: the step budget run.max_steps = {} is spent at t = {} s, before t_end = {t_end} s (raise max_steps)",
                    run.max_steps, done.t
                )));
            }
            Stop::Stalled => {
                return Err(Failure::no_solution(format!(
                    "no solution: the time step fell below the resolution of t at t = {} s, before t_end = {t_end} s",
                    done.t
                )));
            }
        }
        record(built, &probe_cells, &mut probes)?;
        next += 1;
    }
    if !dt_min.is_finite() {
        dt_min = dt_min_landing;
    }
    Ok(RunResult {
        t_end,
        steps,
        threads,
        mass_initial,
        mass_final: built.grid.volume(),
        max_courant,
        dt_min,
        dt_max,
        clamped,
        retries,
        max_depth,
        probes,
        nh_worst_residual: built.nh_worst_residual(),
        wall_seconds: started.elapsed().as_secs_f64(),
    })
}

/// The depth above which a cell counts as reached: min([`EXTENT_DEPTH`], [`EXTENT_FRACTION`] ×
/// maximum depth), at least h_dry.
pub fn extent_threshold(built: &Built, max_depth: f64) -> f64 {
    EXTENT_DEPTH
        .min(EXTENT_FRACTION * max_depth)
        .max(built.model.physics().h_dry())
}

/// The bounding box of the cells that were ever deeper than the extent threshold (cell edges, m,
/// in the scene's frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extent {
    /// Western edge (m).
    pub x_min: f64,
    /// Eastern edge (m).
    pub x_max: f64,
    /// Southern edge (m).
    pub y_min: f64,
    /// Northern edge (m).
    pub y_max: f64,
    /// Lowest bed elevation reached (m).
    pub zb_min: f64,
    /// Highest bed elevation reached (m).
    pub zb_max: f64,
}

/// Where and how deep the flow was.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DepthStats {
    /// The depth above which a cell counts as reached (m), see [`extent_threshold`].
    pub threshold: f64,
    /// Largest depth of any cell at any time (m).
    pub max_depth: f64,
    /// Centre of the cell where it occurred (m).
    pub max_depth_x: f64,
    /// Centre of the cell where it occurred (m).
    pub max_depth_y: f64,
    /// Area of the cells ever deeper than the threshold (m²).
    pub affected_area: f64,
    /// Area of the cells deeper than the threshold at t_end (m²).
    pub wet_area_final: f64,
    /// Bounding box of the cells ever deeper than the threshold (`None`: no such cell).
    pub extent: Option<Extent>,
    /// Largest speed (u² + v²)^½ at t_end of the cells deeper than the threshold (m/s).
    pub max_speed_final: f64,
    /// Volume-weighted mean speed at t_end, Σ h |u| / Σ h (m/s): near 0 once the mass has
    /// stopped.
    pub mean_speed_final: f64,
    /// Volume of the cells moving faster than [`MOVING_SPEED`] at t_end (m³).
    pub moving_volume_final: f64,
}

/// Depth statistics of a run.
pub fn depth_stats(built: &Built, r: &RunResult) -> DepthStats {
    let (nx, _) = built.grid.size();
    let g = &built.georef;
    let (dx, dy) = (g.cellsize, built.dy);
    let (mut max, mut at) = (0.0_f64, 0_usize);
    for (k, &h) in r.max_depth.iter().enumerate() {
        if h > max {
            max = h;
            at = k;
        }
    }
    let threshold = extent_threshold(built, max);
    let mut extent: Option<Extent> = None;
    let mut affected = 0_usize;
    for (k, &h) in r.max_depth.iter().enumerate() {
        if h > threshold {
            affected += 1;
            let (i, j) = ((k % nx) as f64, (k / nx) as f64);
            let zb = built.grid.bed().get(k).copied().unwrap_or_default();
            let (x0, x1) = (g.xll + i * dx, g.xll + (i + 1.0) * dx);
            let (y0, y1) = (g.yll + j * dy, g.yll + (j + 1.0) * dy);
            extent = Some(match extent {
                None => Extent {
                    x_min: x0,
                    x_max: x1,
                    y_min: y0,
                    y_max: y1,
                    zb_min: zb,
                    zb_max: zb,
                },
                Some(e) => Extent {
                    x_min: e.x_min.min(x0),
                    x_max: e.x_max.max(x1),
                    y_min: e.y_min.min(y0),
                    y_max: e.y_max.max(y1),
                    zb_min: e.zb_min.min(zb),
                    zb_max: e.zb_max.max(zb),
                },
            });
        }
    }
    let (mut wet, mut top_speed, mut momentum, mut volume) = (0_usize, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut moving = 0.0_f64;
    for c in built.grid.cells() {
        let (u, v) = velocities(built, c);
        let speed = u.hypot(v);
        momentum += c.h * speed;
        volume += c.h;
        if speed > MOVING_SPEED {
            moving += c.h;
        }
        if c.h > threshold {
            wet += 1;
            top_speed = top_speed.max(speed);
        }
    }
    DepthStats {
        threshold,
        max_depth: max,
        max_depth_x: g.xll + ((at % nx) as f64 + 0.5) * dx,
        max_depth_y: g.yll + ((at / nx) as f64 + 0.5) * dy,
        affected_area: affected as f64 * dx * dy,
        wet_area_final: wet as f64 * dx * dy,
        extent,
        max_speed_final: top_speed,
        mean_speed_final: if volume > 0.0 { momentum / volume } else { 0.0 },
        moving_volume_final: moving * dx * dy,
    }
}

/// The JSON summary of a run (`summary.json`).
pub fn summary(built: &Built, r: &RunResult) -> Result<serde_json::Value, Failure> {
    let s = &built.scene;
    let (nx, ny) = built.grid.size();
    let g = &built.georef;
    let json = |v: serde_json::Result<serde_json::Value>| {
        v.map_err(|e| Failure::io(format!("cannot render the summary: {e}")))
    };
    let stats = depth_stats(built, r);
    let relative = if r.mass_initial > 0.0 {
        (r.mass_final - r.mass_initial) / r.mass_initial
    } else {
        0.0
    };
    Ok(serde_json::json!({
        "name": s.name,
        "description": s.description,
        "t_end": r.t_end,
        "steps": r.steps,
        "cells": nx * ny,
        "nx": nx,
        "ny": ny,
        "dx": g.cellsize,
        "dy": built.dy,
        "xllcorner": g.xll,
        "yllcorner": g.yll,
        "threads": r.threads,
        "scheme": json(serde_json::to_value(s.numerics))?,
        "material": json(serde_json::to_value(s.material))?,
        "boundaries": json(serde_json::to_value(&s.boundaries))?,
        "dt_min": r.dt_min,
        "dt_max": r.dt_max,
        "dt_mean": r.t_end / r.steps.max(1) as f64,
        "max_courant": r.max_courant,
        "clamped_cells": r.clamped,
        "step_retries": r.retries,
        "mass_initial": r.mass_initial,
        "mass_final": r.mass_final,
        "mass_relative_change": relative,
        "max_depth": stats.max_depth,
        "max_depth_at": [stats.max_depth_x, stats.max_depth_y],
        "extent_threshold": stats.threshold,
        "affected_area": stats.affected_area,
        "wet_area_final": stats.wet_area_final,
        "runout_extent": json(serde_json::to_value(stats.extent))?,
        "max_speed_final": stats.max_speed_final,
        "mean_speed_final": stats.mean_speed_final,
        "moving_volume_final": stats.moving_volume_final,
        "nh_worst_residual": r.nh_worst_residual,
        "probes": s.probes.len(),
        "wall_seconds": r.wall_seconds,
        "units": "SI: m, s, m^3 (mass_* are volumes sum(h) dx dy), m^2 (areas)",
    }))
}

/// `probes.csv`: `t,probe,x,y,h,u,v,pb`.
pub fn probes_csv(scene: &Scene, r: &RunResult) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing to a Vec cannot fail.
    let _ = w.write_record(["t", "probe", "x", "y", "h", "u", "v", "pb"]);
    for p in &r.probes {
        let Some(probe) = scene.probes.get(p.probe) else {
            continue;
        };
        let _ = w.write_record([
            format!("{}", p.t),
            probe.name.clone(),
            format!("{}", probe.x),
            format!("{}", probe.y),
            format!("{}", p.h),
            format!("{}", p.u),
            format!("{}", p.v),
            format!("{}", p.pb),
        ]);
    }
    w.into_inner().unwrap_or_default()
}

/// `final.csv`: `x,y,zb,h,u,v,pb` for every cell of the grid's current state, rows from south to
/// north, x fastest.
pub fn final_csv(built: &Built) -> Result<Vec<u8>, Failure> {
    let (nx, _) = built.grid.size();
    let g = &built.georef;
    let pb = built.bed_pressure_heads()?;
    let mut t = Table::new(&["x", "y", "zb", "h", "u", "v", "pb"], false);
    let cells = built.grid.cells().iter().zip(built.grid.bed()).zip(&pb);
    for (k, ((c, zb), pb)) in cells.enumerate() {
        let x = g.xll + ((k % nx) as f64 + 0.5) * g.cellsize;
        let y = g.yll + ((k / nx) as f64 + 0.5) * built.dy;
        let (u, v) = velocities(built, c);
        t.row(&[x, y, *zb, c.h, u, v, *pb]);
    }
    Ok(t.into_bytes())
}

/// A depth field as a raster on the scene's grid and georeference, dry cells (h ≤ h_dry) 0.
pub fn depth_raster(built: &Built, depth: &[f64]) -> Raster {
    let (nx, ny) = built.grid.size();
    let hd = built.model.physics().h_dry();
    Raster {
        ncols: nx,
        nrows: ny,
        georef: built.georef,
        data: depth
            .iter()
            .zip(&built.solid)
            .map(|(&h, &wall)| match (wall, h > hd) {
                (true, _) => f64::NAN,
                (false, true) => h,
                (false, false) => 0.0,
            })
            .collect(),
    }
}

/// The names of the output files, in the order [`render_outputs`] returns them.
pub const OUTPUTS: [&str; 6] = [
    "summary.json",
    "probes.csv",
    "final.csv",
    "max_depth.asc",
    "final_depth.asc",
    "max_depth.png",
];

/// Renders every output file in memory: (name, bytes) in the order of [`OUTPUTS`]. The grid must
/// hold the state at the end of the run `r`.
pub fn render_outputs(
    built: &Built,
    r: &RunResult,
) -> Result<Vec<(&'static str, Vec<u8>)>, Failure> {
    let summary = serde_json::to_vec_pretty(&summary(built, r)?)
        .map_err(|e| Failure::io(format!("cannot render the summary: {e}")))?;
    let depth: Vec<f64> = built.grid.cells().iter().map(|c| c.h).collect();
    let png = max_depth_png(built, r)?;
    let mut files = vec![
        (OUTPUTS[0], summary),
        (OUTPUTS[1], probes_csv(&built.scene, r)),
        (OUTPUTS[2], final_csv(built)?),
        (
            OUTPUTS[3],
            depth_raster(built, &r.max_depth).to_asc().into_bytes(),
        ),
        (
            OUTPUTS[4],
            depth_raster(built, &depth).to_asc().into_bytes(),
        ),
    ];
    files.push((OUTPUTS[5], png));
    Ok(files)
}

/// The map of the maximum depth of the run `r` over the hillshade of the bed (`max_depth.png`,
/// see [`crate::io::maps`]); the grid must hold the state at the end of the run.
pub fn max_depth_png(built: &Built, r: &RunResult) -> Result<Vec<u8>, Failure> {
    let depth: Vec<f64> = built.grid.cells().iter().map(|c| c.h).collect();
    let (nx, ny) = built.grid.size();
    let stats = depth_stats(built, r);
    let title = format!("{}: maximum depth", built.scene.name);
    let subtitle = format!(
        "t = 0 to {} s; colour on a square-root scale; depths at or below {} m not coloured",
        r.t_end,
        maps::short(stats.threshold)
    );
    let map = DepthMap {
        title: &title,
        subtitle: &subtitle,
        nx,
        ny,
        xll: built.georef.xll,
        yll: built.georef.yll,
        dx: built.georef.cellsize,
        dy: built.dy,
        zb: built.grid.bed(),
        solid: &built.solid,
        depth: &r.max_depth,
        final_depth: &depth,
        threshold: stats.threshold,
    };
    maps::render(&map)
}

/// Renders the outputs of the run `r` and writes them into `dir` (created if missing), all six
/// as one (see [`write_all_atomic`]).
pub fn write_outputs(built: &Built, r: &RunResult, dir: &Path) -> Result<(), Failure> {
    let files = render_outputs(built, r)?;
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::io(format!("cannot create directory {}: {e}", dir.display())))?;
    let paths: Vec<PathBuf> = files.iter().map(|(name, _)| dir.join(name)).collect();
    let pairs: Vec<(&Path, &[u8])> = paths
        .iter()
        .zip(&files)
        .map(|(p, (_, bytes))| (p.as_path(), bytes.as_slice()))
        .collect();
    write_all_atomic(&pairs)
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
        progress: !a.quiet && (a.progress || std::io::stderr().is_terminal()),
    };
    let r = simulate(&mut built, &opts)?;
    write_outputs(&built, &r, &a.out)?;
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
        if built.dy != built.georef.cellsize {
            eprintln!(
                "note: dy = {} m differs from dx = {} m; the .asc files can only state cellsize = dx",
                built.dy, built.georef.cellsize
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
