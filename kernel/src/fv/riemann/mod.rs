//! Approximate Riemann solvers for the depth-averaged equations along one direction.
//!
//! One solver per file, one calling convention for all (as in Clawpack): a solver takes the two
//! states on either side of a face in the face's frame — depth h, normal velocity u, tangential
//! velocity v and the earth pressure coefficient K of the cell each state comes from — and returns
//! the numerical flux of (h, hu, hv) through the face and the largest wave speed, which sets the
//! time step.
//!
//! The physical flux is eq. (26) with the hydrostatic granular closure (39)-(43):
//!
//! ```text
//! F(U) = ( h u,  h u² + K g h²/2,  h u v )
//! ```
//!
//! and the gravity waves travel at u ± c with c² = K g h. The wave-speed estimates are Toro's
//! (Toro 2001, *Shock-capturing methods for free-surface shallow flows*, ch. 10), with the exact
//! front speeds u ± 2c of a state next to a dry bed, so that a front advances over a dry bed at its
//! physical speed.

mod hll;
mod hllc;

pub use hll::Hll;
pub use hllc::Hllc;

use crate::Real;
use core::fmt::Debug;

/// One side of a face, in the face's frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Side<T> {
    /// Depth (m), ≥ 0.
    pub h: T,
    /// Velocity normal to the face (m/s).
    pub u: T,
    /// Velocity along the face (m/s).
    pub v: T,
    /// Earth pressure coefficient K of the cell the state comes from.
    pub k: T,
}

impl<T: Real> Side<T> {
    /// The physical flux F(U) of eq. (26) with the pressure K g h²/2, and the state U.
    #[inline]
    pub fn flux_and_state(&self, g: T) -> ([T; 3], [T; 3]) {
        let q = self.h * self.u;
        let p = self.k * g * self.h * self.h / T::from_u32(2);
        (
            [q, q * self.u + p, q * self.v],
            [self.h, q, self.h * self.v],
        )
    }

    /// Gravity-wave celerity c = (K g h)^½.
    #[inline]
    pub fn celerity(&self, g: T) -> T {
        (self.k * g * self.h).sqrt()
    }
}

/// The flux through one face, as seen by the cells on its two sides, in the face's line frame
/// (mass, normal momentum, tangential momentum), with the largest wave speed there: the Riemann
/// solver's flux with each side's share of the bed force of the hydrostatic reconstruction
/// (`super::ops`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FaceFlux<T> {
    /// Flux leaving the cell on the low-index side.
    pub left: [T; 3],
    /// Flux entering the cell on the high-index side.
    pub right: [T; 3],
    /// Largest |wave speed| (m/s).
    pub speed: T,
}

impl<T: Real> FaceFlux<T> {
    /// No flux.
    pub const ZERO: Self = FaceFlux {
        left: [T::ZERO; 3],
        right: [T::ZERO; 3],
        speed: T::ZERO,
    };
}

/// A face of the step's rates pass: its flux, and the depth and surface (h, η) (m) that each side
/// reconstructs there, from which the cell on that side takes its bed source
/// (`super::ops`). Made once per face and stage (`super::ops`); the step keeps
/// the south faces of a row in the storage's face row ([`crate::fv::Arrays::faces`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Face<T> {
    /// The flux.
    pub flux: FaceFlux<T>,
    /// (h, η) of the low-index side at the face (m).
    pub left: [T; 2],
    /// (h, η) of the high-index side at the face (m).
    pub right: [T; 2],
}

impl<T: Real> Face<T> {
    /// No flux, no depth.
    pub const ZERO: Self = Face {
        flux: FaceFlux::ZERO,
        left: [T::ZERO; 2],
        right: [T::ZERO; 2],
    };
}

/// An approximate Riemann solver.
pub trait Riemann<T: Real>: Copy + Debug + PartialEq + Send + Sync {
    /// Name for reports.
    fn name(&self) -> &'static str;
    /// The numerical flux through the face between `l` and `r`, and the largest |wave speed|.
    #[inline(always)]
    fn flux(&self, l: &Side<T>, r: &Side<T>, g: T) -> ([T; 3], T) {
        self.flux_given(l, r, g, [l.celerity(g), r.celerity(g)])
    }
    /// [`Self::flux`] with the two sides' celerities `c` given, each the one
    /// [`Side::celerity`] makes of its side (a first-order face reuses its cells', made once
    /// per cell: `super::ops`).
    fn flux_given(&self, l: &Side<T>, r: &Side<T>, g: T, c: [T; 2]) -> ([T; 3], T);
}

