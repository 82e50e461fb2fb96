//! Link-time proof that no panic path survives in the kernel.
//!
//! The steady solvers' public entry points are called here with inputs the optimiser cannot see
//! (`black_box`), in the fixed-point scalar `Fx32` (I32F32); `panic_never_fixed_fv.rs` the
//! finite-volume step's (each binary of its own: in fixed point the two together fill the
//! part's 1 MiB flash). The panic handler refers to a symbol that does not exist, so if any
//! panic path is still reachable after optimisation, the link fails with the message below. A
//! successful `cargo build --release` of this binary is the proof.
#![no_std]
#![no_main]

#[path = "../panic_paths.rs"]
mod panic_paths;
use panic_paths::exercise;
use talus_kernel::scalar::Fx32;

#[cortex_m_rt::entry]
fn main() -> ! {
    exercise::<Fx32>(16);
    loop {
        cortex_m::asm::wfi();
    }
}

talus_firmware::panic_never_handler!(
    "\n\nERROR: a panic path survived optimisation in the Talus kernel (panic-never check)\n"
);
