//! Whether a renaming fixes a stored state (maps it to a bisimilar state): the exact test
//! behind every action a search skips as symmetric, with what it needs of the state prepared
//! once for all the swaps tried there.

use super::rename::Renaming;
use super::signature::View;
use del_core::{DistributedGroups, KripkeModel, RenameCache, WorldId};
use rustc_hash::FxHashMap;

/// A stored state, prepared to be tested against several renamings.
pub(super) struct Stabiliser<'a> {
    state: View<'a>,
    keep: &'a DistributedGroups,
    /// A model's world of each valuation, built at the first test, or `None` inside when two
    /// worlds share a valuation (then canonical forms decide).
    world_of: Option<Option<FxHashMap<&'a [u64], usize>>>,
    /// A model's canonical form, built at the first test that needs it.
    canonical: Option<del_core::CanonicalState>,
    /// The words of a packed image.
    words: Vec<u64>,
}

impl<'a> Stabiliser<'a> {
    pub(super) fn new(state: View<'a>, keep: &'a DistributedGroups) -> Self {
        Self {
            state,
            keep,
            world_of: None,
            canonical: None,
            words: Vec::new(),
        }
    }

    /// Whether `renaming` maps the state to a bisimilar one.
    ///
    /// A packed state is canonical, so it is fixed exactly when the packed canonical form of
    /// its image is its own words. A model (a canonical state too large to pack) is tested
    /// directly when no two of its worlds share a valuation (see [`fixed_by`]), by canonical
    /// forms otherwise.
    pub(super) fn fixes(&mut self, renaming: &Renaming, rename: &mut RenameCache) -> bool {
        match self.state {
            View::Packed(packed) => {
                self.words.clear();
                packed
                    .renamed_into(
                        &renaming.atoms,
                        &renaming.agents,
                        self.keep,
                        rename,
                        &mut self.words,
                    )
                    .expect("a swap renames within the vocabulary");
                self.words == packed.words()
            }
            View::Model(model) => {
                let world_of = self
                    .world_of
                    .get_or_insert_with(|| worlds_by_valuation(model));
                if let Some(world_of) = world_of {
                    return fixed_by(model, renaming, world_of);
                }
                let moved = model
                    .renamed(&renaming.atoms, &renaming.agents)
                    .expect("a swap renames within the vocabulary");
                let here = self
                    .canonical
                    .get_or_insert_with(|| model.canonical_preserving(self.keep));
                moved.canonical_preserving(self.keep) == *here
            }
        }
    }
}

/// Each world of `model` by its valuation, or `None` if two worlds share one.
fn worlds_by_valuation(model: &KripkeModel) -> Option<FxHashMap<&[u64], usize>> {
    let valuations = model.valuations();
    let mut world_of = FxHashMap::default();
    world_of.reserve(model.num_worlds());
    for w in model.worlds() {
        if world_of.insert(valuations.world(w), w.index()).is_some() {
            return None;
        }
    }
    Some(world_of)
}

/// Whether `renaming` maps `model` (a contracted state whose worlds `world_of` finds by
/// valuation) to an isomorphic model: an isomorphism can only map each world to the world
/// whose valuation is its renamed valuation. Two contracted models are bisimilar exactly when
/// they are isomorphic, so this is the same test as comparing canonical forms.
///
/// # Complexity
///
/// O(|W| · |P| / 64 + Σ_a |R_a|), with relations stored by classes compared class by class.
fn fixed_by(model: &KripkeModel, renaming: &Renaming, world_of: &FxHashMap<&[u64], usize>) -> bool {
    let valuations = model.valuations();
    let mut image = vec![0usize; model.num_worlds()];
    let mut bits = vec![0u64; valuations.stride()];
    for w in model.worlds() {
        bits.fill(0);
        for (k, &word) in valuations.world(w).iter().enumerate() {
            let mut word = word;
            while word != 0 {
                let q = renaming.atoms[k * 64 + word.trailing_zeros() as usize].index();
                bits[q / 64] |= 1 << (q % 64);
                word &= word - 1;
            }
        }
        let Some(&v) = world_of.get(&bits[..]) else {
            return false;
        };
        if model.is_designated(w) != model.is_designated(WorldId::new(v)) {
            return false;
        }
        image[w.index()] = v;
    }
    let mut mapped: Vec<usize> = Vec::new();
    model.vocab().agents().all(|a| {
        let from = model.relation(a);
        let to = model.relation(renaming.agents[a.index()]);
        match (from.classes(), to.classes()) {
            (Some(mine), Some(theirs)) => same_classes(mine, theirs, &image),
            _ => model.worlds().all(|w| {
                let successors = from.successors(w);
                let targets = to.successors(WorldId::new(image[w.index()]));
                if targets.len() != successors.len() {
                    return false;
                }
                // Rows are sorted: the mapped row, sorted, must be the target's row.
                mapped.clear();
                mapped.extend(successors.iter().map(|v| image[v.index()]));
                mapped.sort_unstable();
                mapped.iter().zip(targets).all(|(&x, t)| x == t.index())
            }),
        }
    })
}

/// Whether the bijection `image` maps the partition `mine` onto `theirs` (classes of each
/// world, numbered densely).
fn same_classes(mine: &[u32], theirs: &[u32], image: &[usize]) -> bool {
    let classes = mine.len() + 1;
    let mut forward = vec![u32::MAX; classes];
    let mut backward = vec![u32::MAX; classes];
    for (w, &c) in mine.iter().enumerate() {
        let d = theirs[image[w]];
        let (c, d) = (c as usize, d as usize);
        if c >= classes || d >= classes {
            return false;
        }
        if forward[c] == u32::MAX && backward[d] == u32::MAX {
            forward[c] = d as u32;
            backward[d] = c as u32;
        } else if forward[c] != d as u32 || backward[d] != c as u32 {
            return false;
        }
    }
    true
}
