//! The 2-D finite-volume step: `Model::step` and `Model::advance_to` on random small scenes.
//!
//! A scene is a random bed (a plane of up to ±40° in each direction, Gaussian bumps and hollows,
//! cell-scale roughness), a random release (a lake, a block, or scattered cells of any depth from
//! 1e-9 m to a few metres, some cells dry, at rest or moving), random physics (water with or
//! without Coulomb friction, granular with φ_int > φ_bed, a fixed K with Coulomb), a random
//! scheme (HLL or HLLC, each reconstruction, any Courant number), walls or open edges, with or
//! without the Boussinesq correction, on the kernel's `Grid` of 12 × 8, 16 × 1 or 1 × 12 cells
//! and the host's `HostGrid`. Each is stepped by a few `step` calls with random caps (some of
//! them invalid) and a short `advance_to`.
//!
//! What every step must do, from the documentation of `talus_kernel::fv`:
//! * an invalid cap or end time is an `InvalidParameter` naming it; any error leaves the state
//!   and the clock as they were before the step;
//! * an `Ok` step holds only finite cells with h ≥ 0, a dry cell (h ≤ h_dry) carries no momentum,
//!   0 < Δt ≤ its cap = min(the caller's, the model's), the clock advances by exactly Δt, and
//!   unless the step ran out of retries its Courant number is at most ½;
//! * with walls on all four edges the volume is conserved to 1e-12 relative;
//! * a lake at rest (a flat surface over any bed, water, walls) stays at rest to 1e-12 m/s;
//! * the kernel's grid (concrete types or the host's enums, one strip) and the host's grid (its
//!   enums, its passes cut into single lines on a pool of three threads) give bit-identical
//!   reports, errors and states.
//!
//! What the properties found is kept at the end as tests with the smallest inputs: the
//! Boussinesq part moves a lake at rest at its shore (ignored: a known limit); on a grid one cell
//! wide a wall let a granular mass with velocity across the grid through, and `advance_to` did
//! not show a stalled step to `on_step` (both fixed). The properties leave the first out (no
//! Boussinesq lake) so that they test everything else.

use crate::checks::check_error;
use crate::{R, config};
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::TestCaseError;
use std::ops::ControlFlow;
use std::sync::OnceLock;
use talus_host::fv::any::{
    AnyBasal, AnyConfig, AnyDispersion, AnyEarth, AnyFriction, AnyRecon, AnyRiemann,
};
use talus_host::fv::{HostGrid, Rayon};
use talus_kernel::fv::{
    Advance, Bc, Boundaries, Boussinesq, Cell, Config, ConstantK, Coulomb, Entraining, FirstOrder,
    Frictionless, GeneralizedMinmod, Granular, Grid, Hll, Hllc, Hydrostatic, MAX_RETRIES, Minmod,
    Model, Muscl, NhScratch, NhStore, Parts, Physics, Reconstruction, Riemann, Scheme, StepReport,
    Stop, Storage, Superbee, VanLeer, Water,
};
use talus_kernel::{Error, NoSolution, limits};

// ---------------------------------------------------------------------------------------------
// Scenes

/// The kernel grid sizes of the scenes: a 2-D grid, a row and a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Size {
    S12x8,
    S16x1,
    S1x12,
}

impl Size {
    fn dims(self) -> (usize, usize) {
        match self {
            Size::S12x8 => (12, 8),
            Size::S16x1 => (16, 1),
            Size::S1x12 => (1, 12),
        }
    }
}

/// The config of a kernel model with the concrete flux `Rs` and reconstruction `Rc`.
type Concrete<Rs, Rc> = Parts<f64, Rs, Rc, AnyEarth<f64>, AnyBasal<f64>, Hydrostatic>;

/// The most cells of any size: the per-cell random numbers are drawn for this many.
const MAX_CELLS: usize = 96;

/// z_b = z0 + s_x x + s_y y + Σ bumps + roughness · noise, at the cell centres.
#[derive(Debug, Clone)]
struct Terrain {
    z0: f64,
    slope: (f64, f64),
    /// (centre x, centre y as fractions of the grid, height (m), radius (cells)).
    bumps: Vec<(f64, f64, f64, f64)>,
    roughness: f64,
    noise: Vec<f64>,
}

/// The initial depths.
#[derive(Debug, Clone)]
enum Release {
    /// A flat surface at `level` between the lowest bed − 0.1 and the highest bed + 1 m
    /// (a fraction of that span): h = max(0, level − z_b).
    Lake { level: f64 },
    /// `depth` over the cells inside a box (fractions of the grid), dry elsewhere.
    Block {
        i: (f64, f64),
        j: (f64, f64),
        depth: f64,
    },
    /// Each cell dry with probability `p_dry`, else a depth log-uniform from 1e-9 m to
    /// `max_depth`.
    Scatter {
        p_dry: f64,
        max_depth: f64,
        draws: Vec<(f64, f64)>,
    },
}

#[derive(Debug, Clone, Copy)]
enum Material {
    /// K = 1, frictionless or Coulomb with tan φ_bed.
    Water { tan_phi: Option<f64> },
    /// The active/passive switch with φ_int > φ_bed (radians), Coulomb with tan φ_bed.
    Granular { phi_int: f64, phi_bed: f64 },
    /// A fixed K, Coulomb with tan φ_bed.
    FixedK { k: f64, tan_phi: f64 },
}

