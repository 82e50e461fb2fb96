//! The cost of the Boussinesq step (`talus_kernel::fv::nh`, α = 3) against the hydrostatic step
//! on the same grid and state: the kernel's fixed-size [`Grid`] (64 × 64 and a 1-D line of 1024
//! cells, one thread) and the host's [`HostGrid`] (256 × 256, rayon pools of 1 and 2 threads).
//!
//! # Scene
//!
//! Water (K = 1, no friction), 1 m deep over a flat bed with a Gaussian bump (0.2 m, σ = 0.6 m)
//! at the centre, with a Gaussian hump of the free surface (0.1 m, σ = 0.4 m) off the centre
//! released from rest: dispersive waves everywhere, walls all round, HLLC with MUSCL-minmod,
//! cfl 0.45. 2-D: a 6.4 m square (64 × 64: dx = 0.1 m = h/10; 256 × 256: dx = 0.025 m). 1-D:
//! 25.6 m in 1024 cells (dx = 0.025 m), the hump at 6.4 m.
//!
//! # Measurement
//!
//! One iteration is [`STEPS`] steps from the saved initial state (restoring it is not timed;
//! the correction's scratch is restored too, so every iteration starts from the same warm start).
//! The configurations are measured interleaved: in each of [`ROUNDS`] rounds every configuration
//! runs one iteration, so that a busy spell of the shared machine slows all alike; the table
//! gives each configuration's best and median time per step, then the ratios Boussinesq /
//! hydrostatic (4 sweeps, the default, and 1 sweep) from the best rounds, per grid. Quote ratios
//! from one run.
//!
//! `cargo bench -p talus-benches --bench nh` (about a minute). It has its own `main` (no
//! criterion groups): the interleaved table is the measurement.

use rayon::ThreadPool;
use std::hint::black_box;
use std::time::Instant;
use talus_host::fv::HostGrid;
use talus_host::fv::any::{AnyConfig, AnyDispersion, AnyEarth, AnyFriction, AnyRecon, AnyRiemann};
use talus_kernel::flow::G;
use talus_kernel::fv::{
    Bc, Boundaries, Boussinesq, Cell, Config as ModelConfig, Entraining, Frictionless, Grid, Hllc,
    Hydrostatic, Minmod, Model, Muscl, NhScratch, NhStore, Physics, Scheme, Water,
};

/// Steps per iteration.
const STEPS: usize = 10;
/// Interleaved rounds.
const ROUNDS: usize = 7;

/// The bed and the initial depth at (x, y) of a domain of side `len` (2-D) or length `len`
/// (1-D, y = None).
fn scene(x: f64, y: Option<f64>, len: f64) -> (f64, f64) {
    let (cx, cy) = (len / 2.0, len / 2.0);
    let (hx, hy) = (len / 4.0, len / 2.0);
    let (dy_b, dy_h) = y.map_or((0.0, 0.0), |y| (y - cy, y - hy));
    let zb = 0.2 * (-((x - cx).powi(2) + dy_b * dy_b) / (2.0 * 0.36)).exp();
    let eta = 1.0 + 0.1 * (-((x - hx).powi(2) + dy_h * dy_h) / (2.0 * 0.16)).exp();
    (zb, eta - zb)
}

/// One configuration: a name, the grid it belongs to, whether it is the hydrostatic reference,
/// and how to run one iteration.
struct Config {
    name: String,
    grid: &'static str,
    sweeps: Option<u32>,
    run: Box<dyn FnMut() -> f64>,
}

fn kernel_config<const NX: usize, const NY: usize>(
    grid: &'static str,
    len: f64,
    sweeps: Option<u32>,
) -> Config {
    let dx = len / NX as f64;
    let dy = if NY == 1 { 1e3 } else { len / NY as f64 };
    let mut zb = Box::new([[0.0; NX]; NY]);
    let mut init = Box::new([[Cell::default(); NX]; NY]);
    for j in 0..NY {
        for i in 0..NX {
            let x = (i as f64 + 0.5) * dx;
            let y = (NY > 1).then_some((j as f64 + 0.5) * dy);
            let (z, h) = scene(x, y, len);
            zb[j][i] = z;
            init[j][i] = Cell::at_rest(h);
        }
    }
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).expect("scheme");
    let phys = Physics::new(G, Water, Frictionless, 1e-8).expect("physics");
    let bcs = Boundaries::all(Bc::Wall);
    let run = match sweeps {
        None => {
            let g = Box::new(Grid::<f64, NX, NY>::new(dx, dy, *zb).expect("grid"));
            timed(Model::of(scheme, phys, Hydrostatic, bcs), g, &init)
        }
        Some(s) => {
            let nh = Boussinesq::new(3.0)
                .expect("alpha")
                .with_sweeps(s)
                .expect("sweeps");
            let mut g: Box<Grid<f64, NX, NY, NhScratch<f64, NX, NY>>> = Box::new(Grid::blank());
            g.reset(dx, dy, &zb).expect("grid");
            timed(Model::of(scheme, phys, nh, bcs), g, &init)
        }
    };
    Config {
        name: format!("kernel/{grid}/{}", label(sweeps)),
        grid,
        sweeps,
        run,
    }
}

