//! `delkit.load`, `delkit.load_ground_json`, `delkit.Task`, `delkit.Policy` and
//! `delkit.Validation`: planning tasks, their plans and the verdicts on plans.

use crate::error::{Error, Result};
use crate::guard::{detached, guarded};
use crate::loader;
use crate::numbers;
use crate::state::State;
use crate::steps::{self, extract_steps, type_name};
use crate::table;
use del_core::TraceStep;
use del_plan::ground_task::GroundTask;
use del_plan::policy::Policy as RustPolicy;
use del_plan::search::{
    strict_dead_end, Outcome, Planner, PlannerConfig, Semantics, Stats, StopReason, Strategy,
};
use del_plan::validate::{validate_policy, validate_sequence, VacuousStep, Validation as Verdict};
use del_plan::Source;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

/// A path (`str` or `os.PathLike`) or EPDDL text, as `load` takes them.
fn input(what: &str, value: &Bound<'_, PyAny>) -> Result<Source> {
    if let Ok(text) = value.cast::<PyString>() {
        return Ok(loader::source_from_str(what, text.to_string()));
    }
    match value.extract::<PathBuf>() {
        Ok(path) => Ok(Source::path(path)),
        Err(_) => Err(Error::Type(format!(
            "{what}: expected a path or EPDDL text, got {}",
            type_name(value)
        ))),
    }
}

/// Loads a planning task from EPDDL: `domain` and `problem` (and any `libraries`) are paths,
/// or EPDDL text (a string whose first character past spaces and `;` comments is `(`). The
/// built-in `basic` and `intermediate` libraries need not be given.
///
/// Raises `delkit.ParseError` (with `file`, `line`, `column` of the first error and every
/// error in `diagnostics`) when the files do not parse, type-check or ground, and `OSError`
/// (`FileNotFoundError` …) when one cannot be read.
#[pyfunction]
#[pyo3(signature = (domain, problem, libraries = Vec::new()))]
pub fn load(
    py: Python<'_>,
    domain: &Bound<'_, PyAny>,
    problem: &Bound<'_, PyAny>,
    libraries: Vec<Bound<'_, PyAny>>,
) -> Result<Task> {
    let domain = input("domain", domain)?;
    let problem = input("problem", problem)?;
    let libraries = libraries
        .iter()
        .enumerate()
        .map(|(k, l)| input(&format!("library {}", k + 1), l))
        .collect::<Result<Vec<_>>>()?;
    let task = detached(py, move || loader::load(domain, problem, &libraries))?;
    Ok(Task {
        inner: Arc::new(task),
    })
}

/// Loads a task from plank's ground JSON export.
#[pyfunction]
pub fn load_ground_json(py: Python<'_>, path: PathBuf) -> Result<Task> {
    let task = detached(py, move || loader::load_ground_json(&path))?;
    Ok(Task {
        inner: Arc::new(task),
    })
}

/// A ground epistemic planning task: atoms, agents, ground actions (event models), an initial
/// state and a goal.
#[pyclass(module = "delkit", frozen)]
#[derive(Debug)]
pub struct Task {
    pub(crate) inner: Arc<GroundTask>,
}

fn semantics(lenient: bool) -> Semantics {
    if lenient {
        Semantics::Lenient
    } else {
        Semantics::Strict
    }
}

fn stop_tag(reason: &StopReason) -> &'static str {
    #[allow(unreachable_patterns)]
    match reason {
        StopReason::NodeLimit(_) => "node limit",
        StopReason::TimeLimit(_) => "time limit",
        _ => "stopped",
    }
}

/// The error of a search that found no plan.
fn no_plan<P>(outcome: &Outcome<P>, task: &GroundTask, config: PlannerConfig) -> Error {
    match outcome {
        Outcome::Stopped(reason) => Error::Planning {
            reason: stop_tag(reason),
            message: format!("no plan found: the search stopped ({reason})"),
        },
        _ => {
            let message = match strict_dead_end(task) {
                Some(dead_end) if config.semantics() == Semantics::Strict => {
                    let agent = task.vocab.agent_name(dead_end.agent);
                    format!(
                        "unsolvable: the goal needs {agent}'s knowledge at the designated worlds, \
                         where {agent} considers no world possible, and no action can change \
                         that (lenient=True accepts vacuous knowledge)"
                    )
                }
                _ => "unsolvable: no plan reaches the goal".to_owned(),
            };
            Error::Planning {
                reason: "unsolvable",
                message,
            }
        }
    }
}

