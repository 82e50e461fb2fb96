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
//! switched-off cells, and D = a − a_h after it ([`Boussinesq::to_correction`]). Solving for a
//! rather than D spares the discrete L(a_h) and holds whatever the discretisation of a_h; the
//! iterates are those of a solve for D from the same start (a = a_h + the previous D).
//!
//! * a_h is the hyperbolic part's own acceleration: from the finite-volume rates R of the same
//!   stage, a_h = (R_hu − u R_h)/h + (u·∇)u (centred ∇u), the Lagrangian acceleration the
//!   hydrostatic step alone would give ([`FlatState::rate`]). For short waves (k h ≫ 1) the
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
//! * The solve: line sweeps. A line's equations for its own component a_n are tridiagonal and
//!   depend on the fields only, so each line is factored once per solve ([`Boussinesq::factor`]:
//!   the right-hand side and the Thomas elimination, kept as [`LineRow`]s). An x-sweep then
//!   solves every row for a_x with a_y lagged, a y-sweep every column for a_y with the new a_x
//!   ([`Boussinesq::sweep`]: the terms of the transverse component, one forward and one back
//!   substitution); a fixed number of sweeps ([`Boussinesq::with_sweeps`], at most
//!   [`MAX_SWEEPS`]), warm-started from the previous solve. On a single row or column (NX = 1
//!   or NY = 1) every cross term has a derivative across the line, 0 there, the two components
//!   decouple and one sweep is the exact solve ([`Boussinesq::sweeps_for`]).
//! * The residual after the sweeps, max |L(a) − rhs| / max |rhs| over the switched-on cells (the
//!   system's error relative to its forcing h a_h + S_Q), is kept in [`NhScratch`]. The last
//!   y-sweep solves the y rows exactly, and the last x-sweep the x rows with the a_y it saw, so
//!   L(a) − rhs is the change of the a_y terms of the x rows since then: [`Boussinesq::finish`]
//!   computes those terms once more, no second application of L (the test
//!   `the_solved_acceleration_satisfies_the_model_equations` checks the solved a against the
//!   equations written out independently).
//! * Storage: a_x (then D_x) and the x rows are row-major, a_y (D_y) and the y rows
//!   column-major, so that each line's own data are contiguous (see [`NhSystem`]).
//!
//! # Bed pressure and friction
//!
//! After the solve, p_nh = p_Q − (h²/2) ∇·a + h a·∇z_b with a = a_h + D (eq. 32 at the bed,
//! [`Boussinesq::finish`]) is kept per cell; the bed friction of a dispersive step
//! presses with p_b = g h + p_nh, clamped at 0 ([`Physics::bed_pressure`]).
//!
//! # Kernel and host
//!
//! The solve's passes work on flat row-major slices ([`FlatState`], [`NhSystem`]): the kernel
//! hands them its arrays with `as_flattened()`, the host (`talus_host::fv::nh`) its `Vec`s, and
//! runs the rows and columns in parallel, bit-identical in f64.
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

use super::boundary::{Bc, Boundaries, Edge};
use super::cell::{Axis, Cell, velocity};
use super::physics::{EarthPressureLaw, FrictionLaw, Physics};
use crate::{Error, NoSolution, Real, limits};

/// The largest number of line sweeps of one solve.
pub const MAX_SWEEPS: u32 = 64;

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

/// The dispersive part of the step, chosen at compile time: [`Hydrostatic`] (nothing) or
/// [`Boussinesq`] (the correction of the module documentation).
pub trait Dispersion<T: Real, const NX: usize, const NY: usize> {
    /// The storage the correction needs, made by the caller: `()` for [`Hydrostatic`].
    type Scratch;

    /// Adds the momentum rate h·D of the state `cells` over the bed `zb` to `rate`, which holds
    /// the hyperbolic part's rate of that state (first stage) or, in the `second` stage of the
    /// step, the first stage's whole rate plus the hyperbolic part's rate of the stage's state
    /// (the step's sum form, [`super::ops::sum`]).
    #[allow(clippy::too_many_arguments)] // the step's context
    fn add_rate<E: EarthPressureLaw<T>, F: FrictionLaw<T>>(
        &self,
        cells: &[[Cell<T>; NX]; NY],
        zb: &[[T; NX]; NY],
        spacing: (T, T),
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        second: bool,
        scratch: &mut Self::Scratch,
        rate: &mut [[[T; 3]; NX]; NY],
    ) -> Result<(), Error>;

    /// The nonhydrostatic bed pressure p_nh/ρ (m²/s², eq. 32 at the bed) of cell (i, j) from the
    /// latest [`Self::add_rate`]: what the bed friction adds to g h (see
    /// [`Physics::bed_pressure`]). 0 for [`Hydrostatic`].
    fn bed_pressure_nh(&self, scratch: &Self::Scratch, i: usize, j: usize) -> T;
}

/// Hydrostatic vertical stress: no correction, no storage, no code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Hydrostatic;

impl<T: Real, const NX: usize, const NY: usize> Dispersion<T, NX, NY> for Hydrostatic {
    type Scratch = ();

    #[inline(always)]
    fn add_rate<E: EarthPressureLaw<T>, F: FrictionLaw<T>>(
        &self,
        _cells: &[[Cell<T>; NX]; NY],
        _zb: &[[T; NX]; NY],
        _spacing: (T, T),
        _phys: &Physics<T, E, F>,
        _bcs: &Boundaries<T>,
        _t: T,
        _second: bool,
        _scratch: &mut (),
        _rate: &mut [[[T; 3]; NX]; NY],
    ) -> Result<(), Error> {
        Ok(())
    }

    #[inline(always)]
    fn bed_pressure_nh(&self, _scratch: &(), _i: usize, _j: usize) -> T {
        T::ZERO
    }
}

/// The Boussinesq-type correction of eqs. (29)-(32) with dispersion coefficient α (eq. 62) and K
/// from the scene's earth-pressure law (per cell and direction, as the hydrostatic part).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boussinesq<T> {
    alpha: T,
    h_off: T,
    froude_off: T,
    sweeps: u32,
}

