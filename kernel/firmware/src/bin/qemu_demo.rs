//! The kernel on a Cortex-M4F under QEMU (`mps2-an386`, semihosting): the paper's hump ODE and a
//! small 2-D scene, printed as bits for the host to compare (`tests/tests/firmware.rs`).
//!
//! * The Sivakumaran et al. (1983) hump of Figure 6, eqs. (74)-(75), solved by shooting with
//!   Dormand-Prince 5(4) in f64 (soft float on the M4F) and in f32 (its FPU), with the host's
//!   default tolerances of `talus hump` (rtol 1e-12 / 1e-6, atol rtol/100) on [-0.5, 0.5] m at
//!   21 points. One RK4 shot from the converged upstream depth measures the cost of an ODE step.
//! * The exported scene `fw-water-dam` (`src/scenes/fw_water_dam.rs`): a first-order HLL dam
//!   break of water, 32 × 16 cells, stepped [`STEPS`] times with the fixed Δt [`DT`].
//!
//! The firmware's own verdict (the QEMU exit code): every solve succeeds, the shooting bracket
//! closes to a few ulps, and the walled dam break conserves its volume to f32 round-off. The
//! host test then checks every printed number against the same problem computed on the host.
#![no_std]
#![no_main]

use talus_firmware::hump::{self, POINTS, RK4_STEP, X_END, X_START};
use talus_firmware::{Bits, Line, Regions, exit, paint_stack, report_stack};
use talus_kernel::Real;
use talus_kernel::ode::{DormandPrince, Rk4};
use talus_kernel::steady::{HumpPoint, Shooting};

#[rustfmt::skip]
#[allow(dead_code)] // the module is the whole scene; the demo steps it with Δt of its own
#[path = "../scenes/fw_water_dam.rs"]
mod scene;


/// Fixed-step run of the 2-D scene: steps and Δt (s), below the CFL limit of the dam break
/// (c = (g h)^½ ≈ 4.4 m/s at h = 2 m, Δx = 0.1 m: CFL 0.45 allows about 5e-3 s).
const STEPS: usize = 40;
const DT: f32 = 2.5e-3;

/// Solves the hump in the scalar `T` and prints `hump NAME key value` lines; `true` if the solve
/// succeeded and its bracket closed.
fn hump<T: Real + Bits>(rtol: f64, regions: &mut Regions) -> bool {
    let f = T::from_f64;
    let line = |key: &str| Line::new("hump").text(T::NAME).text(key);
    let problem = hump::problem::<T>();
    let Ok(problem) = problem else {
        line("error").end();
        return false;
    };
    let xs = hump::abscissae::<T>();
    line("inputs")
        .f64(X_START)
        .f64(X_END)
        .uint(POINTS as u64)
        .f64(rtol)
        .f64(RK4_STEP)
        .end();
    let mut out = [HumpPoint::<T>::default(); POINTS];
    let method = DormandPrince::new(f(rtol), f(rtol / 100.0));
    regions.close();
    let sol = problem.solve_boussinesq(&method, &Shooting::default(), &xs, &mut out);
    let solve = regions.close();
    let Ok(sol) = sol else {
        line("error").end();
        return false;
    };
    Regions::report(
        solve,
        &["hump", T::NAME, "dopri-solve"],
        "evaluation",
        sol.evaluations,
    );
    line("upstream_depth").real(sol.upstream_depth).end();
    line("residual").real(sol.residual).end();
    line("crest_depth").real(sol.crest.h).end();
    line("crest_pb").real(sol.crest.pb).end();
    line("crest_eta").real(sol.crest.eta).end();
    line("x_valid").real(sol.x_valid).end();
    line("shots").uint(sol.shots.len() as u64).end();
    line("evaluations").uint(sol.evaluations).end();
    line("valid").uint(sol.valid as u64).end();
    for (i, p) in out.iter().take(sol.valid).enumerate() {
        line("h").uint(i as u64).real(p.h).end();
    }
    // One RK4 shot from the converged depth: (evaluations − 1)/4 steps (one evaluation at the
    // start, four per step).
    regions.close();
    let shot = problem.shoot(
        &Rk4::new(f(RK4_STEP)),
        &Shooting::default(),
        sol.upstream_depth,
    );
    let rk4 = regions.close();
    if let Ok((s, evaluations)) = shot {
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
    }
    // A bracket of a few ulps of h0: the shooting converged to the scalar's precision.
    let ulps = sol.residual / (T::EPSILON * sol.upstream_depth);
    shot.is_ok() && sol.valid > POINTS / 2 && ulps <= f(8.0)
}

/// Steps the exported scene and prints its depths; `true` if every step took Δt and the volume
/// stayed within round-off of the start (walls all round).
fn dam_break(regions: &mut Regions, grid: &mut scene::SceneGrid) -> bool {
    let (Ok(()), Ok(model)) = (scene::init(grid), scene::model()) else {
        Line::new("dam error").end();
        return false;
    };
    let v0 = grid.volume();
    let mut full = true;
    regions.close();
    for _ in 0..STEPS {
        match model.step(grid, DT) {
            Ok(r) => full &= r.dt == DT && r.retries == 0,
            Err(_) => {
                Line::new("dam error").end();
                return false;
            }
        }
    }
    let steps = regions.close();
    Regions::report(
        steps,
        &[scene::NAME, "step"],
        "cell-update",
        (STEPS * scene::NX * scene::NY) as u64,
    );
    let v1 = grid.volume();
    Line::new("dam steps").uint(STEPS as u64).f32(DT).end();
    Line::new("dam volume").f32(v0).f32(v1).end();
    for (j, row) in grid.cells().iter().enumerate() {
        let mut l = Line::new("dam h").uint(j as u64);
        for c in row.iter() {
            l = l.f32(c.h);
        }
        l.end();
    }
    // Walls all round: the volume changes by rounding only, (steps + cells) ε32 V at most.
    let bound = ((STEPS + scene::NX * scene::NY) as f32) * f32::EPSILON * v0;
    full && (v1 - v0).abs() <= bound
}

/// The dam break's grid, made at compile time in `.bss`: no copy of it on the stack.
static mut GRID: scene::SceneGrid = scene::SceneGrid::blank();

#[cortex_m_rt::entry]
fn main() -> ! {
    paint_stack();
    let mut regions = Regions::new();
    let ok64 = hump::<f64>(1e-12, &mut regions);
    let ok32 = hump::<f32>(1e-6, &mut regions);
    // SAFETY: `main` runs once and is the only code that names GRID, so this is the one
    // reference to it.
    #[allow(unsafe_code)]
    let grid = unsafe { &mut *core::ptr::addr_of_mut!(GRID) };
    let ok2d = dam_break(&mut regions, grid);
    report_stack();
    exit(ok64 && ok32 && ok2d)
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    exit(false)
}
