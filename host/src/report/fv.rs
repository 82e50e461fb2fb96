//! Error against run time of the 2-D step (`talus report fv`): the Ritter dam break (K = 1, dry
//! bed; Ritter 1892, the closed form) with every flux and reconstruction, at four resolutions, in
//! the kernel's fixed-size grid in f64 and f32.
//!
//! The error is the L1 norm of h − h_Ritter at t = 1 s over the 20 m channel (m²), the run time
//! the median of three runs of the whole integration (one thread). The dam is 1 m deep at the
//! channel's middle; walls at both ends, which the waves do not reach by t = 1 s.
//!
//! The dispersive family ([`measure_dispersive`]): the water solitary wave of eq. (66) (K = 1,
//! A = 0.2 h0, h0 = 1 m) carried 8 s along an 80 m channel by the hydrostatic step and by the
//! Boussinesq step with α = 4 and α = 3, at three resolutions. Each Boussinesq run is measured
//! against eq. (66) with its own α (for α = 3 the exact Serre-Green-Naghdi wave); the hydrostatic
//! run, which has no solitary wave, against the α = 3 one, the physical wave.

use crate::fv::any::AnyDispersion;
use crate::io::plot::{Axis, LegendPosition, Line, LineChart, Marker, PALETTE, Series};
use crate::report::common::format_time;
use std::time::Instant;
use talus_kernel::exact;
use talus_kernel::flow::G;
use talus_kernel::fv::{
    Bc, Boundaries, Boussinesq, Cell, FirstOrder, Frictionless, Grid, Hll, Hllc, Hydrostatic,
    Minmod, Model, Muscl, NhScratch, Physics, Reconstruction, Riemann, Scheme, Superbee, VanLeer,
    Water, unobserved,
};
use talus_kernel::{Error, Real};

/// One measured configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct FvRow {
    /// "hll" or "hllc".
    pub flux: &'static str,
    /// "first-order", "minmod", "van-leer" or "superbee".
    pub reconstruction: &'static str,
    /// "f64" or "f32".
    pub scalar: &'static str,
    /// Cells.
    pub nx: usize,
    /// Steps taken.
    pub steps: usize,
    /// L1 error of h at t = 1 s (m²).
    pub l1: f64,
    /// Median wall time of the run (s).
    pub seconds: f64,
}

fn run<T: Real, R: Riemann<T>, Rc: Reconstruction<T>, const NX: usize>(
    riemann: R,
    recon: Rc,
) -> Result<(usize, f64), Error> {
    let dx = 20.0 / NX as f64;
    let mut g = Box::new(Grid::<T, NX, 1>::new(
        T::from_f64(dx),
        T::from_f64(dx),
        [[T::ZERO; NX]; 1],
    )?);
    for i in 0..NX / 2 {
        g.set(i, 0, Cell::at_rest(T::ONE))?;
    }
    let phys = Physics::new(T::from_f64(G), Water, Frictionless, T::from_f64(1e-6))?;
    let scheme = Scheme::new(riemann, recon, T::from_f64(0.45))?;
    let model = Model::of(scheme, phys, Hydrostatic, Boundaries::all(Bc::Wall));
    let done = model.advance_to(&mut *g, T::ONE, 100_000, unobserved)?;
    let (t, steps) = (done.t, done.steps as usize);
    let l1 = g.cells()[0]
        .iter()
        .enumerate()
        .map(|(i, c)| {
            (c.h.to_f64() - exact::ritter(G, 1.0, (i as f64 + 0.5) * dx - 10.0, t.to_f64())).abs()
                * dx
        })
        .sum();
    Ok((steps, l1))
}

