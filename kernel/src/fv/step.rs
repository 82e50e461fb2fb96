//! The step, written once: SSP-RK2 with retries and friction over a grid's view, run by the
//! storage's executor ([`super::exec`]); and the loop that advances a grid to a time.
//!
//! # One step ([`Model::step`])
//!
//! From the state U⁰ at time t, with Δt = cfl / r from the first stage's largest rate of a cell's
//! own faces, r = max_cells (max(s_w, s_e)/Δx + max(s_s, s_n)/Δy) for the face wave speeds s (no
//! y faces on a line, below), capped at the step's and the model's largest Δt:
//!
//! ```text
//! U¹    = U⁰ + Δt R(U⁰)                  first stage; a cell at rest also rubbed (ops::first_stage)
//! Uⁿ⁺¹  = rub(U⁰ + Δt (R(U⁰) + R(U¹))/2)  second stage in sum form, then friction over Δt
//! ```
//!
//! where R is the finite-volume rate (`super::ops::cell_rate`) plus, with a dispersive part,
//! the momentum rate h·D of that stage's state ([`super::nh`]); friction presses with the bed
//! pressure g h + p_nh of the step's last solve; the volume through the open and inflow edges
//! is Δt/2 (Q⁰ + Q¹) from the same edge fluxes (`StepReport::outflow`). A law that entrains ([`super::entrain`]) then
//! adds the eroded depth to each moving cell, from the storage's erodible layer. If the second stage's Courant number exceeds
//! [`COURANT_LIMIT`] (the second stage's Δt r) the step is redone from U⁰ with Δt scaled to the second stage's speeds, at
//! most [`MAX_RETRIES`] times. On an error (a non-finite state, a failed dispersive solve) the
//! state is left as it was before the step.
//!
//! At first order ([`super::FirstOrder`], or a reconstruction whose `order2()` is false) the
//! step is one forward-Euler stage, Godunov's scheme, first order in space and time:
//!
//! ```text
//! Uⁿ⁺¹  = rub(U⁰ + Δt R(U⁰))             friction over Δt; Δt from U⁰'s speeds, no retry
//! ```
//!
//! with the outflow Δt Q⁰. A second stage buys a first-order scheme no order, only its time
//! error, which the spatial error of one cell's width outweighs, at twice the work; the
//! Courant number Δt r = cfl ≤ [`COURANT_LIMIT`] of the stage's own speeds is the positivity
//! bound, so nothing needs redoing. Tested against the textbook scheme written out
//! (`a_first_order_step_is_one_euler_stage_of_godunovs_scheme`).
//!
//! # The passes
//!
//! Each pass writes whole rows and reads the rest, so the storage's executor may run strips of
//! rows at once (the host) or all rows in order (the kernel). The rates pass rolls along each
//! row: every x face is computed once, every y face once per strip (a strip computes the south
//! faces of its first row, which the strip below also computes as its north faces), and the
//! values do not depend on the strips: kernel and host agree to the last bit. A face is
//! reconstructed once per stage, its rule and face values with it: the flux and the bed source
//! of the cells on both sides read them ([`super::Face`]). The x faces of a row roll one stencil
//! along it, and where the storage lends a column cache ([`super::Column`]: the host's grids,
//! the kernel's with [`super::Columns`]) each column's y faces roll from row to row, so that
//! each cell is prepared once per stage for each axis (`super::ops`, each
//! face once, each cell once); a column's roll is trusted only where the row below in the same
//! strip computed its north face, and made afresh elsewhere.
//!
//! # A line
//!
//! A grid one cell wide (ny = 1) with walls south and north is a 1-D channel, and is stepped as a
//! line: the rates pass computes its x faces only, each cell's rate is the x sweep's
//! −(F_e − F_w)/Δx + S_x, and Δt = cfl / max_cells (max(s_w, s_e)/Δx). The 2-D step would add
//! two wall faces per cell whose states are mirror images of each other: for a flow without y
//! momentum (v = 0, the only state a 1-D case has) their fluxes cancel and the y bed source is
//! zero, so the state is the 2-D step's to the bit for the same Δt (tested on every 1-D case
//! against [`Model::with_line`]`(false)`); but their wave speed, the celerity (g h)^½, enters
//! each cell's rate as (g h)^½/Δy, and a line took up to twice the steps it needs. The line
//! carries a y momentum along x as its tangential momentum (the 2-D step would reflect it
//! between the walls). The dispersive part solves the line's own component alone: nothing
//! varies across a line, so the correction across it is 0 (`Stage::line`, [`super::nh`]),
//! where the one-cell channel's system between two wall ghosts gives one that depends on Δy.
//!
//! A grid one cell wide along x (nx = 1, ny > 1) with walls west and east is the same channel
//! along y, stepped as a line along y: its y faces only, each made afresh (`column_strip`),
//! and Δt = cfl / max_cells (max(s_s, s_n)/Δy). Turned by a quarter (hu and hv exchanged, each
//! edge's condition on the edge it turns to) it is the row's line to the bit, Δt included.
//!
//! # The active region
//!
//! A cell *holds something* if its depth or its momentum is not zero (a film thinner than the
//! dry threshold counts), and an inflow edge holds something along its whole length. A face
//! carries flux only if one of its two cells holds something: where any cell of a face's
//! stencil is dry the face takes h, u, v at first order (`super::ops`, wet/dry margins), so
//! between two empty cells both sides have h* = 0, and the Riemann solver gives no flux and no
//! wave speed; an empty cell's bed source is zero for the same reason, and friction leaves a
//! cell without momentum as it is. What a stage changes therefore lies at most one cell (in x
//! or in y) from what held something before it, and a step of two stages, every retry
//! included, changes nothing more than [`HALO`] = 2 cells from every cell that held something
//! at its start.
//!
//! The step works on that active region only: for each row j the columns [lo_j, hi_j) within
//! [`HALO`] cells of a cell that holds something in rows j − 2 … j + 2 (one interval per row,
//! the hull of what is there: never fewer cells), kept in the storage's `spans` (two words per
//! row, computed once per step from the start state; solid cells inside a span are done as
//! before, at the cost of a test). The spans are kept from one step to the next: outside the
//! spans a step leaves no cell holds anything and none changed, so the next step copies its
//! start state and looks for what holds something only inside them (a storage sets a row
//! whole where its cells change other than by a step, [`super::Arrays::spans`]): a large grid
//! with a small flow pays for the flow, not for the grid. The rates, both stages, friction, the wave-speed maxima of
//! the time step and the edge outflow visit only the spans; the rows' strips are cut by the
//! cells in the spans ([`super::exec::Spanned`]), so an executor balances the work and a row
//! without active cells costs nothing. The faces and cells left out are exactly ones whose
//! flux, speed and update are zero, and every sum the step takes skips only zero terms, so the
//! result is the full step's to the bit (tested on every case, the shipped DEMs and random
//! patches against [`Model::with_active_region`]`(false)`, which steps every cell; a halo of
//! one cell fails those tests). A dispersive part that needs every cell
//! ([`Dispersion::local`] false) makes every row whole; the Boussinesq part solves its lines on
//! the spans ([`super::nh`]: a cell outside them and its neighbours are dry, so switched off).

