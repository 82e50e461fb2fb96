//! The nonhydrostatic (Boussinesq-type) correction of the 2-D step: the dispersive part of the
//! vertical stress, eqs. (29), (31), (32), as a compile-time choice.
//!
//! # The model
//!
//! With the depth-uniform horizontal velocity u = (U, V) of eq. (28), the vertical velocity of
//! eq. (29), w = −∇·[u (z − z_b)], and τ_xx = K τ_zz including the nonhydrostatic part (eq. 39
//! applied to the whole of eq. 32), the momentum balance (25) becomes, friction aside,
//!
//! ```text
//! h Du/Dt = −K ∇(g h²/2 + P) − (g h + p_nh) ∇z_b
//! P    = h³ Γ/α + h² Λ/2        depth-integrated nonhydrostatic pressure / ρ
//! p_nh = h² Γ/2 + h Λ           nonhydrostatic bed pressure / ρ
//! Γ = Q1 − ∇·a,  Q1 = (∇·u)² + tr((∇u)²)
//! Λ = a·∇z_b + Q2,  Q2 = uᵀ H(z_b) u
//! ```
//!
//! with a = Du/Dt; α = 3 is the paper's theory and α = 4 Denlinger & Iverson's enhanced gravity
//! (eq. 62). In 1-D over a flat bed P = h³ (U_x² − U_xt − U U_xx)/α, the dispersive term of
//! Serre's momentum function (38) for α = 3, and a travelling wave satisfies eq. (62), whose
//! solitary waves are eq. (66).
//!
//! Split a = a_h + D with the hydrostatic acceleration a_h = −g (K ∇h + ∇z_b). The correction D
//! solves the linear elliptic system
//!
//! ```text
//! L(D) ≡ h D − (K/α) ∇(h³ ∇·D) + (K/2) ∇(h² ∇z_b·D) − (h²/2) ∇z_b (∇·D) + h ∇z_b (∇z_b·D)
//!      = −K ∇P₀ − p₀ ∇z_b
//! ```
//!
//! where P₀, p₀ are P, p_nh with a = a_h. The step adds h·D to the momentum rates of each Heun
//! stage, from that stage's state (as Basilisk's `green-naghdi.h` does). Flat bed, linear:
//! a − (K h²/α) ∂²a = a_h, so ω² = K g h k² / (1 + K h² k²/α).
//!
//! # The discretisation
//!
//! D lives at cell centres. L is linear, so L(D) = −K ∇P₀ − p₀ ∇z_b is L(a) = h a_h + S_Q for the
//! total acceleration a = a_h + D, S_Q = −K ∇P_Q − p_Q ∇z_b with P_Q, p_Q the parts of P, p_nh
//! quadratic in u (Q1, Q2): the solve is for a, with this right-hand side and a = a_h in
//! switched-off cells, and D = a − a_h after it (`Boussinesq::to_correction`). Solving for a
//! rather than D spares the discrete L(a_h) and holds whatever the discretisation of a_h; the
//! iterates are those of a solve for D from the same start (a = a_h + the previous D).
//!
//! * a_h is the hyperbolic part's own acceleration: from the finite-volume rates R of the same
//!   stage, a_h = (R_hu − u R_h)/h + (u·∇)u (centred ∇u), the Lagrangian acceleration the
//!   hydrostatic step alone would give (`Boussinesq::field`). For short waves (k h ≫ 1) the
//!   correction cancels a_h (L⁻¹(h ·) → 0), so what the momentum keeps is the hyperbolic part's
//!   rate minus a_h. With the centred −g (K ∇h + ∇z_b) in its place that remainder was the upwind
//!   pressure gradient minus the centred one, an anti-diffusion coupled to the continuity
//!   equation: a uniform flow on a flat bed at F = 0.86 and 1.13 (not at 0.68 or 1.58) grew a
//!   1 % bump of depth 50- to 80-fold in 5 s, and the steady transcritical flow over a hump broke
//!   into grid-scale waves at the crest. With the hyperbolic part's own a_h the remainder is the
//!   centred advection, and both stay put (`near_critical_uniform_flow_stays_uniform` and the
//!   unsteady hump in `tests/tests/nh.rs`). Above [`RATES_FROUDE_MAX`] and in switched-off cells,
//!   and without rates (a solve for outputs only), a_h is the centred form.
//! * ∂_n(h³ ∂_n a_n) (n the line's direction) is compact: h³ at a face is the mean of its two
//!   cells, so a line's equations for a_n are tridiagonal; every other derivative is centred over
//!   two cells (∂_x f ≈ (f_{i+1} − f_{i−1})/(2Δx)), second derivatives of z_b over three.
//! * Boundaries: at a wall D·n = 0 (the ghost's normal component is the mirror's, reversed; its
//!   tangential one the mirror's), the velocity the same; scalars (h, z_b, h² ∇z_b·D, h³ ∇·D, P)
//!   are mirrored. Open and inflow edges copy the edge cell (zero gradient) for everything.
//! * Open and inflow edges: the [`OPEN_EDGE_BUFFER`] cells next to them are hydrostatic.
//! * The local switch-off: D = 0 (the cell is hydrostatic) where the cell or one of its four
//!   neighbours has h ≤ max(h_dry, [`Boussinesq::with_switch_off`]'s depth), and where the
//!   Froude number |u|/(g h)^½ exceeds the switch-off Froude number (a breaking front: the
//!   depth-averaged dispersive theory does not hold across a bore, and its correction there only
//!   feeds grid-scale oscillations). The defaults switch off at dry margins only.
//! * Wave breaking: D = 0 where the front is breaking by the criterion of [`breaking`] (a
//!   steep, compressive surface and a bore stronger than F_b = 1.3 within two depths; on by
//!   default), so that the front is the finite-volume step's shock. Its steep pairs are found
//!   once per solve, before pass 1, as every cell's distance to the nearest one along x and y
//!   ([`Breaking::steep_distances`], kept in the y rows, which hold no system until the y
//!   factoring after pass 1: [`SteepSlot`]), which makes the test of a
//!   cell's window O(1) ([`breaking`]'s cost).
//! * The solve: line sweeps. A line's equations for its own component a_n are tridiagonal and
//!   depend on the fields only, so each line is factored once per solve (`Boussinesq::factor`:
//!   the right-hand side and the Thomas elimination's c′ and pivot inverses, kept as
//!   [`LineRow`]s; the sub-diagonal, the forward substitution's one factor that is a few products
//!   of the fields the sweep reads anyway, is made again there: 8 B per cell in f32 for 4 % more
//!   instructions on the M4F granular scene, 1.6 % on the soliton). An x-sweep then
//!   solves every row for a_x with a_y lagged, a y-sweep every column for a_y with the new a_x
//!   (`Boussinesq::sweep`: the terms of the transverse component, their coefficients made from
//!   the fields as the sweep rolls along the line, one forward and one back substitution; kept
//!   in the rows they cost 40 bytes per cell in f32, made they cost the soliton's step 5 % more
//!   instructions, `scripts/measure-speed`); a fixed number of sweeps ([`Boussinesq::with_sweeps`], at most
//!   [`MAX_SWEEPS`]), warm-started from the previous solve. On a single row or column (NX = 1
//!   or NY = 1) every cross term has a derivative across the line, 0 there, the two components
//!   decouple and one sweep is the exact solve; that sweep is made in the factoring of the
//!   lines along the grid (their forward substitution rides along the elimination), and the
//!   lines across it, one cell each, are their diagonals (`Boussinesq::single`), so such a
//!   grid is swept no more ([`Boussinesq::sweeps_for`] is 0); its residual, 0, is not made
//!   (the soliton's step 5,377 → 3,700 instructions per cell-step, `scripts/measure-speed`).
//!   Such a grid between walls, stepped as a line ([`Stage::line`], [`super::step`]), is a
//!   flow that does not vary across it: the equations' component across has no dispersive
//!   term, so D across is 0 and is not solved (the one-cell system's wall ghosts would give
//!   it a D across that depends on the cells' width; `on_a_line_nothing_disperses_across_it`).
//! * The residual after the sweeps, max |L(a) − rhs| / max |rhs| over the switched-on cells (the
//!   system's error relative to its forcing h a_h + S_Q), is kept in [`NhScratch`]. The last
//!   y-sweep solves the y rows exactly, and the last x-sweep the x rows with the a_y it saw, so
//!   L(a) − rhs is the change of the a_y terms of the x rows since then: `Boussinesq::finish`
//!   computes those terms once more, no second application of L (the test
//!   `the_solved_acceleration_satisfies_the_model_equations` checks the solved a against the
//!   equations written out independently).
//! * Storage: a_x (then D_x) and the x rows are row-major, a_y (D_y) and the y rows
//!   column-major, so that each line's own data are contiguous (see [`store`]).
//! * The active region ([`super::step`]): the solve works on the step's spans only ([`Stage`]'s
//!   `spans`). A cell outside them holds nothing and its neighbours are dry (the spans reach
//!   [`super::step::HALO`] cells beyond anything that holds something), so it and they are switched
//!   off, and a switched-on cell reads only its four neighbours: outside the spans D = 0 and
//!   p_nh = 0, the fields are switched off, and a line is solved from the first of its cells in
//!   a span to the last. A switched-off cell's row is its own, a = a_h with no elimination
//!   through it (`LineRow::off`), so a line cut at a span's (dry) ends gives the whole line's
//!   bits: `the_dispersive_part_on_the_region_is_bit_identical_to_the_full_solve`
//!   (tests/tests/active.rs, the correction and the bed pressure compared too). The M4F's
//!   granular scene 9,279 → 5,682 instructions per cell update; the soliton, wet everywhere,
//!   5,338 → 5,682 per cell-step (the lines' range and switch tests, `scripts/measure-speed`).
//!   A y line's cell between its first and last in a span but outside its row's span gets a
//!   switched-off row with a = 0 from the factoring, so that the sweeps test no span (the M4F
//!   scene 5,250 → 4,953, the soliton 5,750 → 5,683).
//!
//! # Bed pressure and friction
//!
//! After the solve, p_nh = p_Q − (h²/2) ∇·a + h a·∇z_b with a = a_h + D (eq. 32 at the bed,
//! `Boussinesq::finish`) is kept per cell; the bed friction of a dispersive step
//! presses with p_b = g h + p_nh, clamped at 0 ([`Physics::bed_pressure`]).
//!
//! # Kernel and host
//!
//! The solve is written once, over the storage's view ([`NhMut`]) and the grid's executor
//! ([`super::exec`]): the kernel's [`NhScratch`] lends its arrays, the host's grid its `Vec`s,
//! and the host's executor runs the lines in parallel, bit-identical in f64. This module holds
//! the model (the fields of pass 1 and the order of the passes); [`lines`] the line solver,
//! [`store`] the storage.
//!
//! # Known limits
//!
//! * K multiplies ∇P from outside the gradient, per cell and direction (K_x in the x row, K_y in
//!   the y row, from the scene's [`EarthPressureLaw`] as in the hydrostatic part). For a constant
//!   K this is the model; where the granular switch makes K jump, K∇P and ∇(KP) differ.
//! * At open and inflow edges the zero-gradient ghost of D is not the flow's: on the steady
//!   transcritical flow over a hump the momentum-rate error it makes decays into the domain like
//!   e^(−d/ℓ), ℓ = h/√3, from O(1) m²/s² at a supercritical outflow edge. Walls are exact.
//! * The sweeps converge by about a factor 3-9 each where Δx ≈ h/4 (a cold start: 1.1e-1, 3.3e-2,
//!   3.8e-3 after 1, 2, 4); warm-started in a run, 4 sweeps keep the residual near 1e-5 on such
//!   grids, with peaks near 5e-3 where the forcing h a_h + S_Q passes through 0 (the oblique
//!   standing wave of `tests/tests/nh.rs`). Where Δx ≫ h the
//!   system is nearly diagonal and one sweep suffices.

