//! Cell updates per second of the 2-D finite-volume step of (24)-(26) with the closure
//! (39)-(43): the kernel's fixed-size [`Grid`] (concrete types, one thread, f32 and f64) and the
//! host's [`HostGrid`] (f64, the run-time enums of [`talus_host::fv::any`], 1 and 2 rayon
//! threads), first order and MUSCL-minmod, HLLC, on a water and a granular scene.
//!
//! One cell update is one cell advanced by one full SSP-RK2 step (both stages, friction
//! included); criterion reports it as `Throughput::Elements(cells × steps)`.
//!
//! # Scenes
//!
//! Both on a 6.4 m × 6.4 m domain with walls, 64 × 64 cells (dx = 0.1 m: kernel and host) and
//! 256 × 256 (dx = 0.025 m: host only):
//!
//! * `water`: a dam break, 1 m of still water for x < 2 m released onto a dry bed with a
//!   Gaussian bump (0.3 m high, σ = 0.5 m) in its path; K = 1, no friction.
//! * `granular`: a granular cylinder (radius 1 m, 1 m high, centre (1.6, 3.2) m) collapsing on a
//!   plane falling 30° towards +x; φ_int = 34°, φ_bed = 22° (K active/passive, eq. 41) with
//!   Coulomb friction tan φ_bed (eq. 43): the slope is steeper than φ_bed, the mass never stops.
//!
//! Each scene is first run to t = [`SPIN_UP`] s (second order), so that the measured steps see a
//! developed flow (fronts running over the dry bed and the bump, the mass in motion) rather than
//! the first instants; the state is saved. One measured iteration is [`STEPS`] steps from the
//! saved state; restoring it is not timed. The state after the spin-up and after the [`STEPS`]
//! steps is printed (wet and moving cells, largest speed) to show that the flow is active, and
//! the kernel's f64 spun-up state is compared with the host's (printed: bit-identical), so both
//! do the same work.
//!
//! # Configurations
//!
//! * `kernel/{f64,f32}-{water,granular}-{first,second}-64x64`: the kernel, concrete types.
//! * `host/f64-{water,granular}-{first,second}-{64x64,256x256}-{1t,2t}`: the host with the
//!   run-time enums, in a rayon pool of 1 or 2 threads.
//! * `host-static/f64-{water,granular}-{first,second}-64x64-1t`: the host with the kernel's
//!   concrete types; against `host/…-1t` it shows what the run-time dispatch costs, against
//!   `kernel/…` what the host's storage and loops cost.
//!
//! # The table
//!
//! After criterion's report, the configurations that ran are measured again, interleaved: in
//! each of [`ROUNDS`] rounds every configuration runs one iteration, so that a busy spell of the
//! (shared, 2-core) machine slows all of them alike. The table gives, per configuration, the
//! cell updates per second of its best round and of its median round, then the ratios that
//! matter, from the best rounds (contention only ever adds time): second/first order, 2 threads/1
//! thread, host/kernel at equal size, host with enums/host with concrete types, f32/f64 in the
//! kernel. Quote ratios from one run, not across runs. On Linux the table also says how many
//! cores other processes kept busy during the rounds: the 2-thread figures mean something only
//! when that is close to 0.
//!
//! `cargo bench -p talus-benches --bench fv` (about two minutes); criterion's filter works as
//! usual, e.g. `-- kernel/`, and the table then covers what ran.

use criterion::{Criterion, SamplingMode, Throughput};
use rayon::ThreadPool;
use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};
use talus_host::fv::HostGrid;
use talus_host::fv::any::{AnyConfig, AnyDispersion, AnyEarth, AnyFriction, AnyRecon, AnyRiemann};
use talus_kernel::flow::G;
use talus_kernel::fv::{
    Bc, Boundaries, Cell, Config, Coulomb, EarthPressureLaw, Entraining, FirstOrder, FrictionLaw,
    Frictionless, Granular, Grid, Hllc, Hydrostatic, Minmod, Model, Muscl, Physics, Scheme, Serial,
    Storage, Views, Water, unobserved,
};
use talus_kernel::{Error, Real};

