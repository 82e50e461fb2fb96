//! The terrain of a scene (`[terrain]`, with `[grid]` for the analytic ones) and the bed it
//! makes: elevations on the grid and the solid cells ([`Bed`]).

use super::{GridSpec, Keyed, invalid};
use crate::io::raster::{Georef, Raster};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use talus_kernel::limits;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The bed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Terrain {
    /// z_b = elevation.
    Flat {
        /// (m)
        #[serde(default)]
        elevation: f64,
    },
    /// An inclined plane falling along +x at `slope_x_deg` and along +y at `slope_y_deg`:
    /// z_b = elevation − tan(slope_x) x − tan(slope_y) y.
    Plane {
        /// z_b at x = y = 0 (m).
        #[serde(default)]
        elevation: f64,
        /// Slope along x (degrees, positive falling towards +x).
        #[serde(default)]
        slope_x_deg: f64,
        /// Slope along y (degrees).
        #[serde(default)]
        slope_y_deg: f64,
    },
    /// A plane falling along +x at `slope_deg` down to `x_break`, flat beyond: a slope that runs
    /// out onto a horizontal floor at elevation 0.
    SlopeToFlat {
        /// Slope (degrees).
        slope_deg: f64,
        /// Where the slope meets the floor (m).
        x_break: f64,
    },
    /// A base plane with Gaussian bumps z = height exp(−r²/(2 radius²)).
    Bumps {
        /// z_b at x = y = 0 (m).
        #[serde(default)]
        elevation: f64,
        /// Slope of the base plane along x (degrees).
        #[serde(default)]
        slope_x_deg: f64,
        /// The bumps.
        bumps: Vec<Bump>,
    },
    /// A DEM (ESRI ASCII grid or GeoTIFF), path relative to the scene file, optionally cropped to
    /// columns [i0, i1) and rows [j0, j1), counted from the south-west corner (`crop`), or to
    /// the cells that a bounding box in the DEM's coordinates touches (`bbox`, widened by
    /// `buffer` on every side), then optionally resampled (`cellsize`).
    Dem {
        /// The `.asc` file, or a `.tif` / `.tiff` (GeoTIFF) one.
        path: PathBuf,
        /// [i0, i1, j0, j1]: columns and rows from the south-west corner.
        #[serde(default)]
        crop: Option<[usize; 4]>,
        /// [x_min, y_min, x_max, y_max] (m, the DEM's coordinates): the crop as a bounding box,
        /// widened to whole cells (instead of `crop`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        bbox: Option<[f64; 4]>,
        /// A margin (m, ≥ 0) that widens `bbox` on every side before it is widened to whole
        /// cells: [x_min − buffer, y_min − buffer, x_max + buffer, y_max + buffer], clamped to
        /// the DEM; only with `bbox`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        buffer: Option<f64>,
        /// Resample the (cropped) DEM to cells of this size (m): bilinear, NODATA-aware
        /// ([`crate::io::raster::Raster::resample`]); rasters on the DEM's grid (releases,
        /// erodible depths) are resampled alike. Without it a DEM of non-square cells is
        /// resampled to square ones of the smaller side.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        #[schemars(extend("x-valid" = talus_kernel::limits::DX.valid))]
        cellsize: Option<f64>,
        /// What NODATA cells inside the grid are (default: an error).
        #[serde(default)]
        nodata: Nodata,
        /// The coordinate system of an ESRI ASCII DEM, a `.prj` file (WKT) whose text every
        /// output raster gets beside it; default: the DEM's path with `.prj`, if that file
        /// exists. A GeoTIFF DEM carries its own (GeoKeys), and its outputs are GeoTIFFs.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        prj: Option<PathBuf>,
    },
}

