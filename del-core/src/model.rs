//! Kripke models (W, R, V, W_d): worlds with bitset valuations, one compact relation per agent,
//! and a non-empty set of designated worlds.
//!
//! Relations are general: nothing requires them to be reflexive, serial or an equivalence
//! (see [`crate::frames`] for those checks). That generality is the point of the report's
//! Section 5, where product update leaves an agent with no accessible world.

use crate::error::{ModelError, ModelErrorKind};
use crate::ids::{AgentId, AtomId, WorldId};
use crate::sets::WorldSet;
use crate::vocab::Vocabulary;
use rustc_hash::FxHashMap;
use std::borrow::Cow;
use std::sync::Arc;

/// One agent's accessibility relation. The successors of world `w` are always available as a
/// sorted slice without repetition; how they are stored depends on the relation:
///
/// - in general, in compressed sparse rows: `targets[offsets[w]..offsets[w + 1]]`;
/// - for an equivalence relation built from its classes (what knowledge relations of S5
///   models are), as the members of each class in one array, so that a class of k worlds costs
///   k entries instead of k²: a total relation over 20 000 worlds takes 80 kB, not 1.6 GB.
#[derive(Clone, Debug)]
pub struct Relation {
    repr: Repr,
}

#[derive(Clone, Debug)]
enum Repr {
    Rows {
        offsets: Vec<u32>,
        targets: Vec<WorldId>,
    },
    Classes {
        /// The class of each world.
        class_of: Vec<u32>,
        /// `members[offsets[c]..offsets[c + 1]]` is class `c`, sorted.
        offsets: Vec<u32>,
        members: Vec<WorldId>,
    },
}

impl Relation {
    /// Builds the relation over `num_worlds` worlds from its edges (in any order, repetitions
    /// allowed).
    ///
    /// # Panics
    ///
    /// Panics if an edge mentions a world `>= num_worlds`; [`ModelBuilder`] checks edges first.
    #[must_use]
    pub fn from_edges(
        num_worlds: usize,
        edges: impl IntoIterator<Item = (WorldId, WorldId)>,
    ) -> Self {
        let mut edges: Vec<(WorldId, WorldId)> = edges.into_iter().collect();
        edges.sort_unstable();
        edges.dedup();
        let mut offsets = vec![0u32; num_worlds + 1];
        for &(from, to) in &edges {
            assert!(from.index() < num_worlds && to.index() < num_worlds);
            offsets[from.index() + 1] += 1;
        }
        for w in 0..num_worlds {
            offsets[w + 1] += offsets[w];
        }
        let targets = edges.into_iter().map(|(_, to)| to).collect();
        Self::from_csr(offsets, targets)
    }

    /// The equivalence relation whose classes are given by `class_of` (world `w` is related
    /// to every world with the same class number, itself included). Class numbers need not be
    /// dense.
    #[must_use]
    pub fn from_classes(class_of: &[u32]) -> Self {
        let (class_of, k) = dense_first_appearance(class_of);
        Self::from_dense_classes(class_of, k)
    }

    /// The equivalence relation of `class_of`, whose `k` classes are numbered densely in
    /// order of first appearance (what [`from_classes`](Self::from_classes) makes of any
    /// numbering): the members are filled in straight from it, with no renumbering.
    pub(crate) fn from_dense_classes(class_of: Vec<u32>, k: usize) -> Self {
        debug_assert!(is_dense_first_appearance(&class_of, k));
        let mut offsets = vec![0u32; k + 1];
        for &c in &class_of {
            offsets[c as usize + 1] += 1;
        }
        for c in 0..k {
            offsets[c + 1] += offsets[c];
        }
        let mut fill = offsets.clone();
        let mut members = vec![WorldId::new(0); class_of.len()];
        // Worlds are visited in increasing order, so each class comes out sorted.
        for (w, &c) in class_of.iter().enumerate() {
            members[fill[c as usize] as usize] = WorldId::new(w);
            fill[c as usize] += 1;
        }
        Self {
            repr: Repr::Classes {
                class_of,
                offsets,
                members,
            },
        }
    }

    /// Assembles a relation from compressed rows whose rows are already sorted and unique.
    pub(crate) fn from_csr(offsets: Vec<u32>, targets: Vec<WorldId>) -> Self {
        debug_assert_eq!(offsets.last().map(|&o| o as usize), Some(targets.len()));
        Self {
            repr: Repr::Rows { offsets, targets },
        }
    }

    /// Builds a relation over `num_worlds` worlds whose row `w` is what `write(w, row)` appends
    /// to `row` (in any order, repetitions allowed): the rows are written straight into the
    /// compressed arrays, with no list per world.
    pub(crate) fn from_row_writer(
        num_worlds: usize,
        mut write: impl FnMut(WorldId, &mut Vec<WorldId>),
    ) -> Self {
        let mut offsets = Vec::with_capacity(num_worlds + 1);
        offsets.push(0u32);
        let mut targets = Vec::with_capacity(num_worlds);
        for w in 0..num_worlds {
            let start = targets.len();
            write(WorldId::new(w), &mut targets);
            let row = &mut targets[start..];
            row.sort_unstable();
            let unique = dedup_sorted(row);
            targets.truncate(start + unique);
            offsets.push(u32::try_from(targets.len()).expect("relation exceeds u32 edges"));
        }
        // Quotients are what a planner keeps: no spare capacity.
        targets.shrink_to_fit();
        Self::from_csr(offsets, targets)
    }

