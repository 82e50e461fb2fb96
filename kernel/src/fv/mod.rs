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
//! with K_x, K_y active or passive by the signs of ∂U/∂x and ∂V/∂y (eq. 39, [`physics`]) and the
//! Coulomb basal shear τ/ρ = tan φ_bed g h u/|u| (eqs. 41, 43). Water is K = 1 without friction.
//!
//! # The scheme
//!
//! * Fluxes: an approximate Riemann solver per face, [`riemann::Hll`] or [`riemann::Hllc`], with
//!   wave speeds u ± c, c² = K g h, and the exact front speed u ± 2c next to a dry bed.
//! * Reconstruction: first order or MUSCL with minmod, van Leer or superbee ([`reconstruct`]) of
//!   h, η = h + z_b, u and v.
//! * Well balancing and positivity: the subcell hydrostatic reconstruction of Chen & Noelle
//!   (2017), with first-order h, u, v but reconstructed η next to dry cells ([`ops`]). A lake at
//!   rest stays at rest to round-off, wet/dry margins included, h never becomes negative under
//!   the CFL condition, and a thin layer on a steep coarse slope feels the full gravity drive.
//! * Dry cells (h ≤ h_dry) keep their mass and carry no velocity, so no spurious velocity appears
//!   in a nearly dry cell; fronts advance over a dry bed at the Riemann solvers' dry-front speeds.
//! * Time: SSP-RK2 (Heun) in sum form, U¹ = U⁰ + Δt L(U⁰), Uⁿ⁺¹ = U⁰ + Δt (L(U⁰) + L(U¹))/2,
//!   with Δt = cfl / (s_x/Δx + s_y/Δy) from the largest face wave speeds of the first stage,
//!   cfl ≤ ½. Bed friction is its own operator over Δt after the second stage (Lie splitting):
//!   the Coulomb threshold then stops a mass exactly, holds it exactly and never reverses it. A
//!   cell at rest when the step begins is also rubbed after the first stage, so whether a resting
//!   mass starts does not depend on Δt, and a mass on a slope gentler than φ_bed never starts.
//! * Step retry: a step whose second stage would exceed a Courant number of ½ (a dam opening
//!   onto a dry bed accelerates within the step) is redone from its start with the Δt the second
//!   stage allows, at most three times; [`StepReport`] counts the retries.
//! * Boundaries: wall, open, inflow of a hydrograph q(t) with depth h(t) ([`boundary`]).
//! * Dispersion (optional, a type parameter of [`Grid::step_dispersive`]): the Boussinesq-type
//!   correction of eqs. (29)-(32), an elliptic solve for the nonhydrostatic acceleration in each
//!   stage ([`nh`]); [`Hydrostatic`] compiles none of it.
//!
//! # Kernel and host
//!
//! The formulas live once, in [`ops`], over the [`ops::CellSource`] trait. The kernel's
//! [`Grid`] holds every array in its type (NX × NY const generics: no heap) and steps them in one
//! thread; the host's solver runs the same operations over `Vec` storage on all cores. Every
//! physics term is a type parameter of [`Physics`] and [`ops::Scheme`], so a firmware build for a
//! water scene contains neither the earth-pressure switch nor friction.

pub mod boundary;
pub mod cell;
mod grid;
pub mod nh;
pub mod ops;
pub mod physics;
pub mod reconstruct;
pub mod riemann;

pub use boundary::{Bc, Boundaries, Edge, Hydrograph};
pub use cell::{Axis, Cell, LineCell};
pub use grid::{Grid, StepReport};
pub use nh::{
    Boussinesq, Dispersion, FlatState, Hydrostatic, LineRow, NhField, NhScratch, NhSystem,
};
pub use ops::{CellSource, FaceFlux, Scheme};
pub use physics::{
    ConstantK, Coulomb, EarthPressureLaw, FrictionLaw, Frictionless, Granular, Physics, Water,
};
pub use reconstruct::{FirstOrder, Limiter, Minmod, Muscl, Reconstruction, Superbee, VanLeer};
pub use riemann::{Hll, Hllc, Riemann, Side};
