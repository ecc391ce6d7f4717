//! Plain grid layers (a width × height array of booleans) and the grid moves of ◇ and □.

use std::fmt;

/// The moves of one grid step, chosen per evaluation.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug, Default)]
#[non_exhaustive]
pub enum Connectivity {
    /// North, south, east and west.
    #[default]
    Four,
    /// The four of [`Connectivity::Four`] and the four diagonals.
    Eight,
}

impl Connectivity {
    /// The (dx, dy) of each move, in a fixed order.
    #[must_use]
    pub fn moves(self) -> &'static [(i32, i32)] {
        match self {
            Connectivity::Four => &[(1, 0), (-1, 0), (0, 1), (0, -1)],
            Connectivity::Eight => &[
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ],
        }
    }
}

/// A width × height layer of booleans, one bit per cell, row-major with `y` the row.
///
/// This is the grid an atom reads: the crate knows nothing of occupancy or robots.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct GridLayer {
    width: usize,
    height: usize,
    bits: Vec<u64>,
}

impl GridLayer {
    /// An all-false layer.
    #[must_use]
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            bits: vec![0; (width * height).div_ceil(64)],
        }
    }

    /// The layer with `f(x, y)` at each cell.
    #[must_use]
    pub fn from_fn(width: usize, height: usize, mut f: impl FnMut(usize, usize) -> bool) -> Self {
        let mut layer = Self::new(width, height);
        for y in 0..height {
            for x in 0..width {
                if f(x, y) {
                    layer.set(x, y, true);
                }
            }
        }
        layer
    }

    /// The layer whose cell (x, y) is `cells[y · width + x]` (row-major, as a (height, width)
    /// array holds it), or None when `cells` has not `width · height` entries.
    ///
    /// # Complexity
    ///
    /// O(width · height), packing 64 cells a word.
    #[must_use]
    pub fn from_bools(width: usize, height: usize, cells: &[bool]) -> Option<Self> {
        if cells.len() != width.checked_mul(height)? {
            return None;
        }
        let bits = cells.chunks(64).map(pack_word).collect();
        Some(Self {
            width,
            height,
            bits,
        })
    }

    /// An all-true layer.
    #[must_use]
    pub fn full(width: usize, height: usize) -> Self {
        Self::from_fn(width, height, |_, _| true)
    }

    /// The width (number of columns).
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// The height (number of rows).
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The value at `(x, y)`; false outside the layer.
    #[inline]
    #[must_use]
    pub fn get(&self, x: usize, y: usize) -> bool {
        if x >= self.width || y >= self.height {
            return false;
        }
        let i = y * self.width + x;
        self.bits[i / 64] >> (i % 64) & 1 == 1
    }

    /// Sets the value at `(x, y)`.
    ///
    /// # Panics
    ///
    /// Panics if `(x, y)` is outside the layer.
    pub fn set(&mut self, x: usize, y: usize, value: bool) {
        assert!(
            x < self.width && y < self.height,
            "cell ({x}, {y}) outside the layer"
        );
        let i = y * self.width + x;
        if value {
            self.bits[i / 64] |= 1 << (i % 64);
        } else {
            self.bits[i / 64] &= !(1 << (i % 64));
        }
    }

    /// The packed bits: cell (x, y) is bit `y · width + x`; bits past the last cell are zero.
    pub(crate) fn words(&self) -> &[u64] {
        &self.bits
    }

    /// The number of true cells.
    #[must_use]
    pub fn count(&self) -> usize {
        self.bits.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The true cells, row by row.
    pub fn cells(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.height)
            .flat_map(move |y| (0..self.width).map(move |x| (x, y)))
            .filter(move |&(x, y)| self.get(x, y))
    }
}

impl fmt::Debug for GridLayer {
    /// One line per row, `#` for true and `.` for false.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "GridLayer {}x{}", self.width, self.height)?;
        for y in 0..self.height {
            for x in 0..self.width {
                f.write_str(if self.get(x, y) { "#" } else { "." })?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

/// Up to 64 cells as the bits of a word, cell `k` at bit `k`: eight at a time, the eight
/// bytes (each 0 or 1) read as one integer and their low bits gathered into one byte by a
/// multiplication (bit `k` of the top byte of `bytes · 0x0102040810204080` is byte `k`'s low
/// bit; no other product term reaches that byte, nor carries into it).
fn pack_word(cells: &[bool]) -> u64 {
    const GATHER: u64 = 0x0102_0408_1020_4080;
    cells.chunks(8).enumerate().fold(0, |word, (k, eight)| {
        let mut bytes = [0u8; 8];
        for (byte, &cell) in bytes.iter_mut().zip(eight) {
            *byte = u8::from(cell);
        }
        let gathered = u64::from_le_bytes(bytes).wrapping_mul(GATHER) >> 56;
        word | gathered << (8 * k)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_get_count() {
        let mut l = GridLayer::new(3, 2);
        l.set(2, 1, true);
        assert!(l.get(2, 1));
        assert!(!l.get(1, 1));
        assert!(!l.get(5, 0));
        assert_eq!(l.count(), 1);
        assert_eq!(l.cells().collect::<Vec<_>>(), [(2, 1)]);
        l.set(2, 1, false);
        assert_eq!(l.count(), 0);
    }

    #[test]
    fn from_bools_packs_like_from_fn() {
        // Widths around a word's 64 bits, so that rows straddle words in every way.
        for (width, height) in [(1, 1), (3, 2), (63, 3), (64, 2), (65, 3), (130, 2)] {
            let pattern = |x: usize, y: usize| (x * 7 + y * 13) % 5 < 2;
            let cells: Vec<bool> = (0..height)
                .flat_map(|y| (0..width).map(move |x| pattern(x, y)))
                .collect();
            assert_eq!(
                GridLayer::from_bools(width, height, &cells),
                Some(GridLayer::from_fn(width, height, pattern))
            );
        }
        assert_eq!(GridLayer::from_bools(2, 2, &[true; 3]), None);
    }

    #[test]
    fn pack_word_is_the_bitwise_fold() {
        let naive = |cells: &[bool]| {
            cells
                .iter()
                .enumerate()
                .fold(0u64, |word, (k, &cell)| word | (u64::from(cell) << k))
        };
        // Every byte pattern at every byte position, and every length up to a word.
        for pattern in 0..=255u64 {
            for len in [1, 7, 8, 9, 31, 63, 64] {
                for position in 0..8 {
                    let cells: Vec<bool> = (0..len)
                        .map(|k| k / 8 == position && pattern >> (k % 8) & 1 == 1)
                        .collect();
                    assert_eq!(
                        pack_word(&cells),
                        naive(&cells),
                        "{pattern:#x} {len} {position}"
                    );
                }
            }
        }
        let all: Vec<bool> = vec![true; 64];
        assert_eq!(pack_word(&all), u64::MAX);
    }
}