fn plan(
    task: &GroundTask,
    strategy: Strategy,
    config: PlannerConfig,
) -> Result<(RustPolicy, Stats)> {
    let planner = Planner::new(task, config);
    if strategy == Strategy::Aostar {
        let (outcome, stats) = planner.aostar()?;
        return match outcome {
            Outcome::Solved(policy) => Ok((policy, stats)),
            other => Err(no_plan(&other, task, config)),
        };
    }
    let (outcome, stats) = match strategy {
        Strategy::Bfs => planner.bfs(),
        Strategy::Astar => planner.astar(),
        _ => planner.greedy(),
    }?;
    match outcome {
        Outcome::Solved(sequence) => Ok((RustPolicy::chain(sequence.names.iter().cloned()), stats)),
        other => Err(no_plan(&other, task, config)),
    }
}

/// The task's ground JSON text, delkit's extension included.
fn ground_json_text(task: &GroundTask) -> Result<String> {
    let document = ground_json_value(task)?;
    serde_json::to_string(&document).map_err(|e| Error::Value(format!("ground JSON: {e}")))
}

fn ground_json_value(task: &GroundTask) -> Result<serde_json::Value> {
    let json = del_plan::ground_json::JsonTask {
        task: task.clone(),
        facts: Vec::new(),
        action_types: Vec::new(),
        info: serde_json::Map::new(),
    };
    Ok(del_plan::ground_json::export(&json)?)
}

/// Whether two tasks are the same: the same object, or tasks whose ground JSON documents are
/// equal (tasks the format cannot express are equal only to themselves).
pub(crate) fn same_task(py: Python<'_>, a: &Arc<GroundTask>, b: &Arc<GroundTask>) -> Result<bool> {
    if Arc::ptr_eq(a, b) {
        return Ok(true);
    }
    if (&a.domain, &a.problem) != (&b.domain, &b.problem) {
        return Ok(false);
    }
    let (a, b) = (a.clone(), b.clone());
    detached(py, move || {
        Ok(match (ground_json_value(&a), ground_json_value(&b)) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        })
    })
}

fn vacuous_list<'py>(py: Python<'py>, steps: &[VacuousStep]) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for s in steps {
        let dict = PyDict::new(py);
        dict.set_item("step", s.step)?;
        dict.set_item("action", &s.action)?;
        dict.set_item("agent", &s.agent)?;
        dict.set_item("worlds", &s.worlds)?;
        list.append(dict)?;
    }
    Ok(list)
}

#[pymethods]
impl Task {
    /// The domain's name.
    #[getter]
    fn domain(&self) -> String {
        self.inner.domain.clone()
    }

    /// The problem's name.
    #[getter]
    fn problem(&self) -> String {
        self.inner.problem.clone()
    }

    /// Every ground atom (facts included), as `pred(arg, …)`.
    #[getter]
    fn atoms(&self) -> Vec<String> {
        let vocab = &self.inner.vocab;
        vocab
            .atoms()
            .map(|p| vocab.atom_name(p).to_string())
            .collect()
    }

    /// The ground actions' names, in grounding order.
    #[getter]
    fn actions(&self) -> Vec<String> {
        self.inner
            .actions
            .iter()
            .map(|a| a.name().to_owned())
            .collect()
    }

    /// The agents' names.
    #[getter]
    fn agents(&self) -> Vec<String> {
        let vocab = &self.inner.vocab;
        vocab
            .agents()
            .map(|a| vocab.agent_name(a).to_owned())
            .collect()
    }

    /// The goal, in del-core syntax.
    #[getter]
    fn goal(&self) -> String {
        self.inner.goal.display(&self.inner.vocab).to_string()
    }

    /// The events of `action`, by name (one for an action that does not branch).
    fn events(&self, action: &str) -> Result<Vec<String>> {
        let action = steps::action(&self.inner, action)?;
        Ok((0..action.num_events())
            .map(|e| action.event(del_core::EventId::new(e)).name().to_owned())
            .collect())
    }

    /// The initial state.
    fn initial_state(slf: &Bound<'_, Self>) -> State {
        let task = slf.get();
        State::new(
            task.inner.clone(),
            task.inner.initial.clone(),
            "initial".to_owned(),
        )
        .of_task(slf)
    }

