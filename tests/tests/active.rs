//! The step's active region (`talus_kernel::fv::step`): stepping only the cells within the halo
//! of what holds something must give the full step's result to the bit.
//!
//! Every canonical case and every shipped DEM scene is stepped twice in lockstep from its
//! initial state: by its model (the active region, the default) and by the same model with
//! `with_active_region(false)` (every cell). After every step the two reports (Δt, cap, Courant
//! number, clamped cells, outflow, retries), the states and the erodible depths must be equal
//! bit for bit, and every cell the full step changed must lie inside the active region the
//! other step worked on (the region is a superset of where anything happens). The test also
//! counts the cell-steps the region skipped, so that a region that is always the whole grid
//! would show (the DEM scenes must skip most of theirs).

use std::path::Path;
use talus_host::fv::HostGrid;
use talus_host::fv::any::AnyConfig;
use talus_host::scene::{Built, Scene, cases};
use talus_kernel::fv::{Cell, Model, StepReport};

fn cell_bits(c: &[Cell<f64>]) -> Vec<[u64; 3]> {
    c.iter()
        .map(|c| [c.h.to_bits(), c.hu.to_bits(), c.hv.to_bits()])
        .collect()
}

fn report_bits(r: &StepReport<f64>) -> [u64; 6] {
    [
        r.dt.to_bits(),
        r.cap.to_bits(),
        r.courant.to_bits(),
        u64::from(r.clamped),
        r.outflow.to_bits(),
        u64::from(r.retries),
    ]
}

/// The correction D, the nonhydrostatic bed pressure and the switch of every cell (empty
/// without a dispersive part).
fn nh_bits(g: &HostGrid<f64>) -> Vec<[u64; 4]> {
    let (nx, ny) = g.size();
    let nh = g.nh();
    (0..nx * ny)
        .map(|k| {
            let [dx, dy] = nh.correction(nx, k % nx, k / nx);
            [
                dx.to_bits(),
                dy.to_bits(),
                nh.bed_pressure_nh(k).to_bits(),
                u64::from(nh.is_on(k)),
            ]
        })
        .collect()
}

/// Steps `built` `steps` times with and without the active region; returns the cell-steps the
/// active region worked on and the cell-steps of the grid.
fn lockstep(name: &str, built: Built, steps: usize, dt_max: f64) -> (usize, usize) {
    let model: Model<AnyConfig<f64>> = built.model;
    assert!(
        model.active_region(),
        "{name}: the active region is the default"
    );
    let full_model = model.clone().with_active_region(false);
    let mut active: HostGrid<f64> = built.grid;
    let mut full = active.clone();
    let (nx, ny) = active.size();
    let (mut worked, mut total) = (0usize, 0usize);
    for step in 0..steps {
        let before = cell_bits(full.cells());
        let ra = model.step(&mut active, dt_max);
        let rf = full_model.step(&mut full, dt_max);
        let (ra, rf) = match (ra, rf) {
            (Ok(a), Ok(f)) => (a, f),
            (Err(a), Err(f)) => {
                assert_eq!(a, f, "{name} step {step}: the errors differ");
                break;
            }
            (a, f) => panic!("{name} step {step}: active {a:?}, full {f:?}"),
        };
        assert_eq!(
            report_bits(&ra),
            report_bits(&rf),
            "{name} step {step}: reports {ra:?} and {rf:?}"
        );
        let (ca, cf) = (cell_bits(active.cells()), cell_bits(full.cells()));
        if let Some(k) = (0..ca.len()).find(|&k| ca[k] != cf[k]) {
            panic!(
                "{name} step {step}: cell ({}, {}) active {:?}, full {:?}",
                k % nx,
                k / nx,
                active.cells()[k],
                full.cells()[k]
            );
        }
        assert_eq!(
            nh_bits(&active),
            nh_bits(&full),
            "{name} step {step}: the correction (D, p_nh, the switch)"
        );
        let ea: Vec<u64> = active.erodible().iter().map(|e| e.to_bits()).collect();
        let ef: Vec<u64> = full.erodible().iter().map(|e| e.to_bits()).collect();
        assert_eq!(ea, ef, "{name} step {step}: erodible depths");
        assert_eq!(active.time().to_bits(), full.time().to_bits());
        let spans = active.active_spans();
        assert_eq!(spans.len(), ny);
        for (k, (b, a)) in before.iter().zip(&cf).enumerate() {
            if b != a {
                let (i, j) = (k % nx, k / nx);
                let [lo, hi] = spans[j];
                assert!(
                    lo <= i && i < hi,
                    "{name} step {step}: cell ({i}, {j}) changed outside the span [{lo}, {hi})"
                );
            }
        }
        worked += spans
            .iter()
            .map(|&[lo, hi]| hi.saturating_sub(lo))
            .sum::<usize>();
        total += nx * ny;
    }
    println!(
        "{name}: {steps} steps, the active region {worked} of {total} cell-steps ({:.1} %)",
        100.0 * worked as f64 / total as f64
    );
    (worked, total)
}

