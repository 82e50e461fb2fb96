//! The sampled part of a sweep's design: Latin-hypercube (or plain Monte Carlo) points in the
//! unit cube from a seeded generator, and their mapping onto the varied keys' distributions.
//!
//! # Latin hypercube
//!
//! For n members and d sampled keys, each key's range is cut into n strata of equal
//! probability; key k of member i takes the point u = (π_k(i) + v) / n, π_k a random
//! permutation of 0..n (Fisher-Yates) and v uniform in [0, 1), so that every stratum of every key
//! holds exactly one member (McKay, Beckman & Conover 1979). With `design = "monte-carlo"` each
//! u is uniform in [0, 1) on its own. With `design = "sobol"` the points are the first n of an
//! Owen-scrambled Sobol sequence (Joe & Kuo's direction numbers, Burley 2020's hash-based
//! scrambling, `sobol_burley`), scrambled by the seed: a low-discrepancy design, best with n a
//! power of two, in f32 precision, for at most 65 536 members and 256 sampled keys.
//!
//! # Generator
//!
//! PCG-64 (`rand_pcg::Pcg64`, O'Neill 2014) seeded by `seed_from_u64(seed)`; `rand_core`
//! promises this sequence on every run, version and architecture. A uniform in [0, 1) is the
//! top 53 bits of a draw times 2⁻⁵³, and a draw in 0..m is taken by rejection (no modulo
//! bias): both written here rather than taken from `rand`, whose algorithms may change between
//! versions. The draws are taken in a fixed order (key by key: the permutation, then the
//! offsets), so the same plan always gives the same members.
//!
//! # Distributions
//!
//! A point u ∈ [0, 1) becomes a value by the inverse of the key's distribution function on its
//! range [lo, hi]: uniform, lo + u (hi − lo); normal (mean μ, standard deviation σ) truncated to
//! [lo, hi], μ + σ Φ⁻¹(Φ(a) + u (Φ(b) − Φ(a))) with a = (lo − μ)/σ, b = (hi − μ)/σ; a choice of m
//! strings, the ⌊u m⌋-th.

use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// The seeded generator of a sweep.
pub struct Draws(Pcg64);

impl Draws {
    /// The generator for `seed`.
    pub fn new(seed: u64) -> Self {
        Draws(Pcg64::seed_from_u64(seed))
    }

    /// A uniform number in [0, 1): 53 random bits × 2⁻⁵³.
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform integer in 0..m (m ≥ 1), by rejection of the last partial block of 2⁶⁴.
    pub fn below(&mut self, m: u64) -> u64 {
        let m = m.max(1);
        let zone = u64::MAX - (u64::MAX % m + 1) % m;
        loop {
            let x = self.0.next_u64();
            if x <= zone {
                return x % m;
            }
        }
    }
}

/// Most points of a Sobol design.
pub const SOBOL_MAX_POINTS: usize = 1 << 16;

/// Most dimensions (sampled keys) of a Sobol design.
pub const SOBOL_MAX_DIMENSIONS: usize = sobol_burley::NUM_DIMENSIONS as usize;

/// How the unit points are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// A Latin hypercube.
    Latin,
    /// Independent uniforms.
    Random,
    /// An Owen-scrambled Sobol sequence (n ≤ [`SOBOL_MAX_POINTS`], d ≤
    /// [`SOBOL_MAX_DIMENSIONS`]; beyond them the points are NaN, which the plan refuses first).
    Sobol,
}

