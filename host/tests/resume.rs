//! Checkpoints and `talus run --resume`: a run restored from a checkpoint into a freshly built
//! scene ends bit for bit where the uninterrupted run ends (hydrostatic, Boussinesq and
//! entraining scenes, from a record time and from a step-budget stop between record times);
//! the binary stopped by SIGTERM leaves a complete output set marked incomplete and a checkpoint,
//! and `talus run --resume` writes the uninterrupted run's files byte for byte; checkpoints of
//! another scene, of changed inputs or corrupted ones are refused. Snapshot rasters at chosen
//! times hold the state the probes saw at those times and, at t_end, the final depth.
//!
//! Every test works in its own directory under the system's temporary directory (process id and
//! test name), removed when the test ends.

use std::path::Path;
use std::process::Command;
use talus_host::scene::{Pressure, Scene};
use talus_host::simulate::checkpoint::{Checkpoint, FILE, Origin};
use talus_host::simulate::{Options, RunResult, RunState, simulate_from};

mod common;
use common::{Scratch, talus};

const ONE_THREAD: Options = Options {
    threads: Some(1),
    progress: false,
};

/// A canonical case made small: `n` × `n` cells over the same box where it is 2-D.
fn case(name: &str) -> Scene {
    talus_host::scene::cases::scene(name).expect("a canonical case")
}

fn cylinder(n: usize) -> Scene {
    let mut s = case("cylinder-collapse");
    s.grid.dx *= s.grid.nx as f64 / n as f64;
    s.grid.nx = n;
    s.grid.ny = n;
    s
}

/// Every f64 of a run's result as bits, named, `threads` and `wall_seconds` aside. The pattern
/// names every field, so a field added to [`RunResult`] must be added here.
fn bits(r: &RunResult) -> Vec<(String, u64)> {
    let RunResult {
        t_end,
        steps,
        threads: _,
        mass_initial,
        mass_final,
        entrained,
        outflow,
        max_courant,
        dt_min,
        dt_max,
        clamped,
        retries,
        max_depth,
        flow_depth,
        peak_speed,
        peak_basal,
        arrival,
        probes,
        snapshots,
        nh_worst_residual,
        wall_seconds: _,
        stopped,
    } = r;
    let mut out: Vec<(String, u64)> = vec![
        ("t_end".into(), t_end.to_bits()),
        ("steps".into(), *steps),
        ("mass_initial".into(), mass_initial.to_bits()),
        ("mass_final".into(), mass_final.to_bits()),
        ("entrained".into(), entrained.to_bits()),
        ("outflow".into(), outflow.to_bits()),
        ("max_courant".into(), max_courant.to_bits()),
        ("dt_min".into(), dt_min.to_bits()),
        ("dt_max".into(), dt_max.to_bits()),
        ("clamped".into(), *clamped),
        ("retries".into(), *retries),
        ("flow_depth".into(), flow_depth.to_bits()),
        (
            "nh_worst_residual".into(),
            nh_worst_residual.map_or(u64::MAX, f64::to_bits),
        ),
        ("stopped".into(), u64::from(stopped.is_some())),
    ];
    for (name, field) in [
        ("max_depth", max_depth),
        ("peak_speed", peak_speed),
        ("peak_basal", peak_basal),
        ("arrival", arrival),
    ] {
        out.extend(
            field
                .iter()
                .enumerate()
                .map(|(k, v)| (format!("{name}[{k}]"), v.to_bits())),
        );
    }
    for (k, p) in probes.iter().enumerate() {
        for (name, v) in [("t", p.t), ("h", p.h), ("u", p.u), ("v", p.v), ("pb", p.pb)] {
            out.push((format!("probes[{k}].{name}"), v.to_bits()));
        }
        out.push((format!("probes[{k}].probe"), p.probe as u64));
    }
    for (k, s) in snapshots.iter().enumerate() {
        out.push((format!("snapshots[{k}].at"), s.at.to_bits()));
        out.push((format!("snapshots[{k}].t"), s.t.to_bits()));
        for (name, field) in [("depth", &s.depth), ("speed", &s.speed)] {
            out.extend(
                field
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (format!("snapshots[{k}].{name}[{i}]"), v.to_bits())),
            );
        }
    }
    out
}