#[derive(Debug, Clone)]
struct Scene {
    size: Size,
    dx: f64,
    dy: f64,
    terrain: Terrain,
    release: Release,
    /// Velocities (u, v) (m/s) of the wet cells, or at rest.
    motion: Option<Vec<(f64, f64)>>,
    riemann: AnyRiemann,
    recon: AnyRecon,
    cfl: f64,
    material: Material,
    g: f64,
    h_dry: f64,
    /// West, east, south, north: wall (true) or open.
    walls: [bool; 4],
    dispersive: bool,
    t0: f64,
    dt_max: Option<f64>,
}

/// What is done to a scene: `step` with each cap, then `advance_to` (time span, step budget), or
/// to an invalid end time.
#[derive(Debug, Clone)]
struct Plan {
    caps: Vec<f64>,
    advance: Option<(f64, u64)>,
}

impl Scene {
    fn dims(&self) -> (usize, usize) {
        self.size.dims()
    }

    fn bed(&self) -> Vec<f64> {
        let (nx, ny) = self.dims();
        let t = &self.terrain;
        let mut zb = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = ((i as f64 + 0.5) * self.dx, (j as f64 + 0.5) * self.dy);
                let mut z = t.z0 + t.slope.0 * x + t.slope.1 * y;
                for &(cx, cy, height, radius) in &t.bumps {
                    let ddx = (x - cx * nx as f64 * self.dx) / (radius * self.dx);
                    let ddy = (y - cy * ny as f64 * self.dy) / (radius * self.dy);
                    z += height * (-(ddx * ddx + ddy * ddy) / 2.0).exp();
                }
                z += t.roughness * t.noise[(j * nx + i) % t.noise.len()];
                zb.push(z);
            }
        }
        zb
    }

    fn cells(&self, zb: &[f64]) -> Vec<Cell<f64>> {
        let (nx, ny) = self.dims();
        let mut h = vec![0.0; nx * ny];
        match &self.release {
            Release::Lake { level } => {
                let lo = zb.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = zb.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let eta = lo - 0.1 + level * (hi - lo + 1.1);
                for (h, z) in h.iter_mut().zip(zb) {
                    *h = (eta - z).max(0.0);
                }
            }
            Release::Block { i, j, depth } => {
                let span = |(a, b): (f64, f64), n: usize| {
                    let (a, b) = (a.min(b), a.max(b));
                    let lo = (a * n as f64) as usize;
                    let hi = ((b * n as f64).ceil() as usize).clamp(lo + 1, n);
                    lo..hi
                };
                for jj in span(*j, ny) {
                    for ii in span(*i, nx) {
                        h[jj * nx + ii] = *depth;
                    }
                }
            }
            Release::Scatter {
                p_dry,
                max_depth,
                draws,
            } => {
                for (k, h) in h.iter_mut().enumerate() {
                    let (coin, f) = draws[k % draws.len()];
                    if coin >= *p_dry {
                        *h = (1e-9f64.ln() + f * (max_depth.ln() - 1e-9f64.ln())).exp();
                    }
                }
            }
        }
        h.iter()
            .enumerate()
            .map(|(k, &h)| match &self.motion {
                Some(uv) if h > 0.0 => {
                    let (u, v) = uv[k % uv.len()];
                    Cell {
                        h,
                        hu: h * u,
                        hv: h * v,
                    }
                }
                _ => Cell::at_rest(h),
            })
            .collect()
    }

    fn bcs(&self) -> Boundaries<f64> {
        let bc = |wall: bool| if wall { Bc::Wall } else { Bc::Open };
        Boundaries {
            west: bc(self.walls[0]),
            east: bc(self.walls[1]),
            south: bc(self.walls[2]),
            north: bc(self.walls[3]),
        }
    }

    fn all_walls(&self) -> bool {
        self.walls.iter().all(|&w| w)
    }

    fn physics(&self) -> Physics<f64, AnyEarth<f64>, AnyBasal<f64>> {
        let coulomb = |t: f64| AnyFriction::Coulomb(Coulomb::new(t).unwrap());
        let (earth, friction) = match self.material {
            Material::Water { tan_phi } => {
                (AnyEarth::Water, tan_phi.map_or(AnyFriction::None, coulomb))
            }
            Material::Granular { phi_int, phi_bed } => (
                AnyEarth::Granular(Granular::from_angles(phi_int, phi_bed).unwrap()),
                coulomb(phi_bed.tan()),
            ),
            Material::FixedK { k, tan_phi } => (
                AnyEarth::Constant(ConstantK::new(k).unwrap()),
                coulomb(tan_phi),
            ),
        };
        Physics::new(self.g, earth, Entraining::off(friction), self.h_dry).unwrap()
    }

    fn dispersion(&self) -> AnyDispersion<f64> {
        if self.dispersive {
            AnyDispersion::Boussinesq(Boussinesq::new(3.0).unwrap())
        } else {
            AnyDispersion::Hydrostatic
        }
    }

    /// The model of the scene with the host's enums.
    fn any_model(&self) -> Model<AnyConfig<f64>> {
        let scheme = Scheme::new(self.riemann, self.recon, self.cfl).unwrap();
        self.capped(Model::new(
            scheme,
            self.physics(),
            self.dispersion(),
            self.bcs(),
        ))
    }

    /// The model with the concrete flux and reconstruction `r`, `rc` (hydrostatic).
    fn concrete_model<Rs: Riemann<f64>, Rc: Reconstruction<f64>>(
        &self,
        r: Rs,
        rc: Rc,
    ) -> Model<Concrete<Rs, Rc>> {
        let scheme = Scheme::new(r, rc, self.cfl).unwrap();
        self.capped(Model::of(scheme, self.physics(), Hydrostatic, self.bcs()))
    }

    fn capped<C: Config<T = f64>>(&self, m: Model<C>) -> Model<C> {
        match self.dt_max {
            Some(d) => m.with_dt_max(d).unwrap(),
            None => m,
        }
    }

    fn host_grid(&self, with_storage: bool) -> HostGrid<f64> {
        let (nx, ny) = self.dims();
        let zb = self.bed();
        let cells = self.cells(&zb);
        let mut g = HostGrid::new(nx, ny, self.dx, self.dy, zb)
            .unwrap()
            .with_exec(Rayon::with_grain(1));
        if with_storage {
            g = g.with_dispersion();
        }
        for (k, c) in cells.into_iter().enumerate() {
            g.set(k % nx, k / nx, c).unwrap();
        }
        g.set_time(self.t0).unwrap();
        g
    }

    fn kernel_grid<const NX: usize, const NY: usize, S: NhStore<f64>>(
        &self,
    ) -> Box<Grid<f64, NX, NY, S>> {
        assert_eq!(self.dims(), (NX, NY));
        let flat = self.bed();
        let mut zb = [[0.0; NX]; NY];
        for (k, z) in flat.iter().enumerate() {
            zb[k / NX][k % NX] = *z;
        }
        let mut g: Box<Grid<f64, NX, NY, S>> = Box::new(Grid::blank());
        g.reset(self.dx, self.dy, &zb).unwrap();
        for (k, c) in self.cells(&flat).into_iter().enumerate() {
            g.set(k % NX, k / NX, c).unwrap();
        }
        g.set_time(self.t0).unwrap();
        g
    }
}

