//! The formulas of the finite-volume step, one implementation of each; [`super::step`] runs them
//! over a grid's view.
//!
//! A step needs, for every face, the numerical flux (`x_face`, `y_face`), and for every cell,
//! the rate of change from its four faces and its bed (`cell_rate`), an Euler stage
//! (`advance`, `first_stage`), the Heun sum of two rates (`sum`), friction (`rub`) and the
//! stage-2 Courant check that makes a step retry (`courant_number`, `retry_cap`). The grid is
//! read through a [`StateRef`]; cells beyond the edges are the ghosts of [`Boundaries`](super::Boundaries).
//!
//! # The face flux with subcell hydrostatic reconstruction
//!
//! At the face between cells L and R: reconstruct h, η = h + z_b, u and v to the face from each
//! side (the [`Reconstruction`]; see wet/dry margins below for h, u, v near a dry cell), so
//! z_b,L = η_L − h_L and z_b,R = η_R − h_R; then (Chen & Noelle 2017, *SIAM J. Numer. Anal.* 55)
//!
//! ```text
//! z* = min(max(z_b,L, z_b,R), min(η_L, η_R))
//! h*_L = min(η_L − z*, h_L),   h*_R = min(η_R − z*, h_R)
//! F* = F(h*_L, u_L, v_L; h*_R, u_R, v_R)                   the Riemann solver
//! F_L = F* + (0, g (h_L + h*_L)(z* − z_b,L)/2, 0)          flux leaving cell L
//! F_R = F* + (0, g (h_R + h*_R)(z* − z_b,R)/2, 0)          flux entering cell R
//! ```
//!
//! and each cell adds the centred bed-slope source −g (h_w + h_e)/2 (z_e − z_w)/Δx of its own
//! reconstructed face values (zero at first order). Where the bed rises across the face by less
//! than the depth this is the hydrostatic reconstruction of Audusse, Bouchut, Bristeau, Klein &
//! Perthame (2004), whose correction g (h² − h*²)/2 the product form equals; where the bed falls
//! across the face by more than the depth (a steep slope on a coarse grid, the normal case on a
//! 5 m DEM) the interface bed is lowered to the lower surface and the cell is pushed down the
//! drop by g h (z_b − z*): Audusse's scheme caps that force at g h²/(2Δx) and a 1 m mass on a 40°
//! slope of 5 m cells never moves against friction. The scheme keeps h ≥ 0 under the CFL
//! condition, is consistent with the source −g h ∂z_b/∂x of eq. (43), and keeps a lake at rest
//! (h + z_b constant, u = v = 0, K = 1) at rest to round-off, wet/dry margins included.
//!
//! # Wet/dry margins
//!
//! Where any of the four cells of a face's stencil is dry, h, u and v at that face are the
//! cell's own values (first order), but η is reconstructed (η = z_b in a dry cell), so the face
//! bed z_b = η − h follows the terrain's slope, except on the wet side of a face whose dry cell
//! lies below the wet surface. The reasons, one per part of the rule:
//! * h at first order: a limited slope of h between a mass and a dry bed on a steep slope lets
//!   the centred source accelerate a thin margin cell whose faces carry no mass away (measured
//!   before this rule: margin cells reaching 1000 m/s on the avaKot DEM);
//! * η reconstructed: the lake at rest still balances at its shore, and a thin cell with dry
//!   ground upslope gets the full drive g h sin θ (with η at first order its uphill face bed is
//!   the cell's own, and it saw half the drive: a 1 cm layer on a 35° slope stayed stuck against
//!   δ = 28° friction);
//! * the wet side's own η where it faces a dry cell lying below its surface: the reconstructed
//!   surface there can dip to the dry side's reconstructed face bed (on terrain that steepens
//!   downhill both limiters pick the same difference, and the face value is then identical),
//!   which blocks the outflow completely, h* = 0, while the centred source keeps accelerating
//!   the cell. Measured before this rule on the avaKot DEM: an isolated 9 cm cell that never
//!   lost mass while its speed grew by 12 m/s² to 2500 m/s. With its own η the wet side drains
//!   at h* = min(η − z*, h), as a first-order scheme would. A lake's shore is not affected: its
//!   dry neighbours lie above the surface;
//! * the bed source of a cell takes its face values from its two faces, each made by that
//!   face's rule: the values the face's flux was made from (below).
//!
//! The earth pressure coefficient of each side comes from the cell's own deformation along the
//! face normal, K(u(i+1) − u(i−1), |u|²) (eq. 39), so K_x and K_y switch independently.
//!
//! # Each face once, each cell once
//!
//! A face's rule (the margin, the jump, the shoreline and the own-η tests of four cells) and its
//! reconstructed values are made once per stage, by the flux ([`Face`]): the value of a cell at
//! one of its faces depends on that face's rule alone, so the bed source of the cell, from its
//! own values at its two faces, reads them from the two faces: no rule and no face value is
//! built twice in a stage. Each value is the same operations on the same cells as a
//! reconstruction of the cell's own five-cell line, so the results are the same to the bit.
//!
//! What the faces read of a cell is made once too, in the face's [`Stencil`] of four cells: its
//! velocities and surface ([`Near`]), its wetness and flow regime (bit masks), and, for the
//! middle two, their earth pressure coefficient and their reconstructed values at both faces
//! ([`Own`]: one limiter per quantity serves the cell's west and east face). The faces of a line
//! roll one stencil along it ([`Roll`]): each cell is fetched and prepared once per stage for
//! its x faces, and, where the storage lends a column cache ([`super::Column`]: the host's
//! grids, the kernel's with [`super::Columns`]), once for its y faces, the column's roll kept
//! from one row to the next. Without the cache (a kernel grid that spares its RAM, about 220 B
//! per column in f32) a y face builds its stencil from its four cells, to the same bits.
//! Measured with `scripts/measure-speed` (instructions per cell-step): the 1-D Saint-Venant
//! case 2,677 → 1,698 (the row's roll), `avakot-release.toml` 283 → 159 per grid cell-step (the
//! column cache: 196 without); with `scripts/measure-firmware` (per cell update, M4F), the
//! cache took the Voellmy scene 1,756 → 1,506, the granular Boussinesq one 5,713 → 5,421 and
//! the first-order water one 2,973 → 2,951. Where a stencil holds a solid cell the face is made by the wall's rule
//! below (`line_face`); elsewhere a cell is the line's own or an edge's ghost, whoever asks.
//!
//! The stencil's parts are inlined always and written out (no loop over the four cells, no
//! array `map`): at the firmware's opt-level s a loop stays a loop and a struct moved by value
//! is a `memcpy` call, and the stencil then cost the M4F's water scene 5,701 instructions per
//! cell update against the 3,120 of the face built from its cells (`scripts/measure-firmware`).
//!
//! # Solid cells
//!
//! A grid may mark cells solid (a DEM's NODATA, a building, a check dam): a wall inside the
//! grid, which holds no mass. A solid cell's rate is 0, and the face between a fluid and a solid
//! cell is a reflecting wall, made exactly as the edge walls of [`Boundaries`](super::Boundaries) are: a stencil
//! that reaches across a solid cell sees, from there on, the mirror image of the cells on its
//! own side (depth and tangential momentum the mirrored cell's, normal momentum reversed) on the
//! bed continued from its side (z_edge + k (z_edge − z_inner) in layer k), so that the wall
//! cell's surface slope, and with it its bed drive, is the terrain's. The bed is continued where
//! the cell before the wall and the one inside it are wet, and mirrored elsewhere: still water
//! in a pit against a wall, with dry and higher ground inside, would on a continued bed see a
//! surface falling into the wall, and the pit's water was driven into it (found by the lake at
//! rest property, `tests/tests/properties/fv.rs`). The flux through a wall
//! face is made from the fluid side's face values and their mirror image, not from the ghosts'
//! reconstruction: for two mirrored states every Riemann solver here gives zero mass flux, so
//! the volume between walls is conserved to round-off, a lake at rest against a wall stays at
//! rest, and a layer that friction holds on a slope stays at rest against a wall as it does
//! anywhere else. A face between two solid cells, or between a solid cell and the grid's edge,
//! carries nothing.
//!
//! # Static faces
//!
//! The hydrostatic reconstruction balances a level lake; a granular mass held at rest by friction
//! has a sloping surface, and between two such cells the Riemann solver's numerical diffusion
//! would move mass (HLL: −S_L S_R (h*_R − h*_L)/(S_R − S_L)) although friction holds both. With a
//! friction law, a face between two cells that were at rest when the step began (a dry cell is
//! always at rest) therefore carries no mass flux; its momentum flux (the pressure that friction
//! has to hold) is kept for a wet cell. A dry cell gets nothing through such a face: no mass
//! crosses it, so for the dry cell it is a wall. (Given the resting mass's pressure, a dry cell
//! that a thin front had wetted below h_dry held momentum without mass, and once the front lifted
//! it over h_dry it moved at 1e5 m/s: every step was redone at a ten-thousandth of its Δt.) A mass
//! resting on a slope gentler than φ_bed stays exactly at rest, edges included; a mass released
//! from rest starts to move its mass one step after its momentum.

