//! Steady flow over a hump, eqs. (73)-(75) and (D1)-(D7): the Boussinesq solution by shooting,
//! and the Saint-Venant (hydrostatic) solution of the same flow for comparison.
//!
//! # The Boussinesq problem
//!
//! The state is (M, h, h_x) along x (section 5.4):
//!
//! ```text
//! dM/dx   = −g p_b z_bx                         (74), (D6), p_b the bed pressure head (75)
//! dh/dx   = h_x
//! dh_x/dx = h_xx(M, h, h_x, z_b)                 (74) solved for h_xx, see [`SteadyFlow::hxx`]
//! ```
//!
//! It starts at x_start (by default 10 h_c upstream of the crest) with h_x = 0 and the hydrostatic
//! M = K g h0²/2 + q²/h0; the upstream depth h0 is the unknown. The transcritical solution is a
//! separatrix: upstream of the crest a subcritical uniform flow is a centre of the linearised
//! equation (a wrong h0 only excites small standing waves), but downstream the supercritical flow is
//! a saddle, with perturbations growing like e^(kx), k = [α (U² − K g h)/(K q²)]^½ (about 40/m for
//! the Sivakumaran case). A shot with h0 too small chokes and its depth collapses ([`Shot::Low`]);
//! one with h0 too large stays subcritical and its depth rises again past the crest ([`Shot::High`]).
//!
//! [`HumpProblem::solve_boussinesq`] brackets h0 between a low and a high shot, starting from the
//! Saint-Venant upstream depth, and bisects until the two ends are neighbouring numbers of the
//! scalar type: full precision in at most about 60 shots for `f64` (the budget is
//! [`Shooting::max_shots`], at most [`MAX_SHOTS`]). The residual is the final bracket width. The
//! profile is then integrated from both ends of the bracket and reported as far downstream as the
//! two agree within [`Shooting::profile_tol`]: that is as far as the precision of the scalar allows,
//! which is where [`HumpSolution::x_valid`] says the profile ends.
//!
//! # The Saint-Venant problem
//!
//! Without the dispersive terms the steady equations conserve the specific energy
//! E = K h + q²/(2 g h²) + z_b, and the transcritical solution is critical at the crest:
//! E = (3/2) K h_c + z_b(crest) with h_c = (q²/(K g))^(1/3). [`HumpProblem::solve_saint_venant`]
//! solves E(h) = E for the subcritical root upstream of the crest and the supercritical root
//! downstream, by bisection to full precision. The bed pressure is hydrostatic, p_b = h.

use crate::bed::{Bed, BedPoint};
use crate::error::EndReason;
use crate::flow::SteadyFlow;
use crate::ode::{FnOutput, Method, OdeSystem, Output, Run, State, Stop, integrate};
use crate::{Error, NoSolution, Real, limits};
use heapless::Vec;

/// Capacity of the shot log: no solve takes more shots than this.
pub const MAX_SHOTS: usize = 128;

/// One point of a steady profile over the hump.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HumpPoint<T> {
    /// Abscissa (m), crest at the bed's crest.
    pub x: T,
    /// Bed elevation z_b (m).
    pub zb: T,
    /// Depth h (m).
    pub h: T,
    /// Free-surface slope relative to the bed, h_x (–).
    pub hx: T,
    /// Free-surface curvature term h_xx (1/m).
    pub hxx: T,
    /// Free-surface elevation η = z_b + h (m).
    pub eta: T,
    /// Bed pressure head p_b = (τ_zz)_b/(ρ g) (m), eq. (75).
    pub pb: T,
    /// Momentum function M (m³/s²), eq. (74).
    pub m: T,
}

/// How one shot ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShotOutcome {
    /// The upstream depth is too small: the flow choked and the depth collapsed.
    Low,
    /// The upstream depth is too large: the flow stayed subcritical and its depth rose again
    /// past the crest.
    High,
    /// The shot reached the end of the domain without departing either way.
    Through,
}

/// One shot of the shooting method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shot<T> {
    /// Upstream depth tried (m).
    pub h0: T,
    /// How it ended.
    pub outcome: ShotOutcome,
    /// Where it ended (m).
    pub x_end: T,
}

