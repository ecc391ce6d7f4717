//! Atoms no action changes, and the task's postconditions partially evaluated over them, so
//! that each product update evaluates the conditional effects that can still vary.
//!
//! EPDDL grounds conditional effects over every tuple of objects and keeps static facts
//! (`neighbor room1 room2`) as atoms, so an ontic action's postconditions run to thousands of
//! formula nodes of which most are decided by facts. An atom that no postcondition assigns
//! and that has one value at every world of the initial state has that value at every world
//! of every state the search reaches (a product update copies the valuations of the atoms it
//! does not assign), so replacing it by that constant changes no truth value at any reachable
//! world. Only postconditions are rewritten: preconditions and observability conditions stay
//! as written, so applicability (and strict semantics' blame) is decided on the user's text.

use crate::ground_task::GroundTask;
use del_core::{AtomId, Event, EventError, EventModel, EventModelBuilder, Formula};
use std::sync::Arc;

/// For each atom of the task's vocabulary, its value at every reachable world if it is
/// invariant, or `None`.
#[derive(Clone, Debug)]
pub(super) struct Invariants {
    value: Vec<Option<bool>>,
}

impl Invariants {
    /// The invariant atoms of `task`.
    pub(super) fn of(task: &GroundTask) -> Self {
        let model = &task.initial;
        let mut value: Vec<Option<bool>> = task
            .vocab
            .atoms()
            .map(|p| {
                let mut worlds = model.worlds();
                let first = worlds.next().map(|w| model.holds_atom(w, p))?;
                worlds
                    .all(|w| model.holds_atom(w, p) == first)
                    .then_some(first)
            })
            .collect();
        for action in &task.actions {
            for e in action.event_ids() {
                for (p, phi) in action.event(e).postconditions() {
                    if *phi != Formula::Atom(*p) {
                        value[p.index()] = None;
                    }
                }
            }
        }
        Self { value }
    }

    /// `action` with every postcondition partially evaluated over the invariants (and the
    /// identities `p := p` dropped). The result has the same product update as `action` at
    /// every model whose worlds agree with the invariants.
    ///
    /// # Errors
    ///
    /// None in practice: the parts come from an event model that was already checked.
    pub(super) fn simplify_action(&self, action: &EventModel) -> Result<EventModel, EventError> {
        let mut builder = EventModelBuilder::new(action.name(), Arc::clone(action.vocab()));
        for e in action.event_ids() {
            let event = action.event(e);
            // A propositional precondition has one reading in every semantics, so it can be
            // folded too; a modal one stays as written (strict semantics reads its shape).
            let precondition = if event.precondition().is_propositional() {
                self.simplify(event.precondition())
            } else {
                event.precondition().clone()
            };
            let posts = event
                .postconditions()
                .iter()
                .map(|(p, phi)| (*p, self.simplify(phi)))
                .filter(|(p, phi)| *phi != Formula::Atom(*p))
                .collect();
            builder.add_event(Event::new(event.name(), precondition, posts));
        }
        for frame in action.frames() {
            let edges: Vec<_> = action
                .event_ids()
                .flat_map(|e| frame.successors(e).iter().map(move |&f| (e, f)))
                .collect();
            builder.add_frame(frame.name(), edges);
        }
        for agent in action.vocab().agents() {
            builder.observe(agent, action.observability(agent).clone());
        }
        for e in action.designated().iter() {
            builder.designate(e);
        }
        builder.build()
    }

    fn constant(&self, p: AtomId) -> Option<bool> {
        self.value.get(p.index()).copied().flatten()
    }

    /// `formula` with invariant atoms replaced by their values and the Boolean structure
    /// folded: constants absorbed, nested conjunctions and disjunctions flattened, repeated
    /// parts dropped, and `x ∧ ¬x`, `x ∨ ¬x` decided. Modal operators are simplified inside
    /// (their worlds are the same model's); dynamic ones are kept whole, since they are
    /// evaluated over other models.
    pub(super) fn simplify(&self, formula: &Formula) -> Formula {
        match formula {
            Formula::True | Formula::False => formula.clone(),
            Formula::Atom(p) => match self.constant(*p) {
                Some(true) => Formula::True,
                Some(false) => Formula::False,
                None => formula.clone(),
            },
            Formula::Not(inner) => negate(self.simplify(inner)),
            Formula::And(parts) => self.junction(parts, true),
            Formula::Or(parts) => self.junction(parts, false),
            Formula::Implies(a, b) => {
                let parts = [negate(self.simplify(a)), self.simplify(b)];
                fold_junction(parts.into_iter(), false)
            }
            Formula::Iff(a, b) => match (self.simplify(a), self.simplify(b)) {
                (Formula::True, x) | (x, Formula::True) => x,
                (Formula::False, x) | (x, Formula::False) => negate(x),
                (x, y) => Formula::iff(x, y),
            },
            Formula::OneOf(parts) => {
                Formula::OneOf(parts.iter().map(|f| self.simplify(f)).collect())
            }
            Formula::Knows(a, f) => Formula::knows(*a, self.simplify(f)),
            Formula::KnowsWhether(a, f) => Formula::knows_whether(*a, self.simplify(f)),
            Formula::Everybody(g, f) => Formula::everybody(g.clone(), self.simplify(f)),
            Formula::Common(g, f) => Formula::common(g.clone(), self.simplify(f)),
            Formula::Distributed(g, f) => Formula::distributed(g.clone(), self.simplify(f)),
            Formula::After { .. } | Formula::Announce(..) => formula.clone(),
        }
    }

