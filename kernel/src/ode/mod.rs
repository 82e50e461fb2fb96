//! ODE integrators for systems of fixed dimension: y' = f(x, y), y ∈ ℝᴺ.
//!
//! The paper integrates its steady problems, eqs. (66), (70) and (74)-(75), with the classic
//! fourth-order Runge-Kutta method. Two methods share one driver here:
//!
//! * [`Rk4`]: classic RK4 with a fixed step (the paper's method);
//! * [`DormandPrince`]: the embedded Dormand-Prince 5(4) pair with local error control and its
//!   fourth-order continuous extension.
//!
//! One calling convention for all methods (see [`integrate`]):
//!
//! * the state is a nalgebra `SVector` (the alias [`State`]), so its size is part of the type
//!   and no storage is allocated;
//! * the caller gives the interval [x0, x_end], the output abscissae `xs` inside it and the
//!   storage `ys` they are written into; output between steps comes from the method's continuous
//!   extension (cubic Hermite for RK4, the Dormand-Prince quartic), so the steps, and the
//!   solution, do not depend on where output is asked for;
//! * the system may declare events ([`OdeSystem::check`]): a state outside its valid region stops
//!   the integration, the boundary is located by bisection on the continuous extension, and the
//!   caller gets the reason in [`Run::stop`];
//! * a right-hand side that is singular (it returns `None`) or not finite never reaches the
//!   output: the adaptive method shrinks its step, the fixed-step method stops;
//! * every loop is bounded: a step budget, a rejection budget inside it, and at most 64 bisections
//!   to locate an event.
//!
//! Invalid settings (a non-positive tolerance, an unordered output grid) are [`Error`]s; running
//! into an event or a singularity is not an error of the integrator but an outcome, reported in
//! [`Run`], which the problem that called it turns into its own error where that is one.

mod dopri5;
mod rk4;

pub use dopri5::DormandPrince;
pub use rk4::Rk4;

use crate::{Error, Real};
use nalgebra::SVector;

/// The state vector of an N-dimensional system.
pub type State<T, const N: usize> = SVector<T, N>;

/// A system y' = f(x, y) of fixed dimension `N`.
pub trait OdeSystem<T: Real, const N: usize> {
    /// What an event reports (use `()` for a system without events).
    type Event: Copy + core::fmt::Debug + PartialEq;

    /// The right-hand side f(x, y), or `None` where the system is singular (a vanishing depth, a
    /// square root of a negative number).
    fn rhs(&self, x: T, y: &State<T, N>) -> Option<State<T, N>>;

    /// Checked after every accepted step: `Some(event)` if the state is outside the region where
    /// the integration should continue. The boundary is then located by bisection.
    fn check(&self, _x: T, _y: &State<T, N>) -> Option<Self::Event> {
        None
    }
}

/// Why an integration stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop<E> {
    /// It reached the last output abscissa.
    Reached,
    /// The system's [`OdeSystem::check`] reported an event.
    Event(E),
    /// The right-hand side became singular or non-finite and no smaller step helped.
    Singular,
    /// The adaptive step fell below the resolution of the scalar at the current x.
    StepSizeUnderflow,
    /// The step budget ran out.
    StepLimit,
}

/// The outcome of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Run<T: Real, const N: usize, E> {
    /// Why it stopped.
    pub stop: Stop<E>,
    /// Where it stopped: the last abscissa for [`Stop::Reached`], the located boundary for an
    /// event, the last good point otherwise.
    pub x: T,
    /// The state at `x`.
    pub y: State<T, N>,
    /// How many entries of `ys` were written (all with `xs` before `x`).
    pub written: usize,
    /// Accepted steps.
    pub steps: u32,
    /// Rejected step attempts.
    pub rejected: u32,
    /// Right-hand-side evaluations.
    pub evaluations: u32,
}

impl<T: Real, const N: usize, E> Run<T, N, E> {
    /// `true` if the integration reached its end.
    pub fn reached(&self) -> bool {
        matches!(self.stop, Stop::Reached)
    }
}