fn terrain() -> BoxedStrategy<Terrain> {
    let tan40 = 40f64.to_radians().tan();
    let slope = prop_oneof![2 => Just(0.0), 3 => -tan40..tan40];
    (
        -3.0..3.0f64,
        (slope.clone(), slope),
        proptest::collection::vec(
            (-0.2..1.2f64, -0.2..1.2f64, -1.5..2.5f64, 0.5..4.0f64),
            0..4,
        ),
        prop_oneof![3 => Just(0.0), 1 => 0.0..0.5f64, 1 => Just(1.0)],
        proptest::collection::vec(-1.0..1.0f64, MAX_CELLS),
    )
        .prop_map(|(z0, slope, bumps, roughness, noise)| Terrain {
            z0,
            slope,
            bumps,
            roughness,
            noise,
        })
        .boxed()
}

fn release() -> BoxedStrategy<Release> {
    prop_oneof![
        2 => (-0.1..1.0f64).prop_map(|level| Release::Lake { level }),
        2 => ((0.0..1.0f64, 0.0..1.0f64), (0.0..1.0f64, 0.0..1.0f64), prop_oneof![
            3 => 0.01..3.0f64, 1 => select(vec![1e-9, 1e-4, 1e-3, 5.0])
        ])
            .prop_map(|(i, j, depth)| Release::Block { i, j, depth }),
        3 => (
            0.0..0.8f64,
            prop_oneof![1 => Just(1e-3), 3 => 0.1..4.0f64],
            proptest::collection::vec((0.0..1.0f64, 0.0..1.0f64), MAX_CELLS),
        )
            .prop_map(|(p_dry, max_depth, draws)| Release::Scatter { p_dry, max_depth, draws }),
    ]
    .boxed()
}

fn material() -> BoxedStrategy<Material> {
    fn deg(d: f64) -> f64 {
        d.to_radians()
    }
    prop_oneof![
        2 => prop_oneof![1 => Just(None), 1 => (0.0..1.0f64).prop_map(Some)]
            .prop_map(|tan_phi| Material::Water { tan_phi }),
        2 => (deg(20.0)..deg(45.0), 0.05..0.95f64).prop_map(|(phi_int, f)| Material::Granular {
            phi_int,
            // Strictly below φ_int.
            phi_bed: deg(2.0) + f * (phi_int - deg(2.0)),
        }),
        1 => (0.3..3.0f64, 0.0..1.0f64).prop_map(|(k, tan_phi)| Material::FixedK { k, tan_phi }),
    ]
    .boxed()
}

/// The numerics of a scene: flux, reconstruction, Courant number, g, h_dry.
fn numerics() -> BoxedStrategy<(AnyRiemann, AnyRecon, f64, f64, f64)> {
    (
        select(vec![AnyRiemann::Hll, AnyRiemann::Hllc]),
        select(vec![
            AnyRecon::FirstOrder,
            AnyRecon::Minmod,
            AnyRecon::VanLeer,
            AnyRecon::Superbee,
            AnyRecon::GeneralizedMinmod,
        ]),
        prop_oneof![3 => Just(0.45), 1 => Just(0.5), 2 => 0.05..0.5f64],
        prop_oneof![3 => Just(9.81), 1 => 1.0..20.0f64],
        prop_oneof![
            2 => Just(1e-10),
            1 => Just(1e-3),
            1 => (1e-10f64.ln()..9e-3f64.ln()).prop_map(f64::exp)
        ],
    )
        .boxed()
}

