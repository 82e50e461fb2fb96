//! Gauge faults on demand: [`FaultInjector`] corrupts a stream of readings on its way to
//! [`super::Station::push`], the way smoltcp's `phy::FaultInjector` corrupts packets on their way
//! to a network stack. For tests, replays and a firmware's test mode: no allocation, no panic,
//! deterministic for a given seed.
//!
//! Each reading passes through [`FaultInjector::apply`], which returns it as a faulty gauge would
//! have sent it (or nothing: dropped) with the fault it injected, if any. Four kinds of fault,
//! each with its own [`Schedule`] (never, a rate, or every n-th reading):
//!
//! | kind | what happens to the reading | what the station flags |
//! |---|---|---|
//! | not finite ([`FaultInjector::with_not_finite`]) | t, depth or velocity set to NaN | [`ReadingFlag::NotFinite`](super::ReadingFlag::NotFinite) |
//! | spike ([`FaultInjector::with_spike`]) | depth or velocity multiplied by a factor or set to a value ([`Spike`]) | [`ReadingFlag::OutOfRange`](super::ReadingFlag::OutOfRange) beyond the gauge's range, [`ReadingFlag::Negative`](super::ReadingFlag::Negative) below 0; nothing within the range (a plausible spike: the station cannot tell it from a surge) |
//! | outage ([`FaultInjector::with_outage`]) | this reading and the next n − 1 dropped | [`ReadingFlag::Gap`](super::ReadingFlag::Gap) on the reading after, if the interval exceeds [`super::Gauge::max_gap`] |
//! | clock jump ([`FaultInjector::with_clock_back`], [`FaultInjector::with_clock_ahead`]) | t moved back or ahead by a number of seconds, for this reading only or from it on ([`Clock`]) | back: [`ReadingFlag::TimeBackwards`](super::ReadingFlag::TimeBackwards) while t is not after the last accepted reading; ahead: [`ReadingFlag::Gap`](super::ReadingFlag::Gap) (or [`ReadingFlag::TooLong`](super::ReadingFlag::TooLong)) at the jump, then TimeBackwards for the true readings until they pass it |
//!
//! A reading gets at most one fault. The kinds are tried in the order outage (one under way, or
//! a new one), clock back, clock ahead, not finite, spike; the first that strikes wins and the
//! others do nothing to that reading.
//!
//! # Determinism
//!
//! The random schedules draw from a xorshift32 generator (Marsaglia 2003: shifts 13, 17, 5) with
//! a nonzero seed. Every reading takes five draws, one per kind in that order, whether or not the
//! kind is configured or strikes: the random decisions of a kind at the k-th reading
//! depend only on the seed and k, so configuring another kind does not move its faults (it may
//! take precedence over them). A reading without a fault passes unchanged, bit for bit, unless a
//! lasting clock jump ([`Clock::Step`]) has shifted its time.

use super::gauge::Reading;
use crate::{Error, Real, limits};

/// When a fault strikes, counted over the readings given to the injector (the first is
/// reading 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Schedule {
    /// Never.
    Never,
    /// Each reading independently with probability `per_mille` / 1000 (0 to 1000).
    Rate {
        /// The chance per reading, in thousandths.
        per_mille: u16,
    },
    /// The readings `first`, `first + every`, `first + 2 every`, ... (`every` ≥ 1).
    Every {
        /// The first reading struck.
        first: u32,
        /// The interval between struck readings.
        every: u32,
    },
}

impl Schedule {
    /// `Ok` if valid; the errors name `rate` or `every` as given.
    fn check(self, rate: &'static str, every_name: &'static str) -> Result<Self, Error> {
        match self {
            Schedule::Rate { per_mille } if per_mille > 1000 => Err(Error::invalid(
                rate,
                f64::from(per_mille),
                "0 <= per_mille <= 1000",
            )),
            Schedule::Every { every: 0, .. } => Err(Error::invalid(every_name, 0.0, "every >= 1")),
            s => Ok(s),
        }
    }