use super::boundary::{Bc, Edge, Edges};
use super::cell::{Axis, Cell, LineCell, to_grid, velocity};
use super::earth::EarthPressureLaw;
use super::friction::{Basal, FrictionLaw};
use super::model::{Config, Model};
use super::physics::Physics;
use super::reconstruct::{Reconstruction, SHORE_RATIO};
use super::riemann::{Face, FaceFlux, Riemann, Side};
use super::stencil::{Near, Own, Roll, Stencil};
use super::view::StateRef;
use crate::Real;

/// Cell `k` (possibly a ghost, −2 ≤ k < n + 2) of line `line` along `axis`, in the line frame,
/// as the cell `anchor` of the same line sees it (see solid cells in the module documentation):
/// beyond a solid cell between them it is the mirror image across that wall, and beyond the
/// grid's edge the edge's ghost. Used only for a stencil that holds a solid cell, and kept out of
/// line.
#[inline(never)]
fn walled_cell<T: Real>(
    st: &StateRef<'_, T>,
    edges: Edges<'_, T>,
    (axis, line): (Axis, usize),
    anchor: isize,
    k: isize,
    t: T,
) -> LineCell<T> {
    let (k0, mut k, mut flips) = (k, k, 0u32);
    // The fluid cell before the first wall, and the direction towards that wall.
    let mut first = (anchor, 1isize);
    // A stencil reaches two cells beyond its anchor: at most two walls to reflect across.
    for _ in 0..4 {
        let step = if k > anchor { 1 } else { -1 };
        let mut m = anchor;
        let mut wall = None;
        while m != k {
            m += step;
            if st.is_solid(axis, line, m) {
                wall = Some(m);
                break;
            }
        }
        let Some(s) = wall else { break };
        if flips == 0 {
            first = (s - step, step);
        }
        // The wall face is at s − ½ (k > anchor) or s + ½: k's mirror across it.
        k = if step > 0 {
            2 * s - 1 - k
        } else {
            2 * s + 1 - k
        };
        flips += 1;
    }
    let c = edge_cell(st, edges, (axis, line), k, t);
    match flips {
        0 => c,
        1 => {
            // One wall: its ghost stands on the bed continued from the fluid side, where the
            // cell before the wall and the one inside it are wet (module documentation).
            let (edge, step) = first;
            let n = st.len(axis) as isize;
            let inner = edge - step;
            let cell = |m: isize| st.line_cell(axis, line, m.min(n - 1).max(0) as usize);
            let fluid = (0..n).contains(&inner) && !st.is_solid(axis, line, inner);
            let layer = (k0 - edge).abs();
            let e = cell(edge);
            let z = ghost_bed(&e, fluid.then(|| cell(inner)), (layer, true), c.z, edges.hd);
            LineCell { qn: -c.qn, z, ..c }
        }
        // Between two walls (a channel one or two cells wide) the mirror image of the mirror.
        f if f % 2 == 1 => LineCell { qn: -c.qn, ..c },
        _ => c,
    }
}