use super::boundary::Boundaries;
use super::cell::{Axis, Cell, velocity};
use super::earth::EarthPressureLaw;
use super::exec::{Executor, Rows};
use super::friction::FrictionLaw;
use super::physics::Physics;
use super::view::StateRef;
use crate::{Error, NoSolution, Real, limits};
use core::fmt::Debug;
use lines::{NhSystem, ghost_signs, relative_residual};

pub mod breaking;
pub mod lines;
pub mod store;

pub use breaking::{Breaking, DEFAULT_BREAK_FROUDE, DEFAULT_BREAK_SLOPE, SteepSlot};
pub use lines::LineRow;
pub use store::{NhArrays, NhMut, NhRef, NhScratch, NhStore};

/// The largest number of line sweeps of one solve (the upper end of [`limits::NH_SWEEPS`]).
pub const MAX_SWEEPS: u32 = limits::NH_SWEEPS.hi as u32;

/// Above this Froude number (fronts) a_h is the centred form even where the correction is on:
/// there the hyperbolic rates over a thin depth are not an acceleration of the flow (with the
/// rates everywhere, a dam break onto a dry bed reached 33 m/s against Ritter's 6.3 m/s).
pub const RATES_FROUDE_MAX: u32 = 2;

/// The cells next to an open or inflow edge, this many deep, are hydrostatic (D = 0): the
/// edge's state is the hyperbolic part's (a prescribed inflow, a zero-gradient outflow), which
/// the correction's ghost cannot follow. Without the buffer an unsteady inflow onto still water
/// drove the correction at the inflow cell unbounded; with 2 cells the dam break of the
/// `hump-unsteady` case still drained the channel upstream of the hump onto the supercritical
/// branch (the inflow cell's correction pushed the flow away from the edge); with 6 it reaches
/// the ODE's subcritical state (`tests/tests/nh.rs`). The cost: over the buffer the flow is
/// Saint-Venant's.
pub const OPEN_EDGE_BUFFER: usize = 6;