fn timed<F: Fn() -> Result<(usize, f64), Error>>(f: F) -> Result<(usize, f64, f64), Error> {
    let mut times = Vec::new();
    let mut out = (0, 0.0);
    for _ in 0..3 {
        let start = Instant::now();
        out = f()?;
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    Ok((out.0, out.1, times[1]))
}

macro_rules! sizes {
    ($rows:ident, $t:ty, $scalar:expr, $flux:expr, $fname:expr, $recon:expr, $rname:expr, $quick:expr) => {
        let mut push = |nx: usize, r: Result<(usize, f64, f64), Error>| -> Result<(), Error> {
            let (steps, l1, seconds) = r?;
            $rows.push(FvRow {
                flux: $fname,
                reconstruction: $rname,
                scalar: $scalar,
                nx,
                steps,
                l1,
                seconds,
            });
            Ok(())
        };
        push(100, timed(|| run::<$t, _, _, 100>($flux, $recon)))?;
        push(200, timed(|| run::<$t, _, _, 200>($flux, $recon)))?;
        if !$quick {
            push(400, timed(|| run::<$t, _, _, 400>($flux, $recon)))?;
            push(800, timed(|| run::<$t, _, _, 800>($flux, $recon)))?;
        }
    };
}

macro_rules! recons {
    ($rows:ident, $t:ty, $scalar:expr, $flux:expr, $fname:expr, $quick:expr) => {
        sizes!(
            $rows,
            $t,
            $scalar,
            $flux,
            $fname,
            FirstOrder,
            "first-order",
            $quick
        );
        sizes!(
            $rows,
            $t,
            $scalar,
            $flux,
            $fname,
            Muscl(Minmod),
            "minmod",
            $quick
        );
        sizes!(
            $rows,
            $t,
            $scalar,
            $flux,
            $fname,
            Muscl(VanLeer),
            "van-leer",
            $quick
        );
        sizes!(
            $rows,
            $t,
            $scalar,
            $flux,
            $fname,
            Muscl(Superbee),
            "superbee",
            $quick
        );
    };
}

/// Every configuration; `quick` keeps the two coarse grids only.
pub fn measure(quick: bool) -> Result<Vec<FvRow>, Error> {
    let mut rows = Vec::new();
    recons!(rows, f64, "f64", Hll, "hll", quick);
    recons!(rows, f64, "f64", Hllc, "hllc", quick);
    recons!(rows, f32, "f32", Hllc, "hllc", quick);
    Ok(rows)
}

/// One run of the dispersive family.
#[derive(Debug, Clone, PartialEq)]
pub struct NhRow {
    /// "hydrostatic", "boussinesq α = 4" or "boussinesq α = 3".
    pub model: &'static str,
    /// The α of the eq. (66) wave the error is measured against.
    pub truth_alpha: f64,
    /// Cells.
    pub nx: usize,
    /// Steps taken.
    pub steps: usize,
    /// L∞ error of h at t = 8 s (m).
    pub linf: f64,
    /// Median wall time of the run (s).
    pub seconds: f64,
}

/// The solitary wave's amplitude over h0 = 1 m, its crest's start (m) and the run's end (s).
const NH_AMPLITUDE: f64 = 0.2;
const NH_START: f64 = 20.0;
const NH_T_END: f64 = 8.0;
const NH_LENGTH: f64 = 80.0;

/// h of eq. (66) (K = 1, h0 = 1 m) for dispersion `alpha`, crest at `xc` (m).
fn solitary_h(x: f64, xc: f64, alpha: f64) -> f64 {
    let f0 = (1.0 + NH_AMPLITUDE).sqrt();
    exact::solitary(
        f0,
        1.0,
        alpha,
        (x - xc).abs() / exact::solitary_length_scale(f0),
    )
}

fn run_solitary<const NX: usize>(
    alpha: Option<f64>,
    truth_alpha: f64,
) -> Result<(usize, f64), Error> {
    let dx = NH_LENGTH / NX as f64;
    let c = (G * (1.0 + NH_AMPLITUDE)).sqrt();
    let mut g: Box<Grid<f64, NX, 1, NhScratch<f64, NX, 1>>> = Box::new(Grid::blank());
    g.reset(dx, dx, &[[0.0; NX]; 1])?;
    for i in 0..NX {
        let x = (i as f64 + 0.5) * dx;
        let h = solitary_h(x, NH_START, truth_alpha);
        g.set(
            i,
            0,
            Cell {
                h,
                hu: c * (h - 1.0),
                hv: 0.0,
            },
        )?;
    }
    let phys = Physics::new(G, Water, Frictionless, 1e-4)?;
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45)?;
    let disp = match alpha {
        Some(a) => AnyDispersion::Boussinesq(Boussinesq::new(a)?.with_sweeps(1)?),
        None => AnyDispersion::Hydrostatic,
    };
    let model = Model::of(scheme, phys, disp, Boundaries::all(Bc::Wall));
    let done = model.advance_to(&mut *g, NH_T_END, 100_000, unobserved)?;
    let (t, steps) = (done.t, done.steps as usize);
    let xc = NH_START + c * t;
    let linf = g.cells()[0]
        .iter()
        .enumerate()
        .map(|(i, cell)| (cell.h - solitary_h((i as f64 + 0.5) * dx, xc, truth_alpha)).abs())
        .fold(0.0, f64::max);
    Ok((steps, linf))
}

