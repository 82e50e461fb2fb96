//! The step's active region (`talus_kernel::fv::step`) on random wet patches: the step with it
//! is the step of every cell (`Model::with_active_region(false)`) to the bit.
//!
//! A scene is a host grid of 1-40 × 1-30 cells over a random bed (a tilted plane, a bump, cell
//! roughness), with up to three wet rectangles of random depth (from below the dry threshold
//! to 2 m) at rest or moving, perhaps a block of solid cells, each edge a wall, open or a
//! constant inflow, water, Coulomb, granular or Voellmy material, perhaps entraining, any flux,
//! reconstruction and Courant number. Both grids are stepped a few times on a pool of three
//! threads cut into single rows (so the strips of the active region are cut as finely as they
//! can be); after every step the reports, the states, the erodible depths and the clocks must
//! be equal bit for bit, and every cell that changed must lie in the active region.

use crate::config;
use proptest::prelude::*;
use std::sync::OnceLock;
use talus_host::fv::any::{
    AnyBasal, AnyConfig, AnyDispersion, AnyEarth, AnyFriction, AnyRecon, AnyRiemann,
};
use talus_host::fv::{HostGrid, Rayon};
use talus_kernel::fv::{
    Bc, Boundaries, Cell, Coulomb, Entraining, Granular, Hydrograph, Model, Physics, Scheme,
    StepReport, Voellmy,
};

type R = Result<(), TestCaseError>;

#[derive(Debug, Clone)]
struct Patch {
    at: (usize, usize),
    size: (usize, usize),
    h: f64,
    u: (f64, f64),
}

#[derive(Debug, Clone)]
struct Scene {
    nx: usize,
    ny: usize,
    slope: (f64, f64),
    bump: f64,
    rough: Vec<f64>,
    patches: Vec<Patch>,
    solid: Option<((usize, usize), (usize, usize))>,
    edges: [u8; 4],
    material: u8,
    entrain: bool,
    riemann: AnyRiemann,
    recon: AnyRecon,
    cfl: f64,
    steps: usize,
}

impl Scene {
    fn physics(&self) -> Physics<f64, AnyEarth<f64>, AnyBasal<f64>> {
        let (earth, law) = match self.material {
            0 => (AnyEarth::Water, AnyFriction::None),
            1 => (
                AnyEarth::Water,
                AnyFriction::Coulomb(Coulomb::new(0.3).unwrap()),
            ),
            2 => (
                AnyEarth::Granular(
                    Granular::from_angles(34f64.to_radians(), 22f64.to_radians()).unwrap(),
                ),
                AnyFriction::Coulomb(Coulomb::new(22f64.to_radians().tan()).unwrap()),
            ),
            _ => (
                AnyEarth::Water,
                AnyFriction::Voellmy(Voellmy::new(0.2, 500.0).unwrap()),
            ),
        };
        let basal = if self.entrain {
            Entraining::new(law, 0.05).unwrap()
        } else {
            Entraining::off(law)
        };
        Physics::new(9.81, earth, basal, 1e-6).unwrap()
    }

    fn model(&self) -> Model<AnyConfig<f64>> {
        let bc = |e: u8| match e {
            0 => Bc::Wall,
            1 => Bc::Open,
            _ => Bc::Inflow(Hydrograph::constant(0.2, 0.3).unwrap()),
        };
        let bcs = Boundaries {
            west: bc(self.edges[0]),
            east: bc(self.edges[1]),
            south: bc(self.edges[2]),
            north: bc(self.edges[3]),
        };
        let scheme = Scheme::new(self.riemann, self.recon, self.cfl).unwrap();
        Model::new(scheme, self.physics(), AnyDispersion::Hydrostatic, bcs)
    }

    fn grid(&self) -> HostGrid<f64> {
        let (nx, ny) = (self.nx, self.ny);
        let d = 0.5;
        let zb = (0..nx * ny)
            .map(|k| {
                let (x, y) = ((k % nx) as f64 * d, (k / nx) as f64 * d);
                let r2 = (x - 0.5 * d * nx as f64).powi(2) + (y - 0.5 * d * ny as f64).powi(2);
                self.slope.0 * x + self.slope.1 * y + self.bump * (-r2 / 4.0).exp() + self.rough[k]
            })
            .collect();
        let mut g = HostGrid::new(nx, ny, d, d, zb)
            .unwrap()
            .with_exec(Rayon::with_grain(1));
        let solid = |i: usize, j: usize| {
            self.solid.is_some_and(|((i0, j0), (w, h))| {
                (i0..i0 + w).contains(&i) && (j0..j0 + h).contains(&j)
            })
        };
        for j in 0..ny {
            for i in 0..nx {
                if solid(i, j) {
                    g.set_solid(i, j, true).unwrap();
                }
            }
        }
        for p in &self.patches {
            for j in p.at.1..(p.at.1 + p.size.1).min(ny) {
                for i in p.at.0..(p.at.0 + p.size.0).min(nx) {
                    if !solid(i, j) {
                        let (h, (u, v)) = (p.h, p.u);
                        g.set(
                            i,
                            j,
                            Cell {
                                h,
                                hu: h * u,
                                hv: h * v,
                            },
                        )
                        .unwrap();
                    }
                }
            }
        }
        if self.entrain {
            g.set_erodible(vec![0.1; nx * ny]).unwrap();
        }
        g
    }
}