use super::boundary::Bc;
use super::cell::Cell;
use super::entrain::erode;
use super::exec::{Executor, Rows, Spanned};
use super::friction::FrictionLaw;
use super::model::{Config, Model, Storage};
use super::nh::{Dispersion, EarthSlot, NhMut, NhRef, Stage};
use super::ops::{
    COURANT_LIMIT, MAX_RETRIES, advance, cell_rate, column_rate, first_stage, retry_cap, rub, sum,
    time_step, x_face, y_face,
};
use super::reconstruct::Reconstruction;
use super::riemann::Face;
use super::stencil::{Column, ColumnWork, Roll};
use super::view::{Arrays, GridMut, StateRef};
use crate::{Error, NoSolution, Real, limits};
use core::ops::ControlFlow;

/// How far beyond the cells that hold something the step's active region reaches (cells): what
/// one stage changes lies at most one cell from what held something, and a step has two stages
/// (module documentation).
pub const HALO: usize = 2;

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport<T> {
    /// The time step taken (s).
    pub dt: T,
    /// The cap on Δt the step had: the least of the model's largest Δt, the caller's and, in
    /// [`Model::advance_to`], the time left (s). Δt = cap where the CFL condition allows more.
    pub cap: T,
    /// The larger Courant number of the two stages (of the one stage at first order): Δt
    /// times the largest rate of a cell's own faces, max(s_w, s_e)/Δx + max(s_s, s_n)/Δy
    /// (module documentation).
    pub courant: T,
    /// Cells whose depth rounding made negative and that were set to 0 (expected: 0).
    pub clamped: u32,
    /// The net volume that left through the open and inflow edges over the step (m³; negative
    /// where more came in), Δt/2 (Q⁰ + Q¹) from the mass fluxes of the edge faces in each
    /// stage (Δt Q⁰ at first order): the outflow term of the volume balance, 0 with walls all
    /// round.
    pub outflow: T,
    /// How many times the step was redone with a smaller Δt.
    pub retries: u32,
}

