//! The depth-averaged μ(I) law of Pouliquen (1999) and Pouliquen & Forterre (2002) for dense
//! granular flows: the basal shear per unit density is μ(h, Fr) σ with Fr = |u| / √(g h) and
//!
//! ```text
//! dynamic (Fr ≥ β):  μ(h, Fr) = μ1 + (μ2 − μ1) / (1 + β h / (L Fr))
//! static  (Fr < β):  μ(h, Fr) = μ_stop(h) = μ1 + (μ2 − μ1) / (1 + h / L)
//! ```
//!
//! μ1 = tan δ1 and μ2 = tan δ2 the friction coefficients of the h_stop curve's two
//! asymptotes, L (m) its depth scale, β (–) the slope of the flow rule. The dynamic branch
//! meets the static one at Fr = β (where β h/(L Fr) = h/L); below it the friction is that of
//! the layer's stopping depth, so a layer thinner than h_stop(θ) on a slope tan θ stops and
//! stays stopped. (Pouliquen & Forterre's extrapolation between the start and stop curves is
//! left out: the static branch is μ_stop, without the hysteresis of starting.)
//!
//! # Discretisation
//!
//! Backward Euler in |m| (module [`super`]): the new |m| = x solves x + Δt σ μ(h, x) = |m*| with
//! μ increasing in x. With Fr = x / (h √(g h)): on the static branch x = |m*| − Δt σ μ_stop;
//! on the dynamic one, with c = β h² √(g h) / L (the momentum at which β h/(L Fr) = 1),
//! x² + (c + Δt σ μ2 − |m*|) x − c (|m*| − Δt σ μ1) = 0, whose positive root is taken. A mass
//! with |m*| ≤ Δt σ μ_stop stops.
//!
//! # Exact solutions
//!
//! On a plane of slope tan θ with μ1 < tan θ < μ2 a layer deeper than
//! h_stop(θ) = L (μ2 − tan θ) / (tan θ − μ1) flows steadily at Fr = β h / h_stop(θ), and one
//! thinner stops ([`crate::exact::mu_i_h_stop`], [`crate::exact::mu_i_froude`]); the steady
//! flow is a fixed point of the update, exact at any Δt.

use super::{Basal, FrictionLaw, positive_root, rescale};
use crate::{Error, Real, limits};

/// Pouliquen & Forterre's μ(h, Fr).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuI<T> {
    mu1: T,
    mu2: T,
    beta: T,
    inv_l: T,
}

impl<T: Real> MuI<T> {
    /// μ1 = tan δ1 < μ2 = tan δ2 (–), β (–) and L (m).
    pub fn new(mu1: T, mu2: T, beta: T, l: T) -> Result<Self, Error> {
        let mu1 = limits::MU.check("mu1", mu1)?;
        let mu2 = limits::MU.check("mu2", mu2)?;
        if !(mu2 > mu1) {
            return Err(Error::invalid("mu2", mu2.to_f64(), limits::MU2_TEXT));
        }
        Ok(MuI {
            mu1,
            mu2,
            beta: limits::BETA.check("beta", beta)?,
            inv_l: T::ONE / limits::MU_I_L.check("l", l)?,
        })
    }

    /// (μ1, μ2, β, L).
    pub fn parameters(&self) -> (T, T, T, T) {
        (self.mu1, self.mu2, self.beta, T::ONE / self.inv_l)
    }

    /// μ_stop(h) = μ1 + (μ2 − μ1) / (1 + h/L): the friction of the static branch at depth `h` (m).
    #[inline]
    pub fn mu_stop(&self, h: T) -> T {
        self.mu1 + (self.mu2 - self.mu1) / (T::ONE + h * self.inv_l)
    }
}

impl<T: Real> FrictionLaw<T> for MuI<T> {
    #[inline]
    fn none(&self) -> bool {
        false
    }
    #[inline]
    fn apply(&self, mx: T, my: T, bed: &Basal<T>, dt: T) -> (T, T) {
        let h = bed.h;
        let a = bed.normal.max(T::ZERO) * dt;
        // The momentum per unit Froude number, h √(g h).
        let per_fr = h * (bed.g * h).max(T::ZERO).sqrt();
        rescale(mx, my, |mag| {
            let after_static = mag - a * self.mu_stop(h);
            if !(after_static > T::ZERO) || !(h > T::ZERO) {
                return T::ZERO;
            }
            if after_static <= self.beta * per_fr {
                return after_static;
            }
            let c = self.beta * h * self.inv_l * per_fr;
            positive_root(c + a * self.mu2 - mag, c * (mag - a * self.mu1))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flow::G;

    #[test]
    fn the_update_solves_backward_euler_on_both_branches() {
        let law = MuI::new(0.38, 0.65, 0.136, 0.65e-3).unwrap();
        let mu = |h: f64, x: f64| {
            let fr = x / (h * (G * h).sqrt());
            if fr < 0.136 {
                law.mu_stop(h)
            } else {
                0.38 + 0.27 / (1.0 + 0.136 * h / (0.65e-3 * fr))
            }
        };
        for (h, m, dt) in [
            (0.01, 0.03, 1e-3),
            (0.01, 0.0045, 1e-3),
            (0.002, 1e-4, 1e-2),
            (0.005, 0.2, 1.0),
        ] {
            let bed = Basal {
                h,
                normal: G * h,
                g: G,
            };
            let (x, y) = law.apply(0.6 * m, 0.8 * m, &bed, dt);
            let new = (x * x + y * y).sqrt();
            assert!(x >= 0.0 && y >= 0.0 && new <= m);
            if new > 0.0 {
                let resid = new + dt * G * h * mu(h, new) - m;
                assert!(resid.abs() < 1e-12 * m, "{h} {m} {dt}: {resid}");
            } else {
                assert!(m <= dt * G * h * law.mu_stop(h) * (1.0 + 1e-12));
            }
        }
        assert!(MuI::new(0.5, 0.4, 0.136, 1e-3).is_err());
        assert!(MuI::new(0.4, 0.5, 0.0, 1e-3).is_err());
        assert!(MuI::new(0.4, 0.5, 0.1, 0.0).is_err());
    }
}
