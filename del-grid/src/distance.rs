//! The exact squared Euclidean distance transform of Felzenszwalb and Huttenlocher, in integers.
//!
//! Felzenszwalb and Huttenlocher, "Distance Transforms of Sampled Functions" (Theory of
//! Computing, 2012): the squared Euclidean distance transform is separable. Along each column the
//! distance to the nearest obstacle is a step count (two sweeps over the rows, each contiguous in
//! memory); along each row the squared distance is the lower envelope of the parabolas
//! `(x − q)² + g(q)²`, built left to right in one pass. Distances here are between cell centres,
//! in cells; squared distances are integers and are computed exactly.
//!
//! A *bound* limits the work to what inflation needs: column counts saturate just past it, and
//! a parabola whose apex lies beyond it takes no part. Every cell within the bound of an
//! obstacle still gets its exact distance (its nearest obstacle is at most the bound away along
//! the column, so its parabola is kept); cells beyond it are reported as far.

use std::ops::Range;

/// A column step count: a small unsigned integer whose maximum means "no obstacle within the
/// bound in this column". Bounded transforms with a small bound count in bytes, which quarters
/// the memory the column sweeps move.
pub(crate) trait StepCount: Copy + Ord + Send + Sync + 'static {
    /// No obstacle within the bound.
    const FAR: Self;
    /// On an obstacle.
    const ZERO: Self;
    /// One step further, saturating at [`StepCount::FAR`].
    fn next(self) -> Self;
    /// The count as an integer.
    fn get(self) -> i64;
    /// The first position at or after `from` whose count is not [`StepCount::FAR`], or
    /// `steps.len()`.
    fn next_near(steps: &[Self], from: usize) -> usize {
        steps[from..]
            .iter()
            .position(|&s| s != Self::FAR)
            .map_or(steps.len(), |k| from + k)
    }
}

impl StepCount for u8 {
    const FAR: u8 = u8::MAX;
    const ZERO: u8 = 0;
    fn next(self) -> u8 {
        self.saturating_add(1)
    }
    fn get(self) -> i64 {
        i64::from(self)
    }
    /// Most of a row is far from every obstacle: skip it eight counts at a time.
    fn next_near(steps: &[u8], from: usize) -> usize {
        let mut at = from;
        while let Some(word) = steps.get(at..at + 8) {
            if word != [u8::MAX; 8] {
                break;
            }
            at += 8;
        }
        steps[at..]
            .iter()
            .position(|&s| s != u8::MAX)
            .map_or(steps.len(), |k| at + k)
    }
}

impl StepCount for u32 {
    const FAR: u32 = u32::MAX;
    const ZERO: u32 = 0;
    fn next(self) -> u32 {
        self.saturating_add(1)
    }
    fn get(self) -> i64 {
        i64::from(self)
    }
}

/// Per cell, the number of steps along its column to the nearest obstacle, or
/// [`StepCount::FAR`] when that is more than `bound` (which must be below `FAR`).
pub(crate) fn column_steps<S: StepCount>(
    width: usize,
    height: usize,
    bound: S,
    is_obstacle: impl Fn(usize) -> bool,
) -> Vec<S> {
    debug_assert!(bound < S::FAR);
    let saturate = |s: S| if s > bound { S::FAR } else { s };
    let mut steps = vec![S::FAR; width * height];
    for (x, cell) in steps[..width].iter_mut().enumerate() {
        if is_obstacle(x) {
            *cell = S::ZERO;
        }
    }
    for y in 1..height {
        let (above, rest) = steps.split_at_mut(y * width);
        let above = &above[(y - 1) * width..];
        let row = &mut rest[..width];
        for (x, (cell, &previous)) in row.iter_mut().zip(above).enumerate() {
            *cell = if is_obstacle(y * width + x) {
                S::ZERO
            } else {
                saturate(previous.next())
            };
        }
    }
    for y in (0..height.saturating_sub(1)).rev() {
        let (row, below) = steps[y * width..(y + 2) * width].split_at_mut(width);
        for (cell, &next) in row.iter_mut().zip(below.iter()) {
            *cell = (*cell).min(saturate(next.next()));
        }
    }
    steps
}

/// The lower envelope of one row's parabolas, reused from row to row.
#[derive(Debug, Default)]
pub(crate) struct LowerEnvelope {
    apexes: Vec<(i64, i64)>,
    boundaries: Vec<f64>,
}

impl LowerEnvelope {
    /// Build the envelope of the parabolas `(x − q)² + steps[q]²` over the cells whose steps are
    /// not [`StepCount::FAR`]. Returns whether any parabola was kept.
    pub(crate) fn build<S: StepCount>(&mut self, steps: &[S]) -> bool {
        self.apexes.clear();
        self.boundaries.clear();
        let mut next = S::next_near(steps, 0);
        while next < steps.len() {
            let (q, s) = (next as i64, steps[next]);
            next = S::next_near(steps, next + 1);
            let fq = s.get() * s.get();
            // Pop parabolas that the new one hides entirely.
            while let Some(&(v, fv)) = self.apexes.last() {
                let meet = ((fq + q * q) - (fv + v * v)) as f64 / (2 * (q - v)) as f64;
                if meet <= *self.boundaries.last().expect("one boundary per apex") {
                    self.apexes.pop();
                    self.boundaries.pop();
                } else {
                    self.apexes.push((q, fq));
                    self.boundaries.push(meet);
                    break;
                }
            }
            if self.apexes.is_empty() {
                self.apexes.push((q, fq));
                self.boundaries.push(f64::NEG_INFINITY);
            }
        }
        !self.apexes.is_empty()
    }

