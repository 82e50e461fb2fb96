//! `talus export-firmware`: a scene as a Rust module for a firmware build.
//!
//! The module holds the scene's terrain and initial state as constant tables (`ZB`, `H`, `HU`,
//! `HV`, `zb[j][i]` at cell (i, j), row 0 at the south edge), its grid as constants (`NX`, `NY`,
//! `DX`, `DY`) and its physics chosen as types: the kernel's Riemann solver, reconstruction,
//! earth-pressure law, friction law and dispersion become `type` aliases and the scene's
//! [`talus_kernel::fv::Config`] (`Scene`), with `model()` building the validated
//! [`talus_kernel::fv::Model`] and `init()` the grid (`SceneGrid`, with the dispersive part's
//! storage where the scene has one). A firmware binary that includes the module steps the grid
//! with exactly those types, so it compiles only the parts of the kernel the scene uses: a water
//! scene has neither the earth-pressure switch nor friction nor the nonhydrostatic solve in its
//! flash.
//!
//! The scene is built by [`Scene::build`] first, so the tables are the host's terrain and
//! releases, value for value (rounded to the firmware's scalar), and every parameter is checked
//! as it is for `talus run`. The module's functions validate again on the device: they return
//! the kernel's [`talus_kernel::Error`], never panic.

use crate::failure::Failure;
use crate::fv::any::AnyFriction;
use crate::io::output::write_atomic;
use crate::scene::cases;
use crate::scene::{BcName, BcSpec, Material, Pressure, Scene};
use crate::steady::numerics::ScalarKind;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use talus_kernel::fv::FrictionLaw;

/// The largest grid a firmware scene may have: 64 × 64 cells (a `Grid<f32, 64, 64>` is 160 KiB).
pub const MAX_CELLS: usize = 64 * 64;

/// Flags of `talus export-firmware`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExportArgs {
    /// The scene: a scene file (TOML), or the name of a canonical case (`talus case --list`).
    pub scene: String,
    /// The Rust module to write.
    #[arg(long)]
    pub out: PathBuf,
    /// The scalar of the tables and of the firmware's arithmetic.
    #[arg(long, value_enum, default_value_t = ScalarKind::F32)]
    pub scalar: ScalarKind,
}

/// The scene called `arg` with the directory its relative paths are resolved against: a file if
/// one exists at that path, otherwise a canonical case.
pub fn load(arg: &str) -> Result<(Scene, PathBuf), Failure> {
    let path = Path::new(arg);
    if path.is_file() {
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        return Ok((Scene::read(path)?, base));
    }
    match cases::scene(arg) {
        Some(s) => Ok((s, PathBuf::from("."))),
        None => Err(Failure::input(format!(
            "no scene file {arg} and no case of that name (talus case --list)"
        ))),
    }
}

/// A number as a Rust literal of the scalar: rounded to it, printed as the shortest text that
/// reads back to the same value.
pub(crate) fn lit(v: f64, scalar: ScalarKind) -> String {
    // Debug prints a float with a point or an exponent (`2.0`, `1e-10`), so the text is a float
    // literal, never an integer one.
    match scalar {
        ScalarKind::F32 | ScalarKind::Micromath => format!("{:?}", v as f32),
        // `render` refuses fixed point before writing anything.
        ScalarKind::F64 | ScalarKind::Fixed => format!("{v:?}"),
    }
}

/// `Ok` if the scalar holds `v`: finite after rounding, and not rounded to 0 unless it is 0;
/// else the error naming `key`, the value as given and the range of the scalar.
fn representable(key: &str, v: f64, scalar: ScalarKind) -> Result<(), Failure> {
    let (rounded, name, max, min) = match scalar {
        ScalarKind::F32 | ScalarKind::Micromath => (
            f64::from(v as f32),
            "f32",
            f64::from(f32::MAX),
            f64::from(f32::from_bits(1)),
        ),
        ScalarKind::F64 | ScalarKind::Fixed => (v, "f64", f64::MAX, f64::from_bits(1)),
    };
    if rounded.is_finite() && (rounded != 0.0 || v == 0.0) {
        Ok(())
    } else {
        Err(Failure::input(format!(
            "invalid {key} = {v:?} for an {name} firmware scene (valid: 0 or a finite value with \
             {min:e} <= |value| <= {max:e}, which {name} holds)"
        )))
    }
}