    /// The state after `steps` (as `validate` takes them) from the initial state: a step
    /// `action:event` follows that outcome, a plain step keeps every outcome (the state an
    /// observer who did not see the event is in). Each step must be applicable, strictly unless
    /// `lenient`, else `PlanningError` naming the step.
    #[pyo3(signature = (steps, lenient = false))]
    fn state_after(
        slf: &Bound<'_, Self>,
        steps: &Bound<'_, PyAny>,
        lenient: bool,
    ) -> Result<State> {
        let (py, this) = (slf.py(), slf.get());
        let steps = extract_steps(steps)?;
        let task = this.inner.clone();
        let (model, label) = detached(py, move || {
            let mut model = task.initial.clone();
            let mut label = "initial".to_owned();
            for (k, step) in steps.iter().enumerate() {
                let context = format!("step {}", k + 1);
                let action = steps::action(&task, &step.action).map_err(|e| e.context(&context))?;
                let event = step
                    .event
                    .as_deref()
                    .map(|e| steps::event(action, e))
                    .transpose()
                    .map_err(|e| e.context(&context))?;
                let (next, next_label) = crate::state::apply(&task, &model, action, event, lenient)
                    .map_err(|e| e.context(&context))?;
                model = next;
                label = next_label;
            }
            Ok((model, label))
        })?;
        Ok(State::new(this.inner.clone(), model, label).of_task(slf))
    }

    /// Plans for the goal. `strategy` is `aostar` (a conditional policy), `bfs`, `astar` or
    /// `greedy` (a sequence, returned as a policy without branches). Strict semantics unless
    /// `lenient`; `node_limit` bounds the distinct states, `time_limit` the seconds;
    /// `threads` is for breadth-first search (same plan on any number).
    ///
    /// Raises `PlanningError` (with `reason` `unsolvable`, `node limit` or `time limit`) when
    /// no plan is found. The GIL is released while the planner runs.
    #[pyo3(signature = (strategy = "aostar", lenient = false, node_limit = None, time_limit = None, threads = None))]
    fn plan(
        &self,
        py: Python<'_>,
        strategy: &str,
        lenient: bool,
        node_limit: Option<&Bound<'_, PyAny>>,
        time_limit: Option<&Bound<'_, PyAny>>,
        threads: Option<&Bound<'_, PyAny>>,
    ) -> Result<Policy> {
        let chosen = Strategy::from_name(strategy).ok_or_else(|| {
            Error::Value(format!(
                "strategy: unknown strategy `{strategy}` (expected aostar, bfs, astar or greedy)"
            ))
        })?;
        let mut config = PlannerConfig::new().with_semantics(semantics(lenient));
        if let Some(n) = node_limit {
            config = config.with_node_limit(numbers::positive(n, "node_limit")?);
        }
        if let Some(seconds) = time_limit {
            let seconds = numbers::real(seconds, "time_limit")?;
            let limit = Duration::try_from_secs_f64(seconds).map_err(|_| {
                Error::Value(format!(
                    "time_limit: expected a non-negative number of seconds, got {seconds}"
                ))
            })?;
            config = config.with_time_limit(limit);
        }
        if let Some(t) = threads {
            config = config.with_threads(numbers::positive(t, "threads")?);
        }
        let task = self.inner.clone();
        let (policy, stats) = detached(py, move || plan(&task, chosen, config))?;
        Ok(Policy {
            inner: policy,
            stats,
            strategy: chosen.name(),
        })
    }

    /// Validates a plan by replaying it from the initial state: `actions` is a `Policy`, or a
    /// sequence of steps (`"action"`, `"action:event"` to follow one outcome, or
    /// `(action, event)`). Strict unless `lenient`. Unknown actions or events raise
    /// `UnknownNameError`; an invalid plan is a `Validation` whose `valid` is False.
    #[pyo3(signature = (actions, lenient = false))]
    fn validate(
        &self,
        py: Python<'_>,
        actions: &Bound<'_, PyAny>,
        lenient: bool,
    ) -> Result<Validation> {
        let task = self.inner.clone();
        let verdict = if let Ok(policy) = actions.cast::<Policy>() {
            let policy = policy.get().inner.clone();
            detached(py, move || {
                Ok(validate_policy(&task, &policy, semantics(lenient))?)
            })?
        } else {
            let steps = extract_steps(actions)?;
            detached(py, move || {
                Ok(validate_sequence(&task, &steps, semantics(lenient))?)
            })?
        };
        Ok(Validation { inner: verdict })
    }

