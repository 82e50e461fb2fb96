//! GeoTIFF (`.tif`, `.tiff`): single-band DEMs and release rasters in, the run's rasters out,
//! through the pure-Rust `tiff` crate.
//!
//! Read: one band of 8-, 16-, 32- or 64-bit integers or 32- or 64-bit floats, in strips or
//! tiles, uncompressed, LZW or Deflate; values equal to the `GDAL_NODATA` tag (42113; rounded to
//! 32 bits for 32-bit floats, as GDAL compares them) and NaN become NaN. The georeference is ModelPixelScale (33550) with ModelTiepoint (33922), or a
//! ModelTransformation (34264) without rotation or shear, north up; GTRasterTypeGeoKey (1025)
//! says whether a tiepoint is a pixel's corner (PixelIsArea, the default) or its centre
//! (PixelIsPoint). The coordinate system is kept as the file has it: the GeoKeyDirectory
//! (34735), GeoDoubleParams (34736) and GeoAsciiParams (34737), verbatim ([`GeoKeys`]).
//!
//! Written: 64-bit floats (the model's own numbers, so a `.tif` holds the values the `.asc` and
//! `final.csv` print, bit for bit), Deflate-compressed, one strip per megabyte, NODATA −9999 in
//! `GDAL_NODATA`, the raster's own pixel scale and tiepoint, and the input's GeoKeys.

use super::input;
use super::raster::{Georef, Raster};
use crate::failure::Failure;
use std::io::Cursor;
use std::path::Path;
use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::encoder::{Compression, DeflateLevel, TiffEncoder, colortype::Gray64Float};
use tiff::tags::Tag;

/// The GeoKey that says what a raster coordinate refers to (GeoTIFF 1.1, 6.3.1.2).
const GT_RASTER_TYPE: u16 = 1025;
/// GTRasterTypeGeoKey: a tiepoint is the centre of its pixel.
const PIXEL_IS_POINT: u16 = 2;

/// The largest image read (bytes of decoded samples): [`input::MAX_CELLS`] cells of 8 bytes.
const MAX_IMAGE_BYTES: usize = input::MAX_CELLS * 8;

/// A GeoTIFF's coordinate system as its three GeoKey tags hold it, verbatim: written into every
/// output `.tif` as read. Empty vectors and string: the file had none.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GeoKeys {
    /// GeoKeyDirectoryTag (34735): the header (version 1, revision, minor revision, key count)
    /// and four shorts per key (id, tag location, count, value or offset).
    pub directory: Vec<u16>,
    /// GeoDoubleParamsTag (34736): the keys' double values.
    pub doubles: Vec<f64>,
    /// GeoAsciiParamsTag (34737): the keys' strings, each ending in `|`.
    pub ascii: String,
}

impl GeoKeys {
    /// The inline value of the key `id` in the directory, if it has one.
    fn short(&self, id: u16) -> Option<u16> {
        let n = usize::from(*self.directory.get(3)?);
        self.directory
            .get(4..4 + 4 * n)?
            .chunks_exact(4)
            .find(|k| k[0] == id && k[1] == 0)
            .map(|k| k[3])
    }

    /// Whether raster coordinates refer to pixel centres (GTRasterTypeGeoKey = PixelIsPoint).
    pub fn pixel_is_point(&self) -> bool {
        self.short(GT_RASTER_TYPE) == Some(PIXEL_IS_POINT)
    }
}

/// A failure of the `tiff` crate on the file `name`, as a bad input.
fn bad(name: &str, e: impl std::fmt::Display) -> Failure {
    Failure::input(format!("{name}: not a GeoTIFF Talus reads: {e}"))
}

/// Reads the GeoTIFF at `path`: the raster (rows from the south, NaN for NODATA) and its
/// coordinate system.
pub fn read(path: &Path) -> Result<(Raster, GeoKeys), Failure> {
    let bytes = input::read_bytes(path, "raster", input::MAX_DATA_BYTES)?;
    parse(&bytes, &path.display().to_string())
}

