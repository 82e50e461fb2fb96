//! Maps: the maximum depth of a run over a hillshade of the bed, as a PNG.
//!
//! # The 2-D map
//!
//! * **Hillshade** of the bed, grey: the cosine of the angle between the surface normal
//!   n = (−∂z_b/∂x, −∂z_b/∂y, 1)/|·| and the direction towards the sun
//!   L = (sin A cos a, cos A cos a, sin a), clipped at 0, with the usual GIS sun: azimuth
//!   A = 315° (clockwise from north, i.e. from the north-west) and altitude a = 45°. This is the
//!   standard formula cos Z cos S + sin Z sin S cos(A − aspect) (Z = 90° − a the zenith angle,
//!   S the slope) written with vectors. Gradients are central differences (one-sided at the
//!   edges), no vertical exaggeration. For display the shade is stretched linearly from its
//!   2nd to its 98th percentile over the grid onto the greys [`GREY_DARK`] to [`GREY_LIGHT`]
//!   (a linear contrast stretch, as GIS viewers do by default), so that the relief of a face lit
//!   almost evenly still shows.
//! * **Depth** coloured with a viridis-like perceptual ramp ([`RAMP`]: dark violet, blue,
//!   teal, green, yellow; linear interpolation in sRGB between five stops at 0, ¼, ½, ¾, 1), on
//!   a square-root scale from 0 to a round number at or above the largest depth (f = (h/top)^½,
//!   so that the shallow flow, most of the area, is not all one colour next to a deep gully).
//!   Shallow flow is blended with the hillshade: opacity [`ALPHA_MIN`] at the threshold, rising
//!   linearly in f to 1 at f = [`ALPHA_FULL`]. Cells whose depth is at or below the threshold
//!   ([`DepthMap::threshold`]; a run's map passes the run's extent threshold) are not coloured.
//! * A colour bar with labelled depths (m) on the same scale, a title with the scene's name,
//!   axes in the scene's coordinates (m; for a DEM its CRS).
//!
//! Pixels are square in metres. The plot area is at most [`PLOT_MAX`] pixels on its longer side:
//! larger grids are downsampled (a pixel shows the largest depth of the cells it covers, so that
//! narrow flows do not vanish, and the hillshade of the cell under its centre), smaller ones are
//! drawn with several pixels per cell.
//!
//! # 1-D scenes
//!
//! A grid fewer than [`MIN_CELLS_2D`] cells across (a 1-D case is one cell wide) would be a
//! strip a few pixels high; it gets a profile instead: the maximum depth and the depth at t_end
//! against the distance along the grid, through its middle row (or column).

use crate::failure::Failure;
use crate::io::plot::{self, Axis, LineChart, PALETTE, Series};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The stops of the depth colour ramp (sRGB), evenly spaced from 0 to 1: a viridis-like
/// perceptual ramp from dark violet through blue, teal and green to yellow.
pub const RAMP: [(u8, u8, u8); 5] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
];

/// Sun azimuth of the hillshade (degrees clockwise from north).
pub const AZIMUTH_DEG: f64 = 315.0;
/// Sun altitude of the hillshade (degrees above the horizon).
pub const ALTITUDE_DEG: f64 = 45.0;
/// Grey of the darkest shade (the 2nd percentile).
pub const GREY_DARK: f64 = 45.0;
/// Grey of the lightest shade (the 98th percentile).
pub const GREY_LIGHT: f64 = 245.0;
/// Opacity of the depth colour at the threshold.
pub const ALPHA_MIN: f64 = 0.4;
/// Position on the colour scale, f = (h/top)^½, from which the colour is opaque.
pub const ALPHA_FULL: f64 = 0.3;
/// Smallest distance between two labels of the colour bar (pixels).
pub const BAR_LABEL_GAP: f64 = 22.0;
/// Longer side of the plot area (pixels).
pub const PLOT_MAX: u32 = 760;
/// Grids narrower than this (cells) are drawn as a profile.
pub const MIN_CELLS_2D: usize = 4;

/// A grid's geometry and bed, row-major from the south.
#[derive(Debug, Clone, Copy)]
pub struct Plan<'a> {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Lower-left corner x (m).
    pub xll: f64,
    /// Lower-left corner y (m).
    pub yll: f64,
    /// Cell size along x (m).
    pub dx: f64,
    /// Cell size along y (m).
    pub dy: f64,
    /// Bed elevation z_b (m).
    pub zb: &'a [f64],
    /// Wall cells.
    pub solid: &'a [bool],
}

