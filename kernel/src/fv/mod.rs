//! The 2-D finite-volume step of the unsteady depth-averaged model (section 7).
//!
//! The equations are the conservation laws (24)-(26) with the hydrostatic granular closure
//! (39)-(43), over a bed z_b(x, y) on a horizontal Cartesian grid:
//!
//! ```text
//! ∂U/∂t + ∂F/∂x + ∂G/∂y = S,    U = (h, hU, hV)
//! F = (hU, hU² + K_x g h²/2, hUV),   G = (hV, hUV, hV² + K_y g h²/2)
//! S = (0, −g h ∂z_b/∂x − τ_x/ρ, −g h ∂z_b/∂y − τ_y/ρ)
//! ```
//!
//! with K_x, K_y active or passive by the signs of ∂U/∂x and ∂V/∂y (eq. 39, [`earth`]) and the
//! basal shear of a friction law ([`friction`]; Coulomb: τ/ρ = tan φ_bed g h u/|u|, eqs. 41, 43).
//! Water is K = 1 without friction.
//!
//! # The scheme
//!
//! * Fluxes: an approximate Riemann solver per face, [`riemann::Hll`] or [`riemann::Hllc`], with
//!   wave speeds u ± c, c² = K g h, and the exact front speed u ± 2c next to a dry bed.
//! * Reconstruction: first order or MUSCL with minmod, van Leer, superbee or the generalised
//!   minmod ([`reconstruct`]) of
//!   h, η = h + z_b, u and v.
//! * Well balancing and positivity: the subcell hydrostatic reconstruction of Chen & Noelle
//!   (2017), with first-order h, u, v but reconstructed η next to dry cells ([`ops`]). A lake at
//!   rest stays at rest to round-off, wet/dry margins included, h never becomes negative under
//!   the CFL condition, and a thin layer on a steep coarse slope feels the full gravity drive.
//! * Dry cells (h ≤ h_dry) keep their mass and carry no velocity, so no spurious velocity appears
//!   in a nearly dry cell; fronts advance over a dry bed at the Riemann solvers' dry-front speeds.
//! * Time: SSP-RK2 (Heun) in sum form, U¹ = U⁰ + Δt L(U⁰), Uⁿ⁺¹ = U⁰ + Δt (L(U⁰) + L(U¹))/2,
//!   with Δt = cfl / max_cells (max(s_w, s_e)/Δx + max(s_s, s_n)/Δy) from the wave speeds of
//!   each cell's own faces in the first stage (no y faces on a grid one cell wide between
//!   walls, stepped as a line: [`step`]), cfl ≤ ½: the local form of the positivity condition,
//!   which bounds what leaves a cell by the speeds of its faces; at first order one Euler
//!   stage, Uⁿ⁺¹ = U⁰ + Δt L(U⁰) (Godunov's scheme: a second stage buys it no order). Bed friction is its own operator over Δt after the second stage (Lie splitting):
//!   the Coulomb threshold then stops a mass exactly, holds it exactly and never reverses it. A
//!   cell at rest when the step begins is also rubbed after the first stage, so whether a resting
//!   mass starts does not depend on Δt, and a mass on a slope gentler than φ_bed never starts.
//! * Step retry: a step whose second stage would exceed a Courant number of ½ (a dam opening
//!   onto a dry bed accelerates within the step) is redone from its start with the Δt the second
//!   stage allows, at most three times; [`StepReport`] counts the retries.
//! * Boundaries: wall, open, critical (free) outflow, an inflow hydrograph q(t), h(t), a
//!   discharge q(t), a surface level η(t) and a wave maker, the last four by characteristics ([`boundary`]); solid
//!   cells inside the grid are walls made the same way (see solid cells in [`ops`]).
//! * Dispersion (optional, a part of the [`Config`]): the Boussinesq-type correction of eqs.
//!   (29)-(32), an elliptic solve for the nonhydrostatic acceleration in each stage ([`nh`]);
//!   [`Hydrostatic`] compiles none of it.
//!
//! # How it is built
//!
//! * A [`Model`] is the validated context of a step: [`Scheme`], [`Physics`], the dispersive
//!   part and the [`Boundaries`], with its types chosen at compile time by a [`Config`] (one
//!   type per part: flux, reconstruction, earth pressure, friction, dispersion). A firmware
//!   scene names its own config, so a water scene contains neither the earth-pressure switch nor
//!   friction nor the nonhydrostatic solve.
//! * A grid's storage ([`Storage`]) lends its arrays as views ([`GridMut`] and
//!   [`nh::NhMut`]) and names the [`Executor`] that runs the passes over them: the kernel's
//!   fixed-size [`Grid`] (arrays sized by NX × NY const generics, no heap) runs them in one
//!   thread ([`Serial`]); the host's `Vec`-backed grid on all cores.
//! * The step is written once, over the views ([`step`]: [`Model::step`], [`Model::advance_to`]),
//!   and so is the nonhydrostatic solve ([`nh`]); every formula lives once, in [`ops`] (the face
//!   fluxes and cell rates), [`riemann`], [`reconstruct`], [`earth`], [`friction`], [`physics`]
//!   and [`boundary`]; a new Riemann solver or friction law is a new file in [`riemann`] or
//!   [`friction`]. Each
//!   pass writes whole rows and takes order-independent reductions, so kernel and host agree to
//!   the last bit in f64.

pub mod boundary;
pub mod cell;
pub mod earth;
pub mod entrain;
pub mod exec;
pub mod friction;
mod grid;
pub mod model;
pub mod nh;
pub mod ops;
pub mod physics;
pub mod reconstruct;
pub mod riemann;
pub mod stencil;
pub mod step;
pub mod view;

pub use boundary::{Bc, Boundaries, Edge, Hydrograph, Series, Wave};
pub use cell::{Axis, Cell, LineCell};
pub use earth::{ConstantK, EarthPressureLaw, Granular, Water};
pub use entrain::{Entraining, Erodible, ErodibleStore};
pub use exec::{Executor, Lines, Rows, Serial, Spanned};
pub use friction::{Basal, Coulomb, FrictionLaw, Frictionless, MuI, Voellmy};
pub use grid::{Grid, check_cell};
pub use model::{Config, Model, Parts, Scheme, Storage, Views};
pub use nh::{
    Boussinesq, Dispersion, EarthSlot, FixedScratch, Hydrostatic, NhArrays, NhMut, NhRef,
    NhScratch, NhStore, Stage,
};
pub use ops::{COURANT_LIMIT, MAX_RETRIES};
pub use physics::Physics;
pub use reconstruct::{
    FirstOrder, GeneralizedMinmod, Limiter, Minmod, Muscl, Reconstruction, Superbee, VanLeer,
};
pub use riemann::{Face, FaceFlux, Hll, Hllc, Riemann, Side};
pub use stencil::{Column, ColumnStore, Columns, FaceRow};
pub use step::{Advance, StepReport, Stop, unobserved};
pub use view::{Arrays, GridMut, StateRef};