/// What a dispersive part sees of a stage of the step: the stage's state, the physics and
/// boundaries, the stage's time, and whether it is the second stage.
#[derive(Debug, Clone, Copy)]
pub struct Stage<'a, T, E, F> {
    /// The stage's state.
    pub state: StateRef<'a, T>,
    /// The physics.
    pub phys: &'a Physics<T, E, F>,
    /// The boundaries.
    pub bcs: &'a Boundaries<T>,
    /// The stage's time (s).
    pub t: T,
    /// Whether this is the second stage of the step.
    pub second: bool,
    /// The rows' spans [lo, hi) of the step's active region ([`super::step`]), or empty: every
    /// cell. A local part ([`Dispersion::local`]) works only there.
    pub spans: &'a [[usize; 2]],
    /// Whether the grid is stepped as a line (one row between walls south and north, or one
    /// column between walls west and east, [`super::step`]): the flow does not vary across
    /// it, and the correction's component across is 0 (`Boussinesq::solve_in`).
    pub line: bool,
}

impl<T, E, F> Stage<'_, T, E, F> {
    /// The axis across the grid where it is a line ([`Self::line`]): y for a row, x for a
    /// column; `None` where it is not a line.
    #[inline]
    pub(crate) fn across(&self) -> Option<Axis> {
        let axis = if self.state.ny == 1 { Axis::Y } else { Axis::X };
        self.line.then_some(axis)
    }
}

/// The dispersive part of the step, chosen at compile time: [`Hydrostatic`] (nothing) or
/// [`Boussinesq`] (the correction of the module documentation). Its storage is the grid's
/// ([`NhMut`]); the step checks it first ([`Self::check_storage`]).
pub trait Dispersion<T: Real>: Copy + Debug + PartialEq + Send + Sync {
    /// Whether `nh` is storage for this part on a grid of `size` = (nx, ny) cells under the
    /// scene's earth pressure law `earth` (a law whose K follows the flow needs it kept per
    /// cell, [`EarthSlot`]).
    fn check_storage<E: EarthPressureLaw<T>, K: EarthSlot<T>>(
        &self,
        nh: &NhMut<'_, T, K>,
        size: (usize, usize),
        earth: &E,
    ) -> Result<(), Error>;

    /// Adds the momentum rate h·D of the stage's state to `rate`, which holds the hyperbolic
    /// part's rate of that state (first stage) or, in the second stage, the first stage's whole
    /// rate plus the hyperbolic part's rate of the stage's state (the step's sum form).
    fn add_rate<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        stage: &Stage<'_, T, E, F>,
        nh: &mut NhMut<'_, T, K>,
        rate: &mut [[T; 3]],
        exec: X,
    ) -> Result<(), Error>;

    /// Solves the correction of the stage's state alone (for outputs: no rates, a_h centred)
    /// into `nh`; returns the relative residual (0 for [`Hydrostatic`]).
    fn solve<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        stage: &Stage<'_, T, E, F>,
        nh: &mut NhMut<'_, T, K>,
        exec: X,
    ) -> Result<T, Error>;

    /// The nonhydrostatic bed pressure p_nh/ρ (m²/s², eq. 32 at the bed) of cell `k`
    /// (row-major) from the latest solve in `nh`: what the bed friction adds to g h (see
    /// [`Physics::bed_pressure`]). 0 for [`Hydrostatic`].
    fn bed_pressure_nh<K: EarthSlot<T>>(&self, nh: &NhRef<'_, T, K>, k: usize) -> T;

    /// Whether the part adds nothing where the state and its neighbours are dry, so that the
    /// step may skip dry cells (its active region, [`super::step`]): true for [`Hydrostatic`]
    /// and [`Boussinesq`] (module documentation: its lines are solved on the region's spans);
    /// a part that needs every cell says false, and keeps the whole grid active.
    fn local(&self) -> bool {
        false
    }
}

/// The storage a dispersive part needs on the kernel's fixed-size grid of NX × NY cells.
pub trait FixedScratch<T: Real, const NX: usize, const NY: usize>: Dispersion<T> {
    /// `()` for [`Hydrostatic`], [`NhScratch`] for [`Boussinesq`].
    type Store: NhStore<T> + Default + Clone + PartialEq + Debug;
}

/// Hydrostatic vertical stress: no correction, no storage, no code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Hydrostatic;

impl<T: Real> Dispersion<T> for Hydrostatic {
    #[inline(always)]
    fn check_storage<E: EarthPressureLaw<T>, K: EarthSlot<T>>(
        &self,
        _nh: &NhMut<'_, T, K>,
        _size: (usize, usize),
        _earth: &E,
    ) -> Result<(), Error> {
        Ok(())
    }

    #[inline(always)]
    fn add_rate<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        _stage: &Stage<'_, T, E, F>,
        _nh: &mut NhMut<'_, T, K>,
        _rate: &mut [[T; 3]],
        _exec: X,
    ) -> Result<(), Error> {
        Ok(())
    }

    #[inline(always)]
    fn solve<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        _stage: &Stage<'_, T, E, F>,
        _nh: &mut NhMut<'_, T, K>,
        _exec: X,
    ) -> Result<T, Error> {
        Ok(T::ZERO)
    }

    #[inline(always)]
    fn bed_pressure_nh<K: EarthSlot<T>>(&self, _nh: &NhRef<'_, T, K>, _k: usize) -> T {
        T::ZERO
    }

    #[inline(always)]
    fn local(&self) -> bool {
        true
    }
}

impl<T: Real, const NX: usize, const NY: usize> FixedScratch<T, NX, NY> for Hydrostatic {
    type Store = ();
}

/// The Boussinesq-type correction of eqs. (29)-(32) with dispersion coefficient α (eq. 62) and K
/// from the scene's earth-pressure law (per cell and direction, as the hydrostatic part).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boussinesq<T> {
    alpha: T,
    h_off: T,
    froude_off: T,
    breaking: Breaking<T>,
    sweeps: u32,
}

impl<T: Real> Boussinesq<T> {
    /// α in [`limits::ALPHA`] (3: the paper's theory; 4: Denlinger & Iverson), switched off at dry
    /// margins and breaking fronts (the default [`Breaking`]) only, 4 sweeps (a cold 2-D solve at Δx = h/4 reaches a residual of 3.8e-3 with 4,
    /// 7.7e-8 with 16: the `line_sweeps_converge_in_2d` test).
    pub fn new(alpha: T) -> Result<Self, Error> {
        Ok(Boussinesq {
            alpha: limits::ALPHA.check("alpha", alpha)?,
            h_off: T::ZERO,
            froude_off: T::from_f64(limits::FROUDE.hi),
            breaking: Breaking::default(),
            sweeps: 4,
        })
    }

