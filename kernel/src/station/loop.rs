//! The loop: [`Station::push`] takes a reading, routes the channel to its time and forecasts
//! (module documentation of [`super`]).

use super::channel::Channel;
use super::forecast::{Forecast, Prediction, Thresholds};
use super::gauge::{Accepted, Gauge, Reading, ReadingFlag};
use crate::fv::{
    Bc, Boundaries, Cell, Config, Dispersion, FixedScratch, Grid, Hydrograph, Model, NhStore,
    StepReport, Storage,
};
use crate::{Error, Real};
use core::borrow::BorrowMut;
use core::ops::ControlFlow;
use heapless::HistoryBuf;

/// What one reading did: its flag, and the new prediction if it was accepted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update<T> {
    /// The flag.
    pub flag: ReadingFlag,
    /// The prediction after an accepted reading; `None` after a skipped one (the previous
    /// prediction, [`Station::prediction`], stands).
    pub prediction: Option<Prediction<T>>,
}

impl<T> Update<T> {
    fn skipped(flag: ReadingFlag) -> Self {
        Update {
            flag,
            prediction: None,
        }
    }
}

/// The storage of a station's channel: a grid one cell wide with the dispersive part's storage.
pub type ChannelGrid<C, const NX: usize> = Grid<
    <C as Config>::T,
    NX,
    1,
    <<C as Config>::Disp as FixedScratch<<C as Config>::T, NX, 1>>::Store,
>;

/// The station: channel, model, gauge, forecast and thresholds, the channel's state at the
/// latest accepted reading, and the last N_HIST accepted readings.
///
/// Type parameters: the model's [`Config`] (scalar, scheme, physics, dispersive part), the
/// history length (at least 2, checked at compile time) and the number of cells.
///
/// `Clone`, `Debug` and `PartialEq` compare and copy every field, and are implemented when the
/// config is ([`crate::fv::Parts`] is). That includes the working copy of the channel that the
/// advance and the forecast step on, which is therefore never left dirty: every use starts from
/// a copy of the state, and [`Self::push`] ends with the working copy equal to the state again,
/// whatever it returned. So two stations that are equal stay equal after the same reading, and
/// a skipped reading leaves the station equal to what it was.
#[derive(Clone, Debug, PartialEq)]
pub struct Station<C, const N_HIST: usize, const NX: usize, S = StationStore<C, N_HIST, NX>>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
    S: BorrowMut<StationStore<C, N_HIST, NX>>,
{
    model: Model<C>,
    gauge: Gauge<C::T>,
    forecast: Forecast<C::T>,
    thresholds: Thresholds<C::T>,
    density: C::T,
    target: usize,
    store: S,
    arrived: Option<C::T>,
    last: Option<Prediction<C::T>>,
    /// The time of the channel's state (s): the latest accepted reading's, or later where a
    /// too-long interval was routed part of the way (module documentation); `None` before the
    /// first reading.
    routed: Option<C::T>,
    /// Whether the reading before was too long to route (the second in a row is routed part of
    /// the way and kept).
    too_long: bool,
}

/// The bulk of a station's memory: the channel's state, its working copy and the accepted
/// readings. A [`Station`] owns one ([`Station::new`], built on the stack and moved) or borrows
/// one ([`Station::new_in`]): a firmware keeps it in a `static`, made at compile time by the
/// constant [`StationStore::blank`] in the image (`.data`), so that its kilobytes are never on the
/// stack (as [`Grid::blank`] and [`Grid::reset`] do for a grid).
#[derive(Clone, Debug, PartialEq)]
pub struct StationStore<C, const N_HIST: usize, const NX: usize>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    grid: ChannelGrid<C, NX>,
    work: ChannelGrid<C, NX>,
    history: HistoryBuf<Accepted<C::T>, N_HIST>,
}

impl<C, const N_HIST: usize, const NX: usize> StationStore<C, N_HIST, NX>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    /// Empty storage for [`Station::new_in`]: a constant function, for a `static`.
    pub const fn blank() -> Self {
        StationStore {
            grid: Grid::blank(),
            work: Grid::blank(),
            history: HistoryBuf::new(),
        }
    }
}

