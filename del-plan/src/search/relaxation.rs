//! A cheap relaxation that proves a goal out of reach before any search: which designated
//! worlds of the initial state no sequence of the task's events can ever tell apart, and
//! which atoms can ever change at each of them.
//!
//! # The relaxation
//!
//! Every designated world of a reachable state *descends* from a designated world of the
//! initial state (its *origin*) through designated events, and keeps its origin's value of
//! every *static* atom (one no postcondition assigns). The relaxation forgets everything
//! about a state but, for each origin `i`, the values its descendants' other atoms may have
//! (`R[i]`, a set of possible values per atom). A formula is evaluated three-valued at an
//! origin: static atoms are known, the other atoms may take the values `R[i]` allows, and a
//! knowledge modality may be true or false, except that in strict semantics one in a positive
//! position can be true only if its content can (strict semantics demands the truth axiom
//! where knowledge is used: K_a ψ holds at w on true knowledge only if ψ holds at w). So
//! "possibly true" over-approximates truth at every descendant.
//!
//! Two origins `i`, `j` are *separable* if some action that could be applicable at a state
//! holding descendants of both (some designated event possibly holds strictly at each) has
//! designated events `e ≠ f` with `e` possibly firing at `i` and `f` at `j` (plainly: the
//! product keeps a pair (w, e) whenever e's precondition holds at w). The *companions* of `i`
//! are the origins not separable from it. An action is *usable* at `i` when some designated
//! event possibly holds strictly at every companion of `i`, and `R[i]` is closed under the
//! postconditions of the designated events of usable actions that possibly fire at `i`. All of
//! this is computed as one least fixed point (more possible values make more events possible,
//! which separates more origins, leaves fewer companions and makes more actions usable: every
//! step only grows).
//!
//! # Soundness
//!
//! Claim: in every state a policy (or, for a sequential plan, a sequence) can reach, every
//! designated world `x` with origin `i` has its atoms among `R[i]`, and the state also holds a
//! descendant of every companion of `i`. By induction on the path. Initially both hold. Let
//! action E be applicable (strictly, in strict semantics) at a state S that satisfies the
//! claim, and let `x'` be a designated world of the next state made from `x` by a designated
//! event `e`. At each companion `j` of `i`, S holds a descendant where some designated event
//! holds strictly, which the three-valued evaluation over `R[j]` admits: E is usable at `i`,
//! `e` possibly fires at `i`, and so `x'`'s new values are in `R[i]`. A descendant `y` of a
//! companion `j` fires some designated event `f` (E is applicable); were `f ≠ e` (or could
//! `y` fire any event but `e`), `i` and `j` would be separable; so `y` fires `e` alone, and
//! `(y, e)` is in the outcome of `e` with `x'`. A sequential plan keeps every outcome in one
//! state, so there every origin is a companion of every other (separability is still what
//! the bound pairs below need: the same event at both).
//!
//! Every designated world has a descendant in some outcome of an applicable action, so every
//! policy has a leaf holding a descendant of any origin `i`, and the goal must hold (strictly)
//! at it and at the descendants of `i`'s companions there. If the goal is not possibly true at
//! some companion of `i`, no policy exists. Contraction merges only bisimilar worlds, which
//! agree on every atom, so it changes none of this.
//!
//! Knowledge that no sequence of events can give an agent. If agent `a` relates origin `i` to a
//! companion `j` in the initial state, and every designated event that a usable action can
//! fire at `i` is one `a` considers possible when it happens (in every frame `a` may observe
//! it through), then `a` relates the descendants of `i` and `j` in every state (they go
//! through the same events, and product update relates (x, e) to (y, e) when x relates to y
//! and e to itself). So K_a ψ can hold at a descendant of `i` only if ψ can hold at `j`'s,
//! in any semantics, and the same for every member of E_G, C_G and, through the joint
//! relation, D_G. These *bound* pairs only shrink as the fixed point grows.
//!
//! The report's pass-through with two bays no scout covers is the case in point: at the two
//! worlds where those bays are open every survey of a covered bay reads shut, so they are
//! never told apart, and `cross(c, t)` needs open(t) at both (strictly, the carrier's
//! knowledge must be true), which no `t` gives; `delivered` stays false.
//!
//! # Complexity
//!
//! Each round evaluates every designated event's precondition at every origin and compares
//! each action's possible events at every pair of origins: O(|E| · |D| · |φ| + |A| · |D|²)
//! for |D| designated worlds, within a bounded number of formula nodes: past
//! [`WORK_LIMIT`] the relaxation gives up and proves nothing.

