//! The operations of the finite-volume step that the kernel's fixed-size grid and the host's
//! solver share: one implementation of each formula, called over storage each side owns.
//!
//! A step needs, for every face, the numerical flux ([`x_face`], [`y_face`]), and for every cell,
//! the rate of change from its four faces and its bed ([`cell_rate`]), an Euler stage
//! ([`advance`]), the SSP-RK2 average ([`average`]) and friction ([`rub`]). The grid is read
//! through [`CellSource`]; cells beyond the edges are the ghosts of [`Boundaries`].
//!
//! # The face flux with hydrostatic reconstruction
//!
//! At the face between cells L and R (Audusse, Bouchut, Bristeau, Klein & Perthame 2004):
//! reconstruct h, η = h + z_b, u and v to the face from each side (the [`Reconstruction`]), so
//! z_b,L = η_L − h_L and z_b,R = η_R − h_R; then
//!
//! ```text
//! z* = max(z_b,L, z_b,R),   h*_L = max(0, η_L − z*),   h*_R = max(0, η_R − z*)
//! F* = F(h*_L, u_L, v_L; h*_R, u_R, v_R)             the Riemann solver
//! F_L = F* + (0, g (h_L² − h*_L²)/2, 0)               flux leaving cell L
//! F_R = F* + (0, g (h_R² − h*_R²)/2, 0)               flux entering cell R
//! ```
//!
//! and each cell adds the centred bed-slope source −g (h_w + h_e)/2 (z_e − z_w)/Δx of its own
//! reconstructed face values (zero at first order). The scheme keeps h ≥ 0 under the CFL
//! condition, is consistent with the source −g h ∂z_b/∂x of eq. (43), and keeps a lake at rest
//! (h + z_b constant, u = v = 0, K = 1) at rest to round-off, wet/dry margins included.
//!
//! The earth pressure coefficient of each side comes from the cell's own deformation along the
//! face normal, K(u(i+1) − u(i−1), |u|²) (eq. 39), so K_x and K_y switch independently.
//!
//! # Static faces
//!
//! The hydrostatic reconstruction balances a level lake; a granular mass held at rest by friction
//! has a sloping surface, and between two such cells the Riemann solver's numerical diffusion
//! would move mass (HLL: −S_L S_R (h*_R − h*_L)/(S_R − S_L)) although friction holds both. With a
//! friction law, a face between two cells that were at rest when the step began (a dry cell is
//! always at rest) therefore carries no mass flux; its momentum flux (the pressure that friction
//! has to hold) is kept. A mass resting on a slope gentler than φ_bed stays exactly at rest, edges
//! included; a mass released from rest starts to move its mass one step after its momentum.

use super::boundary::{Boundaries, Edge};
use super::cell::{Axis, Cell, LineCell, to_grid, velocity};
use super::physics::{EarthPressureLaw, FrictionLaw, Physics};
use super::reconstruct::Reconstruction;
use super::riemann::{Riemann, Side};
use crate::{Error, Real, limits};

/// Read access to a grid's cells: what the shared operations need.
pub trait CellSource<T: Real> {
    /// Cells along x.
    fn nx(&self) -> usize;
    /// Cells along y.
    fn ny(&self) -> usize;
    /// The state of cell (i, j), i < nx, j < ny.
    fn cell(&self, i: usize, j: usize) -> Cell<T>;
    /// The bed elevation of cell (i, j) (m).
    fn zb(&self, i: usize, j: usize) -> T;
    /// Whether cell (i, j) was at rest (zero momentum; a dry cell always is) when the current step
    /// began (see static faces in the module documentation). The default, `false`, treats every
    /// face as moving.
    fn at_rest(&self, _i: usize, _j: usize) -> bool {
        false
    }
}

/// The numerical scheme: Riemann solver, reconstruction and Courant number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scheme<T, R, Rc> {
    riemann: R,
    recon: Rc,
    cfl: T,
}

impl<T: Real, R: Riemann<T>, Rc: Reconstruction<T>> Scheme<T, R, Rc> {
    /// The scheme with Courant number `cfl` in [`limits::CFL`] (0.45 is a good default).
    pub fn new(riemann: R, recon: Rc, cfl: T) -> Result<Self, Error> {
        limits::CFL.check("cfl", cfl)?;
        Ok(Scheme {
            riemann,
            recon,
            cfl,
        })
    }

