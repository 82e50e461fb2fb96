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
//! D lives at cell centres. The right-hand side is written with the same discrete operator as the
//! left, L(D) = h a_h + S_Q − L(a_h), S_Q = −K ∇P_Q − p_Q ∇z_b with P_Q, p_Q the parts of P, p_nh
//! quadratic in u (Q1, Q2), so that the discrete total acceleration a = a_h + D satisfies
//! L(a) = h a_h + S_Q exactly, whatever the discretisation of a_h.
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
//! * ∂_n(h³ ∂_n D_n) (n the line's direction) is compact: h³ at a face is the mean of its two
//!   cells, so a line's equations for D_n are tridiagonal; every other derivative is centred over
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
//! * The solve: line sweeps. An x-sweep solves every row's tridiagonal system for D_x (Thomas)
//!   with D_y lagged, then a y-sweep every column's for D_y with the new D_x; a fixed number of
//!   sweeps ([`Boussinesq::with_sweeps`], at most [`MAX_SWEEPS`]), warm-started from the previous
//!   solve. With NY = 1 one x-sweep is the exact solve. The residual after the sweeps,
//!   max |L(D) − rhs| / max |rhs| over the switched-on cells, is kept in [`NhScratch`].
//!
//! # Bed pressure and friction
//!
//! After the solve, p_nh = p_Q − (h²/2) ∇·a + h a·∇z_b with a = a_h + D (eq. 32 at the bed,
//! [`Boussinesq::bed_pressure_at`]) is kept per cell; the bed friction of a dispersive step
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
//! * The sweeps converge by about a factor 3-5 each where Δx ≈ h/4 (a cold start); warm-started
//!   in a run, 4 sweeps keep the residual near 1e-2 to 1e-3 on such grids. Where Δx ≫ h the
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
    /// margins only, 4 sweeps (a cold 2-D solve at Δx = h/4 reaches a residual of 7e-3 with 4,
    /// 2e-7 with 16: the `line_sweeps_converge_in_2d` test).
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

/// The linear system L(D) = rhs on flat row-major storage: the fields of pass 1, the right-hand
/// side and D = (D_x, D_y). Made by [`Boussinesq::system`]; a component of D may be left empty
/// (`&[]`, read as 0) where it is not read (the normal component during its own line sweep).
#[derive(Debug, Clone, Copy)]
pub struct NhSystem<'a, T> {
    fields: &'a [NhField<T>],
    rhs: &'a [[T; 2]],
    d: [&'a [T]; 2],
    nx: usize,
    ny: usize,
    spacing: (T, T),
    /// Ghost signs (west, east, south, north).
    sign: [T; 4],
    alpha: T,
}

/// Which field the operator acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Field {
    D,
    Ah,
}

/// One row of L along a line: L_n(F) = lower F_n(k−1) + diag F_n(k) + upper F_n(k+1) + rest,
/// the boundary ghosts folded into `diag`.
#[derive(Debug, Clone, Copy)]
struct Row<T> {
    lower: T,
    diag: T,
    upper: T,
    rest: T,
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

impl<T: Real> NhSystem<'_, T> {
    #[inline]
    fn idx(&self, (i, j): (usize, usize)) -> Option<usize> {
        (i < self.nx && j < self.ny).then_some(j * self.nx + i)
    }

    #[inline]
    fn at(&self, ij: (usize, usize)) -> NhField<T> {
        self.idx(ij)
            .and_then(|k| self.fields.get(k))
            .copied()
            .unwrap_or_default()
    }

    /// The vector `which` at cell (i, j).
    #[inline]
    fn f(&self, which: Field, ij: (usize, usize)) -> [T; 2] {
        match which {
            Field::Ah => self.at(ij).ah,
            Field::D => {
                let get = |c: usize| {
                    self.idx(ij)
                        .and_then(|k| self.d.get(c).and_then(|d| d.get(k)))
                        .copied()
                        .unwrap_or_default()
                };
                [get(0), get(1)]
            }
        }
    }