/// Side of the kernel's grid (cells), also run on the host for the comparison at equal size.
const SMALL: usize = 64;
/// Side of the host's large grid (cells).
const LARGE: usize = 256;
/// Side of the square domain (m).
const LENGTH: f64 = 6.4;
/// Dry threshold (m).
const H_DRY: f64 = 1e-10;
/// Courant number.
const CFL: f64 = 0.45;
/// Largest time step (s): the CFL condition decides.
const DT_MAX: f64 = 1.0;
/// Time to which each scene runs before it is saved and measured (s).
const SPIN_UP: f64 = 0.3;
/// Steps per measured iteration, from the saved state.
const STEPS: usize = 10;

/// The two scenes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Flow {
    Water,
    Granular,
}

impl Flow {
    const ALL: [Flow; 2] = [Flow::Water, Flow::Granular];

    fn id(self) -> &'static str {
        match self {
            Flow::Water => "water",
            Flow::Granular => "granular",
        }
    }

    /// Bed elevation at (x, y) (m).
    fn bed(self, x: f64, y: f64) -> f64 {
        match self {
            Flow::Water => {
                let r2 = (x - 4.4).powi(2) + (y - 3.2).powi(2);
                0.3 * (-r2 / (2.0 * 0.5 * 0.5)).exp()
            }
            Flow::Granular => -x * 30f64.to_radians().tan(),
        }
    }

    /// Initial depth at (x, y) (m), at rest.
    fn depth(self, x: f64, y: f64) -> f64 {
        let inside = match self {
            Flow::Water => x < 2.0,
            Flow::Granular => (x - 1.6).powi(2) + (y - 3.2).powi(2) < 1.0,
        };
        if inside { 1.0 } else { 0.0 }
    }

    /// The angles (φ_int, φ_bed) of the granular scene (radians).
    fn angles() -> (f64, f64) {
        (34f64.to_radians(), 22f64.to_radians())
    }
}

/// Cell size of an n × n grid on the domain (m).
fn spacing(n: usize) -> f64 {
    LENGTH / n as f64
}

/// Centre of cell (i, j) of an n × n grid (m).
fn centre(n: usize, i: usize, j: usize) -> (f64, f64) {
    let d = spacing(n);
    ((i as f64 + 0.5) * d, (j as f64 + 0.5) * d)
}

/// Walls on all four edges.
fn walls<T: Real>() -> Boundaries<T> {
    Boundaries::all(Bc::Wall)
}

// ---------------------------------------------------------------------------------------------
// Building and stepping the grids.

/// The kernel's grid of `flow`, released, boxed (it is 80 × 64² bytes in f64).
fn kernel_grid<T: Real>(flow: Flow) -> Box<Grid<T, SMALL, SMALL>> {
    let mut zb = [[T::ZERO; SMALL]; SMALL];
    for (j, row) in zb.iter_mut().enumerate() {
        for (i, z) in row.iter_mut().enumerate() {
            let (x, y) = centre(SMALL, i, j);
            *z = T::from_f64(flow.bed(x, y));
        }
    }
    let d = T::from_f64(spacing(SMALL));
    let mut g = Box::new(Grid::new(d, d, zb).expect("a valid bed"));
    for j in 0..SMALL {
        for i in 0..SMALL {
            let (x, y) = centre(SMALL, i, j);
            g.set(i, j, Cell::at_rest(T::from_f64(flow.depth(x, y))))
                .expect("a valid depth");
        }
    }
    g
}

/// The host's n × n grid of `flow`, released.
fn host_grid(flow: Flow, n: usize) -> HostGrid<f64> {
    let mut zb = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = centre(n, i, j);
            zb.push(flow.bed(x, y));
        }
    }
    let d = spacing(n);
    let mut g = HostGrid::new(n, n, d, d, zb).expect("a valid bed");
    for j in 0..n {
        for i in 0..n {
            let (x, y) = centre(n, i, j);
            g.set(i, j, Cell::at_rest(flow.depth(x, y)))
                .expect("a valid depth");
        }
    }
    g
}

/// The kernel's grid, boxed (a newtype, so that it is a storage of its own).
#[derive(Clone)]
struct KernelGrid<T: Real>(Box<Grid<T, SMALL, SMALL>>);