    /// The number of worlds the relation is over.
    #[must_use]
    pub fn num_worlds(&self) -> usize {
        match &self.repr {
            Repr::Rows { offsets, .. } => offsets.len() - 1,
            Repr::Classes { class_of, .. } => class_of.len(),
        }
    }

    /// The worlds accessible from `w`, sorted.
    #[inline]
    #[must_use]
    pub fn successors(&self, w: WorldId) -> &[WorldId] {
        match &self.repr {
            Repr::Rows { offsets, targets } => {
                &targets[offsets[w.index()] as usize..offsets[w.index() + 1] as usize]
            }
            Repr::Classes {
                class_of,
                offsets,
                members,
            } => {
                let c = class_of[w.index()] as usize;
                &members[offsets[c] as usize..offsets[c + 1] as usize]
            }
        }
    }

    /// The relation in the one representation canonical forms use, which depends only on
    /// the relation itself: over at most `rows_up_to` worlds in compressed rows; over more,
    /// an equivalence by its classes and any other relation in rows. Two equal relations
    /// normalise to equal values.
    ///
    /// Classes are what every later step wants of a large equivalence: product update, the
    /// generated submodel, refinement and the quotient all go class by class, and a class
    /// of k worlds costs k entries instead of k².
    #[must_use]
    pub(crate) fn normalized(self, rows_up_to: usize) -> Self {
        match &self.repr {
            Repr::Classes { .. } if self.num_worlds() <= rows_up_to => {
                Self::from_row_writer(self.num_worlds(), |w, row| {
                    row.extend_from_slice(self.successors(w))
                })
            }
            Repr::Rows { .. } if self.num_worlds() > rows_up_to => {
                match self.equivalence_classes() {
                    Some(classes) => Self::from_classes(&classes),
                    None => self,
                }
            }
            _ => self,
        }
    }

    /// The classes of this relation if it is an equivalence (every world's successors are
    /// exactly its class, itself included).
    fn equivalence_classes(&self) -> Option<Vec<u32>> {
        let n = self.num_worlds();
        // Each world's candidate class: the least world it considers possible.
        let mut class_of = Vec::with_capacity(n);
        for w in 0..n {
            class_of.push(self.successors(WorldId::new(w)).first()?.as_u32());
        }
        for w in 0..n {
            let succ = self.successors(WorldId::new(w));
            let least = class_of[w];
            // Reflexive, the same successors as the class's least world, and every successor
            // in the same class: then v ∈ R(w) gives R(v) = R(least) = R(w), which is
            // symmetric and transitive.
            if succ.binary_search(&WorldId::new(w)).is_err()
                || self.successors(WorldId::new(least as usize)) != succ
                || succ.iter().any(|v| class_of[v.index()] != least)
            {
                return None;
            }
        }
        Some(class_of)
    }

    /// The equivalence classes, when the relation is stored as one: the class of each world,
    /// numbered densely.
    #[must_use]
    pub fn classes(&self) -> Option<&[u32]> {
        match &self.repr {
            Repr::Rows { .. } => None,
            Repr::Classes { class_of, .. } => Some(class_of),
        }
    }

    /// The number of classes, when the relation is stored by its classes (the classes of
    /// [`classes`](Self::classes) are `0..num_classes`).
    #[must_use]
    pub fn num_classes(&self) -> Option<usize> {
        match &self.repr {
            Repr::Rows { .. } => None,
            Repr::Classes { offsets, .. } => Some(offsets.len() - 1),
        }
    }

    /// The members of class `c`, sorted, when the relation is stored by its classes.
    pub(crate) fn class_members(&self, c: usize) -> &[WorldId] {
        match &self.repr {
            Repr::Rows { .. } => &[],
            Repr::Classes {
                offsets, members, ..
            } => &members[offsets[c] as usize..offsets[c + 1] as usize],
        }
    }

    /// Whether `(from, to)` is an edge.
    #[must_use]
    pub fn has_edge(&self, from: WorldId, to: WorldId) -> bool {
        match &self.repr {
            Repr::Classes { class_of, .. } => class_of[from.index()] == class_of[to.index()],
            Repr::Rows { .. } => self.successors(from).binary_search(&to).is_ok(),
        }
    }

    /// The number of edges.
    #[must_use]
    pub fn num_edges(&self) -> usize {
        match &self.repr {
            Repr::Rows { targets, .. } => targets.len(),
            Repr::Classes { offsets, .. } => offsets
                .windows(2)
                .map(|p| ((p[1] - p[0]) as usize).pow(2))
                .sum(),
        }
    }

    /// Every edge, in order.
    pub fn edges(&self) -> impl Iterator<Item = (WorldId, WorldId)> + '_ {
        (0..self.num_worlds()).flat_map(move |w| {
            let from = WorldId::new(w);
            self.successors(from).iter().map(move |&to| (from, to))
        })
    }
}

// A relation stored by classes is determined by its class numbers (they are dense in order
// of first appearance, and the members are filled in from them): comparing and hashing them
// alone is exact, and a third of the work.
impl PartialEq for Relation {
    fn eq(&self, other: &Self) -> bool {
        match (&self.repr, &other.repr) {
            (Repr::Classes { class_of: a, .. }, Repr::Classes { class_of: b, .. }) => a == b,
            (
                Repr::Rows { offsets, targets },
                Repr::Rows {
                    offsets: other_offsets,
                    targets: other_targets,
                },
            ) => offsets == other_offsets && targets == other_targets,
            _ => false,
        }
    }
}

