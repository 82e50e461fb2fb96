//! Helpers for the comparison tests of the 2-D finite-volume solver (`tests/tests/fv.rs`).
//!
//! They hold the bookkeeping those tests share, and no physics: a [`Sim`] bundles a grid (the
//! host's [`HostGrid`] or the kernel's fixed-size [`Grid`]) with its model; [`run_to`] advances
//! either to an end time with the kernel's `Model::advance_to` and collects the step statistics;
//! [`kernel_grid`] copies a host grid's bed and state into a kernel grid of any scalar;
//! [`cell_average`] averages a piecewise closed
//! form over a cell (exactly for piecewise cubics); [`last_crossing`], [`symmetry_errors`] and
//! [`radius_classes`] measure profiles and 2-D fields.

use std::ops::ControlFlow;
use std::path::Path;
use talus_host::failure::Failure;
use talus_host::fv::HostGrid;
use talus_host::fv::any::AnyConfig;
use talus_host::scene::{Built, Scene};
use talus_kernel::fv::{
    Cell, ColumnStore, Config, ErodibleStore, Grid, Model, NhStore, StepReport, Stop, Storage,
};
use talus_kernel::{Error, Real};

/// A grid with the model that steps it.
#[derive(Debug)]
pub struct Sim<C: Config, G> {
    /// The grid and its state.
    pub grid: G,
    /// Scheme, physics, dispersive part, boundaries.
    pub model: Model<C>,
}

impl<C: Config, G: Clone> Clone for Sim<C, G> {
    fn clone(&self) -> Self {
        Sim {
            grid: self.grid.clone(),
            model: self.model.clone(),
        }
    }
}

/// The host's solver on a built scene, with the scene's run-time choices.
pub type HostSim = Sim<AnyConfig<f64>, HostGrid<f64>>;

/// The kernel's fixed-size grid with run-time choices in the scalar `T` (hydrostatic: the grid
/// has no storage for the correction).
pub type KernelSim<T, const NX: usize, const NY: usize> = Sim<AnyConfig<T>, Grid<T, NX, NY>>;

impl HostSim {
    /// The host simulation of a built scene.
    pub fn from_built(b: Built) -> Self {
        Sim {
            grid: b.grid,
            model: b.model,
        }
    }

    /// Builds `scene` (relative paths against the working directory) and returns its host
    /// simulation.
    pub fn from_scene(scene: &Scene) -> Result<Self, Failure> {
        Ok(Self::from_built(scene.build(Path::new("."))?))
    }
}

/// What the tests read of a grid, whatever its storage.
pub trait Cells {
    /// The scalar.
    type T: Real;
    /// Cells along x and y.
    fn size(&self) -> (usize, usize);
    /// The state, row-major from the south (cell (i, j) at `j * nx + i`).
    fn state(&self) -> Vec<Cell<Self::T>>;
    /// The grid's own volume Σ h dx dy (m³).
    fn volume(&self) -> Self::T;
}

impl<T: Real> Cells for HostGrid<T> {
    type T = T;
    fn size(&self) -> (usize, usize) {
        HostGrid::size(self)
    }
    fn state(&self) -> Vec<Cell<T>> {
        self.cells().to_vec()
    }
    fn volume(&self) -> T {
        HostGrid::volume(self)
    }
}

impl<
    T: Real,
    const NX: usize,
    const NY: usize,
    S: NhStore<T>,
    B: ErodibleStore<T>,
    W: ColumnStore<T>,
> Cells for Grid<T, NX, NY, S, B, W>
{
    type T = T;
    fn size(&self) -> (usize, usize) {
        (NX, NY)
    }
    fn state(&self) -> Vec<Cell<T>> {
        self.cells().iter().flatten().copied().collect()
    }
    fn volume(&self) -> T {
        Grid::volume(self)
    }
}

