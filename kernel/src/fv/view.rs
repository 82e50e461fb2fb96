//! Views of a grid's storage: what the step reads ([`StateRef`]) and what it writes
//! ([`GridMut`]), over slices, whatever owns them.
//!
//! The kernel's fixed-size [`super::Grid`] and the host's `Vec`-backed grid each lend their
//! arrays as a [`GridMut`] (as heapless's `Vec<T, N>` lends a `VecView`), so that the step is
//! written once, for the view. Cell (i, j) is element `j * nx + i` of every per-cell slice: rows
//! from the south, x fastest.

use super::cell::{Axis, Cell, LineCell};
use super::riemann::Face;
use super::stencil::Column;
use crate::{Error, Real};

/// A grid's state as the passes of a step read it: size, spacing, cells, bed, and the state at
/// the start of the step (for the static faces of [`super::ops`]).
#[derive(Debug, Clone, Copy)]
pub struct StateRef<'a, T> {
    pub(crate) nx: usize,
    pub(crate) ny: usize,
    pub(crate) spacing: (T, T),
    pub(crate) cells: &'a [Cell<T>],
    pub(crate) zb: &'a [T],
    /// The state when the step began, or empty (then no cell counts as at rest).
    pub(crate) start: &'a [Cell<T>],
    /// Which cells are solid (walls inside the grid), or empty: none.
    pub(crate) solid: &'a [bool],
}

impl<'a, T: Real> StateRef<'a, T> {
    /// Cells along x and y.
    #[inline]
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Cell size (dx, dy) (m).
    #[inline]
    pub fn spacing(&self) -> (T, T) {
        self.spacing
    }

    /// The index of cell (i, j), if i is inside (the slices' own bounds check j).
    #[inline]
    pub(crate) fn index(&self, i: usize, j: usize) -> Option<usize> {
        (i < self.nx).then(|| j * self.nx + i)
    }

    /// Whether cell `m` of line `line` along `axis` is solid (false outside the grid).
    #[inline]
    pub(crate) fn is_solid(&self, axis: Axis, line: usize, m: isize) -> bool {
        if self.solid.is_empty() || m < 0 {
            return false;
        }
        let (i, j) = match axis {
            Axis::X => (m as usize, line),
            Axis::Y => (line, m as usize),
        };
        self.index(i, j)
            .and_then(|k| self.solid.get(k))
            .is_some_and(|&s| s)
    }

    /// Whether cell (i, j) is solid.
    #[inline]
    pub(crate) fn solid_at(&self, i: usize, j: usize) -> bool {
        !self.solid.is_empty()
            && self
                .index(i, j)
                .and_then(|k| self.solid.get(k))
                .is_some_and(|&s| s)
    }

    /// Whether cell (i, j) was at rest (zero momentum; a dry cell always is) when the step began.
    #[inline]
    pub(crate) fn at_rest(&self, i: usize, j: usize) -> bool {
        self.index(i, j).is_some_and(|k| self.rest_at(k))
    }

    /// Whether the cell at row-major index `k` was at rest when the step began (none beyond
    /// the grid).
    #[inline(always)]
    fn rest_at(&self, k: usize) -> bool {
        self.start
            .get(k)
            .is_some_and(|c| c.hu == T::ZERO && c.hv == T::ZERO)
    }

    /// Cells along `axis`.
    #[inline]
    pub(crate) fn len(&self, axis: Axis) -> usize {
        match axis {
            Axis::X => self.nx,
            Axis::Y => self.ny,
        }
    }

    /// Cell `m` of line `line` along `axis` (clamped to the line), in the line frame.
    #[inline]
    pub(crate) fn line_cell(&self, axis: Axis, line: usize, m: usize) -> LineCell<T> {
        let m = m.min(self.len(axis).saturating_sub(1));
        let k = self.line_index(axis, line, m);
        let cell = self.cells.get(k).copied();
        let z = self.zb.get(k).copied();
        LineCell::new(cell.unwrap_or_default(), z.unwrap_or_default(), axis)
    }

    /// The row-major index of cell `m` (< the line's length) of line `line` (< the lines
    /// across) along `axis`: the arrays' own bounds tests guard the reads.
    #[inline(always)]
    pub(crate) fn line_index(&self, axis: Axis, line: usize, m: usize) -> usize {
        match axis {
            Axis::X => line.wrapping_mul(self.nx).wrapping_add(m),
            Axis::Y => m.wrapping_mul(self.nx).wrapping_add(line),
        }
    }

    /// Whether cell `m` (< the line's length) of line `line` along `axis` was at rest when the
    /// step began ([`Self::at_rest`]).
    #[inline(always)]
    pub(crate) fn line_at_rest(&self, axis: Axis, line: usize, m: usize) -> bool {
        self.rest_at(self.line_index(axis, line, m))
    }
}

