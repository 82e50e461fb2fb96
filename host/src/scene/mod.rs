//! Scenes: everything one unsteady run needs, as a TOML file.
//!
//! ```toml
//! name = "ritter-dam-break"
//! description = "..."
//! [grid]          # cells and their size; a DEM terrain brings its own
//! nx = 400
//! ny = 1
//! dx = 0.05
//! [terrain]       # kind = "flat" | "plane" | "slope-to-flat" | "bumps" | "dem"
//! kind = "flat"
//! [material]      # kind = "water" | "granular" | "coulomb" | "voellmy" | "mu-i" | "constant-k"
//! kind = "water"
//! [entrainment]   # rate (E_s, 1/m) and depth (m) or raster: an erodible bed (optional)
//! [[release]]     # shape = "box" | "solitary" | "cylinder" | "lake" | "raster" | "polygon"
//! shape = "box"
//! [boundaries]    # "wall" | "open" | { inflow = [[t, q, h], ...] } for west, east, south, north
//! [numerics]      # flux, reconstruction, cfl, h_dry; pressure, alpha, nh_sweeps, nh_off_*
//! [run]           # t_end, max_steps, probe_interval, dt_max, checkpoint_interval, snapshot_times
//! [[probe]]       # name, x, y
//! [summary]       # depth_thresholds, speed_thresholds, pressure_thresholds_kpa, runout_depth
//! ```
//!
//! Units are SI, angles in degrees. Positions are in the scene's frame: the grid's lower-left
//! corner is (x0, y0) (for a DEM, its georeferenced corner), cell (i, j) has its centre at
//! (x0 + (i + ½) dx, y0 + (j + ½) dy). Unknown keys are errors, so a typo is never silently
//! ignored. [`Scene::build`] validates everything through the kernel's validated types.

pub mod boundary;
pub mod cases;
pub mod entrainment;
pub mod feasible;
pub mod material;
pub mod memory;
pub mod numerics;
pub mod release;
pub mod summary;
pub mod terrain;

pub use boundary::{BcName, BcSpec, BoundarySpec};
pub use entrainment::EntrainmentSpec;
pub use material::Material;
pub use numerics::{Numerics, Pressure};
pub use release::Release;
pub use summary::SummarySpec;
pub use terrain::{Bed, Bump, Nodata, Terrain};

use crate::failure::Failure;
use crate::fv::HostGrid;
use crate::fv::any::{AnyConfig, AnyDispersion};
use crate::io::geotiff;
use crate::io::raster::{Georef, Raster};
use crate::io::raster_file::{Crs, is_geotiff};
use release::{Mass, Site};
use serde::{Deserialize, Serialize};
use std::path::Path;
use talus_kernel::fv::{Cell, Entraining, Model};
use talus_kernel::{Error, Real, limits};

/// A scene as read from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Short name (lower case, digits, `-`).
    pub name: String,
    /// One line saying what the scene is.
    #[serde(default)]
    pub description: String,
    /// Cells and their size (ignored where the terrain is a DEM, except `crop`).
    #[serde(default)]
    pub grid: GridSpec,
    /// The bed z_b(x, y).
    pub terrain: Terrain,
    /// Water or a granular material.
    pub material: Material,
    /// An erodible bed, if the flow entrains.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub entrainment: Option<EntrainmentSpec>,
    /// The initial mass: any number of shapes, added up.
    #[serde(default, rename = "release")]
    pub releases: Vec<Release>,
    /// The four boundaries.
    #[serde(default)]
    pub boundaries: BoundarySpec,
    /// The numerical scheme.
    #[serde(default)]
    pub numerics: Numerics,
    /// How long, and what to record.
    pub run: RunSpec,
    /// Points where depth and velocity are recorded over time.
    #[serde(default, rename = "probe")]
    pub probes: Vec<Probe>,
    /// The thresholds of the summary's affected areas and run-out.
    #[serde(default)]
    pub summary: SummarySpec,
}

