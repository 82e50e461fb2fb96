//! Wave breaking of the Boussinesq step (`talus_kernel::fv::nh::breaking`) on bores against the
//! Rankine-Hugoniot relations and the laboratory's limit of undular bores.
//!
//! A bore is made as in a flume: a uniform stream of depth h₁ flowing at U onto a wall at x = 0
//! (the wall is a piston in the stream's frame). For the bore Froude number F = w/√(g h₁) of its
//! speed w relative to the stream, the Rankine-Hugoniot relations give the conjugate depth
//! h₂/h₁ = r = (√(1 + 8 F²) − 1)/2 (Bélanger) behind it, at rest, and the stream's speed
//! U = w (1 − 1/r). Favre (1935) found bores undular below r ≈ 1.28 (F ≈ 1.21) and their first
//! wave breaking above it (the sharply defined bore strength (h₂ − h₁)/h₁ = 0.281 from Favre's
//! flume, as Bjørnestad et al., "Wave breaking in undular bores with shear flows", Water Waves,
//! 2021, doi:10.1007/s42286-020-00046-6, quote it). So at F = 1.2 the step must keep a train of undulations
//! whose crests rise above h₂ (the lead wave of an undular bore tends to the solitary wave of
//! height 2 (h₂ − h₁) above h₁, Gurevich & Pitaevskii's solution of KdV: the crest lies between
//! h₂ and h₁ + 2 (h₂ − h₁)), and at F = 1.35 it must break: behind the front the depth is h₂,
//! flat, without the undulations the dispersive step alone makes there.
//!
//! All runs are 1-D: the kernel grid with NY = 1, walls at both ends, no friction, HLLC with
//! MUSCL (minmod), K = 1, α = 3 (Serre-Green-Naghdi), Δx = h₁/10. Every test prints what it
//! measured (`--nocapture`) before it asserts.

#![allow(clippy::unwrap_used)]

use std::ops::ControlFlow;
use talus_host::fv::any::AnyDispersion;
use talus_host::fv::{HostGrid, Rayon};
use talus_kernel::flow::G;
use talus_kernel::fv::{
    Bc, Boundaries, Boussinesq, Cell, Frictionless, Grid, Hllc, Minmod, Model, Muscl, NhScratch,
    Physics, Scheme, Stop, Water,
};

const H1: f64 = 1.0;
const DX: f64 = 0.1;
const NX: usize = 2000;
const T_END: f64 = 20.0;

/// Bélanger's conjugate depth ratio r = h₂/h₁ of a bore of Froude number `f`.
fn conjugate(f: f64) -> f64 {
    ((1.0 + 8.0 * f * f).sqrt() - 1.0) / 2.0
}

/// A run's depths at `T_END` (one per cell from the wall), the largest number of cells the
/// breaking criterion made hydrostatic at any step and the number at the last step, for the bore of Froude number `froude`,
/// with the default breaking criterion (`breaking`) or without it.
fn bore(froude: f64, breaking: bool) -> (Vec<f64>, usize, usize) {
    let c1 = (G * H1).sqrt();
    let w = froude * c1;
    let u = w * (1.0 - 1.0 / conjugate(froude));
    std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(move || {
            let mut grid: Box<Grid<f64, NX, 1, NhScratch<f64, NX, 1>>> = Box::new(Grid::blank());
            grid.reset(DX, 1e3, &[[0.0; NX]; 1]).unwrap();
            for i in 0..NX {
                grid.set(
                    i,
                    0,
                    Cell {
                        h: H1,
                        hu: -H1 * u,
                        hv: 0.0,
                    },
                )
                .unwrap();
            }
            let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
            let phys = Physics::new(G, Water, Frictionless, 1e-4).unwrap();
            let mut nh = Boussinesq::new(3.0).unwrap().with_sweeps(1).unwrap();
            if !breaking {
                nh = nh.with_breaking(1e3, 1e3).unwrap();
            }
            let model = Model::of(
                scheme,
                phys,
                AnyDispersion::Boussinesq(nh),
                Boundaries::all(Bc::Wall),
            );
            let (mut most_off, mut last_off) = (0, 0);
            let watch = |g: &Grid<f64, NX, 1, NhScratch<f64, NX, 1>>, _: &_| {
                // The wall's cells are wet and on; the only cells switched off are breaking.
                last_off = (0..NX).filter(|&k| !g.nh().is_on(k)).count();
                most_off = most_off.max(last_off);
                ControlFlow::Continue(())
            };
            let done = model
                .advance_to(&mut *grid, T_END, 1_000_000, watch)
                .unwrap();
            assert_eq!(done.stop, Stop::Reached, "step budget");
            let h = grid.cells()[0].iter().map(|c| c.h).collect();
            (h, most_off, last_off)
        })
        .unwrap()
        .join()
        .unwrap()
}

