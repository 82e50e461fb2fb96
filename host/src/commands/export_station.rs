//! `talus export-station STATION.toml --out FILE.rs`: a station file as a Rust module for the
//! firmware of a monitoring station, as [`super::export`] writes a scene.
//!
//! The module holds the surveyed channel as a constant table (`BED`, the bed at the centres of
//! the `NX` cells, resampled from the profile as `talus replay` resamples it), its size and
//! target as constants (`DX`, `TARGET_X`), the gauge, forecast and warning settings as
//! `gauge()`, `forecast()` and `thresholds()` (and the whole as `station()`), and the physics
//! as types (`Flux`, `Recon`, `Earth`, `Friction`, `Disp`, gathered
//! in `Site`), so a firmware build compiles only the kernel's parts the station uses. With
//! `--readings CSV` it also holds the readings as `READINGS` (for a demonstration or a test on
//! the device). `station()` validates every value again on the device and returns the kernel's
//! [`talus_kernel::Error`]; nothing in the module panics.
//!
//! The station is the one `talus replay` builds from the same file (the same channel, model,
//! gauge, forecast and thresholds; the history length [`super::replay::HISTORY`] unless
//! `--history` says otherwise): exported in f64 it gives the same predictions bit for bit
//! (`tests/tests/station_export.rs`).

use super::export::{Literals, model_parts};
use super::replay::{HISTORY, InflowRule, StationFile, read_readings};
use crate::failure::Failure;
use crate::io::output::write_atomic;
use crate::steady::numerics::ScalarKind;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use talus_kernel::station::Channel;

/// Flags of `talus export-station`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExportStationArgs {
    /// The station file (TOML), as `talus replay --station` reads it.
    pub station: PathBuf,
    /// The Rust module to write.
    #[arg(long)]
    pub out: PathBuf,
    /// The scalar of the tables and of the firmware's arithmetic.
    #[arg(long, value_enum, default_value_t = ScalarKind::F32)]
    pub scalar: ScalarKind,
    /// Readings (CSV t,depth,velocity, as `talus replay` reads them) to include as `READINGS`.
    #[arg(long)]
    pub readings: Option<PathBuf>,
    /// Accepted readings the station keeps (1 to 4096; `talus replay` keeps 256). Only the
    /// trend forecast looks back; a station whose inflow is held may keep few.
    #[arg(long, default_value_t = HISTORY)]
    pub history: usize,
}

/// The module text of the station file `file` (relative paths against `base`, its name `name`)
/// in the scalar `scalar`, with `readings` (t, depth, velocity) if given.
pub fn render(
    file: &StationFile,
    base: &Path,
    (name, history): (&str, usize),
    scalar: ScalarKind,
    readings: Option<&[talus_kernel::station::Reading<f64>]>,
) -> Result<String, Failure> {
    if !matches!(scalar, ScalarKind::F32 | ScalarKind::F64) {
        return Err(Failure::input(
            "invalid --scalar for export-station (valid: f32 or f64)".to_string(),
        ));
    }
    if !(1..=4096).contains(&history) {
        return Err(Failure::input(format!(
            "invalid --history {history} (valid: 1 <= history <= 4096 readings)"
        )));
    }
    let name = (name, history);
    match file.channel.cells {
        100 => body::<100>(file, base, name, scalar, readings),
        200 => body::<200>(file, base, name, scalar, readings),
        400 => body::<400>(file, base, name, scalar, readings),
        other => Err(Failure::input(format!(
            "invalid cells in [channel]: {other} (valid: 100, 200 or 400)"
        ))),
    }
}

