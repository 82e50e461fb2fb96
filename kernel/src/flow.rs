//! Steady 1-D flow of a discharge q per unit width: the formulas of eqs. (56)-(57), (74)-(75) and
//! (D1)-(D7), shared by the hump solver, the reports and (later) the unsteady step.
//!
//! With τ_xx = K τ_zz and the α family of section 4.4, the momentum function of a steady flow over
//! a bed z_b(x) is
//!
//! ```text
//! M = K g h²/2 + (q²/h) [ 1 + K ( (h h_xx − h_x²)/α + h z_bxx/2 − h_x z_bx/2 ) ]       (57), (74)
//! ```
//!
//! α = 3 is the paper's theory: for K = 1 this is (D5) exactly. α = 4 is Denlinger & Iverson's
//! enhanced gravity (eq. 55 on a flat bed): their linear stress profile (48), integrated over the
//! depth with the basal value (81), gives the same bed terms h z_bxx/2 − h_x z_bx/2 and 1/4 in
//! place of 1/3 in front of h h_xx − h_x².
//!
//! The basal normal stress is the same for both members (eqs. 75, 81, D7):
//!
//! ```text
//! (τ_zz)_b / (ρ g) = h + U²/(2g) [ 2 h z_bxx + h h_xx − h_x² − 2 h_x z_bx ],   U = q/h     (75)
//! ```
//!
//! and the momentum balance is dM/dx = −(τ_zz)_b z_bx / ρ = −g p_b z_bx, eq. (74) (D6 for K = 1).
//! The bed-slope source carries the basal normal stress without K, as in the hydrostatic granular
//! model (40), (43): that is what makes Coulomb friction hold a mass at rest on any slope gentler
//! than φ_bed. Dropping the dispersive terms gives the hydrostatic (Saint-Venant) limit
//! M = K g h²/2 + q²/h, eq. (43), whose steady form conserves E = K h + q²/(2 g h²) + z_b.

use crate::bed::BedPoint;
use crate::material::check_k;
use crate::{Error, Real, limits};

/// Standard gravity used by the paper's cases (m/s²).
pub const G: f64 = 9.81;

/// Discharge per unit width of the Sivakumaran et al. (1983) experiment, Figure 6 (m²/s);
/// h_c = (q²/g)^(1/3) = 0.1085 m.
pub const SIVAKUMARAN_Q: f64 = 0.11197;

/// A steady 1-D flow: discharge, gravity, earth pressure and dispersion coefficient, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyFlow<T> {
    q: T,
    g: T,
    k: T,
    alpha: T,
}

impl<T: Real> SteadyFlow<T> {
    /// Discharge `q` (m²/s), gravity `g` (m/s²), earth pressure `k` and dispersion coefficient
    /// `alpha` (3: the paper's theory; 4: enhanced gravity), each in its [`limits`] range.
    pub fn new(q: T, g: T, k: T, alpha: T) -> Result<Self, Error> {
        limits::Q.check("q", q)?;
        limits::G.check("g", g)?;
        check_k(k)?;
        check_alpha(alpha)?;
        Ok(SteadyFlow { q, g, k, alpha })
    }

    /// Discharge per unit width q (m²/s).
    pub fn q(&self) -> T {
        self.q
    }
    /// Gravity g (m/s²).
    pub fn g(&self) -> T {
        self.g
    }
    /// Earth pressure coefficient K.
    pub fn k(&self) -> T {
        self.k
    }
    /// Dispersion coefficient α.
    pub fn alpha(&self) -> T {
        self.alpha
    }

    /// The critical depth (q²/(K g))^(1/3) (m), where the hydrostatic momentum K g h²/2 + q²/h is
    /// least; for K = 1 it is h_c of eq. (69).
    pub fn critical_depth(&self) -> T {
        (self.q.sq() / (self.k * self.g)).cbrt()
    }

    /// Hydrostatic momentum function K g h²/2 + q²/h (m³/s²), eq. (43).
    pub fn hydrostatic_momentum(&self, h: T) -> T {
        self.k * self.g * h.sq() / T::from_u32(2) + self.q.sq() / h
    }

