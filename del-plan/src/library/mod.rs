//! The built-in action-type libraries `basic` and `intermediate`, and the resolution of the
//! libraries a domain names.
//!
//! A domain that names a built-in library in `(:action-type-libraries …)` needs no library
//! file. A library file given by the user is used in addition; one with the same name as a
//! built-in replaces it, and its action types hide built-in ones of the same name.

use crate::epddl::ast::{Domain, Library};
use crate::epddl::{parse_library, Diagnostic, DiagnosticKind, SourceMap};

/// The names of the built-in libraries.
pub const BUILTIN_NAMES: [&str; 2] = ["basic", "intermediate"];

/// The EPDDL text of the built-in library `name`, if there is one.
///
/// # Example
///
/// ```
/// assert!(del_plan::library::builtin_text("intermediate").unwrap().contains("private-ontic"));
/// assert!(del_plan::library::builtin_text("advanced").is_none());
/// ```
pub fn builtin_text(name: &str) -> Option<&'static str> {
    match name {
        "basic" => Some(include_str!("basic.epddl")),
        "intermediate" => Some(include_str!("intermediate.epddl")),
        _ => None,
    }
}

/// Parses the built-in library `name` into `sources` (as `<built-in>/<name>.epddl`).
pub fn load_builtin(sources: &mut SourceMap, name: &str) -> Option<Library> {
    let text = builtin_text(name)?;
    let file = sources.add(format!("<built-in>/{name}.epddl"), text);
    let (library, diagnostics) = parse_library(sources, file);
    debug_assert!(diagnostics.is_empty(), "built-in library {name} must parse");
    library
}

/// The libraries to check `domain` against: the built-in ones it names (unless the user gives
/// a library of the same name), then the user's, in order.
///
/// A name that is neither built in nor among `user` is reported as
/// [`DiagnosticKind::UndeclaredLibrary`].
pub fn resolve_libraries(
    sources: &mut SourceMap,
    domain: &Domain,
    user: Vec<Library>,
) -> (Vec<Library>, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let mut libraries = Vec::new();
    let given = |name: &str| {
        user.iter()
            .any(|l| l.name.as_ref().is_some_and(|n| n.text == name))
    };
    for name in &domain.libraries {
        if given(&name.text)
            || libraries
                .iter()
                .any(|l: &Library| l.name.as_ref().is_some_and(|n| n.text == name.text))
        {
            continue;
        }
        match load_builtin(sources, &name.text) {
            Some(library) => libraries.push(library),
            None => diagnostics.push(
                Diagnostic::error(
                    DiagnosticKind::UndeclaredLibrary,
                    name.span,
                    format!(
                        "unknown action-type library `{}` (built in: `basic`, `intermediate`; \
                         give others as library files)",
                        name.text
                    ),
                )
                .with_context(Some("action-type libraries".into())),
            ),
        }
    }
    libraries.extend(user);
    (libraries, diagnostics)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_parse_cleanly_and_have_the_corpus_action_types() {
        let mut sources = SourceMap::new();
        let basic = load_builtin(&mut sources, "basic").unwrap();
        let intermediate = load_builtin(&mut sources, "intermediate").unwrap();
        let names = |l: &Library| -> Vec<String> {
            l.action_types.iter().map(|t| t.name.text.clone()).collect()
        };
        assert_eq!(
            names(&basic),
            [
                "public-ontic",
                "public-sensing",
                "semi-private-sensing",
                "public-announcement",
                "semi-private-announcement"
            ]
        );
        assert_eq!(names(&intermediate).len(), 10);
        let check = crate::epddl::check_task(&Domain::default(), None, &[&basic, &intermediate]);
        // `intermediate` hides the five action types of `basic`: five warnings, no error.
        assert!(!check.has_errors(), "{:?}", check.diagnostics);
    }
}
