//! Commutation pruning for breadth-first search: which pairs of the task's actions commute on
//! every state (decided once, from their event models), and the move pruning that skips, at a
//! state reached by `a`, every action `b` that comes before `a` in the task's order and
//! commutes with it.
//!
//! # When two actions commute
//!
//! For a model M and an event model A, M ⊗ A has the worlds (w, e) with M, w ⊨ pre(e), the
//! relation (w, e) R_i (v, f) iff w R_i v and e Q_i f, the valuation of w rewritten by the
//! postconditions of e (evaluated at w), and the designated worlds (w, e) with w and e both
//! designated. [`commute`] declares A and B commuting when all of this holds, checked on the
//! event models alone (conservatively: a pair it cannot show commuting it does not declare):
//!
//! 1. Every agent of both actions observes them through a fixed frame (an observability that
//!    depends on the state, [`Observability::Conditional`], is never declared commuting), and
//!    no precondition or postcondition of either contains a dynamic modality.
//! 2. The atoms A assigns and the atoms B assigns are disjoint.
//! 3. Every formula of B (its events' preconditions and postconditions) is *invariant under
//!    A*: no atom it reads is assigned by A, and every agent of a knowledge modality in it
//!    (individual, whether, everybody, common or distributed, a group's members all) is
//!    *blind* to A (below). And every formula of A is invariant under B.
//!
//! An agent i is *blind* to A when, for every event e of A, the disjunction of the
//! preconditions of the events i considers possible when e happens (Q_i(e)) is valid: a
//! bystander of a semi-private announcement (its "knows" and "doubts" events are complementary)
//! or of an action it does not notice (the nil event's precondition is ⊤), never one of a
//! sensing action whose events cover only the worlds where the sensor does not know yet (the
//! bystander learns that it did not). Validity is checked as a propositional tautology over
//! the atoms and the maximal modal subformulas as independent variables, a sufficient test.
//! Distributed knowledge of a group of two or more asks the same of the events all blind
//! agents consider possible together (*jointly blind*).
//!
//! **Lemma (invariance).** If φ is invariant under A, then for every model M and every world
//! (w, e) of M ⊗ A, φ holds at (w, e) iff it holds at w, plainly and strictly alike.
//!
//! *Proof.* The projection π(w, e) = w is a bounded morphism from M ⊗ A to M for the atoms and
//! agents of φ: the valuations agree on atoms A does not assign; (w, e) R_i (v, f) implies
//! w R_i v (forth); and if w R_i v, some f ∈ Q_i(e) has M, v ⊨ pre(f) (i is blind), so
//! (v, f) is a world and (w, e) R_i (v, f) (back). So π is a bounded morphism for each blind
//! agent's relation, hence for the union of a group's and its transitive closure (everybody,
//! common knowledge); for jointly blind agents f can be chosen in every member's Q_i(e) at
//! once, and π is one for the intersection too (distributed knowledge).
//! Bounded morphisms preserve truth of every formula over those atoms and modalities. The
//! strict (guarded) evaluation of [`KripkeModel::strict_extension`] adds, at a modality in a
//! positive position, that the agents' relations are serial at the world and that the content
//! holds at the world itself; seriality is preserved by forth and back, and the content is
//! handled by induction. ∎
//!
//! **Theorem (commutation).** If [`commute`]`(A, B)`, then for every model M, M ⊗ A ⊗ B and
//! M ⊗ B ⊗ A are isomorphic through (w, e, f) ↦ (w, f, e), designated worlds and outcomes (by
//! designated event pair) included; B is applicable at M ⊗ A (plainly or strictly) iff it is
//! at M, when A is applicable at M; and symmetrically.
//!
//! *Proof.* (w, e, f) is a world of M ⊗ A ⊗ B iff M, w ⊨ pre(e) and M ⊗ A, (w, e) ⊨ pre(f),
//! iff (by the lemma) M, w ⊨ pre(e) and M, w ⊨ pre(f), which is symmetric in A and B. The
//! relations are intersections of the old relation with the two frames, in either order. An
//! atom assigned by B gets post_B(f) evaluated at (w, e), that is (lemma) at w, as in the other
//! order; an atom assigned by A likewise; no atom is assigned by both; every other atom keeps
//! its value at w. Designated worlds are the triples of designated components in both
//! orders. Applicability of B is a condition on each designated world: some designated event
//! whose precondition holds there (strictly, in strict semantics); at (w, e) it holds iff
//! at w (lemma), and A applicable at M means every designated world w has some designated
//! (w, e). ∎
//!
//! Product update maps bisimilar models to bisimilar models, and the state space merges
//! states exactly when they are bisimilar, however they were built; so from a stored state q,
//! q·a·b and q·b·a are the same stored state (and its outcomes the same), whether q·a was
//! contracted in between or not.
//!
//! # Move pruning in breadth-first search
//!
//! **Rule.** At a state p met first as the successor of q by action a, with p stored as the
//! real successor itself (no symmetry relabelling: see below), breadth-first search skips every
//! action b < a (in the task's order) with `commute(a, b)`.
//!
//! **Theorem.** Breadth-first search with the rule meets the same new states, in the same
//! order and with the same parent links, as without it; so it returns the same plan (or the
//! same proof that there is none), with the same expansions and states and fewer
//! generations. Only a search a node limit stops may stop elsewhere: the limit counts
//! successors as they are computed.
//!
//! *Proof.* Breadth-first search dequeues states in the order it first met them and applies
//! actions in the task's order (the symmetric-actions filter of [`Symmetry`](super::Symmetry)
//! skips, at a state, an action whose result is the image of an earlier action's result under
//! a symmetry of the state; it depends on the state alone). It is enough to show that no edge
//! (p, b) by which the search *without* the rule first meets a state t is skipped by the rule:
//! the skipped edges then lead only to states already met, which changes nothing but the
//! count of generations, and by induction over the sequence of first meetings both searches
//! dequeue the same states in the same order and meet the same states by the same edges.
//!
//! So let (p, b) first meet t, let p have been first met from q by a, stored as q·a itself,
//! and suppose b < a and commute(a, b). B is applicable at q·a, hence at q (theorem), so q's
//! expansion applies b, or an earlier action b' < b whose result has the same representative
//! (the symmetric-actions filter), and meets r = the representative of q·b, σ_r(q·b), at that
//! point or earlier. q's expansion applies a after b' ≤ b < a, and p was new when it did, so r
//! was met before p (r ≠ p, for p was new at a), and is dequeued and expanded before p.
//! σ_r(a) is applicable at r (a is applicable at q·b, and σ_r is a symmetry of the task), and
//! its result is σ_r(q·b·a) ≅ σ_r(q·a·b), whose representative is t: r's expansion meets t,
//! or t was met before, both before p is expanded. So (p, b) does not first meet t: a
//! contradiction. ∎
//!
//! **Symmetry.** Under symmetry reduction a state p stored as σ(q·a) with σ not the identity
//! has its actions named in σ's frame; the comparison b < a would have to be made on
//! σ⁻¹(b), which costs a renaming per action. The rule is simply not applied at such a state
//! (skipping fewer edges keeps the theorem: its proof concerns the edges skipped, any
//! subset of those the rule allows).
//!
//! **Not for AO\***. AO* expands states of one shared graph, and the AND nodes of a state
//! serve every path that reaches it: an AND node skipped because of the first parent is lost
//! to every other parent, and a policy is not a path (after `a` the best policy may apply `b`
//! on one outcome only, where `b` first would not be as small). And orders that commute already
//! meet in one state under duplicate detection, so no pruning of this kind saves AO* an
//! expansion. What commutation can save AO* is the product updates of an expansion.
//!
//! # Successor lookup in AO\*
//!
//! **Rule.** When a state t was met as the result of an action a with one designated event at
//! a state q whose every action has been tried (t = q·a, recorded as t's *derivation*; any
//! such q and a will do, whichever path met t first), an action b with `commute(a, b)` is
//! not computed at t but looked up: if b was not applicable at q, it is not applicable at t;
//! if it was, with outcomes r_f (by designated event f) and whole result W, and a has been
//! tried at W and at every r_f, then b at t has the outcomes (f, r_f·a) and the whole result
//! W·a, read off the stored results. When any of these is not known, b is computed.
//!
//! **Theorem.** With the rule, every expansion hands the search exactly the results (the
//! same stored states, events and order) that computing them would: the search is the same,
//! with the same statistics, and only the product updates looked up are saved.
//!
//! *Proof.* a has one designated event, so t is the whole result of a at q, its designated
//! worlds all the (w, e) for designated w of q. If b is not applicable at q, it is not at
//! q·a (theorem above, a being applicable at q). If it is, b at t = q·a is isomorphic to a at
//! q·b, outcome by outcome: the designated worlds (w, e, f) of the outcome f are those
//! (w, f, e) of a's only outcome at q·b's outcome f, which is that outcome's whole result, so
//! b's outcomes at t are the f that occur at q, in the same order, and each is the state
//! r_f·a; the whole result is W·a likewise. The state space stores bisimilar states as one
//! state, so these are the stored ids that computing would intern. The derivation is a fact
//! about the states t and q, not about the path by which the search came to t, so the lookup
//! holds under duplicate detection, for every parent of t. ∎
//!
//! Under symmetry reduction the stored results are representatives in other frames, and
//! the lookup is off (`StateSpace::with_successor_lookup`).
//!
//! [`KripkeModel::strict_extension`]: del_core::KripkeModel::strict_extension
//! [`Observability::Conditional`]: del_core::Observability::Conditional

