//! Files in and out: atomic writes and CSV tables, ESRI ASCII and GeoTIFF rasters, the embedded laboratory
//! data, figures (charts and the font) and PNG depth maps. Below everything but
//! [`crate::failure`]: nothing here knows a scene, a run or a report.

pub mod data;
pub mod geotiff;
pub mod input;
pub mod maps;
pub mod output;
pub mod plot;
pub mod raster;
pub mod raster_file;
