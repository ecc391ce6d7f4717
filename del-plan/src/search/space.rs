//! The state space the planners share: canonical states with duplicate detection, one place
//! that decides applicability (strict or lenient), goal tests, and the search limits.

use super::invariants::Invariants;
use super::{PlannerConfig, SearchError, Semantics, Stats, StopReason};
use crate::ground_task::GroundTask;
use del_core::{
    AgentId, CanonicalState, CheckError, EventId, EventModel, Formula, KripkeModel, PreparedModel,
    Update, UpdateConfig, WorldId, WorldSet,
};
use rustc_hash::FxHashMap;
use std::time::Instant;

/// What happened when an action was tried at a state.
#[derive(Clone, Debug)]
pub enum StepResult {
    /// The action was applied.
    Applied(Update),
    /// Some designated worlds admit no designated event.
    NotApplicable {
        /// Those worlds.
        worlds: Vec<WorldId>,
    },
    /// The action is applicable in plain DEL, but at some designated worlds only through
    /// knowledge that is vacuous (the agent considers no world possible) or false (the agent
    /// does not consider the world itself possible). Strict semantics refuses it.
    Unfounded(Unfounded),
}

/// Why a precondition or goal holds only on unfounded knowledge.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Unfounded {
    /// The designated worlds where it holds only so.
    pub worlds: Vec<WorldId>,
    /// The agents whose relation is empty there (the knowledge is vacuous).
    pub vacuous: Vec<AgentId>,
    /// The agents whose relation there misses the world itself (the knowledge is false).
    pub false_belief: Vec<AgentId>,
}

/// Tries `action` at `model` under `semantics`: the single definition of applicability the
/// planners and the validator share.
///
/// # Errors
///
/// A malformed action (another vocabulary, or a precondition that does not fit it).
pub fn step(
    model: &KripkeModel,
    action: &EventModel,
    semantics: Semantics,
    config: UpdateConfig,
) -> Result<StepResult, SearchError> {
    step_prepared(&model.prepare(), action, semantics, config)
}

/// [`step`] at a model prepared for several actions (the result is the same).
///
/// # Errors
///
/// As [`step`].
pub fn step_prepared(
    prepared: &PreparedModel<'_>,
    action: &EventModel,
    semantics: Semantics,
    config: UpdateConfig,
) -> Result<StepResult, SearchError> {
    let model = prepared.model();
    let Some(update) = prepared.update_with(action, config)? else {
        let applicability = prepared.applicability(action)?;
        return Ok(StepResult::NotApplicable {
            worlds: applicability.failing.iter().collect(),
        });
    };
    // Where every relation is reflexive, knowledge is factive and never vacuous, so the
    // strict reading of a precondition is its plain reading.
    if semantics == Semantics::Strict && !all_reflexive(model) {
        if let Some(unfounded) = unfounded_worlds(model, action)? {
            return Ok(StepResult::Unfounded(unfounded));
        }
    }
    Ok(StepResult::Applied(update))
}

/// Whether every agent considers every world itself possible.
fn all_reflexive(model: &KripkeModel) -> bool {
    model.vocab().agents().all(|a| {
        model
            .worlds()
            .all(|w| model.successors(a, w).binary_search(&w).is_ok())
    })
}

/// The designated worlds at which no designated event's precondition holds on true
/// knowledge, and the agents to blame, or `None` if every designated world has one.
fn unfounded_worlds(
    model: &KripkeModel,
    action: &EventModel,
) -> Result<Option<Unfounded>, CheckError> {
    let mut strictly = WorldSet::empty(model.num_worlds());
    for e in action.designated().iter() {
        strictly.union_with(&model.strict_extension(action.event(e).precondition())?);
    }
    let mut failing = model.designated().clone();
    failing.difference_with(&strictly);
    if failing.is_empty() {
        return Ok(None);
    }
    let preconditions: Vec<&Formula> = action
        .designated()
        .iter()
        .map(|e| action.event(e).precondition())
        .collect();
    Ok(Some(blame(model, &failing, &preconditions)?))
}

