//! The kernel's fixed-size grid: all storage in the type, sized at compile time.

use super::cell::Cell;
use super::entrain::ErodibleStore;
use super::exec::Serial;
use super::model::{Storage, Views};
use super::nh::{NhRef, NhStore};
use super::riemann::Face;
use super::stencil::{Column, ColumnStore, FaceRow};
use super::view::{Arrays, GridMut};
use crate::{Error, Real, limits};

/// A grid of NX × NY cells of size dx × dy with its bed, state, time, the step's work arrays,
/// the dispersive part's storage `S` (`()`: none; [`super::NhScratch`] for
/// [`super::Boussinesq`]) and the erodible layer `B` (`()`: none; [`super::Erodible`] for a law
/// that entrains, [`super::Entraining`]).
///
/// Cell (i, j) has its centre at ((i + ½) dx, (j + ½) dy). A cell may be solid
/// ([`Self::set_solid`]): a wall inside the grid (see solid cells in [`super::ops`]).
/// `size_of::<Grid<f32, NX, NY>>()` is 41 NX NY + 44 NX bytes and 2 NY + a few words: the
/// state, a copy of it for the two-stage step, the rate, the bed, the solid mask, the rates
/// pass's work row `W` (a row of faces, [`FaceRow`]) and the active region's span of each row
/// ([`super::step`]); with `W` = [`Columns`](super::Columns) the work row is the column cache
/// (about 220 NX bytes in f32 instead of 44 NX: each column's y faces rolled from row to row as
/// a row's x faces are, [`ColumnStore`]).
#[derive(Debug, PartialEq)]
pub struct Grid<T, const NX: usize, const NY: usize, S = (), B = (), W = FaceRow<T, NX>> {
    cells: [[Cell<T>; NX]; NY],
    zb: [[T; NX]; NY],
    start: [[Cell<T>; NX]; NY],
    rate: [[[T; 3]; NX]; NY],
    spans: [[usize; 2]; NY],
    solid: [[bool; NX]; NY],
    any_solid: bool,
    dx: T,
    dy: T,
    t: T,
    nh: S,
    erodible: B,
    work: W,
}

/// `clone_from` copies field by field into the grid it is given, so that a firmware's working
/// copy (the station's, every reading) is made in place: the derived one built the whole grid
/// as a temporary on the stack first.
impl<T: Copy, const NX: usize, const NY: usize, S: Clone, B: Clone, W: Clone> Clone
    for Grid<T, NX, NY, S, B, W>
{
    fn clone(&self) -> Self {
        Grid {
            cells: self.cells,
            zb: self.zb,
            start: self.start,
            rate: self.rate,
            spans: self.spans,
            solid: self.solid,
            any_solid: self.any_solid,
            dx: self.dx,
            dy: self.dy,
            t: self.t,
            nh: self.nh.clone(),
            erodible: self.erodible.clone(),
            work: self.work.clone(),
        }
    }

    fn clone_from(&mut self, src: &Self) {
        self.cells = src.cells;
        self.zb = src.zb;
        self.start = src.start;
        self.rate = src.rate;
        self.spans = src.spans;
        self.solid = src.solid;
        self.any_solid = src.any_solid;
        self.dx = src.dx;
        self.dy = src.dy;
        self.t = src.t;
        self.nh.clone_from(&src.nh);
        self.erodible.clone_from(&src.erodible);
        self.work.clone_from(&src.work);
    }
}

impl<
    T: Real,
    const NX: usize,
    const NY: usize,
    S: NhStore<T>,
    B: ErodibleStore<T>,
    W: ColumnStore<T>,
