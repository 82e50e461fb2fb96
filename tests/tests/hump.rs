//! Steady flow over the Sivakumaran hump (eqs. 73-75, Figure 6) through the host layer
//! (`talus_host::steady::hump`), against physics that does not come from the solver: the Froude
//! number of a transcritical flow, the laboratory data of Sivakumaran et al. (1983), hydrostatics
//! on a flat bed, conservation of energy in the Saint-Venant limit, and the agreement of scalars
//! and integrators.

// Helpers outside #[test] functions unwrap too: a panic there is a failing test (clippy.toml).
#![allow(clippy::unwrap_used)]

use talus_host::io::data;
use talus_host::steady::numerics::AnyMethod;
use talus_host::steady::{HumpInputs, HumpModel, HumpRun, hump};
use talus_kernel::bed::{Bed, GaussianHump};
use talus_kernel::ode::{DormandPrince, Rk4};
use talus_tests::{froude2, ulp, ulp_f32};

/// The digitisation accuracy of the laboratory data (host/data/.../SOURCE.txt): ±2 mm.
const DATA_ACCURACY: f64 = 2e-3;

/// The command line's default method in f64: Dormand-Prince, rtol 1e-12, atol 1e-14.
fn dopri64() -> AnyMethod<f64> {
    AnyMethod::Dopri(DormandPrince::new(1e-12, 1e-14))
}

fn run(inputs: &HumpInputs, model: HumpModel) -> HumpRun {
    hump::<f64>(inputs, model, &dopri64()).unwrap()
}

fn boussinesq() -> HumpRun {
    run(&HumpInputs::default(), HumpModel::Boussinesq)
}

fn saint_venant() -> HumpRun {
    run(&HumpInputs::default(), HumpModel::SaintVenant)
}

/// RMS differences of η and p_b against the laboratory data, with the number of data points used.
fn rms(run: &HumpRun) -> ((f64, usize), (f64, usize)) {
    let xs: Vec<f64> = run.points.iter().map(|p| p.x).collect();
    let eta: Vec<f64> = run.points.iter().map(|p| p.eta).collect();
    let pb: Vec<f64> = run.points.iter().map(|p| p.pb).collect();
    (
        data::rms_against(&xs, &eta, &data::sivakumaran_eta()),
        data::rms_against(&xs, &pb, &data::sivakumaran_pb()),
    )
}

#[test]
fn boussinesq_passes_the_crest_and_stays_supercritical() {
    // Truth: a transcritical flow over a hump is subcritical upstream (F² = q²/(g h³) < 1),
    // critical near the crest and supercritical downstream (section 5.4). With dispersion the
    // critical point is near, not exactly at, the crest; ±0.05 m is ±0.2 σ of the hump.
    let inputs = HumpInputs::default();
    let b = boussinesq();
    let s = &b.summary;
    let f2 = |h: f64| froude2(inputs.q, inputs.g, h);
    assert_eq!(b.points[0].x, s.x_start);
    assert!(f2(s.upstream_depth) < 1.0);
    assert!(f2(b.points[0].h) < 1.0);
    for p in b.points.iter().filter(|p| p.x < -0.05) {
        assert!(
            f2(p.h) < 1.0,
            "subcritical upstream: x {} F² {}",
            p.x,
            f2(p.h)
        );
    }
    for p in b.points.iter().filter(|p| p.x > 0.05) {
        assert!(
            f2(p.h) > 1.0,
            "supercritical downstream: x {} F² {}",
            p.x,
            f2(p.h)
        );
    }
    // The one crossing of F² = 1, linearly interpolated between grid points.
    let i = b.points.iter().position(|p| f2(p.h) >= 1.0).unwrap();
    assert!(b.points[i..].iter().all(|p| f2(p.h) > 1.0));
    let (p0, p1) = (&b.points[i - 1], &b.points[i]);
    let (g0, g1) = (f2(p0.h) - 1.0, f2(p1.h) - 1.0);
    let x_cross = p0.x + (p1.x - p0.x) * (-g0) / (g1 - g0);
    eprintln!("F² = 1 at x = {x_cross:.4} m");
    assert!(x_cross.abs() < 0.05, "{x_cross}");

    // How far the profile is valid: as far as the two shots one ulp of h0 apart agree within
    // 1e-4 h_c. The lab data reach 0.55 m; the bound 0.70 m leaves a margin of 0.15 m, i.e. six
    // e-folds of the separatrix growth (≈ 40/m downstream): the profile would still cover the data
    // with a shooting residual 400 times larger.
    eprintln!(
        "x_valid {:.4} m, h0 {:.9} m, residual {:e} m ({} ulp), shots {}",
        s.x_valid,
        s.upstream_depth,
        s.residual,
        s.residual / ulp(s.upstream_depth),
        s.shots
    );
    assert!(s.x_valid > 0.70, "{}", s.x_valid);
    assert_eq!(b.points.last().unwrap().x, s.x_valid);
    // Bisection to neighbouring numbers: the bracket is at most a few ulp of h0 wide.
    assert!(s.residual >= 0.0 && s.residual <= 4.0 * ulp(s.upstream_depth));
    assert!(s.shots <= 128);
}

