//! Figure helpers (plotters with the embedded DejaVu Sans font).
//!
//! A figure is described as data, a [`LineChart`]: a title, optional subtitle lines, two
//! [`Axis`] (linear or logarithmic), any number of [`Series`] (solid, dashed or dotted lines,
//! markers, or both) with a legend, and text [`Annotation`]s at data points. It renders to SVG
//! or PNG; the text is drawn with the DejaVu Sans font compiled into the binary
//! ([`register_font`]), so no system font is needed.
//!
//! Rendering happens before anything is written: [`LineChart::stage`] returns a [`Staged`]
//! file that [`commit_all`] puts in place, each file whole or not at all (rendered in memory, a
//! PNG by [`png_bytes`], and written with [`write_atomic`]). A staged file that is never
//! committed leaves nothing behind.

use crate::failure::Failure;
use crate::io::output::write_atomic;
use plotters::coord::Shift;
use plotters::coord::combinators::{LogCoord, WithKeyPoints};
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::element::{ComposedElement, DashedPathElement};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub use plotters::chart::SeriesLabelPosition as LegendPosition;
pub use plotters::style::RGBColor;

/// DejaVu Sans (host/assets/DejaVuSans.ttf, licence in host/assets/DejaVuSans.LICENSE).
const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The font family every text of a figure uses (registered by [`register_font`]).
pub const FAMILY: &str = "sans-serif";

/// Default figure size in pixels (width, height).
pub const SIZE: (u32, u32) = (900, 600);

/// A colour-blind-safe palette (Okabe & Ito), black first.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 0, 0),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
];

/// Registers the embedded font as `sans-serif` with plotters (once per process).
pub fn register_font() -> Result<(), Failure> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(Failure::io("cannot load the embedded font DejaVuSans.ttf"))
    }
}

/// Image file format of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ImageFormat {
    /// Portable Network Graphics (raster, RGB).
    Png,
    /// Scalable Vector Graphics (text as text).
    Svg,
}

impl ImageFormat {
    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Png => "png",
            ImageFormat::Svg => "svg",
        }
    }
}

/// How a series joins its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Line {
    /// A continuous line.
    Solid,
    /// Dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// No line (markers only).
    None,
}

/// The symbol drawn at each point of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// No marker.
    None,
    /// An open circle.
    Circle,
    /// A filled circle.
    Dot,
    /// An open triangle.
    Triangle,
    /// An open square.
    Square,
    /// A diagonal cross.
    Cross,
}

/// One curve or set of points of a chart, in data coordinates.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text; empty: not in the legend.
    pub label: String,
    /// The points (x, y); non-finite values are skipped.
    pub points: Vec<(f64, f64)>,
    /// Colour of the line and the markers.
    pub color: RGBColor,
    /// Line pattern.
    pub line: Line,
    /// Marker.
    pub marker: Marker,
    /// Line width in pixels.
    pub width: u32,
    /// Marker radius in pixels.
    pub marker_size: u32,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            label: label.into(),
            points,
            color,
            line: Line::Solid,
            marker: Marker::None,
            width: 2,
            marker_size: 4,
        }
    }

    /// A dashed line.
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series::line(label, points, color).with_line(Line::Dashed)
    }

    /// Markers only.
    pub fn markers(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        marker: Marker,
    ) -> Self {
        Series::line(label, points, color)
            .with_line(Line::None)
            .with_marker(marker)
    }

    /// A reference line y = y0 (x/x0)^order through (x0, y0), from x0 to x1, for convergence
    /// plots on logarithmic axes (dashed).
    pub fn reference_slope(
        label: impl Into<String>,
        (x0, y0): (f64, f64),
        x1: f64,
        order: f64,
        color: RGBColor,
    ) -> Self {
        let points = vec![(x0, y0), (x1, y0 * (x1 / x0).powf(order))];
        Series::dashed(label, points, color)
    }

    /// The same series with another line pattern.
    pub fn with_line(mut self, line: Line) -> Self {
        self.line = line;
        self
    }

    /// The same series with another marker.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.marker = marker;
        self
    }

    /// The same series with another line width (pixels).
    pub fn with_width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }

    fn finite_points(&self) -> Vec<(f64, f64)> {
        self.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect()
    }
}

/// A text at a data point, with a marker there.
#[derive(Debug, Clone)]
pub struct Annotation {
    /// The point (data coordinates).
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Offset of the text's top-left corner from the point (pixels, y downwards).
    pub offset: (i32, i32),
    /// Colour of the marker and the text.
    pub color: RGBColor,
    /// Marker at the point.
    pub marker: Marker,
}

