//! The nonhydrostatic (Boussinesq-type) step against truths that do not come from it: the linear
//! dispersion relation ω² = K g h k² / (1 + K h² k²/α) of the model (`talus_kernel::fv::nh`),
//! the exact solitary wave of Serre-Green-Naghdi (K = 1, α = 3), and the granular solitary waves
//! of eq. (66) (`talus_kernel::exact::solitary`), and, for the bed terms, the steady transcritical
//! flow over the Sivakumaran hump of eqs. (74)-(75) (`talus_kernel::steady::hump`, an ODE
//! integrated by shooting: no code shared with the finite-volume step).
//!
//! All runs are 1-D: the kernel grid with NY = 1 (one x-line, so that one sweep is the exact
//! solve), walls at both ends, no friction, HLLC with MUSCL. Every test prints what it measured
//! (`--nocapture`) before it asserts.

#![allow(clippy::unwrap_used)]

use std::ops::ControlFlow;
use talus_host::fv::any::AnyDispersion;
use talus_kernel::bed::{Bed, GaussianHump};
use talus_kernel::exact;
use talus_kernel::flow::G;
use talus_kernel::flow::{SIVAKUMARAN_Q, SteadyFlow};
use talus_kernel::fv::{
    Bc, Boundaries, Boussinesq, Cell, ConstantK, EarthPressureLaw, Frictionless, Grid, Hllc,
    Hydrograph, Minmod, Model, Muscl, NhScratch, Physics, Scheme, StepReport, Stop, Water,
    unobserved,
};
use talus_kernel::ode::DormandPrince;
use talus_kernel::steady::{HumpPoint, HumpProblem, Shooting};
use talus_tests::loglog_slope;

const H0: f64 = 1.0;
/// The y spacing of the 1-D runs: so large that the y faces (walls, no flow) add nothing to the
/// Courant number.
const DY: f64 = 1e3;

/// Runs a 1-D channel of NX cells of size `dx` from the state `init(x) = (h, hu)` to `t_end`,
/// hydrostatic (`alpha` = None) or with the Boussinesq correction of α, calling `observe` with
/// the time and the state after every step. Runs in a thread with a large stack (the grid is a
/// stack array).
fn run<const NX: usize, E>(
    dx: f64,
    earth: E,
    alpha: Option<f64>,
    init: impl Fn(f64) -> (f64, f64) + Send + 'static,
    t_end: f64,
    mut observe: impl FnMut(f64, &[Cell<f64>]) + Send + 'static,
) -> (Vec<Cell<f64>>, f64)
where
    E: EarthPressureLaw<f64> + Send + 'static,
{
    std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(move || {
            let mut grid: Box<Grid<f64, NX, 1, NhScratch<f64, NX, 1>>> = Box::new(Grid::blank());
            grid.reset(dx, DY, &[[0.0; NX]; 1]).unwrap();
            for i in 0..NX {
                let (h, hu) = init((i as f64 + 0.5) * dx);
                grid.set(i, 0, Cell { h, hu, hv: 0.0 }).unwrap();
            }
            let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
            let phys = Physics::new(G, earth, Frictionless, 1e-4).unwrap();
            let disp = match alpha {
                Some(a) => {
                    AnyDispersion::Boussinesq(Boussinesq::new(a).unwrap().with_sweeps(1).unwrap())
                }
                None => AnyDispersion::Hydrostatic,
            };
            let model = Model::of(scheme, phys, disp, Boundaries::all(Bc::Wall));
            let mut worst = 0.0_f64;
            let watch = |g: &Grid<f64, NX, 1, NhScratch<f64, NX, 1>>, _: &StepReport<f64>| {
                worst = worst.max(g.nh().residual());
                observe(g.time(), &g.cells()[0]);
                ControlFlow::Continue(())
            };
            let done = model
                .advance_to(&mut *grid, t_end, 1_000_000, watch)
                .unwrap();
            assert_eq!(done.stop, Stop::Reached, "step budget");
            (grid.cells()[0].to_vec(), worst)
        })
        .unwrap()
        .join()
        .unwrap()
}

/// The period of the dispersion relation ω² = K g h k² / (1 + K h² k²/α) (s); α = ∞ is the
/// hydrostatic one.
fn period(k_earth: f64, alpha: f64, kh: f64) -> f64 {
    let k = kh / H0;
    let w2 = k_earth * G * H0 * k * k / (1.0 + k_earth * H0 * H0 * k * k / alpha);
    2.0 * std::f64::consts::PI / w2.sqrt()
}

