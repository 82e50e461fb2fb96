//! The outputs of a run, rendered in memory from its [`RunResult`] and the grid's state at its
//! end, then written as one: `talus run SCENE --out DIR` writes them into DIR.
//!
//! | file | content |
//! |---|---|
//! | `summary.json` | the scene, the scheme, the step statistics, volumes, maximum depth, affected area, run-out extent, the areas above the `[summary]` thresholds (`area_above`), the run-out along the flow with fall height and travel angle (`runout`, [`crate::simulate::runout`]), wall time |
//! | `probes.csv` | `t,probe,x,y,h,u,v,pb`: the cell containing each probe at t = 0, every `probe_interval` and t_end |
//! | `final.csv` | `x,y,zb,h,u,v,pb` for every cell at t_end, rows from south to north, x fastest |
//! | `peak_depth.asc` | maximum depth over the run (m), on the scene's grid and georeference |
//! | `final_depth.asc` | depth at t_end (m), same grid |
//! | `peak_speed.asc` | maximum speed (m/s) while deeper than the run's flow depth ([`super::flow_depth`]) |
//! | `peak_pressure.asc` | peak impact pressure ρ \|u\|² (Pa), ρ the material's `density` |
//! | `peak_basal_pressure.asc` | peak basal normal stress ρ (g h + p_nh) (Pa), eq. (32) at the bed |
//! | `arrival_time.asc` | first time deeper than the flow depth (s); NODATA: never reached |
//! | `depth_t<t>.asc`, `speed_t<t>.asc` | depth (m) and speed (m/s) at each of `run.snapshot_times`, `<t>` the time in s as [`snapshot_labels`] writes it (`depth_t012.5.asc`) |
//! | `*.prj` | beside each `.asc`: the terrain's coordinate system (the DEM's `.prj`), where it has one |
//! | `*.tif` | instead of each `.asc` and `.prj` when the DEM is a GeoTIFF: 64-bit floats carrying the DEM's GeoKeys |
//! | `peak_depth.png` | map of the maximum depth over a hillshade of the bed ([`crate::io::maps`]) |
//! | `peak_speed.png`, `peak_pressure.png` | the same for the peak speed and the peak impact pressure (kPa) |
//!
//! With `[run] maps = false` the three maps are not drawn (a 1-D run's fixed cost is mostly
//! theirs); every other file is the same. Files of an earlier run in the directory that this
//! run does not write are removed ([`write_outputs`]).
//!
//! Velocities are u = hU/h, v = hV/h, zero in dry cells (h ≤ h_dry), as the kernel defines them;
//! `pb` is the bed pressure head (τ_zz)_b/(ρ g) (m) of the physics,
//! [`Built::bed_pressure_heads`](crate::scene::Built::bed_pressure_heads) (hydrostatic: h; with
//! `pressure = "boussinesq"`, (g h + p_nh)/g of eq. 32 at the bed, clamped at 0). In the
//! `.asc` files a dry cell (h ≤ h_dry) is 0, not NODATA, so that a GIS shows the extent of the
//! flow against a defined background; only wall cells (a DEM's NODATA with `nodata = "wall"`) are
//! NODATA, as in the input, and `final.csv` gives them their wall elevation. The rasters are
//! written by [`raster_files`]: ESRI ASCII on a DEM in that format or an analytic terrain (with
//! `dx` and `dy` header keys on a grid of dy ≠ dx), GeoTIFF on a GeoTIFF DEM; NODATA is −9999.

