//! The line solver of the correction: each line's tridiagonal system for its own component of
//! the acceleration, factored once per solve, then swept with the transverse component lagged
//! (module documentation of [`super`]), over flat storage.
//!
//! The passes are methods of [`Boussinesq`], each over one line, so that an executor runs the
//! lines in strips: `Boussinesq::factor` (pass 2), `Boussinesq::sweep` (pass 3),
//! `Boussinesq::finish` (pass 4: residual and bed pressure), `Boussinesq::to_correction`
//! (pass 5). Pass 1, the fields, and the order of the passes are [`super`]'s.

use super::{Boussinesq, EarthSlot, NhField};
use crate::Real;
use crate::fv::boundary::{Bc, Boundaries, Edge};
use crate::fv::cell::Axis;

/// The linear system L(a) = rhs on flat storage, as one pass of the solve reads it. The fields
/// of pass 1 are row-major (cell (i, j) at j nx + i); each axis' own arrays, its factored rows
/// ([`LineRow`]) and its component of a, are line-major: x row-major, y column-major (cell
/// (i, j) at i ny + j), so that a line's own data are contiguous; a pass that writes a line's
/// rows is given them with the line. Made by [`Boussinesq::system`]; an array a pass does not
/// read may be left empty (`&[]`, read as 0).
#[derive(Debug, Clone, Copy)]
pub(crate) struct NhSystem<'a, T, K> {
    fields: &'a [NhField<T, K>],
    /// The law's K where the fields keep none ([`EarthSlot`]).
    k_uniform: T,
    /// The rows' spans [lo, hi) the solve works on (the step's active region), or empty: every
    /// cell. A cell outside them is dry and so are its neighbours: switched off, D = 0.
    spans: &'a [[usize; 2]],
    /// Where the factoring reads P_Q and p_Q (row-major): the x rows holding P_Q
    /// ([`LineRow::holding`]; empty for the x lines' own factoring, which reads each line's
    /// own rows) and the bed pressure's storage holding p_Q.
    quad: (&'a [LineRow<T>], &'a [T]),
    d: [&'a [T]; 2],
    nx: usize,
    ny: usize,
    /// Ghost signs (west, east, south, north).
    sign: [T; 4],
    /// 1/α, 1/(2Δx), 1/(2Δy): the sweeps multiply where the formulas divide.
    inv_alpha: T,
    inv_2d: [T; 2],
}

/// One cell's row of its line's system for a_n (n the line's direction), made once per solve
/// (`Boussinesq::factor`) so that a sweep reads the rows, the fields and the transverse
/// component only: the tridiagonal part, factored (Thomas' c′ and the pivot's inverse), and the
/// right-hand side h a_h + S_Q of the cell's n-component (a_h,n where switched off). The
/// sub-diagonal is made again from the fields at each sweep (`NhSystem::lower`, the
/// factoring's own), as the terms in the transverse component are: 4 B per cell and axis in
/// f32. The terms in the transverse component a_t,
///
/// ```text
/// rest = q (−(2/α) (h³_e ∂_t a_t,e − h³_w ∂_t a_t,w) + s_e a_t,e − s_w a_t,w) + dc ∂_t a_t + fc a_t
/// ```
///
/// with q = K/(4Δn), dc = −(h²/2) ∂_n z_b, fc = h ∂_n z_b ∂_t z_b (0 where switched off) and
/// each cell's own h³ and s = h² ∂_t z_b, are made from the fields at each sweep (`Coef`): a few
/// products per cell, where keeping them cost 20 bytes per cell and axis in f32. Public only as
/// a unit of storage (the host's grid holds a `Vec` of them); its content is the solver's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LineRow<T> {
    cp: T,
    inv: T,
    rhs: T,
}

impl<T: Copy> super::SteepSlot<T> for LineRow<T> {
    /// The distances a y row's storage holds between `Breaking::steep_distances` and pass 1
    /// (row-major there: the y factoring, after pass 1, writes the rows over them).
    #[inline]
    fn steep(&self) -> [T; 2] {
        [self.cp, self.inv]
    }
    #[inline]
    fn set_steep(&mut self, [x, y]: [T; 2]) {
        (self.cp, self.inv) = (x, y);
    }
}

/// The coefficients of a cell's terms in the transverse component ([`LineRow`]), from its field:
/// n the line's component, t the other, `inv_2dn` = 1/(2Δn).
#[derive(Debug, Clone, Copy)]
struct Coef<T> {
    h3: T,
    s: T,
    q: T,
    dc: T,
    fc: T,
}

impl<T: Real> Coef<T> {
    #[inline(always)]
    fn of<K: EarthSlot<T>>(
        c: &NhField<T, K>,
        k_uniform: T,
        (n, t): (usize, usize),
        inv_2dn: T,
    ) -> Self {
        let half = T::from_f64(0.5);
        let (k, gn) = (c.k.along(n, k_uniform), pick(c.gb, n));
        let h = c.depth();
        let h2 = h * h;
        let [q, dc, fc] = if c.is_on() {
            [k * half * inv_2dn, -h2 * half * gn, h * gn * pick(c.gb, t)]
        } else {
            [T::ZERO; 3]
        };
        Coef {
            h3: h2 * h,
            s: h2 * pick(c.gb, t),
            q,
            dc,
            fc,
        }
    }
}

