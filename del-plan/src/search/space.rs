//! The state space the planners share: canonical states with duplicate detection, one place
//! that decides applicability (strict or lenient), goal tests, and the search limits.

use super::commutation::{Commutation, Looked, Successors};
use super::invariants::Invariants;
use super::progress::{ProgressSnapshot, SearchProgress};
use super::symmetry::{Relabelling, Scratch, Symmetry, View};
use super::table::{canonical_form, model_bytes, CanonicalForm, StateTable, StoredRef};
use super::{PlannerConfig, SearchError, Semantics, Stats, StopReason};
use crate::ground_task::GroundTask;
use del_core::{
    AgentId, CanonicalState, CheckError, DistributedGroups, EventId, EventModel, Formula,
    KripkeModel, PackedAction, PackedCache, PackedRef, PackedUpdate, PreparedModel, PreparedPacked,
    UnfoundedKnowledge, Unfoundedness, UpdateConfig, WorldId, WorldSet,
};
use std::borrow::Cow;
use std::sync::Arc;
use std::time::Instant;

/// What happened when an action was tried at a state.
#[derive(Clone, Debug)]
pub enum StepResult {
    /// The action was applied.
    Applied(del_core::Update),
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
#[derive(Clone, PartialEq, Debug)]
pub struct Unfounded {
    /// The designated worlds where it holds only so.
    pub worlds: Vec<WorldId>,
    /// The agents whose relation is empty there (the knowledge is vacuous).
    pub vacuous: Vec<AgentId>,
    /// The agents whose knowledge there is false.
    pub false_belief: Vec<AgentId>,
    /// The knowledge subformulas to blame, with their agents and the worlds where each fails
    /// (nested modalities fail at worlds the agents consider possible, not only at the
    /// designated ones).
    pub knowledge: Vec<UnfoundedKnowledge>,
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
        if let Some(unfounded) = unfounded_worlds(prepared, action)? {
            return Ok(StepResult::Unfounded(unfounded));
        }
    }
    Ok(StepResult::Applied(update))
}

/// Whether every agent considers every world itself possible.
fn all_reflexive(model: &KripkeModel) -> bool {
    model.vocab().agents().all(|a| {
        // A relation stored by classes is an equivalence: reflexive without reading its
        // successor lists (which a large state's classes would otherwise fill in).
        model.relation(a).classes().is_some()
            || model
                .worlds()
                .all(|w| model.successors(a, w).binary_search(&w).is_ok())
    })
}

/// The designated worlds at which no designated event's precondition holds on true
/// knowledge, and the agents to blame, or `None` if every designated world has one.
fn unfounded_worlds(
    prepared: &PreparedModel<'_>,
    action: &EventModel,
) -> Result<Option<Unfounded>, SearchError> {
    let failing = prepared.strictly_failing(action)?;
    if failing.is_empty() {
        return Ok(None);
    }
    let preconditions: Vec<&Formula> = action
        .designated()
        .iter()
        .map(|e| action.event(e).precondition())
        .collect();
    Ok(Some(blame(prepared.model(), &failing, &preconditions)?))
}

