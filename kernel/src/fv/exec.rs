//! Who runs the passes of a step: the row executor.
//!
//! Every pass of the step and of the nonhydrostatic solve writes whole lines of cells (rows of
//! the grid, or its columns) and reads whatever it likes of the rest. An [`Executor`] cuts the
//! lines a pass writes into strips of consecutive lines and runs the pass on each strip: the
//! kernel's [`Serial`] runs one strip of all lines on the calling thread, the host's rayon
//! executor (`talus_host::fv::Rayon`) strips on all cores. The pass itself is written once, as a
//! function of a strip.
//!
//! What a strip writes is [`Lines`]: a mutable slice cut into lines ([`Rows`]), or a tuple of
//! such slices cut at the same lines. What a pass returns is combined over the strips by a
//! `join` the pass gives (a maximum, a sum of counts): these reductions do not depend on the
//! order in which they are taken, so a result does not depend on how the lines were cut, and
//! kernel and host agree to the last bit.
//!
//! A strip may need work space (the rolling face row of the rates, a line solver's buffer):
//! the pass hands the executor its own work slice, which [`Serial`] passes on; an executor that
//! runs strips at once gives every further strip a zeroed slice of the same length.

/// Data an executor may cut into strips of whole lines.
pub trait Lines: Sized + Send {
    /// The number of lines.
    fn lines(&self) -> usize;
    /// The number of elements (a measure of the work, for the executor's grain).
    fn elements(&self) -> usize;
    /// The first `k` lines and the rest (`k` ≤ [`Self::lines`]).
    fn split(self, k: usize) -> (Self, Self);
}

/// A mutable slice seen as consecutive lines of `len` elements each.
#[derive(Debug)]
pub struct Rows<'a, A> {
    data: &'a mut [A],
    len: usize,
}

impl<'a, A> Rows<'a, A> {
    /// `data` as lines of `len` elements (a last, shorter line is a line too). `len` = 0 is
    /// taken as one line of all of `data`.
    pub fn new(data: &'a mut [A], len: usize) -> Self {
        Rows { data, len }
    }

    /// The slice.
    pub fn into_slice(self) -> &'a mut [A] {
        self.data
    }
}

impl<A: Send> Lines for Rows<'_, A> {
    fn lines(&self) -> usize {
        if self.len == 0 {
            usize::from(!self.data.is_empty())
        } else {
            self.data.len().div_ceil(self.len)
        }
    }
    fn elements(&self) -> usize {
        self.data.len()
    }
    fn split(self, k: usize) -> (Self, Self) {
        let at = k.saturating_mul(self.len).min(self.data.len());
        let (a, b) = self.data.split_at_mut(at);
        (
            Rows {
                data: a,
                len: self.len,
            },
            Rows {
                data: b,
                len: self.len,
            },
        )
    }
}

impl<A: Lines, B: Lines> Lines for (A, B) {
    fn lines(&self) -> usize {
        self.0.lines().min(self.1.lines())
    }
    fn elements(&self) -> usize {
        self.0.elements() + self.1.elements()
    }
    fn split(self, k: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split(k);
        let (b0, b1) = self.1.split(k);
        ((a0, b0), (a1, b1))
    }
}

impl<A: Lines, B: Lines, C: Lines> Lines for (A, B, C) {
    fn lines(&self) -> usize {
        self.0.lines().min(self.1.lines()).min(self.2.lines())
    }
    fn elements(&self) -> usize {
        self.0.elements() + self.1.elements() + self.2.elements()
    }
    fn split(self, k: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split(k);
        let (b0, b1) = self.1.split(k);
        let (c0, c1) = self.2.split(k);
        ((a0, b0, c0), (a1, b1, c1))
    }
}

/// Lines with the part of each that a pass works on: line `l` of `data` with the columns
/// `spans[l]` = [lo, hi) (empty where lo ≥ hi; the step's active region, [`super::step`]).
/// Its measure of work is the cells inside the spans, so an executor that balances strips by
/// [`Lines::elements`] cuts where the work is and leaves lines without any in one strip.
#[derive(Debug)]
pub struct Spanned<'s, D> {
    data: D,
    spans: &'s [[usize; 2]],
}