#[test]
fn boussinesq_agrees_with_the_laboratory_data_and_saint_venant_does_not() {
    // Truth: Sivakumaran et al. (1983), digitised to ±2 mm. Bounds: the Boussinesq free surface
    // within twice the digitisation accuracy (4 mm, ~1 % of the upstream depth), its bed pressure
    // head within three times (6 mm): p_b (eq. 75) carries the second derivatives h_xx and z_bxx
    // and is the more sensitive to the depth-averaged velocity profile of the theory. The paper
    // calls the agreement "good"; Saint-Venant "does not accurately predict" the free surface, and
    // its p_b = h cannot follow the measured pressure at all: its RMS must be outside three times
    // the data accuracy and at least twice the Boussinesq one, for both.
    let (b, sv) = (boussinesq(), saint_venant());
    let ((b_eta, nb_eta), (b_pb, nb_pb)) = rms(&b);
    let ((sv_eta, nsv_eta), (sv_pb, nsv_pb)) = rms(&sv);
    eprintln!(
        "RMS against the data: Boussinesq eta {:.2} mm, pb {:.2} mm; Saint-Venant eta {:.2} mm, pb {:.2} mm",
        b_eta * 1e3,
        b_pb * 1e3,
        sv_eta * 1e3,
        sv_pb * 1e3
    );
    // Every data point (−0.60 to 0.55 m) lies inside both valid ranges.
    let (n_eta, n_pb) = (data::sivakumaran_eta().len(), data::sivakumaran_pb().len());
    assert_eq!((nb_eta, nb_pb, nsv_eta, nsv_pb), (n_eta, n_pb, n_eta, n_pb));
    assert!(b_eta <= 2.0 * DATA_ACCURACY, "{b_eta}");
    assert!(b_pb <= 3.0 * DATA_ACCURACY, "{b_pb}");
    assert!(
        sv_eta > 3.0 * DATA_ACCURACY && sv_eta >= 2.0 * b_eta,
        "{sv_eta}"
    );
    assert!(
        sv_pb > 3.0 * DATA_ACCURACY && sv_pb >= 2.0 * b_pb,
        "{sv_pb}"
    );
}

