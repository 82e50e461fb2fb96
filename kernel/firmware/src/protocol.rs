//! The firmware's output protocol, the same on every target: output lines, the verdict and exit
//! code, instruction-count markers and measured regions, and the painted stack.
//!
//! Both firmware crates (`kernel/firmware` for the Cortex-M4F, `kernel/firmware-riscv` for
//! RV32IMAC) include this file as a module (`#[path]`), so that one copy of the protocol serves
//! both; the including crate's root provides what is specific to the target in a module
//! `hostio`:
//!
//! * `write(bytes: &[u8])`: the bytes to the host's standard output (semihosting);
//! * `exit(ok: bool) -> !`: ends QEMU with exit code 0 if `ok`, 1 otherwise (semihosting);
//! * `stack_pointer() -> u32`: the current stack pointer.
//!
//! Numbers are printed as the hexadecimal bits of the value (and integers in decimal), with no
//! `core::fmt`: the float formatting machinery would be most of a scene binary's flash, and the
//! host compares bits anyway. Output lines have the form `key value...`; the host side
//! (`tests/tests/firmware.rs`, `scripts/measure-firmware`) reads them by key.

use talus_kernel::scalar::Fx32;

/// One output line under construction, written with [`Line::end`].
pub struct Line {
    buf: [u8; 512],
    len: usize,
}

impl Line {
    /// A line starting with `key`.
    pub fn new(key: &str) -> Self {
        let mut l = Line {
            buf: [0; 512],
            len: 0,
        };
        l.bytes(key.as_bytes());
        l
    }

    fn bytes(&mut self, b: &[u8]) {
        for &c in b {
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = c;
                self.len += 1;
            }
        }
    }

    /// Appends ` text`.
    pub fn text(mut self, s: &str) -> Self {
        self.bytes(b" ");
        self.bytes(s.as_bytes());
        self
    }

    /// Appends ` n` in decimal.
    pub fn uint(mut self, n: u64) -> Self {
        let mut digits = [0u8; 20];
        let mut k = digits.len();
        let mut v = n;
        loop {
            k -= 1;
            if let Some(d) = digits.get_mut(k) {
                *d = b'0' + (v % 10) as u8;
            }
            v /= 10;
            if v == 0 || k == 0 {
                break;
            }
        }
        self.bytes(b" ");
        self.bytes(digits.get(k..).unwrap_or(&[]));
        self
    }

    fn hex(mut self, bits: u64, nibbles: u32) -> Self {
        self.bytes(b" 0x");
        for k in (0..nibbles).rev() {
            let d = ((bits >> (4 * k)) & 0xf) as u8;
            self.bytes(&[if d < 10 { b'0' + d } else { b'a' + d - 10 }]);
        }
        self
    }

    /// Appends the bits of an `f64` as ` 0x` and 16 hexadecimal digits.
    pub fn f64(self, v: f64) -> Self {
        self.hex(v.to_bits(), 16)
    }

    /// Appends the bits of an `f32` as ` 0x` and 8 hexadecimal digits.
    pub fn f32(self, v: f32) -> Self {
        self.hex(u64::from(v.to_bits()), 8)
    }

    /// Writes the line and a newline to the host's standard output.
    pub fn end(mut self) {
        self.bytes(b"\n");
        crate::hostio::write(self.buf.get(..self.len).unwrap_or(&[]));
    }
}

/// A value of one of the kernel's scalars (f32, f64, the fixed-point `Fx32`), for [`Line::real`].
pub trait Bits: Copy {
    /// Appends the value's bits to `line`.
    fn put(self, line: Line) -> Line;
}

impl Bits for f32 {
    fn put(self, line: Line) -> Line {
        line.f32(self)
    }
}

impl Bits for f64 {
    fn put(self, line: Line) -> Line {
        line.f64(self)
    }
}

/// The two's-complement bits of the I32F32 value, as ` 0x` and 16 hexadecimal digits.
impl Bits for Fx32 {
    fn put(self, line: Line) -> Line {
        line.hex(self.to_bits() as u64, 16)
    }
}

impl Line {
    /// Appends the bits of a value of any of the scalars.
    pub fn real<B: Bits>(self, v: B) -> Self {
        v.put(self)
    }
}

/// Prints `verdict pass` or `verdict fail` and ends QEMU: exit code 0 if `ok`, 1 otherwise
/// (semihosting `SYS_EXIT`).
pub fn exit(ok: bool) -> ! {
    Line::new("verdict")
        .text(if ok { "pass" } else { "fail" })
        .end();
    crate::hostio::exit(ok)
}