/// The grid of an analytic terrain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y (1 for a 1-D case).
    pub ny: usize,
    /// Cell size along x (m).
    #[schemars(extend("x-valid" = talus_kernel::limits::DX.valid))]
    pub dx: f64,
    /// Cell size along y (m); default dx.
    #[serde(default)]
    #[schemars(extend("x-valid" = talus_kernel::limits::DX.valid))]
    pub dy: Option<f64>,
    /// x of the lower-left corner (m).
    #[serde(default)]
    pub x0: f64,
    /// y of the lower-left corner (m).
    #[serde(default)]
    pub y0: f64,
}

impl GridSpec {
    /// The number of cells, refused (exit 2) unless `[grid]` is given, nx, ny ≥ 1 and
    /// nx · ny ≤ [`crate::io::input::MAX_CELLS`] (checked without overflow), and the corner
    /// (x0, y0) is finite.
    pub fn cells(&self) -> Result<usize, Failure> {
        let max = crate::io::input::MAX_CELLS;
        if *self == GridSpec::default() {
            return Err(Failure::input(
                "invalid scene: no [grid] (valid: an analytic terrain needs [grid] with nx, ny and dx)",
            ));
        }
        let n = self
            .nx
            .checked_mul(self.ny)
            .filter(|&n| n >= 1 && n <= max)
            .ok_or_else(|| {
                Failure::input(format!(
                    "invalid [grid] nx = {}, ny = {} in the scene (valid: nx, ny >= 1 and \
                     nx * ny <= {max} cells)",
                    self.nx, self.ny
                ))
            })?;
        for (key, v) in [("x0", self.x0), ("y0", self.y0)] {
            if !v.is_finite() {
                return Err(Failure::input(format!(
                    "invalid [grid] {key} in the scene: {v} (valid: a finite coordinate, m)"
                )));
            }
        }
        Ok(n)
    }
}

impl Default for GridSpec {
    fn default() -> Self {
        // No cells: a scene without `[grid]` has none, which an analytic terrain refuses.
        GridSpec {
            nx: 0,
            ny: 0,
            dx: 1.0,
            dy: None,
            x0: 0.0,
            y0: 0.0,
        }
    }
}

/// How long to run and what to record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// End time (s).
    pub t_end: f64,
    /// Step budget.
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
    /// Probes are recorded every `probe_interval` seconds (and at the start and the end).
    #[serde(default = "default_probe_interval")]
    #[schemars(extend("x-valid" = talus_kernel::limits::STEP.valid))]
    pub probe_interval: f64,
    /// Largest time step (s).
    #[serde(default = "default_dt_max")]
    pub dt_max: f64,
    /// A checkpoint (`checkpoint.bin` in the output directory, see
    /// [`crate::simulate::checkpoint`]) is written at the first record time at least this long
    /// (s of simulated time) after the previous one; none: only when the run stops early.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-valid" = talus_kernel::limits::STEP.valid))]
    pub checkpoint_interval: Option<f64>,
    /// Times (s, increasing, in (0, t_end]) at which the depth and speed fields are written as
    /// rasters (`depth_t<t>.asc`, `speed_t<t>.asc`); the steps land on them as on probe times.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub snapshot_times: Vec<f64>,
    /// Whether the PNG maps (`peak_depth.png`, `peak_speed.png`, `peak_pressure.png`; a profile
    /// on a 1-D grid) are drawn. false leaves them out and removes an earlier run's from the
    /// output directory: for sweeps, timing runs and small scenes whose maps nobody opens
    /// (drawing them is about 68 of the 72 million instructions of a 120-cell 1-D run to
    /// t = 1 ms). Every other output is the same either way.
    #[serde(default = "default_maps")]
    pub maps: bool,
}

fn default_maps() -> bool {
    true
}

fn default_max_steps() -> u64 {
    1_000_000
}
fn default_probe_interval() -> f64 {
    0.1
}
fn default_dt_max() -> f64 {
    1.0
}

/// A probe.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Name in probes.csv.
    pub name: String,
    /// x (m), in the scene's frame.
    pub x: f64,
    /// y (m).
    pub y: f64,
}