/// The grid's carried state (time, cells, erodible layer, the correction's warm start) as bits.
fn grid_bits(b: &talus_host::scene::Built) -> Vec<u64> {
    let c = b.grid.carried();
    let mut out = vec![c.t.to_bits()];
    out.extend(c.cells.iter().flatten().map(|v| v.to_bits()));
    out.extend(c.erodible.iter().map(|v| v.to_bits()));
    for a in [&c.nh.ax, &c.nh.ay, &c.nh.pnh] {
        out.extend(a.iter().map(|v| v.to_bits()));
    }
    out.extend(c.nh.residual.iter().map(|v| v.to_bits()));
    out
}

fn assert_same(a: &RunResult, b: &RunResult, what: &str) {
    let (a, b) = (bits(a), bits(b));
    assert_eq!(a.len(), b.len(), "{what}: the results differ in size");
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert_eq!(x, y, "{what}: {name} differs");
    }
}

/// Writes `scene` to `dir/s.toml` and reads its origin back, as `talus run` does.
fn origin_of(scene: &Scene, s: &Scratch) -> Origin {
    let path = s.file("s.toml");
    std::fs::write(&path, scene.to_toml()).expect("write the scene");
    Origin::read(&path).expect("read the scene").0
}

/// Runs `scene` uninterrupted, keeping the bytes of every checkpoint it writes; then, from the
/// `pick`-th checkpoint decoded from its bytes, a freshly built scene continues to the end. Both
/// must end in the same grid state and result, bit for bit. A second continuation from the same
/// checkpoint, with `tamper` applied to it, is returned, so that a test can show that what it
/// tampers with matters.
fn resumes_bit_identically(
    test: &str,
    scene: &Scene,
    pick: usize,
    tamper: Option<&dyn Fn(&mut Checkpoint)>,
) -> Option<RunResult> {
    let s = Scratch::new(test);
    let origin = origin_of(scene, &s);
    let mut whole = scene.build(&origin.base).expect("build");
    let mut saved: Vec<Vec<u8>> = Vec::new();
    let mut sink = |b: &talus_host::scene::Built, st: &RunState| {
        saved.push(Checkpoint::of(&origin, b, st).to_bytes()?);
        Ok(())
    };
    let a = simulate_from(&mut whole, &ONE_THREAD, None, &mut sink).expect("run");
    assert!(a.stopped.is_none(), "{test}: the run completes");
    assert!(
        saved.len() > pick,
        "{test}: {} checkpoints, wanted number {pick}",
        saved.len()
    );
    let resume = |ck: Checkpoint| {
        let mut fresh = scene.build(&origin.base).expect("build again");
        let state = ck.restore(&mut fresh, "the test's").expect("restore");
        assert!(state.steps > 0 && state.steps < a.steps, "{test}: mid-run");
        let r = simulate_from(&mut fresh, &ONE_THREAD, Some(state), &mut |_, _| Ok(()))
            .expect("resumed run");
        (r, fresh)
    };
    let ck = Checkpoint::from_bytes(&saved[pick], "the test's").expect("decode");
    let t_ck = ck.grid.t;
    assert!(
        t_ck > 0.0 && t_ck < scene.run.t_end,
        "{test}: checkpoint at {t_ck} s"
    );
    let (b, fresh) = resume(ck.clone());
    assert_same(&a, &b, test);
    assert_eq!(grid_bits(&whole), grid_bits(&fresh), "{test}: the grid");
    tamper.map(|f| {
        let mut ck = ck;
        f(&mut ck);
        resume(ck).0
    })
}

#[test]
fn a_hydrostatic_run_resumes_bit_identically() {
    let mut scene = cylinder(40);
    scene.run.t_end = 1.0;
    scene.run.checkpoint_interval = Some(0.25);
    scene.run.snapshot_times = vec![0.15, 0.6, 1.0];
    resumes_bit_identically("hydrostatic", &scene, 1, None);
}

