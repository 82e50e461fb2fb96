//! The boundaries of a scene (`[boundaries]`) and the kernel's boundary conditions they make.

use serde::{Deserialize, Serialize};
use talus_kernel::fv::boundary::HYDROGRAPH_POINTS;
use talus_kernel::fv::{Bc, Boundaries, Hydrograph, Series, Wave};
use talus_kernel::{Error, Real};

/// A boundary condition as written in a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(
    untagged,
    deny_unknown_fields,
    expecting = "a boundary: \"wall\", \"open\", \"critical\", { inflow = [[t, q, h], ...] }, { discharge = [[t, q], ...] }, { level = [[t, eta], ...] } or { wave = { level, amplitude, period, ramp } } (no other keys)"
)]
pub enum BcSpec {
    /// `"wall"`, `"open"` or `"critical"`.
    Named(BcName),
    /// `{ inflow = [[t, q, h], ...] }`: discharge per unit width q (m²/s) and depth h (m) at
    /// times t (s). Both are imposed where (q, h) is supercritical; where it is subcritical the
    /// discharge is, with the depth from the flow (h is then the depth of a front arriving on a
    /// dry edge).
    Inflow {
        /// The hydrograph points.
        inflow: Vec<[f64; 3]>,
    },
    /// `{ discharge = [[t, q], ...] }`: a discharge per unit width q ≥ 0 (m²/s) into the domain
    /// at times t (s), its depth from the outgoing characteristic (critical where that would be
    /// supercritical).
    Discharge {
        /// The (t, q) points.
        discharge: Vec<[f64; 2]>,
    },
    /// `{ level = [[t, eta], ...] }`: the surface level η (m, the terrain's datum) beyond the
    /// edge at times t (s): a lake, a reservoir, a tide, a wave maker; the velocity from the
    /// outgoing characteristic, and a supercritical outflow leaves freely.
    Level {
        /// The (t, η) points.
        level: Vec<[f64; 2]>,
    },
    /// `{ wave = { level = 0.0, amplitude = 0.01, period = 2.02, ramp = 4.0 } }`: a wave maker,
    /// the surface level η = level + amplitude sin(2π t / period) beyond the edge (m, s), ramped
    /// up smoothly over `ramp` seconds; otherwise as `level`.
    Wave {
        /// The wave.
        wave: WaveSpec,
    },
}

/// A regular wave at an edge (`{ wave = { ... } }`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WaveSpec {
    /// The still level (m, the terrain's datum).
    pub level: f64,
    /// The amplitude (m).
    pub amplitude: f64,
    /// The period (s).
    pub period: f64,
    /// The time over which the wave starts (s; 0: at once).
    #[serde(default)]
    pub ramp: f64,
}

/// A named boundary condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BcName {
    /// Reflecting wall.
    Wall,
    /// Transmissive: zero-gradient outflow.
    Open,
    /// Free outflow through the critical state (a free overfall): lets a subcritical flow
    /// drain at critical depth where `open` keeps whatever level a transient leaves.
    Critical,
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
            BcSpec::Named(BcName::Critical) => Bc::Critical,
            BcSpec::Inflow { inflow } => {
                count(
                    "inflow (number of points)",
                    inflow.len(),
                    "1 to 32 points [t, q, h], at most 32",
                )?;
                let points: Vec<[T; 3]> = inflow.iter().map(|p| p.map(T::from_f64)).collect();
                Bc::Inflow(Hydrograph::new(&points)?)
            }
            BcSpec::Discharge { discharge } => {
                count(
                    "discharge (number of points)",
                    discharge.len(),
                    "1 to 32 points [t, q], at most 32",
                )?;
                let points: Vec<[T; 2]> = discharge.iter().map(|p| p.map(T::from_f64)).collect();
                Bc::Discharge(Series::discharge(&points)?)
            }
            BcSpec::Level { level } => {
                count(
                    "level (number of points)",
                    level.len(),
                    "1 to 32 points [t, eta], at most 32",
                )?;
                let points: Vec<[T; 2]> = level.iter().map(|p| p.map(T::from_f64)).collect();
                Bc::Level(Series::level(&points)?)
            }
            BcSpec::Wave { wave } => {
                let f = T::from_f64;
                Bc::Wave(Wave::new(
                    f(wave.level),
                    f(wave.amplitude),
                    f(wave.period),
                    f(wave.ramp),
                )?)
            }
        })
    }
}

/// Refuses a table of `n` points that is empty or longer than a kernel series holds
/// ([`HYDROGRAPH_POINTS`], 32).
fn count(key: &'static str, n: usize, valid: &'static str) -> Result<(), Error> {
    if n == 0 || n > HYDROGRAPH_POINTS {
        return Err(Error::invalid(key, n as f64, valid));
    }
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hydrographs_say_at_most_32_points_and_unknown_keys_are_refused() {
        let row = [0.0, 1.0, 0.5];
        let bc = |n: usize| BcSpec::Inflow {
            inflow: (0..n).map(|k| [k as f64, row[1], row[2]]).collect(),
        };
        assert!(bc(HYDROGRAPH_POINTS).bc::<f64>().is_ok());
        for n in [0, HYDROGRAPH_POINTS + 1, 1000] {
            let e =
                crate::failure::Failure::in_file(bc(n).bc::<f64>().expect_err("count"), "scene");
            assert!(
                e.message.contains(&format!(": {n} (valid: 1 to 32 points")),
                "{}",
                e.message
            );
            assert!(e.message.contains("at most 32"), "{}", e.message);
        }
        let e =
            toml::from_str::<BoundarySpec>("west = { inflow = [[0, 1, 1]], inflow_scale = 100 }")
                .expect_err("unknown key");
        assert!(e.to_string().contains("no other keys"), "{e}");
        assert!(toml::from_str::<BoundarySpec>("west = { inflow = [[0, 1, 1]] }").is_ok());
    }
}