/// The dispersive family: hydrostatic, α = 4 and α = 3 on 400, 800 and 1600 cells (`quick`:
/// the two coarse grids).
pub fn measure_dispersive(quick: bool) -> Result<Vec<NhRow>, Error> {
    let mut rows = Vec::new();
    let models: [(&'static str, Option<f64>, f64); 3] = [
        ("hydrostatic", None, 3.0),
        ("boussinesq α = 4", Some(4.0), 4.0),
        ("boussinesq α = 3", Some(3.0), 3.0),
    ];
    for (model, alpha, truth_alpha) in models {
        let mut push = |nx: usize, r: Result<(usize, f64, f64), Error>| -> Result<(), Error> {
            let (steps, linf, seconds) = r?;
            rows.push(NhRow {
                model,
                truth_alpha,
                nx,
                steps,
                linf,
                seconds,
            });
            Ok(())
        };
        push(400, timed(|| run_solitary::<400>(alpha, truth_alpha)))?;
        push(800, timed(|| run_solitary::<800>(alpha, truth_alpha)))?;
        if !quick {
            push(1600, timed(|| run_solitary::<1600>(alpha, truth_alpha)))?;
        }
    }
    Ok(rows)
}

/// The dispersive family's table as markdown (a section of the 2-D step's report).
pub fn render_dispersive(rows: &[NhRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "\n## The dispersive family: a solitary wave\n");
    let _ = writeln!(
        s,
        "The water solitary wave of eq. (66) (K = 1, amplitude {NH_AMPLITUDE} h0, h0 = 1 m), \
         {NH_T_END} s along an {NH_LENGTH} m channel (HLLC, MUSCL-minmod, cfl 0.45, one line sweep: \
         the exact solve in 1-D). L∞ error of h against eq. (66) with the α named (α = 3 is the \
         exact Serre-Green-Naghdi wave; the hydrostatic model has no solitary wave and is measured \
         against the physical, α = 3, one), and the median wall time of three runs.\n"
    );
    let _ = writeln!(
        s,
        "| model | truth | cells | steps | L∞ error (m) | run time | order |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    let mut prev: Option<&NhRow> = None;
    for r in rows {
        let order = match prev {
            Some(p) if p.model == r.model => format!(
                "{:.2}",
                (p.linf / r.linf).log2() / (r.nx as f64 / p.nx as f64).log2()
            ),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "| {} | eq. (66), α = {} | {} | {} | {:.3e} | {} | {} |",
            r.model,
            r.truth_alpha,
            r.nx,
            r.steps,
            r.linf,
            format_time(r.seconds),
            order
        );
        prev = Some(r);
    }
    s
}

/// The observed L1 order between successive resolutions of one configuration.
pub fn orders(rows: &[FvRow]) -> Vec<(String, f64)> {
    rows.windows(2)
        .filter(|w| {
            w[0].flux == w[1].flux
                && w[0].reconstruction == w[1].reconstruction
                && w[0].scalar == w[1].scalar
        })
        .map(|w| {
            (
                format!(
                    "{} {} {} {}→{}",
                    w[0].flux, w[0].reconstruction, w[0].scalar, w[0].nx, w[1].nx
                ),
                (w[0].l1 / w[1].l1).log2() / (w[1].nx as f64 / w[0].nx as f64).log2(),
            )
        })
        .collect()
}

/// The table as markdown.
pub fn render_markdown(rows: &[FvRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "# Error against run time of the 2-D step\n");
    let _ = writeln!(
        s,
        "Written by `talus report fv`. The Ritter dam break (1 m of water onto a dry bed, K = 1) \
         in a 20 m channel to t = 1 s, in the kernel's fixed-size grid (one thread, cfl 0.45): L1 \
         error of h against Ritter's closed form, and the median wall time of three runs. Times \
         vary by ±30 % between runs on a shared machine; the errors are deterministic.\n"
    );
    let _ = writeln!(
        s,
        "| flux | reconstruction | scalar | cells | steps | L1 error (m²) | run time | order |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    let mut prev: Option<&FvRow> = None;
    for r in rows {
        let order = match prev {
            Some(p)
                if p.flux == r.flux
                    && p.reconstruction == r.reconstruction
                    && p.scalar == r.scalar =>
            {
                format!(
                    "{:.2}",
                    (p.l1 / r.l1).log2() / (r.nx as f64 / p.nx as f64).log2()
                )
            }
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.3e} | {} | {} |",
            r.flux,
            r.reconstruction,
            r.scalar,
            r.nx,
            r.steps,
            r.l1,
            format_time(r.seconds),
            order
        );
        prev = Some(r);
    }
    // For each error level, the fastest configuration that reaches it.
    let _ = writeln!(s, "\nFastest configuration reaching an L1 error:\n");
    for target in [5e-2, 2e-2, 1e-2] {
        let best = rows
            .iter()
            .filter(|r| r.l1 <= target)
            .min_by(|a, b| a.seconds.total_cmp(&b.seconds));
        let _ = match best {
            Some(r) => writeln!(
                s,
                "- ≤ {target:e} m²: {} {} {} on {} cells, {} (L1 {:.3e})",
                r.flux,
                r.reconstruction,
                r.scalar,
                r.nx,
                format_time(r.seconds),
                r.l1
            ),
            None => writeln!(s, "- ≤ {target:e} m²: none of these"),
        };
    }
    s
}

/// L1 error against Δx for HLLC in f64, one line per reconstruction, with reference slopes 1
/// and ½ on logarithmic axes.
pub fn convergence_chart(rows: &[FvRow]) -> LineChart {
    let mut chart = LineChart::new(
        "Ritter dam break: L1 error of h at t = 1 s",
        Axis::new("Δx (m)").log(),
        Axis::new("L1 error (m²)").log(),
    )
    .subtitle("HLLC, f64, cfl 0.45; dashed: slopes 1 and 1/2");
    let mut finest = (f64::INFINITY, 0.0);
    for (k, r) in RECONSTRUCTIONS.iter().enumerate() {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|x| x.flux == "hllc" && x.scalar == "f64" && x.reconstruction == *r)
            .map(|x| (20.0 / x.nx as f64, x.l1))
            .collect();
        for &(dx, e) in &points {
            if dx < finest.0 {
                finest = (dx, e);
            }
        }
        chart.push(Series::line(*r, points, PALETTE[(k + 1) % PALETTE.len()]));
    }
    if finest.0.is_finite() {
        let (dx, e) = finest;
        chart.push(Series::reference_slope(
            "slope 1",
            (dx, 0.5 * e),
            8.0 * dx,
            1.0,
            PALETTE[7],
        ));
        chart.push(Series::reference_slope(
            "slope 1/2",
            (dx, 2.0 * e),
            8.0 * dx,
            0.5,
            PALETTE[0],
        ));
    }
    chart
}

/// The reconstructions of the sweep, in table order.
const RECONSTRUCTIONS: [&str; 4] = ["first-order", "minmod", "van-leer", "superbee"];

/// L1 error against run time (the work-precision diagram of the Ritter sweep) on logarithmic
/// axes: one series per flux × reconstruction × scalar (colour: the reconstruction; solid with
/// circles: HLLC f64, dashed with squares: HLL f64, dotted with triangles: HLLC f32), and the
/// reference slope −½: an order-1 scheme in 1-D, whose cost grows like Δx⁻² (cells × steps).
pub fn work_precision_chart(rows: &[FvRow]) -> LineChart {
    let mut chart = LineChart::new(
        "Ritter dam break: L1 error of h against run time",
        Axis::new("median run time (s)").log(),
        Axis::new("L1 error (m²)").log(),
    )
    .subtitle(
        "kernel Grid, one thread, cfl 0.45, t = 1 s, 100 to 800 cells; dashed black: slope −1/2 \
         (order 1 in Δx at a cost ∝ Δx⁻²)",
    );
    let styles: [(&str, &str, Line, Marker); 3] = [
        ("hllc", "f64", Line::Solid, Marker::Circle),
        ("hll", "f64", Line::Dashed, Marker::Square),
        ("hllc", "f32", Line::Dotted, Marker::Triangle),
    ];
    let mut anchor: Option<(f64, f64)> = None;
    for (k, recon) in RECONSTRUCTIONS.iter().enumerate() {
        for (flux, scalar, line, marker) in styles {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.flux == flux && r.scalar == scalar && r.reconstruction == *recon)
                .map(|r| (r.seconds, r.l1))
                .collect();
            if points.is_empty() {
                continue;
            }
            if flux == "hllc" && scalar == "f64" && *recon == "superbee" {
                anchor = points.first().copied();
            }
            chart.push(
                Series::line(format!("{flux} {recon} {scalar}"), points, PALETTE[1 + k])
                    .with_line(line)
                    .with_marker(marker),
            );
        }
    }
    if let Some((t, e)) = anchor {
        chart.push(Series::reference_slope(
            "slope −1/2",
            (t, 0.5 * e),
            64.0 * t,
            -0.5,
            PALETTE[0],
        ));
    }
    // Room on the right for the legend of twelve series: the time axis runs on past the slowest
    // run.
    let times = rows.iter().map(|r| r.seconds).filter(|t| *t > 0.0);
    let (lo, hi) = times.fold((f64::INFINITY, 0.0_f64), |(a, b), t| (a.min(t), b.max(t)));
    if hi > 0.0 {
        chart.x = chart.x.range(lo / 1.5, hi * 40.0);
    }
    chart
}

