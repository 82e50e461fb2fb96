//! The host's storage for the Boussinesq correction ([`talus_kernel::fv::nh`]) and its solve over
//! all cores.
//!
//! The passes are the kernel's ([`Boussinesq::field`], [`Boussinesq::factor`],
//! [`Boussinesq::sweep`], [`Boussinesq::finish`]) over `Vec` storage, each over its cells or lines
//! in parallel: the fields per row, the x lines (rows, row-major) and the y lines (columns, whose
//! rows and D_y are stored column-major, so a column is one contiguous chunk) each in parallel; a
//! line reads the other component of a and writes its own only. Every cell sees the same
//! operations in the same order as in the kernel, so in f64 the host and the kernel agree to the
//! last bit (a test checks it).

use rayon::prelude::*;
use talus_kernel::fv::nh::relative_residual;
use talus_kernel::fv::{
    Axis, Boundaries, Boussinesq, Cell, EarthPressureLaw, FlatState, FrictionLaw, LineRow, NhField,
    Physics,
};
use talus_kernel::{Error, NoSolution, Real};

/// The host's storage of the correction for an `nx` × `ny` grid (as the kernel's `NhScratch`):
/// about 34 words per cell.
#[derive(Debug, Clone)]
pub struct HostNhScratch<T> {
    nx: usize,
    ny: usize,
    fields: Vec<NhField<T>>,
    /// The x rows, row-major.
    rows_x: Vec<LineRow<T>>,
    /// The y rows, column-major.
    rows_y: Vec<LineRow<T>>,
    /// a_x during a solve, D_x after it, row-major.
    dx: Vec<T>,
    /// a_y during a solve, D_y after it, column-major.
    dy: Vec<T>,
    pnh: Vec<T>,
    /// The hyperbolic rates of the state being solved for, then the first stage's whole rate
    /// (as the kernel's scratch).
    hyper: Vec<[T; 3]>,
    last: T,
    worst: T,
}

impl<T: Real + Send + Sync> HostNhScratch<T> {
    /// Zeroed storage for `nx` × `ny` cells.
    pub fn new(nx: usize, ny: usize) -> Self {
        let n = nx * ny;
        HostNhScratch {
            nx,
            ny,
            fields: vec![NhField::default(); n],
            rows_x: vec![LineRow::default(); n],
            rows_y: vec![LineRow::default(); n],
            dx: vec![T::ZERO; n],
            dy: vec![T::ZERO; n],
            pnh: vec![T::ZERO; n],
            hyper: vec![[T::ZERO; 3]; n],
            last: T::ZERO,
            worst: T::ZERO,
        }
    }

    /// Cells along x and y.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The correction D (m/s²) of cell (i, j) from the latest solve.
    pub fn correction(&self, i: usize, j: usize) -> [T; 2] {
        [
            self.dx.get(j * self.nx + i).copied().unwrap_or_default(),
            self.dy.get(i * self.ny + j).copied().unwrap_or_default(),
        ]
    }

    /// The nonhydrostatic bed pressure p_nh/ρ (m²/s², eq. 32 at the bed), row-major, from the
    /// latest solve: 0 in switched-off cells.
    pub fn bed_pressure_nh(&self) -> &[T] {
        &self.pnh
    }

    /// The relative residual of the latest solve.
    pub fn residual(&self) -> T {
        self.last
    }

    /// The largest relative residual since the last [`Self::reset_residual`].
    pub fn worst_residual(&self) -> T {
        self.worst
    }

    /// Forgets the largest residual.
    pub fn reset_residual(&mut self) {
        self.worst = T::ZERO;
    }

    /// Solves the correction of the state `cells` over `zb` (row-major, this scratch's size),
    /// as the kernel's [`Boussinesq::solve`] does; returns the relative residual.
    #[allow(clippy::too_many_arguments)] // the step's context
    pub fn solve<E, F>(
        &mut self,
        nh: &Boussinesq<T>,
        cells: &[Cell<T>],
        zb: &[T],
        spacing: (T, T),
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
    ) -> Result<T, Error>
    where
        E: EarthPressureLaw<T> + Send + Sync,
        F: FrictionLaw<T> + Send + Sync,
        Boundaries<T>: Sync,
    {
        let rel = self.solve_inner(nh, cells, zb, spacing, phys, bcs, t, false)?;
        self.corrections(None);
        Ok(rel)
    }

    /// After a solve, as the kernel's: the solved acceleration a into the correction
    /// D = a − a_h, and, given the step's `rate`, h·D added to it and the whole rate kept.
    fn corrections(&mut self, rate: Option<&mut [[T; 3]]>) {
        let (nx, ny) = (self.nx, self.ny);
        let fields = &self.fields;
        self.dy.par_chunks_mut(ny).enumerate().for_each(|(i, col)| {
            for (j, y) in col.iter_mut().enumerate() {
                if let Some(f) = fields.get(j * nx + i) {
                    Boussinesq::to_correction(f, Axis::Y, y);
                }
            }
        });
        let dy = &self.dy;
        let rows = self
            .dx
            .par_chunks_mut(nx)
            .zip(self.hyper.par_chunks_mut(nx))
            .zip(fields.par_chunks(nx));
        // The rate and the kept rate of a row, empty when there is no step rate.
        let add = |j: usize, xs: &mut [T], f: &[NhField<T>], r: &mut [[T; 3]], h: &mut [[T; 3]]| {
            for (i, (x, f)) in xs.iter_mut().zip(f).enumerate() {
                Boussinesq::to_correction(f, Axis::X, x);
                if let (Some(r), Some(h)) = (r.get_mut(i), h.get_mut(i)) {
                    let dy = dy.get(i * ny + j).copied().unwrap_or_default();
                    f.add_rate([*x, dy], r);
                    *h = *r;
                }
            }
        };
        match rate {
            Some(rate) => rows
                .zip(rate.par_chunks_mut(nx))
                .enumerate()
                .for_each(|(j, (((xs, h), f), r))| add(j, xs, f, r, h)),
            None => rows
                .enumerate()
                .for_each(|(j, ((xs, _), f))| add(j, xs, f, &mut [], &mut [])),
        }
    }

