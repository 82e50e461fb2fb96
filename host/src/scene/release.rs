//! The initial mass of a scene (`[[release]]`): shapes that add depth and momentum to the grid.

use super::terrain::{Bed, Terrain};
use super::{Keyed, invalid};
use crate::io::raster::Raster;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use talus_kernel::{exact, limits};

/// A shape of initial mass, at rest unless a velocity is given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Release {
    /// Depth `depth` over x ∈ [x_min, x_max], y ∈ [y_min, y_max] (cell centres inside).
    Box {
        /// (m)
        x_min: f64,
        /// (m)
        x_max: f64,
        /// (m); default: everywhere in y.
        #[serde(default = "neg_inf")]
        y_min: f64,
        /// (m)
        #[serde(default = "pos_inf")]
        y_max: f64,
        /// Depth (m), as `thickness` says.
        #[schemars(extend("x-valid" = talus_kernel::limits::DEPTH.valid))]
        depth: f64,
        /// How `depth` is measured: vertically (the default) or normal to the bed.
        #[serde(default, skip_serializing_if = "Thickness::is_vertical")]
        thickness: Thickness,
        /// Initial velocity along x (m/s).
        #[serde(default)]
        #[schemars(extend("x-valid" = talus_kernel::limits::SPEED.valid))]
        u: f64,
        /// Initial velocity along y (m/s).
        #[serde(default)]
        #[schemars(extend("x-valid" = talus_kernel::limits::SPEED.valid))]
        v: f64,
    },
    /// A solitary wave of eq. (66) travelling towards +x, crest at `x`, on still water of depth
    /// `depth`: h = depth y(χ), χ = |x − x_c|/x0, hu = c (h − depth) (the travelling wave's
    /// discharge, `talus_kernel::exact::travelling_wave_discharge`), c = F0 (g depth)^½, with
    /// the Froude number F0 (F0² > K, F0 > 1), the earth pressure coefficient `k` (default 1:
    /// Serre-Green-Naghdi's wave for α = 3) and α (default 3): `talus_kernel::exact::solitary`.
    /// It is added over the whole grid (a 1-D wave; y is not used).
    Solitary {
        /// Crest (m).
        x: f64,
        /// Depth of the still water (m).
        #[schemars(extend("x-valid" = talus_kernel::limits::DEPTH.valid))]
        depth: f64,
        /// F0 = c / (g depth)^½.
        #[schemars(extend("x-valid" = talus_kernel::limits::FROUDE.valid))]
        froude: f64,
        /// K of eq. (66).
        #[serde(default = "one")]
        k: f64,
        /// α of eq. (66).
        #[serde(default = "three")]
        #[schemars(extend("x-valid" = talus_kernel::limits::ALPHA.valid))]
        alpha: f64,
    },
    /// Depth `depth` within `radius` of (x, y).
    Cylinder {
        /// Centre (m).
        x: f64,
        /// Centre (m).
        y: f64,
        /// Radius (m).
        #[schemars(extend("x-valid" = talus_kernel::limits::DX.valid))]
        radius: f64,
        /// Depth (m).
        #[schemars(extend("x-valid" = talus_kernel::limits::DEPTH.valid))]
        depth: f64,
    },
    /// Water up to the level `level`: h = max(0, level − z_b) (a lake at rest).
    Lake {
        /// Free-surface elevation (m).
        #[schemars(extend("x-valid" = talus_kernel::limits::ELEVATION.valid))]
        level: f64,
    },
    /// Depths from a raster on the terrain's grid (a DEM's release area), path relative to the
    /// scene file; NODATA and negative values are dry.
    Raster {
        /// The `.asc` or `.tif` file.
        path: PathBuf,
        /// How the raster's depths (m) are measured: vertically (the default) or normal to the
        /// bed.
        #[serde(default, skip_serializing_if = "Thickness::is_vertical")]
        thickness: Thickness,
        /// A factor on the raster's depths (1: as given), as a sweep varies a release's size
        /// over one raster.
        #[serde(default = "one", skip_serializing_if = "is_one")]
        #[schemars(extend("x-valid" = "0 < scale <= 100"))]
        scale: f64,
    },
    /// The release area of a practitioner's polygon: every polygon of a GeoJSON file or an ESRI
    /// shapefile (in the terrain's coordinates; holes are kept), the cells whose centre lies
    /// inside, solid cells excluded; filled to `depth`, or to the uniform depth that places
    /// `volume`, measured as `thickness` says.
    Polygon {
        /// The `.geojson` (or `.json`: a FeatureCollection, a Feature or a geometry) or `.shp`
        /// file (Polygon, PolygonZ or PolygonM shapes, with its `.shx` and `.dbf` beside it),
        /// relative to the scene file.
        path: PathBuf,
        /// Depth (m).
        #[serde(default)]
        #[schemars(extend("x-valid" = talus_kernel::limits::DEPTH.valid))]
        depth: Option<f64>,
        /// Volume (m³), placed exactly: the uniform thickness d with Σ d f_k dx dy = volume over
        /// the cells inside (f_k of [`Thickness`]).
        #[serde(default)]
        #[schemars(extend("x-valid" = talus_kernel::limits::VOLUME.valid))]
        volume: Option<f64>,
        /// How `depth` is measured: vertically (the default) or normal to the bed.
        #[serde(default, skip_serializing_if = "Thickness::is_vertical")]
        thickness: Thickness,
    },
}

