//! Planners over epistemic states: breadth-first and best-first search for action sequences,
//! AO* for conditional policies.
//!
//! States are bisimulation-contracted models in canonical form, so equal epistemic states are
//! merged. Every planner returns an [`Outcome`]: a plan, proof that none exists, or the limit
//! that stopped it; errors are reserved for malformed tasks.
//!
//! # Semantics
//!
//! In [`Semantics::Strict`] (the default) an action is applicable only if at every designated
//! world some designated event's precondition holds *on true knowledge*: every knowledge
//! modality in a positive position needs its agent to consider the world itself possible
//! ([`del_core::KripkeModel::strict_extension`]), and the goal must hold the same way. So
//! knowledge that holds only because an agent considers no world possible (the report's
//! Section 5) never enables a step, and neither does a belief that is false at the world
//! where it is used. [`Semantics::Lenient`] is plain DEL, as plank checks plans.

mod aostar;
mod best_first;
mod bfs;
pub mod commutation;
mod dead_end;
pub mod depth_bound;
mod invariants;
mod progress;
mod relaxation;
pub mod space;
mod symmetry;
mod table;
mod unsolvable;

pub use crate::world_label::DisplayUnfounded;
pub use dead_end::{strict_dead_end, DeadEnd};
pub use progress::{ProgressSnapshot, SearchProgress};
pub use relaxation::{relaxed_dead_end, RelaxedDeadEnd};
pub use space::{goal_holds, step, unfounded_goal, Applied, StateSpace, StepResult, Unfounded};
pub use symmetry::{Relabelling, Symmetry};

use crate::ground_task::GroundTask;
use crate::policy::Policy;
use del_core::CheckError;
use std::fmt;
use std::time::{Duration, Instant};

/// How knowledge at an empty relation is treated.
#[derive(Copy, Clone, PartialEq, Eq, Debug, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Semantics {
    /// Vacuous knowledge enables nothing (the default).
    #[default]
    Strict,
    /// Plain DEL: K_a φ holds wherever a considers no world possible.
    Lenient,
}

/// The search strategies.
#[derive(Copy, Clone, PartialEq, Eq, Debug, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Strategy {
    /// Breadth-first search for a shortest sequence.
    Bfs,
    /// A* with an admissible heuristic: a shortest sequence.
    Astar,
    /// Greedy best-first search: a sequence, quickly, not necessarily shortest.
    Greedy,
    /// AO*: a conditional policy of least depth, then least size.
    Aostar,
}

impl Strategy {
    /// The name used on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Bfs => "bfs",
            Strategy::Astar => "astar",
            Strategy::Greedy => "greedy",
            Strategy::Aostar => "aostar",
        }
    }

    /// Whether the strategy searches for a sequence (a policy without branches) rather than
    /// a conditional policy: when it finds none, a conditional policy may still exist.
    #[must_use]
    pub fn is_sequential(self) -> bool {
        self != Strategy::Aostar
    }

    /// The strategy with this name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        [
            Strategy::Bfs,
            Strategy::Astar,
            Strategy::Greedy,
            Strategy::Aostar,
        ]
        .into_iter()
        .find(|s| s.name() == name)
    }
}

/// The command-line name (`aostar`, `bfs`, `astar`, `greedy`).
impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A strategy name that is none of `aostar`, `bfs`, `astar`, `greedy`.
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[error("unknown strategy `{0}`: expected aostar, bfs, astar or greedy")]
pub struct UnknownStrategy(String);

/// Reads a strategy by its command-line name.
///
/// ```
/// use del_plan::search::Strategy;
/// assert_eq!("aostar".parse::<Strategy>(), Ok(Strategy::Aostar));
/// assert_eq!(
///     "dfs".parse::<Strategy>().unwrap_err().to_string(),
///     "unknown strategy `dfs`: expected aostar, bfs, astar or greedy"
/// );
/// ```
impl std::str::FromStr for Strategy {
    type Err = UnknownStrategy;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        Strategy::from_name(name).ok_or_else(|| UnknownStrategy(name.to_owned()))
    }
}

