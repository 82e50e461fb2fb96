//! Sweeps: ensembles of one base scene with some of its keys varied, run member by member, and
//! reduced to probability-of-exceedance and quantile maps (`talus sweep PLAN --out DIR`; from
//! Python, `talus.sweep`, whose members are Dask tasks).
//!
//! # The plan
//!
//! ```toml
//! base = "avakot-release.toml"   # the base scene, relative to the plan file
//! members = 12                   # samples of the range/choice keys (per factorial point)
//! seed = 1                       # any u64; the same plan gives the same members
//! design = "latin-hypercube"     # or "monte-carlo", "sobol"
//! [set]                          # keys set in every member (dotted paths)
//! "terrain.cellsize" = 20.0
//! [[vary]]
//! key = "material.mu"            # any scalar key by its dotted path; release.0.depth: the first [[release]]
//! range = [0.2, 0.3]             # sampled by the design ...
//! distribution = "normal"        # ... "uniform" (default) or "normal" with mean and sd, truncated to the range
//! mean = 0.25
//! sd = 0.03
//! [[vary]]
//! key = "release.0.depth"
//! values = [0.8, 1.2]            # a list: the full factorial over the list keys
//! [[vary]]
//! key = "release.0.path"
//! choice = ["a.shp", "b.shp"]    # strings sampled by the design, equally likely
//! [maps]
//! depth = [0.5, 1.0]             # probability maps: peak depth above each threshold (m)
//! speed = [1.0, 5.0]             # (m/s)
//! pressure = [3.0, 30.0]         # peak impact pressure (kPa)
//! quantiles = [0.5, 0.9]         # per-cell quantiles of the peak depth, speed, pressure
//! ```
//!
//! Members are the full factorial of the `values` keys (the first key varying slowest) crossed
//! with `members` samples of the `range` and `choice` keys ([`design`]); their ids are `m0000`,
//! `m0001`, … in that order. A member's scene is the base scene's TOML with `[set]` and its
//! values written in, parsed and built by the scene's own code, so every validation applies:
//! a value of the wrong type or an unknown key is a bad plan (exit status 2), found before any
//! member runs; a value out of its valid range makes that member fail, recorded in
//! `members.csv` with its message, and the sweep goes on.
//!
//! # Running a member
//!
//! [`run_member`] is a pure function of the member's scene text and its base directory: it
//! builds and runs the scene on one thread (the result is the same bit for bit on any number)
//! and returns its peak maps and key numbers, or its error message ([`MemberOutcome`]). It is
//! what `talus sweep` runs on its worker threads and what a Dask task runs; the outcome goes to
//! the [`reduce::Reducer`], in any order.
//!
//! # The outputs ([`reduce`])
//!
//! | file | content |
//! |---|---|
//! | `members.csv` | one row per member in id order: id, each varied value, status (`ok`, `failed`), error, the SHA-256 of its scene text, volume (m³), steps, peak depth (m), speed (m/s) and impact pressure (kPa), run-out length (m), travel angle (°), and the area (m²) whose peak exceeded each threshold of `[maps]` |
//! | `p_depth_gt_<t>` | per cell, the fraction of the successful members whose peak depth exceeded t m |
//! | `p_speed_gt_<t>`, `p_pressure_gt_<t>` | the same for the peak speed (m/s) and the peak impact pressure (kPa) |
//! | `q_depth_<q>`, `q_speed_<q>`, `q_pressure_<q>` | per cell, the q-quantile of the successful members' peaks (linear between order statistics, as NumPy's default) |
//! | `p_*.png` | maps of the probabilities over the base scene's hillshade ([`crate::io::maps`]) |
//! | `sweep.json` | the plan's text, the SHA-256 of the base scene and of every input file of the members, the talus version, the member count, the failures |
//!
//! The rasters are written as `talus run` writes its peak rasters
//! ([`crate::io::raster_file::raster_files`]): GeoTIFF with the DEM's GeoKeys on a GeoTIFF DEM,
//! else ESRI ASCII with the DEM's `.prj`; wall cells are NODATA. Every member must keep the base
//! scene's grid (a member whose grid differs fails). All files are written as one set
//! ([`crate::io::output::write_all_atomic`]) with `sweep.json` last.

