//! `delkit.State`: an epistemic state of a task (a multi-pointed Kripke model) and what can be
//! asked of it.

use crate::error::{Error, Result};
use crate::guard::{detached, guarded};
use crate::plan::Task;
use crate::steps;
use crate::table;
use del_core::{KripkeModel, WorldSet};
use del_plan::ground_task::GroundTask;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList};
use std::sync::Arc;

/// An epistemic state: worlds, the agents' relations, the designated worlds.
///
/// States are immutable; `apply` returns new ones. A state belongs to the task it came
/// from, whose atoms, agents and actions its methods name.
#[pyclass(module = "delkit", frozen)]
pub struct State {
    pub(crate) task: Arc<GroundTask>,
    /// The Python `Task` of `task`, made on first use when the state was not made by one.
    /// Every state derived from this one shares it, so that pickling many states of one task
    /// writes the task once (pickle keeps one copy of an object it meets twice), and their
    /// copies share one task again.
    task_object: PyOnceLock<Py<Task>>,
    pub(crate) model: Arc<KripkeModel>,
    /// What led here: `initial`, an action, `action → event`.
    pub(crate) label: String,
}

impl std::fmt::Debug for State {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("State")
            .field("problem", &self.task.problem)
            .field("model", &self.model)
            .field("label", &self.label)
            .finish_non_exhaustive()
    }
}

impl State {
    pub(crate) fn new(task: Arc<GroundTask>, model: KripkeModel, label: String) -> Self {
        Self {
            task,
            task_object: PyOnceLock::new(),
            model: Arc::new(model),
            label,
        }
    }

    /// This state, as one of the Python task `task` (whose task it must be).
    pub(crate) fn of_task(self, task: &Bound<'_, Task>) -> Self {
        debug_assert!(Arc::ptr_eq(&task.get().inner, &self.task));
        let _ = self.task_object.set(task.py(), task.clone().unbind());
        self
    }

    /// The Python task of this state.
    fn task_object<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, Task>> {
        let task = self.task_object.get_or_try_init(py, || {
            Py::new(
                py,
                Task {
                    inner: self.task.clone(),
                },
            )
        })?;
        Ok(task.bind(py).clone())
    }

    fn formula(&self, text: &str) -> Result<del_core::Formula> {
        Ok(del_core::parse::ParseContext::new(&self.task.vocab)
            .with_actions(&self.task.actions)
            .parse(text)?)
    }

    fn names(&self, worlds: &WorldSet) -> Vec<String> {
        worlds
            .iter()
            .map(|w| self.model.world_name(w).into_owned())
            .collect()
    }
}

/// Whether `formula` holds at every designated world, strictly (on knowledge that is neither
/// vacuous nor false where it is used) or in plain DEL.
pub(crate) fn satisfies(
    model: &KripkeModel,
    formula: &del_core::Formula,
    lenient: bool,
) -> Result<bool> {
    if lenient {
        return Ok(model.satisfies(formula)?);
    }
    let extension = model.strict_extension(formula)?;
    Ok(model.designated().iter().all(|w| extension.contains(w)))
}

#[pymethods]
impl State {
    /// The number of worlds.
    #[getter]
    fn worlds(&self) -> usize {
        self.model.num_worlds()
    }

    /// The number of designated worlds.
    #[getter]
    fn designated(&self) -> usize {
        self.model.designated().len()
    }

    /// The names of the worlds, in order.
    #[getter]
    fn world_names(&self) -> Vec<String> {
        self.model
            .worlds()
            .map(|w| self.model.world_name(w).into_owned())
            .collect()
    }

    /// The names of the designated worlds.
    #[getter]
    fn designated_worlds(&self) -> Vec<String> {
        self.names(self.model.designated())
    }

    /// The task this state belongs to (the same object for every state reached from one
    /// task's `initial_state`).
    #[getter]
    fn task<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, Task>> {
        self.task_object(py)
    }

