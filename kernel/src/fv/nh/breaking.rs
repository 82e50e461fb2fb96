//! Wave breaking: where a front is breaking the depth-averaged dispersive theory does not hold
//! (the surface overturns into a roller), and a hybrid model makes the cells there hydrostatic
//! (D = 0) so that the front becomes a shock of the finite-volume step, which dissipates the
//! bore's energy as Saint-Venant's jump does (Tonelli & Petti 2009; Tissier et al. 2012; Kazolea
//! et al. 2014, the hybrid criteria of their §4).
//!
//! # The criterion
//!
//! Along each line through a cell (x and y), over the window of cells within
//! [`BREAK_REACH_DEPTHS`] depths of it ([`Breaking::reach`]), the cell is breaking where both
//! hold:
//!
//! * **initiation, a steep compressive front**: between two neighbouring wet cells p, p + 1 of
//!   the window the surface slope |∂η/∂n| = |η_{p+1} − η_p|/Δn exceeds `slope` (the
//!   surface-slope criterion of Kazolea et al. 2014, and of the `breaking` parameter of
//!   Basilisk's Green-Naghdi solver, Popinet 2015) where the flow is compressed, u_n,p >
//!   u_n,p+1 (Lax's condition: across a shock of either family of the shallow-water equations
//!   the velocity falls in the direction of n). A steep drawdown, the supercritical side of a
//!   steady transcritical flow over a hump or a rarefaction, accelerates the flow and does not
//!   break; and
//! * **a bore strong enough to break**: the window's bore Froude number, from the
//!   Rankine-Hugoniot relation of a jump from the depth h₁ under the window's lowest surface
//!   η_lo up by its height η_hi − η_lo, r = (h₁ + η_hi − η_lo)/h₁,
//!
//!   ```text
//!   F_b² = r (r + 1)/2                (Bélanger's h₂/h₁ = (√(1 + 8 F_b²) − 1)/2, inverted)
//!   ```
//!
//!   exceeds `froude` (the termination of Tissier et al. 2012: a bore weaker than F_b ≈ 1.3 is
//!   undular and stops breaking; Chanson 2010, J. Hydraul. Eng. 136(11), finds the undulations'
//!   amplitude and steepness largest at F ≈ 1.3-1.4, where the first crest starts to break).
//!
//! The window is the cell's neighbourhood: every cell within the reach of a steep pair of
//! a strong enough jump is hydrostatic. The criterion reads the stage's state only (no memory
//! between steps): a broken front is a shock a couple of cells wide, so it stays steep and stays
//! broken while the jump across it is stronger than `froude`; a weaker one (an undular bore
//! started as a shock) gets the correction back and disperses into undulations. An undular
//! front is smooth: the lead wave of an undular bore of strength r tends to the solitary wave
//! of height a = 2 (r − 1) h₁ (Gurevich & Pitaevskii's modulation solution of KdV), of largest
//! slope (4/3^{3/2}) κ a with κ² = 3 a/(4 h₁² (h₁ + a)) (Serre's solitary wave): 0.22 at
//! Favre's (1935) limit of undular bores r = 1.28 (F_b = 1.21), 0.44 at F_b = 1.35. The
//! default slope 0.3 lies between: a front that steepens beyond an undular bore's breaks.
//!
//! # Known limits
//!
//! * The slope of a numerical shock is about (η_hi − η_lo)/(2 Δn): on grids coarser than about
//!   Δn ≈ (η_hi − η_lo)/(2 `slope`) a shock is not steep enough to be detected and the correction
//!   stays on across it.
//! * Without memory the criterion does not follow a roller behind the front (Kazolea et al.'s
//!   marked region); behind the window the correction is on.

use crate::{Error, Real, limits};

/// The half-width of the window in depths of its cell: 2 h. The correction couples a cell to
/// its neighbours over the length h/√α (flat bed: a − (h²/α) ∂²a = a_h), so that where the
/// window ends the shock's hydrostatic acceleration, the boundary value of the cells switched on
/// behind it, is e^(−2√3) ≈ 3 % of its size. With a window of 4 cells at Δx = h/10 the
/// correction behind it, driven by the shock's acceleration, made a hump that outran the bore at
/// F_b = 1.35 (a solitary wave behind a bore is faster than the bore) and turned it undular.
pub const BREAK_REACH_DEPTHS: u32 = 2;

/// The fewest cells of the window's half-width: a shock of the finite-volume step is two to
/// four cells wide.
pub const BREAK_REACH_MIN: usize = 4;

/// The most cells of the window's half-width (what bounds the criterion's cost on grids much
/// finer than the depth).
pub const BREAK_REACH_MAX: usize = 32;

/// The default initiation slope |∂η/∂n| (–): above the largest slope of the lead wave of an
/// undular bore at Favre's limit (0.22; module documentation), below that at F_b = 1.35 (0.44).
pub const DEFAULT_BREAK_SLOPE: f64 = 0.3;

/// The default bore Froude number below which a front does not break (Tissier et al. 2012).
pub const DEFAULT_BREAK_FROUDE: f64 = 1.3;