#[test]
fn bed_pressure_is_hydrostatic_on_the_flat_bed_and_reduced_at_the_crest() {
    // Truth: where the bed is flat and the flow uniform, the pressure is hydrostatic, p_b = h.
    // "Flat": z_b below 0.1 % of the hump amplitude (x ≲ −0.9 m), where eq. (75)'s curvature terms
    // are ≲ 1e-4 m; bound 1e-4 m, 0.03 % of the depth and 1/20 of the data accuracy.
    let b = boussinesq();
    let inputs = HumpInputs::default();
    let flat: Vec<_> = b
        .points
        .iter()
        .filter(|p| p.x < 0.0 && p.zb < 1e-3 * inputs.amplitude)
        .collect();
    assert!(flat.len() >= 30, "{}", flat.len());
    let worst = flat.iter().map(|p| (p.pb - p.h).abs()).fold(0.0, f64::max);
    eprintln!(
        "flat bed x <= {:.3} m: max |p_b - h| = {worst:.2e} m",
        flat.last().unwrap().x
    );
    assert!(worst <= 1e-4, "{worst}");

    // At the crest the bed is convex (z_bxx < 0) and the flow is accelerated downward, so the bed
    // pressure is below hydrostatic (eq. 75). By far more than the data accuracy: the measured
    // p_b at the crest is 0.070 m against a depth of ~0.10 m.
    let bed = GaussianHump::<f64>::sivakumaran().at(0.0);
    assert!(bed.zbxx < 0.0);
    let s = &b.summary;
    eprintln!(
        "crest: h {:.6} m, p_b {:.6} m",
        s.crest_depth, s.crest_bed_pressure_head
    );
    assert!(s.crest_bed_pressure_head < s.crest_depth - 3.0 * DATA_ACCURACY);
    let crest = b.points.iter().find(|p| p.x == 0.0).unwrap();
    assert!(crest.pb < crest.h);
}

#[test]
fn saint_venant_conserves_energy_and_is_critical_at_the_crest() {
    // Truth: without dispersion the steady flow conserves E = h + q²/(2 g h²) + z_b (K = 1), and a
    // transcritical flow is critical at the crest, h = h_c = (q²/g)^(1/3). The energy is computed
    // here from the reported h and z_b; bound 8 ulp of E: three rounded terms and their sum, plus
    // the half-ulp of h the bisection leaves times |dE/dh| = |1 − F²| (≤ 12 downstream, where
    // h ulp is 16× smaller).
    let inputs = HumpInputs::default();
    let sv = saint_venant();
    let e = sv.summary.energy.unwrap();
    let (q, g) = (inputs.q, inputs.g);
    let hc = (q * q / g).cbrt();
    assert!((e - (1.5 * hc + inputs.amplitude)).abs() <= 4.0 * ulp(e));
    assert_eq!(sv.points.len(), inputs.points);
    let worst = sv
        .points
        .iter()
        .map(|p| (p.h + q * q / (2.0 * g * p.h * p.h) + p.zb - e).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "Saint-Venant: E {e:.9} m, max |E(x) - E| = {worst:.2e} m ({:.1} ulp)",
        worst / ulp(e)
    );
    assert!(worst <= 8.0 * ulp(e), "{worst}");
    // p_b = h: hydrostatic by construction of the model.
    assert!(sv.points.iter().all(|p| p.pb == p.h));
    assert!((sv.summary.crest_depth - hc).abs() <= 4.0 * ulp(hc));
    let crest = sv.points.iter().find(|p| p.x == 0.0).unwrap();
    assert!((froude2(q, g, crest.h) - 1.0).abs() < 1e-14);
}

#[test]
fn f32_agrees_with_f64() {
    // Truth: the f64 solution (itself checked above and in reference_ode.rs). Bounds: 1e-6
    // relative on h0, eight f32 ulp (ε = 1.2e-7); the f32 profile within 1e-4 m (1/20 of the data
    // accuracy) over its own valid range, which the f32 bracket (one f32 ulp of h0, 3e-8 m) makes
    // shorter: about 0.24 m, asserted > 0.15 m so that it covers the crest region and the first
    // supercritical quarter of the hump's width.
    let inputs = HumpInputs::default();
    let b64 = boussinesq();
    let m32 = AnyMethod::Dopri(DormandPrince::new(1e-6f32, 1e-8));
    let b32 = hump::<f32>(&inputs, HumpModel::Boussinesq, &m32).unwrap();
    let (h64, h32) = (b64.summary.upstream_depth, b32.summary.upstream_depth);
    let rel = (h32 - h64).abs() / h64;
    eprintln!(
        "h0 f64 {h64:.9}, f32 {h32:.9}: relative {rel:.2e}; f32 x_valid {:.4} m, residual {:e} ({} f32 ulp)",
        b32.summary.x_valid,
        b32.summary.residual,
        b32.summary.residual / ulp_f32(h32 as f32)
    );
    assert!(rel <= 1e-6, "{rel}");
    assert!(b32.summary.x_valid > 0.15, "{}", b32.summary.x_valid);
    assert!(b32.summary.residual <= 4.0 * ulp_f32(h32 as f32));
    let n = b32.points.len();
    assert!(n <= b64.points.len());
    let mut worst: f64 = 0.0;
    for (p32, p64) in b32.points.iter().zip(&b64.points) {
        // The same grid, rounded to f32 (≤ 6e-8 m apart).
        assert!((p32.x - p64.x).abs() < 1e-7);
        worst = worst.max((p32.h - p64.h).abs());
    }
    eprintln!("f32 profile against f64 over {n} points: max |dh| = {worst:.2e} m");
    assert!(worst <= 1e-4, "{worst}");
}