/// The continuous extension of one step from x to x + h, in the form
/// y(θ) = r₀ + θ(r₁ + (1−θ)(r₂ + θ(r₃ + (1−θ) r₄))), θ ∈ [0, 1]
/// (Hairer, Nørsett & Wanner, *Solving ODEs I*, sec. II.6). With r₄ = 0 it is the cubic Hermite
/// interpolant through (y₀, f₀) and (y₁, f₁).
#[derive(Debug, Clone, Copy)]
pub struct Dense<T: Real, const N: usize> {
    x: T,
    h: T,
    r: [State<T, N>; 5],
}

impl<T: Real, const N: usize> Dense<T, N> {
    /// Cubic Hermite interpolant of a step from (x, y0, f0) to (x + h, y1, f1).
    pub fn hermite(
        x: T,
        h: T,
        y0: &State<T, N>,
        f0: &State<T, N>,
        y1: &State<T, N>,
        f1: &State<T, N>,
    ) -> Self {
        let dy = y1 - y0;
        let r2 = f0 * h - dy;
        let r3 = dy - f1 * h - r2;
        Dense {
            x,
            h,
            r: [*y0, dy, r2, r3, State::<T, N>::from_element(T::ZERO)],
        }
    }

    /// The interpolated state at x + θh.
    pub fn at(&self, theta: T) -> State<T, N> {
        let one_m = T::ONE - theta;
        let [r0, r1, r2, r3, r4] = &self.r;
        r0 + (r1 + (r2 + (r3 + r4 * one_m) * theta) * one_m) * theta
    }

    /// The abscissa x + θh.
    pub fn x_at(&self, theta: T) -> T {
        self.x + theta * self.h
    }
}

/// The result of one step attempt of a [`Method`].
#[derive(Debug, Clone, Copy)]
pub enum Attempt<T: Real, const N: usize> {
    /// The step is accepted.
    Accept {
        /// The state at x + h.
        y: State<T, N>,
        /// f(x + h, y), reused as the first stage of the next step.
        f: State<T, N>,
        /// The step's continuous extension.
        dense: Dense<T, N>,
        /// Proposed next step (signed).
        next_h: T,
        /// Right-hand-side evaluations spent.
        evaluations: u32,
    },
    /// The local error was too large; try again with `next_h`.
    Reject {
        /// Proposed retry step (signed).
        next_h: T,
        /// Right-hand-side evaluations spent.
        evaluations: u32,
    },
    /// A stage was singular or non-finite.
    Singular {
        /// Right-hand-side evaluations spent.
        evaluations: u32,
    },
}

/// How an integration starts: the first (signed) step and, for a fixed-step method, the number of
/// equal steps the interval is divided into.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstStep<T> {
    /// The first step, signed in the direction of integration.
    pub h: T,
    /// `Some(n)` for a fixed-step method: step k ends at x0 + k h and step n at x_end exactly
    /// (no accumulation of rounding in x). A singular stage then stops the integration instead
    /// of being retried with a smaller step.
    pub count: Option<u32>,
}

/// A one-step method the driver [`integrate`] can run.
pub trait Method<T: Real> {
    /// Largest number of step attempts (accepted and rejected) in one integration.
    fn max_steps(&self) -> u32;

    /// Checks the settings that do not depend on the interval.
    fn validate(&self) -> Result<(), Error>;

    /// Checks the settings against the interval from `x0` to `x_end` (a fixed-step method's
    /// budget); called before anything is integrated, even if nothing needs to be.
    fn check_interval(&self, _x0: T, _x_end: T) -> Result<(), Error> {
        Ok(())
    }

    /// The start of an integration from `x0` towards `x_end` (≠ x0), where f(x0, y0) = `f0`;
    /// an error if the interval needs more steps than the budget.
    fn first_step<S: OdeSystem<T, N>, const N: usize>(
        &self,
        sys: &S,
        x0: T,
        y0: &State<T, N>,
        f0: &State<T, N>,
        x_end: T,
    ) -> Result<FirstStep<T>, Error>;

    /// One attempt of a step of (signed) size `h` from (x, y) with f(x, y) = `f`.
    fn attempt<S: OdeSystem<T, N>, const N: usize>(
        &self,
        sys: &S,
        x: T,
        y: &State<T, N>,
        f: &State<T, N>,
        h: T,
    ) -> Attempt<T, N>;
}

