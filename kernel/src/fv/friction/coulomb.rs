//! Coulomb friction as a threshold (Mangeney-Castelnau et al. 2003): the basal shear per unit
//! density is tan φ_bed σ (eqs. 41, 43), σ the basal normal stress per unit density. Within one
//! step the friction impulse tan φ_bed σ Δt can stop a mass and then holds it; it never
//! reverses the velocity.

use super::{Basal, FrictionLaw, rescale};
use crate::{Error, Real, limits};

/// Coulomb friction with bed friction angle φ_bed, as a threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coulomb<T> {
    tan_phi: T,
}

impl<T: Real> Coulomb<T> {
    /// From tan φ_bed ≥ 0.
    pub fn new(tan_phi_bed: T) -> Result<Self, Error> {
        Ok(Coulomb {
            tan_phi: limits::TAN_PHI.check("tan_phi_bed", tan_phi_bed)?,
        })
    }

    /// tan φ_bed.
    pub fn tan_phi(&self) -> T {
        self.tan_phi
    }
}

impl<T: Real> FrictionLaw<T> for Coulomb<T> {
    #[inline]
    fn none(&self) -> bool {
        false
    }
    #[inline]
    fn apply(&self, mx: T, my: T, bed: &Basal<T>, dt: T) -> (T, T) {
        // The friction impulse per unit area over dt, tan φ (τ_zz)_b/ρ Δt, opposes the momentum
        // the other forces left; if it is at least that momentum the mass stops and stays.
        let impulse = self.tan_phi * bed.normal.max(T::ZERO) * dt;
        rescale(mx, my, |mag| mag - impulse)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coulomb_stops_holds_and_never_reverses() {
        let c = Coulomb::new(0.5_f64).unwrap();
        let bed = Basal {
            h: 1.0,
            normal: 9.81,
            g: 9.81,
        };
        // Impulse 0.5 · 9.81 · 0.1 = 0.4905: a momentum of 0.3 stops, |m| = 1 drops to 0.5095.
        assert_eq!(c.apply(0.3, 0.0, &bed, 0.1), (0.0, 0.0));
        let (mx, my) = c.apply(0.6, 0.8, &bed, 0.1);
        let scale = 1.0 - 0.4905;
        assert!((mx - 0.6 * scale).abs() < 1e-12 && (my - 0.8 * scale).abs() < 1e-12);
        assert!(mx > 0.0 && my > 0.0);
        assert_eq!(c.apply(0.0, 0.0, &bed, 0.1), (0.0, 0.0));
        assert!(Coulomb::new(-0.1_f64).is_err());
    }
}