/// Reads only the coordinate system of the GeoTIFF at `path` (the tags, not the image).
pub fn read_keys(path: &Path) -> Result<GeoKeys, Failure> {
    let name = path.display().to_string();
    let file = std::fs::File::open(path)
        .map_err(|e| Failure::input(format!("cannot read {name}: {e}")))?;
    let mut d = Decoder::new(std::io::BufReader::new(file)).map_err(|e| bad(&name, e))?;
    geokeys(&mut d, &name)
}

/// The three GeoKey tags of the current image.
fn geokeys<R: std::io::Read + std::io::Seek>(
    d: &mut Decoder<R>,
    name: &str,
) -> Result<GeoKeys, Failure> {
    let directory = match d.find_tag(Tag::GeoKeyDirectoryTag) {
        Ok(Some(v)) => v.into_u16_vec().map_err(|e| bad(name, e))?,
        Ok(None) => Vec::new(),
        Err(e) => return Err(bad(name, e)),
    };
    let doubles = match d.find_tag(Tag::GeoDoubleParamsTag) {
        Ok(Some(v)) => v.into_f64_vec().map_err(|e| bad(name, e))?,
        Ok(None) => Vec::new(),
        Err(e) => return Err(bad(name, e)),
    };
    let ascii = match d.find_tag(Tag::GeoAsciiParamsTag) {
        Ok(Some(v)) => v.into_string().map_err(|e| bad(name, e))?,
        Ok(None) => String::new(),
        Err(e) => return Err(bad(name, e)),
    };
    if !directory.is_empty() {
        let n = directory.get(3).map_or(0, |&n| usize::from(n));
        if directory.len() < 4 + 4 * n {
            return Err(Failure::input(format!(
                "{name}: the GeoKeyDirectory holds {} shorts for {n} keys (valid: 4 + 4 per key)",
                directory.len()
            )));
        }
    }
    Ok(GeoKeys {
        directory,
        doubles,
        ascii,
    })
}

/// A tag's list of doubles, `None` if absent.
fn doubles<R: std::io::Read + std::io::Seek>(
    d: &mut Decoder<R>,
    tag: Tag,
    name: &str,
) -> Result<Option<Vec<f64>>, Failure> {
    match d.find_tag(tag) {
        Ok(Some(v)) => v.into_f64_vec().map(Some).map_err(|e| bad(name, e)),
        Ok(None) => Ok(None),
        Err(e) => Err(bad(name, e)),
    }
}