impl Plan<'_> {
    /// The centre of cell k and its bed: x, y, z_b (m).
    pub fn centre(&self, k: usize) -> [f64; 3] {
        let (i, j) = (k % self.nx, k / self.nx);
        [
            self.xll + (i as f64 + 0.5) * self.dx,
            self.yll + (j as f64 + 0.5) * self.dy,
            self.zb.get(k).copied().unwrap_or(f64::NAN),
        ]
    }

    /// Whether cell k lies on the grid's edge or next to a wall cell (where a maximum or a
    /// run-out may be the wall's or the domain's doing). On a one-cell-wide grid (1-D) the long
    /// sides are not edges.
    pub fn beside_wall_or_edge(&self, k: usize) -> bool {
        let (i, j) = (k % self.nx, k / self.nx);
        let wall = |i: usize, j: usize| self.solid.get(j * self.nx + i).is_some_and(|&s| s);
        let edge_x = self.nx > 1 && (i == 0 || i + 1 == self.nx);
        let edge_y = self.ny > 1 && (j == 0 || j + 1 == self.ny);
        edge_x
            || edge_y
            || (i > 0 && wall(i - 1, j))
            || (i + 1 < self.nx && wall(i + 1, j))
            || (j > 0 && wall(i, j - 1))
            || (j + 1 < self.ny && wall(i, j + 1))
    }
}

/// What a depth map shows.
#[derive(Debug, Clone, Copy)]
pub struct DepthMap<'a> {
    /// Title (the scene's name and what is shown).
    pub title: &'a str,
    /// One line under the title.
    pub subtitle: &'a str,
    /// The grid, its bed and its wall cells (drawn blank).
    pub plan: Plan<'a>,
    /// The depth mapped (the maximum over the run), row-major from the south (m).
    pub depth: &'a [f64],
    /// The depth at the end of the run, drawn too in a 1-D profile (m); empty: not drawn.
    pub final_depth: &'a [f64],
    /// Depths at or below this are not coloured (m).
    pub threshold: f64,
    /// What `depth` is, with its unit, for the colour bar and a profile's axis: "depth (m)",
    /// or another field mapped the same way ("speed (m/s)").
    pub label: &'a str,
    /// The name of the mapped field in a profile's legend ("maximum depth").
    pub name: &'a str,
}

/// A number in short form for labels: up to 3 significant digits, no trailing zeros.
pub fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^k at or above `v` (v > 0): the top of
/// a colour scale.
pub fn scale_top(v: f64) -> f64 {
    round_up(v, &[1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0])
}

fn round_up(v: f64, mantissas: &[f64]) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    // m × 10^e, divided for e < 0 so that 0.6 is the double nearest 0.6.
    let e = v.log10().floor() as i32;
    let times = |m: f64| {
        if e >= 0 {
            m * 10f64.powi(e)
        } else {
            m / 10f64.powi(-e)
        }
    };
    for &m in mantissas {
        if times(m) >= v * (1.0 - 1e-12) {
            return times(m);
        }
    }
    times(10.0)
}

/// Position f ∈ [0, 1] of the depth `h` on a colour scale with top `top`: (h/top)^½.
pub fn scale_position(h: f64, top: f64) -> f64 {
    if top > 0.0 && h > 0.0 {
        (h / top).min(1.0).sqrt()
    } else {
        0.0
    }
}

