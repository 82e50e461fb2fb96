//! A raster file of either format: read as a GeoTIFF or an ESRI ASCII grid by its extension, and
//! written in the format the terrain's coordinate system ([`Crs`]) came in, carrying it, so that
//! QGIS opens every output on the input's coordinates. Above both formats ([`super::raster`],
//! [`super::geotiff`]), which know nothing of each other.

use super::geotiff::{self, GeoKeys};
use super::input;
use super::raster::Raster;
use crate::failure::Failure;
use std::path::Path;

/// The coordinate system of a terrain, carried to every output raster; its kind also chooses
/// the format the rasters are written in ([`raster_files`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Crs {
    /// WKT, from a `.prj` (an ESRI ASCII DEM's): the outputs are `.asc`, each with this `.prj`.
    Wkt(String),
    /// The GeoKeys of a GeoTIFF DEM (possibly none): the outputs are `.tif` with these keys.
    GeoKeys(GeoKeys),
}

/// The file(s) that hold the raster `r` named `stem`, as (name, bytes): with a GeoTIFF's
/// [`Crs::GeoKeys`] `stem.tif` carrying them; else `stem.asc`, followed by `stem.prj` with the
/// WKT where there is one.
pub fn raster_files(
    stem: &str,
    r: &Raster,
    crs: Option<&Crs>,
) -> Result<Vec<(String, Vec<u8>)>, Failure> {
    Ok(match crs {
        Some(Crs::GeoKeys(keys)) => vec![(format!("{stem}.tif"), geotiff::encode(r, keys)?)],
        Some(Crs::Wkt(wkt)) => vec![
            (format!("{stem}.asc"), r.to_asc().into_bytes()),
            (format!("{stem}.prj"), wkt.clone().into_bytes()),
        ],
        None => vec![(format!("{stem}.asc"), r.to_asc().into_bytes())],
    })
}

/// Whether `path` names a GeoTIFF (`.tif` or `.tiff`, any case).
pub fn is_geotiff(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("tif") || e.eq_ignore_ascii_case("tiff"))
}

impl Raster {
    /// Reads a raster file: a GeoTIFF ([`is_geotiff`]: `.tif`, `.tiff`), else ESRI ASCII.
    pub fn read(path: &Path) -> Result<Raster, Failure> {
        if is_geotiff(path) {
            return Ok(geotiff::read(path)?.0);
        }
        let text = input::read_text(path, "raster", input::MAX_DATA_BYTES)?;
        Raster::parse(&text, &path.display().to_string())
    }
}