impl<C: Config, G: Cells<T = C::T>> Cells for Sim<C, G> {
    type T = C::T;
    fn size(&self) -> (usize, usize) {
        self.grid.size()
    }
    fn state(&self) -> Vec<Cell<C::T>> {
        self.grid.state()
    }
    fn volume(&self) -> C::T {
        self.grid.volume()
    }
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Run<T> {
    /// The time reached (s): t_end exactly.
    pub t: T,
    /// Steps taken.
    pub steps: usize,
    /// The time step of each step (s).
    pub dts: Vec<T>,
    /// Cells clamped to zero depth, summed over the steps (expected: 0).
    pub clamped: u64,
    /// The largest Courant number of any step.
    pub max_courant: T,
}

/// Why a run did not reach its end time.
#[derive(Debug, Clone, PartialEq)]
pub enum RunError {
    /// A step failed (the step's error; the grid is as it was before that step).
    Step(Error),
    /// The step budget ran out, or Δt fell below the resolution of t, first.
    Stopped {
        /// Why.
        stop: Stop,
        /// The steps taken.
        steps: usize,
        /// The time reached (s).
        t: f64,
    },
    /// The times do not make a run (t_end ≤ t0, dt_max ≤ 0, or not finite).
    BadTimes,
}

/// Steps `sim` from `t0` to `t_end` with steps of at most `dt_max` (the CFL condition may make
/// them smaller), in at most `max_steps` steps, by the kernel's [`Model::advance_to`]: the last
/// step lands exactly on `t_end`. After every step `observe` sees the grid, the time reached
/// and the step's report.
pub fn run_to<C, G>(
    sim: &mut Sim<C, G>,
    t0: C::T,
    t_end: C::T,
    dt_max: C::T,
    max_steps: usize,
    mut observe: impl FnMut(&G, C::T, &StepReport<C::T>),
) -> Result<Run<C::T>, RunError>
where
    C: Config,
    G: Storage<C::T>,
{
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0 && dt_max > C::T::ZERO) {
        return Err(RunError::BadTimes);
    }
    let model = sim
        .model
        .clone()
        .with_dt_max(dt_max)
        .map_err(RunError::Step)?;
    set_time(&mut sim.grid, t0)?;
    let mut run = Run {
        t: t0,
        steps: 0,
        dts: Vec::new(),
        clamped: 0,
        max_courant: C::T::ZERO,
    };
    let watch = |g: &G, r: &StepReport<C::T>| {
        run.steps += 1;
        run.dts.push(r.dt);
        run.clamped += u64::from(r.clamped);
        run.max_courant = run.max_courant.max(r.courant);
        observe(g, g.time(), r);
        ControlFlow::Continue(())
    };
    let done = model
        .advance_to(&mut sim.grid, t_end, max_steps as u64, watch)
        .map_err(RunError::Step)?;
    run.t = done.t;
    if done.stop != Stop::Reached {
        return Err(RunError::Stopped {
            stop: done.stop,
            steps: run.steps,
            t: run.t.to_f64(),
        });
    }
    Ok(run)
}

/// Advances `a` from its time to `t_end` with the kernel's [`Model::advance_to`] (in at most
/// `max_steps` steps) and steps `b` beside it, each step of `b` capped as `a`'s step was (so
/// that both take the same steps while their states agree), `b`'s clock then set to `a`'s;
/// after every step `check` sees both grids and both reports. Returns the steps taken.
pub fn lockstep<CA, GA, CB, GB>(
    a: &mut Sim<CA, GA>,
    b: &mut Sim<CB, GB>,
    t_end: CA::T,
    max_steps: usize,
    mut check: impl FnMut(&GA, &GB, &StepReport<CA::T>, &StepReport<CA::T>),
) -> Result<usize, RunError>
where
    CA: Config,
    GA: Storage<CA::T>,
    CB: Config<T = CA::T>,
    GB: Storage<CA::T>,
{
    let mut failed = None;
    let (bm, bg) = (&b.model, &mut b.grid);
    let beside = |ga: &GA, ra: &StepReport<CA::T>| {
        let rb = bm.step(bg, ra.cap).and_then(|rb| {
            set_time(bg, ga.time())
                .map(|()| rb)
                .map_err(|_| Error::invalid("t", 0.0, ""))
        });
        match rb {
            Ok(rb) => {
                check(ga, bg, ra, &rb);
                ControlFlow::Continue(())
            }
            Err(e) => {
                failed = Some(e);
                ControlFlow::Break(())
            }
        }
    };
    let done = a
        .model
        .advance_to(&mut a.grid, t_end, max_steps as u64, beside)
        .map_err(RunError::Step)?;
    if let Some(e) = failed {
        return Err(RunError::Step(e));
    }
    if done.stop != Stop::Reached {
        return Err(RunError::Stopped {
            stop: done.stop,
            steps: done.steps as usize,
            t: done.t.to_f64(),
        });
    }
    Ok(done.steps as usize)
}

