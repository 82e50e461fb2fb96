//! The paper's steady 1-D problems (sections 4.4 and 5, Appendix D), each generic over the
//! scalar, with K and α as parameters:
//!
//! * [`SolitaryWave`]: translation waves, eq. (66) (closed forms in [`crate::exact`]);
//! * [`Overfall`]: the free overfall with critical approach, eq. (70);
//! * [`HumpProblem`]: steady flow over a hump, eqs. (74)-(75) and (D1)-(D7), by shooting, and the
//!   Saint-Venant solution of the same flow.
//!
//! Each is a validated type: construction checks the parameters and returns an [`Error`] naming
//! the bad one; the solvers then take any [`Method`] of [`crate::ode`] and write into storage the
//! caller provides.
//!
//! [`Error`]: crate::Error
//! [`Method`]: crate::ode::Method

mod hump;
mod translation;

pub use hump::{
    HumpPoint, HumpProblem, HumpSolution, MAX_SHOTS, SaintVenantSolution, Shooting, Shot,
    ShotOutcome,
};
pub use translation::{Overfall, ProfileStats, SolitaryWave, TranslationEvent};
