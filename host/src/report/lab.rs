//! The dispersive laboratory cases (`talus report lab`, and a section of `talus report all`):
//! the Boussinesq step against measurements that do not come from it.
//!
//! * Dingemans's submerged bar (Dingemans 1994, Delft Hydraulics H1684.12, case A, as
//!   distributed Froude-scaled by a factor 2 in length by Ranocha & Ricchiuto's reproducibility
//!   repository): a regular wave of period 2.02·√2 s and amplitude 0.02 m on 0.8 m of still
//!   water runs over a trapezoidal bar 0.6 m high (up 1:20 from x = 11.01 m to 23.04 m, a crest
//!   to 27.04 m, down 1:10 to 33.07 m); six gauges at x = 3.04, 9.44, 20.04, 26.04, 30.44 and
//!   37.04 m record η. Behind the bar the wave splits into free higher harmonics: dispersion.
//!   The model makes the wave with the wave-maker edge (`{ wave = { ... } }`) at x = −10 m.
//! * Synolakis's solitary wave on a 1:19.85 beach (Synolakis 1987, J. Fluid Mech. 185; NTHMP
//!   benchmark BP4): still depth d, the beach toe at X0 = 19.85 d from the shoreline, a solitary
//!   wave η = H sech²(γ (x − X1)), γ = (3H/(4d))^½, u = −(g/d)^½ η, centred at X1 = X0 + L,
//!   L = arccosh(20^½)/γ (η = H/20 at the toe); profiles η/d against x/d at T = t (g/d)^½, and
//!   the run-up R/d (the highest wet bed above the still level), at H/d = 0.0185 (not breaking)
//!   and 0.3 (breaking: the default breaking criterion of the Boussinesq step,
//!   `talus_kernel::fv::nh::breaking`, makes the breaking front hydrostatic); a turbulent bed
//!   friction of Chézy's C = 50 m^½/s
//!   ([`BEACH_CHEZY`]) on the beach.
//!
//! The data files are the repository's copies in `tests/data/` (embedded at compile time); the
//! tests (`tests/tests/lab.rs`) read the same files from disk and assert the errors this module
//! measures. SI units throughout; d = 1 m for Synolakis's case (the inviscid model is
//! scale-free in x/d, η/d and T).

use crate::failure::Failure;
use crate::fv::HostGrid;
use crate::io::plot::{Axis, LegendPosition, LineChart, Marker, PALETTE, Series};
use crate::scene::{Built, Scene};
use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::path::Path;
use talus_kernel::fv::{Cell, Stop};

/// Gravity (m/s²).
pub const G: f64 = 9.81;

/// Dingemans's still water depth in the distributed (Froude-scaled) data: the offset of the
/// data's free surface (m).
pub const DINGEMANS_DEPTH: f64 = 0.8;
/// The wave's period (s): Dingemans's 2.02 s scaled by √2 (the data's zero-crossing period at
/// gauges 1 to 3 is 2.854-2.857 s).
pub const DINGEMANS_PERIOD: f64 = 2.02 * std::f64::consts::SQRT_2;
/// The wave's amplitude at the wave maker (m): Dingemans's 0.01 m scaled by 2.
pub const DINGEMANS_AMPLITUDE: f64 = 0.02;
/// The gauges (m).
pub const DINGEMANS_GAUGES: [f64; 6] = [3.04, 9.44, 20.04, 26.04, 30.44, 37.04];
/// The comparison window of each gauge in the data's clock (s): ten seconds (3.5 periods) once
/// the wave train is established there (the windows of Ranocha & Ricchiuto's figure).
pub const DINGEMANS_WINDOWS: [(f64, f64); 6] = [
    (20.0, 30.0),
    (25.0, 35.0),
    (35.0, 45.0),
    (40.0, 50.0),
    (45.0, 55.0),
    (50.0, 60.0),
];
/// The wave maker's position, the west edge (m).
pub const DINGEMANS_WEST: f64 = -10.0;
/// The east edge (m), far enough behind gauge 6 that nothing reflected there reaches it
/// within the run: the open (zero-gradient) edge reflects part of the wave train; with it at
/// 55 m the amplitude ratio at gauges 5 and 6 rose from 0.93 and 0.89 to 1.31 and 1.30.
pub const DINGEMANS_EAST: f64 = 82.0;
/// The wave maker's ramp (s): two periods.
pub const DINGEMANS_RAMP: f64 = 2.0 * DINGEMANS_PERIOD;
/// The earliest model time (s) of gauge 1's window: the ramp, the travel from the wave maker
/// at the group velocity (2.3 m/s) and two periods.
pub const DINGEMANS_READY: f64 = 18.0;

/// The bar's bed elevation (m) at x (m).
pub fn dingemans_bed(x: f64) -> f64 {
    if (11.01..23.04).contains(&x) {
        0.6 * (x - 11.01) / (23.04 - 11.01)
    } else if (23.04..27.04).contains(&x) {
        0.6
    } else if (27.04..33.07).contains(&x) {
        0.6 * (33.07 - x) / (33.07 - 27.04)
    } else {
        0.0
    }
}

