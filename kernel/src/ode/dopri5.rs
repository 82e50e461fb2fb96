//! The embedded Dormand-Prince 5(4) pair with error control and dense output.
//!
//! Dormand & Prince (1980), *J. Comput. Appl. Math.* 6, 19-26; the continuous extension of order
//! four is Shampine's (1986), as in Hairer's DOPRI5. Seven stages, the seventh at (x + h, y1), so
//! it is the next step's first stage (FSAL): six new evaluations per attempt.
//!
//! ```text
//! c  | a
//! 0    |
//! 1/5  | 1/5
//! 3/10 | 3/40        9/40
//! 4/5  | 44/45      −56/15      32/9
//! 8/9  | 19372/6561 −25360/2187 64448/6561 −212/729
//! 1    | 9017/3168  −355/33     46732/5247  49/176  −5103/18656
//! 1    | 35/384      0          500/1113    125/192 −2187/6784    11/84
//! ```
//!
//! The fifth-order solution (the last row) advances; the difference to the embedded fourth-order
//! one, e = h Σ eᵢ kᵢ, estimates the local error. A step is accepted when the weighted RMS norm
//! ‖e / (atol + rtol·max(|y|, |y1|))‖ ≤ 1, and the next step is h·clamp(0.9·err^(−1/5), 0.2, 5)
//! (never growing right after a rejection).

use super::{Attempt, Dense, FirstStep, Method, OdeSystem, State, error_norm, eval};
use crate::{Error, Real, limits};

/// Dormand-Prince 5(4) with error control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DormandPrince<T> {
    /// Relative tolerance, in [4 ε, 0.1] (ε the scalar's machine epsilon).
    pub rtol: T,
    /// Absolute tolerance, > 0, in the units of the state.
    pub atol: T,
    /// Largest step (> 0); `T::MAX` for no limit.
    pub h_max: T,
    /// First step; `None` lets the method choose (Hairer's starting-step heuristic).
    pub h_init: Option<T>,
    /// Budget of step attempts.
    pub max_steps: u32,
}

impl<T: Real> DormandPrince<T> {
    /// Tolerances `rtol` and `atol`, no step limit, an automatic first step, 200 000 attempts.
    pub fn new(rtol: T, atol: T) -> Self {
        DormandPrince {
            rtol,
            atol,
            h_max: T::MAX,
            h_init: None,
            max_steps: 200_000,
        }
    }
}

// Butcher tableau, error weights eᵢ = bᵢ − b̂ᵢ, and dense-output weights dᵢ.
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

impl<T: Real> Method<T> for DormandPrince<T> {
    fn max_steps(&self) -> u32 {
        self.max_steps
    }

    fn validate(&self) -> Result<(), Error> {
        // Compared in T, so that the documented bounds hold for the rounded values.
        let rtol = self.rtol;
        let four_eps = T::from_u32(4) * T::EPSILON;
        if !(rtol.is_finite() && rtol >= four_eps && rtol <= T::from_f64(limits::RTOL_MAX)) {
            return Err(Error::invalid("rtol", rtol.to_f64(), limits::RTOL_TEXT));
        }
        limits::ATOL.check("atol", self.atol)?;
        if !(self.h_max > T::ZERO) {
            return Err(Error::invalid("h_max", self.h_max.to_f64(), "h_max > 0"));
        }
        if let Some(h) = self.h_init {
            limits::STEP.check("h_init", h)?;
        }
        if self.max_steps == 0 {
            return Err(Error::invalid("max_steps", 0.0, "max_steps >= 1"));
        }
        Ok(())
    }

