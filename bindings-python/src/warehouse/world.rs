//! `delkit.warehouse.RustWorld`: the Rust simulator (`pass_through::sim::Simulator`) behind the
//! world interface, stepped from Python with command dicts and answering observation dicts, the
//! same interface a MuJoCo world implements.

use std::sync::Arc;

use pass_through::run::{run_world, RunOptions};
use pass_through::sim::Simulator;
use pass_through::world::World;
use pyo3::prelude::*;

use super::interface;
use super::layout::{sim_config, Layout};
use crate::error::Result;
use crate::guard::{detached, guarded};
use crate::json;

/// The Rust simulator of one world of a layout: kinematic differential-drive bases, a lidar
/// each, noise and drift on by default, deterministic given the seed.
#[pyclass(module = "delkit.warehouse")]
#[derive(Debug)]
pub struct RustWorld {
    inner: Simulator,
    layout: Layout,
    open: String,
    world: pass_through::layout::BayId,
    seed: u64,
}

#[pymethods]
impl RustWorld {
    /// The world of `layout` in which `open` is the open bay (`delkit.LayoutError` if the
    /// layout has no such world). `drift=True`: the report's drifted odometry (Section 8);
    /// `exact=True`: no sensor noise and odometry equal to ground truth (for tests).
    #[new]
    #[pyo3(signature = (layout, open, seed = 0, drift = false, exact = false))]
    fn new(layout: &Layout, open: &str, seed: u64, drift: bool, exact: bool) -> Result<Self> {
        let world = layout.world(open)?;
        let config = sim_config(seed, drift, exact);
        let inner = guarded(|| Ok(Simulator::new(&layout.inner, world, config)?))?;
        Ok(RustWorld {
            inner,
            layout: layout.clone(),
            open: open.to_owned(),
            world,
            seed,
        })
    }

    /// Every robot's observation now, each with a scan: what the robots see before the first
    /// step (a run starts with `mission.step(world.observe())`).
    fn observe<'py>(&mut self, py: Python<'py>) -> Result<Bound<'py, pyo3::types::PyList>> {
        let observations = guarded(|| Ok(self.inner.observe()))?;
        interface::observation_list(py, &observations)
    }

    /// Applies `commands` (a list of `{"robot", "linear", "angular"}` dicts; a robot without a
    /// command keeps its last one), advances one control period and returns every robot's
    /// observation dict. A malformed command raises `TypeError`/`ValueError` naming it, and
    /// then nothing is applied.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        commands: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, pyo3::types::PyList>> {
        let commands = interface::commands(commands, self.inner.robots())?;
        let sim = &mut self.inner;
        let observations = detached(py, move || Ok(sim.step(&commands)?))?;
        interface::observation_list(py, &observations)
    }

    /// Simulated seconds since the start.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// How many robots the world holds (their indices are `0..robots`).
    #[getter]
    fn robots(&self) -> usize {
        self.inner.robots()
    }

    /// The open bay of this world.
    #[getter]
    fn open(&self) -> String {
        self.open.clone()
    }

    /// The world as a physics engine builds it (`Layout.scene` of this world, with this world's
    /// noise): what a figure or a film draws.
    #[getter]
    fn scene<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let value =
            super::layout::scene_value(&self.layout.inner, self.world, self.inner.config())?;
        Ok(json::to_python(py, &value)?)
    }

    /// The layout the world was built from.
    #[getter]
    fn layout(&self) -> Layout {
        self.layout.clone()
    }

    /// The seed of the world's noise.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// A robot's true pose (x, y, yaw): ground truth, for figures and films only; the mission
    /// is never given it.
    fn true_pose(&self, robot: &Bound<'_, PyAny>) -> Result<(f64, f64, f64)> {
        let id = self.layout.robot(robot)?;
        let p = self.inner.true_pose(id);
        Ok((p.x, p.y, p.yaw))
    }

    fn __repr__(&self) -> String {
        format!(
            "RustWorld({}, open={:?}, seed={}, time={:.2})",
            self.layout_repr(),
            self.open,
            self.seed,
            self.inner.time()
        )
    }
}

impl RustWorld {
    fn layout_repr(&self) -> String {
        match &self.layout.path {
            Some(p) => format!("Layout.load({:?})", p.display().to_string()),
            None => "Layout.default()".to_owned(),
        }
    }
}

/// The whole run inside Rust (`pass_through::run::run_world`, what `pass-through run` does):
/// the summary dict, for the tests that compare the Python loop with it.
#[pyfunction]
#[pyo3(signature = (layout, open, seed = 0, drift = false))]
pub fn _run_rust<'py>(
    py: Python<'py>,
    layout: &Layout,
    open: &str,
    seed: u64,
    drift: bool,
) -> Result<Bound<'py, PyAny>> {
    let world = layout.world(open)?;
    let inner = Arc::clone(&layout.inner);
    let options = RunOptions {
        seed,
        drift,
        ..RunOptions::default()
    };
    let summary = detached(py, move || Ok(run_world(&inner, world, &options)?))?;
    Ok(json::serialize(py, &summary)?)
}
