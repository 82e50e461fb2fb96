//! The monitoring-station loop: gauge readings in, a routed forecast for a point downstream out.
//!
//! A debris-flow warning station measures, at a gauge section near the top of a channel, the flow
//! depth h (radar or ultrasonic level) and, where it has one, the surface velocity u_s (radar
//! Doppler). [`Station`] takes these readings one at a time, checks each, keeps a bounded history
//! of the accepted ones, routes them down the channel with the kernel's own finite-volume step
//! ([`crate::fv::Grid`], eqs. 24-26 with the closures 39-43 and, if chosen, the Boussinesq
//! correction 29-32), and predicts for a point downstream (a bridge, a village, a road) when the
//! flow arrives, how deep it gets and the peak basal pressure there, with a [`WarningLevel`].
//!
//! # Readings
//!
//! A [`Reading`] is (t, h, u_s) with u_s optional. Each is checked in this order and flagged
//! ([`ReadingFlag`]): a non-finite value, a negative depth or velocity, a value beyond the
//! gauge's range ([`Gauge`]), a time not after the last accepted reading (clock going backwards
//! or a repeated sample), then the interval since the last accepted reading. A rejected reading
//! is skipped and changes nothing: the station after it is exactly the station before it
//! (`Station: PartialEq` is how the tests check it). There is deliberately no rate-of-rise test:
//! a debris-flow front raises the depth by metres within seconds, and a spike filter would reject
//! exactly the reading the station exists for. Gross spikes are caught by the gauge's range.
//!
//! A reading after a longer interval than [`Gauge::max_gap`] (a telemetry outage) is flagged
//! [`ReadingFlag::Gap`] but used: across the gap the station routes the inflow of the last
//! reading before it, held (persistence, the same rule as the forecast's [`InflowForecast::Hold`]),
//! and the reading after the gap starts the record again. Skipping it would lock the station out
//! for good after any outage, since every later reading would follow the same gap.
//!
//! # Inflow
//!
//! The gauge is the upstream end of the channel, an inflow boundary ([`Bc::Inflow`]) with the
//! reading's depth h and discharge per unit width q = h u, where the depth-averaged velocity is
//!
//! ```text
//! u = c_s u_s                 with a measured surface velocity (c_s: Gauge::surface_factor)
//! u = F (g h)^½               without one (F: Gauge::froude, a stated Froude number)
//! ```
//!
//! c_s = 1 is plug flow, the usual assumption for a granular or debris-flow surge; about 0.85
//! suits turbulent water. The Froude rule with F = 1 is a critical-flow rating, q = g^½ h^{3/2}:
//! the control a steep torrent's gauge section usually is. Between two accepted readings the
//! inflow is linear in time. The inflow boundary prescribes both h and q in the ghost cell: for
//! F ≥ 1 at the gauge (supercritical or critical, every wave runs downstream) that is the exact
//! boundary of the hyperbolic system; a subcritical reading is over-determined, and the channel
//! takes the discharge the Riemann problem at its edge lets through.
//!
//! The model is per unit width, 1-D along the thalweg ([`Channel`]: NX cells of the kernel's
//! `Grid<T, NX, 1>` between walls, the far end open), on a horizontal x axis with vertical
//! depths as everywhere in the kernel. A channel of varying width is not modelled.
//!
//! # Prediction
//!
//! On each accepted reading the station advances its channel to the reading's time (on a copy:
//! if that fails, nothing is changed), then forecasts on a second copy: the inflow is held at the
//! reading or extrapolated from the recent trend ([`InflowForecast`]) over a bounded horizon and
//! step budget ([`Forecast`]). At the target cell it records
//!
//! * the arrival: the first time its depth reaches [`Thresholds::arrival_depth`] (already passed
//!   if the flow is there now: the time it first reached it);
//! * the peak depth and its time;
//! * the peak basal pressure ρ (τ_zz)_b/ρ = ρ (g h + p_nh) (Pa), eq. (32) at the bed,
//!   [`crate::fv::Physics::bed_pressure`]: ρ g h for the hydrostatic model, with the nonhydrostatic part
//!   p_nh of the step's last solve for [`crate::fv::Boussinesq`]. It is the vertical normal stress
//!   of the horizontal-vertical frame; the bed-normal pressure of uniform flow on a slope θ is
//!   cos²θ of it (eq. C21), 0.97 at 10°.
//!
//! The [`WarningLevel`] follows from the arrival and the peak depth ([`Thresholds`]).
//!
//! # Bounds and memory
//!
//! Every loop is bounded: the advance and the forecast by their step budgets, the history by
//! N_HIST, the profile resampling by its points. A station holds two channel grids and two
//! scratches of the dispersive part (the state and the forecast copy), the history and its
//! configuration, all fixed-size: `size_of::<Station<f32, Hllc, Muscl<Minmod>, ConstantK<f32>,
//! Coulomb<f32>, Hydrostatic, 64, 200>>()` is 17 448 bytes: two grids of 8 008 bytes and 1 432
//! bytes of history and configuration (printed and bounded by `tests/tests/station.rs`).

