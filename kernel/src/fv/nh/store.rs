//! The storage of the correction: the view the solve works on ([`NhMut`]), the view its
//! results are read through ([`NhRef`]), and the kernel's fixed-size storage ([`NhScratch`]).
//!
//! Per cell the solve keeps its fields ([`NhField`], with the earth pressure coefficients where
//! the storage's [`EarthSlot`] keeps them), one factored row of each line's system ([`LineRow`], x rows
//! row-major, y rows column-major), the two components of the acceleration (a_x row-major, a_y
//! column-major: a during a solve, the correction D after it) and the nonhydrostatic bed
//! pressure; per line a work buffer. What a solve needs only between two of its passes lives
//! in storage that holds nothing else then: the stage rates a step carries from its first
//! stage's solve to the second's, and P_Q from pass 1 to the factoring (over the cell's last
//! rate, which pass 1 reads just before), in the x rows (no system in them then); the breaking criterion's steep-pair distances, from before pass 1 to
//! pass 1, in the y rows (no system in them until the y factoring after pass 1,
//! [`super::SteepSlot`]); p_Q from pass 1 to the bed pressure in the bed pressure's storage; the
//! last x-sweep's terms of a_y, which the residual reads, in the x rows' right-hand side, read
//! by then. The host's grid owns the same arrays as `Vec`s and lends them as the same view.

use super::lines::LineRow;
use super::{EarthSlot, NhField};
use crate::Real;

/// The arrays of the correction as a storage lends them, every per-cell slice `nx * ny` long
/// (`line_x` at least `nx`, `line_y` at least `ny`, `residual` 2), or all empty (no correction).
#[derive(Debug)]
pub struct NhArrays<'a, T, K = [T; 2]> {
    /// The fields of pass 1, row-major (with the earth pressure coefficients where `K` keeps
    /// them, [`EarthSlot`]).
    pub fields: &'a mut [NhField<T, K>],
    /// The x lines' rows, row-major; between the solves of a step, the stage rates (the
    /// hyperbolic rates of the state being solved for, then the first stage's whole rate),
    /// which the rows' storage holds while no system is in it.
    pub rows_x: &'a mut [LineRow<T>],
    /// The y lines' rows, column-major; from a solve's start to its pass 1, the breaking
    /// criterion's steep-pair distances (row-major), which the rows' storage holds while no
    /// system is in it.
    pub rows_y: &'a mut [LineRow<T>],
    /// a_x during a solve, D_x after it (m/s²), row-major.
    pub ax: &'a mut [T],
    /// a_y during a solve, D_y after it (m/s²), column-major.
    pub ay: &'a mut [T],
    /// The nonhydrostatic bed pressure p_nh/ρ (m²/s²), row-major (during a solve, from pass 1
    /// to the bed pressure's, p_Q).
    pub pnh: &'a mut [T],
    /// Work of an x line.
    pub line_x: &'a mut [[T; 3]],
    /// Work of a y line.
    pub line_y: &'a mut [[T; 3]],
    /// The relative residual of the latest solve and the largest since it was reset.
    pub residual: &'a mut [T],
}

/// The correction's storage lent to a solve.
#[derive(Debug)]
pub struct NhMut<'a, T, K = [T; 2]> {
    pub(crate) a: NhArrays<'a, T, K>,
}

impl<'a, T: Real, K: EarthSlot<T>> NhMut<'a, T, K> {
    /// The view of `arrays`. Their lengths are checked where a solve uses them.
    pub fn new(arrays: NhArrays<'a, T, K>) -> Self {
        NhMut { a: arrays }
    }

    /// No storage: what a grid without a dispersive part lends.
    pub fn none() -> Self {
        NhMut {
            a: NhArrays {
                fields: &mut [],
                rows_x: &mut [],
                rows_y: &mut [],
                ax: &mut [],
                ay: &mut [],
                pnh: &mut [],
                line_x: &mut [],
                line_y: &mut [],
                residual: &mut [],
            },
        }
    }

