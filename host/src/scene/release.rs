//! The initial mass of a scene (`[[release]]`): shapes that add depth and momentum to the grid.

use super::terrain::{Bed, Terrain};
use super::{Keyed, invalid};
use crate::io::raster::Raster;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use talus_kernel::{exact, limits};

/// A shape of initial mass, at rest unless a velocity is given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
        /// Depth (m).
        depth: f64,
        /// Initial velocity along x (m/s).
        #[serde(default)]
        u: f64,
        /// Initial velocity along y (m/s).
        #[serde(default)]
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
        depth: f64,
        /// F0 = c / (g depth)^½.
        froude: f64,
        /// K of eq. (66).
        #[serde(default = "one")]
        k: f64,
        /// α of eq. (66).
        #[serde(default = "three")]
        alpha: f64,
    },
    /// Depth `depth` within `radius` of (x, y).
    Cylinder {
        /// Centre (m).
        x: f64,
        /// Centre (m).
        y: f64,
        /// Radius (m).
        radius: f64,
        /// Depth (m).
        depth: f64,
    },
    /// Water up to the level `level`: h = max(0, level − z_b) (a lake at rest).
    Lake {
        /// Free-surface elevation (m).
        level: f64,
    },
    /// Depths from a raster on the terrain's grid (a DEM's release area), path relative to the
    /// scene file; NODATA and negative values are dry.
    Raster {
        /// The `.asc` or `.tif` file.
        path: PathBuf,
    },
    /// The release area of a practitioner's polygon: every (multi)polygon of a GeoJSON file
    /// (`.geojson`, in the terrain's coordinates), the cells whose centre lies inside it, solid
    /// cells excluded; filled to `depth`, or to the uniform depth that places `volume`.
    Polygon {
        /// The `.geojson` file (a FeatureCollection, a Feature or a geometry).
        path: PathBuf,
        /// Depth (m), vertical as the model's.
        #[serde(default)]
        depth: Option<f64>,
        /// Volume (m³), placed exactly: depth = volume / (cells inside × dx dy).
        #[serde(default)]
        volume: Option<f64>,
    },
}

/// The polygons of a GeoJSON document (a FeatureCollection, a Feature or a bare geometry).
fn polygons(text: &str, name: &str) -> Result<geo::MultiPolygon<f64>, Keyed> {
    let bad = |what: String| Keyed::input(format!("{name}: {what}"));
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
    /// The raster at `path` (against the scene's directory), cropped as the DEM is and checked
    /// to lie on the terrain's grid; `what` names it in the error.
    pub fn raster(&self, path: &Path, what: &str) -> Result<Raster, Keyed> {
        let (nx, ny, georef) = (self.bed.nx, self.bed.ny, self.bed.georef);
        let p = self.base.join(path);
        let r = self.terrain.prepare(Raster::read(&p)?)?;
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
                u,
                v,
            } => {
                limits::DEPTH.check("depth", *depth)?;
                limits::SPEED.check("u", *u)?;
                limits::SPEED.check("v", *v)?;
                for j in 0..ny {
                    for i in 0..nx {
                        let (x, y) = centre(i, j);
                        if x >= *x_min && x <= *x_max && y >= *y_min && y <= *y_max {
                            let k = j * nx + i;
                            m.h[k] += depth;
                            m.mu[k] += depth * u;
                            m.mv[k] += depth * v;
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
            } => {
                let p = site.base.join(path);
                let text = std::fs::read_to_string(&p)
                    .map_err(|e| Keyed::input(format!("cannot read {}: {e}", p.display())))?;
                let area = polygons(&text, &p.display().to_string())?;
                let inside: Vec<usize> = (0..nx * ny)
                    .filter(|&k| !b.solid.get(k).copied().unwrap_or(false))
                    .filter(|&k| {
                        let (x, y) = centre(k % nx, k / nx);
                        geo::Contains::contains(&area, &geo::Point::new(x, y))
                    })
                    .collect();
                if inside.is_empty() {
                    return Err(Keyed::input(format!(
                        "{}: no cell centre of the grid lies inside the polygon",
                        p.display()
                    )));
                }
                let cell_area = georef.cellsize * dy;
                let d = match (depth, volume) {
                    (Some(d), None) => limits::DEPTH.check("depth", *d)?,
                    (None, Some(v)) => {
                        limits::VOLUME.check("volume", *v)?;
                        limits::DEPTH.check("depth", v / (inside.len() as f64 * cell_area))?
                    }
                    _ => {
                        return Err(Keyed::input(
                            "invalid polygon release: give exactly one of depth (m) or volume (m^3)",
                        ));
                    }
                };
                for k in inside {
                    m.h[k] += d;
                }
            }
            Release::Raster { path } => {
                let r = site.raster(path, "release")?;
                for (hk, v) in m.h.iter_mut().zip(&r.data) {
                    if v.is_finite() && *v > 0.0 {
                        *hk += v;
                    }
                }
            }
        }
        Ok(())
    }
}