use crate::fv::{
    Bc, Boundaries, Cell, Config, Dispersion, FixedScratch, Grid, Hydrograph, Model, NhStore,
    StepReport, Storage,
};
use crate::{Error, Real, limits};
use core::ops::ControlFlow;
use heapless::Deque;

/// One gauge reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading<T> {
    /// Time (s). Use an origin near the data (seconds since the station started or since
    /// midnight), not epoch seconds: f32 resolves t to 6e-8 t.
    pub t: T,
    /// Flow depth at the gauge (m).
    pub depth: T,
    /// Surface velocity (m/s), where the gauge measures one.
    pub velocity: Option<T>,
}

/// What the station made of a reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReadingFlag {
    /// Accepted.
    Ok,
    /// `param` is NaN or infinite: skipped.
    NotFinite {
        /// `t`, `depth` or `velocity`.
        param: &'static str,
    },
    /// `param` is negative: skipped.
    Negative {
        /// `depth` or `velocity`.
        param: &'static str,
        /// The reading.
        value: f64,
    },
    /// `param` is beyond the gauge's range or the kernel's limits: skipped.
    OutOfRange {
        /// `t`, `depth`, `velocity` or `discharge` (h u from the velocity rule).
        param: &'static str,
        /// The reading.
        value: f64,
        /// The largest valid value.
        max: f64,
    },
    /// The time is not after the last accepted reading (dt ≤ 0): skipped.
    TimeBackwards {
        /// t − t_last (s).
        dt: f64,
    },
    /// The reading follows a longer interval than [`Gauge::max_gap`]: used, with the inflow
    /// before the gap held across it (see the module documentation).
    Gap {
        /// t − t_last (s).
        dt: f64,
    },
    /// The interval since the last accepted reading could not be routed within
    /// the step budget of [`Forecast::new`] (a clock jump far ahead): skipped.
    TooLong {
        /// t − t_last (s).
        dt: f64,
    },
}

impl ReadingFlag {
    /// Whether the reading was used ([`Self::Ok`] and [`Self::Gap`]).
    pub fn accepted(&self) -> bool {
        matches!(self, ReadingFlag::Ok | ReadingFlag::Gap { .. })
    }

    /// A short name: `ok`, `not-finite`, `negative`, `out-of-range`, `time-backwards`, `gap`,
    /// `too-long`.
    pub fn name(&self) -> &'static str {
        match self {
            ReadingFlag::Ok => "ok",
            ReadingFlag::NotFinite { .. } => "not-finite",
            ReadingFlag::Negative { .. } => "negative",
            ReadingFlag::OutOfRange { .. } => "out-of-range",
            ReadingFlag::TimeBackwards { .. } => "time-backwards",
            ReadingFlag::Gap { .. } => "gap",
            ReadingFlag::TooLong { .. } => "too-long",
        }
    }
}

/// The warning level of a prediction, in increasing severity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum WarningLevel {
    /// No flow reaches the arrival depth at the target within the forecast.
    None,
    /// A flow arrives, below the warning depth.
    Watch,
    /// The peak depth reaches the warning depth, with more lead time than the alarm lead.
    Warning,
    /// The peak depth reaches the alarm depth, or the warning depth within the alarm lead time.
    Alarm,
}

impl WarningLevel {
    /// `none`, `watch`, `warning` or `alarm`.
    pub fn name(&self) -> &'static str {
        match self {
            WarningLevel::None => "none",
            WarningLevel::Watch => "watch",
            WarningLevel::Warning => "warning",
            WarningLevel::Alarm => "alarm",
        }
    }
}

/// The warning thresholds at the target.
///
/// ```text
/// None     no arrival (depth ≥ arrival_depth) within the forecast
/// Alarm    peak ≥ alarm_depth, or peak ≥ warning_depth and lead ≤ alarm_lead
/// Warning  peak ≥ warning_depth
/// Watch    otherwise
/// ```
///
/// with the lead time = arrival − now (0 once the flow is there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds<T> {
    arrival_depth: T,
    warning_depth: T,
    alarm_depth: T,
    alarm_lead: T,
}

impl<T: Real> Thresholds<T> {
    /// 0 < arrival_depth ≤ warning_depth ≤ alarm_depth (m), alarm_lead ≥ 0 (s).
    pub fn new(
        arrival_depth: T,
        warning_depth: T,
        alarm_depth: T,
        alarm_lead: T,
    ) -> Result<Self, Error> {
        limits::H0.check("arrival_depth", arrival_depth)?;
        if !(warning_depth >= arrival_depth) || !limits::DEPTH.contains(warning_depth) {
            return Err(Error::invalid(
                "warning_depth",
                warning_depth.to_f64(),
                "arrival_depth <= warning_depth <= 1e4 m",
            ));
        }
        if !(alarm_depth >= warning_depth) || !limits::DEPTH.contains(alarm_depth) {
            return Err(Error::invalid(
                "alarm_depth",
                alarm_depth.to_f64(),
                "warning_depth <= alarm_depth <= 1e4 m",
            ));
        }
        if !(alarm_lead >= T::ZERO) || !limits::TIME.contains(alarm_lead) {
            return Err(Error::invalid(
                "alarm_lead",
                alarm_lead.to_f64(),
                "0 <= alarm_lead <= 1e12 s",
            ));
        }
        Ok(Thresholds {
            arrival_depth,
            warning_depth,
            alarm_depth,
            alarm_lead,
        })
    }

