//! Numbers from Python, read with their argument's name in every error.
//!
//! PyO3's own conversion of an `int` into a `usize` or `i64`, or of an `int` into an `f64`,
//! raises a bare `OverflowError` ("can't convert negative int to unsigned", "int too large to
//! convert to float") that says neither which argument nor what was expected. The arguments
//! of the public API that are counts, indices, limits or lengths are read here instead: a
//! value of the wrong type raises `TypeError`, one out of range `ValueError`, each naming the
//! argument and what it accepts.

use crate::error::{Error, Result};
use crate::steps::type_name;
use pyo3::exceptions::PyOverflowError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyInt};

/// A non-negative integer (a count, an index, a side): an `int` or any integer that
/// `operator.index` accepts (`numpy.int64` …), not `bool` and not `float`.
pub fn natural(value: &Bound<'_, PyAny>, what: &str) -> Result<usize> {
    let integer = if value.is_instance_of::<PyBool>() {
        None
    } else if value.is_instance_of::<PyInt>() {
        Some(value.clone())
    } else if value.get_type().hasattr("__index__").unwrap_or(false) {
        value.call_method0("__index__").ok()
    } else {
        None
    };
    let Some(integer) = integer else {
        return Err(Error::Type(format!(
            "{what}: expected an int >= 0, got {}",
            type_name(value)
        )));
    };
    integer.extract::<usize>().map_err(|_| {
        Error::Value(format!(
            "{what}: expected an int in 0..={}, got {}",
            usize::MAX,
            repr(&integer)
        ))
    })
}

/// A positive integer (a limit, a number of threads).
pub fn positive(value: &Bound<'_, PyAny>, what: &str) -> Result<usize> {
    match natural(value, what) {
        Ok(0) | Err(Error::Value(_)) => Err(Error::Value(format!(
            "{what}: expected a positive integer, got {}",
            repr(value)
        ))),
        other => other,
    }
}

/// A real number: a `float`, an `int` or anything `float()` reads (`numpy.float32` …), not
/// `bool`; NaN and infinities are passed on (the callee says which values it accepts).
pub fn real(value: &Bound<'_, PyAny>, what: &str) -> Result<f64> {
    let expected = || {
        Error::Type(format!(
            "{what}: expected a number, got {}",
            type_name(value)
        ))
    };
    if value.is_instance_of::<PyBool>() {
        return Err(expected());
    }
    value.extract::<f64>().map_err(|e| {
        if e.is_instance_of::<PyOverflowError>(value.py()) {
            Error::Value(format!(
                "{what}: expected a number within float range, got {}",
                repr(value)
            ))
        } else {
            expected()
        }
    })
}

/// `repr(value)`, shortened: a huge int is thousands of digits.
fn repr(value: &Bound<'_, PyAny>) -> String {
    let text = value
        .repr()
        .map_or_else(|_| "an unprintable value".to_owned(), |r| r.to_string());
    if text.chars().count() > 40 {
        let head: String = text.chars().take(20).collect();
        format!("{head}… ({} digits)", text.len())
    } else {
        text
    }
}
