//! ESRI ASCII grids (`.asc`): the DEMs and release rasters Talus reads, and the depth maps it
//! writes so that QGIS opens them on the input's coordinates.
//!
//! The format is six header lines (`ncols`, `nrows`, `xllcorner` or `xllcenter`, `yllcorner` or
//! `yllcenter`, `cellsize`, optional `NODATA_value`) and `nrows` rows of `ncols` numbers, the first
//! row the northernmost. Talus's grids count rows from the south (j = 0 at the lower edge); the
//! conversion is here and nowhere else.

use crate::failure::Failure;
use std::fmt::Write as _;
use std::path::Path;

/// Georeferencing of a grid: lower-left corner and square cell size (m), in the CRS of the input.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Georef {
    /// x of the lower-left corner of the lower-left cell (m).
    pub xll: f64,
    /// y of the lower-left corner (m).
    pub yll: f64,
    /// Cell size (m).
    pub cellsize: f64,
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
        let mut header = std::collections::HashMap::new();
        while let Some(&w) = words.peek() {
            if w.parse::<f64>().is_ok() {
                break;
            }
            let key = w.to_ascii_lowercase();
            words.next();
            let value = words
                .next()
                .ok_or_else(|| bad(format!("header key {key} has no value")))?
                .parse::<f64>()
                .map_err(|e| bad(format!("header {key}: {e}")))?;
            header.insert(key, value);
        }
        let get = |k: &str| header.get(k).copied();
        let ncols = get("ncols").ok_or_else(|| bad("no ncols".into()))?;
        let nrows = get("nrows").ok_or_else(|| bad("no nrows".into()))?;
        let cellsize = get("cellsize").ok_or_else(|| bad("no cellsize".into()))?;
        if !(ncols >= 1.0 && nrows >= 1.0 && ncols.fract() == 0.0 && nrows.fract() == 0.0) {
            return Err(bad(format!(
                "ncols {ncols}, nrows {nrows}: positive integers"
            )));
        }
        if !(cellsize.is_finite() && cellsize > 0.0) {
            return Err(bad(format!("cellsize {cellsize}: > 0")));
        }
        let (ncols, nrows) = (ncols as usize, nrows as usize);
        let half = cellsize / 2.0;
        let xll = match (get("xllcorner"), get("xllcenter")) {
            (Some(x), _) => x,
            (None, Some(x)) => x - half,
            _ => return Err(bad("no xllcorner or xllcenter".into())),
        };
        let yll = match (get("yllcorner"), get("yllcenter")) {
            (Some(y), _) => y,
            (None, Some(y)) => y - half,
            _ => return Err(bad("no yllcorner or yllcenter".into())),
        };
        let nodata = get("nodata_value");
        let mut values = Vec::with_capacity(ncols * nrows);
        for w in words {
            let v: f64 = w.parse().map_err(|e| bad(format!("value {:?}: {e}", w)))?;
            values.push(if Some(v) == nodata { f64::NAN } else { v });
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
            georef: Georef { xll, yll, cellsize },
            data,
        })
    }

    /// Reads and parses a file.
    pub fn read(path: &Path) -> Result<Raster, Failure> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::input(format!("cannot read {}: {e}", path.display())))?;
        Raster::parse(&text, &path.display().to_string())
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
        let c = self.georef.cellsize;
        Ok(Raster {
            ncols: i1 - i0,
            nrows: j1 - j0,
            georef: Georef {
                xll: self.georef.xll + i0 as f64 * c,
                yll: self.georef.yll + j0 as f64 * c,
                cellsize: c,
            },
            data,
        })
    }

    /// Renders as ESRI ASCII (NaN as NODATA −9999), north row first.
    pub fn to_asc(&self) -> String {
        let g = &self.georef;
        let mut s = String::with_capacity(self.data.len() * 10 + 200);
        let _ = writeln!(s, "ncols        {}", self.ncols);
        let _ = writeln!(s, "nrows        {}", self.nrows);
        let _ = writeln!(s, "xllcorner    {}", g.xll);
        let _ = writeln!(s, "yllcorner    {}", g.yll);
        let _ = writeln!(s, "cellsize     {}", g.cellsize);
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
                cellsize: 1.0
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