    /// The Riemann solver.
    pub fn riemann(&self) -> &R {
        &self.riemann
    }
    /// The reconstruction.
    pub fn recon(&self) -> &Rc {
        &self.recon
    }
    /// The Courant number.
    pub fn cfl(&self) -> T {
        self.cfl
    }
}

/// The flux through one face, as seen by the cells on its two sides, in the face's line frame
/// (mass, normal momentum, tangential momentum), with the largest wave speed there.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FaceFlux<T> {
    /// Flux leaving the cell on the low-index side.
    pub left: [T; 3],
    /// Flux entering the cell on the high-index side.
    pub right: [T; 3],
    /// Largest |wave speed| (m/s).
    pub speed: T,
}

/// Cell `k` (possibly a ghost, −2 ≤ k < n + 2) of line `line` along `axis`, in the line frame.
#[inline]
pub fn line_cell<T: Real, S: CellSource<T> + ?Sized>(
    src: &S,
    bcs: &Boundaries<T>,
    axis: Axis,
    line: usize,
    k: isize,
    t: T,
) -> LineCell<T> {
    let n = match axis {
        Axis::X => src.nx(),
        Axis::Y => src.ny(),
    };
    let at = |m: usize| -> LineCell<T> {
        let m = m.min(n.saturating_sub(1));
        let (i, j) = match axis {
            Axis::X => (m, line),
            Axis::Y => (line, m),
        };
        LineCell::new(src.cell(i, j), src.zb(i, j), axis)
    };
    if k >= 0 && (k as usize) < n {
        return at(k as usize);
    }
    let (edge, layer, mirror, edge_index) = if k < 0 {
        let layer = k.unsigned_abs();
        let edge = match axis {
            Axis::X => Edge::West,
            Axis::Y => Edge::South,
        };
        (edge, layer, layer - 1, 0)
    } else {
        let layer = k as usize + 1 - n;
        let edge = match axis {
            Axis::X => Edge::East,
            Axis::Y => Edge::North,
        };
        (edge, layer, n.saturating_sub(layer), n.saturating_sub(1))
    };
    let _ = layer;
    bcs.ghost(edge, at(mirror), at(edge_index), t, axis)
}

/// The face flux from the stencil of the four cells around the face, in the line frame.
#[inline]
pub fn face_flux<T, R, Rc, E, F>(
    s: &[LineCell<T>; 4],
    is_static: bool,
    scheme: &Scheme<T, R, Rc>,
    phys: &Physics<T, E, F>,
) -> FaceFlux<T>
where
    T: Real,
    R: Riemann<T>,
    Rc: Reconstruction<T>,
    E: EarthPressureLaw<T>,
    F: FrictionLaw<T>,
{
    let [c0, c1, c2, c3] = s;
    let hd = phys.h_dry();
    let u = |c: &LineCell<T>| velocity(c.qn, c.h, hd);
    let v = |c: &LineCell<T>| velocity(c.qt, c.h, hd);
    let (u0, u1, u2, u3) = (u(c0), u(c1), u(c2), u(c3));
    let rc = scheme.recon();
    let eta = |c: &LineCell<T>| c.h + c.z;
    // The right face of c1 and the left face of c2.
    let (_, h_l) = rc.faces(c0.h, c1.h, c2.h);
    let (_, eta_l) = rc.faces(eta(c0), eta(c1), eta(c2));
    let (_, u_l) = rc.faces(u0, u1, u2);
    let (_, v_l) = rc.faces(v(c0), v(c1), v(c2));
    let (h_r, _) = rc.faces(c1.h, c2.h, c3.h);
    let (eta_r, _) = rc.faces(eta(c1), eta(c2), eta(c3));
    let (u_r, _) = rc.faces(u1, u2, u3);
    let (v_r, _) = rc.faces(v(c1), v(c2), v(c3));
    let z_star = (eta_l - h_l).max(eta_r - h_r);
    let hl_s = (eta_l - z_star).max(T::ZERO);
    let hr_s = (eta_r - z_star).max(T::ZERO);
    let earth = phys.earth();
    let left = Side {
        h: hl_s,
        u: u_l,
        v: v_l,
        k: earth.k(u2 - u0, u1 * u1 + v(c1) * v(c1)),
    };
    let right = Side {
        h: hr_s,
        u: u_r,
        v: v_r,
        k: earth.k(u3 - u1, u2 * u2 + v(c2) * v(c2)),
    };
    let g = phys.g();
    let (f, speed) = scheme.riemann().flux(&left, &right, g);
    let half_g = g / T::from_u32(2);
    let [f0, f1, f2] = f;
    // Static faces (module documentation): only with a friction law that can hold a mass.
    let f0 = if is_static && !phys.friction().none() {
        T::ZERO
    } else {
        f0
    };
    FaceFlux {
        left: [f0, f1 + half_g * (h_l * h_l - hl_s * hl_s), f2],
        right: [f0, f1 + half_g * (h_r * h_r - hr_s * hr_s), f2],
        speed,
    }
}

