//! Bitsets of worlds and events, the currency of bottom-up model checking.

use crate::ids::{EventId, WorldId};
use fixedbitset::FixedBitSet;
use std::fmt;
use std::marker::PhantomData;

/// An id that indexes a dense bitset.
pub trait DenseId: Copy {
    /// Wraps a dense index.
    fn from_index(index: usize) -> Self;
    /// The dense index of this id.
    fn to_index(self) -> usize;
}

impl DenseId for WorldId {
    fn from_index(index: usize) -> Self {
        WorldId::new(index)
    }
    fn to_index(self) -> usize {
        self.index()
    }
}

impl DenseId for EventId {
    fn from_index(index: usize) -> Self {
        EventId::new(index)
    }
    fn to_index(self) -> usize {
        self.index()
    }
}

/// A set of ids below a fixed universe size, stored as a bitset.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct IdSet<I> {
    bits: FixedBitSet,
    _id: PhantomData<I>,
}

/// A set of worlds of one model.
pub type WorldSet = IdSet<WorldId>;
/// A set of events of one event model.
pub type EventSet = IdSet<EventId>;

impl<I: DenseId> IdSet<I> {
    /// The empty set over a universe of `universe` ids.
    #[must_use]
    pub fn empty(universe: usize) -> Self {
        Self {
            bits: FixedBitSet::with_capacity(universe),
            _id: PhantomData,
        }
    }

    /// The full set over a universe of `universe` ids.
    #[must_use]
    pub fn full(universe: usize) -> Self {
        let mut set = Self::empty(universe);
        set.bits.insert_range(..);
        set
    }

    /// The set of the given ids over a universe of `universe` ids.
    ///
    /// # Panics
    ///
    /// Panics if an id is outside the universe.
    #[must_use]
    pub fn from_ids(universe: usize, ids: impl IntoIterator<Item = I>) -> Self {
        let mut set = Self::empty(universe);
        for id in ids {
            set.insert(id);
        }
        set
    }

    /// The size of the universe (not of the set).
    #[must_use]
    pub fn universe(&self) -> usize {
        self.bits.len()
    }

    /// The number of ids in the set.
    #[must_use]
    pub fn len(&self) -> usize {
        self.bits.count_ones(..)
    }

    /// Whether the set is empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.bits.is_clear()
    }

    /// Whether `id` is in the set.
    #[must_use]
    pub fn contains(&self, id: I) -> bool {
        self.bits.contains(id.to_index())
    }

    /// Adds `id`; returns whether it was new.
    ///
    /// # Panics
    ///
    /// Panics if `id` is outside the universe.
    pub fn insert(&mut self, id: I) -> bool {
        !self.bits.put(id.to_index())
    }

    /// Removes `id`.
    pub fn remove(&mut self, id: I) {
        if id.to_index() < self.bits.len() {
            self.bits.set(id.to_index(), false);
        }
    }

    /// The ids in the set, in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = I> + '_ {
        self.bits.ones().map(I::from_index)
    }

    /// The smallest id in the set.
    #[must_use]
    pub fn first(&self) -> Option<I> {
        self.bits.minimum().map(I::from_index)
    }

    /// In-place intersection.
    pub fn intersect_with(&mut self, other: &Self) {
        self.bits.intersect_with(&other.bits);
    }

    /// In-place union.
    pub fn union_with(&mut self, other: &Self) {
        self.bits.union_with(&other.bits);
    }

    /// In-place difference.
    pub fn difference_with(&mut self, other: &Self) {
        self.bits.difference_with(&other.bits);
    }

    /// In-place symmetric difference.
    pub fn symmetric_difference_with(&mut self, other: &Self) {
        self.bits.symmetric_difference_with(&other.bits);
    }

    /// In-place complement within the universe.
    pub fn complement(&mut self) {
        self.bits.toggle_range(..);
    }

    /// Whether every id of `self` is in `other`.
    #[must_use]
    pub fn is_subset(&self, other: &Self) -> bool {
        self.bits.is_subset(&other.bits)
    }

    /// Whether the two sets share an id.
    #[must_use]
    pub fn intersects(&self, other: &Self) -> bool {
        !self.bits.is_disjoint(&other.bits)
    }

    /// The underlying bitset.
    #[must_use]
    pub fn as_bitset(&self) -> &FixedBitSet {
        &self.bits
    }
}

impl<I: DenseId + fmt::Debug> fmt::Debug for IdSet<I> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_set().entries(self.iter()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_algebra() {
        let mut a = WorldSet::from_ids(5, [WorldId::new(0), WorldId::new(3)]);
        let b = WorldSet::from_ids(5, [WorldId::new(3), WorldId::new(4)]);
        assert!(a.intersects(&b));
        a.union_with(&b);
        assert_eq!(a.len(), 3);
        a.complement();
        assert_eq!(a.iter().map(WorldId::index).collect::<Vec<_>>(), [1, 2]);
        assert!(!a.insert(WorldId::new(1)));
        assert_eq!(format!("{a:?}"), "{w1, w2}");
    }
}