impl<T: Real> Storage<T> for KernelGrid<T> {
    type Exec = Serial;
    type K = ();
    fn time(&self) -> T {
        self.0.time()
    }
    fn views(&mut self) -> Result<Views<'_, T, ()>, Error> {
        self.0.views()
    }
}

/// What the benchmark reads of a grid.
trait State {
    /// Number of cells.
    fn cells(&self) -> usize;
    /// The cells, row by row from the south, as f64.
    fn state(&self) -> Vec<Cell<f64>>;
}

impl<T: Real> State for KernelGrid<T> {
    fn cells(&self) -> usize {
        SMALL * SMALL
    }
    fn state(&self) -> Vec<Cell<f64>> {
        self.0
            .cells()
            .iter()
            .flatten()
            .map(|c| Cell {
                h: c.h.to_f64(),
                hu: c.hu.to_f64(),
                hv: c.hv.to_f64(),
            })
            .collect()
    }
}

impl State for HostGrid<f64> {
    fn cells(&self) -> usize {
        let (nx, ny) = self.size();
        nx * ny
    }
    fn state(&self) -> Vec<Cell<f64>> {
        self.cells().to_vec()
    }
}

/// Advances `g` from its time to `t_end` with the CFL steps of `m`; returns the time reached
/// and the number of steps.
fn run_to<C: Config, G: Storage<C::T>>(m: &Model<C>, g: &mut G, t_end: f64) -> (f64, usize) {
    let a = m
        .advance_to(g, C::T::from_f64(t_end), 1_000_000, unobserved)
        .expect("finite steps");
    (a.t.to_f64(), a.steps as usize)
}

/// Steps `g` `n` times with the CFL steps of `m`; returns the time reached.
fn run_steps<C: Config, G: Storage<C::T>>(m: &Model<C>, g: &mut G, n: usize) -> f64 {
    for _ in 0..n {
        m.step(g, C::T::from_f64(DT_MAX)).expect("a finite step");
    }
    g.time().to_f64()
}