/// Runs `scene` (hydrostatic, `NX` × `NY` cells) on the kernel's fixed-size grid in f64 and on
/// the host's grid in lockstep to `t_end` (s), asserting after every step that both took the
/// same step and hold the same state to the last bit, and at the end the same volume; returns
/// the steps taken. Panics (a failing test) if they differ or nothing moved.
pub fn assert_kernel_matches_host<const NX: usize, const NY: usize>(
    scene: &Scene,
    t_end: f64,
) -> usize {
    let built = scene.build(Path::new(".")).expect("the scene builds");
    let mut k = kernel_sim::<f64, NX, NY>(&built).expect("a kernel grid of the scene's size");
    assert_eq!(k.model.physics(), built.model.physics());
    assert_eq!(k.model.scheme(), built.model.scheme());
    k.model = k
        .model
        .with_dt_max(scene.run.dt_max)
        .expect("the scene's dt_max");
    let mut h = HostSim::from_built(built);
    let mut moved = false;
    let steps = lockstep(&mut k, &mut h, t_end, 10_000_000, |kg, hg, a, b| {
        assert_eq!(a, b);
        assert_eq!(kg.state(), hg.state());
        moved |= hg.state().iter().any(|c| c.hu != 0.0 || c.hv != 0.0);
    })
    .expect("both reach t_end");
    assert!(moved, "nothing moved");
    assert_eq!(k.volume(), h.volume());
    steps
}

/// Sets the time of a grid's state, whatever its storage: what [`run_to`] starts from.
fn set_time<T: Real, G: Storage<T>>(g: &mut G, t: T) -> Result<(), RunError> {
    let (mut view, _) = g.views().map_err(RunError::Step)?;
    view.set_time(t).map_err(RunError::Step)
}

/// Steps `sim` from `t0` with the prescribed step sizes `dts` (each as `dt_max`) and returns the
/// reports, so that the caller can check which steps the CFL condition made smaller.
pub fn run_with_steps<C, G>(
    sim: &mut Sim<C, G>,
    t0: C::T,
    dts: &[C::T],
) -> Result<Vec<StepReport<C::T>>, RunError>
where
    C: Config,
    G: Storage<C::T>,
{
    set_time(&mut sim.grid, t0)?;
    dts.iter()
        .map(|&dt| sim.model.step(&mut sim.grid, dt).map_err(RunError::Step))
        .collect()
}

/// A kernel grid of `NX` × `NY` cells with the bed and the state of a host grid, converted to
/// the scalar `T` (rounded to nearest).
pub fn kernel_grid<T: Real, const NX: usize, const NY: usize>(
    host: &HostGrid<f64>,
) -> Result<Grid<T, NX, NY>, Error> {
    let (nx, ny) = host.size();
    if (nx, ny) != (NX, NY) {
        return Err(Error::Storage {
            what: "kernel grid cells",
            needed: nx * ny,
            provided: NX * NY,
        });
    }
    let mut zb = [[T::ZERO; NX]; NY];
    for (j, row) in zb.iter_mut().enumerate() {
        for (i, z) in row.iter_mut().enumerate() {
            *z = T::from_f64(host.bed()[j * nx + i]);
        }
    }
    let (dx, dy) = host.spacing();
    let mut g = Grid::new(T::from_f64(dx), T::from_f64(dy), zb)?;
    for j in 0..NY {
        for i in 0..NX {
            let c = host.cells()[j * nx + i];
            g.set(i, j, convert(c))?;
        }
    }
    Ok(g)
}

/// A cell in another scalar (a dry cell stays exactly dry).
pub fn convert<T: Real>(c: Cell<f64>) -> Cell<T> {
    Cell {
        h: T::from_f64(c.h),
        hu: T::from_f64(c.hu),
        hv: T::from_f64(c.hv),
    }
}

/// The kernel simulation of a built scene in the scalar `T` on an `NX` × `NY` grid: the built
/// bed and initial state, the scene's model made in `T` ([`Scene::model`]; the grid has no
/// storage for the Boussinesq correction, so the scene is hydrostatic).
pub fn kernel_sim<T: Real, const NX: usize, const NY: usize>(
    built: &Built,
) -> Result<KernelSim<T, NX, NY>, Failure> {
    Ok(Sim {
        grid: kernel_grid(&built.grid)?,
        model: built.scene.model::<T>()?,
    })
}

/// The mean of `f` over [a, b], exact (to rounding) for an `f` that is a polynomial of degree
/// ≤ 3 between consecutive `breaks`: two-point Gauss-Legendre on each piece, whose nodes lie
/// inside the piece, so a jump or a kink at a break never leaks in.
pub fn cell_average(f: impl Fn(f64) -> f64, a: f64, b: f64, breaks: &[f64]) -> f64 {
    let mut cuts: Vec<f64> = breaks.iter().copied().filter(|&x| x > a && x < b).collect();
    cuts.sort_by(f64::total_cmp);
    let node = 0.5 / 3f64.sqrt();
    let mut s = 0.0;
    let mut lo = a;
    for &hi in cuts.iter().chain(std::iter::once(&b)) {
        let (w, mid) = (hi - lo, 0.5 * (lo + hi));
        s += 0.5 * w * (f(mid - node * w) + f(mid + node * w));
        lo = hi;
    }
    s / (b - a)
}

