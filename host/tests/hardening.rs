//! The input and output promises of issue 15, one test per class, on the binary: bad input is
//! one line naming the key, its value as written and the valid range, exit status 2, before
//! anything is allocated for it or written; device nodes and FIFOs are neither read without
//! bound nor replaced; an output set is whole.
//!
//! Every test works in its own directory under the system's temporary directory (process id and
//! test name), removed when the test ends.

use std::path::Path;
use std::process::Command;

mod common;
use common::{Run, Scratch, talus, talus_env};

/// The one line of a refusal: status 2, one line on stderr, no panic, no control character,
/// every piece of `needles` in it, and no output directory made.
fn refused(s: &Scratch, run: &Run, needles: &[&str]) {
    assert_eq!(run.code, 2, "status {}: {}", run.code, run.stderr);
    let lines: Vec<&str> = run.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {:?}", run.stderr);
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    assert!(
        !lines[0].chars().any(char::is_control),
        "a control character echoed: {:?}",
        lines[0]
    );
    for n in needles {
        assert!(lines[0].contains(n), "{n:?} not in {:?}", lines[0]);
    }
    assert!(
        !s.file("out").exists(),
        "a refused run made its output directory"
    );
}

/// A small water scene: `nx` cells of 0.1 m on a flat bed, 1 m of water on the left half,
/// with `grid`, `run` and `extra` TOML added (keys of [grid], of [run], and more tables).
fn scene(grid: &str, run: &str, extra: &str) -> String {
    format!(
        "name = \"t\"\n[grid]\nnx = 20\nny = 1\ndx = 0.1\n{grid}\n[terrain]\nkind = \"flat\"\n\
         [material]\nkind = \"water\"\n[[release]]\nshape = \"box\"\nx_min = 0.0\nx_max = 1.0\n\
         depth = 1.0\n[run]\nt_end = 0.1\n{run}\n{extra}"
    )
}

/// A DEM scene over `dem.asc`, with `terrain` keys added.
fn dem_scene(terrain: &str) -> String {
    format!(
        "name = \"t\"\n[terrain]\nkind = \"dem\"\npath = \"dem.asc\"\n{terrain}\n[material]\n\
         kind = \"water\"\n[[release]]\nshape = \"box\"\nx_min = 0.0\nx_max = 1.0\ndepth = 1.0\n\
         [run]\nt_end = 0.1\n"
    )
}

/// An ESRI ASCII header with the given lines and then `values`.
fn asc(header: &str, values: &str) -> String {
    format!("{header}\n{values}\n")
}

/// The example station file shipped with the tests.
fn station() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data/station/station.toml")
        .display()
        .to_string()
}

const HEADER_2X2: &str = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1";

fn run_scene(s: &Scratch, text: &str) -> Run {
    s.write("s.toml", text);
    talus(&s.0, &["run", "s.toml", "--out", "out", "--quiet"])
}

/// Class 1: a raster header too large for memory is refused before anything is allocated
/// (the cell limit shared by DEMs and release rasters).
#[test]
fn huge_raster_headers_are_refused_before_allocating() {
    let s = Scratch::new("huge");
    s.write("s.toml", &dem_scene(""));
    for (c, r) in [
        ("4294967296", "1"),
        ("1", "4294967296"),
        ("3000000000", "3000000000"),
        ("1e20", "1"),
        ("1e300", "1e300"),
        ("100000", "100000"),
        ("inf", "1"),
    ] {
        let head = format!("ncols {c}\nnrows {r}\nxllcorner 0\nyllcorner 0\ncellsize 1");
        s.write("dem.asc", &asc(&head, "1 2 3 4"));
        let run = talus(&s.0, &["run", "s.toml", "--out", "out", "--quiet"]);
        refused(&s, &run, &["ncols", c, "<= 50000000 cells"]);
    }
}

