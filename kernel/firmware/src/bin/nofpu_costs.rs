//! What the kernel's arithmetic costs where there is no FPU: exact instruction counts of the same
//! work in the fixed-point scalar `Fx32` (I32F32), in f32 and in f64.
//!
//! One source for three builds: `kernel/firmware` builds it for the Cortex-M4F
//! (thumbv7em-none-eabihf: f32 in its FPU, f64 soft float) and for the Cortex-M4 without its FPU
//! (thumbv7em-none-eabi: f32 and f64 soft float), `kernel/firmware-riscv` for RV32IMAC
//! (riscv32imac-unknown-none-elf, QEMU `virt`: f32 and f64 soft float). All three print the same
//! check values, bit for bit. The regions it reports (`scripts/measure-firmware` counts them with
//! the QEMU plugin) are, in each scalar:
//!
//! * `ops-SCALAR-OP` per operation: + × ÷ √ on operands the optimiser cannot see, and the loop
//!   alone (`copy`), which each of the others includes;
//! * `hump-SCALAR-rk4-solve` per right-hand-side evaluation: the Sivakumaran et al. (1983) hump
//!   of `qemu_demo` solved by shooting with RK4 of step [`RK4_STEP`](talus_firmware::hump::RK4_STEP) (as `tests/tests/fixed.rs`
//!   solves it in fixed point), on [-0.5, 0.5] m at 21 points;
//! * `hump-SCALAR-rk4-shot` per RK4 step: one shot from the converged upstream depth (as
//!   `qemu_demo`'s `hump-*-rk4-shot`);
//! * `SCENE-SCALAR-step` per cell update: the exported scenes `fw-water-dam` and `fw-voellmy`
//!   stepped [`STEPS`] times with a fixed Δt. The f32 grid is made by the module's `init()` and
//!   converted cell by cell into the other scalars, and the model is the module's `model()` with
//!   every parameter converted, so that the three runs compute the same thing.
//!
//! Check values, printed as the bits of each scalar: the upstream depth, the crest depth and the
//! shot's end (`hump SCALAR ...`), the volume before and after the steps and the largest depth
//! difference to the f32 run (`dam SCENE SCALAR ...`).
//!
//! The verdict (the QEMU exit code): every solve and step succeeds; each shooting bracket closes
//! to a few ulps and each upstream depth agrees with f64's within the rounding bound of its
//! scalar; every step takes the fixed Δt; each walled scene keeps its volume within the rounding
//! bound of its scalar, each run's depths agree with f32's within [`AGREE`], and the painted
//! stack stayed inside the free RAM.
#![no_std]
#![no_main]

#[cfg(target_arch = "riscv32")]
extern crate talus_firmware_riscv as talus_firmware;

use talus_firmware::hump::{self, POINTS, RK4_STEP, X_START};
use talus_firmware::{
    Bits, Line, Regions, exit, free_ram, paint_stack, report_stack, stack_high_water,
};
use talus_kernel::fv::{
    Bc, Boundaries, Cell, Config, ConstantK, Dispersion, EarthPressureLaw, FirstOrder, FrictionLaw,
    Frictionless, Grid, Hll, Hllc, Hydrostatic, Minmod, Model, Muscl, Parts, Physics,
    Reconstruction, Riemann, Scheme, Voellmy, Water,
};
use talus_kernel::ode::Rk4;
use talus_kernel::scalar::Fx32;
use talus_kernel::steady::{HumpPoint, Shooting};
use talus_kernel::{Error, Real};

/// The two scenes' grid in any scalar: no dispersive or erodible storage, and none of the
/// column cache their `SceneGrid` keeps (the caches of the f64 and fixed-point grids, 14 KB
/// each, do not fit beside them in the RISC-V board's RAM; the counts of every scalar are of the
/// same step, y faces made one by one).
type SceneGridIn<U, const NX: usize, const NY: usize> = Grid<U, NX, NY>;

#[rustfmt::skip]
#[allow(dead_code)] // the module is the whole scene; the steps here use its grid and model
#[path = "../scenes/fw_water_dam.rs"]
mod water;