    /// Each parabola's apex `(v, f(v))` with the cells of `0..width` on which it is the
    /// lowest: `(boundaries[k], boundaries[k + 1]]` in whole cells (a tie at a boundary gives
    /// the same value either way). Each span starts where the previous one ended.
    fn spans(&self, width: usize) -> impl Iterator<Item = ((i64, i64), Range<usize>)> + '_ {
        let after = move |boundary: f64| (floor(boundary) + 1).clamp(0, width as i64) as usize;
        let mut start = 0;
        self.apexes.iter().enumerate().map(move |(k, &apex)| {
            let end = match self.boundaries.get(k + 1) {
                Some(&next) => after(next).max(start),
                None => width,
            };
            let span = start..end;
            start = end;
            (apex, span)
        })
    }

    /// Call `visit(x, squared distance)` for each `x` of `0..width`, ascending.
    pub(crate) fn evaluate(&self, width: usize, mut visit: impl FnMut(usize, u64)) {
        for ((v, fv), span) in self.spans(width) {
            for x in span {
                let dx = x as i64 - v;
                visit(x, (dx * dx + fv) as u64);
            }
        }
    }

    /// Call `visit(run)`, ascending, for the maximal runs of cells of `0..width` whose squared
    /// distance is at most `roots.limit()`. On the span where a parabola is lowest, those cells
    /// are the ones within `√(limit − f(v))` of its apex, so no cell is evaluated one by one;
    /// runs of neighbouring parabolas that touch are joined before they are visited.
    pub(crate) fn runs_within(
        &self,
        width: usize,
        roots: &SquareRoots,
        mut visit: impl FnMut(Range<usize>),
    ) {
        let mut pending: Option<Range<usize>> = None;
        for ((v, fv), span) in self.spans(width) {
            let Some(room) = roots.limit.checked_sub(fv as u64) else {
                continue;
            };
            let half = roots.floor_sqrt(room) as i64;
            let from = (v - half).max(span.start as i64) as usize;
            let to = ((v + half + 1).max(0) as usize).min(span.end);
            if from >= to {
                continue;
            }
            pending = match pending {
                Some(run) if run.end == from => Some(run.start..to),
                Some(run) => {
                    visit(run);
                    Some(from..to)
                }
                None => Some(from..to),
            };
        }
        if let Some(run) = pending {
            visit(run);
        }
    }
}

/// A limit on squared distances, and `⌊√n⌋` for `n` up to it: tabulated for small limits (the
/// radius of an inflation is a few cells), computed otherwise.
#[derive(Debug)]
pub(crate) struct SquareRoots {
    limit: u64,
    table: Vec<u32>,
}

impl SquareRoots {
    /// The largest limit whose roots are tabulated.
    const TABULATED: u64 = 1 << 14;

    pub(crate) fn new(limit: u64) -> SquareRoots {
        let table = if limit <= Self::TABULATED {
            (0..=limit).map(|n| isqrt(n) as u32).collect()
        } else {
            Vec::new()
        };
        SquareRoots { limit, table }
    }

    fn floor_sqrt(&self, n: u64) -> u64 {
        match self.table.get(n as usize) {
            Some(&root) => u64::from(root),
            None => isqrt(n),
        }
    }
}

/// `⌊b⌋` without a call into libm (finite `b` of moderate size, or ±∞ clamped).
fn floor(b: f64) -> i64 {
    let truncated = b as i64;
    if (truncated as f64) > b {
        truncated.saturating_sub(1)
    } else {
        truncated
    }
}

/// `⌊√n⌋`, exactly.
fn isqrt(n: u64) -> u64 {
    let mut root = (n as f64).sqrt() as u64;
    while root.checked_mul(root).is_none_or(|square| square > n) {
        root -= 1;
    }
    while (root + 1)
        .checked_mul(root + 1)
        .is_some_and(|square| square <= n)
    {
        root += 1;
    }
    root
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_floor_and_square_root() {
        assert_eq!(
            (
                floor(2.5),
                floor(-2.5),
                floor(-3.0),
                floor(f64::NEG_INFINITY)
            ),
            (2, -3, -3, i64::MIN)
        );
        for n in [0, 1, 2, 3, 4, 48, 49, 50, u64::MAX, (1 << 52) + 1] {
            let r = isqrt(n);
            assert!(
                r * r <= n && (r + 1).checked_mul(r + 1).is_none_or(|s| s > n),
                "{n}"
            );
        }
    }

    #[test]
    fn columns_saturate_past_the_bound() {
        // One column of five cells, an obstacle at the bottom.
        let steps = column_steps(1, 5, 2u8, |i| i == 0);
        assert_eq!(steps, vec![0, 1, 2, u8::MAX, u8::MAX]);
        let unbounded = column_steps(1, 5, u32::MAX - 1, |i| i == 4);
        assert_eq!(unbounded, vec![4, 3, 2, 1, 0]);
    }

    #[test]
    fn envelope_of_two_apexes() {
        let mut envelope = LowerEnvelope::default();
        assert!(!envelope.build(&[u32::MAX; 3]));
        assert!(envelope.build(&[0, u32::MAX, u32::MAX, u32::MAX, 1]));
        let mut values = Vec::new();
        envelope.evaluate(5, |x, d| values.push((x, d)));
        assert_eq!(values, vec![(0, 0), (1, 1), (2, 4), (3, 2), (4, 1)]);
        let mut runs = Vec::new();
        envelope.runs_within(5, &SquareRoots::new(2), |run| runs.push(run));
        assert_eq!(runs, vec![0..2, 3..5]);
        runs.clear();
        envelope.runs_within(5, &SquareRoots::new(1 << 20), |run| runs.push(run));
        assert_eq!(runs, vec![0..5], "touching runs are joined");
        runs.clear();
        envelope.runs_within(5, &SquareRoots::new(0), |run| runs.push(run));
        assert_eq!(runs, vec![0..1]);
    }
}
