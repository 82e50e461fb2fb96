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
pub use nh::{HostNhScratch, NhCarried};

use serde::{Deserialize, Serialize};

use talus_kernel::fv::{Arrays, Cell, Column, GridMut, NhRef, NhStore, Storage, Views, check_cell};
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
    columns: Vec<Column<T>>,
    spans: Vec<[usize; 2]>,
    solid: Vec<bool>,
    erodible: Vec<T>,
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
            columns: vec![Column::default(); nx],
            spans: vec![[0, nx]; ny],
            solid: Vec::new(),
            erodible: Vec::new(),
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

    /// Row j changed other than by a step: the next step reads it whole
    /// (`talus_kernel::fv::Arrays::spans`).
    fn touch(&mut self, j: usize) {
        let nx = self.nx;
        if let Some(span) = self.spans.get_mut(j) {
            *span = [0, nx];
        }
    }

    /// Sets cell (i, j), with the checks of the kernel's grid ([`check_cell`]); a solid cell
    /// takes no mass.
    pub fn set(&mut self, i: usize, j: usize, c: Cell<T>) -> Result<(), Error> {
        check_cell(&c)?;
        let k = self.index(i, j)?;
        if self.solid.get(k).is_some_and(|&s| s) && c != Cell::DRY {
            return Err(Error::invalid(
                "h",
                c.h.to_f64(),
                "0 in a solid cell (a wall holds no mass)",
            ));
        }
        if let Some(slot) = self.cells.get_mut(k) {
            *slot = c;
        }
        self.touch(j);
        Ok(())
    }

    /// Makes cell (i, j) solid (a wall inside the grid: its state becomes dry) or fluid again
    /// (dry), as the kernel's grid does.
    pub fn set_solid(&mut self, i: usize, j: usize, solid: bool) -> Result<(), Error> {
        let k = self.index(i, j)?;
        if self.solid.is_empty() {
            if !solid {
                return Ok(());
            }
            self.solid = vec![false; self.cells.len()];
        }
        if let (Some(s), Some(c)) = (self.solid.get_mut(k), self.cells.get_mut(k)) {
            (*s, *c) = (solid, Cell::DRY);
        }
        self.touch(j);
        if let (true, Some(e)) = (solid, self.erodible.get_mut(k)) {
            *e = T::ZERO;
        }
        if !self.solid.iter().any(|&s| s) {
            self.solid.clear();
        }
        Ok(())
    }

    /// Gives the grid an erodible layer of depths `depths` (m, row-major, each in
    /// [`limits::ERODIBLE`]; a solid cell's is set to 0), for a law that entrains
    /// (`talus_kernel::fv::entrain`).
    pub fn set_erodible(&mut self, depths: Vec<T>) -> Result<(), Error> {
        if depths.len() != self.cells.len() {
            return Err(Error::Storage {
                what: "erodible depths",
                needed: self.cells.len(),
                provided: depths.len(),
            });
        }
        for &e in &depths {
            limits::ERODIBLE.check("erodible depth", e)?;
        }
        self.erodible = depths;
        for (k, e) in self.erodible.iter_mut().enumerate() {
            if self.solid.get(k).is_some_and(|&s| s) {
                *e = T::ZERO;
            }
        }
        Ok(())
    }

    /// The active region of the latest step: the columns [lo, hi) of each row that it worked
    /// on (empty where lo ≥ hi; `talus_kernel::fv::step`'s documentation). Zeroed before the
    /// first step.
    pub fn active_spans(&self) -> &[[usize; 2]] {
        &self.spans
    }

    /// The erodible depths (m, row-major); empty without an erodible layer.
    pub fn erodible(&self) -> &[T] {
        &self.erodible
    }

    /// The volume left to erode, Σ e dx dy (m³), summed in row order.
    pub fn erodible_volume(&self) -> T {
        let mut s = T::ZERO;
        for &e in &self.erodible {
            s += e;
        }
        s * self.dx * self.dy
    }

    /// Whether cell `k` (row-major) is solid.
    pub fn is_solid(&self, k: usize) -> bool {
        self.solid.get(k).is_some_and(|&s| s)
    }

    /// The row-major index of cell (i, j), or an error naming the index out of range.
    fn index(&self, i: usize, j: usize) -> Result<usize, Error> {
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
        Ok(j * self.nx + i)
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

/// The part of a grid's content that a run changes and carries from one step to the next: the
/// time, the state, the erodible layer and the correction's warm start. The rest of a
/// [`HostGrid`] is the bed and the walls, which the scene gives, and the step's work arrays,
/// which every step writes before it reads them: a grid built from the same scene and given
/// this back steps on exactly as the one it was taken from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Carried {
    /// The time of the state (s).
    pub t: f64,
    /// (h, hu, hv) of every cell (m, m²/s, m²/s), row-major.
    pub cells: Vec<[f64; 3]>,
    /// The erodible depths (m), row-major; empty without an erodible layer.
    pub erodible: Vec<f64>,
    /// The correction's warm start and residuals (empty for a hydrostatic grid).
    pub nh: NhCarried,
}