/// The measured period of a standing wave η = A cos(k x) in a walled channel of one wavelength
/// (NX cells), from the zero crossings of its mode amplitude Σ η_i cos(k x_i) over about three
/// periods.
fn measured_period<const NX: usize>(k_earth: f64, alpha: Option<f64>, kh: f64) -> f64 {
    let k = kh / H0;
    let len = 2.0 * std::f64::consts::PI / k;
    let dx = len / NX as f64;
    let amp = 1e-3 * H0;
    let t_end = 3.3 * period(k_earth, alpha.unwrap_or(f64::INFINITY), kh);
    let crossings = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let cr = crossings.clone();
    let mut last: Option<(f64, f64)> = Some((0.0, amp * NX as f64 / 2.0));
    run::<NX, _>(
        dx,
        ConstantK::new(k_earth).unwrap(),
        alpha,
        move |x| (H0 + amp * (k * x).cos(), 0.0),
        t_end,
        move |t, cells| {
            let a: f64 = cells
                .iter()
                .enumerate()
                .map(|(i, c)| (c.h - H0) * (k * (i as f64 + 0.5) * dx).cos())
                .sum();
            if let Some((t0, a0)) = last
                && a0 * a < 0.0
            {
                cr.lock().unwrap().push(t0 + (t - t0) * a0 / (a0 - a));
            }
            last = Some((t, a));
        },
    );
    let c = crossings.lock().unwrap();
    assert!(c.len() >= 3, "crossings {c:?}");
    2.0 * (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64
}

#[test]
fn linear_dispersion_relation() {
    let mut worst = 0.0_f64;
    for &k_earth in &[1.0, 5.0 / 3.0] {
        for &alpha in &[3.0, 4.0] {
            for &kh in &[0.5, 1.0, 2.0] {
                let t = measured_period::<200>(k_earth, Some(alpha), kh);
                let te = period(k_earth, alpha, kh);
                let err = (t - te) / te;
                println!(
                    "K {k_earth:.3} alpha {alpha} kh {kh}: period {t:.5} s, relation {te:.5} s, \
                     error {err:+.2e}"
                );
                worst = worst.max(err.abs());
            }
        }
    }
    // Hydrostatic at kh = 2: far from the dispersive period, close to its own.
    let th = measured_period::<200>(1.0, None, 2.0);
    let (te, th_e) = (period(1.0, 3.0, 2.0), period(1.0, f64::INFINITY, 2.0));
    println!(
        "hydrostatic kh 2: period {th:.5} s, dispersive relation {te:.5} s, hydrostatic {th_e:.5} s"
    );
    println!("worst relative period error (dispersive) {worst:.2e}");
    assert!(worst < 0.01, "{worst}");
    assert!((th - te).abs() / te > 0.3);
    assert!((th - th_e).abs() / th_e < 0.01);
}

/// L∞ and L1 errors of the depth against `exact(x)` (m), and the crest speed (m/s) from a
/// least-squares line through the crest positions (parabola through the highest three cells)
/// over the second half of the run.
#[derive(Debug, Clone, Copy)]
struct WaveRun {
    linf: f64,
    l1: f64,
    speed: f64,
    residual: f64,
}

fn crest(cells: &[Cell<f64>], dx: f64) -> f64 {
    let (m, _) = cells.iter().enumerate().fold(
        (0, f64::MIN),
        |b, (i, c)| if c.h > b.1 { (i, c.h) } else { b },
    );
    let m = m.clamp(1, cells.len() - 2);
    let (a, b, c) = (cells[m - 1].h, cells[m].h, cells[m + 1].h);
    let off = 0.5 * (a - c) / (a - 2.0 * b + c);
    (m as f64 + 0.5 + off) * dx
}

/// A solitary wave of depth profile `depth(ξ)` (ξ = x − x_crest, m) and speed c, started at x0,
/// run to t_end in a channel of length `len`, hydrostatic K and α as given.
#[allow(clippy::too_many_arguments)] // the wave's profile, parameters, speed and start; the run's
fn solitary<const NX: usize>(
    len: f64,
    k_earth: f64,
    alpha: f64,
    depth: fn(f64, [f64; 3]) -> f64,
    params: [f64; 3],
    c: f64,
    x0: f64,
    t_end: f64,
) -> WaveRun {
    let dx = len / NX as f64;
    let crests = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let cr = crests.clone();
    let (cells, residual) = run::<NX, _>(
        dx,
        ConstantK::new(k_earth).unwrap(),
        Some(alpha),
        move |x| {
            let h = depth(x - x0, params);
            (h, exact::travelling_wave_discharge(c, H0, h / H0))
        },
        t_end,
        move |t, cells| {
            if t > 0.5 * t_end {
                cr.lock().unwrap().push((t, crest(cells, dx)));
            }
        },
    );
    let (mut linf, mut l1) = (0.0_f64, 0.0);
    for (i, cl) in cells.iter().enumerate() {
        let x = (i as f64 + 0.5) * dx;
        let e = (cl.h - depth(x - x0 - c * t_end, params)).abs();
        linf = linf.max(e);
        l1 += e * dx;
    }
    let p = crests.lock().unwrap();
    let n = p.len() as f64;
    let (st, sx) = p.iter().fold((0.0, 0.0), |a, &(t, x)| (a.0 + t, a.1 + x));
    let (mt, mx) = (st / n, sx / n);
    let (num, den) = p.iter().fold((0.0, 0.0), |a, &(t, x)| {
        (a.0 + (t - mt) * (x - mx), a.1 + (t - mt) * (t - mt))
    });
    WaveRun {
        linf,
        l1,
        speed: num / den,
        residual,
    }
}

/// Serre-Green-Naghdi: η = A sech²(κ ξ), κ² = 3A/(4 h0² (h0 + A)); params = [A, κ, _].
fn sgn_depth(xi: f64, [a, kappa, _]: [f64; 3]) -> f64 {
    H0 + a / (kappa * xi).cosh().powi(2)
}

#[test]
fn sgn_solitary_wave_converges_at_second_order() {
    // The K = 1, α = 3 case of eq. (66) is this wave (checked here on the closed forms).
    let a = 0.2 * H0;
    let kappa = (3.0 * a / (4.0 * H0 * H0 * (H0 + a))).sqrt();
    let c = (G * (H0 + a)).sqrt();
    let f0 = c / (G * H0).sqrt();
    let x0 = exact::solitary_length_scale(f0) * H0;
    for i in 0..40 {
        let xi = i as f64 * 0.25;
        let y66 = exact::solitary(f0, 1.0, 3.0, xi / x0);
        assert!((y66 * H0 - sgn_depth(xi, [a, kappa, 0.0])).abs() < 1e-12);
    }
    let _ = Water;
    let (len, xs, t_end) = (80.0, 20.0, 8.0);
    let p = [a, kappa, 0.0];
    let runs = [
        solitary::<400>(len, 1.0, 3.0, sgn_depth, p, c, xs, t_end),
        solitary::<800>(len, 1.0, 3.0, sgn_depth, p, c, xs, t_end),
        solitary::<1600>(len, 1.0, 3.0, sgn_depth, p, c, xs, t_end),
    ];
    let dxs = [len / 400.0, len / 800.0, len / 1600.0];
    for (r, dx) in runs.iter().zip(dxs) {
        println!(
            "SGN dx {dx:.3}: Linf {:.3e} m, L1 {:.3e} m², speed {:.5} m/s (c {c:.5}), \
             residual {:.1e}",
            r.linf, r.l1, r.speed, r.residual
        );
    }
    let linf: Vec<f64> = runs.iter().map(|r| r.linf).collect();
    let l1: Vec<f64> = runs.iter().map(|r| r.l1).collect();
    let (o_inf, o_1) = (loglog_slope(&dxs, &linf), loglog_slope(&dxs, &l1));
    println!("observed order: Linf {o_inf:.2}, L1 {o_1:.2}");
    assert!(o_inf >= 1.6 && o_1 >= 1.6, "{o_inf} {o_1}");
    let fine = runs[2];
    assert!((fine.speed - c).abs() / c < 0.01);
    assert!(fine.linf < 0.05 * a);
}

/// Eq. (66): y = h/h0 against χ = x/x0; params = [F0, K, α].
fn granular_depth(xi: f64, [f0, k, alpha]: [f64; 3]) -> f64 {
    let x0 = exact::solitary_length_scale(f0) * H0;
    H0 * exact::solitary(f0, k, alpha, xi.abs() / x0)
}

#[test]
fn granular_solitary_waves_of_66_keep_speed_and_shape() {
    let k: f64 = 5.0 / 3.0; // eq. (68) with φ = 30°
    let y_max: f64 = 1.2;
    let f0 = (y_max * k).sqrt();
    let c = f0 * (G * H0).sqrt();
    for &alpha in &[3.0, 4.0] {
        let r = solitary::<1600>(80.0, k, alpha, granular_depth, [f0, k, alpha], c, 20.0, 8.0);
        let amp = (y_max - 1.0) * H0;
        println!(
            "eq. (66) K {k:.4} alpha {alpha}: F0 {f0:.4}, c {c:.4} m/s, measured speed {:.4} m/s \
             ({:+.2e}), Linf {:.3e} m ({:.2e} of A), residual {:.1e}",
            r.speed,
            (r.speed - c) / c,
            r.linf,
            r.linf / amp,
            r.residual
        );
        assert!((r.speed - c).abs() / c < 0.01);
        assert!(r.linf < 0.05 * amp);
    }
}

/// The momentum rate d(hu)/dt (m²/s²) of the 1-D step, hydrostatic or with α, on the steady
/// Boussinesq profile of the Sivakumaran hump (eqs. 74-75, K = 1, α = `alpha_ode`) at NX cells over
/// [−2, 0.6] m: the largest |rate| over the cells with −1.8 m < x < 0.3 m.
///
/// Why that window: the correction's open-boundary condition (a zero-gradient ghost) is not the
/// steady flow's, and its error decays into the domain like e^(−d/ℓ), ℓ = h/√3 the length of
/// L's homogeneous solutions. Upstream the flow is uniform (h_x = 0 on a flat bed at x = −2 m,
/// where D = 0 is exact); downstream, where h ≈ 0.05 m and ℓ ≈ 3 cm, the window ends 10 ℓ
/// before the edge.
fn hump_rate<const NX: usize>(alpha_ode: f64, alpha: Option<f64>) -> f64 {
    let (x_start, x_end) = (-2.0, 0.6);
    let dx = (x_end - x_start) / NX as f64;
    let hump = GaussianHump::<f64>::sivakumaran();
    let flow = SteadyFlow::new(SIVAKUMARAN_Q, G, 1.0, alpha_ode).unwrap();
    let problem = HumpProblem::new(flow, hump, x_start, x_end).unwrap();
    let xs: Vec<f64> = (0..NX).map(|i| x_start + (i as f64 + 0.5) * dx).collect();
    let mut out = vec![HumpPoint::default(); NX];
    let sol = problem
        .solve_boussinesq(
            &DormandPrince::new(1e-12, 1e-14),
            &Shooting::default(),
            &xs,
            &mut out,
        )
        .unwrap();
    let (h0, valid) = (sol.upstream_depth, sol.valid);
    assert!(sol.x_valid > 0.3 && valid == NX, "{} {valid}", sol.x_valid);
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || {
            let mut zb = [[0.0; NX]; 1];
            for (z, &x) in zb[0].iter_mut().zip(xs.iter()) {
                *z = hump.at(x).zb;
            }
            let mut grid: Box<Grid<f64, NX, 1, NhScratch<f64, NX, 1>>> = Box::new(Grid::blank());
            grid.reset(dx, DY, &zb).unwrap();
            for (i, p) in out.iter().enumerate().take(valid) {
                let hu = SIVAKUMARAN_Q;
                grid.set(
                    i,
                    0,
                    Cell {
                        h: p.h,
                        hu,
                        hv: 0.0,
                    },
                )
                .unwrap();
            }
            let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
            let phys = Physics::new(G, Water, Frictionless, 1e-4).unwrap();
            let bcs = Boundaries {
                west: Bc::Inflow(Hydrograph::constant(SIVAKUMARAN_Q, h0).unwrap()),
                east: Bc::Open,
                south: Bc::Wall,
                north: Bc::Wall,
            };
            let dt = 1e-7;
            let before = grid.cells()[0];
            let disp = match alpha {
                Some(a) => {
                    AnyDispersion::Boussinesq(Boussinesq::new(a).unwrap().with_sweeps(1).unwrap())
                }
                None => AnyDispersion::Hydrostatic,
            };
            let r = Model::of(scheme, phys, disp, bcs)
                .step(&mut *grid, dt)
                .unwrap();
            assert_eq!(r.dt, dt);
            let mut worst = 0.0_f64;
            for (i, (c0, c1)) in before.iter().zip(grid.cells()[0].iter()).enumerate() {
                let x = xs[i];
                if i < valid && x > -1.8 && x < 0.3 {
                    worst = worst.max(((c1.hu - c0.hu) / dt).abs());
                }
            }
            worst
        })
        .unwrap()
        .join()
        .unwrap()
}