impl<T: Real> Boussinesq<T> {
    /// α in [`limits::ALPHA`] (3: the paper's theory; 4: Denlinger & Iverson), switched off at dry
    /// margins only, 4 sweeps (a cold 2-D solve at Δx = h/4 reaches a residual of 3.8e-3 with 4,
    /// 7.7e-8 with 16: the `line_sweeps_converge_in_2d` test).
    pub fn new(alpha: T) -> Result<Self, Error> {
        Ok(Boussinesq {
            alpha: limits::ALPHA.check("alpha", alpha)?,
            h_off: T::ZERO,
            froude_off: T::from_f64(limits::FROUDE.hi),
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

    /// The same with `sweeps` line sweeps per solve, 1 ≤ sweeps ≤ [`MAX_SWEEPS`].
    pub fn with_sweeps(self, sweeps: u32) -> Result<Self, Error> {
        if sweeps == 0 || sweeps > MAX_SWEEPS {
            return Err(Error::invalid(
                "nh_sweeps",
                sweeps as f64,
                "1 <= nh_sweeps <= 64",
            ));
        }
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

    /// The sweeps a solve of `size` = (nx, ny) cells makes: [`Self::sweeps`], or 1 where a
    /// line of cells (nx = 1 or ny = 1) decouples D_x from D_y (every cross term has a
    /// derivative across the line, 0 there) and one sweep is the exact solve.
    pub fn sweeps_for(&self, (nx, ny): (usize, usize)) -> u32 {
        if nx == 1 || ny == 1 { 1 } else { self.sweeps }
    }

    /// The switch-off depth (m) and Froude number of [`Self::with_switch_off`].
    pub fn switch_off(&self) -> (T, T) {
        (self.h_off, self.froude_off)
    }
}

/// What the correction keeps of one cell besides D, its right-hand side and its bed pressure:
/// the fields of pass 1 of the solve ([`Boussinesq::field`]). Public so that the host can hold
/// them in its own storage; the fields themselves are the kernel's business.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NhField<T> {
    /// The hydrostatic acceleration a_h (m/s²).
    ah: [T; 2],
    /// Depth (m).
    h: T,
    /// ∇z_b.
    gb: [T; 2],
    /// (K_x, K_y).
    k: [T; 2],
    /// (P_Q, p_Q): the parts of P and p_nh quadratic in u.
    pq: [T; 2],
    /// Whether D is solved for here (else D = 0).
    on: bool,
}

impl<T: Real> NhField<T> {
    /// Whether D is solved for in this cell (else the cell is hydrostatic, D = 0).
    pub fn is_on(&self) -> bool {
        self.on
    }

    /// Adds the momentum rate h·D of the correction `d` (m/s²) to a cell's `rate` (nothing in a
    /// switched-off cell).
    #[inline]
    pub fn add_rate(&self, d: [T; 2], rate: &mut [T; 3]) {
        if self.on {
            rate[1] += self.h * d[0];
            rate[2] += self.h * d[1];
        }
    }
}

/// A state on flat row-major storage, cell (i, j) at `j * nx + i`: what the kernel's arrays give
/// with `as_flattened()` and what the host stores.
#[derive(Debug, Clone, Copy)]
pub struct FlatState<'a, T> {
    /// The state.
    pub cells: &'a [Cell<T>],
    /// The bed (m).
    pub zb: &'a [T],
    /// Cells along x and y.
    pub size: (usize, usize),
    /// Cell size (dx, dy) (m).
    pub spacing: (T, T),
    /// The hyperbolic part's rates (∂h/∂t, ∂(hu)/∂t, ∂(hv)/∂t) of the state, per cell, or empty.
    /// Given, the hydrostatic acceleration a_h of the right-hand side is the hyperbolic part's
    /// own, (∂(hu)/∂t − u ∂h/∂t)/h + (u·∇)u; empty, the centred −g (K ∇h + ∇z_b).
    pub rate: &'a [[T; 3]],
}

/// The linear system L(a) = rhs on flat storage, as one pass of the solve reads it. The fields
/// of pass 1 are row-major (cell (i, j) at j nx + i); each axis' own arrays, its factored rows
/// ([`LineRow`]) and its component of a, are line-major: x row-major, y column-major (cell
/// (i, j) at i ny + j), so that a line's own data are contiguous. Made by
/// [`Boussinesq::system`]; an array a pass does not read may be left empty (`&[]`, read as 0).
#[derive(Debug, Clone, Copy)]
pub struct NhSystem<'a, T> {
    fields: &'a [NhField<T>],
    rows: [&'a [LineRow<T>]; 2],
    d: [&'a [T]; 2],
    nx: usize,
    ny: usize,
    /// Ghost signs (west, east, south, north).
    sign: [T; 4],
    /// 1/α, 1/(2Δx), 1/(2Δy): the sweeps multiply where the formulas divide.
    inv_alpha: T,
    inv_2d: [T; 2],
}

/// One cell's row of its line's system for a_n (n the line's direction), made once per solve
/// ([`Boussinesq::factor`]) so that a sweep reads the rows and the transverse component only:
/// the tridiagonal part, factored (the sub-diagonal, Thomas' c′ and the pivot's inverse), the
/// right-hand side h a_h + S_Q of the cell's n-component (a_h,n where switched off), and the
/// coefficients of the terms in the transverse component a_t (0 where switched off):
///
/// ```text
/// rest = q (−(2/α) (h³_e ∂_t a_t,e − h³_w ∂_t a_t,w) + s_e a_t,e − s_w a_t,w) + dc ∂_t a_t + fc a_t
/// ```
///
/// with q = K/(4Δn), dc = −(h²/2) ∂_n z_b, fc = h ∂_n z_b ∂_t z_b, and each cell's
/// own h³ and s = h² ∂_t z_b, which its neighbours' rows read. Public so that the host can hold
/// it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LineRow<T> {
    lower: T,
    cp: T,
    inv: T,
    rhs: T,
    h3: T,
    s: T,
    q: T,
    dc: T,
    fc: T,
}

/// A cell and its two neighbours along a line (the cell itself beyond an edge), with the ghost
/// sign of the vector's normal component where a neighbour is a ghost.
struct Stencil<'a, T> {
    c: &'a NhField<T>,
    w: &'a NhField<T>,
    e: &'a NhField<T>,
    gw: Option<T>,
    ge: Option<T>,
}

/// The sign the normal component of a vector takes in the ghost beyond `edge`: −1 at a wall.
#[inline]
fn ghost_sign<T: Real>(bcs: &Boundaries<T>, edge: Edge) -> T {
    match bcs.on(edge) {
        Bc::Wall => -T::ONE,
        _ => T::ONE,
    }
}

/// The four ghost signs (west, east, south, north).
fn ghost_signs<T: Real>(bcs: &Boundaries<T>) -> [T; 4] {
    [
        ghost_sign(bcs, Edge::West),
        ghost_sign(bcs, Edge::East),
        ghost_sign(bcs, Edge::South),
        ghost_sign(bcs, Edge::North),
    ]
}

impl<'a, T: Real> NhSystem<'a, T> {
    /// Cells along `axis`.
    #[inline]
    fn len(&self, axis: Axis) -> usize {
        match axis {
            Axis::X => self.nx,
            Axis::Y => self.ny,
        }
    }