/// Cell `k` (possibly a ghost, −2 ≤ k < n + 2) of line `line` along `axis`, in the line frame:
/// the cell, or the ghost of the edge's boundary condition.
#[inline]
fn edge_cell<T: Real>(
    st: &StateRef<'_, T>,
    edges: Edges<'_, T>,
    (axis, line): (Axis, usize),
    k: isize,
    t: T,
) -> LineCell<T> {
    // One unsigned comparison for 0 ≤ k < n: a negative k is beyond every grid as a usize.
    if (k as usize) < st.len(axis) {
        return st.line_cell(axis, line, k as usize);
    }
    edge_ghost(st, edges, (axis, line), k, t)
}

/// Where ghost `k` (k < 0 or k ≥ n) of a line of `n` cells stands: its edge, the index of the
/// cell it mirrors (k − 1 from the edge), the edge cell, the cell inside it, and its layer.
#[inline]
fn ghost_layer(axis: Axis, n: isize, k: isize) -> (Edge, isize, isize, isize, isize) {
    if k < 0 {
        let edge = match axis {
            Axis::X => Edge::West,
            Axis::Y => Edge::South,
        };
        (edge, -1 - k, 0, 1, -k)
    } else {
        let edge = match axis {
            Axis::X => Edge::East,
            Axis::Y => Edge::North,
        };
        (edge, 2 * n - 1 - k, n - 1, n - 2, k + 1 - n)
    }
}

/// The bed of ghost layer `layer` (1 next to the edge) beyond the fluid cell `edge`, whose
/// neighbour away from the edge is `inner` (`None`: there is none, a line one cell long, or a
/// solid cell): the edge cell's slope continued, z_edge + layer (z_edge − z_inner). Beyond a
/// wall (`wall`) only where both cells are wet; elsewhere the wall mirrors the bed, `mirror_z`
/// (the mirrored cell's own). One rule for the edges' walls and the solid cells' (module
/// documentation, solid cells; [`Boundaries`]).
#[inline]
fn ghost_bed<T: Real>(
    edge: &LineCell<T>,
    inner: Option<LineCell<T>>,
    (layer, wall): (isize, bool),
    mirror_z: T,
    hd: T,
) -> T {
    match inner {
        Some(i) if !wall || (edge.h > hd && i.h > hd) => {
            edge.z + T::from_u32(layer.unsigned_abs().min(8) as u32) * (edge.z - i.z)
        }
        None if !wall => edge.z,
        _ => mirror_z,
    }
}

/// The ghost `k` (k < 0 or k ≥ n) of a line: its edge's boundary condition applied to the cell
/// it mirrors. On a line shorter than the stencil that cell lies beyond the other edge, and is
/// that edge's ghost (a line one cell long between walls is the cell between two mirrors).
fn edge_ghost<T: Real>(
    st: &StateRef<'_, T>,
    edges: Edges<'_, T>,
    (axis, line): (Axis, usize),
    k: isize,
    t: T,
) -> LineCell<T> {
    let n = st.len(axis) as isize;
    let at = |m: isize| st.line_cell(axis, line, m.min(n - 1).max(0) as usize);
    // The bed beyond an open or inflow edge continues the edge cell's slope: on a flat ghost
    // the limiter zeroes the edge cell's η slope and with it the cell's bed drive, and a
    // uniform flow down a slope chokes at the edge. Beyond a wall it does so where the edge
    // cell and the one inside it are wet; elsewhere the wall mirrors the bed (`mirror`).
    let outside = |edge: Edge, edge_index: isize, inner: isize, (layer, mirror): (isize, isize)| {
        move || {
            let c = at(edge_index);
            let wall = matches!(edges.bcs.on(edge), Bc::Wall);
            let inside = (n > 1).then(|| at(inner));
            (
                c,
                ghost_bed(&c, inside, (layer, wall), at(mirror).z, edges.hd),
            )
        }
    };
    let waves = (edges.gk, edges.hd);
    let (edge, mirror, edge_index, inner, layer) = ghost_layer(axis, n, k);
    let mirrored = || {
        if (0..n).contains(&mirror) {
            at(mirror)
        } else {
            let (far, m, e, i, l) = ghost_layer(axis, n, mirror);
            edges
                .bcs
                .ghost_with(far, || at(m), outside(far, e, i, (l, m)), t, waves)
        }
    };
    edges.bcs.ghost_with(
        edge,
        mirrored,
        outside(edge, edge_index, inner, (layer, mirror)),
        t,
        waves,
    )
}

/// The flux through face `f` of a line (between cells f − 1 and f), from the cells as the
/// face's two sides see them: each side's own cells, reflected where a solid cell stands on
/// that side; a face with a solid cell on one side is a wall seen from the other (the solid
/// side is the mirror image of the fluid one), a face between two solid cells, or between a
/// solid cell and the grid's edge, carries nothing.
#[inline]
fn line_face<C: Config>(
    m: &Model<C>,
    st: &StateRef<'_, C::T>,
    t: C::T,
    (axis, line): (Axis, usize),
    f: usize,
    is_static: bool,
) -> Face<C::T> {
    let k = f as isize;
    let n = st.len(axis) as isize;
    let (sl, sr) = if st.solid.is_empty() {
        (false, false)
    } else {
        (st.is_solid(axis, line, k - 1), st.is_solid(axis, line, k))
    };
    let (al, ar) = match (sl, sr) {
        (false, false) => (k - 1, k),
        (true, false) if k < n => (k, k),
        (false, true) if k > 0 => (k - 1, k - 1),
        _ => return Face::ZERO,
    };
    let wall = wall_at(m, (axis, f, st.len(axis)), (sl, sr));
    let edges = m.edges();
    // Without a solid cell in the stencil every cell is the line's own or an edge's ghost.
    let walled = !st.solid.is_empty()
        && (sl || sr || st.is_solid(axis, line, k - 2) || st.is_solid(axis, line, k + 1));
    let c = |a: isize, q: isize| {
        if walled {
            walled_cell(st, edges, (axis, line), a, q, t)
        } else {
            edge_cell(st, edges, (axis, line), q, t)
        }
    };
    let mut s = Stencil::new(m, [c(al, k - 2), c(al, k - 1), c(ar, k), c(ar, k + 1)]);
    face_flux(m, &mut s, is_static, wall)
}

