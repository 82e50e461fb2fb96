//! The flowing material of a scene (`[material]`) and the kernel's physics it makes: the one
//! place where a material's keys become an earth-pressure law and a friction law.

use crate::fv::any::{AnyEarth, AnyFriction};
use serde::{Deserialize, Serialize};
use talus_kernel::fv::{ConstantK, Coulomb, Granular, MuI, Physics, Voellmy};
use talus_kernel::{Error, Real, limits};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The angle `deg` (degrees, as the scene's `*_deg` key `key` gives it) in radians, if `range`
/// (radians) holds it; else the error names `key` with the value in degrees, as written.
pub fn degrees(range: &limits::Range, key: &'static str, deg: f64) -> Result<f64, Error> {
    let rad = deg * DEG;
    if range.contains(rad) {
        Ok(rad)
    } else {
        Err(Error::invalid(key, deg, range.valid))
    }
}

/// The flowing material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Material {
    /// Water: K = 1, no bed friction.
    Water {
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        #[schemars(extend("x-valid" = talus_kernel::limits::G.valid))]
        g: f64,
        /// Bulk density ρ (kg/m³): the impact and basal pressures in Pa.
        #[serde(default = "water_density")]
        #[schemars(extend("x-valid" = talus_kernel::limits::DENSITY.valid))]
        density: f64,
    },
    /// A dry granular material: K active/passive from φ_int and φ_bed (eq. 41), Coulomb friction
    /// with φ_bed.
    Granular {
        /// Internal friction angle (degrees).
        phi_int_deg: f64,
        /// Bed friction angle (degrees), ≤ φ_int.
        #[schemars(extend("x-valid" = talus_kernel::limits::PHI_BED_TEXT))]
        phi_bed_deg: f64,
        /// Regularisation of the active/passive switch (m/s).
        #[serde(default)]
        #[schemars(extend("x-valid" = talus_kernel::limits::K_DELTA.valid))]
        k_delta: Option<f64>,
        /// Speed below which K relaxes to its at-rest value (m/s).
        #[serde(default)]
        #[schemars(extend("x-valid" = talus_kernel::limits::K_REST_SPEED.valid))]
        k_rest_speed: Option<f64>,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        #[schemars(extend("x-valid" = talus_kernel::limits::G.valid))]
        g: f64,
        /// Bulk density ρ (kg/m³): the impact and basal pressures in Pa.
        #[serde(default = "default_density")]
        #[schemars(extend("x-valid" = talus_kernel::limits::DENSITY.valid))]
        density: f64,
    },
    /// A fixed K with Coulomb friction (K = 1: the isotropic model of Mangeney et al. 2000).
    Coulomb {
        /// Earth pressure coefficient.
        #[schemars(extend("x-valid" = talus_kernel::limits::K.valid))]
        k: f64,
        /// Bed friction angle (degrees).
        #[schemars(extend("x-valid" = talus_kernel::limits::PHI_BED_TEXT))]
        phi_bed_deg: f64,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        #[schemars(extend("x-valid" = talus_kernel::limits::G.valid))]
        g: f64,
        /// Bulk density ρ (kg/m³): the impact and basal pressures in Pa.
        #[serde(default = "default_density")]
        #[schemars(extend("x-valid" = talus_kernel::limits::DENSITY.valid))]
        density: f64,
    },
    /// Voellmy friction μ σ + τ_y/ρ + g |u|²/ξ with a fixed K (K = 1: isotropic, as RAMMS and
    /// AvaFrame): the avalanche and debris-flow practitioners' law.
    Voellmy {
        /// Dry-Coulomb coefficient μ (–).
        #[schemars(extend("x-valid" = talus_kernel::limits::MU.valid))]
        mu: f64,
        /// Turbulence coefficient ξ (m/s²).
        #[schemars(extend("x-valid" = talus_kernel::limits::XI.valid))]
        xi: f64,
        /// Yield stress τ_y (Pa); 0 (the default): plain Voellmy.
        #[serde(default)]
        #[schemars(extend("x-valid" = talus_kernel::limits::YIELD_STRESS.valid))]
        yield_stress: f64,
        /// Bulk density ρ (kg/m³) that turns the yield stress into τ_y/ρ.
        #[serde(default = "default_density")]
        #[schemars(extend("x-valid" = talus_kernel::limits::DENSITY.valid))]
        density: f64,
        /// Earth pressure coefficient (–).
        #[serde(default = "one")]
        #[schemars(extend("x-valid" = talus_kernel::limits::K.valid))]
        k: f64,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        #[schemars(extend("x-valid" = talus_kernel::limits::G.valid))]
        g: f64,
    },
    /// Pouliquen & Forterre's depth-averaged μ(h, Fr) with a fixed K.
    MuI {
        /// μ1 = tan δ1 (–), the friction of thick slow layers.
        mu1: f64,
        /// μ2 = tan δ2 (–), the friction of thin fast layers, > μ1.
        #[schemars(extend("x-valid" = talus_kernel::limits::MU2_TEXT))]
        mu2: f64,
        /// β (–) of the flow rule Fr = β h / h_stop.
        #[schemars(extend("x-valid" = talus_kernel::limits::BETA.valid))]
        beta: f64,
        /// Depth scale L of h_stop (m).
        #[schemars(extend("x-valid" = talus_kernel::limits::MU_I_L.valid))]
        l: f64,
        /// Earth pressure coefficient (–).
        #[serde(default = "one")]
        #[schemars(extend("x-valid" = talus_kernel::limits::K.valid))]
        k: f64,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        #[schemars(extend("x-valid" = talus_kernel::limits::G.valid))]
        g: f64,
        /// Bulk density ρ (kg/m³): the impact and basal pressures in Pa.
        #[serde(default = "default_density")]
        #[schemars(extend("x-valid" = talus_kernel::limits::DENSITY.valid))]
        density: f64,
    },
    /// A fixed K without friction.
    ConstantK {
        /// Earth pressure coefficient.
        #[schemars(extend("x-valid" = talus_kernel::limits::K.valid))]
        k: f64,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        #[schemars(extend("x-valid" = talus_kernel::limits::G.valid))]
        g: f64,
        /// Bulk density ρ (kg/m³): the impact and basal pressures in Pa.
        #[serde(default = "default_density")]
        #[schemars(extend("x-valid" = talus_kernel::limits::DENSITY.valid))]
        density: f64,
    },
}

