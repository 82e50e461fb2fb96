//! Cell states and their view along a line of the grid.

use crate::Real;

/// The conserved state of one cell, U = (h, hU, hV) of eq. (26): depth (m) and momenta per
/// unit width (m²/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cell<T> {
    /// Depth h (m), measured vertically.
    pub h: T,
    /// x momentum hU (m²/s).
    pub hu: T,
    /// y momentum hV (m²/s).
    pub hv: T,
}

impl<T: Real> Cell<T> {
    /// A dry cell: no depth, no momentum.
    pub const DRY: Self = Cell {
        h: T::ZERO,
        hu: T::ZERO,
        hv: T::ZERO,
    };

    /// A cell of depth `h` at rest.
    pub fn at_rest(h: T) -> Self {
        Cell {
            h,
            hu: T::ZERO,
            hv: T::ZERO,
        }
    }

    /// `true` if every component is finite.
    pub fn is_finite(&self) -> bool {
        self.h.is_finite() && self.hu.is_finite() && self.hv.is_finite()
    }

    /// 0 if every component is finite, NaN otherwise (±∞ × 0 and NaN × 0 are NaN): summed
    /// over cells, 0 exactly where every cell is finite, since NaN survives every sum. A pass
    /// tests its sum once instead of each cell's three components.
    #[inline(always)]
    pub(crate) fn nan_unless_finite(&self) -> T {
        self.h * T::ZERO + self.hu * T::ZERO + self.hv * T::ZERO
    }
}

/// Which way a line of cells runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Along x: the normal momentum is hU, the tangential hV.
    X,
    /// Along y: the normal momentum is hV, the tangential hU.
    Y,
}

/// A cell seen along a line: depth, normal and tangential momentum in the line's frame, bed.
///
/// The x and y sweeps use the same face formulas on this rotated state (the equations are
/// invariant under the exchange x ↔ y, U ↔ V).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LineCell<T> {
    /// Depth (m).
    pub h: T,
    /// Momentum along the line (m²/s).
    pub qn: T,
    /// Momentum across the line (m²/s).
    pub qt: T,
    /// Bed elevation z_b (m).
    pub z: T,
}

impl<T: Real> LineCell<T> {
    /// The cell `c` with bed `z`, seen along `axis`.
    #[inline]
    pub fn new(c: Cell<T>, z: T, axis: Axis) -> Self {
        match axis {
            Axis::X => LineCell {
                h: c.h,
                qn: c.hu,
                qt: c.hv,
                z,
            },
            Axis::Y => LineCell {
                h: c.h,
                qn: c.hv,
                qt: c.hu,
                z,
            },
        }
    }
}

/// Velocity q/h, or 0 where the cell is dry (h ≤ h_dry): no velocity is ever made up in a cell
/// too thin to carry one.
#[inline]
pub fn velocity<T: Real>(q: T, h: T, h_dry: T) -> T {
    if h > h_dry { q / h } else { T::ZERO }
}

/// A flux or rate in the line frame (mass, normal momentum, tangential momentum) rotated back to
/// (h, hU, hV).
#[inline]
pub fn to_grid<T: Real>(v: [T; 3], axis: Axis) -> [T; 3] {
    match axis {
        Axis::X => v,
        Axis::Y => [v[0], v[2], v[1]],
    }
}