/// Where an integration writes its output: entry `i` receives the state at `xs[i]`.
///
/// Implemented for a slice of states, and by [`FnOutput`] for any closure, so a problem can write
/// derived quantities (a depth, a bed pressure) straight into the caller's storage.
pub trait Output<T: Real, const N: usize> {
    /// Number of entries.
    fn len(&self) -> usize;
    /// `true` if there are no entries.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Writes the state `y` at abscissa `x` into entry `i` (< `len()`).
    fn write(&mut self, i: usize, x: T, y: &State<T, N>);
}

impl<T: Real, const N: usize> Output<T, N> for [State<T, N>] {
    fn len(&self) -> usize {
        <[State<T, N>]>::len(self)
    }
    fn write(&mut self, i: usize, _x: T, y: &State<T, N>) {
        if let Some(slot) = self.get_mut(i) {
            *slot = *y;
        }
    }
}

impl<T: Real, const N: usize, const L: usize> Output<T, N> for [State<T, N>; L] {
    fn len(&self) -> usize {
        L
    }
    fn write(&mut self, i: usize, x: T, y: &State<T, N>) {
        self.as_mut_slice().write(i, x, y);
    }
}

/// An [`Output`] of `len` entries that calls a closure for each.
pub struct FnOutput<F> {
    /// Number of entries.
    pub len: usize,
    /// Called as `f(i, x, y)`.
    pub f: F,
}

impl<T: Real, const N: usize, F: FnMut(usize, T, &State<T, N>)> Output<T, N> for FnOutput<F> {
    fn len(&self) -> usize {
        self.len
    }
    fn write(&mut self, i: usize, x: T, y: &State<T, N>) {
        if i < self.len {
            (self.f)(i, x, y);
        }
    }
}

/// f(x, y), or `None` if the system is singular there or any component is not finite.
#[inline]
pub(crate) fn eval<T: Real, S: OdeSystem<T, N>, const N: usize>(
    sys: &S,
    x: T,
    y: &State<T, N>,
) -> Option<State<T, N>> {
    let f = sys.rhs(x, y)?;
    if all_finite(&f) { Some(f) } else { None }
}

/// `true` if every component is finite.
#[inline]
pub fn all_finite<T: Real, const N: usize>(y: &State<T, N>) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// Most bisections used to locate an event on a step's continuous extension.
pub const MAX_BISECTIONS: u32 = 64;

