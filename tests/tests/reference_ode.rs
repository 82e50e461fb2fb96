//! The kernel's steady profiles against an independent integrator (where no closed form exists,
//! a well-kept ODE library on the host checks the kernel's steady problems): `ode_solvers`' DOP853 (Dormand-Prince
//! 8(5,3), Hairer's method) integrates the same equations, with the physics formulas taken from
//! the kernel (`SteadyFlow::hxx`, `SteadyFlow::bed_pressure_head`, `GaussianHump`) and only the
//! integration independent.
//!
//! Two precautions about the library (version 0.6.2):
//!
//! * Its DOP853 tableau has the node c₁₂ = 0 instead of 1 (reported upstream in
//!   srenevey/ode-solvers pull request #42), so stage 12 is evaluated at the wrong abscissa and a
//!   system whose right-hand side depends on x is integrated wrongly (tiny steps and a spurious
//!   stiffness stop on y′ = cos x). The hump depends on x through the bed, so it is written here in
//!   autonomous form, with x as a fourth state (x′ = 1): the stage values of x are then formed
//!   from the tableau's rows, which are right. The test
//!   `reference_is_right_for_an_x_dependent_system` checks the workaround against a closed form.
//! * Its dense output compares |x| with |x_out|, and on an interval that starts at a negative x
//!   it did not terminate (seen while writing these tests). The integration is restarted instead
//!   from one output abscissa to the next, with sparse output, so every compared value is the end
//!   point of an accepted step.

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use ode_solvers::{Dop853, SVector, System, Vector2, Vector4};
use talus_host::steady::numerics::AnyMethod;
use talus_host::steady::{HumpInputs, HumpModel, hump, linspace};
use talus_kernel::bed::{Bed, GaussianHump};
use talus_kernel::exact;
use talus_kernel::flow::SteadyFlow;
use talus_kernel::ode::{DormandPrince, Rk4};
use talus_kernel::steady::SolitaryWave;
use talus_tests::max_abs_error;

/// DOP853 tolerances: rtol 1e-13, two decades below the kernel's 1e-12, so that the comparison
/// measures the kernel; atol 1e-15 in the units of each state (m, m³/s², –).
const RTOL: f64 = 1e-13;
const ATOL: f64 = 1e-15;

/// Integrates `sys` with DOP853 from `ts[0]` (state `y0`) through every abscissa of `ts`,
/// restarting at each, and returns the state at each abscissa (the first is `y0`).
fn dop853_through<const N: usize, F>(
    sys: F,
    ts: &[f64],
    y0: SVector<f64, N>,
) -> Vec<SVector<f64, N>>
where
    F: System<f64, SVector<f64, N>> + Copy,
{
    let mut out = vec![y0];
    let mut y = y0;
    for w in ts.windows(2) {
        let mut solver = Dop853::new(sys, w[0], w[1], w[1] - w[0], y, RTOL, ATOL);
        solver.set_output(ode_solvers::OutputType::Sparse);
        let stats = solver.integrate();
        assert!(stats.is_ok(), "DOP853 from {} to {}: {stats:?}", w[0], w[1]);
        y = *solver.y_out().last().unwrap();
        out.push(y);
    }
    out
}

/// The hump system (M, h, h_x, x) of eqs. (74)-(75) in autonomous form (see the module
/// documentation): dM/dx = −K g p_b z_bx, dh/dx = h_x, dh_x/dx = h_xx, dx/dx = 1.
#[derive(Clone, Copy)]
struct HumpReference {
    flow: SteadyFlow<f64>,
    bed: GaussianHump<f64>,
}

impl System<f64, Vector4<f64>> for HumpReference {
    fn system(&self, _t: f64, y: &Vector4<f64>, dy: &mut Vector4<f64>) {
        let (m, h, hx, x) = (y[0], y[1], y[2], y[3]);
        let bed = self.bed.at(x);
        // A state without a depth has no h_xx: NaN makes the step fail loudly.
        let hxx = self.flow.hxx(m, h, hx, &bed).unwrap_or(f64::NAN);
        let pb = self.flow.bed_pressure_head(h, hx, hxx, &bed);
        dy[0] = -self.flow.k() * self.flow.g() * pb * bed.zbx;
        dy[1] = hx;
        dy[2] = hxx;
        dy[3] = 1.0;
    }
}

/// The solitary wave's second-order form y″ = c[2(y − 1)(F0² − K y) − K (y − 1)²],
/// c = 2/(λ(F0² − 1)), λ = 3K/α, as (y, y′); autonomous already.
#[derive(Clone, Copy)]
struct SolitaryReference {
    c: f64,
    f2: f64,
    k: f64,
}

impl System<f64, Vector2<f64>> for SolitaryReference {
    fn system(&self, _chi: f64, y: &Vector2<f64>, dy: &mut Vector2<f64>) {
        let d = y[0] - 1.0;
        dy[0] = y[1];
        dy[1] = self.c * (2.0 * d * (self.f2 - self.k * y[0]) - self.k * d * d);
    }
}

