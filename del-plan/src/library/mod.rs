//! The built-in action-type libraries.