    /// The ghost signs of the normal component beyond the lower and the upper edge of `axis`.
    #[inline]
    fn ghosts(&self, axis: Axis) -> [T; 2] {
        let [west, east, south, north] = self.sign;
        match axis {
            Axis::X => [west, east],
            Axis::Y => [south, north],
        }
    }
    /// The tridiagonal part (lower, diag, upper) of L's component along `axis` (n): the terms in
    /// the normal component F_n, the boundary ghosts folded into `diag`.
    fn tri(&self, axis: Axis, s: &Stencil<'_, T>) -> (T, T, T) {
        let n = comp(axis);
        let inv_2dn = pick(self.inv_2d, n);
        let half = T::from_f64(0.5);
        let (c, w, e) = (s.c, s.w, s.e);
        let k = pick(c.k, n);
        let cube = |x: &NhField<T>| x.h * x.h * x.h;
        let (h3c, h3w, h3e) = (cube(c), cube(w), cube(e));
        // K/(α Δn²), 1/Δn² = 4 (1/(2Δn))².
        let kd = k * self.inv_alpha * (T::from_u32(4) * inv_2dn * inv_2dn);
        let (f3w, f3e) = ((h3c + h3w) * half, (h3c + h3e) * half);
        let gn = pick(c.gb, n);
        // h D_n and h ∂_n z_b (∇z_b·D) (its D_n part).
        let mut diag = c.h + c.h * gn * gn;
        // −(K/α) ∂_n(h³ ∂_n D_n), compact; and −(h²/2) ∂_n z_b ∂_n D_n, centred: both act on the
        // vector's normal component, whose wall ghost is reversed.
        diag += kd * (f3w + f3e);
        let half_h2g = c.h * c.h * gn * half * inv_2dn;
        let lo_v = -kd * f3w + half_h2g;
        let up_v = -kd * f3e - half_h2g;
        // (K/2) ∂_n(h² ∂_n z_b D_n), centred: a scalar product, mirrored at a ghost.
        let q = k * half * inv_2dn;
        let lo_s = -q * (w.h * w.h) * pick(w.gb, n);
        let up_s = q * (e.h * e.h) * pick(e.gb, n);
        let (mut lower, mut upper) = (lo_s, up_s);
        match s.gw {
            Some(g) => {
                diag += lo_s + g * lo_v;
                lower = T::ZERO;
            }
            None => lower += lo_v,
        }
        match s.ge {
            Some(g) => {
                diag += up_s + g * up_v;
                upper = T::ZERO;
            }
            None => upper += up_v,
        }
        (lower, diag, upper)
    }
}

/// One line of the system as the line passes walk it: row `l` (x) or column `l` (y), its cells
/// by position p, its neighbour lines, and the ghost signs at its ends and beyond its
/// neighbours.
struct LineView<'s, 'a, T> {
    sys: &'s NhSystem<'a, T>,
    axis: Axis,
    l: usize,
    len: usize,
    /// Lines across (the other axis' length).
    across: usize,
    /// Ghost signs of the line's normal component at its two ends.
    end: [T; 2],
    /// Ghost signs of the transverse component beyond the lines below and above.
    side: [T; 2],
    /// −2/α.
    minus_2_alpha: T,
}

impl<'s, 'a, T: Real> LineView<'s, 'a, T> {
    fn new(sys: &'s NhSystem<'a, T>, axis: Axis, l: usize) -> Self {
        LineView {
            sys,
            axis,
            l,
            len: sys.len(axis),
            across: sys.len(other(axis)),
            end: sys.ghosts(axis),
            side: sys.ghosts(other(axis)),
            minus_2_alpha: -T::from_u32(2) * sys.inv_alpha,
        }
    }

    /// The field of position `p` on line `line` (row-major storage).
    #[inline]
    fn field_on(&self, line: usize, p: usize) -> Option<&'a NhField<T>> {
        let k = match self.axis {
            Axis::X => line.checked_mul(self.sys.nx)?.checked_add(p)?,
            Axis::Y => p.checked_mul(self.sys.nx)?.checked_add(line)?,
        };
        self.sys.fields.get(k)
    }

    #[inline]
    fn field(&self, p: usize) -> Option<&'a NhField<T>> {
        self.field_on(self.l, p)
    }

    /// The stencil of position `p` (its neighbours clamped at the line's ends).
    #[inline]
    fn stencil(&self, p: usize) -> Option<Stencil<'a, T>> {
        let c = self.field(p)?;
        let (w, gw) = match p.checked_sub(1) {
            Some(q) => (self.field(q)?, None),
            None => (c, Some(self.end[0])),
        };
        let (e, ge) = if p + 1 < self.len {
            (self.field(p + 1)?, None)
        } else {
            (c, Some(self.end[1]))
        };
        Some(Stencil { c, w, e, gw, ge })
    }

    /// ∂_t f_t across the line, centred, from the cell's `own` value and those of the lines
    /// below and above (`None` beyond an edge: the ghost's is `own` times its sign).
    #[inline]
    fn across_div(&self, own: T, lo: Option<T>, hi: Option<T>) -> T {
        let lo = lo.unwrap_or(self.side[0] * own);
        let hi = hi.unwrap_or(self.side[1] * own);
        (hi - lo) * pick(self.sys.inv_2d, comp(other(self.axis)))
    }

    /// ∂_n f_n along the line at position `p`, centred, from the values at p − 1, p, p + 1
    /// (`None` beyond an end: the ghost's is `own` times its sign).
    #[inline]
    fn along_div(&self, own: T, lo: Option<T>, hi: Option<T>) -> T {
        let lo = lo.unwrap_or(self.end[0] * own);
        let hi = hi.unwrap_or(self.end[1] * own);
        (hi - lo) * pick(self.sys.inv_2d, comp(self.axis))
    }

    /// The transverse component of a at every position of the line and its derivative across,
    /// into `buf[p][1..3]` (0 where a_t is not given).
    fn across(&self, buf: &mut [[T; 3]]) -> Option<()> {
        let d = self
            .sys
            .d
            .get(comp(other(self.axis)))
            .copied()
            .unwrap_or(&[]);
        let (l, across) = (self.l, self.across);
        for (p, b) in buf.get_mut(..self.len)?.iter_mut().enumerate() {
            // a_t is line-major for its own axis: position p of this line is line p there.
            let base = p * across + l;
            let own = d.get(base).copied().unwrap_or_default();
            let lo = l
                .checked_sub(1)
                .map(|_| d.get(base - 1).copied().unwrap_or_default());
            let hi = (l + 1 < across).then(|| d.get(base + 1).copied().unwrap_or_default());
            b[1] = own;
            b[2] = self.across_div(own, lo, hi);
        }
        Some(())
    }

    /// The terms of the transverse component in the row of position `p` (see [`LineRow`]), from
    /// the line's rows and a_t and ∂_t a_t in `buf[..][1..3]` (the neighbours clamped at the
    /// line's ends, where they are the cell itself).
    #[inline]
    fn rest(&self, rows: &[LineRow<T>], buf: &[[T; 3]], p: usize) -> Option<T> {
        let (rw, bw) = (rows.get(p.wrapping_sub(1)), buf.get(p.wrapping_sub(1)));
        let (rc, bc) = (rows.get(p)?, buf.get(p)?);
        let (re, be) = (rows.get(p + 1), buf.get(p + 1));
        let (rw, bw, re, be) = (
            rw.unwrap_or(rc),
            bw.unwrap_or(bc),
            re.unwrap_or(rc),
            be.unwrap_or(bc),
        );
        let h3 = re.h3 * be[2] - rw.h3 * bw[2];
        Some(
            rc.q * (self.minus_2_alpha * h3 + (re.s * be[1] - rw.s * bw[1]))
                + rc.dc * bc[2]
                + rc.fc * bc[1],
        )
    }
}
#[inline]
fn comp(axis: Axis) -> usize {
    match axis {
        Axis::X => 0,
        Axis::Y => 1,
    }
}

#[inline]
fn other(axis: Axis) -> Axis {
    match axis {
        Axis::X => Axis::Y,
        Axis::Y => Axis::X,
    }
}

#[inline]
fn pick<T: Copy + Default>(v: [T; 2], k: usize) -> T {
    v.get(k).copied().unwrap_or_default()
}

