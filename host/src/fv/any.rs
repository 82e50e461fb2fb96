//! Run-time choices of the scheme and the physics, as enums implementing the kernel's traits.

use core::ops::ControlFlow;
use serde::{Deserialize, Serialize};
use talus_kernel::fv::{
    Advance, Basal, Boussinesq, ConstantK, Coulomb, Dispersion, EarthPressureLaw, EarthSlot,
    Entraining, Executor, FirstOrder, FrictionLaw, GeneralizedMinmod, Granular, Hll, Hllc,
    Hydrostatic, Minmod, Model, MuI, Muscl, NhMut, NhRef, Parts, Reconstruction, Riemann, Side,
    Stage, StepReport, Storage, Superbee, VanLeer, Voellmy, Water,
};
use talus_kernel::{Error, Real};

/// The config of a scene chosen at run time, in the scalar `T`: every part an enum.
pub type AnyConfig<T> = Parts<T, AnyRiemann, AnyRecon, AnyEarth<T>, AnyBasal<T>, AnyDispersion<T>>;

/// [`Model::advance_to`] of a model of run-time choices with its Riemann solver and
/// reconstruction made types ([`Model::with_scheme`]): the step is compiled for the scene's
/// pair, so that no face asks an enum which solver and which limiter it runs (that dispatch
/// cost the 1-D Saint-Venant step 7.5 % of its instructions, `scripts/measure-speed`). The
/// same operations as through the enums, to the bit. The earth pressure, friction and
/// dispersive parts stay enums: each is asked once per cell, not per face and quantity.
pub fn advance_to<T, G, S>(
    model: &Model<AnyConfig<T>>,
    grid: &mut G,
    t_end: T,
    budget: u64,
    on_step: S,
) -> Result<Advance<T>, Error>
where
    T: Real,
    G: Storage<T>,
    S: FnMut(&G, &StepReport<T>) -> ControlFlow<()>,
{
    let scheme = model.scheme();
    let m = model.clone();
    macro_rules! typed {
        ($flux:expr, $($recon:pat => $r:expr),+) => {
            match scheme.recon() {
                $($recon => m.with_scheme($flux, $r).advance_to(grid, t_end, budget, on_step),)+
            }
        };
    }
    macro_rules! by_recon {
        ($flux:expr) => {
            typed!($flux,
                AnyRecon::FirstOrder => FirstOrder,
                AnyRecon::Minmod => Muscl(Minmod),
                AnyRecon::VanLeer => Muscl(VanLeer),
                AnyRecon::Superbee => Muscl(Superbee),
                AnyRecon::GeneralizedMinmod => Muscl(GeneralizedMinmod))
        };
    }
    match scheme.riemann() {
        AnyRiemann::Hll => by_recon!(Hll),
        AnyRiemann::Hllc => by_recon!(Hllc),
    }
}

/// Which approximate Riemann solver.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum AnyRiemann {
    /// HLL.
    Hll,
    /// HLLC (default: it keeps shear layers sharp at the same cost).
    #[default]
    Hllc,
}

impl AnyRiemann {
    /// The kernel's type of this solver as Rust source and its value (what `talus
    /// export-firmware` writes; the names to import are read from the type).
    pub fn rust(&self) -> (&'static str, &'static str) {
        match self {
            AnyRiemann::Hll => ("Hll", "Hll"),
            AnyRiemann::Hllc => ("Hllc", "Hllc"),
        }
    }
}

impl<T: Real> Riemann<T> for AnyRiemann {
    fn name(&self) -> &'static str {
        match self {
            AnyRiemann::Hll => Riemann::<T>::name(&Hll),
            AnyRiemann::Hllc => Riemann::<T>::name(&Hllc),
        }
    }
    #[inline]
    fn flux_given(&self, l: &Side<T>, r: &Side<T>, g: T, c: [T; 2]) -> ([T; 3], T) {
        match self {
            AnyRiemann::Hll => Hll.flux_given(l, r, g, c),
            AnyRiemann::Hllc => Hllc.flux_given(l, r, g, c),
        }
    }
}

/// Which reconstruction.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum AnyRecon {
    /// First order.
    FirstOrder,
    /// MUSCL with minmod (default: the most robust at fronts and over steep terrain).
    #[default]
    Minmod,
    /// MUSCL with van Leer.
    VanLeer,
    /// MUSCL with superbee.
    Superbee,
    /// MUSCL with the generalised minmod, θ = 1.3.
    GeneralizedMinmod,
}