    /// The step's dispersive rate, as the kernel's `Dispersion::add_rate` for [`Boussinesq`]:
    /// `rate` holds the hyperbolic rate of the state (first stage) or the first stage's whole
    /// rate plus it (`second`); solves with the hyperbolic part's a_h and adds h·D to `rate`.
    #[allow(clippy::too_many_arguments)] // the step's context
    pub fn add_step_rate<E, F>(
        &mut self,
        nh: &Boussinesq<T>,
        cells: &[Cell<T>],
        zb: &[T],
        spacing: (T, T),
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        second: bool,
        rate: &mut [[T; 3]],
    ) -> Result<T, Error>
    where
        E: EarthPressureLaw<T> + Send + Sync,
        F: FrictionLaw<T> + Send + Sync,
        Boundaries<T>: Sync,
    {
        self.hyper
            .par_iter_mut()
            .zip(rate.par_iter())
            .for_each(|(h, r)| {
                *h = if second {
                    [r[0] - h[0], r[1] - h[1], r[2] - h[2]]
                } else {
                    *r
                };
            });
        let res = self.solve_inner(nh, cells, zb, spacing, phys, bcs, t, true)?;
        self.corrections(Some(rate));
        Ok(res)
    }

    #[allow(clippy::too_many_arguments)] // the step's context
    fn solve_inner<E, F>(
        &mut self,
        nh: &Boussinesq<T>,
        cells: &[Cell<T>],
        zb: &[T],
        spacing: (T, T),
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        with_rates: bool,
    ) -> Result<T, Error>
    where
        E: EarthPressureLaw<T> + Send + Sync,
        F: FrictionLaw<T> + Send + Sync,
        Boundaries<T>: Sync,
    {
        let fail = || Error::from(NoSolution::NonFinite { time: t.to_f64() });
        let (nx, ny) = (self.nx, self.ny);
        if cells.len() != nx * ny || zb.len() != nx * ny {
            return Err(Error::Storage {
                what: "nonhydrostatic scratch cells",
                needed: cells.len(),
                provided: nx * ny,
            });
        }
        let size = (nx, ny);
        let state = FlatState {
            cells,
            zb,
            size,
            spacing,
            rate: if with_rates { &self.hyper } else { &[] },
        };
        self.fields
            .par_chunks_mut(nx)
            .enumerate()
            .for_each(|(j, row)| {
                for (i, f) in row.iter_mut().enumerate() {
                    *f = nh.field(&state, phys, bcs, (i, j));
                }
            });
        let fields = &self.fields;
        let sys = nh.system(fields, [&[], &[]], [&[], &[]], size, spacing, bcs);
        // Each line's largest |rhs|, or `None` where its elimination failed.
        let factor = |axis: Axis, len: usize, rows: &mut [LineRow<T>], d: &mut [T]| {
            rows.par_chunks_mut(len)
                .zip(d.par_chunks_mut(len))
                .enumerate()
                .map(|(l, (r, d))| nh.factor(&sys, axis, l, r, d))
                .try_reduce(|| T::ZERO, |a, b| Some(a.max(b)))
        };
        let mx = factor(Axis::X, nx, &mut self.rows_x, &mut self.dx).ok_or_else(fail)?;
        let my = factor(Axis::Y, ny, &mut self.rows_y, &mut self.dy).ok_or_else(fail)?;
        let rhs_max = mx.max(my);
        let rows = [&self.rows_x[..], &self.rows_y[..]];
        let sweeps = nh.sweeps_for(size);
        for sweep in 1..=sweeps {
            let dy = &self.dy;
            let sys = nh.system(fields, rows, [&[], dy], size, spacing, bcs);
            self.dx
                .par_chunks_mut(nx)
                .zip(self.pnh.par_chunks_mut(nx))
                .enumerate()
                .map_init(
                    || vec![[T::ZERO; 3]; nx],
                    |buf, (j, (row, keep))| {
                        let keep = (sweep == sweeps).then_some(keep);
                        nh.sweep(&sys, Axis::X, j, buf, row, keep)
                    },
                )
                .collect::<Option<()>>()
                .ok_or_else(fail)?;
            let dx = &self.dx;
            let sys = nh.system(fields, rows, [dx, &[]], size, spacing, bcs);
            self.dy
                .par_chunks_mut(ny)
                .enumerate()
                .map_init(
                    || vec![[T::ZERO; 3]; ny],
                    |buf, (i, col)| nh.sweep(&sys, Axis::Y, i, buf, col, None),
                )
                .collect::<Option<()>>()
                .ok_or_else(fail)?;
        }
        let sys = nh.system(fields, rows, [&self.dx, &self.dy], size, spacing, bcs);
        let res = self
            .pnh
            .par_chunks_mut(nx)
            .enumerate()
            .map_init(
                || vec![[T::ZERO; 3]; nx],
                |buf, (j, p)| nh.finish(&sys, j, buf, p),
            )
            .try_reduce(|| T::ZERO, |a, b| Some(a.max(b)))
            .ok_or_else(fail)?;
        let rel = relative_residual(res, rhs_max).ok_or_else(fail)?;
        self.last = rel;
        self.worst = self.worst.max(rel);
        Ok(rel)
    }
}