/// The literals of one module: each checked by [`representable`] as it is written, the first
/// value the scalar cannot hold kept for the error.
pub(crate) struct Literals {
    scalar: ScalarKind,
    bad: std::cell::RefCell<Option<Failure>>,
}

impl Literals {
    pub(crate) fn new(scalar: ScalarKind) -> Self {
        Literals {
            scalar,
            bad: std::cell::RefCell::new(None),
        }
    }

    /// `v` (the scene's `key`) as a literal of the scalar.
    pub(crate) fn lit(&self, key: &str, v: f64) -> String {
        if let Err(e) = representable(key, v, self.scalar) {
            self.bad.borrow_mut().get_or_insert(e);
        }
        lit(v, self.scalar)
    }

    /// `Ok` if every literal written was representable.
    pub(crate) fn finish(self) -> Result<(), Failure> {
        self.bad.into_inner().map_or(Ok(()), Err)
    }
}

fn table(out: &mut String, name: &str, doc: &str, values: &[f64], nx: usize, l: &Literals) {
    let _ = writeln!(out, "/// {doc}");
    let _ = writeln!(out, "pub static {name}: [[T; NX]; NY] = [");
    for (j, row) in values.chunks(nx).enumerate() {
        let items: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(i, &v)| l.lit(&format!("{name} of cell ({i}, {j})"), v))
            .collect();
        let _ = writeln!(out, "    [{}],", items.join(", "));
    }
    let _ = writeln!(out, "];");
}

fn bc_expr(edge: &str, spec: &BcSpec, l: &Literals) -> String {
    match spec {
        BcSpec::Named(BcName::Wall) => "Bc::Wall".into(),
        BcSpec::Named(BcName::Open) => "Bc::Open".into(),
        BcSpec::Named(BcName::Critical) => "Bc::Critical".into(),
        BcSpec::Discharge { discharge } => series(edge, "discharge", discharge, l),
        BcSpec::Level { level } => series(edge, "level", level, l),
        BcSpec::Wave { wave } => {
            let key = format!("boundaries.{edge}.wave");
            format!(
                "Bc::Wave(Wave::new({}, {}, {}, {})?)",
                l.lit(&key, wave.level),
                l.lit(&key, wave.amplitude),
                l.lit(&key, wave.period),
                l.lit(&key, wave.ramp)
            )
        }
        BcSpec::Inflow { inflow } => {
            let key = format!("boundaries.{edge}.inflow");
            let pts: Vec<String> = inflow
                .iter()
                .map(|[t, q, h]| {
                    format!(
                        "[{}, {}, {}]",
                        l.lit(&key, *t),
                        l.lit(&key, *q),
                        l.lit(&key, *h)
                    )
                })
                .collect();
            format!("Bc::Inflow(Hydrograph::new(&[{}])?)", pts.join(", "))
        }
    }
}

/// A discharge or level series (`kind`: "discharge" or "level", the name of its constructor).
fn series(edge: &str, kind: &str, points: &[[f64; 2]], l: &Literals) -> String {
    let key = format!("boundaries.{edge}.{kind}");
    let pts: Vec<String> = points
        .iter()
        .map(|[t, v]| format!("[{}, {}]", l.lit(&key, *t), l.lit(&key, *v)))
        .collect();
    format!(
        "Bc::{}(Series::{kind}(&[{}])?)",
        if kind == "level" {
            "Level"
        } else {
            "Discharge"
        },
        pts.join(", ")
    )
}

/// The parts of a model as Rust source: each part's type and the expression that makes it,
/// as `talus export-firmware` and `talus export-station` write them.
pub(crate) struct ModelParts {
    pub(crate) flux: &'static str,
    pub(crate) flux_value: &'static str,
    pub(crate) recon: &'static str,
    pub(crate) recon_value: &'static str,
    pub(crate) earth: String,
    pub(crate) earth_value: String,
    pub(crate) friction: String,
    pub(crate) friction_value: String,
    pub(crate) entrains: bool,
    pub(crate) boussinesq: bool,
    pub(crate) disp_ty: &'static str,
    pub(crate) disp_value: String,
}

