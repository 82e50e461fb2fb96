//! `talus export-station` against `talus replay`, and the firmware's station against the host.
//!
//! The truths: `talus replay` is the station loop of the kernel driven from a station file; the
//! exported module must build the same station, so in f64 (`stations/example_f64.rs`, exported
//! from `tests/data/station/station.toml`) it gives the same flag and prediction after every
//! example reading, bit for bit. The firmware's modules (`kernel/firmware/src/stations/`,
//! f32, a 10-minute forecast at 100 and 200 cells) must be what the exporter writes now,
//! and their warning levels those of replay in f64. Under QEMU the firmware's predictions are
//! the host's run of the same f32 module, bit for bit (`--ignored`, with the output that
//! `scripts/check` hands over in `TALUS_STATION_OUTPUT`), and so are the Embassy example's
//! levels and forecasts (`TALUS_EMBASSY_OUTPUT`).

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use talus_host::commands::export_station::render;
use talus_host::commands::replay::{self, HISTORY, StationFile, read_readings};
use talus_host::progress::Progress;
use talus_host::steady::numerics::ScalarKind;
use talus_kernel::station::{Prediction, Reading, ReadingFlag, WarningLevel};

#[rustfmt::skip]
#[allow(dead_code)]
#[path = "stations/example_f64.rs"]
mod example_f64;

#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../../kernel/firmware/src/stations/torrent_100.rs"]
mod torrent_100;
#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../../kernel/firmware/src/stations/torrent_200.rs"]
mod torrent_200;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn station_dir() -> PathBuf {
    root().join("tests/data/station")
}

fn readings() -> Vec<Reading<f64>> {
    read_readings(&station_dir().join("readings.csv")).unwrap()
}

/// The readings the replays compare: the surge's rise, alarm and fall to a watch (the rest of
/// the record is the flow draining away, at the cost of a forecast each).
const COMPARED: usize = 30;

/// `talus replay` of the station file `path` on the example readings: flag and prediction
/// after every reading.
fn replayed(path: &Path) -> Vec<(ReadingFlag, Option<Prediction<f64>>)> {
    let file = StationFile::read(path).unwrap();
    let base = path.parent().unwrap();
    let mut quiet = Progress::new(false, "test");
    let rep = replay::replay(&file, base, &readings()[..COMPARED], &mut quiet).unwrap();
    rep.rows.iter().map(|r| (r.flag, r.prediction)).collect()
}

/// The firmware modules: (module file, station file, history).
const FIRMWARE: [(&str, &str, usize); 2] = [
    ("torrent_100.rs", "torrent-100.toml", 16),
    ("torrent_200.rs", "torrent-200.toml", 16),
];

/// The module `talus export-station` writes for `station` with the example readings.
fn export(station: &Path, history: usize, scalar: ScalarKind) -> String {
    let file = StationFile::read(station).unwrap();
    let name = station.file_stem().unwrap().to_string_lossy().into_owned();
    render(
        &file,
        station.parent().unwrap(),
        (&name, history),
        scalar,
        Some(&readings()),
    )
    .unwrap()
}

#[test]
fn the_committed_modules_are_what_the_exporter_writes() {
    let fw = root().join("kernel/firmware");
    for (module, station, history) in FIRMWARE {
        let now = export(&fw.join("stations").join(station), history, ScalarKind::F32);
        let committed = std::fs::read_to_string(fw.join("src/stations").join(module)).unwrap();
        assert!(
            now == committed,
            "kernel/firmware/src/stations/{module} is stale: talus export-station \
             kernel/firmware/stations/{station} --history {history} --readings \
             tests/data/station/readings.csv --out kernel/firmware/src/stations/{module}"
        );
    }
    let now = export(
        &station_dir().join("station.toml"),
        HISTORY,
        ScalarKind::F64,
    );
    let committed =
        std::fs::read_to_string(root().join("tests/tests/stations/example_f64.rs")).unwrap();
    assert!(
        now == committed,
        "tests/tests/stations/example_f64.rs is stale: talus export-station \
         tests/data/station/station.toml --scalar f64 --readings tests/data/station/readings.csv \
         --out tests/tests/stations/example_f64.rs"
    );
}

