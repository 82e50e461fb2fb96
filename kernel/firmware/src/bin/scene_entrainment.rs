//! The exported scene `src/scenes/fw_entrainment.rs`, the Voellmy avalanche entraining its snow cover (MUSCL-minmod, HLLC, K = 1, Voellmy friction, entrainment, hydrostatic), as a firmware binary: the build
//! whose flash, RAM, stack and instructions per cell update `scripts/measure-firmware` reports.
//!
//! The module's types decide which parts of the kernel are compiled in. The panic handler is the
//! link-time check of `panic_never.rs`: the binary links only if no panic path survives.
#![no_std]
#![no_main]


#[rustfmt::skip]
#[allow(dead_code)] // the module is the whole scene; the binary uses what a step needs
#[path = "../scenes/fw_entrainment.rs"]
mod scene;

/// Steps taken (each the scene's CFL step, at most its `dt_max`).
const STEPS: usize = 20;

talus_firmware::scene_main!(STEPS);

talus_firmware::panic_never_handler!(
    "\n\nERROR: a panic path survived optimisation in a firmware scene (panic-never check)\n"
);
