//! The Sivakumaran et al. (1983) hump of Figure 6 (eqs. 74-75) as the firmware binaries solve it,
//! on the domain and points of `talus hump --x-start -0.5 --x-end 0.5 --points 21`: one problem
//! and one set of abscissae for `qemu_demo` and `nofpu_costs` (shared with `kernel/firmware-riscv`
//! by path, as [`super::protocol`] is).

use talus_kernel::bed::{GaussianHump, SIVAKUMARAN_AMPLITUDE, SIVAKUMARAN_SIGMA};
use talus_kernel::flow::{G, SIVAKUMARAN_Q, SteadyFlow};
use talus_kernel::steady::HumpProblem;
use talus_kernel::{Error, Real};

/// The hump's domain (m) and output points.
pub const X_START: f64 = -0.5;
/// The end of the domain (m).
pub const X_END: f64 = 0.5;
/// The output points.
pub const POINTS: usize = 21;
/// The RK4 step of a cost shot (m).
pub const RK4_STEP: f64 = 1e-3;

/// The hump problem in the scalar `T`: Sivakumaran's discharge over his bed, K = 1, α = 3.
pub fn problem<T: Real>() -> Result<HumpProblem<T, GaussianHump<T>>, Error> {
    let f = T::from_f64;
    let flow = SteadyFlow::new(f(SIVAKUMARAN_Q), f(G), T::ONE, f(3.0))?;
    let bed = GaussianHump::new(f(SIVAKUMARAN_AMPLITUDE), f(SIVAKUMARAN_SIGMA))?;
    HumpProblem::new(flow, bed, f(X_START), f(X_END))
}

/// The abscissae (m) as the host's `steady::linspace` makes them: in f64, then rounded to `T`.
pub fn abscissae<T: Real>() -> [T; POINTS] {
    let mut xs = [T::ZERO; POINTS];
    for (i, x) in xs.iter_mut().enumerate() {
        *x = T::from_f64(if i + 1 == POINTS {
            X_END
        } else {
            X_START + (X_END - X_START) * i as f64 / (POINTS - 1) as f64
        });
    }
    xs
}
