//! The station `torrent-100` for a firmware build, written by `talus export-station` (export
//! it again rather than edit it): the channel as a table, the physics as types, the
//! gauge, forecast and warnings in `station()`. `talus replay` runs the same station.

use talus_kernel::Error;
use talus_kernel::fv::{Bc, Boundaries, ConstantK, Coulomb, Hllc, Hydrostatic, Minmod, Model, Muscl, Parts, Physics, Scheme};
use talus_kernel::station::{Channel, Forecast, Gauge, InflowForecast, Station, StationStore, Thresholds, Reading};

/// The scalar of the tables and of the arithmetic.
pub type T = f32;
/// The station's name (its file's stem).
pub const NAME: &str = "torrent-100";
/// Cells of the channel.
pub const NX: usize = 100;
/// Accepted readings the station keeps.
pub const HISTORY: usize = 16;
/// Cell size (m).
pub const DX: T = 20.0;
/// The target: the centre of its cell, from the gauge (m).
pub const TARGET_X: T = 1510.0;
/// Bulk density, for the basal pressure in Pa (kg/m³).
pub const DENSITY: T = 2000.0;

/// The approximate Riemann solver.
pub type Flux = Hllc;
/// The reconstruction.
pub type Recon = Muscl<Minmod>;
/// The earth-pressure law (eqs. 39, 41).
pub type Earth = ConstantK<T>;
/// The bed friction law (eqs. 41, 43).
pub type Friction = Coulomb<T>;
/// The vertical stress: hydrostatic, or the Boussinesq correction of eqs. (29)-(32).
pub type Disp = Hydrostatic;
/// The station's choice of every part of the model.
pub type Site = Parts<T, Flux, Recon, Earth, Friction, Disp>;
/// The station: the channel's state and working copy, the history, the settings.
pub type SiteStation = Station<Site, HISTORY, NX>;
/// The station's storage, for [`station_in`]: keep it in a `static` (`SiteStore::blank()`).
pub type SiteStore = StationStore<Site, HISTORY, NX>;

/// The model: the scheme (flux, reconstruction, Courant number), gravity, earth pressure,
/// friction and the dry threshold, the dispersive part, walls (the station sets the
/// gauge's inflow itself).
pub fn model() -> Result<Model<Site>, Error> {
    let scheme = Scheme::new(Hllc, Muscl(Minmod), 0.45)?;
    let physics = Physics::new(9.81, ConstantK::new(1.0)?, Coulomb::new(0.17632698)?, 1e-8)?;
    Ok(Model::new(scheme, physics, Hydrostatic, Boundaries::all(Bc::Wall)))
}

/// The channel: [`BED`] in cells of [`DX`], the target at [`TARGET_X`].
pub fn channel() -> Result<Channel<T, NX>, Error> {
    Channel::new(DX, BED, TARGET_X)
}

/// The gauge: its range, the gap beyond which readings are not interpolated, and its
/// velocity rule.
pub fn gauge() -> Result<Gauge<T>, Error> {
    Gauge::new(10.0, 30.0, 30.0)?.with_velocity_rule(1.0, 1.0)
}

/// The forecast: horizon (s), step budget, inflow rule.
pub fn forecast() -> Result<Forecast<T>, Error> {
    Forecast::new(600.0, 200000, InflowForecast::Hold)
}

/// The warning thresholds: arrival, warning and alarm depths (m), alarm lead (s).
pub fn thresholds() -> Result<Thresholds<T>, Error> {
    Thresholds::new(0.1, 0.5, 1.5, 60.0)
}

/// The station, validated, with no reading yet.
pub fn station() -> Result<SiteStation, Error> {
    Station::new(&channel()?, model()?, gauge()?, forecast()?, thresholds()?, DENSITY)
}

/// The station made in place in `store` (no copy of its grids on the stack).
pub fn station_in(
    store: &mut SiteStore,
) -> Result<Station<Site, HISTORY, NX, &mut SiteStore>, Error> {
    Station::new_in(
        store,
        &channel()?,
        model()?,
        gauge()?,
        forecast()?,
        thresholds()?,
        DENSITY,
    )
}

/// Bed elevation z_b at the cell centres (m).
pub static BED: [T; NX] = [
    -2.6795, -8.0385, -13.3975, -18.7565, -24.1155, -29.4745, -34.8335, -40.1925,
    -45.5515, -50.9105, -56.2695, -61.6285, -66.9875, -72.3465, -77.7055, -83.0645,
    -88.4235, -93.7825, -99.1415, -104.5005, -109.8595, -115.2185, -120.5775, -125.9365,
    -131.2955, -136.6545, -142.0135, -147.3725, -152.7315, -158.0905, -162.53334, -166.06,
    -169.58667, -173.11333, -176.64, -180.16667, -183.69333, -187.22, -190.74667, -194.27333,
    -197.8, -201.32666, -204.85333, -208.38, -211.90666, -215.43333, -218.96, -222.48666,
    -226.01334, -229.54, -233.06667, -236.59334, -240.12, -243.64667, -247.17334, -250.7,
    -254.22667, -257.75333, -261.28, -264.80667, -267.621, -269.723, -271.825, -273.927,
    -276.029, -278.131, -280.233, -282.335, -284.437, -286.539, -288.641, -290.743,
    -292.845, -294.947, -297.049, -299.151, -301.253, -303.355, -305.457, -307.559,
    -309.661, -311.763, -313.865, -315.967, -318.069, -320.171, -322.273, -324.375,
    -326.477, -328.579, -330.681, -332.783, -334.885, -336.987, -339.089, -341.191,
    -343.293, -345.395, -347.497, -349.599,
];

