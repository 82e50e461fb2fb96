//! Kernel against host (`talus report all`): the same 2-D case, with the same scheme, run in the
//! kernel's fixed-size [`Grid`] (one thread) and in the host's [`HostGrid`] on one and on two
//! threads; the error of each against the same closed form, the run time of each, and the
//! largest difference between the host's state and the kernel's.
//!
//! The case: the Ritter dam break (1 m of water onto a dry bed, K = 1; Ritter 1892) across a
//! 2-D channel 20 m long and 20 m/[`ASPECT`] wide (square cells, ny = nx/[`ASPECT`] rows), the dam
//! at x = 10 m across the whole width, walls all round, to t = 1 s (the waves do not reach the
//! ends). Every row is the 1-D problem, so the truth is Ritter's closed form in x; the error is the
//! L1 norm of h − h_Ritter per unit width, Σ |h − h_R| Δx Δy / W (m², as in the 1-D table). The
//! scheme is HLLC with MUSCL-van Leer, cfl 0.45, f64: that of the stability matrix's Ritter
//! rows, whose bound L1 ≤ [`L1_BOUND`] h0 Δx (the first-order behaviour at the dry front and the
//! rarefaction's corners) every run here must meet too. Every row of the channel takes the steps
//! of the 1-D run on the same Δx, so the errors are those of the 1-D table's HLLC van Leer rows
//! (`talus report fv`).
//!
//! The host runs the kernel's face and cell operations over rows in parallel, in the same order
//! per cell, so in f64 its state is bit-identical to the kernel's after every step (the tests in
//! `tests/tests/fv.rs` check it step by step); [`measure`] checks it again at the end of every
//! run it times and reports the largest difference (expected: 0).
//!
//! Timing: the three solvers are run in turn, [`REPEATS`] times each, interleaved (kernel, host 1
//! thread, host 2 threads, kernel, ...) so that a change of the machine's load affects all three
//! alike; the median is reported. The machine is shared: times vary by tens of per cent.

use crate::fv::HostGrid;
use crate::io::plot::{Annotation, Axis, LegendPosition, LineChart, Marker, PALETTE, Series};
use crate::report::common::{format_time, median};
use std::fmt::Write as _;
use std::time::Instant;
use talus_kernel::flow::G;
use talus_kernel::fv::{
    Bc, Boundaries, Cell, Frictionless, Grid, Hllc, Hydrostatic, Model, Muscl, Parts, Physics,
    Scheme, VanLeer, Water, unobserved,
};
use talus_kernel::{Error, exact};

/// Channel length (m).
pub const LENGTH: f64 = 20.0;
/// Length over width of the channel: ny = nx / ASPECT.
pub const ASPECT: usize = 25;
/// End time (s).
pub const T_END: f64 = 1.0;
/// Dam depth (m).
pub const H0: f64 = 1.0;
/// Courant number.
pub const CFL: f64 = 0.45;
/// Dry depth (m).
pub const H_DRY: f64 = 1e-6;
/// The error bound of the stability matrix's Ritter rows, in units of h0 Δx.
pub const L1_BOUND: f64 = 0.5;
/// Timed runs of each solver (interleaved); the median is reported.
pub const REPEATS: usize = 3;

/// The three solvers compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// The kernel's fixed-size `Grid<f64, NX, NY>`, one thread.
    Kernel,
    /// The host's `HostGrid<f64>` on a rayon pool of this many threads.
    Host(usize),
}

impl Solver {
    /// The three of the table, in order.
    pub const ALL: [Solver; 3] = [Solver::Kernel, Solver::Host(1), Solver::Host(2)];

    /// The spelling in the table and the plot's legend.
    pub fn label(self) -> String {
        match self {
            Solver::Kernel => "kernel Grid (fixed size)".to_string(),
            Solver::Host(1) => "host HostGrid, 1 thread".to_string(),
            Solver::Host(n) => format!("host HostGrid, {n} threads"),
        }
    }
}

/// One solver on one resolution.
#[derive(Debug, Clone, PartialEq)]
pub struct KhRow {
    /// Which solver.
    pub solver: Solver,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Steps taken.
    pub steps: usize,
    /// L1 error of h per unit width against Ritter's closed form (m²).
    pub l1: f64,
    /// Largest |Δh|, |Δhu|, |Δhv| against the kernel's final state over every timed run (0 for
    /// the kernel itself).
    pub max_difference: f64,
    /// Whether every cell of every timed run equals the kernel's bit for bit.
    pub bit_identical: bool,
    /// Median wall time of one run (s).
    pub seconds: f64,
}