/// Class 2: a non-finite grid origin (scene or DEM) is refused, naming the key.
#[test]
fn non_finite_origins_are_refused() {
    let s = Scratch::new("origin");
    for (grid, key) in [
        ("x0 = nan", "x0"),
        ("x0 = inf", "x0"),
        ("y0 = inf", "y0"),
        ("y0 = -inf", "y0"),
    ] {
        let run = run_scene(&s, &scene(grid, "", ""));
        refused(&s, &run, &[&format!("[grid] {key}"), "finite"]);
    }
    s.write("s.toml", &dem_scene(""));
    for (line, key) in [
        ("xllcorner inf\nyllcorner 0", "xllcorner inf"),
        ("xllcorner 0\nyllcorner nan", "yllcorner NaN"),
        ("xllcenter -inf\nyllcorner 0", "xllcorner -inf"),
    ] {
        let head = format!("ncols 2\nnrows 2\n{line}\ncellsize 1");
        s.write("dem.asc", &asc(&head, "1 2 3 4"));
        let run = talus(&s.0, &["run", "s.toml", "--out", "out", "--quiet"]);
        refused(&s, &run, &[key, "finite"]);
    }
}

/// Class 3: the cell count is checked without wrapping, and the memory estimate is checked
/// against the limit (8 GiB, or TALUS_MEMORY_LIMIT) before the grid is allocated.
#[test]
fn grid_sizes_are_checked_without_overflow_and_against_the_memory_limit() {
    let s = Scratch::new("memory");
    let run = run_scene(
        &s,
        &scene("", "", "").replace("nx = 20\nny = 1", "nx = 4294967296\nny = 4294967296"),
    );
    refused(
        &s,
        &run,
        &["nx = 4294967296", "ny = 4294967296", "<= 50000000 cells"],
    );
    // Inside the cell limit, above 8 GiB: refused with the estimate and the limit.
    let big = scene("", "", "").replace("nx = 20", "nx = 50000000");
    let run = run_scene(&s, &big);
    refused(
        &s,
        &run,
        &[
            "50000000 cells need about",
            "GiB",
            "memory limit of 8.000 GiB",
        ],
    );
    let nh = scene("", "", "[numerics]\npressure = \"boussinesq\"\n")
        .replace("nx = 20", "nx = 18000000");
    let run = run_scene(&s, &nh);
    refused(
        &s,
        &run,
        &[
            "18000000 cells",
            "with the Boussinesq correction",
            "8.000 GiB",
        ],
    );
    // The limit is the environment's when given: 20 cells fit in 1 MiB, not in 1 KiB.
    s.write("s.toml", &scene("", "", ""));
    let args = ["run", "s.toml", "--out", "out", "--quiet"];
    let run = talus_env(&s.0, &args, &[("TALUS_MEMORY_LIMIT", "1K")]);
    refused(
        &s,
        &run,
        &[
            "20 cells",
            "memory limit of 0.001 MiB",
            "TALUS_MEMORY_LIMIT",
        ],
    );
    let run = talus_env(&s.0, &args, &[("TALUS_MEMORY_LIMIT", "lots")]);
    refused(&s, &run, &["invalid TALUS_MEMORY_LIMIT", "\"lots\""]);
    let run = talus_env(&s.0, &args, &[("TALUS_MEMORY_LIMIT", "1M")]);
    assert_eq!(run.code, 0, "{}", run.stderr);
}

/// Class 12: inputs are regular files of bounded size; `/dev/zero` and a FIFO are refused at
/// once, as a scene, a DEM and a readings CSV.
#[test]
fn devices_and_fifos_are_not_read() {
    let s = Scratch::new("devices");
    let fifo = s.file("fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    for input in ["/dev/zero", "fifo"] {
        let run = talus(&s.0, &["run", input, "--out", "out", "--quiet"]);
        refused(
            &s,
            &run,
            &["cannot read scene", input, "valid: a regular file"],
        );
        s.write("s.toml", &dem_scene("").replace("dem.asc", input));
        let run = talus(&s.0, &["run", "s.toml", "--out", "out", "--quiet"]);
        refused(
            &s,
            &run,
            &["cannot read raster", input, "valid: a regular file"],
        );
    }
    let run = talus(
        &s.0,
        &[
            "replay",
            "/dev/zero",
            "--station",
            &station(),
            "--out",
            "out",
            "--quiet",
        ],
    );
    refused(
        &s,
        &run,
        &["cannot read readings /dev/zero", "a regular file"],
    );
    let run = talus(
        &s.0,
        &["replay", "r.csv", "--station", "/dev/zero", "--out", "out"],
    );
    refused(
        &s,
        &run,
        &["cannot read station file /dev/zero", "a regular file"],
    );
}