/// The relative residual max |L(D) − rhs| / max |rhs| from its two maxima (the absolute one
/// where the right-hand side vanishes), `None` if it is not finite.
pub fn relative_residual<T: Real>(res: T, rhs_max: T) -> Option<T> {
    let rel = if rhs_max > T::ZERO {
        res / rhs_max
    } else {
        res
    };
    rel.is_finite().then_some(rel)
}

/// The caller-made storage of [`Boussinesq`] in the kernel: the fields of the solve, the lines'
/// factored rows, D, the nonhydrostatic bed pressure and the stage rates for every cell, and
/// the line solver's buffers. About 34 NX NY words (f64: 272 bytes per cell; the lines' rows are
/// 18 of them, what makes the sweeps read nothing else).
#[derive(Debug, Clone, PartialEq)]
pub struct NhScratch<T, const NX: usize, const NY: usize> {
    fields: [[NhField<T>; NX]; NY],
    /// The x rows, row-major.
    rows_x: [[LineRow<T>; NX]; NY],
    /// The y rows, column-major.
    rows_y: [[LineRow<T>; NY]; NX],
    /// a_x during a solve, D_x after it, row-major.
    dx: [[T; NX]; NY],
    /// a_y during a solve, D_y after it, column-major.
    dy: [[T; NY]; NX],
    pnh: [[T; NX]; NY],
    line_x: [[T; 3]; NX],
    line_y: [[T; 3]; NY],
    /// The hyperbolic rates of the state being solved for, then the first stage's whole rate.
    hyper: [[[T; 3]; NX]; NY],
    last: T,
    worst: T,
}

impl<T: Real, const NX: usize, const NY: usize> Default for NhScratch<T, NX, NY> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const NX: usize, const NY: usize> NhScratch<T, NX, NY> {
    /// Zeroed storage.
    pub fn new() -> Self {
        NhScratch {
            fields: [[NhField::default(); NX]; NY],
            rows_x: [[LineRow::default(); NX]; NY],
            rows_y: [[LineRow::default(); NY]; NX],
            dx: [[T::ZERO; NX]; NY],
            dy: [[T::ZERO; NY]; NX],
            pnh: [[T::ZERO; NX]; NY],
            line_x: [[T::ZERO; 3]; NX],
            line_y: [[T::ZERO; 3]; NY],
            hyper: [[[T::ZERO; 3]; NX]; NY],
            last: T::ZERO,
            worst: T::ZERO,
        }
    }

    /// The correction D = (D_x, D_y) (m/s²) of cell (i, j) from the latest solve.
    pub fn correction(&self, i: usize, j: usize) -> [T; 2] {
        [
            self.dx.get(j).and_then(|r| r.get(i)),
            self.dy.get(i).and_then(|c| c.get(j)),
        ]
        .map(|x| x.copied().unwrap_or_default())
    }

    /// The nonhydrostatic bed pressure p_nh / ρ (m²/s², eq. 32 at the bed) of cell (i, j) from
    /// the latest solve: 0 in a switched-off cell.
    pub fn bed_pressure_nh(&self, i: usize, j: usize) -> T {
        self.pnh
            .get(j)
            .and_then(|r| r.get(i))
            .copied()
            .unwrap_or_default()
    }

    /// Whether cell (i, j) was switched on in the latest solve.
    pub fn is_on(&self, i: usize, j: usize) -> bool {
        self.fields
            .get(j)
            .and_then(|r| r.get(i))
            .is_some_and(|c| c.on)
    }

    /// The relative residual max |L(D) − rhs| / max |rhs| of the latest solve.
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

    /// After a solve: the solved acceleration a into the correction D = a − a_h, and, given the
    /// step's `rate`, its momentum rate h·D added to it and the whole rate kept in `hyper`.
    fn corrections(&mut self, mut rate: Option<&mut [[[T; 3]; NX]; NY]>) {
        let NhScratch {
            fields,
            dx,
            dy,
            hyper,
            ..
        } = self;
        let rows = fields.iter().zip(dx.iter_mut()).zip(hyper.iter_mut());
        for (j, ((f, dxr), hr)) in rows.enumerate() {
            let cells = f.iter().zip(dxr.iter_mut()).zip(hr.iter_mut());
            for (i, ((f, x), h)) in cells.enumerate() {
                let Some(y) = dy.get_mut(i).and_then(|c| c.get_mut(j)) else {
                    continue;
                };
                Boussinesq::to_correction(f, Axis::X, x);
                Boussinesq::to_correction(f, Axis::Y, y);
                let r = rate
                    .as_deref_mut()
                    .and_then(|r| r.get_mut(j))
                    .and_then(|r| r.get_mut(i));
                if let Some(r) = r {
                    f.add_rate([*x, *y], r);
                    *h = *r;
                }
            }
        }
    }
}

impl<T: Real, const NX: usize, const NY: usize> Dispersion<T, NX, NY> for Boussinesq<T> {
    type Scratch = NhScratch<T, NX, NY>;

    fn add_rate<E: EarthPressureLaw<T>, F: FrictionLaw<T>>(
        &self,
        cells: &[[Cell<T>; NX]; NY],
        zb: &[[T; NX]; NY],
        spacing: (T, T),
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        second: bool,
        scratch: &mut NhScratch<T, NX, NY>,
        rate: &mut [[[T; 3]; NX]; NY],
    ) -> Result<(), Error> {
        // The hyperbolic rate of this stage's state: `rate` itself in the first stage, `rate`
        // less the first stage's whole rate (kept from then) in the second.
        for (h, r) in scratch
            .hyper
            .as_flattened_mut()
            .iter_mut()
            .zip(rate.as_flattened())
        {
            *h = if second {
                [r[0] - h[0], r[1] - h[1], r[2] - h[2]]
            } else {
                *r
            };
        }
        self.solve_inner(cells, zb, spacing, phys, bcs, t, true, scratch)?;
        scratch.corrections(Some(rate));
        Ok(())
    }

    #[inline]
    fn bed_pressure_nh(&self, scratch: &NhScratch<T, NX, NY>, i: usize, j: usize) -> T {
        scratch.bed_pressure_nh(i, j)
    }
}

impl<T: Real> Boussinesq<T> {
    /// Solves L(a) = rhs (module documentation) for the state `cells` over the bed `zb` into
    /// `scratch`, then the nonhydrostatic bed pressure and the correction D = a − a_h, and
    /// returns the relative residual after the sweeps.
    ///
    /// The passes are [`Self::field`] of every cell, [`Self::factor`] of every line, the sweeps
    /// of [`Self::sweep`], [`Self::finish`] of every row (the residual and the bed pressure),
    /// then [`Self::to_correction`] of every cell: the host runs the same passes over its own
    /// storage, in parallel.
    ///
    /// Fails where a line's elimination meets a zero or non-finite pivot (a bed so steep against
    /// the depth that L loses its diagonal dominance) or the state is not finite.
    #[allow(clippy::too_many_arguments)] // the step's context
    pub fn solve<E: EarthPressureLaw<T>, F: FrictionLaw<T>, const NX: usize, const NY: usize>(
        &self,
        cells: &[[Cell<T>; NX]; NY],
        zb: &[[T; NX]; NY],
        spacing: (T, T),
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        scratch: &mut NhScratch<T, NX, NY>,
    ) -> Result<T, Error> {
        let rel = self.solve_inner(cells, zb, spacing, phys, bcs, t, false, scratch)?;
        scratch.corrections(None);
        Ok(rel)
    }