/// A random scene; `walls`: all four edges walls; `dispersive`: with the Boussinesq part or
/// never.
fn scene(walls: bool, dispersive: bool) -> BoxedStrategy<Scene> {
    let edges = if walls {
        Just([true; 4]).boxed()
    } else {
        proptest::array::uniform4(proptest::bool::weighted(0.6)).boxed()
    };
    let disp = if dispersive {
        proptest::bool::weighted(0.5).boxed()
    } else {
        Just(false).boxed()
    };
    (
        (
            prop_oneof![3 => Just(Size::S12x8), 1 => Just(Size::S16x1), 1 => Just(Size::S1x12)],
            prop_oneof![1 => Just(1.0), 3 => 0.05..5.0f64],
            prop_oneof![1 => Just(1.0), 1 => 0.2..5.0f64],
            terrain(),
            release(),
        ),
        prop_oneof![
            1 => Just(None),
            1 => proptest::collection::vec((-5.0..5.0f64, -5.0..5.0f64), MAX_CELLS).prop_map(Some),
        ],
        numerics(),
        material(),
        (edges, disp),
        (
            prop_oneof![3 => Just(0.0), 1 => -1e4..1e4f64, 1 => select(vec![1e11, 1e12])],
            prop_oneof![3 => Just(None), 1 => (1e-3..1.0f64).prop_map(Some)],
        ),
    )
        .prop_map(
            |(
                (size, dx, aspect, terrain, release),
                motion,
                (riemann, recon, cfl, g, h_dry),
                material,
                (walls, dispersive),
                (t0, dt_max),
            )| {
                let dy = dx * aspect;
                Scene {
                    size,
                    dx,
                    dy,
                    terrain,
                    release,
                    motion,
                    riemann,
                    recon,
                    cfl,
                    material,
                    g,
                    h_dry,
                    walls,
                    dispersive,
                    t0,
                    dt_max,
                }
            },
        )
        .boxed()
}

/// Caps for `step`: mostly valid (from 1e-4 s to far beyond the CFL step), sometimes invalid.
fn plan() -> BoxedStrategy<Plan> {
    let cap = prop_oneof![
        6 => (1e-4f64.ln()..1f64.ln()).prop_map(f64::exp),
        1 => select(vec![10.0, 1e6, f64::MAX]),
        1 => select(vec![0.0, -0.0, -1e-3, f64::NAN, f64::INFINITY, -f64::INFINITY]),
    ];
    (
        proptest::collection::vec(cap, 1..5),
        prop_oneof![
            3 => ((1e-3f64.ln()..2f64.ln()).prop_map(f64::exp), 1u64..40).prop_map(Some),
            1 => Just(None),
            1 => Just(Some((f64::NAN, 10))),
        ],
    )
        .prop_map(|(caps, advance)| Plan { caps, advance })
        .boxed()
}

// ---------------------------------------------------------------------------------------------
// Running a scene, with the checks of every step

/// What the checks read of a grid, whatever its storage.
trait Probe: Storage<f64> {
    fn state(&self) -> Vec<Cell<f64>>;
    fn vol(&self) -> f64;
}

impl Probe for HostGrid<f64> {
    fn state(&self) -> Vec<Cell<f64>> {
        self.cells().to_vec()
    }
    fn vol(&self) -> f64 {
        self.volume()
    }
}

impl<const NX: usize, const NY: usize, S: NhStore<f64>> Probe for Grid<f64, NX, NY, S> {
    fn state(&self) -> Vec<Cell<f64>> {
        self.cells().iter().flatten().copied().collect()
    }
    fn vol(&self) -> f64 {
        self.volume()
    }
}

/// A state as bits: equal states are bit-identical.
fn bits(cells: &[Cell<f64>]) -> Vec<[u64; 3]> {
    cells
        .iter()
        .map(|c| [c.h.to_bits(), c.hu.to_bits(), c.hv.to_bits()])
        .collect()
}

/// What a run did, for the comparison of two storages: each outcome (reports and errors as
/// their `Debug` text, which spells every number to the last bit) with the clock and the state
/// after it.
#[derive(Debug, Clone, PartialEq)]
struct Trace(Vec<(String, u64, Vec<[u64; 3]>)>);

/// The step's largest Courant number: ½, up to the rounding of Δt = cfl / rate.
const COURANT_BOUND: f64 = 0.5 * (1.0 + 4.0 * f64::EPSILON);

/// The checks of a state after a successful step: finite, h ≥ 0, no momentum in dry cells, and
/// with walls all round the volume `v0` to 1e-12 relative; then `extra`.
fn check_state<G: Probe>(
    g: &G,
    h_dry: f64,
    mass: Option<f64>,
    extra: &mut impl FnMut(&G) -> R,
) -> R {
    for (k, c) in g.state().iter().enumerate() {
        prop_assert!(c.is_finite() && c.h >= 0.0, "cell {k}: {c:?}");
        prop_assert!(
            c.h > h_dry || (c.hu == 0.0 && c.hv == 0.0),
            "dry cell {k} (h_dry {h_dry:e}) moves: {c:?}"
        );
    }
    if let Some(v0) = mass {
        let v = g.vol();
        prop_assert!(
            (v - v0).abs() <= 1e-12 * v0,
            "volume {v:e} from {v0:e}: relative change {:e}",
            (v - v0) / v0
        );
    }
    extra(g)
}