use super::Semantics;
use del_core::{AgentId, EventModel, Formula, KripkeModel, Observability, WorldId};

/// The most formula nodes the relaxation evaluates before it gives up (a few tenths of a
/// second): it is a quick test before a search, never a search of its own.
pub const WORK_LIMIT: usize = 50_000_000;

/// Above this many designated worlds the pairs are not compared, and every origin is taken
/// as separable from every other (which only weakens the relaxation).
const MAX_PAIRED_WORLDS: usize = 512;

/// A proof that no plan reaches the goal: in every plan a state holding a descendant of
/// `world` (a designated world of the initial state) also holds one of `companion`, where
/// the goal can never hold.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct RelaxedDeadEnd {
    /// A designated world of the initial state.
    pub world: WorldId,
    /// The designated worlds of the initial state never told apart from `world` (itself
    /// included).
    pub companions: Vec<WorldId>,
    /// The companion at whose descendants the goal can never hold.
    pub blocked: WorldId,
}

/// Whether the relaxation proves `goal` out of reach from `initial` with `actions` under
/// `semantics`, for conditional plans (outcomes split) or, with `conditional` false, for
/// sequential ones (every outcome kept in one state). `None` says nothing either way.
#[must_use]
pub fn relaxed_dead_end<'a>(
    initial: &KripkeModel,
    actions: impl IntoIterator<Item = &'a EventModel>,
    goal: &Formula,
    semantics: Semantics,
    conditional: bool,
) -> Option<RelaxedDeadEnd> {
    let actions: Vec<&EventModel> = actions.into_iter().collect();
    let mut relaxation = Relaxation::new(initial, &actions, semantics, conditional);
    relaxation.fixed_point()?;
    relaxation.verdict(goal)
}

/// What a three-valued evaluation says a formula may be at an origin.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
struct Possible {
    truth: bool,
    falsity: bool,
}

const UNKNOWN: Possible = Possible {
    truth: true,
    falsity: true,
};

impl Possible {
    fn known(value: bool) -> Self {
        Self {
            truth: value,
            falsity: !value,
        }
    }

    fn not(self) -> Self {
        Self {
            truth: self.falsity,
            falsity: self.truth,
        }
    }
}

struct Relaxation<'a> {
    initial: &'a KripkeModel,
    actions: &'a [&'a EventModel],
    strict: bool,
    conditional: bool,
    /// The designated worlds of the initial state.
    origins: Vec<WorldId>,
    /// Whether some postcondition assigns each atom.
    assigned: Vec<bool>,
    /// `R`: for each origin and atom, whether the atom may be true, and false, at its
    /// descendants (read for assigned atoms only).
    may_be_true: Vec<Vec<bool>>,
    may_be_false: Vec<Vec<bool>>,
    /// For each pair of origins (row-major), whether they are separable.
    separable: Vec<bool>,
    /// For each agent and origin, the origins whose descendants the agent relates to the
    /// origin's in every state (the bound pairs); recomputed each round, only shrinking.
    bound: Vec<Vec<Vec<usize>>>,
    /// Formula nodes evaluated so far.
    work: usize,
}

/// Per action and origin: the designated events that possibly fire (plainly), and whether
/// some designated event possibly holds strictly.
struct Events {
    firing: Vec<Vec<u64>>,
    strictly: Vec<Vec<bool>>,
}