/// Runs a station module's station on its readings: flag and prediction after each (the
/// standing one after a skipped reading, as replay reports it), and whether it is new.
macro_rules! run_module {
    ($m:ident) => {{
        let mut st = $m::station().unwrap();
        let mut out = Vec::new();
        for r in $m::READINGS.iter().take(COMPARED) {
            let up = st.push(*r).unwrap();
            let fresh = up.prediction.is_some();
            out.push((up.flag, up.prediction.or(st.prediction().copied()), fresh));
        }
        out
    }};
}

#[test]
fn the_exported_station_in_f64_is_replay_bit_for_bit() {
    let exported = run_module!(example_f64);
    let replayed = replayed(&station_dir().join("station.toml"));
    assert_eq!(exported.len(), replayed.len());
    let mut levels = Vec::new();
    for (k, ((flag, p, _), r)) in exported.iter().zip(&replayed).enumerate() {
        assert_eq!(
            &(*flag, *p),
            r,
            "reading {}: the exported station differs from replay",
            k + 1
        );
        levels.push(p.map_or(WarningLevel::None, |p| p.level));
    }
    println!("{} readings, levels {levels:?}", exported.len());
    assert!(
        levels.contains(&WarningLevel::Alarm),
        "the example surge raises no alarm"
    );
}

#[test]
fn the_firmware_stations_warn_as_replay_does() {
    let fw = root().join("kernel/firmware/stations");
    let runs = [run_module!(torrent_100), run_module!(torrent_200)];
    for ((_, station, _), f32_run) in FIRMWARE.iter().zip(&runs) {
        let replayed = replayed(&fw.join(station));
        let level = |p: &Option<Prediction<f64>>| p.map_or(WarningLevel::None, |p| p.level);
        let host: Vec<WarningLevel> = replayed.iter().map(|(_, p)| level(p)).collect();
        let device: Vec<WarningLevel> = f32_run
            .iter()
            .map(|(_, p, _)| p.map_or(WarningLevel::None, |p| p.level))
            .collect();
        println!("{station}: {device:?}");
        assert_eq!(
            device, host,
            "{station}: f32 warning levels differ from replay's f64"
        );
    }
}

/// The firmware's `station NX K level arrival peak covered steps` lines against the host's run
/// of the same modules, bit for bit.
#[test]
#[ignore = "needs the QEMU run's output (scripts/check sets TALUS_STATION_OUTPUT)"]
fn the_firmware_station_is_the_host_station_bit_for_bit() {
    let path = std::env::var("TALUS_STATION_OUTPUT").expect("TALUS_STATION_OUTPUT");
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<Vec<&str>> = text
        .lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .filter(|w| w.first() == Some(&"station"))
        .collect();
    let hex = |v: f32| format!("0x{:08x}", v.to_bits());
    let line = |nx: usize, k: usize, p: &Prediction<f32>| {
        vec![
            "station".to_string(),
            nx.to_string(),
            k.to_string(),
            p.level.name().to_string(),
            hex(p.arrival.unwrap_or(-1.0)),
            hex(p.peak_depth),
            hex(p.covered),
            p.steps.to_string(),
        ]
    };
    // The firmware's procedure (`kernel/firmware/src/bin/station_push.rs`): route up to and
    // through the measured reading, then push the next.
    const MEASURED: usize = 9;
    macro_rules! procedure {
        ($m:ident, $out:expr) => {{
            let mut st = $m::station().unwrap();
            for r in $m::READINGS.iter().take(MEASURED + 1) {
                st.route(*r).unwrap();
            }
            let p = st
                .push($m::READINGS[MEASURED + 1])
                .unwrap()
                .prediction
                .unwrap();
            $out.push(line($m::NX, MEASURED + 1, &p));
        }};
    }
    let mut expected = Vec::new();
    procedure!(torrent_100, expected);
    procedure!(torrent_200, expected);
    assert_eq!(lines.len(), expected.len(), "prediction lines");
    for (got, want) in lines.iter().zip(&expected) {
        assert_eq!(
            got, want,
            "the firmware's prediction differs from the host's"
        );
    }
    println!("{} predictions bit for bit", lines.len());
}

