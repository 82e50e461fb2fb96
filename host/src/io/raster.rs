//! Rasters: the DEMs and release rasters Talus reads and the maps it writes, their crops and
//! resampling, and the ESRI ASCII grid (`.asc`); GeoTIFFs are [`super::geotiff`], and
//! [`super::raster_file`] picks the format of a file and carries the input's coordinate system.
//!
//! The ESRI ASCII format is six header lines (`ncols`, `nrows`, `xllcorner` or `xllcenter`,
//! `yllcorner` or `yllcenter`, `cellsize` or `dx` and `dy` as GDAL writes non-square cells,
//! optional `NODATA_value`) and `nrows` rows of `ncols` numbers, the first row the northernmost.
//! Talus's grids count rows from the south (j = 0 at the lower edge); the conversion is here and
//! in [`super::geotiff`], nowhere else.

use super::input::{self, escape};
use crate::failure::Failure;
use std::fmt::Write as _;

/// Georeferencing of a grid: lower-left corner and cell sizes (m), in the CRS of the input.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Georef {
    /// x of the lower-left corner of the lower-left cell (m).
    pub xll: f64,
    /// y of the lower-left corner (m).
    pub yll: f64,
    /// Cell size along x (m).
    pub cellsize: f64,
    /// Cell size along y (m): `cellsize` for square cells.
    pub dy: f64,
}

/// A raster with rows counted from the south: `data[j * ncols + i]`, NaN where there is no data.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    /// Columns (x).
    pub ncols: usize,
    /// Rows (y).
    pub nrows: usize,
    /// Where it is.
    pub georef: Georef,
    /// Values, south row first; NaN for NODATA.
    pub data: Vec<f64>,
}

impl Raster {
    /// Parses an ESRI ASCII grid; `name` names the source in error messages.
    pub fn parse(text: &str, name: &str) -> Result<Raster, Failure> {
        let bad = |what: String| Failure::input(format!("{name}: {what}"));
        let mut words = text.split_ascii_whitespace().peekable();
        const KEYS: [&str; 10] = [
            "ncols",
            "nrows",
            "xllcorner",
            "xllcenter",
            "yllcorner",
            "yllcenter",
            "cellsize",
            "dx",
            "dy",
            "nodata_value",
        ];
        let mut header = std::collections::HashMap::new();
        while let Some(&w) = words.peek() {
            if w.parse::<f64>().is_ok() {
                break;
            }
            let key = w.to_ascii_lowercase();
            if !KEYS.contains(&key.as_str()) {
                return Err(bad(format!(
                    "unknown header key {} (valid: {})",
                    escape(w),
                    KEYS.join(", ")
                )));
            }
            words.next();
            let value = words
                .next()
                .ok_or_else(|| bad(format!("header key {} has no value", escape(&key))))?
                .parse::<f64>()
                .map_err(|e| bad(format!("header {}: {e}", escape(&key))))?;
            if header.insert(key, value).is_some() {
                return Err(bad(format!(
                    "header key {} given twice (valid: once)",
                    escape(w)
                )));
            }
        }
        let get = |k: &str| header.get(k).copied();
        let ncols = get("ncols").ok_or_else(|| bad("no ncols".into()))?;
        let nrows = get("nrows").ok_or_else(|| bad("no nrows".into()))?;
        let (dx, dy) = match (get("cellsize"), get("dx"), get("dy")) {
            (Some(c), None, None) => (c, c),
            (None, Some(dx), Some(dy)) => (dx, dy),
            _ => return Err(bad("no cellsize (or dx and dy, without cellsize)".into())),
        };
        let (ncols, nrows) = input::cells(name, ncols, nrows)?;
        for (key, c) in [("cellsize (dx)", dx), ("dy", dy)] {
            if !(c.is_finite() && c > 0.0) {
                return Err(bad(format!("{key} {c}: > 0")));
            }
        }
        let corner = |axis: &str, d: f64| -> Result<f64, Failure> {
            let (c, m) = (format!("{axis}llcorner"), format!("{axis}llcenter"));
            let v = match (get(&c), get(&m)) {
                (Some(_), Some(_)) => {
                    return Err(bad(format!("{c} and {m} both given (valid: one of them)")));
                }
                (Some(x), None) => x,
                (None, Some(x)) => x - d / 2.0,
                (None, None) => return Err(bad(format!("no {c} or {m}"))),
            };
            if !v.is_finite() {
                return Err(bad(format!(
                    "{c} {} (valid: a finite coordinate, m)",
                    talus_kernel::error::Number(v)
                )));
            }
            Ok(v)
        };
        let xll = corner("x", dx)?;
        let yll = corner("y", dy)?;
        let nodata = get("nodata_value");
        let mut values = Vec::with_capacity(ncols * nrows);
        for w in words {
            if values.len() == ncols * nrows {
                return Err(bad(format!("more than {ncols} x {nrows} values")));
            }
            let v: f64 = w
                .parse()
                .map_err(|e| bad(format!("value {}: {e}", escape(w))))?;
            if Some(v) == nodata || (v.is_nan() && nodata.is_some_and(f64::is_nan)) {
                values.push(f64::NAN);
            } else if v.is_finite() {
                values.push(v);
            } else {
                return Err(bad(format!(
                    "value {} at cell {} (valid: a finite elevation, or NODATA_value)",
                    escape(w),
                    values.len()
                )));
            }
        }
        if values.len() != ncols * nrows {
            return Err(bad(format!(
                "{} values for {ncols} x {nrows} cells",
                values.len()
            )));
        }
        // File rows run north to south; flip to south first.
        let mut data = Vec::with_capacity(values.len());
        for r in (0..nrows).rev() {
            data.extend_from_slice(&values[r * ncols..(r + 1) * ncols]);
        }
        Ok(Raster {
            ncols,
            nrows,
            georef: Georef {
                xll,
                yll,
                cellsize: dx,
                dy,
            },
            data,
        })
    }

