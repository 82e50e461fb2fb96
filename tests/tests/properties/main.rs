//! Property tests over random inputs to the kernel's public functions: every invalid input is an
//! error value, nothing panics, and every `Ok` result holds only finite numbers.
//!
//! The inputs come from strategies that mix ordinary values, the ends of each documented valid
//! range and their floating-point neighbours, zeros of both signs, subnormals, huge values, NaN and
//! infinities. Wherever the validity of an input can be decided from the documented ranges alone,
//! the test decides it first, independently of the code, and then asserts the outcome: an
//! [`Error::InvalidParameter`] naming one of the bad parameters (or [`Error::Storage`] for storage
//! of the wrong length) for invalid inputs, and `Ok` or a [`NoSolution`] for valid ones. A panic
//! fails the property as well: proptest catches it and shrinks the input to a minimal one.
//!
//! One module per part of the kernel; [`strategies`] and [`checks`] are shared by all of them.
//!
//! Failures are not persisted (the suite writes no files); a failing case is printed with its
//! minimal input. `cargo test --release -p talus-tests --test properties`.
//!
//! [`Error::InvalidParameter`]: talus_kernel::Error::InvalidParameter
//! [`Error::Storage`]: talus_kernel::Error::Storage
//! [`NoSolution`]: talus_kernel::NoSolution

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml
// allows unwrap in tests; the lint does not see helper functions of an integration test).
#![allow(clippy::unwrap_used)]

mod checks;
mod strategies;

mod active;
mod bed;
mod flow;
mod fv;
mod fv_parts;
mod hump;
mod inputs;
mod limits;
mod material;
mod ode;
mod overfall;
mod regressions;
mod scalar;
mod settings;
mod solitary;
mod station;

use proptest::prelude::ProptestConfig;
use proptest::test_runner::TestCaseError;

/// What a property's case returns: `Err` is a failing case.
type R = Result<(), TestCaseError>;

/// `cases` random cases, nothing persisted to disk. The seed is fixed so that every run (CI
/// included) tests the same cases; set `PROPTEST_RNG_SEED` to another number, or to `random`, to
/// explore further.
fn config(cases: u32) -> ProptestConfig {
    let base = ProptestConfig::with_cases(cases);
    let rng_seed = match std::env::var_os("PROPTEST_RNG_SEED") {
        Some(_) => base.rng_seed,
        None => proptest::test_runner::RngSeed::Fixed(2015),
    };
    ProptestConfig {
        failure_persistence: None,
        rng_seed,
        ..base
    }
}
