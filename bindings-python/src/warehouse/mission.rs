//! `delkit.warehouse.Mission`: the executor (`pass_through::executor::Mission`) driven by
//! observation dicts from any world, answering command dicts, with what a notebook reads of it
//! between steps: the epistemic state, each robot's maps and pose estimate, the events, the
//! knowledge table of the report's Figure 7.

use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use del_core::{Formula, Group};
use del_plan::ground_task::GroundTask;
use std::path::PathBuf;

use pass_through::executor::{Mission as RustMission, MissionConfig};
use pass_through::layout::Role;
use pass_through::run::{summarize, write_outputs, RunInputs};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use super::interface;
use super::layout::Layout;
use crate::error::{Error, Result};
use crate::grid::{KnowledgeMap, OccupancyGrid};
use crate::guard::{detached, guarded};
use crate::json;
use crate::state::{satisfies, State};

/// The mission's executor: the pass-through policy planned by strict AO*, the epistemic model
/// it advances, and one robot per layout robot (its own SLAM, knowledge map and navigation).
/// It sees only observations; it never learns which world it is in except through its robots'
/// maps.
#[pyclass(module = "delkit.warehouse")]
#[derive(Debug)]
pub struct Mission {
    /// Behind a mutex because a Python object may be shared between threads and the executor
    /// is `Send` but not `Sync` (its planners keep counters in cells); every method holds the
    /// lock for its own duration only.
    inner: Mutex<RustMission>,
    layout: Layout,
    task: Arc<GroundTask>,
    steps: u64,
    seed: u64,
}

impl Mission {
    /// The executor, for a method that reads it (a panic inside an earlier call leaves the
    /// mutex poisoned, not the executor inconsistent: the panic is raised as InternalError and
    /// the mission can still be read).
    fn mission(&self) -> MutexGuard<'_, RustMission> {
        self.inner.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// What the caller knows that the mission does not: the world's open bay and seed.
    fn inputs(&self, wall_s: f64, open: Option<&str>, seed: Option<u64>) -> Result<RunInputs> {
        if !(wall_s.is_finite() && wall_s >= 0.0) {
            return Err(Error::Value(format!(
                "wall_s: {wall_s} must be finite and >= 0"
            )));
        }
        Ok(RunInputs {
            open: open.map(|name| self.layout.world(name)).transpose()?,
            seed: seed.unwrap_or(self.seed),
            wall_s,
        })
    }

    /// The robot ids `robot` names (index or name), checked against the layout.
    fn robot(&self, robot: &Bound<'_, PyAny>) -> Result<pass_through::world::RobotId> {
        self.layout.robot(robot)
    }
}

#[pymethods]
impl Mission {
    /// Plans the mission on `layout` (strict AO* over the embedded EPDDL; about a second) and
    /// sets up its robots. `drift=True`: the report's drifted carrier (Section 8), which maps at
    /// its odometry's poses; `time_limit`: simulated seconds after which the mission ends with
    /// `reached_goal: False` (default 600). `seed` is recorded in the outputs (the executor
    /// itself draws nothing at random).
    #[new]
    #[pyo3(signature = (layout, *, drift = false, time_limit = None, seed = 0))]
    fn new(
        py: Python<'_>,
        layout: &Layout,
        drift: bool,
        time_limit: Option<f64>,
        seed: u64,
    ) -> Result<Self> {
        let mut config = MissionConfig::new();
        if let Some(limit) = time_limit {
            if !(limit.is_finite() && limit > 0.0) {
                return Err(Error::Value(format!(
                    "time_limit: {limit} s must be finite and > 0"
                )));
            }
            config = config.with_time_limit(limit);
        }
        if drift {
            config = config.with_carrier_drift();
        }
        let rust_layout = Arc::clone(&layout.inner);
        let inner = detached(py, move || Ok(RustMission::new(&rust_layout, config)?))?;
        let task = Arc::new(inner.state().task().clone());
        Ok(Mission {
            inner: Mutex::new(inner),
            layout: layout.clone(),
            task,
            steps: 0,
            seed,
        })
    }