/// How a release's depth is measured. The model's depth h is vertical (`talus_kernel::fv::Cell`),
/// so a thickness d measured normal to the bed is placed as the vertical depth of the same
/// column, h = d f_k with f_k = 1 / cos θ_k = (1 + (∂z_b/∂x)² + (∂z_b/∂y)²)^½, θ_k the bed's
/// slope at cell k from its elevations ([`crate::io::maps::bed_gradient`]: central differences,
/// one-sided at the grid's edges and next to solid cells). Over a cell's plan area dx dy the
/// volume is then d dx dy / cos θ, the slope-normal thickness times the bed's surface area.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum Thickness {
    /// Vertical, as the model's h: f_k = 1.
    #[default]
    Vertical,
    /// Normal to the bed, as avalanche practice gives a release's thickness (AvaFrame's relTh,
    /// RAMMS's release depth): f_k = 1 / cos θ_k.
    SlopeNormal,
}

impl Thickness {
    /// Whether this is the default, vertical.
    pub fn is_vertical(&self) -> bool {
        *self == Thickness::Vertical
    }

    /// The factor f_k (dimensionless) from this thickness to the vertical depth, of every cell
    /// of `bed`, row-major.
    fn factors(self, bed: &Bed) -> Vec<f64> {
        match self {
            Thickness::Vertical => vec![1.0; bed.nx * bed.ny],
            Thickness::SlopeNormal => crate::io::maps::bed_gradient(
                bed.nx,
                bed.ny,
                bed.georef.cellsize,
                bed.dy,
                &bed.zb,
                &bed.solid,
            )
            .into_iter()
            .map(|(zx, zy)| (1.0 + zx * zx + zy * zy).sqrt())
            .collect(),
        }
    }
}

/// The polygons of the file at `p`, by its extension: a GeoJSON document or an ESRI shapefile.
fn area(p: &Path) -> Result<geo::MultiPolygon<f64>, Keyed> {
    let name = p.display().to_string();
    let ext = p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let known = matches!(ext.as_deref(), Some("geojson" | "json" | "shp"));
    if known && !p.is_file() {
        return Err(Keyed::input(format!(
            "invalid release path {name}: no such file (paths are relative to the scene file)"
        )));
    }
    match ext.as_deref() {
        Some("geojson" | "json") => {
            let text = crate::io::input::read_text(
                p,
                "release polygons",
                crate::io::input::MAX_TEXT_BYTES,
            )?;
            polygons(&text, &name)
        }
        Some("shp") => shapefile_polygons(p, &name),
        _ => Err(Keyed::input(format!(
            "invalid release path {name} (valid: a .geojson or .json file, or a .shp file)"
        ))),
    }
}

