//! The model a step runs: the scheme, the physics, the dispersive part and the boundaries, as one
//! validated value ([`Model`]) whose types are chosen at compile time by a [`Config`].
//!
//! A [`Config`] names one type per part of the model: the scalar, the Riemann solver, the
//! reconstruction, the earth-pressure law, the friction law and the dispersive part. A firmware
//! scene spells its own (`talus export-firmware` writes it), so that the binary contains only the
//! parts the scene uses; the host's run-time choices are the enums of `talus_host::fv::any`,
//! which implement the same traits; [`Parts`] is a config from any six types.
//!
//! A [`Model`] is built once from validated parts and then drives any grid storage
//! ([`Storage`]): [`Model::step`] and [`Model::advance_to`] (in [`super::step`]).

use super::boundary::Boundaries;
use super::earth::EarthPressureLaw;
use super::exec::Executor;
use super::friction::FrictionLaw;
use super::nh::{Dispersion, EarthSlot, NhMut};
use super::physics::Physics;
use super::reconstruct::Reconstruction;
use super::riemann::Riemann;
use super::view::GridMut;
use crate::{Error, Real, limits};
use core::fmt::{self, Debug};
use core::marker::PhantomData;

/// The types of a model, one per part, chosen at compile time.
pub trait Config {
    /// The scalar.
    type T: Real;
    /// The approximate Riemann solver.
    type Flux: Riemann<Self::T>;
    /// The reconstruction of face values.
    type Recon: Reconstruction<Self::T>;
    /// The earth-pressure law (eq. 39).
    type Earth: EarthPressureLaw<Self::T>;
    /// The bed friction law (eqs. 41, 43).
    type Friction: FrictionLaw<Self::T>;
    /// The vertical stress: hydrostatic, or the Boussinesq correction of eqs. (29)-(32).
    type Disp: Dispersion<Self::T>;
}

/// The six types of a [`Parts`], as a function type: a marker that is `Send`, `Sync` and
/// `Copy` whatever the types are.
type Six<T, R, Rc, E, F, D> = fn() -> (T, R, Rc, E, F, D);

/// The config of the six types given: `Parts<T, Flux, Recon, Earth, Friction, Disp>`.
pub struct Parts<T, R, Rc, E, F, D>(PhantomData<Six<T, R, Rc, E, F, D>>);

impl<T, R, Rc, E, F, D> Debug for Parts<T, R, Rc, E, F, D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Parts")
    }
}

// A marker with no value: every two are equal, and copies are free, whatever the six types are
// (a derive would ask each of them for the trait). Types generic over a config derive their own
// `Clone` and `PartialEq` through these (`station::Station`).
impl<T, R, Rc, E, F, D> Clone for Parts<T, R, Rc, E, F, D> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T, R, Rc, E, F, D> Copy for Parts<T, R, Rc, E, F, D> {}

impl<T, R, Rc, E, F, D> PartialEq for Parts<T, R, Rc, E, F, D> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<T, R, Rc, E, F, D> Eq for Parts<T, R, Rc, E, F, D> {}

impl<T, R, Rc, E, F, D> Config for Parts<T, R, Rc, E, F, D>
where
    T: Real,
    R: Riemann<T>,
    Rc: Reconstruction<T>,
    E: EarthPressureLaw<T>,
    F: FrictionLaw<T>,
    D: Dispersion<T>,
{
    type T = T;
    type Flux = R;
    type Recon = Rc;
    type Earth = E;
    type Friction = F;
    type Disp = D;
}

/// The numerical scheme: Riemann solver, reconstruction and Courant number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scheme<T, R, Rc> {
    riemann: R,
    recon: Rc,
    cfl: T,
}

impl<T: Real, R: Riemann<T>, Rc: Reconstruction<T>> Scheme<T, R, Rc> {
    /// The scheme with Courant number `cfl` in [`limits::CFL`] (0.45 is a good default).
    pub fn new(riemann: R, recon: Rc, cfl: T) -> Result<Self, Error> {
        limits::CFL.check("cfl", cfl)?;
        Ok(Scheme {
            riemann,
            recon,
            cfl,
        })
    }