/// A scene made ready to run: the grid with its initial state and the model that steps it,
/// all validated.
pub struct Built {
    /// The scene it came from.
    pub scene: Scene,
    /// The grid, with the initial state set (and the correction's storage where the model
    /// has one).
    pub grid: HostGrid<f64>,
    /// Lower-left corner and cell size.
    pub georef: Georef,
    /// Cell size along y (m) (georef.cellsize is dx).
    pub dy: f64,
    /// The scheme, the physics, the dispersive part, the boundaries and `run.dt_max`.
    pub model: Model<AnyConfig<f64>>,
    /// Cells that are walls (a DEM's NODATA with `nodata = "wall"`), row-major from the south.
    pub solid: Vec<bool>,
    /// The terrain's coordinate system, carried to every output raster: a GeoTIFF DEM's GeoKeys
    /// (the outputs are then GeoTIFFs), or the WKT of an ESRI ASCII DEM's `.prj`, if it has one.
    pub crs: Option<Crs>,
    /// The volume each `[[release]]` placed (m³), in scene order.
    pub release_volumes: Vec<f64>,
}

impl Built {
    /// The grid's geometry, bed and wall cells, as the maps and the run-out read them.
    pub fn plan(&self) -> crate::io::maps::Plan<'_> {
        let (nx, ny) = self.grid.size();
        crate::io::maps::Plan {
            nx,
            ny,
            xll: self.georef.xll,
            yll: self.georef.yll,
            dx: self.georef.cellsize,
            dy: self.dy,
            zb: self.grid.bed(),
            solid: &self.solid,
        }
    }

    /// The bed pressure head (τ_zz)_b/(ρ g) (m) of every cell of the current state, row-major:
    /// h, and with the Boussinesq correction (g h + p_nh)/g with p_nh solved for the current
    /// state (eq. 32 at the bed, clamped at 0: [`talus_kernel::fv::Physics::bed_pressure`]) on a copy of the
    /// grid, so that the run does not depend on what is recorded.
    pub fn bed_pressure_heads(&self) -> Result<Vec<f64>, Failure> {
        let cells = self.grid.cells();
        let phys = self.model.physics();
        if let AnyDispersion::Hydrostatic = self.model.dispersion() {
            return Ok(cells.iter().map(|c| phys.bed_pressure_head(c)).collect());
        }
        let mut copy = self.grid.clone();
        self.model.solve_dispersion(&mut copy)?;
        let (nh, g) = (copy.nh(), phys.g());
        Ok(cells
            .iter()
            .enumerate()
            .map(|(k, c)| phys.bed_pressure(c, nh.bed_pressure_nh(k)) / g)
            .collect())
    }

    /// The worst relative residual of the Boussinesq correction since the run began, `None`
    /// for a hydrostatic model.
    pub fn nh_worst_residual(&self) -> Option<f64> {
        match self.model.dispersion() {
            AnyDispersion::Hydrostatic => None,
            AnyDispersion::Boussinesq(_) => Some(self.grid.nh().worst_residual()),
        }
    }

    /// A field as a raster on the scene's grid and georeference, wall cells and NaN NODATA.
    pub fn field_raster(&self, values: &[f64]) -> Raster {
        let (nx, ny) = self.grid.size();
        Raster {
            ncols: nx,
            nrows: ny,
            georef: self.georef,
            data: values
                .iter()
                .zip(&self.solid)
                .map(|(&v, &wall)| if wall { f64::NAN } else { v })
                .collect(),
        }
    }

    /// A depth field as a raster on the scene's grid and georeference, dry cells (h ≤ h_dry) 0,
    /// wall cells NODATA.
    pub fn depth_raster(&self, depth: &[f64]) -> Raster {
        let (nx, ny) = self.grid.size();
        let hd = self.model.physics().h_dry();
        Raster {
            ncols: nx,
            nrows: ny,
            georef: self.georef,
            data: depth
                .iter()
                .zip(&self.solid)
                .map(|(&h, &wall)| match (wall, h > hd) {
                    (true, _) => f64::NAN,
                    (false, true) => h,
                    (false, false) => 0.0,
                })
                .collect(),
        }
    }
}

fn invalid(name: &'static str, value: f64, valid: &'static str) -> Keyed {
    Keyed::from(Error::invalid(name, value, valid))
}