#[test]
fn rk4_and_dormand_prince_agree_on_the_upstream_depth() {
    // Truth: two different integrators of the same equations must find the same separatrix.
    // RK4 with the command line's hump step 1e-4 m makes a local error of about (k h)⁵/120 ≈ 1e-14
    // relative per step (k ≤ 40/m the largest rate of the linearised flow), ≤ 1e-10 even if the
    // ~1e4 steps to the crest all added up; Dormand-Prince holds rtol 1e-12. Bound 1e-10 relative
    // (the task's).
    let inputs = HumpInputs::default();
    let dp = boussinesq();
    let rk = hump::<f64>(
        &inputs,
        HumpModel::Boussinesq,
        &AnyMethod::Rk4(Rk4::new(1e-4)),
    )
    .unwrap();
    let (a, b) = (dp.summary.upstream_depth, rk.summary.upstream_depth);
    let rel = (a - b).abs() / a;
    eprintln!(
        "h0 Dormand-Prince {a:.15}, RK4 {b:.15}: relative {rel:.2e}; RK4 x_valid {:.4}",
        rk.summary.x_valid
    );
    assert!(rel <= 1e-10, "{rel}");
    assert!(
        (dp.summary.crest_depth - rk.summary.crest_depth).abs() <= 1e-10 * dp.summary.crest_depth
    );
}

#[test]
fn alpha_four_gives_a_different_upstream_depth() {
    // Truth: α is the coefficient of the dispersive term (h h_xx − h_x²)/α of eq. (57), so the
    // two members of the family are different equations with different separatrices. The
    // difference must be resolved: more than 100 shooting residuals.
    let b3 = boussinesq();
    let b4 = run(
        &HumpInputs {
            alpha: 4.0,
            ..HumpInputs::default()
        },
        HumpModel::Boussinesq,
    );
    let (h3, h4) = (b3.summary.upstream_depth, b4.summary.upstream_depth);
    let d = (h3 - h4).abs();
    let residual = b3.summary.residual.max(b4.summary.residual);
    eprintln!(
        "h0 alpha 3 {h3:.6}, alpha 4 {h4:.6}: difference {d:.2e} m = {:.1e} residuals",
        d / residual
    );
    assert!(d > 100.0 * residual);
    // Both are subcritical (above h_c) and below the Saint-Venant upstream depth: the convex
    // streamlines at the crest lower the pressure there (eq. 75), so the flow passes the crest
    // with less upstream energy than the hydrostatic critical-flow condition asks for (the
    // classical result for curved flow over a weir crest).
    let h_sv = saint_venant().summary.upstream_depth;
    let hc = HumpInputs::default().critical_depth();
    for h in [h3, h4] {
        assert!(hc < h && h < h_sv, "{hc} {h} {h_sv}");
    }
}