    /// The depth that defines arrival (m).
    pub fn arrival_depth(&self) -> T {
        self.arrival_depth
    }

    /// The level of a forecast with peak depth `peak` (m) and lead time `lead` (s) to the
    /// arrival, `None` if no arrival.
    pub fn level(&self, peak: T, lead: Option<T>) -> WarningLevel {
        let Some(lead) = lead else {
            return WarningLevel::None;
        };
        if peak >= self.alarm_depth || (peak >= self.warning_depth && lead <= self.alarm_lead) {
            WarningLevel::Alarm
        } else if peak >= self.warning_depth {
            WarningLevel::Warning
        } else {
            WarningLevel::Watch
        }
    }
}

/// The gauge: its measuring range, the longest regular interval between readings and the rule
/// that turns a reading into a depth-averaged velocity (module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gauge<T> {
    max_depth: T,
    max_speed: T,
    max_gap: T,
    surface_factor: T,
    froude: T,
}

impl<T: Real> Gauge<T> {
    /// Depth range 0..=`max_depth` (m, in [`limits::H0`]), surface velocity 0..=`max_speed`
    /// (m/s, 0 < max_speed ≤ 1e4), a [`ReadingFlag::Gap`] beyond `max_gap` (s, > 0); c_s = 1
    /// and F = 1 ([`Self::with_velocity_rule`]).
    pub fn new(max_depth: T, max_speed: T, max_gap: T) -> Result<Self, Error> {
        limits::H0.check("max_depth", max_depth)?;
        if !(max_speed > T::ZERO) || !limits::SPEED.contains(max_speed) {
            return Err(Error::invalid(
                "max_speed",
                max_speed.to_f64(),
                "0 < max_speed <= 1e4 m/s",
            ));
        }
        limits::STEP.check("max_gap", max_gap)?;
        Ok(Gauge {
            max_depth,
            max_speed,
            max_gap,
            surface_factor: T::ONE,
            froude: T::ONE,
        })
    }

    /// The same with the surface-velocity factor c_s (0 < c_s ≤ 1.5) and the Froude number F
    /// of readings without a velocity (0 < F ≤ 10).
    pub fn with_velocity_rule(self, surface_factor: T, froude: T) -> Result<Self, Error> {
        if !(surface_factor > T::ZERO && surface_factor <= T::from_f64(1.5)) {
            return Err(Error::invalid(
                "surface_factor",
                surface_factor.to_f64(),
                "0 < surface_factor <= 1.5",
            ));
        }
        if !(froude > T::ZERO && froude <= T::from_u32(10)) {
            return Err(Error::invalid(
                "froude",
                froude.to_f64(),
                "0 < froude <= 10",
            ));
        }
        Ok(Gauge {
            surface_factor,
            froude,
            ..self
        })
    }

    /// The longest regular interval between readings (s).
    pub fn max_gap(&self) -> T {
        self.max_gap
    }

    /// The depth-averaged velocity (m/s) of a reading of depth `h` with surface velocity
    /// `surface`: c_s u_s, or F (g h)^½ without one.
    pub fn velocity(&self, h: T, surface: Option<T>, g: T) -> T {
        match surface {
            Some(us) => self.surface_factor * us,
            None => self.froude * (g * h.max(T::ZERO)).sqrt(),
        }
    }

    /// The flag of a reading by its own values (everything but the time order).
    fn check(&self, r: &Reading<T>) -> ReadingFlag {
        let v = r.velocity.unwrap_or(T::ZERO);
        if !r.t.is_finite() {
            return ReadingFlag::NotFinite { param: "t" };
        }
        if !r.depth.is_finite() {
            return ReadingFlag::NotFinite { param: "depth" };
        }
        if !v.is_finite() {
            return ReadingFlag::NotFinite { param: "velocity" };
        }
        if r.depth < T::ZERO {
            return ReadingFlag::Negative {
                param: "depth",
                value: r.depth.to_f64(),
            };
        }
        if v < T::ZERO {
            return ReadingFlag::Negative {
                param: "velocity",
                value: v.to_f64(),
            };
        }
        if r.depth > self.max_depth {
            return ReadingFlag::OutOfRange {
                param: "depth",
                value: r.depth.to_f64(),
                max: self.max_depth.to_f64(),
            };
        }
        if v > self.max_speed {
            return ReadingFlag::OutOfRange {
                param: "velocity",
                value: v.to_f64(),
                max: self.max_speed.to_f64(),
            };
        }
        if !limits::TIME.contains(r.t) {
            return ReadingFlag::OutOfRange {
                param: "t",
                value: r.t.to_f64(),
                max: limits::TIME.hi,
            };
        }
        ReadingFlag::Ok
    }
}