#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../scenes/fw_voellmy.rs"]
mod voellmy;


/// Fixed-step runs of the scenes: steps, and Δt (s) of each, below its CFL limit (the dam break:
/// c = (g h)^½ ≈ 4.4 m/s at h = 2 m, Δx = 0.1 m, CFL 0.45 allows about 5e-3 s; the avalanche,
/// 2 m deep on 5 m cells, starts at rest and stays below about 12 m/s (c + |u|) in its first
/// second, which allows about 0.2 s). The verdict checks that every step took Δt.
const STEPS: usize = 40;
const WATER_DT: f64 = 2.5e-3;
const VOELLMY_DT: f64 = 2.5e-2;

/// The largest difference of a run's depths to the f32 run's (m): the runs compute the same
/// thing, apart from rounding (f64: below 1e-6 m here, on depths up to 2 m) and the step's
/// decisions on the state, which rounding can tip: a face of the Voellmy scene whose stencil holds
/// flow at Froude 1 takes first order as a standing jump in one scalar and not in the other
/// (I32F32: 2.4e-5 m).
const AGREE: f64 = 1e-4;

/// `x` (f32) in the scalar `U`, rounded to nearest.
fn to<U: Real>(x: f32) -> U {
    U::from_f64(f64::from(x))
}

/// Solves the hump in the scalar `T` by RK4 shooting, then shoots once more from the converged
/// depth, and prints `hump NAME key value` lines; the upstream depth, or `None` if a solve failed
/// or its bracket did not close.
fn hump<T: Real + Bits>(regions: &mut Regions) -> Option<T> {
    let f = T::from_f64;
    let line = |key: &str| Line::new("hump").text(T::NAME).text(key);
    let problem = hump::problem::<T>();
    let Ok(problem) = problem else {
        line("error").end();
        return None;
    };
    let xs = hump::abscissae::<T>();
    let mut out = [HumpPoint::<T>::default(); POINTS];
    let method = Rk4::new(f(RK4_STEP));
    regions.close();
    let sol = problem.solve_boussinesq(&method, &Shooting::default(), &xs, &mut out);
    let solve = regions.close();
    let Ok(sol) = sol else {
        line("error").end();
        return None;
    };
    Regions::report(
        solve,
        &["hump", T::NAME, "rk4-solve"],
        "evaluation",
        sol.evaluations,
    );
    line("upstream_depth").real(sol.upstream_depth).end();
    line("residual").real(sol.residual).end();
    line("crest_depth").real(sol.crest.h).end();
    line("shots").uint(sol.shots.len() as u64).end();
    line("valid").uint(sol.valid as u64).end();
    // One shot from the converged depth: (evaluations − 1)/4 steps (one evaluation at the start,
    // four per step).
    regions.close();
    let shot = problem.shoot(&method, &Shooting::default(), sol.upstream_depth);
    let rk4 = regions.close();
    let Ok((s, evaluations)) = shot else {
        line("error").end();
        return None;
    };
    line("rk4_shot")
        .real(s.x_end)
        .uint(u64::from(evaluations))
        .end();
    Regions::report(
        rk4,
        &["hump", T::NAME, "rk4-shot"],
        "step",
        u64::from(evaluations.saturating_sub(1) / 4),
    );
    // A bracket of a few ulps of h0: the shooting converged to the scalar's precision. The ulp
    // is ε h0 in a float, and ε in fixed point (its resolution is absolute: ε h0 rounds to 0).
    let relative = T::EPSILON * sol.upstream_depth;
    let ulp = if relative > T::ZERO {
        relative
    } else {
        T::EPSILON
    };
    let ulps = sol.residual / ulp;
    (sol.valid > POINTS / 2 && ulps <= f(8.0)).then_some(sol.upstream_depth)
}

/// Operations per region of [`ops`].
const OPS: u64 = 256;

