//! The valid range of every parameter, in one place.
//!
//! Each range is a [`Range`]: the constructors of the validated types check their inputs against
//! these constants, the errors quote their text, and tests read them instead of repeating the
//! numbers. The bounds are chosen so that every validated problem can be computed in `f32` without
//! overflow or underflow: for example q ≥ 1e-6 m²/s, K ≤ 1e4 and g ≥ 0.01 m/s² keep the critical
//! depth (q²/(K g))^(1/3) above 2e-5 m.

use crate::{Error, Real};

/// An interval of valid values with the words that describe it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub lo: f64,
    /// Whether `lo` itself is valid.
    pub lo_inclusive: bool,
    /// Upper bound.
    pub hi: f64,
    /// Whether `hi` itself is valid.
    pub hi_inclusive: bool,
    /// The range in words and symbols, as error messages print it.
    pub valid: &'static str,
}

impl Range {
    /// `true` if `value`, compared in the scalar `T` (bounds rounded to `T`), is inside.
    pub fn contains<T: Real>(&self, value: T) -> bool {
        let v = value.to_f64();
        let lo = T::from_f64(self.lo).to_f64();
        let hi = T::from_f64(self.hi).to_f64();
        let above = if self.lo_inclusive { v >= lo } else { v > lo };
        let below = if self.hi_inclusive { v <= hi } else { v < hi };
        v.is_finite() && above && below
    }

    /// `value` if it is inside, else [`Error::InvalidParameter`] naming `name`.
    pub fn check<T: Real>(&self, name: &'static str, value: T) -> Result<T, Error> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(Error::invalid(name, value.to_f64(), self.valid))
        }
    }

    /// A count `value` if it is inside (compared exactly: counts below 2⁵³), else
    /// [`Error::InvalidParameter`] naming `name`.
    pub fn check_count(&self, name: &'static str, value: usize) -> Result<usize, Error> {
        let v = value as f64;
        let above = if self.lo_inclusive {
            v >= self.lo
        } else {
            v > self.lo
        };
        let below = if self.hi_inclusive {
            v <= self.hi
        } else {
            v < self.hi
        };
        if above && below {
            Ok(value)
        } else {
            Err(Error::invalid(name, v, self.valid))
        }
    }
}

const fn closed(lo: f64, hi: f64, valid: &'static str) -> Range {
    Range {
        lo,
        lo_inclusive: true,
        hi,
        hi_inclusive: true,
        valid,
    }
}

const fn open_closed(lo: f64, hi: f64, valid: &'static str) -> Range {
    Range {
        lo,
        lo_inclusive: false,
        hi,
        hi_inclusive: true,
        valid,
    }
}

const fn open(lo: f64, hi: f64, valid: &'static str) -> Range {
    Range {
        lo,
        lo_inclusive: false,
        hi,
        hi_inclusive: false,
        valid,
    }
}