    /// The same, switched off (D = 0) where a cell or one of its neighbours is not deeper than
    /// `depth` (m, in [`limits::DEPTH`]; below h_dry it is h_dry) or where the cell's Froude
    /// number exceeds `froude` (in [`limits::FROUDE`]).
    pub fn with_switch_off(self, depth: T, froude: T) -> Result<Self, Error> {
        Ok(Boussinesq {
            h_off: limits::DEPTH.check("nh_off_depth", depth)?,
            froude_off: limits::FROUDE.check("nh_off_froude", froude)?,
            ..self
        })
    }

    /// The same, switched off where a front is breaking by the criterion [`Breaking::new`] of
    /// the initiation slope `slope` (–) and the bore Froude number `froude` (–).
    pub fn with_breaking(self, slope: T, froude: T) -> Result<Self, Error> {
        Ok(Boussinesq {
            breaking: Breaking::new(slope, froude)?,
            ..self
        })
    }

    /// The breaking criterion.
    pub fn breaking(&self) -> Breaking<T> {
        self.breaking
    }

    /// The same with `sweeps` line sweeps per solve, in [`limits::NH_SWEEPS`] (at most
    /// [`MAX_SWEEPS`]).
    pub fn with_sweeps(self, sweeps: u32) -> Result<Self, Error> {
        limits::NH_SWEEPS.check_count("nh_sweeps", sweeps as usize)?;
        Ok(Boussinesq { sweeps, ..self })
    }

    /// α.
    pub fn alpha(&self) -> T {
        self.alpha
    }

    /// Line sweeps per solve.
    pub fn sweeps(&self) -> u32 {
        self.sweeps
    }

    /// The sweeps a solve of `size` = (nx, ny) cells makes after its factoring:
    /// [`Self::sweeps`], or 0 where a line of cells (nx = 1 or ny = 1) decouples D_x from D_y
    /// (every cross term has a derivative across the line, 0 there): one sweep is then the
    /// exact solve, and the factoring makes it (`Boussinesq::factor`'s `solve`,
    /// `Boussinesq::single`).
    pub fn sweeps_for(&self, (nx, ny): (usize, usize)) -> u32 {
        if nx == 1 || ny == 1 { 0 } else { self.sweeps }
    }

    /// The switch-off depth (m) and Froude number of [`Self::with_switch_off`].
    pub fn switch_off(&self) -> (T, T) {
        (self.h_off, self.froude_off)
    }
}

/// Where a cell's fields keep its earth pressure coefficients (K_x, K_y) of pass 1, chosen at
/// compile time with the storage: `[T; 2]` keeps them, for a law whose K follows the flow (the
/// granular switch, eq. 41); `()` keeps none, for a law with one K everywhere
/// ([`EarthPressureLaw::uniform`]: water, a constant K), 8 bytes per cell less in f32. Both
/// give the same bits (the one K is what the law gives every cell).
pub trait EarthSlot<T>: Copy + Debug + Default + PartialEq + Send + Sync {
    /// Nothing kept.
    const ZERO: Self;
    /// Whether K is kept (else the law's one K is read).
    const KEEPS: bool;
    /// The slot holding `k` = (K_x, K_y), if it keeps them.
    fn keep(k: [T; 2]) -> Self;
    /// K along component `n` (0: x, 1: y): the kept one, or `uniform`.
    fn along(&self, n: usize, uniform: T) -> T;
}

impl<T: Real> EarthSlot<T> for [T; 2] {
    const ZERO: Self = [T::ZERO; 2];
    const KEEPS: bool = true;
    #[inline(always)]
    fn keep(k: [T; 2]) -> Self {
        k
    }
    #[inline(always)]
    fn along(&self, n: usize, _uniform: T) -> T {
        lines::pick(*self, n)
    }
}

impl<T: Real> EarthSlot<T> for () {
    const ZERO: Self = ();
    const KEEPS: bool = false;
    #[inline(always)]
    fn keep(_k: [T; 2]) -> Self {}
    #[inline(always)]
    fn along(&self, _n: usize, uniform: T) -> T {
        uniform
    }
}

/// What the correction keeps of one cell besides D, its right-hand side and its bed pressure:
/// the fields of pass 1 of the solve (`Boussinesq::field`). Public only as a unit of storage
/// (the host's grid holds a `Vec` of them); its content is the solve's.
///
/// `K` keeps the earth pressure coefficients (K_x, K_y) of a law whose K follows the flow
/// (`[T; 2]`, the default); `()` keeps none, for a law with one K (water, a constant K), which
/// the solve then reads from the law ([`EarthSlot`]): 20 bytes per cell in f32 instead of 28.
/// The switch is the sign of the kept depth, so no byte of its own rounds the fields up to a
/// whole number more.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NhField<T, K = [T; 2]> {
    /// The hydrostatic acceleration a_h (m/s²).
    ah: [T; 2],
    /// Depth h (m) where D is solved for here, −h where it is not (D = 0): a switched-on cell
    /// is deeper than h_dry > 0, so the sign is the switch, and no byte of its own pads the
    /// fields by a whole number.
    h_on: T,
    /// ∇z_b.
    gb: [T; 2],
    /// (K_x, K_y), if kept.
    k: K,
}

impl<T: Real, K: EarthSlot<T>> NhField<T, K> {
    /// Zeroed fields (switched off).
    pub const ZERO: Self = NhField {
        ah: [T::ZERO; 2],
        h_on: T::ZERO,
        gb: [T::ZERO; 2],
        k: K::ZERO,
    };

    /// Whether D is solved for in this cell (else the cell is hydrostatic, D = 0).
    #[inline(always)]
    pub(crate) fn is_on(&self) -> bool {
        self.h_on > T::ZERO
    }

    /// The cell's depth h (m).
    #[inline(always)]
    pub(crate) fn depth(&self) -> T {
        self.h_on.abs()
    }

    /// Adds the momentum rate h·D of the correction `d` (m/s²) to a cell's `rate` (nothing in a
    /// switched-off cell).
    #[inline]
    pub(crate) fn add_rate(&self, d: [T; 2], rate: &mut [T; 3]) {
        if self.is_on() {
            let h = self.h_on;
            rate[1] += h * d[0];
            rate[2] += h * d[1];
        }
    }
}

impl<T: Real, const NX: usize, const NY: usize> FixedScratch<T, NX, NY> for Boussinesq<T> {
    type Store = NhScratch<T, NX, NY>;
}

impl<T: Real> Dispersion<T> for Boussinesq<T> {
    fn check_storage<E: EarthPressureLaw<T>, K: EarthSlot<T>>(
        &self,
        nh: &NhMut<'_, T, K>,
        (nx, ny): (usize, usize),
        earth: &E,
    ) -> Result<(), Error> {
        let n = nx.saturating_mul(ny);
        if !nh.fits(nx, ny) {
            Err(Error::Storage {
                what: "nonhydrostatic scratch cells",
                needed: n,
                provided: nh.a.fields.len(),
            })
        } else if !K::KEEPS && earth.uniform().is_none() {
            Err(Error::Storage {
                what: "nonhydrostatic scratch earth pressure coefficients (a law whose K follows \
                       the flow needs them kept per cell: NhScratch's default K = [T; 2])",
                needed: n,
                provided: 0,
            })
        } else {
            Ok(())
        }
    }