/// How the forecast continues the inflow after the latest reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InflowForecast<T> {
    /// Held at the latest reading (persistence).
    Hold,
    /// The depth follows the least-squares trend of the accepted readings of the last `window`
    /// seconds (at least two, else held), clamped to 0..=max_depth, at the latest velocity.
    Trend {
        /// The window (s).
        window: T,
    },
}

/// The forecast's extent: horizon (s), step budget (shared with the advance between two
/// readings) and the inflow rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forecast<T> {
    horizon: T,
    max_steps: u32,
    inflow: InflowForecast<T>,
}

impl<T: Real> Forecast<T> {
    /// Horizon in (0, 1e6] s, 1 ≤ max_steps ≤ 10⁷.
    pub fn new(horizon: T, max_steps: u32, inflow: InflowForecast<T>) -> Result<Self, Error> {
        if !(horizon > T::ZERO && horizon <= T::from_f64(1e6)) {
            return Err(Error::invalid(
                "horizon",
                horizon.to_f64(),
                "0 < horizon <= 1e6 s",
            ));
        }
        if max_steps == 0 || max_steps > 10_000_000 {
            return Err(Error::invalid(
                "max_steps",
                max_steps as f64,
                "1 <= max_steps <= 1e7",
            ));
        }
        if let InflowForecast::Trend { window } = inflow {
            limits::STEP.check("trend_window", window)?;
        }
        Ok(Forecast {
            horizon,
            max_steps,
            inflow,
        })
    }
}

/// The channel below the gauge: the bed along the thalweg in NX cells of size dx, the gauge at
/// x = 0 (the upstream edge of cell 0), the target cell downstream.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel<T, const NX: usize> {
    dx: T,
    zb: [T; NX],
    target: usize,
}

impl<T: Real, const NX: usize> Channel<T, NX> {
    /// Cells of size `dx` (m) with bed elevations `zb` (m) at their centres and the target at
    /// distance `target_x` (m) from the gauge (its cell: the one containing it).
    pub fn new(dx: T, zb: [T; NX], target_x: T) -> Result<Self, Error> {
        limits::DX.check("dx", dx)?;
        for &z in zb.iter() {
            limits::ELEVATION.check("zb", z)?;
        }
        let target = Self::cell_of(dx, target_x)?;
        Ok(Channel { dx, zb, target })
    }

    /// A uniform slope: z_b = −x tan θ at the cell centres, `tan_theta` ≥ 0.
    pub fn uniform(dx: T, tan_theta: T, target_x: T) -> Result<Self, Error> {
        limits::TAN_PHI.check("tan_theta", tan_theta)?;
        limits::DX.check("dx", dx)?;
        let mut zb = [T::ZERO; NX];
        let half = T::from_f64(0.5);
        let mut x = half * dx;
        for z in zb.iter_mut() {
            *z = -x * tan_theta;
            x += dx;
        }
        Self::new(dx, zb, target_x)
    }

    /// A surveyed long profile: points (x, z_b) (m) with increasing x, at least 2, x measured
    /// from the gauge (the first point is the gauge), resampled linearly to NX cells over
    /// [x_first, x_last]; the target at `target_x` on the same axis.
    pub fn from_profile(points: &[[T; 2]], target_x: T) -> Result<Self, Error> {
        let (Some(first), Some(last)) = (points.first(), points.last()) else {
            return Err(Error::Storage {
                what: "profile points",
                needed: 2,
                provided: 0,
            });
        };
        if points.len() < 2 || NX == 0 {
            return Err(Error::Storage {
                what: "profile points",
                needed: 2,
                provided: points.len(),
            });
        }
        for w in points.windows(2) {
            if let [a, b] = w
                && !(b[0] > a[0])
            {
                return Err(Error::invalid(
                    "profile_x",
                    b[0].to_f64(),
                    "increasing distances along the profile",
                ));
            }
        }
        let (x0, x1) = (first[0], last[0]);
        limits::X.check("profile_x", x0)?;
        limits::X.check("profile_x", x1)?;
        let n = T::from_f64(NX as f64);
        let dx = (x1 - x0) / n;
        let mut zb = [T::ZERO; NX];
        let mut seg = 0usize;
        let half = T::from_f64(0.5);
        for (i, z) in zb.iter_mut().enumerate() {
            let x = x0 + (T::from_f64(i as f64) + half) * dx;
            // The segment [p_seg, p_seg+1] containing x; the cursor only moves forward, so the
            // whole resampling visits each point once.
            while seg + 2 < points.len() && points.get(seg + 1).is_some_and(|p| p[0] < x) {
                seg += 1;
            }
            let (Some(a), Some(b)) = (points.get(seg), points.get(seg + 1)) else {
                break;
            };
            let s = (x - a[0]) / (b[0] - a[0]);
            *z = a[1] + s * (b[1] - a[1]);
        }
        Self::new(dx, zb, target_x - x0)
    }

    fn cell_of(dx: T, target_x: T) -> Result<usize, Error> {
        let k = (target_x / dx).to_f64();
        if !(k >= 0.0 && k < NX as f64) {
            return Err(Error::invalid(
                "target_x",
                target_x.to_f64(),
                "0 <= target_x < the channel's length (NX dx)",
            ));
        }
        Ok(k as usize)
    }