    /// The knowledge table along `steps` (as `validate` takes them): one row per state, the
    /// initial one first, as `State.knowledge_table` gives it. Each step must be applicable
    /// (plain DEL, as the report's tables are computed), else `PlanningError`.
    #[pyo3(signature = (steps, family, groups = Vec::new(), agents = None))]
    fn trace<'py>(
        &self,
        py: Python<'py>,
        steps: &Bound<'py, PyAny>,
        family: &str,
        groups: Vec<Vec<String>>,
        agents: Option<Vec<String>>,
    ) -> Result<Bound<'py, PyList>> {
        let steps = extract_steps(steps)?;
        let task = self.inner.clone();
        let table = table::table(&task.vocab, family, agents, groups)?;
        let table = detached(py, move || {
            let mut resolved = Vec::with_capacity(steps.len());
            for (k, step) in steps.iter().enumerate() {
                let context = format!("step {}", k + 1);
                let action = steps::action(&task, &step.action).map_err(|e| e.context(&context))?;
                let outcome = step
                    .event
                    .as_deref()
                    .map(|e| steps::event(action, e))
                    .transpose()
                    .map_err(|e| e.context(&context))?;
                resolved.push(TraceStep { action, outcome });
            }
            Ok(del_core::trace(&task.initial, &resolved, table)?.0)
        })?;
        let rows = PyList::empty(py);
        for row in table.rows() {
            rows.append(
                table::row_dict(py, table.headers(), row)
                    .map_err(|e| Error::Value(e.to_string()))?,
            )
            .map_err(|e| Error::Value(e.to_string()))?;
        }
        Ok(rows)
    }

    /// The task as plank's ground JSON text, with delkit's extension (each atom's predicate
    /// and arguments, the update's semantics) so that `Task.from_ground_json` reads back the
    /// same task. Action types are not part of a task and are written empty. Raises
    /// `ValueError` for a formula the format cannot express (distributed knowledge, dynamic
    /// modalities).
    fn to_ground_json(&self, py: Python<'_>) -> Result<String> {
        let task = self.inner.clone();
        detached(py, move || ground_json_text(&task))
    }

    /// A task from ground JSON text (`to_ground_json`'s, or plank's export); a document that
    /// is not one raises `delkit.ParseError` naming the JSON path of the culprit.
    #[staticmethod]
    fn from_ground_json(py: Python<'_>, text: String) -> Result<Task> {
        let task = detached(py, move || {
            Ok(del_plan::ground_json::import_str(&text)
                .map_err(|e| Error::parse_whole(format!("ground JSON: {e}"), None))?
                .task)
        })?;
        Ok(Task {
            inner: Arc::new(task),
        })
    }

    /// Pickling through the ground JSON text (`to_ground_json`), which reads back as an equal
    /// task.
    fn __reduce__<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let rebuild = py
            .import("delkit._lib")?
            .getattr("Task")?
            .getattr("from_ground_json")?;
        let text = self.to_ground_json(py)?;
        Ok((rebuild, (text,)).into_pyobject(py)?.into_any())
    }

    /// Tasks are immutable: a copy is the task itself.
    fn __copy__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// Tasks are immutable: a deep copy is the task itself.
    fn __deepcopy__(slf: Py<Self>, _memo: &Bound<'_, PyAny>) -> Py<Self> {
        slf
    }

    /// The same task: equal names, atoms, agents, actions (events, preconditions, effects,
    /// observability), initial state, goal and update semantics, as their ground JSON says.
    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> Result<bool> {
        match other.cast::<Task>() {
            Ok(other) => same_task(py, &self.inner, &other.get().inner),
            Err(_) => Ok(false),
        }
    }

    /// A hash consistent with `==`: of the names and the sizes.
    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        let t = &*self.inner;
        (&t.domain, &t.problem, t.vocab.num_atoms(), t.actions.len()).hash(&mut hasher);
        (t.vocab.num_agents(), t.initial.num_worlds()).hash(&mut hasher);
        hasher.finish()
    }

    fn __repr__(&self) -> String {
        format!(
            "Task(domain={:?}, problem={:?}, atoms={}, actions={}, agents={})",
            self.inner.domain,
            self.inner.problem,
            self.inner.vocab.num_atoms(),
            self.inner.actions.len(),
            self.inner.vocab.num_agents()
        )
    }
}

