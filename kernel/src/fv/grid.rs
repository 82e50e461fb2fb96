//! The kernel's fixed-size grid and its step: all storage in the type, sized at compile time.

use super::boundary::Boundaries;
use super::cell::Cell;
use super::nh::{Dispersion, Hydrostatic};
use super::ops::{
    COURANT_LIMIT, CellSource, FaceFlux, MAX_RETRIES, Scheme, advance, cell_rate, courant_number,
    first_stage_nh, retry_cap, rub_nh, sum, time_step, x_face, y_face,
};
use super::physics::{EarthPressureLaw, FrictionLaw, Physics};
use super::reconstruct::Reconstruction;
use super::riemann::Riemann;
use crate::{Error, NoSolution, Real, limits};

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport<T> {
    /// The time step taken (s).
    pub dt: T,
    /// The larger Courant number Δt (s_x/Δx + s_y/Δy) of the two stages.
    pub courant: T,
    /// Cells whose depth rounding made negative and that were set to 0 (expected: 0).
    pub clamped: u32,
    /// How many times the step was redone with a smaller Δt (see [`Grid::step`]).
    pub retries: u32,
}

impl<T: Real> StepReport<T> {
    /// The report of step attempt `attempt` with Δt `dt`, the largest face wave speeds of its two
    /// stages and `clamped` cells, and the Δt cap of the next attempt if this one must be redone
    /// (its second stage exceeds [`COURANT_LIMIT`] and the [`MAX_RETRIES`] are not spent). Kernel
    /// and host both conclude an attempt with it.
    #[allow(clippy::too_many_arguments)] // the attempt's measurements
    pub fn of_attempt(
        dt: T,
        speeds: (T, T),
        speeds2: (T, T),
        spacing: (T, T),
        clamped: u32,
        attempt: u32,
        cfl: T,
    ) -> (Self, Option<T>) {
        let courant2 = courant_number(dt, speeds2, spacing);
        let report = StepReport {
            dt,
            courant: courant_number(dt, speeds, spacing).max(courant2),
            clamped,
            retries: attempt,
        };
        let next = retry_cap(dt, courant2, T::from_f64(COURANT_LIMIT), cfl)
            .filter(|_| attempt < MAX_RETRIES);
        (report, next)
    }
}

/// A grid of NX × NY cells of size dx × dy with its bed, state and scratch storage.
///
/// Cell (i, j) has its centre at ((i + ½) dx, (j + ½) dy). `size_of::<Grid<f32, NX, NY>>()` is
/// 40 NX NY bytes plus a few words: the state, a copy of it for the two-stage step, the rate, the
/// bed.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid<T, const NX: usize, const NY: usize> {
    cells: [[Cell<T>; NX]; NY],
    zb: [[T; NX]; NY],
    start: [[Cell<T>; NX]; NY],
    rate: [[[T; 3]; NX]; NY],
    dx: T,
    dy: T,
}

/// Read-only view of a state with its bed and the state at the start of the step.
struct View<'a, T, const NX: usize, const NY: usize> {
    cells: &'a [[Cell<T>; NX]; NY],
    zb: &'a [[T; NX]; NY],
    start: &'a [[Cell<T>; NX]; NY],
}

impl<T: Real, const NX: usize, const NY: usize> CellSource<T> for View<'_, T, NX, NY> {
    fn nx(&self) -> usize {
        NX
    }
    fn ny(&self) -> usize {
        NY
    }
    #[inline]
    fn cell(&self, i: usize, j: usize) -> Cell<T> {
        self.cells
            .get(j)
            .and_then(|r| r.get(i))
            .copied()
            .unwrap_or_default()
    }
    #[inline]
    fn zb(&self, i: usize, j: usize) -> T {
        self.zb
            .get(j)
            .and_then(|r| r.get(i))
            .copied()
            .unwrap_or_default()
    }
    #[inline]
    fn at_rest(&self, i: usize, j: usize) -> bool {
        self.start
            .get(j)
            .and_then(|r| r.get(i))
            .is_some_and(|c| c.hu == T::ZERO && c.hv == T::ZERO)
    }
}

impl<T: Real, const NX: usize, const NY: usize> CellSource<T> for Grid<T, NX, NY> {
    fn nx(&self) -> usize {
        NX
    }
    fn ny(&self) -> usize {
        NY
    }
    fn cell(&self, i: usize, j: usize) -> Cell<T> {
        self.view().cell(i, j)
    }
    fn zb(&self, i: usize, j: usize) -> T {
        self.view().zb(i, j)
    }
}

