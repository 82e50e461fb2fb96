//! Progress on stderr: on by default in `talus replay`, `talus report` and `talus run`, at least
//! their closing line; nothing at all with `--quiet`. (The lines in between depend on the wall
//! clock, so only the closing line, which does not, is asserted.)
//!
//! Every test works in its own directory under the system's temporary directory (process id and
//! test name), removed when the test ends.

use std::path::{Path, PathBuf};

mod common;
use common::Scratch;

/// Runs `talus` with `args` in `dir`: exit status and stderr.
fn talus(dir: &Path, args: &[&str]) -> (i32, String) {
    let run = common::talus(dir, args);
    (run.code, run.stderr)
}

/// The example station of `tests/data/station`.
fn station_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/station")
}

#[test]
fn replay_reports_its_readings_unless_quiet() {
    let s = Scratch::new("replay");
    // The example's first five readings (a replay of all 57 takes half a minute).
    let all = std::fs::read_to_string(station_dir().join("readings.csv")).expect("readings");
    let five: Vec<&str> = all.lines().take(6).collect();
    std::fs::write(s.0.join("r.csv"), five.join("\n") + "\n").expect("write");
    let station = station_dir().join("station.toml");
    let station = station.to_str().expect("a UTF-8 path");
    let args = ["replay", "r.csv", "--station", station, "--out", "out"];
    let (code, stderr) = talus(&s.0, &args);
    assert_eq!(code, 0, "{stderr}");
    let last = stderr.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("talus replay: 5 readings in ") && last.ends_with("; outputs in out"),
        "{stderr}"
    );
    let (code, stderr) = talus(&s.0, &[&args[..], &["--quiet"]].concat());
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stderr, "", "--quiet prints nothing");
}

#[test]
fn report_closes_with_its_topic_unless_quiet() {
    let s = Scratch::new("report");
    let (code, stderr) = talus(&s.0, &["report", "scalar", "--out", "scalar.md"]);
    assert_eq!(code, 0, "{stderr}");
    let last = stderr.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("talus report: scalar in ") && last.ends_with("; written to scalar.md"),
        "{stderr}"
    );
    let (code, stderr) = talus(&s.0, &["report", "scalar", "--out", "scalar.md", "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stderr, "", "--quiet prints nothing");
}