/// The target's record over a run of steps (arrival and peak times on the readings' clock),
/// with how far the run got and its steps.
#[derive(Debug, Clone, Copy)]
struct Watch<T> {
    arrival: Option<T>,
    peak: T,
    peak_time: T,
    peak_pb: T,
    /// How far the run got (s after its start): its whole span unless the budget ran out.
    covered: T,
    steps: u32,
}

impl<C, const N_HIST: usize, const NX: usize> Station<C, N_HIST, NX>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    /// A station over a dry channel, stepped by `model` (its boundaries are the station's: the
    /// gauge's inflow upstream, open downstream, walls across); `density` ρ (kg/m³, 1 to 1e5)
    /// turns the basal stress per unit density into Pa. The station owns its storage and is
    /// returned by value; [`Station::new_in`] makes it in storage the caller keeps.
    pub fn new(
        channel: &Channel<C::T, NX>,
        model: Model<C>,
        gauge: Gauge<C::T>,
        forecast: Forecast<C::T>,
        thresholds: Thresholds<C::T>,
        density: C::T,
    ) -> Result<Self, Error> {
        check_density(density)?;
        let grid = ChannelGrid::<C, NX>::new(channel.dx(), channel.dx(), [*channel.bed()])?;
        let store = StationStore {
            work: grid.clone(),
            grid,
            history: HistoryBuf::new(),
        };
        Ok(Self::with_store(
            store,
            channel,
            (model, gauge, forecast, thresholds),
            density,
        ))
    }
}

impl<'a, C, const N_HIST: usize, const NX: usize>
    Station<C, N_HIST, NX, &'a mut StationStore<C, N_HIST, NX>>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    /// [`Station::new`] in the storage `store` (from [`StationStore::blank`], or a station's
    /// earlier), made in place: its grids reset over the channel's bed, its history emptied.
    /// Everything is checked first: on an error `store` is unchanged.
    pub fn new_in(
        store: &'a mut StationStore<C, N_HIST, NX>,
        channel: &Channel<C::T, NX>,
        model: Model<C>,
        gauge: Gauge<C::T>,
        forecast: Forecast<C::T>,
        thresholds: Thresholds<C::T>,
        density: C::T,
    ) -> Result<Self, Error> {
        check_density(density)?;
        let bed = core::array::from_ref(channel.bed());
        store.grid.reset(channel.dx(), channel.dx(), bed)?;
        store.work.reset(channel.dx(), channel.dx(), bed)?;
        store.history.clear();
        Ok(Self::with_store(
            store,
            channel,
            (model, gauge, forecast, thresholds),
            density,
        ))
    }
}

/// A station's model, gauge, forecast and thresholds.
type Settings<C> = (
    Model<C>,
    Gauge<<C as Config>::T>,
    Forecast<<C as Config>::T>,
    Thresholds<<C as Config>::T>,
);

/// `density` ρ in 1 to 1e5 kg/m³.
fn check_density<T: Real>(density: T) -> Result<(), Error> {
    if density >= T::ONE && density <= T::from_f64(1e5) {
        Ok(())
    } else {
        Err(Error::invalid(
            "density",
            density.to_f64(),
            "1 <= density <= 1e5 kg/m^3",
        ))
    }
}

