//! The one error type of del-grid: opaque, with a `kind()` that names the place of the fault.

use std::fmt;
use std::path::PathBuf;

use crate::geometry::GridGeometry;

/// An error from del-grid.
///
/// The error is opaque; [`Error::kind`] tells what went wrong and where (the file and line, the
/// field, the geometry on each side). Every variant's `Display` names that place.
#[derive(Debug)]
pub struct Error {
    kind: Box<ErrorKind>,
}

/// What went wrong, and where.
#[derive(Debug)]
#[non_exhaustive]
pub enum ErrorKind {
    /// Reading or writing a file failed.
    Io {
        /// The file being read or written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A map's YAML file is malformed at a line (1-based) and column (1-based).
    Yaml {
        /// The YAML file.
        file: PathBuf,
        /// The line, counted from 1.
        line: usize,
        /// The column, counted from 1.
        column: usize,
        /// The key concerned, when there is one.
        field: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// A map's image file is malformed.
    Image {
        /// The image file.
        file: PathBuf,
        /// The byte offset at which the fault was found, when the fault has one.
        offset: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// Two grids were combined whose geometries differ beyond float32 rounding.
    GeometryMismatch {
        /// The geometry of the grid receiving or holding the data.
        expected: GridGeometry,
        /// The geometry of the grid offered.
        found: GridGeometry,
        /// Which quantity differs first (resolution, width, origin …).
        field: &'static str,
    },
    /// A value lies outside the range its field allows.
    OutOfRange {
        /// The field or place (for a grid, `data[index]`).
        field: String,
        /// The value found, as written.
        value: String,
        /// The range allowed.
        allowed: &'static str,
    },
    /// A data buffer does not have one value per cell.
    DataLength {
        /// What the buffer was for.
        field: &'static str,
        /// The number of cells of the geometry.
        expected: usize,
        /// The number of values given.
        found: usize,
    },
    /// A source id that the knowledge map does not hold.
    UnknownSource {
        /// The raw id.
        id: u32,
        /// How many sources the map holds.
        sources: usize,
    },
    /// Writing an image would lose information the grid holds.
    Unrepresentable {
        /// What could not be written.
        message: String,
    },
}

impl Error {
    /// What went wrong, and where.
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    pub(crate) fn new(kind: ErrorKind) -> Error {
        Error {
            kind: Box::new(kind),
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Error {
        Error::new(ErrorKind::Io {
            path: path.into(),
            source,
        })
    }

    pub(crate) fn out_of_range(
        field: impl Into<String>,
        value: impl fmt::Display,
        allowed: &'static str,
    ) -> Error {
        Error::new(ErrorKind::OutOfRange {
            field: field.into(),
            value: value.to_string(),
            allowed,
        })
    }

    pub(crate) fn data_length(field: &'static str, expected: usize, found: usize) -> Error {
        Error::new(ErrorKind::DataLength {
            field,
            expected,
            found,
        })
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &*self.kind {
            ErrorKind::Io { path, source } => write!(f, "{}: {source}", path.display()),
            ErrorKind::Yaml {
                file,
                line,
                column,
                field,
                message,
            } => {
                write!(f, "{}:{line}:{column}: ", file.display())?;
                if let Some(field) = field {
                    write!(f, "field `{field}`: ")?;
                }
                f.write_str(message)
            }
            ErrorKind::Image {
                file,
                offset,
                message,
            } => match offset {
                Some(offset) => write!(f, "{} (byte {offset}): {message}", file.display()),
                None => write!(f, "{}: {message}", file.display()),
            },
            ErrorKind::GeometryMismatch {
                expected,
                found,
                field,
            } => write!(
                f,
                "grid geometry differs in {field}: expected {expected}, found {found}"
            ),
            ErrorKind::OutOfRange {
                field,
                value,
                allowed,
            } => write!(f, "{field} = {value} is out of range (allowed: {allowed})"),
            ErrorKind::DataLength {
                field,
                expected,
                found,
            } => write!(
                f,
                "{field} holds {found} values but the geometry has {expected} cells"
            ),
            ErrorKind::UnknownSource { id, sources } => write!(
                f,
                "source #{id} is not held by this knowledge map ({sources} sources)"
            ),
            ErrorKind::Unrepresentable { message } => f.write_str(message),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &*self.kind {
            ErrorKind::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}