impl ModelParts {
    /// The dispersive part's storage: the earth pressure coefficients per cell only for the
    /// granular switch, whose K follows the flow (8 B per cell in f32); a law with one K keeps
    /// none.
    pub(crate) fn scratch_ty(&self) -> &'static str {
        match (self.boussinesq, self.earth.starts_with("Granular")) {
            (false, _) => "()",
            (true, true) => "NhScratch<T, NX, NY>",
            (true, false) => "NhScratch<T, NX, NY, ()>",
        }
    }

    /// The names of the kernel's `fv` items the parts use.
    pub(crate) fn uses(&self) -> Vec<&str> {
        let mut words: Vec<&str> = Vec::new();
        for w in [
            self.flux,
            self.recon,
            &self.earth,
            &self.friction,
            self.disp_ty,
        ]
        .iter()
        .flat_map(|t| t.split(['<', '>', ',', ' ']))
        {
            if !w.is_empty() && w != "T" && !words.contains(&w) {
                words.push(w);
            }
        }
        words
    }

    /// The type aliases `Flux`, `Recon`, `Earth`, `Friction` and `Disp`.
    pub(crate) fn write_types(&self, w: &mut String) {
        let _ = writeln!(w, "/// The approximate Riemann solver.");
        let _ = writeln!(w, "pub type Flux = {};", self.flux);
        let _ = writeln!(w, "/// The reconstruction.");
        let _ = writeln!(w, "pub type Recon = {};", self.recon);
        let _ = writeln!(w, "/// The earth-pressure law (eqs. 39, 41).");
        let _ = writeln!(w, "pub type Earth = {};", self.earth);
        let _ = writeln!(w, "/// The bed friction law (eqs. 41, 43).");
        let _ = writeln!(w, "pub type Friction = {};", self.friction);
        let _ = writeln!(
            w,
            "/// The vertical stress: hydrostatic, or the Boussinesq correction of eqs. (29)-(32)."
        );
        let _ = writeln!(w, "pub type Disp = {};", self.disp_ty);
    }
}

/// The parts of the model of `material` and `numerics` whose friction law, as the host made
/// it, is `basal`; literals through `lits`.
pub(crate) fn model_parts(
    material: &Material,
    numerics: &crate::scene::Numerics,
    (law, growth): (&AnyFriction<f64>, f64),
    lits: &Literals,
) -> ModelParts {
    let l = |key: &str, v: f64| lits.lit(key, v);
    let n = numerics;
    let (flux, flux_value) = n.flux.rust();
    let (recon, recon_value) = n.reconstruction.rust();
    const DEG: f64 = std::f64::consts::PI / 180.0;
    let (earth, earth_value) = match *material {
        Material::Water { .. } => ("Water".to_string(), "Water".to_string()),
        Material::Granular {
            phi_int_deg,
            phi_bed_deg,
            k_delta,
            k_rest_speed,
            ..
        } => {
            let mut e = format!(
                "Granular::from_angles({}, {})?",
                l("material.phi_int_deg", phi_int_deg * DEG),
                l("material.phi_bed_deg", phi_bed_deg * DEG)
            );
            if let Some(d) = k_delta {
                e = format!("{e}.with_delta({})?", l("material.k_delta", d));
            }
            if let Some(r) = k_rest_speed {
                e = format!("{e}.with_rest_speed({})?", l("material.k_rest_speed", r));
            }
            ("Granular<T>".to_string(), e)
        }
        Material::Coulomb { k, .. }
        | Material::Voellmy { k, .. }
        | Material::MuI { k, .. }
        | Material::ConstantK { k, .. } => (
            "ConstantK<T>".to_string(),
            format!("ConstantK::new({})?", l("material.k", k)),
        ),
    };
    let (friction, friction_value) = match law {
        AnyFriction::None => ("Frictionless".to_string(), "Frictionless".to_string()),
        AnyFriction::Coulomb(c) => (
            "Coulomb<T>".to_string(),
            format!("Coulomb::new({})?", l("material.phi_bed_deg", c.tan_phi())),
        ),
        AnyFriction::Voellmy(v) => {
            let mut e = format!(
                "Voellmy::new({}, {})?",
                l("material.mu", v.mu()),
                l("material.xi", v.xi())
            );
            if v.yield_per_density() > 0.0 {
                e = format!(
                    "{e}.with_yield({})?",
                    l("material.yield_stress", v.yield_per_density())
                );
            }
            ("Voellmy<T>".to_string(), e)
        }
        AnyFriction::MuI(m) => {
            let (mu1, mu2, beta, len) = m.parameters();
            (
                "MuI<T>".to_string(),
                format!(
                    "MuI::new({}, {}, {}, {})?",
                    l("material.mu1", mu1),
                    l("material.mu2", mu2),
                    l("material.beta", beta),
                    l("material.l", len)
                ),
            )
        }
    };
    // A law that entrains is wrapped, and the grid carries the erodible layer.
    let entrains = growth > 0.0;
    let (friction, friction_value) = if entrains {
        (
            format!("Entraining<{friction}, T>"),
            format!(
                "Entraining::new({friction_value}, {})?",
                l("entrainment.rate", growth)
            ),
        )
    } else {
        (friction, friction_value)
    };
    let boussinesq = n.pressure == Pressure::Boussinesq;
    let (disp_ty, disp_value) = if boussinesq {
        (
            "Boussinesq<T>",
            format!(
                "Boussinesq::new({})?.with_sweeps({})?.with_switch_off({}, {})?\
                 .with_breaking({}, {})?",
                l("numerics.alpha", n.alpha),
                n.nh_sweeps,
                l("numerics.nh_off_depth", n.nh_off_depth),
                l("numerics.nh_off_froude", n.nh_off_froude),
                l("numerics.nh_break_slope", n.nh_break_slope),
                l("numerics.nh_break_froude", n.nh_break_froude)
            ),
        )
    } else {
        ("Hydrostatic", "Hydrostatic".to_string())
    };
    ModelParts {
        flux,
        flux_value,
        recon,
        recon_value,
        earth,
        earth_value,
        friction,
        friction_value,
        entrains,
        boussinesq,
        disp_ty,
        disp_value,
    }
}