    /// The Riemann solver.
    pub fn riemann(&self) -> &R {
        &self.riemann
    }
    /// The reconstruction.
    pub fn recon(&self) -> &Rc {
        &self.recon
    }
    /// The Courant number.
    pub fn cfl(&self) -> T {
        self.cfl
    }
}

/// Storage a [`Model`] can step: it lends its arrays as views and says which executor runs the
/// passes over them. The kernel's [`super::Grid`] (one thread) and the host's grid (all cores)
/// are storages.
pub trait Storage<T: Real> {
    /// The executor of the passes ([`super::Serial`] in the kernel).
    type Exec: Executor;
    /// Where the dispersive part's fields keep the earth pressure coefficients
    /// ([`super::EarthSlot`]).
    type K: EarthSlot<T>;
    /// The time of the state (s).
    fn time(&self) -> T;
    /// The executor this storage's passes run on.
    fn exec(&self) -> Self::Exec {
        Self::Exec::default()
    }
    /// The grid's arrays and the dispersive part's scratch (empty where the storage has none),
    /// lent to a step. The step keeps its active region in them from one step to the next
    /// ([`super::Arrays::spans`]): a storage that changes its cells other than by a step sets
    /// the rows it changed whole.
    fn views(&mut self) -> Result<Views<'_, T, Self::K>, Error>;
}

/// A storage's arrays as it lends them to a step ([`Storage::views`]): the grid's, and the
/// dispersive part's with its fields' earth pressure slot `K`.
pub type Views<'a, T, K> = (GridMut<'a, T>, NhMut<'a, T, K>);

/// The validated context of a step: scheme, physics, dispersive part, boundaries and the largest
/// time step.
pub struct Model<C: Config> {
    pub(crate) scheme: Scheme<C::T, C::Flux, C::Recon>,
    pub(crate) phys: Physics<C::T, C::Earth, C::Friction>,
    pub(crate) disp: C::Disp,
    pub(crate) bcs: Boundaries<C::T>,
    pub(crate) dt_max: C::T,
    pub(crate) active: bool,
    pub(crate) line: bool,
    /// g K_neutral (m/s²), made once from `phys` ([`Self::edges`]): every stencil cell's
    /// regime test reads it, and where the earth law is chosen at run time (the host's enums)
    /// making it at each read was a dispatch per cell.
    pub(crate) gk: C::T,
}

impl<C: Config> Model<C> {
    /// The model of validated parts, with no cap on the time step but the CFL condition's
    /// ([`Self::with_dt_max`] sets one).
    pub fn new(
        scheme: Scheme<C::T, C::Flux, C::Recon>,
        phys: Physics<C::T, C::Earth, C::Friction>,
        disp: C::Disp,
        bcs: Boundaries<C::T>,
    ) -> Self {
        Model {
            scheme,
            gk: phys.g() * phys.earth().k_neutral(),
            phys,
            disp,
            bcs,
            dt_max: C::T::MAX,
            active: true,
            line: true,
        }
    }

    /// The same with steps of at most `dt_max` (s, in [`limits::STEP`]).
    pub fn with_dt_max(self, dt_max: C::T) -> Result<Self, Error> {
        limits::STEP.check("dt_max", dt_max)?;
        Ok(Model { dt_max, ..self })
    }

    /// The same stepping only its active region (`true`, the default: dry cells away from the
    /// flow are skipped, [`super::step`]) or every cell (`false`). The results are the same to
    /// the bit; the whole grid is the reference the active region is tested against.
    pub fn with_active_region(self, active: bool) -> Self {
        Model { active, ..self }
    }

    /// Whether a step works only on its active region ([`Self::with_active_region`]).
    pub fn active_region(&self) -> bool {
        self.active
    }

