//! The forecast from the latest reading: how far it looks ([`Forecast`]), how it continues the
//! inflow ([`InflowForecast`]), what it predicts at the target ([`Prediction`]) and the warning
//! that follows ([`Thresholds`], [`WarningLevel`]); module documentation of [`super`],
//! "Prediction".

use super::gauge::Accepted;
use crate::fv::Hydrograph;
use crate::{Error, Real, limits};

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

    /// The horizon (s).
    pub fn horizon(&self) -> T {
        self.horizon
    }

    /// The step budget of one forecast and of one advance between readings.
    pub fn max_steps(&self) -> u32 {
        self.max_steps
    }

    /// The inflow rule.
    pub fn inflow(&self) -> InflowForecast<T> {
        self.inflow
    }

    /// The inflow hydrograph of the forecast from the latest reading `now`, with the accepted
    /// readings `history` (oldest first, `now` among them) and the gauge's largest depth
    /// `max_depth` (m): `now` held, or for [`InflowForecast::Trend`] the least-squares line
    /// h(t) of the readings in the window, followed from `now` until it reaches 0 or
    /// `max_depth` or the horizon ends, at the velocity of `now`. Held if the trend is not
    /// defined (fewer than two readings in the window). The hydrograph's times are seconds
    /// after `origin` (the forecast's start, on the readings' clock).
    pub(super) fn inflow_from<'a>(
        &self,
        now: &Accepted<T>,
        history: impl Iterator<Item = &'a Accepted<T>>,
        max_depth: T,
        origin: T,
    ) -> Result<Hydrograph<T>, Error> {
        let t_now = now.t - origin;
        let hold = Hydrograph::new(&[[t_now, now.q, now.depth]]);
        let InflowForecast::Trend { window } = self.inflow else {
            return hold;
        };
        // Least squares of depth against time over the window.
        let (mut n, mut st, mut sh, mut stt, mut sth) =
            (T::ZERO, T::ZERO, T::ZERO, T::ZERO, T::ZERO);
        for a in history.filter(|a| a.t >= now.t - window) {
            let t = a.t - now.t;
            n += T::ONE;
            st += t;
            sh += a.depth;
            stt += t * t;
            sth += t * a.depth;
        }
        let den = n * stt - st * st;
        if !(n >= T::from_u32(2)) || !(den > T::ZERO) {
            return hold;
        }
        let slope = (n * sth - st * sh) / den;
        // The extrapolated depth until it reaches 0 or the gauge's range, or the horizon.
        let mut span = self.horizon;
        if slope < T::ZERO {
            span = span.min(now.depth / -slope);
        } else if slope > T::ZERO {
            span = span.min((max_depth - now.depth).max(T::ZERO) / slope);
        }
        let h_end = (now.depth + slope * span).max(T::ZERO).min(max_depth);
        if !(span > T::ZERO) || !span.is_finite() || !h_end.is_finite() {
            return hold;
        }
        let q_end = if h_end > T::ZERO {
            h_end * now.velocity
        } else {
            T::ZERO
        };
        Hydrograph::new(&[[t_now, now.q, now.depth], [t_now + span, q_end, h_end]]).or(hold)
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

/// The station's prediction at the target after a reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction<T> {
    /// The time the forecast starts from (s): the reading's, now, or the later time a
    /// too-long interval was routed to ([`super::ReadingFlag::TooLong`]).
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
