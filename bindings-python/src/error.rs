//! The one place where Rust errors become Python exceptions.
//!
//! Every fallible function of the bindings returns [`Result`]; the library crates' errors are
//! turned into an [`Error`] by the `From` impls below, and an [`Error`] into a Python
//! exception by `From<Error> for PyErr`. Nothing else in the crate builds a `PyErr` for a
//! library error, so the mapping can be read (and tested) in one file:
//!
//! | Rust | Python |
//! |---|---|
//! | EPDDL diagnostics, formula and μ syntax, ground JSON | `delkit.ParseError(ValueError)` with `file`, `line`, `column` |
//! | an unsolvable or stopped search, an inapplicable action | `delkit.PlanningError(RuntimeError)` |
//! | del-grid's errors but I/O, del-mu's domain errors | `delkit.GridError(ValueError)` |
//! | reading or writing a file | `OSError` (its errno subclass: `FileNotFoundError` …) with `filename` |
//! | a name the task, state or domain does not have | `delkit.UnknownNameError(ValueError)` |
//! | a value of the wrong Python or numpy type | `TypeError` |
//! | a value of the right type that is out of range or of the wrong shape | `ValueError` |
//! | a layout file that does not parse or check, an unknown world | `delkit.LayoutError(ValueError)` with `file`, `line`, `column`, `field` |
//! | a simulator configuration or a world step refused | `ValueError` |
//! | a Python exception raised while reading an argument | itself, unchanged |
//! | a panic inside Rust (a bug) | `delkit.InternalError(RuntimeError)` |

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::path::{Path, PathBuf};

pyo3::create_exception!(
    delkit,
    ParseError,
    PyValueError,
    "Text that does not parse or type-check: EPDDL, a formula, a μ formula, a ground JSON \
     export or a map's YAML. `file` (None for text given inline), `line` and `column` (1-based, \
     None when unknown) locate the first error; `diagnostics` lists every error as text."
);
pyo3::create_exception!(
    delkit,
    PlanningError,
    PyRuntimeError,
    "A planning request that has no answer: the task is unsolvable, the search stopped at a \
     limit, or an action is not applicable. `reason` says which (`unsolvable`, `node limit`, \
     `time limit`, `not applicable`)."
);
pyo3::create_exception!(
    delkit,
    GridError,
    PyValueError,
    "A grid or map that cannot be used as given: mismatched geometry, a value out of range, a \
     malformed map image, a μ domain whose layers disagree."
);
pyo3::create_exception!(
    delkit,
    UnknownNameError,
    PyValueError,
    "A name (action, event, agent, atom, source, region) that the task, state or map does not have."
);
pyo3::create_exception!(
    delkit,
    LayoutError,
    PyValueError,
    "A warehouse layout file that does not parse or check, or a world it does not have. `file` \
     (None for the embedded layout), `line` and `column` (1-based, None when unknown) locate the \
     fault, `field` names the TOML field (`bay[1].width`; empty when no one field is at fault)."
);
pyo3::create_exception!(
    delkit,
    InternalError,
    PyRuntimeError,
    "A panic inside delkit's Rust code: a bug, reported as an exception instead of aborting \
     the interpreter."
);