/// The 1:19.85 beach of Synolakis's case.
pub const BEACH_COT: f64 = 19.85;
/// The depth above which a cell counts as wet for the run-up (m, with d = 1 m).
pub const RUNUP_WET: f64 = 1e-3;

/// Other wet depths at which the run-up is also measured (m): how much of it is a thin film.
pub const RUNUP_DEPTHS: [f64; 4] = [1e-4, 1e-3, 1e-2, 3e-2];

/// Dingemans's data (`tests/data/dingemans_bar/data_dingemans.csv`).
pub const DINGEMANS_CSV: &str =
    include_str!("../../../tests/data/dingemans_bar/data_dingemans.csv");
/// Synolakis's run-up data (`Lab_runup.txt`).
pub const SYNOLAKIS_RUNUP: &str =
    include_str!("../../../tests/data/synolakis1987_solitary_beach/Lab_runup.txt");
/// Synolakis's profiles, (H/d, T, file text).
pub const SYNOLAKIS_PROFILES: [(f64, f64, &str); 9] = [
    (
        0.0185,
        30.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_0185.t=30"),
    ),
    (
        0.0185,
        40.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_0185.t=40"),
    ),
    (
        0.0185,
        50.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_0185.t=50"),
    ),
    (
        0.0185,
        60.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_0185.t=60"),
    ),
    (
        0.0185,
        70.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_0185.t=70"),
    ),
    (
        0.3,
        15.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_3.t=15"),
    ),
    (
        0.3,
        20.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_3.t=20"),
    ),
    (
        0.3,
        25.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_3.t=25"),
    ),
    (
        0.3,
        30.0,
        include_str!("../../../tests/data/synolakis1987_solitary_beach/Case0_3.t=30"),
    ),
];

/// Dingemans's measurements: the times (s) and η (m, the still level subtracted) at the six
/// gauges.
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeData {
    /// Times (s).
    pub t: Vec<f64>,
    /// η (m) at each gauge, one value a time.
    pub eta: [Vec<f64>; 6],
}

/// Parses Dingemans's CSV (header, then time and the free surface at x1..x6, offset by
/// [`DINGEMANS_DEPTH`]).
pub fn parse_gauges(text: &str) -> Result<GaugeData, Failure> {
    let mut d = GaugeData {
        t: Vec::new(),
        eta: Default::default(),
    };
    for (n, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| Failure::input(format!("dingemans data line {}: {e}", n + 1)))?;
        if v.len() != 7 {
            return Err(Failure::input(format!(
                "dingemans data line {}: {} columns, not 7",
                n + 1,
                v.len()
            )));
        }
        d.t.push(v[0]);
        for (g, e) in d.eta.iter_mut().enumerate() {
            e.push(v[g + 1] - DINGEMANS_DEPTH);
        }
    }
    Ok(d)
}

/// Parses whitespace-separated pairs (x, y), skipping lines starting with `#`.
pub fn parse_pairs(text: &str) -> Result<Vec<(f64, f64)>, Failure> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let v: Vec<f64> = line
            .split_whitespace()
            .take(2)
            .map(|s| s.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| Failure::input(format!("data line {}: {e}", n + 1)))?;
        if v.len() != 2 {
            return Err(Failure::input(format!("data line {}: not a pair", n + 1)));
        }
        out.push((v[0], v[1]));
    }
    Ok(out)
}

/// Linear interpolation of samples (`xs` increasing) at `x`; `None` outside their range.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    crate::io::data::interpolate(xs, ys, x)
}

/// The laboratory run-up R/d at `h` (H/d): the least-squares line through the measurements
/// (H/d, R/d) with |H/d − h| ≤ `band`, at h, and the number of measurements it used.
pub fn lab_runup(runup: &[(f64, f64)], h: f64, band: f64) -> Option<(f64, usize)> {
    let pts: Vec<(f64, f64)> = runup
        .iter()
        .copied()
        .filter(|(x, _)| (x - h).abs() <= band)
        .collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return None;
    }
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    Some((my + slope * (h - mx), pts.len()))
}

/// The grid spacing (m) and the pressure of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Cell size (m).
    pub dx: f64,
    /// With the Boussinesq correction (α = 3), or hydrostatic.
    pub boussinesq: bool,
    /// The east (open) edge (m).
    pub east: f64,
}

/// The 1-D scene text of a channel from `x0` of `nx` cells of `dx`, water at rest to `level`
/// over `terrain` (TOML lines), with `west` and `east` boundaries and the numerics lines.
fn scene_text(
    name: &str,
    (nx, dx, x0): (usize, f64, f64),
    terrain: &str,
    material: &str,
    level: f64,
    (west, east): (&str, &str),
    numerics: &str,
) -> String {
    format!(
        "name = \"{name}\"\ndescription = \"a dispersive laboratory case\"\n\
         [grid]\nnx = {nx}\nny = 1\ndx = {dx}\nx0 = {x0}\n\
         [terrain]\n{terrain}\n\
         [material]\n{material}\ng = {G}\n\
         [[release]]\nshape = \"lake\"\nlevel = {level}\n\
         [boundaries]\nwest = {west}\neast = {east}\n\
         [numerics]\nflux = \"hllc\"\nreconstruction = \"minmod\"\ncfl = 0.45\n{numerics}\n\
         [run]\nt_end = 1.0\nprobe_interval = 1.0\n"
    )
}

