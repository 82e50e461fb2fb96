//! Boundary conditions, as ghost cells outside the grid.
//!
//! The MUSCL stencil of a face reaches two cells to each side, so each boundary supplies two ghost
//! layers. The ghost of layer k (k = 1 next to the edge) is made from the interior cell k − 1 away
//! from the edge:
//!
//! * [`Bc::Wall`]: the mirror image in depth and momenta, with the normal momentum reversed: no
//!   flow through the wall, free slip along it;
//! * [`Bc::Open`]: a copy of the edge cell's depth and momenta in both layers (zero gradient,
//!   transmissive), which lets waves and the mass leave; the normal momentum of the ghost is kept only where it points out of
//!   the domain, so an edge cell flowing inwards does not draw mass in through the boundary (a copy
//!   would: on a DEM crop whose edge cells flowed inwards a run ended with 97 times its volume);
//! * [`Bc::Inflow`]: a hydrograph of discharge per unit width q(t) and depth h(t) into the
//!   domain ([`Hydrograph`]). Where the given state is supercritical (q² > g K h³) both
//!   characteristics enter and the ghost is that state. Where it is subcritical one
//!   characteristic leaves the domain, so only one quantity can be imposed: the discharge, with
//!   the depth from the outgoing characteristic ([`Bc::Discharge`]); the given h is then only
//!   the depth used while the edge cell is dry (a front arriving). A ghost of the given (q, h)
//!   would fix the outgoing Riemann invariant instead of the discharge, and a steady flow over a
//!   bump entered with 17-42 % less than q (`tests/tests/boundaries.rs`);
//! * [`Bc::Discharge`]: a discharge q(t) into the domain, the depth from the outgoing
//!   characteristic (below), and the critical depth (q²/(g K))^⅓ where that depth would be
//!   supercritical or the edge cell is dry: a discharge alone fixes a supercritical inflow only
//!   with the depth it enters at, and critical is the least energy that carries it;
//! * [`Bc::Level`]: a surface level η(t) (a lake, a reservoir, a tide, a wave maker): the ghost's
//!   depth is η − z_ghost and its normal velocity comes from the outgoing characteristic. A
//!   supercritical outflow takes no condition from outside and leaves as through
//!   [`Bc::Open`]; next to a dry edge cell the ghost is the lake at rest, and the Riemann solver
//!   makes the dam break of the level onto the dry bed;
//! * [`Bc::Wave`]: the same with a regular wave of the level, η = η0 + a sin(2π t/T), started
//!   smoothly ([`Wave`]): a wave maker, which also lets the waves coming back leave through the
//!   outgoing characteristic;
//! * [`Bc::Critical`]: free outflow, a free overfall: a subcritical edge cell drains at the
//!   critical state its outgoing characteristic reaches, a supercritical one leaves as through
//!   [`Bc::Open`]. Zero-gradient outflow keeps whatever subcritical level a transient leaves;
//!   this one lets a drowned transcritical flow go critical.
//!
//! # Characteristics at an edge
//!
//! In the frame of the inward normal, with u the normal velocity and c = (g K h)^½ (K of a
//! flowing mass without deformation, [`super::EarthPressureLaw::k_neutral`]), the characteristic
//! u − c leaves the domain wherever the flow at the edge is subcritical, and carries the Riemann
//! invariant R = u − 2c from the edge cell to the ghost. For a discharge q ≥ 0 the ghost depth
//! solves q/h − 2 (g K h)^½ = R: the left side falls strictly from +∞ to −∞ and is convex, so the
//! root is unique, and Newton's method from the critical depth (left of it when it is
//! subcritical) climbs to it monotonically ([`discharge_depth`]). For a level the ghost velocity
//! is u = R + 2 (g K h)^½; for critical outflow u = −c with 3c = −R.
//!
//! The bed of every ghost continues the edge cell's slope (layer k at
//! z_edge + k (z_edge − z_inner)), a wall's where the edge cell and the one inside it are wet
//! (elsewhere the wall mirrors the bed, which keeps still water in a pit against a wall still):
//! a wall stands on the terrain, it does not fold it. The face
//! flux through a wall does not use the ghosts' reconstruction: it is made from the interior
//! side's face values and their mirror image (`fv::ops`), so no mass crosses it. With a mirrored
//! bed the wall cell's surface had a local extremum, the limiter zeroed its slope and with it the
//! cell's bed drive, and a granular layer resting on a 25° slope against φ_bed = 28° crept away
//! from both walls (0.4848–0.5084 m from 0.5 m in 5 s; `tests/tests/walls.rs`). On a flat ghost the
//! limiter zeroed the edge cell's η slope and with it its bed drive: a Coulomb flow down a 10°
//! slope with tan δ = tan θ, which is steady and uniform, choked at the inflow edge (1.46 m at
//! 1.70 m/s instead of 1 m at 4.70 m/s) and backed up at the outflow edge. Now it passes both
//! (`tests/tests/station.rs`: the depth downstream converges to the uniform 1 m at first order).
//! The cost: a lake at rest against an open edge on a sloping bed is not at rest there (the
//! ghost's surface follows the bed), which an open edge does not promise anyway.