#[test]
fn steady_flow_over_a_hump_is_steady_with_the_bed_terms() {
    // The paper's steady profile is a steady state of the Boussinesq step up to its truncation
    // error, and not of the hydrostatic step.
    let dxs = [2.6 / 130.0, 2.6 / 260.0, 2.6 / 520.0];
    for alpha in [3.0, 4.0] {
        let nh = [
            hump_rate::<130>(alpha, Some(alpha)),
            hump_rate::<260>(alpha, Some(alpha)),
            hump_rate::<520>(alpha, Some(alpha)),
        ];
        let sv = [
            hump_rate::<130>(alpha, None),
            hump_rate::<260>(alpha, None),
            hump_rate::<520>(alpha, None),
        ];
        for ((dx, a), b) in dxs.iter().zip(nh).zip(sv) {
            println!(
                "hump alpha {alpha} dx {dx:.4} m: max |d(hu)/dt| Boussinesq {a:.3e}, \
                 hydrostatic {b:.3e} m²/s²"
            );
        }
        let order = loglog_slope(&dxs, &nh);
        println!("alpha {alpha}: observed order of the Boussinesq steady residual {order:.2}");
        assert!(order >= 1.6, "{order}");
        assert!(sv[2] > 100.0 * nh[2]);
    }
}