/// Instructions per arithmetic operation in `T`: [`OPS`] of each on operands the optimiser
/// cannot see (`black_box`), each its own region `ops-SCALAR-OP` per op; OP `copy` is the loop
/// alone (an operand through `black_box`), which every other count includes.
fn ops<T: Real + Bits>(regions: &mut Regions) -> bool {
    use core::hint::black_box;
    let (a, b) = (T::from_f64(1.2345), T::from_f64(0.6789));
    let mut ok = true;
    macro_rules! op {
        ($name:literal, $x:ident, $y:ident, $e:expr) => {{
            regions.close();
            let mut last = T::ZERO;
            for _ in 0..OPS {
                let ($x, $y) = (black_box(a), black_box(b));
                last = black_box($e);
            }
            let k = regions.close();
            Regions::report(k, &["ops", T::NAME, $name], "op", OPS);
            ok &= last.is_finite();
        }};
    }
    op!("copy", x, _y, x);
    op!("add", x, y, x + y);
    op!("mul", x, y, x * y);
    op!("div", x, y, x / y);
    op!("sqrt", x, _y, x.sqrt());
    ok
}

/// Whether `h0` agrees with f64's `h64` within the rounding bound of the scalar `T`: upstream of
/// the crest the flow is a centre, so the N steps to the crest move h0 by at most N · 1.5 ε,
/// and the bisection adds ε (the bound of `tests/tests/fixed.rs`, relative to h0).
fn agrees_with_f64<T: Real + Bits>(h0: T, h64: f64) -> bool {
    let steps_to_crest = -X_START / RK4_STEP;
    let bound = (1.5 * steps_to_crest + 1.0) * T::EPSILON.to_f64();
    let rel = ((h0.to_f64() - h64) / h64).abs();
    Line::new("hump")
        .text(T::NAME)
        .text("upstream_depth_vs_f64")
        .f64(rel)
        .f64(bound)
        .end();
    rel <= bound
}

/// A part of a model (f32) in the scalar `U`: the parameters converted to nearest.
trait InScalar<U: Real> {
    /// The part in `U`.
    type Out;
    /// The same part, its parameters in `U` (validated again).
    fn in_scalar(&self) -> Result<Self::Out, Error>;
}

/// Parts without a parameter are the same in every scalar.
macro_rules! same_in_every_scalar {
    ($($part:ty),*) => {$(
        impl<U: Real> InScalar<U> for $part {
            type Out = $part;
            fn in_scalar(&self) -> Result<$part, Error> {
                Ok(*self)
            }
        }
    )*};
}

same_in_every_scalar!(
    Hll,
    Hllc,
    FirstOrder,
    Muscl<Minmod>,
    Water,
    Frictionless,
    Hydrostatic
);

impl<U: Real> InScalar<U> for ConstantK<f32> {
    type Out = ConstantK<U>;
    fn in_scalar(&self) -> Result<ConstantK<U>, Error> {
        ConstantK::new(to(self.k_max()))
    }
}

impl<U: Real> InScalar<U> for Voellmy<f32> {
    type Out = Voellmy<U>;
    fn in_scalar(&self) -> Result<Voellmy<U>, Error> {
        Voellmy::new(to(self.mu()), to(self.xi()))?.with_yield(to(self.yield_per_density()))
    }
}

/// A boundary in `U`: walls, open and critical edges (the scenes measured have no inflow).
fn bc_in<U: Real>(bc: &Bc<f32>) -> Result<Bc<U>, Error> {
    match bc {
        Bc::Wall => Ok(Bc::Wall),
        Bc::Open => Ok(Bc::Open),
        Bc::Critical => Ok(Bc::Critical),
        Bc::Inflow(_) | Bc::Discharge(_) | Bc::Level(_) | Bc::Wave(_) => {
            Err(Error::InvalidParameter {
                name: "boundary",
                value: f64::NAN,
                valid: "a wall, an open or a critical edge (no time series is converted)",
            })
        }
    }
}

/// The config of a scene's model in the scalar `U`.
type ConfigIn<C, U> = Parts<
    U,
    <<C as Config>::Flux as InScalar<U>>::Out,
    <<C as Config>::Recon as InScalar<U>>::Out,
    <<C as Config>::Earth as InScalar<U>>::Out,
    <<C as Config>::Friction as InScalar<U>>::Out,
    <<C as Config>::Disp as InScalar<U>>::Out,
>;

