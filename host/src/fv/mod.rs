//! The full 2-D solver on the host: any grid size, `Vec` storage, all cores.
//!
//! It runs the kernel's finite-volume operations ([`talus_kernel::fv::ops`]) — the same face
//! fluxes, cell rates, Euler stages, SSP-RK2 average and friction as the kernel's fixed-size
//! [`Grid`](talus_kernel::fv::Grid) — over rows in parallel (rayon). Only the loops and the
//! storage differ, so in f64 the host and the kernel give the same numbers to the last bit on the
//! same scene (a test checks it).
//!
//! The scheme and the physics are chosen at run time from a scene; the enums of [`any`] implement
//! the kernel's traits by delegation.

pub mod any;
pub mod nh;

pub use nh::HostNhScratch;

use rayon::prelude::*;
use talus_kernel::fv::ops::{
    CellSource, FaceFlux, MAX_RETRIES, Scheme, advance, cell_rate, first_stage_nh, rub_nh, sum,
    time_step, x_face, y_face,
};
use talus_kernel::fv::{
    Boundaries, Boussinesq, Cell, EarthPressureLaw, FrictionLaw, Physics, Reconstruction, Riemann,
    StepReport,
};
use talus_kernel::{Error, NoSolution, Real, limits};

/// A grid of `nx` × `ny` cells of size `dx` × `dy` (m) with its bed, state and scratch storage.
///
/// Cell (i, j) is `cells[j * nx + i]`, its centre at ((i + ½) dx, (j + ½) dy) in the grid's frame.
#[derive(Debug, Clone)]
pub struct HostGrid<T> {
    nx: usize,
    ny: usize,
    dx: T,
    dy: T,
    cells: Vec<Cell<T>>,
    zb: Vec<T>,
    start: Vec<Cell<T>>,
    rate: Vec<[T; 3]>,
    fx: Vec<FaceFlux<T>>,
    fy: Vec<FaceFlux<T>>,
}

/// Read-only view for the shared operations.
struct View<'a, T> {
    nx: usize,
    ny: usize,
    cells: &'a [Cell<T>],
    zb: &'a [T],
    start: &'a [Cell<T>],
}

impl<T: Real> CellSource<T> for View<'_, T> {
    fn nx(&self) -> usize {
        self.nx
    }
    fn ny(&self) -> usize {
        self.ny
    }
    #[inline]
    fn cell(&self, i: usize, j: usize) -> Cell<T> {
        self.cells.get(j * self.nx + i).copied().unwrap_or_default()
    }
    #[inline]
    fn zb(&self, i: usize, j: usize) -> T {
        self.zb.get(j * self.nx + i).copied().unwrap_or_default()
    }
    #[inline]
    fn at_rest(&self, i: usize, j: usize) -> bool {
        self.start
            .get(j * self.nx + i)
            .is_some_and(|c| c.hu == T::ZERO && c.hv == T::ZERO)
    }
}

impl<T: Real + Send + Sync> HostGrid<T> {
    /// A dry grid over the bed `zb` (row-major, `zb[j * nx + i]`), cells `dx` × `dy` (m).
    pub fn new(nx: usize, ny: usize, dx: T, dy: T, zb: Vec<T>) -> Result<Self, Error> {
        if nx == 0 || ny == 0 {
            return Err(Error::Storage {
                what: "grid cells",
                needed: 1,
                provided: 0,
            });
        }
        if zb.len() != nx * ny {
            return Err(Error::Storage {
                what: "bed elevations",
                needed: nx * ny,
                provided: zb.len(),
            });
        }
        limits::DX.check("dx", dx)?;
        limits::DX.check("dy", dy)?;
        for &z in &zb {
            limits::ELEVATION.check("zb", z)?;
        }
        let n = nx * ny;
        Ok(HostGrid {
            nx,
            ny,
            dx,
            dy,
            cells: vec![Cell::default(); n],
            zb,
            start: vec![Cell::default(); n],
            rate: vec![[T::ZERO; 3]; n],
            fx: vec![FaceFlux::default(); (nx + 1) * ny],
            fy: vec![FaceFlux::default(); nx * (ny + 1)],
        })
    }