/// Why [`Model::advance_to`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The grid's time is the end time.
    Reached,
    /// The step budget was spent first.
    Budget,
    /// Δt fell below the resolution of t: t + Δt = t, no progress is possible.
    Stalled,
    /// The caller's `on_step` asked to stop.
    Halted,
}

/// What [`Model::advance_to`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advance<T> {
    /// The grid's time when it stopped (s).
    pub t: T,
    /// The steps taken.
    pub steps: u64,
    /// Why it stopped.
    pub stop: Stop,
}

/// An `on_step` for [`Model::advance_to`] that watches nothing.
pub fn unobserved<G, T>(_grid: &G, _report: &StepReport<T>) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

impl<C: Config> Model<C> {
    /// One step of `grid` from its time, of at most `dt_max` (s) and the model's largest Δt
    /// (module documentation); the grid's time advances by Δt.
    pub fn step<G: Storage<C::T>>(
        &self,
        grid: &mut G,
        dt_max: C::T,
    ) -> Result<StepReport<C::T>, Error> {
        limits::STEP.check("dt_max", dt_max)?;
        let exec = grid.exec();
        let (mut g, mut nh) = grid.views()?;
        let r = self.step_view(&mut g, &mut nh, exec, dt_max)?;
        *g.a.t += r.dt;
        Ok(r)
    }

    /// Steps `grid` until its time is `t_end` (s), in at most `budget` steps, each capped at the
    /// time left so that the last lands on `t_end` exactly (the clock is then set to `t_end`,
    /// whatever t + Δt rounds to). After every step `on_step` sees the grid and the step's
    /// report; [`ControlFlow::Break`] stops the advance ([`Stop::Halted`]).
    ///
    /// A grid already at or past `t_end` takes no step. An error of a step leaves the grid as
    /// it was before that step.
    pub fn advance_to<G, S>(
        &self,
        grid: &mut G,
        t_end: C::T,
        budget: u64,
        mut on_step: S,
    ) -> Result<Advance<C::T>, Error>
    where
        G: Storage<C::T>,
        S: FnMut(&G, &StepReport<C::T>) -> ControlFlow<()>,
    {
        limits::TIME.check("t_end", t_end)?;
        let mut steps = 0u64;
        let stop = loop {
            let t = grid.time();
            if !(t < t_end) {
                break Stop::Reached;
            }
            if steps >= budget {
                break Stop::Budget;
            }
            let left = t_end - t;
            let report = {
                let exec = grid.exec();
                let (mut g, mut nh) = grid.views()?;
                let r = self.step_view(&mut g, &mut nh, exec, left)?;
                let landed = r.dt >= left || t + r.dt >= t_end;
                *g.a.t = if landed { t_end } else { t + r.dt };
                r
            };
            steps += 1;
            // The step changed the state even if it did not move the clock: on_step sees it.
            let halted = on_step(grid, &report).is_break();
            if !(grid.time() > t) {
                break Stop::Stalled;
            }
            if halted {
                break Stop::Halted;
            }
        };
        Ok(Advance {
            t: grid.time(),
            steps,
            stop,
        })
    }

    /// Solves the dispersive part for the grid's state at its time, with a_h in its centred
    /// form (no stage rates: for outputs, not for a step), into the grid's storage; returns the
    /// relative residual (0 for a hydrostatic model). The correction and the bed pressure are
    /// then read through the storage (the kernel's `Grid::nh`). The next step's warm start is
    /// this solve's: solve on a copy to leave a run as it would be.
    pub fn solve_dispersion<G: Storage<C::T>>(&self, grid: &mut G) -> Result<C::T, Error> {
        let exec = grid.exec();
        let (g, mut nh) = grid.views()?;
        let stage = Stage {
            state: StateRef {
                nx: g.nx,
                ny: g.ny,
                spacing: g.spacing,
                cells: g.a.cells,
                zb: g.a.zb,
                start: &[],
                solid: g.a.solid,
            },
            phys: &self.phys,
            bcs: &self.bcs,
            t: *g.a.t,
            second: false,
            spans: &[],
            line: self.is_one_d((g.nx, g.ny)),
        };
        self.disp.solve(&stage, &mut nh, exec)
    }