    /// The right-hand side at cell (i, j).
    #[inline]
    fn b(&self, ij: (usize, usize)) -> [T; 2] {
        self.idx(ij)
            .and_then(|k| self.rhs.get(k))
            .copied()
            .unwrap_or_default()
    }

    /// The neighbour of (i, j) one cell along `axis` up (`up`) or down, clamped at the edges,
    /// and the ghost sign of the normal component if it is a ghost.
    #[inline]
    fn nb(&self, axis: Axis, (i, j): (usize, usize), up: bool) -> ((usize, usize), Option<T>) {
        let [west, east, south, north] = self.sign;
        let (n, k) = match axis {
            Axis::X => (self.nx, i),
            Axis::Y => (self.ny, j),
        };
        let (m, ghost) = if up {
            if k + 1 < n {
                (k + 1, None)
            } else {
                (
                    k,
                    Some(match axis {
                        Axis::X => east,
                        Axis::Y => north,
                    }),
                )
            }
        } else if k > 0 {
            (k - 1, None)
        } else {
            (
                k,
                Some(match axis {
                    Axis::X => west,
                    Axis::Y => south,
                }),
            )
        };
        let at = match axis {
            Axis::X => (m, j),
            Axis::Y => (i, m),
        };
        (at, ghost)
    }

    /// ∂_a F_a at (i, j) along `axis` (a its component), centred, with the ghosts of walls.
    #[inline]
    fn div_along(&self, which: Field, axis: Axis, ij: (usize, usize)) -> T {
        let t = comp(axis);
        let own = pick(self.f(which, ij), t);
        let val = |(c, g): ((usize, usize), Option<T>)| match g {
            Some(s) => s * own,
            None => pick(self.f(which, c), t),
        };
        let hi = val(self.nb(axis, ij, true));
        let lo = val(self.nb(axis, ij, false));
        (hi - lo) / (T::from_u32(2) * spacing(self.spacing, axis))
    }

    /// The row of L's component along `axis` at cell (i, j), acting on `which`.
    fn row(&self, which: Field, axis: Axis, (i, j): (usize, usize)) -> Row<T> {
        let (n, t) = (comp(axis), comp(other(axis)));
        let tr = other(axis);
        let dn = spacing(self.spacing, axis);
        let two = T::from_u32(2);
        let c = self.at((i, j));
        let (wi, gw) = self.nb(axis, (i, j), false);
        let (ei, ge) = self.nb(axis, (i, j), true);
        let (w, e) = (self.at(wi), self.at(ei));
        let k = pick(c.k, n);
        let cube = |x: &NhField<T>| x.h * x.h * x.h;
        let sq = |x: &NhField<T>| x.h * x.h;
        let (h3c, h3w, h3e) = (cube(&c), cube(&w), cube(&e));
        let kd = k / self.alpha / (dn * dn);
        let (f3w, f3e) = ((h3c + h3w) / two, (h3c + h3e) / two);
        let (gn, gt) = (pick(c.gb, n), pick(c.gb, t));
        // h D_n and h ∂_n z_b (∇z_b·D) (its D_n part).
        let mut diag = c.h + c.h * gn * gn;
        // −(K/α) ∂_n(h³ ∂_n D_n), compact; and −(h²/2) ∂_n z_b ∂_n D_n, centred: both act on the
        // vector's normal component, whose wall ghost is reversed.
        diag += kd * (f3w + f3e);
        let half_h2g = sq(&c) * gn / two / (two * dn);
        let lo_v = -kd * f3w + half_h2g;
        let up_v = -kd * f3e - half_h2g;
        // (K/2) ∂_n(h² ∂_n z_b D_n), centred: a scalar product, mirrored at a ghost.
        let q = k / two / (two * dn);
        let lo_s = -q * sq(&w) * pick(w.gb, n);
        let up_s = q * sq(&e) * pick(e.gb, n);
        let mut lower = lo_s;
        let mut upper = up_s;
        match gw {
            Some(s) => {
                diag += lo_s + s * lo_v;
                lower = T::ZERO;
            }
            None => lower += lo_v,
        }
        match ge {
            Some(s) => {
                diag += up_s + s * up_v;
                upper = T::ZERO;
            }
            None => upper += up_v,
        }
        // The transverse component's terms.
        let div_w = self.div_along(which, tr, wi);
        let div_e = self.div_along(which, tr, ei);
        let div_c = self.div_along(which, tr, (i, j));
        let ft = |x: (usize, usize)| pick(self.f(which, x), t);
        let rest = -k / self.alpha * (h3e * div_e - h3w * div_w) / (two * dn)
            + q * (sq(&e) * pick(e.gb, t) * ft(ei) - sq(&w) * pick(w.gb, t) * ft(wi))
            - sq(&c) / two * gn * div_c
            + c.h * gn * gt * ft((i, j));
        Row {
            lower,
            diag,
            upper,
            rest,
        }
    }