/// The flux through x-face `f` of row `j` (between cells f − 1 and f, 0 ≤ f ≤ nx) at time `t`.
#[inline]
pub fn x_face<T, S, R, Rc, E, F>(
    src: &S,
    bcs: &Boundaries<T>,
    scheme: &Scheme<T, R, Rc>,
    phys: &Physics<T, E, F>,
    f: usize,
    j: usize,
    t: T,
) -> FaceFlux<T>
where
    T: Real,
    S: CellSource<T> + ?Sized,
    R: Riemann<T>,
    Rc: Reconstruction<T>,
    E: EarthPressureLaw<T>,
    F: FrictionLaw<T>,
{
    let k = f as isize;
    let c = |m: isize| line_cell(src, bcs, Axis::X, j, m, t);
    let nx = src.nx();
    let is_static = f > 0 && f < nx && src.at_rest(f - 1, j) && src.at_rest(f, j);
    face_flux(
        &[c(k - 2), c(k - 1), c(k), c(k + 1)],
        is_static,
        scheme,
        phys,
    )
}

/// The flux through y-face `f` of column `i` (between cells f − 1 and f, 0 ≤ f ≤ ny) at time `t`.
#[inline]
pub fn y_face<T, S, R, Rc, E, F>(
    src: &S,
    bcs: &Boundaries<T>,
    scheme: &Scheme<T, R, Rc>,
    phys: &Physics<T, E, F>,
    i: usize,
    f: usize,
    t: T,
) -> FaceFlux<T>
where
    T: Real,
    S: CellSource<T> + ?Sized,
    R: Riemann<T>,
    Rc: Reconstruction<T>,
    E: EarthPressureLaw<T>,
    F: FrictionLaw<T>,
{
    let k = f as isize;
    let c = |m: isize| line_cell(src, bcs, Axis::Y, i, m, t);
    let ny = src.ny();
    let is_static = f > 0 && f < ny && src.at_rest(i, f - 1) && src.at_rest(i, f);
    face_flux(
        &[c(k - 2), c(k - 1), c(k), c(k + 1)],
        is_static,
        scheme,
        phys,
    )
}

/// The centred bed-slope source of a cell along one line, −g (h_w + h_e)/2 (z_e − z_w)/Δ, from its
/// own reconstructed face values (zero at first order), as the normal-momentum rate.
#[inline]
fn bed_source_along<T: Real, Rc: Reconstruction<T>>(
    a: &LineCell<T>,
    b: &LineCell<T>,
    c: &LineCell<T>,
    rc: &Rc,
    g: T,
    delta: T,
) -> T {
    let (h_w, h_e) = rc.faces(a.h, b.h, c.h);
    let (eta_w, eta_e) = rc.faces(a.h + a.z, b.h + b.z, c.h + c.z);
    let (z_w, z_e) = (eta_w - h_w, eta_e - h_e);
    -g * (h_w + h_e) / T::from_u32(2) * (z_e - z_w) / delta
}