fn default_g() -> f64 {
    talus_kernel::flow::G
}

fn default_density() -> f64 {
    2000.0
}

fn water_density() -> f64 {
    1000.0
}

fn one() -> f64 {
    1.0
}

impl Material {
    /// Gravity (m/s²).
    pub fn g(&self) -> f64 {
        match *self {
            Material::Water { g, .. }
            | Material::Granular { g, .. }
            | Material::Coulomb { g, .. }
            | Material::Voellmy { g, .. }
            | Material::MuI { g, .. }
            | Material::ConstantK { g, .. } => g,
        }
    }

    /// Bulk density ρ (kg/m³): 1000 for water, 2000 by default for the others.
    pub fn density(&self) -> f64 {
        match *self {
            Material::Water { density, .. }
            | Material::Granular { density, .. }
            | Material::Coulomb { density, .. }
            | Material::Voellmy { density, .. }
            | Material::MuI { density, .. }
            | Material::ConstantK { density, .. } => density,
        }
    }

    /// The physics of the material with the dry depth `h_dry` (m), in the scalar `T`: angles
    /// converted from degrees in f64, then rounded to `T`, so that a kernel run in f32 and the
    /// host's f64 get the same material.
    pub fn physics<T: Real>(
        &self,
        h_dry: f64,
    ) -> Result<Physics<T, AnyEarth<T>, AnyFriction<T>>, Error> {
        let f = T::from_f64;
        limits::DENSITY.check("density", self.density())?;
        let earth = match *self {
            Material::Water { .. } => AnyEarth::Water,
            Material::Granular {
                phi_int_deg,
                phi_bed_deg,
                k_delta,
                k_rest_speed,
                ..
            } => {
                degrees(&limits::PHI_INT, "phi_int_deg", phi_int_deg)?;
                degrees(&limits::PHI, "phi_bed_deg", phi_bed_deg)?;
                if phi_bed_deg > phi_int_deg {
                    return Err(Error::invalid(
                        "phi_bed_deg",
                        phi_bed_deg,
                        "0 <= phi_bed_deg <= phi_int_deg (a bed rougher than the internal \
                         friction angle has no real K, eq. 41)",
                    ));
                }
                let mut e = Granular::from_angles(f(phi_int_deg * DEG), f(phi_bed_deg * DEG))?;
                if let Some(d) = k_delta {
                    e = e.with_delta(f(d))?;
                }
                if let Some(r) = k_rest_speed {
                    e = e.with_rest_speed(f(r))?;
                }
                AnyEarth::Granular(e)
            }
            Material::Coulomb { k, .. }
            | Material::Voellmy { k, .. }
            | Material::MuI { k, .. }
            | Material::ConstantK { k, .. } => AnyEarth::Constant(ConstantK::new(f(k))?),
        };
        Physics::new(f(self.g()), earth, self.friction()?, f(h_dry))
    }

    /// The friction law of the material, in the scalar `T` (coefficients computed in f64,
    /// then rounded), each key checked against its range in [`limits`].
    pub fn friction<T: Real>(&self) -> Result<AnyFriction<T>, Error> {
        let f = T::from_f64;
        let coulomb = |phi_bed_deg: f64| -> Result<AnyFriction<T>, Error> {
            degrees(&limits::PHI, "phi_bed_deg", phi_bed_deg)?;
            Ok(AnyFriction::Coulomb(Coulomb::new(f(
                (phi_bed_deg * DEG).tan()
            ))?))
        };
        match *self {
            Material::Water { .. } | Material::ConstantK { .. } => Ok(AnyFriction::None),
            Material::Granular { phi_bed_deg, .. } | Material::Coulomb { phi_bed_deg, .. } => {
                coulomb(phi_bed_deg)
            }
            Material::Voellmy {
                mu,
                xi,
                yield_stress,
                density,
                ..
            } => {
                limits::YIELD_STRESS.check("yield_stress", yield_stress)?;
                limits::DENSITY.check("density", density)?;
                let v = Voellmy::new(f(mu), f(xi))?.with_yield(f(yield_stress / density))?;
                Ok(AnyFriction::Voellmy(v))
            }
            Material::MuI {
                mu1, mu2, beta, l, ..
            } => Ok(AnyFriction::MuI(MuI::new(f(mu1), f(mu2), f(beta), f(l))?)),
        }
    }
}
