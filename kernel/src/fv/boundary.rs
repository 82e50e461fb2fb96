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
//! * [`Bc::Inflow`]: a prescribed depth h(t) and discharge per unit width q(t) into the domain, from
//!   a [`Hydrograph`].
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

use super::cell::{Axis, LineCell};
use crate::{Error, Real, limits};
use heapless::Vec;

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
        if points.is_empty() || points.len() > HYDROGRAPH_POINTS {
            return Err(Error::Storage {
                what: "hydrograph points",
                needed: points.len().clamp(1, HYDROGRAPH_POINTS),
                provided: points.len(),
            });
        }
        let mut v: Vec<[T; 3], HYDROGRAPH_POINTS> = Vec::new();
        let mut last: Option<T> = None;
        for &[t, q, h] in points {
            limits::TIME.check("hydrograph_t", t)?;
            if let Some(prev) = last
                && !(t > prev)
            {
                return Err(Error::invalid(
                    "hydrograph_t",
                    t.to_f64(),
                    "increasing times",
                ));
            }
            limits::DISCHARGE.check("hydrograph_q", q)?;
            limits::DEPTH.check("hydrograph_h", h)?;
            if q > T::ZERO && !(h > T::ZERO) {
                return Err(Error::invalid(
                    "hydrograph_h",
                    h.to_f64(),
                    "h > 0 where q > 0 (a discharge needs a depth)",
                ));
            }
            // Capacity is checked above.
            let _ = v.push([t, q, h]);
            last = Some(t);
        }
        Ok(Hydrograph { points: v })
    }

    /// A constant inflow of discharge `q` (m²/s) and depth `h` (m).
    pub fn constant(q: T, h: T) -> Result<Self, Error> {
        Self::new(&[[T::ZERO, q, h]])
    }

    /// (q, h) at time `t`.
    pub fn at(&self, t: T) -> (T, T) {
        let pts = self.points.as_slice();
        let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
            return (T::ZERO, T::ZERO);
        };
        if !(t > first[0]) {
            return (first[1], first[2]);
        }
        if !(t < last[0]) {
            return (last[1], last[2]);
        }
        for w in pts.windows(2) {
            if let [a, b] = w
                && t <= b[0]
            {
                let s = (t - a[0]) / (b[0] - a[0]);
                return (a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2]));
            }
        }
        (last[1], last[2])
    }
}

/// One boundary condition.
#[derive(Debug, Clone, PartialEq)]
pub enum Bc<T> {
    /// A reflecting wall.
    Wall,
    /// A transmissive (open) boundary.
    Open,
    /// A prescribed inflow.
    Inflow(Hydrograph<T>),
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
    /// the edge for ghost layer k; the edge cell itself for open and inflow boundaries, which the
    /// caller passes as `edge_cell`), at time `t`, in the line frame of `axis`. `z_out` is the bed
    /// of the ghost (m): the caller continues the edge cell's bed slope, so that a uniform flow
    /// down a slope passes an open edge and a layer resting on a slope rests against a wall.
    pub fn ghost(
        &self,
        edge: Edge,
        mirror: LineCell<T>,
        edge_cell: LineCell<T>,
        z_out: T,
        t: T,
        axis: Axis,
    ) -> LineCell<T> {
        let _ = axis;
        self.ghost_with(edge, || mirror, || (edge_cell, z_out), t)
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
    ) -> LineCell<T> {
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
                let (edge_cell, z_out) = outside();
                // Outflow only: the outward normal is −n at the west/south edges, +n east/north.
                let qn = match edge {
                    Edge::West | Edge::South => edge_cell.qn.min(T::ZERO),
                    Edge::East | Edge::North => edge_cell.qn.max(T::ZERO),
                };
                LineCell {
                    qn,
                    z: z_out,
                    ..edge_cell
                }
            }
            Bc::Inflow(hg) => {
                let (_, z_out) = outside();
                let (q, h) = hg.at(t);
                // Into the domain: +n at the west/south edges, −n at the east/north edges.
                let qn = match edge {
                    Edge::West | Edge::South => q,
                    Edge::East | Edge::North => -q,
                };
                LineCell {
                    h,
                    qn,
                    qt: T::ZERO,
                    z: z_out,
                }
            }
        }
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
    fn ghosts() {
        let b = Boundaries::all(Bc::<f64>::Wall);
        let c = LineCell {
            h: 1.0,
            qn: 0.5,
            qt: 0.2,
            z: 0.1,
        };
        let g = b.ghost(Edge::West, c, c, c.z, 0.0, Axis::X);
        assert_eq!((g.h, g.qn, g.qt, g.z), (1.0, -0.5, 0.2, 0.1));
        // Open: outflow kept, inflow cut.
        let b = Boundaries::all(Bc::<f64>::Open);
        assert_eq!(b.ghost(Edge::West, c, c, c.z, 0.0, Axis::X).qn, 0.0);
        assert_eq!(b.ghost(Edge::East, c, c, c.z, 0.0, Axis::X).qn, 0.5);
        let out = LineCell { qn: -0.5, ..c };
        assert_eq!(b.ghost(Edge::West, out, out, out.z, 0.0, Axis::X).qn, -0.5);
        let b = Boundaries::all(Bc::Inflow(Hydrograph::constant(2.0, 1.0).unwrap()));
        assert_eq!(b.ghost(Edge::East, c, c, c.z, 3.0, Axis::X).qn, -2.0);
        assert_eq!(b.ghost(Edge::South, c, c, c.z, 3.0, Axis::Y).qn, 2.0);
    }
}