use super::cell::LineCell;
use crate::{Error, Real, limits};
use heapless::Vec;

/// What the ghosts of a step need: the boundary conditions, g K of their characteristics
/// (m/s²) and the dry depth (m).
#[derive(Clone, Copy)]
pub(crate) struct Edges<'a, T> {
    pub(crate) bcs: &'a Boundaries<T>,
    pub(crate) gk: T,
    pub(crate) hd: T,
}

/// Largest number of points of a [`Hydrograph`].
pub const HYDROGRAPH_POINTS: usize = 32;

/// An inflow hydrograph: discharge per unit width q(t) (m²/s) and depth h(t) (m) at given times,
/// linearly interpolated, held constant before the first and after the last point.
#[derive(Debug, Clone, PartialEq)]
pub struct Hydrograph<T> {
    points: Vec<[T; 3], HYDROGRAPH_POINTS>,
}

impl<T: Real> Hydrograph<T> {
    /// From (t, q, h) points with increasing t, q ≥ 0 and h ≥ 0; at most [`HYDROGRAPH_POINTS`].
    pub fn new(points: &[[T; 3]]) -> Result<Self, Error> {
        let points = table(
            points,
            ("hydrograph points", "hydrograph_t"),
            |&[_, q, h]| {
                limits::DISCHARGE.check("hydrograph_q", q)?;
                limits::DEPTH.check("hydrograph_h", h)?;
                if q > T::ZERO && !(h > T::ZERO) {
                    return Err(Error::invalid(
                        "hydrograph_h",
                        h.to_f64(),
                        "h > 0 where q > 0 (a discharge needs a depth)",
                    ));
                }
                Ok(())
            },
        )?;
        Ok(Hydrograph { points })
    }

    /// A constant inflow of discharge `q` (m²/s) and depth `h` (m).
    pub fn constant(q: T, h: T) -> Result<Self, Error> {
        Self::new(&[[T::ZERO, q, h]])
    }

    /// (q, h) at time `t`.
    pub fn at(&self, t: T) -> (T, T) {
        let [_, q, h] = interpolate(&self.points, t);
        (q, h)
    }
}

/// The points of a time table (t in the first column, increasing) linearly interpolated at `t`,
/// held constant before the first and after the last point; zeros for no points.
fn interpolate<T: Real, const C: usize>(pts: &[[T; C]], t: T) -> [T; C] {
    let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
        return [T::ZERO; C];
    };
    if !(t > first[0]) {
        return *first;
    }
    if !(t < last[0]) {
        return *last;
    }
    for w in pts.windows(2) {
        if let [a, b] = w
            && t <= b[0]
        {
            let s = (t - a[0]) / (b[0] - a[0]);
            let mut out = *a;
            for (o, (x, y)) in out.iter_mut().zip(a.iter().zip(b)).skip(1) {
                *o = *x + s * (*y - *x);
            }
            out[0] = t;
            return out;
        }
    }
    *last
}

