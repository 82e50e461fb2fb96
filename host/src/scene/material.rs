//! The flowing material of a scene (`[material]`) and the kernel's physics it makes: the one
//! place where a material's keys become an earth-pressure law and a friction law.

use crate::fv::any::{AnyEarth, AnyFriction};
use serde::{Deserialize, Serialize};
use talus_kernel::fv::{ConstantK, Coulomb, Granular, Physics};
use talus_kernel::{Error, Real, limits};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The flowing material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Material {
    /// Water: K = 1, no bed friction.
    Water {
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        g: f64,
    },
    /// A dry granular material: K active/passive from φ_int and φ_bed (eq. 41), Coulomb friction
    /// with φ_bed.
    Granular {
        /// Internal friction angle (degrees).
        phi_int_deg: f64,
        /// Bed friction angle (degrees), ≤ φ_int.
        phi_bed_deg: f64,
        /// Regularisation of the active/passive switch (m/s).
        #[serde(default)]
        k_delta: Option<f64>,
        /// Speed below which K relaxes to its at-rest value (m/s).
        #[serde(default)]
        k_rest_speed: Option<f64>,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        g: f64,
    },
    /// A fixed K with Coulomb friction (K = 1: the isotropic model of Mangeney et al. 2000).
    Coulomb {
        /// Earth pressure coefficient.
        k: f64,
        /// Bed friction angle (degrees).
        phi_bed_deg: f64,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        g: f64,
    },
    /// A fixed K without friction.
    ConstantK {
        /// Earth pressure coefficient.
        k: f64,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        g: f64,
    },
}

fn default_g() -> f64 {
    talus_kernel::flow::G
}

impl Material {
    /// Gravity (m/s²).
    pub fn g(&self) -> f64 {
        match *self {
            Material::Water { g }
            | Material::Granular { g, .. }
            | Material::Coulomb { g, .. }
            | Material::ConstantK { g, .. } => g,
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
        let h_dry = f(h_dry);
        let coulomb = |phi_bed_deg: f64| -> Result<Coulomb<T>, Error> {
            limits::PHI.check("phi_bed", phi_bed_deg * DEG)?;
            Coulomb::new(f((phi_bed_deg * DEG).tan()))
        };
        match *self {
            Material::Water { g } => Physics::new(f(g), AnyEarth::Water, AnyFriction::None, h_dry),
            Material::Granular {
                phi_int_deg,
                phi_bed_deg,
                k_delta,
                k_rest_speed,
                g,
            } => {
                let mut e = Granular::from_angles(f(phi_int_deg * DEG), f(phi_bed_deg * DEG))?;
                if let Some(d) = k_delta {
                    e = e.with_delta(f(d))?;
                }
                if let Some(r) = k_rest_speed {
                    e = e.with_rest_speed(f(r))?;
                }
                let c = coulomb(phi_bed_deg)?;
                Physics::new(f(g), AnyEarth::Granular(e), AnyFriction::Coulomb(c), h_dry)
            }
            Material::Coulomb { k, phi_bed_deg, g } => Physics::new(
                f(g),
                AnyEarth::Constant(ConstantK::new(f(k))?),
                AnyFriction::Coulomb(coulomb(phi_bed_deg)?),
                h_dry,
            ),
            Material::ConstantK { k, g } => Physics::new(
                f(g),
                AnyEarth::Constant(ConstantK::new(f(k))?),
                AnyFriction::None,
                h_dry,
            ),
        }
    }
}