/// An axis: its label (with units) and its range.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Label, with units.
    pub label: String,
    /// Range; `None`: the data's range with a small margin.
    pub range: Option<(f64, f64)>,
    /// Logarithmic scale (base 10).
    pub log: bool,
}

impl Axis {
    /// A linear axis with an automatic range.
    pub fn new(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            range: None,
            log: false,
        }
    }

    /// The same axis over [lo, hi].
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }

    /// The same axis on a logarithmic scale.
    pub fn log(mut self) -> Self {
        self.log = true;
        self
    }
}

/// A chart of lines and points on one pair of axes.
#[derive(Debug, Clone)]
pub struct LineChart {
    /// Title.
    pub title: String,
    /// Lines of smaller text under the title.
    pub subtitle: Vec<String>,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// The series, drawn in order.
    pub series: Vec<Series>,
    /// Texts at points.
    pub annotations: Vec<Annotation>,
    /// Where the legend goes (inside the plotting area).
    pub legend: LegendPosition,
    /// Size in pixels.
    pub size: (u32, u32),
}

impl LineChart {
    /// An empty chart of [`SIZE`] with the legend at the upper right.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        LineChart {
            title: title.into(),
            subtitle: Vec::new(),
            x,
            y,
            series: Vec::new(),
            annotations: Vec::new(),
            legend: LegendPosition::UpperRight,
            size: SIZE,
        }
    }

    /// Adds a subtitle line.
    pub fn subtitle(mut self, line: impl Into<String>) -> Self {
        self.subtitle.push(line.into());
        self
    }

    /// Moves the legend.
    pub fn legend(mut self, position: LegendPosition) -> Self {
        self.legend = position;
        self
    }

    /// Adds a series.
    pub fn push(&mut self, series: Series) {
        self.series.push(series);
    }

    /// Adds an annotation.
    pub fn annotate(&mut self, annotation: Annotation) {
        self.annotations.push(annotation);
    }

    /// Renders the chart as an SVG document.
    pub fn render_svg(&self) -> Result<String, Failure> {
        register_font()?;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, self.size).into_drawing_area();
            draw(self, &root, false)
                .map_err(|e| Failure::io(format!("cannot draw {}: {e}", self.title)))?;
            root.present()
                .map_err(|e| Failure::io(format!("cannot draw {}: {e}", self.title)))?;
        }
        Ok(svg)
    }

    /// Renders the chart as PNG bytes ([`png_bytes`]).
    pub fn render_png(&self) -> Result<Vec<u8>, Failure> {
        register_font()?;
        png_bytes(self.size, |root| draw(self, root, true))
            .map_err(|e| Failure::io(format!("cannot draw {}: {e}", self.title)))
    }

    /// Renders the chart for `path` in `format` without putting it in place yet.
    pub fn stage(&self, path: &Path, format: ImageFormat) -> Result<Staged, Failure> {
        let bytes = match format {
            ImageFormat::Svg => self.render_svg()?.into_bytes(),
            ImageFormat::Png => self.render_png()?,
        };
        Ok(Staged::bytes(path, bytes))
    }
}

