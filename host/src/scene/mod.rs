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
//! [material]      # kind = "water" | "granular" | "coulomb" | "constant-k"
//! kind = "water"
//! [[release]]     # shape = "box" | "solitary" | "cylinder" | "lake" | "raster"; any number
//! shape = "box"
//! [boundaries]    # "wall" | "open" | { inflow = [[t, q, h], ...] } for west, east, south, north
//! [numerics]      # flux, reconstruction, cfl, h_dry; pressure, alpha, nh_sweeps, nh_off_*
//! [run]           # t_end, max_steps, probe_interval, map
//! [[probe]]       # name, x, y
//! ```
//!
//! Units are SI, angles in degrees. Positions are in the scene's frame: the grid's lower-left
//! corner is (x0, y0) (for a DEM, its georeferenced corner), cell (i, j) has its centre at
//! (x0 + (i + ½) dx, y0 + (j + ½) dy). Unknown keys are errors, so a typo is never silently
//! ignored. [`Scene::build`] validates everything through the kernel's validated types.

pub mod cases;

use crate::failure::Failure;
use crate::fv::HostGrid;
use crate::fv::any::{AnyConfig, AnyDispersion, AnyEarth, AnyFriction, AnyRecon, AnyRiemann};
use crate::io::raster::{Georef, Raster};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use talus_kernel::fv::{
    Bc, Boundaries, Boussinesq, Cell, ConstantK, Coulomb, Granular, Hydrograph, Model, Physics,
    Scheme,
};
use talus_kernel::{Error, Real, limits};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// A scene as read from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
}

/// The grid of an analytic terrain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y (1 for a 1-D case).
    pub ny: usize,
    /// Cell size along x (m).
    pub dx: f64,
    /// Cell size along y (m); default dx.
    #[serde(default)]
    pub dy: Option<f64>,
    /// x of the lower-left corner (m).
    #[serde(default)]
    pub x0: f64,
    /// y of the lower-left corner (m).
    #[serde(default)]
    pub y0: f64,
}

impl Default for GridSpec {
    fn default() -> Self {
        GridSpec {
            nx: 1,
            ny: 1,
            dx: 1.0,
            dy: None,
            x0: 0.0,
            y0: 0.0,
        }
    }
}

/// The bed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Terrain {
    /// z_b = elevation.
    Flat {
        /// (m)
        #[serde(default)]
        elevation: f64,
    },
    /// An inclined plane falling along +x at `slope_x_deg` and along +y at `slope_y_deg`:
    /// z_b = elevation − tan(slope_x) x − tan(slope_y) y.
    Plane {
        /// z_b at x = y = 0 (m).
        #[serde(default)]
        elevation: f64,
        /// Slope along x (degrees, positive falling towards +x).
        #[serde(default)]
        slope_x_deg: f64,
        /// Slope along y (degrees).
        #[serde(default)]
        slope_y_deg: f64,
    },
    /// A plane falling along +x at `slope_deg` down to `x_break`, flat beyond: a slope that runs
    /// out onto a horizontal floor at elevation 0.
    SlopeToFlat {
        /// Slope (degrees).
        slope_deg: f64,
        /// Where the slope meets the floor (m).
        x_break: f64,
    },
    /// A base plane with Gaussian bumps z = height exp(−r²/(2 radius²)).
    Bumps {
        /// z_b at x = y = 0 (m).
        #[serde(default)]
        elevation: f64,
        /// Slope of the base plane along x (degrees).
        #[serde(default)]
        slope_x_deg: f64,
        /// The bumps.
        bumps: Vec<Bump>,
    },
    /// A DEM (ESRI ASCII grid), path relative to the scene file, optionally cropped to
    /// columns [i0, i1) and rows [j0, j1), counted from the south-west corner.
    Dem {
        /// The `.asc` file.
        path: PathBuf,
        /// [i0, i1, j0, j1].
        #[serde(default)]
        crop: Option<[usize; 4]>,
        /// What NODATA cells inside the grid are (default: an error).
        #[serde(default)]
        nodata: Nodata,
    },
}

