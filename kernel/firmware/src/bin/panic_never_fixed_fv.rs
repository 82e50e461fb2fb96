//! Link-time proof that no panic path survives in the kernel.
//!
//! The finite-volume step's public entry points are called here with inputs the optimiser
//! cannot see (`black_box`), in the fixed-point scalar `Fx32` (I32F32); `panic_never_fixed.rs`
//! the steady solvers'. The panic handler refers to a symbol that does not exist, so if any
//! panic path is still reachable after optimisation, the link fails with the message below. A
//! successful `cargo build --release` of this binary is the proof.
#![no_std]
#![no_main]

#[path = "../panic_paths.rs"]
mod panic_paths;
use panic_paths::exercise_fv;
use talus_kernel::scalar::Fx32;

#[cortex_m_rt::entry]
fn main() -> ! {
    exercise_fv::<Fx32>(20);
    loop {
        cortex_m::asm::wfi();
    }
}

talus_firmware::panic_never_handler!(
    "\n\nERROR: a panic path survived optimisation in the Talus kernel (panic-never check)\n"
);
