//! The station `torrent-200` for a firmware build, written by `talus export-station` (export
//! it again rather than edit it): the channel as a table, the physics as types, the
//! gauge, forecast and warnings in `station()`. `talus replay` runs the same station.

use talus_kernel::Error;
use talus_kernel::fv::{Bc, Boundaries, ConstantK, Coulomb, Hllc, Hydrostatic, Minmod, Model, Muscl, Parts, Physics, Scheme};
use talus_kernel::station::{Channel, Forecast, Gauge, InflowForecast, Station, StationStore, Thresholds, Reading};

/// The scalar of the tables and of the arithmetic.
pub type T = f32;
/// The station's name (its file's stem).
pub const NAME: &str = "torrent-200";
/// Cells of the channel.
pub const NX: usize = 200;
/// Accepted readings the station keeps.
pub const HISTORY: usize = 16;
/// Cell size (m).
pub const DX: T = 10.0;
/// The target: the centre of its cell, from the gauge (m).
pub const TARGET_X: T = 1505.0;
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
    -1.33975, -4.01925, -6.69875, -9.37825, -12.05775, -14.73725, -17.41675, -20.09625,
    -22.77575, -25.45525, -28.13475, -30.81425, -33.49375, -36.17325, -38.85275, -41.53225,
    -44.21175, -46.89125, -49.57075, -52.25025, -54.92975, -57.60925, -60.28875, -62.96825,
    -65.64775, -68.32725, -71.00675, -73.68625, -76.36575, -79.04525, -81.72475, -84.40425,
    -87.08375, -89.76325, -92.44275, -95.12225, -97.80175, -100.48125, -103.16075, -105.84025,
    -108.51975, -111.19925, -113.87875, -116.55825, -119.23775, -121.91725, -124.59675, -127.27625,
    -129.95575, -132.63525, -135.31474, -137.99425, -140.67375, -143.35326, -146.03275, -148.71225,
    -151.39175, -154.07124, -156.75075, -159.43025, -161.65167, -163.415, -165.17833, -166.94167,
    -168.705, -170.46834, -172.23167, -173.995, -175.75833, -177.52167, -179.285, -181.04834,
    -182.81166, -184.575, -186.33833, -188.10167, -189.865, -191.62833, -193.39166, -195.155,
    -196.91833, -198.68167, -200.445, -202.20833, -203.97166, -205.735, -207.49834, -209.26167,
    -211.025, -212.78833, -214.55167, -216.315, -218.07834, -219.84166, -221.605, -223.36833,
    -225.13167, -226.895, -228.65834, -230.42166, -232.185, -233.94833, -235.71167, -237.475,
    -239.23833, -241.00166, -242.765, -244.52834, -246.29167, -248.055, -249.81833, -251.58167,
    -253.345, -255.10834, -256.87167, -258.635, -260.39835, -262.16165, -263.925, -265.68832,
    -267.0955, -268.1465, -269.1975, -270.2485, -271.2995, -272.3505, -273.4015, -274.4525,
    -275.5035, -276.5545, -277.6055, -278.6565, -279.7075, -280.7585, -281.8095, -282.8605,
    -283.9115, -284.9625, -286.0135, -287.0645, -288.1155, -289.1665, -290.2175, -291.2685,
    -292.3195, -293.3705, -294.4215, -295.4725, -296.5235, -297.5745, -298.6255, -299.6765,
    -300.7275, -301.7785, -302.8295, -303.8805, -304.9315, -305.9825, -307.0335, -308.0845,
    -309.1355, -310.1865, -311.2375, -312.2885, -313.3395, -314.3905, -315.4415, -316.4925,
    -317.5435, -318.5945, -319.6455, -320.6965, -321.7475, -322.7985, -323.8495, -324.9005,
    -325.9515, -327.0025, -328.0535, -329.1045, -330.1555, -331.2065, -332.2575, -333.3085,
    -334.3595, -335.4105, -336.4615, -337.5125, -338.5635, -339.6145, -340.6655, -341.7165,
    -342.7675, -343.8185, -344.8695, -345.9205, -346.9715, -348.0225, -349.0735, -350.1245,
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