impl<T: Real> LineRow<T> {
    /// The row of a switched-off cell: a = a_h exactly, `rhs` (no elimination: a switched-off
    /// cell's row is its own, and the sweeps neither subtract nor multiply there, so that a
    /// line solved on a span gives the bits of the whole line: the cells at a span's ends are
    /// dry, so switched off). Marked by `inv` = 0, which no switched-on row has (the inverse of
    /// a finite pivot; in fixed point too, where a pivot within the type's range has an inverse
    /// above its resolution).
    #[inline]
    pub(crate) fn off(rhs: T) -> Self {
        LineRow {
            cp: T::ZERO,
            inv: T::ZERO,
            rhs,
        }
    }

    /// Whether this is a switched-off cell's row ([`Self::off`]).
    #[inline]
    pub(crate) fn is_off(&self) -> bool {
        self.inv == T::ZERO
    }

    /// The row's storage keeping a cell's stage rates (∂h/∂t, ∂(hu)/∂t, ∂(hv)/∂t) between the
    /// solves of a step: from a first stage's solve to the second's first pass
    /// ([`Boussinesq`]'s `add_rate`) the x rows hold no system (each solve factors its own
    /// after its first pass and reads it no more after its last), so the rates need no array
    /// of their own (12 B per cell in f32).
    #[inline]
    pub(crate) fn keeping([cp, inv, rhs]: [T; 3]) -> Self {
        LineRow { cp, inv, rhs }
    }

    /// The rates [`Self::keeping`] kept.
    #[inline]
    pub(crate) fn kept(&self) -> [T; 3] {
        [self.cp, self.inv, self.rhs]
    }

    /// The row's right-hand side holding `v` while the row holds no system: a cell's P_Q from
    /// pass 1 to the factoring (over the cell's last stage rate, [`Self::keeping`], which pass 1
    /// has read just before), and after the last x-sweep the terms of a_y that sweep saw, for
    /// the residual (`Boussinesq::finish`): no array of their own (4 B per cell each in f32).
    #[inline]
    pub(crate) fn holding(self, v: T) -> Self {
        LineRow { rhs: v, ..self }
    }

    /// The value [`Self::holding`] holds.
    #[inline]
    pub(crate) fn held(&self) -> T {
        self.rhs
    }

    /// A zeroed row.
    pub const ZERO: Self = LineRow {
        cp: T::ZERO,
        inv: T::ZERO,
        rhs: T::ZERO,
    };
}

/// A cell and its two neighbours along a line (the cell itself beyond an edge), with the ghost
/// sign of the vector's normal component where a neighbour is a ghost.
struct Stencil<'a, T, K> {
    c: &'a NhField<T, K>,
    w: &'a NhField<T, K>,
    e: &'a NhField<T, K>,
    gw: Option<T>,
    ge: Option<T>,
}

/// The sign the normal component of a vector takes in the ghost beyond `edge`: −1 at a wall.
#[inline]
fn ghost_sign<T: Real>(bcs: &Boundaries<T>, edge: Edge) -> T {
    match bcs.on(edge) {
        Bc::Wall => -T::ONE,
        _ => T::ONE,
    }
}

/// The four ghost signs (west, east, south, north).
pub(crate) fn ghost_signs<T: Real>(bcs: &Boundaries<T>) -> [T; 4] {
    [
        ghost_sign(bcs, Edge::West),
        ghost_sign(bcs, Edge::East),
        ghost_sign(bcs, Edge::South),
        ghost_sign(bcs, Edge::North),
    ]
}

impl<'a, T: Real, K: EarthSlot<T>> NhSystem<'a, T, K> {
    /// Whether cell (i, j) is in its row's span (every cell is where there are no spans).
    #[inline]
    pub(crate) fn inside(&self, i: usize, j: usize) -> bool {
        in_span(self.spans, i, j)
    }

    /// The positions [lo, hi) of line `l` along `axis` that hold its cells in their rows'
    /// spans: an x line's span; for a y line, from the first row whose span holds it to the
    /// last (a cell between them outside its row's span is tested by the factoring, which gives
    /// it a switched-off row with a = 0, so that the sweeps test no span).
    #[inline]
    fn range(&self, axis: Axis, l: usize) -> (usize, usize) {
        let len = self.len(axis);
        if self.spans.is_empty() {
            return (0, len);
        }
        match axis {
            Axis::X => row_span(self.spans, l, len),
            Axis::Y => {
                let inside = |j: &usize| in_span(self.spans, l, *j);
                let lo = (0..len).find(inside).unwrap_or(len);
                let hi = (lo..len).rfind(inside).map_or(lo, |j| j + 1);
                (lo, hi)
            }
        }
    }

    /// Cells along `axis`.
    #[inline]
    pub(crate) fn len(&self, axis: Axis) -> usize {
        match axis {
            Axis::X => self.nx,
            Axis::Y => self.ny,
        }
    }