#[test]
fn a_boussinesq_run_resumes_bit_identically_and_needs_its_warm_start() {
    let mut scene = cylinder(30);
    scene.numerics.pressure = Pressure::Boussinesq;
    scene.run.t_end = 0.6;
    scene.run.checkpoint_interval = Some(0.2);
    scene.run.snapshot_times = vec![0.45];
    let cold = |ck: &mut Checkpoint| {
        ck.grid.nh.ax.iter_mut().for_each(|v| *v = 0.0);
        ck.grid.nh.ay.iter_mut().for_each(|v| *v = 0.0);
    };
    let without = resumes_bit_identically("boussinesq", &scene, 0, Some(&cold))
        .expect("the cold continuation");
    // The control: the same continuation with the warm start of the correction zeroed ends
    // elsewhere, so the checkpoint's warm start is what makes the resumed run identical.
    let mut whole = scene.build(Path::new(".")).expect("build");
    let a = simulate_from(&mut whole, &ONE_THREAD, None, &mut |_, _| Ok(())).expect("run");
    assert_ne!(
        bits(&a),
        bits(&without),
        "a cold warm start changes the run"
    );
}

#[test]
fn an_entraining_run_resumes_bit_identically() {
    let mut scene = case("entrainment-slide");
    scene.run.t_end = 2.0;
    scene.run.checkpoint_interval = Some(0.5);
    resumes_bit_identically("entrainment", &scene, 1, None);
}

/// A run stopped by its step budget between record times checkpoints its last good state; the
/// scene with the budget lifted, restored from it, ends where the uninterrupted run ends.
#[test]
fn a_run_stopped_between_record_times_resumes_bit_identically() {
    let s = Scratch::new("budget");
    let scene = cylinder(40);
    let origin = origin_of(&scene, &s);
    let mut whole = scene.build(&origin.base).expect("build");
    let a = simulate_from(&mut whole, &ONE_THREAD, None, &mut |_, _| Ok(())).expect("run");
    // A budget that ends between record times (one that ends on a step landing on a probe
    // time stops there, before the next step).
    let on_probe_time = |t: f64| (0..=20).any(|k| k as f64 * scene.run.probe_interval == t);
    let mut found = None;
    for budget in a.steps / 2..a.steps {
        let mut short = scene.clone();
        short.run.max_steps = budget;
        let mut stopped = short.build(&origin.base).expect("build");
        let mut saved = Vec::new();
        let mut sink = |b: &talus_host::scene::Built, st: &RunState| {
            saved.push(Checkpoint::of(&origin, b, st).to_bytes()?);
            Ok(())
        };
        let r = simulate_from(&mut stopped, &ONE_THREAD, None, &mut sink).expect("run");
        assert!(r.stopped.is_some() && r.steps == budget);
        assert_eq!(saved.len(), 1, "one checkpoint, at the stop");
        if !on_probe_time(r.t_end) {
            found = Some(saved.remove(0));
            break;
        }
    }
    let bytes = found.expect("a budget that stops between record times");
    let ck = Checkpoint::from_bytes(&bytes, "the test's").expect("decode");
    assert!(!on_probe_time(ck.grid.t));
    let mut fresh = scene.build(&origin.base).expect("build");
    let state = ck.restore(&mut fresh, "the test's").expect("restore");
    let b = simulate_from(&mut fresh, &ONE_THREAD, Some(state), &mut |_, _| Ok(())).expect("run");
    assert_same(&a, &b, "budget");
    assert_eq!(grid_bits(&whole), grid_bits(&fresh));
}

