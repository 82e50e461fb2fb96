//! The memory a run needs, estimated before anything is allocated for its grid, and the limit it
//! is refused above: [`DEFAULT_LIMIT`] (8 GiB), or the size given in the environment variable
//! [`LIMIT_VAR`] (`TALUS_MEMORY_LIMIT=32G`; a number of bytes with an optional suffix `K`, `M`,
//! `G` or `T`, powers of 1024).
//!
//! The estimate is per cell, an upper bound of what lives at the run's end, when the most is
//! held: the grid (state, bed, the stage's start and rates, solid cells, erodible depths and,
//! for a Boussinesq model, the correction's fields, line rows and rates), the run's peak fields,
//! the snapshots, and the outputs rendered in memory before they are written (six rasters, their
//! text, `final.csv`).

use crate::failure::Failure;
use std::mem::size_of;
use talus_kernel::fv::Cell;
use talus_kernel::fv::nh::{LineRow, NhField};

/// The memory limit without [`LIMIT_VAR`]: 8 GiB.
pub const DEFAULT_LIMIT: u64 = 8 << 30;

/// The environment variable that sets the memory limit.
pub const LIMIT_VAR: &str = "TALUS_MEMORY_LIMIT";

/// The longest number a text output writes, with its separator (bytes): `-1.2345678901234567e-100,`.
const NUMBER_TEXT: u64 = 25;

/// What a run of a scene holds besides its cells' count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// A Boussinesq model (the correction's storage).
    pub dispersive: bool,
    /// An erodible bed.
    pub erodible: bool,
    /// The number of `run.snapshot_times`.
    pub snapshots: usize,
}

impl Plan {
    /// The bytes per cell (an upper bound).
    pub fn bytes_per_cell(&self) -> u64 {
        let f = size_of::<f64>() as u64;
        let cell = size_of::<Cell<f64>>() as u64;
        // State, stage start and rates, bed, solid flag; the build's bed and release copies
        // (bed, solid, h, hu, hv) are gone before the run, and smaller than the outputs.
        let mut grid = 3 * cell + f + 1;
        if self.erodible {
            grid += f;
        }
        if self.dispersive {
            grid += size_of::<NhField<f64>>() as u64
                + 2 * size_of::<LineRow<f64>>() as u64
                + 3 * f
                + 3 * f;
        }
        // Peak depth, speed, basal pressure, arrival.
        let peaks = 4 * f;
        // Each snapshot: depth and speed, then their two rasters and their text.
        let snapshots = self.snapshots as u64 * (2 * f + 2 * f + 2 * NUMBER_TEXT);
        // Six rasters with their text, final.csv's seven columns, the bed pressure heads.
        let outputs = 6 * (f + NUMBER_TEXT) + 7 * NUMBER_TEXT + f;
        grid + peaks + snapshots + outputs
    }

    /// The estimate for `cells` cells (bytes), saturating.
    pub fn bytes(&self, cells: usize) -> u64 {
        self.bytes_per_cell().saturating_mul(cells as u64)
    }

    /// Refuses (exit 2) a run of `cells` cells whose estimate exceeds `limit` bytes, with both.
    pub fn check(&self, cells: usize, limit: u64) -> Result<(), Failure> {
        let need = self.bytes(cells);
        if need > limit {
            return Err(Failure::input(format!(
                "invalid grid: {cells} cells need about {} ({} bytes per cell{}), above the \
                 memory limit of {} (valid: at most {} cells; raise the limit with {LIMIT_VAR}, \
                 e.g. {LIMIT_VAR}=32G)",
                human(need),
                self.bytes_per_cell(),
                if self.dispersive {
                    ", with the Boussinesq correction"
                } else {
                    ""
                },
                human(limit),
                limit / self.bytes_per_cell()
            )));
        }
        Ok(())
    }
}

/// `bytes` in GiB or MiB, to three digits.
fn human(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= (1u64 << 30) as f64 {
        format!("{:.3} GiB", b / (1u64 << 30) as f64)
    } else {
        format!("{:.3} MiB", b / (1u64 << 20) as f64)
    }
}

/// The memory limit: [`LIMIT_VAR`] if set, else [`DEFAULT_LIMIT`].
pub fn limit() -> Result<u64, Failure> {
    match std::env::var(LIMIT_VAR) {
        Ok(text) => parse_limit(&text),
        Err(std::env::VarError::NotPresent) => Ok(DEFAULT_LIMIT),
        Err(std::env::VarError::NotUnicode(v)) => Err(Failure::input(format!(
            "invalid {LIMIT_VAR}: {v:?} (valid: bytes, optionally with K, M, G or T)"
        ))),
    }
}

/// A size as [`LIMIT_VAR`] gives it: `4096`, `512M`, `32G`, `1.5T` (powers of 1024).
pub fn parse_limit(text: &str) -> Result<u64, Failure> {
    let t = text.trim();
    let bad = || {
        Failure::input(format!(
            "invalid {LIMIT_VAR}: {:?} (valid: a size >= 1 byte, as bytes or with a suffix K, M, \
             G or T, e.g. 32G)",
            crate::io::input::escape(text)
        ))
    };
    let (number, scale) = match t.char_indices().last() {
        Some((k, c)) if c.is_ascii_alphabetic() => {
            let s = match c.to_ascii_uppercase() {
                'K' => 1u64 << 10,
                'M' => 1 << 20,
                'G' => 1 << 30,
                'T' => 1 << 40,
                _ => return Err(bad()),
            };
            (&t[..k], s)
        }
        _ => (t, 1),
    };
    let v: f64 = number.trim().parse().map_err(|_| bad())?;
    let bytes = v * scale as f64;
    if !(bytes.is_finite() && bytes >= 1.0 && bytes < u64::MAX as f64) {
        return Err(bad());
    }
    Ok(bytes as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_parse_in_powers_of_1024() {
        assert_eq!(parse_limit("4096").expect("bytes"), 4096);
        assert_eq!(parse_limit("512M").expect("MiB"), 512 << 20);
        assert_eq!(parse_limit(" 32g ").expect("GiB"), 32 << 30);
        assert_eq!(parse_limit("1.5T").expect("TiB"), 3 << 39);
        for bad in ["", "G", "-1G", "0", "nan", "1e30T", "12Q", "1\u{1b}G"] {
            let e = parse_limit(bad).expect_err(bad);
            assert_eq!(e.code, 2);
            assert!(!e.message.contains('\u{1b}'), "{}", e.message);
        }
    }

    #[test]
    fn the_estimate_counts_the_grid_the_correction_and_the_snapshots() {
        let water = Plan {
            dispersive: false,
            erodible: false,
            snapshots: 0,
        };
        let nh = Plan {
            dispersive: true,
            ..water
        };
        let snaps = Plan {
            snapshots: 3,
            ..water
        };
        // The grid's state alone is three cells of three f64 and the bed.
        assert!(water.bytes_per_cell() > 3 * 24 + 8);
        assert!(nh.bytes_per_cell() > water.bytes_per_cell() + 6 * 8);
        assert_eq!(
            snaps.bytes_per_cell() - water.bytes_per_cell(),
            3 * (32 + 2 * NUMBER_TEXT)
        );
        // The limit is checked on the product, without overflow.
        assert_eq!(water.bytes(usize::MAX), u64::MAX);
        let e = water
            .check(50_000_000, DEFAULT_LIMIT)
            .expect_err("5e7 cells over 8 GiB");
        assert!(
            e.message.contains("above the memory limit of 8.000 GiB"),
            "{}",
            e.message
        );
        assert!(water.check(1_000_000, DEFAULT_LIMIT).is_ok());
    }
}
