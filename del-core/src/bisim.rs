//! Bisimulation: the maximal bisimulation by partition refinement, contraction to the
//! quotient, and a canonical form with a hash, so that equal epistemic states are recognised
//! whatever the order or multiplicity of their worlds.

use crate::ids::WorldId;
use crate::model::{KripkeModel, Relation, Valuations};
use crate::sets::WorldSet;
use rustc_hash::FxHasher;
use std::hash::{Hash, Hasher};

/// A partition of a model's worlds into bisimulation classes, numbered canonically.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Partition {
    class_of: Vec<u32>,
    num_classes: usize,
}

impl Partition {
    /// The class of world `w`.
    #[must_use]
    pub fn class_of(&self, w: WorldId) -> usize {
        self.class_of[w.index()] as usize
    }

    /// The number of classes.
    #[must_use]
    pub fn num_classes(&self) -> usize {
        self.num_classes
    }
}

/// The maximal bisimulation of `model` (designation plays no part), by signature refinement.
///
/// Worlds start in classes of equal valuation; each round gives every world the signature
/// (its class, and for each agent the set of classes it can reach in one step) and splits
/// classes by signature, until a round splits nothing. Classes are numbered by the sorted
/// order of their signatures, which depends only on the model up to isomorphism: this is what
/// makes [`KripkeModel::contract`] canonical.
///
/// # Complexity
///
/// O(r · (|W| log |W| · s + Σ_a |R_a| log)) for r rounds and signatures of length s; r is
/// at most the number of classes and in practice the modal depth that tells worlds apart.
#[must_use]
pub fn maximal_bisimulation(model: &KripkeModel) -> Partition {
    let n = model.num_worlds();
    let valuations = model.valuations();
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.sort_by(|&a, &b| {
        valuations
            .world(WorldId::new(a as usize))
            .cmp(valuations.world(WorldId::new(b as usize)))
    });
    let mut class_of = vec![0u32; n];
    let mut num_classes = number_runs(&order, &mut class_of, |a, b| {
        valuations.world(WorldId::new(a as usize)) == valuations.world(WorldId::new(b as usize))
    });

    // Worlds told apart by their valuations alone are never merged, and refinement keeps the
    // numbering of a partition it does not split: nothing is left to do.
    if num_classes == n {
        return Partition {
            class_of,
            num_classes,
        };
    }
    let mut next_class = vec![0u32; n];
    // A signature is the class, then per agent a length and at least one class in the usual
    // serial case: sized so that the first round rarely reallocates.
    let num_agents = model.vocab().num_agents();
    let mut signatures: Vec<u32> = Vec::with_capacity(n * (1 + 2 * num_agents));
    let mut starts: Vec<usize> = Vec::with_capacity(n + 1);
    let mut scratch: Vec<u32> = Vec::with_capacity(n);
    loop {
        signatures.clear();
        starts.clear();
        for w in 0..n {
            starts.push(signatures.len());
            signatures.push(class_of[w]);
            for a in model.vocab().agents() {
                scratch.clear();
                scratch.extend(
                    model
                        .successors(a, WorldId::new(w))
                        .iter()
                        .map(|v| class_of[v.index()]),
                );
                scratch.sort_unstable();
                scratch.dedup();
                signatures.push(scratch.len() as u32);
                signatures.extend_from_slice(&scratch);
            }
        }
        starts.push(signatures.len());
        let signature = |w: u32| &signatures[starts[w as usize]..starts[w as usize + 1]];
        order.sort_by(|&a, &b| signature(a).cmp(signature(b)));
        let count = number_runs(&order, &mut next_class, |a, b| signature(a) == signature(b));
        // The signature starts with the old class, so the new partition refines the old one:
        // an equal count means an equal partition, but the numbering may still have changed.
        std::mem::swap(&mut class_of, &mut next_class);
        if count == num_classes {
            break;
        }
        num_classes = count;
    }
    Partition {
        class_of,
        num_classes,
    }
}