    /// [`Self::solve`], with the hyperbolic part's rates of the state in `scratch` (see
    /// [`FlatState::rate`]) if `with_rates`: what the step uses.
    #[allow(clippy::too_many_arguments)] // the step's context
    fn solve_inner<E: EarthPressureLaw<T>, F: FrictionLaw<T>, const NX: usize, const NY: usize>(
        &self,
        cells: &[[Cell<T>; NX]; NY],
        zb: &[[T; NX]; NY],
        spacing: (T, T),
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        t: T,
        with_rates: bool,
        scratch: &mut NhScratch<T, NX, NY>,
    ) -> Result<T, Error> {
        let fail = || Error::from(NoSolution::NonFinite { time: t.to_f64() });
        let size = (NX, NY);
        let NhScratch {
            fields,
            rows_x,
            rows_y,
            dx,
            dy,
            pnh,
            line_x,
            line_y,
            hyper,
            last,
            worst,
        } = scratch;
        let state = FlatState {
            cells: cells.as_flattened(),
            zb: zb.as_flattened(),
            size,
            spacing,
            rate: if with_rates {
                hyper.as_flattened()
            } else {
                &[]
            },
        };
        for (j, row) in fields.iter_mut().enumerate() {
            for (i, f) in row.iter_mut().enumerate() {
                *f = self.field(&state, phys, bcs, (i, j));
            }
        }
        let fields = fields.as_flattened();
        let mut rhs_max = T::ZERO;
        {
            let sys = self.system(fields, [&[], &[]], [&[], &[]], size, spacing, bcs);
            for (j, (r, d)) in rows_x.iter_mut().zip(dx.iter_mut()).enumerate() {
                let m = self.factor(&sys, Axis::X, j, r, d);
                rhs_max = rhs_max.max(m.ok_or_else(fail)?);
            }
            for (i, (r, d)) in rows_y.iter_mut().zip(dy.iter_mut()).enumerate() {
                let m = self.factor(&sys, Axis::Y, i, r, d);
                rhs_max = rhs_max.max(m.ok_or_else(fail)?);
            }
        }
        let rows = [rows_x.as_flattened(), rows_y.as_flattened()];
        let (dx, dy) = (dx.as_flattened_mut(), dy.as_flattened_mut());
        let sweeps = self.sweeps_for(size);
        for sweep in 1..=sweeps {
            let sys = self.system(fields, rows, [&[], dy], size, spacing, bcs);
            for (j, (row, keep)) in dx.chunks_mut(NX).zip(pnh.iter_mut()).enumerate() {
                let keep = (sweep == sweeps).then_some(&mut keep[..]);
                self.sweep(&sys, Axis::X, j, line_x, row, keep)
                    .ok_or_else(fail)?;
            }
            let sys = self.system(fields, rows, [dx, &[]], size, spacing, bcs);
            for (i, col) in dy.chunks_mut(NY).enumerate() {
                self.sweep(&sys, Axis::Y, i, line_y, col, None)
                    .ok_or_else(fail)?;
            }
        }
        let sys = self.system(fields, rows, [dx, dy], size, spacing, bcs);
        let mut res = T::ZERO;
        for (j, p) in pnh.iter_mut().enumerate() {
            res = res.max(self.finish(&sys, j, line_x, p).ok_or_else(fail)?);
        }
        let rel = relative_residual(res, rhs_max).ok_or_else(fail)?;
        *last = rel;
        *worst = (*worst).max(rel);
        Ok(rel)
    }

    /// The system over flat storage of `size` = (nx, ny) cells (see [`NhSystem`]): the fields,
    /// the x and y rows and a_x and a_y.
    pub fn system<'a>(
        &self,
        fields: &'a [NhField<T>],
        rows: [&'a [LineRow<T>]; 2],
        d: [&'a [T]; 2],
        (nx, ny): (usize, usize),
        spacing: (T, T),
        bcs: &Boundaries<T>,
    ) -> NhSystem<'a, T> {
        NhSystem {
            fields,
            rows,
            d,
            nx,
            ny,
            sign: ghost_signs(bcs),
            inv_alpha: T::ONE / self.alpha,
            inv_2d: [
                T::ONE / (T::from_u32(2) * spacing.0),
                T::ONE / (T::from_u32(2) * spacing.1),
            ],
        }
    }
    /// Pass 1 at cell (i, j): depth, bed gradient, K, a_h, P_Q, p_Q and the switch.
    pub fn field<E: EarthPressureLaw<T>, F: FrictionLaw<T>>(
        &self,
        s: &FlatState<'_, T>,
        phys: &Physics<T, E, F>,
        bcs: &Boundaries<T>,
        (i, j): (usize, usize),
    ) -> NhField<T> {
        let [sw, se, ss, sn] = ghost_signs(bcs);
        let (nx, ny) = s.size;
        let (dx, dy) = s.spacing;
        let hd = phys.h_dry();
        let g = phys.g();
        let h_on = self.h_off.max(hd);
        let two = T::from_u32(2);
        let inside = |i: usize, j: usize| (i < nx && j < ny).then_some(j * nx + i);
        let cell = |i: usize, j: usize| {
            inside(i, j)
                .and_then(|k| s.cells.get(k))
                .copied()
                .unwrap_or_default()
        };
        let bed = |i: usize, j: usize| {
            inside(i, j)
                .and_then(|k| s.zb.get(k))
                .copied()
                .unwrap_or_default()
        };
        let vel = |c: Cell<T>| (velocity(c.hu, c.h, hd), velocity(c.hv, c.h, hd));
        let (jm, jp) = (j.saturating_sub(1), (j + 1).min(ny.saturating_sub(1)));
        let (im, ip) = (i.saturating_sub(1), (i + 1).min(nx.saturating_sub(1)));
        let c = cell(i, j);
        let (u, v) = vel(c);
        // Neighbour velocities with the walls' ghosts (normal component reversed).
        let (uw, vw) = if i == 0 {
            (sw * u, v)
        } else {
            vel(cell(im, j))
        };
        let (ue, ve) = if i + 1 == nx {
            (se * u, v)
        } else {
            vel(cell(ip, j))
        };
        let (us, vs) = if j == 0 {
            (u, ss * v)
        } else {
            vel(cell(i, jm))
        };
        let (un, vn) = if j + 1 == ny {
            (u, sn * v)
        } else {
            vel(cell(i, jp))
        };
        let (ux, vx) = ((ue - uw) / (two * dx), (ve - vw) / (two * dx));
        let (uy, vy) = ((un - us) / (two * dy), (vn - vs) / (two * dy));
        let b = bed(i, j);
        let (bw, be, bs, bn) = (bed(im, j), bed(ip, j), bed(i, jm), bed(i, jp));
        let gb = [(be - bw) / (two * dx), (bn - bs) / (two * dy)];
        let bxx = (be - two * b + bw) / (dx * dx);
        let byy = (bn - two * b + bs) / (dy * dy);
        let bxy =
            (bed(ip, jp) - bed(ip, jm) - bed(im, jp) + bed(im, jm)) / (T::from_u32(4) * dx * dy);
        let h = c.h;
        let (hw, he, hs, hn) = (cell(im, j).h, cell(ip, j).h, cell(i, jm).h, cell(i, jp).h);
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
        let on = deep && froude_ok && !near_open;
        // The hyperbolic part's own acceleration where the correction is on (module
        // documentation); the centred form elsewhere, at dry margins above all, where the rates
        // over a thin depth are not an acceleration of the flow.
        let ah = match inside(i, j).and_then(|k| s.rate.get(k)) {
            Some(r) if on && speed2 <= T::from_u32(RATES_FROUDE_MAX.pow(2)) * g * h => [
                (r[1] - u * r[0]) / h + u * ux + v * uy,
                (r[2] - v * r[0]) / h + u * vx + v * vy,
            ],
            _ => [
                -g * (k[0] * (he - hw) / (two * dx) + gb[0]),
                -g * (k[1] * (hn - hs) / (two * dy) + gb[1]),
            ],
        };
        NhField {
            ah,
            h,
            gb,
            k,
            pq,
            on,
        }
    }