fn pressure_lines(boussinesq: bool, froude_off: Option<f64>) -> String {
    if boussinesq {
        let mut s = "pressure = \"boussinesq\"\nalpha = 3.0\nnh_sweeps = 1\n".to_string();
        if let Some(f) = froude_off {
            let _ = writeln!(s, "nh_off_froude = {f}");
        }
        s
    } else {
        "pressure = \"hydrostatic\"\n".to_string()
    }
}

/// The scene of Dingemans's flume (TOML): [`DINGEMANS_WEST`] to [`DINGEMANS_EAST`] in cells of
/// `res.dx`, over a flat bed (the bar is set by [`dingemans_built`]), the wave maker west, open
/// east.
pub fn dingemans_scene(res: Resolution) -> Result<Scene, Failure> {
    let nx = ((res.east - DINGEMANS_WEST) / res.dx).round() as usize;
    let west = format!(
        "{{ wave = {{ level = {DINGEMANS_DEPTH}, amplitude = {DINGEMANS_AMPLITUDE}, period = \
         {DINGEMANS_PERIOD}, ramp = {DINGEMANS_RAMP} }} }}"
    );
    let text = scene_text(
        "dingemans-bar",
        (nx, res.dx, DINGEMANS_WEST),
        "kind = \"flat\"\nelevation = 0.0",
        "kind = \"water\"",
        DINGEMANS_DEPTH,
        (&west, "\"open\""),
        &pressure_lines(res.boussinesq, None),
    );
    Scene::from_toml(&text, "dingemans-bar.toml")
}

/// Builds `scene` and lays `bed` (of the cell centre's x, m) under it, water at rest to
/// `level`, with the correction's storage if `dispersive`.
fn with_bed(
    scene: &Scene,
    bed: impl Fn(f64) -> f64,
    level: f64,
    dispersive: bool,
) -> Result<Built, Failure> {
    let mut built = scene.build(Path::new("."))?;
    let (nx, ny) = built.grid.size();
    let (dx, dy) = built.grid.spacing();
    let x0 = scene.grid.x0;
    let zb: Vec<f64> = (0..nx * ny)
        .map(|k| bed(x0 + ((k % nx) as f64 + 0.5) * dx))
        .collect();
    let mut grid = HostGrid::new(nx, ny, dx, dy, zb.clone())?;
    if dispersive {
        grid = grid.with_dispersion();
    }
    for (k, z) in zb.iter().enumerate() {
        let h = (level - z).max(0.0);
        grid.set(
            k % nx,
            k / nx,
            Cell {
                h,
                hu: 0.0,
                hv: 0.0,
            },
        )?;
    }
    built.grid = grid;
    Ok(built)
}

/// Dingemans's flume built: the scene of [`dingemans_scene`] over the bar.
pub fn dingemans_built(res: Resolution) -> Result<Built, Failure> {
    with_bed(
        &dingemans_scene(res)?,
        dingemans_bed,
        DINGEMANS_DEPTH,
        res.boussinesq,
    )
}

/// The free surface z_b + h (m) at `x` (m), interpolated linearly between cell centres.
fn surface_at(grid: &HostGrid<f64>, x0: f64, x: f64) -> f64 {
    let (nx, _) = grid.size();
    let (dx, _) = grid.spacing();
    let s = ((x - x0) / dx - 0.5).clamp(0.0, (nx - 1) as f64);
    let i = (s.floor() as usize).min(nx.saturating_sub(2));
    let f = s - i as f64;
    let at = |k: usize| grid.cells()[k].h + grid.bed()[k];
    (1.0 - f) * at(i) + f * at((i + 1).min(nx - 1))
}

/// A run's gauge records: the model's times (s) and η (m) at the six gauges after every step,
/// and the run's steps and wall time (s).
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeRun {
    /// Times (s).
    pub t: Vec<f64>,
    /// η (m) at each gauge.
    pub eta: [Vec<f64>; 6],
    /// Steps taken.
    pub steps: u64,
    /// Wall time (s).
    pub seconds: f64,
}

/// Runs Dingemans's flume to `t_end` (s) and records η at the gauges after every step.
pub fn dingemans_run(res: Resolution, t_end: f64) -> Result<GaugeRun, Failure> {
    let mut built = dingemans_built(res)?;
    let x0 = built.scene.grid.x0;
    let started = std::time::Instant::now();
    let mut run = GaugeRun {
        t: vec![0.0],
        eta: DINGEMANS_GAUGES.map(|x| vec![surface_at(&built.grid, x0, x) - DINGEMANS_DEPTH]),
        steps: 0,
        seconds: 0.0,
    };
    let done = built
        .model
        .advance_to(&mut built.grid, t_end, 10_000_000, |g, _| {
            run.t.push(g.time());
            for (k, x) in DINGEMANS_GAUGES.iter().enumerate() {
                run.eta[k].push(surface_at(g, x0, *x) - DINGEMANS_DEPTH);
            }
            ControlFlow::Continue(())
        })?;
    if done.stop != Stop::Reached {
        return Err(Failure::input(format!(
            "dingemans: stopped at t = {} s ({:?})",
            done.t, done.stop
        )));
    }
    run.steps = done.steps;
    run.seconds = started.elapsed().as_secs_f64();
    Ok(run)
}