impl KhRow {
    /// Δx (m).
    pub fn dx(&self) -> f64 {
        LENGTH / self.nx as f64
    }

    /// The L1 error in units of h0 Δx.
    pub fn l1_scaled(&self) -> f64 {
        self.l1 / (H0 * self.dx())
    }
}

/// Ritter's depth at x (m, from the dam) and time t > 0 ([`exact::ritter`]).
pub fn ritter(x: f64, t: f64) -> f64 {
    exact::ritter(G, H0, x, t)
}

/// The model of every run: HLLC, MUSCL-van Leer, water, walls.
type RitterModel = Model<Parts<f64, Hllc, Muscl<VanLeer>, Water, Frictionless, Hydrostatic>>;

fn model() -> Result<RitterModel, Error> {
    Ok(Model::of(
        Scheme::new(Hllc, Muscl(VanLeer), CFL)?,
        Physics::new(G, Water, Frictionless, H_DRY)?,
        Hydrostatic,
        Boundaries::all(Bc::Wall),
    ))
}

/// The kernel's run: steps and the final state, row-major.
fn run_kernel<const NX: usize, const NY: usize>() -> Result<(usize, Vec<Cell<f64>>), Error> {
    let dx = LENGTH / NX as f64;
    let mut g = Box::new(Grid::<f64, NX, NY>::new(dx, dx, [[0.0; NX]; NY])?);
    for j in 0..NY {
        for i in 0..NX / 2 {
            g.set(i, j, Cell::at_rest(H0))?;
        }
    }
    let done = model()?.advance_to(&mut *g, T_END, 100_000, unobserved)?;
    Ok((
        done.steps as usize,
        g.cells().iter().flatten().copied().collect(),
    ))
}

/// The host's run on the current rayon pool: steps and the final state, row-major.
fn run_host(nx: usize, ny: usize) -> Result<(usize, Vec<Cell<f64>>), Error> {
    let dx = LENGTH / nx as f64;
    let mut g = HostGrid::new(nx, ny, dx, dx, vec![0.0; nx * ny])?;
    for j in 0..ny {
        for i in 0..nx / 2 {
            g.set(i, j, Cell::at_rest(H0))?;
        }
    }
    let done = model()?.advance_to(&mut g, T_END, 100_000, unobserved)?;
    Ok((done.steps as usize, g.cells().to_vec()))
}

/// L1 error per unit width of a final state of `nx` × `ny` cells against Ritter at [`T_END`].
pub fn l1_error(nx: usize, ny: usize, cells: &[Cell<f64>]) -> f64 {
    let dx = LENGTH / nx as f64;
    let mut sum = 0.0;
    for (k, c) in cells.iter().enumerate() {
        let x = ((k % nx) as f64 + 0.5) * dx - 0.5 * LENGTH;
        sum += (c.h - ritter(x, T_END)).abs() * dx;
    }
    sum / ny as f64
}

/// The largest |Δh|, |Δhu|, |Δhv| between two states, and whether they are equal bit for bit.
pub fn difference(a: &[Cell<f64>], b: &[Cell<f64>]) -> (f64, bool) {
    if a.len() != b.len() {
        return (f64::INFINITY, false);
    }
    let mut worst = 0.0_f64;
    let mut same = true;
    for (p, q) in a.iter().zip(b) {
        for (x, y) in [(p.h, q.h), (p.hu, q.hu), (p.hv, q.hv)] {
            let d = (x - y).abs();
            worst = if d.is_nan() {
                f64::INFINITY
            } else {
                worst.max(d)
            };
            same &= x.to_bits() == y.to_bits();
        }
    }
    (worst, same)
}

type Run = Result<(usize, Vec<Cell<f64>>), Error>;

/// The three solvers on one resolution: `kernel` runs the kernel's grid of that size.
fn compare(
    nx: usize,
    ny: usize,
    kernel: fn() -> Run,
    pools: &[(usize, rayon::ThreadPool)],
) -> Result<Vec<KhRow>, Error> {
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); Solver::ALL.len()];
    let mut finals: Vec<Option<(usize, Vec<Cell<f64>>)>> = vec![None; Solver::ALL.len()];
    let mut diff = vec![(0.0_f64, true); Solver::ALL.len()];
    for _ in 0..REPEATS {
        for (k, solver) in Solver::ALL.iter().enumerate() {
            let start = Instant::now();
            let out = match solver {
                Solver::Kernel => kernel(),
                Solver::Host(n) => match pools.iter().find(|(m, _)| m == n) {
                    Some((_, pool)) => pool.install(|| run_host(nx, ny)),
                    None => run_host(nx, ny),
                },
            }?;
            times[k].push(start.elapsed().as_secs_f64());
            // Against the kernel's state (the kernel runs first in every round).
            if let Some(Some((_, reference))) = finals.first() {
                let (d, same) = difference(reference, &out.1);
                diff[k] = (diff[k].0.max(d), diff[k].1 && same);
            }
            if finals[k].is_none() {
                finals[k] = Some(out);
            }
        }
    }
    let mut rows = Vec::new();
    for (k, solver) in Solver::ALL.iter().enumerate() {
        let (steps, cells) = finals[k].take().unwrap_or_default();
        rows.push(KhRow {
            solver: *solver,
            nx,
            ny,
            steps,
            l1: l1_error(nx, ny, &cells),
            max_difference: diff[k].0,
            bit_identical: diff[k].1,
            seconds: median(&mut times[k]),
        });
    }
    Ok(rows)
}