    /// The cell size (m).
    pub fn dx(&self) -> T {
        self.dx
    }

    /// The target cell.
    pub fn target(&self) -> usize {
        self.target
    }

    /// The distance of the target cell's centre from the gauge (m).
    pub fn target_x(&self) -> T {
        (T::from_f64(self.target as f64) + T::from_f64(0.5)) * self.dx
    }

    /// The bed elevations at the cell centres (m).
    pub fn bed(&self) -> &[T; NX] {
        &self.zb
    }
}

/// An accepted reading as the station used it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accepted<T> {
    /// Time (s).
    pub t: T,
    /// Depth (m).
    pub depth: T,
    /// Depth-averaged velocity (m/s) by the gauge's rule.
    pub velocity: T,
    /// Whether the velocity was measured (else the Froude rule).
    pub measured: bool,
    /// Discharge per unit width h u (m²/s).
    pub q: T,
}

/// The station's prediction at the target after a reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction<T> {
    /// The time of the reading (s): now.
    pub time: T,
    /// When the target's depth reaches the arrival depth (s); `None`: not within the forecast.
    pub arrival: Option<T>,
    /// The largest depth at the target from now to the end of the forecast (m).
    pub peak_depth: T,
    /// When it occurs (s).
    pub peak_time: T,
    /// The largest basal pressure ρ (g h + p_nh) at the target over the same time (Pa).
    pub peak_bed_pressure: T,
    /// How far the forecast reached (s after now): the horizon, unless the step budget ran out.
    pub covered: T,
    /// Steps the forecast took.
    pub steps: u32,
    /// The warning level.
    pub level: WarningLevel,
}

impl<T: Real> Prediction<T> {
    /// arrival − now, 0 once the flow is there; `None` without an arrival.
    pub fn lead(&self) -> Option<T> {
        self.arrival.map(|a| (a - self.time).max(T::ZERO))
    }
}

/// What one reading did: its flag, and the new prediction if it was accepted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update<T> {
    /// The flag.
    pub flag: ReadingFlag,
    /// The prediction after an accepted reading; `None` after a skipped one (the previous
    /// prediction, [`Station::prediction`], stands).
    pub prediction: Option<Prediction<T>>,
}

/// The storage of a station's channel: a grid one cell wide with the dispersive part's storage.
pub type ChannelGrid<C, const NX: usize> = Grid<
    <C as Config>::T,
    NX,
    1,
    <<C as Config>::Disp as FixedScratch<<C as Config>::T, NX, 1>>::Store,
>;

/// The station: channel, model, gauge, forecast and thresholds, the channel's state at the
/// latest accepted reading, and the last N_HIST accepted readings.
///
/// Type parameters: the model's [`Config`] (scalar, scheme, physics, dispersive part), the
/// history length and the number of cells.
///
/// Equality compares the station's state and configuration, not the working copy of the
/// channel the advance and the forecast step on.
pub struct Station<C, const N_HIST: usize, const NX: usize>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    model: Model<C>,
    gauge: Gauge<C::T>,
    forecast: Forecast<C::T>,
    thresholds: Thresholds<C::T>,
    density: C::T,
    target: usize,
    grid: ChannelGrid<C, NX>,
    work: ChannelGrid<C, NX>,
    history: Deque<Accepted<C::T>, N_HIST>,
    arrived: Option<C::T>,
    last: Option<Prediction<C::T>>,
}

impl<C, const N_HIST: usize, const NX: usize> Clone for Station<C, N_HIST, NX>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    fn clone(&self) -> Self {
        Station {
            model: self.model.clone(),
            gauge: self.gauge,
            forecast: self.forecast,
            thresholds: self.thresholds,
            density: self.density,
            target: self.target,
            grid: self.grid.clone(),
            work: self.work.clone(),
            history: self.history.clone(),
            arrived: self.arrived,
            last: self.last,
        }
    }
}

impl<C, const N_HIST: usize, const NX: usize> core::fmt::Debug for Station<C, N_HIST, NX>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Station")
            .field("model", &self.model)
            .field("gauge", &self.gauge)
            .field("forecast", &self.forecast)
            .field("thresholds", &self.thresholds)
            .field("density", &self.density)
            .field("target", &self.target)
            .field("grid", &self.grid)
            .field("history", &self.history)
            .field("arrived", &self.arrived)
            .field("last", &self.last)
            .finish()
    }
}

impl<C, const N_HIST: usize, const NX: usize> PartialEq for Station<C, N_HIST, NX>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    fn eq(&self, o: &Self) -> bool {
        self.model == o.model
            && self.gauge == o.gauge
            && self.forecast == o.forecast
            && self.thresholds == o.thresholds
            && self.density == o.density
            && self.target == o.target
            && self.grid == o.grid
            && self.history == o.history
            && self.arrived == o.arrived
            && self.last == o.last
    }
}

