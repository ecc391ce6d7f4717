//! Bottom-up model checking: a formula's extension as a bitset over the worlds of a model.
//!
//! Each subformula is evaluated once over all worlds, so evaluation is linear in the size of
//! the formula times the size of the model for every operator but the dynamic ones, which
//! build an updated model (see each operator's `# Complexity`).

use crate::error::{CheckError, CheckErrorKind};
use crate::event::EventModel;
use crate::formula::{Formula, Group};
use crate::ids::{AgentId, WorldId};
use crate::model::KripkeModel;
use crate::sets::WorldSet;
use crate::union_find::UnionFind;
use crate::update;
use crate::wellformed::check_formula;
use smallvec::SmallVec;

/// Evaluates formulas already checked against a model's vocabulary, building the fast path's
/// indexes once for all of them, and only when a formula first needs them.
pub(crate) struct Evaluator<'m> {
    model: &'m KripkeModel,
    words: std::cell::OnceCell<Option<crate::small::WordIndex>>,
}

impl<'m> Evaluator<'m> {
    /// The model formulas are evaluated over.
    pub(crate) fn model(&self) -> &'m KripkeModel {
        self.model
    }

    /// The one-word index, built on first use, or `None` for a model too large for it.
    pub(crate) fn words(&self) -> Option<&crate::small::WordIndex> {
        self.words
            .get_or_init(|| {
                (self.model.num_worlds() <= crate::small::MAX_WORLDS)
                    .then(|| crate::small::WordIndex::new(self.model))
            })
            .as_ref()
    }

    /// The extension of `formula`.
    pub(crate) fn eval(&self, formula: &Formula) -> WorldSet {
        match self.words() {
            Some(index) => {
                WorldSet::from_word(self.model.num_worlds(), index.eval(self.model, formula))
            }
            None => self.model.eval_general(formula),
        }
    }
}

impl KripkeModel {
    /// The extension of `formula`: the set of worlds where it holds.
    ///
    /// # Complexity
    ///
    /// For a formula without dynamic modalities, O(|φ| · (|W| + Σ_a |R_a|)) time: K_a and
    /// Kw_a scan each successor list once, D_G merges the members' lists, and C_G is one
    /// backward reachability over the union of the members' relations. `[E, e]ψ` builds the full
    /// product M ⊗ E (O(|W|·|E|) worlds) and evaluates ψ there; `[!ψ]φ` restricts M to ψ.
    ///
    /// # Errors
    ///
    /// A [`CheckError`] if the formula mentions an agent, atom or event the model's vocabulary
    /// does not have, an empty group, or is nested deeper than
    /// [`MAX_FORMULA_DEPTH`](crate::MAX_FORMULA_DEPTH).
    ///
    /// # Example
    ///
    /// ```
    /// use del_core::{Formula, Group, ModelBuilder, Vocabulary};
    /// use std::sync::Arc;
    ///
    /// let mut v = Vocabulary::new();
    /// let (a, b) = (v.add_agent("a").unwrap(), v.add_agent("b").unwrap());
    /// let p = v.add_atom("p", &[]).unwrap();
    /// let mut m = ModelBuilder::new(Arc::new(v));
    /// let (w0, w1, w2) = (m.add_world([p]), m.add_world([p]), m.add_world([]));
    /// m.add_class(a, &[w0, w1]);
    /// m.add_class(a, &[w2]);
    /// m.add_class(b, &[w0]);
    /// m.add_class(b, &[w1, w2]);
    /// m.designate(w0);
    /// let m = m.build().unwrap();
    /// let ka = m.extension(&Formula::knows(a, Formula::atom(p))).unwrap();
    /// assert_eq!(ka.iter().collect::<Vec<_>>(), [w0, w1]);
    /// // w0 ⊨ K_a K_b p but not C_{a,b} p: b at w1 considers w2 possible.
    /// let c = Formula::common(Group::of([a, b]), Formula::atom(p));
    /// assert!(!m.holds_at(w0, &c).unwrap());
    /// ```
    pub fn extension(&self, formula: &Formula) -> Result<WorldSet, CheckError> {
        check_formula(&self.vocab, formula)?;
        Ok(self.eval(formula))
    }

    /// Whether `formula` holds at every designated world (the model "satisfies" it).
    ///
    /// # Errors
    ///
    /// As [`extension`](Self::extension).
    pub fn satisfies(&self, formula: &Formula) -> Result<bool, CheckError> {
        Ok(self.designated.is_subset(&self.extension(formula)?))
    }

