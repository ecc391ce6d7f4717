//! AO* for conditional policies over epistemic states.
//!
//! # Cost model
//!
//! A policy is better when its **depth** (the longest branch, the worst case for the executor)
//! is smaller, and among policies of the same depth when its **size** (the number of action
//! nodes of its tree) is smaller. Remaining ties go first to the policy that branches later
//! (at each node a non-branching action before a sensing one: agents tell what they know
//! before anyone looks further, so a run cut short leaves more agents knowing more), then to
//! the action that comes first in the task's order (with symmetry reduction, in the order of
//! the stored representative's actions: the policy may then be the image of the one found
//! without it under a symmetry of the task, of the same depth and size). Depth alone has optimal substructure (OR nodes take the minimum, AND nodes
//! one plus the maximum over outcomes), size under a fixed depth does not, so the search runs
//! in two phases:
//!
//! 1. **AO*** computes the least depth. OR nodes are states, an action's AND node splits the
//!    state into its outcomes (the designated worlds grouped by designated event: what the
//!    executor observes). The heuristic is 0 at goal states and elsewhere the admissible
//!    [`DepthBound`] (with [`PlannerConfig::with_depth_bound`]; 1 without it).
//!    The search expands every unexpanded tip of the best partial solution graph, then
//!    revises values to the fixed point of the Bellman equations over the expanded nodes,
//!    propagating changes from the new tips upwards (values above the number of states are
//!    infinite: they could only come from a cycle), and stops when the best solution graph
//!    has no tip.
//! 2. **Size under a depth bound**: a memoised search over (state, remaining depth) finds the
//!    smallest tree of that depth, pruned by the depth values of phase 1 (lower bounds).
//!
//! Both phases share one state space, so `expansions` counts each state whose successors
//! were computed once.

use super::depth_bound::DepthBound;
use super::space::StateSpace;
use super::symmetry::Relabelling;
use super::unsolvable::UnsolvableMemo;
use super::{Outcome, PlannerConfig, SearchError, SearchProgress, Stats};
use crate::ground_task::GroundTask;
use crate::policy::{Branch, Policy, PolicyNode};
use del_core::EventId;
use rustc_hash::FxHashMap;
use std::collections::VecDeque;
use std::sync::Arc;

const INFINITE: u32 = u32::MAX;

/// An action applied at an OR node: its outcomes.
#[derive(Clone, Debug)]
pub(super) struct AndNode {
    action: usize,
    pub(super) outcomes: Vec<(EventId, usize)>,
    /// With symmetry reduction, the relabelling that made each outcome's representative
    /// from the real outcome of the action at this state (`None`: the identity).
    relabellings: Vec<Option<Relabelling>>,
}

/// The AND-OR graph over the state space.
struct Graph<'t> {
    space: StateSpace<'t>,
    /// The AND nodes of each expanded state, in action order; `None` before expansion.
    ands: Vec<Option<Vec<AndNode>>>,
    /// The depth value (a lower bound until solved) of each state.
    value: Vec<u32>,
    /// The best AND node of each expanded state.
    best: Vec<Option<usize>>,
    /// Expanded states in order of expansion.
    expanded: Vec<usize>,
    /// The expanded states with an AND node that has each state as an outcome.
    parents: Vec<Vec<usize>>,
    /// The states proved unsolvable, for good.
    unsolvable: UnsolvableMemo,
    /// The expanded states of infinite value not proved unsolvable, as the last revision
    /// left them (each is revised again, as the cap on finite values grows).
    infinite: Vec<usize>,
    /// Which states are queued for revision: all false between revisions (kept so that a
    /// revision costs what it revises, not the size of the graph).
    queued: Vec<bool>,
    /// The revision queue's buffer.
    queue: VecDeque<usize>,
    /// The walk of [`tips`](Self::tips) that last met each state (a walk's number, so that
    /// no array is cleared per walk).
    seen: Vec<u32>,
    /// The number of the last walk of [`tips`](Self::tips).
    walks: u32,
    /// The admissible depth bound that values start from, when it is on.
    bound: Option<DepthBound>,
}

impl<'t> Graph<'t> {
    fn grow(&mut self) -> Result<(), SearchError> {
        while self.value.len() < self.space.len() {
            let id = self.value.len();
            let h = if self.space.is_goal(id)? {
                0
            } else if let Some(bound) = &self.bound {
                let space = &mut self.space;
                bound.at(|test| space.satisfies(id, test))?
            } else {
                1
            };
            self.value.push(h);
            self.ands.push(None);
            self.best.push(None);
            self.parents.push(Vec::new());
            self.queued.push(false);
            self.seen.push(0);
        }
        Ok(())
    }

