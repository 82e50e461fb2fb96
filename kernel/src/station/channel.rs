//! The channel below the gauge: the bed along the thalweg, uniform or resampled from a surveyed
//! long profile, and the target cell (module documentation of [`super`], "Inflow").

use crate::{Error, Real, limits};

/// The channel below the gauge: the bed along the thalweg in NX cells of size dx, the gauge at
/// x = 0 (the upstream edge of cell 0), the target cell downstream.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel<T, const NX: usize> {
    dx: T,
    zb: [T; NX],
    target: usize,
}

impl<T: Real, const NX: usize> Channel<T, NX> {
    /// Cells of size `dx` (m) with bed elevations `zb` (m) at their centres and the target at
    /// distance `target_x` (m) from the gauge (its cell: the one containing it).
    pub fn new(dx: T, zb: [T; NX], target_x: T) -> Result<Self, Error> {
        limits::DX.check("dx", dx)?;
        for &z in zb.iter() {
            limits::ELEVATION.check("zb", z)?;
        }
        let target = Self::cell_of(dx, target_x)?;
        Ok(Channel { dx, zb, target })
    }

    /// A uniform slope: z_b = −x tan θ at the cell centres, `tan_theta` ≥ 0.
    pub fn uniform(dx: T, tan_theta: T, target_x: T) -> Result<Self, Error> {
        limits::TAN_PHI.check("tan_theta", tan_theta)?;
        limits::DX.check("dx", dx)?;
        let mut zb = [T::ZERO; NX];
        let half = T::from_f64(0.5);
        let mut x = half * dx;
        for z in zb.iter_mut() {
            *z = -x * tan_theta;
            x += dx;
        }
        Self::new(dx, zb, target_x)
    }

    /// A surveyed long profile: points (x, z_b) (m) with increasing x, at least 2, x measured
    /// from the gauge (the first point is the gauge), resampled linearly to NX cells over
    /// [x_first, x_last]; the target at `target_x` on the same axis.
    pub fn from_profile(points: &[[T; 2]], target_x: T) -> Result<Self, Error> {
        let (Some(first), Some(last)) = (points.first(), points.last()) else {
            return Err(Error::Storage {
                what: "profile points",
                needed: 2,
                provided: 0,
            });
        };
        if points.len() < 2 || NX == 0 {
            return Err(Error::Storage {
                what: "profile points",
                needed: 2,
                provided: points.len(),
            });
        }
        for w in points.windows(2) {
            if let [a, b] = w
                && !(b[0] > a[0])
            {
                return Err(Error::invalid(
                    "profile_x",
                    b[0].to_f64(),
                    "increasing distances along the profile",
                ));
            }
        }
        let (x0, x1) = (first[0], last[0]);
        limits::X.check("profile_x", x0)?;
        limits::X.check("profile_x", x1)?;
        let n = T::from_f64(NX as f64);
        let dx = (x1 - x0) / n;
        let mut zb = [T::ZERO; NX];
        let mut seg = 0usize;
        let half = T::from_f64(0.5);
        for (i, z) in zb.iter_mut().enumerate() {
            let x = x0 + (T::from_f64(i as f64) + half) * dx;
            // The segment [p_seg, p_seg+1] containing x; the cursor only moves forward, so the
            // whole resampling visits each point once.
            while seg + 2 < points.len() && points.get(seg + 1).is_some_and(|p| p[0] < x) {
                seg += 1;
            }
            let (Some(a), Some(b)) = (points.get(seg), points.get(seg + 1)) else {
                break;
            };
            let s = (x - a[0]) / (b[0] - a[0]);
            *z = a[1] + s * (b[1] - a[1]);
        }
        Self::new(dx, zb, target_x - x0)
    }

    fn cell_of(dx: T, target_x: T) -> Result<usize, Error> {
        let k = (target_x / dx).to_f64();
        if !(k >= 0.0 && k < NX as f64) {
            return Err(Error::invalid(
                "target_x",
                target_x.to_f64(),
                "0 <= target_x < the channel's length (NX dx)",
            ));
        }
        Ok(k as usize)
    }

    /// The cell size (m).
    pub fn dx(&self) -> T {
        self.dx
    }

    /// The target cell.
    pub fn target(&self) -> usize {
        self.target
    }

    /// The distance of the target cell's centre from the gauge (m).
    pub fn target_x(&self) -> T {
        (T::from_f64(self.target as f64) + T::from_f64(0.5)) * self.dx
    }

    /// The bed elevations at the cell centres (m).
    pub fn bed(&self) -> &[T; NX] {
        &self.zb
    }
}
