//! `talus run SCENE --out DIR` on the binary: the six outputs, their headers and georeference,
//! against the exact solution of the lake at rest (the initial state, for all time) and the
//! conservation of volume; bad scenes exit with status 2, a run that cannot finish with status 3,
//! and neither writes anything.
//!
//! Every test works in its own directory under the system's temporary directory (process id and
//! test name), removed when the test ends.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;
use talus_host::io::raster::Raster;
use talus_host::scene::{Scene, Terrain};

mod common;
use common::{Scratch, talus};

/// `text` with `from` replaced by `to`, which must occur exactly once.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from:?} once in the scene");
    text.replacen(from, to, 1)
}

/// The lake-at-rest scene as `talus case` prints it, shortened to t_end = 1 s (probes every
/// 0.5 s: records at 0, 0.5 and 1 s).
fn lake_scene(dir: &Path) -> String {
    let case = talus(dir, &["case", "lake-at-rest"]);
    assert_eq!(case.code, 0, "{}", case.stderr);
    let text = edit(&case.stdout, "t_end = 5.0 ", "t_end = 1.0 ");
    assert!(text.contains("probe_interval = 0.5 "));
    text
}

/// Ritter's dam break as `talus case` prints it, shortened to t_end = 0.2 s.
fn ritter_scene(dir: &Path) -> String {
    let case = talus(dir, &["case", "ritter-dam-break"]);
    assert_eq!(case.code, 0, "{}", case.stderr);
    edit(&case.stdout, "t_end = 1.0 ", "t_end = 0.2 ")
}

/// A CSV file as its header line and rows of fields.
fn csv(path: &Path) -> (String, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("read the CSV");
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_string();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

fn num(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|e| panic!("{s:?} is not a number: {e}"))
}

/// The bed of the lake scene from its terrain specification (base plane and Gaussian bumps),
/// evaluated here independently of the solver's set-up.
fn lake_bed(scene: &Scene) -> impl Fn(f64, f64) -> f64 + '_ {
    let Terrain::Bumps {
        elevation,
        slope_x_deg,
        bumps,
    } = &scene.terrain
    else {
        panic!("the lake has a bumpy bed");
    };
    move |x, y| {
        let mut z = elevation - slope_x_deg.to_radians().tan() * x;
        for b in bumps {
            let r2 = (x - b.x).powi(2) + (y - b.y).powi(2);
            z += b.height * (-r2 / (2.0 * b.radius * b.radius)).exp();
        }
        z
    }
}

/// The exact solution of the lake at rest: depth max(0, level − z_b), velocity 0.
const LEVEL: f64 = 0.5;

/// Round-off bound for depths and levels of order 1 m after ~100 steps of a few dozen
/// floating-point operations each: 1e-12 m is four orders of magnitude above f64's 2.2e-16 per
/// operation, and far below any physical motion a wrong scheme would produce (a spurious
/// velocity of 1 mm/s over 1 s moves the surface by ~1e-4 m).
const ROUND_OFF: f64 = 1e-12;