/// The knowledge to blame for `formulas` holding at `failing` only plainly: the modalities
/// whose agents consider no world possible (vacuous) or whose content is false (false
/// knowledge) where the formulas depend on them, and those agents.
fn blame(
    model: &KripkeModel,
    failing: &WorldSet,
    formulas: &[&Formula],
) -> Result<Unfounded, CheckError> {
    let mut knowledge: Vec<UnfoundedKnowledge> = Vec::new();
    for formula in formulas {
        for found in model.unfounded_knowledge(formula, failing)? {
            if !knowledge.contains(&found) {
                knowledge.push(found);
            }
        }
    }
    let agents_of = |kind: Unfoundedness| {
        let mut agents: Vec<AgentId> = knowledge
            .iter()
            .filter(|k| k.kind == kind)
            .flat_map(|k| k.agents.iter().copied())
            .collect();
        agents.sort_unstable();
        agents.dedup();
        agents
    };
    Ok(Unfounded {
        worlds: failing.iter().collect(),
        vacuous: agents_of(Unfoundedness::Vacuous),
        false_belief: agents_of(Unfoundedness::False),
        knowledge,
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
    /// One state per outcome (what an executor that observes the event reaches); empty when
    /// the action was applied without splitting.
    pub outcomes: Vec<(EventId, usize)>,
    /// With symmetry reduction, the relabelling that made the whole result's stored
    /// representative from the real successor (`None`: the identity).
    pub relabelling: Option<Relabelling>,
    /// The same for each outcome, in the order of `outcomes`.
    pub outcome_relabellings: Vec<Option<Relabelling>>,
}

/// Where an expansion's result is: a span of its words, a canonical model of its own, or a
/// state already stored (looked up by commutation instead of computed).
#[derive(Copy, Clone, Debug)]
enum Pending {
    Packed(usize, usize),
    General(usize),
    Known(usize),
}

/// One state's successors, computed and not yet interned: packed results as spans of one
/// word buffer, the rare larger ones as canonical models, and those looked up as ids.
#[derive(Debug, Default)]
pub(super) struct Expansion {
    words: Vec<u64>,
    /// Each result.
    results: Vec<Pending>,
    /// The relabelling each result was mapped to its representative by (symmetry
    /// reduction), parallel to `results`.
    relabellings: Vec<Option<Relabelling>>,
    general: Vec<CanonicalState>,
    /// (action, its whole result, the span of its outcomes in `outcomes`).
    applied: Vec<(usize, usize, std::ops::Range<usize>)>,
    outcomes: Vec<(EventId, usize)>,
    /// The limit that stopped the computation before every action was applied.
    pub(super) stopped: Option<StopReason>,
    /// The estimated bytes of the models in `general`.
    general_bytes: usize,
    /// The results that are neither in the table nor equal to an earlier result, among the
    /// first `checked` results (counted only near a node limit).
    fresh: Vec<usize>,
    checked: usize,
    /// The state expanded, and whether every action was tried at it (nothing skipped by
    /// symmetry or move pruning): what AO*'s successor lookup records.
    state: usize,
    complete: bool,
    /// The buffers of symmetry reduction (kept across expansions).
    scratch: Scratch,
}

impl Expansion {
    fn clear(&mut self) {
        self.words.clear();
        self.results.clear();
        self.relabellings.clear();
        self.general.clear();
        self.applied.clear();
        self.outcomes.clear();
        self.stopped = None;
        self.general_bytes = 0;
        self.fresh.clear();
        self.checked = 0;
        self.complete = false;
    }

    /// The bytes the results would add to the table, as it counts them.
    fn bytes(&self) -> usize {
        8 * self.words.len() + self.general_bytes
    }

    /// How many distinct results are not in `table` yet: the states interning them would
    /// add. Incremental: each result is looked up once.
    fn count_fresh(&mut self, table: &StateTable) -> usize {
        for k in self.checked..self.results.len() {
            let known = match self.results[k] {
                Pending::Packed(start, end) => {
                    let packed = PackedRef::from_words(&self.words[start..end])
                        .expect("the words of a packed update");
                    table.find_packed(packed).is_some()
                }
                Pending::General(g) => table.find_canonical(&self.general[g]).is_some(),
                Pending::Known(_) => true,
            };
            if !known && !self.fresh.iter().any(|&f| self.same_result(f, k)) {
                self.fresh.push(k);
            }
        }
        self.checked = self.results.len();
        self.fresh.len()
    }

    fn same_result(&self, a: usize, b: usize) -> bool {
        match (self.results[a], self.results[b]) {
            (Pending::Packed(s, e), Pending::Packed(t, f)) => self.words[s..e] == self.words[t..f],
            (Pending::General(g), Pending::General(h)) => self.general[g] == self.general[h],
            _ => false,
        }
    }

    /// Records `action`'s results as the stored states `whole` and `outcomes` (looked up).
    fn push_known(&mut self, action: usize, whole: usize, outcomes: &[(EventId, usize)]) {
        let mut known = |id: usize| {
            self.results.push(Pending::Known(id));
            self.relabellings.push(None);
            self.results.len() - 1
        };
        let whole = known(whole);
        let first = self.outcomes.len();
        for &(event, id) in outcomes {
            let result = known(id);
            self.outcomes.push((event, result));
        }
        self.applied
            .push((action, whole, first..self.outcomes.len()));
    }

    /// Pushes a packed result, or with symmetry reduction the packed canonical form of its
    /// representative (renamed on words: a packed state's image needs no model).
    fn push_packed(&mut self, packed: PackedRef<'_>, reduce: Option<&Symmetry>) -> usize {
        let start = self.words.len();
        let relabelling = reduce.and_then(|symmetry| {
            let relabelling = symmetry.representative(View::Packed(packed), &mut self.scratch)?;
            symmetry.apply_packed(packed, &relabelling, &mut self.scratch, &mut self.words);
            Some(relabelling)
        });
        if relabelling.is_none() {
            self.words.extend_from_slice(packed.words());
        }
        self.results.push(Pending::Packed(start, self.words.len()));
        self.relabellings.push(relabelling);
        self.results.len() - 1
    }

    fn push_model(
        &mut self,
        model: &KripkeModel,
        keep: &DistributedGroups,
        reduce: Option<&Symmetry>,
    ) -> usize {
        if let Some(symmetry) = reduce {
            if let Some(relabelling) =
                symmetry.representative(View::Model(model), &mut self.scratch)
            {
                let moved = symmetry.apply(model, &relabelling);
                return self.push_canonical(&moved, keep, Some(relabelling));
            }
        }
        self.push_canonical(model, keep, None)
    }

    /// Pushes `model`'s canonical form, made by `relabelling`.
    fn push_canonical(
        &mut self,
        model: &KripkeModel,
        keep: &DistributedGroups,
        relabelling: Option<Relabelling>,
    ) -> usize {
        match canonical_form(model, keep) {
            CanonicalForm::Packed(packed) => {
                let start = self.words.len();
                self.words.extend_from_slice(packed.as_packed_ref().words());
                self.results.push(Pending::Packed(start, self.words.len()));
            }
            CanonicalForm::General(canonical) => {
                self.general_bytes += model_bytes(canonical.model());
                self.general.push(canonical);
                self.results.push(Pending::General(self.general.len() - 1));
            }
        }
        self.relabellings.push(relabelling);
        self.results.len() - 1
    }
}

/// Which limits [`StateSpace::compute`] checks as it builds successors.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub(super) enum Budget {
    /// Every limit: the expansion is interned next, against the table it was computed on.
    All,
    /// The time limit only: several threads compute expansions against one table, interned
    /// later in order, so the node and memory limits are checked when they are (on the
    /// exact table, whatever the number of threads).
    TimeOnly,
}

/// The id of result `k` of an expansion in `table`, adding it if new.
fn intern_result(table: &mut StateTable, expansion: &Expansion, k: usize) -> usize {
    match expansion.results[k] {
        Pending::Packed(start, end) => {
            let packed = PackedRef::from_words(&expansion.words[start..end])
                .expect("the words of a packed update");
            table.intern_packed(packed).0
        }
        Pending::General(g) => table.intern_canonical(expansion.general[g].clone()).0,
        Pending::Known(id) => id,
    }
}

/// A state being expanded, prepared once for all the actions (a packed state builds its
/// model only if strict semantics or a product too large to pack asks for it).
// There is one per expansion, on the stack: boxing the larger variant would cost more than
// the space it saves.
#[allow(clippy::large_enum_variant)]
enum At<'a> {
    Packed(PreparedPacked<'a>),
    Model(PreparedModel<'a>),
}

impl At<'_> {
    fn model(&self) -> &KripkeModel {
        match self {
            At::Packed(prepared) => prepared.model(),
            At::Model(prepared) => prepared.model(),
        }
    }

    /// The state as the signatures read it: its packed words where it has them (no model
    /// built).
    fn view(&self) -> View<'_> {
        match self {
            At::Packed(prepared) => View::Packed(prepared.state()),
            At::Model(prepared) => View::Model(prepared.model()),
        }
    }

    fn all_reflexive(&self) -> bool {
        match self {
            At::Packed(prepared) => prepared.state().all_reflexive(),
            At::Model(prepared) => all_reflexive(prepared.model()),
        }
    }

    /// Whether the action is applicable in strict semantics (on words where the state is
    /// small).
    fn strictly_applicable(&self, action: &EventModel) -> Result<bool, SearchError> {
        Ok(match self {
            At::Packed(prepared) => prepared.strictly_applicable(action)?,
            At::Model(prepared) => prepared.strictly_applicable(action)?,
        })
    }
}

