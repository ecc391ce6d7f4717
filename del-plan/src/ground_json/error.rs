//! The errors of the ground JSON import and export, each naming the place it concerns.

use std::fmt;

/// What is wrong with a ground JSON document.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImportErrorKind {
    /// The text is not JSON.
    NotJson,
    /// A required field is absent.
    MissingField,
    /// A value has the wrong JSON type (a string where an array is expected …).
    WrongType,
    /// A name (atom, agent, world, event, frame, connective, modality) is not declared.
    UnknownName,
    /// A name is declared twice.
    Duplicate,
    /// The parts are well-typed but `del-core` rejects the model they describe.
    InvalidModel,
}

/// A ground JSON document that cannot be imported, with the JSON path of the culprit
/// (`actions.open_A.events[1]`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImportError {
    kind: ImportErrorKind,
    path: String,
    message: String,
}

impl ImportError {
    pub(crate) fn new(kind: ImportErrorKind, path: &str, message: impl Into<String>) -> Self {
        Self {
            kind,
            path: path.to_string(),
            message: message.into(),
        }
    }

    /// What is wrong.
    #[must_use]
    pub fn kind(&self) -> ImportErrorKind {
        self.kind
    }

    /// The JSON path of the culprit; empty for the whole document.
    #[must_use]
    pub fn path(&self) -> &str {
        &self.path
    }
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for ImportError {}

/// Why a task cannot be written in the ground JSON format.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportErrorKind {
    /// A formula uses an operator the format has no notation for (distributed knowledge,
    /// dynamic modalities).
    UnsupportedFormula,
    /// The initial state has more relation edges than [`MAX_EXPORT_EDGES`](super::MAX_EXPORT_EDGES):
    /// the format lists every edge.
    TooLarge,
}

/// A task that cannot be exported, naming the place (`actions.open_A.preconditions.e-open`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportError {
    kind: ExportErrorKind,
    path: String,
    message: String,
}

impl ExportError {
    pub(crate) fn new(kind: ExportErrorKind, path: &str, message: impl Into<String>) -> Self {
        Self {
            kind,
            path: path.to_string(),
            message: message.into(),
        }
    }

    /// Why the task cannot be exported.
    #[must_use]
    pub fn kind(&self) -> ExportErrorKind {
        self.kind
    }

    /// The JSON path the offending value would have had.
    #[must_use]
    pub fn path(&self) -> &str {
        &self.path
    }
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

impl std::error::Error for ExportError {}