    /// The ghost signs of the normal component beyond the lower and the upper edge of `axis`.
    #[inline]
    fn ghosts(&self, axis: Axis) -> [T; 2] {
        let [west, east, south, north] = self.sign;
        match axis {
            Axis::X => [west, east],
            Axis::Y => [south, north],
        }
    }
    /// The parts of L's component along `axis` (n) at cell `c` that its sub-diagonal, its
    /// diagonal and its super-diagonal share: K/(α Δn²), (h²/2) ∂_n z_b/(2Δn), K/(4Δn), h³.
    #[inline(always)]
    fn shared(&self, n: usize, c: &NhField<T, K>) -> [T; 4] {
        let inv_2dn = pick(self.inv_2d, n);
        let half = T::from_f64(0.5);
        let k = c.k.along(n, self.k_uniform);
        let hc = c.depth();
        // K/(α Δn²), 1/Δn² = 4 (1/(2Δn))².
        let kd = k * self.inv_alpha * (T::from_u32(4) * inv_2dn * inv_2dn);
        let half_h2g = hc * hc * pick(c.gb, n) * half * inv_2dn;
        [kd, half_h2g, k * half * inv_2dn, hc * hc * hc]
    }

    /// The coupling of cell `c`'s row to its lower neighbour `w` along `axis` (n): the part
    /// acting on the vector's normal component (−(K/α) ∂_n(h³ ∂_n D_n), compact, and
    /// −(h²/2) ∂_n z_b ∂_n D_n, centred; reversed at a wall ghost) and the scalar part
    /// ((K/2) ∂_n(h² ∂_n z_b D_n), centred; mirrored at a ghost); and h³ at the face between
    /// them, which the diagonal reads too; `parts` are the cell's [`Self::shared`]. (The cubes
    /// from a sweep's [`Coef`]s instead of made here: M4F granular Boussinesq 4,668 -> 4,679
    /// instructions per cell update.)
    #[inline(always)]
    fn lower_terms(&self, n: usize, parts: [T; 4], w: &NhField<T, K>) -> [T; 3] {
        let [kd, half_h2g, q, h3c] = parts;
        let hw = w.depth();
        let f3w = (h3c + hw * hw * hw) * T::from_f64(0.5);
        [-kd * f3w + half_h2g, -q * (hw * hw) * pick(w.gb, n), f3w]
    }

    /// The sub-diagonal of L's component along `axis` at switched-on cell `c` whose lower
    /// neighbour is `w`, or 0 where that is a ghost (`None`: folded into the diagonal): what
    /// [`Self::tri`] gives, to the bit, made again at each sweep instead of kept
    /// ([`LineRow`]).
    #[inline(always)]
    fn lower(&self, axis: Axis, (c, w): (&NhField<T, K>, Option<&NhField<T, K>>)) -> T {
        match w {
            Some(w) => {
                let n = comp(axis);
                let [lo_v, lo_s, _] = self.lower_terms(n, self.shared(n, c), w);
                lo_s + lo_v
            }
            None => T::ZERO,
        }
    }

    /// The tridiagonal part (lower, diag, upper) of L's component along `axis` (n): the terms in
    /// the normal component F_n, the boundary ghosts folded into `diag`.
    #[inline]
    fn tri(&self, axis: Axis, s: &Stencil<'_, T, K>) -> (T, T, T) {
        let n = comp(axis);
        let half = T::from_f64(0.5);
        let (c, e) = (s.c, s.e);
        let parts = self.shared(n, c);
        let [kd, half_h2g, q, h3c] = parts;
        let (hc, he) = (c.depth(), e.depth());
        let f3e = (h3c + he * he * he) * half;
        let [lo_v, lo_s, f3w] = self.lower_terms(n, parts, s.w);
        let gn = pick(c.gb, n);
        // h D_n and h ∂_n z_b (∇z_b·D) (its D_n part).
        let mut diag = hc + hc * gn * gn;
        // The normal parts on both sides (`Self::lower_terms`): the compact second derivative's
        // diagonal.
        diag += kd * (f3w + f3e);
        let up_v = -kd * f3e - half_h2g;
        let up_s = q * (he * he) * pick(e.gb, n);
        let (mut lower, mut upper) = (lo_s, up_s);
        match s.gw {
            Some(g) => {
                diag += lo_s + g * lo_v;
                lower = T::ZERO;
            }
            None => lower += lo_v,
        }
        match s.ge {
            Some(g) => {
                diag += up_s + g * up_v;
                upper = T::ZERO;
            }
            None => upper += up_v,
        }
        (lower, diag, upper)
    }
}

/// One line of the system as the line passes walk it: row `l` (x) or column `l` (y), its cells
/// by position p, its neighbour lines, and the ghost signs at its ends and beyond its
/// neighbours.
struct LineView<'s, 'a, T, K> {
    sys: &'s NhSystem<'a, T, K>,
    axis: Axis,
    l: usize,
    len: usize,
    /// Lines across (the other axis' length).
    across: usize,
    /// Ghost signs of the line's normal component at its two ends.
    end: [T; 2],
    /// Ghost signs of the transverse component beyond the lines below and above.
    side: [T; 2],
    /// −2/α.
    minus_2_alpha: T,
    /// Position p of the line is cell base + p·stride of the row-major fields (wrapping: an
    /// index beyond them reads as none).
    base: usize,
    stride: usize,
}

