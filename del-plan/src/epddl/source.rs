//! Source files and positions: the [`SourceMap`] that owns every EPDDL text and the [`Span`]
//! that every token and AST node carries.

use std::fmt;

/// Identifies one file inside a [`SourceMap`].
#[repr(transparent)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(u32);

impl FileId {
    /// The position of the file in its source map.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A region of one source file: its byte range and the 1-based line and column of its start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Span {
    /// The file the region belongs to.
    pub file: FileId,
    /// Byte offset of the first byte.
    pub start: u32,
    /// Byte offset one past the last byte.
    pub end: u32,
    /// 1-based line of the first byte.
    pub line: u32,
    /// 1-based column (in characters) of the first byte.
    pub col: u32,
}

impl Span {
    /// The smallest span covering `self` and `other` (which must be in the same file and
    /// start after `self`); the position stays that of `self`.
    pub fn to(self, other: Span) -> Span {
        Span {
            end: other.end.max(self.end),
            ..self
        }
    }
}

/// One named source text.
#[derive(Debug, Clone)]
pub struct Source {
    /// The name used in diagnostics (usually the path the text was read from).
    pub name: String,
    /// The full text.
    pub text: String,
}

/// Owns the EPDDL texts of a task so that diagnostics can name `file:line:col`.
///
/// # Example
///
/// ```
/// use del_plan::epddl::SourceMap;
/// let mut sources = SourceMap::new();
/// let id = sources.add("d.epddl", "(define (domain d))");
/// assert_eq!(sources.name(id), "d.epddl");
/// ```
#[derive(Debug, Clone, Default)]
pub struct SourceMap {
    files: Vec<Source>,
}

impl SourceMap {
    /// An empty source map.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a text under `name` and returns its id.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        let id = FileId(u32::try_from(self.files.len()).expect("fewer than 2^32 source files"));
        self.files.push(Source {
            name: name.into(),
            text: text.into(),
        });
        id
    }

    /// Reads a file from disk and adds it under its path.
    pub fn load(&mut self, path: impl AsRef<std::path::Path>) -> std::io::Result<FileId> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)?;
        Ok(self.add(path.display().to_string(), text))
    }

    /// The source with id `id`.
    pub fn get(&self, id: FileId) -> &Source {
        &self.files[id.index()]
    }

    /// The name of file `id`.
    pub fn name(&self, id: FileId) -> &str {
        &self.files[id.index()].name
    }

    /// The text of file `id`.
    pub fn text(&self, id: FileId) -> &str {
        &self.files[id.index()].text
    }

    /// The text covered by `span`.
    pub fn snippet(&self, span: Span) -> &str {
        let text = self.text(span.file);
        text.get(span.start as usize..span.end as usize)
            .unwrap_or("")
    }

    /// A displayable `file:line:col` for `span`.
    pub fn location(&self, span: Span) -> Location<'_> {
        Location {
            file: self.name(span.file),
            line: span.line,
            col: span.col,
        }
    }
}

/// `file:line:col`, as printed in diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location<'a> {
    /// File name.
    pub file: &'a str,
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub col: u32,
}

impl fmt::Display for Location<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_prints_file_line_col() {
        let mut sources = SourceMap::new();
        let id = sources.add("a.epddl", "x\n  y");
        let span = Span {
            file: id,
            start: 4,
            end: 5,
            line: 2,
            col: 3,
        };
        assert_eq!(sources.location(span).to_string(), "a.epddl:2:3");
        assert_eq!(sources.snippet(span), "y");
    }
}