/// Runs `f` inside `pool` if given, else on this thread.
fn within<R: Send>(pool: Option<&ThreadPool>, f: impl FnOnce() -> R + Send) -> R {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// Spins `g` up to [`SPIN_UP`] with `s` (inside `pool` if given) and prints its activity then and
/// [`STEPS`] steps later under `label`; returns the time reached and the spun-up state.
fn spin_up<C, G>(
    label: &str,
    m: &Model<C>,
    g: &mut G,
    pool: Option<&ThreadPool>,
) -> (f64, Vec<Cell<f64>>)
where
    C: Config,
    G: Storage<C::T> + State + Clone + Send,
{
    let (t0, n, before, after) = within(pool, || {
        let (t0, n) = run_to(m, g, SPIN_UP);
        let mut after = g.clone();
        run_steps(m, &mut after, STEPS);
        (t0, n, g.state(), after.state())
    });
    println!(
        "{label}: spin-up {n} steps to t = {t0:.3} s: {}; {STEPS} steps later: {}",
        activity(&before),
        activity(&after)
    );
    (t0, before)
}

/// Wet cells, moving cells (|u| > 1 mm/s) and the largest speed (m/s) of a state, for the
/// printout that shows the flow is active.
fn activity(cells: &[Cell<f64>]) -> String {
    let wet = cells.iter().filter(|c| c.h > 1e-6).count();
    let speed = |c: &Cell<f64>| {
        if c.h > 1e-6 {
            (c.hu * c.hu + c.hv * c.hv).sqrt() / c.h
        } else {
            0.0
        }
    };
    let moving = cells.iter().filter(|c| speed(c) > 1e-3).count();
    let vmax = cells.iter().map(speed).fold(0.0, f64::max);
    format!(
        "{:.0}% wet, {:.0}% moving, max speed {vmax:.2} m/s",
        100.0 * wet as f64 / cells.len() as f64,
        100.0 * moving as f64 / cells.len() as f64
    )
}

// ---------------------------------------------------------------------------------------------
// Configurations.

/// One measured configuration: a saved state, a working copy and a stepper.
struct Measured {
    /// Criterion group: `kernel`, `host` or `host-static`.
    group: &'static str,
    /// Benchmark name within the group.
    id: String,
    /// Cells of the grid.
    cells: usize,
    /// Whether criterion ran it (not filtered out).
    ran: bool,
    /// Restores the saved state (untimed), then times [`STEPS`] steps.
    measure: Box<dyn FnMut() -> Duration>,
}

impl Measured {
    fn new<C, G>(
        group: &'static str,
        id: String,
        saved: &G,
        pool: Option<Arc<ThreadPool>>,
        m: Model<C>,
    ) -> Measured
    where
        C: Config + 'static,
        G: Storage<C::T> + State + Clone + Send + 'static,
    {
        let cells = saved.cells();
        let saved = saved.clone();
        let mut work = saved.clone();
        let measure = move || {
            work.clone_from(&saved);
            let (w, m) = (&mut work, &m);
            let start = Instant::now();
            within(pool.as_deref(), || black_box(run_steps(m, w, STEPS)));
            start.elapsed()
        };
        Measured {
            group,
            id,
            cells,
            ran: false,
            measure: Box::new(measure),
        }
    }

    fn name(&self) -> String {
        format!("{}/{}", self.group, self.id)
    }
}

/// The two orders: name in the configuration's id, and the host's run-time reconstruction (the
/// kernel's are the concrete `FirstOrder` and `Muscl(Minmod)`).
const ORDERS: [(&str, AnyRecon); 2] = [
    ("first", AnyRecon::FirstOrder),
    ("second", AnyRecon::Minmod),
];

/// The host's run-time physics of `flow`.
fn host_physics(flow: Flow) -> Physics<f64, AnyEarth<f64>, AnyFriction<f64>> {
    let p = match flow {
        Flow::Water => Physics::new(G, AnyEarth::Water, AnyFriction::None, H_DRY),
        Flow::Granular => {
            let (pi, pb) = Flow::angles();
            Physics::new(
                G,
                AnyEarth::Granular(Granular::from_angles(pi, pb).expect("valid angles")),
                AnyFriction::Coulomb(Coulomb::new(pb.tan()).expect("a valid tan")),
                H_DRY,
            )
        }
    };
    p.expect("valid physics")
}

/// The kernel's physics of the water scene.
fn kernel_water<T: Real>() -> Physics<T, Water, Frictionless> {
    Physics::new(T::from_f64(G), Water, Frictionless, T::from_f64(H_DRY)).expect("valid physics")
}

/// The kernel's physics of the granular scene.
fn kernel_granular<T: Real>() -> Physics<T, Granular<T>, Coulomb<T>> {
    let (pi, pb) = Flow::angles();
    Physics::new(
        T::from_f64(G),
        Granular::from_angles(T::from_f64(pi), T::from_f64(pb)).expect("valid angles"),
        Coulomb::new(T::from_f64(pb.tan())).expect("a valid tan"),
        T::from_f64(H_DRY),
    )
    .expect("valid physics")
}

/// The kernel's configurations of one scalar type and one scene, first and second order;
/// returns the spun-up state.
fn kernel_configs<T, E, F>(
    out: &mut Vec<Measured>,
    flow: Flow,
    phys: Physics<T, E, F>,
) -> Vec<Cell<f64>>
where
    T: Real + Send + Sync + 'static,
    E: EarthPressureLaw<T> + Send + Sync + 'static,
    F: FrictionLaw<T> + Send + Sync + 'static,
{
    let cfl = T::from_f64(CFL);
    let first = Model::of(
        Scheme::new(Hllc, FirstOrder, cfl).expect("a valid scheme"),
        phys,
        Hydrostatic,
        walls(),
    );
    let second = Model::of(
        Scheme::new(Hllc, Muscl(Minmod), cfl).expect("a valid scheme"),
        phys,
        Hydrostatic,
        walls(),
    );
    let mut g = KernelGrid(kernel_grid::<T>(flow));
    let label = format!("kernel/{}-{}-{SMALL}x{SMALL}", T::NAME, flow.id());
    let (_, state) = spin_up(&label, &second, &mut g, None);
    let id = |order: &str| format!("{}-{}-{order}-{SMALL}x{SMALL}", T::NAME, flow.id());
    out.push(Measured::new("kernel", id("first"), &g, None, first));
    out.push(Measured::new("kernel", id("second"), &g, None, second));
    state
}

/// The host with the kernel's concrete types, one thread, at the kernel's size.
fn host_static_configs<E, F>(
    out: &mut Vec<Measured>,
    flow: Flow,
    phys: Physics<f64, E, F>,
    pool: &Arc<ThreadPool>,
) where
    E: EarthPressureLaw<f64> + Send + Sync + 'static,
    F: FrictionLaw<f64> + Send + Sync + 'static,
{
    let first = Model::of(
        Scheme::new(Hllc, FirstOrder, CFL).expect("a valid scheme"),
        phys,
        Hydrostatic,
        walls(),
    );
    let second = Model::of(
        Scheme::new(Hllc, Muscl(Minmod), CFL).expect("a valid scheme"),
        phys,
        Hydrostatic,
        walls(),
    );
    let mut g = host_grid(flow, SMALL);
    let label = format!("host-static/f64-{}-{SMALL}x{SMALL}", flow.id());
    spin_up(&label, &second, &mut g, Some(pool));
    let id = |order: &str| format!("f64-{}-{order}-{SMALL}x{SMALL}-1t", flow.id());
    let p = Some(pool.clone());
    out.push(Measured::new(
        "host-static",
        id("first"),
        &g,
        p.clone(),
        first,
    ));
    out.push(Measured::new("host-static", id("second"), &g, p, second));
}

/// The host with the run-time enums at both sizes, both orders, 1 and 2 threads; `kernel` is
/// the kernel's f64 spun-up state of the same scene, to check both do the same work.
fn host_configs(
    out: &mut Vec<Measured>,
    flow: Flow,
    pools: &[(usize, Arc<ThreadPool>)],
    kernel: &[Cell<f64>],
) {
    let phys = host_physics(flow);
    let phys = phys.with_friction(Entraining::off(*phys.friction()));
    let run = |recon| -> Model<AnyConfig<f64>> {
        Model::new(
            Scheme::new(AnyRiemann::Hllc, recon, CFL).expect("a valid scheme"),
            phys,
            AnyDispersion::Hydrostatic,
            walls(),
        )
    };
    let widest = pools.last().map(|(_, p)| p.as_ref());
    for n in [SMALL, LARGE] {
        let mut g = host_grid(flow, n);
        let label = format!("host/f64-{}-{n}x{n}", flow.id());
        let (_, state) = spin_up(&label, &run(AnyRecon::Minmod), &mut g, widest);
        if n == SMALL {
            let same = state == kernel;
            println!(
                "host/f64-{}-{n}x{n}: spun-up state bit-identical to the kernel's f64: {same}",
                flow.id()
            );
        }
        for (order, recon) in ORDERS {
            for (threads, pool) in pools {
                let id = format!("f64-{}-{order}-{n}x{n}-{threads}t", flow.id());
                let p = Some(pool.clone());
                out.push(Measured::new("host", id, &g, p, run(recon)));
            }
        }
    }
}

/// Every configuration, spun up.
fn configs() -> Vec<Measured> {
    let pools: Vec<(usize, Arc<ThreadPool>)> = [1, 2]
        .into_iter()
        .map(|n| {
            let p = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .expect("a thread pool");
            (n, Arc::new(p))
        })
        .collect();
    let mut out = Vec::new();
    let water = kernel_configs::<f64, _, _>(&mut out, Flow::Water, kernel_water());
    kernel_configs::<f32, _, _>(&mut out, Flow::Water, kernel_water());
    let granular = kernel_configs::<f64, _, _>(&mut out, Flow::Granular, kernel_granular());
    kernel_configs::<f32, _, _>(&mut out, Flow::Granular, kernel_granular());
    if let Some((_, one)) = pools.first() {
        host_static_configs(&mut out, Flow::Water, kernel_water::<f64>(), one);
        host_static_configs(&mut out, Flow::Granular, kernel_granular::<f64>(), one);
    }
    host_configs(&mut out, Flow::Water, &pools, &water);
    host_configs(&mut out, Flow::Granular, &pools, &granular);
    out
}

// ---------------------------------------------------------------------------------------------
// Criterion.

/// Benchmarks every configuration with criterion.
fn bench(c: &mut Criterion, all: &mut [Measured]) {
    for cfg in all.iter_mut() {
        // The 256 × 256 runs take 0.1-0.3 s per iteration: 10 samples of one iteration each.
        let slow = cfg.cells > SMALL * SMALL;
        let mut g = c.benchmark_group(cfg.group);
        g.sample_size(10)
            .throughput(Throughput::Elements((cfg.cells * STEPS) as u64))
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_millis(if slow { 3000 } else { 700 }))
            .sampling_mode(SamplingMode::Flat);
        let (id, measure, ran) = (cfg.id.clone(), &mut cfg.measure, &mut cfg.ran);
        g.bench_function(id, |b| {
            *ran = true;
            b.iter_custom(|iters| (0..iters).map(|_| measure()).sum())
        });
        g.finish();
    }
}

