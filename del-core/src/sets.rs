//! Bitsets of worlds and events, the currency of bottom-up model checking.

use crate::ids::{EventId, WorldId};
use smallvec::SmallVec;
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

/// A set of ids below a fixed universe size, stored as a bitset of 64-bit words. Sets over
/// at most 128 ids live inline, without a heap allocation: most epistemic states are that
/// small, and model checking creates one set per subformula.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct IdSet<I> {
    words: SmallVec<[u64; 2]>,
    universe: usize,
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
            words: smallvec::smallvec![0; universe.div_ceil(64)],
            universe,
            _id: PhantomData,
        }
    }

    /// The full set over a universe of `universe` ids.
    #[must_use]
    pub fn full(universe: usize) -> Self {
        let mut set = Self {
            words: smallvec::smallvec![u64::MAX; universe.div_ceil(64)],
            universe,
            _id: PhantomData,
        };
        set.clear_tail();
        set
    }

    /// Keeps the bits past the universe at zero, the invariant every operation relies on.
    fn clear_tail(&mut self) {
        let extra = self.universe % 64;
        if extra != 0 {
            if let Some(last) = self.words.last_mut() {
                *last &= (1u64 << extra) - 1;
            }
        }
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

    /// The set of the ids `i < universe` for which `member(i)` holds, built a word at a time.
    #[must_use]
    pub fn from_fn(universe: usize, mut member: impl FnMut(I) -> bool) -> Self {
        let mut set = Self::empty(universe);
        for (k, word) in set.words.iter_mut().enumerate() {
            let base = k * 64;
            let mut bits = 0u64;
            for b in 0..(universe - base).min(64) {
                if member(I::from_index(base + b)) {
                    bits |= 1 << b;
                }
            }
            *word = bits;
        }
        set
    }

    /// The set over a universe of at most 64 ids whose members are the bits of `word`.
    pub(crate) fn from_word(universe: usize, word: u64) -> Self {
        debug_assert!(universe <= 64);
        let mut set = Self::empty(universe);
        if let Some(first) = set.words.first_mut() {
            *first = word;
        }
        set.clear_tail();
        set
    }

    /// The size of the universe (not of the set).
    #[must_use]
    pub fn universe(&self) -> usize {
        self.universe
    }

    /// The number of ids in the set.
    #[must_use]
    pub fn len(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether the set is empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }

    /// Whether `id` is in the set.
    #[inline]
    #[must_use]
    pub fn contains(&self, id: I) -> bool {
        let i = id.to_index();
        i < self.universe && self.words[i / 64] >> (i % 64) & 1 == 1
    }

    /// Adds `id`; returns whether it was new.
    ///
    /// # Panics
    ///
    /// Panics if `id` is outside the universe.
    #[inline]
    pub fn insert(&mut self, id: I) -> bool {
        let i = id.to_index();
        assert!(
            i < self.universe,
            "id {i} outside a universe of {}",
            self.universe
        );
        let word = &mut self.words[i / 64];
        let mask = 1u64 << (i % 64);
        let new = *word & mask == 0;
        *word |= mask;
        new
    }

    /// Removes `id`.
    pub fn remove(&mut self, id: I) {
        let i = id.to_index();
        if i < self.universe {
            self.words[i / 64] &= !(1u64 << (i % 64));
        }
    }

    /// The ids in the set, in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = I> + '_ {
        self.words.iter().enumerate().flat_map(|(k, &word)| {
            let mut rest = word;
            std::iter::from_fn(move || {
                if rest == 0 {
                    return None;
                }
                let b = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                Some(I::from_index(k * 64 + b))
            })
        })
    }

    /// The smallest id in the set.
    #[must_use]
    pub fn first(&self) -> Option<I> {
        self.iter().next()
    }

    fn zip_with(&mut self, other: &Self, op: impl Fn(u64, u64) -> u64) {
        debug_assert_eq!(
            self.universe, other.universe,
            "sets over different universes"
        );
        for (a, &b) in self.words.iter_mut().zip(&other.words) {
            *a = op(*a, b);
        }
    }

    /// In-place intersection.
    pub fn intersect_with(&mut self, other: &Self) {
        self.zip_with(other, |a, b| a & b);
    }

    /// In-place union.
    pub fn union_with(&mut self, other: &Self) {
        self.zip_with(other, |a, b| a | b);
    }

    /// In-place difference.
    pub fn difference_with(&mut self, other: &Self) {
        self.zip_with(other, |a, b| a & !b);
    }

    /// In-place symmetric difference.
    pub fn symmetric_difference_with(&mut self, other: &Self) {
        self.zip_with(other, |a, b| a ^ b);
    }

    /// In-place complement within the universe.
    pub fn complement(&mut self) {
        for w in &mut self.words {
            *w = !*w;
        }
        self.clear_tail();
    }

    /// Whether every id of `self` is in `other`.
    #[must_use]
    pub fn is_subset(&self, other: &Self) -> bool {
        self.words
            .iter()
            .zip(&other.words)
            .all(|(&a, &b)| a & !b == 0)
            && self.words.iter().skip(other.words.len()).all(|&a| a == 0)
    }

    /// Whether the two sets share an id.
    #[must_use]
    pub fn intersects(&self, other: &Self) -> bool {
        self.words
            .iter()
            .zip(&other.words)
            .any(|(&a, &b)| a & b != 0)
    }

    /// The words of the bitset (bit `i % 64` of word `i / 64` is id `i`).
    #[must_use]
    pub fn as_words(&self) -> &[u64] {
        &self.words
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

#[cfg(test)]
mod oracle {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    proptest! {
        /// The word-level set operations agree with a `BTreeSet` on every universe size,
        /// across the inline/heap boundary at 128 ids.
        #[test]
        fn set_operations_agree_with_btreeset(
            universe in 0usize..300,
            a in prop::collection::vec(0usize..300, 0..40),
            b in prop::collection::vec(0usize..300, 0..40),
        ) {
            let a: BTreeSet<usize> = a.into_iter().filter(|&i| i < universe).collect();
            let b: BTreeSet<usize> = b.into_iter().filter(|&i| i < universe).collect();
            let set = |s: &BTreeSet<usize>| WorldSet::from_ids(universe, s.iter().map(|&i| WorldId::new(i)));
            let items = |s: &WorldSet| s.iter().map(WorldId::index).collect::<BTreeSet<_>>();
            let (sa, sb) = (set(&a), set(&b));
            prop_assert_eq!(items(&sa), a.clone());
            prop_assert_eq!(sa.len(), a.len());
            let mut u = sa.clone(); u.union_with(&sb);
            prop_assert_eq!(items(&u), a.union(&b).copied().collect::<BTreeSet<_>>());
            let mut i = sa.clone(); i.intersect_with(&sb);
            prop_assert_eq!(items(&i), a.intersection(&b).copied().collect::<BTreeSet<_>>());
            let mut d = sa.clone(); d.difference_with(&sb);
            prop_assert_eq!(items(&d), a.difference(&b).copied().collect::<BTreeSet<_>>());
            let mut x = sa.clone(); x.symmetric_difference_with(&sb);
            prop_assert_eq!(items(&x), a.symmetric_difference(&b).copied().collect::<BTreeSet<_>>());
            let mut c = sa.clone(); c.complement();
            prop_assert_eq!(items(&c), (0..universe).filter(|i| !a.contains(i)).collect::<BTreeSet<_>>());
            prop_assert_eq!(sa.is_subset(&sb), a.is_subset(&b));
            prop_assert_eq!(sa.intersects(&sb), !a.is_disjoint(&b));
            prop_assert_eq!(sa.first().map(WorldId::index), a.first().copied());
            prop_assert_eq!(WorldSet::full(universe).len(), universe);
            let f = WorldSet::from_fn(universe, |w| a.contains(&w.index()));
            prop_assert_eq!(f, sa);
        }
    }
}