/// Checkpoints change no step: a run that writes them gives the result of one that does not.
/// Snapshots at a probe time and at t_end are taken where the steps land anyway (no step
/// changes either); one between probe times is landed on exactly. A snapshot holds what the
/// probes saw at its time, and the one at t_end the final depth, also as written.
#[test]
fn snapshots_hold_the_probed_and_the_final_state_and_checkpoints_change_no_step() {
    let mut plain = cylinder(40);
    plain.run.t_end = 1.0;
    let mut with = plain.clone();
    with.run.checkpoint_interval = Some(0.2);
    with.run.snapshot_times = vec![0.3, 1.0];
    let run = |scene: &Scene| {
        let mut b = scene.build(Path::new(".")).expect("build");
        let mut count = 0;
        let r = simulate_from(&mut b, &ONE_THREAD, None, &mut |_, _| {
            count += 1;
            Ok(())
        })
        .expect("run");
        (r, b, count)
    };
    let (p, _, none) = run(&plain);
    let (w, built, checkpoints) = run(&with);
    assert_eq!(none, 0, "no interval: no checkpoint");
    assert_eq!(checkpoints, 4, "at 0.2, 0.4, 0.6 and 0.8 s");
    let mut w_bare = w.clone();
    w_bare.snapshots.clear();
    assert_same(&p, &w_bare, "with checkpoints and merged snapshots");
    // The snapshot at 0.3 s is taken at the third probe time (3 x 0.1 s), where the probes are.
    let [at_probe, at_end] = &w.snapshots[..] else {
        panic!("two snapshots: {}", w.snapshots.len());
    };
    assert_eq!((at_probe.at, at_probe.t), (0.3, 3.0 * 0.1));
    assert_eq!((at_end.at, at_end.t), (1.0, 1.0));
    let cells: Vec<usize> = with
        .probes
        .iter()
        .map(|q| talus_host::simulate::cell_index(&built, q.x, q.y))
        .collect();
    let seen: Vec<_> = w.probes.iter().filter(|q| q.t == at_probe.t).collect();
    assert_eq!(seen.len(), cells.len());
    for q in seen {
        let k = cells[q.probe];
        assert!(q.h > 0.0, "probe {} is wet", q.probe);
        assert_eq!(at_probe.depth[k].to_bits(), q.h.to_bits());
        assert_eq!(at_probe.speed[k].to_bits(), q.u.hypot(q.v).to_bits());
    }
    let depth: Vec<f64> = built.grid.cells().iter().map(|c| c.h).collect();
    assert_eq!(at_end.depth, depth);
    let files = talus_host::simulate::outputs::render_outputs(&built, &w).expect("render");
    let file = |name: &str| {
        files
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, b)| b.clone())
            .unwrap_or_else(|| panic!("no {name}"))
    };
    assert_eq!(file("depth_t1.0.asc"), file("final_depth.asc"));
    assert!(files.iter().any(|(n, _)| n == "speed_t0.3.asc"));
    // A snapshot between probe times is landed on exactly.
    let mut between = plain.clone();
    between.run.snapshot_times = vec![0.35];
    let (r, _, _) = run(&between);
    assert_eq!(r.snapshots[0].t, 0.35);
    let times = |r: &RunResult| r.probes.iter().map(|q| q.t).collect::<Vec<_>>();
    assert_eq!(times(&r), times(&p), "the probe times are kept");
}

#[test]
fn snapshot_labels_sort_and_are_distinct() {
    use talus_host::simulate::outputs::snapshot_labels;
    assert_eq!(
        snapshot_labels(&[2.5, 10.0, 60.0], 100.0),
        ["002.5", "010.0", "060.0"]
    );
    assert_eq!(snapshot_labels(&[1.0, 2.0], 2.0), ["1", "2"]);
    assert_eq!(
        snapshot_labels(&[0.05, 0.1, 0.30000000000000004], 1.0),
        [
            "0.05000000000000000",
            "0.10000000000000000",
            "0.30000000000000004"
        ]
    );
}

