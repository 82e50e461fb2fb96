//! The example's output: plain semihosting text by default (readable as QEMU prints it), defmt
//! frames with the `defmt` feature (decoded on the host with the ELF, e.g. `defmt-print`).

use talus_kernel::station::{Prediction, ReadingFlag, WarningLevel};

/// A number with `decimals` digits after the point, as text (no `core::fmt`: its float
/// formatting would be a large part of the flash).
#[cfg_attr(feature = "defmt", allow(dead_code))]
struct Decimal {
    buf: [u8; 24],
    len: usize,
}

#[cfg_attr(feature = "defmt", allow(dead_code))]
impl Decimal {
    fn new(v: f32, decimals: u32) -> Self {
        let mut d = Decimal {
            buf: [0; 24],
            len: 0,
        };
        if !v.is_finite() {
            d.push_all(b"nan");
            return d;
        }
        if v < 0.0 {
            d.push(b'-');
        }
        let scale = 10u64.pow(decimals);
        // Rounded to the last digit; |v| < 1e12 in this example (times, depths).
        let a = if v < 0.0 { -v } else { v };
        let n = (f64::from(a) * scale as f64 + 0.5) as u64;
        let (int, frac) = (n / scale, n % scale);
        let mut digits = [0u8; 20];
        let mut k = digits.len();
        let mut i = int;
        loop {
            k -= 1;
            if let Some(slot) = digits.get_mut(k) {
                *slot = b'0' + (i % 10) as u8;
            }
            i /= 10;
            if i == 0 || k == 0 {
                break;
            }
        }
        d.push_all(digits.get(k..).unwrap_or(&[]));
        if decimals > 0 {
            d.push(b'.');
            let mut p = scale / 10;
            while p > 0 {
                d.push(b'0' + ((frac / p) % 10) as u8);
                p /= 10;
            }
        }
        d
    }

    fn push(&mut self, c: u8) {
        if let Some(slot) = self.buf.get_mut(self.len) {
            *slot = c;
            self.len += 1;
        }
    }

    fn push_all(&mut self, s: &[u8]) {
        for &c in s {
            self.push(c);
        }
    }

    fn as_str(&self) -> &str {
        core::str::from_utf8(self.buf.get(..self.len).unwrap_or(&[])).unwrap_or("?")
    }
}

/// `reading K t T FLAG level LEVEL [arrival A peak P covered C steps N bits A P C]`, the last
/// three the forecast's numbers as IEEE bits for the host's comparison.
#[cfg(not(feature = "defmt"))]
pub fn reading(
    k: usize,
    t: f32,
    flag: ReadingFlag,
    level: WarningLevel,
    forecast: Option<&Prediction<f32>>,
) {
    let mut l = talus_firmware::Line::new("reading")
        .uint(k as u64)
        .text("t")
        .text(Decimal::new(t, 0).as_str())
        .text(flag.name())
        .text("level")
        .text(level.name());
    if let Some(p) = forecast {
        let arrival = p.arrival.map(|a| Decimal::new(a, 1));
        l = l
            .text("arrival")
            .text(arrival.as_ref().map_or("-", Decimal::as_str))
            .text("peak")
            .text(Decimal::new(p.peak_depth, 2).as_str())
            .text("covered")
            .text(Decimal::new(p.covered, 1).as_str())
            .text("steps")
            .uint(u64::from(p.steps))
            .text("bits")
            .f32(p.arrival.unwrap_or(-1.0))
            .f32(p.peak_depth)
            .f32(p.covered);
    }
    l.end();
}

/// `schedule budget N every K`: the forecast's step budget and how often it forecasts, for the
/// host's run of the same schedule.
pub fn schedule(budget: u32, every: usize) {
    #[cfg(not(feature = "defmt"))]
    talus_firmware::Line::new("schedule")
        .text("budget")
        .uint(u64::from(budget))
        .text("every")
        .uint(every as u64)
        .end();
    #[cfg(feature = "defmt")]
    defmt::info!("schedule budget {} every {}", budget, every);
}

/// The same as a defmt frame.
#[cfg(feature = "defmt")]
pub fn reading(
    k: usize,
    t: f32,
    flag: ReadingFlag,
    level: WarningLevel,
    forecast: Option<&Prediction<f32>>,
) {
    match forecast {
        Some(p) => defmt::info!(
            "reading {} t {} {=str} level {=str} arrival {} peak {} covered {} steps {}",
            k,
            t,
            flag.name(),
            level.name(),
            p.arrival.unwrap_or(-1.0),
            p.peak_depth,
            p.covered,
            p.steps
        ),
        None => defmt::info!(
            "reading {} t {} {=str} level {=str}",
            k,
            t,
            flag.name(),
            level.name()
        ),
    }
}

/// `region INDEX NAME PER 1`: the instructions up to the marker hit `index` are one `per` of
/// the region `name` (read by `scripts/measure-firmware`).
pub fn region(index: u32, name: &'static str, per: &'static str) {
    #[cfg(not(feature = "defmt"))]
    talus_firmware::Regions::report(index, &[name], per, 1);
    #[cfg(feature = "defmt")]
    defmt::info!("region {} {=str} {=str} 1", index, name, per);
}

/// `error K`: the station returned an error at reading `k`.
pub fn error(k: usize) {
    #[cfg(not(feature = "defmt"))]
    talus_firmware::Line::new("error").uint(k as u64).end();
    #[cfg(feature = "defmt")]
    defmt::error!("error at reading {}", k);
}

/// `stack_bytes N`: the peak stack (the painted high-water mark of kernel/firmware).
pub fn stack() {
    #[cfg(not(feature = "defmt"))]
    talus_firmware::report_stack();
    #[cfg(feature = "defmt")]
    defmt::info!("stack_bytes {}", talus_firmware::stack_high_water());
}

/// Prints the verdict and ends QEMU with exit code 0 if `ok`, 1 otherwise.
pub fn exit(ok: bool) -> ! {
    #[cfg(not(feature = "defmt"))]
    talus_firmware::exit(ok);
    #[cfg(feature = "defmt")]
    {
        defmt::info!("verdict {=str}", if ok { "pass" } else { "fail" });
        cortex_m_semihosting::debug::exit(if ok {
            cortex_m_semihosting::debug::EXIT_SUCCESS
        } else {
            cortex_m_semihosting::debug::EXIT_FAILURE
        });
        loop {
            cortex_m::asm::wfi();
        }
    }
}