/// A picture of `size` pixels painted by `paint`, as PNG bytes: plotters draws into an RGB
/// buffer and the `image` crate, plotters' own encoder, compresses it in memory (no temporary
/// file written and read back), fast deflate with the Paeth filter on every row. Against the
/// adaptive choice of filter per row that plotters' file backend makes, a 1-D run's outputs
/// (three profiles) take 72 instead of 97 million instructions and the files are 6 % larger;
/// avaKot's maps 1.4 % larger. Up or Sub alone encode as fast but make the profiles 2.9-3
/// times as large.
pub fn png_bytes(
    (w, h): (u32, u32),
    paint: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<Vec<u8>, String> {
    use image::ImageEncoder;
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        paint(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let mut png = Vec::new();
    PngEncoder::new_with_quality(&mut png, CompressionType::Fast, FilterType::Paeth)
        .write_image(&rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| e.to_string())?;
    Ok(png)
}

/// A rendered output file not yet in place: its bytes, in memory.
#[derive(Debug)]
pub struct Staged {
    path: PathBuf,
    bytes: Vec<u8>,
}

impl Staged {
    /// Bytes to be written to `path`.
    pub fn bytes(path: &Path, bytes: Vec<u8>) -> Self {
        Staged {
            path: path.to_path_buf(),
            bytes,
        }
    }

    /// The destination.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Puts the file in place (atomically).
    pub fn commit(self) -> Result<(), Failure> {
        write_atomic(&self.path, &self.bytes)
    }
}

/// Commits every staged file, in order.
pub fn commit_all(files: Vec<Staged>) -> Result<(), Failure> {
    for f in files {
        f.commit()?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Drawing.

const TITLE_SIZE: f64 = 26.0;
const SUBTITLE_SIZE: f64 = 17.0;
const AXIS_LABEL_SIZE: f64 = 20.0;
const TICK_SIZE: f64 = 16.0;
const LEGEND_SIZE: f64 = 16.0;
const ANNOTATION_SIZE: f64 = 15.0;

/// The data range of one coordinate over all series, with a 4 % margin (multiplicative on a
/// logarithmic axis, where only positive values count).
fn auto_range(chart: &LineChart, pick: impl Fn((f64, f64)) -> f64, log: bool) -> (f64, f64) {
    let values = chart
        .series
        .iter()
        .flat_map(|s| s.finite_points())
        .chain(chart.annotations.iter().map(|a| a.at))
        .map(pick)
        .filter(|v| v.is_finite() && (!log || *v > 0.0));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = ((b - a) * 0.04).max(0.05);
        (10f64.powf(a - pad), 10f64.powf(b + pad))
    } else {
        let pad = if hi > lo {
            (hi - lo) * 0.04
        } else {
            lo.abs().max(1.0) * 0.05
        };
        (lo - pad, hi + pad)
    }
}

fn range_of(chart: &LineChart, axis: &Axis, pick: impl Fn((f64, f64)) -> f64) -> (f64, f64) {
    axis.range
        .unwrap_or_else(|| auto_range(chart, pick, axis.log))
}

/// Tick label: shortest of fixed notation with up to 4 decimals, or scientific on log axes
/// outside [1e-3, 1e4].
fn tick_label(v: f64, log: bool) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if log && !(1e-3..1e4).contains(&v.abs()) {
        // Three significant digits, trailing zeros dropped: 1e-5, 2.5e-7.
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}").replace('-', "\u{2212}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    // Negative zero and tiny values show as "-0".
    if s == "-0" {
        "0".to_string()
    } else {
        s.replace('-', "\u{2212}")
    }
}

/// Splits `text` into lines no wider than `width` pixels (at least one word a line).
fn wrap(text: &str, width: u32, fits: impl Fn(&str) -> u32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for word in text.split_whitespace() {
        let candidate = if current.is_empty() {
            word.to_string()
        } else {
            format!("{current} {word}")
        };
        if current.is_empty() || fits(&candidate) <= width {
            current = candidate;
        } else {
            lines.push(std::mem::replace(&mut current, word.to_string()));
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    lines
}

/// Drops points of a polyline closer than `min_px` pixels to the last one kept (the first and
/// the last are always kept), so that thick lines do not break into pixel steps.
fn thin(
    points: &[(f64, f64)],
    to_pixels: impl Fn(&(f64, f64)) -> (i32, i32),
    min_px: f64,
) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    let mut last: Option<(i32, i32)> = None;
    for (i, p) in points.iter().enumerate() {
        let px = to_pixels(p);
        let keep = match last {
            None => true,
            Some(q) => {
                i + 1 == points.len()
                    || (((px.0 - q.0) as f64).hypot((px.1 - q.1) as f64)) >= min_px
            }
        };
        if keep {
            out.push(*p);
            last = Some(px);
        }
    }
    out
}

fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FAMILY), size, FontStyle::Normal)
}