/// Greys for the shades `s`: linear from the 2nd percentile ([`GREY_DARK`]) to the 98th
/// ([`GREY_LIGHT`]), clamped.
pub fn stretch(s: &[f64]) -> Vec<f64> {
    let mut sorted: Vec<f64> = s.iter().copied().filter(|v| v.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    let at = |q: f64| -> f64 {
        let k = ((sorted.len().saturating_sub(1)) as f64 * q).round() as usize;
        sorted.get(k).copied().unwrap_or(0.0)
    };
    let (lo, hi) = (at(0.02), at(0.98));
    let span = if hi > lo { hi - lo } else { 1.0 };
    s.iter()
        .map(|v| {
            let f = ((v - lo) / span).clamp(0.0, 1.0);
            GREY_DARK + (GREY_LIGHT - GREY_DARK) * f
        })
        .collect()
}

/// Labelled depths of a colour bar `span` pixels tall with top `top`: 0, the top, and 1, 2, 5 ×
/// 10^k in between where they are at least [`BAR_LABEL_GAP`] pixels from their neighbours.
pub fn bar_ticks(top: f64, span: f64) -> Vec<f64> {
    let pixel = |v: f64| scale_position(v, top) * span;
    let mut candidates = Vec::new();
    let e0 = (top.log10() - 4.0).floor() as i32;
    for e in e0..e0 + 6 {
        for m in [1.0, 2.0, 5.0] {
            let v = if e >= 0 {
                m * 10f64.powi(e)
            } else {
                m / 10f64.powi(-e)
            };
            if v < top * (1.0 - 1e-9) {
                candidates.push(v);
            }
        }
    }
    let mut ticks = vec![0.0];
    for v in candidates {
        let last = ticks.last().copied().unwrap_or(0.0);
        if pixel(v) - pixel(last) >= BAR_LABEL_GAP && pixel(top) - pixel(v) >= BAR_LABEL_GAP {
            ticks.push(v);
        }
    }
    ticks.push(top);
    ticks
}

/// The colour of the ramp at f ∈ [0, 1] (clamped).
pub fn ramp(f: f64) -> (u8, u8, u8) {
    let f = if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = f * (RAMP.len() - 1) as f64;
    let k = (x.floor() as usize).min(RAMP.len() - 2);
    let w = x - k as f64;
    let (a, b) = (RAMP[k], RAMP[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + (q as f64 - p as f64) * w).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The bed's gradient (∂z_b/∂x, ∂z_b/∂y) (dimensionless, m/m) of every cell, row-major from the
/// south, on cells of `dx` × `dy` (m): central differences (z_{i+1} − z_{i−1}) / (2 dx), one-sided
/// (z_{i+1} − z_i) / dx or (z_i − z_{i−1}) / dx where a neighbour lies off the grid or is solid
/// (`solid`, row-major; empty for none), and 0 along an axis where both are. Exact on a plane.
pub fn bed_gradient(
    nx: usize,
    ny: usize,
    dx: f64,
    dy: f64,
    zb: &[f64],
    solid: &[bool],
) -> Vec<(f64, f64)> {
    let z = |i: usize, j: usize| zb.get(j * nx + i).copied().unwrap_or(0.0);
    let open = |i: usize, j: usize| !solid.get(j * nx + i).copied().unwrap_or(false);
    // The neighbours (lower, upper) along one axis of index `a` in 0..n, fluid or the cell itself.
    let span = |a: usize, n: usize, fluid: &dyn Fn(usize) -> bool| {
        let lo = if a > 0 && fluid(a - 1) { a - 1 } else { a };
        let hi = if a + 1 < n && fluid(a + 1) { a + 1 } else { a };
        (lo, hi)
    };
    let diff = |a: f64, b: f64, steps: usize, h: f64| {
        if steps == 0 {
            0.0
        } else {
            (b - a) / (steps as f64 * h)
        }
    };
    let mut out = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (iw, ie) = span(i, nx, &|a| open(a, j));
            let (js, jn) = span(j, ny, &|b| open(i, b));
            out.push((
                diff(z(iw, j), z(ie, j), ie - iw, dx),
                diff(z(i, js), z(i, jn), jn - js, dy),
            ));
        }
    }
    out
}

/// Hillshade s ∈ [0, 1] of every cell (row-major from the south), sun at [`AZIMUTH_DEG`],
/// [`ALTITUDE_DEG`], the gradient from [`bed_gradient`].
pub fn hillshade(nx: usize, ny: usize, dx: f64, dy: f64, zb: &[f64]) -> Vec<f64> {
    let (az, alt) = (AZIMUTH_DEG.to_radians(), ALTITUDE_DEG.to_radians());
    let sun = (az.sin() * alt.cos(), az.cos() * alt.cos(), alt.sin());
    bed_gradient(nx, ny, dx, dy, zb, &[])
        .into_iter()
        .map(|(zx, zy)| {
            let s = (-zx * sun.0 - zy * sun.1 + sun.2) / (1.0 + zx * zx + zy * zy).sqrt();
            s.max(0.0)
        })
        .collect()
}

/// Renders the map (or, for a 1-D grid, the profile) as PNG bytes ([`plot::png_bytes`]); the
/// caller writes them with the other outputs.
pub fn render(map: &DepthMap) -> Result<Vec<u8>, Failure> {
    let n = map.plan.nx * map.plan.ny;
    let final_ok = map.final_depth.is_empty() || map.final_depth.len() == n;
    if map.plan.zb.len() != n || map.depth.len() != n || !final_ok || n == 0 {
        return Err(Failure::io(format!(
            "cannot draw {}: the fields do not match the grid of {} x {} cells",
            map.title, map.plan.nx, map.plan.ny
        )));
    }
    if map.plan.nx.min(map.plan.ny) < MIN_CELLS_2D {
        profile(map).render_png()
    } else {
        draw_map(map)
    }
}

/// The 1-D profile: maximum and final depth along the longer axis, through the middle.
fn profile(map: &DepthMap) -> LineChart {
    let along_x = map.plan.nx >= map.plan.ny;
    let line = |field: &[f64]| -> Vec<(f64, f64)> {
        if along_x {
            let j = map.plan.ny / 2;
            (0..map.plan.nx)
                .map(|i| {
                    let x = map.plan.xll + (i as f64 + 0.5) * map.plan.dx;
                    (x, field[j * map.plan.nx + i])
                })
                .collect()
        } else {
            let i = map.plan.nx / 2;
            (0..map.plan.ny)
                .map(|j| {
                    let y = map.plan.yll + (j as f64 + 0.5) * map.plan.dy;
                    (y, field[j * map.plan.nx + i])
                })
                .collect()
        }
    };
    let axis = if along_x { "x (m)" } else { "y (m)" };
    let top = map.depth.iter().copied().fold(0.0, f64::max);
    let mut chart =
        LineChart::new(map.title, Axis::new(axis), Axis::new(map.label)).subtitle(format!(
            "{} (a 1-D scene: a profile through the middle of the grid instead of a map)",
            map.subtitle
        ));
    chart.y = chart.y.range(0.0, scale_top(top.max(map.threshold)) * 1.05);
    chart.push(Series::line(map.name, line(map.depth), PALETTE[1]).with_width(3));
    if !map.final_depth.is_empty() {
        chart.push(
            Series::dashed("depth at t_end", line(map.final_depth), PALETTE[2]).with_width(2),
        );
    }
    chart
}

fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(plot::FAMILY), size, FontStyle::Normal)
}

