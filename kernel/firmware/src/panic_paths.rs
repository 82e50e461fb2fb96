//! The calls the link-time panic checks make (`src/bin/panic_never*.rs`): every public entry
//! point of the kernel with inputs the optimiser cannot see, generic over the scalar.
#![allow(dead_code)] // each binary uses a subset

use core::hint::black_box;
use talus_kernel::Real;
use talus_kernel::bed::GaussianHump;
use talus_kernel::flow::SteadyFlow;
use talus_kernel::fv::{
    Bc, Boundaries, Boussinesq, Cell, Config, ConstantK, Coulomb, Entraining, Erodible, FirstOrder,
    Frictionless, Granular, Grid, Hll, Hllc, Hydrograph, Hydrostatic, Minmod, Model, MuI, Muscl,
    NhScratch, NhStore, Physics, Scheme, Superbee, VanLeer, Voellmy, Water, unobserved,
};
use talus_kernel::material::{EarthPressure, k_equal_friction};
use talus_kernel::ode::{DormandPrince, Rk4};
use talus_kernel::steady::{HumpPoint, HumpProblem, Overfall, Shooting, SolitaryWave};

static mut SINK: [u64; 32] = [0; 32];

pub fn sink(i: usize, v: f64) {
    // SAFETY-free: volatile write through a raw pointer to keep results alive.
    let p = core::ptr::addr_of_mut!(SINK) as *mut u64;
    if i < 32 {
        #[allow(unsafe_code)]
        unsafe {
            p.add(i).write_volatile(v.to_bits())
        };
    }
}

pub fn exercise<T: Real>(base: usize) {
    let ep = EarthPressure::from_angles(black_box(T::from_f64(0.6)), black_box(T::from_f64(0.5)));
    sink(base, ep.map_or(-1.0, |e| e.active.to_f64()));
    sink(
        base + 1,
        k_equal_friction(black_box(T::from_f64(0.5))).map_or(-1.0, |k| k.to_f64()),
    );

    let chi = [T::ZERO, T::from_f64(0.5), black_box(T::from_f64(2.0))];
    let mut y = [T::ZERO; 3];
    if let Ok(w) = SolitaryWave::new(
        black_box(T::from_f64(1.5)),
        black_box(T::ONE),
        black_box(T::from_f64(3.0)),
    ) {
        let r = w.profile(&Rk4::new(black_box(T::from_f64(0.01))), &chi, &mut y);
        sink(base + 2, r.map_or(-1.0, |_| y[2].to_f64()));
        let r = w.profile(
            &DormandPrince::new(black_box(T::from_f64(1e-5)), T::from_f64(1e-6)),
            &chi,
            &mut y,
        );
        sink(base + 3, r.map_or(-1.0, |_| y[2].to_f64()));
    }
    let s = [T::from_f64(-3.5), T::from_f64(-1.0), black_box(T::ZERO)];
    if let Ok(o) = Overfall::new(
        black_box(T::from_f64(0.6)),
        black_box(T::from_f64(4.0)),
        T::from_f64(-3.5),
        black_box(T::from_f64(0.998)),
    ) {
        let r = o.profile(
            &DormandPrince::new(T::from_f64(1e-5), T::from_f64(1e-6)),
            &s,
            &mut y,
        );
        sink(base + 4, r.map_or(-1.0, |_| y[2].to_f64()));
    }
    let flow = SteadyFlow::new(
        black_box(T::from_f64(0.11197)),
        T::from_f64(9.81),
        T::ONE,
        black_box(T::from_f64(3.0)),
    );
    let bed = GaussianHump::new(black_box(T::from_f64(0.2)), T::from_f64(0.24));
    if let (Ok(flow), Ok(bed)) = (flow, bed)
        && let Ok(p) = HumpProblem::new(
            flow,
            bed,
            T::from_f64(-1.085),
            black_box(T::from_f64(1.085)),
        )
    {
        let xs = [T::from_f64(-1.085), T::ZERO, T::from_f64(0.5)];
        let mut out = [HumpPoint::default(); 3];
        let m = DormandPrince::new(black_box(T::from_f64(1e-5)), T::from_f64(1e-7));
        let r = p.solve_boussinesq(&m, &Shooting::default(), &xs, &mut out);
        sink(base + 5, r.map_or(-1.0, |s| s.upstream_depth.to_f64()));
        let r = p.solve_boussinesq(
            &Rk4::new(T::from_f64(0.005)),
            &Shooting::default(),
            &xs,
            &mut out,
        );
        sink(base + 6, r.map_or(-1.0, |s| s.crest.pb.to_f64()));
        let r = p.solve_saint_venant(&xs, &mut out);
        sink(base + 7, r.map_or(-1.0, |s| s.upstream_depth.to_f64()));
    }
}