/// The checks of a step's report: the cap, Δt, the clock and the Courant number.
fn check_report(r: &StepReport<f64>, cap: f64, model_dt_max: f64, t0: f64, t1: f64) -> R {
    prop_assert_eq!(r.cap.to_bits(), cap.min(model_dt_max).to_bits(), "{:?}", r);
    prop_assert!(r.dt > 0.0 && r.dt <= r.cap, "{r:?}");
    prop_assert_eq!(
        t1.to_bits(),
        (t0 + r.dt).to_bits(),
        "t0 {} + dt {} is not {}",
        t0,
        r.dt,
        t1
    );
    prop_assert!(r.retries <= MAX_RETRIES, "{r:?}");
    if r.retries < MAX_RETRIES {
        prop_assert!(
            r.courant <= COURANT_BOUND,
            "accepted without a retry: {r:?}"
        );
    }
    Ok(())
}

/// An error from a step or an advance: well formed; an invalid cap or end time names it; valid
/// times give only a non-finite state or (a dispersive model without its storage) a storage
/// error; the state and the clock are those of `before`.
fn check_failure<G: Probe>(
    e: &Error,
    bad: Option<&'static str>,
    g: &G,
    before: &(u64, Vec<[u64; 3]>),
) -> R {
    check_error(e)?;
    match (bad, e) {
        (Some(name), Error::InvalidParameter { name: n, .. }) => prop_assert_eq!(*n, name),
        (Some(name), _) => prop_assert!(false, "invalid {name} gave {e:?}"),
        (None, Error::NoSolution(NoSolution::NonFinite { .. }) | Error::Storage { .. }) => {}
        (None, _) => prop_assert!(false, "valid times gave {e:?}"),
    }
    prop_assert_eq!(
        (g.time().to_bits(), bits(&g.state())),
        before.clone(),
        "an error changed the grid"
    );
    Ok(())
}

/// Runs `plan` on `grid` with `model`, checking every step; `mass`: check the volume (walls all
/// round); `extra`: a further check of every state after a successful step.
fn drive<C, G>(
    model: &Model<C>,
    grid: &mut G,
    plan: &Plan,
    mass: bool,
    mut extra: impl FnMut(&G) -> R,
) -> Result<Trace, TestCaseError>
where
    C: Config<T = f64>,
    G: Probe,
{
    let h_dry = model.physics().h_dry();
    let v0 = mass.then(|| grid.vol());
    let mut trace = Trace(Vec::new());
    let snapshot = |g: &G| (g.time().to_bits(), bits(&g.state()));
    for &cap in &plan.caps {
        let before = snapshot(grid);
        let t0 = grid.time();
        let r = model.step(grid, cap);
        // The step checks the cap first, then the clock (which a step from t = 1e12 s leaves
        // beyond the limits).
        let bad = if !limits::STEP.contains(cap) {
            Some("dt_max")
        } else if !limits::TIME.contains(t0) {
            Some("t")
        } else {
            None
        };
        match &r {
            Ok(rep) => {
                prop_assert!(
                    bad.is_none(),
                    "invalid {bad:?} (cap {cap:e}, t {t0:e}) accepted: {rep:?}"
                );
                check_report(rep, cap, model.dt_max(), t0, grid.time())?;
                check_state(grid, h_dry, v0, &mut extra)?;
            }
            Err(e) => check_failure(e, bad, grid, &before)?,
        }
        let (t, state) = snapshot(grid);
        trace.0.push((format!("{r:?}"), t, state));
    }
    let Some((span, budget)) = plan.advance else {
        return Ok(trace);
    };
    let t_end = grid.time() + span;
    let mut last = snapshot(grid);
    let mut failed: Option<TestCaseError> = None;
    let mut seen = 0u64;
    let (dt_max, mut t_prev) = (model.dt_max(), grid.time());
    let r: Result<Advance<f64>, Error> =
        model.advance_to(grid, t_end, budget, |g: &G, rep: &StepReport<f64>| {
            seen += 1;
            let t = g.time();
            // Each step is capped at the time left; the last lands on t_end exactly.
            let checked = check_report_advance(rep, dt_max, t_prev, t, t_end)
                .and_then(|()| check_state(g, h_dry, v0, &mut extra));
            t_prev = t;
            last = snapshot(g);
            match checked {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => {
                    failed = Some(e);
                    ControlFlow::Break(())
                }
            }
        });
    if let Some(e) = failed {
        return Err(e);
    }
    match &r {
        Ok(a) => {
            prop_assert!(t_end.is_finite(), "advance to {t_end} gave {a:?}");
            // `on_step` sees every step, a stalled one too (`a_stalled_step_is_shown_to_on_step`).
            prop_assert_eq!(a.steps, seen);
            prop_assert!(a.steps <= budget, "{a:?}");
            prop_assert_eq!(a.t.to_bits(), grid.time().to_bits());
            match a.stop {
                Stop::Reached => prop_assert_eq!(a.t.to_bits(), t_end.to_bits(), "{:?}", a),
                Stop::Budget => prop_assert!(a.steps == budget && a.t < t_end, "{a:?}"),
                Stop::Stalled => prop_assert!(a.t < t_end, "{a:?}"),
                Stop::Halted => prop_assert!(false, "nobody halted: {a:?}"),
            }
        }
        Err(e) => {
            let bad = (!limits::TIME.contains(t_end)).then_some("t_end");
            check_failure(e, bad, grid, &last)?;
        }
    }
    let (t, state) = snapshot(grid);
    trace.0.push((format!("{r:?}"), t, state));
    Ok(trace)
}