/// Eq. (75) from a point's h, h_x, h_xx and the Gaussian bed's own derivatives in closed form:
/// z_b = a exp(−x²/(2σ²)), z_bx = −x z_b/σ², z_bxx = (x²/σ² − 1) z_b/σ².
fn eq75(i: &HumpInputs, x: f64, h: f64, hx: f64, hxx: f64) -> f64 {
    let s2 = i.sigma * i.sigma;
    let zb = i.amplitude * (-x * x / (2.0 * s2)).exp();
    let (zbx, zbxx) = (-x * zb / s2, (x * x / s2 - 1.0) * zb / s2);
    let u2 = (i.q / h).powi(2);
    h + u2 / (2.0 * i.g) * (2.0 * h * zbxx + h * hxx - hx * hx - 2.0 * hx * zbx)
}

#[test]
fn a_profile_where_the_bed_pressure_is_negative_is_flagged_as_separated() {
    // Sivakumaran's flow stays on its bed; q = 1e4 m²/s and σ = 1e-6 m (the inputs)
    // would need the bed to pull the flow down.
    for (inputs, separates) in [
        (HumpInputs::default(), false),
        (
            HumpInputs {
                q: 1e4,
                ..HumpInputs::default()
            },
            true,
        ),
        (
            HumpInputs {
                sigma: 1e-6,
                ..HumpInputs::default()
            },
            true,
        ),
    ] {
        let r = run(&inputs, HumpModel::Boussinesq);
        let mut negative = 0;
        let mut least = f64::INFINITY;
        for p in &r.points {
            let pb = eq75(&inputs, p.x, p.h, p.hx, p.hxx);
            let scale = p.h + (inputs.q / p.h).powi(2) / (2.0 * inputs.g);
            assert!(
                (p.pb - pb).abs() <= 1e-9 * scale.max(pb.abs()),
                "p_b {} against eq. (75) {pb} at x = {}",
                p.pb,
                p.x
            );
            negative += usize::from(p.pb < 0.0);
            least = least.min(p.pb);
        }
        let s = &r.summary;
        println!(
            "q {} sigma {}: {} of {} points separated, least p_b {:.4e} m at x = {:.4e} m",
            inputs.q,
            inputs.sigma,
            s.separated_points,
            r.points.len(),
            s.min_bed_pressure_head,
            s.x_min_bed_pressure_head
        );
        assert_eq!(s.separated_points, negative);
        assert_eq!(s.separated_points > 0, separates);
        assert_eq!(s.min_bed_pressure_head, least);
        assert_eq!(least < 0.0, separates);
    }
}

/// Every corner of the ranges of q, g, a, σ and K (issue 15, class 10), in f64 and f32: a
/// profile whose every value is finite, or an error (no transcritical flow, a crest that the
/// scalar cannot tell from the flat bed), never a NaN.
#[test]
fn the_hump_is_finite_or_an_error_at_every_corner_of_its_ranges() {
    use talus_kernel::limits;
    let ends = |r: &limits::Range| [r.lo, r.hi];
    let (mut solved, mut refused) = (0, 0);
    for q in ends(&limits::Q) {
        for g in ends(&limits::G) {
            for amplitude in [1e-4, limits::AMPLITUDE.hi] {
                for sigma in ends(&limits::SIGMA) {
                    for k in ends(&limits::K) {
                        let inputs = HumpInputs {
                            q,
                            g,
                            amplitude,
                            sigma,
                            k,
                            points: 50,
                            ..HumpInputs::default()
                        };
                        let f32_method = AnyMethod::Dopri(DormandPrince::new(1e-5, 1e-7));
                        for r in [
                            hump::<f64>(&inputs, HumpModel::Boussinesq, &dopri64()),
                            hump::<f32>(&inputs, HumpModel::Boussinesq, &f32_method),
                        ] {
                            match r {
                                Ok(run) => {
                                    assert!(
                                        run.points.iter().all(|p| [p.x, p.zb, p.h, p.eta, p.pb]
                                            .iter()
                                            .all(|v| v.is_finite())),
                                        "{inputs:?}"
                                    );
                                    solved += 1;
                                }
                                Err(_) => refused += 1,
                            }
                        }
                    }
                }
            }
        }
    }
    println!("{solved} solved, {refused} refused");
    assert_eq!(solved + refused, 64);
    assert!(solved > 0);
}
