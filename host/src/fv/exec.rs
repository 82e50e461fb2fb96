//! The host's executor: the kernel's passes over strips of lines on all cores.

use talus_kernel::fv::{Executor, Lines};

/// Runs a pass's strips on rayon's pool: the lines are halved, and the halves run at once
/// ([`rayon::join`]), until there are two strips per thread or a strip holds fewer than two
/// grains of elements (or one line). Each strip but the first gets a zeroed work slice of its
/// own. With one thread in the pool the pass runs as one strip, as the kernel's `Serial` does.
///
/// The results are the same whatever the strips: the passes' reductions are maxima, sums of
/// integers and logical ands (see [`talus_kernel::fv::exec`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rayon {
    grain: usize,
}

impl Rayon {
    /// Strips of at least about `grain` elements (cells or line entries); 1 cuts down to single
    /// lines (tests use it to check that the strips do not change the results).
    pub fn with_grain(grain: usize) -> Self {
        Rayon {
            grain: grain.max(1),
        }
    }

    /// The least elements of a strip.
    pub fn grain(&self) -> usize {
        self.grain
    }
}

impl Default for Rayon {
    /// Strips of at least 2048 elements: a few hundred microseconds of a pass's work, well
    /// above what a task costs rayon.
    fn default() -> Self {
        Rayon { grain: 2048 }
    }
}

impl Executor for Rayon {
    fn run<D, W, R, P, J>(self, data: D, work: &mut [W], pass: &P, join: &J) -> R
    where
        D: Lines,
        W: Copy + Default + Send,
        R: Send,
        P: Fn(usize, D, &mut [W]) -> R + Sync,
        J: Fn(R, R) -> R + Sync,
    {
        if rayon::current_num_threads() < 2 {
            return pass(0, data, work);
        }
        strips(self.grain, 0, data, work, pass, join)
    }
}

fn strips<D, W, R, P, J>(
    grain: usize,
    first: usize,
    data: D,
    work: &mut [W],
    pass: &P,
    join: &J,
) -> R
where
    D: Lines,
    W: Copy + Default + Send,
    R: Send,
    P: Fn(usize, D, &mut [W]) -> R + Sync,
    J: Fn(R, R) -> R + Sync,
{
    let lines = data.lines();
    if lines < 2 || data.elements() < 2 * grain {
        return pass(first, data, work);
    }
    let mid = lines / 2;
    let (a, b) = data.split(mid);
    let n = work.len();
    let (ra, rb) = rayon::join(
        || strips(grain, first, a, work, pass, join),
        || {
            strips(
                grain,
                first + mid,
                b,
                &mut vec![W::default(); n],
                pass,
                join,
            )
        },
    );
    join(ra, rb)
}
