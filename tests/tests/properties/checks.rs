//! What the test knows, and the checks of every outcome.

use crate::R;
use proptest::prelude::*;
use talus_kernel::steady::HumpPoint;
use talus_kernel::{Error, NoSolution, Real, limits};

/// What the test decided about the inputs of one call, before making it.
#[derive(Debug, Default)]
pub(crate) struct Known {
    /// Parameters that are certainly invalid: the call must fail naming one of them.
    pub(crate) invalid: Vec<&'static str>,
    /// Parameters that may be reported as invalid (borderline cases the test cannot decide).
    pub(crate) maybe: Vec<&'static str>,
    /// The output storage has the wrong length: the call must fail ([`Error::Storage`] is one
    /// acceptable answer).
    pub(crate) storage: bool,
}

impl Known {
    pub(crate) fn bad(&mut self, name: &'static str) {
        self.invalid.push(name);
    }
    pub(crate) fn bad_if(&mut self, cond: bool, name: &'static str) {
        if cond {
            self.invalid.push(name);
        }
    }
    pub(crate) fn maybe(&mut self, name: &'static str) {
        self.maybe.push(name);
    }
    pub(crate) fn any(&self) -> bool {
        !self.invalid.is_empty() || self.storage
    }
}

/// `v` is finite and inside the range from `lo` to `hi`, each end inclusive or not.
pub(crate) fn inside(v: f64, lo: f64, lo_inc: bool, hi: f64, hi_inc: bool) -> bool {
    v.is_finite()
        && (if lo_inc { v >= lo } else { v > lo })
        && (if hi_inc { v <= hi } else { v < hi })
}

/// `xs` is a valid output grid for an integration from `x0` (the documentation of
/// [`integrate`]): finite, inside [x0, x_end] with x_end its last entry, ordered in the direction
/// of integration.
pub(crate) fn grid_ok(x0: f64, xs: &[f64]) -> bool {
    let Some(&x_end) = xs.last() else {
        return true;
    };
    if !x_end.is_finite() {
        return false;
    }
    let forward = x_end >= x0;
    let mut prev = x0;
    for &x in xs {
        let ordered = if forward {
            x >= prev && x <= x_end
        } else {
            x <= prev && x >= x_end
        };
        if !x.is_finite() || !ordered {
            return false;
        }
        prev = x;
    }
    true
}

/// Every error is well formed: a named parameter with its valid range, storage that differs, or a
/// reason for no solution whose numbers are finite; and it displays without panicking.
pub(crate) fn check_error(e: &Error) -> R {
    match *e {
        Error::InvalidParameter { name, valid, .. } => {
            prop_assert!(!name.is_empty(), "empty name in {:?}", e);
            prop_assert!(!valid.is_empty(), "empty valid range in {:?}", e);
            let text = format!("{e}");
            prop_assert!(text.contains(name), "{text:?} does not name {name}");
        }
        Error::Storage {
            what,
            needed,
            provided,
        } => {
            prop_assert!(!what.is_empty());
            prop_assert_ne!(
                needed,
                provided,
                "storage error with matching sizes: {:?}",
                e
            );
        }
        Error::NoSolution(n) => {
            let numbers: Vec<f64> = match n {
                NoSolution::NoSolitaryWave { froude, k } => vec![froude, k],
                NoSolution::ProfileEnds {
                    at, depth, target, ..
                } => vec![at, depth, target],
                NoSolution::NoTranscriticalFlow {
                    lowest, highest, ..
                } => vec![lowest, highest],
                NoSolution::NoHydrostaticDepth { at } => vec![at],
                NoSolution::NonFinite { time } => vec![time],
            };
            prop_assert!(
                numbers.iter().all(|v| v.is_finite()),
                "non-finite number in {:?}",
                e
            );
        }
    }
    let text = e.to_string();
    prop_assert!(!text.is_empty());
    Ok(())
}

/// Checks the outcome of a call against what the test knows: invalid inputs fail naming one of
/// the bad parameters (or with a storage error for a wrong length); valid inputs succeed or have
/// no solution, never an input error.
pub(crate) fn judge<X: std::fmt::Debug>(r: &Result<X, Error>, known: &Known) -> R {
    match r {
        Err(e) => {
            check_error(e)?;
            match e {
                Error::InvalidParameter { name, .. } => prop_assert!(
                    known.invalid.contains(name) || known.maybe.contains(name),
                    "error names {name:?}, but the test knows {known:?}: {e:?}"
                ),
                Error::Storage { .. } => {
                    prop_assert!(known.storage, "storage error, test knows {known:?}: {e:?}")
                }
                Error::NoSolution(_) => prop_assert!(
                    !known.any(),
                    "invalid inputs {known:?} reported as no solution: {e:?}"
                ),
            }
        }
        Ok(v) => prop_assert!(!known.any(), "invalid inputs {known:?} gave Ok({v:?})"),
    }
    Ok(())
}

pub(crate) fn finite<T: Real>(vals: &[T]) -> bool {
    vals.iter().all(|v| v.is_finite())
}

pub(crate) fn point_finite<T: Real>(p: &HumpPoint<T>) -> bool {
    finite(&[p.x, p.zb, p.h, p.hx, p.hxx, p.eta, p.pb, p.m])
}

pub(crate) fn k_invalid<T: Real>(k: T) -> bool {
    !limits::K.contains(k)
}

pub(crate) fn alpha_invalid<T: Real>(a: T) -> bool {
    !limits::ALPHA.contains(a)
}

/// Relative error `|a/b − 1|` with `b` ≠ 0.
pub(crate) fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}
