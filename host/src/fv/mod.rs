//! The full 2-D solver on the host: any grid size, `Vec` storage, all cores.
//!
//! The host holds no step of its own: [`HostGrid`] is a storage of the kernel's
//! ([`talus_kernel::fv::Storage`]) that lends its `Vec`s as the kernel's views and runs the
//! kernel's passes on rayon's pool ([`Rayon`]), so that the kernel's one step
//! ([`talus_kernel::fv::Model::step`], [`talus_kernel::fv::Model::advance_to`]) drives it. In
//! f64 the host and the kernel give the same numbers to the last bit on the same scene (a test
//! checks it, with strips down to single lines).
//!
//! The scheme and the physics are chosen at run time from a scene; the enums of [`any`]
//! implement the kernel's traits by delegation, and [`any::AnyConfig`] is the config they make.

pub mod any;
mod exec;
pub mod nh;

pub use exec::Rayon;
pub use nh::HostNhScratch;

use talus_kernel::fv::{Arrays, Cell, FaceFlux, GridMut, NhMut, NhRef, NhStore, Storage};
use talus_kernel::{Error, Real, limits};

/// A grid of `nx` × `ny` cells of size `dx` × `dy` (m) with its bed, state, time, the step's
/// work arrays and, for a dispersive model, the correction's storage ([`Self::with_dispersion`]).
///
/// Cell (i, j) is `cells[j * nx + i]`, its centre at ((i + ½) dx, (j + ½) dy) in the grid's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct HostGrid<T> {
    nx: usize,
    ny: usize,
    dx: T,
    dy: T,
    t: T,
    cells: Vec<Cell<T>>,
    zb: Vec<T>,
    start: Vec<Cell<T>>,
    rate: Vec<[T; 3]>,
    faces: Vec<FaceFlux<T>>,
    nh: HostNhScratch<T>,
    exec: Rayon,
}

impl<T: Real> HostGrid<T> {
    /// A dry grid at t = 0 over the bed `zb` (row-major, `zb[j * nx + i]`), cells `dx` × `dy`
    /// (m), without the correction's storage.
    pub fn new(nx: usize, ny: usize, dx: T, dy: T, zb: Vec<T>) -> Result<Self, Error> {
        let n = nx
            .checked_mul(ny)
            .filter(|&n| n > 0)
            .ok_or(Error::Storage {
                what: "grid cells",
                needed: 1,
                provided: 0,
            })?;
        if zb.len() != n {
            return Err(Error::Storage {
                what: "bed elevations",
                needed: n,
                provided: zb.len(),
            });
        }
        limits::DX.check("dx", dx)?;
        limits::DX.check("dy", dy)?;
        for &z in &zb {
            limits::ELEVATION.check("zb", z)?;
        }
        Ok(HostGrid {
            nx,
            ny,
            dx,
            dy,
            t: T::ZERO,
            cells: vec![Cell::default(); n],
            zb,
            start: vec![Cell::default(); n],
            rate: vec![[T::ZERO; 3]; n],
            faces: vec![FaceFlux::default(); nx],
            nh: HostNhScratch::none(),
            exec: Rayon::default(),
        })
    }

    /// The same grid with (zeroed) storage for the Boussinesq correction: what a model with
    /// a dispersive part needs.
    pub fn with_dispersion(self) -> Self {
        HostGrid {
            nh: HostNhScratch::new(self.nx, self.ny),
            ..self
        }
    }

    /// The same grid with the executor `exec` (the strips of its passes).
    pub fn with_exec(self, exec: Rayon) -> Self {
        HostGrid { exec, ..self }
    }

    /// Cells along x and y.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Cell size (dx, dy) (m).
    pub fn spacing(&self) -> (T, T) {
        (self.dx, self.dy)
    }

    /// The time of the state (s).
    pub fn time(&self) -> T {
        self.t
    }

    /// Sets the time of the state (s, in [`limits::TIME`]).
    pub fn set_time(&mut self, t: T) -> Result<(), Error> {
        self.t = limits::TIME.check("t", t)?;
        Ok(())
    }

    /// The state, row-major.
    pub fn cells(&self) -> &[Cell<T>] {
        &self.cells
    }

    /// The bed, row-major (m).
    pub fn bed(&self) -> &[T] {
        &self.zb
    }

    /// The correction's results from the latest solve (empty without storage).
    pub fn nh(&self) -> NhRef<'_, T> {
        self.nh.read()
    }

    /// Forgets the correction's largest residual.
    pub fn reset_residual(&mut self) {
        self.nh.reset_residual();
    }

    /// Sets cell (i, j), with the checks of the kernel's grid.
    pub fn set(&mut self, i: usize, j: usize, c: Cell<T>) -> Result<(), Error> {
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
        if i >= self.nx {
            return Err(Error::invalid(
                "i",
                i as f64,
                "0 <= i < nx (a cell inside the grid)",
            ));
        }
        if j >= self.ny {
            return Err(Error::invalid(
                "j",
                j as f64,
                "0 <= j < ny (a cell inside the grid)",
            ));
        }
        if let Some(slot) = self.cells.get_mut(j * self.nx + i) {
            *slot = c;
        }
        Ok(())
    }

    /// Total volume Σ h dx dy (m³), summed in row order (as the kernel does).
    pub fn volume(&self) -> T {
        let mut s = T::ZERO;
        for c in &self.cells {
            s += c.h;
        }
        s * self.dx * self.dy
    }
}

impl<T: Real> Storage<T> for HostGrid<T> {
    type Exec = Rayon;

    fn time(&self) -> T {
        self.t
    }

    fn exec(&self) -> Rayon {
        self.exec
    }

    fn views(&mut self) -> Result<(GridMut<'_, T>, NhMut<'_, T>), Error> {
        let arrays = Arrays {
            t: &mut self.t,
            cells: &mut self.cells,
            zb: &self.zb,
            start: &mut self.start,
            rate: &mut self.rate,
            faces: &mut self.faces,
        };
        let grid = GridMut::new(self.nx, self.ny, (self.dx, self.dy), arrays)?;
        Ok((grid, self.nh.view()))
    }
}

#[cfg(test)]
mod tests;