impl Eq for Relation {}

impl std::hash::Hash for Relation {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        match &self.repr {
            Repr::Rows { offsets, targets } => {
                state.write_u8(0);
                offsets.hash(state);
                targets.hash(state);
            }
            Repr::Classes { class_of, .. } => {
                state.write_u8(1);
                class_of.hash(state);
            }
        }
    }
}

/// `class_of` renumbered densely in order of first appearance, and the number of classes.
fn dense_first_appearance(class_of: &[u32]) -> (Vec<u32>, usize) {
    let max = class_of.iter().copied().max().map_or(0, |m| m as usize + 1);
    // Class numbers within a small multiple of the worlds (what every operation of this
    // crate makes) are renumbered through an array, larger ones through a map.
    if max <= 4 * class_of.len() + 64 {
        let mut dense = vec![u32::MAX; max];
        let mut next = 0u32;
        let renumbered = class_of
            .iter()
            .map(|&c| {
                let slot = &mut dense[c as usize];
                if *slot == u32::MAX {
                    *slot = next;
                    next += 1;
                }
                *slot
            })
            .collect();
        return (renumbered, next as usize);
    }
    let mut dense = FxHashMap::default();
    let renumbered = class_of
        .iter()
        .map(|c| {
            let next = dense.len() as u32;
            *dense.entry(*c).or_insert(next)
        })
        .collect();
    (renumbered, dense.len())
}

/// Whether `class_of` numbers `k` classes densely in order of first appearance.
fn is_dense_first_appearance(class_of: &[u32], k: usize) -> bool {
    let mut next = 0u32;
    for &c in class_of {
        if c > next {
            return false;
        }
        if c == next {
            next += 1;
        }
    }
    next as usize == k
}

/// The valuations of all worlds, as one flat array of 64-bit words with a fixed stride per
/// world, so a world's valuation is a slice that can be compared and hashed directly.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Valuations {
    stride: usize,
    words: Vec<u64>,
}

impl Valuations {
    /// All-false valuations for `num_worlds` worlds over `num_atoms` atoms.
    #[must_use]
    pub fn new(num_worlds: usize, num_atoms: usize) -> Self {
        let stride = num_atoms.div_ceil(64).max(1);
        Self {
            stride,
            words: vec![0; stride * num_worlds],
        }
    }

    /// Appends a world with the valuation `bits` (a slice of `stride` words).
    pub(crate) fn push(&mut self, bits: &[u64]) {
        debug_assert_eq!(bits.len(), self.stride);
        self.words.extend_from_slice(bits);
    }

    /// An empty table with room for `capacity` worlds.
    pub(crate) fn with_capacity(num_atoms: usize, capacity: usize) -> Self {
        let stride = num_atoms.div_ceil(64).max(1);
        Self {
            stride,
            words: Vec::with_capacity(stride * capacity),
        }
    }

    /// Every world's valuation, one after the other.
    pub(crate) fn as_words(&self) -> &[u64] {
        &self.words
    }

    /// The number of words per world.
    #[must_use]
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// The valuation of `w` as words (bit `p % 64` of word `p / 64` is atom `p`).
    #[inline]
    #[must_use]
    pub fn world(&self, w: WorldId) -> &[u64] {
        &self.words[w.index() * self.stride..(w.index() + 1) * self.stride]
    }

    /// Whether `atom` is true at `w`.
    #[inline]
    #[must_use]
    pub fn holds(&self, w: WorldId, atom: AtomId) -> bool {
        let word = self.words[w.index() * self.stride + atom.index() / 64];
        word >> (atom.index() % 64) & 1 == 1
    }

    /// Sets the truth of `atom` at `w`.
    pub fn set(&mut self, w: WorldId, atom: AtomId, value: bool) {
        let word = &mut self.words[w.index() * self.stride + atom.index() / 64];
        let mask = 1u64 << (atom.index() % 64);
        if value {
            *word |= mask;
        } else {
            *word &= !mask;
        }
    }
}

/// A Kripke model (W, R, V, W_d) over a shared [`Vocabulary`].
///
/// Build one with [`ModelBuilder`]; a built model is immutable, and every operation that
/// changes it (product update, contraction, restriction) returns a new model.
///
/// # Example
///
/// ```
/// use del_core::{KripkeModel, ModelBuilder, Vocabulary, Formula};
/// use std::sync::Arc;
///
/// let mut vocab = Vocabulary::new();
/// let a = vocab.add_agent("a").unwrap();
/// let p = vocab.add_atom("p", &[]).unwrap();
/// let mut b = ModelBuilder::new(Arc::new(vocab));
/// let w0 = b.add_world([p]);
/// let w1 = b.add_world([]);
/// b.add_edges(a, [(w0, w0), (w0, w1), (w1, w1), (w1, w0)]);
/// b.designate(w0);
/// let model: KripkeModel = b.build().unwrap();
/// assert!(model.satisfies(&Formula::atom(p)).unwrap());
/// assert!(!model.satisfies(&Formula::knows(a, Formula::atom(p))).unwrap());
/// ```
#[derive(Clone, Debug)]
pub struct KripkeModel {
    pub(crate) vocab: Arc<Vocabulary>,
    pub(crate) valuations: Valuations,
    pub(crate) relations: Vec<Relation>,
    pub(crate) designated: WorldSet,
    pub(crate) world_names: Option<Vec<String>>,
    /// Whether every world is known to be reachable from a designated world: set only by
    /// the operations that guarantee it (product update, the generated submodel, the
    /// quotient of a generated model, renaming one), so that [`generated`](Self::generated)
    /// can skip the walk. Anything that changes the designated worlds clears it.
    pub(crate) generated: bool,
}

