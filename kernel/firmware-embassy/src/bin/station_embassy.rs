//! The example torrent's station (`kernel/firmware/src/stations/torrent_100.rs`: 2 km of
//! channel in 100 cells of 20 m, a Coulomb debris flow, the road 1.5 km below the gauge) on
//! Embassy: a gauge task hands the example readings (`READINGS`, one every 10 s, with the faults
//! of `tests/data/station/SOURCE.txt`) over an `embassy_sync` channel to a station task, which
//! routes every reading through the station (`Station::route`), forecasts from every
//! [`FORECAST_EVERY`]-th (`Station::forecast`, within the step budget [`BUDGET`]) and reports
//! the warning level after each reading.
//!
//! Output (semihosting text; defmt with the `defmt` feature): one line per reading, `reading K
//! t T FLAG level LEVEL`, followed on the readings with a forecast by `arrival A peak P covered
//! C steps N bits …` (s, m, s; arrival `-` if none in sight; the three as IEEE bits), then
//! `stack_bytes` and `verdict`. The exit code is the verdict: 0 if every reading arrived and got
//! the flag its fault was built to get, 1 otherwise (or on any error of the station, which is a
//! value, never a panic). The levels and forecasts are checked on the host: the same module
//! on the same schedule (the `schedule` line) gives the same lines, bit for bit
//! (`tests/tests/station_export.rs`, `the_embassy_station_is_the_host_station_bit_for_bit`).
#![no_std]
#![no_main]

use embassy_executor::Spawner;
use embassy_sync::blocking_mutex::raw::CriticalSectionRawMutex;
use embassy_sync::channel::{Channel, Receiver, Sender};
use static_cell::ConstStaticCell;
use talus_firmware::Regions;
use talus_kernel::Error;
use talus_kernel::station::{Forecast, Reading, Station, WarningLevel};

mod report;

// The defmt logger: frames over semihosting to the host's standard output.
#[cfg(feature = "defmt")]
use defmt_semihosting as _;

#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../../../firmware/src/stations/torrent_100.rs"]
mod torrent;

/// The forecast's step budget, shared with the routing between two readings. A step of this
/// channel is about 0.25 s of flow during the surge (the thin front limits it), so 400 steps
/// look about 100 s ahead (`covered`) instead of the exported 10 minutes (2498 steps at the
/// surge): enough to see the flow arrive at the road from the 60 s reading and to give the
/// level once it is there, not to see the pile-up that a 10-minute forecast sees coming. A
/// forecast costs about 1e8 instructions instead of 6.9e8 (0.6 s at 168 MHz instead of 4.1 s),
/// the whole example 2.2e9. The routing's longest interval, the 70 s outage before t = 470 s,
/// takes about 255 steps, within the budget (a shorter budget makes the station catch up over
/// the readings after it: the station module's documentation).
pub const BUDGET: u32 = 400;

/// Forecast from every this many readings (the others are routed only, and the prediction of
/// the last forecast stands).
pub const FORECAST_EVERY: usize = 3;

/// The flag each example reading was built to get (`tests/data/station/SOURCE.txt`): skipped
/// at t = 50 s (NaN depth), 80 s (negative depth), 110 s and 130 s (beyond the range), the
/// repeated 200 s and the 240 s after 250 s (time backwards); the 470 s reading after the outage
/// is a gap; every other reading is ok.
fn built_flag(k: usize) -> &'static str {
    match k {
        5 => "not-finite",
        8 => "negative",
        11 | 13 => "out-of-range",
        21 | 27 => "time-backwards",
        43 => "gap",
        _ => "ok",
    }
}

/// What the gauge task hands to the station task: a reading, or the end of the record.
type Message = Option<Reading<f32>>;

/// The channel between the tasks: room for 4 readings; the gauge waits while it is full.
static READINGS: Channel<CriticalSectionRawMutex, Message, 4> = Channel::new();

/// The station's storage (its two channel grids and its history, 15 KB), made at compile time
/// in `.data` and handed out once: never on the stack.
static STORE: ConstStaticCell<torrent::SiteStore> =
    ConstStaticCell::new(torrent::SiteStore::blank());

/// The gauge: sends the example readings, then the end of the record.
#[embassy_executor::task]
async fn gauge(tx: Sender<'static, CriticalSectionRawMutex, Message, 4>) {
    for r in torrent::READINGS.iter() {
        tx.send(Some(*r)).await;
    }
    tx.send(None).await;
}

/// The station, its storage borrowed from [`STORE`] for good.
type Site =
    Station<torrent::Site, { torrent::HISTORY }, { torrent::NX }, &'static mut torrent::SiteStore>;

/// The exported station made in place in `store`, with the forecast's step budget set to
/// [`BUDGET`] (the exported `torrent::station_in(store)` keeps the 10-minute budget).
fn station(store: &'static mut torrent::SiteStore) -> Result<Site, Error> {
    let exported = torrent::forecast()?;
    let budgeted = Forecast::new(exported.horizon(), BUDGET, exported.inflow())?;
    Station::new_in(
        store,
        &torrent::channel()?,
        torrent::model()?,
        torrent::gauge()?,
        budgeted,
        torrent::thresholds()?,
        torrent::DENSITY,
    )
}

/// The station task: routes each reading, forecasts from every [`FORECAST_EVERY`]-th, reports
/// it and compares; ends the firmware with the verdict.
#[embassy_executor::task]
async fn station_task(rx: Receiver<'static, CriticalSectionRawMutex, Message, 4>) {
    let Some(store) = STORE.try_take() else {
        report::error(0);
        report::exit(false)
    };
    let ok = match station(store) {
        Ok(mut st) => {
            let mut ok = true;
            let mut k = 0;
            let mut regions = Regions::new();
            report::schedule(BUDGET, FORECAST_EVERY);
            while let Some(r) = rx.receive().await {
                match take(&mut st, k, r, &mut regions) {
                    Ok(good) => ok &= good,
                    Err(_) => {
                        report::error(k);
                        ok = false;
                    }
                }
                k += 1;
            }
            ok && k == torrent::READINGS.len()
        }
        Err(_) => {
            report::error(0);
            false
        }
    };
    report::stack();
    report::exit(ok)
}

/// Reading `k`: routed, forecast from if it is its turn, reported; `true` if its flag is the
/// one it was built to get.
fn take(st: &mut Site, k: usize, r: Reading<f32>, regions: &mut Regions) -> Result<bool, Error> {
    regions.close();
    let flag = st.route(r)?.flag;
    let at = regions.close();
    report::region(at, "embassy-route", "reading");
    let forecast = if flag.accepted() && k.is_multiple_of(FORECAST_EVERY) {
        regions.close();
        let p = st.forecast()?;
        let at = regions.close();
        report::region(at, "embassy-forecast", "forecast");
        p
    } else {
        None
    };
    let level = st.prediction().map_or(WarningLevel::None, |p| p.level);
    report::reading(k, r.t, flag, level, forecast.as_ref());
    Ok(flag.name() == built_flag(k))
}

#[embassy_executor::main]
async fn main(spawner: Spawner) {
    talus_firmware::paint_stack();
    let (Ok(()), Ok(())) = (
        spawner.spawn(station_task(READINGS.receiver())),
        spawner.spawn(gauge(READINGS.sender())),
    ) else {
        report::exit(false)
    };
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    report::exit(false)
}
