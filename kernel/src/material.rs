//! Earth pressure: the ratio K = τ_xx / τ_zz of a Mohr-Coulomb granular material on a Coulomb bed.
//!
//! Eq. (41) (Savage & Hutter 1989; Pudasaini & Hutter 2007, pp. 117-121):
//!
//! ```text
//! K_act/pas = 2 sec²φ_int · { 1 ∓ (1 − cos²φ_int sec²φ_bed)^½ } − 1
//! ```
//!
//! with the minus sign for the active state (the mass extends, ∂U/∂x > 0) and the plus sign for
//! the passive state (it is compressed, ∂U/∂x < 0), eq. (39). The square root is real only for
//! φ_bed ≤ φ_int: a bed rougher than the material's internal friction has no K, and asking for one
//! is an input error here, never a NaN. For φ_bed = φ_int both states coincide, eq. (68):
//!
//! ```text
//! K = (1 + sin²φ_int) / (1 − sin²φ_int)          (K = 1.667 for φ = 30°)
//! ```
//!
//! Water is the limit K = 1.
//!
//! Angles are in radians here; the command line takes degrees.

use crate::{Error, Real, limits};

/// The active and passive earth pressure coefficients of eq. (41).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthPressure<T> {
    /// K_act: the mass extends (∂U/∂x > 0). K_act ≤ K_pas, and K_act ≤ 1 for a smooth bed.
    pub active: T,
    /// K_pas: the mass is compressed (∂U/∂x < 0). K_pas ≥ 1.
    pub passive: T,
}

impl<T: Real> EarthPressure<T> {
    /// Eq. (41) for internal friction angle `phi_int` and bed friction angle `phi_bed` (radians).
    ///
    /// Errors: `phi_int` outside (0, π/2), or `phi_bed` outside [0, `phi_int`].
    pub fn from_angles(phi_int: T, phi_bed: T) -> Result<Self, Error> {
        limits::PHI_INT.check("phi_int", phi_int)?;
        if !(phi_bed >= T::ZERO && phi_bed <= phi_int) {
            return Err(Error::invalid(
                "phi_bed",
                phi_bed.to_f64(),
                limits::PHI_BED_TEXT,
            ));
        }
        let one = T::ONE;
        let two = T::from_u32(2);
        let cos_int2 = phi_int.cos().sq();
        let cos_bed2 = phi_bed.cos().sq();
        // Rounding can make the radicand a hair negative when phi_bed = phi_int.
        let root = (one - cos_int2 / cos_bed2).max(T::ZERO).sqrt();
        // K_pas has no cancellation; K_act = 2 sec²φ_int (1 − root) − 1 loses everything as
        // φ_int → π/2, so it comes from the product of the two roots of (41):
        // K_act K_pas = 1 + 4 tan²φ_bed / cos²φ_int.
        let passive = (two * (one + root) - cos_int2) / cos_int2;
        let tan_bed2 = (one - cos_bed2) / cos_bed2;
        let four = T::from_u32(4);
        Ok(EarthPressure {
            active: (one + four * tan_bed2 / cos_int2) / passive,
            passive,
        })
    }

    /// The coefficient for a flow with velocity divergence `divergence` (eq. 39): active where the
    /// mass extends (> 0), passive where it is compressed (< 0), and the mean of the two where it
    /// neither extends nor contracts.
    pub fn for_divergence(&self, divergence: T) -> T {
        if divergence > T::ZERO {
            self.active
        } else if divergence < T::ZERO {
            self.passive
        } else {
            (self.active + self.passive) / T::from_u32(2)
        }
    }
}

/// Eq. (68): the single K of a material whose bed friction equals its internal friction,
/// φ_bed = φ_int = `phi` (radians), K = (1 + sin²φ)/(1 − sin²φ).
pub fn k_equal_friction<T: Real>(phi: T) -> Result<T, Error> {
    limits::PHI.check("phi", phi)?;
    let cos2 = phi.cos().sq();
    let sin2 = T::ONE - cos2;
    Ok((T::ONE + sin2) / cos2)
}