fn body<const NX: usize>(
    file: &StationFile,
    base: &Path,
    (name, history): (&str, usize),
    scalar: ScalarKind,
    readings: Option<&[talus_kernel::station::Reading<f64>]>,
) -> Result<String, Failure> {
    // Built as replay builds it: every value checked there first.
    let channel: Channel<f64, NX> = file.channel::<NX>(base)?;
    let (phys, _) = file.physics()?;
    file.numerics
        .dispersion::<f64>()
        .map_err(|e| Failure::in_file(e, "station file"))?;
    let lits = Literals::new(scalar);
    let l = |key: &str, v: f64| lits.lit(key, v);
    let n = &file.numerics;
    let parts = model_parts(&file.material, n, (phys.friction(), 0.0), &lits);
    let scalar_name = if scalar == ScalarKind::F64 {
        "f64"
    } else {
        "f32"
    };
    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(
        w,
        "//! The station `{name}` for a firmware build, written by `talus export-station` (export\n\
         //! it again rather than edit it): the channel as a table, the physics as types, the\n\
         //! gauge, forecast and warnings in `station()`. `talus replay` runs the same station."
    );
    let _ = writeln!(w);
    let mut uses = vec!["Bc", "Boundaries", "Model", "Parts", "Physics", "Scheme"];
    uses.extend(parts.uses());
    uses.sort_unstable();
    uses.dedup();
    let _ = writeln!(w, "use talus_kernel::Error;");
    let _ = writeln!(w, "use talus_kernel::fv::{{{}}};", uses.join(", "));
    let mut station_uses = vec!["Channel", "Forecast", "Gauge", "InflowForecast", "Station"];
    station_uses.extend(["StationStore", "Thresholds"]);
    if readings.is_some() {
        station_uses.push("Reading");
    }
    let _ = writeln!(
        w,
        "use talus_kernel::station::{{{}}};",
        station_uses.join(", ")
    );
    let _ = writeln!(w);
    let _ = writeln!(w, "/// The scalar of the tables and of the arithmetic.");
    let _ = writeln!(w, "pub type T = {scalar_name};");
    let _ = writeln!(w, "/// The station's name (its file's stem).");
    let _ = writeln!(w, "pub const NAME: &str = {name:?};");
    let _ = writeln!(w, "/// Cells of the channel.");
    let _ = writeln!(w, "pub const NX: usize = {NX};");
    let _ = writeln!(w, "/// Accepted readings the station keeps.");
    let _ = writeln!(w, "pub const HISTORY: usize = {history};");
    let _ = writeln!(w, "/// Cell size (m).");
    let _ = writeln!(w, "pub const DX: T = {};", l("channel.cells", channel.dx()));
    let _ = writeln!(
        w,
        "/// The target: the centre of its cell, from the gauge (m)."
    );
    let _ = writeln!(
        w,
        "pub const TARGET_X: T = {};",
        l("channel.target_x", channel.target_x())
    );
    let _ = writeln!(w, "/// Bulk density, for the basal pressure in Pa (kg/m³).");
    let wn = &file.warning;
    let _ = writeln!(
        w,
        "pub const DENSITY: T = {};",
        l("warning.density", wn.density)
    );
    let _ = writeln!(w);
    parts.write_types(w);
    let _ = writeln!(w, "/// The station's choice of every part of the model.");
    let _ = writeln!(
        w,
        "pub type Site = Parts<T, Flux, Recon, Earth, Friction, Disp>;"
    );
    let _ = writeln!(
        w,
        "/// The station: the channel's state and working copy, the history, the settings."
    );
    let _ = writeln!(w, "pub type SiteStation = Station<Site, HISTORY, NX>;");
    let _ = writeln!(
        w,
        "/// The station's storage, for [`station_in`]: keep it in a `static` \
         (`SiteStore::blank()`)."
    );
    let _ = writeln!(w, "pub type SiteStore = StationStore<Site, HISTORY, NX>;");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// The model: the scheme (flux, reconstruction, Courant number), gravity, earth \
         pressure,\n/// friction and the dry threshold, the dispersive part, walls (the station \
         sets the\n/// gauge's inflow itself)."
    );
    let _ = writeln!(
        w,
        "pub fn model() -> Result<Model<Site>, Error> {{\n    \
         let scheme = Scheme::new({}, {}, {})?;\n    \
         let physics = Physics::new({}, {}, {}, {})?;\n    \
         Ok(Model::new(scheme, physics, {}, Boundaries::all(Bc::Wall)))\n}}",
        parts.flux_value,
        parts.recon_value,
        l("numerics.cfl", n.cfl),
        l("material.g", file.material.g()),
        parts.earth_value,
        parts.friction_value,
        l("numerics.h_dry", n.h_dry),
        parts.disp_value,
    );
    let _ = writeln!(w);
    let g = &file.gauge;
    let f = &file.forecast;
    let inflow = match f.inflow {
        InflowRule::Hold => "InflowForecast::Hold".to_string(),
        InflowRule::Trend => format!(
            "InflowForecast::Trend {{ window: {} }}",
            l("forecast.trend_window", f.trend_window)
        ),
    };
    let _ = writeln!(
        w,
        "/// The channel: [`BED`] in cells of [`DX`], the target at [`TARGET_X`].\n\
         pub fn channel() -> Result<Channel<T, NX>, Error> {{\n    \
         Channel::new(DX, BED, TARGET_X)\n}}\n\n\
         /// The gauge: its range, the gap beyond which readings are not interpolated, and its\n\
         /// velocity rule.\n\
         pub fn gauge() -> Result<Gauge<T>, Error> {{\n    \
         Gauge::new({}, {}, {})?.with_velocity_rule({}, {})\n}}\n\n\
         /// The forecast: horizon (s), step budget, inflow rule.\n\
         pub fn forecast() -> Result<Forecast<T>, Error> {{\n    \
         Forecast::new({}, {}, {inflow})\n}}\n\n\
         /// The warning thresholds: arrival, warning and alarm depths (m), alarm lead (s).\n\
         pub fn thresholds() -> Result<Thresholds<T>, Error> {{\n    \
         Thresholds::new({}, {}, {}, {})\n}}\n\n\
         /// The station, validated, with no reading yet.\n\
         pub fn station() -> Result<SiteStation, Error> {{\n    \
         Station::new(&channel()?, model()?, gauge()?, forecast()?, thresholds()?, DENSITY)\n}}\n\n\
         /// The station made in place in `store` (no copy of its grids on the stack).\n\
         pub fn station_in(\n    store: &mut SiteStore,\n\
         ) -> Result<Station<Site, HISTORY, NX, &mut SiteStore>, Error> {{\n    \
         Station::new_in(\n        store,\n        &channel()?,\n        model()?,\n        \
         gauge()?,\n        forecast()?,\n        thresholds()?,\n        DENSITY,\n    )\n}}",
        l("gauge.max_depth", g.max_depth),
        l("gauge.max_speed", g.max_speed),
        l("gauge.max_gap", g.max_gap),
        l("gauge.surface_factor", g.surface_factor),
        l("gauge.froude", g.froude),
        l("forecast.horizon", f.horizon),
        f.max_steps,
        l("warning.arrival_depth", wn.arrival_depth),
        l("warning.warning_depth", wn.warning_depth),
        l("warning.alarm_depth", wn.alarm_depth),
        l("warning.alarm_lead", wn.alarm_lead),
    );
    let _ = writeln!(w);
    let _ = writeln!(w, "/// Bed elevation z_b at the cell centres (m).");
    let _ = writeln!(w, "pub static BED: [T; NX] = [");
    for (i, chunk) in channel.bed().chunks(8).enumerate() {
        let items: Vec<String> = chunk
            .iter()
            .enumerate()
            .map(|(k, &z)| l(&format!("bed of cell {}", 8 * i + k), z))
            .collect();
        let _ = writeln!(w, "    {},", items.join(", "));
    }
    let _ = writeln!(w, "];");
    if let Some(rs) = readings {
        let _ = writeln!(w);
        let _ = writeln!(
            w,
            "/// Gauge readings: time (s), depth (m), surface velocity (m/s; `None`: none)."
        );
        let _ = writeln!(w, "pub static READINGS: [Reading<T>; {}] = [", rs.len());
        // A reading the station is to flag (a logger's NaN) is kept as it is.
        let value = |key: &str, v: f64| {
            if v.is_nan() {
                "T::NAN".to_string()
            } else {
                l(key, v)
            }
        };
        for (k, r) in rs.iter().enumerate() {
            let key = format!("reading {}", k + 1);
            let v = match r.velocity {
                Some(v) => format!("Some({})", value(&key, v)),
                None => "None".to_string(),
            };
            let _ = writeln!(
                w,
                "    Reading {{ t: {}, depth: {}, velocity: {v} }},",
                value(&key, r.t),
                value(&key, r.depth)
            );
        }
        let _ = writeln!(w, "];");
    }
    lits.finish()?;
    Ok(o)
}

/// `talus export-station`.
pub fn run(a: &ExportStationArgs) -> Result<(), Failure> {
    let file = StationFile::read(&a.station)?;
    let base = a.station.parent().unwrap_or(Path::new(".")).to_path_buf();
    let name = a.station.file_stem().map_or_else(
        || "station".to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    let readings = match &a.readings {
        Some(p) => Some(read_readings(p)?),
        None => None,
    };
    let text = render(
        &file,
        &base,
        (&name, a.history),
        a.scalar,
        readings.as_deref(),
    )?;
    write_atomic(&a.out, text.as_bytes())
}