    fn expand(&mut self, state: usize) -> Result<(), SearchError> {
        if self.ands[state].is_some() {
            return Ok(());
        }
        self.space.stats.expansions += 1;
        let mut ands = Vec::new();
        let stopped = self.space.expand(state, true, |_, applied| {
            // An action whose every outcome is the state itself achieves nothing.
            if applied.outcomes.iter().any(|&(_, o)| o != state) {
                ands.push(AndNode {
                    action: applied.action,
                    outcomes: applied.outcomes,
                    relabellings: applied.outcome_relabellings,
                });
            }
            Ok(false)
        })?;
        self.grow()?;
        // A limit cut the expansion short: the state stays unexpanded, and the search stops.
        if stopped && self.space.exceeded().is_some() {
            return Ok(());
        }
        for and in &ands {
            for &(_, o) in &and.outcomes {
                self.parents[o].push(state);
            }
        }
        self.ands[state] = Some(ands);
        self.expanded.push(state);
        let (values, all_ands) = (&self.value, &self.ands);
        self.unsolvable.expanded(
            state,
            |s| values[s] == 0,
            &self.parents,
            |s| all_ands[s].as_deref(),
        );
        // The root's value is the least depth a policy can have, as far as is known.
        let least_depth = self.value[0];
        self.space.report(|| {
            if least_depth == INFINITE {
                0
            } else {
                least_depth as usize
            }
        });
        Ok(())
    }

    fn and_value(&self, and: &AndNode) -> u32 {
        let worst = and
            .outcomes
            .iter()
            .map(|&(_, o)| self.value[o])
            .max()
            .unwrap_or(0);
        worst.saturating_add(1)
    }

    /// Revises values after `expanded_now` were expanded, to the fixed point that Bellman
    /// sweeps over every expanded state would reach, by propagating changes upwards: a state
    /// is recomputed when it was just expanded, when an outcome of one of its AND nodes
    /// changed value, or when it is infinite (the cap on finite values grows with the state
    /// space, so an infinite value may come back). Values start below the fixed point and
    /// only rise, so the order of recomputation does not change where they end.
    fn revise(&mut self, expanded_now: &[usize]) -> Result<(), SearchError> {
        let cap = u32::try_from(self.space.len()).unwrap_or(INFINITE - 1) + 1;
        let mut queued = std::mem::take(&mut self.queued);
        let mut queue = std::mem::take(&mut self.queue);
        // The states that may be infinite when the revision ends: those that were, those it
        // makes so, and those just expanded.
        let mut infinite = std::mem::take(&mut self.infinite);
        // A state proved unsolvable is infinite for good: its parents are revised once, and
        // it never is again.
        for proved in self.unsolvable.take_new() {
            self.value[proved] = INFINITE;
            self.best[proved] = None;
            for &parent in &self.parents[proved] {
                if !std::mem::replace(&mut queued[parent], true) {
                    queue.push_back(parent);
                }
            }
        }
        for &state in expanded_now.iter().chain(&infinite) {
            if !std::mem::replace(&mut queued[state], true) {
                queue.push_back(state);
            }
        }
        while let Some(state) = queue.pop_front() {
            queued[state] = false;
            if self.unsolvable.is_proved(state) || self.space.is_goal(state)? {
                continue;
            }
            let Some((v, choice)) = self.bellman(state, cap) else {
                continue;
            };
            self.best[state] = choice;
            if v != self.value[state] {
                self.value[state] = v;
                if v == INFINITE {
                    infinite.push(state);
                }
                for &parent in &self.parents[state] {
                    if !std::mem::replace(&mut queued[parent], true) {
                        queue.push_back(parent);
                    }
                }
            }
        }
        // A state may also have been infinite from the start (the depth bound's value) and be
        // expanded only now.
        infinite.extend_from_slice(expanded_now);
        infinite.retain(|&s| self.value[s] == INFINITE && !self.unsolvable.is_proved(s));
        infinite.sort_unstable();
        infinite.dedup();
        self.infinite = infinite;
        self.queued = queued;
        self.queue = queue;
        debug_assert_eq!(
            self.infinite,
            {
                let mut all: Vec<usize> = (self.expanded.iter().copied())
                    .filter(|&s| self.value[s] == INFINITE && !self.unsolvable.is_proved(s))
                    .collect();
                all.sort_unstable();
                all
            },
            "the list of infinite states is what a scan would find"
        );
        // What a full sweep over the expanded states would find: nothing left to change.
        // (Goal states are never expanded.)
        debug_assert!(
            self.expanded.iter().all(|&s| self.unsolvable.is_proved(s)
                || self.bellman(s, cap) == Some((self.value[s], self.best[s]))),
            "revision stopped short of the fixed point"
        );
        Ok(())
    }