    /// Whether reading `index` is struck, with the reading's draw `draw` for this kind.
    fn strikes(self, index: u64, draw: u32) -> bool {
        match self {
            Schedule::Never => false,
            // ⌊1000 draw / 2³²⌋ is uniform on 0..=999 (to 3e-7).
            Schedule::Rate { per_mille } => (u64::from(draw) * 1000) >> 32 < u64::from(per_mille),
            Schedule::Every { first, every } => {
                index
                    .checked_sub(u64::from(first))
                    .and_then(|k| k.checked_rem(u64::from(every)))
                    == Some(0)
            }
        }
    }
}

/// A value of a reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// The time t.
    Time,
    /// The depth.
    Depth,
    /// The surface velocity (a reading without one gets one).
    Velocity,
}

impl Field {
    /// `t`, `depth` or `velocity`: the names of [`super::ReadingFlag`].
    pub fn name(self) -> &'static str {
        match self {
            Field::Time => "t",
            Field::Depth => "depth",
            Field::Velocity => "velocity",
        }
    }
}

/// What a spike does to a reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spike<T> {
    /// The depth multiplied by the factor.
    DepthTimes(T),
    /// The depth set to the value (m).
    DepthTo(T),
    /// The surface velocity multiplied by the factor (a reading without one is left alone).
    VelocityTimes(T),
    /// The surface velocity set to the value (m/s), also on a reading without one.
    VelocityTo(T),
}

/// How long a clock jump lasts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    /// This reading only: a mis-stamped sample, the clock is right again at the next.
    Glitch,
    /// This reading and every later one: the clock was set wrong and stays so.
    Step,
}

/// A fault the injector put into a reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fault<T> {
    /// `param` (`t`, `depth` or `velocity`) was set to NaN.
    NotFinite {
        /// The value's name, as in [`ReadingFlag::NotFinite`](super::ReadingFlag::NotFinite).
        param: &'static str,
    },
    /// `param` (`depth` or `velocity`) was set to `value`.
    Spike {
        /// The value's name, as in [`ReadingFlag::OutOfRange`](super::ReadingFlag::OutOfRange).
        param: &'static str,
        /// What the reading now says.
        value: T,
    },
    /// The reading was dropped (an outage), with `left` more readings of the outage to drop.
    Dropped {
        /// Readings still to drop after this one.
        left: u32,
    },
    /// The reading's time was moved by `by` seconds (negative: back), for this reading or, with
    /// [`Clock::Step`], from it on.
    ClockJump {
        /// The shift (s).
        by: T,
        /// How long it lasts.
        clock: Clock,
    },
}

impl<T> Fault<T> {
    /// `not-finite`, `spike`, `dropped` or `clock-jump`.
    pub fn name(&self) -> &'static str {
        match self {
            Fault::NotFinite { .. } => "not-finite",
            Fault::Spike { .. } => "spike",
            Fault::Dropped { .. } => "dropped",
            Fault::ClockJump { .. } => "clock-jump",
        }
    }
}

/// A reading after the injector: what the gauge sends (`None`: nothing, the reading was
/// dropped) and the fault injected, if any.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Injected<T> {
    /// The reading as sent.
    pub reading: Option<Reading<T>>,
    /// The fault, if one struck.
    pub fault: Option<Fault<T>>,
}

/// A fault injector over readings (module documentation): configured with the `with_*` methods,
/// each of which validates its parameters; a new one injects nothing.
///
/// ```
/// use talus_kernel::station::Reading;
/// use talus_kernel::station::fault::{Clock, FaultInjector, Field, Schedule, Spike};
///
/// let mut faulty = FaultInjector::<f64>::new(7)?
///     .with_not_finite(Schedule::Rate { per_mille: 50 }, Field::Depth)?
///     .with_spike(Schedule::Every { first: 3, every: 10 }, Spike::DepthTo(42.0))?
///     .with_outage(Schedule::Every { first: 20, every: 100 }, 5)?
///     .with_clock_back(Schedule::Rate { per_mille: 20 }, 15.0, Clock::Glitch)?;
/// let r = Reading { t: 0.0, depth: 0.5, velocity: Some(2.0) };
/// let out = faulty.apply(r);
/// assert_eq!((out.reading, out.fault), (Some(r), None));
/// # Ok::<(), talus_kernel::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FaultInjector<T> {
    rng: u32,
    seen: u64,
    not_finite: (Schedule, Field),
    spike: (Schedule, Spike<T>),
    outage: (Schedule, u32),
    clock_back: (Schedule, T, Clock),
    clock_ahead: (Schedule, T, Clock),
    dropping: u32,
    offset: T,
}

