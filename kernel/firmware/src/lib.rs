//! What the firmware binaries share: output over semihosting, the exit code, instruction-count
//! markers and the painted stack.
//!
//! The binaries run under QEMU's `mps2-an386` machine (Cortex-M4F) with semihosting: what they
//! print reaches the host's standard output, and [`exit`] ends QEMU with exit code 0 or 1, which
//! is the verdict `scripts/check` reads. Numbers are printed as the hexadecimal bits of the IEEE
//! value (and integers in decimal), with no `core::fmt`: the float formatting machinery would be
//! most of a scene binary's flash, and the host compares bits anyway.
//!
//! Output lines have the form `key value...`; the host side (`tests/tests/firmware.rs`,
//! `scripts/measure-firmware`) reads them by key.
//!
//! [`station_demo`] is the small monitoring station the link-time panic check runs.
#![no_std]

pub mod station_demo;

use cortex_m_semihosting::{debug, hio};
use talus_kernel::fv::{Config, ErodibleStore, Grid, Model, NhStore, Stop, unobserved};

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
        if let Ok(mut out) = hio::hstdout() {
            let _ = out.write_all(self.buf.get(..self.len).unwrap_or(&[]));
        }
    }
}

/// A value of either float type, for [`Line::real`].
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

impl Line {
    /// Appends the bits of a float of either type.
    pub fn real<B: Bits>(self, v: B) -> Self {
        v.put(self)
    }
}

/// Ends QEMU: exit code 0 if `ok`, 1 otherwise (semihosting `SYS_EXIT`).
pub fn exit(ok: bool) -> ! {
    Line::new("verdict")
        .text(if ok { "pass" } else { "fail" })
        .end();
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}

/// Instruction-count marker: the QEMU plugin of `scripts/measure-firmware` prints the running
/// instruction count each time this function's first instruction executes. Its own cost is one
/// call and return (a few instructions), included in each delta.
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

unsafe extern "C" {
    // From cortex-m-rt's link.x: the end of .bss and the initial stack pointer (top of RAM).
    static mut __ebss: u32;
    static mut _stack_start: u32;
}

/// Fills the free RAM between the end of `.bss` and the current stack pointer (less 64 bytes of
/// margin for this function's own frame) with a pattern, for [`stack_high_water`].
#[inline(never)]
pub fn paint_stack() {
    let sp = cortex_m::register::msp::read();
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

/// Prints `stack_bytes N`, the painted high-water mark.
pub fn report_stack() {
    Line::new("stack_bytes")
        .uint(u64::from(stack_high_water()))
        .end();
}

/// Advances an exported scene's grid with its model towards `t_end` (s) for at most `steps` of
/// its own CFL steps and prints what it did: `scene NAME`, `scene_steps N T_REACHED RETRIES`,
/// `scene_volume V0 V1` (the flow's volume plus the erodible bed's), `scene_bytes GRID SCRATCH` (the grid with its dispersive storage, and
/// that storage alone), `scene_stack_at_step_bytes N` (the stack in use where the steps begin:
/// the callers' frames) and the region of the steps, counted per cell update. `true` if every step succeeded and, with walls all round, the volume stayed within
/// its rounding bound (steps + cells) ε V0 of the start.
pub fn run_scene<C, S, B, const NX: usize, const NY: usize>(
    name: &str,
    grid: &mut Grid<f32, NX, NY, S, B>,
    model: &Model<C>,
    t_end: f32,
    steps: usize,
) -> bool
where
    C: Config<T = f32>,
    S: NhStore<f32>,
    B: ErodibleStore<f32>,
{
    Line::new("scene").text(name).end();
    // The stack in use when stepping starts: the callers' frames.
    let top = core::ptr::addr_of_mut!(_stack_start) as u32;
    let entry = top.saturating_sub(cortex_m::register::msp::read());
    // The flow's volume and what is left to erode: their sum is what the walls keep.
    let total = |g: &Grid<f32, NX, NY, S, B>| {
        let (dx, dy) = g.spacing();
        g.volume() + g.erodible().iter().fold(0.0, |a, &e| a + e) * dx * dy
    };
    let v0 = total(grid);
    let mut retries = 0u64;
    let mut regions = Regions::new();
    let count = |_: &Grid<f32, NX, NY, S, B>, r: &talus_kernel::fv::StepReport<f32>| {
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
        .uint(core::mem::size_of::<Grid<f32, NX, NY, S, B>>() as u64)
        .uint(core::mem::size_of::<S>() as u64)
        .end();
    Line::new("scene_stack_at_step_bytes")
        .uint(u64::from(entry))
        .end();
    let bound = ((taken + NX * NY) as f32) * f32::EPSILON * v0;
    matches!(done.stop, Stop::Budget | Stop::Reached) && (v1 - v0).abs() <= bound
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