/// Bad checkpoint settings are named with their value and range.
#[test]
fn bad_checkpoint_and_snapshot_settings_are_refused_by_name() {
    let build = |f: &dyn Fn(&mut Scene)| {
        let mut s = cylinder(10);
        f(&mut s);
        s.build(Path::new(".")).err().map(|e| (e.code, e.message))
    };
    let (code, msg) = build(&|s| s.run.checkpoint_interval = Some(-1.0)).expect("refused");
    assert_eq!(code, 2);
    assert!(
        msg.contains("checkpoint_interval") && msg.contains("-1"),
        "{msg}"
    );
    for (times, bad) in [
        (vec![0.5, 0.5], "0.5"),
        (vec![0.0], "0"),
        (vec![3.0], "3"),
        (vec![0.2, f64::NAN], "NaN"),
    ] {
        let (code, msg) = build(&|s| s.run.snapshot_times = times.clone()).expect("refused");
        assert_eq!(code, 2);
        assert!(
            msg.contains("snapshot_times") && msg.contains(bad) && msg.contains("t_end = 2"),
            "{msg}"
        );
    }
}

/// A checkpoint names its scene and inputs: another text or a changed input file is refused,
/// naming which.
#[test]
fn a_checkpoint_of_other_inputs_is_refused() {
    let s = Scratch::new("inputs");
    let dem = |z: f64| {
        format!(
            "ncols 4\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n{z} 0 0 0\n0 0 0 0\n"
        )
    };
    std::fs::write(s.file("dem.asc"), dem(0.0)).expect("write");
    let text = "name = \"d\"\n[terrain]\nkind = \"dem\"\npath = \"dem.asc\"\n[material]\nkind = \"water\"\n[run]\nt_end = 1.0\n";
    std::fs::write(s.file("s.toml"), text).expect("write");
    let (origin, scene) = Origin::read(&s.file("s.toml")).expect("read");
    assert_eq!(origin.inputs.len(), 1, "{:?}", origin.inputs);
    let built = scene.build(&origin.base).expect("build");
    let state = RunState::start(&built).expect("start");
    let ck = Checkpoint::of(&origin, &built, &state);
    ck.check_origin(&origin, "ck").expect("its own origin");
    // A .prj beside the DEM is an input too.
    std::fs::write(s.file("dem.prj"), "LOCAL_CS[\"x\"]").expect("write");
    let e = ck
        .check_origin(&Origin::read(&s.file("s.toml")).expect("read").0, "ck")
        .expect_err("a new input");
    assert!(e.message.contains("dem.prj"), "{}", e.message);
    std::fs::remove_file(s.file("dem.prj")).expect("remove");
    std::fs::write(s.file("dem.asc"), dem(1.0)).expect("write");
    let e = ck
        .check_origin(&Origin::read(&s.file("s.toml")).expect("read").0, "ck")
        .expect_err("a changed DEM");
    assert_eq!(e.code, 2);
    assert!(
        e.message.contains("dem.asc") && e.message.contains("changed"),
        "{}",
        e.message
    );
    std::fs::write(s.file("s.toml"), text.replace("1.0", "2.0")).expect("write");
    let e = ck
        .check_origin(&Origin::read(&s.file("s.toml")).expect("read").0, "ck")
        .expect_err("another text");
    assert!(e.message.contains("another scene"), "{}", e.message);
}

/// Every file of an output directory, summary.json without its wall time and thread count.
fn outputs(s: &Scratch, sub: &str) -> Vec<(String, Vec<u8>)> {
    s.listing(sub)
        .into_iter()
        .map(|name| {
            let bytes = std::fs::read(s.file(sub).join(&name)).expect("read an output");
            if name == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).expect("JSON");
                let o = v.as_object_mut().expect("an object");
                assert!(o.remove("wall_seconds").is_some() && o.remove("threads").is_some());
                (name, serde_json::to_vec_pretty(&v).expect("JSON"))
            } else {
                (name, bytes)
            }
        })
        .collect()
}