    fn first_step<S: OdeSystem<T, N>, const N: usize>(
        &self,
        sys: &S,
        x0: T,
        y0: &State<T, N>,
        f0: &State<T, N>,
        x_end: T,
    ) -> Result<FirstStep<T>, Error> {
        self.validate()?;
        let span = x_end - x0;
        let dir = if span < T::ZERO { -T::ONE } else { T::ONE };
        let limit = span.abs().min(self.h_max);
        let start = |h: T| FirstStep {
            h: dir * h,
            count: None,
        };
        if let Some(h) = self.h_init {
            return Ok(start(h.min(limit)));
        }
        // Hairer, Nørsett & Wanner (1993), sec. II.4: h from ‖y0‖/‖f0‖, refined by one Euler step.
        let zero = State::<T, N>::from_element(T::ZERO);
        let d0 = error_norm(y0, &zero, y0, self.rtol, self.atol);
        let d1 = error_norm(f0, &zero, y0, self.rtol, self.atol);
        let small = T::from_f64(1e-5);
        let mut h0 = if d0 < small || d1 < small {
            T::from_f64(1e-6)
        } else {
            T::from_f64(0.01) * d0 / d1
        };
        h0 = h0.min(limit);
        let h1 = match eval(sys, x0 + dir * h0, &(y0 + f0 * (dir * h0))) {
            Some(f1) => {
                let d2 = error_norm(&(f1 - f0), &zero, y0, self.rtol, self.atol) / h0;
                let d = d1.max(d2);
                if d <= T::from_f64(1e-15) {
                    (h0 * T::from_f64(1e-3)).max(T::from_f64(1e-6))
                } else {
                    (T::from_f64(0.01) / d).fifth_root()
                }
            }
            None => h0 * T::from_f64(0.01),
        };
        // The heuristic can propose a step far below what the scalar resolves (a zero component
        // with a tiny atol makes ‖f0‖ huge); start no lower than 1024 times the driver's smallest
        // step, and let error control shrink it if it must.
        let floor = T::from_u32(1024 * 16) * T::EPSILON * x0.abs().max(T::ONE);
        let h = (h0 * T::from_u32(100)).min(h1).max(floor).min(limit);
        Ok(start(h))
    }

    fn attempt<S: OdeSystem<T, N>, const N: usize>(
        &self,
        sys: &S,
        x: T,
        y: &State<T, N>,
        k1: &State<T, N>,
        h: T,
    ) -> Attempt<T, N> {
        let c = T::from_f64;
        let mut evaluations = 0;
        let mut stage = |xs: T, ys: State<T, N>| {
            evaluations += 1;
            eval(sys, xs, &ys)
        };
        let stages = (|| {
            let k2 = stage(x + h * c(C2), y + k1 * (h * c(A21)))?;
            let k3 = stage(x + h * c(C3), y + (k1 * c(A31) + k2 * c(A32)) * h)?;
            let k4 = stage(
                x + h * c(C4),
                y + (k1 * c(A41) + k2 * c(A42) + k3 * c(A43)) * h,
            )?;
            let k5 = stage(
                x + h * c(C5),
                y + (k1 * c(A51) + k2 * c(A52) + k3 * c(A53) + k4 * c(A54)) * h,
            )?;
            let k6 = stage(
                x + h,
                y + (k1 * c(A61) + k2 * c(A62) + k3 * c(A63) + k4 * c(A64) + k5 * c(A65)) * h,
            )?;
            let y1 = y + (k1 * c(B1) + k3 * c(B3) + k4 * c(B4) + k5 * c(B5) + k6 * c(B6)) * h;
            let k7 = stage(x + h, y1)?;
            Some((k3, k4, k5, k6, y1, k7))
        })();
        let Some((k3, k4, k5, k6, y1, k7)) = stages else {
            return Attempt::Singular { evaluations };
        };
        let e = (k1 * c(E1) + k3 * c(E3) + k4 * c(E4) + k5 * c(E5) + k6 * c(E6) + k7 * c(E7)) * h;
        let err = error_norm(&e, y, &y1, self.rtol, self.atol);
        let safety = c(0.9);
        let (fac_min, fac_max) = (c(0.2), c(5.0));
        let root = err.fifth_root();
        let fac = if root > T::ZERO {
            (safety / root).min(fac_max).max(fac_min)
        } else {
            fac_max
        };
        let h_limit = self.h_max;
        if err <= T::ONE && err.is_finite() {
            let dy = y1 - y;
            let r2 = k1 * h - dy;
            let r3 = dy - k7 * h - r2;
            let r4 =
                (k1 * c(D1) + k3 * c(D3) + k4 * c(D4) + k5 * c(D5) + k6 * c(D6) + k7 * c(D7)) * h;
            let next = (h * fac).abs().min(h_limit);
            let dir = if h < T::ZERO { -T::ONE } else { T::ONE };
            Attempt::Accept {
                y: y1,
                f: k7,
                dense: Dense {
                    x,
                    h,
                    r: [*y, dy, r2, r3, r4],
                },
                next_h: dir * next,
                evaluations,
            }
        } else {
            let shrink = if err.is_finite() {
                fac.min(T::ONE)
            } else {
                fac_min
            };
            Attempt::Reject {
                next_h: h * shrink,
                evaluations,
            }
        }
    }
}