/// Instruction-count marker: the QEMU plugin of `scripts/measure-firmware` prints the running
/// instruction count each time this function's first instruction executes. Its own cost is one
/// call and return (a few instructions), included in each delta.
// The symbol's fixed name is how the measuring script finds its address.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn bench_marker(id: u32) {
    core::hint::black_box(id);
}

/// Measured regions: each [`Regions::close`] hits the marker, and the instructions between two
/// hits are a region, numbered by the closing hit (from 1). [`Regions::report`] names a region
/// and what its count is divided by, so that the measuring script needs no knowledge of the
/// binary.
pub struct Regions {
    hits: u32,
}

impl Default for Regions {
    fn default() -> Self {
        Self::new()
    }
}

impl Regions {
    /// Opens the first region (marker hit 0).
    pub fn new() -> Self {
        bench_marker(0);
        Regions { hits: 1 }
    }

    /// Closes the region opened by the previous marker and names it; returns the hit index.
    pub fn close(&mut self) -> u32 {
        bench_marker(self.hits);
        self.hits += 1;
        self.hits - 1
    }

    /// Prints `region INDEX NAME PER UNITS` for a closed region: NAME is the words of `name`
    /// joined by `-`, PER what the region's instructions are counted per, UNITS how many.
    pub fn report(index: u32, name: &[&str], per: &str, units: u64) {
        let mut l = Line::new("region").uint(u64::from(index)).text("");
        for (k, w) in name.iter().enumerate() {
            if k > 0 {
                l.bytes(b"-");
            }
            l.bytes(w.as_bytes());
        }
        l.text(per).uint(units).end();
    }
}

const PAINT: u32 = 0xDEAD_BEEF;

#[allow(unsafe_code)]
unsafe extern "C" {
    // From the runtime's link.x (cortex-m-rt's and riscv-rt's name them alike): the end of .bss
    // and the initial stack pointer (top of RAM).
    static mut __ebss: u32;
    static mut _stack_start: u32;
}

/// Fills the free RAM between the end of `.bss` and the current stack pointer (less 64 bytes of
/// margin for this function's own frame) with a pattern, for [`stack_high_water`].
#[inline(never)]
pub fn paint_stack() {
    let sp = crate::hostio::stack_pointer();
    let mut p = core::ptr::addr_of_mut!(__ebss);
    // SAFETY: the words from __ebss up to sp - 64 are free RAM below the live stack.
    #[allow(unsafe_code)]
    unsafe {
        while (p as u32) < sp.saturating_sub(64) {
            p.write_volatile(PAINT);
            p = p.add(1);
        }
    }
}

/// The peak stack use since [`paint_stack`] (bytes): from the top of RAM down to the lowest word
/// whose pattern was overwritten.
pub fn stack_high_water() -> u32 {
    let top = core::ptr::addr_of_mut!(_stack_start) as u32;
    let mut p = core::ptr::addr_of_mut!(__ebss) as *const u32;
    // SAFETY: reads between __ebss and the top of RAM; the loop stops at the first overwritten
    // word, at the latest at the live stack.
    #[allow(unsafe_code)]
    unsafe {
        while (p as u32) < top && p.read_volatile() == PAINT {
            p = p.add(1);
        }
    }
    top - p as u32
}

/// The RAM the stack can use (bytes): from the end of `.bss` to the top of RAM. A
/// [`stack_high_water`] of all of it means the stack overflowed into the statics.
pub fn free_ram() -> u32 {
    let top = core::ptr::addr_of_mut!(_stack_start) as u32;
    top.saturating_sub(core::ptr::addr_of_mut!(__ebss) as u32)
}

/// The stack in use now (bytes): from the top of RAM down to the stack pointer.
pub fn stack_in_use() -> u32 {
    let top = core::ptr::addr_of_mut!(_stack_start) as u32;
    top.saturating_sub(crate::hostio::stack_pointer())
}

/// Prints `stack_bytes N`, the painted high-water mark.
pub fn report_stack() {
    Line::new("stack_bytes")
        .uint(u64::from(stack_high_water()))
        .end();
}

/// The link-time panic check as a binary's panic handler: the handler calls a function that
/// exists nowhere, named by `$what`, so the binary links only if the optimiser removed every path
/// to it (no panic path survives).
#[macro_export]
macro_rules! panic_never_handler {
    ($what:literal) => {
        #[panic_handler]
        fn panic(_: &core::panic::PanicInfo) -> ! {
            unsafe extern "Rust" {
                #[link_name = $what]
                fn panic_path_survived() -> !;
            }
            #[allow(unsafe_code)]
            unsafe {
                panic_path_survived()
            }
        }
    };
}