/// The dispersive family's L∞ error against run time on logarithmic axes, one series per model,
/// and the reference slope −1: order 2 in Δx at a cost ∝ Δx⁻² (the measured step counts grow
/// like 1/Δx).
pub fn dispersive_chart(rows: &[NhRow]) -> LineChart {
    let mut chart = LineChart::new(
        "Solitary wave of eq. (66): L∞ error of h against run time",
        Axis::new("median run time (s)").log(),
        Axis::new("L∞ error of h (m)").log(),
    )
    .subtitle(format!(
        "A = {NH_AMPLITUDE} h0, {NH_T_END} s along {NH_LENGTH} m, 400 to 1600 cells; against \
         eq. (66) with its α (hydrostatic: α = 3)"
    ))
    .subtitle("dashed black: slope −1 (order 2 in Δx at a cost ∝ Δx⁻²)")
    .legend(LegendPosition::LowerLeft);
    let mut anchor: Option<(f64, f64)> = None;
    let mut model = None;
    let mut k = 0;
    for r in rows {
        if model != Some(r.model) {
            model = Some(r.model);
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter(|x| x.model == r.model)
                .map(|x| (x.seconds, x.linf))
                .collect();
            if r.model == "boussinesq α = 3" {
                anchor = points.first().copied();
            }
            let markers = [Marker::Square, Marker::Circle, Marker::Triangle];
            chart.push(Series::line(r.model, points, PALETTE[1 + k]).with_marker(markers[k % 3]));
            k += 1;
        }
    }
    if let Some((t, e)) = anchor {
        chart.push(Series::reference_slope(
            "slope −1",
            (t, 0.5 * e),
            16.0 * t,
            -1.0,
            PALETTE[0],
        ));
    }
    chart
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The errors fall under refinement for every configuration, and second order beats first
    /// order at equal resolution; f32 stays within 1e-5 m² of f64 (the errors are ~1e-2).
    #[test]
    fn errors_fall_and_muscl_beats_first_order() {
        let rows = measure(true).unwrap();
        for (name, p) in orders(&rows) {
            assert!(p > 0.4, "{name}: order {p}");
        }
        let find = |f: &str, r: &str, sc: &str, nx: usize| {
            rows.iter()
                .find(|x| x.flux == f && x.reconstruction == r && x.scalar == sc && x.nx == nx)
                .unwrap()
                .l1
        };
        assert!(
            find("hllc", "van-leer", "f64", 200) < 0.5 * find("hllc", "first-order", "f64", 200)
        );
        assert!(
            (find("hllc", "minmod", "f32", 200) - find("hllc", "minmod", "f64", 200)).abs() < 1e-5
        );
        assert!(render_markdown(&rows).contains("| order |"));
    }

    /// The Boussinesq runs converge to their own eq. (66) wave (the nh tests measure order 2 on
    /// the finer grids; here at least 1.5 between 400 and 800 cells), while the hydrostatic run
    /// stays far from the physical wave: its error does not fall below a tenth of the amplitude.
    #[test]
    fn dispersive_family_converges_and_hydrostatic_does_not() {
        let rows = measure_dispersive(true).unwrap();
        let get = |m: &str, nx: usize| {
            rows.iter()
                .find(|r| r.model == m && r.nx == nx)
                .unwrap()
                .linf
        };
        for m in ["boussinesq α = 4", "boussinesq α = 3"] {
            let order = (get(m, 400) / get(m, 800)).log2();
            assert!(order > 1.5, "{m}: order {order}");
            assert!(get(m, 800) < 0.05 * NH_AMPLITUDE, "{m}");
        }
        assert!(get("hydrostatic", 800) > 0.1 * NH_AMPLITUDE);
        assert!(render_dispersive(&rows).contains("| model |"));
    }
}