/// Canonical states, numbered in the order they were met.
#[derive(Debug)]
pub struct StateSpace<'t> {
    task: &'t GroundTask,
    config: PlannerConfig,
    /// When the search started (its statistics' time).
    started: Instant,
    /// What the time limit counts from.
    clock: Instant,
    /// The limit that stopped the search, once one did.
    stopped: Option<StopReason>,
    /// Where the counters are published for a reporter, if one watches.
    progress: Option<Arc<SearchProgress>>,
    table: StateTable,
    /// The task's actions with postconditions partially evaluated over its invariant atoms
    /// (what updates apply: their results are the same), compiled for packed updates.
    actions: Arc<[PackedAction]>,
    /// Scratch space of packed updates and packed goal tests.
    cache: PackedCache,
    /// The expansion being interned, kept for its buffers.
    expansion: Expansion,
    /// The task's symmetries, when symmetry reduction is on and the task has some.
    symmetry: Option<Symmetry>,
    /// The relabelling that made each state's stored representative when it was first met,
    /// from the real successor of the state it was first met from (`None`: the identity).
    relabelled: Vec<Option<Relabelling>>,
    /// The task's commuting pairs, when move pruning is on
    /// ([`with_move_pruning`](Self::with_move_pruning)) and some pair commutes.
    commutation: Option<Commutation>,
    /// The calls of [`exceeded`](Self::exceeded) left before it reads the clock again.
    clock_countdown: usize,
    /// AO*'s successor lookup by commuting actions, when it is on
    /// ([`with_successor_lookup`](Self::with_successor_lookup)).
    successors: Option<Successors>,
    /// The statistics so far.
    pub stats: Stats,
}

