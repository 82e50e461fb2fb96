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
//! # The cost
//!
//! The window is up to 2 [`BREAK_REACH_MAX`] + 1 cells along each line (41 at Δn = h/10), and
//! scanning it at every cell made the criterion cost as much as the rest of the Boussinesq step
//! on grids much finer than the depth. The initiation's steep pairs are therefore found once
//! per solve, by [`Breaking::steep_distances`]: for every cell its distance along x and along y
//! to the nearest steep pair (two sweeps per line, O(1) per cell), so that whether its window
//! holds one is a comparison with the reach, O(1) instead of O(window). Only where it does, which
//! is rare (near fronts), is the window scanned whole, velocities and depths with it
//! ([`Breaking::breaks`]); the answer is the whole scan's at every cell.
//!
//! # Known limits
//!
//! * The slope of a numerical shock is about (η_hi − η_lo)/(2 Δn): on grids coarser than about
//!   Δn ≈ (η_hi − η_lo)/(2 `slope`) a shock is not steep enough to be detected and the correction
//!   stays on across it.
//! * Without memory the criterion does not follow a roller behind the front (Kazolea et al.'s
//!   marked region); behind the window the correction is on.

use super::lines::pick;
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

/// The distance of a cell from a steep pair where none is within [`BREAK_REACH_MAX`] cells
/// ([`Breaking::steep_distances`]).
pub const STEEP_FAR: u32 = 255;

/// Where a cell keeps its distances [d_x, d_y] to the nearest steep pairs
/// ([`Breaking::steep_distances`]; whole numbers of cells, exact in every scalar): a pair of
/// its own, or a y row of the correction's line solver ([`super::LineRow`]), which holds no
/// system from the end of one solve to the y factoring of the next, so that pass 1 reads them
/// from there.
pub trait SteepSlot<T> {
    /// The distances.
    fn steep(&self) -> [T; 2];
    /// Sets the distances.
    fn set_steep(&mut self, d: [T; 2]);
}

