//! `talus replay READINGS.csv --station STATION.toml --out DIR`: a recorded series of gauge
//! readings through the kernel's station loop ([`talus_kernel::station`]), as the station's
//! firmware would have seen it.
//!
//! The readings are a CSV with the columns `t,depth,velocity` (s, m, m/s; any order, named in
//! the header). An empty velocity is a reading without one (the gauge's Froude rule applies); a
//! cell that is not a number (a logger's `ERR`, `nan`) is read as NaN, so the station flags the
//! reading and the replay carries on, as the firmware would.
//!
//! The station file (TOML, unknown keys are errors; `tests/data/station/station.toml` is a
//! commented example):
//!
//! ```toml
//! [channel]    # profile = "profile.csv" (x,zb from the gauge, m) or length + slope_deg;
//!              # target_x (m from the gauge); cells = 100 | 200 | 400
//! [material]   # as in a scene: kind = "water" | "granular" | "coulomb" | "constant-k"
//! [numerics]   # as in a scene: flux, reconstruction, cfl, h_dry, pressure, alpha, nh_*
//! [gauge]      # max_depth, max_speed, max_gap; surface_factor (1), froude (1)
//! [forecast]   # horizon, max_steps, inflow = "hold" | "trend", trend_window
//! [warning]    # arrival_depth, warning_depth, alarm_depth, alarm_lead, density
//! ```
//!
//! Outputs, written whole or not at all: `predictions.csv`, one row per reading (its values, the
//! flag, and the prediction standing after it: the new one after an accepted reading, the
//! previous one after a skipped one), and `summary.json` (counts per flag, the first time of
//! each warning level, the largest predicted peak, the last prediction, the station's size).

use crate::failure::Failure;
use crate::fv::any::{AnyDispersion, AnyEarth, AnyFriction, AnyRecon, AnyRiemann};
use crate::io::output::write_all_atomic;
use crate::progress::Progress;
use crate::scene::{Material, Numerics};
use clap::Args;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use talus_kernel::fv::{Bc, Boundaries, Boussinesq, FixedScratch, Hydrostatic, Model, Parts};
use talus_kernel::station::{
    Channel, Forecast, Gauge, InflowForecast, Prediction, Reading, ReadingFlag, Station,
    Thresholds, WarningLevel,
};

/// Accepted readings the host's station keeps.
pub const HISTORY: usize = 256;

/// Flags of `talus replay`.
#[derive(Debug, Clone, Args)]
pub struct ReplayArgs {
    /// The readings: CSV with the columns t,depth,velocity (s, m, m/s; velocity may be empty).
    pub readings: PathBuf,
    /// The station file (TOML): channel, material, numerics, gauge, forecast, warning.
    /// Relative paths in it are resolved against its directory.
    #[arg(long)]
    pub station: PathBuf,
    /// Output directory (created if missing): predictions.csv and summary.json.
    #[arg(long)]
    pub out: PathBuf,
    /// No progress and no closing line on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// A station file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationFile {
    /// The channel below the gauge and the target.
    pub channel: ChannelSpec,
    /// The flowing material, as in a scene.
    pub material: Material,
    /// The scheme, as in a scene.
    #[serde(default)]
    pub numerics: Numerics,
    /// The gauge's range and velocity rule.
    pub gauge: GaugeSpec,
    /// The forecast's extent.
    pub forecast: ForecastSpec,
    /// Thresholds and density.
    pub warning: WarningSpec,
}

/// `[channel]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelSpec {
    /// A long profile: CSV `x,zb` (m), x from the gauge along the (horizontal) thalweg.
    #[serde(default)]
    pub profile: Option<PathBuf>,
    /// Or a uniform slope: its length (m) ...
    #[serde(default)]
    pub length: Option<f64>,
    /// ... and angle (degrees).
    #[serde(default)]
    pub slope_deg: Option<f64>,
    /// The point to warn for (m from the gauge).
    pub target_x: f64,
    /// Cells of the channel model: 100, 200 or 400.
    #[serde(default = "default_cells")]
    pub cells: usize,
}

fn default_cells() -> usize {
    200
}

/// `[gauge]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeSpec {
    /// Measuring range of the depth (m).
    pub max_depth: f64,
    /// Measuring range of the surface velocity (m/s).
    pub max_speed: f64,
    /// The longest regular interval between readings (s); longer is a gap.
    pub max_gap: f64,
    /// Depth-averaged over surface velocity (1: plug flow).
    #[serde(default = "one")]
    pub surface_factor: f64,
    /// Froude number of readings without a velocity (1: critical flow at the gauge).
    #[serde(default = "one")]
    pub froude: f64,
}

fn one() -> f64 {
    1.0
}

/// The forecast's inflow rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InflowRule {
    /// Held at the latest reading.
    #[default]
    Hold,
    /// The depth's recent trend.
    Trend,
}

