//! The example torrent's station (`tests/data/station/`: 2 km of channel at 15°, 10° and 6°, a
//! Coulomb debris flow, a road 1.5 km below the gauge) at two channel resolutions, exported by
//! `talus export-station` from `kernel/firmware/stations/torrent-*.toml` (100 and 200 cells of
//! 20 m and 10 m) with a 10-minute
//! forecast, fed the example readings (one every 10 s). `scripts/measure-firmware` counts the
//! instructions of `Station::route` (routing the channel 10 s to a reading) and of a whole
//! `Station::push` (routing to the next reading and the 600 s forecast from it) at the surge. The
//! binary prints the prediction (`station NX K level arrival peak covered steps`), which the host
//! compares bit for bit with the same module run on the host (`tests/tests/station_export.rs`).
#![no_std]
#![no_main]

use talus_firmware::{Line, Regions, exit, paint_stack, report_stack};
use talus_kernel::Error;

#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../stations/torrent_100.rs"]
mod torrent_100;
#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../stations/torrent_200.rs"]
mod torrent_200;

/// The reading whose routing is measured: t = 90 s, the surge rising at the gauge (the readings
/// before it are routed unmeasured, without forecasts); the reading after it is measured as a
/// whole push (routing and the forecast).
pub const MEASURED: usize = 9;

/// Prints a prediction as `station NX K level arrival peak covered steps`.
fn print(nx: usize, k: usize, p: &talus_kernel::station::Prediction<f32>) {
    Line::new("station")
        .uint(nx as u64)
        .uint(k as u64)
        .text(p.level.name())
        .f32(p.arrival.unwrap_or(-1.0))
        .f32(p.peak_depth)
        .f32(p.covered)
        .uint(u64::from(p.steps))
        .end();
}

/// Routes a station module's readings up to [`MEASURED`] (`route`: the routing to it, 10 s of
/// channel) and pushes the next one (`push`: its routing and the 600 s forecast), each a region
/// of its own, and prints the prediction; `true` if the forecast covered its horizon.
macro_rules! measure {
    ($m:ident, $store:ident, $regions:expr) => {{
        let regions: &mut Regions = $regions;
        let mut run = || -> Result<bool, Error> {
            // SAFETY: `main` calls each measurement once and nothing else names the store, so
            // this is the one reference to it.
            #[allow(unsafe_code)]
            let store = unsafe { &mut *core::ptr::addr_of_mut!($store) };
            let mut st = $m::station_in(store)?;
            let horizon = $m::forecast()?.horizon();
            let readings = &$m::READINGS;
            for r in readings.iter().take(MEASURED) {
                st.route(*r)?;
            }
            let (Some(&r), Some(&next)) = (readings.get(MEASURED), readings.get(MEASURED + 1))
            else {
                return Ok(false);
            };
            regions.close();
            st.route(r)?;
            let at = regions.close();
            Regions::report(at, &["route", stringify!($m)], "push", 1);
            regions.close();
            let up = st.push(next)?;
            let at = regions.close();
            Regions::report(at, &["push", stringify!($m)], "push", 1);
            let Some(p) = up.prediction else {
                return Ok(false);
            };
            print($m::NX, MEASURED + 1, &p);
            Ok(p.covered == horizon)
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

/// Each resolution in a function of its own.
#[inline(never)]
fn measure_100(regions: &mut Regions) -> bool {
    measure!(torrent_100, STORE_100, regions)
}

/// The 200-cell station ([`measure_100`]).
#[inline(never)]
fn measure_200(regions: &mut Regions) -> bool {
    measure!(torrent_200, STORE_200, regions)
}

/// The stations' storage, made at compile time in the image (`.data`; `Station::new_in`): no
/// copy of a station's grids on the stack.
static mut STORE_100: torrent_100::SiteStore = torrent_100::SiteStore::blank();
/// The 200-cell station's storage.
static mut STORE_200: torrent_200::SiteStore = torrent_200::SiteStore::blank();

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