    /// What led to this state: `initial`, an action, or `action → event`.
    #[getter]
    fn label(&self) -> String {
        self.label.clone()
    }

    /// The atoms true at world `world` (an index or a name).
    fn true_atoms(&self, world: &Bound<'_, PyAny>) -> Result<Vec<String>> {
        let w = self.world(world)?;
        let vocab = &self.task.vocab;
        Ok(self
            .model
            .true_atoms(w)
            .map(|p| vocab.atom_name(p).to_string())
            .collect())
    }

    /// Whether `formula` (del-core syntax, e.g. `K carrier open(t2)`) holds at every designated
    /// world. Strict by default: knowledge that holds only because an agent considers no world
    /// possible, or that is false where it is used, does not count; `lenient=True` is plain DEL.
    #[pyo3(signature = (formula, lenient = false))]
    fn holds(&self, py: Python<'_>, formula: &str, lenient: bool) -> Result<bool> {
        let formula = guarded(|| self.formula(formula))?;
        let model = self.model.clone();
        detached(py, move || satisfies(&model, &formula, lenient))
    }

    /// Whether `action` can be applied here (strictly unless `lenient`).
    #[pyo3(signature = (action, lenient = false))]
    fn applicable(&self, py: Python<'_>, action: &str, lenient: bool) -> Result<bool> {
        let task = self.task.clone();
        let model = self.model.clone();
        let action = action.to_owned();
        detached(py, move || {
            let action = steps::action(&task, &action)?;
            let prepared = model.prepare();
            Ok(if lenient {
                prepared.applicability(action)?.is_applicable()
            } else {
                prepared.strictly_applicable(action)?
            })
        })
    }

    /// Applies `action` by product update.
    ///
    /// With `outcome` (an event name) returns the state after that outcome. Without, returns
    /// the state when the action does not branch, and a list of states, one per outcome in
    /// event order, when it does (a sensing action whose events occur at different designated
    /// worlds). Raises `PlanningError` when the action is not applicable (strictly unless
    /// `lenient`), or the outcome does not occur.
    #[pyo3(signature = (action, outcome = None, lenient = false))]
    fn apply(
        &self,
        py: Python<'_>,
        action: &str,
        outcome: Option<&str>,
        lenient: bool,
    ) -> Result<Py<PyAny>> {
        let task = self.task.clone();
        let model = self.model.clone();
        let (name, outcome_name) = (action.to_owned(), outcome.map(str::to_owned));
        let states = detached(py, move || {
            let action = steps::action(&task, &name)?;
            let wanted = outcome_name
                .as_deref()
                .map(|e| steps::event(action, e))
                .transpose()?;
            let update = checked_update(&task, &model, action, lenient)?;
            if let Some(event) = wanted {
                return Ok(vec![self::outcome(&update, action, event)?]);
            }
            let outcomes = update.outcomes();
            if outcomes.len() == 1 {
                return Ok(vec![(name.clone(), update.model)]);
            }
            let label =
                |event: del_core::EventId| format!("{name} → {}", action.event(event).name());
            Ok(outcomes
                .into_iter()
                .map(|o| (label(o.event), o.model))
                .collect())
        })?;
        let branches = states.len() > 1 || outcome.is_some();
        let task_object = self.task_object(py)?;
        let mut made: Vec<State> = states
            .into_iter()
            .map(|(label, model)| State::new(self.task.clone(), model, label).of_task(&task_object))
            .collect();
        let result = if branches && outcome.is_none() {
            PyList::new(py, made)
                .map_err(|e| Error::Value(e.to_string()))?
                .into_any()
                .unbind()
        } else {
            let one = made
                .pop()
                .ok_or_else(|| Error::Panic("no state".to_owned()))?;
            Py::new(py, one)
                .map_err(|e| Error::Value(e.to_string()))?
                .into_any()
        };
        Ok(result)
    }

