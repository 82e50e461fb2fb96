//! What the faces of a line read of its cells, made once per cell and stage: the data of the
//! rolling stencil ([`Stencil`], [`Roll`]) and of the host's column cache ([`Column`]). The
//! formulas that fill them are [`super::ops`]'s; this module holds the types alone, so that the
//! storage views ([`super::view`]) can lend a column cache without depending on the step's
//! formulas.

use super::riemann::Face;
use crate::Real;

/// A cell of a face's stencil with what the faces read of it, made once: its depth, its normal
/// and tangential velocities and its surface η = h + z_b (a stencil rolls these four along a
/// line, not the cell's momenta and bed, which nothing reads after them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Near<T> {
    pub(crate) h: T,
    pub(crate) u: T,
    pub(crate) v: T,
    pub(crate) eta: T,
}

/// What a cell between two neighbours reconstructs at its two faces (west, east), by the
/// reconstruction away from a shoreline: its earth pressure coefficient K(u(i+1) − u(i−1), |u|²)
/// (eq. 39), its surface η and, where it and both neighbours are wet (the only cells a face that
/// is not a margin asks), its h, u and v, made when the cell gets both neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Own<T> {
    pub(crate) k: T,
    /// At first order, the celerity (K g h)^½ of the cell's own depth, which its faces' sides
    /// have unless the bed lowers them (`ops::face_flux`); 0 above first order.
    pub(crate) c: T,
    pub(crate) eta: (T, T),
    pub(crate) huv: Option<[(T, T); 3]>,
}

/// The four cells around a face (f − 2 … f + 1 of a line) and what the middle two reconstruct
/// ([`Near`], [`Own`]): a face builds it from its cells (`ops::line_face`), and a row's x faces
/// roll one along the line ([`Roll`]), so that each cell is fetched, and each of its values is
/// made, once per stage. The cells' wetness and flow regimes are bit masks (bit k for cell k),
/// which the face's rule reads at once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stencil<T> {
    pub(crate) cells: [Near<T>; 4],
    pub(crate) own: [Own<T>; 2],
    /// The cells' regimes, three masks in one word so that a push shifts them at once: bit k
    /// (k < 4) cell k is wet (h > h_dry), bit 8 + k it is supercritical along +n
    /// (u² > g K h, u > 0), bit 16 + k along −n (`ops::jump`); the bits between are 0.
    pub(crate) regime: u32,
}

impl<T> Stencil<T> {
    /// Bit k: cell k is wet.
    #[inline(always)]
    pub(crate) fn wet(&self) -> u8 {
        (self.regime & 0xF) as u8
    }
    /// Bit k: cell k is supercritical along +n.
    #[inline(always)]
    pub(crate) fn up(&self) -> u8 {
        ((self.regime >> 8) & 0xF) as u8
    }
    /// Bit k: cell k is supercritical along −n.
    #[inline(always)]
    pub(crate) fn down(&self) -> u8 {
        ((self.regime >> 16) & 0xF) as u8
    }
}

/// The faces of one line in order along it (the x faces of a row, or the y faces of a column,
/// `Y`: the axis known to the compiler), from face `f` on: the stencil rolls one cell per face,
/// so that each cell is fetched and prepared once ([`Stencil`]). A face whose stencil holds a solid cell is made by
/// `ops::line_face`, which reflects the cells across the wall. It holds no reference to the state,
/// so that a column's roll can be kept from one row to the next (the host's column cache,
/// [`super::step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roll<T, const Y: bool> {
    pub(crate) line: usize,
    pub(crate) f: usize,
    pub(crate) stencil: Stencil<T>,
    /// Bit k: cell k of the stencil is solid.
    pub(crate) solid: u8,
    /// Bit k: cell k of the stencil was at rest when the step began (a ghost: not).
    pub(crate) rest: u8,
}

/// One column of the rates pass's work row: the south face of the row being done, and, in a
/// column cache ([`ColumnStore`]), the column's y [`Roll`], kept from one row to the next so
/// that each cell of the column is fetched and prepared once for its y faces
/// ([`super::step`]). A storage that lends no column cache has its y faces made one by one, to
/// the same bits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column<T> {
    /// The south face of the row being done.
    pub(crate) south: Face<T>,
    /// The column's y faces from the north face of the row below on.
    pub(crate) roll: Roll<T, true>,
}