/// Pixel layout of the map.
const TITLE_H: u32 = 70;
const LEFT: u32 = 96;
const BOTTOM: u32 = 62;
const RIGHT: u32 = 150;
const TOP_PAD: u32 = 26;
const BAR_W: i32 = 24;
const MARGIN_LEFT: u32 = 14;

fn draw_map(map: &DepthMap) -> Result<Vec<u8>, Failure> {
    plot::register_font()?;
    let fail = |e: String| Failure::io(format!("cannot draw {}: {e}", map.title));
    let (w_m, h_m) = (
        map.plan.nx as f64 * map.plan.dx,
        map.plan.ny as f64 * map.plan.dy,
    );
    // Pixels per metre: the longer side PLOT_MAX pixels, the shorter at least 1 pixel.
    let scale = PLOT_MAX as f64 / w_m.max(h_m);
    let pw = ((w_m * scale).round() as u32).max(1);
    let ph = ((h_m * scale).round() as u32).max(1);
    let size = (
        MARGIN_LEFT + LEFT + pw + RIGHT,
        TITLE_H + TOP_PAD + ph + BOTTOM,
    );
    plot::png_bytes(size, |root| draw_on(map, root)).map_err(fail)
}

fn draw_on<DB: DrawingBackend>(map: &DepthMap, root: &DrawingArea<DB, Shift>) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (w, _) = root.dim_in_pixel();
    let centre = Pos::new(HPos::Center, VPos::Top);
    root.draw_text(
        map.title,
        &font(24.0).into_text_style(root).pos(centre),
        (w as i32 / 2, 10),
    )
    .map_err(e)?;
    root.draw_text(
        map.subtitle,
        &font(15.0)
            .into_text_style(root)
            .color(&RGBColor(60, 60, 60))
            .pos(centre),
        (w as i32 / 2, 42),
    )
    .map_err(e)?;
    let (x0, x1) = (
        map.plan.xll,
        map.plan.xll + map.plan.nx as f64 * map.plan.dx,
    );
    let (y0, y1) = (
        map.plan.yll,
        map.plan.yll + map.plan.ny as f64 * map.plan.dy,
    );
    let body = root.margin(TITLE_H + TOP_PAD, 0, 0, 0);
    let mut chart = ChartBuilder::on(&body)
        .margin_right(RIGHT)
        .margin_left(MARGIN_LEFT)
        .x_label_area_size(BOTTOM)
        .y_label_area_size(LEFT)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    // The plot area as plotters laid it out (the size chosen in draw_map, give or take a pixel
    // of rounding, which the mapping below absorbs).
    let (pw, ph) = (
        (xs.end - xs.start).max(1) as u32,
        (ys.end - ys.start).max(1) as u32,
    );
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels((pw / 110).max(2) as usize)
        .y_labels((ph / 60).max(2) as usize)
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(font(14.0))
        .axis_desc_style(font(16.0))
        .x_label_formatter(&|v| coord_label(*v, x1 - x0))
        .y_label_formatter(&|v| coord_label(*v, y1 - y0))
        .draw()
        .map_err(e)?;
    // Walls stand far above the terrain: shade the terrain with each wall cell at the mean of
    // its valid neighbours' beds, so the cliff does not dominate the shading, then blank them.
    let wall = |k: usize| map.plan.solid.get(k).copied().unwrap_or(false);
    let zb_shaded: Vec<f64> = (0..map.plan.zb.len())
        .map(|k| {
            if !wall(k) {
                return map.plan.zb[k];
            }
            let (i, j) = (k % map.plan.nx, k / map.plan.nx);
            let mut sum = (0.0, 0);
            for (di, dj) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                let (a, b) = (i as i64 + di, j as i64 + dj);
                if a >= 0 && b >= 0 && (a as usize) < map.plan.nx && (b as usize) < map.plan.ny {
                    let n = b as usize * map.plan.nx + a as usize;
                    if !wall(n) {
                        sum = (sum.0 + map.plan.zb[n], sum.1 + 1);
                    }
                }
            }
            if sum.1 > 0 {
                sum.0 / sum.1 as f64
            } else {
                f64::NAN
            }
        })
        .collect();
    let floor = zb_shaded
        .iter()
        .copied()
        .filter(|z| z.is_finite())
        .fold(f64::INFINITY, f64::min);
    let zb_shaded: Vec<f64> = zb_shaded
        .into_iter()
        .map(|z| if z.is_finite() { z } else { floor })
        .collect();
    let grey = stretch(&hillshade(
        map.plan.nx,
        map.plan.ny,
        map.plan.dx,
        map.plan.dy,
        &zb_shaded,
    ));
    let top = scale_top(
        map.depth
            .iter()
            .copied()
            .fold(0.0, f64::max)
            .max(map.threshold),
    );
    // Metres per pixel along each axis (equal by construction, up to plotters' rounding).
    let mx = (x1 - x0) / pw as f64;
    let my = (y1 - y0) / ph as f64;
    let cell_range = |lo: f64, hi: f64, origin: f64, d: f64, n: usize| -> (usize, usize) {
        let a = ((lo - origin) / d).floor().max(0.0) as usize;
        let b = (((hi - origin) / d).ceil().max(0.0) as usize).clamp(a + 1, n.max(a + 1));
        (a.min(n - 1), b.min(n))
    };
    for py in ys.start..ys.end {
        let yt = y1 - (py - ys.start) as f64 * my;
        let (ja, jb) = cell_range(yt - my, yt, y0, map.plan.dy, map.plan.ny);
        let jc =
            (((yt - 0.5 * my - y0) / map.plan.dy).floor().max(0.0) as usize).min(map.plan.ny - 1);
        for px in xs.start..xs.end {
            let xl = x0 + (px - xs.start) as f64 * mx;
            let (ia, ib) = cell_range(xl, xl + mx, x0, map.plan.dx, map.plan.nx);
            let ic = (((xl + 0.5 * mx - x0) / map.plan.dx).floor().max(0.0) as usize)
                .min(map.plan.nx - 1);
            let mut h = 0.0_f64;
            for j in ja..jb {
                for i in ia..ib {
                    h = h.max(map.depth[j * map.plan.nx + i]);
                }
            }
            let g = grey[jc * map.plan.nx + ic];
            let (r, gr, b) = if wall(jc * map.plan.nx + ic) {
                (255, 255, 255)
            } else if h > map.threshold {
                let f = scale_position(h, top);
                let (cr, cg, cb) = ramp(f);
                let a = (ALPHA_MIN + (1.0 - ALPHA_MIN) * f / ALPHA_FULL).min(1.0);
                let mix = |c: u8| (a * c as f64 + (1.0 - a) * g).round() as u8;
                (mix(cr), mix(cg), mix(cb))
            } else {
                let v = g.round() as u8;
                (v, v, v)
            };
            root.draw_pixel((px, py), &RGBColor(r, gr, b)).map_err(e)?;
        }
    }
    // The colour bar, right of the plot, as tall as it.
    let bx = xs.end + 28;
    let (by0, by1) = (ys.start, ys.end);
    let span = (by1 - by0).max(1) as f64;
    for py in by0..by1 {
        let f = 1.0 - (py - by0) as f64 / span;
        let (r, g, b) = ramp(f);
        root.draw(&Rectangle::new(
            [(bx, py), (bx + BAR_W, py + 1)],
            RGBColor(r, g, b).filled(),
        ))
        .map_err(e)?;
    }
    root.draw(&Rectangle::new(
        [(bx, by0), (bx + BAR_W, by1)],
        BLACK.stroke_width(1),
    ))
    .map_err(e)?;
    let label_style = font(14.0)
        .into_text_style(root)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for v in bar_ticks(top, span) {
        let py = by1 - (scale_position(v, top) * span).round() as i32;
        root.draw(&PathElement::new(
            vec![(bx + BAR_W, py), (bx + BAR_W + 5, py)],
            BLACK.stroke_width(1),
        ))
        .map_err(e)?;
        root.draw_text(&short(v), &label_style, (bx + BAR_W + 8, py))
            .map_err(e)?;
    }
    root.draw_text(
        map.label,
        &font(15.0)
            .into_text_style(root)
            .pos(Pos::new(HPos::Left, VPos::Bottom)),
        (bx - 6, by0 - 6),
    )
    .map_err(e)?;
    Ok(())
}

