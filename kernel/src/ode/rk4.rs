//! Classic fourth-order Runge-Kutta with a fixed step: the method the paper used for eqs. (66),
//! (70) and (74)-(75) (Press et al. 2007).
//!
//! ```text
//! k1 = f(x, y)
//! k2 = f(x + h/2, y + h/2 k1)
//! k3 = f(x + h/2, y + h/2 k2)
//! k4 = f(x + h,   y + h k3)
//! y1 = y + h/6 (k1 + 2 k2 + 2 k3 + k4)          local error O(h⁵), global O(h⁴)
//! ```
//!
//! The interval is divided into n = ⌈|x_end − x0| / step⌉ equal steps, so the last step lands
//! on x_end. f(x + h, y1) is evaluated once per step and serves both as the next step's k1 and as
//! the end slope of the cubic Hermite interpolant used for output between steps: four
//! evaluations per step in all.

use super::{Attempt, Dense, FirstStep, Method, OdeSystem, State, eval};
use crate::{Error, Real, limits};

/// Classic RK4 with a fixed step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4<T> {
    /// Nominal step size (> 0); the actual step divides the interval evenly and is at most this.
    pub step: T,
    /// Step budget: an interval that needs more steps is an error.
    pub max_steps: u32,
}

impl<T: Real> Rk4<T> {
    /// RK4 with nominal step `step` and a budget of one million steps.
    pub fn new(step: T) -> Self {
        Rk4 {
            step,
            max_steps: 1_000_000,
        }
    }
}

impl<T: Real> Rk4<T> {
    /// n = ⌈|x_end − x0| / step⌉ (at least 1), or an error if it exceeds the budget.
    fn steps(&self, x0: T, x_end: T) -> Result<u32, Error> {
        self.validate()?;
        let step = self.step.to_f64();
        let span = (x_end - x0).to_f64();
        let n = libm::ceil(libm::fabs(span) / step * (1.0 - 1e-12)).max(1.0);
        if n > self.max_steps as f64 {
            return Err(Error::invalid(
                "step",
                step,
                "at least |x_end - x0| / max_steps (the step budget)",
            ));
        }
        Ok(n as u32)
    }
}

impl<T: Real> Method<T> for Rk4<T> {
    fn max_steps(&self) -> u32 {
        self.max_steps
    }

    fn validate(&self) -> Result<(), Error> {
        limits::STEP.check("step", self.step)?;
        if self.max_steps == 0 {
            return Err(Error::invalid("max_steps", 0.0, "max_steps >= 1"));
        }
        Ok(())
    }

    fn check_interval(&self, x0: T, x_end: T) -> Result<(), Error> {
        self.steps(x0, x_end).map(|_| ())
    }

    fn first_step<S: OdeSystem<T, N>, const N: usize>(
        &self,
        _sys: &S,
        x0: T,
        _y0: &State<T, N>,
        _f0: &State<T, N>,
        x_end: T,
    ) -> Result<FirstStep<T>, Error> {
        let n = self.steps(x0, x_end)?;
        Ok(FirstStep {
            h: (x_end - x0) / T::from_u32(n),
            count: Some(n),
        })
    }

    fn attempt<S: OdeSystem<T, N>, const N: usize>(
        &self,
        sys: &S,
        x: T,
        y: &State<T, N>,
        k1: &State<T, N>,
        h: T,
    ) -> Attempt<T, N> {
        let half = T::from_f64(0.5);
        let six = T::from_u32(6);
        let two = T::from_u32(2);
        let xm = x + h * half;
        let x1 = x + h;
        let stages = (|| {
            let k2 = eval(sys, xm, &(y + k1 * (h * half)))?;
            let k3 = eval(sys, xm, &(y + k2 * (h * half)))?;
            let k4 = eval(sys, x1, &(y + k3 * h))?;
            // h (Σ)/6 rather than (h/6) Σ: in fixed point h/6 has only the absolute resolution
            // of the scalar (1.2e-10 of h/6 = 1.7e-4 is a relative error of 7e-7 in every
            // increment, which adds up over the steps); the product keeps it relative.
            let y1 = y + (k1 + (k2 + k3) * two + k4) * h / six;
            let f1 = eval(sys, x1, &y1)?;
            Some((y1, f1))
        })();
        match stages {
            Some((y1, f1)) => Attempt::Accept {
                dense: Dense::hermite(x, h, y, k1, &y1, &f1),
                y: y1,
                f: f1,
                next_h: h,
                evaluations: 4,
            },
            None => Attempt::Singular { evaluations: 4 },
        }
    }
}