impl<'a> Relaxation<'a> {
    fn new(
        initial: &'a KripkeModel,
        actions: &'a [&'a EventModel],
        semantics: Semantics,
        conditional: bool,
    ) -> Self {
        let num_atoms = initial.vocab().num_atoms();
        let mut assigned = vec![false; num_atoms];
        for action in actions {
            for e in action.event_ids() {
                for (p, phi) in action.event(e).postconditions() {
                    if *phi != Formula::Atom(*p) {
                        assigned[p.index()] = true;
                    }
                }
            }
        }
        let origins: Vec<WorldId> = initial.designated().iter().collect();
        let value = |w: WorldId, positive: bool| -> Vec<bool> {
            initial
                .vocab()
                .atoms()
                .map(|p| initial.holds_atom(w, p) == positive)
                .collect()
        };
        let n = origins.len();
        // Too many origins to compare: all separable, which is sound and merely weaker.
        let all_separable = n > MAX_PAIRED_WORLDS;
        let pairs_compared = !all_separable;
        // Before the first round every related pair is bound: the rounds only remove pairs.
        let bound = initial
            .vocab()
            .agents()
            .map(|a| {
                origins
                    .iter()
                    .map(|&w| {
                        origins
                            .iter()
                            .enumerate()
                            .filter(|&(_, &v)| {
                                pairs_compared && initial.successors(a, w).binary_search(&v).is_ok()
                            })
                            .map(|(j, _)| j)
                            .collect()
                    })
                    .collect()
            })
            .collect();
        Self {
            initial,
            actions,
            bound,
            strict: semantics == Semantics::Strict,
            conditional,
            may_be_true: origins.iter().map(|&w| value(w, true)).collect(),
            may_be_false: origins.iter().map(|&w| value(w, false)).collect(),
            separable: if all_separable {
                Vec::new()
            } else {
                vec![false; n * n]
            },
            origins,
            assigned,
            work: 0,
        }
    }

    /// Whether some action may fire different designated events at descendants of origins
    /// `i` and `j` in one state (always, where the pairs are not compared).
    fn separable(&self, i: usize, j: usize) -> bool {
        if i == j {
            return false;
        }
        self.separable
            .get(i * self.origins.len() + j)
            .copied()
            .unwrap_or(true)
    }

    /// The origins whose descendants are in every state that holds one of origin `i`'s
    /// (itself included): those never told apart from it, or, for sequential plans, every
    /// origin.
    fn companions(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.origins.len()).filter(move |&j| !self.conditional || !self.separable(i, j))
    }

    /// Grows `R` and the separable pairs to their least fixed point, or `None` past the
    /// work limit.
    fn fixed_point(&mut self) -> Option<()> {
        loop {
            let events = self.events()?;
            let mut changed = self.separate(&events);
            changed |= self.unbind(&events);
            for i in 0..self.origins.len() {
                changed |= self.close_atoms(i, &events)?;
            }
            if !changed {
                return Some(());
            }
        }
    }

    fn events(&mut self) -> Option<Events> {
        let n = self.origins.len();
        let mut firing = Vec::with_capacity(self.actions.len());
        let mut strictly = Vec::with_capacity(self.actions.len());
        for &action in self.actions {
            let mut fires = vec![0u64; n * action.num_events().div_ceil(64)];
            let words = action.num_events().div_ceil(64);
            let mut holds = vec![false; n];
            for e in action.designated().iter() {
                let pre = action.event(e).precondition();
                for i in 0..n {
                    if self.eval(pre, i, true, false).truth {
                        fires[i * words + e.index() / 64] |= 1 << (e.index() % 64);
                        if !holds[i] && (!self.strict || self.eval(pre, i, true, true).truth) {
                            holds[i] = true;
                        }
                    }
                }
                if self.work > WORK_LIMIT {
                    return None;
                }
            }
            firing.push(fires);
            strictly.push(holds);
        }
        Some(Events { firing, strictly })
    }

    /// Marks the pairs of origins that some action can tell apart; returns whether any was
    /// new.
    fn separate(&mut self, events: &Events) -> bool {
        if self.separable.is_empty() {
            return false;
        }
        let n = self.origins.len();
        let mut changed = false;
        for (k, action) in self.actions.iter().enumerate() {
            let words = action.num_events().div_ceil(64);
            let fires = |i: usize| &events.firing[k][i * words..(i + 1) * words];
            for i in 0..n {
                if !events.strictly[k][i] {
                    continue;
                }
                for j in i + 1..n {
                    if self.separable[i * n + j] || !events.strictly[k][j] {
                        continue;
                    }
                    // Both fire some event (they hold one strictly); separable unless the
                    // events possible at either are one and the same.
                    let count: u32 = fires(i)
                        .iter()
                        .zip(fires(j))
                        .map(|(a, b)| (a | b).count_ones())
                        .sum();
                    if count >= 2 {
                        self.separable[i * n + j] = true;
                        self.separable[j * n + i] = true;
                        changed = true;
                    }
                }
            }
        }
        changed
    }

    /// Removes the bound pairs that no longer hold: a pair some action may tell apart (fire
    /// different events at, even where a sequence keeps both in one state), or one
    /// whose agent may fail to consider possible an event that a usable action can fire at
    /// the origin. Returns whether any was removed.
    fn unbind(&mut self, events: &Events) -> bool {
        let n = self.origins.len();
        let mut changed = false;
        for a in 0..self.bound.len() {
            let agent = AgentId::new(a);
            for i in 0..n {
                if self.bound[a][i].is_empty() {
                    continue;
                }
                let companions: Vec<usize> = self.companions(i).collect();
                let usable = |k: usize| companions.iter().all(|&j| events.strictly[k][j]);
                let blind = self.actions.iter().enumerate().any(|(k, action)| {
                    let words = action.num_events().div_ceil(64);
                    let fires = &events.firing[k][i * words..(i + 1) * words];
                    usable(k)
                        && action.designated().iter().any(|e| {
                            fires[e.index() / 64] & (1 << (e.index() % 64)) != 0
                                && !sees_itself(action, agent, e)
                        })
                });
                let before = self.bound[a][i].len();
                if blind {
                    self.bound[a][i].clear();
                } else {
                    let separable = |j: usize| self.separable(i, j);
                    let kept: Vec<usize> = self.bound[a][i]
                        .iter()
                        .copied()
                        .filter(|&j| !separable(j))
                        .collect();
                    self.bound[a][i] = kept;
                }
                changed |= self.bound[a][i].len() != before;
            }
        }
        changed
    }

    /// The origins bound to origin `i` for each of `agents` (for `joint`, those bound for
    /// all of them together): where what they know at `i`'s descendants must hold too.
    fn bound_origins(&self, agents: &[AgentId], joint: bool, i: usize) -> Vec<usize> {
        let mut targets: Vec<usize> = Vec::new();
        if joint {
            if let Some((first, rest)) = agents.split_first() {
                targets = self.bound[first.index()][i]
                    .iter()
                    .copied()
                    .filter(|j| rest.iter().all(|b| self.bound[b.index()][i].contains(j)))
                    .collect();
            }
        } else {
            for a in agents {
                targets.extend_from_slice(&self.bound[a.index()][i]);
            }
            targets.sort_unstable();
            targets.dedup();
        }
        targets
    }

    /// Closes `R[i]` under the usable actions' events that possibly fire at origin `i`;
    /// returns whether it grew, or `None` past the work limit.
    fn close_atoms(&mut self, i: usize, events: &Events) -> Option<bool> {
        let companions: Vec<usize> = self.companions(i).collect();
        let mut changed = false;
        for (k, &action) in self.actions.iter().enumerate() {
            if !companions.iter().all(|&j| events.strictly[k][j]) {
                continue;
            }
            let words = action.num_events().div_ceil(64);
            let fires = &events.firing[k][i * words..(i + 1) * words];
            for e in action.designated().iter() {
                if fires[e.index() / 64] & (1 << (e.index() % 64)) == 0 {
                    continue;
                }
                for (p, phi) in action.event(e).postconditions() {
                    let value = self.eval(phi, i, true, false);
                    let p = p.index();
                    if value.truth && !self.may_be_true[i][p] {
                        self.may_be_true[i][p] = true;
                        changed = true;
                    }
                    if value.falsity && !self.may_be_false[i][p] {
                        self.may_be_false[i][p] = true;
                        changed = true;
                    }
                }
            }
            if self.work > WORK_LIMIT {
                return None;
            }
        }
        Some(changed)
    }

    /// The proof, if the goal is not possibly true (strictly, in strict semantics) at some
    /// companion of some origin.
    fn verdict(&mut self, goal: &Formula) -> Option<RelaxedDeadEnd> {
        for i in 0..self.origins.len() {
            let companions: Vec<usize> = self.companions(i).collect();
            for &j in &companions {
                if !self.eval(goal, j, true, self.strict).truth {
                    return Some(RelaxedDeadEnd {
                        world: self.origins[i],
                        companions: companions.iter().map(|&c| self.origins[c]).collect(),
                        blocked: self.origins[j],
                    });
                }
            }
        }
        None
    }

    /// What `formula` may be at the descendants of origin `i`, in a `positive` position, with
    /// knowledge guarded by the truth axiom if `strict` (as strict semantics reads
    /// preconditions and goals) or plain (as product update keeps events).
    fn eval(&mut self, formula: &Formula, i: usize, positive: bool, strict: bool) -> Possible {
        self.work += 1;
        match formula {
            Formula::True => Possible::known(true),
            Formula::False => Possible::known(false),
            Formula::Atom(p) => {
                if self.assigned[p.index()] {
                    Possible {
                        truth: self.may_be_true[i][p.index()],
                        falsity: self.may_be_false[i][p.index()],
                    }
                } else {
                    Possible::known(self.initial.holds_atom(self.origins[i], *p))
                }
            }
            Formula::Not(f) => self.eval(f, i, !positive, strict).not(),
            Formula::And(fs) => {
                let mut out = Possible::known(true);
                for f in fs {
                    let v = self.eval(f, i, positive, strict);
                    out.truth &= v.truth;
                    out.falsity |= v.falsity;
                }
                out
            }
            Formula::Or(fs) => {
                let mut out = Possible::known(false);
                for f in fs {
                    let v = self.eval(f, i, positive, strict);
                    out.truth |= v.truth;
                    out.falsity &= v.falsity;
                }
                out
            }
            Formula::Implies(a, b) => {
                let a = self.eval(a, i, !positive, strict).not();
                let b = self.eval(b, i, positive, strict);
                Possible {
                    truth: a.truth || b.truth,
                    falsity: a.falsity && b.falsity,
                }
            }
            Formula::Iff(a, b) => {
                // (¬a ∨ b) ∧ (¬b ∨ a), each side read in its own polarity.
                let (a_neg, a_pos) = (
                    self.eval(a, i, !positive, strict).not(),
                    self.eval(a, i, positive, strict),
                );
                let (b_neg, b_pos) = (
                    self.eval(b, i, !positive, strict).not(),
                    self.eval(b, i, positive, strict),
                );
                Possible {
                    truth: (a_neg.truth || b_pos.truth) && (b_neg.truth || a_pos.truth),
                    falsity: (a_neg.falsity && b_pos.falsity) || (b_neg.falsity && a_pos.falsity),
                }
            }
            Formula::OneOf(fs) => {
                // Exactly one holds: one that may hold while each other may fail.
                let holds: Vec<Possible> = fs
                    .iter()
                    .map(|f| self.eval(f, i, positive, strict))
                    .collect();
                let fails: Vec<Possible> = fs
                    .iter()
                    .map(|f| self.eval(f, i, !positive, strict).not())
                    .collect();
                let truth = (0..fs.len())
                    .any(|k| holds[k].truth && (0..fs.len()).all(|m| m == k || fails[m].truth));
                Possible {
                    truth,
                    falsity: true,
                }
            }
            Formula::Knows(_, f)
            | Formula::Everybody(_, f)
            | Formula::Common(_, f)
            | Formula::Distributed(_, f) => {
                let num_agents = self.bound.len();
                let (agents, joint) = match formula {
                    Formula::Knows(a, _) => (smallvec::smallvec![*a], false),
                    Formula::Distributed(g, _) => (g.members(num_agents), true),
                    Formula::Everybody(g, _) | Formula::Common(g, _) => {
                        (g.members(num_agents), false)
                    }
                    _ => unreachable!("matched above"),
                };
                let truth = self
                    .bound_origins(&agents, joint, i)
                    .into_iter()
                    .all(|j| self.eval(f, j, positive, strict).truth)
                    // Knowledge used in a positive position must be true at the world.
                    && (!(positive && strict) || self.eval(f, i, positive, strict).truth);
                Possible {
                    truth,
                    falsity: true,
                }
            }
            Formula::KnowsWhether(a, f) => {
                let here = positive && strict;
                let bound = self.bound_origins(&[*a], false, i);
                let knows_that = bound
                    .iter()
                    .all(|&j| self.eval(f, j, positive, strict).truth)
                    && (!here || self.eval(f, i, positive, strict).truth);
                // K_a ¬ψ: ¬ψ in this polarity is the negation of ψ in the other.
                let knows_not = bound
                    .iter()
                    .all(|&j| self.eval(f, j, !positive, strict).falsity)
                    && (!here || self.eval(f, i, !positive, strict).falsity);
                Possible {
                    truth: knows_that || knows_not,
                    falsity: true,
                }
            }
            Formula::After { .. } | Formula::Announce(..) => UNKNOWN,
        }
    }
}