impl<T: Real> FaultInjector<T> {
    /// An injector that injects nothing yet, its random schedules drawn from `seed` (≠ 0).
    pub fn new(seed: u32) -> Result<Self, Error> {
        if seed == 0 {
            return Err(Error::invalid(
                "seed",
                0.0,
                "seed != 0 (xorshift32 has no zero state)",
            ));
        }
        Ok(FaultInjector {
            rng: seed,
            seen: 0,
            not_finite: (Schedule::Never, Field::Depth),
            spike: (Schedule::Never, Spike::DepthTimes(T::ONE)),
            outage: (Schedule::Never, 1),
            clock_back: (Schedule::Never, T::ONE, Clock::Glitch),
            clock_ahead: (Schedule::Never, T::ONE, Clock::Glitch),
            dropping: 0,
            offset: T::ZERO,
        })
    }

    /// The same, setting `field` of the readings `when` strikes to NaN (`T::from_f64(NaN)`,
    /// which for the fixed-point scalars is their poison). Errors name `not_finite_per_mille`
    /// or `not_finite_every`.
    pub fn with_not_finite(self, when: Schedule, field: Field) -> Result<Self, Error> {
        let when = when.check("not_finite_per_mille", "not_finite_every")?;
        Ok(FaultInjector {
            not_finite: (when, field),
            ..self
        })
    }

    /// The same, with the spike `spike` (a finite factor or value) on the readings `when`
    /// strikes. Errors name `spike_per_mille`, `spike_every`, `spike_factor` or `spike_value`.
    pub fn with_spike(self, when: Schedule, spike: Spike<T>) -> Result<Self, Error> {
        let when = when.check("spike_per_mille", "spike_every")?;
        let (name, v) = match spike {
            Spike::DepthTimes(k) | Spike::VelocityTimes(k) => ("spike_factor", k),
            Spike::DepthTo(v) | Spike::VelocityTo(v) => ("spike_value", v),
        };
        if !v.is_finite() {
            return Err(Error::invalid(
                name,
                v.to_f64(),
                "a finite number (NaN is the not-finite fault)",
            ));
        }
        Ok(FaultInjector {
            spike: (when, spike),
            ..self
        })
    }

    /// The same, with outages of `readings` (≥ 1) consecutive readings dropped, starting at the
    /// readings `when` strikes (not during an outage). Errors name `outage_per_mille`,
    /// `outage_every` or `outage_readings`.
    pub fn with_outage(self, when: Schedule, readings: u32) -> Result<Self, Error> {
        let when = when.check("outage_per_mille", "outage_every")?;
        if readings == 0 {
            return Err(Error::invalid(
                "outage_readings",
                0.0,
                "outage_readings >= 1",
            ));
        }
        Ok(FaultInjector {
            outage: (when, readings),
            ..self
        })
    }

    /// The same, moving the time of the readings `when` strikes back by `by` seconds (finite and
    /// positive), for that reading or from it on (`clock`). Errors name
    /// `clock_back_per_mille`, `clock_back_every` or `clock_back`.
    pub fn with_clock_back(self, when: Schedule, by: T, clock: Clock) -> Result<Self, Error> {
        let when = when.check("clock_back_per_mille", "clock_back_every")?;
        let by = limits::STEP.check("clock_back", by)?;
        Ok(FaultInjector {
            clock_back: (when, by, clock),
            ..self
        })
    }

    /// The same, moving the time of the readings `when` strikes ahead by `by` seconds (finite and
    /// positive), for that reading or from it on (`clock`). Errors name
    /// `clock_ahead_per_mille`, `clock_ahead_every` or `clock_ahead`.
    pub fn with_clock_ahead(self, when: Schedule, by: T, clock: Clock) -> Result<Self, Error> {
        let when = when.check("clock_ahead_per_mille", "clock_ahead_every")?;
        let by = limits::STEP.check("clock_ahead", by)?;
        Ok(FaultInjector {
            clock_ahead: (when, by, clock),
            ..self
        })
    }