/// Settings of the shooting method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shooting<T> {
    /// Shot budget, 4 ≤ max_shots ≤ [`MAX_SHOTS`].
    pub max_shots: u32,
    /// A shot whose depth falls below `floor` × h_c has collapsed (0 < floor < 1).
    pub floor: T,
    /// The profile is reported while the two bracketing shots agree within `profile_tol` × h_c.
    pub profile_tol: T,
}

impl<T: Real> Shooting<T> {
    /// Checks every setting against its [`limits`] range.
    pub fn validate(&self) -> Result<(), Error> {
        limits::MAX_SHOTS.check("max_shots", T::from_u32(self.max_shots))?;
        limits::FLOOR.check("floor", self.floor)?;
        limits::PROFILE_TOL.check("profile_tol", self.profile_tol)?;
        Ok(())
    }
}

impl<T: Real> Default for Shooting<T> {
    fn default() -> Self {
        Shooting {
            max_shots: MAX_SHOTS as u32,
            floor: T::from_f64(0.1),
            profile_tol: T::from_f64(1e-4),
        }
    }
}

/// The result of [`HumpProblem::solve_boussinesq`].
#[derive(Debug, Clone, PartialEq)]
pub struct HumpSolution<T> {
    /// Upstream depth h0 of the transcritical flow (m): the low end of the final bracket.
    pub upstream_depth: T,
    /// Final bracket [low, high] of h0 (m).
    pub bracket: (T, T),
    /// Residual of the shooting: the bracket width high − low (m).
    pub residual: T,
    /// Every shot taken, in order.
    pub shots: Vec<Shot<T>, MAX_SHOTS>,
    /// The state at the crest.
    pub crest: HumpPoint<T>,
    /// How many leading entries of the output are valid.
    pub valid: usize,
    /// Abscissa of the last valid output point (m).
    pub x_valid: T,
    /// Right-hand-side evaluations over all shots and profile passes.
    pub evaluations: u64,
}

/// The result of [`HumpProblem::solve_saint_venant`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaintVenantSolution<T> {
    /// Upstream depth (m) at x_start.
    pub upstream_depth: T,
    /// Specific energy E = K h + q²/(2 g h²) + z_b (m), constant along the flow.
    pub energy: T,
    /// The state at the crest (critical).
    pub crest: HumpPoint<T>,
}

/// The ODE system (M, h, h_x) of the module documentation.
struct HumpOde<'a, T, B> {
    flow: &'a SteadyFlow<T>,
    bed: &'a B,
    floor: T,
    crest: T,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum HumpEvent {
    Collapse,
    Rebound,
}

impl<T: Real, B: Bed<T>> HumpOde<'_, T, B> {
    fn point(&self, x: T, s: &State<T, 3>) -> Option<HumpPoint<T>> {
        let bed = self.bed.at(x);
        let (m, h, hx) = (s.x, s.y, s.z);
        let hxx = self.flow.hxx(m, h, hx, &bed)?;
        Some(HumpPoint {
            x,
            zb: bed.zb,
            h,
            hx,
            hxx,
            eta: bed.zb + h,
            pb: self.flow.bed_pressure_head(h, hx, hxx, &bed),
            m,
        })
    }
}

impl<T: Real, B: Bed<T>> OdeSystem<T, 3> for HumpOde<'_, T, B> {
    type Event = HumpEvent;

    #[inline]
    fn rhs(&self, x: T, s: &State<T, 3>) -> Option<State<T, 3>> {
        let bed = self.bed.at(x);
        let (m, h, hx) = (s.x, s.y, s.z);
        let hxx = self.flow.hxx(m, h, hx, &bed)?;
        let pb = self.flow.bed_pressure_head(h, hx, hxx, &bed);
        let dm = -self.flow.g() * pb * bed.zbx;
        Some(State::<T, 3>::new(dm, hx, hxx))
    }

    fn check(&self, x: T, s: &State<T, 3>) -> Option<HumpEvent> {
        if !(s.y > self.floor) {
            Some(HumpEvent::Collapse)
        } else if x > self.crest && s.z > T::ZERO {
            Some(HumpEvent::Rebound)
        } else {
            None
        }
    }
}

