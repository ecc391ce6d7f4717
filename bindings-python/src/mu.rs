//! `delkit.mu`: μ-calculus fixed points over grid cells × worlds, with numpy arrays in and
//! out, by del-mu's fast evaluator or its reference Kleene iteration.

use crate::arrays;
use crate::error::{Error, Result};
use crate::guard::detached;
use crate::state::State;
use crate::steps::type_name;
use del_core::KripkeModel;
use del_mu::{Config, Connectivity, Domain, Evaluator, FixedPointKind, GridLayer, MuFormula};
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::sync::Arc;

/// One atom's value as it came from Python: one layer for every world, or one per world.
#[derive(Debug)]
enum AtomLayers {
    Uniform(GridLayer),
    PerWorld(Vec<GridLayer>),
}

/// Everything an evaluation needs, converted from Python before the GIL is released.
#[derive(Debug)]
struct Request {
    formula: MuFormula,
    width: usize,
    height: usize,
    atoms: Vec<(String, AtomLayers)>,
    epistemic: Vec<(String, del_core::Formula)>,
    model: Option<Arc<KripkeModel>>,
    config: Config,
}

/// The domain of a request: the state's worlds, the atoms (moved in, not copied), the
/// epistemic atoms.
fn domain<'m>(
    width: usize,
    height: usize,
    model: Option<&'m KripkeModel>,
    atoms: Vec<(String, AtomLayers)>,
    epistemic: &[(String, del_core::Formula)],
) -> Result<Domain<'m>> {
    let mut domain = match model {
        Some(model) => Domain::with_model(width, height, model)?,
        None => Domain::new(width, height)?,
    };
    for (name, layers) in atoms {
        match layers {
            AtomLayers::Uniform(layer) => domain.add_layer(&name, layer)?,
            AtomLayers::PerWorld(layers) => domain.add_per_world(&name, layers)?,
        };
    }
    for (name, formula) in epistemic {
        domain.add_epistemic(name, formula)?;
    }
    Ok(domain)
}