/// What a DEM's NODATA cells inside the grid become.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Nodata {
    /// NODATA inside the grid is an error (crop it away).
    #[default]
    Reject,
    /// Solid rock: the bed there is [`WALL_RISE`] above the highest valid cell, so that a flow
    /// meets a reflecting wall (the hydrostatic reconstruction lets no mass onto a bed above its
    /// surface). Releases skip these cells, and the output rasters write them as NODATA.
    Wall,
}

/// How far above the highest valid DEM cell a NODATA wall stands (m): far more than any flow's
/// run-up u²/(2g) (1000 m is 140 m/s).
pub const WALL_RISE: f64 = 1000.0;

/// One Gaussian bump.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bump {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Height (m).
    pub height: f64,
    /// Standard deviation (m).
    pub radius: f64,
}

/// The flowing material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Material {
    /// Water: K = 1, no bed friction.
    Water {
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        g: f64,
    },
    /// A dry granular material: K active/passive from φ_int and φ_bed (eq. 41), Coulomb friction
    /// with φ_bed.
    Granular {
        /// Internal friction angle (degrees).
        phi_int_deg: f64,
        /// Bed friction angle (degrees), ≤ φ_int.
        phi_bed_deg: f64,
        /// Regularisation of the active/passive switch (m/s).
        #[serde(default)]
        k_delta: Option<f64>,
        /// Speed below which K relaxes to its at-rest value (m/s).
        #[serde(default)]
        k_rest_speed: Option<f64>,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        g: f64,
    },
    /// A fixed K with Coulomb friction (K = 1: the isotropic model of Mangeney et al. 2000).
    Coulomb {
        /// Earth pressure coefficient.
        k: f64,
        /// Bed friction angle (degrees).
        phi_bed_deg: f64,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        g: f64,
    },
    /// A fixed K without friction.
    ConstantK {
        /// Earth pressure coefficient.
        k: f64,
        /// Gravity (m/s²).
        #[serde(default = "default_g")]
        g: f64,
    },
}

fn default_g() -> f64 {
    talus_kernel::flow::G
}

/// A shape of initial mass, at rest unless a velocity is given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Release {
    /// Depth `depth` over x ∈ [x_min, x_max], y ∈ [y_min, y_max] (cell centres inside).
    Box {
        /// (m)
        x_min: f64,
        /// (m)
        x_max: f64,
        /// (m); default: everywhere in y.
        #[serde(default = "neg_inf")]
        y_min: f64,
        /// (m)
        #[serde(default = "pos_inf")]
        y_max: f64,
        /// Depth (m).
        depth: f64,
        /// Initial velocity along x (m/s).
        #[serde(default)]
        u: f64,
        /// Initial velocity along y (m/s).
        #[serde(default)]
        v: f64,
    },
    /// A solitary wave of eq. (66) travelling towards +x, crest at `x`, on still water of depth
    /// `depth`: h = depth y(χ), χ = |x − x_c|/x0, hu = c (h − depth), c = F0 (g depth)^½, with
    /// the Froude number F0 (F0² > K, F0 > 1), the earth pressure coefficient `k` (default 1:
    /// Serre-Green-Naghdi's wave for α = 3) and α (default 3): `talus_kernel::exact::solitary`.
    /// It is added over the whole grid (a 1-D wave; y is not used).
    Solitary {
        /// Crest (m).
        x: f64,
        /// Depth of the still water (m).
        depth: f64,
        /// F0 = c / (g depth)^½.
        froude: f64,
        /// K of eq. (66).
        #[serde(default = "one")]
        k: f64,
        /// α of eq. (66).
        #[serde(default = "three")]
        alpha: f64,
    },
    /// Depth `depth` within `radius` of (x, y).
    Cylinder {
        /// Centre (m).
        x: f64,
        /// Centre (m).
        y: f64,
        /// Radius (m).
        radius: f64,
        /// Depth (m).
        depth: f64,
    },
    /// Water up to the level `level`: h = max(0, level − z_b) (a lake at rest).
    Lake {
        /// Free-surface elevation (m).
        level: f64,
    },
    /// Depths from a raster on the terrain's grid (a DEM's release area), path relative to the
    /// scene file; NODATA and negative values are dry.
    Raster {
        /// The `.asc` file.
        path: PathBuf,
    },
}