    fn add_rate<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        stage: &Stage<'_, T, E, F>,
        nh: &mut NhMut<'_, T, K>,
        rate: &mut [[T; 3]],
        exec: X,
    ) -> Result<(), Error> {
        // The hyperbolic rate of this stage's state: `rate` itself in the first stage, `rate`
        // less the first stage's whole rate (kept from then) in the second; kept in the x rows'
        // storage, which no solve needs until its factoring ([`LineRow::kept`]).
        let (nx, second) = (stage.state.nx, stage.second);
        let src = &*rate;
        let spans = stage.spans;
        let keep = |first: usize, strip: Rows<'_, LineRow<T>>, _: &mut [()]| {
            let rows = strip.into_slice().chunks_mut(nx.max(1));
            for (j, row) in (first..).zip(rows) {
                let (lo, hi) = lines::row_span(spans, j, nx);
                let src = src.get(j * nx..).unwrap_or_default();
                for (h, r) in row.iter_mut().zip(src).take(hi).skip(lo) {
                    let k = h.kept();
                    *h = LineRow::keeping(if second {
                        [r[0] - k[0], r[1] - k[1], r[2] - k[2]]
                    } else {
                        *r
                    });
                }
            }
        };
        exec.run(Rows::new(nh.a.rows_x, nx), &mut [], &keep, &|(), ()| ());
        self.solve_in(stage, true, nh, exec)?;
        self.corrections((nx, spans, stage.across()), nh, Some(rate), exec);
        Ok(())
    }

    fn solve<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        stage: &Stage<'_, T, E, F>,
        nh: &mut NhMut<'_, T, K>,
        exec: X,
    ) -> Result<T, Error> {
        self.check_storage(nh, stage.state.size(), stage.phys.earth())?;
        let rel = self.solve_in(stage, false, nh, exec)?;
        self.corrections(
            (stage.state.nx, stage.spans, stage.across()),
            nh,
            None,
            exec,
        );
        Ok(rel)
    }

    #[inline]
    fn bed_pressure_nh<K: EarthSlot<T>>(&self, nh: &NhRef<'_, T, K>, k: usize) -> T {
        nh.bed_pressure_nh(k)
    }

    #[inline]
    fn local(&self) -> bool {
        true
    }
}

