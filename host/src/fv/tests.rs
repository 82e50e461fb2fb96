//! The host's grid against the kernel's: the same scene stepped by the kernel's fixed-size grid
//! with concrete types (one strip) and by the host's grid with the run-time enums on rayon's
//! pool, its passes cut into strips down to single lines: bit for bit the same.

use super::any::{AnyConfig, AnyDispersion, AnyEarth, AnyFriction, AnyRecon, AnyRiemann};
use super::*;
use core::ops::ControlFlow;
use talus_kernel::fv::{
    Bc, Boundaries, Boussinesq, Config, Coulomb, Entraining, Granular, Grid, Hllc, Hydrostatic,
    Minmod, Model, Muscl, NhScratch, Physics, Scheme,
};

/// The host's models of the tests: HLLC, MUSCL-minmod, granular earth pressure, Coulomb.
fn host_model(
    earth: Granular<f64>,
    fric: Coulomb<f64>,
    h_dry: f64,
    disp: AnyDispersion<f64>,
    bcs: &Boundaries<f64>,
) -> Model<AnyConfig<f64>> {
    let scheme = Scheme::new(AnyRiemann::Hllc, AnyRecon::Minmod, 0.45).unwrap();
    let phys = Physics::new(
        9.81,
        AnyEarth::Granular(earth),
        Entraining::off(AnyFriction::Coulomb(fric)),
        h_dry,
    )
    .unwrap();
    Model::new(scheme, phys, disp, bcs.clone())
}

/// The kernel's grid over `zb` (cells 0.1 m) and two host grids over the same bed, one on
/// rayon's pool as the run has it and one cut into strips down to single rows; `prepare` makes
/// each of them the same scene (cells, walls).
fn kernel_and_hosts<const NX: usize, const NY: usize>(
    zb: [[f64; NX]; NY],
    prepare: impl Fn(&mut dyn FnMut(usize, usize, Option<Cell<f64>>)),
) -> (Grid<f64, NX, NY>, [HostGrid<f64>; 2]) {
    let mut k = Grid::<f64, NX, NY>::new(0.1, 0.1, zb).unwrap();
    let flat: Vec<f64> = zb.iter().flatten().copied().collect();
    let mut hosts = [
        HostGrid::new(NX, NY, 0.1, 0.1, flat.clone()).unwrap(),
        HostGrid::new(NX, NY, 0.1, 0.1, flat)
            .unwrap()
            .with_exec(Rayon::with_grain(1)),
    ];
    // `None`: a solid cell.
    prepare(&mut |i, j, c| match c {
        Some(c) => {
            k.set(i, j, c).unwrap();
            for h in &mut hosts {
                h.set(i, j, c).unwrap();
            }
        }
        None => {
            k.set_solid(i, j, true).unwrap();
            for h in &mut hosts {
                h.set_solid(i, j, true).unwrap();
            }
        }
    });
    (k, hosts)
}

/// `steps` steps of at most `dt` (s) of the kernel's grid by the kernel's model and of each host
/// grid by the host's: the same report after every step and the same cells at the end, which
/// it returns.
fn lockstep<C: Config<T = f64>, const NX: usize, const NY: usize>(
    (km, k): (&Model<C>, &mut Grid<f64, NX, NY>),
    (hm, hosts): (&Model<AnyConfig<f64>>, &mut [HostGrid<f64>]),
    steps: usize,
    dt: f64,
) -> Vec<Cell<f64>> {
    for _ in 0..steps {
        let a = km.step(k, dt).unwrap();
        for h in hosts.iter_mut() {
            assert_eq!(a, hm.step(h, dt).unwrap());
        }
    }
    let kc: Vec<Cell<f64>> = k.cells().iter().flatten().copied().collect();
    for h in hosts.iter() {
        assert_eq!(kc, h.cells());
        assert_eq!(k.volume(), h.volume());
        assert_eq!(k.time(), h.time());
    }
    kc
}

/// A bed elevation (m) by cell (i, j).
type Bed = fn(usize, usize) -> f64;

/// The granular slump of the tests on a tilted bed: the bed of 0.1 m cell (i, j), earth
/// pressure (φ = 35°, δ = 25°), Coulomb friction (tan 25°), walls west and south.
fn tilted_slump() -> (Bed, Granular<f64>, Coulomb<f64>, Boundaries<f64>) {
    let d = core::f64::consts::PI / 180.0;
    let bcs = Boundaries {
        west: Bc::Wall,
        east: Bc::Open,
        south: Bc::Wall,
        north: Bc::Open,
    };
    (
        |i, j| 0.3 - 0.05 * i as f64 + 0.01 * j as f64,
        Granular::from_angles(35.0 * d, 25.0 * d).unwrap(),
        Coulomb::new((25.0 * d).tan()).unwrap(),
        bcs,
    )
}

