//! The cases of the speed goals (README, Speed: "Against the goals"), timed one step at a time:
//! each is built from its scene as `talus run` builds it (`Scene::build`: the host's grid and the
//! run-time model), advanced to a time at which its flow moves, saved, and then one iteration is
//! [`STEPS`] steps from the saved state (restoring it is not timed) on the thread count its goal
//! names. Criterion reports grid cell-steps per second (every cell of the grid counted, as the
//! goals count them).
//!
//! | id | scene | spun up to | threads |
//! |---|---|---|---|
//! | `saint-venant-1d` | `ritter-dam-break` with 1024 cells, 1 m \| 0.5 m of water (every cell wet), HLLC minmod | 0.05 s | 1 |
//! | `sgn-soliton` | `solitary-water` (800 cells, the Boussinesq step) | 0.2 s | 1 |
//! | `avakot-release` | `host/scenes/avakot-release.toml` (115 × 160 cells) | 5 s | 1 |
//! | `avakot-peer` | `host/scenes/avakot-coulomb-peer.toml` (439 × 517 cells, the AvaFrame comparison) | 20 s | 1 |
//! | `avakot` | `host/scenes/avakot.toml` (360 × 450 cells, the README's scene) | 50 s | 2 |
//!
//! The first three are the cases of `scripts/measure-speed`, which counts their instructions
//! per cell-step with callgrind (exact, where these times move with the machine's load); the
//! last two time whole runs in the README's table (`/usr/bin/time talus run ...`), of which a
//! step here is one of the mid-run steps. The firmware goals are counted under QEMU
//! (`scripts/measure-firmware`): criterion does not run on a Cortex-M4F.
//!
//! `cargo bench -p talus-benches --bench goals` (about three minutes: a minute of builds and spin-ups, then 11 s per case).

use criterion::{BatchSize, Criterion, Throughput};
use rayon::ThreadPool;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;
use talus_host::fv::HostGrid;
use talus_host::fv::any::{self, AnyConfig};
use talus_host::scene::{Scene, cases};
use talus_kernel::fv::{Model, unobserved};

/// Steps per measured iteration.
const STEPS: usize = 20;

/// The repository's `host/scenes`.
fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../host/scenes")
}

/// `scripts/measure-speed`'s Saint-Venant case: `ritter-dam-break` with 1024 cells over 20 m,
/// 1 m of water west of the dam and 0.5 m east of it, HLLC with MUSCL-minmod.
fn saint_venant() -> Scene {
    let case = cases::case("ritter-dam-break").expect("the case");
    let mut text = String::new();
    for line in case.toml.lines() {
        let line = match line.split_once(" = ").map(|(k, _)| k) {
            Some("nx") => "nx = 1024".to_string(),
            Some("dx") => "dx = 0.01953125\ndy = 0.05".to_string(),
            Some("reconstruction") => "reconstruction = \"minmod\"".to_string(),
            Some("h_dry") => "h_dry = 1e-6".to_string(),
            _ => line.to_string(),
        };
        text.push_str(&line);
        text.push('\n');
    }
    text.push_str("\n[[release]]\nshape = \"box\"\nx_min = 10.0\nx_max = 20.0\ndepth = 0.5\n");
    Scene::from_toml(&text, "saint-venant-1d").expect("the scene")
}

/// A goal's case, built and spun up on its pool.
struct Goal {
    id: &'static str,
    model: Model<AnyConfig<f64>>,
    start: HostGrid<f64>,
    pool: ThreadPool,
    threads: usize,
}

fn goal(id: &'static str, scene: Scene, base: &Path, spin_up: f64, threads: usize) -> Goal {
    let built = scene.build(base).expect("the scene builds");
    let (model, mut start) = (built.model, built.grid);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a pool");
    pool.install(|| any::advance_to(&model, &mut start, spin_up, 1_000_000, unobserved))
        .expect("the spin-up");
    Goal {
        id,
        model,
        start,
        pool,
        threads,
    }
}

/// [`STEPS`] steps as `talus run` takes them: the step compiled for the scene's solver and
/// reconstruction (`talus_host::fv::any::advance_to`), each at most the CFL's.
fn steps(m: &Model<AnyConfig<f64>>, g: &mut HostGrid<f64>) {
    let t_end = g.time() + 1e3;
    let done = any::advance_to(m, g, t_end, STEPS as u64, unobserved).expect("the steps");
    assert_eq!(black_box(done).steps, STEPS as u64);
}

fn main() {
    let dir = scenes();
    let read = |name: &str| Scene::read(&dir.join(name)).expect("the scene file");
    let goals = [
        goal("saint-venant-1d", saint_venant(), &dir, 0.05, 1),
        goal(
            "sgn-soliton",
            cases::scene("solitary-water").expect("the case"),
            &dir,
            0.2,
            1,
        ),
        goal("avakot-release", read("avakot-release.toml"), &dir, 5.0, 1),
        goal(
            "avakot-peer",
            read("avakot-coulomb-peer.toml"),
            &dir,
            20.0,
            1,
        ),
        goal("avakot", read("avakot.toml"), &dir, 50.0, 2),
    ];
    let mut c = Criterion::default().configure_from_args();
    let mut group = c.benchmark_group("goals");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    for g in &goals {
        let (nx, ny) = g.start.size();
        group.throughput(Throughput::Elements((nx * ny * STEPS) as u64));
        group.bench_function(format!("{}-{}t", g.id, g.threads), |b| {
            b.iter_batched_ref(
                || g.start.clone(),
                |grid| g.pool.install(|| steps(&g.model, grid)),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}