impl Request {
    /// The domain of the request, consuming its atoms; the formula and the configuration are
    /// handed back beside it.
    fn evaluate_with<T>(
        self,
        evaluate: impl FnOnce(&MuFormula, &Domain<'_>, &Config) -> Result<T>,
    ) -> Result<T> {
        let Request {
            formula,
            width,
            height,
            atoms,
            epistemic,
            model,
            config,
        } = self;
        let domain = domain(width, height, model.as_deref(), atoms, &epistemic)?;
        evaluate(&formula, &domain, &config)
    }
}

fn layer(width: usize, height: usize, cells: &[bool]) -> Result<GridLayer> {
    GridLayer::from_bools(width, height, cells).ok_or_else(|| {
        Error::Panic(format!(
            "{} cells for a {width} x {height} layer",
            cells.len()
        ))
    })
}

/// Reads the arguments of `evaluate` and checks them against each other.
fn request(
    formula: &str,
    atoms: &Bound<'_, PyAny>,
    state: Option<&Bound<'_, State>>,
    epistemic: Option<&Bound<'_, PyAny>>,
    connectivity: i64,
) -> Result<Request> {
    let formula = del_mu::parse(formula)?;
    let config = Config::new().connectivity(match connectivity {
        4 => Connectivity::Four,
        8 => Connectivity::Eight,
        other => {
            return Err(Error::Value(format!(
                "connectivity: expected 4 or 8, got {other}"
            )))
        }
    });
    let atoms = atoms.cast::<PyDict>().map_err(|_| {
        Error::Type(format!(
            "atoms: expected a dict of names to numpy bool arrays, got {}",
            type_name(atoms)
        ))
    })?;
    let model = state.map(|s| s.get().model.clone());
    let mut size: Option<(usize, usize, &'static str)> = None;
    let mut read = Vec::with_capacity(atoms.len());
    let mut first_name = String::new();
    for (key, value) in atoms.iter() {
        let name = key
            .cast::<PyString>()
            .map_err(|_| {
                Error::Type(format!(
                    "atoms: names must be strings, got {}",
                    type_name(&key)
                ))
            })?
            .to_string();
        let what = format!("atoms[{name:?}]");
        let (shape, layers) =
            arrays::read_with::<bool, _>(&value, &what, "bool", &[2, 3], |shape, values| {
                let (height, width) = (shape[shape.len() - 2], shape[shape.len() - 1]);
                let layers = if shape.len() == 2 {
                    layer(width, height, values).map(AtomLayers::Uniform)
                } else {
                    values
                        .chunks_exact(width * height)
                        .map(|world| layer(width, height, world))
                        .collect::<Result<_>>()
                        .map(AtomLayers::PerWorld)
                };
                (shape.to_vec(), layers)
            })?;
        let layers = layers?;
        let (height, width) = (shape[shape.len() - 2], shape[shape.len() - 1]);
        match size {
            None => {
                size = Some((height, width, ""));
                first_name = name.clone();
            }
            Some((h, w, _)) if (h, w) != (height, width) => {
                return Err(Error::Value(format!(
                    "{what}: expected shape ({h}, {w}) or (worlds, {h}, {w}) like atoms[{first_name:?}], got {}",
                    arrays::python_shape(&shape)
                )));
            }
            Some(_) => {}
        }
        if shape.len() == 3 {
            if let Some(model) = &model {
                if shape[0] != model.num_worlds() {
                    return Err(Error::Value(format!(
                        "{what}: expected {} layers, one per world of the state, got shape {}",
                        model.num_worlds(),
                        arrays::python_shape(&shape)
                    )));
                }
            }
        }
        read.push((name, layers));
    }
    let (height, width, _) = size.ok_or_else(|| {
        Error::Value(
            "atoms: expected at least one atom (the grid's size comes from them)".to_owned(),
        )
    })?;
    let mut formulas = Vec::new();
    if let Some(epistemic) = epistemic {
        let state = state.ok_or_else(|| {
            Error::Value(
                "epistemic: epistemic atoms need a state to evaluate them in (state=…)".to_owned(),
            )
        })?;
        let epistemic = epistemic.cast::<PyDict>().map_err(|_| {
            Error::Type(format!(
                "epistemic: expected a dict of names to formulas, got {}",
                type_name(epistemic)
            ))
        })?;
        let task = &state.get().task;
        for (key, value) in epistemic.iter() {
            let name: String = key.extract().map_err(|_| {
                Error::Type(format!(
                    "epistemic: names must be strings, got {}",
                    type_name(&key)
                ))
            })?;
            let text: String = value.extract().map_err(|_| {
                Error::Type(format!(
                    "epistemic[{name:?}]: expected a formula (str), got {}",
                    type_name(&value)
                ))
            })?;
            let parsed = del_core::parse::ParseContext::new(&task.vocab)
                .with_actions(&task.actions)
                .parse(&text)
                .map_err(|e| Error::from(e).context(&format!("epistemic[{name:?}]")))?;
            formulas.push((name, parsed));
        }
    }
    Ok(Request {
        formula,
        width,
        height,
        atoms: read,
        epistemic: formulas,
        model,
        config,
    })
}

fn compute(request: Request, reference: bool) -> Result<del_mu::MuResult> {
    request.evaluate_with(|formula, domain, config| {
        Ok(if reference {
            del_mu::reference::evaluate(formula, domain, config)?
        } else {
            Evaluator::new(*config).evaluate(formula, domain)?
        })
    })
}

fn evaluate_with(
    py: Python<'_>,
    formula: &str,
    atoms: &Bound<'_, PyAny>,
    state: Option<&Bound<'_, State>>,
    epistemic: Option<&Bound<'_, PyAny>>,
    connectivity: i64,
    reference: bool,
) -> Result<MuResult> {
    let request = request(formula, atoms, state, epistemic, connectivity)?;
    let result = detached(py, move || compute(request, reference))?;
    MuResult::new(py, result)
}

/// Evaluates a μ-calculus `formula` (e.g. `mu Z. dock | (free | bay & kopen) & <>Z`) at every
/// cell of every world.
///
/// `atoms` maps names to numpy bool arrays of shape (height, width) (the same in every world)
/// or (worlds, height, width). `epistemic` maps names to del-core formulas evaluated at each
/// world of `state` (true at every cell of the worlds where they hold). `connectivity` is 4
/// or 8. The GIL is released while the fixed point is computed.
#[pyfunction]
#[pyo3(signature = (formula, atoms, *, state = None, epistemic = None, connectivity = 4))]
pub fn evaluate(
    py: Python<'_>,
    formula: &str,
    atoms: &Bound<'_, PyAny>,
    state: Option<&Bound<'_, State>>,
    epistemic: Option<&Bound<'_, PyAny>>,
    connectivity: i64,
) -> Result<MuResult> {
    evaluate_with(py, formula, atoms, state, epistemic, connectivity, false)
}

/// The same as `evaluate`, by plain Kleene iteration (the oracle the fast evaluator is tested
/// against; slow on large grids).
#[pyfunction]
#[pyo3(signature = (formula, atoms, *, state = None, epistemic = None, connectivity = 4))]
pub fn evaluate_reference(
    py: Python<'_>,
    formula: &str,
    atoms: &Bound<'_, PyAny>,
    state: Option<&Bound<'_, State>>,
    epistemic: Option<&Bound<'_, PyAny>>,
    connectivity: i64,
) -> Result<MuResult> {
    evaluate_with(py, formula, atoms, state, epistemic, connectivity, true)
}

/// Times the Rust evaluation alone (no conversion of arrays): the median of `runs` calls of
/// the fast evaluator on a domain built once, in seconds. For the overhead measurement of the
/// bindings (`bench/mu_overhead.py`), which compares it with the whole Python call.
#[pyfunction]
#[pyo3(signature = (formula, atoms, *, state = None, epistemic = None, connectivity = 4, runs = 11))]
#[allow(clippy::too_many_arguments)]
pub fn _time_rust_evaluate(
    py: Python<'_>,
    formula: &str,
    atoms: &Bound<'_, PyAny>,
    state: Option<&Bound<'_, State>>,
    epistemic: Option<&Bound<'_, PyAny>>,
    connectivity: i64,
    runs: usize,
) -> Result<f64> {
    let request = request(formula, atoms, state, epistemic, connectivity)?;
    detached(py, move || {
        request.evaluate_with(|formula, domain, config| {
            let evaluator = Evaluator::new(*config);
            let mut times: Vec<f64> = (0..runs.max(1))
                .map(|_| {
                    let start = std::time::Instant::now();
                    let result = evaluator.evaluate(formula, domain);
                    let elapsed = start.elapsed().as_secs_f64();
                    drop(std::hint::black_box(result));
                    elapsed
                })
                .collect();
            times.sort_by(f64::total_cmp);
            Ok(times[times.len() / 2])
        })
    })
}

/// The extension of a formula over cells × worlds: the region, each cell's stage (the Kleene
/// iteration at which it entered a least fixed point), and routes by decreasing stage.
#[pyclass(module = "delkit.mu", frozen)]
pub struct MuResult {
    /// Everything of the result but its arrays.
    rest: del_mu::MuResult<(), ()>,
    /// The result's arrays as numpy arrays of shape (worlds, height, width), read-only: their
    /// buffers are the vectors the evaluator made, handed over without a copy. Queries that
    /// need them (`count`, `route`) borrow them back.
    region: Py<PyArrayDyn<bool>>,
    stage: Py<PyArrayDyn<i32>>,
}

impl std::fmt::Debug for MuResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MuResult")
            .field("rest", &self.rest)
            .finish_non_exhaustive()
    }
}

