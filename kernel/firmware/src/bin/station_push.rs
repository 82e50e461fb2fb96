//! The example torrent's station (`tests/data/station/`: 2 km of channel at 15°, 10° and 6°, a
//! Coulomb debris flow, a road 1.5 km below the gauge) at two channel resolutions, exported by
//! `talus export-station` from `kernel/firmware/stations/torrent-*.toml` (100 and 200 cells of
//! 20 m and 10 m) with a 10-minute
//! forecast, fed the example readings (one every 10 s). `scripts/measure-firmware` counts the
//! instructions of `Station::route` (routing the channel 10 s to a reading), of
//! `Station::forecast` (the 600 s forecast from it) and of whole `Station::push`es (both). The
//! binary prints each prediction (`station NX K level arrival peak covered steps`), which the
//! host compares bit for bit with the same module run on the host
//! (`tests/tests/station_export.rs`).
#![no_std]
#![no_main]

use talus_firmware::{Line, Regions, exit, paint_stack, report_stack};
use talus_kernel::Error;
use talus_kernel::station::WarningLevel;

#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../stations/torrent_100.rs"]
mod torrent_100;
#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../stations/torrent_200.rs"]
mod torrent_200;

/// The warning level as a number: 0 none, 1 watch, 2 warning, 3 alarm.
fn level(l: WarningLevel) -> u64 {
    match l {
        WarningLevel::None => 0,
        WarningLevel::Watch => 1,
        WarningLevel::Warning => 2,
        WarningLevel::Alarm => 3,
    }
}

/// The reading whose routing and forecast are measured: t = 80 s, the surge rising at the
/// gauge (the readings before it are routed unmeasured); the three after it are measured as
/// whole pushes.
pub const MEASURED: usize = 8;

/// Pushes measured after [`MEASURED`].
pub const PUSHES: usize = 3;

/// Prints a prediction as `station NX K level arrival peak covered steps`.
fn print(nx: usize, k: usize, p: &talus_kernel::station::Prediction<f32>) {
    Line::new("station")
        .uint(nx as u64)
        .uint(k as u64)
        .uint(level(p.level))
        .f32(p.arrival.unwrap_or(-1.0))
        .f32(p.peak_depth)
        .f32(p.covered)
        .uint(u64::from(p.steps))
        .end();
}

/// Routes a station module's readings up to [`MEASURED`], then measures the routing to it
/// (`route`), the forecast from it (`forecast`) and the [`PUSHES`] pushes after it (`push`),
/// each a region of its own, and prints each prediction; `true` if every forecast covered its
/// horizon.
macro_rules! measure {
    ($m:ident, $regions:expr) => {{
        let regions: &mut Regions = $regions;
        let mut run = || -> Result<bool, Error> {
            let mut st = $m::station()?;
            let horizon = $m::forecast()?.horizon();
            let readings = &$m::READINGS;
            for r in readings.iter().take(MEASURED) {
                st.route(*r)?;
            }
            let Some(&r) = readings.get(MEASURED) else {
                return Ok(false);
            };
            regions.close();
            st.route(r)?;
            let at = regions.close();
            Regions::report(at, &["route", stringify!($m)], "push", 1);
            regions.close();
            let p = st.forecast()?;
            let at = regions.close();
            Regions::report(at, &["forecast", stringify!($m)], "push", 1);
            let mut covered = p.is_some_and(|p| p.covered == horizon);
            if let Some(p) = p {
                print($m::NX, MEASURED, &p);
            }
            for (k, r) in readings.iter().enumerate().skip(MEASURED + 1).take(PUSHES) {
                regions.close();
                let up = st.push(*r)?;
                let at = regions.close();
                Regions::report(at, &["push", stringify!($m)], "push", 1);
                if let Some(p) = up.prediction {
                    covered &= p.covered == horizon;
                    print($m::NX, k, &p);
                }
            }
            Ok(covered)
        };
        match run() {
            Ok(ok) => ok,
            Err(_) => {
                Line::new("station error").uint($m::NX as u64).end();
                false
            }
        }
    }};
}

/// Each resolution in a function of its own, so that one station at a time is on the stack.
#[inline(never)]
fn measure_100(regions: &mut Regions) -> bool {
    measure!(torrent_100, regions)
}

/// The 200-cell station ([`measure_100`]).
#[inline(never)]
fn measure_200(regions: &mut Regions) -> bool {
    measure!(torrent_200, regions)
}

#[cortex_m_rt::entry]
fn main() -> ! {
    paint_stack();
    let mut regions = Regions::new();
    let a = measure_100(&mut regions);
    let b = measure_200(&mut regions);
    report_stack();
    exit(a && b)
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    exit(false)
}