impl KripkeModel {
    /// Assembles a model from parts that are already consistent (used by the operations of
    /// this crate, which preserve consistency by construction).
    pub(crate) fn from_parts(
        vocab: Arc<Vocabulary>,
        valuations: Valuations,
        relations: Vec<Relation>,
        designated: WorldSet,
        world_names: Option<Vec<String>>,
    ) -> Self {
        debug_assert_eq!(relations.len(), vocab.num_agents());
        debug_assert!(relations
            .iter()
            .all(|r| r.num_worlds() == designated.universe()));
        Self {
            vocab,
            valuations,
            relations,
            designated,
            world_names,
            generated: false,
        }
    }

    /// The vocabulary.
    #[must_use]
    pub fn vocab(&self) -> &Arc<Vocabulary> {
        &self.vocab
    }

    /// |W|.
    #[must_use]
    pub fn num_worlds(&self) -> usize {
        self.designated.universe()
    }

    /// Every world, in order.
    pub fn worlds(&self) -> impl ExactSizeIterator<Item = WorldId> {
        (0..self.num_worlds()).map(WorldId::new)
    }

    /// W_d.
    #[must_use]
    pub fn designated(&self) -> &WorldSet {
        &self.designated
    }

    /// Whether `w` is designated.
    #[must_use]
    pub fn is_designated(&self, w: WorldId) -> bool {
        self.designated.contains(w)
    }

    /// The relation of `agent`.
    ///
    /// # Panics
    ///
    /// Panics if `agent` is not in the vocabulary.
    #[must_use]
    pub fn relation(&self, agent: AgentId) -> &Relation {
        &self.relations[agent.index()]
    }

    /// The worlds `agent` considers possible at `w`.
    #[inline]
    #[must_use]
    pub fn successors(&self, agent: AgentId, w: WorldId) -> &[WorldId] {
        self.relations[agent.index()].successors(w)
    }

    /// The valuations of every world.
    #[must_use]
    pub fn valuations(&self) -> &Valuations {
        &self.valuations
    }

    /// Whether `atom` is true at `w`.
    #[must_use]
    pub fn holds_atom(&self, w: WorldId, atom: AtomId) -> bool {
        self.valuations.holds(w, atom)
    }

