#![no_std]
//! # Talus kernel
//!
//! The `no_std`, allocation-free, panic-free core of Talus: the nonhydrostatic (Boussinesq-type)
//! theory of granular flow of Castro-Orgaz, Hutter, Giraldez & Hager (2015), *Nonhydrostatic
//! granular flow over 3-D terrain: New Boussinesq-type gravity waves?*, JGR Earth Surface. Equation
//! numbers in these docs are the paper's.
//!
//! The same code runs on a workstation (the `talus` command line links it) and on a
//! microcontroller at a debris-flow monitoring station. It never allocates, never panics on any
//! input, bounds every loop, and returns every failure as an [`Error`] value.
//!
//! ## Layers
//!
//! | module | what it holds | paper |
//! |---|---|---|
//! | [`scalar`] | the [`Real`] trait: f64, f32; fixed point I32F32 (feature `fixed-point`), a micromath f32 (feature `micromath`, rejected) | |
//! | [`error`] | [`Error`]: what was wrong, with which value | |
//! | [`limits`] | the valid range of every parameter | |
//! | [`material`] | earth pressure K from friction angles | (39), (41), (68) |
//! | [`bed`] | bed shapes z_b(x) with their derivatives; the 2-D Gaussian bump | (73) |
//! | [`flow`] | steady 1-D momentum function, bed pressure, hydrostatic limit | (43), (57), (74), (75), (D5)-(D7) |
//! | [`ode`] | RK4 and Dormand-Prince 5(4) with events, on caller storage | section 5 |
//! | [`steady`] | solitary wave, free overfall, flow over a hump | (66), (70), (74)-(75) |
//! | [`fv`] | the 2-D finite-volume step, written once over grid views: the model (scheme, physics, dispersion, boundaries), fluxes, reconstruction, friction, boundaries and solid cells, the nonhydrostatic solve, the fixed-size grid | (24)-(26), (29)-(32), (39)-(43), section 7 |
//! | [`exact`] | closed forms: the truth the profiles and the 2-D step are tested against | (43), (67), (71), (72), Ritter |
//! | [`station`] | the monitoring-station loop: gauge readings checked, routed down a channel with [`fv`], arrival, peak depth and basal pressure downstream, warning level | (24)-(26), (32), (39)-(43) |
//!
//! A firmware build uses the layers it needs: a station that only checks a channel's steady
//! profile links [`flow`], [`ode`] and [`steady`]; nothing else is compiled into it.
//!
//! ## Conventions
//!
//! * SI units at every interface (m, s, m²/s); angles in radians. The translation waves are
//!   dimensionless as in the paper: y = h/h0 against χ = x/x0 (eq. 66), y = h/h_c against
//!   ς = x/h_c (eq. 69).
//! * A problem is a validated type: its constructor checks every parameter, so its methods never
//!   re-check and never see an invalid value.
//! * Outputs go into storage the caller provides; sizes are part of the types (nalgebra's
//!   `SVector<T, N>`, heapless's `Vec<T, N>`).
//! * The hot loops (ODE right-hand sides) use only + − × ÷ and `sqrt`; `exp` and `cos` appear in
//!   set-up code and in analytic bed shapes.

//!
//! ## Examples
//!
//! A steady solve: the solitary wave of eq. (66) for F0 = 1.5, K = 1, α = 3, integrated with RK4
//! on caller storage, against its closed form (eq. 67, [`exact::solitary`]).
//!
//! ```
//! use talus_kernel::ode::Rk4;
//! use talus_kernel::steady::SolitaryWave;
//!
//! let wave = SolitaryWave::new(1.5_f64, 1.0, 3.0)?;
//! let chi: [f64; 41] = core::array::from_fn(|i| 0.1 * i as f64);
//! let mut y = [0.0; 41];
//! wave.profile(&Rk4::new(1e-3), &chi, &mut y)?;
//! for (c, y) in chi.iter().zip(&y) {
//!     let exact = talus_kernel::exact::solitary(1.5, 1.0, 3.0, *c);
//!     assert!((y - exact).abs() < 1e-9, "chi = {c}: {y} vs {exact}");
//! }
//! # Ok::<(), talus_kernel::Error>(())
//! ```
//!
//! A 2-D step: Ritter's dam break of 1 m of water on 200 cells of 0.1 m in a fixed-size grid
//! (no allocation: the grid is a value; here boxed only to keep it off the test's stack),
//! advanced with HLLC and MUSCL to t = 1 s, against the closed form ([`exact::ritter`]).
//!
//! ```
//! use talus_kernel::fv::{
//!     Bc, Boundaries, Cell, Frictionless, Grid, Hllc, Hydrostatic, Model, Muscl, Physics,
//!     Scheme, VanLeer, Water, unobserved,
//! };
//!
//! const NX: usize = 200;
//! let dx = 0.1;
//! let mut grid = Box::new(Grid::<f64, NX, 1>::new(dx, dx, [[0.0; NX]; 1])?);
//! for i in 0..NX / 2 {
//!     grid.set(i, 0, Cell::at_rest(1.0))?;
//! }
//! let physics = Physics::new(9.81, Water, Frictionless, 1e-8)?;
//! let scheme = Scheme::new(Hllc, Muscl(VanLeer), 0.45)?;
//! let model = Model::of(scheme, physics, Hydrostatic, Boundaries::all(Bc::Wall));
//! let done = model.advance_to(&mut *grid, 1.0, 10_000, unobserved)?;
//! assert_eq!(done.t, 1.0);
//! let l1: f64 = grid.cells()[0]
//!     .iter()
//!     .enumerate()
//!     .map(|(i, c)| {
//!         let x = (i as f64 + 0.5) * dx - 10.0;
//!         (c.h - talus_kernel::exact::ritter(9.81, 1.0, x, 1.0)).abs() * dx
//!     })
//!     .sum();
//! assert!(l1 < 0.5 * dx, "L1 error {l1} m²");
//! # Ok::<(), talus_kernel::Error>(())
//! ```
//!
//! The station loop ([`station`]) is built from a surveyed channel and pushed one gauge reading
//! at a time; its module documentation shows it whole.

pub mod bed;
pub mod error;
pub mod exact;
pub mod flow;
pub mod fv;
pub mod limits;
pub mod material;
pub mod ode;
pub mod scalar;
pub mod station;
pub mod steady;

pub use error::{EndReason, Error, NoSolution};
pub use scalar::Real;