    /// This state's row of a knowledge table: the values of `family` (a predicate such as
    /// `open`, or a pattern such as `covers(?, t1)`) true at some world each agent (every agent
    /// when `agents` is None) and each group's distributed knowledge considers possible from
    /// the designated worlds. Keys: `after`, `worlds`, `designated`, then one per column
    /// (agent names, `D{a,b}` for groups).
    #[pyo3(signature = (family, agents = None, groups = Vec::new()))]
    fn knowledge_table<'py>(
        &self,
        py: Python<'py>,
        family: &str,
        agents: Option<Vec<String>>,
        groups: Vec<Vec<String>>,
    ) -> Result<Bound<'py, PyDict>> {
        let mut table = guarded(|| table::table(&self.task.vocab, family, agents, groups))?;
        let (label, model) = (self.label.clone(), self.model.clone());
        // The row's knowledge is computed over every world reachable from the designated ones.
        let table = detached(py, move || {
            table.push(label, &model);
            Ok(table)
        })?;
        let row = table
            .rows()
            .first()
            .ok_or_else(|| Error::Panic("empty table".to_owned()))?;
        table::row_dict(py, table.headers(), row).map_err(|e| Error::Value(e.to_string()))
    }

    /// Where knowledge can hold vacuously: one dict per agent whose relation is empty at some
    /// world reachable from the designated ones, with `agent`, `worlds` (names) and
    /// `designated` (those of them that are designated).
    fn vacuity<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyList>> {
        let model = self.model.clone();
        let audit = detached(py, move || Ok(model.vacuity_audit()))?;
        let vocab = &self.task.vocab;
        let list = PyList::empty(py);
        let build = || -> PyResult<()> {
            for agent in vocab.agents() {
                let mine: Vec<_> = audit.iter().filter(|e| e.agent == agent).collect();
                if mine.is_empty() {
                    continue;
                }
                let dict = PyDict::new(py);
                dict.set_item("agent", vocab.agent_name(agent))?;
                let name = |w| self.model.world_name(w).into_owned();
                dict.set_item(
                    "worlds",
                    mine.iter().map(|e| name(e.world)).collect::<Vec<_>>(),
                )?;
                dict.set_item(
                    "designated",
                    mine.iter()
                        .filter(|e| e.designated)
                        .map(|e| name(e.world))
                        .collect::<Vec<_>>(),
                )?;
                list.append(dict)?;
            }
            Ok(())
        };
        build().map_err(|e| Error::Value(e.to_string()))?;
        Ok(list)
    }

    /// Whether every agent's relation is an equivalence (the model is S5).
    fn is_s5(&self, py: Python<'_>) -> Result<bool> {
        let model = self.model.clone();
        detached(py, move || Ok(model.is_s5()))
    }

    /// The state in Graphviz DOT.
    fn to_dot(&self, py: Python<'_>) -> Result<String> {
        let model = self.model.clone();
        detached(py, move || Ok(model.to_dot()))
    }

    /// SVG for notebooks (None when Graphviz's `dot` is not installed).
    fn _repr_svg_(&self, py: Python<'_>) -> Option<String> {
        let dot = self.model.to_dot();
        py.detach(move || crate::display::graphviz_svg(&dot))
    }

    /// The same state of the same task: equal worlds in the same order (names, valuations),
    /// relations and designated worlds. The label (how it was reached) is not compared.
    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> Result<bool> {
        let Ok(other) = other.cast::<State>() else {
            return Ok(false);
        };
        let other = other.get();
        if Arc::ptr_eq(&self.model, &other.model) {
            return Ok(true);
        }
        Ok(same_model(&self.model, &other.model)
            && crate::plan::same_task(py, &self.task, &other.task)?)
    }

    /// A hash consistent with `==`.
    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        let m = &*self.model;
        (m.num_worlds(), m.designated().len(), &self.task.problem).hash(&mut hasher);
        hasher.finish()
    }

    /// Pickling as its task (through its ground JSON), its worlds (name and true atoms), each
    /// agent's edges, its designated worlds and its label.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyAny>> {
        let py = slf.py();
        let this = slf.get();
        let rebuild = py
            .import("delkit._lib")?
            .getattr("State")?
            .getattr("_from_pickle")?;
        let m = &*this.model;
        let worlds: Vec<(String, Vec<usize>)> = m
            .worlds()
            .map(|w| {
                let atoms = m.true_atoms(w).map(|p| p.index()).collect();
                (m.world_name(w).into_owned(), atoms)
            })
            .collect();
        let edges: Vec<Vec<(usize, usize)>> = this
            .task
            .vocab
            .agents()
            .map(|a| {
                m.relation(a)
                    .edges()
                    .map(|(u, v)| (u.index(), v.index()))
                    .collect()
            })
            .collect();
        let designated: Vec<usize> = m.designated().iter().map(|w| w.index()).collect();
        let args = (
            this.task_object(py)?,
            worlds,
            edges,
            designated,
            this.label.clone(),
        );
        Ok((rebuild, args).into_pyobject(py)?.into_any())
    }

    /// The inverse of `__reduce__`: a model rebuilt over the task's vocabulary, refused with
    /// `ValueError` when the parts do not make one (an atom, agent or world out of range).
    #[staticmethod]
    fn _from_pickle(
        task: &Bound<'_, Task>,
        worlds: Vec<(String, Vec<usize>)>,
        edges: Vec<Vec<(usize, usize)>>,
        designated: Vec<usize>,
        label: String,
    ) -> Result<State> {
        let inner = task.get().inner.clone();
        let model = guarded(|| rebuild_model(&inner, &worlds, &edges, &designated))?;
        Ok(State::new(inner, model, label).of_task(task))
    }

    /// States are immutable: a copy is the state itself.
    fn __copy__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// States are immutable: a deep copy is the state itself.
    fn __deepcopy__(slf: Py<Self>, _memo: &Bound<'_, PyAny>) -> Py<Self> {
        slf
    }

    fn __repr__(&self) -> String {
        format!(
            "State(worlds={}, designated={}, label={:?})",
            self.model.num_worlds(),
            self.model.designated().len(),
            self.label
        )
    }
}