/// How many actions an expansion applies, and how many times [`StateSpace::exceeded`] is
/// asked, between two readings of the clock for the time limit.
const CLOCK_EVERY: usize = 16;

impl<'t> StateSpace<'t> {
    /// A state space whose state 0 is the task's initial state.
    #[must_use]
    pub fn new(task: &'t GroundTask, config: PlannerConfig) -> Self {
        let actions = simplified_actions(task);
        let mut keep = DistributedGroups::of_formula(&task.goal, task.vocab.num_agents());
        for action in &actions {
            keep.add_action(action);
        }
        let started = Instant::now();
        // Unless told otherwise, a state space reduces by symmetry.
        let symmetry = if config.symmetry().unwrap_or(true) {
            Symmetry::of(task, &keep)
        } else {
            None
        };
        let mut space = Self {
            task,
            config,
            started,
            clock: config.clock_start().unwrap_or(started),
            stopped: None,
            progress: None,
            actions: actions
                .into_iter()
                .map(|action| PackedAction::keeping(action, keep.clone()))
                .collect(),
            table: StateTable::new(keep),
            cache: PackedCache::new(),
            expansion: Expansion::default(),
            symmetry,
            relabelled: Vec::new(),
            commutation: None,
            clock_countdown: 0,
            successors: None,
            stats: Stats::default(),
        };
        space.intern(&task.initial);
        space
    }

    /// Turns on move pruning by commuting actions if the configuration has it on
    /// ([`PlannerConfig::with_commutation`]): [`compute`](Self::compute), told the action
    /// that first reached a state, skips the earlier actions that commute with it. Sound for
    /// breadth-first search only, which alone turns it on (see
    /// [`commutation`](super::commutation)).
    #[must_use]
    pub(super) fn with_move_pruning(mut self) -> Self {
        if self.config.commutation() {
            self.commutation = Commutation::of(self.actions.iter().map(PackedAction::action));
        }
        self
    }

    /// Turns on the successor lookup by commuting actions if the configuration has
    /// commutation on and there is no symmetry reduction: an action that commutes with the
    /// one a state was derived by has its results looked up in the results of the state it
    /// was derived from, when those are known, instead of computed (see
    /// [`commutation`](super::commutation)). It changes no result and no statistic but the
    /// time.
    #[must_use]
    pub(super) fn with_successor_lookup(mut self) -> Self {
        if self.config.commutation() && self.symmetry.is_none() {
            self.successors = Successors::of(self.actions.iter().map(PackedAction::action));
        }
        self
    }

    /// Publishes the counters into `progress` as the search runs (see [`report`](Self::report)).
    #[must_use]
    pub fn with_progress(mut self, progress: Option<Arc<SearchProgress>>) -> Self {
        self.progress = progress;
        self.report(|| 0);
        self
    }

    /// Publishes the counters, with the depth `depth` computes, if a reporter watches (the
    /// depth is not computed otherwise).
    pub fn report(&self, depth: impl FnOnce() -> usize) {
        if let Some(progress) = &self.progress {
            progress.publish(ProgressSnapshot {
                expansions: self.stats.expansions,
                generations: self.stats.generations,
                states: self.len(),
                depth: depth(),
            });
        }
    }

