//! Translation waves: the solitary wave, eq. (66), and the free overfall, eq. (70).
//!
//! Both are the same first-order equation,
//!
//! ```text
//! (y′)² = r² (y − 1)² (a − K y)
//! ```
//!
//! with a = F0², r² = 4/(λ(F0² − 1)) in χ = x/x0 for the solitary wave (eq. 66), and a = 1,
//! r² = 3/λ in ς = x/h_c for the overfall with critical approach flow (eq. 70); λ = 3K/α.
//!
//! # How it is integrated
//!
//! Two obvious forms are poor numerically. The square root of (66) has a branch point at the
//! wave's crest (a − K y = 0, where y′ = 0 and the solution is not unique), and its derivative,
//! y″ = (r²/2)[2(y − 1)(a − K y) − K(y − 1)²], admits a growing mode at the saddle y = 1 that the
//! first integral excludes: rounding excites it, and it is amplified like e^(μ|x|) in the tail.
//! The kernel instead integrates (66) itself in the variable s = (a − K y)^½, which turns it into
//!
//! ```text
//! s′ = σ (r/2) (b² − s²),    b² = a − K,    y = 1 + (b² − s²)/K
//! ```
//!
//! with σ = +1 for the solitary wave (y > 1, falling away from the crest, where s = 0) and
//! σ = −1 for the overfall (y < 1, falling towards the brink). The equation is regular at the
//! crest (s′ = r b²/2 there), the undisturbed depth is an equilibrium of it (s = b), it keeps the
//! first integral exactly by construction, and its right-hand side is a polynomial: + − × only.
//! One state variable, one evaluation per stage.
//!
//! The state carried is not s but its distance from the undisturbed depth, v = s − b̃ with
//! b̃ = (max(b², 0))^½, so that
//!
//! ```text
//! v′ = σ (r/2) (e − v (v + 2 b̃)),    y − 1 = (e − v (v + 2 b̃))/K,    e = b² − b̃²
//! ```
//!
//! (e is 0, up to rounding, for b² ≥ 0, and b² for b² < 0, an overfall with K > 1). Both
//! profiles live close to y = 1 at one end: the solitary wave's tail, and the overfall's boundary
//! point (y = 0.998 in the paper, s − b = 0.0009). Carried as s, that distance would have the
//! absolute resolution of the scalar at s ≈ b (4e-8 in f32, a relative error of 4e-5 in the
//! distance that sets the whole overfall profile); carried as v it has the scalar's relative
//! resolution. The initial v is formed without cancellation, v0 = (K(1 − y0) + e)/(s0 + b̃).
//!
//! The depth vanishes where y = 0; going upstream of an overfall with K > 1, s reaches 0
//! (y = 1/K) where (70) stops having a real slope. Both are events that end the profile.

use crate::error::EndReason;
use crate::flow::check_alpha;
use crate::material::check_k;
use crate::ode::{FnOutput, Method, OdeSystem, State, Stop, integrate};
use crate::{Error, NoSolution, Real, limits};

/// Statistics of one integrated profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ProfileStats {
    /// Accepted steps.
    pub steps: u32,
    /// Rejected step attempts.
    pub rejected: u32,
    /// Right-hand-side evaluations.
    pub evaluations: u32,
}

/// Why a translation-wave profile stopped early.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TranslationEvent {
    /// y fell to zero.
    DepthVanished,
    /// a − K y < 0: the first integral has no real slope there.
    NoRealSlope,
}

/// Eq. (66)/(70) in the variable v = (a − K y)^½ − b̃ (module documentation).
#[derive(Debug, Clone, Copy)]
struct TranslationOde<T> {
    /// σ r/2.
    rate: T,
    /// b̃ = (max(b², 0))^½.
    b: T,
    /// e = b² − b̃².
    e: T,
    /// a.
    a: T,
    /// K.
    k: T,
    /// The overfall checks s ≥ 0; the solitary wave starts on s = 0 and moves away from it.
    check_slope: bool,
}

impl<T: Real> TranslationOde<T> {
    /// b² − s² = e − v (v + 2 b̃) for the state v.
    #[inline]
    fn gap(&self, v: T) -> T {
        self.e - v * (v + self.b + self.b)
    }

    /// The depth y = 1 + (b² − s²)/K for the state v.
    #[inline]
    fn depth(&self, v: T) -> T {
        T::ONE + self.gap(v) / self.k
    }
}