/// Earth pressure coefficient K (–); water is 1.
pub const K: Range = closed(1e-4, 1e4, "1e-4 <= K <= 1e4 (K = 1 for water)");
/// Dispersion coefficient α (–): 3 for the paper's theory, 4 for Denlinger & Iverson.
pub const ALPHA: Range = closed(
    1e-2,
    1e2,
    "0.01 <= alpha <= 100 (3: the paper's theory; 4: Denlinger & Iverson)",
);
/// Undisturbed Froude number F0 of a solitary wave (–).
pub const FROUDE: Range = open_closed(0.0, 1e3, "0 < froude <= 1e3");
/// Internal friction angle φ_int (rad).
pub const PHI_INT: Range = open(
    0.0,
    core::f64::consts::FRAC_PI_2,
    "0 < phi_int < pi/2 rad (0 to 90 degrees)",
);
/// Friction angle φ of eq. (68) (rad).
pub const PHI: Range = Range {
    lo: 0.0,
    lo_inclusive: true,
    hi: core::f64::consts::FRAC_PI_2,
    hi_inclusive: false,
    valid: "0 <= phi < pi/2 rad (0 to 90 degrees)",
};
/// Bed friction angle φ_bed (rad); the upper bound is φ_int, checked separately.
pub const PHI_BED_TEXT: &str = "0 <= phi_bed <= phi_int (a bed rougher than the internal friction angle has no real K, eq. 41)";
/// Discharge per unit width q (m²/s).
pub const Q: Range = closed(1e-6, 1e4, "1e-6 <= q <= 1e4 m^2/s");
/// Gravity g (m/s²).
pub const G: Range = closed(1e-2, 1e2, "0.01 <= g <= 100 m/s^2");
/// Amplitude a of a Gaussian bed (m); a hump problem needs a > 0 (a crest).
pub const AMPLITUDE: Range = closed(0.0, 1e4, "0 <= amplitude <= 1e4 m");
/// Width σ of a Gaussian bed (m).
pub const SIGMA: Range = closed(1e-6, 1e6, "1e-6 <= sigma <= 1e6 m");
/// Abscissa of a boundary point of the overfall, s = x/h_c (–).
pub const BC_S: Range = closed(-1e4, 1e4, "-1e4 <= s <= 1e4");
/// Depth of the boundary point of the overfall, y = h/h_c (–); also y < 1/K, checked separately.
pub const BC_Y: Range = open(
    0.0,
    1.0,
    "0 < y < 1 (the depth falls below critical towards the brink)",
);
/// First abscissa χ of a solitary-wave profile (–), measured from the crest.
pub const CHI: Range = closed(0.0, 1e6, "0 <= chi <= 1e6 (from the crest)");
/// Upstream depth h0 of a shot (m).
pub const H0: Range = open_closed(0.0, 1e6, "0 < h0 <= 1e6 m");
/// Start and end of a hump domain (m), relative to nothing: any finite abscissa up to 1e6 m.
pub const X: Range = closed(-1e6, 1e6, "-1e6 <= x <= 1e6 m");
/// Relative tolerance of Dormand-Prince: the lower bound is 4 ε of the scalar, checked separately.
pub const RTOL_MAX: f64 = 0.1;
/// Text of the relative tolerance's range.
pub const RTOL_TEXT: &str = "4 x the scalar's epsilon <= rtol <= 0.1 (f64: 8.9e-16, f32: 4.8e-7)";
/// Absolute tolerance of Dormand-Prince, in the units of the state.
pub const ATOL: Range = open_closed(0.0, f64::MAX, "a finite atol > 0");
/// RK4 step and Dormand-Prince step limits, in the units of the abscissa.
pub const STEP: Range = open_closed(0.0, f64::MAX, "a finite step > 0");
/// Collapse floor of the shooting method, as a fraction of h_c.
pub const FLOOR: Range = open(0.0, 1.0, "0 < floor < 1 (a fraction of h_c)");
/// Profile tolerance of the shooting method, as a fraction of h_c.
pub const PROFILE_TOL: Range = open_closed(0.0, 1.0, "0 < profile_tol <= 1 (a fraction of h_c)");
/// Shot budget of the shooting method.
pub const MAX_SHOTS: Range = closed(4.0, 128.0, "4 <= max_shots <= 128");