/// The comparison on 100 × 4, 200 × 8 and 400 × 16 cells (`quick`: the first two).
pub fn measure(quick: bool) -> Result<Vec<KhRow>, Error> {
    let mut pools = Vec::new();
    for n in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|_| {
                Error::invalid("threads", n as f64, "a thread pool the system can start")
            })?;
        pools.push((n, pool));
    }
    let mut rows = compare(100, 4, run_kernel::<100, 4>, &pools)?;
    rows.extend(compare(200, 8, run_kernel::<200, 8>, &pools)?);
    if !quick {
        rows.extend(compare(400, 16, run_kernel::<400, 16>, &pools)?);
    }
    Ok(rows)
}

/// The section of the report: the table and what it shows.
pub fn render_markdown(rows: &[KhRow], plot: Option<&str>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Kernel against host\n");
    let _ = writeln!(
        s,
        "The Ritter dam break (1 m onto a dry bed, K = 1) across a 2-D channel {LENGTH} m long and \
         {} m wide (square cells, nx/{ASPECT} rows), walls all round, to t = {T_END} s; HLLC, \
         MUSCL-van Leer, cfl {CFL}, f64. The same scheme in the kernel's fixed-size `Grid` (one \
         thread) and in the host's `HostGrid` (rayon, 1 and 2 threads). Error: L1 of h − h_Ritter \
         per unit width, Σ |h − h_R| Δx Δy / W, against Ritter's closed form; bound {L1_BOUND} h0 Δx \
         (the stability matrix's). Time: median of {REPEATS} runs of each, interleaved. Difference: \
         the largest |Δh|, |Δhu|, |Δhv| of the host's final state against the kernel's over every \
         timed run. Each row of the channel is the 1-D problem, stepped with the 2-D time step \
         (the walls' celerity enters each cell's rate), so the errors are near the 1-D table's \
         (hllc van-leer f64, a line with its own time step) but not equal to them.\n",
        LENGTH / ASPECT as f64
    );
    let _ = writeln!(
        s,
        "| solver | cells | steps | L1 error (m²) | L1 / (h0 Δx) | max difference from the kernel | run time | speed-up over the kernel |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in rows {
        let kernel = rows
            .iter()
            .find(|k| k.solver == Solver::Kernel && k.nx == r.nx)
            .map(|k| k.seconds);
        let speedup = match kernel {
            Some(k) if r.solver != Solver::Kernel => format!("{:.2}", k / r.seconds),
            _ => String::new(),
        };
        let difference = match r.solver {
            Solver::Kernel => "–".to_string(),
            _ if r.bit_identical => format!("{:.1e} (bit-identical)", r.max_difference),
            _ => format!("{:.1e}", r.max_difference),
        };
        let _ = writeln!(
            s,
            "| {} | {} × {} | {} | {:.4e} | {:.3} | {} | {} | {} |",
            r.solver.label(),
            r.nx,
            r.ny,
            r.steps,
            r.l1,
            r.l1_scaled(),
            difference,
            format_time(r.seconds),
            speedup
        );
    }
    let all_same = rows.iter().all(|r| r.bit_identical);
    let within = rows.iter().all(|r| r.l1_scaled() <= L1_BOUND);
    let _ = writeln!(
        s,
        "\n{} {}",
        if all_same {
            "Every host run ended bit-identical to the kernel's (max difference 0), on one thread \
             and on two: the host runs the kernel's operations in the same order per cell, only \
             the loops and the storage differ."
        } else {
            "A host run differs from the kernel's: a defect (the host must run the kernel's \
             operations in the same order)."
        },
        if within {
            format!("Every error is within the bound {L1_BOUND} h0 Δx.")
        } else {
            format!("An error exceeds the bound {L1_BOUND} h0 Δx.")
        }
    );
    if let Some(p) = plot {
        let _ = writeln!(s, "\n![L1 error against run time, kernel and host]({p})");
    }
    s
}