/// A plan: a conditional policy (a DAG of action nodes whose edges are the observed outcomes)
/// or, from a sequential strategy, a chain.
#[pyclass(module = "delkit", frozen)]
#[derive(Debug)]
pub struct Policy {
    pub(crate) inner: RustPolicy,
    stats: Stats,
    strategy: &'static str,
}

impl Policy {
    /// A policy planned elsewhere (the warehouse mission's), with its search's counters.
    pub(crate) fn from_rust(inner: RustPolicy, stats: Stats, strategy: &'static str) -> Self {
        Self {
            inner,
            stats,
            strategy,
        }
    }
}

#[pymethods]
impl Policy {
    /// The number of action nodes.
    #[getter]
    fn nodes(&self) -> usize {
        self.inner.num_nodes()
    }

    /// The length of the longest branch.
    #[getter]
    fn depth(&self) -> usize {
        self.inner.depth()
    }

    /// The number of goal leaves.
    #[getter]
    fn leaves(&self) -> usize {
        self.inner.num_leaves()
    }

    /// The search's counters: `strategy`, `expansions`, `generations`, `states`, `millis`,
    /// and the policy's `nodes`, `depth`, `leaves`.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("strategy", self.strategy)?;
        d.set_item("expansions", self.stats.expansions)?;
        d.set_item("generations", self.stats.generations)?;
        d.set_item("states", self.stats.states)?;
        d.set_item("millis", self.stats.millis)?;
        d.set_item("nodes", self.inner.num_nodes())?;
        d.set_item("depth", self.inner.depth())?;
        d.set_item("leaves", self.inner.num_leaves())?;
        Ok(d)
    }

    /// Every root-to-leaf branch, left to right, as steps `"action"` or `"action:event"`
    /// (what `Task.validate` and `Task.trace` take).
    fn branches(&self) -> Vec<Vec<String>> {
        self.inner
            .leaves_paths()
            .iter()
            .map(|path| path.iter().map(ToString::to_string).collect())
            .collect()
    }

    /// The policy in Graphviz DOT, drawn like the report's Figure 1.
    fn to_dot(&self) -> String {
        self.inner.to_dot()
    }

    /// The policy as JSON text (`root` and `nodes`, as `delkit plan --json` writes it).
    fn to_json(&self) -> Result<String> {
        guarded(|| {
            serde_json::to_string(&self.inner.to_json())
                .map_err(|e| Error::Value(format!("policy: {e}")))
        })
    }

    /// A policy from its JSON text (`to_json`'s, `delkit plan --json`'s); a document that is
    /// not a policy raises `delkit.ParseError`. Its `stats` are empty (the search is not part
    /// of the JSON).
    #[staticmethod]
    fn from_json(text: &str) -> Result<Self> {
        let inner = RustPolicy::from_json(text)
            .map_err(|e| Error::parse_whole(format!("policy JSON: {e}"), None))?;
        Ok(Policy::from_rust(inner, Stats::default(), "json"))
    }

    /// Pickling through the JSON form, with the strategy's name and the search's counters.
    fn __reduce__<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let rebuild = py
            .import("delkit._lib")?
            .getattr("Policy")?
            .getattr("_from_pickle")?;
        let s = &self.stats;
        let counters = (s.expansions, s.generations, s.states, s.millis);
        let args = (self.to_json()?, self.strategy, counters);
        Ok((rebuild, args).into_pyobject(py)?.into_any())
    }

    /// The inverse of `__reduce__`.
    #[staticmethod]
    fn _from_pickle(
        json: &str,
        strategy: &str,
        counters: (usize, usize, usize, u128),
    ) -> Result<Self> {
        let mut policy = Policy::from_json(json)?;
        policy.strategy = Strategy::from_name(strategy).map_or("json", Strategy::name);
        let (expansions, generations, states, millis) = counters;
        policy.stats = Stats {
            expansions,
            generations,
            states,
            millis,
        };
        Ok(policy)
    }

    /// The same plan: equal nodes, actions, outcomes and branches (the search's counters are
    /// not compared).
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Policy>()
            .is_ok_and(|other| other.get().inner == self.inner)
    }

    /// A hash consistent with `==`.
    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        let p = &self.inner;
        (p.num_nodes(), p.depth(), p.num_leaves(), p.root).hash(&mut hasher);
        hasher.finish()
    }

    /// Policies are immutable: a copy is the policy itself.
    fn __copy__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// Policies are immutable: a deep copy is the policy itself.
    fn __deepcopy__(slf: Py<Self>, _memo: &Bound<'_, PyAny>) -> Py<Self> {
        slf
    }

    /// SVG for notebooks (None when Graphviz's `dot` is not installed).
    fn _repr_svg_(&self, py: Python<'_>) -> Option<String> {
        let dot = self.inner.to_dot();
        py.detach(move || crate::display::graphviz_svg(&dot))
    }

    fn __repr__(&self) -> String {
        format!(
            "Policy(nodes={}, depth={}, leaves={}, strategy={:?})",
            self.inner.num_nodes(),
            self.inner.depth(),
            self.inner.num_leaves(),
            self.strategy
        )
    }
}