/// The points of a time table, checked: 1 to [`HYDROGRAPH_POINTS`] of them (`names.0` in the
/// error), times increasing and in [`limits::TIME`] (named `names.1`), each point by `check`.
fn table<T: Real, const C: usize>(
    points: &[[T; C]],
    names: (&'static str, &'static str),
    check: impl Fn(&[T; C]) -> Result<(), Error>,
) -> Result<Vec<[T; C], HYDROGRAPH_POINTS>, Error> {
    if points.is_empty() || points.len() > HYDROGRAPH_POINTS {
        return Err(Error::Storage {
            what: names.0,
            needed: points.len().clamp(1, HYDROGRAPH_POINTS),
            provided: points.len(),
        });
    }
    let mut v = Vec::new();
    let mut last: Option<T> = None;
    for p in points {
        let t = p[0];
        limits::TIME.check(names.1, t)?;
        if let Some(prev) = last
            && !(t > prev)
        {
            return Err(Error::invalid(names.1, t.to_f64(), "increasing times"));
        }
        check(p)?;
        // Capacity is checked above.
        let _ = v.push(*p);
        last = Some(t);
    }
    Ok(v)
}

/// A value given in time, v(t), at up to [`HYDROGRAPH_POINTS`] points, linearly interpolated
/// and held constant before the first and after the last: the discharge of [`Bc::Discharge`]
/// (m²/s) or the level of [`Bc::Level`] (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Series<T> {
    points: Vec<[T; 2], HYDROGRAPH_POINTS>,
}

impl<T: Real> Series<T> {
    /// From (t, v) points with increasing t (named `{what}_t`) and every v in `range` (named
    /// `what`); 1 to [`HYDROGRAPH_POINTS`] points.
    fn new(
        points: &[[T; 2]],
        names: (&'static str, &'static str),
        range: &limits::Range,
    ) -> Result<Self, Error> {
        let points = table(points, (names.1, names.0), |&[_, x]| {
            range.check(names.1, x).map(|_| ())
        })?;
        Ok(Series { points })
    }

    /// A discharge per unit width q(t) (m²/s, in [`limits::DISCHARGE`]) at (t, q) points.
    pub fn discharge(points: &[[T; 2]]) -> Result<Self, Error> {
        Self::new(points, ("discharge_t", "discharge_q"), &limits::DISCHARGE)
    }

    /// A surface level η(t) (m, in [`limits::ELEVATION`]) at (t, η) points.
    pub fn level(points: &[[T; 2]]) -> Result<Self, Error> {
        Self::new(points, ("level_t", "level_eta"), &limits::ELEVATION)
    }

    /// The value at time `t`.
    pub fn at(&self, t: T) -> T {
        interpolate(&self.points, t)[1]
    }
}

/// A regular wave of the surface level at an edge, a wave maker:
/// η(t) = level + amplitude · r(t) · sin(2π t / period), started smoothly over the `ramp`
/// (s) by r(t) = (1 − cos(π t / ramp))/2 (r = 1 after it; r = 1 throughout for ramp = 0), so
/// that the still water is not struck at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave<T> {
    level: T,
    amplitude: T,
    period: T,
    ramp: T,
}

impl<T: Real> Wave<T> {
    /// The wave about the still level `level` (m, in [`limits::ELEVATION`]) of `amplitude` (m,
    /// in [`limits::AMPLITUDE`]) and `period` (s, in [`limits::PERIOD`]), ramped up over `ramp`
    /// (s, in [`limits::RAMP`]).
    pub fn new(level: T, amplitude: T, period: T, ramp: T) -> Result<Self, Error> {
        limits::ELEVATION.check("wave_level", level)?;
        limits::AMPLITUDE.check("wave_amplitude", amplitude)?;
        limits::PERIOD.check("wave_period", period)?;
        limits::RAMP.check("wave_ramp", ramp)?;
        Ok(Wave {
            level,
            amplitude,
            period,
            ramp,
        })
    }

    /// η (m) at time `t` (s).
    pub fn at(&self, t: T) -> T {
        let pi = T::from_f64(core::f64::consts::PI);
        let two = T::from_u32(2);
        let t = t.max(T::ZERO);
        let r = if t < self.ramp {
            (T::ONE - (pi * t / self.ramp).cos()) / two
        } else {
            T::ONE
        };
        // sin x = cos(x − π/2); the phase taken modulo the period keeps it small.
        let cycles = t / self.period;
        let phase = cycles - T::from_f64(libm::floor(cycles.to_f64()));
        self.level + self.amplitude * r * (two * pi * phase - pi / two).cos()
    }
}