use del_core::{AgentId, EventId, EventModel, Formula, Frame, Observability};
use fixedbitset::FixedBitSet;

/// More distinct variables than this and the exhaustiveness test gives up (says "not
/// exhaustive"), so that it never costs more than 2^12 evaluations per set of events.
const MAX_VARIABLES: usize = 12;

/// Which pairs of a task's actions commute on every state ([`commute`]), as a matrix.
///
/// # Complexity
///
/// Building it costs one footprint per action (linear in its formulas, plus at most 2^12
/// evaluations of its preconditions) and one comparison of footprints per pair; a query is
/// one bit.
#[derive(Clone, Debug)]
pub struct Commutation {
    num_actions: usize,
    /// Bit `a * num_actions + b`: actions a and b commute.
    commuting: FixedBitSet,
    pairs: usize,
}

impl Commutation {
    /// The commuting pairs of `actions`, or `None` if no two commute.
    #[must_use]
    pub fn of<'a>(actions: impl IntoIterator<Item = &'a EventModel>) -> Option<Self> {
        let footprints: Vec<Footprint> = actions.into_iter().map(Footprint::of).collect();
        let n = footprints.len();
        let mut commuting = FixedBitSet::with_capacity(n * n);
        let mut pairs = 0;
        for a in 0..n {
            for b in a + 1..n {
                if footprints[a].commutes_with(&footprints[b]) {
                    commuting.insert(a * n + b);
                    commuting.insert(b * n + a);
                    pairs += 1;
                }
            }
        }
        (pairs > 0).then_some(Self {
            num_actions: n,
            commuting,
            pairs,
        })
    }

    /// Whether actions `a` and `b` commute (never an action with itself).
    #[must_use]
    pub fn commute(&self, a: usize, b: usize) -> bool {
        a != b && self.commuting.contains(a * self.num_actions + b)
    }

    /// The number of unordered commuting pairs.
    #[must_use]
    pub fn pairs(&self) -> usize {
        self.pairs
    }

    /// Whether move pruning skips `b` at a state first reached by `incoming`: `b` comes
    /// first and the two commute.
    #[must_use]
    pub fn skips(&self, incoming: usize, b: usize) -> bool {
        b < incoming && self.commute(incoming, b)
    }
}