/// Where a profile `hs` sampled at increasing `xs` last falls through `level`: linear
/// interpolation between the last sample above `level` and the next one (the last sample itself
/// if it is the last of the profile); `None` if no sample is above `level`.
pub fn last_crossing(xs: &[f64], hs: &[f64], level: f64) -> Option<f64> {
    let i = hs.iter().rposition(|&h| h > level)?;
    match (xs.get(i), xs.get(i + 1), hs.get(i), hs.get(i + 1)) {
        (Some(&x0), Some(&x1), Some(&a), Some(&b)) => Some(x0 + (x1 - x0) * (a - level) / (a - b)),
        (Some(&x0), ..) => Some(x0),
        _ => None,
    }
}

/// The largest differences of a field `v` on an `n` × `n` grid (row-major, `v[j * n + i]`) from
/// its mirror images: (about the middle of x, about the middle of y, about the diagonal i = j).
pub fn symmetry_errors(v: &[f64], n: usize) -> (f64, f64, f64) {
    let at = |i: usize, j: usize| v.get(j * n + i).copied().unwrap_or(f64::NAN);
    let (mut mx, mut my, mut md) = (0.0f64, 0.0f64, 0.0f64);
    for j in 0..n {
        for i in 0..n {
            let c = at(i, j);
            // NaN-safe: a NaN anywhere makes the error infinite.
            let d = |o: f64| {
                let e = (c - o).abs();
                if e.is_nan() { f64::INFINITY } else { e }
            };
            mx = mx.max(d(at(n - 1 - i, j)));
            my = my.max(d(at(i, n - 1 - j)));
            md = md.max(d(at(j, i)));
        }
    }
    (mx, my, md)
}

/// The cells of an `n` × `n` grid grouped by their exact distance from the grid's centre, keeping
/// only the groups that the grid's own mirror symmetries do not make equal: groups holding cells
/// at two or more different offsets (|Δi|, |Δj|) up to order (e.g. offsets (1, 7) and (5, 5) in
/// half-cells, both at radius √50). Each group: (squared radius in half-cells², row-major cell
/// indices).
pub fn radius_classes(n: usize) -> Vec<(u64, Vec<usize>)> {
    use std::collections::BTreeMap;
    let mut classes: BTreeMap<u64, Vec<(u64, u64, usize)>> = BTreeMap::new();
    for j in 0..n {
        for i in 0..n {
            // Offsets of the centre from the grid's centre in half cells: odd integers.
            let di = (2 * i + 1).abs_diff(n) as u64;
            let dj = (2 * j + 1).abs_diff(n) as u64;
            classes
                .entry(di * di + dj * dj)
                .or_default()
                .push((di.min(dj), di.max(dj), j * n + i));
        }
    }
    classes
        .into_iter()
        .filter(|(_, v)| v.iter().any(|c| (c.0, c.1) != (v[0].0, v[0].1)))
        .map(|(r2, v)| (r2, v.into_iter().map(|c| c.2).collect()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_averages_of_piecewise_quadratics_are_exact() {
        // x² on [0, 1) and 5 beyond: the mean over [0, 2] is (1/3 + 5)/2.
        let f = |x: f64| if x < 1.0 { x * x } else { 5.0 };
        let m = cell_average(f, 0.0, 2.0, &[1.0]);
        assert!((m - (1.0 / 3.0 + 5.0) / 2.0).abs() < 1e-15, "{m}");
        assert!((cell_average(|x| x * x * x, 1.0, 3.0, &[]) - 10.0).abs() < 1e-13);
    }

    #[test]
    fn crossings_symmetries_and_radius_classes() {
        let xs = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(last_crossing(&xs, &[4.0, 3.0, 1.0, 0.0], 2.0), Some(1.5));
        assert_eq!(last_crossing(&xs, &[4.0, 3.0, 2.0, 3.0], 2.0), Some(3.0));
        assert_eq!(last_crossing(&xs, &[0.0; 4], 2.0), None);
        // A field symmetric about x only.
        let v = [
            1.0, 2.0, 2.0, 1.0, 5.0, 6.0, 6.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        let (mx, my, md) = symmetry_errors(&v, 4);
        assert_eq!(mx, 0.0);
        assert!(my > 0.0 && md > 0.0);
        // On 8 × 8 cells, offsets up to 7 half cells: 1² + 7² = 5² + 5² = 50 is the only tie.
        let c = radius_classes(8);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].0, 50);
        assert_eq!(c[0].1.len(), 12);
    }
}