/// Draws the chart; `raster`: the backend is a bitmap (thick lines are drawn as several
/// anti-aliased one-pixel lines, which plotters' filled polygons are not).
fn draw<DB: DrawingBackend>(
    chart: &LineChart,
    root: &DrawingArea<DB, Shift>,
    raster: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (w, _) = root.dim_in_pixel();
    let sub_style = font(SUBTITLE_SIZE).into_text_style(root);
    let subtitle: Vec<String> = chart
        .subtitle
        .iter()
        .flat_map(|line| {
            wrap(line, w.saturating_sub(40), |t| {
                root.estimate_text_size(t, &sub_style).map_or(0, |d| d.0)
            })
        })
        .collect();
    let line_height = SUBTITLE_SIZE as u32 + 6;
    let header = 18 + TITLE_SIZE as u32 + subtitle.len() as u32 * line_height;
    let (head, body) = root.split_vertically(header);
    let centre = Pos::new(HPos::Center, VPos::Top);
    head.draw_text(
        &chart.title,
        &font(TITLE_SIZE).into_text_style(&head).pos(centre),
        (w as i32 / 2, 10),
    )
    .map_err(e)?;
    for (i, line) in subtitle.iter().enumerate() {
        let y = 14 + TITLE_SIZE as i32 + (i as u32 * line_height) as i32;
        head.draw_text(
            line,
            &sub_style.color(&RGBColor(60, 60, 60)).pos(centre),
            (w as i32 / 2, y),
        )
        .map_err(e)?;
    }
    let (x0, x1) = range_of(chart, &chart.x, |p| p.0);
    let (y0, y1) = range_of(chart, &chart.y, |p| p.1);
    let mut builder = ChartBuilder::on(&body);
    builder
        .margin_left(12)
        .margin_right(28)
        .margin_top(6)
        .margin_bottom(10)
        .x_label_area_size(58)
        .y_label_area_size(78);
    match (chart.x.log, chart.y.log) {
        (false, false) => plot(
            chart,
            raster,
            builder.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?,
        ),
        (true, false) => plot(
            chart,
            raster,
            builder
                .build_cartesian_2d(log_axis(x0, x1), y0..y1)
                .map_err(e)?,
        ),
        (false, true) => plot(
            chart,
            raster,
            builder
                .build_cartesian_2d(x0..x1, log_axis(y0, y1))
                .map_err(e)?,
        ),
        (true, true) => plot(
            chart,
            raster,
            builder
                .build_cartesian_2d(log_axis(x0, x1), log_axis(y0, y1))
                .map_err(e)?,
        ),
    }
}

/// A base-10 logarithmic axis over [lo, hi] with labels at whole decades (every n-th decade
/// when there are more than 8) and light lines at 2..9 × 10^k (or at the skipped decades).
fn log_axis(lo: f64, hi: f64) -> WithKeyPoints<LogCoord<f64>> {
    let (a, b) = (lo.log10().ceil() as i32, hi.log10().floor() as i32);
    let decades = (b - a + 1).max(1);
    let every = ((decades + 7) / 8).max(1);
    let bold: Vec<f64> = (a..=b)
        .filter(|k| (k - a) % every == 0)
        .map(|k| 10f64.powi(k))
        .collect();
    let light: Vec<f64> = if every == 1 {
        (a - 1..=b)
            .flat_map(|k| (2..=9).map(move |m| m as f64 * 10f64.powi(k)))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    } else {
        (a..=b)
            .filter(|k| (k - a) % every != 0)
            .map(|k| 10f64.powi(k))
            .collect()
    };
    (lo..hi)
        .log_scale()
        .with_key_points(bold)
        .with_light_points(light)
}

/// Width of a legend symbol (pixels).
const LEGEND_WIDTH: i32 = 36;

/// A marker as plotters draws it: a filled polygon and its outline, attached to a point.
type MarkerElement<C, DB> = ComposedElement<C, DB, Polygon<(i32, i32)>, PathElement<(i32, i32)>>;

/// The geometry of a marker centred on (0, 0), in pixels: a filled polygon, its fill, and an
/// outline, so that every kind of marker is the same element type.
struct MarkerShape {
    fill: Vec<(i32, i32)>,
    fill_style: ShapeStyle,
    outline: Vec<(i32, i32)>,
    stroke: ShapeStyle,
}

impl MarkerShape {
    fn new(marker: Marker, color: RGBColor, r: i32) -> Self {
        let stroke = ShapeStyle::from(&color).stroke_width(2);
        let white = WHITE.filled();
        let none = TRANSPARENT.filled();
        let polygon = |n: usize, r: f64| -> Vec<(i32, i32)> {
            (0..n)
                .map(|i| {
                    let t = std::f64::consts::TAU * i as f64 / n as f64;
                    ((r * t.cos()).round() as i32, (r * t.sin()).round() as i32)
                })
                .collect()
        };
        let closed = |mut v: Vec<(i32, i32)>| {
            if let Some(&first) = v.first() {
                v.push(first);
            }
            v
        };
        let (fill, fill_style, outline) = match marker {
            Marker::None => (vec![(0, 0)], none, vec![]),
            Marker::Circle => {
                let c = polygon(16, r as f64);
                (c.clone(), white, closed(c))
            }
            Marker::Dot => {
                let c = polygon(16, r as f64);
                (c.clone(), color.filled(), closed(c))
            }
            Marker::Triangle => {
                let t = vec![(0, -r), (r, r * 3 / 4), (-r, r * 3 / 4)];
                (t.clone(), white, closed(t))
            }
            Marker::Square => {
                let q = vec![(-r, -r), (r, -r), (r, r), (-r, r)];
                (q.clone(), white, closed(q))
            }
            Marker::Cross => (
                vec![(0, 0)],
                none,
                vec![(-r, -r), (r, r), (0, 0), (r, -r), (-r, r)],
            ),
        };
        let stroke = if outline.is_empty() {
            TRANSPARENT.into()
        } else {
            stroke
        };
        MarkerShape {
            fill,
            fill_style,
            outline,
            stroke,
        }
    }

