//! A small monitoring station for the link-time panic check (`bin/panic_never.rs`): the
//! kernel's station loop ([`talus_kernel::station`]) and its fault injector, in f32, with the
//! inputs the binary hides from the optimiser. `tests/tests/station.rs` runs the same station on
//! the host (`the_demo_station_warns_of_a_surge`).

use talus_kernel::Error;
use talus_kernel::fv::{
    Bc, Boundaries, ConstantK, Coulomb, Hllc, Hydrostatic, Minmod, Model, Muscl, Parts, Physics,
    Scheme,
};
use talus_kernel::station::fault::{Clock, FaultInjector, Field, Schedule, Spike};
use talus_kernel::station::{
    Channel, Forecast, Gauge, InflowForecast, Reading, Station, Thresholds, WarningLevel,
};

/// The demo's cells.
const NX: usize = 32;

/// The demo's config: HLLC, MUSCL-minmod, K = 1, Coulomb friction, hydrostatic, in f32.
type Demo = Parts<f32, Hllc, Muscl<Minmod>, ConstantK<f32>, Coulomb<f32>, Hydrostatic>;

/// The demo station: 32 cells of 25 m on a 10° slope (tan θ = 0.176 327), water-like Coulomb
/// flow (K = 1, φ_bed = 8°: tan δ = 0.140 541), hydrostatic, 8 readings of history, a gauge of
/// 10 m and 30 m/s with gaps beyond 30 s, a 120 s forecast of at most 20 000 steps following the
/// trend of the last 60 s, thresholds 0.1 / 0.5 / 1.5 m with a 60 s alarm lead, ρ = 2000 kg/m³,
/// the target 600 m below the gauge.
fn demo_station() -> Result<Station<Demo, 8, NX>, Error> {
    let channel = Channel::<f32, NX>::uniform(25.0, 0.176_327, 600.0)?;
    let model = Model::<Demo>::new(
        Scheme::new(Hllc, Muscl(Minmod), 0.45)?,
        Physics::new(9.81, ConstantK::new(1.0)?, Coulomb::new(0.140_541)?, 1e-6)?,
        Hydrostatic,
        Boundaries::all(Bc::Wall),
    );
    Station::new(
        &channel,
        model,
        Gauge::new(10.0, 30.0, 30.0)?,
        Forecast::new(120.0, 20_000, InflowForecast::Trend { window: 60.0 })?,
        Thresholds::new(0.1, 0.5, 1.5, 60.0)?,
        2000.0,
    )
}

/// A reading from (t, depth, surface velocity; NaN for none).
fn reading([t, depth, v]: [f32; 3]) -> Reading<f32> {
    let velocity = if v.is_nan() { None } else { Some(v) };
    Reading { t, depth, velocity }
}

/// The demo station fed `readings` as (t, depth, surface velocity; NaN for none): the warning
/// level after the last reading (`None` if none was accepted) or the first error.
pub fn station_demo_entry(readings: &[[f32; 3]]) -> Result<WarningLevel, Error> {
    let mut st = demo_station()?;
    for &r in readings {
        st.push(reading(r))?;
    }
    Ok(st.prediction().map_or(WarningLevel::None, |p| p.level))
}

/// The same with every kind of fault injected at `per_mille` (a NaN depth, a depth spike of
/// `spike` m, outages of 2 readings, clock glitches back and steps ahead of `jump` s), drawn
/// from `seed`: the warning level and the number of faults injected.
pub fn station_fault_demo_entry(
    readings: &[[f32; 3]],
    seed: u32,
    per_mille: u16,
    spike: f32,
    jump: f32,
) -> Result<(WarningLevel, u32), Error> {
    let rate = Schedule::Rate { per_mille };
    let mut faulty = FaultInjector::new(seed)?
        .with_not_finite(rate, Field::Depth)?
        .with_spike(rate, Spike::DepthTo(spike))?
        .with_outage(rate, 2)?
        .with_clock_back(rate, jump, Clock::Glitch)?
        .with_clock_ahead(rate, jump, Clock::Step)?;
    let mut st = demo_station()?;
    let mut faults = 0u32;
    for &r in readings {
        let out = faulty.apply(reading(r));
        faults = faults.saturating_add(u32::from(out.fault.is_some()));
        if let Some(r) = out.reading {
            st.push(r)?;
        }
    }
    Ok((
        st.prediction().map_or(WarningLevel::None, |p| p.level),
        faults,
    ))
}