    /// The value and best AND node of an expanded state by the Bellman equation (values
    /// above `cap` are infinite), or `None` for a state that is not expanded.
    fn bellman(&self, state: usize, cap: u32) -> Option<(u32, Option<usize>)> {
        let ands = self.ands[state].as_ref()?;
        let mut best: Option<(u32, usize)> = None;
        for (i, and) in ands.iter().enumerate() {
            let v = self.and_value(and);
            if best.is_none_or(|(b, _)| v < b) {
                best = Some((v, i));
            }
        }
        let (v, choice) = match best {
            Some((v, i)) => (v, Some(i)),
            None => (INFINITE, None),
        };
        Some((if v > cap { INFINITE } else { v }, choice))
    }

    /// The unexpanded states of the best partial solution graph.
    fn tips(&mut self) -> Result<Vec<usize>, SearchError> {
        let mut tips = Vec::new();
        self.walks += 1;
        let walk = self.walks;
        let mut stack = vec![0usize];
        while let Some(state) = stack.pop() {
            if std::mem::replace(&mut self.seen[state], walk) == walk
                || self.space.is_goal(state)?
            {
                continue;
            }
            let Some(ands) = &self.ands[state] else {
                tips.push(state);
                continue;
            };
            if let Some(best) = self.best[state] {
                for &(_, o) in ands[best].outcomes.iter().rev() {
                    stack.push(o);
                }
            }
        }
        tips.sort_unstable();
        Ok(tips)
    }
}

pub(super) fn search(
    task: &GroundTask,
    config: PlannerConfig,
    progress: Option<Arc<SearchProgress>>,
) -> Result<(Outcome<Policy>, Stats), SearchError> {
    let mut graph = Graph {
        space: StateSpace::new(task, config)
            .with_successor_lookup()
            .with_progress(progress),
        ands: Vec::new(),
        value: Vec::new(),
        best: Vec::new(),
        expanded: Vec::new(),
        parents: Vec::new(),
        unsolvable: UnsolvableMemo::new(config.unsolvable_memo()),
        infinite: Vec::new(),
        queued: Vec::new(),
        queue: VecDeque::new(),
        seen: Vec::new(),
        walks: 0,
        bound: config
            .depth_bound()
            .then(|| DepthBound::of(task.actions.iter().map(|a| &**a), &task.goal)),
    };
    if let Some(reason) = graph.space.exceeded() {
        return Ok((Outcome::Stopped(reason), graph.space.finish()));
    }
    graph.grow()?;
    if graph.space.is_goal(0)? {
        return Ok((Outcome::Solved(Policy::default()), graph.space.finish()));
    }
    if graph.space.dead_end(true) {
        return Ok((Outcome::Unsolvable, graph.space.finish()));
    }
    // Phase 1: the least depth.
    loop {
        if let Some(reason) = graph.space.exceeded() {
            return Ok((Outcome::Stopped(reason), graph.space.finish()));
        }
        let tips = graph.tips()?;
        if tips.is_empty() {
            break;
        }
        for &tip in &tips {
            graph.expand(tip)?;
            if let Some(reason) = graph.space.exceeded() {
                return Ok((Outcome::Stopped(reason), graph.space.finish()));
            }
        }
        graph.revise(&tips)?;
        if graph.value[0] == INFINITE {
            return Ok((Outcome::Unsolvable, graph.space.finish()));
        }
    }
    let depth = graph.value[0];
    // Phase 2: the smallest tree of that depth.
    let mut sizer = Sizer {
        memo: FxHashMap::default(),
        bounds: config.size_bounds(),
    };
    let size = sizer.size(&mut graph, 0, depth, INFINITE)?;
    // A limit passed during phase 2 leaves the sizes it memoised unreliable.
    if let Some(reason) = graph.space.exceeded() {
        return Ok((Outcome::Stopped(reason), graph.space.finish()));
    }
    if size == INFINITE {
        return Ok((Outcome::Unsolvable, graph.space.finish()));
    }
    let policy = sizer.build(&graph, 0, depth);
    Ok((Outcome::Solved(policy), graph.space.finish()))
}