/// A failure while building a scene. A bad value the kernel rejects is named by its key in the
/// scene file (`invalid depth in the scene: ...`, [`Failure::in_file`]), not by a command-line
/// flag as [`Failure`]'s conversion of a kernel [`Error`] does for the steady commands.
#[derive(Debug)]
struct Keyed(Failure);

impl From<Error> for Keyed {
    fn from(e: Error) -> Self {
        Keyed(Failure::in_file(e, "scene"))
    }
}

impl Keyed {
    fn input(message: impl Into<String>) -> Self {
        Keyed(Failure::input(message))
    }
}

impl From<Failure> for Keyed {
    fn from(f: Failure) -> Self {
        Keyed(f)
    }
}

impl From<Keyed> for Failure {
    fn from(k: Keyed) -> Self {
        k.0
    }
}

impl Scene {
    /// Parses a scene; `source` names it in error messages.
    pub fn from_toml(text: &str, source: &str) -> Result<Scene, Failure> {
        toml::from_str(text).map_err(|e| {
            let msg = e.to_string().replace('\n', " ");
            Failure::input(format!(
                "{}: {}",
                crate::io::input::escape(source),
                crate::io::input::escape(msg.trim())
            ))
        })
    }

    /// Reads a scene file.
    pub fn read(path: &Path) -> Result<Scene, Failure> {
        let text = crate::io::input::read_text(path, "scene", crate::io::input::MAX_TEXT_BYTES)?;
        Scene::from_toml(&text, &path.display().to_string())
    }

    /// The scene as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Validates the scene and sets it up; relative paths are resolved against `base`.
    /// The estimated memory is checked against [`memory::limit`].
    pub fn build(&self, base: &Path) -> Result<Built, Failure> {
        Ok(self.build_keyed(base, memory::limit()?)?)
    }

    /// [`Scene::build`] with the memory limit `limit` (bytes) instead of [`memory::limit`].
    pub fn build_within(&self, base: &Path, limit: u64) -> Result<Built, Failure> {
        Ok(self.build_keyed(base, limit)?)
    }