/// The target's record over a run of steps, with the time the run reached and its steps.
#[derive(Debug, Clone, Copy)]
struct Watch<T> {
    arrival: Option<T>,
    peak: T,
    peak_time: T,
    peak_pb: T,
    reached: T,
    steps: u32,
}

impl<C, const N_HIST: usize, const NX: usize> Station<C, N_HIST, NX>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    const HISTORY_OK: () = assert!(N_HIST >= 2, "a station keeps at least two readings");

    /// A station over a dry channel, stepped by `model` (its boundaries are the station's: the
    /// gauge's inflow upstream, open downstream, walls across); `density` ρ (kg/m³, 1 to 1e5)
    /// turns the basal stress per unit density into Pa.
    pub fn new(
        channel: &Channel<C::T, NX>,
        model: Model<C>,
        gauge: Gauge<C::T>,
        forecast: Forecast<C::T>,
        thresholds: Thresholds<C::T>,
        density: C::T,
    ) -> Result<Self, Error> {
        let () = Self::HISTORY_OK;
        if !(density >= C::T::ONE && density <= C::T::from_f64(1e5)) {
            return Err(Error::invalid(
                "density",
                density.to_f64(),
                "1 <= density <= 1e5 kg/m^3",
            ));
        }
        let grid = ChannelGrid::<C, NX>::new(channel.dx, channel.dx, [channel.zb])?;
        Ok(Station {
            model,
            gauge,
            forecast,
            thresholds,
            density,
            target: channel.target,
            work: grid.clone(),
            grid,
            history: Deque::new(),
            arrived: None,
            last: None,
        })
    }

    /// The channel's state at the latest accepted reading.
    pub fn grid(&self) -> &ChannelGrid<C, NX> {
        &self.grid
    }

    /// The accepted readings, oldest first (at most N_HIST).
    pub fn history(&self) -> impl Iterator<Item = &Accepted<C::T>> {
        self.history.iter()
    }

    /// The latest accepted reading.
    pub fn latest(&self) -> Option<&Accepted<C::T>> {
        self.history.back()
    }

    /// The prediction after the latest accepted reading.
    pub fn prediction(&self) -> Option<&Prediction<C::T>> {
        self.last.as_ref()
    }

    /// The walls across the channel, the gauge's inflow `hg` upstream, open downstream.
    fn boundaries(hg: Hydrograph<C::T>) -> Boundaries<C::T> {
        Boundaries {
            west: Bc::Inflow(hg),
            east: Bc::Open,
            south: Bc::Wall,
            north: Bc::Wall,
        }
    }

    /// Takes one reading: flags it and, if it is accepted, routes the channel to its time and
    /// forecasts (module documentation). A skipped reading changes nothing. An error of the
    /// advance (a step that produced a non-finite state) leaves the station as it was; an error
    /// of the forecast leaves the reading routed and the previous prediction standing.
    pub fn push(&mut self, r: Reading<C::T>) -> Result<Update<C::T>, Error> {
        let skip = |flag| {
            Ok(Update {
                flag,
                prediction: None,
            })
        };
        let mut flag = self.gauge.check(&r);
        if flag != ReadingFlag::Ok {
            return skip(flag);
        }
        let g = self.model.physics().g();
        let u = self.gauge.velocity(r.depth, r.velocity, g);
        let q = r.depth * u;
        if !limits::DISCHARGE.contains(q) {
            return skip(ReadingFlag::OutOfRange {
                param: "discharge",
                value: q.to_f64(),
                max: limits::DISCHARGE.hi,
            });
        }
        // No discharge without a depth (a velocity on a dry gauge is noise).
        let (u, q) = if r.depth > C::T::ZERO {
            (u, q)
        } else {
            (C::T::ZERO, C::T::ZERO)
        };
        let now = Accepted {
            t: r.t,
            depth: r.depth,
            velocity: u,
            measured: r.velocity.is_some(),
            q,
        };
        let mut arrived = self.arrived;
        if let Some(prev) = self.history.back().copied() {
            let dt = r.t - prev.t;
            if !(dt > C::T::ZERO) {
                return skip(ReadingFlag::TimeBackwards { dt: dt.to_f64() });
            }
            let gap = dt > self.gauge.max_gap;
            if gap {
                flag = ReadingFlag::Gap { dt: dt.to_f64() };
            }
            let hg = if gap {
                Hydrograph::new(&[[prev.t, prev.q, prev.depth]])?
            } else {
                Hydrograph::new(&[[prev.t, prev.q, prev.depth], [r.t, q, r.depth]])?
            };
            self.work.clone_from(&self.grid);
            let watch = self.run(Self::boundaries(hg), (prev.t, r.t))?;
            if watch.reached < r.t {
                return skip(ReadingFlag::TooLong { dt: dt.to_f64() });
            }
            // Arrival in the nowcast: the first crossing, forgotten once the target is below the
            // arrival depth again (the surge has passed).
            if arrived.is_none() {
                arrived = watch.arrival;
            }
            core::mem::swap(&mut self.grid, &mut self.work);
        }
        let depth_now = self.target_depth(&self.grid);
        if depth_now < self.thresholds.arrival_depth {
            arrived = None;
        } else if arrived.is_none() {
            arrived = Some(r.t);
        }
        self.arrived = arrived;
        if self.history.is_full() {
            let _ = self.history.pop_front();
        }
        let _ = self.history.push_back(now);
        let prediction = self.forecast_from(r.t)?;
        self.last = Some(prediction);
        Ok(Update {
            flag,
            prediction: Some(prediction),
        })
    }

    /// Steps the working copy from t0 (its state's time) to t1 with the boundaries `bcs` (at
    /// most the forecast's step budget) and watches the target cell: the first time its depth
    /// reaches the arrival depth, its peak depth and the peak basal pressure ρ (g h + p_nh)
    /// (eq. 32 at the bed), with the time reached and the steps taken.
    fn run(&mut self, bcs: Boundaries<C::T>, (t0, t1): (C::T, C::T)) -> Result<Watch<C::T>, Error> {
        let mut watch = Watch {
            arrival: None,
            peak: C::T::ZERO,
            peak_time: t0,
            peak_pb: C::T::ZERO,
            reached: t0,
            steps: 0,
        };
        let model = self.model.clone().with_boundaries(bcs);
        self.work.set_time(t0)?;
        let (target, arrival_depth, density) =
            (self.target, self.thresholds.arrival_depth, self.density);
        let watching = |g: &ChannelGrid<C, NX>, _: &StepReport<C::T>| {
            let c = target_cell(g, target);
            let t = Storage::time(g);
            if c.h > watch.peak {
                watch.peak = c.h;
                watch.peak_time = t;
            }
            watch.peak_pb = watch.peak_pb.max(basal_stress(&model, g, target, density));
            if watch.arrival.is_none() && c.h >= arrival_depth {
                watch.arrival = Some(t);
            }
            ControlFlow::Continue(())
        };
        let steps = u64::from(self.forecast.max_steps);
        let done = model.advance_to(&mut self.work, t1, steps, watching)?;
        watch.reached = done.t;
        watch.steps = done.steps as u32;
        Ok(watch)
    }

    fn target_depth(&self, grid: &ChannelGrid<C, NX>) -> C::T {
        target_cell(grid, self.target).h
    }

    /// The inflow of the forecast from the latest reading `now`.
    fn forecast_inflow(&self, now: &Accepted<C::T>) -> Result<Hydrograph<C::T>, Error> {
        let hold = Hydrograph::new(&[[now.t, now.q, now.depth]]);
        let InflowForecast::Trend { window } = self.forecast.inflow else {
            return hold;
        };
        // Least squares of depth against time over the window.
        let (mut n, mut st, mut sh, mut stt, mut sth) =
            (C::T::ZERO, C::T::ZERO, C::T::ZERO, C::T::ZERO, C::T::ZERO);
        for a in self.history.iter().filter(|a| a.t >= now.t - window) {
            let t = a.t - now.t;
            n += C::T::ONE;
            st += t;
            sh += a.depth;
            stt += t * t;
            sth += t * a.depth;
        }
        let den = n * stt - st * st;
        if !(n >= C::T::from_u32(2)) || !(den > C::T::ZERO) {
            return hold;
        }
        let slope = (n * sth - st * sh) / den;
        // The extrapolated depth until it reaches 0 or the gauge's range, or the horizon.
        let mut span = self.forecast.horizon;
        let max = self.gauge.max_depth;
        if slope < C::T::ZERO {
            span = span.min(now.depth / -slope);
        } else if slope > C::T::ZERO {
            span = span.min((max - now.depth).max(C::T::ZERO) / slope);
        }
        let h_end = (now.depth + slope * span).max(C::T::ZERO).min(max);
        if !(span > C::T::ZERO) || !span.is_finite() || !h_end.is_finite() {
            return hold;
        }
        let q_end = if h_end > C::T::ZERO {
            h_end * now.velocity
        } else {
            C::T::ZERO
        };
        Hydrograph::new(&[[now.t, now.q, now.depth], [now.t + span, q_end, h_end]]).or(hold)
    }

    fn forecast_from(&mut self, now_t: C::T) -> Result<Prediction<C::T>, Error> {
        let Some(now) = self.history.back().copied() else {
            return Err(Error::Storage {
                what: "station history",
                needed: 1,
                provided: 0,
            });
        };
        let hg = self.forecast_inflow(&now)?;
        self.work.clone_from(&self.grid);
        let end = now_t + self.forecast.horizon;
        let watch = self.run(Self::boundaries(hg), (now_t, end))?;
        // The state now counts too (peak and arrival).
        let c = target_cell(&self.grid, self.target);
        let p_now = basal_stress(&self.model, &self.grid, self.target, self.density);
        let (mut peak, mut peak_time, mut peak_pb) = (watch.peak, watch.peak_time, watch.peak_pb);
        if !(c.h < peak) {
            peak = c.h;
            peak_time = now_t;
        }
        peak_pb = peak_pb.max(p_now);
        let arrival = self.arrived.or(watch.arrival);
        let lead = arrival.map(|a| (a - now_t).max(C::T::ZERO));
        Ok(Prediction {
            time: now_t,
            arrival,
            peak_depth: peak,
            peak_time,
            peak_bed_pressure: peak_pb,
            covered: watch.reached - now_t,
            steps: watch.steps,
            level: self.thresholds.level(peak, lead),
        })
    }
}