use crate::failure::Failure;
use crate::io::maps::{self, DepthMap};
use crate::io::output::{Table, write_all_atomic};
use crate::io::raster::Raster;
use crate::io::raster_file::raster_files;
use crate::scene::{Built, Scene};
use crate::simulate::runout::{Runout, areas_above, runout};
use crate::simulate::{RunResult, Snapshot, velocities};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The depth above which a cell counts as reached by the flow (affected area, run-out extent,
/// coloured on the map): min(1 cm, 1 % of the maximum depth), and at least h_dry.
pub const EXTENT_DEPTH: f64 = 0.01;

/// Fraction of the maximum depth in [`EXTENT_DEPTH`].
pub const EXTENT_FRACTION: f64 = 0.01;

/// A cell moving faster than this (m/s) at t_end counts as still moving (`moving_volume_final`).
pub const MOVING_SPEED: f64 = 0.1;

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

/// The largest finite value of `values` (row-major on the scene's grid) as JSON, mapped
/// through `to` (increasing: the peak of ρ u² is where u peaks): the value, the centre of its
/// cell, and whether that cell lies on the grid's edge or next to a wall cell (where a maximum
/// may be the wall's doing: a flow banked against it, or leaving the domain).
fn peak_json(built: &Built, values: &[f64], to: impl Fn(f64) -> f64) -> serde_json::Value {
    let mut best: Option<(f64, usize)> = None;
    for (k, &v) in values.iter().enumerate() {
        if v.is_finite() && best.is_none_or(|(b, _)| v > b) {
            best = Some((v, k));
        }
    }
    let Some((v, k)) = best else {
        return serde_json::Value::Null;
    };
    let plan = built.plan();
    let [x, y, _] = plan.centre(k);
    serde_json::json!({
        "value": to(v),
        "at": [x, y],
        "beside_wall_or_edge": plan.beside_wall_or_edge(k),
    })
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
    let rho = s.material.density();
    let peaks_json = serde_json::json!({
        "depth_m": peak_json(built, &r.max_depth, |h| h),
        "speed_m_s": peak_json(built, &r.peak_speed, |u| u),
        "pressure_pa": peak_json(built, &r.peak_speed, |u| rho * u * u),
        "basal_pressure_pa": peak_json(built, &r.peak_basal, |b| rho * b),
    });
    // initial + entrained − outflow = final, relative to what the run ever held.
    let held = (r.mass_initial + r.entrained).max(f64::MIN_POSITIVE);
    let balance = (r.mass_initial + r.entrained - r.outflow - r.mass_final) / held;
    let relative = if r.mass_initial > 0.0 {
        (r.mass_final - r.mass_initial) / r.mass_initial
    } else {
        0.0
    };
    let mut v = serde_json::json!({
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
        "units": "SI: m, s, m^3 (mass_* are volumes sum(h) dx dy; volume_balance_error = (mass_initial + entrained_volume - outflow_volume - mass_final) / (mass_initial + entrained_volume)), m^2 (areas)",
    });
    if let Some(o) = v.as_object_mut() {
        o.insert(
            "entrainment".into(),
            json(serde_json::to_value(&s.entrainment))?,
        );
        o.insert("entrained_volume".into(), r.entrained.into());
        o.insert("outflow_volume".into(), r.outflow.into());
        o.insert("volume_balance_error".into(), balance.into());
        o.insert("flow_depth".into(), r.flow_depth.into());
        o.insert(
            "release_volumes".into(),
            json(serde_json::to_value(&built.release_volumes))?,
        );
        o.insert("peaks".into(), peaks_json);
        o.insert("area_above".into(), area_above_json(built, r)?);
        let threshold = s.summary.runout_depth.unwrap_or(stats.threshold);
        o.insert(
            "runout".into(),
            json(serde_json::to_value(runout_of(built, r, threshold)))?,
        );
        o.insert("complete".into(), r.stopped.is_none().into());
        o.insert(
            "stopped".into(),
            r.stopped
                .as_ref()
                .map_or(serde_json::Value::Null, |f| f.message.clone().into()),
        );
    }
    Ok(v)
}

/// The run-out of the run `r` (see [`crate::simulate::runout`]) through the cells whose peak
/// depth exceeded `threshold` (m), from the cells flowing at t = 0.
pub fn runout_of(built: &Built, r: &RunResult, threshold: f64) -> Option<Runout> {
    let release: Vec<bool> = r.arrival.iter().map(|&t| t == 0.0).collect();
    runout(&built.plan(), &r.max_depth, &release, threshold)
}

/// `area_above` of the summary: per field and threshold of `[summary]`, the area whose peak
/// exceeded it.
fn area_above_json(built: &Built, r: &RunResult) -> Result<serde_json::Value, Failure> {
    let spec = &built.scene.summary;
    let cell = built.georef.cellsize * built.dy;
    let kpa = built.scene.material.density() / 1000.0;
    let pressure: Vec<f64> = r.peak_speed.iter().map(|u| kpa * u * u).collect();
    let field = |peak: &[f64], t: &[f64]| {
        serde_json::to_value(areas_above(peak, &built.solid, t, cell))
            .map_err(|e| Failure::io(format!("cannot render the summary: {e}")))
    };
    Ok(serde_json::json!({
        "depth_m": field(&r.max_depth, &spec.depth_thresholds)?,
        "speed_m_s": field(&r.peak_speed, &spec.speed_thresholds)?,
        "pressure_kpa": field(&pressure, &spec.pressure_thresholds_kpa)?,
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

/// The names of the output files, in the order [`render_outputs`] returns them, the maps
/// ([`MAPS`]) after them; the rasters by their stem, each written as [`raster_files`] says
/// (`.asc`, with a `.prj` after it where the terrain has a WKT coordinate system, or `.tif`).
pub const OUTPUTS: [&str; 9] = [
    "summary.json",
    "probes.csv",
    "final.csv",
    "peak_depth",
    "final_depth",
    "peak_speed",
    "peak_pressure",
    "peak_basal_pressure",
    "arrival_time",
];

/// The maps, last of the outputs, unless the scene's `run.maps` is false.
pub const MAPS: [&str; 3] = ["peak_depth.png", "peak_speed.png", "peak_pressure.png"];

/// The peak fields of a run as rasters on the scene's grid, wall cells NODATA: depth (m), speed
/// (m/s), impact pressure ρ |u|² (Pa) from the peak speed, basal pressure ρ (g h + p_nh) (Pa),
/// and arrival time (s; NODATA where the flow never arrived).
pub fn peak_rasters(built: &Built, r: &RunResult) -> [Raster; 5] {
    let rho = built.scene.material.density();
    let speed = built.field_raster(&r.peak_speed);
    let pressure: Vec<f64> = r.peak_speed.iter().map(|u| rho * u * u).collect();
    let basal: Vec<f64> = r.peak_basal.iter().map(|s| rho * s).collect();
    [
        built.depth_raster(&r.max_depth),
        speed,
        built.field_raster(&pressure),
        built.field_raster(&basal),
        built.field_raster(&r.arrival),
    ]
}

/// The labels of the snapshot times `times` (s, increasing, at most `t_end`) in the snapshots'
/// file names: each time's shortest decimal form, its integer part padded with zeros to the
/// digits of t_end's and its fraction with zeros to the decimals of the most precise time, so
/// that the names sort in time order, are distinct, and hold only digits and a point
/// (`[2.5, 10, 60]` with t_end = 100 s: `002.5`, `010.0`, `060.0`).
pub fn snapshot_labels(times: &[f64], t_end: f64) -> Vec<String> {
    let split = |t: f64| -> (String, String) {
        let s = format!("{t}");
        match s.split_once('.') {
            Some((i, f)) => (i.to_string(), f.to_string()),
            None => (s, String::new()),
        }
    };
    let decimals = times.iter().map(|&t| split(t).1.len()).max().unwrap_or(0);
    let digits = split(t_end.trunc()).0.len();
    times
        .iter()
        .map(|&t| {
            let (int, frac) = split(t);
            let mut label = format!("{int:0>digits$}");
            if decimals > 0 {
                label.push('.');
                label.push_str(&format!("{frac:0<decimals$}"));
            }
            label
        })
        .collect()
}

/// The snapshots of a run as rasters on the scene's grid (wall cells NODATA), by file stem:
/// `depth_t<t>` (m, dry cells 0) and `speed_t<t>` (m/s) of each, in time order, the
/// labels those of all of `run.snapshot_times` (so that a run stopped early names the ones it
/// has as the whole run would).
pub fn snapshot_rasters(built: &Built, snapshots: &[Snapshot]) -> Vec<(String, Raster)> {
    let run = &built.scene.run;
    let labels = snapshot_labels(&run.snapshot_times, run.t_end);
    let mut out = Vec::with_capacity(2 * snapshots.len());
    for (s, label) in snapshots.iter().zip(labels) {
        out.push((format!("depth_t{label}"), built.depth_raster(&s.depth)));
        out.push((format!("speed_t{label}"), built.field_raster(&s.speed)));
    }
    out
}

/// Renders every output file in memory: (name, bytes) in the order of [`OUTPUTS`] (the
/// snapshots' rasters, [`snapshot_rasters`], after `arrival_time`), each raster as the file(s)
/// [`raster_files`] makes of it with the terrain's coordinate system. The grid must hold the
/// state at the end of the run `r`.
pub fn render_outputs(built: &Built, r: &RunResult) -> Result<Vec<(String, Vec<u8>)>, Failure> {
    let summary = serde_json::to_vec_pretty(&summary(built, r)?)
        .map_err(|e| Failure::io(format!("cannot render the summary: {e}")))?;
    let depth: Vec<f64> = built.grid.cells().iter().map(|c| c.h).collect();
    let [peak_depth, speed, pressure, basal, arrival] = peak_rasters(built, r);
    let mut rasters: Vec<(String, Raster)> = [
        (OUTPUTS[3], peak_depth),
        (OUTPUTS[4], built.depth_raster(&depth)),
        (OUTPUTS[5], speed),
        (OUTPUTS[6], pressure),
        (OUTPUTS[7], basal),
        (OUTPUTS[8], arrival),
    ]
    .into_iter()
    .map(|(name, raster)| (name.to_string(), raster))
    .collect();
    rasters.extend(snapshot_rasters(built, &r.snapshots));
    let mut files = vec![
        (OUTPUTS[0].to_string(), summary),
        (OUTPUTS[1].to_string(), probes_csv(&built.scene, r)),
        (OUTPUTS[2].to_string(), final_csv(built)?),
    ];
    for (stem, raster) in rasters {
        files.extend(raster_files(&stem, &raster, built.crs.as_ref())?);
    }
    if built.scene.run.maps {
        let [speed_png, pressure_png] = peak_pngs(built, r)?;
        files.extend([
            (MAPS[0].to_string(), max_depth_png(built, r)?),
            (MAPS[1].to_string(), speed_png),
            (MAPS[2].to_string(), pressure_png),
        ]);
    }
    Ok(files)
}

/// The map of the maximum depth of the run `r` over the hillshade of the bed (`max_depth.png`,
/// see [`crate::io::maps`]); the grid must hold the state at the end of the run.
pub fn max_depth_png(built: &Built, r: &RunResult) -> Result<Vec<u8>, Failure> {
    let depth: Vec<f64> = built.grid.cells().iter().map(|c| c.h).collect();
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
        plan: built.plan(),
        depth: &r.max_depth,
        final_depth: &depth,
        threshold: stats.threshold,
        label: "depth (m)",
        name: "maximum depth",
    };
    maps::render(&map)
}

/// The map of the peak speed (`peak_speed.png`) and of the peak impact pressure in kPa
/// (`peak_pressure.png`) over the hillshade, drawn as the depth map is (square-root scale, cells
/// the flow never reached not coloured).
pub fn peak_pngs(built: &Built, r: &RunResult) -> Result<[Vec<u8>; 2], Failure> {
    let rho = built.scene.material.density();
    let kpa: Vec<f64> = r.peak_speed.iter().map(|u| rho * u * u / 1000.0).collect();
    let draw = |what: &str, label: &str, name: &str, field: &[f64]| {
        let title = format!("{}: {what}", built.scene.name);
        let subtitle = format!(
            "t = 0 to {} s, where deeper than {} m; colour on a square-root scale",
            r.t_end,
            maps::short(r.flow_depth)
        );
        maps::render(&DepthMap {
            title: &title,
            subtitle: &subtitle,
            plan: built.plan(),
            depth: field,
            final_depth: &[],
            threshold: 0.0,
            label,
            name,
        })
    };
    Ok([
        draw("peak speed", "speed (m/s)", "peak speed", &r.peak_speed)?,
        draw(
            "peak impact pressure",
            "pressure (kPa)",
            "peak impact pressure",
            &kpa,
        )?,
    ])
}

/// Renders the outputs of the run `r` and writes them into `dir` (created if missing), all of
/// them as one (see [`write_all_atomic`]) with `summary.json` as the set's marker: removed
/// before the first file is replaced and written last, so a `summary.json` is always beside
/// the files of its own run. An earlier run's outputs that this run does not write (its maps
/// where `run.maps = false`, its snapshots' rasters, `.asc` files where this run writes `.tif`;
/// [`is_output_name`]) are removed after its `summary.json` and before the new files are
/// written.
pub fn write_outputs(built: &Built, r: &RunResult, dir: &Path) -> Result<(), Failure> {
    let mut files = render_outputs(built, r)?;
    // summary.json (first in OUTPUTS) is renamed last.
    files.rotate_left(1);
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::io(format!("cannot create directory {}: {e}", dir.display())))?;
    let stale = stale_outputs(dir, &files)?;
    if !stale.is_empty() {
        remove_if_present(&dir.join(OUTPUTS[0]))?;
        for path in &stale {
            remove_if_present(path)?;
        }
    }
    let paths: Vec<PathBuf> = files.iter().map(|(name, _)| dir.join(name)).collect();
    let pairs: Vec<(&Path, &[u8])> = paths
        .iter()
        .zip(&files)
        .map(|(p, (_, bytes))| (p.as_path(), bytes.as_slice()))
        .collect();
    write_all_atomic(&pairs)
}

/// Whether `name` is the name of a file a run writes: one of [`OUTPUTS`]' files or [`MAPS`], or
/// a raster of [`OUTPUTS`] or of a snapshot (`depth_t<t>`, `speed_t<t>`) as `.asc`, `.prj` or
/// `.tif`.
pub fn is_output_name(name: &str) -> bool {
    if OUTPUTS[..3].contains(&name) || MAPS.contains(&name) {
        return true;
    }
    let Some((stem, ext)) = name.rsplit_once('.') else {
        return false;
    };
    matches!(ext, "asc" | "prj" | "tif")
        && (OUTPUTS[3..].contains(&stem)
            || stem.starts_with("depth_t")
            || stem.starts_with("speed_t"))
}

/// The files in `dir` an earlier run wrote ([`is_output_name`]) that are not among `files`.
fn stale_outputs(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>, Failure> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Failure::io(format!("cannot read directory {}: {e}", dir.display())))?;
    let mut stale = Vec::new();
    for entry in entries {
        let entry = entry
            .map_err(|e| Failure::io(format!("cannot read directory {}: {e}", dir.display())))?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        if is_output_name(name) && !files.iter().any(|(f, _)| f == name) {
            stale.push(entry.path());
        }
    }
    Ok(stale)
}

/// Removes the file at `path` if there is one.
fn remove_if_present(path: &Path) -> Result<(), Failure> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Failure::io(format!(
            "cannot remove {}: {e}",
            path.display()
        ))),
        _ => Ok(()),
    }
}