impl State {
    fn world(&self, world: &Bound<'_, PyAny>) -> Result<del_core::WorldId> {
        if let Ok(name) = world.extract::<String>() {
            return self.model.world_by_name(&name).ok_or_else(|| {
                Error::UnknownName(format!("the state has no world named `{name}`"))
            });
        }
        let index = crate::numbers::natural(world, "world").map_err(|e| match e {
            Error::Type(_) => Error::Type(format!(
                "world: expected an index or a name, got {}",
                steps::type_name(world)
            )),
            other => other,
        })?;
        if index < self.model.num_worlds() {
            return Ok(del_core::WorldId::new(index));
        }
        Err(Error::Value(format!(
            "world {index} out of range (the state has {} worlds)",
            self.model.num_worlds()
        )))
    }
}

/// Whether two models are the same world for world: names, valuations, every agent's edges,
/// designated worlds.
fn same_model(a: &KripkeModel, b: &KripkeModel) -> bool {
    let (va, vb) = (a.vocab(), b.vocab());
    if a.num_worlds() != b.num_worlds()
        || va.num_agents() != vb.num_agents()
        || a.designated() != b.designated()
    {
        return false;
    }
    let worlds_agree = a.worlds().all(|w| {
        a.world_name(w) == b.world_name(w)
            && a.true_atoms(w)
                .map(|p| va.atom_name(p))
                .eq(b.true_atoms(w).map(|p| vb.atom_name(p)))
    });
    worlds_agree
        && va
            .agents()
            .all(|g| a.relation(g).edges().eq(b.relation(g).edges()))
}