impl MuResult {
    /// The Python result of `result`: its arrays become numpy arrays as they are (no pass, no
    /// copy; a few Python calls whatever the grid's size).
    fn new(py: Python<'_>, result: del_mu::MuResult) -> Result<Self> {
        let shape = [result.num_worlds(), result.height(), result.width()];
        let (rest, region, stage) = result.into_arrays();
        Ok(Self {
            rest,
            region: arrays::to_numpy(py, region, &shape)?.unbind(),
            stage: arrays::to_numpy(py, stage, &shape)?.unbind(),
        })
    }

    /// `query` over the result with its arrays borrowed back from numpy.
    fn with_arrays<T>(
        &self,
        py: Python<'_>,
        query: impl FnOnce(&del_mu::MuResult<&[bool], &[i32]>) -> T,
    ) -> Result<T> {
        let region = self.region.bind(py).try_readonly().map_err(borrow_error)?;
        let stage = self.stage.bind(py).try_readonly().map_err(borrow_error)?;
        let region = region.as_slice().map_err(|e| Error::Value(e.to_string()))?;
        let stage = stage.as_slice().map_err(|e| Error::Value(e.to_string()))?;
        let result = self.rest.clone().with_arrays(region, stage)?;
        Ok(query(&result))
    }

    fn check_world(&self, world: usize) -> Result<()> {
        if world < self.rest.num_worlds() {
            Ok(())
        } else {
            Err(Error::Value(format!(
                "world: {world} out of range (the result has {} worlds)",
                self.rest.num_worlds()
            )))
        }
    }
}

