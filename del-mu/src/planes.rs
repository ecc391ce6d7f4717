//! Bit planes over grid × worlds: one padded plane of u64 words per world, with a one-cell
//! border of zero bits around the grid so that neighbour lookups need no bounds checks.

use crate::grid::{Connectivity, GridLayer};

/// The padded geometry of `width × height` cells in `num_worlds` worlds.
///
/// Row `y` of the grid is padded row `y + 1`, column `x` padded column `x + 1`; a padded row
/// is `row_bits` bits (a whole number of u64 words), and world `w` starts at bit
/// `w * plane_bits`. A cell's global index is a `u32`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(crate) struct Layout {
    pub width: usize,
    pub height: usize,
    pub num_worlds: usize,
    pub row_bits: usize,
    pub plane_bits: usize,
}

impl Layout {
    pub fn new(width: usize, height: usize, num_worlds: usize) -> Self {
        let row_bits = (width + 2).div_ceil(64) * 64;
        Self {
            width,
            height,
            num_worlds,
            row_bits,
            plane_bits: row_bits * (height + 2),
        }
    }

    /// Total bits over all worlds.
    pub fn total_bits(&self) -> usize {
        self.plane_bits * self.num_worlds
    }

    #[inline]
    pub fn index(&self, world: usize, x: usize, y: usize) -> u32 {
        (world * self.plane_bits + (y + 1) * self.row_bits + x + 1) as u32
    }

    /// The index offsets of the moves, in the order of [`Connectivity::moves`].
    pub fn offsets(&self, connectivity: Connectivity) -> Vec<isize> {
        connectivity
            .moves()
            .iter()
            .map(|&(dx, dy)| dy as isize * self.row_bits as isize + dx as isize)
            .collect()
    }

    /// Cells over all worlds, without the border: the length of a result's arrays.
    pub fn cells(&self) -> usize {
        self.num_worlds * self.width * self.height
    }

    /// Padded stages (0 for none) in the unpadded order and encoding of a result
    /// ([`encode_stage`]).
    pub fn unpad_stages(&self, padded: &[u32]) -> Vec<i32> {
        let mut out = Vec::with_capacity(self.cells());
        for w in 0..self.num_worlds {
            for y in 0..self.height {
                let start = self.index(w, 0, y) as usize;
                out.extend(
                    padded[start..start + self.width]
                        .iter()
                        .map(|&s| encode_stage(s)),
                );
            }
        }
        out
    }

    /// Every interior index of world `world`, row by row.
    pub fn world_cells(&self, world: usize) -> impl Iterator<Item = u32> + '_ {
        (0..self.height).flat_map(move |y| (0..self.width).map(move |x| self.index(world, x, y)))
    }
}

/// A stage with 0 for none, in a result's encoding: −1 for none. Stages are at most the
/// number of cells, below 2^31.
#[inline]
pub(crate) fn encode_stage(stage: u32) -> i32 {
    (stage as i32) | -i32::from(stage == 0)
}

/// The eight bits of each byte as booleans, least significant first.
static BYTE_BOOLS: [[bool; 8]; 256] = {
    let mut table = [[false; 8]; 256];
    let mut byte = 0;
    while byte < 256 {
        let mut k = 0;
        while k < 8 {
            table[byte][k] = byte >> k & 1 == 1;
            k += 1;
        }
        byte += 1;
    }
    table
};

/// One bit per global index of a [`Layout`].
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(crate) struct Planes {
    words: Vec<u64>,
}

impl Planes {
    pub fn empty(layout: &Layout) -> Self {
        Self {
            words: vec![0; layout.total_bits() / 64],
        }
    }

    /// The planes with `plane` (the words of one world) in each world where `in_world` holds.
    fn replicated(layout: &Layout, plane: &[u64], mut in_world: impl FnMut(usize) -> bool) -> Self {
        let mut words = Vec::with_capacity(layout.total_bits() / 64);
        for w in 0..layout.num_worlds {
            if in_world(w) {
                words.extend_from_slice(plane);
            } else {
                words.resize(words.len() + plane.len(), 0);
            }
        }
        Self { words }
    }