/// A validated earth pressure coefficient K in [`limits::K`] (1 for water).
pub fn check_k<T: Real>(k: T) -> Result<T, Error> {
    limits::K.check("k", k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn deg(d: f64) -> f64 {
        d * core::f64::consts::PI / 180.0
    }

    #[test]
    fn thirty_degrees_gives_five_thirds() {
        // Eq. (68): (1 + 1/4)/(1 - 1/4) = 5/3; the paper rounds it to 1.667.
        let k = k_equal_friction(deg(30.0)).unwrap();
        assert_relative_eq!(k, 5.0 / 3.0, max_relative = 1e-15);
        let ep = EarthPressure::from_angles(deg(30.0), deg(30.0)).unwrap();
        assert_relative_eq!(ep.active, 5.0 / 3.0, max_relative = 1e-12);
        assert_relative_eq!(ep.passive, 5.0 / 3.0, max_relative = 1e-12);
        assert!((k - 1.667).abs() < 5e-4);
    }

    #[test]
    fn smooth_bed_gives_rankine() {
        // φ_bed = 0: K_act = (1 − sin φ)/(1 + sin φ), K_pas = its inverse (Rankine).
        for d in [10.0, 25.0, 40.0] {
            let s = libm::sin(deg(d));
            let ep = EarthPressure::from_angles(deg(d), 0.0).unwrap();
            assert_relative_eq!(ep.active, (1.0 - s) / (1.0 + s), max_relative = 1e-12);
            assert_relative_eq!(ep.passive, (1.0 + s) / (1.0 - s), max_relative = 1e-12);
            assert!(ep.active < 1.0 && ep.passive > 1.0);
        }
    }

    #[test]
    fn bed_rougher_than_material_is_an_error() {
        let e = EarthPressure::from_angles(deg(30.0), deg(31.0)).unwrap_err();
        assert!(matches!(
            e,
            Error::InvalidParameter {
                name: "phi_bed",
                ..
            }
        ));
        let e = EarthPressure::<f64>::from_angles(f64::NAN, 0.1).unwrap_err();
        assert!(matches!(
            e,
            Error::InvalidParameter {
                name: "phi_int",
                ..
            }
        ));
        let e = EarthPressure::from_angles(deg(30.0), -0.1).unwrap_err();
        assert!(matches!(
            e,
            Error::InvalidParameter {
                name: "phi_bed",
                ..
            }
        ));
        assert!(check_k(0.0_f64).is_err());
        assert!(check_k(f32::INFINITY).is_err());
    }

    #[test]
    fn active_pressure_keeps_its_precision_near_ninety_degrees() {
        // K_act K_pas = 1 + 4 tan²φ_bed / cos²φ_int, and for φ_bed = 0 K_act = 1/K_pas exactly
        // (Rankine); the direct form of (41) gave K_act = −1 at φ_int = π/2 − 1e-16.
        for &p in &[89.0, 89.99, 89.9999] {
            let ep = EarthPressure::from_angles(deg(p), 0.0).unwrap();
            assert_relative_eq!(ep.active * ep.passive, 1.0, max_relative = 1e-12);
            assert!(ep.active > 0.0);
            let ep32 = EarthPressure::from_angles(deg(p) as f32, 0.0).unwrap();
            assert!(ep32.active > 0.0 && ep32.active.is_finite());
        }
        let below = f64::from_bits(core::f64::consts::FRAC_PI_2.to_bits() - 1);
        let ep = EarthPressure::from_angles(below, 0.0).unwrap();
        assert!(ep.active > 0.0 && ep.active < 1e-20);
    }

    #[test]
    fn f32_agrees() {
        let ep = EarthPressure::from_angles(deg(35.0) as f32, deg(20.0) as f32).unwrap();
        let ep64 = EarthPressure::from_angles(deg(35.0), deg(20.0)).unwrap();
        assert_relative_eq!(ep.active as f64, ep64.active, max_relative = 1e-6);
        assert_relative_eq!(ep.passive as f64, ep64.passive, max_relative = 1e-6);
        assert_eq!(ep.for_divergence(1.0), ep.active);
        assert_eq!(ep.for_divergence(-1.0), ep.passive);
    }
}
