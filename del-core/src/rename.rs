//! Renaming a model by a permutation of its atoms and agents: the image of a state under a
//! symmetry of a task (a planner's symmetry reduction maps states to representatives so).

use crate::error::{ModelError, ModelErrorKind};
use crate::ids::{AgentId, AtomId};
use crate::model::{KripkeModel, Relation, Valuations};

impl KripkeModel {
    /// The model with atom `p` renamed `atoms[p]` and agent `a` renamed `agents[a]`: the same
    /// worlds, each world's valuation with its atoms renamed, and agent `agents[a]`'s
    /// relation the relation `a` has here. World names are dropped (they name atoms).
    ///
    /// # Errors
    ///
    /// [`ModelErrorKind::UnknownAtom`] or [`ModelErrorKind::UnknownAgent`] if `atoms` or
    /// `agents` is not a permutation of the vocabulary's atoms or agents.
    ///
    /// # Complexity
    ///
    /// O(|W| · |P| / 64 + |P| + |R|): the valuations are rebuilt bit by bit (only the true
    /// atoms of each world are visited), the relations are moved whole.
    ///
    /// # Example
    ///
    /// ```
    /// use del_core::{AgentId, AtomId, Formula, ModelBuilder, Vocabulary};
    /// use std::sync::Arc;
    ///
    /// let mut vocab = Vocabulary::new();
    /// let a = vocab.add_agent("a").unwrap();
    /// let p = vocab.add_atom("p", &[]).unwrap();
    /// let q = vocab.add_atom("q", &[]).unwrap();
    /// let mut b = ModelBuilder::new(Arc::new(vocab));
    /// let w = b.add_world([p]);
    /// b.add_edge(a, w, w);
    /// b.designate(w);
    /// let model = b.build().unwrap();
    /// let swapped = model.renamed(&[q, p], &[a]).unwrap();
    /// assert!(swapped.satisfies(&Formula::atom(q)).unwrap());
    /// assert!(!swapped.satisfies(&Formula::atom(p)).unwrap());
    /// ```
    pub fn renamed(&self, atoms: &[AtomId], agents: &[AgentId]) -> Result<KripkeModel, ModelError> {
        let vocab = self.vocab();
        check_permutation(
            atoms.iter().map(|p| p.index()),
            atoms.len(),
            vocab.num_atoms(),
            ModelErrorKind::UnknownAtom,
        )?;
        check_permutation(
            agents.iter().map(|a| a.index()),
            agents.len(),
            vocab.num_agents(),
            ModelErrorKind::UnknownAgent,
        )?;
        let mut valuations = Valuations::new(self.num_worlds(), vocab.num_atoms());
        for w in self.worlds() {
            for p in self.true_atoms(w) {
                valuations.set(w, atoms[p.index()], true);
            }
        }
        let mut relations: Vec<Option<Relation>> = vec![None; agents.len()];
        for (a, &image) in agents.iter().enumerate() {
            relations[image.index()] = Some(self.relations[a].clone());
        }
        let relations = relations
            .into_iter()
            .map(|r| r.expect("a permutation reaches every agent"))
            .collect();
        let mut renamed = KripkeModel::from_parts(
            vocab.clone(),
            valuations,
            relations,
            self.designated().clone(),
            None,
        );
        // Renaming keeps every world and edge: a generated model stays generated.
        renamed.generated = self.generated;
        Ok(renamed)
    }
}

/// Checks that `image` maps `0..len` onto itself.
fn check_permutation(
    image: impl Iterator<Item = usize>,
    given: usize,
    len: usize,
    kind: ModelErrorKind,
) -> Result<(), ModelError> {
    if given != len {
        return Err(ModelError::new(
            kind,
            format!("a renaming of {given} ids for {len}"),
        ));
    }
    let mut seen = vec![false; len];
    for i in image {
        if i >= len || std::mem::replace(&mut seen[i], true) {
            return Err(ModelError::new(
                kind,
                format!("id {i} is not a permutation's image"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::{AgentId, AtomId, Formula, ModelBuilder, Vocabulary};
    use std::sync::Arc;

    #[test]
    fn renaming_swaps_agents_and_atoms_and_refuses_a_non_permutation() {
        let vocab = Arc::new(Vocabulary::with_names(["a", "b"], ["p", "q"]).unwrap());
        let (a, b) = (AgentId::new(0), AgentId::new(1));
        let (p, q) = (AtomId::new(0), AtomId::new(1));
        let mut builder = ModelBuilder::new(vocab);
        let w = builder.add_world([p]);
        let v = builder.add_world([q]);
        builder.add_edges(a, [(w, w), (v, v)]);
        builder.add_edges(b, [(w, w), (w, v), (v, w), (v, v)]);
        builder.designate(w);
        let model = builder.build().unwrap();
        // a knows p, b does not; renamed, b knows q and a does not.
        let swapped = model.renamed(&[q, p], &[b, a]).unwrap();
        assert!(swapped
            .satisfies(&Formula::knows(b, Formula::atom(q)))
            .unwrap());
        assert!(!swapped
            .satisfies(&Formula::knows(a, Formula::atom(q)))
            .unwrap());
        assert!(model.renamed(&[p, p], &[a, b]).is_err());
        assert!(model.renamed(&[q, p], &[a]).is_err());
    }
}