impl<T: Real> Near<T> {
    #[inline(always)]
    fn new(c: LineCell<T>, hd: T) -> Self {
        Near {
            h: c.h,
            u: velocity(c.qn, c.h, hd),
            v: velocity(c.qt, c.h, hd),
            eta: c.h + c.z,
        }
    }
}

impl<T: Real> Own<T> {
    #[inline(always)]
    fn new<C: Config<T = T>>(m: &Model<C>, [a, b, c]: [&Near<T>; 3], wet: bool) -> Self {
        let k = m.phys.earth().k(c.u - a.u, b.u * b.u + b.v * b.v);
        let rc = m.scheme.recon();
        if !C::Recon::ORDER2 {
            // First order: the face values are the cell's own, read from the cell, and so,
            // mostly, is the celerity (`face_flux`).
            let own = Side {
                h: b.h,
                u: b.u,
                v: b.v,
                k,
            };
            return Own {
                k,
                c: own.celerity(m.phys.g()),
                eta: (b.eta, b.eta),
                huv: None,
            };
        }
        if wet {
            let [eta, h, u, v] = rc.faces4(
                [a.eta, a.h, a.u, a.v],
                [b.eta, b.h, b.u, b.v],
                [c.eta, c.h, c.u, c.v],
            );
            Own {
                k,
                c: T::ZERO,
                eta,
                huv: Some([h, u, v]),
            }
        } else {
            Own {
                k,
                c: T::ZERO,
                eta: rc.faces(a.eta, b.eta, c.eta),
                huv: None,
            }
        }
    }
}

impl<T: Real> Stencil<T> {
    #[inline(always)]
    fn new<C: Config<T = T>>(m: &Model<C>, cells: [LineCell<T>; 4]) -> Self {
        let hd = m.phys.h_dry();
        let gk = m.edges().gk;
        let [c0, c1, c2, c3] = cells;
        // Written out: a loop over the cells stays a loop at opt-level s.
        let at = |c: &LineCell<T>, k: u32| {
            let [w, u, d] = regime(c, (gk, hd));
            bits(w, u, d, k)
        };
        // First order reads no face rule, hence no regime (`face_flux`).
        let regime = if C::Recon::ORDER2 {
            at(&c0, 0) | at(&c1, 1) | at(&c2, 2) | at(&c3, 3)
        } else {
            0
        };
        let cells = [
            Near::new(c0, hd),
            Near::new(c1, hd),
            Near::new(c2, hd),
            Near::new(c3, hd),
        ];
        let [n0, n1, n2, n3] = &cells;
        Stencil {
            own: [
                Own::new(m, [n0, n1, n2], regime & 0b0111 == 0b0111),
                Own::new(m, [n1, n2, n3], regime & 0b1110 == 0b1110),
            ],
            cells,
            regime,
        }
    }

    /// Cell k (0 ≤ k < 4) of the stencil.
    #[inline(always)]
    fn cell(&self, k: usize) -> &Near<T> {
        &self.cells[k & 3]
    }

    /// The [`Own`] values of the middle cell `slot` (1 or 2).
    #[inline(always)]
    fn own(&mut self, slot: usize) -> &mut Own<T> {
        &mut self.own[(slot + 1) & 1]
    }

    /// The stencil of the next face: the cells shifted down by one and `next` after them.
    #[inline(always)]
    fn push<C: Config<T = T>>(&mut self, m: &Model<C>, next: LineCell<T>) {
        let hd = m.phys.h_dry();
        if C::Recon::ORDER2 {
            let [wet, up, down] = regime(&next, (m.edges().gk, hd));
            self.regime = ((self.regime >> 1) & 0x07_0707) | bits(wet, up, down, 3);
        }
        let n4 = Near::new(next, hd);
        let wet = self.regime & 0b1110 == 0b1110;
        let [_, _, n2, n3] = &self.cells;
        let own = Own::new(m, [n2, n3, &n4], wet);
        // Shifted in place, element by element: built as new arrays the shift cost x86-64
        // Saint-Venant 1-D 24 instructions per cell-step more and the M4F water scene 49 per
        // cell update (`scripts/measure-speed`, `scripts/measure-firmware`).
        self.own[0] = self.own[1];
        self.own[1] = own;
        self.cells[0] = self.cells[1];
        self.cells[1] = self.cells[2];
        self.cells[2] = self.cells[3];
        self.cells[3] = n4;
    }
}

/// A cell's bits in [`Stencil`]'s `regime` word at position `k`: wet, supercritical along +n
/// and along −n.
#[inline(always)]
fn bits(wet: bool, up: bool, down: bool, k: u32) -> u32 {
    (u32::from(wet) | (u32::from(up) << 8) | (u32::from(down) << 16)) << k
}

/// Whether cell `c` is wet (h > h_dry), supercritical along +n and along −n (q² > g K h³).
#[inline(always)]
fn regime<T: Real>(c: &LineCell<T>, (gk, hd): (T, T)) -> [bool; 3] {
    let wet = c.h > hd;
    let fast = wet && c.qn * c.qn > gk * c.h * c.h * c.h;
    [wet, fast && c.qn > T::ZERO, fast && !(c.qn > T::ZERO)]
}

