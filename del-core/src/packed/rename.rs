//! Renaming a packed state by a permutation of its atoms and agents straight to the packed
//! canonical form of the image (what a planner's symmetry reduction stores), and the reads of
//! a packed state's worlds that its signatures make, without building a model.

use super::contraction::{Contraction, Product};
use super::{bits, PackedRef, PACKED_MAX_WORLDS};
use crate::distributed::DistributedGroups;
use crate::error::{ModelError, ModelErrorKind};
use crate::ids::{AgentId, AtomId};

/// Scratch space of [`PackedRef::renamed_into`]: buffers that grow to the sizes the states
/// need and stay.
#[derive(Default, Debug)]
pub struct RenameCache {
    valuations: Vec<u64>,
    /// `successors[a * 64 + w]`, the layout the contraction reads.
    successors: Vec<u64>,
    /// Which atoms (then agents) an image was seen for, to check a permutation.
    seen: Vec<u64>,
    contraction: Contraction,
}

impl RenameCache {
    /// An empty cache.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }
}

impl<'a> PackedRef<'a> {
    /// The valuation of world `w`: bit `p % 64` of word `p / 64` for atom `p`.
    ///
    /// # Panics
    ///
    /// If `w` is not a world of the state.
    #[must_use]
    pub fn valuation(self, w: usize) -> &'a [u64] {
        assert!(w < self.num_worlds(), "world {w} of a packed state");
        let stride = self.stride();
        &self.valuations()[w * stride..(w + 1) * stride]
    }

    /// The worlds agent `a` considers possible at world `w`, as a word (bit `v` for world
    /// `v`).
    ///
    /// # Panics
    ///
    /// If `a` is not an agent or `w` not a world of the state.
    #[must_use]
    pub fn successor_word(self, a: AgentId, w: usize) -> u64 {
        let n = self.num_worlds();
        assert!(
            a.index() < self.num_agents() && w < n,
            "agent {a:?} at world {w} of a packed state"
        );
        self.successors()[a.index() * n + w]
    }

    /// The worlds agent `a` considers possible at each world, as words (see
    /// [`successor_word`](Self::successor_word)).
    ///
    /// # Panics
    ///
    /// If `a` is not an agent of the state.
    #[must_use]
    pub fn successor_row(self, a: AgentId) -> &'a [u64] {
        let n = self.num_worlds();
        assert!(
            a.index() < self.num_agents(),
            "agent {a:?} of a packed state"
        );
        &self.successors()[a.index() * n..(a.index() + 1) * n]
    }

    /// Appends to `out` the packed canonical form of this state with atom `p` renamed
    /// `atoms[p]` and agent `a` renamed `agents[a]`: the words that
    /// [`PackedState::from_canonical`](super::PackedState::from_canonical) gives for
    /// `model.renamed(atoms, agents)` contracted keeping `groups` (this state is canonical,
    /// so its image is contracted already: only the order of its worlds is computed again).
    ///
    /// # Errors
    ///
    /// [`ModelErrorKind::UnknownAtom`] or [`ModelErrorKind::UnknownAgent`] if `atoms` or
    /// `agents` is not a permutation of the state's atoms (the valuation words' bits) or
    /// agents; `out` is left as it was.
    ///
    /// # Complexity
    ///
    /// O(|W| · |P| / 64 + |P| + |A| · |W|) for the renaming, then the canonical ordering
    /// of a packed update's contraction on |W| ≤ 64 worlds; no allocation once `cache` has
    /// grown.
    pub fn renamed_into(
        self,
        atoms: &[AtomId],
        agents: &[AgentId],
        groups: &DistributedGroups,
        cache: &mut RenameCache,
        out: &mut Vec<u64>,
    ) -> Result<(), ModelError> {
        let (n, stride, num_agents) = (self.num_worlds(), self.stride(), self.num_agents());
        // A renaming names every atom of the vocabulary, which fills the valuation words
        // but for the tail of the last one.
        if atoms.len().div_ceil(64).max(1) != stride {
            return Err(ModelError::new(
                ModelErrorKind::UnknownAtom,
                format!(
                    "a renaming of {} atoms for {stride} valuation words",
                    atoms.len()
                ),
            ));
        }
        if agents.len() != num_agents {
            return Err(ModelError::new(
                ModelErrorKind::UnknownAgent,
                format!("a renaming of {} agents for {num_agents}", agents.len()),
            ));
        }
        check_permutation(
            atoms.iter().map(|p| p.index()),
            atoms.len(),
            &mut cache.seen,
            ModelErrorKind::UnknownAtom,
        )?;
        check_permutation(
            agents.iter().map(|a| a.index()),
            num_agents,
            &mut cache.seen,
            ModelErrorKind::UnknownAgent,
        )?;
        cache.valuations.clear();
        cache.valuations.resize(n * stride, 0);
        for w in 0..n {
            let image = &mut cache.valuations[w * stride..(w + 1) * stride];
            for (k, &word) in self.valuation(w).iter().enumerate() {
                for bit in bits(word) {
                    // An atom the renaming does not name is refused above: bits past the
                    // last atom are false in a packed state over its vocabulary.
                    let Some(q) = atoms.get(k * 64 + bit) else {
                        return Err(ModelError::new(
                            ModelErrorKind::UnknownAtom,
                            format!("atom {} has no image", k * 64 + bit),
                        ));
                    };
                    image[q.index() / 64] |= 1 << (q.index() % 64);
                }
            }
        }
        cache.successors.clear();
        cache.successors.resize(num_agents * PACKED_MAX_WORLDS, 0);
        let successors = self.successors();
        for (a, image) in agents.iter().enumerate() {
            let row = &successors[a * n..(a + 1) * n];
            cache.successors[image.index() * PACKED_MAX_WORLDS..][..n].copy_from_slice(row);
        }
        let product = Product {
            stride,
            num_agents,
            valuations: &cache.valuations,
            successors: &cache.successors,
            groups,
        };
        product.canonical_into(
            super::low_bits(n),
            self.designated_word(),
            &mut cache.contraction,
            out,
        );
        Ok(())
    }
}

