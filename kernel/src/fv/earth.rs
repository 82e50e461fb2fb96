//! Earth pressure, eq. (39): τ_xx = K_x τ_zz and τ_yy = K_y τ_zz, with K_x active where the mass
//! extends along x (∂U/∂x > 0) and passive where it is compressed, likewise K_y from ∂V/∂y.
//! One type per law, chosen at compile time: [`Water`] is K = 1, [`ConstantK`] a fixed K,
//! [`Granular`] the switch of eq. (41). A water scene compiles no earth-pressure switching.

use crate::material::EarthPressure;
use crate::{Error, Real, limits};
use core::fmt::Debug;

/// How K follows the deformation (eq. 39).
pub trait EarthPressureLaw<T: Real>: Copy + Debug + PartialEq + Send + Sync {
    /// K for a cell moving at speed² `speed2` (m²/s²) whose velocity along the direction changes
    /// by `du` across it (u(i+1) − u(i−1), m/s).
    fn k(&self, du: T, speed2: T) -> T;
    /// The largest K the law gives (for wave-speed bounds).
    fn k_max(&self) -> T;
    /// K of a flowing mass without deformation along the direction (Δu = 0, |u| far above
    /// any at-rest speed): the K of the characteristics at a boundary ([`super::boundary`]).
    fn k_neutral(&self) -> T;
    /// K where it is the same in every cell and state (water, a constant K), so that a
    /// dispersive step needs no storage of K per cell ([`super::nh`]); `None` where it follows
    /// the flow.
    #[inline]
    fn uniform(&self) -> Option<T> {
        None
    }
}

/// Water: isotropic stress, K = 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Water;

impl<T: Real> EarthPressureLaw<T> for Water {
    #[inline]
    fn k(&self, _du: T, _speed2: T) -> T {
        T::ONE
    }
    fn k_max(&self) -> T {
        T::ONE
    }
    fn k_neutral(&self) -> T {
        T::ONE
    }
    #[inline]
    fn uniform(&self) -> Option<T> {
        Some(T::ONE)
    }
}

/// A fixed earth pressure coefficient, validated against [`limits::K`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantK<T>(T);

impl<T: Real> ConstantK<T> {
    /// K, in [`limits::K`].
    pub fn new(k: T) -> Result<Self, Error> {
        Ok(ConstantK(limits::K.check("k", k)?))
    }
}

impl<T: Real> EarthPressureLaw<T> for ConstantK<T> {
    #[inline]
    fn k(&self, _du: T, _speed2: T) -> T {
        self.0
    }
    fn k_max(&self) -> T {
        self.0
    }
    fn k_neutral(&self) -> T {
        self.0
    }
    #[inline]
    fn uniform(&self) -> Option<T> {
        Some(self.0)
    }
}

/// The Savage-Hutter switch of eqs. (39), (41): K_act where the mass extends, K_pas where it is
/// compressed, for a mass that flows.
///
/// ```text
/// K = K_act + w (K_sw − K_act)
/// K_sw = (K_act + K_pas)/2 + (K_act − K_pas)/2 · Δu/(Δu² + δ²)^½,   Δu = u(i+1) − u(i−1)
/// w = |u|²/(|u|² + u_r²)
/// ```
///
/// Two regularisations, each with a physical scale and independent of the grid:
///
/// * δ (default 1e-3 m/s) smooths the sign of Δu, so that a rounding-noise Δu in a uniform flow
///   gives the mean of the two states and not a jump;
/// * u_r (default 1 m/s) lets K relax to K_act as the mass comes to rest. A Coulomb material at
///   rest has an indeterminate lateral stress between the two states; a resting pile is on the
///   verge of failing by spreading, which is the active state, so K_act is the lateral stress its
///   friction resists (a surface slope up to tan φ_bed / K_act holds). Without the relaxation,
///   grid-scale velocity noise in a mass that friction is stopping flips K between neighbours, and
///   the pressure jump (K_pas − K_act) g h²/(2Δx), about ten times the friction on a 5 cm grid,
///   drives the noise on: measured, the granular-stop case never came to rest (±0.05 m/s at 30 s)
///   and a collapsing cylinder lost its mirror symmetry, rounding amplified ×1.18 a step. With the
///   relaxation both come exactly to rest and stay there, symmetric to 1e-13; relaxing to the mean
///   instead of K_act left deposit slopes steeper than tan φ_bed / K̄ creeping. A flowing avalanche
///   (several m/s and more) has w ≈ 1: the switch of (39).
///
/// The law is per direction, as (39) asks (K_x from ∂U/∂x, K_y from ∂V/∂y), so it is not
/// invariant under rotation: a radially spreading mass can be passive along x and active along y
/// on an axis, and see the same strain rate in both directions on a diagonal. Only + − × ÷ and
/// sqrt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Granular<T> {
    ep: EarthPressure<T>,
    delta: T,
    rest_speed: T,
}