/// Parses a GeoTIFF held in memory; `name` names it in error messages.
pub fn parse(bytes: &[u8], name: &str) -> Result<(Raster, GeoKeys), Failure> {
    let mut limits = Limits::default();
    limits.decoding_buffer_size = MAX_IMAGE_BYTES;
    let mut d = Decoder::new(Cursor::new(bytes))
        .map_err(|e| bad(name, e))?
        .with_limits(limits);
    let (w, h) = d.dimensions().map_err(|e| bad(name, e))?;
    let (ncols, nrows) = input::cells(name, f64::from(w), f64::from(h))?;
    match d.colortype().map_err(|e| bad(name, e))? {
        tiff::ColorType::Gray(_) => {}
        other => {
            let what = match other.num_samples() {
                1 => format!("{other:?} pixels, not values"),
                n => format!("{n} bands ({other:?} pixels)"),
            };
            return Err(Failure::input(format!(
                "{name}: holds {what}; Talus reads a single band of values (take one out \
                 first, e.g. gdal_translate -b 1)"
            )));
        }
    }
    let keys = geokeys(&mut d, name)?;
    let mut nodata = match d.find_tag(Tag::GdalNodata) {
        Ok(Some(v)) => {
            let text = v.into_string().map_err(|e| bad(name, e))?;
            let t = text.trim();
            Some(t.parse::<f64>().map_err(|e| {
                Failure::input(format!("{name}: GDAL_NODATA {t:?}: {e} (valid: a number)"))
            })?)
        }
        Ok(None) => None,
        Err(e) => return Err(bad(name, e)),
    };
    // The upper-left corner of the upper-left pixel and the cell sizes (m).
    let scale = doubles(&mut d, Tag::ModelPixelScaleTag, name)?;
    let tie = doubles(&mut d, Tag::ModelTiepointTag, name)?;
    let matrix = doubles(&mut d, Tag::ModelTransformationTag, name)?;
    let (x_ul, y_ul, dx, dy) = match (scale, tie, matrix) {
        (Some(s), Some(t), _) if s.len() >= 2 && t.len() >= 6 => {
            if t.len() > 6 {
                return Err(Failure::input(format!(
                    "{name}: {} tiepoints with a pixel scale; Talus reads one tiepoint \
                     (a regular grid)",
                    t.len() / 6
                )));
            }
            let (dx, dy) = (s[0], s[1]);
            (t[3] - t[0] * dx, t[4] + t[1] * dy, dx, dy)
        }
        (_, _, Some(m)) if m.len() == 16 => {
            if m[1] != 0.0 || m[4] != 0.0 {
                return Err(Failure::input(format!(
                    "{name}: the ModelTransformation rotates or shears the grid (terms {}, {}); \
                     Talus reads north-up grids (warp it first, e.g. gdalwarp)",
                    m[1], m[4]
                )));
            }
            (m[3], m[7], m[0], -m[5])
        }
        _ => {
            return Err(Failure::input(format!(
                "{name}: no georeference (valid: ModelPixelScale with one ModelTiepoint, or a \
                 ModelTransformation)"
            )));
        }
    };
    if !(dx.is_finite() && dx > 0.0 && dy.is_finite() && dy > 0.0) {
        return Err(Failure::input(format!(
            "{name}: pixel size {dx} x {dy} m (valid: both > 0, x growing east and y falling \
             down the rows: a north-up grid)"
        )));
    }
    let (x_ul, y_ul) = if keys.pixel_is_point() {
        (x_ul - 0.5 * dx, y_ul + 0.5 * dy)
    } else {
        (x_ul, y_ul)
    };
    if !(x_ul.is_finite() && y_ul.is_finite()) {
        return Err(Failure::input(format!(
            "{name}: origin ({x_ul}, {y_ul}) (valid: finite coordinates)"
        )));
    }
    let mut image = DecodingResult::F64(Vec::new());
    d.read_image_to_buffer(&mut image)
        .map_err(|e| bad(name, e))?;
    let values: Vec<f64> = match image {
        DecodingResult::U8(v) => v.into_iter().map(f64::from).collect(),
        DecodingResult::I8(v) => v.into_iter().map(f64::from).collect(),
        DecodingResult::U16(v) => v.into_iter().map(f64::from).collect(),
        DecodingResult::I16(v) => v.into_iter().map(f64::from).collect(),
        DecodingResult::U32(v) => v.into_iter().map(f64::from).collect(),
        DecodingResult::I32(v) => v.into_iter().map(f64::from).collect(),
        DecodingResult::F32(v) => {
            // GDAL compares a 32-bit band with its NODATA rounded to 32 bits.
            nodata = nodata.map(|n| f64::from(n as f32));
            v.into_iter().map(f64::from).collect()
        }
        DecodingResult::F64(v) => v,
        other => {
            return Err(Failure::input(format!(
                "{name}: samples of a type Talus does not read ({}; valid: 8-, 16-, 32-bit \
                 integers, 32- or 64-bit floats)",
                match other {
                    DecodingResult::F16(_) => "16-bit floats",
                    _ => "64-bit integers",
                }
            )));
        }
    };
    if values.len() != ncols * nrows {
        return Err(Failure::input(format!(
            "{name}: {} samples for {ncols} x {nrows} pixels (valid: one band)",
            values.len()
        )));
    }
    // File rows run north to south; flip to south first.
    let mut data = Vec::with_capacity(values.len());
    for r in (0..nrows).rev() {
        data.extend(
            values[r * ncols..(r + 1) * ncols]
                .iter()
                .map(|&v| if Some(v) == nodata { f64::NAN } else { v }),
        );
    }
    Ok((
        Raster {
            ncols,
            nrows,
            georef: Georef {
                xll: x_ul,
                yll: y_ul - nrows as f64 * dy,
                cellsize: dx,
                dy,
            },
            data,
        },
        keys,
    ))
}