    /// One control period: every robot's observation dict in, every robot's command dict out
    /// (the GIL is released while the executor maps, reasons and plans). Malformed
    /// observations raise `TypeError`/`ValueError` naming the key; once the mission has
    /// finished every robot is told to stand still.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        observations: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyList>> {
        let observations = interface::observations(observations, self.layout.inner.robots().len())?;
        let inner = self.inner.get_mut().unwrap_or_else(PoisonError::into_inner);
        let commands = detached(py, move || Ok(inner.step(&observations)))?;
        self.steps += 1;
        interface::command_list(py, &commands)
    }

    /// Whether the mission has ended (goal reached, failed, or past its time limit).
    #[getter]
    fn finished(&self) -> bool {
        self.mission().finish().is_some()
    }

    /// How the mission ended (`reached_goal`, `crossed_bay`, `route_m`, `sim_s`,
    /// `disagreements`, `contradictions`, `reason`, `leaf`, `safe_by`, `scouts_read`, …), or
    /// None while it runs.
    #[getter]
    fn finish<'py>(&self, py: Python<'py>) -> Result<Option<Bound<'py, PyAny>>> {
        Ok(match self.mission().finish() {
            Some(f) => Some(json::serialize(py, f)?),
            None => None,
        })
    }

    /// How many times `step` has been called.
    #[getter]
    fn steps(&self) -> u64 {
        self.steps
    }

    /// The seed recorded in the outputs.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// The epistemic state now, as a `delkit.State` of the mission's task.
    #[getter]
    fn state(&self) -> State {
        let mission = self.mission();
        let path: Vec<String> = mission
            .path()
            .iter()
            .map(|(action, event)| match event {
                Some(e) => format!("{action}:{e}"),
                None => action.clone(),
            })
            .collect();
        let label = if path.is_empty() {
            "initial".to_owned()
        } else {
            path.join(" → ")
        };
        State::new(
            Arc::clone(&self.task),
            mission.state().model().clone(),
            label,
        )
    }

    /// The policy the mission runs, as a `delkit.Policy`.
    #[getter]
    fn policy(&self) -> crate::plan::Policy {
        let mission = self.mission();
        let plan = mission.plan();
        let stats = del_plan::search::Stats {
            expansions: plan.expansions,
            millis: plan.millis,
            ..Default::default()
        };
        crate::plan::Policy::from_rust(plan.policy.clone(), stats, "aostar")
    }

    /// A robot's knowledge map (its own map and every map it was sent, one layer each), a copy
    /// as a `delkit.grid.KnowledgeMap`; `robot` is its index or name.
    fn knowledge_map(&self, robot: &Bound<'_, PyAny>) -> Result<KnowledgeMap> {
        let id = self.robot(robot)?;
        Ok(KnowledgeMap::from_rust(
            self.mission().knowledge(id).knowledge().clone(),
        ))
    }

    /// A robot's own map (its SLAM map on the plan's grid), a copy as a
    /// `delkit.grid.OccupancyGrid`.
    fn own_map(&self, robot: &Bound<'_, PyAny>) -> Result<OccupancyGrid> {
        let id = self.robot(robot)?;
        Ok(OccupancyGrid {
            inner: self.mission().knowledge(id).own().clone(),
        })
    }

    /// A robot's own pose estimate (x, y, yaw): its SLAM's, from its odometry and scans.
    fn pose(&self, robot: &Bound<'_, PyAny>) -> Result<(f64, f64, f64)> {
        let id = self.robot(robot)?;
        let p = self.mission().pose(id);
        Ok((p.x, p.y, p.yaw))
    }

    /// A robot's SLAM track: its estimate (x, y, yaw) at every scan it integrated.
    fn track(&self, robot: &Bound<'_, PyAny>) -> Result<Vec<(f64, f64, f64)>> {
        let id = self.robot(robot)?;
        Ok(self
            .mission()
            .track(id)
            .iter()
            .map(|t| (t.pose.x, t.pose.y, t.pose.yaw))
            .collect())
    }

    /// The events logged since the last call, as dicts with the keys of `run.jsonl`'s lines
    /// (`time`, `robot`, `action`, `kind`, `message`, `worlds`, `designated`, `data`).
    fn take_events<'py>(&mut self, py: Python<'py>) -> Result<Vec<Bound<'py, PyAny>>> {
        self.inner
            .get_mut()
            .unwrap_or_else(PoisonError::into_inner)
            .take_events()
            .iter()
            .map(|e| Ok(json::serialize(py, e)?))
            .collect()
    }

    /// Every event logged so far (what `run.jsonl` holds), as dicts.
    fn events<'py>(&self, py: Python<'py>) -> Result<Vec<Bound<'py, PyAny>>> {
        self.mission()
            .events()
            .iter()
            .map(|e| Ok(json::serialize(py, e)?))
            .collect()
    }

    /// Table 4 as the run reported it so far: dicts with `action`, `reported`, `model_after`.
    fn table<'py>(&self, py: Python<'py>) -> Result<Vec<Bound<'py, PyAny>>> {
        self.mission()
            .table()
            .iter()
            .map(|r| Ok(json::serialize(py, r)?))
            .collect()
    }

    /// The knowledge table of the report's Figure 7 now: one dict per bay with `bay`,
    /// `K_<robot>` for every robot (does it know the bay open?) and `D{<scouts>}` (do the
    /// scouts know it distributedly?), each in strict semantics.
    fn knowledge_rows<'py>(&self, py: Python<'py>) -> Result<Vec<Bound<'py, PyDict>>> {
        let vocab = &self.task.vocab;
        let mission = self.mission();
        let model = mission.state().model();
        let robots = self.layout.inner.robots();
        let agent = |name: &str| {
            vocab
                .agent(name)
                .ok_or_else(|| Error::UnknownName(format!("the task has no agent `{name}`")))
        };
        let scouts: Vec<&str> = robots
            .iter()
            .filter(|r| matches!(r.role, Role::Scout { .. }))
            .map(|r| r.name.as_str())
            .collect();
        let group = Group::of(
            scouts
                .iter()
                .map(|s| agent(s))
                .collect::<Result<Vec<_>>>()?,
        );
        let group_key = format!("D{{{}}}", scouts.join(","));
        let mut rows = Vec::new();
        for bay in self.layout.inner.bays() {
            let Some(open) = vocab.atom("open", &[bay.name.as_str()]) else {
                continue;
            };
            let open = Formula::atom(open);
            let d = PyDict::new(py);
            d.set_item("bay", &bay.name)?;
            for r in robots {
                let known = Formula::knows(agent(&r.name)?, open.clone());
                d.set_item(
                    format!("K_{}", r.name),
                    guarded(|| satisfies(model, &known, false))?,
                )?;
            }
            let distributed = Formula::distributed(group.clone(), open.clone());
            d.set_item(
                group_key.as_str(),
                guarded(|| satisfies(model, &distributed, false))?,
            )?;
            rows.push(d);
        }
        Ok(rows)
    }

    /// Ends a mission that has not ended (its world failed, the caller gave up): it finishes
    /// with `reached_goal: False` and `reason`. No effect on an ended mission.
    fn stop(&mut self, reason: &str) {
        self.inner
            .get_mut()
            .unwrap_or_else(PoisonError::into_inner)
            .stop(reason);
    }

    /// Simulated seconds of the latest observation the mission was given.
    #[getter]
    fn time(&self) -> f64 {
        self.mission().now()
    }

    /// The summary of the mission as it stands (the fields of `summary.json`): its finish, or
    /// one saying it was cut off, Table 4, the route evaluations and the time shares. `wall_s`
    /// is the run's wall time as the caller measured it; `open` (the world's open bay) and
    /// `seed` are what the caller knows of the world (the mission never learns them).
    #[pyo3(signature = (wall_s, *, open = None, seed = None))]
    fn summary<'py>(
        &self,
        py: Python<'py>,
        wall_s: f64,
        open: Option<&str>,
        seed: Option<u64>,
    ) -> Result<Bound<'py, PyAny>> {
        let inputs = self.inputs(wall_s, open, seed)?;
        let summary = summarize(&self.layout.inner, &self.mission(), &inputs);
        Ok(json::serialize(py, &summary)?)
    }

    /// Writes the mission's outputs into `out_dir` (created if absent), as `pass-through run`
    /// does: `run.jsonl` (every event), `summary.json`, `policy.dot` and the PNG figures.
    /// Returns the summary written (as `summary`).
    #[pyo3(signature = (out_dir, wall_s, *, open = None, seed = None))]
    fn write_outputs<'py>(
        &self,
        py: Python<'py>,
        out_dir: PathBuf,
        wall_s: f64,
        open: Option<&str>,
        seed: Option<u64>,
    ) -> Result<Bound<'py, PyAny>> {
        let inputs = self.inputs(wall_s, open, seed)?;
        let (layout, mission) = (&self.layout.inner, &self.inner);
        let summary = detached(py, || {
            let mission = mission.lock().unwrap_or_else(PoisonError::into_inner);
            Ok(write_outputs(&out_dir, layout, &mission, &inputs)?)
        })?;
        Ok(json::serialize(py, &summary)?)
    }

    fn __repr__(&self) -> String {
        let status = match self.mission().finish() {
            None => "running".to_owned(),
            Some(f) if f.reached_goal => "reached the goal".to_owned(),
            Some(f) => format!("ended: {}", f.reason.as_deref().unwrap_or("?")),
        };
        format!(
            "<delkit.warehouse.Mission on {:?}: {} steps, {}>",
            self.layout.path.as_ref().map_or_else(
                || "the default layout".to_owned(),
                |p| p.display().to_string()
            ),
            self.steps,
            status
        )
    }
}