// ---------------------------------------------------------------------------------------------
// The table.

/// Rounds of the interleaved measurement behind the table.
const ROUNDS: usize = 40;

/// Cell updates per second of the best and the median round of one configuration.
struct Rate {
    best: f64,
    median: f64,
}

/// Clock ticks from Linux's /proc: (busy, total) of the whole machine, summed over its CPUs,
/// and the CPU time of this process. `None` elsewhere.
fn cpu_ticks() -> Option<(u64, u64, u64)> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    // "cpu  user nice system idle iowait irq softirq steal guest guest_nice"
    let v: Vec<u64> = stat
        .lines()
        .next()?
        .split_whitespace()
        .skip(1)
        .take(8)
        .map(|x| x.parse().ok())
        .collect::<Option<_>>()?;
    let total: u64 = v.iter().sum();
    let idle = v.get(3)? + v.get(4)?;
    // /proc/self/stat: after the command name in parentheses, field 3 (state) onwards; utime
    // and stime are fields 14 and 15.
    let me = std::fs::read_to_string("/proc/self/stat").ok()?;
    let f: Vec<&str> = me.rsplit_once(')')?.1.split_whitespace().collect();
    let own = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    Some((total - idle, total, own))
}

/// The average number of cores other processes kept busy between two [`cpu_ticks`] readings.
fn others_cores(before: Option<(u64, u64, u64)>, after: Option<(u64, u64, u64)>) -> Option<f64> {
    let ((b0, t0, o0), (b1, t1, o1)) = (before?, after?);
    let cpus = std::thread::available_parallelism().ok()?.get() as f64;
    let total = t1.checked_sub(t0).filter(|&t| t > 0)? as f64;
    let busy = b1.saturating_sub(b0).saturating_sub(o1.saturating_sub(o0)) as f64;
    Some(busy / total * cpus)
}

