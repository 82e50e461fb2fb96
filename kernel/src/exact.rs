//! Closed-form solutions, in `f64`: the independent truth the integrated profiles and the 2-D
//! step are tested against. One implementation of each, used by the kernel's tests, the host's
//! reports and the comparison tests.
//!
//! # Solitary waves, eq. (66)
//!
//! (dy/dχ)² = 4/(λ(F0² − 1)) (y − 1)² (F0² − K y), λ = 3K/α.
//!
//! For K = 1 the paper gives eq. (67): y = 1 + (F0² − 1) sech²((α/3)^½ χ) ([`solitary_k1`]).
//! The same substitution s = (F0² − K y)^½ integrates (66) for any K (our derivation, checked
//! against (67) in the tests): with b² = F0² − K,
//!
//! ```text
//! y(χ) = 1 + (F0² − K)/K · sech²(κ χ),   κ = ( (F0² − K) / (λ (F0² − 1)) )^½
//! ```
//!
//! ([`solitary`]); its crest is y_max = F0²/K, as the paper states below (68).
//!
//! # Free overfall, eq. (70)
//!
//! (dy/dς)² = (3/λ)(y − 1)²(1 − K y), with the depth falling towards the brink (dy/dς < 0, y < 1).
//!
//! * K = 1, eq. (71): ς = C − 2 (λ/3)^½ (1 − y)^(−½) ([`overfall_k1`]). The paper prints the
//!   first term with a plus sign; with the brink downstream (ς increasing towards it, as in its
//!   Figures 4 and 5) the sign is minus, which is also the K → 1 limit of (72).
//! * K < 1, eq. (72): (3/λ)^½ ς + C = (1 − K)^(−½) ln[(s − b)/(s + b)], s = (1 − K y)^½,
//!   b = (1 − K)^½ ([`overfall`]).
//! * K > 1 (not in the paper): with β = (K − 1)^½, (3/λ)^½ ς + C = (2/β) arctan(s/β).
//!
//! In each case C is fixed by the boundary point y(ς_bc) = y_bc.
//!
//! # Travelling waves and sliding layers
//!
//! * A wave of permanent form travelling at celerity c over still water of depth h0 carries,
//!   by mass conservation in the frame moving with it, the discharge q = c (h − h0) =
//!   c h0 (y − 1) with y = h/h0 ([`travelling_wave_discharge`]): the momentum of the solitary
//!   waves of eqs. (66)-(67) as initial states.
//! * A uniform layer on a plane of slope tan θ with Coulomb friction tan δ (eq. 43, the pressure
//!   gradients vanishing) slides at the constant acceleration g (tan θ − tan δ)
//!   ([`sliding_acceleration`]).
//! * With Voellmy friction μ σ + g |u|²/ξ the layer of depth h, from rest, reaches the terminal
//!   speed u∞ = (ξ h (tan θ − μ))^½ as u(t) = u∞ tanh(a t / u∞), a = g (tan θ − μ): the
//!   solution of du/dt = a − g u²/(ξ h) ([`voellmy_speed`]).
//! * With μ(I) friction (Pouliquen & Forterre 2002) a layer stops if it is thinner than
//!   h_stop(θ) = L (μ2 − tan θ)/(tan θ − μ1) ([`mu_i_h_stop`]) and otherwise flows steadily at
//!   the Froude number Fr = β h / h_stop(θ) ([`mu_i_froude`]), where μ(h, Fr) = tan θ.
//! * With Coulomb friction and entrainment at the rate dh/dt = E_s h |u| of material at rest
//!   (the volume-growth law of DAN3D and r.avaflow), h u grows at g h (tan θ − μ), so
//!   du/dt = a − E_s u² and u(t) = u∞ tanh(a t / u∞), u∞² = a / E_s, while
//!   h(t) = h0 cosh(a t / u∞) ([`entrainment_state`]).
//!
//! # Ritter's dam break
//!
//! Water h0 deep at x < 0 released at t = 0 onto a dry flat bed without friction (Ritter 1892):
//! with c0 = (g h0)^½, h = h0 for x ≤ −c0 t, h = (2c0 − x/t)²/(9g) in the rarefaction, 0 beyond
//! the front x = 2c0 t ([`ritter`], [`ritter_xi`]).
//!
//! # Steady flow over a bump
//!
//! Water at discharge q per unit width over a bed z(x) without friction keeps Bernoulli's head
//! H = q²/(2 g h²) + h + z between jumps: at each x the depth is a root of
//! q²/(2 g h²) + h = H − z, subcritical (h > h_c = (q²/g)^⅓) or supercritical ([`bernoulli_depth`],
//! the benchmarks of Goutal & Maurel 1997 collected in SWASHES, Delestre et al. 2013). A
//! subcritical flow takes H from the depth imposed downstream; a transcritical one passes
//! critical at the crest, H = 3/2 h_c + z_crest; and where the downstream depth is too high for
//! the supercritical branch to reach the outlet, a hydraulic jump joins the two heads where the
//! momentum fluxes q²/h + g h²/2 of the two roots are equal ([`bump_jump`]).