    /// Specific energy of the hydrostatic limit, K h + q²/(2 g h²) (m), without the bed: the
    /// steady form of (43), (K g h − q²/h²) h_x = −g h z_bx, is d/dx (K h + q²/(2 g h²) + z_b) = 0.
    pub fn specific_energy(&self, h: T) -> T {
        self.k * h + self.q.sq() / (T::from_u32(2) * self.g * h.sq())
    }

    /// Momentum function M of eqs. (57) and (74) (m³/s²).
    pub fn momentum(&self, h: T, hx: T, hxx: T, bed: &BedPoint<T>) -> T {
        let two = T::from_u32(2);
        let dispersive = (h * hxx - hx.sq()) / self.alpha + h * bed.zbxx / two - hx * bed.zbx / two;
        self.k * self.g * h.sq() / two + self.q.sq() / h * (T::ONE + self.k * dispersive)
    }

    /// h_xx from the momentum function: eq. (74) solved for the curvature of the free surface
    /// (1/m). `None` where h ≤ 0.
    pub fn hxx(&self, m: T, h: T, hx: T, bed: &BedPoint<T>) -> Option<T> {
        if !(h > T::ZERO) {
            return None;
        }
        let two = T::from_u32(2);
        let excess = m - self.hydrostatic_momentum(h);
        Some(
            self.alpha * excess / (self.k * self.q.sq()) + hx.sq() / h
                - self.alpha * (bed.zbxx - hx * bed.zbx / h) / two,
        )
    }

    /// Bed pressure head (τ_zz)_b/(ρ g) of eq. (75) (m).
    pub fn bed_pressure_head(&self, h: T, hx: T, hxx: T, bed: &BedPoint<T>) -> T {
        let two = T::from_u32(2);
        let u2 = (self.q / h).sq();
        h + u2 / (two * self.g) * (two * h * bed.zbxx + h * hxx - hx.sq() - two * hx * bed.zbx)
    }
}

/// A validated dispersion coefficient α in [`limits::ALPHA`] (3: the paper's theory; 4: enhanced
/// gravity).
pub fn check_alpha<T: Real>(alpha: T) -> Result<T, Error> {
    limits::ALPHA.check("alpha", alpha)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bed::{Bed, GaussianHump};

    #[test]
    fn hxx_inverts_the_momentum_function() {
        let f = SteadyFlow::new(0.11197, 9.81, 1.3, 4.0).unwrap();
        let bed = GaussianHump::sivakumaran().at(-0.1);
        let (h, hx, hxx) = (0.21, -0.3, 1.7);
        let m = f.momentum(h, hx, hxx, &bed);
        assert!((f.hxx(m, h, hx, &bed).unwrap() - hxx).abs() < 1e-9);
        assert!(f.hxx(m, 0.0, hx, &bed).is_none());
    }

    #[test]
    fn d5_and_d7_for_water() {
        // K = 1, α = 3: the momentum function is (D5) and the bed pressure (D7), term by term.
        let f = SteadyFlow::new(0.11197, 9.81, 1.0, 3.0).unwrap();
        let bed = GaussianHump::sivakumaran().at(0.07);
        let (h, hx, hxx) = (0.1, -0.4, 2.0);
        let u2 = (0.11197_f64 / h).powi(2);
        let d5 = 9.81 * h * h / 2.0
            + h * u2 * (1.0 + (h * hxx - hx * hx) / 3.0 + h * bed.zbxx / 2.0 - hx * bed.zbx / 2.0);
        assert!((f.momentum(h, hx, hxx, &bed) - d5).abs() < 1e-15);
        let d7 =
            h + u2 / (2.0 * 9.81) * (2.0 * h * bed.zbxx + h * hxx - hx * hx - 2.0 * hx * bed.zbx);
        assert!((f.bed_pressure_head(h, hx, hxx, &bed) - d7).abs() < 1e-15);
    }

    #[test]
    fn critical_depth_of_the_sivakumaran_flow() {
        let f = SteadyFlow::new(0.11197, 9.81, 1.0, 3.0).unwrap();
        assert!((f.critical_depth() - 0.1085).abs() < 5e-5);
        assert!(SteadyFlow::new(-1.0, 9.81, 1.0, 3.0).is_err());
        assert!(SteadyFlow::new(0.1, 9.81, 1.0, 0.0).is_err());
    }
}
