//! Voellmy friction (Voellmy 1955; Salm 1993), the law of RAMMS, AvaFrame com1DFA's Voellmy
//! option, MoT-Voellmy and r.avaflow's one-phase model, with an optional constant yield stress
//! (RAMMS::Debris Flow's cohesion, Bingham-like): the basal shear per unit density is
//!
//! ```text
//! S = μ σ + τ_y/ρ + g |u|²/ξ
//! ```
//!
//! with σ the basal normal stress per unit density, μ the dry-Coulomb coefficient, ξ the
//! turbulence coefficient (m/s²) and τ_y/ρ the yield stress per unit density (m²/s²).
//!
//! # Discretisation
//!
//! The rate-independent part (μ σ + τ_y/ρ) Δt is subtracted from |m| as a threshold, as
//! [`super::Coulomb`] does (a mass it can stop stops and stays); the drag is then backward
//! Euler, x + Δt g x²/(ξ h²) = |m*| with x the new |m| (module [`super`]): the positive root of
//! a quadratic, in [0, |m*|], for every Δt and every depth (h → 0 gives x → 0).
//!
//! # Exact solutions
//!
//! * A uniform layer of depth h from rest on a plane of slope tan θ > μ accelerates as
//!   u(t) = u∞ tanh(g (tan θ − μ) t / u∞), u∞² = ξ h (tan θ − μ) ([`crate::exact::voellmy_speed`]);
//!   u∞ is a fixed point of the update, exact at any Δt.
//! * With a yield stress a layer stays at rest while g h (tan θ − μ) ≤ τ_y/ρ: below the yield
//!   depth h_y = τ_y / (ρ g (tan θ − μ)).

use super::{Basal, FrictionLaw, rescale};
use crate::{Error, Real, limits};

/// Voellmy friction μ σ + τ_y/ρ + g |u|²/ξ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Voellmy<T> {
    mu: T,
    xi: T,
    inv_xi: T,
    yield_: T,
}

impl<T: Real> Voellmy<T> {
    /// Dry-Coulomb coefficient `mu` (–) and turbulence coefficient `xi` (m/s²), no yield stress.
    pub fn new(mu: T, xi: T) -> Result<Self, Error> {
        let mu = limits::MU.check("mu", mu)?;
        let xi = limits::XI.check("xi", xi)?;
        Ok(Voellmy {
            mu,
            xi,
            inv_xi: T::ONE / xi,
            yield_: T::ZERO,
        })
    }

    /// With the yield stress per unit density τ_y/ρ (m²/s²; Pa over kg/m³).
    pub fn with_yield(self, tau_y_per_rho: T) -> Result<Self, Error> {
        Ok(Voellmy {
            yield_: limits::YIELD.check("yield_stress / density", tau_y_per_rho)?,
            ..self
        })
    }

    /// μ (–).
    pub fn mu(&self) -> T {
        self.mu
    }
    /// ξ (m/s²).
    pub fn xi(&self) -> T {
        self.xi
    }
    /// τ_y/ρ (m²/s²).
    pub fn yield_per_density(&self) -> T {
        self.yield_
    }
}

impl<T: Real> FrictionLaw<T> for Voellmy<T> {
    #[inline]
    fn none(&self) -> bool {
        false
    }
    #[inline]
    fn apply(&self, mx: T, my: T, bed: &Basal<T>, dt: T) -> (T, T) {
        let impulse = (self.mu * bed.normal.max(T::ZERO) + self.yield_) * dt;
        // x + a x² = y with a = Δt g / (ξ h²): x = 2y / (1 + √(1 + 4 a y)), the root of
        // a x² + x − y = 0 written as x² + x/a − y/a = 0 without dividing by a (a may be ∞).
        let a = dt * bed.g * self.inv_xi / (bed.h * bed.h);
        rescale(mx, my, |mag| {
            let y = mag - impulse;
            if !(y > T::ZERO) {
                return T::ZERO;
            }
            let two = T::from_u32(2);
            two * y / (T::ONE + (T::ONE + T::from_u32(4) * a * y).sqrt())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flow::G;

    fn bed(h: f64) -> Basal<f64> {
        Basal {
            h,
            normal: G * h,
            g: G,
        }
    }

    #[test]
    fn the_update_solves_backward_euler_and_never_reverses() {
        let v = Voellmy::new(0.2, 1000.0).unwrap();
        for (h, m, dt) in [
            (1.0, 5.0, 0.01),
            (0.1, 3.0, 1.0),
            (2.0, 40.0, 10.0),
            (1e-9, 1e-6, 0.1),
        ] {
            let (x, y) = v.apply(0.6 * m, 0.8 * m, &bed(h), dt);
            let new = (x * x + y * y).sqrt();
            assert!(x >= 0.0 && y >= 0.0 && new <= m, "{h} {m} {dt}");
            let star = m - 0.2 * G * h * dt;
            if star > 0.0 {
                let resid = new + dt * G * new * new / (1000.0 * h * h) - star;
                assert!(resid.abs() <= 1e-12 * star, "{h} {m} {dt}: {resid}");
            } else {
                assert_eq!(new, 0.0);
            }
        }
        // No depth: no momentum survives, and nothing becomes NaN.
        assert_eq!(v.apply(1.0, 0.0, &bed(0.0), 0.1), (0.0, 0.0));
    }

    #[test]
    fn a_layer_below_the_yield_depth_is_held() {
        // tan θ − μ = 0.3, τ_y/ρ = 1.5 m²/s²: h_y = 1.5 / (9.81 · 0.3) = 0.51 m. The driving
        // impulse g h tan θ Δt of a layer at rest is held below h_y and not above it.
        let v = Voellmy::new(0.2, 1000.0).unwrap().with_yield(1.5).unwrap();
        let dt = 0.05;
        for (h, moves) in [(0.4, false), (0.5, false), (0.52, true), (1.0, true)] {
            let push = G * h * 0.5 * dt;
            let (x, _) = v.apply(push, 0.0, &bed(h), dt);
            assert_eq!(x > 0.0, moves, "h = {h}");
        }
        assert!(Voellmy::new(0.2, 0.0).is_err());
        assert!(Voellmy::new(-0.1, 1000.0).is_err());
        assert!(v.with_yield(-1.0).is_err());
    }
}