/// `[forecast]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForecastSpec {
    /// Look-ahead (s).
    pub horizon: f64,
    /// Step budget of one forecast and of one advance between readings.
    #[serde(default = "default_max_steps")]
    pub max_steps: u32,
    /// `hold` or `trend`.
    #[serde(default)]
    pub inflow: InflowRule,
    /// The trend's window (s).
    #[serde(default = "default_window")]
    pub trend_window: f64,
}

fn default_max_steps() -> u32 {
    1_000_000
}
fn default_window() -> f64 {
    60.0
}

/// `[warning]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WarningSpec {
    /// The depth that defines arrival at the target (m).
    pub arrival_depth: f64,
    /// Warning depth (m).
    pub warning_depth: f64,
    /// Alarm depth (m).
    pub alarm_depth: f64,
    /// Lead time below which a warning is an alarm (s).
    pub alarm_lead: f64,
    /// Bulk density of the flow (kg/m³), for the basal pressure.
    pub density: f64,
}

/// One row of `predictions.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The reading.
    pub reading: Reading<f64>,
    /// Its flag.
    pub flag: ReadingFlag,
    /// The prediction standing after it.
    pub prediction: Option<Prediction<f64>>,
}

/// The outcome of a replay.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Per reading.
    pub rows: Vec<Row>,
    /// `size_of` the station (bytes).
    pub station_bytes: usize,
    /// Cell size (m).
    pub dx: f64,
    /// The target cell's centre (m from the gauge).
    pub target_x: f64,
}

fn input(msg: impl Into<String>) -> Failure {
    Failure::input(msg)
}

/// A kernel error about a value of the station file, named by its key there (not by a flag).
fn station(e: talus_kernel::Error) -> Failure {
    Failure::in_file(e, "station file")
}

/// Reads the readings CSV.
pub fn read_readings(path: &Path) -> Result<Vec<Reading<f64>>, Failure> {
    let text = crate::io::input::read_text(path, "readings", crate::io::input::MAX_DATA_BYTES)?;
    parse_readings(&text, &path.display().to_string())
}

/// Parses readings; `source` names them in messages.
pub fn parse_readings(text: &str, source: &str) -> Result<Vec<Reading<f64>>, Failure> {
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header = r
        .headers()
        .map_err(|e| input(format!("{source}: {e}")))?
        .clone();
    let col = |name: &str| {
        let mut at = header.iter().enumerate().filter(|(_, h)| *h == name);
        match (at.next(), at.next()) {
            (Some((k, _)), None) => Ok(k),
            (None, _) => Err(input(format!(
                "{source}: no column '{name}' (need t,depth,velocity)"
            ))),
            (Some(_), Some(_)) => Err(input(format!(
                "{source}: column '{name}' given twice (valid: each of t,depth,velocity once)"
            ))),
        }
    };
    let (ct, cd, cv) = (col("t")?, col("depth")?, col("velocity")?);
    let num = |s: Option<&str>| s.map_or(f64::NAN, |s| s.parse::<f64>().unwrap_or(f64::NAN));
    let mut out = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| input(format!("{source}: {e}")))?;
        let v = rec.get(cv).unwrap_or("");
        out.push(Reading {
            t: num(rec.get(ct)),
            depth: num(rec.get(cd)),
            velocity: if v.is_empty() {
                None
            } else {
                Some(num(Some(v)))
            },
        });
    }
    Ok(out)
}

impl StationFile {
    /// Reads a station file.
    pub fn read(path: &Path) -> Result<Self, Failure> {
        let text =
            crate::io::input::read_text(path, "station file", crate::io::input::MAX_TEXT_BYTES)?;
        toml::from_str(&text).map_err(|e| {
            let msg = e.to_string().replace('\n', " ");
            input(format!(
                "{}: {}",
                path.display(),
                crate::io::input::escape(msg.trim())
            ))
        })
    }

    /// The material's physics and the scheme, made as a scene makes them
    /// ([`Material::physics`], [`Numerics::scheme`]); a bad value is named by its key.
    #[allow(clippy::type_complexity)]
    pub(crate) fn physics(
        &self,
    ) -> Result<
        (
            talus_kernel::fv::Physics<f64, AnyEarth<f64>, AnyFriction<f64>>,
            talus_kernel::fv::Scheme<f64, AnyRiemann, AnyRecon>,
        ),
        Failure,
    > {
        let keyed = |e| Failure::in_file(e, "station file");
        let phys = self.material.physics(self.numerics.h_dry).map_err(keyed)?;
        let scheme = self.numerics.scheme().map_err(keyed)?;
        Ok((phys, scheme))
    }