    /// The atoms true at `w`, in order.
    pub fn true_atoms(&self, w: WorldId) -> impl Iterator<Item = AtomId> + '_ {
        self.vocab
            .atoms()
            .filter(move |&p| self.valuations.holds(w, p))
    }

    /// The name of `w`: its given name, or `w<index>`.
    #[must_use]
    pub fn world_name(&self, w: WorldId) -> Cow<'_, str> {
        match &self.world_names {
            Some(names) => Cow::Borrowed(&names[w.index()]),
            None => Cow::Owned(w.to_string()),
        }
    }

    /// The world called `name` (given names, or `w<index>` when the model has none).
    #[must_use]
    pub fn world_by_name(&self, name: &str) -> Option<WorldId> {
        match &self.world_names {
            Some(names) => names.iter().position(|n| n == name).map(WorldId::new),
            None => name
                .strip_prefix('w')
                .and_then(|digits| digits.parse::<usize>().ok())
                .filter(|&i| i < self.num_worlds())
                .map(WorldId::new),
        }
    }

    /// The same model with another designated set.
    ///
    /// # Errors
    ///
    /// [`ModelErrorKind::NoDesignatedWorld`] if `designated` is empty and
    /// [`ModelErrorKind::DanglingWorld`] if its universe is not this model's.
    pub fn with_designated(&self, designated: WorldSet) -> Result<Self, ModelError> {
        if designated.universe() != self.num_worlds() {
            return Err(ModelError::new(
                ModelErrorKind::DanglingWorld,
                format!("designated set over {} worlds", designated.universe()),
            ));
        }
        if designated.is_empty() {
            return Err(ModelError::new(
                ModelErrorKind::NoDesignatedWorld,
                "the set of worlds to designate is empty",
            ));
        }
        let mut model = self.clone();
        model.designated = designated;
        model.generated = false;
        Ok(model)
    }

    /// The worlds reachable from `from` in zero or more steps of any of `agents`.
    ///
    /// # Complexity
    ///
    /// O(|W| + Σ_a |R_a|) time, one bitset of |W| bits.
    #[must_use]
    pub fn reachable_from(&self, from: &WorldSet, agents: &[AgentId]) -> WorldSet {
        let n = self.num_worlds();
        let mut seen = from.clone();
        let mut stack: Vec<WorldId> = from.iter().collect();
        let mut unseen = n - stack.len();
        // A relation stored by classes is walked a class at a time: once one member of a
        // class has been expanded, the class holds nothing new, which keeps the walk linear
        // instead of quadratic in the class size.
        let mut classes_done: Vec<Vec<bool>> = agents
            .iter()
            .map(|&a| vec![false; self.relation(a).num_classes().unwrap_or(0)])
            .collect();
        // Once every world is seen nothing is left to find (a product update's result is
        // generated as it is built, and meets this after one pass).
        while unseen > 0 {
            let Some(w) = stack.pop() else { break };
            for (done, &a) in classes_done.iter_mut().zip(agents) {
                let rel = self.relation(a);
                let successors = match rel.classes() {
                    Some(classes) => {
                        let class = classes[w.index()] as usize;
                        if std::mem::replace(&mut done[class], true) {
                            continue;
                        }
                        rel.class_members(class)
                    }
                    None => rel.successors(w),
                };
                for &v in successors {
                    if seen.insert(v) {
                        stack.push(v);
                        unseen -= 1;
                    }
                }
            }
        }
        seen
    }

    /// The worlds reachable from the designated worlds through any agent's relation.
    #[must_use]
    pub fn reachable(&self) -> WorldSet {
        // Inline for the usual handful of agents: this runs once per generated state.
        let agents: smallvec::SmallVec<[AgentId; 8]> = self.vocab.agents().collect();
        self.reachable_from(&self.designated, &agents)
    }

    /// The submodel on `keep`, with worlds renumbered in increasing order. Returns the model
    /// and, for each new world, the old world it came from. Designated worlds outside `keep`
    /// are dropped; returns `None` if no designated world remains.
    #[must_use]
    pub fn restrict(&self, keep: &WorldSet) -> Option<(KripkeModel, Vec<WorldId>)> {
        let (model, old_of_new) = self.restrict_allowing_empty(keep);
        (!model.designated.is_empty()).then_some((model, old_of_new))
    }

    /// [`restrict`](Self::restrict) without the non-empty designated check, for evaluation of
    /// announcements, where designation plays no part.
    pub(crate) fn restrict_allowing_empty(&self, keep: &WorldSet) -> (KripkeModel, Vec<WorldId>) {
        let old_of_new: Vec<WorldId> = keep.iter().collect();
        let mut new_of_old = vec![u32::MAX; self.num_worlds()];
        for (new, old) in old_of_new.iter().enumerate() {
            new_of_old[old.index()] = new as u32;
        }
        let relations =
            self.relations
                .iter()
                .map(|rel| {
                    // An equivalence restricted to a subset is an equivalence: keep it compact.
                    if let Some(classes) = rel.classes() {
                        let kept: Vec<u32> =
                            old_of_new.iter().map(|old| classes[old.index()]).collect();
                        return Relation::from_classes(&kept);
                    }
                    Relation::from_row_writer(old_of_new.len(), |new, row| {
                        row.extend(rel.successors(old_of_new[new.index()]).iter().filter_map(
                            |v| {
                                let new = new_of_old[v.index()];
                                (new != u32::MAX).then(|| WorldId::new(new as usize))
                            },
                        ));
                    })
                })
                .collect();
        let mut valuations = Valuations::with_capacity(self.vocab.num_atoms(), old_of_new.len());
        for &old in &old_of_new {
            valuations.push(self.valuations.world(old));
        }
        let designated = WorldSet::from_ids(
            old_of_new.len(),
            old_of_new
                .iter()
                .enumerate()
                .filter(|(_, old)| self.designated.contains(**old))
                .map(|(new, _)| WorldId::new(new)),
        );
        let world_names = self.world_names.as_ref().map(|names| {
            old_of_new
                .iter()
                .map(|old| names[old.index()].clone())
                .collect()
        });
        (
            KripkeModel::from_parts(
                self.vocab.clone(),
                valuations,
                relations,
                designated,
                world_names,
            ),
            old_of_new,
        )
    }

    /// The submodel generated by the designated worlds: every world reachable from them.
    /// Truth at the designated worlds is unchanged (generated submodels preserve it).
    #[must_use]
    pub fn generated_submodel(&self) -> KripkeModel {
        let mut model = self.generated().into_owned();
        model.generated = true;
        model
    }

    /// The generated submodel, borrowed when every world is reachable (as in the result of
    /// a product update, which is generated as it is built, and is known to be without a
    /// walk).
    pub(crate) fn generated(&self) -> Cow<'_, KripkeModel> {
        if self.generated {
            return Cow::Borrowed(self);
        }
        let keep = self.reachable();
        if keep.len() == self.num_worlds() {
            return Cow::Borrowed(self);
        }
        let mut model = self.restrict_allowing_empty(&keep).0;
        model.generated = true;
        Cow::Owned(model)
    }

    /// Whether two models share a vocabulary (the same `Arc`, or equal contents).
    #[must_use]
    pub fn same_vocab(&self, other: &Arc<Vocabulary>) -> bool {
        same_vocabulary(&self.vocab, other)
    }
}

/// Moves the distinct values of a sorted slice to its front; returns how many there are.
pub(crate) fn dedup_sorted(row: &mut [WorldId]) -> usize {
    if row.is_empty() {
        return 0;
    }
    let mut kept = 1;
    for i in 1..row.len() {
        if row[i] != row[kept - 1] {
            row[kept] = row[i];
            kept += 1;
        }
    }
    kept
}