#[test]
fn lake_at_rest_writes_every_output_and_stays_at_rest() {
    let s = Scratch::new("lake");
    let text = lake_scene(s.path());
    std::fs::write(s.file("s.toml"), &text).unwrap();
    let run = talus(
        s.path(),
        &["run", "s.toml", "--out", "out", "--threads", "2", "--quiet"],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stderr.is_empty(), "--quiet: {}", run.stderr);
    // Exactly the twelve outputs, no temporaries (an analytic terrain has no coordinate system:
    // no .prj).
    assert_eq!(
        s.listing("out"),
        [
            "arrival_time.asc",
            "final.csv",
            "final_depth.asc",
            "peak_basal_pressure.asc",
            "peak_depth.asc",
            "peak_depth.png",
            "peak_pressure.asc",
            "peak_pressure.png",
            "peak_speed.asc",
            "peak_speed.png",
            "probes.csv",
            "summary.json"
        ]
    );
    let scene = Scene::from_toml(&text, "lake").unwrap();
    let (nx, ny, dx) = (scene.grid.nx, scene.grid.ny, scene.grid.dx);
    assert_eq!((nx, ny, dx), (60, 40, 0.1));
    let bed = lake_bed(&scene);
    let centre = |k: usize| (((k % nx) as f64 + 0.5) * dx, ((k / nx) as f64 + 0.5) * dx);
    let exact_depth = |k: usize| {
        let (x, y) = centre(k);
        (LEVEL - bed(x, y)).max(0.0)
    };

    // summary.json: the keys, the run's size, and volume conservation (walls, water: the volume
    // Σ h dx dy is conserved by the finite-volume update to round-off).
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(s.file("out/summary.json")).unwrap()).unwrap();
    for key in [
        "name",
        "t_end",
        "steps",
        "cells",
        "nx",
        "ny",
        "dx",
        "dy",
        "threads",
        "scheme",
        "material",
        "mass_initial",
        "mass_final",
        "mass_relative_change",
        "max_courant",
        "clamped_cells",
        "max_depth",
        "affected_area",
        "runout_extent",
        "wall_seconds",
    ] {
        assert!(summary.get(key).is_some(), "summary.json has no {key}");
    }
    let get = |k: &str| summary[k].as_f64().unwrap();
    assert_eq!(summary["name"], "lake-at-rest");
    assert_eq!(get("t_end"), 1.0, "the last step lands on t_end");
    assert_eq!(get("cells"), (nx * ny) as f64);
    assert_eq!(get("threads"), 2.0);
    assert!(get("steps") >= 1.0);
    assert!(get("max_courant") <= 0.45 + 1e-12, "CFL 0.45");
    assert_eq!(summary["scheme"]["flux"], "hllc");
    assert_eq!(summary["material"]["kind"], "water");
    let (m0, m1) = (get("mass_initial"), get("mass_final"));
    assert!(
        (m1 - m0).abs() <= 1e-12 * m0,
        "volume {m0} -> {m1} m^3 (relative {:e})",
        (m1 - m0) / m0
    );
    // The initial volume is the lake's, Σ max(0, level − z_b) dx dy over the cell centres. The
    // sum of 2400 terms of order 0.5 m x 0.01 m^2 is exact to ~1e-13 relative.
    let lake_volume: f64 = (0..nx * ny).map(exact_depth).sum::<f64>() * dx * dx;
    assert!(
        (m0 - lake_volume).abs() <= 1e-12 * lake_volume,
        "{m0} against {lake_volume} m^3"
    );
    // Still water everywhere: the maximum depth is the lake's deepest cell.
    let deepest = (0..nx * ny).map(exact_depth).fold(0.0, f64::max);
    assert!((get("max_depth") - deepest).abs() <= ROUND_OFF);

    // final.csv: header, one row per cell from south to north with x fastest, and the exact
    // solution: h = max(0, level − z_b), u = v = 0, pb = h (at rest the bed pressure is
    // hydrostatic in any depth-averaged model).
    let (header, rows) = csv(&s.file("out/final.csv"));
    assert_eq!(header, "x,y,zb,h,u,v,pb");
    assert_eq!(rows.len(), nx * ny);
    for (k, row) in rows.iter().enumerate() {
        let v: Vec<f64> = row.iter().map(|c| num(c)).collect();
        let (x, y) = centre(k);
        assert!(
            (v[0] - x).abs() < 1e-9 && (v[1] - y).abs() < 1e-9,
            "row {k}"
        );
        assert!((v[2] - bed(x, y)).abs() < ROUND_OFF, "z_b at row {k}");
        assert!((v[3] - exact_depth(k)).abs() < ROUND_OFF, "h at row {k}");
        assert!(
            v[4].abs() < ROUND_OFF && v[5].abs() < ROUND_OFF,
            "u, v at row {k}: {row:?}"
        );
        assert!((v[6] - v[3]).abs() < ROUND_OFF, "pb at row {k}");
    }

    // probes.csv: header, the records at t = 0, 0.5 and 1 s for both probes, at the cells that
    // contain them, with the exact solution.
    let (header, rows) = csv(&s.file("out/probes.csv"));
    assert_eq!(header, "t,probe,x,y,h,u,v,pb");
    let mut times: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for row in &rows {
        let p = scene.probes.iter().find(|p| p.name == row[1]).unwrap();
        assert_eq!((num(&row[2]), num(&row[3])), (p.x, p.y));
        let (i, j) = ((p.x / dx).floor() as usize, (p.y / dx).floor() as usize);
        let h = exact_depth(j * nx + i);
        assert!((num(&row[4]) - h).abs() < ROUND_OFF, "{row:?}");
        assert!(num(&row[5]).abs() < ROUND_OFF && num(&row[6]).abs() < ROUND_OFF);
        assert!((num(&row[7]) - h).abs() < ROUND_OFF);
        times.entry(row[1].clone()).or_default().push(num(&row[0]));
    }
    assert_eq!(times.len(), 2);
    for t in times.values() {
        assert_eq!(t, &[0.0, 0.5, 1.0]);
    }

    // The rasters: the scene's grid and georeference, the lake's depths (dry cells 0).
    for name in ["peak_depth.asc", "final_depth.asc"] {
        let text = std::fs::read_to_string(s.file(&format!("out/{name}"))).unwrap();
        let r = Raster::parse(&text, name).unwrap();
        assert_eq!((r.ncols, r.nrows), (nx, ny));
        assert_eq!(
            (r.georef.xll, r.georef.yll, r.georef.cellsize),
            (0.0, 0.0, dx)
        );
        for (k, h) in r.data.iter().enumerate() {
            assert!((h - exact_depth(k)).abs() < ROUND_OFF, "{name} cell {k}");
        }
        assert!(r.data.contains(&0.0), "the islands are dry: 0");
    }
    // The peaks of a lake at rest: no speed, no impact pressure, the hydrostatic basal
    // pressure ρ g h (water: ρ = 1000 kg/m³), and every wet cell arrived at t = 0.
    let raster = |name: &str| {
        let text = std::fs::read_to_string(s.file(&format!("out/{name}"))).unwrap();
        Raster::parse(&text, name).unwrap()
    };
    let (speed, pressure) = (raster("peak_speed.asc"), raster("peak_pressure.asc"));
    assert!(speed.data.iter().all(|&u| u.abs() < ROUND_OFF));
    assert!(pressure.data.iter().all(|&p| p.abs() < ROUND_OFF));
    let (basal, arrival) = (
        raster("peak_basal_pressure.asc"),
        raster("arrival_time.asc"),
    );
    for k in 0..nx * ny {
        let h = exact_depth(k);
        assert!(
            (basal.data[k] - 1000.0 * 9.81 * h).abs() < 1e-9 * (1.0 + h),
            "cell {k}"
        );
        if h > 0.01 {
            assert_eq!(arrival.data[k], 0.0, "cell {k}");
        } else if h == 0.0 {
            assert!(arrival.data[k].is_nan(), "cell {k}: dry, never reached");
        }
    }
    let png = std::fs::read(s.file("out/peak_depth.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn a_one_dimensional_scene_runs_and_conserves_its_volume() {
    // Ritter's dam break, shortened to 0.2 s: the front (at 10 + 2 (g h0)^(1/2) t = 11.25 m) and
    // the rarefaction (back to 10 − (g h0)^(1/2) t = 9.37 m) stay far from the open ends at 0
    // and 20 m, so the volume is conserved to round-off.
    let s = Scratch::new("ritter");
    let text = ritter_scene(s.path());
    std::fs::write(s.file("s.toml"), &text).unwrap();
    let run = talus(s.path(), &["run", "s.toml", "--out", "out", "--quiet"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(s.listing("out").len(), 12);
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(s.file("out/summary.json")).unwrap()).unwrap();
    let (m0, m1) = (
        summary["mass_initial"].as_f64().unwrap(),
        summary["mass_final"].as_f64().unwrap(),
    );
    // h0 = 1 m over 10 m, one cell of 5 cm wide.
    assert!((m0 - 10.0 * 0.05).abs() < 1e-12);
    assert!((m1 - m0).abs() <= 1e-12 * m0, "{m0} -> {m1}");
    let (_, rows) = csv(&s.file("out/final.csv"));
    assert_eq!(rows.len(), 400);
    // Nothing beyond the front at 11.25 m (plus 15 cells for the numerical front, which a
    // second-order scheme smears over a few cells).
    for row in &rows {
        if num(&row[0]) > 12.0 {
            assert_eq!(num(&row[3]), 0.0, "{row:?}");
        }
    }
}

#[test]
fn without_maps_a_run_writes_the_rest_unchanged_and_removes_earlier_outputs() {
    // Ritter's dam break to 0.2 s with its maps, then with `run.maps = false` into the same
    // directory: the three maps are gone, every other file is the first run's byte for byte
    // (summary.json but its wall time).
    let s = Scratch::new("nomaps");
    let text = ritter_scene(s.path());
    std::fs::write(s.file("maps.toml"), &text).unwrap();
    std::fs::write(
        s.file("none.toml"),
        edit(&text, "[run]\n", "[run]\nmaps = false\n"),
    )
    .unwrap();
    let read_all = |dir: &str| -> BTreeMap<String, Vec<u8>> {
        s.listing(dir)
            .into_iter()
            .map(|name| {
                let bytes = std::fs::read(s.file(&format!("{dir}/{name}"))).unwrap();
                (name, bytes)
            })
            .collect()
    };
    let with = talus(s.path(), &["run", "maps.toml", "--out", "out", "--quiet"]);
    assert_eq!(with.code, 0, "{}", with.stderr);
    let before = read_all("out");
    assert_eq!(before.len(), 12);
    let without = talus(s.path(), &["run", "none.toml", "--out", "out", "--quiet"]);
    assert_eq!(without.code, 0, "{}", without.stderr);
    let after = read_all("out");
    let maps = ["peak_depth.png", "peak_pressure.png", "peak_speed.png"];
    assert_eq!(
        before
            .keys()
            .filter(|k| !maps.contains(&k.as_str()))
            .collect::<Vec<_>>(),
        after.keys().collect::<Vec<_>>()
    );
    let summary = |bytes: &[u8]| {
        let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
        v.as_object_mut().unwrap().remove("wall_seconds");
        v
    };
    for (name, bytes) in &after {
        if name == "summary.json" {
            assert_eq!(summary(bytes), summary(&before[name]));
        } else {
            assert!(bytes == &before[name], "{name} differs without maps");
        }
    }
    // An earlier run's snapshot rasters go the same way: a run with a snapshot at 0.1 s, then
    // the run without maps and snapshots leaves what it left above.
    std::fs::write(
        s.file("snap.toml"),
        edit(&text, "[run]\n", "[run]\nsnapshot_times = [0.1]\n"),
    )
    .unwrap();
    let snap = talus(s.path(), &["run", "snap.toml", "--out", "out", "--quiet"]);
    assert_eq!(snap.code, 0, "{}", snap.stderr);
    let snapped = s.listing("out");
    assert!(
        snapped.iter().any(|n| n.starts_with("depth_t")),
        "{snapped:?}"
    );
    assert!(
        snapped.iter().any(|n| n.starts_with("speed_t")),
        "{snapped:?}"
    );
    let again = talus(s.path(), &["run", "none.toml", "--out", "out", "--quiet"]);
    assert_eq!(again.code, 0, "{}", again.stderr);
    assert_eq!(s.listing("out"), after.keys().cloned().collect::<Vec<_>>());
}

#[test]
fn bad_scenes_exit_2_and_write_nothing() {
    let s = Scratch::new("bad");
    let text = lake_scene(s.path());
    let cases = [
        // A value out of range: the Courant number.
        ("cfl.toml", edit(&text, "cfl = 0.45 ", "cfl = 0.9 "), "cfl"),
        // A key that does not exist.
        (
            "key.toml",
            edit(&text, "cfl = 0.45 ", "cfl = 0.45\ncfl_typo = 1.0\n"),
            "cfl_typo",
        ),
        // A probe outside the grid.
        (
            "probe.toml",
            edit(&text, "x = 1.0                # (m)", "x = 99.0"),
            "probe",
        ),
        // A negative end time.
        (
            "tend.toml",
            edit(&text, "t_end = 1.0 ", "t_end = -1.0 "),
            "t_end",
        ),
    ];
    for (name, scene, word) in &cases {
        std::fs::write(s.file(name), scene).unwrap();
        let run = talus(s.path(), &["run", name, "--out", "out"]);
        assert_eq!(run.code, 2, "{name}: {}", run.stderr);
        assert_eq!(run.stderr.lines().count(), 1, "{name}: {}", run.stderr);
        assert!(run.stderr.contains(word), "{name}: {}", run.stderr);
        assert!(!s.file("out").exists(), "{name} wrote something");
    }
    // A missing scene file.
    let run = talus(s.path(), &["run", "missing.toml", "--out", "out"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("missing.toml"), "{}", run.stderr);
    // Zero threads.
    std::fs::write(s.file("s.toml"), &text).unwrap();
    let run = talus(
        s.path(),
        &["run", "s.toml", "--out", "out", "--threads", "0"],
    );
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("--threads"), "{}", run.stderr);
    assert!(!s.file("out").exists());
}

/// The summary of a run's outputs.
fn summary_of(s: &Scratch) -> serde_json::Value {
    let bytes = std::fs::read(s.file("out/summary.json")).expect("summary.json is written");
    serde_json::from_slice(&bytes).expect("summary.json is JSON")
}

#[test]
fn a_run_stopped_by_its_step_budget_writes_what_it_has_marked_incomplete() {
    let s = Scratch::new("budget-stop");
    let case = talus(s.path(), &["case", "ritter-dam-break"]);
    let text = case.stdout.replace("[run]\n", "[run]\nmax_steps = 5\n");
    assert!(text.contains("max_steps = 5"));
    std::fs::write(s.file("s.toml"), &text).unwrap();
    let run = talus(s.path(), &["run", "s.toml", "--out", "out", "--quiet"]);
    assert_eq!(run.code, 3, "{}", run.stderr);
    assert!(run.stderr.contains("step budget"), "{}", run.stderr);
    // The twelve outputs and the checkpoint of the state it stopped at.
    assert_eq!(s.listing("out").len(), 13);
    assert!(s.file("out/checkpoint.bin").is_file());
    let summary = summary_of(&s);
    assert_eq!(summary["complete"], false);
    assert!(summary["stopped"].as_str().unwrap().contains("step budget"));
    assert_eq!(summary["steps"], 5);
    // The volume of the state it stopped at, conserved between the walls of the dam break's
    // first steps.
    let (m0, m1) = (
        summary["mass_initial"].as_f64().unwrap(),
        summary["mass_final"].as_f64().unwrap(),
    );
    assert!((m1 - m0).abs() < 1e-12 * m0);
}

#[test]
fn a_run_stopped_by_sigterm_writes_what_it_has_marked_incomplete() {
    // The cylinder collapse made long (t_end = 1000 s: minutes of work), terminated after 2 s.
    let s = Scratch::new("sigterm");
    let case = talus(s.path(), &["case", "cylinder-collapse"]);
    let text = case
        .stdout
        .lines()
        .map(|l| {
            if l.starts_with("t_end") {
                "t_end = 1000.0".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(s.file("s.toml"), &text).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["run", "s.toml", "--out", "out", "--quiet"])
        .current_dir(s.path())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_secs(2));
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    assert_eq!(
        status.code(),
        Some(128 + 15),
        "exit status 143 after SIGTERM"
    );
    assert_eq!(
        s.listing("out").len(),
        13,
        "every output written, and the checkpoint"
    );
    let summary = summary_of(&s);
    assert_eq!(summary["complete"], false);
    assert!(summary["stopped"].as_str().unwrap().contains("signal 15"));
    let t = summary["t_end"].as_f64().unwrap();
    assert!(t > 0.0 && t < 1000.0, "stopped at {t} s");
    // The rasters are whole: one value per cell of the 120 x 120 grid.
    let text = std::fs::read_to_string(s.file("out/peak_depth.asc")).unwrap();
    let r = Raster::parse(&text, "peak_depth.asc").unwrap();
    assert_eq!(r.data.len(), 120 * 120);
}

/// A cfl at the second stage's Courant limit (0.5) leaves no headroom for wave speeds that grow
/// within a step, so most steps are done twice: measured on the granular incline, 552 retries
/// in 581 steps at cfl = 0.5 against none in 640 at the default 0.45. `talus run` says so and
/// names the cfl; at the default it says nothing.
#[test]
fn a_cfl_that_redoes_most_steps_is_warned_about() {
    let s = Scratch::new("cfl");
    let case = talus(s.path(), &["case", "granular-incline"]);
    assert_eq!(case.code, 0, "{}", case.stderr);
    for (cfl, warned) in [(0.5, true), (0.45, false)] {
        let text = edit(&case.stdout, "cfl = 0.45", &format!("cfl = {cfl}"));
        std::fs::write(s.file("s.toml"), &text).unwrap();
        let run = talus(s.path(), &["run", "s.toml", "--out", "out"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let summary = summary_of(&s);
        let (steps, retries) = (
            summary["steps"].as_u64().unwrap(),
            summary["step_retries"].as_u64().unwrap(),
        );
        println!("cfl {cfl}: {retries} retries in {steps} steps");
        assert_eq!(retries * 4 > steps, warned, "{retries} of {steps}");
        assert_eq!(
            run.stderr.contains("numerics.cfl = 0.5"),
            warned,
            "{}",
            run.stderr
        );
    }
}

/// The README's table of the work at each cfl: steps and retries of three canonical cases at
/// cfl 0.45-0.5, printed. Asserted where the README concludes: the work (steps + retries) at 0.5
/// is at least 1.5 times the least of the others on each case.
#[test]
#[ignore = "the README's cfl table"]
fn cfl_sweep() {
    let s = Scratch::new("cfl-sweep");
    for name in ["ritter-dam-break", "granular-stop", "granular-incline"] {
        let case = talus(s.path(), &["case", name]);
        assert_eq!(case.code, 0, "{}", case.stderr);
        let mut work = Vec::new();
        for cfl in [0.45, 0.47, 0.48, 0.49, 0.5] {
            let text = edit(&case.stdout, "cfl = 0.45", &format!("cfl = {cfl}"));
            std::fs::write(s.file("s.toml"), &text).unwrap();
            let run = talus(
                s.path(),
                &["run", "s.toml", "--out", "out", "--quiet", "--threads", "1"],
            );
            assert_eq!(run.code, 0, "{}", run.stderr);
            let summary = summary_of(&s);
            let (steps, retries) = (
                summary["steps"].as_u64().unwrap(),
                summary["step_retries"].as_u64().unwrap(),
            );
            println!("{name}, cfl {cfl}: {steps} + {retries}");
            work.push(steps + retries);
        }
        let least = work[..4].iter().copied().min().unwrap();
        assert!(work[4] as f64 >= 1.5 * least as f64, "{name}: {work:?}");
    }
}