/// A config (f32) whose every part exists in the scalar `U`.
trait ModelIn<U: Real>: Config<T = f32> + Sized {
    /// The same parts in `U`.
    type In: Config<T = U>;
    /// The model `m` in `U`: the same parts, every parameter converted.
    fn model_in(m: &Model<Self>) -> Result<Model<Self::In>, Error>;
}

impl<U: Real, C> ModelIn<U> for C
where
    C: Config<T = f32>,
    C::Flux: InScalar<U, Out: Riemann<U>>,
    C::Recon: InScalar<U, Out: Reconstruction<U>>,
    C::Earth: InScalar<U, Out: EarthPressureLaw<U>>,
    C::Friction: InScalar<U, Out: FrictionLaw<U>>,
    C::Disp: InScalar<U, Out: Dispersion<U>>,
{
    type In = ConfigIn<C, U>;

    fn model_in(m: &Model<C>) -> Result<Model<ConfigIn<C, U>>, Error> {
        let s = m.scheme();
        let scheme = Scheme::new(
            s.riemann().in_scalar()?,
            s.recon().in_scalar()?,
            to(s.cfl()),
        )?;
        let p = m.physics();
        let physics = Physics::new(
            to(p.g()),
            p.earth().in_scalar()?,
            p.friction().in_scalar()?,
            to(p.h_dry()),
        )?;
        let b = m.boundaries();
        let boundaries = Boundaries {
            west: bc_in(&b.west)?,
            east: bc_in(&b.east)?,
            south: bc_in(&b.south)?,
            north: bc_in(&b.north)?,
        };
        Ok(
            Model::of(scheme, physics, m.dispersion().in_scalar()?, boundaries)
                .with_dt_max(to(m.dt_max()))?
                .with_active_region(m.active_region()),
        )
    }
}

/// Makes `dst` the grid `src` (f32) in the scalar `U`: spacing, bed, solid cells, state, time.
fn grid_in<U: Real, const NX: usize, const NY: usize>(
    src: &SceneGridIn<f32, NX, NY>,
    dst: &mut SceneGridIn<U, NX, NY>,
) -> Result<(), Error> {
    let (dx, dy) = src.spacing();
    let mut zb = [[U::ZERO; NX]; NY];
    for (row, from) in zb.iter_mut().zip(src.bed()) {
        for (z, &v) in row.iter_mut().zip(from) {
            *z = to(v);
        }
    }
    dst.reset(to(dx), to(dy), &zb)?;
    for (j, (row, solid)) in src.cells().iter().zip(src.solid()).enumerate() {
        for (i, (c, &s)) in row.iter().zip(solid).enumerate() {
            let cell = Cell {
                h: to(c.h),
                hu: to(c.hu),
                hv: to(c.hv),
            };
            // A solid cell is made dry first (reset made every cell fluid).
            if s {
                dst.set_solid(i, j, true)?;
            }
            dst.set(i, j, cell)?;
        }
    }
    dst.set_time(to(src.time()))
}

/// Steps `grid` [`STEPS`] times with Δt = `dt` (s) as one region, reported per cell update as
/// `NAME-SCALAR-step`; `Some(v0, v1)` (the volumes before and after, m³) if every step took Δt.
fn steps<C: Config, const NX: usize, const NY: usize>(
    name: &str,
    grid: &mut SceneGridIn<C::T, NX, NY>,
    model: &Model<C>,
    dt: f64,
    regions: &mut Regions,
) -> Option<(C::T, C::T)> {
    let dt = C::T::from_f64(dt);
    let v0 = grid.volume();
    let mut full = true;
    regions.close();
    for _ in 0..STEPS {
        match model.step(grid, dt) {
            Ok(r) => full &= r.dt == dt && r.retries == 0,
            Err(_) => return None,
        }
    }
    let k = regions.close();
    Regions::report(
        k,
        &[name, C::T::NAME, "step"],
        "cell-update",
        (STEPS * NX * NY) as u64,
    );
    full.then(|| (v0, grid.volume()))
}