/// The ghost depth (m) of a discharge `q` ≥ 0 (m²/s) into the domain whose edge cell carries the
/// outgoing Riemann invariant `r` = u − 2c (m/s, inward frame; module documentation), with
/// c² = `gk` h: the root of q/h − 2 (gk h)^½ = r where it is subcritical, else the critical depth.
/// At most 40 Newton steps, each moving up towards the root.
pub fn discharge_depth<T: Real>(q: T, r: T, gk: T) -> T {
    let two = T::from_u32(2);
    if !(q > T::ZERO) {
        // q/h vanishes: 2c = −r.
        let c = (-r / two).max(T::ZERO);
        return c * c / gk;
    }
    let hc = (q * q / gk).cbrt();
    let f = |h: T| q / h - two * (gk * h).sqrt() - r;
    if !(f(hc) > T::ZERO) {
        return hc;
    }
    let mut h = hc;
    for _ in 0..40 {
        let slope = -q / (h * h) - (gk / h).sqrt();
        let next = h - f(h) / slope;
        if !(next > h) || !next.is_finite() {
            break;
        }
        h = next;
    }
    h
}

/// One boundary condition.
#[derive(Debug, Clone, PartialEq)]
pub enum Bc<T> {
    /// A reflecting wall.
    Wall,
    /// A transmissive (open) boundary: zero-gradient outflow.
    Open,
    /// Free outflow through the critical state (module documentation).
    Critical,
    /// A prescribed inflow hydrograph of discharge and depth (module documentation).
    Inflow(Hydrograph<T>),
    /// A prescribed discharge into the domain, its depth from the flow (module documentation).
    Discharge(Series<T>),
    /// A prescribed surface level (module documentation).
    Level(Series<T>),
    /// A regular wave of the surface level, a wave maker (module documentation).
    Wave(Wave<T>),
}

impl<T> Bc<T> {
    /// Whether mass can enter the domain through this edge where the cells next to it are
    /// empty (the edge cells then belong to the step's active region).
    pub fn feeds(&self) -> bool {
        matches!(
            self,
            Bc::Inflow(_) | Bc::Discharge(_) | Bc::Level(_) | Bc::Wave(_)
        )
    }
}

/// An edge of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// x = 0 (i < 0).
    West,
    /// x = nx dx.
    East,
    /// y = 0 (j < 0).
    South,
    /// y = ny dy.
    North,
}

/// The four boundary conditions of a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundaries<T> {
    /// At x = 0.
    pub west: Bc<T>,
    /// At x = nx dx.
    pub east: Bc<T>,
    /// At y = 0.
    pub south: Bc<T>,
    /// At y = ny dy.
    pub north: Bc<T>,
}

impl<T: Real> Boundaries<T> {
    /// The same condition on all four edges.
    pub fn all(bc: Bc<T>) -> Self {
        Boundaries {
            west: bc.clone(),
            east: bc.clone(),
            south: bc.clone(),
            north: bc,
        }
    }

    /// The condition on `edge`.
    pub fn on(&self, edge: Edge) -> &Bc<T> {
        match edge {
            Edge::West => &self.west,
            Edge::East => &self.east,
            Edge::South => &self.south,
            Edge::North => &self.north,
        }
    }

    /// The ghost cell beyond `edge` built from the interior cell `mirror` (the cell k − 1 away from
    /// the edge for ghost layer k; the edge cell itself for the other conditions, which the
    /// caller passes as `edge_cell`), at time `t`, in the line frame of the edge's axis. `z_out`
    /// is the bed of the ghost (m): the caller continues the edge cell's bed slope, so that a
    /// uniform flow down a slope passes an open edge and a layer resting on a slope rests against
    /// a wall. `waves` is (g K, h_dry): c² = g K h for the characteristics (m/s²), and the depth
    /// (m) at or below which the edge cell is dry.
    pub fn ghost(
        &self,
        edge: Edge,
        mirror: LineCell<T>,
        edge_cell: LineCell<T>,
        z_out: T,
        t: T,
        waves: (T, T),
    ) -> LineCell<T> {
        self.ghost_with(edge, || mirror, || (edge_cell, z_out), t, waves)
    }