    /// The part of the raster with columns `i0..i1` and rows `j0..j1` (south-first indices).
    pub fn crop(
        &self,
        (i0, i1): (usize, usize),
        (j0, j1): (usize, usize),
    ) -> Result<Raster, Failure> {
        if !(i0 < i1 && i1 <= self.ncols && j0 < j1 && j1 <= self.nrows) {
            return Err(Failure::input(format!(
                "invalid crop [{i0}, {i1}) x [{j0}, {j1}): the raster has {} x {} cells",
                self.ncols, self.nrows
            )));
        }
        let mut data = Vec::with_capacity((i1 - i0) * (j1 - j0));
        for j in j0..j1 {
            data.extend_from_slice(&self.data[j * self.ncols + i0..j * self.ncols + i1]);
        }
        let g = self.georef;
        Ok(Raster {
            ncols: i1 - i0,
            nrows: j1 - j0,
            georef: Georef {
                xll: g.xll + i0 as f64 * g.cellsize,
                yll: g.yll + j0 as f64 * g.dy,
                ..g
            },
            data,
        })
    }

    /// The raster on square cells: resampled to `cellsize` (m) if given, else, where dx ≠ dy, to
    /// the smaller of the two ([`Raster::resample`]); square cells (to 1e-9 relative) are kept.
    pub fn square_cells(self, cellsize: Option<f64>) -> Result<Raster, Failure> {
        let g = self.georef;
        match cellsize {
            Some(c) => self.resample(c),
            None if (g.dy - g.cellsize).abs() <= 1e-9 * g.cellsize => Ok(Raster {
                georef: Georef {
                    dy: g.cellsize,
                    ..g
                },
                ..self
            }),
            None => self.resample(g.cellsize.min(g.dy)),
        }
    }

    /// The raster resampled to square cells of `cellsize` (m) over the same extent (as many
    /// whole cells as fit from the lower-left corner), from cells of dx × dy (square or not):
    /// bilinear interpolation of the elevations at the new cell centres from the four nearest
    /// old ones, extrapolated linearly past the outer centres (so a plane stays exact
    /// everywhere), NODATA-aware (the weights of NODATA cells are dropped and the rest
    /// renormalised; NODATA where all four are).
    pub fn resample(&self, cellsize: f64) -> Result<Raster, Failure> {
        let (cx, cy) = (self.georef.cellsize, self.georef.dy);
        if !(cellsize.is_finite() && cellsize > 0.0) {
            return Err(Failure::input(format!(
                "invalid cellsize: {cellsize} (valid: a cell size > 0 m)"
            )));
        }
        let ncols = ((self.ncols as f64 * cx) / cellsize + 1e-9).floor() as usize;
        let nrows = ((self.nrows as f64 * cy) / cellsize + 1e-9).floor() as usize;
        let cells = ncols.saturating_mul(nrows);
        if ncols == 0 || nrows == 0 || cells > input::MAX_CELLS {
            return Err(Failure::input(format!(
                "invalid cellsize: {cellsize} m gives {ncols} x {nrows} cells (valid: 1 to {} cells)",
                input::MAX_CELLS
            )));
        }
        let at = |i: usize, j: usize| self.data[j * self.ncols + i];
        // The index of the lower of the two old centres that bracket u (old cells), and the
        // fraction past it: clamped to the first and last pair, so past the outer centres the
        // fraction lies outside [0, 1] and the interpolation extrapolates.
        let bracket = |u: f64, n: usize| -> (usize, f64) {
            if n < 2 {
                return (0, 0.0);
            }
            let k = (u.floor().max(0.0) as usize).min(n - 2);
            (k, u - k as f64)
        };
        let mut data = Vec::with_capacity(ncols * nrows);
        for j in 0..nrows {
            let v = ((j as f64 + 0.5) * cellsize) / cy - 0.5;
            let (j0, fy) = bracket(v, self.nrows);
            let j1 = (j0 + 1).min(self.nrows - 1);
            for i in 0..ncols {
                let u = ((i as f64 + 0.5) * cellsize) / cx - 0.5;
                let (i0, fx) = bracket(u, self.ncols);
                let i1 = (i0 + 1).min(self.ncols - 1);
                let taps = [
                    (at(i0, j0), (1.0 - fx) * (1.0 - fy)),
                    (at(i1, j0), fx * (1.0 - fy)),
                    (at(i0, j1), (1.0 - fx) * fy),
                    (at(i1, j1), fx * fy),
                ];
                let (mut sum, mut w) = (0.0, 0.0);
                let mut all = true;
                for (z, wt) in taps {
                    if z.is_finite() {
                        sum += wt * z;
                        w += wt;
                    } else {
                        all = false;
                    }
                }
                data.push(if all {
                    sum
                } else if w > 0.0 {
                    sum / w
                } else {
                    f64::NAN
                });
            }
        }
        Ok(Raster {
            ncols,
            nrows,
            georef: Georef {
                xll: self.georef.xll,
                yll: self.georef.yll,
                cellsize,
                dy: cellsize,
            },
            data,
        })
    }