impl HostGrid<f64> {
    /// What the grid carries between steps ([`Carried`]).
    pub fn carried(&self) -> Carried {
        Carried {
            t: self.t,
            cells: self.cells.iter().map(|c| [c.h, c.hu, c.hv]).collect(),
            erodible: self.erodible.clone(),
            nh: self.nh.carried(),
        }
    }

    /// Puts back what [`Self::carried`] took from a grid of the same size, bed, walls and
    /// storage; an error names what does not fit, and leaves the grid as it was.
    pub fn restore(&mut self, c: &Carried) -> Result<(), Error> {
        let fits = |what: &'static str, needed: usize, provided: usize| {
            if needed == provided {
                Ok(())
            } else {
                Err(Error::Storage {
                    what,
                    needed,
                    provided,
                })
            }
        };
        fits("cells", self.cells.len(), c.cells.len())?;
        fits("erodible depths", self.erodible.len(), c.erodible.len())?;
        let t = limits::TIME.check("t", c.t)?;
        let mut cells = Vec::with_capacity(c.cells.len());
        for (k, &[h, hu, hv]) in c.cells.iter().enumerate() {
            let cell = Cell { h, hu, hv };
            check_cell(&cell)?;
            if self.is_solid(k) && cell != Cell::DRY {
                return Err(Error::invalid(
                    "h",
                    h,
                    "0 in a solid cell (a wall holds no mass)",
                ));
            }
            cells.push(cell);
        }
        for &e in &c.erodible {
            limits::ERODIBLE.check("erodible depth", e)?;
        }
        self.nh.restore(&c.nh)?;
        (self.t, self.cells) = (t, cells);
        let nx = self.nx;
        self.spans.fill([0, nx]);
        self.erodible.clone_from(&c.erodible);
        Ok(())
    }
}

impl<T: Real> Storage<T> for HostGrid<T> {
    type Exec = Rayon;
    type K = [T; 2];

    fn time(&self) -> T {
        self.t
    }

    fn exec(&self) -> Rayon {
        self.exec
    }

    fn views(&mut self) -> Result<Views<'_, T, [T; 2]>, Error> {
        let arrays = Arrays {
            t: &mut self.t,
            cells: &mut self.cells,
            zb: &self.zb,
            solid: &self.solid,
            start: &mut self.start,
            rate: &mut self.rate,
            // The column cache takes the face row's place (the rates pass's work), and a line
            // has no y faces to keep.
            faces: &mut [],
            columns: &mut self.columns,
            erodible: &mut self.erodible,
            spans: &mut self.spans,
        };
        let grid = GridMut::new(self.nx, self.ny, (self.dx, self.dy), arrays)?;
        Ok((grid, self.nh.view()))
    }
}

#[cfg(test)]
mod tests;