/// The verdict on a plan; true in a boolean context exactly when the plan is valid.
#[pyclass(module = "delkit", frozen)]
#[derive(Debug)]
pub struct Validation {
    inner: Verdict,
}

#[pymethods]
impl Validation {
    /// Whether the plan is valid under the semantics asked for.
    #[getter]
    fn valid(&self) -> bool {
        self.inner.valid
    }

    /// Why: the first problem, or what was checked.
    #[getter]
    fn reason(&self) -> String {
        self.inner.reason.clone()
    }

    /// Every step applicable only through an agent that considers no world possible: dicts
    /// with `step` (1-based), `action`, `agent`, `worlds` (the designated worlds concerned).
    /// Reported in both semantics; it makes the plan invalid only in strict semantics.
    #[getter]
    fn vacuous<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        vacuous_list(py, &self.inner.vacuous)
    }

    /// Every step applicable only through a false belief, in the same form.
    #[getter]
    fn false_beliefs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        vacuous_list(py, &self.inner.false_beliefs)
    }

    fn __bool__(&self) -> bool {
        self.inner.valid
    }

    /// The same verdict: validity, reason and the same steps reported.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Validation>()
            .is_ok_and(|other| other.get().inner == self.inner)
    }

    /// A hash consistent with `==`.
    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        (self.inner.valid, &self.inner.reason).hash(&mut hasher);
        (self.inner.vacuous.len(), self.inner.false_beliefs.len()).hash(&mut hasher);
        hasher.finish()
    }

    /// Pickling as its fields.
    fn __reduce__<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let rebuild = py
            .import("delkit._lib")?
            .getattr("Validation")?
            .getattr("_from_pickle")?;
        let steps = |steps: &[VacuousStep]| -> Vec<(usize, String, String, Vec<String>)> {
            steps
                .iter()
                .map(|s| (s.step, s.action.clone(), s.agent.clone(), s.worlds.clone()))
                .collect()
        };
        let v = &self.inner;
        let args = (
            v.valid,
            v.reason.clone(),
            steps(&v.vacuous),
            steps(&v.false_beliefs),
        );
        Ok((rebuild, args).into_pyobject(py)?.into_any())
    }

    /// The inverse of `__reduce__`.
    #[staticmethod]
    fn _from_pickle(
        valid: bool,
        reason: String,
        vacuous: Vec<(usize, String, String, Vec<String>)>,
        false_beliefs: Vec<(usize, String, String, Vec<String>)>,
    ) -> Self {
        let steps = |steps: Vec<(usize, String, String, Vec<String>)>| -> Vec<VacuousStep> {
            steps
                .into_iter()
                .map(|(step, action, agent, worlds)| VacuousStep {
                    step,
                    action,
                    agent,
                    worlds,
                })
                .collect()
        };
        Validation {
            inner: Verdict {
                valid,
                reason,
                vacuous: steps(vacuous),
                false_beliefs: steps(false_beliefs),
            },
        }
    }

    /// Verdicts are immutable: a copy is the verdict itself.
    fn __copy__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// Verdicts are immutable: a deep copy is the verdict itself.
    fn __deepcopy__(slf: Py<Self>, _memo: &Bound<'_, PyAny>) -> Py<Self> {
        slf
    }

    fn __repr__(&self) -> String {
        format!(
            "Validation(valid={}, reason={:?}, vacuous={}, false_beliefs={})",
            if self.inner.valid { "True" } else { "False" },
            self.inner.reason,
            self.inner.vacuous.len(),
            self.inner.false_beliefs.len()
        )
    }
}