impl<T: Real, const Y: bool> Roll<T, Y> {
    /// A zeroed roll, as a constant (a firmware grid's column cache is made at compile time).
    pub(crate) const ZERO: Self = {
        let near = Near {
            h: T::ZERO,
            u: T::ZERO,
            v: T::ZERO,
            eta: T::ZERO,
        };
        let own = Own {
            k: T::ZERO,
            c: T::ZERO,
            eta: (T::ZERO, T::ZERO),
            huv: None,
        };
        Roll {
            line: 0,
            f: 0,
            stencil: Stencil {
                cells: [near; 4],
                own: [own; 2],
                regime: 0,
            },
            solid: 0,
            rest: 0,
        }
    };
}

impl<T: Real, const Y: bool> Default for Roll<T, Y> {
    fn default() -> Self {
        Self::ZERO
    }
}

impl<T: Real> Column<T> {
    /// A zeroed column, as a constant.
    pub const ZERO: Self = Column {
        south: Face::ZERO,
        roll: Roll::ZERO,
    };
}

impl<T: Real> Default for Column<T> {
    fn default() -> Self {
        Self::ZERO
    }
}

/// Where a grid keeps the rates pass's work row: a row of faces ([`FaceRow`], the default: its
/// y faces are made one by one, from their four cells) or its column cache ([`Columns`]: a
/// [`Column`] per column, each holding its face of the row). A storage type of the kernel's
/// [`super::Grid`], chosen at compile time: the cache costs `size_of::<Column<T>>()` per column
/// of RAM (220 B in f32, against the face row's 44 B) and spares a 2-D scene a quarter to a
/// half of its y faces' instructions (`scripts/measure-firmware`).
pub trait ColumnStore<T: Real> {
    /// The empty row, as a constant (a firmware's grid is made at compile time).
    const BLANK: Self;
    /// The row of faces and the column cache, one of them empty.
    fn work(&mut self) -> (&mut [Face<T>], &mut [Column<T>]);
}

/// The work row of a grid `NX` cells wide without a column cache ([`ColumnStore`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FaceRow<T, const NX: usize>([Face<T>; NX]);

impl<T: Real, const NX: usize> ColumnStore<T> for FaceRow<T, NX> {
    const BLANK: Self = FaceRow([Face::ZERO; NX]);
    fn work(&mut self) -> (&mut [Face<T>], &mut [Column<T>]) {
        (&mut self.0, &mut [])
    }
}

/// The column cache of a grid `NX` cells wide ([`ColumnStore`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Columns<T, const NX: usize>([Column<T>; NX]);

impl<T: Real, const NX: usize> ColumnStore<T> for Columns<T, NX> {
    const BLANK: Self = Columns([Column::ZERO; NX]);
    fn work(&mut self) -> (&mut [Face<T>], &mut [Column<T>]) {
        (&mut [], &mut self.0)
    }
}

/// A column of the rates pass's work row: a [`Face`] alone (its y faces made one by one), or a
/// [`Column`] with its y roll.
pub trait ColumnWork<T>: Copy + Default + Send {
    /// The south face of the row being done.
    fn south(&mut self) -> &mut Face<T>;
    /// The column's y roll, if the work keeps one.
    fn roll(&mut self) -> Option<&mut Roll<T, true>>;
}

impl<T: Real> ColumnWork<T> for Face<T> {
    #[inline]
    fn south(&mut self) -> &mut Face<T> {
        self
    }
    #[inline]
    fn roll(&mut self) -> Option<&mut Roll<T, true>> {
        None
    }
}

impl<T: Real> ColumnWork<T> for Column<T> {
    #[inline]
    fn south(&mut self) -> &mut Face<T> {
        &mut self.south
    }
    #[inline]
    fn roll(&mut self) -> Option<&mut Roll<T, true>> {
        Some(&mut self.roll)
    }
}