/// A model of `task` from its parts (as `State.__reduce__` writes them).
fn rebuild_model(
    task: &GroundTask,
    worlds: &[(String, Vec<usize>)],
    edges: &[Vec<(usize, usize)>],
    designated: &[usize],
) -> Result<KripkeModel> {
    let vocab = &task.vocab;
    let out_of_range = |what: &str, index: usize, count: usize| {
        Error::Value(format!(
            "state: {what} {index} out of range (there are {count})"
        ))
    };
    if edges.len() != vocab.num_agents() {
        return Err(Error::Value(format!(
            "state: {} relations for {} agents",
            edges.len(),
            vocab.num_agents()
        )));
    }
    let mut builder = del_core::ModelBuilder::new(vocab.clone());
    for (name, atoms) in worlds {
        if let Some(&p) = atoms.iter().find(|&&p| p >= vocab.num_atoms()) {
            return Err(out_of_range("atom", p, vocab.num_atoms()));
        }
        builder.add_named_world(name, atoms.iter().map(|&p| del_core::AtomId::new(p)));
    }
    let world = |w: usize| {
        (w < worlds.len())
            .then(|| del_core::WorldId::new(w))
            .ok_or_else(|| out_of_range("world", w, worlds.len()))
    };
    for (agent, pairs) in vocab.agents().zip(edges) {
        for &(u, v) in pairs {
            builder.add_edge(agent, world(u)?, world(v)?);
        }
    }
    for &w in designated {
        builder.designate(world(w)?);
    }
    builder
        .build()
        .map_err(|e| Error::Value(format!("state: {e}")))
}

fn not_applicable(action: &str, how: &str) -> Error {
    Error::Planning {
        reason: "not applicable",
        message: format!("{action} is not applicable in this state ({how})"),
    }
}

/// One step of product update as `Task.state_after` takes it: the state after `event` when
/// given (an error when it does not occur), else after the whole update; with its label.
pub(crate) fn apply(
    task: &GroundTask,
    model: &KripkeModel,
    action: &del_core::EventModel,
    event: Option<del_core::EventId>,
    lenient: bool,
) -> Result<(KripkeModel, String)> {
    let update = checked_update(task, model, action, lenient)?;
    let name = action.name();
    match event {
        None => Ok((update.model, name.to_owned())),
        Some(event) => outcome(&update, action, event).map(|(label, m)| (m, label)),
    }
}

/// The product update of `action`, or `PlanningError` saying why it is not applicable
/// (strictly unless `lenient`).
fn checked_update(
    task: &GroundTask,
    model: &KripkeModel,
    action: &del_core::EventModel,
    lenient: bool,
) -> Result<del_core::Update> {
    let name = action.name();
    let prepared = model.prepare();
    if !prepared.applicability(action)?.is_applicable() {
        return Err(not_applicable(
            name,
            "some designated world admits none of its designated events",
        ));
    }
    if !lenient && !prepared.strictly_applicable(action)? {
        return Err(not_applicable(
            name,
            "its precondition holds only on vacuous or false knowledge; \
             lenient=True applies it in plain DEL",
        ));
    }
    prepared
        .update_with(action, task.update)?
        .ok_or_else(|| not_applicable(name, "some designated world admits none of its events"))
}

/// The outcome of `event` in `update`, labelled `action → event`.
fn outcome(
    update: &del_core::Update,
    action: &del_core::EventModel,
    event: del_core::EventId,
) -> Result<(String, KripkeModel)> {
    let (name, event_name) = (action.name(), action.event(event).name());
    update
        .outcomes()
        .into_iter()
        .find(|o| o.event == event)
        .map(|o| (format!("{name} → {event_name}"), o.model))
        .ok_or_else(|| Error::Planning {
            reason: "not applicable",
            message: format!("event {event_name} of {name} does not occur at any designated world"),
        })
}