    /// Renders as ESRI ASCII (NaN as NODATA −9999), north row first; non-square cells as GDAL
    /// writes them, `dx` and `dy` instead of `cellsize`.
    pub fn to_asc(&self) -> String {
        let g = &self.georef;
        let mut s = String::with_capacity(self.data.len() * 10 + 200);
        let _ = writeln!(s, "ncols        {}", self.ncols);
        let _ = writeln!(s, "nrows        {}", self.nrows);
        let _ = writeln!(s, "xllcorner    {}", g.xll);
        let _ = writeln!(s, "yllcorner    {}", g.yll);
        if g.dy == g.cellsize {
            let _ = writeln!(s, "cellsize     {}", g.cellsize);
        } else {
            let _ = writeln!(s, "dx           {}", g.cellsize);
            let _ = writeln!(s, "dy           {}", g.dy);
        }
        let _ = writeln!(s, "NODATA_value -9999");
        for r in (0..self.nrows).rev() {
            let row = &self.data[r * self.ncols..(r + 1) * self.ncols];
            let mut first = true;
            for v in row {
                if !first {
                    s.push(' ');
                }
                first = false;
                if v.is_finite() {
                    let _ = write!(s, "{v}");
                } else {
                    s.push_str("-9999");
                }
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane z = a + b x + c y sampled at cell centres, with NODATA where `hole` says.
    fn plane(
        ncols: usize,
        nrows: usize,
        cellsize: f64,
        hole: impl Fn(usize, usize) -> bool,
    ) -> Raster {
        let (xll, yll) = (1000.0, 2000.0);
        let mut data = Vec::new();
        for j in 0..nrows {
            for i in 0..ncols {
                let x = xll + (i as f64 + 0.5) * cellsize;
                let y = yll + (j as f64 + 0.5) * cellsize;
                data.push(if hole(i, j) {
                    f64::NAN
                } else {
                    500.0 - 0.3 * (x - xll) + 0.15 * (y - yll)
                });
            }
        }
        Raster {
            ncols,
            nrows,
            georef: Georef {
                xll,
                yll,
                cellsize,
                dy: cellsize,
            },
            data,
        }
    }

    #[test]
    fn resampling_to_twice_the_cell_size_and_back_keeps_a_plane_exact() {
        let r = plane(40, 30, 5.0, |_, _| false);
        let coarse = r.resample(10.0).unwrap();
        assert_eq!((coarse.ncols, coarse.nrows), (20, 15));
        // The coarse cells are the plane at their own centres...
        let exact = plane(20, 15, 10.0, |_, _| false);
        for (a, b) in coarse.data.iter().zip(&exact.data) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        // ... and back at 5 m, also past the outer centres (extrapolated), the original.
        let back = coarse.resample(5.0).unwrap();
        assert_eq!((back.ncols, back.nrows), (40, 30));
        for (a, b) in back.data.iter().zip(&r.data) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        assert_eq!(back.georef.xll, r.georef.xll);
        assert!(r.resample(0.0).is_err() && r.resample(1e6).is_err());
    }

    #[test]
    fn resampling_skips_nodata_and_keeps_it_where_nothing_is_left() {
        // A 4 x 4 block of NODATA in a plane: at 2.5 m the cells whose four taps are all in
        // the block stay NODATA; those beside it take the mean of their valid taps, within the
        // plane's change over one old cell (0.45 m/m x 5 m); farther away the plane is exact.
        let hole = |i: usize, j: usize| (10..14).contains(&i) && (10..14).contains(&j);
        let r = plane(30, 30, 5.0, hole);
        let fine = r.resample(2.5).unwrap();
        let exact = plane(60, 60, 2.5, |_, _| false);
        let (mut kept, mut nodata) = (0, 0);
        for (k, (a, b)) in fine.data.iter().zip(&exact.data).enumerate() {
            let (i, j) = ((k % 60) as f64 * 0.5, (k / 60) as f64 * 0.5);
            let near = (8.5..15.0).contains(&i) && (8.5..15.0).contains(&j);
            if a.is_nan() {
                assert!(near, "NODATA far from the hole at {k}");
                nodata += 1;
            } else {
                kept += 1;
                let bound = if near { 0.45 * 5.0 } else { 1e-9 };
                assert!((a - b).abs() <= bound, "{k}: {a} vs {b}");
            }
        }
        assert!(nodata > 0 && nodata < 8 * 8, "{nodata} NODATA cells");
        assert_eq!(kept + nodata, 3600);
    }

    /// A plane z = a + b x + c y at the centres of cells of dx × dy from (1000, 2000).
    fn plane_on(ncols: usize, nrows: usize, dx: f64, dy: f64) -> Raster {
        let mut r = plane(ncols, nrows, dx, |_, _| false);
        r.georef.dy = dy;
        for j in 0..nrows {
            for i in 0..ncols {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
                r.data[j * ncols + i] = 500.0 - 0.3 * x + 0.15 * y;
            }
        }
        r
    }

    #[test]
    fn a_plane_on_non_square_cells_becomes_the_same_plane_on_square_cells() {
        // 30 x 20 cells of 3 m x 2 m, through the ESRI ASCII text GDAL writes for them (dx, dy).
        let r = plane_on(30, 20, 3.0, 2.0);
        let text = r.to_asc();
        assert!(
            text.contains("\ndx           3\ndy           2\n"),
            "{text:.120}"
        );
        let read = Raster::parse(&text, "t").expect("dx/dy grid");
        assert_eq!(read, r);
        // Square at the smaller size (2 m: 45 x 20 cells), and at a chosen 2.5 m (36 x 16).
        for (c, n) in [(None, (45, 20)), (Some(2.5), (36, 16))] {
            let sq = read.clone().square_cells(c).expect("square");
            let size = c.unwrap_or(2.0);
            assert_eq!((sq.ncols, sq.nrows), n);
            assert_eq!((sq.georef.cellsize, sq.georef.dy), (size, size));
            assert_eq!((sq.georef.xll, sq.georef.yll), (1000.0, 2000.0));
            let exact = plane_on(n.0, n.1, size, size);
            for (a, b) in sq.data.iter().zip(&exact.data) {
                assert!((a - b).abs() < 1e-9, "{a} vs {b}");
            }
        }
        // Square cells stay as they are.
        let sq = plane_on(4, 3, 2.0, 2.0);
        assert_eq!(sq.clone().square_cells(None).expect("kept"), sq);
        // A crop of non-square cells moves the corner by whole cells of each size.
        let c = read.crop((2, 5), (3, 7)).expect("crop");
        assert_eq!((c.georef.xll, c.georef.yll), (1006.0, 2006.0));
        assert!(
            Raster::parse("ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ndx 1\n5\n", "t").is_err()
        );
    }

    #[test]
    fn round_trip_with_nodata_and_row_order() {
        let text = "ncols 3\nnrows 2\nxllcenter 10.5\nyllcenter 20.5\ncellsize 1\nNODATA_value -9999\n1 2 3\n4 -9999 6\n";
        let r = Raster::parse(text, "t").unwrap();
        assert_eq!((r.ncols, r.nrows), (3, 2));
        assert_eq!(
            r.georef,
            Georef {
                xll: 10.0,
                yll: 20.0,
                cellsize: 1.0,
                dy: 1.0
            }
        );
        // South row first: the file's last line.
        assert_eq!((r.data[0], r.data[2]), (4.0, 6.0));
        assert_eq!(r.data[3..], [1.0, 2.0, 3.0]);
        assert!(r.data[1].is_nan());
        let back = Raster::parse(&r.to_asc(), "back").unwrap();
        assert_eq!(back.georef, r.georef);
        assert_eq!(back.data[3..], r.data[3..]);
        let c = r.crop((1, 3), (1, 2)).unwrap();
        assert_eq!((c.ncols, c.nrows, c.data.clone()), (2, 1, vec![2.0, 3.0]));
        assert_eq!(c.georef.xll, 11.0);
        assert!(
            Raster::parse(
                "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n",
                "t"
            )
            .is_err()
        );
        assert!(Raster::parse("ncols 2\nnrows 1\ncellsize 1\n1 2\n", "t").is_err());
    }
}
