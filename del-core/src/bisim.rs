//! Bisimulation: the maximal bisimulation by partition refinement, contraction to the
//! quotient, and a canonical form with a hash, so that equal epistemic states are recognised
//! whatever the order or multiplicity of their worlds.

use crate::distributed::DistributedGroups;
use crate::ids::WorldId;
use crate::model::{KripkeModel, Relation, Valuations};
use crate::sets::WorldSet;
use crate::union_find::UnionFind;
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
    preserving_bisimulation(model, &DistributedGroups::new())
}

/// A bisimulation of `model` whose quotient also keeps the distributed knowledge of
/// `groups` (with no group, the maximal bisimulation).
///
/// Bisimulation alone does not keep D_G (see [`DistributedGroups`]). Refinement here also
/// puts, for each group, the classes its joint relation reaches into the signatures; and a
/// quotient is only exact for D_G if whenever every member reaches a class from a world,
/// some world of that class is reached by all of them together. Classes where that fails
/// are split into single worlds (numbered in world order, so in those rare models the
/// numbering is no longer independent of the order of the worlds) and refinement goes on,
/// until every class is exact.
///
/// # Complexity
///
/// That of [`maximal_bisimulation`] with one more relation per group, times the number of
/// splits (at most the number of worlds, in practice none or one).
#[must_use]
pub fn preserving_bisimulation(model: &KripkeModel, groups: &DistributedGroups) -> Partition {
    let n = model.num_worlds();
    let valuations = model.valuations();
    let mut order: Vec<u32> = (0..n as u32).collect();
    // Class numbers depend only on the sorted sequence of valuations, never on how equal
    // ones are ordered among themselves: an unstable sort gives the same partition.
    if valuations.stride() == 1 {
        let words = valuations.as_words();
        order.sort_unstable_by_key(|&w| words[w as usize]);
    } else {
        order.sort_unstable_by(|&a, &b| {
            valuations
                .world(WorldId::new(a as usize))
                .cmp(valuations.world(WorldId::new(b as usize)))
        });
    }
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
    let mut refiner = Refiner::new(model, groups);
    loop {
        num_classes = refiner.refine(&mut class_of, &mut order, num_classes);
        let Some(inexact) = inexact_classes(model, groups, &class_of, num_classes) else {
            break;
        };
        order.sort_by_key(|&w| (class_of[w as usize], w));
        let old = class_of.clone();
        num_classes = number_runs(&order, &mut class_of, |a, b| {
            let class = old[a as usize];
            class == old[b as usize] && !inexact[class as usize]
        });
    }
    Partition {
        class_of,
        num_classes,
    }
}

/// Where one relation's part of a world's signature is kept: per class for a relation stored
/// by classes (every member of a class reaches the same classes), per world otherwise.
#[derive(Copy, Clone)]
enum Slot {
    /// Index into [`Refiner::by_class`].
    ByClass(usize),
    /// Index among the parts kept per world.
    ByWorld(usize),
}

/// One class-stored relation's signature parts: for each of its classes, the number of
/// partition classes its members fall in, then those classes, sorted.
struct ClassParts<'m> {
    class_of: &'m [u32],
    relation: &'m Relation,
    parts: Vec<u32>,
    starts: Vec<usize>,
}

/// The buffers of signature refinement.
///
/// A world's signature is its class, then for each agent (in order) and then each group
/// the number of classes its relation reaches and those classes, sorted; classes are
/// numbered by the sorted order of the signatures. A relation stored by classes has its
/// part computed once per class instead of once per world: linear in the worlds where the
/// per-world lists would be quadratic in the class sizes.
struct Refiner<'m> {
    model: &'m KripkeModel,
    groups: &'m DistributedGroups,
    slots: Vec<Slot>,
    by_class: Vec<ClassParts<'m>>,
    /// The number of parts kept per world.
    per_world: usize,
    next_class: Vec<u32>,
    /// The parts kept per world, world after world.
    signatures: Vec<u32>,
    starts: Vec<usize>,
    scratch: Vec<u32>,
}

impl<'m> Refiner<'m> {
    fn new(model: &'m KripkeModel, groups: &'m DistributedGroups) -> Self {
        let n = model.num_worlds();
        let mut slots = Vec::new();
        let mut by_class = Vec::new();
        let mut per_world = 0;
        for a in model.vocab().agents() {
            let relation = model.relation(a);
            match relation.classes() {
                Some(class_of) => {
                    slots.push(Slot::ByClass(by_class.len()));
                    by_class.push(ClassParts {
                        class_of,
                        relation,
                        parts: Vec::new(),
                        starts: Vec::new(),
                    });
                }
                None => {
                    slots.push(Slot::ByWorld(per_world));
                    per_world += 1;
                }
            }
        }
        for _ in groups.iter() {
            slots.push(Slot::ByWorld(per_world));
            per_world += 1;
        }
        Self {
            model,
            groups,
            slots,
            by_class,
            per_world,
            next_class: vec![0u32; n],
            // At least a length and one class per part in the usual serial case: sized so
            // that the first round rarely reallocates.
            signatures: Vec::with_capacity(n * 2 * per_world),
            starts: Vec::with_capacity(n * per_world + 1),
            scratch: Vec::new(),
        }
    }

