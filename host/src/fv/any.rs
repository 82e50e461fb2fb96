//! Run-time choices of the scheme and the physics, as enums implementing the kernel's traits.

use serde::{Deserialize, Serialize};
use talus_kernel::Real;
use talus_kernel::fv::{
    ConstantK, Coulomb, EarthPressureLaw, FirstOrder, FrictionLaw, Granular, Hll, Hllc, Minmod,
    Muscl, Reconstruction, Riemann, Side, Superbee, VanLeer, Water,
};

/// Which approximate Riemann solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AnyRiemann {
    /// HLL.
    Hll,
    /// HLLC (default: it keeps shear layers sharp at the same cost).
    #[default]
    Hllc,
}

impl<T: Real> Riemann<T> for AnyRiemann {
    fn name(&self) -> &'static str {
        match self {
            AnyRiemann::Hll => Riemann::<T>::name(&Hll),
            AnyRiemann::Hllc => Riemann::<T>::name(&Hllc),
        }
    }
    #[inline]
    fn flux(&self, l: &Side<T>, r: &Side<T>, g: T) -> ([T; 3], T) {
        match self {
            AnyRiemann::Hll => Hll.flux(l, r, g),
            AnyRiemann::Hllc => Hllc.flux(l, r, g),
        }
    }
}

/// Which reconstruction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AnyRecon {
    /// First order.
    FirstOrder,
    /// MUSCL with minmod (default: the most robust at fronts and over steep terrain).
    #[default]
    Minmod,
    /// MUSCL with van Leer.
    VanLeer,
    /// MUSCL with superbee.
    Superbee,
}

impl<T: Real> Reconstruction<T> for AnyRecon {
    fn name(&self) -> &'static str {
        match self {
            AnyRecon::FirstOrder => Reconstruction::<T>::name(&FirstOrder),
            AnyRecon::Minmod => Reconstruction::<T>::name(&Muscl(Minmod)),
            AnyRecon::VanLeer => Reconstruction::<T>::name(&Muscl(VanLeer)),
            AnyRecon::Superbee => Reconstruction::<T>::name(&Muscl(Superbee)),
        }
    }
    fn order(&self) -> u32 {
        match self {
            AnyRecon::FirstOrder => 1,
            _ => 2,
        }
    }
    #[inline]
    fn faces(&self, a: T, b: T, c: T) -> (T, T) {
        match self {
            AnyRecon::FirstOrder => FirstOrder.faces(a, b, c),
            AnyRecon::Minmod => Muscl(Minmod).faces(a, b, c),
            AnyRecon::VanLeer => Muscl(VanLeer).faces(a, b, c),
            AnyRecon::Superbee => Muscl(Superbee).faces(a, b, c),
        }
    }
}

/// Which earth pressure law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyEarth<T> {
    /// K = 1.
    Water,
    /// A fixed K.
    Constant(ConstantK<T>),
    /// The active/passive switch.
    Granular(Granular<T>),
}

impl<T: Real> EarthPressureLaw<T> for AnyEarth<T> {
    #[inline]
    fn k(&self, du: T, speed2: T) -> T {
        match self {
            AnyEarth::Water => Water.k(du, speed2),
            AnyEarth::Constant(c) => c.k(du, speed2),
            AnyEarth::Granular(g) => g.k(du, speed2),
        }
    }
    fn k_max(&self) -> T {
        match self {
            AnyEarth::Water => EarthPressureLaw::<T>::k_max(&Water),
            AnyEarth::Constant(c) => c.k_max(),
            AnyEarth::Granular(g) => g.k_max(),
        }
    }
}

/// Which friction law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyFriction<T> {
    /// None.
    None,
    /// Coulomb.
    Coulomb(Coulomb<T>),
}

impl<T: Real> FrictionLaw<T> for AnyFriction<T> {
    #[inline]
    fn none(&self) -> bool {
        matches!(self, AnyFriction::None)
    }
    #[inline]
    fn apply(&self, mx: T, my: T, normal: T, dt: T) -> (T, T) {
        match self {
            AnyFriction::None => (mx, my),
            AnyFriction::Coulomb(c) => c.apply(mx, my, normal, dt),
        }
    }
}
