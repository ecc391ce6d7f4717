//! `delkit.warehouse.Layout`: the layout file every physical thing of the mission derives from,
//! read and checked in Rust (`pass_through::layout`), with the scene a physics engine builds.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pass_through::floor::check_floor;
use pass_through::layout::{BayId, Layout as RustLayout, Role};
use pass_through::sim::{OdometryNoise, SimConfig};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{Error, Result};
use crate::guard::detached;
use crate::json;

/// A checked warehouse layout: the hall, the racking block and its bays, the robots, the
/// lidar and the worlds (one per open bay).
#[pyclass(module = "delkit.warehouse", frozen)]
#[derive(Debug, Clone)]
pub struct Layout {
    pub(crate) inner: Arc<RustLayout>,
    /// The file it was read from (None: the embedded report floor).
    pub(crate) path: Option<PathBuf>,
}

impl Layout {
    /// The world whose open bay is `name`, or `LayoutError` naming the worlds there are.
    pub(crate) fn world(&self, name: &str) -> Result<BayId> {
        self.inner
            .world_named(name)
            .map_err(|e| Error::layout(&e, self.path.as_deref()))
    }

    /// The robot `robot` names: its index (an int) or its name.
    pub(crate) fn robot(&self, robot: &Bound<'_, PyAny>) -> Result<pass_through::world::RobotId> {
        let count = self.inner.robots().len();
        if let Ok(name) = robot.extract::<String>() {
            return self.inner.robot_named(&name).ok_or_else(|| {
                let names: Vec<&str> = self
                    .inner
                    .robots()
                    .iter()
                    .map(|r| r.name.as_str())
                    .collect();
                Error::UnknownName(format!(
                    "robot: no robot `{name}` (the robots are {})",
                    names.join(", ")
                ))
            });
        }
        match robot.extract::<i64>() {
            Ok(i) if (0..count as i64).contains(&i) => {
                Ok(pass_through::world::RobotId::new(i as u32))
            }
            Ok(i) => Err(Error::Value(format!(
                "robot: {i} is not a robot index (the layout has {count} robots, 0..{})",
                count - 1
            ))),
            Err(_) => Err(Error::Type(format!(
                "robot: expected a robot's index (int) or name (str), got {}",
                crate::steps::type_name(robot)
            ))),
        }
    }
}

/// The simulator configuration of a run (seed, noise; `drift`: the report's drifted odometry,
/// `exact`: no noise at all), shared by `RustWorld` and `Layout.scene`.
pub(crate) fn sim_config(seed: u64, drift: bool, exact: bool) -> SimConfig {
    let config = SimConfig::new().with_seed(seed);
    if exact {
        config.without_noise()
    } else if drift {
        config.with_odometry_noise(OdometryNoise::drifted())
    } else {
        config
    }
}