/// The module text of `scene` (relative paths against `base`) in the scalar `scalar`.
pub fn render(scene: &Scene, base: &Path, scalar: ScalarKind) -> Result<String, Failure> {
    let built = scene.build(base)?;
    let (nx, ny) = built.grid.size();
    if nx * ny > MAX_CELLS {
        return Err(Failure::input(format!(
            "invalid grid in the scene: {nx} x {ny} = {} cells (valid: nx * ny <= {MAX_CELLS}, \
             64 x 64, for a firmware grid)",
            nx * ny
        )));
    }
    if scalar == ScalarKind::Micromath {
        return Err(Failure::input(
            "invalid scalar f32-micromath for export-firmware (valid: f32 or f64; micromath's \
             functions are rejected for the physics)"
                .to_string(),
        ));
    }
    if scalar == ScalarKind::Fixed {
        return Err(Failure::input(
            "invalid --scalar fixed for export-firmware (valid: f32 or f64; a fixed-point \
             scene's tables are not written yet: `Fx32` has no float literals)"
                .to_string(),
        ));
    }
    let s = scalar;
    let lits = Literals::new(s);
    let l = |key: &str, v: f64| lits.lit(key, v);
    let n = &scene.numerics;
    let basal = built.model.physics().friction();
    let parts = model_parts(&scene.material, n, (basal.law(), basal.growth()), &lits);
    let ModelParts {
        flux_value,
        recon_value,
        earth_value,
        friction_value,
        entrains,
        boussinesq,
        disp_value,
        ..
    } = &parts;
    let g = scene.material.g();
    let (dx, dy) = built.grid.spacing();
    let scalar_name = match s {
        ScalarKind::F32 | ScalarKind::Micromath => "f32",
        ScalarKind::F64 | ScalarKind::Fixed => "f64",
    };

    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(
        w,
        "//! The scene `{}` for a firmware build, written by `talus export-firmware` (export it\n\
         //! again rather than edit it): {}.\n\
         //!\n\
         //! Tables are `[[T; NX]; NY]`, `ZB[j][i]` at cell (i, j), row 0 at the south edge; the\n\
         //! physics are types, so a build compiles only the kernel's parts this scene uses.",
        scene.name,
        scene.description.trim()
    );
    let _ = writeln!(w);
    let mut uses = vec![
        "Bc",
        "Boundaries",
        "Cell",
        "Config",
        "Grid",
        "Model",
        "Physics",
        "Scheme",
    ];
    uses.extend(parts.uses());
    if *entrains {
        uses.push("Erodible");
    }
    if *boussinesq {
        uses.push("NhScratch");
    }
    // A grid more than one row wide keeps its column cache: each column's y faces rolled from
    // row to row (about 220 B per column in f32, for a quarter to a half of the y faces'
    // instructions); a single row has no y faces to roll.
    let columns = built.grid.size().1 > 1;
    if columns {
        uses.push("Columns");
    }
    uses.push("ColumnStore");
    let b = &scene.boundaries;
    if [&b.west, &b.east, &b.south, &b.north]
        .iter()
        .any(|bc| matches!(bc, BcSpec::Inflow { .. }))
    {
        uses.push("Hydrograph");
    }
    if [&b.west, &b.east, &b.south, &b.north]
        .iter()
        .any(|bc| matches!(bc, BcSpec::Discharge { .. } | BcSpec::Level { .. }))
    {
        uses.push("Series");
    }
    if [&b.west, &b.east, &b.south, &b.north]
        .iter()
        .any(|bc| matches!(bc, BcSpec::Wave { .. }))
    {
        uses.push("Wave");
    }
    uses.sort_unstable();
    uses.dedup();
    let _ = writeln!(w, "use talus_kernel::Error;");
    let _ = writeln!(w, "use talus_kernel::fv::{{{}}};", uses.join(", "));
    let _ = writeln!(w);
    let _ = writeln!(w, "/// The scalar of the tables and of the arithmetic.");
    let _ = writeln!(w, "pub type T = {scalar_name};");
    let _ = writeln!(w, "/// The scene's name.");
    let _ = writeln!(w, "pub const NAME: &str = {:?};", scene.name);
    let _ = writeln!(w, "/// Cells along x.");
    let _ = writeln!(w, "pub const NX: usize = {nx};");
    let _ = writeln!(w, "/// Cells along y.");
    let _ = writeln!(w, "pub const NY: usize = {ny};");
    let _ = writeln!(w, "/// Cell size along x (m).");
    let _ = writeln!(w, "pub const DX: T = {};", l("grid.dx", dx));
    let _ = writeln!(w, "/// Cell size along y (m).");
    let _ = writeln!(w, "pub const DY: T = {};", l("grid.dy", dy));
    let _ = writeln!(
        w,
        "/// x of the grid's lower-left corner in the scene's frame (m)."
    );
    let _ = writeln!(w, "pub const X0: T = {};", l("grid.x0", built.georef.xll));
    let _ = writeln!(w, "/// y of the grid's lower-left corner (m).");
    let _ = writeln!(w, "pub const Y0: T = {};", l("grid.y0", built.georef.yll));
    let _ = writeln!(w, "/// End time of the scene's run (s).");
    let _ = writeln!(
        w,
        "pub const T_END: T = {};",
        l("run.t_end", scene.run.t_end)
    );
    let _ = writeln!(w, "/// Largest time step (s).");
    let _ = writeln!(
        w,
        "pub const DT_MAX: T = {};",
        l("run.dt_max", scene.run.dt_max)
    );
    let _ = writeln!(w);
    parts.write_types(w);
    let _ = writeln!(w, "/// The storage of the dispersive part.");
    let _ = writeln!(w, "pub type Scratch = {};", parts.scratch_ty());
    let _ = writeln!(
        w,
        "/// The scene's grid: state, bed, the step's work arrays{} and the dispersive part's \
         storage.",
        if columns { ", its column cache" } else { "" }
    );
    let grid_ty = match (*entrains, columns) {
        (true, true) => "Grid<T, NX, NY, Scratch, Erodible<T, NX, NY>, Columns<T, NX>>",
        (true, false) => "Grid<T, NX, NY, Scratch, Erodible<T, NX, NY>>",
        (false, true) => "Grid<T, NX, NY, Scratch, (), Columns<T, NX>>",
        (false, false) => "Grid<T, NX, NY, Scratch>",
    };
    let _ = writeln!(w, "pub type SceneGrid = {grid_ty};");
    let _ = writeln!(w);
    let _ = writeln!(w, "/// The scene's choice of every part of the model.");
    let _ = writeln!(w, "pub struct Scene;");
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "impl Config for Scene {{\n    type T = T;\n    type Flux = Flux;\n    type Recon = Recon;\n    \
         type Earth = Earth;\n    type Friction = Friction;\n    type Disp = Disp;\n}}"
    );
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// The model: the scheme (flux, reconstruction, Courant number), gravity, earth \
         pressure,\n/// friction and the dry threshold, the dispersive part, the four boundaries \
         and [`DT_MAX`]."
    );
    let _ = writeln!(
        w,
        "pub fn model() -> Result<Model<Scene>, Error> {{\n    \
         let scheme = Scheme::new({flux_value}, {recon_value}, {})?;\n    \
         let physics = Physics::new({}, {earth_value}, {friction_value}, {})?;\n    \
         let boundaries = Boundaries {{\n        west: {},\n        east: {},\n        \
         south: {},\n        north: {},\n    }};\n    \
         Model::new(scheme, physics, {disp_value}, boundaries).with_dt_max(DT_MAX)\n}}",
        l("numerics.cfl", n.cfl),
        l("material.g", g),
        l("numerics.h_dry", n.h_dry),
        bc_expr("west", &b.west, &lits),
        bc_expr("east", &b.east, &lits),
        bc_expr("south", &b.south, &lits),
        bc_expr("north", &b.north, &lits)
    );
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "/// Makes `grid` in place (no copy of it on the stack; start from [`Grid::blank`]) the \
         grid\n/// over the bed [`ZB`] with the initial state [`H`], [`HU`], [`HV`] at t = 0 (and the \
         erodible\n/// depths [`E`] where the scene entrains), with any column cache ([`SceneGrid`]'s, or \
         none)."
    );
    let erodible_ty = if *entrains {
        "Erodible<T, NX, NY>"
    } else {
        "()"
    };
    let _ = writeln!(
        w,
        "pub fn init<W: ColumnStore<T>>(\n    grid: &mut Grid<T, NX, NY, Scratch, {erodible_ty}, W>,\n) \
         -> Result<(), Error> {{\n    \
         grid.reset(DX, DY, &ZB)?;\n    \
         for (j, ((h, hu), hv)) in H.iter().zip(HU.iter()).zip(HV.iter()).enumerate() {{\n        \
         for (i, ((&h, &hu), &hv)) in h.iter().zip(hu).zip(hv).enumerate() {{\n            \
         grid.set(i, j, Cell {{ h, hu, hv }})?;\n        }}\n    }}\n{}    Ok(())\n}}",
        if *entrains {
            "    for (j, row) in E.iter().enumerate() {\n        \
             for (i, &e) in row.iter().enumerate() {\n            \
             grid.set_erodible(i, j, e)?;\n        }\n    }\n"
        } else {
            ""
        }
    );
    let _ = writeln!(w);
    let cells = built.grid.cells();
    table(
        w,
        "ZB",
        "Bed elevation z_b (m).",
        built.grid.bed(),
        nx,
        &lits,
    );
    let h: Vec<f64> = cells.iter().map(|c| c.h).collect();
    let hu: Vec<f64> = cells.iter().map(|c| c.hu).collect();
    let hv: Vec<f64> = cells.iter().map(|c| c.hv).collect();
    table(w, "H", "Initial depth h (m).", &h, nx, &lits);
    table(w, "HU", "Initial momentum hu (m²/s).", &hu, nx, &lits);
    table(w, "HV", "Initial momentum hv (m²/s).", &hv, nx, &lits);
    if *entrains {
        table(
            w,
            "E",
            "Erodible depth (m).",
            built.grid.erodible(),
            nx,
            &lits,
        );
    }
    lits.finish()?;
    Ok(o)
}

