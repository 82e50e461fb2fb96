//! The boundaries of a scene (`[boundaries]`) and the kernel's boundary conditions they make.

use serde::{Deserialize, Serialize};
use talus_kernel::fv::{Bc, Boundaries, Hydrograph};
use talus_kernel::{Error, Real};

/// A boundary condition as written in a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum BcSpec {
    /// `"wall"` or `"open"`.
    Named(BcName),
    /// `{ inflow = [[t, q, h], ...] }`: discharge per unit width q (m²/s) and depth h (m) at
    /// times t (s).
    Inflow {
        /// The hydrograph points.
        inflow: Vec<[f64; 3]>,
    },
}

/// A named boundary condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BcName {
    /// Reflecting wall.
    Wall,
    /// Transmissive.
    Open,
}

impl Default for BcSpec {
    fn default() -> Self {
        BcSpec::Named(BcName::Wall)
    }
}

/// The four boundaries; walls by default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// x = x0.
    #[serde(default)]
    pub west: BcSpec,
    /// x = x0 + nx dx.
    #[serde(default)]
    pub east: BcSpec,
    /// y = y0.
    #[serde(default)]
    pub south: BcSpec,
    /// y = y0 + ny dy.
    #[serde(default)]
    pub north: BcSpec,
}

impl BcSpec {
    /// The kernel's condition in the scalar `T`.
    pub fn bc<T: Real>(&self) -> Result<Bc<T>, Error> {
        Ok(match self {
            BcSpec::Named(BcName::Wall) => Bc::Wall,
            BcSpec::Named(BcName::Open) => Bc::Open,
            BcSpec::Inflow { inflow } => {
                let points: Vec<[T; 3]> = inflow.iter().map(|p| p.map(T::from_f64)).collect();
                Bc::Inflow(Hydrograph::new(&points)?)
            }
        })
    }
}

impl BoundarySpec {
    /// The kernel's four conditions in the scalar `T`.
    pub fn boundaries<T: Real>(&self) -> Result<Boundaries<T>, Error> {
        Ok(Boundaries {
            west: self.west.bc()?,
            east: self.east.bc()?,
            south: self.south.bc()?,
            north: self.north.bc()?,
        })
    }
}