#[pymethods]
impl Layout {
    /// Reads and checks a layout file (TOML). A file that cannot be read raises `OSError`
    /// (`FileNotFoundError` …); one that does not parse or check raises `delkit.LayoutError`
    /// with its `file`, `line`, `column` and `field`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> Result<Self> {
        let layout = detached(py, || {
            // Read first, so that a missing file is an OSError with its errno like every other
            // file the bindings read, and only the text's faults are LayoutErrors.
            std::fs::metadata(&path).map_err(|e| Error::io(&path, e))?;
            RustLayout::load(&path).map_err(|e| Error::layout(&e, Some(&path)))
        })?;
        Ok(Layout {
            inner: Arc::new(layout),
            path: Some(path),
        })
    }

    /// The report's floor (`examples/pass-through/layout/warehouse.toml`, embedded in the
    /// binary, so that it works wherever the wheel is installed).
    #[staticmethod]
    fn default(py: Python<'_>) -> Result<Self> {
        let layout = detached(py, || Ok(RustLayout::report()))?;
        Ok(Layout {
            inner: Arc::new(layout),
            path: None,
        })
    }

    /// A summary in words: the hall, the grid, the bays, the robots and the worlds.
    fn report(&self) -> String {
        self.inner.to_string()
    }

    /// The file the layout was read from, None for the embedded report floor.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }

    /// The worlds, each named by its open bay (`["t1", "t2", "t3"]`).
    #[getter]
    fn worlds(&self) -> Vec<String> {
        self.inner
            .worlds()
            .iter()
            .map(|&w| self.inner.bay(w).name.clone())
            .collect()
    }

    /// The world a run uses unless told otherwise (the report's `t2`).
    #[getter]
    fn default_world(&self) -> String {
        self.inner.bay(self.inner.default_world()).name.clone()
    }

    /// The bays, in file order.
    #[getter]
    fn bays(&self) -> Vec<String> {
        self.inner.bays().iter().map(|b| b.name.clone()).collect()
    }

    /// The robots, in order (robot `i` of observations and commands is entry `i`): dicts with
    /// `name`, `role` (`scout` | `carrier`), `covers` (a scout's bay, else None), `start`
    /// (x, y, yaw in radians), `radius`, `wheel_base`, `max_linear`, `max_angular`.
    #[getter]
    fn robots<'py>(&self, py: Python<'py>) -> Result<Vec<Bound<'py, PyDict>>> {
        self.inner
            .robots()
            .iter()
            .map(|r| {
                let d = PyDict::new(py);
                d.set_item("name", &r.name)?;
                let (role, covers) = match r.role {
                    Role::Carrier => ("carrier", None),
                    Role::Scout { covers, .. } => {
                        ("scout", Some(self.inner.bay(covers).name.clone()))
                    }
                };
                d.set_item("role", role)?;
                d.set_item("covers", covers)?;
                d.set_item("start", (r.start.x, r.start.y, r.start.yaw))?;
                d.set_item("radius", r.radius)?;
                d.set_item("wheel_base", r.wheel_base)?;
                d.set_item("max_linear", r.max_linear)?;
                d.set_item("max_angular", r.max_angular)?;
                Ok(d)
            })
            .collect()
    }

    /// The world `world` (its open bay's name) as a physics engine builds it, a dict: what
    /// `pass-through scene --open WORLD` writes (`open`, `loads` of this world, `hall`, `grid`,
    /// `solids` (walls and racks), `bays`, `dock` as boxes with `kind`, `name`, `min`, `max`;
    /// `heights`; `robots`, each with its `odometry` drift model; `lidar` with `beams`,
    /// `range_min`, `range_max`, `rate_hz`, `range_sigma`, `dropout`, `height`; `sim` with
    /// `control_period` and `physics_step`), with the noise of the run asked for: `drift=True`
    /// gives each robot the drifted odometry of the report's Section 8 (`run(drift=True)`),
    /// `exact=True` noiseless sensors (`RustWorld(exact=True)`). `seed` is recorded as
    /// `seed`.
    #[pyo3(signature = (world, *, seed = 0, drift = false, exact = false))]
    fn scene<'py>(
        &self,
        py: Python<'py>,
        world: &str,
        seed: u64,
        drift: bool,
        exact: bool,
    ) -> Result<Bound<'py, PyAny>> {
        let open = self.world(world)?;
        let value = scene_value(&self.inner, open, &sim_config(seed, drift, exact))?;
        Ok(json::to_python(py, &value)?)
    }

    /// The floor checks of the report's Section 9, run on this layout (slow: a μ fixed point
    /// per check): a list of dicts with `name`, `passed` and `figures` (what was measured, or
    /// where and why it failed).
    fn check<'py>(&self, py: Python<'py>) -> Result<Vec<Bound<'py, PyDict>>> {
        let layout = Arc::clone(&self.inner);
        let checks = detached(py, move || Ok(check_floor(&layout)))?;
        checks
            .checks
            .iter()
            .map(|c| {
                let d = PyDict::new(py);
                d.set_item("name", c.name.clone())?;
                d.set_item("passed", c.passed)?;
                d.set_item("figures", c.figures.clone())?;
                Ok(d)
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        match &self.path {
            Some(p) => format!("Layout.load({:?})", display(p)),
            None => "Layout.default()".to_owned(),
        }
    }
}

/// The scene of world `open` (`Layout::scene_for`) with the sensors and odometry of `config`:
/// the odometry model every robot's `odometry` names is the one the run uses, and the lidar's
/// noise is the run's, so that a second world built from it senses as the `RustWorld` of the
/// same arguments does.
pub(crate) fn scene_value(
    layout: &RustLayout,
    open: BayId,
    config: &SimConfig,
) -> Result<serde_json::Value> {
    let mut value = serde_json::to_value(layout.scene_for(open))
        .map_err(|e| Error::Value(format!("scene: {e}")))?;
    let odometry = config.odometry_noise();
    let model = serde_json::json!({
        "wheel_sigma": odometry.wheel_sigma,
        "scale_bias": odometry.scale_bias,
        "yaw_bias": odometry.yaw_bias,
    });
    if let Some(robots) = value.get_mut("robots").and_then(|r| r.as_array_mut()) {
        for robot in robots {
            robot["odometry"] = model.clone();
        }
    }
    let noise = config.lidar_noise();
    value["lidar"]["range_sigma"] = noise.range_sigma.into();
    value["lidar"]["dropout"] = noise.dropout.into();
    value["seed"] = config.seed().into();
    Ok(value)
}

fn display(path: &Path) -> String {
    path.display().to_string()
}