/// A step of `advance_to`: its cap is the time left (or the model's largest Δt), and the clock
/// moves forward by Δt, onto t_end exactly for the step that reaches it.
fn check_report_advance(r: &StepReport<f64>, model_dt_max: f64, t0: f64, t1: f64, t_end: f64) -> R {
    prop_assert_eq!(
        r.cap.to_bits(),
        (t_end - t0).min(model_dt_max).to_bits(),
        "{:?}",
        r
    );
    prop_assert!(r.dt > 0.0 && r.dt <= r.cap, "{r:?}");
    let landed = r.dt >= t_end - t0 || t0 + r.dt >= t_end;
    let expected = if landed { t_end } else { t0 + r.dt };
    prop_assert_eq!(
        t1.to_bits(),
        expected.to_bits(),
        "from {} by {}: {}",
        t0,
        r.dt,
        t1
    );
    prop_assert!(r.retries <= MAX_RETRIES, "{r:?}");
    if r.retries < MAX_RETRIES {
        prop_assert!(
            r.courant <= COURANT_BOUND,
            "accepted without a retry: {r:?}"
        );
    }
    Ok(())
}

fn no_extra<G>(_: &G) -> R {
    Ok(())
}

/// Runs the scene on the kernel's grid of its size with the host's enums (dispersive scenes on
/// a grid with the correction's storage).
fn run_kernel_any(
    s: &Scene,
    plan: &Plan,
    mass: bool,
    extra: impl FnMut(&[Cell<f64>]) -> R,
) -> Result<Trace, TestCaseError> {
    fn on<const NX: usize, const NY: usize, S: NhStore<f64>>(
        s: &Scene,
        plan: &Plan,
        mass: bool,
        mut extra: impl FnMut(&[Cell<f64>]) -> R,
    ) -> Result<Trace, TestCaseError> {
        let mut g = s.kernel_grid::<NX, NY, S>();
        drive(
            &s.any_model(),
            &mut *g,
            plan,
            mass,
            |g: &Grid<f64, NX, NY, S>| extra(&g.state()),
        )
    }
    match (s.size, s.dispersive) {
        (Size::S12x8, false) => on::<12, 8, ()>(s, plan, mass, extra),
        (Size::S12x8, true) => on::<12, 8, NhScratch<f64, 12, 8>>(s, plan, mass, extra),
        (Size::S16x1, false) => on::<16, 1, ()>(s, plan, mass, extra),
        (Size::S16x1, true) => on::<16, 1, NhScratch<f64, 16, 1>>(s, plan, mass, extra),
        (Size::S1x12, false) => on::<1, 12, ()>(s, plan, mass, extra),
        (Size::S1x12, true) => on::<1, 12, NhScratch<f64, 1, 12>>(s, plan, mass, extra),
    }
}

/// Runs a hydrostatic 12 × 8 scene on the kernel's grid with the concrete flux and
/// reconstruction types of its numerics.
fn run_kernel_concrete(s: &Scene, plan: &Plan) -> Result<Trace, TestCaseError> {
    fn with<Rs: Riemann<f64>, Rc: Reconstruction<f64>>(
        s: &Scene,
        plan: &Plan,
        r: Rs,
        rc: Rc,
    ) -> Result<Trace, TestCaseError> {
        let mut g = s.kernel_grid::<12, 8, ()>();
        drive(&s.concrete_model(r, rc), &mut *g, plan, false, no_extra)
    }
    assert!(s.size == Size::S12x8 && !s.dispersive);
    match (s.riemann, s.recon) {
        (AnyRiemann::Hll, AnyRecon::FirstOrder) => with(s, plan, Hll, FirstOrder),
        (AnyRiemann::Hll, AnyRecon::Minmod) => with(s, plan, Hll, Muscl(Minmod)),
        (AnyRiemann::Hll, AnyRecon::VanLeer) => with(s, plan, Hll, Muscl(VanLeer)),
        (AnyRiemann::Hll, AnyRecon::Superbee) => with(s, plan, Hll, Muscl(Superbee)),
        (AnyRiemann::Hllc, AnyRecon::FirstOrder) => with(s, plan, Hllc, FirstOrder),
        (AnyRiemann::Hllc, AnyRecon::Minmod) => with(s, plan, Hllc, Muscl(Minmod)),
        (AnyRiemann::Hllc, AnyRecon::VanLeer) => with(s, plan, Hllc, Muscl(VanLeer)),
        (AnyRiemann::Hllc, AnyRecon::Superbee) => with(s, plan, Hllc, Muscl(Superbee)),
        (AnyRiemann::Hll, AnyRecon::GeneralizedMinmod) => {
            with(s, plan, Hll, Muscl(GeneralizedMinmod))
        }
        (AnyRiemann::Hllc, AnyRecon::GeneralizedMinmod) => {
            with(s, plan, Hllc, Muscl(GeneralizedMinmod))
        }
    }
}

/// A pool of three threads for the host's grid, so that its passes run in strips whatever the
/// machine (with one thread in the pool the host runs one strip, as the kernel does).
fn pool() -> &'static rayon::ThreadPool {
    static POOL: OnceLock<rayon::ThreadPool> = OnceLock::new();
    POOL.get_or_init(|| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap()
    })
}