    /// One world's padded words with the rows of `row_bits(y, k)` (64 cells from column k of
    /// row y, as bits) copied in, a u64 word at a time.
    fn world_plane(layout: &Layout, mut row_bits: impl FnMut(usize, usize) -> u64) -> Vec<u64> {
        let mut plane = vec![0u64; layout.plane_bits / 64];
        for y in 0..layout.height {
            let row_start = (y + 1) * layout.row_bits + 1;
            for k in (0..layout.width).step_by(64) {
                let len = (layout.width - k).min(64);
                let bits = row_bits(y, k) & low_mask(len);
                or_bits(&mut plane, row_start + k, bits);
            }
        }
        plane
    }

    /// Every interior cell of every world.
    pub fn interior(layout: &Layout) -> Self {
        let plane = Self::world_plane(layout, |_, _| u64::MAX);
        Self::replicated(layout, &plane, |_| true)
    }

    /// The planes of a layer that is the same in every world.
    pub fn from_layer(layout: &Layout, layer: &GridLayer) -> Self {
        let plane = Self::layer_plane(layout, layer);
        Self::replicated(layout, &plane, |_| true)
    }

    fn layer_plane(layout: &Layout, layer: &GridLayer) -> Vec<u64> {
        let words = layer.words();
        Self::world_plane(layout, |y, k| read_bits(words, y * layout.width + k))
    }

    /// The planes of one layer per world.
    pub fn from_layers(layout: &Layout, layers: &[GridLayer]) -> Self {
        let mut words = Vec::with_capacity(layout.total_bits() / 64);
        for layer in layers {
            words.extend(Self::layer_plane(layout, layer));
        }
        Self { words }
    }

    /// Every interior cell of the worlds where `bits` is true.
    pub fn from_world_bits(layout: &Layout, bits: &[bool]) -> Self {
        let plane = Self::world_plane(layout, |_, _| u64::MAX);
        Self::replicated(layout, &plane, |w| bits[w])
    }

    /// In-place union.
    pub fn union_with(&mut self, other: &Planes) {
        for (a, b) in self.words.iter_mut().zip(&other.words) {
            *a |= b;
        }
    }

    /// In-place intersection.
    pub fn intersect_with(&mut self, other: &Planes) {
        for (a, b) in self.words.iter_mut().zip(&other.words) {
            *a &= b;
        }
    }

    /// The interior bits as booleans in the unpadded order of a result's arrays
    /// (`world · width · height + y · width + x`).
    pub fn to_bools(&self, layout: &Layout) -> Vec<bool> {
        let mut out = Vec::with_capacity(layout.cells());
        for w in 0..layout.num_worlds {
            for y in 0..layout.height {
                self.append_bools(layout.index(w, 0, y), layout.width, &mut out);
            }
        }
        out
    }

    /// Appends the bits `start .. start + len` to `out` as booleans (the conversion of a
    /// row into the buffer of a (worlds, height, width) array): 64 bits a window,
    /// unpacked eight at a time through a table of the 256 bytes' bits into a buffer on the
    /// stack, and appended with one capacity check per window.
    fn append_bools(&self, start: u32, len: usize, out: &mut Vec<bool>) {
        let mut bit = start as usize;
        let end = bit + len;
        let mut buffer = [false; 64];
        while bit < end {
            let (word, shift) = (bit / 64, bit % 64);
            // The 64 bits from `bit` on, across two words when `bit` is not word-aligned.
            let mut window = self.words[word] >> shift;
            if shift != 0 {
                if let Some(next) = self.words.get(word + 1) {
                    window |= next << (64 - shift);
                }
            }
            for (k, eight) in buffer.chunks_exact_mut(8).enumerate() {
                eight.copy_from_slice(&BYTE_BOOLS[(window >> (8 * k)) as u8 as usize]);
            }
            let take = (end - bit).min(64);
            out.extend_from_slice(&buffer[..take]);
            bit += take;
        }
    }

    #[inline]
    pub fn contains(&self, g: u32) -> bool {
        self.words[(g >> 6) as usize] >> (g & 63) & 1 == 1
    }

    /// Adds `g`; returns whether it was new.
    #[inline]
    pub fn insert(&mut self, g: u32) -> bool {
        let word = &mut self.words[(g >> 6) as usize];
        let mask = 1u64 << (g & 63);
        let new = *word & mask == 0;
        *word |= mask;
        new
    }

