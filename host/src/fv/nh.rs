//! The host's storage of the Boussinesq correction ([`talus_kernel::fv::nh`]): the kernel's
//! arrays as `Vec`s, lent as the same view, so that the kernel's one solve runs over it.

use serde::{Deserialize, Serialize};
use talus_kernel::fv::nh::{LineRow, NhArrays, NhField, NhMut, NhRef, NhStore};
use talus_kernel::{Error, Real};

/// What the correction carries from one solve to the next: the warm start D = (D_x, D_y)
/// (m/s², x row-major, y column-major), the bed pressure p_nh/ρ (m²/s²) the next step's
/// friction and a run's peaks read, and the residuals (latest, largest since the reset). The
/// fields, the lines' rows, the stage rates, the breaking criterion's distances and the line
/// buffers are written by every solve before it reads them, so they are not carried. All empty
/// for a hydrostatic run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct NhCarried {
    /// D_x (m/s²), row-major.
    pub ax: Vec<f64>,
    /// D_y (m/s²), column-major.
    pub ay: Vec<f64>,
    /// p_nh/ρ at the bed (m²/s²), row-major.
    pub pnh: Vec<f64>,
    /// The relative residual of the latest solve and the largest since the reset.
    pub residual: [f64; 2],
}

/// The correction's storage for an `nx` × `ny` grid (the kernel's `NhScratch` on the heap):
/// 64 bytes per cell in f32, 128 in f64; empty (no cells) for a hydrostatic run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HostNhScratch<T> {
    fields: Vec<NhField<T>>,
    rows_x: Vec<LineRow<T>>,
    rows_y: Vec<LineRow<T>>,
    ax: Vec<T>,
    ay: Vec<T>,
    pnh: Vec<T>,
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

impl HostNhScratch<f64> {
    /// What the next solve carries over from this one ([`NhCarried`]).
    pub fn carried(&self) -> NhCarried {
        NhCarried {
            ax: self.ax.clone(),
            ay: self.ay.clone(),
            pnh: self.pnh.clone(),
            residual: self.residual,
        }
    }

    /// Puts back what [`Self::carried`] took; an error (and nothing changed) if the arrays do not
    /// have this storage's sizes.
    pub fn restore(&mut self, c: &NhCarried) -> Result<(), Error> {
        let n = self.pnh.len();
        if let Some(&provided) = [c.ax.len(), c.ay.len(), c.pnh.len()]
            .iter()
            .find(|&&l| l != n)
        {
            return Err(Error::Storage {
                what: "the correction's warm start",
                needed: n,
                provided,
            });
        }
        self.ax.clone_from(&c.ax);
        self.ay.clone_from(&c.ay);
        self.pnh.clone_from(&c.pnh);
        self.residual = c.residual;
        Ok(())
    }
}

impl<T: Real> NhStore<T> for HostNhScratch<T> {
    type K = [T; 2];
    const BLANK: Self = HostNhScratch {
        fields: Vec::new(),
        rows_x: Vec::new(),
        rows_y: Vec::new(),
        ax: Vec::new(),
        ay: Vec::new(),
        pnh: Vec::new(),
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
            line_x: &mut self.line_x,
            line_y: &mut self.line_y,
            residual: &mut self.residual,
        })
    }

    fn read(&self) -> NhRef<'_, T> {
        NhRef::of(&self.fields, &self.ax, &self.ay, &self.pnh, &self.residual)
    }
}