/// tan φ_bed of Coulomb bed friction (–): φ_bed from 0 to about 89.4°.
pub const TAN_PHI: Range = closed(0.0, 1e2, "0 <= tan(phi_bed) <= 100");
/// Dry-Coulomb coefficient μ of Voellmy friction and μ1, μ2 of μ(I) (–). Avalanche practice
/// (RAMMS, AvaFrame) uses 0.15-0.4 for Voellmy's μ, granular laboratory flows 0.3-0.7 for μ(I).
pub const MU: Range = closed(0.0, 1e1, "0 <= mu <= 10");
/// Voellmy's turbulence coefficient ξ (m/s²); practice: 100-1000 for debris flows, 1000-3000
/// for snow avalanches.
pub const XI: Range = closed(1e1, 1e5, "10 <= xi <= 100000 m/s^2");
/// A yield stress per unit density τ_y/ρ (m²/s²): up to 1e3, 2 MPa at 2000 kg/m³.
pub const YIELD: Range = closed(0.0, 1e3, "0 <= yield_stress / density <= 1000 m^2/s^2");
/// A yield stress τ_y (Pa), as a scene gives it.
pub const YIELD_STRESS: Range = closed(0.0, 1e7, "0 <= yield_stress <= 1e7 Pa");
/// μ(I)'s μ2 against its μ1.
pub const MU2_TEXT: &str = "mu1 < mu2 <= 10 (mu2 = tan(delta2) above mu1 = tan(delta1))";
/// μ(I)'s β (–): 0.136 for Pouliquen's glass beads.
pub const BETA: Range = open_closed(0.0, 1e1, "0 < beta <= 10");
/// μ(I)'s depth scale L (m): of the order of the grain size (0.65 mm for 0.5 mm glass beads).
pub const MU_I_L: Range = open_closed(0.0, 1e3, "0 < l <= 1000 m");
/// Entrainment growth rate E_s (1/m) of dh/dt = E_s h |u|; DAN3D and r.avaflow back-analyses
/// give 1e-4 to 1e-2 (E_s = ln(V_final / V_initial) / path length).
pub const ENTRAINMENT_RATE: Range = closed(0.0, 1.0, "0 <= entrainment rate <= 1 1/m");
/// Erodible depth (m).
pub const ERODIBLE: Range = closed(0.0, 1e4, "0 <= erodible depth <= 1e4 m");
/// A release volume (m³): up to 1e12, a large rock avalanche times a thousand.
pub const VOLUME: Range = open_closed(0.0, 1e12, "0 < volume <= 1e12 m^3");
/// Velocity difference δ over which the active/passive switch of K is regularised (m/s). The
/// switch divides by (Δu² + δ²)^½ ([`crate::fv::Granular`]), so δ² must be a normal number of
/// every scalar the step runs in: δ = 1e-170 squares to 0 in f64, δ below 1e-19 to a subnormal
/// in f32, and δ² = 1e-8 is 43 ε of the fixed-point `Fx32`; from 1e-4 m/s the division is
/// finite for every Δu, 0 included.
pub const K_DELTA: Range = closed(1e-4, 1e2, "1e-4 <= k_delta <= 100 m/s");
/// Speed below which K relaxes to its at-rest value (m/s); 0: never.
pub const K_REST_SPEED: Range = closed(0.0, 1e2, "0 <= k_rest_speed <= 100 m/s");
/// Depth below which a cell is dry (m): it keeps its mass but carries no velocity.
pub const H_DRY: Range = open_closed(0.0, 1e-2, "0 < h_dry <= 0.01 m");
/// Courant number of the finite-volume step: positivity of the hydrostatic reconstruction needs
/// Δt (λ_x/Δx + λ_y/Δy) ≤ 1/2.
pub const CFL: Range = open_closed(0.0, 0.5, "0 < cfl <= 0.5");
/// Cell size of a grid (m).
pub const DX: Range = closed(1e-6, 1e6, "1e-6 <= dx <= 1e6 m");
/// Depth of a cell or of an inflow (m).
pub const DEPTH: Range = closed(0.0, 1e4, "0 <= h <= 1e4 m");
/// Discharge per unit width of an inflow (m²/s).
pub const DISCHARGE: Range = closed(0.0, 1e4, "0 <= q <= 1e4 m^2/s");
/// Velocity of a cell or of an inflow (m/s).
pub const SPEED: Range = closed(-1e4, 1e4, "-1e4 <= u <= 1e4 m/s");
/// Bed elevation (m).
pub const ELEVATION: Range = closed(-1e6, 1e6, "-1e6 <= z_b <= 1e6 m");
/// Time (s).
pub const TIME: Range = closed(-1e12, 1e12, "a finite time, |t| <= 1e12 s");
/// Line sweeps of one nonhydrostatic solve (–).
pub const NH_SWEEPS: Range = closed(1.0, 64.0, "1 <= nh_sweeps <= 64");
/// Surface slope |∂η/∂n| above which a front may be breaking (–, m/m; 1000: never).
pub const BREAK_SLOPE: Range = open_closed(0.0, 1e3, "0 < nh_break_slope <= 1000 (1000: never)");
/// Bore Froude number above which a steep front breaks (–; 1000: never).
pub const BREAK_FROUDE: Range = closed(1.0, 1e3, "1 <= nh_break_froude <= 1000 (1000: never)");
/// Density of the flowing material (kg/m³), which turns stresses per unit density into Pa.
pub const DENSITY: Range = closed(1.0, 1e5, "1 <= density <= 1e5 kg/m^3");
/// Output points of a steady profile (–).
pub const POINTS: Range = closed(2.0, 1e6, "2 <= points <= 1000000");
/// End of a solitary wave's profile, χ = x/x0 from the crest (eq. 66, –).
pub const CHI_MAX: Range = open_closed(0.0, 1e3, "0 < chi-max <= 1e3");
/// Horizon of a station's forecast (s).
pub const HORIZON: Range = open_closed(0.0, 1e6, "0 < horizon <= 1e6 s");
/// The period of a wave maker (s).
pub const PERIOD: Range = open_closed(0.0, 1e6, "0 < period <= 1e6 s");
/// The time a wave maker takes to reach its amplitude (s).
pub const RAMP: Range = closed(0.0, 1e6, "0 <= ramp <= 1e6 s");
/// Step budget of a station's advance and forecast (–).
pub const FORECAST_STEPS: Range = closed(1.0, 1e7, "1 <= max_steps <= 1e7");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_compared_in_the_scalar() {
        // 0.1 is not exact in f32; the f32 value nearest to it is inside [.., 0.1].
        let r = closed(0.0, 0.1, "x");
        assert!(r.contains(0.1_f32));
        assert!(r.contains(0.1_f64));
        assert!(!r.contains(0.1000001_f64));
        assert!(!r.contains(f64::NAN));
        assert!(!open(0.0, 1.0, "x").contains(1.0_f32));
        assert!(matches!(
            K.check("k", 0.0_f64),
            Err(Error::InvalidParameter { name: "k", .. })
        ));
    }

    #[test]
    fn counts_are_compared_exactly() {
        assert_eq!(NH_SWEEPS.check_count("nh_sweeps", 64), Ok(64));
        assert!(NH_SWEEPS.check_count("nh_sweeps", 65).is_err());
        assert!(NH_SWEEPS.check_count("nh_sweeps", 0).is_err());
        assert!(POINTS.check_count("points", 1).is_err());
        assert!(open(0.0, 3.0, "x").check_count("n", 3).is_err());
        assert_eq!(open(0.0, 3.0, "x").check_count("n", 2), Ok(2));
    }
}