/// The agents whose vacuous or false knowledge makes `formulas` hold at `failing`.
fn blame(
    model: &KripkeModel,
    failing: &WorldSet,
    formulas: &[&Formula],
) -> Result<Unfounded, CheckError> {
    let mut vacuous = Vec::new();
    let mut mentioned = Vec::new();
    for formula in formulas {
        for found in model.vacuous_knowledge(formula)? {
            if found.worlds.iter().any(|w| failing.contains(*w)) {
                vacuous.extend(found.agents);
            }
        }
        for sub in formula.subformulas() {
            match sub {
                Formula::Knows(a, _) | Formula::KnowsWhether(a, _) => mentioned.push(*a),
                Formula::Everybody(g, _) | Formula::Common(g, _) | Formula::Distributed(g, _) => {
                    mentioned.extend(g.members(model.vocab().num_agents()));
                }
                _ => {}
            }
        }
    }
    mentioned.sort_unstable();
    mentioned.dedup();
    let false_belief = mentioned
        .into_iter()
        .filter(|&a| {
            failing.iter().any(|w| {
                let succ = model.successors(a, w);
                !succ.is_empty() && succ.binary_search(&w).is_err()
            })
        })
        .collect();
    vacuous.sort_unstable();
    vacuous.dedup();
    Ok(Unfounded {
        worlds: failing.iter().collect(),
        vacuous,
        false_belief,
    })
}

/// Whether `goal` holds at every designated world of `model` only through unfounded knowledge:
/// in plain DEL but not strictly. Returns the worlds and agents to blame, or `None`.
///
/// # Errors
///
/// A goal that does not fit the vocabulary.
pub fn unfounded_goal(
    model: &KripkeModel,
    goal: &Formula,
) -> Result<Option<Unfounded>, CheckError> {
    if !model.satisfies(goal)? {
        return Ok(None);
    }
    let mut failing = model.designated().clone();
    failing.difference_with(&model.strict_extension(goal)?);
    if failing.is_empty() {
        return Ok(None);
    }
    Ok(Some(blame(model, &failing, &[goal])?))
}

/// Whether `goal` holds at every designated world of `model` under `semantics` (in strict
/// semantics, on true knowledge).
///
/// # Errors
///
/// A goal that does not fit the vocabulary.
pub fn goal_holds(
    model: &KripkeModel,
    goal: &Formula,
    semantics: Semantics,
) -> Result<bool, CheckError> {
    match semantics {
        Semantics::Strict if !all_reflexive(model) => {
            Ok(model.designated().is_subset(&model.strict_extension(goal)?))
        }
        _ => model.satisfies(goal),
    }
}

/// The task's actions, each with its postconditions simplified over the task's invariants
/// (or as it is, should rebuilding it fail).
fn simplified_actions(task: &GroundTask) -> Vec<EventModel> {
    let invariants = Invariants::of(task);
    task.actions
        .iter()
        .map(|action| {
            invariants
                .simplify_action(action)
                .unwrap_or_else(|_| EventModel::clone(action))
        })
        .collect()
}

/// An action applied at a state: the whole result, and its outcomes by designated event.
#[derive(Clone, Debug)]
pub struct Applied {
    /// The action's index.
    pub action: usize,
    /// The state after the action, all outcomes together (what a sequential plan reaches).
    pub whole: usize,
    /// One state per outcome (what an executor that observes the event reaches).
    pub outcomes: Vec<(EventId, usize)>,
}

/// The end of a chain of states with equal hashes.
const NO_STATE: usize = usize::MAX;

/// Canonical states, numbered in the order they were met.
#[derive(Debug)]
pub struct StateSpace<'t> {
    task: &'t GroundTask,
    config: PlannerConfig,
    started: Instant,
    states: Vec<CanonicalState>,
    /// The first state met with each canonical hash; the others with that hash follow it
    /// through `next_same_hash` (one map entry per hash, no list per hash).
    first_of_hash: FxHashMap<u64, usize>,
    /// For each state, the next state with the same hash, or `NO_STATE`.
    next_same_hash: Vec<usize>,
    goal: Vec<Option<bool>>,
    /// The task's actions with postconditions partially evaluated over its invariant atoms:
    /// what updates apply (their results are the same).
    actions: Vec<EventModel>,
    /// The statistics so far.
    pub stats: Stats,
}

impl<'t> StateSpace<'t> {
    /// A state space whose state 0 is the task's initial state.
    #[must_use]
    pub fn new(task: &'t GroundTask, config: PlannerConfig) -> Self {
        let mut space = Self {
            task,
            config,
            started: Instant::now(),
            states: Vec::new(),
            first_of_hash: FxHashMap::default(),
            next_same_hash: Vec::new(),
            goal: Vec::new(),
            actions: simplified_actions(task),
            stats: Stats::default(),
        };
        space.intern(&task.initial);
        space
    }