    /// The marker attached at `at` (data or backend coordinates), shifted by `shift` pixels.
    fn at<C, DB: DrawingBackend>(&self, at: C, shift: (i32, i32)) -> MarkerElement<C, DB> {
        let mv = |v: &Vec<(i32, i32)>| -> Vec<(i32, i32)> {
            v.iter().map(|&(x, y)| (x + shift.0, y + shift.1)).collect()
        };
        EmptyElement::at(at)
            + Polygon::new(mv(&self.fill), self.fill_style)
            + PathElement::new(mv(&self.outline), self.stroke)
    }
}

fn plot<'a, DB, X, Y>(
    chart: &LineChart,
    raster: bool,
    mut ctx: ChartContext<'a, DB, Cartesian2d<X, Y>>,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64> + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64> + 'a,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (xlog, ylog) = (chart.x.log, chart.y.log);
    let x_fmt = move |v: &f64| tick_label(*v, xlog);
    let y_fmt = move |v: &f64| tick_label(*v, ylog);
    ctx.configure_mesh()
        .x_desc(chart.x.label.as_str())
        .y_desc(chart.y.label.as_str())
        .x_labels(11)
        .y_labels(9)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(font(TICK_SIZE))
        .axis_desc_style(font(AXIS_LABEL_SIZE))
        .bold_line_style(RGBColor(200, 200, 200).stroke_width(1))
        .light_line_style(RGBColor(240, 240, 240).stroke_width(1))
        .max_light_lines(4)
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(e)?;

    let mut legend_entries = 0;
    for s in &chart.series {
        let pts = s.finite_points();
        let line_pts = thin(&pts, |p| ctx.backend_coord(p), 3.0);
        let style = ShapeStyle::from(&s.color).stroke_width(s.width);
        let labelled = !s.label.is_empty();
        // The label goes with the last part drawn: the markers if any, else the line.
        let shape = MarkerShape::new(s.marker, s.color, s.marker_size as i32);
        let pattern = match s.line {
            Line::Solid => None,
            Line::Dashed => Some((9, 6)),
            Line::Dotted => Some((2, 4)),
            Line::None => Some((0, 1)),
        };
        let line = if s.line == Line::None {
            None
        } else if raster && s.width > 1 {
            // Several one-pixel strokes side by side, in pixels of the plotting area.
            let area = ctx.plotting_area().strip_coord_spec();
            let (bx, by) = area.get_base_pixel();
            let px: Vec<(i32, i32)> = line_pts
                .iter()
                .map(|p| {
                    let (x, y) = ctx.backend_coord(p);
                    (x - bx, y - by)
                })
                .collect();
            let thin_style = ShapeStyle::from(&s.color).stroke_width(1);
            let lo = -((s.width as i32 - 1) / 2);
            let hi = lo + s.width as i32 - 1;
            for dx in lo..=hi {
                for dy in lo..=hi {
                    let path: Vec<(i32, i32)> = px.iter().map(|&(x, y)| (x + dx, y + dy)).collect();
                    match pattern {
                        None => area.draw(&PathElement::new(path, thin_style)),
                        Some((dash, gap)) => {
                            area.draw(&DashedPathElement::new(path, dash, gap, thin_style))
                        }
                    }
                    .map_err(e)?;
                }
            }
            Some(ctx.draw_series(std::iter::empty::<PathElement<(f64, f64)>>()))
        } else {
            Some(match pattern {
                None => ctx.draw_series(LineSeries::new(line_pts, style)),
                Some((dash, gap)) => {
                    ctx.draw_series(DashedLineSeries::new(line_pts, dash, gap, style))
                }
            })
        };
        let anno = match (line, s.marker) {
            (Some(a), Marker::None) => a.map_err(e)?,
            (a, _) => {
                if let Some(a) = a {
                    a.map_err(e)?;
                }
                ctx.draw_series(pts.iter().map(|p| shape.at::<_, DB>(*p, (0, 0))))
                    .map_err(e)?
            }
        };
        if labelled {
            legend_entries += 1;
            let (len, width) = (LEGEND_WIDTH - 6, s.width);
            let (dash, gap) = match s.line {
                Line::Solid => (len + 10, 1),
                Line::Dashed => (8, 5),
                Line::Dotted => (2, 4),
                Line::None => (0, 1),
            };
            let line_style = ShapeStyle::from(&s.color).stroke_width(width);
            anno.label(s.label.as_str()).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + DashedPathElement::new(vec![(0, 0), (len, 0)], dash, gap, line_style)
                    + shape.at::<_, DB>((0, 0), (len / 2, 0))
            });
        }
    }

    for a in &chart.annotations {
        let style = TextStyle::from(font(ANNOTATION_SIZE)).color(&a.color);
        let element = MarkerShape::new(a.marker, a.color, 5).at::<_, DB>(a.at, (0, 0))
            + Text::new(a.text.clone(), a.offset, style);
        ctx.draw_series(std::iter::once(element)).map_err(e)?;
    }

    if legend_entries > 0 {
        ctx.configure_series_labels()
            .position(chart.legend.clone())
            .legend_area_size(LEGEND_WIDTH)
            .margin(10)
            .label_font(font(LEGEND_SIZE))
            .background_style(WHITE.mix(0.92))
            .border_style(RGBColor(150, 150, 150))
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short_and_use_a_true_minus() {
        assert_eq!(tick_label(2.0, false), "2");
        assert_eq!(tick_label(-0.5, false), "\u{2212}0.5");
        assert_eq!(tick_label(-1e-9, false), "0");
        assert_eq!(tick_label(1e-5, true), "1e\u{2212}5");
        assert_eq!(tick_label(9.999999e-5, true), "1e\u{2212}4");
        assert_eq!(tick_label(2.5e7, true), "2.5e7");
        assert_eq!(tick_label(0.01, true), "0.01");
    }

    #[test]
    fn wrapping_respects_the_width() {
        // One pixel a character: lines of at most 10 characters, words kept whole.
        let lines = wrap("aaa bbb ccc dddddddddddd e", 10, |t| {
            t.chars().count() as u32
        });
        assert_eq!(lines, ["aaa bbb", "ccc", "dddddddddddd", "e"]);
    }

    #[test]
    fn thinning_keeps_the_ends_and_spaces_the_rest() {
        let pts: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64, 0.0)).collect();
        let kept = thin(&pts, |p| (p.0 as i32, 0), 3.0);
        assert_eq!(kept.first(), Some(&(0.0, 0.0)));
        assert_eq!(kept.last(), Some(&(100.0, 0.0)));
        assert!(
            kept.windows(2)
                .rev()
                .skip(1)
                .all(|w| w[1].0 - w[0].0 >= 3.0)
        );
        assert_eq!(kept.len(), 35);
    }

    #[test]
    fn a_log_log_chart_with_a_reference_slope_renders_and_stages() {
        let mut chart = LineChart::new(
            "Convergence",
            Axis::new("step (m)").log(),
            Axis::new("error (m)").log(),
        )
        .subtitle("a test")
        .legend(LegendPosition::LowerRight);
        let pts: Vec<(f64, f64)> = (1..=5)
            .map(|i| {
                let h = 10f64.powi(-i);
                (h, h.powi(4))
            })
            .collect();
        chart.push(Series::line("rk4", pts, PALETTE[1]).with_marker(Marker::Dot));
        chart.push(Series::reference_slope(
            "order 4",
            (1e-1, 1e-4),
            1e-5,
            4.0,
            PALETTE[0],
        ));
        let svg = chart.render_svg().unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("Convergence") && svg.contains("order 4"));

        let dir = std::env::temp_dir().join(format!("talus-plot-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Dropped without commit: nothing is left behind.
        drop(chart.stage(&dir.join("a.png"), ImageFormat::Png).unwrap());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        let staged = chart.stage(&dir.join("b.png"), ImageFormat::Png).unwrap();
        commit_all(vec![staged]).unwrap();
        let bytes = std::fs::read(dir.join("b.png")).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
