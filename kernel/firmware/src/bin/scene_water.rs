//! The exported scene `src/scenes/fw_water_dam.rs`, the water dam break (first order, HLL, hydrostatic), as a firmware binary: the build
//! whose flash, RAM, stack and instructions per cell update `scripts/measure-firmware` reports.
//!
//! The module's types decide which parts of the kernel are compiled in. The panic handler is the
//! link-time check of `panic_never.rs`: the binary links only if no panic path survives.
#![no_std]
#![no_main]

use talus_firmware::{exit, paint_stack, report_stack, run_scene};

#[rustfmt::skip]
#[allow(dead_code)] // the module is the whole scene; the binary uses what a step needs
#[path = "../scenes/fw_water_dam.rs"]
mod scene;

/// Steps taken (each the scene's CFL step, at most its `dt_max`).
const STEPS: usize = 20;

#[cortex_m_rt::entry]
fn main() -> ! {
    paint_stack();
    let run = || -> Result<bool, talus_kernel::Error> {
        let mut grid = scene::grid()?;
        let mut scratch = scene::scratch();
        Ok(run_scene(
            scene::NAME,
            &mut grid,
            &scene::scheme()?,
            &scene::physics()?,
            &scene::dispersion()?,
            &mut scratch,
            &scene::boundaries()?,
            STEPS,
            scene::DT_MAX,
        ))
    };
    let ok = run();
    report_stack();
    exit(ok == Ok(true))
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    unsafe extern "Rust" {
        #[link_name = "\n\nERROR: a panic path survived optimisation in a firmware scene (panic-never check)\n"]
        fn panic_path_survived() -> !;
    }
    #[allow(unsafe_code)]
    unsafe {
        panic_path_survived()
    }
}
