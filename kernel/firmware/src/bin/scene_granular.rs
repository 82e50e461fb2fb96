//! The exported scene `src/scenes/fw_granular_nh.rs`, the granular avalanche (MUSCL-minmod, HLLC, granular earth pressure, Coulomb friction, Boussinesq), as a firmware binary: the build
//! whose flash, RAM, stack and instructions per cell update `scripts/measure-firmware` reports.
//!
//! The module's types decide which parts of the kernel are compiled in. The panic handler is the
//! link-time check of `panic_never.rs`: the binary links only if no panic path survives.
#![no_std]
#![no_main]


#[rustfmt::skip]
#[allow(dead_code)] // the module is the whole scene; the binary uses what a step needs
#[allow(clippy::approx_constant)] // its radians are the scene's angles (0.5235988 is 30°), not π/6
#[path = "../scenes/fw_granular_nh.rs"]
mod scene;

/// Steps taken (each the scene's CFL step, at most its `dt_max`).
const STEPS: usize = 20;

talus_firmware::scene_main!(STEPS);

talus_firmware::panic_never_handler!(
    "\n\nERROR: a panic path survived optimisation in a firmware scene (panic-never check)\n"
);