pub mod design;
pub mod plan;
pub mod reduce;

use crate::failure::Failure;
use crate::scene::Scene;
use crate::simulate::outputs::{peak_rasters, summary};
use crate::simulate::{Options, simulate};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What a successful member hands the reducer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MemberRun {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Lower-left corner and cell sizes (m): x, y, dx, dy.
    pub georef: [f64; 4],
    /// Peak depth of every cell (m), row-major from the south; dry 0, walls NaN.
    pub depth: Vec<f64>,
    /// Peak speed (m/s); walls NaN.
    pub speed: Vec<f64>,
    /// Peak impact pressure ρ |u|² (kPa); walls NaN.
    pub pressure_kpa: Vec<f64>,
    /// The volume released, `mass_initial` of the summary (m³).
    pub volume_m3: f64,
    /// Steps taken.
    pub steps: u64,
    /// The summary's peak depth (m).
    pub peak_depth_m: f64,
    /// The summary's peak speed (m/s).
    pub peak_speed_m_s: f64,
    /// The summary's peak impact pressure (kPa).
    pub peak_pressure_kpa: f64,
    /// The summary's run-out length along the flow (m), if any.
    pub runout_length_m: Option<f64>,
    /// The summary's travel angle (degrees), if any.
    pub travel_angle_deg: Option<f64>,
}

/// A member's result, or its error message (one line).
pub type MemberOutcome = Result<MemberRun, String>;

/// Runs one member: its scene text `text`, relative paths against `base` (see the module
/// documentation). Never fails as a whole: any failure is the outcome's message.
pub fn run_member(text: &str, base: &Path) -> MemberOutcome {
    run(text, base).map_err(|f| f.message)
}

fn run(text: &str, base: &Path) -> Result<MemberRun, Failure> {
    let scene = Scene::from_toml(text, "member scene")?;
    let mut built = scene.build(base)?;
    let opts = Options {
        threads: Some(1),
        progress: false,
    };
    let r = simulate(&mut built, &opts)?;
    let s = summary(&built, &r)?;
    let [depth, speed, _, _, _] = peak_rasters(&built, &r);
    let kpa = built.scene.material.density() / 1000.0;
    let pressure: Vec<f64> = r.peak_speed.iter().map(|u| kpa * u * u).collect();
    let number = |v: &serde_json::Value| v.as_f64().filter(|x| x.is_finite());
    let peak = |name: &str| number(&s["peaks"][name]["value"]).unwrap_or(0.0);
    let (nx, ny) = built.grid.size();
    let g = built.georef;
    Ok(MemberRun {
        nx,
        ny,
        georef: [g.xll, g.yll, g.cellsize, built.dy],
        depth: depth.data,
        speed: speed.data,
        pressure_kpa: built.field_raster(&pressure).data,
        volume_m3: number(&s["mass_initial"]).unwrap_or(0.0),
        steps: r.steps,
        peak_depth_m: peak("depth_m"),
        peak_speed_m_s: peak("speed_m_s"),
        peak_pressure_kpa: peak("pressure_pa") / 1000.0,
        runout_length_m: number(&s["runout"]["length_m"]),
        travel_angle_deg: number(&s["runout"]["travel_angle_deg"]),
    })
}

/// An outcome as bytes (postcard: every f64 to the bit), as a Dask task returns it.
pub fn encode(outcome: &MemberOutcome) -> Result<Vec<u8>, Failure> {
    postcard::to_stdvec(outcome)
        .map_err(|e| Failure::io(format!("cannot encode a member's outcome: {e}")))
}

/// The outcome of [`encode`]'s bytes.
pub fn decode(bytes: &[u8]) -> Result<MemberOutcome, Failure> {
    postcard::from_bytes(bytes)
        .map_err(|e| Failure::input(format!("not a member's outcome (from another talus?): {e}")))
}