/// One nonhydrostatic step of model `m` on a grid of 8 × 4 cells over `zb` with the dispersive
/// storage `S` (a cell of water at rest in it), its residual into `sink(base)`; returns the grid.
fn nh_step<C: Config, S: NhStore<C::T>>(
    m: &Model<C>,
    zb: &[[C::T; 8]; 4],
    base: usize,
) -> Grid<C::T, 8, 4, S> {
    let mut gn = Grid::<C::T, 8, 4, S>::blank();
    let _ = gn.reset(black_box(C::T::from_f64(0.5)), C::T::from_f64(0.5), zb);
    let _ = gn.set(
        black_box(3),
        2,
        Cell::at_rest(black_box(C::T::from_f64(0.4))),
    );
    let r = m.step(&mut gn, C::T::from_f64(0.01));
    sink(base, r.map_or(-1.0, |_| gn.nh().residual().to_f64()));
    gn
}

/// The granular switch (φ = 35°, δ = 30°) with Coulomb friction, parameters unknown to the
/// optimiser.
fn granular<T: Real>() -> Result<Physics<T, Granular<T>, Coulomb<T>>, talus_kernel::Error> {
    let d = T::from_f64(core::f64::consts::PI / 180.0);
    let e = Granular::from_angles(black_box(T::from_f64(35.0)) * d, T::from_f64(30.0) * d)?;
    let c = Coulomb::new(black_box(T::from_f64(0.5)))?;
    Physics::new(T::from_f64(9.81), e, c, T::from_f64(1e-6))
}

/// The nonhydrostatic step under the granular switch, whose K is kept per cell: in the f32 and
/// f64 check only (with it the fixed-point finite-volume check would fill the 1 MiB flash to
/// within 23 KB).
pub fn exercise_nh_granular<T: Real>(base: usize) {
    let zb = [[black_box(T::from_f64(0.1)); 8]; 4];
    let scheme = Scheme::new(Hllc, Muscl(VanLeer), black_box(T::from_f64(0.45)));
    let nh = Boussinesq::new(black_box(T::from_f64(3.0)));
    if let (Ok(p), Ok(s), Ok(nh)) = (granular::<T>(), scheme, nh) {
        let m = Model::of(s, p, nh, Boundaries::all(Bc::Wall));
        nh_step::<_, NhScratch<T, 8, 4>>(&m, &zb, base);
    }
}