/// A coordinate tick label: whole metres on a large extent, decimals on a small one.
fn coord_label(v: f64, extent: f64) -> String {
    if extent >= 50.0 {
        format!("{v:.0}")
    } else {
        short(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hillshade_is_the_cosine_to_the_sun() {
        // A flat bed: the sun's altitude, cos(90° − 45°) = sin 45°.
        let flat = hillshade(3, 3, 1.0, 1.0, &[2.0; 9]);
        for s in &flat {
            assert!((s - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
        }
        // A plane whose normal points at the sun (azimuth 315°, altitude 45°): it rises away
        // from the sun, towards the south-east, at 45°: z = (x − y)/√2 gives |∇z| = 1.
        let (nx, ny) = (4, 4);
        let zb: Vec<f64> = (0..nx * ny)
            .map(|k| ((k % nx) as f64 - (k / nx) as f64) / 2f64.sqrt())
            .collect();
        for s in hillshade(nx, ny, 1.0, 1.0, &zb) {
            assert!((s - 1.0).abs() < 1e-12, "{s}");
        }
        // The opposite slope faces away: in full shadow.
        let away: Vec<f64> = zb.iter().map(|z| -z).collect();
        assert!(hillshade(nx, ny, 1.0, 1.0, &away).iter().all(|s| *s == 0.0));
    }

    #[test]
    fn scales_and_ramp_end_where_they_should() {
        assert_eq!(ramp(0.0), RAMP[0]);
        assert_eq!(ramp(1.0), RAMP[4]);
        assert_eq!(ramp(0.5), RAMP[2]);
        assert_eq!(scale_top(8.64), 10.0);
        assert_eq!(scale_top(0.6), 0.6);
        assert_eq!(scale_top(5.2), 6.0);
        assert_eq!(scale_position(2.5, 10.0), 0.5);
        let ticks = bar_ticks(10.0, 760.0);
        assert_eq!((ticks[0], ticks[ticks.len() - 1]), (0.0, 10.0));
        assert!(ticks.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(short(0.0060385), "0.00604");
        assert_eq!(short(377500.0), "377500");
    }
}