/// The arrays are created read-only and never borrowed mutably, so this is not expected; it
/// is an error rather than a panic all the same.
fn borrow_error(e: numpy::BorrowError) -> Error {
    Error::Value(format!("the result's arrays cannot be read: {e}"))
}

#[pymethods]
impl MuResult {
    /// Where the formula holds: a read-only bool array of shape (worlds, height, width).
    #[getter]
    fn region(&self, py: Python<'_>) -> Py<PyArrayDyn<bool>> {
        self.region.clone_ref(py)
    }

    /// Each cell's stage, a read-only int32 array of shape (worlds, height, width); −1 where
    /// a cell has none (outside the region of a μ, inside that of a ν, everywhere when the
    /// formula is not a fixed point).
    #[getter]
    fn stage(&self, py: Python<'_>) -> Py<PyArrayDyn<i32>> {
        self.stage.clone_ref(py)
    }

    /// The iteration count of the root fixed point (its largest stage; 0 without one).
    #[getter]
    fn iterations(&self) -> usize {
        self.rest.iterations()
    }

    /// `"mu"`, `"nu"`, or None when the root is not a fixed point.
    #[getter]
    fn kind(&self) -> Option<&'static str> {
        match self.rest.kind() {
            Some(FixedPointKind::Least) => Some("mu"),
            Some(FixedPointKind::Greatest) => Some("nu"),
            _ => None,
        }
    }

    /// The designated worlds of the state (every world without one), by index.
    #[getter]
    fn designated(&self) -> Vec<usize> {
        self.rest.designated().iter().map(|w| w.index()).collect()
    }

    /// The cells where the formula holds at every designated world: bool (height, width).
    fn designated_region<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let layer = self.with_arrays(py, |r| r.designated_region())?;
        let (w, h) = (layer.width(), layer.height());
        let values: Vec<bool> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| layer.get(x, y))
            .collect();
        arrays::to_numpy_owned(py, values, &[h, w])
    }

    /// The number of cells of the region at `world`.
    fn count(&self, py: Python<'_>, world: usize) -> Result<usize> {
        self.check_world(world)?;
        self.with_arrays(py, |r| r.count(world))
    }

    /// A witness route from `cell` = (x, y) at `world`, by decreasing stage to a cell of stage
    /// 1: for μZ. (target ∨ (safe ∧ ◇Z)) a shortest path through safe cells to the target.
    /// Returns the cells visited, `cell` first.
    fn route(
        &self,
        py: Python<'_>,
        world: usize,
        cell: (usize, usize),
    ) -> Result<Vec<(usize, usize)>> {
        self.check_world(world)?;
        let (x, y) = cell;
        if x >= self.rest.width() || y >= self.rest.height() {
            return Err(Error::Value(format!(
                "cell: ({x}, {y}) is outside the {} x {} grid (cells are (x, y), x the column)",
                self.rest.width(),
                self.rest.height()
            )));
        }
        Ok(self.with_arrays(py, |r| r.route(world, x, y))??)
    }

    fn __repr__(&self, py: Python<'_>) -> Result<String> {
        let counts: Vec<usize> =
            self.with_arrays(py, |r| (0..r.num_worlds()).map(|w| r.count(w)).collect())?;
        Ok(format!(
            "MuResult(worlds={}, height={}, width={}, iterations={}, cells={counts:?})",
            self.rest.num_worlds(),
            self.rest.height(),
            self.rest.width(),
            self.rest.iterations()
        ))
    }
}