    /// [`Self::ghost`] with the cells it needs made only when it needs them: `mirror` for a
    /// wall, `outside` (the edge cell and z_out) for every edge. The step's ghosts are made with
    /// it.
    #[inline]
    pub(crate) fn ghost_with(
        &self,
        edge: Edge,
        mirror: impl FnOnce() -> LineCell<T>,
        outside: impl FnOnce() -> (LineCell<T>, T),
        t: T,
        (gk, hd): (T, T),
    ) -> LineCell<T> {
        // The inward normal is +n at the west/south edges, −n at the east/north edges.
        let inward = match edge {
            Edge::West | Edge::South => T::ONE,
            Edge::East | Edge::North => -T::ONE,
        };
        let f = Frame { inward, gk, hd };
        let two = T::from_u32(2);
        match self.on(edge) {
            Bc::Wall => {
                let mirror = mirror();
                let (_, z_out) = outside();
                LineCell {
                    qn: -mirror.qn,
                    z: z_out,
                    ..mirror
                }
            }
            Bc::Open => {
                let (c, z_out) = outside();
                f.open(c, z_out)
            }
            Bc::Critical => {
                let (c, z_out) = outside();
                let (u, a) = f.flow(&c);
                if !(c.h > hd) || u <= -a {
                    return f.open(c, z_out);
                }
                let a = (two * a - u) / T::from_u32(3);
                f.state(&c, a * a / gk, -a, z_out)
            }
            Bc::Inflow(hg) => {
                let (c, z_out) = outside();
                let (q, h) = hg.at(t);
                let supercritical = q * q > gk * h * h * h;
                let h = if supercritical || !(c.h > hd) {
                    h
                } else {
                    f.discharge_depth(&c, q)
                };
                f.inflow(h, q, z_out)
            }
            Bc::Discharge(series) => {
                let (c, z_out) = outside();
                let q = series.at(t);
                f.inflow(f.discharge_depth(&c, q), q, z_out)
            }
            Bc::Level(series) => f.level(series.at(t), outside()),
            Bc::Wave(wave) => f.level(wave.at(t), outside()),
        }
    }
}

/// An edge as its characteristic ghosts see it: the sign of the inward normal, g K and the
/// dry depth (module documentation).
#[derive(Clone, Copy)]
struct Frame<T> {
    inward: T,
    gk: T,
    hd: T,
}

impl<T: Real> Frame<T> {
    /// The edge cell's inward normal velocity and celerity (zero where it is dry).
    #[inline]
    fn flow(&self, c: &LineCell<T>) -> (T, T) {
        if c.h > self.hd {
            (self.inward * c.qn / c.h, (self.gk * c.h).sqrt())
        } else {
            (T::ZERO, T::ZERO)
        }
    }

    /// Outflow only, as a copy of the edge cell on the ghost's bed `z`.
    #[inline]
    fn open(&self, c: LineCell<T>, z: T) -> LineCell<T> {
        LineCell {
            qn: self.inward * (self.inward * c.qn).min(T::ZERO),
            z,
            ..c
        }
    }

    /// A ghost of depth `h` moving inwards at `u`, keeping the edge cell's tangential velocity
    /// where it flows out.
    #[inline]
    fn state(&self, c: &LineCell<T>, h: T, u: T, z: T) -> LineCell<T> {
        LineCell {
            h,
            qn: self.inward * h * u,
            qt: if u < T::ZERO && c.h > self.hd {
                h * c.qt / c.h
            } else {
                T::ZERO
            },
            z,
        }
    }

    /// A ghost of depth `h` bringing the discharge `q` in, with no momentum along the edge.
    #[inline]
    fn inflow(&self, h: T, q: T, z: T) -> LineCell<T> {
        LineCell {
            h,
            qn: self.inward * q,
            qt: T::ZERO,
            z,
        }
    }

    /// The depth of a discharge `q` into the domain past the edge cell `c` ([`discharge_depth`]
    /// of its outgoing invariant).
    #[inline]
    fn discharge_depth(&self, c: &LineCell<T>, q: T) -> T {
        let (u, a) = self.flow(c);
        discharge_depth(q, u - T::from_u32(2) * a, self.gk)
    }