/// The period of the standing wave η = A cos(k_x x) cos(k_y y), k_x = k_y = k/√2 (kh = 1), in a
/// walled N × N box of one wavelength each way, with `sweeps` line sweeps per solve: the y-sweeps
/// and the cross terms ∂_x(h³ ∂_y D_y), ∂_y(h³ ∂_x D_x) at work.
fn oblique_period<const N: usize>(sweeps: u32) -> (f64, f64, f64) {
    let k = 1.0 / H0;
    let kx = k / 2f64.sqrt();
    let len = 2.0 * std::f64::consts::PI / kx;
    let d = len / N as f64;
    let amp = 1e-3 * H0;
    let t_end = 3.3 * period(1.0, 3.0, 1.0);
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let mut grid: Box<Grid<f64, N, N, NhScratch<f64, N, N>>> = Box::new(Grid::blank());
            grid.reset(d, d, &[[0.0; N]; N]).unwrap();
            let mode = |i: usize, j: usize| {
                (kx * (i as f64 + 0.5) * d).cos() * (kx * (j as f64 + 0.5) * d).cos()
            };
            for j in 0..N {
                for i in 0..N {
                    grid.set(i, j, Cell::at_rest(H0 + amp * mode(i, j)))
                        .unwrap();
                }
            }
            let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
            let phys = Physics::new(G, Water, Frictionless, 1e-4).unwrap();
            let nh = Boussinesq::new(3.0).unwrap().with_sweeps(sweeps).unwrap();
            let model = Model::of(scheme, phys, nh, Boundaries::all(Bc::Wall));
            let (mut t, mut last, mut crossings) = (0.0, amp, Vec::new());
            let mut residuals = Vec::new();
            let watch = |g: &Grid<f64, N, N, NhScratch<f64, N, N>>, r: &StepReport<f64>| {
                residuals.push(g.nh().residual());
                let a: f64 = (0..N)
                    .flat_map(|j| (0..N).map(move |i| (i, j)))
                    .map(|(i, j)| (g.cells()[j][i].h - H0) * mode(i, j))
                    .sum::<f64>()
                    / (N * N) as f64
                    * 4.0;
                if last * a < 0.0 {
                    crossings.push(t + r.dt * last / (last - a));
                }
                (t, last) = (g.time(), a);
                ControlFlow::Continue(())
            };
            let done = model.advance_to(&mut *grid, t_end, 100_000, watch).unwrap();
            assert_eq!(done.stop, Stop::Reached);
            let s = grid.nh();
            assert!(crossings.len() >= 3, "{crossings:?}");
            let n = crossings.len();
            residuals.sort_by(f64::total_cmp);
            (
                2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as f64,
                residuals[residuals.len() / 2],
                s.worst_residual(),
            )
        })
        .unwrap()
        .join()
        .unwrap()
}