/// Why a search stopped before it decided: the limit that was reached, with its value.
#[derive(Clone, PartialEq, Eq, Debug)]
#[non_exhaustive]
pub enum StopReason {
    /// More distinct states than the node limit were generated.
    NodeLimit(usize),
    /// The time limit passed.
    TimeLimit(Duration),
    /// The stored states took more bytes than the memory limit.
    MemoryLimit(usize),
}

impl StopReason {
    /// The limit's short name, as JSON reports it: `nodes`, `time` or `memory`.
    #[must_use]
    pub fn limit(&self) -> &'static str {
        match self {
            StopReason::NodeLimit(_) => "nodes",
            StopReason::TimeLimit(_) => "time",
            StopReason::MemoryLimit(_) => "memory",
        }
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StopReason::NodeLimit(n) => write!(f, "node limit of {n} states reached"),
            StopReason::TimeLimit(d) => write!(f, "time limit of {} ms reached", d.as_millis()),
            StopReason::MemoryLimit(bytes) => {
                write!(f, "memory limit of {bytes} bytes of stored states reached")
            }
        }
    }
}

/// What a planner found.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum Outcome<P> {
    /// A plan.
    Solved(P),
    /// No plan exists (the reachable state space was exhausted).
    Unsolvable,
    /// A limit stopped the search.
    Stopped(StopReason),
}

impl<P> Outcome<P> {
    /// The plan, if one was found.
    pub fn solved(self) -> Option<P> {
        match self {
            Outcome::Solved(p) => Some(p),
            _ => None,
        }
    }
}

/// Counters of a search.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default, serde::Serialize)]
pub struct Stats {
    /// States whose successors were computed.
    pub expansions: usize,
    /// Successor states generated (before duplicates were merged).
    pub generations: usize,
    /// Distinct states met.
    pub states: usize,
    /// Wall-clock time in milliseconds.
    pub millis: u128,
}

/// An action sequence.
#[derive(Clone, PartialEq, Eq, Debug, serde::Serialize)]
pub struct Sequence {
    /// Indices into the task's actions.
    pub actions: Vec<usize>,
    /// Their names.
    pub names: Vec<String>,
}

/// The action names separated by spaces (the form `delkit validate -a` reads), or
/// `(no action: the goal holds initially)` for the empty sequence.
impl fmt::Display for Sequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.names.is_empty() {
            return f.write_str("(no action: the goal holds initially)");
        }
        f.write_str(&self.names.join(" "))
    }
}

impl Sequence {
    /// The sequence as a policy: a chain of nodes that observe no outcome
    /// ([`Policy::chain`]), which validates, prints and draws as any policy does.
    #[must_use]
    pub fn to_policy(&self) -> Policy {
        Policy::chain(self.names.iter().cloned())
    }
}

/// The limits and semantics of a search (by value: `PlannerConfig::new().with_…`).
///
/// # Limits
///
/// Every limit is checked inside an expansion, after each action's successors are built, as
/// well as between expansions, so a search stops within one product update of reaching it,
/// however costly a state is to expand: a node limit of N stops a search with at most N
/// distinct states stored plus the successors of the one action that passed it, a time
/// limit within one product update, and a memory limit once the stored states pass it (as
/// the state table counts them: packed words, an estimate of each larger model, and a few
/// words of bookkeeping per state).
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub struct PlannerConfig {
    semantics: Semantics,
    node_limit: Option<usize>,
    time_limit: Option<Duration>,
    memory_limit: Option<usize>,
    /// The instant the time limit counts from; `None` for when the search starts.
    clock_start: Option<Instant>,
    /// `None` for one.
    threads: Option<usize>,
    /// `None` for the strategy's default (see [`PlannerConfig::with_symmetry`]).
    symmetry: Option<bool>,
    /// Whether the relaxation is skipped (`Default` leaves every technique on).
    no_relaxation: bool,
    /// Whether AO*'s memo of proven-unsolvable states is off.
    no_unsolvable_memo: bool,
    /// Whether AO*'s size phase searches without size bounds.
    no_size_bounds: bool,
    /// Whether breadth-first search's move pruning by commuting actions is off.
    no_commutation: bool,
    /// Whether AO* starts its values from 1 instead of the depth bound.
    no_depth_bound: bool,
}