/// What a profile shows behind its front: the front (m from the wall, the last depth above
/// (h₁ + h₂)/2), the highest crest (m) and the number of crests above h₂ behind it, and the
/// largest |h − h₂| (m) over the flat part, from 10 % to 80 % of the way to the front.
struct Profile {
    front: f64,
    crest: f64,
    crests: usize,
    flat_dev: f64,
}

fn profile(h: &[f64], h2: f64) -> Profile {
    let mid = (H1 + h2) / 2.0;
    let nf = h.iter().rposition(|&x| x > mid).unwrap_or(0);
    let behind = &h[..(nf + 40).min(h.len())];
    let crest = behind.iter().copied().fold(0.0, f64::max);
    let crests = behind
        .windows(3)
        .filter(|w| w[1] > h2 && w[1] >= w[0] && w[1] > w[2])
        .count();
    let flat = &h[nf / 10..nf * 8 / 10];
    let flat_dev = flat.iter().map(|x| (x - h2).abs()).fold(0.0, f64::max);
    Profile {
        front: (nf as f64 + 0.5) * DX,
        crest,
        crests,
        flat_dev,
    }
}

/// Measured: at F = 1.35 a shock at 57.35 m (Rankine-Hugoniot 57.39 m), |h − h₂| ≤ 4.3 mm behind
/// it (0.9 % of the jump), its highest point h₂ + 1 % of the jump; at F = 1.2 an undular bore of
/// 14 crests above h₂, the first at h₂ + 0.80 (h₂ − h₁), the criterion firing only while the bore
/// forms at the wall (at most 60 cells). Without the criterion both are undular, and the start
/// at the wall, a jump under the correction, leaves spikes of up to 3 m and a near-dry cell there.
#[test]
fn a_weak_bore_stays_undular_and_a_strong_one_breaks() {
    let c1 = (G * H1).sqrt();
    let mut checks = Vec::new();
    for froude in [1.2, 1.35] {
        let r = conjugate(froude);
        let h2 = r * H1;
        let u = froude * c1 * (1.0 - 1.0 / r);
        let (h, off, last) = bore(froude, true);
        let p = profile(&h, h2);
        let (h_ref, _, _) = bore(froude, false);
        let q = profile(&h_ref, h2);
        if let Ok(dir) = std::env::var("BORE_DUMP") {
            let text: String = h
                .iter()
                .zip(&h_ref)
                .enumerate()
                .map(|(i, (a, b))| format!("{:.2} {a:.5} {b:.5}\n", (i as f64 + 0.5) * DX))
                .collect();
            std::fs::write(format!("{dir}/bore_{froude}.txt"), text).unwrap();
        }
        // The front's speed relative to the wall, w − U, from the Rankine-Hugoniot relations.
        let front = (froude * c1 - u) * T_END;
        println!(
            "F = {froude}: h2/h1 = {r:.4}, U = {u:.4} m/s; breaking on: front {:.2} m (RH {front:.2}), \
             crest {:.4} m ({:.3} of h2 - h1 above h2), {} crests above h2, max |h - h2| behind \
             {:.4} m, at most {off} cells breaking, {last} at the end; off: front {:.2} m, crest {:.4} m, {} crests, \
             max |h - h2| {:.4} m",
            p.front,
            p.crest,
            (p.crest - h2) / (h2 - H1),
            p.crests,
            p.flat_dev,
            q.front,
            q.crest,
            q.crests,
            q.flat_dev,
        );
        checks.push((froude, h2, front, p, q, last));
    }
    for (froude, h2, front, p, q, last) in checks {
        let jump = h2 - H1;
        // Without the criterion both bores are undular: crests above h2.
        assert!(
            q.crest > h2 + 0.3 * jump && q.crests >= 5,
            "F = {froude} without breaking"
        );
        if froude > 1.3 {
            // Broken: the shock at its Rankine-Hugoniot position within 1 %, the depth behind it
            // h2 within 2 % of the jump, no crest above h2 + 5 % of the jump.
            assert!((p.front - front).abs() < 0.01 * front);
            assert!(p.flat_dev < 0.02 * jump);
            assert!(p.crest < h2 + 0.05 * jump);
            // Still breaking at the end: the shock's neighbourhood, a few depths wide.
            assert!(last > 0 && (last as f64) * DX < 10.0 * h2, "{last} cells");
        } else {
            // Undular: the crest between h2 + 30 % of the jump and the lead solitary wave's
            // h1 + 2 (h2 - h1), a train of at least 5 crests above h2.
            assert!(p.crest > h2 + 0.3 * jump && p.crest < H1 + 2.0 * jump);
            assert!(p.crests >= 5);
            // The start's breaking has ended: the bore is weaker than F_b = 1.3.
            assert_eq!(last, 0);
        }
    }
}