/// Class 4: an output onto a device node or a FIFO is refused and the node is left as it was;
/// `--out -` writes to stdout.
#[test]
fn outputs_never_replace_devices_or_fifos() {
    use std::os::unix::fs::FileTypeExt;
    let s = Scratch::new("out-dev");
    let fifo = s.file("fifo");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .expect("mkfifo")
            .success()
    );
    for target in ["/dev/null", "/dev/full", "fifo"] {
        let run = talus(&s.0, &["hump", "--model", "saint-venant", "--out", target]);
        refused(&s, &run, &[target, "a device, FIFO or socket"]);
    }
    let null = std::fs::metadata("/dev/null").expect("/dev/null");
    assert!(null.file_type().is_char_device(), "/dev/null was replaced");
    let f = std::fs::metadata(&fifo).expect("fifo");
    assert!(f.file_type().is_fifo(), "the FIFO was replaced");
    let to_stdout = talus(&s.0, &["hump", "--model", "saint-venant", "--out", "-"]);
    assert_eq!(to_stdout.code, 0, "{}", to_stdout.stderr);
    let plain = talus(&s.0, &["hump", "--model", "saint-venant"]);
    assert_eq!(to_stdout.stdout, plain.stdout);
    assert!(!s.file("-").exists());
}

/// Class 8: one file for two outputs is refused before anything is written, and a run's
/// output directory loses the temporaries a killed writer left there.
#[test]
fn output_sets_refuse_one_file_twice_and_clean_stale_temporaries() {
    let s = Scratch::new("sets");
    let run = talus(
        &s.0,
        &[
            "hump",
            "--model",
            "saint-venant",
            "--out",
            "same.csv",
            "--summary",
            "same.csv",
        ],
    );
    refused(&s, &run, &["same.csv", "given for two outputs"]);
    assert!(!s.file("same.csv").exists(), "same.csv was written");
    let run = talus(
        &s.0,
        &[
            "hump",
            "--model",
            "saint-venant",
            "--out",
            "same.csv",
            "--summary",
            "./same.csv",
        ],
    );
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(!s.file("same.csv").exists(), "same.csv was written");
    // Temporaries of a writer that is gone (no process has these ids, above Linux's pid_max).
    std::fs::create_dir_all(s.file("out")).expect("out");
    let stale = [".summary.json.tmp99999999", ".final.csv.tmp99999998"];
    for name in stale {
        std::fs::write(s.file("out").join(name), "half").expect("stale");
    }
    s.write("s.toml", &scene("", "", ""));
    let run = talus(&s.0, &["run", "s.toml", "--out", "out", "--quiet"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    for name in stale {
        assert!(!s.file("out").join(name).exists(), "{name} was left");
    }
    let hidden = std::fs::read_dir(s.file("out"))
        .expect("list")
        .filter(|e| {
            e.as_ref()
                .expect("entry")
                .file_name()
                .to_string_lossy()
                .starts_with('.')
        })
        .count();
    assert_eq!(hidden, 0);
    assert!(s.file("out").join("summary.json").exists());
}

/// Class 9: a run that cannot reach t_end within its step budget is refused before it starts,
/// with the numbers.
#[test]
fn unreachable_end_times_are_refused_up_front() {
    let s = Scratch::new("feasible");
    for (run, extra, needles) in [
        (
            "dt_max = 1e-300",
            "",
            vec!["run.dt_max", "1e-300", "max_steps = 1000000"],
        ),
        (
            "probe_interval = 1e-300",
            "",
            vec!["run.probe_interval", "1e-300", "1000000"],
        ),
        (
            "dt_max = 0.0001\nmax_steps = 9",
            "",
            vec!["run.dt_max", "0.0001", "1000 steps", "max_steps = 9"],
        ),
        (
            "",
            "[numerics]\ncfl = 1e-12\n",
            vec!["cfl = 1e-12", "max_steps = 1000000"],
        ),
        (
            "",
            "[boundaries]\nwest = { inflow = [[0.0, 1e4, 1e-5], [1.0, 1e4, 1e-5]] }\n",
            vec![
                "fastest initial signal 1.000000",
                "e9 m/s",
                "max_steps = 1000000",
            ],
        ),
    ] {
        let run = run_scene(&s, &scene("", run, extra));
        refused(&s, &run, &needles);
    }
    let far = scene("", "", "").replace("t_end = 0.1", "t_end = 1e12");
    let run = run_scene(&s, &far);
    refused(&s, &run, &["t_end = 1e12 s", "max_steps = 1000000"]);
}

/// Class 7: inputs once accepted with exit 0 are refused, each naming what is wrong.
#[test]
fn bad_inputs_once_accepted_are_refused() {
    let s = Scratch::new("accepted");
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            scene("", "", "[boundaries]\nwest = { inflow = [[0.0, 1.0, 0.5]], inflow_scale = 100 }\n"),
            vec!["no other keys"],
        ),
        (
            scene("", "", "").replace("[grid]\nnx = 20\nny = 1\ndx = 0.1\n", ""),
            vec!["no [grid]"],
        ),
        (
            scene("", "", "[boundaries]\nwest = { inflow = [[0.0, 1e4, 1e-300]] }\n"),
            vec!["west inflow", "q = 10000", "h = 1e-300", "h_dry"],
        ),
        (scene("", "", "").replace("x_min = 0.0", "x_min = nan"), vec!["[[release]] 1"]),
        (scene("", "", "").replace("x_min = 0.0", "x_min = inf"), vec!["[[release]] 1"]),
        (
            scene("", "", "").replace("x_min = 0.0\nx_max = 1.0", "x_min = 5.0\nx_max = 6.0"),
            vec!["[[release]] 1", "covers at least one"],
        ),
        (
            scene("", "", "").replace("x_min = 0.0\nx_max = 1.0", "x_min = 1.0\nx_max = 0.0"),
            vec!["[[release]] 1"],
        ),
        (
            // Narrower than a cell, between two cell centres (0.05 and 0.15 m).
            scene("", "", "").replace("x_min = 0.0\nx_max = 1.0", "x_min = 0.06\nx_max = 0.14"),
            vec!["[[release]] 1"],
        ),
        (
            scene("", "", "").replace(
                "[terrain]\nkind = \"flat\"",
                "[terrain]\nkind = \"slope-to-flat\"\nslope_deg = 10.0\nx_break = nan",
            ),
            vec!["x_break", "NaN", "finite"],
        ),
        (
            scene("", "", "").replace(
                "[terrain]\nkind = \"flat\"",
                "[terrain]\nkind = \"bumps\"\nbumps = [{ x = inf, y = 0.0, height = 1.0, radius = 1.0 }]",
            ),
            vec!["bumps.x", "inf", "finite"],
        ),
    ];
    for (text, needles) in cases {
        let run = run_scene(&s, &text);
        assert_eq!(run.code, 2, "{text}");
        refused(&s, &run, &needles);
    }
    s.write("s.toml", &dem_scene("nodata = \"wall\""));
    for (header, values, needles) in [
        (
            format!("{HEADER_2X2}\nbyteorder 1"),
            "1 2 3 4",
            vec!["unknown header key byteorder"],
        ),
        (
            "ncols 2\nnrows 2\nxllcorner 0\nxllcenter 0\nyllcorner 0\ncellsize 1".to_string(),
            "1 2 3 4",
            vec!["xllcorner and xllcenter both given"],
        ),
        (
            format!("{HEADER_2X2}\nNODATA_value -9999"),
            "1 nan 3 4",
            vec!["value nan", "finite"],
        ),
        (
            format!("{HEADER_2X2}\nNODATA_value -9999"),
            "1 2 inf 4",
            vec!["value inf"],
        ),
        (
            format!("{HEADER_2X2}\nncols 2"),
            "1 2 3 4",
            vec!["ncols given twice"],
        ),
        (
            HEADER_2X2.to_string(),
            "1 2 3 4 5",
            vec!["more than 2 x 2 values"],
        ),
    ] {
        s.write("dem.asc", &asc(&header, values));
        let run = talus(&s.0, &["run", "s.toml", "--out", "out", "--quiet"]);
        refused(&s, &run, &needles);
    }
    // NODATA still makes walls: -9999 and, with a NaN NODATA_value, nan.
    for (nodata, v) in [("-9999", "-9999"), ("nan", "nan")] {
        let header = format!("{HEADER_2X2}\nNODATA_value {nodata}");
        s.write("dem.asc", &asc(&header, &format!("1 {v} 3 4")));
        let run = talus(&s.0, &["run", "s.toml", "--out", "ok", "--quiet"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
    }
    // A release raster must be on the DEM's own grid, even where `cellsize` would resample both
    // onto one grid: a 2 m raster over a 1 m DEM of the same extent.
    s.write(
        "dem.asc",
        &asc(
            "ncols 4\nnrows 4\nxllcorner 0\nyllcorner 0\ncellsize 1",
            "1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1",
        ),
    );
    s.write(
        "rel.asc",
        &asc(
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 2",
            "1 1 1 1",
        ),
    );
    let text = dem_scene("cellsize = 2.0").replace(
        "shape = \"box\"\nx_min = 0.0\nx_max = 1.0\ndepth = 1.0",
        "shape = \"raster\"\npath = \"rel.asc\"",
    );
    assert!(text.contains("rel.asc"));
    let run = run_scene(&s, &text);
    refused(
        &s,
        &run,
        &["rel.asc", "not on the DEM's grid", "2 x 2 cells of 2"],
    );
    // Duplicate columns in replay's readings.
    s.write("r.csv", "t,depth,depth,velocity\n0,1,2,\n");
    let run = talus(
        &s.0,
        &["replay", "r.csv", "--station", &station(), "--out", "out"],
    );
    refused(&s, &run, &["column 'depth' given twice"]);
}

/// Class 13: messages show the value as written: degrees for `*_deg` keys, "at most 32"
/// points, control characters escaped.
#[test]
fn messages_show_values_as_written() {
    let s = Scratch::new("messages");
    let granular = |phi_int: &str, phi_bed: &str| {
        scene("", "", "").replace(
            "[material]\nkind = \"water\"",
            &format!(
                "[material]\nkind = \"granular\"\nphi_int_deg = {phi_int}\nphi_bed_deg = {phi_bed}"
            ),
        )
    };
    let run = run_scene(&s, &granular("95.0", "20.0"));
    refused(&s, &run, &["phi_int_deg", ": 95 ", "90 degrees"]);
    let run = run_scene(&s, &granular("30.0", "-5.0"));
    refused(&s, &run, &["phi_bed_deg", ": -5 "]);
    let run = run_scene(&s, &granular("30.0", "35.0"));
    refused(&s, &run, &["phi_bed_deg", ": 35 ", "phi_int_deg"]);
    let points: Vec<String> = (0..1000).map(|k| format!("[{k}.0, 1.0, 0.5]")).collect();
    let inflow = format!(
        "[boundaries]\nwest = {{ inflow = [{}] }}\n",
        points.join(", ")
    );
    let run = run_scene(&s, &scene("", "", &inflow));
    refused(
        &s,
        &run,
        &["inflow (number of points)", ": 1000 ", "at most 32"],
    );
    // A raw ESC and vertical tab in a scene and a DEM header are shown escaped.
    let run = run_scene(
        &s,
        &scene("", "", "").replace("name = \"t\"", "name\u{1b}[31m\u{b} = \"t\""),
    );
    refused(&s, &run, &["\\u{1b}"]);
    s.write("s.toml", &dem_scene(""));
    s.write(
        "dem.asc",
        &asc(&format!("{HEADER_2X2}\nfoo\u{1b}[2J 3"), "1 2 3 4"),
    );
    let run = talus(&s.0, &["run", "s.toml", "--out", "out", "--quiet"]);
    refused(&s, &run, &["foo\\u{1b}[2J"]);
}

/// Class 7: a report's `--format csv` writes CSV where the report is a table (ode, stability)
/// and is refused where it is not.
#[test]
fn report_formats_are_what_they_say() {
    let s = Scratch::new("formats");
    let run = talus(
        &s.0,
        &[
            "report",
            "stability",
            "--quick",
            "--format",
            "csv",
            "--quiet",
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let mut lines = run.stdout.lines();
    assert_eq!(
        lines.next(),
        Some("family,case,measured,truth,verdict"),
        "{}",
        run.stdout
    );
    let mut rows = 0;
    let mut reader = csv::Reader::from_reader(run.stdout.as_bytes());
    for record in reader.records() {
        let record = record.expect("a CSV record");
        assert_eq!(record.len(), 5, "{record:?}");
        rows += 1;
    }
    assert!(rows > 10, "{rows} rows");
    assert!(
        !run.stdout
            .lines()
            .any(|l| l.starts_with('|') || l.starts_with('#')),
        "markdown in the CSV"
    );
    for topic in ["fv", "scalar"] {
        let run = talus(&s.0, &["report", topic, "--format", "csv", "--quiet"]);
        refused(&s, &run, &["--format", "csv", topic, "valid: markdown"]);
    }
}

/// The files of a run's output directory, by name (hidden temporaries included).
fn listing(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("list")
        .map(|e| {
            let e = e.expect("entry");
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).unwrap_or_default())
        })
        .collect()
}

/// Class 8: a run killed with SIGKILL at any moment leaves its output directory either with the
/// old run's set whole, or without `summary.json` (the set's marker, written last, which a
/// reader trusts), or with the new set whole; the next run removes the killed one's temporaries.
#[test]
fn a_run_killed_at_any_moment_leaves_a_whole_set_or_no_marker() {
    let s = Scratch::new("sigkill");
    // Two runs whose every output differs: the old one in `out`, the new one killed over it.
    let old = scene("", "", "").replace("name = \"t\"", "name = \"old\"");
    // Large outputs on a short run: the writing is a good part of the run's time.
    let new = scene("nx = 300\nny = 200", "", "")
        .replace("name = \"t\"", "name = \"new\"")
        .replace("nx = 20\nny = 1\n", "")
        .replace("t_end = 0.1", "t_end = 0.01")
        .replace("depth = 1.0", "depth = 0.7");
    s.write("old.toml", &old);
    s.write("new.toml", &new);
    for (scene, out) in [("old.toml", "ref-old"), ("new.toml", "ref-new")] {
        let run = talus(&s.0, &["run", scene, "--out", out, "--quiet"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
    }
    let started = std::time::Instant::now();
    let run = talus(&s.0, &["run", "new.toml", "--out", "timed", "--quiet"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let span = started.elapsed().as_secs_f64();
    let (ref_old, ref_new) = (listing(&s.file("ref-old")), listing(&s.file("ref-new")));
    assert_eq!(
        ref_old.keys().collect::<Vec<_>>(),
        ref_new.keys().collect::<Vec<_>>()
    );
    let name = |summary: &[u8]| -> String {
        let v: serde_json::Value = serde_json::from_slice(summary).expect("summary.json parses");
        v["name"].as_str().unwrap_or_default().to_string()
    };
    // The temporaries the killed runs left (their processes are gone).
    let left = std::cell::RefCell::new(std::collections::BTreeMap::<String, Vec<u8>>::new());
    // One kill after `delay` s: which set `out` holds then (None: no marker).
    let trial = |delay: f64| -> Option<String> {
        let out = s.file("out");
        let _ = std::fs::remove_dir_all(&out);
        std::fs::create_dir_all(&out).expect("out");
        for (f, bytes) in &ref_old {
            std::fs::write(out.join(f), bytes).expect("copy the old set");
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_talus"))
            .args(["run", "new.toml", "--out", "out", "--quiet"])
            .current_dir(&s.0)
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("talus starts");
        std::thread::sleep(std::time::Duration::from_secs_f64(delay));
        let _ = child.kill();
        let _ = child.wait();
        let files = listing(&out);
        for (f, bytes) in &files {
            if f.starts_with('.') {
                left.borrow_mut().insert(f.clone(), bytes.clone());
            }
        }
        let which = name(files.get("summary.json")?);
        let reference = if which == "old" { &ref_old } else { &ref_new };
        for (f, bytes) in reference {
            assert!(
                f == "summary.json" || files.get(f) == Some(bytes),
                "killed after {delay:.4} s: summary.json of the {which} run beside another \
                 run's {f}"
            );
        }
        Some(which)
    };
    // Kill times spread over the whole run, then packed between the last kill that found the
    // old set and the first that found the new one: the writing.
    let (mut last_old, mut first_new) = (0.0f64, 1.5 * span);
    let mut seen = std::collections::BTreeMap::<String, usize>::new();
    let trials = 20;
    for k in 0..trials {
        let delay = 1.5 * span * (k as f64 + 0.5) / trials as f64;
        let which = trial(delay);
        match which.as_deref() {
            Some("old") => last_old = last_old.max(delay),
            Some("new") => first_new = first_new.min(delay),
            _ => {}
        }
        *seen
            .entry(which.unwrap_or_else(|| "none".into()))
            .or_default() += 1;
    }
    for k in 0..trials {
        let delay = last_old + (first_new - last_old) * (k as f64 + 0.5) / trials as f64;
        *seen
            .entry(trial(delay).unwrap_or_else(|| "none".into()))
            .or_default() += 1;
    }
    let trials = 2 * trials;
    let left = left.into_inner();
    println!(
        "{trials} kills over a run of {span:.3} s: the sets found {seen:?}; {} temporaries left \
         by kills while writing",
        left.len()
    );
    // The next run completes the set and removes whatever temporaries the kills left.
    for (f, bytes) in &left {
        std::fs::write(s.file("out").join(f), bytes).expect("a killed run's temporary");
    }
    let run = talus(&s.0, &["run", "new.toml", "--out", "out", "--quiet"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let files = listing(&s.file("out"));
    let hidden: Vec<&String> = files.keys().filter(|f| f.starts_with('.')).collect();
    assert!(hidden.is_empty(), "temporaries left: {hidden:?}");
    assert_eq!(name(&files["summary.json"]), "new");
}

/// Class 12 for shapefiles: a release `.shp` is read bounded, and a record whose part or point
/// counts or lengths do not fit the file is refused before anything is sized by them.
#[test]
fn malformed_shapefiles_are_refused_before_allocating() {
    let s = Scratch::new("shapefiles");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/avaframe_avaKot_rel");
    let shp = std::fs::read(data.join("relKot.shp")).expect("relKot.shp");
    for ext in ["shx", "dbf"] {
        std::fs::copy(
            data.join(format!("relKot.{ext}")),
            s.file(&format!("r.{ext}")),
        )
        .expect("copy");
    }
    s.write("dem.asc", &asc(HEADER_2X2, "1 2 3 4"));
    let text = dem_scene("").replace(
        "shape = \"box\"\nx_min = 0.0\nx_max = 1.0\ndepth = 1.0",
        "shape = \"polygon\"\npath = \"r.shp\"\ndepth = 1.0",
    );
    assert!(text.contains("r.shp"));
    // Record 1 starts at byte 100: its content at 108, the part count at 144, the points at 148.
    let set = |bytes: &mut Vec<u8>, at: usize, v: i32, big_endian: bool| {
        let b = if big_endian {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        };
        bytes[at..at + 4].copy_from_slice(&b);
    };
    let cases: Vec<(Vec<u8>, Vec<&str>)> = vec![
        (
            {
                let mut b = shp.clone();
                set(&mut b, 144, -1, false);
                b
            },
            vec!["record 1", "-1 parts"],
        ),
        (
            {
                let mut b = shp.clone();
                set(&mut b, 148, i32::MAX, false);
                b
            },
            vec!["record 1", "2147483647 points"],
        ),
        (
            {
                let mut b = shp.clone();
                set(&mut b, 24, i32::MAX, true);
                b
            },
            vec!["header gives a length"],
        ),
        (
            {
                let mut b = shp.clone();
                set(&mut b, 104, i32::MAX, true);
                b
            },
            vec!["record 1", "past the file"],
        ),
        (shp[..60].to_vec(), vec!["not a shapefile"]),
    ];
    for (bytes, needles) in cases {
        std::fs::write(s.file("r.shp"), &bytes).expect("write r.shp");
        let run = run_scene(&s, &text);
        let mut needles = needles;
        needles.push("r.shp");
        refused(&s, &run, &needles);
    }
}
