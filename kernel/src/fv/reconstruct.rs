//! Reconstruction of face values from cell averages: first order, and MUSCL with a slope limiter.
//!
//! MUSCL (van Leer 1979) gives cell b a linear profile with slope σ limited from the one-sided
//! differences Δ⁻ = b − a and Δ⁺ = c − b, and evaluates it at the faces: b ∓ σ/2. The limiters are
//! TVD (Sweby's region), so a face value stays between the neighbouring averages: depths stay
//! non-negative, and a side whose difference is zero (a flat lake, a dry neighbour) gets no slope.
//! One limiter per type:
//!
//! ```text
//! minmod    σ = sgn · min(|Δ⁻|, |Δ⁺|)                              (most diffusive)
//! van Leer  σ = 2 Δ⁻ Δ⁺ / (Δ⁻ + Δ⁺)
//! superbee  σ = sgn · max(min(2|Δ⁻|, |Δ⁺|), min(|Δ⁻|, 2|Δ⁺|))       (most compressive)
//! generalised minmod  σ = minmod(θ Δ⁻, (Δ⁻ + Δ⁺)/2, θ Δ⁺),  θ = 1.3
//! ```
//!
//! all zero where Δ⁻ Δ⁺ ≤ 0 (an extremum).

use crate::Real;
use core::fmt::Debug;

/// A slope limiter: σ from the one-sided differences.
pub trait Limiter<T: Real>: Copy + Debug + PartialEq + Send + Sync {
    /// Name for reports.
    fn name(&self) -> &'static str;
    /// The limited slope (per cell) from Δ⁻ = b − a and Δ⁺ = c − b.
    fn slope(&self, dl: T, dr: T) -> T;
    /// Whether the limiter is replaced by minmod at a shoreline ([`Reconstruction::faces_at_shore`]).
    const MINMOD_AT_SHORE: bool = false;
}

/// minmod.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Minmod;

/// van Leer's harmonic limiter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct VanLeer;

/// Roe's superbee.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Superbee;

/// The generalised minmod limiter of van Leer (1979) with θ = [`GeneralizedMinmod::THETA`]:
/// the central slope, limited to θ times either one-sided one. θ = 1 is minmod's bound and
/// θ = 2 the monotonised central limiter; 1.3 is the value Basilisk's shallow-water and
/// Green-Naghdi solvers use by default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GeneralizedMinmod;

impl GeneralizedMinmod {
    /// θ.
    pub const THETA: f64 = 1.3;
}

impl<T: Real> Limiter<T> for Minmod {
    fn name(&self) -> &'static str {
        "minmod"
    }
    #[inline]
    fn slope(&self, dl: T, dr: T) -> T {
        if !(dl * dr > T::ZERO) {
            T::ZERO
        } else if dl > T::ZERO {
            dl.min(dr)
        } else {
            dl.max(dr)
        }
    }
}

impl<T: Real> Limiter<T> for VanLeer {
    fn name(&self) -> &'static str {
        "van-leer"
    }
    #[inline]
    fn slope(&self, dl: T, dr: T) -> T {
        if !(dl * dr > T::ZERO) {
            T::ZERO
        } else {
            T::from_u32(2) * dl * dr / (dl + dr)
        }
    }
}

/// Superbee steepens the thin film ahead of a moving shoreline into a front of its own: in
/// Thacker's bowl (`tests/tests/shoreline.rs`) films of 1e-8 to 1e-3 m reached 24 m/s against
/// the exact 0.5 m/s, the time step fell 17 times, and on 400 cells the L1 error grew 35 times
/// above minmod's. At a shoreline it is minmod.
impl<T: Real> Limiter<T> for Superbee {
    const MINMOD_AT_SHORE: bool = true;
    fn name(&self) -> &'static str {
        "superbee"
    }
    #[inline]
    fn slope(&self, dl: T, dr: T) -> T {
        if !(dl * dr > T::ZERO) {
            return T::ZERO;
        }
        let two = T::from_u32(2);
        let (a, b) = (dl.abs(), dr.abs());
        let s = (two * a).min(b).max(a.min(two * b));
        if dl > T::ZERO { s } else { -s }
    }
}

impl<T: Real> Limiter<T> for GeneralizedMinmod {
    fn name(&self) -> &'static str {
        "generalized-minmod"
    }
    #[inline]
    fn slope(&self, dl: T, dr: T) -> T {
        if !(dl * dr > T::ZERO) {
            return T::ZERO;
        }
        let theta = T::from_f64(Self::THETA);
        let (a, b) = (dl.abs(), dr.abs());
        let s = (theta * a).min(theta * b).min((a + b) / T::from_u32(2));
        if dl > T::ZERO { s } else { -s }
    }
}