fn neg_inf() -> f64 {
    f64::NEG_INFINITY
}
fn pos_inf() -> f64 {
    f64::INFINITY
}

/// A boundary condition as written in a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum BcSpec {
    /// `"wall"` or `"open"`.
    Named(BcName),
    /// `{ inflow = [[t, q, h], ...] }`: discharge per unit width q (m²/s) and depth h (m) at
    /// times t (s).
    Inflow {
        /// The hydrograph points.
        inflow: Vec<[f64; 3]>,
    },
}

/// A named boundary condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BcName {
    /// Reflecting wall.
    Wall,
    /// Transmissive.
    Open,
}

impl Default for BcSpec {
    fn default() -> Self {
        BcSpec::Named(BcName::Wall)
    }
}

/// The four boundaries; walls by default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// x = x0.
    #[serde(default)]
    pub west: BcSpec,
    /// x = x0 + nx dx.
    #[serde(default)]
    pub east: BcSpec,
    /// y = y0.
    #[serde(default)]
    pub south: BcSpec,
    /// y = y0 + ny dy.
    #[serde(default)]
    pub north: BcSpec,
}

/// The numerical scheme.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// `hll` or `hllc`.
    #[serde(default)]
    pub flux: AnyRiemann,
    /// `first-order`, `minmod`, `van-leer` or `superbee` (the last three are MUSCL).
    #[serde(default)]
    pub reconstruction: AnyRecon,
    /// Courant number, ≤ 0.5.
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Depth below which a cell is dry (m).
    #[serde(default = "default_h_dry")]
    pub h_dry: f64,
    /// The vertical stress: `hydrostatic` (default) or `boussinesq` (the nonhydrostatic
    /// correction of eqs. 29-32, [`talus_kernel::fv::nh`]).
    #[serde(default)]
    pub pressure: Pressure,
    /// The dispersion coefficient α of the Boussinesq correction (eq. 62; 3: the paper's theory,
    /// 4: Denlinger & Iverson), 0.01 ≤ α ≤ 100.
    #[serde(default = "default_alpha")]
    pub alpha: f64,
    /// Line sweeps per elliptic solve, 1 ≤ nh_sweeps ≤ 64.
    #[serde(default = "default_nh_sweeps")]
    pub nh_sweeps: u32,
    /// The correction is switched off where a cell or a neighbour is not deeper than this (m);
    /// default: at dry margins only.
    #[serde(default)]
    pub nh_off_depth: f64,
    /// ... and where the Froude number |u|/(g h)^½ exceeds this (a breaking front); default:
    /// never (1000).
    #[serde(default = "default_nh_off_froude")]
    pub nh_off_froude: f64,
}

/// The vertical stress of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Pressure {
    /// Hydrostatic (the shallow-water closure).
    #[default]
    Hydrostatic,
    /// With the Boussinesq-type nonhydrostatic correction.
    Boussinesq,
}

fn one() -> f64 {
    1.0
}
fn three() -> f64 {
    3.0
}
fn default_alpha() -> f64 {
    3.0
}
fn default_nh_sweeps() -> u32 {
    4
}
fn default_nh_off_froude() -> f64 {
    limits::FROUDE.hi
}