/// The breaking criterion of the module documentation: a front breaks where the surface is
/// steeper than `slope` and the bore Froude number of the jump exceeds `froude`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Breaking<T> {
    slope: T,
    froude: T,
}

impl<T: Real> Default for Breaking<T> {
    fn default() -> Self {
        Breaking {
            slope: T::from_f64(DEFAULT_BREAK_SLOPE),
            froude: T::from_f64(DEFAULT_BREAK_FROUDE),
        }
    }
}

impl<T: Real> Breaking<T> {
    /// The criterion with the initiation slope |∂η/∂n| (–, in [`limits::BREAK_SLOPE`]) and the
    /// bore Froude number (–, in [`limits::BREAK_FROUDE`]).
    pub fn new(slope: T, froude: T) -> Result<Self, Error> {
        Ok(Breaking {
            slope: limits::BREAK_SLOPE.check("nh_break_slope", slope)?,
            froude: limits::BREAK_FROUDE.check("nh_break_froude", froude)?,
        })
    }

    /// The initiation slope.
    pub fn slope(&self) -> T {
        self.slope
    }

    /// The bore Froude number.
    pub fn froude(&self) -> T {
        self.froude
    }

    /// The window's half-width (cells) at a cell of depth `h` (m) on a line of spacing `dn` (m):
    /// [`BREAK_REACH_DEPTHS`] h/Δn rounded up, at least [`BREAK_REACH_MIN`], at most
    /// [`BREAK_REACH_MAX`].
    pub fn reach(h: T, dn: T) -> usize {
        let cells = (T::from_u32(BREAK_REACH_DEPTHS) * h / dn).to_f64();
        // Rounded up without `ceil` (no libm on the device); `as` saturates (NaN is not below
        // the bound: the largest window).
        let cells = if cells < BREAK_REACH_MAX as f64 {
            let whole = cells as usize;
            if (whole as f64) < cells {
                whole + 1
            } else {
                whole
            }
        } else {
            BREAK_REACH_MAX
        };
        // At most BREAK_REACH_MAX already: below it, rounded up.
        cells.max(BREAK_REACH_MIN)
    }

    /// Whether the front along one line through a cell is breaking: `sample(k)`, k in
    /// 0..=2 `reach`, is the surface elevation η (m), the depth h (m) and the velocity along
    /// the line u_n (m/s) of the line's cell k − `reach` away from the cell, `None` beyond the
    /// grid or where the cell is dry; `dn` (m) is the spacing along the line.
    ///
    /// `surface(k)` is the η of `sample(k)` alone (the same `None`s): the window is first
    /// scanned for a pair of wet neighbours whose rise exceeds the slope, reading only the
    /// surface, and the velocities and the jump's Froude number are read only where there is
    /// one, which is rare; the answer is that of the whole scan.
    pub fn breaks(
        &self,
        reach: usize,
        surface: impl Fn(usize) -> Option<T>,
        sample: impl Fn(usize) -> Option<(T, T, T)>,
        dn: T,
    ) -> bool {
        let rise = self.slope * dn;
        let n = 2 * reach.min(BREAK_REACH_MAX);
        let mut prev: Option<T> = None;
        let mut candidate = false;
        for k in 0..=n {
            let eta = surface(k);
            if let (Some(a), Some(b)) = (prev, eta)
                && (b - a).abs() > rise
            {
                candidate = true;
                break;
            }
            prev = eta;
        }
        candidate && self.breaks_scanned(reach, sample, dn)
    }

