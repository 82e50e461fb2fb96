//! Bed friction, eqs. (41), (43): the basal shear per unit density opposes the velocity, with
//! a magnitude set by the law from the basal normal stress per unit density σ = (τ_zz)_b/ρ
//! (g h when hydrostatic, with the nonhydrostatic part of eq. 32 at the bed in a dispersive
//! step) and, for a rate-dependent law, the depth and the velocity. One law per file, one type
//! per law, chosen at compile time (a scene without friction compiles none):
//!
//! | law | file | shear per unit density |
//! |---|---|---|
//! | [`Frictionless`] | here | 0: water without bed resistance (the paper's pseudo-uniform cases) |
//! | [`Coulomb`] | [`coulomb`] | tan φ_bed σ, as a threshold |
//!
//! A law is applied over a whole step Δt after the hyperbolic part (Lie splitting,
//! [`super::step`]), as an update of the momentum that must never reverse it: a mass it can
//! stop within the step stops exactly and stays stopped.
//!
//! A new law is a new file here with a type implementing [`FrictionLaw`], its `mod` and
//! `pub use` below, and its variant in the host's `AnyFriction` (`talus_host::fv::any`) with
//! the scene's material that selects it.

use crate::Real;
use core::fmt::Debug;

pub mod coulomb;

pub use coulomb::Coulomb;

/// Bed resistance.
pub trait FrictionLaw<T: Real>: Copy + Debug + PartialEq + Send + Sync {
    /// `true` if the law never changes the momentum (lets the step skip it; for a concrete
    /// type the answer is a constant and the skipped code is not compiled in).
    fn none(&self) -> bool;
    /// The momentum (m_x, m_y) after the friction of one step `dt` acting on a cell whose basal
    /// normal stress per unit density is `normal` = (τ_zz)_b/ρ (m²/s²).
    fn apply(&self, mx: T, my: T, normal: T, dt: T) -> (T, T);
}

/// No bed friction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Frictionless;

impl<T: Real> FrictionLaw<T> for Frictionless {
    #[inline]
    fn none(&self) -> bool {
        true
    }
    #[inline]
    fn apply(&self, mx: T, my: T, _normal: T, _dt: T) -> (T, T) {
        (mx, my)
    }
}