/// The must-show of issue 13: `talus run` stopped by SIGTERM after its first checkpoint exits
/// with 128 + 15 and leaves every output, marked incomplete, and a checkpoint; a checkpoint of
/// another scene and a corrupted one are refused (exit 2, nothing written); `talus run --resume`
/// then writes the uninterrupted run's files, byte for byte (summary.json's wall time and thread
/// count aside), and no checkpoint.
#[test]
fn sigterm_leaves_a_resumable_checkpoint_and_the_resumed_run_is_the_uninterrupted_one() {
    let s = Scratch::new("sigterm");
    let mut scene = case("cylinder-collapse");
    scene.run.checkpoint_interval = Some(0.3);
    scene.run.snapshot_times = vec![0.35, 1.0, 2.0];
    std::fs::write(s.file("s.toml"), scene.to_toml()).expect("write");
    let whole = talus(
        &s.0,
        &[
            "run",
            "s.toml",
            "--out",
            "whole",
            "--quiet",
            "--threads",
            "2",
        ],
    );
    assert_eq!(whole.code, 0, "{}", whole.stderr);
    assert!(
        !s.file("whole").join(FILE).exists(),
        "a complete run keeps no checkpoint"
    );

    let mut child = Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["run", "s.toml", "--out", "out", "--quiet", "--threads", "1"])
        .current_dir(&s.0)
        .spawn()
        .expect("talus starts");
    let started = std::time::Instant::now();
    while !s.file("out").join(FILE).exists() {
        assert!(
            started.elapsed().as_secs() < 120,
            "no checkpoint within 2 min"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success());
    let status = child.wait().expect("talus ends");
    assert_eq!(
        status.code(),
        Some(128 + 15),
        "exit status 143 after SIGTERM"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(s.file("out/summary.json")).expect("summary"))
            .expect("JSON");
    assert_eq!(summary["complete"], false);
    let why = summary["stopped"].as_str().expect("why");
    assert!(why.contains("signal 15"), "{why}");
    let t = summary["t_end"].as_f64().expect("t_end");
    assert!((0.3..2.0).contains(&t), "stopped at {t} s");
    // Every output of the whole run but the snapshots after t, and the checkpoint.
    let snapshot_time = |name: &str| -> Option<f64> {
        let label = name
            .strip_prefix("depth_t")
            .or(name.strip_prefix("speed_t"))?;
        label.strip_suffix(".asc")?.parse().ok()
    };
    let mut expected: Vec<String> = s
        .listing("whole")
        .into_iter()
        .filter(|n| snapshot_time(n).is_none_or(|ts| ts <= t))
        .collect();
    expected.push(FILE.to_string());
    expected.sort();
    assert_eq!(
        s.listing("out"),
        expected,
        "every output and the checkpoint"
    );

    // Refused: another scene's text, a corrupted checkpoint; neither writes anything.
    let text = scene.to_toml();
    assert!(text.contains("t_end = 2.0"));
    std::fs::write(
        s.file("other.toml"),
        text.replace("t_end = 2.0", "t_end = 3.0"),
    )
    .expect("write");
    let before = outputs(&s, "out");
    let other = talus(&s.0, &["run", "other.toml", "--resume", "out", "--quiet"]);
    assert_eq!(other.code, 2, "{}", other.stderr);
    assert!(other.stderr.contains("another scene"), "{}", other.stderr);
    std::fs::create_dir_all(s.file("bad")).expect("mkdir");
    let mut bytes = std::fs::read(s.file("out").join(FILE)).expect("read");
    let middle = bytes.len() / 2;
    bytes[middle] ^= 1;
    std::fs::write(s.file("bad").join(FILE), &bytes).expect("write");
    let bad = talus(&s.0, &["run", "--resume", "bad", "--quiet"]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    assert!(bad.stderr.contains("corrupt"), "{}", bad.stderr);
    assert_eq!(s.listing("bad"), [FILE]);
    assert_eq!(
        outputs(&s, "out"),
        before,
        "a refused resume changes nothing"
    );

    let resumed = talus(
        &s.0,
        &["run", "--resume", "out", "--quiet", "--threads", "1"],
    );
    assert_eq!(resumed.code, 0, "{}", resumed.stderr);
    let (a, b) = (outputs(&s, "whole"), outputs(&s, "out"));
    assert_eq!(
        a.iter().map(|(n, _)| n).collect::<Vec<_>>(),
        b.iter().map(|(n, _)| n).collect::<Vec<_>>()
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs from the uninterrupted run's");
    }
    assert!(a.iter().any(|(n, _)| n == "depth_t0.35.asc"));
}

/// A checkpoint names its format and talus version: another one, a file that is not a
/// checkpoint and a truncated one are refused, each saying so.
#[test]
fn a_checkpoint_of_another_format_or_not_one_at_all_is_refused() {
    use talus_host::simulate::checkpoint::sha256;
    let s = Scratch::new("format");
    let scene = cylinder(5);
    let origin = origin_of(&scene, &s);
    let built = scene.build(&origin.base).expect("build");
    let state = RunState::start(&built).expect("start");
    let bytes = Checkpoint::of(&origin, &built, &state)
        .to_bytes()
        .expect("encode");
    let back = Checkpoint::from_bytes(&bytes, "ck").expect("its own bytes");
    assert_eq!(back.run.probes, state.probes);
    // The format (a postcard varint after the 8-byte magic: 1) made 2, the checksum made anew.
    assert_eq!(bytes[8], 1);
    let mut other = bytes[..bytes.len() - 32].to_vec();
    other[8] = 2;
    let digest = sha256(&other);
    other.extend_from_slice(&digest);
    let e = Checkpoint::from_bytes(&other, "ck").expect_err("another format");
    assert_eq!(e.code, 2);
    assert!(
        e.message.contains("format 2") && e.message.contains("this is talus"),
        "{}",
        e.message
    );
    let e = Checkpoint::from_bytes(b"ncols 4\n", "ck").expect_err("not a checkpoint");
    assert!(
        e.message.contains("not a talus checkpoint"),
        "{}",
        e.message
    );
    let e = Checkpoint::from_bytes(&bytes[..bytes.len() / 2], "ck").expect_err("truncated");
    assert!(e.message.contains("corrupt"), "{}", e.message);
}

/// A run stopped by its step budget (exit status 3) resumes with `--max-steps`, which replaces
/// the budget and nothing else: the resumed run's files are those of a run that had the larger
/// budget from the start, byte for byte; without it the budget is spent again at once.
#[test]
fn a_budget_stop_resumes_with_a_larger_budget_to_the_uninterrupted_result() {
    let s = Scratch::new("max-steps");
    let mut scene = case("ritter-dam-break");
    scene.run.max_steps = 40;
    std::fs::write(s.file("s.toml"), scene.to_toml()).expect("write");
    let whole = {
        let mut big = scene.clone();
        big.run.max_steps = 1_000_000;
        std::fs::write(s.file("big.toml"), big.to_toml()).expect("write");
        talus(&s.0, &["run", "big.toml", "--out", "whole", "--quiet"])
    };
    assert_eq!(whole.code, 0, "{}", whole.stderr);
    let short = talus(&s.0, &["run", "s.toml", "--out", "out", "--quiet"]);
    assert_eq!(short.code, 3, "{}", short.stderr);
    assert!(s.file("out").join(FILE).exists());
    let again = talus(&s.0, &["run", "--resume", "out", "--quiet"]);
    assert_eq!(again.code, 3, "{}", again.stderr);
    let zero = talus(&s.0, &["run", "--resume", "out", "--max-steps", "0"]);
    assert_eq!(zero.code, 2, "{}", zero.stderr);
    assert!(zero.stderr.contains("--max-steps"), "{}", zero.stderr);
    let resumed = talus(
        &s.0,
        &[
            "run",
            "--resume",
            "out",
            "--max-steps",
            "1000000",
            "--quiet",
        ],
    );
    assert_eq!(resumed.code, 0, "{}", resumed.stderr);
    let (a, b) = (outputs(&s, "whole"), outputs(&s, "out"));
    assert_eq!(
        a.iter().map(|(n, _)| n).collect::<Vec<_>>(),
        b.iter().map(|(n, _)| n).collect::<Vec<_>>()
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs from the uninterrupted run's");
    }
}