    /// Whether `formula` holds at world `w`.
    ///
    /// # Errors
    ///
    /// As [`extension`](Self::extension), and [`CheckErrorKind::UnknownWorld`] if `w` is not a
    /// world of the model.
    pub fn holds_at(&self, w: WorldId, formula: &Formula) -> Result<bool, CheckError> {
        if w.index() >= self.num_worlds() {
            return Err(CheckError::new(CheckErrorKind::UnknownWorld, w.to_string()));
        }
        Ok(self.extension(formula)?.contains(w))
    }

    /// The extension of a formula already checked against the vocabulary.
    pub(crate) fn eval(&self, formula: &Formula) -> WorldSet {
        self.evaluator().eval(formula)
    }

    /// An evaluator for several formulas over this model, sharing the per-model indexes of
    /// the one-word fast path.
    pub(crate) fn evaluator(&self) -> Evaluator<'_> {
        Evaluator {
            model: self,
            words: std::cell::OnceCell::new(),
        }
    }

    /// The extension of a formula already checked against the vocabulary, by the evaluator
    /// for models of any size.
    pub(crate) fn eval_general(&self, formula: &Formula) -> WorldSet {
        let n = self.num_worlds();
        match formula {
            Formula::True => WorldSet::full(n),
            Formula::False => WorldSet::empty(n),
            Formula::Atom(p) => WorldSet::from_fn(n, |w| self.valuations.holds(w, *p)),
            Formula::Not(f) => {
                let mut s = self.eval(f);
                s.complement();
                s
            }
            Formula::And(fs) => fs.iter().fold(WorldSet::full(n), |mut acc, f| {
                if !acc.is_empty() {
                    acc.intersect_with(&self.eval(f));
                }
                acc
            }),
            Formula::Or(fs) => fs.iter().fold(WorldSet::empty(n), |mut acc, f| {
                acc.union_with(&self.eval(f));
                acc
            }),
            Formula::Implies(a, b) => {
                let mut s = self.eval(a);
                s.complement();
                s.union_with(&self.eval(b));
                s
            }
            Formula::Iff(a, b) => {
                let mut s = self.eval(a);
                s.symmetric_difference_with(&self.eval(b));
                s.complement();
                s
            }
            Formula::OneOf(fs) => {
                let (mut once, mut twice) = (WorldSet::empty(n), WorldSet::empty(n));
                for f in fs {
                    let s = self.eval(f);
                    let mut both = once.clone();
                    both.intersect_with(&s);
                    twice.union_with(&both);
                    once.union_with(&s);
                }
                once.difference_with(&twice);
                once
            }
            Formula::Knows(a, f) => self.box_of(*a, &self.eval(f)),
            Formula::KnowsWhether(a, f) => {
                // Kw_a φ = K_a φ ∨ K_a ¬φ: two boxes, each linear in |W| for a relation
                // stored by classes (a state of 1 024 worlds in one class costs 2 048 steps,
                // not a million).
                let s = self.eval(f);
                let mut outside = s.clone();
                outside.complement();
                let mut known = self.box_of(*a, &s);
                known.union_with(&self.box_of(*a, &outside));
                known
            }
            Formula::Everybody(g, f) => {
                let s = self.eval(f);
                self.members(g)
                    .iter()
                    .fold(WorldSet::full(n), |mut acc, &a| {
                        acc.intersect_with(&self.box_of(a, &s));
                        acc
                    })
            }
            Formula::Distributed(g, f) => self.distributed_box(&self.members(g), &self.eval(f)),
            Formula::Common(g, f) => self.common_box(&self.members(g), &self.eval(f)),
            Formula::After {
                action,
                event,
                body,
            } => self.after(action, *event, body),
            Formula::Announce(announced, body) => {
                let keep = self.eval(announced);
                let (restricted, old_of_new) = self.restrict_allowing_empty(&keep);
                let inner = restricted.eval(body);
                let mut result = keep.clone();
                result.complement();
                for new in inner.iter() {
                    result.insert(old_of_new[new.index()]);
                }
                result
            }
        }
    }

    pub(crate) fn members(&self, group: &Group) -> SmallVec<[AgentId; 4]> {
        group.members(self.vocab.num_agents())
    }

    /// {w : R_a(w) ⊆ s}.
    pub(crate) fn box_of(&self, a: AgentId, s: &WorldSet) -> WorldSet {
        if let Some(classes) = self.relation(a).classes() {
            return inside_classes(classes, s);
        }
        WorldSet::from_fn(self.num_worlds(), |w| {
            self.successors(a, w).iter().all(|&v| s.contains(v))
        })
    }

    /// The worlds every member of `group` considers possible together at `w` (distributed
    /// knowledge's accessibility): the
    /// intersection of their successor lists, in increasing order.
    ///
    /// # Complexity
    ///
    /// O(Σ_{a∈G} |R_a(w)| · log |R_a(w)|).
    #[must_use]
    pub fn joint_successors(&self, group: &[AgentId], w: WorldId) -> Vec<WorldId> {
        let Some((&first, rest)) = group.split_first() else {
            return Vec::new();
        };
        let mut joint: Vec<WorldId> = self.successors(first, w).to_vec();
        for &a in rest {
            let other = self.successors(a, w);
            joint.retain(|v| other.binary_search(v).is_ok());
        }
        joint
    }

    /// {w : ⋂_{a∈G} R_a(w) ⊆ s}.
    pub(crate) fn distributed_box(&self, group: &[AgentId], s: &WorldSet) -> WorldSet {
        if let Some(joint) = self.joint_classes(group) {
            return inside_classes(&joint, s);
        }
        WorldSet::from_ids(
            self.num_worlds(),
            self.worlds().filter(|&w| {
                self.joint_successors(group, w)
                    .iter()
                    .all(|&v| s.contains(v))
            }),
        )
    }

    /// The worlds from which every path of one or more steps through the members' relations
    /// stays inside `s`: the complement of the worlds that reach a world outside `s`.
    pub(crate) fn common_box(&self, group: &[AgentId], s: &WorldSet) -> WorldSet {
        if let Some(component) = self.class_components(group) {
            // Relations stored by classes are equivalences, so the worlds reachable in one
            // or more steps are exactly the component of the union of the members' classes.
            return inside_classes(&component, s);
        }
        let mut outside = s.clone();
        outside.complement();
        let mut reaches_outside = self.backward_closure(group, &mut outside);
        reaches_outside.complement();
        reaches_outside
    }

    /// Each member's class of each world, when every member's relation is stored by classes
    /// and there is a member (an empty group quantifies over nothing, which no partition
    /// says).
    fn member_partitions(&self, group: &[AgentId]) -> Option<SmallVec<[&[u32]; 4]>> {
        if group.is_empty() {
            return None;
        }
        group.iter().map(|&a| self.relation(a).classes()).collect()
    }

    /// The members' relations, when every one is stored by classes (and there is a
    /// member): their intersection is the equivalence whose classes are the tuples of the
    /// members' classes, numbered here in order of first appearance.
    ///
    /// # Complexity
    ///
    /// O(|G| · |W|) expected.
    fn joint_classes(&self, group: &[AgentId]) -> Option<Vec<u32>> {
        let partitions = self.member_partitions(group)?;
        let mut numbers: rustc_hash::FxHashMap<SmallVec<[u32; 4]>, u32> = Default::default();
        let joint = (0..self.num_worlds())
            .map(|w| {
                let tuple: SmallVec<[u32; 4]> = partitions.iter().map(|p| p[w]).collect();
                let next = numbers.len() as u32;
                *numbers.entry(tuple).or_insert(next)
            })
            .collect();
        Some(joint)
    }

    /// When every member's relation is stored by classes (and there is a member), each
    /// world's component in the union of those equivalences, named by its least world.
    ///
    /// # Complexity
    ///
    /// O(|G| · |W| · α(|W|)), where the edges would be O(Σ_a Σ_classes |class|²).
    fn class_components(&self, group: &[AgentId]) -> Option<Vec<u32>> {
        let partitions = self.member_partitions(group)?;
        let mut components = UnionFind::new(self.num_worlds());
        let mut first = Vec::new();
        for classes in partitions {
            // Each world joins the first world of its class.
            first.clear();
            for (w, &c) in classes.iter().enumerate() {
                let c = c as usize;
                if c >= first.len() {
                    first.resize(c + 1, u32::MAX);
                }
                if first[c] == u32::MAX {
                    first[c] = w as u32;
                }
                components.union(first[c], w as u32);
            }
        }
        Some(components.representatives())
    }

    /// The worlds that reach a world of `targets` in one or more steps of the members'
    /// relations. On return `targets` also holds every such world (the worlds that reach a
    /// target in zero or more steps).
    ///
    /// # Complexity
    ///
    /// O(|W| + Σ_{a∈G} |R_a|): one backward traversal.
    pub(crate) fn backward_closure(&self, group: &[AgentId], targets: &mut WorldSet) -> WorldSet {
        let predecessors = self.union_predecessors(group);
        let mut reaches = WorldSet::empty(self.num_worlds());
        let mut stack: Vec<WorldId> = targets.iter().collect();
        while let Some(v) = stack.pop() {
            for &u in &predecessors[v.index()] {
                reaches.insert(u);
                if targets.insert(u) {
                    stack.push(u);
                }
            }
        }
        reaches
    }

    /// For each world, the worlds that reach it in one step of some member's relation.
    fn union_predecessors(&self, group: &[AgentId]) -> Vec<Vec<WorldId>> {
        let mut preds = vec![Vec::new(); self.num_worlds()];
        for &a in group {
            for (from, to) in self.relation(a).edges() {
                preds[to.index()].push(from);
            }
        }
        preds
    }

    /// {w : w ⊭ pre(e), or (w, e) ⊨ body in the full product M ⊗ E}.
    fn after(&self, action: &EventModel, event: crate::ids::EventId, body: &Formula) -> WorldSet {
        let full = update::full_product(self, action);
        let inner = full.model.eval(body);
        let mut result = WorldSet::full(self.num_worlds());
        for (new, &(w, e)) in full.origin.iter().enumerate() {
            if e == event && !inner.contains(WorldId::new(new)) {
                result.remove(w);
            }
        }
        result
    }
}