impl<T: Real> Granular<T> {
    /// From the internal and bed friction angles (radians), eq. (41), with δ = 1e-3 m/s and
    /// u_r = 1 m/s ([`Self::with_delta`], [`Self::with_rest_speed`]).
    pub fn from_angles(phi_int: T, phi_bed: T) -> Result<Self, Error> {
        let ep = EarthPressure::from_angles(phi_int, phi_bed)?;
        limits::K.check("k", ep.passive)?;
        limits::K.check("k", ep.active)?;
        Ok(Granular {
            ep,
            delta: T::from_f64(1e-3),
            rest_speed: T::ONE,
        })
    }

    /// The same with the regularisation velocity difference `delta` (m/s) in
    /// [`limits::K_DELTA`].
    pub fn with_delta(self, delta: T) -> Result<Self, Error> {
        limits::K_DELTA.check("k_delta", delta)?;
        Ok(Granular { delta, ..self })
    }

    /// The same with the at-rest speed u_r (m/s) in [`limits::K_REST_SPEED`]; 0 turns the
    /// relaxation off (K follows the switch at any speed).
    pub fn with_rest_speed(self, rest_speed: T) -> Result<Self, Error> {
        limits::K_REST_SPEED.check("k_rest_speed", rest_speed)?;
        Ok(Granular { rest_speed, ..self })
    }

    /// The coefficients.
    pub fn coefficients(&self) -> EarthPressure<T> {
        self.ep
    }
}