impl<T: Real> Boussinesq<T> {
    /// Solves L(a) = rhs (module documentation) for the stage's state into `nh`, then the
    /// nonhydrostatic bed pressure, and returns the relative residual after the sweeps; with
    /// `with_rates` a_h is the hyperbolic part's own, from the rates in `nh`'s `hyper`.
    ///
    /// The passes are `Self::field` of every cell, `Self::factor` of every line, the sweeps
    /// of `Self::sweep`, `Self::finish` of every row (the residual and the bed pressure):
    /// each over whole lines, by the executor.
    ///
    /// Fails where a line's elimination meets a zero or non-finite pivot (a bed so steep against
    /// the depth that L loses its diagonal dominance) or the state is not finite.
    fn solve_in<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        stage: &Stage<'_, T, E, F>,
        with_rates: bool,
        nh: &mut NhMut<'_, T, K>,
        exec: X,
    ) -> Result<T, Error> {
        let fail = || {
            Error::from(NoSolution::NonFinite {
                time: stage.t.to_f64(),
            })
        };
        let st = &stage.state;
        let (nx, ny) = st.size();
        let (size, spacing, phys, bcs) = ((nx, ny), st.spacing(), stage.phys, stage.bcs);
        let a = &mut nh.a;
        // The breaking criterion's steep pairs, once per solve for every cell, serially (a few
        // operations per cell: the cost in `breaking`'s documentation), into the y rows'
        // storage (row-major: no system is in it until the y factoring), where pass 1 reads
        // each cell's own.
        let h_on = self.h_off.max(phys.h_dry());
        let hd = phys.h_dry();
        let eta = |i: usize, j: usize| {
            let vel = |c: &Cell<T>| [velocity(c.hu, c.h, hd), velocity(c.hv, c.h, hd)];
            wet_cell(st, h_on, i, j).map(|(e, c)| (e, vel(c)))
        };
        self.breaking.steep_distances(size, spacing, eta, a.rows_y);
        // Every row whole (a wet grid, or the region off): no spans, no test per cell.
        let whole = stage.spans.iter().all(|s| s[0] == 0 && s[1] >= nx);
        let spans = if whole { &[] } else { stage.spans };
        // Pass 1: the fields; P_Q into the x rows' right-hand side (their other parts hold the
        // stage rates pass 1 reads, and no system until the factoring) and p_Q into the bed
        // pressure's storage, each cell's own (`LineRow::holding`).
        type Pass1<'r, T, K> = (Rows<'r, NhField<T, K>>, Rows<'r, LineRow<T>>, Rows<'r, T>);
        let steep_rows = &*a.rows_y;
        let signs = ghost_signs(bcs);
        let pass1 = |first: usize, (f, r, p): Pass1<'_, T, K>, _: &mut [()]| {
            let (f, r, p) = (f.into_slice(), r.into_slice(), p.into_slice());
            let n = nx.max(1);
            let rows = f.chunks_mut(n).zip(r.chunks_mut(n)).zip(p.chunks_mut(n));
            for (j, ((f, r), p)) in (first..).zip(rows) {
                let steep = steep_rows.get(j * n..).unwrap_or_default();
                let (lo, hi) = lines::row_span(spans, j, nx);
                let mut near = Near::at(st, (lo, j), hd);
                for (i, ((f, r), p)) in f.iter_mut().zip(r.iter_mut()).zip(p).enumerate() {
                    let ([pq, pnh], field) = if lo <= i && i < hi {
                        let rate = with_rates.then(|| r.kept());
                        let d = steep.get(i).map_or([T::ZERO; 2], SteepSlot::steep);
                        let (field, pq) = self.field(st, (rate, d), phys, signs, (i, j, &near));
                        near.roll(i + 1, hd);
                        (pq, field)
                    } else {
                        ([T::ZERO; 2], NhField::<T, K>::ZERO)
                    };
                    *f = field;
                    *r = r.holding(pq);
                    *p = pnh;
                }
            }
        };
        exec.run(
            (
                Rows::new(a.fields, nx),
                Rows::new(a.rows_x, nx),
                Rows::new(a.pnh, nx),
            ),
            &mut [],
            &pass1,
            &|(), ()| (),
        );
        let fields = (&*a.fields, phys.earth().uniform().unwrap_or_default());
        let most = |x: Option<T>, y: Option<T>| Some(x?.max(y?));
        type Factored<'r, T> = (Rows<'r, LineRow<T>>, Rows<'r, T>);
        // On a grid one cell wide (nx = 1 or ny = 1) the lines along it are solved as they are
        // factored and the lines across it are single cells (`Boussinesq::factor`'s `solve`,
        // `Boussinesq::single`; on a line, not solved: `Self::unsolved`): no sweeps follow.
        let solve = nx == 1 || ny == 1;
        let factor =
            |sys: &NhSystem<'_, T, K>, axis: Axis, first: usize, (r, d): Factored<'_, T>| {
                let len = sys.len(axis).max(1);
                let (r, d) = (r.into_slice(), d.into_slice());
                let mut m = T::ZERO;
                for (l, (r, d)) in r.chunks_mut(len).zip(d.chunks_mut(len)).enumerate() {
                    m = m.max(self.factor(sys, (axis, first + l, solve), r, d)?);
                }
                Some(m)
            };
        // The y lines first: they read P_Q from the x rows, which the x lines' factoring then
        // overwrites (each its own line's, as it goes).
        let quad = (&*a.rows_x, &*a.pnh);
        let sys = self.system(fields, spans, quad, [&[], &[]], size, spacing, bcs);
        let single = |sys: &NhSystem<'_, T, K>, axis, first, (r, d): Factored<'_, T>| {
            self.single(sys, (axis, first), r.into_slice(), d.into_slice())
        };
        // Every line along `axis` factored into `rows`, or solved where it is one cell long;
        // on a line (`Stage::line`) nothing varies across it, and the correction's component
        // across is 0: a = a_h there, not solved (`Self::unsolved`).
        let across = stage.across();
        let lines = |sys: &NhSystem<'_, T, K>, axis, (rows, d): (&mut [LineRow<T>], &mut [T])| {
            let len = sys.len(axis);
            if across == Some(axis) {
                return Self::unsolved(axis, fields.0, d);
            }
            exec.run(
                (Rows::new(rows, len), Rows::new(d, len)),
                &mut [],
                &|first, rd, _: &mut [()]| match len == 1 {
                    true => single(sys, axis, first, rd),
                    false => factor(sys, axis, first, rd),
                },
                &most,
            )
        };
        let my = lines(&sys, Axis::Y, (a.rows_y, a.ay));
        let sys = self.system(
            fields,
            spans,
            (&[], &*a.pnh),
            [&[], &[]],
            size,
            spacing,
            bcs,
        );
        let mx = lines(&sys, Axis::X, (a.rows_x, a.ax));
        let rhs_max = mx.ok_or_else(fail)?.max(my.ok_or_else(fail)?);
        let sweeps = self.sweeps_for(size);
        // One sweep of every line along an axis, the strip's lines by the executor.
        type Swept<'r, T> = (Rows<'r, T>, Rows<'r, LineRow<T>>);
        let sweep = |sys: &NhSystem<'_, T, K>,
                     (axis, keep): (Axis, bool),
                     first,
                     (d, r): Swept<'_, T>,
                     buf: &mut [[T; 3]]| {
            let len = sys.len(axis).max(1);
            let (d, r) = (d.into_slice(), r.into_slice());
            for (l, (d, r)) in d.chunks_mut(len).zip(r.chunks_mut(len)).enumerate() {
                self.sweep(sys, (axis, first + l), buf, (d, r), keep)?;
            }
            Some(())
        };
        let both = |x: Option<()>, y: Option<()>| x.and(y);
        for s in 1..=sweeps {
            let sys = self.system(fields, spans, (&[], &[]), [&[], a.ay], size, spacing, bcs);
            let last = s == sweeps;
            let x_lines = (Rows::new(a.ax, nx), Rows::new(a.rows_x, nx));
            let x_pass =
                |first, dr, buf: &mut [[T; 3]]| sweep(&sys, (Axis::X, last), first, dr, buf);
            exec.run(x_lines, a.line_x, &x_pass, &both)
                .ok_or_else(fail)?;
            let sys = self.system(fields, spans, (&[], &[]), [a.ax, &[]], size, spacing, bcs);
            let y_lines = (Rows::new(a.ay, ny), Rows::new(a.rows_y, ny));
            let y_pass =
                |first, dr, buf: &mut [[T; 3]]| sweep(&sys, (Axis::Y, false), first, dr, buf);
            exec.run(y_lines, a.line_y, &y_pass, &both)
                .ok_or_else(fail)?;
        }
        let sys = self.system(fields, spans, (&[], &[]), [a.ax, a.ay], size, spacing, bcs);
        let finish =
            |first: usize, (p, r): (Rows<'_, T>, Rows<'_, LineRow<T>>), buf: &mut [[T; 3]]| {
                let (p, r) = (p.into_slice(), r.into_slice());
                let mut m = T::ZERO;
                for (l, (p, r)) in p.chunks_mut(nx.max(1)).zip(r.chunks(nx.max(1))).enumerate() {
                    m = m.max(self.finish(&sys, (first + l, solve), buf, (p, r))?);
                }
                Some(m)
            };
        let res = exec
            .run(
                (Rows::new(a.pnh, nx), Rows::new(a.rows_x, nx)),
                a.line_x,
                &finish,
                &most,
            )
            .ok_or_else(fail)?;
        let rel = relative_residual(res, rhs_max).ok_or_else(fail)?;
        if let [last, worst] = a.residual {
            *last = rel;
            *worst = (*worst).max(rel);
        }
        Ok(rel)
    }

    /// The component along `axis` of a on a line across it (`Stage::line`: a grid one cell
    /// wide along `axis` between walls, stepped as a line along the other axis): a = a_h, so
    /// that D = 0, into `a` (one entry per cell, in the order of the fields: a line's cells
    /// are one row or one column, which both orders walk alike). Nothing varies across the
    /// line, and the dispersive terms of that component are all derivatives across it or
    /// products with ∂z_b across, 0: the equations' own component is a = a_h, a transverse
    /// velocity carried along the line as it is in the hyperbolic part, and unchanged by Δ
    /// across (the one-cell system of [`Self::single`] between two wall ghosts is not: its
    /// diagonal holds the wall ghosts' K h³/(α Δn²)). Returns 0, the largest right-hand side
    /// of a system not made; `None` on a non-finite a_h (as the factoring's).
    fn unsolved<K: EarthSlot<T>>(axis: Axis, fields: &[NhField<T, K>], a: &mut [T]) -> Option<T> {
        let n = lines::comp(axis);
        for (a, f) in a.iter_mut().zip(fields) {
            *a = lines::pick(f.ah, n);
            if !a.is_finite() {
                return None;
            }
        }
        Some(T::ZERO)
    }

    /// After a solve: the solved acceleration a into the correction D = a − a_h (pass 5, in the
    /// spans: outside them D is 0 already) and,
    /// given the step's `rate`, its momentum rate h·D added to it and the whole rate kept in
    /// the x rows' storage ([`LineRow::kept`]). On a line along x (`across` y,
    /// [`Stage::across`]) a_y is a_h,y (`Self::unsolved`), and D_y is 0 without a pass.
    fn corrections<X: Executor, K: EarthSlot<T>>(
        &self,
        (nx, spans, across): (usize, &[[usize; 2]], Option<Axis>),
        nh: &mut NhMut<'_, T, K>,
        rate: Option<&mut [[T; 3]]>,
        exec: X,
    ) {
        let a = &mut nh.a;
        let ny = a.ay.len().checked_div(nx).unwrap_or(0);
        let fields = &*a.fields;
        let field = |i: usize, j: usize| fields.get(j * nx + i).copied().unwrap_or_default();
        let cols = |first: usize, d: Rows<'_, T>, _: &mut [()]| {
            for (l, col) in d.into_slice().chunks_mut(ny.max(1)).enumerate() {
                let i = first + l;
                for (j, y) in col.iter_mut().enumerate() {
                    if lines::in_span(spans, i, j) {
                        Self::to_correction(&field(i, j), Axis::Y, y);
                    }
                }
            }
        };
        match across {
            // a_y − a_h,y = 0 in every cell (0 outside the spans already).
            Some(Axis::Y) => a.ay.fill(T::ZERO),
            _ => exec.run(Rows::new(a.ay, ny), &mut [], &cols, &|(), ()| ()),
        }
        let ay = &*a.ay;
        let dy = |i: usize, j: usize| ay.get(i * ny + j).copied().unwrap_or_default();
        match rate {
            Some(rate) => {
                let rows = |first: usize,
                            (d, h, r): (Rows<'_, T>, Rows<'_, LineRow<T>>, Rows<'_, [T; 3]>),
                            _: &mut [()]| {
                    let (d, h, r) = (d.into_slice(), h.into_slice(), r.into_slice());
                    let n = nx.max(1);
                    let lines = d.chunks_mut(n).zip(h.chunks_mut(n)).zip(r.chunks_mut(n));
                    for (j, ((d, h), r)) in (first..).zip(lines) {
                        let (lo, hi) = lines::row_span(spans, j, nx);
                        let cells = d.iter_mut().zip(h).zip(r).enumerate();
                        for (i, ((x, h), r)) in cells.take(hi).skip(lo) {
                            let f = field(i, j);
                            Self::to_correction(&f, Axis::X, x);
                            f.add_rate([*x, dy(i, j)], r);
                            *h = LineRow::keeping(*r);
                        }
                    }
                };
                exec.run(
                    (
                        Rows::new(a.ax, nx),
                        Rows::new(a.rows_x, nx),
                        Rows::new(rate, nx),
                    ),
                    &mut [],
                    &rows,
                    &|(), ()| (),
                );
            }
            None => {
                let rows = |first: usize, d: Rows<'_, T>, _: &mut [()]| {
                    for (j, d) in (first..).zip(d.into_slice().chunks_mut(nx.max(1))) {
                        let (lo, hi) = lines::row_span(spans, j, nx);
                        for (i, x) in d.iter_mut().enumerate().take(hi).skip(lo) {
                            Self::to_correction(&field(i, j), Axis::X, x);
                        }
                    }
                };
                exec.run(Rows::new(a.ax, nx), &mut [], &rows, &|(), ()| ());
            }
        }
    }

    /// Pass 1 at cell (i, j): depth, bed gradient, K, a_h and the switch, and (P_Q, p_Q), the
    /// parts of P and p_nh quadratic in u, which the factoring and the bed pressure read once
    /// each (kept in the x rows' and the bed pressure's storage until then, `Self::solve_in`).
    ///
    /// `rate` is the hyperbolic part's rates (∂h/∂t, ∂(hu)/∂t, ∂(hv)/∂t) of the cell
    /// ([`LineRow::kept`]), if kept. Given, the hydrostatic acceleration a_h of the right-hand
    /// side is the hyperbolic part's own, (∂(hu)/∂t − u ∂h/∂t)/h + (u·∇)u; not, the centred
    /// −g (K ∇h + ∇z_b). `steep` is the cell's distances to the nearest steep pair of the
    /// breaking criterion ([`Breaking::steep_distances`] of the state). Inlined into pass 1,
    /// its one caller: out of line, its fields come back through memory.
    #[inline(always)]
    fn field<E: EarthPressureLaw<T>, F: FrictionLaw<T>, K: EarthSlot<T>>(
        &self,
        s: &StateRef<'_, T>,
        (rate, steep): (Option<[T; 3]>, [T; 2]),
        phys: &Physics<T, E, F>,
        signs: [T; 4],
        (i, j, near): (usize, usize, &Near<'_, T>),
    ) -> (NhField<T, K>, [T; 2]) {
        let [sw, se, ss, sn] = signs;
        let (nx, ny) = s.size();
        let (dx, dy) = s.spacing();
        let hd = phys.h_dry();
        let g = phys.g();
        let h_on = self.h_off.max(hd);
        let two = T::from_u32(2);
        let vel = |c: Cell<T>| Near::velocities(&c, hd);
        let [cw, c, ce] = near.cells;
        let [(uw, vw), (u, v), (ue, ve)] = near.vel;
        let (cs, cn) = (near.across(0, i), near.across(2, i));
        // Neighbour velocities with the walls' ghosts (normal component reversed).
        let (uw, vw) = if i == 0 { (sw * u, v) } else { (uw, vw) };
        let (ue, ve) = if i + 1 == nx { (se * u, v) } else { (ue, ve) };
        let (us, vs) = if j == 0 { (u, ss * v) } else { vel(cs) };
        let (un, vn) = if j + 1 == ny { (u, sn * v) } else { vel(cn) };
        let (ux, vx) = ((ue - uw) / (two * dx), (ve - vw) / (two * dx));
        let (uy, vy) = ((un - us) / (two * dy), (vn - vs) / (two * dy));
        let [[bsw, bs, bse], [bw, b, be], [bnw, bn, bne]] = near.bed;
        let gb = [(be - bw) / (two * dx), (bn - bs) / (two * dy)];
        let bxx = (be - two * b + bw) / (dx * dx);
        let byy = (bn - two * b + bs) / (dy * dy);
        let bxy = (bne - bse - bnw + bsw) / (T::from_u32(4) * dx * dy);
        let h = c.h;
        let (hw, he, hs, hn) = (cw.h, ce.h, cs.h, cn.h);
        let earth = phys.earth();
        let speed2 = u * u + v * v;
        let k = [earth.k(ue - uw, speed2), earth.k(vn - vs, speed2)];
        let div = ux + vy;
        let q1 = div * div + ux * ux + two * uy * vx + vy * vy;
        let q2 = u * u * bxx + two * u * v * bxy + v * v * byy;
        let h2 = h * h;
        let pq = [
            h2 * h * q1 / self.alpha + h2 * q2 / two,
            h2 * q1 / two + h * q2,
        ];
        let deep = [h, hw, he, hs, hn].iter().all(|&x| x > h_on);
        let froude_ok = deep && speed2 <= self.froude_off * self.froude_off * g * h;
        let b = OPEN_EDGE_BUFFER;
        let near_open = (sw > T::ZERO && i < b)
            || (se > T::ZERO && i + b >= nx)
            || (ss > T::ZERO && j < b)
            || (sn > T::ZERO && j + b >= ny);
        // The breaking criterion along x and y (`breaking`), over wet cells deeper than h_on;
        // a cell without distances (none kept) is scanned.
        let wet = |p: usize, q: usize, x: bool| {
            let (eta, c) = wet_cell(s, h_on, p, q)?;
            let u = if x { c.hu } else { c.hv };
            Some((eta, c.h, velocity(u, c.h, hd)))
        };
        let [steep_x, steep_y] = steep;
        let brk = &self.breaking;
        let breaking = froude_ok
            && !near_open
            && (brk.breaks((i, nx), h, dx, steep_x, |p| wet(p, j, true))
                || brk.breaks((j, ny), h, dy, steep_y, |q| wet(i, q, false)));
        let on = deep && froude_ok && !near_open && !breaking;
        // The hyperbolic part's own acceleration where the correction is on (module
        // documentation); the centred form elsewhere, at dry margins above all, where the rates
        // over a thin depth are not an acceleration of the flow.
        let ah = match rate {
            Some(r) if on && speed2 <= T::from_u32(RATES_FROUDE_MAX.pow(2)) * g * h => [
                (r[1] - u * r[0]) / h + u * ux + v * uy,
                (r[2] - v * r[0]) / h + u * vx + v * vy,
            ],
            _ => [
                -g * (k[0] * (he - hw) / (two * dx) + gb[0]),
                -g * (k[1] * (hn - hs) / (two * dy) + gb[1]),
            ],
        };
        let f = NhField {
            ah,
            h_on: if on { h } else { -h },
            gb,
            k: K::keep(k),
        };
        (f, pq)
    }
}