impl<'s, 'a, T: Real, K: EarthSlot<T>> LineView<'s, 'a, T, K> {
    fn new(sys: &'s NhSystem<'a, T, K>, axis: Axis, l: usize) -> Self {
        let (base, stride) = match axis {
            Axis::X => (l.wrapping_mul(sys.nx), 1),
            Axis::Y => (l, sys.nx),
        };
        LineView {
            sys,
            axis,
            l,
            base,
            stride,
            len: sys.len(axis),
            across: sys.len(other(axis)),
            end: sys.ghosts(axis),
            side: sys.ghosts(other(axis)),
            minus_2_alpha: -T::from_u32(2) * sys.inv_alpha,
        }
    }

    /// The field of position `p` of the line (row-major storage).
    #[inline]
    fn field(&self, p: usize) -> Option<&'a NhField<T, K>> {
        self.sys
            .fields
            .get(self.base.wrapping_add(p.wrapping_mul(self.stride)))
    }

    /// Whether position `p` of the line is in its row's span ([`NhSystem::inside`]).
    #[inline]
    fn inside(&self, p: usize) -> bool {
        match self.axis {
            Axis::X => self.sys.inside(p, self.l),
            Axis::Y => self.sys.inside(self.l, p),
        }
    }

    /// The stencil of position `p` (its neighbours clamped at the line's ends).
    #[inline]
    fn stencil(&self, p: usize) -> Option<Stencil<'a, T, K>> {
        let c = self.field(p)?;
        let (w, gw) = match p.checked_sub(1) {
            Some(q) => (self.field(q)?, None),
            None => (c, Some(self.end[0])),
        };
        let (e, ge) = if p + 1 < self.len {
            (self.field(p + 1)?, None)
        } else {
            (c, Some(self.end[1]))
        };
        Some(Stencil { c, w, e, gw, ge })
    }

    /// ∂_n f_n along the line at position `p`, centred, from the values at p − 1, p, p + 1
    /// (`None` beyond an end: the ghost's is `own` times its sign).
    #[inline]
    fn along_div(&self, own: T, lo: Option<T>, hi: Option<T>) -> T {
        let lo = lo.unwrap_or(self.end[0] * own);
        let hi = hi.unwrap_or(self.end[1] * own);
        (hi - lo) * pick(self.sys.inv_2d, comp(self.axis))
    }

    /// The transverse component of a at positions [lo, hi) of the line and its derivative
    /// across, into `buf[p][1..3]` (0 where a_t is not given).
    fn across(&self, buf: &mut [[T; 3]], (lo, hi): (usize, usize)) -> Option<()> {
        let d = self
            .sys
            .d
            .get(comp(other(self.axis)))
            .copied()
            .unwrap_or(&[]);
        let (l, across) = (self.l, self.across);
        // Whether the lines below and above are in the grid (else their ghosts' values).
        let (below, above) = (l > 0, l + 1 < across);
        let inv = pick(self.sys.inv_2d, comp(other(self.axis)));
        let at = |k: usize| d.get(k).copied().unwrap_or_default();
        let bufs = buf.get_mut(lo..hi)?;
        for (p, b) in (lo..).zip(bufs) {
            // a_t is line-major for its own axis: position p of this line is line p there.
            let base = p.wrapping_mul(across).wrapping_add(l);
            let own = at(base);
            let lo = if below {
                at(base.wrapping_sub(1))
            } else {
                self.side[0] * own
            };
            let hi = if above {
                at(base.wrapping_add(1))
            } else {
                self.side[1] * own
            };
            b[1] = own;
            b[2] = (hi - lo) * inv;
        }
        Some(())
    }

    /// The coefficients ([`Coef`]) of position `p`.
    #[inline(always)]
    fn coef(&self, p: usize) -> Option<Coef<T>> {
        let nt = (comp(self.axis), comp(other(self.axis)));
        let inv_2dn = pick(self.sys.inv_2d, comp(self.axis));
        Some(Coef::of(self.field(p)?, self.sys.k_uniform, nt, inv_2dn))
    }

    /// The coefficients of positions p − 1, p, p + 1 (clamped at the line's ends: the cell
    /// itself), to be rolled along the line by [`Self::roll`]: each cell's made once per sweep.
    #[inline]
    fn coefs_at(&self, p: usize) -> Option<[Coef<T>; 3]> {
        let c = self.coef(p)?;
        let w = match p.checked_sub(1) {
            Some(q) => self.coef(q)?,
            None => c,
        };
        let e = if p + 1 < self.len {
            self.coef(p + 1)?
        } else {
            c
        };
        Some([w, c, e])
    }

    /// `cs`, the coefficients of positions q − 2, q − 1, q, rolled to q − 1, q, q + 1.
    #[inline(always)]
    fn roll(&self, cs: &mut [Coef<T>; 3], q: usize) -> Option<()> {
        let [_, c, e] = *cs;
        let next = if q + 1 < self.len {
            self.coef(q + 1)?
        } else {
            e
        };
        *cs = [c, e, next];
        Some(())
    }

    /// The terms of the transverse component in the row of position `p` (see [`LineRow`]), from
    /// the coefficients of positions p − 1, p, p + 1 (`cs`, [`Self::coefs_at`]) and a_t and ∂_t a_t
    /// in `buf[..][1..3]` (the neighbours clamped at the line's ends, where they are the cell
    /// itself).
    #[inline(always)]
    fn rest(&self, [cw, cc, ce]: &[Coef<T>; 3], buf: &[[T; 3]], p: usize) -> Option<T> {
        let bc = buf.get(p)?;
        let (bw, be) = (buf.get(p.wrapping_sub(1)), buf.get(p + 1));
        let (bw, be) = (bw.unwrap_or(bc), be.unwrap_or(bc));
        let h3 = ce.h3 * be[2] - cw.h3 * bw[2];
        Some(
            cc.q * (self.minus_2_alpha * h3 + (ce.s * be[1] - cw.s * bw[1]))
                + cc.dc * bc[2]
                + cc.fc * bc[1],
        )
    }
}
/// Whether cell (i, j) is in row j's span of `spans` (every cell is where `spans` has no row j).
#[inline]
pub(crate) fn in_span(spans: &[[usize; 2]], i: usize, j: usize) -> bool {
    spans.get(j).is_none_or(|s| s[0] <= i && i < s[1])
}