/// {w : every world of w's class is in `s`}, for an equivalence given by each world's class
/// (numbers below the number of worlds): one pass finds the classes with a member outside.
fn inside_classes(class_of: &[u32], s: &WorldSet) -> WorldSet {
    let mut leaks = vec![false; class_of.len()];
    for (w, &c) in class_of.iter().enumerate() {
        leaks[c as usize] |= !s.contains(WorldId::new(w));
    }
    WorldSet::from_fn(class_of.len(), |w| !leaks[class_of[w.index()] as usize])
}

#[cfg(test)]
mod tests {
    use crate::{Formula, Group, ModelBuilder, Vocabulary, WorldId};
    use std::sync::Arc;

    /// Past one word, with every relation stored by classes: a's classes are the two halves
    /// of 100 worlds, b's join world 49 to world 50, and p fails only at world 99.
    #[test]
    fn common_and_distributed_knowledge_over_classes_follow_every_member() {
        let v = Arc::new(Vocabulary::with_names(["a", "b"], ["p"]).unwrap());
        let (a, b) = (v.agent("a").unwrap(), v.agent("b").unwrap());
        let p = v.atom("p", &[]).unwrap();
        let mut m = ModelBuilder::new(v);
        for w in 0..100 {
            m.add_world(if w == 99 { vec![] } else { vec![p] });
        }
        let halves: Vec<u32> = (0..100).map(|w| u32::from(w >= 50)).collect();
        let bridge: Vec<u32> = (0..100).map(|w| if w == 50 { 49 } else { w }).collect();
        m.set_partition(a, &halves);
        m.set_partition(b, &bridge);
        m.designate(WorldId::new(0));
        let m = m.build().unwrap();
        assert!(m.relation(a).classes().is_some() && m.relation(b).classes().is_some());
        let common = |g: Group| m.extension(&Formula::common(g, Formula::atom(p))).unwrap();
        // Through b's bridge, world 0 reaches world 99: p is not common knowledge there.
        let both = common(Group::All);
        assert!(!both.contains(WorldId::new(0)));
        assert_eq!(both.len(), 0);
        // a alone never leaves the first half.
        let only_a = common(Group::of([a]));
        assert!(only_a.contains(WorldId::new(0)) && only_a.contains(WorldId::new(49)));
        assert!(!only_a.contains(WorldId::new(50)));
        // Together a and b consider only world 49 possible at 49, and 50 at 50.
        let distributed = m
            .extension(&Formula::distributed(Group::All, Formula::atom(p)))
            .unwrap();
        let expected: Vec<usize> = (0..99).collect();
        assert_eq!(
            distributed.iter().map(|w| w.index()).collect::<Vec<_>>(),
            expected
        );
    }
}