    /// Refines `class_of` (with `num_classes` classes) until a round splits nothing, and
    /// returns the number of classes.
    fn refine(
        &mut self,
        class_of: &mut Vec<u32>,
        order: &mut [u32],
        mut num_classes: usize,
    ) -> usize {
        loop {
            self.compute_parts(class_of);
            let mut next_class = std::mem::take(&mut self.next_class);
            let count = {
                let this = &*self;
                let part = |w: u32, slot: Slot| -> &[u32] {
                    match slot {
                        Slot::ByClass(i) => {
                            let parts = &this.by_class[i];
                            let c = parts.class_of[w as usize] as usize;
                            &parts.parts[parts.starts[c]..parts.starts[c + 1]]
                        }
                        Slot::ByWorld(k) => {
                            let at = w as usize * this.per_world + k;
                            &this.signatures[this.starts[at]..this.starts[at + 1]]
                        }
                    }
                };
                let classes = &*class_of;
                let compare = |a: u32, b: u32| {
                    classes[a as usize].cmp(&classes[b as usize]).then_with(|| {
                        for &slot in &this.slots {
                            let order = part(a, slot).cmp(part(b, slot));
                            if order.is_ne() {
                                return order;
                            }
                        }
                        std::cmp::Ordering::Equal
                    })
                };
                order.sort_unstable_by(|&a, &b| compare(a, b));
                number_runs(order, &mut next_class, |a, b| compare(a, b).is_eq())
            };
            self.next_class = next_class;
            // The signature starts with the old class, so the new partition refines the old
            // one: an equal count means an equal partition, but the numbering may still have
            // changed.
            std::mem::swap(class_of, &mut self.next_class);
            if count == num_classes {
                return count;
            }
            num_classes = count;
        }
    }

    /// Computes every relation's part of the signatures under `class_of`.
    fn compute_parts(&mut self, class_of: &[u32]) {
        let model = self.model;
        for parts in &mut self.by_class {
            parts.parts.clear();
            parts.starts.clear();
            let classes = parts.relation.num_classes().unwrap_or(0);
            for c in 0..classes {
                parts.starts.push(parts.parts.len());
                push_classes(
                    &mut parts.parts,
                    &mut self.scratch,
                    class_of,
                    parts.relation.class_members(c),
                );
            }
            parts.starts.push(parts.parts.len());
        }
        self.signatures.clear();
        self.starts.clear();
        if self.per_world == 0 {
            return;
        }
        for w in model.worlds() {
            for (a, slot) in model.vocab().agents().zip(&self.slots) {
                if let Slot::ByWorld(_) = slot {
                    self.starts.push(self.signatures.len());
                    push_classes(
                        &mut self.signatures,
                        &mut self.scratch,
                        class_of,
                        model.successors(a, w),
                    );
                }
            }
            for group in self.groups.iter() {
                self.starts.push(self.signatures.len());
                push_classes(
                    &mut self.signatures,
                    &mut self.scratch,
                    class_of,
                    &model.joint_successors(group, w),
                );
            }
        }
        self.starts.push(self.signatures.len());
    }
}

/// Appends to `out` the number of distinct classes of `targets`, then those classes, sorted.
fn push_classes(out: &mut Vec<u32>, scratch: &mut Vec<u32>, class_of: &[u32], targets: &[WorldId]) {
    scratch.clear();
    scratch.extend(targets.iter().map(|v| class_of[v.index()]));
    scratch.sort_unstable();
    scratch.dedup();
    out.push(scratch.len() as u32);
    out.extend_from_slice(scratch);
}

/// The classes (flags by class) that some world reaches through every member of a group but
/// not through the group's joint relation, or `None` if there is none: the quotient by an
/// exact partition has, for each group, the quotient of the joint relation as the
/// intersection of the members' quotient relations.
fn inexact_classes(
    model: &KripkeModel,
    groups: &DistributedGroups,
    class_of: &[u32],
    num_classes: usize,
) -> Option<Vec<bool>> {
    let mut inexact: Option<Vec<bool>> = None;
    let classes = |targets: &[WorldId]| {
        let mut out: Vec<u32> = targets.iter().map(|v| class_of[v.index()]).collect();
        out.sort_unstable();
        out.dedup();
        out
    };
    for w in model.worlds() {
        for group in groups.iter() {
            let mut reached = classes(model.successors(group[0], w));
            for &a in &group[1..] {
                let other = classes(model.successors(a, w));
                reached.retain(|c| other.binary_search(c).is_ok());
            }
            if reached.is_empty() {
                continue;
            }
            let joint = classes(&model.joint_successors(group, w));
            for c in reached {
                if joint.binary_search(&c).is_err() {
                    inexact.get_or_insert_with(|| vec![false; num_classes])[c as usize] = true;
                }
            }
        }
    }
    inexact
}

