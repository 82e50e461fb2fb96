//! The numerics of a scene (`[numerics]`) and the kernel's scheme and dispersive part they
//! make: the one place where those keys become kernel values.

use crate::fv::any::{AnyDispersion, AnyRecon, AnyRiemann};
use serde::{Deserialize, Serialize};
use talus_kernel::fv::nh::{DEFAULT_BREAK_FROUDE, DEFAULT_BREAK_SLOPE};
use talus_kernel::fv::{Boussinesq, Scheme};
use talus_kernel::{Error, Real, limits};

/// The numerical scheme.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// `hll` or `hllc`.
    #[serde(default)]
    pub flux: AnyRiemann,
    /// `first-order`, `minmod`, `van-leer`, `superbee` or `generalized-minmod` (θ = 1.3; the
    /// last four are MUSCL; superbee is minmod at a shoreline).
    #[serde(default)]
    pub reconstruction: AnyRecon,
    /// Courant number, ≤ 0.5.
    #[serde(default = "default_cfl")]
    #[schemars(extend("x-valid" = talus_kernel::limits::CFL.valid))]
    pub cfl: f64,
    /// Depth below which a cell is dry (m).
    #[serde(default = "default_h_dry")]
    #[schemars(extend("x-valid" = talus_kernel::limits::H_DRY.valid))]
    pub h_dry: f64,
    /// The vertical stress: `hydrostatic` (default) or `boussinesq` (the nonhydrostatic
    /// correction of eqs. 29-32, [`talus_kernel::fv::nh`]).
    #[serde(default)]
    pub pressure: Pressure,
    /// The dispersion coefficient α of the Boussinesq correction (eq. 62; 3: the paper's theory,
    /// 4: Denlinger & Iverson), 0.01 ≤ α ≤ 100.
    #[serde(default = "default_alpha")]
    #[schemars(extend("x-valid" = talus_kernel::limits::ALPHA.valid))]
    pub alpha: f64,
    /// Line sweeps per elliptic solve, 1 ≤ nh_sweeps ≤ 64.
    #[serde(default = "default_nh_sweeps")]
    #[schemars(extend("x-valid" = talus_kernel::limits::NH_SWEEPS.valid))]
    pub nh_sweeps: u32,
    /// The correction is switched off where a cell or a neighbour is not deeper than this (m);
    /// default: at dry margins only.
    #[serde(default)]
    pub nh_off_depth: f64,
    /// ... and where the Froude number |u|/(g h)^½ exceeds this (a breaking front); default:
    /// never (1000).
    #[serde(default = "default_nh_off_froude")]
    pub nh_off_froude: f64,
    /// Wave breaking (on by default; [`talus_kernel::fv::nh::breaking`]): a front is made
    /// hydrostatic, a shock, where the surface slope |∂η/∂n| between two neighbouring cells
    /// exceeds this while the flow is compressed across it, and the bore within two depths is
    /// stronger than `nh_break_froude`. Default 0.3, between the lead wave of an undular bore at
    /// Favre's limit (0.22) and at bore Froude 1.35 (0.44); 1000: never.
    #[serde(default = "default_nh_break_slope")]
    #[schemars(extend("x-valid" = talus_kernel::limits::BREAK_SLOPE.valid))]
    pub nh_break_slope: f64,
    /// ... and where that bore's Froude number F_b, from its depth ratio r = h₂/h₁ by
    /// Rankine-Hugoniot, F_b² = r (r + 1)/2, exceeds this: weaker bores are undular (Tissier et
    /// al. 2012: 1.3, the default); 1000: never.
    #[serde(default = "default_nh_break_froude")]
    #[schemars(extend("x-valid" = talus_kernel::limits::BREAK_FROUDE.valid))]
    pub nh_break_froude: f64,
}

/// The vertical stress of a scene.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum Pressure {
    /// Hydrostatic (the shallow-water closure).
    #[default]
    Hydrostatic,
    /// With the Boussinesq-type nonhydrostatic correction.
    Boussinesq,
}

fn default_alpha() -> f64 {
    3.0
}
fn default_nh_sweeps() -> u32 {
    4
}
fn default_nh_off_froude() -> f64 {
    limits::FROUDE.hi
}
fn default_nh_break_slope() -> f64 {
    DEFAULT_BREAK_SLOPE
}
fn default_nh_break_froude() -> f64 {
    DEFAULT_BREAK_FROUDE
}

fn default_cfl() -> f64 {
    0.45
}
fn default_h_dry() -> f64 {
    1e-8
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            flux: AnyRiemann::default(),
            reconstruction: AnyRecon::default(),
            cfl: default_cfl(),
            h_dry: default_h_dry(),
            pressure: Pressure::default(),
            alpha: default_alpha(),
            nh_sweeps: default_nh_sweeps(),
            nh_off_depth: 0.0,
            nh_off_froude: default_nh_off_froude(),
            nh_break_slope: default_nh_break_slope(),
            nh_break_froude: default_nh_break_froude(),
        }
    }
}

impl Numerics {
    /// The scheme (flux, reconstruction, Courant number) in the scalar `T`.
    pub fn scheme<T: Real>(&self) -> Result<Scheme<T, AnyRiemann, AnyRecon>, Error> {
        Scheme::new(self.flux, self.reconstruction, T::from_f64(self.cfl))
    }

    /// The dispersive part in the scalar `T`: the Boussinesq correction with `pressure =
    /// "boussinesq"`, else hydrostatic. Its keys are validated whatever the pressure, so that a
    /// typo in a value never waits for the switch.
    pub fn dispersion<T: Real>(&self) -> Result<AnyDispersion<T>, Error> {
        let nh = Boussinesq::new(T::from_f64(self.alpha))?
            .with_sweeps(self.nh_sweeps)?
            .with_switch_off(
                T::from_f64(self.nh_off_depth),
                T::from_f64(self.nh_off_froude),
            )?
            .with_breaking(
                T::from_f64(self.nh_break_slope),
                T::from_f64(self.nh_break_froude),
            )?;
        Ok(match self.pressure {
            Pressure::Hydrostatic => AnyDispersion::Hydrostatic,
            Pressure::Boussinesq => AnyDispersion::Boussinesq(nh),
        })
    }
}
