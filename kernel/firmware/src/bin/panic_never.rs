//! Link-time proof that no panic path survives in the kernel.
//!
//! Every public entry point of the kernel is called here with inputs the optimiser cannot see
//! (`black_box`), in f32 and f64, plus the station loop and its fault injector
//! (`talus_firmware::station_demo`; fixed point: `panic_never_fixed.rs`, which would not fit the
//! same flash). The panic handler refers to a symbol that does not exist, so if any panic path
//! is still reachable after optimisation, the link fails with the message below.
//! A successful `cargo build --release` of this binary is the proof.
#![no_std]
#![no_main]

#[path = "../panic_paths.rs"]
mod panic_paths;
use core::hint::black_box;
use panic_paths::{exercise, exercise_fv, exercise_nh_granular, sink};
use talus_firmware::station_demo;

#[cortex_m_rt::entry]
fn main() -> ! {
    exercise::<f32>(0);
    exercise::<f64>(8);
    exercise_fv::<f32>(4);
    exercise_fv::<f64>(12);
    exercise_nh_granular::<f32>(30);
    exercise_nh_granular::<f64>(31);
    let readings: [[f32; 3]; 4] = black_box([
        [0.0, 0.2, 1.0],
        [10.0, 0.5, f32::NAN],
        [5.0, -1.0, 2.0],
        [20.0, 1.0, 3.0],
    ]);
    sink(
        28,
        match station_demo::station_demo_entry(&readings) {
            Ok(level) => level as u8 as f64,
            Err(_) => -1.0,
        },
    );
    // The same station behind the fault injector, every kind of fault at a hidden rate.
    let faulted = station_demo::station_fault_demo_entry(
        &readings,
        black_box(0x2545_f491),
        black_box(250),
        black_box(42.0),
        black_box(15.0),
    );
    sink(
        29,
        match faulted {
            Ok((level, faults)) => level as u8 as f64 + 4.0 * faults as f64,
            Err(_) => -1.0,
        },
    );
    loop {
        cortex_m::asm::wfi();
    }
}

talus_firmware::panic_never_handler!(
    "\n\nERROR: a panic path survived optimisation in the Talus kernel (panic-never check)\n"
);