    /// L_n(F) at (i, j).
    fn apply(&self, which: Field, axis: Axis, ij: (usize, usize)) -> T {
        let n = comp(axis);
        let r = self.row(which, axis, ij);
        let (wi, gw) = self.nb(axis, ij, false);
        let (ei, ge) = self.nb(axis, ij, true);
        let own = pick(self.f(which, ij), n);
        let fw = if gw.is_some() {
            T::ZERO
        } else {
            pick(self.f(which, wi), n)
        };
        let fe = if ge.is_some() {
            T::ZERO
        } else {
            pick(self.f(which, ei), n)
        };
        r.lower * fw + r.diag * own + r.upper * fe + r.rest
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

#[inline]
fn spacing<T: Copy>((dx, dy): (T, T), axis: Axis) -> T {
    match axis {
        Axis::X => dx,
        Axis::Y => dy,
    }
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

/// The caller-made storage of [`Boussinesq`] in the kernel: D, the fields of its solve, the
/// right-hand side and the nonhydrostatic bed pressure for every cell, and the line solver's
/// rows. About 16 NX NY words.
#[derive(Debug, Clone, PartialEq)]
pub struct NhScratch<T, const NX: usize, const NY: usize> {
    fields: [[NhField<T>; NX]; NY],
    rhs: [[[T; 2]; NX]; NY],
    /// D_x and D_y.
    d: [[[T; NX]; NY]; 2],
    pnh: [[T; NX]; NY],
    line_x: [[T; 2]; NX],
    line_y: [[T; 2]; NY],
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
            rhs: [[[T::ZERO; 2]; NX]; NY],
            d: [[[T::ZERO; NX]; NY]; 2],
            pnh: [[T::ZERO; NX]; NY],
            line_x: [[T::ZERO; 2]; NX],
            line_y: [[T::ZERO; 2]; NY],
            hyper: [[[T::ZERO; 3]; NX]; NY],
            last: T::ZERO,
            worst: T::ZERO,
        }
    }

    /// The correction D = (D_x, D_y) (m/s²) of cell (i, j) from the latest solve.
    pub fn correction(&self, i: usize, j: usize) -> [T; 2] {
        let get = |c: usize| {
            self.d
                .get(c)
                .and_then(|d| d.get(j))
                .and_then(|r| r.get(i))
                .copied()
                .unwrap_or_default()
        };
        [get(0), get(1)]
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
        let rate_all = rate.as_flattened_mut().iter_mut();
        let fields = scratch.fields.as_flattened().iter();
        let d = scratch.d[0]
            .as_flattened()
            .iter()
            .zip(scratch.d[1].as_flattened());
        for ((r, h), (f, (&dx, &dy))) in rate_all
            .zip(scratch.hyper.as_flattened_mut())
            .zip(fields.zip(d))
        {
            f.add_rate([dx, dy], r);
            *h = *r;
        }
        Ok(())
    }

    #[inline]
    fn bed_pressure_nh(&self, scratch: &NhScratch<T, NX, NY>, i: usize, j: usize) -> T {
        scratch.bed_pressure_nh(i, j)
    }
}

impl<T: Real> Boussinesq<T> {
    /// Solves L(D) = rhs (module documentation) for the state `cells` over the bed `zb` into
    /// `scratch`, then the nonhydrostatic bed pressure, and returns the relative residual after
    /// the sweeps.
    ///
    /// The passes are [`Self::field`], [`Self::rhs`], the sweeps of [`Self::line`], then
    /// [`Self::residual_at`] and [`Self::bed_pressure_at`] of every cell: the host runs the same
    /// passes over its own storage, in parallel.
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
        self.solve_inner(cells, zb, spacing, phys, bcs, t, false, scratch)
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
            rhs,
            d: [dx, dy],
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
        let (fields, dx, dy, rhs) = (
            fields.as_flattened(),
            dx.as_flattened_mut(),
            dy.as_flattened_mut(),
            rhs.as_flattened_mut(),
        );
        let mut rhs_max = T::ZERO;
        {
            let sys = self.system(fields, &[], [&[], &[]], size, spacing, bcs);
            for (k, (b, f)) in rhs.iter_mut().zip(fields.iter()).enumerate() {
                *b = self.rhs(&sys, (k % NX, k / NX));
                rhs_max = rhs_max.max(b[0].abs()).max(b[1].abs());
                if !f.on
                    && let (Some(x), Some(y)) = (dx.get_mut(k), dy.get_mut(k))
                {
                    (*x, *y) = (T::ZERO, T::ZERO);
                }
            }
        }
        if !rhs_max.is_finite() {
            return Err(fail());
        }
        let rhs: &[[T; 2]] = rhs;
        for _ in 0..self.sweeps {
            for (j, row) in dx.chunks_mut(NX).enumerate() {
                let sys = self.system(fields, rhs, [&[], dy], size, spacing, bcs);
                self.line(&sys, Axis::X, j, line_x, |k, x| {
                    if let Some(s) = row.get_mut(k) {
                        *s = x;
                    }
                })
                .ok_or_else(fail)?;
            }
            if NY > 1 {
                for i in 0..NX {
                    let sys = self.system(fields, rhs, [dx, &[]], size, spacing, bcs);
                    self.line(&sys, Axis::Y, i, line_y, |k, x| {
                        if let Some(s) = dy.get_mut(k * NX + i) {
                            *s = x;
                        }
                    })
                    .ok_or_else(fail)?;
                }
            }
        }
        let sys = self.system(fields, rhs, [dx, dy], size, spacing, bcs);
        let mut res = T::ZERO;
        for (k, p) in pnh.as_flattened_mut().iter_mut().enumerate() {
            let ij = (k % NX, k / NX);
            res = res.max(self.residual_at(&sys, ij));
            *p = self.bed_pressure_at(&sys, ij);
        }
        let rel = relative_residual(res, rhs_max).ok_or_else(fail)?;
        *last = rel;
        *worst = (*worst).max(rel);
        Ok(rel)
    }