/// L1 error against run time, one series per solver, log-log.
pub fn chart(rows: &[KhRow]) -> LineChart {
    let mut chart = LineChart::new(
        "Kernel against host: Ritter dam break across a 2-D channel",
        Axis::new("median run time (s)").log(),
        Axis::new("L1 error of h per unit width (m²)").log(),
    )
    .subtitle(format!(
        "HLLC, MUSCL-van Leer, cfl {CFL}, f64, t = {T_END} s; nx × nx/{ASPECT} cells; the errors \
         are equal to the last bit, the times are not"
    ))
    .legend(LegendPosition::UpperRight);
    let markers = [Marker::Square, Marker::Circle, Marker::Triangle];
    for (k, solver) in Solver::ALL.iter().enumerate() {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.solver == *solver)
            .map(|r| (r.seconds, r.l1))
            .collect();
        chart.push(
            Series::line(solver.label(), points, PALETTE[1 + k])
                .with_marker(markers[k % markers.len()]),
        );
    }
    // Whole decades on the error axis, so that it has labelled ticks.
    let errors = rows.iter().map(|r| r.l1).filter(|e| *e > 0.0);
    let (lo, hi) = errors.fold((f64::INFINITY, 0.0_f64), |(a, b), e| (a.min(e), b.max(e)));
    if hi > 0.0 {
        chart.y = chart.y.range(
            10f64.powf(lo.log10().floor()),
            10f64.powf(hi.log10().ceil()),
        );
    }
    for r in rows.iter().filter(|r| r.solver == Solver::Kernel) {
        chart.annotate(Annotation {
            at: (r.seconds, r.l1),
            text: format!("{} × {}", r.nx, r.ny),
            offset: (-30, 12),
            color: PALETTE[0],
            marker: Marker::None,
        });
    }
    chart
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernel and the host (1 and 2 threads) agree to the last bit, so their errors are equal;
    /// each is within the bound of the closed form, and the error falls under refinement (the L1
    /// order of MUSCL on Ritter is about 1: at least 0.8 between 100 and 200 cells).
    #[test]
    fn kernel_and_host_agree_to_the_bit_and_meet_ritters_bound() {
        let rows = measure(true).unwrap();
        assert_eq!(rows.len(), 6);
        for r in &rows {
            assert!(r.bit_identical, "{r:?}");
            assert_eq!(r.max_difference, 0.0, "{r:?}");
            assert!(r.l1_scaled() <= L1_BOUND, "{r:?}");
            assert!(r.l1 > 0.0 && r.steps > 0, "{r:?}");
            let kernel = rows
                .iter()
                .find(|k| k.solver == Solver::Kernel && k.nx == r.nx)
                .unwrap();
            assert_eq!(r.l1, kernel.l1);
            assert_eq!(r.steps, kernel.steps);
        }
        let l1 = |nx| rows.iter().find(|r| r.nx == nx).unwrap().l1;
        let order = (l1(100) / l1(200)).log2();
        assert!(order > 0.8, "order {order}");
        let md = render_markdown(&rows, Some("k.png"));
        assert!(md.contains("bit-identical to the kernel's"), "{md}");
        assert!(md.contains("within the bound"), "{md}");
    }

    /// The error measure against a known perturbation: Ritter's own depths plus 1e-3 m on every
    /// wet cell of a 100 × 4 grid have an L1 error per unit width of 1e-3 m × the wet length.
    #[test]
    fn the_error_measure_sees_a_known_perturbation() {
        let (nx, ny) = (100, 4);
        let dx = LENGTH / nx as f64;
        let mut wet = 0.0;
        let cells: Vec<Cell<f64>> = (0..nx * ny)
            .map(|k| {
                let x = ((k % nx) as f64 + 0.5) * dx - 0.5 * LENGTH;
                let h = ritter(x, T_END);
                let dh = if h > 0.0 { 1e-3 } else { 0.0 };
                if k < nx && h > 0.0 {
                    wet += dx;
                }
                Cell::at_rest(h + dh)
            })
            .collect();
        let e = l1_error(nx, ny, &cells);
        assert!((e - 1e-3 * wet).abs() < 1e-12, "{e} vs {}", 1e-3 * wet);
        let (d, same) = difference(&cells, &cells);
        assert!(same && d == 0.0);
        let mut other = cells.clone();
        other[5].hu = 1e-9;
        let (d, same) = difference(&cells, &other);
        assert!(!same && d == 1e-9);
    }
}