/// Row j's span [lo, hi) of `spans` within a row of `nx` cells (the whole row where `spans` has
/// no row j).
#[inline]
pub(crate) fn row_span(spans: &[[usize; 2]], j: usize, nx: usize) -> (usize, usize) {
    match spans.get(j) {
        Some(&[lo, hi]) => (lo.min(nx), hi.min(nx).max(lo.min(nx))),
        None => (0, nx),
    }
}

#[inline]
pub(crate) fn comp(axis: Axis) -> usize {
    match axis {
        Axis::X => 0,
        Axis::Y => 1,
    }
}

#[inline]
pub(crate) fn other(axis: Axis) -> Axis {
    match axis {
        Axis::X => Axis::Y,
        Axis::Y => Axis::X,
    }
}

/// Component `k` (0 or 1: [`comp`]) of `v`; `k` is read modulo 2, which leaves the read
/// without a bounds test.
#[inline(always)]
pub(crate) fn pick<T: Copy>(v: [T; 2], k: usize) -> T {
    v[k & 1]
}

/// The relative residual max |L(D) − rhs| / max |rhs| from its two maxima (the absolute one
/// where the right-hand side vanishes), `None` if it is not finite.
pub(crate) fn relative_residual<T: Real>(res: T, rhs_max: T) -> Option<T> {
    let rel = if rhs_max > T::ZERO {
        res / rhs_max
    } else {
        res
    };
    rel.is_finite().then_some(rel)
}

impl<T: Real> Boussinesq<T> {
    /// The system over flat storage of `size` = (nx, ny) cells (see [`NhSystem`]): the fields,
    /// where the factoring reads P_Q and p_Q, and a_x and a_y.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn system<'a, K: EarthSlot<T>>(
        &self,
        (fields, k_uniform): (&'a [NhField<T, K>], T),
        spans: &'a [[usize; 2]],
        quad: (&'a [LineRow<T>], &'a [T]),
        d: [&'a [T]; 2],
        (nx, ny): (usize, usize),
        spacing: (T, T),
        bcs: &Boundaries<T>,
    ) -> NhSystem<'a, T, K> {
        NhSystem {
            fields,
            k_uniform,
            spans,
            quad,
            d,
            nx,
            ny,
            sign: ghost_signs(bcs),
            inv_alpha: T::ONE / self.alpha,
            inv_2d: [
                T::ONE / (T::from_u32(2) * spacing.0),
                T::ONE / (T::from_u32(2) * spacing.1),
            ],
        }
    }