/// `n` points of `d` dimensions in [0, 1)^d, point-major (`points[i][k]`), laid out as
/// `layout` says.
pub fn unit_points(n: usize, d: usize, seed: u64, layout: Layout) -> Vec<Vec<f64>> {
    let mut draws = Draws::new(seed);
    let mut points = vec![vec![0.0; d]; n];
    if layout == Layout::Sobol {
        let fits = n <= SOBOL_MAX_POINTS && d <= SOBOL_MAX_DIMENSIONS;
        let scramble = (seed as u32) ^ ((seed >> 32) as u32);
        for (i, p) in points.iter_mut().enumerate() {
            for (k, x) in p.iter_mut().enumerate() {
                *x = if fits {
                    f64::from(sobol_burley::sample(i as u32, k as u32, scramble))
                } else {
                    f64::NAN
                };
            }
        }
        return points;
    }
    for k in 0..d {
        if layout == Layout::Latin {
            let mut perm: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                let j = draws.below(i as u64 + 1) as usize;
                perm.swap(i, j);
            }
            for (i, p) in points.iter_mut().enumerate() {
                p[k] = (perm[i] as f64 + draws.uniform()) / n as f64;
            }
        } else {
            for p in points.iter_mut() {
                p[k] = draws.uniform();
            }
        }
    }
    points
}

/// The standard normal distribution function Φ(x) = erfc(−x/√2)/2.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// The standard normal quantile Φ⁻¹(p) for p ∈ (0, 1): Acklam's rational approximation
/// (relative error 1.15 × 10⁻⁹) refined by one Halley step on Φ, to about 1 ulp; ±∞ at 0 and 1.
pub fn normal_quantile(p: f64) -> f64 {
    if !(p > 0.0) {
        return f64::NEG_INFINITY;
    }
    if !(p < 1.0) {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let low = 0.02425;
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    let x = if p < low {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    };
    // One Halley step: e = Φ(x) − p, u = e √(2π) exp(x²/2).
    let e = normal_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (x * x / 2.0).exp();
    x - u / (1.0 + x * u / 2.0)
}

/// The value at u ∈ [0, 1) of the normal distribution of mean `mean` and standard deviation
/// `sd` (> 0) truncated to [lo, hi], clamped into [lo, hi] against round-off.
pub fn truncated_normal(u: f64, mean: f64, sd: f64, lo: f64, hi: f64) -> f64 {
    let (a, b) = (normal_cdf((lo - mean) / sd), normal_cdf((hi - mean) / sd));
    (mean + sd * normal_quantile(a + u * (b - a))).clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_latin_hypercube_puts_one_point_in_every_stratum() {
        let (n, d) = (16, 3);
        let p = unit_points(n, d, 7, Layout::Latin);
        for k in 0..d {
            let mut strata: Vec<usize> = p.iter().map(|x| (x[k] * n as f64) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..n).collect::<Vec<_>>());
        }
        assert_eq!(
            p,
            unit_points(n, d, 7, Layout::Latin),
            "the same seed, the same points"
        );
        assert_ne!(p, unit_points(n, d, 8, Layout::Latin));
    }

    #[test]
    fn a_sobol_design_of_a_power_of_two_fills_each_dyadic_interval_once() {
        // The first 2^m points of a (scrambled) Sobol sequence are a (0, m, 1)-net in each
        // dimension: one point in each of the 2^m intervals [j/2^m, (j+1)/2^m).
        let n = 16;
        let p = unit_points(n, 4, 5, Layout::Sobol);
        for k in 0..4 {
            let mut cells: Vec<usize> = p.iter().map(|x| (x[k] * n as f64) as usize).collect();
            cells.sort();
            assert_eq!(cells, (0..n).collect::<Vec<_>>(), "dimension {k}");
        }
        assert_ne!(
            p,
            unit_points(n, 4, 6, Layout::Sobol),
            "another seed, another scrambling"
        );
    }

    #[test]
    fn the_normal_quantile_inverts_the_distribution_function() {
        // Φ(1.959963984540054) = 0.975 (the 95 % two-sided z value).
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-12);
        assert_eq!(normal_quantile(0.5), 0.0);
        for &p in &[1e-10, 0.001, 0.02, 0.3, 0.7, 0.99, 1.0 - 1e-9] {
            let x = normal_quantile(p);
            assert!(((normal_cdf(x) - p) / p).abs() < 1e-12, "{p}");
        }
        // Truncation: the median of N(0, 1) on [0, inf) is Φ⁻¹(0.75).
        let m = truncated_normal(0.5, 0.0, 1.0, 0.0, f64::INFINITY);
        assert!((m - 0.674_489_750_196_081_7).abs() < 1e-12, "{m}");
    }
}
