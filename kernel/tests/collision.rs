//! Granular masses meeting on a slope cost what a dam break of the same mass costs (issue 15,
//! class 6): two boxes of 0.5 m depth and 0.5 m length on a 30° plane (φ_int 34°, φ_bed 28°,
//! 100 cells of 0.1 m), the upper one released at 2 m/s into the lower one at rest, against the
//! same two boxes side by side at rest (one 1 m dam break).
//!
//! Without the dry side of a static face held, the front's thin layer wetted the dry cell behind
//! the resting mass below h_dry, the resting mass's pressure on that face gave the cell momentum
//! without mass, and once the front lifted it over h_dry it moved at 1e5 m/s in the second stage:
//! every step was redone at 3e-7 s (9,239 steps, 8,928 of them retried, for 2 s).

use talus_kernel::fv::{
    Bc, Boundaries, Cell, Coulomb, Granular, Grid, Hllc, Hydrostatic, Minmod, Model, Muscl,
    Physics, Scheme,
};

const NX: usize = 100;

/// Steps, retries and the relative volume change of 2 s of the two boxes; the upper one at
/// (0.5, 1.0) m moving at `u` m/s when `apart`, else both at rest side by side at (4.5, 5.5) m.
fn run(apart: bool, u: f64) -> (u64, u64, f64) {
    let d = core::f64::consts::PI / 180.0;
    let (dx, tan) = (0.1, libm::tan(30.0 * d));
    let mut zb = [[0.0; NX]; 1];
    for (i, z) in zb[0].iter_mut().enumerate() {
        *z = -tan * (i as f64 + 0.5) * dx;
    }
    let mut g = Grid::<f64, NX, 1>::new(dx, dx, zb).expect("grid");
    let upper = if apart { (0.5, 1.0) } else { (4.5, 5.0) };
    for i in 0..NX {
        let x = (i as f64 + 0.5) * dx;
        if (upper.0..=upper.1).contains(&x) {
            let hu = if apart { 0.5 * u } else { 0.0 };
            g.set(
                i,
                0,
                Cell {
                    h: 0.5,
                    hu,
                    hv: 0.0,
                },
            )
            .expect("cell");
        }
        if (5.0..=5.5).contains(&x) {
            g.set(i, 0, Cell::at_rest(0.5)).expect("cell");
        }
    }
    let earth = Granular::from_angles(34.0 * d, 28.0 * d).expect("angles");
    let friction = Coulomb::new(libm::tan(28.0 * d)).expect("friction");
    let phys = Physics::new(9.81, earth, friction, 1e-8).expect("physics");
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).expect("scheme");
    let m = Model::of(scheme, phys, Hydrostatic, Boundaries::all(Bc::Wall));
    let v0 = g.volume();
    let (mut steps, mut retries) = (0u64, 0u64);
    while g.time() < 2.0 && steps < 100_000 {
        let left = 2.0 - g.time();
        let r = m.step(&mut g, left).expect("step");
        steps += 1;
        retries += u64::from(r.retries);
    }
    assert!(g.time() >= 2.0, "{steps} steps reached only {} s", g.time());
    (steps, retries, (g.volume() - v0) / v0)
}

#[test]
fn a_collision_on_a_slope_costs_what_a_dam_break_costs() {
    let (dam, dam_retries, dam_dv) = run(false, 0.0);
    let (hit, hit_retries, hit_dv) = run(true, 2.0);
    println!(
        "dam break: {dam} steps, {dam_retries} retried; collision: {hit} steps, {hit_retries} retried"
    );
    // Both masses move at ~5 m/s at most; the dam break's wave speeds are of the same order.
    assert!(hit <= dam * 3 / 2, "{hit} steps against {dam}");
    // Retries stay rare (before the fix nearly every step was one): the front's arrival at the
    // lower wall and the collision redo a few steps in either run (measured: 8 of 190 and 7 of
    // 235; a line's Δt is the full cfl = 0.45 along x, and the 2-D step on the same row, whose
    // walls' y wave speed took a third of it, redid 3 of 270 and 6 of 312).
    assert!(
        hit_retries * 20 <= hit && dam_retries * 20 <= dam,
        "{hit_retries} of {hit}, {dam_retries} of {dam}"
    );
    // Walls: the volume is conserved to round-off.
    assert!(
        hit_dv.abs() < 1e-13 && dam_dv.abs() < 1e-13,
        "{hit_dv} {dam_dv}"
    );
}