/// Checks the records of a `.shp` file (ESRI Shapefile Technical Description, 1998) before the
/// `shapefile` crate reads them: the header's length within the file, every record within the
/// header's length, and in every polygon record the part and point counts non-negative and
/// within the record (44 + 4 parts + 16 points bytes at least), so that nothing read from the
/// file sizes an allocation beyond the file's own size.
fn check_shp(bytes: &[u8]) -> Result<(), String> {
    let be = |at: usize| -> Option<i64> {
        let b = bytes.get(at..at + 4)?;
        Some(i64::from(i32::from_be_bytes([b[0], b[1], b[2], b[3]])))
    };
    let le = |at: usize| -> Option<i64> {
        let b = bytes.get(at..at + 4)?;
        Some(i64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])))
    };
    const HEADER: usize = 100;
    if bytes.len() < HEADER || be(0) != Some(9994) {
        return Err(format!(
            "not a shapefile ({} bytes, without the 100-byte header of file code 9994)",
            bytes.len()
        ));
    }
    let declared = be(24).unwrap_or(0) * 2;
    if declared < HEADER as i64 || declared > bytes.len() as i64 {
        return Err(format!(
            "its header gives a length of {declared} bytes; the file has {} (valid: 100 to the \
             file's size)",
            bytes.len()
        ));
    }
    let end = declared as usize;
    let mut at = HEADER;
    let mut record = 0usize;
    while at < end {
        record += 1;
        let content = be(at + 4).unwrap_or(-1) * 2;
        let start = at + 8;
        if content < 4 || start as i64 + content > end as i64 {
            return Err(format!(
                "record {record} at byte {at} gives {content} bytes of content, past the \
                 file's {end} (valid: 4 or more, within the file)"
            ));
        }
        let content = content as usize;
        let kind = le(start).unwrap_or(-1);
        if matches!(kind, 5 | 15 | 25) {
            let (parts, points) = (le(start + 36).unwrap_or(-1), le(start + 40).unwrap_or(-1));
            let need = 44 + 4 * parts.max(0) + 16 * points.max(0);
            if parts < 0 || points < 0 || need > content as i64 {
                return Err(format!(
                    "record {record} gives {parts} parts and {points} points in {content} \
                     bytes (valid: counts >= 0 that fit in the record, 44 + 4 parts + 16 \
                     points bytes)"
                ));
            }
        }
        at = start + content;
    }
    Ok(())
}

/// The polygons of an ESRI shapefile (Polygon, PolygonZ or PolygonM shapes; null shapes, and the
/// null type of a file without shapes, are skipped; z and m are dropped), each outer ring with
/// the holes the file gives it.
fn shapefile_polygons(p: &Path, name: &str) -> Result<geo::MultiPolygon<f64>, Keyed> {
    use shapefile::{Shape, ShapeType};
    let bad = |what: String| {
        let what = what.split_whitespace().collect::<Vec<_>>().join(" ");
        Keyed::input(format!("invalid release path {name}: {what}"))
    };
    for (ext, what) in [("shx", "index"), ("dbf", "attribute table")] {
        let side = p.with_extension(ext);
        if !side.is_file() {
            return Err(bad(format!(
                "its {what} {} is missing (a shapefile is a .shp with its .shx and .dbf beside it)",
                side.display()
            )));
        }
    }
    // Read whole and bounded, and its records checked against its size before the crate
    // reads them: the crate sizes its vectors by the counts the file gives (a negative or huge
    // part or point count is a capacity overflow or an allocation of gigabytes).
    let bytes =
        crate::io::input::read_bytes(p, "release shapefile", crate::io::input::MAX_TEXT_BYTES)?;
    check_shp(&bytes).map_err(bad)?;
    let reader = shapefile::ShapeReader::new(std::io::Cursor::new(bytes))
        .map_err(|e| bad(format!("not a readable shapefile ({e})")))?;
    let kind = reader.header().shape_type;
    if !matches!(
        kind,
        ShapeType::NullShape | ShapeType::Polygon | ShapeType::PolygonZ | ShapeType::PolygonM
    ) {
        return Err(bad(format!(
            "a shapefile of {kind} shapes (valid: Polygon, PolygonZ or PolygonM)"
        )));
    }
    let shapes = reader
        .read()
        .map_err(|e| bad(format!("not a readable shapefile ({e})")))?;
    let ring_error = |e: shapefile::Error| bad(format!("a polygon that geo cannot read ({e})"));
    let mut out = Vec::new();
    for s in shapes {
        let m: geo::MultiPolygon<f64> = match s {
            Shape::NullShape => continue,
            Shape::Polygon(q) => q.try_into().map_err(ring_error)?,
            Shape::PolygonZ(q) => q.try_into().map_err(ring_error)?,
            Shape::PolygonM(q) => q.try_into().map_err(ring_error)?,
            other => {
                return Err(bad(format!(
                    "a {} shape (valid: Polygon, PolygonZ or PolygonM)",
                    other.shapetype()
                )));
            }
        };
        out.extend(m.0);
    }
    if out.is_empty() {
        return Err(bad("no polygon in it".to_string()));
    }
    Ok(geo::MultiPolygon(out))
}