impl PlannerConfig {
    /// Strict semantics, no limits.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets the semantics.
    #[must_use]
    pub fn with_semantics(mut self, semantics: Semantics) -> Self {
        self.semantics = semantics;
        self
    }

    /// Stops after this many distinct states.
    #[must_use]
    pub fn with_node_limit(mut self, limit: usize) -> Self {
        self.node_limit = Some(limit);
        self
    }

    /// Stops after this much time, counted from when the search starts or from the instant
    /// given to [`with_clock_start`](Self::with_clock_start).
    #[must_use]
    pub fn with_time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

    /// Counts the time limit from `start` instead of from when the search starts: a caller
    /// that loaded and grounded the task first passes the instant it began, so that the
    /// limit covers grounding and the contraction of the initial state too.
    #[must_use]
    pub fn with_clock_start(mut self, start: Instant) -> Self {
        self.clock_start = Some(start);
        self
    }

    /// Stops once the stored states take more than this many bytes (as the state table
    /// counts them; the search's own bookkeeping and the product update being computed
    /// come on top).
    #[must_use]
    pub fn with_memory_limit(mut self, bytes: usize) -> Self {
        self.memory_limit = Some(bytes);
        self
    }

    /// Sets how many threads breadth-first search computes successors on (at least one; one
    /// by default). The result, the statistics and the order in which states are met do not
    /// depend on it; the time does, both ways: on a two-core machine two threads expand
    /// Collaboration-through-Communication's strict states (costly ones) 1.3–1.5 times
    /// faster, and Selective-Communication's (a microsecond each) 1.25 times slower, since
    /// interning stays on one thread.
    ///
    /// Threads need del-plan's `parallel` feature (on by default). Without it the search is
    /// sequential whatever this says: it runs on one thread, with the same result.
    #[must_use]
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = Some(threads.max(1));
        self
    }

    /// Switches symmetry reduction on or off. The search finds the task's automorphisms
    /// (interchangeable agents and objects, from the task's structure, each verified
    /// exactly), stores one representative per orbit of states and applies one action per
    /// orbit of actions at a state its symmetries fix. The outcome, the plan's length and a
    /// policy's depth and size are the same either way; the plan may differ by a symmetry,
    /// and it is mapped back to the task's real actions. Off, every state is its own
    /// representative.
    ///
    /// Unless set, it is on for every strategy. AO*'s last tie-break (the action first in
    /// the task's order) is then over the representatives' actions, so AO* may return a
    /// policy other than the one it finds without, of the same depth and size (its image
    /// under a symmetry of the task).
    #[must_use]
    pub fn with_symmetry(mut self, on: bool) -> Self {
        self.symmetry = Some(on);
        self
    }

    /// Switches every search technique on or off at once: symmetry reduction, the
    /// relaxation, AO*'s unsolvable memo, size bounds and depth bound, and commutation. The
    /// one place that lists them, so that a measurement of "all off" (or of one technique
    /// alone, on top of it) cannot miss a technique added later.
    #[must_use]
    pub fn with_techniques(self, on: bool) -> Self {
        self.with_symmetry(on)
            .with_relaxation(on)
            .with_unsolvable_memo(on)
            .with_size_bounds(on)
            .with_commutation(on)
            .with_depth_bound(on)
    }

    /// Whether symmetry reduction was switched on or off, or `None` for the strategy's
    /// default (see [`with_symmetry`](Self::with_symmetry)).
    #[must_use]
    pub fn symmetry(&self) -> Option<bool> {
        self.symmetry
    }

    /// Whether a search first tries to prove the goal out of reach by the relaxation of
    /// [`relaxed_dead_end`] (on by default): the designated worlds no event can tell apart
    /// and the atoms no usable action can change. It costs one pass over the actions per
    /// round of its fixed point and decides nothing a search would not: switching it off
    /// changes the statistics of an unsolvable task, never an outcome.
    #[must_use]
    pub fn with_relaxation(mut self, on: bool) -> Self {
        self.no_relaxation = !on;
        self
    }

    /// Whether AO* keeps a memo of the states it has proved unsolvable (on by default): a
    /// state none of whose actions is applicable, or each of whose actions has an outcome
    /// proved unsolvable, keeps an infinite value in every later iteration, is never
    /// revised again, and is pruned from the size phase. It changes no outcome, depth or
    /// size.
    #[must_use]
    pub fn with_unsolvable_memo(mut self, on: bool) -> Self {
        self.no_unsolvable_memo = !on;
        self
    }

    /// Whether AO*'s size phase (the smallest policy of the least depth) is a branch and
    /// bound over lower bounds on sizes (on by default): a state's search stops as soon as
    /// its policy could not beat the one its caller has, and the lower bounds (one node per
    /// level of depth still needed, what earlier searches of a state showed) skip actions
    /// before their outcomes are expanded. It changes no outcome and no policy: the first
    /// action of least size is chosen at every node either way (the proof is in the
    /// documentation of AO*'s size phase, `search/aostar.rs`).
    #[must_use]
    pub fn with_size_bounds(mut self, on: bool) -> Self {
        self.no_size_bounds = !on;
        self
    }

    /// Whether AO*'s size phase is bounded by lower bounds on sizes.
    #[must_use]
    pub fn size_bounds(&self) -> bool {
        !self.no_size_bounds
    }

    /// Whether breadth-first search skips, at a state first reached by action `a`, the
    /// actions before `a` in the task's order that commute with it on every state (on by
    /// default; see [`commutation`] for the test and the proof). It meets the same states in
    /// the same order and returns the same plan, with fewer generations (AO* does not prune
    /// so: its states serve every path that reaches them, and orders that commute meet in one
    /// state already). In AO* (without symmetry reduction) it looks up instead
    /// of computing the results of an action that commutes with the one a state was derived
    /// by, where the results at the state it was derived from are known: the same search,
    /// with fewer product updates.
    #[must_use]
    pub fn with_commutation(mut self, on: bool) -> Self {
        self.no_commutation = !on;
        self
    }

    /// Whether breadth-first search's move pruning by commuting actions is on.
    #[must_use]
    pub fn commutation(&self) -> bool {
        !self.no_commutation
    }

    /// Whether AO* estimates a state's depth by the admissible [`depth_bound`] (on by
    /// default) instead of by 1: the layers of actions that must still act, world by world,
    /// before the goal can hold. The least depth, the policy and its size are the same; AO*
    /// expands fewer states, and a state with a world from which no layer leads to the goal
    /// is known unsolvable before it is expanded.
    #[must_use]
    pub fn with_depth_bound(mut self, on: bool) -> Self {
        self.no_depth_bound = !on;
        self
    }

    /// Whether AO*'s depth bound is on.
    #[must_use]
    pub fn depth_bound(&self) -> bool {
        !self.no_depth_bound
    }

    /// Whether the relaxation is on.
    #[must_use]
    pub fn relaxation(&self) -> bool {
        !self.no_relaxation
    }

    /// Whether AO*'s memo of proven-unsolvable states is on.
    #[must_use]
    pub fn unsolvable_memo(&self) -> bool {
        !self.no_unsolvable_memo
    }

    /// The semantics.
    #[must_use]
    pub fn semantics(&self) -> Semantics {
        self.semantics
    }

    /// The node limit, if any.
    #[must_use]
    pub fn node_limit(&self) -> Option<usize> {
        self.node_limit
    }

    /// The time limit, if any.
    #[must_use]
    pub fn time_limit(&self) -> Option<Duration> {
        self.time_limit
    }

    /// The memory limit in bytes, if any.
    #[must_use]
    pub fn memory_limit(&self) -> Option<usize> {
        self.memory_limit
    }

    /// The instant the time limit counts from, if set.
    #[must_use]
    pub fn clock_start(&self) -> Option<Instant> {
        self.clock_start
    }

    /// How many threads breadth-first search uses.
    #[must_use]
    pub fn threads(&self) -> usize {
        self.threads.unwrap_or(1)
    }
}

