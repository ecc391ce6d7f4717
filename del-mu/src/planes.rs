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

    /// Every interior index of world `world`, row by row.
    pub fn world_cells(&self, world: usize) -> impl Iterator<Item = u32> + '_ {
        (0..self.height).flat_map(move |y| (0..self.width).map(move |x| self.index(world, x, y)))
    }
}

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

    /// Every interior cell of every world.
    pub fn interior(layout: &Layout) -> Self {
        let mut p = Self::empty(layout);
        for w in 0..layout.num_worlds {
            for g in layout.world_cells(w) {
                p.insert(g);
            }
        }
        p
    }

    /// The planes of a layer that is the same in every world.
    pub fn from_layer(layout: &Layout, layer: &GridLayer) -> Self {
        let mut p = Self::empty(layout);
        for (x, y) in layer.cells() {
            for w in 0..layout.num_worlds {
                p.insert(layout.index(w, x, y));
            }
        }
        p
    }

    /// The planes of one layer per world.
    pub fn from_layers(layout: &Layout, layers: &[GridLayer]) -> Self {
        let mut p = Self::empty(layout);
        for (w, layer) in layers.iter().enumerate() {
            for (x, y) in layer.cells() {
                p.insert(layout.index(w, x, y));
            }
        }
        p
    }

    /// Every interior cell of the worlds where `bits` is true.
    pub fn from_world_bits(layout: &Layout, bits: &[bool]) -> Self {
        let mut p = Self::empty(layout);
        for (w, _) in bits.iter().enumerate().filter(|(_, &b)| b) {
            for g in layout.world_cells(w) {
                p.insert(g);
            }
        }
        p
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
}