impl<T: Real> OdeSystem<T, 1> for TranslationOde<T> {
    type Event = TranslationEvent;

    #[inline]
    fn rhs(&self, _x: T, v: &State<T, 1>) -> Option<State<T, 1>> {
        Some(State::<T, 1>::new(self.rate * self.gap(v.x)))
    }

    fn check(&self, _x: T, v: &State<T, 1>) -> Option<TranslationEvent> {
        if !(self.depth(v.x) > T::ZERO) {
            Some(TranslationEvent::DepthVanished)
        } else if self.check_slope && v.x + self.b < T::ZERO {
            Some(TranslationEvent::NoRealSlope)
        } else {
            None
        }
    }
}

impl<T: Real> TranslationOde<T> {
    /// σ = +1 (solitary wave) or −1 (overfall); r² as in the module documentation.
    fn new(a: T, k: T, r2: T, solitary: bool) -> Self {
        let half_r = r2.sqrt() / T::from_u32(2);
        let b2 = a - k;
        let b = b2.max(T::ZERO).sqrt();
        TranslationOde {
            rate: if solitary { half_r } else { -half_r },
            b,
            e: b2 - b * b,
            a,
            k,
            check_slope: !solitary,
        }
    }

    /// Integrates from y(x0) = `y0` over `xs`, writing y into `ys`; a profile that stops early
    /// is [`NoSolution::ProfileEnds`].
    fn profile<M: Method<T>>(
        &self,
        method: &M,
        x0: T,
        y0: T,
        xs: &[T],
        ys: &mut [T],
    ) -> Result<ProfileStats, Error> {
        let mut out = FnOutput {
            len: ys.len(),
            f: |i: usize, _x: T, s: &State<T, 1>| {
                if let Some(slot) = ys.get_mut(i) {
                    *slot = self.depth(s.x);
                }
            },
        };
        // v0 = s0 − b̃ without cancellation: s0² − b̃² = K (1 − y0) + e. The solitary wave
        // starts at its crest, s0 = 0, v0 = −b̃ exactly.
        let s0 = (self.a - self.k * y0).max(T::ZERO).sqrt();
        let sum = s0 + self.b;
        let v0 = if !self.check_slope {
            -self.b
        } else if sum > T::ZERO {
            (self.k * (T::ONE - y0) + self.e) / sum
        } else {
            T::ZERO
        };
        let x_end = xs.last().copied().unwrap_or(x0);
        let run = integrate(
            method,
            self,
            x0,
            State::<T, 1>::new(v0),
            x_end,
            xs,
            &mut out,
        )?;
        let stats = ProfileStats {
            steps: run.steps,
            rejected: run.rejected,
            evaluations: run.evaluations,
        };
        let reason = match run.stop {
            Stop::Reached => return Ok(stats),
            Stop::Event(TranslationEvent::DepthVanished) => EndReason::DepthVanished,
            Stop::Event(TranslationEvent::NoRealSlope) => EndReason::NoRealSlope,
            Stop::Singular => EndReason::Singular,
            Stop::StepSizeUnderflow => EndReason::StepSizeUnderflow,
            Stop::StepLimit => EndReason::StepLimit,
        };
        // A wild step (an unstable fixed step) can leave a finite state whose depth overflows.
        let depth = self.depth(run.y.x).to_f64();
        Err(NoSolution::ProfileEnds {
            at: run.x.to_f64(),
            depth: if depth.is_finite() { depth } else { 0.0 },
            target: x_end.to_f64(),
            reason,
        }
        .into())
    }
}

/// A granular (or water, K = 1) solitary wave, eq. (66), validated: F0 > 1 and F0² > K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolitaryWave<T> {
    froude: T,
    k: T,
    alpha: T,
}

