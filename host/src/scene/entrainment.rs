//! A scene's erodible bed (`[entrainment]`): the growth rate E_s of the volume-growth law
//! dh/dt = E_s h |u| (`talus_kernel::fv::entrain`) and the erodible depth, uniform or a raster.
//!
//! ```toml
//! [entrainment]
//! rate = 0.005           # E_s (1/m)
//! depth = 2.0            # erodible depth everywhere (m); or
//! raster = "erodible.asc" # erodible depths on the terrain's grid (NODATA, < 0: none)
//! ```

use super::Keyed;
use super::release::Site;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use talus_kernel::limits;

/// The erodible bed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EntrainmentSpec {
    /// E_s (1/m).
    #[schemars(extend("x-valid" = talus_kernel::limits::ENTRAINMENT_RATE.valid))]
    pub rate: f64,
    /// A uniform erodible depth (m).
    #[serde(default)]
    #[schemars(extend("x-valid" = talus_kernel::limits::ERODIBLE.valid))]
    pub depth: Option<f64>,
    /// Erodible depths on the terrain's grid, an ESRI ASCII or GeoTIFF raster (m).
    #[serde(default)]
    pub raster: Option<PathBuf>,
}

impl EntrainmentSpec {
    /// The erodible depth of every cell (m, row-major), each checked.
    pub(super) fn depths(&self, site: &Site<'_>) -> Result<Vec<f64>, Keyed> {
        limits::ENTRAINMENT_RATE.check("rate", self.rate)?;
        let n = site.bed.nx * site.bed.ny;
        let depths = match (self.depth, &self.raster) {
            (Some(d), None) => vec![limits::ERODIBLE.check("depth", d)?; n],
            (None, Some(path)) => {
                let r = site.raster(path, "erodible")?;
                r.data
                    .iter()
                    .map(|&v| if v.is_finite() && v > 0.0 { v } else { 0.0 })
                    .collect()
            }
            _ => {
                return Err(Keyed::input(
                    "invalid [entrainment]: give exactly one of depth (m) or raster (a file)",
                ));
            }
        };
        for &d in &depths {
            limits::ERODIBLE.check("erodible depth", d)?;
        }
        Ok(depths)
    }
}