/// The model run against the data at one gauge, over its window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaugeError {
    /// RMS of η_model − η_data over the window, over the RMS of η_data (–).
    pub nrms: f64,
    /// RMS of η_model over RMS of η_data (–).
    pub amplitude: f64,
    /// The lag (s) of the model behind the data that best correlates them, in (−T/2, T/2].
    pub lag: f64,
}

/// The data times of window `w` (s).
fn window_samples(data: &GaugeData, g: usize) -> Vec<(f64, f64)> {
    let (a, b) = DINGEMANS_WINDOWS[g];
    data.t
        .iter()
        .zip(&data.eta[g])
        .filter(|(t, _)| **t >= a && **t <= b)
        .map(|(t, e)| (*t, *e))
        .collect()
}

/// The model's η at gauge `g` at data time `t` with the clock shift `shift` (model time =
/// data time + shift).
fn model_at(run: &GaugeRun, g: usize, t: f64, shift: f64) -> f64 {
    interpolate(&run.t, &run.eta[g], t + shift).unwrap_or(f64::NAN)
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        (s / n as f64).sqrt()
    }
}

/// The error at gauge `g` with the clock shift `shift` (s).
pub fn gauge_error(run: &GaugeRun, data: &GaugeData, g: usize, shift: f64) -> GaugeError {
    let w = window_samples(data, g);
    let diff = rms(w.iter().map(|(t, e)| model_at(run, g, *t, shift) - e));
    let norm = rms(w.iter().map(|(_, e)| *e));
    let model = rms(w.iter().map(|(t, _)| model_at(run, g, *t, shift)));
    // The lag: the best of lags in steps of 5 ms over one period.
    let period = DINGEMANS_PERIOD;
    let n = (period / 0.005).round() as i64;
    let mut best = (f64::MIN, 0.0);
    for k in (-n / 2 + 1)..=(n / 2) {
        let lag = k as f64 * 0.005;
        let c: f64 = w
            .iter()
            .map(|(t, e)| model_at(run, g, t + lag, shift) * e)
            .sum();
        if c > best.0 {
            best = (c, lag);
        }
    }
    GaugeError {
        nrms: diff / norm,
        amplitude: model / norm,
        lag: best.1,
    }
}

/// The clock shift (s, model time = data time + shift) that minimises the RMS difference at
/// gauge 1 over its window, among shifts in [`DINGEMANS_READY`] − 20 s + [0, T) in steps of
/// 5 ms: the data's clock is that of Ranocha & Ricchiuto's initial wave train, which a wave
/// maker does not have, so one phase is fitted at the first gauge and the other five are
/// predictions.
pub fn fit_shift(run: &GaugeRun, data: &GaugeData) -> f64 {
    let lo = DINGEMANS_READY - DINGEMANS_WINDOWS[0].0;
    let n = (DINGEMANS_PERIOD / 0.005).ceil() as usize;
    let w = window_samples(data, 0);
    let mut best = (f64::MAX, lo);
    for k in 0..n {
        let s = lo + k as f64 * 0.005;
        let e = rms(w.iter().map(|(t, e)| model_at(run, 0, *t, s) - e));
        if e < best.0 {
            best = (e, s);
        }
    }
    best.1
}

/// The model time (s) a Dingemans run needs: the last window's end at the latest shift.
pub fn dingemans_t_end() -> f64 {
    DINGEMANS_READY - DINGEMANS_WINDOWS[0].0 + DINGEMANS_PERIOD + DINGEMANS_WINDOWS[5].1 + 1.0
}

/// Dingemans's case with the correction and hydrostatic, run side by side on two threads.
pub fn dingemans_pair(
    dx: f64,
    data: &GaugeData,
) -> (Result<Dingemans, Failure>, Result<Dingemans, Failure>) {
    let res = |boussinesq| Resolution {
        dx,
        boussinesq,
        east: DINGEMANS_EAST,
    };
    std::thread::scope(|s| {
        let h = s.spawn(|| dingemans(res(false), data));
        let b = dingemans(res(true), data);
        let h = h
            .join()
            .unwrap_or_else(|_| Err(Failure::input("dingemans: the hydrostatic run panicked")));
        (b, h)
    })
}

/// Dingemans's case compared: the shift and the errors at each gauge.
#[derive(Debug, Clone, PartialEq)]
pub struct Dingemans {
    /// The run.
    pub run: GaugeRun,
    /// Its clock shift (s).
    pub shift: f64,
    /// The error at each gauge.
    pub errors: [GaugeError; 6],
}

/// Runs Dingemans's case at `res` and compares it with `data`.
pub fn dingemans(res: Resolution, data: &GaugeData) -> Result<Dingemans, Failure> {
    let run = dingemans_run(res, dingemans_t_end())?;
    let shift = fit_shift(&run, data);
    let errors = [0, 1, 2, 3, 4, 5].map(|g| gauge_error(&run, data, g, shift));
    Ok(Dingemans { run, shift, errors })
}