/// A policy node's place: a stored state, the depth bound left, and the relabelling that
/// made the state's representative from the real state the node stands for.
type Place = (usize, u32, Option<Relabelling>);

/// What phase 2 knows of the least size of a policy from a state under a depth bound.
#[derive(Copy, Clone, Debug)]
struct Known {
    /// The least size when `choice` is set (or [`INFINITE`]: no policy of that depth
    /// exists); otherwise a lower bound on it.
    size: u32,
    /// The AND node (in the size phase's order) of the least size, once it is known.
    choice: Option<usize>,
}

impl Known {
    fn is_exact(&self) -> bool {
        self.choice.is_some() || self.size == INFINITE
    }
}

/// Phase 2: least tree size under a depth bound, a depth-first branch and bound memoised on
/// (state, bound).
///
/// `size(state, bound, cap)` only has to find the least size when it is below `cap` (the
/// caller has a policy, or a sibling's share of one, at least as good otherwise); beyond it,
/// a lower bound is enough. Lower bounds come from what a policy must contain: nothing at a
/// goal, at least one node per level of the depth values of phase 1 (lower bounds on the
/// depth) elsewhere, and the bounds an earlier call left in the memo. An AND node is
/// skipped as soon as one plus the bounds of its outcomes reaches the cap, and each outcome
/// is searched with the cap its siblings' bounds leave it.
///
/// # Why the policy is the same as without the bounds
///
/// Without them (`PlannerConfig::with_size_bounds(false)`) every call has an infinite cap
/// and an AND node is only cut once the exact sizes of some of its outcomes reach the best
/// found so far. Either way the choice at a state is the first AND node, in the phase's
/// order, of least size: an AND node is skipped only when its size is at least the cap, and
/// the cap is the least of the caller's cap and the best size found so far. If the least
/// size `t` is below the caller's cap, every AND node before the first one of size `t` has a
/// larger size, so the cap is above `t` when that node is reached, it is searched to its
/// exact size, and no later one, of size at least `t`, replaces it. If it is not, the call
/// reports a lower bound of at least the cap, which the caller treats as too large. An exact
/// entry of the memo is thus the least size and its first AND node whatever cap computed
/// it, and the policy read back from exact entries is the one the unbounded search builds.
/// No policy of depth `bound` at a state means none of any smaller depth either: the state's
/// depth value rises to `bound + 1`, a lower bound for every later call.
struct Sizer {
    /// (state, bound) → what is known of the least size.
    memo: FxHashMap<(usize, u32), Known>,
    /// Whether lower bounds cap the search (see [`PlannerConfig::with_size_bounds`]).
    bounds: bool,
}

impl Sizer {
    /// A lower bound on the least size from `state` under `bound`, without searching:
    /// [`INFINITE`] when phase 1 or an earlier call showed there is no policy.
    fn lower_bound(&self, graph: &Graph<'_>, state: usize, bound: u32) -> u32 {
        if graph.space_is_goal(state) {
            return 0;
        }
        if bound == 0 || graph.value[state] > bound {
            return INFINITE;
        }
        if !self.bounds {
            return 0;
        }
        let known = self.memo.get(&(state, bound)).map_or(0, |known| known.size);
        known.max(graph.value[state]).max(1)
    }