/// Steady flow over a bed between `x_start` and `x_end`, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HumpProblem<T, B> {
    flow: SteadyFlow<T>,
    bed: B,
    x_start: T,
    x_end: T,
}

impl<T: Real, B: Bed<T>> HumpProblem<T, B> {
    /// The flow `flow` over `bed` from `x_start` to `x_end` (m), with x_start < crest < x_end.
    pub fn new(flow: SteadyFlow<T>, bed: B, x_start: T, x_end: T) -> Result<Self, Error> {
        let crest = bed.crest().to_f64();
        limits::X.check("x_start", x_start)?;
        limits::X.check("x_end", x_end)?;
        if !(x_start.to_f64() < crest) {
            return Err(Error::invalid(
                "x_start",
                x_start.to_f64(),
                "x_start upstream of the crest",
            ));
        }
        if !(x_end.to_f64() > crest) {
            return Err(Error::invalid(
                "x_end",
                x_end.to_f64(),
                "x_end downstream of the crest",
            ));
        }
        // A transcritical flow needs a crest: on a flat bed every depth is a uniform flow.
        let top = bed.at(bed.crest()).zb;
        let rise = (top - bed.at(x_start).zb).min(top - bed.at(x_end).zb);
        if !(rise > T::ZERO) {
            return Err(Error::invalid(
                "amplitude",
                rise.to_f64(),
                "a bed whose crest is higher than both ends of the domain (amplitude > 0)",
            ));
        }
        Ok(HumpProblem {
            flow,
            bed,
            x_start,
            x_end,
        })
    }

    /// The flow.
    pub fn flow(&self) -> &SteadyFlow<T> {
        &self.flow
    }

    /// The bed.
    pub fn bed(&self) -> &B {
        &self.bed
    }

    /// Start of the domain (m).
    pub fn x_start(&self) -> T {
        self.x_start
    }

    /// End of the domain (m).
    pub fn x_end(&self) -> T {
        self.x_end
    }