/// `talus export-firmware`.
pub fn run(a: &ExportArgs) -> Result<(), Failure> {
    let (scene, base) = load(&a.scene)?;
    let text = render(&scene, &base, a.scalar)?;
    write_atomic(&a.out, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_read_back_to_the_rounded_value() {
        for v in [0.1, -0.0, 1e-10, 3.0, 1.0 / 3.0, 2.5e-3, -123.456, 1e20] {
            let t = lit(v, ScalarKind::F32);
            assert!(t.contains('.') || t.contains('e'), "{t}");
            assert_eq!(t.parse::<f32>().unwrap(), v as f32, "{t}");
            let t = lit(v, ScalarKind::F64);
            assert!(t.contains('.') || t.contains('e'), "{t}");
            assert_eq!(t.parse::<f64>().unwrap(), v, "{t}");
        }
    }

    #[test]
    fn a_grid_too_large_for_a_microcontroller_is_an_error_naming_the_grid() {
        // lake-at-rest is 60 x 40 = 2400 cells: fits; made 65 x 64 it does not.
        let (mut scene, base) = load("lake-at-rest").unwrap();
        assert!(render(&scene, &base, ScalarKind::F32).is_ok());
        scene.grid.nx = 65;
        scene.grid.ny = 64;
        let e = render(&scene, &base, ScalarKind::F32).err().unwrap();
        assert_eq!(e.code, 2);
        assert!(
            e.message.contains("grid") && e.message.contains("4096"),
            "{}",
            e.message
        );
        assert!(load("no-such-scene").is_err());
    }
}
