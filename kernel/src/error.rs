//! Errors are values: one type that says what was wrong and with which value.
//!
//! Two families matter to a caller, and the command line maps them to its exit codes:
//!
//! * [`Error::InvalidParameter`] (exit status 2): an input outside its valid range. The error
//!   names the parameter as the command line spells it, the offending value, and the range.
//! * [`Error::NoSolution`] (exit status 3): valid inputs for which the problem has no solution,
//!   for example no solitary wave for F0² ≤ K, or an overfall profile whose depth vanishes before
//!   the brink. [`NoSolution`] says why and where.
//!
//! [`Error::Storage`] reports caller-provided storage of the wrong size.
//!
//! Values are carried as `f64` whatever the kernel's scalar is, so that an error can be reported
//! on the host without knowing the scalar type.

use core::fmt;

/// Everything that can go wrong in the kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Error {
    /// An input outside its valid range.
    InvalidParameter {
        /// Name of the parameter, as the command line spells it (`froude`, `phi_bed`, ...).
        name: &'static str,
        /// The value that was given (NaN stays NaN).
        value: f64,
        /// The valid range, in words and symbols.
        valid: &'static str,
    },
    /// The inputs are valid but the problem has no solution.
    NoSolution(NoSolution),
    /// Caller-provided storage does not have the size the call needs.
    Storage {
        /// What the storage is for.
        what: &'static str,
        /// Length needed.
        needed: usize,
        /// Length provided.
        provided: usize,
    },
}

/// Why a problem with valid inputs has no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoSolution {
    /// Eq. (66) has a solitary wave only for F0 > 1 and F0² > K.
    NoSolitaryWave {
        /// Undisturbed Froude number F0.
        froude: f64,
        /// Earth pressure coefficient K.
        k: f64,
    },
    /// A profile stopped before the end of its interval: the depth vanished, left the range in
    /// which the ODE is real, or the integration became singular.
    ProfileEnds {
        /// Where the profile ends (the problem's own coordinate).
        at: f64,
        /// The dimensionless or dimensional depth there.
        depth: f64,
        /// Where the profile was asked to go.
        target: f64,
        /// What stopped it.
        reason: EndReason,
    },
    /// Shooting found no transcritical (subcritical to supercritical) solution.
    NoTranscriticalFlow {
        /// Shots taken before giving up.
        shots: u32,
        /// Lowest upstream depth tried (m).
        lowest: f64,
        /// Highest upstream depth tried (m).
        highest: f64,
    },
    /// The energy available upstream is less than the critical energy at the crest, or a depth
    /// could not be found for the hydrostatic (Saint-Venant) energy equation.
    NoHydrostaticDepth {
        /// Position (m).
        at: f64,
    },
    /// An unsteady step produced a non-finite state (the step was undone).
    NonFinite {
        /// Time at the start of the step (s).
        time: f64,
    },
}

/// What ended a profile early.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndReason {
    /// The depth fell to the lower bound (zero for the dimensionless profiles).
    DepthVanished,
    /// The depth left the range where the equation has a real slope (1 − K y < 0 in eq. 70).
    NoRealSlope,
    /// The right-hand side became singular or non-finite.
    Singular,
    /// The adaptive step size fell below the resolution of the scalar.
    StepSizeUnderflow,
    /// The step budget ran out.
    StepLimit,
}

/// A number for messages: the shortest decimal that reads back as the value, in the precision it
/// was computed in (a value exactly representable in f32 is printed as the f32, so 1e-9 given to an
/// f32 run reads 1e-9, not 9.99999971718e-10), with an exponent when it is very small or large.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let a = if v < 0.0 { -v } else { v };
        let exponent = a != 0.0 && !(1e-4..1e9).contains(&a);
        let as_f32 = v as f32;
        if v.is_finite() && as_f32 as f64 == v {
            if exponent {
                write!(f, "{as_f32:e}")
            } else {
                write!(f, "{as_f32}")
            }
        } else if exponent && v.is_finite() {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidParameter { name, value, valid } => {
                write!(f, "invalid {name}: {} (valid: {valid})", Number(*value))
            }
            Error::NoSolution(n) => write!(f, "no solution: {n}"),
            Error::Storage {
                what,
                needed,
                provided,
            } => write!(f, "storage for {what}: needs {needed}, got {provided}"),
        }
    }
}

impl fmt::Display for NoSolution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NoSolution::NoSolitaryWave { froude, k } => write!(
                f,
                "eq. (66) has no solitary wave for F0 = {}, K = {}: it needs F0 > 1 and F0^2 > K",
                Number(*froude),
                Number(*k)
            ),
            NoSolution::ProfileEnds {
                at,
                depth,
                target,
                reason,
            } => write!(
                f,
                "the profile ends at {at:.6} (depth {depth:.3e}) before reaching {}: {reason}",
                Number(*target)
            ),
            NoSolution::NoTranscriticalFlow {
                shots,
                lowest,
                highest,
            } => write!(
                f,
                "no transcritical flow found after {shots} shots with upstream depths in [{}, {}] m",
                Number(*lowest),
                Number(*highest)
            ),
            NoSolution::NonFinite { time } => write!(
                f,
                "the step from t = {} s produced a non-finite state and was undone",
                Number(*time)
            ),
            NoSolution::NoHydrostaticDepth { at } => write!(
                f,
                "the hydrostatic energy equation has no depth at x = {} m (upstream energy below the critical energy)",
                Number(*at)
            ),
        }
    }
}

impl fmt::Display for EndReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EndReason::DepthVanished => "the depth vanished",
            EndReason::NoRealSlope => {
                "the depth left the range where the slope is real (1 - K y < 0)"
            }
            EndReason::Singular => "the equations became singular",
            EndReason::StepSizeUnderflow => "the step size fell below the scalar's resolution",
            EndReason::StepLimit => "the step budget ran out",
        })
    }
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub const fn invalid(name: &'static str, value: f64, valid: &'static str) -> Self {
        Error::InvalidParameter { name, value, valid }
    }

    /// `true` for errors in the inputs (exit status 2 on the command line); `false` for a
    /// problem without a solution (exit status 3).
    pub const fn is_input_error(&self) -> bool {
        !matches!(self, Error::NoSolution(_))
    }
}

impl From<NoSolution> for Error {
    fn from(n: NoSolution) -> Self {
        Error::NoSolution(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    extern crate std;
    use std::format;

    #[test]
    fn numbers_read_as_given() {
        assert_eq!(format!("{}", Number(0.5)), "0.5");
        assert_eq!(format!("{}", Number(1e-9_f32 as f64)), "1e-9");
        assert_eq!(format!("{}", Number(0.1)), "0.1");
        assert_eq!(format!("{}", Number(1e-300)), "1e-300");
        assert_eq!(format!("{}", Number(-3.5)), "-3.5");
        assert_eq!(format!("{}", Number(f64::NAN)), "NaN");
        let e = Error::invalid("rtol", 1e-9_f32 as f64, "r");
        assert_eq!(format!("{e}"), "invalid rtol: 1e-9 (valid: r)");
    }
}