    /// The fraction of words that are neither all zeros nor all ones.
    pub fn mixed_word_fraction(&self) -> f64 {
        let mixed = self
            .words
            .iter()
            .filter(|&&w| w != 0 && w != u64::MAX)
            .count();
        mixed as f64 / self.words.len().max(1) as f64
    }

    /// `within \ self`: the complement inside the interior, so the border stays zero.
    pub fn complement_within(&self, within: &Planes) -> Planes {
        Planes {
            words: self
                .words
                .iter()
                .zip(&within.words)
                .map(|(a, i)| i & !a)
                .collect(),
        }
    }

    #[cfg(test)]
    pub fn count(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The set indices, increasing.
    pub fn ones(&self) -> impl Iterator<Item = u32> + '_ {
        self.words.iter().enumerate().flat_map(|(i, &word)| {
            let mut rest = word;
            std::iter::from_fn(move || {
                if rest == 0 {
                    return None;
                }
                let bit = rest.trailing_zeros();
                rest &= rest - 1;
                Some((i as u32) << 6 | bit)
            })
        })
    }
}

/// The lowest `len` bits set (`len` ≤ 64).
fn low_mask(len: usize) -> u64 {
    if len >= 64 {
        u64::MAX
    } else {
        (1u64 << len) - 1
    }
}

/// The 64 bits of `words` from bit `start` (zeros past the end).
fn read_bits(words: &[u64], start: usize) -> u64 {
    let (i, shift) = (start / 64, start % 64);
    let low = words.get(i).copied().unwrap_or(0) >> shift;
    let high = if shift == 0 {
        0
    } else {
        words.get(i + 1).copied().unwrap_or(0) << (64 - shift)
    };
    low | high
}

/// ORs `bits` into `words` from bit `start`.
fn or_bits(words: &mut [u64], start: usize, bits: u64) {
    let (i, shift) = (start / 64, start % 64);
    words[i] |= bits << shift;
    if shift != 0 && bits >> (64 - shift) != 0 {
        words[i + 1] |= bits >> (64 - shift);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_round_trips_and_border_is_zero() {
        let layout = Layout::new(70, 3, 2);
        assert_eq!(layout.row_bits, 128);
        assert_eq!(layout.index(1, 69, 2) as usize, 128 * 5 + 3 * 128 + 70);
        let interior = Planes::interior(&layout);
        assert_eq!(interior.count(), 70 * 3 * 2);
        assert!(!interior.contains(layout.index(0, 0, 0) - 1));
        let p = Planes::from_layer(&layout, &GridLayer::from_fn(70, 3, |x, _| x == 3));
        assert_eq!(p.ones().count(), 6);
        assert_eq!(p.complement_within(&interior).count(), 70 * 3 * 2 - 6);
        assert_eq!(layout.offsets(Connectivity::Four), [1, -1, 128, -128]);
    }

    #[test]
    fn word_copies_agree_with_cell_by_cell_insertion() {
        for (w, h) in [(1, 1), (63, 2), (64, 3), (65, 2), (130, 3), (310, 4)] {
            let layout = Layout::new(w, h, 2);
            let layer = GridLayer::from_fn(w, h, |x, y| (x * 7 + y * 3) % 5 < 2);
            let mut expected = Planes::empty(&layout);
            let mut interior = Planes::empty(&layout);
            for world in 0..2 {
                for y in 0..h {
                    for x in 0..w {
                        interior.insert(layout.index(world, x, y));
                        if layer.get(x, y) {
                            expected.insert(layout.index(world, x, y));
                        }
                    }
                }
            }
            assert_eq!(Planes::from_layer(&layout, &layer), expected, "{w} x {h}");
            assert_eq!(
                Planes::from_layers(&layout, &[layer.clone(), layer.clone()]),
                expected
            );
            assert_eq!(Planes::interior(&layout), interior);
            let one = Planes::from_world_bits(&layout, &[false, true]);
            assert_eq!(one.count(), w * h);
            assert!(one.contains(layout.index(1, w - 1, h - 1)));
        }
    }
}