/// What a DEM's NODATA cells inside the grid become.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum Nodata {
    /// NODATA inside the grid is an error (crop it away).
    #[default]
    Reject,
    /// Solid rock: the cells are the kernel's solid cells, walls a flow meets and is reflected
    /// by (see solid cells in `talus_kernel::fv::ops`). Releases skip them, their bed is the
    /// highest valid elevation (for the outputs: the step never reads it), and the output
    /// rasters write them as NODATA.
    Wall,
}

/// One Gaussian bump.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Bump {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Height (m).
    pub height: f64,
    /// Standard deviation (m).
    pub radius: f64,
}

/// A scene's bed on its grid: size, georeference, elevations and solid cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Bed {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Lower-left corner and cell size along x.
    pub georef: Georef,
    /// Cell size along y (m).
    pub dy: f64,
    /// z_b (m), row-major from the south.
    pub zb: Vec<f64>,
    /// The solid cells (a DEM's NODATA with `nodata = "wall"`), row-major from the south.
    pub solid: Vec<bool>,
    /// A DEM's own grid before it was cropped and resampled (columns, rows, georeference): the
    /// grid a release or erodible raster of the DEM must be on.
    pub source: Option<(usize, usize, Georef)>,
}

impl Terrain {
    /// A raster on the DEM's grid (the DEM itself, a release or erodible raster) cropped and
    /// resampled as the scene says (`crop` or `bbox`, then `cellsize`); other terrains leave
    /// it as it is.
    pub(super) fn prepare(&self, r: Raster) -> Result<Raster, Keyed> {
        let Terrain::Dem {
            crop,
            bbox,
            buffer,
            cellsize,
            ..
        } = self
        else {
            return Ok(r);
        };
        if let (Some(w), None) = (buffer, bbox) {
            return Err(Keyed::input(format!(
                "invalid [terrain] buffer = {w}: it widens bbox, which is not given (valid: a \
                 finite buffer >= 0 m, with bbox)"
            )));
        }
        let mut r = r;
        match (crop, bbox) {
            (Some(_), Some(_)) => {
                return Err(Keyed::input(
                    "invalid [terrain]: give crop (indices) or bbox (coordinates), not both",
                ));
            }
            (Some([i0, i1, j0, j1]), None) => r = r.crop((*i0, *i1), (*j0, *j1))?,
            (None, Some([x0, y0, x1, y1])) => {
                let g = r.georef;
                let col = |x: f64| ((x - g.xll) / g.cellsize).clamp(0.0, r.ncols as f64);
                let row = |y: f64| ((y - g.yll) / g.dy).clamp(0.0, r.nrows as f64);
                if !(x0 < x1 && y0 < y1) {
                    return Err(Keyed::input(format!(
                        "invalid bbox [{x0}, {y0}, {x1}, {y1}] (valid: x_min < x_max, y_min < y_max)"
                    )));
                }
                let w = match buffer {
                    None => 0.0,
                    Some(w) if w.is_finite() && *w >= 0.0 => *w,
                    Some(w) => return Err(invalid("buffer", *w, "a finite buffer >= 0 m")),
                };
                let (x0, y0, x1, y1) = (x0 - w, y0 - w, x1 + w, y1 + w);
                let (i0, i1) = (col(x0).floor() as usize, col(x1).ceil() as usize);
                let (j0, j1) = (row(y0).floor() as usize, row(y1).ceil() as usize);
                r = r.crop((i0, i1), (j0, j1))?;
            }
            (None, None) => {}
        }
        if let Some(c) = cellsize {
            limits::DX.check("cellsize", *c)?;
        }
        Ok(r.square_cells(*cellsize)?)
    }