    fn build_keyed(&self, base: &Path, limit: u64) -> Result<Built, Keyed> {
        self.summary.validate()?;
        let model = self.model_keyed::<f64>()?;
        let plan = memory::Plan {
            dispersive: matches!(model.dispersion(), AnyDispersion::Boussinesq(_)),
            erodible: self.entrainment.is_some(),
            snapshots: self.run.snapshot_times.len(),
        };
        // An analytic grid is checked before its bed is made, a DEM's once it is read.
        let dem = matches!(self.terrain, Terrain::Dem { .. });
        if !dem {
            plan.check(self.grid.cells()?, limit)?;
        }
        let bed = self.terrain.bed(&self.grid, base)?;
        let (nx, ny, georef, dy) = (bed.nx, bed.ny, bed.georef, bed.dy);
        if dem {
            plan.check(nx * ny, limit)?;
        }
        let mut grid = HostGrid::new(nx, ny, georef.cellsize, dy, bed.zb.clone())?;
        if matches!(model.dispersion(), AnyDispersion::Boussinesq(_)) {
            grid = grid.with_dispersion();
        }
        // Releases add up; velocities are depth-weighted; none on a solid cell.
        let n = nx * ny;
        let mut mass = Mass {
            h: vec![0.0; n],
            mu: vec![0.0; n],
            mv: vec![0.0; n],
        };
        let site = Site {
            bed: &bed,
            g: model.physics().g(),
            base,
            terrain: &self.terrain,
        };
        // Each release's volume as placed (m³): what it adds on fluid cells.
        let mut release_volumes = Vec::with_capacity(self.releases.len());
        let fluid_sum = |h: &[f64]| -> f64 {
            h.iter()
                .zip(&bed.solid)
                .filter(|(_, s)| !**s)
                .map(|(h, _)| h)
                .sum()
        };
        for (k, r) in self.releases.iter().enumerate() {
            let before = fluid_sum(&mass.h);
            r.place(&site, &mut mass)?;
            let volume = (fluid_sum(&mass.h) - before) * georef.cellsize * dy;
            // A release that places nothing (outside the grid, between cell centres, at a
            // non-finite position, an empty range) is a mistake, not an empty run.
            if !(volume.is_finite() && volume > 0.0) {
                return Err(Keyed::input(format!(
                    "invalid [[release]] {} in the scene: it places a volume of {volume} m^3 \
                     (valid: a release that covers at least one fluid cell centre of the grid, \
                     at finite positions, with min < max)",
                    k + 1
                )));
            }
            release_volumes.push(volume);
        }
        let erodible = match &self.entrainment {
            Some(e) => Some(e.depths(&site)?),
            None => None,
        };
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                if bed.solid[k] {
                    grid.set_solid(i, j, true)?;
                    continue;
                }
                let c = if mass.h[k] > 0.0 {
                    Cell {
                        h: mass.h[k],
                        hu: mass.mu[k],
                        hv: mass.mv[k],
                    }
                } else {
                    Cell::default()
                };
                grid.set(i, j, c)?;
            }
        }
        if let Some(depths) = erodible {
            grid.set_erodible(depths)?;
        }
        let run = &self.run;
        if !(run.t_end.is_finite() && run.t_end > 0.0) {
            return Err(invalid("t_end", run.t_end, "a finite t_end > 0 s"));
        }
        limits::STEP.check("probe_interval", run.probe_interval)?;
        if let Some(every) = run.checkpoint_interval {
            limits::STEP.check("checkpoint_interval", every)?;
        }
        let mut previous = 0.0_f64;
        for (k, &t) in run.snapshot_times.iter().enumerate() {
            if !(t > previous && t <= run.t_end) {
                return Err(Keyed::input(format!(
                    "invalid run.snapshot_times[{k}] in the scene: {t} (valid: {previous} < t <= t_end = {} s, each time later than the one before)",
                    run.t_end
                )));
            }
            previous = t;
        }
        for p in &self.probes {
            let inside = p.x >= georef.xll
                && p.x <= georef.xll + nx as f64 * georef.cellsize
                && p.y >= georef.yll
                && p.y <= georef.yll + ny as f64 * dy;
            if !inside {
                return Err(Keyed::input(format!(
                    "invalid probe {}: ({}, {}) is outside the grid",
                    p.name, p.x, p.y
                )));
            }
        }
        feasible::check(self, &model, &grid)?;
        let crs = match &self.terrain {
            Terrain::Dem { path, prj, .. } if is_geotiff(path) => {
                if let Some(p) = prj {
                    return Err(Keyed::input(format!(
                        "invalid [terrain] prj = {:?}: a GeoTIFF DEM ({}) carries its coordinate \
                         system in its GeoKeys (valid: no prj with a .tif DEM; prj is for .asc)",
                        p.display(),
                        path.display()
                    )));
                }
                Some(Crs::GeoKeys(geotiff::read_keys(&base.join(path))?))
            }
            Terrain::Dem { path, prj, .. } => {
                let given = prj.is_some();
                let prj = match prj {
                    Some(p) => base.join(p),
                    None => base.join(path).with_extension("prj"),
                };
                if !given && !prj.exists() {
                    None
                } else {
                    let wkt = crate::io::input::read_text(
                        &prj,
                        "coordinate system",
                        crate::io::input::MAX_TEXT_BYTES,
                    )?;
                    Some(Crs::Wkt(wkt))
                }
            }
            _ => None,
        };
        Ok(Built {
            scene: self.clone(),
            grid,
            georef,
            dy,
            model,
            solid: bed.solid,
            crs,
            release_volumes,
        })
    }

    /// The scene's model in the scalar `T`: the scheme and the dispersive part of its
    /// numerics ([`Numerics::scheme`], [`Numerics::dispersion`]), the physics of its material
    /// ([`Material::physics`]), its boundaries ([`BoundarySpec::boundaries`]) and `run.dt_max`.
    /// [`Scene::build`] uses it for f64, a kernel run in f32 for f32, so both get the same model.
    pub fn model<T: Real>(&self) -> Result<Model<AnyConfig<T>>, Failure> {
        Ok(self.model_keyed()?)
    }

    fn model_keyed<T: Real>(&self) -> Result<Model<AnyConfig<T>>, Keyed> {
        let n = &self.numerics;
        let phys = self.material.physics::<T>(n.h_dry)?;
        let law = *phys.friction();
        let law = match &self.entrainment {
            Some(e) => {
                // Checked under its scene key first; the kernel checks it again.
                limits::ENTRAINMENT_RATE.check("rate", e.rate)?;
                Entraining::new(law, T::from_f64(e.rate))?
            }
            None => Entraining::off(law),
        };
        let model = Model::new(
            n.scheme()?,
            phys.with_friction(law),
            n.dispersion()?,
            self.boundaries.boundaries()?,
        );
        Ok(model.with_dt_max(T::from_f64(self.run.dt_max))?)
    }

    /// z_b of an analytic terrain at (x, y) (m).
    pub fn bed_at(&self, x: f64, y: f64) -> Result<f64, Failure> {
        Ok(self.terrain.at(x, y)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RITTER: &str = r#"
name = "t"
[grid]
nx = 10
ny = 1
dx = 0.5
[terrain]
kind = "flat"
[material]
kind = "water"
[[release]]
shape = "box"
x_min = 0.0
x_max = 2.5
depth = 1.0
[boundaries]
west = "open"
east = { inflow = [[0.0, 0.5, 0.2], [10.0, 1.0, 0.4]] }
[run]
t_end = 1.0
[[probe]]
name = "dam"
x = 2.5
y = 0.25
"#;

    #[test]
    fn the_pressure_keys_switch_and_are_validated_by_name() {
        let s = Scene::from_toml(RITTER, "t").unwrap();
        assert_eq!(s.numerics.pressure, Pressure::Hydrostatic);
        let b = s.build(Path::new(".")).unwrap();
        assert_eq!(b.model.dispersion(), &AnyDispersion::Hydrostatic);
        let with = |keys: &str| {
            Scene::from_toml(
                &RITTER.replace("[run]", &format!("[numerics]\n{keys}\n[run]")),
                "t",
            )
            .unwrap()
            .build(Path::new("."))
        };
        let b = with("pressure = \"boussinesq\"\nalpha = 4.0\nnh_sweeps = 2").unwrap();
        let AnyDispersion::Boussinesq(nh) = b.model.dispersion() else {
            panic!("not dispersive");
        };
        assert_eq!((nh.alpha(), nh.sweeps()), (4.0, 2));
        for (keys, name) in [
            ("alpha = 0.0", "alpha"),
            ("nh_sweeps = 0", "nh_sweeps"),
            ("nh_sweeps = 65", "nh_sweeps"),
            ("nh_off_depth = -1.0", "nh_off_depth"),
            ("nh_off_froude = 0.0", "nh_off_froude"),
            ("nh_break_slope = 0.0", "nh_break_slope"),
            ("nh_break_froude = 0.5", "nh_break_froude"),
        ] {
            let e = with(&format!("pressure = \"boussinesq\"\n{keys}"))
                .err()
                .unwrap();
            assert!(e.message.contains(name), "{keys}: {}", e.message);
            // Validated whatever the pressure.
            assert!(with(keys).is_err(), "{keys}");
        }
        assert!(
            Scene::from_toml(
                &RITTER.replace("[run]", "[numerics]\npressure = \"nh\"\n[run]"),
                "t"
            )
            .is_err()
        );
    }

    #[test]
    fn a_scene_builds_and_rejects_what_is_wrong() {
        let s = Scene::from_toml(RITTER, "t").unwrap();
        let b = s.build(Path::new(".")).unwrap();
        assert_eq!(b.grid.size(), (10, 1));
        assert_eq!(b.grid.cells()[4].h, 1.0);
        assert_eq!(b.grid.cells()[5].h, 0.0);
        assert!(matches!(
            b.model.boundaries().east,
            talus_kernel::fv::Bc::Inflow(_)
        ));
        // Round trip through TOML.
        assert_eq!(Scene::from_toml(&s.to_toml(), "again").unwrap(), s);
        // Unknown keys, bad values, probes outside.
        assert!(Scene::from_toml(&RITTER.replace("dx = 0.5", "dx = 0.5\ndz = 1"), "t").is_err());
        let bad = Scene::from_toml(&RITTER.replace("depth = 1.0", "depth = -1.0"), "t").unwrap();
        let e = bad.build(Path::new(".")).err().unwrap();
        assert_eq!(e.code, 2);
        assert!(e.message.contains("depth"), "{}", e.message);
        let bad = Scene::from_toml(&RITTER.replace("x = 2.5", "x = 99.0"), "t").unwrap();
        assert!(bad.build(Path::new(".")).is_err());
        let bad =
            Scene::from_toml(&RITTER.replace("[0.0, 0.5, 0.2]", "[0.0, 0.5, 0.0]"), "t").unwrap();
        assert!(bad.build(Path::new(".")).is_err());
    }

    /// A DEM with a NODATA block: rejected by default with a message that names the key to
    /// set; with `nodata = "wall"` the block is solid. A dam break inside walls then conserves
    /// its volume to round-off, no water enters the block, and the output raster writes the
    /// block as NODATA.
    #[test]
    fn nodata_is_rejected_or_becomes_a_wall() {
        let dir = std::env::temp_dir().join(format!("talus-nodata-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut rows = Vec::new();
        for j in 0..6 {
            let row: Vec<&str> = (0..12)
                .map(|i| {
                    if (5..7).contains(&i) && j < 4 {
                        "-9999"
                    } else {
                        "0"
                    }
                })
                .collect();
            rows.push(row.join(" "));
        }
        let dem = format!(
            "ncols 12\nnrows 6\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n{}\n",
            rows.join("\n")
        );
        std::fs::write(dir.join("dem.asc"), dem).unwrap();
        let scene = |nodata: &str| {
            format!(
                "name = \"w\"\n[terrain]\nkind = \"dem\"\npath = \"dem.asc\"\n{nodata}\n\
                 [material]\nkind = \"water\"\n[[release]]\nshape = \"box\"\nx_min = 0.0\n\
                 x_max = 6.0\ny_min = 0.0\ny_max = 6.0\ndepth = 1.0\n[boundaries]\n\
                 west = \"wall\"\neast = \"wall\"\nsouth = \"wall\"\nnorth = \"wall\"\n\
                 [run]\nt_end = 2.0\n"
            )
        };
        let e = Scene::from_toml(&scene(""), "t")
            .unwrap()
            .build(&dir)
            .err()
            .unwrap();
        assert!(e.message.contains("terrain.nodata"), "{}", e.message);
        let s = Scene::from_toml(&scene("nodata = \"wall\""), "t").unwrap();
        let mut b = s.build(&dir).unwrap();
        let (nx, _) = b.grid.size();
        let walls: Vec<usize> = (0..b.solid.len()).filter(|&k| b.solid[k]).collect();
        assert_eq!(walls.len(), 8);
        // The release box covers columns 0..6: the wall cells in it hold nothing.
        assert!(walls.iter().all(|&k| b.grid.cells()[k].h == 0.0));
        let v0: f64 = b.grid.cells().iter().map(|c| c.h).sum();
        for _ in 0..400 {
            b.model.step(&mut b.grid, 0.05).unwrap();
        }
        let v1: f64 = b.grid.cells().iter().map(|c| c.h).sum();
        assert!((v1 - v0).abs() < 1e-12 * v0, "{v0} -> {v1}");
        assert!(walls.iter().all(|&k| b.grid.cells()[k].h == 0.0));
        // The water went round the block through the gap (rows 4 and 5) to the east.
        assert!(
            b.grid.cells()[nx - 1].h > 0.1,
            "{}",
            b.grid.cells()[nx - 1].h
        );
        let depth: Vec<f64> = b.grid.cells().iter().map(|c| c.h).collect();
        let r = b.depth_raster(&depth);
        assert!(walls.iter().all(|&k| r.data[k].is_nan()));
        assert!(r.to_asc().contains("-9999"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
