//! The EPDDL type checker.

use super::ast::{Domain, Library, Problem};
use super::diagnostics::Diagnostic;

/// The outcome of [`check_task`].
#[derive(Debug, Default)]
pub struct CheckedTask {
    /// Every error and warning found.
    pub diagnostics: Vec<Diagnostic>,
}

/// Checks a domain, optionally with a problem, against the given libraries.
pub fn check_task(
    _domain: &Domain,
    _problem: Option<&Problem>,
    _libraries: &[&Library],
) -> CheckedTask {
    CheckedTask::default()
}