    /// The bed on the grid `grid` (a DEM brings its own grid), paths against `base`.
    pub(super) fn bed(&self, grid: &GridSpec, base: &Path) -> Result<Bed, Keyed> {
        if let Terrain::Dem { path, nodata, .. } = self {
            let p = base.join(path);
            let raw = Raster::read(&p)?;
            let source = Some((raw.ncols, raw.nrows, raw.georef));
            let mut r = self.prepare(raw)?;
            let solid: Vec<bool> = r.data.iter().map(|v| !v.is_finite()).collect();
            if let Some(k) = solid.iter().position(|&s| s) {
                match nodata {
                    Nodata::Reject => {
                        return Err(Keyed::input(format!(
                            "{}: NODATA at column {}, row {} inside the grid (crop it away, or \
                             set terrain.nodata = \"wall\")",
                            p.display(),
                            k % r.ncols,
                            k / r.ncols
                        )));
                    }
                    Nodata::Wall => {
                        let top = r
                            .data
                            .iter()
                            .copied()
                            .filter(|v| v.is_finite())
                            .fold(f64::NEG_INFINITY, f64::max);
                        if !top.is_finite() {
                            return Err(Keyed::input(format!(
                                "{}: the grid holds no valid elevation",
                                p.display()
                            )));
                        }
                        for (z, s) in r.data.iter_mut().zip(&solid) {
                            if *s {
                                *z = top;
                            }
                        }
                    }
                }
            }
            let dy = r.georef.dy;
            return Ok(Bed {
                nx: r.ncols,
                ny: r.nrows,
                georef: r.georef,
                dy,
                zb: r.data,
                solid,
                source,
            });
        }
        let g = grid;
        let n = g.cells()?;
        limits::DX.check("dx", g.dx)?;
        let dy = g.dy.unwrap_or(g.dx);
        limits::DX.check("dy", dy)?;
        let georef = Georef {
            xll: g.x0,
            yll: g.y0,
            cellsize: g.dx,
            dy,
        };
        let mut zb = Vec::with_capacity(n);
        for j in 0..g.ny {
            for i in 0..g.nx {
                let x = g.x0 + (i as f64 + 0.5) * g.dx;
                let y = g.y0 + (j as f64 + 0.5) * dy;
                zb.push(self.at(x, y)?);
            }
        }
        Ok(Bed {
            nx: g.nx,
            ny: g.ny,
            georef,
            dy,
            zb,
            solid: vec![false; n],
            source: None,
        })
    }

    /// z_b of an analytic terrain at (x, y) (m).
    pub(super) fn at(&self, x: f64, y: f64) -> Result<f64, Keyed> {
        let slope = |deg: f64, name: &'static str| -> Result<f64, Keyed> {
            if deg.is_finite() && deg.abs() < 89.0 {
                Ok((deg * DEG).tan())
            } else {
                Err(invalid(name, deg, "-89 < slope < 89 degrees"))
            }
        };
        Ok(match self {
            Terrain::Flat { elevation } => *elevation,
            Terrain::Plane {
                elevation,
                slope_x_deg,
                slope_y_deg,
            } => {
                elevation
                    - slope(*slope_x_deg, "slope_x_deg")? * x
                    - slope(*slope_y_deg, "slope_y_deg")? * y
            }
            Terrain::SlopeToFlat { slope_deg, x_break } => {
                if !x_break.is_finite() {
                    return Err(invalid("x_break", *x_break, "a finite position (m)"));
                }
                (x_break - x).max(0.0) * slope(*slope_deg, "slope_deg")?
            }
            Terrain::Bumps {
                elevation,
                slope_x_deg,
                bumps,
            } => {
                let mut z = elevation - slope(*slope_x_deg, "slope_x_deg")? * x;
                for b in bumps {
                    for (key, v) in [("bumps.x", b.x), ("bumps.y", b.y)] {
                        if !v.is_finite() {
                            return Err(invalid(key, v, "a finite position (m)"));
                        }
                    }
                    z += talus_kernel::bed::Bump::new(b.x, b.y, b.height, b.radius)?.at(x, y);
                }
                z
            }
            Terrain::Dem { .. } => {
                return Err(Keyed::input(
                    "bed_at: a DEM terrain has no analytic bed".to_string(),
                ));
            }
        })
    }
}