    /// Cells along x and y.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Cell size (dx, dy) (m).
    pub fn spacing(&self) -> (T, T) {
        (self.dx, self.dy)
    }

    /// The state, row-major.
    pub fn cells(&self) -> &[Cell<T>] {
        &self.cells
    }

    /// The bed, row-major (m).
    pub fn bed(&self) -> &[T] {
        &self.zb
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
        if i >= self.nx || j >= self.ny {
            return Err(Error::invalid(
                "i",
                i as f64,
                "a cell index inside the grid",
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

    /// One SSP-RK2 step from time `t`, at most `dt_max` (s), then friction: the kernel's
    /// [`Grid::step`](talus_kernel::fv::Grid::step), over all cores.
    pub fn step<R, Rc, E, F>(
        &mut self,
        scheme: &Scheme<T, R, Rc>,
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        dt_max: T,
    ) -> Result<StepReport<T>, Error>
    where
        R: Riemann<T> + Send + Sync,
        Rc: Reconstruction<T> + Send + Sync,
        E: EarthPressureLaw<T> + Send + Sync,
        F: FrictionLaw<T> + Send + Sync,
        Boundaries<T>: Sync,
    {
        self.step_with(scheme, phys, None, bcs, t, dt_max)
    }

    /// [`Self::step`] with the Boussinesq correction `nh` solved in `scratch` (made for this
    /// grid's size): the kernel's
    /// [`Grid::step_dispersive`](talus_kernel::fv::Grid::step_dispersive), over all cores, with
    /// the bed friction pressing with g h + p_nh.
    #[allow(clippy::too_many_arguments)] // the step's context and the dispersive part's
    pub fn step_dispersive<R, Rc, E, F>(
        &mut self,
        scheme: &Scheme<T, R, Rc>,
        phys: &Physics<T, E, F>,
        nh: &Boussinesq<T>,
        scratch: &mut HostNhScratch<T>,
        bcs: &Boundaries<T>,
        t: T,
        dt_max: T,
    ) -> Result<StepReport<T>, Error>
    where
        R: Riemann<T> + Send + Sync,
        Rc: Reconstruction<T> + Send + Sync,
        E: EarthPressureLaw<T> + Send + Sync,
        F: FrictionLaw<T> + Send + Sync,
        Boundaries<T>: Sync,
    {
        if scratch.size() != (self.nx, self.ny) {
            return Err(Error::Storage {
                what: "nonhydrostatic scratch cells",
                needed: self.nx * self.ny,
                provided: scratch.size().0 * scratch.size().1,
            });
        }
        self.step_with(scheme, phys, Some((nh, scratch)), bcs, t, dt_max)
    }

    /// The dispersive part's rate (if any) of the current state, added to the rate.
    fn add_dispersion<E, F>(
        &mut self,
        nh: &mut Option<(&Boussinesq<T>, &mut HostNhScratch<T>)>,
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        second: bool,
    ) -> Result<(), Error>
    where
        E: EarthPressureLaw<T> + Send + Sync,
        F: FrictionLaw<T> + Send + Sync,
        Boundaries<T>: Sync,
    {
        if let Some((nh, s)) = nh {
            let spacing = (self.dx, self.dy);
            s.add_step_rate(
                nh,
                &self.cells,
                &self.zb,
                spacing,
                phys,
                bcs,
                t,
                second,
                &mut self.rate,
            )?;
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)] // the step's context and the dispersive part's
    fn step_with<R, Rc, E, F>(
        &mut self,
        scheme: &Scheme<T, R, Rc>,
        phys: &Physics<T, E, F>,
        mut nh: Option<(&Boussinesq<T>, &mut HostNhScratch<T>)>,
        bcs: &Boundaries<T>,
        t: T,
        dt_max: T,
    ) -> Result<StepReport<T>, Error>
    where
        R: Riemann<T> + Send + Sync,
        Rc: Reconstruction<T> + Send + Sync,
        E: EarthPressureLaw<T> + Send + Sync,
        F: FrictionLaw<T> + Send + Sync,
        Boundaries<T>: Sync,
    {
        limits::TIME.check("t", t)?;
        limits::STEP.check("dt_max", dt_max)?;
        self.start.copy_from_slice(&self.cells);
        let spacing = (self.dx, self.dy);
        let hd = phys.h_dry();
        let mut dt_cap = dt_max;
        let mut report = StepReport {
            dt: dt_max,
            courant: T::ZERO,
            clamped: 0,
            retries: 0,
        };
        for attempt in 0..=MAX_RETRIES {
            self.cells.copy_from_slice(&self.start);
            let speeds = self.rates(scheme, phys, bcs, t, false);
            self.add_dispersion(&mut nh, phys, bcs, t, false)?;
            let dt = time_step(scheme.cfl(), speeds, spacing, dt_cap);
            let pnh = nh.as_ref().map(|(_, s)| s.bed_pressure_nh());
            let clamped: u32 = self
                .cells
                .par_iter_mut()
                .zip(self.start.par_iter().zip(self.rate.par_iter()))
                .enumerate()
                .map(|(k, (c, (c0, rate)))| {
                    let p = pnh.and_then(|p| p.get(k)).copied().unwrap_or(T::ZERO);
                    let (next, cl) = first_stage_nh(c0, rate, dt, phys, p);
                    *c = next;
                    cl as u32
                })
                .sum();
            let speeds2 = self.rates(scheme, phys, bcs, t + dt, true);
            if let Err(e) = self.add_dispersion(&mut nh, phys, bcs, t + dt, true) {
                self.cells.copy_from_slice(&self.start);
                return Err(e);
            }
            let (r, next) = StepReport::of_attempt(
                dt,
                speeds,
                speeds2,
                spacing,
                clamped,
                attempt,
                scheme.cfl(),
            );
            report = r;
            match next {
                Some(cap) => dt_cap = cap,
                None => break,
            }
        }
        let dt = report.dt;
        let half = T::from_f64(0.5);
        let pnh = nh.as_ref().map(|(_, s)| s.bed_pressure_nh());
        let (clamped2, finite) = self
            .cells
            .par_iter_mut()
            .zip(self.start.par_iter().zip(self.rate.par_iter()))
            .enumerate()
            .map(|(k, (c, (c0, rate)))| {
                let (next, cl) = advance(c0, rate, half * dt, hd);
                let p = pnh.and_then(|p| p.get(k)).copied().unwrap_or(T::ZERO);
                *c = rub_nh(&next, phys, dt, p);
                (cl as u32, c.is_finite())
            })
            .reduce(|| (0, true), |a, b| (a.0 + b.0, a.1 && b.1));
        if !finite {
            self.cells.copy_from_slice(&self.start);
            return Err(NoSolution::NonFinite { time: t.to_f64() }.into());
        }
        report.clamped += clamped2;
        Ok(report)
    }

    /// The rate of every cell; returns the largest x- and y-face wave speeds.
    fn rates<R, Rc, E, F>(
        &mut self,
        scheme: &Scheme<T, R, Rc>,
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        accumulate: bool,
    ) -> (T, T)
    where
        R: Riemann<T> + Send + Sync,
        Rc: Reconstruction<T> + Send + Sync,
        E: EarthPressureLaw<T> + Send + Sync,
        F: FrictionLaw<T> + Send + Sync,
        Boundaries<T>: Sync,
    {
        let (nx, ny) = (self.nx, self.ny);
        let view = View {
            nx,
            ny,
            cells: &self.cells,
            zb: &self.zb,
            start: &self.start,
        };
        let sx = self
            .fx
            .par_chunks_mut(nx + 1)
            .enumerate()
            .map(|(j, row)| {
                let mut s = T::ZERO;
                for (f, slot) in row.iter_mut().enumerate() {
                    *slot = x_face(&view, bcs, scheme, phys, f, j, t);
                    s = s.max(slot.speed);
                }
                s
            })
            .reduce(|| T::ZERO, |a, b| a.max(b));
        let sy = self
            .fy
            .par_chunks_mut(nx)
            .enumerate()
            .map(|(f, row)| {
                let mut s = T::ZERO;
                for (i, slot) in row.iter_mut().enumerate() {
                    *slot = y_face(&view, bcs, scheme, phys, i, f, t);
                    s = s.max(slot.speed);
                }
                s
            })
            .reduce(|| T::ZERO, |a, b| a.max(b));
        let (fx, fy) = (&self.fx, &self.fy);
        let spacing = (self.dx, self.dy);
        self.rate
            .par_chunks_mut(nx)
            .enumerate()
            .for_each(|(j, row)| {
                for (i, r) in row.iter_mut().enumerate() {
                    let faces = (
                        fx.get(j * (nx + 1) + i),
                        fx.get(j * (nx + 1) + i + 1),
                        fy.get(j * nx + i),
                        fy.get((j + 1) * nx + i),
                    );
                    if let (Some(w), Some(e), Some(s), Some(n)) = faces {
                        let rate =
                            cell_rate(&view, bcs, scheme, phys, (i, j), t, spacing, [w, e, s, n]);
                        *r = if accumulate { sum(r, &rate) } else { rate };
                    }
                }
            });
        (sx, sy)
    }
}

#[cfg(test)]
mod tests {
    use super::any::{AnyEarth, AnyFriction, AnyRecon, AnyRiemann};
    use super::*;
    use talus_kernel::fv::{Bc, Coulomb, Granular, Grid, Hllc, Minmod, Muscl};

    #[test]
    fn host_and_kernel_agree_to_the_last_bit() {
        // The same granular slump on a tilted bed, stepped by the kernel's fixed-size grid with
        // concrete types and by the host's parallel solver with run-time enums.
        const NX: usize = 12;
        const NY: usize = 8;
        let mut zb = [[0.0; NX]; NY];
        for (j, row) in zb.iter_mut().enumerate() {
            for (i, z) in row.iter_mut().enumerate() {
                *z = 0.3 - 0.05 * i as f64 + 0.01 * j as f64;
            }
        }
        let d = core::f64::consts::PI / 180.0;
        let earth = Granular::from_angles(35.0 * d, 25.0 * d).unwrap();
        let fric = Coulomb::new((25.0 * d).tan()).unwrap();
        let bcs = Boundaries {
            west: Bc::Wall,
            east: Bc::Open,
            south: Bc::Wall,
            north: Bc::Open,
        };
        let mut k = Grid::<f64, NX, NY>::new(0.1, 0.1, zb).unwrap();
        let mut h =
            HostGrid::new(NX, NY, 0.1, 0.1, zb.iter().flatten().copied().collect()).unwrap();
        for j in 2..6 {
            for i in 1..5 {
                k.set(i, j, Cell::at_rest(0.2)).unwrap();
                h.set(i, j, Cell::at_rest(0.2)).unwrap();
            }
        }
        let ks = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
        let kp = Physics::new(9.81, earth, fric, 1e-10).unwrap();
        let hs = Scheme::new(AnyRiemann::Hllc, AnyRecon::Minmod, 0.45).unwrap();
        let hp = Physics::new(
            9.81,
            AnyEarth::Granular(earth),
            AnyFriction::Coulomb(fric),
            1e-10,
        )
        .unwrap();
        let mut t = 0.0;
        for _ in 0..40 {
            let a = k.step(&ks, &kp, &bcs, t, 0.02).unwrap();
            let b = h.step(&hs, &hp, &bcs, t, 0.02).unwrap();
            assert_eq!(a, b);
            t += a.dt;
        }
        let kc: Vec<Cell<f64>> = k.cells().iter().flatten().copied().collect();
        assert_eq!(kc, h.cells());
        assert!(kc.iter().any(|c| c.hu != 0.0), "nothing moved");
        assert_eq!(k.volume(), h.volume());
    }
}

#[cfg(test)]
mod nh_tests {
    use super::any::{AnyEarth, AnyFriction, AnyRecon, AnyRiemann};
    use super::*;
    use talus_kernel::fv::{Bc, Coulomb, Granular, Grid, Hllc, Minmod, Muscl, NhScratch};

    #[test]
    fn host_and_kernel_dispersive_steps_agree_to_the_last_bit() {
        // A granular mound slumping over a bump, the Boussinesq correction with 2 sweeps and
        // Coulomb friction pressing with g h + p_nh, stepped by the kernel (concrete types) and
        // the host (run-time enums, parallel line solves).
        const NX: usize = 20;
        const NY: usize = 14;
        let mut zb = [[0.0; NX]; NY];
        for (j, row) in zb.iter_mut().enumerate() {
            for (i, z) in row.iter_mut().enumerate() {
                let (x, y) = (i as f64 - 11.0, j as f64 - 6.0);
                *z = 0.3 - 0.01 * i as f64 + 0.05 * (-(x * x + y * y) / 10.0).exp();
            }
        }
        let d = core::f64::consts::PI / 180.0;
        let earth = Granular::from_angles(35.0 * d, 20.0 * d).unwrap();
        let fric = Coulomb::new((20.0 * d).tan()).unwrap();
        let bcs = Boundaries {
            west: Bc::Wall,
            east: Bc::Open,
            south: Bc::Wall,
            north: Bc::Open,
        };
        let dx = 0.05;
        let mut k = Box::new(Grid::<f64, NX, NY>::new(dx, dx, zb).unwrap());
        let mut h = HostGrid::new(NX, NY, dx, dx, zb.iter().flatten().copied().collect()).unwrap();
        for j in 0..NY {
            for i in 0..NX {
                let (x, y) = (i as f64 - 6.0, j as f64 - 7.0);
                let c = Cell {
                    h: 0.05 + 0.1 * (-(x * x + y * y) / 12.0).exp(),
                    hu: 0.01,
                    hv: 0.0,
                };
                k.set(i, j, c).unwrap();
                h.set(i, j, c).unwrap();
            }
        }
        let nh = Boussinesq::new(3.0).unwrap().with_sweeps(2).unwrap();
        let mut ks_nh = Box::new(NhScratch::<f64, NX, NY>::new());
        let mut hs_nh = HostNhScratch::new(NX, NY);
        let ks = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
        let kp = Physics::new(9.81, earth, fric, 1e-8).unwrap();
        let hs = Scheme::new(AnyRiemann::Hllc, AnyRecon::Minmod, 0.45).unwrap();
        let hp = Physics::new(
            9.81,
            AnyEarth::Granular(earth),
            AnyFriction::Coulomb(fric),
            1e-8,
        )
        .unwrap();
        let mut t = 0.0;
        let mut pnh_max = 0.0_f64;
        for _ in 0..30 {
            let a = k
                .step_dispersive(&ks, &kp, &nh, &mut *ks_nh, &bcs, t, 0.01)
                .unwrap();
            let b = h
                .step_dispersive(&hs, &hp, &nh, &mut hs_nh, &bcs, t, 0.01)
                .unwrap();
            assert_eq!(a, b);
            assert_eq!(ks_nh.residual(), hs_nh.residual());
            for j in 0..NY {
                for i in 0..NX {
                    assert_eq!(ks_nh.correction(i, j), hs_nh.correction(i, j));
                    let p = ks_nh.bed_pressure_nh(i, j);
                    assert_eq!(p, hs_nh.bed_pressure_nh()[j * NX + i]);
                    pnh_max = pnh_max.max(p.abs());
                }
            }
            t += a.dt;
        }
        let kc: Vec<Cell<f64>> = k.cells().iter().flatten().copied().collect();
        assert_eq!(kc, h.cells());
        println!(
            "max |p_nh| {pnh_max:.3e} m²/s², residual {:.2e}",
            hs_nh.residual()
        );
        assert!(pnh_max > 1e-4, "the correction did nothing");
        assert!(
            kc.iter().any(|c| (c.hu - 0.01).abs() > 1e-3),
            "nothing moved"
        );
        assert_eq!(k.volume(), h.volume());
    }
}