/// Measures the configurations criterion ran, interleaved, [`ROUNDS`] rounds; returns their
/// rates and the average number of cores other processes used meanwhile (if known).
fn interleaved(all: &mut [Measured]) -> (Vec<(String, usize, Rate)>, Option<f64>) {
    let before = cpu_ticks();
    let mut ran: Vec<&mut Measured> = all.iter_mut().filter(|c| c.ran).collect();
    let n = ran.len();
    let mut times = vec![Vec::with_capacity(ROUNDS); n];
    for round in 0..ROUNDS {
        // Each round starts one configuration later, so that none always runs first.
        for k in 0..n {
            let at = (round + k) % n;
            if let (Some(cfg), Some(t)) = (ran.get_mut(at), times.get_mut(at)) {
                t.push((cfg.measure)().as_secs_f64());
            }
        }
    }
    let others = others_cores(before, cpu_ticks());
    let rates = ran
        .iter()
        .zip(times.iter_mut())
        .map(|(cfg, t)| {
            t.sort_by(f64::total_cmp);
            let work = (cfg.cells * STEPS) as f64;
            let best = t.first().map_or(f64::NAN, |&x| work / x);
            let median = t.get(t.len() / 2).map_or(f64::NAN, |&x| work / x);
            (cfg.name(), cfg.cells, Rate { best, median })
        })
        .collect();
    (rates, others)
}