/// The polygons of a GeoJSON document (a FeatureCollection, a Feature or a bare geometry).
fn polygons(text: &str, name: &str) -> Result<geo::MultiPolygon<f64>, Keyed> {
    let bad = |what: String| Keyed::input(format!("invalid release path {name}: {what}"));
    let doc: geojson::GeoJson = text
        .parse()
        .map_err(|e| bad(format!("not GeoJSON ({e})")))?;
    let geometries: Vec<geojson::Geometry> = match doc {
        geojson::GeoJson::FeatureCollection(fc) => {
            fc.features.into_iter().filter_map(|f| f.geometry).collect()
        }
        geojson::GeoJson::Feature(f) => f.geometry.into_iter().collect(),
        geojson::GeoJson::Geometry(g) => vec![g],
    };
    let mut out = Vec::new();
    for g in geometries {
        let g: geo::Geometry<f64> = g
            .try_into()
            .map_err(|e| bad(format!("a geometry that geo cannot read ({e})")))?;
        match g {
            geo::Geometry::Polygon(p) => out.push(p),
            geo::Geometry::MultiPolygon(m) => out.extend(m.0),
            _ => return Err(bad("a geometry that is not a polygon".to_string())),
        }
    }
    if out.is_empty() {
        return Err(bad("no polygon in it".to_string()));
    }
    Ok(geo::MultiPolygon(out))
}

fn neg_inf() -> f64 {
    f64::NEG_INFINITY
}
fn pos_inf() -> f64 {
    f64::INFINITY
}

fn one() -> f64 {
    1.0
}
fn three() -> f64 {
    3.0
}

/// Where releases are placed: the bed, gravity (for a wave's celerity), the directory of the
/// scene's files and the terrain (a release raster is cropped and resampled as the DEM is).
pub(super) struct Site<'a> {
    /// The bed and its grid.
    pub bed: &'a Bed,
    /// Gravity (m/s²).
    pub g: f64,
    /// The directory relative paths are resolved against.
    pub base: &'a Path,
    /// The terrain: a raster on the DEM's grid is cropped and resampled as it is.
    pub terrain: &'a Terrain,
}

