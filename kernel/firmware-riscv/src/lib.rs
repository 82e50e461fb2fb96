//! The Talus kernel on a core without an FPU: RV32IMAC under QEMU's `virt` machine
//! (`qemu-system-riscv32`, semihosting), where f32 and f64 are soft float and the kernel's
//! fixed-point scalar `Fx32` is integer arithmetic.
//!
//! The output protocol is `kernel/firmware`'s ([`protocol`], the same file): the binaries print
//! the same `region` lines as the Cortex-M4F builds, `scripts/measure-firmware` counts their
//! instructions with the same QEMU plugin, and [`exit`] ends QEMU with the binary's verdict as
//! its exit code. The binary `nofpu_costs` (`kernel/firmware/src/bin/nofpu_costs.rs`, compiled
//! for both targets) measures what an ODE step and a cell update cost in each scalar.
#![no_std]

#[path = "../../firmware/src/hump.rs"]
pub mod hump;
#[path = "../../firmware/src/protocol.rs"]
pub mod protocol;

pub use protocol::*;

/// What [`protocol`] needs of the RV32 core: semihosting output and exit, the stack pointer.
mod hostio {
    /// `bytes` to the host's standard output.
    pub fn write(bytes: &[u8]) {
        if let Ok(mut out) = semihosting::io::stdout() {
            let _ = semihosting::io::Write::write_all(&mut out, bytes);
        }
    }

    /// Ends QEMU: exit code 0 if `ok`, 1 otherwise (semihosting `SYS_EXIT`).
    pub fn exit(ok: bool) -> ! {
        semihosting::process::exit(if ok { 0 } else { 1 })
    }

    /// The stack pointer.
    pub fn stack_pointer() -> u32 {
        let sp: u32;
        // SAFETY: reads a register into a local; no memory is touched.
        #[allow(unsafe_code)]
        unsafe {
            core::arch::asm!("mv {}, sp", out(reg) sp, options(nomem, nostack, preserves_flags));
        }
        sp
    }
}