/// The depth (m) at which discharge `q` (m²/s) has specific energy `e` = H − z (m) under
/// gravity `g`: the subcritical root (`subcritical`) or the supercritical one; `None` where `e`
/// is below the critical 3/2 h_c (no steady flow passes). By bisection to the last bit.
pub fn bernoulli_depth(q: f64, g: f64, e: f64, subcritical: bool) -> Option<f64> {
    let hc = libm::cbrt(q * q / g);
    let f = |h: f64| q * q / (2.0 * g * h * h) + h - e;
    if !(e.is_finite() && f(hc) <= 0.0) {
        return None;
    }
    // f falls on (0, h_c) and rises beyond; h = e and h = q/(2 g e)^½ bracket the two roots.
    let (mut lo, mut hi) = if subcritical {
        (hc, e.max(hc))
    } else {
        (q / libm::sqrt(2.0 * g * e), hc)
    };
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if !(mid > lo && mid < hi) {
            break;
        }
        // On the subcritical branch f rises with h, on the supercritical one it falls.
        if (f(mid) > 0.0) == subcritical {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The hydraulic jump of a transcritical flow of `q` (m²/s) over the bed `z` (m) whose crest
/// (x, z) is `crest` and whose outlet (x, z, h) is `outlet`: the position (m) between them where
/// the supercritical depth of the crest's head H0 = 3/2 h_c + z_crest and the subcritical depth
/// of the outlet's head have equal momentum fluxes q²/h + g h²/2; `None` if they are equal
/// nowhere (no jump: the outlet does not drown the flow, or drowns it up to the crest).
pub fn bump_jump(
    q: f64,
    g: f64,
    z: impl Fn(f64) -> f64,
    crest: (f64, f64),
    outlet: (f64, f64, f64),
) -> Option<f64> {
    let hc = libm::cbrt(q * q / g);
    let h0 = 1.5 * hc + crest.1;
    let (xo, zo, ho) = outlet;
    let h1 = q * q / (2.0 * g * ho * ho) + ho + zo;
    let m = |h: f64| q * q / h + 0.5 * g * h * h;
    // Momentum of the supercritical root minus that of the subcritical one: positive upstream
    // of the jump (infinite where the outlet's head passes no subcritical flow).
    let gap = |x: f64| -> Option<f64> {
        let sup = bernoulli_depth(q, g, h0 - z(x), false)?;
        Some(match bernoulli_depth(q, g, h1 - z(x), true) {
            Some(sub) => m(sup) - m(sub),
            None => f64::INFINITY,
        })
    };
    // Scan from the crest for the first sign change, then bisect.
    let n = 1000;
    let x_at = |k: usize| crest.0 + (xo - crest.0) * k as f64 / n as f64;
    let mut prev = (crest.0, gap(crest.0)?);
    for k in 1..=n {
        let x = x_at(k);
        let d = gap(x)?;
        if (prev.1 > 0.0) != (d > 0.0) {
            let (mut lo, mut hi) = (prev.0, x);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if !(mid > lo && mid < hi) {
                    break;
                }
                if (gap(mid)? > 0.0) == (prev.1 > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        prev = (x, d);
    }
    None
}

/// Eq. (67): the solitary wave for K = 1, y(χ) = 1 + (F0² − 1) sech²((α/3)^½ χ).
pub fn solitary_k1(froude: f64, alpha: f64, chi: f64) -> f64 {
    let a = libm::sqrt(alpha / 3.0) * chi;
    1.0 + (froude * froude - 1.0) * sech2(a)
}

/// The solitary wave of eq. (66) for any K (see the module documentation).
pub fn solitary(froude: f64, k: f64, alpha: f64, chi: f64) -> f64 {
    let f2 = froude * froude;
    let lambda = 3.0 * k / alpha;
    let kappa = libm::sqrt((f2 - k) / (lambda * (f2 - 1.0)));
    1.0 + (f2 - k) / k * sech2(kappa * chi)
}

/// Length scale x0/h0 = 2 F0 [3 (F0² − 1)]^(−½) of eq. (66): x = χ x0.
pub fn solitary_length_scale(froude: f64) -> f64 {
    2.0 * froude / libm::sqrt(3.0 * (froude * froude - 1.0))
}

fn sech2(a: f64) -> f64 {
    let c = libm::cosh(a);
    1.0 / (c * c)
}

/// Eq. (71) for K = 1 (sign as explained in the module documentation), through the boundary
/// point (`s_bc`, `y_bc`), 0 < y_bc < 1. Returns `None` at and beyond the singular abscissa C.
pub fn overfall_k1(alpha: f64, s_bc: f64, y_bc: f64, s: f64) -> Option<f64> {
    let lambda = 3.0 / alpha;
    let a = 2.0 * libm::sqrt(lambda / 3.0);
    let c = s_bc + a / libm::sqrt(1.0 - y_bc);
    (s < c).then(|| {
        let r = a / (c - s);
        1.0 - r * r
    })
}

/// Eqs. (71)-(72) for any K > 0 through the boundary point (`s_bc`, `y_bc`), 0 < y_bc < 1,
/// 1 − K y_bc > 0. `None` where the closed form has no real depth.
pub fn overfall(k: f64, alpha: f64, s_bc: f64, y_bc: f64, s: f64) -> Option<f64> {
    if k == 1.0 {
        return overfall_k1(alpha, s_bc, y_bc, s);
    }
    let lambda = 3.0 * k / alpha;
    let r = libm::sqrt(3.0 / lambda);
    let s_of = |y: f64| libm::sqrt(1.0 - k * y);
    let sb = s_of(y_bc);
    if k < 1.0 {
        // (72): r ς + C = (1/b) ln((s − b)/(s + b)).
        let b = libm::sqrt(1.0 - k);
        let g = |sv: f64| libm::log((sv - b) / (sv + b)) / b;
        let c = g(sb) - r * s_bc;
        let e = libm::exp(b * (r * s + c));
        if !(e < 1.0) {
            return None;
        }
        let sv = b * (1.0 + e) / (1.0 - e);
        Some((1.0 - sv * sv) / k)
    } else {
        // r ς + C = (2/β) arctan(s/β).
        let beta = libm::sqrt(k - 1.0);
        let c = 2.0 / beta * libm::atan(sb / beta) - r * s_bc;
        let arg = beta * (r * s + c) / 2.0;
        if !(arg > 0.0 && arg < core::f64::consts::FRAC_PI_2) {
            return None;
        }
        let sv = beta * libm::tan(arg);
        Some((1.0 - sv * sv) / k)
    }
}

/// The discharge per unit width (m²/s) of a wave of permanent form of celerity `c` (m/s) over
/// still water `h0` (m) deep where its depth is y h0: c h0 (y − 1).
pub fn travelling_wave_discharge(c: f64, h0: f64, y: f64) -> f64 {
    c * h0 * (y - 1.0)
}

/// The acceleration (m/s²) of a uniform layer sliding on a plane of slope `tan_theta` with
/// Coulomb friction `tan_delta` under gravity `g` (eq. 43): g (tan θ − tan δ) (negative: it
/// decelerates).
pub fn sliding_acceleration(g: f64, tan_theta: f64, tan_delta: f64) -> f64 {
    g * (tan_theta - tan_delta)
}

/// The speed (m/s) at time `t` (s) of a uniform layer `h` (m) deep that starts from rest on a
/// plane of slope `tan_theta` with Voellmy friction `mu` (–) and `xi` (m/s²) under gravity `g`
/// (m/s²): u∞ tanh(a t / u∞), a = g (tan θ − μ) > 0, u∞ = (ξ h (tan θ − μ))^½.
pub fn voellmy_speed(g: f64, tan_theta: f64, mu: f64, xi: f64, h: f64, t: f64) -> f64 {
    let a = g * (tan_theta - mu);
    let u_inf = libm::sqrt(xi * h * (tan_theta - mu));
    u_inf * libm::tanh(a * t / u_inf)
}

/// μ(I)'s stopping depth (m) on a plane of slope `tan_theta`, μ1 < tan θ < μ2, with depth scale
/// `l` (m): h_stop = L (μ2 − tan θ)/(tan θ − μ1).
pub fn mu_i_h_stop(mu1: f64, mu2: f64, l: f64, tan_theta: f64) -> f64 {
    l * (mu2 - tan_theta) / (tan_theta - mu1)
}

/// μ(I)'s steady uniform Froude number |u|/√(g h) of a layer `h` (m) deep on a plane of slope
/// `tan_theta`: β h / h_stop(θ) (Pouliquen 1999's flow rule).
pub fn mu_i_froude(mu1: f64, mu2: f64, beta: f64, l: f64, tan_theta: f64, h: f64) -> f64 {
    beta * h / mu_i_h_stop(mu1, mu2, l, tan_theta)
}

/// The (depth (m), speed (m/s)) at time `t` (s) of a uniform layer `h0` (m) deep that starts
/// from rest on a plane of slope `tan_theta` with Coulomb friction `mu` and entrains an
/// unlimited erodible bed at dh/dt = E_s h |u| (`e_s` in 1/m), the material arriving at rest:
/// u = u∞ tanh(a t/u∞), u∞ = (a/E_s)^½, a = g (tan θ − μ) > 0; h = h0 cosh(a t/u∞), since
/// d(ln h)/dt = E_s u and ∫ E_s u dt = ln cosh(a t/u∞) (E_s u∞² = a).
pub fn entrainment_state(g: f64, tan_theta: f64, mu: f64, e_s: f64, h0: f64, t: f64) -> (f64, f64) {
    let a = g * (tan_theta - mu);
    let u_inf = libm::sqrt(a / e_s);
    let s = a * t / u_inf;
    (h0 * libm::cosh(s), u_inf * libm::tanh(s))
}

/// Ritter's (1892) dam break: the depth (m) at x (m from the dam; the water at x < 0 h0 deep,
/// the bed dry beyond) at time t > 0 (s) under gravity g (m/s²).
pub fn ritter(g: f64, h0: f64, x: f64, t: f64) -> f64 {
    let c0 = libm::sqrt(g * h0);
    if x <= -c0 * t {
        h0
    } else if x >= 2.0 * c0 * t {
        0.0
    } else {
        let c = (2.0 * c0 - x / t) / 3.0;
        c * c / g
    }
}

/// Where Ritter's depth is `level` (0 < level < h0), as ξ = x/t (m/s): 2c0 − (9 g level)^½.
pub fn ritter_xi(g: f64, h0: f64, level: f64) -> f64 {
    2.0 * libm::sqrt(g * h0) - libm::sqrt(9.0 * g * level)
}

#[cfg(test)]
mod bump_tests {
    use super::*;

    #[test]
    fn bernoulli_roots_keep_the_head_and_straddle_the_critical_depth() {
        let (q, g) = (1.53, 9.81);
        let hc = libm::cbrt(q * q / g);
        for e in [1.5 * hc * (1.0 + 1e-9), 1.0, 2.0, 10.0] {
            let sub = bernoulli_depth(q, g, e, true).unwrap();
            let sup = bernoulli_depth(q, g, e, false).unwrap();
            assert!(sup <= hc && hc <= sub);
            for h in [sub, sup] {
                let head = q * q / (2.0 * g * h * h) + h;
                assert!((head - e).abs() <= 4e-15 * e, "{e} {h} {head}");
            }
        }
        assert!(bernoulli_depth(q, g, 1.4 * hc, true).is_none());
    }

    #[test]
    fn the_jump_joins_equal_momenta() {
        // SWASHES's transcritical bump with a shock: q = 0.18 m²/s, h = 0.33 m at x = 25 m over
        // z = 0.2 − 0.05 (x − 10)² on 8 < x < 12: the jump stands at x ≈ 11.7 m.
        let z = |x: f64| {
            if (8.0..12.0).contains(&x) {
                0.2 - 0.05 * (x - 10.0) * (x - 10.0)
            } else {
                0.0
            }
        };
        let x = bump_jump(0.18, 9.81, z, (10.0, 0.2), (25.0, 0.0, 0.33)).unwrap();
        assert!((11.6..11.75).contains(&x), "{x}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn general_solitary_reduces_to_67() {
        for &(f, a) in &[(1.2, 3.0), (1.5, 4.0), (2.0, 3.0)] {
            for i in 0..50 {
                let chi = i as f64 * 0.1;
                let d = solitary(f, 1.0, a, chi) - solitary_k1(f, a, chi);
                assert!(d.abs() < 1e-14);
            }
        }
    }

    #[test]
    fn general_solitary_satisfies_66() {
        // Residual of (66) by central differences, and the crest F0²/K.
        let (f, k, a) = (1.6_f64, 5.0 / 3.0, 4.0);
        let lambda = 3.0 * k / a;
        assert!((solitary(f, k, a, 0.0) - f * f / k).abs() < 1e-15);
        for i in 1..40 {
            let chi = i as f64 * 0.1;
            let d = 1e-5;
            let dy = (solitary(f, k, a, chi + d) - solitary(f, k, a, chi - d)) / (2.0 * d);
            let y = solitary(f, k, a, chi);
            let rhs = 4.0 / (lambda * (f * f - 1.0)) * (y - 1.0).powi(2) * (f * f - k * y);
            assert!((dy * dy - rhs).abs() < 1e-9 * (1.0 + rhs), "chi {chi}");
        }
    }

    #[test]
    fn overfall_forms_satisfy_70_and_the_boundary_point() {
        for &(k, a, yb) in &[
            (1.0, 3.0, 0.958),
            (1.0, 4.0, 0.958),
            (0.6, 3.0, 0.998),
            (0.75, 4.0, 0.998),
            (1.02, 3.0, 0.95),
        ] {
            let lambda = 3.0 * k / a;
            let y0 = overfall(k, a, -3.5, yb, -3.5).unwrap();
            assert!((y0 - yb).abs() < 1e-12, "k {k}: {y0}");
            for i in 0..30 {
                let s = -3.5 + i as f64 * 0.1;
                let (Some(ym), Some(y), Some(yp)) = (
                    overfall(k, a, -3.5, yb, s - 1e-5),
                    overfall(k, a, -3.5, yb, s),
                    overfall(k, a, -3.5, yb, s + 1e-5),
                ) else {
                    continue;
                };
                let dy = (yp - ym) / 2e-5;
                assert!(dy < 0.0);
                let rhs = 3.0 / lambda * (y - 1.0).powi(2) * (1.0 - k * y);
                assert!((dy * dy - rhs).abs() < 1e-7 * (1.0 + rhs), "k {k} s {s}");
            }
        }
    }

    #[test]
    fn ritter_is_continuous_and_its_level_inverts_it() {
        let (g, h0, t) = (9.81, 1.0, 2.0);
        let c0 = libm::sqrt(g * h0);
        assert!((ritter(g, h0, -c0 * t + 1e-9, t) - h0).abs() < 1e-8);
        assert!(ritter(g, h0, 2.0 * c0 * t - 1e-9, t) < 1e-15);
        // The depth at the dam is 4h0/9, the speed there c0 (critical flow).
        assert!((ritter(g, h0, 0.0, t) - 4.0 / 9.0).abs() < 1e-15);
        let xi = ritter_xi(g, h0, 0.3);
        assert!((ritter(g, h0, xi * t, t) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn water_overfall_brink_depth() {
        // α = 3, y(−3.5) = 0.958: y(0) ≈ 0.707, near the classical brink depth 0.715 h_c.
        let y = overfall_k1(3.0, -3.5, 0.958, 0.0).unwrap();
        assert!((y - 0.7072).abs() < 1e-3, "{y}");
    }
}