/// Integrates `sys` with `method` from (x0, y0) to `x_end`, writing y(`xs[i]`) into `ys[i]`.
///
/// `xs` must be finite, ordered in the direction of integration (equal neighbours allowed) and
/// inside [x0, x_end]; it may be empty. `ys` must have the same length. On return,
/// [`Run::written`] entries of `ys` hold the solution; the rest are untouched. Entries are written
/// only for abscissae the integration has passed, so a run stopped by an event leaves no state from
/// beyond the event. The steps do not depend on `xs`: output comes from the continuous extension.
///
/// Errors: invalid method settings, an unordered grid, a non-finite start, or storage of the
/// wrong length. Everything else (events, singularities, budgets) is reported in [`Run::stop`].
pub fn integrate<T, S, M, O, const N: usize>(
    method: &M,
    sys: &S,
    x0: T,
    y0: State<T, N>,
    x_end: T,
    xs: &[T],
    ys: &mut O,
) -> Result<Run<T, N, S::Event>, Error>
where
    T: Real,
    S: OdeSystem<T, N>,
    M: Method<T>,
    O: Output<T, N> + ?Sized,
{
    method.validate()?;
    if ys.len() != xs.len() {
        return Err(Error::Storage {
            what: "output states",
            needed: xs.len(),
            provided: ys.len(),
        });
    }
    if !x0.is_finite() {
        return Err(Error::invalid("x0", x0.to_f64(), "a finite number"));
    }
    if let Some(&bad) = xs.iter().find(|x| !x.is_finite()) {
        return Err(Error::invalid(
            "xs",
            bad.to_f64(),
            "finite output abscissae",
        ));
    }
    if !x_end.is_finite() {
        return Err(Error::invalid("x_end", x_end.to_f64(), "a finite number"));
    }
    if !all_finite(&y0) {
        return Err(Error::invalid(
            "y0",
            first_non_finite(&y0),
            "finite components",
        ));
    }
    method.check_interval(x0, x_end)?;
    let forward = x_end >= x0;
    let mut prev = x0;
    for &xi in xs {
        let ordered = if forward {
            xi >= prev && xi <= x_end
        } else {
            xi <= prev && xi >= x_end
        };
        if !xi.is_finite() || !ordered {
            return Err(Error::invalid(
                "xs",
                xi.to_f64(),
                "finite output abscissae in [x0, x_end], ordered in the direction of integration",
            ));
        }
        prev = xi;
    }

    let mut run = Run {
        stop: Stop::Reached,
        x: x0,
        y: y0,
        written: 0,
        steps: 0,
        rejected: 0,
        evaluations: 1,
    };
    let write_until = |run: &mut Run<T, N, S::Event>, ys: &mut O, limit: T| {
        // Writes the outputs at abscissae equal to `limit` (the current point) from run.y.
        while let Some(&xi) = xs.get(run.written) {
            if xi != limit {
                break;
            }
            ys.write(run.written, xi, &run.y);
            run.written += 1;
        }
    };

    if let Some(ev) = sys.check(x0, &y0) {
        run.stop = Stop::Event(ev);
        return Ok(run);
    }
    let Some(mut f) = eval(sys, x0, &y0) else {
        run.stop = Stop::Singular;
        return Ok(run);
    };
    write_until(&mut run, ys, x0);
    if x_end == x0 {
        return Ok(run);
    }
    let start = method.first_step(sys, x0, &y0, &f, x_end)?;
    let mut h = start.h;
    let fixed = start.count;
    let mut singular_retry = false;
    let mut after_reject = false;

    for _ in 0..method.max_steps() {
        let remaining = x_end - run.x;
        if let Some(n) = fixed {
            // Step k ends at x0 + k h: no rounding accumulates in x.
            let k = run.steps + 1;
            h = if k >= n {
                remaining
            } else {
                x0 + T::from_u32(k) * start.h - run.x
            };
        } else if remaining.abs() <= h.abs() * T::from_f64(1.001) {
            // Land exactly on x_end: trim a step that would pass it, or stretch one that would
            // leave a sliver of less than 1/1000 of a step.
            h = remaining;
        }
        if !h.is_finite() {
            // A step size that overflowed (a fixed-point scalar's poison, or a float NaN): no
            // smaller step can be derived from it.
            run.stop = Stop::Singular;
            return Ok(run);
        }
        let x_min_step = T::from_u32(16) * T::EPSILON * run.x.abs().max(T::ONE);
        if h.abs() < x_min_step {
            run.stop = if singular_retry {
                Stop::Singular
            } else {
                Stop::StepSizeUnderflow
            };
            return Ok(run);
        }
        let mut attempt = method.attempt(sys, run.x, &run.y, &f, h);
        if let Attempt::Accept { y, evaluations, .. } = attempt
            && !all_finite(&y)
        {
            // A state that overflowed is singular, whatever the right-hand side made of it.
            attempt = Attempt::Singular { evaluations };
        }
        match attempt {
            Attempt::Reject {
                next_h,
                evaluations,
            } => {
                run.rejected += 1;
                run.evaluations += evaluations;
                h = next_h;
                singular_retry = false;
                after_reject = true;
            }
            Attempt::Singular { evaluations } => {
                run.evaluations += evaluations;
                if fixed.is_some() {
                    run.stop = Stop::Singular;
                    return Ok(run);
                }
                run.rejected += 1;
                h /= T::from_u32(4);
                singular_retry = true;
                after_reject = true;
            }
            Attempt::Accept {
                y: y1,
                f: f1,
                dense,
                next_h,
                evaluations,
            } => {
                run.evaluations += evaluations;
                run.steps += 1;
                singular_retry = false;
                let last = h == remaining;
                let x1 = if last { x_end } else { run.x + h };
                if let Some(ev) = sys.check(x1, &y1) {
                    // Bisect on the continuous extension for the first state that fails.
                    let (mut lo, mut hi) = (T::ZERO, T::ONE);
                    let mut event = ev;
                    let two = T::from_u32(2);
                    for _ in 0..MAX_BISECTIONS {
                        if hi - lo <= T::from_u32(2) * T::EPSILON {
                            break;
                        }
                        let mid = (lo + hi) / two;
                        let ym = dense.at(mid);
                        match sys.check(dense.x_at(mid), &ym) {
                            Some(e) => {
                                hi = mid;
                                event = e;
                            }
                            None => lo = mid,
                        }
                    }
                    write_between(&dense, xs, ys, &mut run.written, dense.x_at(lo), forward);
                    // Report the first failing state, or, if a step that went wild (an unstable
                    // fixed step) left it non-finite, the last valid one; never a NaN.
                    let (y_hi, y_lo) = (dense.at(hi), dense.at(lo));
                    if all_finite(&y_hi) {
                        run.x = dense.x_at(hi);
                        run.y = y_hi;
                    } else if all_finite(&y_lo) {
                        run.x = dense.x_at(lo);
                        run.y = y_lo;
                    }
                    run.stop = Stop::Event(event);
                    return Ok(run);
                }
                write_between(&dense, xs, ys, &mut run.written, x1, forward);
                run.x = x1;
                run.y = y1;
                write_until(&mut run, ys, x1);
                f = f1;
                if last {
                    run.stop = Stop::Reached;
                    return Ok(run);
                }
                // Never grow the step right after a rejection (Hairer's DOPRI5 policy).
                h = if after_reject && next_h.abs() > h.abs() {
                    h
                } else {
                    next_h
                };
                after_reject = false;
            }
        }
    }
    run.stop = Stop::StepLimit;
    Ok(run)
}