/// Every canonical case, 30 steps at its own size and time step cap.
#[test]
fn every_case_is_bit_identical_to_the_full_step() {
    let mut skipped_somewhere = false;
    for case in cases::CASES {
        let scene = cases::scene(case.name).expect("a case parses");
        let built = scene.build(Path::new(".")).expect("a case builds");
        let (worked, total) = lockstep(case.name, built, 30, scene.run.dt_max);
        skipped_somewhere |= worked < total;
    }
    assert!(skipped_somewhere, "no case had a dry region to skip");
}

/// Every shipped DEM scene (`host/scenes/*.toml`), 12 steps: most of a DEM is dry or NODATA.
#[test]
fn shipped_dems_are_bit_identical_to_the_full_step() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../host/scenes");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .expect("host/scenes")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 5, "{paths:?}");
    for path in paths {
        let scene = Scene::read(&path).expect("a shipped scene parses");
        let built = scene.build(&dir).expect("a shipped scene builds");
        let name = path.display().to_string();
        let (worked, total) = lockstep(&name, built, 12, scene.run.dt_max);
        assert!(
            2 * worked < total,
            "{name}: the active region held {worked} of {total} cell-steps"
        );
    }
}

/// The Boussinesq part on the active region: its lines are solved on the rows' spans (a cell
/// outside them and its neighbours are dry, so switched off), which must give the solve over
/// every cell to the bit, the correction and the bed pressure included. The firmware's
/// granular scene (a mass on a 35° slope, 32 × 16 cells), the granular cylinder collapse
/// with the Boussinesq part (120 × 120 cells, 0.6 % of them wet at the start) and Ritter's dam
/// break with it (one row, half of it dry), 30 steps each.
#[test]
fn the_dispersive_part_on_the_region_is_bit_identical_to_the_full_solve() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../kernel/firmware/scenes");
    let scene = Scene::read(&dir.join("fw-granular-nh.toml")).expect("the firmware scene");
    let built = scene.build(&dir).expect("it builds");
    let (worked, total) = lockstep("fw-granular-nh", built, 30, scene.run.dt_max);
    assert!(worked < total, "{worked} of {total} cell-steps");
    let mut scene = cases::scene("cylinder-collapse").expect("a case parses");
    scene.numerics.pressure = talus_host::scene::Pressure::Boussinesq;
    let built = scene.build(Path::new(".")).expect("it builds");
    let (worked, total) = lockstep("cylinder-collapse, Boussinesq", built, 30, scene.run.dt_max);
    assert!(2 * worked < total, "{worked} of {total} cell-steps");
    // One row (Ritter's dam break onto a dry bed): its x line solved in its factoring and its
    // y lines, one cell each, by their diagonals, on the span (`Boussinesq::single`).
    let mut scene = cases::scene("ritter-dam-break").expect("a case parses");
    scene.numerics.pressure = talus_host::scene::Pressure::Boussinesq;
    let built = scene.build(Path::new(".")).expect("it builds");
    assert_eq!(built.grid.size().1, 1);
    let (worked, total) = lockstep("ritter-dam-break, Boussinesq", built, 30, scene.run.dt_max);
    assert!(worked < total, "{worked} of {total} cell-steps");
}

/// The active region is kept from one step to the next (a step reads only the spans the last
/// one left): a cell set from outside a step, far from the flow and after the region has
/// shrunk around it, must be found by the next step, as the full step finds it. Each grid steps
/// a while, then gets a new mass in a row and a column no span covers, and steps on in
/// lockstep with the full step.
#[test]
fn a_cell_set_between_steps_outside_the_region_is_stepped() {
    let scene = cases::scene("cylinder-collapse").expect("a case parses");
    let built = scene.build(Path::new(".")).expect("a case builds");
    let model: Model<AnyConfig<f64>> = built.model;
    let full_model = model.clone().with_active_region(false);
    let mut active: HostGrid<f64> = built.grid;
    let mut full = active.clone();
    let (nx, ny) = active.size();
    for _ in 0..5 {
        model.step(&mut active, scene.run.dt_max).expect("a step");
        full_model
            .step(&mut full, scene.run.dt_max)
            .expect("a step");
    }
    // A corner cell that no span reaches.
    let spans = active.active_spans().to_vec();
    let (i, j) = (1, 1);
    assert!(
        spans.get(j).is_some_and(|s| !(s[0] <= i && i < s[1])),
        "the corner is in the region: {:?}",
        spans.get(j)
    );
    assert_eq!(cell_bits(active.cells()), cell_bits(full.cells()));
    let c = Cell {
        h: 0.3,
        hu: 0.1,
        hv: -0.05,
    };
    active.set(i, j, c).expect("a cell");
    full.set(i, j, c).expect("a cell");
    for step in 0..10 {
        let ra = model.step(&mut active, scene.run.dt_max).expect("a step");
        let rf = full_model
            .step(&mut full, scene.run.dt_max)
            .expect("a step");
        assert_eq!(report_bits(&ra), report_bits(&rf), "step {step}");
        assert_eq!(
            cell_bits(active.cells()),
            cell_bits(full.cells()),
            "step {step}"
        );
    }
    // The new mass moved.
    let k = j * nx + i;
    assert_ne!(
        active.cells()[k],
        c,
        "the set cell did not move ({nx} x {ny})"
    );
}