/// How face values are obtained from cell averages.
pub trait Reconstruction<T: Real>: Copy + Debug + PartialEq + Send + Sync {
    /// Name for reports.
    fn name(&self) -> &'static str;
    /// Formal order in space (1 or 2).
    fn order(&self) -> u32;
    /// The values of cell `b` at its left and right faces, from its neighbours `a` and `c`.
    fn faces(&self, a: T, b: T, c: T) -> (T, T);
    /// [`Self::faces`] of four quantities of one cell at once (what a cell's stencil makes of
    /// its surface, depth and velocities): one dispatch where the reconstruction is chosen at
    /// run time.
    #[inline(always)]
    fn faces4(&self, a: [T; 4], b: [T; 4], c: [T; 4]) -> [(T, T); 4] {
        let ([a0, a1, a2, a3], [b0, b1, b2, b3], [c0, c1, c2, c3]) = (a, b, c);
        [
            self.faces(a0, b0, c0),
            self.faces(a1, b1, c1),
            self.faces(a2, b2, c2),
            self.faces(a3, b3, c3),
        ]
    }
    /// Whether [`Self::faces_at_shore`] differs from [`Self::faces`].
    const SHORE_DIFFERS: bool = false;
    /// Whether the reconstruction may be second order (its face values not the averages).
    const ORDER2: bool = true;
    /// [`Self::SHORE_DIFFERS`] of this value: a reconstruction chosen at run time knows what
    /// its type cannot (only superbee is replaced at a shoreline), and a face skips the
    /// shoreline test where it changes nothing.
    #[inline]
    fn shore_differs(&self) -> bool {
        Self::SHORE_DIFFERS
    }
    /// [`Self::ORDER2`] of this value.
    #[inline]
    fn order2(&self) -> bool {
        Self::ORDER2
    }
    /// The same at a face of a shoreline (a face whose stencil holds a cell less than
    /// [`SHORE_RATIO`] as deep as its deepest, `super::ops`): a limiter that steepens thin films
    /// is replaced there.
    fn faces_at_shore(&self, a: T, b: T, c: T) -> (T, T) {
        self.faces(a, b, c)
    }
}

/// A face is at a shoreline where a cell of its stencil is less than this fraction of the
/// stencil's deepest cell deep.
pub const SHORE_RATIO: f64 = 0.1;

/// First order: the face value is the cell average (Godunov). A step of a first-order scheme
/// is one forward-Euler stage (`super::step`, the module documentation: Godunov's scheme).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FirstOrder;

impl<T: Real> Reconstruction<T> for FirstOrder {
    const ORDER2: bool = false;
    fn name(&self) -> &'static str {
        "first-order"
    }
    fn order(&self) -> u32 {
        1
    }
    #[inline]
    fn faces(&self, _a: T, b: T, _c: T) -> (T, T) {
        (b, b)
    }
}

/// MUSCL: linear reconstruction with the limiter `L`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Muscl<L>(pub L);

impl<T: Real, L: Limiter<T>> Reconstruction<T> for Muscl<L> {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn order(&self) -> u32 {
        2
    }
    #[inline]
    fn faces(&self, a: T, b: T, c: T) -> (T, T) {
        let half = self.0.slope(b - a, c - b) / T::from_u32(2);
        (b - half, b + half)
    }
    const SHORE_DIFFERS: bool = L::MINMOD_AT_SHORE;
    #[inline]
    fn faces_at_shore(&self, a: T, b: T, c: T) -> (T, T) {
        if L::MINMOD_AT_SHORE {
            Muscl(Minmod).faces(a, b, c)
        } else {
            self.faces(a, b, c)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounded<L: Limiter<f64>>(l: L) {
        // TVD: face values stay between the neighbours; extrema get no slope.
        let cases = [
            (0.0, 1.0, 3.0),
            (3.0, 1.0, 0.0),
            (1.0, 2.0, 2.5),
            (0.0, 1.0, 0.5),
        ];
        for (a, b, c) in cases {
            let (l_, r_) = Muscl(l).faces(a, b, c);
            let (lo, hi) = (a.min(c).min(b), a.max(c).max(b));
            assert!(
                l_ >= lo && l_ <= hi && r_ >= lo && r_ <= hi,
                "{a} {b} {c}: {l_} {r_}"
            );
        }
        assert_eq!(Muscl(l).faces(0.0, 1.0, 0.5), (1.0, 1.0));
        assert_eq!(Muscl(l).faces(1.0, 1.0, 5.0), (1.0, 1.0));
    }

    #[test]
    fn limiters_are_tvd_and_ordered() {
        bounded(Minmod);
        bounded(VanLeer);
        bounded(Superbee);
        bounded(GeneralizedMinmod);
        // θ = 1.3 on Δ⁻ = 1, Δ⁺ = 3: min(1.3, 2, 3.9); on 1, 1.2 the central 1.1.
        assert_eq!(Limiter::<f64>::slope(&GeneralizedMinmod, 1.0, 3.0), 1.3);
        assert!((Limiter::<f64>::slope(&GeneralizedMinmod, -1.0, -1.2) + 1.1).abs() < 1e-15);
        // On Δ⁻ = 1, Δ⁺ = 3: minmod 1, van Leer 1.5, superbee 2.
        assert_eq!(Limiter::<f64>::slope(&Minmod, 1.0, 3.0), 1.0);
        assert_eq!(Limiter::<f64>::slope(&VanLeer, 1.0, 3.0), 1.5);
        assert_eq!(Limiter::<f64>::slope(&Superbee, 1.0, 3.0), 2.0);
        assert_eq!(Limiter::<f64>::slope(&Superbee, -1.0, -3.0), -2.0);
        // Linear data is reconstructed exactly by every limiter.
        for s in [
            Limiter::<f64>::slope(&Minmod, 2.0, 2.0),
            Limiter::<f64>::slope(&VanLeer, 2.0, 2.0),
            Limiter::<f64>::slope(&Superbee, 2.0, 2.0),
            Limiter::<f64>::slope(&GeneralizedMinmod, 2.0, 2.0),
        ] {
            assert_eq!(s, 2.0);
        }
    }
}
