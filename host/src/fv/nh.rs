//! The host's storage of the Boussinesq correction ([`talus_kernel::fv::nh`]): the kernel's
//! arrays as `Vec`s, lent as the same view, so that the kernel's one solve runs over it.

use talus_kernel::Real;
use talus_kernel::fv::nh::{LineRow, NhArrays, NhField, NhMut, NhRef, NhStore};

/// The correction's storage for an `nx` × `ny` grid (the kernel's `NhScratch` on the heap):
/// about 34 words per cell; empty (no cells) for a hydrostatic run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HostNhScratch<T> {
    fields: Vec<NhField<T>>,
    rows_x: Vec<LineRow<T>>,
    rows_y: Vec<LineRow<T>>,
    ax: Vec<T>,
    ay: Vec<T>,
    pnh: Vec<T>,
    hyper: Vec<[T; 3]>,
    line_x: Vec<[T; 3]>,
    line_y: Vec<[T; 3]>,
    residual: [T; 2],
}

impl<T: Real> HostNhScratch<T> {
    /// Zeroed storage for `nx` × `ny` cells.
    pub fn new(nx: usize, ny: usize) -> Self {
        let n = nx * ny;
        HostNhScratch {
            fields: vec![NhField::default(); n],
            rows_x: vec![LineRow::default(); n],
            rows_y: vec![LineRow::default(); n],
            ax: vec![T::ZERO; n],
            ay: vec![T::ZERO; n],
            pnh: vec![T::ZERO; n],
            hyper: vec![[T::ZERO; 3]; n],
            line_x: vec![[T::ZERO; 3]; nx],
            line_y: vec![[T::ZERO; 3]; ny],
            residual: [T::ZERO; 2],
        }
    }

    /// No storage: a hydrostatic run's.
    pub const fn none() -> Self {
        <Self as NhStore<T>>::BLANK
    }
}

impl<T: Real> NhStore<T> for HostNhScratch<T> {
    const BLANK: Self = HostNhScratch {
        fields: Vec::new(),
        rows_x: Vec::new(),
        rows_y: Vec::new(),
        ax: Vec::new(),
        ay: Vec::new(),
        pnh: Vec::new(),
        hyper: Vec::new(),
        line_x: Vec::new(),
        line_y: Vec::new(),
        residual: [T::ZERO; 2],
    };

    fn view(&mut self) -> NhMut<'_, T> {
        if self.fields.is_empty() {
            return NhMut::none();
        }
        NhMut::new(NhArrays {
            fields: &mut self.fields,
            rows_x: &mut self.rows_x,
            rows_y: &mut self.rows_y,
            ax: &mut self.ax,
            ay: &mut self.ay,
            pnh: &mut self.pnh,
            hyper: &mut self.hyper,
            line_x: &mut self.line_x,
            line_y: &mut self.line_y,
            residual: &mut self.residual,
        })
    }

    fn read(&self) -> NhRef<'_, T> {
        NhRef::of(&self.fields, &self.ax, &self.ay, &self.pnh, &self.residual)
    }
}
