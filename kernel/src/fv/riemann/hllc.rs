//! HLLC: HLL with the middle (contact/shear) wave restored (Toro, Spruce & Speares 1994; for the
//! shallow-water equations Toro 2001, sec. 10.4).
//!
//! The depth and the normal momentum are the HLL fluxes. The middle wave moves at
//!
//! ```text
//! S* = (S_L h_R (u_R − S_R) − S_R h_L (u_L − S_L)) / (h_R (u_R − S_R) − h_L (u_L − S_L))
//! ```
//!
//! and carries the tangential velocity, which is upwinded across it: the flux of h v is the HLL
//! mass flux times v_L if S* ≥ 0, times v_R otherwise. A shear layer (a flow along a channel wall,
//! a lateral front) stays sharp.

use super::{Riemann, Side, hll_flux, wave_speeds};
use crate::Real;

/// The HLLC solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Hllc;

impl<T: Real> Riemann<T> for Hllc {
    fn name(&self) -> &'static str {
        "hllc"
    }

    #[inline(always)]
    fn flux_given(&self, l: &Side<T>, r: &Side<T>, g: T, c: [T; 2]) -> ([T; 3], T) {
        let [cl, cr] = c;
        let Some((sl, sr)) = wave_speeds(l, r, cl, cr) else {
            return ([T::ZERO; 3], T::ZERO);
        };
        let (fl, ul) = l.flux_and_state(g);
        let (fr, ur) = r.flux_and_state(g);
        let speed = sl.abs().max(sr.abs());
        if sl >= T::ZERO {
            return (fl, speed);
        }
        if sr <= T::ZERO {
            return (fr, speed);
        }
        let [fh, fq, _] = hll_flux(&fl, &ul, &fr, &ur, sl, sr);
        let den = r.h * (r.u - sr) - l.h * (l.u - sl);
        let s_star = if den == T::ZERO {
            T::ZERO
        } else {
            (sl * r.h * (r.u - sr) - sr * l.h * (l.u - sl)) / den
        };
        let v = if s_star >= T::ZERO { l.v } else { r.v };
        ([fh, fq, fh * v], speed)
    }
}