/// One of Synolakis's runs: H/d, the profile times T, the resolution, the breaking switch.
#[derive(Debug, Clone, PartialEq)]
pub struct BeachCase {
    /// H/d.
    pub height: f64,
    /// The profile times T = t (g/d)^½.
    pub times: Vec<f64>,
    /// The run's end T.
    pub t_end: f64,
    /// The onshore (negative) and offshore ends of the grid (x/d).
    pub extent: (f64, f64),
    /// Cell size (x/d).
    pub dx: f64,
    /// The Froude number of the switch-off (None: never).
    pub froude_off: Option<f64>,
    /// With the correction.
    pub boussinesq: bool,
    /// Chézy's C² (m/s²) of a turbulent bed friction g |u|²/C² (Voellmy with μ = 0); None:
    /// frictionless.
    pub chezy: Option<f64>,
}

/// The BP4 wave's γ d = (3H/(4d))^½ and its centre X1/d = X0/d + arccosh(20^½)/γ.
pub fn solitary_start(height: f64) -> (f64, f64) {
    let gamma = (0.75 * height).sqrt();
    (gamma, BEACH_COT + 20f64.sqrt().acosh() / gamma)
}

/// The scene of Synolakis's beach (TOML, d = 1 m): the beach rising westwards from the toe at
/// x = 19.85 m, the shoreline at x = 0, a lake at 1 m, a wall on the beach (never reached) and
/// an open edge offshore.
pub fn beach_scene(c: &BeachCase) -> Result<Scene, Failure> {
    let nx = ((c.extent.1 - c.extent.0) / c.dx).round() as usize;
    let slope_deg = (1.0 / BEACH_COT).atan().to_degrees();
    let terrain =
        format!("kind = \"slope-to-flat\"\nslope_deg = {slope_deg}\nx_break = {BEACH_COT}");
    let text = scene_text(
        "synolakis-beach",
        (nx, c.dx, c.extent.0),
        &terrain,
        &match c.chezy {
            Some(xi) => format!("kind = \"voellmy\"\nmu = 0.0\nxi = {xi}\nk = 1.0"),
            None => "kind = \"water\"".to_string(),
        },
        1.0,
        ("\"wall\"", "\"open\""),
        &pressure_lines(c.boussinesq, c.froude_off),
    );
    Scene::from_toml(&text, "synolakis-beach.toml")
}

/// A beach run: the model's profiles (x/d, η/d at the cell centres; the surface is the bed
/// where dry) at the case's times, and the run-up R/d.
#[derive(Debug, Clone, PartialEq)]
pub struct BeachRun {
    /// The profiles, one per time.
    pub profiles: Vec<Vec<(f64, f64)>>,
    /// The highest bed elevation of a wet cell (h > [`RUNUP_WET`]) over the run, above the
    /// still level, over d.
    pub runup: f64,
    /// The same at the wet depths of [`RUNUP_DEPTHS`] (m).
    pub runup_at: [f64; 4],
    /// The largest |u| (m/s) of a cell deeper than [`RUNUP_WET`] over the run.
    pub max_speed: f64,
    /// Steps.
    pub steps: u64,
    /// Wall time (s).
    pub seconds: f64,
}