/// The raster as a GeoTIFF: 64-bit floats, Deflate, NODATA (NaN) −9999, its own pixel scale and
/// tiepoint (a pixel's corner, or its centre where `keys` say PixelIsPoint) and `keys` as given.
pub fn encode(r: &Raster, keys: &GeoKeys) -> Result<Vec<u8>, Failure> {
    let fail = |e: tiff::TiffError| Failure::io(format!("cannot encode a GeoTIFF: {e}"));
    let (w, h) = (
        u32::try_from(r.ncols).map_err(|e| Failure::io(format!("{} columns: {e}", r.ncols)))?,
        u32::try_from(r.nrows).map_err(|e| Failure::io(format!("{} rows: {e}", r.nrows)))?,
    );
    let g = &r.georef;
    let top = g.yll + r.nrows as f64 * g.dy;
    let (x_tie, y_tie) = if keys.pixel_is_point() {
        (g.xll + 0.5 * g.cellsize, top - 0.5 * g.dy)
    } else {
        (g.xll, top)
    };
    let mut north_first = Vec::with_capacity(r.data.len());
    for row in (0..r.nrows).rev() {
        north_first.extend(
            r.data[row * r.ncols..(row + 1) * r.ncols]
                .iter()
                .map(|&v| if v.is_finite() { v } else { -9999.0 }),
        );
    }
    let mut out = Cursor::new(Vec::new());
    {
        let mut tiff = TiffEncoder::new(&mut out)
            .map_err(fail)?
            .with_compression(Compression::Deflate(DeflateLevel::Balanced));
        let mut image = tiff.new_image::<Gray64Float>(w, h).map_err(fail)?;
        let e = image.encoder();
        e.write_tag(Tag::ModelPixelScaleTag, &[g.cellsize, g.dy, 0.0][..])
            .map_err(fail)?;
        e.write_tag(
            Tag::ModelTiepointTag,
            &[0.0, 0.0, 0.0, x_tie, y_tie, 0.0][..],
        )
        .map_err(fail)?;
        if !keys.directory.is_empty() {
            e.write_tag(Tag::GeoKeyDirectoryTag, &keys.directory[..])
                .map_err(fail)?;
        }
        if !keys.doubles.is_empty() {
            e.write_tag(Tag::GeoDoubleParamsTag, &keys.doubles[..])
                .map_err(fail)?;
        }
        if !keys.ascii.is_empty() {
            e.write_tag(Tag::GeoAsciiParamsTag, keys.ascii.as_str())
                .map_err(fail)?;
        }
        e.write_tag(Tag::GdalNodata, "-9999").map_err(fail)?;
        image.write_data(&north_first).map_err(fail)?;
    }
    Ok(out.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MGI / Austria Lambert (EPSG 31287) as GDAL writes its keys: projected, metres, area.
    fn keys() -> GeoKeys {
        GeoKeys {
            directory: vec![
                1, 1, 0, 4, 1024, 0, 1, 1, 1025, 0, 1, 1, 1026, 34737, 25, 0, 3072, 0, 1, 31287,
            ],
            doubles: Vec::new(),
            ascii: "MGI / Austria Lambert|".to_string(),
        }
    }

    fn raster(dx: f64, dy: f64) -> Raster {
        let (ncols, nrows) = (5, 3);
        let data = (0..ncols * nrows)
            .map(|k| {
                if k == 7 {
                    f64::NAN
                } else {
                    0.1 * k as f64 + 1e-13
                }
            })
            .collect();
        Raster {
            ncols,
            nrows,
            georef: Georef {
                xll: 176_973.437_998_359_2,
                yll: 376_237.836_376_162_94,
                cellsize: dx,
                dy,
            },
            data,
        }
    }

    fn same(a: &Raster, b: &Raster) {
        assert_eq!((a.ncols, a.nrows, a.georef), (b.ncols, b.nrows, b.georef));
        for (x, y) in a.data.iter().zip(&b.data) {
            assert!(
                x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                "{x} {y}"
            );
        }
    }

    #[test]
    fn a_written_geotiff_reads_back_bit_for_bit_with_its_keys() {
        for (dx, dy) in [(4.997688906601, 4.997688906601), (2.0, 3.5)] {
            let r = raster(dx, dy);
            let bytes = encode(&r, &keys()).expect("encode");
            let (back, k) = parse(&bytes, "t.tif").expect("parse");
            same(&back, &r);
            assert_eq!(k, keys());
        }
        // A file without GeoKeys writes none and reads none back.
        let bytes = encode(&raster(1.0, 1.0), &GeoKeys::default()).expect("encode");
        assert_eq!(parse(&bytes, "t.tif").expect("parse").1, GeoKeys::default());
    }

    #[test]
    fn pixel_is_point_tiepoints_are_pixel_centres() {
        // Key 1025 = 2: the tiepoint written is the centre of the upper-left pixel, and reading
        // it back gives the same corner; the raw tag says so.
        let mut k = keys();
        k.directory[11] = PIXEL_IS_POINT;
        let r = raster(2.0, 3.0);
        let bytes = encode(&r, &k).expect("encode");
        let (back, _) = parse(&bytes, "t.tif").expect("parse");
        same(&back, &r);
        let mut d = Decoder::new(Cursor::new(&bytes)).expect("decoder");
        let tie = doubles(&mut d, Tag::ModelTiepointTag, "t")
            .expect("tag")
            .expect("present");
        assert_eq!(tie[3], r.georef.xll + 1.0);
        assert_eq!(tie[4], r.georef.yll + 3.0 * 3.0 - 1.5);
    }

    #[test]
    fn what_talus_cannot_read_is_named() {
        let name = "x.tif";
        let e = parse(b"not a tiff", name).expect_err("garbage");
        assert!(e.message.starts_with("x.tif:"), "{}", e.message);
        // Three bands.
        let mut out = Cursor::new(Vec::new());
        TiffEncoder::new(&mut out)
            .expect("encoder")
            .write_image::<tiff::encoder::colortype::RGB8>(2, 2, &[0u8; 12])
            .expect("rgb");
        let e = parse(out.get_ref(), name).expect_err("rgb");
        assert!(
            e.message.contains("holds 3 bands (RGB(8) pixels)")
                && e.message.contains("single band"),
            "{}",
            e.message
        );
        // One band without a georeference.
        let mut out = Cursor::new(Vec::new());
        TiffEncoder::new(&mut out)
            .expect("encoder")
            .write_image::<Gray64Float>(2, 2, &[0.0; 4])
            .expect("gray");
        let e = parse(out.get_ref(), name).expect_err("no georef");
        assert!(e.message.contains("no georeference"), "{}", e.message);
        // A rotated grid.
        let mut out = Cursor::new(Vec::new());
        {
            let mut t = TiffEncoder::new(&mut out).expect("encoder");
            let mut img = t.new_image::<Gray64Float>(2, 2).expect("image");
            let m = [
                1.0, 0.5, 0.0, 10.0, 0.5, -1.0, 0.0, 20.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
            ];
            img.encoder()
                .write_tag(Tag::ModelTransformationTag, &m[..])
                .expect("tag");
            img.write_data(&[0.0; 4]).expect("data");
        }
        let e = parse(out.get_ref(), name).expect_err("rotated");
        assert!(e.message.contains("rotates or shears"), "{}", e.message);
    }
}
