//! Entrainment of an erodible bed (basal erosion), as the volume-growth law of DAN3D (Hungr &
//! McDougall 2009) and r.avaflow's one-phase model: a moving cell picks up bed material at
//!
//! ```text
//! dh/dt = E_s h |u| = E_s |m|,   m = (h u, h v),
//! ```
//!
//! E_s (1/m) the growth rate per metre of travel, capped by what the cell has left to erode. The
//! entrained material arrives at rest: it adds mass, not momentum, so the flow's speed drops as
//! it grows. The erodible depth is a per-cell layer of the storage ([`ErodibleStore`]; the
//! kernel's [`super::Grid`] carries one only with [`Erodible`], so a scene without entrainment
//! has neither the array nor the pass).
//!
//! # Discretisation
//!
//! A law that entrains is a friction law wrapped in [`Entraining`]. After the step's friction
//! (Lie splitting), with the momentum fixed, dh/dt = E_s |m| is constant, so the update
//! Δh = min(e, Δt E_s |m|), e ← e − Δh is the exact solution of that sub-step; the splitting is
//! first order. h + e is conserved by each update (to round-off), so the volume balance
//! initial + entrained − outflow = final holds to round-off.
//!
//! # Exact solution
//!
//! A uniform layer h0 deep from rest on a plane of slope tan θ with Coulomb friction μ over an
//! unlimited erodible bed: u = u∞ tanh(a t/u∞), h = h0 cosh(a t/u∞), a = g (tan θ − μ),
//! u∞² = a/E_s ([`crate::exact::entrainment_state`]).

use super::cell::Cell;
use super::friction::{Basal, FrictionLaw};
use crate::{Error, Real, limits};

/// A friction law `F` whose cells also entrain the bed at the growth rate E_s (1/m; 0: none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entraining<F, T> {
    law: F,
    e_s: T,
}

impl<T: Real, F: FrictionLaw<T>> Entraining<F, T> {
    /// `law` with the growth rate `e_s` (1/m, in [`limits::ENTRAINMENT_RATE`]).
    pub fn new(law: F, e_s: T) -> Result<Self, Error> {
        Ok(Entraining {
            law,
            e_s: limits::ENTRAINMENT_RATE.check("entrainment rate", e_s)?,
        })
    }

    /// `law` without entrainment (E_s = 0): the host's run-time choice when a scene has none.
    pub fn off(law: F) -> Self {
        Entraining { law, e_s: T::ZERO }
    }

    /// The friction law.
    pub fn law(&self) -> &F {
        &self.law
    }
}

impl<T: Real, F: FrictionLaw<T>> FrictionLaw<T> for Entraining<F, T> {
    #[inline]
    fn none(&self) -> bool {
        self.law.none()
    }
    #[inline]
    fn apply(&self, mx: T, my: T, bed: &Basal<T>, dt: T) -> (T, T) {
        self.law.apply(mx, my, bed, dt)
    }
    #[inline]
    fn growth(&self) -> T {
        self.e_s
    }
}

/// One cell's entrainment over `dt` (s) at the growth rate `e_s` (1/m): the cell and its
/// erodible depth `e` (m) after it. Dry cells (h ≤ `h_dry`) entrain nothing.
#[inline]
pub(crate) fn erode<T: Real>(c: &Cell<T>, e: T, e_s: T, dt: T, h_dry: T) -> (Cell<T>, T) {
    if !(c.h > h_dry) || !(e > T::ZERO) {
        return (*c, e);
    }
    let m = (c.hu * c.hu + c.hv * c.hv).sqrt();
    let dh = (dt * e_s * m).min(e);
    (Cell { h: c.h + dh, ..*c }, e - dh)
}

/// A storage's erodible layer: per-cell erodible depths (m), or none.
pub trait ErodibleStore<T: Real> {
    /// The zeroed layer, as a constant (a firmware grid is made at compile time).
    const BLANK: Self;
    /// The depths, `nx * ny` of them, or empty: no layer.
    fn depths(&self) -> &[T];
    /// The same, to write.
    fn depths_mut(&mut self) -> &mut [T];
}

impl<T: Real> ErodibleStore<T> for () {
    const BLANK: Self = ();
    fn depths(&self) -> &[T] {
        &[]
    }
    fn depths_mut(&mut self) -> &mut [T] {
        &mut []
    }
}

/// The erodible layer of an NX × NY kernel grid: `0[j][i]` is the erodible depth of cell (i, j).
#[derive(Debug, Clone, PartialEq)]
pub struct Erodible<T, const NX: usize, const NY: usize>(pub [[T; NX]; NY]);

impl<T: Real, const NX: usize, const NY: usize> ErodibleStore<T> for Erodible<T, NX, NY> {
    const BLANK: Self = Erodible([[T::ZERO; NX]; NY]);
    fn depths(&self) -> &[T] {
        self.0.as_flattened()
    }
    fn depths_mut(&mut self) -> &mut [T] {
        self.0.as_flattened_mut()
    }
}