/// Every finite-volume entry point (water and granular, hydrostatic and nonhydrostatic).
pub fn exercise_fv<T: Real>(base: usize) {
    let mut zb = [[T::ZERO; 8]; 4];
    zb[1][3] = black_box(T::from_f64(0.2));
    let Ok(mut g) = Grid::<T, 8, 4>::new(black_box(T::from_f64(0.5)), T::from_f64(0.5), zb) else {
        return;
    };
    let _ = g.set(black_box(2), 1, Cell::at_rest(black_box(T::from_f64(0.4))));
    let bcs = Boundaries {
        west: Hydrograph::constant(black_box(T::from_f64(0.1)), T::from_f64(0.2))
            .map_or(Bc::Wall, Bc::Inflow),
        east: Bc::Open,
        south: Bc::Wall,
        north: Bc::Wall,
    };
    let water = Physics::new(T::from_f64(9.81), Water, Frictionless, T::from_f64(1e-6));
    let granular = granular::<T>();
    let cfl = black_box(T::from_f64(0.45));
    if let (Ok(w), Ok(s1), Ok(s2)) = (
        water,
        Scheme::new(Hllc, Muscl(Minmod), cfl),
        Scheme::new(Hll, FirstOrder, cfl),
    ) {
        let m1 = Model::of(s1, w, Hydrostatic, bcs.clone());
        let r = m1.step(&mut g, black_box(T::from_f64(0.01)));
        sink(base, r.map_or(-1.0, |r| r.dt.to_f64()));
        let m2 = Model::of(s2, w, Hydrostatic, bcs.clone());
        let r = m2.advance_to(
            &mut g,
            black_box(T::from_f64(0.05)),
            black_box(3),
            unobserved,
        );
        sink(base + 1, r.map_or(-1.0, |r| r.t.to_f64()));
        // The nonhydrostatic step, α and the sweep budget unknown to the optimiser.
        let nh = Boussinesq::new(black_box(T::from_f64(3.0)))
            .and_then(|b| b.with_sweeps(black_box(4)))
            .and_then(|b| b.with_switch_off(black_box(T::from_f64(1e-3)), T::from_f64(2.0)))
            .and_then(|b| {
                b.with_breaking(black_box(T::from_f64(0.3)), black_box(T::from_f64(1.3)))
            });
        if let Ok(nh) = nh {
            // Water's one K: no K per cell.
            let m = Model::of(s1, w, nh, bcs.clone());
            let mut gn = nh_step::<_, NhScratch<T, 8, 4, ()>>(&m, &zb, base + 1);
            let r = m.solve_dispersion(&mut gn);
            sink(base + 1, r.map_or(-1.0, |r| r.to_f64()));
        }
    }
    if let (Ok(p), Ok(s1), Ok(s2)) = (
        granular,
        Scheme::new(Hll, Muscl(Superbee), cfl),
        Scheme::new(Hllc, Muscl(VanLeer), cfl),
    ) {
        let r = Model::of(s1, p, Hydrostatic, bcs.clone()).step(&mut g, T::from_f64(0.01));
        sink(base + 2, r.map_or(-1.0, |r| r.dt.to_f64()));
        let r = Model::of(s2, p, Hydrostatic, bcs.clone()).step(&mut g, T::from_f64(0.01));
        sink(base + 3, r.map_or(-1.0, |_| g.volume().to_f64()));
    }
    // Every friction law with a rate: Voellmy with a yield stress, μ(I), parameters unknown.
    let voellmy = Voellmy::new(black_box(T::from_f64(0.2)), black_box(T::from_f64(1500.0)))
        .and_then(|v| v.with_yield(black_box(T::from_f64(1.5))));
    let mu_i = MuI::new(
        black_box(T::from_f64(0.38)),
        black_box(T::from_f64(0.6)),
        black_box(T::from_f64(0.136)),
        black_box(T::from_f64(1e-3)),
    );
    let k1 = ConstantK::new(black_box(T::ONE));
    if let (Ok(v), Ok(mi), Ok(k), Ok(s)) =
        (voellmy, mu_i, k1, Scheme::new(Hllc, Muscl(Minmod), cfl))
    {
        let g0 = T::from_f64(9.81);
        if let Ok(p) = Physics::new(g0, k, v, T::from_f64(1e-6)) {
            let r = Model::of(s, p, Hydrostatic, bcs.clone()).step(&mut g, T::from_f64(0.01));
            sink(base + 4, r.map_or(-1.0, |r| r.dt.to_f64()));
        }
        if let Ok(p) = Physics::new(g0, k, mi, T::from_f64(1e-6)) {
            let r = Model::of(s, p, Hydrostatic, bcs.clone()).step(&mut g, T::from_f64(0.01));
            sink(base + 5, r.map_or(-1.0, |r| r.dt.to_f64()));
        }
        // Entrainment, on a grid with its erodible layer and on one without (an error).
        let law = Entraining::new(v, black_box(T::from_f64(0.01)));
        if let (Ok(law), Ok(p)) = (law, Physics::new(g0, k, v, T::from_f64(1e-6))) {
            let p = p.with_friction(law);
            let mut ge = Grid::<T, 8, 4, (), Erodible<T, 8, 4>>::blank();
            let _ = ge.reset(black_box(T::from_f64(0.5)), T::from_f64(0.5), &zb);
            let _ = ge.set(black_box(2), 1, Cell::at_rest(black_box(T::from_f64(0.4))));
            let _ = ge.set_erodible(black_box(2), black_box(1), black_box(T::from_f64(0.3)));
            let m = Model::of(s, p, Hydrostatic, bcs);
            let r = m.step(&mut ge, T::from_f64(0.01));
            let e = ge.erodible().get(black_box(10)).copied();
            sink(base + 6, r.map_or(-1.0, |_| e.map_or(-2.0, |e| e.to_f64())));
            let r = m.step(&mut g, T::from_f64(0.01));
            sink(base + 7, r.map_or(-1.0, |r| r.dt.to_f64()));
        }
    }
}