/// What the successor lookup found for an action at a state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Looked {
    /// The action is not applicable there.
    NotApplicable,
    /// Its results: the whole result and the outcomes by designated event, as stored ids.
    Applied {
        whole: usize,
        outcomes: Vec<(EventId, usize)>,
    },
}

/// AO*'s successor lookup (see the [module](self)): the results of every state whose every
/// action was tried, and a derivation of each state by an action with one designated event.
///
/// # Complexity
///
/// A lookup is two binary searches per outcome over a state's applicable actions; the
/// table keeps three words per applicable action and one per outcome of every state
/// recorded.
#[derive(Debug)]
pub(super) struct Successors {
    commutation: Commutation,
    /// Whether each action has exactly one designated event.
    single: FixedBitSet,
    /// A state q and an action a with one designated event such that the state is q·a.
    derived: Vec<Option<(u32, u32)>>,
    /// The span in `applied` of each state whose every action was tried.
    recorded: Vec<Option<(u32, u32)>>,
    /// (action, whole result, span of its outcomes in `outcomes`), by state, in action order.
    applied: Vec<(u32, u32, u32, u32)>,
    outcomes: Vec<(EventId, u32)>,
    /// Where the state being recorded starts in `applied`.
    start: usize,
}

impl Successors {
    /// The lookup for `actions`, or `None` if no two of them commute.
    pub(super) fn of<'a>(actions: impl IntoIterator<Item = &'a EventModel>) -> Option<Self> {
        let actions: Vec<&EventModel> = actions.into_iter().collect();
        let commutation = Commutation::of(actions.iter().copied())?;
        let mut single = FixedBitSet::with_capacity(actions.len());
        for (k, action) in actions.iter().enumerate() {
            single.set(k, action.designated().len() == 1);
        }
        Some(Self {
            commutation,
            single,
            derived: Vec::new(),
            recorded: Vec::new(),
            applied: Vec::new(),
            outcomes: Vec::new(),
            start: 0,
        })
    }

    /// Starts recording the results of `state`, every action of which is being tried.
    pub(super) fn begin(&mut self, _state: usize) {
        self.start = self.applied.len();
    }

    /// Records that `action` at `state` has the whole result `whole` and `outcomes`.
    pub(super) fn push(
        &mut self,
        state: usize,
        action: usize,
        whole: usize,
        outcomes: &[(EventId, usize)],
    ) {
        let first = self.outcomes.len();
        self.outcomes
            .extend(outcomes.iter().map(|&(event, id)| (event, id as u32)));
        self.applied.push((
            action as u32,
            whole as u32,
            first as u32,
            self.outcomes.len() as u32,
        ));
        if self.single.contains(action) && whole != state {
            if self.derived.len() <= whole {
                self.derived.resize(whole + 1, None);
            }
            self.derived[whole].get_or_insert((state as u32, action as u32));
        }
    }

    /// Ends the record of `state`: its results are complete.
    pub(super) fn finish(&mut self, state: usize) {
        if self.recorded.len() <= state {
            self.recorded.resize(state + 1, None);
        }
        self.recorded[state] = Some((self.start as u32, self.applied.len() as u32));
    }

    /// The recorded results of `action` at `state`: `None` if `state` is not recorded,
    /// `Some(None)` if the action is not applicable there.
    fn results(&self, state: usize, action: usize) -> Option<Option<(u32, u32, u32)>> {
        let (start, end) = (*self.recorded.get(state)?)?;
        let entries = &self.applied[start as usize..end as usize];
        Some(
            entries
                .binary_search_by_key(&(action as u32), |e| e.0)
                .ok()
                .map(|i| (entries[i].1, entries[i].2, entries[i].3)),
        )
    }

    /// The whole result of `action` (one designated event) at `state`, if recorded.
    fn after(&self, state: usize, action: usize) -> Option<usize> {
        let (whole, _, _) = self.results(state, action)??;
        Some(whole as usize)
    }

    /// The results of `b` at `state` by the rule of the [module](self), or `None` when they
    /// must be computed.
    pub(super) fn look_up(&self, state: usize, b: usize) -> Option<Looked> {
        let (q, a) = (*self.derived.get(state)?)?;
        let (q, a) = (q as usize, a as usize);
        if !self.commutation.commute(a, b) {
            return None;
        }
        let Some((whole, first, end)) = self.results(q, b)? else {
            return Some(Looked::NotApplicable);
        };
        let whole = self.after(whole as usize, a)?;
        let outcomes = self.outcomes[first as usize..end as usize]
            .iter()
            .map(|&(event, r)| Some((event, self.after(r as usize, a)?)))
            .collect::<Option<Vec<_>>>()?;
        Some(Looked::Applied { whole, outcomes })
    }
}