    /// The step on the views; leaves the time to the caller.
    fn step_view<X: Executor, K: EarthSlot<C::T>>(
        &self,
        g: &mut GridMut<'_, C::T>,
        nh: &mut NhMut<'_, C::T, K>,
        exec: X,
        dt_max: C::T,
    ) -> Result<StepReport<C::T>, Error> {
        let t = *g.a.t;
        limits::TIME.check("t", t)?;
        let (nx, ny, spacing) = (g.nx, g.ny, g.spacing);
        self.disp.check_storage(nh, (nx, ny), self.phys.earth())?;
        let e_s = self.phys.friction().growth();
        if e_s > C::T::ZERO && g.a.erodible.len() != g.a.cells.len() {
            return Err(Error::Storage {
                what: "erodible depths (a law that entrains needs the storage's erodible layer)",
                needed: g.a.cells.len(),
                provided: g.a.erodible.len(),
            });
        }
        let a = &mut g.a;
        self.find_active_region(a.cells, a.start, nx, a.spans);
        // Heun's two stages above first order, one Euler stage at first order (module
        // documentation).
        let heun = self.scheme.recon().order2();
        let cap = dt_max.min(self.dt_max);
        let cfl = self.scheme.cfl();
        let mut dt_cap = cap;
        let mut report = StepReport {
            dt: cap,
            cap,
            courant: C::T::ZERO,
            clamped: 0,
            outflow: C::T::ZERO,
            retries: 0,
        };
        for attempt in 0..=MAX_RETRIES {
            // A retry starts again from U⁰; the first attempt has it already (copied above).
            if attempt > 0 {
                copy(a.cells, a.start);
            }
            let st = StateRef {
                nx,
                ny,
                spacing,
                cells: a.cells,
                zb: a.zb,
                start: a.start,
                solid: a.solid,
            };
            let r0 = self.rates(&st, a.rate, a.faces, a.columns, a.spans, exec, t, false);
            let q0 = self.edge_outflow(&st, a.spans, t);
            self.add_dispersion(&st, t, false, (nh, a.spans), a.rate, exec)?;
            let dt = time_step(cfl, r0, dt_cap);
            if !heun {
                // One Euler stage: Δt is its own stage's, nothing to redo.
                report = StepReport {
                    dt,
                    cap,
                    courant: dt * r0,
                    clamped: 0,
                    outflow: dt * q0,
                    retries: 0,
                };
                break;
            }
            let clamped = self.first_stage(a, nh.as_ref(), nx, dt, exec);
            let st = StateRef {
                nx,
                ny,
                spacing,
                cells: a.cells,
                zb: a.zb,
                start: a.start,
                solid: a.solid,
            };
            let r1 = self.rates(&st, a.rate, a.faces, a.columns, a.spans, exec, t + dt, true);
            let q1 = self.edge_outflow(&st, a.spans, t + dt);
            if let Err(e) = self.add_dispersion(&st, t + dt, true, (nh, a.spans), a.rate, exec) {
                copy(a.cells, a.start);
                return Err(e);
            }
            let courant2 = dt * r1;
            report = StepReport {
                dt,
                cap,
                courant: (dt * r0).max(courant2),
                clamped,
                outflow: C::T::from_f64(0.5) * dt * (q0 + q1),
                retries: attempt,
            };
            match retry_cap(dt, courant2, C::T::from_f64(COURANT_LIMIT), cfl) {
                Some(next) if attempt < MAX_RETRIES => dt_cap = next,
                _ => break,
            }
        }
        let (clamped, finite) = self.last_stage(a, nh.as_ref(), nx, (report.dt, heun), exec);
        if !finite {
            copy(a.cells, a.start);
            return Err(NoSolution::NonFinite { time: t.to_f64() }.into());
        }
        report.clamped += clamped;
        if e_s > C::T::ZERO {
            let hd = self.phys.h_dry();
            for (c, e) in a.cells.iter_mut().zip(a.erodible.iter_mut()) {
                (*c, *e) = erode(c, *e, e_s, report.dt, hd);
            }
        }
        Ok(report)
    }

    /// The rate Q (m³/s) at which volume leaves `st` through its open and inflow edges: the
    /// mass fluxes of the edge faces, the same values the rates pass used (a wall's are not
    /// computed: no mass crosses it). One serial pass over the 2 (nx + ny) edge faces, so the
    /// sum does not depend on the executor.
    ///
    /// Only the edge faces of active cells (`spans`) are computed: the others carry no mass, and
    /// a sum that skips zero terms is the same to the bit.
    fn edge_outflow(&self, st: &StateRef<'_, C::T>, spans: &[[usize; 2]], t: C::T) -> C::T {
        let (nx, ny) = (st.nx, st.ny);
        let (dx, dy) = st.spacing;
        let b = &self.bcs;
        let mut q = C::T::ZERO;
        let open = |bc: &Bc<C::T>| !matches!(bc, Bc::Wall);
        let inside =
            |span: Option<&[usize; 2]>, i: usize| span.is_some_and(|s| s[0] <= i && i < s[1]);
        if open(&b.west) || open(&b.east) {
            for (j, span) in spans.iter().enumerate().take(ny) {
                if open(&b.east) && inside(Some(span), nx - 1) {
                    q += dy * x_face(self, st, t, nx, j).flux.left[0];
                }
                if open(&b.west) && inside(Some(span), 0) {
                    q -= dy * x_face(self, st, t, 0, j).flux.right[0];
                }
            }
        }
        if open(&b.south) || open(&b.north) {
            let (first, last) = (spans.first(), spans.get(ny.saturating_sub(1)));
            for i in 0..nx {
                if open(&b.north) && inside(last, i) {
                    q += dx * y_face(self, st, t, i, ny).flux.left[0];
                }
                if open(&b.south) && inside(first, i) {
                    q -= dx * y_face(self, st, t, i, 0).flux.right[0];
                }
            }
        }
        q
    }