    /// Readings given to [`Self::apply`] so far.
    pub fn seen(&self) -> u64 {
        self.seen
    }

    /// The next number of the xorshift32 generator.
    fn draw(&mut self) -> u32 {
        let mut x = self.rng;
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        self.rng = x;
        x
    }

    /// The reading `r` as the faulty gauge sends it, with the fault injected (module
    /// documentation).
    pub fn apply(&mut self, r: Reading<T>) -> Injected<T> {
        let index = self.seen;
        self.seen = self.seen.saturating_add(1);
        let [outage, back, ahead, nan, spike] = [(); 5].map(|()| self.draw());
        let mut r = r;
        if self.offset != T::ZERO {
            r.t += self.offset;
        }
        let sent = |reading, fault| Injected {
            reading,
            fault: Some(fault),
        };
        if self.dropping > 0 || self.outage.0.strikes(index, outage) {
            self.dropping = if self.dropping > 0 {
                self.dropping - 1
            } else {
                self.outage.1.saturating_sub(1)
            };
            return sent(
                None,
                Fault::Dropped {
                    left: self.dropping,
                },
            );
        }
        for (jump, draw, sign) in [
            (self.clock_back, back, -T::ONE),
            (self.clock_ahead, ahead, T::ONE),
        ] {
            let (when, by, clock) = jump;
            if when.strikes(index, draw) {
                let by = sign * by;
                r.t += by;
                if clock == Clock::Step {
                    self.offset += by;
                }
                return sent(Some(r), Fault::ClockJump { by, clock });
            }
        }
        let (when, field) = self.not_finite;
        if when.strikes(index, nan) {
            let v = T::from_f64(f64::NAN);
            match field {
                Field::Time => r.t = v,
                Field::Depth => r.depth = v,
                Field::Velocity => r.velocity = Some(v),
            }
            return sent(
                Some(r),
                Fault::NotFinite {
                    param: field.name(),
                },
            );
        }
        let (when, how) = self.spike;
        if when.strikes(index, spike) {
            let (field, value) = match (how, r.velocity) {
                (Spike::DepthTimes(k), _) => (Field::Depth, r.depth * k),
                (Spike::DepthTo(v), _) => (Field::Depth, v),
                (Spike::VelocityTimes(k), Some(u)) => (Field::Velocity, u * k),
                (Spike::VelocityTo(v), _) => (Field::Velocity, v),
                // No velocity to multiply: nothing to spike.
                (Spike::VelocityTimes(_), None) => {
                    return Injected {
                        reading: Some(r),
                        fault: None,
                    };
                }
            };
            if field == Field::Depth {
                r.depth = value;
            } else {
                r.velocity = Some(value);
            }
            let param = field.name();
            return sent(Some(r), Fault::Spike { param, value });
        }
        Injected {
            reading: Some(r),
            fault: None,
        }
    }

    /// The readings of `readings` through this injector, one [`Injected`] per reading
    /// (`filter_map(|i| i.reading)` gives what the gauge sends).
    pub fn inject<I>(self, readings: I) -> Inject<I::IntoIter, T>
    where
        I: IntoIterator<Item = Reading<T>>,
    {
        Inject {
            readings: readings.into_iter(),
            injector: self,
        }
    }
}

/// The iterator of [`FaultInjector::inject`].
#[derive(Debug, Clone)]
pub struct Inject<I, T> {
    readings: I,
    injector: FaultInjector<T>,
}

impl<I, T> Inject<I, T> {
    /// The injector (its state after the readings so far).
    pub fn injector(&self) -> &FaultInjector<T> {
        &self.injector
    }
}

impl<I: Iterator<Item = Reading<T>>, T: Real> Iterator for Inject<I, T> {
    type Item = Injected<T>;

    fn next(&mut self) -> Option<Injected<T>> {
        let r = self.readings.next()?;
        Some(self.injector.apply(r))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        self.readings.size_hint()
    }
}