impl<T: Real> SolitaryWave<T> {
    /// The wave of undisturbed Froude number `froude` = q (g h0³)^(−½), earth pressure `k` and
    /// dispersion coefficient `alpha` (3: the paper's theory, 4: enhanced gravity).
    ///
    /// Errors: invalid inputs, and [`NoSolution::NoSolitaryWave`] where F0 ≤ 1 or F0² ≤ K (the
    /// paper: "solitary waves are damped for the limiting case K = F0²").
    pub fn new(froude: T, k: T, alpha: T) -> Result<Self, Error> {
        limits::FROUDE.check("froude", froude)?;
        check_k(k)?;
        check_alpha(alpha)?;
        let f2 = froude.sq();
        if !(froude > T::ONE) || !(f2 > k) {
            return Err(NoSolution::NoSolitaryWave {
                froude: froude.to_f64(),
                k: k.to_f64(),
            }
            .into());
        }
        // A fixed-point scalar cannot hold every valid crest (F0 = 1e3, K = 1e-4: 1e10).
        if !(f2 / k).is_finite() {
            return Err(Error::invalid(
                "froude",
                froude.to_f64(),
                "a crest height F0^2/K inside the scalar's range (fixed point I32F32: 2.1e9)",
            ));
        }
        Ok(SolitaryWave { froude, k, alpha })
    }

    /// Crest height y_max = F0²/K (as h/h0).
    pub fn crest(&self) -> T {
        self.froude.sq() / self.k
    }

    /// λ = 3K/α.
    pub fn lambda(&self) -> T {
        T::from_u32(3) * self.k / self.alpha
    }

    /// Length scale x0/h0 = 2 F0 [3 (F0² − 1)]^(−½): x = χ x0.
    pub fn length_scale(&self) -> T {
        let two = T::from_u32(2);
        two * self.froude / (T::from_u32(3) * (self.froude.sq() - T::ONE)).sqrt()
    }

    /// Integrates eq. (66) from the crest χ = 0 over the abscissae `chi` (ordered, ≥ 0), writing
    /// y = h/h0 into `y` (same length). The profile is symmetric: y(−χ) = y(χ).
    pub fn profile<M: Method<T>>(
        &self,
        method: &M,
        chi: &[T],
        y: &mut [T],
    ) -> Result<ProfileStats, Error> {
        if let Some(&c0) = chi.first() {
            limits::CHI.check("chi", c0)?;
        }
        let f2 = self.froude.sq();
        let r2 = T::from_u32(4) / (self.lambda() * (f2 - T::ONE));
        let ode = TranslationOde::new(f2, self.k, r2, true);
        // At the crest s = (F0² − K y_max)^½ = 0, v = −b.
        ode.profile(method, T::ZERO, self.crest(), chi, y)
    }
}

/// A free overfall with critical approach flow, eq. (70), through a boundary point, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overfall<T> {
    k: T,
    alpha: T,
    bc_s: T,
    bc_y: T,
}

impl<T: Real> Overfall<T> {
    /// Earth pressure `k`, dispersion coefficient `alpha` and boundary point y(`bc_s`) = `bc_y`
    /// (ς = x/h_c, y = h/h_c, eq. 69), with 0 < y < 1 and 1 − K y > 0. The paper's cases:
    /// K = 1 with y(−3.5) = 0.958, and K = 0.6 or 0.75 with y(−3.5) = 0.998.
    pub fn new(k: T, alpha: T, bc_s: T, bc_y: T) -> Result<Self, Error> {
        check_k(k)?;
        check_alpha(alpha)?;
        limits::BC_S.check("bc_s", bc_s)?;
        limits::BC_Y.check("bc_y", bc_y)?;
        if !(T::ONE - k * bc_y > T::ZERO) {
            return Err(Error::invalid(
                "bc_y",
                bc_y.to_f64(),
                "0 < y < 1/K (eq. 70 has no real slope for K y >= 1)",
            ));
        }
        Ok(Overfall {
            k,
            alpha,
            bc_s,
            bc_y,
        })
    }

    /// λ = 3K/α.
    pub fn lambda(&self) -> T {
        T::from_u32(3) * self.k / self.alpha
    }

    /// Integrates eq. (70) from the boundary point over the abscissae `s` (ordered away from
    /// `bc_s`, in either direction), writing y = h/h_c into `y` (same length).
    ///
    /// A profile whose depth vanishes (or, for K > 1 going upstream, reaches y = 1/K) before the
    /// last abscissa is [`NoSolution::ProfileEnds`], with the place it ends.
    pub fn profile<M: Method<T>>(
        &self,
        method: &M,
        s: &[T],
        y: &mut [T],
    ) -> Result<ProfileStats, Error> {
        let r2 = T::from_u32(3) / self.lambda();
        let ode = TranslationOde::new(T::ONE, self.k, r2, false);
        ode.profile(method, self.bc_s, self.bc_y, s, y)
    }
}