    /// Pass 2, line `l` along `axis` (row j for x, column i for y): the line's rows of L for
    /// a_n (n the line's direction), their right-hand side h a_h + S_Q (a_h,n where switched
    /// off: there a = a_h) and their Thomas elimination, into `rows` (the line's, line-major; see
    /// [`NhSystem`]); and the warm start a_n = a_h,n + D_n in `d` (the line's D_n on entry, from
    /// the previous solve; a_h,n where switched off). Reads the fields only. Returns the largest
    /// |rhs| of the line's switched-on cells; `None` on a zero or non-finite pivot or right-hand
    /// side, or storage too short.
    pub fn factor(
        &self,
        sys: &NhSystem<'_, T>,
        axis: Axis,
        l: usize,
        rows: &mut [LineRow<T>],
        d: &mut [T],
    ) -> Option<T> {
        let (n, t) = (comp(axis), comp(other(axis)));
        let v = LineView::new(sys, axis, l);
        let inv_2dn = pick(sys.inv_2d, n);
        let half = T::from_f64(0.5);
        let (mut cp, mut most) = (T::ZERO, T::ZERO);
        for (p, (row, an)) in rows.get_mut(..v.len)?.iter_mut().zip(d).enumerate() {
            let s = v.stencil(p)?;
            let c = s.c;
            let ah = pick(c.ah, n);
            let (k, gn) = (pick(c.k, n), pick(c.gb, n));
            let h2 = c.h * c.h;
            let coef = if c.on {
                [
                    k * half * inv_2dn,
                    -h2 * half * gn,
                    c.h * gn * pick(c.gb, t),
                ]
            } else {
                [T::ZERO; 3]
            };
            let (lower, diag, upper, rhs) = if c.on {
                let (lo, di, up) = sys.tri(axis, &s);
                let sq = -pick(s.c.k, n) * (s.e.pq[0] - s.w.pq[0]) * inv_2dn
                    - s.c.pq[1] * pick(s.c.gb, n);
                let rhs = s.c.h * ah + sq;
                most = most.max(rhs.abs());
                *an = ah + *an;
                (lo, di, up, rhs)
            } else {
                *an = ah;
                (T::ZERO, T::ONE, T::ZERO, ah)
            };
            let den = diag - lower * cp;
            if !(den.abs() > T::ZERO) || !den.is_finite() || !rhs.is_finite() {
                return None;
            }
            let inv = T::ONE / den;
            cp = upper * inv;
            let [q, dc, fc] = coef;
            *row = LineRow {
                lower,
                cp,
                inv,
                rhs,
                h3: h2 * c.h,
                s: h2 * pick(c.gb, t),
                q,
                dc,
                fc,
            };
        }
        Some(most)
    }

    /// Pass 3, one sweep of line `l` along `axis`: solves the line's factored rows
    /// ([`Self::factor`]) for a_n with the transverse component lagged, into `d` (the line's
    /// a_n, line-major), and keeps the terms of a_t in each row (the rest, 0 where switched
    /// off) in `keep` if given (what [`Self::finish`] needs from the last x-sweep). Reads the
    /// axis' rows and a_t only; `buf` (at least the line's length) is work space.
    /// `None` on a non-finite D_n or storage too short.
    pub fn sweep(
        &self,
        sys: &NhSystem<'_, T>,
        axis: Axis,
        l: usize,
        buf: &mut [[T; 3]],
        d: &mut [T],
        mut keep: Option<&mut [T]>,
    ) -> Option<()> {
        let v = LineView::new(sys, axis, l);
        let start = l.checked_mul(v.len)?;
        let rows = sys
            .rows
            .get(comp(axis))?
            .get(start..start.checked_add(v.len)?)?;
        let buf = buf.get_mut(..v.len)?;
        v.across(buf)?;
        let mut dp = T::ZERO;
        for (p, row) in rows.iter().enumerate() {
            let rest = v.rest(rows, buf, p)?;
            if let Some(k) = keep.as_deref_mut() {
                *k.get_mut(p)? = rest;
            }
            let b = row.rhs - rest;
            dp = (b - row.lower * dp) * row.inv;
            buf.get_mut(p)?[0] = dp;
        }
        let mut next = T::ZERO;
        for ((row, b), x) in rows.iter().zip(buf.iter()).zip(d.iter_mut()).rev() {
            let v = b[0] - row.cp * next;
            if !v.is_finite() {
                return None;
            }
            *x = v;
            next = v;
        }
        Some(())
    }

    /// Pass 4, row `j`: the largest residual |L_x(a) − rhs_x| of the row's switched-on cells,
    /// and the nonhydrostatic bed pressure p_nh/ρ = h²Γ/2 + hΛ (m²/s², eq. 32 at the bed, module
    /// documentation): p_Q − (h²/2) ∇·a + h a·∇z_b, the divergence centred as in L, 0 where
    /// switched off (the cell is hydrostatic), into `pnh` (the row's).
    ///
    /// On entry `pnh` holds the terms of a_y in each x row as the last x-sweep saw them
    /// ([`Self::sweep`]'s `keep`). That sweep solved the x rows exactly with those terms, and the
    /// y-sweep after it the y rows with the final a_x, so L(a) − rhs is the change of those terms
    /// in the x rows and 0 (to round-off) in the y rows: the residual needs no second
    /// application of L. Reads everything; `buf` (at least the row's length) is work space.
    /// `None` on a non-finite result or storage too short.
    pub fn finish(
        &self,
        sys: &NhSystem<'_, T>,
        j: usize,
        buf: &mut [[T; 3]],
        pnh: &mut [T],
    ) -> Option<T> {
        let v = LineView::new(sys, Axis::X, j);
        let start = j.checked_mul(v.len)?;
        let line = start..start.checked_add(v.len)?;
        let own = sys.d.first()?.get(line.clone())?;
        let rows = sys.rows.first()?.get(line)?;
        let buf = buf.get_mut(..v.len)?;
        v.across(buf)?;
        let mut most = T::ZERO;
        for (p, (&ax, out)) in own.iter().zip(pnh.iter_mut()).enumerate() {
            let s = v.stencil(p)?;
            let c = s.c;
            let val = if c.on {
                let r = v.rest(rows, buf, p)? - *out;
                if !r.is_finite() {
                    return None;
                }
                most = most.max(r.abs());
                let lo = s.gw.is_none().then(|| own.get(p.wrapping_sub(1)).copied());
                let hi = s.ge.is_none().then(|| own.get(p + 1).copied());
                let div_x = v.along_div(
                    ax,
                    lo.map(Option::unwrap_or_default),
                    hi.map(Option::unwrap_or_default),
                );
                let b = buf.get(p)?;
                let a = [ax, b[1]];
                c.pq[1] - c.h * c.h * T::from_f64(0.5) * (div_x + b[2])
                    + c.h * (a[0] * c.gb[0] + a[1] * c.gb[1])
            } else {
                T::ZERO
            };
            if !val.is_finite() {
                return None;
            }
            *out = val;
        }
        Some(most)
    }