/// y′ = cos x, written with x as a second state.
#[derive(Clone, Copy)]
struct Cosine;

impl System<f64, Vector2<f64>> for Cosine {
    fn system(&self, _t: f64, y: &Vector2<f64>, dy: &mut Vector2<f64>) {
        dy[0] = y[1].cos();
        dy[1] = 1.0;
    }
}

#[test]
fn reference_is_right_for_an_x_dependent_system() {
    // Truth: y = sin x. Bound 1e-11 over [0, 10]: 100 restarts, each with local errors held to
    // rtol 1e-13 (measured ~1e-15).
    let ts: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
    let ys = dop853_through(Cosine, &ts, Vector2::new(0.0, 0.0));
    let err = ts
        .iter()
        .zip(&ys)
        .map(|(&x, y)| (y[0] - x.sin()).abs().max((y[1] - x).abs()))
        .fold(0.0, f64::max);
    eprintln!("DOP853, autonomous form of y' = cos x: max error {err:.2e}");
    assert!(err <= 1e-11, "{err}");
}

#[test]
fn hump_profile_matches_dop853() {
    let inputs = HumpInputs::default();
    let kernel = hump::<f64>(
        &inputs,
        HumpModel::Boussinesq,
        &AnyMethod::Dopri(DormandPrince::new(1e-12, 1e-14)),
    )
    .unwrap();
    let s = &kernel.summary;
    let flow = SteadyFlow::new(inputs.q, inputs.g, inputs.k, inputs.alpha).unwrap();
    let bed = GaussianHump::sivakumaran();
    let h0 = s.upstream_depth;

    // Upstream of and at the crest the flow is a centre: differences do not grow. Bound
    // UPSTREAM = 3e-10 m, the kernel's error tolerance on h per step (rtol 1e-12 × 0.34 m) summed
    // over the 774 steps Dormand-Prince takes from x_start to the crest (counted while writing this
    // test), as if every local error had the same sign; DOP853 at rtol 1e-13 adds a tenth of it.
    const UPSTREAM: f64 = 3e-10;

    // Where the comparison stops. Downstream of the crest the transcritical flow is a saddle
    // (kernel::steady::hump): a difference grows like exp(∫ k dx), k = [α (U² − K g h)/(K q²)]^½,
    // from ~12/m just past the crest to ~32/m at 0.5 m. Computed here from the kernel's own
    // profile, this amplification A(x) makes the envelope UPSTREAM × A(x) of the comparison. It
    // runs to the last laboratory data point, 0.55 m, where A ≈ 2e5 and the envelope (6e-5 m) is
    // still 30 times below the data accuracy, so the profile compared with the data is certified by
    // the independent integrator; further on the comparison would only measure how the separatrix
    // amplifies last-digit differences (the envelope passes 1e-8 m already at x ≈ 0.24 m, while
    // the measured difference stays below 1e-8 m to 0.55 m).
    let x_stop = 0.5515;
    let pts: Vec<_> = kernel.points.iter().filter(|p| p.x <= x_stop).collect();
    assert!(pts.last().unwrap().x > 0.54);
    let rate = |h: f64| {
        let u2 = (inputs.q / h).powi(2);
        let r = inputs.alpha * (u2 - inputs.k * inputs.g * h) / (inputs.k * inputs.q.powi(2));
        r.max(0.0).sqrt()
    };
    let mut amplification = vec![1.0; pts.len()];
    for i in 1..pts.len() {
        let (a, b) = (pts[i - 1], pts[i]);
        let growth = if a.x >= 0.0 {
            0.5 * (rate(a.h) + rate(b.h)) * (b.x - a.x)
        } else {
            0.0
        };
        amplification[i] = amplification[i - 1] * growth.exp();
    }

    // The reference: DOP853 from the kernel's upstream depth h0 and its initial state
    // (hydrostatic M(h0), h0, 0) at x_start, through the kernel's output abscissae.
    let xs: Vec<f64> = pts.iter().map(|p| p.x).collect();
    let y0 = Vector4::new(flow.hydrostatic_momentum(h0), h0, 0.0, s.x_start);
    let reference = dop853_through(HumpReference { flow, bed }, &xs, y0);

    let mut up: f64 = 0.0;
    let mut m_up: f64 = 0.0;
    let mut worst_ratio: f64 = 0.0;
    let mut below_1e8 = true;
    let mut envelope_1e8 = f64::NAN;
    for ((p, r), &amp) in pts.iter().zip(&reference).zip(&amplification) {
        assert!(
            (r[3] - p.x).abs() <= 1e-12,
            "abscissa {} against {}",
            r[3],
            p.x
        );
        let d = (r[1] - p.h).abs();
        let envelope = UPSTREAM * amp;
        assert!(
            d <= envelope,
            "x {}: kernel {} DOP853 {} ({d:e}, envelope {envelope:e})",
            p.x,
            p.h,
            r[1]
        );
        worst_ratio = worst_ratio.max(d / envelope);
        if envelope > 1e-8 && envelope_1e8.is_nan() {
            envelope_1e8 = p.x;
        }
        below_1e8 &= d <= 1e-8;
        if p.x <= 0.0 {
            up = up.max(d);
            // The momentum function as well: its tolerance, rtol 1e-12 × 0.61 m³/s², over the
            // same 774 steps is 5e-10 m³/s², 8e-10 relative.
            let dm = (r[0] - p.m).abs() / p.m.abs();
            m_up = m_up.max(dm);
            assert!(dm <= 1e-9, "M at x {}: {dm:e}", p.x);
        }
    }
    let last = pts.len() - 1;
    eprintln!(
        "hump against DOP853: to the crest max |dh| {up:.2e} m, max |dM|/M {m_up:.2e}; at x = {:.3} m \
         |dh| = {:.2e} m (envelope {:.2e} m, A = {:.2e}); max |dh|/envelope {worst_ratio:.2e}; \
         envelope passes 1e-8 m at x = {envelope_1e8:.3} m; |dh| <= 1e-8 m throughout: {below_1e8}",
        pts[last].x,
        (reference[last][1] - pts[last].h).abs(),
        UPSTREAM * amplification[last],
        amplification[last],
    );

    // The crest state of the kernel's summary (from the low shot at x = 0) against the reference:
    // the depth within UPSTREAM, and the bed pressure head of eq. (75), the kernel's formula on
    // the reference state. p_b carries h_xx, in which the momentum's tolerance (5e-10 m³/s², as
    // above) is multiplied by α/(K q²) ≈ 240 s²/m⁴ and then by U² h/(2 g) ≈ 0.0063 m²: with the
    // depth's share, bound 1e-9 m.
    let ic = pts.iter().position(|p| p.x == 0.0).unwrap();
    let rc = reference[ic];
    let crest_bed = bed.at(0.0);
    let hxx = flow.hxx(rc[0], rc[1], rc[2], &crest_bed).unwrap();
    let pb = flow.bed_pressure_head(rc[1], rc[2], hxx, &crest_bed);
    eprintln!(
        "crest: h kernel {:.13} DOP853 {:.13}; p_b kernel {:.13} DOP853 {:.13}",
        s.crest_depth, rc[1], s.crest_bed_pressure_head, pb
    );
    assert!((s.crest_depth - rc[1]).abs() <= UPSTREAM);
    assert!((s.crest_bed_pressure_head - pb).abs() <= 1e-9);
}