/// Whether two shared vocabularies are the same one or equal (the pointer test first: it is
/// what nearly every call meets).
pub(crate) fn same_vocabulary(a: &Arc<Vocabulary>, b: &Arc<Vocabulary>) -> bool {
    Arc::ptr_eq(a, b) || vocab_equal(a, b)
}

/// Whether two vocabularies have the same agents and atoms in the same order.
pub(crate) fn vocab_equal(a: &Vocabulary, b: &Vocabulary) -> bool {
    a.num_agents() == b.num_agents()
        && a.num_atoms() == b.num_atoms()
        && a.agents().all(|x| a.agent_name(x) == b.agent_name(x))
        && a.atoms().all(|p| a.atom_name(p) == b.atom_name(p))
}

/// Builds a [`KripkeModel`], checking every world, agent and atom it is given.
///
/// Problems are collected and the first is reported by [`build`](Self::build), so a builder
/// call never panics on bad ids.
#[derive(Debug)]
pub struct ModelBuilder {
    vocab: Arc<Vocabulary>,
    valuations: Valuations,
    num_worlds: usize,
    edges: Vec<Vec<(WorldId, WorldId)>>,
    partitions: Vec<Option<Vec<u32>>>,
    designated: Vec<WorldId>,
    names: Vec<Option<String>>,
    name_index: FxHashMap<String, WorldId>,
    problem: Option<ModelError>,
}

impl ModelBuilder {
    /// A builder of a model over `vocab`.
    #[must_use]
    pub fn new(vocab: Arc<Vocabulary>) -> Self {
        let n_agents = vocab.num_agents();
        Self {
            valuations: Valuations::with_capacity(vocab.num_atoms(), 0),
            vocab,
            num_worlds: 0,
            edges: vec![Vec::new(); n_agents],
            partitions: vec![None; n_agents],
            designated: Vec::new(),
            names: Vec::new(),
            name_index: FxHashMap::default(),
            problem: None,
        }
    }

    fn fail(&mut self, kind: ModelErrorKind, culprit: String) {
        if self.problem.is_none() {
            self.problem = Some(ModelError::new(kind, culprit));
        }
    }

    /// Adds a world at which exactly `true_atoms` hold.
    pub fn add_world(&mut self, true_atoms: impl IntoIterator<Item = AtomId>) -> WorldId {
        let mut bits = vec![0u64; self.valuations.stride()];
        for p in true_atoms {
            if self.vocab.has_atom(p) {
                bits[p.index() / 64] |= 1 << (p.index() % 64);
            } else {
                self.fail(
                    ModelErrorKind::UnknownAtom,
                    format!("{p} in world {}", self.num_worlds),
                );
            }
        }
        self.valuations.push(&bits);
        self.names.push(None);
        self.num_worlds += 1;
        WorldId::new(self.num_worlds - 1)
    }

    /// Adds a named world.
    pub fn add_named_world(
        &mut self,
        name: &str,
        true_atoms: impl IntoIterator<Item = AtomId>,
    ) -> WorldId {
        let w = self.add_world(true_atoms);
        if self.name_index.insert(name.to_owned(), w).is_some() {
            self.fail(ModelErrorKind::DuplicateWorld, name.to_owned());
        }
        self.names[w.index()] = Some(name.to_owned());
        w
    }

    /// The world called `name`, if it was added with [`add_named_world`](Self::add_named_world).
    #[must_use]
    pub fn world(&self, name: &str) -> Option<WorldId> {
        self.name_index.get(name).copied()
    }

    /// The number of worlds added so far.
    #[must_use]
    pub fn num_worlds(&self) -> usize {
        self.num_worlds
    }

    /// Adds the edge `(from, to)` to the relation of `agent`.
    pub fn add_edge(&mut self, agent: AgentId, from: WorldId, to: WorldId) {
        if !self.vocab.has_agent(agent) {
            self.fail(ModelErrorKind::UnknownAgent, agent.to_string());
            return;
        }
        self.edges[agent.index()].push((from, to));
    }

    /// Adds edges to the relation of `agent`.
    pub fn add_edges(
        &mut self,
        agent: AgentId,
        edges: impl IntoIterator<Item = (WorldId, WorldId)>,
    ) {
        for (from, to) in edges {
            self.add_edge(agent, from, to);
        }
    }

    /// Makes `worlds` one equivalence class of `agent`: every pair, both ways, with loops.
    pub fn add_class(&mut self, agent: AgentId, worlds: &[WorldId]) {
        for &from in worlds {
            for &to in worlds {
                self.add_edge(agent, from, to);
            }
        }
    }

    /// Relates every pair of worlds added so far, for `agent`.
    pub fn add_total(&mut self, agent: AgentId) {
        let all: Vec<WorldId> = (0..self.num_worlds).map(WorldId::new).collect();
        self.add_class(agent, &all);
    }

    /// Makes `agent`'s relation the equivalence whose classes `class_of` gives, one class
    /// number per world added so far (worlds with equal numbers are indistinguishable to the
    /// agent). The relation is stored by its classes, in space linear in the worlds; edges
    /// added for the agent before or after are refused at [`build`](Self::build).
    pub fn set_partition(&mut self, agent: AgentId, class_of: &[u32]) {
        if !self.vocab.has_agent(agent) {
            self.fail(ModelErrorKind::UnknownAgent, agent.to_string());
            return;
        }
        if class_of.len() != self.num_worlds {
            self.fail(
                ModelErrorKind::DanglingWorld,
                format!(
                    "partition of {} worlds for agent {} in a model of {}",
                    class_of.len(),
                    self.vocab.agent_name(agent),
                    self.num_worlds
                ),
            );
            return;
        }
        self.partitions[agent.index()] = Some(class_of.to_vec());
    }