/// Whether `a` and `b` commute on every state (the conditions of the [module](self)); `false`
/// whenever that cannot be shown from the event models alone.
#[must_use]
pub fn commute(a: &EventModel, b: &EventModel) -> bool {
    Footprint::of(a).commutes_with(&Footprint::of(b))
}

/// What [`commute`] needs to know of one action (or of one formula: what it reads).
#[derive(Debug)]
pub(super) struct Footprint {
    /// Fixed frames only, and no dynamic modality in any formula.
    plain: bool,
    /// The atoms some postcondition assigns.
    writes: FixedBitSet,
    /// The atoms the preconditions and postconditions read.
    reads: FixedBitSet,
    /// The agents of the knowledge modalities of the preconditions and postconditions.
    knowers: FixedBitSet,
    /// The agents blind to the action: whichever event happens, the preconditions of the
    /// events they consider possible cover every world.
    blind: FixedBitSet,
    /// The same holds of the events every blind agent considers possible together (what
    /// distributed knowledge of a group of them needs).
    jointly_blind: bool,
    /// A formula has distributed knowledge of a group of two or more.
    distributed: bool,
}

impl Footprint {
    fn empty(atoms: usize, agents: usize) -> Self {
        Footprint {
            plain: true,
            writes: FixedBitSet::with_capacity(atoms),
            reads: FixedBitSet::with_capacity(atoms),
            knowers: FixedBitSet::with_capacity(agents),
            blind: FixedBitSet::with_capacity(agents),
            jointly_blind: false,
            distributed: false,
        }
    }