    /// The step's start state `start` from `cells`, and its active region into `spans`, one
    /// [lo, hi) per row (module documentation); every row whole where the model steps every
    /// cell or its dispersive part is not local.
    ///
    /// Both read only the spans the previous step left in `spans` (every row whole after any
    /// change to the grid from outside a step, [`Storage`]): outside them no cell held
    /// anything when that step began and none was changed by it, so no cell holds anything
    /// there now and `start` is `cells` already (module documentation, the active region).
    fn find_active_region(
        &self,
        cells: &[Cell<C::T>],
        start: &mut [Cell<C::T>],
        nx: usize,
        spans: &mut [[usize; 2]],
    ) {
        let whole = !self.active || !self.disp.local();
        let ny = spans.len();
        let b = &self.bcs;
        let inflow = |bc: &Bc<C::T>| bc.feeds();
        let (west, east) = (inflow(&b.west), inflow(&b.east));
        let (south, north) = (inflow(&b.south), inflow(&b.north));
        let zero = C::T::ZERO;
        let holds = |c: &Cell<C::T>| c.h != zero || c.hu != zero || c.hv != zero;
        let empty = [nx, 0];
        // Where every row was whole, one copy of the grid: at the firmware's opt-level s a copy
        // per row is a `memmove` call per row, 60 instructions per cell update more on the M4F's
        // water scene (`scripts/measure-firmware`).
        let all = spans.iter().all(|s| *s == [0, nx]);
        if all {
            copy(start, cells);
        }
        for (j, span) in spans.iter_mut().enumerate() {
            // What the previous step left: the only cells that may hold something, and that
            // may differ from `start`.
            let [p0, p1] = *span;
            let (p0, p1) = (p0.min(nx), p1.min(nx));
            let k0 = j.saturating_mul(nx);
            let (a, z) = (k0.saturating_add(p0), k0.saturating_add(p0.max(p1)));
            let row = cells.get(a..z).unwrap_or_default();
            if let (false, Some(dst)) = (all, start.get_mut(a..z)) {
                copy(dst, row);
            }
            if whole {
                *span = [0, nx];
                continue;
            }
            let (mut lo, mut hi) = match row.iter().position(holds) {
                Some(lo) => (
                    p0 + lo,
                    row.iter().rposition(holds).map_or(nx, |h| p0 + h + 1),
                ),
                None => (nx, 0),
            };
            if west {
                (lo, hi) = (0, hi.max(1));
            }
            if east {
                (lo, hi) = (lo.min(nx.saturating_sub(1)), nx);
            }
            if (south && j == 0) || (north && j + 1 == ny) {
                (lo, hi) = (0, nx);
            }
            *span = if lo < hi {
                [lo.saturating_sub(HALO), hi.saturating_add(HALO).min(nx)]
            } else {
                empty
            };
        }
        if whole {
            return;
        }
        // The hull over rows j − HALO … j + HALO, in place: `below` keeps the rows' own spans
        // of the HALO rows below j, which are overwritten by then.
        let mut below = [empty; HALO];
        for j in 0..ny {
            let own = spans.get(j).copied().unwrap_or(empty);
            let mut s = below.iter().fold(own, |s, &o| union(s, o));
            for o in spans.iter().skip(j + 1).take(HALO) {
                s = union(s, *o);
            }
            if let Some(slot) = below.get_mut(j % HALO) {
                *slot = own;
            }
            if let Some(d) = spans.get_mut(j) {
                *d = s;
            }
        }
    }

    /// Whether a grid of `ny` rows is a line along x: one row between walls south and north,
    /// stepped in x alone (module documentation).
    #[inline]
    pub(crate) fn is_line(&self, ny: usize) -> bool {
        self.line
            && ny == 1
            && matches!(self.bcs.south, Bc::Wall)
            && matches!(self.bcs.north, Bc::Wall)
    }

    /// Whether a grid of `nx` × `ny` cells is a line along y: one column (of more than one
    /// row: a single cell is a line along x) between walls west and east, stepped in y alone
    /// (module documentation).
    #[inline]
    pub(crate) fn is_column(&self, (nx, ny): (usize, usize)) -> bool {
        self.line
            && nx == 1
            && ny > 1
            && matches!(self.bcs.west, Bc::Wall)
            && matches!(self.bcs.east, Bc::Wall)
    }