    /// Pass 2, line `l` along `axis` (row j for x, column i for y): the line's rows of L for
    /// a_n (n the line's direction), their right-hand side h a_h + S_Q (a_h,n where switched
    /// off: there a = a_h) and their Thomas elimination, into `rows` (the line's, line-major; see
    /// [`NhSystem`]); and the warm start a_n = a_h,n + D_n in `d` (the line's D_n on entry, from
    /// the previous solve; a_h,n where switched off). Reads the fields only. Returns the largest
    /// |rhs| of the line's switched-on cells; `None` on a zero or non-finite pivot or right-hand
    /// side, or storage too short.
    ///
    /// With `solve` (the lines of a grid one cell wide across them: x lines where ny = 1, y
    /// lines where nx = 1) the line is solved here too: its terms in the transverse component
    /// vanish (derivatives across the one cell, as in [`Self::single`]), so one sweep is the
    /// elimination the factoring has just made, and the forward substitution rides along
    /// (into `d`) and the back substitution follows: the values of [`Self::sweep`] (a zero's
    /// sign aside), its set-up, coefficients and sub-diagonal not made again. The rows are
    /// left as the sweeps would leave them (an x row [`LineRow::holding`] the terms of a_t, 0).
    pub(crate) fn factor<K: EarthSlot<T>>(
        &self,
        sys: &NhSystem<'_, T, K>,
        (axis, l, solve): (Axis, usize, bool),
        rows: &mut [LineRow<T>],
        d: &mut [T],
    ) -> Option<T> {
        let n = comp(axis);
        let v = LineView::new(sys, axis, l);
        let (mut cp, mut most) = (T::ZERO, T::ZERO);
        let (lo, hi) = sys.range(axis, l);
        // A cell's P_Q and p_Q (`LineRow::holding`): an x line's P_Q in its own rows, read
        // ahead of the row written (and the cell behind it carried), a y line's in the x rows.
        // Cell p of the line is base + p·stride in the row-major arrays.
        let (base, stride) = match axis {
            Axis::X => (l.checked_mul(sys.nx)?, 1),
            Axis::Y => (l, sys.nx),
        };
        let p_q = |p: usize| {
            let k = base.wrapping_add(p.wrapping_mul(stride));
            sys.quad.1.get(k).copied().unwrap_or_default()
        };
        let big_pq = |rows: &[LineRow<T>], p: usize| {
            let row = match axis {
                Axis::X => rows.get(p),
                Axis::Y => sys.quad.0.get(base.wrapping_add(p.wrapping_mul(stride))),
            };
            row.map(LineRow::held)
        };
        let mut pq_c = big_pq(rows, lo).unwrap_or_default();
        let mut pq_w = match lo.checked_sub(1) {
            Some(q) => big_pq(rows, q).unwrap_or_default(),
            None => pq_c,
        };
        let d = d.get_mut(..v.len)?;
        // Outside the spans: D = 0, and no row (the sweeps skip the cell).
        d.get_mut(..lo)?.fill(T::ZERO);
        d.get_mut(hi..)?.fill(T::ZERO);
        // The forward substitution's last value (with `solve`).
        let mut dp = T::ZERO;
        for p in lo..hi {
            // This cell's P_Q and its neighbours' (the cell itself beyond the line's ends).
            let pq_e = if p + 1 < v.len {
                big_pq(rows, p + 1).unwrap_or_default()
            } else {
                pq_c
            };
            let (pw, pe) = (pq_w, pq_e);
            (pq_w, pq_c) = (pq_c, pq_e);
            let (Some(row), Some(an)) = (rows.get_mut(p), d.get_mut(p)) else {
                return None;
            };
            if !v.inside(p) {
                // A y line's cell outside its row's span: D = 0, a switched-off row of its own
                // (a = 0 there, so that the sweeps need no test of the span).
                *an = T::ZERO;
                (cp, dp) = (T::ZERO, T::ZERO);
                *row = LineRow::off(T::ZERO);
                continue;
            }
            let s = v.stencil(p)?;
            let c = s.c;
            let ah = pick(c.ah, n);
            if !c.is_on() {
                // Switched off: a = a_h exactly (`LineRow::off`).
                if !ah.is_finite() {
                    return None;
                }
                *an = ah;
                (cp, dp) = (T::ZERO, ah);
                *row = LineRow::off(ah);
                continue;
            }
            let (r, lower) = self.eliminate(sys, axis, &s, (ah, pw, pe, p_q(p)), cp)?;
            most = most.max(r.rhs.abs());
            *an = ah + *an;
            cp = r.cp;
            *row = r;
            if solve {
                dp = (r.rhs - lower * dp) * r.inv;
                *an = dp;
            }
        }
        if solve {
            // The back substitution, and the rows as the last sweep leaves them.
            let mut next = T::ZERO;
            for p in (lo..hi).rev() {
                let (Some(row), Some(x)) = (rows.get_mut(p), d.get_mut(p)) else {
                    return None;
                };
                if !row.is_off() {
                    *x -= row.cp * next;
                }
                if !x.is_finite() {
                    return None;
                }
                next = *x;
                if matches!(axis, Axis::X) {
                    *row = row.holding(T::ZERO);
                }
            }
        }
        Some(most)
    }

    /// One switched-on cell's step of the elimination, for [`Self::factor`] and
    /// [`Self::single`]: the cell's tridiagonal coefficients from its stencil `s`
    /// ([`NhSystem::tri`]), its right-hand side h a_h + S_Q (`ah` its a_h along the line, S_Q
    /// from the P_Q of the cells before and after it on the line, `pw` and `pe`, and its own
    /// p_Q), and the Thomas step against the row before it (that row's `cp`; 0 for the
    /// first). Returns the row and the sub-diagonal (for a forward substitution); `None` on a
    /// zero or non-finite pivot or a non-finite right-hand side.
    #[inline(always)]
    fn eliminate<K: EarthSlot<T>>(
        &self,
        sys: &NhSystem<'_, T, K>,
        axis: Axis,
        s: &Stencil<'_, T, K>,
        (ah, pw, pe, p_q): (T, T, T, T),
        cp: T,
    ) -> Option<(LineRow<T>, T)> {
        let n = comp(axis);
        let c = s.c;
        let (lower, diag, upper) = sys.tri(axis, s);
        let sq =
            -c.k.along(n, sys.k_uniform) * (pe - pw) * pick(sys.inv_2d, n) - p_q * pick(c.gb, n);
        let rhs = c.depth() * ah + sq;
        let den = diag - lower * cp;
        if !(den.abs() > T::ZERO) || !den.is_finite() || !rhs.is_finite() {
            return None;
        }
        let inv = T::ONE / den;
        Some((
            LineRow {
                cp: upper * inv,
                inv,
                rhs,
            },
            lower,
        ))
    }