/// What pass 1 reads around cell (i, j) of row j: the cells of the row at i − 1, i, i + 1 and
/// their velocities, and the bed of rows j − 1, j, j + 1 at i − 1, i, i + 1 (each clamped at the
/// grid's edges; 0 beyond the storage). Rolled along the row ([`Self::roll`]): each cell's
/// velocity is made once and each value read once per row, where reading the nine through
/// bounds tests and defaults at each cell took pass 1 a tenth more instructions (the M4F
/// granular scene, whose grid is no line, 4,490 against 4,448 per cell update, the firmware
/// table of `scripts/measure-firmware` before and after).
struct Near<'s, T> {
    /// Rows j − 1, j and j + 1 of the cells and the bed (clamped; empty beyond the storage).
    rows: [(&'s [Cell<T>], &'s [T]); 3],
    /// The row's last column, nx − 1.
    last: usize,
    cells: [Cell<T>; 3],
    vel: [(T, T); 3],
    /// `bed[r][k]`: row j − 1 + r, column i − 1 + k.
    bed: [[T; 3]; 3],
}

impl<'s, T: Real> Near<'s, T> {
    /// The neighbourhood of cell (i, j) of the state `s`; `hd` the dry threshold of the
    /// velocities (m).
    #[inline(always)]
    fn at(s: &StateRef<'s, T>, (i, j): (usize, usize), hd: T) -> Self {
        let (nx, ny) = s.size();
        let row = |j: usize| -> (&'s [Cell<T>], &'s [T]) {
            match (j < ny).then(|| j * nx) {
                Some(k) => {
                    let cells = s.cells.get(k..).unwrap_or_default();
                    let zb = s.zb.get(k..).unwrap_or_default();
                    (cells.get(..nx).unwrap_or(cells), zb.get(..nx).unwrap_or(zb))
                }
                None => (&[], &[]),
            }
        };
        let rows = [
            row(j.saturating_sub(1)),
            row(j),
            row((j + 1).min(ny.saturating_sub(1))),
        ];
        let last = nx.saturating_sub(1);
        let (im, ip) = (i.saturating_sub(1).min(last), (i + 1).min(last));
        let [(_, below), (row, own), (_, above)] = rows;
        let cell = |k: usize| row.get(k).copied().unwrap_or_default();
        let cells = [cell(im), cell(i), cell(ip)];
        let bed = |zb: &[T]| [im, i, ip].map(|k| zb.get(k).copied().unwrap_or_default());
        let bed = [bed(below), bed(own), bed(above)];
        Near {
            rows,
            last,
            vel: cells.map(|c| Self::velocities(&c, hd)),
            cells,
            bed,
        }
    }