/// Toro's wave-speed estimates (S_L, S_R) for the states `l`, `r` with celerities `cl`, `cr`;
/// `None` if both sides are dry.
#[inline]
pub(crate) fn wave_speeds<T: Real>(l: &Side<T>, r: &Side<T>, cl: T, cr: T) -> Option<(T, T)> {
    let two = T::from_u32(2);
    let dry_l = !(l.h > T::ZERO);
    let dry_r = !(r.h > T::ZERO);
    match (dry_l, dry_r) {
        (true, true) => None,
        // A state next to a dry bed: the front moves at u ± 2c.
        (true, false) => Some((r.u - two * cr, r.u + cr)),
        (false, true) => Some((l.u - cl, l.u + two * cl)),
        (false, false) => {
            // Two-rarefaction estimate of the star region.
            let u_star = (l.u + r.u) / two + cl - cr;
            let c_star = ((cl + cr) / two + (l.u - r.u) / T::from_u32(4)).max(T::ZERO);
            Some((
                (l.u - cl).min(u_star - c_star),
                (r.u + cr).max(u_star + c_star),
            ))
        }
    }
}

/// The HLL flux for the speeds `sl` < `sr` (Harten, Lax & van Leer 1983).
#[inline]
pub(crate) fn hll_flux<T: Real>(
    fl: &[T; 3],
    ul: &[T; 3],
    fr: &[T; 3],
    ur: &[T; 3],
    sl: T,
    sr: T,
) -> [T; 3] {
    if sl >= T::ZERO {
        return *fl;
    }
    if sr <= T::ZERO {
        return *fr;
    }
    let inv = T::ONE / (sr - sl);
    let f = |a: T, b: T, ua: T, ub: T| (sr * a - sl * b + sl * sr * (ub - ua)) * inv;
    // Written out: at the firmware's opt-level s a loop over the components stays a loop, with
    // the fluxes and states spilled to the stack for it (the M4F's first-order water scene
    // 1,276 instructions per cell update against 1,146 written out, `scripts/measure-firmware`).
    let ([a0, a1, a2], [b0, b1, b2]) = (*fl, *fr);
    let ([u0, u1, u2], [v0, v1, v2]) = (*ul, *ur);
    [f(a0, b0, u0, v0), f(a1, b1, u1, v1), f(a2, b2, u2, v2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side(h: f64, u: f64, v: f64) -> Side<f64> {
        Side { h, u, v, k: 1.0 }
    }

    fn consistent<R: Riemann<f64>>(r: R) {
        // F(U, U) = F(U): a uniform state has its physical flux.
        let s = side(0.7, 0.3, -0.2);
        let (f, speed) = r.flux(&s, &s, 9.81);
        let (exact, _) = s.flux_and_state(9.81);
        for k in 0..3 {
            assert!(
                (f[k] - exact[k]).abs() < 1e-14,
                "{}: {f:?} vs {exact:?}",
                r.name()
            );
        }
        assert!((speed - (0.3 + (9.81f64 * 0.7).sqrt())).abs() < 1e-12);
        // Both dry: nothing flows.
        let dry = side(0.0, 0.0, 0.0);
        assert_eq!(r.flux(&dry, &dry, 9.81), ([0.0; 3], 0.0));
        // Mirror symmetry: the flux of the mirrored problem is the mirrored flux.
        let (a, b) = (side(1.0, 0.5, 0.1), side(0.4, -0.2, 0.3));
        let (fab, _) = r.flux(&a, &b, 9.81);
        let (fba, _) = r.flux(&side(0.4, 0.2, 0.3), &side(1.0, -0.5, 0.1), 9.81);
        assert!((fab[0] + fba[0]).abs() < 1e-14 && (fab[1] - fba[1]).abs() < 1e-14);
        // A dam break onto a dry bed: mass flows to the dry side at a positive rate.
        let (f, s) = r.flux(&side(1.0, 0.0, 0.0), &dry, 9.81);
        assert!(f[0] > 0.0 && s >= 2.0 * 9.81f64.sqrt() - 1e-12);
    }

    #[test]
    fn solvers_are_consistent_symmetric_and_handle_dry_beds() {
        consistent(Hll);
        consistent(Hllc);
    }

    #[test]
    fn hllc_resolves_a_shear_wave_that_hll_smears() {
        // Equal depths and normal velocity, different tangential velocity: a pure contact. HLLC
        // upwinds v exactly (flux h u v_left for u > 0); HLL averages it.
        let (a, b) = (side(1.0, 0.5, 1.0), side(1.0, 0.5, -1.0));
        let (fc, _) = Hllc.flux(&a, &b, 9.81);
        let (fh, _) = Hll.flux(&a, &b, 9.81);
        assert!((fc[2] - 0.5).abs() < 1e-14);
        assert!((fh[2] - 0.5).abs() > 0.1);
    }
}