    /// The channel of `[channel]` in NX cells (relative paths against `base`).
    pub(crate) fn channel<const NX: usize>(
        &self,
        base: &Path,
    ) -> Result<Channel<f64, NX>, Failure> {
        let c = &self.channel;
        match (&c.profile, c.length, c.slope_deg) {
            (Some(p), None, None) => {
                let path = base.join(p);
                let text = crate::io::input::read_text(
                    &path,
                    "channel profile",
                    crate::io::input::MAX_DATA_BYTES,
                )?;
                let mut r = csv::ReaderBuilder::new()
                    .trim(csv::Trim::All)
                    .from_reader(text.as_bytes());
                let mut pts = Vec::new();
                for rec in r.records() {
                    let rec = rec.map_err(|e| input(format!("{}: {e}", path.display())))?;
                    let num = |k: usize| {
                        rec.get(k)
                            .and_then(|s| s.parse::<f64>().ok())
                            .ok_or_else(|| {
                                input(format!(
                                    "{}: line {}: need two numbers x,zb",
                                    path.display(),
                                    rec.position().map_or(0, |p| p.line())
                                ))
                            })
                    };
                    pts.push([num(0)?, num(1)?]);
                }
                Channel::from_profile(&pts, c.target_x).map_err(station)
            }
            (None, Some(length), Some(slope)) => {
                let slope =
                    crate::scene::material::degrees(&talus_kernel::limits::PHI, "slope_deg", slope)
                        .map_err(station)?;
                talus_kernel::limits::X
                    .check("length", length)
                    .map_err(station)?;
                Channel::uniform(length / NX as f64, slope.tan(), c.target_x).map_err(station)
            }
            _ => Err(input(
                "[channel]: give either profile = \"FILE\" or both length and slope_deg",
            )),
        }
    }
}

/// Runs the readings through a station built from `file` (relative paths against `base`),
/// reporting the readings done to `progress`.
pub fn replay(
    file: &StationFile,
    base: &Path,
    readings: &[Reading<f64>],
    progress: &mut Progress,
) -> Result<Replay, Failure> {
    let disp = file
        .numerics
        .dispersion()
        .map_err(|e| Failure::in_file(e, "station file"))?;
    macro_rules! sized {
        ($nx:literal) => {
            match disp {
                AnyDispersion::Hydrostatic => {
                    run::<Hydrostatic, $nx>(file, base, readings, Hydrostatic, progress)
                }
                AnyDispersion::Boussinesq(nh) => {
                    run::<Boussinesq<f64>, $nx>(file, base, readings, nh, progress)
                }
            }
        };
    }
    match file.channel.cells {
        100 => sized!(100),
        200 => sized!(200),
        400 => sized!(400),
        other => Err(input(format!(
            "invalid cells in [channel]: {other} (valid: 100, 200 or 400)"
        ))),
    }
}

/// The config of a replayed station: the scene's run-time scheme and physics with the
/// dispersive part `D`.
type StationConfig<D> = Parts<f64, AnyRiemann, AnyRecon, AnyEarth<f64>, AnyFriction<f64>, D>;

fn run<D, const NX: usize>(
    file: &StationFile,
    base: &Path,
    readings: &[Reading<f64>],
    disp: D,
    progress: &mut Progress,
) -> Result<Replay, Failure>
where
    D: FixedScratch<f64, NX, 1>,
{
    let channel = file.channel::<NX>(base)?;
    let (phys, scheme) = file.physics()?;
    let g = &file.gauge;
    let gauge = Gauge::new(g.max_depth, g.max_speed, g.max_gap)
        .and_then(|g0| g0.with_velocity_rule(g.surface_factor, g.froude))
        .map_err(station)?;
    let f = &file.forecast;
    let inflow = match f.inflow {
        InflowRule::Hold => InflowForecast::Hold,
        InflowRule::Trend => InflowForecast::Trend {
            window: f.trend_window,
        },
    };
    let forecast = Forecast::new(f.horizon, f.max_steps, inflow).map_err(station)?;
    let w = &file.warning;
    let th = Thresholds::new(
        w.arrival_depth,
        w.warning_depth,
        w.alarm_depth,
        w.alarm_lead,
    )
    .map_err(station)?;
    let model = Model::<StationConfig<D>>::new(scheme, phys, disp, Boundaries::all(Bc::Wall));
    let mut st: Box<Station<StationConfig<D>, HISTORY, NX>> =
        Box::new(Station::new(&channel, model, gauge, forecast, th, w.density).map_err(station)?);
    let mut rows = Vec::with_capacity(readings.len());
    let n = readings.len();
    for (k, &r) in readings.iter().enumerate() {
        progress.update(k as f64 / n as f64, || {
            format!("reading {} of {n}, t = {} s", k + 1, r.t)
        });
        let up = st.push(r)?;
        rows.push(Row {
            reading: r,
            flag: up.flag,
            prediction: up.prediction.or(st.prediction().copied()),
        });
    }
    Ok(Replay {
        rows,
        station_bytes: std::mem::size_of::<Station<StationConfig<D>, HISTORY, NX>>(),
        dx: channel.dx(),
        target_x: channel.target_x(),
    })
}

