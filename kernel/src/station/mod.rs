//! The monitoring-station loop: gauge readings in, a routed forecast for a point downstream out.
//!
//! A debris-flow warning station measures, at a gauge section near the top of a channel, the flow
//! depth h (radar or ultrasonic level) and, where it has one, the surface velocity u_s (radar
//! Doppler). [`Station`] takes these readings one at a time, checks each, keeps a bounded history
//! of the accepted ones, routes them down the channel with the kernel's own finite-volume step
//! ([`crate::fv::Grid`], eqs. 24-26 with the closures 39-43 and, if chosen, the Boussinesq
//! correction 29-32), and predicts for a point downstream (a bridge, a village, a road) when the
//! flow arrives, how deep it gets and the peak basal pressure there, with a [`WarningLevel`].
//!
//! # Readings
//!
//! A [`Reading`] is (t, h, u_s) with u_s optional. Each is checked in this order and flagged
//! ([`ReadingFlag`]): a non-finite value, a negative depth or velocity, a value beyond the
//! gauge's range ([`Gauge`]), a time not after the last accepted reading (clock going backwards
//! or a repeated sample), then the interval since the last accepted reading. A rejected reading
//! is skipped and changes nothing: the station after it is exactly the station before it
//! (`Station: PartialEq`, derived over every field, is how the tests check it). There is
//! deliberately no rate-of-rise test: a debris-flow front raises the depth by metres within
//! seconds, and a spike filter would reject exactly the reading the station exists for. Gross
//! spikes are caught by the gauge's range.
//!
//! A reading after a longer interval than [`Gauge::max_gap`] (a telemetry outage) is flagged
//! [`ReadingFlag::Gap`] but used: across the gap the station routes the inflow of the last
//! reading before it, held (persistence, the same rule as the forecast's [`InflowForecast::Hold`]),
//! and the reading after the gap starts the record again. Skipping it would lock the station out
//! for good after any outage, since every later reading would follow the same gap.
//!
//! An interval that the step budget ([`Forecast::new`]) cannot route to its end is
//! [`ReadingFlag::TooLong`] and the reading is skipped. The first such reading changes nothing:
//! it may be a clock that jumped ahead, and the true readings after it are routed as if it had
//! not come. A second one in a row means the readings go on after a long outage: the channel
//! keeps the state it was routed to, at the time it reached, the readings before that time are
//! skipped as behind it, and the next one routes on from there. So the channel catches up, a
//! budget's worth per reading, instead of starting the same interval again at every reading,
//! which every later reading would make longer (with a budget of 200 steps the example's 70 s
//! outage would lock the station out for good).
//!
//! The readings' times are the station's clock (s), typically seconds of uptime. The channel is
//! routed on a clock of its own that starts at the latest reading (the inflow hydrograph's
//! times are seconds after it), so a step sees the same times at any time of day: in f32 a
//! clock of a year (3e7 s) resolves only 2 s, which a step of a tenth of a second could not move,
//! and the routing would stall. Only the readings' own times carry the clock's resolution, and
//! so do the arrival and peak times of a [`Prediction`] (the forecast itself is the same as
//! at any other time).
//!
//! # Inflow
//!
//! The gauge is the upstream end of the channel, an inflow boundary ([`crate::fv::Bc::Inflow`])
//! with the reading's depth h and discharge per unit width q = h u, where the depth-averaged
//! velocity is
//!
//! ```text
//! u = c_s u_s                 with a measured surface velocity (c_s: Gauge::surface_factor)
//! u = F (g h)^½               without one (F: Gauge::froude, a stated Froude number)
//! ```
//!
//! c_s = 1 is plug flow, the usual assumption for a granular or debris-flow surge; about 0.85
//! suits turbulent water. The Froude rule with F = 1 is a critical-flow rating, q = g^½ h^{3/2}:
//! the control a steep torrent's gauge section usually is. Between two accepted readings the
//! inflow is linear in time. The inflow boundary prescribes both h and q in the ghost cell: for
//! F ≥ 1 at the gauge (supercritical or critical, every wave runs downstream) that is the exact
//! boundary of the hyperbolic system; for a subcritical reading the boundary imposes the
//! discharge and takes the depth from the channel's outgoing characteristic
//! ([`crate::fv::boundary`]).
//!
//! The model is per unit width, 1-D along the thalweg ([`Channel`]: NX cells of the kernel's
//! `Grid<T, NX, 1>` between walls, the far end open), on a horizontal x axis with vertical
//! depths as everywhere in the kernel. A channel of varying width is not modelled.
//!
//! # Prediction
//!
//! On each accepted reading the station advances its channel to the reading's time (on a working
//! copy: if that fails, nothing is changed), then forecasts on the working copy again: the inflow
//! is held at the reading or extrapolated from the recent trend ([`InflowForecast`]) over a
//! bounded horizon and step budget ([`Forecast`]). Between readings the working copy equals the
//! state, so that it carries nothing from one reading to the next. At the target cell it records
//!
//! * the arrival: the first time its depth reaches [`Thresholds::arrival_depth`] (already passed
//!   if the flow is there now: the time it first reached it);
//! * the peak depth and its time;
//! * the peak basal pressure ρ (τ_zz)_b/ρ = ρ (g h + p_nh) (Pa), eq. (32) at the bed,
//!   [`crate::fv::Physics::bed_pressure`]: ρ g h for the hydrostatic model, with the
//!   nonhydrostatic part p_nh of the step's last solve for [`crate::fv::Boussinesq`]. It is the
//!   vertical normal stress of the horizontal-vertical frame; the bed-normal pressure of uniform
//!   flow on a slope θ is cos²θ of it (eq. C21), 0.97 at 10°.
//!
//! The [`WarningLevel`] follows from the arrival and the peak depth ([`Thresholds`]).
//!
//! # Faults
//!
//! [`fault::FaultInjector`] corrupts a clean stream of readings on demand (NaN values, spikes,
//! outages, clock jumps), deterministically from a seed, to test a station against the faults
//! above: `tests/tests/station.rs` checks that each injected fault gets its flag and that the
//! rejected ones change nothing.
//!
//! # Example
//!
//! A 1 km flat, frictionless channel of 200 cells with the target at 500 m; the gauge reads a
//! 1 m surge at F = 1.5 (u = 1.5 (g h)^½, given as the surface velocity with c_s = 1). The first
//! reading's forecast routes it down the dry channel: the depth of 5 cm arrives at the target
//! when the rarefaction's front of depth h_a gets there, t = x / (u0 + 2 c0 − 3 (g h_a)^½).
//!
//! ```
//! use talus_kernel::fv::{
//!     Bc, Boundaries, Frictionless, Hllc, Hydrostatic, Minmod, Model, Muscl, Physics, Scheme,
//!     Water,
//! };
//! use talus_kernel::station::{
//!     Channel, Forecast, Gauge, InflowForecast, Reading, ReadingFlag, Station, Thresholds,
//! };
//!
//! let (g, h0, ha): (f64, f64, f64) = (9.81, 1.0, 0.05);
//! let u0 = 1.5 * (g * h0).sqrt();
//! let channel = Channel::<f64, 200>::uniform(5.0, 0.0, 500.0)?;
//! let model = Model::of(
//!     Scheme::new(Hllc, Muscl(Minmod), 0.45)?,
//!     Physics::new(g, Water, Frictionless, 1e-8)?,
//!     Hydrostatic,
//!     Boundaries::all(Bc::Wall),
//! );
//! // Gauge range 10 m deep, 50 m/s, 30 s between readings; arrival at 5 cm, warning levels at
//! // 0.5 and 2 m, lead time 30 s; a 120 s forecast holding the last reading; ρ = 1000 kg/m³.
//! let mut station: Box<Station<_, 64, 200>> = Box::new(Station::new(
//!     &channel,
//!     model,
//!     Gauge::new(10.0, 50.0, 30.0)?,
//!     Forecast::new(120.0, 1_000_000, InflowForecast::Hold)?,
//!     Thresholds::new(ha, 0.5, 2.0, 30.0)?,
//!     1000.0,
//! )?);
//! let update = station.push(Reading { t: 0.0, depth: h0, velocity: Some(u0) })?;
//! assert_eq!(update.flag, ReadingFlag::Ok);
//! let arrival = update.prediction.and_then(|p| p.arrival).expect("the surge arrives");
//! let x = channel.target_x();
//! let exact = x / (u0 + 2.0 * (g * h0).sqrt() - 3.0 * (g * ha).sqrt());
//! assert!((arrival - exact).abs() < 0.02 * exact, "{arrival} s vs {exact} s");
//! # Ok::<(), talus_kernel::Error>(())
//! ```
//!
//! # Bounds and memory
//!
//! Every loop is bounded: the advance and the forecast by their step budgets, the history by
//! N_HIST, the profile resampling by its points. A station holds two channel grids and two
//! scratches of the dispersive part (the state and the working copy), the history (a
//! `heapless::HistoryBuf`) and its configuration, all fixed-size: `size_of::<Station<Parts<f32,
//! Hllc, Muscl<Minmod>, ConstantK<f32>, Coulomb<f32>, Hydrostatic>, 64, 200>>()` is 30 664 bytes:
//! two grids of 13 816 bytes and 3 032 bytes of history and configuration (printed and bounded by
//! `tests/tests/station.rs`).
//!
//! # Layout
//!
//! | file | what it holds |
//! |---|---|
//! | `gauge.rs` | [`Reading`], [`ReadingFlag`], [`Gauge`] (range, velocity rule, the checks), [`Accepted`] |
//! | `channel.rs` | [`Channel`]: the bed below the gauge and the target cell |
//! | `forecast.rs` | [`Forecast`], [`InflowForecast`] (and the trend), [`Prediction`], [`Thresholds`], [`WarningLevel`] |
//! | `loop.rs` | [`Station`] and [`Station::push`]: the advance between readings and the forecast; [`Update`], [`ChannelGrid`] |
//! | `fault.rs` | [`fault`]: the fault injector |
//! | `tests.rs` | unit tests (the loop against closed forms: `tests/tests/station.rs`) |

mod channel;
pub mod fault;
mod forecast;
mod gauge;
mod r#loop;
#[cfg(test)]
mod tests;

pub use channel::Channel;
pub use forecast::{Forecast, InflowForecast, Prediction, Thresholds, WarningLevel};
pub use gauge::{Accepted, Gauge, Reading, ReadingFlag};
pub use r#loop::{ChannelGrid, Station, StationStore, Update};