#[test]
fn solitary_wave_matches_dop853_and_both_match_the_closed_form() {
    // Truth: the closed forms (67) and (66). The reference integrates the second-order form
    // y'' = c[...] (a formulation independent of the kernel's, which integrates (66) itself in
    // v = (F0^2 - K y)^(1/2) - b); its growing mode e^(mu chi), mu = (2c(F0^2 - K))^(1/2) <= 2.3,
    // amplifies local errors by up to e^9 ~ 1e4 at chi = 4; with DOP853's rtol 1e-13 that is
    // <= 1e-9, the kernel's bound in translation.rs. Kernel and reference must then agree within
    // the sum, 2e-9.
    let k30 = 5.0 / 3.0;
    for &(f, k, alpha) in &[
        (1.2, 1.0, 3.0),
        (2.0, 1.0, 4.0),
        (1.5, k30, 3.0),
        (2.0, k30, 4.0),
    ] {
        let truth = |chi: f64| exact::solitary(f, k, alpha, chi);
        let chi = linspace::<f64>(0.0, 4.0, 201);
        let f2 = f * f;
        let lambda = 3.0 * k / alpha;
        let sys = SolitaryReference {
            c: 2.0 / (lambda * (f2 - 1.0)),
            f2,
            k,
        };
        let reference: Vec<f64> = dop853_through(sys, &chi, Vector2::new(f2 / k, 0.0))
            .iter()
            .map(|y| y[0])
            .collect();
        let ref_err = max_abs_error(&chi, &reference, truth);
        assert!(
            ref_err <= 1e-9,
            "DOP853 F0 {f} K {k} alpha {alpha}: {ref_err:e}"
        );

        let wave = SolitaryWave::new(f, k, alpha).unwrap();
        for (name, kernel) in [
            ("rk4", {
                let mut y = vec![0.0; chi.len()];
                wave.profile(&Rk4::new(1e-3), &chi, &mut y).unwrap();
                y
            }),
            ("dopri", {
                let mut y = vec![0.0; chi.len()];
                wave.profile(&DormandPrince::new(1e-12, 1e-14), &chi, &mut y)
                    .unwrap();
                y
            }),
        ] {
            let err = max_abs_error(&chi, &kernel, truth);
            let diff = kernel
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "solitary F0 {f} K {k:.4} alpha {alpha}: DOP853 error {ref_err:.2e}, kernel {name} error {err:.2e}, kernel - DOP853 {diff:.2e}"
            );
            assert!(err <= 1e-9, "{name}: {err:e}");
            assert!(diff <= 2e-9, "{name}: {diff:e}");
        }
    }
}