/// Whether `agent` considers event `e` of `action` possible when it happens, through every
/// frame it may observe the action by.
fn sees_itself(action: &EventModel, agent: AgentId, e: del_core::EventId) -> bool {
    match action.observability(agent) {
        Observability::Fixed(_) => action
            .fixed_frame(agent)
            .is_some_and(|frame| frame.has_edge(e, e)),
        // Conditional observability (or plank's choice when no condition holds) may use any
        // of the action's frames.
        Observability::Conditional(_) => action.frames().iter().all(|frame| frame.has_edge(e, e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use del_core::action_type::{ActionKind, ActionType, Observer, ObserverRule, Visibility};
    use del_core::{AgentId, AtomId, Event, ModelBuilder, Vocabulary};
    use std::sync::Arc;

    /// Two worlds (p, q) and (q) that agent a cannot tell apart; a sensing action for `q`
    /// (which both share) and, if `sense_p`, one for `p`; the goal K_a p.
    fn task(sense_p: bool) -> (KripkeModel, Vec<EventModel>, Formula) {
        let vocab = Arc::new(Vocabulary::with_names(["a"], ["p", "q"]).unwrap());
        let (a, p, q) = (AgentId::new(0), AtomId::new(0), AtomId::new(1));
        let mut b = ModelBuilder::new(Arc::clone(&vocab));
        let w0 = b.add_world([p, q]);
        let w1 = b.add_world([q]);
        for x in [w0, w1] {
            for y in [w0, w1] {
                b.add_edge(a, x, y);
            }
            b.designate(x);
        }
        let initial = b.build().unwrap();
        let sense = |atom: AtomId, name: &str| {
            let observers: Vec<(AgentId, ObserverRule)> = vec![(a, Observer::Fully.into())];
            ActionType::new(Visibility::SemiPrivate, ActionKind::Sensing)
                .build(
                    name,
                    Arc::clone(&vocab),
                    vec![
                        Event::epistemic("yes", Formula::atom(atom)),
                        Event::epistemic("no", Formula::not(Formula::atom(atom))),
                    ],
                    &observers,
                    None,
                )
                .unwrap()
        };
        let mut actions = vec![sense(q, "sense-q")];
        if sense_p {
            actions.push(sense(p, "sense-p"));
        }
        (initial, actions, Formula::knows(a, Formula::atom(p)))
    }

    #[test]
    fn worlds_no_event_tells_apart_keep_a_goal_out_of_reach() {
        let (initial, actions, _) = task(false);
        let p = Formula::atom(AtomId::new(0));
        let whether = Formula::knows_whether(AgentId::new(0), p);
        for (semantics, conditional) in [
            (Semantics::Strict, true),
            (Semantics::Strict, false),
            (Semantics::Lenient, true),
        ] {
            // Sensing q never separates the two worlds, and a relates them throughout: it
            // never comes to know whether p, vacuously or not.
            let found = relaxed_dead_end(&initial, &actions, &whether, semantics, conditional)
                .expect("a never learns whether p");
            assert_eq!(found.companions.len(), 2);
        }
    }

    #[test]
    fn a_sensing_action_that_separates_them_proves_nothing() {
        let (initial, actions, goal) = task(true);
        let p = Formula::atom(AtomId::new(0));
        let whether = Formula::knows_whether(AgentId::new(0), p);
        for semantics in [Semantics::Strict, Semantics::Lenient] {
            for conditional in [true, false] {
                assert_eq!(
                    relaxed_dead_end(&initial, &actions, &whether, semantics, conditional),
                    None
                );
            }
        }
        // K_a p cannot hold truly at the world where p is false, which every plan reaches.
        let found = relaxed_dead_end(&initial, &actions, &goal, Semantics::Strict, true).unwrap();
        assert_eq!(found.blocked, WorldId::new(1));
    }
}