/// `push` is `route` then `forecast`, bit for bit: a station may route every reading and
/// forecast only when its time allows.
#[test]
fn a_push_is_a_route_then_a_forecast() {
    let mut pushed = torrent_100::station().unwrap();
    let mut split = torrent_100::station().unwrap();
    for (k, r) in torrent_100::READINGS.iter().take(14).enumerate() {
        let up = pushed.push(*r).unwrap();
        let routed = split.route(*r).unwrap();
        assert_eq!(routed.flag, up.flag, "reading {k}");
        assert_eq!(routed.prediction, None);
        // A skipped reading has no forecast of its own (the standing one stays).
        if up.prediction.is_some() {
            let forecast = split.forecast().unwrap();
            assert_eq!(forecast, up.prediction, "reading {k}");
        }
        assert_eq!(split.prediction(), pushed.prediction(), "reading {k}");
        assert_eq!(split.grid(), pushed.grid(), "reading {k}");
    }
    // Before any reading there is nothing to forecast from.
    assert_eq!(torrent_100::station().unwrap().forecast().unwrap(), None);
}

/// A station made in place in a store (`Station::new_in`, as a firmware does in a `static`)
/// is the station made by value, reading for reading; made again in the same store it starts
/// afresh.
#[test]
fn a_station_made_in_place_is_the_station_made_by_value() {
    let mut store = Box::new(torrent_100::SiteStore::blank());
    let mut by_value = torrent_100::station().unwrap();
    {
        let mut in_place = torrent_100::station_in(&mut store).unwrap();
        for (k, r) in torrent_100::READINGS.iter().take(14).enumerate() {
            assert_eq!(
                in_place.push(*r).unwrap(),
                by_value.push(*r).unwrap(),
                "reading {k}"
            );
            assert_eq!(in_place.grid(), by_value.grid(), "reading {k}");
        }
        assert!(in_place.latest().is_some());
    }
    let again = torrent_100::station_in(&mut store).unwrap();
    let fresh = torrent_100::station().unwrap();
    assert_eq!(again.grid(), fresh.grid());
    assert!(again.latest().is_none() && again.prediction().is_none());
}