    /// Passes 2 and 3 at once where every line along `axis` is one cell long (y lines on a
    /// grid one row high, ny = 1; x lines on one column, nx = 1): lines `first`,
    /// `first + 1`, … with one row of `rows` and one entry of `d` each. Such a line's row is
    /// its diagonal alone (both neighbours are ghosts, folded in), and its terms in the
    /// transverse component vanish: each is a derivative across the grid's one cell, of a
    /// ghost that mirrors or reverses the cell (∂_n a_t, ∂_n z_b and with it s, dc, fc are
    /// 0). So a_n = rhs / diag, rhs the factoring's h a_h + S_Q, and the line is solved where
    /// it is factored: the same values as [`Self::factor`] and one [`Self::sweep`] (a zero's
    /// sign aside: the sweep subtracts a zero `rest`), without a line's set-up per cell,
    /// which cost a grid one row high as much as its x lines' solve (tested against the
    /// diagonal written out: `a_line_of_one_cell_is_its_diagonal`). The row kept is the
    /// factoring's, an x line's holding `rest` = 0 ([`LineRow::holding`]: what
    /// [`Self::finish`] reads).
    /// Returns the largest |rhs| of the switched-on cells; `None` as [`Self::factor`] or on
    /// a non-finite a_n.
    pub(crate) fn single<K: EarthSlot<T>>(
        &self,
        sys: &NhSystem<'_, T, K>,
        (axis, first): (Axis, usize),
        rows: &mut [LineRow<T>],
        d: &mut [T],
    ) -> Option<T> {
        if sys.len(axis) != 1 {
            return None;
        }
        let n = comp(axis);
        let mut v = LineView::new(sys, axis, first);
        let mut most = T::ZERO;
        for (l, (row, an)) in (first..).zip(rows.iter_mut().zip(d.iter_mut())) {
            // Line l's cell: (l, 0) of a row-major grid one row high, (0, l) of one column.
            (v.l, v.base) = (l, l);
            let (lo, hi) = sys.range(axis, l);
            if lo >= hi {
                // Outside the spans: D = 0 and no row.
                *an = T::ZERO;
                continue;
            }
            let s = v.stencil(0)?;
            let c = s.c;
            let ah = pick(c.ah, n);
            if !c.is_on() {
                if !ah.is_finite() {
                    return None;
                }
                *an = ah;
                *row = LineRow::off(ah);
                continue;
            }
            // P_Q of the cell, its own ghost's on both sides: an x line's in its own row, a
            // y line's in the x rows (as `Self::factor` reads them).
            let pq = match axis {
                Axis::X => row.held(),
                Axis::Y => sys.quad.0.get(l).map(LineRow::held).unwrap_or_default(),
            };
            let p_q = sys.quad.1.get(l).copied().unwrap_or_default();
            // ∂_n P_Q from the two ghosts: 0, or NaN from a non-finite P_Q (refused there); no
            // row before (cp = 0).
            let (factored, _) = self.eliminate(sys, axis, &s, (ah, pq, pq, p_q), T::ZERO)?;
            most = most.max(factored.rhs.abs());
            let a = factored.rhs * factored.inv;
            if !a.is_finite() {
                return None;
            }
            *an = a;
            // An x line's last sweep keeps the terms of a_y it saw, here 0.
            *row = match axis {
                Axis::X => factored.holding(T::ZERO),
                Axis::Y => factored,
            };
        }
        Some(most)
    }

    /// Pass 3, one sweep of line `l` along `axis`: solves the line's factored `rows`
    /// (`Self::factor`) for a_n with the transverse component lagged, into `d` (the line's
    /// a_n, line-major); with `keep` (the last x-sweep), the terms of a_t in each row (the
    /// rest, 0 where switched off) are kept in the row's right-hand side, which the sweep has
    /// read (`LineRow::holding`: what `Self::finish` needs). Reads the rows and a_t only;
    /// `buf` (at least the line's length) is work space. `None` on a non-finite D_n or storage
    /// too short.
    pub(crate) fn sweep<K: EarthSlot<T>>(
        &self,
        sys: &NhSystem<'_, T, K>,
        (axis, l): (Axis, usize),
        buf: &mut [[T; 3]],
        (d, rows): (&mut [T], &mut [LineRow<T>]),
        keep: bool,
    ) -> Option<()> {
        let v = LineView::new(sys, axis, l);
        let rows = rows.get_mut(..v.len)?;
        let buf = buf.get_mut(..v.len)?;
        let (lo, hi) = sys.range(axis, l);
        if lo >= hi {
            return Some(());
        }
        v.across(buf, (lo, hi))?;
        let mut dp = T::ZERO;
        let mut cs = v.coefs_at(lo)?;
        // The field of the cell below p (none beyond the line's start: a ghost).
        let mut below = match lo.checked_sub(1) {
            Some(q) => Some(v.field(q)?),
            None => None,
        };
        for p in lo..hi {
            let row = rows.get_mut(p)?;
            let c = v.field(p)?;
            // Outside the spans and switched off, the row is the cell's own (`LineRow::off`).
            let rest = if row.is_off() {
                dp = row.rhs;
                T::ZERO
            } else {
                let rest = v.rest(&cs, buf, p)?;
                let lower = sys.lower(axis, (c, below));
                dp = (row.rhs - rest - lower * dp) * row.inv;
                rest
            };
            below = Some(c);
            if keep {
                *row = row.holding(rest);
            }
            buf.get_mut(p)?[0] = dp;
            v.roll(&mut cs, p + 1)?;
        }
        let mut next = T::ZERO;
        for p in (lo..hi).rev() {
            let (Some(row), Some(b), Some(x)) = (rows.get(p), buf.get(p), d.get_mut(p)) else {
                return None;
            };
            let v = if row.is_off() {
                b[0]
            } else {
                b[0] - row.cp * next
            };
            if !v.is_finite() {
                return None;
            }
            *x = v;
            next = v;
        }
        Some(())
    }