/// Prints the table and the ratios; `others` is the number of cores other processes used
/// meanwhile.
fn table(rates: &[(String, usize, Rate)], others: Option<f64>) {
    if rates.is_empty() {
        return;
    }
    let cpus = std::thread::available_parallelism().map_or(0, |n| n.get());
    if let Some(o) = others {
        println!(
            "\nDuring the rounds other processes kept {o:.2} of the {cpus} cores busy on average \
             (2-thread figures assume a free second core)."
        );
    }
    println!(
        "\nCell updates per second (Mcell/s), {ROUNDS} interleaved rounds of {STEPS} steps each:"
    );
    println!(
        "{:<44} {:>7} {:>9} {:>9}",
        "configuration", "cells", "best", "median"
    );
    for (name, cells, r) in rates {
        println!(
            "{name:<44} {cells:>7} {:>9.2} {:>9.2}",
            r.best / 1e6,
            r.median / 1e6
        );
    }
    let best = |name: &str| {
        rates
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, _, r)| r.best)
    };
    println!("\nRatios of cell updates per second (best rounds):");
    let ratio = |label: String, a: String, b: String| {
        if let (Some(x), Some(y)) = (best(&a), best(&b)) {
            println!("{label:<58} {:>6.2}", x / y);
        }
    };
    let s = format!("{SMALL}x{SMALL}");
    for flow in Flow::ALL {
        let f = flow.id();
        for t in ["f64", "f32"] {
            ratio(
                format!("second/first order, kernel {t} {f} {s}"),
                format!("kernel/{t}-{f}-second-{s}"),
                format!("kernel/{t}-{f}-first-{s}"),
            );
        }
        for n in [SMALL, LARGE] {
            for th in [1, 2] {
                ratio(
                    format!("second/first order, host {f} {n}x{n} {th}t"),
                    format!("host/f64-{f}-second-{n}x{n}-{th}t"),
                    format!("host/f64-{f}-first-{n}x{n}-{th}t"),
                );
            }
        }
    }
    for flow in Flow::ALL {
        let f = flow.id();
        for n in [SMALL, LARGE] {
            for (order, _) in ORDERS {
                ratio(
                    format!("2 threads/1 thread, host {f} {order} {n}x{n}"),
                    format!("host/f64-{f}-{order}-{n}x{n}-2t"),
                    format!("host/f64-{f}-{order}-{n}x{n}-1t"),
                );
            }
        }
    }
    for flow in Flow::ALL {
        let f = flow.id();
        for (order, _) in ORDERS {
            let k = format!("kernel/f64-{f}-{order}-{s}");
            for th in [1, 2] {
                ratio(
                    format!("host {th}t/kernel, f64 {f} {order} {s}"),
                    format!("host/f64-{f}-{order}-{s}-{th}t"),
                    k.clone(),
                );
            }
            ratio(
                format!("host-static 1t/kernel, f64 {f} {order} {s}"),
                format!("host-static/f64-{f}-{order}-{s}-1t"),
                k,
            );
            ratio(
                format!("host (enums)/host-static, 1t f64 {f} {order} {s}"),
                format!("host/f64-{f}-{order}-{s}-1t"),
                format!("host-static/f64-{f}-{order}-{s}-1t"),
            );
        }
    }
    for flow in Flow::ALL {
        let f = flow.id();
        for (order, _) in ORDERS {
            ratio(
                format!("f32/f64, kernel {f} {order} {s}"),
                format!("kernel/f32-{f}-{order}-{s}"),
                format!("kernel/f64-{f}-{order}-{s}"),
            );
        }
    }
}

fn main() {
    let start = Instant::now();
    let mut all = configs();
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c, &mut all);
    c.final_summary();
    // `cargo test --benches` runs each benchmark once to check it works: no table then.
    if !std::env::args().any(|a| a == "--test") {
        let (rates, others) = interleaved(&mut all);
        table(&rates, others);
    }
    println!("\nbench wall time {:.0} s", start.elapsed().as_secs_f64());
}