    /// Pass 5: turns a cell's solved acceleration component along `axis` (a_x or a_y) into
    /// that of the correction D = a − a_h (0 where switched off, where a = a_h).
    #[inline]
    pub fn to_correction(field: &NhField<T>, axis: Axis, a: &mut T) {
        *a -= pick(field.ah, comp(axis));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    extern crate std;
    use crate::fv::{Frictionless, Grid, Hllc, Minmod, Muscl, Scheme, Water};
    use std::boxed::Box;

    const G: f64 = 9.81;

    fn phys() -> Physics<f64, Water, Frictionless> {
        Physics::new(G, Water, Frictionless, 1e-6).unwrap()
    }

    /// A wavy state over a wavy bed along one axis: depth, momentum and bed at abscissa x.
    fn wavy(x: f64) -> (f64, f64, f64) {
        let s = 2.0 * core::f64::consts::PI * x / 8.0;
        (
            1.0 + 0.1 * libm::cos(s),
            0.3 * libm::sin(s) + 0.1,
            0.05 * libm::cos(2.0 * s + 0.3),
        )
    }

    /// The side of [`oblique_over_a_bump`]'s grid.
    const OBLIQUE: usize = 24;

    /// An oblique wave over a Gaussian bump on a square grid of cells `d` (m) wide: the cross
    /// terms couple the two components.
    #[allow(clippy::type_complexity)] // two tables
    fn oblique_over_a_bump(
        d: f64,
    ) -> (
        Box<[[Cell<f64>; OBLIQUE]; OBLIQUE]>,
        Box<[[f64; OBLIQUE]; OBLIQUE]>,
    ) {
        let mut cells = Box::new([[Cell::default(); OBLIQUE]; OBLIQUE]);
        let mut zb = Box::new([[0.0; OBLIQUE]; OBLIQUE]);
        for j in 0..OBLIQUE {
            for i in 0..OBLIQUE {
                let (x, y) = ((i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
                let (h, q, _) = wavy(0.8 * x + 0.6 * y);
                let r2 = (x - 3.0).powi(2) + (y - 3.0).powi(2);
                zb[j][i] = 0.1 * libm::exp(-r2);
                cells[j][i] = Cell {
                    h,
                    hu: 0.8 * q,
                    hv: 0.6 * q,
                };
            }
        }
        (cells, zb)
    }

    #[test]
    fn x_and_y_lines_agree() {
        // The same 1-D problem along x (32 × 1) and along y (1 × 32): the x-sweep and the y-sweep
        // solve the same equations.
        const N: usize = 32;
        let (d, wide) = (0.25, 1e3);
        let mut cx = [[Cell::default(); N]; 1];
        let mut cy = [[Cell::default(); 1]; N];
        let (mut zx, mut zy) = ([[0.0; N]; 1], [[0.0; 1]; N]);
        for k in 0..N {
            let (h, q, b) = wavy((k as f64 + 0.5) * d);
            cx[0][k] = Cell { h, hu: q, hv: 0.0 };
            cy[k][0] = Cell { h, hu: 0.0, hv: q };
            zx[0][k] = b;
            zy[k][0] = b;
        }
        let bcs = Boundaries::all(Bc::Wall);
        let nh = Boussinesq::new(3.0).unwrap().with_sweeps(1).unwrap();
        let mut sx = Box::new(NhScratch::<f64, N, 1>::new());
        let mut sy = Box::new(NhScratch::<f64, 1, N>::new());
        let rx = nh
            .solve(&cx, &zx, (d, wide), &phys(), &bcs, 0.0, &mut sx)
            .unwrap();
        let ry = nh
            .solve(&cy, &zy, (wide, d), &phys(), &bcs, 0.0, &mut sy)
            .unwrap();
        std::println!("residuals {rx:.1e} {ry:.1e}");
        assert!(rx < 1e-12 && ry < 1e-12);
        let mut scale = 0.0_f64;
        for k in 0..N {
            scale = scale.max(sx.correction(k, 0)[0].abs());
        }
        assert!(scale > 1e-3);
        for k in 0..N {
            let (a, b) = (sx.correction(k, 0), sy.correction(0, k));
            assert!((a[0] - b[1]).abs() < 1e-12 * scale, "{k}: {a:?} {b:?}");
            assert!(a[1].abs() < 1e-12 * scale && b[0].abs() < 1e-12 * scale);
        }
    }

    #[test]
    fn line_sweeps_converge_in_2d() {
        // An oblique wave over a bump: the cross terms couple D_x and D_y.
        const N: usize = OBLIQUE;
        let d = 0.25;
        let (cells, zb) = oblique_over_a_bump(d);
        let bcs = Boundaries::all(Bc::Wall);
        let mut last = f64::INFINITY;
        for sweeps in [1, 2, 4, 8, 16, 32] {
            let nh = Boussinesq::new(3.0).unwrap().with_sweeps(sweeps).unwrap();
            let mut s = Box::new(NhScratch::<f64, N, N>::new());
            let r = nh
                .solve(&cells, &zb, (d, d), &phys(), &bcs, 0.0, &mut s)
                .unwrap();
            std::println!("{sweeps} sweeps: residual {r:.2e}");
            assert!(r < last);
            last = r;
        }
        assert!(last < 1e-6, "{last}");
    }

    #[test]
    fn the_solved_acceleration_satisfies_the_model_equations() {
        // Independent of the line passes: in the interior, a = a_h + D from a converged solve
        // satisfies L(a) = h a_h + S_Q (module documentation) written out here from the
        // formulas, with centred differences and the compact ∂_n(h³ ∂_n a_n).
        const N: usize = OBLIQUE;
        let d = 0.25;
        let (cells, zb) = oblique_over_a_bump(d);
        let alpha = 3.0;
        let nh = Boussinesq::new(alpha).unwrap().with_sweeps(40).unwrap();
        let mut s = Box::new(NhScratch::<f64, N, N>::new());
        let bcs = Boundaries::all(Bc::Wall);
        let r = nh
            .solve(&cells, &zb, (d, d), &phys(), &bcs, 0.0, &mut s)
            .unwrap();
        assert!(r < 1e-12, "{r}");
        let h = |i: usize, j: usize| cells[j][i].h;
        let a = |i: usize, j: usize| {
            let (f, c) = (s.fields[j][i], s.correction(i, j));
            [f.ah[0] + c[0], f.ah[1] + c[1]]
        };
        let gb = |i: usize, j: usize| {
            [
                (zb[j][i + 1] - zb[j][i - 1]) / (2.0 * d),
                (zb[j + 1][i] - zb[j - 1][i]) / (2.0 * d),
            ]
        };
        let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
        for j in 3..N - 3 {
            for i in 3..N - 3 {
                // ∂_x a_x, ∂_y a_y, centred, at a cell.
                let dax = |i: usize, j: usize| (a(i + 1, j)[0] - a(i - 1, j)[0]) / (2.0 * d);
                let day = |i: usize, j: usize| (a(i, j + 1)[1] - a(i, j - 1)[1]) / (2.0 * d);
                let div = dax(i, j) + day(i, j);
                let s_b = |i: usize, j: usize| {
                    let (g, v) = (gb(i, j), a(i, j));
                    h(i, j).powi(2) * (g[0] * v[0] + g[1] * v[1])
                };
                let h3 = |i: usize, j: usize| h(i, j).powi(3);
                let (g, v, hc) = (gb(i, j), a(i, j), h(i, j));
                let f = s.fields[j][i];
                let pq = |i: usize, j: usize| s.fields[j][i].pq;
                let compact_x = ((h3(i + 1, j) + h3(i, j)) / 2.0 * (a(i + 1, j)[0] - v[0])
                    - (h3(i, j) + h3(i - 1, j)) / 2.0 * (v[0] - a(i - 1, j)[0]))
                    / (d * d)
                    + (h3(i + 1, j) * day(i + 1, j) - h3(i - 1, j) * day(i - 1, j)) / (2.0 * d);
                let compact_y = ((h3(i, j + 1) + h3(i, j)) / 2.0 * (a(i, j + 1)[1] - v[1])
                    - (h3(i, j) + h3(i, j - 1)) / 2.0 * (v[1] - a(i, j - 1)[1]))
                    / (d * d)
                    + (h3(i, j + 1) * dax(i, j + 1) - h3(i, j - 1) * dax(i, j - 1)) / (2.0 * d);
                let gdot = g[0] * v[0] + g[1] * v[1];
                let lx = hc * v[0] - compact_x / alpha
                    + 0.5 * (s_b(i + 1, j) - s_b(i - 1, j)) / (2.0 * d)
                    - hc * hc / 2.0 * g[0] * div
                    + hc * g[0] * gdot;
                let ly = hc * v[1] - compact_y / alpha
                    + 0.5 * (s_b(i, j + 1) - s_b(i, j - 1)) / (2.0 * d)
                    - hc * hc / 2.0 * g[1] * div
                    + hc * g[1] * gdot;
                let rx =
                    hc * f.ah[0] - (pq(i + 1, j)[0] - pq(i - 1, j)[0]) / (2.0 * d) - f.pq[1] * g[0];
                let ry =
                    hc * f.ah[1] - (pq(i, j + 1)[0] - pq(i, j - 1)[0]) / (2.0 * d) - f.pq[1] * g[1];
                worst = worst.max((lx - rx).abs()).max((ly - ry).abs());
                scale = scale.max(rx.abs()).max(ry.abs());
            }
        }
        std::println!("model equations: {worst:.1e} against {scale:.1e}");
        assert!(scale > 1e-2);
        assert!(worst < 1e-10 * scale, "{worst} {scale}");
    }

    #[test]
    fn dry_margins_are_hydrostatic() {
        const N: usize = 16;
        let mut cells = [[Cell::default(); N]; 1];
        for (k, c) in cells[0].iter_mut().enumerate() {
            if k < 10 {
                let (h, q, _) = wavy(k as f64 * 0.25);
                *c = Cell { h, hu: q, hv: 0.0 };
            }
        }
        let zb = [[0.0; N]; 1];
        let nh = Boussinesq::new(3.0).unwrap();
        let mut s = Box::new(NhScratch::<f64, N, 1>::new());
        nh.solve(
            &cells,
            &zb,
            (0.25, 1e3),
            &phys(),
            &Boundaries::all(Bc::Wall),
            0.0,
            &mut s,
        )
        .unwrap();
        for k in 0..N {
            assert_eq!(s.is_on(k, 0), k < 9, "{k}");
            if k >= 9 {
                assert_eq!(s.correction(k, 0), [0.0, 0.0]);
            }
        }
        assert!(s.correction(4, 0)[0] != 0.0);
        // A shallower switch-off depth than the wave's trough switches the whole wave off.
        let nh = nh.with_switch_off(2.0, 1e3).unwrap();
        nh.solve(
            &cells,
            &zb,
            (0.25, 1e3),
            &phys(),
            &Boundaries::all(Bc::Wall),
            0.0,
            &mut s,
        )
        .unwrap();
        assert!((0..N).all(|k| !s.is_on(k, 0) && s.correction(k, 0) == [0.0, 0.0]));
        assert!(Boussinesq::new(3.0).unwrap().with_sweeps(0).is_err());
        assert!(
            Boussinesq::new(3.0)
                .unwrap()
                .with_sweeps(MAX_SWEEPS + 1)
                .is_err()
        );
        assert!(Boussinesq::new(f64::NAN).is_err());
    }

    #[test]
    fn a_lake_at_rest_over_a_bump_stays_at_rest() {
        const NX: usize = 20;
        const NY: usize = 12;
        let mut zb = [[0.0; NX]; NY];
        for (j, row) in zb.iter_mut().enumerate() {
            for (i, z) in row.iter_mut().enumerate() {
                let (x, y) = (i as f64 - 9.5, j as f64 - 5.5);
                *z = 0.4 * libm::exp(-(x * x + y * y) / 8.0);
            }
        }
        let mut grid = Box::new(Grid::<f64, NX, NY>::new(1.0, 1.0, zb).unwrap());
        for (j, row) in zb.iter().enumerate() {
            for (i, z) in row.iter().enumerate() {
                grid.set(i, j, Cell::at_rest(1.0 - z)).unwrap();
            }
        }
        let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
        let nh = Boussinesq::new(3.0).unwrap().with_sweeps(4).unwrap();
        let mut s = Box::new(NhScratch::<f64, NX, NY>::new());
        let bcs = Boundaries::all(Bc::Wall);
        let mut t = 0.0;
        for _ in 0..50 {
            let r = grid
                .step_dispersive(&scheme, &phys(), &nh, &mut *s, &bcs, t, 1.0)
                .unwrap();
            t += r.dt;
        }
        let mut worst = 0.0_f64;
        for (row, zr) in grid.cells().iter().zip(zb.iter()) {
            for (c, z) in row.iter().zip(zr.iter()) {
                worst = worst
                    .max((c.h + z - 1.0).abs())
                    .max(c.hu.abs())
                    .max(c.hv.abs());
            }
        }
        std::println!("lake at rest after 50 steps: {worst:.1e}");
        assert!(worst < 1e-12, "{worst}");
    }
}