impl Site<'_> {
    /// The raster at `path` (against the scene's directory), checked to lie on the DEM's own
    /// grid, then cropped and resampled as the DEM is and checked to lie on the terrain's grid;
    /// `what` names it in the error.
    pub fn raster(&self, path: &Path, what: &str) -> Result<Raster, Keyed> {
        let (nx, ny, georef) = (self.bed.nx, self.bed.ny, self.bed.georef);
        let p = self.base.join(path);
        let raw = Raster::read(&p)?;
        if let Some((nx0, ny0, g0)) = self.bed.source {
            let g = raw.georef;
            let tol = 1e-6 * g0.cellsize;
            if (raw.ncols, raw.nrows) != (nx0, ny0)
                || (g.xll - g0.xll).abs() > tol
                || (g.yll - g0.yll).abs() > tol
                || (g.cellsize - g0.cellsize).abs() > 1e-9 * g0.cellsize
                || (g.dy - g0.dy).abs() > 1e-9 * g0.dy
            {
                return Err(Keyed::input(format!(
                    "{}: the {what} raster is not on the DEM's grid ({} x {} cells of {} x {} m \
                     from ({}, {}); the DEM has {nx0} x {ny0} cells of {} x {} m from ({}, {})): \
                     it is cropped and resampled as the DEM is, so it must be made on the DEM's \
                     own grid",
                    p.display(),
                    raw.ncols,
                    raw.nrows,
                    g.cellsize,
                    g.dy,
                    g.xll,
                    g.yll,
                    g0.cellsize,
                    g0.dy,
                    g0.xll,
                    g0.yll
                )));
            }
        }
        let r = self.terrain.prepare(raw)?;
        if (r.ncols, r.nrows) != (nx, ny)
            || (r.georef.xll - georef.xll).abs() > 1e-6 * georef.cellsize
            || (r.georef.yll - georef.yll).abs() > 1e-6 * georef.cellsize
            || (r.georef.cellsize - georef.cellsize).abs() > 1e-9 * georef.cellsize
        {
            return Err(Keyed::input(format!(
                "{}: the {what} raster is not on the terrain's grid ({} x {} cells of {} m from \
                 ({}, {}); the terrain has {nx} x {ny} cells of {} m from ({}, {}))",
                p.display(),
                r.ncols,
                r.nrows,
                r.georef.cellsize,
                r.georef.xll,
                r.georef.yll,
                georef.cellsize,
                georef.xll,
                georef.yll
            )));
        }
        Ok(r)
    }
}

/// Depth and momenta per cell, row-major: releases add up into them.
pub(super) struct Mass {
    /// h (m).
    pub h: Vec<f64>,
    /// hu (m²/s).
    pub mu: Vec<f64>,
    /// hv (m²/s).
    pub mv: Vec<f64>,
}

