//! What `summary.json` states beyond the run's own numbers (`[summary]`): the thresholds of the
//! hazard map's areas and the depth that delimits the run-out
//! ([`crate::simulate::runout`]).

use super::{Keyed, invalid};
use serde::{Deserialize, Serialize};

/// Most thresholds per field.
pub const MAX_THRESHOLDS: usize = 32;

/// The thresholds of the affected areas in `summary.json` (`area_above`): for each, the area of
/// the cells whose peak exceeded it. The defaults are the values hazard maps use: impact
/// pressures of 1 kPa (AvaFrame's run-out threshold), 3 and 30 kPa (the Swiss blue and red
/// zones for avalanches) and 10 kPa (the Austrian red zone); depths of 0.1, 0.5 and 1 m;
/// speeds of 1, 5 and 10 m/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SummarySpec {
    /// Peak-depth thresholds (m), increasing, > 0.
    #[serde(default = "depths")]
    pub depth_thresholds: Vec<f64>,
    /// Peak-speed thresholds (m/s), increasing, > 0.
    #[serde(default = "speeds")]
    pub speed_thresholds: Vec<f64>,
    /// Peak impact-pressure thresholds (kPa), increasing, > 0.
    #[serde(default = "pressures")]
    pub pressure_thresholds_kpa: Vec<f64>,
    /// The peak depth (m) above which a cell counts as reached for the run-out; default: the
    /// summary's `extent_threshold` (min(1 cm, 1 % of the maximum depth), at least h_dry).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runout_depth: Option<f64>,
}

fn depths() -> Vec<f64> {
    vec![0.1, 0.5, 1.0]
}
fn speeds() -> Vec<f64> {
    vec![1.0, 5.0, 10.0]
}
fn pressures() -> Vec<f64> {
    vec![1.0, 3.0, 10.0, 30.0]
}

impl Default for SummarySpec {
    fn default() -> Self {
        SummarySpec {
            depth_thresholds: depths(),
            speed_thresholds: speeds(),
            pressure_thresholds_kpa: pressures(),
            runout_depth: None,
        }
    }
}

impl SummarySpec {
    /// Checks every threshold: finite, > 0, increasing, at most [`MAX_THRESHOLDS`] a field.
    pub(super) fn validate(&self) -> Result<(), Keyed> {
        for (name, list) in [
            ("summary.depth_thresholds", &self.depth_thresholds),
            ("summary.speed_thresholds", &self.speed_thresholds),
            (
                "summary.pressure_thresholds_kpa",
                &self.pressure_thresholds_kpa,
            ),
        ] {
            if list.len() > MAX_THRESHOLDS {
                return Err(invalid(
                    name,
                    list.len() as f64,
                    "at most 32 thresholds (count given)",
                ));
            }
            let mut last = 0.0_f64;
            for &v in list {
                if !(v.is_finite() && v > last) {
                    return Err(invalid(name, v, "finite, > 0 and increasing"));
                }
                last = v;
            }
        }
        if let Some(d) = self.runout_depth
            && !(d.is_finite() && d > 0.0)
        {
            return Err(invalid("summary.runout_depth", d, "a depth > 0 m"));
        }
        Ok(())
    }
}