    /// The system over flat storage of `size` = (nx, ny) cells (see [`NhSystem`]).
    pub fn system<'a>(
        &self,
        fields: &'a [NhField<T>],
        rhs: &'a [[T; 2]],
        d: [&'a [T]; 2],
        (nx, ny): (usize, usize),
        spacing: (T, T),
        bcs: &Boundaries<T>,
    ) -> NhSystem<'a, T> {
        NhSystem {
            fields,
            rhs,
            d,
            nx,
            ny,
            spacing,
            sign: ghost_signs(bcs),
            alpha: self.alpha,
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

    /// Pass 2 at cell (i, j): the right-hand side h a_h + S_Q − L(a_h) (0 where switched off).
    /// Reads the fields only.
    pub fn rhs(&self, sys: &NhSystem<'_, T>, ij: (usize, usize)) -> [T; 2] {
        let c = sys.at(ij);
        let mut rhs = [T::ZERO; 2];
        if c.on {
            for axis in [Axis::X, Axis::Y] {
                let n = comp(axis);
                let (w, _) = sys.nb(axis, ij, false);
                let (e, _) = sys.nb(axis, ij, true);
                let two_d = T::from_u32(2) * spacing(sys.spacing, axis);
                let sq = -pick(c.k, n) * (sys.at(e).pq[0] - sys.at(w).pq[0]) / two_d
                    - c.pq[1] * pick(c.gb, n);
                let v = c.h * pick(c.ah, n) + sq - sys.apply(Field::Ah, axis, ij);
                if let Some(r) = rhs.get_mut(n) {
                    *r = v;
                }
            }
        }
        rhs
    }

    /// One line's tridiagonal solve for D_n along `axis` (line `l`: row j for x, column i for
    /// y), the transverse component lagged: reads the fields, the right-hand side and the
    /// transverse component of D only, and hands D_n of the line's k-th cell to `put(k, D_n)`.
    /// `buf` holds the elimination (at least the line's length). `None` on a zero or non-finite
    /// pivot, or a `buf` too short.
    pub fn line(
        &self,
        sys: &NhSystem<'_, T>,
        axis: Axis,
        l: usize,
        buf: &mut [[T; 2]],
        mut put: impl FnMut(usize, T),
    ) -> Option<()> {
        let n = comp(axis);
        let len = match axis {
            Axis::X => sys.nx,
            Axis::Y => sys.ny,
        };
        let buf = buf.get_mut(..len)?;
        let at = |k: usize| match axis {
            Axis::X => (k, l),
            Axis::Y => (l, k),
        };
        let (mut cp, mut dp) = (T::ZERO, T::ZERO);
        for (k, slot) in buf.iter_mut().enumerate() {
            let ij = at(k);
            let (lo, di, up, rhs) = if sys.at(ij).on {
                let r = sys.row(Field::D, axis, ij);
                (r.lower, r.diag, r.upper, pick(sys.b(ij), n) - r.rest)
            } else {
                (T::ZERO, T::ONE, T::ZERO, T::ZERO)
            };
            let den = di - lo * cp;
            if !(den.abs() > T::ZERO) || !den.is_finite() {
                return None;
            }
            cp = up / den;
            dp = (rhs - lo * dp) / den;
            *slot = [cp, dp];
        }
        let mut next = T::ZERO;
        for (k, &[cp, dp]) in buf.iter().enumerate().rev() {
            let x = dp - cp * next;
            if !x.is_finite() {
                return None;
            }
            put(k, x);
            next = x;
        }
        Some(())
    }

    /// max over the two components of |L(D) − rhs| at cell (i, j) (0 where switched off).
    pub fn residual_at(&self, sys: &NhSystem<'_, T>, ij: (usize, usize)) -> T {
        let mut res = T::ZERO;
        if sys.at(ij).on {
            for axis in [Axis::X, Axis::Y] {
                let r = sys.apply(Field::D, axis, ij) - pick(sys.b(ij), comp(axis));
                res = res.max(r.abs());
            }
        }
        res
    }

    /// The nonhydrostatic bed pressure p_nh/ρ = h²Γ/2 + hΛ (m²/s², eq. 32 at the bed, module
    /// documentation) at cell (i, j) with a = a_h + D: p_Q − (h²/2) ∇·a + h a·∇z_b, the
    /// divergence centred as in L. 0 where switched off (the cell is hydrostatic).
    pub fn bed_pressure_at(&self, sys: &NhSystem<'_, T>, ij: (usize, usize)) -> T {
        let c = sys.at(ij);
        if !c.on {
            return T::ZERO;
        }
        let mut div = T::ZERO;
        for axis in [Axis::X, Axis::Y] {
            div += sys.div_along(Field::Ah, axis, ij) + sys.div_along(Field::D, axis, ij);
        }
        let d = sys.f(Field::D, ij);
        let a = [c.ah[0] + d[0], c.ah[1] + d[1]];
        c.pq[1] - c.h * c.h / T::from_u32(2) * div + c.h * (a[0] * c.gb[0] + a[1] * c.gb[1])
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
        const N: usize = 24;
        let d = 0.25;
        let mut cells = [[Cell::default(); N]; N];
        let mut zb = [[0.0; N]; N];
        for j in 0..N {
            for i in 0..N {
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