    /// The task.
    #[must_use]
    pub fn task(&self) -> &'t GroundTask {
        self.task
    }

    /// The canonical model of state `id`.
    #[must_use]
    pub fn model(&self, id: usize) -> &KripkeModel {
        self.states[id].model()
    }

    /// The number of distinct states met.
    #[must_use]
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether no state was met (never: the initial state is state 0).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The id of `model`'s canonical state, adding it if new; returns `(id, is_new)`.
    pub fn intern(&mut self, model: &KripkeModel) -> (usize, bool) {
        let canonical = model.canonical();
        let hash = canonical.hash_value();
        let mut last_with_hash = None;
        let mut at = self.first_of_hash.get(&hash).copied();
        while let Some(id) = at {
            if self.states[id] == canonical {
                return (id, false);
            }
            last_with_hash = Some(id);
            at = Some(self.next_same_hash[id]).filter(|&next| next != NO_STATE);
        }
        let id = self.states.len();
        match last_with_hash {
            Some(last) => self.next_same_hash[last] = id,
            None => {
                self.first_of_hash.insert(hash, id);
            }
        }
        self.next_same_hash.push(NO_STATE);
        self.states.push(canonical);
        self.goal.push(None);
        self.stats.states = self.states.len();
        (id, true)
    }

    /// Whether the goal holds at state `id` (memoised).
    ///
    /// # Errors
    ///
    /// A goal that does not fit the vocabulary.
    pub fn is_goal(&mut self, id: usize) -> Result<bool, CheckError> {
        if let Some(known) = self.goal[id] {
            return Ok(known);
        }
        let holds = goal_holds(
            self.states[id].model(),
            &self.task.goal,
            self.config.semantics(),
        )?;
        self.goal[id] = Some(holds);
        Ok(holds)
    }

    /// Applies action `action` at state `id`, or `None` if it is not applicable (or, in strict
    /// semantics, applicable only vacuously). With `split`, each outcome becomes a state of its
    /// own (for conditional planning); without, only the whole result does. Counts one
    /// generation per successor state.
    ///
    /// # Errors
    ///
    /// A malformed action.
    pub fn apply(
        &mut self,
        id: usize,
        action: usize,
        split: bool,
    ) -> Result<Option<Applied>, SearchError> {
        let event_model = &self.actions[action];
        let StepResult::Applied(update) = step(
            self.states[id].model(),
            event_model,
            self.config.semantics(),
            self.task.update,
        )?
        else {
            return Ok(None);
        };
        let (whole, _) = self.intern(&update.model);
        if !split {
            self.stats.generations += 1;
            return Ok(Some(Applied {
                action,
                whole,
                outcomes: Vec::new(),
            }));
        }
        let outcomes = update.outcomes();
        let mut ids = Vec::with_capacity(outcomes.len());
        if outcomes.len() == 1 {
            ids.push((outcomes[0].event, whole));
        } else {
            for outcome in &outcomes {
                let (o, _) = self.intern(&outcome.model);
                ids.push((outcome.event, o));
            }
        }
        self.stats.generations += ids.len();
        Ok(Some(Applied {
            action,
            whole,
            outcomes: ids,
        }))
    }

    /// Applies every action at state `id`, in action order, and keeps each result
    /// (`None` where the action is not applicable) without interning it: the state's model is
    /// prepared once for all the actions. [`intern_whole`](Self::intern_whole) then interns
    /// them one at a time, so a search can stop at a goal with the same states as
    /// [`apply`](Self::apply) action by action would have met.
    ///
    /// # Errors
    ///
    /// A malformed action.
    pub fn updates_at(&self, id: usize) -> Result<Vec<Option<Update>>, SearchError> {
        let prepared = self.states[id].model().prepare();
        self.actions
            .iter()
            .map(|action| {
                let result =
                    step_prepared(&prepared, action, self.config.semantics(), self.task.update)?;
                Ok(match result {
                    StepResult::Applied(update) => Some(update),
                    _ => None,
                })
            })
            .collect()
    }

    /// Interns the whole result of an update from [`updates_at`](Self::updates_at), counting
    /// one generation (as [`apply`](Self::apply) without `split`); returns the state's id.
    pub fn intern_whole(&mut self, update: &Update) -> usize {
        self.stats.generations += 1;
        self.intern(&update.model).0
    }

    /// The limit that has been passed, if any.
    #[must_use]
    pub fn exceeded(&self) -> Option<StopReason> {
        if let Some(limit) = self.config.node_limit {
            if self.states.len() > limit {
                return Some(StopReason::NodeLimit(limit));
            }
        }
        if let Some(limit) = self.config.time_limit {
            if self.started.elapsed() > limit {
                return Some(StopReason::TimeLimit(limit));
            }
        }
        None
    }

    /// The statistics, with the elapsed time filled in.
    #[must_use]
    pub fn finish(&self) -> Stats {
        Stats {
            millis: self.started.elapsed().as_millis(),
            ..self.stats
        }
    }
}
