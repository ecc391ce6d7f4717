//! `delkit.warehouse`: the report's pass-through mission from Python. [`layout`] reads the one
//! layout file (or the embedded report floor), [`world`] is the Rust simulator behind the world
//! interface, [`mission`] the executor driven by observations, and [`interface`] converts the
//! interface's observations and commands between Python dicts and the Rust types.

pub mod interface;
pub mod layout;
pub mod mission;
pub mod world;

use pyo3::prelude::*;

/// The native part of `delkit.warehouse` (`delkit._lib.warehouse`); the pure-Python module adds
/// `run` around it.
pub fn module(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    let m = PyModule::new(py, "warehouse")?;
    m.add_class::<layout::Layout>()?;
    m.add_class::<world::RustWorld>()?;
    m.add_class::<mission::Mission>()?;
    m.add_function(wrap_pyfunction!(world::_run_rust, &m)?)?;
    Ok(m)
}