    /// Pass 4, row `j`: the largest residual |L_x(a) − rhs_x| of the row's switched-on cells,
    /// and the nonhydrostatic bed pressure p_nh/ρ = h²Γ/2 + hΛ (m²/s², eq. 32 at the bed, module
    /// documentation): p_Q − (h²/2) ∇·a + h a·∇z_b, the divergence centred as in L, 0 where
    /// switched off (the cell is hydrostatic), into `pnh` (the row's).
    ///
    /// On entry `pnh` holds p_Q and the x `rows` the terms of a_y in each row as the last
    /// x-sweep saw them (`Self::sweep`'s `keep`, `LineRow::held`). That sweep solved the x rows
    /// exactly with those terms, and the y-sweep after it the y rows with the final a_x, so L(a) − rhs is the change of those terms
    /// in the x rows and 0 (to round-off) in the y rows: the residual needs no second
    /// application of L. On a grid one cell wide (`one`: nx = 1 or ny = 1) the x rows have no
    /// terms in a_y (derivatives across the one cell, [`Self::single`]) and the residual is 0:
    /// they are not made. Reads everything; `buf` (at least the row's length) is work space.
    /// `None` on a non-finite result or storage too short.
    pub(crate) fn finish<K: EarthSlot<T>>(
        &self,
        sys: &NhSystem<'_, T, K>,
        (j, one): (usize, bool),
        buf: &mut [[T; 3]],
        (pnh, rows): (&mut [T], &[LineRow<T>]),
    ) -> Option<T> {
        let v = LineView::new(sys, Axis::X, j);
        let start = j.checked_mul(v.len)?;
        let line = start..start.checked_add(v.len)?;
        let own = sys.d.first()?.get(line)?;
        let buf = buf.get_mut(..v.len)?;
        let (lo, hi) = sys.range(Axis::X, j);
        let pnh = pnh.get_mut(..v.len)?;
        let rows = rows.get(..v.len)?;
        // Outside the span: switched off, p_nh = 0.
        pnh.get_mut(..lo)?.fill(T::ZERO);
        pnh.get_mut(hi..)?.fill(T::ZERO);
        let mut most = T::ZERO;
        if lo >= hi {
            return Some(most);
        }
        v.across(buf, (lo, hi))?;
        let mut cs = match one {
            true => None,
            false => Some(v.coefs_at(lo)?),
        };
        for p in lo..hi {
            let (Some(&ax), Some(out), Some(row)) = (own.get(p), pnh.get_mut(p), rows.get(p))
            else {
                return None;
            };
            let s = v.stencil(p)?;
            let c = s.c;
            let coefs = cs;
            if let Some(cs) = cs.as_mut() {
                v.roll(cs, p + 1)?;
            }
            let val = if c.is_on() {
                if let Some(coefs) = coefs {
                    let r = v.rest(&coefs, buf, p)? - row.held();
                    if !r.is_finite() {
                        return None;
                    }
                    most = most.max(r.abs());
                }
                let lo = s.gw.is_none().then(|| own.get(p.wrapping_sub(1)).copied());
                let hi = s.ge.is_none().then(|| own.get(p + 1).copied());
                let div_x = v.along_div(
                    ax,
                    lo.map(Option::unwrap_or_default),
                    hi.map(Option::unwrap_or_default),
                );
                let b = buf.get(p)?;
                let a = [ax, b[1]];
                let h = c.depth();
                *out - h * h * T::from_f64(0.5) * (div_x + b[2])
                    + h * (a[0] * c.gb[0] + a[1] * c.gb[1])
            } else {
                T::ZERO
            };
            if !val.is_finite() {
                return None;
            }
            *out = val;
        }
        Some(most)
    }

    /// Pass 5: turns a cell's solved acceleration component along `axis` (a_x or a_y) into
    /// that of the correction D = a − a_h (0 where switched off, where a = a_h).
    #[inline]
    pub(crate) fn to_correction<K: EarthSlot<T>>(field: &NhField<T, K>, axis: Axis, a: &mut T) {
        *a -= pick(field.ah, comp(axis));
    }
}
