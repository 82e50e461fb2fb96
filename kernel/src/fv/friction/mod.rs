//! Bed friction, eqs. (41), (43): the basal shear per unit density opposes the velocity, with
//! a magnitude set by the law from what it is given at the cell ([`Basal`]): the depth h, the
//! basal normal stress per unit density σ = (τ_zz)_b/ρ (g h when hydrostatic, with the
//! nonhydrostatic part of eq. 32 at the bed in a dispersive step) and gravity, and from the
//! momentum itself. One law per file, one type per law, chosen at compile time (a scene
//! without friction compiles none):
//!
//! | law | file | shear per unit density |
//! |---|---|---|
//! | [`Frictionless`] | here | 0: water without bed resistance (the paper's pseudo-uniform cases) |
//! | [`Coulomb`] | [`coulomb`] | μ σ, μ = tan φ_bed |
//! | [`Voellmy`] | [`voellmy`] | μ σ + τ_y/ρ + g \|u\|²/ξ (τ_y = 0: plain Voellmy) |
//! | [`MuI`] | [`mu_i`] | μ(h, Fr) σ, Pouliquen & Forterre's depth-averaged μ(I) |
//!
//! # Discretisation
//!
//! A law is applied over a whole step Δt after the hyperbolic part (Lie splitting,
//! [`super::step`]), with the depth of the cell fixed, as an update of the momentum
//! m = (h u, h v) along its own direction that must never reverse it:
//!
//! * the rate-independent part (μ σ, a yield stress) is a threshold: the impulse μ σ Δt is
//!   subtracted from |m|, and a mass it can stop within the step stops exactly and stays
//!   stopped (Mangeney-Castelnau et al. 2003);
//! * the rate-dependent part (Voellmy's drag, μ(I)'s rise with the Froude number) is backward
//!   Euler in |m|: the new |m| solves |m'| + Δt S(|m'|) = |m*|, which has one root in
//!   [0, |m*|] for a shear S increasing in the speed, found in closed form (a quadratic).
//!   Unconditionally stable for any Δt and any depth, monotone, never reversing.
//!
//! The splitting and the backward Euler step are first order in Δt; a steady uniform flow
//! (driving force = shear) is a fixed point of the update, so terminal speeds on a plane are
//! exact at any Δt (the tests check both).
//!
//! A new law is a new file here with a type implementing [`FrictionLaw`], its `mod` and
//! `pub use` below, and its variant in the host's `AnyFriction` (`talus_host::fv::any`) with
//! the scene's material that selects it.

use crate::Real;
use core::fmt::Debug;

pub mod coulomb;
pub mod mu_i;
pub mod voellmy;

pub use coulomb::Coulomb;
pub use mu_i::MuI;
pub use voellmy::Voellmy;

/// What a friction law is given at a cell besides its momentum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basal<T> {
    /// The depth h (m), vertical as the model's.
    pub h: T,
    /// The basal normal stress per unit density σ = (τ_zz)_b/ρ (m²/s²), ≥ 0.
    pub normal: T,
    /// Gravity g (m/s²).
    pub g: T,
}

/// Bed resistance.
pub trait FrictionLaw<T: Real>: Copy + Debug + PartialEq + Send + Sync {
    /// `true` if the law never changes the momentum (lets the step skip it; for a concrete
    /// type the answer is a constant and the skipped code is not compiled in).
    fn none(&self) -> bool;
    /// The momentum (m_x, m_y) (m²/s) after the friction of one step `dt` (s) acting on a
    /// cell with `bed` (module documentation: it never reverses the momentum).
    fn apply(&self, mx: T, my: T, bed: &Basal<T>, dt: T) -> (T, T);
    /// The entrainment growth rate E_s (1/m) of [`super::entrain`]; 0 (every law's own): the
    /// law entrains nothing, and for a concrete law the step's erosion pass is not compiled in.
    #[inline]
    fn growth(&self) -> T {
        T::ZERO
    }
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
    fn apply(&self, mx: T, my: T, _bed: &Basal<T>, _dt: T) -> (T, T) {
        (mx, my)
    }
}

/// (m_x, m_y) scaled to the magnitude `to(|m|)`, or stopped where that is not positive: the
/// one place a law's new |m| becomes a momentum, along the old direction.
#[inline]
pub(crate) fn rescale<T: Real>(mx: T, my: T, to: impl FnOnce(T) -> T) -> (T, T) {
    let mag = (mx * mx + my * my).sqrt();
    let new = to(mag);
    if !(new > T::ZERO) {
        (T::ZERO, T::ZERO)
    } else {
        let scale = new / mag;
        (mx * scale, my * scale)
    }
}

/// The root x ≥ 0 of x² + b x − q = 0 for q ≥ 0, in the form without cancellation.
#[inline]
pub(crate) fn positive_root<T: Real>(b: T, q: T) -> T {
    let two = T::from_u32(2);
    let d = (b * b + T::from_u32(4) * q).sqrt();
    if b > T::ZERO {
        two * q / (b + d)
    } else {
        (d - b) / two
    }
}

#[cfg(test)]
mod tests;