    /// [`Self::breaks`] by the whole scan of the window.
    fn breaks_scanned(
        &self,
        reach: usize,
        sample: impl Fn(usize) -> Option<(T, T, T)>,
        dn: T,
    ) -> bool {
        let mut prev: Option<(T, T)> = None;
        let mut steep = false;
        let mut lo: Option<(T, T)> = None;
        let mut hi: Option<T> = None;
        let rise = self.slope * dn;
        for k in 0..=2 * reach.min(BREAK_REACH_MAX) {
            let Some((eta, h, u)) = sample(k) else {
                prev = None;
                continue;
            };
            if let Some((eta_p, u_p)) = prev {
                steep |= (eta - eta_p).abs() > rise && u_p > u;
            }
            prev = Some((eta, u));
            lo = match lo {
                Some(l) if l.0 <= eta => Some(l),
                _ => Some((eta, h)),
            };
            hi = Some(hi.map_or(eta, |m| m.max(eta)));
        }
        match (steep, lo, hi) {
            (true, Some((eta_lo, h1)), Some(eta_hi)) if h1 > T::ZERO => {
                let r = (h1 + eta_hi - eta_lo) / h1;
                r * (r + T::ONE) > T::from_u32(2) * self.froude * self.froude
            }
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    const R: usize = BREAK_REACH_MIN;

    /// [`Breaking::breaks`] with the surface read from the samples.
    fn via(
        b: &Breaking<f64>,
        r: usize,
        sample: impl Fn(usize) -> Option<(f64, f64, f64)>,
        dn: f64,
    ) -> bool {
        b.breaks(r, |k| sample(k).map(|s| s.0), &sample, dn)
    }

    /// The surface-first scan answers as the whole scan of the window, on windows of random
    /// depths, velocities and dry cells (a fixed linear congruential sequence).
    #[test]
    fn the_surface_first_scan_is_the_whole_scan() {
        let b = Breaking::<f64>::default();
        let mut x: u64 = 12345;
        let mut next = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut agree, mut broke) = (0, 0);
        for _ in 0..20_000 {
            let scale = 0.05 + next();
            let window: [Option<(f64, f64, f64)>; 2 * R + 1] = core::array::from_fn(|_| {
                let h = 1.0 + scale * next();
                (next() > 0.05).then(|| (h, h, 2.0 * next() - 1.0))
            });
            let sample = |k: usize| window.get(k).copied().flatten();
            let lazy = via(&b, R, sample, 0.1);
            assert_eq!(lazy, b.breaks_scanned(R, sample, 0.1), "{window:?}");
            agree += 1;
            broke += usize::from(lazy);
        }
        // Both answers occur.
        assert!(
            broke > 100 && broke < agree - 100,
            "{broke} of {agree} break"
        );
    }

    /// A line of depths `h` (flat bed at 0) around the cell, `None` where `h` is 0, the water
    /// at rest where it is deepest and flowing towards the deep side at (h_max − h) m/s
    /// elsewhere: compressed, a bore moving towards the shallow side.
    fn line(h: [f64; 2 * R + 1]) -> impl Fn(usize) -> Option<(f64, f64, f64)> {
        let top = h.iter().copied().fold(0.0, f64::max);
        let towards = if h.first() > h.last() { -1.0 } else { 1.0 };
        move |k| {
            h.get(k)
                .copied()
                .filter(|&x| x > 0.0)
                .map(|x| (x, x, (top - x) * towards))
        }
    }

    /// A jump from 1 m to `r` m between the window's cells `at` and `at + 1`.
    fn jump(r: f64, at: usize) -> [f64; 2 * R + 1] {
        core::array::from_fn(|k| if k <= at { r } else { 1.0 })
    }

    #[test]
    fn a_sharp_jump_breaks_above_the_bore_froude_number_only() {
        let b = Breaking::<f64>::default();
        // Bélanger: F_b = 1.3 at r = (√(1 + 8·1.69) − 1)/2 = 1.3909.
        let r_c = ((1.0 + 8.0 * 1.69_f64).sqrt() - 1.0) / 2.0;
        assert!(via(&b, R, line(jump(r_c + 1e-3, 3)), 0.1));
        assert!(!via(&b, R, line(jump(r_c - 1e-3, 3)), 0.1));
        // Anywhere in the window: the neighbourhood of the jump is hydrostatic.
        for at in 0..2 * R {
            assert!(via(&b, R, line(jump(1.5, at)), 0.1), "jump at {at}");
        }
    }

    #[test]
    fn a_smooth_front_or_a_gap_does_not_break() {
        let b = Breaking::<f64>::default();
        // A rise of 0.5 m over the window, 0.0625 m per cell of 0.25 m: slope 0.25 < 0.3.
        let ramp: [f64; 2 * R + 1] = core::array::from_fn(|k| 1.5 - 0.0625 * k.min(8) as f64);
        assert!(!via(&b, R, line(ramp), 0.25));
        // The same at 0.2 m cells: slope 0.3125 > 0.3.
        assert!(via(&b, R, line(ramp), 0.2));
        // A dry cell between two depths is no slope.
        let mut gap = jump(1.5, 3);
        gap[4] = 0.0;
        assert!(!via(&b, R, line(gap), 0.1));
        // Outside the grid everywhere.
        assert!(!via(&b, R, |_| None::<(f64, f64, f64)>, 0.1));
        // The same jump expanding (the velocity rising across it): a drawdown, no bore.
        let jump = line(jump(1.5, 3));
        assert!(!via(&b, R, |k| jump(k).map(|(e, h, u)| (e, h, -u)), 0.1));
    }

    #[test]
    fn the_window_is_two_depths_within_its_bounds() {
        assert_eq!(Breaking::<f64>::reach(1.0, 0.125), 16);
        assert_eq!(Breaking::<f64>::reach(1.0, 1.0), BREAK_REACH_MIN);
        assert_eq!(Breaking::<f64>::reach(100.0, 0.1), BREAK_REACH_MAX);
        assert_eq!(Breaking::<f64>::reach(f64::NAN, 0.1), BREAK_REACH_MAX);
        assert_eq!(Breaking::<f64>::reach(f64::INFINITY, 0.1), BREAK_REACH_MAX);
    }

    #[test]
    fn parameters_are_checked() {
        assert!(Breaking::new(0.3, 1.3).is_ok());
        assert!(Breaking::new(0.0, 1.3).is_err());
        assert!(Breaking::new(0.3, 0.99).is_err());
        assert!(Breaking::new(f64::NAN, 1.3).is_err());
        assert!(Breaking::new(0.3, 1001.0).is_err());
    }
}