    /// Whether a grid of `nx` × `ny` cells is stepped as a line, along x ([`Self::is_line`])
    /// or along y ([`Self::is_column`]): what the dispersive part is told ([`Stage::line`]).
    #[inline]
    fn is_one_d(&self, (nx, ny): (usize, usize)) -> bool {
        self.is_line(ny) || self.is_column((nx, ny))
    }

    /// The dispersive part's momentum rate of the state `st` added to `rate`.
    fn add_dispersion<X: Executor, K: EarthSlot<C::T>>(
        &self,
        st: &StateRef<'_, C::T>,
        t: C::T,
        second: bool,
        (nh, spans): (&mut NhMut<'_, C::T, K>, &[[usize; 2]]),
        rate: &mut [[C::T; 3]],
        exec: X,
    ) -> Result<(), Error> {
        let stage = Stage {
            state: *st,
            phys: &self.phys,
            bcs: &self.bcs,
            t,
            second,
            spans,
            line: self.is_one_d((st.nx, st.ny)),
        };
        self.disp.add_rate(&stage, nh, rate, exec)
    }

    /// The rate dU/dt of every cell of `st` into `rate` (added to it with `accumulate`: Heun's
    /// second stage); returns the largest rate of a cell's own faces (1/s),
    /// max(s_w, s_e)/Δx + max(s_s, s_n)/Δy over the cells in `spans` (a line: the x term only),
    /// whose inverse times cfl is the time step.
    /// `faces` is one row of faces, their fluxes and face values: the south faces of the row
    /// being done, rolled north (module documentation); the west face of a cell is its west
    /// neighbour's east face. `columns`, where the storage lends one, takes the face row's place
    /// with each column's y roll ([`Column`]). Only the cells in `spans` (the active region) get
    /// a rate; a south face is computed afresh where the row below did not compute it as its
    /// north face.
    #[allow(clippy::too_many_arguments)]
    fn rates<X: Executor>(
        &self,
        st: &StateRef<'_, C::T>,
        rate: &mut [[C::T; 3]],
        faces: &mut [Face<C::T>],
        columns: &mut [Column<C::T>],
        spans: &[[usize; 2]],
        exec: X,
        t: C::T,
        accumulate: bool,
    ) -> C::T {
        let nx = st.nx;
        let data = Spanned::new(Rows::new(rate, nx), spans);
        let join = |a: C::T, b: C::T| a.max(b);
        if !self.is_line(st.ny) && columns.len() >= nx {
            let strip = |first, data, work: &mut [Column<C::T>]| {
                self.rates_strip(st, (t, accumulate), first, data, work)
            };
            exec.run(data, columns, &strip, &join)
        } else {
            let strip = |first, data, work: &mut [Face<C::T>]| {
                self.rates_strip(st, (t, accumulate), first, data, work)
            };
            exec.run(data, faces, &strip, &join)
        }
    }

    /// [`Self::rates`] of one strip of rows, whose first row is `first`, with the work row
    /// `south` (module documentation).
    fn rates_strip<W: ColumnWork<C::T>>(
        &self,
        st: &StateRef<'_, C::T>,
        (t, accumulate): (C::T, bool),
        first: usize,
        data: Spanned<'_, Rows<'_, [C::T; 3]>>,
        south: &mut [W],
    ) -> C::T {
        let nx = st.nx;
        if self.is_column((nx, st.ny)) {
            return self.column_strip(st, (t, accumulate), first, data);
        }
        let line = self.is_line(st.ny);
        let ctx = (self, st, t);
        let (rows, spans) = data.into_parts();
        let (idx, idy) = (C::T::ONE / st.spacing.0, C::T::ONE / st.spacing.1);
        // The largest rate of a cell's own faces, max(s_w, s_e)/Δx + max(s_s, s_n)/Δy (1/s).
        let mut most = C::T::ZERO;
        let south = south.get_mut(..nx).unwrap_or_default();
        // The span of the row below in this strip: its north faces are this row's south.
        let mut below = [0usize, 0];
        let rows = rows.into_slice();
        for (dj, &[lo, hi]) in spans.iter().enumerate() {
            let j = first + dj;
            let done = below;
            below = [0, 0];
            if lo >= hi {
                continue;
            }
            let k0 = dj.saturating_mul(nx);
            let cells = k0.saturating_add(lo)..k0.saturating_add(hi);
            let Some(row) = rows.get_mut(cells) else {
                continue;
            };
            below = [lo, hi];
            // The row's x faces, each cell fetched and prepared once (`Roll`).
            let mut xs = Roll::<_, false>::new(ctx, j, lo);
            let mut west = xs.face(ctx);
            // A line has no y faces (module documentation): a loop of its own, since the
            // shared loop with its y faces optional costs a line 1.7 % more instructions
            // (`scripts/measure-speed`, Saint-Venant 1-D).
            if line {
                for (i, r) in (lo..).zip(row.iter_mut()) {
                    xs.advance(ctx);
                    let east = xs.face(ctx);
                    most = most.max(west.flux.speed.max(east.flux.speed) * idx);
                    let cr = cell_rate(self, st, (i, j), [&west, &east], None);
                    *r = if accumulate { sum(r, &cr) } else { cr };
                    west = east;
                }
                continue;
            }
            // The work row's columns of the span (a line needs none).
            let Some(south) = south.get_mut(lo..hi) else {
                continue;
            };
            for (i, w) in (lo..).zip(south.iter_mut()) {
                if !(done[0] <= i && i < done[1]) {
                    // Afresh: a column's roll starts at this row's south face.
                    let s = match w.roll() {
                        Some(roll) => {
                            *roll = Roll::new(ctx, i, j);
                            roll.face(ctx)
                        }
                        None => y_face(self, st, t, i, j),
                    };
                    *w.south() = s;
                }
            }
            for (i, (r, w)) in (lo..).zip(row.iter_mut().zip(south.iter_mut())) {
                xs.advance(ctx);
                let east = xs.face(ctx);
                // The column's roll stands at this row's south face.
                let north = match w.roll() {
                    Some(roll) => {
                        roll.advance(ctx);
                        roll.face(ctx)
                    }
                    None => y_face(self, st, t, i, j + 1),
                };
                let s = *w.south();
                let x = west.flux.speed.max(east.flux.speed) * idx;
                most = most.max(x + s.flux.speed.max(north.flux.speed) * idy);
                let cr = cell_rate(self, st, (i, j), [&west, &east], Some([&s, &north]));
                *r = if accumulate { sum(r, &cr) } else { cr };
                west = east;
                *w.south() = north;
            }
        }
        most
    }

    /// [`Self::rates_strip`] of a line along y (one column between walls, module
    /// documentation): each row's one cell from its y faces alone, no x faces, no x wave speed.
    /// Each face is made afresh ([`y_face`]: the roll's to the bit), and the north face of a
    /// row is the south face of the next in the strip: a roll carried up the column would make
    /// the step's rolls shared code, which costs the device's 2-D scenes (the M4F water scene 45
    /// instructions per cell update more), and a column is a short line.
    #[inline(never)]
    fn column_strip(
        &self,
        st: &StateRef<'_, C::T>,
        t: (C::T, bool),
        first: usize,
        data: Spanned<'_, Rows<'_, [C::T; 3]>>,
    ) -> C::T {
        let (t, accumulate) = t;
        let (rows, spans) = data.into_parts();
        let idy = C::T::ONE / st.spacing.1;
        let mut most = C::T::ZERO;
        // The south face of the row, if the row below in this strip made it as its north.
        let mut south: Option<Face<C::T>> = None;
        for (dj, (&[lo, hi], r)) in spans.iter().zip(rows.into_slice().iter_mut()).enumerate() {
            let j = first + dj;
            if !(lo == 0 && hi > 0) {
                south = None;
                continue;
            }
            let s = south.unwrap_or_else(|| y_face(self, st, t, 0, j));
            let north = y_face(self, st, t, 0, j + 1);
            most = most.max(s.flux.speed.max(north.flux.speed) * idy);
            let cr = column_rate(self, st, (0, j), [&s, &north]);
            *r = if accumulate { sum(r, &cr) } else { cr };
            south = Some(north);
        }
        most
    }

    /// The first stage U¹ = U⁰ + Δt R(U⁰) of the start state and the rate of `a` into its
    /// cells (`first_stage`); returns the cells clamped.
    fn first_stage<X: Executor, K: EarthSlot<C::T>>(
        &self,
        a: &mut Arrays<'_, C::T>,
        nh: NhRef<'_, C::T, K>,
        nx: usize,
        dt: C::T,
        exec: X,
    ) -> u32 {
        let (phys, disp) = (&self.phys, &self.disp);
        let (start, rate) = (&*a.start, &*a.rate);
        let pass = |first: usize, strip: Spanned<'_, Rows<'_, Cell<C::T>>>, _: &mut [()]| {
            let mut clamped = 0u32;
            // Asked once per strip, as in `last_stage`: without friction the stage is Euler's.
            let rubs = !phys.friction().none();
            for (k0, cells) in active_cells(first, nx, strip) {
                let (Some(c0), Some(r0)) = (start.get(k0..), rate.get(k0..)) else {
                    continue;
                };
                for (k, (c, (c0, r))) in cells.iter_mut().zip(c0.iter().zip(r0)).enumerate() {
                    let (next, cl) = if rubs {
                        first_stage(c0, r, dt, phys, disp.bed_pressure_nh(&nh, k0 + k))
                    } else {
                        advance(c0, r, dt, phys.h_dry())
                    };
                    *c = next;
                    clamped += u32::from(cl);
                }
            }
            clamped
        };
        let cells = Spanned::new(Rows::new(a.cells, nx), a.spans);
        exec.run(cells, &mut [], &pass, &|a, b| a + b)
    }

    /// The second stage U⁰ + Δt (R(U⁰) + R(U¹))/2 of `a` (`heun`; else the one Euler stage
    /// U⁰ + Δt R(U⁰)) and friction into its cells; returns the cells clamped and whether every
    /// cell is finite.
    fn last_stage<X: Executor, K: EarthSlot<C::T>>(
        &self,
        a: &mut Arrays<'_, C::T>,
        nh: NhRef<'_, C::T, K>,
        nx: usize,
        (dt, heun): (C::T, bool),
        exec: X,
    ) -> (u32, bool) {
        let (phys, disp) = (&self.phys, &self.disp);
        // The rate's weight: Heun's sum of two rates counts half, Euler's one rate whole.
        let weight = if heun { C::T::from_f64(0.5) } else { C::T::ONE };
        let hd = phys.h_dry();
        let (start, rate) = (&*a.start, &*a.rate);
        let pass = |first: usize, strip: Spanned<'_, Rows<'_, Cell<C::T>>>, _: &mut [()]| {
            let (mut clamped, mut finite) = (0u32, true);
            // 0 while every cell is finite, NaN after the first that is not.
            let mut nan = C::T::ZERO;
            // Asked once per strip: a law chosen at run time (the host's enums) is a test.
            let rubs = !phys.friction().none();
            for (k0, cells) in active_cells(first, nx, strip) {
                let (Some(c0), Some(r0)) = (start.get(k0..), rate.get(k0..)) else {
                    finite = false;
                    continue;
                };
                for (k, (c, (c0, r))) in cells.iter_mut().zip(c0.iter().zip(r0)).enumerate() {
                    let (next, cl) = advance(c0, r, weight * dt, hd);
                    clamped += u32::from(cl);
                    *c = if rubs {
                        rub(&next, phys, dt, disp.bed_pressure_nh(&nh, k0 + k))
                    } else {
                        next
                    };
                    nan += c.nan_unless_finite();
                }
            }
            (clamped, finite && nan == C::T::ZERO)
        };
        exec.run(
            Spanned::new(Rows::new(a.cells, nx), a.spans),
            &mut [],
            &pass,
            &|a: (u32, bool), b: (u32, bool)| (a.0 + b.0, a.1 && b.1),
        )
    }
}

/// The union of two spans [lo, hi) as one span (their hull); an empty span (lo ≥ hi) adds
/// nothing.
#[inline]
fn union(a: [usize; 2], b: [usize; 2]) -> [usize; 2] {
    if a[0] >= a[1] {
        b
    } else if b[0] >= b[1] {
        a
    } else {
        [a[0].min(b[0]), a[1].max(b[1])]
    }
}

/// The active cells of a strip of rows whose first row is `first`: for each row with a
/// non-empty span, the index of its first active cell in the grid and those cells.
#[inline]
fn active_cells<'a, A: Send>(
    first: usize,
    nx: usize,
    strip: Spanned<'_, Rows<'a, A>>,
) -> impl Iterator<Item = (usize, &'a mut [A])> {
    let (rows, spans) = strip.into_parts();
    let mut rest = rows.into_slice();
    spans.iter().enumerate().filter_map(move |(dj, &[lo, hi])| {
        // Each row is taken off the front of the strip, so that the cells lent out do not
        // overlap.
        let strip = core::mem::take(&mut rest);
        let at = nx.min(strip.len());
        let (row, tail) = strip.split_at_mut(at);
        rest = tail;
        let k0 = (first + dj).saturating_mul(nx).saturating_add(lo);
        row.get_mut(lo..hi).map(|cells| (k0, cells))
    })
}

/// `dst` ← `src`, element by element over the shorter of the two: no length check that could
/// panic (the view guarantees equal lengths; `copy_from_slice` would assert them, and where the
/// optimiser cannot see the lengths the assertion stays in a firmware build).
#[inline]
fn copy<T: Copy>(dst: &mut [T], src: &[T]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = *s;
    }
}