/// Prints `dam NAME SCALAR volume V0 V1 BOUND` (m³) and returns whether |V1 − V0| ≤ BOUND.
fn volume_kept<T: Real + Bits>(name: &str, (v0, v1): (T, T), bound: f64) -> bool {
    Line::new("dam")
        .text(name)
        .text(T::NAME)
        .text("volume")
        .real(v0)
        .real(v1)
        .f64(bound)
        .end();
    (v1.to_f64() - v0.to_f64()).abs() <= bound
}

/// The largest |h − h_f32| over the cells (m).
fn largest_difference<U: Real, const NX: usize, const NY: usize>(
    a: &SceneGridIn<U, NX, NY>,
    b: &SceneGridIn<f32, NX, NY>,
) -> f64 {
    let mut worst = 0.0_f64;
    for (ra, rb) in a.cells().iter().zip(b.cells()) {
        for (ca, cb) in ra.iter().zip(rb) {
            worst = worst.max((ca.h.to_f64() - f64::from(cb.h)).abs());
        }
    }
    worst
}

/// The run of a scene in the scalar `U`: a fresh f32 grid `narrow` from `init`, converted into
/// `wide`, the model converted, [`STEPS`] steps measured; then `narrow` stepped alike as the
/// reference. `true` if every step took Δt, the volume stayed within `U`'s rounding bound and the
/// depths agree with f32's within [`AGREE`].
fn scene_in<U, C, const NX: usize, const NY: usize>(
    name: &str,
    init: fn(&mut SceneGridIn<f32, NX, NY>) -> Result<(), Error>,
    model: &Model<C>,
    dt: f64,
    (narrow, wide): (&mut SceneGridIn<f32, NX, NY>, &mut SceneGridIn<U, NX, NY>),
    regions: &mut Regions,
) -> bool
where
    U: Real + Bits,
    C: ModelIn<U>,
{
    let made = init(narrow)
        .and_then(|()| grid_in(narrow, wide))
        .and_then(|()| C::model_in(model));
    let Ok(model_u) = made else {
        Line::new("dam")
            .text(name)
            .text(U::NAME)
            .text("error")
            .end();
        return false;
    };
    let Some(volumes) = steps(name, wide, &model_u, dt, regions) else {
        Line::new("dam")
            .text(name)
            .text(U::NAME)
            .text("error")
            .end();
        return false;
    };
    // The reference: the same steps in f32 (not a region).
    let mut reference = true;
    let dt32 = dt as f32;
    for _ in 0..STEPS {
        reference &= model.step(narrow, dt32).is_ok_and(|r| r.dt == dt32);
    }
    let diff = largest_difference(wide, narrow);
    Line::new("dam")
        .text(name)
        .text(U::NAME)
        .text("largest_depth_difference_to_f32")
        .f64(diff)
        .f64(AGREE)
        .end();
    let bound = volume_bound::<U, NX, NY>(wide, volumes.0);
    volume_kept(name, volumes, bound) && reference && diff <= AGREE
}

/// The rounding bound of a walled scene's volume after [`STEPS`] steps (m³). In a float the
/// rounding is relative: (steps + cells) ε V0, as `qemu_demo`. In fixed point it is absolute
/// (ε = 2⁻³²): sums and differences are exact, and each product and quotient rounds to nearest
/// (ε/2). A cell's new depth is h⁰ + (Δt/2)(R⁰ + R¹), whose two rates are flux differences
/// divided by Δx and Δy (two roundings each, scaled by Δt/2 ≪ 1) and whose product rounds once:
/// well under 4 ε per cell update. The volume Σ h Δx Δy rounds twice more, so the bound is
/// 4 · steps · cells · ε Δx Δy + ε.
fn volume_bound<T: Real, const NX: usize, const NY: usize>(
    grid: &SceneGridIn<T, NX, NY>,
    v0: T,
) -> f64 {
    let cells = (NX * NY) as f64;
    let eps = T::EPSILON.to_f64();
    if T::NAME == Fx32::NAME {
        let (dx, dy) = grid.spacing();
        4.0 * STEPS as f64 * cells * eps * dx.to_f64() * dy.to_f64() + eps
    } else {
        (STEPS as f64 + cells) * eps * v0.to_f64()
    }
}