/// Checks that `image` maps `0..len` onto itself, with `seen` as scratch.
fn check_permutation(
    image: impl Iterator<Item = usize>,
    len: usize,
    seen: &mut Vec<u64>,
    kind: ModelErrorKind,
) -> Result<(), ModelError> {
    seen.clear();
    seen.resize(len.div_ceil(64), 0);
    for x in image {
        if x >= len || seen[x / 64] >> (x % 64) & 1 == 1 {
            return Err(ModelError::new(
                kind,
                format!("{x} is out of range or the image of two"),
            ));
        }
        seen[x / 64] |= 1 << (x % 64);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ModelBuilder, PackedState, Vocabulary};
    use std::sync::Arc;

    /// Agents a, b; atoms p, q. At the designated world w0 p holds, at w1 q; a tells them
    /// apart, b does not.
    fn state() -> (Arc<Vocabulary>, crate::KripkeModel) {
        let v = Arc::new(Vocabulary::with_names(["a", "b"], ["p", "q"]).unwrap());
        let (p, q) = (v.atom("p", &[]).unwrap(), v.atom("q", &[]).unwrap());
        let (a, b) = (v.agent("a").unwrap(), v.agent("b").unwrap());
        let mut m = ModelBuilder::new(v.clone());
        let (w0, w1) = (m.add_world([p]), m.add_world([q]));
        m.add_class(a, &[w0]);
        m.add_class(a, &[w1]);
        m.add_class(b, &[w0, w1]);
        m.designate(w0);
        (v, m.build().unwrap())
    }

    #[test]
    fn a_renamed_packed_state_is_the_canonical_form_of_the_renamed_model() {
        let (_, m) = state();
        let packed = PackedState::of_model(&m).unwrap();
        let (atoms, agents) = (
            [AtomId::new(1), AtomId::new(0)],
            [AgentId::new(1), AgentId::new(0)],
        );
        let mut out = Vec::new();
        packed
            .as_packed_ref()
            .renamed_into(
                &atoms,
                &agents,
                &DistributedGroups::new(),
                &mut RenameCache::new(),
                &mut out,
            )
            .unwrap();
        let expected = PackedState::of_model(&m.renamed(&atoms, &agents).unwrap()).unwrap();
        assert_eq!(out, expected.as_packed_ref().words());
        // The swap of p and q reorders the worlds: the image is not the state.
        assert_ne!(out, packed.as_packed_ref().words());
    }

    #[test]
    fn a_renaming_that_is_no_permutation_is_a_typed_error() {
        let (_, m) = state();
        let packed = PackedState::of_model(&m).unwrap();
        let mut out = vec![7];
        let mut cache = RenameCache::new();
        let groups = DistributedGroups::new();
        let twice = [AtomId::new(0), AtomId::new(0)];
        let agents = [AgentId::new(0), AgentId::new(1)];
        let error = packed
            .as_packed_ref()
            .renamed_into(&twice, &agents, &groups, &mut cache, &mut out)
            .unwrap_err();
        assert_eq!(*error.kind(), ModelErrorKind::UnknownAtom);
        let atoms = [AtomId::new(0), AtomId::new(1)];
        let error = packed
            .as_packed_ref()
            .renamed_into(&atoms, &agents[..1], &groups, &mut cache, &mut out)
            .unwrap_err();
        assert_eq!(*error.kind(), ModelErrorKind::UnknownAgent);
        assert_eq!(out, [7]);
    }
}
