//! numpy arrays in and out, checked at the boundary: the dtype and the shape a binding
//! expects are named in the `TypeError` or `ValueError` of an array that does not fit.

use crate::error::{Error, Result};
use crate::steps::type_name;
use numpy::prelude::*;
use numpy::{dtype, Element, PyArray1, PyArrayDyn, PyUntypedArray};
use pyo3::prelude::*;

/// A checked array: its shape and its values in row-major (C) order.
#[derive(Debug)]
pub struct Checked<T> {
    /// The shape.
    pub shape: Vec<usize>,
    /// The values, row-major whatever the array's memory layout.
    pub values: Vec<T>,
}

/// Reads `value` as a numpy array of dtype `T` and `ndim` among `ndims`, copying it into a
/// row-major `Vec`. `what` names the argument; `expected` names the dtype (`bool`, `int8`).
pub fn read<T: Element + Copy>(
    value: &Bound<'_, PyAny>,
    what: &str,
    expected: &str,
    ndims: &[usize],
) -> Result<Checked<T>> {
    read_with(value, what, expected, ndims, |shape, values| Checked {
        shape: shape.to_vec(),
        values: values.to_vec(),
    })
}

/// As [`read`], but hands the shape and the row-major values to `use_values` without copying
/// them when the array is C-contiguous (the common case, and the one worth avoiding a copy
/// for: the grids of a μ query are hundreds of thousands of cells).
pub fn read_with<T: Element + Copy, R>(
    value: &Bound<'_, PyAny>,
    what: &str,
    expected: &str,
    ndims: &[usize],
    use_values: impl FnOnce(&[usize], &[T]) -> R,
) -> Result<R> {
    let py = value.py();
    let shape_text = |n: usize| match n {
        2 => "(height, width)".to_owned(),
        3 => "(worlds, height, width)".to_owned(),
        n => format!("{n} dimensions"),
    };
    let expected_shape = ndims
        .iter()
        .map(|&n| shape_text(n))
        .collect::<Vec<_>>()
        .join(" or ");
    let untyped = value.cast::<PyUntypedArray>().map_err(|_| {
        Error::Type(format!(
            "{what}: expected a numpy array of dtype {expected} and shape {expected_shape}, got {}",
            type_name(value)
        ))
    })?;
    if !untyped.dtype().is_equiv_to(&dtype::<T>(py)) {
        return Err(Error::Type(format!(
            "{what}: expected a numpy array of dtype {expected}, got dtype {} (convert it with \
             .astype({}))",
            untyped.dtype(),
            if expected == "bool" {
                "bool".to_owned()
            } else {
                format!("numpy.{expected}")
            }
        )));
    }
    if !ndims.contains(&untyped.ndim()) {
        return Err(Error::Value(format!(
            "{what}: expected shape {expected_shape}, got shape {}",
            python_shape(untyped.shape())
        )));
    }
    let shape = untyped.shape().to_vec();
    if shape.contains(&0) {
        return Err(Error::Value(format!(
            "{what}: expected a non-empty array, got shape {}",
            python_shape(&shape)
        )));
    }
    let typed = untyped
        .cast::<PyArrayDyn<T>>()
        .map_err(|e| Error::Type(format!("{what}: {e}")))?;
    let readonly = typed.readonly();
    // Only a C-contiguous array's memory is in row-major order: `as_slice` also hands out the
    // memory of a Fortran-ordered array (column-major), which read as row-major would be the
    // transpose, reshaped.
    let row_major = if untyped.is_c_contiguous() {
        readonly.as_slice().ok()
    } else {
        None
    };
    Ok(match row_major {
        Some(slice) => use_values(&shape, slice),
        // Strided or Fortran-ordered: ndarray's iteration is in logical (row-major) order.
        None => {
            let values: Vec<T> = readonly.as_array().iter().copied().collect();
            use_values(&shape, &values)
        }
    })
}

/// A shape as Python prints it: `(2,)`, `(3, 4)`.
pub fn python_shape(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A new read-only numpy array of `shape` holding `values` (row-major): the vector becomes
/// the array's buffer (numpy's data pointer is the vector's memory, owned by the array from
/// then on), and the shaped array is a view of it, so nothing is copied. Producers build
/// `values` in its final type and order (del-mu's evaluator makes a result's arrays so), so
/// there is no pass here either.
pub fn to_numpy<'py, T: Element>(
    py: Python<'py>,
    values: Vec<T>,
    shape: &[usize],
) -> Result<Bound<'py, PyArrayDyn<T>>> {
    let flat = PyArray1::from_vec(py, values);
    // Results are shared by every access to the attribute: a caller that wants to change one
    // copies it first, and so cannot change what the next caller reads. The buffer itself is
    // made read-only, so that the view (and any other view of it) is too.
    flat.call_method1("setflags", (false,))
        .map_err(|e| Error::Value(e.to_string()))?;
    flat.reshape(shape.to_vec())
        .map_err(|e| Error::Value(format!("array of shape {shape:?}: {e}")))
}

/// A new writable numpy array (a copy the caller owns).
pub fn to_numpy_owned<'py, T: Element>(
    py: Python<'py>,
    values: Vec<T>,
    shape: &[usize],
) -> Result<Bound<'py, PyAny>> {
    let flat = PyArray1::from_vec(py, values);
    Ok(flat
        .reshape(shape.to_vec())
        .map_err(|e| Error::Value(format!("array of shape {shape:?}: {e}")))?
        .into_any())
}