    /// The ghost of the surface level `eta` (m) beyond the edge cell and bed `(c, z_out)`.
    #[inline]
    fn level(&self, eta: T, (c, z_out): (LineCell<T>, T)) -> LineCell<T> {
        let h = (eta - z_out).max(T::ZERO);
        if !(c.h > self.hd) || !(h > T::ZERO) {
            // The lake at rest beyond a dry edge cell (or no water beyond the edge).
            return LineCell {
                h,
                qn: T::ZERO,
                qt: T::ZERO,
                z: z_out,
            };
        }
        let (u, a) = self.flow(&c);
        if u <= -a {
            // Supercritical outflow: as through an open edge.
            return self.open(c, z_out);
        }
        let two = T::from_u32(2);
        self.state(&c, h, u - two * a + two * (self.gk * h).sqrt(), z_out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hydrographs_interpolate_and_validate() {
        let hg = Hydrograph::new(&[[0.0, 0.0, 0.0], [10.0, 1.0, 0.5], [20.0, 0.5, 0.4]]).unwrap();
        assert_eq!(hg.at(-5.0), (0.0, 0.0));
        assert_eq!(hg.at(5.0), (0.5, 0.25));
        assert_eq!(hg.at(15.0), (0.75, 0.45));
        assert_eq!(hg.at(99.0), (0.5, 0.4));
        assert!(Hydrograph::new(&[[0.0, 1.0, 0.5], [0.0, 1.0, 0.5]]).is_err());
        assert!(Hydrograph::new(&[[0.0, 1.0, 0.0]]).is_err());
        assert!(Hydrograph::<f64>::new(&[]).is_err());
        assert!(Hydrograph::new(&[[0.0, -1.0, 0.5]]).is_err());
    }

    #[test]
    fn a_discharge_ghost_keeps_the_outgoing_invariant_and_a_steady_edge() {
        let (g, q) = (9.81, 0.8);
        let hc: f64 = (q * q / g).cbrt();
        // A subcritical edge state at discharge q: the ghost is that state.
        for h in [0.5, 1.0, 3.0] {
            let r = q / h - 2.0 * (g * h).sqrt();
            let hg = discharge_depth(q, r, g);
            assert!((hg - h).abs() <= 1e-14 * h, "{h} {hg}");
        }
        // Any invariant: the root or, where that would be supercritical, the critical depth.
        for r in [-20.0, -5.0, -1.0, 0.0, 3.0] {
            let hg = discharge_depth(q, r, g);
            let f = q / hg - 2.0 * (g * hg).sqrt() - r;
            assert!(
                hg >= hc && (f.abs() <= 1e-12 || (hg == hc && f <= 0.0)),
                "{r} {hg} {f}"
            );
        }
        assert!((discharge_depth(0.0, -2.0 * (g * 0.7_f64).sqrt(), g) - 0.7).abs() < 1e-15);
    }

    #[test]
    fn level_and_critical_ghosts_carry_the_outgoing_invariant() {
        let (g, hd) = (9.81, 1e-6);
        let edge = LineCell {
            h: 2.0,
            qn: 2.0,
            qt: 0.4,
            z: 0.0,
        };
        let (u, c) = (1.0, (g * 2.0_f64).sqrt());
        // An east edge: inward is −x, so the outgoing invariant is −u − 2c.
        let level = Boundaries::all(Bc::Level(Series::level(&[[0.0, 1.5]]).unwrap()));
        let gh = level.ghost(Edge::East, edge, edge, 0.0, 0.0, (g, hd));
        let (ug, cg) = (gh.qn / gh.h, (g * gh.h).sqrt());
        assert_eq!(gh.h, 1.5);
        assert!(((-ug - 2.0 * cg) - (-u - 2.0 * c)).abs() < 1e-14);
        assert!(
            (gh.qt / gh.h - 0.2).abs() < 1e-15,
            "tangential velocity kept"
        );
        // Critical outflow: |u| = c in the ghost, the same invariant.
        let free = Boundaries::all(Bc::Critical);
        let gh = free.ghost(Edge::East, edge, edge, 0.0, 0.0, (g, hd));
        let (ug, cg) = (gh.qn / gh.h, (g * gh.h).sqrt());
        assert!((ug - cg).abs() < 1e-14 && ((-ug - 2.0 * cg) - (-u - 2.0 * c)).abs() < 1e-14);
        // Supercritical outflow passes both as through an open edge.
        let fast = LineCell {
            qn: 2.0 * 6.0,
            ..edge
        };
        for b in [&level, &free] {
            assert_eq!(b.ghost(Edge::East, fast, fast, 0.0, 0.0, (g, hd)), fast);
        }
        // A level beyond a dry edge: the lake at rest.
        let dry = LineCell {
            h: 0.0,
            qn: 0.0,
            qt: 0.0,
            z: 0.5,
        };
        let gh = level.ghost(Edge::West, dry, dry, 0.5, 0.0, (g, hd));
        assert_eq!((gh.h, gh.qn), (1.0, 0.0));
        assert!(Series::level(&[[0.0, 1.0], [0.0, 2.0]]).is_err());
        assert!(Series::discharge(&[[0.0, -1.0]]).is_err());
        let s = Series::discharge(&[[0.0, 1.0], [10.0, 3.0]]).unwrap();
        assert_eq!((s.at(-1.0), s.at(5.0), s.at(20.0)), (1.0, 2.0, 3.0));
    }

    #[test]
    fn a_wave_maker_starts_smoothly_and_keeps_its_period() {
        let w = Wave::new(0.5, 0.01, 2.0, 4.0).unwrap();
        assert_eq!(w.at(0.0), 0.5);
        assert_eq!(w.at(-1.0), 0.5);
        for k in [3u32, 10, 1000] {
            // A crest a quarter period after each whole period past the ramp.
            let t = 2.0 * f64::from(k) + 0.5;
            assert!((w.at(t) - 0.51).abs() < 1e-12, "{t} {}", w.at(t));
            assert!((w.at(t + 1.0) - 0.49).abs() < 1e-12);
        }
        // Half the amplitude at half the ramp's time (a crest at 2.5 s: (1 - cos(π 5/8))/2).
        let r = (1.0 - (core::f64::consts::PI * 2.5 / 4.0).cos()) / 2.0;
        assert!((w.at(2.5) - (0.5 + 0.01 * r)).abs() < 1e-12);
        assert!(Wave::new(0.0, 0.01, 0.0, 0.0).is_err());
        assert!(Wave::new(0.0, -0.01, 1.0, 0.0).is_err());
        assert!(Wave::new(0.0, 0.01, 1.0, -1.0).is_err());
        // Its ghost is the level's at η(t).
        let edge = LineCell {
            h: 0.5,
            qn: 0.1,
            qt: 0.0,
            z: 0.0,
        };
        let at = |bc: Bc<f64>| {
            Boundaries::all(bc).ghost(Edge::West, edge, edge, 0.0, 10.5, (9.81, 1e-8))
        };
        let level = Series::level(&[[0.0, w.at(10.5)]]).unwrap();
        assert_eq!(at(Bc::Wave(w)), at(Bc::Level(level)));
    }

    #[test]
    fn ghosts() {
        let b = Boundaries::all(Bc::<f64>::Wall);
        let c = LineCell {
            h: 1.0,
            qn: 0.5,
            qt: 0.2,
            z: 0.1,
        };
        let w = (9.81, 1e-6);
        let g = b.ghost(Edge::West, c, c, c.z, 0.0, w);
        assert_eq!((g.h, g.qn, g.qt, g.z), (1.0, -0.5, 0.2, 0.1));
        // Open: outflow kept, inflow cut.
        let b = Boundaries::all(Bc::<f64>::Open);
        assert_eq!(b.ghost(Edge::West, c, c, c.z, 0.0, w).qn, 0.0);
        assert_eq!(b.ghost(Edge::East, c, c, c.z, 0.0, w).qn, 0.5);
        let out = LineCell { qn: -0.5, ..c };
        assert_eq!(b.ghost(Edge::West, out, out, out.z, 0.0, w).qn, -0.5);
        let b = Boundaries::all(Bc::Inflow(Hydrograph::constant(2.0, 1.0).unwrap()));
        assert_eq!(b.ghost(Edge::East, c, c, c.z, 3.0, w).qn, -2.0);
        assert_eq!(b.ghost(Edge::South, c, c, c.z, 3.0, w).qn, 2.0);
    }
}
