//! The EPDDL type checker: declared types, entities, predicates, events, action types and
//! actions; arities and argument types; variable scopes; observability conditions; initial
//! states and goals; and requirements (missing ones are warnings).

mod checker;
mod domain;
mod formulas;
mod library;
mod problem;
mod requirements;
mod types;

use rustc_hash::FxHashMap;

pub use checker::{Entity, EntityKind, PredicateSig};
pub use types::{TypeId, TypeSet, TypeTable};

use super::ast::{Domain, Library, Name, Problem};
use super::diagnostics::{Diagnostic, DiagnosticKind};
use checker::Checker;
use requirements::{RequirementSet, KNOWN};

/// The outcome of [`check_task`]: the diagnostics and the symbol tables the grounder needs.
#[derive(Debug)]
pub struct CheckedTask {
    /// Every error and warning found, in the order found.
    pub diagnostics: Vec<Diagnostic>,
    /// The type hierarchy.
    pub types: TypeTable,
    /// Constants, objects, agents and agent groups by name.
    pub entities: FxHashMap<String, Entity>,
    /// Predicates by name.
    pub predicates: FxHashMap<String, PredicateSig>,
}

impl CheckedTask {
    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        super::has_errors(&self.diagnostics)
    }
}

/// Checks a domain, optionally with a problem, against the given action-type libraries (in
/// order: a later library's action type hides an earlier one of the same name).
///
/// Without a problem, only what the domain alone determines is checked (terms may then name
/// only constants).
///
/// # Complexity
///
/// Linear in the size of the ASTs, times the depth of the type hierarchy for each type test.
pub fn check_task(
    domain: &Domain,
    problem: Option<&Problem>,
    libraries: &[&Library],
) -> CheckedTask {
    let mut c = Checker::new();
    for library in libraries {
        c.set_context(
            library
                .name
                .as_ref()
                .map(|n| format!("library `{}`", n.text)),
        );
        declare_requirements(&mut c, &library.requirements, &[]);
    }
    c.set_context(None);
    declare_requirements(&mut c, &domain.requirements, &[]);
    if let Some(problem) = problem {
        declare_requirements(&mut c, &problem.requirements, &domain.requirements);
    }
    for library in libraries {
        c.check_library(library);
    }
    c.declare_types(domain);
    c.declare_constants(domain);
    if let Some(problem) = problem {
        c.declare_problem_entities(problem);
    }
    c.declare_predicates(domain);
    c.declare_events(domain);
    for event in &domain.events {
        c.check_event(event);
    }
    let mut actions: FxHashMap<&str, &Name> = FxHashMap::default();
    for action in &domain.actions {
        if let Some(previous) = actions.get(action.name.text.as_str()) {
            c.set_context(Some(format!("action `{}`", action.name.text)));
            let span = previous.span;
            c.error(
                DiagnosticKind::DuplicateDeclaration,
                action.name.span,
                format!(
                    "action `{}` is already declared at {}:{}",
                    action.name.text, span.line, span.col
                ),
            );
        } else {
            actions.insert(action.name.text.as_str(), &action.name);
        }
        c.check_action(action);
    }
    if let Some(problem) = problem {
        c.check_problem(domain, problem);
    }
    CheckedTask {
        diagnostics: c.diagnostics,
        types: c.types,
        entities: c
            .entities
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
        predicates: c
            .predicates
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
    }
}

/// Records the requirements in force for the file of `declared` (plus `inherited`, the
/// domain's for a problem), reporting unknown ones.
fn declare_requirements(c: &mut Checker<'_>, declared: &[Name], inherited: &[Name]) {
    let Some(file) = declared.first().map(|n| n.span.file) else {
        return;
    };
    for requirement in declared {
        if !KNOWN.contains(&requirement.text.as_str()) {
            c.error(
                DiagnosticKind::UnknownRequirement,
                requirement.span,
                format!("unknown requirement `{}`", requirement.text),
            );
        }
    }
    let set = RequirementSet::expand(declared.iter().chain(inherited).map(|n| n.text.as_str()));
    c.requirements.insert(file, set);
}
