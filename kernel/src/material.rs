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

use crate::error::check_range;
use crate::{Error, Real};

/// The active and passive earth pressure coefficients of eq. (41).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthPressure<T> {
    /// K_act: the mass extends (∂U/∂x > 0). K_act ≤ 1.
    pub active: T,
    /// K_pas: the mass is compressed (∂U/∂x < 0). K_pas ≥ 1.
    pub passive: T,
}

const PHI_INT_RANGE: &str = "0 < phi_int < pi/2 rad (0 to 90 degrees)";
const PHI_BED_RANGE: &str = "0 <= phi_bed <= phi_int (a bed rougher than the internal friction angle has no real K, eq. 41)";

impl<T: Real> EarthPressure<T> {
    /// Eq. (41) for internal friction angle `phi_int` and bed friction angle `phi_bed` (radians).
    ///
    /// Errors: `phi_int` outside (0, π/2), or `phi_bed` outside [0, `phi_int`].
    pub fn from_angles(phi_int: T, phi_bed: T) -> Result<Self, Error> {
        let half_pi = core::f64::consts::FRAC_PI_2;
        check_range(
            "phi_int",
            phi_int,
            0.0,
            false,
            half_pi,
            false,
            PHI_INT_RANGE,
        )?;
        check_range(
            "phi_bed",
            phi_bed,
            0.0,
            true,
            phi_int.to_f64(),
            true,
            PHI_BED_RANGE,
        )?;
        let one = T::ONE;
        let two = T::from_u32(2);
        let cos_int2 = phi_int.cos().sq();
        let cos_bed2 = phi_bed.cos().sq();
        // Rounding can make the radicand a hair negative when phi_bed = phi_int.
        let root = (one - cos_int2 / cos_bed2).max(T::ZERO).sqrt();
        let sec_int2 = one / cos_int2;
        Ok(EarthPressure {
            active: two * sec_int2 * (one - root) - one,
            passive: two * sec_int2 * (one + root) - one,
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
    let half_pi = core::f64::consts::FRAC_PI_2;
    check_range(
        "phi",
        phi,
        0.0,
        true,
        half_pi,
        false,
        "0 <= phi < pi/2 rad (0 to 90 degrees)",
    )?;
    let cos2 = phi.cos().sq();
    let sin2 = T::ONE - cos2;
    Ok((T::ONE + sin2) / cos2)
}

/// A validated earth pressure coefficient K > 0 (1 for water).
pub fn check_k<T: Real>(k: T) -> Result<T, Error> {
    check_range(
        "k",
        k,
        0.0,
        false,
        1e6,
        true,
        "0 < K <= 1e6 (K = 1 for water)",
    )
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
    fn f32_agrees() {
        let ep = EarthPressure::from_angles(deg(35.0) as f32, deg(20.0) as f32).unwrap();
        let ep64 = EarthPressure::from_angles(deg(35.0), deg(20.0)).unwrap();
        assert_relative_eq!(ep.active as f64, ep64.active, max_relative = 1e-6);
        assert_relative_eq!(ep.passive as f64, ep64.passive, max_relative = 1e-6);
        assert_eq!(ep.for_divergence(1.0), ep.active);
        assert_eq!(ep.for_divergence(-1.0), ep.passive);
    }
}