impl<C, const N_HIST: usize, const NX: usize, S> Station<C, N_HIST, NX, S>
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
    S: BorrowMut<StationStore<C, N_HIST, NX>>,
{
    const HISTORY_OK: () = assert!(N_HIST >= 2, "a station keeps at least two readings");

    /// The station over `store` (dry, at t = 0, no reading).
    fn with_store(
        store: S,
        channel: &Channel<C::T, NX>,
        (model, gauge, forecast, thresholds): Settings<C>,
        density: C::T,
    ) -> Self {
        let () = Self::HISTORY_OK;
        Station {
            model,
            gauge,
            forecast,
            thresholds,
            density,
            target: channel.target(),
            store,
            arrived: None,
            last: None,
            routed: None,
            too_long: false,
        }
    }

    fn store(&self) -> &StationStore<C, N_HIST, NX> {
        self.store.borrow()
    }

    /// The working copy made the state again.
    fn restore_work(&mut self) {
        let s = self.store.borrow_mut();
        s.work.clone_from(&s.grid);
    }

    /// The channel's state at the latest accepted reading.
    pub fn grid(&self) -> &ChannelGrid<C, NX> {
        &self.store().grid
    }

    /// The accepted readings, oldest first (at most N_HIST).
    pub fn history(&self) -> impl Iterator<Item = &Accepted<C::T>> {
        // `HistoryBuf::oldest_ordered` without its panic path: it slices the buffer at the write
        // position, which the optimiser cannot bound (`history_in_bounds`); `get` makes the same
        // cut. The oldest reading is at `oldest_index()`, 0 until the buffer is full.
        let history = &self.store().history;
        let all = history.as_slice();
        let cut = history.oldest_index().unwrap_or(0);
        let (old, new) = (all.get(cut..), all.get(..cut));
        old.unwrap_or_default()
            .iter()
            .chain(new.unwrap_or_default())
    }

    /// The latest accepted reading.
    pub fn latest(&self) -> Option<&Accepted<C::T>> {
        // `HistoryBuf::recent` without its panic path, as in `history`.
        let history = &self.store().history;
        let i = history.recent_index()?;
        history.as_slice().get(i)
    }

    /// Whether the history's write position lies inside its buffer. It always does (heapless
    /// keeps it there), but `HistoryBuf::write`, `recent` and `oldest_ordered` index the buffer
    /// with it, and the optimiser cannot carry the bound from one call to the next: tested just
    /// before `write`, it lets the bounds check fold away, so that no panic path is left (the
    /// firmware's panic-never check; `history` and `latest` read through `get` instead). The
    /// position is `len()` until the buffer is full, and `oldest_index()` after.
    fn history_in_bounds(&self) -> bool {
        let h = &self.store().history;
        if h.is_full() {
            h.oldest_index().is_some_and(|i| i < N_HIST)
        } else {
            h.len() < N_HIST
        }
    }

    /// The error of a history whose write position is outside its buffer (never returned:
    /// [`Self::history_in_bounds`]).
    fn history_broken(&self) -> Error {
        Error::Storage {
            what: "station history",
            needed: N_HIST,
            provided: self.store().history.len(),
        }
    }

    /// The prediction after the latest accepted reading.
    pub fn prediction(&self) -> Option<&Prediction<C::T>> {
        self.last.as_ref()
    }

    /// The walls across the channel, the gauge's inflow `hg` upstream, open downstream.
    fn boundaries(hg: Hydrograph<C::T>) -> Boundaries<C::T> {
        Boundaries {
            west: Bc::Inflow(hg),
            east: Bc::Open,
            south: Bc::Wall,
            north: Bc::Wall,
        }
    }

    /// Takes one reading: flags it and, if it is accepted, routes the channel to its time and
    /// forecasts (module documentation): [`Self::route`] and then [`Self::forecast`]. A skipped
    /// reading changes nothing. An error of the advance (a step that produced a non-finite
    /// state) leaves the station as it was; an error of the forecast leaves the reading routed
    /// and the previous prediction standing.
    pub fn push(&mut self, r: Reading<C::T>) -> Result<Update<C::T>, Error> {
        let routed = self.route_to(r);
        let up = match routed {
            Ok(Ok((flag, now))) => self.forecast_from(&now).map(|p| {
                self.last = Some(p);
                Update {
                    flag,
                    prediction: Some(p),
                }
            }),
            Ok(Err(flag)) => Ok(Update::skipped(flag)),
            Err(e) => Err(e),
        };
        // The working copy is the state again (type documentation).
        self.restore_work();
        up
    }

    /// Takes one reading as [`Self::push`] does, without the forecast: the channel is routed to
    /// its time and the reading enters the history, and the prediction of an earlier reading
    /// stands until [`Self::forecast`]. A station that must answer within its reading interval
    /// routes every reading and forecasts as often as its budget allows; `push` of an accepted
    /// reading is `route` then `forecast`, bit for bit. The update's prediction is always `None`.
    pub fn route(&mut self, r: Reading<C::T>) -> Result<Update<C::T>, Error> {
        let routed = self.route_to(r);
        self.restore_work();
        match routed? {
            Ok((flag, _)) => Ok(Update {
                flag,
                prediction: None,
            }),
            Err(flag) => Ok(Update::skipped(flag)),
        }
    }

    /// The forecast from the latest accepted reading (`None` before the first), as
    /// [`Self::push`] makes it; it becomes [`Self::prediction`]. Its cost is bounded by the
    /// forecast's step budget ([`Forecast::max_steps`]); [`Prediction::covered`] says how far
    /// ahead it got.
    pub fn forecast(&mut self) -> Result<Option<Prediction<C::T>>, Error> {
        let Some(now) = self.latest().copied() else {
            return Ok(None);
        };
        let p = self.forecast_from(&now);
        self.restore_work();
        let p = p?;
        self.last = Some(p);
        Ok(Some(p))
    }

    /// Checks the reading `r` and routes the channel to it (module documentation): the flag
    /// and the accepted reading, now the latest, or the flag of a skipped reading. Leaves the
    /// working copy dirty.
    #[allow(clippy::type_complexity)]
    fn route_to(
        &mut self,
        r: Reading<C::T>,
    ) -> Result<Result<(ReadingFlag, Accepted<C::T>), ReadingFlag>, Error> {
        let now = match self.gauge.accept(&r, self.model.physics().g()) {
            Ok(now) => now,
            Err(flag) => return Ok(Err(flag)),
        };
        let prev = self.latest().copied();
        let mut flag = ReadingFlag::Ok;
        let mut arrived = self.arrived;
        if let Some(prev) = prev {
            let dt = now.t - prev.t;
            if !(dt > C::T::ZERO) {
                return Ok(Err(ReadingFlag::TimeBackwards { dt: dt.to_f64() }));
            }
            // The channel was routed past this reading towards a too-long interval's end (a
            // clock that jumped ahead): skipped until the readings pass it.
            if let Some(at) = self.routed
                && !(now.t > at)
            {
                return Ok(Err(ReadingFlag::TimeBackwards {
                    dt: (now.t - at).to_f64(),
                }));
            }
            let gap = dt > self.gauge.max_gap();
            if gap {
                flag = ReadingFlag::Gap { dt: dt.to_f64() };
            }
            // The channel is routed on a clock that starts at `from` (module documentation).
            let from = self.routed.unwrap_or(prev.t).max(prev.t);
            let (t_prev, t_now) = (prev.t - from, now.t - from);
            let hg = if gap {
                Hydrograph::new(&[[t_prev, prev.q, prev.depth]])?
            } else {
                Hydrograph::new(&[[t_prev, prev.q, prev.depth], [t_now, now.q, now.depth]])?
            };
            self.restore_work();
            let watch = self.run(Self::boundaries(hg), from, t_now)?;
            // Arrival in the nowcast: the first crossing, forgotten once the target is below the
            // arrival depth again (the surge has passed).
            if arrived.is_none() {
                arrived = watch.arrival;
            }
            let s = self.store.borrow_mut();
            core::mem::swap(&mut s.grid, &mut s.work);
            if watch.covered < t_now {
                // The first too-long reading may be a clock that jumped ahead: nothing changes.
                // The second in a row means the readings go on after a long outage: the part
                // routed is kept, and the next reading routes on from there.
                if self.too_long {
                    self.routed = Some(from + watch.covered);
                    self.arrived = arrived;
                } else {
                    let s = self.store.borrow_mut();
                    core::mem::swap(&mut s.grid, &mut s.work);
                }
                self.too_long = true;
                return Ok(Err(ReadingFlag::TooLong { dt: dt.to_f64() }));
            }
        }
        let depth_now = target_cell(&self.store().grid, self.target).h;
        if depth_now < self.thresholds.arrival_depth() {
            arrived = None;
        } else if arrived.is_none() {
            arrived = Some(now.t);
        }
        if !self.history_in_bounds() {
            return Err(self.history_broken());
        }
        self.arrived = arrived;
        self.routed = Some(now.t);
        self.too_long = false;
        self.store.borrow_mut().history.write(now);
        Ok(Ok((flag, now)))
    }

    /// Steps the working copy over `span` (s) from the readings' time `t0` with the boundaries
    /// `bcs` (at most the forecast's step budget) and watches the target cell: the first time
    /// its depth reaches the arrival depth, its peak depth and the peak basal pressure
    /// ρ (g h + p_nh) (eq. 32 at the bed), with how far it got and the steps taken. The grid's
    /// clock runs from 0 at `t0` (the hydrograph of `bcs` is on that clock), so that the step
    /// sees the same times at any time of day: a station's readings are seconds of uptime,
    /// and in f32 a clock of a year (3e7 s) resolves only 2 s, too coarse for a step to move it.
    fn run(&mut self, bcs: Boundaries<C::T>, t0: C::T, span: C::T) -> Result<Watch<C::T>, Error> {
        let mut watch = Watch {
            arrival: None,
            peak: C::T::ZERO,
            peak_time: t0,
            peak_pb: C::T::ZERO,
            covered: C::T::ZERO,
            steps: 0,
        };
        let model = self.model.clone().with_boundaries(bcs);
        self.store.borrow_mut().work.set_time(C::T::ZERO)?;
        let (target, arrival_depth, density) =
            (self.target, self.thresholds.arrival_depth(), self.density);
        let watching = |g: &ChannelGrid<C, NX>, _: &StepReport<C::T>| {
            let c = target_cell(g, target);
            let t = t0 + Storage::time(g);
            if c.h > watch.peak {
                watch.peak = c.h;
                watch.peak_time = t;
            }
            watch.peak_pb = watch.peak_pb.max(basal_stress(&model, g, target, density));
            if watch.arrival.is_none() && c.h >= arrival_depth {
                watch.arrival = Some(t);
            }
            ControlFlow::Continue(())
        };
        let steps = u64::from(self.forecast.max_steps());
        let done = model.advance_to(&mut self.store.borrow_mut().work, span, steps, watching)?;
        watch.covered = done.t;
        watch.steps = done.steps as u32;
        Ok(watch)
    }

    /// The forecast from the latest reading `now` (already in the history), on the working
    /// copy.
    fn forecast_from(&mut self, now: &Accepted<C::T>) -> Result<Prediction<C::T>, Error> {
        // From the channel's state: the reading's time, or later after a too-long interval.
        let now_t = self.routed.unwrap_or(now.t).max(now.t);
        let hg = self
            .forecast
            .inflow_from(now, self.history(), self.gauge.max_depth(), now_t)?;
        self.restore_work();
        let watch = self.run(Self::boundaries(hg), now_t, self.forecast.horizon())?;
        // The state now counts too (peak and arrival).
        let grid = &self.store().grid;
        let c = target_cell(grid, self.target);
        let p_now = basal_stress(&self.model, grid, self.target, self.density);
        let (mut peak, mut peak_time, mut peak_pb) = (watch.peak, watch.peak_time, watch.peak_pb);
        if !(c.h < peak) {
            peak = c.h;
            peak_time = now_t;
        }
        peak_pb = peak_pb.max(p_now);
        let arrival = self.arrived.or(watch.arrival);
        let lead = arrival.map(|a| (a - now_t).max(C::T::ZERO));
        Ok(Prediction {
            time: now_t,
            arrival,
            peak_depth: peak,
            peak_time,
            peak_bed_pressure: peak_pb,
            covered: watch.covered,
            steps: watch.steps,
            level: self.thresholds.level(peak, lead),
        })
    }
}

/// The state of cell `target` of a channel.
fn target_cell<T: Real, S: NhStore<T>, const NX: usize>(
    g: &Grid<T, NX, 1, S>,
    target: usize,
) -> Cell<T> {
    g.cells()
        .first()
        .and_then(|row| row.get(target))
        .copied()
        .unwrap_or_default()
}

/// The basal normal stress ρ (g h + p_nh) (Pa, eq. 32 at the bed) of cell `target` of a channel
/// stepped by `model`.
fn basal_stress<C, const NX: usize>(
    model: &Model<C>,
    g: &ChannelGrid<C, NX>,
    target: usize,
    density: C::T,
) -> C::T
where
    C: Config,
    C::Disp: FixedScratch<C::T, NX, 1>,
{
    let p_nh = model.dispersion().bed_pressure_nh(&g.nh(), target);
    density * model.physics().bed_pressure(&target_cell(g, target), p_nh)
}