    /// Whether the arrays hold `nx` × `ny` cells.
    pub(crate) fn fits(&self, nx: usize, ny: usize) -> bool {
        let n = nx.saturating_mul(ny);
        let a = &self.a;
        [
            a.fields.len(),
            a.rows_x.len(),
            a.rows_y.len(),
            a.ax.len(),
            a.ay.len(),
            a.pnh.len(),
        ]
        .iter()
        .all(|&l| l == n)
            && a.line_x.len() >= nx
            && a.line_y.len() >= ny
            && a.residual.len() == 2
    }

    /// The results, read-only.
    pub fn as_ref(&self) -> NhRef<'_, T, K> {
        NhRef {
            fields: self.a.fields,
            ax: self.a.ax,
            ay: self.a.ay,
            pnh: self.a.pnh,
            residual: self.a.residual,
        }
    }
}

/// The results of the latest solve, read-only: the correction, the bed pressure, the switch and
/// the residual. Everything reads as 0 (or off) where the storage has no cell.
#[derive(Debug, Clone, Copy)]
pub struct NhRef<'a, T, K = [T; 2]> {
    fields: &'a [NhField<T, K>],
    ax: &'a [T],
    ay: &'a [T],
    pnh: &'a [T],
    residual: &'a [T],
}

impl<'a, T: Real, K: EarthSlot<T>> NhRef<'a, T, K> {
    /// The results in `fields`, `ax`, `ay`, `pnh` and `residual` as [`NhArrays`] describes
    /// them (for a storage's [`NhStore::read`]).
    pub fn of(
        fields: &'a [NhField<T, K>],
        ax: &'a [T],
        ay: &'a [T],
        pnh: &'a [T],
        residual: &'a [T],
    ) -> Self {
        NhRef {
            fields,
            ax,
            ay,
            pnh,
            residual,
        }
    }

    /// Cells along y, from the storage (a_y is column-major).
    fn ny(&self, nx: usize) -> usize {
        self.ay.len().checked_div(nx).unwrap_or(0)
    }

    /// The correction D = (D_x, D_y) (m/s²) of cell (i, j) of a grid `nx` cells wide.
    pub fn correction(&self, nx: usize, i: usize, j: usize) -> [T; 2] {
        let ny = self.ny(nx);
        if i >= nx || j >= ny {
            return [T::ZERO; 2];
        }
        [self.ax.get(j * nx + i), self.ay.get(i * ny + j)].map(|x| x.copied().unwrap_or_default())
    }

    /// The nonhydrostatic bed pressure p_nh/ρ (m²/s², eq. 32 at the bed) of cell `k`
    /// (row-major): 0 in a switched-off cell.
    #[inline]
    pub fn bed_pressure_nh(&self, k: usize) -> T {
        self.pnh.get(k).copied().unwrap_or_default()
    }

    /// The nonhydrostatic bed pressure of every cell, row-major (empty without storage).
    pub fn bed_pressures_nh(&self) -> &[T] {
        self.pnh
    }

    /// The fields of cell `k` (row-major) in the latest solve.
    #[cfg(test)]
    pub(crate) fn field(&self, k: usize) -> NhField<T, K> {
        self.fields.get(k).copied().unwrap_or_default()
    }

    /// Whether cell `k` (row-major) was switched on in the latest solve.
    pub fn is_on(&self, k: usize) -> bool {
        self.fields.get(k).is_some_and(NhField::is_on)
    }

    /// The relative residual max |L(a) − rhs| / max |rhs| of the latest solve.
    pub fn residual(&self) -> T {
        self.residual.first().copied().unwrap_or_default()
    }

    /// The largest relative residual since the storage's residual was reset.
    pub fn worst_residual(&self) -> T {
        self.residual.get(1).copied().unwrap_or_default()
    }
}

