//! What the firmware binaries share: output over semihosting, the exit code, instruction-count
//! markers and the painted stack (the protocol of [`protocol`], shared with
//! `kernel/firmware-riscv`), and the runner of an exported scene.
//!
//! The binaries run under QEMU's `mps2-an386` machine (Cortex-M4F) with semihosting: what they
//! print reaches the host's standard output, and [`exit`] ends QEMU with exit code 0 or 1, which
//! is the verdict `scripts/check` reads.
//!
//! [`station_demo`] is the small monitoring station the link-time panic check runs.
#![no_std]

pub mod hump;
pub mod protocol;
pub mod station_demo;

pub use protocol::*;

use talus_kernel::fv::{
    ColumnStore, Config, ErodibleStore, Grid, Model, NhStore, Stop, unobserved,
};

/// What [`protocol`] needs of the Cortex-M4F: semihosting output and exit, the main stack
/// pointer.
mod hostio {
    use cortex_m_semihosting::{debug, hio};

    /// `bytes` to the host's standard output.
    pub fn write(bytes: &[u8]) {
        if let Ok(mut out) = hio::hstdout() {
            let _ = out.write_all(bytes);
        }
    }

    /// Ends QEMU: exit code 0 if `ok`, 1 otherwise (semihosting `SYS_EXIT`).
    pub fn exit(ok: bool) -> ! {
        debug::exit(if ok {
            debug::EXIT_SUCCESS
        } else {
            debug::EXIT_FAILURE
        });
        loop {
            cortex_m::asm::wfi();
        }
    }

    /// The main stack pointer.
    pub fn stack_pointer() -> u32 {
        cortex_m::register::msp::read()
    }
}

/// Advances an exported scene's grid with its model towards `t_end` (s) for at most `steps` of
/// its own CFL steps and prints what it did: `scene NAME`, `scene_steps N T_REACHED RETRIES`,
/// `scene_volume V0 V1` (the flow's volume plus the erodible bed's), `scene_bytes GRID SCRATCH` (the grid with its dispersive storage, and
/// that storage alone), `scene_stack_at_step_bytes N` (the stack in use where the steps begin:
/// the callers' frames) and the region of the steps, counted per cell update. `true` if every step succeeded and, with walls all round, the volume stayed within
/// its rounding bound (steps + cells) ε V0 of the start.
pub fn run_scene<C, S, B, W, const NX: usize, const NY: usize>(
    name: &str,
    grid: &mut Grid<f32, NX, NY, S, B, W>,
    model: &Model<C>,
    t_end: f32,
    steps: usize,
) -> bool
where
    C: Config<T = f32>,
    S: NhStore<f32>,
    B: ErodibleStore<f32>,
    W: ColumnStore<f32>,
{
    Line::new("scene").text(name).end();
    // The stack in use when stepping starts: the callers' frames.
    let entry = stack_in_use();
    // The flow's volume and what is left to erode: their sum is what the walls keep.
    let total = |g: &Grid<f32, NX, NY, S, B, W>| {
        let (dx, dy) = g.spacing();
        g.volume() + g.erodible().iter().fold(0.0, |a, &e| a + e) * dx * dy
    };
    let v0 = total(grid);
    let mut retries = 0u64;
    let mut regions = Regions::new();
    let count = |_: &Grid<f32, NX, NY, S, B, W>, r: &talus_kernel::fv::StepReport<f32>| {
        retries += u64::from(r.retries);
        unobserved(&(), r)
    };
    let done = model.advance_to(grid, t_end, steps as u64, count);
    let k = regions.close();
    let Ok(done) = done else {
        Line::new("scene_error").end();
        return false;
    };
    let taken = done.steps as usize;
    Regions::report(k, &[name, "step"], "cell-update", (taken * NX * NY) as u64);
    let v1 = total(grid);
    Line::new("scene_steps")
        .uint(taken as u64)
        .f32(done.t)
        .uint(retries)
        .end();
    Line::new("scene_volume").f32(v0).f32(v1).end();
    Line::new("scene_bytes")
        .uint(core::mem::size_of::<Grid<f32, NX, NY, S, B, W>>() as u64)
        .uint(core::mem::size_of::<S>() as u64)
        .end();
    Line::new("scene_stack_at_step_bytes")
        .uint(u64::from(entry))
        .end();
    let bound = ((taken + NX * NY) as f32) * f32::EPSILON * v0;
    matches!(done.stop, Stop::Budget | Stop::Reached) && (v1 - v0).abs() <= bound
}

/// The `main` of a scene binary: runs the exported module `scene` (in scope at the call site)
/// for `$steps` steps (or to its end time) through [`run_scene`] with the stack painted, and
/// exits with the verdict.
#[macro_export]
macro_rules! scene_main {
    ($steps:expr) => {
        /// The scene's grid, made at compile time in `.bss`: no copy of it on the stack.
        static mut GRID: scene::SceneGrid = scene::SceneGrid::blank();

        #[cortex_m_rt::entry]
        fn main() -> ! {
            $crate::paint_stack();
            // SAFETY: `main` runs once and is the only code that names GRID, so this is the one
            // reference to it.
            #[allow(unsafe_code)]
            let grid = unsafe { &mut *core::ptr::addr_of_mut!(GRID) };
            let mut run = || -> Result<bool, talus_kernel::Error> {
                scene::init(grid)?;
                let model = scene::model()?;
                Ok($crate::run_scene(
                    scene::NAME,
                    grid,
                    &model,
                    scene::T_END,
                    $steps,
                ))
            };
            let ok = run();
            $crate::report_stack();
            $crate::exit(ok == Ok(true))
        }
    };
}