/// Writes interpolated outputs for every pending abscissa strictly before `limit`.
fn write_between<T: Real, O: Output<T, N> + ?Sized, const N: usize>(
    dense: &Dense<T, N>,
    xs: &[T],
    ys: &mut O,
    written: &mut usize,
    limit: T,
    forward: bool,
) {
    while let Some(&xi) = xs.get(*written) {
        let before = if forward { xi < limit } else { xi > limit };
        if !before {
            break;
        }
        let theta = if dense.h == T::ZERO {
            T::ZERO
        } else {
            (xi - dense.x) / dense.h
        };
        ys.write(*written, xi, &dense.at(theta));
        *written += 1;
    }
}

fn first_non_finite<T: Real, const N: usize>(y: &State<T, N>) -> f64 {
    y.iter()
        .find(|v| !v.is_finite())
        .map_or(f64::NAN, |v| v.to_f64())
}

/// Weighted RMS norm ‖e / (atol + rtol·max(|a|, |b|))‖ used for error control.
///
/// Where the sum of squares overflows the scalar but the weighted components do not (a
/// fixed-point scalar: 1e5 squared is beyond I32F32's range, and Hairer's starting-step heuristic
/// takes the norm of the state itself), it is recomputed scaled by the largest component, so only
/// a norm that is itself beyond the range is reported as not finite.
pub(crate) fn error_norm<T: Real, const N: usize>(
    e: &State<T, N>,
    a: &State<T, N>,
    b: &State<T, N>,
    rtol: T,
    atol: T,
) -> T {
    let weighted = |i: usize| -> T {
        match (e.get(i), a.get(i), b.get(i)) {
            (Some(&ei), Some(ai), Some(bi)) => ei / (atol + rtol * ai.abs().max(bi.abs())),
            _ => T::ZERO,
        }
    };
    let n = T::from_u32(N as u32);
    let mut sum = T::ZERO;
    for i in 0..N {
        sum += weighted(i).sq();
    }
    if sum.is_finite() {
        return (sum / n).sqrt();
    }
    let mut largest = T::ZERO;
    for i in 0..N {
        largest = largest.max(weighted(i).abs());
    }
    if !(largest > T::ZERO) {
        return sum; // not finite: a component is
    }
    let mut sum = T::ZERO;
    for i in 0..N {
        sum += (weighted(i) / largest).sq();
    }
    largest * (sum / n).sqrt()
}

#[cfg(test)]
mod tests;