fn detail(f: &ReadingFlag) -> String {
    match *f {
        ReadingFlag::Ok => String::new(),
        ReadingFlag::NotFinite { param } => param.to_string(),
        ReadingFlag::Negative { param, value } => format!("{param}={value}"),
        ReadingFlag::OutOfRange { param, value, max } => format!("{param}={value}>{max}"),
        ReadingFlag::TimeBackwards { dt }
        | ReadingFlag::Gap { dt }
        | ReadingFlag::TooLong { dt } => {
            format!("dt={dt}")
        }
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v}"))
}

/// `predictions.csv` of a replay.
pub fn predictions_csv(rep: &Replay) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let _ = w.write_record([
        "t",
        "depth",
        "velocity",
        "flag",
        "detail",
        "arrival",
        "lead",
        "peak_depth",
        "peak_time",
        "peak_bed_pressure",
        "covered",
        "level",
    ]);
    for row in &rep.rows {
        let r = &row.reading;
        let p = row.prediction.as_ref();
        let _ = w.write_record([
            format!("{}", r.t),
            format!("{}", r.depth),
            opt(r.velocity),
            row.flag.name().to_string(),
            detail(&row.flag),
            opt(p.and_then(|p| p.arrival)),
            opt(p.and_then(|p| p.lead())),
            opt(p.map(|p| p.peak_depth)),
            opt(p.map(|p| p.peak_time)),
            opt(p.map(|p| p.peak_bed_pressure)),
            opt(p.map(|p| p.covered)),
            p.map_or(WarningLevel::None, |p| p.level).name().to_string(),
        ]);
    }
    w.into_inner().unwrap_or_default()
}

fn prediction_json(p: &Prediction<f64>) -> serde_json::Value {
    serde_json::json!({
        "time": p.time,
        "arrival": p.arrival,
        "lead": p.lead(),
        "peak_depth": p.peak_depth,
        "peak_time": p.peak_time,
        "peak_bed_pressure": p.peak_bed_pressure,
        "covered": p.covered,
        "steps": p.steps,
        "level": p.level.name(),
    })
}

/// `summary.json` of a replay.
pub fn summary(rep: &Replay) -> serde_json::Value {
    let mut flags: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &rep.rows {
        *flags.entry(r.flag.name()).or_default() += 1;
    }
    let preds: Vec<&Prediction<f64>> = rep
        .rows
        .iter()
        .filter(|r| r.flag.accepted())
        .filter_map(|r| r.prediction.as_ref())
        .collect();
    let mut first = serde_json::Map::new();
    for level in [
        WarningLevel::Watch,
        WarningLevel::Warning,
        WarningLevel::Alarm,
    ] {
        let t = preds.iter().find(|p| p.level >= level).map(|p| p.time);
        first.insert(level.name().into(), t.into());
    }
    let max_level = preds
        .iter()
        .map(|p| p.level)
        .max()
        .unwrap_or(WarningLevel::None);
    let peak = preds
        .iter()
        .max_by(|a, b| a.peak_depth.total_cmp(&b.peak_depth))
        .map(|p| prediction_json(p));
    serde_json::json!({
        "readings": rep.rows.len(),
        "accepted": rep.rows.iter().filter(|r| r.flag.accepted()).count(),
        "flags": flags,
        "max_level": max_level.name(),
        "first_time_at_level": first,
        "largest_predicted_peak": peak,
        "last_prediction": preds.last().map(|p| prediction_json(p)),
        "dx": rep.dx,
        "target_x": rep.target_x,
        "station_bytes": rep.station_bytes,
    })
}

/// `talus replay`.
pub fn run_command(a: &ReplayArgs) -> Result<(), Failure> {
    let file = StationFile::read(&a.station)?;
    let base = a
        .station
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let readings = read_readings(&a.readings)?;
    let mut progress = Progress::new(!a.quiet, "talus replay");
    let rep = replay(&file, &base, &readings, &mut progress)?;
    let csv = predictions_csv(&rep);
    let json = serde_json::to_vec_pretty(&summary(&rep))
        .map_err(|e| Failure::io(format!("cannot render the summary: {e}")))?;
    std::fs::create_dir_all(&a.out)
        .map_err(|e| Failure::io(format!("cannot create {}: {e}", a.out.display())))?;
    write_all_atomic(&[
        (a.out.join("predictions.csv").as_path(), &csv),
        (a.out.join("summary.json").as_path(), &json),
    ])?;
    let elapsed = progress.elapsed();
    progress.close(|| {
        format!(
            "{} readings in {elapsed:.1} s; outputs in {}",
            readings.len(),
            a.out.display()
        )
    });
    Ok(())
}