fn scene() -> impl Strategy<Value = Scene> {
    (1usize..=40, 1usize..=30).prop_flat_map(|(nx, ny)| {
        let patch = (
            (0..nx, 0..ny),
            (1usize..=6, 1usize..=6),
            prop_oneof![Just(1e-9), 1e-4..2.0f64],
            prop_oneof![Just((0.0, 0.0)), (-3.0..3.0f64, -3.0..3.0f64)],
        )
            .prop_map(|(at, size, h, u)| Patch { at, size, h, u });
        let solid = proptest::option::of(((0..nx, 0..ny), (1usize..=4, 1usize..=4)));
        (
            (
                Just((nx, ny)),
                (-0.6..0.6f64, -0.6..0.6f64),
                0.0..1.0f64,
                proptest::collection::vec(-0.02..0.02f64, nx * ny),
                proptest::collection::vec(patch, 0..=3),
                solid,
            ),
            (
                [0u8..3, 0u8..3, 0u8..3, 0u8..3],
                0u8..4,
                any::<bool>(),
                prop_oneof![Just(AnyRiemann::Hll), Just(AnyRiemann::Hllc)],
                prop_oneof![
                    Just(AnyRecon::FirstOrder),
                    Just(AnyRecon::Minmod),
                    Just(AnyRecon::VanLeer),
                    Just(AnyRecon::Superbee),
                    Just(AnyRecon::GeneralizedMinmod)
                ],
                0.1..0.5f64,
                1usize..=8,
            ),
        )
            .prop_map(
                |(
                    ((nx, ny), slope, bump, rough, patches, solid),
                    (edges, material, entrain, riemann, recon, cfl, steps),
                )| Scene {
                    nx,
                    ny,
                    slope,
                    bump,
                    rough,
                    patches,
                    solid,
                    edges,
                    material,
                    entrain,
                    riemann,
                    recon,
                    cfl,
                    steps,
                },
            )
    })
}

fn pool() -> &'static rayon::ThreadPool {
    static POOL: OnceLock<rayon::ThreadPool> = OnceLock::new();
    POOL.get_or_init(|| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap()
    })
}

fn bits(c: &[Cell<f64>]) -> Vec<[u64; 3]> {
    c.iter()
        .map(|c| [c.h.to_bits(), c.hu.to_bits(), c.hv.to_bits()])
        .collect()
}

fn report(r: &StepReport<f64>) -> [u64; 6] {
    [
        r.dt.to_bits(),
        r.cap.to_bits(),
        r.courant.to_bits(),
        u64::from(r.clamped),
        r.outflow.to_bits(),
        u64::from(r.retries),
    ]
}

fn lockstep(s: &Scene) -> R {
    let active_model = s.model();
    let full_model = s.model().with_active_region(false);
    let mut active = s.grid();
    let mut full = active.clone();
    let nx = s.nx;
    for step in 0..s.steps {
        let before = bits(full.cells());
        let (ra, rf) = pool().install(|| {
            (
                active_model.step(&mut active, 1.0),
                full_model.step(&mut full, 1.0),
            )
        });
        match (&ra, &rf) {
            (Ok(a), Ok(f)) => prop_assert_eq!(report(a), report(f), "step {}", step),
            (Err(a), Err(f)) => {
                prop_assert_eq!(a, f);
                break;
            }
            _ => prop_assert!(false, "step {step}: active {ra:?}, full {rf:?}"),
        }
        let after = bits(full.cells());
        prop_assert_eq!(bits(active.cells()), after.clone(), "step {}", step);
        let e = |g: &HostGrid<f64>| g.erodible().iter().map(|e| e.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(e(&active), e(&full));
        prop_assert_eq!(active.time().to_bits(), full.time().to_bits());
        let spans = active.active_spans();
        for (k, (b, a)) in before.iter().zip(&after).enumerate() {
            if b != a {
                let (i, j) = (k % nx, k / nx);
                let [lo, hi] = spans[j];
                prop_assert!(
                    lo <= i && i < hi,
                    "step {step}: ({i}, {j}) outside [{lo}, {hi})"
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(1000))]

    /// Random wet patches: the active step is the full step to the bit.
    #[test]
    fn the_active_region_steps_as_the_whole_grid(s in scene()) {
        lockstep(&s)?;
    }
}
