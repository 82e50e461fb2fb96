//! The ranges of `limits` that one finite-volume step reads survive its arithmetic (issue 15,
//! class 10): a step of a dam break at every corner of K, g, Δx, h, u, tan φ_bed and h_dry, in
//! f64 and in f32 (the firmware's scalar), gives a finite state and conserves the volume.

use talus_kernel::fv::{
    Bc, Boundaries, Cell, ConstantK, Coulomb, Grid, Hllc, Hydrostatic, Minmod, Model, Muscl,
    Physics, Scheme,
};
use talus_kernel::{Real, limits, limits::Range};

const NX: usize = 8;

/// The two ends of a range, or the value just inside an end that is not itself valid.
fn ends(r: &Range) -> [f64; 2] {
    let inside = |v: f64, inclusive: bool, towards: f64| {
        if inclusive {
            v
        } else {
            v + (towards - v) * 1e-6
        }
    };
    [
        inside(r.lo, r.lo_inclusive, r.hi),
        inside(r.hi, r.hi_inclusive, r.lo),
    ]
}

fn corners<T: Real>() -> usize {
    let mut steps = 0;
    for k in ends(&limits::K) {
        for g in ends(&limits::G) {
            for dx in ends(&limits::DX) {
                // A dry cell beside the deepest one, and a thin layer.
                for h in [limits::DEPTH.hi, 1e-3, 1e-20] {
                    for u in ends(&limits::SPEED) {
                        for tan in ends(&limits::TAN_PHI) {
                            // (0, 0.01]: down to the least positive value of the scalar.
                            let tiny = if T::NAME == "f32" { 1.5e-45 } else { 5e-324 };
                            for h_dry in [tiny, limits::H_DRY.hi] {
                                let t = T::from_f64;
                                let mut grid = Grid::<T, NX, 1>::new(t(dx), t(dx), [[T::ZERO; NX]])
                                    .expect("grid");
                                for i in 0..NX / 2 {
                                    let c = Cell {
                                        h: t(h),
                                        hu: t(h * u),
                                        hv: T::ZERO,
                                    };
                                    grid.set(i, 0, c).expect("cell");
                                }
                                let phys = Physics::new(
                                    t(g),
                                    ConstantK::new(t(k)).expect("k"),
                                    Coulomb::new(t(tan)).expect("tan"),
                                    t(h_dry),
                                )
                                .expect("physics");
                                let scheme =
                                    Scheme::new(Hllc, Muscl(Minmod), t(0.45)).expect("scheme");
                                let m =
                                    Model::of(scheme, phys, Hydrostatic, Boundaries::all(Bc::Wall));
                                let v0 = grid.volume();
                                let what = format!(
                                    "{}: K {k}, g {g}, dx {dx}, h {h}, u {u}, tan {tan}, h_dry {h_dry}",
                                    T::NAME
                                );
                                let r = m
                                    .step(&mut grid, T::ONE)
                                    .unwrap_or_else(|e| panic!("{what}: {e:?}"));
                                assert!(r.dt > T::ZERO, "{what}: dt {}", r.dt.to_f64());
                                let v1 = grid.volume();
                                assert!(
                                    grid.cells()[0].iter().all(Cell::is_finite),
                                    "{what}: not finite"
                                );
                                let eps = if T::NAME == "f32" { 1e-5 } else { 1e-12 };
                                assert!(
                                    ((v1 - v0) / v0).to_f64().abs() < eps,
                                    "{what}: volume {} -> {}",
                                    v0.to_f64(),
                                    v1.to_f64()
                                );
                                steps += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    steps
}

#[test]
fn a_step_is_finite_at_every_corner_of_the_ranges_it_reads() {
    assert_eq!(corners::<f64>(), 192);
    assert_eq!(corners::<f32>(), 192);
}

/// A friction law's `apply`, boxed.
type Law<T> = Box<dyn Fn(T, T, &talus_kernel::fv::Basal<T>, T) -> (T, T)>;

/// Every law at the corners of its parameters' ranges, on momenta up to h u = 1e4 · 1e4, depths
/// from 0 to 1e4 m and Δt from 1e-12 to 1 s: finite, never longer, never turned.
fn laws<T: Real>() -> usize {
    use talus_kernel::fv::{Basal, FrictionLaw, MuI, Voellmy};
    let t = T::from_f64;
    let mut laws: Vec<(String, Law<T>)> = Vec::new();
    for mu in ends(&limits::MU) {
        for xi in ends(&limits::XI) {
            for y in ends(&limits::YIELD) {
                let v = Voellmy::new(t(mu), t(xi))
                    .and_then(|v| v.with_yield(t(y)))
                    .expect("voellmy");
                laws.push((
                    format!("voellmy {mu} {xi} {y}"),
                    Box::new(move |a, b, c, d| v.apply(a, b, c, d)),
                ));
            }
        }
    }
    // μ1 < μ2 ≤ 10.
    for (mu1, mu2) in [(0.0, 1e-6), (0.0, 10.0), (9.9, 10.0)] {
        for beta in ends(&limits::BETA) {
            for l in ends(&limits::MU_I_L) {
                let m = MuI::new(t(mu1), t(mu2), t(beta), t(l)).expect("mu(i)");
                laws.push((
                    format!("mu(i) {mu1} {mu2} {beta} {l}"),
                    Box::new(move |a, b, c, d| m.apply(a, b, c, d)),
                ));
            }
        }
    }
    let mut n = 0;
    for (name, apply) in &laws {
        for h in [0.0, 1e-20, 1e-3, limits::DEPTH.hi] {
            for u in [0.0, 1e-30, 1.0, limits::SPEED.hi] {
                for g in ends(&limits::G) {
                    for dt in [1e-12, 1.0] {
                        let (mx, my) = (t(h * u), t(-0.5 * h * u));
                        let bed = Basal {
                            h: t(h),
                            normal: t(g * h),
                            g: t(g),
                        };
                        let (ax, ay) = apply(mx, my, &bed, t(dt));
                        let what = format!("{}: {name}, h {h}, u {u}, g {g}, dt {dt}", T::NAME);
                        assert!(ax.is_finite() && ay.is_finite(), "{what}");
                        let before = (mx * mx + my * my).to_f64();
                        let after = (ax * ax + ay * ay).to_f64();
                        assert!(after <= before * (1.0 + 1e-6), "{what}: longer");
                        assert!((ax * mx + ay * my).to_f64() >= 0.0, "{what}: turned");
                        n += 1;
                    }
                }
            }
        }
    }
    n
}

#[test]
fn every_friction_law_is_finite_at_the_corners_of_its_ranges() {
    assert_eq!(laws::<f64>(), (8 + 12) * 64);
    assert_eq!(laws::<f32>(), (8 + 12) * 64);
}
