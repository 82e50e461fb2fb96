//! Translation waves: the solitary wave, eq. (66), and the free overfall, eq. (70).
//!
//! Both are first integrals of the same autonomous equation. Written as
//!
//! ```text
//! (y′)² = 2c (y − 1)² (a − K y)
//! ```
//!
//! the solitary wave has a = F0², c = 2/(λ(F0² − 1)) in χ = x/x0 (eq. 66), and the overfall with
//! critical approach has a = 1, c = 3/(2λ) in ς = x/h_c (eq. 70), λ = 3K/α in both. The first-order
//! form has a square-root branch point where a − K y = 0 (the solitary wave's crest), so the kernel
//! integrates its derivative, which is smooth everywhere,
//!
//! ```text
//! y″ = c [ 2 (y − 1)(a − K y) − K (y − 1)² ]
//! ```
//!
//! as the system (y, y′), starting on the first integral: at the crest y = F0²/K with y′ = 0 for
//! the wave, and at the boundary point with y′ = −(2c)^½ (1 − y)(1 − K y)^½ (depth falling towards
//! the brink) for the overfall. The right-hand side is a polynomial: + − × only.

use crate::error::{EndReason, check_range};
use crate::flow::check_alpha;
use crate::material::check_k;
use crate::ode::{FnOutput, Method, OdeSystem, State, Stop, integrate};
use crate::{Error, NoSolution, Real};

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

/// The system (y, y′) of the module documentation.
#[derive(Debug, Clone, Copy)]
struct TranslationOde<T> {
    c: T,
    a: T,
    k: T,
    /// Check a − K y ≥ 0 (off for the solitary wave, which starts exactly on that boundary).
    check_slope: bool,
}

impl<T: Real> OdeSystem<T, 2> for TranslationOde<T> {
    type Event = TranslationEvent;

    #[inline]
    fn rhs(&self, _x: T, s: &State<T, 2>) -> Option<State<T, 2>> {
        let d = s.x - T::ONE;
        let two = T::ONE + T::ONE;
        let ypp = self.c * (two * d * (self.a - self.k * s.x) - self.k * d * d);
        Some(State::<T, 2>::new(s.y, ypp))
    }

    fn check(&self, _x: T, s: &State<T, 2>) -> Option<TranslationEvent> {
        if !(s.x > T::ZERO) {
            Some(TranslationEvent::DepthVanished)
        } else if self.check_slope && self.a - self.k * s.x < T::ZERO {
            Some(TranslationEvent::NoRealSlope)
        } else {
            None
        }
    }
}

impl<T: Real> TranslationOde<T> {
    /// Integrates from (x0, y0, y0′) over `xs`, writing y into `ys`; a profile that stops early
    /// is [`NoSolution::ProfileEnds`].
    fn profile<M: Method<T>>(
        &self,
        method: &M,
        x0: T,
        start: State<T, 2>,
        xs: &[T],
        ys: &mut [T],
    ) -> Result<ProfileStats, Error> {
        let mut out = FnOutput {
            len: ys.len(),
            f: |i: usize, _x: T, s: &State<T, 2>| {
                if let Some(slot) = ys.get_mut(i) {
                    *slot = s.x;
                }
            },
        };
        let x_end = xs.last().copied().unwrap_or(x0);
        let run = integrate(method, self, x0, start, x_end, xs, &mut out)?;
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
        Err(NoSolution::ProfileEnds {
            at: run.x.to_f64(),
            depth: run.y.x.to_f64(),
            target: xs.last().map_or(f64::NAN, |x| x.to_f64()),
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
        check_range("froude", froude, 0.0, false, 1e3, true, "0 < froude <= 1e3")?;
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
            check_range("chi", c0, 0.0, true, 1e6, true, "0 <= chi (from the crest)")?;
        }
        let f2 = self.froude.sq();
        let two = T::from_u32(2);
        let ode = TranslationOde {
            c: two / (self.lambda() * (f2 - T::ONE)),
            a: f2,
            k: self.k,
            check_slope: false,
        };
        let start = State::<T, 2>::new(self.crest(), T::ZERO);
        ode.profile(method, T::ZERO, start, chi, y)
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
        check_range("bc_s", bc_s, -1e4, true, 1e4, true, "-1e4 <= s <= 1e4")?;
        check_range(
            "bc_y",
            bc_y,
            0.0,
            false,
            1.0,
            false,
            "0 < y < 1 (the depth falls below critical towards the brink)",
        )?;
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
        let c = T::from_u32(3) / (T::from_u32(2) * self.lambda());
        let ode = TranslationOde {
            c,
            a: T::ONE,
            k: self.k,
            check_slope: true,
        };
        let two = T::from_u32(2);
        let slope = -(two * c).sqrt() * (T::ONE - self.bc_y) * (T::ONE - self.k * self.bc_y).sqrt();
        let start = State::<T, 2>::new(self.bc_y, slope);
        ode.profile(method, self.bc_s, start, s, y)
    }
}