impl<T: Real, const NX: usize, const NY: usize> Grid<T, NX, NY> {
    /// A dry grid with cells `dx` × `dy` (m) over the bed `zb` (m), `zb[j][i]` at cell (i, j).
    ///
    /// Returns the grid by value; a firmware build with little stack makes it in place with
    /// [`Self::blank`] and [`Self::reset`] instead.
    pub fn new(dx: T, dy: T, zb: [[T; NX]; NY]) -> Result<Self, Error> {
        let mut g = Self::blank();
        g.reset(dx, dy, &zb)?;
        Ok(g)
    }

    /// A dry grid with 1 m cells over a flat bed at 0 m: storage for [`Self::reset`].
    pub fn blank() -> Self {
        Grid {
            cells: [[Cell::default(); NX]; NY],
            zb: [[T::ZERO; NX]; NY],
            start: [[Cell::default(); NX]; NY],
            rate: [[[T::ZERO; 3]; NX]; NY],
            dx: T::ONE,
            dy: T::ONE,
        }
    }

    /// Makes this grid, in place, the dry grid of [`Self::new`] with cells `dx` × `dy` (m) over
    /// the bed `zb` (m). Checks everything first: on an error the grid is unchanged.
    pub fn reset(&mut self, dx: T, dy: T, zb: &[[T; NX]; NY]) -> Result<(), Error> {
        if NX == 0 || NY == 0 {
            return Err(Error::Storage {
                what: "grid cells",
                needed: 1,
                provided: 0,
            });
        }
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
        self.zb.clone_from(zb);
        (self.dx, self.dy) = (dx, dy);
        Ok(())
    }

    fn view(&self) -> View<'_, T, NX, NY> {
        View {
            cells: &self.cells,
            zb: &self.zb,
            start: &self.cells,
        }
    }

    /// Sets cell (i, j): depth in [`limits::DEPTH`], momenta giving velocities in
    /// [`limits::SPEED`].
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
        let Some(slot) = self.cells.get_mut(j).and_then(|r| r.get_mut(i)) else {
            return Err(Error::invalid(
                "i",
                i as f64,
                "a cell index inside the grid",
            ));
        };
        *slot = c;
        Ok(())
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

    /// One SSP-RK2 step from time `t`, of at most `dt_max` (s), then friction (see [`super`]).
    ///
    /// The step is sized by the wave speeds of the start state. If the first stage's state is
    /// faster, so that Δt would give a Courant number above [`COURANT_LIMIT`] in the second stage
    /// (a dam-break front reaching dry ground, a mass released on a steep slope), the step is
    /// redone from the start with Δt scaled down to the second stage's speeds, at most
    /// [`MAX_RETRIES`] times; [`StepReport::retries`] counts them.
    ///
    /// On error (a non-finite state, which the CFL condition should exclude) the grid is left as
    /// it was before the step.
    pub fn step<R, Rc, E, F>(
        &mut self,
        scheme: &Scheme<T, R, Rc>,
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        dt_max: T,
    ) -> Result<StepReport<T>, Error>
    where
        R: Riemann<T>,
        Rc: Reconstruction<T>,
        E: EarthPressureLaw<T>,
        F: FrictionLaw<T>,
    {
        self.step_dispersive(scheme, phys, &Hydrostatic, &mut (), bcs, t, dt_max)
    }

    /// [`Self::step`] with the dispersive part `disp` ([`super::nh`]): each Heun stage's rate
    /// gains the momentum rate h·D of that stage's state, solved in `scratch`, and the bed
    /// friction presses with g h + p_nh (eq. 32 at the bed): a cell resting at the start with the
    /// p_nh of the start state, every cell after the second stage with that of the first-stage
    /// state U¹ (the step's last solve). With [`Hydrostatic`] this is [`Self::step`], bit for
    /// bit.
    ///
    /// On error (a non-finite state, or a dispersive solve that met a zero pivot) the grid is left
    /// as it was before the step.
    #[allow(clippy::too_many_arguments)] // the step's context and the dispersive part's
    pub fn step_dispersive<R, Rc, E, F, D>(
        &mut self,
        scheme: &Scheme<T, R, Rc>,
        phys: &Physics<T, E, F>,
        disp: &D,
        scratch: &mut D::Scratch,
        bcs: &Boundaries<T>,
        t: T,
        dt_max: T,
    ) -> Result<StepReport<T>, Error>
    where
        R: Riemann<T>,
        Rc: Reconstruction<T>,
        E: EarthPressureLaw<T>,
        F: FrictionLaw<T>,
        D: Dispersion<T, NX, NY>,
    {
        limits::TIME.check("t", t)?;
        limits::STEP.check("dt_max", dt_max)?;
        self.start = self.cells;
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
            self.cells = self.start;
            let view = View {
                cells: &self.cells,
                zb: &self.zb,
                start: &self.start,
            };
            let speeds = rates(&view, &mut self.rate, scheme, phys, bcs, t, spacing, false);
            disp.add_rate(
                &self.cells,
                &self.zb,
                spacing,
                phys,
                bcs,
                t,
                false,
                scratch,
                &mut self.rate,
            )?;
            let dt = time_step(scheme.cfl(), speeds, spacing, dt_cap);
            let mut clamped = 0u32;
            for (j, (row, (r0, rr))) in self
                .cells
                .iter_mut()
                .zip(self.start.iter().zip(self.rate.iter()))
                .enumerate()
            {
                for (i, (c, (c0, rate))) in row.iter_mut().zip(r0.iter().zip(rr.iter())).enumerate()
                {
                    let p_nh = disp.bed_pressure_nh(scratch, i, j);
                    let (next, cl) = first_stage_nh(c0, rate, dt, phys, p_nh);
                    *c = next;
                    clamped += cl as u32;
                }
            }
            let view = View {
                cells: &self.cells,
                zb: &self.zb,
                start: &self.start,
            };
            let speeds2 = rates(
                &view,
                &mut self.rate,
                scheme,
                phys,
                bcs,
                t + dt,
                spacing,
                true,
            );
            if let Err(e) = disp.add_rate(
                &self.cells,
                &self.zb,
                spacing,
                phys,
                bcs,
                t + dt,
                true,
                scratch,
                &mut self.rate,
            ) {
                self.cells = self.start;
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
        let mut finite = true;
        for (j, (row, (r0, rr))) in self
            .cells
            .iter_mut()
            .zip(self.start.iter().zip(self.rate.iter()))
            .enumerate()
        {
            for (i, (c, (c0, rate))) in row.iter_mut().zip(r0.iter().zip(rr.iter())).enumerate() {
                let (next, cl) = advance(c0, rate, half * dt, hd);
                report.clamped += cl as u32;
                *c = rub_nh(&next, phys, dt, disp.bed_pressure_nh(scratch, i, j));
                finite &= c.is_finite();
            }
        }
        if !finite {
            self.cells = self.start;
            return Err(NoSolution::NonFinite { time: t.to_f64() }.into());
        }
        Ok(report)
    }
}