#[test]
fn host_and_kernel_agree_to_the_last_bit() {
    // The same granular slump on a tilted bed.
    const NX: usize = 12;
    const NY: usize = 8;
    let (bed, earth, fric, bcs) = tilted_slump();
    let mut zb = [[0.0; NX]; NY];
    for (j, row) in zb.iter_mut().enumerate() {
        for (i, z) in row.iter_mut().enumerate() {
            *z = bed(i, j);
        }
    }
    let (mut k, mut hosts) = kernel_and_hosts(zb, |set| {
        for j in 2..6 {
            for i in 1..5 {
                set(i, j, Some(Cell::at_rest(0.2)));
            }
        }
    });
    let ks = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let km = Model::of(
        ks,
        Physics::new(9.81, earth, fric, 1e-10).unwrap(),
        Hydrostatic,
        bcs.clone(),
    );
    let hm = host_model(earth, fric, 1e-10, AnyDispersion::Hydrostatic, &bcs);
    let kc = lockstep((&km, &mut k), (&hm, &mut hosts), 40, 0.02);
    assert!(kc.iter().any(|c| c.hu != 0.0), "nothing moved");
}

/// The host's grid makes its y faces with the column cache (each column's stencil rolled from
/// row to row, its roll made afresh at a strip's first row and beside a shorter span), the
/// kernel's one by one; with solid cells in the way (the faces beside them made by the wall's
/// rule), an active region that grows row by row, and strips down to single rows.
#[test]
fn the_column_cache_makes_the_kernels_y_faces_to_the_last_bit() {
    const NX: usize = 14;
    const NY: usize = 11;
    let mut zb = [[0.0; NX]; NY];
    for (j, row) in zb.iter_mut().enumerate() {
        for (i, z) in row.iter_mut().enumerate() {
            let (x, y) = (i as f64, j as f64);
            *z = 0.08 * y + 0.01 * (x * 0.9).sin() + 0.02 * (x * y * 0.3).cos();
        }
    }
    let d = core::f64::consts::PI / 180.0;
    let earth = Granular::from_angles(35.0 * d, 20.0 * d).unwrap();
    let fric = Coulomb::new((20.0 * d).tan()).unwrap();
    let bcs = Boundaries {
        west: Bc::Wall,
        east: Bc::Wall,
        south: Bc::Open,
        north: Bc::Wall,
    };
    // A wall across the slope with a gap, a pillar, and a mass above them.
    let (mut k, mut hosts) = kernel_and_hosts(zb, |set| {
        for (i, j) in [
            (3, 5),
            (4, 5),
            (5, 5),
            (8, 5),
            (9, 5),
            (10, 5),
            (6, 2),
            (11, 8),
        ] {
            set(i, j, None);
        }
        for j in 7..10 {
            for i in 3..9 {
                set(i, j, Some(Cell::at_rest(0.05 + 0.01 * (i + j) as f64)));
            }
        }
    });
    let ks = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let km = Model::of(
        ks,
        Physics::new(9.81, earth, fric, 1e-6).unwrap(),
        Hydrostatic,
        bcs.clone(),
    );
    let hm = host_model(earth, fric, 1e-6, AnyDispersion::Hydrostatic, &bcs);
    let kc = lockstep((&km, &mut k), (&hm, &mut hosts), 60, 0.01);
    // The mass reached the wall's row and flowed through the gap.
    assert!(
        kc[5 * NX + 6].h > 0.0 && kc[4 * NX + 6].h > 0.0,
        "no flow through the gap"
    );
}

#[test]
fn host_and_kernel_dispersive_steps_agree_to_the_last_bit() {
    // A granular mound slumping over a bump, the Boussinesq correction with 2 sweeps and
    // Coulomb friction pressing with g h + p_nh, stepped by the kernel (concrete types) and
    // the host (run-time enums, line solves in strips).
    const NX: usize = 20;
    const NY: usize = 14;
    let mut zb = [[0.0; NX]; NY];
    for (j, row) in zb.iter_mut().enumerate() {
        for (i, z) in row.iter_mut().enumerate() {
            let (x, y) = (i as f64 - 11.0, j as f64 - 6.0);
            *z = 0.3 - 0.01 * i as f64 + 0.05 * (-(x * x + y * y) / 10.0).exp();
        }
    }
    let d = core::f64::consts::PI / 180.0;
    let earth = Granular::from_angles(35.0 * d, 20.0 * d).unwrap();
    let fric = Coulomb::new((20.0 * d).tan()).unwrap();
    let bcs = Boundaries {
        west: Bc::Wall,
        east: Bc::Open,
        south: Bc::Wall,
        north: Bc::Open,
    };
    let dx = 0.05;
    let mut k: Box<Grid<f64, NX, NY, NhScratch<f64, NX, NY>>> = Box::new(Grid::blank());
    k.reset(dx, dx, &zb).unwrap();
    let flat: Vec<f64> = zb.iter().flatten().copied().collect();
    let host = |grain: usize| {
        HostGrid::new(NX, NY, dx, dx, flat.clone())
            .unwrap()
            .with_dispersion()
            .with_exec(Rayon::with_grain(grain))
    };
    let mut hosts = [host(2048), host(1)];
    for j in 0..NY {
        for i in 0..NX {
            let (x, y) = (i as f64 - 6.0, j as f64 - 7.0);
            let c = Cell {
                h: 0.05 + 0.1 * (-(x * x + y * y) / 12.0).exp(),
                hu: 0.01,
                hv: 0.0,
            };
            k.set(i, j, c).unwrap();
            for h in &mut hosts {
                h.set(i, j, c).unwrap();
            }
        }
    }
    let nh = Boussinesq::new(3.0).unwrap().with_sweeps(2).unwrap();
    let ks = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
    let km = Model::of(
        ks,
        Physics::new(9.81, earth, fric, 1e-8).unwrap(),
        nh,
        bcs.clone(),
    );
    let hm = host_model(earth, fric, 1e-8, AnyDispersion::Boussinesq(nh), &bcs);
    let mut pnh_max = 0.0_f64;
    for _ in 0..30 {
        let a = km.step(&mut *k, 0.01).unwrap();
        for h in &mut hosts {
            assert_eq!(a, hm.step(h, 0.01).unwrap());
            let (kn, hn) = (k.nh(), h.nh());
            assert_eq!(kn.residual(), hn.residual());
            for j in 0..NY {
                for i in 0..NX {
                    assert_eq!(kn.correction(NX, i, j), hn.correction(NX, i, j));
                    let p = kn.bed_pressure_nh(j * NX + i);
                    assert_eq!(p, hn.bed_pressure_nh(j * NX + i));
                    pnh_max = pnh_max.max(p.abs());
                }
            }
        }
    }
    let kc: Vec<Cell<f64>> = k.cells().iter().flatten().copied().collect();
    for h in &hosts {
        assert_eq!(kc, h.cells());
        assert_eq!(k.volume(), h.volume());
    }
    println!(
        "max |p_nh| {pnh_max:.3e} m²/s², residual {:.2e}",
        hosts[0].nh().residual()
    );
    assert!(pnh_max > 1e-4, "the correction did nothing");
    assert!(
        kc.iter().any(|c| (c.hu - 0.01).abs() > 1e-3),
        "nothing moved"
    );
}