/// Everything that can go wrong in a call of the bindings.
#[derive(Debug)]
pub enum Error {
    /// Text that does not parse; `file` is None for inline text.
    Parse {
        /// What is wrong, with its place.
        message: String,
        /// The file, when the text came from one.
        file: Option<String>,
        /// The 1-based line, when known.
        line: Option<usize>,
        /// The 1-based column, when known.
        column: Option<usize>,
        /// Every error found, as `file:line:col: error: message` lines.
        diagnostics: Vec<String>,
    },
    /// A planning request without an answer; `reason` is a short tag.
    Planning {
        /// A tag: `unsolvable`, `node limit`, `time limit`, `not applicable`.
        reason: &'static str,
        /// The full explanation.
        message: String,
    },
    /// A grid, map or μ domain that cannot be used.
    Grid(String),
    /// A file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A name that does not exist where it was looked up.
    UnknownName(String),
    /// An argument of the wrong type.
    Type(String),
    /// An argument of the right type with a wrong value or shape.
    Value(String),
    /// A layout refused, or a world it does not have.
    Layout {
        /// What is wrong, with its place (`file:line:col: field: message`).
        message: String,
        /// The file, when the layout came from one.
        file: Option<String>,
        /// The 1-based line, when known.
        line: Option<usize>,
        /// The 1-based column, when known.
        column: Option<usize>,
        /// The TOML field at fault (empty when none is).
        field: String,
    },
    /// A Python exception raised while an argument was read (by its own `__float__`, say):
    /// passed on as it is.
    Python(PyErr),
    /// A panic caught at the boundary.
    Panic(String),
}