/// Gauge readings: time (s), depth (m), surface velocity (m/s; `None`: none).
pub static READINGS: [Reading<T>; 57] = [
    Reading { t: 0.0, depth: 0.0, velocity: Some(0.0) },
    Reading { t: 10.0, depth: 0.005, velocity: Some(0.258) },
    Reading { t: 20.0, depth: 0.054, velocity: Some(0.874) },
    Reading { t: 30.0, depth: 0.196, velocity: Some(1.665) },
    Reading { t: 40.0, depth: 0.444, velocity: Some(2.505) },
    Reading { t: 50.0, depth: T::NAN, velocity: Some(3.313) },
    Reading { t: 60.0, depth: 1.155, velocity: Some(4.039) },
    Reading { t: 70.0, depth: 1.533, velocity: Some(4.653) },
    Reading { t: 80.0, depth: -0.05, velocity: Some(5.144) },
    Reading { t: 90.0, depth: 2.15, velocity: Some(5.511) },
    Reading { t: 100.0, depth: 2.348, velocity: Some(5.76) },
    Reading { t: 110.0, depth: 2.463, velocity: Some(35.0) },
    Reading { t: 120.0, depth: 2.5, velocity: Some(5.943) },
    Reading { t: 130.0, depth: 42.0, velocity: Some(5.904) },
    Reading { t: 140.0, depth: 2.378, velocity: Some(5.796) },
    Reading { t: 150.0, depth: 2.245, velocity: Some(5.632) },
    Reading { t: 160.0, depth: 2.083, velocity: Some(5.424) },
    Reading { t: 170.0, depth: 1.902, velocity: Some(5.183) },
    Reading { t: 180.0, depth: 1.713, velocity: Some(4.919) },
    Reading { t: 190.0, depth: 1.524, velocity: Some(4.639) },
    Reading { t: 200.0, depth: 1.34, velocity: Some(4.351) },
    Reading { t: 200.0, depth: 1.44, velocity: Some(4.351) },
    Reading { t: 210.0, depth: 1.167, velocity: Some(4.061) },
    Reading { t: 220.0, depth: 1.008, velocity: Some(3.773) },
    Reading { t: 230.0, depth: 0.862, velocity: Some(3.49) },
    Reading { t: 240.0, depth: 0.733, velocity: Some(3.217) },
    Reading { t: 250.0, depth: 0.618, velocity: Some(2.955) },
    Reading { t: 240.0, depth: 0.618, velocity: Some(2.955) },
    Reading { t: 260.0, depth: 0.518, velocity: Some(2.705) },
    Reading { t: 270.0, depth: 0.432, velocity: Some(2.47) },
    Reading { t: 280.0, depth: 0.358, velocity: Some(2.248) },
    Reading { t: 290.0, depth: 0.295, velocity: Some(2.041) },
    Reading { t: 300.0, depth: 0.242, velocity: None },
    Reading { t: 310.0, depth: 0.198, velocity: None },
    Reading { t: 320.0, depth: 0.161, velocity: None },
    Reading { t: 330.0, depth: 0.13, velocity: None },
    Reading { t: 340.0, depth: 0.105, velocity: None },
    Reading { t: 350.0, depth: 0.085, velocity: None },
    Reading { t: 360.0, depth: 0.068, velocity: None },
    Reading { t: 370.0, depth: 0.054, velocity: None },
    Reading { t: 380.0, depth: 0.043, velocity: None },
    Reading { t: 390.0, depth: 0.034, velocity: None },
    Reading { t: 400.0, depth: 0.027, velocity: None },
    Reading { t: 470.0, depth: 0.005, velocity: None },
    Reading { t: 480.0, depth: 0.004, velocity: None },
    Reading { t: 490.0, depth: 0.003, velocity: None },
    Reading { t: 500.0, depth: 0.002, velocity: None },
    Reading { t: 510.0, depth: 0.002, velocity: None },
    Reading { t: 520.0, depth: 0.001, velocity: None },
    Reading { t: 530.0, depth: 0.001, velocity: None },
    Reading { t: 540.0, depth: 0.001, velocity: None },
    Reading { t: 550.0, depth: 0.001, velocity: None },
    Reading { t: 560.0, depth: 0.001, velocity: None },
    Reading { t: 570.0, depth: 0.0, velocity: None },
    Reading { t: 580.0, depth: 0.0, velocity: None },
    Reading { t: 590.0, depth: 0.0, velocity: None },
    Reading { t: 600.0, depth: 0.0, velocity: None },
];