#[test]
fn oblique_standing_wave_in_2d() {
    let te = period(1.0, 3.0, 1.0);
    for sweeps in [2, 4] {
        let (t, median, res) = oblique_period::<48>(sweeps);
        let err = (t - te) / te;
        println!(
            "2-D, kh 1 along the diagonal, {sweeps} sweeps: period {t:.5} s, relation {te:.5} s, \
             error {err:+.2e}, residual of the last solve of each step: median {median:.1e}, \
             worst {res:.1e}"
        );
        assert!(err.abs() < 0.01, "{err}");
    }
}

#[test]
fn dam_breaks_stay_bounded_with_the_correction() {
    // Onto a dry bed (the front is switched off: dry cells and their neighbours are hydrostatic)
    // and onto a wet bed of half the depth (a bore near the breaking limit F_b = 1.3): the run ends, the volume is kept
    // (the correction only changes momenta), the speed stays below Ritter's front speed 2 c0.
    let c0 = (G * H0).sqrt();
    for h_right in [0.0, 0.5 * H0] {
        let dx = 0.05;
        let max_u = std::sync::Arc::new(std::sync::Mutex::new(0.0_f64));
        let mu = max_u.clone();
        let (cells, res) = run::<800, _>(
            dx,
            Water,
            Some(3.0),
            move |x| (if x < 20.0 { H0 } else { h_right }, 0.0),
            4.0,
            move |_, cells| {
                let u = cells
                    .iter()
                    .filter(|c| c.h > 1e-3)
                    .map(|c| (c.hu / c.h).abs())
                    .fold(0.0, f64::max);
                let mut m = mu.lock().unwrap();
                *m = m.max(u);
            },
        );
        let vol: f64 = cells.iter().map(|c| c.h * dx).sum();
        let vol0 = 20.0 * H0 + 20.0 * h_right;
        let u = *max_u.lock().unwrap();
        let h_max = cells.iter().map(|c| c.h).fold(0.0, f64::max);
        println!(
            "dam break onto h = {h_right}: volume error {:.1e}, max |u| {u:.3} m/s (2 c0 = \
             {:.3}), max h at 4 s {h_max:.4} m, worst residual {res:.1e}",
            (vol - vol0) / vol0,
            2.0 * c0
        );
        assert!(((vol - vol0) / vol0).abs() < 1e-12);
        assert!(u < 2.0 * c0);
        assert!(h_max < 1.0001 * H0);
    }
}

/// The bed pressure head (m) of the Boussinesq solve, (g h + p_nh)/g, on the steady profile of
/// the Sivakumaran hump (eqs. 74-75, K = 1, α = 3) at NX cells over [−2, `x_end`] m, with the
/// profile: (x, h, the ODE's bed pressure head of eq. 75, the solve's).
fn hump_bed_pressure<const NX: usize>(x_end: f64) -> Vec<(f64, f64, f64, f64)> {
    let x_start = -2.0;
    let dx = (x_end - x_start) / NX as f64;
    let hump = GaussianHump::<f64>::sivakumaran();
    let flow = SteadyFlow::new(SIVAKUMARAN_Q, G, 1.0, 3.0).unwrap();
    let problem = HumpProblem::new(flow, hump, x_start, x_end).unwrap();
    let xs: Vec<f64> = (0..NX).map(|i| x_start + (i as f64 + 0.5) * dx).collect();
    let mut out = vec![HumpPoint::default(); NX];
    let sol = problem
        .solve_boussinesq(
            &DormandPrince::new(1e-12, 1e-14),
            &Shooting::default(),
            &xs,
            &mut out,
        )
        .unwrap();
    let (h0, valid) = (sol.upstream_depth, sol.valid);
    assert!(valid == NX, "{} {valid}", sol.x_valid);
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || {
            let mut zb = [[0.0; NX]; 1];
            let mut cells = [[Cell::default(); NX]; 1];
            for ((z, c), p) in zb[0].iter_mut().zip(cells[0].iter_mut()).zip(out.iter()) {
                *z = p.zb;
                *c = Cell {
                    h: p.h,
                    hu: SIVAKUMARAN_Q,
                    hv: 0.0,
                };
            }
            let phys = Physics::new(G, Water, Frictionless, 1e-4).unwrap();
            let bcs = Boundaries {
                west: Bc::Inflow(Hydrograph::constant(SIVAKUMARAN_Q, h0).unwrap()),
                east: Bc::Open,
                south: Bc::Wall,
                north: Bc::Wall,
            };
            let nh = Boussinesq::new(3.0).unwrap().with_sweeps(1).unwrap();
            let mut grid: Box<Grid<f64, NX, 1, NhScratch<f64, NX, 1>>> = Box::new(Grid::blank());
            grid.reset(dx, DY, &zb).unwrap();
            for (i, c) in cells[0].iter().enumerate() {
                grid.set(i, 0, *c).unwrap();
            }
            let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
            let model = Model::of(scheme, phys, nh, bcs);
            let r = model.solve_dispersion(&mut *grid).unwrap();
            assert!(r < 1e-12, "{r}");
            let s = grid.nh();
            (0..NX)
                .map(|i| {
                    let c = cells[0][i];
                    let pb = phys.bed_pressure(&c, s.bed_pressure_nh(i)) / G;
                    (out[i].x, c.h, out[i].pb, pb)
                })
                .collect()
        })
        .unwrap()
        .join()
        .unwrap()
}