/// Where the step's bores start to break (`--ignored`, 2 min): the bores of F = 1.25-1.40 with
/// the default criterion, whether they are still breaking at the end, their highest crest and
/// crests above h₂. The README's threshold.
#[test]
#[ignore = "a measurement for the README: the threshold of the default criterion"]
fn the_threshold_of_breaking() {
    for froude in [1.25, 1.28, 1.3, 1.32, 1.35, 1.4] {
        let h2 = conjugate(froude) * H1;
        let (h, most, last) = bore(froude, true);
        let p = profile(&h, h2);
        println!(
            "F = {froude}: {last} cells breaking at the end (at most {most}), crest h2 + {:.3} \
             (h2 - h1), {} crests above h2, max |h - h2| behind {:.4} m",
            (p.crest - h2) / (h2 - H1),
            p.crests,
            p.flat_dev
        );
        assert!(p.crest > h2 || last > 0);
    }
}

/// The F = 1.35 bore in 2-D, travelling along y (a stream flowing south onto the south wall, 4
/// columns, Δy = h₁/10, 8 s; the y-lines' criterion and the sweeps' cross terms): the kernel's
/// grid and the host's, its passes in strips on all cores, agree to the bit, and the bore breaks
/// (its front at the Rankine-Hugoniot position within 2 %, behind it the depth h₂ within 5 % of
/// the jump; measured: 22.95 m against 22.95 m, 2.2 %).
#[test]
fn the_broken_bore_in_2d_is_the_same_on_kernel_and_host() {
    const NY: usize = 600;
    const NXC: usize = 4;
    let froude = 1.35;
    let r = conjugate(froude);
    let u = froude * (G * H1).sqrt() * (1.0 - 1.0 / r);
    let stream = Cell {
        h: H1,
        hu: 0.0,
        hv: -H1 * u,
    };
    let model = Model::of(
        Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap(),
        Physics::new(G, Water, Frictionless, 1e-4).unwrap(),
        AnyDispersion::Boussinesq(Boussinesq::new(3.0).unwrap()),
        Boundaries::all(Bc::Wall),
    );
    let t_end = 8.0;
    let m = model.clone();
    let (kernel, broke) = std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(move || {
            let mut g: Box<Grid<f64, NXC, NY, NhScratch<f64, NXC, NY>>> = Box::new(Grid::blank());
            g.reset(DX, DX, &[[0.0; NXC]; NY]).unwrap();
            for j in 0..NY {
                for i in 0..NXC {
                    g.set(i, j, stream).unwrap();
                }
            }
            let mut broke = 0;
            let watch = |g: &Grid<f64, NXC, NY, NhScratch<f64, NXC, NY>>, _: &_| {
                broke = broke.max((0..NXC * NY).filter(|&k| !g.nh().is_on(k)).count());
                ControlFlow::Continue(())
            };
            assert_eq!(
                m.advance_to(&mut *g, t_end, 100_000, watch).unwrap().stop,
                Stop::Reached
            );
            (g.cells().as_flattened().to_vec(), broke)
        })
        .unwrap()
        .join()
        .unwrap();
    let mut host = HostGrid::new(NXC, NY, DX, DX, vec![0.0; NXC * NY])
        .unwrap()
        .with_dispersion()
        .with_exec(Rayon::with_grain(16));
    for j in 0..NY {
        for i in 0..NXC {
            host.set(i, j, stream).unwrap();
        }
    }
    let done = model
        .advance_to(&mut host, t_end, 100_000, |_: &HostGrid<f64>, _: &_| {
            ControlFlow::Continue(())
        })
        .unwrap();
    assert_eq!(done.stop, Stop::Reached);
    let bits = |c: &[Cell<f64>]| -> Vec<[u64; 3]> {
        c.iter()
            .map(|c| [c.h.to_bits(), c.hu.to_bits(), c.hv.to_bits()])
            .collect()
    };
    let h: Vec<f64> = (0..NY).map(|j| kernel[j * NXC].h).collect();
    let p = profile(&h, r * H1);
    println!(
        "2-D F = 1.35 along y: front {:.2} m, max |h - h2| behind {:.4} m, highest {:.4} m, at \
         most {broke} cells breaking",
        p.front, p.flat_dev, p.crest
    );
    assert!(
        bits(&kernel) == bits(host.cells()),
        "kernel and host differ"
    );
    assert!(broke > 0);
    // 8 s after the start at the wall: its transient not yet far behind the front.
    let front = (froude * (G * H1).sqrt() - u) * t_end;
    assert!((p.front - front).abs() < 0.02 * front);
    assert!(p.flat_dev < 0.05 * (r - 1.0) * H1);
}