impl AnyRecon {
    /// The kernel's type of this reconstruction as Rust source and its value (what `talus
    /// export-firmware` writes; the names to import are read from the type).
    pub fn rust(&self) -> (&'static str, &'static str) {
        match self {
            AnyRecon::FirstOrder => ("FirstOrder", "FirstOrder"),
            AnyRecon::Minmod => ("Muscl<Minmod>", "Muscl(Minmod)"),
            AnyRecon::VanLeer => ("Muscl<VanLeer>", "Muscl(VanLeer)"),
            AnyRecon::Superbee => ("Muscl<Superbee>", "Muscl(Superbee)"),
            AnyRecon::GeneralizedMinmod => ("Muscl<GeneralizedMinmod>", "Muscl(GeneralizedMinmod)"),
        }
    }
}

impl<T: Real> Reconstruction<T> for AnyRecon {
    fn name(&self) -> &'static str {
        match self {
            AnyRecon::FirstOrder => Reconstruction::<T>::name(&FirstOrder),
            AnyRecon::Minmod => Reconstruction::<T>::name(&Muscl(Minmod)),
            AnyRecon::VanLeer => Reconstruction::<T>::name(&Muscl(VanLeer)),
            AnyRecon::Superbee => Reconstruction::<T>::name(&Muscl(Superbee)),
            AnyRecon::GeneralizedMinmod => Reconstruction::<T>::name(&Muscl(GeneralizedMinmod)),
        }
    }
    fn order(&self) -> u32 {
        match self {
            AnyRecon::FirstOrder => 1,
            _ => 2,
        }
    }
    #[inline]
    fn faces(&self, a: T, b: T, c: T) -> (T, T) {
        match self {
            AnyRecon::FirstOrder => FirstOrder.faces(a, b, c),
            AnyRecon::Minmod => Muscl(Minmod).faces(a, b, c),
            AnyRecon::VanLeer => Muscl(VanLeer).faces(a, b, c),
            AnyRecon::Superbee => Muscl(Superbee).faces(a, b, c),
            AnyRecon::GeneralizedMinmod => Muscl(GeneralizedMinmod).faces(a, b, c),
        }
    }
    #[inline]
    fn faces4(&self, a: [T; 4], b: [T; 4], c: [T; 4]) -> [(T, T); 4] {
        match self {
            AnyRecon::FirstOrder => FirstOrder.faces4(a, b, c),
            AnyRecon::Minmod => Muscl(Minmod).faces4(a, b, c),
            AnyRecon::VanLeer => Muscl(VanLeer).faces4(a, b, c),
            AnyRecon::Superbee => Muscl(Superbee).faces4(a, b, c),
            AnyRecon::GeneralizedMinmod => Muscl(GeneralizedMinmod).faces4(a, b, c),
        }
    }
    const SHORE_DIFFERS: bool = true;
    #[inline]
    fn shore_differs(&self) -> bool {
        matches!(self, AnyRecon::Superbee)
    }
    #[inline]
    fn order2(&self) -> bool {
        !matches!(self, AnyRecon::FirstOrder)
    }
    #[inline]
    fn faces_at_shore(&self, a: T, b: T, c: T) -> (T, T) {
        match self {
            AnyRecon::FirstOrder => FirstOrder.faces_at_shore(a, b, c),
            AnyRecon::Minmod => Muscl(Minmod).faces_at_shore(a, b, c),
            AnyRecon::VanLeer => Muscl(VanLeer).faces_at_shore(a, b, c),
            AnyRecon::Superbee => Muscl(Superbee).faces_at_shore(a, b, c),
            AnyRecon::GeneralizedMinmod => Muscl(GeneralizedMinmod).faces_at_shore(a, b, c),
        }
    }
}

/// Which earth pressure law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyEarth<T> {
    /// K = 1.
    Water,
    /// A fixed K.
    Constant(ConstantK<T>),
    /// The active/passive switch.
    Granular(Granular<T>),
}

