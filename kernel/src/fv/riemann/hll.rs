//! HLL: Harten, Lax & van Leer (1983), with Toro's wave-speed estimates.
//!
//! Two waves, S_L and S_R, bound the Riemann fan; between them one averaged state. The flux is
//!
//! ```text
//! F = F_L                                              if 0 ≤ S_L
//! F = (S_R F_L − S_L F_R + S_L S_R (U_R − U_L)) / (S_R − S_L)   if S_L < 0 < S_R
//! F = F_R                                              if S_R ≤ 0
//! ```
//!
//! Positive and entropy-satisfying; it smears shear waves (the tangential velocity), which HLLC
//! resolves.

use super::{Riemann, Side, hll_flux, wave_speeds};
use crate::Real;

/// The HLL solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Hll;

impl<T: Real> Riemann<T> for Hll {
    fn name(&self) -> &'static str {
        "hll"
    }

    #[inline(always)]
    fn flux_given(&self, l: &Side<T>, r: &Side<T>, g: T, c: [T; 2]) -> ([T; 3], T) {
        let [cl, cr] = c;
        let Some((sl, sr)) = wave_speeds(l, r, cl, cr) else {
            return ([T::ZERO; 3], T::ZERO);
        };
        let (fl, ul) = l.flux_and_state(g);
        let (fr, ur) = r.flux_and_state(g);
        (hll_flux(&fl, &ul, &fr, &ur, sl, sr), sl.abs().max(sr.abs()))
    }
}