fn default_cfl() -> f64 {
    0.45
}
fn default_h_dry() -> f64 {
    1e-8
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            flux: AnyRiemann::default(),
            reconstruction: AnyRecon::default(),
            cfl: default_cfl(),
            h_dry: default_h_dry(),
            pressure: Pressure::default(),
            alpha: default_alpha(),
            nh_sweeps: default_nh_sweeps(),
            nh_off_depth: 0.0,
            nh_off_froude: default_nh_off_froude(),
        }
    }
}

/// How long to run and what to record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// End time (s).
    pub t_end: f64,
    /// Step budget.
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
    /// Probes are recorded every `probe_interval` seconds (and at the start and the end).
    #[serde(default = "default_probe_interval")]
    pub probe_interval: f64,
    /// Largest time step (s).
    #[serde(default = "default_dt_max")]
    pub dt_max: f64,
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
}

impl Built {
    /// The bed pressure head (τ_zz)_b/(ρ g) (m) of every cell of the current state, row-major:
    /// h, and with the Boussinesq correction (g h + p_nh)/g with p_nh solved for the current
    /// state (eq. 32 at the bed, clamped at 0: [`Physics::bed_pressure`]) on a copy of the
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
/// scene file (`invalid depth in the scene: ...`), not by a command-line flag as
/// [`Failure`]'s conversion of a kernel [`Error`] does for the steady commands.
#[derive(Debug)]
struct Keyed(Failure);

impl From<Error> for Keyed {
    fn from(e: Error) -> Self {
        Keyed(match e {
            Error::InvalidParameter { name, value, valid } => Failure::input(format!(
                "invalid {name} in the scene: {} (valid: {valid})",
                talus_kernel::error::Number(value)
            )),
            other => Failure::from(other),
        })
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
            Failure::input(format!("{source}: {}", msg.trim()))
        })
    }

    /// Reads a scene file.
    pub fn read(path: &Path) -> Result<Scene, Failure> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::input(format!("cannot read {}: {e}", path.display())))?;
        Scene::from_toml(&text, &path.display().to_string())
    }

    /// The scene as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Validates the scene and sets it up; relative paths are resolved against `base`.
    pub fn build(&self, base: &Path) -> Result<Built, Failure> {
        Ok(self.build_keyed(base)?)
    }

    fn build_keyed(&self, base: &Path) -> Result<Built, Keyed> {
        let (nx, ny, georef, dy, zb, solid) = self.terrain(base)?;
        let mut grid = HostGrid::new(nx, ny, georef.cellsize, dy, zb)?;
        let centre = |i: usize, j: usize| {
            (
                georef.xll + (i as f64 + 0.5) * georef.cellsize,
                georef.yll + (j as f64 + 0.5) * dy,
            )
        };
        // Releases add up; velocities are depth-weighted.
        let n = nx * ny;
        let (mut h, mut mu, mut mv) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for r in &self.releases {
            match r {
                Release::Box {
                    x_min,
                    x_max,
                    y_min,
                    y_max,
                    depth,
                    u,
                    v,
                } => {
                    limits::DEPTH.check("depth", *depth)?;
                    limits::SPEED.check("u", *u)?;
                    limits::SPEED.check("v", *v)?;
                    for j in 0..ny {
                        for i in 0..nx {
                            let (x, y) = centre(i, j);
                            if x >= *x_min && x <= *x_max && y >= *y_min && y <= *y_max {
                                let k = j * nx + i;
                                h[k] += depth;
                                mu[k] += depth * u;
                                mv[k] += depth * v;
                            }
                        }
                    }
                }
                Release::Solitary {
                    x: xc,
                    depth,
                    froude,
                    k,
                    alpha,
                } => {
                    limits::DEPTH.check("depth", *depth)?;
                    limits::ALPHA.check("alpha", *alpha)?;
                    if !(k.is_finite() && *k > 0.0 && *k <= 100.0) {
                        return Err(invalid("k", *k, "0 < k <= 100"));
                    }
                    if !(froude.is_finite()
                        && *froude > 1.0
                        && froude * froude > *k
                        && *froude < 10.0)
                    {
                        return Err(invalid(
                            "froude",
                            *froude,
                            "1 < froude < 10 and froude^2 > k (eq. 66)",
                        ));
                    }
                    let g = self.physics_keyed::<f64>()?.g();
                    let c = froude * (g * depth).sqrt();
                    let x0 = talus_kernel::exact::solitary_length_scale(*froude) * depth;
                    for j in 0..ny {
                        for i in 0..nx {
                            let (x, _) = centre(i, j);
                            let y = talus_kernel::exact::solitary(
                                *froude,
                                *k,
                                *alpha,
                                (x - xc).abs() / x0,
                            );
                            let k = j * nx + i;
                            h[k] += depth * y;
                            mu[k] += c * depth * (y - 1.0);
                        }
                    }
                }
                Release::Cylinder {
                    x: xc,
                    y: yc,
                    radius,
                    depth,
                } => {
                    limits::DEPTH.check("depth", *depth)?;
                    limits::DX.check("radius", *radius)?;
                    for j in 0..ny {
                        for i in 0..nx {
                            let (x, y) = centre(i, j);
                            if (x - xc).powi(2) + (y - yc).powi(2) <= radius * radius {
                                h[j * nx + i] += depth;
                            }
                        }
                    }
                }
                Release::Lake { level } => {
                    limits::ELEVATION.check("level", *level)?;
                    for (k, hk) in h.iter_mut().enumerate() {
                        *hk += (level - grid.bed()[k]).max(0.0);
                    }
                }
                Release::Raster { path } => {
                    let p = base.join(path);
                    let mut r = Raster::read(&p)?;
                    if let Terrain::Dem {
                        crop: Some([i0, i1, j0, j1]),
                        ..
                    } = self.terrain
                    {
                        r = r.crop((i0, i1), (j0, j1))?;
                    }
                    if (r.ncols, r.nrows) != (nx, ny)
                        || (r.georef.xll - georef.xll).abs() > 1e-6 * georef.cellsize
                        || (r.georef.yll - georef.yll).abs() > 1e-6 * georef.cellsize
                    {
                        return Err(Keyed::input(format!(
                            "{}: the release raster is not on the terrain's grid",
                            p.display()
                        )));
                    }
                    for (hk, v) in h.iter_mut().zip(&r.data) {
                        if v.is_finite() && *v > 0.0 {
                            *hk += v;
                        }
                    }
                }
            }
        }
        // No release on a wall.
        for (k, _) in solid.iter().enumerate().filter(|(_, s)| **s) {
            (h[k], mu[k], mv[k]) = (0.0, 0.0, 0.0);
        }
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                let c = if h[k] > 0.0 {
                    Cell {
                        h: h[k],
                        hu: mu[k],
                        hv: mv[k],
                    }
                } else {
                    Cell::default()
                };
                grid.set(i, j, c)?;
            }
        }
        let scheme = self.scheme::<f64>()?;
        let physics = self.physics::<f64>()?;
        let boundaries = Boundaries {
            west: bc(&self.boundaries.west)?,
            east: bc(&self.boundaries.east)?,
            south: bc(&self.boundaries.south)?,
            north: bc(&self.boundaries.north)?,
        };
        let run = &self.run;
        if !(run.t_end.is_finite() && run.t_end > 0.0) {
            return Err(invalid("t_end", run.t_end, "a finite t_end > 0 s"));
        }
        limits::STEP.check("probe_interval", run.probe_interval)?;
        limits::STEP.check("dt_max", run.dt_max)?;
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
        let n = &self.numerics;
        // Validated whatever the pressure, so that a typo in a value never waits for the switch.
        let nh = Boussinesq::new(n.alpha)?
            .with_sweeps(n.nh_sweeps)?
            .with_switch_off(n.nh_off_depth, n.nh_off_froude)?;
        let (disp, grid) = match n.pressure {
            Pressure::Hydrostatic => (AnyDispersion::Hydrostatic, grid),
            Pressure::Boussinesq => (AnyDispersion::Boussinesq(nh), grid.with_dispersion()),
        };
        let model = Model::new(scheme, physics, disp, boundaries).with_dt_max(run.dt_max)?;
        Ok(Built {
            scene: self.clone(),
            grid,
            georef,
            dy,
            model,
            solid,
        })
    }

    /// The physics of the scene's material and numerics in the scalar `T` (angles converted
    /// from degrees in f64, then rounded to `T`): [`Scene::build`] uses it for f64, a kernel run in
    /// f32 for f32, so both get the same material.
    pub fn physics<T: Real>(&self) -> Result<Physics<T, AnyEarth<T>, AnyFriction<T>>, Failure> {
        Ok(self.physics_keyed()?)
    }

    fn physics_keyed<T: Real>(&self) -> Result<Physics<T, AnyEarth<T>, AnyFriction<T>>, Keyed> {
        let f = T::from_f64;
        let h_dry = f(self.numerics.h_dry);
        let coulomb = |phi_bed_deg: f64| -> Result<Coulomb<T>, Keyed> {
            limits::PHI.check("phi_bed", phi_bed_deg * DEG)?;
            Ok(Coulomb::new(f((phi_bed_deg * DEG).tan()))?)
        };
        Ok(match self.material {
            Material::Water { g } => Physics::new(f(g), AnyEarth::Water, AnyFriction::None, h_dry)?,
            Material::Granular {
                phi_int_deg,
                phi_bed_deg,
                k_delta,
                k_rest_speed,
                g,
            } => {
                let mut e = Granular::from_angles(f(phi_int_deg * DEG), f(phi_bed_deg * DEG))?;
                if let Some(d) = k_delta {
                    e = e.with_delta(f(d))?;
                }
                if let Some(r) = k_rest_speed {
                    e = e.with_rest_speed(f(r))?;
                }
                let c = coulomb(phi_bed_deg)?;
                Physics::new(f(g), AnyEarth::Granular(e), AnyFriction::Coulomb(c), h_dry)?
            }
            Material::Coulomb { k, phi_bed_deg, g } => Physics::new(
                f(g),
                AnyEarth::Constant(ConstantK::new(f(k))?),
                AnyFriction::Coulomb(coulomb(phi_bed_deg)?),
                h_dry,
            )?,
            Material::ConstantK { k, g } => Physics::new(
                f(g),
                AnyEarth::Constant(ConstantK::new(f(k))?),
                AnyFriction::None,
                h_dry,
            )?,
        })
    }

    /// The scheme of the scene in the scalar `T`.
    pub fn scheme<T: Real>(&self) -> Result<Scheme<T, AnyRiemann, AnyRecon>, Failure> {
        let n = &self.numerics;
        Scheme::new(n.flux, n.reconstruction, T::from_f64(n.cfl)).map_err(|e| Keyed::from(e).0)
    }

    /// (nx, ny, georef, dy, z_b row-major from the south, the wall mask).
    #[allow(clippy::type_complexity)]
    fn terrain(
        &self,
        base: &Path,
    ) -> Result<(usize, usize, Georef, f64, Vec<f64>, Vec<bool>), Keyed> {
        if let Terrain::Dem { path, crop, nodata } = &self.terrain {
            let p = base.join(path);
            let mut r = Raster::read(&p)?;
            if let Some([i0, i1, j0, j1]) = crop {
                r = r.crop((*i0, *i1), (*j0, *j1))?;
            }
            let solid: Vec<bool> = r.data.iter().map(|v| !v.is_finite()).collect();
            if let Some(k) = solid.iter().position(|&s| s) {
                match nodata {
                    Nodata::Reject => {
                        return Err(Keyed::input(format!(
                            "{}: NODATA at column {}, row {} inside the grid (crop it away, or \
                             set terrain.nodata = \"wall\")",
                            p.display(),
                            k % r.ncols,
                            k / r.ncols
                        )));
                    }
                    Nodata::Wall => {
                        let top = r
                            .data
                            .iter()
                            .copied()
                            .filter(|v| v.is_finite())
                            .fold(f64::NEG_INFINITY, f64::max);
                        if !top.is_finite() {
                            return Err(Keyed::input(format!(
                                "{}: the grid holds no valid elevation",
                                p.display()
                            )));
                        }
                        for (z, s) in r.data.iter_mut().zip(&solid) {
                            if *s {
                                *z = top + WALL_RISE;
                            }
                        }
                    }
                }
            }
            let dy = r.georef.cellsize;
            return Ok((r.ncols, r.nrows, r.georef, dy, r.data, solid));
        }
        let g = self.grid;
        if g.nx == 0 || g.ny == 0 || g.nx * g.ny > 50_000_000 {
            return Err(invalid(
                "nx",
                g.nx as f64,
                "1 <= nx, ny and nx * ny <= 5e7 cells",
            ));
        }
        limits::DX.check("dx", g.dx)?;
        let dy = g.dy.unwrap_or(g.dx);
        limits::DX.check("dy", dy)?;
        let georef = Georef {
            xll: g.x0,
            yll: g.y0,
            cellsize: g.dx,
        };
        let mut zb = Vec::with_capacity(g.nx * g.ny);
        for j in 0..g.ny {
            for i in 0..g.nx {
                let x = g.x0 + (i as f64 + 0.5) * g.dx;
                let y = g.y0 + (j as f64 + 0.5) * dy;
                zb.push(self.bed_at(x, y)?);
            }
        }
        Ok((g.nx, g.ny, georef, dy, zb, vec![false; g.nx * g.ny]))
    }

    /// z_b of an analytic terrain at (x, y) (m).
    pub fn bed_at(&self, x: f64, y: f64) -> Result<f64, Failure> {
        Ok(self.bed_at_keyed(x, y)?)
    }

    fn bed_at_keyed(&self, x: f64, y: f64) -> Result<f64, Keyed> {
        let slope = |deg: f64, name: &'static str| -> Result<f64, Keyed> {
            if deg.is_finite() && deg.abs() < 89.0 {
                Ok((deg * DEG).tan())
            } else {
                Err(invalid(name, deg, "-89 < slope < 89 degrees"))
            }
        };
        Ok(match &self.terrain {
            Terrain::Flat { elevation } => *elevation,
            Terrain::Plane {
                elevation,
                slope_x_deg,
                slope_y_deg,
            } => {
                elevation
                    - slope(*slope_x_deg, "slope_x_deg")? * x
                    - slope(*slope_y_deg, "slope_y_deg")? * y
            }
            Terrain::SlopeToFlat { slope_deg, x_break } => {
                (x_break - x).max(0.0) * slope(*slope_deg, "slope_deg")?
            }
            Terrain::Bumps {
                elevation,
                slope_x_deg,
                bumps,
            } => {
                let mut z = elevation - slope(*slope_x_deg, "slope_x_deg")? * x;
                for b in bumps {
                    limits::DX.check("radius", b.radius)?;
                    let r2 = (x - b.x).powi(2) + (y - b.y).powi(2);
                    z += b.height * (-r2 / (2.0 * b.radius * b.radius)).exp();
                }
                z
            }
            Terrain::Dem { .. } => {
                return Err(Keyed::input(
                    "bed_at: a DEM terrain has no analytic bed".to_string(),
                ));
            }
        })
    }
}

fn bc(spec: &BcSpec) -> Result<Bc<f64>, Keyed> {
    Ok(match spec {
        BcSpec::Named(BcName::Wall) => Bc::Wall,
        BcSpec::Named(BcName::Open) => Bc::Open,
        BcSpec::Inflow { inflow } => Bc::Inflow(Hydrograph::new(inflow)?),
    })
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
        assert!(matches!(b.model.boundaries().east, Bc::Inflow(_)));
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