impl<T: Real> EarthPressureLaw<T> for AnyEarth<T> {
    #[inline]
    fn k(&self, du: T, speed2: T) -> T {
        match self {
            AnyEarth::Water => Water.k(du, speed2),
            AnyEarth::Constant(c) => c.k(du, speed2),
            AnyEarth::Granular(g) => g.k(du, speed2),
        }
    }
    fn k_max(&self) -> T {
        match self {
            AnyEarth::Water => EarthPressureLaw::<T>::k_max(&Water),
            AnyEarth::Constant(c) => c.k_max(),
            AnyEarth::Granular(g) => g.k_max(),
        }
    }
    fn k_neutral(&self) -> T {
        match self {
            AnyEarth::Water => EarthPressureLaw::<T>::k_neutral(&Water),
            AnyEarth::Constant(c) => c.k_neutral(),
            AnyEarth::Granular(g) => g.k_neutral(),
        }
    }
    #[inline]
    fn uniform(&self) -> Option<T> {
        match self {
            AnyEarth::Water => EarthPressureLaw::<T>::uniform(&Water),
            AnyEarth::Constant(c) => c.uniform(),
            AnyEarth::Granular(g) => g.uniform(),
        }
    }
}

/// The friction law with the scene's entrainment (E_s = 0 where it has none).
pub type AnyBasal<T> = Entraining<AnyFriction<T>, T>;

/// Which friction law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyFriction<T> {
    /// None.
    None,
    /// Coulomb.
    Coulomb(Coulomb<T>),
    /// Voellmy, with or without a yield stress.
    Voellmy(Voellmy<T>),
    /// Pouliquen & Forterre's μ(h, Fr).
    MuI(MuI<T>),
}

impl<T: Real> FrictionLaw<T> for AnyFriction<T> {
    #[inline]
    fn none(&self) -> bool {
        matches!(self, AnyFriction::None)
    }
    #[inline]
    fn apply(&self, mx: T, my: T, bed: &Basal<T>, dt: T) -> (T, T) {
        match self {
            AnyFriction::None => (mx, my),
            AnyFriction::Coulomb(c) => c.apply(mx, my, bed, dt),
            AnyFriction::Voellmy(v) => v.apply(mx, my, bed, dt),
            AnyFriction::MuI(m) => m.apply(mx, my, bed, dt),
        }
    }
}

/// Which vertical stress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyDispersion<T> {
    /// Hydrostatic.
    Hydrostatic,
    /// The Boussinesq correction.
    Boussinesq(Boussinesq<T>),
}

impl<T: Real> Dispersion<T> for AnyDispersion<T> {
    fn check_storage<E: EarthPressureLaw<T>, K: EarthSlot<T>>(
        &self,
        nh: &NhMut<'_, T, K>,
        size: (usize, usize),
        earth: &E,
    ) -> Result<(), Error> {
        match self {
            AnyDispersion::Hydrostatic => Hydrostatic.check_storage(nh, size, earth),
            AnyDispersion::Boussinesq(b) => b.check_storage(nh, size, earth),
        }
    }
    fn add_rate<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        stage: &Stage<'_, T, E, F>,
        nh: &mut NhMut<'_, T, K>,
        rate: &mut [[T; 3]],
        exec: X,
    ) -> Result<(), Error> {
        match self {
            AnyDispersion::Hydrostatic => Hydrostatic.add_rate(stage, nh, rate, exec),
            AnyDispersion::Boussinesq(b) => b.add_rate(stage, nh, rate, exec),
        }
    }
    fn solve<E: EarthPressureLaw<T>, F: FrictionLaw<T>, X: Executor, K: EarthSlot<T>>(
        &self,
        stage: &Stage<'_, T, E, F>,
        nh: &mut NhMut<'_, T, K>,
        exec: X,
    ) -> Result<T, Error> {
        match self {
            AnyDispersion::Hydrostatic => Hydrostatic.solve(stage, nh, exec),
            AnyDispersion::Boussinesq(b) => b.solve(stage, nh, exec),
        }
    }
    #[inline]
    fn bed_pressure_nh<K: EarthSlot<T>>(&self, nh: &NhRef<'_, T, K>, k: usize) -> T {
        match self {
            AnyDispersion::Hydrostatic => Dispersion::<T>::bed_pressure_nh(&Hydrostatic, nh, k),
            AnyDispersion::Boussinesq(b) => b.bed_pressure_nh(nh, k),
        }
    }

    fn local(&self) -> bool {
        match self {
            AnyDispersion::Hydrostatic => Dispersion::<T>::local(&Hydrostatic),
            AnyDispersion::Boussinesq(b) => b.local(),
        }
    }
}
