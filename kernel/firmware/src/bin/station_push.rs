//! The example torrent's station (`tests/data/station/`: 2 km of channel at 15°, 10° and 6°, a
//! Coulomb debris flow, a road 1.5 km below the gauge) at three channel resolutions, exported by
//! `talus export-station` from `kernel/firmware/stations/torrent-*.toml` with a 10-minute
//! forecast, fed the example readings (one every 10 s). `scripts/measure-firmware` counts the
//! instructions of every `Station::push`: `push` is routing to the reading plus the 600 s
//! forecast; `route` is the same push on a station whose forecast looks 1 ms ahead (one step),
//! so push − route is the forecast. The binary prints each reading's warning level and
//! prediction (`station NX K level arrival peak covered steps`), which the host compares with
//! the same module run on the host and with `talus replay` (`tests/tests/station_export.rs`).
#![no_std]
#![no_main]

use talus_firmware::{Line, Regions, exit, paint_stack, report_stack};
use talus_kernel::Error;
use talus_kernel::station::{Forecast, InflowForecast, Station, WarningLevel};

#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../stations/torrent_100.rs"]
mod torrent_100;
#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../stations/torrent_200.rs"]
mod torrent_200;
#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../stations/torrent_400.rs"]
mod torrent_400;

/// The warning level as a number: 0 none, 1 watch, 2 warning, 3 alarm.
fn level(l: WarningLevel) -> u64 {
    match l {
        WarningLevel::None => 0,
        WarningLevel::Watch => 1,
        WarningLevel::Warning => 2,
        WarningLevel::Alarm => 3,
    }
}

/// Feeds every reading of a station module to its station (`push`) and to the same station
/// with a 1 ms forecast (`route`), each push a region of its own; prints each prediction.
macro_rules! measure {
    ($m:ident, $regions:expr) => {{
        let regions: &mut Regions = $regions;
        let run = || -> Result<bool, Error> {
            let mut full = $m::station()?;
            let quick = Forecast::new(1e-3, $m::forecast()?.max_steps(), InflowForecast::Hold)?;
            let mut route: $m::SiteStation = Station::new(
                &$m::channel()?,
                $m::model()?,
                $m::gauge()?,
                quick,
                $m::thresholds()?,
                $m::DENSITY,
            )?;
            let nx = $m::NX as u64;
            let mut covered = true;
            for (k, r) in $m::READINGS.iter().enumerate() {
                regions.close();
                let up = full.push(*r)?;
                let at = regions.close();
                Regions::report(at, &["push", stringify!($m)], "push", 1);
                regions.close();
                route.push(*r)?;
                let at = regions.close();
                Regions::report(at, &["route", stringify!($m)], "push", 1);
                if let Some(p) = up.prediction {
                    covered &= p.covered == $m::forecast()?.horizon();
                    Line::new("station")
                        .uint(nx)
                        .uint(k as u64)
                        .uint(level(p.level))
                        .f32(p.arrival.unwrap_or(-1.0))
                        .f32(p.peak_depth)
                        .f32(p.covered)
                        .uint(u64::from(p.steps))
                        .end();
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

#[cortex_m_rt::entry]
fn main() -> ! {
    paint_stack();
    let mut regions = Regions::new();
    let a = measure!(torrent_100, &mut regions);
    let b = measure!(torrent_200, &mut regions);
    let c = measure!(torrent_400, &mut regions);
    report_stack();
    exit(a && b && c)
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    exit(false)
}