impl Release {
    /// Adds this release's depth and momenta to `m`.
    pub(super) fn place(&self, site: &Site<'_>, m: &mut Mass) -> Result<(), Keyed> {
        let b = site.bed;
        let (nx, ny, georef, dy) = (b.nx, b.ny, b.georef, b.dy);
        let centre = |i: usize, j: usize| {
            (
                georef.xll + (i as f64 + 0.5) * georef.cellsize,
                georef.yll + (j as f64 + 0.5) * dy,
            )
        };
        match self {
            Release::Box {
                x_min,
                x_max,
                y_min,
                y_max,
                depth,
                thickness,
                u,
                v,
            } => {
                limits::DEPTH.check("depth", *depth)?;
                limits::SPEED.check("u", *u)?;
                limits::SPEED.check("v", *v)?;
                let f = thickness.factors(b);
                for j in 0..ny {
                    for i in 0..nx {
                        let (x, y) = centre(i, j);
                        if x >= *x_min && x <= *x_max && y >= *y_min && y <= *y_max {
                            let k = j * nx + i;
                            let h = depth * f[k];
                            m.h[k] += h;
                            m.mu[k] += h * u;
                            m.mv[k] += h * v;
                        }
                    }
                }
            }
            Release::Solitary {
                x: xc,
                depth,
                froude,
                k,
                alpha,
            } => {
                limits::DEPTH.check("depth", *depth)?;
                limits::ALPHA.check("alpha", *alpha)?;
                if !(k.is_finite() && *k > 0.0 && *k <= 100.0) {
                    return Err(invalid("k", *k, "0 < k <= 100"));
                }
                if !(froude.is_finite() && *froude > 1.0 && froude * froude > *k && *froude < 10.0)
                {
                    return Err(invalid(
                        "froude",
                        *froude,
                        "1 < froude < 10 and froude^2 > k (eq. 66)",
                    ));
                }
                let c = froude * (site.g * depth).sqrt();
                let x0 = exact::solitary_length_scale(*froude) * depth;
                for j in 0..ny {
                    for i in 0..nx {
                        let (x, _) = centre(i, j);
                        let y = exact::solitary(*froude, *k, *alpha, (x - xc).abs() / x0);
                        let kk = j * nx + i;
                        m.h[kk] += depth * y;
                        m.mu[kk] += exact::travelling_wave_discharge(c, *depth, y);
                    }
                }
            }
            Release::Cylinder {
                x: xc,
                y: yc,
                radius,
                depth,
            } => {
                limits::DEPTH.check("depth", *depth)?;
                limits::DX.check("radius", *radius)?;
                for j in 0..ny {
                    for i in 0..nx {
                        let (x, y) = centre(i, j);
                        if (x - xc).powi(2) + (y - yc).powi(2) <= radius * radius {
                            m.h[j * nx + i] += depth;
                        }
                    }
                }
            }
            Release::Lake { level } => {
                limits::ELEVATION.check("level", *level)?;
                for (hk, z) in m.h.iter_mut().zip(&b.zb) {
                    *hk += (level - z).max(0.0);
                }
            }
            Release::Polygon {
                path,
                depth,
                volume,
                thickness,
            } => {
                let p = site.base.join(path);
                let area = area(&p)?;
                let inside: Vec<usize> = match geo::BoundingRect::bounding_rect(&area) {
                    Some(r) => (0..nx * ny)
                        .filter(|&k| !b.solid.get(k).copied().unwrap_or(false))
                        .filter(|&k| {
                            let (x, y) = centre(k % nx, k / nx);
                            let (lo, hi) = (r.min(), r.max());
                            x >= lo.x
                                && x <= hi.x
                                && y >= lo.y
                                && y <= hi.y
                                && geo::Contains::contains(&area, &geo::Point::new(x, y))
                        })
                        .collect(),
                    None => Vec::new(),
                };
                if inside.is_empty() {
                    let extent = geo::BoundingRect::bounding_rect(&area)
                        .map(|r| {
                            format!(
                                "; the polygons span x {}..{}, y {}..{}",
                                r.min().x,
                                r.max().x,
                                r.min().y,
                                r.max().y
                            )
                        })
                        .unwrap_or_default();
                    return Err(Keyed::input(format!(
                        "invalid release path {}: no fluid cell's centre lies inside its polygons \
                         (the grid spans x {}..{}, y {}..{}{extent})",
                        p.display(),
                        georef.xll,
                        georef.xll + nx as f64 * georef.cellsize,
                        georef.yll,
                        georef.yll + ny as f64 * dy,
                    )));
                }
                let f = thickness.factors(b);
                let d = match (depth, volume) {
                    (Some(d), None) => limits::DEPTH.check("depth", *d)?,
                    (None, Some(v)) => {
                        limits::VOLUME.check("volume", *v)?;
                        let plan: f64 =
                            inside.iter().map(|&k| f[k]).sum::<f64>() * georef.cellsize * dy;
                        limits::DEPTH.check("depth", v / plan)?
                    }
                    _ => {
                        return Err(Keyed::input(
                            "invalid polygon release: give exactly one of depth (m) or volume (m^3)",
                        ));
                    }
                };
                for k in inside {
                    m.h[k] += d * f[k];
                }
            }
            Release::Raster {
                path,
                thickness,
                scale,
            } => {
                if !(*scale > 0.0 && *scale <= 100.0) {
                    return Err(invalid("scale", *scale, "0 < scale <= 100"));
                }
                let r = site.raster(path, "release")?;
                let f = thickness.factors(b);
                for ((hk, v), fk) in m.h.iter_mut().zip(&r.data).zip(&f) {
                    if v.is_finite() && *v > 0.0 {
                        *hk += scale * v * fk;
                    }
                }
            }
        }
        Ok(())
    }
}

/// Whether a factor is its default, 1 (not written back).
fn is_one(v: &f64) -> bool {
    *v == 1.0
}