    /// A simplified conjunction (`conjunction`) or disjunction of `parts`.
    fn junction(&self, parts: &[Formula], conjunction: bool) -> Formula {
        fold_junction(parts.iter().map(|f| self.simplify(f)), conjunction)
    }
}

/// ¬`f`, folding constants and double negations.
fn negate(f: Formula) -> Formula {
    match f {
        Formula::True => Formula::False,
        Formula::False => Formula::True,
        Formula::Not(inner) => *inner,
        other => Formula::not(other),
    }
}

/// The conjunction (`conjunction`) or disjunction of already simplified `parts`.
fn fold_junction(parts: impl Iterator<Item = Formula>, conjunction: bool) -> Formula {
    // The unit of the operation is dropped; its absorbing element decides the whole.
    let (unit, absorbing) = if conjunction {
        (Formula::True, Formula::False)
    } else {
        (Formula::False, Formula::True)
    };
    let mut kept: Vec<Formula> = Vec::new();
    let push = |part: Formula, kept: &mut Vec<Formula>| -> bool {
        if part == unit || kept.contains(&part) {
            return true;
        }
        if part == absorbing || kept.iter().any(|k| complementary(k, &part)) {
            // `complementary` only pairs propositional formulas, whose truth is classical.
            return false;
        }
        kept.push(part);
        true
    };
    for part in parts {
        let flat = match (part, conjunction) {
            (Formula::And(inner), true) | (Formula::Or(inner), false) => inner,
            (other, _) => vec![other],
        };
        for p in flat {
            if !push(p, &mut kept) {
                return absorbing;
            }
        }
    }
    if conjunction {
        Formula::and(kept)
    } else {
        Formula::or(kept)
    }
}

/// Whether one formula is the negation of the other, both propositional.
fn complementary(a: &Formula, b: &Formula) -> bool {
    let negates = |x: &Formula, y: &Formula| matches!(x, Formula::Not(inner) if **inner == *y);
    (negates(a, b) || negates(b, a)) && a.is_propositional()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn invariants(values: &[Option<bool>]) -> Invariants {
        Invariants {
            value: values.to_vec(),
        }
    }

    #[test]
    fn facts_fold_and_contradictions_vanish() {
        let (p, q, fact) = (AtomId::new(0), AtomId::new(1), AtomId::new(2));
        let inv = invariants(&[None, None, Some(false)]);
        // p ∨ (q ∧ ¬q) ∨ (fact ∧ p) is p.
        let f = Formula::or([
            Formula::atom(p),
            Formula::and([Formula::atom(q), Formula::not(Formula::atom(q))]),
            Formula::and([Formula::atom(fact), Formula::atom(p)]),
        ]);
        assert_eq!(inv.simplify(&f), Formula::atom(p));
        // (true ∨ fact) ∧ q is q; q → fact is ¬q.
        let g = Formula::and([
            Formula::or([Formula::True, Formula::atom(fact)]),
            Formula::atom(q),
        ]);
        assert_eq!(inv.simplify(&g), Formula::atom(q));
        let h = Formula::implies(Formula::atom(q), Formula::atom(fact));
        assert_eq!(inv.simplify(&h), Formula::not(Formula::atom(q)));
    }

    use del_core::{AgentId, ModelBuilder, Vocabulary};
    use proptest::prelude::*;

    const ATOMS: usize = 4;

    fn arb_formula() -> impl Strategy<Value = Formula> {
        let leaf = prop_oneof![
            Just(Formula::True),
            Just(Formula::False),
            (0..ATOMS).prop_map(|p| Formula::atom(AtomId::new(p))),
        ];
        leaf.prop_recursive(5, 48, 4, |inner| {
            prop_oneof![
                inner.clone().prop_map(Formula::not),
                prop::collection::vec(inner.clone(), 0..4).prop_map(Formula::And),
                prop::collection::vec(inner.clone(), 0..4).prop_map(Formula::Or),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::implies(a, b)),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::iff(a, b)),
                prop::collection::vec(inner.clone(), 0..4).prop_map(Formula::OneOf),
                inner.prop_map(|f| Formula::knows(AgentId::new(0), f)),
            ]
        })
    }

    proptest! {
        /// The oracle test of the partial evaluator: at every world of a model that agrees
        /// with the invariants, the simplified formula has the truth value of the original.
        #[test]
        fn simplification_preserves_truth_where_the_invariants_hold(
            constants in prop::collection::vec(prop::option::of(any::<bool>()), ATOMS),
            worlds in prop::collection::vec(prop::collection::vec(any::<bool>(), ATOMS), 1..6),
            edges in prop::collection::vec((0usize..6, 0usize..6), 0..12),
            f in arb_formula(),
        ) {
            let mut vocab = Vocabulary::new();
            let agent = vocab.add_agent("a").unwrap();
            let atoms: Vec<AtomId> =
                (0..ATOMS).map(|k| vocab.add_atom(&format!("p{k}"), &[]).unwrap()).collect();
            let mut builder = ModelBuilder::new(Arc::new(vocab));
            let ids: Vec<_> = worlds
                .iter()
                .map(|bits| {
                    builder.add_world(atoms.iter().zip(bits).zip(&constants).filter_map(
                        |((&p, &bit), constant)| constant.unwrap_or(bit).then_some(p),
                    ))
                })
                .collect();
            for (from, to) in edges {
                if from < ids.len() && to < ids.len() {
                    builder.add_edge(agent, ids[from], ids[to]);
                }
            }
            builder.designate(ids[0]);
            let model = builder.build().unwrap();
            let simplified = invariants(&constants).simplify(&f);
            prop_assert_eq!(model.extension(&f).unwrap(), model.extension(&simplified).unwrap());
        }
    }
}