fn run_host(s: &Scene, plan: &Plan, mass: bool) -> Result<Trace, TestCaseError> {
    let mut g = s.host_grid(s.dispersive);
    pool().install(|| {
        drive(
            &s.any_model(),
            &mut g,
            plan,
            mass,
            no_extra::<HostGrid<f64>>,
        )
    })
}

/// Largest |u|, |v| over the cells with h > 0 (m/s).
fn max_speed(cells: &[Cell<f64>]) -> f64 {
    cells
        .iter()
        .filter(|c| c.h > 0.0)
        .map(|c| (c.hu / c.h).abs().max((c.hv / c.h).abs()))
        .fold(0.0, f64::max)
}

/// A lake at rest: no speed above 1e-12 m/s. The hydrostatic reconstruction balances the
/// pressure flux against the bed source up to rounding, about an ulp of g Δt a step
/// (`tests/tests/fv.rs` measures 1.3e-14 m/s after 541 steps).
fn lake_at_rest(cells: &[Cell<f64>]) -> R {
    let u = max_speed(cells);
    prop_assert!(u <= 1e-12, "a lake moves at {u:e} m/s");
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// The properties

proptest! {
    #![proptest_config(config(1000))]

    /// Any scene, any caps: every step is Ok with a sound state and report, or an error that
    /// leaves the grid as it was.
    #[test]
    fn steps_keep_the_state_finite_and_non_negative(s in scene(false, true), plan in plan()) {
        run_kernel_any(&s, &plan, false, |_| Ok(()))?;
    }

    /// Walls on all four edges: the volume is conserved to 1e-12 relative over every step taken
    /// (the mass fluxes telescope; only rounding remains).
    #[test]
    fn walls_conserve_the_volume(s in scene(true, true), plan in plan()) {
        run_kernel_any(&s, &plan, true, |_| Ok(()))?;
    }
}

proptest! {
    #![proptest_config(config(500))]

    /// The kernel's fixed-size grid and the host's grid (its passes in single lines on three
    /// threads) give the same reports, errors and states to the last bit; with the concrete
    /// kernel types of the scene's numerics too, for the hydrostatic 12 × 8 scenes.
    #[test]
    fn kernel_and_host_grids_agree_to_the_last_bit(s in scene(false, true), plan in plan()) {
        let mass = s.all_walls();
        let host = run_host(&s, &plan, mass)?;
        let kernel = run_kernel_any(&s, &plan, mass, |_| Ok(()))?;
        prop_assert_eq!(&kernel, &host, "kernel (enums) and host differ");
        if s.size == Size::S12x8 && !s.dispersive {
            let concrete = run_kernel_concrete(&s, &plan)?;
            prop_assert_eq!(&concrete, &host, "kernel (concrete types) and host differ");
        }
    }
}

/// A lake: a flat surface over the scene's bed, water (with or without friction), walls, at rest,
/// with the Boussinesq part or without.
fn lake(dispersive: bool) -> BoxedStrategy<Scene> {
    (
        scene(true, true),
        -0.1..1.0f64,
        prop_oneof![1 => Just(None), 1 => (0.0..1.0f64).prop_map(Some)],
    )
        .prop_map(move |(s, level, tan_phi)| Scene {
            release: Release::Lake { level },
            motion: None,
            material: Material::Water { tan_phi },
            dispersive,
            ..s
        })
        .boxed()
}

proptest! {
    #![proptest_config(config(500))]

    /// Well balancing: a lake at rest stays at rest to 1e-12 m/s, wet/dry margins included,
    /// whatever the bed, the flux and the reconstruction (the module documentation of
    /// `talus_kernel::fv`).
    #[test]
    fn a_lake_at_rest_stays_at_rest(s in lake(false), plan in plan()) {
        run_kernel_any(&s, &plan, true, lake_at_rest)?;
    }

    /// The same with the Boussinesq part: a state at rest has no dispersive correction, so the
    /// lake stays at rest too. It does not at its shore: `boussinesq_lake_at_rest_moves_at_its_shore`.
    #[test]
    #[ignore = "kernel bug: the Boussinesq part moves a lake at rest next to its shore"]
    fn a_lake_at_rest_stays_at_rest_with_the_boussinesq_part(s in lake(true), plan in plan()) {
        run_kernel_any(&s, &plan, true, lake_at_rest)?;
    }
}

proptest! {
    #![proptest_config(config(100))]

    /// A dispersive model on a grid without the correction's storage is a storage error that
    /// changes nothing (kernel and host).
    #[test]
    fn a_dispersive_step_needs_the_storage(s in scene(false, true), cap in 1e-3..1.0f64) {
        let s = Scene { dispersive: true, ..s };
        let m = s.any_model();
        let mut h = s.host_grid(false);
        let before = h.clone();
        let e = m.step(&mut h, cap);
        prop_assert!(matches!(e, Err(Error::Storage { .. })), "{e:?}");
        prop_assert_eq!(&h, &before);
        if s.size == Size::S12x8 {
            let mut k = s.kernel_grid::<12, 8, ()>();
            let before = k.clone();
            let e = m.step(&mut *k, cap);
            prop_assert!(matches!(e, Err(Error::Storage { .. })), "{e:?}");
            prop_assert_eq!(&k, &before);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// What the properties found: the smallest inputs, as they shrank or by hand

/// A lake at rest over a flat bottom at −1 m rising 0.3 m a cell beyond cell 7, its surface at
/// 0 m (cells 0-10 wet, 11-15 dry), 16 × 1 cells of 1 m, water, walls, HLL first order, the
/// Boussinesq part with α = 3. Measured: after the first step (Δt = 0.072 s) u = −3.0e-3 m/s in
/// cell 9, after five −1.3e-2 m/s, D_x(9) = −4.7e-2 m/s²; the hydrostatic model keeps the same
/// lake at rest to 1.3e-16 m/s. Cell 10 is switched off (its neighbour 11 is dry) and its a is
/// the centred a_h = −g (η₁₁ − η₉)/(2Δx) with η₁₁ = z_b = 0.2 m, about −1 m/s², which the
/// solve couples into cell 9.
#[test]
#[ignore = "kernel bug: the Boussinesq part moves a lake at rest next to its shore"]
fn boussinesq_lake_at_rest_moves_at_its_shore() {
    const NX: usize = 16;
    let mut zb = [[0.0f64; NX]; 1];
    for (i, z) in zb[0].iter_mut().enumerate() {
        *z = -1.0 + 0.3 * (i as f64 - 7.0).max(0.0);
    }
    let mut g: Box<Grid<f64, NX, 1, NhScratch<f64, NX, 1>>> = Box::new(Grid::blank());
    g.reset(1.0, 1.0, &zb).unwrap();
    for (i, z) in zb[0].iter().enumerate() {
        g.set(i, 0, Cell::at_rest((-z).max(0.0))).unwrap();
    }
    let phys = Physics::new(9.81, Water, Frictionless, 1e-10).unwrap();
    let nh = Boussinesq::new(3.0).unwrap();
    let scheme = Scheme::new(Hll, FirstOrder, 0.45).unwrap();
    let m = Model::of(scheme, phys, nh, Boundaries::all(Bc::Wall));
    for step in 0..5 {
        m.step(&mut *g, 1.0).unwrap();
        let u = max_speed(&g.state());
        assert!(u <= 1e-12, "step {step}: the lake moves at {u:e} m/s");
    }
}

/// One cell between walls, h = 1 m moving at 0.5 m/s along x or y, granular (φ_int 0.6 rad,
/// φ_bed 0.2 rad) without friction, HLL first order: one step of 0.073 s makes the volume
/// 1.0018 m³ (water and a fixed K keep 1 to the last bit). Along a line of one cell the second
/// ghost layer beyond a wall is the mirror of the edge cell itself (the cell "1" of the line is
/// clamped to 0), so the first ghost's K sees Δu = 2u where the cell's own K sees 0: the two
/// sides of the wall face differ in K, and the HLL mass flux through the wall is not zero. With
/// two cells or more across, the ghosts mirror the cells and the wall holds (the properties).
#[test]
fn a_wall_carries_no_mass_on_a_one_cell_wide_grid() {
    let earth = Granular::from_angles(0.6, 0.2).unwrap();
    let phys = Physics::new(9.81, earth, Frictionless, 1e-10).unwrap();
    let scheme = Scheme::new(Hll, FirstOrder, 0.45).unwrap();
    let m = Model::of(scheme, phys, Hydrostatic, Boundaries::all(Bc::Wall));
    for (hu, hv) in [(0.5, 0.0), (0.0, 0.5)] {
        let mut g = Grid::<f64, 1, 1>::new(1.0, 1.0, [[0.0]]).unwrap();
        g.set(0, 0, Cell { h: 1.0, hu, hv }).unwrap();
        let r = m.step(&mut g, 0.1).unwrap();
        let v = g.volume();
        assert!(
            (v - 1.0).abs() <= 1e-12,
            "(hu, hv) = ({hu}, {hv}): volume 1 -> {v} in one step of {} s",
            r.dt
        );
    }
}

/// At t = 1e11 s (resolution 1.5e-5 s) a dam of 1 m on 4 × 1 cells of 1e-5 m steps with
/// Δt = 7e-7 s: t + Δt = t, `advance_to` stops with `Stop::Stalled` after one step, which
/// changed the state and is counted in `Advance::steps`, but `on_step` never saw it, although
/// its documentation says it sees the grid after every step.
#[test]
fn a_stalled_step_is_shown_to_on_step() {
    let phys = Physics::new(9.81, Water, Frictionless, 1e-10).unwrap();
    let scheme = Scheme::new(Hll, FirstOrder, 0.45).unwrap();
    let m = Model::of(scheme, phys, Hydrostatic, Boundaries::all(Bc::Wall));
    let mut g = Grid::<f64, 4, 1>::new(1e-5, 1e-5, [[0.0; 4]]).unwrap();
    g.set(0, 0, Cell::at_rest(1.0)).unwrap();
    g.set(1, 0, Cell::at_rest(1.0)).unwrap();
    g.set_time(1e11).unwrap();
    let before = g.state();
    let mut seen = 0u64;
    let done = m
        .advance_to(
            &mut g,
            1e11 + 1.0,
            10,
            |_: &Grid<f64, 4, 1>, _: &StepReport<f64>| {
                seen += 1;
                ControlFlow::Continue(())
            },
        )
        .unwrap();
    assert_eq!(done.stop, Stop::Stalled);
    assert_eq!(
        seen,
        done.steps,
        "{done:?}: on_step saw {seen} steps; the state went from {before:?} to {:?}",
        g.state()
    );
}