    fn ode(&self, settings: &Shooting<T>) -> HumpOde<'_, T, B> {
        HumpOde {
            flow: &self.flow,
            bed: &self.bed,
            floor: settings.floor * self.flow.critical_depth(),
            crest: self.bed.crest(),
        }
    }

    /// The initial state (M, h, h_x) = (hydrostatic M(h0), h0, 0).
    fn start(&self, h0: T) -> State<T, 3> {
        State::<T, 3>::new(self.flow.hydrostatic_momentum(h0), h0, T::ZERO)
    }

    /// Where classification shots stop: x_end + 3 (x_end − x_start).
    ///
    /// A shot is classified by how it departs from the separatrix, and a shot close to it may
    /// still be on its way out at x_end; it is therefore followed further downstream (where the
    /// flow is supercritical and every deviation grows exponentially) until it departs. Only a
    /// shot that stays on the separatrix over this whole length counts as [`ShotOutcome::Through`].
    pub fn x_probe(&self) -> T {
        self.x_end + T::from_u32(3) * (self.x_end - self.x_start)
    }

    /// One shot from upstream depth `h0` (m) to [`Self::x_probe`]; returns how it ended and the
    /// evaluations it took.
    pub fn shoot<M: Method<T>>(
        &self,
        method: &M,
        settings: &Shooting<T>,
        h0: T,
    ) -> Result<(Shot<T>, u32), Error> {
        settings.validate()?;
        limits::H0.check("h0", h0)?;
        let ode = self.ode(settings);
        let run = integrate(
            method,
            &ode,
            self.x_start,
            self.start(h0),
            self.x_probe(),
            &[],
            &mut [],
        )?;
        let outcome = match run.stop {
            Stop::Reached => ShotOutcome::Through,
            Stop::Event(HumpEvent::Rebound) => ShotOutcome::High,
            Stop::Event(HumpEvent::Collapse) | Stop::Singular => ShotOutcome::Low,
            // The step size collapses as the depth does; anywhere else it means the tolerances
            // ask for more than the scalar can give, which is not a property of h0.
            Stop::StepSizeUnderflow if run.y.y < T::from_f64(0.5) * self.flow.critical_depth() => {
                ShotOutcome::Low
            }
            Stop::StepSizeUnderflow | Stop::StepLimit => {
                return Err(NoSolution::ProfileEnds {
                    at: run.x.to_f64(),
                    depth: run.y.y.to_f64(),
                    target: self.x_probe().to_f64(),
                    reason: if matches!(run.stop, Stop::StepLimit) {
                        EndReason::StepLimit
                    } else {
                        EndReason::StepSizeUnderflow
                    },
                }
                .into());
            }
        };
        Ok((
            Shot {
                h0,
                outcome,
                x_end: run.x,
            },
            run.evaluations,
        ))
    }

    /// The Boussinesq solution by shooting (module documentation), written at the abscissae `xs`
    /// (ordered, from x_start on) into `out` (same length). Only `out[..valid]` is meaningful.
    ///
    /// Errors: invalid settings or storage, [`NoSolution::NoTranscriticalFlow`] if no bracket
    /// of a low and a high shot is found within the budget.
    pub fn solve_boussinesq<M: Method<T>>(
        &self,
        method: &M,
        settings: &Shooting<T>,
        xs: &[T],
        out: &mut [HumpPoint<T>],
    ) -> Result<HumpSolution<T>, Error> {
        settings.validate()?;
        method.validate()?;
        if xs.len() != out.len() {
            return Err(Error::Storage {
                what: "hump profile",
                needed: xs.len(),
                provided: out.len(),
            });
        }
        let Some(&x_first) = xs.first() else {
            return Err(Error::Storage {
                what: "hump profile",
                needed: 1,
                provided: 0,
            });
        };
        let mut prev = x_first;
        for &x in xs {
            if !(x >= prev && x >= self.x_start && x <= self.x_end) {
                return Err(Error::invalid(
                    "xs",
                    x.to_f64(),
                    "finite, increasing output abscissae inside [x_start, x_end]",
                ));
            }
            prev = x;
        }

        let mut shots: Vec<Shot<T>, MAX_SHOTS> = Vec::new();
        let mut evaluations: u64 = 0;
        let budget = settings.max_shots as usize;
        let mut take =
            |h0: T, shots: &mut Vec<Shot<T>, MAX_SHOTS>| -> Result<Option<Shot<T>>, Error> {
                if shots.len() >= budget {
                    return Ok(None);
                }
                let (shot, ev) = self.shoot(method, settings, h0)?;
                evaluations += ev as u64;
                // Capacity is MAX_SHOTS >= budget, so the push cannot fail.
                let _ = shots.push(shot);
                Ok(Some(shot))
            };
        let no_bracket = |shots: &Vec<Shot<T>, MAX_SHOTS>| -> Error {
            let lowest = shots
                .iter()
                .map(|s| s.h0.to_f64())
                .fold(f64::INFINITY, f64::min);
            let highest = shots
                .iter()
                .map(|s| s.h0.to_f64())
                .fold(f64::NEG_INFINITY, f64::max);
            NoSolution::NoTranscriticalFlow {
                shots: shots.len() as u32,
                lowest,
                highest,
            }
            .into()
        };

        // Bracket: a high shot above and a low shot below, starting from the hydrostatic depth.
        let hc = self.flow.critical_depth();
        let h_sv = self.saint_venant_upstream()?;
        let grow = T::from_f64(1.25);
        let mut hi = h_sv * T::from_f64(1.02);
        let mut through: Option<T> = None;
        loop {
            let Some(s) = take(hi, &mut shots)? else {
                return Err(no_bracket(&shots));
            };
            match s.outcome {
                ShotOutcome::High => break,
                ShotOutcome::Through => {
                    through = Some(hi);
                    break;
                }
                // A depth far above the hydrostatic one that still chokes means there is no
                // transcritical flow within reach: give up rather than grow without bound.
                ShotOutcome::Low if hi > h_sv * T::from_u32(64) => {
                    return Err(no_bracket(&shots));
                }
                ShotOutcome::Low => hi *= grow,
            }
        }
        // Halfway between the critical depth and the hydrostatic depth: subcritical, and below
        // the Boussinesq depth in every case tried; if not, it moves towards h_c.
        let mut lo = hc + (h_sv - hc) / T::from_u32(2);
        if through.is_none() {
            loop {
                let Some(s) = take(lo, &mut shots)? else {
                    return Err(no_bracket(&shots));
                };
                match s.outcome {
                    ShotOutcome::Low => break,
                    ShotOutcome::Through => {
                        through = Some(lo);
                        break;
                    }
                    ShotOutcome::High => {
                        hi = hi.min(lo);
                        // Move towards the critical depth, never onto it.
                        lo = hc + (lo - hc) / T::from_u32(2);
                    }
                }
            }
        }
        // Bisection to neighbouring numbers.
        if through.is_none() {
            let two = T::from_u32(2);
            loop {
                let mid = lo + (hi - lo) / two;
                if !(mid > lo && mid < hi) {
                    break;
                }
                let Some(s) = take(mid, &mut shots)? else {
                    break;
                };
                match s.outcome {
                    ShotOutcome::Low => lo = mid,
                    ShotOutcome::High => hi = mid,
                    ShotOutcome::Through => {
                        through = Some(mid);
                        break;
                    }
                }
            }
        }
        if let Some(h) = through {
            lo = h;
            hi = h;
        }

        // Profile: the high shot, then the low shot, kept while they agree.
        let ode = self.ode(settings);
        let tol = settings.profile_tol * hc;
        let mut first_pass = 0usize;
        {
            let mut sink = FnOutput {
                len: out.len(),
                f: |i: usize, x: T, s: &State<T, 3>| {
                    if let (Some(slot), Some(p)) = (out.get_mut(i), ode.point(x, s)) {
                        *slot = p;
                    }
                },
            };
            let run = self.pass(method, &ode, hi, xs, &mut sink)?;
            evaluations += run.evaluations as u64;
            first_pass = first_pass.max(run.written);
        }
        let mut valid = first_pass;
        {
            let mut sink = FnOutput {
                len: out.len(),
                f: |i: usize, x: T, s: &State<T, 3>| {
                    if i >= valid {
                        return;
                    }
                    match (out.get_mut(i), ode.point(x, s)) {
                        (Some(slot), Some(p)) if (p.h - slot.h).abs() <= tol => *slot = p,
                        _ => valid = i,
                    }
                },
            };
            let run = self.pass(method, &ode, lo, xs, &mut sink)?;
            evaluations += run.evaluations as u64;
            valid = valid.min(run.written);
        }
        let x_valid = match valid.checked_sub(1).and_then(|i| xs.get(i)) {
            Some(&x) => x,
            None => self.x_start,
        };

        // The crest, from the low shot.
        let crest_x = self.bed.crest();
        let mut crest_state = [State::<T, 3>::from_element(T::ZERO)];
        let run = self.pass(method, &ode, lo, &[crest_x], &mut crest_state)?;
        evaluations += run.evaluations as u64;
        let crest = match (
            run.written,
            crest_state.first().and_then(|s| ode.point(crest_x, s)),
        ) {
            (1, Some(p)) => p,
            _ => {
                return Err(NoSolution::ProfileEnds {
                    at: run.x.to_f64(),
                    depth: run.y.y.to_f64(),
                    target: crest_x.to_f64(),
                    reason: EndReason::DepthVanished,
                }
                .into());
            }
        };

        Ok(HumpSolution {
            upstream_depth: lo,
            bracket: (lo, hi),
            residual: hi - lo,
            shots,
            crest,
            valid,
            x_valid,
            evaluations,
        })
    }

    /// One profile pass from upstream depth `h0`, with output at `xs`. Every pass runs to
    /// [`Self::x_probe`], the end of the classification shots, so it retraces them step by step
    /// (RK4 divides the interval evenly: another end would mean other steps).
    fn pass<M: Method<T>, O: Output<T, 3> + ?Sized>(
        &self,
        method: &M,
        ode: &HumpOde<'_, T, B>,
        h0: T,
        xs: &[T],
        out: &mut O,
    ) -> Result<Run<T, 3, HumpEvent>, Error> {
        integrate(
            method,
            ode,
            self.x_start,
            self.start(h0),
            self.x_probe(),
            xs,
            out,
        )
    }

    /// The Saint-Venant energy E = (3/2) K h_c + z_b(crest) of the transcritical flow (m).
    fn critical_energy(&self) -> T {
        let crest = self.bed.at(self.bed.crest());
        T::from_f64(1.5) * self.flow.k() * self.flow.critical_depth() + crest.zb
    }

    /// The hydrostatic upstream depth of the transcritical flow at x_start (m).
    fn saint_venant_upstream(&self) -> Result<T, Error> {
        let e = self.critical_energy();
        self.energy_depth(e, self.x_start)
    }

    /// The depth with specific energy `e` at `x`: the subcritical root upstream of the crest, the
    /// supercritical root downstream, the critical depth at the crest. Bisection, at most 200
    /// halvings.
    fn energy_depth(&self, e: T, x: T) -> Result<T, Error> {
        let hc = self.flow.critical_depth();
        let crest = self.bed.crest();
        let bed = self.bed.at(x);
        let target = e - bed.zb;
        let f = |h: T| self.flow.specific_energy(h) - target;
        if x == crest || !(f(hc) < T::ZERO) {
            // At the crest, or so close to it that E(h_c) rounds to the target.
            let slack = T::from_u32(64) * T::EPSILON * e.abs().max(T::ONE);
            return if f(hc) <= slack {
                Ok(hc)
            } else {
                Err(NoSolution::NoHydrostaticDepth { at: x.to_f64() }.into())
            };
        }
        // E(h) − target is negative at h_c and positive at both ends of the bracket.
        let (mut lo, mut hi) = if x < crest {
            // Above h_c: K h > target for h > target/K.
            (hc, (target / self.flow.k()).max(hc) * T::from_u32(2))
        } else {
            // Below h_c: q²/(2gh²) > target for h < (q²/(2g target))^½.
            let a = self.flow.q().sq() / (T::from_u32(2) * self.flow.g());
            ((a / target).sqrt() / T::from_u32(2), hc)
        };
        let two = T::from_u32(2);
        for _ in 0..200 {
            let mid = lo + (hi - lo) / two;
            if !(mid > lo && mid < hi) {
                break;
            }
            let neg = f(mid) < T::ZERO;
            // Upstream the root is above h_c (E grows with h); downstream below it.
            if neg == (x < crest) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(lo + (hi - lo) / two)
    }

    /// The Saint-Venant (hydrostatic) solution of the same flow (module documentation), written at
    /// the abscissae `xs` into `out` (same length); p_b = h, M = K g h²/2 + q²/h.
    pub fn solve_saint_venant(
        &self,
        xs: &[T],
        out: &mut [HumpPoint<T>],
    ) -> Result<SaintVenantSolution<T>, Error> {
        if xs.len() != out.len() {
            return Err(Error::Storage {
                what: "hump profile",
                needed: xs.len(),
                provided: out.len(),
            });
        }
        let e = self.critical_energy();
        for (&x, slot) in xs.iter().zip(out.iter_mut()) {
            if !x.is_finite() {
                return Err(Error::invalid("xs", x.to_f64(), "finite output abscissae"));
            }
            *slot = self.saint_venant_point(e, x)?;
        }
        Ok(SaintVenantSolution {
            upstream_depth: self.energy_depth(e, self.x_start)?,
            energy: e,
            crest: self.saint_venant_point(e, self.bed.crest())?,
        })
    }

    fn saint_venant_point(&self, e: T, x: T) -> Result<HumpPoint<T>, Error> {
        let h = self.energy_depth(e, x)?;
        let bed: BedPoint<T> = self.bed.at(x);
        let k = self.flow.k();
        let f2 = self.flow.q().sq() / (self.flow.g() * h * h * h);
        // (K − q²/(g h³)) h_x = −z_bx; at the critical point (0/0) the limit
        // h_x = −(−z_bxx h_c / (3K))^½ of the differentiated relation.
        let den = k - f2;
        let hx = if den.abs() > T::EPSILON.sqrt() * k {
            -bed.zbx / den
        } else {
            -((-bed.zbxx).max(T::ZERO) * self.flow.critical_depth() / (T::from_u32(3) * k)).sqrt()
        };
        Ok(HumpPoint {
            x,
            zb: bed.zb,
            h,
            hx,
            hxx: T::ZERO,
            eta: bed.zb + h,
            pb: h,
            m: self.flow.hydrostatic_momentum(h),
        })
    }
}
