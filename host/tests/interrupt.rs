//! A run halted by a signal ([`INTERRUPT`]) after every single step, each stop continued from
//! its checkpoint in a freshly built scene, ends bit for bit where the uninterrupted run ends:
//! its probes and snapshots included, also where the signal arrives on the step that lands on
//! a record time.
//!
//! This file holds one test because [`INTERRUPT`] is the process's: a second test in the same
//! binary would be halted by it.

use std::path::Path;
use talus_host::simulate::checkpoint::{Checkpoint, Origin};
use talus_host::simulate::{INTERRUPT, Options, RunState, simulate_from};

const ONE_THREAD: Options = Options {
    threads: Some(1),
    progress: false,
};

#[test]
fn a_run_halted_after_every_step_and_resumed_each_time_is_the_uninterrupted_one() {
    let dir = std::env::temp_dir().join(format!("talus-interrupt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create the test directory");
    let mut scene = talus_host::scene::cases::scene("cylinder-collapse").expect("a case");
    scene.grid.dx *= scene.grid.nx as f64 / 16.0;
    scene.grid.nx = 16;
    scene.grid.ny = 16;
    scene.run.t_end = 0.5;
    // Snapshots between probe times are landed on; one at a probe time is not.
    scene.run.snapshot_times = vec![0.15, 0.2, 0.37];
    scene.run.checkpoint_interval = Some(0.2);
    let path = dir.join("s.toml");
    std::fs::write(&path, scene.to_toml()).expect("write the scene");
    let origin = Origin::read(&path).expect("read the scene").0;

    let mut whole = scene.build(Path::new(".")).expect("build");
    let a = simulate_from(&mut whole, &ONE_THREAD, None, &mut |_, _| Ok(())).expect("run");
    assert!(a.stopped.is_none() && a.snapshots.len() == 3);

    INTERRUPT.store(15, std::sync::atomic::Ordering::Relaxed);
    let mut from: Option<Vec<u8>> = None;
    let mut stops = 0u64;
    let b = loop {
        let mut fresh = scene.build(Path::new(".")).expect("build");
        let state = from.as_ref().map(|bytes| {
            let ck = Checkpoint::from_bytes(bytes, "the test's").expect("decode");
            ck.restore(&mut fresh, "the test's").expect("restore")
        });
        let mut last = None;
        let mut sink = |b: &talus_host::scene::Built, st: &RunState| {
            last = Some(Checkpoint::of(&origin, b, st).to_bytes()?);
            Ok(())
        };
        let r = simulate_from(&mut fresh, &ONE_THREAD, state, &mut sink).expect("run");
        match &r.stopped {
            None => break r,
            Some(f) => {
                assert_eq!(f.code, 143, "{}", f.message);
                assert!(f.message.contains("signal 15"), "{}", f.message);
                stops += 1;
                assert!(stops <= a.steps, "more stops than steps");
                from = Some(last.expect("a checkpoint at the stop"));
            }
        }
    };
    INTERRUPT.store(0, std::sync::atomic::Ordering::Relaxed);
    let _ = std::fs::remove_dir_all(&dir);
    // Every step but the last (which lands on t_end) was stopped after.
    assert_eq!(stops + 1, a.steps, "one stop after every step");
    assert_eq!(b.steps, a.steps);
    assert_eq!(a.probes, b.probes, "the probes");
    assert_eq!(a.snapshots, b.snapshots, "the snapshots");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.max_depth), bits(&b.max_depth));
    assert_eq!(bits(&a.peak_speed), bits(&b.peak_speed));
    assert_eq!(bits(&a.arrival), bits(&b.arrival));
    assert_eq!(a.mass_final.to_bits(), b.mass_final.to_bits());
}