#[test]
fn bed_pressure_over_the_hump_against_eq_75_and_the_laboratory() {
    // The bed pressure head (g h + p_nh)/g of the solve on the steady profile against the ODE's
    // eq. (75) (second order in dx away from the outflow edge, whose zero-gradient ghost of D is
    // not the flow's) and against Sivakumaran's measured bed pressure (RMS), where the
    // hydrostatic p_b = h is far off over the crest.
    use talus_host::io::data;
    let x_end = 0.8;
    let window = |x: f64| x > -1.8 && x < 0.56;
    let mut errs = Vec::new();
    let dxs = [2.8 / 140.0, 2.8 / 280.0, 2.8 / 560.0];
    let profiles = [
        hump_bed_pressure::<140>(x_end),
        hump_bed_pressure::<280>(x_end),
        hump_bed_pressure::<560>(x_end),
    ];
    for (dx, prof) in dxs.iter().zip(profiles.iter()) {
        let e = prof
            .iter()
            .filter(|p| window(p.0))
            .map(|p| (p.3 - p.2).abs())
            .fold(0.0, f64::max);
        println!("dx {dx:.4} m: max |pb - pb_ode| over -1.8 < x < 0.56 m: {e:.3e} m");
        errs.push(e);
    }
    let order = loglog_slope(&dxs, &errs);
    println!("observed order {order:.2}");
    let fine = &profiles[2];
    let (xs, rest): (Vec<f64>, Vec<_>) = fine
        .iter()
        .filter(|p| window(p.0))
        .map(|p| (p.0, (p.1, p.2, p.3)))
        .unzip();
    let h: Vec<f64> = rest.iter().map(|r| r.0).collect();
    let ode: Vec<f64> = rest.iter().map(|r| r.1).collect();
    let fv: Vec<f64> = rest.iter().map(|r| r.2).collect();
    println!("upstream depth {:.6} m", fine[0].1);
    let lab = data::sivakumaran_pb();
    let (r_fv, n) = data::rms_against(&xs, &fv, &lab);
    let (r_ode, _) = data::rms_against(&xs, &ode, &lab);
    let (r_h, _) = data::rms_against(&xs, &h, &lab);
    println!(
        "RMS against the {n} lab points: solve {r_fv:.4} m, eq. (75) {r_ode:.4} m, hydrostatic h {r_h:.4} m"
    );
    assert_eq!(n, lab.len());
    assert!(errs[2] < 2e-5, "{}", errs[2]);
    assert!(order > 1.8, "{order}");
    assert!(r_fv < 6e-3 && (r_fv - r_ode).abs() < 2e-4, "{r_fv} {r_ode}");
    assert!(r_h > 4.0 * r_fv, "{r_h} {r_fv}");
}

/// A uniform flow near critical (h0 = 0.1 m, q = 0.11197 m²/s: F = 1.13; and h0 = 0.12 m:
/// F = 0.86) on a flat, frictionless 2.8 m channel with a 1 % bump of depth, inflow (h0, q) west,
/// open east, Boussinesq α = 3, 5 s: the bump must not grow (uniform flow is linearly neutral in
/// the continuous model). With the centred a_h of before 2026-12-15 this set-up grew it 50- to
/// 80-fold; with the hyperbolic part's own a_h it decays. Measured: 3.6e-4 m at F = 1.13 and
/// 3.3e-4 m at F = 0.86, from 1.0e-3 m and 1.2e-3 m.
#[test]
fn near_critical_uniform_flow_stays_uniform() {
    const NX: usize = 280;
    let (q, dx) = (SIVAKUMARAN_Q, 0.01);
    for h0 in [0.1, 0.12] {
        let mut grid: Box<Grid<f64, NX, 1, NhScratch<f64, NX, 1>>> = Box::new(Grid::blank());
        grid.reset(dx, dx, &[[0.0; NX]; 1]).unwrap();
        for i in 0..NX {
            let x = (i as f64 - 100.0) / 10.0;
            let h = h0 * (1.0 + 0.01 * (-x * x).exp());
            grid.set(i, 0, Cell { h, hu: q, hv: 0.0 }).unwrap();
        }
        let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45).unwrap();
        let phys = Physics::new(G, Water, Frictionless, 1e-6).unwrap();
        let bcs = Boundaries {
            west: Bc::Inflow(Hydrograph::constant(q, h0).unwrap()),
            east: Bc::Open,
            south: Bc::Wall,
            north: Bc::Wall,
        };
        let nh = Boussinesq::new(3.0).unwrap().with_sweeps(1).unwrap();
        let t_end = 5.0;
        let t = Model::of(scheme, phys, nh, bcs)
            .advance_to(&mut *grid, t_end, 100_000, unobserved)
            .unwrap()
            .t;
        let dev = grid.cells()[0][20..NX - 20]
            .iter()
            .map(|c| (c.h - h0).abs())
            .fold(0.0, f64::max);
        let f = q / h0 / (G * h0).sqrt();
        println!(
            "uniform flow F = {f:.2}: max |h - h0| after 5 s {dev:.2e} m (initial {:.1e} m)",
            0.01 * h0
        );
        assert!(t >= t_end);
        assert!(dev < 0.01 * h0, "F = {f}: the bump grew to {dev} m");
    }
}

