//! The physics of a scene ([`Physics`]): gravity, the earth-pressure law ([`super::earth`]), the
//! friction law ([`super::friction`]) and the dry threshold, each law a type chosen at compile
//! time; and the basal normal stress the friction presses with.

use super::cell::Cell;
use super::earth::EarthPressureLaw;
use super::friction::FrictionLaw;
use crate::{Error, Real, limits};

/// The physics of a scene: gravity, earth pressure, friction and the dry threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physics<T, E, F> {
    g: T,
    earth: E,
    friction: F,
    h_dry: T,
}

impl<T: Real, E: EarthPressureLaw<T>, F: FrictionLaw<T>> Physics<T, E, F> {
    /// Gravity `g` (m/s²), the two laws, and the depth `h_dry` (m) below which a cell is dry: it
    /// keeps its mass but carries no velocity.
    pub fn new(g: T, earth: E, friction: F, h_dry: T) -> Result<Self, Error> {
        limits::G.check("g", g)?;
        limits::H_DRY.check("h_dry", h_dry)?;
        Ok(Physics {
            g,
            earth,
            friction,
            h_dry,
        })
    }

    /// The same physics with the friction law `friction` (a law wrapped, as in
    /// [`super::Entraining`]).
    pub fn with_friction<F2: FrictionLaw<T>>(self, friction: F2) -> Physics<T, E, F2> {
        Physics {
            g: self.g,
            earth: self.earth,
            friction,
            h_dry: self.h_dry,
        }
    }

    /// Gravity (m/s²).
    #[inline]
    pub fn g(&self) -> T {
        self.g
    }
    /// The earth pressure law.
    #[inline]
    pub fn earth(&self) -> &E {
        &self.earth
    }
    /// The friction law.
    #[inline]
    pub fn friction(&self) -> &F {
        &self.friction
    }
    /// The dry threshold (m).
    #[inline]
    pub fn h_dry(&self) -> T {
        self.h_dry
    }

    /// Bed pressure head (τ_zz)_b/(ρ g) of a cell (m): hydrostatic, h.
    #[inline]
    pub fn bed_pressure_head(&self, c: &Cell<T>) -> T {
        c.h
    }

    /// Bed pressure (τ_zz)_b/ρ of a cell (m²/s²) with the nonhydrostatic part `p_nh` (m²/s²,
    /// [`super::nh`]): p_b = g h + p_nh, eq. (32) at the bed. Clamped at 0: a bed pressure below
    /// zero would be a tension the grains (or the water, short of cavitation) cannot carry, and
    /// the Coulomb friction it sets must not change sign. With p_nh = 0 it is g h exactly.
    #[inline]
    pub fn bed_pressure(&self, c: &Cell<T>, p_nh: T) -> T {
        (self.g * self.bed_pressure_head(c) + p_nh).max(T::ZERO)
    }
}
