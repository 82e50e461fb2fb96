//! Bed shapes: z_b(x) for the steady 1-D problems, with the first two derivatives the
//! Boussinesq terms need (z_bx in the source of eq. 74, z_bxx in the momentum function and in the
//! bed pressure, eqs. 74-75), and the 2-D Gaussian bump of the unsteady scenes ([`Bump`]).

use crate::{Error, Real, limits};

/// Elevation and derivatives of the bed at one abscissa.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BedPoint<T> {
    /// z_b (m).
    pub zb: T,
    /// ∂z_b/∂x (–).
    pub zbx: T,
    /// ∂²z_b/∂x² (1/m).
    pub zbxx: T,
}

/// A bed profile z_b(x).
pub trait Bed<T: Real> {
    /// z_b and its derivatives at `x` (m).
    fn at(&self, x: T) -> BedPoint<T>;
    /// Abscissa of the crest (the highest point), where a transcritical flow is critical in the
    /// hydrostatic limit (m).
    fn crest(&self) -> T;
}

/// Amplitude of the Sivakumaran et al. (1983) hump (m).
pub const SIVAKUMARAN_AMPLITUDE: f64 = 0.20;
/// Width σ of the Sivakumaran et al. (1983) hump (m).
pub const SIVAKUMARAN_SIGMA: f64 = 0.24;

/// The Gaussian hump of eq. (73), z_b = a exp(−b x²), written with b = 1/(2σ²):
/// z_b = a exp(−½ (x/σ)²). Sivakumaran et al. (1983): a = 0.20 m, σ = 0.24 m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussianHump<T> {
    amplitude: T,
    sigma: T,
}

impl<T: Real> GaussianHump<T> {
    /// Amplitude `a` (m) and width `sigma` (m), in [`limits::AMPLITUDE`] and [`limits::SIGMA`].
    pub fn new(amplitude: T, sigma: T) -> Result<Self, Error> {
        limits::AMPLITUDE.check("amplitude", amplitude)?;
        limits::SIGMA.check("sigma", sigma)?;
        Ok(GaussianHump { amplitude, sigma })
    }

    /// The hump of Sivakumaran et al. (1983): a = 0.20 m, σ = 0.24 m.
    pub fn sivakumaran() -> Self {
        GaussianHump {
            amplitude: T::from_f64(SIVAKUMARAN_AMPLITUDE),
            sigma: T::from_f64(SIVAKUMARAN_SIGMA),
        }
    }

    /// Amplitude a (m).
    pub fn amplitude(&self) -> T {
        self.amplitude
    }

    /// Width σ (m).
    pub fn sigma(&self) -> T {
        self.sigma
    }
}

impl<T: Real> Bed<T> for GaussianHump<T> {
    fn at(&self, x: T) -> BedPoint<T> {
        let s = x / self.sigma;
        let inv_s2 = T::ONE / self.sigma.sq();
        let zb = self.amplitude * (-(s.sq()) / T::from_u32(2)).exp();
        // Far from the hump exp underflows to 0 while (x/σ)² may overflow: the bed is flat there.
        if !(zb > T::ZERO) || !s.sq().is_finite() {
            return BedPoint::default();
        }
        BedPoint {
            zb,
            zbx: -x * inv_s2 * zb,
            zbxx: (s.sq() - T::ONE) * inv_s2 * zb,
        }
    }

    fn crest(&self) -> T {
        T::ZERO
    }
}

/// A Gaussian bump on a 2-D bed, z = height · exp(−r²/(2 radius²)) with r the distance from
/// its centre (x, y): the bumps of the unsteady scenes (islands in a lake, an obstacle in a
/// dam-break's path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bump<T> {
    x: T,
    y: T,
    height: T,
    radius: T,
}

impl<T: Real> Bump<T> {
    /// The bump centred at (`x`, `y`) (m, in [`limits::X`]) of `height` (m, in
    /// [`limits::ELEVATION`], negative for a hollow) and `radius` (m, in [`limits::DX`]).
    pub fn new(x: T, y: T, height: T, radius: T) -> Result<Self, Error> {
        limits::X.check("x", x)?;
        limits::X.check("y", y)?;
        limits::ELEVATION.check("height", height)?;
        limits::DX.check("radius", radius)?;
        Ok(Bump {
            x,
            y,
            height,
            radius,
        })
    }

    /// The bump's elevation at (`x`, `y`) (m).
    pub fn at(&self, x: T, y: T) -> T {
        let r2 = (x - self.x).sq() + (y - self.y).sq();
        self.height * (-r2 / (T::from_u32(2) * self.radius * self.radius)).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let b = GaussianHump::<f64>::sivakumaran();
        for &x in &[-0.7, -0.24, -0.05, 0.0, 0.13, 0.5] {
            let d = 1e-5;
            let (m, p, c) = (b.at(x - d), b.at(x + d), b.at(x));
            assert!(((p.zb - m.zb) / (2.0 * d) - c.zbx).abs() < 1e-8);
            assert!(((p.zbx - m.zbx) / (2.0 * d) - c.zbxx).abs() < 1e-7);
        }
        assert_eq!(b.at(0.0).zb, 0.2);
        assert!(GaussianHump::new(0.2, 0.0).is_err());
        assert!(GaussianHump::new(-0.1, 0.2).is_err());
    }

    #[test]
    fn a_bump_is_radial_with_its_height_at_the_centre() {
        let b = Bump::new(1.0_f64, -2.0, 0.5, 0.3).unwrap();
        assert_eq!(b.at(1.0, -2.0), 0.5);
        // exp(−1/2) one radius away, in every direction.
        let e = 0.5 * libm::exp(-0.5);
        for (dx, dy) in [
            (0.3, 0.0),
            (0.0, -0.3),
            (0.3 / 2f64.sqrt(), 0.3 / 2f64.sqrt()),
        ] {
            assert!((b.at(1.0 + dx, -2.0 + dy) - e).abs() < 1e-15);
        }
        assert!(Bump::new(0.0, 0.0, 1.0, 0.0).is_err());
        assert!(Bump::new(f64::NAN, 0.0, 1.0, 1.0).is_err());
    }
}
