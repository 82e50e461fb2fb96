//! What the step's active region saves on a mostly dry grid: the same steps with the active
//! region (the default) and with every cell stepped (`Model::with_active_region(false)`), which
//! give the same state to the bit.
//!
//! # Scene
//!
//! The host's [`HostGrid`] of 256 × 256 cells (dx = 0.025 m, 6.4 m × 6.4 m, walls), a plane
//! falling 30° towards +x, and a granular cylinder of radius 0.25 m and 0.5 m high at (1.6,
//! 3.2) m (about 0.5 % of the cells, 2.8 % wet after the spin-up), φ_int = 34°, φ_bed = 22°, HLLC with MUSCL-minmod,
//! spun up to t = [`SPIN_UP`] s so that the mass is moving. One measured iteration is
//! [`STEPS`] steps from the saved state on one rayon thread.
//!
//! After criterion's report both are run again interleaved, [`ROUNDS`] rounds of one iteration
//! each, and the table gives the best round of each and the ratio full / active of the best
//! rounds (contention only adds time); the two final states are checked bit-identical.
//!
//! `cargo bench -p talus-benches --bench active` (about a minute).

use criterion::{BatchSize, Criterion, Throughput};
use std::hint::black_box;
use std::time::{Duration, Instant};
use talus_host::fv::HostGrid;
use talus_kernel::flow::G;
use talus_kernel::fv::{
    Bc, Boundaries, Cell, Coulomb, Granular, Hllc, Hydrostatic, Minmod, Model, Muscl, Physics,
    Scheme, unobserved,
};

/// Cells along each side.
const N: usize = 256;
/// Side of the square domain (m).
const LENGTH: f64 = 6.4;
/// Time to which the scene runs before it is saved (s).
const SPIN_UP: f64 = 0.1;
/// Steps per measured iteration.
const STEPS: usize = 10;
/// Interleaved rounds of the table.
const ROUNDS: usize = 20;

type M = Model<
    talus_kernel::fv::Parts<f64, Hllc, Muscl<Minmod>, Granular<f64>, Coulomb<f64>, Hydrostatic>,
>;

fn model() -> M {
    let (pi, pb) = (34f64.to_radians(), 22f64.to_radians());
    let phys = Physics::new(
        G,
        Granular::from_angles(pi, pb).expect("valid angles"),
        Coulomb::new(pb.tan()).expect("a valid tan"),
        1e-10,
    )
    .expect("valid physics");
    Model::of(
        Scheme::new(Hllc, Muscl(Minmod), 0.45).expect("a valid scheme"),
        phys,
        Hydrostatic,
        Boundaries::all(Bc::Wall),
    )
}

fn grid() -> HostGrid<f64> {
    let d = LENGTH / N as f64;
    let centre = |k: usize| (k as f64 + 0.5) * d;
    let zb = (0..N * N)
        .map(|k| -centre(k % N) * 30f64.to_radians().tan())
        .collect();
    let mut g = HostGrid::new(N, N, d, d, zb).expect("a valid bed");
    for j in 0..N {
        for i in 0..N {
            let r2 = (centre(i) - 1.6).powi(2) + (centre(j) - 3.2).powi(2);
            if r2 < 0.25 * 0.25 {
                g.set(i, j, Cell::at_rest(0.5)).expect("a valid cell");
            }
        }
    }
    g
}

fn steps(m: &M, g: &mut HostGrid<f64>) {
    for _ in 0..STEPS {
        black_box(m.step(g, 1.0).expect("a step"));
    }
}

fn main() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a pool");
    let active = model();
    let full = model().with_active_region(false);
    let mut start = grid();
    pool.install(|| {
        active
            .advance_to(&mut start, SPIN_UP, 100_000, unobserved)
            .expect("the spin-up")
    });
    let wet = start.cells().iter().filter(|c| c.h > 1e-10).count();
    println!(
        "{N} x {N} cells, {wet} wet ({:.2} %) at t = {SPIN_UP} s",
        100.0 * wet as f64 / (N * N) as f64
    );

    let mut c = Criterion::default().configure_from_args();
    let mut group = c.benchmark_group("active");
    group.throughput(Throughput::Elements((N * N * STEPS) as u64));
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    for (id, m) in [("active", &active), ("full", &full)] {
        group.bench_function(format!("{id}-granular-second-{N}x{N}-1t"), |b| {
            b.iter_batched_ref(
                || start.clone(),
                |g| pool.install(|| steps(m, g)),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();

    let mut best = [f64::MAX; 2];
    let mut last: [Option<HostGrid<f64>>; 2] = [None, None];
    for _ in 0..ROUNDS {
        for (k, m) in [&active, &full].into_iter().enumerate() {
            let mut g = start.clone();
            let t0 = Instant::now();
            pool.install(|| steps(m, &mut g));
            best[k] = best[k].min(t0.elapsed().as_secs_f64());
            last[k] = Some(g);
        }
    }
    let same = match &last {
        [Some(a), Some(f)] => a.cells().iter().zip(f.cells()).all(|(a, f)| {
            [a.h, a.hu, a.hv].map(f64::to_bits) == [f.h, f.hu, f.hv].map(f64::to_bits)
        }),
        _ => false,
    };
    let rate = |t: f64| (N * N * STEPS) as f64 / t / 1e6;
    println!(
        "\n{ROUNDS} interleaved rounds of {STEPS} steps, best round, cell updates per second:"
    );
    println!("| configuration | active region | every cell | full / active |");
    println!("|---|---|---|---|");
    println!(
        "| host f64, granular, MUSCL minmod, {N} x {N}, {wet} wet, 1 thread | {:.1} M/s | {:.1} M/s | {:.1} |",
        rate(best[0]),
        rate(best[1]),
        best[1] / best[0]
    );
    println!("final states bit-identical: {same}");
    assert!(same, "the active region changed the result");
}