/// The Embassy example's `reading` lines (`kernel/firmware-embassy`) against the host's run of
/// the same module on the same schedule (its `schedule budget N every K` line: the forecast's
/// step budget, and a forecast from every K-th reading that is accepted), bit for bit: the
/// flag and the warning level after every reading, and each forecast's arrival, peak, covered
/// horizon and steps.
#[test]
#[ignore = "needs the QEMU run's output (scripts/check sets TALUS_EMBASSY_OUTPUT)"]
fn the_embassy_station_is_the_host_station_bit_for_bit() {
    let path = std::env::var("TALUS_EMBASSY_OUTPUT").expect("TALUS_EMBASSY_OUTPUT");
    let text = std::fs::read_to_string(path).unwrap();
    let words = |l: &str| l.split_whitespace().map(str::to_string).collect::<Vec<_>>();
    let schedule = text
        .lines()
        .map(words)
        .find(|w| w.first().map(String::as_str) == Some("schedule"))
        .expect("the schedule line");
    let (budget, every): (u32, usize) =
        (schedule[2].parse().unwrap(), schedule[4].parse().unwrap());
    let got: Vec<Vec<String>> = text
        .lines()
        .map(words)
        .filter(|w| w.first().map(String::as_str) == Some("reading"))
        .collect();
    let mut st = budgeted(budget);
    let hex = |v: f32| format!("0x{:08x}", v.to_bits());
    assert_eq!(
        got.len(),
        torrent_100::READINGS.len(),
        "one line per reading"
    );
    let mut forecasts = 0;
    for (k, (r, line)) in torrent_100::READINGS.iter().zip(&got).enumerate() {
        let flag = st.route(*r).unwrap().flag;
        let p = if flag.accepted() && k.is_multiple_of(every) {
            st.forecast().unwrap()
        } else {
            None
        };
        let level = st.prediction().map_or(WarningLevel::None, |p| p.level);
        assert_eq!(line[1], k.to_string());
        assert_eq!(line[4], flag.name(), "the flag of reading {k}");
        assert_eq!(line[6], level.name(), "the level after reading {k}");
        match p {
            Some(p) => {
                forecasts += 1;
                let n = line.len();
                assert_eq!(line[n - 5], p.steps.to_string(), "steps, reading {k}");
                assert_eq!(
                    line[n - 3..],
                    [
                        hex(p.arrival.unwrap_or(-1.0)),
                        hex(p.peak_depth),
                        hex(p.covered)
                    ],
                    "the forecast of reading {k}"
                );
            }
            None => assert_eq!(line.len(), 7, "no forecast at reading {k}"),
        }
    }
    assert!(forecasts > 10, "{forecasts} forecasts");
    println!("{} readings, {forecasts} forecasts bit for bit", got.len());
}

/// A budget too small to route an interval in one reading does not lock the station out: the
/// reading is skipped (`too-long`), the channel keeps the part it was routed, and the next
/// readings route on from there until the station has caught up. With a budget of 200 steps the
/// example's 70 s outage before t = 470 s cannot be routed at once; before the channel kept its
/// partial routing, that reading and every one after it were `too-long`.
#[test]
fn a_station_catches_up_after_an_interval_longer_than_its_budget() {
    let mut st = budgeted(200);
    let flags: Vec<&str> = torrent_100::READINGS
        .iter()
        .map(|r| st.route(*r).unwrap().flag.name())
        .collect();
    println!("{flags:?}");
    let first = flags
        .iter()
        .position(|f| *f == "too-long")
        .expect("a too-long interval");
    let too_long = flags.iter().filter(|f| **f == "too-long").count();
    assert!(too_long <= 3, "{too_long} readings too long: {flags:?}");
    assert!(
        first >= 40,
        "the outage is the first interval too long: {first}"
    );
    // The reading that catches up follows the outage, so it is a gap; every later one is ok.
    assert_eq!(flags[first + too_long], "gap", "{flags:?}");
    assert!(
        flags[first + too_long + 1..].iter().all(|f| *f == "ok"),
        "caught up: {flags:?}"
    );
    // Caught up: the channel is at the last reading's time, and a forecast starts from it.
    let p = st.forecast().unwrap().unwrap();
    assert_eq!(
        p.time,
        torrent_100::READINGS[torrent_100::READINGS.len() - 1].t
    );
}

/// The firmware's `torrent_100` station with the forecast's step budget `max_steps` (shared by
/// the routing between readings) in place of the exported one.
fn budgeted(max_steps: u32) -> torrent_100::SiteStation {
    let exported = torrent_100::forecast().unwrap();
    let forecast =
        talus_kernel::station::Forecast::new(exported.horizon(), max_steps, exported.inflow())
            .unwrap();
    torrent_100::SiteStation::new(
        &torrent_100::channel().unwrap(),
        torrent_100::model().unwrap(),
        torrent_100::gauge().unwrap(),
        forecast,
        torrent_100::thresholds().unwrap(),
        torrent_100::DENSITY,
    )
    .unwrap()
}