    /// What `formula` reads: its atoms and knowers.
    pub(super) fn of_formula(formula: &Formula, atoms: usize, agents: usize) -> Self {
        let mut footprint = Footprint::empty(atoms, agents);
        footprint.read(formula, agents);
        footprint
    }

    /// Whether the action of footprint `self` may change the truth of the formula that
    /// `formula` read, at some world: `false` only when the formula is invariant under it
    /// (the lemma of the [module](self)).
    pub(super) fn touches(&self, formula: &Footprint) -> bool {
        !(formula.plain && self.plain && formula.invariant_under(self))
    }

    pub(super) fn of(action: &EventModel) -> Self {
        let vocab = action.vocab();
        let mut footprint = Footprint::empty(vocab.num_atoms(), vocab.num_agents());
        for e in action.event_ids() {
            let event = action.event(e);
            footprint.read(event.precondition(), vocab.num_agents());
            for (atom, value) in event.postconditions() {
                footprint.writes.insert(atom.index());
                footprint.read(value, vocab.num_agents());
            }
        }
        let mut frames: Vec<(AgentId, &Frame)> = Vec::new();
        for agent in vocab.agents() {
            match action.observability(agent) {
                Observability::Fixed(_) => {
                    if let Some(frame) = action.fixed_frame(agent) {
                        frames.push((agent, frame));
                    }
                }
                Observability::Conditional(_) => footprint.plain = false,
            }
        }
        if !footprint.plain {
            return footprint;
        }
        // An agent is blind when, whichever event happens, the events it considers possible
        // cover every world: the back condition of the lemma.
        let covers = |successors: &mut dyn Iterator<Item = EventId>| {
            let pres: Vec<&Formula> = successors.map(|f| action.event(f).precondition()).collect();
            exhaustive(&pres)
        };
        let mut blind: Vec<&Frame> = Vec::new();
        for (agent, frame) in frames {
            if action
                .event_ids()
                .all(|e| covers(&mut frame.successors(e).iter().copied()))
            {
                footprint.blind.insert(agent.index());
                blind.push(frame);
            }
        }
        // Distributed knowledge of blind agents needs one event for all of them at once.
        footprint.jointly_blind = action.event_ids().all(|e| {
            covers(
                &mut action
                    .event_ids()
                    .filter(|&f| blind.iter().all(|frame| frame.has_edge(e, f))),
            )
        });
        footprint
    }

    /// Adds the atoms and the knowing agents of `formula`.
    fn read(&mut self, formula: &Formula, num_agents: usize) {
        let mut knows = |agents: &mut dyn Iterator<Item = AgentId>| {
            for agent in agents {
                self.knowers.insert(agent.index());
            }
        };
        match formula {
            Formula::True | Formula::False => {}
            Formula::Atom(atom) => self.reads.insert(atom.index()),
            Formula::Not(f) => self.read(f, num_agents),
            Formula::And(fs) | Formula::Or(fs) | Formula::OneOf(fs) => {
                for f in fs {
                    self.read(f, num_agents);
                }
            }
            Formula::Implies(f, g) | Formula::Iff(f, g) => {
                self.read(f, num_agents);
                self.read(g, num_agents);
            }
            Formula::Knows(agent, f) | Formula::KnowsWhether(agent, f) => {
                knows(&mut std::iter::once(*agent));
                self.read(f, num_agents);
            }
            Formula::Everybody(group, f) | Formula::Common(group, f) => {
                knows(&mut group.members(num_agents).into_iter());
                self.read(f, num_agents);
            }
            Formula::Distributed(group, f) => {
                let members = group.members(num_agents);
                self.distributed |= members.len() > 1;
                knows(&mut members.into_iter());
                self.read(f, num_agents);
            }
            Formula::After { .. } | Formula::Announce(..) => self.plain = false,
        }
    }