    /// The same stepping a grid one cell wide between walls south and north as a line (`true`,
    /// the default: x faces only, and no y wave speed in Δt, [`super::step`]; one column
    /// between walls west and east likewise along y) or as any other grid (`false`: faces
    /// against the two walls). With the same Δt the states are the same to the bit; the 2-D
    /// step is the reference the line is tested against.
    pub fn with_line(self, line: bool) -> Self {
        Model { line, ..self }
    }

    /// Whether a grid one cell wide between walls is stepped as a line ([`Self::with_line`]).
    pub fn line(&self) -> bool {
        self.line
    }

    /// The same with the boundaries `bcs` (a station's inflow changes with every reading).
    pub fn with_boundaries(self, bcs: Boundaries<C::T>) -> Self {
        Model { bcs, ..self }
    }

    /// The scheme.
    pub fn scheme(&self) -> &Scheme<C::T, C::Flux, C::Recon> {
        &self.scheme
    }
    /// The physics.
    pub fn physics(&self) -> &Physics<C::T, C::Earth, C::Friction> {
        &self.phys
    }
    /// The dispersive part.
    pub fn dispersion(&self) -> &C::Disp {
        &self.disp
    }
    /// The boundaries.
    pub fn boundaries(&self) -> &Boundaries<C::T> {
        &self.bcs
    }
    /// The boundaries with what their ghosts need from the physics.
    #[inline]
    pub(crate) fn edges(&self) -> super::boundary::Edges<'_, C::T> {
        super::boundary::Edges {
            bcs: &self.bcs,
            gk: self.gk,
            hd: self.phys.h_dry(),
        }
    }
    /// The largest time step (s).
    pub fn dt_max(&self) -> C::T {
        self.dt_max
    }
}

impl<T, R, Rc, E, F, D> Model<Parts<T, R, Rc, E, F, D>>
where
    T: Real,
    R: Riemann<T>,
    Rc: Reconstruction<T>,
    E: EarthPressureLaw<T>,
    F: FrictionLaw<T>,
    D: Dispersion<T>,
{
    /// The same model with the Riemann solver `riemann` and the reconstruction `recon` in
    /// place of the scheme's: where a host chose them at run time (enums), the step is then
    /// compiled for the pair it chose, the same operations as through the enums' dispatch, to
    /// the bit.
    pub fn with_scheme<R2: Riemann<T>, Rc2: Reconstruction<T>>(
        self,
        riemann: R2,
        recon: Rc2,
    ) -> Model<Parts<T, R2, Rc2, E, F, D>> {
        Model {
            scheme: Scheme {
                riemann,
                recon,
                cfl: self.scheme.cfl,
            },
            phys: self.phys,
            disp: self.disp,
            bcs: self.bcs,
            dt_max: self.dt_max,
            active: self.active,
            line: self.line,
            gk: self.gk,
        }
    }

    /// [`Self::new`] with the config [`Parts`] of the parts' own types (no type to name).
    pub fn of(
        scheme: Scheme<T, R, Rc>,
        phys: Physics<T, E, F>,
        disp: D,
        bcs: Boundaries<T>,
    ) -> Self {
        Model::new(scheme, phys, disp, bcs)
    }
}

impl<C: Config> Clone for Model<C> {
    fn clone(&self) -> Self {
        Model {
            scheme: self.scheme,
            phys: self.phys,
            disp: self.disp,
            bcs: self.bcs.clone(),
            dt_max: self.dt_max,
            active: self.active,
            line: self.line,
            gk: self.gk,
        }
    }
}

impl<C: Config> PartialEq for Model<C> {
    fn eq(&self, o: &Self) -> bool {
        self.scheme == o.scheme
            && self.phys == o.phys
            && self.disp == o.disp
            && self.bcs == o.bcs
            && self.dt_max == o.dt_max
            && self.active == o.active
            && self.line == o.line
    }
}

impl<C: Config> Debug for Model<C> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Model")
            .field("scheme", &self.scheme)
            .field("phys", &self.phys)
            .field("disp", &self.disp)
            .field("bcs", &self.bcs)
            .field("dt_max", &self.dt_max)
            .field("active", &self.active)
            .field("line", &self.line)
            .finish()
    }
}