    /// The least size of a policy from `state` of depth at most `bound` if it is below
    /// `cap`, else a lower bound on it of at least `cap` ([`INFINITE`]: no such policy, or a
    /// limit stopped the search).
    fn size(
        &mut self,
        graph: &mut Graph<'_>,
        state: usize,
        bound: u32,
        cap: u32,
    ) -> Result<u32, SearchError> {
        if graph.space.is_goal(state)? {
            return Ok(0);
        }
        if bound == 0 || graph.value[state] > bound || graph.space.exceeded().is_some() {
            return Ok(INFINITE);
        }
        if let Some(known) = self.memo.get(&(state, bound)) {
            if known.is_exact() || known.size >= cap {
                return Ok(known.size);
            }
        }
        let cap = if self.bounds { cap } else { INFINITE };
        let floor = self.lower_bound(graph, state, bound);
        if floor >= cap {
            return Ok(floor);
        }
        graph.expand(state)?;
        if graph.space.exceeded().is_some() {
            return Ok(INFINITE);
        }
        let mut ands = graph.ands[state].clone().unwrap_or_default();
        // Non-branching actions first (a stable sort keeps the task's order within each kind);
        // `build` sorts the same way to read the choice back.
        ands.sort_by_key(|and| and.outcomes.len() > 1);
        let mut best: Option<(u32, usize)> = None;
        // The least lower bound of the AND nodes skipped or cut, none of which is below the
        // cap they were measured against.
        let mut least_skipped = INFINITE;
        let mut bounds = Vec::new();
        'actions: for (i, and) in ands.iter().enumerate() {
            let limit = best.map_or(cap, |(b, _)| b.min(cap));
            bounds.clear();
            bounds.extend(
                and.outcomes
                    .iter()
                    .map(|&(_, o)| self.lower_bound(graph, o, bound - 1)),
            );
            // One node here plus, for each outcome, its exact size once searched and its
            // lower bound before.
            let mut total = bounds.iter().fold(1u32, |t, &b| t.saturating_add(b));
            if total >= limit {
                least_skipped = least_skipped.min(total);
                continue;
            }
            for (k, &(_, o)) in and.outcomes.iter().enumerate() {
                let others = total - bounds[k];
                let found = self.size(graph, o, bound - 1, limit.saturating_sub(others))?;
                total = others.saturating_add(found);
                if total >= limit {
                    least_skipped = least_skipped.min(total);
                    continue 'actions;
                }
            }
            best = Some((total, i));
        }
        let known = match best {
            Some((size, choice)) => Known {
                size,
                choice: Some(choice),
            },
            None => Known {
                size: least_skipped.max(floor),
                choice: None,
            },
        };
        if known.size == INFINITE && graph.space.exceeded().is_none() {
            graph.value[state] = graph.value[state].max(bound + 1);
        }
        self.memo.insert((state, bound), known);
        Ok(known.size)
    }

    fn build(&self, graph: &Graph<'_>, root: usize, depth: u32) -> Policy {
        let mut policy = Policy::default();
        let mut ids: FxHashMap<Place, usize> = FxHashMap::default();
        let relabelling = graph.space.relabelling(root).cloned();
        policy.root = self.node(graph, (root, depth, relabelling), &mut policy, &mut ids);
        policy
    }

    /// The policy node of `state` under `bound`, where `relabelling` made the stored
    /// representative from the real state: the chosen action is mapped back through it, and
    /// each outcome's relabelling composed with it along the branch (see
    /// [`symmetry`](super::symmetry)). Without symmetry reduction every relabelling is the
    /// identity.
    fn node(
        &self,
        graph: &Graph<'_>,
        place: Place,
        policy: &mut Policy,
        ids: &mut FxHashMap<Place, usize>,
    ) -> Option<usize> {
        let (state, bound, relabelling) = place.clone();
        if graph.space_is_goal(state) {
            return None;
        }
        if let Some(&id) = ids.get(&place) {
            return Some(id);
        }
        let choice = self.memo.get(&(state, bound))?.choice?;
        let mut ands = graph.ands[state].clone()?;
        ands.sort_by_key(|and| and.outcomes.len() > 1);
        let and = ands[choice].clone();
        let symmetry = graph.space.symmetry();
        let real = match symmetry {
            Some(symmetry) => {
                symmetry.real_action(graph.space.task(), relabelling.as_ref(), and.action)
            }
            None => and.action,
        };
        // An action's image has its events in the same order, so an outcome's event is the
        // real action's event of the same index.
        let action = &graph.space.task().actions[real];
        let id = policy.nodes.len();
        policy.nodes.push(PolicyNode {
            action: action.name().to_owned(),
            sensing: and.outcomes.len() > 1,
            branches: Vec::new(),
        });
        ids.insert(place, id);
        let mut branches = Vec::with_capacity(and.outcomes.len());
        for (k, &(event, outcome)) in and.outcomes.iter().enumerate() {
            let next_relabelling = match symmetry {
                Some(symmetry) => {
                    symmetry.compose(relabelling.as_ref(), and.relabellings[k].as_ref())
                }
                None => None,
            };
            let next = self.node(graph, (outcome, bound - 1, next_relabelling), policy, ids);
            branches.push(Branch {
                event: (and.outcomes.len() > 1).then(|| action.event(event).name().to_owned()),
                next,
            });
        }
        policy.nodes[id].branches = branches;
        Some(id)
    }
}

impl Graph<'_> {
    /// The memoised goal test (every state of the graph has been tested when it was added).
    fn space_is_goal(&self, state: usize) -> bool {
        self.value[state] == 0
    }
}