impl<T: Real, const Y: bool> Roll<T, Y> {
    /// The line's axis.
    const AXIS: Axis = if Y { Axis::Y } else { Axis::X };

    /// The faces of line `line` along `axis` from face `f` (0 ≤ f ≤ n) on, at time `t`.
    #[inline]
    pub(crate) fn new<C: Config<T = T>>(
        (m, st, t): (&Model<C>, &StateRef<'_, T>, T),
        line: usize,
        f: usize,
    ) -> Self {
        let axis = Self::AXIS;
        let edges = m.edges();
        let k = f as isize;
        let cell = |q: isize| edge_cell(st, edges, (axis, line), q, t);
        let (mut solid, mut rest) = (0u8, 0u8);
        for (b, q) in (k - 2..k + 2).enumerate() {
            let (s, r) = Self::flags(m, st, (axis, line), q);
            solid |= u8::from(s) << b;
            rest |= u8::from(r) << b;
        }
        Roll {
            line,
            f,
            stencil: Stencil::new(m, [cell(k - 2), cell(k - 1), cell(k), cell(k + 1)]),
            solid,
            rest,
        }
    }

    /// Whether cell q of the line is solid, and whether it is a cell of the grid at rest when
    /// the step began (read only where a friction law can hold a mass: static faces, module
    /// documentation; frictionless, the M4F's water scene 1,035 → 972 instructions per cell
    /// update, `scripts/measure-firmware`).
    #[inline]
    fn flags<C: Config<T = T>>(
        m: &Model<C>,
        st: &StateRef<'_, T>,
        (axis, line): (Axis, usize),
        q: isize,
    ) -> (bool, bool) {
        let inside = (q as usize) < st.len(axis);
        let held = !m.phys.friction().none();
        let rest = held && inside && st.line_at_rest(axis, line, q as usize);
        (st.is_solid(axis, line, q), rest)
    }

    /// The flux through the current face, [`x_face`]'s or [`y_face`]'s to the bit.
    ///
    /// Inlined into the step's loops on a hosted target, called on bare metal: inlined, this and
    /// [`Self::advance`] take a Saint-Venant cell-step on x86-64 from 1,375 to 1,315
    /// instructions, and on the Cortex-M4F the water scene's cell update from 2,911 to 2,823,
    /// for 9.6 KB more flash and a stack that no longer fits the soft-float `nofpu_costs`
    /// (README, Speed; `scripts/measure-speed`, `scripts/measure-firmware`).
    #[cfg_attr(target_os = "none", inline)]
    #[cfg_attr(not(target_os = "none"), inline(always))]
    pub(crate) fn face<C: Config<T = T>>(
        &mut self,
        (m, st, t): (&Model<C>, &StateRef<'_, T>, T),
    ) -> Face<T> {
        let (axis, line, f) = (Self::AXIS, self.line, self.f);
        let is_static = self.rest & 0b0110 == 0b0110;
        if self.solid != 0 {
            return line_face(m, st, t, (axis, line), f, is_static);
        }
        let wall = wall_at(m, (axis, f, st.len(axis)), (false, false));
        face_flux(m, &mut self.stencil, is_static, wall)
    }

    /// On to the next face; inlined as [`Self::face`] is.
    #[cfg_attr(target_os = "none", inline)]
    #[cfg_attr(not(target_os = "none"), inline(always))]
    pub(crate) fn advance<C: Config<T = T>>(
        &mut self,
        (m, st, t): (&Model<C>, &StateRef<'_, T>, T),
    ) {
        self.f += 1;
        let q = self.f as isize + 1;
        let next = edge_cell(st, m.edges(), (Self::AXIS, self.line), q, t);
        self.stencil.push(m, next);
        let (s, r) = Self::flags(m, st, (Self::AXIS, self.line), q);
        self.solid = (self.solid >> 1) | (u8::from(s) << 3);
        self.rest = (self.rest >> 1) | (u8::from(r) << 3);
    }
}

/// Which side of face `f` of a line of `n` cells along `axis` is a wall: a solid cell on its
/// left or right (`solid`), or the line's first or last face on a wall edge.
#[inline(always)]
fn wall_at<C: Config>(
    m: &Model<C>,
    (axis, f, n): (Axis, usize, usize),
    (sl, sr): (bool, bool),
) -> Wall {
    let (lower, upper) = match axis {
        Axis::X => (Edge::West, Edge::East),
        Axis::Y => (Edge::South, Edge::North),
    };
    let is_wall = |e: Edge| matches!(m.bcs.on(e), Bc::Wall);
    if sl || (f == 0 && is_wall(lower)) {
        Wall::Left
    } else if sr || (f == n && is_wall(upper)) {
        Wall::Right
    } else {
        Wall::None
    }
}

/// Which side of a face is a wall (an edge wall or a solid cell), whose face values are the
/// mirror image of the other side's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Wall {
    /// Fluid on both sides.
    None,
    /// The left (lower) side is the wall.
    Left,
    /// The right (upper) side is the wall.
    Right,
}

/// The reconstructed values (h, η, u, v) of the stencil's cell `slot` (1: the face's left cell,
/// at its east face; 2: the right cell, at its west face) by the face's rule ([`face_rule`]): h,
/// u and v are the cell's own values at a margin face, and η is reconstructed (η = z_b in a dry
/// cell) unless the rule gives the cell its own η there. Away from a shoreline the values are
/// the cell's [`Own`] ones, made once for both its faces.
#[inline(always)]
fn face_values<T: Real, Rc: Reconstruction<T>, const EAST: bool>(
    s: &mut Stencil<T>,
    rc: &Rc,
    rule: FaceRule,
) -> (T, T, T, T) {
    let pick = |(w, e): (T, T)| if EAST { e } else { w };
    // b is the left cell of its east face (slot 1) and the right cell of its west face (slot 2).
    let slot = if EAST { 1 } else { 2 };
    let own = if EAST {
        rule.eta_first.0
    } else {
        rule.eta_first.1
    };
    let b = *s.cell(slot);
    if Rc::SHORE_DIFFERS && rule.shore {
        // The shoreline's reconstruction, for this face alone.
        let (a, c) = (*s.cell(slot - 1), *s.cell(slot + 1));
        let recon = |a: T, b: T, c: T| pick(rc.faces_at_shore(a, b, c));
        let eta = if own {
            b.eta
        } else {
            recon(a.eta, b.eta, c.eta)
        };
        if rule.margin {
            return (b.h, eta, b.u, b.v);
        }
        return (
            recon(a.h, b.h, c.h),
            eta,
            recon(a.u, b.u, c.u),
            recon(a.v, b.v, c.v),
        );
    }
    let o = *s.own(slot);
    let eta = if own { b.eta } else { pick(o.eta) };
    if rule.margin {
        return (b.h, eta, b.u, b.v);
    }
    // Not a margin: the four cells are wet, so the cell's own values hold h, u and v (`Own`
    // makes them wherever the cell and both neighbours are wet).
    match o.huv {
        Some([h, u, v]) => (pick(h), eta, pick(u), pick(v)),
        None => (b.h, eta, b.u, b.v),
    }
}

/// How the face between the middle two of four consecutive cells is reconstructed: whether it
/// is a margin face (one of the four cells is dry: h, u, v at first order on both sides), and
/// whether the left and the right cell take their own η there instead of the reconstructed one
/// (a wet cell facing a dry one that lies below its surface; see wet/dry margins in the module
/// documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct FaceRule {
    margin: bool,
    eta_first: (bool, bool),
    shore: bool,
}

#[inline(always)]
fn face_rule<T: Real, Rc: Reconstruction<T>>(s: &Stencil<T>, rc: &Rc) -> FaceRule {
    let dry = s.wet() != 0b1111;
    let margin = dry || (Rc::ORDER2 && rc.order2() && jump(s.up(), s.down()));
    let [c0, c1, c2, c3] = [s.cell(0), s.cell(1), s.cell(2), s.cell(3)];
    // A shoreline: a cell of the stencil less than SHORE_RATIO of the deepest one deep.
    let shore = Rc::SHORE_DIFFERS && rc.shore_differs() && {
        let (lo, hi) = [c0, c1, c2, c3]
            .iter()
            .fold((T::MAX, T::ZERO), |(lo, hi), c| (lo.min(c.h), hi.max(c.h)));
        lo < T::from_f64(SHORE_RATIO) * hi
    };
    // Only a face with a dry cell can give a wet side its own η (below).
    if !dry {
        return FaceRule {
            margin,
            eta_first: (false, false),
            shore,
        };
    }
    // The middle cells' surfaces at the face: their own, made once for both their faces, or
    // the shoreline's.
    let (eta_l, eta_r) = if shore {
        (
            rc.faces_at_shore(c0.eta, c1.eta, c2.eta).1,
            rc.faces_at_shore(c1.eta, c2.eta, c3.eta).0,
        )
    } else {
        (s.own[0].eta.1, s.own[1].eta.0)
    };
    let (wet_l, wet_r) = (s.wet() & 0b0010 != 0, s.wet() & 0b0100 != 0);
    // The dry side's face value is its face bed. The wet side's reconstructed surface throttles
    // its outflow (h* < h) although its own surface stands above that bed: take its own η.
    let first_l = wet_l && !wet_r && eta_r > eta_l - c1.h && c1.eta > eta_r;
    let first_r = wet_r && !wet_l && eta_l > eta_r - c2.h && c2.eta > eta_l;
    FaceRule {
        margin,
        eta_first: (first_l, first_r),
        shore,
    }
}

/// Whether a hydraulic jump stands in the stencil: two neighbours whose characteristics of one
/// family cross the face between them from both sides, supercritical flow meeting subcritical
/// flow against it (u > c on the upstream side, u < c on the downstream one, in the direction of
/// the flow; c² = g K h). The faces of such a stencil take h, u and v at first order, as a
/// margin does: a second-order reconstruction across a standing jump makes the cells behind it
/// carry an oscillating, non-uniform discharge (`tests/tests/boundaries.rs`).
#[inline(always)]
fn jump(up: u8, down: u8) -> bool {
    // Neighbours k, k + 1 (k = 0, 1, 2): k supercritical along +n and k + 1 not, or k + 1
    // supercritical along −n and k not.
    let pairs = (up & !(up >> 1)) | (!down & (down >> 1));
    pairs & 0b0111 != 0
}

/// The face flux from the stencil of the four cells around the face, in the line frame, with
/// the two sides' reconstructed depth and surface there.
#[inline(always)]
pub(crate) fn face_flux<C: Config>(
    m: &Model<C>,
    s: &mut Stencil<C::T>,
    is_static: bool,
    wall: Wall,
) -> Face<C::T> {
    let phys = &m.phys;
    let hd = phys.h_dry();
    let rc = m.scheme.recon();
    // A wall's side is the mirror image of the fluid side (solid cells, module documentation).
    let mirror = |(h, eta, u, v): (C::T, C::T, C::T, C::T)| (h, eta, -u, v);
    // Each side's values made once (one copy of each in the code). At first order every rule
    // gives the cells' own values (a margin's h, u, v and own η are the reconstruction's then),
    // so they are read from the cells without one, and a stencil makes no regime masks and no
    // reconstructed values at first order (`Stencil::new`, `Own::new`): the same bits, and on
    // the M4F's first-order water scene 2,864 → 2,534 instructions per cell update (two
    // stages then, `scripts/measure-firmware`).
    let (l, r) = if C::Recon::ORDER2 {
        // The east face of c1 and the west face of c2, by this face's rule.
        let rule = face_rule(s, rc);
        (
            (wall != Wall::Left).then(|| face_values::<_, _, true>(s, rc, rule)),
            (wall != Wall::Right).then(|| face_values::<_, _, false>(s, rc, rule)),
        )
    } else {
        let own = |c: &Near<C::T>| (c.h, c.eta, c.u, c.v);
        (
            (wall != Wall::Left).then(|| own(s.cell(1))),
            (wall != Wall::Right).then(|| own(s.cell(2))),
        )
    };
    let ((h_l, eta_l, u_l, v_l), (h_r, eta_r, u_r, v_r)) = match (l, r) {
        (Some(l), Some(r)) => (l, r),
        (Some(l), None) => (l, mirror(l)),
        (None, Some(r)) => (mirror(r), r),
        (None, None) => return Face::ZERO,
    };
    let (z_l, z_r) = (eta_l - h_l, eta_r - h_r);
    let z_star = z_l.max(z_r).min(eta_l.min(eta_r));
    let zero = C::T::ZERO;
    let hl_s = (eta_l - z_star).min(h_l).max(zero);
    let hr_s = (eta_r - z_star).min(h_r).max(zero);
    let left = Side {
        h: hl_s,
        u: u_l,
        v: v_l,
        k: s.own(1).k,
    };
    let right = Side {
        h: hr_s,
        u: u_r,
        v: v_r,
        k: s.own(2).k,
    };
    let (c1, c2) = (s.cell(1).h, s.cell(2).h);
    let g = phys.g();
    // At first order a side whose depth is its cell's has the cell's celerity, made once per
    // cell (`Own`): the same operations on the same values, one square root per cell and axis
    // instead of one per side (the M4F's first-order water scene 1,086 → 1,035 instructions per
    // cell update, `scripts/measure-firmware`). A side with the cell's depth has the cell's K
    // (`Own::k`), so the celerity's operands are the same; a dry side's celerity is never read
    // (`super::riemann`'s wave speeds).
    let c = if C::Recon::ORDER2 {
        [left.celerity(g), right.celerity(g)]
    } else {
        let given = |side: &Side<C::T>, h: C::T, c: C::T| {
            if side.h == h { c } else { side.celerity(g) }
        };
        [given(&left, c1, s.own(1).c), given(&right, c2, s.own(2).c)]
    };
    let (f, speed) = m.scheme.riemann().flux_given(&left, &right, g, c);
    let half_g = g / C::T::from_u32(2);
    let [f0, f1, f2] = f;
    // Static faces (module documentation): only with a friction law that can hold a mass.
    let f0 = if is_static && !phys.friction().none() {
        zero
    } else {
        f0
    };
    let held = is_static && !phys.friction().none();
    let side = |h: C::T, m: C::T| {
        if held && h < hd {
            [zero; 3]
        } else {
            [f0, m, f2]
        }
    };
    Face {
        flux: FaceFlux {
            left: side(c1, f1 + half_g * (h_l + hl_s) * (z_star - z_l)),
            right: side(c2, f1 + half_g * (h_r + hr_s) * (z_star - z_r)),
            speed,
        },
        left: [h_l, eta_l],
        right: [h_r, eta_r],
    }
}

/// The flux through x-face `f` of row `j` (between cells f − 1 and f, 0 ≤ f ≤ nx) at time `t`.
#[inline]
pub(crate) fn x_face<C: Config>(
    m: &Model<C>,
    st: &StateRef<'_, C::T>,
    t: C::T,
    f: usize,
    j: usize,
) -> Face<C::T> {
    let is_static = f > 0 && f < st.nx && st.at_rest(f - 1, j) && st.at_rest(f, j);
    line_face(m, st, t, (Axis::X, j), f, is_static)
}

/// The flux through y-face `f` of column `i` (between cells f − 1 and f, 0 ≤ f ≤ ny) at time `t`.
#[inline]
pub(crate) fn y_face<C: Config>(
    m: &Model<C>,
    st: &StateRef<'_, C::T>,
    t: C::T,
    i: usize,
    f: usize,
) -> Face<C::T> {
    let is_static = f > 0 && f < st.ny && st.at_rest(i, f - 1) && st.at_rest(i, f);
    line_face(m, st, t, (Axis::Y, i), f, is_static)
}

/// The centred bed-slope source of a cell along one line, −g (h_w + h_e)/2 (z_e − z_w)/Δ, from its
/// own reconstructed face values (h, η) at its west face `w` and its east face `e` (zero at first
/// order, where they are the cell's own), as the normal-momentum rate.
#[inline]
fn bed_source_along<T: Real>([h_w, eta_w]: [T; 2], [h_e, eta_e]: [T; 2], g: T, delta: T) -> T {
    let (z_w, z_e) = (eta_w - h_w, eta_e - h_e);
    -g * (h_w + h_e) / T::from_u32(2) * (z_e - z_w) / delta
}

/// The rate of change dU/dt of cell (i, j) from its faces (west, east, and `y` = (south, north))
/// and its bed: −(F_e − F_w)/Δx − (G_n − G_s)/Δy + S, S the bed source of the cell's own face
/// values, which its faces carry (each face reconstructed once, module documentation); 0 in a
/// solid cell. Without `y` (a line along x, [`super::step`]) the rate is the x sweep's alone: no
/// y flux, no y bed source.
#[inline]
pub(crate) fn cell_rate<C: Config>(
    m: &Model<C>,
    st: &StateRef<'_, C::T>,
    (i, j): (usize, usize),
    [west, east]: [&Face<C::T>; 2],
    y: Option<[&Face<C::T>; 2]>,
) -> [C::T; 3] {
    if st.solid_at(i, j) {
        return [C::T::ZERO; 3];
    }
    let gx = sweep_rate(m, st.spacing.0, [west, east], Axis::X);
    let Some(faces) = y else {
        return gx;
    };
    let gy = sweep_rate(m, st.spacing.1, faces, Axis::Y);
    [gx[0] + gy[0], gx[1] + gy[1], gx[2] + gy[2]]
}

/// [`cell_rate`] of a line along y (a column between walls west and east, [`super::step`]): the
/// y sweep's alone, no x flux, no x bed source.
#[inline]
pub(crate) fn column_rate<C: Config>(
    m: &Model<C>,
    st: &StateRef<'_, C::T>,
    (i, j): (usize, usize),
    faces: [&Face<C::T>; 2],
) -> [C::T; 3] {
    if st.solid_at(i, j) {
        return [C::T::ZERO; 3];
    }
    sweep_rate(m, st.spacing.1, faces, Axis::Y)
}

/// One sweep's part of a cell's rate, in (h, hU, hV): −(F_hi − F_lo)/Δ along `axis` from the
/// cell's lower and upper faces `lo`, `hi`, and the bed source of its own face values they carry
/// (second order only: at first order they are the cell's own and it is zero).
#[inline(always)]
fn sweep_rate<C: Config>(
    m: &Model<C>,
    delta: C::T,
    [lo, hi]: [&Face<C::T>; 2],
    axis: Axis,
) -> [C::T; 3] {
    // Written out, as `super::riemann`'s HLL flux is: a loop stays a loop at opt-level s (the
    // M4F's first-order water scene 1,146 → 1,086 instructions per cell update).
    let ([h0, h1, h2], [l0, l1, l2]) = (hi.flux.left, lo.flux.right);
    let mut r = [-(h0 - l0) / delta, -(h1 - l1) / delta, -(h2 - l2) / delta];
    if m.scheme.recon().order() > 1 {
        r[1] += bed_source_along(lo.right, hi.left, m.phys.g(), delta);
    }
    to_grid(r, axis)
}

/// One forward-Euler stage, U + Δt·rate: the depth is kept ≥ 0 (the returned flag says whether
/// it had to be, which under the CFL condition happens only by round-off) and a dry cell carries
/// no momentum.
#[inline]
pub(crate) fn advance<T: Real>(c: &Cell<T>, rate: &[T; 3], dt: T, h_dry: T) -> (Cell<T>, bool) {
    let h = c.h + dt * rate[0];
    let clamped = h < T::ZERO;
    let h = h.max(T::ZERO);
    let wet = h > h_dry;
    let (hu, hv) = if wet {
        (c.hu + dt * rate[1], c.hv + dt * rate[2])
    } else {
        (T::ZERO, T::ZERO)
    };
    (Cell { h, hu, hv }, clamped)
}

/// The component-wise sum a + b of two rates: the second stage of the step adds its rate to the
/// first's, so that the step is U⁰ + ½Δt (L(U⁰) + L(U¹)) (Heun; SSP-RK2, Shu & Osher 1988).
#[inline]
pub(crate) fn sum<T: Real>(a: &[T; 3], b: &[T; 3]) -> [T; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The first stage U¹ = U⁰ + Δt L(U⁰) of a step (`advance`). A cell that was at rest gets the
/// step's friction (`rub`, with the nonhydrostatic bed pressure `p_nh` (m²/s²) of the start
/// state) already here: if friction holds it, U¹ is at rest too and the second stage sees the
/// same forces, so whether a resting mass starts to move depends on the forces alone, not on Δt.
/// A moving cell gets its friction once, after the second stage.
#[inline]
pub(crate) fn first_stage<T: Real, E: EarthPressureLaw<T>, F: FrictionLaw<T>>(
    c0: &Cell<T>,
    rate: &[T; 3],
    dt: T,
    phys: &Physics<T, E, F>,
    p_nh: T,
) -> (Cell<T>, bool) {
    let (next, clamped) = advance(c0, rate, dt, phys.h_dry());
    if c0.hu == T::ZERO && c0.hv == T::ZERO {
        (rub(&next, phys, dt, p_nh), clamped)
    } else {
        (next, clamped)
    }
}

/// Bed friction over the whole step Δt, after the hyperbolic step (Lie splitting), pressing with
/// the bed pressure g h + p_nh ([`Physics::bed_pressure`], eq. 32 at the bed; p_nh = 0 in a
/// hydrostatic step): with the Coulomb threshold a mass the other forces cannot move stays
/// exactly at rest.
#[inline]
pub(crate) fn rub<T: Real, E: EarthPressureLaw<T>, F: FrictionLaw<T>>(
    c: &Cell<T>,
    phys: &Physics<T, E, F>,
    dt: T,
    p_nh: T,
) -> Cell<T> {
    if phys.friction().none() {
        return *c;
    }
    let bed = Basal {
        h: c.h,
        normal: phys.bed_pressure(c, p_nh),
        g: phys.g(),
    };
    let (hu, hv) = phys.friction().apply(c.hu, c.hv, &bed, dt);
    Cell { h: c.h, hu, hv }
}

/// The time step Δt = cfl / r for the largest rate r (1/s) of a cell's own faces,
/// r = max_cells (max(s_w, s_e)/Δx + max(s_s, s_n)/Δy) with the face wave speeds s (m/s),
/// capped at `dt_max`.
#[inline]
pub(crate) fn time_step<T: Real>(cfl: T, rate: T, dt_max: T) -> T {
    if rate > T::ZERO {
        (cfl / rate).min(dt_max)
    } else {
        dt_max
    }
}

/// The largest second-stage Courant number a step accepts before it is redone with a smaller
/// Δt: the positivity bound of the hydrostatic reconstruction (the upper end of
/// [`crate::limits::CFL`]).
pub const COURANT_LIMIT: f64 = 0.5;

/// The most times one step is redone. Each retry scales Δt by cfl / (second-stage Courant
/// number), so three retries cover speeds growing tenfold within a step.
pub const MAX_RETRIES: u32 = 3;

/// The capped Δt for a retry when the second stage's Courant number exceeds `limit`, else
/// `None`.
pub(crate) fn retry_cap<T: Real>(dt: T, courant2: T, limit: T, cfl: T) -> Option<T> {
    if courant2 > limit {
        Some(dt * cfl / courant2)
    } else {
        None
    }
}