/// Canonical forms store the relations of models of at most this many worlds in compressed
/// rows (such states are kept packed, from words that are rows), and the equivalences of
/// larger ones by their classes.
const ROWS_UP_TO_WORLDS: usize = crate::packed::PACKED_MAX_WORLDS;

/// For a relation stored by `classes` (`num_classes` of them, numbered densely) and a
/// partition of its worlds, the class of each partition block in the quotient: blocks that
/// contain members of one original class are joined (union-find), and the components
/// numbered.
fn joined_classes(classes: &[u32], num_classes: usize, partition: &Partition) -> Vec<u32> {
    // A partition into single worlds only renumbers them: each block keeps its world's class.
    if partition.num_classes() == classes.len() {
        let mut joined = vec![0u32; classes.len()];
        for (w, &c) in classes.iter().enumerate() {
            joined[partition.class_of[w] as usize] = c;
        }
        return joined;
    }
    let mut blocks = UnionFind::new(partition.num_classes());
    // The first block met in each original class stands for the class.
    let mut first_block = vec![u32::MAX; num_classes];
    for (w, &c) in classes.iter().enumerate() {
        let block = partition.class_of[w];
        let anchor = &mut first_block[c as usize];
        if *anchor == u32::MAX {
            *anchor = block;
        } else {
            blocks.union(*anchor, block);
        }
    }
    blocks.representatives()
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
/// of each related to designated worlds of the other). Forms made by
/// [`KripkeModel::canonical_preserving`] are finer: see there.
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
    /// world per class of the maximal bisimulation, in canonical order. Truth at every
    /// designated world is preserved for every formula whose distributed knowledge is of
    /// single agents only: D_G of a larger group is not invariant under bisimulation, and
    /// [`contract_preserving`](Self::contract_preserving) keeps it.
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
        self.contract_preserving(&DistributedGroups::new())
    }

    /// The contraction of the submodel generated by the designated worlds by
    /// [`preserving_bisimulation`]: truth at every designated world is preserved for every
    /// formula whose distributed knowledge is of the groups in `groups` (or of single agents).
    ///
    /// # Complexity
    ///
    /// That of [`preserving_bisimulation`] on the generated submodel, plus linear time for
    /// the quotient.
    ///
    /// # Example
    ///
    /// ```
    /// use del_core::{DistributedGroups, Formula, Group, ModelBuilder, Vocabulary};
    /// use std::sync::Arc;
    ///
    /// let v = Arc::new(Vocabulary::with_names(["a", "b"], ["p"]).unwrap());
    /// let (a, b) = (v.agent("a").unwrap(), v.agent("b").unwrap());
    /// let mut m = ModelBuilder::new(v);
    /// let (w0, w1) = (m.add_world([]), m.add_world([]));
    /// // At w1, a considers only w0 possible and b only w1: together, nothing.
    /// for (agent, from, to) in [(a, w0, w0), (b, w0, w0), (a, w1, w0), (b, w1, w1)] {
    ///     m.add_edge(agent, from, to);
    /// }
    /// m.designate(w1);
    /// let m = m.build().unwrap();
    /// let nothing = Formula::distributed(Group::All, Formula::False);
    /// assert!(m.satisfies(&nothing).unwrap());
    /// // w0 and w1 are bisimilar: plain contraction merges them and loses D_{a,b} ⊥.
    /// assert!(!m.contract().satisfies(&nothing).unwrap());
    /// let groups = DistributedGroups::of_formula(&nothing, 2);
    /// assert!(m.contract_preserving(&groups).satisfies(&nothing).unwrap());
    /// ```
    #[must_use]
    pub fn contract_preserving(&self, groups: &DistributedGroups) -> KripkeModel {
        let generated = self.generated();
        let partition = preserving_bisimulation(&generated, groups);
        let mut quotient = generated.quotient(&partition);
        // The image of a generated model under a bisimulation is generated.
        quotient.generated = true;
        quotient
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
                let relation = self.relation(a);
                if let (Some(classes), Some(count)) = (relation.classes(), relation.num_classes()) {
                    return Relation::from_classes(&joined_classes(classes, count, partition));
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
        self.canonical_preserving(&DistributedGroups::new())
    }

    /// The canonical form of this state contracted by
    /// [`contract_preserving`](Self::contract_preserving), which keeps the distributed
    /// knowledge of `groups`.
    ///
    /// Equal forms still mean states that agree on every formula of those groups; but where
    /// the contraction had to keep bisimilar worlds apart, the form may depend on the order
    /// of the worlds, and two such states that agree on everything may get different forms.
    #[must_use]
    pub fn canonical_preserving(&self, groups: &DistributedGroups) -> CanonicalState {
        let mut model = self.contract_preserving(groups);
        // Equal relations must compare and hash equal whatever representation the operations
        // that built them chose.
        model.relations = std::mem::take(&mut model.relations)
            .into_iter()
            .map(|r| r.normalized(ROWS_UP_TO_WORLDS))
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