> Grid<T, NX, NY, S, B, W>
{
    const SIZE_OK: () = assert!(NX > 0 && NY > 0, "a grid has at least one cell");

    /// A dry grid at t = 0 with cells `dx` × `dy` (m) over the bed `zb` (m), `zb[j][i]` at cell
    /// (i, j).
    ///
    /// Returns the grid by value; a firmware build with little stack makes it in place with
    /// [`Self::blank`] and [`Self::reset`] instead.
    pub fn new(dx: T, dy: T, zb: [[T; NX]; NY]) -> Result<Self, Error> {
        let mut g = Self::blank();
        g.reset(dx, dy, &zb)?;
        Ok(g)
    }

    /// A dry grid with 1 m cells over a flat bed at 0 m at t = 0: storage for [`Self::reset`].
    /// A constant function, so that a firmware can keep its grid in a `static` (made at
    /// compile time, in `.bss`) rather than build it on the stack.
    pub const fn blank() -> Self {
        let () = Self::SIZE_OK;
        Grid {
            cells: [[Cell::DRY; NX]; NY],
            zb: [[T::ZERO; NX]; NY],
            start: [[Cell::DRY; NX]; NY],
            rate: [[[T::ZERO; 3]; NX]; NY],
            spans: [[0, NX]; NY],
            solid: [[false; NX]; NY],
            any_solid: false,
            dx: T::ONE,
            dy: T::ONE,
            t: T::ZERO,
            nh: S::BLANK,
            erodible: B::BLANK,
            work: W::BLANK,
        }
    }

    /// Makes this grid, in place, the dry grid of [`Grid::new`] at t = 0 with cells `dx` × `dy`
    /// (m) over the bed `zb` (m), no cell solid, and zeroes the dispersive part's storage. Checks everything
    /// first: on an error the grid is unchanged.
    pub fn reset(&mut self, dx: T, dy: T, zb: &[[T; NX]; NY]) -> Result<(), Error> {
        limits::DX.check("dx", dx)?;
        limits::DX.check("dy", dy)?;
        for row in zb.iter() {
            for &z in row.iter() {
                limits::ELEVATION.check("zb", z)?;
            }
        }
        for row in self.cells.iter_mut().chain(self.start.iter_mut()) {
            row.fill(Cell::default());
        }
        for row in self.rate.iter_mut() {
            row.fill([T::ZERO; 3]);
        }
        let (faces, columns) = self.work.work();
        faces.fill(Face::ZERO);
        columns.fill(Column::ZERO);
        self.spans.fill([0, NX]);
        for row in self.solid.iter_mut() {
            row.fill(false);
        }
        self.any_solid = false;
        self.nh.clear();
        self.erodible.depths_mut().fill(T::ZERO);
        self.zb.clone_from(zb);
        (self.dx, self.dy, self.t) = (dx, dy, T::ZERO);
        Ok(())
    }

    /// Sets the time of the state (s, in [`limits::TIME`]).
    pub fn set_time(&mut self, t: T) -> Result<(), Error> {
        self.t = limits::TIME.check("t", t)?;
        Ok(())
    }

    /// The time of the state (s).
    pub fn time(&self) -> T {
        self.t
    }

    /// Sets cell (i, j): depth in [`limits::DEPTH`], momenta giving velocities in
    /// [`limits::SPEED`]; a solid cell takes no mass.
    pub fn set(&mut self, i: usize, j: usize, c: Cell<T>) -> Result<(), Error> {
        check_cell(&c)?;
        if i >= NX {
            return Err(Error::invalid(
                "i",
                i as f64,
                "0 <= i < nx (a cell inside the grid)",
            ));
        }
        let (Some(slot), Some(&solid)) = (
            self.cells.get_mut(j).and_then(|r| r.get_mut(i)),
            self.solid.get(j).and_then(|r| r.get(i)),
        ) else {
            return Err(Error::invalid(
                "j",
                j as f64,
                "0 <= j < ny (a cell inside the grid)",
            ));
        };
        if solid && c != Cell::DRY {
            return Err(Error::invalid(
                "h",
                c.h.to_f64(),
                "0 in a solid cell (a wall holds no mass)",
            ));
        }
        *slot = c;
        // The next step reads the whole row (`Arrays::spans`).
        if let Some(span) = self.spans.get_mut(j) {
            *span = [0, NX];
        }
        Ok(())
    }

    /// Makes cell (i, j) solid (a wall inside the grid: its state becomes dry) or fluid again
    /// (dry).
    pub fn set_solid(&mut self, i: usize, j: usize, solid: bool) -> Result<(), Error> {
        if i >= NX {
            return Err(Error::invalid(
                "i",
                i as f64,
                "0 <= i < nx (a cell inside the grid)",
            ));
        }
        let (Some(s), Some(c)) = (
            self.solid.get_mut(j).and_then(|r| r.get_mut(i)),
            self.cells.get_mut(j).and_then(|r| r.get_mut(i)),
        ) else {
            return Err(Error::invalid(
                "j",
                j as f64,
                "0 <= j < ny (a cell inside the grid)",
            ));
        };
        (*s, *c) = (solid, Cell::DRY);
        if let Some(span) = self.spans.get_mut(j) {
            *span = [0, NX];
        }
        if let (true, Some(e)) = (solid, self.erodible.depths_mut().get_mut(j * NX + i)) {
            *e = T::ZERO;
        }
        self.any_solid = self.solid.iter().flatten().any(|&s| s);
        Ok(())
    }

    /// The solid mask, `solid()[j][i]` for cell (i, j).
    pub fn solid(&self) -> &[[bool; NX]; NY] {
        &self.solid
    }

    /// The state, `cells()[j][i]` for cell (i, j).
    pub fn cells(&self) -> &[[Cell<T>; NX]; NY] {
        &self.cells
    }

    /// The bed, `zb()[j][i]` for cell (i, j).
    pub fn bed(&self) -> &[[T; NX]; NY] {
        &self.zb
    }

    /// Cell size (dx, dy) (m).
    pub fn spacing(&self) -> (T, T) {
        (self.dx, self.dy)
    }

    /// Total volume Σ h dx dy (m³).
    pub fn volume(&self) -> T {
        let mut s = T::ZERO;
        for row in self.cells.iter() {
            for c in row.iter() {
                s += c.h;
            }
        }
        s * self.dx * self.dy
    }

    /// The erodible depths (m), row-major from the south (cell (i, j) at `j * NX + i`); empty
    /// without an erodible layer (`B = ()`).
    pub fn erodible(&self) -> &[T] {
        self.erodible.depths()
    }

    /// Sets the erodible depth of cell (i, j) (m, in [`limits::ERODIBLE`]; 0 on a solid cell).
    /// Fails on a grid without an erodible layer.
    pub fn set_erodible(&mut self, i: usize, j: usize, depth: T) -> Result<(), Error> {
        limits::ERODIBLE.check("erodible depth", depth)?;
        let solid = self.solid.get(j).and_then(|r| r.get(i)).copied();
        let len = self.erodible.depths().len();
        let slot = (i < NX)
            .then(|| j * NX + i)
            .and_then(|k| self.erodible.depths_mut().get_mut(k));
        match (slot, solid) {
            (Some(e), Some(solid)) => {
                *e = if solid { T::ZERO } else { depth };
                Ok(())
            }
            _ if len == 0 => Err(Error::Storage {
                what: "erodible depths (a grid with the Erodible layer)",
                needed: NX * NY,
                provided: 0,
            }),
            _ => Err(Error::invalid(
                "i, j",
                (j * NX + i) as f64,
                "a cell inside the grid",
            )),
        }
    }

    /// The dispersive part's results from the latest solve.
    pub fn nh(&self) -> NhRef<'_, T, S::K> {
        self.nh.read()
    }

    /// Forgets the dispersive part's largest residual.
    pub fn reset_residual(&mut self) {
        self.nh.reset_residual();
    }
}