impl<T: Copy> SteepSlot<T> for [T; 2] {
    #[inline]
    fn steep(&self) -> [T; 2] {
        *self
    }
    #[inline]
    fn set_steep(&mut self, d: [T; 2]) {
        *self = d;
    }
}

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

    /// Whether the front along one line through cell `c` of a line of `len` cells is breaking:
    /// `h` (m) is the cell's depth, which sets its window ([`Self::reach`]), `dn` (m) the spacing
    /// along the line, `sample(p)` the surface elevation η (m), the depth h (m) and the velocity
    /// along the line u_n (m/s) of the line's cell p, `None` where it is dry.
    ///
    /// `steep` is the cell's distance along the line to its nearest steep pair, from
    /// [`Self::steep_distances`]: the window holds a pair of wet neighbours whose rise exceeds
    /// the slope only where it is at most the reach, and only there are the velocities and the
    /// jump's Froude number read (rarely: [the cost](self#the-cost)); the answer is that of the
    /// whole scan of the window.
    pub fn breaks(
        &self,
        (c, len): (usize, usize),
        h: T,
        dn: T,
        steep: T,
        sample: impl Fn(usize) -> Option<(T, T, T)>,
    ) -> bool {
        // No reach is above BREAK_REACH_MAX: most cells, far from every steep pair, need none.
        if steep > T::from_u32(BREAK_REACH_MAX as u32) {
            return false;
        }
        let reach = Self::reach(h, dn);
        if steep > T::from_u32(reach as u32) {
            return false;
        }
        let window = |k: usize| {
            c.saturating_add(k)
                .checked_sub(reach)
                .filter(|&p| p < len)
                .and_then(&sample)
        };
        self.breaks_scanned(reach, window, dn)
    }

    /// Whether the surface between two neighbouring cells of a line, η = `a` then `b` (m,
    /// `None` where a cell is dry or beyond the grid), rises or falls by more than `rise` =
    /// `slope` Δn (m): a steep pair of the initiation test.
    #[inline(always)]
    fn is_steep(rise: T, a: Option<T>, b: Option<T>) -> bool {
        match (a, b) {
            (Some(a), Some(b)) => (b - a).abs() > rise,
            _ => false,
        }
    }

    /// The distance field of the steep pairs of an `nx` × `ny` grid of spacing (`dx`, `dy`)
    /// (m) into `out` (row-major, [d_x, d_y] per cell): `surface(i, j)` is the surface η (m) and
    /// the velocity (u, v) (m/s) of cell (i, j), `None` where it is dry. A pair of neighbours p,
    /// p + 1 along a line counts where both are wet, |η_{p+1} − η_p| > `slope` Δn and the flow
    /// converges, u_n,p > u_n,p+1 (the pairs the scan of [`Self::breaks`] counts: on a slope
    /// every pair is steep, and only these decide); a cell c is c − p from such a pair
    /// with p < c and p + 1 − c from one with p ≥ c, so that the window [c − r, c + r] holds the
    /// pair where that distance is at most r. d_x and d_y are a cell's distance to the nearest
    /// steep pair of its row and of its column, saturated at [`STEEP_FAR`] (more than
    /// [`BREAK_REACH_MAX`]: none within any window).
    ///
    /// One sweep forward and one back along every line, O(1) per cell, so that [`Self::breaks`]
    /// tests its window in O(1) instead of scanning it ([the cost](self#the-cost)). Cells of
    /// `out` beyond `nx` × `ny` are left as they are; where `out` holds fewer cells, all are 0,
    /// which makes [`Self::breaks`] scan every window (the same answer; its reader takes 0 for
    /// a cell it does not hold too).
    pub fn steep_distances<S: SteepSlot<T>>(
        &self,
        (nx, ny): (usize, usize),
        (dx, dy): (T, T),
        surface: impl Fn(usize, usize) -> Option<(T, [T; 2])>,
        out: &mut [S],
    ) {
        // A steep pair the scan can count: steep and compressive along the line (component n
        // of the velocity).
        let pair = |rise: T, a: Option<(T, [T; 2])>, b: Option<(T, [T; 2])>, n: usize| {
            Self::is_steep(rise, a.map(|a| a.0), b.map(|b| b.0))
                && matches!((a, b), (Some((_, ua)), Some((_, ub))) if pick(ua, n) > pick(ub, n))
        };
        let (rise_x, rise_y) = (self.slope * dx, self.slope * dy);
        let (one, far) = (T::ONE, T::from_u32(STEEP_FAR));
        let further = |d: T| (d + one).min(far);
        let n = nx.max(1);
        let Some(out) = out.get_mut(..nx.saturating_mul(ny)) else {
            for c in out.iter_mut() {
                c.set_steep([T::ZERO; 2]);
            }
            return;
        };
        // Forward: f(c) = 1 where the pair (c − 1, c) is steep, else f(c − 1) + 1 (from the row
        // before for y); along x then back within the row, b(c) = 1 where (c, c + 1) is steep
        // (f(c + 1) = 1), else b(c + 1) + 1, and d = min(f, b).
        let mut above: Option<&mut [S]> = None;
        for (j, row) in out.chunks_mut(n).enumerate() {
            let mut west = None;
            let mut fx = far;
            for (i, c) in row.iter_mut().enumerate() {
                let eta = surface(i, j);
                fx = if pair(rise_x, west, eta, 0) {
                    one
                } else {
                    further(fx)
                };
                let fy = match above.as_deref().and_then(|a| a.get(i)) {
                    Some(_) if pair(rise_y, surface(i, j.saturating_sub(1)), eta, 1) => one,
                    Some(up) => further(up.steep()[1]),
                    None => far,
                };
                c.set_steep([fx, fy]);
                west = eta;
            }
            let (mut bx, mut f_east) = (far, far);
            for c in row.iter_mut().rev() {
                bx = if f_east == one { one } else { further(bx) };
                let [f, fy] = c.steep();
                f_east = f;
                c.set_steep([f.min(bx), fy]);
            }
            above = Some(row);
        }
        // Back along y, over rows: d(c) = min(f(c), 1 where (c, c + 1) is steep, else
        // d(c + 1) + 1), the same as min(f, b) (where (c, c + 1) is not steep f(c + 1) = f(c) + 1
        // exceeds f(c)).
        let mut below: Option<&mut [S]> = None;
        for (j, row) in out.chunks_mut(n).enumerate().rev() {
            if let Some(next) = below.as_deref() {
                for (i, (c, d)) in row.iter_mut().zip(next).enumerate() {
                    let by = if pair(rise_y, surface(i, j), surface(i, j + 1), 1) {
                        one
                    } else {
                        further(d.steep()[1])
                    };
                    let [d_x, f_y] = c.steep();
                    c.set_steep([d_x, f_y.min(by)]);
                }
            }
            below = Some(row);
        }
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
                steep |= Self::is_steep(rise, Some(eta_p), Some(eta)) && u_p > u;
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

    /// [`Breaking::breaks`] at the middle cell of a line of 2 `r` + 1 cells of spacing `dn`
    /// (the cell's depth r Δn/2 makes its window the whole line), its distance to a steep pair
    /// from [`Breaking::steep_distances`] over the line, the surface read from the samples.
    fn via(
        b: &Breaking<f64>,
        r: usize,
        sample: impl Fn(usize) -> Option<(f64, f64, f64)>,
        dn: f64,
    ) -> bool {
        let h = r as f64 * dn / 2.0;
        assert_eq!(Breaking::reach(h, dn), r);
        let mut d = [[0.0; 2]; 2 * BREAK_REACH_MAX + 1];
        let surface = |i: usize, _| sample(i).map(|s| (s.0, [s.2, 0.0]));
        b.steep_distances((2 * r + 1, 1), (dn, 1.0), surface, &mut d);
        b.breaks((r, 2 * r + 1), h, dn, d[r][0], &sample)
    }

    /// A fixed linear congruential sequence of numbers in [0, 1).
    fn lcg(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The window tested by its distance to a steep pair answers as the whole scan of the
    /// window, on windows of random depths, velocities and dry cells.
    #[test]
    fn the_distance_test_is_the_whole_scan() {
        let b = Breaking::<f64>::default();
        let mut next = lcg(12345);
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

    /// Whether the window of half-width `r` around cell `c` of a line of `len` cells holds a
    /// pair of wet neighbours whose surfaces differ by more than `rise` and whose flow along
    /// the line converges: the scan of the window that [`Breaking::steep_distances`] replaces,
    /// `line(p)` the surface and the velocity along the line of cell p (`None`: dry).
    fn window_scan(
        rise: f64,
        r: usize,
        c: usize,
        len: usize,
        line: impl Fn(usize) -> Option<(f64, f64)>,
    ) -> bool {
        let mut prev: Option<(f64, f64)> = None;
        for k in 0..=2 * r {
            let here = (c + k).checked_sub(r).filter(|&p| p < len).and_then(&line);
            if let (Some((a, ua)), Some((b, ub))) = (prev, here)
                && (b - a).abs() > rise
                && ua > ub
            {
                return true;
            }
            prev = here;
        }
        false
    }

    /// On random grids (sizes 1-70 × 1-40, wet and dry cells, steep pairs from rare to
    /// frequent, spacings and depths that make windows of 4 to 32 cells) a cell's distance to
    /// the nearest steep pair is at most its reach exactly where the scan of its window finds
    /// one, along x and along y, at every cell, the grid's edges included.
    #[test]
    fn the_distance_field_is_the_window_scan() {
        const NX: usize = 70;
        const NY: usize = 40;
        let b = Breaking::<f64>::default();
        let mut next = lcg(20260101);
        let mut eta = [None::<f64>; NX * NY];
        let mut vel = [[0.0f64; 2]; NX * NY];
        let mut depth = [0.0f64; NX * NY];
        let mut d = [[0.0; 2]; NX * NY];
        let (mut found, mut missed, mut reaches) = (0usize, 0usize, [false; BREAK_REACH_MAX + 1]);
        for trial in 0..150 {
            // Every size from a single cell up; then random ones.
            let (nx, ny) = if trial < 8 {
                (
                    [1, 2, 1, 3, 70, 1, 5, 2][trial],
                    [1, 1, 2, 3, 1, 40, 1, 7][trial],
                )
            } else {
                (
                    1 + (next() * NX as f64) as usize,
                    1 + (next() * NY as f64) as usize,
                )
            };
            let (dx, dy) = (0.02 + 0.3 * next(), 0.02 + 0.3 * next());
            let (rise_x, rise_y) = (b.slope() * dx, b.slope() * dy);
            let jumps = 0.002 + 0.1 * next() * next();
            let dry = 0.2 * next();
            for k in 0..nx * ny {
                // Depths for windows of 2 h/Δn ≈ 3 to 36 cells.
                depth[k] = (1.5 + 16.5 * next()) * dx.min(dy);
                // Neighbours differ by less than either rise but where a cell jumps.
                let level = 1.0 + 0.9 * rise_x.min(rise_y) * next();
                let jump = if next() < jumps {
                    2.0 * next() - 1.0
                } else {
                    0.0
                };
                eta[k] = (next() >= dry).then_some(level + jump);
                vel[k] = [2.0 * next() - 1.0, 2.0 * next() - 1.0];
            }
            let cell = |i: usize, j: usize| {
                let k = j * nx + i;
                eta.get(k).copied().flatten().map(|e| (e, vel[k]))
            };
            let surface = |i: usize, j: usize| cell(i, j);
            b.steep_distances((nx, ny), (dx, dy), surface, &mut d);
            for j in 0..ny {
                for i in 0..nx {
                    let k = j * nx + i;
                    let (rx, ry) = (Breaking::reach(depth[k], dx), Breaking::reach(depth[k], dy));
                    reaches[rx] = true;
                    reaches[ry] = true;
                    // The cell's own windows and one of a random reach.
                    let r = (next() * (BREAK_REACH_MAX + 1) as f64) as usize;
                    for (axis, r) in [(0, rx), (1, ry), (0, r), (1, r)] {
                        let scan = if axis == 0 {
                            window_scan(rise_x, r, i, nx, |p| cell(p, j).map(|(e, v)| (e, v[0])))
                        } else {
                            window_scan(rise_y, r, j, ny, |q| cell(i, q).map(|(e, v)| (e, v[1])))
                        };
                        let near = d[k][axis] <= r as f64;
                        assert_eq!(
                            near, scan,
                            "trial {trial}, {nx} x {ny}, cell ({i}, {j}), axis {axis}, reach {r}, \
                             distance {}",
                            d[k][axis]
                        );
                        found += usize::from(scan);
                        missed += usize::from(!scan);
                    }
                }
            }
        }
        // Both answers occur, and every reach of the criterion.
        assert!(
            found > 10_000 && missed > 10_000,
            "{found} found, {missed} not"
        );
        assert!(reaches[BREAK_REACH_MIN..].iter().all(|&r| r), "{reaches:?}");
        // Storage short of the grid: every window is scanned.
        let mut short = [[7.0; 2]; 5];
        b.steep_distances((3, 2), (0.1, 0.1), |_, _| Some((1.0, [0.0; 2])), &mut short);
        assert_eq!(short, [[0.0; 2]; 5]);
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