    /// Whether every formula of `self` is invariant under `other`.
    fn invariant_under(&self, other: &Footprint) -> bool {
        self.reads.is_disjoint(&other.writes)
            && self.knowers.is_subset(&other.blind)
            && (!self.distributed || other.jointly_blind)
    }

    fn commutes_with(&self, other: &Footprint) -> bool {
        self.plain
            && other.plain
            && self.writes.is_disjoint(&other.writes)
            && self.invariant_under(other)
            && other.invariant_under(self)
    }
}

/// Whether the disjunction of `preconditions` is a propositional tautology over their atoms
/// and maximal modal subformulas (a sufficient test of validity).
fn exhaustive(preconditions: &[&Formula]) -> bool {
    let mut variables: Vec<&Formula> = Vec::new();
    for precondition in preconditions {
        if !collect_variables(precondition, &mut variables) {
            return false;
        }
    }
    (0u32..1 << variables.len()).all(|row| {
        preconditions
            .iter()
            .any(|p| evaluate(p, &variables, row).unwrap_or(false))
    })
}

/// Adds the variables of `formula` (atoms, and modal subformulas whole) to `variables`;
/// `false` once there are more than [`MAX_VARIABLES`].
fn collect_variables<'f>(formula: &'f Formula, variables: &mut Vec<&'f Formula>) -> bool {
    match formula {
        Formula::True | Formula::False => true,
        Formula::Not(f) => collect_variables(f, variables),
        Formula::And(fs) | Formula::Or(fs) | Formula::OneOf(fs) => {
            fs.iter().all(|f| collect_variables(f, variables))
        }
        Formula::Implies(f, g) | Formula::Iff(f, g) => {
            collect_variables(f, variables) && collect_variables(g, variables)
        }
        _ => {
            if !variables.contains(&formula) {
                variables.push(formula);
            }
            variables.len() <= MAX_VARIABLES
        }
    }
}

