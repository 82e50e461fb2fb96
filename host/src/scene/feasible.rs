//! Whether a scene's run can reach `t_end` within its step budget `run.max_steps`, decided
//! before it starts, so that a run that cannot is refused at once with the numbers instead of
//! spending its budget first.
//!
//! Two bounds are exact: every step is at most `dt_max` long, and every record time (each
//! `probe_interval`) ends a step, so a run needs at least t_end / dt_max steps and at least
//! t_end / probe_interval. The third is an estimate: the time step of the initial state,
//! cfl · min(Δx, Δy) / s with s the fastest signal speed |u| + (K g h)^½ of a wet cell (K the
//! earth pressure coefficient at rest) or of an inflow point (q/h + (g h)^½). A run is refused
//! where any of the three exceeds [`MARGIN`] times the budget: a budget chosen to stop a run
//! early (to look at it, or to resume it with `talus run --resume DIR --max-steps N`) is kept,
//! while a t_end that no budget reaches (dt_max = 1e-300, cfl = 1e-12) is refused. An inflow
//! discharge at a depth the step treats as dry (h ≤ h_dry) would carry nothing in, and is
//! refused as well.

use super::{BcSpec, Scene};
use crate::failure::Failure;
use crate::fv::HostGrid;
use crate::fv::any::AnyConfig;
use talus_kernel::error::Number;
use talus_kernel::fv::{EarthPressureLaw, Model};

/// How far above the budget the steps a run needs may lie before it is refused.
pub const MARGIN: f64 = 100.0;

/// Refuses (exit 2) a run of `scene` that cannot reach t_end within `run.max_steps`, starting
/// from `grid` with `model`.
pub fn check(
    scene: &Scene,
    model: &Model<AnyConfig<f64>>,
    grid: &HostGrid<f64>,
) -> Result<(), Failure> {
    let run = &scene.run;
    let budget = run.max_steps as f64;
    let t_end = run.t_end;
    let exact = [
        ("dt_max", run.dt_max, "the longest step"),
        (
            "probe_interval",
            run.probe_interval,
            "one step at least per record time",
        ),
    ];
    for (key, step, why) in exact {
        let steps = t_end / step;
        if steps > MARGIN * budget {
            return Err(Failure::input(format!(
                "invalid run.{key} in the scene: {} (valid: {key} >= t_end / ({MARGIN} \
                 max_steps) = {} s; t_end = {} s takes at least {} steps ({why}), above \
                 {MARGIN} times the step budget max_steps = {})",
                Number(step),
                Number(t_end / (MARGIN * budget)),
                Number(t_end),
                Number(steps),
                run.max_steps
            )));
        }
    }
    let phys = model.physics();
    let (g, h_dry) = (phys.g(), phys.h_dry());
    let k_rest = phys.earth().k(0.0, 0.0).max(0.0);
    let mut speed = 0.0_f64;
    for c in grid.cells() {
        if c.h > h_dry {
            let u = (c.hu / c.h).abs().max((c.hv / c.h).abs());
            speed = speed.max(u + (k_rest * g * c.h).sqrt());
        }
    }
    let b = &scene.boundaries;
    for (edge, bc) in [
        ("west", &b.west),
        ("east", &b.east),
        ("south", &b.south),
        ("north", &b.north),
    ] {
        if let BcSpec::Inflow { inflow } = bc {
            for &[t, q, h] in inflow {
                // A discharge at a depth the step treats as dry would carry nothing in.
                if q != 0.0 && h <= h_dry {
                    return Err(Failure::input(format!(
                        "invalid [boundaries] {edge} inflow at t = {} s in the scene: q = {} \
                         m^2/s at h = {} m (valid: h > h_dry = {} m where q != 0)",
                        Number(t),
                        Number(q),
                        Number(h),
                        Number(h_dry)
                    )));
                }
                if h > h_dry {
                    speed = speed.max(q.abs() / h + (g * h).sqrt());
                }
            }
        }
        if let BcSpec::Discharge { discharge } = bc {
            // At most the critical state's u + c = 2 (g h_c)^½ enters.
            for &[_, q] in discharge {
                speed = speed.max(2.0 * (g * (q * q / g).cbrt()).sqrt());
            }
        }
    }
    let (dx, dy) = grid.spacing();
    let cfl = scene.numerics.cfl;
    let dt = (cfl * dx.min(dy) / speed).min(run.dt_max);
    let steps = t_end / dt;
    if steps > MARGIN * budget {
        return Err(Failure::input(format!(
            "invalid run in the scene: t_end = {} s takes about {} steps of {} s (cfl = {}, \
             min(dx, dy) = {} m, fastest initial signal {} m/s), above {MARGIN} times \
             the step budget max_steps = {} (valid: a t_end, cfl, state and inflow reachable \
             within the budget; raise max_steps, or check the speeds and the cfl)",
            Number(t_end),
            Number(steps),
            Number(dt),
            Number(cfl),
            Number(dx.min(dy)),
            Number(speed),
            run.max_steps
        )));
    }
    Ok(())
}