impl<
    T: Real,
    const NX: usize,
    const NY: usize,
    S: NhStore<T>,
    B: ErodibleStore<T>,
    W: ColumnStore<T>,
> Storage<T> for Grid<T, NX, NY, S, B, W>
{
    type Exec = Serial;
    type K = S::K;

    fn time(&self) -> T {
        self.t
    }

    fn views(&mut self) -> Result<Views<'_, T, S::K>, Error> {
        let (faces, columns) = self.work.work();
        let arrays = Arrays {
            t: &mut self.t,
            cells: self.cells.as_flattened_mut(),
            zb: self.zb.as_flattened(),
            solid: if self.any_solid {
                self.solid.as_flattened()
            } else {
                &[]
            },
            start: self.start.as_flattened_mut(),
            rate: self.rate.as_flattened_mut(),
            faces,
            columns,
            erodible: self.erodible.depths_mut(),
            spans: &mut self.spans,
        };
        Ok((
            GridMut::checked(NX, NY, (self.dx, self.dy), arrays),
            self.nh.view(),
        ))
    }
}

/// Checks a cell's state: depth in [`limits::DEPTH`], velocities in [`limits::SPEED`], no
/// momentum without depth. The kernel's and the host's grids both set cells with it.
pub fn check_cell<T: Real>(c: &Cell<T>) -> Result<(), Error> {
    limits::DEPTH.check("h", c.h)?;
    if c.h > T::ZERO {
        limits::SPEED.check("u", c.hu / c.h)?;
        limits::SPEED.check("v", c.hv / c.h)?;
    } else if c.hu != T::ZERO || c.hv != T::ZERO {
        return Err(Error::invalid(
            "hu",
            c.hu.to_f64(),
            "no momentum in a cell without depth",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