/// `formula` under the assignment `row` (bit k: variable k is true); `None` for a variable
/// not in `variables` (never, after [`collect_variables`]).
fn evaluate(formula: &Formula, variables: &[&Formula], row: u32) -> Option<bool> {
    let all = |fs: &[Formula]| -> Option<Vec<bool>> {
        fs.iter().map(|f| evaluate(f, variables, row)).collect()
    };
    Some(match formula {
        Formula::True => true,
        Formula::False => false,
        Formula::Not(f) => !evaluate(f, variables, row)?,
        Formula::And(fs) => all(fs)?.into_iter().all(|v| v),
        Formula::Or(fs) => all(fs)?.into_iter().any(|v| v),
        Formula::OneOf(fs) => all(fs)?.into_iter().filter(|&v| v).count() == 1,
        Formula::Implies(f, g) => !evaluate(f, variables, row)? || evaluate(g, variables, row)?,
        Formula::Iff(f, g) => evaluate(f, variables, row)? == evaluate(g, variables, row)?,
        _ => {
            let k = variables.iter().position(|v| *v == formula)?;
            row & (1 << k) != 0
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use del_core::action_type::{ActionKind, ActionType, Observer, ObserverRule, Visibility};
    use del_core::{AtomId, Event, Vocabulary};
    use std::sync::Arc;

    fn vocab() -> Arc<Vocabulary> {
        Arc::new(Vocabulary::with_names(["a", "b", "c", "d"], ["p", "q", "r"]).unwrap())
    }

    fn agent(k: usize) -> AgentId {
        AgentId::new(k)
    }

    fn atom(k: usize) -> Formula {
        Formula::atom(AtomId::new(k))
    }

    /// A semi-private announcement by `speaker` to `hearer` that the speaker knows atom `k`;
    /// the others see that it happened.
    fn share(speaker: usize, hearer: usize, k: usize) -> EventModel {
        let kind = ActionType::new(Visibility::SemiPrivate, ActionKind::Announcement);
        let knows = Formula::knows(agent(speaker), atom(k));
        let events = vec![
            Event::epistemic("knows", knows.clone()),
            Event::epistemic("doubts", Formula::not(knows)),
        ];
        kind.build(
            &format!("share-{speaker}-{hearer}-{k}"),
            vocab(),
            events,
            &observers(&[speaker, hearer]),
            None,
        )
        .unwrap()
    }

    /// The four agents' observers: `fully` observe fully, the others partially (they see
    /// that the action happened, not how).
    fn observers(fully: &[usize]) -> Vec<(AgentId, ObserverRule)> {
        (0..4)
            .map(|a| {
                let rule = if fully.contains(&a) {
                    Observer::Fully
                } else {
                    Observer::Partially
                };
                (agent(a), rule.into())
            })
            .collect()
    }

    /// A semi-private sensing of atom `k` by `agent`, allowed while it does not know whether.
    fn survey(who: usize, k: usize) -> EventModel {
        let kind = ActionType::new(Visibility::SemiPrivate, ActionKind::Sensing);
        let pre = Formula::not(Formula::knows_whether(agent(who), atom(k)));
        let events = vec![
            Event::epistemic("pos", Formula::and([pre.clone(), atom(k)])),
            Event::epistemic("neg", Formula::and([pre, Formula::not(atom(k))])),
        ];
        kind.build(
            &format!("survey-{who}-{k}"),
            vocab(),
            events,
            &observers(&[who]),
            None,
        )
        .unwrap()
    }

    #[test]
    fn shares_to_one_hearer_by_two_speakers_commute() {
        // The pass-through's third branch: two scouts tell the carrier what they found.
        assert!(commute(&share(0, 2, 0), &share(1, 2, 1)));
        // One speaker twice: its own knowledge is what both announce, and it observes both.
        assert!(!commute(&share(0, 2, 0), &share(0, 2, 1)));
        // The first hearer speaks next: what it knows is what the first changed.
        assert!(!commute(&share(0, 1, 0), &share(1, 2, 0)));
    }

    #[test]
    fn a_sensing_with_an_epistemic_precondition_commutes_with_no_announcement() {
        // Its events cover only the worlds where the surveyor does not know yet, so every
        // bystander learns that it did not: nobody is blind to it.
        assert!(!exhaustive(&[
            survey(0, 0).event(del_core::EventId::new(0)).precondition(),
            survey(0, 0).event(del_core::EventId::new(1)).precondition(),
        ]));
        assert!(!commute(&survey(0, 0), &share(1, 2, 1)));
        assert!(!commute(&survey(0, 0), &survey(1, 1)));
    }

    #[test]
    fn ontic_actions_on_disjoint_atoms_with_literal_preconditions_commute() {
        let kind = ActionType::new(Visibility::Public, ActionKind::Ontic);
        let set = |name: &str, pre: Formula, k: usize| {
            let observers: Vec<(AgentId, ObserverRule)> =
                (0..4).map(|a| (agent(a), Observer::Fully.into())).collect();
            let events = vec![Event::new("e", pre, vec![(AtomId::new(k), Formula::True)])];
            kind.build(name, vocab(), events, &observers, None).unwrap()
        };
        assert!(commute(&set("p", atom(2), 0), &set("q", Formula::True, 1)));
        // One reads what the other writes.
        assert!(!commute(&set("p", atom(1), 0), &set("q", Formula::True, 1)));
        // Both write one atom.
        assert!(!commute(
            &set("p", atom(2), 0),
            &set("p2", Formula::True, 0)
        ));
        // A public action is seen by everyone, so nobody's knowledge is blind to it.
        assert!(!commute(&set("p", atom(2), 0), &share(0, 1, 2)));
    }

    #[test]
    fn the_matrix_is_symmetric_and_skips_only_earlier_actions() {
        let actions = [share(0, 2, 0), share(1, 2, 1), survey(0, 0)];
        let commutation = Commutation::of(actions.iter()).expect("one commuting pair");
        assert_eq!(commutation.pairs(), 1);
        assert!(commutation.commute(0, 1) && commutation.commute(1, 0));
        assert!(!commutation.commute(0, 0) && !commutation.commute(0, 2));
        assert!(commutation.skips(1, 0) && !commutation.skips(0, 1));
    }

    #[test]
    fn exhaustiveness_is_a_tautology_over_opaque_modalities() {
        let k = Formula::knows(agent(0), atom(0));
        assert!(exhaustive(&[&k, &Formula::not(k.clone())]));
        assert!(exhaustive(&[&Formula::or([
            atom(1),
            Formula::not(atom(1))
        ])]));
        assert!(!exhaustive(&[&k, &atom(0)]));
        assert!(exhaustive(&[&Formula::True]));
        assert!(!exhaustive(&[]));
    }
}