impl<'s, D: Lines> Spanned<'s, D> {
    /// `data` with the spans of its lines (one per line; lines beyond `spans` have none).
    pub fn new(data: D, spans: &'s [[usize; 2]]) -> Self {
        Spanned { data, spans }
    }

    /// The data and the spans of its lines.
    pub fn into_parts(self) -> (D, &'s [[usize; 2]]) {
        (self.data, self.spans)
    }
}

impl<D: Lines> Lines for Spanned<'_, D> {
    fn lines(&self) -> usize {
        self.data.lines()
    }
    fn elements(&self) -> usize {
        self.spans
            .iter()
            .map(|&[lo, hi]| hi.saturating_sub(lo))
            .fold(0usize, usize::saturating_add)
    }
    fn split(self, k: usize) -> (Self, Self) {
        let (a, b) = self.data.split(k);
        let (sa, sb) = self.spans.split_at(k.min(self.spans.len()));
        (
            Spanned { data: a, spans: sa },
            Spanned { data: b, spans: sb },
        )
    }
}

/// Runs a pass over strips of lines.
///
/// `run(data, work, pass, join)` calls `pass(first, strip, work)` for strips of `data` that
/// together hold every line once, `first` being the index of a strip's first line, and combines
/// their results with `join`. `join` must be associative and commutative (a maximum, a sum of
/// integers, a logical and) so that the result does not depend on the strips.
pub trait Executor: Copy + Default + Send + Sync {
    /// Runs `pass` over the strips of `data` (see the trait's documentation).
    fn run<D, W, R, P, J>(self, data: D, work: &mut [W], pass: &P, join: &J) -> R
    where
        D: Lines,
        W: Copy + Default + Send,
        R: Send,
        P: Fn(usize, D, &mut [W]) -> R + Sync,
        J: Fn(R, R) -> R + Sync;
}

/// One strip of all lines, on the calling thread: the kernel's executor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Serial;

impl Executor for Serial {
    #[inline]
    fn run<D, W, R, P, J>(self, data: D, work: &mut [W], pass: &P, _join: &J) -> R
    where
        D: Lines,
        W: Copy + Default + Send,
        R: Send,
        P: Fn(usize, D, &mut [W]) -> R + Sync,
        J: Fn(R, R) -> R + Sync,
    {
        pass(0, data, work)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_split_at_whole_lines() {
        let mut a = [0u8; 10];
        let r = Rows::new(&mut a, 4);
        assert_eq!((r.lines(), r.elements()), (3, 10));
        let (x, y) = r.split(2);
        assert_eq!(
            (x.lines(), y.lines(), x.elements(), y.elements()),
            (2, 1, 8, 2)
        );
        let mut b = [0u8; 6];
        let pair = (Rows::new(&mut a, 4), Rows::new(&mut b, 2));
        assert_eq!(pair.lines(), 3);
        let ((p, q), (r, s)) = pair.split(1);
        assert_eq!(
            (p.elements(), q.elements(), r.elements(), s.elements()),
            (4, 2, 6, 4)
        );
        assert_eq!(Rows::new(&mut [0u8; 0], 0).lines(), 0);
        assert_eq!(Rows::new(&mut [0u8; 3], 0).lines(), 1);
    }

    #[test]
    fn serial_runs_one_strip_of_everything() {
        let mut a = [1u32, 2, 3, 4, 5, 6];
        let mut work = [0u32; 2];
        let total = Serial.run(
            Rows::new(&mut a, 2),
            &mut work,
            &|first, strip: Rows<'_, u32>, w: &mut [u32]| {
                w[0] = first as u32;
                strip.into_slice().iter().sum::<u32>()
            },
            &|a, b| a + b,
        );
        assert_eq!((total, work[0]), (21, 0));
    }
}