/// The arrays a storage lends to a step, each `nx * ny` long but `faces` (at least `nx`, or
/// empty beside a column cache), `columns` (at least `nx`, or empty), `spans` (`ny`),
/// `solid` (`nx * ny`, or empty where no cell is solid) and `erodible` (`nx * ny`, or empty).
#[derive(Debug)]
pub struct Arrays<'a, T> {
    /// The time of the state (s).
    pub t: &'a mut T,
    /// The state.
    pub cells: &'a mut [Cell<T>],
    /// The bed (m).
    pub zb: &'a [T],
    /// Solid cells: walls inside the grid, which hold no mass; empty if there are none.
    pub solid: &'a [bool],
    /// Work: the state at the start of the step.
    pub start: &'a mut [Cell<T>],
    /// Work: the rate of the state.
    pub rate: &'a mut [[T; 3]],
    /// Work: one row of faces (their fluxes and face values, [`Face`]) where the storage lends
    /// no column cache (empty beside one: the cache holds the row, and a line has no y faces).
    pub faces: &'a mut [Face<T>],
    /// Work: the column cache of the rates pass ([`Column`]: a row of faces and each column's y
    /// roll), or empty: a storage with one (at least `nx` long) has each cell fetched and
    /// prepared once for its y faces, one without has them made one by one, to the same bits.
    pub columns: &'a mut [Column<T>],
    /// The erodible depth of each cell (m, [`super::entrain`]); empty where the storage has no
    /// erodible layer.
    pub erodible: &'a mut [T],
    /// The step's active region, the columns [lo, hi) of each row (`ny` of them,
    /// [`super::step`]), kept from one step to the next: outside a row's span no cell holds
    /// anything and `start` is `cells`, so that the next step reads only the spans. A storage
    /// sets a row whole ([0, nx]) where it changes the row's cells other than by a step (and
    /// every row when it is made).
    pub spans: &'a mut [[usize; 2]],
}

/// A grid's storage lent to a step: size, spacing, time, state, bed and the step's work arrays.
#[derive(Debug)]
pub struct GridMut<'a, T> {
    pub(crate) nx: usize,
    pub(crate) ny: usize,
    pub(crate) spacing: (T, T),
    pub(crate) a: Arrays<'a, T>,
}

impl<'a, T: Real> GridMut<'a, T> {
    /// The view of `arrays` as a grid of `nx` × `ny` cells of size `spacing` = (dx, dy) (m).
    /// Fails if a slice is not as long as [`Arrays`] says.
    pub fn new(
        nx: usize,
        ny: usize,
        spacing: (T, T),
        arrays: Arrays<'a, T>,
    ) -> Result<Self, Error> {
        let n = nx
            .checked_mul(ny)
            .filter(|&n| n > 0)
            .ok_or(Error::Storage {
                what: "grid cells",
                needed: 1,
                provided: 0,
            })?;
        let lens = [
            ("grid cells", arrays.cells.len(), n),
            ("bed elevations", arrays.zb.len(), n),
            ("grid start cells", arrays.start.len(), n),
            ("grid rates", arrays.rate.len(), n),
            (
                "solid cells",
                arrays.solid.len(),
                if arrays.solid.is_empty() { 0 } else { n },
            ),
            ("active row spans", arrays.spans.len(), ny),
            (
                "erodible depths",
                arrays.erodible.len(),
                if arrays.erodible.is_empty() { 0 } else { n },
            ),
        ];
        for (what, provided, needed) in lens {
            if provided != needed {
                return Err(Error::Storage {
                    what,
                    needed,
                    provided,
                });
            }
        }
        if !arrays.columns.is_empty() && arrays.columns.len() < nx {
            return Err(Error::Storage {
                what: "column cache",
                needed: nx,
                provided: arrays.columns.len(),
            });
        }
        if arrays.columns.is_empty() && arrays.faces.len() < nx {
            return Err(Error::Storage {
                what: "face row",
                needed: nx,
                provided: arrays.faces.len(),
            });
        }
        Ok(GridMut {
            nx,
            ny,
            spacing,
            a: arrays,
        })
    }

    /// The view without its checks, for storages whose types guarantee the lengths.
    pub(crate) fn checked(nx: usize, ny: usize, spacing: (T, T), a: Arrays<'a, T>) -> Self {
        GridMut { nx, ny, spacing, a }
    }

    /// Cells along x and y.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The time of the state (s).
    pub fn time(&self) -> T {
        *self.a.t
    }

    /// Sets the time of the state (s, in [`crate::limits::TIME`]).
    pub fn set_time(&mut self, t: T) -> Result<(), Error> {
        *self.a.t = crate::limits::TIME.check("t", t)?;
        Ok(())
    }
}
