//! Reading a `serde_json::Value` while keeping the JSON path of every part, so that each
//! import error names its place.

use serde_json::Value;

use super::error::{ImportError, ImportErrorKind};

/// A JSON value and its path in the document.
pub(crate) struct At<'v> {
    value: &'v Value,
    path: String,
}

impl<'v> At<'v> {
    /// The whole document.
    pub(crate) fn root(value: &'v Value) -> Self {
        Self {
            value,
            path: String::new(),
        }
    }

    pub(crate) fn value(&self) -> &'v Value {
        self.value
    }

    pub(crate) fn error(&self, kind: ImportErrorKind, message: impl Into<String>) -> ImportError {
        ImportError::new(kind, &self.path, message)
    }

    fn child(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    fn wrong_type(&self, expected: &str) -> ImportError {
        let found = match self.value {
            Value::Null => "null",
            Value::Bool(_) => "a boolean",
            Value::Number(_) => "a number",
            Value::String(_) => "a string",
            Value::Array(_) => "an array",
            Value::Object(_) => "an object",
        };
        self.error(
            ImportErrorKind::WrongType,
            format!("expected {expected}, found {found}"),
        )
    }

    /// The field `key` of an object, if present.
    pub(crate) fn optional(&self, key: &str) -> Result<Option<At<'v>>, ImportError> {
        let object = self
            .value
            .as_object()
            .ok_or_else(|| self.wrong_type("an object"))?;
        Ok(object.get(key).map(|value| At {
            value,
            path: self.child(key),
        }))
    }

    /// The field `key` of an object.
    pub(crate) fn field(&self, key: &str) -> Result<At<'v>, ImportError> {
        self.optional(key)?.ok_or_else(|| {
            self.error(
                ImportErrorKind::MissingField,
                format!("missing field `{key}`"),
            )
        })
    }

    /// The entries of an object, in document order.
    pub(crate) fn entries(&self) -> Result<Vec<(&'v str, At<'v>)>, ImportError> {
        let object = self
            .value
            .as_object()
            .ok_or_else(|| self.wrong_type("an object"))?;
        Ok(object
            .iter()
            .map(|(k, value)| {
                (
                    k.as_str(),
                    At {
                        value,
                        path: self.child(k),
                    },
                )
            })
            .collect())
    }

    /// The elements of an array.
    pub(crate) fn array(&self) -> Result<Vec<At<'v>>, ImportError> {
        let array = self
            .value
            .as_array()
            .ok_or_else(|| self.wrong_type("an array"))?;
        Ok(array
            .iter()
            .enumerate()
            .map(|(i, value)| At {
                value,
                path: format!("{}[{i}]", self.path),
            })
            .collect())
    }

    /// A string.
    pub(crate) fn str(&self) -> Result<&'v str, ImportError> {
        self.value
            .as_str()
            .ok_or_else(|| self.wrong_type("a string"))
    }

    /// An array of strings.
    pub(crate) fn strings(&self) -> Result<Vec<(&'v str, At<'v>)>, ImportError> {
        self.array()?
            .into_iter()
            .map(|a| Ok((a.str()?, a)))
            .collect()
    }
}