/// Runs the canonical `hump-unsteady` scene through the host with `pressure`, and returns the
/// final (x, h + z_b, bed pressure head) of every cell and the worst NH residual.
#[allow(clippy::type_complexity)]
fn hump_unsteady(
    pressure: talus_host::scene::Pressure,
) -> (Vec<(f64, f64, f64)>, Option<f64>, f64) {
    use talus_host::simulate::{Options, simulate};
    let mut sc = talus_host::scene::cases::scene("hump-unsteady").unwrap();
    sc.numerics.pressure = pressure;
    let mut built = sc.build(std::path::Path::new(".")).unwrap();
    let r = simulate(&mut built, &Options::default()).unwrap();
    // Steadiness: how far the probes' depths moved over the last 5 s.
    let last: Vec<_> = r.probes.iter().filter(|p| p.t >= r.t_end - 5.0).collect();
    let mut worst = 0.0_f64;
    for probe in 0..3 {
        let hs: Vec<f64> = last
            .iter()
            .filter(|p| p.probe == probe)
            .map(|p| p.h)
            .collect();
        let spread = hs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - hs.iter().copied().fold(f64::INFINITY, f64::min);
        println!("{pressure:?}: probe {probe} depth spread over the last 5 s {spread:.2e} m");
        worst = worst.max(spread);
    }
    let pb = built.bed_pressure_heads().unwrap();
    let (nx, _) = built.grid.size();
    let dx = built.georef.cellsize;
    let out = built
        .grid
        .cells()
        .iter()
        .zip(built.grid.bed())
        .zip(pb)
        .enumerate()
        .map(|(i, ((c, z), p))| (built.georef.xll + (i as f64 + 0.5) * dx, c.h + z, p))
        .take(nx)
        .collect();
    (out, r.nh_worst_residual, worst)
}

/// The canonical `hump-unsteady` scene from still water (a dam break onto the hump) run 90 s to its
/// steady state through the host, Boussinesq α = 3 and hydrostatic, against the ODE of eqs.
/// (74)-(75) (α = 3, the same q, shooting to the critical crest) and the laboratory's free surface
/// and bed pressure. Measured: max |η − η_ODE| 2.1e-4 m, max |p_b − p_b,ODE| 1.3e-4 m; lab RMS
/// η 2.2 mm, p_b 4.7 mm against the hydrostatic run's 8.8 mm and 23.0 mm.
#[test]
fn unsteady_flow_over_the_hump_reaches_the_odes_steady_state() {
    // The canonical case run to its steady state through the host, Boussinesq α = 3 and
    // hydrostatic, against the ODE of eqs. (74)-(75) (α = 3, same q, shooting to the critical
    // crest) and against the laboratory's free surface and bed pressure.
    use talus_host::io::data;
    use talus_host::scene::Pressure;
    let (b, res, b_spread) = hump_unsteady(Pressure::Boussinesq);
    let (sv, none, s_spread) = hump_unsteady(Pressure::Hydrostatic);
    assert!(none.is_none());
    let xs: Vec<f64> = b.iter().map(|p| p.0).collect();
    let hump = GaussianHump::<f64>::sivakumaran();
    let flow = SteadyFlow::new(SIVAKUMARAN_Q, G, 1.0, 3.0).unwrap();
    let problem = HumpProblem::new(flow, hump, -2.0, 0.8).unwrap();
    let mut ode = vec![HumpPoint::default(); xs.len()];
    problem
        .solve_boussinesq(
            &DormandPrince::new(1e-12, 1e-14),
            &Shooting::default(),
            &xs,
            &mut ode,
        )
        .unwrap();
    // Away from the edges: the inflow's first 0.2 m and the outflow's last 0.25 m.
    let window = |x: f64| x > -1.8 && x < 0.55;
    let (mut e_eta, mut e_pb) = (0.0_f64, 0.0_f64);
    for k in (0..xs.len()).step_by(20) {
        println!(
            "x {:.3}: eta B {:.4} H {:.4} ODE {:.4} (x {:.3}); pb B {:.4} H {:.4} ODE {:.4}",
            xs[k],
            b[k].1,
            sv[k].1,
            ode[k].h + ode[k].zb,
            ode[k].x,
            b[k].2,
            sv[k].2,
            ode[k].pb
        );
    }
    for (p, o) in b.iter().zip(&ode) {
        if window(p.0) {
            e_eta = e_eta.max((p.1 - (o.h + o.zb)).abs());
            e_pb = e_pb.max((p.2 - o.pb).abs());
        }
    }
    let col = |v: &[(f64, f64, f64)], k: usize| -> (Vec<f64>, Vec<f64>) {
        v.iter()
            .filter(|p| window(p.0))
            .map(|p| (p.0, if k == 1 { p.1 } else { p.2 }))
            .unzip()
    };
    let (wx, b_eta) = col(&b, 1);
    let (_, b_pb) = col(&b, 2);
    let (_, s_eta) = col(&sv, 1);
    let (_, s_pb) = col(&sv, 2);
    let (lab_eta, lab_pb) = (data::sivakumaran_eta(), data::sivakumaran_pb());
    let (rb_eta, n_eta) = data::rms_against(&wx, &b_eta, &lab_eta);
    let (rb_pb, n_pb) = data::rms_against(&wx, &b_pb, &lab_pb);
    let (rs_eta, _) = data::rms_against(&wx, &s_eta, &lab_eta);
    let (rs_pb, _) = data::rms_against(&wx, &s_pb, &lab_pb);
    println!(
        "Boussinesq steady state against the ODE over -1.8 < x < 0.55 m: max |eta| error \
         {e_eta:.2e} m, max |pb| error {e_pb:.2e} m; worst NH residual {res:?}"
    );
    println!(
        "RMS against the lab ({n_eta} eta, {n_pb} pb points): Boussinesq eta {rb_eta:.4} m, \
         pb {rb_pb:.4} m; hydrostatic eta {rs_eta:.4} m, pb {rs_pb:.4} m"
    );
    assert!(
        b_spread < 1e-3 && s_spread < 1e-3,
        "not steady: {b_spread} {s_spread}"
    );
    assert!(e_eta < 5e-3 && e_pb < 5e-3, "{e_eta} {e_pb}");
    assert!(rb_eta < 8e-3 && rb_pb < 8e-3, "{rb_eta} {rb_pb}");
    assert!(rs_pb > 2.0 * rb_pb, "{rs_pb} {rb_pb}");
}