/// Storage of the correction that a grid carries: lends it as a view. `()` is no storage.
pub trait NhStore<T: Real> {
    /// Where the fields keep the earth pressure coefficients ([`EarthSlot`]).
    type K: EarthSlot<T>;
    /// Zeroed storage, as a constant: a grid can then be made at compile time (a firmware's
    /// grid in a `static`, without a copy on the stack).
    const BLANK: Self;
    /// The arrays, for a solve.
    fn view(&mut self) -> NhMut<'_, T, Self::K>;
    /// The results.
    fn read(&self) -> NhRef<'_, T, Self::K>;
    /// Forgets the largest residual.
    fn reset_residual(&mut self) {
        if let Some(w) = self.view().a.residual.get_mut(1) {
            *w = T::ZERO;
        }
    }
    /// Zeroes the storage in place (the warm start and the residuals included).
    fn clear(&mut self) {
        let a = self.view().a;
        a.fields.fill(NhField::default());
        a.rows_x.fill(LineRow::default());
        a.rows_y.fill(LineRow::default());
        for x in [a.ax, a.ay, a.pnh, a.residual] {
            x.fill(T::ZERO);
        }
        for x in [a.line_x, a.line_y] {
            x.fill([T::ZERO; 3]);
        }
    }
}

impl<T: Real> NhStore<T> for () {
    type K = ();
    const BLANK: Self = ();
    fn view(&mut self) -> NhMut<'_, T, ()> {
        NhMut::none()
    }
    fn read(&self) -> NhRef<'_, T, ()> {
        NhRef {
            fields: &[],
            ax: &[],
            ay: &[],
            pnh: &[],
            residual: &[],
        }
    }
}

/// The kernel's storage of the correction for NX × NY cells: f32 64 bytes per cell, f64 128
/// (the fields 28/56, the two lines' rows 24/48, a_x, a_y and p_nh 12/24), and a work buffer
/// of three numbers per cell of a line. With `K` = `()` the fields keep no earth pressure
/// coefficients ([`EarthSlot`]: a law with one K), 56 bytes per cell in f32, 112 in f64.
#[derive(Debug, Clone, PartialEq)]
pub struct NhScratch<T, const NX: usize, const NY: usize, K = [T; 2]> {
    fields: [[NhField<T, K>; NX]; NY],
    rows_x: [[LineRow<T>; NX]; NY],
    rows_y: [[LineRow<T>; NY]; NX],
    ax: [[T; NX]; NY],
    ay: [[T; NY]; NX],
    pnh: [[T; NX]; NY],
    line_x: [[T; 3]; NX],
    line_y: [[T; 3]; NY],
    residual: [T; 2],
}

impl<T: Real, const NX: usize, const NY: usize, K: EarthSlot<T>> Default
    for NhScratch<T, NX, NY, K>
{
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const NX: usize, const NY: usize, K: EarthSlot<T>> NhScratch<T, NX, NY, K> {
    /// Zeroed storage.
    pub const fn new() -> Self {
        <Self as NhStore<T>>::BLANK
    }
}

impl<T: Real, const NX: usize, const NY: usize, K: EarthSlot<T>> NhStore<T>
    for NhScratch<T, NX, NY, K>
{
    type K = K;
    const BLANK: Self = NhScratch {
        fields: [[NhField::ZERO; NX]; NY],
        rows_x: [[LineRow::ZERO; NX]; NY],
        rows_y: [[LineRow::ZERO; NY]; NX],
        ax: [[T::ZERO; NX]; NY],
        ay: [[T::ZERO; NY]; NX],
        pnh: [[T::ZERO; NX]; NY],
        line_x: [[T::ZERO; 3]; NX],
        line_y: [[T::ZERO; 3]; NY],
        residual: [T::ZERO; 2],
    };
    fn view(&mut self) -> NhMut<'_, T, K> {
        NhMut::new(NhArrays {
            fields: self.fields.as_flattened_mut(),
            rows_x: self.rows_x.as_flattened_mut(),
            rows_y: self.rows_y.as_flattened_mut(),
            ax: self.ax.as_flattened_mut(),
            ay: self.ay.as_flattened_mut(),
            pnh: self.pnh.as_flattened_mut(),
            line_x: &mut self.line_x,
            line_y: &mut self.line_y,
            residual: &mut self.residual,
        })
    }
    fn read(&self) -> NhRef<'_, T, K> {
        NhRef {
            fields: self.fields.as_flattened(),
            ax: self.ax.as_flattened(),
            ay: self.ay.as_flattened(),
            pnh: self.pnh.as_flattened(),
            residual: &self.residual,
        }
    }
}