/// The rate of change dU/dt of cell (i, j) from the fluxes through its faces (west, east, south,
/// north) and its bed: −(F_e − F_w)/Δx − (G_n − G_s)/Δy + S.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn cell_rate<T, S, R, Rc, E, F>(
    src: &S,
    bcs: &Boundaries<T>,
    scheme: &Scheme<T, R, Rc>,
    phys: &Physics<T, E, F>,
    (i, j): (usize, usize),
    t: T,
    (dx, dy): (T, T),
    [west, east, south, north]: [&FaceFlux<T>; 4],
) -> [T; 3]
where
    T: Real,
    S: CellSource<T> + ?Sized,
    R: Riemann<T>,
    Rc: Reconstruction<T>,
    E: EarthPressureLaw<T>,
    F: FrictionLaw<T>,
{
    let g = phys.g();
    let rc = scheme.recon();
    let (ii, jj) = (i as isize, j as isize);
    let cx = |m: isize| line_cell(src, bcs, Axis::X, j, m, t);
    let cy = |m: isize| line_cell(src, bcs, Axis::Y, i, m, t);
    let mut rx = [T::ZERO; 3];
    let mut ry = [T::ZERO; 3];
    for k in 0..3 {
        if let (Some(r), Some(&e), Some(&w)) = (rx.get_mut(k), east.left.get(k), west.right.get(k))
        {
            *r = -(e - w) / dx;
        }
        if let (Some(r), Some(&n), Some(&s)) =
            (ry.get_mut(k), north.left.get(k), south.right.get(k))
        {
            *r = -(n - s) / dy;
        }
    }
    if rc.order() > 1 {
        rx[1] += bed_source_along(&cx(ii - 1), &cx(ii), &cx(ii + 1), rc, g, dx);
        ry[1] += bed_source_along(&cy(jj - 1), &cy(jj), &cy(jj + 1), rc, g, dy);
    }
    let (gx, gy) = (to_grid(rx, Axis::X), to_grid(ry, Axis::Y));
    [gx[0] + gy[0], gx[1] + gy[1], gx[2] + gy[2]]
}

/// One forward-Euler stage, U + Δt·rate: the depth is kept ≥ 0 (the returned flag says whether
/// it had to be, which under the CFL condition happens only by round-off) and a dry cell carries
/// no momentum.
#[inline]
pub fn advance<T: Real>(c: &Cell<T>, rate: &[T; 3], dt: T, h_dry: T) -> (Cell<T>, bool) {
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

/// The SSP-RK2 (Heun) average ½ (U⁰ + U²) (Shu & Osher 1988), with the dry rule applied.
#[inline]
pub fn average<T: Real>(u0: &Cell<T>, u2: &Cell<T>, h_dry: T) -> Cell<T> {
    let half = T::from_f64(0.5);
    let h = half * (u0.h + u2.h);
    if h > h_dry {
        Cell {
            h,
            hu: half * (u0.hu + u2.hu),
            hv: half * (u0.hv + u2.hv),
        }
    } else {
        Cell::at_rest(h)
    }
}

/// Bed friction over the whole step Δt, after the hyperbolic step (Lie splitting): with the
/// Coulomb threshold a mass the other forces cannot move stays exactly at rest.
#[inline]
pub fn rub<T: Real, E: EarthPressureLaw<T>, F: FrictionLaw<T>>(
    c: &Cell<T>,
    phys: &Physics<T, E, F>,
    dt: T,
) -> Cell<T> {
    if phys.friction().none() {
        return *c;
    }
    let normal = phys.g() * phys.bed_pressure_head(c);
    let (hu, hv) = phys.friction().apply(c.hu, c.hv, normal, dt);
    Cell { h: c.h, hu, hv }
}

/// The time step Δt = cfl / (s_x/Δx + s_y/Δy) for the largest face wave speeds s_x, s_y, capped
/// at `dt_max`.
#[inline]
pub fn time_step<T: Real>(cfl: T, (sx, sy): (T, T), (dx, dy): (T, T), dt_max: T) -> T {
    let rate = sx / dx + sy / dy;
    if rate > T::ZERO {
        (cfl / rate).min(dt_max)
    } else {
        dt_max
    }
}