/// The state of cell `target` of a channel.
fn target_cell<T: Real, S: NhStore<T>, const NX: usize>(
    g: &Grid<T, NX, 1, S>,
    target: usize,
) -> Cell<T> {
    g.cells()
        .first()
        .and_then(|row| row.get(target))
        .copied()
        .unwrap_or_default()
}

/// The basal normal stress ρ (g h + p_nh) (Pa, eq. 32 at the bed) of cell `target` of a channel
/// stepped by `model`.
fn basal_stress<C, const NX: usize>(
    model: &Model<C>,
    g: &ChannelGrid<C, NX>,
    target: usize,
    density: C::T,
) -> C::T
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    let p_nh = model.dispersion().bed_pressure_nh(&g.nh(), target);
    density * model.physics().bed_pressure(&target_cell(g, target), p_nh)
}

/// A small station in f32 for the firmware's link-time panic check: 32 cells of 25 m on a
/// 10° slope, water-like Coulomb flow (K = 1, φ_bed = 8°), hydrostatic, 8 readings of history,
/// fed `readings` as (t, depth, surface velocity; NaN for none). Returns the warning level after
/// the last reading (`None` if none was accepted) or the first error.
pub fn station_demo_entry(readings: &[[f32; 3]]) -> Result<WarningLevel, Error> {
    use crate::fv::{ConstantK, Coulomb, Hllc, Hydrostatic, Minmod, Muscl, Parts, Physics, Scheme};
    const NX: usize = 32;
    let channel = Channel::<f32, NX>::uniform(25.0, 0.176_327, 600.0)?;
    type Demo = Parts<f32, Hllc, Muscl<Minmod>, ConstantK<f32>, Coulomb<f32>, Hydrostatic>;
    let model = Model::<Demo>::new(
        Scheme::new(Hllc, Muscl(Minmod), 0.45)?,
        Physics::new(9.81, ConstantK::new(1.0)?, Coulomb::new(0.140_541)?, 1e-6)?,
        Hydrostatic,
        Boundaries::all(Bc::Wall),
    );
    let mut st = Station::<Demo, 8, NX>::new(
        &channel,
        model,
        Gauge::new(10.0, 30.0, 30.0)?,
        Forecast::new(120.0, 20_000, InflowForecast::Trend { window: 60.0 })?,
        Thresholds::new(0.1, 0.5, 1.5, 60.0)?,
        2000.0,
    )?;
    for &[t, depth, v] in readings {
        let velocity = if v.is_nan() { None } else { Some(v) };
        st.push(Reading { t, depth, velocity })?;
    }
    Ok(st.prediction().map_or(WarningLevel::None, |p| p.level))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_demo_station_warns_of_a_surge() {
        let surge: [[f32; 3]; 6] = [
            [0.0, 0.0, f32::NAN],
            [10.0, 0.5, 2.0],
            [20.0, f32::NAN, 2.0],
            [30.0, 1.5, 4.0],
            [25.0, 1.5, 4.0],
            [40.0, 2.0, f32::NAN],
        ];
        // 2 m at the gauge, rising: the flow reaches the target within the horizon, deeper
        // than the alarm depth.
        assert_eq!(station_demo_entry(&surge), Ok(WarningLevel::Alarm));
        assert_eq!(station_demo_entry(&[]), Ok(WarningLevel::None));
    }

    #[test]
    fn flags_and_configuration_are_validated() {
        let g = Gauge::new(5.0_f64, 10.0, 30.0).unwrap();
        assert!(Gauge::new(0.0_f64, 10.0, 30.0).is_err());
        assert!(g.with_velocity_rule(0.0, 1.0).is_err());
        assert!(g.with_velocity_rule(1.0, 11.0).is_err());
        assert!(Forecast::new(0.0_f64, 10, InflowForecast::Hold).is_err());
        assert!(Forecast::new(10.0_f64, 0, InflowForecast::Hold).is_err());
        assert!(Channel::<f64, 10>::uniform(1.0, 0.1, 10.0).is_err());
        assert!(Channel::<f64, 10>::from_profile(&[[0.0, 0.0]], 1.0).is_err());
        assert!(Channel::<f64, 10>::from_profile(&[[0.0, 0.0], [0.0, 1.0]], 1.0).is_err());
        let c =
            Channel::<f64, 4>::from_profile(&[[0.0, 0.0], [2.0, -2.0], [4.0, -2.0]], 3.0).unwrap();
        assert_eq!(c.bed(), &[-0.5, -1.5, -2.0, -2.0]);
        assert_eq!(c.target(), 3);
        assert!(ReadingFlag::Gap { dt: 1.0 }.accepted());
        assert!(!ReadingFlag::TimeBackwards { dt: 0.0 }.accepted());
    }
}