/// Runs one of Synolakis's cases.
pub fn beach_run(c: &BeachCase) -> Result<BeachRun, Failure> {
    let scene = beach_scene(c)?;
    let mut built = scene.build(Path::new("."))?;
    let (nx, _) = built.grid.size();
    let (dx, _) = built.grid.spacing();
    let x0 = scene.grid.x0;
    let (gamma, x1) = solitary_start(c.height);
    for i in 0..nx {
        let x = x0 + (i as f64 + 0.5) * dx;
        let h0 = built.grid.cells()[i].h;
        if h0 > 0.0 {
            let s = 1.0 / (gamma * (x - x1)).cosh();
            let eta = c.height * s * s;
            let h = h0 + eta;
            let u = -G.sqrt() * eta;
            built.grid.set(
                i,
                0,
                Cell {
                    h,
                    hu: h * u,
                    hv: 0.0,
                },
            )?;
        }
    }
    let started = std::time::Instant::now();
    let scale = 1.0 / G.sqrt();
    let mut runup = f64::MIN;
    let mut runup_at = [f64::MIN; 4];
    let mut max_speed = 0.0_f64;
    let mut profiles = Vec::new();
    let mut steps = 0;
    let mut stops: Vec<f64> = c.times.clone();
    stops.push(c.t_end);
    for (k, t) in stops.iter().enumerate() {
        let done = built
            .model
            .advance_to(&mut built.grid, t * scale, 10_000_000, |g, _| {
                for (cell, z) in g.cells().iter().zip(g.bed()) {
                    if cell.h > RUNUP_WET {
                        runup = runup.max(z - 1.0);
                        max_speed = max_speed.max((cell.hu / cell.h).abs());
                    }
                    for (r, w) in runup_at.iter_mut().zip(RUNUP_DEPTHS) {
                        if cell.h > w {
                            *r = r.max(z - 1.0);
                        }
                    }
                }
                ControlFlow::Continue(())
            })?;
        if done.stop != Stop::Reached {
            return Err(Failure::input(format!(
                "synolakis: stopped at t = {} s ({:?})",
                done.t, done.stop
            )));
        }
        steps += done.steps;
        if k < c.times.len() {
            let g = &built.grid;
            profiles.push(
                (0..nx)
                    .map(|i| {
                        (
                            x0 + (i as f64 + 0.5) * dx,
                            g.cells()[i].h + g.bed()[i] - 1.0,
                        )
                    })
                    .collect(),
            );
        }
    }
    Ok(BeachRun {
        profiles,
        runup,
        runup_at,
        max_speed,
        steps,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The RMS of model − data over the data points of one profile (η/d), over H/d.
pub fn profile_error(model: &[(f64, f64)], data: &[(f64, f64)], height: f64) -> f64 {
    let (xs, ys): (Vec<f64>, Vec<f64>) = model.iter().copied().unzip();
    rms(data
        .iter()
        .map(|(x, e)| interpolate(&xs, &ys, *x).unwrap_or(f64::NAN) - e))
        / height
}

/// Chézy's C² (m/s²) of the beach runs' bed friction, g |u|²/C² per unit depth (Voellmy with
/// μ = 0): C = 50 m^½/s, Manning's n ≈ 0.01 s/m^⅓ of a smooth laboratory beach scaled to
/// d = 1 m (n ∝ d^⅙ from d ≈ 0.2-0.3 m) at uprush depths of a few centimetres. Without it
/// the frictionless uprush runs on as a film of millimetres (`tests/tests/lab.rs` prints the
/// run-up at several wet depths, with and without it).
pub const BEACH_CHEZY: f64 = 2500.0;

/// The two beach cases of the report and the tests, in cells of d/20 with the bed friction of
/// [`BEACH_CHEZY`]: H/d = 0.0185 over x/d ∈ [−5, 65] to T = 72 (the run-up is at T ≈ 55-60),
/// and H/d = 0.3, breaking, over [−20, 45] to T = 45; with the correction (`boussinesq`) or
/// without.
pub fn beach_cases(boussinesq: bool) -> [BeachCase; 2] {
    [
        BeachCase {
            height: 0.0185,
            times: vec![30.0, 40.0, 50.0, 60.0, 70.0],
            t_end: 72.0,
            extent: (-5.0, 65.0),
            dx: 0.05,
            froude_off: None,
            boussinesq,
            chezy: Some(BEACH_CHEZY),
        },
        BeachCase {
            height: 0.3,
            times: vec![15.0, 20.0, 25.0, 30.0],
            t_end: 45.0,
            extent: (-20.0, 45.0),
            dx: 0.05,
            froude_off: None,
            boussinesq,
            chezy: Some(BEACH_CHEZY),
        },
    ]
}

/// One beach case compared: the run, the error of each profile and the lab's run-up.
#[derive(Debug, Clone, PartialEq)]
pub struct Beach {
    /// The case.
    pub case: BeachCase,
    /// The run.
    pub run: BeachRun,
    /// The data profiles at the case's times.
    pub data: Vec<Vec<(f64, f64)>>,
    /// The error of each profile ([`profile_error`]).
    pub errors: Vec<f64>,
    /// The lab's run-up at H/d ([`lab_runup`]) and the measurements it rests on.
    pub lab_runup: (f64, usize),
}

/// The band of H/d within which the lab's run-ups are fitted (±0.006 about 0.0185, ±0.04
/// about 0.3: the measurements nearest each case, 10 and 11 of them).
pub fn runup_band(height: f64) -> f64 {
    if height < 0.1 { 0.006 } else { 0.04 }
}

/// Runs one beach case and compares it with the data (the profiles of `profiles`, in the order
/// of the case's times, and the run-up measurements).
pub fn beach(
    case: BeachCase,
    profiles: Vec<Vec<(f64, f64)>>,
    runup: &[(f64, f64)],
) -> Result<Beach, Failure> {
    let run = beach_run(&case)?;
    let errors = run
        .profiles
        .iter()
        .zip(&profiles)
        .map(|(m, d)| profile_error(m, d, case.height))
        .collect();
    let lab = lab_runup(runup, case.height, runup_band(case.height))
        .ok_or_else(|| Failure::input("no run-up measurements near H/d"))?;
    Ok(Beach {
        case,
        run,
        data: profiles,
        errors,
        lab_runup: lab,
    })
}

/// The embedded profiles of H/d = `height`, in time order.
pub fn embedded_profiles(height: f64) -> Result<Vec<Vec<(f64, f64)>>, Failure> {
    SYNOLAKIS_PROFILES
        .iter()
        .filter(|(h, _, _)| *h == height)
        .map(|(_, _, text)| parse_pairs(text))
        .collect()
}

/// Everything of the section.
#[derive(Debug, Clone, PartialEq)]
pub struct Lab {
    /// Dingemans with the correction and hydrostatic.
    pub dingemans: [Dingemans; 2],
    /// The cell size of the Dingemans runs (m).
    pub dingemans_dx: f64,
    /// The data.
    pub gauges: GaugeData,
    /// Synolakis's two cases with the correction.
    pub beaches: Vec<Beach>,
}

/// The cell size of the Dingemans runs (m): 5 cm, 30 cells per wavelength of the third
/// harmonic behind the bar (1.5 m at 0.8 m depth); cells of 4 cm change the errors at the
/// gauges by at most 0.09 in nRMS.
pub const DINGEMANS_DX: f64 = 0.05;

/// Runs the section's cases (`quick`: Dingemans in cells of 20 cm, the beaches in cells of d/5:
/// the plots and the tables, not the accuracy).
pub fn measure(quick: bool) -> Result<Lab, Failure> {
    let gauges = parse_gauges(DINGEMANS_CSV)?;
    let dx = if quick {
        2.0 * DINGEMANS_DX
    } else {
        DINGEMANS_DX
    };
    let (a, b) = dingemans_pair(dx, &gauges);
    let dingemans = [a?, b?];
    let runup = parse_pairs(SYNOLAKIS_RUNUP)?;
    let mut beaches = Vec::new();
    for mut c in beach_cases(true) {
        if quick {
            c.dx *= 4.0;
        }
        let p = embedded_profiles(c.height)?;
        beaches.push(beach(c, p, &runup)?);
    }
    Ok(Lab {
        dingemans,
        dingemans_dx: dx,
        gauges,
        beaches,
    })
}

/// The vertical offset between gauges in the Dingemans chart (m).
const GAUGE_OFFSET: f64 = 0.08;

/// Dingemans's gauges: the data (dots) and the two models over each gauge's window, offset
/// upwards by gauge.
pub fn dingemans_chart(lab: &Lab) -> LineChart {
    let mut chart = LineChart::new(
        "Dingemans's submerged bar: η at gauges 1-6 (offset 0.08 m apart)",
        Axis::new("t, data clock (s)"),
        Axis::new("η + 0.08 (gauge − 1) (m)").range(-0.04, 6.0 * GAUGE_OFFSET),
    )
    .subtitle(format!(
        "T = {DINGEMANS_PERIOD:.3} s, A = {DINGEMANS_AMPLITUDE} m, depth {DINGEMANS_DEPTH} m; \
         Δx = {} m; model clock shifted to fit gauge 1",
        lab.dingemans_dx
    ))
    .legend(LegendPosition::UpperLeft);
    chart.size = (1100, 900);
    for (g, &(a, b)) in DINGEMANS_WINDOWS.iter().enumerate() {
        let off = g as f64 * GAUGE_OFFSET;
        let pts = window_samples(&lab.gauges, g)
            .into_iter()
            .map(|(t, e)| (t, e + off))
            .collect();
        let label = |s: &str| if g == 0 { s.to_string() } else { String::new() };
        let mut dots = Series::markers(label("data"), pts, PALETTE[0], Marker::Dot);
        dots.marker_size = 2;
        chart.push(dots);
        for (k, d) in lab.dingemans.iter().enumerate() {
            let pts = d
                .run
                .t
                .iter()
                .zip(&d.run.eta[g])
                .map(|(t, e)| (t - d.shift, e + off))
                .filter(|(t, _)| *t >= a && *t <= b)
                .collect();
            let name = if k == 0 {
                "Boussinesq α = 3"
            } else {
                "hydrostatic"
            };
            let s = Series::line(label(name), pts, PALETTE[1 + k]);
            chart.push(if k == 1 {
                s.with_line(crate::io::plot::Line::Dashed)
            } else {
                s
            });
        }
    }
    chart
}

/// One beach case's profiles: data (dots) and model (line), offset upwards by time.
pub fn beach_chart(b: &Beach) -> LineChart {
    let h = b.case.height;
    let off = 1.5 * h;
    let mut chart = LineChart::new(
        format!("Synolakis's solitary wave on a 1:19.85 beach, H/d = {h}"),
        Axis::new("x/d (shoreline at 0)"),
        Axis::new(format!("η/d + {off:.3} k (k-th time)")),
    )
    .subtitle(format!(
        "times T = t (g/d)^½ = {:?} from the bottom; Δx = {} d{}",
        b.case.times,
        b.case.dx,
        match b.case.froude_off {
            Some(f) => format!("; correction off where F > {f}"),
            None => String::new(),
        }
    ))
    .legend(LegendPosition::UpperRight);
    let (lo, hi) = (
        b.data
            .iter()
            .flatten()
            .map(|p| p.0)
            .fold(f64::MAX, f64::min)
            - 1.0,
        b.data
            .iter()
            .flatten()
            .map(|p| p.0)
            .fold(f64::MIN, f64::max)
            + 1.0,
    );
    for (k, (m, d)) in b.run.profiles.iter().zip(&b.data).enumerate() {
        let o = off * k as f64;
        let label = |s: &str| if k == 0 { s.to_string() } else { String::new() };
        chart.push(Series::markers(
            label("data"),
            d.iter().map(|(x, e)| (*x, e + o)).collect(),
            PALETTE[0],
            Marker::Circle,
        ));
        // The model's surface where it is wet (on the dry beach it is the bed, −x/(19.85 d)).
        chart.push(Series::line(
            label("Boussinesq α = 3"),
            m.iter()
                .filter(|(x, e)| *x >= lo && *x <= hi && *e > -x / BEACH_COT + RUNUP_WET)
                .map(|(x, e)| (*x, e + o))
                .collect(),
            PALETTE[1],
        ));
    }
    chart
}

/// The PNG stems of the section's plots, in the order the section shows them.
pub const PLOTS: [&str; 3] = ["lab_dingemans", "lab_synolakis_0185", "lab_synolakis_03"];

/// The section's charts, by stem.
pub fn charts(lab: &Lab) -> Vec<(&'static str, LineChart)> {
    let mut v = vec![(PLOTS[0], dingemans_chart(lab))];
    for (stem, b) in PLOTS[1..].iter().zip(&lab.beaches) {
        v.push((*stem, beach_chart(b)));
    }
    v
}

/// The section in markdown, the plots linked as `STEM.png`.
pub fn render_markdown(lab: &Lab) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# The dispersive laboratory cases\n");
    let [bq, hy] = &lab.dingemans;
    let _ = writeln!(
        s,
        "**Dingemans's submerged bar** (Dingemans 1994, case A, Froude-scaled ×2 as distributed \
         by Ranocha & Ricchiuto 2025; `tests/data/dingemans_bar`): a wave of period \
         {DINGEMANS_PERIOD:.3} s and amplitude {DINGEMANS_AMPLITUDE} m made by the wave-maker \
         edge at x = {DINGEMANS_WEST} m on {DINGEMANS_DEPTH} m of still water, over a bar 0.6 m \
         high from x = 11.01 m to 33.07 m (slopes 1:20 and 1:10, crest 23.04-27.04 m), open \
         edge at x = {DINGEMANS_EAST} m; 1-D, cells of {} m, HLLC-MUSCL (minmod). The data's \
         clock is that of an initial wave train, so the model's clock is shifted by one constant \
         fitted at gauge 1 (Boussinesq {:.3} s, hydrostatic {:.3} s); gauges 2-6 are \
         predictions. Per gauge over its 10 s window: the RMS of η_model − η_data over the RMS \
         of η_data (nRMS), the ratio of the RMS values (amplitude), and the lag of best \
         correlation (in periods).\n",
        lab.dingemans_dx, bq.shift, hy.shift
    );
    let _ = writeln!(
        s,
        "| gauge | x (m) | window (s) | nRMS Boussinesq | amplitude | lag (T) | nRMS hydrostatic | amplitude | lag (T) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for g in 0..6 {
        let (a, b) = (bq.errors[g], hy.errors[g]);
        let _ = writeln!(
            s,
            "| {} | {:.2} | {:.0}-{:.0} | {:.3} | {:.3} | {:+.3} | {:.3} | {:.3} | {:+.3} |",
            g + 1,
            DINGEMANS_GAUGES[g],
            DINGEMANS_WINDOWS[g].0,
            DINGEMANS_WINDOWS[g].1,
            a.nrms,
            a.amplitude,
            a.lag / DINGEMANS_PERIOD,
            b.nrms,
            b.amplitude,
            b.lag / DINGEMANS_PERIOD
        );
    }
    let _ = writeln!(
        s,
        "\nRuns: Boussinesq {} steps in {:.1} s, hydrostatic {} steps in {:.1} s.\n",
        bq.run.steps, bq.run.seconds, hy.run.steps, hy.run.seconds
    );
    let _ = writeln!(s, "![Dingemans's gauges](lab_dingemans.png)\n");
    let _ = writeln!(
        s,
        "**Synolakis's solitary wave on a 1:19.85 beach** (Synolakis 1987; NTHMP BP4; \
         `tests/data/synolakis1987_solitary_beach`): d = 1 m, the beach toe at x = 19.85 d, \
         η = H sech²(γ(x − X1)), γ = (3H/4d)^½, X1 = 19.85 d + arccosh(√20)/γ, \
         u = −(g/d)^½ η; wall far up the beach, open edge offshore; Boussinesq α = 3; bed \
         friction g|u|²/C² with Chézy's C = {:.0} m^½/s. Error of \
         a profile: the RMS of η_model − η_data over its data points, over H. Run-up: the \
         highest bed under a cell deeper than {RUNUP_WET} m over the run, above the still \
         level, over d; the lab's run-up at H/d is the least-squares line through the \
         measurements within a band of H/d about it. At H/d = 0.3 the wave breaks: the \
         Boussinesq step's default breaking criterion (a steep, compressive front of a bore \
         stronger than F_b = 1.3) makes the front hydrostatic.\n",
        BEACH_CHEZY.sqrt()
    );
    let _ = writeln!(
        s,
        "| H/d | Δx/d | profile errors (T: error/H) | R/d model | R/d lab (n) | run |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for b in &lab.beaches {
        let errs: Vec<String> = b
            .case
            .times
            .iter()
            .zip(&b.errors)
            .map(|(t, e)| format!("{t:.0}: {e:.3}"))
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.4} | {:.4} ({}) | {} steps, {:.1} s |",
            b.case.height,
            b.case.dx,
            errs.join(", "),
            b.run.runup,
            b.lab_runup.0,
            b.lab_runup.1,
            b.run.steps,
            b.run.seconds
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "![Synolakis, H/d = 0.0185](lab_synolakis_0185.png)\n");
    let _ = writeln!(s, "![Synolakis, H/d = 0.3](lab_synolakis_03.png)\n");
    s
}