    /// The velocities (u, v) (m/s) of cell `c`.
    #[inline(always)]
    fn velocities(c: &Cell<T>, hd: T) -> (T, T) {
        (velocity(c.hu, c.h, hd), velocity(c.hv, c.h, hd))
    }

    /// The neighbourhood of the next cell, `i` (the one east of this one's centre).
    #[inline(always)]
    fn roll(&mut self, i: usize, hd: T) {
        let ip = (i + 1).min(self.last);
        let [_, c, e] = self.cells;
        let new = self.rows[1].0.get(ip).copied().unwrap_or_default();
        self.cells = [c, e, new];
        let [_, vc, ve] = self.vel;
        self.vel = [vc, ve, Self::velocities(&new, hd)];
        for (b, (_, zb)) in self.bed.iter_mut().zip(&self.rows) {
            *b = [b[1], b[2], zb.get(ip).copied().unwrap_or_default()];
        }
    }

    /// Cell i of row j − 1 (`r` = 0) or j + 1 (`r` = 2), clamped.
    #[inline(always)]
    fn across(&self, r: usize, i: usize) -> Cell<T> {
        self.rows
            .get(r)
            .and_then(|row| row.0.get(i))
            .copied()
            .unwrap_or_default()
    }
}

/// The surface η = h + z_b (m) of cell (i, j) of the state where it is wet, deeper than `h_on`
/// (m); `None` where it is not, or beyond the grid: what the breaking criterion reads
/// ([`breaking`]), in its distance field and in its scan alike, with the cell it is of
/// (fetched once: the scan reads its depth and velocity too).
#[inline(always)]
fn wet_cell<'s, T: Real>(
    s: &StateRef<'s, T>,
    h_on: T,
    i: usize,
    j: usize,
) -> Option<(T, &'s Cell<T>)> {
    // j beyond the grid is beyond the cells too (they are nx · ny), which `get` tests.
    let k = (i < s.nx).then_some(j.wrapping_mul(s.nx).wrapping_add(i))?;
    let c = s.cells.get(k)?;
    (c.h > h_on).then(|| (c.h + s.zb.get(k).copied().unwrap_or_default(), c))
}

#[cfg(test)]
mod tests;