/// One iteration of a kernel configuration: [`STEPS`] steps of `model` from the state `init`
/// (restored untimed); returns the time per step (s).
fn timed<C, S, const NX: usize, const NY: usize>(
    model: Model<C>,
    mut g: Box<Grid<f64, NX, NY, S>>,
    init: &[[Cell<f64>; NX]; NY],
) -> Box<dyn FnMut() -> f64>
where
    C: ModelConfig<T = f64> + 'static,
    S: NhStore<f64> + Clone + 'static,
{
    for (j, row) in init.iter().enumerate() {
        for (i, c) in row.iter().enumerate() {
            g.set(i, j, *c).expect("cell");
        }
    }
    let saved = g.clone();
    Box::new(move || {
        g.clone_from(&saved);
        let started = Instant::now();
        for _ in 0..STEPS {
            model.step(&mut *g, 1.0).expect("step");
        }
        black_box(g.volume());
        started.elapsed().as_secs_f64() / STEPS as f64
    })
}

fn host_config(n: usize, len: f64, threads: usize, sweeps: Option<u32>) -> Config {
    let dx = len / n as f64;
    let mut zb = Vec::with_capacity(n * n);
    let mut init = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (z, h) = scene((i as f64 + 0.5) * dx, Some((j as f64 + 0.5) * dx), len);
            zb.push(z);
            init.push(Cell::at_rest(h));
        }
    }
    let mut g = HostGrid::new(n, n, dx, dx, zb).expect("grid");
    if sweeps.is_some() {
        g = g.with_dispersion();
    }
    for (k, c) in init.iter().enumerate() {
        g.set(k % n, k / n, *c).expect("cell");
    }
    let saved = g.clone();
    let scheme = Scheme::new(AnyRiemann::Hllc, AnyRecon::Minmod, 0.45).expect("scheme");
    let phys = Physics::new(G, AnyEarth::Water, Entraining::off(AnyFriction::None), 1e-8)
        .expect("physics");
    let disp = match sweeps {
        Some(s) => AnyDispersion::Boussinesq(
            Boussinesq::new(3.0)
                .expect("alpha")
                .with_sweeps(s)
                .expect("sweeps"),
        ),
        None => AnyDispersion::Hydrostatic,
    };
    let model: Model<AnyConfig<f64>> = Model::new(scheme, phys, disp, Boundaries::all(Bc::Wall));
    let pool: ThreadPool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    let grid: &'static str = if threads == 1 {
        "256x256-1t"
    } else {
        "256x256-2t"
    };
    let run = move || {
        g.clone_from(&saved);
        pool.install(|| {
            let started = Instant::now();
            for _ in 0..STEPS {
                model.step(&mut g, 1.0).expect("step");
            }
            black_box(g.volume());
            started.elapsed().as_secs_f64() / STEPS as f64
        })
    };
    Config {
        name: format!("host/{grid}/{}", label(sweeps)),
        grid,
        sweeps,
        run: Box::new(run),
    }
}

fn label(sweeps: Option<u32>) -> String {
    match sweeps {
        None => "hydrostatic".into(),
        Some(s) => format!("boussinesq-{s}sweep"),
    }
}

fn main() {
    // The kernel's grids live in boxes, but are built on the stack first.
    let child = std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(bench)
        .expect("thread");
    child.join().expect("bench");
}

fn bench() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let mut configs = Vec::new();
    for sweeps in [None, Some(4), Some(1)] {
        configs.push(kernel_config::<64, 64>("64x64", 6.4, sweeps));
        configs.push(kernel_config::<1024, 1>("1024x1", 25.6, sweeps));
        configs.push(host_config(256, 6.4, 1, sweeps));
        configs.push(host_config(256, 6.4, 2, sweeps));
    }
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); configs.len()];
    for c in configs.iter_mut() {
        (c.run)(); // warm-up
    }
    for _ in 0..ROUNDS {
        for (c, t) in configs.iter_mut().zip(times.iter_mut()) {
            t.push((c.run)());
        }
    }
    println!(
        "\n{:<36} {:>14} {:>14}",
        "configuration", "best µs/step", "median µs/step"
    );
    let mut best = Vec::new();
    for (c, t) in configs.iter().zip(times.iter_mut()) {
        t.sort_by(f64::total_cmp);
        let (b, m) = (t[0], t[t.len() / 2]);
        println!("{:<36} {:>14.1} {:>14.1}", c.name, b * 1e6, m * 1e6);
        best.push((c.grid, c.sweeps, b));
    }
    println!("\nBoussinesq / hydrostatic, best rounds:");
    for grid in ["64x64", "1024x1", "256x256-1t", "256x256-2t"] {
        let of = |s: Option<u32>| {
            best.iter()
                .find(|b| b.0 == grid && b.1 == s)
                .map_or(f64::NAN, |b| b.2)
        };
        let hyd = of(None);
        println!(
            "  {grid:<12} 4 sweeps {:.2}x, 1 sweep {:.2}x",
            of(Some(4)) / hyd,
            of(Some(1)) / hyd
        );
    }
    let of = |g: &str, s: Option<u32>| {
        best.iter()
            .find(|b| b.0 == g && b.1 == s)
            .map_or(f64::NAN, |b| b.2)
    };
    println!(
        "  host 2 threads / 1 thread: hydrostatic {:.2}, Boussinesq 4 sweeps {:.2}",
        of("256x256-2t", None) / of("256x256-1t", None),
        of("256x256-2t", Some(4)) / of("256x256-1t", Some(4))
    );
}