#[test]
fn a_dispersive_model_needs_the_storage() {
    let bcs = Boundaries::all(Bc::Wall);
    let d = core::f64::consts::PI / 180.0;
    let earth = Granular::from_angles(35.0 * d, 20.0 * d).unwrap();
    let fric = Coulomb::new((20.0 * d).tan()).unwrap();
    let nh = Boussinesq::new(3.0).unwrap();
    let m = host_model(earth, fric, 1e-8, AnyDispersion::Boussinesq(nh), &bcs);
    let mut g = HostGrid::new(4, 3, 0.1, 0.1, vec![0.0; 12]).unwrap();
    g.set(1, 1, Cell::at_rest(0.1)).unwrap();
    let before = g.clone();
    let e = m.step(&mut g, 0.01).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Storage {
                needed: 12,
                provided: 0,
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(g, before);
    let mut g = g.with_dispersion();
    assert!(m.step(&mut g, 0.01).is_ok());
}

/// `any::advance_to` runs the step compiled for the scene's solver and reconstruction; the
/// model of enums, asked at every face, is the reference: for each of the ten pairs the same
/// steps, clock and cells to the last bit.
#[test]
fn the_typed_step_of_each_solver_and_reconstruction_is_the_enums_step_to_the_bit() {
    const NX: usize = 12;
    const NY: usize = 8;
    let (bed, earth, fric, bcs) = tilted_slump();
    let zb: Vec<f64> = (0..NX * NY).map(|k| bed(k % NX, k / NX)).collect();
    let recons = [
        AnyRecon::FirstOrder,
        AnyRecon::Minmod,
        AnyRecon::VanLeer,
        AnyRecon::Superbee,
        AnyRecon::GeneralizedMinmod,
    ];
    for flux in [AnyRiemann::Hll, AnyRiemann::Hllc] {
        for recon in recons {
            let base = host_model(earth, fric, 1e-10, AnyDispersion::Hydrostatic, &bcs);
            let m = Model::new(
                Scheme::new(flux, recon, 0.45).unwrap(),
                *base.physics(),
                *base.dispersion(),
                bcs.clone(),
            );
            let grid = || {
                let mut g = HostGrid::new(NX, NY, 0.1, 0.1, zb.clone()).unwrap();
                for j in 2..6 {
                    for i in 1..5 {
                        g.set(i, j, Cell::at_rest(0.2 + 0.01 * (i * j) as f64))
                            .unwrap();
                    }
                }
                g
            };
            let (mut a, mut b) = (grid(), grid());
            let ra = m.advance_to(&mut a, 0.5, 10_000, |_, _| ControlFlow::Continue(()));
            let rb =
                super::any::advance_to(&m, &mut b, 0.5, 10_000, |_, _| ControlFlow::Continue(()));
            let (ra, rb) = (ra.unwrap(), rb.unwrap());
            assert_eq!((ra.steps, ra.t), (rb.steps, rb.t), "{flux:?} {recon:?}");
            assert!(ra.steps > 10, "{flux:?} {recon:?}: {} steps", ra.steps);
            assert_eq!(a.cells(), b.cells(), "{flux:?} {recon:?}");
            assert!(a.cells().iter().any(|c| c.hu != 0.0), "nothing moved");
        }
    }
}
