//! The gauge and its readings: what a reading is, how the station flags it, and the rule that
//! turns an accepted reading into the inflow (module documentation of [`super`], "Readings" and
//! "Inflow").

use crate::{Error, Real, limits};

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
    /// before the gap held across it (module documentation of [`super`]).
    Gap {
        /// t − t_last (s).
        dt: f64,
    },
    /// The interval since the last accepted reading could not be routed within
    /// the step budget of [`super::Forecast::new`] (a clock jump far ahead): skipped; the
    /// channel keeps the part it was routed, and the next reading routes on from there.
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

/// The gauge: its measuring range, the longest regular interval between readings and the rule
/// that turns a reading into a depth-averaged velocity (module documentation of [`super`]).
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

    /// The largest depth the gauge measures (m).
    pub fn max_depth(&self) -> T {
        self.max_depth
    }

    /// The largest surface velocity the gauge measures (m/s).
    pub fn max_speed(&self) -> T {
        self.max_speed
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

    /// The flag of a reading by its own values (everything but the time order), in the order of
    /// the module documentation: not finite, negative, beyond the gauge's range, a time beyond
    /// [`limits::TIME`]. Not the discharge: [`Self::accept`] checks it.
    pub fn check(&self, r: &Reading<T>) -> ReadingFlag {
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

    /// The reading as the station uses it under gravity `g` (m/s²), or the flag that rejects it
    /// by its own values: [`Self::check`], then the discharge per unit width q = h u by the
    /// velocity rule ([`Self::velocity`]) within [`limits::DISCHARGE`]. A dry gauge (h = 0)
    /// gives no discharge: a velocity without a depth is noise.
    pub fn accept(&self, r: &Reading<T>, g: T) -> Result<Accepted<T>, ReadingFlag> {
        let flag = self.check(r);
        if flag != ReadingFlag::Ok {
            return Err(flag);
        }
        let u = self.velocity(r.depth, r.velocity, g);
        let q = r.depth * u;
        if !limits::DISCHARGE.contains(q) {
            return Err(ReadingFlag::OutOfRange {
                param: "discharge",
                value: q.to_f64(),
                max: limits::DISCHARGE.hi,
            });
        }
        let (velocity, q) = if r.depth > T::ZERO {
            (u, q)
        } else {
            (T::ZERO, T::ZERO)
        };
        Ok(Accepted {
            t: r.t,
            depth: r.depth,
            velocity,
            measured: r.velocity.is_some(),
            q,
        })
    }
}