    /// Adds an edge by names: the agent's name and the worlds' names.
    ///
    /// # Errors
    ///
    /// [`ModelErrorKind::UnknownAgent`] or [`ModelErrorKind::DanglingWorld`] naming the
    /// culprit.
    pub fn add_edge_by_name(
        &mut self,
        agent: &str,
        from: &str,
        to: &str,
    ) -> Result<(), ModelError> {
        let a = self
            .vocab
            .agent(agent)
            .ok_or_else(|| ModelError::new(ModelErrorKind::UnknownAgent, agent))?;
        let lookup = |name: &str| {
            self.world(name)
                .ok_or_else(|| ModelError::new(ModelErrorKind::DanglingWorld, name))
        };
        let (f, t) = (lookup(from)?, lookup(to)?);
        self.add_edge(a, f, t);
        Ok(())
    }

    /// Designates `w`.
    pub fn designate(&mut self, w: WorldId) {
        self.designated.push(w);
    }

    /// Checks everything and builds the model.
    ///
    /// # Errors
    ///
    /// The first problem met: an unknown agent or atom, an edge or designation mentioning a
    /// world never added ([`ModelErrorKind::DanglingWorld`]), a duplicate world name, no
    /// world, or no designated world.
    pub fn build(self) -> Result<KripkeModel, ModelError> {
        if let Some(problem) = self.problem {
            return Err(problem);
        }
        let n = self.num_worlds;
        if n == 0 {
            return Err(ModelError::new(
                ModelErrorKind::NoWorld,
                "no world was added",
            ));
        }
        let name_of = |w: WorldId| -> String {
            self.names
                .get(w.index())
                .and_then(Clone::clone)
                .unwrap_or_else(|| w.to_string())
        };
        for (agent, edges) in self.edges.iter().enumerate() {
            if let Some(&(from, to)) = edges.iter().find(|(f, t)| f.index() >= n || t.index() >= n)
            {
                let bad = if from.index() >= n { from } else { to };
                return Err(ModelError::new(
                    ModelErrorKind::DanglingWorld,
                    format!(
                        "{bad} in edge ({}, {}) of agent {} (the model has {n} worlds)",
                        name_of(from),
                        name_of(to),
                        self.vocab.agent_name(AgentId::new(agent))
                    ),
                ));
            }
        }
        if let Some(bad) = self.designated.iter().find(|w| w.index() >= n) {
            return Err(ModelError::new(
                ModelErrorKind::DanglingWorld,
                format!("designated {bad} (the model has {n} worlds)"),
            ));
        }
        if self.designated.is_empty() {
            return Err(ModelError::new(
                ModelErrorKind::NoDesignatedWorld,
                format!("none of its {n} world(s) is designated"),
            ));
        }
        let mut relations = Vec::with_capacity(self.edges.len());
        for (agent, (edges, partition)) in self.edges.into_iter().zip(self.partitions).enumerate() {
            relations.push(match partition {
                None => Relation::from_edges(n, edges),
                Some(_) if !edges.is_empty() => {
                    return Err(ModelError::new(
                        ModelErrorKind::DanglingWorld,
                        format!(
                            "agent {} has both a partition and edges",
                            self.vocab.agent_name(AgentId::new(agent))
                        ),
                    ))
                }
                Some(classes) => Relation::from_classes(&classes),
            });
        }
        let designated = WorldSet::from_ids(n, self.designated.iter().copied());
        let world_names = self.names.iter().any(Option::is_some).then(|| {
            self.names
                .iter()
                .enumerate()
                .map(|(i, name)| name.clone().unwrap_or_else(|| format!("w{i}")))
                .collect()
        });
        Ok(KripkeModel::from_parts(
            self.vocab,
            self.valuations,
            relations,
            designated,
            world_names,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vocab() -> Arc<Vocabulary> {
        let mut v = Vocabulary::new();
        v.add_agent("a").unwrap();
        v.add_agent("b").unwrap();
        v.add_atom("p", &[]).unwrap();
        Arc::new(v)
    }

    #[test]
    fn builder_rejects_dangling_worlds_and_empty_designation() {
        let a = AgentId::new(0);
        let mut b = ModelBuilder::new(vocab());
        let w = b.add_world([]);
        b.add_edge(a, w, WorldId::new(5));
        b.designate(w);
        let err = b.build().unwrap_err();
        assert_eq!(err.kind(), &ModelErrorKind::DanglingWorld);
        assert!(err.to_string().contains("w5"), "{err}");

        let mut b = ModelBuilder::new(vocab());
        b.add_world([]);
        let err = b.build().unwrap_err();
        assert_eq!(err.kind(), &ModelErrorKind::NoDesignatedWorld);
        // The message says what the user did, not which function noticed.
        assert_eq!(
            err.to_string(),
            "the model has no designated world: none of its 1 world(s) is designated"
        );
        let err = ModelBuilder::new(vocab()).build().unwrap_err();
        assert_eq!(
            err.to_string(),
            "the model has no world: no world was added"
        );
        let mut one = ModelBuilder::new(vocab());
        let w = one.add_world([]);
        one.designate(w);
        let err = one
            .build()
            .unwrap()
            .with_designated(WorldSet::empty(1))
            .unwrap_err();
        assert!(!err.to_string().contains("with_designated"), "{err}");

        let mut b = ModelBuilder::new(vocab());
        let w = b.add_world([]);
        b.add_edge(AgentId::new(9), w, w);
        b.designate(w);
        assert_eq!(b.build().unwrap_err().kind(), &ModelErrorKind::UnknownAgent);

        let mut b = ModelBuilder::new(vocab());
        b.add_named_world("x", []);
        assert_eq!(
            b.add_edge_by_name("c", "x", "x").unwrap_err().kind(),
            &ModelErrorKind::UnknownAgent
        );
        assert_eq!(
            b.add_edge_by_name("a", "x", "y").unwrap_err().culprit(),
            "y"
        );
    }

    #[test]
    fn only_equivalences_normalise_to_classes() {
        let rows = |edges: &[(usize, usize)]| {
            Relation::from_edges(
                3,
                edges
                    .iter()
                    .map(|&(x, y)| (WorldId::new(x), WorldId::new(y))),
            )
        };
        // Reflexive, and each world's successors those of its least successor, but 0 sees 1
        // and 1 does not see 0: not an equivalence.
        let lopsided = rows(&[(0, 0), (0, 1), (1, 1), (2, 2)]);
        assert_eq!(lopsided.equivalence_classes(), None);
        assert!(lopsided.normalized(0).classes().is_none());
        let equivalence = rows(&[(0, 0), (0, 2), (2, 0), (2, 2), (1, 1)]);
        let classes = equivalence.clone().normalized(0);
        assert_eq!(classes.classes(), Some(&[0, 1, 0][..]));
        assert!(classes.clone().normalized(3) == equivalence);
        for w in 0..3 {
            let w = WorldId::new(w);
            assert_eq!(classes.successors(w), equivalence.successors(w));
        }
    }

    #[test]
    fn relations_are_sorted_and_deduplicated() {
        let r = Relation::from_edges(
            3,
            [
                (WorldId::new(2), WorldId::new(0)),
                (WorldId::new(0), WorldId::new(2)),
                (WorldId::new(0), WorldId::new(1)),
                (WorldId::new(0), WorldId::new(2)),
            ],
        );
        assert_eq!(
            r.successors(WorldId::new(0)),
            &[WorldId::new(1), WorldId::new(2)]
        );
        assert!(r.successors(WorldId::new(1)).is_empty());
        assert_eq!(r.num_edges(), 3);
        assert!(r.has_edge(WorldId::new(2), WorldId::new(0)));
    }

    #[test]
    fn partitions_are_stored_by_class_and_read_like_edges() {
        let (a, b) = (AgentId::new(0), AgentId::new(1));
        let mut m = ModelBuilder::new(vocab());
        for _ in 0..5 {
            m.add_world([]);
        }
        m.set_partition(a, &[7, 3, 7, 3, 9]);
        m.add_class(b, &[WorldId::new(0), WorldId::new(2)]);
        m.add_class(b, &[WorldId::new(1), WorldId::new(3)]);
        m.add_class(b, &[WorldId::new(4)]);
        m.designate(WorldId::new(0));
        let m = m.build().unwrap();
        // Stored by classes, read exactly like the same relation given as edges.
        assert!(m.relation(a).classes().is_some() && m.relation(b).classes().is_none());
        for w in m.worlds() {
            assert_eq!(m.successors(a, w), m.successors(b, w));
        }
        assert_eq!(m.relation(a).num_edges(), m.relation(b).num_edges());
        assert!(m.relation(a).has_edge(WorldId::new(1), WorldId::new(3)));
        assert!(!m.relation(a).has_edge(WorldId::new(0), WorldId::new(1)));
        assert!(m.is_s5());
        let (sub, _) = m
            .restrict(&WorldSet::from_ids(
                5,
                [WorldId::new(0), WorldId::new(2), WorldId::new(3)],
            ))
            .unwrap();
        assert!(sub.relation(a).classes().is_some());
        assert_eq!(
            sub.successors(a, WorldId::new(0)),
            &[WorldId::new(0), WorldId::new(1)]
        );

        let mut bad = ModelBuilder::new(vocab());
        bad.add_world([]);
        bad.set_partition(a, &[0, 0]);
        bad.designate(WorldId::new(0));
        assert_eq!(
            bad.build().unwrap_err().kind(),
            &ModelErrorKind::DanglingWorld
        );
    }

    #[test]
    fn generated_submodel_drops_unreachable_worlds() {
        let (a, p) = (AgentId::new(0), AtomId::new(0));
        let mut b = ModelBuilder::new(vocab());
        let w0 = b.add_world([p]);
        let w1 = b.add_world([]);
        let _w2 = b.add_world([p]);
        b.add_edge(a, w0, w1);
        b.designate(w0);
        let m = b.build().unwrap().generated_submodel();
        assert_eq!(m.num_worlds(), 2);
        assert!(m.holds_atom(WorldId::new(0), p));
        assert_eq!(m.successors(a, WorldId::new(0)), &[WorldId::new(1)]);
    }
}
