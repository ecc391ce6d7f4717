//! The native module `delkit._lib`: thin wrappers over del-core, del-plan, del-mu and
//! del-grid, and over the warehouse mission of `examples/pass-through` (`warehouse`), imported
//! by the pure-Python package `delkit`.
//!
//! Each file binds one concept; the Rust errors of every call become Python exceptions in
//! `error` alone, and long calls release the GIL through `guard`.

mod arrays;
mod display;
mod error;
mod grid;
mod guard;
mod json;
mod loader;
mod mu;
mod numbers;
mod plan;
mod state;
mod steps;
mod table;
mod warehouse;

use pyo3::prelude::*;

/// Panics inside Rust, for the test that the panic guard turns a panic into
/// `delkit.InternalError` (with the GIL held or released).
#[pyfunction]
#[pyo3(signature = (detach = false))]
fn _panic(py: Python<'_>, detach: bool) -> error::Result<()> {
    let work = || -> error::Result<()> { panic!("deliberate panic for the test of the guard") };
    if detach {
        guard::detached(py, work)
    } else {
        guard::guarded(work)
    }
}

#[pymodule]
#[pyo3(name = "_lib")]
fn delkit_lib(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ParseError", py.get_type::<error::ParseError>())?;
    m.add("PlanningError", py.get_type::<error::PlanningError>())?;
    m.add("GridError", py.get_type::<error::GridError>())?;
    m.add("UnknownNameError", py.get_type::<error::UnknownNameError>())?;
    m.add("LayoutError", py.get_type::<error::LayoutError>())?;
    m.add("InternalError", py.get_type::<error::InternalError>())?;
    m.add_function(wrap_pyfunction!(plan::load, m)?)?;
    m.add_function(wrap_pyfunction!(plan::load_ground_json, m)?)?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    m.add_class::<plan::Task>()?;
    m.add_class::<plan::Policy>()?;
    m.add_class::<plan::Validation>()?;
    m.add_class::<state::State>()?;
    let mu = PyModule::new(py, "mu")?;
    mu.add_function(wrap_pyfunction!(mu::evaluate, &mu)?)?;
    mu.add_function(wrap_pyfunction!(mu::evaluate_reference, &mu)?)?;
    mu.add_function(wrap_pyfunction!(mu::_time_rust_evaluate, &mu)?)?;
    mu.add_class::<mu::MuResult>()?;
    m.add_submodule(&mu)?;
    let grid = PyModule::new(py, "grid")?;
    grid.add_class::<grid::OccupancyGrid>()?;
    grid.add_class::<grid::Reading>()?;
    grid.add_class::<grid::KnowledgeMap>()?;
    m.add_submodule(&grid)?;
    m.add_submodule(&warehouse::module(py)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