impl<T: Real> EarthPressureLaw<T> for Granular<T> {
    #[inline]
    fn k(&self, du: T, speed2: T) -> T {
        let two = T::from_u32(2);
        let (a, p) = (self.ep.active, self.ep.passive);
        let s = du / (du * du + self.delta * self.delta).sqrt();
        let switch = (a + p) / two + (a - p) / two * s;
        let den = speed2 + self.rest_speed * self.rest_speed;
        let w = if den > T::ZERO { speed2 / den } else { T::ONE };
        a + w * (switch - a)
    }
    fn k_max(&self) -> T {
        self.ep.passive.max(self.ep.active)
    }
    /// The mean of the active and passive states, the switch's value at Δu = 0 and w = 1.
    fn k_neutral(&self) -> T {
        (self.ep.active + self.ep.passive) / T::from_u32(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn granular_switch_follows_the_deformation() {
        let d = core::f64::consts::PI / 180.0;
        let g = Granular::from_angles(35.0 * d, 20.0 * d).unwrap();
        let ep = g.coefficients();
        let mean = (ep.active + ep.passive) / 2.0;
        // A fast flow (|u| = 1e4 u_r) with |Δu| = 1 m/s ≫ δ: the switch of (39) to 1e-6.
        let fast = 1e8;
        assert!((g.k(1.0, fast) - ep.active).abs() < 1e-6 * ep.passive);
        assert!((g.k(-1.0, fast) - ep.passive).abs() < 1e-6 * ep.passive);
        // Rounding noise in Δu gives the mean, not a jump.
        assert!((g.k(1e-15, fast) - mean).abs() < 1e-6 * ep.passive);
        assert!((g.k(-1e-15, fast) - mean).abs() < 1e-6 * ep.passive);
        // At rest: K_act, whatever Δu; at |u| = u_r, halfway to the switch.
        assert_eq!(g.k(-1.0, 0.0), ep.active);
        assert!((g.k(-1.0, 1.0) - (ep.active + ep.passive) / 2.0).abs() < 1e-6);
        assert!((g.k(0.0, fast) - mean).abs() < 1e-6);
        assert!(g.with_delta(-1.0).is_err());
        assert!(g.with_rest_speed(-1.0).is_err());
        let sharp = g.with_rest_speed(0.0).unwrap();
        assert!((sharp.k(1.0, 1e-12) - ep.active).abs() < 1e-6);
        assert_eq!(g.k_max(), ep.passive);
        assert_eq!(EarthPressureLaw::<f64>::k(&Water, -3.0, 1.0), 1.0);
    }

    /// Bounds of a range and the values just inside them, as f64.
    fn edges(r: &limits::Range) -> [f64; 4] {
        let inside = |v: f64, towards: f64| v + (towards - v) * 1e-6;
        [r.lo, inside(r.lo, r.hi), inside(r.hi, r.lo), r.hi]
    }

    /// K for every k_delta and k_rest_speed at and near their bounds, Δu from 0 (the resting
    /// mass) through the rounding noise to ±2e4 m/s (two cells at the speed limit) and speeds from
    /// rest to the speed limit: finite and between K_act and K_pas in the scalar `T`, as eq. (41)
    /// bounds it, for every value the ranges let through.
    fn switch_is_finite_over_its_ranges<T: Real>() {
        let d = core::f64::consts::PI / 180.0;
        let base = Granular::<T>::from_angles(T::from_f64(34.0 * d), T::from_f64(28.0 * d))
            .expect("valid angles");
        let ep = base.coefficients();
        let (lo, hi) = (ep.active.min(ep.passive), ep.active.max(ep.passive));
        let slack = T::from_f64(1e-3) * hi;
        let mut checked = 0;
        for delta in edges(&limits::K_DELTA) {
            for rest in edges(&limits::K_REST_SPEED) {
                let g = base
                    .with_delta(T::from_f64(delta))
                    .and_then(|g| g.with_rest_speed(T::from_f64(rest)));
                // The open bound is refused; every other value is in the law.
                let Ok(g) = g else {
                    assert!(
                        !limits::K_DELTA.contains(T::from_f64(delta))
                            || !limits::K_REST_SPEED.contains(T::from_f64(rest)),
                        "{delta} {rest} refused"
                    );
                    continue;
                };
                for du in [0.0, 1e-30, -1e-30, 1e-7, -1e-3, 1.0, -2e4, 2e4] {
                    for speed in [0.0, 1e-20, 1e-3, 1.0, 1e4] {
                        let k = g.k(T::from_f64(du), T::from_f64(speed * speed));
                        assert!(
                            k.is_finite() && k >= lo - slack && k <= hi + slack,
                            "{}: K = {} at k_delta {delta}, k_rest_speed {rest}, du {du}, |u| {speed}",
                            T::NAME,
                            k.to_f64()
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 4 * 4 * 8 * 5);
    }

    #[test]
    fn the_switch_is_finite_over_the_ranges_of_its_parameters() {
        switch_is_finite_over_its_ranges::<f64>();
        switch_is_finite_over_its_ranges::<f32>();
        #[cfg(feature = "fixed-point")]
        switch_is_finite_over_its_ranges::<crate::scalar::Fx32>();
        // The value of the issue, inside the old (0, 100] and 0/0 at Δu = 0: refused, naming it.
        let g = Granular::<f64>::from_angles(0.6, 0.5).expect("valid angles");
        assert!(matches!(
            g.with_delta(1e-170),
            Err(Error::InvalidParameter {
                name: "k_delta",
                ..
            })
        ));
        assert!(g.with_delta(1e-4).is_ok());
    }
}