/// The rate dU/dt of every cell into `rate`; returns the largest x- and y-face wave speeds. Each
/// face is computed once: a line's faces roll along it, the previous one reused. With
/// `accumulate` the rate is added to what `rate` holds (Heun's second stage).
#[allow(clippy::too_many_arguments)] // the step's context, as in `ops::cell_rate`
fn rates<T, S, R, Rc, E, F, const NX: usize, const NY: usize>(
    src: &S,
    rate: &mut [[[T; 3]; NX]; NY],
    scheme: &Scheme<T, R, Rc>,
    phys: &Physics<T, E, F>,
    bcs: &Boundaries<T>,
    t: T,
    spacing: (T, T),
    accumulate: bool,
) -> (T, T)
where
    T: Real,
    S: CellSource<T>,
    R: Riemann<T>,
    Rc: Reconstruction<T>,
    E: EarthPressureLaw<T>,
    F: FrictionLaw<T>,
{
    // The x and y fluxes of each cell first go into scratch rows, so that the cell rate sees all
    // four faces at once.
    let (mut sx, mut sy) = (T::ZERO, T::ZERO);
    let mut south: [FaceFlux<T>; NX] = [FaceFlux::default(); NX];
    for (i, s) in south.iter_mut().enumerate() {
        *s = y_face(src, bcs, scheme, phys, i, 0, t);
        sy = sy.max(s.speed);
    }
    for (j, rrow) in rate.iter_mut().enumerate() {
        let mut west = x_face(src, bcs, scheme, phys, 0, j, t);
        sx = sx.max(west.speed);
        for (i, (r, s)) in rrow.iter_mut().zip(south.iter_mut()).enumerate() {
            let east = x_face(src, bcs, scheme, phys, i + 1, j, t);
            let north = y_face(src, bcs, scheme, phys, i, j + 1, t);
            sx = sx.max(east.speed);
            sy = sy.max(north.speed);
            let rate = cell_rate(
                src,
                bcs,
                scheme,
                phys,
                (i, j),
                t,
                spacing,
                [&west, &east, s, &north],
            );
            *r = if accumulate { sum(r, &rate) } else { rate };
            west = east;
            *s = north;
        }
    }
    (sx, sy)
}

#[cfg(test)]
mod tests;
