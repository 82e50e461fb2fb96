//! The host's storage for the Boussinesq correction ([`talus_kernel::fv::nh`]) and its solve over
//! all cores.
//!
//! The passes are the kernel's ([`Boussinesq::field`], [`Boussinesq::rhs`], [`Boussinesq::line`],
//! [`Boussinesq::residual_at`], [`Boussinesq::bed_pressure_at`]) over `Vec` storage: pass 1, 2 and
//! the last one per row in parallel; the x-sweep's rows in parallel (a row's solve reads D_y and
//! writes its own D_x only); the y-sweep's columns in parallel into a column-major buffer, then
//! copied into D_y. Every cell sees the same operations in the same order as in the kernel, so in
//! f64 the host and the kernel agree to the last bit (a test checks it).

use rayon::prelude::*;
use talus_kernel::fv::nh::relative_residual;
use talus_kernel::fv::{
    Axis, Boundaries, Boussinesq, Cell, EarthPressureLaw, FlatState, FrictionLaw, NhField, Physics,
};
use talus_kernel::{Error, NoSolution, Real};

/// The host's storage of the correction for an `nx` × `ny` grid, row-major: about 16 words per
/// cell.
#[derive(Debug, Clone)]
pub struct HostNhScratch<T> {
    nx: usize,
    ny: usize,
    fields: Vec<NhField<T>>,
    rhs: Vec<[T; 2]>,
    dx: Vec<T>,
    dy: Vec<T>,
    /// D_y column-major, the y-sweep's output.
    cols: Vec<T>,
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
            rhs: vec![[T::ZERO; 2]; n],
            dx: vec![T::ZERO; n],
            dy: vec![T::ZERO; n],
            cols: vec![T::ZERO; n],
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
        let k = j * self.nx + i;
        [
            self.dx.get(k).copied().unwrap_or_default(),
            self.dy.get(k).copied().unwrap_or_default(),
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
        self.solve_inner(nh, cells, zb, spacing, phys, bcs, t, false)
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
        rate.par_iter_mut()
            .zip(self.hyper.par_iter_mut())
            .zip(self.fields.par_iter())
            .zip(self.dx.par_iter().zip(self.dy.par_iter()))
            .for_each(|(((r, h), f), (&x, &y))| {
                f.add_rate([x, y], r);
                *h = *r;
            });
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
        let sys = nh.system(fields, &[], [&[], &[]], size, spacing, bcs);
        let rhs_max = self
            .rhs
            .par_chunks_mut(nx)
            .zip(self.dx.par_chunks_mut(nx).zip(self.dy.par_chunks_mut(nx)))
            .enumerate()
            .map(|(j, (row, (dxr, dyr)))| {
                let mut m = T::ZERO;
                for (i, (b, (x, y))) in row
                    .iter_mut()
                    .zip(dxr.iter_mut().zip(dyr.iter_mut()))
                    .enumerate()
                {
                    *b = nh.rhs(&sys, (i, j));
                    m = m.max(b[0].abs()).max(b[1].abs());
                    if !fields.get(j * nx + i).is_some_and(|f| f.is_on()) {
                        (*x, *y) = (T::ZERO, T::ZERO);
                    }
                }
                m
            })
            .reduce(|| T::ZERO, |a, b| a.max(b));
        if !rhs_max.is_finite() {
            return Err(fail());
        }
        let rhs = &self.rhs;
        for _ in 0..nh.sweeps() {
            let dy = &self.dy;
            let sys = nh.system(fields, rhs, [&[], dy], size, spacing, bcs);
            let ok = self
                .dx
                .par_chunks_mut(nx)
                .enumerate()
                .map_init(
                    || vec![[T::ZERO; 2]; nx],
                    |buf, (j, row)| {
                        nh.line(&sys, Axis::X, j, buf, |k, x| {
                            if let Some(s) = row.get_mut(k) {
                                *s = x;
                            }
                        })
                        .is_some()
                    },
                )
                .all(|ok| ok);
            if !ok {
                return Err(fail());
            }
            if ny > 1 {
                let dx = &self.dx;
                let sys = nh.system(fields, rhs, [dx, &[]], size, spacing, bcs);
                let ok = self
                    .cols
                    .par_chunks_mut(ny)
                    .enumerate()
                    .map_init(
                        || vec![[T::ZERO; 2]; ny],
                        |buf, (i, col)| {
                            nh.line(&sys, Axis::Y, i, buf, |k, x| {
                                if let Some(s) = col.get_mut(k) {
                                    *s = x;
                                }
                            })
                            .is_some()
                        },
                    )
                    .all(|ok| ok);
                if !ok {
                    return Err(fail());
                }
                let cols = &self.cols;
                self.dy.par_chunks_mut(nx).enumerate().for_each(|(j, row)| {
                    for (i, y) in row.iter_mut().enumerate() {
                        if let Some(&v) = cols.get(i * ny + j) {
                            *y = v;
                        }
                    }
                });
            }
        }
        let sys = nh.system(fields, rhs, [&self.dx, &self.dy], size, spacing, bcs);
        let res = self
            .pnh
            .par_chunks_mut(nx)
            .enumerate()
            .map(|(j, row)| {
                let mut m = T::ZERO;
                for (i, p) in row.iter_mut().enumerate() {
                    m = m.max(nh.residual_at(&sys, (i, j)));
                    *p = nh.bed_pressure_at(&sys, (i, j));
                }
                m
            })
            .reduce(|| T::ZERO, |a, b| a.max(b));
        let rel = relative_residual(res, rhs_max).ok_or_else(fail)?;
        self.last = rel;
        self.worst = self.worst.max(rel);
        Ok(rel)
    }
}