/// The canonical solitary scenes through the host's whole run (`talus run`'s code): the crest
/// after t_end is where eq. (66) puts it, x0 + F0 (g h0)^½ t_end, within 2 cells, and keeps its
/// height within 1.5 % of the amplitude (the scenes' Δx = h0/10; the SGN convergence test above
/// measures an L∞ error of 0.85 % of A at that resolution); the volume is conserved to round-off.
#[test]
fn solitary_cases_run_through_the_host() {
    use talus_host::simulate::{Options, simulate};
    for name in ["solitary-water", "solitary-granular"] {
        let scene = talus_host::scene::cases::scene(name).unwrap();
        let mut built = scene.build(std::path::Path::new(".")).unwrap();
        let (x0, h0, f0) = match scene.releases.first() {
            Some(talus_host::scene::Release::Solitary {
                x, depth, froude, ..
            }) => (*x, *depth, *froude),
            other => panic!("{name}: {other:?}"),
        };
        let opts = Options {
            threads: Some(1),
            progress: false,
        };
        let r = simulate(&mut built, &opts).unwrap();
        let cells = built.grid.cells();
        let (k, crest) =
            cells.iter().enumerate().fold(
                (0, 0.0),
                |(k, m), (i, c)| if c.h > m { (i, c.h) } else { (k, m) },
            );
        let dx = built.georef.cellsize;
        let x = built.georef.xll + (k as f64 + 0.5) * dx;
        let expected = x0 + f0 * (9.81 * h0).sqrt() * r.t_end;
        let k_eff = match scene.releases.first() {
            Some(talus_host::scene::Release::Solitary { k, .. }) => *k,
            _ => 1.0,
        };
        let amp = (f0 * f0 - k_eff) / k_eff * h0;
        eprintln!(
            "{name}: crest {crest:.5} m at x = {x:.3} m at t = {} s; eq. (66): {:.5} m at {expected:.3} m; residual {:.1e}",
            r.t_end,
            h0 + amp,
            r.nh_worst_residual.unwrap_or(0.0)
        );
        assert!(
            (x - expected).abs() <= 2.0 * dx,
            "{name}: {x} vs {expected}"
        );
        assert!(
            (crest - h0 - amp).abs() <= 1.5e-2 * amp,
            "{name}: crest {crest}"
        );
        let v0 = r.mass_initial;
        assert!(((r.mass_final - v0) / v0).abs() < 1e-12);
    }
}

/// The steady state of eqs. (74)-(75) holds under the unsteady Boussinesq model: the canonical
/// `hump-unsteady` scene started from the ODE's profile (h, hu = q) and run 20 s keeps its
/// upstream depth within 0.5 mm of the ODE's, while the hydrostatic run moves at least twice as
/// far (to its own, Saint-Venant-like, state). Measured: 0.3434 against 0.3434 m, hydrostatic
/// 0.3494 m.
#[test]
fn the_odes_hump_profile_persists_under_the_unsteady_boussinesq_model() {
    use talus_host::scene::Pressure;
    use talus_host::simulate::{Options, simulate};
    let mut off = Vec::new();
    for p in [Pressure::Boussinesq, Pressure::Hydrostatic] {
        let mut sc = talus_host::scene::cases::scene("hump-unsteady").unwrap();
        sc.numerics.pressure = p;
        sc.run.t_end = 20.0;
        let mut built = sc.build(std::path::Path::new(".")).unwrap();
        let (nx, _) = built.grid.size();
        let dx = built.georef.cellsize;
        let xs: Vec<f64> = (0..nx)
            .map(|i| built.georef.xll + (i as f64 + 0.5) * dx)
            .collect();
        let flow = SteadyFlow::new(SIVAKUMARAN_Q, G, 1.0, 3.0).unwrap();
        let (x0, x1) = (xs[0], xs[nx - 1]);
        let problem = HumpProblem::new(flow, GaussianHump::<f64>::sivakumaran(), x0, x1).unwrap();
        let mut ode = vec![HumpPoint::default(); nx];
        let _ = problem.solve_boussinesq(
            &DormandPrince::new(1e-12, 1e-14),
            &Shooting::default(),
            &xs,
            &mut ode,
        );
        // Past the precision limit of the separatrix the last valid depth is continued.
        let valid = ode.iter().position(|o| !(o.h > 0.0)).unwrap_or(nx);
        assert!(valid > nx / 2);
        for i in 0..nx {
            let h = ode[i.min(valid - 1)].h;
            let c = Cell {
                h,
                hu: SIVAKUMARAN_Q,
                hv: 0.0,
            };
            built.grid.set(i, 0, c).unwrap();
        }
        let opts = Options {
            threads: Some(1),
            progress: false,
        };
        let r = simulate(&mut built, &opts).unwrap();
        let h_up = built.grid.cells()[10].h;
        eprintln!(
            "{p:?} from the ODE profile, 20 s: upstream depth {h_up:.4} m (ODE {:.4} m), residual {:?}",
            ode[10].h, r.nh_worst_residual
        );
        assert!(r.mass_final.is_finite());
        off.push((h_up - ode[10].h).abs());
    }
    assert!(off[0] < 5e-4, "Boussinesq moved {} m", off[0]);
    assert!(
        off[1] > 2.0 * off[0],
        "hydrostatic {} vs Boussinesq {}",
        off[1],
        off[0]
    );
}