/// Errors of a search: only a malformed task (a formula or action that does not fit the
/// task's vocabulary).
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SearchError {
    /// The goal or a precondition does not fit the vocabulary.
    #[error("malformed task: {0}")]
    Check(#[from] CheckError),
    /// An action does not fit the task.
    #[error("malformed action: {0}")]
    Event(#[from] del_core::EventError),
}

/// A planner over one task, with limits set egg-style.
///
/// # Example
///
/// ```no_run
/// # fn task() -> del_plan::ground_task::GroundTask { unimplemented!() }
/// use del_plan::search::{Outcome, Planner, PlannerConfig};
/// use std::time::Duration;
///
/// let task = task();
/// let planner = Planner::new(&task, PlannerConfig::new().with_time_limit(Duration::from_secs(10)));
/// match planner.aostar().unwrap() {
///     (Outcome::Solved(policy), stats) => println!("{} nodes after {} expansions", policy.num_nodes(), stats.expansions),
///     (Outcome::Unsolvable, _) => println!("no policy"),
///     (Outcome::Stopped(reason), _) => println!("stopped: {reason}"),
/// }
/// ```
#[derive(Debug)]
pub struct Planner<'t> {
    task: &'t GroundTask,
    config: PlannerConfig,
    progress: Option<std::sync::Arc<SearchProgress>>,
}

impl<'t> Planner<'t> {
    /// A planner for `task`.
    #[must_use]
    pub fn new(task: &'t GroundTask, config: PlannerConfig) -> Self {
        Self {
            task,
            config,
            progress: None,
        }
    }

    /// Publishes the search's counters into `progress` after each expansion, for a reporter
    /// on another thread ([`SearchProgress`]); marks it finished when the search returns.
    #[must_use]
    pub fn with_progress(mut self, progress: std::sync::Arc<SearchProgress>) -> Self {
        self.progress = Some(progress);
        self
    }

    /// Breadth-first search for a shortest sequence after which the goal holds at every
    /// designated world.
    ///
    /// # Errors
    ///
    /// [`SearchError`] for a malformed task.
    pub fn bfs(&self) -> Result<(Outcome<Sequence>, Stats), SearchError> {
        bfs::search(self.task, self.config, self.progress.clone())
    }

    /// A* search for a shortest sequence. The heuristic is 0 at goal states and 1 elsewhere:
    /// admissible and consistent for unit costs, so the sequence is a shortest one.
    ///
    /// # Errors
    ///
    /// [`SearchError`] for a malformed task.
    pub fn astar(&self) -> Result<(Outcome<Sequence>, Stats), SearchError> {
        best_first::search(
            self.task,
            self.config,
            best_first::Weighting::Astar,
            self.progress.clone(),
        )
    }

    /// Greedy best-first search for some sequence, ordered by the number of top-level goal
    /// conjuncts that fail (informative, not admissible: the sequence may not be shortest).
    ///
    /// # Errors
    ///
    /// [`SearchError`] for a malformed task.
    pub fn greedy(&self) -> Result<(Outcome<Sequence>, Stats), SearchError> {
        best_first::search(
            self.task,
            self.config,
            best_first::Weighting::Greedy,
            self.progress.clone(),
        )
    }

    /// AO* search for a conditional policy of least depth, then least size.
    ///
    /// # Errors
    ///
    /// [`SearchError`] for a malformed task.
    pub fn aostar(&self) -> Result<(Outcome<Policy>, Stats), SearchError> {
        aostar::search(self.task, self.config, self.progress.clone())
    }

    /// Runs `strategy` and returns its plan as a policy: AO*'s conditional policy, or the
    /// sequence of the other strategies as a chain ([`Sequence::to_policy`]). One result
    /// model for every strategy.
    ///
    /// # Errors
    ///
    /// [`SearchError`] for a malformed task.
    pub fn policy(&self, strategy: Strategy) -> Result<(Outcome<Policy>, Stats), SearchError> {
        let sequential = match strategy {
            Strategy::Aostar => return self.aostar(),
            Strategy::Bfs => self.bfs()?,
            Strategy::Astar => self.astar()?,
            Strategy::Greedy => self.greedy()?,
        };
        let (outcome, stats) = sequential;
        let outcome = match outcome {
            Outcome::Solved(sequence) => Outcome::Solved(sequence.to_policy()),
            Outcome::Unsolvable => Outcome::Unsolvable,
            Outcome::Stopped(reason) => Outcome::Stopped(reason),
        };
        Ok((outcome, stats))
    }
}