/// The result type of every fallible binding.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A parse error of inline text (no file), at a line and column.
    pub fn parse_at(message: String, line: usize, column: usize) -> Self {
        Error::Parse {
            diagnostics: vec![message.clone()],
            message,
            file: None,
            line: Some(line),
            column: Some(column),
        }
    }

    /// A parse error with no position (a document that is structurally wrong).
    pub fn parse_whole(message: String, file: Option<&Path>) -> Self {
        Error::Parse {
            diagnostics: vec![message.clone()],
            message,
            file: file.map(|p| p.display().to_string()),
            line: None,
            column: None,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// Prefixes the message with `context` (an argument's name, a step number).
    #[must_use]
    pub fn context(self, context: &str) -> Self {
        let prefix = |m: String| format!("{context}: {m}");
        match self {
            Error::Parse {
                message,
                file,
                line,
                column,
                diagnostics,
            } => Error::Parse {
                message: prefix(message),
                file,
                line,
                column,
                diagnostics,
            },
            Error::Planning { reason, message } => Error::Planning {
                reason,
                message: prefix(message),
            },
            Error::Grid(m) => Error::Grid(prefix(m)),
            Error::Layout {
                message,
                file,
                line,
                column,
                field,
            } => Error::Layout {
                message: prefix(message),
                file,
                line,
                column,
                field,
            },
            Error::UnknownName(m) => Error::UnknownName(prefix(m)),
            Error::Type(m) => Error::Type(prefix(m)),
            Error::Value(m) => Error::Value(prefix(m)),
            other => other,
        }
    }
}

/// Sets the attributes of an exception instance; a failure to set one (it cannot happen on
/// these plain classes) leaves the exception without it rather than hiding the error.
fn with_attributes(py: Python<'_>, err: PyErr, attributes: &[(&str, Py<PyAny>)]) -> PyErr {
    let value = err.value(py);
    for (name, attribute) in attributes {
        let _ = value.setattr(*name, attribute);
    }
    err
}

impl From<Error> for PyErr {
    fn from(error: Error) -> PyErr {
        Python::attach(|py| match error {
            Error::Parse {
                message,
                file,
                line,
                column,
                diagnostics,
            } => {
                let diagnostics = PyList::new(py, diagnostics)
                    .map(|l| l.into_any().unbind())
                    .unwrap_or_else(|_| py.None());
                let to_object = |v: Option<usize>| match v {
                    Some(v) => v
                        .into_pyobject(py)
                        .map_or_else(|_| py.None(), |o| o.into_any().unbind()),
                    None => py.None(),
                };
                let file = match file {
                    Some(f) => f
                        .into_pyobject(py)
                        .map_or_else(|_| py.None(), |o| o.into_any().unbind()),
                    None => py.None(),
                };
                with_attributes(
                    py,
                    ParseError::new_err(message),
                    &[
                        ("file", file),
                        ("line", to_object(line)),
                        ("column", to_object(column)),
                        ("diagnostics", diagnostics),
                    ],
                )
            }
            Error::Planning { reason, message } => {
                let reason = reason
                    .into_pyobject(py)
                    .map_or_else(|_| py.None(), |o| o.into_any().unbind());
                with_attributes(py, PlanningError::new_err(message), &[("reason", reason)])
            }
            Error::Grid(message) => GridError::new_err(message),
            Error::Layout {
                message,
                file,
                line,
                column,
                field,
            } => {
                let to_object = |v: Option<usize>| match v {
                    Some(v) => v
                        .into_pyobject(py)
                        .map_or_else(|_| py.None(), |o| o.into_any().unbind()),
                    None => py.None(),
                };
                let text = |t: Option<String>| match t {
                    Some(t) => t
                        .into_pyobject(py)
                        .map_or_else(|_| py.None(), |o| o.into_any().unbind()),
                    None => py.None(),
                };
                with_attributes(
                    py,
                    LayoutError::new_err(message),
                    &[
                        ("file", text(file)),
                        ("line", to_object(line)),
                        ("column", to_object(column)),
                        ("field", text(Some(field))),
                    ],
                )
            }
            Error::Python(err) => err,
            Error::Io { path, source } => {
                // Rust appends " (os error N)" to the system's message; Python shows the
                // number itself.
                let text = source.to_string();
                let message = text.split(" (os error").next().unwrap_or(&text).to_owned();
                let filename = path.display().to_string();
                // OSError(errno, strerror, filename) picks the errno's subclass
                // (FileNotFoundError, PermissionError, IsADirectoryError …) by itself.
                match source.raw_os_error() {
                    Some(errno) => PyOSError::new_err((errno, message, filename)),
                    None if filename.is_empty() => PyOSError::new_err(message),
                    None => PyOSError::new_err(format!("{filename}: {message}")),
                }
            }
            Error::UnknownName(message) => UnknownNameError::new_err(message),
            Error::Type(message) => PyTypeError::new_err(message),
            Error::Value(message) => PyValueError::new_err(message),
            Error::Panic(message) => InternalError::new_err(format!(
                "delkit panicked (a bug; please report it with the call that caused it): {message}"
            )),
        })
    }
}

impl From<PyErr> for Error {
    fn from(e: PyErr) -> Self {
        Error::Python(e)
    }
}

impl Error {
    /// A refused layout; `file` is the path it was read from (None for the embedded one).
    pub fn layout(e: &pass_through::layout::LayoutError, file: Option<&Path>) -> Self {
        Error::Layout {
            message: e.to_string(),
            file: file.map(|p| p.display().to_string()),
            line: e.line(),
            column: e.column(),
            field: e.field().to_owned(),
        }
    }
}

impl From<pass_through::executor::MissionError> for Error {
    fn from(e: pass_through::executor::MissionError) -> Self {
        use pass_through::executor::MissionErrorKind;
        match e.kind() {
            MissionErrorKind::Plan => Error::Planning {
                reason: "unsolvable",
                message: format!("the mission cannot be planned: {e}"),
            },
            // The writer names the file in its message; there is no errno to pick a subclass by.
            MissionErrorKind::Io => Error::Io {
                path: PathBuf::new(),
                source: std::io::Error::other(e.to_string()),
            },
            _ => Error::Value(e.to_string()),
        }
    }
}

impl From<pass_through::sim::SimError> for Error {
    fn from(e: pass_through::sim::SimError) -> Self {
        Error::Value(format!("simulator: {e}"))
    }
}

impl From<pass_through::world::WorldError> for Error {
    fn from(e: pass_through::world::WorldError) -> Self {
        Error::Value(format!("the world refused the step: {e}"))
    }
}

impl From<del_core::FormulaParseError> for Error {
    fn from(e: del_core::FormulaParseError) -> Self {
        Error::parse_at(format!("formula: {e}"), e.line(), e.column())
    }
}

impl From<del_core::CheckError> for Error {
    fn from(e: del_core::CheckError) -> Self {
        Error::Value(format!("formula: {e}"))
    }
}

impl From<del_core::EventError> for Error {
    fn from(e: del_core::EventError) -> Self {
        Error::Value(e.to_string())
    }
}

impl From<del_core::TraceError> for Error {
    fn from(e: del_core::TraceError) -> Self {
        match e {
            del_core::TraceError::NotApplicable { .. }
            | del_core::TraceError::OutcomeImpossible { .. } => Error::Planning {
                reason: "not applicable",
                message: e.to_string(),
            },
            _ => Error::Value(e.to_string()),
        }
    }
}

impl From<del_plan::search::SearchError> for Error {
    fn from(e: del_plan::search::SearchError) -> Self {
        Error::Value(format!("the task cannot be searched: {e}"))
    }
}

impl From<del_plan::validate::ValidateError> for Error {
    fn from(e: del_plan::validate::ValidateError) -> Self {
        match e {
            del_plan::validate::ValidateError::UnknownAction(_) => {
                Error::UnknownName(format!("the plan does not belong to the task: {e}"))
            }
            _ => Error::Value(format!("the plan does not belong to the task: {e}")),
        }
    }
}

impl From<del_plan::ground_json::ImportError> for Error {
    fn from(e: del_plan::ground_json::ImportError) -> Self {
        Error::parse_whole(format!("ground JSON: {e}"), None)
    }
}

impl From<del_plan::ground_json::ExportError> for Error {
    fn from(e: del_plan::ground_json::ExportError) -> Self {
        Error::Value(format!("the task cannot be written as ground JSON: {e}"))
    }
}

impl From<del_mu::ParseError> for Error {
    fn from(e: del_mu::ParseError) -> Self {
        Error::parse_at(format!("mu formula: {e}"), e.line(), e.column())
    }
}

impl From<del_mu::MuError> for Error {
    fn from(e: del_mu::MuError) -> Self {
        match e.kind() {
            del_mu::MuErrorKind::UnknownAtom | del_mu::MuErrorKind::UnknownAgent => {
                Error::UnknownName(format!("mu formula: {e}"))
            }
            del_mu::MuErrorKind::FreeVariable
            | del_mu::MuErrorKind::NegatedVariable
            | del_mu::MuErrorKind::InvalidName
            | del_mu::MuErrorKind::EmptyGroup
            | del_mu::MuErrorKind::TooDeep => Error::Value(format!("mu formula: {e}")),
            _ => Error::Grid(e.to_string()),
        }
    }
}

impl From<del_mu::ResultError> for Error {
    fn from(e: del_mu::ResultError) -> Self {
        Error::Value(e.to_string())
    }
}

impl From<del_grid::Error> for Error {
    fn from(e: del_grid::Error) -> Self {
        match e.kind() {
            del_grid::ErrorKind::Io { path, source } => Error::Io {
                path: path.clone(),
                source: std::io::Error::new(source.kind(), source.to_string()),
            }
            .with_errno(source.raw_os_error()),
            del_grid::ErrorKind::Yaml {
                file, line, column, ..
            } => Error::Parse {
                message: e.to_string(),
                file: Some(file.display().to_string()),
                line: Some(*line),
                column: Some(*column),
                diagnostics: vec![e.to_string()],
            },
            _ => Error::Grid(e.to_string()),
        }
    }
}

impl Error {
    /// Keeps the operating system's error number of an I/O error that was re-created from
    /// its kind and text (so that Python still picks `FileNotFoundError` and the like).
    pub fn with_errno(self, errno: Option<i32>) -> Self {
        match (self, errno) {
            (Error::Io { path, .. }, Some(errno)) => Error::Io {
                path,
                source: std::io::Error::from_raw_os_error(errno),
            },
            (other, _) => other,
        }
    }
}