/// The f32 run of a scene: the module's grid and model, [`STEPS`] steps measured.
fn scene_f32<C: Config<T = f32>, const NX: usize, const NY: usize>(
    name: &str,
    init: fn(&mut SceneGridIn<f32, NX, NY>) -> Result<(), Error>,
    model: &Model<C>,
    dt: f64,
    grid: &mut SceneGridIn<f32, NX, NY>,
    regions: &mut Regions,
) -> bool {
    if init(grid).is_err() {
        Line::new("dam").text(name).text("f32").text("error").end();
        return false;
    }
    let Some(volumes) = steps(name, grid, model, dt, regions) else {
        Line::new("dam").text(name).text("f32").text("error").end();
        return false;
    };
    let bound = volume_bound::<f32, NX, NY>(grid, volumes.0);
    volume_kept(name, volumes, bound)
}

/// The grids of the runs, made at compile time in `.bss` (no copy of them on the stack; a blank
/// grid built at run time would be one): the f32 grid and one grid in each other scalar, which
/// the two scenes share (both are 32 × 16 cells with no dispersive or erodible storage,
/// [`SceneGridIn`]). About 22 KB + 2 × 44 KB of the 128 KiB of RAM.
static mut NARROW: SceneGridIn<f32, { water::NX }, { water::NY }> = Grid::blank();
static mut FIXED: SceneGridIn<Fx32, { water::NX }, { water::NY }> = Grid::blank();
static mut DOUBLE: SceneGridIn<f64, { water::NX }, { water::NY }> = Grid::blank();

#[cfg_attr(target_arch = "arm", cortex_m_rt::entry)]
#[cfg_attr(target_arch = "riscv32", riscv_rt::entry)]
fn main() -> ! {
    paint_stack();
    let mut regions = Regions::new();
    let ok_ops = ops::<f32>(&mut regions) & ops::<f64>(&mut regions) & ops::<Fx32>(&mut regions);
    let h64 = hump::<f64>(&mut regions);
    let h32 = hump::<f32>(&mut regions);
    let hfx = hump::<Fx32>(&mut regions);
    let ok_hump = match (h64, h32, hfx) {
        (Some(h64), Some(h32), Some(hfx)) => {
            let h64 = h64.to_f64();
            agrees_with_f64(h32, h64) & agrees_with_f64(hfx, h64)
        }
        _ => false,
    };
    // SAFETY: `main` runs once and is the only code that names the grids, so these are the one
    // reference to each.
    #[allow(unsafe_code)]
    let (g, fx, d) = unsafe {
        (
            &mut *core::ptr::addr_of_mut!(NARROW),
            &mut *core::ptr::addr_of_mut!(FIXED),
            &mut *core::ptr::addr_of_mut!(DOUBLE),
        )
    };
    let mut ok_scenes = true;
    match (water::model(), voellmy::model()) {
        (Ok(mw), Ok(mv)) => {
            let r = &mut regions;
            let (name, init, dt) = (water::NAME, water::init, WATER_DT);
            ok_scenes &= scene_f32(name, init, &mw, dt, g, r);
            ok_scenes &= scene_in(name, init, &mw, dt, (g, fx), r);
            ok_scenes &= scene_in(name, init, &mw, dt, (g, d), r);
            let (name, init, dt) = (voellmy::NAME, voellmy::init, VOELLMY_DT);
            ok_scenes &= scene_f32(name, init, &mv, dt, g, r);
            ok_scenes &= scene_in(name, init, &mv, dt, (g, fx), r);
            ok_scenes &= scene_in(name, init, &mv, dt, (g, d), r);
        }
        _ => {
            Line::new("dam error").end();
            ok_scenes = false;
        }
    }
    report_stack();
    // The grids leave little RAM: a stack that reached the end of the free RAM overflowed.
    let ok_stack = stack_high_water() < free_ram();
    exit(ok_ops && ok_hump && ok_scenes && ok_stack)
}

talus_firmware::panic_never_handler!(
    "\n\nERROR: a panic path survived optimisation in nofpu_costs (panic-never check)\n"
);