/// Canonical forms store relations of at most this many edges in compressed rows, larger
/// equivalences by their classes.
const CANONICAL_ROWS_UP_TO: usize = 1 << 16;

/// For a relation stored by `classes` and a partition of its worlds, the class of each
/// partition block in the quotient: blocks that contain members of one original class are
/// joined (union-find), and the components numbered.
fn joined_classes(classes: &[u32], partition: &Partition) -> Vec<u32> {
    let k = partition.num_classes();
    let mut parent: Vec<u32> = (0..k as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    // The first block met in each original class stands for the class.
    let mut first_block = rustc_hash::FxHashMap::default();
    for (w, &c) in classes.iter().enumerate() {
        let block = partition.class_of(WorldId::new(w)) as u32;
        let anchor = *first_block.entry(c).or_insert(block);
        let (x, y) = (find(&mut parent, anchor), find(&mut parent, block));
        if x != y {
            parent[x.max(y) as usize] = x.min(y);
        }
    }
    (0..k as u32).map(|b| find(&mut parent, b)).collect()
}

/// Numbers the runs of equal neighbours in `order` 0, 1, … into `class_of`; returns the
/// number of runs.
fn number_runs(order: &[u32], class_of: &mut [u32], same: impl Fn(u32, u32) -> bool) -> usize {
    let mut class = 0u32;
    for (i, &w) in order.iter().enumerate() {
        if i > 0 && !same(order[i - 1], w) {
            class += 1;
        }
        class_of[w as usize] = class;
    }
    if order.is_empty() {
        0
    } else {
        class as usize + 1
    }
}

/// An epistemic state in canonical form: the bisimulation contraction of its generated
/// submodel, with worlds in canonical order, and a hash of that form.
///
/// Two states are equal exactly when their models are bisimilar (with the designated worlds
/// of each related to designated worlds of the other).
#[derive(Clone, Debug)]
pub struct CanonicalState {
    model: KripkeModel,
    hash: u64,
}

impl CanonicalState {
    /// The canonical model.
    #[must_use]
    pub fn model(&self) -> &KripkeModel {
        &self.model
    }

    /// The model, by value.
    #[must_use]
    pub fn into_model(self) -> KripkeModel {
        self.model
    }

    /// A 64-bit hash of the canonical form, stable across runs and platforms of the same
    /// endianness.
    #[must_use]
    pub fn hash_value(&self) -> u64 {
        self.hash
    }
}

impl PartialEq for CanonicalState {
    fn eq(&self, other: &Self) -> bool {
        self.hash == other.hash
            && self.model.valuations == other.model.valuations
            && self.model.relations == other.model.relations
            && self.model.designated == other.model.designated
    }
}

impl Eq for CanonicalState {}

impl Hash for CanonicalState {
    fn hash<H: Hasher>(&self, state: &mut H) {
        state.write_u64(self.hash);
    }
}

impl KripkeModel {
    /// The bisimulation contraction of the submodel generated by the designated worlds: one
    /// world per class of the maximal bisimulation, in canonical order. Truth of every formula
    /// at every designated world is preserved.
    ///
    /// # Complexity
    ///
    /// That of [`maximal_bisimulation`] on the generated submodel, plus linear time for the
    /// quotient.
    ///
    /// # Example
    ///
    /// ```
    /// use del_core::{ModelBuilder, Vocabulary};
    /// use std::sync::Arc;
    ///
    /// let mut v = Vocabulary::new();
    /// let a = v.add_agent("a").unwrap();
    /// let p = v.add_atom("p", &[]).unwrap();
    /// let mut b = ModelBuilder::new(Arc::new(v));
    /// // Two copies of a p-world and one ¬p-world, all indistinguishable to a.
    /// let ws = [b.add_world([p]), b.add_world([p]), b.add_world([])];
    /// b.add_class(a, &ws);
    /// b.designate(ws[0]);
    /// let m = b.build().unwrap();
    /// assert_eq!(m.contract().num_worlds(), 2);
    /// ```
    #[must_use]
    pub fn contract(&self) -> KripkeModel {
        let generated = self.generated();
        let partition = maximal_bisimulation(&generated);
        generated.quotient(&partition)
    }

    /// The quotient by a partition that is a bisimulation (classes become worlds, in class
    /// order; a class's valuation and edges are its members').
    fn quotient(&self, partition: &Partition) -> KripkeModel {
        let k = partition.num_classes();
        let mut representative = vec![u32::MAX; k];
        for w in self.worlds() {
            let c = partition.class_of(w);
            if representative[c] == u32::MAX {
                representative[c] = w.as_u32();
            }
        }
        let reps: Vec<WorldId> = representative
            .iter()
            .map(|&w| WorldId::new(w as usize))
            .collect();
        let relations = self
            .vocab
            .agents()
            .map(|a| {
                // The quotient of an equivalence by a bisimulation is an equivalence, and stays
                // stored by classes: two quotient worlds are related when some of their
                // members share a class, so quotient classes are the components that the
                // original classes join.
                if let Some(classes) = self.relation(a).classes() {
                    return Relation::from_classes(&joined_classes(classes, partition));
                }
                Relation::from_row_writer(k, |class, row| {
                    row.extend(
                        self.successors(a, reps[class.index()])
                            .iter()
                            .map(|&v| WorldId::new(partition.class_of(v))),
                    );
                })
            })
            .collect();
        let mut valuations = Valuations::with_capacity(self.vocab.num_atoms(), k);
        for &w in &reps {
            valuations.push(self.valuations.world(w));
        }
        let designated = WorldSet::from_ids(
            k,
            self.designated
                .iter()
                .map(|w| WorldId::new(partition.class_of(w))),
        );
        KripkeModel::from_parts(self.vocab.clone(), valuations, relations, designated, None)
    }

    /// The canonical form of this state (see [`CanonicalState`]).
    #[must_use]
    pub fn canonical(&self) -> CanonicalState {
        let mut model = self.contract();
        // Equal relations must compare and hash equal whatever representation the operations
        // that built them chose.
        model.relations = std::mem::take(&mut model.relations)
            .into_iter()
            .map(|r| r.normalized(CANONICAL_ROWS_UP_TO))
            .collect();
        let mut hasher = FxHasher::default();
        model.num_worlds().hash(&mut hasher);
        model.valuations.hash(&mut hasher);
        model.relations.hash(&mut hasher);
        model.designated.as_words().hash(&mut hasher);
        CanonicalState {
            hash: hasher.finish(),
            model,
        }
    }

    /// Whether the two states are bisimilar: every designated world of each is bisimilar to
    /// a designated world of the other, and the same vocabulary is used.
    #[must_use]
    pub fn is_bisimilar(&self, other: &KripkeModel) -> bool {
        self.same_vocab(other.vocab()) && self.canonical() == other.canonical()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ModelBuilder, Vocabulary};
    use std::sync::Arc;

    #[test]
    fn canonical_form_ignores_world_order_and_copies() {
        let mut v = Vocabulary::new();
        let a = v.add_agent("a").unwrap();
        let p = v.add_atom("p", &[]).unwrap();
        let v = Arc::new(v);

        let mut b = ModelBuilder::new(v.clone());
        let (x, y) = (b.add_world([p]), b.add_world([]));
        b.add_class(a, &[x, y]);
        b.designate(x);
        let small = b.build().unwrap();

        let mut b = ModelBuilder::new(v);
        let ws = [
            b.add_world([]),
            b.add_world([p]),
            b.add_world([]),
            b.add_world([p]),
        ];
        b.add_class(a, &ws);
        b.designate(ws[3]);
        b.designate(ws[1]);
        let big = b.build().unwrap();

        assert!(small.is_bisimilar(&big));
        assert_eq!(small.canonical().hash_value(), big.canonical().hash_value());
        let other = big.with_designated(WorldSet::from_ids(4, [ws[0]])).unwrap();
        assert!(!other.is_bisimilar(&big));
    }
}