    /// The task.
    #[must_use]
    pub fn task(&self) -> &'t GroundTask {
        self.task
    }

    /// The canonical model of state `id` (built from its packed form for the states stored
    /// so).
    #[must_use]
    pub fn model(&self, id: usize) -> Cow<'_, KripkeModel> {
        match self.table.get(id) {
            StoredRef::Packed(packed) => Cow::Owned(
                packed
                    .to_model(&self.task.vocab)
                    .expect("states are packed over the task's vocabulary"),
            ),
            StoredRef::General(canonical) => Cow::Borrowed(canonical.model()),
        }
    }

    /// The number of actions of the task.
    #[must_use]
    pub fn num_actions(&self) -> usize {
        self.actions.len()
    }

    /// The number of distinct states met.
    #[must_use]
    pub fn len(&self) -> usize {
        self.table.len()
    }

    /// Whether no state was met (never: the initial state is state 0).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.table.len() == 0
    }

    /// The id of `model`'s canonical state, adding it if new; returns `(id, is_new)`. With
    /// symmetry reduction, the state stored is the representative of `model`'s orbit, and
    /// [`relabelling`](Self::relabelling) of a new state says how it was made.
    pub fn intern(&mut self, model: &KripkeModel) -> (usize, bool) {
        let relabelling = self.symmetry.as_ref().and_then(|symmetry| {
            symmetry.representative(View::Model(model), &mut self.expansion.scratch)
        });
        let interned = match (&self.symmetry, &relabelling) {
            (Some(symmetry), Some(r)) => self.table.intern_model(&symmetry.apply(model, r)),
            _ => self.table.intern_model(model),
        };
        if interned.1 {
            self.relabelled.push(relabelling);
        }
        self.stats.states = self.len();
        interned
    }

    /// The task's symmetries that the search reduces by, if symmetry reduction is on and
    /// the task has any.
    #[must_use]
    pub fn symmetry(&self) -> Option<&Symmetry> {
        self.symmetry.as_ref()
    }

    /// The relabelling that made state `id`'s stored representative from the real state it
    /// stands for when it was first met (`None`: the identity, and always without symmetry
    /// reduction).
    #[must_use]
    pub fn relabelling(&self, id: usize) -> Option<&Relabelling> {
        self.relabelled[id].as_ref()
    }

    /// The real actions of a sequence of `(state, action)` steps over representatives, each
    /// state reached from the one before by its action (as a sequential search's parent
    /// links give them), from state 0: each action mapped back through the relabellings
    /// that made the representatives.
    #[must_use]
    pub fn real_sequence(&self, steps: &[(usize, usize)]) -> Vec<usize> {
        let Some(symmetry) = &self.symmetry else {
            return steps.iter().map(|&(_, a)| a).collect();
        };
        // sigma maps the real state to the representative along the path.
        let mut sigma = self.relabelled[0].clone();
        let mut real = Vec::with_capacity(steps.len());
        for window in steps.iter().enumerate() {
            let (k, &(_, action)) = window;
            real.push(symmetry.real_action(self.task, sigma.as_ref(), action));
            let next = steps.get(k + 1).map(|&(s, _)| s);
            if let Some(next) = next {
                sigma = symmetry.compose(sigma.as_ref(), self.relabelled[next].as_ref());
            }
        }
        real
    }

    /// Whether `formula` holds at every designated world of state `id`, in plain DEL.
    ///
    /// States are contracted so as to keep the formulas of the task; distributed knowledge of
    /// a group the task does not use is read off the contracted state, which may differ from
    /// the uncontracted models the state stands for (see [`DistributedGroups`]).
    ///
    /// # Errors
    ///
    /// A formula that does not fit the vocabulary.
    pub fn satisfies(&mut self, id: usize, formula: &Formula) -> Result<bool, CheckError> {
        match self.table.get(id) {
            StoredRef::Packed(packed) => {
                packed.satisfies(&self.task.vocab, formula, &mut self.cache)
            }
            StoredRef::General(canonical) => canonical.model().satisfies(formula),
        }
    }

    /// Whether the goal holds at state `id` (memoised).
    ///
    /// # Errors
    ///
    /// A goal that does not fit the vocabulary.
    pub fn is_goal(&mut self, id: usize) -> Result<bool, CheckError> {
        if let Some(known) = self.table.goal[id] {
            return Ok(known);
        }
        let goal = &self.task.goal;
        let holds = match self.table.get(id) {
            StoredRef::Packed(packed) => match self.config.semantics() {
                Semantics::Lenient => packed.satisfies(&self.task.vocab, goal, &mut self.cache)?,
                Semantics::Strict => {
                    packed.strictly_satisfies(&self.task.vocab, goal, &mut self.cache)?
                }
            },
            StoredRef::General(canonical) => {
                goal_holds(canonical.model(), goal, self.config.semantics())?
            }
        };
        self.table.goal[id] = Some(holds);
        Ok(holds)
    }

    /// Applies action `action` at state `id`, or `None` if it is not applicable (or, in strict
    /// semantics, applicable only on unfounded knowledge). With `split`, each outcome becomes
    /// a state of its own (for conditional planning); without, only the whole result does.
    /// Counts one generation per successor state.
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
        let mut applied = None;
        self.expand_actions(id, split, action..action + 1, |_, result| {
            applied = Some(result);
            Ok(true)
        })?;
        Ok(applied)
    }

    /// Applies every action at state `id`, in action order, as [`apply`](Self::apply) does,
    /// with the state prepared once for all of them, and hands each result to `visit` as soon
    /// as it is interned; `visit` says whether to stop. Returns whether it stopped.
    ///
    /// # Errors
    ///
    /// A malformed action, or what `visit` returns.
    pub fn expand(
        &mut self,
        id: usize,
        split: bool,
        visit: impl FnMut(&mut Self, Applied) -> Result<bool, SearchError>,
    ) -> Result<bool, SearchError> {
        self.expand_actions(id, split, 0..self.actions.len(), visit)
    }

    fn expand_actions(
        &mut self,
        id: usize,
        split: bool,
        actions: std::ops::Range<usize>,
        visit: impl FnMut(&mut Self, Applied) -> Result<bool, SearchError>,
    ) -> Result<bool, SearchError> {
        let mut cache = std::mem::take(&mut self.cache);
        let mut expansion = std::mem::take(&mut self.expansion);
        let computed = self.compute(
            id,
            split,
            actions,
            None,
            Budget::All,
            &mut cache,
            &mut expansion,
        );
        self.cache = cache;
        let stopped = match computed {
            Ok(()) => self.intern_expansion(&expansion, visit),
            Err(e) => Err(e),
        };
        self.expansion = expansion;
        stopped
    }

    /// Computes the results of `actions` at state `id` into `out`, without interning them:
    /// this reads the table only, so several threads can expand states at once (each with
    /// its own cache), and [`intern_expansion`](Self::intern_expansion) then interns the
    /// results in order.
    ///
    /// After each action the limits of `budget` are checked (the clock only every
    /// [`CLOCK_EVERY`] actions applied and after the last: reading it costs as much as a
    /// small action's update); once one is passed, the remaining actions are not applied and
    /// `out.stopped` says which limit it was.
    ///
    /// `after` is the action by which state `id` was first met, for move pruning (breadth-first
    /// search gives it; see [`with_move_pruning`](Self::with_move_pruning)).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn compute(
        &self,
        id: usize,
        split: bool,
        actions: std::ops::Range<usize>,
        after: Option<usize>,
        budget: Budget,
        cache: &mut PackedCache,
        out: &mut Expansion,
    ) -> Result<(), SearchError> {
        out.clear();
        let at = match self.table.get(id) {
            StoredRef::Packed(packed) => At::Packed(
                packed
                    .prepare(&self.task.vocab)
                    .expect("states are packed over the task's vocabulary"),
            ),
            StoredRef::General(canonical) => At::Model(canonical.model().prepare()),
        };
        // Where every relation is reflexive, knowledge is factive and never vacuous, so the
        // strict reading of a precondition is its plain reading.
        let check_strictly = self.config.semantics() == Semantics::Strict && !at.all_reflexive();
        let symmetric = match &self.symmetry {
            Some(symmetry) => {
                symmetry.symmetric_actions(at.view(), self.actions.len(), &mut out.scratch)
            }
            None => Vec::new(),
        };
        // Move pruning holds where the state is stored as the real successor of its first
        // parent; a relabelled representative names its actions in another frame.
        let commuting = self
            .commutation
            .as_ref()
            .zip(after)
            .filter(|_| self.relabelled[id].is_none());
        out.state = id;
        out.complete =
            actions == (0..self.actions.len()) && symmetric.is_empty() && after.is_none();
        let last = actions.len().saturating_sub(1);
        let mut since_clock = 0;
        for (tried, action) in actions.enumerate() {
            if symmetric.get(action) == Some(&true) {
                continue;
            }
            if commuting.is_some_and(|(commutation, after)| commutation.skips(after, action)) {
                continue;
            }
            let looked = self
                .successors
                .as_ref()
                .filter(|_| split)
                .and_then(|successors| successors.look_up(id, action));
            match looked {
                Some(Looked::NotApplicable) => continue,
                Some(Looked::Applied { whole, outcomes }) => {
                    out.push_known(action, whole, &outcomes)
                }
                None => self.compute_one(&at, check_strictly, action, split, cache, out)?,
            }
            since_clock += 1;
            let read_clock = since_clock == CLOCK_EVERY || tried == last;
            if read_clock {
                since_clock = 0;
            }
            if let Some(reason) = self.over_budget(budget, read_clock, out) {
                out.stopped = Some(reason);
                break;
            }
        }
        Ok(())
    }

    /// The limit of `budget` that the table with `pending` interned would pass, if any (the
    /// time limit only with `read_clock`).
    fn over_budget(
        &self,
        budget: Budget,
        read_clock: bool,
        pending: &mut Expansion,
    ) -> Option<StopReason> {
        if let Some(limit) = self.config.time_limit().filter(|_| read_clock) {
            if self.clock.elapsed() > limit {
                return Some(StopReason::TimeLimit(limit));
            }
        }
        if budget == Budget::TimeOnly {
            return None;
        }
        if let Some(limit) = self.config.node_limit() {
            // Counting the new states costs lookups, so only when they could pass the limit.
            if self.table.len() + pending.results.len() > limit
                && self.table.len() + pending.count_fresh(&self.table) > limit
            {
                return Some(StopReason::NodeLimit(limit));
            }
        }
        if let Some(limit) = self.config.memory_limit() {
            if self.table.bytes() + pending.bytes() > limit {
                return Some(StopReason::MemoryLimit(limit));
            }
        }
        None
    }

    /// The node or memory limit that the states stored so far pass, if any.
    fn over_stored_limits(&self) -> Option<StopReason> {
        if let Some(limit) = self.config.node_limit() {
            if self.table.len() > limit {
                return Some(StopReason::NodeLimit(limit));
            }
        }
        if let Some(limit) = self.config.memory_limit() {
            if self.table.bytes() > limit {
                return Some(StopReason::MemoryLimit(limit));
            }
        }
        None
    }

    /// Applies one action at a prepared state and records the result in `out`: the packed
    /// update when the state and the product are small enough, the general one (in
    /// canonical form) otherwise; nothing when the action is not applicable.
    fn compute_one(
        &self,
        at: &At<'_>,
        check_strictly: bool,
        action: usize,
        split: bool,
        cache: &mut PackedCache,
        out: &mut Expansion,
    ) -> Result<(), SearchError> {
        let compiled = &self.actions[action];
        // Strict applicability implies plain applicability, so a state where the action is
        // refused strictly costs no product at all.
        if check_strictly && !at.strictly_applicable(compiled.action())? {
            return Ok(());
        }
        let config = self.task.update;
        let reduce = self.symmetry.as_ref();
        let done = match at {
            At::Packed(prepared) => prepared.packed_update(compiled, config, split, cache)?,
            At::Model(prepared) => prepared.packed_update(compiled, config, split, cache)?,
        };
        match done {
            PackedUpdate::NotApplicable => {}
            PackedUpdate::Packed => {
                // A result that is a stored state is a representative already (renaming is
                // only needed to find a representative for a state not met in this form).
                let reduce_new = |packed: PackedRef<'_>| {
                    reduce.filter(|_| self.table.find_packed(packed).is_none())
                };
                let whole = out.push_packed(cache.whole(), reduce_new(cache.whole()));
                let first = out.outcomes.len();
                if split {
                    for (event, packed) in cache.outcomes() {
                        let result = out.push_packed(packed, reduce_new(packed));
                        out.outcomes.push((event, result));
                    }
                }
                out.applied.push((action, whole, first..out.outcomes.len()));
            }
            PackedUpdate::TooLarge => {
                let Some(update) = at
                    .model()
                    .prepare()
                    .update_with(compiled.action(), config)?
                else {
                    return Ok(());
                };
                let whole = out.push_model(&update.model, self.table.keeps(), reduce);
                let first = out.outcomes.len();
                if split {
                    let split_up = update.outcomes();
                    if let [only] = &split_up[..] {
                        out.outcomes.push((only.event, whole));
                    } else {
                        for outcome in &split_up {
                            let result = out.push_model(&outcome.model, self.table.keeps(), reduce);
                            out.outcomes.push((outcome.event, result));
                        }
                    }
                }
                out.applied.push((action, whole, first..out.outcomes.len()));
            }
        }
        Ok(())
    }

    /// Interns the results of an expansion in order, counting generations, and hands each
    /// applied action to `visit`, which says whether to stop; returns whether it stopped.
    ///
    /// Once the states stored pass the node or memory limit, or when the expansion was cut
    /// short by a limit, the search is stopped ([`exceeded`](Self::exceeded) says why): the
    /// action that passed it is not handed to `visit`, nor is any later one.
    pub(super) fn intern_expansion(
        &mut self,
        expansion: &Expansion,
        mut visit: impl FnMut(&mut Self, Applied) -> Result<bool, SearchError>,
    ) -> Result<bool, SearchError> {
        let record = expansion.complete && expansion.stopped.is_none();
        if let Some(successors) = self.successors.as_mut().filter(|_| record) {
            successors.begin(expansion.state);
        }
        for (action, whole, outcomes) in &expansion.applied {
            let whole_id = self.intern_result(expansion, *whole);
            let outcome_relabellings: Vec<Option<Relabelling>> = expansion.outcomes
                [outcomes.clone()]
            .iter()
            .map(|&(_, result)| expansion.relabellings[result].clone())
            .collect();
            let outcomes: Vec<(EventId, usize)> = expansion.outcomes[outcomes.clone()]
                .iter()
                .map(|&(event, result)| (event, self.intern_result(expansion, result)))
                .collect();
            self.stats.states = self.len();
            self.stats.generations += if outcomes.is_empty() {
                1
            } else {
                outcomes.len()
            };
            if let Some(reason) = self.over_stored_limits() {
                self.stopped.get_or_insert(reason);
                return Ok(true);
            }
            if let Some(successors) = self.successors.as_mut().filter(|_| record) {
                successors.push(expansion.state, *action, whole_id, &outcomes);
            }
            let applied = Applied {
                action: *action,
                whole: whole_id,
                outcomes,
                relabelling: expansion.relabellings[*whole].clone(),
                outcome_relabellings,
            };
            if visit(self, applied)? {
                return Ok(true);
            }
        }
        if let Some(reason) = &expansion.stopped {
            self.stopped.get_or_insert_with(|| reason.clone());
            return Ok(true);
        }
        if let Some(successors) = self.successors.as_mut().filter(|_| record) {
            successors.finish(expansion.state);
        }
        Ok(false)
    }

    /// The id of result `k` of `expansion`, adding it (and the relabelling that made it) if
    /// new.
    fn intern_result(&mut self, expansion: &Expansion, k: usize) -> usize {
        let before = self.table.len();
        let id = intern_result(&mut self.table, expansion, k);
        if self.table.len() > before {
            self.relabelled.push(expansion.relabellings[k].clone());
        }
        id
    }

    /// Whether the task is proved unsolvable before any search, for conditional plans or,
    /// with `conditional` false, for sequences: in strict semantics, the goal needs the
    /// knowledge of an agent that considers no world possible at the designated worlds,
    /// which no action can change ([`strict_dead_end`](super::strict_dead_end)); and, with
    /// the relaxation on ([`PlannerConfig::with_relaxation`]), the goal cannot hold at some
    /// designated world that no event tells apart from another
    /// ([`relaxed_dead_end`](super::relaxed_dead_end), over the actions as updates apply
    /// them).
    #[must_use]
    pub fn dead_end(&self, conditional: bool) -> bool {
        let semantics = self.config.semantics();
        if semantics == Semantics::Strict && super::strict_dead_end(self.task).is_some() {
            return true;
        }
        self.config.relaxation()
            && super::relaxed_dead_end(
                &self.task.initial,
                self.actions.iter().map(PackedAction::action),
                &self.task.goal,
                semantics,
                conditional,
            )
            .is_some()
    }

    /// The limit that has been passed, if any. Once one has, the search is stopped: every
    /// later call returns the same reason. The clock is read at the first call and then
    /// every 16 calls (a search asks after every state it visits, and reading
    /// the clock costs more than most visits); every expansion reads it too.
    pub fn exceeded(&mut self) -> Option<StopReason> {
        if self.stopped.is_none() {
            let read_clock = self.clock_countdown == 0;
            self.clock_countdown = if read_clock {
                CLOCK_EVERY - 1
            } else {
                self.clock_countdown - 1
            };
            self.stopped = self.over_stored_limits().or_else(|| {
                let limit = self.config.time_limit().filter(|_| read_clock)?;
                (self.clock.elapsed() > limit).then_some(StopReason::TimeLimit(limit))
            });
        }
        self.stopped.clone()
    }

    /// The statistics, with the elapsed time filled in; a reporter is told that the search
    /// has returned.
    #[must_use]
    pub fn finish(&self) -> Stats {
        if let Some(progress) = &self.progress {
            progress.finish();
        }
        Stats {
            millis: self.started.elapsed().as_millis(),
            ..self.stats
        }
    }
}
